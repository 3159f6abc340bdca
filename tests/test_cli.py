"""The command line: contracts of ``info`` and ``simulate``, bad input exits 2 with no file."""

import json
import os
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

import mobicoop
from mobicoop.model.system import urdf_path
from mobicoop.record.results import METRIC_KEYS


def cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "mobicoop", *args], capture_output=True, text=True, cwd=cwd, timeout=300
    )


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_info():
    r = cli("info")
    assert r.returncode == 0 and "nv = 21" in r.stdout and "object_grasp" not in r.stderr


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_simulate_json_and_log(tmp_path):
    js, log = tmp_path / "m.json", tmp_path / "run.npz"
    r = cli("simulate", "--inertia-error", "0.3", "--duration", "0.5", "--json", str(js), "--log", str(log))
    assert r.returncode == 0, r.stderr
    m = json.loads(js.read_text())
    assert set(METRIC_KEYS) <= set(m) and m["stable"] is True
    z = np.load(log)
    model = pin.buildModelFromUrdf(str(urdf_path()))
    N = len(z["t"])
    assert N == 500
    assert z["q"].shape == (N, model.nq) and z["v"].shape == (N, model.nv)
    assert z["a"].shape == (N, model.nv) and z["tau"].shape == (N, model.nv)
    assert z["f_h"].shape == (N, 2, 6) and z["armature"].shape == (model.nv,)
    np.testing.assert_allclose(z["gravity"], [0, 0, -9.81])
    obj = model.joints[model.getJointId("object_joint")]
    assert np.all(z["tau"][:, obj.idx_v : obj.idx_v + 6] == 0)
    # the object's weight is carried by the two grasps (vertical forces at rest ~ m g)
    assert z["f_h"][0, :, 2].sum() == pytest.approx(98.1, rel=0.05)


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--rate", "0"], "rate"),
        (["--controller", "fuzzy"], "valid choices"),
        (["--inertia-error", "1.0"], "[0, 1)"),
        (["--speed", "-1"], "speed"),
        (["--trajectory", "/no/such.json"], "does not exist"),
        (["--json", "/no/such/dir/m.json"], "does not exist"),
    ],
)
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_simulate_bad_input(tmp_path, args, needle):
    out = tmp_path / "m.json"
    extra = [] if "--json" in args else ["--json", str(out)]
    r = cli("simulate", *args, *extra)
    assert r.returncode == 2
    assert needle in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()


@pytest.mark.parametrize(
    "content,needle",
    [
        ("{not json", "not valid JSON"),
        ('{"object": [{"t": 1}, {"t": 0.5}]}', "strictly increasing"),
        ('{"platform": [{"t": 0, "pose": [0, 0, "x"]}]}', "3 numbers"),
        ('{"object": [{"t": 0}, {"t": 2, "position": [0, 0, 1.5]}]}', "arm"),
        ('{"object_frame": "moon"}', "object_frame"),
    ],
)
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_bad_trajectory_files(tmp_path, content, needle):
    f = tmp_path / "traj.json"
    f.write_text(content)
    out = tmp_path / "m.json"
    r = cli("simulate", "--trajectory", str(f), "--json", str(out))
    assert r.returncode == 2, r.stderr
    assert needle in r.stderr and "Traceback" not in r.stderr
    assert not out.exists()


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_custom_trajectory_in_platform_frame(tmp_path):
    f = tmp_path / "traj.json"
    f.write_text(
        json.dumps(
            {
                "object_frame": "platform",
                "object": [{"t": 0}, {"t": 1.0, "position": [0, 0, 0.05]}],
                "platform": [{"t": 0, "pose": [0, 0, 0]}, {"t": 1.0, "pose": [0.1, 0, 0.1]}],
            }
        )
    )
    js = tmp_path / "m.json"
    r = cli("simulate", "--trajectory", str(f), "--json", str(js))
    assert r.returncode == 0, r.stderr
    m = json.loads(js.read_text())
    assert m["stable"] and m["object_position_error_max_m"] < 1e-3


@pytest.mark.parametrize("args,L", [(["--arm", "ur5"], 2), (["--arms", "3"], 3)])
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_simulate_other_arms_and_more_arms(tmp_path, args, L):
    log = tmp_path / "run.npz"
    r = cli("simulate", *args, "--inertia-error", "0.3", "--duration", "0.3", "--log", str(log))
    assert r.returncode == 0, r.stderr
    z = np.load(log)
    assert z["f_h"].shape[1] == L and z["internal_wrench"].shape[1] == 6 * (L - 1)
    assert bool(z["stable"])


PLANT_FLAGS = [
    "--torque-limits",
    "saturate",
    "--friction",
    "--delay-steps",
    "3",
    "--ft-noise",
    "0.5",
    "--ft-bias",
    "0.2",
    "--ft-dropout",
    "0.1",
    "--ft-filter",
    "50",
    "--load-distribution",
    "min-norm",
    "--settle",
    "converged",
    "--gains",
    "gains.json",
    "--kinematic-gains",
    "current",
    "--duration",
    "0.1",
]
PLANT_FIELDS = dict(
    torque_limits="saturate",
    friction=True,
    delay_steps=3,
    ft_noise_N=0.5,
    ft_bias_N=0.2,
    ft_dropout=0.1,
    ft_filter_hz=50.0,
    load_distribution="min-norm",
    settle_s="converged",
    gains={"object_omega": 15.0, "integral": 40.0},
    kinematic_gains="current",
    duration_s=0.1,
)


class _Stop(mobicoop.MobicoopError):
    """Raised by the stand-ins: the CLI reports it and exits 2, after the config is built."""


def test_simulate_and_sweep_pass_the_plant_flags_to_scenario_config(tmp_path, monkeypatch):
    """Each flag of INTERFACES.md lands in the ScenarioConfig field of that name."""
    from mobicoop import cli, scenario
    from mobicoop.studies import sweep

    monkeypatch.chdir(tmp_path)
    (tmp_path / "gains.json").write_text(json.dumps(PLANT_FIELDS["gains"]))
    seen = []

    def capture_run(cfg, **kw):
        seen.append(cfg)
        raise _Stop("stop")

    def capture_sweep(cases, out, **kw):
        seen.extend(c.config() for c in cases)
        raise _Stop("stop")

    monkeypatch.setattr(scenario, "run_scenario", capture_run)
    monkeypatch.setattr(sweep, "run_sweep", capture_sweep)
    for argv in (["simulate", *PLANT_FLAGS], ["sweep", "--out", "o", "--rates", "1000,500", *PLANT_FLAGS]):
        assert cli.main(argv) == 2
    assert len(seen) == 3
    for cfg in seen:
        for name, value in PLANT_FIELDS.items():
            assert getattr(cfg, name) == value, name
    assert sorted(os.listdir(tmp_path)) == ["gains.json"]  # nothing written


def test_internal_wrench_in_object_axes_turns_with_the_object():
    """A 20 N squeeze along the object's x stays along its x when the object turns 0.3 rad
    about z (in world axes: 20 (cos 0.3, sin 0.3, 0)); both samplers agree."""
    import numpy as np
    import pinocchio as pin

    from mobicoop.model.trajectory import Trajectory, parse_trajectory

    data = {
        "internal_wrench_frame": "object",
        "internal_wrench": [20, 0, 0, 0, 0, 1.5],
        "object": [{"t": 0}, {"t": 1.0, "rotation": [0, 0, 0.3]}],
    }
    R0 = pin.utils.rotate("x", 0.2)  # the initial object pose is not the world's
    traj = Trajectory(parse_trajectory(data, 6), pin.SE3(R0, np.zeros(3)), np.zeros(3))
    end = traj.sample(1.0)
    Rd = end.object_rotation
    np.testing.assert_allclose(Rd.T @ end.internal_wrench[:3], [20, 0, 0], atol=1e-12)
    np.testing.assert_allclose(Rd.T @ end.internal_wrench[3:], [0, 0, 1.5], atol=1e-12)
    ts = np.linspace(0, 1.2, 7)
    many = traj.sample_many(ts)
    for k, t in enumerate(ts):
        np.testing.assert_allclose(many.internal_wrench[k], traj.sample(t).internal_wrench, atol=1e-12)
    # world axes (the default) keep the same numbers whatever the rotation
    world = Trajectory(
        parse_trajectory({**data, "internal_wrench_frame": "world"}, 6), pin.SE3(R0, np.zeros(3)), np.zeros(3)
    )
    np.testing.assert_allclose(world.sample(1.0).internal_wrench, [20, 0, 0, 0, 0, 1.5])
    # with R0 = I the world squeeze is the report's numbers: 19.1 N along x, 5.9 N along y
    flat = Trajectory(parse_trajectory(data, 6), pin.SE3.Identity(), np.zeros(3))
    np.testing.assert_allclose(
        flat.sample(1.0).internal_wrench[:3], [20 * np.cos(0.3), 20 * np.sin(0.3), 0], atol=1e-12
    )
