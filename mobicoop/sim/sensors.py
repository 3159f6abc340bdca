"""Six-axis force/torque sensors at the wrists.

Each sensor reports the wrench that arm i applies to the object, expressed in the
sensor's own frame ``arm{i}_ft_sensor`` at its origin (an ideal sensor whose gripper
load is compensated), then, in this order, each imperfection of :class:`FTSensorSpec`:

1. a constant bias and white Gaussian noise (sensor axes), drawn from a seeded generator;
2. dropout: each sensor's reading is lost with probability P at each control instant,
   and the last valid reading is delivered instead;
3. a first-order low-pass filter at ``filter_hz`` (discrete, exact for a held input:
   y_k = y_{k-1} + alpha (x_k - y_{k-1}), alpha = 1 - exp(-2 pi f_c T)).

:func:`readings_to_world` maps readings back to the grasp point in world axes with the
robot's own forward kinematics, as a controller would. Moments: the noise and bias of
the moment channels are the force values times a documented lever, 0.05 m (a wrist
sensor's size), unless given explicitly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ConfigurationError
from ..kernels.chains import place
from ..kernels.linalg import cross3, jit, mtv, mv

__all__ = [
    "FTSensorSpec",
    "FTSensors",
    "check_filter_cutoff",
    "sensor_readings",
    "readings_to_world",
    "MOMENT_LEVER_M",
]

#: Lever [m] that turns a force noise or bias [N] into the moment channels' [N m].
MOMENT_LEVER_M = 0.05


def _nonneg(name, x):
    if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x) or x < 0:
        raise ConfigurationError(f"sensor {name} must be a finite number >= 0, got {x!r}")


@dataclass(frozen=True)
class FTSensorSpec:
    """Sensor imperfections (all off by default).

    Attributes:
        force_noise_N: Standard deviation of the force noise [N].
        moment_noise_Nm: Of the moment noise [N m] (None: ``MOMENT_LEVER_M`` x force).
        bias: Constant bias (6,) added to every reading, sensor axes [N, N m].
        dropout: Probability in [0, 1) that a reading is lost (the last valid one is used).
        filter_hz: Cut-off of the first-order low-pass filter [Hz] (None: no filter).
        seed: Seed of the noise and dropout generator.
    """

    force_noise_N: float = 0.0
    moment_noise_Nm: float | None = None
    bias: tuple[float, ...] = (0.0,) * 6
    dropout: float = 0.0
    filter_hz: float | None = None
    seed: int = 0

    def __post_init__(self):
        _nonneg("force noise", self.force_noise_N)
        if self.moment_noise_Nm is not None:
            _nonneg("moment noise", self.moment_noise_Nm)
        try:
            b = np.asarray(self.bias, dtype=float)
        except (TypeError, ValueError):
            raise ConfigurationError(f"sensor bias needs 6 numbers, got {self.bias!r}") from None
        if b.shape != (6,) or not np.isfinite(b).all():
            raise ConfigurationError(f"sensor bias needs 6 finite numbers, got {self.bias!r}")
        _nonneg("dropout", self.dropout)
        if not self.dropout < 1.0:
            raise ConfigurationError(f"sensor dropout must be in [0, 1), got {self.dropout!r}")
        if self.filter_hz is not None:
            _nonneg("filter cut-off", self.filter_hz)
            if self.filter_hz == 0:
                raise ConfigurationError("sensor filter cut-off must be > 0 Hz (or None)")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int | np.integer) or self.seed < 0:
            raise ConfigurationError(f"sensor seed must be an integer >= 0, got {self.seed!r}")

    @classmethod
    def from_options(
        cls,
        noise_N: float = 0.0,
        bias_N: float = 0.0,
        dropout: float = 0.0,
        filter_hz: float | None = None,
        seed: int = 0,
    ) -> FTSensorSpec:
        """The spec of the CLI options: force noise sigma and bias B [N] on every force
        axis, the moment channels ``MOMENT_LEVER_M`` times them."""
        _nonneg("noise", noise_N)
        _nonneg("bias", bias_N)
        lever = MOMENT_LEVER_M
        return cls(
            force_noise_N=float(noise_N),
            moment_noise_Nm=lever * float(noise_N),
            bias=(float(bias_N),) * 3 + (lever * float(bias_N),) * 3,
            dropout=float(dropout),
            filter_hz=filter_hz,
            seed=int(seed),
        )

    @property
    def ideal(self) -> bool:
        """True when the sensors are perfect."""
        return (
            self.force_noise_N == 0
            and not self.moment_noise_Nm
            and not any(self.bias)
            and self.dropout == 0
            and self.filter_hz is None
        )


@jit
def sensor_readings(f_true, H, Rl, pl, Rs, ps, bias, noise):
    """Ideal readings + bias + noise (L, 6), sensor axes at the sensor origin, of the true
    wrenches f_true (L, 6) on the object at the grasp points (world axes): f_s = R_s^T f,
    n_s = R_s^T (n + (p_grasp - p_sensor) x f). H: (L, 4, 4) world placements of the
    joints carrying grasp frame (Rl, pl)[i] and sensor frame (Rs, ps)[i]."""
    L = f_true.shape[0]
    out = np.empty((L, 6))
    for i in range(L):
        Rg, pg = place(H[i], Rl[i], pl[i])
        RS, pS = place(H[i], Rs[i], ps[i])
        f = f_true[i]
        out[i, :3] = mtv(RS, f[:3]) + bias[:3] + noise[i, :3]
        out[i, 3:] = mtv(RS, f[3:] + cross3(pg - pS, f[:3])) + bias[3:] + noise[i, 3:]
    return out


@jit
def readings_to_world(readings, H, Rl, pl, Rs, ps):
    """Readings (L, 6) back to wrenches at the grasp points, world axes (the inverse map
    of :func:`sensor_readings` without bias and noise)."""
    L = readings.shape[0]
    out = np.empty((L, 6))
    for i in range(L):
        Rg, pg = place(H[i], Rl[i], pl[i])
        RS, pS = place(H[i], Rs[i], ps[i])
        fw = mv(RS, readings[i, :3])
        out[i, :3] = fw
        out[i, 3:] = mv(RS, readings[i, 3:]) - cross3(pg - pS, fw)
    return out


def check_filter_cutoff(filter_hz: float | None, period_s: float) -> None:
    """:class:`ConfigurationError` unless the low-pass cut-off [Hz] is below the Nyquist
    rate 1 / (2 T) of the control period T [s] it is sampled at (None: no filter)."""
    if filter_hz is not None and not filter_hz < 0.5 / period_s:
        raise ConfigurationError(
            f"ft_filter_hz {filter_hz:g} Hz is not below the control Nyquist rate {0.5 / period_s:g} Hz "
            f"(half the {1.0 / period_s:g} Hz control rate); valid: (0, {0.5 / period_s:g}) Hz, or no filter"
        )


class FTSensors:
    """The L wrist sensors of one run (state: noise generator, last valid reading,
    filter state).

    Args:
        n_arms: L. spec: imperfections. period_s: the control period T [s] (filter).
    """

    def __init__(self, n_arms: int, spec: FTSensorSpec | None = None, period_s: float = 1e-3):
        self.spec = spec or FTSensorSpec()
        self.n_arms = n_arms
        self._rng = np.random.default_rng(self.spec.seed)
        m_sigma = (
            self.spec.moment_noise_Nm
            if self.spec.moment_noise_Nm is not None
            else MOMENT_LEVER_M * self.spec.force_noise_N
        )
        self._sigma = np.array([self.spec.force_noise_N] * 3 + [m_sigma] * 3)
        self.bias = np.asarray(self.spec.bias, float)
        self._noisy = bool(np.any(self._sigma > 0))
        self._zeros = np.zeros((n_arms, 6))
        fc = self.spec.filter_hz
        check_filter_cutoff(fc, period_s)
        self._alpha = None if fc is None else 1.0 - math.exp(-2.0 * math.pi * fc * period_s)
        self._last: np.ndarray | None = None  # last delivered reading (dropout, filter)
        self._prev_input: np.ndarray  # last reading before the filter; set by deliver()

    @property
    def passthrough(self) -> bool:
        """True when :meth:`deliver` returns its input (no dropout, no filter): the raw
        reading is the delivered one."""
        return self.spec.dropout == 0 and self._alpha is None

    def noise(self) -> np.ndarray:
        """(L, 6) the noise of the next reading [N, N m]: zeros for noise-free sensors,
        else the next draw of the seeded generator."""
        if self._noisy:
            return self._rng.standard_normal((self.n_arms, 6)) * self._sigma
        return self._zeros

    def deliver(self, raw: np.ndarray) -> np.ndarray:
        """The reading the controller gets (L, 6) from this instant's raw reading
        (bias and noise included): dropout, then the low-pass filter."""
        spec = self.spec
        x = raw
        if spec.dropout > 0 and self._last is not None:
            lost = self._rng.random(self.n_arms) < spec.dropout
            if lost.any():
                x = raw.copy()
                x[lost] = self._prev_input[lost]
        self._prev_input = x
        if self._alpha is not None and self._last is not None:
            x = self._last + self._alpha * (x - self._last)
        self._last = x
        return x
