"""Figures of the report, as :class:`matplotlib.figure.Figure` objects.

Every function builds a bare :class:`~matplotlib.figure.Figure` (no ``pyplot``, no
global state): it never selects or switches the session's matplotlib backend and never
registers the figure with ``pyplot``, so a Jupyter session keeps plotting as before. Each
returns its Figure (Jupyter displays it inline; ``fig.savefig(...)`` saves it) and, given
``path``, also writes it as PNG (atomically: a temporary file in the same folder, then a
rename).

* :func:`plot_trajectories`: the desired object and platform trajectories (report Fig. 3),
  or a run's motion against its desired one.
* :func:`plot_errors`: object, platform and internal-wrench tracking errors of one run
  (report Figs. 4 and 5).
* :func:`plot_stability_map`: the outcome of each case of a sweep table over control rate
  x inertia error, per controller, coloured by the run's largest object position error.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..exceptions import MissingExtraError
from ..outputs import write_atomic

if TYPE_CHECKING:  # pragma: no cover - for annotations only
    from matplotlib.figure import Figure

__all__ = ["plot_trajectories", "plot_errors", "plot_stability_map"]

_DPI = 110


def _figure(**kwargs) -> Figure:
    """A new bare Figure (matplotlib is imported here: it is only needed for plots)."""
    try:
        from matplotlib.figure import Figure
    except ImportError as exc:  # pragma: no cover - matplotlib is a core dependency
        raise MissingExtraError("matplotlib", "plots") from exc
    return Figure(**kwargs)


def _finish(fig: Figure, path: str | Path | None) -> Figure:
    """Write ``fig`` as PNG at ``path`` (if given) and return it."""
    if path is not None:
        write_atomic(Path(path), lambda f: fig.savefig(f, format="png", dpi=_DPI), binary=True)
    return fig


def _motion(t, p, R, pl):
    """Position change, rotation vector and angle of R(t) R(0)^T, platform pose change."""
    import pinocchio as pin

    from ..kernels.orientation import rotation_angle

    R0 = R[0]
    return {
        "t": t,
        "p": p,
        "dp": p - p[0],
        "rv": np.array([pin.log3(Rk @ R0.T) for Rk in R]),
        "ang": np.array([rotation_angle(Rk, R0) for Rk in R]),
        "pl": pl,
        "dpl": pl - pl[0],
    }


def _desired_from_trajectory(traj, n: int) -> dict:
    t = np.linspace(0.0, traj.duration, n)
    S = [traj.sample(float(x)) for x in t]
    return _motion(
        t,
        np.array([s.object_position for s in S]),
        np.array([s.object_rotation for s in S]),
        np.array([s.platform_pose for s in S]),
    )


def _from_log(result) -> tuple[dict | None, dict]:
    """(desired or None, actual) object and platform motion from a run's log."""
    import pinocchio as pin

    A = result.arrays
    t = A["t"]
    pose = A["object_pose"]
    R = np.array([pin.Quaternion(q[6], q[3], q[4], q[5]).matrix() for q in pose])  # xyzw
    actual = _motion(t, pose[:, :3], R, A["platform_pose"])
    desired = None
    if "object_position_des" in A and np.isfinite(A["object_position_des"]).all() and len(t):
        desired = _motion(t, A["object_position_des"], A["object_rotation_des"], A["platform_pose_des"])
    return desired, actual


def plot_trajectories(source, path: str | Path | None = None, n: int = 400, title: str = "") -> Figure:
    """Object and platform motion against time and from above (report Fig. 3).

    Panels: the object COM position change [m] and orientation change (rotation vector of
    R(t) R(0)^T and its angle [rad]), world axes; the platform pose change (x, y [m],
    yaw phi [rad]); a top view of the platform and object centre paths with the platform
    heading. Changes are taken from the first sample.

    Args:
        source: An anchored :class:`~mobicoop.model.trajectory.Trajectory` (its desired motion),
            or a :class:`~mobicoop.record.results.SimulationResult` (the motion of the run, solid,
            and the desired motion it was given, dashed, at the logged instants).
        path: Where to write the PNG (None: write nothing).
        n: Number of samples over a trajectory's duration (ignored for a result).
        title: Figure title (default: says what is plotted).

    Returns:
        The Figure.
    """
    if hasattr(source, "arrays"):
        desired, actual = _from_log(source)
        series = [(actual, "-", "actual"), *([(desired, "--", "desired")] if desired else [])]
        what = "Object and platform motion of the run (solid) and desired (dashed)"
    else:
        series = [(_desired_from_trajectory(source, n), "-", "desired")]
        what = "Desired object and platform trajectories (cf. report Fig. 3)"
    fig = _figure(figsize=(11, 7.5), layout="constrained")
    ax = fig.subplots(2, 2)
    for m, style, kind in series:
        t = m["t"]
        for k, lab in enumerate("xyz"):
            ax[0, 0].plot(t, m["dp"][:, k], style, color=f"C{k}", label=f"{lab} - {lab}0 ({kind})")
            ax[0, 1].plot(t, m["rv"][:, k], style, color=f"C{k}", label=f"rotation vector {lab} ({kind})")
        ax[0, 1].plot(t, m["ang"], style, color="k", label=f"rotation angle ({kind})")
        for k, lab in enumerate(("x [m]", "y [m]", "phi [rad]")):
            ax[1, 0].plot(t, m["dpl"][:, k], style, color=f"C{k}", label=f"{lab} ({kind})")
        pl, p = m["pl"], m["p"]
        ax[1, 1].plot(pl[:, 0], pl[:, 1], style, color="C0", label=f"platform centre ({kind})")
        ax[1, 1].plot(p[:, 0], p[:, 1], style, color="C1", label=f"object centre ({kind})")
    m = series[-1][0]
    pl = m["pl"]
    step = max(1, len(pl) // 12)
    ax[1, 1].quiver(
        pl[::step, 0],
        pl[::step, 1],
        np.cos(pl[::step, 2]),
        np.sin(pl[::step, 2]),
        scale=25,
        width=0.004,
        label=f"platform heading ({series[-1][2]})",
    )
    ax[0, 0].set(
        xlabel="time [s]", ylabel="object position change [m]", title="object COM position (world axes)"
    )
    ax[0, 1].set(
        xlabel="time [s]",
        ylabel="object orientation change [rad]",
        title="object orientation log(R R0^T) (world axes)",
    )
    ax[1, 0].set(xlabel="time [s]", ylabel="platform pose change [m, rad]", title="platform pose (world)")
    ax[1, 1].set(xlabel="x [m]", ylabel="y [m]", title="top view (world)", aspect="equal")
    for a in ax.ravel():
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7)
        a.title.set_fontsize(9)
    fig.suptitle(title or what)
    return _finish(fig, path)


def _default_error_title(result) -> str:
    m = result.metadata
    parts = [f"{m.get('controller', 'controller')} controller"]
    if "arm" in m and "n_arms" in m:
        parts.append(f"{m['n_arms']} x {m['arm']}")
    if m.get("inertia_error"):
        parts.append(f"±{100 * float(m['inertia_error']):g} % inertia errors")
    if "rate_hz" in m:
        parts.append(f"{float(m['rate_hz']):g} Hz")
    return "Tracking errors: " + ", ".join(parts)


def plot_errors(result, path: str | Path | None = None, title: str | None = None) -> Figure:
    """Tracking errors of one run against time (report Figs. 4, 5).

    Panels: object COM and platform position error norms [mm]; object orientation error
    angle and platform yaw error [mrad]; internal force and moment errors. The internal
    wrench plotted is the TRUE one, f_int = N^+ W_bar f_h of the plant's grasp wrenches
    (log key ``internal_wrench``, world axes, basis of
    :func:`mobicoop.kernels.grasp.internal_basis`), not what the noisy sensors reported; the error
    is desired minus true. For L = 2 the six components are drawn; for L > 2 the force
    and moment error norms of each consecutive pair (e_k - e_{k+1}).

    Args:
        result: A :class:`~mobicoop.record.results.SimulationResult`.
        path: Where to write the PNG (None: write nothing).
        title: Figure title (default: controller, system, error level and rate from the
            result's metadata). The run's outcome is appended.

    Returns:
        The Figure.
    """
    A = result.arrays
    t = A["t"]
    fig = _figure(figsize=(11, 7.5), layout="constrained")
    ax = fig.subplots(2, 2, sharex=True)
    ax[0, 0].plot(t, 1e3 * A["object_position_error"], label="object COM position |e| [mm]")
    ax[0, 0].plot(t, 1e3 * A["platform_position_error"], label="platform position |e| [mm]")
    ax[0, 0].set(ylabel="position error [mm]", title="position errors (norms)")
    ax[0, 1].plot(t, 1e3 * A["object_orientation_error"], label="object orientation angle [mrad]")
    ax[0, 1].plot(t, 1e3 * A["platform_yaw_error"], label="platform yaw |e| [mrad]")
    ax[0, 1].set(ylabel="orientation error [mrad]", title="orientation errors")
    fint = np.asarray(A["internal_wrench"], float).reshape(len(t), -1)
    fdes = np.asarray(A["internal_wrench_des"], float).reshape(len(t), -1)
    e = fdes - fint if fint.shape[1] else np.zeros((len(t), 6))
    n_pairs = max(1, e.shape[1] // 6)
    what = "true internal {} error: f_int,des - N^+ W_bar f_h\n(of the plant's grasp wrenches, world axes)"
    if n_pairs == 1:
        for k, lab in enumerate(["fx", "fy", "fz"]):
            ax[1, 0].plot(t, e[:, k], label=f"{lab} error")
        for k, lab in enumerate(["nx", "ny", "nz"]):
            ax[1, 1].plot(t, e[:, 3 + k], label=f"{lab} error")
        flab, nlab = "internal force error [N]", "internal moment error [N m]"
    else:
        for k in range(n_pairs):
            blk = e[:, 6 * k : 6 * k + 6]
            ax[1, 0].plot(t, np.linalg.norm(blk[:, :3], axis=1), label=f"pair {k + 1}-{k + 2}")
            ax[1, 1].plot(t, np.linalg.norm(blk[:, 3:], axis=1), label=f"pair {k + 1}-{k + 2}")
        flab, nlab = "internal force error norm [N]", "internal moment error norm [N m]"
    ax[1, 0].set(xlabel="time [s]", ylabel=flab, title=what.format("force"))
    ax[1, 1].set(xlabel="time [s]", ylabel=nlab, title=what.format("moment"))
    for a in ax.ravel():
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
        a.title.set_fontsize(9)
    if result.stable:
        status = "stable"
    else:
        ft = result.fail_time_s
        status = "UNSTABLE" + (f" at t = {ft:.3f} s" if ft is not None else "")
    fig.suptitle(f"{title or _default_error_title(result)} ({status})")
    return _finish(fig, path)


_OUTCOMES = {  # verdict -> (marker, colour or None for the error colour map, label)
    "ok": ("o", None, "ok"),
    "out-of-tolerance": ("D", "purple", "out of tolerance"),
    "oscillatory": ("^", "orange", "oscillatory"),
    "growing": ("v", "brown", "growing"),
    "untracked": ("s", "grey", "untracked"),
    "unstable": ("x", "red", "unstable"),
}


def _outcome(row: dict) -> str:
    """A row's verdict (``verdict`` column if the table has one, else from ``stable``)."""
    v = row.get("verdict")
    if v in _OUTCOMES:
        return v
    stable = row["stable"]
    if isinstance(stable, str):
        stable = stable.strip().lower() in ("true", "1")
    return "ok" if stable else "unstable"


def _number(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def plot_stability_map(
    rows: list[dict],
    path: str | Path | None = None,
    title: str = "Outcome of each run over control rate x inertia error",
) -> Figure:
    """One panel per controller over control rate [Hz] (log scale) x inertia error e.

    Runs with verdict ``ok`` (or ``stable`` in tables without a verdict) are dots coloured
    by their largest object position error [mm]; ``out-of-tolerance`` runs purple diamonds,
    ``oscillatory`` orange triangles, ``growing`` brown triangles, ``untracked`` grey
    squares, ``unstable`` red crosses.

    Args:
        rows: The sweep table (:func:`mobicoop.studies.sweep.run_sweep`'s rows, or the rows of
            ``results.csv``): dicts with ``controller``, ``rate_hz``, ``inertia_error``,
            ``speed``, ``stable`` (and ``verdict``, ``object_position_error_max_m``).
        path: Where to write the PNG (None: write nothing).
        title: Figure title.

    Returns:
        The Figure.
    """
    ctrls = sorted({r["controller"] for r in rows})
    fig = _figure(figsize=(5.5 * max(1, len(ctrls)) + 1.0, 4.5), layout="constrained")
    axes = fig.subplots(1, max(1, len(ctrls)), squeeze=False)[0]
    sc = None
    for ax, c in zip(axes, ctrls, strict=False):
        rs = [r for r in rows if r["controller"] == c]
        for verdict, (marker, colour, label) in _OUTCOMES.items():
            sel = [r for r in rs if _outcome(r) == verdict]
            if not sel:
                continue
            x = [_number(r["rate_hz"]) for r in sel]
            y = [_number(r["inertia_error"]) for r in sel]
            if colour is None:
                err = [1e3 * _number(r.get("object_position_error_max_m")) for r in sel]
                sc = ax.scatter(x, y, c=err, cmap="viridis", s=90, edgecolors="k", label=label, vmin=0)
            else:
                ax.scatter(x, y, marker=marker, c=colour, s=90, label=label)
        speeds = sorted({_number(r["speed"]) for r in rs})
        ax.set(
            xscale="log",
            xlabel="control rate [Hz]",
            ylabel="inertia error level e [-]",
            title=f"{c} controller (speed x{', '.join(f'{s:g}' for s in speeds)})",
        )
        ax.grid(True, alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="upper left")
    if sc is not None:
        fig.colorbar(sc, ax=list(axes), label="max object position error [mm]")
    fig.suptitle(title)
    return _finish(fig, path)
