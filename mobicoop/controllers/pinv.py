"""Baseline: the dynamic controller with the composite (not decomposed) motion resolution.

What a practitioner would write without the report's decomposition: the grasp equations
of every arm and the platform task stacked, J theta_ddot = a_h,des - J_dot theta_dot and
theta_ddot^(b) = u1, solved at once as one minimum-norm least-squares problem,
theta_ddot = A^T (A A^T)^-1 b with A = [J; S] (S selects the platform), by one Cholesky
solve of size 6L + 3 (:func:`mobicoop.controllers.dynamic.stacked_accelerations`). With
six-DOF arms A is square and this is exactly the solution of eq. (17); the report's
claim is about cost: L solves of size 6 against one of size 6L + 3. Everything else is
the dynamic controller.
"""

from __future__ import annotations

from .dynamic import DynamicHybridController

__all__ = ["PseudoInverseController"]


class PseudoInverseController(DynamicHybridController):
    """Dynamic hybrid controller with the stacked (composite) motion resolution."""

    name = "pinv"
    _resolution = 1


PseudoInverseController._fused_base = PseudoInverseController
