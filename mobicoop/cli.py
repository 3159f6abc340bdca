"""The ``mobicoop`` command line.

Subcommands: ``info`` (system summary), ``simulate`` (one run, metrics JSON, ``.npz``
log). Bad input prints one line on stderr and exits
with status 2; no traceback, no output file.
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
    sim.add_argument("--json", dest="json_path", default=None, help="write the metrics here")
    sim.add_argument("--log", dest="log_path", default=None, help="write the .npz log here")
    sim.add_argument("--html", dest="html_path", default=None,
                     help="offline HTML animation (not available in this version)")
    return p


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
    from .scenario import ScenarioConfig, run_scenario

    cfg = ScenarioConfig(controller=args.controller, rate_hz=args.rate,
                         inertia_error=args.inertia_error, speed=args.speed, seed=args.seed,
                         orientation=args.orientation, trajectory=args.trajectory,
                         duration_s=args.duration)
    if args.html_path is not None:
        raise MobicoopError("--html needs the visualisation module, which this version does "
                            "not have yet; use --log PATH.npz")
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
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    handlers = {"info": _cmd_info, "simulate": _cmd_simulate}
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
