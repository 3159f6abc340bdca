"""Motion stages: a user's platform servo, object servo or null-space task, passed to a
built-in hybrid controller's constructor.

A motion stage is any callable ``stage(state, desired) -> array`` with ``state`` the
controller's :class:`~mobicoop.model.state.SystemState` at the measured encoders (its
own model: M, h, the grasp Jacobians, the object pose and twist through the grasps, the
platform pose and rates) and ``desired`` the
:class:`~mobicoop.model.trajectory.TrajectorySample` of the control instant; it may have
``reset(period_s)``, called before each run with the control period [s]. What it returns
depends on the controller (world axes throughout):

================  ==========================================  ==========================================
stage             dynamic controller (eqs. 12-28)             kinematic controller (eqs. 29-36)
================  ==========================================  ==========================================
platform_servo    u1 (3,): world accelerations of (x, y,      f_p (3,): the platform force in world
                  phi) [m/s^2, m/s^2, rad/s^2] (eq. 19); the  coordinates (x, y, phi) [N, N, N m] (eq.
                  controller maps it to the body twist's      34); the controller applies J_conf^T f_p
                  derivative                                  (eq. 36)
object_servo      a_b,des (6,): the object's desired          f_m (6,): the Cartesian force on the
                  acceleration at its COM [m/s^2, rad/s^2]    object at its COM [N, N m] (eq. 32); the
                  (eqs. 15, 20)                               controller adds the weight compensation f_g
null_space_task   z (nv_robot,): posture accelerations        tau_0 (nv_robot,): posture torques [N m],
                  [rad/s^2], projected by the controller on   projected by the controller with the
                  each redundant arm's null space (eq. 17's   damped projector I - J_i^T (J_i J_i^T +
                  Khatib inverse keeps it dynamically         lambda^2 I)^-1 J_i
                  consistent)
================  ==========================================  ==========================================

Only the redundant arms' entries (n_i > 6) of a null-space task are used; a system
without a redundant arm refuses one. None keeps the report's stage, compiled in the
fused cycle. Any stage given runs the controller's readable steps, which call it: the
path is decided by what was passed, and ``info()["stages"]`` records each stage's
class path (None for the report's).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from ..exceptions import ConfigurationError

__all__ = ["STAGE_NAMES", "check_stages", "stage_output", "reset_stages", "stage_record"]

#: The motion stages a built-in hybrid controller takes as constructor keywords.
STAGE_NAMES = ("platform_servo", "object_servo", "null_space_task")


def check_stages(stages: Mapping[str, object], redundant: bool) -> dict[str, Callable | None]:
    """The stages as a dict of :data:`STAGE_NAMES`, checked: each None or callable, and a
    null-space task only for a system with a redundant arm; :class:`ConfigurationError`
    naming the stage otherwise."""
    out: dict[str, Callable | None] = {}
    for name in STAGE_NAMES:
        stage = stages.get(name)
        if isinstance(stage, type):
            raise ConfigurationError(
                f"{name} is the class {stage.__name__}, not a stage: pass an instance ({stage.__name__}(...))"
            )
        if stage is not None and not callable(stage):
            raise ConfigurationError(
                f"{name} {type(stage).__name__} is not callable: a motion stage is "
                "stage(state, desired) -> array (mobicoop.controllers.stages), or None for the report's"
            )
        out[name] = stage
    if out["null_space_task"] is not None and not redundant:
        raise ConfigurationError(
            "null_space_task given, but every arm of this system has at most 6 joints: there is "
            "no null space to act in (a redundant arm, such as arm='panda', has one)"
        )
    return out


def stage_output(name: str, stage: Callable, value, size: int) -> np.ndarray:
    """``value``, what ``stage`` returned, as a C-contiguous float array of shape
    (``size``,); :class:`ConfigurationError` naming the stage and the shape otherwise.
    Non-finite values raise :class:`FloatingPointError` naming the stage: the simulator
    ends such a run ``unstable`` with that reason (a diverging stage is a result)."""
    try:
        x = np.ascontiguousarray(value, dtype=float)
    except (TypeError, ValueError):
        x = None
    if x is None or x.shape != (size,):
        got = f"shape {x.shape}" if x is not None else f"a {type(value).__name__}"
        raise ConfigurationError(
            f"{name} {_label(stage)} returned {got}; it must return ({size},) floats "
            "(mobicoop.controllers.stages)"
        )
    if not np.isfinite(x).all():
        raise FloatingPointError(f"{name} {_label(stage)} returned non-finite values")
    return x


def reset_stages(stages: Mapping[str, Callable | None], period_s: float) -> None:
    """Call ``reset(period_s)`` of each stage that has one; a ``reset`` that does not take
    the period is a :class:`ConfigurationError` naming the stage."""
    for name, stage in stages.items():
        reset = getattr(stage, "reset", None)
        if stage is None or not callable(reset):
            continue
        try:
            reset(period_s)
        except TypeError as exc:
            raise ConfigurationError(
                f"{name} {_label(stage)}.reset(period_s) cannot be called with the period: {exc}"
            ) from exc


def stage_record(stages: Mapping[str, Callable | None]) -> dict[str, str | None]:
    """What the metadata records of the stages: each one's class path (a function's
    ``module.qualname``), None for the report's."""
    return {name: None if st is None else _label(st, path=True) for name, st in stages.items()}


def _label(stage: Callable, path: bool = False) -> str:
    own = getattr(stage, "__qualname__", None)  # a function or a class
    obj = stage if isinstance(own, str) else type(stage)
    name = obj.__qualname__
    return f"{obj.__module__}.{name}" if path else name
