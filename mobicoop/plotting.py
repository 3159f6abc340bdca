"""Figures of the report (matplotlib extra; imported lazily, Agg backend).

* :func:`plot_trajectories`: the desired object and platform trajectories (report Fig. 3).
* :func:`plot_errors`: object, platform and internal-wrench tracking errors of one run
  (report Figs. 4 and 5).
* :func:`plot_stability_map`: stable / unstable over control rate x inertia error, per
  controller, coloured by the run's largest object position error.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .exceptions import MissingExtraError
from .results import write_atomic

__all__ = ["plot_trajectories", "plot_errors", "plot_stability_map"]


def _plt():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise MissingExtraError("matplotlib", "plots") from exc
    return plt


def _save(fig, path: Path) -> Path:
    plt = _plt()
    path = Path(path)
    write_atomic(path, lambda f: fig.savefig(f, format="png", dpi=110), binary=True)
    plt.close(fig)
    return path


def plot_trajectories(traj, path: str | Path, n: int = 400, title: str = "") -> Path:
    """Desired object position/orientation and platform x, y, phi against time, and a top
    view of the platform path with the object (report Fig. 3)."""
    from .orientation import rotation_angle

    plt = _plt()
    t = np.linspace(0.0, traj.duration, n)
    S = [traj.sample(float(x)) for x in t]
    p = np.array([s.object_position for s in S])
    ang = np.array([rotation_angle(s.object_rotation, S[0].object_rotation) for s in S])
    rv = np.array([_rotvec(s.object_rotation @ S[0].object_rotation.T) for s in S])
    pl = np.array([s.platform_pose for s in S])
    fig, ax = plt.subplots(2, 2, figsize=(11, 7.5))
    for k, lab in enumerate("xyz"):
        ax[0, 0].plot(t, p[:, k] - p[0, k], label=f"{lab} - {lab}0")
    ax[0, 0].set(xlabel="time [s]", ylabel="object position change [m]",
                 title="object position (world)")
    for k, lab in enumerate("xyz"):
        ax[0, 1].plot(t, rv[:, k], label=f"rotation vector {lab}")
    ax[0, 1].plot(t, ang, "k--", label="rotation angle")
    ax[0, 1].set(xlabel="time [s]", ylabel="object orientation change [rad]",
                 title="object orientation (world, from start)")
    ax[1, 0].plot(t, pl[:, 0] - pl[0, 0], label="x [m]")
    ax[1, 0].plot(t, pl[:, 1] - pl[0, 1], label="y [m]")
    ax[1, 0].plot(t, pl[:, 2] - pl[0, 2], label="phi [rad]")
    ax[1, 0].set(xlabel="time [s]", ylabel="platform pose change [m, rad]", title="platform")
    ax[1, 1].plot(pl[:, 0], pl[:, 1], label="platform centre")
    ax[1, 1].plot(p[:, 0], p[:, 1], label="object centre")
    step = max(1, n // 12)
    ax[1, 1].quiver(pl[::step, 0], pl[::step, 1], np.cos(pl[::step, 2]), np.sin(pl[::step, 2]),
                    scale=25, width=0.004, label="platform heading")
    ax[1, 1].set(xlabel="x [m]", ylabel="y [m]", title="top view", aspect="equal")
    for a in ax.ravel():
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(title or "Desired object and platform trajectories (cf. report Fig. 3)")
    fig.tight_layout()
    return _save(fig, path)


def _rotvec(R):
    import pinocchio as pin

    return pin.log3(R)


def plot_errors(result, path: str | Path, title: str) -> Path:
    """Tracking errors of one run against time (report Figs. 4, 5)."""
    plt = _plt()
    A = result.arrays
    t = A["t"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    ax[0, 0].plot(t, 1e3 * A["object_position_error"], label="object position |e| [mm]")
    ax[0, 0].plot(t, 1e3 * A["platform_position_error"], label="platform position |e| [mm]")
    ax[0, 0].set(ylabel="position error [mm]", title="position errors")
    ax[0, 1].plot(t, 1e3 * A["object_orientation_error"], label="object orientation angle [mrad]")
    ax[0, 1].plot(t, 1e3 * A["platform_yaw_error"], label="platform yaw |e| [mrad]")
    ax[0, 1].set(ylabel="orientation error [mrad]", title="orientation errors")
    fint = A["internal_wrench"]
    fdes = A["internal_wrench_des"]
    e = fdes - fint if fint.size else np.zeros((len(t), 6))
    for k, lab in enumerate(["fx", "fy", "fz"]):
        ax[1, 0].plot(t, e[:, k], label=f"{lab} error")
    ax[1, 0].set(xlabel="time [s]", ylabel="internal force error [N]",
                 title="internal force f_int (des - measured, world axes)")
    for k, lab in enumerate(["nx", "ny", "nz"]):
        ax[1, 1].plot(t, e[:, 3 + k], label=f"{lab} error")
    ax[1, 1].set(xlabel="time [s]", ylabel="internal moment error [N m]",
                 title="internal moment f_int (des - measured, world axes)")
    for a in ax.ravel():
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    status = "stable" if result.stable else f"UNSTABLE at t = {result.fail_time_s:.3f} s"
    fig.suptitle(f"{title} ({status})")
    fig.tight_layout()
    return _save(fig, path)


def plot_stability_map(rows: list[dict], path: str | Path,
                       title: str = "Stability over control rate x inertia error") -> Path:
    """One panel per controller: stable runs as dots coloured by their largest object
    position error [mm], unstable runs as red crosses."""
    plt = _plt()
    ctrls = sorted({r["controller"] for r in rows})
    fig, axes = plt.subplots(1, len(ctrls), figsize=(5.5 * len(ctrls), 4.5), squeeze=False)
    sc = None
    for ax, c in zip(axes[0], ctrls, strict=True):
        rs = [r for r in rows if r["controller"] == c]
        st = [r for r in rs if r["stable"]]
        un = [r for r in rs if not r["stable"]]
        if st:
            sc = ax.scatter([r["rate_hz"] for r in st], [r["inertia_error"] for r in st],
                            c=[1e3 * r["object_position_error_max_m"] for r in st],
                            cmap="viridis", s=90, edgecolors="k", label="stable", vmin=0)
        if un:
            ax.scatter([r["rate_hz"] for r in un], [r["inertia_error"] for r in un], marker="x",
                       c="red", s=90, label="unstable")
        speeds = sorted({r["speed"] for r in rs})
        ax.set(xscale="log", xlabel="control rate [Hz]", ylabel="inertia error level e [-]",
               title=f"{c} controller (speed x{', '.join(f'{s:g}' for s in speeds)})")
        ax.grid(True, alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="upper left")
    if sc is not None:
        fig.colorbar(sc, ax=axes[0].tolist(), label="max object position error [mm]")
    fig.suptitle(title)
    return _save(fig, path)
