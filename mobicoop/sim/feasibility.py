r"""Feasibility before the run: the joint torques and velocities a desired motion needs.

At every control instant t_k = k T of the simulated span, with the nominal model (the
plant's, not a controller's perturbed one) and the run's load distribution:

1. The closed chain's configuration: the platform and object poses from the trajectory,
   each arm by Newton's method on its grasp frame, started from the previous instant's
   configuration advanced by its rates (so one iteration closes the grasp to 1e-10).
2. Its rates: the platform body twist from the world rates (docs/errata.md, item 8), each
   arm's q_dot_i = J_i^-1 (W_i^T v_b - J_ib v_platform) (eq. 8, world axes at the grasp
   points), and its accelerations likewise from the classical grasp accelerations of
   eq. (16) less the drift J_dot q_dot (docs/errata.md, item 7). A redundant arm takes
   Khatib's dynamically consistent inverse, as the controllers do; their null-space
   posture task is not predicted.
3. The torques of the closed chain's inverse dynamics: tau = M theta_ddot + h + J^T f_h
   (eqs. 18, 28), M theta_ddot + h from Pinocchio's RNEA, f_h the distribution's split of
   the object wrench f_b = M_b a_b + q (eq. 2) with the desired internal wrench (for
   ``qp`` the torque-aware split with the same limits as the controller).

Usage is |tau| / effort limit and |v| / velocity limit per platform drive and arm joint,
the names of the run metrics (:mod:`mobicoop.record.results`). Not predicted: friction, sensor
faults, delays, model errors and feedback (the simulated torques add the servo's
corrections to these feed-forward ones).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pinocchio as pin

from ..controllers.distribution import as_distribution, distribution_record
from ..exceptions import MobicoopWarning, TrajectoryError
from ..kernels.grasp import grasp_accelerations
from ..kernels.lie import log6
from ..kernels.linalg import cross3, jit, mm, mtv, mv
from ..kernels.payload import object_wrench
from ..kernels.platform import body_acceleration, body_velocity, q_from_pose
from ..kernels.torque_aware import TorqueAwareSplit
from ..model.actuators import effort_limits
from ..record.results import strict_json, usage_by_joint

__all__ = ["predict_usage", "cached_prediction", "warn_if_infeasible", "PREFLIGHT_KEYS"]

#: The keys of :func:`mobicoop.scenario.preflight`'s report (the run metrics' names where they exist).
PREFLIGHT_KEYS = (
    "torque_usage_max",
    "torque_usage_by_joint",
    "torque_feasible",
    "joint_velocity_usage_max",
    "joint_velocity_usage_by_joint",
    "velocity_feasible",
    "worst_time_s",
    "velocity_worst_time_s",
    "worst_time_by_joint",
    "load_distribution",
    "rate_hz",
    "instants",
)

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
_LOCAL = pin.ReferenceFrame.LOCAL

#: Largest grasp-closure error of the configuration at an instant [m, rad].
IK_TOLERANCE = 1e-9
IK_MAX_ITER = 20


@jit
def _grasp_errors(H, R, p, G):
    """(e (L, 6), s (L, 3)): each gripper's error log6(oMf_i^-1 oMb G_i) in its own frame
    (LOCAL, [m, rad]) to the object grasp frame G_i (placement on the object), and the
    grasp offsets s_i = p_i - p from the object COM, world axes [m]; H (L, 4, 4) the
    grippers' world placements."""
    L = H.shape[0]
    e = np.empty((L, 6))
    s = np.empty((L, 3))
    for i in range(L):
        Ri = H[i, :3, :3]
        pi = H[i, :3, 3]
        Rt = mm(R, np.ascontiguousarray(G[i, :3, :3]))  # target rotation, world
        pt = mv(R, np.ascontiguousarray(G[i, :3, 3])) + p
        RiT = np.ascontiguousarray(Ri.T)
        e[i] = log6(mm(RiT, Rt), mv(RiT, pt - pi))
        s[i] = pi - p
    return e, s


@jit
def _solve_arms(Jr, rhs, arm_v0, arm_nv, Mr, out):
    """J_i x_i = rhs_i for every arm into ``out`` (nv_robot,): the solution for a six-DOF
    arm, Khatib's dynamically consistent one M_i^-1 J_i^T (J_i M_i^-1 J_i^T)^-1 rhs_i for a
    redundant arm (the controllers' resolution; M_i its block of ``Mr``)."""
    for i in range(arm_v0.shape[0]):
        a0, n = arm_v0[i], arm_nv[i]
        Ji = np.ascontiguousarray(Jr[6 * i : 6 * i + 6, a0 : a0 + n])
        r = rhs[6 * i : 6 * i + 6]
        if n == 6:
            out[a0 : a0 + n] = np.linalg.solve(Ji, r)
        else:
            MiJt = np.linalg.solve(
                np.ascontiguousarray(Mr[a0 : a0 + n, a0 : a0 + n]), np.ascontiguousarray(Ji.T)
            )
            out[a0 : a0 + n] = MiJt @ np.linalg.solve(Ji @ MiJt, r)


@jit
def _rates(Jr, s, vel, v_b, arm_v0, arm_nv, Mr):
    """Robot velocity (nv_robot,): the platform body twist v_b, each arm from its grasp's
    twist W_i^T v_b,obj less the platform's part J_ib v_b (eq. 8, world axes)."""
    L = s.shape[0]
    rhs = np.empty(6 * L)
    for i in range(L):
        rhs[6 * i : 6 * i + 3] = vel[:3] + cross3(vel[3:], s[i])
        rhs[6 * i + 3 : 6 * i + 6] = vel[3:]
    rhs -= mv(Jr[:, :3], v_b)
    out = np.zeros(Jr.shape[1])
    out[:3] = v_b
    _solve_arms(Jr, rhs, arm_v0, arm_nv, Mr, out)
    return out


@jit
def _accelerations(Jr, s, vel, acc, vdot_b, drift, arm_v0, arm_nv, Mr):
    """Robot acceleration (nv_robot,): the classical grasp accelerations of eq. (16) less
    the drift J_dot q_dot (L, 6) and the platform's part."""
    rhs = grasp_accelerations(acc, vel[3:].copy(), s) - drift.reshape(-1) - mv(Jr[:, :3], vdot_b)
    out = np.zeros(Jr.shape[1])
    out[:3] = vdot_b
    _solve_arms(Jr, rhs, arm_v0, arm_nv, Mr, out)
    return out


@jit
def _torques(tau_m, Jr, f_h):
    """tau = M theta_ddot + h + J^T f_h (eqs. 18, 28)."""
    return tau_m + mtv(Jr, f_h)


def predict_usage(system, traj, rate_hz: float, load_distribution: str = "equal", duration_s=None) -> dict:
    """The predicted usage report (keys :data:`PREFLIGHT_KEYS`) of ``traj`` (an anchored
    :class:`~mobicoop.model.trajectory.Trajectory`) on ``system`` at the control instants of
    ``rate_hz`` over ``[0, duration_s]`` (default: the trajectory's duration)."""
    T = 1.0 / float(rate_hz)
    span = float(traj.duration if duration_s is None else duration_s)
    K = int(math.floor(span / T + 1e-9))
    K = max(K, 1)
    times = np.arange(K) * T
    grid = traj.sample_many(np.minimum(times, traj.duration))
    model = system.model
    data = model.createData()
    L, nr = system.n_arms, system.nv_robot
    vr, qo = system.v_robot, system.q_object
    dist = as_distribution(load_distribution)  # a name, or a user's LoadDistribution
    qp = TorqueAwareSplit() if dist.code == 3 else None
    tau_lim = effort_limits(system)
    vel_lim = np.asarray(system.velocity_limits, float)
    inert = model.inertias[system.object_joint_id]
    mass, I_body = float(inert.mass), np.ascontiguousarray(inert.inertia)
    gravity = np.array(model.gravity.linear)
    G = np.array([model.frames[f].placement.homogeneous for f in system.object_grasp_ids])
    H = np.empty((system.n_arms, 4, 4))
    arm_ids = system.arm_grasp_ids
    q = np.array(system.q0, float)
    v = np.zeros(model.nv)
    a = np.zeros(model.nv)
    qdot_prev = np.zeros(model.nv)
    qddot_prev = np.zeros(model.nv)
    tau_use = np.empty((K, nr))
    vel_use = np.empty((K, nr))
    arm_cols = [np.arange(sl.start, sl.stop) for sl in system.v_arms]
    arm_qs = list(system.q_arms)
    Jr = np.empty((6 * L, nr))  # grasp Jacobians, world axes at the grasp points (eq. 8)
    zeros = np.zeros(model.nv)
    redundant = any(n > 6 for n in system.arm_dofs)
    Mr = np.zeros((1, 1))  # the robot's inertia, read for redundant arms only
    drift = np.empty((L, 6))
    tb_v0 = system.v_platform.start
    arm_v0 = np.array([sl.start - tb_v0 for sl in system.v_arms], dtype=np.int64)
    arm_nv = np.array([sl.stop - sl.start for sl in system.v_arms], dtype=np.int64)
    for k in range(K):
        R = np.ascontiguousarray(grid.object_rotation[k])
        p = grid.object_position[k]
        vel = np.ascontiguousarray(grid.object_velocity[k])
        acc = np.ascontiguousarray(grid.object_acceleration[k])
        pose, rates, pacc = grid.platform_pose[k], grid.platform_rates[k], grid.platform_acceleration[k]
        # 1. configuration: predictor from the last instant's rates, then Newton until
        # every grasp closes to IK_TOLERANCE (usually the predictor already does)
        if k:
            for i in range(L):
                cols = arm_cols[i]
                q[arm_qs[i]] += T * qdot_prev[cols] + 0.5 * T * T * qddot_prev[cols]
        q[system.q_platform] = q_from_pose(pose)
        q[qo] = pin.SE3ToXYZQUAT(pin.SE3(R, p))
        for _ in range(IK_MAX_ITER):
            pin.computeJointJacobians(model, data, q)
            pin.updateFramePlacements(model, data)
            for i in range(L):
                H[i] = data.oMf[arm_ids[i]].homogeneous
            e, s = _grasp_errors(H, R, p, G)
            bad = np.abs(e).max(axis=1) > IK_TOLERANCE
            if not bad.any():
                break
            for j in np.flatnonzero(bad):
                J = pin.getFrameJacobian(model, data, arm_ids[j], _LOCAL)[:, arm_cols[j]]
                q[arm_qs[j]] += np.linalg.lstsq(J, e[j], rcond=None)[0]
        else:
            raise TrajectoryError(f"preflight: an arm cannot follow the trajectory at t = {times[k]:.3f} s")
        # 2. rates and accelerations (world axes at the grasp points)
        phi = float(pose[2])
        v_b = body_velocity(phi, rates)
        vdot_b = body_acceleration(phi, v_b, pacc)
        for i in range(L):
            Jr[6 * i : 6 * i + 6] = pin.getFrameJacobian(model, data, arm_ids[i], _LWA)[:, vr]
        if redundant:
            Mr = np.ascontiguousarray(pin.crba(model, data, q)[vr, vr])
        # the object's entries of v, a stay 0: the robot rows of the RNEA do not depend on
        # them (the object is its own tree); its wrench is eq. (2)
        v[vr] = _rates(Jr, s, vel, v_b, arm_v0, arm_nv, Mr)
        pin.forwardKinematics(model, data, q, v, zeros)
        for i in range(L):
            drift[i] = pin.getFrameClassicalAcceleration(model, data, arm_ids[i], _LWA).vector
        a[vr] = _accelerations(Jr, s, vel, acc, vdot_b, drift, arm_v0, arm_nv, Mr)
        # 3. inverse dynamics of the closed chain (eqs. 2, 18, 25-28)
        tau_m = pin.rnea(model, data, q, v, a)[vr]
        f_b = object_wrench(mass, I_body, R, vel[3:].copy(), gravity, acc)
        w = np.ascontiguousarray(grid.internal_wrench[k], dtype=float)
        f_h = dist.split(f_b, w, s) if qp is None else qp(f_b, w, s, Jr, tau_m, tau_lim).f_h
        tau_use[k] = np.abs(_torques(tau_m, Jr, f_h)) / tau_lim
        vel_use[k] = np.abs(v[vr]) / vel_lim
        qdot_prev[:] = v
        qddot_prev[:] = a
    return _report(system, tau_use, vel_use, times, distribution_record(dist), rate_hz)


def _report(system, tau_use, vel_use, times, load_distribution, rate_hz) -> dict:
    dofs = list(system.arm_dofs)
    t_max, v_max = float(tau_use.max()), float(vel_use.max())
    out = {
        "torque_usage_max": t_max,
        "torque_usage_by_joint": usage_by_joint(tau_use.max(axis=0), dofs),
        "torque_feasible": t_max <= 1.0,
        "joint_velocity_usage_max": v_max,
        "joint_velocity_usage_by_joint": usage_by_joint(vel_use.max(axis=0), dofs),
        "velocity_feasible": v_max <= 1.0,
        "worst_time_s": float(times[int(np.argmax(tau_use.max(axis=1)))]),
        "velocity_worst_time_s": float(times[int(np.argmax(vel_use.max(axis=1)))]),
        "worst_time_by_joint": {
            "torque": usage_by_joint(times[np.argmax(tau_use, axis=0)], dofs),
            "velocity": usage_by_joint(times[np.argmax(vel_use, axis=0)], dofs),
        },
        "load_distribution": load_distribution,
        "rate_hz": float(rate_hz),
        "instants": int(len(times)),
    }
    return strict_json(out)


_CACHE: dict = {}


def cached_prediction(system, traj, rate_hz, load_distribution, duration_s):
    """:func:`predict_usage`, remembered per (system, trajectory object, rate, distribution,
    span): the runs of a study share one prediction (the entry holds the objects, so
    their ids stay theirs)."""
    key = (id(system), id(traj), rate_hz, load_distribution, duration_s)
    hit = _CACHE.get(key)
    if hit is None:
        if len(_CACHE) >= 16:
            _CACHE.clear()
        hit = _CACHE[key] = (
            system,
            traj,
            predict_usage(system, traj, rate_hz, load_distribution, duration_s),
        )
    return hit[2]


def span_of(cfg, traj) -> float:
    """The simulated span [s] of a run of ``cfg`` on ``traj``."""
    return float(cfg.duration_s if cfg.duration_s is not None else traj.duration + cfg.hold_s)


def warn_if_infeasible(cfg, system, traj, load_distribution=None) -> dict:
    """Run the prediction for a run about to start and warn (:class:`MobicoopWarning`, one
    line) when a predicted usage exceeds 1; never refuse. Returns the report.
    ``load_distribution``: the one the run's controller uses when it is not the config's
    (a controller instance: a name or its ``LoadDistribution``)."""
    dist = cfg.load_distribution if load_distribution is None else load_distribution
    rep = cached_prediction(system, traj, float(cfg.rate_hz), dist, span_of(cfg, traj))
    over = [
        f"{what} use {rep[key]:.3g} at t = {rep[when]:.3g} s"
        for what, key, when in (
            ("torque", "torque_usage_max", "worst_time_s"),
            ("velocity", "joint_velocity_usage_max", "velocity_worst_time_s"),
        )
        if rep[key] > 1.0
    ]
    if over:
        warnings.warn(
            "preflight: the desired motion needs more than the limits allow ("
            + ", ".join(over)
            + f", nominal model, {as_distribution(dist).name} split); `mobicoop check` gives the joints",
            MobicoopWarning,
            stacklevel=3,
        )
    return rep
