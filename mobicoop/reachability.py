"""Reachability of a trajectory: inverse kinematics of every arm along it, before simulating.

Every ``step`` seconds the desired platform and object poses give each grasp frame's
target; damped Newton IK (warm-started from the previous sample) must close the grasp,
stay ``limit_margin`` inside the joint limits and keep the smallest singular value of
J_i above ``min_singular``. Otherwise :class:`TrajectoryError` says which arm, when and why.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from . import platform as plat
from .exceptions import TrajectoryError
from .system import System

__all__ = ["check_reachable", "ik_along"]


def ik_along(system: System, traj, step: float = 0.1, limit_margin: float = 0.02,
             min_singular: float = 0.02):
    """Joint angles along the trajectory (array (n, nq)); raises if unreachable."""
    model = system.model
    data = model.createData()
    q = system.q0.copy()
    times = np.arange(0.0, traj.duration + 1e-9, step)
    if times[-1] < traj.duration:
        times = np.append(times, traj.duration)
    out = []
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    for t in times:
        d = traj.sample(float(t))
        q[system.q_platform] = plat.q_from_pose(d.platform_pose)
        oMb = pin.SE3(d.object_rotation, d.object_position)
        q[system.q_object] = pin.SE3ToXYZQUAT(oMb)
        for i in range(system.n_arms):
            qs, vs = system.q_arms[i], system.v_arms[i]
            target = oMb * model.frames[system.object_grasp_ids[i]].placement
            err = np.inf
            for _ in range(60):
                pin.framesForwardKinematics(model, data, q)
                e = pin.log6(data.oMf[system.arm_grasp_ids[i]].actInv(target)).vector
                err = float(np.linalg.norm(e))
                if err < 1e-10:
                    break
                Jf = pin.computeFrameJacobian(model, data, q, system.arm_grasp_ids[i],
                                              pin.LOCAL)[:, vs]
                q[qs] += np.linalg.solve(Jf.T @ Jf + 1e-8 * np.eye(6), Jf.T @ e)
            if err > 1e-8:
                raise TrajectoryError(
                    f"trajectory unreachable: arm {i + 1} at t = {t:.2f} s cannot reach its "
                    f"grasp (IK residual {err:.2e}); reduce the motion or move the mount")
            qi = q[qs]
            bad = np.where((qi < lo[qs] + limit_margin) | (qi > hi[qs] - limit_margin))[0]
            if bad.size:
                j = int(bad[0])
                raise TrajectoryError(
                    f"trajectory unreachable: arm {i + 1} at t = {t:.2f} s needs joint {j + 1} at "
                    f"{qi[j]:.3f} rad, outside its limits [{lo[qs][j]:.3f}, {hi[qs][j]:.3f}] rad")
            Jw = pin.computeFrameJacobian(model, data, q, system.arm_grasp_ids[i],
                                          pin.LOCAL_WORLD_ALIGNED)[:, vs]
            smin = float(np.linalg.svd(Jw, compute_uv=False)[-1])
            if smin < min_singular:
                raise TrajectoryError(
                    f"trajectory unreachable: arm {i + 1} at t = {t:.2f} s comes near a "
                    f"singularity (smallest singular value of J_i {smin:.3g} < {min_singular})")
        out.append(q.copy())
    return times, np.array(out)


def check_reachable(system: System, traj, **kwargs) -> None:
    """Raise :class:`TrajectoryError` unless every arm can follow the trajectory."""
    ik_along(system, traj, **kwargs)
