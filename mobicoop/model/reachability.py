"""Reachability of a trajectory: inverse kinematics of every arm along it, before simulating.

Every ``step`` seconds (default 10 ms) of the simulated span ``[0, duration_s]`` (default:
the trajectory's whole duration) the desired platform and object poses give each grasp
frame's target; damped Newton IK (warm-started from the previous sample) must close the
grasp, stay ``limit_margin`` inside the joint limits and keep the smallest singular value
of the 6 x n_i grasp Jacobian J_i above ``min_singular``. Otherwise :class:`TrajectoryError`
says which arm, when and why.

For a redundant arm (n_i > 6) each sample first moves the arm in the null space of J_i
towards its initial posture (the configuration q0 of :class:`~mobicoop.model.system.System`),
dq = (I - J_i^+ J_i) k (q0_i - q_i) with k = :data:`POSTURE_GAIN`, the posture task the
controllers use for redundancy; then damped least-squares (minimum-norm) Newton steps close
the grasp. So the check follows the same redundancy resolution, not an arbitrary one.

The number of samples is capped at :data:`MAX_SAMPLES`; a longer span raises
:class:`TrajectoryError` naming the cap (shorten ``duration_s`` or lengthen ``step``).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from ..exceptions import TrajectoryError
from ..kernels import platform as plat
from .system import System

__all__ = ["check_reachable", "ik_along", "MAX_SAMPLES", "DEFAULT_STEP_S"]

#: Default sampling period of the check [s].
DEFAULT_STEP_S = 0.01
#: Largest number of samples one check runs (100 s at the default 10 ms).
MAX_SAMPLES = 10_000
#: Fraction of the posture error a redundant arm removes per sample in the null space.
POSTURE_GAIN = 0.2


def _sample_times(duration: float, step: float) -> np.ndarray:
    if not (isinstance(step, (int, float)) and math.isfinite(step) and step > 0):
        raise TrajectoryError(f"reachability step must be a positive number of seconds, got {step!r}")
    if not (math.isfinite(duration) and duration >= 0):
        raise TrajectoryError(f"reachability span must be a finite duration >= 0 s, got {duration!r}")
    n = int(math.floor(duration / step + 1e-9)) + 1
    if n + 1 > MAX_SAMPLES:
        raise TrajectoryError(
            f"reachability check of {duration:g} s every {step:g} s needs {n} samples, more "
            f"than the cap of {MAX_SAMPLES}; give a shorter duration_s or a longer step"
        )
    times = step * np.arange(n)
    if times[-1] < duration - 1e-12:
        times = np.append(times, duration)
    return times


def ik_along(
    system: System,
    traj,
    step: float = DEFAULT_STEP_S,
    limit_margin: float = 0.02,
    min_singular: float = 0.02,
    duration_s: float | None = None,
):
    """Joint configurations along the trajectory; raises if unreachable.

    Args:
        system: The system (any n_i).
        traj: An anchored trajectory (``sample(t)``, ``duration`` [s]).
        step: Sampling period [s] (default 10 ms); the span's end is always sampled.
        limit_margin: Distance every arm joint keeps from its limits [rad or m].
        min_singular: Smallest allowed singular value of the 6 x n_i J_i (world axes).
        duration_s: Span to check [s] from t = 0 (default and upper bound: the
            trajectory's duration; a simulation shorter than the trajectory checks only
            what it simulates).

    Returns:
        (times (k,), q (k, nq)).

    Raises:
        TrajectoryError: an arm cannot follow (names the arm, the time and the reason), or
            the span needs more than :data:`MAX_SAMPLES` samples.
    """
    span = float(traj.duration)
    if duration_s is not None:
        if not (isinstance(duration_s, (int, float)) and math.isfinite(duration_s) and duration_s >= 0):
            raise TrajectoryError(f"duration_s must be a finite number of seconds >= 0, got {duration_s!r}")
        span = min(span, float(duration_s))
    times = _sample_times(span, step)
    model = system.model
    data = model.createData()
    q = system.q0.copy()
    out = []
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    for t in times:
        d = traj.sample(float(t))
        q[system.q_platform] = plat.q_from_pose(d.platform_pose)
        oMb = pin.SE3(d.object_rotation, d.object_position)
        q[system.q_object] = pin.SE3ToXYZQUAT(oMb)
        for i in range(system.n_arms):
            qs, vs = system.q_arms[i], system.v_arms[i]
            n = system.arm_dofs[i]
            target = oMb * model.frames[system.object_grasp_ids[i]].placement
            if n > 6:  # posture task in the null space of J_i, towards the initial posture
                pin.framesForwardKinematics(model, data, q)
                Jf = pin.computeFrameJacobian(model, data, q, system.arm_grasp_ids[i], pin.LOCAL)[:, vs]
                N = np.eye(n) - np.linalg.pinv(Jf) @ Jf
                q[qs] += N @ (POSTURE_GAIN * (system.q0[qs] - q[qs]))
            err = np.inf
            for _ in range(60):
                pin.framesForwardKinematics(model, data, q)
                e = pin.log6(data.oMf[system.arm_grasp_ids[i]].actInv(target)).vector
                err = float(np.linalg.norm(e))
                if err < 1e-10:
                    break
                Jf = pin.computeFrameJacobian(model, data, q, system.arm_grasp_ids[i], pin.LOCAL)[:, vs]
                q[qs] += np.linalg.solve(Jf.T @ Jf + 1e-8 * np.eye(n), Jf.T @ e)
            if err > 1e-8:
                raise TrajectoryError(
                    f"trajectory unreachable: arm {i + 1} at t = {t:.2f} s cannot reach its "
                    f"grasp (IK residual {err:.2e}); reduce the motion or move the mount"
                )
            qi = q[qs]
            bad = np.where((qi < lo[qs] + limit_margin) | (qi > hi[qs] - limit_margin))[0]
            if bad.size:
                j = int(bad[0])
                raise TrajectoryError(
                    f"trajectory unreachable: arm {i + 1} at t = {t:.2f} s needs joint {j + 1} at "
                    f"{qi[j]:.3f}, outside its limits [{lo[qs][j]:.3f}, {hi[qs][j]:.3f}] "
                    f"less the margin {limit_margin:g} (rad or m)"
                )
            Jw = pin.computeFrameJacobian(model, data, q, system.arm_grasp_ids[i], pin.LOCAL_WORLD_ALIGNED)[
                :, vs
            ]
            smin = float(np.linalg.svd(Jw, compute_uv=False)[-1])
            if smin < min_singular:
                raise TrajectoryError(
                    f"trajectory unreachable: arm {i + 1} at t = {t:.2f} s comes near a "
                    f"singularity (smallest singular value of J_i {smin:.3g} < {min_singular})"
                )
        out.append(q.copy())
    return times, np.array(out)


def check_reachable(system: System, traj, duration_s: float | None = None, **kwargs) -> None:
    """Raise :class:`TrajectoryError` unless every arm can follow the trajectory over
    ``[0, duration_s]`` (default: all of it), sampled every 10 ms (``step``; at most
    :data:`MAX_SAMPLES` samples). Keyword arguments as :func:`ik_along`."""
    ik_along(system, traj, duration_s=duration_s, **kwargs)
