"""A serial arm read from a URDF: the joints on the path from a base link to a tip link,
fixed joints merged into the moving ones, and every link rigidly attached to a moving link
lumped into its inertia (:meth:`mobicoop.model.arms.ArmSpec.from_urdf` builds the spec
from what :func:`read_serial_arm` returns).

Every malformed input is refused with a :class:`ModelError` that names the file, the
element and the value: a URDF is a tree, each path joint is revolute, prismatic or fixed
and carries a full ``<limit>``, each inertia is physical.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np

from ..exceptions import ModelError
from .links import JOINT_KINDS, ArmJoint, Inertial, _Vec3

__all__ = ["UrdfArm", "read_serial_arm", "MAX_URDF_BYTES", "URDF_INERTIA_TOLERANCE"]


@dataclass(frozen=True)
class UrdfArm:
    """What a URDF gives of a serial arm.

    Attributes:
        robot_name: The ``<robot name>`` (None when absent).
        base: Inertia of the base body (the base link and what is fixed to it), base frame.
        joints: The moving joints, base to tip, each with the inertia of its body.
        flange_xyz, flange_rpy: The flange (``tip_link``, then ``tool_rpy``) in the last
            moving link's frame [m], [rad].
    """

    robot_name: str | None
    base: Inertial
    joints: tuple[ArmJoint, ...]
    flange_xyz: _Vec3
    flange_rpy: _Vec3


def read_serial_arm(
    path: Path, base_link: str, tip_link: str, name: str | None, tool_rpy: tuple[float, float, float]
) -> UrdfArm:
    """The arm between ``base_link`` and ``tip_link`` of the URDF at ``path`` (see
    :meth:`~mobicoop.model.arms.ArmSpec.from_urdf` for the rules); ``name`` labels the
    bodies in error messages (default: the robot's name)."""
    root, links_xml, joints_xml = _read_tree(path, base_link, tip_link)
    by_child, children = _tree_maps(joints_xml, path)
    chain = _path_joints(by_child, base_link, tip_link, path)
    groups, joints_out, flange_chain = _bodies_along(chain, base_link, tip_link, path)
    spec_name = name or root.get("name") or path.stem
    lumps = _Lumps(links_xml, children, tip_link, {_link(j, "child") for j in chain} | {base_link}, path)
    base = lumps.inertial(groups[0], f"arm {spec_name!r} base {base_link!r}", on_base=True)
    joints = []
    for k, (j, before) in enumerate(joints_out, start=1):
        xyz, rpy, axis, (lower, upper, velocity, effort) = _joint_frame(j, before, path)
        body = lumps.inertial(groups[k], f"arm {spec_name!r} link {k} ({_link(j, 'child')!r})")
        joints.append(ArmJoint(xyz, rpy, axis, lower, upper, velocity, effort, body, j.get("type")))
    fxyz, frpy = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    for cxyz, crpy in flange_chain:
        fxyz, frpy = _compose(fxyz, frpy, cxyz, crpy)
    if any(a != 0.0 for a in tool_rpy):
        fxyz, frpy = _compose(fxyz, frpy, (0.0, 0.0, 0.0), tuple(float(a) for a in tool_rpy))
    return UrdfArm(root.get("name"), base, tuple(joints), cast(_Vec3, tuple(fxyz)), cast(_Vec3, tuple(frpy)))


def _read_tree(path: Path, base_link: str, tip_link: str):
    """(root element, links by name, joints) of a URDF whose joints name existing links and
    which has both the base and the tip link."""
    from .._reading import open_regular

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
                    f"joint {jname!r} in {path.name}: its <{end}> link {named!r} is not a <link> of the file"
                )
    for lk in (base_link, tip_link):
        if lk not in links_xml:
            names = sorted(links_xml)
            raise ModelError(
                f"no link {lk!r} in {path.name}; links: {names[:40]}{' ...' if len(names) > 40 else ''}"
            )
    return root, links_xml, joints_xml


def _tree_maps(joints_xml, path: Path):
    """(joint by child link, joints by parent link); a link that is the child of two joints
    is refused (a URDF is a tree)."""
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
    return by_child, children


def _path_joints(by_child, base_link: str, tip_link: str, path: Path) -> list:
    """The joints from ``base_link`` down to ``tip_link``, each of a supported type."""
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
    return chain


def _bodies_along(chain: list, base_link: str, tip_link: str, path: Path):
    """The bodies of the arm: the base, then one per moving joint. Each group lists the path
    links rigid with that body, with the fixed-joint origins from the body's own link to
    them; with the moving joints (each with the fixed origins just before it) and the fixed
    origins from the last moving link to the tip."""
    if not any(j.get("type") != "fixed" for j in chain):
        raise ModelError(
            f"no revolute or prismatic joint between {base_link!r} and {tip_link!r} in {path.name}"
        )
    groups: list[list] = [[(base_link, [])]]
    joints_out: list[tuple] = []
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
    return groups, joints_out, pending


class _Lumps:
    """The inertia of each body: its path links and every link fixed to them (mechanisms
    moving on the fixed base, a robot's head on its torso, are left out; a moving branch on
    an arm link is an error; what lies beyond the flange is not the arm's)."""

    def __init__(self, links_xml, children, tip_link: str, on_path: set[str], path: Path):
        self.links_xml, self.children, self.tip_link, self.path = links_xml, children, tip_link, path
        self.skip = on_path | {tip_link}
        self.seen: set[str] = set()

    def rigid_subtree(self, link_name: str, M: np.ndarray, on_base: bool) -> list:
        """(link, 4x4 placement) of link_name and every link fixed to it, off the path."""
        out = [(link_name, M)]
        if link_name == self.tip_link:
            return out
        if link_name in self.seen:
            raise ModelError(
                f"link {link_name!r} in {self.path.name} is reached twice through fixed joints (a "
                "cycle); a URDF is a tree"
            )
        self.seen.add(link_name)
        for cj in self.children.get(link_name, []):
            child = _link(cj, "child")
            if child in self.skip or (cj.get("type") != "fixed" and on_base):
                continue
            if cj.get("type") != "fixed":
                raise ModelError(
                    f"link {link_name!r} of the arm carries a moving side branch (joint "
                    f"{cj.get('name')!r}, type {cj.get('type')!r}) in {self.path.name}; choose "
                    "base and tip links of a serial chain"
                )
            out += self.rigid_subtree(child, M @ _origin_matrix(cj), on_base)
        return out

    def inertial(self, entries, where: str, on_base: bool = False) -> Inertial:
        """One :class:`~mobicoop.model.links.Inertial` of a body's group of links."""
        parts = []
        for lk, before in entries:
            M = np.eye(4)
            for o in before:
                M = M @ _matrix(*o)
            for sub, Msub in self.rigid_subtree(lk, M, on_base):
                ine = _urdf_inertial(self.links_xml[sub], f"link {sub!r} in {self.path.name}")
                if ine is not None and ine.mass > 0.0:  # massless (0 kg) links add nothing
                    parts.append((ine, Msub))
        return _combine(parts, where)


def _joint_frame(j, before: list, path: Path):
    """(xyz, rpy, axis, (lower, upper, velocity, effort)) of one moving joint: its origin
    composed with the fixed origins before it, its axis and its full ``<limit>``."""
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
            f"joint {j.get('name')!r} in {path.name} needs a <limit> with lower, upper, velocity and effort"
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
    return xyz, rpy, axis, tuple(limits)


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
    links, must then be positive definite (:meth:`~mobicoop.model.links.Inertial.validate`).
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
