"""The overlays drawn over the robot in the viewer and the HTML export: desired and actual
object paths, the grasp wrenches as arrows (force and moment, scaled to a stated length),
frames as triads, the environment's contact plane and the compliant grasps' relative
displacement (magnified to :data:`_GAP_DRAWN_M`), all as meshcat geometry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from ..exceptions import ConfigurationError, MissingExtraError
from ..record.results import SimulationResult

ROBOT_NODE = "mobicoop"
OVERLAY_NODE = "overlays"
_AXIS_COLORS = (0xE02020, 0x20B020, 0x2040E0)
_FORCE_COLOR = 0xD02818
_MOMENT_COLOR = 0x8E3FD0
_PATH_DES_COLOR = 0x10A040
_PATH_ACT_COLOR = 0xF08010
_FLOOR_Z = 0.004
_HEAD_LENGTH = 0.05
_CONTACT_COLOR = 0x808890
_GAP_COLOR = 0x10A0C0
#: The largest compliant grasp displacement is drawn this long [m] (magnified).
_GAP_DRAWN_M = 0.08
_TINY = 1e-6


def _meshcat():
    """The meshcat modules used here, or :class:`MissingExtraError` (extra ``viz``)."""
    try:
        import meshcat
        import meshcat.animation
        import meshcat.geometry
        import meshcat.visualizer
    except ImportError as e:  # pragma: no cover - exercised without the extra only
        raise MissingExtraError("meshcat", "viz") from e
    return meshcat


def _rot_y_to(d: np.ndarray) -> np.ndarray:
    """A rotation taking the y axis (meshcat's cylinder axis) onto the unit vector d."""
    return pin.Quaternion.FromTwoVectors(np.array([0.0, 1.0, 0.0]), d).toRotationMatrix()


def _homogeneous(R: np.ndarray, p: ArrayLike, scale=(1.0, 1.0, 1.0)) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R @ np.diag(scale)
    T[:3, 3] = p
    return T


def _quat_xyzw(R: np.ndarray) -> list[float]:
    return [float(x) for x in pin.Quaternion(R).coeffs()]  # x, y, z, w (three.js order)


_Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class _Pose:
    """World pose of one animated meshcat node: rotation, position, non-uniform scale."""

    R: np.ndarray
    p: np.ndarray
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)

    def matrix(self) -> np.ndarray:
        return _homogeneous(self.R, self.p, self.scale)


class _Overlays:
    """Static geometry and per-sample node poses of the overlays of one result."""

    def __init__(self, system, result: SimulationResult, force_scale=None, moment_scale=None):
        self.system = system
        self.result = result
        self.L = system.n_arms
        f = np.asarray(result.f_h, float)
        self.force_scale = _arrow_scale("force_scale", force_scale, f[..., :3], 0.35)
        self.moment_scale = _arrow_scale("moment_scale", moment_scale, f[..., 3:], 0.25)
        A = result.arrays
        self.has_object_des = (
            "object_position_des" in A
            and bool(np.isfinite(A["object_position_des"]).any())
            and bool(np.isfinite(A["object_rotation_des"]).any())
        )
        self.has_platform_des = "platform_pose_des" in A and bool(np.isfinite(A["platform_pose_des"]).any())
        self._data = system.model.createData()
        #: the environment contact plane of the run (:mod:`mobicoop.model.contact`), or None
        self.contact = result.metadata.get("contact") or None
        #: compliant grasps: the displacement arm grasp -> object grasp, magnified by this
        gap = np.asarray(A["grasp_gap"], float) if "grasp_gap" in A else np.zeros((0, 2))
        compliant = (result.metadata.get("grasp") or {}).get("model") == "compliant"
        g_max = float(np.nanmax(gap[:, 0])) if compliant and gap.size else 0.0
        self.gap_scale = _GAP_DRAWN_M / g_max if g_max > 1e-12 else None

    # -------------------------------------------------------------- static objects
    def load(self, vis) -> None:
        """Create the overlay objects in meshcat visualizer ``vis``."""
        mg = _meshcat().geometry
        root = vis[OVERLAY_NODE]
        root.delete()
        _triad(root["object_actual"], length=0.35, radius=0.008, opacity=1.0)
        if self.has_object_des:
            _triad(root["object_desired"], length=0.42, radius=0.014, opacity=0.35)
        A = self.result.arrays
        if self.has_platform_des:
            _triad(root["platform_desired"], length=0.25, radius=0.01, opacity=0.4, axes=(0, 1))
            pts = _finite_rows(A["platform_pose_des"][:, :2])
            if len(pts) >= 2:
                root["platform_path_desired"].set_object(_floor_line(pts, _FLOOR_Z, _PATH_DES_COLOR))
        pts = _finite_rows(A["platform_pose"][:, :2])
        if len(pts) >= 2:
            root["platform_path_actual"].set_object(_floor_line(pts, 1.5 * _FLOOR_Z, _PATH_ACT_COLOR))
        if self.contact is not None:  # a 1.2 m square, 4 mm thick, under its point
            n = np.asarray(self.contact["normal"], float)
            R = _rot_y_to(n)  # the box's y along the normal
            p = np.asarray(self.contact["point"], float) - 0.002 * n
            node = root["contact_plane"]
            node.set_object(
                mg.Box([1.2, 0.004, 1.2]),
                mg.MeshLambertMaterial(color=_CONTACT_COLOR, opacity=0.45, transparent=True),
            )
            node.set_transform(_homogeneous(R, p))
        kinds = [("force", _FORCE_COLOR, 0.009), ("moment", _MOMENT_COLOR, 0.007)]
        if self.gap_scale is not None:
            kinds.append(("gap", _GAP_COLOR, 0.006))
        for i in range(1, self.L + 1):
            for kind, color, radius in kinds:
                mat = mg.MeshLambertMaterial(color=color)
                shaft = root[f"{kind}{i}_shaft"]["cylinder"]
                shaft.set_object(mg.Cylinder(1.0, radius), mat)
                shaft.set_transform(_homogeneous(np.eye(3), [0.0, 0.5, 0.0]))
                head = root[f"{kind}{i}_head"]["cone"]
                head.set_object(mg.Cylinder(_HEAD_LENGTH, radiusTop=0.0, radiusBottom=2.4 * radius), mat)
                head.set_transform(_homogeneous(np.eye(3), [0.0, _HEAD_LENGTH / 2, 0.0]))

    # -------------------------------------------------------------- poses per sample
    def poses(self, k: int) -> dict[str, _Pose]:
        """Pose of every animated overlay node at sample k (paths relative to ``overlays``)."""
        A, sysm = self.result.arrays, self.system
        out: dict[str, _Pose] = {}
        op = _last_finite(A["object_pose"], k)
        if op is not None:
            M = pin.XYZQUATToSE3(op)  # xyz + quaternion xyzw
            out["object_actual"] = _Pose(M.rotation, M.translation)
        if self.has_object_des:
            p, R = _last_finite(A["object_position_des"], k), _last_finite(A["object_rotation_des"], k)
            if p is not None and R is not None:
                out["object_desired"] = _Pose(R, p)
        if self.has_platform_des:
            pose = _last_finite(A["platform_pose_des"], k)
            if pose is not None:
                c, s = math.cos(pose[2]), math.sin(pose[2])
                out["platform_desired"] = _Pose(
                    np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]),
                    np.array([pose[0], pose[1], 2 * _FLOOR_Z]),
                )
        q = _last_finite(A["q"], k)
        pin.framesForwardKinematics(sysm.model, self._data, sysm.q0 if q is None else q)
        for i in range(self.L):
            g = self._data.oMf[sysm.object_grasp_ids[i]].translation.copy()
            w = np.asarray(A["f_h"][k, i], float)
            out.update(_arrow_poses(f"force{i + 1}", g, w[:3], self.force_scale))
            out.update(_arrow_poses(f"moment{i + 1}", g, w[3:], self.moment_scale))
            if self.gap_scale is not None:  # compliant grasp: arm grasp point -> object's, magnified
                a = self._data.oMf[sysm.arm_grasp_ids[i]].translation
                out.update(_arrow_poses(f"gap{i + 1}", a, g - a, self.gap_scale))
        return out


def _arrow_scale(name: str, given, vectors: np.ndarray, longest: float) -> float:
    """Arrow length per unit [m/N or m/(N m)]: ``given``, or the one that draws the largest
    finite vector ``longest`` metres long."""
    if given is not None:
        ok = isinstance(given, int | float) and not isinstance(given, bool) and math.isfinite(given)
        if not ok or given < 0:
            raise ConfigurationError(f"{name} must be a non-negative number, got {given!r}")
        return float(given)
    n = np.linalg.norm(vectors.reshape(-1, 3), axis=1) if vectors.size else np.zeros(0)
    n = n[np.isfinite(n)]
    top = float(n.max()) if n.size else 0.0
    return longest / top if top > 0 else 0.0


def _arrow_poses(name: str, origin: np.ndarray, vec: np.ndarray, scale: float) -> dict[str, _Pose]:
    n = float(np.linalg.norm(vec))
    length = n * scale
    if not (math.isfinite(length) and length > 1e-9):
        hidden = (_TINY, _TINY, _TINY)
        return {
            f"{name}_shaft": _Pose(np.eye(3), origin, hidden),
            f"{name}_head": _Pose(np.eye(3), origin, hidden),
        }
    d = vec / n
    R = _rot_y_to(d)
    head = min(_HEAD_LENGTH, length)
    shaft = max(length - head, _TINY)
    return {
        f"{name}_shaft": _Pose(R, origin, (1.0, shaft, 1.0)),
        f"{name}_head": _Pose(R, origin + shaft * d, (head / _HEAD_LENGTH,) * 3),
    }


def _finite_rows(x: np.ndarray) -> np.ndarray:
    x = np.asarray(x, float)
    return x[np.all(np.isfinite(x.reshape(len(x), -1)), axis=1)]


def _last_finite(x: np.ndarray, k: int):
    """x[j] for the last j <= k whose entries are all finite (None if there is none)."""
    for j in range(k, -1, -1):
        if np.all(np.isfinite(x[j])):
            return np.asarray(x[j], float)
    return None


def _floor_line(xy: np.ndarray, z: float, color: int):
    mg = _meshcat().geometry
    pts = np.column_stack([xy, np.full(len(xy), z)]).T.astype(np.float32)
    return mg.Line(mg.PointsGeometry(pts), mg.LineBasicMaterial(color=color, linewidth=3))


def _triad(node, length: float, radius: float, opacity: float, axes=(0, 1, 2)) -> None:
    """Three cylinders along x, y, z of ``node`` (meshcat cylinders lie along y)."""
    mg = _meshcat().geometry
    to_axis = {
        0: np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),  # y -> x
        1: np.eye(3),
        2: np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),
    }  # y -> z
    for a in axes:
        mat = mg.MeshLambertMaterial(color=_AXIS_COLORS[a], opacity=opacity)
        child = node["xyz"[a]]
        child.set_object(mg.Cylinder(length, radius), mat)
        child.set_transform(_homogeneous(to_axis[a], to_axis[a] @ np.array([0.0, length / 2, 0.0])))
