"""The ``mobicoop`` command line's arguments: the parser of every subcommand and the
flags they share (:func:`build_parser`); :mod:`mobicoop.cli` runs them.

A parse error prints one line ``mobicoop: error: ...`` and exits with status 2.
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["build_parser", "MAX_VIEW_SECONDS"]

#: Longest ``view --seconds`` [s] (one day).
MAX_VIEW_SECONDS = 86_400.0


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2
        msg = " ".join(str(message).split())
        sys.stderr.write(f"mobicoop: error: {msg[:300]}\n")
        raise SystemExit(2)


def _tolerance(text: str):
    name, sep, value = text.partition("=")
    try:
        if not sep:
            raise ValueError
        return name.strip(), float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text[:60]!r}") from None


def _settle(text: str):
    if text == "converged":
        return text
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a number of seconds or 'converged', got {text[:60]!r}"
        ) from None


def _six_numbers(text: str):
    """One number or six comma-separated ones (a grasp stiffness or damping)."""
    try:
        vals = tuple(float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected one number or 6 comma-separated numbers, got {text[:60]!r}"
        ) from None
    if len(vals) == 1:
        return vals[0]
    if len(vals) != 6:
        raise argparse.ArgumentTypeError(f"expected one number or 6 comma-separated numbers, got {len(vals)}")
    return vals


def _plant_flags(p: argparse.ArgumentParser) -> None:
    """The plant and controller options shared by ``simulate`` and ``sweep``."""
    p.add_argument(
        "--torque-limits",
        default="report",
        choices=("report", "saturate"),
        help="joint torque limits: report their usage or saturate (report)",
    )
    p.add_argument("--friction", action="store_true", help="joint friction in the plant")
    p.add_argument(
        "--delay-steps",
        type=int,
        default=0,
        metavar="K",
        help="control periods between measurement and command (0)",
    )
    p.add_argument(
        "--ft-noise",
        type=float,
        default=0.0,
        metavar="SIGMA",
        help="force sensor noise sigma [N] (moments 0.05 m x SIGMA) (0)",
    )
    p.add_argument(
        "--ft-bias",
        type=float,
        default=0.0,
        metavar="B",
        help="force sensor bias on each axis [N] (moments 0.05 m x B) (0)",
    )
    p.add_argument(
        "--ft-dropout",
        type=float,
        default=0.0,
        metavar="P",
        help="probability of a lost sensor reading, in [0, 1) (0)",
    )
    p.add_argument(
        "--ft-filter", type=float, default=None, metavar="HZ", help="sensor low-pass cut-off [Hz] (none)"
    )
    p.add_argument(
        "--load-distribution",
        default="equal",
        choices=("equal", "min-norm", "non-squeezing", "qp"),
        help="how the object's wrench is split between the arms (equal)",
    )
    p.add_argument(
        "--settle",
        type=_settle,
        default=None,
        metavar="S",
        help="hold the start pose S seconds before t = 0 (0: a cold start), or 'converged' "
        "(default: max(50 control periods, 0.2 s))",
    )
    p.add_argument(
        "--tolerance",
        type=_tolerance,
        action="append",
        default=None,
        metavar="NAME=VALUE",
        help="a performance tolerance of the verdict, e.g. internal_force_N=20 (repeatable; "
        "fields of mobicoop.record.verdict.Tolerances; default 5 cm, 0.2 rad, 100 N, 50 N m)",
    )
    p.add_argument(
        "--gains",
        default=None,
        metavar="FILE.json",
        help="controller gains: a JSON object of ServoGains fields",
    )
    p.add_argument(
        "--kinematic-gains",
        default="fixed",
        choices=("fixed", "current"),
        help="kinematic controller's gains: fixed world-axes matrices from the start pose, "
        "or current (turning with the object) (fixed)",
    )
    p.add_argument(
        "--grasp",
        default="rigid",
        choices=("rigid", "compliant"),
        help="grasp model: the report's rigid loops or 6-D spring-dampers (rigid)",
    )
    p.add_argument(
        "--grasp-stiffness",
        type=_six_numbers,
        default=None,
        metavar="K",
        help="compliant grasps' stiffness: one number or 6 comma-separated (x,y,z [N/m], rx,ry,rz "
        "[N m/rad], grasp frame) (derived pad defaults)",
    )
    p.add_argument(
        "--grasp-damping",
        type=_six_numbers,
        default=None,
        metavar="D",
        help="compliant grasps' damping: one number or 6 comma-separated [N s/m, N m s/rad]",
    )
    p.add_argument(
        "--grasp-friction", type=float, default=0.8, metavar="MU", help="pad friction coefficient (0.8)"
    )
    p.add_argument("--grasp-preload", type=float, default=800.0, metavar="N", help="grip force [N] (800)")
    p.add_argument("--trajectory", default=None, help="trajectory JSON (paper scenario)")
    p.add_argument("--duration", type=float, default=None, help="simulated time [s] (trajectory duration)")
    p.add_argument(
        "--arm",
        default="puma560",
        help="arm model: puma560 | ur5 | ur10 | panda | xarm7, or several "
        "comma-separated for mixed arms (puma560)",
    )
    p.add_argument("--arms", type=int, default=None, help="number of arms L (2, or the number of arms named)")


def _system_flag(p) -> None:
    """``--system FILE`` of ``simulate``, ``check`` and ``sweep``."""
    p.add_argument(
        "--system",
        dest="system_file",
        default=None,
        metavar="FILE",
        help="system description JSON (arm, n_arms, grasp section); its grasp settings "
        "combine with the --grasp* flags (a conflict is refused)",
    )


def build_parser() -> argparse.ArgumentParser:
    # a _Parser, as the subparsers' parents must be (only its arguments are copied)
    debug = _Parser(add_help=False)
    debug.add_argument(
        "--debug",
        action="store_true",
        default=argparse.SUPPRESS,
        help="print the traceback of an internal error (also MOBICOOP_DEBUG=1)",
    )
    p = _Parser(
        prog="mobicoop",
        parents=[debug],
        description="Cooperative control of multiple arms on a mobile "
        "platform (Research Report 603, 1995): reproduce and extend.",
    )
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    info = sub.add_parser("info", help="print the system summary", parents=[debug])
    info.add_argument(
        "--arm", default="puma560", help="arm model, or several comma-separated (default puma560)"
    )
    info.add_argument(
        "--arms", type=int, default=None, help="number of arms L (default 2, or the number of arms named)"
    )

    sim = sub.add_parser("simulate", help="simulate one scenario", parents=[debug])
    _scenario_flags(sim)
    _system_flag(sim)
    sim.add_argument("--json", dest="json_path", default=None, help="write the metrics here")
    sim.add_argument("--log", dest="log_path", default=None, help="write the .npz log here")
    sim.add_argument(
        "--html",
        dest="html_path",
        default=None,
        help="write an offline HTML animation here (starts no server)",
    )
    sim.add_argument("--view", action="store_true", help="play the run in a live meshcat viewer")
    sim.add_argument("--host", default="127.0.0.1", help="address the --view server listens on (127.0.0.1)")

    chk = sub.add_parser(
        "check",
        help="predict the torques and velocities a scenario needs, without simulating",
        parents=[debug],
    )
    _scenario_flags(chk)
    _system_flag(chk)
    chk.add_argument("--json", dest="json_path", default=None, help="write the prediction here")

    paper = sub.add_parser("paper", help="reproduce the report's experiments into a folder", parents=[debug])
    paper.add_argument("--out", required=True, help="output folder")
    paper.add_argument("--fast", action="store_true", help="short mode (also MOBICOOP_FAST=1)")
    paper.add_argument("--workers", type=int, default=2, help="processes (2)")
    paper.add_argument(
        "--render-only",
        action="store_true",
        help="write OUT/report.md again from OUT/summary.json (nothing is rerun)",
    )

    sw = sub.add_parser(
        "sweep", help="grid of runs: rates x inertia errors x seeds x speeds", parents=[debug]
    )
    sw.add_argument(
        "--controller",
        default="dynamic",
        help="comma-separated controllers: dynamic,kinematic,pinv,impedance (dynamic)",
    )
    sw.add_argument("--rates", default="1000", help="comma-separated control rates [Hz]")
    sw.add_argument("--inertia-errors", default="0", help="comma-separated error levels")
    sw.add_argument("--seeds", default="0", help="comma-separated seeds")
    sw.add_argument("--speeds", default="1", help="comma-separated speed factors")
    _plant_flags(sw)
    _system_flag(sw)
    sw.add_argument("--out", required=True, help="output folder (resumable)")
    sw.add_argument("--workers", type=int, default=1, help="local processes (1)")
    sw.add_argument("--scheduler", default=None, help="Dask scheduler tcp://HOST:PORT")

    bench = sub.add_parser("bench", help="measure speed on this machine", parents=[debug])
    bench.add_argument("--json", dest="json_path", required=True, help="write the figures here")
    bench.add_argument("--tiny", action="store_true", help="tiny smoke mode")

    mj = sub.add_parser("export-mjcf", help="write the system as MuJoCo MJCF", parents=[debug])
    mj.add_argument("path", help="output .xml file")

    view = sub.add_parser("view", help="open the live meshcat viewer and print its URL", parents=[debug])
    view.add_argument(
        "--seconds",
        type=float,
        default=None,
        help=f"keep serving this long, then exit (at most {MAX_VIEW_SECONDS:g}; default: until Ctrl-C)",
    )
    view.add_argument(
        "--host", default="127.0.0.1", help="address the viewer listens on (127.0.0.1; 0.0.0.0 exposes it)"
    )
    return p


def _scenario_flags(p: argparse.ArgumentParser) -> None:
    """The flags of one scenario, shared by ``simulate`` and ``check``."""
    p.add_argument(
        "--controller", default="dynamic", help="dynamic | kinematic | pinv | impedance (default dynamic)"
    )
    p.add_argument("--rate", type=float, default=1000.0, help="control rate [Hz] (1000)")
    p.add_argument(
        "--inertia-error", type=float, default=0.0, help="controller's inertia error level e in [0, 1) (0)"
    )
    p.add_argument("--speed", type=float, default=1.0, help="time-stretch factor (1)")
    p.add_argument("--seed", type=int, default=0, help="seed of the error pattern (0)")
    p.add_argument("--orientation", default="so3", help="so3 | euler (so3; dynamic and pinv controllers)")
    _plant_flags(p)
