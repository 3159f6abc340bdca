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
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from functools import cache
from importlib import metadata
from pathlib import Path
from typing import Any, cast

import numpy as np

from ..exceptions import ModelError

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
        from .._reading import open_regular

        path = Path(path)
        with open_regular(path, f"URDF {str(path)!r}", ModelError, MAX_URDF_BYTES) as f:
            try:
                root = ET.parse(f).getroot()
            except (OSError, ET.ParseError, RecursionError) as exc:
                raise ModelError(f"cannot read URDF {str(path)!r}: {exc}") from exc
        if root.tag != "robot":
            raise ModelError(f"URDF {str(path)!r}: the root element is <{root.tag}>, not <robot>")
        links_xml = {}
        for link_el in root.findall("link"):
            lname = _attr(link_el, "name")
            if lname in links_xml:
                raise ModelError(f"URDF {path.name}: two <link> elements are named {lname!r}")
            links_xml[lname] = link_el
        joints_xml = root.findall("joint")
        for j in joints_xml:
            jname = _attr(j, "name")
            for end in ("parent", "child"):
                named = _link(j, end)
                if named not in links_xml:
                    raise ModelError(
                        f"joint {jname!r} in {path.name}: its <{end}> link {named!r} is not a "
                        "<link> of the file"
                    )
        for lk in (base_link, tip_link):
            if lk not in links_xml:
                names = sorted(links_xml)
                raise ModelError(
                    f"no link {lk!r} in {path.name}; links: {names[:40]}{' ...' if len(names) > 40 else ''}"
                )
        by_child: dict[str, ET.Element] = {}
        for j in joints_xml:
            child = _link(j, "child")
            if child in by_child:
                raise ModelError(
                    f"link {child!r} in {path.name} is the child of two joints "
                    f"({by_child[child].get('name')!r} and {j.get('name')!r}); a URDF is a tree"
                )
            by_child[child] = j
        children: dict[str, list] = {}
        for j in joints_xml:
            children.setdefault(_link(j, "parent"), []).append(j)
        # Path from the tip up to the base.
        chain, link = [], tip_link
        visited = {tip_link}
        while link != base_link:
            up = by_child.get(link)
            if up is not None and _link(up, "parent") in visited:
                raise ModelError(
                    f"joint {up.get('name')!r} in {path.name} closes a cycle of joints through "
                    f"link {_link(up, 'parent')!r}; a URDF is a tree"
                )
            if up is None:
                raise ModelError(
                    f"tip link {tip_link!r} is not below base link {base_link!r} in "
                    f"{path.name}: its ancestors are {_ancestors(tip_link, by_child)}"
                )
            chain.append(up)
            link = _link(up, "parent")
            visited.add(link)
        chain.reverse()
        on_path = {_link(j, "child") for j in chain} | {base_link}
        for j in chain:
            kind = j.get("type")
            if kind not in (*JOINT_KINDS, "fixed"):
                raise ModelError(
                    f"joint {j.get('name')!r} between {base_link!r} and {tip_link!r} in "
                    f"{path.name} has type {kind!r}; supported: revolute, prismatic, fixed"
                )
            if j.find("mimic") is not None:
                raise ModelError(
                    f"joint {j.get('name')!r} in {path.name} mimics another "
                    "joint; mimic joints are not supported in an arm"
                )

        def rigid_subtree(link_name: str, M: np.ndarray, skip: set[str], on_base: bool):
            """(link, 4x4 placement) of link_name and every link fixed to it, not in skip.
            Mechanisms moving on the fixed base (a robot's head on its torso) are left out;
            a moving branch on an arm link is an error."""
            out = [(link_name, M)]
            if link_name == tip_link:  # what lies beyond the flange is not the arm's
                return out
            if link_name in seen:
                raise ModelError(
                    f"link {link_name!r} in {path.name} is reached twice through fixed joints (a "
                    "cycle); a URDF is a tree"
                )
            seen.add(link_name)
            for cj in children.get(link_name, []):
                child = _link(cj, "child")
                if child in skip:
                    continue
                if cj.get("type") != "fixed" and on_base:
                    continue
                if cj.get("type") != "fixed":
                    raise ModelError(
                        f"link {link_name!r} of the arm carries a moving side branch (joint "
                        f"{cj.get('name')!r}, type {cj.get('type')!r}) in {path.name}; choose "
                        "base and tip links of a serial chain"
                    )
                out += rigid_subtree(child, M @ _origin_matrix(cj), skip, on_base)
            return out

        moving = [j for j in chain if j.get("type") != "fixed"]
        if not moving:
            raise ModelError(
                f"no revolute or prismatic joint between {base_link!r} and {tip_link!r} in {path.name}"
            )
        # Bodies: the base, then one per moving joint. Each group lists the path links rigid
        # with that body, with the fixed-joint origins from the body's own link to them.
        groups: list[list] = [[(base_link, [])]]
        joints_out: list[tuple] = []  # (moving joint, fixed origins just before it)
        pending: list[tuple] = []
        for j in chain:
            child = _link(j, "child")
            if j.get("type") == "fixed":
                pending.append(_origin(j))
                groups[-1].append((child, list(pending)))
            else:
                joints_out.append((j, pending))
                groups.append([(child, [])])
                pending = []
        flange_chain = pending  # from the last moving link to the tip
        skip = on_path | {tip_link}

        seen: set[str] = set()

        def body_inertial(entries, where: str, on_base: bool = False) -> Inertial:
            parts = []
            for lk, before in entries:
                M = np.eye(4)
                for o in before:
                    M = M @ _matrix(*o)
                for sub, Msub in rigid_subtree(lk, M, skip, on_base):
                    ine = _urdf_inertial(links_xml[sub], f"link {sub!r} in {path.name}")
                    if ine is not None and ine.mass > 0.0:  # massless (0 kg) links add nothing
                        parts.append((ine, Msub))
            return _combine(parts, where)

        spec_name = name or root.get("name") or path.stem
        base = body_inertial(groups[0], f"arm {spec_name!r} base {base_link!r}", on_base=True)
        joints = []
        for k, (j, before) in enumerate(joints_out, start=1):
            o = _origin(j)
            if before:
                xyz, rpy = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
                for cxyz, crpy in [*before, o]:
                    xyz, rpy = _compose(xyz, rpy, cxyz, crpy)
            else:
                xyz, rpy = o
            lim = j.find("limit")
            if lim is None or any(lim.get(a) is None for a in ("lower", "upper", "velocity", "effort")):
                raise ModelError(
                    f"joint {j.get('name')!r} in {path.name} needs a <limit> with "
                    "lower, upper, velocity and effort"
                )
            limits = [
                _number(lim.get(a), f"joint {j.get('name')!r} <limit> {a}")
                for a in ("lower", "upper", "velocity", "effort")
            ]
            ax = j.find("axis")
            axis = (1.0, 0.0, 0.0)  # the URDF default axis
            if ax is not None and ax.get("xyz") is not None:
                axis = _floats3(ax.get("xyz"), f"joint {j.get('name')!r} <axis> xyz")
            if not np.linalg.norm(axis) > 0.0:
                raise ModelError(f"joint {j.get('name')!r} in {path.name}: <axis> xyz is zero")
            link_inertial = body_inertial(groups[k], f"arm {spec_name!r} link {k} ({_link(j, 'child')!r})")
            joints.append(
                ArmJoint(
                    xyz,
                    rpy,
                    axis,
                    limits[0],
                    limits[1],
                    limits[2],
                    limits[3],
                    link_inertial,
                    j.get("type"),
                )
            )
        fxyz, frpy = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        for cxyz, crpy in flange_chain:
            fxyz, frpy = _compose(fxyz, frpy, cxyz, crpy)
        if any(a != 0.0 for a in tool_rpy):
            fxyz, frpy = _compose(fxyz, frpy, (0.0, 0.0, 0.0), tuple(float(a) for a in tool_rpy))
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
            base=base,
            joints=tuple(joints),
            flange_xyz=cast(_Vec3, tuple(fxyz)),
            flange_rpy=cast(_Vec3, tuple(frpy)),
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


def _attr(el: ET.Element, key: str) -> str:
    """Attribute ``key`` of a URDF element that requires it; :class:`ModelError` naming the
    element and the attribute when it is missing."""
    value = el.get(key)
    if value is None:
        raise ModelError(f"URDF element <{el.tag}> lacks its required attribute {key!r}")
    return value


#: Most negative eigenvalue accepted in one URDF link's inertia tensor [kg m^2]: shipped
#: URDFs round tiny tensors (TIAGo's antenna links: -3.5e-8), which the sum over a body's
#: links absorbs; anything larger is a wrong tensor and refused.
URDF_INERTIA_TOLERANCE = 1e-6
#: Largest URDF file read [bytes].
MAX_URDF_BYTES = 50_000_000


def _link(joint: ET.Element, end: str) -> str:
    """The link named by a URDF joint's ``<parent>`` or ``<child>`` element (``end``);
    :class:`ModelError` naming the joint when the element or its ``link`` is missing."""
    el = joint.find(end)
    if el is None:
        raise ModelError(f"URDF joint {joint.get('name')!r} lacks its <{end}> element")
    return _attr(el, "link")


def _ancestors(link: str, by_child: dict) -> list[str]:
    out: list[str] = []
    while link in by_child and len(out) < 100:
        link = _link(by_child[link], "parent")
        out.append(link)
    return out


def _number(text, where: str) -> float:
    """A finite number of a URDF attribute; :class:`ModelError` naming it otherwise."""
    try:
        x = float(text)
    except (TypeError, ValueError):
        raise ModelError(f"URDF {where}: expected a number, got {str(text)[:60]!r}") from None
    if not math.isfinite(x):
        raise ModelError(f"URDF {where}: expected a finite number, got {str(text)[:60]!r}")
    return x


def _origin(j) -> tuple[_Vec3, _Vec3]:
    o = j.find("origin")
    if o is None:
        return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    where = f"joint {j.get('name')!r} <origin>"
    return _floats3(o.get("xyz"), f"{where} xyz"), _floats3(o.get("rpy"), f"{where} rpy")


def _matrix(xyz, rpy) -> np.ndarray:
    import pinocchio as pin

    M = np.eye(4)
    M[:3, :3] = pin.rpy.rpyToMatrix(*rpy)
    M[:3, 3] = xyz
    return M


def _origin_matrix(j) -> np.ndarray:
    return _matrix(*_origin(j))


def _urdf_inertial(link_el, where: str = "link") -> Inertial | None:
    """The link's inertia in the link frame (URDF inertial origin applied), or None.

    Refuses (:class:`ModelError` naming the link and the element) a missing ``<mass>`` or
    ``<inertia>``, a value that is not a finite number, a negative mass, and an inertia
    tensor that is not positive semi-definite, to :data:`URDF_INERTIA_TOLERANCE` (a point
    mass has a zero tensor; a massless
    link, 0 kg, adds nothing). The inertia of each body of the arm, the sum of its rigid
    links, must then be positive definite (:meth:`Inertial.validate`).
    """
    import pinocchio as pin

    ine = link_el.find("inertial")
    if ine is None:
        return None
    o = ine.find("origin")
    com = _floats3(o.get("xyz") if o is not None else None, f"{where} <inertial><origin> xyz")
    rpy = _floats3(o.get("rpy") if o is not None else None, f"{where} <inertial><origin> rpy")
    mass_el, inertia_el = ine.find("mass"), ine.find("inertia")
    for tag, el in (("mass", mass_el), ("inertia", inertia_el)):
        if el is None:
            raise ModelError(f"URDF {where}: <inertial> lacks its <{tag}> element")
    mass = _number(cast(ET.Element, mass_el).get("value"), f"{where} <mass> value")
    if mass < 0.0:
        raise ModelError(f"URDF {where}: <mass> value must be >= 0 kg, got {mass!r}")
    ii = {
        k: _number(cast(ET.Element, inertia_el).get(k), f"{where} <inertia> {k}")
        for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
    }
    Ic = np.array(
        [
            [ii["ixx"], ii["ixy"], ii["ixz"]],
            [ii["ixy"], ii["iyy"], ii["iyz"]],
            [ii["ixz"], ii["iyz"], ii["izz"]],
        ]
    )
    eig = np.linalg.eigvalsh(Ic)
    if eig[0] < -URDF_INERTIA_TOLERANCE:
        raise ModelError(
            f"URDF {where}: <inertia> is not positive semi-definite (eigenvalues "
            f"{np.array2string(eig, precision=3)}); a rigid body's is"
        )
    R = pin.rpy.rpyToMatrix(*rpy)
    Il = R @ Ic @ R.T
    return Inertial(mass, com, (Il[0, 0], Il[1, 1], Il[2, 2], Il[0, 1], Il[0, 2], Il[1, 2]))


def _combine(parts: list[tuple[Inertial, np.ndarray]], where: str) -> Inertial:
    """One Inertial of rigidly joined parts (each in a frame placed by a 4x4 in the body)."""
    if not parts:
        raise ModelError(f"{where}: no mass (every link of this body is massless)")
    if len(parts) == 1 and np.array_equal(parts[0][1], np.eye(4)):
        return parts[0][0]  # verbatim: no rounding
    m = sum(p.mass for p, _ in parts)
    coms = [M[:3, :3] @ np.asarray(p.com) + M[:3, 3] for p, M in parts]
    c = sum(p.mass * ck for (p, _), ck in zip(parts, coms, strict=True)) / m
    I = np.zeros((3, 3))  # noqa: E741 - inertia about the joint COM, body axes
    for (p, M), ck in zip(parts, coms, strict=True):
        d = ck - c
        I += M[:3, :3] @ p.matrix() @ M[:3, :3].T + p.mass * (d @ d * np.eye(3) - np.outer(d, d))
    return Inertial(
        float(m), cast(_Vec3, tuple(c.tolist())), (I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2])
    )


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


def _floats(text: str | None, n: int, default: float = 0.0, where: str = "attribute") -> tuple[float, ...]:
    if text is None:
        return (default,) * n
    try:
        vals = tuple(float(x) for x in text.split())
    except ValueError as exc:
        raise ModelError(f"URDF {where}: expected {n} numbers, got {text[:60]!r}") from exc
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise ModelError(f"URDF {where}: expected {n} finite numbers, got {text[:60]!r}")
    return vals


def _floats3(text: str | None, where: str = "attribute") -> _Vec3:
    """:func:`_floats` of 3 numbers (it checks the count)."""
    return cast(_Vec3, _floats(text, 3, where=where))


def _compose(xyz1, rpy1, xyz2, rpy2):
    """Placement (xyz, rpy) of T1 * T2 for two URDF origins."""
    import pinocchio as pin

    def se3(xyz, rpy):
        return pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.asarray(xyz, float))

    M = se3(xyz1, rpy1) * se3(xyz2, rpy2)
    return tuple(M.translation.tolist()), tuple(pin.rpy.matrixToRpy(M.rotation).tolist())
