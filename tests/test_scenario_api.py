"""run_scenario, the one entry point: every trajectory form, gains and controllers as
names, dicts or objects, conflicting arguments refused, a result that reruns itself."""

from __future__ import annotations

import json

import numpy as np
import pytest

import mobicoop
from mobicoop.controllers import DynamicGains, KinematicHybridController
from mobicoop.model.trajectory import paper_scenario_path
from mobicoop.scenario import ScenarioConfig, make_trajectory, run_scenario

SHORT = dict(duration_s=0.2, settle_s=0.0)


def test_every_trajectory_form_gives_the_same_run(system, tmp_path):
    data = json.loads(paper_scenario_path().read_text())
    path = tmp_path / "t.json"
    path.write_text(json.dumps(data))
    runs = [
        run_scenario(trajectory=str(path), **SHORT),
        run_scenario(trajectory=path, **SHORT),
        run_scenario(trajectory=data, **SHORT),
        run_scenario(trajectory=make_trajectory(system, data), **SHORT),
        run_scenario(**SHORT),  # the paper scenario itself
    ]
    for r in runs[1:]:
        np.testing.assert_array_equal(r.q, runs[0].q)
    assert runs[2].metadata["trajectory"] == data  # recorded inline


def test_conflicting_config_and_keyword_is_refused():
    cfg = ScenarioConfig(controller="dynamic", **SHORT)
    with pytest.raises(mobicoop.ConfigurationError, match="conflicts"):
        run_scenario(cfg, controller="kinematic")
    with pytest.raises(mobicoop.ConfigurationError, match="conflicts"):
        run_scenario(cfg, rate_hz=500.0)
    with pytest.raises(mobicoop.ConfigurationError, match="unknown fields"):
        run_scenario(cfg, ratehz=500.0)
    r = run_scenario(cfg, controller="dynamic", rate_hz=1000.0)  # agreeing keywords are fine
    assert r.stable


def test_gains_as_dict_or_dataclass_and_controller_as_instance(system):
    a = run_scenario(gains={"object_omega": 15.0}, **SHORT)
    b = run_scenario(gains=DynamicGains(object_omega=15.0), **SHORT)
    np.testing.assert_array_equal(a.q, b.q)
    assert a.metadata["gains"]["object_omega"] == 15.0
    with pytest.raises(mobicoop.ConfigurationError, match="unknown gain fields"):
        run_scenario(gains={"omega": 1.0}, **SHORT)
    ctrl = KinematicHybridController(system, make_trajectory(system))
    r = run_scenario(controller=ctrl, **SHORT)
    assert r.metadata["controller"] == "kinematic" and r.stable
    with pytest.raises(mobicoop.ConfigurationError, match="reset"):
        run_scenario(controller=object(), **SHORT)


def test_metadata_reruns_the_scenario():
    r = run_scenario(controller="dynamic", inertia_error=0.3, seed=3, ft_noise_N=0.5, **SHORT)
    cfg = dict(r.metadata["config"])
    again = run_scenario(**cfg)
    np.testing.assert_array_equal(again.q, r.q)
    m = r.metadata
    for key in (
        "controller",
        "gains",
        "trajectory",
        "system",
        "seed",
        "sensors",
        "actuators",
        "settle_s",
        "load_distribution",
    ):
        assert key in m, key


def test_a_ur5_result_saved_and_loaded_rebuilds_ur5s(tmp_path):
    r = run_scenario(arm="ur5", **SHORT)
    path = r.save(tmp_path / "ur5.npz")
    back = mobicoop.SimulationResult.load(path)
    s = back.system()
    assert s.spec.arm.name == "ur5" and s.nq == back.q.shape[1]
    assert "ur5" in repr(back)
    from mobicoop.show.visualization import export_html

    html = export_html(back, tmp_path / "ur5.html")  # drawn on the rebuilt UR5 system
    assert html.stat().st_size > 0


def test_ten_arms_load_and_run_briefly():
    r = run_scenario(n_arms=10, duration_s=0.05, settle_s=0.0)
    assert r.stable and r.f_h.shape[1] == 10 and r.metrics()["grasp_gap_max"] < 1e-8


def test_repr_is_short(system):
    assert len(repr(system)) < 300
    r = run_scenario(**SHORT)
    assert len(repr(r)) < 300 and "dynamic" in repr(r)
    assert "object_position_error" in dir(r)  # the series are tab-completable
