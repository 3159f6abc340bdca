"""The URDF of a system description (:func:`system_urdf`) and of a bare arm
(:func:`arm_urdf`): links with their inertias and primitive shapes, joints with their
limits, every number written round-trip exact (:func:`fmt_number`).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from typing import TYPE_CHECKING

import numpy as np

from .arms import ArmSpec, get_arm
from .links import Inertial

if TYPE_CHECKING:
    from .description import GripperSpec, SystemSpec

__all__ = ["system_urdf", "arm_urdf", "fmt_number", "fmt_vector"]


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
            ET.SubElement(
                ine,
                "inertia",
                ixx=fmt_number(ixx),
                ixy=fmt_number(ixy),
                ixz=fmt_number(ixz),
                iyy=fmt_number(iyy),
                iyz=fmt_number(iyz),
                izz=fmt_number(izz),
            )
        for tag in ("visual", "collision"):
            for k, (geom, attrs, xyz, rpy) in enumerate(shapes):
                v = ET.SubElement(el, tag, name=f"{name}_{tag}{k}")
                ET.SubElement(v, "origin", xyz=fmt_vector(xyz), rpy=fmt_vector(rpy))
                g = ET.SubElement(v, "geometry")
                ET.SubElement(
                    g,
                    geom,
                    attrib={
                        a: (fmt_vector(b) if isinstance(b, tuple) else fmt_number(b))
                        for a, b in attrs.items()
                    },
                )
                if tag == "visual":
                    m = ET.SubElement(v, "material", name=color)
                    ET.SubElement(m, "color", rgba=_COLORS[color])
        return el

    def joint(self, name, jtype, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None, limit=None):
        el = ET.SubElement(self.robot, "joint", name=name, type=jtype)
        ET.SubElement(el, "origin", xyz=fmt_vector(xyz), rpy=fmt_vector(rpy))
        ET.SubElement(el, "parent", link=parent)
        ET.SubElement(el, "child", link=child)
        if axis is not None:
            ET.SubElement(el, "axis", xyz=fmt_vector(axis))
        if limit is not None:
            lo, hi, vel, eff = limit
            ET.SubElement(
                el,
                "limit",
                lower=fmt_number(lo),
                upper=fmt_number(hi),
                velocity=fmt_number(vel),
                effort=fmt_number(eff),
            )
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


def _add_arm(
    w: _UrdfWriter,
    arm: ArmSpec,
    prefix: str,
    parent: str | None,
    mount_xyz=(0, 0, 0),
    mount_yaw=0.0,
    gripper: GripperSpec | None = None,
):
    """Write one arm: base link, n links, and (with a gripper) flange, sensor, gripper, grasp."""
    r = arm.link_radius
    n = arm.dof
    base = f"{prefix}base_link"
    w.link(
        base,
        arm.base,
        [("cylinder", {"radius": 1.3 * r, "length": 0.1}, (0, 0, -0.05), (0, 0, 0))],
        color="dark",
    )
    if parent is not None:
        w.joint(f"{prefix}mount", "fixed", parent, base, mount_xyz, (0.0, 0.0, mount_yaw))
    prev = base
    for k, j in enumerate(arm.joints, start=1):
        nxt = np.array(arm.joints[k].xyz if k < n else arm.flange_xyz, float)
        ax = np.array(j.axis, float)
        shapes = [("cylinder", {"radius": 1.1 * r, "length": 2.2 * r}, (0, 0, 0), _z_to(ax))]
        shapes += _segment(nxt, r)
        w.link(f"{prefix}link{k}", j.link, shapes, color="orange" if k % 2 else "grey")
        w.joint(
            f"{prefix}joint{k}",
            j.kind,
            prev,
            f"{prefix}link{k}",
            j.xyz,
            j.rpy,
            j.axis,
            (j.lower, j.upper, j.velocity, j.effort),
        )
        prev = f"{prefix}link{k}"
    w.link(f"{prefix}flange")
    w.joint(f"{prefix}flange_joint", "fixed", prev, f"{prefix}flange", arm.flange_xyz, arm.flange_rpy)
    if gripper is None:
        return
    g = gripper
    t, rs = g.sensor_thickness, 0.04
    ms = g.sensor_mass
    w.link(
        f"{prefix}ft_sensor",
        Inertial(
            ms,
            (0, 0, -t / 2),
            (ms * (3 * rs**2 + t**2) / 12, ms * (3 * rs**2 + t**2) / 12, ms * rs**2 / 2, 0.0, 0.0, 0.0),
        ),
        [("cylinder", {"radius": rs, "length": t}, (0, 0, -t / 2), (0, 0, 0))],
        color="black",
    )
    w.joint(f"{prefix}ft_sensor_joint", "fixed", f"{prefix}flange", f"{prefix}ft_sensor", (0, 0, t))
    L, mg = g.gripper_length, g.gripper_mass
    bx, by = 0.06, 0.10
    w.link(
        f"{prefix}gripper",
        Inertial(
            mg,
            (0, 0, L / 2),
            (mg * (by**2 + L**2) / 12, mg * (bx**2 + L**2) / 12, mg * (bx**2 + by**2) / 12, 0.0, 0.0, 0.0),
        ),
        [
            ("box", {"size": (bx, by, L * 0.6)}, (0, 0, 0.3 * L), (0, 0, 0)),
            ("box", {"size": (bx, 0.015, L * 0.45)}, (0, by / 2 - 0.0075, 0.78 * L), (0, 0, 0)),
            ("box", {"size": (bx, 0.015, L * 0.45)}, (0, -by / 2 + 0.0075, 0.78 * L), (0, 0, 0)),
        ],
        color="dark",
    )
    w.joint(f"{prefix}gripper_joint", "fixed", f"{prefix}ft_sensor", f"{prefix}gripper")
    w.link(f"{prefix}grasp")
    w.joint(f"{prefix}grasp_joint", "fixed", f"{prefix}gripper", f"{prefix}grasp", (0, 0, L))


def arm_urdf(arm: ArmSpec | str = "puma560") -> str:
    """URDF of the bare arm (no gripper): ``base_link`` then ``link1`` ... ``link{n}``, ``flange``."""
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

    Joint order. URDF parsers (urdfdom, hence Pinocchio) visit a link's child joints in
    joint-name order, so the fixed joint from the platform to pedestal i is named
    ``arm{i}_pedestal_joint`` with i zero-padded to the width of L (``arm01_...`` for
    L >= 10, unpadded for L <= 9): the arms then come in index order in q and v for any L.
    Link and frame names (``arm{i}_grasp``, ``object_grasp{i}``, ...) are never padded.
    """
    w = _UrdfWriter(spec.name)
    w.link("world")
    p = spec.platform
    assert p.size is not None, "SystemSpec.__post_init__ sizes the chassis"
    lx, ly, lz = p.size
    mc = spec.chassis_mass
    chassis = Inertial(
        mc,
        (0.0, 0.0, p.top_height - lz / 2),
        (mc * (ly**2 + lz**2) / 12, mc * (lx**2 + lz**2) / 12, mc * (lx**2 + ly**2) / 12, 0.0, 0.0, 0.0),
    )
    w.link(
        "platform",
        chassis,
        [("box", {"size": (lx, ly, lz)}, (0, 0, p.top_height - lz / 2), (0, 0, 0))],
        color="blue",
    )
    w.joint("platform_joint", "planar", "world", "platform", axis=(0, 0, 1))
    width = len(str(spec.n_arms))
    for i, (m, arm) in enumerate(zip(spec.mounts, spec.arms, strict=True), start=1):
        h = m.xyz[2] - p.top_height  # pedestal height up to the arm base frame
        rp = 0.12
        mp = p.pedestal_mass
        w.link(
            f"arm{i}_pedestal",
            Inertial(
                mp,
                (0, 0, -h / 2),
                (mp * (3 * rp**2 + h**2) / 12, mp * (3 * rp**2 + h**2) / 12, mp * rp**2 / 2, 0.0, 0.0, 0.0),
            ),
            [("cylinder", {"radius": rp, "length": max(h - 0.1, 0.01)}, (0, 0, -h / 2 - 0.05), (0, 0, 0))],
            color="dark",
        )
        w.joint(
            f"arm{i:0{width}d}_pedestal_joint",
            "fixed",
            "platform",
            f"arm{i}_pedestal",
            m.xyz,
            (0.0, 0.0, m.yaw),
        )
        _add_arm(w, arm, f"arm{i}_", f"arm{i}_pedestal", (0, 0, 0), 0.0, spec.gripper)
    w.link(
        "object",
        spec.obj.inertial(),
        [("box", {"size": tuple(spec.obj.size)}, (0, 0, 0), (0, 0, 0))],
        color="wood",
    )
    w.joint("object_joint", "floating", "world", "object")
    for i, g in enumerate(spec.grasps, start=1):
        w.link(f"object_grasp{i}")
        R = np.array(g.rotation, float).reshape(3, 3)
        w.joint(f"object_grasp{i}_joint", "fixed", "object", f"object_grasp{i}", g.xyz, _rpy_of(R))
    return w.text()
