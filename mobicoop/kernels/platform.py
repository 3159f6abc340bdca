"""Platform coordinates: the report's theta^(b) = (x, y, phi) against Pinocchio's planar joint.

Pinocchio's planar joint stores q = (x, y, cos phi, sin phi) and v = (vx, vy, wz), the
platform twist in the platform's own (rotating) frame. The report's servos (eqs. 19, 34)
and the configuration rows J_conf of eq. (36) use world rates (xdot, ydot, phidot).
With R(phi) the 2-D rotation: (xdot, ydot) = R(phi) (vx, vy), phidot = wz
(docs/errata.md, items 9 and 22). Compiled (Numba); the fused controller cycles call the same functions.
"""

from __future__ import annotations

import math

import numpy as np

from .linalg import jit

__all__ = [
    "wrap_angle",
    "pose_from_q",
    "q_from_pose",
    "world_rates",
    "body_velocity",
    "body_acceleration",
    "world_acceleration",
    "rates_jacobian",
    "pose_error",
]


@jit
def wrap_angle(a):
    """An angle [rad] wrapped into [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@jit
def pose_from_q(q_platform):
    """(x [m], y [m], phi [rad]) from the planar joint's q = (x, y, cos, sin)."""
    return np.array([q_platform[0], q_platform[1], math.atan2(q_platform[3], q_platform[2])])


def q_from_pose(pose: np.ndarray) -> np.ndarray:
    """Planar joint q = (x, y, cos phi, sin phi) from (x, y, phi)."""
    return np.array([pose[0], pose[1], math.cos(pose[2]), math.sin(pose[2])])


@jit
def rates_jacobian(phi):
    """T(phi) (3, 3), with (xdot, ydot, phidot) = T v_body: the J_conf block of eq. (36)."""
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@jit
def world_rates(phi, v_body):
    """World rates (xdot, ydot [m/s], phidot [rad/s]) from the body twist (vx, vy, wz)."""
    c, s = math.cos(phi), math.sin(phi)
    return np.array([c * v_body[0] - s * v_body[1], s * v_body[0] + c * v_body[1], v_body[2]])


@jit
def body_velocity(phi, rates):
    """Body twist (vx, vy, wz) from world rates (xdot, ydot, phidot): T(phi)^T rates."""
    c, s = math.cos(phi), math.sin(phi)
    return np.array([c * rates[0] + s * rates[1], -s * rates[0] + c * rates[1], rates[2]])


@jit
def body_acceleration(phi, v_body, acc_world):
    """Time derivative of the body twist, given world accelerations (xddot, yddot, phiddot).

    From v_xy = R^T p_dot: v_dot_xy = R^T p_ddot - wz S v_xy, S = [[0, -1], [1, 0]], i.e.
    v_dot_x = (R^T p_ddot)_x + wz vy, v_dot_y = (R^T p_ddot)_y - wz vx.
    """
    c, s = math.cos(phi), math.sin(phi)
    ax, ay = acc_world[0], acc_world[1]
    w = v_body[2]
    return np.array([c * ax + s * ay + w * v_body[1], -s * ax + c * ay - w * v_body[0], acc_world[2]])


@jit
def world_acceleration(phi, v_body, a_body):
    """World accelerations (xddot, yddot, phiddot) from the body twist and its derivative."""
    w = v_body[2]
    b0 = a_body[0] - w * v_body[1]
    b1 = a_body[1] + w * v_body[0]
    c, s = math.cos(phi), math.sin(phi)
    return np.array([c * b0 - s * b1, s * b0 + c * b1, a_body[2]])


@jit
def pose_error(pose_des, pose):
    """(x, y, phi) error pose_des - pose [m, m, rad], the yaw wrapped into [-pi, pi)."""
    e = pose_des - pose
    e[2] = wrap_angle(e[2])
    return e
