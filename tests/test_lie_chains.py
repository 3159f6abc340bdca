"""The compiled copies of Pinocchio's maps (lie.py, chains.py) and the small linear
algebra (linalg.py) against Pinocchio and NumPy. Tolerances: 1e-12 absolute on
unit-scale quantities (rotations, Jacobians, placements), 1e-10 near the log's pi branch.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from mobicoop.kernels import lie, linalg
from mobicoop.kernels.chains import frame_jacobians, kinematic_tables, parent_placements
from mobicoop.model.system import load_system
from mobicoop.scenario import default_system


def _random_q(system, rng, spread):
    return pin.integrate(system.model, system.q0, spread * rng.standard_normal(system.nv))


@pytest.fixture(scope="module", params=[("puma560", 2), ("puma560", 1), ("puma560", 3), ("ur5", 2)])
def any_system(request):
    if request.param == ("puma560", 2):
        return default_system()
    return load_system(*request.param)


def test_log3_log6_match_pinocchio():
    rng = np.random.default_rng(0)
    angles = [0.0, 1e-12, 1e-6, 1e-4, 0.3, 1.5, 2.5, np.pi - 1e-2, np.pi - 1e-4, np.pi]
    for t in angles:
        for _ in range(5):
            a = rng.standard_normal(3)
            a /= np.linalg.norm(a)
            R = pin.exp3(t * a)
            p = rng.standard_normal(3)
            w = lie.log3(R)
            tol = 1e-10 if t > np.pi - 0.1 else 1e-13
            assert np.allclose(pin.exp3(w), R, atol=1e-13)
            assert np.abs(w - pin.log3(R)).max() < tol, t
            xi = lie.log6(R, p)
            assert pin.exp6(pin.Motion(xi)).isApprox(pin.SE3(R, p), 1e-13)
            assert np.abs(xi - pin.log6(pin.SE3(R, p)).vector).max() < 1e-10
            R2 = pin.exp3(rng.standard_normal(3))
            ang = np.linalg.norm(pin.log3(R2 @ R.T))
            assert abs(lie.rotation_angle(R2, R) - ang) < 1e-7  # acos loses digits near 0


def test_quaternion_matrix_matches_pinocchio():
    rng = np.random.default_rng(1)
    for _ in range(20):
        qv = rng.standard_normal(4)
        qv /= np.linalg.norm(qv)
        R = lie.quat_to_matrix(*qv)
        assert np.abs(R - pin.Quaternion(qv[3], *qv[:3]).matrix()).max() < 1e-15


def test_chain_placements_and_frame_jacobians_match_pinocchio(any_system):
    rng = np.random.default_rng(2)
    system = any_system
    m = system.model
    d = m.createData()
    tb = kinematic_tables(system)
    assert tb.chains_ok  # revolute and planar joints only
    for _ in range(4):
        q = _random_q(system, rng, 1.0)
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacements(m, d)
        H_pin = parent_placements(d, tb, m)  # from data.oMi
        H = parent_placements(d, tb, m, q)  # own forward kinematics
        assert np.abs(H - H_pin).max() < 1e-12
        Rg = np.array([d.oMf[f].rotation for f in system.arm_grasp_ids])
        pg = np.array([d.oMf[f].translation for f in system.arm_grasp_ids])
        cols = np.arange(m.nv)
        for local, rf in ((False, pin.LOCAL_WORLD_ALIGNED), (True, pin.LOCAL)):
            J = frame_jacobians(d.J, tb.mask, Rg, pg, cols, local)
            for i, f in enumerate(system.arm_grasp_ids):
                assert np.abs(J[i] - pin.getFrameJacobian(m, d, f, rf)).max() < 1e-12


def test_compute_minverse_leaves_kinematics_at_q():
    """The projection reads data.J and data.oMi after computeMinverse alone."""
    sysm = default_system()
    m = sysm.model
    rng = np.random.default_rng(3)
    q1, q2 = _random_q(sysm, rng, 0.3), _random_q(sysm, rng, 0.3)
    d, ref = m.createData(), m.createData()
    pin.computeJointJacobians(m, d, q1)
    pin.computeMinverse(m, d, q2)
    pin.computeJointJacobians(m, ref, q2)
    assert np.array_equal(d.J, ref.J)
    for j in range(m.njoints):
        assert np.array_equal(d.oMi[j].homogeneous, ref.oMi[j].homogeneous)


def test_small_linear_algebra_matches_numpy():
    rng = np.random.default_rng(4)
    A = rng.standard_normal((12, 12))
    S = A @ A.T + np.eye(12)
    B = rng.standard_normal((12, 2))
    np.testing.assert_allclose(linalg.cholesky_solve(S, B), np.linalg.solve(S, B), rtol=1e-12, atol=1e-12)
    assert np.isnan(linalg.cholesky_solve(-S, B)).all()  # not positive definite
    x, y = rng.standard_normal(12), rng.standard_normal(3)
    np.testing.assert_allclose(linalg.mv(A, x), A @ x, atol=1e-13)
    np.testing.assert_allclose(linalg.mtv(A, x), A.T @ x, atol=1e-13)
    np.testing.assert_allclose(linalg.mm(A, S), A @ S, atol=1e-12)
    np.testing.assert_allclose(linalg.cross3(x[:3], y), np.cross(x[:3], y), atol=1e-15)
    v = np.ones(5)
    assert linalg.all_finite(v)
    for bad in (np.nan, np.inf, -np.inf):
        w = v.copy()
        w[3] = bad
        assert not linalg.all_finite(w)
