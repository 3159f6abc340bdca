"""A non-editable install on a fresh machine: build the wheel, install it *with* its
dependencies into an isolated venv (no system site-packages) and run the main job from
outside the source tree."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.e2e
def test_wheel_installs_with_its_dependencies_and_runs_paper(tmp_path):
    dist = tmp_path / "dist"
    subprocess.run(
        [sys.executable, "-m", "build", "--wheel", "--no-isolation", "--outdir", str(dist), str(ROOT)],
        check=True,
        capture_output=True,
        timeout=600,
    )
    wheel = next(dist.glob("mobicoop-*.whl"))
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=300)
    py = venv / "bin" / "python"
    r = subprocess.run(
        [str(py), "-m", "pip", "install", "-q", str(wheel)], capture_output=True, text=True, timeout=1200
    )
    assert r.returncode == 0, r.stderr[-2000:]
    work = tmp_path / "elsewhere"
    work.mkdir()
    code = (
        "import mobicoop, pathlib; s = mobicoop.load_system(); "
        "p = mobicoop.urdf_path(); assert 'site-packages' in str(p), p; "
        "assert 'venv' in mobicoop.__file__, mobicoop.__file__; "
        "print(s.nv, p.name, mobicoop.paper_scenario_path().is_file())"
    )
    r = subprocess.run([str(py), "-c", code], capture_output=True, text=True, cwd=work, timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["21", "mobile_dual_puma560.urdf", "True"]
    exe = venv / "bin" / "mobicoop"
    r = subprocess.run(
        [str(exe), "paper", "--fast", "--out", "out"], capture_output=True, text=True, cwd=work, timeout=1800
    )
    assert r.returncode == 0, r.stderr[-3000:]
    summary = json.loads((work / "out" / "summary.json").read_text())
    assert summary["fast"] is True and "dynamic_30" in summary["runs"]
    for name in ("report.md", "fig4_dynamic_errors.png", "animation.html"):
        assert (work / "out" / name).stat().st_size > 0, name
