"""The signal tests behind a run's stability (definitions: :mod:`mobicoop.record.verdict`):
the ringing component of a sampled error series (a zero-phase fourth difference, gain 1 at
the Nyquist frequency), its envelope, and the growth fit of a mode's envelope, each in
control periods so that they mean the same at every control rate."""

from __future__ import annotations

import math

import numpy as np

from ..exceptions import ConfigurationError

RINGING_FRACTION = 0.02
"""Ringing threshold: fraction of a series' tolerance [-]."""

WINDOW_PERIODS = 10
"""Sliding window of the ringing envelope [control periods]."""

SUSTAIN_PERIODS = 50
"""Control periods the ringing envelope must stay above the threshold to count as sustained."""

TRANSIENT_PERIODS = 50
"""Start transient left out of the growth fit [control periods] (and at least TRANSIENT_S)."""

TRANSIENT_S = 0.25
"""Floor of the start transient [s], five time constants 1/omega_n of the motion servos
(omega_n = 20 rad/s), a physical time that does not shrink with the control period."""

GROWTH_BLOCKS = 16
"""Blocks of the growth fit after the start transient."""

GROWTH_MULTIPLE = 0.5
"""A series grows when its doubling time is shorter than this multiple of the fitted span."""

GROWTH_R2 = 0.6
"""Least coefficient of determination of the growth fit [-]."""

GROWTH_FLOOR = 1e-3
"""Least fitted envelope at the end of the run, as a fraction of the series' tolerance."""


def _as_columns(x) -> np.ndarray:
    """A series as (N, d): a scalar series (N,) becomes one column."""
    x = np.asarray(x, float)
    if x.ndim == 1:
        return x[:, None]
    if x.ndim != 2:
        raise ConfigurationError(f"an error series must have shape (N,) or (N, d), got {x.shape}")
    return x


def ringing_component(x: np.ndarray) -> np.ndarray:
    """r_k = (x_{k-2} - 4 x_{k-1} + 6 x_k - 4 x_{k+1} + x_{k+2}) / 16 at the interior
    samples, (N - 4, d) for a series (N,) or (N, d): gain sin^4(pi f T) (1 at the
    Nyquist frequency), zero phase."""
    x = _as_columns(x)
    if len(x) < 5:
        return np.zeros((0, x.shape[1]))
    return (x[:-4] - 4.0 * x[1:-3] + 6.0 * x[2:-2] - 4.0 * x[3:-1] + x[4:]) / 16.0


def _second_difference(x: np.ndarray) -> np.ndarray:
    """-(x_{k-1} - 2 x_k + x_{k+1}) / 4, (N - 2, d): gain sin^2(pi f T), zero phase."""
    if len(x) < 3:
        return np.zeros((0, x.shape[1]))
    return -(x[:-2] - 2.0 * x[1:-1] + x[2:]) / 4.0


def ringing_envelope(x: np.ndarray, period_s: float | None = None) -> np.ndarray:
    """Envelope of the ringing component: the RMS of |r_k| over a sliding window of
    :data:`WINDOW_PERIODS` control periods (full windows only; length N - 4 - w + 1),
    series units. ``period_s`` is accepted for symmetry and does not change the window."""
    r = ringing_component(x)
    if len(r) == 0:
        return np.zeros(0)
    w = max(1, min(WINDOW_PERIODS, len(r)))
    c = np.concatenate([[0.0], np.cumsum(np.sum(r * r, axis=1))])
    ms = (c[w:] - c[:-w]) / w
    return np.sqrt(np.maximum(ms, 0.0))


def growth(x: np.ndarray, period_s: float, scale: float) -> dict:
    """The growth test of one series (module docstring) against its scale (tolerance or
    1 for a normalised series): a dict with ``rate_per_s`` [1/s], ``doubling_s`` [s]
    (None when not growing in the fit), ``r2``, ``end`` (fitted envelope at the end,
    series units), ``floor``, ``span_s``, ``growing``; ``None`` values and
    ``growing`` False when the run is too short to fit (fewer than 4 samples a block)."""
    x = _as_columns(x)
    n = len(x)
    skip = max(TRANSIENT_PERIODS, int(math.ceil(TRANSIENT_S / period_s - 1e-9)))
    skip = min(skip, n // 2)
    r = _second_difference(x[skip:])
    floor = GROWTH_FLOOR * scale
    out = {"rate_per_s": None, "doubling_s": None, "r2": None, "end": None, "floor": floor}
    out.update(span_s=len(r) * period_s, growing=False)
    b = len(r) // GROWTH_BLOCKS
    if b < 4:
        return out
    ms = np.sum(r[: b * GROWTH_BLOCKS] ** 2, axis=1).reshape(GROWTH_BLOCKS, b).mean(axis=1)
    tiny = 1e-300
    y = 0.5 * np.log(np.maximum(ms, tiny))
    t = (np.arange(GROWTH_BLOCKS) + 0.5) * b * period_s
    tm, ym = t.mean(), y.mean()
    stt = float(np.sum((t - tm) ** 2))
    lam = float(np.sum((t - tm) * (y - ym)) / stt)
    res = y - (ym + lam * (t - tm))
    syy = float(np.sum((y - ym) ** 2))
    r2 = 1.0 - float(np.sum(res**2)) / syy if syy > 0 else 0.0
    span = GROWTH_BLOCKS * b * period_s
    end = float(np.exp(ym + lam * (span - tm)))
    doubling = math.log(2.0) / lam if lam > 0 else None
    grows = bool(
        doubling is not None and doubling < GROWTH_MULTIPLE * span and r2 >= GROWTH_R2 and end >= floor
    )
    out.update(rate_per_s=lam, doubling_s=doubling, r2=r2, end=end, span_s=span, growing=grows)
    return out


def series_numbers(x: np.ndarray, period_s: float, tolerance: float) -> dict:
    """The ringing and growth numbers of one error series (module docstring) against its
    tolerance."""
    x = _as_columns(x)
    r = ringing_component(x)
    env = ringing_envelope(x)
    thr = RINGING_FRACTION * tolerance
    dev = x - x.mean(axis=0) if len(x) else x
    e_dev = float(np.sum(dev * dev))
    e_r = float(np.sum(r * r))
    rr = float(np.sum(r[:-1] * r[1:])) if len(r) > 1 else 0.0
    e_lag = float(np.sum(r[:-1] ** 2)) if len(r) > 1 else 0.0
    above = int(np.sum(env > thr))
    return {
        "ringing_max": float(env.max()) if len(env) else 0.0,
        "ringing_s": above * period_s,
        "nyquist_share": e_r / e_dev if e_dev > 0 else 0.0,
        "alternation": -rr / e_lag if e_lag > 0 else 0.0,
        "threshold": thr,
        "n_envelope": len(env),
        "n_above": above,
        "growth": growth(x, period_s, tolerance),
    }
