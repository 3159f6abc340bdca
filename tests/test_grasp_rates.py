"""The lowest-ok-rate search of the grasp comparison's cells (studies/grasp_rates.py)
through the paper's bisection."""

import pytest

from mobicoop.exceptions import ConfigurationError
from mobicoop.studies.grasp_rates import (
    MIN_RATE_CELLS,
    cell_metrics,
    collect_searches,
    min_rate_entry,
    min_rate_table,
    submit_searches,
    worst_seed,
)
from mobicoop.studies.paper import PaperPlan, bisect_limit


def test_worst_seed_prefers_not_ok_then_the_largest_error():
    runs = {
        0: {"verdict": "ok", "object_position_error_max_m": 3e-3},
        1: {"verdict": "ok", "object_position_error_max_m": 5e-3},
        2: {"verdict": "oscillatory", "object_position_error_max_m": 1e-3},
        3: {"skipped": "ConfigurationError: ..."},
    }
    assert worst_seed(runs) == 2
    del runs[2]
    assert worst_seed(runs) == 1
    assert (
        worst_seed(
            {
                4: {"verdict": "ok", "object_position_error_max_m": 1e-3},
                3: dict(runs[0], object_position_error_max_m=1e-3),
            }
        )
        == 3
    )
    assert worst_seed({3: runs[3]}) is None and worst_seed({}) is None


def test_unknown_cell_is_refused():
    with pytest.raises(ConfigurationError, match="'impedance/soft'.*valid"):
        cell_metrics("impedance/soft", 1000.0, 0.01, 0)


class _Now:  # a pool that runs at once (the paper submits to its process pool)
    def submit(self, fn, *args):
        class F:
            value = fn(*args)

            def result(self):
                return self.value

        return F()


def _direct(cache, fn, *args):
    return fn(*args)


@pytest.mark.e2e  # about ten short simulations
def test_a_cell_unstable_at_the_top_is_none_up_to_it_and_an_ok_cell_gets_a_rate():
    plan = PaperPlan(duration_s=0.6, rate_range=(100.0, 1000.0), rate_resolution=300.0)
    per_run = {
        "dynamic_30_compliant": {0: {"verdict": "unstable", "object_position_error_max_m": 0.1}},
        "impedance_30": {0: {"verdict": "ok", "object_position_error_max_m": 1e-3}},
    }
    futs = submit_searches(_Now(), _direct, None, bisect_limit, plan, per_run, {})
    assert futs["kinematic/rigid"] == (None, None, None)  # no 1 kHz runs: no seed, no search
    out = collect_searches(futs)
    assert set(out) == set(MIN_RATE_CELLS)
    dc = out["dynamic/compliant"]  # the default pads: the grasp gap passes 0.1 m|rad at 1 kHz
    assert dc["seed"] == 0 and dc["min_rate_hz"] is None and dc["none_up_to_hz"] == 1000.0
    assert dc["resolution_hz"] == 300.0
    imp = out["impedance/rigid"]
    assert imp["min_rate_hz"] is not None and 100.0 <= imp["min_rate_hz"] <= 1000.0
    assert imp["none_up_to_hz"] is None
    # its bisection: ok at the found rate, not ok (or the range's end) below, within the resolution
    nb = imp["not_ok_neighbour_hz"]
    assert imp["min_rate_hz"] == 100.0 or imp["min_rate_hz"] - nb <= 300.0
    assert cell_metrics("impedance/rigid", imp["min_rate_hz"], 0.6, 0)["verdict"] == "ok"
    text = "\n".join(min_rate_table({"min_ok_rate": out}))
    assert "| dynamic | compliant | 0 | none up to 1000 Hz |" in text
    assert f"| impedance | rigid | 0 | {imp['min_rate_hz']:g} Hz" in text
    assert "| kinematic | rigid | None | not searched |" in text


def test_the_dynamic_rigid_cell_reuses_the_paper_limit():
    class Done:
        def result(self):
            return {
                "ok": {
                    "search_range": [10.0, 1000.0],
                    "value": 120.0,
                    "unstable_neighbour": 118.0,
                    "evaluated": [{}, {}, {}],
                    "resolution": 2.0,
                }
            }

    per_run = {"dynamic_30": {1: {"verdict": "ok", "object_position_error_max_m": 2e-3}}}
    futs = submit_searches(None, None, None, None, PaperPlan(), per_run, {("dynamic_min_rate_hz", 1): Done()})
    e = collect_searches({"dynamic/rigid": futs["dynamic/rigid"]})["dynamic/rigid"]
    assert e["seed"] == 1 and e["min_rate_hz"] == 120.0 and e["runs"] == 3
    assert "dynamic_min_rate_hz" in e["search"]
    assert min_rate_entry("impedance/rigid", None, None)["min_rate_hz"] is None


def test_table_of_old_or_damaged_summaries():
    assert min_rate_table(None) == [] and min_rate_table({}) == [] and min_rate_table([1]) == []
    assert min_rate_table({"min_ok_rate": "x"}) == []
    damaged = {"a": 3, "b": {"controller": "x", "grasp": "y", "min_rate_hz": "fast", "decided_by": [1]}}
    rows = min_rate_table({"min_ok_rate": damaged})
    assert rows[-1].startswith("| x | y | None | not searched |") and len(rows) == 5
