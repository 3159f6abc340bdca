"""Grasp geometry of the report: grasp maps and internal wrenches (eqs. 2-5, 21-25).

Conventions. Wrenches are [force; moment]. f_hi is applied BY arm i ON the object at
grasp point {e_i}; s_i runs from the object COM {E} to {e_i}; everything here is in world
axes. For L arms all functions take ``s`` of shape (L, 3).

* W_i = [[I, 0], [S_i, I]] (eq. 4) moves a wrench at {e_i} to {E}: f_b = sum_i W_i f_hi.
* W = [W_1 ... W_L] (eq. 3), W_bar = diag(W_i) (eq. 22), W_E = [I_6 ... I_6] (eq. 24),
  W_E^+ = (1/L) [I_6; ...; I_6].
* The internal-wrench basis N spans the null space of W_E (dimension 6(L-1)); we take
  consecutive differences, column block k = (e_k - e_{k+1}) x I_6, which for L = 2 is the
  report's [I_6; -I_6] (eq. 25, corrected per NOTES.md erratum 3).
* The measured internal wrench is f_int = N^+ W_bar f_h (erratum 4); for L = 2,
  f_int = (W_1 f_h1 - W_2 f_h2) / 2.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .exceptions import ModelError

__all__ = [
    "cross",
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
    "grasp_accelerations",
    "centripetal_accelerations",
]


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b for 3-vectors or (L, 3) stacks (one side may be a single vector); cheaper than
    ``np.cross`` for the small sizes of the control loop."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.ndim == 1 and b.ndim == 1:
        a0, a1, a2 = a.tolist()
        b0, b1, b2 = b.tolist()
        return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])
    if a.ndim == 1:  # a x b_i = S(a) b_i
        return b @ skew(a).T
    if b.ndim == 1:  # a_i x b = -S(b) a_i
        return -(a @ skew(b).T)
    out = np.empty(a.shape)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def skew(s: np.ndarray) -> np.ndarray:
    """S with S z = s x z."""
    s0, s1, s2 = np.asarray(s, dtype=float).tolist()
    return np.array([[0.0, -s2, s1], [s2, 0.0, -s0], [-s1, s0, 0.0]])


def grasp_map_i(s_i: np.ndarray) -> np.ndarray:
    """W_i (6x6) of eq. (4): wrench at {e_i} -> wrench at {E}, world axes."""
    W = np.eye(6)
    W[3:, :3] = skew(s_i)
    return W


def grasp_map(s: np.ndarray) -> np.ndarray:
    """W = [W_1 ... W_L] (6 x 6L), eq. (3)."""
    return np.hstack([grasp_map_i(si) for si in s])


def grasp_map_bar(s: np.ndarray) -> np.ndarray:
    """W_bar = diag(W_1 ... W_L) (6L x 6L), eq. (22)."""
    L = len(s)
    Wb = np.eye(6 * L)
    for i, si in enumerate(s):
        Wb[6 * i + 3:6 * i + 6, 6 * i:6 * i + 3] = skew(si)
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
        N[6 * k:6 * k + 6, 6 * k:6 * k + 6] = np.eye(6)
        N[6 * k + 6:6 * k + 12, 6 * k:6 * k + 6] = -np.eye(6)
    N.setflags(write=False)
    return N


def internal_basis_pinv(L: int) -> np.ndarray:
    """N^+ (6(L-1) x 6L), the Moore-Penrose pseudo-inverse of :func:`internal_basis`."""
    N = internal_basis(L)
    if N.shape[1] == 0:
        return np.zeros((0, 6 * L))
    return np.linalg.solve(N.T @ N, N.T)


def internal_wrench(f_h: np.ndarray, s: np.ndarray, N_pinv: np.ndarray | None = None) -> np.ndarray:
    """Measured internal wrench f_int = N^+ W_bar f_h (6(L-1)), NOTES erratum 4.

    Args:
        f_h: (6L,) or (L, 6) wrenches applied by the arms on the object at the grasp
            points, world axes [N, N m].
        s: (L, 3) grasp offsets s_i, world axes [m].
    """
    L = len(s)
    f = np.asarray(f_h, float).reshape(L, 6)
    fE = f.copy()
    fE[:, 3:] += cross(s, f[:, :3])  # W_bar f_h, each wrench moved to {E}
    if N_pinv is None:
        N_pinv = internal_basis_pinv(L)
    return N_pinv @ fE.ravel()


def distribute_wrench(f_b: np.ndarray, f_int: np.ndarray, s: np.ndarray) -> np.ndarray:
    """f_h = W_bar^-1 (W_E^+ f_b + N f_int) (6L,), the load split of eqs. (25), (26), (31).

    Args:
        f_b: Wrench to apply on the object at {E}, world axes [N, N m].
        f_int: Internal wrench (6(L-1)) in the basis of :func:`internal_basis`.
        s: (L, 3) grasp offsets, world axes [m].
    """
    L = len(s)
    fE = (internal_basis(L) @ f_int).reshape(L, 6) + np.asarray(f_b) / L
    fE[:, 3:] -= cross(s, fE[:, :3])  # W_i^-1 = [[I, 0], [-S_i, I]]
    return fE.ravel()


def centripetal_accelerations(omega: np.ndarray, s: np.ndarray) -> np.ndarray:
    """a_c (6L) of eq. (5): [omega x (omega x s_i); 0] for each grasp, world axes [m/s^2]."""
    L = len(s)
    out = np.zeros((L, 6))
    out[:, :3] = cross(omega, cross(omega, s))
    return out.ravel()


def grasp_accelerations(a_b: np.ndarray, omega: np.ndarray, s: np.ndarray) -> np.ndarray:
    """a_h = W^T a_b + a_c (6L), eqs. (5), (16): classical accelerations of the grasp points.

    Args:
        a_b: Object acceleration [r_ddot; omega_dot] at its COM, world axes.
        omega: Object angular velocity, world axes [rad/s].
        s: (L, 3) grasp offsets, world axes [m].
    """
    L = len(s)
    out = np.empty((L, 6))
    out[:, :3] = a_b[:3] + cross(a_b[3:], s) + cross(omega, cross(omega, s))
    out[:, 3:] = a_b[3:]
    return out.ravel()


def _check_L(L: int) -> None:
    if isinstance(L, bool) or not isinstance(L, int | np.integer) or L < 1:
        raise ModelError(f"number of arms L must be an integer >= 1, got {L!r}")
