"""Desired trajectories of the object, the platform and the internal wrench.

Waypoints are interpolated by quintic splines (C^4 inside, C^2 everywhere) with zero
velocity and acceleration at the first and last waypoint, so a trajectory starts and
ends at rest; after the last waypoint it holds.

The file format and its strict parsing are in :mod:`mobicoop.model.trajectory_file`
(:func:`load_trajectory`, :func:`parse_trajectory`, :class:`TrajectorySpec`, re-exported here).
"""

from __future__ import annotations

import bisect
import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from scipy.interpolate import BSpline, PPoly, make_interp_spline

from ..exceptions import TrajectoryError
from .trajectory_file import (  # noqa: F401 - the file format's names, re-exported
    MAX_FILE_BYTES,
    TrajectorySpec,
    load_trajectory,
    loads_strict,
    paper_scenario_path,
    parse_trajectory,
)

__all__ = [
    "Trajectory",
    "TrajectorySample",
    "TrajectorySpec",
    "load_trajectory",
    "loads_strict",
    "paper_scenario_path",
    "parse_trajectory",
]

_EZ = np.array([0.0, 0.0, 1.0])


class TrajectorySample(NamedTuple):
    """Desired values at one instant, world axes.

    Attributes:
        object_position (3,) [m], object_rotation (3, 3),
        object_velocity (6,) [r_dot; omega] [m/s, rad/s],
        object_acceleration (6,) [r_ddot; omega_dot] [m/s^2, rad/s^2],
        platform_pose (x, y, phi), platform_rates, platform_acceleration (world),
        internal_wrench (6(L-1),) [N, N m].
    """

    object_position: np.ndarray
    object_rotation: np.ndarray
    object_velocity: np.ndarray
    object_acceleration: np.ndarray
    platform_pose: np.ndarray
    platform_rates: np.ndarray
    platform_acceleration: np.ndarray
    internal_wrench: np.ndarray


def _hat(r: np.ndarray) -> np.ndarray:
    """Stacked skew matrices (n, 3, 3) of vectors (n, 3)."""
    K = np.zeros((len(r), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -r[:, 2], r[:, 1], -r[:, 0]
    K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = r[:, 2], -r[:, 1], r[:, 0]
    return K


def _so3_coefficients(r: np.ndarray):
    """(theta^2, sin(theta)/theta, (1 - cos theta)/theta^2, (theta - sin theta)/theta^3),
    with Taylor series below theta = 1e-4."""
    th2 = np.einsum("ni,ni->n", r, r)
    th = np.sqrt(th2)
    small = th < 1e-4
    ths = np.where(small, 1.0, th)
    a = np.where(small, 1 - th2 / 6, np.sin(ths) / ths)
    b = np.where(small, 0.5 - th2 / 24, (1 - np.cos(ths)) / ths**2)
    c = np.where(small, 1 / 6 - th2 / 120, (ths - np.sin(ths)) / ths**3)
    return a, b, c


def _exp_so3(r: np.ndarray) -> np.ndarray:
    """Rodrigues: exp([r]) = I + sin(t)/t [r] + (1 - cos t)/t^2 [r]^2, stacked."""
    K = _hat(r)
    a, b, _ = _so3_coefficients(r)
    return np.eye(3) + a[:, None, None] * K + b[:, None, None] * (K @ K)


def _left_jacobian(r: np.ndarray) -> np.ndarray:
    """Jl(r) = I + (1 - cos t)/t^2 [r] + (t - sin t)/t^3 [r]^2 (omega_world = Jl r_dot)."""
    K = _hat(r)
    _, b, c = _so3_coefficients(r)
    return np.eye(3) + b[:, None, None] * K + c[:, None, None] * (K @ K)


def _object_to_world(R: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Internal wrenches (n, 6(L-1)) in object axes to world axes: every 3-vector (each
    force and each moment of each 6-block) rotated by the object rotation R (n, 3, 3)."""
    n = len(w)
    return np.einsum("nij,nkj->nki", R, w.reshape(n, -1, 3)).reshape(n, -1)


class _Spline:
    """Vector quintic spline with rest at both ends; constant outside its span.

    Two waypoints give the minimum-jerk quintic; more give scipy's interpolating quintic
    B-spline with zero first and second derivatives at both ends. Either is stored as
    piecewise polynomial coefficients (scipy ``PPoly``) and evaluated here with one
    Horner pass for value, first and second derivative (the per-control-step hot path).
    """

    def __init__(self, times: np.ndarray, values: np.ndarray):
        self.t0, self.t1 = float(times[0]), float(times[-1])
        self.v0, self.v1 = values[0].copy(), values[-1].copy()
        self.dim = values.shape[1]
        self.zero = np.zeros(self.dim)
        if len(times) == 1:
            self.x = None
            return
        if len(times) == 2:  # minimum-jerk: v0 + (v1 - v0)(10 s^3 - 15 s^4 + 6 s^5)
            T = self.t1 - self.t0
            basis = np.array([6 / T**5, -15 / T**4, 10 / T**3, 0.0, 0.0, 0.0])
            c = basis[:, None, None] * (self.v1 - self.v0)[None, None, :]
            c[5, 0] += self.v0
            self.x = np.array([self.t0, self.t1])
        else:
            z = self.zero
            bc = ([(1, z), (2, z)], [(1, z), (2, z)])
            spl = make_interp_spline(times, values, k=5, bc_type=bc)
            pps = [PPoly.from_spline(BSpline(spl.t, spl.c[:, j], 5)) for j in range(self.dim)]
            keep = np.diff(pps[0].x) > 0  # drop the zero-length pieces of repeated knots
            self.x = np.append(pps[0].x[:-1][keep], pps[0].x[-1])
            c = np.stack([pp.c[:, keep] for pp in pps], axis=-1)
        # coefficients of p, p' and p'' in powers of (t - x_k), highest first
        k = np.arange(5, -1, -1)[:, None, None]
        self.c0 = c
        self.c1 = (c * k)[:-1]
        self.c2 = (c * k * (k - 1))[:-2]

    def many(self, t: np.ndarray):
        """Vectorized :meth:`__call__` over times t (n,): (p, dp, ddp), each (n, dim)."""
        n = len(t)
        p = np.tile(self.v0, (n, 1))
        dp = np.zeros((n, self.dim))
        ddp = np.zeros((n, self.dim))
        if self.x is None:
            return p, dp, ddp
        p[t >= self.t1] = self.v1
        inside = (t > self.t0) & (t < self.t1)
        ti = t[inside]
        seg = np.clip(np.searchsorted(self.x, ti, side="right") - 1, 0, len(self.x) - 2)
        h = (ti - self.x[seg])[:, None]
        pw = np.hstack([h**5, h**4, h**3, h**2, h, np.ones_like(h)])
        p[inside] = np.einsum("nk,knd->nd", pw, self.c0[:, seg])
        dp[inside] = np.einsum("nk,knd->nd", pw[:, 1:], self.c1[:, seg])
        ddp[inside] = np.einsum("nk,knd->nd", pw[:, 2:], self.c2[:, seg])
        return p, dp, ddp

    def __call__(self, t: float):
        z = self.zero
        if self.x is None or t <= self.t0:
            return self.v0.copy(), z.copy(), z.copy()
        if t >= self.t1:
            return self.v1.copy(), z.copy(), z.copy()
        seg = min(bisect.bisect_right(self.x, t) - 1, len(self.x) - 2)
        h = t - self.x[seg]
        pw = np.array([h**5, h**4, h**3, h**2, h, 1.0])
        return pw @ self.c0[:, seg], pw[1:] @ self.c1[:, seg], pw[2:] @ self.c2[:, seg]


class Trajectory:
    """A trajectory anchored at a system's initial object and platform poses.

    Args:
        spec: Parsed waypoints.
        object_pose0: Initial object COM pose in the world (pin.SE3).
        platform_pose0: Initial platform (x, y, phi).
        speed: Time-stretch factor (0.25 = four times slower).
    """

    def __init__(self, spec: TrajectorySpec, object_pose0: pin.SE3, platform_pose0, speed=1.0):
        if (
            isinstance(speed, bool)
            or not isinstance(speed, int | float)
            or not (math.isfinite(speed) and speed > 0)
        ):
            raise TrajectoryError(f"speed must be a positive number, got {speed!r}")
        self.spec = spec
        self.speed = float(speed)
        self.p0 = np.array(object_pose0.translation)
        self.R0 = np.array(object_pose0.rotation)
        self.platform0 = np.asarray(platform_pose0, float)
        self._pos = _Spline(spec.object_times, spec.object_positions)
        self._rot = _Spline(spec.object_times, spec.object_rotations)
        self._plat = _Spline(spec.platform_times, spec.platform_poses)
        self._wr = _Spline(spec.wrench_times, spec.wrenches)
        self._grids: dict[float, TrajectorySample] = {}
        phi0 = self.platform0[2]
        c, s = math.cos(phi0), math.sin(phi0)
        Rz0 = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
        # object's initial pose in the platform frame (platform frame at floor level)
        self._p_rel0 = Rz0.T @ (self.p0 - np.array([self.platform0[0], self.platform0[1], 0.0]))
        self._R_rel0 = Rz0.T @ self.R0

    @property
    def contact(self):
        """The environment contact (:class:`mobicoop.model.contact.PlaneContact`, plane point
        anchored at the initial object pose) or None."""
        from .contact import anchored

        return anchored(self.spec.contact, self.p0)

    @property
    def duration(self) -> float:
        """Duration at this speed [s]."""
        return self.spec.duration / self.speed

    def _rotation(self, tau: float, k: float):
        """R = exp(r) R_base, omega, omega_dot (world axes) from the rotation-vector spline."""
        r, dr, ddr = self._rot(tau)
        dr, ddr = dr * k, ddr * k * k
        Rd = pin.exp3(r)
        Jl = pin.Jexp3(-r)  # left Jacobian: omega_world = Jl(r) r_dot
        omega = Jl @ dr
        # d/dt Jl(r(t)) = D Jl(r)[r_dot]: central difference along r_dot (error ~1e-10)
        h = 1e-6
        dJ = (pin.Jexp3(-(r + h * dr)) - pin.Jexp3(-(r - h * dr))) / (2 * h)
        alpha = Jl @ ddr + dJ @ dr
        return Rd, omega, alpha

    def sample_many(self, times: np.ndarray) -> TrajectorySample:
        """Vectorized :meth:`sample`: every field stacked over the times (n,) [s].

        A second implementation (closed-form SO(3) exponential and left Jacobian in NumPy
        instead of Pinocchio's, stacked products instead of per-sample ones); a test checks
        both agree to 1e-12.
        """
        k = self.speed
        tau = np.asarray(times, float) * k
        n = len(tau)
        dp, ddp, dddp = self._pos.many(tau)
        ddp, dddp = ddp * k, dddp * k * k
        r, dr, ddr = self._rot.many(tau)
        dr, ddr = dr * k, ddr * k * k
        Rd = _exp_so3(r)
        Jl = _left_jacobian(r)
        h = 1e-6
        dJ = (_left_jacobian(r + h * dr) - _left_jacobian(r - h * dr)) / (2 * h)
        om = np.einsum("nij,nj->ni", Jl, dr)
        al = np.einsum("nij,nj->ni", Jl, ddr) + np.einsum("nij,nj->ni", dJ, dr)
        pl, dpl, ddpl = self._plat.many(tau)
        dpl, ddpl = dpl * k, ddpl * k * k
        plat_pose = self.platform0 + pl
        w = self._wr.many(tau)[0]
        if self.spec.object_frame == "world":
            pos = self.p0 + dp
            R = Rd @ self.R0
            vel = np.hstack([ddp, om])
            acc = np.hstack([dddp, al])
        else:
            phi, dphi, ddphi = plat_pose[:, 2], dpl[:, 2:3], ddpl[:, 2:3]
            c, s = np.cos(phi), np.sin(phi)
            Rz = np.zeros((n, 3, 3))
            Rz[:, 0, 0], Rz[:, 0, 1], Rz[:, 1, 0], Rz[:, 1, 1], Rz[:, 2, 2] = c, -s, s, c, 1.0

            def rot(x):
                return np.einsum("nij,nj->ni", Rz, x)

            u, vd, ad = rot(self._p_rel0 + dp), rot(ddp), rot(dddp)
            om_rel, al_rel = rot(om), rot(al)
            zero = np.zeros((n, 1))
            Su = np.hstack([-u[:, 1:2], u[:, 0:1], zero])
            Svd = np.hstack([-vd[:, 1:2], vd[:, 0:1], zero])
            SSu = np.hstack([-u[:, 0:1], -u[:, 1:2], zero])
            P = np.hstack([plat_pose[:, :2], zero])
            pos = P + u
            lin_v = np.hstack([dpl[:, :2], zero]) + dphi * Su + vd
            lin_a = np.hstack([ddpl[:, :2], zero]) + ddphi * Su + dphi**2 * SSu + 2 * dphi * Svd + ad
            R = Rz @ Rd @ self._R_rel0
            omega = om_rel + np.hstack([zero, zero, dphi])
            alpha = al_rel + np.hstack([-dphi * om_rel[:, 1:2], dphi * om_rel[:, 0:1], ddphi])
            vel = np.hstack([lin_v, omega])
            acc = np.hstack([lin_a, alpha])
        if self.spec.internal_wrench_frame == "object":
            w = _object_to_world(R, w)
        return TrajectorySample(pos, R, vel, acc, plat_pose, dpl, ddpl, w)

    def sampler(self, period_s: float):
        """A function t -> :class:`TrajectorySample` for a controller running at period T.

        The control instants k T of the whole trajectory are sampled once, vectorized, and
        cached on this trajectory (per period); other times fall back to :meth:`sample`.
        The samples of the cache are read-only views (a controller or stage that wrote
        into one would change every later run at that period).
        """
        T = float(period_s)
        grid = self._grids.get(T)
        if grid is None:
            K = int(math.floor(self.duration / T + 1e-9)) + 1
            grid = self.sample_many(np.arange(K) * T)
            for field in grid:  # shared by every run at this period: nobody writes into it
                field.setflags(write=False)
            if len(self._grids) > 8:
                self._grids.clear()
            self._grids[T] = grid
        K = len(grid.object_position)
        end = self.sample(self.duration)
        for field in end:
            field.setflags(write=False)

        def at(t: float) -> TrajectorySample:
            kf = t / T
            k = int(round(kf))
            if abs(kf - k) < 1e-9 and 0 <= k < K:
                return TrajectorySample(*(f[k] for f in grid))
            if t >= self.duration:
                return end
            return self.sample(t)

        return at

    def packed_sampler(self, period_s: float):
        """Like :meth:`sampler`, for the compiled controllers: t -> (obj (15,), R (3, 3),
        plat (9,), w (6(L-1),)) with obj = [position, velocity (6), acceleration (6)] and
        plat = [pose, rates, accelerations] (world), read-only views of the same grid."""
        at = self.sampler(period_s)
        grid = self._grids[float(period_s)]
        obj = np.hstack([grid.object_position, grid.object_velocity, grid.object_acceleration])
        plat = np.hstack([grid.platform_pose, grid.platform_rates, grid.platform_acceleration])
        rot = np.ascontiguousarray(grid.object_rotation)
        wr = np.ascontiguousarray(grid.internal_wrench)
        T = float(period_s)
        K = len(obj)

        def packed(t: float):
            kf = t / T
            k = int(round(kf))
            if abs(kf - k) < 1e-9 and 0 <= k < K:
                return obj[k], rot[k], plat[k], wr[k]
            d = at(t)
            return (
                np.concatenate([d.object_position, d.object_velocity, d.object_acceleration]),
                np.ascontiguousarray(d.object_rotation),
                np.concatenate([d.platform_pose, d.platform_rates, d.platform_acceleration]),
                np.ascontiguousarray(d.internal_wrench, dtype=float),
            )

        return packed

    def sample(self, t: float) -> TrajectorySample:
        """Desired values at time t [s] of the run."""
        k = self.speed
        tau = t * k
        dp, ddp, dddp = self._pos(tau)
        ddp, dddp = ddp * k, dddp * k * k
        Rd, om, al = self._rotation(tau, k)
        pl, dpl, ddpl = self._plat(tau)
        dpl, ddpl = dpl * k, ddpl * k * k
        plat_pose = self.platform0 + pl
        w = self._wr(tau)[0]
        if self.spec.object_frame == "world":
            pos = self.p0 + dp
            vel = np.concatenate([ddp, om])
            acc = np.concatenate([dddp, al])
            R = Rd @ self.R0
        else:
            phi, dphi, ddphi = plat_pose[2], dpl[2], ddpl[2]
            c, s = math.cos(phi), math.sin(phi)
            Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            # platform-frame quantities rotated to the world in one product:
            # u = Rz p_rel, vd = Rz p_rel', ad = Rz p_rel'', omega_rel, alpha_rel
            u, vd, ad, om_rel, al_rel = np.vstack([self._p_rel0 + dp, ddp, dddp, om, al]) @ Rz.T
            # S = skew(e_z) commutes with Rz: S x = (-x1, x0, 0), S S x = (-x0, -x1, 0)
            Su = np.array([-u[1], u[0], 0.0])
            Svd = np.array([-vd[1], vd[0], 0.0])
            SSu = np.array([-u[0], -u[1], 0.0])
            pos = np.array([plat_pose[0], plat_pose[1], 0.0]) + u
            lin_v = np.array([dpl[0], dpl[1], 0.0]) + dphi * Su + vd
            lin_a = np.array([ddpl[0], ddpl[1], 0.0]) + ddphi * Su + dphi**2 * SSu + 2 * dphi * Svd + ad
            R = Rz @ Rd @ self._R_rel0
            omega = om_rel + np.array([0.0, 0.0, dphi])
            alpha = al_rel + np.array([-dphi * om_rel[1], dphi * om_rel[0], ddphi])
            vel = np.concatenate([lin_v, omega])
            acc = np.concatenate([lin_a, alpha])
        if self.spec.internal_wrench_frame == "object":
            w = (w.reshape(-1, 3) @ R.T).reshape(-1)  # each 3-vector rotated: R w_obj
        return TrajectorySample(pos, R, vel, acc, plat_pose, dpl, ddpl, w)
