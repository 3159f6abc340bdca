"""Closed-chain simulator: constrained forward dynamics with the loops held closed.

Physics. Each grasp is a 6-D bilateral loop (Pinocchio ``RigidConstraintModel``
CONTACT_6D) between frame ``arm{i}_grasp`` and frame ``object_grasp{i}``, reference frame
LOCAL_WORLD_ALIGNED (its force is then the grasp wrench in world axes, at the grasp
point). Accelerations and constraint wrenches come from ``pin.constraintDynamics`` (exact
KKT solve: proximal mu = 0). Pinocchio 4's newer routes are not used: the
loop-constrained ABA (``pin.lcaba``) is not exact at a usable proximal mu (accelerations
off by 3e-9 at mu = 1e-6, 3e-7 at 1e-8, 5e-3 at 1e-12), and ``FrameAnchorConstraintModel``
is taken by neither ``constraintDynamics`` nor ``lcaba`` in the 4.1 bindings, only by the
iterative ADMM/PGS solvers on a Delassus operator (docs/development.md). The object is not
actuated; the platform is driven by
generalized forces on its 3 DOF (forces along its own x, y axes [N] and a yaw torque
[N m]).

Integrator: semi-implicit (symplectic) Euler at a fixed physics step dt,
``v += dt a(q, v, tau); q = integrate(q, dt v)``, followed by the projection back onto the
constraint manifold (:meth:`Simulator.project_state`): Newton steps on the positions
(mass-weighted least change of q that zeroes the grasp errors log6(arm_grasp^-1
object_grasp)), then the mass-weighted projection of v onto the constraint tangent space.
Baumgarte gains are zero: the projection holds the loops closed to about 1e-12 m / rad,
where Baumgarte alone lets them open by millimetres.

Control runs at its own rate (zero-order hold): the period T = 1/rate is divided into
n = ceil(T / max_step) equal physics steps dt = T / n, so every control instant falls on
a physics step for any rate.

The plant (:mod:`mobicoop.model.actuators`, :mod:`mobicoop.sim.sensors`): the command passes the
delay line and the effort limits; friction acts at every physics step. At a control
instant the F/T sensors report the wrench of the physics step that just ended (under the
torque held over the previous interval). At t = 0 there is no such step: readings are
those at rest under the torques the controller returns for zero measured wrench, found
by calling it once with a zero reading (a "dry" call whose state is then discarded by
``reset``).

Stability: the bounds (:class:`~mobicoop.sim.runlog.StabilityBounds`) are checked at every
control instant and at every physics step in between (against the desired values held
since the last instant); non-finite states, a failing or non-finite controller end the
run as unstable with its time and reason.

The loop itself (the order of those steps, the checks, the reasons) is
:class:`mobicoop.sim.loop.ControlLoop`, the same for the logged run, the hold before t = 0
and the hold between instants; the physics kernels (loops, wrenches, projection, sensing)
are in :mod:`mobicoop.sim.physics`.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pinocchio as pin

from ..controllers.base import Controller, Measurement, controller_info, recorded_info
from ..controllers.distribution import as_distribution
from ..exceptions import ConfigurationError, SimulationError
from ..kernels.chains import compiled_tables, kinematic_tables, parent_placements
from ..model.actuators import Actuators, ActuatorSpec
from ..model.system import System
from ..record.provenance import git_commit, versions
from ..record.results import SimulationResult
from .loop import SETTLE_CONVERGED, ControlLoop
from .physics import (
    STEP_TOLERANCE,
    constraint_datas,
    constraint_models,
    grasp_gaps,
    grasp_wrenches,
    loop_jacobian_into,
    projection_step,
    sensing_step,
)
from .runlog import RunLog, StabilityBounds
from .sensors import FTSensors, FTSensorSpec, readings_to_world

__all__ = [
    "Simulator",
    "StabilityBounds",
    "constraint_models",
    "constraint_datas",
    "grasp_wrenches",
    "grasp_gaps",
    "sensing_step",
    "loop_jacobian_into",
    "projection_step",
    "SETTLE_CONVERGED",
    "STEP_TOLERANCE",
]


# ----------------------------------------------------------------------------- simulator
class Simulator:
    """Simulate a :class:`~mobicoop.model.system.System` under a controller.

    Args:
        system: The plant (its model is exact; a controller may use another).
        max_step: Largest physics step [s]; the step used divides the control period.
        sensors: F/T sensor imperfections (:class:`~mobicoop.sim.sensors.FTSensorSpec`).
        actuators: Actuator options (:class:`~mobicoop.model.actuators.ActuatorSpec`).
        bounds: Stability bounds.
        project: Hold the loops closed by projection (default True); False leaves only
            the constraint-level dynamics (loops drift).
        baumgarte: (Kp [1/s^2], Kd [1/s]) of Pinocchio's Baumgarte corrector (default 0, 0).
        max_samples: Cap on the physics steps of one run (memory and time guard).
    """

    def __init__(
        self,
        system: System,
        *,
        max_step: float = 1e-3,
        sensors: FTSensorSpec | None = None,
        actuators: ActuatorSpec | None = None,
        bounds: StabilityBounds | None = None,
        project: bool = True,
        baumgarte: tuple[float, float] = (0.0, 0.0),
        max_samples: int = 5_000_000,
        contact=None,
    ):
        if (
            isinstance(max_step, bool)
            or not isinstance(max_step, int | float)
            or not math.isfinite(max_step)
            or not 1e-6 <= max_step <= 0.1
        ):
            raise ConfigurationError(f"max_step must be a physics step in [1e-6, 0.1] s, got {max_step!r}")
        self.system = system
        self.model = system.model
        self.data = self.model.createData()
        self.max_step = float(max_step)
        self.sensor_spec = sensors or FTSensorSpec()
        self.actuator_spec = actuators or ActuatorSpec()
        self.bounds = bounds or StabilityBounds()
        self.project_loops = project
        self.max_samples = int(max_samples)
        self.cms = constraint_models(system)
        for cm in self.cms:
            cm.setBaumgarteCorrectorParameters(
                pin.BaumgarteCorrectorParameters(float(baumgarte[0]), float(baumgarte[1]))
            )
        self.cds = constraint_datas(self.cms)
        pin.initConstraintDynamics(self.model, self.data, self.cms, self.cds)
        self.prox = pin.ProximalSettings(1e-12, 0.0, 1)
        self.tables = kinematic_tables(system)
        self._ctables = compiled_tables(self.tables)
        self._H = np.empty((system.n_arms, 4, 4))
        #: environment contact (:class:`mobicoop.model.contact.PlaneContact`) or None
        self.contact = contact
        if contact is not None:
            com = np.array(self.model.inertias[system.object_joint_id].lever)
            self._contact_args = (system.q_object.start, system.v_object.start, com, *contact.arrays())

    def _with_contact(self, q, v, tau):
        """tau plus the contact's generalized force on the object (:mod:`mobicoop.model.contact`)."""
        if self.contact is None:
            return tau
        from ..model.contact import contact_force

        Q = contact_force(q, v, *self._contact_args)[0]
        tau = tau.copy()
        tau[self.system.v_object] += Q
        return tau

    # ------------------------------------------------------------------ physics
    def placements(self, q: np.ndarray) -> np.ndarray:
        """(L, 4, 4) world placements of the grasp frames' parent joints at q (a fresh
        array)."""
        return parent_placements(self.data, self.tables, self.model, q)

    def _arrays(self, **named) -> list[np.ndarray]:
        """The named arrays as float arrays of the shapes the model needs (q (nq,),
        v and tau (nv,), f_h (L, 6)), finite: :class:`SimulationError` naming the bad one
        otherwise (the public methods' boundary; the run loop's own states skip it)."""
        shapes = {"q": (self.model.nq,), "v": (self.model.nv,), "tau": (self.model.nv,),
                  "f_h": (self.system.n_arms, 6)}  # fmt: skip
        out = []
        for name, x in named.items():
            try:
                a = np.ascontiguousarray(x, dtype=float)
            except (TypeError, ValueError):
                raise SimulationError(f"{name} is not a numeric array") from None
            if a.shape != shapes[name]:
                raise SimulationError(f"{name} must have shape {shapes[name]}, got {a.shape}")
            if not np.isfinite(a).all():
                raise SimulationError(f"{name} has non-finite values")
            out.append(a)
        return out

    def dynamics(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray):
        """Accelerations a (nv,) and grasp wrenches f_h (L, 6) at (q, v, tau).

        ``f_h[i]`` = [force; moment] applied by arm i ON the object at ``object_grasp{i}``,
        world axes [N, N m]. ``tau`` is the full (nv,) generalized force, zero on the object.
        """
        return self._dynamics(*self._arrays(q=q, v=v, tau=tau))

    def _dynamics(self, q, v, tau):
        # pin 4 returns a new array, not a view of data.ddq (tests/test_simulator.py)
        if self.contact is not None:
            tau = self._with_contact(q, v, tau)
        a = pin.constraintDynamics(self.model, self.data, q, v, tau, self.cms, self.cds, self.prox)
        return a, grasp_wrenches(self.data.lambda_c, self.system.n_arms)

    def grasp_errors(self, q: np.ndarray) -> np.ndarray:
        """(L, 2): translation [m] and rotation [rad] gap of each grasp loop at q."""
        pin.framesForwardKinematics(self.model, self.data, q)
        out = np.empty((self.system.n_arms, 2))
        for i in range(self.system.n_arms):
            e = pin.log6(
                self.data.oMf[self.system.arm_grasp_ids[i]].actInv(
                    self.data.oMf[self.system.object_grasp_ids[i]]
                )
            ).vector
            out[i] = np.linalg.norm(e[:3]), np.linalg.norm(e[3:])
        return out

    def project_state(self, q: np.ndarray, v: np.ndarray, tol: float = 1e-12, max_iter: int = 20):
        """Project (q, v) onto the constraint manifold and its tangent space.

        Newton steps dq = -M^-1 G^T (G M^-1 G^T)^-1 e, with the velocity projected along,
        until the largest loop error before a step is below ``tol`` (a physics step uses
        :data:`STEP_TOLERANCE`: the drift of one step is 1e-9..2e-8, so one Newton step
        takes the loops to ~1e-15, and the next control instant's logged grasp gap checks
        it). The weighting M^-1 is the inverse
        mass matrix at the input q (any positive definite weighting gives a point on the
        manifold; this one is the kinetic-energy metric)."""
        qa, va = self._arrays(q=q, v=v)
        return self._project(qa, va, tol, max_iter)

    def _project(self, q, v, tol, max_iter=20):
        model, data, tb = self.model, self.data, self.tables
        # computeMinverse's forward pass also leaves data.oMi and data.J (the WORLD joint
        # Jacobians) at q, so the first step needs no separate kinematics pass (tested);
        # the kernel computes the grasp parents' placements itself when it can
        Minv = pin.computeMinverse(model, data, q)
        H = self._H
        for it in range(max_iter):
            if it:
                pin.computeJointJacobians(model, data, q)
            if not tb.chains_ok:
                parent_placements(data, tb, model, out=H)
            emax, dqv = projection_step(q, v, Minv, data.J, H, self._ctables)
            q, v = pin.integrate(model, q, dqv[0]), dqv[1]
            if not emax > tol:  # NaN leaves too: the caller sees a non-finite state
                break
        return q, v

    def step(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, dt: float, a=None, wrenches: bool = False):
        """One physics step: (q, v, a, f_h) after ``v += dt a; q = integrate(q, dt v)`` and
        the projection. ``a`` at the input state is computed here unless given; f_h (the
        grasp wrenches at the input state) only with ``wrenches=True``, else None.
        ``tau``: full (nv,) generalized forces."""
        q, v, tau = self._arrays(q=q, v=v, tau=tau)
        if isinstance(dt, bool) or not isinstance(dt, int | float) or not (math.isfinite(dt) and dt > 0):
            raise ConfigurationError(f"physics step dt must be a positive number of seconds, got {dt!r}")
        return self._step(q, v, tau, dt, a, wrenches)

    def _step(self, q, v, tau, dt, a=None, wrenches=False):
        """:meth:`step` without the argument checks (inputs known valid)."""
        f_h = None
        if a is None:
            a, f = self._dynamics(q, v, tau)
            f_h = f if wrenches else None
        q, v = self._advance(q, v, a, dt)
        return q, v, a, f_h

    def _advance(self, q, v, a, dt):
        """The integrator's step from (q, v) with the acceleration ``a`` at (q, v):
        semi-implicit Euler and the projection (module docstring). A simulator of other
        physics (:class:`mobicoop.sim.compliance.CompliantSimulator`) overrides it."""
        v = v + dt * a
        q = pin.integrate(self.model, q, dt * v)
        if self.project_loops:
            q, v = self._project(q, v, STEP_TOLERANCE)
        return q, v

    # ------------------------------------------------------------------ sensing
    def measure(
        self, t: float, q: np.ndarray, v: np.ndarray, f_h: np.ndarray, sensors: FTSensors | None = None
    ) -> Measurement:
        """What a controller sees at (t, q, v) when the arms apply f_h (L, 6) on the object
        (world axes, at the grasp points): ideal sensors unless ``sensors`` are given."""
        q, v, f_h = self._arrays(q=q, v=v, f_h=f_h)
        return self._sense(t, q, v, f_h, sensors or FTSensors(self.system.n_arms))[0]

    def _sense(self, t, q, v, f_true, sensors: FTSensors):
        """(Measurement, grasp gaps (2,)) at (t, q, v)."""
        tb, H = self.tables, self._H
        if not tb.chains_ok:
            parent_placements(self.data, tb, self.model, q, out=H)
        direct = sensors.passthrough  # the raw reading is the delivered one
        readings, f_world, gaps, finite = sensing_step(
            q, v, f_true, sensors.bias, sensors.noise(), H, self._ctables, direct
        )
        if not direct:
            readings = sensors.deliver(readings)
            f_world = readings_to_world(readings, H, tb.Rl, tb.pl, tb.Rs, tb.ps)
        meas = Measurement(
            t=t, q=q.copy(), v=v.copy(), f_h=f_world, f_sensor=readings, system=self.system, checked=finite
        )
        return meas, gaps

    # ------------------------------------------------------------------ runs
    def control_steps(self, rate_hz: float) -> tuple[int, float]:
        """(physics steps per control period, physics step [s]) for a control rate."""
        if (
            isinstance(rate_hz, bool)
            or not isinstance(rate_hz, int | float)
            or not math.isfinite(rate_hz)
            or rate_hz <= 0
        ):
            raise ConfigurationError(f"control rate must be a positive number of Hz, got {rate_hz!r}")
        period = 1.0 / rate_hz
        if period < self.max_step * (1 - 1e-9) and rate_hz > 1.0 / self.max_step * (1 + 1e-9):
            raise ConfigurationError(
                f"control rate {rate_hz:g} Hz is above the physics rate {1 / self.max_step:.0f} Hz; "
                f"valid: 0 < rate <= {1 / self.max_step:.0f} Hz (or lower max_step)"
            )
        n = max(1, math.ceil(period / self.max_step - 1e-9))
        return n, period / n

    def check_run(self, duration: float, rate_hz: float, settle_s=0.0) -> tuple[int, int, float]:
        """(control instants K, physics steps per period, physics step) of a run;
        :class:`ConfigurationError` for a duration without a control instant or beyond
        ``max_samples`` physics steps, or a bad settle time."""
        if (
            isinstance(duration, bool)
            or not isinstance(duration, int | float)
            or not math.isfinite(duration)
            or duration <= 0
        ):
            raise ConfigurationError(f"duration must be a positive number of seconds, got {duration!r}")
        n_sub, dt = self.control_steps(rate_hz)
        K = int(round(duration * rate_hz))
        if K < 1:
            raise ConfigurationError(
                f"a run of {duration:g} s at {rate_hz:g} Hz has no control instant; "
                f"valid: duration >= 1 / rate = {1 / rate_hz:.3g} s"
            )
        if settle_s != "converged" and (
            isinstance(settle_s, bool)
            or not isinstance(settle_s, int | float)
            or not math.isfinite(settle_s)
            or not 0 <= settle_s <= 60
        ):
            raise ConfigurationError(f"settle time must be in [0, 60] s or 'converged', got {settle_s!r}")
        settle = SETTLE_CONVERGED["cap_s"] if settle_s == "converged" else float(settle_s)
        total = (K + int(round(settle * rate_hz))) * n_sub
        if total > self.max_samples:
            raise ConfigurationError(
                f"the run needs {total} physics steps, above the cap of {self.max_samples} "
                f"(duration {duration:g} s, settle {settle:g} s, step {dt:g} s)"
            )
        return K, n_sub, dt

    def run(
        self,
        controller: Controller,
        duration: float,
        rate_hz: float = 1000.0,
        q0: np.ndarray | None = None,
        v0: np.ndarray | None = None,
        metadata: dict | None = None,
        settle_s: float | str = 0.0,
    ) -> SimulationResult:
        """Simulate ``duration`` seconds under ``controller`` at ``rate_hz``.

        Returns a :class:`~mobicoop.record.results.SimulationResult` logged at the control
        instants. A run that diverges stops there with ``stable = False`` and the time
        and reason (module docstring).

        ``settle_s`` > 0 starts the run in equilibrium under the controller: before t = 0
        the controller holds its t = 0 set-point for that long (not logged), so that its
        integral terms have absorbed the model error when the logged run begins;
        ``"converged"``: until the internal-wrench error is below the tolerance of
        :data:`SETTLE_CONVERGED` (the time it took is in the metadata).
        """
        K, n_sub, dt = self.check_run(duration, rate_hz, settle_s)
        period = 1.0 / rate_hz
        sysm, model = self.system, self.model
        L, nv = sysm.n_arms, model.nv
        q = np.array(sysm.q0 if q0 is None else q0, float)
        v = np.zeros(nv) if v0 is None else np.array(v0, float)
        if q.shape != (model.nq,) or v.shape != (nv,) or not (np.isfinite(q).all() and np.isfinite(v).all()):
            raise ConfigurationError(
                f"initial state must be finite arrays of sizes "
                f"({model.nq},), ({nv},), got {q.shape}, {v.shape}"
            )
        act = Actuators(sysm, self.actuator_spec)
        log = RunLog(K, model.nq, nv, sysm.nv_robot, L)
        info = controller_info(controller)  # the contract (ConfigurationError if broken)
        dist = as_distribution(info["internal_wrench_definition"])
        wall0 = time.perf_counter()
        loop = ControlLoop(self, controller, act, period, n_sub, dt, dist)

        controller.reset(sysm, period)
        # Sensor readings at t = 0 (see module docstring): rest wrench under a dry command.
        dry, fail, f_true = loop.rest(q, v)
        settled_s = 0.0
        sensors = FTSensors(L, self.sensor_spec, period)
        rest_fail = fail
        if not fail:
            assert dry is not None, "ControlLoop.rest returns a command when it reports no failure"
            controller.reset(sysm, period)
            act.reset(dry.tau)
            settled_s, q, v, f_true, fail = loop.settle(q, v, f_true, sensors, settle_s)
        if rest_fail:
            k, stable, reason, fail_t = 0, False, f"at t = 0 (rest command): {rest_fail}", 0.0
        elif fail:  # judged unstable "while settling" (mobicoop.record.verdict), not untracked
            k, stable, fail_t = 0, False, 0.0
            reason = f"while settling (after {settled_s:.4g} s of the hold before t = 0): {fail}"
        else:
            k, stable, reason, fail_t = loop.run(K, q, v, f_true, sensors, log)
        wall = time.perf_counter() - wall0
        meta = dict(metadata or {})
        meta.update(
            rate_hz=float(rate_hz),
            physics_step_s=dt,
            substeps=n_sub,
            settle_s=settle_s if settle_s == "converged" else float(settle_s),
            settled_s=settled_s,
            failed_while_settling=bool(fail) and not rest_fail,
            duration_s=float(duration),
            projection=self.project_loops,
            bounds=self.bounds.__dict__,
            sensors=_spec_dict(self.sensor_spec),
            actuators=self.actuator_spec.__dict__,
            torque_limits_Nm=act.limits.tolist(),
        )
        info = controller_info(controller)  # after the run: its allocation flags
        meta["controller_info"] = recorded_info(info)
        if info["allocation"] is not None:
            meta["allocation"] = dict(info["allocation"])  # the torque-aware distribution's flags
        meta["versions"] = versions()
        meta["git_commit"] = git_commit()
        if self.contact is not None:
            meta["contact"] = self.contact.as_dict()
        return SimulationResult.from_log(
            log, k, sysm, stable=stable, reason=reason, fail_time_s=fail_t, wall_time_s=wall, metadata=meta
        )


def _spec_dict(spec) -> dict:
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in spec.__dict__.items()}
