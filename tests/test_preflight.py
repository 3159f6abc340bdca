"""Feasibility before the run: ``mobicoop.preflight`` and ``mobicoop check`` predict the
torques and velocities the desired motion needs, and runs warn when it is infeasible."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

import pytest

import mobicoop
from mobicoop.sim.feasibility import PREFLIGHT_KEYS

FAST = {"object": [{"t": 0}, {"t": 0.12, "position": [0.1, 0, 0]}]}  # 10 cm in 0.12 s


@pytest.mark.parametrize("dist", ["equal", "min-norm"])
def test_predicted_usage_matches_the_simulated_one(dist):
    """Paper scenario, exact model: the predicted torque use of every joint within 5 % of
    the simulated one (joint 5 dominates: 1.2 of its rating for the equal split, 0.59 for
    min-norm), and the velocity use likewise."""
    pred = mobicoop.preflight(load_distribution=dist, duration_s=2.0)
    assert set(PREFLIGHT_KEYS) <= set(pred)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", mobicoop.MobicoopWarning)
        sim = mobicoop.run_scenario(load_distribution=dist, duration_s=2.0).metrics()
    assert pred["torque_usage_max"] == pytest.approx(sim["torque_usage_max"], rel=0.05)
    for part, vals in sim["torque_usage_by_joint"].items():
        for p, s in zip(pred["torque_usage_by_joint"][part], vals, strict=True):
            assert p == pytest.approx(s, rel=0.05, abs=0.01)
    assert pred["joint_velocity_usage_max"] == pytest.approx(sim["joint_velocity_usage_max"], rel=0.05)
    assert pred["torque_feasible"] is (dist == "min-norm")
    target = {"equal": 1.2, "min-norm": 0.59}[dist]
    assert pred["torque_usage_by_joint"]["arm1"][4] == pytest.approx(target, abs=0.01)


def test_a_too_fast_motion_is_predicted_infeasible_and_warned():
    pred = mobicoop.preflight(arm="panda", trajectory=FAST, duration_s=0.12)
    assert pred["velocity_feasible"] is False and pred["joint_velocity_usage_max"] > 1.0
    assert pred["torque_feasible"] is False
    assert 0.0 < pred["worst_time_s"] < 0.12
    with pytest.warns(mobicoop.MobicoopWarning, match="preflight: .*torque use .*velocity use"):
        mobicoop.run_scenario(arm="panda", trajectory=FAST, duration_s=0.12)


def test_a_feasible_run_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error", mobicoop.MobicoopWarning)
        mobicoop.run_scenario(load_distribution="min-norm", duration_s=0.1)


def _cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "mobicoop", *args], capture_output=True, text=True, timeout=300, cwd=cwd
    )


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_check_cli_writes_the_prediction(tmp_path):
    out = tmp_path / "check.json"
    r = _cli("check", "--duration", "0.5", "--load-distribution", "min-norm", "--json", str(out))
    assert r.returncode == 0, r.stderr
    data = json.loads(out.read_text())
    assert data == json.loads(r.stdout)
    assert data["torque_feasible"] is True and data["instants"] == 500


@pytest.mark.parametrize(
    "flags",
    [
        ["--rate", "abc"],
        ["--load-distribution", "squeeze"],
        ["--arm", "nope"],
        ["--ft-filter", "600"],
        ["--trajectory", "/nonexistent.json"],
    ],
)
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_check_answers_bad_flags_as_simulate_does(flags, tmp_path):
    out = tmp_path / "x.json"
    a = _cli("check", *flags, "--json", str(out))
    b = _cli("simulate", *flags, "--json", str(out))
    assert a.returncode == b.returncode == 2
    assert a.stderr == b.stderr and a.stderr.count("\n") == 1 and "Traceback" not in a.stderr
    assert not out.exists()


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_check_of_an_unreachable_trajectory_gives_the_reachability_error(tmp_path):
    path = tmp_path / "far.json"
    path.write_text(json.dumps({"object": [{"t": 0}, {"t": 2, "position": [2.0, 0, 0]}]}))
    a = _cli("check", "--trajectory", str(path))
    b = _cli("simulate", "--trajectory", str(path))
    assert a.returncode == b.returncode == 2
    assert a.stderr == b.stderr and "unreachable" in a.stderr


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_simulate_prints_one_warning_line_for_an_infeasible_motion(tmp_path):
    path = tmp_path / "fast.json"
    path.write_text(json.dumps(FAST))
    r = _cli("simulate", "--arm", "panda", "--trajectory", str(path), "--duration", "0.12")
    assert r.returncode == 0, r.stderr
    lines = [x for x in r.stderr.splitlines() if x.startswith("mobicoop: warning:")]
    assert len(lines) == 1 and "velocity use" in lines[0]
    assert "Traceback" not in r.stderr and "warnings.warn" not in r.stderr
    assert json.loads(r.stdout)["velocity_feasible"] is False
    summary = [x for x in r.stderr.splitlines() if "torque use" in x and "warning" not in x]
    assert summary and "(infeasible)" in summary[0]


@pytest.mark.e2e
def test_sweep_warns_once_per_motion_before_any_case(tmp_path):
    """Two rates and two seeds of the paper scenario's equal split (1.2 of joint 5's
    rating): one warning line for the grid's one motion, then the cases."""
    out = tmp_path / "sw"
    r = _cli(
        "sweep",
        "--rates",
        "1000,500",
        "--seeds",
        "0,1",
        "--duration",
        "0.05",
        "--out",
        str(out),
        "--workers",
        "1",
    )
    assert r.returncode == 0, r.stderr
    lines = [x for x in r.stderr.splitlines() if x.startswith("mobicoop: warning:")]
    assert len(lines) == 1 and "torque use 1.19" in lines[0]  # joint 5 over the first 50 ms
    assert (out / "results.csv").is_file()
