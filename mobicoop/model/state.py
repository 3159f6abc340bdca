"""The report's per-state quantities, computed once per (q, v) with one Pinocchio model.

:func:`compute_state` runs the kinematics and dynamics passes once and returns a frozen
:class:`SystemState`; nothing recomputes behind the caller's back. Controllers call it
with their own (possibly wrong) model; kinematic quantities do not depend on inertias.
This is the Pinocchio path of the controllers (every quantity from Pinocchio's own
algorithms); their fused fast path computes the same from :mod:`mobicoop.kernels.chains`.

Frames and coordinates (the report's symbols, Pinocchio's velocity coordinates):

* theta_dot is Pinocchio's v restricted to the robot (platform then arms), so the
  platform block is the body-frame twist (vx, vy, wz), see :mod:`mobicoop.kernels.platform`.
* J (6L x nv_robot), eq. (8): rows of grasp i are the Jacobian of frame ``arm{i}_grasp``
  at its origin, world axes (Pinocchio LOCAL_WORLD_ALIGNED): v_hi = [v_i; omega_i].
* drift (6L) is J_dot theta_dot (eqs. 5, 12): the classical acceleration of each grasp
  point at zero joint acceleration, world axes [m/s^2, rad/s^2] (docs/errata.md, item 8).
* M, h (eq. 1) are those of platform + arms with armature, object excluded.
* The object pose and twist come from the arms' forward kinematics through grasp 1
  (rigid grasp), never from the object's own coordinates: a robot has no sensor there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..kernels import platform as plat
from ..kernels.grasp import object_twist_from_grasp
from .system import System

__all__ = ["SystemState", "compute_state", "grasp_jacobian"]

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


@dataclass(frozen=True)
class SystemState:
    """Snapshot of one state. Arrays are not to be modified.

    Attributes:
        q, v: Full configuration and velocity (Pinocchio coordinates).
        M: (nv_robot, nv_robot) robot inertia matrix [kg, kg m, kg m^2] (eq. 1), or None.
        h: (nv_robot,) robot Coriolis, centrifugal and gravity terms [N, N m] (eq. 1).
        J: (6L, nv_robot) composite grasp Jacobian, world axes, at the grasp points (eq. 8).
        drift: (6L,) J_dot theta_dot, classical, world axes (eqs. 5, 12).
        grasp_poses: arm grasp frames in the world (pin.SE3), one per arm.
        object_pose: object COM frame {E} in the world (pin.SE3), through grasp 1.
        object_velocity: (6,) [r_dot_b; omega_b], world axes [m/s, rad/s], through grasp 1.
        s: (L, 3) grasp offsets s_i from {E} to {e_i}, world axes [m].
        platform_pose: (x, y, phi) [m, m, rad]; platform_rates: world rates.
        arm_v: slices of each arm in the robot's v (theta).
    """

    q: np.ndarray
    v: np.ndarray
    M: np.ndarray | None
    h: np.ndarray | None
    J: np.ndarray
    drift: np.ndarray
    grasp_poses: tuple
    object_pose: pin.SE3
    object_velocity: np.ndarray
    s: np.ndarray
    platform_pose: np.ndarray
    platform_rates: np.ndarray
    arm_v: tuple

    def J_ib(self, i: int) -> np.ndarray:
        """J_ib (6 x 3): grasp i velocity from the platform twist (eq. 8)."""
        return self.J[6 * i : 6 * i + 6, :3]

    def J_i(self, i: int) -> np.ndarray:
        """J_i (6 x n_i): grasp i velocity from arm i's joint rates (eq. 8)."""
        return self.J[6 * i : 6 * i + 6, self.arm_v[i]]


def grasp_jacobian(system: System, model: pin.Model, data: pin.Data, i: int) -> np.ndarray:
    """J'_i of grasp i over the full v, world axes, at the grasp point. Needs
    ``computeJointJacobians`` and ``updateFramePlacements`` done on ``data``."""
    return pin.getFrameJacobian(model, data, system.arm_grasp_ids[i], _LWA)


def compute_state(
    system: System, model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray, dynamics: bool = True
) -> SystemState:
    """All the report's per-state quantities at (q, v), one pass each.

    Args:
        system: Index maps and frame ids.
        model, data: The model to evaluate (the plant's or the controller's).
        dynamics: Also compute M and h (eq. 1).
    """
    vr = system.v_robot
    L = system.n_arms
    if dynamics:
        # one pass: kinematics at (q, v, a = 0), joint Jacobians, M (symmetric) and h
        pin.computeAllTerms(model, data, q, v)
    else:
        pin.computeJointJacobians(model, data, q)
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    J = np.empty((6 * L, system.nv_robot))
    drift = np.empty(6 * L)
    poses = []
    for i, fid in enumerate(system.arm_grasp_ids):
        J[6 * i : 6 * i + 6] = pin.getFrameJacobian(model, data, fid, _LWA)[:, vr]
        drift[6 * i : 6 * i + 6] = pin.getFrameClassicalAcceleration(model, data, fid, _LWA).vector
        poses.append(data.oMf[fid].copy())
    # the object through grasp 1: oMb = oM(arm1_grasp) * (bM(object_grasp1))^-1
    oMb = poses[0] * model.frames[system.object_grasp_ids[0]].placement.inverse()
    R = oMb.rotation
    s = system.grasp_offsets_body @ R.T
    obj_vel = object_twist_from_grasp(J[:6] @ v[vr], s[0])
    pose = plat.pose_from_q(q[system.q_platform])
    rates = plat.world_rates(pose[2], v[system.v_platform])
    M = h = None
    if dynamics:
        M = data.M[vr, vr].copy()
        h = data.nle[vr].copy()
    iv = system.v_platform.start
    arm_v = tuple(slice(a.start - iv, a.stop - iv) for a in system.v_arms)
    return SystemState(
        q=q,
        v=v,
        M=M,
        h=h,
        J=J,
        drift=drift,
        grasp_poses=tuple(poses),
        object_pose=oMb,
        object_velocity=obj_vel,
        s=s,
        platform_pose=pose,
        platform_rates=rates,
        arm_v=arm_v,
    )
