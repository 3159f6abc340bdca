"""Grasp models and their limits: the settings of a rigid or compliant grasp
(:class:`GraspSpec`), the default compliance of a padded parallel gripper, and the
pad-contact slip margins of a grasp wrench (for rigid and compliant grasps alike).

This module knows no simulator: the metrics and the verdict read the slip margins from a
run's logged grasp wrenches (:func:`grasp_slip_metrics`, :func:`slip_check`), and
:mod:`mobicoop.sim.compliance` builds the compliant plant from a :class:`GraspSpec`.

Default stiffness and damping: derived (no measured gripper-pad figure was available to
us), for a parallel gripper closing two elastomer pads on the object, with the F/T
sensor in series taken as much stiffer (industrial six-axis sensors are typically
1e6-1e7 N/m; not sourced here) so the pads set the compliance. Assumptions: pad
60 mm x 60 mm (side a), thickness t = 3 mm, Young's modulus E = 4 MPa (a Shore-60A
rubber), shear modulus G = E/3 (incompressible), two pads in parallel, grip width
w = 0.1 m between the pads. Grasp-frame z is the approach axis (the URDF's
``object_grasp{i}`` z points into the object from the gripper), the pads' normal::

    k_z  = 2 E a^2 / t                   = 9.6e6 N/m      (pad compression)
    k_xy = 2 G a^2 / t                   = 3.2e6 N/m      (pad shear)
    k_rz = 2 G (a^4/6) / t               = 1920 N m/rad   (pad torsion)
    k_rx, k_ry = 2 E (a^4/12) / t + 2 G a^2/t (w/2)^2 = 10880 N m/rad (pad tilt + shear across the width)

Damping: c = 2 zeta sqrt(k m) with zeta = 0.2 (an elastomer loss factor of ~0.4) and the
reference mass m = 1.39 kg (the PUMA wrist link) / inertia 0.01 kg m^2.

Grasp limits (:func:`slip_margins`): each grasp a pad contact on its grasp frame (normal
z, pointing into the object), preloaded by the gripper's grip force N0: the normal force
N = N0 + f_z (f the wrench of the arm on the object in grasp-frame axes); the contact
holds while N > 0, ||f_xy|| <= mu N (Coulomb cone), the centre of pressure
(-m_y / N, m_x / N) inside the pad half-sizes (b_x, b_y), and |m_z| <= mu r_t N
(torsional friction, r_t = 0.38 x the pad side: the mean distance of a uniformly pressed
square from its centre). The margin of a grasp is the smallest normalised slack of these
conditions, 1 - max(||f_xy|| / (mu N), |m_y| / (b_x N), |m_x| / (b_y N), |m_z| / (mu r_t N))
(1: unloaded, 0: on a boundary, < 0: slipping; N <= 0: -1 - |N| / N0, separated). The
conditions are checked separately (the coupling of tangential force and torsion in a
soft contact is neglected: the model is optimistic there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from ..exceptions import ConfigurationError

__all__ = [
    "GRASP_MODELS",
    "DEFAULT_STIFFNESS",
    "DEFAULT_DAMPING",
    "COMPLIANT_GAP_BOUND",
    "GraspSpec",
    "slip_margins",
    "grasp_slip_metrics",
    "slip_check",
]

GRASP_MODELS = ("rigid", "compliant")

_A, _T, _E, _W = 0.06, 0.003, 4e6, 0.1  # pad side, thickness [m], Young's modulus [Pa], grip width [m]
_G = _E / 3.0
_KT = 2 * _G * _A**2 / _T
#: Default grasp stiffness (x, y, z [N/m], rx, ry, rz [N m/rad]), grasp frame (derived: module docstring).
DEFAULT_STIFFNESS = (
    _KT,
    _KT,
    2 * _E * _A**2 / _T,
    2 * _E * (_A**4 / 12) / _T + _KT * (_W / 2) ** 2,
    2 * _E * (_A**4 / 12) / _T + _KT * (_W / 2) ** 2,
    2 * _G * (_A**4 / 6) / _T,
)
_ZETA, _M_REF, _I_REF = 0.2, 1.39, 0.01
#: Default grasp damping (x, y, z [N s/m], rx, ry, rz [N m s/rad]): 2 zeta sqrt(k m).
DEFAULT_DAMPING = tuple(
    2 * _ZETA * math.sqrt(k * (_M_REF if j < 3 else _I_REF)) for j, k in enumerate(DEFAULT_STIFFNESS)
)
#: Stability bound on the grasp displacement of compliant grasps [m | rad] (the rigid
#: loops' 1 mm bound is a loop-closure check, not a limit of a spring).
COMPLIANT_GAP_BOUND = 0.1


def _six(name: str, x, default) -> tuple[float, ...]:
    """A 6-vector of positive finite floats from a scalar, a 6-sequence or None."""
    if x is None:
        return tuple(float(v) for v in default)
    if isinstance(x, bool):
        raise ConfigurationError(f"{name} must be a number > 0 or 6 numbers > 0, got {x!r}")
    vals = [x] * 6 if isinstance(x, int | float) else x
    try:
        out = tuple(float(v) for v in vals)
    except (TypeError, ValueError):
        raise ConfigurationError(f"{name} must be a number > 0 or 6 numbers > 0, got {x!r}") from None
    if (
        len(out) != 6
        or any(isinstance(v, bool) for v in vals)
        or not all(math.isfinite(v) and v >= 0 for v in out)
    ):
        raise ConfigurationError(
            f"{name} must be a number >= 0 or 6 numbers >= 0 (x, y, z, rx, ry, rz, grasp frame), got {x!r}"
        )
    return out


def _positive(name: str, x, lo_open: bool = True) -> float:
    if (
        isinstance(x, bool)
        or not isinstance(x, int | float)
        or not math.isfinite(x)
        or not (x > 0 if lo_open else x >= 0)
    ):
        raise ConfigurationError(f"{name} must be a finite number {'>' if lo_open else '>='} 0, got {x!r}")
    return float(x)


@dataclass(frozen=True)
class GraspSpec:
    """The grasps of a run.

    Attributes:
        model: "rigid" (the report's 6-D loops) or "compliant" (spring-dampers).
        stiffness: (6,) K per grasp-frame axis [N/m x3, N m/rad x3] (a scalar: all six);
            None: :data:`DEFAULT_STIFFNESS`. Compliant grasps only.
        damping: (6,) D [N s/m x3, N m s/rad x3]; None: :data:`DEFAULT_DAMPING`.
        friction: Pad friction coefficient mu (0.8, rubber on a dry surface, assumed).
        pad_m: Pad half-sizes (b_x, b_y) [m] along grasp x, y (30 mm: the 60 mm pad).
        preload_N: Grip force pressing the pads on the object [N] (800 N, assumed).
    """

    model: str = "rigid"
    stiffness: tuple | float | None = None
    damping: tuple | float | None = None
    friction: float = 0.8
    pad_m: tuple = (_A / 2, _A / 2)
    preload_N: float = 800.0

    def __post_init__(self):
        if not isinstance(self.model, str) or self.model not in GRASP_MODELS:
            raise ConfigurationError(
                f"unknown grasp model {self.model!r}; valid choices: {list(GRASP_MODELS)}"
            )
        object.__setattr__(self, "stiffness", _six("grasp stiffness", self.stiffness, DEFAULT_STIFFNESS))
        object.__setattr__(self, "damping", _six("grasp damping", self.damping, DEFAULT_DAMPING))
        if self.model == "compliant" and min(cast(tuple, self.stiffness)) <= 0:
            raise ConfigurationError(
                f"compliant grasp stiffness must be > 0 on every axis, got {self.stiffness}"
            )
        object.__setattr__(self, "friction", _positive("grasp friction coefficient", self.friction))
        pad = self.pad_m
        pad = (pad, pad) if isinstance(pad, int | float) and not isinstance(pad, bool) else pad
        try:
            pad = tuple(
                _positive("grasp pad half-size [m]", float(p) if not isinstance(p, bool) else p) for p in pad
            )
        except TypeError:
            raise ConfigurationError(
                f"grasp pad half-sizes must be one or two numbers > 0 [m], got {self.pad_m!r}"
            ) from None
        if len(pad) != 2:
            raise ConfigurationError(
                f"grasp pad half-sizes must be one or two numbers > 0 [m], got {self.pad_m!r}"
            )
        object.__setattr__(self, "pad_m", pad)
        object.__setattr__(self, "preload_N", _positive("grasp preload [N]", self.preload_N))

    @property
    def torsion_radius_m(self) -> float:
        """r_t [m]: torsional friction moment = mu r_t N (0.38 x the pad's mean side)."""
        return 0.38 * (self.pad_m[0] + self.pad_m[1])

    def as_dict(self) -> dict:
        return {
            "model": self.model,
            "stiffness": list(cast(tuple, self.stiffness)),
            "damping": list(cast(tuple, self.damping)),
            "friction": self.friction,
            "pad_m": list(self.pad_m),
            "preload_N": self.preload_N,
        }

    @classmethod
    def from_dict(cls, d: dict | None) -> GraspSpec:
        """The spec of a result's ``metadata["grasp"]`` (None: the defaults)."""
        if not d:
            return cls()
        kw: dict[str, Any] = {k: (tuple(v) if isinstance(v, list) else v) for k, v in d.items()}
        return cls(**kw)


# ----------------------------------------------------------------------------- kinematics


# ----------------------------------------------------------------------------- limits
def slip_margins(f_grasp: np.ndarray, spec: GraspSpec) -> np.ndarray:
    """Slip margins (..., L) of grasp wrenches ``f_grasp`` (..., L, 6): the wrench of each
    arm on the object at its grasp point in GRASP-FRAME axes (module docstring; z the
    normal, into the object). 1 unloaded, 0 on a limit, < 0 slipping or separated."""
    f = np.asarray(f_grasp, float)
    mu, (bx, by), N0 = spec.friction, spec.pad_m, spec.preload_N
    N = N0 + f[..., 2]
    Np = np.where(N > 0, N, 1.0)
    ratio = np.maximum.reduce(
        [
            np.hypot(f[..., 0], f[..., 1]) / (mu * Np),
            np.abs(f[..., 4]) / (bx * Np),
            np.abs(f[..., 3]) / (by * Np),
            np.abs(f[..., 5]) / (mu * spec.torsion_radius_m * Np),
        ]
    )
    return np.where(N > 0, 1.0 - ratio, -1.0 - np.abs(N) / N0)


def _to_grasp_axes(system, q_log: np.ndarray, f_world: np.ndarray) -> np.ndarray:
    """(n, L, 6) world-axes wrenches at the object grasp points rotated into each
    ``object_grasp{i}`` frame's axes, along the logged configurations (n, nq)."""
    quat = np.asarray(q_log)[:, system.q_object][:, 3:7]  # x, y, z, w
    x, y, z, w = quat.T
    R = np.empty((quat.shape[0], 3, 3))  # the unit quaternion's rotation, vectorised
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - z * w)
    R[:, 0, 2] = 2 * (x * z + y * w)
    R[:, 1, 0] = 2 * (x * y + z * w)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - x * w)
    R[:, 2, 0] = 2 * (x * z - y * w)
    R[:, 2, 1] = 2 * (y * z + x * w)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    out = np.empty_like(np.asarray(f_world, float))
    for i, fid in enumerate(system.object_grasp_ids):
        Rw = R @ system.model.frames[fid].placement.rotation  # (n, 3, 3) grasp frame in world
        out[:, i, :3] = np.einsum("nji,nj->ni", Rw, f_world[:, i, :3])
        out[:, i, 3:] = np.einsum("nji,nj->ni", Rw, f_world[:, i, 3:])
    return out


def grasp_slip_metrics(result, system=None) -> dict:
    """``grasp_slip_margin_min`` (the smallest :func:`slip_margins` over the grasps and
    the logged instants, from the plant's true grasp wrenches: the constraint wrenches of
    rigid loops, the springs' of compliant grasps) and ``grasp_slipped`` (that margin
    < 0), with the grasp limits of ``result.metadata["grasp"]`` (default
    :class:`GraspSpec`); None for a run without samples."""
    A = result.arrays
    if len(A["t"]) == 0:
        return {"grasp_slip_margin_min": None, "grasp_slipped": None}
    system = system or result.system()
    spec = GraspSpec.from_dict(result.metadata.get("grasp"))
    fg = _to_grasp_axes(system, np.asarray(A["q"]), np.asarray(A["f_h"]))
    m = float(np.min(slip_margins(fg, spec)))
    return {"grasp_slip_margin_min": m, "grasp_slipped": bool(m < 0)}


def slip_check(metrics: dict) -> tuple[bool, str]:
    """(slipped, reason) from a run's metrics (:func:`grasp_slip_metrics` keys): the
    separate check that makes a run whose grasps would slip not ``ok``."""
    m = metrics.get("grasp_slip_margin_min")
    if m is None or m >= 0:
        return False, ""
    return True, f"a grasp would slip (slip margin {m:.3g} < 0: friction cone, pad or torsion limit)"
