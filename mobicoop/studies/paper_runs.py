"""The named runs of ``mobicoop paper`` and how one of them is run.

:data:`RUNS` are the report's runs, their starts, the fast scenario and more arms;
:data:`BEYOND_RUNS` a real robot (limits, faults), load distributions, redundant arms,
force control with a limit active (:data:`LIMITED_RUNS`) and rigid against compliant
grasps (:data:`GRASP_RUNS`). :func:`aggregate_seeds` gives one run's ``by_seed``.
"""

from __future__ import annotations

import json
import math
import statistics
import warnings
from importlib import resources
from pathlib import Path
from typing import Any

from ..exceptions import MobicoopError, MobicoopWarning
from .progress import tick as _tick

__all__ = [
    "RUNS",
    "BEYOND_RUNS",
    "LIMITED_RUNS",
    "GRASP_RUNS",
    "fast_scenario_path",
    "aggregate_seeds",
    "seed_independent",
    "named_run",
    "safe_named_run",
]


def fast_scenario_path() -> Path:
    """The shipped fast scenario (``mobicoop/data/fast_scenario.json``)."""
    return Path(str(resources.files("mobicoop") / "data" / "fast_scenario.json"))


def _quiet_run(cfg):
    """``run_scenario(cfg)`` without its feasibility warning: the report states each run's
    torque and velocity use itself."""
    from ..scenario import run_scenario

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MobicoopWarning)
        return run_scenario(cfg)


def _run(controller, rate, error, speed, duration, seed, kinematic_gains="fixed") -> dict:
    """Metrics (with the verdict) of one paper-scenario run."""
    from ..scenario import ScenarioConfig

    res = _quiet_run(
        ScenarioConfig(
            controller=controller,
            rate_hz=float(rate),
            inertia_error=float(error),
            speed=float(speed),
            duration_s=duration,
            seed=int(seed),
            kinematic_gains=kinematic_gains,
        )
    )
    _tick()
    return _metrics(res)


def _metrics(res) -> dict:
    """``res.metrics()`` plus the verdict (computed here until results.py records it)."""
    m = dict(res.metrics())
    if "verdict" not in m:
        from ..record.verdict import classify_result

        v = classify_result(res)
        m["verdict"] = v.verdict
        m["verdict_reason"] = v.reason
    return m


_FAST = "fast"  # placeholder for the fast scenario's path (resolved in the worker)

RUNS: dict[str, dict[str, Any]] = {
    # the report's runs
    "dynamic_exact": dict(controller="dynamic", inertia_error=0.0, speed=1.0),
    "dynamic_30": dict(controller="dynamic", inertia_error=0.3, speed=1.0),
    "kinematic_quarter_30": dict(controller="kinematic", inertia_error=0.3, speed=0.25),
    "kinematic_full_30": dict(controller="kinematic", inertia_error=0.3, speed=1.0),
    "kinematic_quarter_exact_gravity": dict(
        controller="kinematic", inertia_error=0.3, speed=0.25, kinematic_model_error=False
    ),
    # starts: cold (settle 0) and settled (2 s hold) beside the default 0.2 s hold
    "dynamic_30_cold": dict(controller="dynamic", inertia_error=0.3, speed=1.0, settle_s=0.0),
    "kinematic_quarter_30_cold": dict(controller="kinematic", inertia_error=0.3, speed=0.25, settle_s=0.0),
    "kinematic_full_30_cold": dict(controller="kinematic", inertia_error=0.3, speed=1.0, settle_s=0.0),
    "dynamic_30_settled": dict(controller="dynamic", inertia_error=0.3, speed=1.0, settle_s=2.0),
    "kinematic_quarter_30_settled": dict(controller="kinematic", inertia_error=0.3, speed=0.25, settle_s=2.0),
    "kinematic_full_30_settled": dict(controller="kinematic", inertia_error=0.3, speed=1.0, settle_s=2.0),
    # the fast scenario
    "fast_dynamic_exact": dict(controller="dynamic", inertia_error=0.0, trajectory=_FAST),
    "fast_dynamic_30": dict(controller="dynamic", inertia_error=0.3, trajectory=_FAST),
    "fast_kinematic_30": dict(controller="kinematic", inertia_error=0.3, trajectory=_FAST),
    "fast_kinematic_exact_gravity": dict(
        controller="kinematic", inertia_error=0.3, trajectory=_FAST, kinematic_model_error=False
    ),
    # beyond the report: more arms, other arms (standard layouts, same scenario)
    "dynamic_30_four_pumas": dict(controller="dynamic", inertia_error=0.3, speed=1.0, n_arms=4),
    "dynamic_30_two_ur5": dict(controller="dynamic", inertia_error=0.3, speed=1.0, arm="ur5"),
}

#: Internal wrenches the PUMA's joints cannot deliver on the paper scenario, in the object's
#: axes (the grasp line is the object's z axis): a twist of 30 N m about it (joint 6 is
#: rated 21.3 N m) and a squeeze of 80 N along it.
_WITH_INTERNAL = {
    "paper+twist30": [0.0, 0.0, 0.0, 0.0, 0.0, 30.0],
    "paper+squeeze80": [0.0, 0.0, 80.0, 0.0, 0.0, 0.0],
}


def _paper_with_internal(key: str) -> dict:
    """The paper scenario's file content with the desired internal wrench ``key``."""
    from ..model.trajectory import paper_scenario_path

    data = json.loads(paper_scenario_path().read_text())
    data["internal_wrench"] = list(_WITH_INTERNAL[key])
    data["internal_wrench_frame"] = "object"
    return data


def _limited(trajectory: str, dist: str) -> dict:
    return dict(
        controller="dynamic",
        inertia_error=0.3,
        trajectory=trajectory,
        load_distribution=dist,
        torque_limits="saturate",
    )


#: Force control with a limit active: unrealisable internal wrenches under each
#: distribution, and the fast scenario, with the PUMA's effort limits applied.
LIMITED_RUNS: dict[str, dict[str, Any]] = {
    **{
        f"dynamic_30_{what}_{dist.replace('-', '_')}_saturate": _limited(f"paper+{what}", dist)
        for what in ("twist30", "squeeze80")
        for dist in ("equal", "min-norm", "qp")
    },
    "fast_dynamic_30_saturate": dict(
        controller="dynamic", inertia_error=0.3, trajectory=_FAST, torque_limits="saturate"
    ),
    "fast_kinematic_30_saturate": dict(
        controller="kinematic", inertia_error=0.3, trajectory=_FAST, torque_limits="saturate"
    ),
}

#: Beyond the report: a real robot (limits, faults), load distributions, redundant arms.
BEYOND_RUNS: dict[str, dict[str, Any]] = {
    # a real robot: the PUMA's effort limits applied, sensor faults and delay
    "dynamic_30_saturate": dict(controller="dynamic", inertia_error=0.3, torque_limits="saturate"),
    "kinematic_quarter_30_saturate": dict(
        controller="kinematic", inertia_error=0.3, speed=0.25, torque_limits="saturate"
    ),
    "dynamic_30_faults": dict(
        controller="dynamic", inertia_error=0.3, ft_noise_N=1.0, ft_bias_N=5.0, ft_dropout=0.2, delay_steps=1
    ),
    # load distributions (report limits, i.e. measured, not applied)
    "dynamic_30_equal": dict(controller="dynamic", inertia_error=0.3, load_distribution="equal"),
    "dynamic_30_min_norm": dict(controller="dynamic", inertia_error=0.3, load_distribution="min-norm"),
    "dynamic_30_non_squeezing": dict(
        controller="dynamic", inertia_error=0.3, load_distribution="non-squeezing"
    ),
    "dynamic_30_qp": dict(controller="dynamic", inertia_error=0.3, load_distribution="qp"),
    # ... and under the real limits
    "dynamic_30_qp_saturate": dict(
        controller="dynamic", inertia_error=0.3, load_distribution="qp", torque_limits="saturate"
    ),
    "kinematic_quarter_30_qp_saturate": dict(
        controller="kinematic",
        inertia_error=0.3,
        speed=0.25,
        load_distribution="qp",
        torque_limits="saturate",
    ),
    "fast_dynamic_30_min_norm": dict(
        controller="dynamic", inertia_error=0.3, trajectory=_FAST, load_distribution="min-norm"
    ),
    "kinematic_quarter_30_current_gains": dict(
        controller="kinematic", inertia_error=0.3, speed=0.25, kinematic_gains="current"
    ),
    # redundant arms (7-DOF), sized objects (3 kg)
    "dynamic_30_two_pandas": dict(
        controller="dynamic", inertia_error=0.3, arm="panda", load_distribution="non-squeezing"
    ),
    "kinematic_quarter_30_two_pandas": dict(
        controller="kinematic",
        inertia_error=0.3,
        speed=0.25,
        arm="panda",
        load_distribution="non-squeezing",
    ),
    "dynamic_30_two_xarm7": dict(
        controller="dynamic", inertia_error=0.3, arm="xarm7", load_distribution="non-squeezing"
    ),
}
BEYOND_RUNS.update(LIMITED_RUNS)

_CONTACT = "contact"  # placeholder for the contact task's path (resolved in the worker)


def _grasp_run(controller: str, grasp: str, **extra) -> dict:
    cfg: dict[str, Any] = dict(controller=controller, inertia_error=0.3, grasp=grasp, **extra)
    return cfg


#: Beyond rigid grasps: the three controller families on rigid and compliant grasps (the
#: default pads of :mod:`mobicoop.sim.compliance`), the paper and fast scenarios at full speed,
#: and the contact task (press 20 N on a wall while lifting 10 cm, settled 1 s in contact);
#: the rigid dynamic and kinematic cells are the runs above (``dynamic_30``,
#: ``kinematic_full_30``, ``fast_dynamic_30``, ``fast_kinematic_30``).
GRASP_RUNS: dict[str, dict[str, Any]] = {
    "impedance_30": _grasp_run("impedance", "rigid"),
    "dynamic_30_compliant": _grasp_run("dynamic", "compliant"),
    "kinematic_full_30_compliant": _grasp_run("kinematic", "compliant"),
    "impedance_30_compliant": _grasp_run("impedance", "compliant"),
    "fast_impedance_30": _grasp_run("impedance", "rigid", trajectory=_FAST),
    "fast_dynamic_30_compliant": _grasp_run("dynamic", "compliant", trajectory=_FAST),
    "fast_kinematic_30_compliant": _grasp_run("kinematic", "compliant", trajectory=_FAST),
    "fast_impedance_30_compliant": _grasp_run("impedance", "compliant", trajectory=_FAST),
    "dynamic_30_compliant_stiff10": _grasp_run("dynamic", "compliant", grasp_stiffness="x10"),
    **{
        f"contact_{c}_{g}": _grasp_run(c, g, trajectory=_CONTACT, settle_s=1.0)
        for c in ("impedance", "dynamic")
        for g in ("rigid", "compliant")
    },
}
BEYOND_RUNS.update(GRASP_RUNS)


def seed_independent(cfg: dict) -> bool:
    """Only the inertia-error signs and the sensor noise use the seed."""
    return (
        float(cfg.get("inertia_error", 0.0)) == 0.0
        and not cfg.get("ft_noise_N")
        and not (cfg.get("ft_dropout"))
    )


def named_run(name: str, seed: int, duration, keep: bool = False):
    """(name, seed, metrics, result or None): one seed of one named run at 1 kHz."""
    from ..scenario import ScenarioConfig

    cfg = dict(RUNS.get(name) or BEYOND_RUNS[name])
    if cfg.get("trajectory") == _FAST:
        cfg["trajectory"] = str(fast_scenario_path())
    elif cfg.get("trajectory") == _CONTACT:
        from .grasp_study import contact_task_path

        cfg["trajectory"] = contact_task_path()
        duration = None  # the whole task (5 s) in the fast plan too: it is short
    elif cfg.get("trajectory") in _WITH_INTERNAL:
        cfg["trajectory"] = _paper_with_internal(cfg["trajectory"])
    if cfg.get("grasp_stiffness") == "x10":
        from ..sim.compliance import DEFAULT_STIFFNESS

        cfg["grasp_stiffness"] = tuple(10.0 * k for k in DEFAULT_STIFFNESS)
    cfg.setdefault("rate_hz", 1000.0)
    res = _quiet_run(ScenarioConfig(duration_s=duration, seed=int(seed), **cfg))
    _tick()
    return name, int(seed), _metrics(res), (res if keep else None)


def safe_named_run(name, seed, duration, keep=False):
    """:func:`named_run`, with a run that the current code refuses reported as skipped."""
    try:
        return named_run(name, seed, duration, keep)
    except MobicoopError as exc:
        return name, int(seed), {"skipped": f"{type(exc).__name__}: {exc}"}, None


def aggregate_seeds(per_seed: dict[int, dict]) -> dict:
    """``by_seed`` of one run: per metric min / median / max over the seeds (numbers),
    all / majority / any for booleans (min / median / max), the verdicts per seed and
    the worst of them; None values are left out (a metric that is None for every seed
    gives None)."""
    seeds = sorted(per_seed)
    keys = dict.fromkeys(k for s in seeds for k in per_seed[s])
    out: dict = {}
    from ..record.verdict import STABILITIES, VERDICT_RANK

    for k in keys:
        vals = [per_seed[s].get(k) for s in seeds]
        if k == "verdict":  # worst first: unstable, growing, oscillatory, out-of-tolerance, ...
            vs = [v for v in vals if v is not None]
            out[k] = {
                "per_seed": vals,
                "worst": min(vs, key=lambda v: VERDICT_RANK.get(v, -1)) if vs else None,
            }
            continue
        if k == "stability":
            vs = [v for v in vals if v is not None]
            rank = {s: i for i, s in enumerate(STABILITIES)}
            out[k] = {
                "per_seed": vals,
                "worst": max(vs, key=lambda v: rank.get(v, len(rank))) if vs else None,
            }
            continue
        nums = [v for v in vals if v is not None]
        if not nums or isinstance(nums[0], str | dict | list):
            continue
        if isinstance(nums[0], bool):
            out[k] = {"min": all(nums), "median": sum(nums) * 2 > len(nums), "max": any(nums)}
        elif all(isinstance(v, int | float) and math.isfinite(v) for v in nums):
            out[k] = {"min": min(nums), "median": statistics.median(nums), "max": max(nums)}
    return out
