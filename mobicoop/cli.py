"""The ``mobicoop`` command line.

Subcommands: ``info`` (system summary), ``simulate`` (one run, metrics JSON, ``.npz``
log, HTML animation), ``paper`` (reproduce the report), ``sweep`` (grids, local or Dask),
``bench`` (speed), ``export-mjcf`` (MuJoCo model), ``view`` (live meshcat viewer).

The boundary: every failure prints one line on stderr and exits with status 2, with no
traceback and no output file. Bad input is refused before anything runs or any file is
created (see :func:`mobicoop.plan.check_plan` and :mod:`mobicoop.outputs`); an error of
the machine (disk full, file-size limit...) is reported the same way, and the outputs
reserved for the run are removed. An unexpected internal error also gives one line,
which says it is a bug; its traceback is printed only with ``mobicoop --debug ...`` or
``MOBICOOP_DEBUG=1``.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import signal
import sys
import traceback
import warnings
from pathlib import Path

from .cli_args import MAX_VIEW_SECONDS, build_parser
from .exceptions import ConfigurationError, MobicoopError


def _floats(text: str, flag: str, kind=float) -> list:
    try:
        vals = [kind(x) for x in str(text).split(",") if x.strip() != ""]
    except ValueError as exc:
        raise ConfigurationError(f"{flag} takes comma-separated numbers, got {str(text)[:60]!r}") from exc
    return vals


def _read_gains(path: str | None):
    """The ``--gains`` file: a JSON object (read strictly) of ServoGains fields."""
    if path is None:
        return None
    from ._reading import read_regular
    from .model.trajectory import MAX_FILE_BYTES, loads_strict

    where = f"gains file {str(path)[:60]!r}"
    raw = read_regular(path, where, ConfigurationError, MAX_FILE_BYTES)
    try:
        data = loads_strict(raw, where)
    except MobicoopError as exc:
        raise ConfigurationError(str(exc)) from exc
    if not isinstance(data, dict):
        raise ConfigurationError(
            f"{where} must hold a JSON object of ServoGains fields, got {type(data).__name__}"
        )
    return data


def _options(args) -> dict:
    """ScenarioConfig fields from the shared flags (INTERFACES.md names)."""
    if args.trajectory is not None:  # exists and is a regular file (read in check_plan)
        from ._reading import open_regular

        open_regular(
            args.trajectory, f"trajectory file {str(args.trajectory)[:60]!r}", ConfigurationError
        ).close()
    extra = {"tolerances": dict(args.tolerance)} if getattr(args, "tolerance", None) else {}
    return dict(
        **extra,
        torque_limits=args.torque_limits,
        friction=args.friction,
        delay_steps=args.delay_steps,
        ft_noise_N=args.ft_noise,
        ft_bias_N=args.ft_bias,
        ft_dropout=args.ft_dropout,
        ft_filter_hz=args.ft_filter,
        load_distribution=args.load_distribution,
        settle_s=args.settle,
        gains=_read_gains(args.gains),
        kinematic_gains=args.kinematic_gains,
        trajectory=args.trajectory,
        arm=args.arm,
        n_arms=args.arms,
        grasp=args.grasp,
        grasp_stiffness=args.grasp_stiffness,
        grasp_damping=args.grasp_damping,
        grasp_friction=args.grasp_friction,
        grasp_preload_N=args.grasp_preload,
    )


def _strict_json(obj):
    """``obj`` with every non-finite float as None (strict JSON: null, never NaN)."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _strict_json(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_strict_json(v) for v in obj]
    return obj


def _check_arm(arm: str, n_arms: int | None) -> None:
    from .model.arms import ARM_NAMES
    from .plan import MAX_ARMS

    if n_arms is not None and not 1 <= n_arms <= MAX_ARMS:
        raise ConfigurationError(f"--arms must be in [1, {MAX_ARMS}], got {n_arms}")
    names = str(arm).split(",")
    for a in names:
        if a not in ARM_NAMES:
            raise ConfigurationError(
                f"unknown arm {str(a)[:60]!r}; valid choices: "
                f"{list(ARM_NAMES)} (several comma-separated for mixed arms)"
            )
    if len(names) > 1 and n_arms is not None and n_arms != len(names):
        raise ConfigurationError(f"--arms {n_arms} disagrees with the {len(names)} arms of --arm {arm!r}")


def _cmd_info(args) -> int:
    from .model.system import load_system

    _check_arm(args.arm, args.arms)
    print(load_system(args.arm, args.arms).summary())
    return 0


def _scenario_config(args):
    """The checked ScenarioConfig of ``simulate`` / ``check``'s flags."""
    from .plan import check_plan
    from .scenario import ScenarioConfig

    _check_arm(args.arm, args.arms)
    cfg = ScenarioConfig(
        controller=args.controller,
        rate_hz=args.rate,
        inertia_error=args.inertia_error,
        speed=args.speed,
        seed=args.seed,
        orientation=args.orientation,
        duration_s=args.duration,
        **_options(args),
    )
    check_plan(cfg)
    return cfg


def _cmd_check(args) -> int:
    from .outputs import OutputSet
    from .scenario import preflight

    described = _described_system(args)
    cfg = _scenario_config(args)
    with OutputSet({"--json": args.json_path}) as outs:
        report = preflight(cfg, system=described)
        text = json.dumps(_strict_json(report), indent=2, allow_nan=False)
        if "--json" in outs:
            outs.write("--json", lambda f: f.write(text))
    print(text)
    return 0


def _described_system(args):
    """The system of ``--system FILE`` (None without one); its arm and L fill ``--arm`` and
    ``--arms`` left at their defaults, and must agree with them when given."""
    if args.system_file is None:
        return None
    from .model.catalog import system_from_file

    system = system_from_file(args.system_file)
    arm, n = (system.load_arguments or {"arm": system.spec.arm_label})["arm"], system.n_arms
    if args.arm not in ("puma560", arm) or args.arms not in (None, n):
        raise ConfigurationError(
            f"--arm {args.arm} --arms {args.arms} conflict with the system description "
            f"{args.system_file} (arm {arm}, {n} arms); give one or make them agree"
        )
    args.arm, args.arms = arm, n
    return system


def _cmd_simulate(args) -> int:
    from .outputs import OutputSet
    from .scenario import cached_system, run_scenario

    described = _described_system(args)
    cfg = _scenario_config(args)
    if args.log_path is not None and not str(args.log_path).endswith(".npz"):
        raise ConfigurationError(f"--log must name a .npz file, got {str(args.log_path)[:60]!r}")
    if args.html_path is not None or args.view:
        from .show.visualization import _meshcat

        _meshcat()  # the extra is there before the run, not after it
    with OutputSet({"--json": args.json_path, "--log": args.log_path, "--html": args.html_path}) as outs:
        result = run_scenario(cfg, system=described)
        metrics = _strict_json(result.metrics())
        text = json.dumps(metrics, indent=2, allow_nan=False)
        if "--json" in outs:
            outs.write("--json", lambda f: f.write(text))
        if "--log" in outs:
            result.save(outs.temp("--log"))
        system = described or cached_system(args.arm, args.arms)
        if "--html" in outs:
            from .show.visualization import export_html

            export_html(result, outs.temp("--html"), system=system)
        # printed before the files are renamed into place: a closed or full stdout
        # (broken pipe, /dev/full) leaves no file, as the message then says
        print(text, flush=True)
        # the one-line summary on stderr (stdout stays the metrics JSON, for pipes)
        sys.stderr.write(f"mobicoop: {result.verdict}; {result.feasibility_summary()}\n")
    if args.view:
        from .show.visualization import Viewer

        with Viewer(system, host=args.host) as viewer:
            print(f"meshcat viewer: {viewer.url()}", flush=True)
            viewer.play(result)
    return 0


def _cmd_paper(args) -> int:
    from dataclasses import replace

    from .outputs import check_folder
    from .studies.paper import PaperPlan, run_paper
    from .studies.sweep import MAX_WORKERS

    if args.render_only:
        from .studies.report import render_report_folder

        if args.fast:
            raise ConfigurationError("--render-only reads the plan from summary.json: drop --fast")
        print(f"wrote {render_report_folder(check_folder(args.out, '--out'))} from its summary.json")
        return 0
    fast = args.fast or os.environ.get("MOBICOOP_FAST") == "1"
    if not 1 <= args.workers <= MAX_WORKERS:
        raise ConfigurationError(f"--workers must be in [1, {MAX_WORKERS}], got {args.workers}")
    check_folder(args.out, "--out")
    plan = PaperPlan.fast() if fast else PaperPlan()
    run_paper(Path(args.out), fast=fast, plan=replace(plan, workers=args.workers))
    return 0


def _cmd_sweep(args) -> int:
    from .outputs import check_folder
    from .record.results import system_description
    from .studies.sweep import check_controllers, make_grid, run_sweep

    described = _described_system(args)
    _check_arm(args.arm, args.arms)
    check_folder(args.out, "--out")
    ctrls = check_controllers([c.strip() for c in args.controller.split(",") if c.strip()])
    cases = make_grid(
        ctrls,
        _floats(args.rates, "--rates"),
        _floats(args.inertia_errors, "--inertia-errors"),
        _floats(args.seeds, "--seeds", int),
        _floats(args.speeds, "--speeds"),
        args.duration,
        options=_options(args),
        system=None if described is None else system_description(described),
    )
    rows = run_sweep(cases, Path(args.out), workers=args.workers, scheduler=args.scheduler)
    try:
        from .show.plotting import plot_stability_map

        plot_stability_map(rows, Path(args.out) / "stability_map.png")
    except ImportError:  # pragma: no cover - matplotlib missing: the table is the result
        pass
    except OSError as exc:  # the cases and results.csv are written: say so
        raise MobicoopError(
            f"system error: {exc.strerror or exc}; the cases and results.csv are written in "
            f"{args.out!r}, stability_map.png is not"
        ) from exc
    n_st = sum(1 for r in rows if r["stable"])
    print(f"{len(rows)} cases ({n_st} stable) in {args.out}/results.csv")
    return 0


def _cmd_bench(args) -> int:
    from .outputs import OutputSet
    from .studies.bench import run_bench

    with OutputSet({"--json": args.json_path}) as outs:
        run_bench(outs.temp("--json"), tiny=args.tiny)
    return 0


def _cmd_export_mjcf(args) -> int:
    from .model.mjcf import export_mjcf
    from .outputs import OutputSet
    from .scenario import default_system

    with OutputSet({"PATH": args.path}) as outs:
        export_mjcf(default_system(), outs.temp("PATH"))
    print(f"wrote {args.path}")
    return 0


def _cmd_view(args) -> int:
    import time

    secs = args.seconds
    if secs is not None and not (math.isfinite(secs) and 0 <= secs <= MAX_VIEW_SECONDS):
        raise ConfigurationError(
            f"--seconds must be a finite number in [0, {MAX_VIEW_SECONDS:g}], got {secs!r}"
        )
    from .scenario import default_system
    from .show.visualization import Viewer

    with Viewer(default_system(), host=args.host) as viewer:
        print(f"meshcat viewer: {viewer.url()}", flush=True)
        try:
            if secs is not None:
                time.sleep(secs)
            else:  # pragma: no cover - interactive
                while True:
                    time.sleep(3600)
        except KeyboardInterrupt:  # pragma: no cover
            pass
    return 0


def _check_environment(args) -> None:
    """Environment problems named before any work (the variable and the fix)."""
    from ._env import check_listen_host, check_matplotlib, check_numba

    if args.command in ("simulate", "sweep", "paper", "bench"):
        check_numba()
    if args.command in ("sweep", "paper"):
        check_matplotlib()
    if args.command == "view" or (args.command == "simulate" and args.view):
        check_listen_host(args.host)


def _one_line(text: str, limit: int = 300) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


_SHOW_WARNING = warnings.showwarning


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    """mobicoop's own warnings (:class:`MobicoopWarning`) as one stderr line ``mobicoop:
    warning: ...``; any other warning as Python shows it."""
    from .exceptions import MobicoopWarning

    if issubclass(category, MobicoopWarning):
        sys.stderr.write(f"mobicoop: warning: {_one_line(str(message), 400)}\n")
    else:
        _SHOW_WARNING(message, category, filename, lineno, file, line)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status (0, or 2 on any failure)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    debug = getattr(args, "debug", False) or os.environ.get("MOBICOOP_DEBUG") == "1"
    handlers = {
        "info": _cmd_info,
        "simulate": _cmd_simulate,
        "check": _cmd_check,
        "paper": _cmd_paper,
        "sweep": _cmd_sweep,
        "bench": _cmd_bench,
        "export-mjcf": _cmd_export_mjcf,
        "view": _cmd_view,
    }
    warnings.showwarning = _one_line_warning
    from ._procs import interrupts_as_exceptions

    try:
        with interrupts_as_exceptions():
            _check_environment(args)
            return handlers[args.command](args)
    except MobicoopError as exc:
        if debug:
            traceback.print_exc()
        msg = str(exc) or type(exc).__name__
        sys.stderr.write(f"mobicoop: error: {_one_line(msg)}\n")
        return 2
    except KeyboardInterrupt as exc:  # Ctrl-C, or SIGTERM / SIGHUP (_procs.Interrupted)
        signum = getattr(exc, "signum", signal.SIGINT)
        name = signal.Signals(signum).name
        where = getattr(args, "out", None)
        kept = f"; the finished runs are kept in {where!r}: rerun the same command to resume"
        sys.stderr.write(f"mobicoop: interrupted ({name}); no partial file was left{kept if where else ''}\n")
        return 128 + int(signum)
    except BrokenPipeError:  # the reader of stdout went away: say so, not "no output"
        with contextlib.suppress(OSError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        # simulate prints before renaming its files into place (so none was written);
        # the other commands print a last line after their files are complete
        said = "no output file was written" if args.command == "simulate" else "the output files are complete"
        sys.stderr.write(f"mobicoop: error: standard output was closed (broken pipe); {said}\n")
        return 2
    except MemoryError:
        if debug:
            traceback.print_exc()
        sys.stderr.write("mobicoop: error: out of memory; give a shorter --duration or fewer cases\n")
        return 2
    except OSError as exc:  # the machine said no: disk full, file-size limit, permissions
        if debug:
            traceback.print_exc()
        where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
        msg = _one_line(f"system error: {exc.strerror or exc}{where}")
        sys.stderr.write(f"mobicoop: error: {msg}; no output was written\n")
        return 2
    except Exception as exc:  # noqa: BLE001 - the boundary: a bug, said in one line
        if debug:
            traceback.print_exc()
        sys.stderr.write(
            f"mobicoop: internal error (a bug in mobicoop, please report it): "
            f"{_one_line(f'{type(exc).__name__}: {exc}', 200)}; rerun with --debug (or "
            f"MOBICOOP_DEBUG=1) for the traceback\n"
        )
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
