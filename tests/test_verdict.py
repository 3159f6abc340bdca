"""Verdicts on synthetic logs: decaying vs sustained oscillations (one at the Nyquist
frequency, as the dynamic controller shows at 26 Hz), a quiet run, a short burst vs a
long one, the untracked and unstable cases, and the error vectors of a log."""

import numpy as np
import pytest

from mobicoop.exceptions import ConfigurationError
from mobicoop.record.verdict import (
    RINGING_FRACTION,
    SERIES_BOUNDS,
    SERIES_TOLERANCES,
    VERDICT_RANK,
    Tolerances,
    classify,
    error_vectors,
    ringing_component,
)

T = 1.0 / 26.0  # the dynamic controller's rate limit
N = 260  # 10 s


def _series(force):
    t = np.arange(len(force)) * T
    quiet = {k: np.zeros((len(t), 3)) for k in SERIES_TOLERANCES}
    quiet["internal_force_error"] = force
    return t, quiet


def _vec(x):
    return np.column_stack([x, 0.5 * x, np.zeros_like(x)])


def test_ringing_filter_gain():
    k = np.arange(200)
    for f_over_fs, gain in ((0.5, 1.0), (0.25, 0.25), (0.1, np.sin(np.pi * 0.1) ** 4)):
        x = np.cos(2 * np.pi * f_over_fs * k)
        r = ringing_component(x)[:, 0]
        assert np.allclose(r, gain * x[2:-2], atol=1e-12)


def test_sustained_nyquist_ringing_is_oscillatory():
    # +-10 N alternating every control instant for the whole run (the 26 Hz run: 8-14 N)
    k = np.arange(N)
    t, s = _series(_vec(10.0 * (-1.0) ** k + 0.3))
    v = classify(t, s, T, stable=True, has_desired=True)
    assert v.verdict == "oscillatory"
    assert "internal force" in v.reason
    sn = v.numbers["series"]["internal_force_error"]
    assert sn["alternation"] == pytest.approx(1.0, abs=1e-6)
    assert sn["ringing_max"] == pytest.approx(10.0 * np.sqrt(1.25), rel=1e-6)
    assert sn["nyquist_share"] > 0.98  # (N - 4) / N of the energy: the filter drops 4 samples


def test_norm_hides_nyquist_ringing_vectors_do_not():
    k = np.arange(N)
    e = _vec(10.0 * (-1.0) ** k)
    t, s = _series(np.linalg.norm(e, axis=1))  # |e| is constant
    assert classify(t, s, T, True, True).verdict == "ok"
    t, s = _series(e)
    assert classify(t, s, T, True, True).verdict == "oscillatory"


def test_decaying_nyquist_oscillation_is_ok():
    # pole at -0.6 per control instant (zeta ~ 0.16), from 30 N: over in ~ 10 instants
    k = np.arange(N)
    t, s = _series(_vec(30.0 * (-0.6) ** k))
    v = classify(t, s, T, True, True)
    assert v.verdict == "ok", v.reason
    assert v.numbers["series"]["internal_force_error"]["alternation"] == pytest.approx(0.6, abs=1e-6)


@pytest.mark.parametrize("rho, expected", [(0.999, "oscillatory"), (0.9, "ok")])
def test_mid_band_oscillation_sustained_vs_decaying(rho, expected):
    # 1 kHz, oscillation at 0.35 of the sampling rate from 20 N
    T1, n = 1e-3, 2000
    k = np.arange(n)
    x = 20.0 * rho**k * np.cos(2 * np.pi * 0.35 * k)
    t = k * T1
    s = {"internal_force_error": _vec(x), "object_position_error": np.zeros((n, 3))}
    assert classify(t, s, T1, True, True).verdict == expected


def test_short_burst_ok_long_burst_oscillatory():
    # a 4 N Nyquist burst: 0.1 s is a transient, 1 s is not (the kinematic 184 Hz run)
    T1 = 1.0 / 184.0
    k = np.arange(int(10 / T1))
    for length, expected in ((0.1, "ok"), (1.0, "oscillatory")):
        burst = (k * T1 > 5.0) & (k * T1 < 5.0 + length)
        x = np.where(burst, 4.0 * (-1.0) ** k, 0.0)
        t = k * T1
        assert classify(t, {"internal_force_error": _vec(x)}, T1, True, True).verdict == expected


def test_quiet_run_and_smooth_tracking_error_are_ok():
    # a 2 cm smooth tracking error and a 9 N cold-start transient decaying in 20 ms at 1 kHz
    T1 = 1e-3
    t = np.arange(10000) * T1
    s = {k: np.zeros((len(t), 3)) for k in SERIES_TOLERANCES}
    s["object_position_error"] = _vec(0.02 * np.sin(2 * np.pi * 0.2 * t))
    s["internal_force_error"] = _vec(9.0 * np.exp(-t / 0.02))
    v = classify(t, s, T1, True, True)
    assert v.verdict == "ok" and v.reason == ""
    thr = RINGING_FRACTION * SERIES_TOLERANCES["object_position_error"]
    assert v.numbers["series"]["object_position_error"]["ringing_max"] < 1e-3 * thr


def test_untracked_and_unstable():
    k = np.arange(N)
    t, s = _series(_vec(10.0 * (-1.0) ** k))
    assert classify(t, s, T, True, has_desired=False).verdict == "untracked"
    assert classify(t, {}, T, True, has_desired=False).verdict == "untracked"
    assert classify(t, s, T, stable=False, has_desired=True).verdict == "unstable"
    # leaving the bounds before anything was logged (while settling) is unstable, not untracked
    v = classify(t[:0], {}, T, stable=False, has_desired=False, reason="while settling: boom")
    assert (v.verdict, v.stability, v.performance) == ("unstable", "unstable", None)
    assert "while settling" in v.reason
    s["internal_force_error"] = s["internal_force_error"].copy()
    s["internal_force_error"][5, 0] = np.inf
    assert classify(t, s, T, True, True).verdict == "unstable"


def test_bad_inputs():
    t = np.arange(10) * T
    with pytest.raises(ConfigurationError, match="valid"):
        classify(t, {"nope": np.zeros(10)}, T, True, True)
    with pytest.raises(ConfigurationError, match="period_s"):
        classify(t, {}, 0.0, True, True)
    with pytest.raises(ConfigurationError, match="samples"):
        classify(t, {"internal_force_error": np.zeros(9)}, T, True, True)


def test_error_vectors_norms_match_a_log():
    rng = np.random.default_rng(0)
    n = 5
    from scipy.spatial.transform import Rotation

    R = Rotation.random(n, random_state=1)
    dR = Rotation.from_rotvec(0.1 * rng.standard_normal((n, 3)))
    A = {
        "object_pose": np.hstack([rng.standard_normal((n, 3)), R.as_quat()]),
        "object_position_des": rng.standard_normal((n, 3)),
        "object_rotation_des": (dR * R).as_matrix(),
        "platform_pose": rng.standard_normal((n, 3)),
        "platform_pose_des": rng.standard_normal((n, 3)),
        "internal_wrench": rng.standard_normal((n, 6)),
        "internal_wrench_des": rng.standard_normal((n, 6)),
    }
    e = error_vectors(A)
    assert np.allclose(e["object_position_error"], A["object_position_des"] - A["object_pose"][:, :3])
    assert np.allclose(e["object_orientation_error"], dR.as_rotvec(), atol=1e-12)
    dyaw = A["platform_pose_des"][:, 2] - A["platform_pose"][:, 2]
    assert np.allclose(np.cos(e["platform_yaw_error"][:, 0]), np.cos(dyaw))
    assert np.all(np.abs(e["platform_yaw_error"]) <= np.pi)
    ew = A["internal_wrench_des"] - A["internal_wrench"]
    assert np.allclose(e["internal_force_error"], ew[:, :3])
    assert np.allclose(e["internal_moment_error"], ew[:, 3:])


def test_bounds_of_matches_the_simulator_defaults():
    from mobicoop.record.verdict import bounds_of
    from mobicoop.sim.simulator import StabilityBounds

    assert bounds_of(StabilityBounds()) == SERIES_BOUNDS


# ------------------------------------------------------------------ two judgements
def test_performance_names_the_series_and_the_ratio():
    # a 28 N squeeze error held for the whole run: within 100 N, out of a 20 N tolerance
    k = np.arange(N)
    t, s = _series(_vec(np.full(len(k), 28.0 / np.sqrt(1.25))))
    v = classify(t, s, T, True, True)
    assert (v.verdict, v.stability) == ("ok", "stable")
    assert v.performance["within"] and v.performance["worst"] == "internal_force_error"
    assert v.performance["ratio"] == pytest.approx(0.28, rel=1e-9)
    v = classify(t, s, T, True, True, Tolerances(internal_force_N=20.0))
    assert (v.verdict, v.stability) == ("out-of-tolerance", "stable")
    assert not v.performance["within"]
    assert v.performance["ratio"] == pytest.approx(1.4, rel=1e-9)
    assert "internal force error" in v.reason and "1.4 x" in v.reason
    # a mapping works the same, and a bad one is refused naming the valid fields
    assert classify(t, s, T, True, True, {"internal_force_error": 20.0}).verdict == "out-of-tolerance"
    with pytest.raises(ConfigurationError, match="internal_force_N"):
        classify(t, s, T, True, True, {"force": 20.0})
    with pytest.raises(ConfigurationError, match="> 0"):
        Tolerances(internal_force_N=-1.0)


def test_sluggish_but_stable_is_out_of_tolerance_not_unstable():
    # a smooth 0.3 rad orientation lag (omega_n = 1.5 rad/s): beyond 0.2 rad, far inside 1 rad
    T1 = 1e-3
    t = np.arange(5000) * T1
    lag = 0.3 * (1.0 - np.exp(-1.5 * t))
    s = {"object_orientation_error": np.column_stack([0 * t, 0 * t, lag])}
    v = classify(t, s, T1, True, True)
    assert (v.verdict, v.stability) == ("out-of-tolerance", "stable")
    assert v.performance["worst"] == "object_orientation_error"
    assert v.performance["value"] == pytest.approx(lag.max())
    assert SERIES_BOUNDS["object_orientation_error"] > lag.max()  # the divergence bound is not left


def test_verdict_rank_puts_unstable_worst():
    order = sorted(VERDICT_RANK, key=VERDICT_RANK.get)
    assert order[:5] == ["unstable", "growing", "oscillatory", "slipped", "out-of-tolerance"]
    assert order[-1] == "ok"


# ------------------------------------------------------------------ growth
def test_doubling_oscillation_inside_the_bound_is_growing():
    # 20 Hz at 1 kHz doubling every 50 ms up to 60 N: inside the 100 N tolerance all along
    T1 = 1e-3
    t = np.arange(1000) * T1
    x = 60.0 * 2.0 ** ((t - t[-1]) / 0.05) * np.cos(2 * np.pi * 20.0 * t)
    v = classify(t, {"internal_force_error": _vec(x / np.sqrt(1.25))}, T1, True, True)
    assert (v.verdict, v.stability) == ("growing", "growing"), v.reason
    g = v.numbers["series"]["internal_force_error"]["growth"]
    assert g["doubling_s"] == pytest.approx(0.05, rel=0.05)
    assert g["rate_per_s"] == pytest.approx(np.log(2) / 0.05, rel=0.05)
    assert "doubling every 0.0" in v.reason and "1/s" in v.reason
    assert v.performance["within"]  # within tolerance, still not ok


@pytest.mark.parametrize("rho, expected", [(1.0, "oscillatory"), (0.995, "oscillatory"), (0.95, "ok")])
def test_decaying_or_steady_ringing_is_not_growing(rho, expected):
    # a Nyquist mode at 26 Hz from 10 N: steady, decaying slowly (above 2 N for the whole
    # run), decaying fast (above 2 N for 31 periods)
    k = np.arange(N)
    t, s = _series(_vec(10.0 * rho**k * (-1.0) ** k))
    v = classify(t, s, T, True, True)
    assert not v.numbers["series"]["internal_force_error"]["growth"]["growing"]
    assert (v.verdict, v.stability) == (expected, "stable" if expected == "ok" else expected), v.reason


def test_growing_joint_velocity_is_judged():
    # the arms' joint velocities (over their limits) ringing up, errors quiet
    k = np.arange(N)
    jv = np.column_stack([1e-4 * 1.02**k * (-1.0) ** k, np.zeros(N)])
    t, s = _series(np.zeros((N, 3)))
    v = classify(t, s, T, True, True, joint_velocity=jv)
    assert v.verdict == "growing" and "joint velocities" in v.reason
    assert classify(t, s, T, True, True, joint_velocity=0 * jv).verdict == "ok"
    # a growing joint mode of a run without desired values is growing, not untracked
    assert classify(t, {}, T, True, False, joint_velocity=jv).verdict == "growing"


def test_growth_below_the_floor_is_not_judged():
    k = np.arange(N)
    t, s = _series(_vec(1e-9 * 1.02**k * (-1.0) ** k))
    v = classify(t, s, T, True, True)
    assert v.verdict == "ok"
    g = v.numbers["series"]["internal_force_error"]["growth"]
    assert g["rate_per_s"] > 0 and not g["growing"] and g["end"] < g["floor"]


# ------------------------------------------------------------------ rate consistency
@pytest.mark.parametrize("pole", [-0.9, -0.99, -1.02, 0.5])
def test_same_pole_sequence_same_verdict_at_28_hz_and_1_khz(pole):
    k = np.arange(600)
    x = _vec((30.0 if abs(pole) < 1 else 0.01) * pole**k)
    out = set()
    for rate in (28.0, 1000.0):
        T1 = 1.0 / rate
        out.add(classify(k * T1, {"internal_force_error": x}, T1, True, True).verdict)
    assert len(out) == 1, out
    expected = {-0.9: "ok", -0.99: "oscillatory", -1.02: "growing", 0.5: "ok"}[pole]
    assert out == {expected}


def test_single_spike_at_28_hz_is_not_oscillatory():
    T1 = 1.0 / 28.0
    x = np.zeros(280)
    x[140] = 11.0
    v = classify(np.arange(280) * T1, {"internal_force_error": _vec(x / np.sqrt(1.25))}, T1, True, True)
    assert v.verdict == "ok", v.reason
    assert v.numbers["series"]["internal_force_error"]["ringing_max"] > 0


def test_slow_oscillation_same_verdict_at_28_hz_and_1_khz():
    # 2 Hz, 4 cm on the object's position: a tracking error at both rates, within 5 cm
    out = []
    for rate in (28.0, 1000.0):
        t = np.arange(int(10 * rate)) / rate
        x = np.column_stack([0.04 * np.sin(2 * np.pi * 2.0 * t), 0 * t, 0 * t])
        out.append(classify(t, {"object_position_error": x}, 1.0 / rate, True, True).verdict)
    assert out == ["ok", "ok"]
