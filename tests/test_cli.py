"""The command line: contracts of ``info`` and ``simulate``, bad input exits 2 with no file."""

import json
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

from mobicoop.results import METRIC_KEYS
from mobicoop.system import urdf_path


def cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "mobicoop", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300)


def test_info():
    r = cli("info")
    assert r.returncode == 0 and "nv = 21" in r.stdout and "object_grasp" not in r.stderr


def test_simulate_json_and_log(tmp_path):
    js, log = tmp_path / "m.json", tmp_path / "run.npz"
    r = cli("simulate", "--inertia-error", "0.3", "--duration", "0.5", "--json", str(js),
            "--log", str(log))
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
    assert np.all(z["tau"][:, obj.idx_v:obj.idx_v + 6] == 0)
    # the object's weight is carried by the two grasps (vertical forces at rest ~ m g)
    assert z["f_h"][0, :, 2].sum() == pytest.approx(98.1, rel=0.05)


@pytest.mark.parametrize("args,needle", [
    (["--rate", "0"], "rate"),
    (["--controller", "fuzzy"], "valid choices"),
    (["--inertia-error", "1.0"], "[0, 1)"),
    (["--speed", "-1"], "speed"),
    (["--trajectory", "/no/such.json"], "does not exist"),
    (["--json", "/no/such/dir/m.json"], "does not exist"),
])
def test_simulate_bad_input(tmp_path, args, needle):
    out = tmp_path / "m.json"
    extra = [] if "--json" in args else ["--json", str(out)]
    r = cli("simulate", *args, *extra)
    assert r.returncode == 2
    assert needle in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()


@pytest.mark.parametrize("content,needle", [
    ("{not json", "not valid JSON"),
    ('{"object": [{"t": 1}, {"t": 0.5}]}', "strictly increasing"),
    ('{"platform": [{"t": 0, "pose": [0, 0, "x"]}]}', "3 numbers"),
    ('{"object": [{"t": 0}, {"t": 2, "position": [0, 0, 1.5]}]}', "arm"),
    ('{"object_frame": "moon"}', "object_frame"),
])
def test_bad_trajectory_files(tmp_path, content, needle):
    f = tmp_path / "traj.json"
    f.write_text(content)
    out = tmp_path / "m.json"
    r = cli("simulate", "--trajectory", str(f), "--json", str(out))
    assert r.returncode == 2, r.stderr
    assert needle in r.stderr and "Traceback" not in r.stderr
    assert not out.exists()


def test_custom_trajectory_in_platform_frame(tmp_path):
    f = tmp_path / "traj.json"
    f.write_text(json.dumps({"object_frame": "platform",
                             "object": [{"t": 0}, {"t": 1.0, "position": [0, 0, 0.05]}],
                             "platform": [{"t": 0, "pose": [0, 0, 0]},
                                          {"t": 1.0, "pose": [0.1, 0, 0.1]}]}))
    js = tmp_path / "m.json"
    r = cli("simulate", "--trajectory", str(f), "--json", str(js))
    assert r.returncode == 0, r.stderr
    m = json.loads(js.read_text())
    assert m["stable"] and m["object_position_error_max_m"] < 1e-3


@pytest.mark.parametrize("args,L", [(["--arm", "ur5"], 2), (["--arms", "3"], 3)])
def test_simulate_other_arms_and_more_arms(tmp_path, args, L):
    log = tmp_path / "run.npz"
    r = cli("simulate", *args, "--inertia-error", "0.3", "--duration", "0.3", "--log", str(log))
    assert r.returncode == 0, r.stderr
    z = np.load(log)
    assert z["f_h"].shape[1] == L and z["internal_wrench"].shape[1] == 6 * (L - 1)
    assert bool(z["stable"])
