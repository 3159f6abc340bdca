"""Baseline: the dynamic controller's motion part through a pseudo-inverse of the composite J.

theta_ddot = J^+ (a_h,des - J_dot theta_dot) + (I - J^+ J) z, z = [u1; 0]: the classical
redundancy resolution the report avoids (section 3). The platform follows u1 only
through the null space, and the pseudo-inverse of the 6L x (6L+3) Jacobian is computed
every cycle. Everything else is the dynamic controller.
"""

from __future__ import annotations

import numpy as np

from .dynamic import DynamicHybridController

__all__ = ["PseudoInverseController"]


class PseudoInverseController(DynamicHybridController):
    """Dynamic hybrid controller with composite pseudo-inverse motion resolution."""

    name = "pinv"
    _resolution = 1

    def joint_accelerations(self, st, vdot_b, a_h):
        J = st.J
        Jp = np.linalg.pinv(J)
        z = np.zeros(J.shape[1])
        z[:3] = vdot_b
        return Jp @ (a_h - st.drift) + z - Jp @ (J @ z)
