"""Meshcat visualisation: the offline HTML export rendered in headless Chromium, the live viewer.

The browser tests need Debian's ``chromium`` (``.ci/run`` installs it); without it they
fail, they are not skipped. They drive one headless Chromium over the DevTools pipe
(``tests/browser.py``) in real time: the one-shot ``--screenshot --virtual-time-budget``
hung twice in a row in one CI run under load.
"""

from __future__ import annotations

import base64
import re
import subprocess
import sys
import urllib.request
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from browser import Browser, chromium_path

import mobicoop
from mobicoop import visualization as viz  # importable without meshcat (imported lazily)
from mobicoop.controllers import Controller
from mobicoop.exceptions import ConfigurationError, MissingExtraError

pytestmark = pytest.mark.filterwarnings(
    "ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning"
)  # inside meshcat 0.3.2

ALLOWED_URLS = {"http://www.w3.org/1999/xhtml"}  # an XML namespace string in meshcat's script


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    """One headless Chromium for this file's page tests, driven over the DevTools pipe."""
    exe = chromium_path()
    if exe is None:
        pytest.fail(
            "headless Chromium is needed to render the exported HTML and was not found "
            "($MOBICOOP_CHROMIUM, else `chromium` on PATH, else /usr/bin/chromium): install "
            "Debian's chromium (apt-get install chromium; .ci/run does it)"
        )
    with Browser(exe, tmp_path_factory.mktemp("chromium") / "profile") as b:
        yield b


def _changed(a: np.ndarray, b: np.ndarray, tol: float = 0.1) -> float:
    """Fraction of pixels whose colour differs by more than ``tol`` in some channel."""
    return float(np.mean(np.abs(a - b).max(axis=-1) > tol))


def _orange(img: np.ndarray) -> int:
    """Pixels of the PUMA links' orange (URDF rgba 0.95 0.55 0.1, lit)."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return int(np.sum((r > 0.6) & (g > 0.25) & (g < 0.75) & (b < 0.3) & (r - b > 0.45)))


def _commands(html: str) -> list[dict]:
    """The meshcat commands embedded in a static page (msgpack in base64 data: URLs)."""
    import umsgpack  # a dependency of meshcat

    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([^"]*)"\)', html)
    return [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]


def _empty_scene(path: Path) -> Path:
    """meshcat's own static page of an empty scene (the reference 'nothing drawn')."""
    import meshcat

    vis = meshcat.Visualizer(window=viz._OfflineWindow())
    path.write_text(vis.static_html(), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def short_run():
    """The brief's short run: paper scenario, dynamic controller, 0.5 s."""
    return mobicoop.run_scenario(duration_s=0.5)


@pytest.fixture(scope="module")
def moving_run():
    """0.5 s of the paper scenario at 10x speed: the platform drives about 0.47 m, turns 0.25 rad."""
    r = mobicoop.run_scenario(duration_s=0.5, speed=10)
    assert r.stable
    assert np.hypot(*r.platform_pose[-1, :2]) > 0.3
    return r


@pytest.fixture(scope="module")
def pages(tmp_path_factory, short_run, moving_run):
    d = tmp_path_factory.mktemp("html")
    out = {
        "empty": _empty_scene(d / "empty.html"),
        "short": viz.export_html(short_run, d / "short.html"),
        # played at 1/10 speed: a 5 s clip, so two screenshots seconds apart differ
        "slow": viz.export_html(moving_run, d / "slow.html", speed=0.1),
    }
    return d, out


@pytest.mark.e2e
def test_export_is_self_contained_and_offline(pages, short_run, system):
    d, p = pages
    html = p["short"].read_text(encoding="utf-8")
    urls = set(re.findall(r"https?://[^\s\"'<>)\\]+", html))
    assert urls <= ALLOWED_URLS, f"network URLs in the page: {sorted(urls - ALLOWED_URLS)[:5]}"
    assert not re.search(r"<script[^>]*\bsrc\s*=", html, re.I), "external <script src=...>"
    assert not re.search(r"<link[^>]*\bhref\s*=", html, re.I), "external <link href=...>"
    fetched = re.findall(r'fetch\("([^"]*)"', html)
    assert fetched and all(u.startswith("data:") for u in fetched)
    assert "<title>mobicoop run (controller=dynamic" in html
    # no temp file left next to it (written atomically)
    assert sorted(x.name for x in d.iterdir() if x.name.startswith(".")) == []

    cmds = _commands(html)
    anims = [c for c in cmds if c["type"] == "set_animation"]
    assert len(anims) == 1 and anims[0]["options"]["play"] is True
    clips = {a["path"]: a["clip"] for a in anims[0]["animations"]}
    nvis = len(
        pin.buildGeomFromUrdfString(system.model, system.urdf, pin.GeometryType.VISUAL).geometryObjects
    )
    robot = [k for k in clips if k.startswith("/meshcat/mobicoop/visuals/")]
    assert len(robot) == nvis == 34
    for name in (
        "object_actual",
        "object_desired",
        "platform_desired",
        "force1_shaft",
        "force2_head",
        "moment1_shaft",
        "moment2_head",
    ):
        assert f"/meshcat/overlays/{name}" in clips
    objects = {c["path"] for c in cmds if c["type"] == "set_object"}
    assert {"/meshcat/overlays/platform_path_desired", "/meshcat/overlays/platform_path_actual"} <= objects
    # 0.5 s at 30 fps: 16 frames (0 .. 15 / 30 s), real time
    keys = clips["/meshcat/mobicoop/visuals/object_0"]["tracks"][0]["keys"]
    assert len(keys) == 16 and keys[-1]["time"] == pytest.approx(short_run.t[-1] * 30, abs=1e-6)
    # the object keyframes follow the logged object pose (visual origin = joint origin)
    pos = next(t for t in clips["/meshcat/overlays/object_actual"]["tracks"] if t["name"] == ".position")
    np.testing.assert_allclose(pos["keys"][-1]["value"], short_run.object_pose[-1, :3], atol=1e-9)


@pytest.mark.e2e
def test_export_draws_the_robots(pages, browser):
    _, p = pages
    loaded = browser.open(p["empty"])
    empty = browser.screenshot_at(loaded + 3.0)  # meshcat's empty scene, 3 s after its load
    browser.open(p["short"])
    shot, _ = browser.screenshot_until(lambda img: _orange(img) > 1000, within_s=60.0)
    assert _orange(empty) == 0
    assert _orange(shot) > 1000, "no PUMA-orange pixels within 60 s: the arms are not drawn"
    assert _changed(shot, empty) > 0.05


@pytest.mark.e2e
def test_export_animation_autoplays(pages, browser):
    _, p = pages
    browser.open(p["slow"])  # a 5 s clip: the first drawn frame and one 6 s later differ
    early, t_early = browser.screenshot_until(lambda img: _orange(img) > 1000, within_s=60.0)
    late = browser.screenshot_at(t_early + 6.0)
    assert _orange(early) > 1000 and _orange(late) > 1000
    assert _changed(early, late) > 0.01, "the animation did not move in the 6 s after it was first drawn"


def test_export_rejects_bad_input(tmp_path, short_run):
    with pytest.raises(ConfigurationError, match="fps"):
        viz.export_html(short_run, tmp_path / "x.html", fps=0)
    with pytest.raises(ConfigurationError, match="max_frames"):
        viz.export_html(short_run, tmp_path / "x.html", max_frames=2.5)
    with pytest.raises(ConfigurationError, match="does not exist"):
        viz.export_html(short_run, tmp_path / "missing" / "x.html")
    three_arms = mobicoop.load_system(n_arms=3)
    with pytest.raises(ConfigurationError, match="shape"):
        viz.export_html(short_run, tmp_path / "x.html", system=three_arms)
    assert list(tmp_path.iterdir()) == []


def test_export_subsamples_long_runs(tmp_path, short_run):
    out = viz.export_html(short_run, tmp_path / "few.html", max_frames=5, speed=2.0)
    clips = _commands(out.read_text(encoding="utf-8"))
    anim = next(c for c in clips if c["type"] == "set_animation")["animations"]
    keys = anim[0]["clip"]["tracks"][0]["keys"]
    assert len(keys) == 5
    # played at twice real time: the last key is at t_end / 2 seconds of playback
    assert keys[-1]["time"] / 30 == pytest.approx(short_run.t[-1] / 2, abs=1e-9)


class _ZeroTorque(Controller):
    def reset(self, system, period_s):
        self.n = system.nv_robot

    def compute(self, measurement):
        from mobicoop.controllers import Command

        return Command(np.zeros(self.n))


def test_export_of_a_run_without_desired_values(tmp_path, system):
    """A controller that reports no desired values: no desired overlays, the rest drawn."""
    passive = mobicoop.Simulator(system).run(_ZeroTorque(), 0.05, 200.0)
    assert not np.isfinite(passive.object_position_des).any()
    out = viz.export_html(passive, tmp_path / "passive.html", system=system)
    cmds = _commands(out.read_text(encoding="utf-8"))
    objects = {c["path"] for c in cmds if c["type"] == "set_object"}
    assert "/meshcat/overlays/object_actual/x" in objects
    assert "/meshcat/overlays/force1_shaft/cylinder" in objects
    assert not any("desired" in p for p in objects)
    assert "<title>mobicoop run (rate_hz=200.0)</title>" in out.read_text(encoding="utf-8")


@pytest.mark.e2e
def test_live_viewer_serves_and_displays(system, short_run):
    with viz.Viewer(system) as v:
        url = v.url()
        assert url.startswith("http://127.0.0.1")
        with urllib.request.urlopen(url, timeout=10) as r:
            assert r.status == 200 and "MeshCat.Viewer" in r.read().decode()
        q = system.q0.copy()
        q[system.q_object.start : system.q_object.start + 3] += [0.1, -0.2, 0.3]
        v.display(q)
        gm = v.visual_model
        gd = gm.createData()
        data = system.model.createData()
        pin.forwardKinematics(system.model, data, q)
        pin.updateGeometryPlacements(system.model, data, gm, gd)
        expected = gd.oMg[gm.getGeometryId("object_0")].homogeneous
        cmds = _commands(v.vis.static_html())
        tf = [
            c
            for c in cmds
            if c["type"] == "set_transform" and c["path"] == "/meshcat/mobicoop/visuals/object_0"
        ]
        assert len(tf) == 1
        np.testing.assert_allclose(np.reshape(tf[0]["matrix"], (4, 4)).T, expected, atol=1e-6)

        v.play(short_run, speed=50.0)  # 0.5 s run in about 10 ms of wall time, last sample drawn
        cmds = _commands(v.vis.static_html())
        arrow = next(
            c for c in cmds if c["type"] == "set_transform" and c["path"] == "/meshcat/overlays/force1_shaft"
        )
        M = np.reshape(arrow["matrix"], (4, 4)).T
        data2 = system.model.createData()
        pin.framesForwardKinematics(system.model, data2, short_run.q[-1])
        np.testing.assert_allclose(M[:3, 3], data2.oMf[system.object_grasp_ids[0]].translation, atol=1e-6)
        f = short_run.f_h[-1, 0, :3]
        y = M[:3, 1]  # arrow along its y axis, scaled by the force magnitude
        np.testing.assert_allclose(y / np.linalg.norm(y), f / np.linalg.norm(f), atol=1e-6)
        proc = v.vis.window.server_proc
    assert proc.poll() is not None, "closing the viewer did not stop its meshcat server"


def test_view_prints_url(capsys, system):
    v = viz.view(system)
    try:
        assert v.url() in capsys.readouterr().out
    finally:
        v.close()


def test_core_does_not_import_meshcat_and_missing_extra_is_named():
    code = (
        "import sys, mobicoop, mobicoop.show.visualization; "
        "assert 'meshcat' not in sys.modules, 'meshcat imported'; "
        "sys.modules['meshcat'] = None; "
        "from mobicoop.exceptions import MissingExtraError\n"
        "try:\n    mobicoop.show.visualization.view()\n"
        "except MissingExtraError as e:\n    print(e.extra, e.package)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["viz", "meshcat"]
    assert issubclass(MissingExtraError, ImportError)
