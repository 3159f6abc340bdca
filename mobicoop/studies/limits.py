"""The limits of ``mobicoop paper``: bisections of the verdict, the long holds that
confirm a lowest-ok rate, and the sampled-data predictions.

See :mod:`mobicoop.studies.paper` (the module docstring) for the criteria and how the
seeds combine.
"""

from __future__ import annotations

import math
import statistics

from ..exceptions import ConfigurationError
from .claims import REPORT_CLAIMS
from .paper_plan import PaperPlan
from .paper_runs import _run
from .progress import tick as _tick

__all__ = [
    "EXTRA_LIMITS",
    "RATE_LIMITS",
    "bisect_limit",
    "confirm_limit",
    "combine_limits",
    "limits_summary",
    "predicted_rates",
    "bisection_runs",
]

#: Limits beyond the report's claims, measured like them.
EXTRA_LIMITS = {
    "kinematic_min_rate_hz_current_gains": "kinematic controller, ¼ speed, ±30 %, gains turning "
    "with the object (kinematic_gains='current')",
}


def _rate_run(kind: str, plan: PaperPlan, seed: int):
    """The metrics of a run at the control rate x [Hz], as a function of x, for the rate
    limit ``kind`` (a report limit, or ``"grasp:<cell>"``: a cell of the grasp comparison,
    :mod:`mobicoop.studies.grasp_rates`)."""
    if kind.startswith("grasp:"):
        from .grasp_rates import cell_metrics

        return lambda x: cell_metrics(kind[6:], x, plan.duration_s, seed)
    ctrl, speed = ("dynamic", 1.0) if kind.startswith("dynamic") else ("kinematic", 0.25)
    gains = "current" if kind.endswith("current_gains") else "fixed"
    return lambda x: _run(ctrl, x, 0.3, speed, plan.duration_s, seed, gains)


def bisect_limit(kind: str, plan: PaperPlan, seed: int = 0) -> dict:
    """Measure one limit of :data:`~mobicoop.studies.claims.REPORT_CLAIMS` for one error
    seed by bisection, for both criteria (module docstring): {"ok": search, "bounded": search}; every point is
    simulated once and serves both."""
    if kind == "dynamic_max_inertia_error":
        lo, hi = plan.error_range  # lo expected ok, hi expected not

        def run(x):
            return _run("dynamic", 1000.0, x, 1.0, plan.duration_s, seed)

        res = plan.error_resolution
        unit, good_end, bad_end = "-", lo, hi
    elif kind in ("dynamic_min_rate_hz", "kinematic_min_rate_hz", *EXTRA_LIMITS) or kind.startswith("grasp:"):
        lo, hi = plan.rate_range
        run = _rate_run(kind, plan, seed)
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
    ctrl, speed, gains = RATE_LIMITS[kind]
    out: dict = {"seed": int(seed), "found_hz": value, "hold_s": plan.hold_s, "tried": []}
    if value is None:
        out.update(confirmed=False, value=None, note="no rate found to confirm")
        return out
    run_s = _bisection_run_s(kind, plan)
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


def combine_limits(kind: str, per_seed: list[dict], criterion: str) -> dict:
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


def predicted_rates(controller: str, seed: int, plan: PaperPlan) -> dict:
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


def bisection_runs(lo: float, hi: float, resolution: float) -> int:
    """Most runs of one :func:`bisect_limit` (both ends, then at most one new midpoint
    per halving for each of the two criteria)."""
    halvings = max(0, math.ceil(math.log2(max(abs(hi - lo) / resolution, 1.0))))
    return 2 + 2 * halvings


def limits_summary(per_seed: dict[str, list[dict]], criterion: str, predicted, confirmed=None) -> dict:
    """``limits``: per limit the worst seed's value (for a rate limit with a long hold,
    the confirmed rate: ``confirmed[key]``, the bisection's in ``search``); ``predicted``
    with the damped limit (``*_min_rate_hz``) and the spectral-radius boundary
    (``*_rho_min_rate_hz``) apart; the settle the runs used."""
    detail = {k: combine_limits(k, v, criterion) for k, v in per_seed.items()}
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


def _bisection_run_s(kind: str, plan: PaperPlan) -> float:
    """How long a bisection run of the rate limit ``kind`` lasts [s]."""
    if plan.duration_s is not None:
        return plan.duration_s
    from ..scenario import default_system, make_trajectory

    return make_trajectory(default_system(), None, RATE_LIMITS[kind][1]).duration


def confirm_runs(kind: str, plan: PaperPlan) -> int:
    """Most runs of one :func:`confirm_limit` of ``kind``: none when a bisection run
    already lasts the hold, else the found rate and ``plan.confirm_steps`` rates above."""
    return 0 if _bisection_run_s(kind, plan) >= plan.hold_s else plan.confirm_steps + 1
