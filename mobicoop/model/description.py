"""Typed description of a mobile multi-arm system (its URDF: :mod:`mobicoop.model.urdf_writer`).

One :class:`SystemSpec` (arm, mounts, platform, gripper, object, grasps) generates both
shipped URDFs (``puma560.urdf`` and ``mobile_dual_puma560.urdf``) and any variant with L
arms of any :class:`~mobicoop.model.arms.ArmSpec`.

Layout of the default system (:func:`default_spec`), and why:

* The platform is a planar joint (x, y, yaw) from the world; everything rigidly attached
  to it (chassis, pedestals, the arms' fixed bases, the mounting plates) totals
  ``platform.total_mass`` = 40 kg (the report's platform) for any L whose pedestals and arm
  bases leave a chassis of at least 10 kg (L <= 6 PUMAs); beyond, pedestals + bases +
  10 kg (:data:`PLATFORM_RULE`, printed by ``mobicoop info``). The chassis box is sized to
  carry every pedestal.
* The L arms stand on a circle of radius ``mount_radius`` around the platform centre,
  arm k at azimuth 90 deg - 360 deg (k-1)/L (for L = 2: arm 1 on the +y side, arm 2 on the
  -y side), each facing the centre. The object sits above the centre and each gripper
  holds it from outside, approaching horizontally towards the centre. Arms may differ per
  mount (:attr:`Mount.arm`); their pedestals are raised so that each sees the object at its
  own ``object_drop`` below its shoulder.
* The object is the arm's default block (:data:`OBJECT_RULE`): the report's 10 kg block
  for the PUMA, a rated-payload block for a light arm (see :mod:`mobicoop.model.arms`).
* Horizontal shoulder-to-grasp distance ``mount_radius - grasp_radius`` = 0.45 m for
  the PUMA (about half its reach) and the object 0.15 m below the shoulder: the elbow is
  well bent (far from the outstretched singularity), the wrist centre stays about 0.25 m
  from the joint-1 axis (far from the shoulder singularity), and joint 5 is bent (far from
  the wrist singularity). This leaves room for +-0.15 m and +-0.3 rad of object motion
  relative to the platform, checked along the paper scenario by IK.
* The object's body frame is turned by Rx(+90 deg) from the platform: its local y axis
  points up and its long axis (local z) lies along -y of the platform. At the start the
  Z-X-Z Euler angles of the object are then (0, 90 deg, 0), far from the Euler
  singularity at gamma = 0 (docs/errata.md, items 1 and 23).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from .._moved import moved_name
from ..exceptions import ModelError
from .arms import ARM_NAMES, ArmSpec, Inertial, get_arm
from .grasp_model import GraspSpec

__all__ = [
    "PlatformSpec",
    "GripperSpec",
    "ObjectSpec",
    "Mount",
    "Grasp",
    "SystemSpec",
    "default_spec",
]


#: Smallest chassis mass [kg] the default platform keeps (see :func:`default_platform_mass`).
MIN_CHASSIS_MASS = 10.0
#: The report's platform mass [kg].
REPORT_PLATFORM_MASS = 40.0

#: The default-platform rule, printed by :meth:`mobicoop.model.system.System.summary`.
PLATFORM_RULE = (
    f"default platform: {REPORT_PLATFORM_MASS:g} kg in all (the report's) for every L whose "
    f"pedestals and arm bases leave the chassis >= {MIN_CHASSIS_MASS:g} kg, else pedestals + "
    f"arm bases + {MIN_CHASSIS_MASS:g} kg; chassis box sized to carry every pedestal "
    "(each side max(1 m, 2 max|mount coordinate| + 0.3 m))"
)
#: The default-object rule, printed by :meth:`mobicoop.model.system.System.summary`.
OBJECT_RULE = (
    "default object: the arm's (lightest of the arms' if mixed) block, grasped at the ends of "
    "its local z edge, for L <= 2; for L >= 3 a block of the same mass with a square "
    "2r x 2r section (r = max(half the z edge, 0.045 L) m) grasped around its rim"
)


@dataclass(frozen=True)
class PlatformSpec:
    """The mobile platform (3-DOF planar base).

    Attributes:
        total_mass: Mass of everything rigidly attached to the platform joint [kg]
            (chassis + pedestals + arm bases); the chassis takes what the rest leaves.
        size: Chassis box (length x, width y, height z) [m]; None: sized to carry every
            pedestal (each horizontal side max(1 m, 2 max|mount coordinate| + 0.3 m),
            height 0.25 m).
        top_height: Height of the chassis top above the floor [m].
        pedestal_mass: Mass of each arm pedestal [kg].
        drive_force_N: Drive force limits along the platform's own x and y axes [N].
            Default 400 N each: about 0.5 g for a 40 kg platform with two PUMAs (2 x 23.4
            kg moving) and the 10 kg block (about 97 kg in all).
        drive_torque_Nm: Yaw drive torque limit [N m] (default 150 N m).
        max_speed_m_s: Speed limits along the platform's x and y axes [m/s] (default 1).
        max_yaw_rate_rad_s: Yaw rate limit [rad/s] (default 1).
    """

    total_mass: float = REPORT_PLATFORM_MASS
    size: tuple[float, float, float] | None = None
    top_height: float = 0.35
    pedestal_mass: float = 3.0
    drive_force_N: tuple[float, float] = (400.0, 400.0)
    drive_torque_Nm: float = 150.0
    max_speed_m_s: tuple[float, float] = (1.0, 1.0)
    max_yaw_rate_rad_s: float = 1.0

    @property
    def effort_limits(self) -> np.ndarray:
        """(3,) [N, N, N m] in the platform's v order (vx, vy, wz)."""
        return np.array([*self.drive_force_N, self.drive_torque_Nm], float)

    @property
    def velocity_limits(self) -> np.ndarray:
        """(3,) [m/s, m/s, rad/s] in the platform's v order (vx, vy, wz)."""
        return np.array([*self.max_speed_m_s, self.max_yaw_rate_rad_s], float)


#: Most arms L in one system (a bound on memory: each arm adds its joints to the model;
#: the same number as :data:`mobicoop.studies.sweep.MAX_ARMS`).
MAX_ARMS = 32


def default_platform_mass(attached_kg: float) -> float:
    """Total platform mass [kg] of the default rule (:data:`PLATFORM_RULE`).

    Args:
        attached_kg: Pedestals plus arm bases [kg].
    """
    return max(REPORT_PLATFORM_MASS, attached_kg + MIN_CHASSIS_MASS)


def chassis_size_for(mounts, height: float = 0.25) -> tuple[float, float, float]:
    """Chassis box (x, y, z) [m] that carries every pedestal (0.15 m margin around the
    mount points, at least 1 m per side)."""
    xs = [abs(m.xyz[0]) for m in mounts]
    ys = [abs(m.xyz[1]) for m in mounts]
    return (max(1.0, 2 * max(xs) + 0.3), max(1.0, 2 * max(ys) + 0.3), height)


@dataclass(frozen=True)
class GripperSpec:
    """Wrist flange, 6-axis F/T sensor and gripper of each arm.

    Attributes:
        sensor_thickness: F/T sensor body along the flange z axis [m]; its measuring frame
            ``arm{i}_ft_sensor`` is on its tool side.
        sensor_mass: F/T sensor mass [kg] (an ATI Delta is about 0.9 kg; we take 0.5).
        gripper_length: From the sensor's tool side to the grasp frame [m].
        gripper_mass: Gripper mass [kg].
    """

    sensor_thickness: float = 0.035
    sensor_mass: float = 0.5
    gripper_length: float = 0.12
    gripper_mass: float = 0.8


@dataclass(frozen=True)
class ObjectSpec:
    """The rigid object: a homogeneous rectangular block, body frame at its COM.

    Attributes:
        mass: [kg]. size: Block edges along its local (x, y, z) axes [m].
    """

    mass: float = 10.0
    size: tuple[float, float, float] = (0.25, 0.2, 0.5)

    def inertial(self) -> Inertial:
        a, b, c = self.size
        m = self.mass
        return Inertial(
            m,
            (0.0, 0.0, 0.0),
            (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12, 0.0, 0.0, 0.0),
        )


@dataclass(frozen=True)
class Mount:
    """Where an arm's base frame sits on the platform: position [m] and yaw [rad]
    in the platform frame, and which arm stands there (None: the system's ``arm``)."""

    xyz: tuple[float, float, float]
    yaw: float
    arm: ArmSpec | None = None


@dataclass(frozen=True)
class Grasp:
    """Placement of grasp frame ``object_grasp{i}`` in the object body frame.

    Attributes:
        xyz: [m]. rotation: 3x3 rotation matrix, row-major tuple of 9 values.
    """

    xyz: tuple[float, float, float]
    rotation: tuple[float, ...]


@dataclass(frozen=True)
class SystemSpec:
    """A whole mobile multi-arm system.

    Attributes:
        arm: The arm model of every mount that names none (:attr:`Mount.arm`); with mixed
            arms, the first mount's.
        mounts: One :class:`Mount` per arm (L = len(mounts)).
        grasps: One :class:`Grasp` per arm, on the object.
        object_xyz, object_rotation: Initial object pose in the platform frame [m] (COM)
            and its rotation (row-major 3x3).
        platform, gripper, obj: Part descriptions (a platform without a size gets a
            chassis sized for the mounts, :func:`chassis_size_for`).
        name: System name (used in the URDF).
        grasp: The grasp settings the system describes (rigid or compliant, stiffness and
            damping per grasp-frame axis; :mod:`mobicoop.model.grasp_settings`), None:
            none (the run's settings alone). Not part of the URDF.
    """

    arm: ArmSpec
    mounts: tuple[Mount, ...]
    grasps: tuple[Grasp, ...]
    object_xyz: tuple[float, float, float]
    object_rotation: tuple[float, ...]
    platform: PlatformSpec = field(default_factory=PlatformSpec)
    gripper: GripperSpec = field(default_factory=GripperSpec)
    obj: ObjectSpec = field(default_factory=ObjectSpec)
    name: str = "mobile_multi_arm"
    grasp: GraspSpec | None = None

    def __post_init__(self):
        if len(self.mounts) < 1:
            raise ModelError(f"a system needs at least one arm (L >= 1), got L = {len(self.mounts)}")
        if len(self.grasps) != len(self.mounts):
            raise ModelError(
                f"{len(self.mounts)} mounts but {len(self.grasps)} grasps: give one grasp per arm"
            )
        size = self.platform.size
        if size is None:
            size = chassis_size_for(self.mounts)
            object.__setattr__(self, "platform", replace(self.platform, size=size))
        if self.chassis_mass <= 0.0:
            raise ModelError(
                f"platform total_mass {self.platform.total_mass} kg is not more than its "
                f"pedestals and arm bases ({self.platform.total_mass - self.chassis_mass:.3f} kg)"
            )
        lx, ly, _ = size
        for i, m in enumerate(self.mounts, start=1):
            if abs(m.xyz[0]) > lx / 2 or abs(m.xyz[1]) > ly / 2:
                raise ModelError(
                    f"the pedestal of arm {i} at ({m.xyz[0]:.3f}, {m.xyz[1]:.3f}) m stands outside "
                    f"the {lx:.3f} x {ly:.3f} m chassis; enlarge platform.size or give "
                    "size=None (sized for the mounts)"
                )
        self.obj.inertial().validate("object")
        if self.grasp is not None and not isinstance(self.grasp, GraspSpec):
            raise ModelError(f"grasp must be a GraspSpec or None, got {type(self.grasp).__name__}")

    @property
    def n_arms(self) -> int:
        """L, the number of arms."""
        return len(self.mounts)

    @property
    def arms(self) -> tuple[ArmSpec, ...]:
        """The arm of each mount, (L,)."""
        return tuple(m.arm or self.arm for m in self.mounts)

    @property
    def arm_dofs(self) -> tuple[int, ...]:
        """n_i, the number of joints of each arm."""
        return tuple(a.dof for a in self.arms)

    @property
    def arm_label(self) -> str:
        """ "puma560" for uniform arms, "puma560+panda" for mixed ones (mount order)."""
        names = [a.name for a in self.arms]
        return names[0] if len(set(names)) == 1 else "+".join(names)

    @property
    def attached_mass(self) -> float:
        """Pedestals plus arm bases [kg] (rigid with the platform)."""
        return sum(self.platform.pedestal_mass + a.base.mass for a in self.arms)

    @property
    def chassis_mass(self) -> float:
        """Mass of the chassis box [kg]: the platform total minus pedestals and arm bases."""
        return self.platform.total_mass - self.attached_mass


def _rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _arm_list(arm, n_arms) -> tuple[ArmSpec, ...]:
    """The per-mount arm specs of ``default_spec``'s ``arm`` and ``n_arms`` arguments."""
    if isinstance(arm, str) and "," in arm:  # "puma560,panda": one name per mount
        arm = tuple(a.strip() for a in arm.split(","))
    if isinstance(arm, (str, ArmSpec)):
        if n_arms is None:
            n_arms = 2
        if isinstance(n_arms, bool) or not isinstance(n_arms, int) or not 1 <= n_arms <= MAX_ARMS:
            shown = repr(n_arms) if len(repr(n_arms)) <= 60 else repr(n_arms)[:57] + "..."
            raise ModelError(f"n_arms must be an integer L in [1, {MAX_ARMS}], got {shown}")
        spec = get_arm(arm) if isinstance(arm, str) else arm
        return (spec,) * n_arms
    try:
        arms = tuple(arm)
    except TypeError:
        raise ModelError(
            f"arm must be a name, an ArmSpec or a sequence of them, got {arm!r}; "
            f"valid names: {list(ARM_NAMES)}"
        ) from None
    if not arms:
        raise ModelError("a system needs at least one arm (L >= 1), got an empty arm list")
    if n_arms is not None and n_arms != len(arms):
        raise ModelError(
            f"n_arms = {n_arms!r} disagrees with the {len(arms)} arms given "
            f"({list(arms)!r}); give one or make them agree"
        )
    out = []
    for a in arms:
        if isinstance(a, ArmSpec):
            out.append(a)
        else:
            out.append(get_arm(a))
    return tuple(out)


def default_spec(
    arm: str | ArmSpec | Sequence[str | ArmSpec] = "puma560",
    n_arms: int | None = None,
    *,
    mount_radius: float | None = None,
    grasp_radius: float | None = None,
    object_drop: float | None = None,
    platform: PlatformSpec | None = None,
    obj: ObjectSpec | None = None,
) -> SystemSpec:
    """The standard layout: L arms on a circle facing one object above the platform centre.

    Args:
        arm: Arm name (see :data:`mobicoop.model.arms.ARM_NAMES`), an :class:`ArmSpec`, or one
            of those per mount (mixed arms, e.g. ``("puma560", "panda")`` or the string
            ``"puma560,panda"``).
        n_arms: L >= 1 (default 2, or the length of an ``arm`` sequence).
        mount_radius: Radius of the circle of arm bases [m]; default per arm: grasp radius
            + tool length (flange to grasp) + ``mount_reach_fraction`` (0.65 for the PUMA)
            x the arm's reach, which puts the flange that fraction of the reach from the
            shoulder axis.
        grasp_radius: Distance of each grasp point from the object centre [m]; default
            half the object's z edge.
        object_drop: Object centre below the shoulders [m] (default: each arm's
            ``object_drop``, 0.1 m for the PUMA). With mixed arms each pedestal is raised
            so that every arm sees the object at its own drop below its shoulder; the
            object is as high as the highest arm layout asks.
        platform: Default: :data:`PLATFORM_RULE` (40 kg, chassis sized for the mounts).
        obj: Default: :data:`OBJECT_RULE` (the arm's rated-payload block).
    """
    arms = _arm_list(arm, n_arms)
    n_arms = len(arms)
    if obj is None:
        lightest = min(arms, key=lambda a: a.object_mass)
        a_x, b_y, c_z = lightest.object_size
        if n_arms <= 2:
            obj = ObjectSpec(mass=lightest.object_mass, size=(a_x, b_y, c_z))
        else:
            r = max(c_z / 2, 0.045 * n_arms)
            obj = ObjectSpec(mass=lightest.object_mass, size=(2 * r, b_y, 2 * r))
    if grasp_radius is None:
        grasp_radius = obj.size[2] / 2
    gripper = GripperSpec()
    if mount_radius is None:
        radii = []
        for a in arms:
            tool = float(np.linalg.norm(a.flange_xyz)) + gripper.sensor_thickness + gripper.gripper_length
            radii.append(grasp_radius + tool + a.mount_reach_fraction * a.reach)
    else:
        radii = [mount_radius] * n_arms
    top = (platform or PlatformSpec()).top_height
    drops = [a.object_drop if object_drop is None else object_drop for a in arms]
    levels = [top + a.base_height + a.shoulder_height - dz for a, dz in zip(arms, drops, strict=True)]
    object_z = max(levels)
    R_obj = _rot_x(math.pi / 2)  # object local y up, local z along -y of the platform
    mounts, grasps = [], []
    for k, (a, rad) in enumerate(zip(arms, radii, strict=True)):
        az = math.pi / 2 - 2 * math.pi * k / n_arms
        radial = np.array([math.cos(az), math.sin(az), 0.0])
        base_z = top + a.base_height + (object_z - levels[k])  # pedestal raised to level
        mounts.append(
            Mount(
                tuple((rad * radial + [0, 0, base_z]).tolist()),
                az + math.pi + a.mount_yaw,
                None if a == arms[0] else a,
            )
        )
        # Grasp frame in platform axes: z approaches towards the centre, x points up.
        z = -radial
        x = np.array([0.0, 0.0, 1.0])
        y = np.cross(z, x)
        R_grasp_platform = np.column_stack([x, y, z])
        R_grasp_obj = R_obj.T @ R_grasp_platform
        p_obj = R_obj.T @ (grasp_radius * radial)
        grasps.append(Grasp(tuple(p_obj.tolist()), tuple(R_grasp_obj.ravel().tolist())))
    if platform is None:
        attached = sum(PlatformSpec().pedestal_mass + a.base.mass for a in arms)
        platform = PlatformSpec(total_mass=default_platform_mass(attached))
    names = [a.name for a in arms]
    label = names[0] if len(set(names)) == 1 else "_".join(names)
    name = f"mobile_{'dual' if n_arms == 2 else str(n_arms)}_{label}"
    return SystemSpec(
        arm=arms[0],
        mounts=tuple(mounts),
        grasps=tuple(grasps),
        object_xyz=(0.0, 0.0, object_z),
        object_rotation=tuple(R_obj.ravel().tolist()),
        platform=platform,
        obj=obj,
        name=name,
    )


def __getattr__(name: str):
    """``system_urdf`` and ``arm_urdf``, moved to :mod:`mobicoop.model.urdf_writer`, still
    resolve here (with a ``DeprecationWarning`` naming their place)."""
    return moved_name(__name__, name)
