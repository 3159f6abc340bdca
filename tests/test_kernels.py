"""The compiled kernels against their references (Pinocchio and the NumPy formulas).

Every hot-path formula exists twice: the readable NumPy / Pinocchio form and the compiled
twin in :mod:`mobicoop.kernels`. Tolerances: 1e-12 absolute on unit-scale quantities
(rotations, Jacobians, placements), 1e-11 relative on torques and wrenches; the two
differ only by the order of floating-point operations.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from mobicoop import kernels
from mobicoop.controllers.dynamic import DynamicHybridController
from mobicoop.controllers.kinematic import KinematicHybridController
from mobicoop.controllers.pinv import PseudoInverseController
from mobicoop.model_errors import perturbed_model
from mobicoop.scenario import default_system, make_trajectory
from mobicoop.sensors import FTSensors, FTSensorSpec
from mobicoop.simulator import Simulator, _Log
from mobicoop.system import load_system
from mobicoop.trajectory import load_trajectory, paper_scenario_path


def _random_state(system, rng, spread=0.3):
    m = system.model
    q = pin.integrate(m, system.q0, spread * rng.standard_normal(m.nv))
    return q, rng.standard_normal(m.nv)


@pytest.fixture(scope="module")
def sys2():
    return default_system()


@pytest.fixture(scope="module", params=[("puma560", 1), ("puma560", 3), ("ur5", 2)])
def other_system(request):
    return load_system(*request.param)


# ----------------------------------------------------------------------------- geometry
def test_log3_log6_match_pinocchio():
    rng = np.random.default_rng(0)
    angles = [0.0, 1e-12, 1e-6, 1e-4, 0.3, 1.5, 2.5, np.pi - 1e-2, np.pi - 1e-4, np.pi]
    for t in angles:
        for _ in range(5):
            a = rng.standard_normal(3)
            a /= np.linalg.norm(a)
            R = pin.exp3(t * a)
            p = rng.standard_normal(3)
            w = kernels.log3(R)
            tol = 1e-10 if t > np.pi - 0.1 else 1e-13
            assert np.allclose(pin.exp3(w), R, atol=1e-13)
            assert np.abs(w - pin.log3(R)).max() < tol, t
            xi = kernels.log6(R, p)
            assert pin.exp6(pin.Motion(xi)).isApprox(pin.SE3(R, p), 1e-13)
            assert np.abs(xi - pin.log6(pin.SE3(R, p)).vector).max() < 1e-10


def test_quaternion_matrix_matches_pinocchio():
    rng = np.random.default_rng(1)
    for _ in range(20):
        qv = rng.standard_normal(4)
        qv /= np.linalg.norm(qv)
        R = kernels.quat_to_matrix(*qv)
        assert np.abs(R - pin.Quaternion(qv[3], *qv[:3]).matrix()).max() < 1e-15


def test_chain_placements_and_frame_jacobians_match_pinocchio(sys2, other_system):
    rng = np.random.default_rng(2)
    for system in (sys2, other_system):
        m = system.model
        d = m.createData()
        tb = kernels.grasp_tables(system)
        assert tb.chains is not None  # revolute and planar joints only
        for _ in range(4):
            q, _ = _random_state(system, rng, 1.0)
            pin.computeJointJacobians(m, d, q)
            pin.updateFramePlacements(m, d)
            H_pin = kernels.parent_placements(d, tb).copy()  # from data.oMi
            H = kernels.parent_placements(d, tb, q).copy()  # own forward kinematics
            assert np.abs(H - H_pin).max() < 1e-12
            Rg = np.array([d.oMf[f].rotation for f in system.arm_grasp_ids])
            pg = np.array([d.oMf[f].translation for f in system.arm_grasp_ids])
            cols = np.arange(m.nv)
            for local, rf in ((False, pin.LOCAL_WORLD_ALIGNED), (True, pin.LOCAL)):
                J = kernels.frame_jacobians(d.J, tb.mask, Rg, pg, cols, local)
                for i, f in enumerate(system.arm_grasp_ids):
                    assert np.abs(J[i] - pin.getFrameJacobian(m, d, f, rf)).max() < 1e-12


def test_compute_minverse_leaves_kinematics_at_q(sys2):
    """The projection reads data.J and data.oMi after computeMinverse alone."""
    m = sys2.model
    rng = np.random.default_rng(3)
    q1, _ = _random_state(sys2, rng)
    q2, _ = _random_state(sys2, rng)
    d, ref = m.createData(), m.createData()
    pin.computeJointJacobians(m, d, q1)
    pin.computeMinverse(m, d, q2)
    pin.computeJointJacobians(m, ref, q2)
    assert np.array_equal(d.J, ref.J)
    for j in range(m.njoints):
        assert np.array_equal(d.oMi[j].homogeneous, ref.oMi[j].homogeneous)


def test_cholesky_solve_and_all_finite():
    rng = np.random.default_rng(4)
    A = rng.standard_normal((12, 12))
    S = A @ A.T + np.eye(12)
    B = rng.standard_normal((12, 2))
    assert np.allclose(kernels.cholesky_solve(S, B), np.linalg.solve(S, B), rtol=1e-12,
                       atol=1e-12)
    assert np.isnan(kernels.cholesky_solve(-S, B)).all()  # not positive definite
    x = np.ones(5)
    assert kernels.all_finite(x)
    for bad in (np.nan, np.inf, -np.inf):
        y = x.copy()
        y[3] = bad
        assert not kernels.all_finite(y)


# ----------------------------------------------------------------------------- controllers
def _trajectory(system):
    if system.n_arms == 2:
        return make_trajectory(system, load_trajectory(paper_scenario_path(), 6), check=False)
    from mobicoop.bench import _trajectory_for

    return _trajectory_for(system)


@pytest.mark.parametrize("cls", [DynamicHybridController, PseudoInverseController,
                                 KinematicHybridController])
def test_compiled_controllers_match_reference(cls, sys2, other_system):
    rng = np.random.default_rng(5)
    for system in (sys2, other_system):
        traj = _trajectory(system)
        model = perturbed_model(system, 0.3, seed=1)[0]
        fast, ref = cls(system, traj, model=model), cls(system, traj, model=model)
        fast.reset(system, 1e-3)
        ref.reset(system, 1e-3)
        sim = Simulator(system)
        q, v = _random_state(system, rng, 0.05)
        for k in range(4):  # the servo integral carries over between calls
            f_h = 20 * rng.standard_normal((system.n_arms, 6))
            t = 0.3 + k * 1e-3 if k < 3 else 0.30037  # last: off the sampling grid
            meas = sim.measure(t, q, v, f_h)
            a, b = fast.compute(meas), ref.compute_reference(meas)
            scale = np.abs(b.tau).max()
            assert np.abs(a.tau - b.tau).max() < 1e-11 * scale, (cls.name, k)
            assert np.allclose(a.measured_internal_wrench, b.measured_internal_wrench,
                               rtol=1e-12, atol=1e-12)
            for x, y in zip(a.desired, b.desired, strict=True):
                assert np.allclose(x, y, rtol=0, atol=1e-12)
            assert np.allclose(fast.force_servo.integral, ref.force_servo.integral,
                               rtol=1e-12, atol=1e-15)


# ----------------------------------------------------------------------------- simulator
def test_projection_and_wrenches_match_reference(sys2, other_system):
    rng = np.random.default_rng(6)
    for system in (sys2, other_system):
        sim = Simulator(system)
        m = system.model
        q, v = sim.project_state(*_random_state(system, rng, 0.05))
        tau = 10 * rng.standard_normal(m.nv)
        tau[system.v_object] = 0.0
        _, f_h = sim.dynamics(q, v, tau)
        assert np.allclose(f_h, sim._grasp_wrenches_reference(), rtol=1e-12, atol=1e-9)
        # one Euler step away from the manifold (gap ~1e-8): the Newton branch
        q1 = pin.integrate(m, q, 2e-4 * v)
        qa, va = sim._project_step(q1, v)
        qb, vb = sim._project_step_reference(q1, v)
        assert 1e-10 < sim.grasp_errors(q1).max() < 1e-6
        assert np.abs(pin.difference(m, qa, qb)).max() < 1e-12
        assert np.abs(va - vb).max() < 1e-12 * max(1.0, np.abs(vb).max())
        assert sim.grasp_errors(qa).max() < 1e-12
        # far from the manifold: both fall back to the full projection
        q2 = pin.integrate(m, q, 1e-2 * rng.standard_normal(m.nv))
        qa, va = sim._project_step(q2, v)
        assert sim.grasp_errors(qa).max() < 1e-11


def test_measurement_matches_sensor_model(sys2):
    rng = np.random.default_rng(7)
    spec = FTSensorSpec(force_noise_N=0.5, moment_noise_Nm=0.05,
                        bias=(0.1, -0.2, 0.3, 0.01, 0.02, -0.03), seed=3)
    sim = Simulator(sys2, sensors=spec)
    m, d = sys2.model, sys2.model.createData()
    q, v = sim.project_state(*_random_state(sys2, rng, 0.05))
    q = pin.integrate(m, q, 1e-6 * rng.standard_normal(m.nv))  # a small grasp gap
    f = 30 * rng.standard_normal((2, 6))
    meas = sim._measure(0.1, q, v, f, FTSensors(2, spec))
    # reference: the NumPy sensor model with the same seed, frames from Pinocchio
    pin.framesForwardKinematics(m, d, q)
    grasp = [d.oMf[i] for i in sys2.arm_grasp_ids]
    sens = [d.oMf[i] for i in sys2.ft_sensor_ids]
    readings = FTSensors(2, spec).read(f, grasp, sens)
    assert np.allclose(meas.f_sensor, readings, rtol=1e-12, atol=1e-12)
    assert np.allclose(meas.f_h, FTSensors.to_world(readings, grasp, sens), rtol=1e-12,
                       atol=1e-12)
    assert np.allclose(sim._gap, sim.grasp_errors(q).max(axis=0), rtol=1e-9, atol=1e-16)
    R = d.oMi[sys2.object_joint_id].rotation
    vo = v[sys2.v_object]
    assert np.allclose(meas.object_velocity, np.concatenate([R @ vo[:3], R @ vo[3:]]),
                       rtol=1e-14, atol=1e-14)
    assert meas.object_pose.isApprox(d.oMi[sys2.object_joint_id], 1e-14)


def test_log_row_matches_reference(sys2):
    rng = np.random.default_rng(8)
    sim = Simulator(sys2)
    traj = _trajectory(sys2)
    ctrl = DynamicHybridController(sys2, traj)
    ctrl.reset(sys2, 1e-3)
    m = sys2.model
    logs = [_Log(3, m.nq, m.nv, 2, sys2.grasp_offsets_body, sys2.q_platform, sys2.q_object,
                 sys2.v_object) for _ in range(2)]
    for k in range(3):
        q, v = _random_state(sys2, rng, 0.05)
        f = 10 * rng.standard_normal((2, 6))
        meas = sim.measure(0.01 * k, q, v, f)
        cmd = ctrl.compute(meas)
        if k == 2:
            cmd = cmd._replace(desired=None)
        a, tau = rng.standard_normal(m.nv), rng.standard_normal(m.nv)
        gap = np.abs(rng.standard_normal(2)) * 1e-12
        args = (k, 0.01 * k, q, v, a, tau, f, meas, cmd, gap, sim._Npinv)
        logs[0].record(*args)
        logs[1].record_reference(*args)
    ra = logs[0].result(3, sys2, True, "", None, 0.0, {})
    rb = logs[1].result(3, sys2, True, "", None, 0.0, {})
    for key, val in rb.arrays.items():
        assert np.allclose(ra.arrays[key], val, rtol=1e-12, atol=1e-13, equal_nan=True), key
    assert ra.arrays["object_position_error"][2] == 0.0  # no desired value: no error


# ----------------------------------------------------------------------------- boundaries
def test_compiled_paths_reject_bad_shapes_with_clear_errors(sys2):
    from mobicoop.controllers.base import Command, Desired
    from mobicoop.exceptions import ConfigurationError, MobicoopError, SimulationError

    sim = Simulator(sys2)
    ctrl = DynamicHybridController(sys2, _trajectory(sys2))
    meas = sim.measure(0.0, sys2.q0, np.zeros(sys2.nv), np.zeros((2, 6)))
    bad = meas.__class__(**{**meas.__dict__, "f_h": np.zeros((3, 6))})
    with pytest.raises(ConfigurationError, match=r"shape \(2, 6\), got \(3, 6\)"):
        ctrl.compute(bad)
    ok = meas.__class__(**{**meas.__dict__, "f_h": [[0.0] * 6] * 2})  # a list is fine
    assert np.isfinite(ctrl.compute(ok).tau).all()

    class WrongDesired:
        def reset(self, system, period_s):
            """Nothing to reset."""

        def compute(self, m):
            return Command(np.zeros(sys2.nv_robot),
                           Desired(np.zeros(3), np.eye(3), np.zeros(3), np.zeros(5)))

    with pytest.raises(SimulationError, match=r"expected \(3,\), \(3, 3\), \(3,\), \(6,\)") as e:
        sim.run(WrongDesired(), 0.01)
    assert isinstance(e.value, MobicoopError)


def test_fallback_without_chain_kinematics_gives_the_same_run(sys2):
    """Joint types the chain kinematics does not know fall back to Pinocchio's oMi."""
    from mobicoop.scenario import run_scenario

    fast = run_scenario(duration_s=0.05, system=sys2)
    sim = Simulator(sys2)
    sim._tables.chains = None  # as for an unsupported joint type
    ctrl = DynamicHybridController(sys2, _trajectory(sys2))
    ctrl._tables.chains = None
    ref_sim = Simulator(sys2)
    ref_ctrl = DynamicHybridController(sys2, _trajectory(sys2))
    a = sim.run(ctrl, 0.05, settle_s=0.2)
    b = ref_sim.run(ref_ctrl, 0.05, settle_s=0.2)
    for key in ("q", "v", "tau", "f_h", "f_h_measured", "internal_wrench"):
        assert np.allclose(a.arrays[key], b.arrays[key], rtol=1e-10, atol=1e-10), key
    assert np.allclose(b.arrays["q"], fast.arrays["q"], rtol=0, atol=1e-12)
