"""Sweeps: resumable, identical rows locally and on a real Dask cluster, bad input."""

import csv
import os
import signal
import subprocess
import sys
import time

import pytest

import mobicoop
from mobicoop.studies.sweep import CSV_COLUMNS, make_grid, read_results, run_sweep

GRID = dict(
    controllers=["dynamic"], rates=[1000.0, 8.0], errors=[0.0, 0.3], seeds=[0], speeds=[1.0], duration_s=0.3
)


def rows_of(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_local_sweep_table_and_contract(tmp_path):
    cases = make_grid(**GRID)
    rows = run_sweep(cases, tmp_path / "a", workers=2, progress=False)
    assert len(rows) == 4
    table = rows_of(tmp_path / "a" / "results.csv")
    assert tuple(table[0]) == CSV_COLUMNS
    assert list(CSV_COLUMNS[:6]) == ["controller", "rate_hz", "inertia_error", "seed", "speed", "stable"]
    parsed = read_results(tmp_path / "a" / "results.csv")
    by = {(r["rate_hz"], r["inertia_error"]): r for r in parsed}
    assert by[(1000.0, 0.3)]["stable"] and not by[(8.0, 0.3)]["stable"]
    # deterministic: one process gives the same table, except the wall-time column
    run_sweep(cases, tmp_path / "b", workers=1, progress=False)
    strip = [r[:-1] for r in rows_of(tmp_path / "b" / "results.csv")]
    assert strip == [r[:-1] for r in table]


@pytest.mark.e2e
def test_dask_local_cluster_gives_the_same_table(tmp_path):
    import distributed  # the dask extra is part of the test extras: fail, do not skip

    cases = make_grid(**GRID)
    run_sweep(cases, tmp_path / "local", workers=1, progress=False)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, host="127.0.0.1", processes=True, dashboard_address=None
    ) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        run_sweep(cases, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
    a = [r[:-1] for r in rows_of(tmp_path / "local" / "results.csv")]
    b = [r[:-1] for r in rows_of(tmp_path / "dask" / "results.csv")]
    assert a == b


@pytest.mark.e2e
def test_kill_minus_nine_then_resume(tmp_path):
    out = tmp_path / "s"
    args = [
        sys.executable,
        "-m",
        "mobicoop",
        "sweep",
        "--controller",
        "dynamic",
        "--rates",
        "1000,500,250,125",
        "--inertia-errors",
        "0,0.3",
        "--duration",
        "0.4",
        "--out",
        str(out),
        "--workers",
        "1",
    ]
    proc = subprocess.Popen(
        args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    deadline = time.time() + 240
    while time.time() < deadline:
        done = list((out / "cases").glob("*.json")) if (out / "cases").exists() else []
        if len(done) >= 2:
            break
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    before = {p.name: p.stat().st_mtime_ns for p in (out / "cases").glob("*.json")}
    assert 2 <= len(before) < 8, before
    assert not (out / "results.csv").exists()
    r = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    after = {p.name: p.stat().st_mtime_ns for p in (out / "cases").glob("*.json")}
    assert len(after) == 8
    assert all(after[k] == v for k, v in before.items())  # finished cases not recomputed
    table = rows_of(out / "results.csv")
    keys = [tuple(row[:5]) for row in table[1:]]
    assert len(keys) == 8 and len(set(keys)) == 8  # every case exactly once
    assert not list((out / "cases").glob(".*.tmp"))


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--rates", ""], "empty"),
        (["--controller", "fuzzy"], "valid choices"),
        (["--inertia-errors", "a,b"], "comma-separated"),
        (["--scheduler", "tcp://127.0.0.1:9"], "cannot reach"),
    ],
)
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_sweep_bad_input(tmp_path, args, needle):
    t0 = time.time()
    r = subprocess.run(
        [sys.executable, "-m", "mobicoop", "sweep", "--out", str(tmp_path / "o"), "--duration", "0.1", *args],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2, r.stderr
    assert needle in r.stderr and "Traceback" not in r.stderr
    assert time.time() - t0 < 60
    assert not (tmp_path / "o" / "results.csv").exists()


def test_refuses_to_mix_sweeps(tmp_path):
    run_sweep(make_grid(["dynamic"], [1000.0], [0.0], [0], [1.0], 0.1), tmp_path, progress=False)
    with pytest.raises(mobicoop.ConfigurationError, match="different sweep"):
        run_sweep(make_grid(["dynamic"], [500.0], [0.0], [0], [1.0], 0.1), tmp_path, progress=False)


def test_core_modules_do_not_import_extras():
    code = (
        "import sys, mobicoop, mobicoop.studies.sweep, mobicoop.studies.paper, mobicoop.sim.simulator; "
        "bad = [m for m in ('dask', 'distributed', 'matplotlib', 'meshcat', 'mujoco') "
        "if m in sys.modules]; print(bad); assert not bad"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
