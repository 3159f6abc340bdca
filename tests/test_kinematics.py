"""Report quantities against finite differences on the manifold (fixed seeds)."""

import numpy as np
import pinocchio as pin
import pytest

import mobicoop
from mobicoop.kernels import grasp, orientation
from mobicoop.kernels import platform as plat
from mobicoop.model.state import compute_state
from mobicoop.sim.simulator import Simulator

H = 1e-6


def random_state(system, rng):
    q = pin.integrate(system.model, system.q0, 0.2 * rng.standard_normal(system.nv))
    v = rng.standard_normal(system.nv)
    return q, v


def grasp_twists(system, q, v):
    """World velocities of the arm grasp points by central differences of placements."""
    m, d = system.model, system.model.createData()
    out = []
    poses = []
    for sgn in (+1, -1):
        qq = pin.integrate(m, q, sgn * H * v)
        pin.framesForwardKinematics(m, d, qq)
        poses.append([d.oMf[f].copy() for f in system.arm_grasp_ids])
    for pp, pm in zip(*poses, strict=True):
        lin = (pp.translation - pm.translation) / (2 * H)
        ang = pin.log3(pp.rotation @ pm.rotation.T) / (2 * H)
        out.append(np.concatenate([lin, ang]))
    return np.concatenate(out)


@pytest.mark.parametrize("L", [1, 2, 3])
def test_jacobian_and_drift_against_finite_differences(L, rng):
    s = mobicoop.load_system("puma560", L)
    for _ in range(3):
        q, v = random_state(s, rng)
        st = compute_state(s, s.model, s.model.createData(), q, v)
        np.testing.assert_allclose(st.J @ v[s.v_robot], grasp_twists(s, q, v), atol=1e-7)
        # drift = d/dt (J v) at constant v: classical acceleration at zero joint acceleration
        d = s.model.createData()
        Jv = []
        for sgn in (+1, -1):
            qq = pin.integrate(s.model, q, sgn * H * v)
            Jv.append(compute_state(s, s.model, d, qq, v, dynamics=False).J @ v[s.v_robot])
        np.testing.assert_allclose(st.drift, (Jv[0] - Jv[1]) / (2 * H), atol=2e-6)


def test_robot_M_h_exclude_the_object(system, rng):
    q, v = random_state(system, rng)
    st = compute_state(system, system.model, system.model.createData(), q, v)
    assert st.M.shape == (15, 15)
    d = system.model.createData()
    full = pin.rnea(system.model, d, q, v, np.zeros(system.nv))
    np.testing.assert_allclose(st.h, full[system.v_robot], atol=1e-10)
    np.testing.assert_allclose(st.M, st.M.T, atol=1e-12)
    assert np.linalg.eigvalsh(st.M)[0] > 0


def test_power_balance_and_grasp_maps(system, rng):
    q, v = random_state(system, rng)
    sim = Simulator(system)
    q, v = sim.project_state(q, v)  # grasp-consistent motion
    st = compute_state(system, system.model, system.model.createData(), q, v)
    v_h = st.J @ v[system.v_robot]
    W = grasp.grasp_map(st.s)
    v_b = st.object_velocity
    np.testing.assert_allclose(W.T @ v_b, v_h, rtol=0, atol=1e-10)  # v_h = W^T v_b
    f_h = rng.standard_normal(12)
    assert (W @ f_h) @ v_b == pytest.approx(f_h @ v_h, abs=1e-9)  # f_b . v_b = f_h . v_h
    Wb = grasp.grasp_map_bar(st.s)
    np.testing.assert_allclose(grasp.W_E(2) @ Wb, W, atol=1e-14)  # eq. (23)


@pytest.mark.parametrize("L", [1, 2, 3, 4])
def test_internal_basis(L, rng):
    N = grasp.internal_basis(L)
    assert N.shape == (6 * L, 6 * (L - 1))
    np.testing.assert_allclose(grasp.W_E(L) @ N, 0.0, atol=1e-15)
    if L > 1:
        assert np.linalg.matrix_rank(N) == 6 * (L - 1)
    s = rng.standard_normal((L, 3))
    f_b = rng.standard_normal(6)
    f_int = rng.standard_normal(6 * (L - 1))
    f_h = grasp.distribute_wrench(f_b, f_int, s)
    np.testing.assert_allclose(grasp.grasp_map(s) @ f_h, f_b, atol=1e-12)
    np.testing.assert_allclose(grasp.internal_wrench(f_h.reshape(L, 6), s), f_int, atol=1e-12)
    # W_bar moves each wrench to {E}: f_b = W_E W_bar f_h (eqs. 22, 24)
    np.testing.assert_allclose(grasp.W_E(L) @ grasp.grasp_map_bar(s) @ f_h, f_b, atol=1e-12)
    np.testing.assert_allclose(grasp.W_E_pinv(L), np.linalg.pinv(grasp.W_E(L)), atol=1e-12)


def test_internal_wrench_two_arms_matches_report(rng):
    s = rng.standard_normal((2, 3))
    f = rng.standard_normal((2, 6))
    W1, W2 = grasp.grasp_map_i(s[0]), grasp.grasp_map_i(s[1])
    np.testing.assert_allclose(grasp.internal_wrench(f, s), (W1 @ f[0] - W2 @ f[1]) / 2, atol=1e-12)
    np.testing.assert_allclose(grasp.internal_basis(2), np.vstack([np.eye(6), -np.eye(6)]))


def test_A_delta_and_its_derivative(rng):
    for _ in range(5):
        delta = rng.uniform([-3, 0.3, -3], [3, 2.8, 3])
        ddelta = rng.standard_normal(3)
        Rp = orientation.zxz_to_matrix(delta + H * ddelta)
        Rm = orientation.zxz_to_matrix(delta - H * ddelta)
        omega = pin.log3(Rp @ Rm.T) / (2 * H)
        A = orientation.A_delta(delta)
        np.testing.assert_allclose(A @ ddelta, omega, atol=1e-8)
        dA = orientation.A_delta(delta + H * ddelta) - orientation.A_delta(delta - H * ddelta)
        np.testing.assert_allclose(orientation.A_delta_dot(delta, ddelta), dA / (2 * H), atol=1e-8)
        R = orientation.zxz_to_matrix(delta)
        np.testing.assert_allclose(orientation.zxz_to_matrix(orientation.matrix_to_zxz(R)), R, atol=1e-12)
    assert np.linalg.det(orientation.A_delta(np.array([0.3, 0.0, 0.2]))) == pytest.approx(0.0)


def test_platform_coordinates(rng):
    for _ in range(5):
        pose = rng.standard_normal(3)
        vb = rng.standard_normal(3)
        ab = rng.standard_normal(3)
        q = plat.q_from_pose(pose)
        np.testing.assert_allclose(
            plat.pose_from_q(q), [pose[0], pose[1], (pose[2] + np.pi) % (2 * np.pi) - np.pi], atol=1e-12
        )
        # world rates: finite differences of the planar joint's integration
        m = pin.Model()
        m.addJoint(0, pin.JointModelPlanar(), pin.SE3.Identity(), "p")
        qp = pin.integrate(m, q, H * vb)
        qm = pin.integrate(m, q, -H * vb)
        d = plat.pose_from_q(qp) - plat.pose_from_q(qm)
        np.testing.assert_allclose(plat.world_rates(pose[2], vb), d / (2 * H), atol=1e-8)
        # accelerations round trip and against differentiating world rates along the motion
        aw = plat.world_acceleration(pose[2], vb, ab)
        np.testing.assert_allclose(plat.body_acceleration(pose[2], vb, aw), ab, atol=1e-12)
        wp = plat.world_rates(plat.pose_from_q(qp)[2], vb + H * ab)
        wm = plat.world_rates(plat.pose_from_q(qm)[2], vb - H * ab)
        np.testing.assert_allclose(aw, (wp - wm) / (2 * H), atol=1e-7)


def test_skew_and_grasp_accelerations(rng):
    a, b = rng.standard_normal(3), rng.standard_normal(3)
    np.testing.assert_allclose(grasp.skew(a) @ b, np.cross(a, b), atol=1e-15)
    s = rng.standard_normal((3, 3))
    a_b, om = rng.standard_normal(6), rng.standard_normal(3)
    a_h = grasp.grasp_accelerations(a_b, om, s).reshape(3, 6)
    for i in range(3):  # eq. (16): a_hi = W_i^T a_b + a_ci
        ref = grasp.grasp_map_i(s[i]).T @ a_b + np.r_[np.cross(om, np.cross(om, s[i])), 0, 0, 0]
        np.testing.assert_allclose(a_h[i], ref, atol=1e-14)
