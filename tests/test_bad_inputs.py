"""Every bad input answered: one line on stderr, exit 2, nothing written (issue 16).

A table of cases over five categories: CLI flags, trajectory files, outputs, sweeps and
misuse of the Python API. CLI cases run in-process through ``mobicoop.cli.main`` in an
empty working folder; each asserts status 2, a single ``mobicoop: error:`` line naming
the problem (the needle), no traceback, and that the folder holds exactly what it held
before. A few cases run as real subprocesses. Then the process-level checks: no pool
worker outlives a ``kill -9`` of ``sweep``, two sweeps on one folder, the viewer's
listening address, and an HTML export that opens no socket.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from mobicoop import cli
from mobicoop.exceptions import ConfigurationError, MobicoopError, TrajectoryError

pytestmark = pytest.mark.filterwarnings(
    "ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning"
)  # inside meshcat 0.3.2

GOOD_TRAJ = {"object": [{"t": 0}, {"t": 1.0, "position": [0, 0, 0.02]}]}


def _j(obj) -> bytes:
    return json.dumps(obj).encode()


def _traj(**kw) -> bytes:
    d = dict(GOOD_TRAJ)
    d.update(kw)
    return _j(d)


# (id, argv, needle in the message, files to create first {name: bytes | "fifo" | "dir"})
CLI_CASES = [
    # ---------------------------------------------------------------- simulate flags
    ("rate-zero", ["simulate", "--rate", "0"], "control rate", {}),
    ("rate-negative", ["simulate", "--rate", "-5"], "control rate", {}),
    ("rate-nan", ["simulate", "--rate", "nan"], "control rate", {}),
    ("rate-inf", ["simulate", "--rate", "inf"], "control rate", {}),
    ("rate-above-physics", ["simulate", "--rate", "2000"], "physics rate", {}),
    ("rate-text", ["simulate", "--rate", "fast"], "invalid float", {}),
    ("controller-unknown", ["simulate", "--controller", "fuzzy"], "valid choices", {}),
    ("inertia-one", ["simulate", "--inertia-error", "1.0"], "[0, 1)", {}),
    ("inertia-negative", ["simulate", "--inertia-error", "-0.1"], "[0, 1)", {}),
    ("inertia-nan", ["simulate", "--inertia-error", "nan"], "[0, 1)", {}),
    ("speed-zero", ["simulate", "--speed", "0"], "speed", {}),
    ("speed-negative", ["simulate", "--speed", "-1"], "speed", {}),
    ("speed-nan", ["simulate", "--speed", "nan"], "speed", {}),
    ("speed-tiny", ["simulate", "--speed", "1e-12", "--duration", "0.1"], "cap", {}),
    ("speed-slow", ["simulate", "--speed", "1e-4", "--duration", "0.1"], "cap of 2000 s", {}),
    ("duration-huge", ["simulate", "--duration", "1e7"], "cap of 500000", {}),
    ("duration-zero", ["simulate", "--duration", "0"], "duration", {}),
    ("duration-negative", ["simulate", "--duration", "-1"], "duration", {}),
    ("duration-nan", ["simulate", "--duration", "nan"], "duration", {}),
    ("duration-inf", ["simulate", "--duration", "inf"], "duration", {}),
    ("no-control-instant", ["simulate", "--duration", "0.0001"], "no control instant", {}),
    (
        "no-control-instant-low-rate",
        ["simulate", "--rate", "1", "--duration", "0.4"],
        "no control instant",
        {},
    ),
    ("seed-negative", ["simulate", "--seed", "-1", "--inertia-error", "0.3"], "seed", {}),
    ("seed-fraction", ["simulate", "--seed", "1.5"], "invalid int", {}),
    (
        "euler-kinematic",
        ["simulate", "--controller", "kinematic", "--orientation", "euler"],
        "kinematic controller",
        {},
    ),
    ("orientation-unknown", ["simulate", "--orientation", "quaternion"], "valid choices", {}),
    ("arms-zero", ["simulate", "--arms", "0"], "--arms", {}),
    ("arms-huge", ["simulate", "--arms", "1000"], "--arms", {}),
    ("arms-text", ["simulate", "--arms", "two"], "invalid int", {}),
    ("arm-unknown", ["simulate", "--arm", "nosuch"], "unknown arm", {}),
    ("torque-limits-unknown", ["simulate", "--torque-limits", "clip"], "invalid choice", {}),
    ("delay-negative", ["simulate", "--delay-steps", "-1"], "delay_steps", {}),
    ("delay-huge", ["simulate", "--delay-steps", "1000000000"], "cap", {}),
    ("delay-fraction", ["simulate", "--delay-steps", "1.5"], "invalid int", {}),
    ("ft-noise-nan", ["simulate", "--ft-noise", "nan"], "ft_noise_N", {}),
    ("ft-noise-negative", ["simulate", "--ft-noise", "-1"], "ft_noise_N", {}),
    ("ft-bias-inf", ["simulate", "--ft-bias", "inf"], "ft_bias_N", {}),
    ("ft-dropout-one", ["simulate", "--ft-dropout", "1"], "ft_dropout", {}),
    ("ft-dropout-negative", ["simulate", "--ft-dropout", "-0.5"], "ft_dropout", {}),
    ("ft-filter-zero", ["simulate", "--ft-filter", "0"], "ft_filter_hz", {}),
    ("ft-filter-nan", ["simulate", "--ft-filter", "nan"], "ft_filter_hz", {}),
    ("ft-filter-above-nyquist", ["simulate", "--ft-filter", "600"], "Nyquist rate 500 Hz", {}),
    (
        "ft-filter-nyquist-200hz",
        ["simulate", "--rate", "200", "--ft-filter", "100"],
        "Nyquist rate 100 Hz",
        {},
    ),
    (
        "sweep-ft-filter-nyquist",
        ["sweep", "--rates", "1000,125", "--ft-filter", "100", "--out", "s"],
        "Nyquist rate 62.5 Hz",
        {},
    ),
    ("load-distribution-unknown", ["simulate", "--load-distribution", "best"], "invalid choice", {}),
    ("settle-negative", ["simulate", "--settle", "-1"], "settle_s", {}),
    ("settle-word", ["simulate", "--settle", "forever"], "converged", {}),
    ("settle-nan", ["simulate", "--settle", "nan"], "settle_s", {}),
    ("settle-huge", ["simulate", "--settle", "1e7", "--duration", "0.1"], "cap", {}),
    ("kinematic-gains-unknown", ["simulate", "--kinematic-gains", "sometimes"], "invalid choice", {}),
    ("gains-missing", ["simulate", "--gains", "nope.json"], "does not exist", {}),
    (
        "gains-unknown-key",
        ["simulate", "--gains", "g.json"],
        "unknown gain",
        {"g.json": _j({"object_omegaa": 20})},
    ),
    ("gains-negative", ["simulate", "--gains", "g.json"], "gain integral", {"g.json": _j({"integral": -1})}),
    ("gains-list", ["simulate", "--gains", "g.json"], "JSON object", {"g.json": b"[1, 2]"}),
    (
        "gains-duplicate",
        ["simulate", "--gains", "g.json"],
        "duplicate key",
        {"g.json": b'{"integral": 1, "integral": 2}'},
    ),
    ("gains-nan", ["simulate", "--gains", "g.json"], "NaN", {"g.json": b'{"integral": NaN}'}),
    ("gains-not-json", ["simulate", "--gains", "g.json"], "not valid JSON", {"g.json": b"{x"}),
    (
        "gains-string-value",
        ["simulate", "--gains", "g.json"],
        "gain object_zeta",
        {"g.json": _j({"object_zeta": "1"})},
    ),
    ("trajectory-missing", ["simulate", "--trajectory", "/no/such.json"], "does not exist", {}),
    ("unknown-flag", ["simulate", "--bogus"], "unrecognized", {}),
    ("no-command", [], "required", {}),
    ("unknown-command", ["fly"], "invalid choice", {}),
    ("view-seconds-inf", ["view", "--seconds", "inf"], "--seconds", {}),
    ("view-seconds-negative", ["view", "--seconds", "-1"], "--seconds", {}),
    ("view-seconds-nan", ["view", "--seconds", "nan"], "--seconds", {}),
    ("view-seconds-huge", ["view", "--seconds", "1e9"], "--seconds", {}),
    ("info-arms-zero", ["info", "--arms", "0"], "--arms", {}),
    ("info-arm-unknown", ["info", "--arm", "nosuch"], "unknown arm", {}),
    ("paper-proc", ["paper", "--out", "/proc/mobicoop_paper"], "/proc", {}),
    ("paper-sys", ["paper", "--out", "/sys/mobicoop_paper"], "/sys", {}),
    ("paper-workers-zero", ["paper", "--out", "p", "--workers", "0"], "--workers", {}),
    ("paper-out-is-file", ["paper", "--out", "f.txt"], "not a folder", {"f.txt": b"x"}),
    ("paper-under-file", ["paper", "--out", "f.txt/p"], "not a folder", {"f.txt": b"x"}),
    ("bench-proc", ["bench", "--json", "/proc/b.json"], "/proc", {}),
    ("mjcf-proc", ["export-mjcf", "/proc/m.xml"], "/proc", {}),
    ("mjcf-directory", ["export-mjcf", "d"], "directory", {"d": "dir"}),
    # ---------------------------------------------------------------- trajectory files
    (
        "traj-invalid-utf8",
        ["simulate", "--trajectory", "t.json"],
        "UTF-8",
        {"t.json": b'{"name": "\xff\xfe"}'},
    ),
    (
        "traj-deep-nesting",
        ["simulate", "--trajectory", "t.json"],
        "cap of 16",
        {"t.json": b"[" * 100_000 + b"]" * 100_000},
    ),
    (
        "traj-t-1e300",
        ["simulate", "--trajectory", "t.json"],
        "[0, 100000] s",
        {"t.json": _j({"object": [{"t": 0}, {"t": 1e300, "position": [0, 0, 0.1]}]})},
    ),
    (
        "traj-t-1e6",
        ["simulate", "--trajectory", "t.json"],
        "[0, 100000] s",
        {"t.json": _j({"platform": [{"t": 0}, {"t": 1e6, "pose": [0, 0, 0]}]})},
    ),
    (
        "traj-misspelt-key",
        ["simulate", "--trajectory", "t.json"],
        "'positon'; valid keys",
        {"t.json": _j({"object": [{"t": 0}, {"t": 1, "positon": [0, 0, 0.1]}]})},
    ),
    (
        "traj-duplicate-top",
        ["simulate", "--trajectory", "t.json"],
        "duplicate key",
        {"t.json": b'{"object_frame": "world", "object_frame": "platform"}'},
    ),
    (
        "traj-duplicate-waypoint",
        ["simulate", "--trajectory", "t.json"],
        "duplicate key",
        {"t.json": b'{"object": [{"t": 0, "t": 1}]}'},
    ),
    (
        "traj-unknown-top",
        ["simulate", "--trajectory", "t.json"],
        "unknown trajectory key",
        {"t.json": _traj(objekt=[])},
    ),
    ("traj-not-json", ["simulate", "--trajectory", "t.json"], "not valid JSON", {"t.json": b"{not json"}),
    ("traj-empty-file", ["simulate", "--trajectory", "t.json"], "not valid JSON", {"t.json": b""}),
    ("traj-nan", ["simulate", "--trajectory", "t.json"], "NaN", {"t.json": b'{"object": [{"t": NaN}]}'}),
    (
        "traj-infinity",
        ["simulate", "--trajectory", "t.json"],
        "Infinity",
        {"t.json": b'{"object": [{"t": 0, "position": [Infinity, 0, 0]}]}'},
    ),
    (
        "traj-1e400",
        ["simulate", "--trajectory", "t.json"],
        "finite",
        {"t.json": b'{"object": [{"t": 0, "position": [1e400, 0, 0]}]}'},
    ),
    (
        "traj-decreasing",
        ["simulate", "--trajectory", "t.json"],
        "strictly increasing",
        {"t.json": _j({"object": [{"t": 1}, {"t": 0.5}]})},
    ),
    (
        "traj-equal-times",
        ["simulate", "--trajectory", "t.json"],
        "strictly increasing",
        {"t.json": _j({"object": [{"t": 1}, {"t": 1}]})},
    ),
    (
        "traj-too-close",
        ["simulate", "--trajectory", "t.json"],
        "apart",
        {"t.json": _j({"object": [{"t": 0}, {"t": 1e-9}]})},
    ),
    (
        "traj-negative-t",
        ["simulate", "--trajectory", "t.json"],
        "finite time",
        {"t.json": _j({"object": [{"t": -1}]})},
    ),
    (
        "traj-string-t",
        ["simulate", "--trajectory", "t.json"],
        "finite time",
        {"t.json": _j({"object": [{"t": "0"}]})},
    ),
    (
        "traj-bool-t",
        ["simulate", "--trajectory", "t.json"],
        "finite time",
        {"t.json": _j({"object": [{"t": True}]})},
    ),
    (
        "traj-huge-int-t",
        ["simulate", "--trajectory", "t.json"],
        "not valid JSON",
        {"t.json": b'{"object": [{"t": ' + b"9" * 5000 + b"}]}"},
    ),
    (
        "traj-position-short",
        ["simulate", "--trajectory", "t.json"],
        "3 numbers",
        {"t.json": _j({"object": [{"t": 0, "position": [0, 0]}]})},
    ),
    (
        "traj-position-strings",
        ["simulate", "--trajectory", "t.json"],
        "3 numbers",
        {"t.json": _j({"object": [{"t": 0, "position": ["0", "0", "0"]}]})},
    ),
    (
        "traj-rotation-null",
        ["simulate", "--trajectory", "t.json"],
        "3 numbers",
        {"t.json": _j({"object": [{"t": 0, "rotation": None}]})},
    ),
    (
        "traj-value-huge",
        ["simulate", "--trajectory", "t.json"],
        "at most 1e+06",
        {"t.json": _j({"object": [{"t": 0, "rotation": [1e7, 0, 0]}]})},
    ),
    (
        "traj-object-frame",
        ["simulate", "--trajectory", "t.json"],
        "object_frame",
        {"t.json": _traj(object_frame="moon")},
    ),
    (
        "traj-wrench-frame",
        ["simulate", "--trajectory", "t.json"],
        "internal_wrench_frame",
        {"t.json": _traj(internal_wrench_frame="body")},
    ),
    (
        "traj-wrench-size",
        ["simulate", "--trajectory", "t.json"],
        "6 numbers",
        {"t.json": _traj(internal_wrench=[1, 2, 3, 4, 5])},
    ),
    (
        "traj-wrench-waypoint-key",
        ["simulate", "--trajectory", "t.json"],
        "valid keys",
        {"t.json": _traj(internal_wrench=[{"t": 0, "wrenchh": [0] * 6}])},
    ),
    (
        "traj-platform-wrong-key",
        ["simulate", "--trajectory", "t.json"],
        "'position'; valid keys",
        {"t.json": _traj(platform=[{"t": 0, "position": [0, 0, 0]}])},
    ),
    ("traj-top-list", ["simulate", "--trajectory", "t.json"], "JSON object", {"t.json": b"[1, 2, 3]"}),
    (
        "traj-waypoint-number",
        ["simulate", "--trajectory", "t.json"],
        "JSON object",
        {"t.json": _j({"object": [3]})},
    ),
    (
        "traj-empty-section",
        ["simulate", "--trajectory", "t.json"],
        "non-empty list",
        {"t.json": _j({"object": []})},
    ),
    (
        "traj-missing-t",
        ["simulate", "--trajectory", "t.json"],
        "needs a time",
        {"t.json": _j({"object": [{"position": [0, 0, 0]}]})},
    ),
    (
        "traj-too-many-waypoints",
        ["simulate", "--trajectory", "t.json"],
        "cap of 10000",
        {"t.json": _j({"platform": [{"t": 0.01 * k} for k in range(10_001)]})},
    ),
    (
        "traj-file-too-big",
        ["simulate", "--trajectory", "t.json"],
        "cap of 4000000 bytes",
        {"t.json": b"{" + b" " * 4_000_001 + b"}"},
    ),
    (
        "traj-name-not-string",
        ["simulate", "--trajectory", "t.json"],
        "'name' must be a string",
        {"t.json": _traj(name=5)},
    ),
    ("traj-directory", ["simulate", "--trajectory", "d"], "is a folder", {"d": "dir"}),
    # ---------------------------------------------------------------- outputs
    ("out-dev-stdout", ["simulate", "--json", "/dev/stdout"], "/dev", {}),
    ("out-dev-null", ["simulate", "--json", "/dev/null"], "/dev", {}),
    ("out-proc", ["simulate", "--json", "/proc/self/m.json"], "/proc", {}),
    ("out-sys", ["simulate", "--json", "/sys/m.json"], "/sys", {}),
    ("out-missing-folder", ["simulate", "--json", "missing/dir/m.json"], "does not exist", {}),
    ("out-is-directory", ["simulate", "--json", "d"], "directory", {"d": "dir"}),
    ("out-under-a-file", ["simulate", "--json", "f.txt/m.json"], "not a folder", {"f.txt": b"x"}),
    ("out-fifo", ["simulate", "--json", "pipe"], "special file", {"pipe": "fifo"}),
    ("out-symlink-dev-null", ["simulate", "--json", "link.json"], "/dev", {"link.json": "->/dev/null"}),
    ("out-json-log-same", ["simulate", "--json", "a.npz", "--log", "a.npz"], "same file", {}),
    ("out-log-html-same", ["simulate", "--log", "a.npz", "--html", "./a.npz"], "same file", {}),
    ("out-json-html-same", ["simulate", "--json", "r.html", "--html", "r.html"], "same file", {}),
    ("out-log-not-npz", ["simulate", "--log", "m.json"], ".npz", {}),
    ("out-empty-path", ["simulate", "--json", ""], "not a valid file name", {}),
    ("out-log-proc", ["simulate", "--log", "/proc/x.npz"], "/proc", {}),
    ("out-bench-directory", ["bench", "--json", "d"], "directory", {"d": "dir"}),
    # ---------------------------------------------------------------- sweeps
    (
        "sweep-rate-above-physics",
        ["sweep", "--out", "o", "--rates", "1000,2000", "--duration", "0.1"],
        "physics rate",
        {},
    ),
    ("sweep-rates-empty", ["sweep", "--out", "o", "--rates", ""], "empty", {}),
    ("sweep-rates-text", ["sweep", "--out", "o", "--rates", "a,b"], "comma-separated", {}),
    ("sweep-rates-nan", ["sweep", "--out", "o", "--rates", "nan"], "control rate", {}),
    ("sweep-controller", ["sweep", "--out", "o", "--controller", "fuzzy"], "valid choices", {}),
    ("sweep-seed-negative", ["sweep", "--out", "o", "--seeds", "-1"], "seeds", {}),
    ("sweep-seed-fraction", ["sweep", "--out", "o", "--seeds", "1.5"], "comma-separated", {}),
    ("sweep-speed-zero", ["sweep", "--out", "o", "--speeds", "0"], "speed", {}),
    ("sweep-error-large", ["sweep", "--out", "o", "--inertia-errors", "1.5"], "[0, 1)", {}),
    ("sweep-duration-huge", ["sweep", "--out", "o", "--duration", "1e7"], "cap", {}),
    ("sweep-no-instant", ["sweep", "--out", "o", "--duration", "0.0001"], "no control instant", {}),
    (
        "sweep-grid-too-big",
        ["sweep", "--out", "o", "--seeds", ",".join(map(str, range(10_001)))],
        "cap of 10000",
        {},
    ),
    ("sweep-workers-zero", ["sweep", "--out", "o", "--duration", "0.1", "--workers", "0"], "--workers", {}),
    (
        "sweep-workers-huge",
        ["sweep", "--out", "o", "--duration", "0.1", "--workers", "100000"],
        "--workers",
        {},
    ),
    (
        "sweep-scheduler-http",
        ["sweep", "--out", "o", "--duration", "0.1", "--scheduler", "http://127.0.0.1:8786"],
        "tcp://HOST:PORT",
        {},
    ),
    (
        "sweep-scheduler-port",
        ["sweep", "--out", "o", "--duration", "0.1", "--scheduler", "tcp://127.0.0.1:notaport"],
        "tcp://HOST:PORT",
        {},
    ),
    (
        "sweep-scheduler-refused",
        ["sweep", "--out", "o", "--duration", "0.1", "--scheduler", "tcp://127.0.0.1:9"],
        "cannot reach",
        {},
    ),
    ("sweep-out-proc", ["sweep", "--out", "/proc/sweep_out", "--duration", "0.1"], "/proc", {}),
    ("sweep-out-file", ["sweep", "--out", "f.txt", "--duration", "0.1"], "not a folder", {"f.txt": b"x"}),
    ("sweep-ft-noise-nan", ["sweep", "--out", "o", "--ft-noise", "nan"], "ft_noise_N", {}),
    ("sweep-torque-limits", ["sweep", "--out", "o", "--torque-limits", "clip"], "invalid choice", {}),
    (
        "sweep-euler-kinematic",
        ["sweep", "--out", "o", "--controller", "kinematic", "--orientation", "euler"],
        "unrecognized",
        {},
    ),
    (
        "sweep-bad-trajectory",
        ["sweep", "--out", "o", "--trajectory", "t.json"],
        "valid keys",
        {"t.json": _j({"object": [{"t": 0, "positon": [0, 0, 0]}]})},
    ),
    (
        "sweep-different-grid",
        ["sweep", "--out", "s", "--duration", "0.1"],
        "different sweep",
        {"s": "dir", "s/sweep.json": _j({"kind": "mobicoop-sweep", "cases": []})},
    ),
    (
        "sweep-corrupt-manifest",
        ["sweep", "--out", "s", "--duration", "0.1"],
        "not a sweep manifest",
        {"s": "dir", "s/sweep.json": b"{broken"},
    ),
    (
        "sweep-gains-unknown",
        ["sweep", "--out", "o", "--gains", "g.json"],
        "unknown gain",
        {"g.json": _j({"kp": 1})},
    ),
    ("sweep-arms-huge", ["sweep", "--out", "o", "--arms", "1000"], "--arms", {}),
]


def _make(root: Path, files: dict) -> None:
    for name, content in files.items():
        p = root / name
        if content == "dir":
            p.mkdir(parents=True, exist_ok=True)
        elif content == "fifo":
            os.mkfifo(p)
        elif isinstance(content, str) and content.startswith("->"):
            p.symlink_to(content[2:])
        else:
            p.write_bytes(content)


def _snapshot(root: Path) -> dict:
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for n in dirnames + filenames:
            p = Path(dirpath) / n
            st = os.lstat(p)
            # a folder's own times change when a probe file is created and removed in it
            same = (st.st_size, st.st_mtime_ns) if not p.is_dir() or p.is_symlink() else ()
            out[str(p.relative_to(root))] = (st.st_mode, *same)
    return out


def _run_cli(argv, capsys) -> tuple[int, str]:
    try:
        rc = cli.main(argv)
    except SystemExit as exc:  # argparse
        rc = exc.code
    return rc, capsys.readouterr().err


def _assert_one_line(err: str, needle: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("mobicoop: error: "), err
    assert "Traceback" not in err
    assert needle in lines[0], (needle, err)


@pytest.mark.parametrize("argv,needle,files", [c[1:] for c in CLI_CASES], ids=[c[0] for c in CLI_CASES])
def test_cli_bad_input(tmp_path, monkeypatch, capsys, argv, needle, files):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("MOBICOOP_DEBUG", raising=False)
    _make(tmp_path, files)
    before = _snapshot(tmp_path)
    rc, err = _run_cli(argv, capsys)
    assert rc == 2, err
    _assert_one_line(err, needle)
    assert _snapshot(tmp_path) == before, "a file was written or changed"


# ------------------------------------------------------------------- Python API misuse
def _cfg(**kw):
    from mobicoop.scenario import ScenarioConfig

    return ScenarioConfig(**kw)


def _plan(**kw):
    from mobicoop.sweep import check_plan

    return check_plan(_cfg(**kw))


def _parse(data):
    from mobicoop.trajectory import parse_trajectory

    return parse_trajectory(data, 6)


def _loads(raw):
    from mobicoop.trajectory import loads_strict

    return loads_strict(raw, "x")


def _grid(**kw):
    from mobicoop.sweep import make_grid

    args = dict(
        controllers=["dynamic"], rates=[1000.0], errors=[0.0], seeds=[0], speeds=[1.0], duration_s=0.1
    )
    args.update(kw)
    return make_grid(**args)


def _sweep(cases, tmp, **kw):
    from mobicoop.sweep import run_sweep

    return run_sweep(cases, tmp / "o", progress=False, **kw)


def _outputs(tmp, paths):
    from mobicoop.outputs import OutputSet

    return OutputSet({k: str(tmp / v) for k, v in paths.items()})


def _viewer_bad_host(tmp):
    from mobicoop.scenario import default_system
    from mobicoop.visualization import Viewer

    return Viewer(default_system(), host="")


def _probe(address):
    from mobicoop.sweep import probe_scheduler

    return probe_scheduler(address, timeout=2.0)


def _trajectory_speed(speed):
    import numpy as np
    import pinocchio as pin

    from mobicoop.trajectory import Trajectory

    return Trajectory(_parse(GOOD_TRAJ), pin.SE3.Identity(), np.zeros(3), speed)


NAN, INF = math.nan, math.inf
API_CASES = [
    ("cfg-controller-int", lambda t: _cfg(controller=1), ConfigurationError),
    ("cfg-rate-string", lambda t: _cfg(rate_hz="1000"), ConfigurationError),
    ("cfg-rate-bool", lambda t: _cfg(rate_hz=True), ConfigurationError),
    ("cfg-speed-nan", lambda t: _cfg(speed=NAN), ConfigurationError),
    ("cfg-inertia-one", lambda t: _cfg(inertia_error=1), ConfigurationError),
    ("cfg-noise-nan", lambda t: _cfg(ft_noise_N=NAN), ConfigurationError),
    ("cfg-bias-negative", lambda t: _cfg(ft_bias_N=-1.0), ConfigurationError),
    ("cfg-dropout-inf", lambda t: _cfg(ft_dropout=INF), ConfigurationError),
    ("cfg-filter-negative", lambda t: _cfg(ft_filter_hz=-3.0), ConfigurationError),
    ("cfg-filter-above-nyquist", lambda t: _cfg(ft_filter_hz=500.0), ConfigurationError),
    ("cfg-delay-float", lambda t: _cfg(delay_steps=1.5), ConfigurationError),
    ("cfg-delay-bool", lambda t: _cfg(delay_steps=True), ConfigurationError),
    ("cfg-friction-string", lambda t: _cfg(friction="yes"), ConfigurationError),
    ("cfg-torque-limits", lambda t: _cfg(torque_limits="clip"), ConfigurationError),
    ("cfg-load-distribution-none", lambda t: _cfg(load_distribution=None), ConfigurationError),
    ("cfg-kinematic-gains", lambda t: _cfg(kinematic_gains="x"), ConfigurationError),
    ("cfg-settle-negative", lambda t: _cfg(settle_s=-1.0), ConfigurationError),
    ("cfg-settle-word", lambda t: _cfg(settle_s="soon"), ConfigurationError),
    ("cfg-gains-unknown", lambda t: _cfg(gains={"foo": 1.0}), ConfigurationError),
    ("cfg-gains-inf", lambda t: _cfg(gains={"integral": INF}), ConfigurationError),
    ("cfg-gains-list", lambda t: _cfg(gains=[1, 2]), ConfigurationError),
    ("cfg-trajectory-int", lambda t: _cfg(trajectory=42), ConfigurationError),
    ("plan-rate-above-physics", lambda t: _plan(rate_hz=5000.0), ConfigurationError),
    (
        "plan-euler-kinematic",
        lambda t: _plan(controller="kinematic", orientation="euler"),
        ConfigurationError,
    ),
    ("plan-seed-negative", lambda t: _plan(seed=-3), ConfigurationError),
    ("plan-no-instant", lambda t: _plan(duration_s=1e-5), ConfigurationError),
    ("plan-duration-cap", lambda t: _plan(duration_s=1e6), ConfigurationError),
    ("plan-hold-nan", lambda t: _plan(hold_s=NAN), ConfigurationError),
    ("plan-max-step-zero", lambda t: _plan(max_step=0.0), ConfigurationError),
    ("plan-dict-trajectory", lambda t: _plan(trajectory={"object": [{"t": 0, "x": 1}]}), TrajectoryError),
    ("plan-not-a-config", lambda t: __import__("mobicoop.sweep").sweep.check_plan({}), ConfigurationError),
    ("parse-not-dict", lambda t: _parse("object"), TrajectoryError),
    ("parse-misspelt", lambda t: _parse({"object": [{"t": 0, "positon": [0, 0, 0]}]}), TrajectoryError),
    ("parse-nan-value", lambda t: _parse({"object": [{"t": 0, "position": [NAN, 0, 0]}]}), TrajectoryError),
    ("parse-inf-time", lambda t: _parse({"object": [{"t": INF}]}), TrajectoryError),
    ("parse-huge-int-time", lambda t: _parse({"object": [{"t": 10**400}]}), TrajectoryError),
    ("loads-deep", lambda t: _loads(b"[" * 100_000), TrajectoryError),
    ("loads-bad-utf8", lambda t: _loads(b"\xc3\x28"), TrajectoryError),
    ("trajectory-speed-zero", lambda t: _trajectory_speed(0.0), TrajectoryError),
    ("trajectory-speed-nan", lambda t: _trajectory_speed(NAN), TrajectoryError),
    ("grid-empty-axis", lambda t: _grid(rates=[]), ConfigurationError),
    ("grid-seed-negative", lambda t: _grid(seeds=[-1]), ConfigurationError),
    ("grid-too-big", lambda t: _grid(rates=[1000.0] * 101, seeds=list(range(100))), ConfigurationError),
    ("grid-repeated", lambda t: _grid(rates=[1000.0, 1000.0]), ConfigurationError),
    ("sweep-workers-zero", lambda t: _sweep(_grid(), t, workers=0), ConfigurationError),
    ("sweep-no-case", lambda t: _sweep([], t), ConfigurationError),
    ("sweep-not-cases", lambda t: _sweep(["x"], t), ConfigurationError),
    ("sweep-scheduler-bad", lambda t: _sweep(_grid(), t, scheduler="udp://x:1"), ConfigurationError),
    ("outputs-same-path", lambda t: _outputs(t, {"a": "x.json", "b": "./x.json"}), ConfigurationError),
    ("outputs-missing-folder", lambda t: _outputs(t, {"a": "no/x.json"}), ConfigurationError),
    ("viewer-empty-host", _viewer_bad_host, ConfigurationError),
    ("probe-not-tcp", lambda t: _probe("inproc://x"), ConfigurationError),
    ("probe-refused", lambda t: _probe("tcp://127.0.0.1:9"), MobicoopError),
]


@pytest.mark.parametrize("call,exc", [c[1:] for c in API_CASES], ids=[c[0] for c in API_CASES])
def test_api_misuse(tmp_path, call, exc):
    before = _snapshot(tmp_path)
    with pytest.raises(exc) as info:
        call(tmp_path)
    msg = str(info.value)
    assert msg and len(msg.splitlines()) == 1 and len(msg) < 400, msg
    assert _snapshot(tmp_path) == before


def test_at_least_a_hundred_cases():
    assert len(CLI_CASES) + len(API_CASES) >= 100


# ------------------------------------------------------------------- the boundary itself
def test_internal_error_is_one_line_that_says_bug(monkeypatch, capsys):
    def broken(args):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(cli, "_cmd_info", broken)
    monkeypatch.delenv("MOBICOOP_DEBUG", raising=False)
    rc, err = _run_cli(["info"], capsys)
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "bug" in lines[0] and "ZeroDivisionError" in lines[0]
    assert "Traceback" not in err and "--debug" in lines[0]
    for argv, env in ((["--debug", "info"], None), (["info", "--debug"], None), (["info"], "1")):
        if env:
            monkeypatch.setenv("MOBICOOP_DEBUG", env)
        rc, err = _run_cli(argv, capsys)
        assert (
            rc == 2
            and "Traceback" in err
            and err.strip().splitlines()[-1].startswith("mobicoop: internal error")
        )


def test_os_error_is_one_line(monkeypatch, capsys):
    def full(args):
        raise OSError(28, "No space left on device", "m.json")

    monkeypatch.setattr(cli, "_cmd_info", full)
    rc, err = _run_cli(["info"], capsys)
    assert rc == 2
    _assert_one_line(err, "No space left on device (m.json)")


def test_output_failure_during_the_run_leaves_nothing(tmp_path, monkeypatch, capsys):
    """The .npz fails after the JSON is written (disk full): neither appears."""
    from mobicoop import results

    monkeypatch.chdir(tmp_path)

    def fail(self, path):
        raise OSError(27, "File too large", str(path))

    monkeypatch.setattr(results.SimulationResult, "save", fail)
    rc, err = _run_cli(["simulate", "--duration", "0.01", "--json", "m.json", "--log", "r.npz"], capsys)
    assert rc == 2
    _assert_one_line(err, "File too large")
    assert list(tmp_path.iterdir()) == []


def _env() -> dict:
    """The environment of a child ``python -m mobicoop`` running the package under test."""
    import mobicoop

    env = dict(os.environ)
    root = str(Path(mobicoop.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join([root, *filter(None, [env.get("PYTHONPATH")])])
    return env


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_FSIZE semantics")
def test_file_size_limit_during_the_run_leaves_nothing(tmp_path):
    """A real file-size limit (50 kB): the JSON fits, the .npz does not; exit 2, one line,
    neither file appears (both were written to temporary files renamed at the end)."""
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (50_000, 50_000))

    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "mobicoop",
            "simulate",
            "--duration",
            "0.2",
            "--json",
            "m.json",
            "--log",
            "r.npz",
        ],
        capture_output=True,
        text=True,
        timeout=300,
        env=_env(),
        cwd=tmp_path,
        preexec_fn=limit,
    )
    assert r.returncode == 2
    _assert_one_line(r.stderr, "File too large")
    assert list(tmp_path.iterdir()) == []


def _cli_proc(*args, **kw):
    return subprocess.run(
        [sys.executable, "-m", "mobicoop", *args],
        capture_output=True,
        text=True,
        timeout=120,
        env=_env(),
        **kw,
    )


@pytest.mark.parametrize(
    "args,needle",
    [
        (["simulate", "--duration", "1e7"], "cap"),
        (["view", "--seconds", "inf"], "--seconds"),
        (["paper", "--out", "/proc/mobicoop"], "/proc"),
    ],
)
def test_subprocess_bad_input(tmp_path, args, needle):
    r = _cli_proc(*args, cwd=tmp_path)
    assert r.returncode == 2
    _assert_one_line(r.stderr, needle)
    assert list(tmp_path.iterdir()) == []


def test_scheduler_that_never_speaks_is_refused_in_bounded_time(tmp_path, monkeypatch, capsys):
    """A TCP service that accepts and stays silent (not Dask): refused after the handshake
    timeout, and garbage is refused at once; nothing created."""
    srv = socket.create_server(("127.0.0.1", 0))
    port = srv.getsockname()[1]
    conns = []

    def serve(reply):
        while True:
            try:
                c, _ = srv.accept()
            except OSError:
                return
            conns.append(c)
            if reply:
                c.sendall(reply)

    monkeypatch.chdir(tmp_path)
    threading.Thread(target=serve, args=(None,), daemon=True).start()
    try:
        t0 = time.monotonic()
        rc, err = _run_cli(
            ["sweep", "--out", "o", "--duration", "0.1", "--scheduler", f"tcp://127.0.0.1:{port}"], capsys
        )
        assert rc == 2 and time.monotonic() - t0 < 30
        _assert_one_line(err, "no Dask handshake")
    finally:
        srv.close()
        for c in conns:
            c.close()
    srv = socket.create_server(("127.0.0.1", 0))
    port = srv.getsockname()[1]
    threading.Thread(target=serve, args=(b"SSH-2.0-OpenSSH_9.2\r\n" * 4,), daemon=True).start()
    try:
        rc, err = _run_cli(
            ["sweep", "--out", "o", "--duration", "0.1", "--scheduler", f"tcp://127.0.0.1:{port}"], capsys
        )
        assert rc == 2
        _assert_one_line(err, "not a Dask scheduler")
    finally:
        srv.close()
        for c in conns:
            c.close()
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------- processes
def _children(pid: int) -> set[int]:
    """Pids whose parent is ``pid`` (from /proc)."""
    out = set()
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            stat = (d / "stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2 :].split()
        if int(fields[1]) == pid and fields[0] != "Z":
            out.add(int(d.name))
    return out


def _alive(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat[stat.rindex(")") + 2] != "Z"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_kill_minus_nine_leaves_no_worker(tmp_path):
    args = [
        sys.executable,
        "-m",
        "mobicoop",
        "sweep",
        "--rates",
        "1000,500,250,125",
        "--duration",
        "2",
        "--out",
        str(tmp_path / "s"),
        "--workers",
        "2",
    ]
    proc = subprocess.Popen(
        args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True, env=_env()
    )
    try:
        deadline = time.monotonic() + 90
        workers: set[int] = set()
        while time.monotonic() < deadline and len(workers) < 2:
            workers = _children(proc.pid)
            time.sleep(0.1)
        assert len(workers) >= 2, "the sweep started no pool workers"
        time.sleep(1.0)  # the workers' initializer (parent-death signal, watchdog) has run
        os.kill(proc.pid, signal.SIGKILL)  # the parent only, not its process group
        proc.wait()
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and any(_alive(w) for w in workers):
            time.sleep(0.1)
        left = [w for w in workers if _alive(w)]
        assert not left, f"pool workers {left} outlived the killed sweep"
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_kill_minus_nine_of_paper_leaves_no_worker_and_no_mixed_folder(tmp_path):
    """A killed ``paper`` rerun: the old results stay whole (new files only in the hidden
    staging folder), and its pool workers die within 10 s."""
    out = tmp_path / "p"
    out.mkdir()
    (out / "summary.json").write_text('{"old": true}')
    (out / "report.md").write_text("old report")
    args = [sys.executable, "-m", "mobicoop", "paper", "--out", str(out), "--fast", "--workers", "2"]
    proc = subprocess.Popen(
        args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True, env=_env()
    )
    try:
        deadline = time.monotonic() + 120
        workers: set[int] = set()
        while time.monotonic() < deadline and len(workers) < 2:
            workers = _children(proc.pid)
            time.sleep(0.1)
        assert len(workers) >= 2, "paper started no pool workers"
        time.sleep(1.0)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and any(_alive(w) for w in workers):
            time.sleep(0.1)
        assert not [w for w in workers if _alive(w)], "pool workers outlived the killed paper"
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    visible = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    assert visible == ["report.md", "summary.json"], visible
    assert (out / "summary.json").read_text() == '{"old": true}'


def test_kill_minus_nine_of_simulate_leaves_no_temporary_file_after_the_next_run(tmp_path):
    """A ``simulate`` killed mid-run leaves its reserved temporary files; the next run
    writing the same names removes them (their writer is gone) and keeps a live one's."""
    out = tmp_path / "o"
    out.mkdir()
    live = out / f".m.json.{os.getpid()}.keep.tmp"  # this (live) process's: kept
    live.write_text("")
    args = [sys.executable, "-m", "mobicoop", "simulate", "--duration", "30", "--json", str(out / "m.json")]
    args += ["--log", str(out / "run.npz")]
    proc = subprocess.Popen(
        args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True, env=_env()
    )
    try:
        deadline = time.monotonic() + 120
        temps: list[Path] = []
        while time.monotonic() < deadline and len(temps) < 2:
            temps = [p for p in out.iterdir() if p.name.endswith(".tmp") and p != live]
            time.sleep(0.05)
        assert len(temps) == 2, "simulate reserved no temporary files"
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    assert all(p.exists() for p in temps)  # left behind by the killed run
    r = subprocess.run(
        args[:5] + ["0.05"] + args[6:], capture_output=True, text=True, env=_env(), timeout=300
    )
    assert r.returncode == 0, r.stderr
    left = sorted(p.name for p in out.iterdir() if p.name.startswith("."))
    assert left == [live.name], left
    assert (out / "m.json").is_file() and (out / "run.npz").is_file()


def test_two_sweeps_on_one_folder(tmp_path):
    """Two sweeps with different grids started together on one folder: one proceeds,
    the other is refused with one line, and the folder holds only the first's cases."""
    out = tmp_path / "s"
    base = [sys.executable, "-m", "mobicoop", "sweep", "--duration", "0.05", "--out", str(out)]
    procs = [
        subprocess.Popen(
            base + ["--rates", r], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env()
        )
        for r in ("1000", "500")
    ]
    res = [(p.wait(timeout=180), p.stderr.read()) for p in procs]
    for p in procs:
        p.stdout.close()
        p.stderr.close()
    codes = sorted(rc for rc, _ in res)
    assert codes == [0, 2], res
    loser = next(err for rc, err in res if rc == 2)
    _assert_one_line(loser, "sweep")
    assert "different sweep" in loser or "another sweep" in loser
    manifest = json.loads((out / "sweep.json").read_text())
    rates = {c["rate_hz"] for c in manifest["cases"]}
    cases = sorted(p.name for p in (out / "cases").iterdir())
    assert len(rates) == 1 and len(cases) == 1 and f"_r{rates.pop():g}_" in cases[0]


def _listening(pid: int) -> list[tuple[str, int]]:
    """(address, port) of the TCP sockets ``pid`` listens on (from /proc)."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            link = os.readlink(fd)
        except OSError:
            continue
        if link.startswith("socket:["):
            inodes.add(link[8:-1])
    out = []
    for name in ("tcp", "tcp6"):
        try:
            lines = Path(f"/proc/{pid}/net/{name}").read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            f = line.split()
            if f[3] != "0A" or f[9] not in inodes:  # 0A: LISTEN
                continue
            addr, port = f[1].split(":")
            raw = bytes.fromhex(addr)
            if name == "tcp":
                ip = socket.inet_ntop(socket.AF_INET, raw[::-1])
            else:
                words = b"".join(raw[i : i + 4][::-1] for i in range(0, 16, 4))
                ip = socket.inet_ntop(socket.AF_INET6, words)
            out.append((ip, int(port, 16)))
    return out


def test_viewer_listens_on_loopback_only(system):
    from mobicoop.visualization import Viewer

    with Viewer(system) as v:
        pid = v.vis.window.server_proc.pid
        addrs = _listening(pid)
        assert addrs, "the viewer's server listens nowhere"
        assert all(ip == "127.0.0.1" for ip, _ in addrs), addrs
        port = int(v.url().rsplit(":", 1)[1].split("/")[0])
        assert port in {p for _, p in addrs}
        # a websocket from a non-browser client (no Origin header) is refused
        with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
            s.sendall(
                b"GET / HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nUpgrade: websocket\r\n"
                b"Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                b"Sec-WebSocket-Version: 13\r\n\r\n" % port
            )
            assert s.recv(64).startswith(b"HTTP/1.1 403")


def test_html_export_opens_no_socket(tmp_path, system):
    import mobicoop
    from mobicoop.visualization import export_html

    result = mobicoop.run_scenario(duration_s=0.05)
    me = os.getpid()
    kids, ports = _children(me), _listening(me)
    out = export_html(result, tmp_path / "a.html", system=system)
    assert out.stat().st_size > 100_000
    assert _children(me) == kids, "the export started a process"
    assert _listening(me) == ports, "the export opened a listening socket"
