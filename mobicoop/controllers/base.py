"""The controller interface of the simulator.

At each control instant the simulator hands a :class:`Measurement` to
:meth:`Controller.compute`, which returns a :class:`Command`: the platform and joint
torques (held until the next instant, zero-order hold) and, optionally, the desired
values it servoed to (logged and used for the metrics and stability checks).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np
import pinocchio as pin

from ..exceptions import ConfigurationError

__all__ = ["Measurement", "Desired", "Command", "Controller"]


@dataclass(frozen=True)
class Measurement:
    """What a controller sees at one control instant.

    Attributes:
        t: Time [s].
        q, v: Configuration and velocity of platform and arms (and the object's free-flyer
            as tracked by the controller's object-pose sensor), Pinocchio coordinates.
        object_pose: Object COM frame {E} in the world.
        object_velocity: [r_dot_b; omega_b] world axes [m/s, rad/s].
        f_h: (L, 6) F/T readings converted to the wrench each arm applies on the object at
            its grasp point, world axes [N, N m] (noise and bias included).
        f_sensor: (L, 6) the raw readings: the same wrenches in each sensor's own frame at
            its origin.
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    object_pose: pin.SE3
    object_velocity: np.ndarray
    f_h: np.ndarray
    f_sensor: np.ndarray


class Desired(NamedTuple):
    """Desired values at one instant (world frame).

    Attributes:
        object_position: (3,) [m]. object_rotation: (3, 3).
        platform_pose: (x, y, phi) [m, m, rad]. internal_wrench: (6(L-1),) [N, N m].
    """

    object_position: np.ndarray
    object_rotation: np.ndarray
    platform_pose: np.ndarray
    internal_wrench: np.ndarray


class Command(NamedTuple):
    """A controller's output: ``tau`` (6L+3,) platform forces [N], yaw torque [N m] and joint
    torques [N m] in Pinocchio v order of the robot; ``desired`` optional."""

    tau: np.ndarray
    desired: Desired | None = None
    measured_internal_wrench: np.ndarray | None = None


def wrench_array(f_h, n_arms: int) -> np.ndarray:
    """``Measurement.f_h`` as the compiled cycles need it: a C-contiguous float (L, 6)."""
    f = np.ascontiguousarray(f_h, dtype=float)
    if f.shape != (n_arms, 6):
        raise ConfigurationError(f"measured wrenches f_h must have shape ({n_arms}, 6), "
                                 f"got {f.shape}")
    return f


@runtime_checkable
class Controller(Protocol):
    """Anything with ``reset`` and ``compute`` drives the simulator."""

    def reset(self, system, period_s: float) -> None:
        """Called once before a run with the control period T [s]."""

    def compute(self, measurement: Measurement) -> Command:
        """Torques for the coming hold interval."""
