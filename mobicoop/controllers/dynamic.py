"""The report's dynamic hybrid position/force controller (eqs. 12-28).

Motion part, every control instant, with the controller's (possibly wrong) model:

* u1 (eq. 19): platform servo in world coordinates (x, y, phi), mapped to the derivative
  of Pinocchio's body twist (:func:`mobicoop.platform.body_acceleration`).
* u2 (eq. 20): object servo. Default: SO(3) error log(R_des R^T) (singularity-free).
  Option ``orientation="euler"``: the report's Z-X-Z form, eqs. (13)-(15) with the
  corrected A_delta and the A_delta_dot x_dot term.
* a_b,des (eq. 15), a_h,des = W^T a_b,des + a_c (eq. 16).
* Per-arm decomposition (eq. 17): theta_ddot^(i) = J_i^-1 (a_hi,des - J_ib theta_ddot^(b)
  - J_dot theta_dot |_i); no pseudo-inverse of the composite J.
* tau_m = M theta_ddot_des + h (eq. 18).

Force part (eqs. 26, 27): tau_f = J^T W_bar^-1 {W_E^+ (M_b a_b,des + q) + N u3} with
u3 = f_int,des + K_i int (f_int,des - f_int) dt, f_int = N^+ W_bar f_h measured by the
F/T sensors (forward Euler, the measurement of the interval that just ended). Total
tau = tau_m + tau_f (eq. 28).

Two implementations of the same cycle: :meth:`DynamicHybridController.compute_reference`
composes the NumPy pieces above (readable, one function per equation);
:meth:`DynamicHybridController.compute` makes the same Pinocchio calls and hands the
algebra to the compiled :func:`mobicoop.kernels.dynamic_cycle` (used for the SO(3)
servo; the Euler servo always runs the reference). Tests check that both agree.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .. import kernels
from .. import platform as plat
from ..exceptions import ConfigurationError
from ..grasp import distribute_wrench, grasp_accelerations, internal_basis
from ..orientation import A_delta, A_delta_dot, matrix_to_zxz, rotation_error
from ..payload import object_wrench
from ..state import SystemState, compute_state
from ..system import System
from ..trajectory import Trajectory, TrajectorySample
from .base import Command, Desired, Measurement, wrench_array
from .force_servo import InternalWrenchServo
from .gains import DynamicGains

__all__ = ["DynamicHybridController", "ORIENTATIONS"]

ORIENTATIONS = ("so3", "euler")
_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class DynamicHybridController:
    """Dynamic hybrid controller of the report, section 3.

    Args:
        system: The system (index maps, frames).
        trajectory: Desired object, platform and internal-wrench trajectory.
        gains: :class:`DynamicGains`.
        model: The controller's Pinocchio model (default: the exact plant model); see
            :func:`mobicoop.model_errors.perturbed_model`.
        orientation: "so3" (default) or "euler".
    """

    name = "dynamic"

    def __init__(self, system: System, trajectory: Trajectory, gains: DynamicGains | None = None,
                 model: pin.Model | None = None, orientation: str = "so3"):
        if orientation not in ORIENTATIONS:
            raise ConfigurationError(
                f"unknown orientation servo {orientation!r}; valid choices: {list(ORIENTATIONS)}"
            )
        self.system = system
        self.trajectory = trajectory
        self.gains = gains or DynamicGains()
        self.model = model or system.model
        self.data = self.model.createData()
        self.orientation = orientation
        inert = self.model.inertias[system.object_joint_id]
        self.m_b = float(inert.mass)
        self.I_b = np.array(inert.inertia)
        self.gravity = np.array(self.model.gravity.linear)
        self.force_servo = InternalWrenchServo(system.n_arms, self.gains.integral)
        # constants of the compiled cycle
        self._tables = kernels.grasp_tables(system, self.model)
        self._grasp_ids = tuple(system.arm_grasp_ids)
        self._s_body = np.ascontiguousarray(system.grasp_offsets_body)
        self._N = np.ascontiguousarray(internal_basis(system.n_arms))
        self._drift = np.empty((system.n_arms, 6))
        g = self.gains
        self._gain_vec = np.array([g.Kp1, g.Kv1, g.Kp2, g.Kv2, g.integral])
        self.reset(system, 1e-3)

    _resolution = 0  # kernels.dynamic_cycle: 0 per-arm decomposition, 1 pseudo-inverse

    def reset(self, system, period_s: float) -> None:
        self.force_servo.reset(period_s)
        self._desired = self.trajectory.sampler(period_s)
        self._packed = self.trajectory.packed_sampler(period_s)
        self._delta_prev = None

    # -- pieces, public so that tests can check them against brute force
    def platform_acceleration(self, st: SystemState, d: TrajectorySample) -> np.ndarray:
        """u1 (eq. 19) in world rates, returned as the derivative of the body twist."""
        g = self.gains
        e = d.platform_pose - st.platform_pose
        e[2] = plat.wrap_angle(e[2])
        u1 = d.platform_acceleration + g.Kv1 * (d.platform_rates - st.platform_rates) + g.Kp1 * e
        return plat.body_acceleration(st.platform_pose[2], st.v[self.system.v_platform], u1)

    def object_acceleration(self, st: SystemState, d: TrajectorySample) -> np.ndarray:
        """a_b,des (eqs. 15, 20), world axes at the COM [m/s^2, rad/s^2]."""
        g = self.gains
        p = st.object_pose.translation
        R = st.object_pose.rotation
        vel = st.object_velocity
        lin = (d.object_acceleration[:3] + g.Kv2 * (d.object_velocity[:3] - vel[:3])
               + g.Kp2 * (d.object_position - p))
        if self.orientation == "so3":
            ang = (d.object_acceleration[3:] + g.Kv2 * (d.object_velocity[3:] - vel[3:])
                   + g.Kp2 * rotation_error(d.object_rotation, R))
        else:
            delta = matrix_to_zxz(R, near=self._delta_prev)
            self._delta_prev = delta
            delta_d = matrix_to_zxz(d.object_rotation, near=delta)
            A = A_delta(delta)
            A_d = A_delta(delta_d)
            ddot = np.linalg.solve(A, vel[3:])
            ddot_d = np.linalg.solve(A_d, d.object_velocity[3:])
            dddot_d = np.linalg.solve(
                A_d, d.object_acceleration[3:] - A_delta_dot(delta_d, ddot_d) @ ddot_d)
            u2 = dddot_d + g.Kv2 * (ddot_d - ddot) + g.Kp2 * (delta_d - delta)  # eq. (20)
            ang = A @ u2 + A_delta_dot(delta, ddot) @ ddot  # eq. (15)
        return np.concatenate([lin, ang])

    def joint_accelerations(self, st: SystemState, vdot_b: np.ndarray, a_h: np.ndarray):
        """theta_ddot_des (6L+3) by the per-arm decomposition, eq. (17)."""
        L = self.system.n_arms
        th = np.empty(3 + 6 * L)
        th[:3] = vdot_b
        for i in range(L):
            rhs = a_h[6 * i:6 * i + 6] - st.J_ib(i) @ vdot_b - st.drift[6 * i:6 * i + 6]
            th[3 + 6 * i:9 + 6 * i] = np.linalg.solve(st.J_i(i), rhs)
        return th

    def force_torque(self, st: SystemState, a_b: np.ndarray, u3: np.ndarray) -> np.ndarray:
        """tau_f = J^T W_bar^-1 {W_E^+ (M_b a_b + q) + N u3}, eq. (26)."""
        R = st.object_pose.rotation
        f_b = object_wrench(self.m_b, self.I_b, R, st.object_velocity[3:], self.gravity, a_b)
        f_h = distribute_wrench(f_b, u3, st.s)
        return st.J.T @ f_h

    def compute(self, meas: Measurement) -> Command:
        """Torques for the coming interval (compiled cycle; see the module docstring)."""
        if self.orientation != "so3":
            return self.compute_reference(meas)
        model, data, tb = self.model, self.data, self._tables
        q, v = meas.q, meas.v
        pin.computeAllTerms(model, data, q, v)
        H = kernels.parent_placements(data, tb, q)
        drift = self._drift
        for i, f in enumerate(self._grasp_ids):
            drift[i] = pin.getFrameClassicalAcceleration(model, data, f, _LWA).vector
        obj, R, pl, w = self._packed(meas.t)
        sv = self.force_servo
        tau, f_int = kernels.dynamic_cycle(
            q, v, data.M, data.nle, data.J, tb.mask, H, tb.Rl, tb.pl, drift, tb.idx,
            wrench_array(meas.f_h, self.system.n_arms), self._s_body, sv.Npinv, self._N,
            self.m_b, self.I_b, self.gravity,
            self._gain_vec, obj, R, pl, w, sv.integral, sv.first, sv.period,
            self._resolution)
        sv.first = False
        return Command(tau, Desired(obj[:3], R, pl[:3], w), f_int)

    def compute_reference(self, meas: Measurement) -> Command:
        """The same cycle composed of the NumPy pieces (eqs. 16-28 one by one)."""
        st = compute_state(self.system, self.model, self.data, meas.q, meas.v)
        d = self._desired(meas.t)
        vdot_b = self.platform_acceleration(st, d)
        a_b = self.object_acceleration(st, d)
        a_h = grasp_accelerations(a_b, st.object_velocity[3:], st.s)  # eq. (16)
        th = self.joint_accelerations(st, vdot_b, a_h)
        tau_m = st.M @ th + st.h  # eq. (18)
        u3, f_int = self.force_servo.update(meas.f_h, st.s, d.internal_wrench)  # eq. (27)
        tau = tau_m + self.force_torque(st, a_b, u3)  # eq. (28)
        return Command(tau, Desired(d.object_position, d.object_rotation, d.platform_pose,
                                    d.internal_wrench), f_int)
