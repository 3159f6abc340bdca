"""The report's dynamic hybrid position/force controller (eqs. 12-28).

Motion part, every control instant, with the controller's (possibly wrong) model:

* u1 (eq. 19): platform servo in world coordinates (x, y, phi), mapped to the derivative
  of Pinocchio's body twist (:func:`mobicoop.kernels.platform.body_acceleration`):
  :func:`platform_servo`.
* u2 (eq. 20): object servo, :func:`object_servo`. Default: SO(3) error log(R_des R^T)
  (singularity-free). Option ``orientation="euler"``: the report's Z-X-Z form, eqs.
  (13)-(15) with the corrected A_delta and the A_delta_dot x_dot term (docs/errata.md, items 1 and 2).
* a_b,des (eq. 15), a_h,des = W^T a_b,des + a_c (eq. 16,
  :func:`mobicoop.kernels.grasp.grasp_accelerations`).
* Per-arm decomposition (eq. 17), :func:`decomposed_accelerations`: theta_ddot^(i) =
  J_i^-1 (a_hi,des - J_ib theta_ddot^(b) - J_dot theta_dot |_i); no pseudo-inverse of the
  composite J. For a redundant arm (n_i > 6) J_i^-1 becomes Khatib's dynamically
  consistent generalised inverse J_i# = M_i^-1 J_i^T (J_i M_i^-1 J_i^T)^-1 (O. Khatib,
  "A unified approach for motion and force control of robot manipulators: the operational
  space formulation", IEEE J. Robotics and Automation 3(1), 1987), with M_i arm i's block
  of M, plus the null-space term (I - J_i# J_i) z_i of a posture task toward the nominal
  configuration with joint-limit avoidance (:func:`null_space_task`), z_i first projected
  on null(J_i) (Euclidean, so that the self-motion descends the posture and limit
  potentials; without it the inertia weighting lets a light joint's limit push be
  absorbed). The null-space motion is dynamically consistent: it changes neither the
  grasp accelerations nor the grasp forces.
* tau_m = M theta_ddot_des + h (eq. 18).

Force part (eqs. 26, 27): tau_f = J^T f_h with f_h the load distribution of
f_b = M_b a_b,des + q (eq. 2, :func:`mobicoop.kernels.payload.object_wrench`) and the servoed
internal wrench u3 = f_int,des + K_i int (f_int,des - f_int) dt, f_int measured by the
F/T sensors in the distribution's definition (for the report's equal split,
f_h = W_bar^-1 (W_E^+ f_b + N u3) and f_int = N^+ W_bar f_h). Total tau = tau_m + tau_f
(eq. 28).

:func:`dynamic_cycle` is the whole cycle fused, composed of the functions above;
:class:`DynamicHybridController` exposes each as a documented step and runs the fused
cycle only when no step is overridden (:mod:`mobicoop.controllers.hybrid`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..exceptions import ConfigurationError
from ..kernels.chains import robot_kinematics
from ..kernels.grasp import grasp_accelerations
from ..kernels.lie import log3
from ..kernels.linalg import cholesky_solve, jit, mm, mtv, mv
from ..kernels.orientation import A_delta, A_delta_dot, matrix_to_zxz
from ..kernels.payload import object_wrench
from ..kernels.platform import body_acceleration, pose_error
from ..model.state import SystemState, compute_state
from ..model.system import System
from ..model.trajectory import Trajectory, TrajectorySample
from .base import check_choice
from .cycle import DynamicCycleModel
from .distribution import LoadDistribution
from .force_servo import force_part
from .gains import DynamicGains
from .hybrid import HybridController

__all__ = [
    "DynamicHybridController",
    "ORIENTATIONS",
    "platform_servo",
    "object_servo",
    "null_space_task",
    "decomposed_accelerations",
    "stacked_accelerations",
    "dynamic_motion",
    "dynamic_cycle",
]

ORIENTATIONS = ("so3", "euler")
_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


# ----------------------------------------------------------------------------- formulas
@jit
def platform_servo(pose, rates, v_body, pose_des, rates_des, acc_des, Kp, Kv):
    """u1 (eq. 19) in world rates, returned as the derivative of the platform's body twist.

    Args: pose (x, y, phi), rates (world), v_body (vx, vy, wz); the desired pose, rates and
    accelerations (world); Kp [1/s^2], Kv [1/s]."""
    u1 = acc_des + Kv * (rates_des - rates) + Kp * pose_error(pose_des, pose)
    return body_acceleration(pose[2], v_body, u1)


@jit
def object_servo(p, R, vel, p_des, R_des, vel_des, acc_des, Kp, Kv):
    """a_b,des (eqs. 15, 20), SO(3) orientation error log(R_des R^T): world axes at the
    COM [m/s^2, rad/s^2]. vel, vel_des, acc_des: [linear; angular] (6,)."""
    a = acc_des + Kv * (vel_des - vel)
    a[:3] += Kp * (p_des - p)
    a[3:] += Kp * log3(mm(R_des, R.T))
    return a


@jit
def null_space_task(q, v_robot, arm_v0, arm_nv, iq, q_nom, q_lo, q_hi, Kp, Kv, margin):
    """z (nv_robot,): the posture acceleration of redundant arms (n_i > 6), zero elsewhere
    [rad/s^2]: Kp (q_nom - q) - Kv q_dot, and, for a joint closer than ``margin`` to a
    limit (d the distance to it), a stiffer spring K_l (margin - d) away from the limit
    with its own critical damping 2 sqrt(K_l) q_dot, K_l = 25 Kp: the avoidance dominates
    the posture pull near a limit."""
    z = np.zeros(v_robot.shape[0])
    Kl = 25.0 * Kp
    Dl = 2.0 * np.sqrt(Kl)
    for i in range(arm_v0.shape[0]):
        if arm_nv[i] <= 6:
            continue
        for k in range(arm_v0[i], arm_v0[i] + arm_nv[i]):
            j = iq[k]
            z[k] = Kp * (q_nom[j] - q[j]) - Kv * v_robot[k]
            d_lo = q[j] - q_lo[j]
            d_hi = q_hi[j] - q[j]
            if d_lo < margin:
                z[k] += Kl * (margin - d_lo) - Dl * min(v_robot[k], 0.0)
            if d_hi < margin:
                z[k] -= Kl * (margin - d_hi) + Dl * max(v_robot[k], 0.0)
    return z


@jit
def decomposed_accelerations(Jf, drift, vdot_b, a_h, arm_v0, arm_nv, M, z):
    """theta_ddot_des (nv_robot,) by the per-arm decomposition, eq. (17).

    Args:
        Jf: (L, 6, nv_robot) grasp Jacobians, world axes at the grasp points (eq. 8).
        drift: (L, 6) J_dot theta_dot per grasp. vdot_b: (3,) platform body-twist rate.
        a_h: (6L,) desired grasp accelerations (eq. 16). arm_v0, arm_nv: each arm's block.
        M: (nv_robot, nv_robot) robot inertia (its arm blocks weight redundant arms).
        z: (nv_robot,) null-space accelerations of redundant arms (module docstring).
    """
    nr = M.shape[0]
    th = np.zeros(nr)
    th[:3] = vdot_b
    for i in range(arm_v0.shape[0]):
        a0, n = arm_v0[i], arm_nv[i]
        Ji = np.ascontiguousarray(Jf[i][:, a0 : a0 + n])
        rhs = a_h[6 * i : 6 * i + 6] - drift[i] - mv(np.ascontiguousarray(Jf[i][:, :3]), vdot_b)
        if n == 6:
            th[a0 : a0 + n] = np.linalg.solve(Ji, rhs)
        else:  # Khatib: Jbar = M_i^-1 J_i^T (J_i M_i^-1 J_i^T)^-1
            Mi = np.ascontiguousarray(M[a0 : a0 + n, a0 : a0 + n])
            MiJt = np.linalg.solve(Mi, np.ascontiguousarray(Ji.T))
            Jbar = np.linalg.solve(Ji @ MiJt, MiJt.T).T
            zi = z[a0 : a0 + n].copy()
            # the task's own part removed first (Euclidean projection on null(J_i)): the
            # self-motion then descends the posture and limit potentials themselves
            zi -= mtv(Ji, np.linalg.solve(Ji @ Ji.T, mv(Ji, zi)))
            th[a0 : a0 + n] = mv(Jbar, rhs - mv(Ji, zi)) + zi
    return th


@jit
def stacked_accelerations(Jf, drift, vdot_b, a_h):
    """theta_ddot (nv_robot,) of the composite baseline: the stacked equations
    [J; S] theta_ddot = [a_h - drift; vdot_b] (S selects the platform) solved at once,
    minimum-norm least squares theta_ddot = A^T (A A^T)^-1 b with one Cholesky solve of
    size 6L + 3. With square J_i it equals eq. (17)'s solution."""
    L = Jf.shape[0]
    nr = Jf.shape[2]
    n = 6 * L + 3
    A = np.zeros((n, nr))
    b = np.empty((n, 1))
    for i in range(L):
        A[6 * i : 6 * i + 6] = Jf[i]
        b[6 * i : 6 * i + 6, 0] = a_h[6 * i : 6 * i + 6] - drift[i]
    for k in range(3):
        A[6 * L + k, k] = 1.0
        b[6 * L + k, 0] = vdot_b[k]
    y = cholesky_solve(A @ A.T, b)
    return mtv(A, y[:, 0])


@jit
def dynamic_motion(tables, model, kin, d, meas):
    """The motion part of the cycle: (tau_m (eq. 18), f_b (eq. 2 at a_b,des), s, Jf).

    Args:
        tables: :class:`~mobicoop.kernels.chains.CompiledTables` of the system.
        model: :class:`~mobicoop.controllers.cycle.DynamicCycleModel`.
        kin: (M, h, Jw, H, drift, z) of the controller's model at the measured state: the
            full (nv, nv) mass matrix and (nv,) nonlinear effects, ``data.J`` (6, nv,
            WORLD), the (L, 4, 4) world placements of the grasp frames' parent joints, the
            (L, 6) classical grasp accelerations at zero joint acceleration (world axes),
            and the null-space accelerations z (nv_robot,) of redundant arms.
        d: the desired sample (:class:`mobicoop.model.trajectory.TrajectorySample`).
        meas: (q, v, f_h): the full configuration and velocity (Pinocchio coordinates;
            the object's entries are not read) and the (L, 6) F/T wrenches.
    """
    M, h, Jw, H, drift, z = kin
    q, v = meas[0], meas[1]
    tb = tables
    ivp, nr = tb.iv_platform, tb.nv_robot
    Jf, R, p, s, vel, pose, rates = robot_kinematics(q, v, Jw, H, tb)
    vb = v[ivp : ivp + 3].copy()
    vdot_b = platform_servo(pose, rates, vb, d.platform_pose, d.platform_rates, d.platform_acceleration,
                            model.Kp1, model.Kv1)  # eq. 19  # fmt: skip
    a_b = object_servo(p, R, vel, d.object_position, d.object_rotation, d.object_velocity,
                       d.object_acceleration, model.Kp2, model.Kv2)  # eqs. 15, 20  # fmt: skip
    a_h = grasp_accelerations(a_b, vel[3:], s)  # eq. 16
    Mr = np.ascontiguousarray(M[ivp : ivp + nr, ivp : ivp + nr])
    if model.resolution == 0:
        th = decomposed_accelerations(Jf, drift, vdot_b, a_h, tb.arm_v0, tb.arm_nv, Mr, z)
    else:
        th = stacked_accelerations(Jf, drift, vdot_b, a_h)
    tau_m = mv(Mr, th) + h[ivp : ivp + nr]  # eq. 18
    f_b = object_wrench(model.mass, model.I_body, R, vel[3:], model.gravity, a_b)  # eq. 2
    return tau_m, f_b, s, Jf


@jit
def dynamic_cycle(tables, model, data, kin, d, meas):
    """One whole cycle (eqs. 12-28): :func:`dynamic_motion`, the measured internal wrench
    and the integral servo (eq. 27, ``data.integral`` advanced in place), the load
    distribution (eqs. 25, 26) and tau = tau_m + J^T f_h (eq. 28).

    Args: as :func:`dynamic_motion`, and ``data`` the
    :class:`~mobicoop.controllers.cycle.CycleData`. Returns (tau (nv_robot,) [N, N m],
    measured internal wrench)."""
    tau, f_b, s, Jf = dynamic_motion(tables, model, kin, d, meas)
    return force_part(tables, model, data, tau, f_b, s, Jf, d.internal_wrench, meas[2])


# ----------------------------------------------------------------------------- controller
class DynamicHybridController(HybridController):
    """Dynamic hybrid controller of the report, section 3.

    Args:
        system: The system (index maps, frames).
        trajectory: Desired object, platform and internal-wrench trajectory.
        gains: :class:`DynamicGains`.
        model: The controller's Pinocchio model (default: the exact plant model); see
            :func:`mobicoop.model.model_errors.perturbed_model`.
        orientation: "so3" (default) or "euler".
        load_distribution: a name of :mod:`mobicoop.kernels.distribution` ("equal", the
            report's) or a :class:`~mobicoop.controllers.distribution.LoadDistribution`.
        torque_limits: actuator limits known to the controller (anti-windup).
        internal_wrench_servo: the servo stage, as
            :class:`~mobicoop.controllers.hybrid.HybridController` (None: the report's).
        platform_servo, object_servo, null_space_task: motion stages
            (:mod:`mobicoop.controllers.stages`: u1 (3,), a_b,des (6,), z (nv_robot,));
            None: the report's.

    Documented steps (override any; ``compute`` then calls them one by one):
    :meth:`desired`, :meth:`platform_acceleration`, :meth:`object_acceleration`,
    :meth:`joint_accelerations`, :meth:`measured_internal_wrench`,
    :meth:`force_servo_step`, :meth:`load_distribution`.
    """

    name = "dynamic"
    STEPS = (
        "desired",
        "platform_acceleration",
        "object_acceleration",
        "joint_accelerations",
        "measured_internal_wrench",
        "force_servo_step",
        "load_distribution",
    )
    _resolution = 0  # dynamic_motion: 0 the per-arm decomposition, 1 the stacked baseline

    def __init__(
        self,
        system: System,
        trajectory: Trajectory,
        gains: DynamicGains | None = None,
        model: pin.Model | None = None,
        orientation: str = "so3",
        load_distribution: str | LoadDistribution = "equal",
        torque_limits: np.ndarray | None = None,
        *,
        internal_wrench_servo=None,
        platform_servo=None,
        object_servo=None,
        null_space_task=None,
    ):
        check_choice("orientation servo", orientation, ORIENTATIONS)
        self.orientation = orientation
        super().__init__(
            system,
            trajectory,
            gains or DynamicGains(),
            model,
            load_distribution,
            torque_limits,
            internal_wrench_servo=internal_wrench_servo,
            platform_servo=platform_servo,
            object_servo=object_servo,
            null_space_task=null_space_task,
        )
        if self._resolution == 1 and null_space_task is not None:
            raise ConfigurationError(
                f"null_space_task given to {type(self).__name__}: its stacked minimum-norm solution "
                "has no null-space term to take it (the dynamic controller's per-arm decomposition has)"
            )
        self._drift = np.empty((system.n_arms, 6))
        self._no_null = np.zeros(system.nv_robot)  # six-DOF arms: no null-space task

    def reset(self, system, period_s: float) -> None:
        super().reset(system, period_s)
        self._delta_prev: np.ndarray | None = None
        self._sample: TrajectorySample | None = None  # the desired sample of the cycle in progress

    def _fused_ok(self) -> bool:
        return self.orientation == "so3" and super()._fused_ok()

    def info(self) -> dict:
        """:meth:`HybridController.info` plus ``orientation``."""
        return {**super().info(), "orientation": self.orientation}

    # -- documented steps
    def platform_acceleration(self, st: SystemState, d: TrajectorySample) -> np.ndarray:
        """u1 (eq. 19) in world rates (the ``platform_servo`` stage's, or the report's),
        returned as the derivative of the body twist."""
        if self.stages["platform_servo"] is not None:
            u1 = self._call_stage("platform_servo", st, d, 3)
            v_body = np.ascontiguousarray(st.v[self.system.v_platform])
            return body_acceleration(float(st.platform_pose[2]), v_body, u1)
        g = self.gains
        return platform_servo(
            st.platform_pose,
            st.platform_rates,
            np.ascontiguousarray(st.v[self.system.v_platform]),
            d.platform_pose,
            d.platform_rates,
            d.platform_acceleration,
            g.Kp1,
            g.Kv1,
        )

    def object_acceleration(self, st: SystemState, d: TrajectorySample) -> np.ndarray:
        """a_b,des (eqs. 15, 20), world axes at the COM [m/s^2, rad/s^2]: the
        ``object_servo`` stage's, or the report's."""
        if self.stages["object_servo"] is not None:
            return self._call_stage("object_servo", st, d, 6)
        g = self.gains
        p, R, vel = st.object_pose.translation, st.object_pose.rotation, st.object_velocity
        if self.orientation == "so3":
            return object_servo(
                p,
                R,
                vel,
                d.object_position,
                d.object_rotation,
                d.object_velocity,
                d.object_acceleration,
                g.Kp2,
                g.Kv2,
            )
        lin = (
            d.object_acceleration[:3]
            + g.Kv2 * (d.object_velocity[:3] - vel[:3])
            + g.Kp2 * (d.object_position - p)
        )
        delta = matrix_to_zxz(R, near=self._delta_prev)
        self._delta_prev = delta
        delta_d = matrix_to_zxz(d.object_rotation, near=delta)
        A = A_delta(delta)
        A_d = A_delta(delta_d)
        ddot = np.linalg.solve(A, vel[3:])
        ddot_d = np.linalg.solve(A_d, d.object_velocity[3:])
        dddot_d = np.linalg.solve(A_d, d.object_acceleration[3:] - A_delta_dot(delta_d, ddot_d) @ ddot_d)
        u2 = dddot_d + g.Kv2 * (ddot_d - ddot) + g.Kp2 * (delta_d - delta)  # eq. (20)
        ang = A @ u2 + A_delta_dot(delta, ddot) @ ddot  # eq. (15)
        return np.concatenate([lin, ang])

    def joint_accelerations(self, st: SystemState, vdot_b: np.ndarray, a_h: np.ndarray) -> np.ndarray:
        """theta_ddot_des (nv_robot,) by the per-arm decomposition, eq. (17), with the
        null-space task's accelerations z (the ``null_space_task`` stage's at this cycle's
        desired sample, or the report's posture task)."""
        tb = self.tables
        L, nr = self.system.n_arms, self.system.nv_robot
        Jf = np.ascontiguousarray(st.J.reshape(L, 6, nr))
        drift = np.ascontiguousarray(st.drift.reshape(L, 6))
        if self._resolution == 1:
            return stacked_accelerations(Jf, drift, vdot_b, a_h)
        if self.stages["null_space_task"] is not None:
            z = self._call_stage("null_space_task", st, self._sample, self.system.nv_robot)
        else:
            z = self._null_task(st.q, np.ascontiguousarray(st.v[self.system.v_robot]))
        return decomposed_accelerations(
            Jf, drift, vdot_b, a_h, tb.arm_v0, tb.arm_nv, np.ascontiguousarray(st.M), z
        )

    def _null_task(self, q, v_robot):
        if not self._redundant:
            return self._no_null
        g = self.gains
        iq, q_nom, lo, hi = self._null
        return null_space_task(
            q,
            v_robot,
            self.tables.arm_v0,
            self.tables.arm_nv,
            iq,
            q_nom,
            lo,
            hi,
            g.null_omega**2,
            2 * g.null_zeta * g.null_omega,
            g.limit_margin,
        )

    # -- the cycle
    def _compute_steps(self, t, q, v, f_h):
        st = compute_state(self.system, self.model, self.data, q, v)
        d = self._sample = self.desired(t)  # the cycle's sample, for the null-space stage
        vdot_b = self.platform_acceleration(st, d)
        a_b = self.object_acceleration(st, d)
        a_h = grasp_accelerations(a_b, st.object_velocity[3:], st.s)  # eq. (16)
        th = self.joint_accelerations(st, vdot_b, a_h)
        tau_m = st.M @ th + st.h  # eq. (18)
        f_int = self.measured_internal_wrench(st.s, f_h)
        u3 = self.force_servo_step(f_int, np.asarray(d.internal_wrench, float))  # eq. (27)
        f_b = object_wrench(
            self.m_b, self.I_b, st.object_pose.rotation, st.object_velocity[3:], self.gravity, a_b
        )  # eq. (2)
        f_hd = self.load_distribution(st.s, f_b, u3, st.J, tau_m)  # eqs. (25), (26)
        return self._force_torque(tau_m, f_hd, u3, st.J, st.s), f_int, d  # eq. (28)

    def _model_of(self, g, force: tuple) -> DynamicCycleModel:
        return DynamicCycleModel(self.m_b, self.I_b, self.gravity, g.Kp1, g.Kv1, g.Kp2,
                                 g.Kv2, self._resolution, *force)  # fmt: skip

    def _compute_fused(self, t, q, v, f_h):
        model, data = self.model, self.data
        pin.computeAllTerms(model, data, q, v)
        H = self._placements(q)
        drift = self._drift
        for i, f in enumerate(self.system.arm_grasp_ids):
            drift[i] = pin.getFrameClassicalAcceleration(model, data, f, _LWA).vector
        d = self.desired(t)
        kin = (data.M, data.nle, data.J, H, drift, self._null_task(q, v[self.system.v_robot]))
        meas = (q, v, f_h)
        if self._python_force:  # the motion part compiled, the force part in Python (QP, own G#)
            tau_m, f_b, s, Jf = dynamic_motion(self._ctables, self._cycle_model(), kin, d, meas)
            return (*self._force_part(tau_m, f_b, s, Jf, f_h, d), d)
        tau, f_int = dynamic_cycle(self._ctables, self._cycle_model(), self._cycle_data(), kin, d, meas)
        return tau, f_int, d


DynamicHybridController._fused_base = DynamicHybridController
