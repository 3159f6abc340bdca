"""The report's controllers on the paper scenario (targets of the controller issue)."""

import numpy as np
import pytest

import mobicoop
from mobicoop.controllers.dynamic import DynamicHybridController
from mobicoop.controllers.pinv import PseudoInverseController
from mobicoop.model.state import compute_state
from mobicoop.scenario import make_trajectory


@pytest.fixture(scope="module")
def traj(system):
    return make_trajectory(system)


def test_decomposition_equals_brute_force_least_squares(system, traj, rng):
    import pinocchio as pin

    ctrl = DynamicHybridController(system, traj)
    for t in (0.5, 3.0, 6.2):
        q = pin.integrate(system.model, system.q0, 0.05 * rng.standard_normal(system.nv))
        v = 0.3 * rng.standard_normal(system.nv)
        st = compute_state(system, system.model, system.model.createData(), q, v)
        d = traj.sample(t)
        vdot_b = ctrl.platform_acceleration(st, d)
        a_b = ctrl.object_acceleration(st, d)
        a_h = mobicoop.kernels.grasp.grasp_accelerations(a_b, st.object_velocity[3:], st.s)
        th = ctrl.joint_accelerations(st, vdot_b, a_h)
        # brute force: J th = a_h - drift and platform rows = vdot_b, one least-squares solve
        A = np.vstack([st.J, np.eye(3, system.nv_robot)])
        b = np.concatenate([a_h - st.drift, vdot_b])
        th_ls = np.linalg.lstsq(A, b, rcond=None)[0]
        assert np.max(np.abs(th - th_ls)) <= 1e-8 * (1 + np.max(np.abs(th_ls)))
        tau = st.M @ th + st.h
        tau_ls = st.M @ th_ls + st.h
        assert np.max(np.abs(tau - tau_ls)) <= 1e-8 * (1 + np.max(np.abs(tau_ls)))
        # the pseudo-inverse baseline satisfies the same grasp equations
        th_p = PseudoInverseController(system, traj).joint_accelerations(st, vdot_b, a_h)
        np.testing.assert_allclose(st.J @ th_p, a_h - st.drift, atol=1e-8)


def test_trajectory_derivatives_by_finite_differences(traj):
    import pinocchio as pin

    h = 1e-5
    for t in (1.0, 4.3, 8.8):
        s0, sp, sm = traj.sample(t), traj.sample(t + h), traj.sample(t - h)
        np.testing.assert_allclose(
            (sp.object_position - sm.object_position) / (2 * h), s0.object_velocity[:3], atol=1e-7
        )
        omega = pin.log3(sp.object_rotation @ sm.object_rotation.T) / (2 * h)
        np.testing.assert_allclose(omega, s0.object_velocity[3:], atol=1e-7)
        np.testing.assert_allclose(
            (sp.object_velocity - sm.object_velocity) / (2 * h), s0.object_acceleration, atol=1e-5
        )
        np.testing.assert_allclose(
            (sp.platform_rates - sm.platform_rates) / (2 * h), s0.platform_acceleration, atol=1e-6
        )
    end = traj.sample(traj.duration)
    assert np.allclose(end.object_velocity, 0) and np.allclose(end.platform_rates, 0)
    start = traj.sample(0.0)
    assert np.allclose(start.object_acceleration, 0)


def run(**kw):
    res = mobicoop.run_scenario(**kw)
    return res, res.metrics()


def test_dynamic_exact_model(system):
    res, m = run(controller="dynamic")
    assert m["stable"]
    assert m["object_position_error_max_m"] <= 0.5e-3
    assert m["object_orientation_error_max_rad"] <= 1e-3
    assert m["platform_position_error_max_m"] <= 0.5e-3
    assert m["platform_yaw_error_max_rad"] <= 1e-3
    assert m["internal_force_error_max_N"] <= 1.0
    assert m["grasp_gap_max"] <= 1e-8
    assert m["sim_time_s"] == pytest.approx(10.0)


def test_dynamic_30_percent_errors(system):
    res, m = run(controller="dynamic", inertia_error=0.3)
    assert m["stable"]
    assert m["object_position_error_max_m"] <= 5e-3
    assert m["object_orientation_error_max_rad"] <= 10e-3
    assert m["internal_force_error_max_N"] <= 10.0
    assert m["internal_moment_error_max_Nm"] <= 2.0
    assert m["grasp_gap_max"] <= 1e-8


@pytest.mark.parametrize(
    "kw", [dict(inertia_error=0.5, rate_hz=1000.0), dict(inertia_error=0.3, rate_hz=120.0)]
)
@pytest.mark.e2e
def test_report_stability_claims_dynamic(kw):
    assert run(controller="dynamic", **kw)[1]["stable"]


@pytest.mark.e2e
def test_kinematic_quarter_speed():
    res, m = run(controller="kinematic", speed=0.25, inertia_error=0.3)
    assert m["stable"]
    assert m["object_position_error_max_m"] <= 2e-2
    assert m["internal_force_error_max_N"] <= 10.0
    assert m["sim_time_s"] == pytest.approx(40.0)


@pytest.mark.e2e
def test_kinematic_stable_at_200_hz():
    assert run(controller="kinematic", speed=0.25, inertia_error=0.3, rate_hz=200.0)[1]["stable"]


@pytest.mark.parametrize("controller", ["dynamic", "kinematic"])
def test_far_too_low_rate_is_unstable(controller):
    m = run(controller=controller, rate_hz=5.0)[1]
    assert not m["stable"] and m["reason"] and "fail_time_s" in m
    assert all(np.isfinite(v) for k, v in m.items() if isinstance(v, float))


@pytest.mark.e2e
def test_euler_orientation_servo_tracks():
    # the object frame starts at Z-X-Z gamma = 90 deg, and the scenario keeps it near there
    m = run(controller="dynamic", orientation="euler", inertia_error=0.3)[1]
    assert m["stable"] and m["object_orientation_error_max_rad"] <= 10e-3


def test_bad_configuration():
    with pytest.raises(mobicoop.ConfigurationError, match="valid choices"):
        mobicoop.ScenarioConfig(controller="fuzzy")
    with pytest.raises(mobicoop.ConfigurationError, match="speed"):
        mobicoop.ScenarioConfig(speed=0)
    with pytest.raises(mobicoop.ConfigurationError, match="orientation"):
        mobicoop.ScenarioConfig(orientation="quaternion")


@pytest.mark.e2e
def test_halving_the_physics_step_changes_motion_metrics_by_less_than_one_percent():
    # measured: position/orientation/platform metrics change by < 0.5 %; the internal-wrench
    # residuals (0.07 N, 0.03 N m, themselves discretisation effects) change by 2.6 / 4.2 %
    a = run(controller="dynamic", inertia_error=0.3, max_step=1e-3)[1]
    b = run(controller="dynamic", inertia_error=0.3, max_step=5e-4)[1]
    for key in (
        "object_position_error_max_m",
        "object_position_error_rms_m",
        "object_orientation_error_max_rad",
        "platform_position_error_max_m",
        "platform_yaw_error_max_rad",
    ):
        assert abs(a[key] - b[key]) <= 0.01 * b[key], key


@pytest.mark.parametrize("speed", [1.0, 0.25])
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_vectorized_trajectory_samples_equal_scalar_ones(system, speed):
    tr = make_trajectory(system, None, speed)
    ts = np.linspace(-0.5, tr.duration + 0.5, 301)
    grid = tr.sample_many(ts)
    for i, t in enumerate(ts):
        one = tr.sample(float(t))
        for name, a, b in zip(one._fields, one, grid, strict=True):
            # accelerations carry the central difference of the SO(3) Jacobian (~1e-10)
            tol = 1e-9 if name == "object_acceleration" else 1e-12
            np.testing.assert_allclose(b[i], a, rtol=0, atol=tol, err_msg=name)
    at = tr.sampler(1e-3)
    for t in (0.0, 0.5, 3.217, tr.duration, tr.duration + 1.0):
        for a, b in zip(at(t), tr.sample(t), strict=True):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-9)
