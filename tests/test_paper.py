"""``mobicoop paper`` end to end in its short mode: valid files, limits that satisfy the
report's claims and are real boundaries."""

import json
import re
import subprocess
import sys

import pytest

from mobicoop.record.results import METRIC_KEYS
from mobicoop.record.verdict import STABILITIES, VERDICTS


@pytest.fixture(scope="module")
def paper_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    r = subprocess.run(
        [sys.executable, "-m", "mobicoop", "paper", "--out", str(out), "--fast"],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    return out


@pytest.mark.e2e
def test_files_written(paper_out):
    import matplotlib.image as mpimg

    for name in (
        "fig3_trajectories.png",
        "fig4_dynamic_errors.png",
        "fig5_kinematic_errors.png",
        "stability_map.png",
    ):
        img = mpimg.imread(paper_out / name)
        assert img.shape[0] > 300 and img.shape[1] > 400
        assert img[..., :3].std() > 0.05  # a real figure, not a blank page
    html = (paper_out / "animation.html").read_text()
    assert "<html" in html.lower() and not re.search(r"<script[^>]+src=[\"']https?://", html)
    report = (paper_out / "report.md").read_text()
    for name in ("fig4_dynamic_errors.png", "stability_map.png", "animation.html"):
        assert name in report


@pytest.mark.e2e
def test_summary_runs_and_limits(paper_out):
    s = json.loads((paper_out / "summary.json").read_text())
    assert set(s["runs"]) >= {
        "dynamic_30",
        "kinematic_quarter_30",
        "dynamic_30_cold",
        "kinematic_quarter_30_cold",
        "fast_dynamic_30",
        "fast_kinematic_30",
    }
    seeds = s["plan"]["seeds"]
    assert len(seeds) >= 2  # 5 in the full plan
    for name, m in s["runs"].items():
        if "skipped" in m:
            continue
        assert set(METRIC_KEYS) <= set(m)
        assert m["verdict"] in VERDICTS and m["stability"] in STABILITIES
        assert m["seeds"] == seeds, name
        assert len(m["by_seed"]["verdict"]["per_seed"]) == len(seeds)
        b = m["by_seed"].get("object_position_error_max_m")
        if b is None:  # no seed logged an instant: each diverged while settling
            assert m["object_position_error_max_m"] is None and m["stable"] is False, name
            assert m["failed_while_settling"] is True, name
            continue
        assert b["min"] <= b["median"] <= b["max"]
    assert s["runs"]["dynamic_30_cold"]["settle_s"] == 0.0
    lim = s["limits"]
    assert set(lim["predicted"]) >= {"dynamic_min_rate_hz", "kinematic_min_rate_hz"}
    for c in ("dynamic", "kinematic"):  # the spectral-radius boundary is below the damped one
        rho, damped = lim["predicted"][f"{c}_rho_min_rate_hz"], lim["predicted"][f"{c}_min_rate_hz"]
        assert rho is not None and damped is not None and rho <= damped
        assert all(d["load_distribution"] == "equal" for d in lim["predicted"]["detail"][c])
    # every lowest-ok rate went through a long hold at the worst seed
    for key in ("dynamic_min_rate_hz", "kinematic_min_rate_hz"):
        conf = lim["confirmed"][key]
        assert conf["value"] == lim[key] and conf["duration_s"] >= s["plan"]["hold_s"]
        assert conf["seed"] == lim["search"][key]["seed"]
        assert all(t["verdict"] != "ok" for t in conf["tried"][:-1])
        if conf["tried"]:
            assert conf["tried"][-1]["verdict"] == "ok" and conf["tried"][-1]["rate_hz"] == lim[key]
    assert set(s["limits_bounded"]) >= set(lim["search"])
    assert lim["dynamic_max_inertia_error"] >= 0.5
    assert lim["dynamic_min_rate_hz"] <= 120.0
    assert lim["kinematic_min_rate_hz"] <= 200.0
    for key in ("dynamic_max_inertia_error", "dynamic_min_rate_hz", "kinematic_min_rate_hz"):
        info = lim["search"][key]
        assert {"search_range", "resolution", "exhausted"} <= set(info)
        pts = {e["value"]: e["ok"] for e in info["evaluated"]}
        assert pts[info["value"]] is True  # the bisection's limit was run and was ok
        if info["decided_by"] is not None:
            assert info["decided_by"]["verdict"] != "ok" and info["decided_by"]["reason"]
        assert info["seeds"] == seeds and len(info["by_seed"]["values"]) == len(seeds)
        bounded = s["limits_bounded"]
        assert bounded["search"][key]["criterion"] != info["criterion"]
        if info["exhausted"]:
            assert info["value"] in info["search_range"]  # stable at the end of the range
        else:
            u = info["unstable_neighbour"]
            assert pts[u] is False and abs(u - info["value"]) <= info["resolution"]
    report = (paper_out / "report.md").read_text()
    assert "Settle: the default of mobicoop.scenario.default_settle_s" in report
    assert "decided by" in report and "ρ < 1" in report


@pytest.mark.e2e
def test_report_and_claims_follow_from_summary_json(paper_out, tmp_path):
    """report.md is what summary.json renders to; summary["claims"] are the claims of its
    own numbers; a copy of summary.json re-renders the same report without running."""
    import shutil

    from mobicoop.studies.claims import REPORT_CLAIMS, claims_of
    from mobicoop.studies.report import render_report

    s = json.loads((paper_out / "summary.json").read_text())
    report = (paper_out / "report.md").read_text()
    assert render_report(s) == report
    assert s["claims"] == [c.as_dict() for c in claims_of(s)]
    for c in s["claims"][: len(REPORT_CLAIMS)]:
        _text, op, val = REPORT_CLAIMS[c["key"]]
        ours = s["limits"][c["key"]]
        assert c["value"] == ours and c["holds"] == (ours >= val if op == ">=" else ours <= val)
    shutil.copy(paper_out / "summary.json", tmp_path / "summary.json")
    r = subprocess.run(
        [sys.executable, "-m", "mobicoop", "paper", "--render-only", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "report.md").read_text() == report


def test_paper_bad_output(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    r = subprocess.run(
        [sys.executable, "-m", "mobicoop", "paper", "--out", str(f), "--fast"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2 and "not a folder" in r.stderr and "Traceback" not in r.stderr
