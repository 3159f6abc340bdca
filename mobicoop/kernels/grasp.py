"""Grasp geometry of the report: grasp maps and internal wrenches (eqs. 3-5, 16, 22-25).

Conventions. Wrenches are [force; moment]. f_hi is applied BY arm i ON the object at
grasp point {e_i}; s_i runs from the object COM {E} to {e_i}; everything here is in world
axes. For L arms the functions take ``s`` of shape (L, 3) and wrenches ``f_h`` of shape
(L, 6) (or stacked (6L,) where a name says so).

* W_i = [[I, 0], [S_i, I]] (eq. 4) moves a wrench at {e_i} to {E}: f_b = sum_i W_i f_hi.
* W = [W_1 ... W_L] (eq. 3), W_bar = diag(W_i) (eq. 22), W_E = [I_6 ... I_6] (eq. 24),
  W_E^+ = (1/L) [I_6; ...; I_6].
* The internal-wrench basis N spans the null space of W_E (dimension 6(L-1)); block k
  is (e_k - e_{k+1}) x I_6, which for L = 2 is the report's [I_6; -I_6] (eq. 25, corrected
  per docs/errata.md, items 3 and 16). The internal wrench is expressed at {E}, world axes.
* The measured internal wrench is f_int = N^+ W_bar f_h (docs/errata.md, item 4); for L = 2,
  f_int = (W_1 f_h1 - W_2 f_h2) / 2.

The per-cycle formulas are compiled (Numba) and called both by the fused controller
cycles and by ordinary Python callers; the constant matrices (W_E, N, N^+) are NumPy.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..exceptions import ModelError
from .linalg import cross3, jit, mv

__all__ = [
    "skew",
    "grasp_map_i",
    "grasp_map",
    "grasp_map_bar",
    "W_E",
    "W_E_pinv",
    "internal_basis",
    "internal_basis_pinv",
    "internal_wrench",
    "distribute_wrench",
    "to_com",
    "from_com",
    "resultant",
    "basis_apply",
    "basis_pinv_apply",
    "grasp_accelerations",
    "centripetal_accelerations",
    "object_twist_from_grasp",
    "object_pose_from_grasp",
]


@jit
def skew(s):
    """S (3, 3) with S z = s x z."""
    return np.array([[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]])


@jit
def grasp_map_i(s_i):
    """W_i (6, 6) of eq. (4): wrench at {e_i} -> wrench at {E}, world axes."""
    W = np.eye(6)
    W[3:, :3] = skew(s_i)
    return W


@jit
def grasp_map(s):
    """W = [W_1 ... W_L] (6, 6L), eq. (3)."""
    L = s.shape[0]
    W = np.zeros((6, 6 * L))
    for i in range(L):
        W[:, 6 * i : 6 * i + 6] = grasp_map_i(s[i])
    return W


@jit
def grasp_map_bar(s):
    """W_bar = diag(W_1 ... W_L) (6L, 6L), eq. (22)."""
    L = s.shape[0]
    Wb = np.eye(6 * L)
    for i in range(L):
        Wb[6 * i + 3 : 6 * i + 6, 6 * i : 6 * i + 3] = skew(s[i])
    return Wb


def W_E(L: int) -> np.ndarray:
    """W_E = [I_6 ... I_6] (6 x 6L), eq. (24)."""
    _check_L(L)
    return np.tile(np.eye(6), (1, L))


def W_E_pinv(L: int) -> np.ndarray:
    """W_E^+ = (1/L) [I_6; ...; I_6] (6L x 6), the even load split of eq. (25)."""
    _check_L(L)
    return np.tile(np.eye(6), (L, 1)) / L


def internal_basis(L: int) -> np.ndarray:
    """N (6L x 6(L-1)) spanning null(W_E); block k is (e_k - e_{k+1}) x I_6.

    For L = 2 this is the report's W_E null = [I_6; -I_6]. For L = 1 it is empty (6 x 0).
    The array is cached and read-only.
    """
    _check_L(L)
    return _internal_basis(int(L))


@lru_cache(maxsize=16)
def _internal_basis(L: int) -> np.ndarray:
    N = np.zeros((6 * L, 6 * (L - 1)))
    for k in range(L - 1):
        N[6 * k : 6 * k + 6, 6 * k : 6 * k + 6] = np.eye(6)
        N[6 * k + 6 : 6 * k + 12, 6 * k : 6 * k + 6] = -np.eye(6)
    N.setflags(write=False)
    return N


def internal_basis_pinv(L: int) -> np.ndarray:
    """N^+ (6(L-1) x 6L), the Moore-Penrose pseudo-inverse of :func:`internal_basis`."""
    N = internal_basis(L)
    if N.shape[1] == 0:
        return np.zeros((0, 6 * L))
    return np.linalg.solve(N.T @ N, N.T)


@jit
def to_com(f_h, s):
    """W_bar f_h as (L, 6) (eq. 22): each grasp wrench f_h (L, 6) moved to {E}, moment
    + s_i x f_i."""
    L = s.shape[0]
    out = np.empty((L, 6))
    for i in range(L):
        m = cross3(s[i], f_h[i, :3])
        for r in range(3):
            out[i, r] = f_h[i, r]
            out[i, 3 + r] = f_h[i, 3 + r] + m[r]
    return out


@jit
def from_com(fE, s):
    """W_bar^-1 fE in place on (L, 6) and returned: W_i^-1 = [[I, 0], [-S(s_i), I]]."""
    for i in range(s.shape[0]):
        m = cross3(s[i], fE[i, :3])
        for r in range(3):
            fE[i, 3 + r] -= m[r]
    return fE


@jit
def resultant(f_h, s):
    """W f_h (6,): the wrench of all grasps f_h (L, 6) at {E} (eq. 3)."""
    w = np.zeros(6)
    for i in range(s.shape[0]):
        m = cross3(s[i], f_h[i, :3])
        for r in range(3):
            w[r] += f_h[i, r]
            w[3 + r] += f_h[i, 3 + r] + m[r]
    return w


@jit
def basis_apply(f_int, L):
    """N f_int as (L, 6) (:func:`internal_basis`): block i = y_i - y_{i-1} with y_0 = y_L = 0,
    y_k = f_int[6k:6k+6]."""
    out = np.zeros((L, 6))
    for k in range(L - 1):
        for r in range(6):
            out[k, r] += f_int[6 * k + r]
            out[k + 1, r] -= f_int[6 * k + r]
    return out


@jit
def basis_pinv_apply(x):
    """N^+ x (6(L-1),) for x (L, 6), in closed form: the y with N y = x - mean(x), y_k =
    sum_{i<=k} (x_i - mean x) (N^+ = (N^T N)^-1 N^T, N y = (I - W_E^+ W_E) x)."""
    L = x.shape[0]
    mean = np.zeros(6)
    for i in range(L):
        for r in range(6):
            mean[r] += x[i, r]
    mean /= L
    y = np.empty(6 * (L - 1))
    acc = np.zeros(6)
    for k in range(L - 1):
        for r in range(6):
            acc[r] += x[k, r] - mean[r]
            y[6 * k + r] = acc[r]
    return y


@jit
def internal_wrench(f_h, s):
    """Measured internal wrench f_int = N^+ W_bar f_h (6(L-1),), docs/errata.md item 4.

    Args:
        f_h: (L, 6) wrenches applied by the arms on the object at the grasp points,
            world axes [N, N m].
        s: (L, 3) grasp offsets s_i, world axes [m].
    """
    return basis_pinv_apply(to_com(f_h, s))


@jit
def distribute_wrench(f_b, f_int, s):
    """f_h = W_bar^-1 (W_E^+ f_b + N f_int) (6L,), the load split of eqs. (25), (26), (31).

    Args:
        f_b: (6,) wrench to apply on the object at {E}, world axes [N, N m].
        f_int: (6(L-1),) internal wrench in the basis N of :func:`internal_basis`.
        s: (L, 3) grasp offsets, world axes [m].
    """
    L = s.shape[0]
    fE = basis_apply(f_int, L)
    for i in range(L):
        fE[i] += f_b / L
    return from_com(fE, s).reshape(6 * L)


@jit
def centripetal_accelerations(omega, s):
    """a_c (6L,) of eq. (5): [omega x (omega x s_i); 0] for each grasp, world axes [m/s^2]."""
    L = s.shape[0]
    out = np.zeros(6 * L)
    for i in range(L):
        out[6 * i : 6 * i + 3] = cross3(omega, cross3(omega, s[i]))
    return out


@jit
def grasp_accelerations(a_b, omega, s):
    """a_h = W^T a_b + a_c (6L,), eqs. (5), (16): classical accelerations of the grasp
    points, world axes [m/s^2, rad/s^2].

    Args:
        a_b: (6,) object acceleration [r_ddot; omega_dot] at its COM, world axes.
        omega: (3,) object angular velocity, world axes [rad/s].
        s: (L, 3) grasp offsets, world axes [m].
    """
    a_c = centripetal_accelerations(omega, s)
    L = s.shape[0]
    for i in range(L):
        a_c[6 * i : 6 * i + 3] += a_b[:3] + cross3(a_b[3:], s[i])
        a_c[6 * i + 3 : 6 * i + 6] = a_b[3:]
    return a_c


@jit
def object_twist_from_grasp(v_grasp, s_i):
    """Object twist [r_dot_b; omega_b] (6,) at its COM {E}, world axes, from the twist
    (6,) of grasp frame i at its origin, world axes (rigid grasp): r_dot_b = v_i -
    omega x s_i."""
    out = np.empty(6)
    out[3:] = v_grasp[3:]
    out[:3] = v_grasp[:3] - cross3(v_grasp[3:], s_i)
    return out


def _check_L(L: int) -> None:
    if isinstance(L, bool) or not isinstance(L, int | np.integer) or L < 1:
        raise ModelError(f"number of arms L must be an integer >= 1, got {L!r}")


@jit
def object_pose_from_grasp(R_grasp, p_grasp, R_og, p_og):
    """Object COM frame {E} in the world (R (3, 3), p (3,)) from the world placement of an
    arm grasp frame and the placement (R_og, p_og) of the matching ``object_grasp{i}`` in
    the object frame (rigid grasp: the two frames coincide): oMb = oMe (bMe)^-1."""
    R = np.empty((3, 3))
    for r in range(3):
        for c in range(3):
            R[r, c] = R_grasp[r, 0] * R_og[c, 0] + R_grasp[r, 1] * R_og[c, 1] + R_grasp[r, 2] * R_og[c, 2]
    p = p_grasp - mv(R, p_og)
    return R, p
