"""Compliant contact between the object and a plane of the environment.

Trajectory-file section (optional, parsed strictly by :func:`parse_contact`)::

    "contact": {"point": [dx, dy, dz],        plane point: displacement [m] from the initial
                                               object COM, world axes
                "normal": [nx, ny, nz],       plane normal, world axes, pointing out of the
                                               surface toward the object (normalised here)
                "object_point": [x, y, z],    the object's contact point in its COM frame {E} [m]
                "stiffness": K, "damping": D, [N/m], [N s/m]
                "friction": mu,                Coulomb coefficient (>= 0)
                "force": F_d}                  desired normal contact force [N] (>= 0)

Model: depth delta = n . (p0 - p_c) of the object point p_c below the plane; in contact
(delta > 0) the normal force is f_n = max(0, K delta - D n . v_c) (no pull), the
tangential force a regularised Coulomb friction f_t = -mu f_n v_t / sqrt(|v_t|^2 +
v_eps^2), v_eps = 1 mm/s (a stiction-free approximation: below v_eps the friction is
viscous). The contact wrench is applied on the object at p_c; the simulators add its
generalized force to the object's entries (explicit: K / m_object is far below the
grasp springs' stiffness, omega dt << 1 at the default step for K up to 1e6 N/m on the
10 kg object).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import TrajectoryError
from ..kernels.lie import quat_to_matrix
from ..kernels.linalg import jit

__all__ = [
    "CONTACT_KEYS",
    "PlaneContact",
    "parse_contact",
    "contact_force",
    "contact_metrics",
    "contact_wrenches",
]

CONTACT_KEYS = ("point", "normal", "object_point", "stiffness", "damping", "friction", "force")
_V_EPS = 1e-3


def _vec3(d: dict, key: str, default=None) -> np.ndarray:
    x = d.get(key, default)
    if (
        not isinstance(x, list | tuple)
        or len(x) != 3
        or not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in x)
        or max(abs(v) for v in x) > 1e3
    ):
        raise TrajectoryError(
            f"contact.{key}: expected a list of 3 finite numbers (|x| <= 1e3), got {str(x)[:60]!r}"
        )
    return np.array([float(v) for v in x])


def _scalar(d: dict, key: str, default, lo_open: bool) -> float:
    x = d.get(key, default)
    ok = isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) and abs(x) <= 1e9
    if not ok or not (x > 0 if lo_open else x >= 0):
        raise TrajectoryError(
            f"contact.{key} must be a finite number {'>' if lo_open else '>='} 0, got {str(x)[:60]!r}"
        )
    return float(x)


@dataclass(frozen=True)
class PlaneContact:
    """A contact plane in world coordinates (anchored).

    Attributes: point (3,) a point of the plane [m]; normal (3,) unit, out of the surface;
    object_point (3,) in the object's COM frame [m]; stiffness [N/m], damping [N s/m],
    friction, force (desired normal force [N])."""

    point: tuple
    normal: tuple
    object_point: tuple
    stiffness: float
    damping: float
    friction: float
    force: float

    def as_dict(self) -> dict:
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in self.__dict__.items()}

    @classmethod
    def from_dict(cls, d: dict) -> PlaneContact:
        kw: dict[str, Any] = {k: (tuple(v) if isinstance(v, list) else v) for k, v in d.items()}
        return cls(**kw)

    def arrays(self):
        """(point, normal, object point, K, D, mu) as the compiled kernel takes them."""
        return (np.array(self.point), np.array(self.normal), np.array(self.object_point),
                self.stiffness, self.damping, self.friction)  # fmt: skip


def parse_contact(d) -> dict:
    """The validated "contact" section (relative plane point, unit normal, ...) as a dict
    of floats and 3-lists; :class:`~mobicoop.exceptions.TrajectoryError` names a bad or
    unknown key and the valid ones."""
    if not isinstance(d, dict):
        raise TrajectoryError(
            f"'contact' must be a JSON object with keys {list(CONTACT_KEYS)}, got {str(d)[:60]!r}"
        )
    extra = [k for k in d if k not in CONTACT_KEYS]
    if extra:
        raise TrajectoryError(f"unknown contact key {str(extra[0])[:60]!r}; valid keys: {list(CONTACT_KEYS)}")
    for k in ("point", "normal", "stiffness"):
        if k not in d:
            raise TrajectoryError(f"contact.{k} is required (keys: {list(CONTACT_KEYS)})")
    n = _vec3(d, "normal")
    norm = float(np.linalg.norm(n))
    if not norm > 1e-9:
        raise TrajectoryError(f"contact.normal must be a non-zero vector, got {d['normal']!r}")
    return {
        "point": _vec3(d, "point").tolist(),
        "normal": (n / norm).tolist(),
        "object_point": _vec3(d, "object_point", [0.0, 0.0, 0.0]).tolist(),
        "stiffness": _scalar(d, "stiffness", None, True),
        "damping": _scalar(d, "damping", 0.0, False),
        "friction": _scalar(d, "friction", 0.0, False),
        "force": _scalar(d, "force", 0.0, False),
    }


def anchored(section: dict | None, p0: np.ndarray) -> PlaneContact | None:
    """The contact of a parsed section with its plane point anchored at the initial object
    COM p0 (world)."""
    if section is None:
        return None
    s = dict(section)
    s["point"] = tuple((np.asarray(p0, float) + np.asarray(section["point"])).tolist())
    s["normal"] = tuple(section["normal"])
    s["object_point"] = tuple(section["object_point"])
    return PlaneContact(**s)


@jit
def contact_force(q, v, iq, iv, com, point, normal, opoint, K, D, mu):
    """(Q (6,) the generalized force on the object's free-flyer entries (LOCAL twist
    coordinates), f (3,) the contact force on the object at its contact point, world axes
    [N], depth [m]) at (q, v). ``com``: the object's COM in its joint frame."""
    R = quat_to_matrix(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6])
    pj = np.array([q[iq], q[iq + 1], q[iq + 2]])
    r_local = com + opoint
    r = R @ r_local
    pc = pj + r
    w = R @ np.array([v[iv + 3], v[iv + 4], v[iv + 5]])
    vc = R @ np.array([v[iv], v[iv + 1], v[iv + 2]]) + np.cross(w, r)
    depth = float(normal @ (point - pc))
    f = np.zeros(3)
    if depth > 0.0:
        vn = float(normal @ vc)
        fn = max(0.0, K * depth - D * vn)
        vt = vc - vn * normal
        f = fn * normal - (mu * fn / math.sqrt(float(vt @ vt) + _V_EPS * _V_EPS)) * vt
    Q = np.empty(6)
    Q[:3] = R.T @ f
    Q[3:] = R.T @ np.cross(r, f)
    return Q, f, depth


def contact_wrenches(result, system=None) -> np.ndarray | None:
    """(n, 6) the contact wrench on the object at its contact point, world axes [N, N m]
    ([force; 0]: a point contact), at the logged instants (from the logged q, v, the same
    formula as the simulators'); None for a run without a contact."""
    d = result.metadata.get("contact")
    if not d:
        return None
    c = PlaneContact.from_dict(d)
    system = system or result.system()
    A = result.arrays
    out = np.zeros((len(A["t"]), 6))
    com = np.array(system.model.inertias[system.object_joint_id].lever)
    iq, iv = system.q_object.start, system.v_object.start
    for k in range(out.shape[0]):
        out[k, :3] = contact_force(np.asarray(A["q"][k]), np.asarray(A["v"][k]), iq, iv, com, *c.arrays())[1]
    return out


def contact_metrics(result, system=None) -> dict:
    """``contact_force_error_max_N`` / ``_rms_N`` (|normal contact force - desired| over the
    logged instants) and ``contact_force_mean_N``; None without a contact."""
    W = contact_wrenches(result, system)
    if W is None or len(W) == 0:
        return {
            "contact_force_error_max_N": None,
            "contact_force_error_rms_N": None,
            "contact_force_mean_N": None,
        }
    c = PlaneContact.from_dict(result.metadata["contact"])
    fn = W[:, :3] @ np.array(c.normal)
    err = np.abs(fn - c.force)
    return {
        "contact_force_error_max_N": float(err.max()),
        "contact_force_error_rms_N": float(np.sqrt(np.mean(err**2))),
        "contact_force_mean_N": float(fn.mean()),
    }
