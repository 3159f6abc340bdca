"""The report's claims as data (mobicoop.studies.claims) and report.md rendered from a
summary.json alone (mobicoop.studies.report, ``mobicoop paper --render-only``), on small
summaries built here: each claim pushed to its boundary and past it, runs missing, a
stale ``claims`` list, bad summary files, a folder another paper run holds."""

from __future__ import annotations

import copy
import json

import pytest

from mobicoop import cli
from mobicoop.exceptions import ConfigurationError, MobicoopError
from mobicoop.studies.claims import REPORT_CLAIMS, Claim, claims_of, comparison_claims, limit_claim
from mobicoop.studies.report import PAPER_LOCK, render_report, render_report_folder


def _run(pos_m=(0.001, 0.002), force_n=(1.0, 2.0), verdict="ok") -> dict:
    """One run of summary["runs"]: two seeds, object position and internal force maxima."""
    lo, hi = pos_m
    flo, fhi = force_n
    return {
        "verdict": verdict,
        "object_position_error_max_m": lo,
        "internal_force_error_max_N": flo,
        "seeds": [0, 1],
        "settle_s": 0.2,
        "by_seed": {
            "verdict": {"per_seed": [verdict, verdict], "worst": verdict},
            "object_position_error_max_m": {"min": lo, "median": 0.5 * (lo + hi), "max": hi},
            "object_orientation_error_max_rad": {"min": 0.01, "median": 0.015, "max": 0.02},
            "internal_force_error_max_N": {"min": flo, "median": 0.5 * (flo + fhi), "max": fhi},
        },
    }


def _search(value, unit, neighbour, verdict="oscillatory") -> dict:
    return {
        "value": value,
        "unit": unit,
        "exhausted": value is None,
        "unstable_neighbour": neighbour,
        "by_seed": {"values": [value, value], "min": value, "median": value, "max": value},
        "decided_by": None
        if neighbour is None
        else {"value": neighbour, "verdict": verdict, "stability": verdict, "reason": "rings at 40 Hz"},
        "seed": 1,
    }


def summary(dyn_rate=100.0, kin_rate=180.0, err=0.8) -> dict:
    """A summary.json of the shape ``mobicoop paper`` writes, with the numbers given."""
    runs = {
        "dynamic_30": _run((0.001, 0.002)),
        "kinematic_quarter_30": _run((0.010, 0.020)),
        "kinematic_full_30": _run((0.011, 0.021), (20.0, 30.0)),
        "kinematic_quarter_30_settled": _run((0.010, 0.020), (2.0, 4.0)),
        "kinematic_full_30_settled": _run((0.011, 0.021), (8.0, 12.0)),
        "kinematic_quarter_exact_gravity": _run((0.0015, 0.0025)),
        "fast_dynamic_30": _run((0.003, 0.004)),
        "fast_kinematic_exact_gravity": _run((0.005, 0.009)),
    }
    return {
        "runs": runs,
        "runs_skipped": {},
        "limits": {
            "dynamic_max_inertia_error": err,
            "dynamic_min_rate_hz": dyn_rate,
            "kinematic_min_rate_hz": kin_rate,
            "search": {
                "dynamic_max_inertia_error": _search(err, "-", 0.85, "unstable"),
                "dynamic_min_rate_hz": _search(dyn_rate, "Hz", 98.0),
                "kinematic_min_rate_hz": _search(kin_rate, "Hz", 178.0),
            },
            "predicted": {"dynamic_min_rate_hz": 90.0, "dynamic_rho_min_rate_hz": 70.0},
        },
        "limits_bounded": {"dynamic_min_rate_hz": 60.0},
        "fast": True,
        "plan": {"seeds": [0, 1]},
        "wall_time_s": 12.5,
    }


def _claim(s: dict, key: str) -> Claim:
    return next(c for c in claims_of(s) if c.key == key)


@pytest.mark.parametrize(
    ("key", "ok", "not_ok"),
    [
        ("dynamic_min_rate_hz", 120.0, 122.0),  # "<= 120 Hz": the report's number itself holds
        ("kinematic_min_rate_hz", 200.0, 202.0),
        ("dynamic_max_inertia_error", 0.5, 0.45),  # ">= 0.5"
    ],
)
def test_a_limit_claim_holds_up_to_the_reports_number_and_not_past_it(key, ok, not_ok):
    s = summary()
    s["limits"][key] = ok
    assert limit_claim(s, key).holds is True
    s["limits"][key] = not_ok
    c = limit_claim(s, key)
    assert c.holds is False and c.value == not_ok
    assert c.report_value.startswith(REPORT_CLAIMS[key][1])


def test_a_limit_the_search_did_not_find_does_not_hold_and_says_why():
    s = summary()
    s["limits"]["dynamic_min_rate_hz"] = None
    s["limits"]["search"]["dynamic_min_rate_hz"] = _search(None, "Hz", 1000.0, "unstable")
    c = limit_claim(s, "dynamic_min_rate_hz")
    assert c.holds is False and c.value is None
    assert c.ours.startswith("none in range (search range exhausted)")
    assert c.decided_by == "unstable at 1000 Hz: rings at 40 Hz"


def test_a_limit_claim_states_the_hold_the_bound_the_prediction_and_the_neighbour():
    s = summary()
    s["limits"]["confirmed"] = {
        "dynamic_min_rate_hz": {"seed": 1, "duration_s": 2.0, "confirmed": False, "value": 140.0}
    }
    s["limits"]["dynamic_min_rate_hz"] = 140.0  # the hold moved the limit up
    c = limit_claim(s, "dynamic_min_rate_hz")
    assert c.holds is False
    assert "held 2 s (seed 1): confirmed at 140 Hz" in c.ours
    assert c.bounded == "60 Hz" and c.predicted == "90 / 70 Hz"
    assert c.decided_by == "oscillatory at 98 Hz: rings at 40 Hz"
    assert limit_claim(s, "kinematic_min_rate_hz").predicted == "—"  # not predicted


def test_the_kinematic_controller_tracks_worse_only_when_every_seed_says_so():
    s = summary()
    assert _claim(s, "kinematic_larger_linear_errors").holds_text() == "yes (every seed)"
    s["runs"]["kinematic_quarter_30"] = _run((0.0015, 0.010))  # ranges overlap
    c = _claim(s, "kinematic_larger_linear_errors")
    assert (c.holds, c.holds_text()) == (False, "no (the seed ranges overlap)")
    s["runs"]["kinematic_quarter_30"] = _run((0.0001, 0.0005))  # below on every seed
    assert _claim(s, "kinematic_larger_linear_errors").holds_text() == "no (every seed)"
    del s["runs"]["kinematic_quarter_30"]
    c = _claim(s, "kinematic_larger_linear_errors")
    assert c.holds is None and c.holds_text() == "n/a"


def test_the_comparison_thresholds_at_and_past_their_boundary():
    s = summary()
    # gravity model: median 2 mm vs 1.5 mm (within 2x) -> yes; 3.1 mm -> no
    assert _claim(s, "gravity_model_is_the_cause").holds is True
    s["runs"]["kinematic_quarter_exact_gravity"] = _run((0.0030, 0.0032))
    c = _claim(s, "gravity_model_is_the_cause")
    assert c.holds is False and c.value == pytest.approx(0.0031 / 0.0015)
    # force response: worst seed 4 N < 10 N -> yes; 10 N itself -> no
    assert _claim(s, "kinematic_force_satisfactory").holds is True
    s["runs"]["kinematic_quarter_30_settled"] = _run(force_n=(2.0, 10.0))
    assert _claim(s, "kinematic_force_satisfactory").holds is False
    # speed: settled medians 10 N / 3 N > 1.5 -> yes; 4.5 N / 3 N = 1.5 itself -> no
    s = summary()
    c = _claim(s, "kinematic_deteriorates_at_speed")
    assert c.holds is True and c.value == pytest.approx(10.0 / 3.0)
    s["runs"]["kinematic_full_30_settled"] = _run(force_n=(3.0, 6.0))
    c = _claim(s, "kinematic_deteriorates_at_speed")
    assert c.holds is False and c.value == pytest.approx(1.5)
    # fast scenario: kinematic's best seed above dynamic's worst -> yes; overlap -> no
    assert _claim(s, "fast_dynamic_tracks_better").holds_text() == "yes (every seed)"
    s["runs"]["fast_kinematic_exact_gravity"] = _run((0.0035, 0.009))
    assert _claim(s, "fast_dynamic_tracks_better").holds_text() == "no"


def test_claims_are_json_values_and_every_claim_is_there():
    cs = claims_of(summary())
    assert [c.key for c in cs[:3]] == list(REPORT_CLAIMS)
    assert len(cs) == 3 + len(comparison_claims(summary()))
    back = json.loads(json.dumps([c.as_dict() for c in cs], allow_nan=False))
    assert [Claim(**d) for d in back] == cs
    with pytest.raises(AttributeError):
        cs[0].holds = True  # type: ignore[misc]


def test_the_report_is_rendered_from_the_numbers_not_from_stored_claims():
    s = summary()
    text = render_report(s)
    stale = copy.deepcopy(s)
    stale["claims"] = [dict(c.as_dict(), holds=not c.holds, ours="forged") for c in claims_of(s)]
    assert render_report(stale) == text
    assert "| stable down to 120 Hz (with ±30 % errors) | <= 120 Hz | 100 Hz (not ok at 98)" in text
    s["limits"]["dynamic_min_rate_hz"] = 130.0
    row = next(line for line in render_report(s).splitlines() if line.startswith("| stable down to 120 Hz"))
    assert row.endswith("| no |")


def _write(folder, obj) -> None:
    (folder / "summary.json").write_text(obj if isinstance(obj, str) else json.dumps(obj))


def test_render_only_rewrites_report_md_from_summary_json(tmp_path, capsys):
    s = summary()
    _write(tmp_path, s)
    (tmp_path / "report.md").write_text("old")
    assert cli.main(["paper", "--render-only", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "report.md").read_text() == render_report(s)
    assert "report.md" in capsys.readouterr().out
    assert render_report_folder(tmp_path) == tmp_path / "report.md"


@pytest.mark.parametrize(
    ("content", "needle"),
    [
        (None, "does not exist"),
        ("{not json", "is not JSON"),
        ("[1, 2]", "not a JSON object"),
        ('{"runs": {}}', "no limits, fast, wall_time_s"),
        ('{"runs": {}, "limits": {}, "fast": true, "wall_time_s": 1}', "lacks what the report needs"),
    ],
)
def test_render_only_refuses_a_bad_summary_in_one_line(tmp_path, capsys, content, needle):
    if content is not None:
        _write(tmp_path, content)
    assert cli.main(["paper", "--render-only", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("mobicoop: error: ") and needle in err and err.count("\n") == 1
    assert not (tmp_path / "report.md").exists()
    with pytest.raises(ConfigurationError, match="summary file"):
        render_report_folder(tmp_path)


def test_render_only_refuses_fast_and_a_folder_a_paper_run_holds(tmp_path, capsys):
    from mobicoop.outputs import lock_folder

    _write(tmp_path, summary())
    assert cli.main(["paper", "--render-only", "--fast", "--out", str(tmp_path)]) == 2
    assert "--render-only" in capsys.readouterr().err
    fd = lock_folder(tmp_path, PAPER_LOCK, "held")
    try:
        with pytest.raises(MobicoopError, match="is writing into"):
            render_report_folder(tmp_path)
    finally:
        import os

        os.close(fd)
    assert not (tmp_path / "report.md").exists()
