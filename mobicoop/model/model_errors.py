"""Modelling errors: the controller's model with inertial parameters off by +-e.

Convention (docs/errata.md, item 19). Every body of the Pinocchio model (the platform with all
that is fixed to it, each arm link with what is fixed to it, the object) has its mass
and its rotational inertia about its COM scaled by (1 + sigma_b e), and every joint's
motor + drive inertia (armature) by (1 + sigma_j e), with signs sigma = +-1 drawn per
body and per joint from ``numpy.random.default_rng(seed)``. COM positions and the
kinematics stay exact. Scaling mass and inertia together keeps every body physical for
e < 1. The plant stays exact; only the controller gets the perturbed model.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pinocchio as pin

from ..exceptions import ConfigurationError
from .system import System

__all__ = ["perturbed_model", "check_error_level", "model_error"]


def check_error_level(e) -> float:
    """Validate an error level e in [0, 1)."""
    if isinstance(e, bool) or not isinstance(e, int | float) or not math.isfinite(e) or not (0.0 <= e < 1.0):
        raise ConfigurationError(f"inertia error level must be in [0, 1), got {e!r}")
    return float(e)


def perturbed_model(system: System, e: float, seed: int = 0) -> tuple[pin.Model, dict]:
    """The controller's model with +-e inertia errors, and the sign pattern.

    Returns:
        (model, pattern): ``pattern`` maps body (joint) names to the applied factor and
        holds ``armature_factors`` (nv,), ``level`` and ``seed``.
    """
    e = check_error_level(e)
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise ConfigurationError(f"seed must be an integer, got {seed!r}")
    model = system.model.copy()
    rng = np.random.default_rng(int(seed))
    nb = model.njoints - 1
    body_signs = rng.choice([-1.0, 1.0], size=nb)
    arm_signs = rng.choice([-1.0, 1.0], size=model.nv)
    pattern: dict[str, Any] = {"level": e, "seed": int(seed), "bodies": {}}
    for j in range(1, model.njoints):
        f = 1.0 + body_signs[j - 1] * e
        I = model.inertias[j]
        model.inertias[j] = pin.Inertia(I.mass * f, I.lever.copy(), I.inertia * f)
        pattern["bodies"][model.names[j]] = f
    arm_f = 1.0 + arm_signs * e
    model.armature = np.array(system.model.armature) * arm_f
    pattern["armature_factors"] = [
        float(x) if a > 0 else 1.0 for x, a in zip(arm_f, system.model.armature, strict=True)
    ]
    return model, pattern


def model_error(model: pin.Model, nominal: pin.Model) -> float:
    """The error level of ``model`` against the plant's ``nominal`` model, measured: the
    largest relative difference |x - x_nom| / |x_nom| over every body's mass and
    rotational inertia about its COM (Frobenius norm) and every joint's armature.

    For :func:`perturbed_model`'s models it is the level e (to rounding); for a model a
    user perturbed otherwise it is what that model really carries. A parameter the nominal
    model has as zero and ``model`` not counts as infinite. Kinematics (joint placements,
    COM positions) are not compared. :class:`ConfigurationError` when the two models do
    not have the same joints.
    """
    if model.njoints != nominal.njoints or model.nv != nominal.nv:
        raise ConfigurationError(
            f"the controller's model has {model.njoints} joints and nv = {model.nv}; "
            f"the plant's has {nominal.njoints} and {nominal.nv}"
        )

    def rel(x, x0) -> float:
        d = float(np.linalg.norm(np.asarray(x, float) - np.asarray(x0, float)))
        n0 = float(np.linalg.norm(x0))
        if d == 0.0:
            return 0.0
        return d / n0 if n0 > 0.0 else math.inf

    worst = 0.0
    for j in range(1, model.njoints):
        a, b = model.inertias[j], nominal.inertias[j]
        worst = max(worst, rel(a.mass, b.mass), rel(a.inertia, b.inertia))
    for a, b in zip(np.asarray(model.armature), np.asarray(nominal.armature), strict=True):
        worst = max(worst, rel(a, b))
    return worst
