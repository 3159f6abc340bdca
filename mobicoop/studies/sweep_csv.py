"""``results.csv`` of a sweep: one row per case, in grid order, written atomically and
read back with each column's type (:func:`read_results`)."""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Iterable
from pathlib import Path

from ..outputs import write_atomic
from ..record.results import METRIC_KEYS

__all__ = ["CASE_KEYS", "CSV_COLUMNS", "read_results", "write_csv"]

#: The settings of a case, the first columns.
CASE_KEYS = ("controller", "rate_hz", "inertia_error", "seed", "speed")
#: The columns of ``results.csv``: the case's settings, the metrics, the wall time last.
CSV_COLUMNS = CASE_KEYS + tuple(k for k in METRIC_KEYS if k != "wall_time_s") + ("wall_time_s",)


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, dict | list):
        return json.dumps(v)
    if isinstance(v, float) and math.isfinite(v):
        return repr(v)
    return str(v)


def write_csv(path: Path, rows: Iterable[dict]) -> None:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(CSV_COLUMNS)
    for r in rows:
        w.writerow([_cell(r.get(k)) for k in CSV_COLUMNS])
    write_atomic(path, lambda f: f.write(buf.getvalue()))


_TEXT_COLUMNS = (
    "controller",
    "reason",
    "verdict",
    "verdict_reason",
    "stability",
    "load_distribution",
    "settle_s",
)


def _parse_cell(key: str, v: str):
    """One ``results.csv`` cell back to its value: text columns as text, True/False as
    bool, JSON objects and lists (per-joint usages, judgements) as such, "" as None,
    numbers as floats."""
    if key in _TEXT_COLUMNS:
        return v
    if v == "":
        return None
    if v in ("True", "False"):
        return v == "True"
    if v[0] in "{[":
        return json.loads(v)
    try:
        return float(v)
    except ValueError:
        return v


def read_results(path: str | os.PathLike) -> list[dict]:
    """Rows of a ``results.csv`` (numbers as floats, ``stable`` as bool)."""
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                row[k] = _parse_cell(k, v)
            rows.append(row)
    return rows
