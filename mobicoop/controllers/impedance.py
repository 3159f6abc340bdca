"""Impedance control of the cooperating arms: an object-level (external) impedance and an
internal impedance between each gripper and the object, after F. Caccavale, P.
Chiacchio, A. Marino and L. Villani, "Six-DOF impedance control of dual-arm cooperative
manipulators", IEEE/ASME Trans. Mechatronics 13(5), 2008.

Their scheme, as used here: (1) an external impedance gives a compliant object reference
x_c from the desired motion x_d and the environment wrench h_E on the object,
M_E (a_c - a_d) + D_E (v_c - v_d) + K_E (x_c - x_d) = h_E - h_E,d; (2) each gripper's
reference is the grasp frame of x_c, made compliant by an internal impedance driven by
that gripper's internal wrench; (3) an inverse-dynamics motion loop tracks the
grippers' references. The paper's equations were not available to us: the following
laws are derived for this package, in its notation and frames, and state what is ours.

* External impedance (derived). No environment wrench is modelled in this build, so
  h_E = h_E,d = 0 and x_c = x_d: the object-level impedance is the desired motion itself
  (its M_E, D_E, K_E enter only through an environment wrench, which this controller
  therefore does not take yet).
* Grippers' references: frame ``arm{i}_grasp`` at the grasp frame of the desired object
  pose, p_i,d = p_d + R_d s_i, R_i,d = R_d R_og,i (R_og,i: ``object_grasp{i}`` in the
  object), twist and classical acceleration by the rigid-body map of eq. (16)
  (:func:`mobicoop.grasp.grasp_accelerations`).
* Internal impedance (derived), per gripper, world axes at its grasp point:
  a_i = a_i,d + D_I/M_I (v_i,d - v_i) + K_I/M_I (x_i,d - x_i) - M_I^-1 (f_int,i - f_int,i,des),
  with x_i,d - x_i = [p_i,d - p_i; log3(R_i,d R_i^T)] from the gripper's OWN encoders
  (each gripper servoed, not the object through grasp 1), K_I/M_I = Kp2 and D_I/M_I = Kv2
  (the dynamic controller's object gains), f_int,i the internal part of the measured
  grasp wrench (the load distribution's internal wrench mapped back to grasp i:
  ``split(0, f_int - f_int,des)``), and the desired inertia M_I = Lambda_i / k_f, Lambda_i
  = (J_i M_i^-1 J_i^T)^-1 arm i's apparent inertia at its grasp (controller model). On
  rigid grasps the correction then closes a sampled loop whose gain on the internal
  wrench is k_f (an inconsistent acceleration da between the grippers meets the chain's
  relative inertia, (Lambda_1^-1 + Lambda_2^-1)^-1, and both grippers yield): stable
  for k_f < 1, default 0.5.
* Motion loop: theta_ddot_des by the per-arm decomposition (eq. 17,
  :func:`mobicoop.controllers.dynamic.decomposed_accelerations`), the platform by eq. (19),
  tau = M theta_ddot_des + h + J^T f_ff with the feed-forward grasp wrenches
  f_ff = split(f_b(a_d), f_int,des) (eq. 2 at the reference acceleration and the run's
  load distribution). No integral action.

Same plant, limits, sensors, load distributions and metrics as the report's controllers.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..distribution import split as dist_split
from ..exceptions import ConfigurationError
from ..grasp import grasp_accelerations
from ..payload import object_wrench
from ..state import compute_state
from ..system import System
from ..trajectory import Trajectory
from .dynamic import DynamicHybridController, decomposed_accelerations
from .gains import DynamicGains

__all__ = ["ImpedanceController"]


class ImpedanceController(DynamicHybridController):
    """Object-level plus internal impedance (module docstring).

    Args:
        system, trajectory, gains, model, load_distribution, torque_limits: as
            :class:`~mobicoop.controllers.dynamic.DynamicHybridController` (the gains'
            object servo is the internal impedance's K_I/M_I, D_I/M_I; the platform servo
            is eq. 19's; the integral gain is not used).
        force_feedback: k_f in (0, 1): the internal impedance's desired inertia as a
            fraction of each arm's apparent inertia, M_I = Lambda_i / k_f (default 0.5).
    """

    name = "impedance"

    def __init__(
        self,
        system: System,
        trajectory: Trajectory,
        gains: DynamicGains | None = None,
        model: pin.Model | None = None,
        load_distribution: str = "equal",
        torque_limits: np.ndarray | None = None,
        force_feedback: float = 0.5,
    ):
        kf = force_feedback
        if isinstance(kf, bool) or not isinstance(kf, int | float) or not 0.0 <= kf < 1.0:
            raise ConfigurationError(f"force_feedback k_f must be in [0, 1), got {kf!r}")
        self.force_feedback = float(kf)
        super().__init__(system, trajectory, gains, model, "so3", load_distribution, torque_limits)
        self._Rog = [self.model.frames[f].placement.rotation.copy() for f in system.object_grasp_ids]
        self._s_body = np.ascontiguousarray(system.grasp_offsets_body)

    def _fused_ok(self) -> bool:
        return False  # the cycle below, step by step

    def _compute_steps(self, t, q, v, f_h):
        sysm, g = self.system, self.gains
        L, nr = sysm.n_arms, sysm.nv_robot
        st = compute_state(sysm, self.model, self.data, q, v)
        d = self.desired(t)
        vdot_b = self.platform_acceleration(st, d)
        R_d = np.asarray(d.object_rotation, float)
        w_d = np.asarray(d.object_velocity[3:], float)
        s_d = np.ascontiguousarray(self._s_body @ R_d.T)  # desired grasp offsets, world axes
        a_ref = grasp_accelerations(np.asarray(d.object_acceleration, float), w_d, s_d)  # eq. (16)
        f_int_des = np.asarray(d.internal_wrench, float)
        f_int = self.measured_internal_wrench(st.s, f_h)
        # the internal part of the wrench error, per grasp (W_bar^-1 N (f_int - f_int,des))
        f_corr = dist_split(
            self.distribution_code, np.zeros(6), f_int - f_int_des, np.ascontiguousarray(st.s)
        )
        vr = v[sysm.v_robot]
        a_h = np.empty(6 * L)
        for i in range(L):
            rows = slice(6 * i, 6 * i + 6)
            Ji = st.J[rows]
            gp = st.grasp_poses[i]
            p_id = d.object_position + s_d[i]
            R_id = R_d @ self._Rog[i]
            v_id = np.concatenate([d.object_velocity[:3] + np.cross(w_d, s_d[i]), w_d])
            e = np.concatenate([p_id - gp.translation, pin.log3(R_id @ gp.rotation.T)])
            a_i = a_ref[rows] + g.Kv2 * (v_id - Ji @ vr) + g.Kp2 * e
            if self.force_feedback > 0.0:
                av = st.arm_v[i]
                Jarm = Ji[:, av]
                Mi = st.M[av, av]
                Lam_inv = Jarm @ np.linalg.solve(Mi, Jarm.T)
                a_i -= self.force_feedback * (Lam_inv @ f_corr[rows])
            a_h[rows] = a_i
        Jf = np.ascontiguousarray(st.J.reshape(L, 6, nr))
        drift = np.ascontiguousarray(st.drift.reshape(L, 6))
        z = self._null_task(st.q, np.ascontiguousarray(vr))
        tb = self.tables
        th = decomposed_accelerations(
            Jf, drift, vdot_b, a_h, tb.arm_v0, tb.arm_nv, np.ascontiguousarray(st.M), z
        )
        tau_m = st.M @ th + st.h
        f_b = object_wrench(
            self.m_b, self.I_b, R_d, w_d, self.gravity, np.asarray(d.object_acceleration, float)
        )
        u = f_int_des
        f_ff = self.load_distribution(st.s, f_b, u, st.J, tau_m)
        return self._force_torque(tau_m, f_ff, u, st.J, st.s), f_int, d
