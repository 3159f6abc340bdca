"""``report.md`` from ``summary.json``: the text of ``mobicoop paper``'s report.

:func:`render_report` reads only the summary's numbers (the claims are computed from them
by :func:`mobicoop.studies.claims.claims_of`, never read back from ``summary["claims"]``),
so a report can be rendered again from a ``summary.json`` without rerunning anything:
:func:`render_report_folder`, or ``mobicoop paper --render-only --out DIR``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from ..exceptions import ConfigurationError
from ..outputs import lock_folder, write_atomic
from .cells import num, ratio, seed_range, stat, verdicts, yes_no
from .claims import Claim, claims_of, force_speed_ratio
from .grasp_rates import min_rate_table
from .paper_runs import RUNS
from .report_sections import (
    COLS,
    distributions_section,
    gains_section,
    grasp_section,
    limited_section,
    limits_text,
    run_table,
)

__all__ = ["render_report", "render_report_folder", "claim_row", "read_summary"]

#: The lock file of a folder ``mobicoop paper`` writes into (see :func:`~mobicoop.outputs.lock_folder`).
PAPER_LOCK = ".paper.lock"

#: Largest ``summary.json`` read back [bytes].
SUMMARY_CAP = 64_000_000


def claim_row(c: Claim) -> str:
    """The claim's row of report.md's claims table."""
    if c.kind == "limit":
        return (
            f"| {c.text} | {c.report_value} | {c.ours} | {c.bounded} | {c.predicted} | "
            f"{c.decided_by or '—'} | {'yes' if c.holds else 'no'} |"
        )
    return f"| {c.text} | {c.ours} | | | {c.holds_text()} |"


def _header(summary: dict) -> list[str]:
    lim = summary["limits"]
    seeds = summary.get("plan", {}).get("seeds", [0])
    nseeds = len(seeds)
    return [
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


def _predicted_section(lim: dict, bounded: dict) -> list[str]:
    """Predicted against simulated rate limits, the current gains, the gains table."""
    pred = lim.get("predicted", {})
    lines = [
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
        r = ratio(p, s_ok)
        conf = (lim.get("confirmed") or {}).get(key) or {}
        hold = (
            f"{num(conf.get('duration_s'))} s, seed {conf.get('seed')}: "
            + ("ok" if conf.get("confirmed") else f"ok at {num(conf.get('value'), 1, 4)}")
            if conf
            else "—"
        )
        lines.append(
            f"| {key} | {num(p, 1, 4)} | {num(pred.get(key.replace('min_rate', 'rho_min_rate')), 1, 4)} | "
            f"{num(worst_t[0] if worst_t else None)} | "
            f"{num(s_ok, 1, 4)} | {hold} | {num(bounded.get(key), 1, 4)} | {num(r, 1, 3)} | "
            f"{yes_no(None if r is None else abs(r - 1) <= 0.2)} |"
        )
    cur = lim.get("kinematic_min_rate_hz_current_gains")
    return lines + [
        "",
        "Gains that fit the motion: with the kinematic gains turning with the object "
        "(`kinematic_gains='current'`, the start pose's apparent inertia rotated with the "
        f"object) the lowest ok rate at ¼ speed and ±30 % is {num(cur, 1, 4)} Hz (bounded: "
        f"{num(bounded.get('kinematic_min_rate_hz_current_gains'), 1, 4)} Hz), against "
        f"{num(lim.get('kinematic_min_rate_hz'), 1, 4)} Hz with the fixed world-axes gains "
        "(worst over the seeds, same search).",
        "",
        *gains_section(lim, bounded),
    ]


def _starts_section(runs: dict) -> list[str]:
    """The paper-scenario runs' table, then cold against held starts."""
    g = runs.get
    lines = [
        "## Runs: verdicts and ranges over the seeds",
        "",
        "Torque use = max |τ_cmd| / effort limit over the actuated joints (the arms' URDF "
        "efforts, the platform's drive limits). Runs at 1 kHz.",
        "",
        *run_table(runs, [n for n in RUNS if not n.startswith("fast_")]),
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
    cold = [
        ("dynamic, full speed", "dynamic_30"),
        ("kinematic, ¼ speed", "kinematic_quarter_30"),
        ("kinematic, full speed", "kinematic_full_30"),
    ]
    for label, h in cold:
        c, st = g(f"{h}_cold"), g(f"{h}_settled")
        lines.append(
            f"| {label} | {seed_range(c, 'internal_force_error_max_N')} / "
            f"{seed_range(g(h), 'internal_force_error_max_N')} / "
            f"{seed_range(st, 'internal_force_error_max_N')} | "
            f"{seed_range(c, 'internal_moment_error_max_Nm')} / "
            f"{seed_range(g(h), 'internal_moment_error_max_Nm')} / "
            f"{seed_range(st, 'internal_moment_error_max_Nm')} | "
            f"{verdicts(c)} / {verdicts(g(h))} / {verdicts(st)} |"
        )
    return lines


def _speed_and_fast_sections(runs: dict) -> list[str]:
    """Force against speed (three starts), then the fast scenario's runs."""
    g = runs.get
    force = "internal_force_error_max_N"
    r_cold = ratio(
        stat(g("kinematic_full_30_cold"), force, "median"),
        stat(g("kinematic_quarter_30_cold"), force, "median"),
    )
    r_held = ratio(
        stat(g("kinematic_full_30"), force, "median"), stat(g("kinematic_quarter_30"), force, "median")
    )
    fd, fk = g("fast_dynamic_30"), g("fast_kinematic_30")
    fke = g("fast_kinematic_exact_gravity")
    return [
        "## Force against speed",
        "",
        "The kinematic controller's internal-force maximum at full speed over that at a "
        f"quarter speed (medians over the seeds): {num(force_speed_ratio(runs), 1, 3)}× from a 2 s "
        f"hold, {num(r_held, 1, 3)}× from the default 0.2 s hold, {num(r_cold, 1, 3)}× "
        "from a cold start. After a short hold the maximum is the start transient at t = 0 "
        "for both speeds and hides the effect of speed; from a settled start it is the "
        "motion's.",
        "",
        "## The fast scenario",
        "",
        "`mobicoop/data/fast_scenario.json`: peak object acceleration 1.2 m/s² and "
        "3.0 rad/s², platform up to 0.63 m/s (the paper scenario: 0.096 m/s²; the peaks are "
        "asserted in tests/test_analysis.py). Torque use with the report's equal split: "
        f"{seed_range(g('fast_dynamic_exact'), 'torque_usage_max')} (exact model), "
        f"{seed_range(g('fast_dynamic_30'), 'torque_usage_max')} (±30 %); with the minimum-norm "
        f"split: {seed_range(g('fast_dynamic_30_min_norm'), 'torque_usage_max')} (±30 %, "
        f"{verdicts(g('fast_dynamic_30_min_norm'))}).",
        "",
        *run_table(runs, [n for n in RUNS if n.startswith("fast_")]),
        "",
        f"Object position max: dynamic {seed_range(fd, 'object_position_error_max_m', 1e3)} mm, "
        f"kinematic {seed_range(fk, 'object_position_error_max_m', 1e3)} mm, kinematic with "
        f"exact gravity {seed_range(fke, 'object_position_error_max_m', 1e3)} mm.",
    ]


def _ordering_section(runs: dict, fast_better: str) -> list[str]:
    """Why the kinematic controller tracks worse on the paper scenario (its gravity
    model), and what sets its rate limit."""
    g = runs.get
    pos = "object_position_error_max_m"
    return [
        "## The kinematic/dynamic ordering and its cause",
        "",
        "The kinematic controller uses no model but gravity (and the object's weight); its "
        "PD force has no integral, so a wrong gravity model leaves a static error of the "
        "gravity error over the servo stiffness. On the quasi-static paper scenario the "
        "motion errors are the same from 1 kHz down to the rate limits, so comparing the "
        "two controllers there compares gravity models: with ±30 % errors in its gravity "
        f"model the kinematic controller's object position error is "
        f"{seed_range(g('kinematic_quarter_30'), pos, 1e3)} mm, with an exact one "
        f"{seed_range(g('kinematic_quarter_exact_gravity'), pos, 1e3)} mm, against the dynamic "
        f"controller's {seed_range(g('dynamic_30'), pos, 1e3)} mm (whose own model "
        "is off by ±30 % everywhere). On the fast scenario, where the dynamics matter, the "
        f"dynamic controller tracks better than an exact-gravity kinematic one: {fast_better} "
        "(claims table). The kinematic controller's higher rate limit has another cause: "
        "its gains are fixed world-frame matrices from the start "
        "pose while the object's apparent inertia is uneven and rotates with the motion, "
        "so the worst pose sets the limit (see the predicted worst pose above).",
    ]


def _real_robot_section(runs: dict) -> list[str]:
    real = [
        "dynamic_30",
        "dynamic_30_saturate",
        "dynamic_30_qp_saturate",
        "kinematic_quarter_30",
        "kinematic_quarter_30_saturate",
        "kinematic_quarter_30_qp_saturate",
        "dynamic_30_faults",
    ]
    return [
        "## A real robot: the PUMA's effort limits",
        "",
        limits_text(runs),
        "",
        *run_table(runs, [n for n in real if n in runs]),
    ]


def _beyond_section(summary: dict) -> list[str]:
    """Other runs beyond the report, the runs the code refused, figures and pointers."""
    runs = summary["runs"]
    lines = [
        "## Other runs beyond the report",
        "",
        "Gains turning with the object, the fast scenario with the minimum-norm split, and "
        "redundant arms: two Franka Panda and two UFactory xArm 7 (seven joints each, "
        "Khatib's dynamically consistent inverse with a null-space posture task and "
        "joint-limit avoidance), each carrying a 3 kg object sized to its payload.",
        "",
        *run_table(
            runs,
            [
                "kinematic_quarter_30_current_gains",
                "fast_dynamic_30_min_norm",
                "dynamic_30_two_pandas",
                "kinematic_quarter_30_two_pandas",
                "dynamic_30_two_xarm7",
            ],
        ),
    ]
    for n, why in summary.get("runs_skipped", {}).items():
        lines.append(f"| {n} | skipped: {why} |" + " |" * (len(COLS) + 1))
    return lines + [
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


def render_report(summary: dict) -> str:
    """report.md's text from ``summary`` (a ``summary.json``, ``claims`` not needed)."""
    runs, lim = summary["runs"], summary["limits"]
    bounded = summary.get("limits_bounded", {})
    claims = claims_of(summary)
    fast_better = next(c for c in claims if c.key == "fast_dynamic_tracks_better").holds_text()
    sections = [
        _predicted_section(lim, bounded),
        _starts_section(runs),
        _speed_and_fast_sections(runs),
        _ordering_section(runs, fast_better),
        _real_robot_section(runs),
        limited_section(runs),
        grasp_section(runs),
        min_rate_table(summary.get("grasp")),
        distributions_section(runs),
        _beyond_section(summary),
    ]
    lines = _header(summary) + [claim_row(c) for c in claims]
    for s in sections:
        lines += ["", *s]
    return "\n".join(lines)


def read_summary(path: str | os.PathLike) -> dict:
    """A ``summary.json`` written by ``mobicoop paper``; :class:`ConfigurationError`
    naming the file when it is missing, not JSON, or lacks ``runs`` / ``limits``."""
    from .._reading import read_regular

    where = f"summary file {str(path)!r}"
    text = read_regular(path, where, ConfigurationError, SUMMARY_CAP)
    try:
        summary = json.loads(text)
    except (ValueError, RecursionError) as exc:
        raise ConfigurationError(f"{where} is not JSON: {exc}") from None
    if not isinstance(summary, dict):
        raise ConfigurationError(f"{where} is not a `mobicoop paper` summary: not a JSON object")
    missing = [k for k in ("runs", "limits", "fast", "wall_time_s") if k not in summary]
    if missing:
        raise ConfigurationError(f"{where} is not a `mobicoop paper` summary: no {', '.join(missing)}")
    return summary


def render_report_folder(folder: str | os.PathLike) -> Path:
    """Write ``folder/report.md`` again from ``folder/summary.json`` (nothing is rerun);
    returns the report's path. The old report stays until the new one is complete, and
    a ``mobicoop paper`` writing into the folder at the time is waited for by refusal."""
    folder = Path(folder)
    where = f"summary file {str(folder / 'summary.json')!r}"
    summary = read_summary(folder / "summary.json")
    try:
        text = render_report(summary)
    except (KeyError, TypeError, AttributeError, ValueError, StopIteration) as exc:
        raise ConfigurationError(
            f"{where} lacks what the report needs: {type(exc).__name__}: {exc}"
        ) from None
    lock = lock_folder(
        folder, PAPER_LOCK, f"a `mobicoop paper` is writing into {str(folder)!r}; render after it ends"
    )
    try:
        out = folder / "report.md"
        write_atomic(out, lambda f: f.write(text))
    finally:
        os.close(lock)
    return out
