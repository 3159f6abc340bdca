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
(:func:`~mobicoop.studies.limits.confirm_limit`, ``limits.confirmed``: the worst seed at the found rate for at
least ``PaperPlan.hold_s``, 20 s; the next rates up when it is not ok), and
``limits[key]`` is the confirmed rate. ``limits.settle`` states the settle the runs used
(the default, max(50 control periods, 0.2 s)). A search keeps an ok and a not-ok end of its
bracket and stops when they are ``resolution`` apart, reporting the ok end with its
not-ok neighbour; if the ok end of the search range is not ok, or the not-ok end is ok,
the range is exhausted and says so. ``limits.predicted`` holds the rate limits of the
sampled-data analysis (:mod:`mobicoop.studies.analysis`) for the limit runs' own controller,
the worst over the seeds: ``*_min_rate_hz`` (rho < 1 and every pole's zeta >= 0.05) and
apart from it the spectral-radius boundary ``*_rho_min_rate_hz`` (rho < 1 alone).

The pieces: :mod:`~mobicoop.studies.paper_runs` (the named runs),
:mod:`~mobicoop.studies.limits` (bisections, long holds, predictions),
:mod:`~mobicoop.studies.claims` (the claims as data) and :mod:`~mobicoop.studies.report`
(``report.md`` from ``summary.json``); this module runs them and writes the files.
"""

from __future__ import annotations

import functools
import json
import os
import shutil
import sys
import time
import warnings
from pathlib import Path

# a ProcessPoolExecutor whose workers die with this process (kill -9 leaves no orphan)
from .._procs import ParentBoundPool as ProcessPoolExecutor
from ..exceptions import ConfigurationError, MobicoopError, MobicoopWarning
from ..outputs import check_folder, lock_folder, remove_stale_temps, write_atomic
from ..record.results import write_json_atomic
from . import progress as _progress
from .claims import REPORT_CLAIMS, claims_of
from .limits import (
    EXTRA_LIMITS,
    RATE_LIMITS,
    bisect_limit,
    bisection_runs,
    combine_limits,
    confirm_limit,
    confirm_runs,
    limits_summary,
    predicted_rates,
)
from .paper_plan import PaperPlan
from .paper_runs import (  # noqa: F401 - also importable from here, as before the split
    BEYOND_RUNS,
    GRASP_RUNS,
    LIMITED_RUNS,
    RUNS,
    aggregate_seeds,
    fast_scenario_path,
    safe_named_run,
    seed_independent,
)
from .progress import TICKED as _TICKED
from .report import PAPER_LOCK, render_report, render_report_folder  # noqa: F401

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

# names the tests and older readers use
_bisection_runs = bisection_runs
_report_md = render_report
_tick = _progress.tick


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
        PAPER_LOCK,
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


def _run_paper_into(out: Path, fast: bool, plan: PaperPlan | None, cache: Path | None = None) -> dict:
    """The body of :func:`run_paper`: writes every file into the folder ``out``, the
    finished runs into ``cache`` (None: no cache)."""
    import multiprocessing
    import threading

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
        for s in (seeds[:1] if seed_independent(RUNS.get(n) or BEYOND_RUNS[n]) else seeds)
    ]

    def bisection_estimate(kind):
        if kind == "dynamic_max_inertia_error":
            return bisection_runs(*plan.error_range, plan.error_resolution)
        return bisection_runs(*plan.rate_range, plan.rate_resolution)

    estimates: dict[tuple[str, int | str], int] = {
        (k, s): bisection_estimate(k) for k in limit_kinds for s in seeds
    }
    estimates.update({(k, "hold"): confirm_runs(k, plan) for k in RATE_LIMITS if k in limit_kinds})
    # runs + bisection steps + long holds + analyses + the sweep's cases + 3 figure/report steps
    total = len(named) + sum(estimates.values()) + 2 * len(seeds) + len(cases) + 3
    bar = _progress.bar(total)
    ctx = multiprocessing.get_context("fork") if sys.platform.startswith("linux") else multiprocessing
    ticks = _progress.TICKS = ctx.SimpleQueue() if bar.disable is False else None
    drainer = None
    if ticks is not None:
        drainer = threading.Thread(
            target=_progress.drain, args=(ticks, bar), name="mobicoop-paper-bar", daemon=True
        )
        drainer.start()
    try:
        return _paper_body(
            out, fast, plan, cache, bar, t0, names, skipped, seeds, figure_runs, limit_kinds, cases, estimates
        )
    finally:
        if ticks is not None:
            ticks.put(None)
            if drainer is not None:
                drainer.join(5.0)
            _progress.TICKS = None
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
        for key, fut in limit_futs.items():  # the bar's total drops as soon as a search ends
            fut.add_done_callback(functools.partial(_bisection_done, bar, estimates[key]))
        pred_futs = {
            (c, s): pool.submit(_cached, cache, predicted_rates, c, s, plan)
            for c in ("dynamic", "kinematic")
            for s in seeds
        }
        run_futs = []
        for n in names:
            cfg = RUNS.get(n) or BEYOND_RUNS[n]
            for s in seeds[:1] if seed_independent(cfg) else seeds:
                if n in figure_runs and s == seeds[0]:  # its whole log is needed: not cached
                    run_futs.append(pool.submit(safe_named_run, n, s, plan.duration_s, True))
                else:
                    args = (n, s, plan.duration_s, False)
                    run_futs.append(pool.submit(_cached, cache, safe_named_run, *args))
        per_run: dict[str, dict[int, dict]] = {}
        results = {}
        for f in run_futs:
            n, s, m, res = f.result()
            per_run.setdefault(n, {})[int(s)] = m
            if res is not None:
                results[n] = res
        from .grasp_rates import collect_searches, submit_searches

        grasp_futs = submit_searches(pool, _cached, cache, bisect_limit, plan, per_run, limit_futs)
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
                limits_per_seed[k].append(limit_futs[k, s].result())
        predicted_per_seed = {c: [pred_futs[c, s].result() for s in seeds] for c in ("dynamic", "kinematic")}
        confirm_futs = {}
        for k in RATE_LIMITS:
            if k in limits_per_seed:
                dec = combine_limits(k, limits_per_seed[k], "ok")
                confirm_futs[k] = pool.submit(
                    _cached, cache, confirm_limit, k, dec["value"], dec["seed"], plan
                )
        confirmed = {k: f.result() for k, f in confirm_futs.items()}
        grasp_rates = collect_searches(grasp_futs)
        for k, c in confirmed.items():  # the holds that were not needed or stopped early
            bar.total -= estimates[k, "hold"] - len(c["tried"])
        bar.refresh()
    from ..show.visualization import export_html

    export_html(results["dynamic_30"], out / "animation.html", system=system)
    summary = {
        "runs": _runs_summary(per_run, seeds, skipped),
        "runs_skipped": skipped,
        "limits": limits_summary(limits_per_seed, "ok", predicted_per_seed, confirmed),
        "limits_bounded": limits_summary(limits_per_seed, "bounded", None),
        "grasp": {"min_ok_rate": grasp_rates},
        "fast": bool(fast),
        "plan": {k: getattr(plan, k) for k in plan.__dataclass_fields__},
        "wall_time_s": time.perf_counter() - t0,
    }
    summary["claims"] = [c.as_dict() for c in claims_of(summary)]
    write_json_atomic(out / "summary.json", summary)
    write_atomic(out / "report.md", lambda f: f.write(render_report(summary)))
    bar.update(1)
    return summary


def _bisection_done(bar, estimate: int, fut) -> None:
    """Take from the bar's total the runs a finished bisection did not need (its
    estimate, :func:`~mobicoop.studies.limits.bisection_runs`, is the most it can take)."""
    if fut.cancelled() or fut.exception() is not None:
        return
    lim = fut.result()
    points = {p["value"] for c in ("ok", "bounded") for p in lim[c]["evaluated"]}
    bar.total -= estimate - len(points)
    bar.refresh()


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


if __name__ == "__main__":  # pragma: no cover
    print(json.dumps(run_paper(Path(sys.argv[1]), fast=True)["limits"], indent=1, default=str))
