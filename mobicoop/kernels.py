"""Compiled twins of the hot-path formulas (Numba, compiled once and cached on disk).

A control cycle or a physics step is a few Pinocchio calls (7-15 us) and some fifty small
matrix operations on 3- and 6-vectors. In NumPy each of those costs 0.7-4 us of call
overhead (measured), so the arithmetic would dominate the physics. Each function here performs, in
one compiled call, formulas whose readable NumPy form lives elsewhere:

=========================  ===============================================================
kernel                     reference (NumPy / Pinocchio), checked in tests/test_kernels.py
=========================  ===============================================================
:func:`log3`, :func:`log6` ``pin.log3``, ``pin.log6``
:func:`frame_jacobians`    ``pin.getFrameJacobian`` (LOCAL_WORLD_ALIGNED / LOCAL)
:func:`chain_placements`   ``data.oMi`` after ``pin.forwardKinematics``
:func:`dynamic_cycle`      ``DynamicHybridController`` pieces (eqs. 12-28, SO(3) servo),
                           its ``resolution=1`` branch ``PseudoInverseController``
:func:`kinematic_cycle`    ``KinematicHybridController`` (eqs. 29-36)
:func:`projection_step`    ``Simulator`` loop projection (Newton step + velocity projection)
:func:`grasp_wrenches`     ``Simulator`` contact forces -> f_h
:func:`measurement`        :class:`mobicoop.sensors.FTSensors` ``read`` / ``to_world``
:func:`record_row`         the run log's row and tracking errors (``_Log.record_reference``)
=========================  ===============================================================

Conventions are those of the references: twists [linear; angular], wrenches [force;
moment], world axes unless a name says otherwise; placements as (R (3, 3), p (3,)) of a
frame in its parent. Pinocchio's free-flyer q is (x, y, z, qx, qy, qz, qw), its v the body
twist in the joint frame. ``data.J`` holds the joint Jacobians in WORLD convention (spatial
velocity at the world origin, world axes); the frame Jacobians are built from it with a
support mask (columns of the joints between the root and the frame).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numba import njit

from .exceptions import ModelError

__all__ = [
    "all_finite", "log3", "log6", "quat_to_matrix", "frame_jacobians", "cholesky_solve",
    "dynamic_cycle", "kinematic_cycle",
    "projection_step", "grasp_wrenches", "measurement", "record_row",
    "GraspTables", "grasp_tables", "parent_placements", "chain_placements",
]

_jit = njit(cache=True, nogil=True)


@_jit
def all_finite(x):
    """True when every entry of the 1-D array x is finite (np.isfinite(x).all())."""
    for k in range(x.shape[0]):
        if not math.isfinite(x[k]):
            return False
    return True


# ----------------------------------------------------------------------------- SO(3), SE(3)
@_jit
def quat_to_matrix(x, y, z, w):
    """Rotation matrix of the unit quaternion (x, y, z, w) (Eigen's formula)."""
    tx, ty, tz = 2.0 * x, 2.0 * y, 2.0 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    R = np.empty((3, 3))
    R[0, 0] = 1.0 - (tyy + tzz)
    R[0, 1] = txy - twz
    R[0, 2] = txz + twy
    R[1, 0] = txy + twz
    R[1, 1] = 1.0 - (txx + tzz)
    R[1, 2] = tyz - twx
    R[2, 0] = txz - twy
    R[2, 1] = tyz + twx
    R[2, 2] = 1.0 - (txx + tyy)
    return R


@_jit
def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


@_jit
def _mv(A, x):
    """A x by loops (tiny sizes: cheaper than a BLAS call)."""
    m, n = A.shape
    out = np.empty(m)
    for r in range(m):
        acc = 0.0
        for k in range(n):
            acc += A[r, k] * x[k]
        out[r] = acc
    return out


@_jit
def _mm(A, B):
    """A B by loops."""
    m, n = A.shape
    p = B.shape[1]
    out = np.zeros((m, p))
    for r in range(m):
        for k in range(n):
            a = A[r, k]
            for c in range(p):
                out[r, c] += a * B[k, c]
    return out


@_jit
def log3(R):
    """w (3,) with exp(w^) = R; angle in [0, pi], accurate near 0 and near pi [rad]."""
    v = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])  # sin(t) a
    c = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)  # cos(t)
    s = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    t = math.atan2(s, c)
    if t < 1e-4:
        return (1.0 + t * t / 6.0) * v  # t / sin(t)
    if t < math.pi - 1e-3:
        return (t / s) * v
    # near pi: axis from the symmetric part, (R + R^T)/2 - c I = (1 - c) a a^T
    k = 0
    for j in range(1, 3):
        if R[j, j] > R[k, k]:
            k = j
    a = np.empty(3)
    for j in range(3):
        a[j] = 0.5 * (R[j, k] + R[k, j])
    a[k] -= c
    a /= math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    if a[0] * v[0] + a[1] * v[1] + a[2] * v[2] < 0.0:
        a = -a
    return t * a


@_jit
def log6(R, p):
    """[v; w] (6,) with exp([v; w]^) = (R, p): w = log3(R), v = V(w)^-1 p."""
    w = log3(R)
    t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    t = math.sqrt(t2)
    if t < 1e-2:  # series: the closed form cancels catastrophically at small angles
        b = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1209600.0
    else:  # 1 - cos t = 2 sin^2(t / 2), without cancellation
        sh = math.sin(0.5 * t)
        b = (1.0 - t * math.sin(t) / (4.0 * sh * sh)) / t2
    wp = _cross(w, p)
    out = np.empty(6)
    out[:3] = p - 0.5 * wp + b * _cross(w, wp)
    out[3:] = w
    return out


# ----------------------------------------------------------------------------- Jacobians
@_jit
def _frame_jacobian_into(out, Jw, support, R, p, cols, local, sign):
    """out (6, len(cols)) = sign x the Jacobian of a frame at (R, p) in the world, on the
    columns ``cols`` of v, from the WORLD joint Jacobians ``Jw``; ``support`` (nv,) marks
    the columns that move the frame (others are left untouched)."""
    for jj in range(len(cols)):
        c = cols[jj]
        if not support[c]:
            continue
        wx, wy, wz = Jw[3, c], Jw[4, c], Jw[5, c]
        # v_p = v_O + w x p = v_O - p x w
        vx = Jw[0, c] - (p[1] * wz - p[2] * wy)
        vy = Jw[1, c] - (p[2] * wx - p[0] * wz)
        vz = Jw[2, c] - (p[0] * wy - p[1] * wx)
        if local:
            for r in range(3):
                out[r, jj] = sign * (R[0, r] * vx + R[1, r] * vy + R[2, r] * vz)
                out[3 + r, jj] = sign * (R[0, r] * wx + R[1, r] * wy + R[2, r] * wz)
        else:
            out[0, jj], out[1, jj], out[2, jj] = sign * vx, sign * vy, sign * vz
            out[3, jj], out[4, jj], out[5, jj] = sign * wx, sign * wy, sign * wz


@_jit
def frame_jacobians(Jw, mask, R, p, cols, local):
    """Frame Jacobians (n, 6, len(cols)) from the WORLD joint Jacobians ``Jw`` (6, nv).

    Frame f (world placement R[f], p[f]) is moved by the columns where ``mask[f]`` is
    true. ``local`` False: at the frame origin, world axes (LOCAL_WORLD_ALIGNED);
    True: frame axes (LOCAL). Only the columns ``cols`` (indices into v) are returned.
    """
    n = mask.shape[0]
    out = np.zeros((n, 6, len(cols)))
    for f in range(n):
        _frame_jacobian_into(out[f], Jw, mask[f], R[f], p[f], cols, local, 1.0)
    return out


@_jit
def chain_placements(q, jtype, jq, jaxis, jR, jp, H):
    """World placements (L, 4, 4) of the grasp frames' parent joints, by forward kinematics
    along each arm's chain (root first), written into ``H`` and returned.

    Joint k of chain i: type jtype[i, k] (0 revolute about the unit axis jaxis[i, k] with
    angle q[jq[i, k]]; 1, 2, 3 revolute about x, y, z; 4 planar with q = (x, y, cos, sin)
    from jq[i, k]; -1 padding), placed at (jR, jp)[i, k] in its parent. The same products
    as Pinocchio's forward kinematics (oMi = oMparent jointPlacement jMi(q)); a test checks
    both agree."""
    L = jtype.shape[0]
    R = np.empty((3, 3))
    T = np.empty((3, 3))
    p = np.empty(3)
    for i in range(L):
        R[:] = 0.0
        R[0, 0] = R[1, 1] = R[2, 2] = 1.0
        p[:] = 0.0
        for k in range(jtype.shape[1]):
            t = jtype[i, k]
            if t < 0:
                break
            # oMparent * jointPlacement
            A, b = jR[i, k], jp[i, k]
            for r in range(3):
                p[r] += R[r, 0] * b[0] + R[r, 1] * b[1] + R[r, 2] * b[2]
            for r in range(3):
                for c in range(3):
                    T[r, c] = R[r, 0] * A[0, c] + R[r, 1] * A[1, c] + R[r, 2] * A[2, c]
            R[:] = T
            iq = jq[i, k]
            if t == 4:  # planar: translate in the joint's x-y plane, rotate about z
                x, y = q[iq], q[iq + 1]
                for r in range(3):
                    p[r] += R[r, 0] * x + R[r, 1] * y
                c, sn = q[iq + 2], q[iq + 3]
                a0, a1 = 0, 1
            else:
                c, sn = math.cos(q[iq]), math.sin(q[iq])
                a0, a1 = (1, 2) if t == 1 else ((2, 0) if t == 2 else (0, 1))
            if t >= 1:
                # R * rotation in the (a0, a1) plane: columns a0, a1 mix
                for r in range(3):
                    u, w = R[r, a0], R[r, a1]
                    R[r, a0] = c * u + sn * w
                    R[r, a1] = -sn * u + c * w
            else:  # unaligned axis: R * (I + s K + (1 - c) K^2)
                ax = jaxis[i, k]
                K = np.array([[0.0, -ax[2], ax[1]], [ax[2], 0.0, -ax[0]],
                              [-ax[1], ax[0], 0.0]])
                Jr = np.eye(3) + sn * K + (1.0 - c) * _mm(K, K)
                T[:] = _mm(R, Jr)
                R[:] = T
        H[i, :3, :3] = R
        H[i, :3, 3] = p
        H[i, 3, :3] = 0.0
        H[i, 3, 3] = 1.0
    return H


@_jit
def _place(H, Rl, pl):
    """World placement of a frame at (Rl, pl) in a joint whose world placement is H (4x4)."""
    R = np.empty((3, 3))
    p = np.empty(3)
    for r in range(3):
        for c in range(3):
            R[r, c] = H[r, 0] * Rl[0, c] + H[r, 1] * Rl[1, c] + H[r, 2] * Rl[2, c]
        p[r] = H[r, 0] * pl[0] + H[r, 1] * pl[1] + H[r, 2] * pl[2] + H[r, 3]
    return R, p


@_jit
def _object_placement(q, iq):
    """Object joint frame in the world from its free-flyer q (joint placement identity)."""
    R = quat_to_matrix(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6])
    p = np.array([q[iq], q[iq + 1], q[iq + 2]])
    return R, p


@_jit
def _grasp_frames(Hparent, Rl, pl):
    L = Hparent.shape[0]
    Rg = np.empty((L, 3, 3))
    pg = np.empty((L, 3))
    for i in range(L):
        Rg[i], pg[i] = _place(Hparent[i], Rl[i], pl[i])
    return Rg, pg


# ----------------------------------------------------------------------------- shared pieces
@_jit
def _object_state(q, v, iq, iv, s_body):
    R, p = _object_placement(q, iq)
    vel = np.empty(6)
    vel[:3] = _mv(R, v[iv:iv + 3])
    vel[3:] = _mv(R, v[iv + 3:iv + 6])
    s = _mm(s_body, R.T)
    return R, p, vel, s


@_jit
def _platform_state(q, v, iqp, ivp):
    phi = math.atan2(q[iqp + 3], q[iqp + 2])
    c, sn = math.cos(phi), math.sin(phi)
    vb = v[ivp:ivp + 3]
    pose = np.array([q[iqp], q[iqp + 1], phi])
    rates = np.array([c * vb[0] - sn * vb[1], sn * vb[0] + c * vb[1], vb[2]])
    return pose, rates, vb


@_jit
def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@_jit
def _internal_wrench(f_h, s, Npinv):
    """f_int = N^+ W_bar f_h (:func:`mobicoop.grasp.internal_wrench`): f_h (L, 6) moved to
    {E} by the grasp offsets s (L, 3), then projected on the internal basis."""
    L = s.shape[0]
    fE = np.empty(6 * L)
    for i in range(L):
        f = f_h[i]
        fE[6 * i:6 * i + 3] = f[:3]
        fE[6 * i + 3:6 * i + 6] = f[3:] + _cross(s[i], f[:3])
    return _mv(Npinv, fE)


@_jit
def _servo(f_meas, s, Npinv, f_int_des, integral, first, period, gain):
    """Internal-wrench integral servo (eqs. 27, 33); updates ``integral`` in place."""
    f_int = _internal_wrench(f_meas, s, Npinv)
    if not first:
        integral += period * (f_int_des - f_int)
    return f_int_des + gain * integral, f_int


@_jit
def _distribute(f_b, u, s, N):
    """f_h = W_bar^-1 (W_E^+ f_b + N u) (6L,), eqs. (25), (26), (31)."""
    L = s.shape[0]
    fE = _mv(N, u)
    for i in range(L):
        fE[6 * i:6 * i + 6] += f_b / L
        fE[6 * i + 3:6 * i + 6] -= _cross(s[i], fE[6 * i:6 * i + 3])
    return fE


# ----------------------------------------------------------------------------- controllers
@_jit
def dynamic_cycle(q, v, M, h, Jw, mask, Hparent, Rl, pl, drift, idx, f_meas, s_body,
                  Npinv, N, mass, I_body, gravity, gains, d_obj, d_R, d_plat, d_w,
                  integral, first, period, resolution):
    """One cycle of the dynamic hybrid controller (eqs. 12-28, SO(3) orientation servo).

    Args:
        q, v: Full configuration and velocity (Pinocchio coordinates).
        M, h: Full (nv, nv) mass matrix and (nv,) nonlinear effects of the controller's
            model at (q, v) (``computeAllTerms``).
        Jw: ``data.J`` (6, nv), WORLD. mask: (L, nv) support of each grasp frame.
        Hparent: (L, 4, 4) world placements of the grasp frames' parent joints; Rl, pl:
            the grasp frames in them. drift: (L, 6) classical grasp accelerations at zero
            joint acceleration, world axes [m/s^2, rad/s^2].
        idx: (iq_object, iv_object, iq_platform, iv_platform, nv_robot).
        f_meas: (L, 6) measured arm-on-object wrenches at the grasp points, world axes.
        s_body: (L, 3) grasp offsets in the object frame [m]. Npinv, N: internal basis.
        mass [kg], I_body (3, 3) [kg m^2], gravity (3,) [m/s^2]: the object, model values.
        gains: (Kp1, Kv1, Kp2, Kv2, K_i). d_obj: (15,) desired position, velocity,
            acceleration; d_R (3, 3); d_plat: (9,) pose, rates, accelerations (world);
            d_w: desired internal wrench.
        integral: servo state, updated in place; first: first call of a run.
        period [s]; resolution: 0 the report's per-arm decomposition (eq. 17), 1 the
            composite pseudo-inverse baseline.

    Returns:
        (tau (nv_robot,) [N, N m], measured internal wrench).
    """
    iq, iv, iqp, ivp, nr = idx[0], idx[1], idx[2], idx[3], idx[4]
    L = s_body.shape[0]
    Kp1, Kv1, Kp2, Kv2, Ki = gains[0], gains[1], gains[2], gains[3], gains[4]
    R, p, vel, s = _object_state(q, v, iq, iv, s_body)
    pose, rates, vb = _platform_state(q, v, iqp, ivp)
    Rg, pg = _grasp_frames(Hparent, Rl, pl)
    cols = np.arange(ivp, ivp + nr)
    Jf = frame_jacobians(Jw, mask, Rg, pg, cols, False)
    # u1 (eq. 19) -> derivative of the platform body twist
    e = d_plat[:3] - pose
    e[2] = _wrap(e[2])
    u1 = d_plat[6:9] + Kv1 * (d_plat[3:6] - rates) + Kp1 * e
    c, sn = math.cos(pose[2]), math.sin(pose[2])
    vdot_b = np.array([c * u1[0] + sn * u1[1] + vb[2] * vb[1],
                       -sn * u1[0] + c * u1[1] - vb[2] * vb[0], u1[2]])
    # a_b,des (eqs. 15, 20)
    om = vel[3:]
    a_b = np.empty(6)
    a_b[:3] = d_obj[9:12] + Kv2 * (d_obj[3:6] - vel[:3]) + Kp2 * (d_obj[:3] - p)
    a_b[3:] = d_obj[12:15] + Kv2 * (d_obj[6:9] - om) + Kp2 * log3(_mm(d_R, R.T))
    # a_h,des = W^T a_b + a_c (eq. 16)
    a_h = np.empty(6 * L)
    for i in range(L):
        a_h[6 * i:6 * i + 3] = (a_b[:3] + _cross(a_b[3:], s[i])
                                + _cross(om, _cross(om, s[i])))
        a_h[6 * i + 3:6 * i + 6] = a_b[3:]
    # theta_ddot_des (eq. 17)
    th = np.zeros(nr)
    if resolution == 0:
        th[:3] = vdot_b
        for i in range(L):
            Ji = Jf[i]
            rhs = a_h[6 * i:6 * i + 6] - drift[i]
            for r in range(6):
                rhs[r] -= Ji[r, 0] * vdot_b[0] + Ji[r, 1] * vdot_b[1] + Ji[r, 2] * vdot_b[2]
            th[3 + 6 * i:9 + 6 * i] = np.linalg.solve(
                np.ascontiguousarray(Ji[:, 3 + 6 * i:9 + 6 * i]), rhs)
    else:
        J = Jf.reshape(6 * L, nr)
        Jp = np.linalg.pinv(J)
        z = np.zeros(nr)
        z[:3] = vdot_b
        th = Jp @ (a_h - drift.ravel()) + z - Jp @ (J @ z)
    Mr = np.ascontiguousarray(M[ivp:ivp + nr, ivp:ivp + nr])
    tau = _mv(Mr, th) + h[ivp:ivp + nr]  # eq. (18)
    u3, f_int = _servo(f_meas, s, Npinv, d_w, integral, first, period, Ki)  # eq. (27)
    # f_b = M_b a_b + q (eq. 2), distributed (eq. 26)
    Iw = _mm(_mm(R, I_body), R.T)
    f_b = np.empty(6)
    f_b[:3] = mass * (a_b[:3] - gravity)
    f_b[3:] = _mv(Iw, a_b[3:]) + _cross(om, _mv(Iw, om))
    f_h = _distribute(f_b, u3, s, N)
    for i in range(L):
        tau += _mv(Jf[i].T, f_h[6 * i:6 * i + 6])  # eq. (28)
    return tau, f_int


@_jit
def kinematic_cycle(q, v, tau_g, Jw, mask, Hparent, Rl, pl, idx, f_meas, s_body, Npinv, N,
                    K1, K2, K3, K4, f_g, d_obj, d_R, d_plat, d_w, integral, first, period,
                    gain):
    """One cycle of the kinematic hybrid controller (eqs. 29-36).

    Arguments as :func:`dynamic_cycle`; ``tau_g`` (nv,) the model's generalized gravity,
    K1, K2 (6, 6) [N s/m, N/m | N m s/rad, N m/rad], K3, K4 (3, 3), f_g (6,) the object's
    weight compensation [N], ``gain`` K_i [1/s].
    """
    iq, iv, iqp, ivp, nr = idx[0], idx[1], idx[2], idx[3], idx[4]
    L = s_body.shape[0]
    R, p, vel, s = _object_state(q, v, iq, iv, s_body)
    pose, rates, vb = _platform_state(q, v, iqp, ivp)
    Rg, pg = _grasp_frames(Hparent, Rl, pl)
    cols = np.arange(ivp, ivp + nr)
    Jf = frame_jacobians(Jw, mask, Rg, pg, cols, False)
    dx = np.empty(6)
    dx[:3] = d_obj[:3] - p
    dx[3:] = log3(_mm(d_R, R.T))
    f_m = _mv(K1, d_obj[3:9] - vel) + _mv(K2, dx)  # eq. (32)
    u, f_int = _servo(f_meas, s, Npinv, d_w, integral, first, period, gain)  # eq. (33)
    f_h = _distribute(f_m + f_g, u, s, N)  # eq. (31)
    ep = d_plat[:3] - pose
    ep[2] = _wrap(ep[2])
    f_p = _mv(K3, ep) + _mv(K4, d_plat[3:6] - rates)  # eq. (34)
    tau = tau_g[ivp:ivp + nr].copy()
    for i in range(L):
        tau += _mv(Jf[i].T, f_h[6 * i:6 * i + 6])  # eq. (29)
    c, sn = math.cos(pose[2]), math.sin(pose[2])
    tau[0] += c * f_p[0] + sn * f_p[1]  # J_conf^T f_p, eq. (36)
    tau[1] += -sn * f_p[0] + c * f_p[1]
    tau[2] += f_p[2]
    return tau, f_int


# ----------------------------------------------------------------------------- simulator
@njit(cache=True, nogil=True, fastmath={"reassoc", "contract"})
def cholesky_solve(S, B):
    """X with S X = B for symmetric positive definite S (n, n), B (n, m): Cholesky
    S = C C^T and two triangular solves (no pivoting needed); NaN when S is not positive
    definite. Reassociated sums (vectorised dot products: 11 -> 8 us at n = 48)."""
    n = S.shape[0]
    C = np.zeros((n, n))
    for j in range(n):
        Cj = C[j]
        acc = S[j, j]
        for k in range(j):
            acc -= Cj[k] * Cj[k]
        if not acc > 0.0:
            return np.full(B.shape, np.nan)
        d = math.sqrt(acc)
        Cj[j] = d
        for i in range(j + 1, n):
            Ci = C[i]
            acc = S[i, j]
            for k in range(j):
                acc -= Ci[k] * Cj[k]
            Ci[j] = acc / d
    X = np.ascontiguousarray(B.T)  # one contiguous row per right-hand side
    for c in range(X.shape[0]):
        x = X[c]
        for i in range(n):
            Ci = C[i]
            acc = x[i]
            for k in range(i):
                acc -= Ci[k] * x[k]
            x[i] = acc / Ci[i]
        for i in range(n - 1, -1, -1):
            acc = x[i]
            for k in range(i + 1, n):
                acc -= C[k, i] * x[k]
            x[i] = acc / C[i, i]
    return np.ascontiguousarray(X.T)


@_jit
def projection_step(q, v, Minv, Jw, mask, Hparent, Rl, pl, Ro, po, iq, iv):
    """The loop projection of one physics step at the integrated (q, v).

    Loop i: arm frame a (parent placement Hparent[i], local (Rl, pl)) and object frame o
    at (Ro, po) in the object joint. e_i = log6(aMo), G_i = Ad(aMo) J_o - J_a (LOCAL
    Jacobians). Newton step dq = -M^-1 G^T S^-1 e and v+ = v - M^-1 G^T S^-1 G v with
    S = G M^-1 G^T (the mass-weighted projections of :class:`mobicoop.simulator.Simulator`).

    Returns:
        (max |e|, dq (nv,), v+ (nv,)).
    """
    L = Rl.shape[0]
    nv = v.shape[0]
    n = 6 * L
    Rb, pb = _object_placement(q, iq)
    e = np.empty(n)
    G = np.zeros((n, nv))
    cols = np.arange(nv)
    for i in range(L):
        Ra, pa = _place(Hparent[i], Rl[i], pl[i])
        # -J_a: the arm frame's LOCAL Jacobian on its support
        _frame_jacobian_into(G[6 * i:6 * i + 6], Jw, mask[i], Ra, pa, cols, True, -1.0)
        R_o = _mm(Rb, Ro[i])
        p_o = _mv(Rb, po[i]) + pb
        R_ao = _mm(Ra.T, R_o)
        p_ao = _mv(Ra.T, p_o - pa)
        e[6 * i:6 * i + 6] = log6(R_ao, p_ao)
        # + Ad(aMo) J_o: the object frame's LOCAL Jacobian is Ad(o^-1 j) on the free-flyer
        # columns, so Ad(aMo) Ad(oMj) = Ad(aMj), aMj = (Rx, px) = (R_ao Ro^T, p_ao - Rx po)
        Rx = _mm(R_ao, Ro[i].T)
        px = p_ao - _mv(Rx, po[i])
        for c in range(3):
            for r in range(3):
                G[6 * i + r, iv + c] += Rx[r, c]
                G[6 * i + 3 + r, iv + 3 + c] += Rx[r, c]
            # linear rows of an angular column: px x Rx[:, c]
            G[6 * i, iv + 3 + c] += px[1] * Rx[2, c] - px[2] * Rx[1, c]
            G[6 * i + 1, iv + 3 + c] += px[2] * Rx[0, c] - px[0] * Rx[2, c]
            G[6 * i + 2, iv + 3 + c] += px[0] * Rx[1, c] - px[1] * Rx[0, c]
    MiGt = np.ascontiguousarray(Minv) @ G.T  # BLAS for the (nv x nv) (nv x 6L) products
    S = G @ MiGt
    rhs = np.empty((n, 2))
    rhs[:, 0] = e
    rhs[:, 1] = G @ v
    x = MiGt @ cholesky_solve(S, rhs)
    return np.max(np.abs(e)), -x[:, 0], v - x[:, 1]


@_jit
def grasp_wrenches(lam, Hparent, Rl):
    """f_h (L, 6) on the object at the grasp points, world axes, from Pinocchio's stacked
    LOCAL 6-D contact forces ``lam`` (6L) on the arm grasp frames (parents' world placements
    Hparent, local rotations Rl): the arm pushes the object with the opposite wrench."""
    L = Rl.shape[0]
    f = np.empty((L, 6))
    for i in range(L):
        Rc = _place(Hparent[i], Rl[i], np.zeros(3))[0]
        f[i, :3] = -_mv(Rc, lam[6 * i:6 * i + 3])
        f[i, 3:] = -_mv(Rc, lam[6 * i + 3:6 * i + 6])
    return f


@_jit
def measurement(f_true, Hparent, Rl, pl, Rs, ps, q, v, iq, iv, Ro, po, bias, noise):
    """What the sensors report at a control instant, and the grasp gaps.

    Sensor i at (Rs[i], ps[i]) in the same parent joint as grasp frame i. Returns
    readings (L, 6) in sensor axes at the sensor origin (+ bias + noise, both sensor
    axes), f_world (L, 6) the readings mapped back to the grasp points, world axes
    (:class:`mobicoop.sensors.FTSensors` ``read`` / ``to_world``), gap (2,) the largest
    translation [m] and rotation [rad] of log6(aMo) over the loops, and the object twist
    [r_dot; omega] (6,), world axes [m/s, rad/s].
    """
    L = Rl.shape[0]
    Rg, pg = _grasp_frames(Hparent, Rl, pl)
    Rb, pb = _object_placement(q, iq)
    reading = np.empty((L, 6))
    f_world = np.empty((L, 6))
    gap = np.zeros(2)
    for i in range(L):
        RS, pS = _place(Hparent[i], Rs[i], ps[i])
        f = f_true[i]
        lever = pg[i] - pS
        reading[i, :3] = _mv(RS.T, f[:3]) + bias[:3] + noise[i, :3]
        reading[i, 3:] = _mv(RS.T, f[3:] + _cross(lever, f[:3])) + bias[3:] + noise[i, 3:]
        fw = _mv(RS, reading[i, :3])
        f_world[i, :3] = fw
        f_world[i, 3:] = _mv(RS, reading[i, 3:]) - _cross(lever, fw)
        R_o = _mm(Rb, Ro[i])
        p_o = _mv(Rb, po[i]) + pb
        e = log6(_mm(Rg[i].T, R_o), _mv(Rg[i].T, p_o - pg[i]))
        gap[0] = max(gap[0], math.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2))
        gap[1] = max(gap[1], math.sqrt(e[3] ** 2 + e[4] ** 2 + e[5] ** 2))
    vel = np.empty(6)
    vel[:3] = _mv(Rb, v[iv:iv + 3])
    vel[3:] = _mv(Rb, v[iv + 3:iv + 6])
    return reading, f_world, gap, vel


@_jit
def record_row(k, t, q, v, a, tau, f_true, f_meas, gap, d_pos, d_R, d_plat, d_w, has_desired,
               s_body, Npinv, iq, iqp, bounds, log_t, log_q, log_v, log_a, log_tau, log_f,
               log_fm, log_gap, log_w, log_plat, log_err, log_dpos, log_dR, log_dplat, log_dw):
    """Write row k of the run log; True when its errors are within ``bounds``.

    ``bounds`` (7,): the six error bounds in ``log_err`` order, then the grasp gap's.

    Writes t, q, v, a, tau, true and measured wrenches, grasp gap, the true internal
    wrench N^+ W_bar f_h, the platform pose (x, y, phi) and, with ``has_desired``, the
    desired values; ``log_err[k]`` = object position [m], orientation angle
    [rad], platform position [m], yaw [rad], internal force [N] and moment [N m] errors
    (zeros without a desired value).
    """
    L = s_body.shape[0]
    log_t[k] = t
    log_q[k] = q
    log_v[k] = v
    log_a[k] = a
    log_tau[k] = tau
    log_f[k] = f_true
    log_fm[k] = f_meas
    log_gap[k] = gap
    R, p = _object_placement(q, iq)
    w = _internal_wrench(f_true, _mm(s_body, R.T), Npinv)
    log_w[k] = w
    phi = math.atan2(q[iqp + 3], q[iqp + 2])
    log_plat[k, 0] = q[iqp]
    log_plat[k, 1] = q[iqp + 1]
    log_plat[k, 2] = phi
    err = log_err[k]
    err[:] = 0.0
    if has_desired:
        log_dpos[k] = d_pos
        log_dR[k] = d_R
        log_dplat[k] = d_plat
        log_dw[k] = d_w
        dp = d_pos - p
        err[0] = math.sqrt(dp[0] ** 2 + dp[1] ** 2 + dp[2] ** 2)
        Rr = _mm(d_R, R.T)
        cth = 0.5 * (Rr[0, 0] + Rr[1, 1] + Rr[2, 2] - 1.0)
        err[1] = math.acos(max(-1.0, min(1.0, cth)))
        err[2] = math.hypot(d_plat[0] - q[iqp], d_plat[1] - q[iqp + 1])
        err[3] = abs(_wrap(d_plat[2] - phi))
        ef = 0.0
        em = 0.0
        for i in range(L - 1):
            for r in range(3):
                ef += (d_w[6 * i + r] - w[6 * i + r]) ** 2
                em += (d_w[6 * i + 3 + r] - w[6 * i + 3 + r]) ** 2
        err[4] = math.sqrt(ef)
        err[5] = math.sqrt(em)
    ok = gap[0] <= bounds[6] and gap[1] <= bounds[6]
    for j in range(6):
        ok = ok and err[j] <= bounds[j]  # False for NaN
    return ok


# ----------------------------------------------------------------------------- constants
class GraspTables:
    """The fixed geometry the kernels need, read once from a model.

    Attributes:
        parents: L joint ids carrying ``arm{i}_grasp`` (and ``arm{i}_ft_sensor``).
        Rl, pl: (L, 3, 3), (L, 3) grasp frames in their parent joints.
        Rs, ps: the F/T sensor frames in the same joints.
        Ro, po: ``object_grasp{i}`` in the object joint.
        mask: (L, nv) bool, columns of v that move grasp frame i.
        idx: int64 (iq_object, iv_object, iq_platform, iv_platform, nv_robot).
    """

    def __init__(self, system, model: pin.Model):
        L = system.n_arms
        frames = model.frames
        self.parents = tuple(int(frames[f].parentJoint) for f in system.arm_grasp_ids)
        for fs, j in zip(system.ft_sensor_ids, self.parents, strict=True):
            if frames[fs].parentJoint != j:
                raise ModelError(f"F/T sensor frame {frames[fs].name!r} is not on the joint of "
                                 "its grasp frame; the compiled kernels need both on one joint")
        if not model.jointPlacements[system.object_joint_id].isIdentity():
            raise ModelError("the object's free-flyer joint must sit at the world origin "
                             "(identity joint placement) for the compiled kernels")

        def stack(ids):
            Ps = [frames[f].placement for f in ids]
            return np.array([P.rotation for P in Ps]), np.array([P.translation for P in Ps])

        self.Rl, self.pl = stack(system.arm_grasp_ids)
        self.Rs, self.ps = stack(system.ft_sensor_ids)
        self.Ro, self.po = stack(system.object_grasp_ids)
        self.mask = np.zeros((L, model.nv), dtype=np.bool_)
        for i, j in enumerate(self.parents):
            for k in model.supports[j]:
                jm = model.joints[k]
                if k > 0 and jm.nv > 0:
                    self.mask[i, jm.idx_v:jm.idx_v + jm.nv] = True
        self.idx = np.array([system.q_object.start, system.v_object.start,
                             system.q_platform.start, system.v_platform.start,
                             system.nv_robot], dtype=np.int64)
        self.model = model
        self.H = np.empty((L, 4, 4))  # scratch for parent_placements
        self._chains(model)

    _TYPES = {"JointModelRX": 1, "JointModelRY": 2, "JointModelRZ": 3,
              "JointModelRevoluteUnaligned": 0, "JointModelPlanar": 4}

    def _chains(self, model: pin.Model) -> None:
        """The joint chains of :func:`chain_placements` (``self.chains``), or None when a
        chain has a joint type it does not know (then Pinocchio's oMi are read)."""
        L = len(self.parents)
        chains = [[k for k in model.supports[j] if k > 0] for j in self.parents]
        n = max(len(c) for c in chains)
        jtype = np.full((L, n), -1, dtype=np.int64)
        jq = np.zeros((L, n), dtype=np.int64)
        jaxis = np.zeros((L, n, 3))
        jR = np.zeros((L, n, 3, 3))
        jp = np.zeros((L, n, 3))
        self.chains = None
        for i, chain in enumerate(chains):
            for k, j in enumerate(chain):
                jm = model.joints[j]
                t = self._TYPES.get(jm.shortname())
                if t is None:
                    return
                jtype[i, k], jq[i, k] = t, jm.idx_q
                if t == 0:
                    jaxis[i, k] = jm.extract().axis
                P = model.jointPlacements[j]
                jR[i, k], jp[i, k] = P.rotation, P.translation
        self.chains = (jtype, jq, jaxis, jR, jp)


def grasp_tables(system, model: pin.Model | None = None) -> GraspTables:
    """:class:`GraspTables` of ``system`` (its own model unless ``model`` is given)."""
    return GraspTables(system, model or system.model)


def parent_placements(data: pin.Data, tables: GraspTables, q: np.ndarray | None = None,
                      out: np.ndarray | None = None) -> np.ndarray:
    """(L, 4, 4) world placements of the grasp frames' parent joints at q.

    With q and known joint types: :func:`chain_placements` (1.3 us at L = 2, where reading
    Pinocchio's ``data.oMi`` from Python costs 0.7-1.5 us per joint); with q and another
    joint type: Pinocchio's forward kinematics at q, then ``data.oMi``; without q:
    ``data.oMi`` as the last kinematics pass left it. Written into ``out`` (default: the
    tables' scratch array) and returned."""
    H = tables.H if out is None else out
    if q is not None:
        if tables.chains is not None:
            return chain_placements(q, *tables.chains, H)
        pin.forwardKinematics(tables.model, data, q)
    oMi = data.oMi
    for i, j in enumerate(tables.parents):
        H[i] = oMi[j].homogeneous
    return H
