"""The parts of a serial-arm description: a link's rigid-body inertia and one joint with
the link it moves (read by :mod:`mobicoop.model.arms` and :mod:`mobicoop.model.urdf_arm`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ModelError

__all__ = ["Inertial", "ArmJoint", "JOINT_KINDS"]


@dataclass(frozen=True)
class Inertial:
    """Rigid-body inertia of one link.

    Attributes:
        mass: Mass [kg].
        com: Centre of mass in the link frame [m].
        inertia: Rotational inertia about the COM, link-frame axes [kg m^2],
            as (ixx, iyy, izz, ixy, ixz, iyz).
    """

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]

    def matrix(self) -> np.ndarray:
        """The 3x3 inertia about the COM [kg m^2], link-frame axes."""
        ixx, iyy, izz, ixy, ixz, iyz = self.inertia
        return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])

    def validate(self, where: str) -> None:
        """Raise :class:`ModelError` unless mass > 0 and the inertia is physical."""
        if not (math.isfinite(self.mass) and self.mass > 0.0):
            raise ModelError(f"{where}: mass must be a positive number of kg, got {self.mass!r}")
        if not all(math.isfinite(x) for x in (*self.com, *self.inertia)):
            raise ModelError(f"{where}: centre of mass and inertia must be finite, got {self.inertia}")
        eig = np.linalg.eigvalsh(self.matrix())
        if eig[0] <= 0.0:
            raise ModelError(f"{where}: inertia must be positive definite, eigenvalues {eig}")
        a, b, c = eig
        if a + b < c * (1.0 - 1e-9):
            raise ModelError(f"{where}: principal inertias {eig} violate the triangle inequality")


@dataclass(frozen=True)
class ArmJoint:
    """One revolute or prismatic joint and the link it moves.

    Attributes:
        xyz: Origin of the joint frame in the parent link frame [m].
        rpy: Orientation of the joint frame in the parent link frame (URDF roll-pitch-yaw) [rad].
        axis: Joint axis in the joint frame (unit vector).
        lower, upper: Position limits [rad] (revolute) or [m] (prismatic).
        velocity: Velocity limit [rad/s] or [m/s]. effort: Torque [N m] or force [N] limit.
        link: Inertia of the moved link, in the joint frame.
        kind: "revolute" or "prismatic".
    """

    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float
    upper: float
    velocity: float
    effort: float
    link: Inertial
    kind: str = "revolute"


JOINT_KINDS = ("revolute", "prismatic")

_Vec3 = tuple[float, float, float]
