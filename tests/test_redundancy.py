"""Redundant (7-DOF) arms in both controllers: the dynamically consistent decomposition
of eq. (17) against a brute-force constrained least-squares solve, null-space motion
invisible to the object and the internal wrench, joint-limit avoidance, bounded
null-space velocities."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from closeness import close

import mobicoop
from mobicoop.controllers import DynamicHybridController, KinematicHybridController
from mobicoop.controllers.dynamic import decomposed_accelerations
from mobicoop.model.state import compute_state
from mobicoop.scenario import cached_system, make_trajectory
from mobicoop.sim.simulator import Simulator


@pytest.fixture(scope="module")
def pandas():
    return cached_system("panda", 2)


def _state(system, rng, spread=0.05):
    sim = Simulator(system)
    q = pin.integrate(system.model, system.q0, spread * rng.standard_normal(system.nv))
    v = 0.2 * rng.standard_normal(system.nv)
    return sim.project_state(q, v)


def test_redundant_decomposition_equals_constrained_least_squares(pandas):
    rng = np.random.default_rng(11)
    s = pandas
    assert s.arm_dofs == (7, 7)
    for _ in range(3):
        q, v = _state(s, rng)
        st = compute_state(s, s.model, s.model.createData(), q, v)
        L, nr = s.n_arms, s.nv_robot
        vdot_b, a_h, z = rng.standard_normal(3), rng.standard_normal(6 * L), rng.standard_normal(nr)
        z[:3] = 0.0
        tb = DynamicHybridController(s, make_trajectory(s, check=False)).tables
        th = decomposed_accelerations(
            st.J.reshape(L, 6, nr), st.drift.reshape(L, 6), vdot_b, a_h, tb.arm_v0, tb.arm_nv, st.M, z
        )
        close(th[:3], vdot_b, what="platform")
        for i, sl in enumerate(st.arm_v):
            # brute force: min 1/2 (x - zn)^T M_i (x - zn) s.t. J_i x = rhs (KKT, one solve),
            # zn the posture acceleration on null(J_i)
            Ji, Mi = st.J[6 * i : 6 * i + 6, sl], st.M[sl, sl]
            rhs = a_h[6 * i : 6 * i + 6] - st.J[6 * i : 6 * i + 6, :3] @ vdot_b - st.drift[6 * i : 6 * i + 6]
            zn = z[sl] - np.linalg.pinv(Ji) @ (Ji @ z[sl])
            K = np.block([[Mi, Ji.T], [Ji, np.zeros((6, 6))]])
            x = np.linalg.solve(K, np.concatenate([Mi @ zn, rhs]))[:7]
            assert np.max(np.abs(th[sl] - x)) <= 1e-8 * (1 + np.max(np.abs(x)))
            close(Ji @ th[sl], rhs, rtol=1e-9, atol=1e-9, what="grasp equations")


def test_null_space_motion_changes_neither_object_motion_nor_internal_wrench(pandas):
    """Exact model: two posture tasks give different joint torques but the same object
    acceleration and the same grasp wrenches in the plant (<= 1e-9)."""
    rng = np.random.default_rng(12)
    s = pandas
    traj = make_trajectory(s, check=False)
    sim = Simulator(s)
    soft = DynamicHybridController(s, traj)
    stiff = DynamicHybridController(s, traj, mobicoop.controllers.DynamicGains(null_omega=15.0))
    q, v = _state(s, rng)
    q_nom = pin.integrate(s.model, s.q0, 0.3 * rng.standard_normal(s.nv))
    stiff.set_nominal_posture(q_nom)
    f0 = np.zeros((2, 6))
    for c in (soft, stiff):
        c.reset(s, 1e-3)
    meas = sim.measure(0.5, q, v, f0)
    ta, tb_ = soft.compute(meas).tau, stiff.compute(meas).tau
    assert np.max(np.abs(ta - tb_)) > 1e-2  # the null-space task does act
    out = []
    for tau in (ta, tb_):
        full = np.zeros(s.nv)
        full[s.v_robot] = tau
        a, f = sim.dynamics(q, v, full)
        out.append((a[s.v_object], f))
    close(out[1][0], out[0][0], rtol=1e-9, atol=1e-9, what="object acceleration")
    close(out[1][1], out[0][1], rtol=1e-9, atol=1e-9, what="grasp wrenches")


def test_kinematic_null_space_torque_makes_no_grasp_force(pandas):
    rng = np.random.default_rng(13)
    s = pandas
    from mobicoop.controllers.kinematic import null_space_torque

    q, v = _state(s, rng)
    st = compute_state(s, s.model, s.model.createData(), q, v)
    ctrl = KinematicHybridController(s, make_trajectory(s, check=False))
    iq, q_nom, _, _ = ctrl.null_space_constants
    tau = null_space_torque(
        q,
        v[s.v_robot],
        st.J.reshape(2, 6, s.nv_robot),
        ctrl.tables.arm_v0,
        ctrl.tables.arm_nv,
        iq,
        q_nom + 0.2,
        ctrl.K_n,
        ctrl.D_n,
        0.01,
    )
    tau0 = ctrl.K_n * (q_nom[iq] + 0.2 - q[iq]) - ctrl.D_n * v[s.v_robot]
    for i, sl in enumerate(st.arm_v):
        Ji = st.J[6 * i : 6 * i + 6, sl]
        assert np.linalg.norm(tau[sl] - tau0[sl]) > 1e-3  # something was projected out
        # the static grasp force (J J^T)^-1 J tau of the damped projection is the undamped
        # posture torque's times at most lambda^2 / (sigma_min^2 + lambda^2)
        f = np.linalg.solve(Ji @ Ji.T, Ji @ tau[sl])
        f0 = np.linalg.solve(Ji @ Ji.T, Ji @ tau0[sl])
        sig = np.linalg.svd(Ji, compute_uv=False)[-1]
        assert np.linalg.norm(f) <= 1e-4 / (sig**2 + 1e-4) * np.linalg.norm(f0) * (1 + 1e-9)


def test_joint_limit_avoidance_keeps_a_margin(pandas):
    """The posture task pulls arm 1 along its self-motion 0.5 rad past a (soft) limit
    placed 0.1 rad from the start on the joint that moves most: the avoidance holds that
    joint inside the limit, in its 0.15 rad band, while the object is tracked."""
    s = pandas
    traj = make_trajectory(s, check=False)
    st = compute_state(s, s.model, s.model.createData(), s.q0, np.zeros(s.nv), dynamics=False)
    n = np.linalg.svd(st.J_i(0))[2][-1]  # the self-motion direction of arm 1 at q0
    k = int(np.argmax(np.abs(n)))
    n = n * np.sign(n[k])
    j = s.q_arms[0].start + k
    q_nom = np.array(s.q0)
    q_nom[s.q_arms[0]] += 0.6 / n[k] * n
    upper = np.array(s.model.upperPositionLimit)
    upper[j] = s.q0[j] + 0.1
    ctrl = DynamicHybridController(s, traj, mobicoop.controllers.DynamicGains(null_omega=10.0))
    ctrl.set_nominal_posture(q_nom, upper=upper)
    res = mobicoop.run_scenario(controller=ctrl, arm="panda", duration_s=2.0, settle_s=0.0)
    m = res.metrics()
    assert m["stable"] and m["object_position_error_max_m"] < 5e-3
    assert m["joint_limit_margin_min"] > 0.0
    dist = upper[j] - res.q[:, j]
    assert dist.min() > 0.0 and dist[-1] < 0.15  # inside the limit, in the avoidance band
    free = DynamicHybridController(s, traj, mobicoop.controllers.DynamicGains(null_omega=10.0))
    free.set_nominal_posture(q_nom)  # without the soft limit the joint goes past it
    res2 = mobicoop.run_scenario(controller=free, arm="panda", duration_s=2.0, settle_s=0.0)
    assert (upper[j] - res2.q[:, j]).min() < 0.0


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_null_space_velocities_stay_bounded(pandas):
    res = mobicoop.run_scenario(controller="dynamic", arm="panda", inertia_error=0.3, duration_s=4.0)
    assert res.stable
    s = pandas
    data = s.model.createData()
    worst = 0.0
    for k in range(0, len(res.t), 50):
        q, v = res.q[k], res.v[k]
        st = compute_state(s, s.model, data, q, v, dynamics=False)
        for i, sl in enumerate(st.arm_v):
            Ji = st.J[6 * i : 6 * i + 6, sl]
            P = np.eye(7) - np.linalg.pinv(Ji) @ Ji
            worst = max(worst, float(np.linalg.norm(P @ v[s.v_robot][sl])))
    assert worst < 0.05  # rad/s: no drift along the self-motion
