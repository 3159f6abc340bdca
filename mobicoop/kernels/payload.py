"""The held object's dynamics, eq. (2): M_b a_b + q = f_b.

M_b = diag(m_b I_3, I_b) and q = [-m_b g; omega_b x I_b omega_b], at the COM {E}, world
axes, with g the gravity vector (0, 0, -9.81) m/s^2 and I_b = R I_body R^T
(docs/errata.md, item 6). a_b = [r_ddot_b; omega_dot_b] is the classical acceleration of the COM.
Compiled (Numba); the fused controller cycles call the same functions.
"""

from __future__ import annotations

import numpy as np

from .linalg import cross3, jit, mm, mv

__all__ = ["object_inertia_matrix", "object_bias", "object_wrench"]


@jit
def object_inertia_matrix(mass, I_body, R):
    """M_b (6, 6) at the COM, world axes [kg, kg m^2]."""
    Mb = np.zeros((6, 6))
    for k in range(3):
        Mb[k, k] = mass
    Mb[3:, 3:] = mm(mm(R, I_body), R.T)
    return Mb


@jit
def object_wrench(mass, I_body, R, omega, gravity, a_b):
    """f_b = M_b a_b + q (6,): the wrench the arms must apply at {E}, world axes [N, N m].

    Args:
        mass: the object's mass [kg].
        I_body: its (3, 3) inertia about the COM, object axes [kg m^2].
        R: the (3, 3) object orientation.
        omega: the (3,) angular velocity, world axes [rad/s].
        gravity: the (3,) gravity vector, world axes [m/s^2].
        a_b: the (6,) classical acceleration [r_ddot_b; omega_dot_b] of the COM."""
    Iw = mm(mm(R, I_body), R.T)
    f_b = np.empty(6)
    f_b[:3] = mass * (a_b[:3] - gravity)
    f_b[3:] = mv(Iw, a_b[3:]) + cross3(omega, mv(Iw, omega))
    return f_b


@jit
def object_bias(mass, I_body, R, omega, gravity):
    """q (6,) of eq. (2): [-m_b g; omega x I_b omega], world axes [N, N m]."""
    return object_wrench(mass, I_body, R, omega, gravity, np.zeros(6))
