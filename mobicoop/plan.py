"""What one run may ask for: the caps every entry point applies before any work, and
:func:`check_plan`, which checks a scenario's settings against them and against each
other (the API and the CLI alike).
"""

from __future__ import annotations

import math
from pathlib import Path

from .exceptions import ConfigurationError
from .model.description import MAX_ARMS as _MAX_ARMS

__all__ = [
    "check_plan",
    "MAX_PHYSICS_STEPS",
    "MAX_TRAJECTORY_SPAN_S",
    "MAX_ARMS",
    "MAX_SEED",
    "MAX_DELAY_STEPS",
]

#: Most physics steps in one run (simulated time x physics rate; 500 s at 1 kHz): bounds
#: the log's memory (about 1.6 kB per control instant with two arms) and the run time.
MAX_PHYSICS_STEPS = 500_000
#: Longest trajectory at the run's speed [s], because reachability runs inverse kinematics
#: over the whole trajectory (every 0.1 s), whatever the simulated duration.
MAX_TRAJECTORY_SPAN_S = 2_000.0
#: Most arms L in one system (:data:`mobicoop.model.description.MAX_ARMS`).
MAX_ARMS = _MAX_ARMS
#: Largest error seed (numpy's seeds are unbounded; the case id holds it).
MAX_SEED = 2**63 - 1
#: Largest delay of the controller [control periods].
MAX_DELAY_STEPS = 100_000


def _short(x, n: int = 60) -> str:
    r = repr(x)
    return r if len(r) <= n else r[: n - 3] + "..."


def _trajectory_span(cfg) -> float:
    """Nominal duration [s] of the config's trajectory (the file is parsed strictly)."""
    from .model.trajectory import Trajectory, load_trajectory, paper_scenario_path, parse_trajectory

    t = cfg.trajectory
    assert cfg.n_arms is not None, "ScenarioConfig.__post_init__ resolves n_arms"
    n_internal = 6 * (cfg.n_arms - 1)
    if isinstance(t, Trajectory):
        return t.spec.duration
    if isinstance(t, dict):
        return parse_trajectory(t, n_internal).duration
    path = paper_scenario_path() if t is None else Path(t)
    try:
        stamp = path.stat().st_mtime_ns
    except OSError:
        stamp = None  # load_trajectory says why
    key = (str(path), n_internal, stamp)
    if key not in _SPANS:  # a grid checks one file once per case: parse it once
        _SPANS[key] = load_trajectory(path, n_internal).duration
    return _SPANS[key]


_SPANS: dict = {}


def check_plan(cfg, span_s: float | None = None) -> float:
    """Check a run (a :class:`~mobicoop.config.ScenarioConfig`) can start and ends in
    bounded time and memory; returns its duration [s].

    Everything :class:`~mobicoop.config.ScenarioConfig` cannot see alone: the control rate against the
    physics rate 1 / ``max_step``; at least one control instant (duration x rate >= 1);
    at most :data:`MAX_PHYSICS_STEPS` physics steps (duration and settling); a trajectory
    of at most :data:`MAX_TRAJECTORY_SPAN_S` at the run's speed; seed >= 0; L at most
    :data:`MAX_ARMS`; no Euler orientation error with the kinematic controller (it has
    none). The trajectory file is parsed (strictly) here; ``span_s`` [s, nominal speed]
    gives the span of a trajectory passed apart from the config instead.
    """
    if cfg.orientation != "so3" and cfg.controller == "kinematic":
        raise ConfigurationError(
            f"orientation {cfg.orientation!r} applies to the dynamic and pinv controllers; the "
            f"kinematic controller has no orientation option: leave it 'so3'"
        )
    seed = cfg.seed
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise ConfigurationError(f"seed must be an integer in [0, 2**63 - 1], got {_short(seed)}")
    L = cfg.n_arms
    if isinstance(L, bool) or not isinstance(L, int) or not 1 <= L <= MAX_ARMS:
        raise ConfigurationError(f"the number of arms must be an integer in [1, {MAX_ARMS}], got {_short(L)}")
    ms = cfg.max_step
    if (
        isinstance(ms, bool)
        or not isinstance(ms, int | float)
        or not (math.isfinite(ms) and 1e-6 <= ms <= 0.1)
    ):
        raise ConfigurationError(f"max_step must be a number of seconds in [1e-6, 0.1], got {ms!r}")
    physics_hz = 1.0 / ms
    rate = float(cfg.rate_hz)
    if rate > physics_hz * (1 + 1e-9):
        raise ConfigurationError(
            f"control rate {rate:g} Hz is above the physics rate {physics_hz:g} Hz; valid: "
            f"0 < rate <= {physics_hz:g} Hz"
        )
    if cfg.delay_steps > MAX_DELAY_STEPS:
        raise ConfigurationError(
            f"delay_steps {_short(cfg.delay_steps)} is above the cap of {MAX_DELAY_STEPS} control periods"
        )
    span = (_trajectory_span(cfg) if span_s is None else float(span_s)) / float(cfg.speed)
    if span > MAX_TRAJECTORY_SPAN_S:
        raise ConfigurationError(
            f"the trajectory lasts {span:.4g} s at speed {cfg.speed:g}, more than the cap of "
            f"{MAX_TRAJECTORY_SPAN_S:g} s (its reachability is checked over the whole span); "
            f"raise --speed or shorten the trajectory"
        )
    hold = cfg.hold_s
    if isinstance(hold, bool) or not isinstance(hold, int | float) or not (math.isfinite(hold) and hold >= 0):
        raise ConfigurationError(f"hold_s must be a number of seconds >= 0, got {hold!r}")
    d = cfg.duration_s
    if d is not None:
        if isinstance(d, bool) or not isinstance(d, int | float) or not (math.isfinite(d) and d > 0):
            raise ConfigurationError(f"duration must be a positive number of seconds, got {d!r}")
        duration = float(d)
    else:
        duration = span + float(hold)
    if round(duration * rate) < 1:
        raise ConfigurationError(
            f"{duration:g} s at {rate:g} Hz gives no control instant; the run needs "
            f"duration x rate >= 1 (give a longer --duration or a higher --rate)"
        )
    settle = cfg.settle_used_s if isinstance(cfg.settle_used_s, int | float) else 0.0
    steps = (duration + settle) * physics_hz
    if steps > MAX_PHYSICS_STEPS:
        raise ConfigurationError(
            f"{duration:g} s (+ {settle:g} s settling) at the physics rate {physics_hz:g} Hz is "
            f"{steps:.3g} physics steps, more than the cap of {MAX_PHYSICS_STEPS}; give a "
            f"shorter --duration"
        )
    return duration
