"""A non-editable install: build the wheel, install it in a fresh venv, load the system."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_wheel_ships_models_and_loads(tmp_path):
    dist = tmp_path / "dist"
    subprocess.run([sys.executable, "-m", "build", "--wheel", "--no-isolation", "--outdir",
                    str(dist), str(ROOT)], check=True, capture_output=True, timeout=600)
    wheel = next(dist.glob("mobicoop-*.whl"))
    venv = tmp_path / "venv"
    # the venv sees the already installed dependencies (no network), not the checkout
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)],
                   check=True, timeout=300)
    py = venv / "bin" / "python"
    subprocess.run([str(py), "-m", "pip", "install", "-q", "--no-deps", "--force-reinstall",
                    str(wheel)], check=True, capture_output=True, timeout=600)
    code = ("import mobicoop, pathlib; s = mobicoop.load_system(); "
            "p = mobicoop.urdf_path(); assert 'site-packages' in str(p), p; "
            "assert 'venv' in mobicoop.__file__, mobicoop.__file__; "
            "print(s.nv, p.name, mobicoop.paper_scenario_path().is_file())")
    r = subprocess.run([str(py), "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["21", "mobile_dual_puma560.urdf", "True"]
