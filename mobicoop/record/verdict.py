"""A run's two judgements, stability and performance, and its one-word verdict.

The simulator stops a run that leaves its *divergence bounds*
(:class:`~mobicoop.sim.runlog.StabilityBounds`: numerical blow-up, far outside any task:
0.5 m, 1 rad, 1000 N, 500 N m, 1 mm of grasp gap). The *performance tolerances*
(:class:`Tolerances`: 5 cm, 0.2 rad, 100 N, 50 N m by default, settable per run) say
what the task asks. They are two different things: a sluggish but stable controller
misses its tolerances without diverging, and a loop that rings can stay inside both.

**stability** (pure function of the log at the control instants, period T):

* ``unstable``: the run left the divergence bounds, a state or the controller's output
  became non-finite, or it did so *while settling* (before t = 0; reason "while
  settling: ...").
* ``growing``: some series has a mode whose envelope grows (growth test below).
* ``oscillatory``: some error series rings in a sustained way (ringing test below).
* ``stable``: none of these.

**performance**: ``{"within": bool, "worst": series, "value": x, "tolerance": tol,
"ratio": x / tol, "ratios": {series: ratio}}`` with x the largest error norm of a series
over the logged instants (series units: m, rad, N, N m) and ``within`` true when every
ratio is <= 1; None when the controller gave no desired values.

**verdict**, the one-word summary (:data:`VERDICTS`), in this order:

====================  ================================================================
verdict               when
====================  ================================================================
``unstable``          stability ``unstable`` (also while settling, with or without
                      desired values)
``growing``           stability ``growing``
``oscillatory``       stability ``oscillatory``
``slipped``           stable, but a grasp would slip: its wrench left the pad's friction
                      cone, centre-of-pressure or torsion limit
                      (:func:`mobicoop.model.grasp_model.slip_check`, rigid and compliant grasps)
``untracked``         stable, but the controller gave no desired values (nothing asked)
``out-of-tolerance``  stable, but some error left its tolerance (``performance``)
``ok``                stable and every error within its tolerance
====================  ================================================================

Ranking from worst to best (:data:`VERDICT_RANK`): unstable, growing, oscillatory,
slipped, out-of-tolerance, untracked, ok.

Every window is a number of control periods, so that the same discrete-time behaviour
gets the same verdict at any rate; the one floor in seconds is the start transient of
the growth test (the motion servos' settling time, :data:`TRANSIENT_S`).

**Ringing test.** The series are the error *vectors* (desired minus actual,
:func:`error_vectors`), not their norms: the norm of a vector that flips sign every
instant is constant, so a Nyquist oscillation is invisible in |e|. The *ringing
component* of a series x (each component of a vector series) is its upper-band part,
the fourth difference

    r_k = (x_{k-2} - 4 x_{k-1} + 6 x_k - 4 x_{k+1} + x_{k+2}) / 16,

a zero-phase filter with gain sin^4(pi f T): 1 at the Nyquist frequency 1/(2T), 1/4 at
1/(4T), (pi f T)^4 below. The band it sees is a fixed fraction of the control rate, so
a physical oscillation well below it (2 Hz of 4 cm: gain 2.4e-3 at 28 Hz, 1.6e-9 at
1 kHz) is a tracking error at every rate, not ringing.
Its envelope is the RMS of |r_k| (Euclidean norm over the components) over a sliding
window of :data:`WINDOW_PERIODS` (10) control periods (for a Nyquist oscillation +-A it
is A). A series rings when that envelope exceeds :data:`RINGING_FRACTION` (2 %) of the
series' tolerance for at least :data:`SUSTAIN_PERIODS` (50) control periods in total, or
for the whole run when it is shorter: a decaying oscillation (a cold start, a step; a
pole at -0.9 from 30 N is above 2 N for 26 periods) stays stable, a sustained one or a
burst of more than 50 periods does not. In amplitude, at the default tolerances: 2 N of
internal force, 1 N m of internal moment, 1 mm of object or platform position, 4 mrad of
orientation or yaw.

**Growth test.** On every error vector series and on the arms' joint velocities (each
over its velocity limit, the log's ``joint_velocity_normalised``: it carries the
null-space motion of redundant arms, which is not separated out). After the start
transient (the first max(:data:`TRANSIENT_PERIODS` periods, :data:`TRANSIENT_S`), at
most half the run) the rest of the run is cut into :data:`GROWTH_BLOCKS` (16) equal
blocks; the log of each block's RMS second difference -(x_{k-1} - 2 x_k + x_{k+1}) / 4
(gain sin^2(pi f T): it removes the mean and the slow motion and passes a slow mode
better than the fourth difference; the slope of a mode's log envelope does not depend
on the filter's gain at its frequency) is fitted by least squares against time. A
series grows when the fitted rate lambda > 0 gives a doubling time ln 2 / lambda
shorter than :data:`GROWTH_MULTIPLE` (0.5) times the fitted span (at least two
doublings over it), the fit explains the data (R^2 >= :data:`GROWTH_R2`, 0.6: a mode
excited by the motion and damped again rises and falls, a growing one rises), and the
fitted envelope at the end reaches :data:`GROWTH_FLOOR` (1e-3) of the series' tolerance
(of the velocity limit for joint velocities): below that, a growth is too small to
matter within the run. The reason gives the rate [1/s] and the doubling time [s].
Measured (paper scenario, ±30 % inertia errors, seed 0, 10 s): two Pandas at 26 Hz
after a 2 s settle grow (internal moment error doubling every 2.1 s, joint velocities
every 2.2 s, R^2 0.91 and 0.98); two PUMAs at 27 Hz (1.85 s settle), 28 Hz (2 s) and
1 kHz (0.2 s, and a cold start), and the kinematic controller at a quarter speed at
1 kHz (0.2 s), do not.

Numbers reported with every verdict (``Verdict.numbers``), per series: ``ringing_max``
(largest envelope, series units), ``ringing_s`` (time above the threshold [s]),
``nyquist_share`` (energy of r over the energy of x minus its mean [-]),
``alternation`` (the least-squares rho of r_{k+1} = -rho r_k: about 1 for a sustained
Nyquist oscillation, the magnitude of the pole -rho of a decaying one, 2/3 for white
noise) and ``growth`` (``rate_per_s``, ``doubling_s``, ``r2``, ``end``, ``floor``,
``span_s``, ``growing``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import NamedTuple

import numpy as np

from ..exceptions import ConfigurationError
from .signals import (
    GROWTH_BLOCKS,
    GROWTH_FLOOR,
    GROWTH_MULTIPLE,
    GROWTH_R2,
    RINGING_FRACTION,
    SUSTAIN_PERIODS,
    TRANSIENT_PERIODS,
    TRANSIENT_S,
    WINDOW_PERIODS,
    _as_columns,
    growth,
    ringing_component,
    ringing_envelope,
    series_numbers,
)

__all__ = [
    "Verdict",
    "VERDICTS",
    "VERDICT_RANK",
    "STABILITIES",
    "SERIES_BOUNDS",
    "SERIES_TOLERANCES",
    "Tolerances",
    "RINGING_FRACTION",
    "WINDOW_PERIODS",
    "SUSTAIN_PERIODS",
    "TRANSIENT_PERIODS",
    "TRANSIENT_S",
    "GROWTH_BLOCKS",
    "GROWTH_MULTIPLE",
    "GROWTH_R2",
    "GROWTH_FLOOR",
    "bounds_of",
    "classify",
    "classify_result",
    "error_vectors",
    "growth",
    "performance",
    "ringing_component",
    "ringing_envelope",
    "series_numbers",
]

VERDICTS = ("ok", "out-of-tolerance", "slipped", "oscillatory", "growing", "unstable", "untracked")
STABILITIES = ("stable", "oscillatory", "growing", "unstable")

#: Worst first: the rank of a verdict when runs or seeds are compared (lower is worse).
VERDICT_RANK = {
    "unstable": 0,
    "growing": 1,
    "oscillatory": 2,
    "slipped": 3,
    "out-of-tolerance": 4,
    "untracked": 5,
    "ok": 6,
}

#: The error series judged and their default divergence bounds (StabilityBounds) [SI units].
SERIES_BOUNDS = {
    "object_position_error": 0.5,  # m
    "object_orientation_error": 1.0,  # rad
    "platform_position_error": 0.5,  # m
    "platform_yaw_error": 1.0,  # rad
    "internal_force_error": 1000.0,  # N
    "internal_moment_error": 500.0,  # N m
}

#: The default performance tolerances of the same series (:class:`Tolerances`) [SI units].
SERIES_TOLERANCES = {
    "object_position_error": 0.05,  # m
    "object_orientation_error": 0.2,  # rad
    "platform_position_error": 0.05,  # m
    "platform_yaw_error": 0.2,  # rad
    "internal_force_error": 100.0,  # N
    "internal_moment_error": 50.0,  # N m
}

#: Key of the joint velocities over their limits in the log (:mod:`mobicoop.record.results`).
JOINT_VELOCITY = "joint_velocity_normalised"


@dataclass(frozen=True)
class Tolerances:
    """Performance tolerances of a run: the largest error norms the task accepts.

    Attributes:
        object_position_m: Object position error [m] (5 cm).
        object_orientation_rad: Object orientation error angle [rad] (0.2 rad).
        platform_position_m: Platform position error [m] (5 cm).
        platform_yaw_rad: Platform yaw error [rad] (0.2 rad).
        internal_force_N: Internal force error norm [N] (100 N).
        internal_moment_Nm: Internal moment error norm [N m] (50 N m).
    """

    object_position_m: float = 0.05
    object_orientation_rad: float = 0.2
    platform_position_m: float = 0.05
    platform_yaw_rad: float = 0.2
    internal_force_N: float = 100.0
    internal_moment_Nm: float = 50.0

    def __post_init__(self):
        for f in fields(self):
            x = getattr(self, f.name)
            if isinstance(x, bool) or not isinstance(x, int | float) or not (math.isfinite(x) and x > 0):
                raise ConfigurationError(f"tolerance {f.name} must be a finite number > 0, got {x!r}")

    @classmethod
    def from_any(cls, value) -> Tolerances:
        """A Tolerances from None (the defaults), a Tolerances or a dict of its fields
        (:class:`ConfigurationError` naming a bad key or value and the valid ones)."""
        if value is None:
            return cls()
        if isinstance(value, cls):
            return value
        if not isinstance(value, Mapping):
            raise ConfigurationError(
                f"tolerances must be a dict of {[f.name for f in fields(cls)]}, got {type(value).__name__}"
            )
        bad = sorted(set(value) - {f.name for f in fields(cls)})
        if bad:
            raise ConfigurationError(f"unknown tolerances {bad}; valid: {[f.name for f in fields(cls)]}")
        return cls(**dict(value))

    def as_series(self) -> dict:
        """The tolerances keyed like :data:`SERIES_TOLERANCES`."""
        return {k: float(getattr(self, f)) for k, f in _BOUND_FIELDS.items()}

    def describe(self) -> str:
        """The tolerances in words, for reports."""
        return (
            f"object {self.object_position_m * 100:g} cm / {self.object_orientation_rad:g} rad, "
            f"platform {self.platform_position_m * 100:g} cm / {self.platform_yaw_rad:g} rad, "
            f"internal {self.internal_force_N:g} N / {self.internal_moment_Nm:g} N m"
        )


class Verdict(NamedTuple):
    """A run's judgements.

    Attributes:
        verdict: The one-word summary, one of :data:`VERDICTS`.
        reason: One sentence: the series and numbers that decided it ("" for "ok").
        numbers: The numbers used: per series (``series_numbers``) and the thresholds.
        stability: One of :data:`STABILITIES`.
        performance: The performance dict (module docstring), None without desired values.
    """

    verdict: str
    reason: str
    numbers: dict
    stability: str = "stable"
    performance: dict | None = None


def performance(series: Mapping[str, np.ndarray], tolerances=None) -> dict:
    """The performance dict (module docstring) of error series (vectors or norms, NaN
    rows skipped) against ``tolerances`` (a :class:`Tolerances`, a mapping like
    :data:`SERIES_TOLERANCES`, or None for the defaults)."""
    tol = _tolerance_map(tolerances)
    ratios, values = {}, {}
    for k, x in series.items():
        x = _as_columns(x)
        x = x[~np.isnan(x).any(axis=1)]
        if not len(x):
            continue
        values[k] = float(np.max(np.linalg.norm(x, axis=1)))
        ratios[k] = values[k] / tol[k]
    if not ratios:
        return {"within": True, "worst": None, "value": None, "tolerance": None, "ratio": None, "ratios": {}}
    worst = max(ratios, key=lambda k: ratios[k])
    return {
        "within": bool(all(r <= 1.0 for r in ratios.values())),
        "worst": worst,
        "value": values[worst],
        "tolerance": tol[worst],
        "ratio": ratios[worst],
        "ratios": ratios,
    }


def _tolerance_map(tolerances) -> dict:
    if tolerances is None:
        return dict(SERIES_TOLERANCES)
    if isinstance(tolerances, Tolerances):
        return tolerances.as_series()
    if isinstance(tolerances, Mapping) and set(tolerances) <= set(SERIES_TOLERANCES):
        return dict(SERIES_TOLERANCES, **{k: float(v) for k, v in tolerances.items()})
    return Tolerances.from_any(tolerances).as_series()


def _words(k: str) -> str:
    return k.replace("_", " ")


def _checked(t_s, series, period_s, tolerances, joint_velocity):
    """(tolerances by series, every series to judge) of :func:`classify`'s arguments, or a
    :class:`ConfigurationError` naming the bad one."""
    if not (isinstance(period_s, int | float) and math.isfinite(period_s) and period_s > 0):
        raise ConfigurationError(f"period_s must be a positive number of seconds, got {period_s!r}")
    unknown = set(series) - set(SERIES_TOLERANCES)
    if unknown:
        raise ConfigurationError(f"unknown error series {sorted(unknown)}; valid: {list(SERIES_TOLERANCES)}")
    tol = _tolerance_map(tolerances)
    n = len(np.asarray(t_s))
    named = dict(series)
    if joint_velocity is not None:
        named[JOINT_VELOCITY] = joint_velocity
    for k, x in named.items():
        if len(np.asarray(x)) != n:
            raise ConfigurationError(f"series {k!r} has {len(np.asarray(x))} samples, t_s has {n}")
    return tol, named


def _growth_and_ringing(cleaned: dict, period_s: float, tol: dict, has_desired: bool, out: dict):
    """The fastest-growing series (rate, name, growth numbers) and the most ringing one
    (score, name, series numbers), each None when there is none; every series' numbers
    go to ``out``."""
    grow, ring = None, None
    for k, x in cleaned.items():
        if k == JOINT_VELOCITY:
            g = growth(x, period_s, 1.0)
            out[k] = {"growth": g}
        else:
            if not has_desired:
                continue
            sn = series_numbers(x, period_s, tol[k])
            out[k] = sn
            g = sn["growth"]
            if sn["n_envelope"]:
                need = min(SUSTAIN_PERIODS, sn["n_envelope"])
                if sn["n_above"] >= need and sn["n_above"] > 0:
                    score = sn["ringing_max"] / sn["threshold"]
                    if ring is None or score > ring[0]:
                        ring = (score, k, sn)
        if g["growing"] and (grow is None or g["rate_per_s"] > grow[0]):
            grow = (g["rate_per_s"], k, g)
    return grow, ring


def classify(
    t_s: np.ndarray,
    series: Mapping[str, np.ndarray],
    period_s: float,
    stable: bool,
    has_desired: bool,
    tolerances=None,
    *,
    joint_velocity: np.ndarray | None = None,
    reason: str = "",
) -> Verdict:
    """The judgements of one run (definitions and thresholds: module docstring).

    Args:
        t_s: Control instants (N,) [s] (used for the length check only; the series are
            uniform at ``period_s``).
        series: Error time series at the control instants, (N, d) error vectors
            (:func:`error_vectors`; norms (N,) are accepted but hide Nyquist ringing),
            keyed by the names of :data:`SERIES_TOLERANCES` (missing keys are skipped):
            object_position_error [m], object_orientation_error [rad],
            platform_position_error [m], platform_yaw_error [rad], internal_force_error
            [N], internal_moment_error [N m].
        period_s: Control period T [s].
        stable: The run never left the divergence bounds (nor became non-finite).
        has_desired: The controller gave desired values.
        tolerances: Performance tolerances (a :class:`Tolerances`, a mapping like
            :data:`SERIES_TOLERANCES`, or None for the defaults).
        joint_velocity: (N, n) the arms' joint velocities over their limits [-] (None:
            not judged).
        reason: Why the run was stopped (the simulator's reason), quoted when unstable.
    """
    tol, named = _checked(t_s, series, period_s, tolerances, joint_velocity)
    numbers: dict = {
        "ringing_fraction": RINGING_FRACTION,
        "window_periods": WINDOW_PERIODS,
        "sustain_periods": SUSTAIN_PERIODS,
        "transient_periods": TRANSIENT_PERIODS,
        "transient_s": TRANSIENT_S,
        "growth_multiple": GROWTH_MULTIPLE,
        "growth_r2": GROWTH_R2,
        "growth_floor": GROWTH_FLOOR,
        "period_s": float(period_s),
        "tolerances": tol,
        "series": {},
    }
    perf = performance(series, tol) if has_desired else None

    def done(stability, why):
        if stability != "stable":
            word = stability
        elif not has_desired:
            word = "untracked"
        elif perf is not None and not perf["within"]:
            word = "out-of-tolerance"
            why = (
                f"{_words(perf['worst'])} reaches {perf['value']:.3g} against a tolerance of "
                f"{perf['tolerance']:.3g} ({perf['ratio']:.3g} x)"
            )
        else:
            word = "ok"
        if word == "untracked" and not why:
            why = "the controller gave no desired values"
        return Verdict(word, why, numbers, stability, perf)

    if not stable:
        return done("unstable", reason or "the run left the divergence bounds")
    cleaned = {}
    for k, x in named.items():
        x = _as_columns(x)
        if np.isinf(x).any():
            return done("unstable", f"{_words(k)} is infinite")
        cleaned[k] = x[~np.isnan(x).any(axis=1)]  # instants without desired values
    grow, ring = _growth_and_ringing(cleaned, period_s, tol, has_desired, numbers["series"])
    if grow is not None:
        _, k, g = grow
        what = "joint velocities (over their limits)" if k == JOINT_VELOCITY else _words(k)
        return done(
            "growing",
            f"{what} grow: ringing envelope rate {g['rate_per_s']:.3g} 1/s, doubling every "
            f"{g['doubling_s']:.3g} s over {g['span_s']:.3g} s (R^2 {g['r2']:.2f}), "
            f"reaching {g['end']:.3g}",
        )
    if ring is not None:
        _, k, sn = ring
        return done(
            "oscillatory",
            f"{_words(k)} rings: envelope up to {sn['ringing_max']:.3g} "
            f"(threshold {sn['threshold']:.3g}) for {sn['n_above']} control periods "
            f"({sn['ringing_s']:.3g} s), alternation {sn['alternation']:.2f}",
        )
    return done("stable", "")


def error_vectors(arrays: Mapping[str, np.ndarray]) -> dict:
    """The error vectors (desired minus actual) of a run log, keyed like
    :data:`SERIES_BOUNDS`; their norms are the logged ``*_error`` series.

    From the log keys (:mod:`mobicoop.record.results`): object_position_error (N, 3) [m] world
    axes; object_orientation_error (N, 3) log(R_des R^T) [rad] world axes (R from the
    quaternion of ``object_pose``); platform_position_error (N, 2) [m];
    platform_yaw_error (N, 1) wrapped into [-pi, pi) [rad]; internal_force_error
    (N, 3(L-1)) [N] and internal_moment_error (N, 3(L-1)) [N m], the force and moment
    parts of f_int,des - f_int. Rows without desired values (NaN) give NaN.
    """
    from scipy.spatial.transform import Rotation

    A = arrays
    out = {}
    pose = np.asarray(A["object_pose"], float)
    n = len(pose)
    out["object_position_error"] = np.asarray(A["object_position_des"], float) - pose[:, :3]
    Rdes = np.asarray(A["object_rotation_des"], float)
    rot = np.full((n, 3), np.nan)
    good = np.all(np.isfinite(Rdes.reshape(n, 9)), axis=1) if n else np.zeros(0, bool)
    if good.any():
        R = Rotation.from_quat(pose[good, 3:7]).as_matrix()
        E = np.einsum("nij,nkj->nik", Rdes[good], R)  # R_des R^T
        rot[good] = Rotation.from_matrix(E).as_rotvec()
    out["object_orientation_error"] = rot
    dp = np.asarray(A["platform_pose_des"], float) - np.asarray(A["platform_pose"], float)
    out["platform_position_error"] = dp[:, :2]
    out["platform_yaw_error"] = ((dp[:, 2:3] + math.pi) % (2 * math.pi)) - math.pi
    ew = np.asarray(A["internal_wrench_des"], float) - np.asarray(A["internal_wrench"], float)
    ew = ew.reshape(n, -1, 6)
    out["internal_force_error"] = ew[:, :, :3].reshape(n, -1)
    out["internal_moment_error"] = ew[:, :, 3:].reshape(n, -1)
    return out


_BOUND_FIELDS = {  # series -> field of mobicoop.sim.runlog.StabilityBounds
    "object_position_error": "object_position_m",
    "object_orientation_error": "object_orientation_rad",
    "platform_position_error": "platform_position_m",
    "platform_yaw_error": "platform_yaw_rad",
    "internal_force_error": "internal_force_N",
    "internal_moment_error": "internal_moment_Nm",
}


def bounds_of(stability_bounds) -> dict:
    """The per-series bounds of a :class:`~mobicoop.sim.runlog.StabilityBounds` (any object
    with its field names), keyed like :data:`SERIES_BOUNDS`."""
    return {k: float(getattr(stability_bounds, f)) for k, f in _BOUND_FIELDS.items()}


def classify_result(result, tolerances=None) -> Verdict:
    """:func:`classify` on a :class:`~mobicoop.record.results.SimulationResult`: its error
    vectors (:func:`error_vectors`), joint velocities, rate (``metadata["rate_hz"]``),
    outcome and reason. ``tolerances``: a :class:`Tolerances`, a mapping or None (the
    run's ``metadata["tolerances"]``, else the defaults)."""
    A = result.arrays
    rate = result.metadata.get("rate_hz")
    if not rate:
        raise ConfigurationError("the result's metadata has no rate_hz; cannot judge it")
    if tolerances is None:
        tolerances = result.metadata.get("tolerances")
    jv = A.get(JOINT_VELOCITY)
    reason = result.reason if not result.stable else ""
    series = error_vectors(A) if result.has_desired else {}
    return classify(
        A["t"],
        series,
        1.0 / float(rate),
        bool(result.stable),
        bool(result.has_desired),
        tolerances,
        joint_velocity=jv,
        reason=reason,
    )
