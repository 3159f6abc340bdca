"""The report's kinematic hybrid controller with augmented Jacobian (eqs. 29-36).

tau = J_aug^T f_aug + tau_g (eqs. 29, 30) with J_aug = [J; J_conf] (eq. 36) and
f_aug = [f_h; f_p]:

* f_h = W_bar^-1 [W_E^+ (f_m + f_g) + N u] (eq. 31), f_m = K1 dv_b + K2 dx_b (eq. 32) the
  Cartesian PD force on the object (position error and SO(3) orientation error log(R_des
  R^T), world axes), f_g = [-m_b g; 0] the object's weight compensation, and
  u = f_int,des + K_i int (f_int,des - f_int) dt (eq. 33) from the F/T sensors.
* f_p = K3 (theta_des^(b) - theta^(b)) + K4 (theta_dot_des^(b) - theta_dot^(b)) (eq. 34) in
  world coordinates (x, y, phi).
* J_conf = d theta^(b) / d v (eqs. 35, 36): with Pinocchio's body-twist velocity this is
  [T(phi) 0], T the planar rotation (NOTES erratum 8), so J_conf^T f_p = [T^T f_p; 0].
* tau_g: gravity compensation of platform + arms, the only model information used
  (besides the object weight in f_g).

:meth:`KinematicHybridController.compute` runs the cycle compiled
(:func:`mobicoop.kernels.kinematic_cycle`); :meth:`~KinematicHybridController.compute_reference`
is the same cycle in NumPy (tests check both agree).

Gains: see :mod:`mobicoop.controllers.gains` (stiffness matched to the dynamic
controller through apparent inertias computed once at the initial configuration).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .. import kernels
from .. import platform as plat
from ..grasp import distribute_wrench, grasp_map_i, internal_basis
from ..orientation import rotation_error
from ..payload import object_inertia_matrix
from ..state import compute_state
from ..system import System
from ..trajectory import Trajectory
from .base import Command, Desired, Measurement, wrench_array
from .force_servo import InternalWrenchServo
from .gains import KinematicGains

__all__ = ["KinematicHybridController", "apparent_inertias"]


def apparent_inertias(system: System, model: pin.Model, q: np.ndarray):
    """(Lambda_object 6x6, Lambda_platform 3x3) at q.

    Lambda_object = M_b + sum_i W_i J_i^-T M_i J_i^-1 W_i^T: the closed chain's inertia
    seen at the object COM (world axes) with the platform held. Lambda_platform: the
    inertia of the whole system moving rigidly with the platform, in its body-twist
    coordinates.
    """
    data = model.createData()
    st = compute_state(system, model, data, q, np.zeros(model.nv))
    R = st.object_pose.rotation
    inert = model.inertias[system.object_joint_id]
    Mb = object_inertia_matrix(inert.mass, inert.inertia, R)
    Lam = Mb.copy()
    for i in range(system.n_arms):
        sl = slice(3 + 6 * i, 9 + 6 * i)
        Mi = st.M[sl, sl]
        X = np.linalg.solve(st.J_i(i), grasp_map_i(st.s[i]).T)  # J_i^-1 W_i^T
        Lam += X.T @ Mi @ X
    # platform: robot block plus the object carried rigidly (object twist = A v_b)
    Lp = st.M[:3, :3].copy()
    p_obj = st.object_pose.translation
    P = np.array([q[system.q_platform][0], q[system.q_platform][1], 0.0])
    phi = st.platform_pose[2]
    A = np.zeros((6, 3))
    A[:2, :2] = plat.rates_jacobian(phi)[:2, :2]
    A[:3, 2] += np.cross([0.0, 0.0, 1.0], p_obj - P)
    A[5, 2] = 1.0
    Lp += A.T @ Mb @ A
    return Lam, Lp


class KinematicHybridController:
    """Kinematic hybrid controller of the report, section 4.

    Args:
        system: The system. trajectory: Desired motion.
        gains: :class:`KinematicGains`.
        model: The controller's model; only its gravity terms (and the object mass) are
            used, plus the apparent inertias for the gains at the initial configuration.
    """

    name = "kinematic"

    def __init__(self, system: System, trajectory: Trajectory,
                 gains: KinematicGains | None = None, model: pin.Model | None = None):
        self.system = system
        self.trajectory = trajectory
        self.gains = gains or KinematicGains()
        self.model = model or system.model
        self.data = self.model.createData()
        g = self.gains
        Lam, Lp = apparent_inertias(system, self.model, system.q0)
        self.K2 = Lam * g.object_omega**2
        self.K1 = Lam * 2 * g.object_zeta * g.object_omega
        lp = np.diag(Lp)
        self.K3 = np.diag([lp[0], lp[1], lp[2]]) * g.platform_omega**2
        self.K4 = np.diag([lp[0], lp[1], lp[2]]) * 2 * g.platform_zeta * g.platform_omega
        inert = self.model.inertias[system.object_joint_id]
        self.f_g = np.concatenate([-inert.mass * np.array(self.model.gravity.linear), np.zeros(3)])
        self.force_servo = InternalWrenchServo(system.n_arms, g.integral)
        self._tables = kernels.grasp_tables(system, self.model)
        self._s_body = np.ascontiguousarray(system.grasp_offsets_body)
        self._N = np.ascontiguousarray(internal_basis(system.n_arms))
        self.reset(system, 1e-3)

    def reset(self, system, period_s: float) -> None:
        self.force_servo.reset(period_s)
        self._desired = self.trajectory.sampler(period_s)
        self._packed = self.trajectory.packed_sampler(period_s)

    def compute(self, meas: Measurement) -> Command:
        """Torques for the coming interval (compiled cycle)."""
        model, data, tb = self.model, self.data, self._tables
        q = meas.q
        tau_g = pin.computeGeneralizedGravity(model, data, q)
        pin.computeJointJacobians(model, data, q)
        H = kernels.parent_placements(data, tb, q)
        obj, R, pl, w = self._packed(meas.t)
        sv = self.force_servo
        tau, f_int = kernels.kinematic_cycle(
            q, meas.v, tau_g, data.J, tb.mask, H, tb.Rl, tb.pl, tb.idx,
            wrench_array(meas.f_h, self.system.n_arms),
            self._s_body, sv.Npinv, self._N, self.K1, self.K2, self.K3, self.K4, self.f_g,
            obj, R, pl, w, sv.integral, sv.first, sv.period, sv.gain)
        sv.first = False
        return Command(tau, Desired(obj[:3], R, pl[:3], w), f_int)

    def compute_reference(self, meas: Measurement) -> Command:
        """The same cycle composed of the NumPy pieces (eqs. 29-36 one by one)."""
        sysm = self.system
        st = compute_state(sysm, self.model, self.data, meas.q, meas.v, dynamics=False)
        tau_g = pin.computeGeneralizedGravity(self.model, self.data, meas.q)[sysm.v_robot]
        d = self._desired(meas.t)
        R = st.object_pose.rotation
        dx = np.concatenate([d.object_position - st.object_pose.translation,
                             rotation_error(d.object_rotation, R)])
        dv = d.object_velocity - st.object_velocity
        f_m = self.K1 @ dv + self.K2 @ dx  # eq. (32)
        u, f_int = self.force_servo.update(meas.f_h, st.s, d.internal_wrench)  # eq. (33)
        f_h = distribute_wrench(f_m + self.f_g, u, st.s)  # eq. (31)
        ep = d.platform_pose - st.platform_pose
        ep[2] = plat.wrap_angle(ep[2])
        f_p = self.K3 @ ep + self.K4 @ (d.platform_rates - st.platform_rates)  # eq. (34)
        tau = st.J.T @ f_h + tau_g  # eqs. (29), (30): J^T f_h part
        tau[:3] += plat.rates_jacobian(st.platform_pose[2]).T @ f_p  # J_conf^T f_p, eq. (36)
        return Command(tau, Desired(d.object_position, d.object_rotation, d.platform_pose,
                                    d.internal_wrench), f_int)
