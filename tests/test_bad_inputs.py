"""Every bad input answered: one line on stderr, exit 2, nothing written (issue 16).

A table of cases over five categories: CLI flags, trajectory files, outputs, sweeps and
misuse of the Python API. CLI cases run in-process through ``mobicoop.cli.main`` in an
empty working folder; each asserts status 2, a single ``mobicoop: error:`` line naming
the problem (the needle), no traceback, and that the folder holds exactly what it held
before. A few cases run as real subprocesses. Then the process-level checks: no pool
worker outlives a ``kill -9`` of ``sweep``, two sweeps on one folder, the viewer's
listening address, and an HTML export that opens no socket.

Issue 24 added (each case under a hang bound, :data:`BOUND_S`): hostile input for the
readers (1 MB of escaped quotes, FIFOs, devices, folders), environment problems
(``MPLBACKEND``, ``NUMBA_DISABLE_JIT``), the CLI's limits on the API, damaged result
logs and malformed URDFs, the order of checks (``simulate --view --host BAD``); and, as
processes: the viewer against real websocket clients and a stopped server, SIGINT /
SIGTERM of ``sweep --workers 2``, ``paper`` and ``simulate``, edited inputs of a sweep,
false refusals, a broken pipe, a full stdout and a full disk.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import pytest

from mobicoop import cli
from mobicoop.exceptions import (
    ConfigurationError,
    MobicoopError,
    ModelError,
    ResultFileError,
    TrajectoryError,
)

# a torque-feasible split of the default motion: no feasibility warning line before an error
_FEASIBLE = ("--load-distribution", "min-norm")

pytestmark = pytest.mark.filterwarnings(
    "ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning"
)  # inside meshcat 0.3.2

GOOD_TRAJ = {"object": [{"t": 0}, {"t": 1.0, "position": [0, 0, 0.02]}]}
#: 1 MB of escaped quotes in an unterminated string (the old reader's regex backtracked
#: on it: 10 kB took 1.6 s, 40 kB 50 s).
HOSTILE = b'{"name": "' + b'\\"' * 500_000
#: Generous bound on any one case [s]: a hang fails the case, a slow machine does not.
BOUND_S = 120.0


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
    # ---------------------------------------------------------------- issue 24: hostile readers
    (
        "traj-escaped-quotes-1mb",
        ["simulate", "--trajectory", "t.json"],
        "not valid JSON",
        {"t.json": HOSTILE},
    ),
    (
        "traj-escaped-quotes-closed-1mb",
        ["simulate", "--trajectory", "t.json"],
        "'name' must be a string of at most",
        {"t.json": HOSTILE + b'"}'},
    ),
    (
        "traj-brackets-in-open-string",
        ["simulate", "--trajectory", "t.json"],
        "not valid JSON",
        {"t.json": b'{"name": "' + b"[" * 200_000},
    ),
    (
        "traj-backslash-at-end",
        ["simulate", "--trajectory", "t.json"],
        "not valid JSON",
        {"t.json": b'{"name": "\\'},
    ),
    ("traj-nul-bytes", ["simulate", "--trajectory", "t.json"], "not valid JSON", {"t.json": b"\0" * 1000}),
    ("traj-bom", ["simulate", "--trajectory", "t.json"], "not valid JSON", {"t.json": b"\xef\xbb\xbf{}"}),
    ("traj-fifo", ["simulate", "--trajectory", "pipe"], "FIFO", {"pipe": "fifo"}),
    (
        "traj-link-to-fifo",
        ["simulate", "--trajectory", "t.json"],
        "FIFO",
        {"pipe": "fifo", "t.json": "->pipe"},
    ),
    ("traj-dev-zero", ["simulate", "--trajectory", "/dev/zero"], "character device", {}),
    ("traj-dev-stdin", ["simulate", "--trajectory", "/dev/stdin"], "not a regular file", {}),
    ("gains-fifo", ["simulate", "--gains", "pipe"], "FIFO", {"pipe": "fifo"}),
    ("gains-dev-zero", ["simulate", "--gains", "/dev/zero"], "character device", {}),
    ("gains-directory", ["simulate", "--gains", "d"], "is a folder", {"d": "dir"}),
    ("gains-escaped-quotes-1mb", ["simulate", "--gains", "g.json"], "not valid JSON", {"g.json": HOSTILE}),
    (
        "gains-int-beyond-float",
        ["simulate", "--gains", "g.json"],
        "finite number",
        {"g.json": b'{"integral": 1' + b"0" * 400 + b"}"},
    ),
    ("gains-1e400", ["simulate", "--gains", "g.json"], "integral", {"g.json": b'{"integral": 1e400}'}),
    (
        "gains-deep",
        ["simulate", "--gains", "g.json"],
        "cap of 16",
        {"g.json": b'{"integral": ' + b"[" * 50_000 + b"]" * 50_000 + b"}"},
    ),
    ("sweep-traj-fifo", ["sweep", "--out", "o", "--trajectory", "pipe"], "FIFO", {"pipe": "fifo"}),
    (
        "sweep-traj-hostile",
        ["sweep", "--out", "o", "--trajectory", "t.json"],
        "not valid JSON",
        {"t.json": HOSTILE},
    ),
    ("sweep-gains-fifo", ["sweep", "--out", "o", "--gains", "pipe"], "FIFO", {"pipe": "fifo"}),
    (
        "sweep-manifest-fifo",
        ["sweep", "--out", "s", "--duration", "0.1"],
        "FIFO",
        {"s": "dir", "s/sweep.json": "fifo"},
    ),
    (
        "sweep-manifest-device",
        ["sweep", "--out", "s", "--duration", "0.1"],
        "character device",
        {"s": "dir", "s/sweep.json": "->/dev/zero"},
    ),
    (
        "sweep-manifest-folder",
        ["sweep", "--out", "s", "--duration", "0.1"],
        "is a folder",
        {"s": "dir", "s/sweep.json": "dir"},
    ),
    (
        "sweep-manifest-list",
        ["sweep", "--out", "s", "--duration", "0.1"],
        "not a sweep manifest",
        {"s": "dir", "s/sweep.json": b"[1, 2]"},
    ),
    (
        "sweep-manifest-hostile",
        ["sweep", "--out", "s", "--duration", "0.1"],
        "not a sweep manifest",
        {"s": "dir", "s/sweep.json": HOSTILE},
    ),
    # ---------------------------------------------------------------- issue 24: one set of limits
    ("speed-2e-3", ["simulate", "--speed", "2e-3", "--duration", "0.02"], "cap of 2000 s", {}),
    ("rate-1e400", ["simulate", "--rate", "1e400"], "control rate", {}),
    ("arms-33", ["simulate", "--arms", "33"], "--arms", {}),
    ("arms-int-beyond-float", ["simulate", "--arms", "9" * 400], "--arms", {}),
    ("seed-beyond-int64", ["simulate", "--seed", "9" * 30], "seed", {}),
    ("delay-beyond-float", ["simulate", "--delay-steps", "9" * 400], "delay_steps", {}),
    ("sweep-seed-beyond-int64", ["sweep", "--out", "o", "--seeds", "9" * 30], "seeds must be integers", {}),
    ("sweep-rate-1e400", ["sweep", "--out", "o", "--rates", "1e400"], "control rate", {}),
    (
        "sweep-speed-2e-3",
        ["sweep", "--out", "o", "--speeds", "2e-3", "--duration", "0.02"],
        "cap of 2000 s",
        {},
    ),
    ("sweep-arms-33", ["sweep", "--out", "o", "--arms", "33"], "--arms", {}),
    ("info-arms-33", ["info", "--arms", "33"], "--arms", {}),
    ("out-name-too-long", ["simulate", "--json", "a" * 256 + ".json"], "too long", {}),
    # ---------------------------------------------------------------- issue 24: order of checks
    (
        "view-host-unassigned",
        ["simulate", "--view", "--host", "10.255.255.1", "--duration", "0.05", "--json", "m.json"],
        "cannot listen",
        {},
    ),
    (
        "view-host-unknown-name",
        ["simulate", "--view", "--host", "nosuch.invalid", "--duration", "0.05", "--json", "m.json"],
        "not an address",
        {},
    ),
    (
        "view-host-bad-octets",
        ["simulate", "--view", "--host", "999.1.1.1", "--duration", "0.05"],
        "--host",
        {},
    ),
    ("view-host-empty", ["simulate", "--view", "--host", "", "--duration", "0.05"], "--host", {}),
    ("view-cmd-host-unassigned", ["view", "--host", "10.255.255.1", "--seconds", "0"], "cannot listen", {}),
]

# (id, argv, needle, environment): an environment problem is named, with the variable and the fix
ENV_CASES = [
    ("mpl-sweep", ["sweep", "--out", "o", "--duration", "0.1"], "MPLBACKEND", {"MPLBACKEND": "nosuch"}),
    ("mpl-paper", ["paper", "--out", "p", "--fast"], "MPLBACKEND", {"MPLBACKEND": "nosuch"}),
    ("numba-simulate", ["simulate", "--duration", "0.1"], "NUMBA_DISABLE_JIT", {"NUMBA_DISABLE_JIT": "1"}),
    (
        "numba-sweep",
        ["sweep", "--out", "o", "--duration", "0.1"],
        "NUMBA_DISABLE_JIT",
        {"NUMBA_DISABLE_JIT": "yes"},
    ),
    ("numba-paper", ["paper", "--out", "p", "--fast"], "unset NUMBA_DISABLE_JIT", {"NUMBA_DISABLE_JIT": "1"}),
    ("numba-bench", ["bench", "--json", "b.json", "--tiny"], "NUMBA_DISABLE_JIT", {"NUMBA_DISABLE_JIT": "1"}),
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


def _bounded(fn, seconds: float = BOUND_S):
    """``fn()`` in a thread, failing the test if it has not returned after ``seconds``
    (a hang), with its exception re-raised here."""
    box: dict = {}

    def run():
        try:
            box["value"] = fn()
        except BaseException as exc:  # noqa: BLE001 - handed to the test's thread
            box["error"] = exc

    th = threading.Thread(target=run, daemon=True)
    th.start()
    th.join(seconds)
    assert not th.is_alive(), f"no answer within {seconds:g} s (a hang)"
    if "error" in box:
        raise box["error"]
    return box["value"]


def _run_cli(argv, capsys) -> tuple[int, str]:
    def call():
        try:
            return cli.main(argv)
        except SystemExit as exc:  # argparse
            return exc.code

    rc = _bounded(call)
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
    from mobicoop.studies.sweep import check_plan

    return check_plan(_cfg(**kw))


def _parse(data):
    from mobicoop.model.trajectory import parse_trajectory

    return parse_trajectory(data, 6)


def _loads(raw):
    from mobicoop.model.trajectory import loads_strict

    return loads_strict(raw, "x")


def _grid(**kw):
    from mobicoop.studies.sweep import make_grid

    args = dict(
        controllers=["dynamic"], rates=[1000.0], errors=[0.0], seeds=[0], speeds=[1.0], duration_s=0.1
    )
    args.update(kw)
    return make_grid(**args)


def _sweep(cases, tmp, **kw):
    from mobicoop.studies.sweep import run_sweep

    return run_sweep(cases, tmp / "o", progress=False, **kw)


def _outputs(tmp, paths):
    from mobicoop.outputs import OutputSet

    return OutputSet({k: str(tmp / v) for k, v in paths.items()})


def _viewer_bad_host(tmp):
    from mobicoop.scenario import default_system
    from mobicoop.show.visualization import Viewer

    return Viewer(default_system(), host="")


def _probe(address):
    from mobicoop.studies.sweep import probe_scheduler

    return probe_scheduler(address, timeout=2.0)


def _trajectory_speed(speed):
    import numpy as np
    import pinocchio as pin

    from mobicoop.model.trajectory import Trajectory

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
    (
        "plan-not-a-config",
        lambda t: __import__("mobicoop.studies.sweep").studies.sweep.check_plan({}),
        ConfigurationError,
    ),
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


# ------------------------------------------------------------------- issue 24: API helpers
_INERTIA = '<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/>'


def _urdf_text(
    mass="1", inertia=_INERTIA, limit='lower="-1" upper="1" velocity="1" effort="1"', extra="", axis=""
):
    link = '<link name="{n}"><inertial><mass value="{m}"/>{i}</inertial></link>'
    return (
        '<robot name="r">'
        + link.format(n="base", m="1", i=_INERTIA)
        + link.format(n="a", m=mass, i=inertia)
        + link.format(n="b", m="1", i=_INERTIA)
        + link.format(n="tip", m="1", i=_INERTIA)
        + '<joint name="j1" type="revolute"><parent link="base"/><child link="a"/>'
        + f"{axis}<limit {limit}/></joint>"
        + '<joint name="j2" type="revolute"><parent link="a"/><child link="b"/>'
        + '<limit lower="-1" upper="1" '
        + 'velocity="1" effort="1"/></joint>'
        + '<joint name="j3" type="fixed"><parent link="b"/><child link="tip"/></joint>'
        + extra
        + "</robot>"
    )


def _from_urdf(tmp, text=None, special=None, base="base", tip="tip", **kw):
    """ArmSpec.from_urdf on a URDF written in a folder beside ``tmp`` (the case's own
    folder must stay untouched), or on ``special`` (a path)."""
    from mobicoop.model.arms import ArmSpec

    if special is not None:
        return ArmSpec.from_urdf(special, base, tip)
    d = Path(tempfile.mkdtemp(prefix="urdf-"))
    try:
        path = d / "u.urdf"
        path.write_text(text if text is not None else _urdf_text(**kw))
        return ArmSpec.from_urdf(path, base, tip)
    finally:
        shutil.rmtree(d, ignore_errors=True)


_CYCLE_OFF_BASE = (
    '<link name="x"/><link name="y"/>'
    '<joint name="c1" type="revolute"><parent link="x"/><child link="y"/>'
    '<limit lower="-1" upper="1" velocity="1" effort="1"/></joint>'
    '<joint name="c2" type="revolute"><parent link="y"/><child link="x"/>'
    '<limit lower="-1" upper="1" velocity="1" effort="1"/></joint>'
)
_FIXED_CYCLE = (
    '<link name="x"/><link name="y"/>'
    '<joint name="f1" type="fixed"><parent link="b"/><child link="x"/></joint>'
    '<joint name="f2" type="fixed"><parent link="x"/><child link="y"/></joint>'
    '<joint name="f3" type="fixed"><parent link="y"/><child link="x"/></joint>'
)

_SAVED: dict = {}


def _saved_arrays() -> dict:
    """The arrays of a short run's .npz log (made once)."""
    if not _SAVED:
        import numpy as np

        import mobicoop

        d = Path(tempfile.mkdtemp(prefix="npz-"))
        try:
            mobicoop.run_scenario(duration_s=0.01).save(d / "r.npz")
            with np.load(d / "r.npz") as z:
                _SAVED.update({k: z[k] for k in z.files})
        finally:
            shutil.rmtree(d, ignore_errors=True)
    return dict(_SAVED)


def _load(tmp, edit=None, raw=None, special=None, system=False):
    """SimulationResult.load of a damaged copy of a saved log (written beside ``tmp``)."""
    import numpy as np

    from mobicoop.record.results import SimulationResult

    if special is not None:
        return SimulationResult.load(special)
    d = Path(tempfile.mkdtemp(prefix="npz-"))
    try:
        path = d / "r.npz"
        if raw is not None:
            path.write_bytes(raw(_saved_bytes()) if callable(raw) else raw)
        else:
            arrays = _saved_arrays()
            edit(arrays)
            np.savez(path, **arrays)
        r = SimulationResult.load(path)
        return r.system() if system else r
    finally:
        shutil.rmtree(d, ignore_errors=True)


def _saved_bytes() -> bytes:
    import io

    import numpy as np

    buf = io.BytesIO()
    np.savez(buf, **_saved_arrays())
    return buf.getvalue()


def _set(key, value):
    import numpy as np

    def edit(d):
        d[key] = np.asarray(value)

    return edit


def _drop(key):
    return lambda d: d.pop(key)


def _fifo_in_temp(make):
    d = Path(tempfile.mkdtemp(prefix="fifo-"))
    p = d / "f"
    os.mkfifo(p)
    try:
        return make(p)
    finally:
        shutil.rmtree(d, ignore_errors=True)


BIG = 10**400
API_CASES += [
    # readers: regular files only, before any byte is read
    ("load-missing", lambda t: _load(t, special="/no/such.npz"), ResultFileError),
    ("load-fifo", lambda t: _fifo_in_temp(lambda p: _load(t, special=p)), ResultFileError),
    ("load-dev-zero", lambda t: _load(t, special="/dev/zero"), ResultFileError),
    ("load-folder", lambda t: _load(t, special="/"), ResultFileError),
    ("urdf-fifo", lambda t: _fifo_in_temp(lambda p: _from_urdf(t, special=p)), ModelError),
    ("urdf-dev-zero", lambda t: _from_urdf(t, special="/dev/zero"), ModelError),
    ("urdf-folder", lambda t: _from_urdf(t, special="/"), ModelError),
    ("urdf-missing", lambda t: _from_urdf(t, special="/no/such.urdf"), ModelError),
    ("loads-hostile-1mb", lambda t: _loads(HOSTILE), TrajectoryError),
    ("loads-hostile-closed-1mb", lambda t: _parse(_loads(HOSTILE + b'"}')), TrajectoryError),
    ("load-traj-fifo", lambda t: _fifo_in_temp(lambda p: _load_traj(p)), TrajectoryError),
    ("load-traj-dev-zero", lambda t: _load_traj("/dev/zero"), TrajectoryError),
    # SimulationResult.load: damaged or edited logs, one error class naming the file
    ("load-truncated", lambda t: _load(t, raw=lambda b: b[: len(b) // 2]), ResultFileError),
    ("load-text", lambda t: _load(t, raw=b"not an archive"), ResultFileError),
    ("load-empty", lambda t: _load(t, raw=b""), ResultFileError),
    ("load-npy", lambda t: _load(t, raw=_npy_bytes()), ResultFileError),
    ("load-pickled-entry", lambda t: _load(t, edit=_set("q", _object_array())), ResultFileError),
    ("load-no-f_h", lambda t: _load(t, edit=_drop("f_h")), ResultFileError),
    ("load-no-metadata", lambda t: _load(t, edit=_drop("metadata")), ResultFileError),
    ("load-no-t", lambda t: _load(t, edit=_drop("t")), ResultFileError),
    ("load-metadata-not-json", lambda t: _load(t, edit=_set("metadata", "{bad")), ResultFileError),
    ("load-metadata-list", lambda t: _load(t, edit=_set("metadata", "[1, 2]")), ResultFileError),
    ("load-metadata-number", lambda t: _load(t, edit=_set("metadata", 3.0)), ResultFileError),
    ("load-system-not-json", lambda t: _load(t, edit=_set("system", "{")), ResultFileError),
    ("load-f_h-2d", lambda t: _load(t, edit=_set("f_h", [[0.0] * 6] * 10)), ResultFileError),
    ("load-f_h-text", lambda t: _load(t, edit=_set("f_h", "x")), ResultFileError),
    ("load-series-short", lambda t: _load(t, edit=_set("q", [[0.0] * 23])), ResultFileError),
    ("load-stable-text", lambda t: _load(t, edit=_set("stable", "yes")), ResultFileError),
    (
        "load-wall-time-text",
        lambda t: _load(t, edit=_set("metadata", '{"wall_time_s": "x"}')),
        ResultFileError,
    ),
    (
        "load-system-1000-arms",
        lambda t: _load(t, edit=_set("system", '{"arm": "puma560", "n_arms": 1000}'), system=True),
        ConfigurationError,
    ),
    (
        "load-system-arm-unknown",
        lambda t: _load(t, edit=_set("system", '{"arm": "nosuch", "n_arms": 2}'), system=True),
        ConfigurationError,
    ),
    # ArmSpec.from_urdf: every malformed URDF refused, naming the element
    ("urdf-not-xml", lambda t: _from_urdf(t, text="<robot"), ModelError),
    ("urdf-root-not-robot", lambda t: _from_urdf(t, text="<sdf/>"), ModelError),
    ("urdf-cycle-off-base", lambda t: _from_urdf(t, extra=_CYCLE_OFF_BASE, tip="y"), ModelError),
    ("urdf-fixed-cycle", lambda t: _from_urdf(t, extra=_FIXED_CYCLE), ModelError),
    (
        "urdf-two-parents",
        lambda t: _from_urdf(
            t, extra='<joint name="j4" type="fixed"><parent link="base"/><child link="b"/></joint>'
        ),
        ModelError,
    ),
    (
        "urdf-joint-no-child",
        lambda t: _from_urdf(t, extra='<joint name="j9" type="fixed"><parent link="b"/></joint>'),
        ModelError,
    ),
    (
        "urdf-joint-unknown-link",
        lambda t: _from_urdf(
            t, extra='<joint name="j9" type="fixed"><parent link="b"/><child link="zz"/></joint>'
        ),
        ModelError,
    ),
    ("urdf-joint-no-name", lambda t: _from_urdf(t, extra='<joint type="fixed"/>'), ModelError),
    ("urdf-duplicate-link", lambda t: _from_urdf(t, extra='<link name="a"/>'), ModelError),
    ("urdf-mass-text", lambda t: _from_urdf(t, mass="heavy"), ModelError),
    ("urdf-mass-negative", lambda t: _from_urdf(t, mass="-3"), ModelError),
    ("urdf-mass-nan", lambda t: _from_urdf(t, mass="nan"), ModelError),
    ("urdf-mass-inf", lambda t: _from_urdf(t, mass="inf"), ModelError),
    ("urdf-no-inertia", lambda t: _from_urdf(t, inertia=""), ModelError),
    (
        "urdf-inertia-attribute-missing",
        lambda t: _from_urdf(t, inertia='<inertia ixx="1" iyy="1" izz="1"/>'),
        ModelError,
    ),
    (
        "urdf-inertia-text",
        lambda t: _from_urdf(t, inertia=_INERTIA.replace('ixx="1"', 'ixx="big"')),
        ModelError,
    ),
    (
        "urdf-inertia-negative",
        lambda t: _from_urdf(t, inertia=_INERTIA.replace('ixx="1"', 'ixx="-1"')),
        ModelError,
    ),
    (
        "urdf-inertia-indefinite",
        lambda t: _from_urdf(t, inertia=_INERTIA.replace('ixy="0"', 'ixy="5"')),
        ModelError,
    ),
    (
        "urdf-inertia-nan",
        lambda t: _from_urdf(t, inertia=_INERTIA.replace('izz="1"', 'izz="nan"')),
        ModelError,
    ),
    (
        "urdf-limit-text",
        lambda t: _from_urdf(t, limit='lower="low" upper="1" velocity="1" effort="1"'),
        ModelError,
    ),
    (
        "urdf-limit-nan",
        lambda t: _from_urdf(t, limit='lower="nan" upper="1" velocity="1" effort="1"'),
        ModelError,
    ),
    ("urdf-axis-zero", lambda t: _from_urdf(t, axis='<axis xyz="0 0 0"/>'), ModelError),
    ("urdf-axis-two-numbers", lambda t: _from_urdf(t, axis='<axis xyz="0 1"/>'), ModelError),
    # the API under the CLI's limits, checked before any work
    ("run-speed-2e-3", lambda t: _run(speed=2e-3, duration_s=0.02), ConfigurationError),
    ("run-hold-huge", lambda t: _run(hold_s=1e9), ConfigurationError),
    ("run-rate-int-beyond-float", lambda t: _run(rate_hz=BIG), ConfigurationError),
    ("run-duration-int-beyond-float", lambda t: _run(duration_s=BIG), ConfigurationError),
    ("run-seed-beyond-int64", lambda t: _run(seed=2**64, duration_s=0.01), ConfigurationError),
    ("run-arms-int-beyond-float", lambda t: _run(n_arms=BIG), ConfigurationError),
    ("run-gains-int-beyond-float", lambda t: _run(gains={"integral": BIG}), ConfigurationError),
    ("run-sensors-text", lambda t: _run(sensors="x", duration_s=0.01), ConfigurationError),
    ("run-system-text", lambda t: _run(system="x", duration_s=0.01), ConfigurationError),
    ("run-trajectory-int", lambda t: _run(trajectory=5, duration_s=0.01), ConfigurationError),
    ("run-unknown-field", lambda t: _run(fooo=1), ConfigurationError),
    (
        "run-numba-disabled",
        lambda t: _with_env({"NUMBA_DISABLE_JIT": "1"}, lambda: _run(duration_s=0.01)),
        MobicoopError,
    ),
    ("load-system-1000", lambda t: _load_system("puma560", 1000), ModelError),
    ("load-system-int-beyond-float", lambda t: _load_system("puma560", BIG), ModelError),
    ("system-description-1000", lambda t: _describe({"arm": "puma560", "n_arms": 1000}), ConfigurationError),
    ("system-description-text-arms", lambda t: _describe({"n_arms": "2"}), ConfigurationError),
    ("system-description-list", lambda t: _describe([1]), ConfigurationError),
    ("grid-rates-text", lambda t: _grid(rates=["a"]), ConfigurationError),
    ("grid-rates-not-a-list", lambda t: _grid(rates=5), ConfigurationError),
    ("grid-rates-string", lambda t: _grid(rates="1000"), ConfigurationError),
    ("grid-rate-int-beyond-float", lambda t: _grid(rates=[BIG]), ConfigurationError),
    ("grid-seed-beyond-int64", lambda t: _grid(seeds=[2**63]), ConfigurationError),
    ("parse-n-internal-huge", lambda t: _parse_n(GOOD_TRAJ, BIG), TrajectoryError),
    ("parse-n-internal-text", lambda t: _parse_n(GOOD_TRAJ, "6"), TrajectoryError),
    ("export-html-not-a-result", lambda t: _export("x", t), ConfigurationError),
]


def _load_traj(path):
    from mobicoop.model.trajectory import load_trajectory

    return load_trajectory(path, 6)


def _npy_bytes() -> bytes:
    import io

    import numpy as np

    buf = io.BytesIO()
    np.save(buf, np.zeros(3))
    return buf.getvalue()


def _object_array():
    import numpy as np

    a = np.empty(2, dtype=object)
    a[:] = [{"x": 1}, None]
    return a


def _run(**kw):
    from mobicoop.scenario import run_scenario

    return run_scenario(**kw)


def _with_env(env: dict, fn):
    old = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        return fn()
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _load_system(arm, n):
    from mobicoop.model.system import load_system

    return load_system(arm, n)


def _describe(desc):
    from mobicoop.scenario import system_from_description

    return system_from_description(desc)


def _parse_n(data, n):
    from mobicoop.model.trajectory import parse_trajectory

    return parse_trajectory(data, n)


def _export(result, tmp):
    from mobicoop.show.visualization import export_html

    return export_html(result, tmp / "a.html")


@pytest.mark.parametrize("call,exc", [c[1:] for c in API_CASES], ids=[c[0] for c in API_CASES])
def test_api_misuse(tmp_path, call, exc):
    before = _snapshot(tmp_path)
    with pytest.raises(exc) as info:
        _bounded(lambda: call(tmp_path))
    msg = str(info.value)
    assert msg and len(msg.splitlines()) == 1 and len(msg) < 400, msg
    assert _snapshot(tmp_path) == before


@pytest.mark.parametrize("argv,needle,env", [c[1:] for c in ENV_CASES], ids=[c[0] for c in ENV_CASES])
def test_environment_problem_is_named(tmp_path, monkeypatch, capsys, argv, needle, env):
    """An unusable environment: one line naming the variable and the fix, not "a bug",
    before any work (nothing written)."""
    import matplotlib.figure  # noqa: F401 - already imported: the variable is still checked

    monkeypatch.chdir(tmp_path)
    for k, v in env.items():
        monkeypatch.setenv(k, v)
    rc, err = _run_cli(argv, capsys)
    assert rc == 2, err
    _assert_one_line(err, needle)
    assert "bug" not in err and ("unset" in err or "set it" in err)
    assert list(tmp_path.iterdir()) == []


def test_at_least_a_hundred_cases():
    assert len(CLI_CASES) + len(API_CASES) >= 100
    assert len(CLI_CASES) + len(API_CASES) + len(ENV_CASES) >= 205 + 80  # issue 24: 80 more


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
    from mobicoop.record import results

    monkeypatch.chdir(tmp_path)

    def fail(self, path):
        raise OSError(27, "File too large", str(path))

    monkeypatch.setattr(results.SimulationResult, "save", fail)
    # min-norm: a torque-feasible motion, so that stderr holds the error line alone (the
    # default equal split warns first that it needs 1.2 of joint 5's rating)
    rc, err = _run_cli(
        [
            "simulate",
            "--duration",
            "0.01",
            "--load-distribution",
            "min-norm",
            "--json",
            "m.json",
            "--log",
            "r.npz",
        ],
        capsys,
    )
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
@pytest.mark.e2e  # long: runs in the end-to-end lane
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
            "--load-distribution",
            "min-norm",  # torque-feasible: no warning line before the error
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
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_subprocess_bad_input(tmp_path, args, needle):
    r = _cli_proc(*args, cwd=tmp_path)
    assert r.returncode == 2
    _assert_one_line(r.stderr, needle)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.e2e  # long: runs in the end-to-end lane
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


@pytest.mark.e2e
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


@pytest.mark.e2e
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


@pytest.mark.e2e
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


@pytest.mark.e2e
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
    from mobicoop.show.visualization import Viewer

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
    from mobicoop.show.visualization import export_html

    result = mobicoop.run_scenario(duration_s=0.05)
    me = os.getpid()
    kids, ports = _children(me), _listening(me)
    out = export_html(result, tmp_path / "a.html", system=system)
    assert out.stat().st_size > 100_000
    assert _children(me) == kids, "the export started a process"
    assert _listening(me) == ports, "the export opened a listening socket"


# ------------------------------------------------------------------- issue 24: the viewer
def _ws_handshake(port: int, path: str = "/", host: str | None = None, origin: bool = True) -> socket.socket:
    """A real websocket client's opening handshake on 127.0.0.1 (raw socket)."""
    s = socket.create_connection(("127.0.0.1", port), timeout=10)
    host = host or f"127.0.0.1:{port}"
    head = f"GET {path} HTTP/1.1\r\nHost: {host}\r\n"
    if origin:
        head += f"Origin: http://{host}\r\n"
    head += (
        "Upgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
        "Sec-WebSocket-Version: 13\r\n\r\n"
    )
    s.sendall(head.encode())
    return s


def _port_token(viewer) -> tuple[int, str]:
    url = viewer.url()
    return int(url.split("://", 1)[1].split("/", 1)[0].rsplit(":", 1)[1]), url.split("#token=", 1)[1]


@pytest.mark.parametrize("how", ["close", "reset"])
def test_viewer_survives_websockets_closing_right_after_the_handshake(system, how):
    """Two real websocket clients that close right after the handshake (cleanly, or with a
    TCP reset) while the server sends them the scene: the viewer keeps answering (the old
    server's forward raised, its ZMQ socket never replied and the viewer waited for ever)."""
    import struct

    from mobicoop.show.visualization import Viewer

    with Viewer(system) as v:
        port, token = _port_token(v)
        for _ in range(2):
            s = _ws_handshake(port, f"/?token={token}")
            assert s.recv(12).startswith(b"HTTP/1.1 101"), "the handshake with the token was refused"
            if how == "reset":
                s.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
            s.close()
        _bounded(lambda: [v.display(system.q0) for _ in range(30)], 60.0)
        # and a client that stays keeps getting the drawing commands
        s = _ws_handshake(port, f"/?token={token}")
        assert s.recv(12).startswith(b"HTTP/1.1 101")
        _bounded(lambda: v.display(system.q0), 60.0)
        s.settimeout(10)
        assert s.recv(65536), "no drawing command reached the open websocket"
        s.close()


def test_viewer_websocket_needs_the_token_and_its_own_host(system):
    """The websocket is accepted only with the viewer's token in its URL and a Host header
    naming the viewer's own address (a DNS-rebinding page sends its own name)."""
    from mobicoop.show.visualization import Viewer

    with Viewer(system) as v:
        port, token = _port_token(v)
        cases = {
            "no token": dict(path="/"),
            "wrong token": dict(path="/?token=" + "0" * 64),
            "short token": dict(path="/?token=" + token[:10]),
            "rebinding host": dict(path=f"/?token={token}", host=f"attacker.example:{port}"),
            "no origin": dict(path=f"/?token={token}", origin=False),
        }
        for name, kw in cases.items():
            with _ws_handshake(port, **kw) as s:
                assert s.recv(64).startswith(b"HTTP/1.1 403"), name
        with _ws_handshake(port, f"/?token={token}", host=f"localhost:{port}") as s:
            assert s.recv(12).startswith(b"HTTP/1.1 101")
        # the page reads the token from the URL's fragment, which no request carries
        assert "#token=" in v.url() and "?token" not in v.url().split("#")[0]


def test_viewer_command_channel_is_private(system):
    """The command socket is a Unix socket in a folder of mode 0700; a command without the
    token (another local process) is refused and not applied; the token is on no command
    line."""
    import zmq

    from mobicoop.show.visualization import Viewer

    with Viewer(system) as v:
        window = v.vis.window
        assert window.zmq_url.startswith("ipc://")
        folder = os.path.dirname(window.zmq_url[len("ipc://") :])
        assert os.stat(folder).st_mode & 0o777 == 0o700
        _, token = _port_token(v)
        cmdline = Path(f"/proc/{window.server_proc.pid}/cmdline").read_bytes()
        assert token.encode() not in cmdline
        before = v.static_html()
        other = zmq.Context.instance().socket(zmq.REQ)
        other.setsockopt(zmq.LINGER, 0)
        other.setsockopt(zmq.RCVTIMEO, 10_000)
        other.connect(window.zmq_url)
        try:
            other.send_multipart([b"delete", b"/mobicoop", b"\x80"])
            assert other.recv() == b"error: unauthorized"
            other.send_multipart([b"0" * 64, b"delete", b"/mobicoop", b"\x80"])
            assert other.recv() == b"error: unauthorized"
        finally:
            other.close()
        assert v.static_html() == before, "a command without the token changed the scene"
    assert not os.path.exists(folder), "the private folder outlived the viewer"
    assert not any(Path(tempfile.gettempdir()).glob(f"{Path(folder).name}*"))


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_stuck_viewer_server_ends_the_viewer_with_one_line(system):
    """A server that stops answering (SIGSTOP): the next command raises ViewerTimeout, one
    line, within the bound; the viewer is closed and its server killed."""
    from mobicoop.show._viewer_server import TIMEOUT_S, ViewerTimeout
    from mobicoop.show.visualization import Viewer

    v = Viewer(system)
    proc = v.vis.window.server_proc
    try:
        os.kill(proc.pid, signal.SIGSTOP)
        with pytest.raises(ViewerTimeout) as info:
            _bounded(lambda: v.display(system.q0), 10 * TIMEOUT_S)
        msg = str(info.value)
        assert len(msg.splitlines()) == 1 and "did not answer" in msg
        with pytest.raises(ViewerTimeout):  # closed: no second wait
            _bounded(lambda: v.display(system.q0), 2 * TIMEOUT_S)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.kill(proc.pid, signal.SIGCONT)
        v.close()
    assert proc.poll() is not None, "the stuck server outlived the viewer"


# ------------------------------------------------------------------- issue 24: interrupts
def _tmp_files(root: Path) -> list[str]:
    return sorted(
        str(p.relative_to(root))
        for p in root.rglob("*")
        if p.name.endswith(".tmp") or p.name.startswith(".staging-") or p.name.startswith(".old-")
    )


def _signal_when(proc, ready, sig, limit_s: float = 240.0) -> float:
    deadline = time.monotonic() + limit_s
    while time.monotonic() < deadline and not ready():
        assert proc.poll() is None, "the run ended before the signal"
        time.sleep(0.05)
    assert ready(), "the run never reached the state to interrupt"
    t0 = time.monotonic()
    proc.send_signal(sig)
    return t0


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_interrupt_stops_a_pool_sweep_and_keeps_finished_cases(tmp_path, sig, code):
    """SIGINT / SIGTERM of ``sweep --workers 2`` once a case has finished: the queued cases
    are cancelled (the sweep ends long before they could run), one line, exit 130 / 143,
    no temporary file, no worker left; the finished cases are kept and a rerun resumes
    (the kept case files are not rewritten)."""
    out = tmp_path / "s"
    rates = "1000,900,800,700,600,500,400,300"
    args = [sys.executable, "-m", "mobicoop", "sweep", "--rates", rates, "--duration", "4"]
    args += ["--out", str(out), "--workers", "2"]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env())
    try:
        cases = out / "cases"
        t0 = _signal_when(proc, lambda: cases.is_dir() and any(cases.glob("*.json")), sig)
        workers = _children(proc.pid)
        _, err = proc.communicate(timeout=60)
        took = time.monotonic() - t0
    finally:
        with contextlib.suppress(ProcessLookupError):
            proc.kill()
    assert proc.returncode == code, err
    _assert_interrupted(err, signal.Signals(sig).name)
    assert took < 30, f"the sweep took {took:.1f} s to stop"  # a generous bound: 8 cases queued
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(_alive(w) for w in workers):
        time.sleep(0.1)
    assert not [w for w in workers if _alive(w)], "pool workers outlived the interrupted sweep"
    assert _tmp_files(out) == []
    kept = {p.name: p.stat().st_mtime_ns for p in cases.glob("*.json")}
    assert 1 <= len(kept) < 8, kept
    r = subprocess.run(
        [*args[:-2], "--workers", "1"], capture_output=True, text=True, env=_env(), timeout=600
    )
    assert r.returncode == 0, r.stderr
    assert {p.name: p.stat().st_mtime_ns for p in cases.glob("*.json") if p.name in kept} == kept
    assert len(list(cases.glob("*.json"))) == 8


def _assert_interrupted(err: str, name: str) -> None:
    lines = [ln for ln in err.strip().splitlines() if ln.startswith("mobicoop:")]
    assert lines and lines[-1].startswith(f"mobicoop: interrupted ({name})"), err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_sigterm_stops_paper_keeps_finished_runs_and_leaves_no_staging(tmp_path):
    """SIGTERM of ``paper --fast`` once a run is cached: exit 143 with one line, no staging
    folder, no temporary file, the previous results untouched and the finished runs kept
    in .paper-cache for a rerun."""
    out = tmp_path / "p"
    out.mkdir()
    (out / "summary.json").write_text('{"old": true}')
    args = [sys.executable, "-m", "mobicoop", "paper", "--out", str(out), "--fast", "--workers", "2"]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env())
    cache = out / ".paper-cache"
    try:
        _signal_when(proc, lambda: cache.is_dir() and any(cache.glob("*.json")), signal.SIGTERM, 400.0)
        _, err = proc.communicate(timeout=60)
    finally:
        with contextlib.suppress(ProcessLookupError):
            proc.kill()
    assert proc.returncode == 143, err
    _assert_interrupted(err, "SIGTERM")
    assert _tmp_files(out) == []
    assert (out / "summary.json").read_text() == '{"old": true}'
    cached = list(cache.glob("*.json"))
    assert cached and all(json.loads(p.read_text())["runs"] >= 1 for p in cached)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="signals")
def test_sigterm_of_simulate_leaves_no_temporary_file(tmp_path):
    out = tmp_path / "o"
    out.mkdir()
    args = [sys.executable, "-m", "mobicoop", "simulate", "--duration", "30", "--json", str(out / "m.json")]
    args += ["--log", str(out / "run.npz")]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env())
    try:
        _signal_when(proc, lambda: len(list(out.glob("*.tmp"))) == 2, signal.SIGTERM)
        # the outputs are reserved before the run starts: after an edit of the compiled
        # code the signal can land in Numba's first compilation (a minute or more on 2
        # busy cores), which the handler waits out; what is tested is the exit, not its speed
        _, err = proc.communicate(timeout=300)
    finally:
        with contextlib.suppress(ProcessLookupError):
            proc.kill()
    assert proc.returncode == 143, err
    _assert_interrupted(err, "SIGTERM")
    assert list(out.iterdir()) == []


# ------------------------------------------------------------------- issue 24: stale results
def _mini_traj(z: float) -> dict:
    return {"object": [{"t": 0}, {"t": 0.3, "position": [0, 0, z]}]}


def test_editing_the_trajectory_file_reruns_the_cases(tmp_path):
    """The sweep's case files are keyed by the content of the trajectory file, not its
    path: an edit reruns the cases (rows change); no edit reruns nothing."""
    from mobicoop.studies.sweep import run_sweep

    traj = tmp_path / "t.json"
    traj.write_text(json.dumps(_mini_traj(0.005)))
    cases = _grid(rates=[1000.0, 500.0], duration_s=0.2, options={"trajectory": str(traj)})
    out = tmp_path / "o"
    first = run_sweep(cases, out, progress=False)
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()}
    again = run_sweep(cases, out, progress=False)
    assert again == first
    assert {p.name: p.stat().st_mtime_ns for p in (out / "cases").iterdir()} == stamps
    traj.write_text(json.dumps(_mini_traj(0.05)))  # same path, another motion
    edited = run_sweep(cases, out, progress=False)
    assert [r["object_position_error_max_m"] for r in edited] != [
        r["object_position_error_max_m"] for r in first
    ]
    assert all(p.stat().st_mtime_ns != stamps[p.name] for p in (out / "cases").iterdir())


def test_editing_the_gains_reruns_the_cases_and_nothing_else(tmp_path):
    from mobicoop.studies.sweep import input_digest, run_sweep

    out = tmp_path / "o"
    a = _grid(rates=[1000.0], duration_s=0.1, options={"gains": {"integral": 1.0}})
    b = _grid(rates=[1000.0], duration_s=0.1, options={"gains": {"integral": 3.0}})
    assert input_digest(a[0]) != input_digest(b[0])
    first = run_sweep(a, out, progress=False)
    second = run_sweep(b, out, progress=False)  # the same grid: not "a different sweep"
    assert first[0]["internal_force_error_max_N"] != second[0]["internal_force_error_max_N"]


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_a_corrupted_case_file_is_recomputed(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = ["sweep", "--duration", "0.05", "--out", "s", "--rates", "1000,500"]
    rc, err = _run_cli(argv, capsys)
    assert rc == 0, err
    case = next((tmp_path / "s" / "cases").iterdir())
    good = json.loads(case.read_text())
    for damage in (b"{broken", b"[1, 2]", b"\xff\xfe", b'{"stable": true}'):
        case.write_bytes(damage)
        rc, err = _run_cli(argv, capsys)
        assert rc == 0 and "bug" not in err, err
        row = json.loads(case.read_text())
        assert row.pop("wall_time_s") > 0 and row == {k: v for k, v in good.items() if k != "wall_time_s"}


# ------------------------------------------------------------------- issue 24: false refusals
def test_waypoints_a_millisecond_apart_in_binary_are_accepted():
    spec = _parse({"object": [{"t": 0}, {"t": 0.008}, {"t": 0.009, "position": [0, 0, 0.001]}]})
    assert list(spec.object_times) == [0.0, 0.008, 0.009]
    with pytest.raises(TrajectoryError, match="apart"):
        _parse({"object": [{"t": 0}, {"t": 0.008}, {"t": 0.0089}]})


def test_a_240_character_output_name_is_written(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    name = "a" * 235 + ".json"
    rc, err = _run_cli(["simulate", "--duration", "0.02", "--json", name], capsys)
    assert rc == 0, err
    assert [p.name for p in tmp_path.iterdir()] == [name]


def test_two_rates_that_print_alike_are_two_cases():
    cases = _grid(rates=[1000.0000001, 1000.0000002])
    ids = [c.case_id for c in cases]
    assert len(set(ids)) == 2
    assert _grid(rates=[1000.0])[0].case_id == "dynamic_r1000_e0_s0_v1"  # usual ids unchanged


# ------------------------------------------------------------------- issue 24: "no output"
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_broken_pipe_leaves_no_file_and_says_so(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "mobicoop", "simulate", "--duration", "0.02", *_FEASIBLE, "--json", "m.json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=_env(),
        cwd=tmp_path,
    )
    proc.stdout.close()  # the reader went away
    err = proc.stderr.read().decode()
    proc.stderr.close()
    assert proc.wait(timeout=120) == 2
    _assert_one_line(err, "broken pipe")
    assert "no output file was written" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_full_stdout_leaves_no_file(tmp_path):
    with open("/dev/full", "w") as full:
        r = subprocess.run(
            [sys.executable, "-m", "mobicoop", "simulate", "--duration", "0.02", *_FEASIBLE]
            + ["--json", "m.json"],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
            env=_env(),
            cwd=tmp_path,
            timeout=120,
        )
    assert r.returncode == 2
    _assert_one_line(r.stderr, "No space left on device")
    assert list(tmp_path.iterdir()) == []


@pytest.fixture
def full_disk():
    """A 4 kB tmpfs (one page: a sweep manifest fits, a case file does not); root only."""
    if os.geteuid() != 0 or not sys.platform.startswith("linux"):
        pytest.skip("mounting a tmpfs needs root on Linux")
    d = Path(tempfile.mkdtemp(prefix="full-"))
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4k", "tmpfs", str(d)], capture_output=True)
    if r.returncode != 0:
        d.rmdir()
        pytest.skip(f"cannot mount a tmpfs: {r.stderr.decode()[:100]}")
    try:
        yield d
    finally:
        subprocess.run(["umount", str(d)], check=False)
        shutil.rmtree(d, ignore_errors=True)


def test_full_disk_sweep_leaves_nothing(full_disk, capsys):
    rc, err = _run_cli(["sweep", "--duration", "0.05", "--out", str(full_disk / "s")], capsys)
    assert rc == 2
    _assert_one_line(err, "No space left on device")
    assert "no output was written" in err
    assert list(full_disk.iterdir()) == [], "the sweep left its manifest on a full disk"


# ------------------------------------------------------------------- issue 24: progress
def test_sweep_bar_counts_cases(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("MOBICOOP_PROGRESS", "1")
    monkeypatch.chdir(tmp_path)
    rc, err = _run_cli(["sweep", "--duration", "0.05", "--out", "s", "--rates", "1000,500,250"], capsys)
    assert rc == 0
    assert "3/3" in err and "case" in err


def test_paper_bar_counts_bisection_steps_and_cached_runs(tmp_path):
    """A bisection ticks once per simulated point (both criteria share them), within the
    bar's estimate; a cached answer ticks the same count without running."""
    from mobicoop.studies import paper

    plan = paper.PaperPlan.fast()
    plan = paper.PaperPlan(**{**plan.__dict__, "duration_s": 0.1, "error_resolution": 0.2})
    start = paper._TICKED[0]
    lim = paper._cached(tmp_path, paper.bisect_limit, "dynamic_max_inertia_error", plan, 0)
    ran = paper._TICKED[0] - start
    points = {p["value"] for c in ("ok", "bounded") for p in lim[c]["evaluated"]}
    assert ran == len(points) >= 1
    assert ran <= paper._bisection_runs(*plan.error_range, plan.error_resolution)
    (entry,) = tmp_path.glob("bisect_limit-*.json")
    assert json.loads(entry.read_text())["runs"] == ran
    start = paper._TICKED[0]
    assert paper._cached(tmp_path, paper.bisect_limit, "dynamic_max_inertia_error", plan, 0) == lim
    assert paper._TICKED[0] - start == ran


# ------------------------------------------------------------------- an interruption inside C
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="SIGALRM, setitimer")
@pytest.mark.parametrize("sig,exc", [(signal.SIGTERM, "Interrupted"), (signal.SIGINT, "KeyboardInterrupt")])
def test_an_interruption_inside_a_c_callback_is_not_lost(sig, exc):
    """SIGTERM or SIGINT while C code calls back into Python (Numba's compiler does, through
    a ctypes callback) raises where it cannot propagate: Python prints "Exception ignored"
    and the run went on to its end. It is raised again in plain Python, with no such line."""
    code = f"""
import ctypes, os, signal, time
from mobicoop._procs import interrupts_as_exceptions
# as in a terminal: a job started in the background (nohup, &) inherits SIGINT ignored
signal.signal(signal.SIGINT, signal.default_int_handler)
CB = ctypes.CFUNCTYPE(None)
def callback():
    os.kill(os.getpid(), {int(sig)})
    for _ in range(200000):  # the handler runs here, inside the callback
        pass
try:
    with interrupts_as_exceptions():
        CB(callback)()
        t = time.monotonic()
        while time.monotonic() - t < 5:
            pass
    print("went on")
except BaseException as e:
    print(type(e).__name__)
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=_env())
    assert r.stdout.split() == [exc], (r.stdout, r.stderr)
    assert "Exception ignored" not in r.stderr, r.stderr


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="SIGALRM, setitimer")
def test_the_interrupt_handlers_leave_other_users_alone():
    """From a thread other than the main one the block installs nothing and restores
    nothing; an alarm armed before the block (pytest-timeout's, signal.alarm's) is not
    taken over or cancelled."""
    code = """
import signal, sys, threading, time
from mobicoop._procs import interrupts_as_exceptions
hook = sys.unraisablehook
done = []
def worker():
    with interrupts_as_exceptions():
        time.sleep(0.2)
    done.append(sys.unraisablehook is hook)
with interrupts_as_exceptions():
    t = threading.Thread(target=worker); t.start(); time.sleep(0.05)
t.join()
alarm_default = signal.getsignal(signal.SIGALRM) == signal.SIG_DFL
print("restored", done == [True] and sys.unraisablehook is hook and alarm_default)
fired = []
signal.signal(signal.SIGALRM, lambda *a: fired.append(1))
signal.setitimer(signal.ITIMER_REAL, 0.3)
with interrupts_as_exceptions():
    pass
time.sleep(0.5)
print("alarm", fired == [1])
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=_env())
    assert r.stdout.split() == ["restored", "True", "alarm", "True"], (r.stdout, r.stderr)
