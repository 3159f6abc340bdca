r"""Load distributions: how the object wrench f_b is shared among the L grasps.

Conventions (those of :mod:`mobicoop.kernels.grasp`). Wrenches are [force; moment]. ``f_h``
(L, 6) is applied BY arm i ON the object at its grasp point {e_i}, world axes. ``s``
(L, 3) runs from the object COM {E} to {e_i}, world axes [m]. ``f_b`` (6,) is the wrench
the arms must apply on the object at {E}, world axes [N, N m]. W = [W_1 ... W_L]
(eq. 3), W_bar = diag(W_i) (eq. 22), W_E = [I_6 ... I_6] (eq. 24), and N (6L x 6(L-1)) the
report's internal basis with block k = (e_k - e_{k+1}) x I_6 (eq. 25, docs/errata.md, item 3).

Unified formulation
-------------------
A load distribution is a motion-inducing inverse G# (6L x 6) with W G# = I_6. With it

.. math::

    \text{split:}\quad f_h = G^\# f_b + \bar W^{-1} N f_{int}, \qquad
    \text{measured:}\quad f_{int} = N^+ \bar W (f_h - G^\# W f_h).

Derivation. W = W_E W_bar (the moment of each grasp wrench about {E} is the moment of
W_i f_hi), so W W_bar^-1 N = W_E N = 0 and W f_h = W G# f_b = f_b: every split realises the
object wrench for any f_int. Conversely, for f_h from the split, W f_h = f_b, so
f_h - G# W f_h = W_bar^-1 N f_int and N^+ W_bar (f_h - G# W f_h) = N^+ N f_int = f_int
(N has full column rank). The measured form is thus the exact left inverse of the split;
two distributions differ only in G#, i.e. in which grasp wrenches they call "zero
internal wrench".

Distributions (one G# each)
---------------------------
``equal``
    The report's eq. (25): G# = W_bar^-1 W_E^+, the object wrench split equally at {E}
    and moved to each grasp: f_hi = W_i^-1 f_b / L, i.e. force f / L and moment
    n_b / L - s_i x f / L. Its measured form reduces to N^+ W_bar f_h (docs/errata.md, item 4),
    because N^+ W_E^+ = 0. The moments -s_i x f / L are real bending moments (docs/errata.md, item 12;
    12.3 N m per gripper for the 10 kg block held 0.25 m either side of its COM at rest).
``min-norm``
    G# = W^+ = W^T (W W^T)^-1, the Moore-Penrose inverse of the grasp map written at the
    object COM {E}: the grasp wrenches of least Euclidean norm sum_i (|f_i|^2 + |n_i|^2)
    (SI units, N and N m weighted alike) that realise f_b. Note: the solution does not
    depend on the reference point. Writing the map at another point c multiplies it by
    the invertible T_c = [[I, 0], [-S(c), I]] and the object wrench by the same T_c, and
    (T_c W)^+ T_c = W^+; the reference point only fixes where f_b is given.
``non-squeezing``
    S. Erhart and S. Hirche, "Internal force analysis and load distribution for
    cooperative multi-robot manipulation", IEEE Transactions on Robotics, 2015, and
    S. Erhart, "Cooperative multi-robot manipulation under uncertain kinematic grasp
    parameters", TU Munchen dissertation, 2016 (load-distribution chapter). Their
    construction, as we use it: internal wrenches are defined physically, from the
    kinematic constraint of the rigid grasp, and a load distribution is non-squeezing when
    it is the weighted inverse whose metric is that of virtual rigid bodies at the grasp
    points (masses m_i*, rotational inertias J_i*) with the object reference point at the
    centre of mass of the virtual masses: G_ns = M* W_c^T (W_c M* W_c^T)^-1,
    M* = blkdiag(m_i* I_3, J_i*), W_c the grasp map at that point, i.e. each grasp gets
    its virtual body's inertia times the acceleration W_ci^T a_c of the rigid motion.
    (Our search corpus held only the openings of these texts, so the equations here are
    re-derived from that construction, not transcribed; no equation numbers are quoted.)
    Here: equal virtual masses, so the reference point is the geometric centre of the
    grasp points, c = (1/L) sum_i s_i (from {E}, world axes), and J_i* = m_i* rho^2 I_3
    with rho = :data:`VIRTUAL_INERTIA_RADIUS_M`. Each grasp then gets exactly what its
    virtual body needs to follow the rigid motion the wrench causes:

    .. math::

        a = f / L, \quad \alpha = J_c^{-1} n_c, \quad f_i = a + \alpha \times r_i,
        \quad n_i = \rho^2 \alpha,

    with r_i = s_i - c, n_c = n_b - c x f the moment about c and
    J_c = sum_i (rho^2 I + |r_i|^2 I - r_i r_i^T). Nothing is left for the object to carry
    between the grasps: no squeeze, stretch, twist or bend. At rest this gives each
    gripper its share of the weight and, when c is the COM, no moment.

    With rho = 1 m this is the Moore-Penrose inverse (the metric blkdiag(I, rho^2 I) is
    then the identity and the reference point does not matter, see ``min-norm``): the
    Erhart-Hirche non-squeezing inverse with unit virtual masses and inertias *is* the
    minimum-norm split, and the issue's "qp equals min-norm when no limit is active"
    holds for every grasp geometry. We keep rho = 1 m for that reason; a smaller rho
    (still non-squeezing) moves moment demands from gripper moments into force couples.
    The formula is implemented separately (decoupled 3 x 3 solve at c) and checked
    against the Moore-Penrose form in tests/test_distribution.py.

    Caveat: "non-squeezing" is relative to the virtual-body model; velocity terms (the
    centripetal tension that keeps the virtual masses on their circles) are not part of
    G# f_b and are not counted as internal loading here.
``qp``
    Torque-aware allocation (:class:`~mobicoop.kernels.torque_aware.TorqueAwareSplit`):
    closest to the non-squeezing split of the desired internal wrench, torque limits
    hard, W f_h = f_b exact. Its internal wrench is defined as non-squeezing's.

Literature we looked for: A. Zambelli Bais, S. Erhart, L. Zaccarian, S. Hirche, "Dynamic
load distribution in cooperative manipulation tasks", IROS 2015 (time-varying load
shares; not used here). J. Flight and C. Gosselin, "A generalized theory of load
distribution in redundantly-actuated robotic systems", arXiv:2603.11431 (2026): found
(abstract only in our corpus); it characterises the feasible set of wrench distributions
with explicit, linear-in-L solutions. We did not use its formulas.

All compiled functions share one signature so the controllers' compiled cycles and plain
Python callers use the same code: ``split_<name>(f_b (6,), f_int (6(L-1),), s (L, 3)) ->
f_h (6L,)`` and ``internal_<name>(f_h (L, 6), s (L, 3)) -> f_int (6(L-1),)``, plus the
dispatchers :func:`split` and :func:`internal` that take the int code of
:data:`DISTRIBUTION_CODES`.
"""

from __future__ import annotations

import math

import numpy as np

from .._moved import moved_name
from ..exceptions import ConfigurationError
from .grasp import (
    basis_apply,
    basis_pinv_apply,
    distribute_wrench,
    from_com,
    internal_wrench,
    resultant,
    to_com,
)
from .linalg import cross3, jit

__all__ = [
    "DISTRIBUTIONS",
    "DISTRIBUTION_CODES",
    "VIRTUAL_INERTIA_RADIUS_M",
    "check_distribution",
    "distribution_code",
    "split",
    "internal",
    "split_equal",
    "internal_equal",
    "split_min_norm",
    "internal_min_norm",
    "split_non_squeezing",
    "internal_non_squeezing",
    "motion_inverse",
    "internal_loading",
    "gripper_moment_max",
    "squeeze_wrench",
]

DISTRIBUTIONS = ("equal", "min-norm", "non-squeezing", "qp")
"""Valid ``load_distribution`` names; ``equal`` (the report's eq. 25) is the default."""

DISTRIBUTION_CODES = {"equal": 0, "min-norm": 1, "non-squeezing": 2, "qp": 3}
"""Int code of each name, for the compiled dispatchers :func:`split` and :func:`internal`."""

VIRTUAL_INERTIA_RADIUS_M = 1.0
"""rho [m]: the virtual grasp bodies' rotational inertia J_i* = m_i* rho^2 I of the
non-squeezing distribution (1 m: the Moore-Penrose metric, see the module docstring)."""

_RHO2 = VIRTUAL_INERTIA_RADIUS_M**2


def check_distribution(name: str) -> str:
    """``name`` if it is one of :data:`DISTRIBUTIONS`, else ConfigurationError listing them."""
    if not isinstance(name, str) or name not in DISTRIBUTIONS:
        raise ConfigurationError(f"unknown load distribution {name!r}; valid: {', '.join(DISTRIBUTIONS)}")
    return name


def distribution_code(name: str) -> int:
    """The int code of a distribution name (checked), for :func:`split` / :func:`internal`."""
    return DISTRIBUTION_CODES[check_distribution(name)]


# ----------------------------------------------------------------------------- pieces
# the grasp maps are grasp.py's: W_bar (to_com), W_bar^-1 (from_com), W (resultant), N
# (basis_apply), N^+ (basis_pinv_apply)


@jit
def _weighted_pinv(w, r, rho2):
    """argmin sum_i |f_i|^2 + |n_i|^2 / rho2 subject to sum_i W_i(r) f_hi = w (wrench w at
    the point the offsets r (L, 3) start from): f_hi = D W_i^T lam with D = diag(I, rho2 I)
    and K lam = w, K = sum_i W_i D W_i^T = [[L I, -S(sum r)], [S(sum r), sum (|r_i|^2 I -
    r_i r_i^T) + L rho2 I]]. Returns (L, 6)."""
    L = r.shape[0]
    K = np.zeros((6, 6))
    sr = np.zeros(3)
    for i in range(L):
        sr += r[i]
        rr = r[i, 0] ** 2 + r[i, 1] ** 2 + r[i, 2] ** 2
        for a in range(3):
            for b in range(3):
                K[3 + a, 3 + b] -= r[i, a] * r[i, b]
            K[3 + a, 3 + a] += rr + rho2
    for a in range(3):
        K[a, a] = L
    # S(sum r) in the lower-left block, S(sum r)^T in the upper-right one
    K[4, 0], K[5, 0], K[3, 1], K[5, 1], K[3, 2], K[4, 2] = sr[2], -sr[1], -sr[2], sr[0], sr[1], -sr[0]
    for a in range(3):
        for b in range(3):
            K[a, 3 + b] = K[3 + b, a]
    lam = np.linalg.solve(K, w)
    out = np.empty((L, 6))
    for i in range(L):
        t = cross3(r[i], lam[3:])  # W_i^T lam = [lam_f - r_i x lam_n; lam_n]
        for a in range(3):
            out[i, a] = lam[a] - t[a]
            out[i, 3 + a] = rho2 * lam[3 + a]
    return out


@jit
def _motion_min_norm(f_b, s):
    """G# f_b (L, 6) of ``min-norm``: W^+ f_b, grasp map at the COM {E}."""
    return _weighted_pinv(f_b, s, 1.0)


@jit
def _motion_non_squeezing(f_b, s):
    """G# f_b (L, 6) of ``non-squeezing`` (Erhart & Hirche 2015), reference point the grasp
    centroid c: a = f / L, alpha = J_c^-1 n_c, f_i = a + alpha x r_i, n_i = rho^2 alpha."""
    L = s.shape[0]
    c = np.zeros(3)
    for i in range(L):
        c += s[i]
    c /= L
    r = np.empty((L, 3))
    for i in range(L):
        r[i] = s[i] - c
    f = f_b[:3]
    n_c = f_b[3:] - cross3(c, f)  # moment about c
    Jc = np.zeros((3, 3))
    for i in range(L):
        rr = r[i, 0] ** 2 + r[i, 1] ** 2 + r[i, 2] ** 2
        for a in range(3):
            for b in range(3):
                Jc[a, b] -= r[i, a] * r[i, b]
            Jc[a, a] += rr + _RHO2
    alpha = np.linalg.solve(Jc, n_c)
    out = np.empty((L, 6))
    for i in range(L):
        t = cross3(alpha, r[i])
        for a in range(3):
            out[i, a] = f[a] / L + t[a]
            out[i, 3 + a] = _RHO2 * alpha[a]
    return out


@jit
def _split_with(motion, f_int, s):
    L = s.shape[0]
    out = motion + from_com(basis_apply(f_int, L), s)
    return out.reshape(6 * L)


@jit
def _internal_with(f_h, motion, s):
    return basis_pinv_apply(to_com(f_h - motion, s))


# ----------------------------------------------------------------------------- public, compiled
#: The report's equal split (eqs. 25, 26, 31) and its measured internal wrench (N^+ W_bar
#: f_h): :func:`mobicoop.kernels.grasp.distribute_wrench` and :func:`mobicoop.kernels.grasp.internal_wrench`.
split_equal = distribute_wrench
internal_equal = internal_wrench


@jit
def split_min_norm(f_b, f_int, s):
    """f_h (6L,) = W^+ f_b + W_bar^-1 N f_int (Moore-Penrose, grasp map at the COM)."""
    return _split_with(_motion_min_norm(f_b, s), f_int, s)


@jit
def internal_min_norm(f_h, s):
    """f_int (6(L-1),) = N^+ W_bar (f_h - W^+ W f_h)."""
    return _internal_with(f_h, _motion_min_norm(resultant(f_h, s), s), s)


@jit
def split_non_squeezing(f_b, f_int, s):
    """f_h (6L,) = G_ns f_b + W_bar^-1 N f_int (Erhart & Hirche's non-squeezing inverse)."""
    return _split_with(_motion_non_squeezing(f_b, s), f_int, s)


@jit
def internal_non_squeezing(f_h, s):
    """f_int (6(L-1),) = N^+ W_bar (f_h - G_ns W f_h): zero exactly when nothing squeezes."""
    return _internal_with(f_h, _motion_non_squeezing(resultant(f_h, s), s), s)


@jit
def split(code, f_b, f_int, s):
    """f_h (6L,) of the distribution with int ``code`` (:data:`DISTRIBUTION_CODES`).

    For ``qp`` (3) this is the QP's reference, the non-squeezing split; the torque-aware
    correction is :class:`~mobicoop.kernels.torque_aware.TorqueAwareSplit` (Python level, proxsuite)."""
    if code == 0:
        return split_equal(f_b, f_int, s)
    if code == 1:
        return split_min_norm(f_b, f_int, s)
    if code == 2 or code == 3:
        return split_non_squeezing(f_b, f_int, s)
    raise ValueError("unknown load-distribution code (valid: 0 equal, 1 min-norm, 2 non-squeezing, 3 qp)")


@jit
def internal(code, f_h, s):
    """Measured internal wrench (6(L-1),) of f_h (L, 6) in the definition of ``code``
    (``qp`` uses non-squeezing's)."""
    if code == 0:
        return internal_equal(f_h, s)
    if code == 1:
        return internal_min_norm(f_h, s)
    if code == 2 or code == 3:
        return internal_non_squeezing(f_h, s)
    raise ValueError("unknown load-distribution code (valid: 0 equal, 1 min-norm, 2 non-squeezing, 3 qp)")


@jit
def motion_inverse(code, s):
    """G# (6L x 6) of ``code`` as a matrix (column k = split of the unit wrench e_k)."""
    L = s.shape[0]
    G = np.empty((6 * L, 6))
    z = np.zeros(6 * (L - 1))
    for k in range(6):
        e = np.zeros(6)
        e[k] = 1.0
        G[:, k] = split(code, e, z, s)
    return G


@jit
def _null_map(s):
    """W_bar^-1 N (6L x 6(L-1)): the grasp wrenches of unit internal coordinates."""
    L = s.shape[0]
    Z = np.empty((6 * L, 6 * (L - 1)))
    for k in range(6 * (L - 1)):
        e = np.zeros(6 * (L - 1))
        e[k] = 1.0
        Z[:, k] = from_com(basis_apply(e, L), s).reshape(6 * L)
    return Z


@jit
def internal_loading(f_h, s):
    """Internal loading of the true grasp wrenches f_h (L, 6), Erhart-Hirche sense.

    The part of f_h no rigid motion needs: d = f_h - G_ns W f_h, with G_ns the
    non-squeezing inverse; d = 0 exactly when nothing squeezes, stretches, twists or
    bends the object. Returns (largest |force| of d_i over the grasps [N], largest
    |moment| of d_i [N m]); forces and moments at each grasp point, world axes.
    """
    d = f_h - _motion_non_squeezing(resultant(f_h, s), s)
    fmax = 0.0
    mmax = 0.0
    for i in range(s.shape[0]):
        fmax = max(fmax, math.sqrt(d[i, 0] ** 2 + d[i, 1] ** 2 + d[i, 2] ** 2))
        mmax = max(mmax, math.sqrt(d[i, 3] ** 2 + d[i, 4] ** 2 + d[i, 5] ** 2))
    return fmax, mmax


@jit
def gripper_moment_max(f_h):
    """Largest moment norm [N m] a gripper applies at its grasp point, f_h (L, 6)."""
    m = 0.0
    for i in range(f_h.shape[0]):
        m = max(m, math.sqrt(f_h[i, 3] ** 2 + f_h[i, 4] ** 2 + f_h[i, 5] ** 2))
    return m


# ----------------------------------------------------------------------------- helpers
def squeeze_wrench(n_arms: int, i: int, j: int, force_N: float, s) -> np.ndarray:
    """Internal-wrench coordinates (6(L-1),) of a plain squeeze between grippers i and j.

    Gripper i pushes on the object with force_N [N] along the unit vector u from {e_i} to
    {e_j}, gripper j with -force_N u, no moments, every other gripper nothing: a
    self-equilibrated load (W f_h = 0), so its coordinates N^+ W_bar f_h are the same in
    every distribution's definition (G# W f_h = 0). force_N > 0 squeezes, < 0 stretches.

    Args:
        n_arms: L >= 2. i, j: grippers, 1-based as in the frame names ``arm{i}_grasp``.
        force_N: [N]. s: (L, 3) grasp offsets from the COM, world axes [m] (the same s as
            the distribution functions; the coordinates follow the object's attitude).

    For L = 2 with grasps symmetric about the COM (s_2 = -s_1) this is the report's basis
    form [force_N u; 0]: e.g. [f, 0, 0, 0, 0, 0] when gripper 2 lies along +x of gripper 1.
    """
    s = np.ascontiguousarray(s, dtype=float)
    if isinstance(n_arms, bool) or not isinstance(n_arms, int | np.integer) or n_arms < 2:
        raise ConfigurationError(f"a squeeze needs n_arms >= 2, got {n_arms!r}")
    if s.shape != (n_arms, 3):
        raise ConfigurationError(f"s must have shape ({n_arms}, 3), got {s.shape}")
    for name, k in (("i", i), ("j", j)):
        if isinstance(k, bool) or not isinstance(k, int | np.integer) or not 1 <= k <= n_arms:
            raise ConfigurationError(f"gripper {name} = {k!r} must be an integer in 1..{n_arms}")
    if i == j:
        raise ConfigurationError(f"a squeeze needs two different grippers, got i = j = {i}")
    if not math.isfinite(force_N):
        raise ConfigurationError(f"force_N must be finite, got {force_N!r}")
    d = s[j - 1] - s[i - 1]
    dist = float(np.linalg.norm(d))
    if dist < 1e-9:
        raise ConfigurationError(f"grippers {i} and {j} coincide (|s_j - s_i| = {dist:g} m)")
    u = d / dist
    f_h = np.zeros((n_arms, 6))
    f_h[i - 1, :3] = force_N * u
    f_h[j - 1, :3] = -force_N * u
    return internal_equal(f_h, s)


def __getattr__(name: str):
    """The torque-aware split's names, moved to :mod:`mobicoop.kernels.torque_aware`, still
    resolve here (with a ``DeprecationWarning`` naming their place)."""
    return moved_name(__name__, name)
