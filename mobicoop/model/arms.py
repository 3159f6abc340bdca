"""Serial-arm descriptions: the PUMA 560 (Armstrong, Khatib & Burdick 1986), and any
serial arm read from a URDF (:meth:`ArmSpec.from_urdf`), among them the named arms of the
installed ``example-robot-data`` package.

An :class:`ArmSpec` is a chain of n revolute or prismatic joints (n = 6 for the PUMA and the
UR arms, 7 for the Franka Panda and the UFactory xArm 7), each with the placement of its
joint frame in the previous link's frame, its axis, limits and the inertia of the link it
moves; plus the placement of the wrist flange in the last link, the reflected motor + drive
inertias (Pinocchio ``armature``, which URDF cannot carry), the vendor's rated payload and
the default object sized for it.

Named arms (:data:`ARM_NAMES`), with their effort limits [N m] (from their URDF), rated
payload at the flange and default object (block edges along its local x, y, z [m]):

========  ===  ======================================  =======  ============================
name      n    efforts [N m]                           payload  default object
========  ===  ======================================  =======  ============================
puma560   6    97.6 186.4 89.4 24.2 20.1 21.3 (AKB)    2.5 kg   10 kg, 0.25 x 0.2 x 0.5 (the report's)
ur5       6    150 150 150 28 28 28                    5 kg     5 kg, 0.25 x 0.2 x 0.5
ur10      6    330 330 150 54 54 54                    10 kg    10 kg, 0.25 x 0.2 x 0.5
panda     7    87 87 87 87 12 12 12                    3 kg     3 kg, 0.2 x 0.15 x 0.4
xarm7     7    50 50 30 30 30 20 20                    3.5 kg   3 kg, 0.2 x 0.15 x 0.4
========  ===  ======================================  =======  ============================

The report's two PUMAs carry its 10 kg block, twice their catalogue rating. An object is
refused (:func:`mobicoop.model.system.build_system`) when its mass exceeds the sum of the arms'
:attr:`ArmSpec.capacity_kg` = max(rated payload, default object mass); the static joint
torques that hold it are :func:`mobicoop.model.system.holding_torques`. A light arm's default
object is its rated payload, so that two arms carry half of it each on top of the 1.3 kg
sensor and gripper.

Nothing downstream assumes PUMA numbers: the system generator, the controllers and the
simulator read everything from the spec.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cache
from importlib import metadata
from pathlib import Path
from typing import Any, cast

import numpy as np

from ..exceptions import ModelError
from .links import JOINT_KINDS, ArmJoint, Inertial, _Vec3
from .urdf_arm import MAX_URDF_BYTES, URDF_INERTIA_TOLERANCE  # noqa: F401 - re-exported

__all__ = [
    "Inertial",
    "ArmJoint",
    "ArmSpec",
    "puma560",
    "arm_from_example_robot_data",
    "JOINT_KINDS",
    "get_arm",
    "ARM_NAMES",
]


@dataclass(frozen=True)
class ArmSpec:
    """A serial arm of n joints, independent of where it is mounted.

    Attributes:
        name: Short name ("puma560", "ur5", "panda", ...).
        base: Inertia of the arm's fixed base link (rigidly attached to the platform).
        joints: The n revolute or prismatic joints from base to wrist.
        flange_xyz, flange_rpy: Wrist flange in the last link frame [m], [rad]; its z axis
            points out of the arm.
        armature: Motor + drive inertias reflected to the joints [kg m^2] (Pinocchio
            ``model.armature``), n values.
        link_radius: Radius of the primitive visual cylinders [m].
        ik_seed: Joint positions [rad or m] from which the grasp IK starts; for a redundant
            arm (n > 6) also the nominal posture the IK pulls towards in the null space.
        reach: Nominal reach from the shoulder to the flange [m], used to lay out mounts.
        shoulder_height: Height of the shoulder above the base frame [m] (for layout).
        base_height: Height of the base frame above the mounting surface [m] (pedestal).
        payload_kg: Vendor's rated payload at the flange [kg] (None: unknown). Documentation
            and default-object sizing only; holding is checked against the joint efforts.
        object_mass, object_size: Default object for this arm [kg], block edges [m] along
            its local (x, y, z); the grasps are at the ends of the local z edge.
        source: Where the numbers come from (URDF file and links, or a paper).
        mount_yaw: Yaw of the base frame [rad] from "x axis towards the object" (layout);
            pi for an arm that reaches its grasp leaning back over its base.
        object_drop: Height of the shoulder above the object centre [m] (layout).
        mount_reach_fraction: Horizontal distance from the shoulder axis to the flange at
            the initial grasp, as a fraction of ``reach`` (layout).
    """

    name: str
    base: Inertial
    joints: tuple[ArmJoint, ...]
    flange_xyz: tuple[float, float, float]
    flange_rpy: tuple[float, float, float]
    armature: tuple[float, ...]
    link_radius: float
    ik_seed: tuple[float, ...]
    reach: float
    shoulder_height: float
    base_height: float
    payload_kg: float | None = None
    object_mass: float = 10.0
    object_size: tuple[float, float, float] = (0.25, 0.2, 0.5)
    source: str = ""
    mount_yaw: float = 0.0
    object_drop: float = 0.1
    mount_reach_fraction: float = 0.65

    def __post_init__(self):
        n = len(self.joints)
        if n < 1 or len(self.armature) != n or len(self.ik_seed) != n:
            raise ModelError(
                f"arm {self.name!r}: needs n >= 1 joints and n armature values and an n-value "
                f"IK seed, got {n} joints, {len(self.armature)} armature values, "
                f"{len(self.ik_seed)} seed values"
            )
        self.base.validate(f"arm {self.name!r} base")
        for k, j in enumerate(self.joints, start=1):
            if j.kind not in JOINT_KINDS:
                raise ModelError(
                    f"arm {self.name!r} joint {k}: kind {j.kind!r} is not one of {list(JOINT_KINDS)}"
                )
            if not (j.lower < j.upper and j.velocity > 0 and j.effort > 0):
                raise ModelError(
                    f"arm {self.name!r} joint {k}: needs lower < upper and positive velocity and "
                    f"effort limits, got [{j.lower}, {j.upper}], {j.velocity}, {j.effort}"
                )
            j.link.validate(f"arm {self.name!r} link {k}")
        if any(a < 0 for a in self.armature):
            raise ModelError(f"arm {self.name!r}: armature must be >= 0, got {self.armature}")
        if not (self.object_mass > 0 and all(x > 0 for x in self.object_size)):
            raise ModelError(
                f"arm {self.name!r}: default object needs a positive mass and "
                f"edges, got {self.object_mass} kg, {self.object_size} m"
            )

    @property
    def dof(self) -> int:
        """n, the number of joints."""
        return len(self.joints)

    @property
    def capacity_kg(self) -> float:
        """Largest object share this arm is meant to carry [kg]: max(rated payload, default
        object mass). For the PUMA 560 that is the report's 10 kg block (its catalogue
        rating is 2.5 kg; the report's two PUMAs carry 10 kg between them)."""
        return max(self.payload_kg or 0.0, self.object_mass)

    @property
    def effort_limits(self) -> np.ndarray:
        """(n,) joint torque [N m] or force [N] limits, from the URDF."""
        return np.array([j.effort for j in self.joints])

    @property
    def velocity_limits(self) -> np.ndarray:
        """(n,) joint velocity limits [rad/s or m/s]."""
        return np.array([j.velocity for j in self.joints])

    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        base_link: str,
        tip_link: str,
        *,
        name: str | None = None,
        armature=None,
        ik_seed=None,
        reach: float | None = None,
        shoulder_height: float | None = None,
        base_height: float = 0.35,
        link_radius: float = 0.05,
        payload_kg: float | None = None,
        object_mass: float | None = None,
        object_size: tuple[float, float, float] | None = None,
        mount_yaw: float = 0.0,
        object_drop: float = 0.1,
        mount_reach_fraction: float = 0.65,
        tool_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> ArmSpec:
        """Any serial arm of a URDF: the joints on the path from ``base_link`` to ``tip_link``.

        Revolute and prismatic joints become the arm's joints (limits, velocity and effort
        from their ``<limit>``); fixed joints are merged: a fixed joint's origin is composed
        into the next moving joint's origin (or into the flange), and the inertia of every
        link rigidly attached to a moving link (on the path, or hanging off it through fixed
        joints) is added to that link's. Links beyond ``tip_link`` are left out (the system
        adds its own F/T sensor and gripper at the flange = ``tip_link``), and so are
        mechanisms moving on the fixed base (a robot's head on its torso: choose the torso
        as base link to take one arm of a humanoid or of TIAGo). Meshes are not
        used: the system draws primitive cylinders. Joint origins are taken verbatim when no
        fixed joint precedes them.

        Args:
            path: URDF file. base_link: The arm's fixed base link. tip_link: Its flange link.
            name: Arm name (default: the URDF robot name).
            armature: n reflected motor inertias [kg m^2] (default zeros: URDF has none).
            ik_seed: n joint positions for the grasp IK (default: 0 clipped 10 % inside the
                limits).
            reach: Shoulder-to-flange reach [m] (default: the largest first-joint-to-flange
                distance over 256 seeded random configurations inside the limits).
            shoulder_height: Height of the first joint's origin above the base frame [m]
                (default: read from the URDF).
            base_height: Pedestal height below the base frame [m].
            link_radius: Visual cylinder radius [m].
            payload_kg: Rated payload [kg] (documentation; sizes the default object).
            object_mass, object_size: Default object [kg], [m] (default: the rated payload
                if given, else 10 kg; the report's 0.25 x 0.2 x 0.5 m block).
            mount_yaw, object_drop, mount_reach_fraction: Layout, see :class:`ArmSpec`.
            tool_rpy: How the system's tool (sensor and gripper) sits on the flange: a
                rotation [rad] (URDF roll-pitch-yaw) composed after ``tip_link``, as an
                angle bracket would; the flange frame of the spec includes it.

        Raises:
            ModelError: unreadable file, unknown link, ``tip_link`` not below ``base_link``,
                a joint type other than revolute, prismatic or fixed on the path, a moving
                side branch on an arm link, a missing limit, or non-physical inertia.
        """
        from .urdf_arm import read_serial_arm

        path = Path(path)
        arm = read_serial_arm(path, base_link, tip_link, name, tool_rpy)
        spec_name = name or arm.robot_name or path.stem
        joints = arm.joints
        n = len(joints)
        lo = np.array([j.lower for j in joints])
        hi = np.array([j.upper for j in joints])
        if ik_seed is None:
            ik_seed = tuple(np.clip(0.0, lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo)).tolist())
        if shoulder_height is None:
            shoulder_height = float(joints[0].xyz[2])
        payload = None if payload_kg is None else float(payload_kg)
        spec = cls(
            name=spec_name,
            base=arm.base,
            joints=joints,
            flange_xyz=arm.flange_xyz,
            flange_rpy=arm.flange_rpy,
            armature=tuple(float(a) for a in (armature if armature is not None else [0.0] * n)),
            link_radius=link_radius,
            ik_seed=tuple(float(x) for x in ik_seed),
            reach=1.0 if reach is None else float(reach),
            shoulder_height=float(shoulder_height),
            base_height=float(base_height),
            payload_kg=payload,
            object_mass=float(
                object_mass if object_mass is not None else (payload if payload is not None else 10.0)
            ),
            object_size=cast(_Vec3, tuple(object_size)) if object_size is not None else (0.25, 0.2, 0.5),
            source=f"{path.name}: {base_link} -> {tip_link}",
            mount_yaw=float(mount_yaw),
            object_drop=float(object_drop),
            mount_reach_fraction=float(mount_reach_fraction),
        )
        if reach is None:
            spec = replace(spec, reach=_sampled_reach(spec))
        return spec


def _sampled_reach(arm: ArmSpec, samples: int = 256) -> float:
    """Largest first-joint-origin-to-flange distance [m] over seeded random configurations:
    the chain's placements composed with Pinocchio's SE(3) (each joint's origin, then its
    rotation exp(axis q) or translation axis q, then the flange)."""
    import pinocchio as pin

    def se3(xyz, rpy) -> pin.SE3:
        return pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.asarray(xyz, float))

    origins = [se3(j.xyz, j.rpy) for j in arm.joints]
    axes = [np.asarray(j.axis, float) for j in arm.joints]
    flange = se3(arm.flange_xyz, arm.flange_rpy)
    rng = np.random.default_rng(0)
    lo = np.array([j.lower for j in arm.joints])
    hi = np.array([j.upper for j in arm.joints])
    best = 0.0
    for _ in range(samples):
        q = rng.uniform(lo, hi)
        M = pin.SE3.Identity()
        first = None
        for j, o, ax, qk in zip(arm.joints, origins, axes, q, strict=True):
            M = M * o
            if first is None:
                first = M.translation.copy()
            if j.kind == "prismatic":
                M = M * pin.SE3(np.eye(3), ax * qk)
            else:
                M = M * pin.SE3(pin.exp3(ax * qk), np.zeros(3))
        d = (M * flange).translation - first
        best = max(best, float(np.linalg.norm(d)))
    return best


def _mdh_joint(alpha, a, d, lower, upper, velocity, effort, link) -> ArmJoint:
    """Joint frame of Craig's modified DH: T = Rx(alpha) Tx(a) Rz(theta) Tz(d).

    Rz(theta) and Tz(d) commute, so the fixed part Rx(alpha) Tx(a) Tz(d) is the URDF
    origin: xyz = (a, -d sin(alpha), d cos(alpha)), rpy = (alpha, 0, 0), axis z.
    """
    xyz = (a, -d * math.sin(alpha), d * math.cos(alpha))
    return ArmJoint(xyz, (alpha, 0.0, 0.0), (0.0, 0.0, 1.0), lower, upper, velocity, effort, link)


# PUMA 560 link-1 inertia. AKB (1986) give only Izz1 = 0.35 kg m^2 about the joint-1
# axis, no mass (irrelevant on a fixed base). We take the usually quoted 13 kg and
# model the link as a solid cylinder of that mass with Izz = 0.35: radius
# r = sqrt(2 Izz / m) = 0.232 m, length h = 0.5 m, so Ixx = Iyy = m (3 r^2 + h^2) / 12
# = 0.446 kg m^2; COM on the joint-1 axis at the frame-1 origin, as in the table.
_PUMA_M1 = 13.0
_PUMA_R1 = math.sqrt(2 * 0.35 / _PUMA_M1)
_PUMA_IXX1 = _PUMA_M1 * (3 * _PUMA_R1**2 + 0.5**2) / 12.0


def puma560() -> ArmSpec:
    """The PUMA 560, Armstrong-Khatib-Burdick 1986 modified-DH model (Corke ``mdl_puma560akb``).

    Link frames coincide with the MDH frames; ``base_link`` is MDH frame 0 (at shoulder
    height, on the joint-1 axis). Joint zeros and signs are the table's. Joint limits are
    the published PUMA 560 ranges (Unimation, as in Corke's ``qlim``): +-160, -225..45,
    -45..225, -110..170, +-100, +-266 deg. Armature: AKB reflected motor + drive inertias
    (1.14, 4.71, 0.83, 0.20, 0.179, 0.193) kg m^2. Efforts: the AKB motor torque ratings
    reflected to the joints (97.6, 186.4, 89.4, 24.2, 20.1, 21.3) N m. Rated payload 2.5 kg
    (Unimation's catalogue figure); default object the report's 10 kg block 0.25 x 0.2 x
    0.5 m, which two PUMAs hold within their efforts (joint 5 about 12 N m of 20.1 at rest).
    """
    deg = math.pi / 180.0
    pi2 = math.pi / 2

    def I(m, com, ixx, iyy, izz):  # noqa: E743 - principal inertia in frame-i axes
        return Inertial(m, com, (ixx, iyy, izz, 0.0, 0.0, 0.0))

    joints = (
        _mdh_joint(
            0.0,
            0.0,
            0.0,
            -160 * deg,
            160 * deg,
            5.0,
            97.6,
            I(_PUMA_M1, (0.0, 0.0, 0.0), _PUMA_IXX1, _PUMA_IXX1, 0.35),
        ),
        _mdh_joint(
            -pi2,
            0.0,
            0.2435,
            -225 * deg,
            45 * deg,
            5.0,
            186.4,
            I(17.4, (0.068, 0.006, -0.016), 0.13, 0.524, 0.539),
        ),
        _mdh_joint(
            0.0,
            0.4318,
            -0.0934,
            -45 * deg,
            225 * deg,
            5.0,
            89.4,
            I(4.8, (0.0, -0.070, 0.014), 0.066, 0.0125, 0.066),
        ),
        _mdh_joint(
            pi2,
            -0.0203,
            0.4331,
            -110 * deg,
            170 * deg,
            8.0,
            24.2,
            I(0.82, (0.0, 0.0, -0.019), 1.8e-3, 1.8e-3, 1.3e-3),
        ),
        _mdh_joint(
            -pi2, 0.0, 0.0, -100 * deg, 100 * deg, 8.0, 20.1, I(0.34, (0.0, 0.0, 0.0), 0.3e-3, 0.3e-3, 0.4e-3)
        ),
        _mdh_joint(
            pi2,
            0.0,
            0.0,
            -266 * deg,
            266 * deg,
            8.0,
            21.3,
            I(0.09, (0.0, 0.0, 0.032), 0.15e-3, 0.15e-3, 0.04e-3),
        ),
    )
    # Flange: 56.25 mm beyond the wrist centre along z6.
    return ArmSpec(
        name="puma560",
        # The fixed base column below the shoulder (part of the platform's 40 kg budget is
        # taken by the pedestal, see mobicoop.model.description).
        base=Inertial(2.0, (0.0, 0.0, -0.3), (0.06, 0.06, 0.02, 0.0, 0.0, 0.0)),
        joints=joints,
        flange_xyz=(0.0, 0.0, 0.05625),
        flange_rpy=(0.0, 0.0, 0.0),
        armature=(1.14, 4.71, 0.83, 0.20, 0.179, 0.193),
        link_radius=0.06,
        ik_seed=(-0.2, -0.8, 3.3, 0.0, -0.95, 0.0),
        reach=0.86,
        shoulder_height=0.0,
        base_height=0.672,
        payload_kg=2.5,
        object_mass=10.0,
        object_size=(0.25, 0.2, 0.5),
        source="Armstrong, Khatib & Burdick (ICRA 1986), modified DH; Corke mdl_puma560akb",
    )


def _erd_root() -> Path:
    """The installed ``example-robot-data`` robots folder (no network)."""
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError as exc:  # pragma: no cover - hard dependency
        raise ModelError("the package 'example-robot-data' is not installed") from exc
    # locate_file is typed as returning importlib's SimplePath protocol; a file-system
    # distribution returns a pathlib.Path.
    root = Path(cast(Path, dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))
    if not root.is_dir():  # pragma: no cover
        raise ModelError(f"example-robot-data robots folder not found at {root}")
    return root


# Arms from example-robot-data: URDF path, base and flange links, and what URDF cannot give
# (armature, IK seed, layout numbers, rated payload and default object). Armatures are our
# estimates of rotor inertia x gear ratio^2 (assumed, not published by the vendors): they
# only need to be plausible and positive. Rated payloads and reaches are the vendors'
# datasheet figures: UR5 5 kg / 850 mm, UR10 10 kg / 1300 mm, Franka Emika Panda 3 kg /
# 855 mm, UFactory xArm 7 3.5 kg / 700 mm.
_ERD_ARMS: dict[str, dict[str, Any]] = {
    "ur5": dict(
        urdf="ur_description/urdf/ur5_robot.urdf",
        base_link="base_link",
        tip_link="tool0",
        armature=(0.4, 0.4, 0.4, 0.1, 0.1, 0.1),
        ik_seed=(0.0, -1.2, 1.6, -0.4, 1.57, 0.0),
        reach=0.85,
        shoulder_height=0.089,
        base_height=0.35,
        link_radius=0.05,
        payload_kg=5.0,
        object_mass=5.0,
        object_size=(0.25, 0.2, 0.5),
    ),
    "ur10": dict(
        urdf="ur_description/urdf/ur10_robot.urdf",
        base_link="base_link",
        tip_link="tool0",
        armature=(1.0, 1.0, 1.0, 0.2, 0.2, 0.2),
        ik_seed=(0.0, -1.2, 1.6, -0.4, 1.57, 0.0),
        reach=1.2,
        shoulder_height=0.128,
        base_height=0.45,
        link_radius=0.065,
        payload_kg=10.0,
        object_mass=10.0,
        object_size=(0.25, 0.2, 0.5),
    ),
    # Franka Emika Panda (7 DOF). Flange = panda_link8 (107 mm beyond the joint-7 axis); the
    # Franka hand is replaced by the system's sensor and gripper, mounted on a 90 deg angle
    # bracket (tool_rpy pitch +pi/2) so that the flange points down, the Panda's working
    # posture, while the gripper approaches the object horizontally. (Straight on the
    # flange, joint 6's one-sided range [-0.0175, 3.75] rad leaves only contorted grasps.)
    "panda": dict(
        urdf="panda_description/urdf/panda.urdf",
        base_link="panda_link0",
        tip_link="panda_link8",
        tool_rpy=(0.0, math.pi / 2, 0.0),
        armature=(0.1,) * 7,
        ik_seed=(0.0, 0.68, 0.0, -1.75, 0.0, 2.43, 0.0),
        reach=0.855,
        shoulder_height=0.333,
        base_height=0.35,
        link_radius=0.05,
        payload_kg=3.0,
        object_mass=3.0,
        object_size=(0.2, 0.15, 0.4),
        object_drop=0.15,
    ),
    # UFactory xArm 7 (7 DOF). Flange = link_eef (on the joint-7 output face); tool on the
    # same 90 deg angle bracket as the Panda's.
    "xarm7": dict(
        urdf="xarm_description/urdf/xarm7.urdf",
        base_link="link_base",
        tip_link="link_eef",
        tool_rpy=(0.0, math.pi / 2, 0.0),
        armature=(0.1, 0.1, 0.1, 0.05, 0.05, 0.02, 0.02),
        ik_seed=(0.0, 0.47, 0.0, 0.85, 0.0, 0.38, 0.0),
        reach=0.7,
        shoulder_height=0.267,
        base_height=0.35,
        link_radius=0.045,
        payload_kg=3.5,
        object_mass=3.0,
        object_size=(0.2, 0.15, 0.4),
        object_drop=0.15,
    ),
}


def arm_from_example_robot_data(name: str) -> ArmSpec:
    """A named arm read from the installed ``example-robot-data`` files (no network).

    ``ur5``, ``ur10`` (6 DOF), ``panda`` (Franka Emika Panda, 7 DOF) and ``xarm7``
    (UFactory xArm 7, 7 DOF; example-robot-data ships no Kinova Gen3, its TIAGo arm comes
    inside the whole TIAGo robot), each read by :meth:`ArmSpec.from_urdf` between the base
    and flange links of :data:`_ERD_ARMS`.
    """
    if name not in _ERD_ARMS:
        raise ModelError(f"unknown arm {name!r}; valid choices: {list(ARM_NAMES)}")
    info = dict(_ERD_ARMS[name])
    path = _erd_root() / info.pop("urdf")
    return ArmSpec.from_urdf(path, info.pop("base_link"), info.pop("tip_link"), name=name, **info)


ARM_NAMES = ("puma560", *_ERD_ARMS)


def get_arm(name: str) -> ArmSpec:
    """The arm named ``name``: one of :data:`ARM_NAMES`."""
    if not isinstance(name, str):
        raise ModelError(f"an arm name must be a string, got {name!r}; valid choices: {list(ARM_NAMES)}")
    if name == "puma560":
        return puma560()
    if name in _ERD_ARMS:
        return _cached_erd_arm(name)
    raise ModelError(f"unknown arm {name!r}; valid choices: {list(ARM_NAMES)}")


@cache
def _cached_erd_arm(name: str) -> ArmSpec:
    return arm_from_example_robot_data(name)
