r"""The integral internal-wrench servo shared by both controllers (eqs. 27 and 33), with
anti-windup by back-calculation.

u = f_int,des + K_i I, forward Euler at the control period T, with f_int the internal wrench
measured by the F/T sensors over the interval that just ended, in the definition of the
controller's load distribution (for the report's equal split f_int = N^+ W_bar f_h,
docs/errata.md, items 4 and 17). The first call of a run has no such interval: the
integral stays 0. Sampled, the loop's pole is 1 - K_i T, so it needs a rate above K_i / 2.

Anti-windup (back-calculation, or tracking anti-windup: K. J. Astrom and T. Hagglund,
*Advanced PID Control*, ISA 2006, section 3.5). When the actuators cannot deliver a command,
the internal wrench that the command *realises* differs from the one the servo asked for.
The controller knows its command tau, the effort limits it was given and its own grasp
Jacobians, so it computes the realised internal wrench itself (:func:`windup_excess`, never
from the plant's truth): the saturated torques tau_sat = clip(tau, +-limit) moved to the
grasps, f_real = f_h + J_i^-T (tau_sat - tau)_i per arm, then u_real = internal(f_real) in
the distribution's definition. The integral is driven back by the excess:

.. math::

    \dot I = (f_{int,des} - f_{int}) + \frac{u_{real} - u}{K_i T_t},
    \qquad I_{k+1} = I_k + T (f_{int,des} - f_{int}) + \beta \frac{u_{real} - u}{K_i},
    \quad \beta = \min(1, T / T_t),

with T_t the tracking time constant (``ServoGains.tracking_time`` [s], default 20 ms =
1 / K_i at the default K_i: the integral unwinds as fast as it winds; beta <= 1 keeps the
discrete unwinding stable at any rate). In every internal direction that the unsaturated
joints can act on, u_real = u and the servo integrates as without limits; only along the
directions a saturated joint blocks is the integral held near the realisable value, where
it settles at u - u_real = K_i T_t e (bounded by the error e it cannot remove). The excess
of one cycle drives the next update. The platform's drives are not mapped back (their
excess moves the whole system, not the internal wrench). The torque-aware distribution
(``qp``) uses the same law with u_real the internal wrench of the split it chose.
"""

from __future__ import annotations

import numpy as np

from ..kernels.distribution import internal as dist_internal
from ..kernels.distribution import split as dist_split
from ..kernels.linalg import jit, mtv

__all__ = ["InternalWrenchServo", "integral_servo", "realised_wrenches", "windup_excess", "force_part"]


@jit
def integral_servo(f_int, f_int_des, integral, integrate, period, gain, excess, unwind):
    """u = f_int,des + K_i * integral (eqs. 27, 33); ``integral`` (6(L-1),) is advanced in
    place first when ``integrate`` is true, by T (f_int,des - f_int) + ``unwind`` * excess
    (back-calculation, module docstring: unwind = min(1, T / T_t) / K_i, excess = u_real - u
    of the previous command)."""
    if integrate:
        for k in range(integral.shape[0]):
            integral[k] += period * (f_int_des[k] - f_int[k]) + unwind * excess[k]
    return f_int_des + gain * integral


@jit
def realised_wrenches(f_h, tau, limits, Jf, arm_v0, arm_nv):
    """(f_real (L, 6), whether any arm joint was beyond its limit): the grasp wrenches the
    command ``tau`` realises within ``limits``, f_real = f_h + J_i^-T (tau_sat - tau)_i per
    arm (module docstring; arguments as :func:`windup_excess`). A redundant arm (n_i > 6)
    maps its torque excess with the least-squares solution of J_i^T df = dtau."""
    L = Jf.shape[0]
    fr = f_h.reshape(L, 6).copy()
    clipped = False
    for i in range(L):
        a0, n = arm_v0[i], arm_nv[i]
        dt = np.zeros(n)
        hit = False
        for k in range(n):
            lim = limits[a0 + k]
            x = tau[a0 + k]
            if x > lim:
                dt[k] = lim - x
                hit = True
            elif x < -lim:
                dt[k] = -lim - x
                hit = True
        if not hit:
            continue
        clipped = True
        Ji = np.ascontiguousarray(Jf[i][:, a0 : a0 + n])
        if n == 6:
            df = np.linalg.solve(np.ascontiguousarray(Ji.T), dt)
        else:
            df = np.linalg.solve(Ji @ Ji.T, Ji @ dt)
        fr[i] += df
    return fr, clipped


@jit
def windup_excess(dist, f_h, u, tau, limits, Jf, s, arm_v0, arm_nv, excess):
    """u_real - u into ``excess`` (6(L-1),): the internal wrench that the command realises
    within the limits, less the one the servo asked for (module docstring).

    Args:
        dist: load-distribution code (:data:`mobicoop.kernels.distribution.DISTRIBUTION_CODES`).
        f_h: (6L,) grasp wrenches of the command (arm on object, grasp points, world axes).
        u: (6(L-1),) the servo's internal wrench of that command.
        tau: (nv_robot,) the command [N, N m]; limits: (nv_robot,) [N, N m] (inf: none).
        Jf: (L, 6, nv_robot) grasp Jacobians, world axes at the grasp points.
        s: (L, 3) grasp offsets from the COM, world axes [m].
        arm_v0, arm_nv: each arm's block in the robot velocity.

    Returns whether any arm joint was beyond its limit (:func:`realised_wrenches`).
    """
    fr, clipped = realised_wrenches(f_h, tau, limits, Jf, arm_v0, arm_nv)
    if not clipped and dist != 3:  # a consistent split realises u exactly (qp: its own choice)
        excess[:] = 0.0
        return False
    excess[:] = dist_internal(dist, fr, s) - u
    return clipped


@jit
def force_part(tables, model, data, tau, f_b, s, Jf, d_w, f_meas):
    """The force part of a fused cycle (both controllers): the measured internal wrench
    of the F/T wrenches ``f_meas`` (L, 6), the integral servo (eqs. 27, 33; ``data.integral``
    advanced in place), the load distribution's split of the object wrench ``f_b`` (6,)
    with that u (eqs. 25, 26, 31), tau += J^T f_h (eqs. 28, 29, ``tau`` (nv_robot,) in
    place) and the back-calculation excess into ``data.excess``.

    ``tables`` the system's kinematic tables, ``model`` a cycle model
    (:data:`mobicoop.controllers.cycle.FORCE_FIELDS`), ``data`` the
    :class:`~mobicoop.controllers.cycle.CycleData`; s (L, 3) grasp offsets and Jf (L, 6,
    nv_robot) grasp Jacobians, world axes; d_w the desired internal wrench. Returns (tau,
    measured internal wrench)."""
    dist = model.dist
    f_int = dist_internal(dist, f_meas, s)
    u = integral_servo(f_int, d_w, data.integral, data.started[0], model.period, model.Ki, data.excess,
                       model.unwind)  # fmt: skip
    f_h = dist_split(dist, f_b, u, s)
    for i in range(s.shape[0]):
        tau += mtv(Jf[i], f_h[6 * i : 6 * i + 6])
    if model.back:  # back-calculation anti-windup: what of u the limits let through
        windup_excess(dist, f_h, u, tau, model.limits, Jf, s, tables.arm_v0, tables.arm_nv, data.excess)
    return tau, f_int


class InternalWrenchServo:
    """State of the integral servo on the internal wrench of L grasps (6(L-1) components).

    Args:
        n_arms: L.
        gain: K_i [1/s].
        tracking_time: T_t of the back-calculation [s] (module docstring).

    Attributes:
        integral: int_0^t (f_int,des - f_int) dt (6(L-1),) [N s, N m s], driven back by the
            excess; advanced in place by :func:`integral_servo` (also inside the compiled
            cycles).
        excess: u_real - u of the last command (6(L-1),) [N, N m]: zero while the command
            is realisable; written by :func:`windup_excess`.
        first: True until the first update of a run (no interval has ended yet); its
            negation is ``started[0]``, the (1,) bool array the compiled cycles read
            (:class:`~mobicoop.controllers.cycle.CycleData`).
        period: T [s].
    """

    def __init__(self, n_arms: int, gain: float, tracking_time: float = 0.02):
        self.gain = float(gain)
        self.tracking_time = float(tracking_time)
        self.size = 6 * (int(n_arms) - 1)
        self.reset(1e-3)

    def reset(self, period_s: float) -> None:
        """Zero the integral and the excess; T = ``period_s`` [s]."""
        self.period = float(period_s)
        self.integral = np.zeros(self.size)
        self.excess = np.zeros(self.size)
        self.started = np.zeros(1, dtype=np.bool_)

    @property
    def first(self) -> bool:
        """True until the first update of a run."""
        return not self.started[0]

    @first.setter
    def first(self, value: bool) -> None:
        self.started[0] = not value

    @property
    def integrating(self) -> bool:
        """Whether the next update integrates (every call but a run's first)."""
        return not self.first

    @property
    def unwind(self) -> float:
        """The back-calculation's factor on the excess, min(1, T / T_t) / K_i [s]."""
        return min(1.0, self.period / self.tracking_time) / self.gain

    def update(self, f_int: np.ndarray, f_int_des: np.ndarray) -> np.ndarray:
        """u (eq. 27 / 33) from the measured internal wrench ``f_int``."""
        u = integral_servo(
            np.asarray(f_int, float),
            np.asarray(f_int_des, float),
            self.integral,
            self.integrating,
            self.period,
            self.gain,
            self.excess,
            self.unwind,
        )
        self.first = False
        return u
