"""The grasp-model comparison: the three controller families on rigid and compliant grasps,
and the contact task (for ``mobicoop paper``'s section; each run is a
:func:`~mobicoop.scenario.run_scenario` call with the settings named here).

:func:`grasp_comparison` runs controllers x grasp models x scenarios x seeds at one
inertia-error level and summarises each cell over the seeds (lowest ``ok`` rate, worst
object error, internal wrench, slip margin, torque use); :func:`contact_task` runs the
press-and-slide task (``data/contact_scenario.json``: 20 N on a wall while lifting 10 cm)
and :func:`plot_contact_task` draws its contact force against the desired one.
"""

from __future__ import annotations

from importlib import resources
from typing import Any

import numpy as np

from ..scenario import run_scenario

__all__ = ["COMPARISON", "contact_task_path", "grasp_comparison", "contact_task", "plot_contact_task"]

#: The comparison's settings: controllers, grasp models, scenarios (None: the paper's), the
#: inertia-error level, the paper's seeds, and the contact task's settling time [s].
COMPARISON = {
    "controllers": ("dynamic", "kinematic", "impedance"),
    "grasps": ("rigid", "compliant"),
    "scenarios": {"paper": None, "fast": "fast_scenario.json"},
    "inertia_error": 0.3,
    "seeds": (0, 1, 2, 3, 4),
    "contact_settle_s": 1.0,
}

_KEYS = (
    "object_position_error_max_m",
    "internal_force_error_max_N",
    "internal_moment_error_max_Nm",
    "torque_usage_max",
    "contact_force_error_max_N",
)


def _data_path(name: str) -> str:
    return str(resources.files("mobicoop") / "data" / name)


def contact_task_path() -> str:
    """The contact task's trajectory file (press 20 N on a wall while lifting 10 cm)."""
    return _data_path("contact_scenario.json")


def _summary(runs: dict[int, dict]) -> dict:
    """Over the seeds: ok rate, the worst (largest) of each error, the smallest slip margin."""
    ms = list(runs.values())
    out: dict = {"ok_rate": sum(m.get("verdict") == "ok" for m in ms) / len(ms) if ms else None}
    for k in _KEYS:
        vals = [m[k] for m in ms if m.get(k) is not None]
        out[k] = max(vals) if vals else None
    slips = [m["grasp_slip_margin_min"] for m in ms if m.get("grasp_slip_margin_min") is not None]
    out["grasp_slip_margin_min"] = min(slips) if slips else None
    out["verdicts"] = {s: m.get("verdict") for s, m in runs.items()}
    return out


def grasp_comparison(settings: dict | None = None, **run_options) -> dict:
    """{scenario: {controller: {grasp: {"runs": {seed: metrics}, "summary": {...}}}}} for
    the settings of :data:`COMPARISON` (entries of ``settings`` override them);
    ``run_options`` go to every :func:`run_scenario` call (e.g. ``duration_s``)."""
    cfg = dict(COMPARISON, **(settings or {}))
    out: dict = {}
    for scen, traj in cfg["scenarios"].items():
        path = None if traj is None else _data_path(traj)
        for ctrl in cfg["controllers"]:
            for grasp in cfg["grasps"]:
                runs = {
                    seed: run_scenario(
                        controller=ctrl,
                        grasp=grasp,
                        inertia_error=cfg["inertia_error"],
                        seed=seed,
                        trajectory=path,
                        **run_options,
                    ).metrics()
                    for seed in cfg["seeds"]
                }
                out.setdefault(scen, {}).setdefault(ctrl, {})[grasp] = {
                    "runs": runs,
                    "summary": _summary(runs),
                }
    return out


def contact_task(controller: str = "impedance", grasp: str = "compliant", seed: int = 0, **run_options):
    """The contact task's :class:`~mobicoop.record.results.SimulationResult` (+-30 % inertia
    errors by default, settled 1 s in contact before t = 0: the task starts pressing)."""
    opts: dict[str, Any] = dict(
        inertia_error=COMPARISON["inertia_error"], settle_s=COMPARISON["contact_settle_s"]
    )
    opts.update(run_options)
    return run_scenario(controller=controller, grasp=grasp, seed=seed, trajectory=contact_task_path(), **opts)


def plot_contact_task(results: dict):
    """Normal contact force [N] against time for {label: result} of :func:`contact_task`,
    with the desired force: a matplotlib ``Figure``."""
    from matplotlib.figure import Figure

    from ..model.contact import PlaneContact, contact_wrenches

    fig = Figure(figsize=(6, 3.2))
    ax = fig.add_subplot(1, 1, 1)
    desired = None
    for label, r in results.items():
        W = contact_wrenches(r)
        if W is None:
            continue
        c = PlaneContact.from_dict(r.metadata["contact"])
        desired = c.force
        ax.plot(r.arrays["t"], W[:, :3] @ np.array(c.normal), label=label)
    if desired is not None:
        ax.axhline(desired, color="k", ls="--", lw=0.8, label="desired")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("normal contact force [N]")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig
