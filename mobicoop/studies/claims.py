"""The report's claims against this run's numbers, as data.

:func:`claims_of` reads a ``summary.json`` (the dict :func:`mobicoop.studies.paper.run_paper`
returns) and gives one :class:`Claim` per claim: the three stability limits the report
states (:data:`REPORT_CLAIMS`, measured by bisection, :mod:`mobicoop.studies.limits`) and
five comparisons of its runs (which controller tracks better, and why; the kinematic
controller's force response and how it changes with speed). Each claim's ``holds`` is
decided here by a plain rule on the summary's numbers; :mod:`mobicoop.studies.report`
only prints them. ``summary.json["claims"]`` holds :meth:`Claim.as_dict` of each.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from .cells import fmt, num, ratio, seed_range, stat, verdicts, yes_no

__all__ = ["Claim", "REPORT_CLAIMS", "claims_of", "limit_claim", "comparison_claims"]

#: The report's stability limits: key of ``summary["limits"]`` -> (the claim in words,
#: the comparison our limit must satisfy, the report's number).
REPORT_CLAIMS = {
    "dynamic_max_inertia_error": ("stable up to 50 % inertia errors (at 1 kHz)", ">=", 0.5),
    "dynamic_min_rate_hz": ("stable down to 120 Hz (with ±30 % errors)", "<=", 120.0),
    "kinematic_min_rate_hz": ("stable down to 200 Hz (a quarter of the speed)", "<=", 200.0),
}


@dataclass(frozen=True)
class Claim:
    """One claim of the report, what we measured, and whether it holds.

    Attributes:
        key: A stable name (a ``summary["limits"]`` key for a limit claim).
        kind: "limit" (a bisected stability limit) or "comparison" (runs compared).
        text: The claim in words.
        report_value: The report's number with its comparison ("<= 120 Hz"); "" when
            the report states none.
        ours: What this run measured, in words with units (the worst seed and the
            per-seed range for a limit).
        holds: Whether the claim holds on these numbers; None when the runs it needs are
            absent (report: "n/a").
        decided_by: What decides it: for a limit, the verdict at the not-ok neighbour of
            the decisive seed's search (None when the search has none); for a
            comparison, the rule applied.
        value: The number that decides it (our limit; the ratio or force compared), None
            when a rule compares ranges.
        bounded: A limit's value for "bounded only" (the worst seed), "" for comparisons.
        predicted: A rate limit's predicted values, "damped / ρ < 1", "—" when not
            predicted, "" for comparisons.
        note: The qualifier the report prints after yes / no ("(every seed)").
    """

    key: str
    kind: str
    text: str
    report_value: str
    ours: str
    holds: bool | None
    decided_by: str | None
    value: float | None = None
    bounded: str = ""
    predicted: str = ""
    note: str = ""

    def holds_text(self) -> str:
        """The report's "holds" cell: yes / no / n/a and the note."""
        return yes_no(self.holds) + (f" {self.note}" if self.note else "")

    def as_dict(self) -> dict:
        """The fields as plain JSON values (for ``summary.json["claims"]``)."""
        return asdict(self)


def limit_claim(summary: dict, key: str) -> Claim:
    """The claim of :data:`REPORT_CLAIMS` ``key``: our limit (a rate confirmed by its long
    hold) against the report's number, from ``summary["limits"]``."""
    text, op, val = REPORT_CLAIMS[key]
    lim = summary["limits"]
    bounded = summary.get("limits_bounded", {})
    pred = lim.get("predicted", {})
    info = lim["search"][key]
    ours = lim[key]
    unit = " " + info["unit"] if info["unit"] != "-" else ""
    extra = (
        " (search range exhausted)" if info["exhausted"] else f" (not ok at {info['unstable_neighbour']:g})"
    )
    conf = (lim.get("confirmed") or {}).get(key)
    if conf is not None:
        extra += f", held {num(conf.get('duration_s'))} s (seed {conf['seed']}): " + (
            "ok" if conf.get("confirmed") else f"confirmed at {fmt(conf.get('value'), unit)}"
        )
    b = info.get("by_seed", {})
    rng = f"; {num(b.get('min'))}–{num(b.get('max'))}" if b.get("min") is not None else ""
    pc = key.split("_")[0]
    pcell = (
        f"{num(pred.get(key), 1, 4)} / {num(pred.get(f'{pc}_rho_min_rate_hz'), 1, 4)}{unit}"
        if key in pred
        else "—"
    )
    dec = info.get("decided_by") or {}
    return Claim(
        key=key,
        kind="limit",
        text=text,
        report_value=f"{op} {val:g}{unit}",
        ours=f"{fmt(ours, unit)}{extra}{rng}",
        holds=ours is not None and (ours >= val if op == ">=" else ours <= val),
        decided_by=f"{dec['verdict']} at {dec['value']:g}{unit}: {dec['reason']}" if dec else None,
        value=ours,
        bounded=fmt(bounded.get(key), unit),
        predicted=pcell,
    )


def _pos(run, scale=1e3):
    return seed_range(run, "object_position_error_max_m", scale)


def _kinematic_worse(g) -> Claim:
    d30, kq = g("dynamic_30"), g("kinematic_quarter_30")
    kd_hi, kd_lo = (stat(d30, "object_position_error_max_m", w) for w in ("max", "min"))
    kk_hi, kk_lo = (stat(kq, "object_position_error_max_m", w) for w in ("max", "min"))
    if None in (kd_hi, kd_lo, kk_hi, kk_lo):
        holds, note = None, ""
    elif kk_lo > kd_hi:
        holds, note = True, "(every seed)"
    elif kk_hi < kd_lo:
        holds, note = False, "(every seed)"
    else:
        holds, note = False, "(the seed ranges overlap)"
    return Claim(
        key="kinematic_larger_linear_errors",
        kind="comparison",
        text="kinematic (¼ speed) has larger linear errors than dynamic (±30 %)",
        report_value="",
        ours=f"{_pos(kq)} mm vs {_pos(d30)} mm (object position max); "
        f"verdicts {verdicts(kq)} / {verdicts(d30)}",
        holds=holds,
        decided_by="kinematic_quarter_30's smallest object position max over the seeds above "
        "dynamic_30's largest (no: every seed below, or the ranges overlap)",
        note=note,
    )


def _gravity_cause(g) -> Claim:
    d30, kqe = g("dynamic_30"), g("kinematic_quarter_exact_gravity")
    e_pos = stat(kqe, "object_position_error_max_m", "median")
    d_pos = stat(d30, "object_position_error_max_m", "median")
    r = ratio(e_pos, d_pos)
    return Claim(
        key="gravity_model_is_the_cause",
        kind="comparison",
        text="… but the cause is the gravity model: the kinematic controller with an exact "
        "gravity model (¼ speed, ±30 % elsewhere)",
        report_value="",
        ours=f"{_pos(kqe)} mm; verdicts {verdicts(kqe)}",
        holds=None if e_pos is None or d_pos is None else e_pos <= 2 * d_pos,
        decided_by="median object position max of kinematic_quarter_exact_gravity at most 2× "
        "that of dynamic_30",
        value=r,
        note="(within 2× of the dynamic controller)",
    )


def _force_satisfactory(g) -> Claim:
    kqs = g("kinematic_quarter_30_settled")
    f_q = stat(kqs, "internal_force_error_max_N", "max")
    return Claim(
        key="kinematic_force_satisfactory",
        kind="comparison",
        text="kinematic force response satisfactory (from a settled start)",
        report_value="",
        ours=f"internal force max {seed_range(kqs, 'internal_force_error_max_N')} N; "
        f"verdicts {verdicts(kqs)}",
        holds=None if f_q is None else f_q < 10,
        decided_by="kinematic_quarter_30_settled's internal force error max below 10 N on every seed",
        value=f_q,
        note="(< 10 N every seed)",
    )


def force_speed_ratio(runs: dict) -> float | None:
    """The kinematic controller's internal-force maximum at full speed over that at a
    quarter speed, medians over the seeds, from settled (2 s hold) starts."""
    return ratio(
        stat(runs.get("kinematic_full_30_settled"), "internal_force_error_max_N", "median"),
        stat(runs.get("kinematic_quarter_30_settled"), "internal_force_error_max_N", "median"),
    )


def _deteriorates_with_speed(g, runs) -> Claim:
    kq, kf = g("kinematic_quarter_30"), g("kinematic_full_30")
    kqs, kfs = g("kinematic_quarter_30_settled"), g("kinematic_full_30_settled")
    r = force_speed_ratio(runs)
    return Claim(
        key="kinematic_deteriorates_at_speed",
        kind="comparison",
        text="kinematic deteriorates at high speed",
        report_value="",
        ours=f"settled starts: internal force max full "
        f"{seed_range(kfs, 'internal_force_error_max_N')} N vs ¼ "
        f"{seed_range(kqs, 'internal_force_error_max_N')} N (×{num(r, 1, 2)}); object "
        f"position {_pos(kf)} vs {_pos(kq)} mm; verdicts {verdicts(kfs)} / {verdicts(kqs)}",
        holds=None if r is None else r > 1.5,
        decided_by="median internal force error max at full speed over that at ¼ speed, "
        "settled starts, above 1.5",
        value=r,
    )


def _fast_dynamic_better(g) -> Claim:
    fd, fke = g("fast_dynamic_30"), g("fast_kinematic_exact_gravity")
    fd_hi = stat(fd, "object_position_error_max_m", "max")
    fk_lo = stat(fke, "object_position_error_max_m", "min")
    holds = None if fd_hi is None or fk_lo is None else fk_lo > fd_hi
    orient = "object_orientation_error_max_rad"
    return Claim(
        key="fast_dynamic_tracks_better",
        kind="comparison",
        text="where the dynamics matter (fast scenario) the dynamic controller (±30 %) tracks "
        "better than the kinematic one even with an exact gravity model",
        report_value="",
        ours=f"object position {_pos(fd)} mm vs {_pos(fke)} mm, orientation "
        f"{seed_range(fd, orient, 1e3)} vs {seed_range(fke, orient, 1e3)} mrad",
        holds=holds,
        decided_by="fast_kinematic_exact_gravity's smallest object position max over the seeds "
        "above fast_dynamic_30's largest",
        note="(every seed)" if holds else "",
    )


def comparison_claims(summary: dict) -> list[Claim]:
    """The five comparisons of runs, in the report's order."""
    runs = summary["runs"]
    g = runs.get
    return [
        _kinematic_worse(g),
        _gravity_cause(g),
        _force_satisfactory(g),
        _deteriorates_with_speed(g, runs),
        _fast_dynamic_better(g),
    ]


def claims_of(summary: dict) -> list[Claim]:
    """Every claim of the report against ``summary`` (a ``summary.json``): the limits of
    :data:`REPORT_CLAIMS`, then :func:`comparison_claims`."""
    return [limit_claim(summary, k) for k in REPORT_CLAIMS] + comparison_claims(summary)
