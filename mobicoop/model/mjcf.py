"""Export a :class:`~mobicoop.model.system.System` to MuJoCo (MJCF), and map states and forces.

The MJCF is written from the Pinocchio model itself (not the URDF), so that both engines
see the same rigid bodies:

* one MuJoCo body per Pinocchio joint, placed at ``model.jointPlacements[j]`` in its parent
  joint's body, carrying the joint's merged inertia ``model.inertias[j]`` (every fixed link
  folded in: mass, COM lever, full inertia about the COM, joint-frame axes);
* the planar platform joint as slide x, slide y, hinge z (in that order: MuJoCo composes
  them as T(x, y) R_z(theta), Pinocchio's planar placement); each 1-DOF revolute or
  prismatic joint as one hinge or slide with ``armature`` from ``model.armature``; the
  free-flyer object as a MuJoCo free joint;
* a site at every ``arm{i}_grasp`` and ``object_grasp{i}`` frame, and one ``weld``
  equality per grasp between the two sites (site semantics: the constraint is that the
  two site frames coincide, which the initial configuration ``system.q0`` satisfies by
  construction, to the IK tolerance; relpose is not used);
* primitive visual geoms from the URDF ``<visual>`` elements (``contype = conaffinity =
  0``, no contacts, no mass: ``inertiafromgeom="false"``); gravity from the model.

Coordinates. The MuJoCo dof order equals Pinocchio's v order (bodies are written in
joint order; checked by :func:`export_mjcf`), but the meaning differs on two joints:

* planar: Pinocchio q = (x, y, cos, sin), v = body-frame twist (vx, vy, wz); MuJoCo
  qpos = qvel-integrable (x, y, theta) with world rates (xdot, ydot, thetadot);
* free-flyer: Pinocchio q = (xyz, quaternion x y z w), v = LOCAL twist; MuJoCo qpos =
  (xyz, quaternion w x y z), qvel = (linear velocity in world axes, angular velocity in
  body axes).

So qvel = S(q) v with S block-diagonal: R(theta) (2-D, platform), R_object (object linear
part), identity elsewhere. S is orthogonal, so generalized forces map the same way:
qfrc = S^-T tau = S tau (power tau . v = qfrc . qvel), and the mass matrices by
M_pin = S^T M_mj S.

MuJoCo is imported lazily (the ``mujoco`` extra); :class:`MissingExtraError` if absent.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np
import pinocchio as pin

from ..exceptions import MissingExtraError, ModelError
from ..outputs import write_atomic
from .system import System
from .urdf_writer import fmt_number, fmt_vector

__all__ = [
    "export_mjcf",
    "load_mujoco",
    "import_mujoco",
    "MjcfLayout",
    "mjcf_layout",
    "qpos_from_pinocchio",
    "qvel_from_pinocchio",
    "pinocchio_from_qpos",
    "velocity_map",
    "velocity_map_rate",
    "qfrc_from_pinocchio",
    "mass_matrix_pinocchio_coords",
    "weld_gaps",
    "weld_site_ids",
    "rotation_angle_between",
]

#: Default weld softness: MuJoCo's (timeconst 0.02 s, damping ratio 1) and solimp.
DEFAULT_WELD_SOLREF = (0.02, 1.0)
DEFAULT_WELD_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)


def import_mujoco():
    """The ``mujoco`` module, or :class:`MissingExtraError` naming the extra."""
    try:
        import mujoco
    except ImportError as exc:
        raise MissingExtraError("mujoco", "mujoco") from exc
    return mujoco


def _quat_wxyz(R: np.ndarray) -> np.ndarray:
    c = pin.Quaternion(np.asarray(R, float)).normalized().coeffs()  # x y z w
    return np.array([c[3], c[0], c[1], c[2]])


def _pose_attrs(M: pin.SE3) -> dict:
    return {"pos": fmt_vector(M.translation), "quat": fmt_vector(_quat_wxyz(M.rotation))}


_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def _one_dof_axis(model: pin.Model, j: int) -> tuple[str, np.ndarray]:
    """("hinge" | "slide", unit axis in the joint frame) of a 1-DOF Pinocchio joint."""
    jm = model.joints[j]
    short = jm.shortname()
    if jm.nq == 1 and jm.nv == 1:
        for prefix, kind in (("JointModelR", "hinge"), ("JointModelP", "slide")):
            if short.startswith(prefix) and short[len(prefix) :] in _AXES:
                return kind, np.array(_AXES[short[len(prefix) :]])
        if short in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
            axis = np.array(jm.extract().axis, float)
            return ("hinge" if "Revolute" in short else "slide"), axis / np.linalg.norm(axis)
    raise ModelError(
        f"joint {model.names[j]!r} ({short}) cannot be exported to MJCF: only free-flyer, "
        "planar and 1-DOF revolute/prismatic joints are supported"
    )


def _attr(el: ET.Element, key: str) -> str:
    """Attribute ``key`` of a URDF element that requires it (typed as present: a missing one
    still fails, or finds nothing, where the value is used)."""
    return cast(str, el.get(key))


def _urdf_visuals(system: System) -> dict[int, list]:
    """Primitive URDF visuals grouped by Pinocchio joint: (type, size, SE3 in joint frame, rgba)."""
    model = system.model
    out: dict[int, list] = {}
    try:
        root = ET.fromstring(system.urdf)
    except ET.ParseError:
        return out
    materials: dict[str, str] = {}
    for mat in root.iter("material"):
        col = mat.find("color")
        mat_name, mat_rgba = mat.get("name"), col.get("rgba") if col is not None else None
        if mat_name and mat_rgba:
            materials[mat_name] = mat_rgba
    for link in root.findall("link"):
        name = link.get("name")
        if not name or not model.existFrame(name):
            continue
        fr = model.frames[model.getFrameId(name)]
        j = fr.parentJoint
        if j == 0:
            continue
        for vis in link.findall("visual"):
            org = vis.find("origin")
            xyz = [float(x) for x in (org.get("xyz", "0 0 0") if org is not None else "0 0 0").split()]
            rpy = [float(x) for x in (org.get("rpy", "0 0 0") if org is not None else "0 0 0").split()]
            M = fr.placement * pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz))
            geo = vis.find("geometry")
            if geo is None or len(geo) == 0:
                continue
            g = geo[0]
            if g.tag == "box":
                size = [float(x) / 2 for x in _attr(g, "size").split()]
                kind = "box"
            elif g.tag == "cylinder":
                size = [float(_attr(g, "radius")), float(_attr(g, "length")) / 2]
                kind = "cylinder"
            elif g.tag == "sphere":
                size = [float(_attr(g, "radius"))]
                kind = "sphere"
            else:  # meshes are not exported
                continue
            vis_mat = vis.find("material")
            rgba = "0.6 0.6 0.6 1"
            if vis_mat is not None:
                vis_col = vis_mat.find("color")
                if vis_col is not None:
                    rgba = vis_col.get("rgba") or rgba  # a colour without rgba: the default
                else:
                    rgba = materials.get(vis_mat.get("name") or "", rgba)
            out.setdefault(j, []).append((kind, size, M, rgba))
    return out


@dataclass(frozen=True)
class MjcfLayout:
    """Where each Pinocchio joint lives in MuJoCo's qpos / qvel (dof order = v order).

    Attributes:
        nq, nv: MuJoCo sizes (nv equals Pinocchio's nv).
        joints: per Pinocchio joint id >= 1: (kind, pin idx_q, pin idx_v, mj qposadr),
            kind in "free", "planar", "one".
    """

    nq: int
    nv: int
    joints: tuple[tuple[str, int, int, int], ...]


def mjcf_layout(system: System) -> MjcfLayout:
    """The qpos layout of :func:`export_mjcf`'s model (no MuJoCo needed)."""
    model = system.model
    rows = []
    adr = 0
    for j in range(1, model.njoints):
        jm = model.joints[j]
        short = jm.shortname()
        if short == "JointModelFreeFlyer":
            rows.append(("free", jm.idx_q, jm.idx_v, adr))
            adr += 7
        elif short == "JointModelPlanar":
            rows.append(("planar", jm.idx_q, jm.idx_v, adr))
            adr += 3
        else:
            _one_dof_axis(model, j)
            rows.append(("one", jm.idx_q, jm.idx_v, adr))
            adr += 1
    return MjcfLayout(nq=adr, nv=model.nv, joints=tuple(rows))


def export_mjcf(
    system: System,
    path: str | Path | None = None,
    *,
    timestep: float = 1e-3,
    weld_solref: tuple[float, float] = DEFAULT_WELD_SOLREF,
    weld_solimp: tuple[float, ...] = DEFAULT_WELD_SOLIMP,
    integrator: str = "Euler",
    visuals: bool = True,
) -> str:
    """The system as an MJCF string (also written atomically to ``path`` if given).

    Args:
        system: The system (its Pinocchio model is exported, armature included).
        path: Optional output file.
        timestep: MuJoCo ``option/timestep`` [s] (default 1 ms, our physics step).
        weld_solref, weld_solimp: Softness of the grasp welds (MuJoCo's defaults).
        integrator: MuJoCo integrator (default "Euler", semi-implicit like ours).
        visuals: Add primitive visual geoms from the URDF.
    """
    model = system.model
    layout = mjcf_layout(system)  # validates the joint types
    root = ET.Element("mujoco", model=system.spec.name)
    ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false", autolimits="true")
    opt = ET.SubElement(
        root,
        "option",
        timestep=fmt_number(timestep),
        gravity=fmt_vector(model.gravity.linear),
        integrator=integrator,
    )
    ET.SubElement(opt, "flag", contact="disable")
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(world, "light", pos="0 0 4", dir="0 0 -1", directional="true")
    vis = _urdf_visuals(system) if visuals else {}

    sites: dict[int, list] = {}
    for fid in tuple(system.arm_grasp_ids) + tuple(system.object_grasp_ids):
        fr = model.frames[fid]
        if fr.parentJoint == 0:
            raise ModelError(f"grasp frame {fr.name!r} is fixed to the world; cannot weld it")
        sites.setdefault(fr.parentJoint, []).append((fr.name, fr.placement))

    bodies = {0: world}
    for j in range(1, model.njoints):
        parent = bodies[model.parents[j]]
        name = model.names[j]
        body = ET.SubElement(parent, "body", name=f"{name}_body", **_pose_attrs(model.jointPlacements[j]))
        bodies[j] = body
        jm = model.joints[j]
        short = jm.shortname()
        arm = model.armature[jm.idx_v : jm.idx_v + jm.nv]
        if short == "JointModelFreeFlyer":
            if model.parents[j] != 0:
                raise ModelError(f"free-flyer {name!r} must hang from the world for MJCF")
            if np.any(arm != 0):
                raise ModelError(f"free-flyer {name!r} has armature; MuJoCo free joints take one value")
            ET.SubElement(body, "freejoint", name=name)
        elif short == "JointModelPlanar":
            for k, (suffix, typ, axis) in enumerate(
                (("x", "slide", "1 0 0"), ("y", "slide", "0 1 0"), ("yaw", "hinge", "0 0 1"))
            ):
                ET.SubElement(
                    body,
                    "joint",
                    name=f"{name}_{suffix}",
                    type=typ,
                    axis=axis,
                    pos="0 0 0",
                    armature=fmt_number(arm[k]),
                    damping="0",
                    limited="false",
                )
        else:
            typ, axis_vec = _one_dof_axis(model, j)
            ET.SubElement(
                body,
                "joint",
                name=name,
                type=typ,
                axis=fmt_vector(axis_vec),
                pos="0 0 0",
                armature=fmt_number(arm[0]),
                damping="0",
                limited="false",
            )
        I = model.inertias[j]
        if I.mass <= 0:
            raise ModelError(f"joint {name!r} carries mass {I.mass} kg; MuJoCo needs > 0")
        Ic = np.array(I.inertia)
        ET.SubElement(
            body,
            "inertial",
            pos=fmt_vector(I.lever),
            mass=fmt_number(I.mass),
            fullinertia=fmt_vector([Ic[0, 0], Ic[1, 1], Ic[2, 2], Ic[0, 1], Ic[0, 2], Ic[1, 2]]),
        )
        for kind, size, M, rgba in vis.get(j, []):
            ET.SubElement(
                body,
                "geom",
                type=kind,
                size=fmt_vector(size),
                contype="0",
                conaffinity="0",
                group="1",
                rgba=rgba,
                **_pose_attrs(M),
            )
        for sname, M in sites.get(j, []):
            ET.SubElement(body, "site", name=sname, size="0.01", **_pose_attrs(M))

    eq = ET.SubElement(root, "equality")
    for i in range(system.n_arms):
        ET.SubElement(
            eq,
            "weld",
            name=f"grasp{i + 1}",
            site1=model.frames[system.arm_grasp_ids[i]].name,
            site2=model.frames[system.object_grasp_ids[i]].name,
            solref=fmt_vector(weld_solref),
            solimp=fmt_vector(weld_solimp),
        )
    ET.indent(root, space="  ")
    text = (
        "<!-- generated by mobicoop.model.mjcf.export_mjcf from the Pinocchio model of "
        f"{system.spec.name}; MuJoCo qpos layout: {layout.nq}, dof order = Pinocchio v -->\n"
        + ET.tostring(root, encoding="unicode")
        + "\n"
    )
    if path is not None:
        write_atomic(Path(path), lambda f: f.write(text))
    return text


def load_mujoco(system: System, **kwargs):
    """(mujoco.MjModel, mujoco.MjData) of :func:`export_mjcf`, dof order checked."""
    mujoco = import_mujoco()
    m = mujoco.MjModel.from_xml_string(export_mjcf(system, **kwargs))
    if m.nv != system.nv:
        raise ModelError(f"MuJoCo model has nv = {m.nv}, Pinocchio {system.nv}")
    layout = mjcf_layout(system)
    for j, (kind, _, iv, adr) in zip(range(1, system.model.njoints), layout.joints, strict=True):
        name = system.model.names[j] + ("_x" if kind == "planar" else "")
        jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0 or m.jnt_dofadr[jid] != iv or m.jnt_qposadr[jid] != adr:
            raise ModelError(f"MuJoCo joint {name!r} is not at dof {iv} / qpos {adr}")
    return m, mujoco.MjData(m)


def qpos_from_pinocchio(system: System, q: np.ndarray, layout: MjcfLayout | None = None) -> np.ndarray:
    """MuJoCo qpos of Pinocchio configuration q (quaternion xyzw -> wxyz, planar -> angle)."""
    q = np.asarray(q, float)
    lay = layout or mjcf_layout(system)
    out = np.empty(lay.nq)
    model = system.model
    for j, (kind, iq, _, adr) in zip(range(1, model.njoints), lay.joints, strict=True):
        if kind == "free":
            M = model.jointPlacements[j] * pin.XYZQUATToSE3(q[iq : iq + 7])
            out[adr : adr + 3] = M.translation
            out[adr + 3 : adr + 7] = _quat_wxyz(M.rotation)
        elif kind == "planar":
            out[adr : adr + 2] = q[iq : iq + 2]
            out[adr + 2] = math.atan2(q[iq + 3], q[iq + 2])
        else:
            out[adr] = q[iq]
    return out


def pinocchio_from_qpos(system: System, qpos: np.ndarray, layout: MjcfLayout | None = None) -> np.ndarray:
    """Inverse of :func:`qpos_from_pinocchio`."""
    qpos = np.asarray(qpos, float)
    lay = layout or mjcf_layout(system)
    model = system.model
    q = np.empty(model.nq)
    for j, (kind, iq, _, adr) in zip(range(1, model.njoints), lay.joints, strict=True):
        if kind == "free":
            w, x, y, z = qpos[adr + 3 : adr + 7]
            oM = pin.XYZQUATToSE3(np.array([*qpos[adr : adr + 3], x, y, z, w]))
            q[iq : iq + 7] = pin.SE3ToXYZQUAT(model.jointPlacements[j].inverse() * oM)
        elif kind == "planar":
            th = qpos[adr + 2]
            q[iq : iq + 4] = [qpos[adr], qpos[adr + 1], math.cos(th), math.sin(th)]
        else:
            q[iq] = qpos[adr]
    return q


def velocity_map(system: System, q: np.ndarray, layout: MjcfLayout | None = None) -> np.ndarray:
    """S (nv x nv, orthogonal) with MuJoCo qvel = S v_pinocchio at Pinocchio configuration q."""
    q = np.asarray(q, float)
    model = system.model
    lay = layout or mjcf_layout(system)
    S = np.eye(model.nv)
    for j, (kind, iq, iv, _) in zip(range(1, model.njoints), lay.joints, strict=True):
        if kind == "free":
            # MuJoCo's linear velocity is in world axes: world rotation of the joint frame.
            R = (model.jointPlacements[j] * pin.XYZQUATToSE3(q[iq : iq + 7])).rotation
            S[iv : iv + 3, iv : iv + 3] = R
        elif kind == "planar":
            c, s = q[iq + 2], q[iq + 3]
            n = math.hypot(c, s)
            c, s = c / n, s / n
            S[iv : iv + 2, iv : iv + 2] = [[c, -s], [s, c]]
    return S


def velocity_map_rate(
    system: System, q: np.ndarray, v: np.ndarray, layout: MjcfLayout | None = None
) -> np.ndarray:
    """(dS/dt) v at (q, v): MuJoCo qacc = S vdot + (dS/dt) v, so that Pinocchio's
    h = S^T (qfrc_bias + M_mj (dS/dt) v) and vdot = S^T (qacc - (dS/dt) v)."""
    q, v = np.asarray(q, float), np.asarray(v, float)
    model = system.model
    lay = layout or mjcf_layout(system)
    out = np.zeros(model.nv)
    for j, (kind, iq, iv, _) in zip(range(1, model.njoints), lay.joints, strict=True):
        if kind == "free":
            R = (model.jointPlacements[j] * pin.XYZQUATToSE3(q[iq : iq + 7])).rotation
            out[iv : iv + 3] = R @ np.cross(v[iv + 3 : iv + 6], v[iv : iv + 3])
        elif kind == "planar":
            c, s = q[iq + 2], q[iq + 3]
            n = math.hypot(c, s)
            c, s = c / n, s / n
            w = v[iv + 2]
            out[iv : iv + 2] = w * np.array([-c * v[iv + 1] - s * v[iv], -s * v[iv + 1] + c * v[iv]])
    return out


def qvel_from_pinocchio(
    system: System, q: np.ndarray, v: np.ndarray, layout: MjcfLayout | None = None
) -> np.ndarray:
    """MuJoCo qvel of Pinocchio (q, v)."""
    return velocity_map(system, q, layout) @ np.asarray(v, float)


def qfrc_from_pinocchio(
    system: System, q: np.ndarray, tau: np.ndarray, layout: MjcfLayout | None = None
) -> np.ndarray:
    """MuJoCo generalized force (``qfrc_applied``) equal in power to Pinocchio's tau at q.

    The platform's Pinocchio forces act along its own x, y axes; MuJoCo's slides are world
    axes, hence the rotation by the current yaw. ``q`` is a Pinocchio configuration (use
    :func:`pinocchio_from_qpos` on MuJoCo's state).
    """
    return velocity_map(system, q, layout) @ np.asarray(tau, float)


def mass_matrix_pinocchio_coords(system: System, mj_model, mj_data, q: np.ndarray) -> np.ndarray:
    """MuJoCo's joint-space inertia (``mj_fullM``) in Pinocchio's v coordinates, S^T M S.

    Runs ``mj_forward`` at the MuJoCo state of ``q`` (velocities zeroed)."""
    mujoco = import_mujoco()
    mj_data.qpos[:] = qpos_from_pinocchio(system, q)
    mj_data.qvel[:] = 0.0
    mujoco.mj_forward(mj_model, mj_data)
    M = np.zeros((mj_model.nv, mj_model.nv))
    mujoco.mj_fullM(mj_model, mj_data, M)
    S = velocity_map(system, q)
    return S.T @ M @ S


def weld_site_ids(system: System, mj_model) -> np.ndarray:
    """(L, 2) MuJoCo site ids of (arm{i}_grasp, object_grasp{i})."""
    mujoco = import_mujoco()
    frames = system.model.frames
    id_lists = [
        [mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_SITE, frames[f].name) for f in pair]
        for pair in zip(system.arm_grasp_ids, system.object_grasp_ids, strict=True)
    ]
    ids = np.array(id_lists, dtype=int)
    if np.any(ids < 0):
        raise ModelError("the MuJoCo model lacks a grasp site; export it with export_mjcf")
    return ids


def weld_gaps(system: System, mj_model, mj_data, site_ids: np.ndarray | None = None) -> np.ndarray:
    """(L, 2): translation [m] and rotation angle [rad] between the welded sites, from the
    site poses of the last kinematics pass (``mj_forward``, or the start of ``mj_step``)."""
    ids = weld_site_ids(system, mj_model) if site_ids is None else site_ids
    out = np.empty((len(ids), 2))
    for i, (a, b) in enumerate(ids):
        dp = mj_data.site_xpos[b] - mj_data.site_xpos[a]
        out[i] = (
            np.linalg.norm(dp),
            rotation_angle_between(mj_data.site_xmat[a].reshape(3, 3), mj_data.site_xmat[b].reshape(3, 3)),
        )
    return out


def rotation_angle_between(Ra: np.ndarray, Rb: np.ndarray) -> float:
    """Angle [rad] of Ra^T Rb, accurate near zero (atan2 of the skew and trace parts)."""
    R = Ra.T @ Rb
    w = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return float(math.atan2(np.linalg.norm(w), 0.5 * (np.trace(R) - 1.0)))
