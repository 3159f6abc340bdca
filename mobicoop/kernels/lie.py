"""SO(3) and SE(3) maps needed inside the compiled cycles.

Pinocchio computes these (``pin.log3``, ``pin.log6``, ``pin.Quaternion.matrix``), and
every Python-level caller in mobicoop uses Pinocchio's. The copies here exist for one
reason: the fused controller cycles, the loop projection and the run log are compiled
(Numba) and cannot call Pinocchio, and leaving the compiled code for one ``pin.log3``
costs more than the whole log (docs/development.md). ``tests/test_lie.py`` checks each against
Pinocchio, at angles near 0 and near pi.
"""

from __future__ import annotations

import math

import numpy as np

from .linalg import jit

__all__ = ["quat_to_matrix", "log3", "log6", "jlog6", "rotation_angle"]


@jit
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


@jit
def log3(R):
    """w (3,) with exp(w^) = R; angle in [0, pi], accurate near 0 and near pi [rad]."""
    vx = 0.5 * (R[2, 1] - R[1, 2])  # sin(t) a
    vy = 0.5 * (R[0, 2] - R[2, 0])
    vz = 0.5 * (R[1, 0] - R[0, 1])
    c = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)  # cos(t)
    s = math.sqrt(vx * vx + vy * vy + vz * vz)
    t = math.atan2(s, c)
    w = np.empty(3)
    if t < math.pi - 1e-3:
        f = 1.0 + t * t / 6.0 if t < 1e-4 else t / s  # t / sin(t)
        w[0], w[1], w[2] = f * vx, f * vy, f * vz
        return w
    # near pi: axis from the symmetric part, (R + R^T)/2 - c I = (1 - c) a a^T
    k = 0
    for j in range(1, 3):
        if R[j, j] > R[k, k]:
            k = j
    for j in range(3):
        w[j] = 0.5 * (R[j, k] + R[k, j])
    w[k] -= c
    f = t / math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    if w[0] * vx + w[1] * vy + w[2] * vz < 0.0:
        f = -f
    w[0], w[1], w[2] = f * w[0], f * w[1], f * w[2]
    return w


@jit
def log6(R, p):
    """[v; w] (6,) with exp([v; w]^) = (R, p): w = log3(R), v = V(w)^-1 p
    = p - w x p / 2 + b w x (w x p)."""
    w = log3(R)
    t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    t = math.sqrt(t2)
    if t < 1e-2:  # series: the closed form cancels catastrophically at small angles
        b = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1209600.0
    else:  # 1 - cos t = 2 sin^2(t / 2), without cancellation
        sh = math.sin(0.5 * t)
        b = (1.0 - t * math.sin(t) / (4.0 * sh * sh)) / t2
    ux = w[1] * p[2] - w[2] * p[1]  # u = w x p
    uy = w[2] * p[0] - w[0] * p[2]
    uz = w[0] * p[1] - w[1] * p[0]
    out = np.empty(6)
    out[0] = p[0] - 0.5 * ux + b * (w[1] * uz - w[2] * uy)
    out[1] = p[1] - 0.5 * uy + b * (w[2] * ux - w[0] * uz)
    out[2] = p[2] - 0.5 * uz + b * (w[0] * uy - w[1] * ux)
    out[3], out[4], out[5] = w[0], w[1], w[2]
    return out


@jit
def jlog6(R, p):
    """Jlog6 (6, 6) of the placement (R, p): the derivative of log6 with respect to a
    local (right) perturbation, [[A, B], [0, A]] in [v; w] order, A = Jlog3(w) = alpha I
    + beta w w^T + [w]x / 2 (w = log3(R), t = |w|, alpha = (t / 2) cot(t / 2), beta = (1 -
    alpha) / t^2), B = C A with C = (beta'/t (w.p) w - (t^2 beta'/t + 2 beta) p) w^T + beta
    w p^T + beta (w.p) I + [p]x / 2 (Pinocchio's ``Jlog6`` formulas; below t = 1e-2 the
    Taylor series of alpha, beta and beta'/t, where the closed forms cancel)."""
    w = log3(R)
    t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    t = math.sqrt(t2)
    if t < 1e-2:
        alpha = 1.0 - t2 / 12.0 - t2 * t2 / 720.0 - t2 * t2 * t2 / 30240.0
        beta = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0 + t2 * t2 * t2 / 1209600.0
        bdot = 1.0 / 360.0 + t2 / 7560.0 + t2 * t2 / 201600.0 + t2 * t2 * t2 / 5987520.0
    else:
        st = math.sin(t)
        sh = math.sin(0.5 * t)
        inv = 1.0 / (4.0 * sh * sh)  # 1 / (2 (1 - cos t))
        alpha = t * st * inv
        beta = (1.0 - alpha) / t2
        bdot = -2.0 / (t2 * t2) + (1.0 + st / t) / t2 * inv
    A = np.empty((3, 3))
    for r in range(3):
        for c in range(3):
            A[r, c] = beta * w[r] * w[c]
        A[r, r] += alpha
    A[0, 1] -= 0.5 * w[2]
    A[0, 2] += 0.5 * w[1]
    A[1, 0] += 0.5 * w[2]
    A[1, 2] -= 0.5 * w[0]
    A[2, 0] -= 0.5 * w[1]
    A[2, 1] += 0.5 * w[0]
    wp = w[0] * p[0] + w[1] * p[1] + w[2] * p[2]
    C = np.empty((3, 3))
    for r in range(3):
        v3 = bdot * wp * w[r] - (t2 * bdot + 2.0 * beta) * p[r]
        for c in range(3):
            C[r, c] = v3 * w[c] + beta * w[r] * p[c]
        C[r, r] += wp * beta
    C[0, 1] -= 0.5 * p[2]
    C[0, 2] += 0.5 * p[1]
    C[1, 0] += 0.5 * p[2]
    C[1, 2] -= 0.5 * p[0]
    C[2, 0] -= 0.5 * p[1]
    C[2, 1] += 0.5 * p[0]
    out = np.zeros((6, 6))
    for r in range(3):
        for c in range(3):
            out[r, c] = A[r, c]
            out[3 + r, 3 + c] = A[r, c]
            acc = 0.0
            for k in range(3):
                acc += C[r, k] * A[k, c]
            out[r, 3 + c] = acc
    return out


@jit
def rotation_angle(R_des, R):
    """Angle [rad] of the rotation between two orientations, in [0, pi]:
    acos((trace(R_des R^T) - 1) / 2), clipped."""
    c = 0.0
    for i in range(3):
        for k in range(3):
            c += R_des[i, k] * R[i, k]
    c = 0.5 * (c - 1.0)
    return math.acos(max(-1.0, min(1.0, c)))
