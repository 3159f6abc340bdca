"""The system model: an immutable description built from a :class:`SystemSpec` URDF.

:class:`System` holds the Pinocchio model (URDF + armature), the index maps of the
platform, each arm and the object in q and v, the grasp frame ids, the object inertia,
and an initial configuration in which every grasp closes exactly (solved by IK).

Joint order is that of ``pin.buildModelFromUrdf`` on the URDF (Pinocchio visits the world's
children by link name, so the object comes first): object free-flyer (q: xyz, quaternion
xyzw; v: LOCAL twist), platform planar joint (q: x, y, cos, sin; v: body-frame twist vx, vy,
wz), arm 1 joints 1..n_1, ..., arm L joints 1..n_L (arms may differ per mount: n_i = 6 for
the PUMA and UR arms, 7 for the Panda and the xArm 7). Never index by hand: use the slices
below (``q_arms``, ``v_arms``, ``arm_dofs``), never ``6 * i``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property
from importlib import resources
from pathlib import Path
from typing import cast

import numpy as np
import pinocchio as pin

from ..exceptions import FrameNotFoundError, ModelError, UnreachableError
from .description import OBJECT_RULE, PLATFORM_RULE, SystemSpec, default_spec
from .urdf_writer import system_urdf

__all__ = [
    "System",
    "load_system",
    "build_system",
    "urdf_path",
    "SHIPPED_URDFS",
    "joint_limit_margin",
    "holding_torques",
]

SHIPPED_URDFS = ("puma560.urdf", "mobile_dual_puma560.urdf")


def urdf_path(name: str = "mobile_dual_puma560.urdf") -> Path:
    """Path of a shipped URDF: inside the installed package, or ``models/urdf`` of a checkout."""
    if name not in SHIPPED_URDFS:
        raise ModelError(f"unknown shipped URDF {name!r}; valid choices: {list(SHIPPED_URDFS)}")
    packaged = resources.files("mobicoop") / "models" / "urdf" / name
    if packaged.is_file():
        return Path(str(packaged))
    source = Path(__file__).resolve().parents[2] / "models" / "urdf" / name
    if source.is_file():
        return source
    raise ModelError(f"shipped URDF {name!r} not found (looked in {packaged} and {source})")


@dataclass(frozen=True)
class System:
    """Constants of one mobile multi-arm system. Never mutated after construction.

    Attributes:
        spec: The description it was built from.
        model: Pinocchio model, armature set (motor + drive inertias, v coordinates).
        urdf: The URDF text.
        n_arms: L.
        arm_dofs: n_i, the number of joints of each arm (tuple of L ints).
        nq, nv: Sizes of the whole model (object included).
        nv_robot: 3 + sum(n_i), the report's 6L + p (platform + arms, object excluded).
        q_platform, v_platform: slices of the platform in q (4) and v (3).
        q_arms, v_arms: slices of each arm in q and v (n_i each).
        q_robot, v_robot: platform then arms, contiguous.
        q_object, v_object: slices of the object's free-flyer in q (7) and v (6).
        arm_grasp_ids, object_grasp_ids, ft_sensor_ids: frame ids, one per arm.
        arm_joint_ids: Pinocchio joint id of each arm's last joint (carries the gripper).
        object_joint_id, platform_joint_id: joint ids.
        effort_limits, velocity_limits: (nv_robot,) in v_robot order: the platform's drive
            limits (force along its x, y [N], yaw torque [N m]; speeds [m/s], yaw rate
            [rad/s]; :class:`~mobicoop.model.description.PlatformSpec`), then each arm's joint
            limits from its URDF [N m or N], [rad/s or m/s].
        q0: Initial configuration, every grasp closed.
        load_arguments: How :func:`load_system` rebuilds it (None for a custom spec).
    """

    spec: SystemSpec
    model: pin.Model
    urdf: str
    q0: np.ndarray

    def __repr__(self) -> str:
        return (
            f"<System {self.spec.name}: L = {self.n_arms} x {self.spec.arm_label} "
            f"(n_i = {list(self.arm_dofs)}), nv = {self.nv} (robot {self.nv_robot}), "
            f"platform {self.platform_mass:.1f} kg, object {self.object_mass:.1f} kg>"
        )

    @property
    def n_arms(self) -> int:
        return self.spec.n_arms

    @property
    def arm_dofs(self) -> tuple[int, ...]:
        return self.spec.arm_dofs

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def nv(self) -> int:
        return self.model.nv

    @property
    def nv_robot(self) -> int:
        return 3 + sum(self.arm_dofs)

    def _jq(self, name: str) -> slice:
        j = self.model.joints[self.model.getJointId(name)]
        return slice(j.idx_q, j.idx_q + j.nq)

    def _jv(self, name: str) -> slice:
        j = self.model.joints[self.model.getJointId(name)]
        return slice(j.idx_v, j.idx_v + j.nv)

    @cached_property
    def q_platform(self) -> slice:
        return self._jq("platform_joint")

    @cached_property
    def v_platform(self) -> slice:
        return self._jv("platform_joint")

    @cached_property
    def q_arms(self) -> tuple[slice, ...]:
        return tuple(
            slice(self._jq(f"arm{i}_joint1").start, self._jq(f"arm{i}_joint{n}").stop)
            for i, n in enumerate(self.arm_dofs, start=1)
        )

    @cached_property
    def v_arms(self) -> tuple[slice, ...]:
        return tuple(
            slice(self._jv(f"arm{i}_joint1").start, self._jv(f"arm{i}_joint{n}").stop)
            for i, n in enumerate(self.arm_dofs, start=1)
        )

    @cached_property
    def v_robot(self) -> slice:
        """Platform then arms in v: the report's theta-dot (6L + p)."""
        return slice(self.v_platform.start, self.v_platform.start + self.nv_robot)

    @cached_property
    def q_robot(self) -> slice:
        return slice(self.q_platform.start, self.q_platform.start + 4 + sum(self.arm_dofs))

    @cached_property
    def q_object(self) -> slice:
        return self._jq("object_joint")

    @cached_property
    def v_object(self) -> slice:
        return self._jv("object_joint")

    def frame_id(self, name: str) -> int:
        """Id of frame ``name``; :class:`FrameNotFoundError` listing close names if absent."""
        if not self.model.existFrame(name):
            names = [f.name for f in self.model.frames]
            hint = [n for n in names if n.split("_")[0] == name.split("_")[0]][:12]
            raise FrameNotFoundError(
                f"no frame {name!r} in system {self.spec.name!r}; "
                f"frames with that prefix: {hint or names[:12]}"
            )
        return self.model.getFrameId(name)

    @cached_property
    def arm_grasp_ids(self) -> tuple[int, ...]:
        return tuple(self.frame_id(f"arm{i}_grasp") for i in range(1, self.n_arms + 1))

    @cached_property
    def object_grasp_ids(self) -> tuple[int, ...]:
        return tuple(self.frame_id(f"object_grasp{i}") for i in range(1, self.n_arms + 1))

    @cached_property
    def ft_sensor_ids(self) -> tuple[int, ...]:
        return tuple(self.frame_id(f"arm{i}_ft_sensor") for i in range(1, self.n_arms + 1))

    @cached_property
    def arm_joint_ids(self) -> tuple[int, ...]:
        return tuple(self.model.frames[f].parentJoint for f in self.arm_grasp_ids)

    @cached_property
    def platform_joint_id(self) -> int:
        return self.model.getJointId("platform_joint")

    @cached_property
    def object_joint_id(self) -> int:
        return self.model.getJointId("object_joint")

    @cached_property
    def object_mass(self) -> float:
        """m_b [kg]."""
        return float(self.model.inertias[self.object_joint_id].mass)

    @cached_property
    def object_inertia_body(self) -> np.ndarray:
        """I_b about the COM in object-body axes [kg m^2]."""
        return np.array(self.model.inertias[self.object_joint_id].inertia)

    @cached_property
    def grasp_offsets_body(self) -> np.ndarray:
        """s_i in object-body axes [m], (L, 3): from the object COM {E} to grasp {e_i}."""
        return np.array([self.model.frames[f].placement.translation for f in self.object_grasp_ids])

    @cached_property
    def platform_mass(self) -> float:
        """Mass rigidly attached to the platform joint [kg]."""
        return float(self.model.inertias[self.platform_joint_id].mass)

    @cached_property
    def effort_limits(self) -> np.ndarray:
        """(nv_robot,) [N, N, N m, then N m or N per arm joint], v_robot order."""
        arms = self.model.effortLimit[self.v_robot][3:]
        out = np.concatenate([self.spec.platform.effort_limits, arms])
        out.setflags(write=False)
        return out

    @cached_property
    def velocity_limits(self) -> np.ndarray:
        """(nv_robot,) [m/s, m/s, rad/s, then rad/s or m/s per arm joint], v_robot order."""
        arms = self.model.velocityLimit[self.v_robot][3:]
        out = np.concatenate([self.spec.platform.velocity_limits, arms])
        out.setflags(write=False)
        return out

    @cached_property
    def load_arguments(self) -> dict | None:
        """``{"arm": ..., "n_arms": L}`` with which :func:`load_system` rebuilds this system
        (``arm`` a name, or "name1,name2,..." for mixed arms), or None when the spec is not
        a standard layout of named arms (then store the spec or the URDF instead)."""
        label = ",".join(a.name for a in self.spec.arms)
        if len(set(a.name for a in self.spec.arms)) == 1:
            label = self.spec.arm.name
        try:
            same = default_spec(label, self.n_arms) == replace(self.spec, grasp=None)
        except ModelError:
            same = False
        return {"arm": label, "n_arms": self.n_arms} if same else None

    def arm_masses(self) -> list[float]:
        """Moving mass of each arm incl. sensor and gripper [kg]."""
        out = []
        for i, n in enumerate(self.arm_dofs, start=1):
            first = self.model.getJointId(f"arm{i}_joint1")
            out.append(float(sum(self.model.inertias[j].mass for j in range(first, first + n))))
        return out

    def summary(self) -> str:
        """Human-readable summary: DOF, masses, limits, frames and the default-layout rules."""
        m = self.model
        arms = self.spec.arms
        _, _, worst = holding_torques(self, self.q0, "weighted")
        _, _, eq = holding_torques(self, self.q0, "equal")
        chassis = self.spec.platform.size
        assert chassis is not None, "SystemSpec.__post_init__ sizes the chassis"
        lines = [
            f"system {self.spec.name}: L = {self.n_arms} x {self.spec.arm_label} on a planar "
            f"platform, one free object",
            f"  nq = {m.nq}, nv = {m.nv} (platform 3 + arms {sum(self.arm_dofs)} "
            f"(n_i = {list(self.arm_dofs)}) + object 6); robot DOF 6L+p = {self.nv_robot}",
            f"  platform mass (all rigidly attached) {self.platform_mass:.3f} kg, chassis "
            + " x ".join(f"{x:.3f}" for x in chassis)
            + " m",
            "  arm moving masses [kg]: " + ", ".join(f"{x:.3f}" for x in self.arm_masses()),
            f"  object mass {self.object_mass:.3f} kg, block "
            + " x ".join(f"{x:.3f}" for x in self.spec.obj.size)
            + " m, inertia diag [kg m^2] "
            + np.array2string(np.diag(self.object_inertia_body), precision=4),
        ]
        for name in dict.fromkeys(a.name for a in arms):
            a = next(x for x in arms if x.name == name)
            pay = "unknown" if a.payload_kg is None else f"{a.payload_kg:g} kg"
            lines.append(
                f"  {name}: n = {a.dof}, rated payload {pay}, efforts "
                f"{np.array2string(a.effort_limits, precision=1)} (N m | N), velocities "
                f"{np.array2string(a.velocity_limits, precision=2)}, armature [kg m^2] "
                f"{np.array2string(np.array(a.armature), precision=3)}"
            )
        lines += [
            "  platform drive limits: "
            + np.array2string(self.spec.platform.effort_limits, precision=1)
            + " [N, N, N m], speeds "
            + np.array2string(self.spec.platform.velocity_limits, precision=2)
            + " [m/s, m/s, rad/s]",
            f"  holding the object at q0: max |tau| / effort = {eq[0]:.2f} with the equal "
            f"split (arm {eq[1] + 1} joint {eq[2] + 1}), {worst[0]:.2f} with the "
            f"torque-weighted split (arm {worst[1] + 1} joint {worst[2] + 1})",
            f"  gravity {m.gravity.linear.tolist()} m/s^2",
            "  joints: " + ", ".join(m.names[1:]),
            "  grasp frames: "
            + ", ".join(f"arm{i}_grasp~object_grasp{i}" for i in range(1, self.n_arms + 1)),
            "  grasp offsets s_i (object axes) [m]: "
            + "; ".join(np.array2string(s, precision=3) for s in self.grasp_offsets_body),
            "  rules: " + PLATFORM_RULE + ";",
            "         " + OBJECT_RULE,
        ]
        return "\n".join(lines)


def joint_limit_margin(system: System, q: np.ndarray) -> float:
    """Smallest distance of any arm joint to its position limit [rad or m] at ``q``.

    min over arm joints of min(q_k - lower_k, upper_k - q_k); negative when a joint is
    outside its limits. ``q`` is a full configuration (nq,). The platform and the object
    have no position limits.
    """
    q = np.asarray(q, float)
    if q.shape != (system.nq,):
        raise ModelError(f"q must have shape ({system.nq},), got {q.shape}")
    lo, hi = system.model.lowerPositionLimit, system.model.upperPositionLimit
    return float(min(np.min(np.minimum(q[s] - lo[s], hi[s] - q[s])) for s in system.q_arms))


def holding_torques(system: System, q: np.ndarray, split: str = "weighted"):
    """Joint torques that hold the object still at ``q``, for a load split.

    tau_i = g_i(q) + J_i^T f_hi per arm, with g the gravity torques of the robot's own
    links, J_i the arm's grasp-frame Jacobian (world axes, at {e_i}) and f_h = G# f_b +
    W_bar^-1 N f_int a split of f_b = -m_b g (world axes, at the object COM) over the grasps
    (:func:`mobicoop.kernels.grasp.distribute_wrench`):

    * ``"equal"``: the report's equal split, f_int = 0 (eq. 26);
    * ``"weighted"``: f_int minimising sum_k (tau_k / effort_k)^2 over the arm joints, a
      linear least-squares problem; for L = 1 both are the same.

    Static only (no velocity, no acceleration): a necessary condition for holding.

    Returns:
        (tau, ratio, worst): tau, a list of (n_i,) arrays [N m or N]; ratio, a list of
        |tau_i| / effort_i; worst = (max ratio, arm index, joint index), 0-based.
    """
    from ..kernels.grasp import distribute_wrench

    if split not in ("equal", "weighted"):
        raise ModelError(f"split must be 'equal' or 'weighted', got {split!r}")
    model = system.model
    data = model.createData()
    L = system.n_arms
    g = pin.computeGeneralizedGravity(model, data, q)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    R_b = data.oMi[system.object_joint_id].rotation
    s = system.grasp_offsets_body @ R_b.T
    f_b = np.zeros(6)
    f_b[:3] = -system.object_mass * model.gravity.linear
    nI = 6 * (L - 1)
    s = np.ascontiguousarray(s)
    f_h = distribute_wrench(f_b, np.zeros(nI), s)
    Jt = [
        pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:, vs].T
        for fid, vs in zip(system.arm_grasp_ids, system.v_arms, strict=True)
    ]
    effort = [model.effortLimit[vs] for vs in system.v_arms]
    if split == "weighted" and L > 1:
        # f_h is affine in f_int: its columns by unit internal wrenches (f_b = 0).
        H = np.column_stack([distribute_wrench(np.zeros(6), np.ascontiguousarray(e), s) for e in np.eye(nI)])
        rows_a, rows_b = [], []
        for i in range(L):
            Di = 1.0 / effort[i][:, None]
            rows_a.append(Di * (Jt[i] @ H[6 * i : 6 * i + 6]))
            rows_b.append(Di[:, 0] * (g[system.v_arms[i]] + Jt[i] @ f_h[6 * i : 6 * i + 6]))
        f_int = np.linalg.lstsq(np.vstack(rows_a), -np.concatenate(rows_b), rcond=None)[0]
        f_h = distribute_wrench(f_b, f_int, s)
    taus, ratios, worst = [], [], (0.0, 0, 0)
    for i, vs in enumerate(system.v_arms):
        tau = g[vs] + Jt[i] @ f_h[6 * i : 6 * i + 6]
        ratio = np.abs(tau) / effort[i]
        k = int(np.argmax(ratio))
        if ratio[k] > worst[0]:
            worst = (float(ratio[k]), i, k)
        taus.append(tau)
        ratios.append(ratio)
    return taus, ratios, worst


def _arm_joint_names(spec: SystemSpec) -> list[list[str]]:
    return [[f"arm{i}_joint{k}" for k in range(1, n + 1)] for i, n in enumerate(spec.arm_dofs, start=1)]


def _build_model(urdf: str, spec: SystemSpec) -> pin.Model:
    model = pin.buildModelFromXML(urdf)
    expected = ["platform_joint"] + [n for arm in _arm_joint_names(spec) for n in arm]
    names = list(model.names)
    pos = [names.index(n) if n in names else -1 for n in expected]
    if -1 in pos or pos != list(range(pos[0], pos[0] + len(pos))) or "object_joint" not in names:
        missing = [n for n, p in zip(expected, pos, strict=True) if p < 0]
        raise ModelError(
            "unexpected joints in the URDF: need platform_joint then arm{i}_joint1..n_i for "
            f"i = 1..{spec.n_arms} in this order, and object_joint; "
            + (f"missing {missing[:6]}" if missing else f"order found: {names[1:]}")
        )
    armature = np.zeros(model.nv)
    for arm, joint_names in zip(spec.arms, _arm_joint_names(spec), strict=True):
        first = model.joints[model.getJointId(joint_names[0])].idx_v
        armature[first : first + arm.dof] = np.array(arm.armature, float)
    model.armature = armature
    return model


#: Joint-limit margin the grasp IK of a redundant arm keeps [rad or m].
IK_LIMIT_MARGIN = 0.05


def _solve_grasp_ik(model: pin.Model, spec: SystemSpec, system_ids) -> np.ndarray:
    """Arm joint positions that close every grasp exactly, platform at the origin.

    Damped Newton on log6 of the grasp error (LOCAL axes), each arm alone (the object pose
    is given): dq = (J^T J + lambda I)^-1 J^T e, the damped least-squares step, which for a
    redundant arm (n_i > 6) is the damped minimum-norm step. A redundant arm also pulls
    towards its nominal posture (the spec's ``ik_seed``) in the null space of J,
    dq += (I - J^+ J) k (q_nom - q) with k = 0.5, and is kept ``IK_LIMIT_MARGIN`` inside its
    joint limits (clipped each step) until the error is below 1e-6; then plain Newton
    steps close the grasp to 1e-13. For n_i = 6 the first phase is the plain iteration.

    Raises:
        UnreachableError: residual above 1e-10, a joint outside its limits, or a
            singular grasp (smallest of the 6 singular values of the 6 x n_i J_i < 1e-3).
    """
    data = model.createData()
    q = pin.neutral(model)
    R_obj = np.array(spec.object_rotation).reshape(3, 3)
    oMb = pin.SE3(R_obj, np.array(spec.object_xyz))
    jo = model.joints[model.getJointId("object_joint")]
    q[jo.idx_q : jo.idx_q + 7] = pin.SE3ToXYZQUAT(oMb)
    slices = []
    for arm, names in zip(spec.arms, _arm_joint_names(spec), strict=True):
        j1 = model.joints[model.getJointId(names[0])]
        qs = slice(j1.idx_q, j1.idx_q + arm.dof)
        vs = slice(j1.idx_v, j1.idx_v + arm.dof)
        q[qs] = arm.ik_seed
        slices.append((qs, vs))
    arm_ids, obj_ids = system_ids
    for i, (arm, (qs, vs)) in enumerate(zip(spec.arms, slices, strict=True)):
        target = oMb * model.frames[obj_ids[i]].placement
        lo = model.lowerPositionLimit[qs]
        hi = model.upperPositionLimit[qs]
        redundant = arm.dof > 6
        margin = np.minimum(IK_LIMIT_MARGIN, 0.25 * (hi - lo))
        q_nom = np.clip(np.array(arm.ik_seed, float), lo + margin, hi - margin)
        err: float | np.floating = np.inf
        for it in range(400):
            pin.framesForwardKinematics(model, data, q)
            cur = data.oMf[arm_ids[i]]
            e = pin.log6(cur.actInv(target)).vector
            err = np.linalg.norm(e)
            if err < 1e-13:
                break
            Jf = pin.computeFrameJacobian(model, data, q, arm_ids[i], pin.LOCAL)[:, vs]
            lam = 1e-6 if err < 1e-3 else 1e-3
            dq = np.linalg.solve(Jf.T @ Jf + lam * np.eye(arm.dof), Jf.T @ e)
            step = min(1.0, 0.5 / max(cast(float, np.linalg.norm(dq)), 1e-12))  # norm: a np.float64
            if redundant and (err > 1e-6 or it < 100):
                N = np.eye(arm.dof) - np.linalg.pinv(Jf) @ Jf
                q[qs] = np.clip(q[qs] + step * dq + N @ (0.5 * (q_nom - q[qs])), lo + margin, hi - margin)
            else:
                q[qs] += step * dq
        if err > 1e-10:
            raise UnreachableError(
                f"arm {i + 1} ({arm.name}) cannot reach its grasp on the object at mount "
                f"{spec.mounts[i].xyz} (residual {err:.3g}); move the mount or the object"
            )
        if np.any(q[qs] < lo) or np.any(q[qs] > hi):
            raise UnreachableError(
                f"arm {i + 1} ({arm.name}): the grasp is reached only outside the joint limits "
                f"(q = {np.round(q[qs], 3).tolist()}, limits {np.round(lo, 2).tolist()} .. "
                f"{np.round(hi, 2).tolist()})"
            )
        Jf = pin.computeFrameJacobian(model, data, q, arm_ids[i], pin.LOCAL_WORLD_ALIGNED)[:, vs]
        sv = np.linalg.svd(Jf, compute_uv=False)
        if sv[-1] < 1e-3:
            raise UnreachableError(
                f"arm {i + 1} ({arm.name}): the initial grasp is singular (smallest singular "
                f"value of the 6 x {arm.dof} J_i {sv[-1]:.2e}); move the mount or the object"
            )
    return q


def build_system(spec: SystemSpec, urdf: str | None = None) -> System:
    """Build a :class:`System` from a spec (URDF generated unless given).

    Checks the object against the arms' payload (its mass must not exceed the sum of the
    arms' :attr:`~mobicoop.model.arms.ArmSpec.capacity_kg`), then solves the initial grasp IK
    (:func:`_solve_grasp_ik`). (Whether the joints can hold it at rest is
    :func:`holding_torques`, printed by :meth:`System.summary`.)

    Raises:
        ModelError: bad joint order in the URDF, or an object beyond the arms' payload
            (names the object mass and each arm's capacity).
        UnreachableError: a grasp that cannot be closed inside the joint limits, or singular.
    """
    capacity = sum(a.capacity_kg for a in spec.arms)
    if spec.obj.mass > capacity * (1.0 + 1e-12):
        per_arm = ", ".join(f"{a.name} {a.capacity_kg:g} kg" for a in spec.arms)
        raise ModelError(
            f"an object of {spec.obj.mass:g} kg is beyond the arms' payload: the "
            f"{spec.n_arms} arms carry at most {capacity:g} kg together ({per_arm}); give a "
            "lighter obj"
        )
    urdf = system_urdf(spec) if urdf is None else urdf
    model = _build_model(urdf, spec)
    ids = (
        tuple(model.getFrameId(f"arm{i}_grasp") for i in range(1, spec.n_arms + 1)),
        tuple(model.getFrameId(f"object_grasp{i}") for i in range(1, spec.n_arms + 1)),
    )
    q0 = _solve_grasp_ik(model, spec, ids)
    q0.setflags(write=False)
    return System(spec=spec, model=model, urdf=urdf, q0=q0)


def load_system(arm="puma560", n_arms: int | None = None, **layout) -> System:
    """Load a mobile multi-arm system.

    The default (two PUMA 560) is read from the shipped ``mobile_dual_puma560.urdf``;
    other arms or L are generated from :func:`mobicoop.model.description.default_spec`.

    Args:
        arm: Arm name (see :data:`mobicoop.model.arms.ARM_NAMES`: puma560, ur5, ur10, panda,
            xarm7), an :class:`~mobicoop.model.arms.ArmSpec`, or one per mount for mixed arms,
            e.g. ``("puma560", "panda")``.
        n_arms: L >= 1 (default 2, or the number of arms given).
        **layout: Keyword arguments of :func:`~mobicoop.model.description.default_spec`.
    """
    spec = default_spec(arm, n_arms, **layout)
    if isinstance(arm, str) and arm == "puma560" and n_arms in (None, 2) and not layout:
        return build_system(spec, urdf_path("mobile_dual_puma560.urdf").read_text())
    return build_system(spec)
