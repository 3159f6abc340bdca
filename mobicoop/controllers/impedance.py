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

* External impedance (derived). Along the normal n of an environment contact given in
  the trajectory (:mod:`mobicoop.model.contact`) the reference is x_c = x_d - delta n with
  M_E delta_ddot + D_E delta_dot = F_d - F_E (K_E = 0 along n: the contact force, not a
  position, is the set-point, so the force converges to F_d without a model of the
  surface), F_E = n . (m_b (a_d - g) - sum f_h) the normal environment force estimated
  from the F/T sensors and the controller's object model; the feed-forward object wrench
  then subtracts the desired environment wrench [F_d n; r_c x F_d n] (r_c the contact
  point from the COM). In the other directions, and without a contact, x_c = x_d.
  F_E uses the previous cycle's reference acceleration (the readings answer that
  command) and is low-passed (first order, :data:`FORCE_FILTER_S`). Defaults
  M_E = 10 kg, D_E = 800 N s/m (overdamped against a 1e4-1e5 N/m surface in series
  with the grippers' servo; with M_E below the object's mass the estimate's
  remaining feedback m_b / M_E is not small).
* Grippers' references: frame ``arm{i}_grasp`` at the grasp frame of the desired object
  pose, p_i,d = p_d + R_d s_i, R_i,d = R_d R_og,i (R_og,i: ``object_grasp{i}`` in the
  object), twist and classical acceleration by the rigid-body map of eq. (16)
  (:func:`mobicoop.kernels.grasp.grasp_accelerations`).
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

import math

import numpy as np
import pinocchio as pin

from ..exceptions import ConfigurationError
from ..kernels.grasp import grasp_accelerations
from ..kernels.linalg import cholesky_solve, cross3
from ..kernels.payload import object_wrench
from ..model.state import compute_state
from ..model.system import System
from ..model.trajectory import Trajectory
from .distribution import LoadDistribution
from .dynamic import DynamicHybridController, decomposed_accelerations
from .gains import DynamicGains

__all__ = ["ImpedanceController", "FORCE_FILTER_S"]

#: Time constant of the first-order low-pass on the environment force estimate [s].
FORCE_FILTER_S = 0.02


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
        load_distribution: str | LoadDistribution = "equal",
        torque_limits: np.ndarray | None = None,
        force_feedback: float = 0.5,
        object_impedance: tuple[float, float] = (10.0, 800.0),
    ):
        kf = force_feedback
        if isinstance(kf, bool) or not isinstance(kf, int | float) or not 0.0 <= kf < 1.0:
            raise ConfigurationError(f"force_feedback k_f must be in [0, 1), got {kf!r}")
        self.force_feedback = float(kf)
        try:
            M_E, D_E = (float(x) for x in object_impedance)
        except (TypeError, ValueError):
            raise ConfigurationError(
                f"object_impedance must be (M_E [kg], D_E [N s/m]), got {object_impedance!r}"
            ) from None
        if not (math.isfinite(M_E) and M_E > 0 and math.isfinite(D_E) and D_E >= 0):
            raise ConfigurationError(f"object_impedance needs M_E > 0 and D_E >= 0, got {object_impedance!r}")
        self.object_impedance = (M_E, D_E)
        self.contact = trajectory.contact
        super().__init__(system, trajectory, gains, model, "so3", load_distribution, torque_limits)
        self._Rog = [self.model.frames[f].placement.rotation.copy() for f in system.object_grasp_ids]
        self._s_body = np.ascontiguousarray(system.grasp_offsets_body)

    def reset(self, system, period_s: float) -> None:
        super().reset(system, period_s)
        self._period = float(period_s)
        self._delta = np.zeros(2)  # external impedance state along the contact normal [m, m/s]
        self._dd_prev = 0.0
        self._F_E = 0.0  # filtered environment force estimate [N]

    def _external(self, d, f_h):
        """(shift of the object reference along the contact normal: position [m], velocity,
        acceleration (3,) each, world; the desired environment wrench on the object at its
        COM (6,)) of the external impedance (module docstring)."""
        c = getattr(self, "contact", None)
        if c is None:
            z = np.zeros(3)
            return z, z, z, np.zeros(6)
        n = np.array(c.normal)
        a_d = np.asarray(d.object_acceleration[:3], float)
        # the readings answer the previous command: its reference acceleration, not a_d alone
        # (with a_d the estimate would feed m_b dd back at once: loop gain m_b / M_E)
        F_E = float(n @ (self.m_b * (a_d - self._dd_prev * n - self.gravity) - f_h[:, :3].sum(axis=0)))
        # low-passed (time constant FORCE_FILTER_S): on compliant grasps the readings carry
        # the grasp springs' fast modes, which the impedance must not feed back
        self._F_E += self._period / (self._period + FORCE_FILTER_S) * (F_E - self._F_E)
        M_E, D_E = self.object_impedance
        dd = (c.force - self._F_E - D_E * self._delta[1]) / M_E
        self._delta[1] += self._period * dd
        self._delta[0] += self._period * self._delta[1]
        self._dd_prev = dd
        r_c = np.asarray(d.object_rotation, float) @ np.array(c.object_point)
        f_env = c.force * n
        return (
            -self._delta[0] * n,
            -self._delta[1] * n,
            -dd * n,
            np.concatenate([f_env, cross3(r_c, f_env)]),
        )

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
        dp, dv, da, w_env = self._external(d, f_h)
        acc_c = np.asarray(d.object_acceleration, float).copy()
        acc_c[:3] += da
        a_ref = grasp_accelerations(acc_c, w_d, s_d)  # eq. (16)
        f_int_des = np.asarray(d.internal_wrench, float)
        f_int = self.measured_internal_wrench(st.s, f_h)
        # the internal part of the wrench error, per grasp (W_bar^-1 N (f_int - f_int,des))
        f_corr = self.distribution.split(np.zeros(6), f_int - f_int_des, st.s)
        vr = v[sysm.v_robot]
        a_h = np.empty(6 * L)
        for i in range(L):
            rows = slice(6 * i, 6 * i + 6)
            Ji = st.J[rows]
            gp = st.grasp_poses[i]
            p_id = d.object_position + dp + s_d[i]
            R_id = R_d @ self._Rog[i]
            v_id = np.concatenate([d.object_velocity[:3] + dv + cross3(w_d, s_d[i]), w_d])
            e = np.concatenate([p_id - gp.translation, pin.log3(R_id @ gp.rotation.T)])
            a_i = a_ref[rows] + g.Kv2 * (v_id - Ji @ vr) + g.Kp2 * e
            if self.force_feedback > 0.0:
                assert st.M is not None, "compute_state(dynamics=True) computes M"
                av = st.arm_v[i]
                Jarm = Ji[:, av]
                Mi = st.M[av, av]
                Lam_inv = Jarm @ cholesky_solve(np.ascontiguousarray(Mi), np.ascontiguousarray(Jarm.T))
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
        f_b = object_wrench(self.m_b, self.I_b, R_d, w_d, self.gravity, acc_c) - w_env
        u = f_int_des
        f_ff = self.load_distribution(st.s, f_b, u, st.J, tau_m)
        return self._force_torque(tau_m, f_ff, u, st.J, st.s), f_int, d


ImpedanceController._fused_base = ImpedanceController  # its own methods are the base
