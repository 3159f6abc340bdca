"""The torque-aware load distribution: the split of the object wrench that keeps every
joint torque within its limit, a quadratic programme solved with proxsuite (the fourth
distribution of :mod:`mobicoop.kernels.distribution`, ``load_distribution="qp"``; the
conventions and the unified formulation are that module's).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..exceptions import ConfigurationError
from .distribution import _null_map, split_non_squeezing
from .linalg import all_finite, jit

__all__ = ["QPSplit", "TorqueAwareSplit", "qp_split"]

_NO_BOUND = 1e20  # what proxsuite gets for "no bound" (an infinite torque limit)


class QPSplit(NamedTuple):
    """Result of :class:`TorqueAwareSplit`.

    Attributes:
        f_h: (6L,) grasp wrenches (arm on object, at the grasp points, world axes).
        feasible: every joint within its limit (to ``feasibility_tol``).
        max_violation: largest max(|tau_k| - limit_k, 0) [N or N m].
        solved: False when proxsuite did not report success.
        fallback: True when the split is not the QP's feasible optimum: the least-violating
            split of the slack stage (limits infeasible), or, when no stage solved (or the
            inputs were not finite), the last feasible split's internal wrench with this
            cycle's object wrench; never the unconstrained reference. The controller then
            clips its command to the limits.
    """

    f_h: np.ndarray
    feasible: bool
    max_violation: float
    solved: bool = True
    fallback: bool = False


class TorqueAwareSplit:
    r"""Torque-aware load distribution, solved with proxsuite (dense ProxQP), warm-started.

    Problem, at one control cycle:

    .. math::

        \min_{y, \sigma}\ \tfrac12 \|Z y\|^2
            + \tfrac{w_\tau}2 \|D(J^T f_h + \tau_o)\|^2
            + c\, 1^T \sigma + \tfrac12 \|\sigma\|^2
        \quad\text{s.t.}\quad -\ell - \sigma \le J^T f_h + \tau_o \le \ell + \sigma,
        \ \sigma \ge 0,\qquad f_h = f_{ref} + Z y,

    with f_ref = :func:`~mobicoop.kernels.distribution.split_non_squeezing` (f_b, f_int_des,
    s) and Z = W_bar^-1 N (its columns are internal: W Z = W_E N = 0), so W f_h = f_b holds
    exactly by construction and y is the change of internal wrench (non-squeezing
    coordinates) the QP makes: internal_non_squeezing(f_h) = f_int_des + y. J (6L x nr) is
    the composite grasp Jacobian (eq. 8; world axes at the grasp points), tau_o (nr,) the
    rest of the command (motion part), l (nr,) the symmetric torque limits (``inf`` for a
    joint without a limit, such as the platform's in the URDF); D = diag(1/l).

    Choice of objective: the Euclidean distance of the grasp wrenches from the reference.
    With no limit active and w_tau = 0 the optimum is f_ref itself; for a zero desired
    internal wrench that is the non-squeezing split, which with the default virtual
    inertia radius (1 m) is the min-norm split (module docstring), so "qp equals min-norm
    when no limit is active" holds. w_tau (default 0, dimensionless: it weighs torque
    usage squared against N^2) adds weighted-torque minimisation; then the no-limit
    optimum is no longer f_ref.

    Solved in two stages: first the problem without slacks (6(L-1) unknowns, hard limits);
    only when proxsuite does not solve it (infeasible limits; after ``HARD_MAX_ITER``
    iterations), the problem with slacks sigma >= 0, exact linear penalty c and
    1/2 |sigma|^2, which is always feasible and returns the least-violating split (least
    total violation sum sigma for c above the multipliers, then closest to f_ref) with
    ``feasible`` False, the violation and ``fallback`` True. After an infeasible cycle the
    next one goes to the slack stage directly (infeasibility comes in runs). No exception
    is raised for a bad cycle: when no stage solves it (or an input is not finite) the
    split is the last feasible one's internal wrench (non-squeezing coordinates) with this
    cycle's object wrench, so W f_h = f_b still holds (zero internal wrench before any
    feasible cycle), with ``solved`` False and ``fallback`` True; the unconstrained
    reference f_ref is never handed out when it breaks a limit.

    Fast path: when f_ref already respects every limit and w_tau = 0 it is the optimum
    (y = 0 is feasible and the cost is >= 0), and no QP is solved (``always_solve=True``
    turns this off, for tests and timing). For L = 1 there is no freedom: f_ref.

    Accuracy: proxsuite stops at ``eps_abs`` (default 1e-6) on the constraints, and it
    is given the limits shrunk by ``limit_margin`` (1e-5 N m), so a returned feasible split
    meets the true limits; the object wrench is exact to rounding whatever the solver
    accuracy (f_h = f_ref + Z y).
    """

    def __init__(
        self,
        *,
        torque_weight: float = 0.0,
        slack_penalty: float = 1e5,
        feasibility_tol: float = 1e-6,
        eps_abs: float = 1e-6,
        limit_margin: float = 1e-5,
        max_iter: int = 1000,
        always_solve: bool = False,
    ):
        if not (math.isfinite(torque_weight) and torque_weight >= 0.0):
            raise ConfigurationError(f"torque_weight must be finite and >= 0, got {torque_weight!r}")
        if not (math.isfinite(slack_penalty) and slack_penalty > 0.0):
            raise ConfigurationError(f"slack_penalty must be finite and > 0, got {slack_penalty!r}")
        self.torque_weight = float(torque_weight)
        self.slack_penalty = float(slack_penalty)
        self.feasibility_tol = float(feasibility_tol)
        self.eps_abs = float(eps_abs)
        # the QP sees the limits shrunk by this margin [N, N m], so a solution accurate to
        # eps_abs still meets the true limits
        self.limit_margin = float(limit_margin)
        self.max_iter = int(max_iter)
        self.always_solve = bool(always_solve)  # skip the fast path (tests, timing)
        self._hard: list | None = None  # stage 1: [(ny, nr), QP object, last cycle solved]
        self._soft: list | None = None  # stage 2: the same, with slacks
        self._was_infeasible = False
        self.qp_solves = 0  # cycles that needed a QP (not the fast path)
        self.soft_solves = 0  # cycles that needed the slack QP (infeasible limits)
        # internal wrench (non-squeezing coordinates) of the last feasible split
        self._last_w: np.ndarray | None = None

    def _settings(self, qp, max_iter):
        qp.settings.eps_abs = self.eps_abs
        qp.settings.eps_rel = 0.0
        qp.settings.max_iter = max_iter
        qp.settings.verbose = False
        # primal and dual residuals alone accept a warm start that is feasible but not
        # complementary (seen: a stale point returned as SOLVED in 0 iterations)
        qp.settings.check_duality_gap = True
        qp.settings.eps_duality_gap_abs = self.eps_abs
        qp.settings.eps_duality_gap_rel = 0.0

    def _solve_hard(self, H, g, A, lo, hi):
        """Stage 1: hard limits, no slacks, n = 6(L-1). None unless proxsuite solved it."""
        import proxsuite

        dims = (A.shape[1], A.shape[0])
        if self._hard is None or self._hard[0] != dims:
            qp = proxsuite.proxqp.dense.QP(dims[0], 0, dims[1], False)
            self._settings(qp, self.HARD_MAX_ITER)
            qp.settings.max_iter_in = self.HARD_MAX_ITER
            self._hard = [dims, qp, False]
        return self._run(self._hard, H, g, A, lo, hi)

    @staticmethod
    def _run(slot, H, g, C, lo, hi):
        """Solve with this cycle's data; the solution or None.

        Warm path: ``update`` + WARM_START_WITH_PREVIOUS_RESULT after a solved cycle,
        accepted only when proxsuite reports SOLVED with the duality-gap check on. With
        proxsuite 0.8.0 that path sometimes reports PRIMAL_INFEASIBLE for a feasible
        problem after the bounds changed, and without the duality-gap check it returned a
        stale, non-complementary point as SOLVED in 0 iterations (measured; the tests
        compare warm and cold runs). Any failure is retried cold (``init``). Every call
        passes fresh arrays: arrays modified in place between calls also gave wrong
        answers."""
        import proxsuite

        qp = slot[1]
        solved = proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
        if slot[2]:  # the warm-start setting is left on by the last (solved) cycle
            qp.update(H=H, g=g, C=C, l=lo, u=hi, update_preconditioner=False)
            qp.solve()
            res = qp.results
            if res.info.status == solved:
                x = res.x.copy()
                if all_finite(x):
                    return x
        qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.NO_INITIAL_GUESS
        qp.init(H, g, None, None, C, lo, hi)
        qp.solve()
        res = qp.results
        x = res.x.copy()
        slot[2] = res.info.status == solved and all_finite(x)
        if slot[2]:
            qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        return x if slot[2] else None

    def _solve_soft(self, H_y, g_y, A, tau_ref, lim):
        """Stage 2: slacks sigma >= 0 with the exact linear penalty (always feasible);
        sigma >= 0 as rows of C (no box constraints)."""
        import proxsuite

        ny, nr = A.shape[1], A.shape[0]
        n = ny + nr
        if self._soft is None or self._soft[0] != (ny, nr):
            qp = proxsuite.proxqp.dense.QP(n, 0, 3 * nr, False)
            self._settings(qp, self.max_iter)
            self._soft = [(ny, nr), qp, False]
        x = self._run(self._soft, *self._soft_data(H_y, g_y, A, tau_ref, lim))
        return None if x is None else x[:ny]

    def _soft_data(self, H_y, g_y, A, tau_ref, lim):
        ny, nr = A.shape[1], A.shape[0]
        n = ny + nr
        H = np.zeros((n, n))
        H[:ny, :ny] = H_y
        H[ny:, ny:] = np.eye(nr)  # 1/2 |sigma|^2 [N^2 m^2]: strictly convex, well scaled
        g = np.empty(n)
        g[:ny] = g_y
        g[ny:] = self.slack_penalty
        eye = np.eye(nr)
        C = np.zeros((3 * nr, n))
        C[:nr, :ny] = A
        C[:nr, ny:] = -eye
        C[nr : 2 * nr, :ny] = A
        C[nr : 2 * nr, ny:] = eye
        C[2 * nr :, ny:] = eye
        lo = np.full(3 * nr, -_NO_BOUND)
        hi = np.full(3 * nr, _NO_BOUND)
        hi[:nr] = np.minimum(lim - tau_ref, _NO_BOUND)
        lo[nr : 2 * nr] = np.maximum(-lim - tau_ref, -_NO_BOUND)
        lo[2 * nr :] = 0.0
        return H, g, C, lo, hi

    HARD_MAX_ITER = 50
    """Iteration cap of stage 1: an infeasible hard problem is abandoned for the slack QP
    after this many iterations instead of running to proxsuite's default."""

    def __call__(self, f_b, f_int_des, s, J, tau_other, tau_limit) -> QPSplit:
        """Grasp wrenches f_h (6L,) for object wrench f_b (6,) at the COM, desired internal
        wrench f_int_des (6(L-1),, non-squeezing coordinates), offsets s (L, 3), composite
        grasp Jacobian J (6L, nr), other torques tau_other (nr,) and symmetric limits
        tau_limit (nr,) [N, N m], all world axes."""
        s = np.ascontiguousarray(s, dtype=float)
        L = s.shape[0]
        lim = np.ascontiguousarray(tau_limit, dtype=float)
        J = np.ascontiguousarray(J, dtype=float)
        f_ref, tau_ref, viol = _qp_reference(
            np.ascontiguousarray(f_b, dtype=float),
            np.ascontiguousarray(f_int_des, dtype=float),
            s,
            J,
            np.ascontiguousarray(tau_other, dtype=float),
            lim,
        )
        if not math.isfinite(viol):
            return self._last_feasible(f_b, s, L, J, tau_other, lim)
        if L == 1 or (self.torque_weight == 0.0 and viol <= 0.0 and not self.always_solve):
            self._was_infeasible = viol > self.feasibility_tol
            if not self._was_infeasible:
                self._last_w = np.array(f_int_des, float)
            return QPSplit(f_ref, not self._was_infeasible, max(viol, 0.0), True, self._was_infeasible)
        self.qp_solves += 1
        Z, A, H, lo, hi = _qp_matrices(s, J, tau_ref, lim, self.limit_margin)
        g = np.zeros(H.shape[0])
        if self.torque_weight > 0.0:  # D = diag(1/l); joints without a limit weigh 0
            inv = np.divide(1.0, lim, out=np.zeros(lim.shape), where=np.isfinite(lim) & (lim > 0))
            DA = A * inv[:, None]
            H = H + self.torque_weight * (DA.T @ DA)
            g = self.torque_weight * (DA.T @ (tau_ref * inv))
        y = None
        if not self._was_infeasible:  # stage 1 unless the last cycle was infeasible
            y = self._solve_hard(H, g, A, lo, hi)
        if y is None:
            self.soft_solves += 1
            y = self._solve_soft(H, g, A, tau_ref, np.clip(lim - self.limit_margin, 0.0, _NO_BOUND))
        if y is None:
            self._was_infeasible = False
            return self._last_feasible(f_b, s, L, J, tau_other, lim)
        f_h, v = _qp_finish(f_ref, Z, A, y, tau_ref, lim)
        self._was_infeasible = v > self.feasibility_tol
        if not self._was_infeasible:
            self._last_w = np.asarray(f_int_des, float) + y
        return QPSplit(f_h, not self._was_infeasible, max(v, 0.0), True, self._was_infeasible)

    def _last_feasible(self, f_b, s, L, J, tau_other, lim) -> QPSplit:
        """The fallback when no stage solved: this cycle's object wrench with the internal
        wrench of the last feasible split (zero before any), and its violation."""
        w = self._last_w if self._last_w is not None else np.zeros(6 * (L - 1))
        f_b = np.ascontiguousarray(f_b, dtype=float)
        if not all_finite(f_b):
            f_b = np.zeros(6)
        f_h = split_non_squeezing(f_b, np.ascontiguousarray(w), s)
        tau = np.asarray(J, float).T @ f_h + np.asarray(tau_other, float)
        with np.errstate(invalid="ignore"):
            v = float(np.max(np.abs(tau) - lim)) if tau.size else 0.0
        if not math.isfinite(v):
            return QPSplit(f_h, False, float("nan"), False, True)
        return QPSplit(f_h, v <= self.feasibility_tol, max(v, 0.0), False, True)


@jit
def _qp_reference(f_b, f_int_des, s, J, tau_o, lim):
    """f_ref (6L,) = split_non_squeezing(f_b, f_int_des, s), tau_ref = J^T f_ref + tau_o and
    the largest limit violation of f_ref (NaN when a torque is not finite or a limit is
    NaN or negative)."""
    f_ref = split_non_squeezing(f_b, f_int_des, s)
    Jt = np.ascontiguousarray(J.T)
    tau_ref = Jt @ f_ref + tau_o
    viol = -np.inf
    for k in range(lim.shape[0]):
        if not (math.isfinite(tau_ref[k]) and lim[k] >= 0.0):
            return f_ref, tau_ref, np.nan
        viol = max(viol, abs(tau_ref[k]) - lim[k])
    return f_ref, tau_ref, viol


@jit
def _qp_finish(f_ref, Z, A, y, tau_ref, lim):
    """f_h = f_ref + Z y and the largest limit violation max(|A y + tau_ref| - lim, 0) of
    the solution y [N m]."""
    f_h = f_ref + Z @ y
    tau = A @ y + tau_ref
    v = 0.0
    for k in range(lim.shape[0]):
        v = max(v, abs(tau[k]) - lim[k])
    return f_h, v


@jit
def _qp_matrices(s, J, tau_ref, lim, margin):
    """Z = W_bar^-1 N, A = J^T Z, H = Z^T Z and the bounds -l' - tau_ref <= A y <=
    l' - tau_ref with the shrunk limits l' = max(l - margin, 0) (inf: no bound)."""
    Z = _null_map(s)
    A = np.ascontiguousarray(J.T) @ Z
    H = np.ascontiguousarray(Z.T) @ Z
    nr = lim.shape[0]
    lo = np.empty(nr)
    hi = np.empty(nr)
    for k in range(nr):
        lq = min(max(lim[k] - margin, 0.0), _NO_BOUND)
        lo[k] = max(-lq - tau_ref[k], -_NO_BOUND)
        hi[k] = min(lq - tau_ref[k], _NO_BOUND)
    return Z, A, H, lo, hi


def qp_split(
    f_b, f_int_des, s, J, tau_other, tau_limit, *, solver_state: TorqueAwareSplit | None = None
) -> QPSplit:
    """One torque-aware split (see :class:`TorqueAwareSplit`); pass the same
    ``solver_state`` every cycle to keep proxsuite's workspace and warm start."""
    state = solver_state if solver_state is not None else TorqueAwareSplit()
    return state(f_b, f_int_des, s, J, tau_other, tau_limit)
