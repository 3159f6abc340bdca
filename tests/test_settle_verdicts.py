"""Settled starts at every rate and the verdicts of whole runs: the default settle is a
number of control periods (at least 0.2 s), a run that diverges while settling is
unstable (not untracked), a cold start is reported as such, and tolerances set through
run_scenario reach the verdict."""

import numpy as np
import pytest

import mobicoop
from mobicoop.exceptions import ConfigurationError
from mobicoop.record.verdict import classify_result
from mobicoop.scenario import SETTLE_MIN_S, SETTLE_PERIODS, ScenarioConfig, default_settle_s


def test_default_settle_is_periods_and_seconds():
    assert default_settle_s(1000.0) == SETTLE_MIN_S == 0.2
    assert default_settle_s(26.0) == pytest.approx(SETTLE_PERIODS / 26.0)
    assert ScenarioConfig(rate_hz=25.0).settle_used_s == pytest.approx(2.0)
    assert ScenarioConfig(rate_hz=25.0, settle_s=0).settle_used_s == 0
    assert ScenarioConfig(settle_s="converged").settle_used_s == "converged"


def test_default_settle_is_the_settle_used_and_cold_start_is_reported():
    r = mobicoop.run_scenario(rate_hz=100.0, duration_s=0.1)
    m = r.metrics()
    assert m["settle_s"] == pytest.approx(0.5) and r.metadata["settle_default"]
    assert m["cold_start"] is False and m["failed_while_settling"] is False
    cold = mobicoop.run_scenario(rate_hz=100.0, duration_s=0.1, settle_s=0).metrics()
    assert cold["settle_s"] == 0.0 and cold["cold_start"] is True


def test_divergence_while_settling_is_unstable():
    # PUMAs at ±30 %, 24 Hz (below the ~25 Hz sampled-data boundary): the default
    # settle (50 periods, 2.08 s) leaves the divergence bounds before t = 0
    r = mobicoop.run_scenario(inertia_error=0.3, rate_hz=24.0, duration_s=1.0)
    m = r.metrics()
    assert not r.stable and len(r.t) == 0
    assert (m["verdict"], m["stability"]) == ("unstable", "unstable")
    assert "while settling" in m["reason"] and "while settling" in m["verdict_reason"]
    assert m["failed_while_settling"] is True and m["performance"] is None


def test_ur5_at_25_hz_after_2_s_settle_is_unstable():
    # it left the former 100 N bound while settling; it leaves the 1000 N divergence
    # bound within the 4 s run
    r = mobicoop.run_scenario(arm="ur5", inertia_error=0.3, rate_hz=25.0, settle_s=2.0, duration_s=4.0)
    assert (r.verdict, r.stability) == ("unstable", "unstable"), r.metrics()["verdict_reason"]
    assert r.metrics()["performance"]["within"] is False


def test_tolerances_reach_the_verdict():
    kw = dict(inertia_error=0.3, duration_s=0.5)
    r = mobicoop.run_scenario(**kw)
    assert r.verdict == "ok" and r.performance["within"]
    worst = r.performance["worst"]
    tight = {
        "object_position_error": "object_position_m",
        "object_orientation_error": "object_orientation_rad",
        "platform_position_error": "platform_position_m",
        "platform_yaw_error": "platform_yaw_rad",
        "internal_force_error": "internal_force_N",
        "internal_moment_error": "internal_moment_Nm",
    }[worst]
    r2 = mobicoop.run_scenario(tolerances={tight: 0.5 * r.performance["value"]}, **kw)
    m = r2.metrics()
    assert (m["verdict"], m["stability"]) == ("out-of-tolerance", "stable")
    assert m["performance"]["ratio"] == pytest.approx(2.0, rel=1e-9)
    assert m["tolerances"][tight] == pytest.approx(0.5 * r.performance["value"])
    assert np.array_equal(r.q, r2.q)  # the tolerances judge, they do not change the run
    with pytest.raises(ConfigurationError, match="valid"):
        ScenarioConfig(tolerances={"force": 1.0})


def test_cli_tolerance_flag(tmp_path, capsys):
    from mobicoop.cli import main

    js = tmp_path / "m.json"
    args = ["simulate", "--duration", "0.2", "--inertia-error", "0.3", "--json", str(js)]
    assert main([*args, "--tolerance", "internal_force_N=0.001"]) == 0
    import json

    m = json.loads(js.read_text())
    assert m["verdict"] == "out-of-tolerance" and m["performance"]["worst"] == "internal_force_error"
    assert m["tolerances"]["internal_force_N"] == 0.001 and m["settle_s"] == pytest.approx(0.2)
    capsys.readouterr()  # the good run's output (metrics, feasibility warning and summary)
    bad = tmp_path / "bad.json"
    for flag in ("force=1", "internal_force_N=-1", "force"):
        try:  # argparse exits, a refused value returns the status
            code = main(["simulate", "--duration", "0.2", "--json", str(bad), "--tolerance", flag])
        except SystemExit as e:
            code = e.code
        assert code == 2, flag
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("mobicoop: error:") and "Traceback" not in err[0]
        assert not bad.exists()


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_two_pandas_at_26_hz_are_not_ok():
    # ±30 %, 2 s settle, 10 s: bounded and within tolerance, but the joint (null-space)
    # oscillation grows (measured from outside: x10 from t = 2 to 10 s)
    r = mobicoop.run_scenario(
        arm="panda",
        inertia_error=0.3,
        rate_hz=26.0,
        settle_s=2.0,
        duration_s=10.0,
        load_distribution="non-squeezing",
    )
    m = r.metrics()
    assert r.stable and m["performance"]["within"]
    assert (m["verdict"], m["stability"]) == ("growing", "growing"), m["verdict_reason"]
    assert "doubling every" in m["verdict_reason"]
    g = classify_result(r).numbers["series"]["joint_velocity_normalised"]["growth"]
    assert g["growing"] and 1.0 < g["doubling_s"] < 4.0


@pytest.mark.parametrize("controller", ["dynamic", "kinematic"])
def test_paper_runs_at_1_khz_are_not_growing(controller):
    r = mobicoop.run_scenario(controller=controller, inertia_error=0.3, duration_s=3.0)
    v = classify_result(r)
    assert (v.verdict, v.stability) == ("ok", "stable"), v.reason
    for k, sn in v.numbers["series"].items():
        assert not sn["growth"]["growing"], k
