"""Platform coordinates: the report's theta^(b) = (x, y, phi) against Pinocchio's planar joint.

Pinocchio's planar joint stores q = (x, y, cos phi, sin phi) and v = (vx, vy, wz), the
platform twist in the platform's own (rotating) frame. The report's servos (eqs. 19, 34)
and the configuration rows J_conf of eq. (36) use world rates (xdot, ydot, phidot).
With R(phi) the 2-D rotation: (xdot, ydot) = R(phi) (vx, vy), phidot = wz.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "wrap_angle",
    "pose_from_q",
    "q_from_pose",
    "world_rates",
    "body_velocity",
    "body_acceleration",
    "world_acceleration",
    "rates_jacobian",
]


def wrap_angle(a: float) -> float:
    """An angle [rad] wrapped into [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def pose_from_q(q_platform: np.ndarray) -> np.ndarray:
    """(x [m], y [m], phi [rad]) from the planar joint's q = (x, y, cos, sin)."""
    return np.array([q_platform[0], q_platform[1], math.atan2(q_platform[3], q_platform[2])])


def q_from_pose(pose: np.ndarray) -> np.ndarray:
    """Planar joint q = (x, y, cos phi, sin phi) from (x, y, phi)."""
    return np.array([pose[0], pose[1], math.cos(pose[2]), math.sin(pose[2])])


def rates_jacobian(phi: float) -> np.ndarray:
    """T(phi), 3x3, with (xdot, ydot, phidot) = T v_body: the J_conf block of eq. (36)."""
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def world_rates(phi: float, v_body: np.ndarray) -> np.ndarray:
    """World rates (xdot, ydot [m/s], phidot [rad/s]) from the body twist (vx, vy, wz)."""
    return rates_jacobian(phi) @ v_body


def body_velocity(phi: float, rates: np.ndarray) -> np.ndarray:
    """Body twist (vx, vy, wz) from world rates (xdot, ydot, phidot)."""
    return rates_jacobian(phi).T @ rates


def body_acceleration(phi: float, v_body: np.ndarray, acc_world: np.ndarray) -> np.ndarray:
    """Time derivative of the body twist, given world accelerations (xddot, yddot, phiddot).

    From v_xy = R^T p_dot: v_dot_xy = R^T p_ddot - wz S v_xy, S = [[0, -1], [1, 0]], i.e.
    v_dot_x = (R^T p_ddot)_x + wz vy, v_dot_y = (R^T p_ddot)_y - wz vx.
    """
    c, s = math.cos(phi), math.sin(phi)
    ax, ay = acc_world[0], acc_world[1]
    w = v_body[2]
    return np.array([c * ax + s * ay + w * v_body[1], -s * ax + c * ay - w * v_body[0],
                     acc_world[2]])


def world_acceleration(phi: float, v_body: np.ndarray, a_body: np.ndarray) -> np.ndarray:
    """World accelerations (xddot, yddot, phiddot) from the body twist and its derivative."""
    w = v_body[2]
    ab = np.array([a_body[0] - w * v_body[1], a_body[1] + w * v_body[0]])
    c, s = math.cos(phi), math.sin(phi)
    return np.array([c * ab[0] - s * ab[1], s * ab[0] + c * ab[1], a_body[2]])
