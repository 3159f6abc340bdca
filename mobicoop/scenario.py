"""Run one scenario: a system, a trajectory, a controller, a rate, a model error, a plant.

:func:`run_scenario` is what users, ``mobicoop simulate``, ``paper`` and ``sweep`` call.
The run lasts the trajectory's duration at the given speed plus ``hold_s`` at rest
(or ``duration_s``).
"""

from __future__ import annotations

import json
from dataclasses import fields, replace
from functools import lru_cache
from pathlib import Path
from typing import cast

import numpy as np
import pinocchio as pin

from .config import (  # noqa: F401 - the settings' names, re-exported
    _BUILT_IN,
    CONTROLLERS,
    SETTLE_MIN_S,
    SETTLE_PERIODS,
    ScenarioConfig,
    _short,
    controller_type,
    default_settle_s,
)
from .controllers.base import Controller, class_path, controller_class, controller_info
from .controllers.distribution import LoadDistribution, distribution_record
from .controllers.dynamic import DynamicHybridController
from .controllers.gains import DynamicGains, KinematicGains, ServoGains
from .controllers.impedance import ImpedanceController
from .controllers.kinematic import KinematicHybridController
from .exceptions import ConfigurationError
from .kernels import platform as plat
from .model.actuators import effort_limits
from .model.catalog import cached_system, default_system, system_from_description
from .model.grasp_settings import combine_grasp, grasp_config
from .model.model_errors import model_error, perturbed_model
from .model.system import System
from .model.trajectory import (
    Trajectory,
    TrajectorySpec,
    load_trajectory,
    paper_scenario_path,
    parse_trajectory,
)
from .record.provenance import git_commit, versions
from .record.results import SimulationResult
from .sim.sensors import FTSensorSpec
from .sim.simulator import Simulator

__all__ = [
    "preflight",
    "CONTROLLERS",
    "ScenarioConfig",
    "run_scenario",
    "make_trajectory",
    "default_system",
    "cached_system",
    "system_from_description",
    "build_controller",
    "default_settle_s",
    "SETTLE_PERIODS",
    "SETTLE_MIN_S",
]


def make_trajectory(
    system: System,
    spec: TrajectorySpec | dict | str | Path | None = None,
    speed: float = 1.0,
    check: bool = True,
    duration_s: float | None = None,
) -> Trajectory:
    """Anchor a trajectory at the system's initial poses (and check it is reachable over
    the simulated span: the first ``duration_s`` seconds when given)."""
    if spec is None:
        spec = paper_scenario_path()
    n_int = 6 * (system.n_arms - 1)
    if isinstance(spec, dict):
        spec = parse_trajectory(spec, n_int)
    elif not isinstance(spec, TrajectorySpec):
        spec = load_trajectory(spec, n_int)
    data = system.model.createData()
    pin.forwardKinematics(system.model, data, system.q0)
    traj = Trajectory(
        spec, data.oMi[system.object_joint_id].copy(), plat.pose_from_q(system.q0[system.q_platform]), speed
    )
    if check:
        from .model.reachability import check_reachable

        check_reachable(system, traj, duration_s=duration_s)
    return traj


def _content_stamp(path: str | None) -> str:
    """sha256 of a trajectory file's bytes (None: the paper scenario's)."""
    import hashlib

    from ._reading import read_regular
    from .exceptions import TrajectoryError
    from .model.trajectory import MAX_FILE_BYTES

    p = paper_scenario_path() if path is None else Path(path)
    raw = read_regular(p, f"trajectory file {str(p)[:60]!r}", TrajectoryError, MAX_FILE_BYTES)
    return hashlib.sha256(raw).hexdigest()


def _default_trajectory(
    path: str | None, speed: float, arm, n_arms: int | None, duration_s: float | None
) -> Trajectory:
    """Anchored (and reachability-checked over the simulated span) trajectory on a
    standard system, cached by the file's content (an edited file is read again)."""
    return _cached_trajectory(path, _content_stamp(path), speed, arm, n_arms, duration_s)


@lru_cache(maxsize=16)
def _cached_trajectory(path, stamp: str, speed: float, arm, n_arms, duration_s) -> Trajectory:
    return make_trajectory(cached_system(arm, n_arms), path, speed, duration_s=duration_s)


def build_controller(
    cfg: ScenarioConfig, system: System, traj: Trajectory, model: pin.Model
) -> DynamicHybridController | KinematicHybridController:
    """The controller of ``cfg`` on ``system`` with the controller's ``model``."""
    # the controller knows its actuators' limits (anti-windup) where the plant saturates
    limits = effort_limits(system) if cfg.torque_limits == "saturate" else None
    gains = cfg.gains_for(cfg.controller)
    cls = controller_type(cfg.controller)
    if issubclass(cls, ImpedanceController):
        return cls(system, traj, cast(DynamicGains, gains), model, cfg.load_distribution, limits)
    if not issubclass(cls, KinematicHybridController):
        # gains_for gives DynamicGains for every controller but the kinematic ones
        return cls(
            system, traj, cast(DynamicGains, gains), model, cfg.orientation, cfg.load_distribution, limits
        )
    kin_model = model if cfg.kinematic_model_error else system.model
    return cls(
        system,
        traj,
        cast(KinematicGains, gains),
        kin_model,
        cfg.load_distribution,
        limits,
        cfg.kinematic_gains,
    )


def _trajectory_record(traj_arg):
    """The trajectory as metadata: inline dict (file content) or None (paper scenario)."""
    if traj_arg is None:
        path = paper_scenario_path()
    elif isinstance(traj_arg, dict):
        return traj_arg
    else:
        path = Path(traj_arg)
    from ._reading import read_regular
    from .exceptions import MobicoopError

    try:
        return json.loads(read_regular(path, "trajectory file", MobicoopError, 4_000_000))
    except (MobicoopError, ValueError, RecursionError):
        return str(path)


def _check_limits(cfg: ScenarioConfig, system, trajectory) -> None:
    """The CLI's limits, for the API too, before any work: :func:`mobicoop.plan.check_plan`
    (physics steps, trajectory span, control instants, delay...) on the config, with the
    span of a trajectory given apart; a given system of at most ``MAX_ARMS`` arms."""
    from ._env import check_numba
    from .plan import MAX_ARMS, check_plan

    check_numba()

    if system is not None:
        if not isinstance(system, System):
            raise ConfigurationError(f"system must be a mobicoop System, got {type(system).__name__}")
        if not 1 <= system.n_arms <= MAX_ARMS:
            raise ConfigurationError(f"the system has {system.n_arms} arms, more than the cap of {MAX_ARMS}")
    if trajectory is None:
        check_plan(cfg)
        return
    if isinstance(trajectory, TrajectorySpec):
        span = trajectory.duration  # nominal: make_trajectory stretches it by 1 / speed
    elif isinstance(trajectory, Trajectory):
        span = trajectory.duration * float(cfg.speed)  # already stretched
    else:
        raise ConfigurationError(
            "trajectory must be a path, a dict, a TrajectorySpec or a "
            f"Trajectory, got {type(trajectory).__name__}"
        )
    check_plan(cfg, span_s=span)


def _field_names() -> str:
    """The fields a user gives (``not_rerunnable`` is the metadata's own), comma-separated."""
    return ", ".join(f.name for f in fields(ScenarioConfig) if f.name != "not_rerunnable")


def _system_and_trajectory(cfg: ScenarioConfig, system, trajectory) -> tuple[System, Trajectory]:
    """The plant and the anchored trajectory of a run (defaults from ``cfg``)."""
    if system is None:
        system = cached_system(cfg.arm, cfg.n_arms)
    if trajectory is None:
        if isinstance(cfg.trajectory, dict) or system is not cached_system(cfg.arm, cfg.n_arms):
            traj = make_trajectory(system, cfg.trajectory, cfg.speed, duration_s=cfg.duration_s)
        else:
            traj = _default_trajectory(cfg.trajectory, float(cfg.speed), cfg.arm, cfg.n_arms, cfg.duration_s)
    elif isinstance(trajectory, TrajectorySpec):
        traj = make_trajectory(system, trajectory, cfg.speed, duration_s=cfg.duration_s)
    elif isinstance(trajectory, Trajectory):
        traj = trajectory
    else:
        raise ConfigurationError(
            "trajectory must be a path, a dict, a TrajectorySpec or a "
            f"Trajectory, got {type(trajectory).__name__}"
        )
    return system, traj


def scenario_inputs(cfg, system, trajectory, fields: dict) -> tuple[ScenarioConfig, System, Trajectory]:
    """(config, system, anchored trajectory) from :func:`run_scenario`'s arguments, checked
    the same way (for :func:`mobicoop.preflight`)."""
    given = dict(fields)
    if isinstance(trajectory, str | Path | dict):
        given["trajectory"] = str(trajectory) if isinstance(trajectory, Path) else trajectory
        trajectory = None
    if cfg is None:
        cfg = ScenarioConfig(**given)
    elif not isinstance(cfg, ScenarioConfig):
        raise ConfigurationError(f"cfg must be a ScenarioConfig, got {type(cfg).__name__}")
    elif given:
        cfg = replace(cfg, **given)
    _check_limits(cfg, system, trajectory)  # the CLI's limits, before any work
    system, traj = _system_and_trajectory(cfg, system, trajectory)
    return cfg, system, traj


def preflight(cfg=None, *, system=None, trajectory=None, **fields) -> dict:
    """The predicted torque and velocity usage of a scenario, without simulating it.

    Takes the arguments of :func:`mobicoop.run_scenario` that define the system, the
    trajectory and the distribution (a :class:`~mobicoop.config.ScenarioConfig` or its
    fields as keywords; ``system``; ``trajectory`` as a path, dict, TrajectorySpec or
    Trajectory); the controller, gains, errors and sensors do not change the prediction.
    Returns the report of :func:`mobicoop.sim.feasibility.predict_usage` (keys
    :data:`~mobicoop.sim.feasibility.PREFLIGHT_KEYS`, strict JSON).
    Bad input raises what ``run_scenario`` raises for it (an unreachable trajectory:
    :class:`~mobicoop.exceptions.TrajectoryError`).
    """
    from .sim.feasibility import cached_prediction, span_of

    cfg, system, traj = scenario_inputs(cfg, system, trajectory, fields)
    return cached_prediction(system, traj, float(cfg.rate_hz), cfg.load_distribution, span_of(cfg, traj))


def run_scenario(
    cfg: ScenarioConfig | None = None,
    *,
    system: System | None = None,
    trajectory: Trajectory | TrajectorySpec | dict | str | Path | None = None,
    controller: str | Controller | None = None,
    gains: dict | ServoGains | None = None,
    sensors: FTSensorSpec | None = None,
    **kwargs,
) -> SimulationResult:
    """Simulate one scenario and return its result (metrics via ``result.metrics()``).

    Args:
        cfg: Settings; or give them as keyword arguments (``controller="kinematic"``...,
            the fields of :class:`ScenarioConfig`). With both, a keyword must agree with
            the config: a conflicting one raises :class:`ConfigurationError`.
        system: The plant (default: the standard system of ``cfg.arm``, ``cfg.n_arms``).
        trajectory: A file path, a dict in the trajectory-file format, a parsed
            :class:`~mobicoop.model.trajectory_file.TrajectorySpec` or an anchored
            :class:`~mobicoop.model.trajectory.Trajectory` (default: ``cfg.trajectory``).
        controller: A name of :data:`CONTROLLERS`, a class path (:func:`~mobicoop.config.controller_type`)
            or a controller instance (anything with ``reset``, ``compute`` and ``info``,
            :class:`~mobicoop.controllers.Controller`; it then owns its model and gains,
            and the metadata records what its ``info()`` says). ``metadata["config"]``
            reruns the run (``run_scenario(**config)``) or says in ``not_rerunnable`` why
            it cannot.
        gains: The controller's gains (dict or dataclass).
        sensors: F/T sensors (default: from the config's ``ft_*`` fields).
    """
    refused = kwargs.get("not_rerunnable") or (
        cfg.not_rerunnable if isinstance(cfg, ScenarioConfig) else None
    )
    if refused:  # a result's config that does not describe its run (checked first)
        raise ConfigurationError(f"this configuration cannot be rerun: {refused}")
    if controller is not None and not isinstance(controller, str):
        instance, name = controller, None
        controller_info(controller)  # the contract, before anything runs
    else:
        instance, name = None, controller
    given = dict(kwargs)
    if name is not None and instance is None:
        given["controller"] = name
    if gains is not None:
        given["gains"] = gains
    if isinstance(trajectory, str | Path | dict):
        given["trajectory"] = str(trajectory) if isinstance(trajectory, Path) else trajectory
        trajectory = None
    cfg = _config_of(cfg, given)
    _check_limits(cfg, system, trajectory)
    if sensors is not None and not isinstance(sensors, FTSensorSpec):
        raise ConfigurationError(f"sensors must be an FTSensorSpec, got {type(sensors).__name__}")
    from ._compile_notice import announce_first_compile

    announce_first_compile()  # the settings are valid: the run will start
    system, traj = _system_and_trajectory(cfg, system, trajectory)
    from .sim.feasibility import warn_if_infeasible

    # a warning, never a refusal; in the distribution the run's controller uses
    ld = controller_info(instance)["load_distribution"] if instance is not None else None
    warn_if_infeasible(cfg, system, traj, ld)
    grasp = combine_grasp(cfg.grasp_spec, system.spec.grasp)  # the documented rule
    described = _not_described(cfg, system, trajectory)  # "" when cfg describes the run
    if cfg.inertia_error > 0:
        model, pattern = perturbed_model(system, cfg.inertia_error, cfg.seed)
    else:
        model, pattern = system.model, {"level": 0.0, "seed": cfg.seed}
    ctrl = instance or build_controller(cfg, system, traj, model)
    from .sim.compliance import make_simulator

    sim = make_simulator(
        system,
        grasp,
        contact=traj.contact,
        max_step=cfg.max_step,
        sensors=sensors or cfg.sensor_spec,
        actuators=cfg.actuator_spec,
    )
    duration = cfg.duration_s if cfg.duration_s is not None else traj.duration + cfg.hold_s
    info = controller_info(ctrl)
    config = cfg.as_dict()
    if instance is not None:
        config = _instance_config(instance, info, cfg, system, traj, duration)
    config.update(grasp_config(grasp, system.spec.grasp))  # reruns on the standard system
    if described:
        config["not_rerunnable"] = described
    meta = _metadata(cfg, info, system, config, grasp, pattern if instance is None else None)
    return sim.run(ctrl, duration, cfg.rate_hz, metadata=meta, settle_s=cfg.settle_used_s)


def _config_of(cfg, given: dict) -> ScenarioConfig:
    """The run's config: ``cfg`` (whose fields the keywords ``given`` must agree with) or
    one built from ``given``."""
    if cfg is None:
        bad = sorted(set(given) - {f.name for f in fields(ScenarioConfig)}, key=str)
        if bad:
            raise ConfigurationError(f"unknown fields {bad}; valid: {_field_names()}")
        cfg = ScenarioConfig(**given)
    else:
        if not isinstance(cfg, ScenarioConfig):
            raise ConfigurationError(f"cfg must be a ScenarioConfig, got {type(cfg).__name__}")
        bad = sorted(set(given) - {f.name for f in fields(ScenarioConfig)})
        if bad:
            raise ConfigurationError(f"unknown fields {bad}; valid: {_field_names()}")
        conflicts = {k: v for k, v in given.items() if getattr(cfg, k) != v}
        if conflicts:
            k = next(iter(conflicts))
            raise ConfigurationError(
                f"keyword {k}={conflicts[k]!r} conflicts with the config's {k}="
                f"{getattr(cfg, k)!r}; give one or the other (or dataclasses.replace(cfg, ...))"
            )
    return cfg


def _not_described(cfg: ScenarioConfig, system: System, trajectory) -> str:
    """Why ``cfg`` does not describe the run ("" when it does)."""
    described = ""
    if trajectory is not None:
        described = (
            f"the trajectory was given as a {type(trajectory).__name__} object, which the "
            "configuration does not record (give a file path or a dict)"
        )
    elif system.model is not cached_system(cfg.arm, cfg.n_arms).model:  # grasps aside
        described = (
            "the system was given as an object, which the configuration does not record "
            "(it names a standard system by arm and n_arms)"
        )
    return described


def _metadata(cfg: ScenarioConfig, info: dict, system: System, config: dict, grasp, pattern) -> dict:
    """The result's metadata: what ran, as the controller's ``info()`` states it."""
    from .record.verdict import Tolerances

    error = info["model_error"]
    return {
        "controller": info["name"],
        "controller_class": info["class"],
        "config": config,
        # the error of the model the controller used, measured (not the keyword)
        "inertia_error": cfg.inertia_error if error is None else round(error, 12),
        "speed": cfg.speed,
        "seed": cfg.seed,
        "orientation": info.get("orientation", cfg.orientation),
        "error_pattern": pattern,
        "gains": info["gains"],
        "load_distribution": distribution_record(info["load_distribution"]),
        "internal_wrench_definition": distribution_record(info["internal_wrench_definition"]),
        "trajectory": _trajectory_record(cfg.trajectory),
        "arm": system.spec.arm_label,
        "n_arms": system.n_arms,
        "versions": versions(),
        "git_commit": git_commit(),
        "tolerances": Tolerances.from_any(cfg.tolerances).__dict__,
        "settle_default": cfg.settle_s is None,
        "grasp": grasp.as_dict(),
    }


def _instance_config(ctrl, info: dict, cfg: ScenarioConfig, system: System, traj, duration: float) -> dict:
    """The configuration that rebuilds the controller instance ``ctrl``: ``cfg`` with the
    controller's class path, gains, distribution, options and measured model error, when
    the controller it builds computes what ``ctrl`` computes (same info, same torques at
    probe instants along the run); else ``cfg`` with ``not_rerunnable`` saying why."""
    config = cfg.as_dict()

    def refused(why: str) -> dict:
        config["controller"] = info["class"]
        config["not_rerunnable"] = why
        return config

    cls = type(ctrl)
    path = info["class"]
    if not isinstance(ctrl, DynamicHybridController | KinematicHybridController):
        return refused(
            f"controller class {path} is not a subclass of mobicoop's hybrid controllers, so a "
            "configuration cannot build it"
        )
    try:
        if controller_class(path) is not cls:
            return refused(f"the class path {path} imports another class than the controller's")
    except ConfigurationError as exc:
        return refused(str(exc))
    own = info["load_distribution"]
    if isinstance(own, LoadDistribution):
        rec = distribution_record(own)
        return refused(
            f"its load distribution is the user's own ({rec}), which a configuration cannot "
            "build (it names a built-in distribution)"
        )
    error = info["model_error"]
    name = next((k for k, c in _BUILT_IN.items() if c is cls), class_path(cls))
    changes: dict = dict(
        controller=name,
        gains=info["gains"],
        load_distribution=info["load_distribution"],
        inertia_error=round(error, 12),
        kinematic_model_error=True,
        torque_limits="saturate" if info["torque_limits_Nm"] is not None else "report",
    )
    if "orientation" in info:
        changes["orientation"] = info["orientation"]
    if "gain_mode" in info:
        changes["kinematic_gains"] = info["gain_mode"]
    try:
        again = ScenarioConfig(**{**config, **changes})
        if again.inertia_error > 0:
            model = perturbed_model(system, again.inertia_error, again.seed)[0]
        else:
            model = system.model
        twin = build_controller(again, system, traj, model)
    except (ConfigurationError, TypeError) as exc:
        return refused(f"the controller cannot be rebuilt from a configuration: {exc}")
    mine, theirs = dict(info), controller_info(twin)
    for k in ("allocation", "model_error"):  # run state; the models are compared below
        del mine[k], theirs[k]
    if mine != theirs:
        k = next(k for k in mine if mine.get(k) != theirs.get(k))
        return refused(f"its {k} ({mine.get(k)!r}) is not what a configuration gives ({theirs.get(k)!r})")
    if model_error(ctrl.model, twin.model) != 0.0:
        return refused(
            f"its model is not perturbed_model(system, {again.inertia_error:g}, seed={again.seed}) "
            "(a model of the user's own)"
        )
    if not _same_commands(ctrl, twin, system, cfg.rate_hz, duration):
        return refused("its commands differ from those of the controller the configuration builds")
    return again.as_dict()


def _same_commands(a, b, system: System, rate_hz: float, duration: float) -> bool:
    """Whether controllers ``a`` and ``b`` command the same torques at rest at the start
    pose at five instants spread over the run (both reset; the run resets them again)."""
    sim = Simulator(system)
    f_h = np.zeros((system.n_arms, 6))
    period = 1.0 / rate_hz
    for c in (a, b):
        c.reset(system, period)
    same = True
    for t in np.linspace(0.0, duration, 5):
        meas = sim.measure(float(period * round(t / period)), system.q0, np.zeros(system.nv), f_h)
        same = same and bool(np.array_equal(a.compute(meas).tau, b.compute(meas).tau))
    for c in (a, b):
        c.reset(system, period)
    return same
