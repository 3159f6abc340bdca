"""The long hold that confirms a lowest-ok rate (mobicoop.studies.limits.confirm_limit)
runs no more than the paper's progress bar counts for it (confirm_runs), and none when a
bisection run already lasted the hold."""

from __future__ import annotations

from dataclasses import replace

from mobicoop.studies.limits import confirm_limit, confirm_runs
from mobicoop.studies.paper import PaperPlan
from mobicoop.studies.progress import TICKED


def test_a_long_hold_runs_within_the_bars_count():
    plan = replace(PaperPlan.fast(), duration_s=0.05, hold_s=0.3, confirm_steps=1)
    assert confirm_runs("dynamic_min_rate_hz", plan) == 2
    start = TICKED[0]
    out = confirm_limit("dynamic_min_rate_hz", 1000.0, 0, plan)
    ran = TICKED[0] - start
    assert ran == len(out["tried"]) and 1 <= ran <= confirm_runs("dynamic_min_rate_hz", plan)
    assert out["tried"][0]["rate_hz"] == 1000.0 and out["duration_s"] == 0.3


def test_a_bisection_run_as_long_as_the_hold_is_its_own_hold():
    plan = replace(PaperPlan.fast(), duration_s=0.3, hold_s=0.3)
    assert confirm_runs("kinematic_min_rate_hz", plan) == 0
    start = TICKED[0]
    out = confirm_limit("kinematic_min_rate_hz", 200.0, 0, plan)
    assert TICKED[0] == start and out["tried"] == []
    assert out["confirmed"] is True and out["value"] == 200.0
    # no rate found: nothing to hold, nothing run
    assert confirm_limit("kinematic_min_rate_hz", None, 0, plan)["value"] is None
    assert TICKED[0] == start


def test_a_finished_bisection_gives_back_the_runs_it_did_not_need():
    """The paper's bar: a search's estimate is the most runs it can take; when it ends
    (its future done) the runs it did not take leave the total, an error leaves it."""
    from concurrent.futures import Future

    from mobicoop.studies import paper, progress

    bar = progress.bar(100)
    done: Future = Future()
    evaluated = [{"value": x} for x in (0.5, 0.95, 0.725)]
    done.set_result({"ok": {"evaluated": evaluated}, "bounded": {"evaluated": evaluated[:2]}})
    done.add_done_callback(lambda f: paper._bisection_done(bar, 8, f))
    assert bar.total == 100 - (8 - 3)
    failed: Future = Future()
    failed.set_exception(RuntimeError("worker died"))
    paper._bisection_done(bar, 8, failed)
    assert bar.total == 95
    bar.close()
