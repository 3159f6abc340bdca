"""Orientation of the object: Z-X-Z Euler angles of the report (eqs. 13-15) and SO(3) errors.

The report's delta = (phi, gamma, psi) are Z-X-Z angles, R = Rz(phi) Rx(gamma) Rz(psi),
and omega = A_delta delta_dot (world axes) with the corrected eq. (14)
(docs/errata.md, item 1; the printed (1,3) entry sin(gamma) sin(psi) is a typo)::

    A_delta = [[0, cos phi,  sin phi sin gamma],
               [0, sin phi, -cos phi sin gamma],
               [1, 0,        cos gamma        ]]

det A_delta = -sin gamma: singular at gamma = 0 (the identity orientation).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

__all__ = [
    "zxz_to_matrix",
    "matrix_to_zxz",
    "A_delta",
    "A_delta_dot",
    "rotation_error",
    "rotation_angle",
]


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def zxz_to_matrix(delta: np.ndarray) -> np.ndarray:
    """R = Rz(phi) Rx(gamma) Rz(psi) from delta = (phi, gamma, psi) [rad]."""
    return _rz(delta[0]) @ _rx(delta[1]) @ _rz(delta[2])


def matrix_to_zxz(R: np.ndarray, near: np.ndarray | None = None) -> np.ndarray:
    """Z-X-Z angles (phi, gamma, psi) with gamma in (0, pi); ``near`` picks the branch
    (phi, psi unwrapped to within pi of it). Undefined at gamma = 0 or pi."""
    gamma = math.acos(max(-1.0, min(1.0, R[2, 2])))
    phi = math.atan2(R[0, 2], -R[1, 2])
    psi = math.atan2(R[2, 0], R[2, 1])
    d = np.array([phi, gamma, psi])
    if near is not None:
        alt = np.array([phi + math.pi, -gamma, psi + math.pi])
        for cand in (d, alt):
            cand[0] = near[0] + (cand[0] - near[0] + math.pi) % (2 * math.pi) - math.pi
            cand[2] = near[2] + (cand[2] - near[2] + math.pi) % (2 * math.pi) - math.pi
        d = min((d, alt), key=lambda c: float(np.linalg.norm(c - near)))
    return d


def A_delta(delta: np.ndarray) -> np.ndarray:
    """A_delta of eq. (14), corrected: omega (world axes) = A_delta delta_dot."""
    phi, gamma = delta[0], delta[1]
    cp, sp, cg, sg = math.cos(phi), math.sin(phi), math.cos(gamma), math.sin(gamma)
    return np.array([[0.0, cp, sp * sg], [0.0, sp, -cp * sg], [1.0, 0.0, cg]])


def A_delta_dot(delta: np.ndarray, delta_dot: np.ndarray) -> np.ndarray:
    """Time derivative of A_delta along delta_dot (needed by eqs. 13 and 15, docs/errata.md, item 2)."""
    phi, gamma = delta[0], delta[1]
    dphi, dgamma = delta_dot[0], delta_dot[1]
    cp, sp, cg, sg = math.cos(phi), math.sin(phi), math.cos(gamma), math.sin(gamma)
    return np.array(
        [
            [0.0, -sp * dphi, cp * sg * dphi + sp * cg * dgamma],
            [0.0, cp * dphi, sp * sg * dphi - cp * cg * dgamma],
            [0.0, 0.0, -sg * dgamma],
        ]
    )


def rotation_error(R_des: np.ndarray, R: np.ndarray) -> np.ndarray:
    """SO(3) orientation error in world axes [rad]: log(R_des R^T), singularity-free."""
    return pin.log3(R_des @ R.T)


def rotation_angle(R_des: np.ndarray, R: np.ndarray) -> float:
    """Angle of the rotation error between two orientations [rad]."""
    c = (np.trace(R_des @ R.T) - 1.0) / 2.0
    return math.acos(max(-1.0, min(1.0, c)))
