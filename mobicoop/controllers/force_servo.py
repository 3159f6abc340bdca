"""The integral internal-wrench servo shared by both controllers (eqs. 27 and 33).

u = f_int,des + K_i int_0^t (f_int,des - f_int) dt, forward Euler at the control period T,
with f_int = N^+ W_bar f_h measured by the F/T sensors over the interval that just ended
(NOTES erratum 4). The first call of a run has no such interval: the integral stays 0.
Sampled, the loop's pole is 1 - K_i T, so it needs a rate above K_i / 2.
"""

from __future__ import annotations

import numpy as np

from ..grasp import internal_basis_pinv, internal_wrench

__all__ = ["InternalWrenchServo"]


class InternalWrenchServo:
    """Integral servo on the internal wrench of L grasps (6(L-1) components).

    Args:
        n_arms: L.
        gain: K_i [1/s].

    Attributes:
        integral: int_0^t (f_int,des - f_int) dt (6(L-1)) [N s, N m s].
        first: True until the first update of a run (no interval has ended yet).
        period: T [s]. The compiled controller cycles update ``integral`` in place and
        clear ``first`` exactly as :meth:`update` does.
    """

    def __init__(self, n_arms: int, gain: float):
        self.gain = float(gain)
        self.Npinv = np.ascontiguousarray(internal_basis_pinv(n_arms))
        self.reset(1e-3)

    def reset(self, period_s: float) -> None:
        """Zero the integral; T = ``period_s`` [s]."""
        self.period = float(period_s)
        self.integral = np.zeros(self.Npinv.shape[0])
        self.first = True

    def update(self, f_h: np.ndarray, s: np.ndarray, f_int_des: np.ndarray):
        """(u, measured f_int) from the sensor wrenches f_h (L, 6) at the grasp points,
        world axes, and the grasp offsets s (L, 3), world axes."""
        f_int = internal_wrench(f_h, s, self.Npinv)
        if not self.first:
            self.integral += self.period * (f_int_des - f_int)
        self.first = False
        return f_int_des + self.gain * self.integral, f_int
