"""The sampled-data analysis against simulation: at frozen poses of the paper scenario
(±30 % inertia errors, seed 0) the closed-loop map's poles say ok / not ok at two rates
per controller, and short simulations at those rates agree (verdict of the log)."""

import numpy as np
import pytest

from mobicoop.model.model_errors import perturbed_model
from mobicoop.record.verdict import classify_result
from mobicoop.scenario import ScenarioConfig, default_system, make_trajectory, run_scenario
from mobicoop.studies.analysis import (
    FrozenTrajectory,
    closed_loop_jacobian,
    controller_factory,
    equilibrium,
    poles,
    pose_min_rate,
)


@pytest.fixture(scope="module")
def system():
    return default_system()


def _verdict(**kw):
    return classify_result(run_scenario(ScenarioConfig(inertia_error=0.3, **kw))).verdict


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_frozen_trajectory_holds_the_pose(system):
    traj = make_trajectory(system)
    fr = FrozenTrajectory(traj, 3.0)
    d, h = traj.sample(3.0), fr.sampler(0.01)(17.0)
    assert np.allclose(h.object_position, d.object_position)
    assert np.allclose(h.object_rotation, d.object_rotation)
    assert np.allclose(h.platform_pose, d.platform_pose)
    assert not np.any(h.object_velocity) and not np.any(h.platform_acceleration)
    obj, R, pl, _ = fr.packed_sampler(0.01)(5.0)
    assert np.allclose(obj[:3], d.object_position) and not np.any(obj[3:])


@pytest.fixture(scope="module")
def dynamic_start(system):
    mk = controller_factory("dynamic", perturbed_model(system, 0.3, 0)[0])
    return mk, equilibrium(system, make_trajectory(system), 0.0, mk, settle_s=0.5)


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_dynamic_poles_at_two_rates_match_simulation(system, dynamic_start):
    mk, pose = dynamic_start
    assert pose.residual < 1e-6  # settled: the linearisation point is an equilibrium
    low = poles(closed_loop_jacobian(pose, mk, 24.0), 24.0)
    high = poles(closed_loop_jacobian(pose, mk, 35.0), 35.0)
    # 24 Hz: a real pole beyond -1 (the integral servo's and the motion servo's sampled
    # modes meet on the negative axis); 35 Hz: inside, damped
    assert not low.ok and low.spectral_radius > 1.05
    assert low.dominant[0][0].real < -1.0
    assert high.ok and high.spectral_radius < 0.95 and high.zeta_min > 0.1
    assert _verdict(controller="dynamic", rate_hz=24.0, duration_s=2.0) != "ok"
    assert _verdict(controller="dynamic", rate_hz=35.0, duration_s=2.0) == "ok"


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_dynamic_pose_limit_within_20_percent_of_simulation(dynamic_start):
    mk, pose = dynamic_start
    r = pose_min_rate(pose, mk, (20.0, 40.0), rel_resolution=0.02)
    # simulated boundary of verdict ok (10 s, seed 0): ok at 28 Hz, oscillatory at 26 Hz
    assert 26.0 / 1.2 <= r["min_rate_hz"] <= 28.0 * 1.2


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_spectral_boundary_and_damping_margin_reported_apart(dynamic_start):
    mk, pose = dynamic_start
    r = pose_min_rate(pose, mk, (20.0, 40.0), rel_resolution=0.02)
    # rho < 1 alone is a weaker demand than rho < 1 with zeta >= 0.05: a lower rate
    assert r["rho_min_rate_hz"] is not None and r["rho_min_rate_hz"] <= r["min_rate_hz"]
    assert r["zeta_min_at_min_rate"] >= 0.05
    ev = {e["rate_hz"]: e for e in r["evaluated"]}
    assert ev[r["rho_min_rate_hz"]]["spectral_radius"] < 1.0
    assert ev[r["rho_not_ok_rate_hz"]]["spectral_radius"] >= 1.0


def test_prediction_builds_the_runs_own_controller(system):
    model = perturbed_model(system, 0.3, 0)[0]
    traj = make_trajectory(system)
    for dist in ("equal", "min-norm"):
        ctrl = controller_factory("dynamic", model, load_distribution=dist, gains={"integral": 30.0})(
            system, traj
        )
        assert ctrl.load_distribution_name == dist and ctrl.gains.integral == 30.0
    with pytest.raises(Exception, match="valid"):
        controller_factory("dynamic", model, load_distribution="nope")


@pytest.mark.e2e
def test_kinematic_poles_at_two_rates_match_simulation(system):
    # the worst pose of the quarter-speed run (t = 19 s): fixed start-pose gains
    mk = controller_factory("kinematic", perturbed_model(system, 0.3, 0)[0])
    traj = make_trajectory(system, None, 0.25)
    pose = equilibrium(system, traj, 19.0, mk)
    low = poles(closed_loop_jacobian(pose, mk, 150.0), 150.0)
    high = poles(closed_loop_jacobian(pose, mk, 250.0), 250.0)
    assert not low.ok and low.spectral_radius > 1.0
    assert high.ok
    assert _verdict(controller="kinematic", rate_hz=150.0, speed=0.25, duration_s=22.0) != "ok"
    assert _verdict(controller="kinematic", rate_hz=250.0, speed=0.25, duration_s=22.0) == "ok"


@pytest.mark.e2e
def test_kinematic_predicted_limit_within_20_percent_of_simulation(system):
    """Frozen poses around the worst one of the quarter-speed run, one refinement round;
    the simulated boundary of verdict ok (40 s, seed 0, bisection at 2 Hz) is 186 Hz
    (184 Hz oscillatory)."""
    from mobicoop.studies.analysis import predicted_min_rate

    r = predicted_min_rate(
        "kinematic",
        system=system,
        speed=0.25,
        times_s=[16.0, 22.0],
        refine=1,
        rate_range=(100.0, 400.0),
        rel_resolution=0.02,
    )
    ts = [p["t_s"] for p in r["poses"]]
    assert ts == [16.0, 19.0, 22.0]  # refinement stays inside the given span
    assert r["worst_t_s"] == 19.0  # the pose the independent analysis found (19.25 s)
    assert 186.0 / 1.2 <= r["min_rate_hz"] <= 186.0 * 1.2


# ---------------------------------------------------------------- the fast scenario
def _fast_path():
    from importlib import resources

    return str(resources.files("mobicoop") / "data" / "fast_scenario.json")


def test_fast_scenario_is_dynamic(system):
    traj = make_trajectory(system, _fast_path())  # reachability-checked
    d = traj.sample_many(np.linspace(0.0, traj.duration, 4001))
    lin = np.linalg.norm(d.object_acceleration[:, :3], axis=1).max()
    ang = np.linalg.norm(d.object_acceleration[:, 3:], axis=1).max()
    speed = np.linalg.norm(d.platform_rates[:, :2], axis=1).max()
    # measured: 1.206 m/s^2, 3.014 rad/s^2, 0.625 m/s (the paper scenario: 0.096 m/s^2)
    assert lin >= 1.0 and ang >= 2.0 and speed >= 0.5
    assert lin == pytest.approx(1.206, abs=0.01) and ang == pytest.approx(3.014, abs=0.01)


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_fast_scenario_torque_use(system):
    """Dynamic controller, exact model, 1 kHz, the report's equal split: tracked, but
    joint 5 needs ~1.3 x its URDF effort (the equal split's bending moment; 1.2 at rest).
    The same motion with the minimum-norm split of the same object wrench (f' = W^+ W f_h,
    tau' = tau + J^T (f' - f_h), a check-only twin of that distribution) stays within
    every effort limit (~0.65 at joint 5); the platform needs < 100 N, 30 N m."""
    import pinocchio as pin

    res = run_scenario(ScenarioConfig(controller="dynamic", trajectory=_fast_path()))
    assert classify_result(res).verdict == "ok"
    m = system.model
    A = res.arrays
    lim = np.asarray(m.effortLimit)
    arms = np.isfinite(lim)
    use_equal = (np.abs(A["tau"][:, arms]) / lim[arms]).max(axis=0)
    assert 1.2 < use_equal.max() < 1.45
    plat = np.abs(A["tau"][:, system.v_platform]).max(axis=0)
    assert plat[0] < 100 and plat[1] < 100 and plat[2] < 30
    data = m.createData()
    use_min = np.zeros(arms.sum())
    L = system.n_arms
    for k in range(0, len(A["t"]), 10):
        q, f = A["q"][k], A["f_h"][k].reshape(-1)
        pin.computeJointJacobians(m, data, q)
        pin.updateFramePlacements(m, data)
        pc = data.oMi[system.object_joint_id].translation
        W = np.zeros((6, 6 * L))
        J = np.zeros((6 * L, m.nv))
        for i in range(L):
            W[:, 6 * i : 6 * i + 6] = np.eye(6)
            W[3:, 6 * i : 6 * i + 3] = pin.skew(data.oMf[system.object_grasp_ids[i]].translation - pc)
            J[6 * i : 6 * i + 6] = pin.getFrameJacobian(
                m, data, system.arm_grasp_ids[i], pin.LOCAL_WORLD_ALIGNED
            )
        tau = A["tau"][k] + J.T @ (np.linalg.pinv(W) @ (W @ f) - f)
        use_min = np.maximum(use_min, np.abs(tau[arms]) / lim[arms])
    assert use_min.max() < 0.8
