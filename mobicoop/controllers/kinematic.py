"""The report's kinematic hybrid controller with augmented Jacobian (eqs. 29-36).

tau = J_aug^T f_aug + tau_g (eqs. 29, 30) with J_aug = [J; J_conf] (eq. 36) and
f_aug = [f_h; f_p]:

* f_h = the load distribution (for the report's equal split W_bar^-1 [W_E^+ (f_m + f_g)
  + N u], eq. 31) of f_m + f_g: f_m = K1 dv_b + K2 dx_b (eq. 32, :func:`object_force`) the
  Cartesian PD force on the object (position error and SO(3) orientation error log(R_des
  R^T), world axes), f_g = [-m_b g; 0] the object's weight compensation, and
  u = f_int,des + K_i int (f_int,des - f_int) dt (eq. 33) from the F/T sensors.
* f_p = K3 (theta_des^(b) - theta^(b)) + K4 (theta_dot_des^(b) - theta_dot^(b)) (eq. 34,
  :func:`platform_force`) in world coordinates (x, y, phi).
* J_conf = d theta^(b) / d v (eqs. 35, 36): with Pinocchio's body-twist velocity this is
  [T(phi) 0], T the planar rotation (docs/errata.md, item 9), so J_conf^T f_p = [T^T f_p; 0].
* tau_g: gravity compensation of platform + arms, the only model information used
  (besides the object weight in f_g).
* Redundant arms (n_i > 6): a damped null-space posture torque (:func:`null_space_torque`),
  tau0 = K_n (q_nom - q) - D_n q_dot projected with I - J_i^T (J_i J_i^T + lambda^2 I)^-1 J_i
  (lambda = 0.01), so that it produces (almost) no force at the grasp.

Gains (:mod:`mobicoop.controllers.gains`, docs/gains.md): stiffness matched to the dynamic
controller through apparent inertias computed once at the initial configuration.
``gain_mode="fixed"`` (default) keeps those world-axes matrices;
``"current"`` rotates them with the object (K = B K_0 B^T, B = diag(R R_0^T, R R_0^T)),
so the gains follow the object's apparent inertia as it turns.

:func:`kinematic_cycle` is the whole cycle fused, composed of the functions above;
:class:`KinematicHybridController` exposes each as a documented step.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..kernels.chains import robot_kinematics
from ..kernels.grasp import grasp_map_i
from ..kernels.lie import log3
from ..kernels.linalg import jit, mm, mtv, mv
from ..kernels.payload import object_inertia_matrix
from ..kernels.platform import pose_error
from ..kernels.platform import rates_jacobian as _rates_jacobian
from ..model.state import SystemState, compute_state
from ..model.system import System
from ..model.trajectory import Trajectory, TrajectorySample
from .base import check_choice
from .cycle import KinematicCycleModel
from .distribution import LoadDistribution
from .force_servo import force_part
from .gains import KinematicGains
from .hybrid import HybridController

__all__ = [
    "KinematicHybridController",
    "apparent_inertias",
    "GAIN_MODES",
    "object_force",
    "platform_force",
    "null_space_torque",
    "null_space_projection",
    "kinematic_motion",
    "kinematic_cycle",
]

GAIN_MODES = ("fixed", "current")
_NULL_DAMPING = 0.01


def apparent_inertias(system: System, model: pin.Model, q: np.ndarray):
    """(Lambda_object 6x6, Lambda_platform 3x3) at q.

    Lambda_object = M_b + sum_i W_i J_i^-T M_i J_i^-1 W_i^T: the closed chain's inertia
    seen at the object COM (world axes) with the platform held (for a redundant arm,
    J_i^-T M_i J_i^-1 is its operational-space inertia (J_i M_i^-1 J_i^T)^-1).
    Lambda_platform: the inertia of the whole system moving rigidly with the platform, in
    its body-twist coordinates.
    """
    data = model.createData()
    st = compute_state(system, model, data, q, np.zeros(model.nv))
    assert st.M is not None, "compute_state(dynamics=True) computes M"
    R = st.object_pose.rotation
    inert = model.inertias[system.object_joint_id]
    Mb = object_inertia_matrix(inert.mass, np.array(inert.inertia), R)
    Lam = Mb.copy()
    for i in range(system.n_arms):
        sl = st.arm_v[i]
        Mi = st.M[sl, sl]
        Ji = st.J_i(i)
        Wt = grasp_map_i(st.s[i]).T
        Lam_i = np.linalg.inv(Ji @ np.linalg.solve(Mi, Ji.T))  # (J M^-1 J^T)^-1
        Lam += Wt.T @ Lam_i @ Wt
    # platform: robot block plus the object carried rigidly (object twist = A v_b)
    Lp = st.M[:3, :3].copy()
    p_obj = st.object_pose.translation
    P = np.array([q[system.q_platform][0], q[system.q_platform][1], 0.0])
    phi = st.platform_pose[2]
    A = np.zeros((6, 3))
    A[:2, :2] = _rates_jacobian(phi)[:2, :2]
    A[:3, 2] += np.cross([0.0, 0.0, 1.0], p_obj - P)
    A[5, 2] = 1.0
    Lp += A.T @ Mb @ A
    return Lam, Lp


# ----------------------------------------------------------------------------- formulas
@jit
def rotated_gain(K0, R_rel):
    """B K0 B^T with B = diag(R_rel, R_rel) (6x6 gains turned with the object)."""
    B = np.zeros((6, 6))
    B[:3, :3] = R_rel
    B[3:, 3:] = R_rel
    return mm(mm(B, K0), B.T)


@jit
def object_force(p, R, vel, p_des, R_des, vel_des, K1, K2):
    """f_m = K1 dv_b + K2 dx_b (eq. 32), world axes at the COM [N, N m]; dx_b's angular
    part is log(R_des R^T)."""
    dx = np.empty(6)
    dx[:3] = p_des - p
    dx[3:] = log3(mm(R_des, R.T))
    return mv(K1, vel_des - vel) + mv(K2, dx)


@jit
def platform_force(pose, rates, pose_des, rates_des, K3, K4):
    """f_p = K3 (theta_des^(b) - theta^(b)) + K4 (rates_des - rates) (eq. 34), world
    coordinates (x, y, phi) [N, N, N m]."""
    return mv(K3, pose_error(pose_des, pose)) + mv(K4, rates_des - rates)


@jit
def null_space_projection(tau0, Jf, arm_v0, arm_nv, lam):
    """(I - J_i^T (J_i J_i^T + lam^2 I)^-1 J_i) tau0_i on each redundant arm's block
    (n_i > 6), zero elsewhere [N m]: the damped projector that keeps a posture torque
    (almost) off the grasp. Jf (L, 6, nv_robot) the grasp Jacobians, world axes at the
    grasp points."""
    tau = np.zeros(tau0.shape[0])
    for i in range(arm_v0.shape[0]):
        a0, n = arm_v0[i], arm_nv[i]
        if n <= 6:
            continue
        t0 = np.ascontiguousarray(tau0[a0 : a0 + n])
        Ji = np.ascontiguousarray(Jf[i][:, a0 : a0 + n])
        S = Ji @ Ji.T
        for r in range(6):
            S[r, r] += lam * lam
        y = np.linalg.solve(S, mv(Ji, t0))
        tau[a0 : a0 + n] = t0 - mtv(Ji, y)
    return tau


@jit
def null_space_torque(q, v_robot, Jf, arm_v0, arm_nv, iq, q_nom, K_n, D_n, lam):
    """Damped null-space posture torque of redundant arms (n_i > 6), zero elsewhere:
    the posture torque K_n (q_nom - q) - D_n q_dot through :func:`null_space_projection`
    [N m]."""
    tau0 = np.zeros(v_robot.shape[0])
    for i in range(arm_v0.shape[0]):
        a0, n = arm_v0[i], arm_nv[i]
        if n <= 6:
            continue
        for k in range(a0, a0 + n):
            j = iq[k]
            tau0[k] = K_n[k] * (q_nom[j] - q[j]) - D_n[k] * v_robot[k]
    return null_space_projection(tau0, Jf, arm_v0, arm_nv, lam)


@jit
def kinematic_motion(tables, model, kin, d, meas):
    """Everything of the cycle but the force servo and the distribution: (tau_o =
    tau_g + J_conf^T f_p + null-space torque (eqs. 30, 34, 36), f_m + f_g (eq. 32), s, Jf).

    Args:
        tables: :class:`~mobicoop.kernels.chains.CompiledTables` of the system.
        model: :class:`~mobicoop.controllers.cycle.KinematicCycleModel`.
        kin: (tau_g, Jw, H): the model's generalised gravity (nv,), ``data.J`` (6, nv,
            WORLD) and the (L, 4, 4) world placements of the grasp frames' parent joints.
        d, meas: as :func:`mobicoop.controllers.dynamic.dynamic_motion`.
    """
    tau_g, Jw, H = kin
    q, v = meas[0], meas[1]
    tb = tables
    ivp, nr = tb.iv_platform, tb.nv_robot
    vr = v[ivp : ivp + nr]
    Jf, R, p, s, vel, pose, rates = robot_kinematics(q, v, Jw, H, tb)
    K1, K2 = model.K1, model.K2
    if model.rotate:
        R_rel = mm(R, model.R0.T)
        K1 = rotated_gain(K1, R_rel)
        K2 = rotated_gain(K2, R_rel)
    f_m = object_force(p, R, vel, d.object_position, d.object_rotation, d.object_velocity, K1, K2)  # eq. 32
    f_p = platform_force(pose, rates, d.platform_pose, d.platform_rates, model.K3, model.K4)  # eq. 34
    tau = tau_g[ivp : ivp + nr].copy()
    tau[:3] += mtv(_rates_jacobian(pose[2]), f_p)  # J_conf^T f_p, eq. 36
    tau += null_space_torque(q, vr, Jf, tb.arm_v0, tb.arm_nv, model.iq, model.q_nom, model.K_n, model.D_n,
                             _NULL_DAMPING)  # fmt: skip
    return tau, f_m + model.f_g, s, Jf


@jit
def kinematic_cycle(tables, model, data, kin, d, meas):
    """One whole cycle (eqs. 29-36): :func:`kinematic_motion`, the measured internal
    wrench and the integral servo (eq. 33, ``data.integral`` advanced in place), the
    distribution (eq. 31) and tau = tau_o + J^T f_h (eq. 29). Returns (tau (nv_robot,),
    measured internal wrench)."""
    tau, f_b, s, Jf = kinematic_motion(tables, model, kin, d, meas)
    return force_part(tables, model, data, tau, f_b, s, Jf, d.internal_wrench, meas[2])


# ----------------------------------------------------------------------------- controller
class KinematicHybridController(HybridController):
    """Kinematic hybrid controller of the report, section 4.

    Args:
        system: The system. trajectory: Desired motion.
        gains: :class:`KinematicGains`.
        model: The controller's model; only its gravity terms (and the object mass) are
            used, plus the apparent inertias for the gains at the initial configuration.
        load_distribution, torque_limits, internal_wrench_servo: as
            :class:`~mobicoop.controllers.hybrid.HybridController`.
        gain_mode: "fixed" (world-axes gains from the start pose) or "current" (turned
            with the object).
        platform_servo, object_servo, null_space_task: motion stages
            (:mod:`mobicoop.controllers.stages`: f_p (3,), f_m (6,), tau_0 (nv_robot,));
            None: the report's.

    Documented steps: :meth:`desired`, :meth:`object_force`, :meth:`platform_force`,
    :meth:`measured_internal_wrench`, :meth:`force_servo_step`, :meth:`load_distribution`.
    """

    name = "kinematic"
    STEPS = (
        "desired",
        "object_force",
        "platform_force",
        "measured_internal_wrench",
        "force_servo_step",
        "load_distribution",
    )

    def __init__(
        self,
        system: System,
        trajectory: Trajectory,
        gains: KinematicGains | None = None,
        model: pin.Model | None = None,
        load_distribution: str | LoadDistribution = "equal",
        torque_limits: np.ndarray | None = None,
        gain_mode: str = "fixed",
        *,
        internal_wrench_servo=None,
        platform_servo=None,
        object_servo=None,
        null_space_task=None,
    ):
        check_choice("kinematic gain mode", gain_mode, GAIN_MODES)
        self.gain_mode = gain_mode
        super().__init__(
            system,
            trajectory,
            gains or KinematicGains(),
            model,
            load_distribution,
            torque_limits,
            internal_wrench_servo=internal_wrench_servo,
            platform_servo=platform_servo,
            object_servo=object_servo,
            null_space_task=null_space_task,
        )
        g = self.gains
        Lam, Lp = apparent_inertias(system, self.model, system.q0)
        self.K2 = Lam * g.object_omega**2
        self.K1 = Lam * 2 * g.object_zeta * g.object_omega
        lp = np.diag(np.diag(Lp))
        self.K3 = lp * g.platform_omega**2
        self.K4 = lp * 2 * g.platform_zeta * g.platform_omega
        self.f_g = np.concatenate([-self.m_b * self.gravity, np.zeros(3)])
        st0 = compute_state(system, self.model, self.model.createData(), system.q0, np.zeros(self.model.nv))
        assert st0.M is not None, "compute_state(dynamics=True) computes M"
        self.R0 = np.ascontiguousarray(st0.object_pose.rotation)
        m_diag = np.diag(st0.M).copy()
        self.K_n = m_diag * g.null_omega**2
        self.D_n = m_diag * 2 * g.null_zeta * g.null_omega

    def info(self) -> dict:
        """:meth:`HybridController.info` plus ``gain_mode``."""
        return {**super().info(), "gain_mode": self.gain_mode}

    def gains_at(self, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(K1, K2) used at object orientation R (gain mode, module docstring)."""
        if self.gain_mode == "fixed":
            return self.K1, self.K2
        R_rel = np.ascontiguousarray(R @ self.R0.T)
        return rotated_gain(self.K1, R_rel), rotated_gain(self.K2, R_rel)

    # -- documented steps
    def object_force(self, st: SystemState, d: TrajectorySample) -> np.ndarray:
        """f_m (eq. 32), world axes at the COM [N, N m]: the ``object_servo`` stage's, or
        the report's."""
        if self.stages["object_servo"] is not None:
            return self._call_stage("object_servo", st, d, 6)
        K1, K2 = self.gains_at(st.object_pose.rotation)
        return object_force(
            st.object_pose.translation,
            st.object_pose.rotation,
            st.object_velocity,
            d.object_position,
            d.object_rotation,
            d.object_velocity,
            K1,
            K2,
        )

    def platform_force(self, st: SystemState, d: TrajectorySample) -> np.ndarray:
        """f_p (eq. 34), world coordinates (x, y, phi) [N, N, N m]: the
        ``platform_servo`` stage's, or the report's."""
        if self.stages["platform_servo"] is not None:
            return self._call_stage("platform_servo", st, d, 3)
        return platform_force(
            st.platform_pose, st.platform_rates, d.platform_pose, d.platform_rates, self.K3, self.K4
        )

    # -- the cycle
    def _compute_steps(self, t, q, v, f_h):
        sysm = self.system
        st = compute_state(sysm, self.model, self.data, q, v, dynamics=False)
        tau_g = pin.computeGeneralizedGravity(self.model, self.data, q)[sysm.v_robot]
        d = self.desired(t)
        f_m = self.object_force(st, d)  # eq. (32)
        f_int = self.measured_internal_wrench(st.s, f_h)
        u = self.force_servo_step(f_int, np.asarray(d.internal_wrench, float))  # eq. (33)
        f_p = self.platform_force(st, d)  # eq. (34)
        tau_o = tau_g.copy()
        tau_o[:3] += mtv(_rates_jacobian(st.platform_pose[2]), f_p)  # J_conf^T f_p, eq. (36)
        L, nr = sysm.n_arms, sysm.nv_robot
        iq, q_nom, _, _ = self._null
        vr = np.ascontiguousarray(v[sysm.v_robot])
        Jf = np.ascontiguousarray(st.J.reshape(L, 6, nr))
        tb = self.tables
        if self.stages["null_space_task"] is None:
            tau_o += null_space_torque(q, vr, Jf, tb.arm_v0, tb.arm_nv, iq, q_nom, self.K_n, self.D_n,
                                       _NULL_DAMPING)  # fmt: skip
        else:
            tau0 = self._call_stage("null_space_task", st, d, nr)
            tau_o += null_space_projection(tau0, Jf, tb.arm_v0, tb.arm_nv, _NULL_DAMPING)
        f_hd = self.load_distribution(st.s, f_m + self.f_g, u, st.J, tau_o)  # eq. (31)
        return self._force_torque(tau_o, f_hd, u, st.J, st.s), f_int, d  # eqs. (29), (30)

    def _model_of(self, g, force: tuple) -> KinematicCycleModel:
        iq, q_nom, _, _ = self._null
        return KinematicCycleModel(self.K1, self.K2, self.K3, self.K4, self.R0,
                                   self.gain_mode == "current", self.f_g, iq, q_nom, self.K_n,
                                   self.D_n, *force)  # fmt: skip

    def _compute_fused(self, t, q, v, f_h):
        model, data = self.model, self.data
        tau_g = pin.computeGeneralizedGravity(model, data, q)
        pin.computeJointJacobians(model, data, q)
        H = self._placements(q)
        d = self.desired(t)
        kin, meas = (tau_g, data.J, H), (q, v, f_h)
        if self._python_force:  # everything compiled but the force part (QP, own G#)
            tau_o, f_b, s, Jf = kinematic_motion(self._ctables, self._cycle_model(), kin, d, meas)
            return (*self._force_part(tau_o, f_b, s, Jf, f_h, d), d)
        tau, f_int = kinematic_cycle(self._ctables, self._cycle_model(), self._cycle_data(), kin, d, meas)
        return tau, f_int, d


KinematicHybridController._fused_base = KinematicHybridController
