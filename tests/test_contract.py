"""The contract between a controller and the plant, the log and the metadata
(``controller.info()``): what it reports is measured from the controller itself, a
controller without it is refused by name, a result's ``metadata["config"]`` reruns the
same run (controller instances included) or refuses with one line, and every result
records the software versions and the checkout's commit."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import mobicoop
from mobicoop.controllers import (
    Command,
    Controller,
    DynamicGains,
    DynamicHybridController,
    KinematicGains,
    KinematicHybridController,
    PseudoInverseController,
)
from mobicoop.model.model_errors import model_error, perturbed_model
from mobicoop.record.provenance import git_commit, versions
from mobicoop.scenario import make_trajectory, run_scenario

SHORT = dict(duration_s=0.1, settle_s=0.0)


class SlowerObjectServo(DynamicHybridController):
    """A user's subclass at module level (importable by its class path)."""

    def __init__(self, system, trajectory, gains=None, model=None, orientation="so3", *args, **kw):
        super().__init__(
            system, trajectory, gains or DynamicGains(object_omega=12.0), model, orientation, *args, **kw
        )


class NamedKinematic(KinematicHybridController):
    name = "my-kinematic"


def _one_body_heavier(system, factor):
    """The plant's model with one arm link's mass and rotational inertia times factor."""
    model = system.model.copy()
    j = system.model.getJointId(system.model.names[5])
    inert = model.inertias[j]
    model.inertias[j] = pin.Inertia(inert.mass * factor, inert.lever.copy(), inert.inertia * factor)
    return model


@pytest.mark.parametrize(
    "cls, name", [(DynamicHybridController, "dynamic"), (KinematicHybridController, "kinematic"),
                  (PseudoInverseController, "pinv"), (SlowerObjectServo, "SlowerObjectServo"),
                  (NamedKinematic, "my-kinematic")],
)  # fmt: skip
def test_info_is_measured_from_the_controller(system, cls, name):
    traj = make_trajectory(system)
    model, _ = perturbed_model(system, 0.25, seed=4)
    info = cls(system, traj, model=model).info()
    assert info["class"] == f"{cls.__module__}.{cls.__qualname__}"
    assert info["name"] == name  # a subclass is not recorded as its parent
    assert info["model_error"] == pytest.approx(0.25, rel=1e-12)
    assert info["load_distribution"] == info["internal_wrench_definition"] == "equal"
    gains_cls = KinematicGains if issubclass(cls, KinematicHybridController) else DynamicGains
    expected = (DynamicGains(object_omega=12.0) if cls is SlowerObjectServo else gains_cls()).as_dict()
    assert info["gains"] == expected
    # a user's own perturbation: one link 7 % heavier, nothing else
    mine = cls(system, traj, model=_one_body_heavier(system, 1.07)).info()
    assert mine["model_error"] == pytest.approx(0.07, rel=1e-12)
    assert cls(system, traj).info()["model_error"] == 0.0


def test_model_error_takes_the_largest_relative_difference(system):
    model = _one_body_heavier(system, 0.9)
    model.armature = np.array(system.model.armature) * 1.04
    assert model_error(model, system.model) == pytest.approx(0.1, rel=1e-12)
    model.armature = np.array(system.model.armature) * 1.3
    assert model_error(model, system.model) == pytest.approx(0.3, rel=1e-12)
    other = mobicoop.load_system("puma560", 3).model
    with pytest.raises(mobicoop.ConfigurationError, match="joints"):
        model_error(other, system.model)


def test_metadata_records_the_model_error_used_not_the_keyword(system):
    ctrl = DynamicHybridController(system, make_trajectory(system), model=_one_body_heavier(system, 1.07))
    r = run_scenario(controller=ctrl, inertia_error=0.3, **SHORT)
    assert r.metadata["inertia_error"] == pytest.approx(0.07, rel=1e-12)
    assert r.metadata["controller_info"]["model_error"] == pytest.approx(0.07, rel=1e-12)
    # the keyword alone (a name) is measured too: the kinematic controller with an
    # exact gravity model used no error at all
    k = run_scenario(controller="kinematic", inertia_error=0.3, kinematic_model_error=False, **SHORT)
    assert k.metadata["inertia_error"] == 0.0
    d = run_scenario(controller="dynamic", inertia_error=0.3, **SHORT)
    assert d.metadata["inertia_error"] == 0.3


def test_an_importable_subclass_instance_is_rerun_from_its_config(system):
    traj = make_trajectory(system)
    ctrl = SlowerObjectServo(system, traj, model=perturbed_model(system, 0.2, seed=1)[0])
    r = run_scenario(controller=ctrl, seed=1, **SHORT)
    cfg = r.metadata["config"]
    assert r.metadata["controller"] == "SlowerObjectServo"
    assert cfg["controller"] == f"{__name__}.SlowerObjectServo"
    assert cfg["inertia_error"] == 0.2 and cfg["gains"]["object_omega"] == 12.0
    assert cfg["not_rerunnable"] is None
    again = run_scenario(**cfg)
    assert again.metadata["controller_class"] == r.metadata["controller_class"]
    np.testing.assert_array_equal(again.q, r.q)
    np.testing.assert_array_equal(again.tau, r.tau)
    # a built-in class is recorded by its name
    k = run_scenario(controller=KinematicHybridController(system, traj, gain_mode="current"), **SHORT)
    assert k.metadata["config"]["controller"] == "kinematic"
    assert k.metadata["config"]["kinematic_gains"] == "current"
    np.testing.assert_array_equal(run_scenario(**k.metadata["config"]).q, k.q)


def test_a_run_its_config_cannot_describe_is_refused_with_the_reason(system):
    traj = make_trajectory(system)

    class Local(DynamicHybridController):  # defined in a function: not importable
        pass

    cases = {
        "defined inside a function": Local(system, traj),
        "a model of the user's own": DynamicHybridController(
            system, traj, model=_one_body_heavier(system, 1.07)
        ),
        # its own trajectory, at half speed, while the run's configuration says full speed
        "commands differ": DynamicHybridController(system, make_trajectory(system, speed=0.5)),
    }
    for why, ctrl in cases.items():
        r = run_scenario(controller=ctrl, **SHORT)
        cfg = r.metadata["config"]
        assert why in cfg["not_rerunnable"]
        with pytest.raises(mobicoop.ConfigurationError, match="cannot be rerun") as exc:
            run_scenario(**cfg)
        assert "\n" not in str(exc.value)
    # a Trajectory object is not recorded by the config either
    r = run_scenario(controller="dynamic", trajectory=traj, **SHORT)
    assert "Trajectory object" in r.metadata["config"]["not_rerunnable"]


class _NoInfo:
    def reset(self, system, period_s):
        self.n = system.nv_robot

    def compute(self, measurement):
        return Command(np.zeros(self.n))


class _Passive(Controller):
    """A user's own controller class: subclassing the protocol gives it info()."""

    def reset(self, system, period_s):
        self.n = system.nv_robot

    def compute(self, measurement):
        return Command(np.zeros(self.n))


def test_a_controller_without_info_is_refused_naming_it(system):
    for call in (
        lambda: mobicoop.Simulator(system).run(_NoInfo(), 0.01, 100.0),
        lambda: run_scenario(controller=_NoInfo(), **SHORT),
    ):
        with pytest.raises(mobicoop.ConfigurationError, match=r"_NoInfo has no info\(\)"):
            call()
    r = mobicoop.Simulator(system).run(_Passive(), 0.01, 100.0)
    info = r.metadata["controller_info"]
    assert info["class"] == f"{__name__}._Passive" and info["name"] == "_Passive"
    assert info["model_error"] is None and info["internal_wrench_definition"] == "equal"
    own = run_scenario(controller=_Passive(), **SHORT)
    assert "not a subclass of mobicoop's hybrid controllers" in own.metadata["config"]["not_rerunnable"]


@pytest.mark.parametrize(
    "info, match",
    [({"class": "x"}, "lacks the keys"), ([], "must return a dict"),
     ({**_Passive().info(), "internal_wrench_definition": "mine"}, "internal_wrench_definition 'mine'")],
)  # fmt: skip
def test_a_broken_info_is_refused(system, info, match):
    class Broken(_Passive):
        def info(self):
            return info

    with pytest.raises(mobicoop.ConfigurationError, match=match):
        mobicoop.Simulator(system).run(Broken(), 0.01, 100.0)


def test_results_record_versions_and_the_commit():
    r = run_scenario(**SHORT)
    v = r.metadata["versions"]
    assert v == versions()
    assert v["mobicoop"] == mobicoop.__version__ and v["pinocchio"] == pin.__version__
    assert v["numpy"] == np.__version__
    import numba

    assert v["numba"] == numba.__version__ and v["proxsuite"] is not None
    root = Path(mobicoop.__file__).resolve().parent.parent
    expected = None
    if (root / ".git").exists():
        expected = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
    assert r.metadata["git_commit"] == expected


def test_git_commit_never_fails(monkeypatch):
    git_commit.cache_clear()
    try:
        monkeypatch.setenv("PATH", "")  # no git to run
        assert git_commit() is None
    finally:
        git_commit.cache_clear()


def test_no_module_probes_a_controller_with_getattr():
    """The plant, the scenario and the studies read a controller through info() only."""
    import ast

    root = Path(mobicoop.__file__).parent
    probes = []
    for path in root.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id in ("getattr", "hasattr")
                and node.args
                and any(w in ast.unparse(node.args[0]).lower() for w in ("ctrl", "controller"))
            ):
                probes.append(f"{path.relative_to(root)}:{node.lineno}")
    assert probes == []
