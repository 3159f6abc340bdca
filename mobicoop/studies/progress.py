"""The progress bar of ``mobicoop paper``: it counts runs (each step of a bisection is one
run) and shows the ETA.

The pool's workers are forked after :data:`TICKS` is made, so each finished run in a
worker puts its count on that queue (:func:`tick`) and a thread of the main process moves
the bar (:func:`drain`). :data:`TICKED` counts the runs this process itself finished.
"""

from __future__ import annotations

import os
import sys
from typing import Any

__all__ = ["bar", "tick", "drain", "TICKED"]

#: The queue of the workers' finished runs (None: no bar shown).
TICKS: Any = None
#: Runs finished in this process (``TICKED[0]``), cached answers counted as theirs.
TICKED = [0]


def bar(total):
    """The paper's progress bar over ``total`` runs, with the ETA; shown on a terminal,
    or with ``MOBICOOP_PROGRESS=1``."""
    from tqdm import tqdm

    return tqdm(
        total=total,
        desc="mobicoop paper",
        unit="run",
        file=sys.stderr,
        disable=not sys.stderr.isatty() and os.environ.get("MOBICOOP_PROGRESS") != "1",
    )


def tick(n: int = 1) -> None:
    """Count ``n`` finished runs (on the bar's queue when there is one)."""
    TICKED[0] += n
    if TICKS is not None:
        try:
            TICKS.put(n)
        except Exception:  # noqa: BLE001 - progress must never stop a run
            pass


def drain(queue, progress) -> None:
    """Move the bar ``progress`` by the workers' ticks until the sentinel None arrives."""
    while True:
        try:
            n = queue.get()
        except (EOFError, OSError, ValueError):
            return
        if n is None:
            return
        progress.update(n)
