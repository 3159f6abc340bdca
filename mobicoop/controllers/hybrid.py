"""What the report's two hybrid controllers share: the force servo, the load
distribution, the desired-motion sampling, actuator limits (for anti-windup), the
null-space constants of redundant arms, and the choice between the fused fast path and
the step-by-step path.

Each controller is composed of documented steps (platform servo, object servo, joint
accelerations or forces, load distribution, force servo), each a method that calls the
compiled formula of its home module. ``compute`` runs one fused compiled cycle made of
the same functions when that computes the same thing (no method of the controller
replaced, by a subclass or on the instance); otherwise it calls the steps one by one, so
a user's override takes effect, whichever method it replaces (a documented step or a
helper a step calls). The stages are passed to the constructor instead, and the
path follows from what was passed: a load distribution (a name, or a user's
:class:`~mobicoop.controllers.distribution.LoadDistribution`) and the internal-wrench
servo, which when not compiled (``qp``, a user's distribution or servo) leave the fused
path its compiled motion part and run the force part in Python with that stage; and the
motion stages (platform servo, object servo, null-space task,
:mod:`mobicoop.controllers.stages`), any one of which runs the readable steps.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import cast

import numpy as np
import pinocchio as pin

from ..exceptions import ConfigurationError
from ..kernels.chains import compiled_tables, kinematic_tables, parent_placements
from ..kernels.torque_aware import QPSplit, TorqueAwareSplit
from ..model.system import System
from ..model.trajectory import Trajectory, TrajectorySample
from .base import (
    Command,
    Desired,
    Measurement,
    check_measurement,
    class_path,
    controller_name,
    overridden_steps,
)
from .cycle import CycleData
from .distribution import LoadDistribution, as_distribution
from .force_servo import InternalWrenchServo, realised_wrenches, windup_excess
from .stages import check_stages, reset_stages, stage_output, stage_record

__all__ = ["HybridController"]


class HybridController:
    """Shared machinery of :class:`~mobicoop.controllers.dynamic.DynamicHybridController`
    and :class:`~mobicoop.controllers.kinematic.KinematicHybridController`.

    Args:
        system: The system (index maps, frames).
        trajectory: Desired object, platform and internal-wrench motion; read only through
            ``trajectory.sampler(period_s)`` and ``trajectory.duration``.
        gains: The controller's gains dataclass.
        model: The controller's Pinocchio model (default: the exact plant model).
        load_distribution: Name of :data:`mobicoop.kernels.distribution.DISTRIBUTIONS`, or
            a :class:`~mobicoop.controllers.distribution.LoadDistribution` of the user's own
            (its split, measured internal wrench and anti-windup in Python; the metrics
            judge the internal wrench in its definition).
        torque_limits: (nv_robot,) actuator limits [N, N m] the controller knows, for
            the force servo's back-calculation anti-windup (None: never saturated).
        internal_wrench_servo: The internal-wrench law (eqs. 27, 33) as a stage: None for
            the report's integral servo with back-calculation
            (:class:`~mobicoop.controllers.force_servo.InternalWrenchServo`, compiled in the
            fused cycle), or an object of the user's own with ``reset(period_s)``,
            ``update(f_int, f_int_des) -> u`` (6(L-1),) and the arrays ``integral`` and
            ``excess`` (6(L-1),) (the anti-windup writes u_real - u into ``excess`` when
            limits are known); the force part then runs in Python.
        platform_servo, object_servo, null_space_task: motion stages of the user's own
            (:mod:`mobicoop.controllers.stages`: what each returns, per controller), or
            None for the report's; any one given runs the readable steps, which call it.
    """

    name = "hybrid"
    #: The documented steps; subclasses list theirs.
    STEPS: tuple[str, ...] = ()

    def __init__(
        self,
        system: System,
        trajectory: Trajectory,
        gains,
        model: pin.Model | None,
        load_distribution: str | LoadDistribution = "equal",
        torque_limits: np.ndarray | None = None,
        *,
        internal_wrench_servo=None,
        platform_servo=None,
        object_servo=None,
        null_space_task=None,
    ):
        self.system = system
        self.trajectory = trajectory
        self.gains = gains
        self.model = model or system.model
        self.data = self.model.createData()
        #: the load distribution, one object (:mod:`mobicoop.controllers.distribution`)
        self.distribution = as_distribution(load_distribution)
        self.load_distribution_name = self.distribution.name
        #: its compiled code, -1 for a user's (whose force part then runs in Python)
        self.distribution_code = -1 if self.distribution.code is None else self.distribution.code
        from ..model.actuators import effort_limits

        #: limits the torque-aware distribution ("qp") allocates within [N, N m]
        self.allocation_limits = effort_limits(system)
        self.tables = kinematic_tables(system, self.model)
        self._ctables = compiled_tables(self.tables)
        if internal_wrench_servo is None:
            internal_wrench_servo = InternalWrenchServo(system.n_arms, gains.integral, gains.tracking_time)
        else:
            _check_servo(internal_wrench_servo, gains)
        #: the internal-wrench servo stage (the report's, or the user's own)
        self.force_servo = internal_wrench_servo
        self._own_servo = type(internal_wrench_servo) is not InternalWrenchServo
        inert = self.model.inertias[system.object_joint_id]
        self.m_b = float(inert.mass)
        self.I_b = np.ascontiguousarray(inert.inertia)
        self.gravity = np.array(self.model.gravity.linear)
        nr = system.nv_robot
        if torque_limits is None:
            self.torque_limits = np.full(nr, np.inf)
        else:
            lim = np.asarray(torque_limits, float)
            if lim.shape != (nr,) or not (lim > 0).all():
                raise ConfigurationError(f"torque_limits must be {nr} positive values, got shape {lim.shape}")
            self.torque_limits = lim
        self._limited = bool(np.isfinite(self.torque_limits).any())
        self._L, self._nr = system.n_arms, nr
        self._redundant = bool((self.tables.arm_nv > 6).any())
        #: the motion stages (:mod:`mobicoop.controllers.stages`), None for the report's
        self.stages: Mapping[str, Callable | None] = MappingProxyType(check_stages(
            {
                "platform_servo": platform_servo,
                "object_servo": object_servo,
                "null_space_task": null_space_task,
            },
            self._redundant,
        ))  # fmt: skip
        self._own_motion = any(st is not None for st in self.stages.values())
        self._fast: bool | None = None
        self._null = self._null_space_constants(system)
        self._H = np.empty((system.n_arms, 4, 4))
        self.reset(system, 1e-3)

    # ------------------------------------------------------------------ set-up
    def _null_space_constants(self, system: System):
        """(q index (nr,) of each robot v entry in q (-1 on the platform), nominal q,
        lower and upper limits) for the null-space task of redundant arms."""
        m = self.model
        nr = system.nv_robot
        iq = np.full(nr, -1, dtype=np.int64)
        iv0 = system.v_platform.start
        for qs, vs in zip(system.q_arms, system.v_arms, strict=True):
            if qs.stop - qs.start != vs.stop - vs.start:
                raise ConfigurationError("arm joints must have one coordinate each")
            iq[vs.start - iv0 : vs.stop - iv0] = np.arange(qs.start, qs.stop)
        q_nom = np.array(system.q0, float)
        lo = np.array(m.lowerPositionLimit, float)
        hi = np.array(m.upperPositionLimit, float)
        return iq, q_nom, lo, hi

    @property
    def null_space_constants(self) -> tuple:
        """(q index of each robot v entry (-1 on the platform), nominal posture (nq,), lower
        and upper limits (nq,)) of the null-space task of redundant arms (read-only use)."""
        return self._null

    def set_nominal_posture(
        self, q: np.ndarray, lower: np.ndarray | None = None, upper: np.ndarray | None = None
    ) -> None:
        """Set the configuration ``q`` (nq,) the null-space task of redundant arms pulls
        toward (before any call: the system's q0), and the limits (nq,) its joint-limit
        avoidance keeps away from (None: the model's; give tighter soft limits here); only
        the arm entries are read."""
        iq, _, lo, hi = self._null
        arms = iq[iq >= 0]
        arrays = []
        for name, x, default in (("nominal posture", q, None), ("lower", lower, lo), ("upper", upper, hi)):
            # q has no default: its x is never None (the cast only tells mypy so)
            x = cast(np.ndarray, default if x is None else np.array(x, float))
            if x.shape != (self.model.nq,) or not np.isfinite(x[arms]).all():
                raise ConfigurationError(f"{name} must be {self.model.nq} values, finite on the arm joints")
            arrays.append(x)
        self._null = (iq, *arrays)
        self._model_for = None  # the kinematic cycle's model holds the posture

    @property
    def fast_path(self) -> bool:
        """Whether :meth:`compute` runs the fused compiled cycle (see module docstring)."""
        return not self.overridden and self._fused_ok()

    @property
    def overridden(self) -> tuple[str, ...]:
        """The documented steps a subclass overrides (then the steps run one by one)."""
        return overridden_steps(self, self._fused_base, self.STEPS)

    _fused_base: type = object

    def _fused_ok(self) -> bool:
        return not self._own_motion  # a user's motion stage runs in the readable steps

    QP_CODE = 3  # distribution code of "qp" (solved in Python with proxsuite)

    def reset(self, system, period_s: float) -> None:
        """Zero the servo state; sample the desired motion on the control grid."""
        self._sync_servo()
        self.force_servo.reset(period_s)
        reset_stages(self.stages, period_s)
        self._stages_called: set[str] = set()  # the motion stages a cycle of this run called
        self._stages_checked = not self._own_motion  # checked after the run's first cycle
        if self._own_servo:
            _check_servo_arrays(self.force_servo, 6 * (self._L - 1))
        self._desired = self.trajectory.sampler(period_s)
        self._model_for = None  # the fused cycle's model and data, built again
        self._data: CycleData | None = None
        self._fast = None  # the path is decided again at the first cycle: a method
        # replaced on the instance since the last run counts
        self._qp = TorqueAwareSplit() if self.distribution_code == self.QP_CODE else None
        self._own = self.distribution.code is None  # a user's distribution
        self._python_force = self._qp is not None or self._own or self._own_servo  # in Python
        self._checked = not self._own  # a user's G# is checked at the first split of a run
        self._fallback = False  # the last split was an allocation fallback
        self._report: dict[str, float] | None = None  # the command's report (Command.report)
        #: torque-aware distribution: cycles, those whose limits could not all be met,
        #: the largest violation left [N m], and the fallback cycles (infeasible or failed
        #: QP: the least-violating or last feasible split, the command clipped to the limits)
        self.allocation_report = {"cycles": 0, "infeasible": 0, "max_violation_Nm": 0.0, "fallback": 0}

    def info(self) -> dict:
        """The contract with the plant, the log and the metadata
        (:data:`mobicoop.controllers.base.INFO_KEYS`), plus ``torque_limits_Nm`` (the
        anti-windup limits, None when unlimited), ``internal_wrench_servo`` (the class
        path of the servo stage), ``stages`` (each motion stage's class path, None for
        the report's: :func:`~mobicoop.controllers.stages.stage_record`) and
        ``overridden`` (the methods of the class that a
        subclass or the instance replaces: a user's step, gain schedule or helper).

        ``model_error`` is measured from the model this controller holds against the
        system's nominal model (:func:`mobicoop.model.model_errors.model_error`), whatever
        keyword or model built it."""
        from ..model.model_errors import model_error

        cls = type(self)
        return {
            "class": class_path(cls),
            "name": controller_name(cls),
            "gains": self.gains.as_dict(),
            "model_error": model_error(self.model, self.system.model),
            "load_distribution": self.distribution if self._own else self.load_distribution_name,
            "internal_wrench_definition": self.distribution if self._own else self.load_distribution_name,
            "allocation": dict(self.allocation_report) if self._qp is not None else None,
            "torque_limits_Nm": self.torque_limits.tolist() if self._limited else None,
            "internal_wrench_servo": class_path(type(self.force_servo)),
            "stages": stage_record(self.stages),
            "overridden": list(self.overridden),
        }

    # ------------------------------------------------------------------ steps
    def desired(self, t: float) -> TrajectorySample:
        """The desired motion and internal wrench at time t [s]."""
        return self._desired(t)

    def measured_internal_wrench(self, s: np.ndarray, f_h: np.ndarray) -> np.ndarray:
        """f_int (6(L-1),) of the F/T wrenches f_h (L, 6) (grasp points, world axes) in the
        definition of the load distribution; s (L, 3) the grasp offsets, world axes."""
        if not self._checked:
            self._check_distribution(s)
        return self.distribution.internal(f_h, s)

    def _check_distribution(self, s: np.ndarray) -> None:
        """A user's G# at the first grasp offsets of a run: W G# = I_6, else a
        :class:`ConfigurationError` (:meth:`~mobicoop.controllers.distribution.LoadDistribution.check`)."""
        self.distribution.check(s)
        self._checked = True

    def force_servo_step(self, f_int: np.ndarray, f_int_des: np.ndarray) -> np.ndarray:
        """u (eqs. 27, 33): the integral internal-wrench servo, driven back by the excess
        of the previous command (back-calculation anti-windup,
        :mod:`mobicoop.controllers.force_servo`)."""
        return self.force_servo.update(f_int, f_int_des)

    def load_distribution(
        self,
        s: np.ndarray,
        f_b: np.ndarray,
        u: np.ndarray,
        J: np.ndarray | None = None,
        tau_other: np.ndarray | None = None,
    ) -> np.ndarray:
        """f_h (6L,): the grasp wrenches that apply f_b (6,) at {E} with internal wrench u,
        all world axes (eqs. 25, 26, 31). ``J`` (6L, nv_robot, world axes at the grasp
        points) and ``tau_other`` (the rest of the command) serve the torque-aware "qp"
        distribution, which keeps J^T f_h + tau_other within :attr:`allocation_limits`."""
        if self._qp is None:
            if not self._checked:
                self._check_distribution(s)
            return self.distribution.split(f_b, u, s)
        res: QPSplit = self._qp(f_b, u, s, J, tau_other, self.allocation_limits)
        # the largest limit violation left [N m]: 0 when feasible (or not finite)
        violation = float(res.max_violation) if not res.feasible and np.isfinite(res.max_violation) else 0.0
        rep = self.allocation_report
        rep["cycles"] += 1
        if not res.feasible:
            rep["infeasible"] += 1
            rep["max_violation_Nm"] = max(rep["max_violation_Nm"], violation)
        self._fallback = res.fallback or not res.feasible
        rep["fallback"] += int(self._fallback)
        self._report = {
            "allocation_feasible": float(res.feasible),
            "allocation_fallback": float(self._fallback),
            "allocation_violation_Nm": violation,
        }
        return res.f_h

    def _force_torque(self, tau_o, f_h, u, J, s) -> np.ndarray:
        """tau = tau_o + J^T f_h (eqs. 28, 29) after a Python-level distribution, and the
        back-calculation excess of that command (:func:`windup_excess`). After an
        allocation fallback the command is clipped to :attr:`allocation_limits` (never
        beyond the limits the QP was given)."""
        tau = tau_o + J.T @ f_h
        lim = self.torque_limits
        fallback, self._fallback = self._fallback, False
        if fallback:
            lim = np.minimum(lim, self.allocation_limits)
        if self._limited or self._qp is not None:
            tb = self.tables
            Jf = np.ascontiguousarray(J).reshape(self._L, 6, self._nr)
            f_h = np.ascontiguousarray(f_h, dtype=float)
            s = np.ascontiguousarray(s, dtype=float)
            u = np.asarray(u, float)
            if self._own:  # the same law, the internal wrench in the user's definition
                fr, clipped = realised_wrenches(f_h, tau, lim, Jf, tb.arm_v0, tb.arm_nv)
                self.force_servo.excess[:] = self.distribution.internal(fr, s) - u if clipped else 0.0
            else:
                windup_excess(self.distribution_code, f_h, u, tau, lim, Jf, s, tb.arm_v0, tb.arm_nv,
                              self.force_servo.excess)  # fmt: skip
        return np.clip(tau, -lim, lim) if fallback else tau

    def _force_part(self, tau_motion, f_b, s, Jf, f_h, d):
        """The force part after a compiled motion part, in Python (the QP, or a user's
        distribution): the measured internal wrench, the servo, the distribution and
        tau = tau_motion + J^T
        f_h. Returns (tau, measured f_int)."""
        f_int = self.measured_internal_wrench(s, f_h)
        u = self.force_servo_step(f_int, np.asarray(d.internal_wrench, float))
        J = Jf.reshape(-1, Jf.shape[2])
        return self._force_torque(
            tau_motion, self.load_distribution(s, f_b, u, J, tau_motion), u, J, s
        ), f_int

    # ------------------------------------------------------------------ cycle
    def compute(self, meas: Measurement) -> Command:
        """Torques for the coming interval: the fused cycle on the fast path, else the
        documented steps one by one (module docstring)."""
        if meas.checked and meas.system is self.system:  # made by the simulator: valid
            q, v, f_h = meas.q, meas.v, meas.f_h
        else:
            q, v, f_h = check_measurement(meas, self.system)
        self._report = None  # the "qp" split's flags of this command, set by it
        fast = self._fast
        if fast is None:  # decided once: a subclass's overrides do not change at run time
            fast = self._fast = self.fast_path
        if fast:
            tau, f_int, d = self._compute_fused(meas.t, q, v, f_h)
        else:
            tau, f_int, d = self._compute_steps(meas.t, q, v, f_h)
            if not self._stages_checked:
                self._check_stages_called()
        if not self._own_servo:  # the report's servo: the fused cycle does not update it
            self.force_servo.first = False
        return Command(
            tau,
            Desired(d.object_position, d.object_rotation, d.platform_pose, d.internal_wrench),
            f_int,
            self._report,
        )

    def _call_stage(self, name: str, st, d, size: int) -> np.ndarray:
        """The motion stage ``name`` at (state, desired sample), its output checked
        (:func:`~mobicoop.controllers.stages.stage_output`, (``size``,))."""
        stage = self.stages[name]
        assert stage is not None, "called for a stage that was given"
        self._stages_called.add(name)
        return stage_output(name, stage, stage(st, d), size)

    def _check_stages_called(self) -> None:
        """After a run's first cycle: :class:`ConfigurationError` when a given motion stage
        was not called (a subclass's override replaced the step that calls it)."""
        self._stages_checked = True
        missing = [n for n, st in self.stages.items() if st is not None and n not in self._stages_called]
        if missing:
            steps = ", ".join(self.overridden) or "a replaced method"
            raise ConfigurationError(
                f"{', '.join(missing)} given, but no step of {type(self).__name__} called it in the "
                f"first cycle: {steps} replaces the step that calls it (call the parent's step from "
                "the override, or drop the stage)"
            )

    def _cycle_model(self):
        """The fused cycle's model (:mod:`mobicoop.controllers.cycle`), built at the first
        fused cycle of a run and again when the gains object is replaced (gains are frozen
        dataclasses) or the nominal posture is set."""
        g = self.gains
        if self._model_for is not g:
            self._sync_servo()
            sv = self.force_servo
            # a user's servo runs the force part in Python: its period and unwind unused
            timing = (0.0, 0.0) if self._own_servo else (sv.period, sv.unwind)
            force = (float(sv.gain) if not self._own_servo else float(g.integral), self.distribution_code,
                     self.torque_limits, self._limited, *timing)  # fmt: skip
            self._model = self._model_of(g, force)
            self._model_for = g
        return self._model

    def _sync_servo(self) -> None:
        """The report's servo follows the gains (``gains.integral``, ``tracking_time``): one
        source for the fused cycle and the steps, also when the gains object is replaced
        between or during runs; a user's servo keeps its own."""
        if not self._own_servo:
            g, sv = self.gains, self.force_servo
            sv.gain, sv.tracking_time = float(g.integral), float(g.tracking_time)

    def _cycle_data(self):
        """The fused cycle's :class:`~mobicoop.controllers.cycle.CycleData`: the force
        servo's own arrays (built once per run, after the servo's reset)."""
        if self._data is None:
            sv = self.force_servo
            self._data = CycleData(sv.integral, sv.excess, sv.started)
        return self._data

    def _model_of(self, g, force: tuple):  # pragma: no cover - abstract
        raise NotImplementedError

    def _placements(self, q: np.ndarray) -> np.ndarray:
        """The buffer of the grasp parents' placements for a compiled cycle: it fills
        them itself when the chains are compiled (one call less), else Pinocchio's here."""
        if self.tables.chains_ok:
            return self._H
        return parent_placements(self.data, self.tables, self.model, q, out=self._H)

    def _compute_fused(self, t, q, v, f_h):  # pragma: no cover - abstract
        raise NotImplementedError

    def _compute_steps(self, t, q, v, f_h):  # pragma: no cover - abstract
        raise NotImplementedError


_SERVO_METHODS = ("reset", "update")


def _check_servo(servo, gains) -> None:
    """:class:`ConfigurationError` unless ``servo`` has the servo stage's methods; the
    report's own servo class given explicitly must have the gains' K_i and T_t (the
    controller's gains are its one source; metadata records them)."""
    if type(servo) is InternalWrenchServo:
        given, want = (servo.gain, servo.tracking_time), (float(gains.integral), float(gains.tracking_time))
        if given != want:
            raise ConfigurationError(
                f"internal_wrench_servo InternalWrenchServo has gain {given[0]:g} 1/s and tracking "
                f"time {given[1]:g} s, the gains {want[0]:g} 1/s and {want[1]:g} s: give K_i and "
                "T_t in the gains (integral=, tracking_time=), or pass a servo class of your own"
            )
        return
    missing = [m for m in _SERVO_METHODS if not callable(getattr(servo, m, None))]
    if missing:
        raise ConfigurationError(
            f"internal_wrench_servo {type(servo).__name__} has no {', '.join(m + '()' for m in missing)}; "
            "a servo stage needs reset(period_s), update(f_int, f_int_des) -> u and the arrays "
            "integral and excess (see mobicoop.controllers.force_servo.InternalWrenchServo)"
        )


def _check_servo_arrays(servo, size: int) -> None:
    """:class:`ConfigurationError` unless a user's servo, after its ``reset``, holds the
    arrays ``integral`` and ``excess`` of ``size`` = 6(L-1) floats (the anti-windup
    writes ``excess`` in place, the analysis reads ``integral``)."""
    for name in ("integral", "excess"):
        x = getattr(servo, name, None)
        if not (isinstance(x, np.ndarray) and x.shape == (size,) and x.dtype == np.float64):
            got = "nothing" if x is None else f"{type(x).__name__} {getattr(x, 'shape', '')}".strip()
            raise ConfigurationError(
                f"internal_wrench_servo {type(servo).__name__} must hold {name}, a float array of "
                f"shape ({size},), after reset(); it holds {got}"
            )
