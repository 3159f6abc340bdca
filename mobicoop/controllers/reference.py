r"""The controllers and load distributions as plain NumPy + Pinocchio: the readable form.

Each function below is one equation of the report (Research Report 603, 1995; the
numbers are its equations, ``errata`` items are docs/errata.md), written the way a reader
checks it: Pinocchio for the kinematics and dynamics, NumPy for the rest, no compiled
code and no shared buffers. The package's compiled cycles
(:mod:`mobicoop.controllers.dynamic`, :mod:`~mobicoop.controllers.kinematic`,
:mod:`~mobicoop.controllers.pinv`, :mod:`mobicoop.kernels.distribution`) compute the same thing
faster; tests/test_reference.py checks them against this module case by case (controller
x load distribution x six- and seven-DOF arms), the way Crocoddyl checks each of its C++
models against a Python "derived" twin.

The three controller classes take the constructor arguments of their compiled
counterparts and drive the simulator like them (``reset``, ``compute``, ``info``), so a
user can read, run and modify the whole cycle in one place, and put a changed version
beside the compiled one. Options not written here: the Z-X-Z orientation servo of the
dynamic controller (``orientation="euler"``, a Python step of
:class:`~mobicoop.controllers.DynamicHybridController`) and the torque-aware ``"qp"``
distribution (a QP, :class:`mobicoop.kernels.torque_aware.TorqueAwareSplit`; its reference
split, the non-squeezing one, is here).

Conventions (those of :mod:`mobicoop.kernels.grasp`): wrenches are [force; moment]; ``f_h`` (L, 6)
is applied BY arm i ON the object at its grasp point {e_i}, world axes [N, N m]; ``s``
(L, 3) runs from the object COM {E} to {e_i}, world axes [m]; Jacobians are world axes at
the grasp points (Pinocchio's LOCAL_WORLD_ALIGNED); accelerations are classical (errata
item 7).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..exceptions import ConfigurationError
from ..kernels.distribution import VIRTUAL_INERTIA_RADIUS_M
from .base import Command, Controller, Desired, class_path, controller_name
from .gains import DynamicGains, KinematicGains

__all__ = [
    "ReferenceState",
    "state",
    "skew",
    "grasp_map",
    "grasp_map_bar",
    "internal_basis",
    "REFERENCE_DISTRIBUTIONS",
    "motion_inverse",
    "split",
    "internal",
    "integral_servo",
    "platform_acceleration",
    "object_acceleration",
    "grasp_accelerations",
    "object_wrench",
    "null_space_acceleration",
    "decomposed_accelerations",
    "stacked_accelerations",
    "null_space_torque",
    "ReferenceDynamicController",
    "ReferencePseudoInverseController",
    "ReferenceKinematicController",
]

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
#: the distributions written here (``"qp"`` is a QP: module docstring)
REFERENCE_DISTRIBUTIONS = ("equal", "min-norm", "non-squeezing")
#: damping lambda [-] of the kinematic controller's null-space projector
NULL_DAMPING = 0.01


# ----------------------------------------------------------------------------- state
class ReferenceState(NamedTuple):
    """The report's per-state quantities (robot DOF only, world axes).

    M (nr, nr), h (nr,): eq. (1) of platform + arms. J (6L, nr): eq. (8), at the grasp
    points. drift (6L,): J_dot theta_dot, classical. R, p, vel: the object pose and twist
    [r_dot; omega] at its COM, through grasp 1 (what a robot measures). s (L, 3): grasp
    offsets. pose (x, y, phi), rates (world), vb (body twist) of the platform.
    """

    M: np.ndarray
    h: np.ndarray
    J: np.ndarray
    drift: np.ndarray
    R: np.ndarray
    p: np.ndarray
    vel: np.ndarray
    s: np.ndarray
    pose: np.ndarray
    rates: np.ndarray
    vb: np.ndarray


def state(system, model: pin.Model, q: np.ndarray, v: np.ndarray) -> ReferenceState:
    """:class:`ReferenceState` at (q, v) from Pinocchio (the object's coordinates unread)."""
    data = model.createData()
    vr = system.v_robot
    pin.computeAllTerms(model, data, q, v)
    pin.updateFramePlacements(model, data)
    J = np.vstack([pin.getFrameJacobian(model, data, f, LWA)[:, vr] for f in system.arm_grasp_ids])
    drift = np.concatenate(
        [pin.getFrameClassicalAcceleration(model, data, f, LWA).vector for f in system.arm_grasp_ids]
    )
    # the object through grasp 1: oMb = oM(arm1_grasp) (bM(object_grasp1))^-1
    oMb = data.oMf[system.arm_grasp_ids[0]] * model.frames[system.object_grasp_ids[0]].placement.inverse()
    R = oMb.rotation.copy()
    s = system.grasp_offsets_body @ R.T
    v_g = J[:6] @ v[vr]  # grasp 1's twist: [velocity of the grasp point; omega]
    vel = np.concatenate([v_g[:3] - np.cross(v_g[3:], s[0]), v_g[3:]])
    qp = q[system.q_platform]  # planar joint: (x, y, cos phi, sin phi)
    phi = math.atan2(qp[3], qp[2])
    vb = np.array(v[system.v_platform])  # body twist (vx, vy, wz), errata item 9
    rates = _T(phi) @ vb
    pose = np.array([qp[0], qp[1], phi])
    M, h = data.M[vr, vr].copy(), data.nle[vr].copy()
    return ReferenceState(M, h, J, drift, R, oMb.translation.copy(), vel, s, pose, rates, vb)


def _T(phi: float) -> np.ndarray:
    """World rates (x_dot, y_dot, phi_dot) = T(phi) body twist: J_conf's block (eq. 36)."""
    c, sn = math.cos(phi), math.sin(phi)
    return np.array([[c, -sn, 0.0], [sn, c, 0.0], [0.0, 0.0, 1.0]])


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _pose_error(pose_des: np.ndarray, pose: np.ndarray) -> np.ndarray:
    e = pose_des - pose
    e[2] = _wrap(e[2])
    return e


# ----------------------------------------------------------------------------- grasp maps
def skew(a: np.ndarray) -> np.ndarray:
    """S(a) with S(a) b = a x b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def grasp_map(s: np.ndarray) -> np.ndarray:
    """W = [W_1 ... W_L] (eqs. 3, 4), 6 x 6L: the wrench at {E} of the grasp wrenches,
    W_i = [[I, 0], [S(s_i), I]]."""
    return np.hstack([grasp_map_bar(s[i : i + 1]) for i in range(len(s))])


def grasp_map_bar(s: np.ndarray) -> np.ndarray:
    """W_bar = blkdiag(W_i) (eq. 22), 6L x 6L: each grasp wrench moved to {E}."""
    L = len(s)
    Wb = np.eye(6 * L)
    for i in range(L):
        Wb[6 * i + 3 : 6 * i + 6, 6 * i : 6 * i + 3] = skew(s[i])
    return Wb


def internal_basis(L: int) -> np.ndarray:
    """N (6L x 6(L-1)), block k = (e_k - e_{k+1}) x I_6: the null space of W_E = [I ... I]
    (eq. 25 as corrected, errata item 3); for L = 2, [I; -I]."""
    N = np.zeros((6 * L, 6 * (L - 1)))
    for k in range(L - 1):
        N[6 * k : 6 * k + 6, 6 * k : 6 * k + 6] = np.eye(6)
        N[6 * k + 6 : 6 * k + 12, 6 * k : 6 * k + 6] = -np.eye(6)
    return N


# ----------------------------------------------------------------------------- distributions
def motion_inverse(name: str, s: np.ndarray) -> np.ndarray:
    """G# (6L x 6) with W G# = I: how distribution ``name`` shares f_b (eqs. 25, 26, 31).

    ``equal`` (the report's): W_bar^-1 W_E^+, f_b split equally at {E} and moved to each
    grasp. ``min-norm``: W^+, the grasp wrenches of least Euclidean norm. ``non-squeezing``
    (Erhart & Hirche, IEEE T-RO 2015): each grasp gets what a virtual body (unit mass,
    inertia rho^2 I) at it needs to follow the rigid motion f_b causes about the grasp
    centroid c: a = f / L, alpha = J_c^-1 n_c, f_i = a + alpha x r_i, n_i = rho^2 alpha.
    """
    L = len(s)
    if name == "equal":
        return np.linalg.solve(grasp_map_bar(s), np.tile(np.eye(6), (L, 1)) / L)
    if name == "min-norm":
        return np.linalg.pinv(grasp_map(s))
    if name != "non-squeezing":
        raise ConfigurationError(
            f"unknown distribution {name!r}; valid choices: {list(REFERENCE_DISTRIBUTIONS)}"
        )
    rho2 = VIRTUAL_INERTIA_RADIUS_M**2
    c = s.mean(axis=0)
    r = s - c
    Jc = sum(rho2 * np.eye(3) + (ri @ ri) * np.eye(3) - np.outer(ri, ri) for ri in r)
    G = np.zeros((6 * L, 6))
    for k in range(6):
        f_b = np.eye(6)[k]
        f, n_c = f_b[:3], f_b[3:] - np.cross(c, f_b[:3])  # the moment about c
        alpha = np.linalg.solve(Jc, n_c)
        for i in range(L):
            G[6 * i : 6 * i + 3, k] = f / L + np.cross(alpha, r[i])
            G[6 * i + 3 : 6 * i + 6, k] = rho2 * alpha
    return G


def split(name: str, f_b: np.ndarray, f_int: np.ndarray, s: np.ndarray) -> np.ndarray:
    """f_h (6L,) = G# f_b + W_bar^-1 N f_int: the grasp wrenches that apply f_b at {E}
    with internal wrench f_int (eqs. 25, 26, 31)."""
    return motion_inverse(name, s) @ f_b + np.linalg.solve(grasp_map_bar(s), internal_basis(len(s)) @ f_int)


def internal(name: str, f_h: np.ndarray, s: np.ndarray) -> np.ndarray:
    """f_int (6(L-1),) = N^+ W_bar (f_h - G# W f_h): the internal wrench of f_h (L, 6) in the
    definition of ``name``, the exact left inverse of :func:`split` (for ``equal``,
    N^+ W_bar f_h, errata item 4)."""
    f = np.ravel(f_h)
    G = motion_inverse(name, s)
    return np.linalg.pinv(internal_basis(len(s))) @ grasp_map_bar(s) @ (f - G @ grasp_map(s) @ f)


def integral_servo(
    integral: np.ndarray,
    f_int: np.ndarray,
    f_int_des: np.ndarray,
    period: float,
    gain: float,
    integrate: bool,
    excess: np.ndarray,
    tracking_time: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(u, new integral) of eqs. (27), (33): u = f_int,des + K_i I, forward Euler over the
    period T that just ended (none on a run's first call), with back-calculation
    anti-windup: I += T (f_int,des - f_int) + min(1, T / T_t) (u_real - u) / K_i, the
    excess u_real - u of the previous command (:func:`windup_excess`)."""
    if integrate:
        integral = integral + period * (f_int_des - f_int) + min(1.0, period / tracking_time) / gain * excess
    return f_int_des + gain * integral, integral


def windup_excess(name, f_h, u, tau, limits, J, s, arm_slices) -> np.ndarray:
    """u_real - u: the internal wrench (in ``name``'s definition) of the grasp wrenches the
    command realises within the limits, f_h + J_i^+T (clip(tau) - tau)_i per arm (the
    least-squares map for a redundant arm), less the servo's u; zero when nothing clips."""
    dtau = np.clip(tau, -limits, limits) - tau
    if not np.any(dtau[3:]):  # the platform's drives are not mapped back
        return np.zeros_like(u)
    f = np.array(f_h, float).reshape(len(s), 6)
    for i, sl in enumerate(arm_slices):
        Ji = J[6 * i : 6 * i + 6, sl]
        f[i] += np.linalg.lstsq(Ji.T, dtau[sl], rcond=None)[0]
    return internal(name, f, s) - u


# ----------------------------------------------------------------------------- dynamic controller
def platform_acceleration(st: ReferenceState, d, Kp: float, Kv: float) -> np.ndarray:
    """u1 (eq. 19) in world rates, returned as the derivative of the platform's body twist
    (v_dot_xy = R^T p_ddot - wz S v_xy)."""
    u1 = (
        d.platform_acceleration
        + Kv * (d.platform_rates - st.rates)
        + Kp * _pose_error(d.platform_pose, st.pose)
    )
    vb = st.vb
    return _T(st.pose[2]).T @ u1 + np.array([vb[2] * vb[1], -vb[2] * vb[0], 0.0])


def object_acceleration(st: ReferenceState, d, Kp: float, Kv: float) -> np.ndarray:
    """a_b,des (eqs. 15, 20) [m/s^2, rad/s^2], SO(3) orientation error log(R_des R^T)."""
    err = np.concatenate([d.object_position - st.p, pin.log3(d.object_rotation @ st.R.T)])
    return d.object_acceleration + Kv * (d.object_velocity - st.vel) + Kp * err


def grasp_accelerations(a_b: np.ndarray, omega: np.ndarray, s: np.ndarray) -> np.ndarray:
    """a_h (6L,) = W^T a_b + a_c (eqs. 5, 16), a_c = [omega x (omega x s_i); 0]."""
    return np.concatenate(
        [np.r_[a_b[:3] + np.cross(a_b[3:], si) + np.cross(omega, np.cross(omega, si)), a_b[3:]] for si in s]
    )


def object_wrench(
    mass: float, I_body: np.ndarray, R: np.ndarray, omega: np.ndarray, gravity, a_b
) -> np.ndarray:
    """f_b = M_b a_b + q (eq. 2), q = [-m g; omega x I omega], I = R I_body R^T (errata item 9)."""
    Iw = R @ I_body @ R.T
    return np.concatenate([mass * (a_b[:3] - gravity), Iw @ a_b[3:] + np.cross(omega, Iw @ omega)])


def null_space_acceleration(q, v_robot, arm_slices, iq, q_nom, lo, hi, gains) -> np.ndarray:
    """z (nr,): the posture acceleration of redundant arms (n_i > 6), zero elsewhere:
    Kp (q_nom - q) - Kv q_dot, Kp = omega_n^2, Kv = 2 zeta omega_n, plus within ``margin``
    d of a limit a spring K_l (margin - d) away from it with damping 2 sqrt(K_l) on the
    approaching rate, K_l = 25 Kp."""
    Kp, Kv, margin = gains.null_omega**2, 2 * gains.null_zeta * gains.null_omega, gains.limit_margin
    Kl = 25.0 * Kp
    Dl = 2.0 * math.sqrt(Kl)
    z = np.zeros(len(v_robot))
    for sl in arm_slices:
        if sl.stop - sl.start <= 6:
            continue
        for k in range(sl.start, sl.stop):
            j = iq[k]
            z[k] = Kp * (q_nom[j] - q[j]) - Kv * v_robot[k]
            d_lo, d_hi = q[j] - lo[j], hi[j] - q[j]
            if d_lo < margin:
                z[k] += Kl * (margin - d_lo) - Dl * min(v_robot[k], 0.0)
            if d_hi < margin:
                z[k] -= Kl * (margin - d_hi) + Dl * max(v_robot[k], 0.0)
    return z


def decomposed_accelerations(st: ReferenceState, vdot_b, a_h, arm_slices, z) -> np.ndarray:
    """theta_ddot_des (nr,) by the per-arm decomposition (eq. 17): theta_ddot^(i) =
    J_i^-1 (a_hi - J_ib theta_ddot^(b) - J_dot theta_dot |_i). A redundant arm uses Khatib's
    dynamically consistent inverse J# = M_i^-1 J_i^T (J_i M_i^-1 J_i^T)^-1 plus the
    self-motion (I - J# J_i) z_i, z_i first projected on null(J_i) (Euclidean)."""
    th = np.zeros(st.M.shape[0])
    th[:3] = vdot_b
    for i, sl in enumerate(arm_slices):
        Ji = st.J[6 * i : 6 * i + 6, sl]
        rhs = a_h[6 * i : 6 * i + 6] - st.J[6 * i : 6 * i + 6, :3] @ vdot_b - st.drift[6 * i : 6 * i + 6]
        if Ji.shape[1] == 6:
            th[sl] = np.linalg.solve(Ji, rhs)
            continue
        Mi_inv = np.linalg.inv(st.M[sl, sl])
        J_sharp = Mi_inv @ Ji.T @ np.linalg.inv(Ji @ Mi_inv @ Ji.T)
        zi = z[sl] - Ji.T @ np.linalg.solve(Ji @ Ji.T, Ji @ z[sl])
        th[sl] = J_sharp @ rhs + (np.eye(Ji.shape[1]) - J_sharp @ Ji) @ zi
    return th


def stacked_accelerations(st: ReferenceState, vdot_b, a_h) -> np.ndarray:
    """theta_ddot (nr,) of the composite baseline: the minimum-norm solution of
    [J; S] theta_ddot = [a_h - J_dot theta_dot; theta_ddot^(b)] (S selects the platform)."""
    nr = st.M.shape[0]
    A = np.vstack([st.J, np.eye(3, nr)])
    return np.linalg.pinv(A) @ np.concatenate([a_h - st.drift, vdot_b])


# ----------------------------------------------------------------------------- kinematic controller
def null_space_torque(q, v_robot, J, arm_slices, iq, q_nom, K_n, D_n) -> np.ndarray:
    """The kinematic controller's posture torque of redundant arms (n_i > 6), zero
    elsewhere: (I - J_i^T (J_i J_i^T + lambda^2 I)^-1 J_i) (K_n (q_nom - q) - D_n q_dot)."""
    tau = np.zeros(len(v_robot))
    for i, sl in enumerate(arm_slices):
        if sl.stop - sl.start <= 6:
            continue
        Ji = J[6 * i : 6 * i + 6, sl]
        t0 = K_n[sl] * (q_nom[iq[sl]] - q[iq[sl]]) - D_n[sl] * v_robot[sl]
        tau[sl] = t0 - Ji.T @ np.linalg.solve(Ji @ Ji.T + NULL_DAMPING**2 * np.eye(6), Ji @ t0)
    return tau


# ----------------------------------------------------------------------------- controllers
class _Reference(Controller):
    """What the three reference controllers share: the model, the distribution, the
    integral servo with back-calculation anti-windup, the desired-motion sampling."""

    name = "reference"

    def __init__(self, system, trajectory, gains, model, load_distribution, torque_limits):
        if load_distribution not in REFERENCE_DISTRIBUTIONS:
            raise ConfigurationError(
                f"unknown distribution {load_distribution!r} for the reference controllers; "
                f"valid choices: {list(REFERENCE_DISTRIBUTIONS)}"
            )
        self.system, self.trajectory, self.gains = system, trajectory, gains
        self.model = model or system.model
        self.load_distribution = load_distribution
        nr = system.nv_robot
        self.torque_limits = (
            np.full(nr, np.inf) if torque_limits is None else np.asarray(torque_limits, float)
        )
        iv = system.v_platform.start
        self.arm_slices = tuple(slice(a.start - iv, a.stop - iv) for a in system.v_arms)
        # q index of each arm joint's v entry (-1 on the platform); the nominal posture
        self.iq = np.full(nr, -1)
        for qs, sl in zip(system.q_arms, self.arm_slices, strict=True):
            self.iq[sl] = np.arange(qs.start, qs.stop)
        self.q_nom = np.array(system.q0, float)
        inert = self.model.inertias[system.object_joint_id]
        self.m_b, self.I_b = float(inert.mass), np.array(inert.inertia)
        self.gravity = np.array(self.model.gravity.linear)
        self.reset(system, 1e-3)

    def reset(self, system, period_s: float) -> None:
        self.period = float(period_s)
        self.integral = np.zeros(6 * (system.n_arms - 1))
        self.excess = np.zeros(6 * (system.n_arms - 1))
        self.first = True
        self.desired = self.trajectory.sampler(period_s)

    def info(self) -> dict:
        from ..model.model_errors import model_error

        cls = type(self)
        return {
            "class": class_path(cls),
            "name": controller_name(cls),
            "gains": self.gains.as_dict(),
            "model_error": model_error(self.model, self.system.model),
            "load_distribution": self.load_distribution,
            "internal_wrench_definition": self.load_distribution,
            "allocation": None,
        }

    def force_part(self, s, f_h_meas, d) -> tuple[np.ndarray, np.ndarray]:
        """(u, measured f_int): eqs. (27), (33) on the F/T wrenches."""
        f_int = internal(self.load_distribution, f_h_meas, s)
        u, self.integral = integral_servo(
            self.integral, f_int, d.internal_wrench, self.period, self.gains.integral,
            not self.first, self.excess, self.gains.tracking_time,
        )  # fmt: skip
        self.first = False
        return u, f_int

    def command(self, tau, d, f_int, f_h, u, st) -> Command:
        """The command, and the back-calculation excess it leaves for the next call."""
        self.excess = windup_excess(
            self.load_distribution, f_h, u, tau, self.torque_limits, st.J, st.s, self.arm_slices
        )
        return Command(
            tau, Desired(d.object_position, d.object_rotation, d.platform_pose, d.internal_wrench), f_int
        )


class ReferenceDynamicController(_Reference):
    """The dynamic hybrid controller (eqs. 12-28), SO(3) orientation servo.

    Args: as :class:`~mobicoop.controllers.DynamicHybridController` (``orientation`` must
    be "so3")."""

    name = "dynamic-reference"

    def __init__(self, system, trajectory, gains=None, model=None, orientation="so3",
                 load_distribution="equal", torque_limits=None):  # fmt: skip
        if orientation != "so3":
            raise ConfigurationError(f"the reference controller servos on SO(3) only, got {orientation!r}")
        super().__init__(system, trajectory, gains or DynamicGains(), model, load_distribution, torque_limits)
        m = self.model
        self.q_lo, self.q_hi = np.array(m.lowerPositionLimit), np.array(m.upperPositionLimit)

    def joint_accelerations(self, st, vdot_b, a_h, q, v_robot) -> np.ndarray:
        """eq. (17) (per arm, Khatib's inverse for redundant arms)."""
        z = null_space_acceleration(
            q, v_robot, self.arm_slices, self.iq, self.q_nom, self.q_lo, self.q_hi, self.gains
        )
        return decomposed_accelerations(st, vdot_b, a_h, self.arm_slices, z)

    def compute(self, meas) -> Command:
        g, q, v = self.gains, meas.q, meas.v
        st = state(self.system, self.model, q, v)
        d = self.desired(meas.t)
        vdot_b = platform_acceleration(st, d, g.Kp1, g.Kv1)  # eq. 19
        a_b = object_acceleration(st, d, g.Kp2, g.Kv2)  # eqs. 15, 20
        a_h = grasp_accelerations(a_b, st.vel[3:], st.s)  # eq. 16
        th = self.joint_accelerations(st, vdot_b, a_h, q, v[self.system.v_robot])  # eq. 17
        tau_m = st.M @ th + st.h  # eq. 18
        f_b = object_wrench(self.m_b, self.I_b, st.R, st.vel[3:], self.gravity, a_b)  # eq. 2
        u3, f_int = self.force_part(st.s, meas.f_h, d)  # eq. 27
        f_h = split(self.load_distribution, f_b, u3, st.s)  # eqs. 25, 26
        return self.command(tau_m + st.J.T @ f_h, d, f_int, f_h, u3, st)  # eq. 28


class ReferencePseudoInverseController(ReferenceDynamicController):
    """The dynamic controller with the stacked (composite) motion resolution."""

    name = "pinv-reference"

    def joint_accelerations(self, st, vdot_b, a_h, q, v_robot) -> np.ndarray:
        return stacked_accelerations(st, vdot_b, a_h)


class ReferenceKinematicController(_Reference):
    """The kinematic hybrid controller (eqs. 29-36).

    Args: as :class:`~mobicoop.controllers.KinematicHybridController`. Gains: stiffness
    matched to the dynamic controller through the apparent inertias at q0
    (:func:`mobicoop.controllers.kinematic.apparent_inertias`, docs/gains.md)."""

    name = "kinematic-reference"

    def __init__(self, system, trajectory, gains=None, model=None, load_distribution="equal",
                 torque_limits=None, gain_mode="fixed"):  # fmt: skip
        from .kinematic import GAIN_MODES, apparent_inertias

        if gain_mode not in GAIN_MODES:
            raise ConfigurationError(
                f"unknown kinematic gain mode {gain_mode!r}; valid choices: {list(GAIN_MODES)}"
            )
        super().__init__(
            system, trajectory, gains or KinematicGains(), model, load_distribution, torque_limits
        )
        g, self.gain_mode = self.gains, gain_mode
        Lam, Lp = apparent_inertias(system, self.model, system.q0)
        self.K2, self.K1 = Lam * g.object_omega**2, Lam * 2 * g.object_zeta * g.object_omega  # eq. 32
        lp = np.diag(np.diag(Lp))
        self.K3, self.K4 = lp * g.platform_omega**2, lp * 2 * g.platform_zeta * g.platform_omega  # eq. 34
        self.f_g = np.concatenate([-self.m_b * self.gravity, np.zeros(3)])  # the object's weight
        st0 = state(system, self.model, system.q0, np.zeros(self.model.nv))
        self.R0 = st0.R
        m_diag = np.diag(st0.M)
        self.K_n, self.D_n = m_diag * g.null_omega**2, m_diag * 2 * g.null_zeta * g.null_omega

    def gains_at(self, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(K1, K2) at object orientation R: fixed, or turned with the object, B K B^T with
        B = blkdiag(R R0^T, R R0^T)."""
        if self.gain_mode == "fixed":
            return self.K1, self.K2
        B = np.kron(np.eye(2), R @ self.R0.T)
        return B @ self.K1 @ B.T, B @ self.K2 @ B.T

    def info(self) -> dict:
        return {**super().info(), "gain_mode": self.gain_mode}

    def compute(self, meas) -> Command:
        q, v, sysm = meas.q, meas.v, self.system
        st = state(sysm, self.model, q, v)
        d = self.desired(meas.t)
        K1, K2 = self.gains_at(st.R)
        dx = np.concatenate([d.object_position - st.p, pin.log3(d.object_rotation @ st.R.T)])
        f_m = K1 @ (d.object_velocity - st.vel) + K2 @ dx  # eq. 32
        u, f_int = self.force_part(st.s, meas.f_h, d)  # eq. 33
        f_p = self.K3 @ _pose_error(d.platform_pose, st.pose) + self.K4 @ (
            d.platform_rates - st.rates
        )  # eq. 34
        tau = pin.computeGeneralizedGravity(self.model, self.model.createData(), q)[sysm.v_robot]  # tau_g
        tau[:3] += _T(st.pose[2]).T @ f_p  # J_conf^T f_p (eq. 36)
        tau += null_space_torque(
            q, v[sysm.v_robot], st.J, self.arm_slices, self.iq, self.q_nom, self.K_n, self.D_n
        )
        f_h = split(self.load_distribution, f_m + self.f_g, u, st.s)  # eq. 31
        return self.command(tau + st.J.T @ f_h, d, f_int, f_h, u, st)  # eqs. 29, 30
