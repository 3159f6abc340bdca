"""Typed description of a mobile multi-arm system, and its URDF.

One :class:`SystemSpec` (arm, mounts, platform, gripper, object, grasps) generates both
shipped URDFs (``puma560.urdf`` and ``mobile_dual_puma560.urdf``) and any variant with L
arms of any :class:`~mobicoop.arms.ArmSpec`.

Layout of the default system (:func:`default_spec`), and why:

* The platform is a planar joint (x, y, yaw) from the world; everything rigidly attached
  to it (chassis, pedestals, the arms' fixed bases, the mounting plates) totals
  ``platform.total_mass`` = 40 kg (the report's platform).
* The L arms stand on a circle of radius ``mount_radius`` around the platform centre,
  arm k at azimuth 90 deg - 360 deg (k-1)/L (for L = 2: arm 1 on the +y side, arm 2 on the
  -y side), each facing the centre. The object sits above the centre and each gripper
  holds it from outside, approaching horizontally towards the centre.
* Horizontal shoulder-to-grasp distance ``mount_radius - grasp_radius`` = 0.45 m for
  the PUMA (about half its reach) and the object 0.15 m below the shoulder: the elbow is
  well bent (far from the outstretched singularity), the wrist centre stays about 0.25 m
  from the joint-1 axis (far from the shoulder singularity), and joint 5 is bent (far from
  the wrist singularity). This leaves room for +-0.15 m and +-0.3 rad of object motion
  relative to the platform, checked along the paper scenario by IK.
* The object's body frame is turned by Rx(+90 deg) from the platform: its local y axis
  points up and its long axis (local z) lies along -y of the platform. At the start the
  Z-X-Z Euler angles of the object are then (0, 90 deg, 0), far from the Euler
  singularity at gamma = 0 (see ``NOTES.md``, erratum 1).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

from .arms import ArmSpec, Inertial, get_arm
from .exceptions import ModelError

__all__ = [
    "PlatformSpec",
    "GripperSpec",
    "ObjectSpec",
    "Mount",
    "Grasp",
    "SystemSpec",
    "default_spec",
    "system_urdf",
    "arm_urdf",
]


@dataclass(frozen=True)
class PlatformSpec:
    """The mobile platform (3-DOF planar base).

    Attributes:
        total_mass: Mass of everything rigidly attached to the platform joint [kg]
            (chassis + pedestals + arm bases); the chassis takes what the rest leaves.
        size: Chassis box (length x, width y, height z) [m].
        top_height: Height of the chassis top above the floor [m].
        pedestal_mass: Mass of each arm pedestal [kg].
    """

    total_mass: float = 40.0
    size: tuple[float, float, float] = (1.0, 1.7, 0.25)
    top_height: float = 0.35
    pedestal_mass: float = 3.0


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
        return Inertial(m, (0.0, 0.0, 0.0),
                        (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12,
                         m * (a * a + b * b) / 12, 0.0, 0.0, 0.0))


@dataclass(frozen=True)
class Mount:
    """Where an arm's base frame sits on the platform: position [m] and yaw [rad]
    in the platform frame."""

    xyz: tuple[float, float, float]
    yaw: float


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
        arm: The arm model used for every arm.
        mounts: One :class:`Mount` per arm (L = len(mounts)).
        grasps: One :class:`Grasp` per arm, on the object.
        object_xyz, object_rotation: Initial object pose in the platform frame [m] (COM)
            and its rotation (row-major 3x3).
        platform, gripper, obj: Part descriptions.
        name: System name (used in the URDF).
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

    def __post_init__(self):
        if len(self.mounts) < 1:
            raise ModelError(f"a system needs at least one arm (L >= 1), got L = {len(self.mounts)}")
        if len(self.grasps) != len(self.mounts):
            raise ModelError(
                f"{len(self.mounts)} mounts but {len(self.grasps)} grasps: give one grasp per arm"
            )
        if self.chassis_mass <= 0.0:
            raise ModelError(
                f"platform total_mass {self.platform.total_mass} kg is less than its "
                f"pedestals and arm bases ({self.platform.total_mass - self.chassis_mass:.3f} kg)"
            )
        self.obj.inertial().validate("object")

    @property
    def n_arms(self) -> int:
        """L, the number of arms."""
        return len(self.mounts)

    @property
    def chassis_mass(self) -> float:
        """Mass of the chassis box [kg]: the platform total minus pedestals and arm bases."""
        per_arm = self.platform.pedestal_mass + self.arm.base.mass
        return self.platform.total_mass - self.n_arms * per_arm


def _rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_z(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def default_spec(
    arm: str | ArmSpec = "puma560",
    n_arms: int = 2,
    *,
    mount_radius: float | None = None,
    grasp_radius: float | None = None,
    object_drop: float = 0.1,
    platform: PlatformSpec | None = None,
    obj: ObjectSpec | None = None,
) -> SystemSpec:
    """The standard layout: L arms on a circle facing one object above the platform centre.

    Args:
        arm: Arm name (see :data:`mobicoop.arms.ARM_NAMES`) or an :class:`ArmSpec`.
        n_arms: L >= 1.
        mount_radius: Radius of the circle of arm bases [m]; default: grasp radius + tool
            length (flange to grasp) + 0.65 x the arm's reach, which puts the wrist centre
            0.65 reach from the shoulder axis.
        grasp_radius: Distance of each grasp point from the object centre [m]; default
            half the block length for L <= 2, else 0.25 m (a square block 2r x 2r).
        object_drop: Object centre below the shoulders [m].
    """
    if isinstance(n_arms, bool) or not isinstance(n_arms, int) or n_arms < 1:
        raise ModelError(f"n_arms must be an integer L >= 1, got {n_arms!r}")
    arm_spec = get_arm(arm) if isinstance(arm, str) else arm
    custom_platform = platform is not None
    platform = platform or PlatformSpec()
    if obj is None:
        if n_arms <= 2:
            obj = ObjectSpec()
        else:
            r = max(0.25, 0.045 * n_arms)
            obj = ObjectSpec(mass=10.0, size=(2 * r, 0.2, 2 * r))
    if grasp_radius is None:
        grasp_radius = obj.size[2] / 2
    if mount_radius is None:
        gripper = GripperSpec()
        tool = (float(np.linalg.norm(arm_spec.flange_xyz)) + gripper.sensor_thickness
                + gripper.gripper_length)
        mount_radius = grasp_radius + tool + 0.65 * arm_spec.reach
    if not custom_platform:  # size the chassis for the mounts
        side = 2 * mount_radius + 0.4
        size = (1.0, 2 * mount_radius + 0.3, platform.size[2]) if n_arms <= 2 else (side, side,
                                                                                   platform.size[2])
        # 40 kg for the report's two arms; 20 kg per arm for larger systems.
        mass = platform.total_mass if n_arms <= 2 else 20.0 * n_arms
        platform = PlatformSpec(mass, size, platform.top_height, platform.pedestal_mass)
    base_z = platform.top_height + arm_spec.base_height
    shoulder_z = base_z + arm_spec.shoulder_height
    R_obj = _rot_x(math.pi / 2)  # object local y up, local z along -y of the platform
    mounts, grasps = [], []
    for k in range(n_arms):
        az = math.pi / 2 - 2 * math.pi * k / n_arms
        radial = np.array([math.cos(az), math.sin(az), 0.0])
        mounts.append(Mount(tuple((mount_radius * radial + [0, 0, base_z]).tolist()), az + math.pi))
        # Grasp frame in platform axes: z approaches towards the centre, x points up.
        z = -radial
        x = np.array([0.0, 0.0, 1.0])
        y = np.cross(z, x)
        R_grasp_platform = np.column_stack([x, y, z])
        R_grasp_obj = R_obj.T @ R_grasp_platform
        p_obj = R_obj.T @ (grasp_radius * radial)
        grasps.append(Grasp(tuple(p_obj.tolist()), tuple(R_grasp_obj.ravel().tolist())))
    name = f"mobile_{'dual' if n_arms == 2 else str(n_arms)}_{arm_spec.name}"
    return SystemSpec(
        arm=arm_spec,
        mounts=tuple(mounts),
        grasps=tuple(grasps),
        object_xyz=(0.0, 0.0, shoulder_z - object_drop),
        object_rotation=tuple(R_obj.ravel().tolist()),
        platform=platform,
        obj=obj,
        name=name,
    )


# ----------------------------------------------------------------------------- URDF


def fmt_number(x: float) -> str:
    """A float for XML model files: round-trip exact (17 digits), |x| < 1e-15 written as 0."""
    x = float(x)
    if abs(x) < 1e-15:
        x = 0.0
    return f"{x:.17g}"


def fmt_vector(v) -> str:
    """Space-separated :func:`fmt_number` of every entry (arrays are flattened)."""
    return " ".join(fmt_number(x) for x in np.asarray(v, float).ravel())


def _rpy_of(R: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw of a rotation matrix (R = Rz(y) Ry(p) Rx(r))."""
    R = np.asarray(R, float)
    p = math.asin(max(-1.0, min(1.0, -R[2, 0])))
    if abs(math.cos(p)) > 1e-9:
        r = math.atan2(R[2, 1], R[2, 2])
        y = math.atan2(R[1, 0], R[0, 0])
    else:  # gimbal lock: put everything in yaw
        r = 0.0
        y = math.atan2(-R[0, 1], R[1, 1])
    return r, p, y


def _z_to(d: np.ndarray) -> tuple[float, float, float]:
    """rpy of a rotation taking the z axis onto direction d."""
    d = d / np.linalg.norm(d)
    z = np.array([0.0, 0.0, 1.0])
    c = float(z @ d)
    if c > 1 - 1e-12:
        return (0.0, 0.0, 0.0)
    if c < -1 + 1e-12:
        return (math.pi, 0.0, 0.0)
    axis = np.cross(z, d)
    s = np.linalg.norm(axis)
    k = axis / s
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    ang = math.atan2(s, c)
    R = np.eye(3) + math.sin(ang) * K + (1 - math.cos(ang)) * K @ K
    return _rpy_of(R)


class _UrdfWriter:
    """Small helper that accumulates links and joints into an ElementTree robot."""

    def __init__(self, name: str):
        self.robot = ET.Element("robot", name=name)

    def link(self, name, inertial: Inertial | None = None, shapes=(), color="grey"):
        el = ET.SubElement(self.robot, "link", name=name)
        if inertial is not None:
            ine = ET.SubElement(el, "inertial")
            ET.SubElement(ine, "origin", xyz=fmt_vector(inertial.com), rpy="0 0 0")
            ET.SubElement(ine, "mass", value=fmt_number(inertial.mass))
            ixx, iyy, izz, ixy, ixz, iyz = inertial.inertia
            ET.SubElement(ine, "inertia", ixx=fmt_number(ixx), ixy=fmt_number(ixy), ixz=fmt_number(ixz),
                          iyy=fmt_number(iyy), iyz=fmt_number(iyz), izz=fmt_number(izz))
        for tag in ("visual", "collision"):
            for k, (geom, attrs, xyz, rpy) in enumerate(shapes):
                v = ET.SubElement(el, tag, name=f"{name}_{tag}{k}")
                ET.SubElement(v, "origin", xyz=fmt_vector(xyz), rpy=fmt_vector(rpy))
                g = ET.SubElement(v, "geometry")
                ET.SubElement(g, geom, **{a: (fmt_vector(b) if isinstance(b, tuple) else fmt_number(b))
                                          for a, b in attrs.items()})
                if tag == "visual":
                    m = ET.SubElement(v, "material", name=color)
                    ET.SubElement(m, "color", rgba=_COLORS[color])
        return el

    def joint(self, name, jtype, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None,
              limit=None):
        el = ET.SubElement(self.robot, "joint", name=name, type=jtype)
        ET.SubElement(el, "origin", xyz=fmt_vector(xyz), rpy=fmt_vector(rpy))
        ET.SubElement(el, "parent", link=parent)
        ET.SubElement(el, "child", link=child)
        if axis is not None:
            ET.SubElement(el, "axis", xyz=fmt_vector(axis))
        if limit is not None:
            lo, hi, vel, eff = limit
            ET.SubElement(el, "limit", lower=fmt_number(lo), upper=fmt_number(hi), velocity=fmt_number(vel),
                          effort=fmt_number(eff))
        return el

    def text(self) -> str:
        ET.indent(self.robot, space="  ")
        return '<?xml version="1.0"?>\n' + ET.tostring(self.robot, encoding="unicode") + "\n"


_COLORS = {
    "grey": "0.6 0.6 0.62 1",
    "dark": "0.25 0.25 0.28 1",
    "orange": "0.95 0.55 0.1 1",
    "blue": "0.2 0.35 0.75 1",
    "wood": "0.72 0.52 0.3 1",
    "black": "0.1 0.1 0.1 1",
}


def _segment(p: np.ndarray, radius: float):
    """A cylinder from the link origin to point p (link frame), or nothing if too short."""
    length = float(np.linalg.norm(p))
    if length < 1e-3:
        return []
    return [("cylinder", {"radius": radius, "length": length}, tuple((p / 2).tolist()), _z_to(p))]


def _add_arm(w: _UrdfWriter, arm: ArmSpec, prefix: str, parent: str | None,
             mount_xyz=(0, 0, 0), mount_yaw=0.0, gripper: GripperSpec | None = None):
    """Write one arm: base link, six links, and (with a gripper) flange, sensor, gripper, grasp."""
    r = arm.link_radius
    base = f"{prefix}base_link"
    w.link(base, arm.base, [("cylinder", {"radius": 1.3 * r, "length": 0.1}, (0, 0, -0.05),
                             (0, 0, 0))], color="dark")
    if parent is not None:
        w.joint(f"{prefix}mount", "fixed", parent, base, mount_xyz, (0.0, 0.0, mount_yaw))
    prev = base
    for k, j in enumerate(arm.joints, start=1):
        nxt = np.array(arm.joints[k].xyz if k < 6 else arm.flange_xyz, float)
        ax = np.array(j.axis, float)
        shapes = [("cylinder", {"radius": 1.1 * r, "length": 2.2 * r}, (0, 0, 0), _z_to(ax))]
        shapes += _segment(nxt, r)
        w.link(f"{prefix}link{k}", j.link, shapes, color="orange" if k % 2 else "grey")
        w.joint(f"{prefix}joint{k}", "revolute", prev, f"{prefix}link{k}", j.xyz, j.rpy, j.axis,
                (j.lower, j.upper, j.velocity, j.effort))
        prev = f"{prefix}link{k}"
    w.link(f"{prefix}flange")
    w.joint(f"{prefix}flange_joint", "fixed", prev, f"{prefix}flange", arm.flange_xyz,
            arm.flange_rpy)
    if gripper is None:
        return
    g = gripper
    t, rs = g.sensor_thickness, 0.04
    ms = g.sensor_mass
    w.link(f"{prefix}ft_sensor",
           Inertial(ms, (0, 0, -t / 2),
                    (ms * (3 * rs**2 + t**2) / 12, ms * (3 * rs**2 + t**2) / 12, ms * rs**2 / 2,
                     0.0, 0.0, 0.0)),
           [("cylinder", {"radius": rs, "length": t}, (0, 0, -t / 2), (0, 0, 0))], color="black")
    w.joint(f"{prefix}ft_sensor_joint", "fixed", f"{prefix}flange", f"{prefix}ft_sensor",
            (0, 0, t))
    L, mg = g.gripper_length, g.gripper_mass
    bx, by = 0.06, 0.10
    w.link(f"{prefix}gripper",
           Inertial(mg, (0, 0, L / 2),
                    (mg * (by**2 + L**2) / 12, mg * (bx**2 + L**2) / 12, mg * (bx**2 + by**2) / 12,
                     0.0, 0.0, 0.0)),
           [("box", {"size": (bx, by, L * 0.6)}, (0, 0, 0.3 * L), (0, 0, 0)),
            ("box", {"size": (bx, 0.015, L * 0.45)}, (0, by / 2 - 0.0075, 0.78 * L), (0, 0, 0)),
            ("box", {"size": (bx, 0.015, L * 0.45)}, (0, -by / 2 + 0.0075, 0.78 * L), (0, 0, 0))],
           color="dark")
    w.joint(f"{prefix}gripper_joint", "fixed", f"{prefix}ft_sensor", f"{prefix}gripper")
    w.link(f"{prefix}grasp")
    w.joint(f"{prefix}grasp_joint", "fixed", f"{prefix}gripper", f"{prefix}grasp", (0, 0, L))


def arm_urdf(arm: ArmSpec | str = "puma560") -> str:
    """URDF of the bare arm (no gripper): ``base_link`` then ``link1`` ... ``link6``."""
    arm = get_arm(arm) if isinstance(arm, str) else arm
    w = _UrdfWriter(arm.name)
    _add_arm(w, arm, "", None)
    return w.text()


def system_urdf(spec: SystemSpec) -> str:
    """URDF of the whole system.

    Tree: ``world`` -planar-> ``platform`` (chassis; pedestals and arm bases fixed to it)
    -> arms ``arm{i}_*`` with flange, ``arm{i}_ft_sensor``, ``arm{i}_gripper`` and the
    grasp frame ``arm{i}_grasp``; and ``world`` -floating-> ``object`` with fixed frames
    ``object_grasp{i}``. The floating joint sits at the world origin, so the object's q
    is its world pose; the platform joint likewise.
    """
    w = _UrdfWriter(spec.name)
    w.link("world")
    p = spec.platform
    lx, ly, lz = p.size
    mc = spec.chassis_mass
    chassis = Inertial(mc, (0.0, 0.0, p.top_height - lz / 2),
                       (mc * (ly**2 + lz**2) / 12, mc * (lx**2 + lz**2) / 12,
                        mc * (lx**2 + ly**2) / 12, 0.0, 0.0, 0.0))
    w.link("platform", chassis,
           [("box", {"size": (lx, ly, lz)}, (0, 0, p.top_height - lz / 2), (0, 0, 0))],
           color="blue")
    w.joint("platform_joint", "planar", "world", "platform", axis=(0, 0, 1))
    for i, m in enumerate(spec.mounts, start=1):
        h = m.xyz[2] - p.top_height  # pedestal height up to the arm base frame
        rp = 0.12
        mp = p.pedestal_mass
        w.link(f"arm{i}_pedestal",
               Inertial(mp, (0, 0, -h / 2), (mp * (3 * rp**2 + h**2) / 12,
                                             mp * (3 * rp**2 + h**2) / 12, mp * rp**2 / 2,
                                             0.0, 0.0, 0.0)),
               [("cylinder", {"radius": rp, "length": max(h - 0.1, 0.01)},
                 (0, 0, -h / 2 - 0.05), (0, 0, 0))], color="dark")
        w.joint(f"arm{i}_pedestal_joint", "fixed", "platform", f"arm{i}_pedestal", m.xyz,
                (0.0, 0.0, m.yaw))
        _add_arm(w, spec.arm, f"arm{i}_", f"arm{i}_pedestal", (0, 0, 0), 0.0, spec.gripper)
    w.link("object", spec.obj.inertial(),
           [("box", {"size": tuple(spec.obj.size)}, (0, 0, 0), (0, 0, 0))], color="wood")
    w.joint("object_joint", "floating", "world", "object")
    for i, g in enumerate(spec.grasps, start=1):
        w.link(f"object_grasp{i}")
        R = np.array(g.rotation, float).reshape(3, 3)
        w.joint(f"object_grasp{i}_joint", "fixed", "object", f"object_grasp{i}", g.xyz,
                _rpy_of(R))
    return w.text()
