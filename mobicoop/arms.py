"""Six-DOF arm descriptions: the PUMA 560 (Armstrong, Khatib & Burdick 1986) and arms
read from ``example-robot-data``.

An :class:`ArmSpec` is a chain of six revolute joints, each with the placement of its
joint frame in the previous link's frame, its axis, limits and the inertia of the link
it moves; plus the placement of the wrist flange in the last link and the reflected
motor + drive inertias (Pinocchio ``armature``, which URDF cannot carry).

Nothing downstream assumes PUMA numbers: the system generator, the controllers and the
simulator read everything from the spec.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import numpy as np

from .exceptions import ModelError

__all__ = [
    "Inertial",
    "ArmJoint",
    "ArmSpec",
    "puma560",
    "arm_from_example_robot_data",
    "get_arm",
    "ARM_NAMES",
]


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
        eig = np.linalg.eigvalsh(self.matrix())
        if eig[0] <= 0.0:
            raise ModelError(f"{where}: inertia must be positive definite, eigenvalues {eig}")
        a, b, c = eig
        if a + b < c * (1.0 - 1e-9):
            raise ModelError(
                f"{where}: principal inertias {eig} violate the triangle inequality"
            )


@dataclass(frozen=True)
class ArmJoint:
    """One revolute joint and the link it moves.

    Attributes:
        xyz: Origin of the joint frame in the parent link frame [m].
        rpy: Orientation of the joint frame in the parent link frame (URDF roll-pitch-yaw) [rad].
        axis: Joint axis in the joint frame (unit vector).
        lower, upper: Position limits [rad].
        velocity: Velocity limit [rad/s]. effort: Torque limit [N m].
        link: Inertia of the moved link, in the joint frame.
    """

    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float
    upper: float
    velocity: float
    effort: float
    link: Inertial


@dataclass(frozen=True)
class ArmSpec:
    """A six-DOF arm, independent of where it is mounted.

    Attributes:
        name: Short name ("puma560", "ur5", ...).
        base: Inertia of the arm's fixed base link (rigidly attached to the platform).
        joints: The six revolute joints from base to wrist.
        flange_xyz, flange_rpy: Wrist flange in the last link frame [m], [rad]; its z axis
            points out of the arm.
        armature: Motor + drive inertias reflected to the joints [kg m^2] (Pinocchio
            ``model.armature``).
        link_radius: Radius of the primitive visual cylinders [m].
        ik_seed: Joint angles [rad] from which the grasp IK starts (elbow-up posture).
        reach: Nominal reach from the shoulder to the flange [m], used to lay out mounts.
        shoulder_height: Height of the shoulder above the base frame [m] (for layout).
        base_height: Height of the base frame above the mounting surface [m] (pedestal).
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

    def __post_init__(self):
        if len(self.joints) != 6 or len(self.armature) != 6 or len(self.ik_seed) != 6:
            raise ModelError(
                f"arm {self.name!r}: needs exactly 6 joints, 6 armature values and a "
                f"6-value IK seed, got {len(self.joints)}, {len(self.armature)}, "
                f"{len(self.ik_seed)}"
            )
        self.base.validate(f"arm {self.name!r} base")
        for k, j in enumerate(self.joints, start=1):
            j.link.validate(f"arm {self.name!r} link {k}")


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
    (1.14, 4.71, 0.83, 0.20, 0.179, 0.193) kg m^2.
    """
    deg = math.pi / 180.0
    pi2 = math.pi / 2

    def I(m, com, ixx, iyy, izz):  # noqa: E743 - principal inertia in frame-i axes
        return Inertial(m, com, (ixx, iyy, izz, 0.0, 0.0, 0.0))

    joints = (
        _mdh_joint(0.0, 0.0, 0.0, -160 * deg, 160 * deg, 5.0, 97.6,
                   I(_PUMA_M1, (0.0, 0.0, 0.0), _PUMA_IXX1, _PUMA_IXX1, 0.35)),
        _mdh_joint(-pi2, 0.0, 0.2435, -225 * deg, 45 * deg, 5.0, 186.4,
                   I(17.4, (0.068, 0.006, -0.016), 0.13, 0.524, 0.539)),
        _mdh_joint(0.0, 0.4318, -0.0934, -45 * deg, 225 * deg, 5.0, 89.4,
                   I(4.8, (0.0, -0.070, 0.014), 0.066, 0.0125, 0.066)),
        _mdh_joint(pi2, -0.0203, 0.4331, -110 * deg, 170 * deg, 8.0, 24.2,
                   I(0.82, (0.0, 0.0, -0.019), 1.8e-3, 1.8e-3, 1.3e-3)),
        _mdh_joint(-pi2, 0.0, 0.0, -100 * deg, 100 * deg, 8.0, 20.1,
                   I(0.34, (0.0, 0.0, 0.0), 0.3e-3, 0.3e-3, 0.4e-3)),
        _mdh_joint(pi2, 0.0, 0.0, -266 * deg, 266 * deg, 8.0, 21.3,
                   I(0.09, (0.0, 0.0, 0.032), 0.15e-3, 0.15e-3, 0.04e-3)),
    )
    # Flange: 56.25 mm beyond the wrist centre along z6.
    return ArmSpec(
        name="puma560",
        # The fixed base column below the shoulder (part of the platform's 40 kg budget is
        # taken by the pedestal, see mobicoop.description).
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
    )


def _erd_root() -> Path:
    """The installed ``example-robot-data`` robots folder (no network)."""
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError as exc:  # pragma: no cover - hard dependency
        raise ModelError("the package 'example-robot-data' is not installed") from exc
    root = Path(dist.locate_file("cmeel.prefix/share/example-robot-data/robots"))
    if not root.is_dir():  # pragma: no cover
        raise ModelError(f"example-robot-data robots folder not found at {root}")
    return root


# Arms from example-robot-data: URDF path, the six joints' names in order, the flange
# link, and what URDF cannot give (armature, IK seed, layout numbers). Armatures are our
# estimates of rotor inertia x gear ratio^2 for these harmonic-drive arms (assumed, not
# published by the vendor): they only need to be plausible and positive.
_ERD_ARMS = {
    "ur5": dict(
        urdf="ur_description/urdf/ur5_robot.urdf",
        joints=("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"),
        flange="tool0",
        armature=(0.4, 0.4, 0.4, 0.1, 0.1, 0.1),
        ik_seed=(0.0, -1.2, 1.6, -0.4, 1.57, 0.0),
        reach=0.85,
        shoulder_height=0.089,
        base_height=0.35,
        link_radius=0.05,
    ),
    "ur10": dict(
        urdf="ur_description/urdf/ur10_robot.urdf",
        joints=("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"),
        flange="tool0",
        armature=(1.0, 1.0, 1.0, 0.2, 0.2, 0.2),
        ik_seed=(0.0, -1.2, 1.6, -0.4, 1.57, 0.0),
        reach=1.2,
        shoulder_height=0.128,
        base_height=0.45,
        link_radius=0.065,
    ),
}


def _floats(text: str | None, n: int, default: float = 0.0) -> tuple[float, ...]:
    if text is None:
        return (default,) * n
    vals = tuple(float(x) for x in text.split())
    if len(vals) != n:
        raise ModelError(f"expected {n} numbers in URDF attribute, got {text!r}")
    return vals


def _compose(xyz1, rpy1, xyz2, rpy2):
    """Placement (xyz, rpy) of T1 * T2 for two URDF origins."""
    import pinocchio as pin

    def se3(xyz, rpy):
        return pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.asarray(xyz, float))

    M = se3(xyz1, rpy1) * se3(xyz2, rpy2)
    return tuple(M.translation.tolist()), tuple(pin.rpy.matrixToRpy(M.rotation).tolist())


def arm_from_example_robot_data(name: str) -> ArmSpec:
    """Read a 6-DOF arm from the installed ``example-robot-data`` files.

    The chain from the base link through the six named joints is read from the URDF;
    massless links are skipped, fixed joints between moving ones are folded into the next
    joint's origin. Meshes are not used: the system draws primitive cylinders.
    """
    if name not in _ERD_ARMS:
        raise ModelError(f"unknown arm {name!r}; valid choices: {sorted(ARM_NAMES)}")
    info = _ERD_ARMS[name]
    path = _erd_root() / info["urdf"]
    root = ET.parse(path).getroot()
    joints_xml = {j.get("name"): j for j in root.findall("joint")}
    links_xml = {lk.get("name"): lk for lk in root.findall("link")}
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}

    def inertial_of(link_name: str) -> Inertial:
        ine = links_xml[link_name].find("inertial")
        o = ine.find("origin")
        com = _floats(o.get("xyz") if o is not None else None, 3)
        rpy = _floats(o.get("rpy") if o is not None else None, 3)
        ii = ine.find("inertia").attrib
        Ic = np.array([
            [float(ii["ixx"]), float(ii["ixy"]), float(ii["ixz"])],
            [float(ii["ixy"]), float(ii["iyy"]), float(ii["iyz"])],
            [float(ii["ixz"]), float(ii["iyz"]), float(ii["izz"])],
        ])
        import pinocchio as pin

        R = pin.rpy.rpyToMatrix(*rpy)
        Il = R @ Ic @ R.T
        return Inertial(
            float(ine.find("mass").get("value")), com,
            (Il[0, 0], Il[1, 1], Il[2, 2], Il[0, 1], Il[0, 2], Il[1, 2]),
        )

    joints = []
    first_parent = joints_xml[info["joints"][0]].find("parent").get("link")
    for jn in info["joints"]:
        j = joints_xml[jn]
        o = j.find("origin")
        xyz = _floats(o.get("xyz"), 3)
        rpy = _floats(o.get("rpy"), 3)
        lim = j.find("limit")
        child = j.find("child").get("link")
        joints.append(ArmJoint(
            xyz, rpy, _floats(j.find("axis").get("xyz"), 3),
            float(lim.get("lower")), float(lim.get("upper")),
            float(lim.get("velocity")), float(lim.get("effort")),
            inertial_of(child),
        ))
    # Flange: the chain of fixed joints from the last moving link to the flange link.
    chain = []
    link = info["flange"]
    last = joints_xml[info["joints"][-1]].find("child").get("link")
    while link != last:
        j = by_child[link]
        o = j.find("origin")
        chain.append((_floats(o.get("xyz"), 3), _floats(o.get("rpy"), 3)))
        link = j.find("parent").get("link")
    xyz, rpy = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    for cxyz, crpy in reversed(chain):
        xyz, rpy = _compose(xyz, rpy, cxyz, crpy)
    return ArmSpec(
        name=name,
        base=inertial_of(first_parent),
        joints=tuple(joints),
        flange_xyz=xyz,
        flange_rpy=rpy,
        armature=info["armature"],
        link_radius=info["link_radius"],
        ik_seed=info["ik_seed"],
        reach=info["reach"],
        shoulder_height=info["shoulder_height"],
        base_height=info["base_height"],
    )


ARM_NAMES = ("puma560", *_ERD_ARMS)


def get_arm(name: str) -> ArmSpec:
    """The arm named ``name``: one of :data:`ARM_NAMES`."""
    if name == "puma560":
        return puma560()
    if name in _ERD_ARMS:
        return arm_from_example_robot_data(name)
    raise ModelError(f"unknown arm {name!r}; valid choices: {list(ARM_NAMES)}")
