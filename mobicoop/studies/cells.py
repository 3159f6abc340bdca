"""Table cells of ``report.md``: numbers, per-seed ranges and verdict counts in words.

Every cell reads one run of ``summary.json["runs"]`` (a dict with the seed-0 metrics at
its top level and ``by_seed``: min / median / max over the seeds, the verdicts per seed)
and gives the text the report prints; a missing run or metric prints :data:`NA`.
"""

from __future__ import annotations

import math

__all__ = ["NA", "fmt", "num", "seed_range", "verdicts", "stat", "ratio", "yes_no"]

#: The cell of a value that is absent or not a finite number.
NA = "n/a"


def fmt(x, unit: str = "") -> str:
    """A limit with its unit; None is a search that found none in its range."""
    if x is None:
        return "none in range"
    return f"{x:g}{unit}"


def num(x, scale: float = 1.0, digits: int = 3) -> str:
    """``scale * x`` to ``digits`` significant digits; :data:`NA` unless a finite number."""
    if x is None or isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
        return NA
    return f"{scale * x:.{digits}g}"


def seed_range(run: dict | None, key: str, scale: float = 1.0, digits: int = 3) -> str:
    """'median (min–max)' over the seeds, the single value when they agree, n/a if absent;
    a boolean metric is "yes", "no" or "some seeds"."""
    if not run or "skipped" in run:
        return NA
    b = (run.get("by_seed") or {}).get(key)
    if not b:
        return num(run.get(key), scale, digits)
    if isinstance(b.get("min"), bool):
        return "yes" if b["min"] else ("no" if not b["max"] else "some seeds")
    lo, med, hi = (num(b[k], scale, digits) for k in ("min", "median", "max"))
    return med if lo == hi else f"{med} ({lo}–{hi})"


def verdicts(run: dict | None) -> str:
    """The verdicts over the seeds with their counts ("ok ×4, growing ×1")."""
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


def stat(run: dict | None, key: str, which: str = "max"):
    """One statistic over the seeds ("min", "median", "max"), or the value, of a metric;
    None if absent or not a number."""
    if not run or "skipped" in run:
        return None
    b = (run.get("by_seed") or {}).get(key)
    v = b.get(which) if b else run.get(key)
    return v if isinstance(v, int | float) and not isinstance(v, bool) else None


def ratio(a, b):
    """a / b, None when either is absent or b is 0."""
    return None if a is None or b is None or b == 0 else a / b


def yes_no(x) -> str:
    """The word for ``x``: "yes", "no", or :data:`NA` for None."""
    return NA if x is None else ("yes" if x else "no")
