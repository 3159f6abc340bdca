"""The system's fixed kinematic constants, and the grasp frames' kinematics compiled.

:class:`KinematicTables` is the one typed structure of a system's constants that the
compiled cycles (controllers, measurement, run log, loop projection) read: index maps,
grasp, sensor and object-grasp frames, the joint chains, the internal-wrench basis. It
is built once per (system, model) by :func:`kinematic_tables` and passed whole; a
NamedTuple defined in an importable module, so Numba's on-disk cache holds in every
worker process (a jitclass recompiles in each).

Pinocchio computes forward kinematics and frame Jacobians, and every Python-level caller
uses Pinocchio's. The compiled copies here exist because the grasp frames' world
placements are needed inside every compiled cycle, and reading ``data.oMi[j]`` joint by
joint from Python costs more than computing the chains compiled (docs/development.md);
the frame Jacobians are assembled from Pinocchio's own joint Jacobians ``data.J``.
``tests/test_chains.py`` checks both against Pinocchio on several systems.

Conventions: placements are (R (3, 3), p (3,)) of a frame in its parent; ``data.J``
holds the joint Jacobians in WORLD convention (spatial velocity at the world origin,
world axes); a frame Jacobian is built from it with a support mask (the columns of the
joints between the root and the frame).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numba import types
from numba.experimental import structref

from ..exceptions import ModelError
from .grasp import object_pose_from_grasp, object_twist_from_grasp
from .linalg import jit, mm, mv
from .platform import pose_from_q, world_rates

__all__ = [
    "KinematicTables",
    "kinematic_tables",
    "compiled_tables",
    "CompiledTables",
    "chain_placements",
    "placements_at",
    "robot_kinematics",
    "place",
    "frame_jacobian_into",
    "frame_jacobians",
    "grasp_frames",
    "parent_placements",
]

# joint codes of chain_placements
_TYPES = {
    "JointModelRevoluteUnaligned": 0,
    "JointModelRX": 1,
    "JointModelRY": 2,
    "JointModelRZ": 3,
    "JointModelPlanar": 4,
    "JointModelPrismaticUnaligned": 5,
    "JointModelPX": 6,
    "JointModelPY": 7,
    "JointModelPZ": 8,
}


class KinematicTables(NamedTuple):
    """Constants of one (system, model) pair for the compiled code. Never modified.

    Attributes:
        parent_joints: (L,) joint id carrying ``arm{i}_grasp`` and ``arm{i}_ft_sensor``.
        Rl, pl: (L, 3, 3), (L, 3) grasp frame ``arm{i}_grasp`` in its parent joint.
        Rs, ps: the F/T sensor frame ``arm{i}_ft_sensor`` in the same joint.
        Ro, po: ``object_grasp{i}`` in the object joint (the object COM frame {E}).
        mask: (L, nv) bool, the columns of v that move grasp frame i.
        chains_ok: every chain joint has a code in ``jtype`` (else Pinocchio's ``oMi``
            are read, :func:`parent_placements`).
        jtype, jq, jaxis, jR, jp: (L, n) joint chains root first: code, first q index,
            unit axis, joint placement in its parent; code -1 pads.
        iq_object, iv_object, iq_platform, iv_platform: first q / v index of the object's
            free-flyer and of the platform's planar joint.
        nv_robot: 3 + sum of the arms' DOF (platform then arms in v, the report's theta).
        arm_v0, arm_nv: (L,) first index of arm i in the robot's v (theta) and its DOF.
        s_body: (L, 3) grasp offsets s_i from {E} to {e_i}, object axes [m].
    """

    parent_joints: np.ndarray
    Rl: np.ndarray
    pl: np.ndarray
    Rs: np.ndarray
    ps: np.ndarray
    Ro: np.ndarray
    po: np.ndarray
    mask: np.ndarray
    chains_ok: bool
    jtype: np.ndarray
    jq: np.ndarray
    jaxis: np.ndarray
    jR: np.ndarray
    jp: np.ndarray
    iq_object: int
    iv_object: int
    iq_platform: int
    iv_platform: int
    nv_robot: int
    arm_v0: np.ndarray
    arm_nv: np.ndarray
    s_body: np.ndarray


@structref.register
class _TablesType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class CompiledTables(structref.StructRefProxy):
    """The fields of a :class:`KinematicTables` behind one reference, for the compiled
    cycles: Numba unboxes it as one pointer where it unboxes a NamedTuple field by field
    (docs/development.md). The compiled functions read both
    alike (``tables.Rl``); Python code reads the NamedTuple."""


structref.define_proxy(CompiledTables, _TablesType, list(KinematicTables._fields))


def compiled_tables(tables: KinematicTables) -> CompiledTables:
    """The :class:`CompiledTables` of ``tables`` (the same arrays, not copies)."""
    return CompiledTables(*tables)


def kinematic_tables(system, model: pin.Model | None = None) -> KinematicTables:
    """:class:`KinematicTables` of ``system`` (its own model unless ``model`` is given;
    a perturbed model has the same kinematics)."""
    model = model or system.model
    L = system.n_arms
    frames = model.frames
    parents = [int(frames[f].parentJoint) for f in system.arm_grasp_ids]
    for fs, j in zip(system.ft_sensor_ids, parents, strict=True):
        if frames[fs].parentJoint != j:
            raise ModelError(
                f"F/T sensor frame {frames[fs].name!r} is not on the joint of its "
                "grasp frame; the compiled kernels need both on one joint"
            )
    if not model.jointPlacements[system.object_joint_id].isIdentity():
        raise ModelError(
            "the object's free-flyer joint must sit at the world origin (identity joint placement)"
        )

    def stack(ids):
        Ps = [frames[f].placement for f in ids]
        return (
            np.ascontiguousarray([P.rotation for P in Ps]),
            np.ascontiguousarray([P.translation for P in Ps]),
        )

    Rl, pl = stack(system.arm_grasp_ids)
    Rs, ps = stack(system.ft_sensor_ids)
    Ro, po = stack(system.object_grasp_ids)
    mask = np.zeros((L, model.nv), dtype=np.bool_)
    for i, j in enumerate(parents):
        for k in model.supports[j]:
            jm = model.joints[k]
            if k > 0 and jm.nv > 0:
                mask[i, jm.idx_v : jm.idx_v + jm.nv] = True
    chains = [[k for k in model.supports[j] if k > 0] for j in parents]
    n = max(len(c) for c in chains)
    jtype = np.full((L, n), -1, dtype=np.int64)
    jq = np.zeros((L, n), dtype=np.int64)
    jaxis = np.zeros((L, n, 3))
    jR = np.zeros((L, n, 3, 3))
    jp = np.zeros((L, n, 3))
    ok = True
    for i, chain in enumerate(chains):
        for k, j in enumerate(chain):
            jm = model.joints[j]
            t = _TYPES.get(jm.shortname())
            if t is None:
                ok = False
                continue
            jtype[i, k], jq[i, k] = t, jm.idx_q
            if t in (0, 5):
                jaxis[i, k] = jm.extract().axis
            P = model.jointPlacements[j]
            jR[i, k], jp[i, k] = P.rotation, P.translation
    iv_p = system.v_platform.start
    arm_v0 = np.array([s.start - iv_p for s in system.v_arms], dtype=np.int64)
    arm_nv = np.array([s.stop - s.start for s in system.v_arms], dtype=np.int64)
    return KinematicTables(
        parent_joints=np.array(parents, dtype=np.int64),
        Rl=Rl,
        pl=pl,
        Rs=Rs,
        ps=ps,
        Ro=Ro,
        po=po,
        mask=mask,
        chains_ok=ok,
        jtype=jtype,
        jq=jq,
        jaxis=jaxis,
        jR=jR,
        jp=jp,
        iq_object=system.q_object.start,
        iv_object=system.v_object.start,
        iq_platform=system.q_platform.start,
        iv_platform=iv_p,
        nv_robot=int(system.nv_robot),
        arm_v0=arm_v0,
        arm_nv=arm_nv,
        s_body=np.ascontiguousarray(system.grasp_offsets_body, dtype=float),
    )


@jit
def chain_placements(q, jtype, jq, jaxis, jR, jp, H):
    """World placements (L, 4, 4) of the grasp frames' parent joints by forward
    kinematics along each arm's chain (root first), written into ``H`` and returned.

    Joint k of chain i has code jtype[i, k] (0 revolute about the unit axis jaxis[i, k];
    1, 2, 3 revolute about x, y, z; 4 planar with q = (x, y, cos, sin); 5 prismatic along
    jaxis[i, k]; 6, 7, 8 prismatic along x, y, z; -1 padding), configuration from index
    jq[i, k], placed at (jR, jp)[i, k] in its parent: the products of Pinocchio's
    forward kinematics, oMi = oMparent jointPlacement jMi(q)."""
    L = jtype.shape[0]
    R = np.empty((3, 3))
    T = np.empty((3, 3))
    p = np.empty(3)
    for i in range(L):
        R[:] = 0.0
        R[0, 0] = R[1, 1] = R[2, 2] = 1.0
        p[:] = 0.0
        for k in range(jtype.shape[1]):
            t = jtype[i, k]
            if t < 0:
                break
            A, b = jR[i, k], jp[i, k]  # oMparent * jointPlacement
            for r in range(3):
                p[r] += R[r, 0] * b[0] + R[r, 1] * b[1] + R[r, 2] * b[2]
            for r in range(3):
                for col in range(3):
                    T[r, col] = R[r, 0] * A[0, col] + R[r, 1] * A[1, col] + R[r, 2] * A[2, col]
            R[:] = T
            iq = jq[i, k]
            if t >= 5:  # prismatic: translate along the axis (joint axes)
                ax = (
                    jaxis[i, k]
                    if t == 5
                    else np.array([1.0 if t == 6 else 0.0, 1.0 if t == 7 else 0.0, 1.0 if t == 8 else 0.0])
                )
                d = q[iq]
                for r in range(3):
                    p[r] += d * (R[r, 0] * ax[0] + R[r, 1] * ax[1] + R[r, 2] * ax[2])
                continue
            if t == 4:  # planar: translate in the joint's x-y plane, rotate about z
                x, y = q[iq], q[iq + 1]
                for r in range(3):
                    p[r] += R[r, 0] * x + R[r, 1] * y
                c, sn = q[iq + 2], q[iq + 3]
                a0, a1 = 0, 1
            else:
                c, sn = math.cos(q[iq]), math.sin(q[iq])
                a0, a1 = (1, 2) if t == 1 else ((2, 0) if t == 2 else (0, 1))
            if t >= 1:  # R * rotation in the (a0, a1) plane: columns a0, a1 mix
                for r in range(3):
                    u, w = R[r, a0], R[r, a1]
                    R[r, a0] = c * u + sn * w
                    R[r, a1] = -sn * u + c * w
            else:  # unaligned axis: R * (I + s K + (1 - c) K^2)
                ax = jaxis[i, k]
                K = np.array([[0.0, -ax[2], ax[1]], [ax[2], 0.0, -ax[0]], [-ax[1], ax[0], 0.0]])
                Jr = np.eye(3) + sn * K + (1.0 - c) * mm(K, K)
                T[:] = mm(R, Jr)
                R[:] = T
        H[i, :3, :3] = R
        H[i, :3, 3] = p
        H[i, 3, :3] = 0.0
        H[i, 3, 3] = 1.0
    return H


@jit
def place(H, Rl, pl):
    """World placement (R, p) of a frame at (Rl, pl) in a joint whose world placement is
    the homogeneous matrix H (4, 4)."""
    R = np.empty((3, 3))
    p = np.empty(3)
    for r in range(3):
        for c in range(3):
            R[r, c] = H[r, 0] * Rl[0, c] + H[r, 1] * Rl[1, c] + H[r, 2] * Rl[2, c]
        p[r] = H[r, 0] * pl[0] + H[r, 1] * pl[1] + H[r, 2] * pl[2] + H[r, 3]
    return R, p


@jit
def grasp_frames(H, Rl, pl):
    """World placements (L, 3, 3), (L, 3) of frames at (Rl[i], pl[i]) in joints placed
    at H[i]."""
    L = H.shape[0]
    Rg = np.empty((L, 3, 3))
    pg = np.empty((L, 3))
    for i in range(L):
        Rg[i], pg[i] = place(H[i], Rl[i], pl[i])
    return Rg, pg


@jit
def frame_jacobian_into(out, Jw, support, R, p, cols, local, sign):
    """out (6, len(cols)) = sign x the Jacobian of a frame at (R, p) in the world, on the
    columns ``cols`` of v, from the WORLD joint Jacobians ``Jw`` (6, nv); ``support`` (nv,)
    marks the columns that move the frame (others are left untouched). ``local`` False:
    at the frame origin, world axes (LOCAL_WORLD_ALIGNED); True: frame axes (LOCAL)."""
    for jj in range(len(cols)):
        c = cols[jj]
        if not support[c]:
            continue
        wx, wy, wz = Jw[3, c], Jw[4, c], Jw[5, c]
        # v_p = v_O + w x p = v_O - p x w
        vx = Jw[0, c] - (p[1] * wz - p[2] * wy)
        vy = Jw[1, c] - (p[2] * wx - p[0] * wz)
        vz = Jw[2, c] - (p[0] * wy - p[1] * wx)
        if local:
            for r in range(3):
                out[r, jj] = sign * (R[0, r] * vx + R[1, r] * vy + R[2, r] * vz)
                out[3 + r, jj] = sign * (R[0, r] * wx + R[1, r] * wy + R[2, r] * wz)
        else:
            out[0, jj], out[1, jj], out[2, jj] = sign * vx, sign * vy, sign * vz
            out[3, jj], out[4, jj], out[5, jj] = sign * wx, sign * wy, sign * wz


@jit
def frame_jacobians(Jw, mask, R, p, cols, local):
    """Frame Jacobians (n, 6, len(cols)) of n frames at (R[f], p[f]) moved by the columns
    ``mask[f]``, from the WORLD joint Jacobians ``Jw``; see :func:`frame_jacobian_into`."""
    n = mask.shape[0]
    out = np.zeros((n, 6, len(cols)))
    for f in range(n):
        frame_jacobian_into(out[f], Jw, mask[f], R[f], p[f], cols, local, 1.0)
    return out


@jit
def placements_at(q, H, tables):
    """Fill ``H`` (L, 4, 4) with the grasp parents' world placements at q by
    :func:`chain_placements` when the chains are compiled (``tables.chains_ok``); else
    leave it as given: the caller filled it from Pinocchio (:func:`parent_placements`).
    The compiled cycles' one entry to the chains."""
    tb = tables
    if tb.chains_ok:
        chain_placements(q, tb.jtype, tb.jq, tb.jaxis, tb.jR, tb.jp, H)
    return H


@jit
def robot_kinematics(q, v, Jw, H, tables):
    """What the controllers read from the encoders, compiled: (Jf (L, 6, nv_robot) grasp
    Jacobians at the grasp points, world axes (eq. 8); the object COM frame (R, p) and
    offsets s (L, 3) through grasp 1 (rigid grasp, :func:`mobicoop.kernels.grasp.object_pose_from_grasp`);
    the object twist (6,) [r_dot_b; omega_b], world axes; the platform pose (x, y, phi) and
    world rates). ``Jw``: ``data.J`` (WORLD); ``H`` (L, 4, 4): the grasp parents'
    placements, through :func:`placements_at`."""
    tb = tables
    placements_at(q, H, tb)
    ivp, nr = tb.iv_platform, tb.nv_robot
    vr = v[ivp : ivp + nr]
    Rg, pg = grasp_frames(H, tb.Rl, tb.pl)
    Jf = frame_jacobians(Jw, tb.mask, Rg, pg, np.arange(ivp, ivp + nr), False)
    R, p = object_pose_from_grasp(Rg[0], pg[0], tb.Ro[0], tb.po[0])
    s = mm(tb.s_body, R.T)
    vel = object_twist_from_grasp(mv(Jf[0], vr), s[0])
    pose = pose_from_q(q[tb.iq_platform : tb.iq_platform + 4])
    rates = world_rates(pose[2], vr[:3])
    return Jf, R, p, s, vel, pose, rates


def parent_placements(
    data: pin.Data,
    tables: KinematicTables,
    model: pin.Model,
    q: np.ndarray | None = None,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """(L, 4, 4) world placements of the grasp frames' parent joints.

    With q: :func:`chain_placements` (or, for a joint type it does not know, Pinocchio's
    forward kinematics at q, then ``data.oMi``); without q: ``data.oMi`` as the last
    kinematics pass on ``data`` left it. Written into ``out`` when given."""
    L = len(tables.parent_joints)
    H = np.empty((L, 4, 4)) if out is None else out
    if q is not None:
        if tables.chains_ok:
            return chain_placements(q, tables.jtype, tables.jq, tables.jaxis, tables.jR, tables.jp, H)
        pin.forwardKinematics(model, data, q)
    oMi = data.oMi
    for i, j in enumerate(tables.parent_joints):
        H[i] = oMi[int(j)].homogeneous
    return H
