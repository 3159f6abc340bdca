"""The ``mobicoop`` command line.

Subcommands: ``info`` (system summary), ``simulate`` (one run, metrics JSON, ``.npz``
log, HTML animation), ``paper`` (reproduce the report), ``sweep`` (grids, local or Dask),
``bench`` (speed), ``export-mjcf`` (MuJoCo model), ``view`` (live meshcat viewer).
Bad input prints one line on stderr and exits with status 2; no traceback, no output file.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .exceptions import MobicoopError

__all__ = ["main", "build_parser"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2
        sys.stderr.write(f"mobicoop: error: {message}\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="mobicoop", description="Cooperative control of multiple arms on a mobile "
                "platform (Research Report 603, 1995): reproduce and extend.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    info = sub.add_parser("info", help="print the system summary")
    info.add_argument("--arm", default="puma560", help="arm model (default puma560)")
    info.add_argument("--arms", type=int, default=2, help="number of arms L (default 2)")

    sim = sub.add_parser("simulate", help="simulate one scenario")
    sim.add_argument("--controller", default="dynamic",
                     help="dynamic | kinematic | pinv (default dynamic)")
    sim.add_argument("--rate", type=float, default=1000.0, help="control rate [Hz] (1000)")
    sim.add_argument("--inertia-error", type=float, default=0.0,
                     help="controller's inertia error level e in [0, 1) (0)")
    sim.add_argument("--speed", type=float, default=1.0, help="time-stretch factor (1)")
    sim.add_argument("--trajectory", default=None, help="trajectory JSON (paper scenario)")
    sim.add_argument("--seed", type=int, default=0, help="seed of the error pattern (0)")
    sim.add_argument("--orientation", default="so3", help="so3 | euler (so3)")
    sim.add_argument("--duration", type=float, default=None,
                     help="simulated time [s] (trajectory duration)")
    sim.add_argument("--arm", default="puma560", help="arm model: puma560 | ur5 | ur10 (puma560)")
    sim.add_argument("--arms", type=int, default=2, help="number of arms L (2)")
    sim.add_argument("--json", dest="json_path", default=None, help="write the metrics here")
    sim.add_argument("--log", dest="log_path", default=None, help="write the .npz log here")
    sim.add_argument("--html", dest="html_path", default=None,
                     help="write an offline HTML animation here")
    sim.add_argument("--view", action="store_true", help="play the run in a live meshcat viewer")

    paper = sub.add_parser("paper", help="reproduce the report's experiments into a folder")
    paper.add_argument("--out", required=True, help="output folder")
    paper.add_argument("--fast", action="store_true", help="short mode (also MOBICOOP_FAST=1)")
    paper.add_argument("--workers", type=int, default=2, help="processes (2)")

    sw = sub.add_parser("sweep", help="grid of runs: rates x inertia errors x seeds x speeds")
    sw.add_argument("--controller", default="dynamic",
                    help="comma-separated controllers: dynamic,kinematic,pinv (dynamic)")
    sw.add_argument("--rates", default="1000", help="comma-separated control rates [Hz]")
    sw.add_argument("--inertia-errors", default="0", help="comma-separated error levels")
    sw.add_argument("--seeds", default="0", help="comma-separated seeds")
    sw.add_argument("--speeds", default="1", help="comma-separated speed factors")
    sw.add_argument("--duration", type=float, default=None, help="simulated time per case [s]")
    sw.add_argument("--out", required=True, help="output folder (resumable)")
    sw.add_argument("--workers", type=int, default=1, help="local processes (1)")
    sw.add_argument("--scheduler", default=None, help="Dask scheduler tcp://HOST:PORT")

    bench = sub.add_parser("bench", help="measure speed on this machine")
    bench.add_argument("--json", dest="json_path", required=True, help="write the figures here")
    bench.add_argument("--tiny", action="store_true", help="tiny smoke mode")

    mj = sub.add_parser("export-mjcf", help="write the system as MuJoCo MJCF")
    mj.add_argument("path", help="output .xml file")

    view = sub.add_parser("view", help="open the live meshcat viewer and print its URL")
    view.add_argument("--seconds", type=float, default=None,
                      help="keep serving this long, then exit (default: until Ctrl-C)")
    return p


def _floats(text: str, flag: str, kind=float) -> list:
    try:
        vals = [kind(x) for x in str(text).split(",") if x.strip() != ""]
    except ValueError as exc:
        raise MobicoopError(f"{flag} takes comma-separated numbers, got {text!r}") from exc
    return vals


def _check_out(path):
    from .results import check_writable

    if path is not None:
        check_writable(path)


def _cmd_info(args) -> int:
    from .system import load_system

    print(load_system(args.arm, args.arms).summary())
    return 0


def _cmd_simulate(args) -> int:
    from .results import write_json_atomic
    from .scenario import ScenarioConfig, cached_system, run_scenario

    cfg = ScenarioConfig(controller=args.controller, rate_hz=args.rate,
                         inertia_error=args.inertia_error, speed=args.speed, seed=args.seed,
                         orientation=args.orientation, trajectory=args.trajectory,
                         duration_s=args.duration, arm=args.arm, n_arms=args.arms)
    if args.trajectory is not None and not Path(args.trajectory).is_file():
        raise MobicoopError(f"trajectory file {args.trajectory!r} does not exist")
    for pth in (args.json_path, args.log_path, args.html_path):
        _check_out(pth)
    if args.log_path is not None and not str(args.log_path).endswith(".npz"):
        raise MobicoopError(f"--log must name a .npz file, got {args.log_path!r}")
    result = run_scenario(cfg)
    metrics = result.metrics()
    print(json.dumps(metrics, indent=2))
    if args.json_path:
        write_json_atomic(Path(args.json_path), metrics)
    if args.log_path:
        result.save(args.log_path)
    system = cached_system(args.arm, args.arms)
    if args.html_path:
        from .visualization import export_html

        export_html(result, args.html_path, system=system)
    if args.view:
        from .visualization import Viewer

        viewer = Viewer(system)
        print(f"meshcat viewer: {viewer.url()}")
        viewer.play(result)
    return 0


def _cmd_paper(args) -> int:
    import os

    from .paper import PaperPlan, run_paper

    fast = args.fast or os.environ.get("MOBICOOP_FAST") == "1"
    if args.workers < 1:
        raise MobicoopError(f"--workers must be >= 1, got {args.workers}")
    plan = PaperPlan.fast() if fast else PaperPlan()
    from dataclasses import replace

    run_paper(Path(args.out), fast=fast, plan=replace(plan, workers=args.workers))
    return 0


def _cmd_sweep(args) -> int:
    from .sweep import check_controllers, make_grid, run_sweep

    ctrls = check_controllers([c.strip() for c in args.controller.split(",") if c.strip()])
    cases = make_grid(ctrls, _floats(args.rates, "--rates"),
                      _floats(args.inertia_errors, "--inertia-errors"),
                      _floats(args.seeds, "--seeds", int), _floats(args.speeds, "--speeds"),
                      args.duration)
    rows = run_sweep(cases, Path(args.out), workers=args.workers, scheduler=args.scheduler)
    try:
        from .plotting import plot_stability_map

        plot_stability_map(rows, Path(args.out) / "stability_map.png")
    except ImportError:  # pragma: no cover - matplotlib missing: the table is the result
        pass
    n_st = sum(1 for r in rows if r["stable"])
    print(f"{len(rows)} cases ({n_st} stable) in {args.out}/results.csv")
    return 0


def _cmd_bench(args) -> int:
    from .bench import run_bench

    _check_out(args.json_path)
    run_bench(args.json_path, tiny=args.tiny)
    return 0


def _cmd_export_mjcf(args) -> int:
    from .mjcf import export_mjcf
    from .scenario import default_system

    _check_out(args.path)
    export_mjcf(default_system(), args.path)
    print(f"wrote {args.path}")
    return 0


def _cmd_view(args) -> int:
    import time

    from .scenario import default_system
    from .visualization import Viewer

    viewer = Viewer(default_system())
    viewer.display(default_system().q0)
    print(f"meshcat viewer: {viewer.url()}", flush=True)
    try:
        if args.seconds is not None:
            time.sleep(max(0.0, args.seconds))
        else:  # pragma: no cover - interactive
            while True:
                time.sleep(3600)
    except KeyboardInterrupt:  # pragma: no cover
        pass
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    handlers = {"info": _cmd_info, "simulate": _cmd_simulate, "paper": _cmd_paper,
                "sweep": _cmd_sweep, "bench": _cmd_bench, "export-mjcf": _cmd_export_mjcf,
                "view": _cmd_view}
    try:
        return handlers[args.command](args)
    except MobicoopError as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        sys.stderr.write(f"mobicoop: error: {msg}\n")
        return 2
    except KeyboardInterrupt:  # pragma: no cover
        sys.stderr.write("mobicoop: interrupted\n")
        return 130


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
