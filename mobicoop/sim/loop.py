"""The one closed loop: a control instant, the zero-order hold of its torque over the
physics steps of the period, the hold before t = 0 and the logged run are all
:meth:`ControlLoop.period_at`.

One control period from (t, q, v) with the wrenches f_true of the physics step that just
ended:

1. sense: the F/T readings of f_true and the grasp gaps at q (the simulator's ``_sense``);
2. command: the controller's torque (a failing or non-finite controller ends the run);
3. the actuators: the delay line and the effort limits (:class:`~mobicoop.model.actuators.Actuators`);
4. for each of the n physics steps of the period, under the held actuator torque:
   friction at the step's velocity, the net robot torque, the dynamics (accelerations
   and grasp wrenches, :meth:`ControlLoop.plant`), the checks (finite accelerations; the
   bounds of :func:`~mobicoop.sim.runlog.first_violation` on the tracking errors of
   :func:`~mobicoop.sim.runlog.tracking_errors` against the held desired values and on
   the grasp gaps), then the integrator's step (the simulator's ``_advance``: semi-implicit
   Euler and the projection for rigid grasps, the compliant integrator for
   :class:`~mobicoop.sim.compliance.CompliantSimulator`) and a finite-state check.

The first physics step's state is the control instant's: its errors and wrenches are the
ones logged. The physics (rigid or compliant) is the simulator's ``_dynamics`` and
``_advance``; the loop owns the order of the steps, the checks and the reasons.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..controllers.base import Command, Measurement, check_report
from ..controllers.distribution import LoadDistribution
from ..exceptions import SimulationError
from ..kernels.chains import parent_placements
from ..kernels.linalg import all_finite
from .physics import grasp_gaps
from .runlog import RunLog, errors_of, first_violation, grasp_offsets, tracking_errors
from .sensors import FTSensors

__all__ = ["SETTLE_CONVERGED", "ControlLoop", "Period"]

#: ``settle_s="converged"``: hold until the internal-wrench error stays below
#: (0.05 N, 0.005 N m) for 20 consecutive control instants, at most 2 s.
SETTLE_CONVERGED = {"force_N": 0.05, "moment_Nm": 0.005, "instants": 20, "cap_s": 2.0}


class Period(NamedTuple):
    """What one control period did.

    Attributes:
        q, v: The state at the period's end (or where it failed).
        f_true: (L, 6) grasp wrenches of the last physics step taken (grasp points, world axes) [N, N m].
        reason: "" or why the run ends here, in words.
        when_s: Time from the period's start to the failure [s] (0 without one).
        errors: The tracking errors (6,) at the instant (None when the controller failed
            or gave no desired values).
        logged: Whether the instant was written to the log.
    """

    q: np.ndarray
    v: np.ndarray
    f_true: np.ndarray
    reason: str
    when_s: float
    errors: np.ndarray | None
    logged: bool


def _desired_shapes_ok(d, nI: int) -> bool:
    """Whether desired values have the shapes (3,), (3, 3), (3,), (nI,) (cheap check)."""
    try:
        return d[0].shape == (3,) and d[1].shape == (3, 3) and d[2].shape == (3,) and d[3].shape == (nI,)
    except (AttributeError, IndexError, TypeError):
        return False


class ControlLoop:
    """The closed loop of one run of ``sim`` under ``controller``.

    Args:
        sim: The :class:`~mobicoop.sim.simulator.Simulator` (its physics, tables, bounds).
        controller: The controller (already ``reset``).
        act: The run's :class:`~mobicoop.model.actuators.Actuators`.
        period: Control period [s]. n_sub: Physics steps per period. dt: Physics step [s].
        dist: The internal-wrench definition the metrics judge in
            (:class:`~mobicoop.controllers.distribution.LoadDistribution`; a built-in's
            compiled formula, a user's own in Python).
    """

    def __init__(self, sim, controller, act, period: float, n_sub: int, dt: float, dist: LoadDistribution):
        self.sim, self.controller, self.act = sim, controller, act
        self.period, self.n_sub, self.dt = period, n_sub, dt
        self.distribution = dist
        self.dist = -1 if dist.code is None else dist.code  # the compiled code (-1: none)
        self.nr = sim.system.nv_robot
        self.vr = sim.system.v_robot
        self.tau_full = np.zeros(sim.model.nv)
        self.nI = 6 * (sim.system.n_arms - 1)

    # ------------------------------------------------------------------ pieces
    def command(self, meas: Measurement) -> tuple[Command | None, str]:
        """(command, "") or (None, why the controller failed): a controller that raises
        a numerical error or returns non-finite torque ends the run unstable; a wrong
        shape or report is a bug of the controller (:class:`SimulationError`)."""
        try:
            cmd = self.controller.compute(meas)
        except (np.linalg.LinAlgError, ZeroDivisionError, FloatingPointError) as exc:
            return None, f"the controller failed: {exc}"
        tau = cmd.tau
        if not (isinstance(tau, np.ndarray) and tau.dtype == np.float64):
            tau = np.asarray(tau, float)
        if tau.shape != (self.nr,):
            raise SimulationError(
                f"controller returned torque of shape {tau.shape} at "
                f"t = {meas.t:.4f} s; expected ({self.nr},)"
            )
        if not all_finite(tau):
            return None, "the controller returned non-finite torque"
        d = cmd.desired
        if d is not None and not _desired_shapes_ok(d, self.nI):
            shapes = tuple(np.shape(x) for x in d)
            raise SimulationError(
                f"the controller's desired values have shapes {shapes}; expected (3,), "
                f"(3, 3), (3,), ({self.nI},) (object position, rotation, platform pose, "
                "internal wrench)"
            )
        report = cmd.report
        if report is not None:
            report = check_report(report, meas.t)
        elif tau is cmd.tau:
            return cmd, ""
        return Command(tau, d, cmd.measured_internal_wrench, report), ""

    def errors(self, q, f_true, d):
        """(tracking errors (6,), true internal wrench) at q against the desired values
        ``d`` (zero errors without desired values)."""
        if self.dist < 0:
            return self._errors_own(q, f_true, d)
        if d is None:
            return np.zeros(6), tracking_errors(
                q,
                f_true,
                np.zeros(3),
                np.eye(3),
                np.zeros(3),
                np.zeros(self.nI),
                self.sim._ctables,
                self.dist,
            )[1]
        return tracking_errors(
            q,
            f_true,
            np.asarray(d.object_position, float),
            np.ascontiguousarray(d.object_rotation, dtype=float),
            np.asarray(d.platform_pose, float),
            np.asarray(d.internal_wrench, float),
            self.sim._ctables,
            self.dist,
        )

    def _errors_own(self, q, f_true, d):
        """:meth:`errors` for a user's distribution: its internal wrench in Python."""
        tables = self.sim._ctables
        w = np.asarray(self.distribution.internal(f_true, grasp_offsets(q, tables)), float)
        if d is None:
            return np.zeros(6), w
        errors = errors_of(
            q,
            w,
            np.asarray(d.object_position, float),
            np.ascontiguousarray(d.object_rotation, dtype=float),
            np.asarray(d.platform_pose, float),
            np.asarray(d.internal_wrench, float),
            tables,
        )
        return errors, w

    def plant(self, q, v, tau_act):
        """(a (nv,), f_true (L, 6)) of one physics step at (q, v) under the actuator
        torque ``tau_act`` (nv_robot,) [N m | N]: friction at the robot velocity, the net
        generalized force (``self.tau_full``, zero on the object), the dynamics."""
        fr = self.act.friction(v[self.vr])
        self.tau_full[self.vr] = tau_act if fr is None else tau_act - fr
        return self.sim._dynamics(q, v, self.tau_full)

    def gaps(self, q):
        """(2,) the grasp gaps at q (largest translation [m], rotation [rad])."""
        sim = self.sim
        H = parent_placements(sim.data, sim.tables, sim.model, q, out=sim._H)
        return grasp_gaps(q, H, sim._ctables)

    def rest(self, q, v) -> tuple[Command | None, str, np.ndarray]:
        """The rest reading at t = 0 (module docstring of :mod:`mobicoop.sim.simulator`):
        (dry command, why it failed or "", the grasp wrenches (L, 6) at (q, v) under the
        dry command's torque, without friction or actuators)."""
        L = self.sim.system.n_arms
        meas = self.sim._sense(0.0, q, v, np.zeros((L, 6)), FTSensors(L))[0]
        dry, fail = self.command(meas)
        f_true = np.zeros((L, 6))
        if dry is not None:
            self.tau_full[self.vr] = dry.tau
            _, f_true = self.sim._dynamics(q, v, self.tau_full)
        return dry, fail, f_true

    # ------------------------------------------------------------------ the period
    def period_at(self, t, q, v, f_true, sensors: FTSensors, log: RunLog | None = None, k: int = 0) -> Period:
        """One control period from the instant t [s] (module docstring); the instant is
        written to row k of ``log`` when given."""
        meas, gap = self.sim._sense(t, q, v, f_true, sensors)
        cmd, bad = self.command(meas)
        if cmd is None:
            return Period(q, v, f_true, bad, 0.0, None, False)
        tau_act = self.act.apply(cmd.tau)
        a, f_true = self.plant(q, v, tau_act)
        d = cmd.desired
        errors, internal = self.errors(q, f_true, d)
        if log is not None:
            log.record(
                k,
                t=t,
                q=q,
                v=v,
                a=a,
                tau=self.tau_full,
                tau_commanded=cmd.tau,
                tau_actuator=tau_act,
                f_true=f_true,
                f_meas=meas.f_h,
                gap=gap,
                desired=d,
                errors=errors,
                internal=internal,
                report=cmd.report,
            )
        logged = log is not None
        bad = (
            "non-finite acceleration" if not all_finite(a) else first_violation(errors, gap, self.sim.bounds)
        )
        judged = None if d is None else errors
        if bad:
            return Period(q, v, f_true, bad, 0.0, judged, logged)
        q, v, f_true, bad, when = self.hold(q, v, tau_act, a, f_true, d)
        return Period(q, v, f_true, bad, when, judged, logged)

    def hold(self, q, v, tau_act, a, f_true, d):
        """The physics steps of one control period under the held actuator torque, from
        the instant's accelerations ``a`` and wrenches, checking the bounds at every later
        step against the held desired values ``d``. Returns (q, v, wrenches of the last
        step, why it failed or "", when [s] from the period's start)."""
        sim = self.sim
        for j in range(self.n_sub):
            if j:  # a and the wrenches at this step's start (the instant's are given)
                a, f_true = self.plant(q, v, tau_act)
                if not all_finite(a):
                    return q, v, f_true, "non-finite acceleration", j * self.dt
                bad = first_violation(self.errors(q, f_true, d)[0], self.gaps(q), sim.bounds)
                if bad:
                    return q, v, f_true, f"{bad} (between control instants)", j * self.dt
            q, v = sim._advance(q, v, a, self.dt)
            if not (all_finite(q) and all_finite(v)):
                return q, v, f_true, "non-finite state", (j + 1) * self.dt
        return q, v, f_true, "", 0.0

    # ------------------------------------------------------------------ runs
    def settle(self, q, v, f_true, sensors, settle_s):
        """Hold the t = 0 set-point before the run (not logged), checking the bounds as in
        the run. Returns (time settled [s], q, v, f_true, why it failed or "")."""
        conv = settle_s == "converged"
        rate = 1.0 / self.period
        n_max = int(round((SETTLE_CONVERGED["cap_s"] if conv else float(settle_s)) * rate))
        quiet = 0
        for n in range(n_max):
            p = self.period_at(0.0, q, v, f_true, sensors)
            q, v, f_true = p.q, p.v, p.f_true
            if p.reason:
                return n * self.period, q, v, f_true, p.reason
            if conv and p.errors is not None:
                err = p.errors
                ok = err[4] < SETTLE_CONVERGED["force_N"] and err[5] < SETTLE_CONVERGED["moment_Nm"]
                quiet = quiet + 1 if ok else 0
                if quiet >= SETTLE_CONVERGED["instants"]:
                    return (n + 1) * self.period, q, v, f_true, ""
        return n_max * self.period, q, v, f_true, ""

    def run(self, K: int, q, v, f_true, sensors, log: RunLog):
        """The K logged control instants. Returns (instants logged, stable, reason,
        failure time [s] or None)."""
        for k in range(K):
            t = k * self.period
            p = self.period_at(t, q, v, f_true, sensors, log, k)
            if p.reason:
                return k + int(p.logged), False, p.reason, t + p.when_s
            q, v, f_true = p.q, p.v, p.f_true
        return K, True, "", None
