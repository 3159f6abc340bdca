"""Simulation results, their metrics and the ``.npz`` log.

Log schema (``SimulationResult.save``; keys marked * are the public contract), N samples
at the control instants, joint order of ``pin.buildModelFromUrdf`` on the system URDF:

===========================  ==============  ==========================================
key                          shape           meaning
===========================  ==============  ==========================================
``t`` *                      (N,)            time [s]
``q`` *                      (N, nq)         configuration
``v`` *                      (N, nv)         velocity (Pinocchio coordinates)
``a`` *                      (N, nv)         acceleration at (q, v, tau) of the sample
``tau`` *                    (N, nv)         applied generalized forces, 0 on the object
``f_h`` *                    (N, L, 6)       [force, moment] by arm i ON the object at
                                             ``object_grasp{i}``, world axes [N, N m]
``armature`` *               (nv,)           motor + drive inertias [kg m^2]
``gravity`` *                (3,)            [m/s^2]
``f_h_measured``             (N, L, 6)       what the controller saw (noise, bias, latency)
``object_pose``              (N, 7)          object COM xyz + quaternion xyzw
``object_velocity``          (N, 6)          [r_dot; omega] world axes
``platform_pose``            (N, 3)          (x, y, phi)
``internal_wrench``          (N, 6(L-1))     f_int = N^+ W_bar f_h of the true wrenches
``*_des``                    ...             desired values (NaN when no controller gave any)
``*_error``                  (N,)            error norms used by the metrics
``grasp_gap``                (N, 2)          max loop gap: translation [m], rotation [rad]
``stable``, ``reason``,      ()              run outcome; ``fail_time_s`` is NaN if stable
``fail_time_s``
===========================  ==============  ==========================================
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .exceptions import ConfigurationError

__all__ = ["SimulationResult", "METRIC_KEYS", "check_writable", "write_atomic", "write_json_atomic"]

METRIC_KEYS = (
    "stable", "reason", "object_position_error_max_m", "object_position_error_rms_m",
    "object_orientation_error_max_rad", "platform_position_error_max_m",
    "platform_yaw_error_max_rad", "internal_force_error_max_N", "internal_force_error_rms_N",
    "internal_moment_error_max_Nm", "grasp_gap_max", "wall_time_s", "sim_time_s",
)


@dataclass
class SimulationResult:
    """Time series of one run plus its outcome. ``arrays`` holds the log keys above."""

    arrays: dict
    n_arms: int
    armature: np.ndarray
    gravity: np.ndarray
    stable: bool
    reason: str
    fail_time_s: float | None
    wall_time_s: float
    has_desired: bool
    metadata: dict = field(default_factory=dict)

    def __getattr__(self, name):
        arrays = self.__dict__.get("arrays", {})
        if name in arrays:
            return arrays[name]
        raise AttributeError(name)

    @property
    def sim_time_s(self) -> float:
        """Simulated time covered [s]."""
        t = self.arrays["t"]
        if len(t) == 0:
            return 0.0
        return float(t[-1] + 1.0 / self.metadata.get("rate_hz", 1.0))

    def metrics(self) -> dict:
        """The metrics dict (keys :data:`METRIC_KEYS`), over every logged sample."""
        A = self.arrays

        def mx(key):
            x = A[key]
            return float(np.max(x)) if len(x) else 0.0

        def rms(key):
            x = A[key]
            return float(np.sqrt(np.mean(x**2))) if len(x) else 0.0

        return {
            "stable": bool(self.stable),
            "reason": self.reason if not self.stable else "",
            "object_position_error_max_m": mx("object_position_error"),
            "object_position_error_rms_m": rms("object_position_error"),
            "object_orientation_error_max_rad": mx("object_orientation_error"),
            "platform_position_error_max_m": mx("platform_position_error"),
            "platform_yaw_error_max_rad": mx("platform_yaw_error"),
            "internal_force_error_max_N": mx("internal_force_error"),
            "internal_force_error_rms_N": rms("internal_force_error"),
            "internal_moment_error_max_Nm": mx("internal_moment_error"),
            "grasp_gap_max": float(np.max(A["grasp_gap"])) if len(A["grasp_gap"]) else 0.0,
            "wall_time_s": float(self.wall_time_s),
            "sim_time_s": self.sim_time_s,
            **({"fail_time_s": float(self.fail_time_s)} if not self.stable else {}),
        }

    def save(self, path: str | os.PathLike) -> Path:
        """Write the ``.npz`` log atomically (temp file in the same folder, then rename)."""
        path = Path(path)
        payload = dict(self.arrays)
        payload.update(
            armature=self.armature, gravity=self.gravity, stable=np.array(self.stable),
            reason=np.array(self.reason),
            fail_time_s=np.array(np.nan if self.fail_time_s is None else self.fail_time_s),
            metadata=np.array(json.dumps(self.metadata, default=_json_default)),
        )

        def write(f):
            np.savez_compressed(f, **payload)

        write_atomic(path, write, binary=True)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike) -> SimulationResult:
        with np.load(path, allow_pickle=False) as z:
            d = {k: z[k] for k in z.files}
        meta = json.loads(str(d.pop("metadata")))
        arm, grav = d.pop("armature"), d.pop("gravity")
        stable, reason, ft = bool(d.pop("stable")), str(d.pop("reason")), float(d.pop("fail_time_s"))
        return cls(arrays=d, n_arms=d["f_h"].shape[1], armature=arm, gravity=grav,
                   stable=stable, reason=reason, fail_time_s=None if math.isnan(ft) else ft,
                   wall_time_s=float(meta.get("wall_time_s", 0.0)),
                   has_desired=bool(np.isfinite(d["object_position_des"]).any()), metadata=meta)


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


def check_writable(path: str | os.PathLike) -> Path:
    """Raise :class:`ConfigurationError` unless ``path``'s folder exists and is writable."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ConfigurationError(f"cannot write {str(path)!r}: folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK):
        raise ConfigurationError(f"cannot write {str(path)!r}: folder {str(folder)!r} is not writable")
    if path.is_dir():
        raise ConfigurationError(f"cannot write {str(path)!r}: it is a directory")
    return path


def write_atomic(path: Path, writer, binary: bool = False) -> None:
    """Write through ``writer(file)`` into a temp file next to ``path``, then rename."""
    path = Path(path)
    check_writable(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb" if binary else "w") as f:
            writer(f)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual file mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_json_atomic(path: Path, obj) -> None:
    write_atomic(Path(path), lambda f: json.dump(obj, f, indent=2, default=_json_default))
