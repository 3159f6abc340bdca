"""The system model: an immutable description built from a :class:`SystemSpec` URDF.

:class:`System` holds the Pinocchio model (URDF + armature), the index maps of the
platform, each arm and the object in q and v, the grasp frame ids, the object inertia,
and an initial configuration in which every grasp closes exactly (solved by IK).

Joint order is that of ``pin.buildModelFromUrdf`` on the URDF (Pinocchio visits the world's
children by link name, so the object comes first): object free-flyer (q: xyz, quaternion
xyzw; v: LOCAL twist), platform planar joint (q: x, y, cos, sin; v: body-frame twist vx, vy,
wz), arm 1 joints 1..6, ..., arm L joints 1..6. Never index by hand: use the slices below.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path

import numpy as np
import pinocchio as pin

from .description import SystemSpec, default_spec, system_urdf
from .exceptions import FrameNotFoundError, ModelError, UnreachableError

__all__ = ["System", "load_system", "build_system", "urdf_path", "SHIPPED_URDFS"]

SHIPPED_URDFS = ("puma560.urdf", "mobile_dual_puma560.urdf")


def urdf_path(name: str = "mobile_dual_puma560.urdf") -> Path:
    """Path of a shipped URDF: inside the installed package, or ``models/urdf`` of a checkout."""
    if name not in SHIPPED_URDFS:
        raise ModelError(f"unknown shipped URDF {name!r}; valid choices: {list(SHIPPED_URDFS)}")
    packaged = resources.files("mobicoop") / "models" / "urdf" / name
    if packaged.is_file():
        return Path(str(packaged))
    source = Path(__file__).resolve().parent.parent / "models" / "urdf" / name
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
        nq, nv: Sizes of the whole model (object included).
        nv_robot: 3 + 6L, the report's 6L + p (platform + arms, object excluded).
        q_platform, v_platform: slices of the platform in q (4) and v (3).
        q_arms, v_arms: slices of each arm in q and v (6 each).
        q_object, v_object: slices of the object's free-flyer in q (7) and v (6).
        arm_grasp_ids, object_grasp_ids, ft_sensor_ids: frame ids, one per arm.
        arm_joint_ids: Pinocchio joint id of each arm's last joint (carries the gripper).
        object_joint_id, platform_joint_id: joint ids.
        q0: Initial configuration, every grasp closed.
    """

    spec: SystemSpec
    model: pin.Model
    urdf: str
    q0: np.ndarray

    @property
    def n_arms(self) -> int:
        return self.spec.n_arms

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def nv(self) -> int:
        return self.model.nv

    @property
    def nv_robot(self) -> int:
        return 3 + 6 * self.n_arms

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
        return tuple(slice(self._jq(f"arm{i}_joint1").start, self._jq(f"arm{i}_joint6").stop)
                     for i in range(1, self.n_arms + 1))

    @cached_property
    def v_arms(self) -> tuple[slice, ...]:
        return tuple(slice(self._jv(f"arm{i}_joint1").start, self._jv(f"arm{i}_joint6").stop)
                     for i in range(1, self.n_arms + 1))

    @cached_property
    def v_robot(self) -> slice:
        """Platform then arms in v: the report's theta-dot (6L + p)."""
        return slice(self.v_platform.start, self.v_platform.start + self.nv_robot)

    @cached_property
    def q_robot(self) -> slice:
        return slice(self.q_platform.start, self.q_platform.start + 4 + 6 * self.n_arms)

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
        return np.array([self.model.frames[f].placement.translation
                         for f in self.object_grasp_ids])

    @cached_property
    def platform_mass(self) -> float:
        """Mass rigidly attached to the platform joint [kg]."""
        return float(self.model.inertias[self.platform_joint_id].mass)

    def arm_masses(self) -> list[float]:
        """Moving mass of each arm incl. sensor and gripper [kg]."""
        out = []
        for i in range(self.n_arms):
            first = self.model.getJointId(f"arm{i + 1}_joint1")
            out.append(float(sum(self.model.inertias[j].mass for j in range(first, first + 6))))
        return out

    def summary(self) -> str:
        """Human-readable summary: DOF, masses, frames."""
        m = self.model
        lines = [
            f"system {self.spec.name}: L = {self.n_arms} x {self.spec.arm.name} on a planar "
            f"platform, one free object",
            f"  nq = {m.nq}, nv = {m.nv} (platform 3 + arms {6 * self.n_arms} + object 6); "
            f"robot DOF 6L+p = {self.nv_robot}",
            f"  platform mass (all rigidly attached) {self.platform_mass:.3f} kg",
            "  arm moving masses [kg]: "
            + ", ".join(f"{x:.3f}" for x in self.arm_masses()),
            f"  object mass {self.object_mass:.3f} kg, inertia diag [kg m^2] "
            + np.array2string(np.diag(self.object_inertia_body), precision=4),
            f"  armature [kg m^2]: {np.array2string(m.armature[self.v_arms[0]], precision=3)} per arm",
            f"  gravity {m.gravity.linear.tolist()} m/s^2",
            "  joints: " + ", ".join(m.names[1:]),
            "  grasp frames: " + ", ".join(
                f"arm{i}_grasp~object_grasp{i}" for i in range(1, self.n_arms + 1)),
            "  grasp offsets s_i (object axes) [m]: "
            + "; ".join(np.array2string(s, precision=3) for s in self.grasp_offsets_body),
        ]
        return "\n".join(lines)


def _build_model(urdf: str, spec: SystemSpec) -> pin.Model:
    model = pin.buildModelFromXML(urdf)
    expected = ["platform_joint"] + [f"arm{i}_joint{k}" for i in range(1, spec.n_arms + 1)
                                     for k in range(1, 7)]
    names = list(model.names)
    pos = [names.index(n) if n in names else -1 for n in expected]
    if -1 in pos or pos != list(range(pos[0], pos[0] + len(pos))) or "object_joint" not in names:
        raise ModelError(f"unexpected joint order in URDF: {names}")
    armature = np.zeros(model.nv)
    first = model.joints[model.getJointId("arm1_joint1")].idx_v
    armature[first:first + 6 * spec.n_arms] = np.tile(np.array(spec.arm.armature, float),
                                                      spec.n_arms)
    model.armature = armature
    return model


def _solve_grasp_ik(model: pin.Model, spec: SystemSpec, system_ids) -> np.ndarray:
    """Arm angles that close every grasp exactly, platform at the origin.

    Damped Newton on log6 of the grasp error, each arm alone (the object pose is given).
    """
    data = model.createData()
    q = pin.neutral(model)
    R_obj = np.array(spec.object_rotation).reshape(3, 3)
    oMb = pin.SE3(R_obj, np.array(spec.object_xyz))
    jo = model.joints[model.getJointId("object_joint")]
    q[jo.idx_q:jo.idx_q + 7] = pin.SE3ToXYZQUAT(oMb)
    qa = model.joints[model.getJointId("arm1_joint1")].idx_q
    va = model.joints[model.getJointId("arm1_joint1")].idx_v
    for i in range(spec.n_arms):
        q[qa + 6 * i:qa + 6 * i + 6] = spec.arm.ik_seed
    arm_ids, obj_ids = system_ids
    for i in range(spec.n_arms):
        qs = slice(qa + 6 * i, qa + 6 * i + 6)
        vs = slice(va + 6 * i, va + 6 * i + 6)
        target = oMb * model.frames[obj_ids[i]].placement
        err = np.inf
        for _ in range(200):
            pin.framesForwardKinematics(model, data, q)
            cur = data.oMf[arm_ids[i]]
            e = pin.log6(cur.actInv(target)).vector
            err = np.linalg.norm(e)
            if err < 1e-13:
                break
            Jf = pin.computeFrameJacobian(model, data, q, arm_ids[i], pin.LOCAL)[:, vs]
            lam = 1e-6 if err < 1e-3 else 1e-3
            dq = np.linalg.solve(Jf.T @ Jf + lam * np.eye(6), Jf.T @ e)
            step = min(1.0, 0.5 / max(np.linalg.norm(dq), 1e-12))
            q[qs] += step * dq
        if err > 1e-10:
            raise UnreachableError(
                f"arm {i + 1} ({spec.arm.name}) cannot reach its grasp on the object at mount "
                f"{spec.mounts[i].xyz} (residual {err:.3g}); move the mount or the object"
            )
        lo = model.lowerPositionLimit[qs]
        hi = model.upperPositionLimit[qs]
        if np.any(q[qs] < lo) or np.any(q[qs] > hi):
            raise UnreachableError(
                f"arm {i + 1}: the grasp is reached only outside the joint limits "
                f"(q = {np.round(q[qs], 3).tolist()}, limits {np.round(lo, 2).tolist()} .. "
                f"{np.round(hi, 2).tolist()})"
            )
        Jf = pin.computeFrameJacobian(model, data, q, arm_ids[i], pin.LOCAL_WORLD_ALIGNED)[:, vs]
        sv = np.linalg.svd(Jf, compute_uv=False)
        if sv[-1] < 1e-3:
            raise UnreachableError(
                f"arm {i + 1}: the initial grasp is singular (smallest singular value of J_i "
                f"{sv[-1]:.2e}); move the mount or the object"
            )
    return q


def build_system(spec: SystemSpec, urdf: str | None = None) -> System:
    """Build a :class:`System` from a spec (URDF generated unless given)."""
    urdf = system_urdf(spec) if urdf is None else urdf
    model = _build_model(urdf, spec)
    ids = (
        tuple(model.getFrameId(f"arm{i}_grasp") for i in range(1, spec.n_arms + 1)),
        tuple(model.getFrameId(f"object_grasp{i}") for i in range(1, spec.n_arms + 1)),
    )
    q0 = _solve_grasp_ik(model, spec, ids)
    q0.setflags(write=False)
    return System(spec=spec, model=model, urdf=urdf, q0=q0)


def load_system(arm: str = "puma560", n_arms: int = 2, **layout) -> System:
    """Load a mobile multi-arm system.

    The default (two PUMA 560) is read from the shipped ``mobile_dual_puma560.urdf``;
    other arms or L are generated from :func:`mobicoop.description.default_spec`.

    Args:
        arm: Arm name, see :data:`mobicoop.arms.ARM_NAMES`.
        n_arms: L >= 1.
        **layout: Keyword arguments of :func:`~mobicoop.description.default_spec`.
    """
    spec = default_spec(arm, n_arms, **layout)
    if arm == "puma560" and n_arms == 2 and not layout:
        return build_system(spec, urdf_path("mobile_dual_puma560.urdf").read_text())
    return build_system(spec)
