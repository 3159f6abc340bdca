"""Reproduce the report's experiments: ``mobicoop paper --out DIR``.

Writes ``fig3_trajectories.png``, ``fig4_dynamic_errors.png``,
``fig5_kinematic_errors.png``, ``stability_map.png``, ``animation.html``,
``summary.json`` (``runs``, ``limits``, ``limits_bounded``) and ``report.md`` into DIR.

Every run is judged by its verdict (:mod:`mobicoop.record.verdict`: "ok", "out-of-tolerance",
"oscillatory", "growing", "unstable", "untracked"), not only by its bounds; the worst
seed is ranked unstable, growing, oscillatory, out-of-tolerance, untracked, ok.

Runs (:data:`RUNS`; ±e inertia errors drawn with each error seed; the kinematic
controller's gravity model gets the same errors unless said otherwise), each over the
plan's ``seeds`` (5; 2 in the fast plan): ``runs[name]`` holds the metrics of seed 0 (so
old readers keep working), ``seeds`` and ``by_seed`` (min / median / max of every metric
over the seeds; the verdict per seed and the worst). A run whose outcome cannot depend
on the seed (exact model, no sensor noise) runs once and says ``seed_independent``.

* report: ``dynamic_exact``, ``dynamic_30`` (Fig. 4), ``kinematic_quarter_30`` (Fig. 5),
  ``kinematic_full_30``, ``kinematic_quarter_exact_gravity`` (the report put the model
  errors in the dynamic controller only);
* starts: ``*_cold`` (settle 0: the run starts from the IK pose with a zero integrator)
  and ``*_settled`` (a 2 s hold before t = 0, about 6 time constants of the kinematic
  controller's slowest mode) beside the default 0.2 s hold;
* the fast scenario (``mobicoop/data/fast_scenario.json``): ``fast_dynamic_*`` and
  ``fast_kinematic_*``, where the dynamics matter (1.2 m/s^2, 3.0 rad/s^2);
* beyond the report: four PUMAs, two UR5;
* beyond the report, a real robot and modern allocation (:data:`BEYOND_RUNS`): the
  PUMA's effort limits applied (``torque_limits="saturate"``), sensor faults with one
  step of delay, every load distribution, the torque-aware QP under the real limits,
  gains turning with the object, and redundant arms (two Pandas, two xArm7); a run the
  code refuses is listed under ``runs_skipped`` with the reason.

Limits, by bisection per seed: ``limits`` are the boundaries of verdict "ok", the worst
over the seeds (``limits.search[key]`` is the decisive seed's search, with every
seed's value in ``by_seed`` and ``per_seed``, and ``decided_by`` the verdict of the
not-ok neighbour); ``limits_bounded`` the same for "within the tolerances and never left
the divergence bounds". Each lowest-ok rate is confirmed by a long hold
(:func:`confirm_limit`, ``limits.confirmed``: the worst seed at the found rate for at
least ``PaperPlan.hold_s``, 20 s; the next rates up when it is not ok), and
``limits[key]`` is the confirmed rate. ``limits.settle`` states the settle the runs used
(the default, max(50 control periods, 0.2 s)). A search keeps an ok and a not-ok end of its
bracket and stops when they are ``resolution`` apart, reporting the ok end with its
not-ok neighbour; if the ok end of the search range is not ok, or the not-ok end is ok,
the range is exhausted and says so. ``limits.predicted`` holds the rate limits of the
sampled-data analysis (:mod:`mobicoop.studies.analysis`) for the limit runs' own controller,
the worst over the seeds: ``*_min_rate_hz`` (rho < 1 and every pole's zeta >= 0.05) and
apart from it the spectral-radius boundary ``*_rho_min_rate_hz`` (rho < 1 alone).
"""

from __future__ import annotations

import json
import math
import os
import shutil
import statistics
import sys
import time
import warnings
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

# a ProcessPoolExecutor whose workers die with this process (kill -9 leaves no orphan)
from .._procs import ParentBoundPool as ProcessPoolExecutor
from ..exceptions import ConfigurationError, MobicoopError, MobicoopWarning
from ..outputs import check_folder, lock_folder, remove_stale_temps, write_atomic
from ..record.results import write_json_atomic

__all__ = [
    "run_paper",
    "PaperPlan",
    "bisect_limit",
    "RUNS",
    "BEYOND_RUNS",
    "fast_scenario_path",
    "aggregate_seeds",
]

#: Folder of ``out`` keeping the finished runs of an interrupted ``paper`` run.
CACHE_DIR = ".paper-cache"

#: Limits beyond the report's claims, measured like them.
EXTRA_LIMITS = {
    "kinematic_min_rate_hz_current_gains": "kinematic controller, ¼ speed, ±30 %, gains turning "
    "with the object (kinematic_gains='current')",
}

REPORT_CLAIMS = {
    "dynamic_max_inertia_error": ("stable up to 50 % inertia errors (at 1 kHz)", ">=", 0.5),
    "dynamic_min_rate_hz": ("stable down to 120 Hz (with ±30 % errors)", "<=", 120.0),
    "kinematic_min_rate_hz": ("stable down to 200 Hz (a quarter of the speed)", "<=", 200.0),
}


def fast_scenario_path() -> Path:
    """The shipped fast scenario (``mobicoop/data/fast_scenario.json``)."""
    return Path(str(resources.files("mobicoop") / "data" / "fast_scenario.json"))


@dataclass(frozen=True)
class PaperPlan:
    """What ``mobicoop paper`` runs (the fast plan shortens everything for CI).

    Attributes:
        duration_s: Simulated time per run (None: the whole trajectory).
        seeds: Error seeds of every run and limit (5; the fast plan: 2).
        map_rates, map_errors: The stability-map grid (seed 0).
        error_range, error_resolution: Bisection of the dynamic controller's largest
            ok inertia error at 1 kHz.
        rate_range, rate_resolution: Bisection of the lowest ok control rates [Hz].
        analysis_poses, analysis_refine: Frozen poses of the predicted limits (evenly
            spread, then refinement rounds around the worst one).
        hold_s: The long hold confirming each lowest-ok rate: the decisive seed is run
            at the found rate for at least this long [s] (the fast plan: 2 s).
        confirm_steps: Rates tried above the found one (by ``rate_resolution``) when the
            long hold is not ok.
        workers: Processes.
    """

    duration_s: float | None = None
    seeds: tuple[int, ...] = (0, 1, 2, 3, 4)
    map_rates: tuple[float, ...] = (1000.0, 200.0, 120.0, 60.0, 30.0)
    map_errors: tuple[float, ...] = (0.0, 0.3, 0.6, 0.9)
    error_range: tuple[float, float] = (0.5, 0.95)
    error_resolution: float = 0.05
    rate_range: tuple[float, float] = (10.0, 1000.0)
    rate_resolution: float = 2.0
    analysis_poses: int = 9
    analysis_refine: int = 2
    hold_s: float = 20.0
    confirm_steps: int = 3
    workers: int = 2

    @classmethod
    def fast(cls) -> PaperPlan:
        return cls(
            duration_s=1.0,
            seeds=(0, 1),
            map_rates=(1000.0, 120.0, 10.0),
            map_errors=(0.0, 0.5),
            error_resolution=0.15,
            rate_resolution=40.0,
            analysis_poses=2,
            analysis_refine=0,
            hold_s=2.0,
            confirm_steps=1,
        )


def _quiet_run(cfg):
    """``run_scenario(cfg)`` without its feasibility warning: the report states each run's
    torque and velocity use itself."""
    from ..scenario import run_scenario

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MobicoopWarning)
        return run_scenario(cfg)


def _run(controller, rate, error, speed, duration, seed, kinematic_gains="fixed") -> dict:
    """Metrics (with the verdict) of one paper-scenario run."""
    from ..scenario import ScenarioConfig

    res = _quiet_run(
        ScenarioConfig(
            controller=controller,
            rate_hz=float(rate),
            inertia_error=float(error),
            speed=float(speed),
            duration_s=duration,
            seed=int(seed),
            kinematic_gains=kinematic_gains,
        )
    )
    _tick()
    return _metrics(res)


def _metrics(res) -> dict:
    """``res.metrics()`` plus the verdict (computed here until results.py records it)."""
    m = dict(res.metrics())
    if "verdict" not in m:
        from ..record.verdict import classify_result

        v = classify_result(res)
        m["verdict"] = v.verdict
        m["verdict_reason"] = v.reason
    return m


def bisect_limit(kind: str, plan: PaperPlan, seed: int = 0) -> dict:
    """Measure one limit of :data:`REPORT_CLAIMS` for one error seed by bisection, for
    both criteria (module docstring): {"ok": search, "bounded": search}; every point is
    simulated once and serves both."""
    if kind == "dynamic_max_inertia_error":
        lo, hi = plan.error_range  # lo expected ok, hi expected not

        def run(x):
            return _run("dynamic", 1000.0, x, 1.0, plan.duration_s, seed)

        res = plan.error_resolution
        unit, good_end, bad_end = "-", lo, hi
    elif kind in ("dynamic_min_rate_hz", "kinematic_min_rate_hz", *EXTRA_LIMITS):
        ctrl, speed = ("dynamic", 1.0) if kind.startswith("dynamic") else ("kinematic", 0.25)
        gains = "current" if kind.endswith("current_gains") else "fixed"
        lo, hi = plan.rate_range

        def run(x):
            return _run(ctrl, x, 0.3, speed, plan.duration_s, seed, gains)

        res = plan.rate_resolution
        unit, good_end, bad_end = "Hz", hi, lo
    else:
        raise ConfigurationError(f"unknown limit {kind!r}; valid: {list(REPORT_CLAIMS) + list(EXTRA_LIMITS)}")
    cache: dict[float, dict] = {}

    def point(x):
        if x not in cache:
            m = run(x)
            perf = m.get("performance") or {}
            cache[x] = {
                "value": x,
                "stable": m["stable"],
                "verdict": m["verdict"],
                "stability": m.get("stability"),
                "within": bool(perf.get("within", False)),
                "reason": m.get("verdict_reason") or m["reason"],
                "settle_s": m.get("settle_s"),
            }
        return cache[x]

    def search(criterion):
        def ok(x):
            p = point(x)
            # bounded: never left the tolerances nor diverged (it may ring or grow)
            return p["verdict"] == "ok" if criterion == "ok" else p["stability"] != "unstable" and p["within"]

        out = {
            "search_range": [lo, hi],
            "resolution": res,
            "unit": unit,
            "seed": int(seed),
            "criterion": (
                "verdict ok: stable (not unstable, growing or oscillatory) and within the "
                "tolerances (mobicoop.record.verdict)"
                if criterion == "ok"
                else "within the tolerances (5 cm, 0.2 rad, 100 N, 50 N m) and never left the "
                "divergence bounds (it may ring or grow)"
            ),
        }
        seen = []
        if ok(bad_end):
            seen.append(bad_end)
            out.update(
                value=bad_end,
                exhausted=True,
                unstable_neighbour=None,
                note="ok at the end of the search range: the limit lies beyond it",
            )
        elif not ok(good_end):
            seen += [bad_end, good_end]
            out.update(
                value=None,
                exhausted=True,
                unstable_neighbour=good_end,
                note="not ok already at the ok end of the search range",
            )
        else:
            seen += [bad_end, good_end]
            g, b = good_end, bad_end
            while abs(g - b) > res:
                mid = 0.5 * (g + b)
                if unit == "Hz":
                    mid = float(round(mid))
                if mid in (g, b):
                    break
                seen.append(mid)
                if ok(mid):
                    g = mid
                else:
                    b = mid
            out.update(
                value=g,
                exhausted=False,
                unstable_neighbour=b,
                note="the not-ok neighbour is within the resolution",
            )
        out["evaluated"] = [dict(cache[x], ok=ok(x)) for x in dict.fromkeys(seen)]
        nb = out.get("unstable_neighbour")
        out["decided_by"] = (
            {k: cache[nb][k] for k in ("value", "verdict", "stability", "reason")} if nb in cache else None
        )
        return out

    return {"ok": search("ok"), "bounded": search("bounded")}


#: The rate limits confirmed by a long hold (controller, speed, kinematic gain mode).
RATE_LIMITS = {
    "dynamic_min_rate_hz": ("dynamic", 1.0, "fixed"),
    "kinematic_min_rate_hz": ("kinematic", 0.25, "fixed"),
    "kinematic_min_rate_hz_current_gains": ("kinematic", 0.25, "current"),
}


def confirm_limit(kind: str, value: float | None, seed: int, plan: PaperPlan) -> dict:
    """The long hold of a lowest-ok rate: the decisive ``seed`` run at the found rate
    ``value`` for at least ``plan.hold_s`` (the trajectory, then rest). A run of the
    bisection that already lasted that long is its own hold. When the hold is not ok the
    next rates up (``plan.rate_resolution`` apart, ``plan.confirm_steps`` of them) are
    tried; ``value`` is the first ok one (None when none is)."""
    from ..scenario import default_system, make_trajectory

    ctrl, speed, gains = RATE_LIMITS[kind]
    out: dict = {"seed": int(seed), "found_hz": value, "hold_s": plan.hold_s, "tried": []}
    if value is None:
        out.update(confirmed=False, value=None, note="no rate found to confirm")
        return out
    run_s = (
        plan.duration_s
        if plan.duration_s is not None
        else make_trajectory(default_system(), None, speed).duration
    )
    if run_s >= plan.hold_s:
        out.update(
            confirmed=True,
            value=value,
            duration_s=run_s,
            note=f"the bisection's own run at the found rate lasted {run_s:g} s >= {plan.hold_s:g} s",
        )
        return out
    rate = float(value)
    for _ in range(plan.confirm_steps + 1):
        m = _run(ctrl, rate, 0.3, speed, plan.hold_s, seed, gains)
        out["tried"].append(
            {
                "rate_hz": rate,
                "verdict": m["verdict"],
                "stability": m.get("stability"),
                "reason": m.get("verdict_reason") or m["reason"],
                "settle_s": m.get("settle_s"),
            }
        )
        if m["verdict"] == "ok":
            out.update(confirmed=rate == value, value=rate, duration_s=plan.hold_s)
            return out
        rate += plan.rate_resolution
    out.update(confirmed=False, value=None, duration_s=plan.hold_s)
    return out


def _worst(kind: str, values: list):
    """The worst limit over seeds: the largest rate, the smallest error (None: worst)."""
    if any(v is None for v in values):
        return None
    return min(values) if kind == "dynamic_max_inertia_error" else max(values)


def _combine_limits(kind: str, per_seed: list[dict], criterion: str) -> dict:
    """The decisive seed's search with every seed's value (``by_seed``, ``per_seed``)."""
    searches = [p[criterion] for p in per_seed]
    values = [s["value"] for s in searches]
    worst = _worst(kind, values)
    decisive = next(s for s in searches if s["value"] == worst)
    nums = [v for v in values if v is not None]
    out = dict(decisive)
    out["seeds"] = [s["seed"] for s in searches]
    out["by_seed"] = {
        "values": values,
        "min": min(nums) if nums else None,
        "median": statistics.median(nums) if nums else None,
        "max": max(nums) if nums else None,
    }
    out["per_seed"] = [
        {k: s[k] for k in ("seed", "value", "unstable_neighbour", "exhausted")} for s in searches
    ]
    return out


# ------------------------------------------------------------------------------ runs
_FAST = "fast"  # placeholder for the fast scenario's path (resolved in the worker)

RUNS: dict[str, dict[str, Any]] = {
    # the report's runs
    "dynamic_exact": dict(controller="dynamic", inertia_error=0.0, speed=1.0),
    "dynamic_30": dict(controller="dynamic", inertia_error=0.3, speed=1.0),
    "kinematic_quarter_30": dict(controller="kinematic", inertia_error=0.3, speed=0.25),
    "kinematic_full_30": dict(controller="kinematic", inertia_error=0.3, speed=1.0),
    "kinematic_quarter_exact_gravity": dict(
        controller="kinematic", inertia_error=0.3, speed=0.25, kinematic_model_error=False
    ),
    # starts: cold (settle 0) and settled (2 s hold) beside the default 0.2 s hold
    "dynamic_30_cold": dict(controller="dynamic", inertia_error=0.3, speed=1.0, settle_s=0.0),
    "kinematic_quarter_30_cold": dict(controller="kinematic", inertia_error=0.3, speed=0.25, settle_s=0.0),
    "kinematic_full_30_cold": dict(controller="kinematic", inertia_error=0.3, speed=1.0, settle_s=0.0),
    "dynamic_30_settled": dict(controller="dynamic", inertia_error=0.3, speed=1.0, settle_s=2.0),
    "kinematic_quarter_30_settled": dict(controller="kinematic", inertia_error=0.3, speed=0.25, settle_s=2.0),
    "kinematic_full_30_settled": dict(controller="kinematic", inertia_error=0.3, speed=1.0, settle_s=2.0),
    # the fast scenario
    "fast_dynamic_exact": dict(controller="dynamic", inertia_error=0.0, trajectory=_FAST),
    "fast_dynamic_30": dict(controller="dynamic", inertia_error=0.3, trajectory=_FAST),
    "fast_kinematic_30": dict(controller="kinematic", inertia_error=0.3, trajectory=_FAST),
    "fast_kinematic_exact_gravity": dict(
        controller="kinematic", inertia_error=0.3, trajectory=_FAST, kinematic_model_error=False
    ),
    # beyond the report: more arms, other arms (standard layouts, same scenario)
    "dynamic_30_four_pumas": dict(controller="dynamic", inertia_error=0.3, speed=1.0, n_arms=4),
    "dynamic_30_two_ur5": dict(controller="dynamic", inertia_error=0.3, speed=1.0, arm="ur5"),
}

#: Internal wrenches the PUMA's joints cannot deliver on the paper scenario, in the object's
#: axes (the grasp line is the object's z axis): a twist of 30 N m about it (joint 6 is
#: rated 21.3 N m) and a squeeze of 80 N along it.
_WITH_INTERNAL = {
    "paper+twist30": [0.0, 0.0, 0.0, 0.0, 0.0, 30.0],
    "paper+squeeze80": [0.0, 0.0, 80.0, 0.0, 0.0, 0.0],
}


def _paper_with_internal(key: str) -> dict:
    """The paper scenario's file content with the desired internal wrench ``key``."""
    from ..model.trajectory import paper_scenario_path

    data = json.loads(paper_scenario_path().read_text())
    data["internal_wrench"] = list(_WITH_INTERNAL[key])
    data["internal_wrench_frame"] = "object"
    return data


def _limited(trajectory: str, dist: str) -> dict:
    return dict(
        controller="dynamic",
        inertia_error=0.3,
        trajectory=trajectory,
        load_distribution=dist,
        torque_limits="saturate",
    )


#: Force control with a limit active: unrealisable internal wrenches under each
#: distribution, and the fast scenario, with the PUMA's effort limits applied.
LIMITED_RUNS: dict[str, dict[str, Any]] = {
    **{
        f"dynamic_30_{what}_{dist.replace('-', '_')}_saturate": _limited(f"paper+{what}", dist)
        for what in ("twist30", "squeeze80")
        for dist in ("equal", "min-norm", "qp")
    },
    "fast_dynamic_30_saturate": dict(
        controller="dynamic", inertia_error=0.3, trajectory=_FAST, torque_limits="saturate"
    ),
    "fast_kinematic_30_saturate": dict(
        controller="kinematic", inertia_error=0.3, trajectory=_FAST, torque_limits="saturate"
    ),
}

#: Beyond the report: a real robot (limits, faults), load distributions, redundant arms.
BEYOND_RUNS: dict[str, dict[str, Any]] = {
    # a real robot: the PUMA's effort limits applied, sensor faults and delay
    "dynamic_30_saturate": dict(controller="dynamic", inertia_error=0.3, torque_limits="saturate"),
    "kinematic_quarter_30_saturate": dict(
        controller="kinematic", inertia_error=0.3, speed=0.25, torque_limits="saturate"
    ),
    "dynamic_30_faults": dict(
        controller="dynamic", inertia_error=0.3, ft_noise_N=1.0, ft_bias_N=5.0, ft_dropout=0.2, delay_steps=1
    ),
    # load distributions (report limits, i.e. measured, not applied)
    "dynamic_30_equal": dict(controller="dynamic", inertia_error=0.3, load_distribution="equal"),
    "dynamic_30_min_norm": dict(controller="dynamic", inertia_error=0.3, load_distribution="min-norm"),
    "dynamic_30_non_squeezing": dict(
        controller="dynamic", inertia_error=0.3, load_distribution="non-squeezing"
    ),
    "dynamic_30_qp": dict(controller="dynamic", inertia_error=0.3, load_distribution="qp"),
    # ... and under the real limits
    "dynamic_30_qp_saturate": dict(
        controller="dynamic", inertia_error=0.3, load_distribution="qp", torque_limits="saturate"
    ),
    "kinematic_quarter_30_qp_saturate": dict(
        controller="kinematic",
        inertia_error=0.3,
        speed=0.25,
        load_distribution="qp",
        torque_limits="saturate",
    ),
    "fast_dynamic_30_min_norm": dict(
        controller="dynamic", inertia_error=0.3, trajectory=_FAST, load_distribution="min-norm"
    ),
    "kinematic_quarter_30_current_gains": dict(
        controller="kinematic", inertia_error=0.3, speed=0.25, kinematic_gains="current"
    ),
    # redundant arms (7-DOF), sized objects (3 kg)
    "dynamic_30_two_pandas": dict(
        controller="dynamic", inertia_error=0.3, arm="panda", load_distribution="non-squeezing"
    ),
    "kinematic_quarter_30_two_pandas": dict(
        controller="kinematic",
        inertia_error=0.3,
        speed=0.25,
        arm="panda",
        load_distribution="non-squeezing",
    ),
    "dynamic_30_two_xarm7": dict(
        controller="dynamic", inertia_error=0.3, arm="xarm7", load_distribution="non-squeezing"
    ),
}
BEYOND_RUNS.update(LIMITED_RUNS)

_CONTACT = "contact"  # placeholder for the contact task's path (resolved in the worker)


def _grasp_run(controller: str, grasp: str, **extra) -> dict:
    cfg: dict[str, Any] = dict(controller=controller, inertia_error=0.3, grasp=grasp, **extra)
    return cfg


#: Beyond rigid grasps: the three controller families on rigid and compliant grasps (the
#: default pads of :mod:`mobicoop.sim.compliance`), the paper and fast scenarios at full speed,
#: and the contact task (press 20 N on a wall while lifting 10 cm, settled 1 s in contact);
#: the rigid dynamic and kinematic cells are the runs above (``dynamic_30``,
#: ``kinematic_full_30``, ``fast_dynamic_30``, ``fast_kinematic_30``).
GRASP_RUNS: dict[str, dict[str, Any]] = {
    "impedance_30": _grasp_run("impedance", "rigid"),
    "dynamic_30_compliant": _grasp_run("dynamic", "compliant"),
    "kinematic_full_30_compliant": _grasp_run("kinematic", "compliant"),
    "impedance_30_compliant": _grasp_run("impedance", "compliant"),
    "fast_impedance_30": _grasp_run("impedance", "rigid", trajectory=_FAST),
    "fast_dynamic_30_compliant": _grasp_run("dynamic", "compliant", trajectory=_FAST),
    "fast_kinematic_30_compliant": _grasp_run("kinematic", "compliant", trajectory=_FAST),
    "fast_impedance_30_compliant": _grasp_run("impedance", "compliant", trajectory=_FAST),
    "dynamic_30_compliant_stiff10": _grasp_run("dynamic", "compliant", grasp_stiffness="x10"),
    **{
        f"contact_{c}_{g}": _grasp_run(c, g, trajectory=_CONTACT, settle_s=1.0)
        for c in ("impedance", "dynamic")
        for g in ("rigid", "compliant")
    },
}
BEYOND_RUNS.update(GRASP_RUNS)


def _seed_independent(cfg: dict) -> bool:
    """Only the inertia-error signs and the sensor noise use the seed."""
    return (
        float(cfg.get("inertia_error", 0.0)) == 0.0
        and not cfg.get("ft_noise_N")
        and not (cfg.get("ft_dropout"))
    )


def _named_run(name: str, seed: int, duration, keep: bool = False):
    """(name, seed, metrics, result or None): one seed of one named run at 1 kHz."""
    from ..scenario import ScenarioConfig

    cfg = dict(RUNS.get(name) or BEYOND_RUNS[name])
    if cfg.get("trajectory") == _FAST:
        cfg["trajectory"] = str(fast_scenario_path())
    elif cfg.get("trajectory") == _CONTACT:
        from .grasp_study import contact_task_path

        cfg["trajectory"] = contact_task_path()
        duration = None  # the whole task (5 s) in the fast plan too: it is short
    elif cfg.get("trajectory") in _WITH_INTERNAL:
        cfg["trajectory"] = _paper_with_internal(cfg["trajectory"])
    if cfg.get("grasp_stiffness") == "x10":
        from ..sim.compliance import DEFAULT_STIFFNESS

        cfg["grasp_stiffness"] = tuple(10.0 * k for k in DEFAULT_STIFFNESS)
    cfg.setdefault("rate_hz", 1000.0)
    res = _quiet_run(ScenarioConfig(duration_s=duration, seed=int(seed), **cfg))
    _tick()
    return name, int(seed), _metrics(res), (res if keep else None)


def _safe_named_run(name, seed, duration, keep=False):
    """:func:`_named_run`, with a run that the current code refuses reported as skipped."""
    try:
        return _named_run(name, seed, duration, keep)
    except MobicoopError as exc:
        return name, int(seed), {"skipped": f"{type(exc).__name__}: {exc}"}, None


def aggregate_seeds(per_seed: dict[int, dict]) -> dict:
    """``by_seed`` of one run: per metric min / median / max over the seeds (numbers),
    all / majority / any for booleans (min / median / max), the verdicts per seed and
    the worst of them; None values are left out (a metric that is None for every seed
    gives None)."""
    seeds = sorted(per_seed)
    keys = dict.fromkeys(k for s in seeds for k in per_seed[s])
    out: dict = {}
    from ..record.verdict import STABILITIES, VERDICT_RANK

    for k in keys:
        vals = [per_seed[s].get(k) for s in seeds]
        if k == "verdict":  # worst first: unstable, growing, oscillatory, out-of-tolerance, ...
            vs = [v for v in vals if v is not None]
            out[k] = {
                "per_seed": vals,
                "worst": min(vs, key=lambda v: VERDICT_RANK.get(v, -1)) if vs else None,
            }
            continue
        if k == "stability":
            vs = [v for v in vals if v is not None]
            rank = {s: i for i, s in enumerate(STABILITIES)}
            out[k] = {
                "per_seed": vals,
                "worst": max(vs, key=lambda v: rank.get(v, len(rank))) if vs else None,
            }
            continue
        nums = [v for v in vals if v is not None]
        if not nums or isinstance(nums[0], str | dict | list):
            continue
        if isinstance(nums[0], bool):
            out[k] = {"min": all(nums), "median": sum(nums) * 2 > len(nums), "max": any(nums)}
        elif all(isinstance(v, int | float) and math.isfinite(v) for v in nums):
            out[k] = {"min": min(nums), "median": statistics.median(nums), "max": max(nums)}
    return out


def _predicted(controller: str, seed: int, plan: PaperPlan) -> dict:
    from .analysis import predicted_min_rate

    speed = 1.0 if controller == "dynamic" else 0.25
    r = predicted_min_rate(  # the limit runs' own controller: equal split, default gains
        controller,
        inertia_error=0.3,
        seed=int(seed),
        speed=speed,
        n_poses=plan.analysis_poses,
        refine=plan.analysis_refine,
        rate_range=plan.rate_range,
        load_distribution="equal",
        gains=None,
        kinematic_gains="fixed",
    )
    _tick()
    return {
        "controller": controller,
        "seed": int(seed),
        "min_rate_hz": r["min_rate_hz"],
        "worst_t_s": r["worst_t_s"],
        "criterion": r["criterion"],
        "rho_min_rate_hz": r["rho_min_rate_hz"],
        "rho_worst_t_s": r["rho_worst_t_s"],
        "rho_criterion": r["rho_criterion"],
        "zeta_min_at_min_rate": r["zeta_min_at_min_rate"],
        "load_distribution": r["load_distribution"],
        "gains": r["gains"],
        "poses": [
            {"t_s": p["t_s"], "min_rate_hz": p["min_rate_hz"], "rho_min_rate_hz": p["rho_min_rate_hz"]}
            for p in r["poses"]
        ],
    }


def _bar(total):
    """The paper's progress bar: it counts runs (every bisection step is one) and shows
    the ETA; on a terminal, or with ``MOBICOOP_PROGRESS=1``."""
    from tqdm import tqdm

    return tqdm(
        total=total,
        desc="mobicoop paper",
        unit="run",
        file=sys.stderr,
        disable=not sys.stderr.isatty() and os.environ.get("MOBICOOP_PROGRESS") != "1",
    )


# Progress from the pool's workers: each finished run puts 1 on this queue (made before
# the pool forks, so the workers share it); a thread of the main process moves the bar.
_TICKS: Any = None
_TICKED = [0]


def _tick(n: int = 1) -> None:
    _TICKED[0] += n
    if _TICKS is not None:
        try:
            _TICKS.put(n)
        except Exception:  # noqa: BLE001 - progress must never stop a run
            pass


def _bisection_runs(lo: float, hi: float, resolution: float) -> int:
    """Most runs of one :func:`bisect_limit` (both ends, then at most one new midpoint
    per halving for each of the two criteria)."""
    halvings = max(0, math.ceil(math.log2(max(abs(hi - lo) / resolution, 1.0))))
    return 2 + 2 * halvings


def _cache_key(fn_name: str, args: tuple) -> str:
    """sha256 of a pool task: the function, its arguments and the code with its data
    files (the paper's trajectories ship in the package), so a cached answer is one the
    current code gives for the same inputs."""
    import hashlib

    from ..record.results import strict_json
    from .sweep import code_digest

    text = json.dumps(
        strict_json([fn_name, [a.__dict__ if isinstance(a, PaperPlan) else a for a in args], code_digest()]),
        sort_keys=True,
    )
    return hashlib.sha256(text.encode()).hexdigest()


def _cached(cache: Path | None, fn, *args):
    """``fn(*args)`` (a pool task returning JSON values), read from ``cache`` when a
    previous, interrupted run finished it; written there atomically when computed."""
    if cache is None:
        return fn(*args)
    from .._reading import read_regular

    path = cache / f"{fn.__name__}-{_cache_key(fn.__name__, args)}.json"
    try:
        rec = json.loads(read_regular(path, "paper cache file", MobicoopError, 64_000_000))
        if isinstance(rec, dict) and "value" in rec and isinstance(rec.get("runs"), int):
            _tick(rec["runs"])
            return rec["value"]
    except (MobicoopError, ValueError, RecursionError):
        pass  # missing or damaged: compute it
    before = _TICKED[0]
    value = fn(*args)
    rec = {"value": value, "runs": _TICKED[0] - before}
    write_atomic(path, lambda f: json.dump(rec, f))
    return json.loads(json.dumps(rec))["value"]  # the same values as a cache hit gives


def run_paper(out: str | os.PathLike, fast: bool = False, plan: PaperPlan | None = None) -> dict:
    """Run everything and write the files into ``out``; returns the summary dict.

    Nothing half-done: the files are written into a staging folder ``out/.staging-<pid>``
    and moved into ``out`` only when everything is written (``out/.incomplete`` marks
    the few milliseconds of the move). A killed or failed run leaves the previous
    results untouched; its staging folder is removed by the next run. The runs finished
    before an interrupt (Ctrl-C, SIGTERM) or a failure are kept in ``out/.paper-cache``
    (each under the sha256 of its function, arguments and the code, see
    :func:`_cache_key`; the stability map is a resumable sweep there): rerunning the same
    command resumes, and a successful run removes the cache. Two runs into one
    folder at a time are refused (an ``flock`` on ``out/.paper.lock``, released by the
    kernel when the process dies). The process pool's workers die with this process.
    """
    if plan is not None and not isinstance(plan, PaperPlan):
        raise ConfigurationError(f"plan must be a PaperPlan, got {type(plan).__name__}")
    final = check_folder(out, "--out")
    if final.exists() and not final.is_dir():
        raise ConfigurationError(f"--out {str(final)!r} exists and is not a folder")
    final.mkdir(parents=True, exist_ok=True)
    lock = lock_folder(
        final,
        ".paper.lock",
        f"another `mobicoop paper` is writing into {str(final)!r}; wait for it or use another --out",
    )
    try:
        _remove_stale_staging(final)
        stage = final / f".staging-{os.getpid()}"
        shutil.rmtree(stage, ignore_errors=True)
        stage.mkdir()
        cache = final / CACHE_DIR
        cache.mkdir(exist_ok=True)
        try:
            summary = _run_paper_into(stage, fast, plan, cache)
            _publish(stage, final)
            shutil.rmtree(cache, ignore_errors=True)  # done: the next run starts afresh
        finally:
            shutil.rmtree(stage, ignore_errors=True)
    finally:
        os.close(lock)
    print(f"wrote the report's reproduction into {final}/ (report.md, summary.json, figures)")
    return summary


def _remove_stale_staging(folder: Path) -> None:
    """Remove the staging folders of runs that were killed (the folder lock is held)."""
    for p in folder.glob(".staging-*"):
        if p.is_dir():
            shutil.rmtree(p, ignore_errors=True)
    for p in folder.glob(".old-*"):
        if p.is_dir():
            shutil.rmtree(p, ignore_errors=True)
        else:
            p.unlink(missing_ok=True)
    remove_stale_temps(folder)


def _publish(stage: Path, final: Path) -> None:
    """Move every file of ``stage`` into ``final`` (folders replaced whole)."""
    marker = final / ".incomplete"
    marker.write_text("a mobicoop paper run is moving its results into this folder\n")
    old = []
    for item in sorted(stage.iterdir()):
        dest = final / item.name
        if item.is_dir() and dest.exists():
            aside = final / f".old-{os.getpid()}-{item.name}"
            os.replace(dest, aside)
            old.append(aside)
        os.replace(item, dest)
    marker.unlink()
    for p in old:
        shutil.rmtree(p, ignore_errors=True)


def _drain(queue, bar) -> None:
    """Move ``bar`` by the workers' ticks until the sentinel None arrives."""
    while True:
        try:
            n = queue.get()
        except (EOFError, OSError, ValueError):
            return
        if n is None:
            return
        bar.update(n)


def _run_paper_into(out: Path, fast: bool, plan: PaperPlan | None, cache: Path | None = None) -> dict:
    """The body of :func:`run_paper`: writes every file into the folder ``out``, the
    finished runs into ``cache`` (None: no cache)."""
    import multiprocessing
    import threading

    global _TICKS
    from .._compile_notice import announce_first_compile

    announce_first_compile()  # once here: the pool's workers inherit that it was said
    from .sweep import make_grid

    plan = plan or (PaperPlan.fast() if fast else PaperPlan())
    t0 = time.perf_counter()
    names = list(RUNS) + list(BEYOND_RUNS)
    skipped: dict[str, str] = {}
    seeds = [int(x) for x in plan.seeds]
    figure_runs = (
        "dynamic_30",
        "kinematic_quarter_30",
        *(f"contact_{c}_compliant" for c in ("impedance", "dynamic")),
    )
    limit_kinds = [*REPORT_CLAIMS, *EXTRA_LIMITS]
    cases = make_grid(["dynamic"], plan.map_rates, plan.map_errors, [0], [1.0], plan.duration_s) + make_grid(
        ["kinematic"], plan.map_rates, plan.map_errors, [0], [0.25], plan.duration_s
    )
    named = [
        (n, s)
        for n in names
        for s in (seeds[:1] if _seed_independent(RUNS.get(n) or BEYOND_RUNS[n]) else seeds)
    ]

    def bisection_estimate(kind):
        if kind == "dynamic_max_inertia_error":
            return _bisection_runs(*plan.error_range, plan.error_resolution)
        return _bisection_runs(*plan.rate_range, plan.rate_resolution)

    estimates = {(k, s): bisection_estimate(k) for k in limit_kinds for s in seeds}
    # runs + bisection steps + analyses + the sweep's cases + 3 figure/report steps
    total = len(named) + sum(estimates.values()) + 2 * len(seeds) + len(cases) + 3
    bar = _bar(total)
    ctx = multiprocessing.get_context("fork") if sys.platform.startswith("linux") else multiprocessing
    _TICKS = ctx.SimpleQueue() if bar.disable is False else None
    drainer = None
    if _TICKS is not None:
        drainer = threading.Thread(target=_drain, args=(_TICKS, bar), name="mobicoop-paper-bar", daemon=True)
        drainer.start()
    try:
        return _paper_body(
            out, fast, plan, cache, bar, t0, names, skipped, seeds, figure_runs, limit_kinds, cases, estimates
        )
    finally:
        if _TICKS is not None:
            _TICKS.put(None)
            if drainer is not None:
                drainer.join(5.0)
            _TICKS = None
        bar.close()


def _paper_body(  # the pool's part of _run_paper_into (its names passed through)
    out, fast, plan, cache, bar, t0, names, skipped, seeds, figure_runs, limit_kinds, cases, estimates
):
    from ..scenario import default_system, make_trajectory
    from ..show.plotting import plot_errors, plot_stability_map, plot_trajectories
    from .sweep import run_sweep

    system = default_system()
    traj = make_trajectory(system)
    plot_trajectories(traj, out / "fig3_trajectories.png")
    bar.update(1)
    with ProcessPoolExecutor(max_workers=plan.workers) as pool:
        limit_futs = {
            (k, s): pool.submit(_cached, cache, bisect_limit, k, plan, s) for k in limit_kinds for s in seeds
        }
        pred_futs = {
            (c, s): pool.submit(_cached, cache, _predicted, c, s, plan)
            for c in ("dynamic", "kinematic")
            for s in seeds
        }
        run_futs = []
        for n in names:
            cfg = RUNS.get(n) or BEYOND_RUNS[n]
            for s in seeds[:1] if _seed_independent(cfg) else seeds:
                if n in figure_runs and s == seeds[0]:  # its whole log is needed: not cached
                    run_futs.append(pool.submit(_safe_named_run, n, s, plan.duration_s, True))
                else:
                    args = (n, s, plan.duration_s, False)
                    run_futs.append(pool.submit(_cached, cache, _safe_named_run, *args))
        per_run: dict[str, dict[int, dict]] = {}
        results = {}
        for f in run_futs:
            n, s, m, res = f.result()
            per_run.setdefault(n, {})[int(s)] = m
            if res is not None:
                results[n] = res
        plot_errors(
            results["dynamic_30"],
            out / "fig4_dynamic_errors.png",
            "Dynamic hybrid controller, ±30 % inertia errors, 1 kHz (cf. report Fig. 4)",
        )
        _plot_contact(results, out / "fig_contact_task.png")
        plot_errors(
            results["kinematic_quarter_30"],
            out / "fig5_kinematic_errors.png",
            "Kinematic hybrid controller, quarter speed, ±30 % errors, 1 kHz (cf. report Fig. 5)",
        )
        with warnings.catch_warnings():  # the report states the torque use of its runs
            warnings.simplefilter("ignore", MobicoopWarning)
            if cache is not None:  # a resumable sweep in the cache, copied into the output
                rows = run_sweep(cases, cache / "stability_sweep", workers=plan.workers, progress=bar)
                shutil.copytree(
                    cache / "stability_sweep",
                    out / "stability_sweep",
                    ignore=shutil.ignore_patterns(".*"),
                )
            else:
                rows = run_sweep(cases, out / "stability_sweep", workers=plan.workers, progress=bar)
        plot_stability_map(
            rows,
            out / "stability_map.png",
            "Stability map: dynamic (full speed) and kinematic (quarter speed)",
        )
        bar.update(1)
        limits_per_seed: dict[str, list] = {}
        for k in limit_kinds:
            limits_per_seed[k] = []
            for s in seeds:
                lim = limit_futs[k, s].result()
                points = {p["value"] for c in ("ok", "bounded") for p in lim[c]["evaluated"]}
                bar.total -= estimates[k, s] - len(points)  # the bisection took fewer runs
                bar.refresh()
                limits_per_seed[k].append(lim)
        predicted_per_seed = {c: [pred_futs[c, s].result() for s in seeds] for c in ("dynamic", "kinematic")}
        confirm_futs = {}
        for k in RATE_LIMITS:
            if k in limits_per_seed:
                dec = _combine_limits(k, limits_per_seed[k], "ok")
                confirm_futs[k] = pool.submit(
                    _cached, cache, confirm_limit, k, dec["value"], dec["seed"], plan
                )
        confirmed = {k: f.result() for k, f in confirm_futs.items()}
    from ..show.visualization import export_html

    export_html(results["dynamic_30"], out / "animation.html", system=system)
    summary = {
        "runs": _runs_summary(per_run, seeds, skipped),
        "runs_skipped": skipped,
        "limits": _limits_summary(limits_per_seed, "ok", predicted_per_seed, confirmed),
        "limits_bounded": _limits_summary(limits_per_seed, "bounded", None),
        "fast": bool(fast),
        "plan": {k: getattr(plan, k) for k in plan.__dataclass_fields__},
        "wall_time_s": time.perf_counter() - t0,
    }
    write_json_atomic(out / "summary.json", summary)
    write_atomic(out / "report.md", lambda f: f.write(_report_md(summary)))
    bar.update(1)
    return summary


def _runs_summary(per_run: dict[str, dict[int, dict]], seeds: list[int], skipped: dict[str, str]) -> dict:
    """``runs[name]``: seed 0's metrics, ``seeds``, ``by_seed``; a run that the current
    code refused goes to ``skipped`` (name -> reason) instead."""
    out = {}
    for n, by in per_run.items():
        first = by[min(by)]
        refused = [m["skipped"] for m in by.values() if "skipped" in m]
        if refused:
            skipped[n] = refused[0]
            continue
        m = dict(first)
        cfg = RUNS.get(n) or BEYOND_RUNS[n]
        m["settle_s"] = m.get("settle_s", cfg.get("settle_s", 0.2))
        if len(by) == 1 and len(seeds) > 1:  # seed-independent: one run stands for all
            m["seed_independent"] = True
            by = {s: first for s in seeds}
        m["seeds"] = sorted(by)
        m["by_seed"] = aggregate_seeds(by)
        out[n] = m
    return out


def _limits_summary(per_seed: dict[str, list[dict]], criterion: str, predicted, confirmed=None) -> dict:
    """``limits``: per limit the worst seed's value (for a rate limit with a long hold,
    the confirmed rate: ``confirmed[key]``, the bisection's in ``search``); ``predicted``
    with the damped limit (``*_min_rate_hz``) and the spectral-radius boundary
    (``*_rho_min_rate_hz``) apart; the settle the runs used."""
    detail = {k: _combine_limits(k, v, criterion) for k, v in per_seed.items()}
    lim = {k: v["value"] for k, v in detail.items()}
    lim["search"] = detail
    if confirmed:
        lim["confirmed"] = confirmed
        for k, c in confirmed.items():
            if c.get("value") is not None:
                lim[k] = c["value"]
    lim["settle"] = (
        "the default of mobicoop.scenario.default_settle_s: max(50 control periods, 0.2 s) "
        "before t = 0 (0.2 s at 1 kHz)"
    )
    if predicted is not None:
        pred = {}
        for c, rs in predicted.items():
            for name in ("min_rate_hz", "rho_min_rate_hz"):
                vals = [r.get(name) for r in rs]
                pred[f"{c}_{name}"] = None if any(v is None for v in vals) else max(vals)
        pred["detail"] = predicted
        lim["predicted"] = pred
    return lim


NA = "n/a"


def _fmt(x, unit=""):
    if x is None:
        return "none in range"
    return f"{x:g}{unit}"


def _num(x, scale=1.0, digits=3):
    if x is None or isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
        return NA
    return f"{scale * x:.{digits}g}"


def _range(run: dict | None, key: str, scale: float = 1.0, digits: int = 3) -> str:
    """'median (min-max)' over the seeds, the single value when they agree, n/a if absent."""
    if not run or "skipped" in run:
        return NA
    b = (run.get("by_seed") or {}).get(key)
    if not b:
        return _num(run.get(key), scale, digits)
    if isinstance(b.get("min"), bool):
        return "yes" if b["min"] else ("no" if not b["max"] else "some seeds")
    lo, med, hi = (_num(b[k], scale, digits) for k in ("min", "median", "max"))
    return med if lo == hi else f"{med} ({lo}–{hi})"


def _verdicts(run: dict | None) -> str:
    if not run:
        return NA
    if "skipped" in run:
        return "skipped"
    vs = ((run.get("by_seed") or {}).get("verdict") or {}).get("per_seed")
    if not vs:
        return str(run.get("verdict", NA))
    if run.get("seed_independent"):
        return f"{vs[0]} (seed-independent)"
    counts = {v: vs.count(v) for v in dict.fromkeys(vs)}
    return ", ".join(f"{v} ×{c}" for v, c in counts.items())


def _stat(run, key, which="max"):
    """One statistic over the seeds (or the value) of a metric, None if absent."""
    if not run or "skipped" in run:
        return None
    b = (run.get("by_seed") or {}).get(key)
    v = b.get(which) if b else run.get(key)
    return v if isinstance(v, int | float) and not isinstance(v, bool) else None


def _ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


_COLS = (
    ("object pos. max [mm]", "object_position_error_max_m", 1e3),
    ("object orient. max [mrad]", "object_orientation_error_max_rad", 1e3),
    ("platform pos. max [mm]", "platform_position_error_max_m", 1e3),
    ("internal force max [N]", "internal_force_error_max_N", 1.0),
    ("internal moment max [N m]", "internal_moment_error_max_Nm", 1.0),
    ("torque use max [-]", "torque_usage_max", 1.0),
    ("torque feasible", "torque_feasible", 1.0),
)


def _limits_text(runs: dict) -> str:
    """Which of the report's results survive the PUMA's real effort limits, in words,
    from the runs (the torque use of the report's own runs, and what applying the limits
    does)."""

    def usage(n):
        return _stat(runs.get(n), "torque_usage_max", "max")

    def verdicts(n):
        return _verdicts(runs.get(n))

    parts = []
    for label, base in (
        ("dynamic (Fig. 4)", "dynamic_30"),
        ("kinematic ¼ speed (Fig. 5)", "kinematic_quarter_30"),
    ):
        u = usage(base)
        if u is None:
            continue
        feas = "within" if u <= 1.0 else "beyond"
        parts.append(
            f"The report's {label} run needs up to {_num(u, 1, 3)}× an effort limit "
            f"({feas} the ratings, worst seed) with the report's equal split. With the "
            f"limits applied (saturate) it is {verdicts(base + '_saturate')} "
            "(internal force error up to "
            f"{_range(runs.get(base + '_saturate'), 'internal_force_error_max_N')} N); "
            f"with the torque-aware QP under the same limits it is "
            f"{verdicts(base + '_qp_saturate')} with torque use "
            f"{_range(runs.get(base + '_qp_saturate'), 'torque_usage_max')} and object error "
            f"{_range(runs.get(base + '_qp_saturate'), 'object_position_error_max_m', 1e3)} mm."
        )
    parts.append(
        "So the report's tracking results survive the real limits only with a distribution "
        "that does not bend the object (the equal split's bending moments load joint 5 "
        "beyond its 20.1 N m rating at rest); its stability claims above are for the "
        "unlimited actuators the report assumed."
    )
    return " ".join(parts)


def _plot_contact(results: dict, path: Path) -> None:
    """fig_contact_task.png: the contact task's normal force, seed 0, compliant grasps."""
    from .grasp_study import plot_contact_task

    runs = {
        f"{c} controller, compliant grasps, seed 0": results[f"contact_{c}_compliant"]
        for c in ("impedance", "dynamic")
        if f"contact_{c}_compliant" in results
    }
    if runs:
        fig = plot_contact_task(runs)
        write_atomic(path, lambda f: fig.savefig(f, format="png", dpi=120), binary=True)


_GRASP_COLS = (
    ("object pos. max [mm]", "object_position_error_max_m", 1e3),
    ("internal force max [N]", "internal_force_error_max_N", 1.0),
    ("internal moment max [N m]", "internal_moment_error_max_Nm", 1.0),
    ("grasp slip margin min [-]", "grasp_slip_margin_min", 1.0),
    ("torque use max [-]", "torque_usage_max", 1.0),
    ("contact force error max [N]", "contact_force_error_max_N", 1.0),
)


def _grasp_section(runs: dict) -> list[str]:
    """report.md's comparison of the three controllers on rigid and compliant grasps."""
    from ..sim.compliance import DEFAULT_STIFFNESS

    def seeds_of(m):  # the seed whose metrics the run's top level holds
        return (m.get("seeds") or [0])[0]

    lines = [
        "## Rigid and compliant grasps, three controllers",
        "",
        "±30 % inertia errors, 1 kHz, the default settle. Rigid grasps are the report's "
        "loops; compliant grasps are 6-D spring-dampers between gripper and object "
        f"(`--grasp compliant`, stiffness {', '.join(f'{k:.3g}' for k in DEFAULT_STIFFNESS)} "
        "N/m and N m/rad per grasp-frame axis, derived for two 60 mm rubber pads in "
        "`mobicoop.sim.compliance`). The impedance controller (`--controller impedance`) servoes "
        "each gripper on its own encoders with an internal impedance and tracks a contact "
        "force with an object-level impedance. The slip margin is 1 unloaded, 0 at the pads' "
        "friction-cone, centre-of-pressure or torsion limit (friction 0.8, grip 800 N). The "
        "contact task presses the object on a wall with 20 N while lifting it 10 cm in 4 s "
        "(settled 1 s in contact; `mobicoop/data/contact_scenario.json`, figure "
        "`fig_contact_task.png`).",
        "",
        "| run | verdict (per seed) | " + " | ".join(c[0] for c in _GRASP_COLS) + " |",
        "|---|---|" + "---|" * len(_GRASP_COLS),
    ]
    rows = [
        ("paper, dynamic, rigid", "dynamic_30"),
        ("paper, dynamic, compliant", "dynamic_30_compliant"),
        ("paper, dynamic, compliant ×10 stiffness", "dynamic_30_compliant_stiff10"),
        ("paper, kinematic (full speed), rigid", "kinematic_full_30"),
        ("paper, kinematic (full speed), compliant", "kinematic_full_30_compliant"),
        ("paper, impedance, rigid", "impedance_30"),
        ("paper, impedance, compliant", "impedance_30_compliant"),
        ("fast, dynamic, rigid", "fast_dynamic_30"),
        ("fast, dynamic, compliant", "fast_dynamic_30_compliant"),
        ("fast, kinematic, rigid", "fast_kinematic_30"),
        ("fast, kinematic, compliant", "fast_kinematic_30_compliant"),
        ("fast, impedance, rigid", "fast_impedance_30"),
        ("fast, impedance, compliant", "fast_impedance_30_compliant"),
        ("contact task, impedance, rigid", "contact_impedance_rigid"),
        ("contact task, impedance, compliant", "contact_impedance_compliant"),
        ("contact task, dynamic, rigid", "contact_dynamic_rigid"),
        ("contact task, dynamic, compliant", "contact_dynamic_compliant"),
    ]
    for label, n in rows:
        m = runs.get(n)
        if not m or "skipped" in m:
            continue
        cells = [_range(m, key, sc) for _, key, sc in _GRASP_COLS]
        lines.append(f"| {label} | {_verdicts(m)} | " + " | ".join(cells) + " |")
    words = []
    d, i = runs.get("dynamic_30_compliant"), runs.get("impedance_30_compliant")
    if d and "skipped" not in d:
        words.append(
            f"The report's dynamic controller on the default compliant grasps is {_verdicts(d)}"
            + (f" (seed {seeds_of(d)}: {d.get('verdict_reason')})" if d.get("verdict_reason") else "")
            + "; with ten times the stiffness it is "
            f"{_verdicts(runs.get('dynamic_30_compliant_stiff10'))}."
        )
    if i and "skipped" not in i:
        words.append(
            f"The impedance controller on compliant grasps is {_verdicts(i)} with object error "
            f"{_range(i, 'object_position_error_max_m', 1e3)} mm."
        )
    c = runs.get("contact_impedance_compliant")
    if c and "skipped" not in c:
        words.append(
            "In the contact task it holds the 20 N with a contact-force error of "
            f"{_range(c, 'contact_force_error_max_N')} N; the dynamic controller, which has no "
            "force loop toward the environment, misses it by "
            f"{_range(runs.get('contact_dynamic_rigid'), 'contact_force_error_max_N')} N on rigid "
            f"grasps and is {_verdicts(runs.get('contact_dynamic_compliant'))} on compliant ones."
        )
    if words:
        lines += ["", " ".join(words)]
    return lines


def _limited_section(runs: dict) -> list[str]:
    """report.md's rows with a limit active (the PUMA's effort limits applied), in words
    and as a table: what the back-calculation anti-windup and the QP's fallback do."""
    lines = [
        "## Force control with a limit active",
        "",
        "The PUMA's effort limits applied (`--torque-limits saturate`), dynamic controller, "
        "±30 %, 1 kHz: the paper scenario with an internal wrench the joints cannot "
        "deliver (a 30 N m twist about the grasp line, which joint 6, rated 21.3 N m, "
        "carries; an 80 N squeeze), under each distribution, the fast scenario, and the "
        "report's runs with its equal split (which asks joint 5 for 1.2 of its rating at "
        "rest). The internal-wrench servo unwinds by back-calculation: its integral is "
        "driven back by the part of its command the limits block, computed from the "
        "controller's own command, limits and Jacobians (`mobicoop.controllers.force_servo`). "
        "Errors are against the desired internal wrench, so an unrealisable request shows "
        "as the part of it that was not delivered.",
        "",
        "| run | verdict (per seed) | saturated instants [-] | torque use max [-] | "
        "internal force error max [N] | internal moment error max [N m] | "
        "QP fallback cycles | object pos. max [mm] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    names = [
        *LIMITED_RUNS,
        "dynamic_30_saturate",
        "kinematic_quarter_30_saturate",
        "dynamic_30_qp_saturate",
        "kinematic_quarter_30_qp_saturate",
    ]
    for n in names:
        m = runs.get(n)
        if not m or "skipped" in m:
            continue
        lines.append(
            f"| {n} | {_verdicts(m)} | {_range(m, 'torque_saturated_fraction')} | "
            f"{_range(m, 'torque_usage_max')} | {_range(m, 'internal_force_error_max_N')} | "
            f"{_range(m, 'internal_moment_error_max_Nm')} | "
            f"{_range(m, 'allocation_fallback_cycles')} | "
            f"{_range(m, 'object_position_error_max_m', 1e3)} |"
        )
    words = []
    q = runs.get("dynamic_30_twist30_qp_saturate")
    e = runs.get("dynamic_30_twist30_equal_saturate")
    if q and "skipped" not in q and e and "skipped" not in e:
        words.append(
            "With the twist the QP keeps every command within the limits (torque use "
            f"{_range(q, 'torque_usage_max')}) and gives up the part of the twist joint 6 "
            f"cannot carry ({_range(q, 'internal_moment_error_max_Nm')} N m of the 30 N m); "
            "its internal force stays at "
            f"{_range(q, 'internal_force_error_max_N')} N. The equal split under the same "
            f"limits saturates ({_range(e, 'torque_saturated_fraction')} of the instants) "
            "and turns the blocked twist into an internal force error of "
            f"{_range(e, 'internal_force_error_max_N')} N."
        )
    d = runs.get("dynamic_30_saturate")
    if d and "skipped" not in d:
        words.append(
            "The report's equal split with the limits applied is "
            f"{_verdicts(d)}: joint 5 saturates at rest, so the bending moment the split "
            "asks for cannot be delivered and the servo holds the internal wrench where the "
            "wrist is at its limit (internal force error "
            f"{_range(d, 'internal_force_error_max_N')} N, moment "
            f"{_range(d, 'internal_moment_error_max_Nm')} N m)."
        )
    if words:
        lines += ["", " ".join(words)]
    return lines


def _run_table(runs: dict, names) -> list[str]:
    lines = [
        "| run | verdict (per seed) | settle [s] | " + " | ".join(c[0] for c in _COLS) + " |",
        "|---|---|---|" + "---|" * len(_COLS),
    ]
    for n in names:
        m = runs.get(n)
        if m is None:
            continue
        if "skipped" in m:
            lines.append(f"| {n} | skipped: {m['skipped']} |" + " |" * (len(_COLS) + 1))
            continue
        cells = [_range(m, key, sc) for _, key, sc in _COLS]
        lines.append(f"| {n} | {_verdicts(m)} | {_num(m.get('settle_s'))} | " + " | ".join(cells) + " |")
    return lines


def _gains_section(lim: dict, bounded: dict) -> list[str]:
    """ "Gains and the limits they give": the default gains (mobicoop.controllers.gains)
    beside the limits this run measured and predicted (docs/gains.md points here)."""
    from ..controllers.gains import DynamicGains

    g = DynamicGains()
    pred = lim.get("predicted", {})
    out = [
        "## Gains and the limits they give",
        "",
        f"Default gains (both controllers): ω_n = {g.object_omega:g} rad/s, ζ = {g.object_zeta:g} "
        f"(object and platform servos), K_i = {g.integral:g} s⁻¹ (internal wrench). Limits at "
        "±30 % (worst seed); the settle is the default at each rate.",
        "",
        "| controller | predicted ρ < 1 [Hz] | predicted damped [Hz] | simulated ok [Hz] "
        "| held (seed, s) | simulated bounded [Hz] |",
        "|---|---|---|---|---|---|",
    ]
    for key, label in (
        ("dynamic_min_rate_hz", "dynamic, full speed"),
        ("kinematic_min_rate_hz", "kinematic, ¼ speed, fixed gains"),
        ("kinematic_min_rate_hz_current_gains", "kinematic, ¼ speed, current gains"),
    ):
        c = key.split("_")[0] if key in pred else None
        conf = (lim.get("confirmed") or {}).get(key) or {}
        held = f"{conf.get('seed')}, {_num(conf.get('duration_s'))}" if conf else "—"
        out.append(
            f"| {label} | {_num(pred.get(f'{c}_rho_min_rate_hz'), 1, 4) if c else '—'} | "
            f"{_num(pred.get(key), 1, 4) if c else '—'} | {_num(lim.get(key), 1, 4)} | {held} | "
            f"{_num(bounded.get(key), 1, 4)} |"
        )
    return out


def _report_md(summary: dict) -> str:
    runs, lim = summary["runs"], summary["limits"]
    bounded = summary.get("limits_bounded", {})
    pred = lim.get("predicted", {})
    seeds = summary.get("plan", {}).get("seeds", [0])
    nseeds = len(seeds)
    g = runs.get
    lines = [
        "# Report 603 reproduced by mobicoop",
        "",
        (
            "*Fast mode (CI): 1 s runs, coarse searches, error seeds "
            f"{list(seeds)} only (the full plan uses 5), few frozen poses for the predicted "
            "limits; these numbers are not the paper's comparison.*"
            if summary["fast"]
            else f"Every run and every limit over {nseeds} error seeds {list(seeds)} (±e inertia "
            "errors with random signs per body and joint); ranges are median (min–max)."
        ),
        "",
        "Verdicts (`mobicoop.record.verdict`, two judgements and a summary): **ok** = stable and "
        "every error within its tolerance (5 cm, 0.2 rad, 100 N, 50 N m); "
        "**out-of-tolerance** = stable, but an error left its tolerance; **oscillatory** = "
        "an error vector rings in the upper control band above 2 % of its tolerance (2 N, "
        "1 N m, 1 mm, 4 mrad) for 50 control periods or more; **growing** = the envelope of "
        "an error vector or of the joint velocities grows (doubling time under half the "
        "fitted span); **unstable** = left the divergence bounds (0.5 m, 1 rad, 1000 N, "
        "500 N m, 1 mm grasp gap), also while settling; **untracked** = no desired values.",
        "",
        f"Settle: {lim.get('settle', 'the run default')}; the runs named `*_cold` start cold "
        "(settle 0) and `*_settled` after 2 s; the table's settle column is the settle each "
        "run used. Every limit's runs use the default settle at their own rate.",
        "",
        "![Fig. 3](fig3_trajectories.png)",
        "",
        "## Claims of the report against ours",
        "",
        f"| claim (report) | report's number | ours: verdict ok (worst of {nseeds} seeds; "
        "per-seed range) | bounded only (worst seed) | predicted: damped / ρ < 1 "
        "| decided by (verdict at the not-ok neighbour) | holds |",
        "|---|---|---|---|---|---|---|",
    ]
    for key, (text, op, val) in REPORT_CLAIMS.items():
        info = lim["search"][key]
        ours = lim[key]
        unit = " " + info["unit"] if info["unit"] != "-" else ""
        extra = (
            " (search range exhausted)"
            if info["exhausted"]
            else (f" (not ok at {info['unstable_neighbour']:g})")
        )
        conf = (lim.get("confirmed") or {}).get(key)
        if conf is not None:
            extra += f", held {_num(conf.get('duration_s'))} s (seed {conf['seed']}): " + (
                "ok" if conf.get("confirmed") else f"confirmed at {_fmt(conf.get('value'), unit)}"
            )
        b = info.get("by_seed", {})
        rng = f"; {_num(b.get('min'))}–{_num(b.get('max'))}" if b.get("min") is not None else ""
        bo = bounded.get(key)
        pc = key.split("_")[0]
        pcell = (
            f"{_num(pred.get(key), 1, 4)} / {_num(pred.get(f'{pc}_rho_min_rate_hz'), 1, 4)}{unit}"
            if key in pred
            else "—"
        )
        dec = info.get("decided_by") or {}
        dcell = f"{dec['verdict']} at {dec['value']:g}{unit}: {dec['reason']}" if dec else "—"
        holds = ours is not None and (ours >= val if op == ">=" else ours <= val)
        lines.append(
            f"| {text} | {op} {val:g}{unit} | {_fmt(ours, unit)}{extra}{rng} | {_fmt(bo, unit)} | "
            f"{pcell} | {dcell} | {'yes' if holds else 'no'} |"
        )
    d30, kq, kf = g("dynamic_30"), g("kinematic_quarter_30"), g("kinematic_full_30")
    kqs, kfs = g("kinematic_quarter_30_settled"), g("kinematic_full_30_settled")
    kqe = g("kinematic_quarter_exact_gravity")
    kd_hi, kd_lo = (_stat(d30, "object_position_error_max_m", w) for w in ("max", "min"))
    kk_hi, kk_lo = (_stat(kq, "object_position_error_max_m", w) for w in ("max", "min"))
    if None in (kd_hi, kd_lo, kk_hi, kk_lo):
        kin_worse = NA
    elif kk_lo > kd_hi:
        kin_worse = "yes (every seed)"
    elif kk_hi < kd_lo:
        kin_worse = "no (every seed)"
    else:
        kin_worse = "no (the seed ranges overlap)"
    f_q = _stat(kqs, "internal_force_error_max_N", "max")
    f_full = _stat(kfs, "internal_force_error_max_N", "median")
    f_quarter = _stat(kqs, "internal_force_error_max_N", "median")
    speed_ratio = _ratio(f_full, f_quarter)
    e_pos = _stat(kqe, "object_position_error_max_m", "median")
    d_pos = _stat(d30, "object_position_error_max_m", "median")

    fd_hi = _stat(g("fast_dynamic_30"), "object_position_error_max_m", "max")
    fk_lo = _stat(g("fast_kinematic_exact_gravity"), "object_position_error_max_m", "min")
    fast_better = NA if fd_hi is None or fk_lo is None else ("yes (every seed)" if fk_lo > fd_hi else "no")

    def yn(x):
        return NA if x is None else ("yes" if x else "no")

    lines += [
        f"| kinematic (¼ speed) has larger linear errors than dynamic (±30 %) | "
        f"{_range(kq, 'object_position_error_max_m', 1e3)} mm vs "
        f"{_range(d30, 'object_position_error_max_m', 1e3)} mm (object position max); "
        f"verdicts {_verdicts(kq)} / {_verdicts(d30)} | | | {kin_worse} |",
        f"| … but the cause is the gravity model: the kinematic controller with an exact "
        f"gravity model (¼ speed, ±30 % elsewhere) | "
        f"{_range(kqe, 'object_position_error_max_m', 1e3)} mm; verdicts {_verdicts(kqe)} | | | "
        f"{yn(None if e_pos is None or d_pos is None else e_pos <= 2 * d_pos)} "
        "(within 2× of the dynamic controller) |",
        f"| kinematic force response satisfactory (from a settled start) | internal force max "
        f"{_range(kqs, 'internal_force_error_max_N')} N; verdicts {_verdicts(kqs)} | | | "
        f"{yn(None if f_q is None else f_q < 10)} (< 10 N every seed) |",
        f"| kinematic deteriorates at high speed | settled starts: internal force max full "
        f"{_range(kfs, 'internal_force_error_max_N')} N vs ¼ "
        f"{_range(kqs, 'internal_force_error_max_N')} N (×{_num(speed_ratio, 1, 2)}); object "
        f"position {_range(kf, 'object_position_error_max_m', 1e3)} vs "
        f"{_range(kq, 'object_position_error_max_m', 1e3)} mm; verdicts {_verdicts(kfs)} / "
        f"{_verdicts(kqs)} | | | {yn(None if speed_ratio is None else speed_ratio > 1.5)} |",
        f"| where the dynamics matter (fast scenario) the dynamic controller (±30 %) tracks "
        f"better than the kinematic one even with an exact gravity model | object position "
        f"{_range(g('fast_dynamic_30'), 'object_position_error_max_m', 1e3)} mm vs "
        f"{_range(g('fast_kinematic_exact_gravity'), 'object_position_error_max_m', 1e3)} mm, "
        f"orientation {_range(g('fast_dynamic_30'), 'object_orientation_error_max_rad', 1e3)}"
        f" vs {_range(g('fast_kinematic_exact_gravity'), 'object_orientation_error_max_rad', 1e3)}"
        f" mrad | | | {fast_better} |",
        "",
        "## Predicted against simulated limits",
        "",
        "The prediction (`mobicoop.studies.analysis`) linearises the real code (simulator step, "
        "measurement, controller cycle) over one control period at frozen poses of the "
        "desired path, about the closed-loop equilibrium there, for the limit runs' own "
        "controller (equal split, default gains). Two boundaries: **ρ < 1** (the spectral "
        "radius: the sampled loop is stable) and **damped** (ρ < 1 and every pole's damping "
        "ratio ≥ 0.05, a margin). The predicted limit is the largest over the poses and "
        "seeds; the simulated one is the bisection of the verdict over full runs (±30 %, "
        "default settle), confirmed by a long hold at the found rate for the worst seed.",
        "",
        "| limit | predicted damped [Hz] | predicted ρ < 1 [Hz] | worst pose t [s] "
        "| simulated, verdict ok [Hz] | long hold | simulated, bounded [Hz] "
        "| predicted damped / simulated ok | within 20 % |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for key in ("dynamic_min_rate_hz", "kinematic_min_rate_hz"):
        p = pred.get(key)
        det = (pred.get("detail") or {}).get(key.split("_")[0], [])
        worst_t = [d["worst_t_s"] for d in det if d.get("min_rate_hz") == p]
        s_ok = lim.get(key)
        r = _ratio(p, s_ok)
        conf = (lim.get("confirmed") or {}).get(key) or {}
        hold = (
            f"{_num(conf.get('duration_s'))} s, seed {conf.get('seed')}: "
            + ("ok" if conf.get("confirmed") else f"ok at {_num(conf.get('value'), 1, 4)}")
            if conf
            else "—"
        )
        lines.append(
            f"| {key} | {_num(p, 1, 4)} | {_num(pred.get(key.replace('min_rate', 'rho_min_rate')), 1, 4)} | "
            f"{_num(worst_t[0] if worst_t else None)} | "
            f"{_num(s_ok, 1, 4)} | {hold} | {_num(bounded.get(key), 1, 4)} | {_num(r, 1, 3)} | "
            f"{yn(None if r is None else abs(r - 1) <= 0.2)} |"
        )
    cur = lim.get("kinematic_min_rate_hz_current_gains")
    lines += [
        "",
        "Gains that fit the motion: with the kinematic gains turning with the object "
        "(`kinematic_gains='current'`, the start pose's apparent inertia rotated with the "
        f"object) the lowest ok rate at ¼ speed and ±30 % is {_num(cur, 1, 4)} Hz (bounded: "
        f"{_num(bounded.get('kinematic_min_rate_hz_current_gains'), 1, 4)} Hz), against "
        f"{_num(lim.get('kinematic_min_rate_hz'), 1, 4)} Hz with the fixed world-axes gains "
        "(worst over the seeds, same search).",
        "",
        *_gains_section(lim, bounded),
        "",
        "## Runs: verdicts and ranges over the seeds",
        "",
        "Torque use = max |τ_cmd| / effort limit over the actuated joints (the arms' URDF "
        "efforts, the platform's drive limits). Runs at 1 kHz.",
        "",
    ]
    lines += _run_table(runs, [n for n in RUNS if not n.startswith("fast_")])
    cold = [
        ("dynamic, full speed", "dynamic_30_cold", "dynamic_30", "dynamic_30_settled"),
        (
            "kinematic, ¼ speed",
            "kinematic_quarter_30_cold",
            "kinematic_quarter_30",
            "kinematic_quarter_30_settled",
        ),
        ("kinematic, full speed", "kinematic_full_30_cold", "kinematic_full_30", "kinematic_full_30_settled"),
    ]
    lines += [
        "",
        "## Cold and held starts",
        "",
        "Cold: settle 0 (the integrator starts at zero on the IK pose, so the first samples "
        "carry the whole model-error disturbance into the internal wrench). Held: the "
        "controller holds its t = 0 set-point for 0.2 s (default) or 2 s before the logged "
        "run.",
        "",
        "| controller | internal force max [N]: cold / 0.2 s / 2 s | internal moment max "
        "[N m]: cold / 0.2 s / 2 s | verdicts: cold / 0.2 s / 2 s |",
        "|---|---|---|---|",
    ]
    for label, c, h, st in cold:
        lines.append(
            f"| {label} | {_range(g(c), 'internal_force_error_max_N')} / "
            f"{_range(g(h), 'internal_force_error_max_N')} / "
            f"{_range(g(st), 'internal_force_error_max_N')} | "
            f"{_range(g(c), 'internal_moment_error_max_Nm')} / "
            f"{_range(g(h), 'internal_moment_error_max_Nm')} / "
            f"{_range(g(st), 'internal_moment_error_max_Nm')} | "
            f"{_verdicts(g(c))} / {_verdicts(g(h))} / {_verdicts(g(st))} |"
        )
    r_cold = _ratio(
        _stat(g("kinematic_full_30_cold"), "internal_force_error_max_N", "median"),
        _stat(g("kinematic_quarter_30_cold"), "internal_force_error_max_N", "median"),
    )
    r_held = _ratio(
        _stat(kf, "internal_force_error_max_N", "median"), _stat(kq, "internal_force_error_max_N", "median")
    )
    lines += [
        "",
        "## Force against speed",
        "",
        "The kinematic controller's internal-force maximum at full speed over that at a "
        f"quarter speed (medians over the seeds): {_num(speed_ratio, 1, 3)}× from a 2 s "
        f"hold, {_num(r_held, 1, 3)}× from the default 0.2 s hold, {_num(r_cold, 1, 3)}× "
        "from a cold start. After a short hold the maximum is the start transient at t = 0 "
        "for both speeds and hides the effect of speed; from a settled start it is the "
        "motion's.",
        "",
        "## The fast scenario",
        "",
        "`mobicoop/data/fast_scenario.json`: peak object acceleration 1.2 m/s² and "
        "3.0 rad/s², platform up to 0.63 m/s (the paper scenario: 0.096 m/s²; the peaks are "
        "asserted in tests/test_analysis.py). Torque use with the report's equal split: "
        f"{_range(g('fast_dynamic_exact'), 'torque_usage_max')} (exact model), "
        f"{_range(g('fast_dynamic_30'), 'torque_usage_max')} (±30 %); with the minimum-norm "
        f"split: {_range(g('fast_dynamic_30_min_norm'), 'torque_usage_max')} (±30 %, "
        f"{_verdicts(g('fast_dynamic_30_min_norm'))}).",
        "",
    ]
    lines += _run_table(runs, [n for n in RUNS if n.startswith("fast_")])
    fd, fk = g("fast_dynamic_30"), g("fast_kinematic_30")
    fke = g("fast_kinematic_exact_gravity")
    lines += [
        "",
        f"Object position max: dynamic {_range(fd, 'object_position_error_max_m', 1e3)} mm, "
        f"kinematic {_range(fk, 'object_position_error_max_m', 1e3)} mm, kinematic with "
        f"exact gravity {_range(fke, 'object_position_error_max_m', 1e3)} mm.",
        "",
        "## The kinematic/dynamic ordering and its cause",
        "",
        "The kinematic controller uses no model but gravity (and the object's weight); its "
        "PD force has no integral, so a wrong gravity model leaves a static error of the "
        "gravity error over the servo stiffness. On the quasi-static paper scenario the "
        "motion errors are the same from 1 kHz down to the rate limits, so comparing the "
        "two controllers there compares gravity models: with ±30 % errors in its gravity "
        f"model the kinematic controller's object position error is "
        f"{_range(kq, 'object_position_error_max_m', 1e3)} mm, with an exact one "
        f"{_range(kqe, 'object_position_error_max_m', 1e3)} mm, against the dynamic "
        f"controller's {_range(d30, 'object_position_error_max_m', 1e3)} mm (whose own model "
        "is off by ±30 % everywhere). On the fast scenario, where the dynamics matter, the "
        f"dynamic controller tracks better than an exact-gravity kinematic one: {fast_better} "
        "(claims table). The kinematic controller's higher rate limit has another cause: "
        "its gains are fixed world-frame matrices from the start "
        "pose while the object's apparent inertia is uneven and rotates with the motion, "
        "so the worst pose sets the limit (see the predicted worst pose above).",
        "",
        "## A real robot: the PUMA's effort limits",
        "",
        _limits_text(runs),
        "",
    ]
    real = [
        "dynamic_30",
        "dynamic_30_saturate",
        "dynamic_30_qp_saturate",
        "kinematic_quarter_30",
        "kinematic_quarter_30_saturate",
        "kinematic_quarter_30_qp_saturate",
        "dynamic_30_faults",
    ]
    lines += _run_table(runs, [n for n in real if n in runs])
    lines += ["", *_limited_section(runs)]
    lines += ["", *_grasp_section(runs)]
    lines += [
        "",
        "## Load distributions",
        "",
        "The paper scenario at ±30 % (dynamic controller, 1 kHz) with each distribution of "
        "the object wrench over the grippers (`--load-distribution`): the report's equal "
        "split (eq. 25), the minimum-norm split of the grasp map at the object's centre of "
        "mass, Erhart and Hirche's non-squeezing split (virtual inertia radius 1 m, where it "
        "coincides with the minimum-norm one), and the torque-aware QP (proxsuite; the "
        "non-squeezing split kept within the effort limits). Internal loading is the "
        "Erhart-Hirche internal part of the true grasp wrenches (largest gripper force and "
        "moment): zero when nothing squeezes, stretches, twists or bends the object.",
        "",
        "| distribution | verdict | object pos. max [mm] | internal force error max [N] | "
        "internal loading max [N] / [N m] | gripper moment max [N m] | torque use max [-] | "
        "feasible under the PUMA's limits |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for label, n in (
        ("equal (report)", "dynamic_30_equal"),
        ("min-norm", "dynamic_30_min_norm"),
        ("non-squeezing", "dynamic_30_non_squeezing"),
        ("qp", "dynamic_30_qp"),
        ("qp, limits applied", "dynamic_30_qp_saturate"),
    ):
        m = g(n)
        if not m or "skipped" in m:
            continue
        lines.append(
            f"| {label} | {_verdicts(m)} | {_range(m, 'object_position_error_max_m', 1e3)} | "
            f"{_range(m, 'internal_force_error_max_N')} | "
            f"{_range(m, 'internal_loading_force_max_N')} / "
            f"{_range(m, 'internal_loading_moment_max_Nm')} | "
            f"{_range(m, 'gripper_moment_max_Nm')} | {_range(m, 'torque_usage_max')} | "
            f"{_range(m, 'torque_feasible')} |"
        )
    lines += [
        "",
        "## Other runs beyond the report",
        "",
        "Gains turning with the object, the fast scenario with the minimum-norm split, and "
        "redundant arms: two Franka Panda and two UFactory xArm 7 (seven joints each, "
        "Khatib's dynamically consistent inverse with a null-space posture task and "
        "joint-limit avoidance), each carrying a 3 kg object sized to its payload.",
        "",
    ]
    lines += _run_table(
        runs,
        [
            "kinematic_quarter_30_current_gains",
            "fast_dynamic_30_min_norm",
            "dynamic_30_two_pandas",
            "kinematic_quarter_30_two_pandas",
            "dynamic_30_two_xarm7",
        ],
    )
    for n, why in summary.get("runs_skipped", {}).items():
        lines.append(f"| {n} | skipped: {why} |" + " |" * (len(_COLS) + 1))
    lines += [
        "",
        "![Fig. 4](fig4_dynamic_errors.png)",
        "",
        "![Fig. 5](fig5_kinematic_errors.png)",
        "",
        "![Stability map](stability_map.png)",
        "",
        "Animation of the dynamic run: [animation.html](animation.html) (offline).",
        "",
        "Search details (every evaluated point, every seed) are in `summary.json` under "
        "`limits.search` and `limits_bounded.search`; the analysis per pose under "
        "`limits.predicted.detail`.",
        "",
        f"Wall time: {summary['wall_time_s']:.1f} s.",
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover
    print(json.dumps(run_paper(Path(sys.argv[1]), fast=True)["limits"], indent=1, default=str))
