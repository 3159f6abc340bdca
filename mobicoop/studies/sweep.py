"""Parameter sweeps: grids of independent, deterministic runs, local or on a Dask cluster.

A sweep is a grid over controller x rate x inertia error x seed x speed. Each finished
case is written atomically to ``OUT/cases/<case id>.json`` the moment it completes;
rerunning the same command (after a crash or ``kill -9``) recomputes only the missing
cases, and ``results.csv`` always holds every case exactly once, in grid order.
``OUT/sweep.json`` records the grid: an output folder holding another sweep is refused.

Local runs use a process pool (``workers``) whose workers die with the sweep
(:mod:`mobicoop._procs`); ``scheduler="tcp://HOST:PORT"`` sends the same function to a
Dask distributed scheduler (the ``dask`` extra). Either way a case is computed by
:func:`run_case`, so the same case gives the same row wherever it runs.

Nothing is created before the whole sweep is validated: the grid size
(:data:`MAX_CASES`), every case's plan (:func:`check_plan`: control rate against the
physics rate, at least one control instant, caps on samples and on the trajectory's
span), the output folder and the scheduler (connected and its Dask handshake read within
:data:`SCHEDULER_TIMEOUT_S`). Then the folder is locked: ``sweep.json`` is created
exclusively (``O_CREAT | O_EXCL``), so of two sweeps with different grids on one folder
only one passes, and an advisory lock (``flock`` on ``OUT/.sweep.lock``, released by the
kernel when the process dies) lets only one sweep run in a folder at a time. Stale
temporary files of a killed run are removed.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import sys
import time
import warnings
from collections.abc import Sequence
from concurrent.futures import as_completed
from dataclasses import asdict, dataclass
from pathlib import Path

from .. import _procs
from ..exceptions import ConfigurationError, MobicoopError
from ..outputs import check_folder, lock_folder, remove_stale_temps, write_atomic
from ..plan import (  # noqa: F401 - the run caps, here for the sweep's callers
    MAX_ARMS,
    MAX_DELAY_STEPS,
    MAX_PHYSICS_STEPS,
    MAX_SEED,
    MAX_TRAJECTORY_SPAN_S,
)
from ..plan import check_plan as _check_plan
from ..record.results import strict_json
from ..scenario import CONTROLLERS, ScenarioConfig
from .sweep_csv import CASE_KEYS, CSV_COLUMNS, read_results, write_csv
from .sweep_dask import SCHEDULER_TIMEOUT_S, probe_scheduler, run_dask

__all__ = [
    "Case",
    "make_grid",
    "run_case",
    "run_sweep",
    "CSV_COLUMNS",
    "read_results",
    "check_plan",
    "input_digest",
    "code_digest",
    "probe_scheduler",
    "MAX_CASES",
    "MAX_PHYSICS_STEPS",
    "MAX_TRAJECTORY_SPAN_S",
    "MAX_ARMS",
    "MAX_WORKERS",
    "SCHEDULER_TIMEOUT_S",
]

#: Most cases in one sweep.
MAX_CASES = 10_000
#: Most local worker processes.
MAX_WORKERS = 256


def _id_number(x: float) -> str:
    """A number in a case id: ``:g`` (short, as ever) when it gives ``x`` back exactly,
    else the shortest repr, so two distinct values never share an id."""
    short = f"{float(x):g}"
    return short if float(short) == float(x) else repr(float(x))


@dataclass(frozen=True)
class Case:
    """One run of a sweep (validated like :class:`~mobicoop.config.ScenarioConfig`).

    Attributes:
        controller, rate_hz [Hz], inertia_error [-], seed, speed [-]: the run's settings.
        duration_s: Simulated time [s] (None: the whole trajectory at this speed).
        options: Further :class:`~mobicoop.config.ScenarioConfig` fields, the same for
            every case of a sweep.
        system: A system description (the format of a result's ``metadata["system"]``
            and of ``--system FILE``, :func:`~mobicoop.model.catalog.system_from_description`),
            or None for the standard system of the options' ``arm`` and ``n_arms``.
    """

    controller: str
    rate_hz: float
    inertia_error: float
    seed: int
    speed: float
    duration_s: float | None = None
    options: dict | None = None
    system: dict | None = None

    def config(self) -> ScenarioConfig:
        """The case's :class:`ScenarioConfig` (``options`` are further fields of it, the
        same for every case of a sweep: plant options, trajectory, arm...)."""
        return ScenarioConfig(
            controller=self.controller,
            rate_hz=float(self.rate_hz),
            inertia_error=float(self.inertia_error),
            seed=int(self.seed),
            speed=float(self.speed),
            duration_s=self.duration_s,
            **(self.options or {}),
        )

    def plant(self):
        """The case's :class:`~mobicoop.model.system.System` when it carries a description
        (built once per process), else None (``run_scenario``'s standard system)."""
        if self.system is None:
            return None
        from ..model.catalog import system_from_description

        return system_from_description(self.system)

    @property
    def case_id(self) -> str:
        """A file-name-safe id, unique within a sweep."""
        r, e, v = (_id_number(x) for x in (self.rate_hz, self.inertia_error, self.speed))
        return f"{self.controller}_r{r}_e{e}_s{self.seed}_v{v}"


def _short(x, n: int = 60) -> str:
    r = repr(x)
    return r if len(r) <= n else r[: n - 3] + "..."


def _check_axes(axes: dict[str, Sequence]) -> None:
    """Each axis a non-empty list, the grid within :data:`MAX_CASES` (checked before any
    case is built), seeds integers in [0, MAX_SEED], the other numbers finite."""
    for name, axis in axes.items():
        if isinstance(axis, str | bytes | dict) or not hasattr(axis, "__len__"):
            raise ConfigurationError(f"--{name} must be a list of values, got {type(axis).__name__}")
        if len(axis) == 0:
            raise ConfigurationError(f"the sweep grid is empty along --{name}: give at least one value")
    n = math.prod(len(a) for a in axes.values())
    if n > MAX_CASES:
        raise ConfigurationError(f"the sweep grid has {n} cases, more than the cap of {MAX_CASES}")
    for s in axes["seeds"]:
        if isinstance(s, bool) or not isinstance(s, int) or not 0 <= s <= MAX_SEED:
            raise ConfigurationError(f"seeds must be integers in [0, 2**63 - 1], got {_short(s)}")
    for name in ("rates", "inertia-errors", "speeds"):
        for x in axes[name]:
            if isinstance(x, bool) or not isinstance(x, int | float):
                raise ConfigurationError(f"--{name} takes numbers, got {_short(x)}")
            try:
                float(x)
            except OverflowError:
                raise ConfigurationError(f"--{name} takes finite numbers, got {_short(x)}") from None


def make_grid(
    controllers: Sequence[str],
    rates: Sequence[float],
    errors: Sequence[float],
    seeds: Sequence[int],
    speeds: Sequence[float],
    duration_s: float | None = None,
    options: dict | None = None,
    system: dict | None = None,
) -> list[Case]:
    """All combinations, validated (each case by :func:`check_plan`); ``system`` a system
    description every case runs on (:attr:`Case.system`, checked first).

    Raises :class:`ConfigurationError` on an empty axis, a grid of more than
    :data:`MAX_CASES` cases (checked before any case is built) or a bad case.
    """
    axes = {
        "controller": controllers,
        "rates": rates,
        "inertia-errors": errors,
        "seeds": seeds,
        "speeds": speeds,
    }
    _check_axes(axes)
    if system is not None:
        options = _options_of_system(system, options)
        system = json.loads(json.dumps(system))  # plain JSON: the same in every worker and digest
    cases = []
    for c, r, e, s, v in itertools.product(controllers, rates, errors, seeds, speeds):
        opts = dict(options) if options else None
        case = Case(c, float(r), float(e), int(s), float(v), duration_s, opts, system)
        check_plan(case.config())  # validate now, before anything runs
        cases.append(case)
    if len({c.case_id for c in cases}) != len(cases):
        raise ConfigurationError("the sweep grid repeats a case: give distinct values per axis")
    return cases


def _options_of_system(system: dict, options: dict | None) -> dict:
    """``options`` with the ``arm`` and ``n_arms`` of the system description ``system``
    (checked first), so that every case's configuration names the system it runs on;
    :class:`ConfigurationError` when the options name others."""
    from ..model.catalog import system_from_description

    plant = system_from_description(system)
    arm = (plant.load_arguments or {"arm": plant.spec.arm_label})["arm"]
    out = dict(options or {})
    given_arm, given_n = out.get("arm", arm), out.get("n_arms")
    if given_arm != arm or given_n not in (None, plant.n_arms):
        raise ConfigurationError(
            f"the sweep's options name arm {given_arm!r} and n_arms {given_n!r}, its system description "
            f"arm {arm!r} and {plant.n_arms} arms: give one or make them agree"
        )
    out["arm"], out["n_arms"] = arm, plant.n_arms
    return out


def run_case(case: Case) -> dict:
    """Simulate one case and return its row (case settings + metrics). Deterministic."""
    from ..exceptions import MobicoopWarning
    from ..scenario import run_scenario

    with warnings.catch_warnings():  # the sweep warned once per motion before it began
        warnings.simplefilter("ignore", MobicoopWarning)
        result = run_scenario(case.config(), system=case.plant())
    row = {k: getattr(case, k) for k in CASE_KEYS}
    row.update(result.metrics())
    row.pop("fail_time_s", None)
    row["fail_time_s"] = result.fail_time_s if not result.stable else None
    return row


def check_plan(cfg: ScenarioConfig, span_s: float | None = None) -> float:
    """:func:`mobicoop.plan.check_plan` for a :class:`ScenarioConfig` (anything else is
    refused): checks a run can start and ends in bounded time and memory; its duration [s]."""
    if not isinstance(cfg, ScenarioConfig):
        raise ConfigurationError(f"expected a ScenarioConfig, got {type(cfg).__name__}")
    return _check_plan(cfg, span_s)


def _grid_entry(case: Case) -> dict:
    """A case as the manifest records it: its settings, with the gains (an input whose
    content the case's digest holds) left out, so that editing them reruns the cases."""
    d = _case_dict(case)
    if d.get("options"):
        d["options"] = {k: v for k, v in d["options"].items() if k != "gains"}
    return d


def _case_dict(case: Case) -> dict:
    """``asdict(case)`` without ``system`` when the case has none (the standard system):
    the records of sweeps made before cases carried a system stay valid."""
    d = asdict(case)
    if d["system"] is None:
        del d["system"]
    return d


def _manifest(cases: Sequence[Case]) -> dict:
    return {"kind": "mobicoop-sweep", "cases": strict_json([_grid_entry(c) for c in cases])}


#: Largest sweep manifest or case file read back [bytes].
MAX_RECORD_BYTES = 64_000_000


def _read_manifest(mpath: Path, out: Path):
    from .._reading import read_regular

    where = f"sweep manifest {str(mpath)!r}"
    for _ in range(50):  # another sweep may be writing it right now (it holds the lock)
        raw = read_regular(mpath, where, ConfigurationError, MAX_RECORD_BYTES)
        try:
            data = json.loads(raw)
        except (json.JSONDecodeError, UnicodeDecodeError, RecursionError):
            time.sleep(0.05)
            continue
        if not isinstance(data, dict):
            break
        return data
    raise ConfigurationError(f"{str(mpath)!r} is not a sweep manifest; use another --out")


_CODE_DIGEST: list[str] = []


def code_digest() -> str:
    """sha256 of mobicoop's own source and data files: a result computed by other code
    is not reused."""
    if not _CODE_DIGEST:
        import hashlib

        h = hashlib.sha256()
        root = Path(__file__).resolve().parents[1]
        for p in sorted(root.rglob("*")):
            if p.suffix in (".py", ".json", ".xml", ".urdf") and "__pycache__" not in p.parts:
                h.update(str(p.relative_to(root)).encode() + b"\0" + p.read_bytes() + b"\0")
        _CODE_DIGEST.append(h.hexdigest())
    return _CODE_DIGEST[0]


def _file_digest(path: Path) -> str:
    import hashlib

    from .._reading import read_regular
    from ..exceptions import TrajectoryError
    from ..model.trajectory import MAX_FILE_BYTES

    where = f"trajectory file {str(path)[:60]!r}"
    return hashlib.sha256(read_regular(path, where, TrajectoryError, MAX_FILE_BYTES)).hexdigest()


def input_digest(case: Case, files: dict | None = None) -> str:
    """sha256 of everything a case's row depends on: its settings and options (gains
    included), the content of its trajectory file (not its path alone) and
    :func:`code_digest`. ``files`` caches path -> content digest within one sweep."""
    import hashlib

    from ..model.trajectory import paper_scenario_path

    files = {} if files is None else files
    opts = dict(case.options or {})
    t = opts.get("trajectory")
    if not isinstance(t, dict):
        path = paper_scenario_path() if t is None else Path(t)
        key = str(path)
        if key not in files:
            files[key] = _file_digest(path)
        opts["trajectory_sha256"] = files[key]
    d = dict(_case_dict(case), options=opts, code=code_digest())
    text = json.dumps(strict_json(d), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _prepare(out: Path, cases: Sequence[Case]) -> tuple[Path, int]:
    """Create the folder, lock it, create or match the manifest; returns (cases, lock fd)."""
    mpath = out / "sweep.json"
    manifest = _manifest(cases)
    if mpath.exists() and _read_manifest(mpath, out) != manifest:  # refuse, touching nothing
        raise ConfigurationError(
            f"output folder {str(out)!r} holds results of a different sweep; "
            f"use another --out or the same grid"
        )
    out.mkdir(parents=True, exist_ok=True)
    fd = lock_folder(
        out, ".sweep.lock", f"another sweep is running in {str(out)!r}; wait for it or use another --out"
    )
    try:
        text = json.dumps(manifest, indent=2)
        try:
            mfd = os.open(mpath, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        except FileExistsError:
            if _read_manifest(mpath, out) != manifest:
                raise ConfigurationError(
                    f"output folder {str(out)!r} holds results of a different sweep; "
                    f"use another --out or the same grid"
                ) from None
        else:
            try:
                with os.fdopen(mfd, "w") as f:
                    f.write(text)
                    f.flush()
                    os.fsync(f.fileno())
            except BaseException:
                os.unlink(mpath)
                raise
        (out / "cases").mkdir(exist_ok=True)
        remove_stale_temps(out)
        remove_stale_temps(out / "cases")
    except BaseException:
        os.close(fd)
        raise
    return out / "cases", fd


def _progress(total: int, done: int, desc: str):
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm is a dependency
        return None
    return tqdm(
        total=total,
        initial=done,
        desc=desc,
        unit="case",
        file=sys.stderr,
        disable=not sys.stderr.isatty() and os.environ.get("MOBICOOP_PROGRESS") != "1",
    )


def _run_local(todo: list[Case], workers: int, store, bar) -> None:
    if workers == 1:
        for case in todo:
            store(case, run_case(case))
            if bar:
                bar.update(1)
        return
    with _procs.pool(workers) as pool:
        futures = {pool.submit(run_case, c): c for c in todo}
        for fut in as_completed(futures):
            store(futures[fut], fut.result())
            if bar:
                bar.update(1)


def run_sweep(
    cases: Sequence[Case],
    out: str | os.PathLike,
    workers: int = 1,
    scheduler: str | None = None,
    progress=True,
) -> list[dict]:
    """Run every case not already in ``out``, then write ``results.csv``.

    A case already in ``out`` is reused only when it was computed from the same inputs:
    each case file records :func:`input_digest` (its settings, the content of its
    trajectory file, its gains and the code), so editing the trajectory or gains file
    reruns the cases it affects. ``progress``: True for a bar of the sweep's own (on a
    terminal, or with ``MOBICOOP_PROGRESS=1``), False for none, or a bar of the caller's
    (an object with ``update(n)``) to count the cases on.

    Returns:
        The rows of every case, in grid order.
    """
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_WORKERS:
        raise ConfigurationError(f"--workers must be an integer in [1, {MAX_WORKERS}], got {workers!r}")
    cases = list(cases)
    if not cases:
        raise ConfigurationError("the sweep has no case")
    if len(cases) > MAX_CASES:
        raise ConfigurationError(f"the sweep has {len(cases)} cases, more than the cap of {MAX_CASES}")
    for c in cases:
        if not isinstance(c, Case):
            raise ConfigurationError(f"a sweep takes Case objects (make_grid), got {type(c).__name__}")
        check_plan(c.config())
    if len({c.case_id for c in cases}) != len(cases):
        raise ConfigurationError("the sweep repeats a case: give distinct values per axis")
    check_folder(out, "--out")
    if scheduler is not None:
        probe_scheduler(scheduler)
    out = Path(out)
    fresh = not out.exists()
    had_manifest = (out / "sweep.json").exists()
    folder, lock = _prepare(out, cases)
    from .._compile_notice import announce_first_compile

    announce_first_compile()  # once here: local workers inherit that it was said
    _preflight_warnings(cases)
    try:
        return _run_locked(cases, out, folder, workers, scheduler, progress)
    except OSError as exc:  # disk full, file-size limit...: keep what is whole, say what
        kept = sum(1 for p in folder.glob("*.json"))
        if kept == 0 and not had_manifest:  # this run made the folder's records: undo
            _undo_prepare(out, fresh)
            raise
        where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
        raise MobicoopError(
            f"system error: {exc.strerror or exc}{where}; the {kept} finished cases are kept in "
            f"{str(out)!r} (rerun the same command to resume)"
        ) from exc
    finally:
        os.close(lock)


def _preflight_warnings(cases: Sequence[Case]) -> None:
    """One feasibility prediction per distinct motion of the grid (system, trajectory,
    speed, distribution, span), at the grid's highest rate, each warning once
    (:func:`mobicoop.sim.feasibility.warn_if_infeasible`) before any case runs."""
    from ..scenario import cached_system, scenario_inputs
    from ..sim.feasibility import warn_if_infeasible

    top: dict = {}
    for c in cases:
        cfg = c.config()
        motion = json.dumps(cfg.trajectory, sort_keys=True, default=str)
        plant = json.dumps(c.system, sort_keys=True)
        key = (
            cfg.arm,
            cfg.n_arms,
            plant,
            motion,
            cfg.speed,
            cfg.load_distribution,
            cfg.duration_s,
            cfg.hold_s,
        )
        if key not in top or cfg.rate_hz > top[key][0].rate_hz:
            top[key] = (cfg, c)
    for cfg, c in top.values():
        system = c.plant() or cached_system(cfg.arm, cfg.n_arms)
        cfg, system, traj = scenario_inputs(cfg, system, None, {})
        warn_if_infeasible(cfg, system, traj)


def _undo_prepare(out: Path, fresh: bool) -> None:
    """Remove the manifest, case folder and lock file that :func:`_prepare` created."""
    import contextlib

    with contextlib.suppress(OSError):
        remove_stale_temps(out / "cases")
        (out / "cases").rmdir()
    for name in ("sweep.json", ".sweep.lock"):
        with contextlib.suppress(OSError):
            (out / name).unlink()
    remove_stale_temps(out)
    if fresh:
        with contextlib.suppress(OSError):
            out.rmdir()


def _read_case(path: Path, digest: str) -> dict | None:
    """The row of a case file if it is this case's, computed from the same inputs
    (``digest``); None when it is missing, damaged, not a regular file or stale."""
    from .._reading import read_regular

    try:
        raw = read_regular(path, "case file", ConfigurationError, MAX_RECORD_BYTES)
        row = json.loads(raw)
    except (MobicoopError, ValueError, RecursionError):
        return None
    if not isinstance(row, dict) or row.get("inputs_sha256") != digest:
        return None
    return row


def _run_locked(cases, out: Path, folder: Path, workers, scheduler, progress) -> list[dict]:
    files: dict = {}
    digests = {c.case_id: input_digest(c, files) for c in cases}
    rows_by_id = {c.case_id: _read_case(folder / f"{c.case_id}.json", digests[c.case_id]) for c in cases}
    todo = [c for c in cases if rows_by_id[c.case_id] is None]

    def store(case: Case, row: dict) -> None:
        row = dict(row, inputs_sha256=digests[case.case_id])
        path = folder / f"{case.case_id}.json"
        if path.is_symlink() or (path.exists() and not path.is_file()):
            path.unlink()  # a FIFO or link in our own folder: replaced, never followed
        write_atomic(path, lambda f: json.dump(strict_json(row), f, indent=2, allow_nan=False))
        rows_by_id[case.case_id] = strict_json(row)

    own = progress is True
    if own:
        bar = _progress(len(cases), len(cases) - len(todo), "sweep")
    else:  # False / None: no bar; or the caller's bar (anything with update(n)), counted on
        bar = progress or None
        if bar is not None and len(cases) > len(todo):
            bar.update(len(cases) - len(todo))
    try:
        if todo:
            if scheduler:
                run_dask(run_case, todo, scheduler, store, bar)
            else:
                _run_local(todo, workers, store, bar)
    finally:
        if bar is not None and own:
            bar.close()
    rows = [{k: v for k, v in (rows_by_id[c.case_id] or {}).items() if k != "inputs_sha256"} for c in cases]
    write_csv(out / "results.csv", rows)
    return rows


def check_controllers(names: Sequence[str]) -> list[str]:
    for n in names:
        if n not in CONTROLLERS:
            raise ConfigurationError(f"unknown controller {n!r}; valid choices: {list(CONTROLLERS)}")
    return list(names)
