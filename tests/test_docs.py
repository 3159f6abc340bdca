"""The API reference builds from the docstrings with warnings as errors, offline."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("sphinx")

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"


@pytest.mark.e2e
def test_api_reference_builds_with_warnings_as_errors(tmp_path):
    # build a copy, so that autosummary's generated pages never land in the repository
    src = tmp_path / "docs"
    shutil.copytree(DOCS, src, ignore=shutil.ignore_patterns("_build", "generated"))
    out = tmp_path / "html"
    env = dict(os.environ, MOBICOOP_SOURCE_ROOT=str(ROOT), MOBICOOP_FAST="1")
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", str(src), str(out)],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-6000:]
    # every public module has a page, and the pages come from this source tree's docstrings
    page = (out / "api" / "generated" / "mobicoop.kernels.grasp.html").read_text(encoding="utf-8")
    assert "internal_basis" in page
    assert (out / "api" / "generated" / "mobicoop.controllers.base.html").is_file()
    # the Markdown pages are shipped beside the HTML
    for name in ("errata.md", "gains.md", "extending.md"):
        assert (out / name).is_file(), name
    # plain-text |x| in docstrings renders as written, not as a substitution
    gains = (out / "api" / "generated" / "mobicoop.controllers.gains.html").read_text(encoding="utf-8")
    assert "|1 - K_i T| &lt; 1" in gains or "|1 - K_i T| < 1" in gains


def test_the_docs_sources_need_no_network():
    conf = (DOCS / "conf.py").read_text(encoding="utf-8")
    assert "sphinx.ext.intersphinx" not in conf  # it would download inventories
    assert "intersphinx_mapping" not in conf


def test_pre_commit_hooks_are_local_ruff():
    """The hooks run the environment's ruff (no hook repository to clone, no network)."""
    yaml = pytest.importorskip("yaml")
    cfg = yaml.safe_load((ROOT / ".pre-commit-config.yaml").read_text(encoding="utf-8"))
    hooks = [h for r in cfg["repos"] for h in r["hooks"]]
    assert [r["repo"] for r in cfg["repos"]] == ["local"]
    assert {h["id"] for h in hooks} == {"ruff-check", "ruff-format"}
    assert all(h["language"] == "system" and h["entry"].startswith("ruff ") for h in hooks)


def test_docstrings_cite_the_errata_in_the_repository():
    """Docstrings cite docs/errata.md by item (NOTES.md is not part of the repository),
    and every cited item exists."""
    import re

    errata = (DOCS / "errata.md").read_text(encoding="utf-8")
    items = {int(n) for n in re.findall(r"^### (\d+)\. ", errata, flags=re.MULTILINE)}
    assert items == set(range(1, max(items) + 1)), "errata items are numbered 1..n"
    stale, missing = [], []
    for path in sorted((ROOT / "mobicoop").rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        for k, line in enumerate(text.splitlines(), start=1):
            if "NOTES" in line:
                stale.append(f"{path.relative_to(ROOT)}:{k}")
        for n in re.findall(r"errata\.md``?,? items? (\d+)", text):
            if int(n) not in items:
                missing.append(f"{path.relative_to(ROOT)}: item {n}")
    assert not stale, f"docstrings cite NOTES.md (not in the repository): {stale}"
    assert not missing, f"docstrings cite errata items that do not exist: {missing}"


def test_gains_page_numbers_are_the_packages():
    """docs/gains.md quotes only numbers that follow from the default gains and the paper
    system (computed here); measured limits live in the report `mobicoop paper` writes."""
    import re

    import numpy as np
    import pinocchio as pin

    from mobicoop.controllers.gains import DynamicGains
    from mobicoop.model.model_errors import perturbed_model
    from mobicoop.scenario import default_system

    text = (DOCS / "gains.md").read_text(encoding="utf-8")
    g = DynamicGains()
    ki_half = g.integral / 2.0
    kv = 2.0 * g.object_zeta * g.object_omega
    system = default_system()
    lam = 0.0
    for seed in range(5):  # the paper's seeds
        model = perturbed_model(system, 0.3, seed)[0]
        Mt = pin.crba(system.model, system.model.createData(), system.q0)
        Mm = pin.crba(model, model.createData(), system.q0)
        Mt, Mm = (np.triu(M) + np.triu(M, 1).T for M in (Mt, Mm))
        lam = max(lam, float(np.max(np.linalg.eigvals(np.linalg.solve(Mt, Mm)).real)))
    assert lam <= 1.3 + 1e-9  # the bound the page states
    assert f"K_i / 2 = {ki_half:g} Hz" in text
    assert f"max({ki_half:g} Hz, {kv * 1.3 / 2:g} Hz)" in text
    assert f"K_v = 2 ζ ω_n = {kv:g} s⁻¹" in text
    assert f"ω_n T = {g.object_omega / 1000:g}" in text
    # no measured limit of a run is copied into the page (three-digit rates in Hz other
    # than the report's own claims and the 1 kHz rate)
    rates = {int(x) for x in re.findall(r"\b(\d{2,3}) Hz", text)}
    assert rates <= {120, 200, 25, 26}, rates
