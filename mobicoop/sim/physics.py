"""The physics kernels of the rigid-grasp simulator: the grasp loops as Pinocchio
constraints, their wrenches, their errors, the projection's Newton step and the sensing of
one instant (:class:`~mobicoop.sim.simulator.Simulator` and :mod:`mobicoop.sim.loop` call
them; the formulas are in each docstring).

Loop i joins the arm frame a = ``arm{i}_grasp`` and the object frame o = ``object_grasp{i}``;
its error is log6(aMo) in a's axes (translation [m], rotation [rad]).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from ..kernels.chains import frame_jacobian_into, place, placements_at
from ..kernels.lie import log6, quat_to_matrix
from ..kernels.linalg import all_finite, cholesky_solve, jit, mm, mtv, mv
from ..model.system import System
from .sensors import readings_to_world, sensor_readings

__all__ = [
    "STEP_TOLERANCE",
    "constraint_models",
    "constraint_datas",
    "grasp_wrenches",
    "grasp_gaps",
    "sensing_step",
    "loop_jacobian_into",
    "projection_step",
]

#: A physics step's projection stops after the Newton step taken while the loop error
#: before it is below this [m | rad] (one step from the 1e-9..2e-8 drift of a step leaves
#: ~1e-15; larger drifts iterate).
STEP_TOLERANCE = 1e-6


def constraint_models(system: System, model: pin.Model | None = None):
    """The L grasp loops as Pinocchio CONTACT_6D constraint models, in Pinocchio's own
    vector type: a Python list would be converted at every ``constraintDynamics`` call.

    Expressed LOCAL_WORLD_ALIGNED: each loop's force ``lambda_c`` is then the wrench on
    the arm at its grasp frame's origin in world axes, so the grasp wrenches need no
    kinematics (:func:`grasp_wrenches`; LOCAL forces would have to be rotated through the
    chains; the accelerations agree with the LOCAL formulation to 5e-14)."""
    model = model or system.model
    cms = pin.StdVec_RigidConstraintModel()
    for i in range(system.n_arms):
        fa = model.frames[system.arm_grasp_ids[i]]
        fo = model.frames[system.object_grasp_ids[i]]
        cm = pin.RigidConstraintModel(
            pin.ContactType.CONTACT_6D,
            model,
            fa.parentJoint,
            fa.placement,
            fo.parentJoint,
            fo.placement,
            pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
        )
        cm.name = f"grasp{i + 1}"
        cms.append(cm)
    return cms


def constraint_datas(cms) -> pin.StdVec_RigidConstraintData:
    """The data of each constraint model, in Pinocchio's vector type."""
    cds = pin.StdVec_RigidConstraintData()
    for cm in cms:
        cds.append(cm.createData())
    return cds


# ----------------------------------------------------------------------------- compiled
def grasp_wrenches(lam: np.ndarray, L: int) -> np.ndarray:
    """f_h (L, 6) on the object at the grasp points, world axes [N, N m], from
    Pinocchio's stacked LOCAL_WORLD_ALIGNED 6-D loop forces ``lam`` (6L) (the wrench the
    loop applies on its joint 1, the arm, at the arm's grasp frame, world axes: with the
    loop closed that frame's origin is the object's grasp point): the arm pushes the
    object with the opposite. A new array."""
    return -lam.reshape(L, 6)


@jit
def _loop_error(Ra, pa, Rb, pb, Ro, po):
    """log6(aMo) (6,) of the arm grasp frame a at (Ra, pa) against the object grasp frame
    at (Ro, po) in the object joint placed at (Rb, pb), in a's axes."""
    return log6(mm(Ra.T, mm(Rb, Ro)), mtv(Ra, mv(Rb, po) + pb - pa))


@jit
def grasp_gaps(q, H, tables):
    """(2,) the largest translation [m] and rotation [rad] of log6(aMo) over the loops."""
    tb = tables
    iq = tb.iq_object
    Rb = quat_to_matrix(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6])
    pb = np.array([q[iq], q[iq + 1], q[iq + 2]])
    gap = np.zeros(2)
    for i in range(H.shape[0]):
        Ra, pa = place(H[i], tb.Rl[i], tb.pl[i])
        e = _loop_error(Ra, pa, Rb, pb, tb.Ro[i], tb.po[i])
        gap[0] = max(gap[0], math.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2))
        gap[1] = max(gap[1], math.sqrt(e[3] ** 2 + e[4] ** 2 + e[5] ** 2))
    return gap


@jit
def sensing_step(q, v, f_true, bias, noise, H, tables, to_world):
    """What the simulator measures at (q, v), compiled in one call: the raw F/T readings
    (L, 6) of the true grasp wrenches f_true (:func:`~mobicoop.sim.sensors.sensor_readings`,
    bias and noise (L, 6) added), those readings mapped back to the grasp points in world
    axes when ``to_world`` (:func:`~mobicoop.sim.sensors.readings_to_world`; else an empty
    array), the grasp gaps (2,) (:func:`grasp_gaps`) and whether q, v and the readings
    are finite. ``H`` (L, 4, 4): the grasp parents' placements, through
    :func:`~mobicoop.kernels.chains.placements_at`."""
    tb = tables
    placements_at(q, H, tb)
    raw = sensor_readings(f_true, H, tb.Rl, tb.pl, tb.Rs, tb.ps, bias, noise)
    f_world = readings_to_world(raw, H, tb.Rl, tb.pl, tb.Rs, tb.ps) if to_world else np.empty((0, 6))
    finite = all_finite(q) and all_finite(v) and all_finite(raw.reshape(-1))
    return raw, f_world, grasp_gaps(q, H, tables), finite


@jit
def loop_jacobian_into(G, Jw, support, Ra, pa, Rb, pb, iv, cols):
    """G (6, nv) = Ad(aMo) J_o - J_a: the rate of a grasp loop's relative pose in the arm
    frame a's axes (LOCAL Jacobians), a at (Ra, pa) moved by the columns ``support``, the
    object joint at (Rb, pb) with its free-flyer columns from ``iv``. ``G`` zero on entry."""
    frame_jacobian_into(G, Jw, support, Ra, pa, cols, True, -1.0)
    # + Ad(aMo) J_o: the object frame's LOCAL Jacobian is Ad(o^-1 j) on the free-flyer
    # columns, so Ad(aMo) Ad(oMj) = Ad(aMj): the object joint j in a's axes
    Rx = mm(Ra.T, Rb)
    px = mtv(Ra, pb - pa)
    for c in range(3):
        for r in range(3):
            G[r, iv + c] += Rx[r, c]
            G[3 + r, iv + 3 + c] += Rx[r, c]
        # linear rows of an angular column: px x Rx[:, c]
        G[0, iv + 3 + c] += px[1] * Rx[2, c] - px[2] * Rx[1, c]
        G[1, iv + 3 + c] += px[2] * Rx[0, c] - px[0] * Rx[2, c]
        G[2, iv + 3 + c] += px[0] * Rx[1, c] - px[1] * Rx[0, c]


@jit
def projection_step(q, v, Minv, Jw, H, tables):
    """One Newton step of the loop projection at (q, v).

    Loop i: arm frame a and object frame o; e_i = log6(aMo), G_i = Ad(aMo) J_o - J_a
    (LOCAL Jacobians). dq = -M^-1 G^T S^-1 e and v+ = v - M^-1 G^T S^-1 G v with
    S = G M^-1 G^T (the mass-weighted projections). ``Minv`` (nv, nv) symmetric and
    ``Jw`` (Pinocchio's WORLD joint Jacobians ``data.J``) at q; ``H`` (L, 4, 4): the grasp
    parents' placements, through :func:`~mobicoop.kernels.chains.placements_at`.

    Returns:
        (max |e|, (2, nv) array [dq; v+]): one new array, one boxing.
    """
    tb = tables
    L = H.shape[0]
    nv = v.shape[0]
    n = 6 * L
    placements_at(q, H, tb)
    iq, iv = tb.iq_object, tb.iv_object
    Rb = quat_to_matrix(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6])
    pb = np.array([q[iq], q[iq + 1], q[iq + 2]])
    G = np.zeros((n, nv))
    cols = np.arange(nv)
    rhs = np.empty((n, 2))
    emax = 0.0
    for i in range(L):
        Ra, pa = place(H[i], tb.Rl[i], tb.pl[i])
        loop_jacobian_into(G[6 * i : 6 * i + 6], Jw, tb.mask[i], Ra, pa, Rb, pb, iv, cols)
        e = _loop_error(Ra, pa, Rb, pb, tb.Ro[i], tb.po[i])
        for r in range(6):
            rhs[6 * i + r, 0] = e[r]
            emax = max(emax, abs(e[r]))
    GMi = G @ Minv  # (n, nv); M^-1 G^T = GMi^T (Minv symmetric); BLAS for the products
    S = GMi @ G.T
    for r in range(n):
        acc = 0.0
        for c in range(nv):
            acc += G[r, c] * v[c]
        rhs[r, 1] = acc
    y = cholesky_solve(S, rhs)
    out = np.empty((2, nv))
    for c in range(nv):
        dq = 0.0
        dv = 0.0
        for r in range(n):
            dq += GMi[r, c] * y[r, 0]
            dv += GMi[r, c] * y[r, 1]
        out[0, c] = -dq
        out[1, c] = v[c] - dv
    return emax, out
