"""Closed-chain simulator: constrained forward dynamics with loops held closed.

Physics. Each grasp is a 6-D bilateral loop (Pinocchio ``RigidConstraintModel``
CONTACT_6D) between frame ``arm{i}_grasp`` and frame ``object_grasp{i}``, reference frame
LOCAL. Accelerations and constraint wrenches come from ``pin.constraintDynamics`` (exact
KKT solve: proximal mu = 0). The object is not actuated; the platform is driven by
generalized forces on its 3 DOF (forces along its own x, y axes [N] and a yaw torque
[N m]).

Integrator: semi-implicit (symplectic) Euler at a fixed physics step dt,
``v += dt a(q, v, tau); q = integrate(q, dt v)``, followed by a projection back onto the
constraint manifold: Newton steps on the positions (mass-weighted least change of q
that zeroes the grasp errors log6(arm_grasp^-1 object_grasp)), then the mass-weighted
projection of v onto the constraint tangent space (the kinetic-energy-closest velocity
that satisfies the loops). Baumgarte gains are zero: the projection holds the loops
closed to about 1e-12 m / rad (the Newton tolerance), where Baumgarte alone lets them open by millimetres.

Control runs at its own rate (zero-order hold): the period T = 1/rate is divided into
n = ceil(T / max_step) equal physics steps dt = T / n, so every control instant falls on
a physics step for any rate (1000, 500, 200, 120 Hz ...).

Sensors: at a control instant the F/T sensors report the wrench of the physics step
that just ended (under the torque held over the previous interval), so a controller
never sees the effect of the torque it is about to compute. At t = 0 there is no such
step: readings are those at rest under the torques the controller returns for zero
measured wrench, found by calling it once with a zero reading (a "dry" call whose state
is then discarded by ``reset``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from . import kernels
from .controllers.base import Command, Controller, Measurement
from .exceptions import ConfigurationError, SimulationError
from .grasp import internal_basis_pinv, internal_wrench
from .orientation import rotation_angle
from .platform import pose_from_q, wrap_angle
from .results import SimulationResult
from .sensors import FTSensors, FTSensorSpec
from .system import System

__all__ = ["Simulator", "StabilityBounds", "constraint_models", "constraint_datas"]


@dataclass(frozen=True)
class StabilityBounds:
    """A run is declared unstable (and stopped) when any error leaves these bounds.

    Attributes:
        object_position_m: Object position error [m] (5 cm).
        object_orientation_rad: Object orientation error angle [rad] (0.2 rad).
        platform_position_m: Platform position error [m] (5 cm).
        platform_yaw_rad: Platform yaw error [rad] (0.2 rad).
        internal_force_N: Internal force error norm [N] (100 N).
        internal_moment_Nm: Internal moment error norm [N m] (50 N m).
        grasp_gap: Grasp loop error [m or rad] (1 mm).
    """

    object_position_m: float = 0.05
    object_orientation_rad: float = 0.2
    platform_position_m: float = 0.05
    platform_yaw_rad: float = 0.2
    internal_force_N: float = 100.0
    internal_moment_Nm: float = 50.0
    grasp_gap: float = 1e-3


def constraint_models(system: System, model: pin.Model | None = None):
    """The L grasp loops as Pinocchio CONTACT_6D constraint models (LOCAL frame), in
    Pinocchio's own vector type: a Python list would be converted at every
    ``constraintDynamics`` call (7 us of the 15 us of a call at L = 2, measured)."""
    model = model or system.model
    cms = pin.StdVec_RigidConstraintModel()
    for i in range(system.n_arms):
        fa = model.frames[system.arm_grasp_ids[i]]
        fo = model.frames[system.object_grasp_ids[i]]
        cm = pin.RigidConstraintModel(pin.ContactType.CONTACT_6D, model, fa.parentJoint,
                                      fa.placement, fo.parentJoint, fo.placement,
                                      pin.ReferenceFrame.LOCAL)
        cm.name = f"grasp{i + 1}"
        cms.append(cm)
    return cms


def constraint_datas(cms) -> pin.StdVec_RigidConstraintData:
    """The data of each constraint model, in Pinocchio's vector type."""
    cds = pin.StdVec_RigidConstraintData()
    for cm in cms:
        cds.append(cm.createData())
    return cds


class Simulator:
    """Simulate a :class:`~mobicoop.system.System` under a controller.

    Args:
        system: The plant (its model is exact; a controller may use another).
        max_step: Largest physics step [s]; the step used divides the control period.
        sensors: F/T sensor imperfections.
        bounds: Stability bounds.
        project: Hold the loops closed by projection (default True); False leaves only
            the constraint-level dynamics (loops drift).
        baumgarte: (Kp [1/s^2], Kd [1/s]) of Pinocchio's Baumgarte corrector (default 0, 0).
    """

    def __init__(self, system: System, *, max_step: float = 1e-3,
                 sensors: FTSensorSpec | None = None, bounds: StabilityBounds | None = None,
                 project: bool = True, baumgarte: tuple[float, float] = (0.0, 0.0)):
        if not (isinstance(max_step, int | float) and math.isfinite(max_step) and max_step > 0):
            raise ConfigurationError(f"max_step must be a positive number of seconds, got {max_step!r}")
        self.system = system
        self.model = system.model
        self.data = self.model.createData()
        self.max_step = float(max_step)
        self.sensor_spec = sensors or FTSensorSpec()
        self.bounds = bounds or StabilityBounds()
        self.project = project
        self.cms = constraint_models(system)
        for cm in self.cms:
            cm.setBaumgarteCorrectorParameters(
                pin.BaumgarteCorrectorParameters(float(baumgarte[0]), float(baumgarte[1])))
        self.cds = constraint_datas(self.cms)
        pin.initConstraintDynamics(self.model, self.data, self.cms, self.cds)
        self.prox = pin.ProximalSettings(1e-12, 0.0, 1)
        self._nr = system.nv_robot
        self._L = system.n_arms
        self._Npinv = np.ascontiguousarray(internal_basis_pinv(self._L))
        self._tables = kernels.grasp_tables(system)
        self._iq, self._iv = system.q_object.start, system.v_object.start
        self._H_measured = np.empty_like(self._tables.H)  # placements at the measured q
        self._H_step = np.empty_like(self._tables.H)

    # ------------------------------------------------------------------ physics
    def dynamics(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray):
        """Accelerations a (nv,) and grasp wrenches f_h (L, 6) at (q, v, tau).

        ``f_h[i]`` = [force; moment] applied by arm i ON the object at ``object_grasp{i}``,
        world axes [N, N m]. ``tau`` is the full (nv,) generalized force, zero on the object.
        """
        return self._dynamics(q, v, tau, None)

    def _accelerations(self, q, v, tau) -> np.ndarray:
        # a copy: data.ddq is overwritten by the next constrained-dynamics call
        return pin.constraintDynamics(self.model, self.data, q, v, tau, self.cms, self.cds,
                                      self.prox).copy()

    def _dynamics(self, q, v, tau, H):
        """:meth:`dynamics`; ``H``: the grasp parents' placements at q if already at hand."""
        a = self._accelerations(q, v, tau)
        if H is None:
            H = kernels.parent_placements(self.data, self._tables, q, out=self._H_step)
        return a, self._grasp_wrenches(H)

    def _grasp_wrenches(self, H: np.ndarray) -> np.ndarray:
        """f_h (L, 6) of the last constraintDynamics call (compiled twin of
        :meth:`_grasp_wrenches_reference`); ``H``: the grasp parents' placements at its q
        (:func:`mobicoop.kernels.parent_placements`)."""
        return kernels.grasp_wrenches(self.data.lambda_c, H, self._tables.Rl)

    def _grasp_wrenches_reference(self) -> np.ndarray:
        # Pinocchio's contact force of a CONTACT_6D LOCAL loop is the spatial force that
        # the loop applies on joint 1 (the arm) at the contact frame, in that frame's axes.
        # The arm pushes the object with the opposite wrench (the frames coincide).
        f = np.empty((self._L, 6))
        for i, cd in enumerate(self.cds):
            R = cd.oMc1.rotation
            fl = cd.contact_force
            f[i, :3] = -(R @ fl.linear)
            f[i, 3:] = -(R @ fl.angular)
        return f

    def grasp_errors(self, q: np.ndarray) -> np.ndarray:
        """(L, 2): translation [m] and rotation [rad] gap of each grasp loop at q."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return self._grasp_errors_placed()

    def _grasp_errors_placed(self) -> np.ndarray:
        """Grasp gaps from the frame placements already in ``self.data``."""
        out = np.empty((self._L, 2))
        for i in range(self._L):
            e = pin.log6(self.data.oMf[self.system.arm_grasp_ids[i]].actInv(
                self.data.oMf[self.system.object_grasp_ids[i]])).vector
            out[i] = np.linalg.norm(e[:3]), np.linalg.norm(e[3:])
        return out

    def _constraint_jacobian(self, q: np.ndarray):
        """Loop errors e (6L) and their Jacobian G (6L x nv), in the arm grasp frames."""
        model, data, sysm = self.model, self.data, self.system
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        L = self._L
        e = np.empty(6 * L)
        G = np.empty((6 * L, model.nv))
        for i in range(L):
            fa, fo = sysm.arm_grasp_ids[i], sysm.object_grasp_ids[i]
            aMo = data.oMf[fa].actInv(data.oMf[fo])
            e[6 * i:6 * i + 6] = pin.log6(aMo).vector
            Jo = aMo.action @ pin.getFrameJacobian(model, data, fo, pin.LOCAL)
            Ja = pin.getFrameJacobian(model, data, fa, pin.LOCAL)
            G[6 * i:6 * i + 6] = Jo - Ja
        return e, G

    def project_state(self, q: np.ndarray, v: np.ndarray, tol: float = 1e-12,
                      max_iter: int = 20):
        """Project (q, v) onto the constraint manifold and its tangent space.

        Positions: Newton steps dq = -M^-1 G^T (G M^-1 G^T)^-1 e until |e| < tol (in a run
        the drift of one step is 1e-9..2e-8, so one step and one check suffice).
        Velocities: v -= M^-1 G^T (G M^-1 G^T)^-1 G v with G at the projected q. The
        weighting M^-1 is the inverse mass matrix at the input q (any positive definite
        weighting gives a point on the manifold; this one is the kinetic-energy metric).
        """
        Minv = pin.computeMinverse(self.model, self.data, q)
        for _ in range(max_iter):
            e, G = self._constraint_jacobian(q)
            MiGt = Minv @ G.T
            S = G @ MiGt
            if np.max(np.abs(e)) < tol:
                break
            q = pin.integrate(self.model, q, -MiGt @ np.linalg.solve(S, e))
        v = v - MiGt @ np.linalg.solve(S, G @ v)
        return q, v

    def _project_step(self, q: np.ndarray, v: np.ndarray):
        """:meth:`_project_step_reference` with the algebra compiled
        (:func:`mobicoop.kernels.projection_step`)."""
        model, data, tb = self.model, self.data, self._tables
        # computeMinverse's forward pass also leaves data.oMi and data.J (the WORLD joint
        # Jacobians) at q, so no separate computeJointJacobians pass (a test checks it)
        Minv = pin.computeMinverse(model, data, q)
        H = kernels.parent_placements(data, tb, q)
        emax, dq, v_new = kernels.projection_step(q, v, Minv, data.J, tb.mask, H, tb.Rl, tb.pl,
                                                  tb.Ro, tb.po, self._iq, self._iv)
        if not emax <= 1e-6:
            return self.project_state(q, v)
        return pin.integrate(model, q, dq), v_new

    def _project_step_reference(self, q: np.ndarray, v: np.ndarray):
        """The projection of one integration step: one Newton step on q (the drift of one
        step is 1e-9..2e-8 in a run, so the residual after it is ~1e-15 and is checked at
        every control instant as the logged grasp gap) and the velocity projection with the
        same G (off by O(|dq|) ~ 1e-8 relative; the remainder is corrected at the next step).
        Falls back to the full :meth:`project_state` when the drift is unusually large."""
        e, G = self._constraint_jacobian(q)
        if np.max(np.abs(e)) > 1e-6:
            return self.project_state(q, v)
        Minv = pin.computeMinverse(self.model, self.data, q)
        MiGt = Minv @ G.T
        S = G @ MiGt
        x = np.linalg.solve(S, np.column_stack([e, G @ v]))
        return pin.integrate(self.model, q, -MiGt @ x[:, 0]), v - MiGt @ x[:, 1]

    # ------------------------------------------------------------------ runs
    def control_steps(self, rate_hz: float) -> tuple[int, float]:
        """(physics steps per control period, physics step [s]) for a control rate."""
        if not (isinstance(rate_hz, int | float) and math.isfinite(rate_hz) and rate_hz > 0):
            raise ConfigurationError(f"control rate must be a positive number of Hz, got {rate_hz!r}")
        period = 1.0 / rate_hz
        if period < self.max_step * (1 - 1e-9) and rate_hz > 1.0 / self.max_step * (1 + 1e-9):
            raise ConfigurationError(
                f"control rate {rate_hz} Hz is above the physics rate {1 / self.max_step:.0f} Hz; "
                f"valid: 0 < rate <= {1 / self.max_step:.0f} Hz (or lower max_step)"
            )
        n = max(1, math.ceil(period / self.max_step - 1e-9))
        return n, period / n

    def run(self, controller: Controller, duration: float, rate_hz: float = 1000.0,
            q0: np.ndarray | None = None, v0: np.ndarray | None = None,
            metadata: dict | None = None, settle_s: float = 0.0) -> SimulationResult:
        """Simulate ``duration`` seconds under ``controller`` at ``rate_hz``.

        Returns a :class:`~mobicoop.results.SimulationResult` logged at the control
        instants. A run that diverges (non-finite state, grasp gap or tracking errors
        beyond :class:`StabilityBounds`) stops there with ``stable = False``.

        ``settle_s`` > 0 starts the run in equilibrium under the controller: before t = 0
        the controller holds its t = 0 set-point for that long (not logged), so that its
        integral terms have absorbed the model error when the logged run begins.
        """
        if not (isinstance(duration, int | float) and math.isfinite(duration) and duration > 0):
            raise ConfigurationError(f"duration must be a positive number of seconds, got {duration!r}")
        n_sub, dt = self.control_steps(rate_hz)
        period = 1.0 / rate_hz
        K = int(round(duration * rate_hz))
        sysm, model = self.system, self.model
        L, nv, nr = self._L, model.nv, self._nr
        q = np.array(sysm.q0 if q0 is None else q0, float)
        v = np.zeros(nv) if v0 is None else np.array(v0, float)
        sensors = FTSensors(L, self.sensor_spec)
        log = _Log(K, model.nq, nv, L, sysm.grasp_offsets_body, sysm.q_platform, sysm.q_object,
                   sysm.v_object)
        tau_full = np.zeros(nv)
        vr = sysm.v_robot
        wall0 = time.perf_counter()
        stable, reason, fail_t = True, "", None

        controller.reset(sysm, period)
        # Sensor readings at t = 0 (see module docstring): rest wrench under a dry command.
        dry = controller.compute(self._measure(0.0, q, v, np.zeros((L, 6)), sensors, raw=True))
        tau_full[vr] = dry.tau
        _, f_true = self.dynamics(q, v, tau_full)
        controller.reset(sysm, period)
        sensors = FTSensors(L, self.sensor_spec)

        for _ in range(int(round(settle_s * rate_hz))):
            cmd = controller.compute(self._measure(0.0, q, v, f_true, sensors))
            tau_full[vr] = np.asarray(cmd.tau, float)
            q, v, f_true, ok = self._hold(q, v, tau_full, None, f_true, n_sub, dt)
            if not ok:
                break
        k = 0
        for k in range(K):
            t = k * period
            meas = self._measure(t, q, v, f_true, sensors)
            cmd: Command = controller.compute(meas)
            tau = np.asarray(cmd.tau, float)
            if tau.shape != (nr,) or not kernels.all_finite(tau):
                raise SimulationError(
                    f"controller returned torque of shape {tau.shape} with "
                    f"{int(np.sum(~np.isfinite(tau))) if tau.size else 0} non-finite values at "
                    f"t = {t:.4f} s; expected {nr} finite values"
                )
            tau_full[vr] = tau
            # with the placements the measurement at this q has just computed
            a, f_true = self._dynamics(q, v, tau_full, self._H_measured)
            gap = self._gap  # computed by _measure at this q
            within = log.record(k, t, q, v, a, tau_full, f_true, meas, cmd, gap, self._Npinv,
                                self.bounds)
            if not kernels.all_finite(a):
                bad = "non-finite acceleration"
            else:
                bad = "" if within else log.check(k, self.bounds)
            if bad:
                stable, reason, fail_t = False, bad, t
                k += 1
                break
            q, v, f_true, ok = self._hold(q, v, tau_full, a, f_true, n_sub, dt)
            if not ok:
                stable, reason, fail_t = False, "non-finite state", t + period
                k += 1
                break
        else:
            k = K
        wall = time.perf_counter() - wall0
        meta = dict(metadata or {})
        meta.update(rate_hz=float(rate_hz), physics_step_s=dt, substeps=n_sub, settle_s=settle_s,
                    duration_s=float(duration), projection=self.project)
        return log.result(k, sysm, stable, reason, fail_t, wall, meta)

    def step(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, dt: float, a=None,
             wrenches: bool = False):
        """One physics step: (q, v, a, f_h) after ``v += dt a; q = integrate(q, dt v)`` and
        the projection. ``a`` at the input state is computed here unless given; f_h (the
        grasp wrenches at the input state) only with ``wrenches=True``, else None.
        ``tau``: full (nv,) generalized forces."""
        f_h = None
        if a is None:
            if wrenches:
                a, f_h = self._dynamics(q, v, tau, None)
            else:
                a = self._accelerations(q, v, tau)
        v = v + dt * a
        q = pin.integrate(self.model, q, dt * v)
        if self.project:
            q, v = self._project_step(q, v)
        return q, v, a, f_h

    def _hold(self, q, v, tau_full, a, f_true, n_sub: int, dt: float):
        """n_sub physics steps under a held torque (``a``, ``f_true``: acceleration and
        wrenches at the first step, if already computed). Returns (q, v, wrenches of the
        last step, finite?)."""
        for j in range(n_sub):
            last = j == n_sub - 1  # the sensors read the wrench of the last step
            q, v, _, f = self.step(q, v, tau_full, dt, a if j == 0 else None, wrenches=last)
            if f is not None:
                f_true = f
            if not (kernels.all_finite(q) and kernels.all_finite(v)):
                return q, v, f_true, False
        return q, v, f_true, True

    def measure(self, t: float, q: np.ndarray, v: np.ndarray, f_h: np.ndarray,
                sensors: FTSensors | None = None) -> Measurement:
        """What a controller sees at (t, q, v) when the arms apply f_h (L, 6) on the object
        (world axes, at the grasp points): the run loop's measurement, with ideal sensors
        unless ``sensors`` are given."""
        return self._measure(t, q, v, np.asarray(f_h, float),
                             sensors or FTSensors(self._L, FTSensorSpec()))

    def _measure(self, t, q, v, f_true, sensors: FTSensors, raw=False) -> Measurement:
        """The measurement at (t, q, v) (compiled: :func:`mobicoop.kernels.measurement`,
        the formulas of :class:`~mobicoop.sensors.FTSensors` and :meth:`grasp_errors`).
        Sets ``self._gap`` (largest grasp translation [m] and rotation [rad] at q)."""
        tb = self._tables
        H = kernels.parent_placements(self.data, tb, q, out=self._H_measured)
        readings, f_world, self._gap, obj_vel = kernels.measurement(
            np.ascontiguousarray(f_true, dtype=float), H, tb.Rl, tb.pl, tb.Rs, tb.ps, q, v,
            self._iq, self._iv, tb.Ro, tb.po, sensors.bias,
            np.zeros((self._L, 6)) if raw else sensors.noise())
        if raw:
            readings = np.zeros((self._L, 6))
            f_world = readings
        return Measurement(t=t, q=q.copy(), v=v.copy(),
                           object_pose=pin.XYZQUATToSE3(q[self.system.q_object]),
                           object_velocity=obj_vel, f_h=f_world, f_sensor=readings)


_ERROR_SERIES = (  # (log key, stability-bound field, unit), in kernels.record_errors order
    ("object_position_error", "object_position_m", "m"),
    ("object_orientation_error", "object_orientation_rad", "rad"),
    ("platform_position_error", "platform_position_m", "m"),
    ("platform_yaw_error", "platform_yaw_rad", "rad"),
    ("internal_force_error", "internal_force_N", "N"),
    ("internal_moment_error", "internal_moment_Nm", "N m"),
)


@dataclass
class _Log:
    """The run log: one row per control instant, written in place.

    Per instant: the state, torques, true and measured wrenches, gaps, the desired values
    and (:func:`mobicoop.kernels.record_errors`) platform pose, internal wrench and the
    tracking errors that :meth:`check` compares with the bounds. The object pose and twist
    series are derived from q and v at the end (:meth:`result`)."""

    K: int
    nq: int
    nv: int
    L: int
    s_body: np.ndarray
    q_platform: slice
    q_object: slice
    v_object: slice
    arrays: dict = field(default_factory=dict)

    def __post_init__(self):
        K, L = self.K, self.L
        nI = 6 * (L - 1)
        self.arrays = {
            "t": np.zeros(K), "q": np.zeros((K, self.nq)), "v": np.zeros((K, self.nv)),
            "a": np.zeros((K, self.nv)), "tau": np.zeros((K, self.nv)),
            "f_h": np.zeros((K, L, 6)), "f_h_measured": np.zeros((K, L, 6)),
            "grasp_gap": np.zeros((K, 2)), "internal_wrench": np.zeros((K, nI)),
            "object_position_des": np.full((K, 3), np.nan),
            "object_rotation_des": np.full((K, 3, 3), np.nan),
            "platform_pose": np.zeros((K, 3)),
            "platform_pose_des": np.full((K, 3), np.nan),
            "internal_wrench_des": np.full((K, nI), np.nan),
        }
        self.errors = np.zeros((K, len(_ERROR_SERIES)))
        self.has_desired = False
        self._s_body = np.ascontiguousarray(self.s_body)
        self._iq, self._iqp = self.q_object.start, self.q_platform.start
        self._bounds_of = self._bounds = None
        self._nan_des = (np.full(3, np.nan), np.full((3, 3), np.nan), np.full(3, np.nan),
                         np.full(nI, np.nan))

    def record(self, k, t, q, v, a, tau, f_true, meas: Measurement, cmd: Command, gap, Npinv,
               bounds: StabilityBounds | None = None) -> bool:
        """Row k (compiled: :func:`mobicoop.kernels.record_row`); True when within
        ``bounds`` (then :meth:`check` has nothing to report)."""
        A = self.arrays
        d = cmd.desired
        has = d is not None
        if has:
            self.has_desired = True
            dp, dR, dpl, dw = (np.asarray(d.object_position, float),
                               np.ascontiguousarray(d.object_rotation, dtype=float),
                               np.asarray(d.platform_pose, float),
                               np.asarray(d.internal_wrench, float))
            if (dp.shape != (3,) or dR.shape != (3, 3) or dpl.shape != (3,)
                    or dw.shape != (6 * (self.L - 1),)):
                raise SimulationError(
                    f"the controller's desired values have shapes {dp.shape}, {dR.shape}, "
                    f"{dpl.shape}, {dw.shape}; expected (3,), (3, 3), (3,), "
                    f"({6 * (self.L - 1)},) (object position, rotation, platform pose, "
                    "internal wrench)")
        else:
            dp, dR, dpl, dw = self._nan_des
        if self._bounds is None or bounds is not self._bounds_of:
            self._bounds_of = bounds
            b = bounds or StabilityBounds()
            self._bounds = np.array([getattr(b, name) for _, name, _ in _ERROR_SERIES]
                                    + [b.grasp_gap])
        self._gap_now = gap
        return kernels.record_row(
            k, t, q, v, a, tau, f_true, meas.f_h, gap, dp, dR, dpl, dw, has, self._s_body,
            Npinv, self._iq, self._iqp, self._bounds, A["t"], A["q"], A["v"], A["a"], A["tau"], A["f_h"],
            A["f_h_measured"], A["grasp_gap"], A["internal_wrench"], A["platform_pose"],
            self.errors, A["object_position_des"], A["object_rotation_des"],
            A["platform_pose_des"], A["internal_wrench_des"])

    def record_reference(self, k, t, q, v, a, tau, f_true, meas: Measurement, cmd: Command,
                         gap, Npinv):
        """Row k in NumPy (the formulas :meth:`record` compiles; used by the tests)."""
        A = self.arrays
        A["t"][k] = t
        A["q"][k] = q
        A["v"][k] = v
        A["a"][k] = a
        A["tau"][k] = tau
        A["f_h"][k] = f_true
        A["f_h_measured"][k] = meas.f_h
        A["grasp_gap"][k] = gap
        oMb = meas.object_pose
        s = self.s_body @ oMb.rotation.T
        A["internal_wrench"][k] = internal_wrench(f_true, s, Npinv)
        A["platform_pose"][k] = pose_from_q(q[self.q_platform])
        err = np.zeros(len(_ERROR_SERIES))
        d = cmd.desired
        if d is not None:
            self.has_desired = True
            A["object_position_des"][k] = d.object_position
            A["object_rotation_des"][k] = d.object_rotation
            A["platform_pose_des"][k] = d.platform_pose
            A["internal_wrench_des"][k] = d.internal_wrench
            err[0] = np.linalg.norm(d.object_position - oMb.translation)
            err[1] = rotation_angle(d.object_rotation, oMb.rotation)
            dp = d.platform_pose - A["platform_pose"][k]
            err[2] = math.hypot(dp[0], dp[1])
            err[3] = abs(wrap_angle(dp[2]))
            ew = (d.internal_wrench - A["internal_wrench"][k]).reshape(-1, 6)
            err[4] = np.linalg.norm(ew[:, :3]) if ew.size else 0.0
            err[5] = np.linalg.norm(ew[:, 3:]) if ew.size else 0.0
        self.errors[k] = err
        self._gap_now = gap

    def check(self, k, b: StabilityBounds) -> str:
        """"" if instant k is within the bounds, else the first bound exceeded."""
        err = self.errors[k]
        gap = float(max(self._gap_now))
        if (gap <= b.grasp_gap and err[0] <= b.object_position_m
                and err[1] <= b.object_orientation_rad and err[2] <= b.platform_position_m
                and err[3] <= b.platform_yaw_rad and err[4] <= b.internal_force_N
                and err[5] <= b.internal_moment_Nm):
            return ""
        checks = [("grasp gap", gap, b.grasp_gap, "m|rad")] + [
            (key.replace("_", " "), err[j], getattr(b, bound), unit)
            for j, (key, bound, unit) in enumerate(_ERROR_SERIES)]
        for name, val, lim, unit in checks:
            if not np.isfinite(val) or val > lim:
                return f"{name} {val:.4g} {unit} exceeds the bound {lim:g} {unit}"
        return ""

    def result(self, n, system: System, stable, reason, fail_t, wall, meta) -> SimulationResult:
        A = {key: val[:n].copy() for key, val in self.arrays.items()}
        for j, (key, _, _) in enumerate(_ERROR_SERIES):
            A[key] = self.errors[:n, j].copy()
        # object pose (x, y, z, qx, qy, qz, qw) and twist (world axes) from q and v
        qo, vo = A["q"][:, self.q_object], A["v"][:, self.v_object]
        pose = np.empty((n, 7))
        vel = np.empty((n, 6))
        for k in range(n):
            M = pin.XYZQUATToSE3(qo[k])
            pose[k] = pin.SE3ToXYZQUAT(M)
            R = M.rotation
            vel[k, :3] = R @ vo[k, :3]
            vel[k, 3:] = R @ vo[k, 3:]
        A["object_pose"], A["object_velocity"] = pose, vel
        return SimulationResult(
            arrays=A, n_arms=self.L, armature=np.array(system.model.armature),
            gravity=np.array(system.model.gravity.linear), stable=stable, reason=reason,
            fail_time_s=fail_t, wall_time_s=wall, has_desired=self.has_desired, metadata=meta,
        )
