"""The held object's dynamics, eq. (2): M_b a_b + q = f_b.

M_b = diag(m_b I_3, I_b) and q = [-m_b g; omega_b x I_b omega_b], at the COM {E}, world
axes, with g the gravity vector (0, 0, -9.81) m/s^2 and I_b = R I_body R^T (NOTES
erratum 9). a_b = [r_ddot_b; omega_dot_b] is the classical acceleration of the COM.
"""

from __future__ import annotations

import numpy as np

from .grasp import cross

__all__ = ["object_inertia_matrix", "object_bias", "object_wrench"]


def object_inertia_matrix(mass: float, I_body: np.ndarray, R: np.ndarray) -> np.ndarray:
    """M_b (6x6) at the COM, world axes [kg, kg m^2]."""
    Mb = np.zeros((6, 6))
    Mb[:3, :3] = mass * np.eye(3)
    Mb[3:, 3:] = R @ I_body @ R.T
    return Mb


def object_bias(mass: float, I_body: np.ndarray, R: np.ndarray, omega: np.ndarray,
                gravity: np.ndarray) -> np.ndarray:
    """q (6) of eq. (2): [-m_b g; omega x I_b omega], world axes [N, N m]."""
    Iw = R @ I_body @ R.T
    return np.concatenate([-mass * np.asarray(gravity), cross(omega, Iw @ omega)])


def object_wrench(mass, I_body, R, omega, gravity, a_b) -> np.ndarray:
    """f_b = M_b a_b + q: the wrench the arms must apply at {E}, world axes [N, N m]."""
    Iw = R @ I_body @ R.T
    return np.concatenate([mass * (a_b[:3] - gravity), Iw @ a_b[3:] + cross(omega, Iw @ omega)])
