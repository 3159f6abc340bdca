"""The lowest ``ok`` control rate of each cell of the grasp comparison (controllers
dynamic, kinematic, impedance x grasps rigid, compliant; the paper scenario at full speed,
+-30 % inertia errors), for ``mobicoop paper``'s grasp section.

Each cell is searched on one seed: the cell's worst seed at 1 kHz (:func:`worst_seed`:
a seed whose run is not ``ok`` first, then the largest object position error, the
smallest seed on a tie), by the paper's bisection (:func:`mobicoop.studies.limits.bisect_limit`
with the kind ``"grasp:<controller>/<grasp>"``) over the plan's rate range at the
resolution :data:`MIN_RATE_RESOLUTION_HZ` (or the plan's, if coarser). The dynamic
controller's rigid cell is the paper's own ``dynamic_min_rate_hz`` search on that seed
(the same runs). A cell not ``ok`` even at the top of the range is reported as "none up
to" that rate.
"""

from __future__ import annotations

import warnings

from ..exceptions import MobicoopWarning

__all__ = [
    "MIN_RATE_CELLS",
    "MIN_RATE_RESOLUTION_HZ",
    "worst_seed",
    "cell_metrics",
    "min_rate_entry",
    "min_rate_table",
    "submit_searches",
    "collect_searches",
]

#: cell -> (controller, grasp, the paper's named run of the cell at 1 kHz)
MIN_RATE_CELLS = {
    "dynamic/rigid": ("dynamic", "rigid", "dynamic_30"),
    "kinematic/rigid": ("kinematic", "rigid", "kinematic_full_30"),
    "impedance/rigid": ("impedance", "rigid", "impedance_30"),
    "dynamic/compliant": ("dynamic", "compliant", "dynamic_30_compliant"),
    "kinematic/compliant": ("kinematic", "compliant", "kinematic_full_30_compliant"),
    "impedance/compliant": ("impedance", "compliant", "impedance_30_compliant"),
}
#: Bisection resolution of the cells' searches [Hz] (coarser than the report's limits':
#: the impedance controller's runs are the paper's costliest).
MIN_RATE_RESOLUTION_HZ = 50.0
_INERTIA_ERROR = 0.3


def worst_seed(runs: dict) -> int | None:
    """The worst seed of ``{seed: metrics}``: not ``ok`` first, then the largest object
    position error [m], then the smallest seed; None without a run that has a verdict."""
    ranked = [
        (m.get("verdict") == "ok", -(m.get("object_position_error_max_m") or 0.0), int(s))
        for s, m in runs.items()
        if isinstance(m, dict) and m.get("verdict") is not None
    ]
    return min(ranked)[2] if ranked else None


def cell_metrics(cell: str, rate_hz: float, duration_s: float | None, seed: int) -> dict:
    """Metrics (with the verdict) of one run of ``cell`` at ``rate_hz`` [Hz] on the paper
    scenario (feasibility warnings silenced: the report states the torque use)."""
    if cell not in MIN_RATE_CELLS:
        from ..exceptions import ConfigurationError

        raise ConfigurationError(f"unknown grasp-comparison cell {cell!r}; valid: {list(MIN_RATE_CELLS)}")
    from ..scenario import run_scenario  # here: report.py renders the table without it

    ctrl, grasp, _ = MIN_RATE_CELLS[cell]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MobicoopWarning)
        res = run_scenario(
            controller=ctrl,
            grasp=grasp,
            inertia_error=_INERTIA_ERROR,
            rate_hz=float(rate_hz),
            seed=int(seed),
            duration_s=duration_s,
        )
    return dict(res.metrics())


def min_rate_entry(cell: str, search: dict | None, seed: int | None, reused_from: str | None = None) -> dict:
    """The summary entry of one cell from its bisection's ``"ok"`` search
    (:func:`~mobicoop.studies.limits.bisect_limit`), or why it has none."""
    ctrl, grasp, run = MIN_RATE_CELLS[cell]
    out: dict = {"controller": ctrl, "grasp": grasp, "seed": seed, "seed_rule": "worst at 1 kHz", "run": run}
    if search is None:
        out.update(min_rate_hz=None, none_up_to_hz=None, note="no 1 kHz run of the cell to pick a seed from")
        return out
    top = search["search_range"][1]
    value = search.get("value")
    out.update(
        min_rate_hz=value,
        none_up_to_hz=top if value is None else None,
        not_ok_neighbour_hz=search.get("unstable_neighbour"),
        resolution_hz=search.get("resolution"),
        search_range_hz=search["search_range"],
        runs=len(search.get("evaluated", [])),
        decided_by=search.get("decided_by"),
        note=search.get("note"),
    )
    if reused_from:
        out["search"] = f"the paper's {reused_from} search on this seed"
    return out


def _hz(x) -> str | None:
    ok = isinstance(x, int | float) and not isinstance(x, bool)
    return f"{x:g} Hz" if ok else None


def _rate_text(e: dict) -> str:
    found, nb, top = _hz(e.get("min_rate_hz")), _hz(e.get("not_ok_neighbour_hz")), _hz(e.get("none_up_to_hz"))
    if found:
        return found + (f" (not ok at {nb})" if nb else "")
    return f"none up to {top}" if top else "not searched"


def min_rate_table(grasp_summary) -> list[str]:
    """report.md's table of the cells' lowest ``ok`` rates from ``summary["grasp"]``
    (its ``min_ok_rate``; nothing without one: a summary of an older build)."""
    section = grasp_summary.get("min_ok_rate") if isinstance(grasp_summary, dict) else None
    if not isinstance(section, dict) or not section:
        return []
    lines = [
        "Lowest `ok` control rate of each cell (paper scenario, full speed, ±30 % inertia "
        "errors; one seed per cell, the cell's worst at 1 kHz; bisection):",
        "",
        "| controller | grasps | seed | lowest ok rate | runs | why the next lower rate fails |",
        "|---|---|---|---|---|---|",
    ]
    for e in section.values():
        if not isinstance(e, dict):
            continue
        dec = e.get("decided_by")
        why = (dec.get("reason") if isinstance(dec, dict) else None) or ""
        lines.append(
            f"| {e['controller']} | {e['grasp']} | {e.get('seed')} | {_rate_text(e)} | "
            f"{e.get('runs', '—')} | {str(why)[:90]} |"
        )
    return lines


def submit_searches(pool, cached, cache, bisect, plan, per_run: dict, limit_futs: dict) -> dict:
    """{cell: (seed, future of its bisection or None, the reused limit or None)}: each
    cell's search submitted to ``pool`` as ``cached(cache, bisect, "grasp:<cell>", plan',
    seed)`` (the paper's :func:`mobicoop.studies.paper._cached` and
    :func:`~mobicoop.studies.limits.bisect_limit`, passed in; plan' the
    plan at :data:`MIN_RATE_RESOLUTION_HZ`), the seed from the paper's 1 kHz runs
    ``per_run`` ({run name: {seed: metrics}}); the dynamic rigid cell reuses the
    ``limit_futs[("dynamic_min_rate_hz", seed)]`` search."""
    from dataclasses import replace

    coarse = replace(plan, rate_resolution=max(plan.rate_resolution, MIN_RATE_RESOLUTION_HZ))
    out: dict = {}
    for cell, (_, _, run) in MIN_RATE_CELLS.items():
        s = worst_seed(per_run.get(run, {}))
        if s is None:
            out[cell] = (None, None, None)
        elif cell == "dynamic/rigid" and ("dynamic_min_rate_hz", s) in limit_futs:
            out[cell] = (s, limit_futs["dynamic_min_rate_hz", s], "dynamic_min_rate_hz")
        else:
            out[cell] = (s, pool.submit(cached, cache, bisect, f"grasp:{cell}", coarse, s), None)
    return out


def collect_searches(futs: dict) -> dict:
    """``summary["grasp"]["min_ok_rate"]``: {cell: :func:`min_rate_entry`} of
    :func:`submit_searches`' futures (waits for them)."""
    return {
        c: min_rate_entry(c, f.result()["ok"] if f is not None else None, s, reused)
        for c, (s, f, reused) in futs.items()
    }
