"""Run one scenario: a system, a trajectory, a controller, a rate, a model error, a plant.

:func:`run_scenario` is what users, ``mobicoop simulate``, ``paper`` and ``sweep`` call.
The run lasts the trajectory's duration at the given speed plus ``hold_s`` at rest
(or ``duration_s``).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, fields, replace
from functools import lru_cache
from pathlib import Path
from typing import cast

import numpy as np
import pinocchio as pin

from .controllers.base import Controller, class_path, controller_class, controller_info
from .controllers.dynamic import ORIENTATIONS, DynamicHybridController
from .controllers.gains import DynamicGains, KinematicGains, ServoGains
from .controllers.impedance import ImpedanceController
from .controllers.kinematic import GAIN_MODES, KinematicHybridController
from .controllers.pinv import PseudoInverseController
from .exceptions import ConfigurationError
from .kernels import platform as plat
from .kernels.distribution import DISTRIBUTIONS
from .model.actuators import TORQUE_LIMIT_MODES, ActuatorSpec, effort_limits
from .model.catalog import cached_system, default_system, system_from_description
from .model.model_errors import check_error_level, model_error, perturbed_model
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
from .sim.sensors import FTSensorSpec, check_filter_cutoff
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

CONTROLLERS = ("dynamic", "kinematic", "pinv", "impedance")
_BUILT_IN = {
    "dynamic": DynamicHybridController,
    "kinematic": KinematicHybridController,
    "pinv": PseudoInverseController,
    "impedance": ImpedanceController,
}

SETTLE_PERIODS = 50
"""Default settle: at least this many control periods before t = 0 ..."""

SETTLE_MIN_S = 0.2
"""... and at least this long [s] (10 time constants of the internal-wrench servo, K_i = 50 1/s)."""


def default_settle_s(rate_hz: float) -> float:
    """The default settle time [s] at ``rate_hz``: max(SETTLE_PERIODS control periods,
    SETTLE_MIN_S), so that a run at any rate starts settled (0.2 s at 1 kHz, 1.92 s at
    26 Hz)."""
    return max(SETTLE_PERIODS / float(rate_hz), SETTLE_MIN_S)


def controller_type(controller: str) -> type[DynamicHybridController] | type[KinematicHybridController]:
    """The controller class of a :class:`ScenarioConfig` ``controller``: a name of
    :data:`CONTROLLERS`, or the class path (``module.qualname``) of a subclass of
    :class:`~mobicoop.controllers.DynamicHybridController` or
    :class:`~mobicoop.controllers.KinematicHybridController` whose constructor takes theirs
    (what a result's metadata records for such an instance)."""
    if not isinstance(controller, str):
        raise ConfigurationError(f"controller must be a name of {list(CONTROLLERS)}, got {controller!r}")
    if controller in _BUILT_IN:
        return _BUILT_IN[controller]
    if "." not in controller:
        raise ConfigurationError(
            f"unknown controller {controller!r}; valid choices: {list(CONTROLLERS)} "
            "(or the class path of a subclass of one)"
        )
    cls = controller_class(controller)
    if issubclass(cls, DynamicHybridController) or issubclass(cls, KinematicHybridController):
        return cls
    raise ConfigurationError(
        f"controller class {controller!r} is not a subclass of DynamicHybridController or "
        "KinematicHybridController: a configuration cannot build it (pass an instance)"
    )


def _short(x, n: int = 60) -> str:
    """repr of a bad value cut to ``n`` characters (a message stays one line)."""
    r = repr(x)
    return r if len(r) <= n else r[: n - 3] + "..."


def _number(name, x, lo=None, hi=None, lo_open=False, allow_none=False):
    if x is None and allow_none:
        return
    if isinstance(x, bool) or not isinstance(x, int | float | np.integer | np.floating):
        raise ConfigurationError(f"{name} must be a finite number, got {_short(x)}")
    try:
        finite = math.isfinite(x)
    except OverflowError:  # an integer beyond float range
        finite = False
    if not finite:
        raise ConfigurationError(f"{name} must be a finite number, got {_short(x)}")
    if lo is not None and (x <= lo if lo_open else x < lo):
        raise ConfigurationError(f"{name} must be {'>' if lo_open else '>='} {lo:g}, got {x!r}")
    if hi is not None and x > hi:
        raise ConfigurationError(f"{name} must be <= {hi:g}, got {x!r}")


@dataclass(frozen=True)
class ScenarioConfig:
    """One run's settings (validated on construction).

    Attributes:
        controller: "dynamic", "kinematic", "pinv" (the composite stacked baseline) or
            "impedance" (:mod:`mobicoop.controllers.impedance`), or the class path of a
            subclass of one (:func:`controller_type`).
        rate_hz: Control rate [Hz]. inertia_error: e in [0, 1). speed: time-stretch factor.
        seed: Seed of the inertia-error sign pattern (and of the sensor noise), >= 0.
        orientation: "so3" or "euler" (dynamic controller only).
        trajectory: Path of a trajectory file, or a dict in the file's format (None: the
            paper scenario).
        hold_s: Rest time after the trajectory ends [s].
        settle_s: Time the controller holds the start pose before t = 0, not logged [s]
            (0: a cold start), "converged" (until the internal-wrench error is below
            :data:`mobicoop.sim.simulator.SETTLE_CONVERGED`, at most 2 s), or None: the
            default :func:`default_settle_s` (max(50 control periods, 0.2 s)).
        tolerances: Performance tolerances (a dict of
            :class:`mobicoop.record.verdict.Tolerances` fields or a Tolerances; None: 5 cm,
            0.2 rad, 100 N, 50 N m), what the verdict judges the errors against.
        max_step: Largest physics step [s].
        kinematic_model_error: Give the kinematic controller's gravity model the error too.
        arm, n_arms: The system (standard layout of :func:`mobicoop.load_system`): an arm
            name of :data:`mobicoop.model.arms.ARM_NAMES`, "name1,name2" or a tuple for mixed
            arms; L (None: 2, or the number of arms named).
        duration_s: Simulated time [s] (None: the trajectory's duration plus ``hold_s``).
        torque_limits: "report" (apply the command, measure the excess) or "saturate".
        friction: Joint friction in the plant (unknown to the controllers).
        delay_steps: Control periods between a measurement and its torque.
        ft_noise_N, ft_bias_N: F/T force noise sigma and bias [N] (moments: 0.05 m x).
        ft_dropout: Probability that an F/T reading is lost. ft_filter_hz: low-pass [Hz].
        load_distribution: "equal" (the report's), "min-norm", "non-squeezing", "qp".
        gains: The controller's gains (a dict of :class:`ServoGains` fields or a gains
            dataclass; None: the defaults).
        kinematic_gains: "fixed" (start-pose world gains) or "current" (turning with the
            object).
        not_rerunnable: Why this configuration does not describe its run (set in a
            result's ``metadata["config"]`` when a controller instance cannot be rebuilt
            from it); :func:`run_scenario` refuses such a configuration with this reason.
        grasp: "rigid" (the report's loops) or "compliant" (6-D spring-dampers,
            :mod:`mobicoop.sim.compliance`).
        grasp_stiffness, grasp_damping: Compliant grasps' K [N/m, N m/rad] and D
            [N s/m, N m s/rad] per grasp-frame axis (x, y, z, rx, ry, rz): a number (all
            six) or six; None: :data:`mobicoop.model.grasp_model.DEFAULT_STIFFNESS` / ``DEFAULT_DAMPING``.
        grasp_friction, grasp_preload_N: Pad friction coefficient and grip force [N] of
            the grasp limits (slip metrics, rigid and compliant grasps alike).
    """

    controller: str = "dynamic"
    rate_hz: float = 1000.0
    inertia_error: float = 0.0
    speed: float = 1.0
    seed: int = 0
    orientation: str = "so3"
    trajectory: str | dict | None = None
    hold_s: float = 0.0
    settle_s: float | str | None = None
    max_step: float = 1e-3
    kinematic_model_error: bool = True
    duration_s: float | None = None
    arm: str | tuple = "puma560"
    n_arms: int | None = None
    torque_limits: str = "report"
    friction: bool = False
    delay_steps: int = 0
    ft_noise_N: float = 0.0
    ft_bias_N: float = 0.0
    ft_dropout: float = 0.0
    ft_filter_hz: float | None = None
    load_distribution: str = "equal"
    gains: dict | ServoGains | None = None
    kinematic_gains: str = "fixed"
    tolerances: dict | None = None
    not_rerunnable: str | None = None
    grasp: str = "rigid"
    grasp_stiffness: float | tuple | None = None
    grasp_damping: float | tuple | None = None
    grasp_friction: float = 0.8
    grasp_preload_N: float = 800.0

    def __post_init__(self):
        def choice(name, value, valid):
            if not isinstance(value, str) or value not in valid:
                raise ConfigurationError(f"unknown {name} {value!r}; valid choices: {list(valid)}")

        kinematic = issubclass(controller_type(self.controller), KinematicHybridController)
        choice("orientation", self.orientation, ORIENTATIONS)
        if self.orientation == "euler" and kinematic:
            raise ConfigurationError(
                "orientation 'euler' is an option of the dynamic controller "
                "(and pinv); the kinematic controller servos on SO(3)"
            )
        choice("torque-limit mode", self.torque_limits, TORQUE_LIMIT_MODES)
        choice("load distribution", self.load_distribution, DISTRIBUTIONS)
        choice("kinematic gain mode", self.kinematic_gains, GAIN_MODES)
        _number("control rate [Hz]", self.rate_hz, 0.0, lo_open=True)
        check_error_level(self.inertia_error)
        _number("speed", self.speed, 0.0, lo_open=True)
        _number("hold time [s]", self.hold_s, 0.0)
        _number("max_step [s]", self.max_step, 0.0, 0.1, lo_open=True)
        _number("duration [s]", self.duration_s, 0.0, lo_open=True, allow_none=True)
        settle = self.settle_s
        if settle is not None and settle != "converged":
            _number("settle_s [s] (a number or 'converged')", settle, 0.0)
            if not isinstance(settle, str) and settle > 60.0:
                raise ConfigurationError(f"settle_s {self.settle_s!r} s is above the cap of 60 s")
        s = self.seed
        if isinstance(s, bool) or not isinstance(s, int | np.integer) or not 0 <= s <= 2**63 - 1:
            raise ConfigurationError(f"seed must be an integer in [0, 2**63 - 1], got {_short(s)}")
        n = self.n_arms
        if n is not None and (isinstance(n, bool) or not isinstance(n, int | np.integer) or not 1 <= n <= 32):
            raise ConfigurationError(f"number of arms must be an integer in [1, 32], got {_short(n)}")
        from .model.arms import ARM_NAMES

        names = self.arm.split(",") if isinstance(self.arm, str) else self.arm
        if not isinstance(names, tuple | list) or not names or any(a not in ARM_NAMES for a in names):
            raise ConfigurationError(
                f"unknown arm {_short(self.arm)}; valid choices: {list(ARM_NAMES)} "
                "(or several, comma-separated, for mixed arms)"
            )
        if n is None:  # resolved here: 2, or the number of arms named
            object.__setattr__(self, "n_arms", len(names) if len(names) > 1 else 2)
        elif len(names) > 1 and n != len(names):
            raise ConfigurationError(f"n_arms = {n} disagrees with the {len(names)} arms {self.arm!r}")
        if not isinstance(self.friction, bool):
            raise ConfigurationError(f"friction must be true or false, got {self.friction!r}")
        if not isinstance(self.kinematic_model_error, bool):
            raise ConfigurationError("kinematic_model_error must be true or false")
        k = self.delay_steps
        if isinstance(k, bool) or not isinstance(k, int | np.integer) or k < 0:
            raise ConfigurationError(f"delay_steps must be an integer >= 0, got {_short(k)}")
        if k > 1000:
            raise ConfigurationError(f"delay_steps {_short(k)} is above the cap of 1000 control periods")
        _number("ft_noise_N [N]", self.ft_noise_N, 0.0)
        _number("ft_bias_N [N]", self.ft_bias_N, 0.0)
        _number("ft_dropout", self.ft_dropout, 0.0)
        if not self.ft_dropout < 1.0:
            raise ConfigurationError(f"ft_dropout must be in [0, 1), got {self.ft_dropout!r}")
        _number("ft_filter_hz [Hz]", self.ft_filter_hz, 0.0, lo_open=True, allow_none=True)
        check_filter_cutoff(self.ft_filter_hz, 1.0 / self.rate_hz)
        ActuatorSpec(self.torque_limits, self.friction, int(self.delay_steps))
        if self.trajectory is not None and not isinstance(self.trajectory, str | dict | Path):
            raise ConfigurationError(
                "trajectory must be a file path, a dict in the trajectory-"
                f"file format or None, got {type(self.trajectory).__name__}"
            )
        try:
            self.gains_for(self.controller)  # validates
        except (OverflowError, TypeError) as exc:  # an integer beyond float range, a bad type
            raise ConfigurationError(f"gains: every value must be a finite number ({exc})") from exc
        from .record.verdict import Tolerances

        Tolerances.from_any(self.tolerances)  # validates
        spec = self.grasp_spec  # validates the grasp fields
        for name in ("grasp_stiffness", "grasp_damping"):
            if isinstance(getattr(self, name), list):
                object.__setattr__(self, name, getattr(spec, name[6:]))

    @property
    def settle_used_s(self) -> float | str:
        """The settle this config runs with, in seconds or "converged" (``settle_s``, or
        the default :func:`default_settle_s` at ``rate_hz`` when it is None)."""
        return default_settle_s(self.rate_hz) if self.settle_s is None else self.settle_s

    @property
    def grasp_spec(self):
        """The :class:`mobicoop.model.grasp_model.GraspSpec` of this scenario."""
        from .model.grasp_model import GraspSpec

        return GraspSpec(
            self.grasp,
            self.grasp_stiffness,
            self.grasp_damping,
            self.grasp_friction,
            preload_N=self.grasp_preload_N,
        )

    def gains_for(self, controller: str) -> ServoGains:
        """The gains dataclass of ``controller`` from :attr:`gains`."""
        kinematic = issubclass(controller_type(controller), KinematicHybridController)
        cls = KinematicGains if kinematic else DynamicGains
        g = self.gains
        if g is None:
            return cls()
        if isinstance(g, ServoGains):
            return cls(**g.__dict__) if type(g) is not cls else g
        return cls.from_dict(g)

    @property
    def sensor_spec(self) -> FTSensorSpec:
        """The F/T sensors of this scenario (noise seeded by ``seed``)."""
        return FTSensorSpec.from_options(
            self.ft_noise_N, self.ft_bias_N, self.ft_dropout, self.ft_filter_hz, seed=int(self.seed)
        )

    @property
    def actuator_spec(self) -> ActuatorSpec:
        return ActuatorSpec(self.torque_limits, self.friction, int(self.delay_steps))

    def as_dict(self) -> dict:
        """The fields as plain values (gains as a dict)."""
        d = {f.name: getattr(self, f.name) for f in fields(self)}
        if isinstance(d["gains"], ServoGains):
            d["gains"] = d["gains"].as_dict()
        if isinstance(d["trajectory"], Path):
            d["trajectory"] = str(d["trajectory"])
        if isinstance(d["arm"], tuple):
            d["arm"] = list(d["arm"])
        if d["tolerances"] is not None and not isinstance(d["tolerances"], dict):
            d["tolerances"] = dict(d["tolerances"].__dict__)
        for k in ("grasp_stiffness", "grasp_damping"):
            if isinstance(d[k], tuple):
                d[k] = list(d[k])
        return d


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
    trajectory and the distribution (a :class:`~mobicoop.scenario.ScenarioConfig` or its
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
            :class:`~mobicoop.model.trajectory.TrajectorySpec` or an anchored
            :class:`~mobicoop.model.trajectory.Trajectory` (default: ``cfg.trajectory``).
        controller: A name of :data:`CONTROLLERS`, a class path (:func:`controller_type`)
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
    _check_limits(cfg, system, trajectory)
    if sensors is not None and not isinstance(sensors, FTSensorSpec):
        raise ConfigurationError(f"sensors must be an FTSensorSpec, got {type(sensors).__name__}")
    from ._compile_notice import announce_first_compile
    from .record.verdict import Tolerances

    announce_first_compile()  # the settings are valid: the run will start
    system, traj = _system_and_trajectory(cfg, system, trajectory)
    from .sim.feasibility import warn_if_infeasible

    warn_if_infeasible(cfg, system, traj)  # a warning, never a refusal
    described = ""  # why cfg does not describe the run ("" when it does)
    if trajectory is not None:
        described = (
            f"the trajectory was given as a {type(trajectory).__name__} object, which the "
            "configuration does not record (give a file path or a dict)"
        )
    elif system is not cached_system(cfg.arm, cfg.n_arms):
        described = (
            "the system was given as an object, which the configuration does not record "
            "(it names a standard system by arm and n_arms)"
        )
    if cfg.inertia_error > 0:
        model, pattern = perturbed_model(system, cfg.inertia_error, cfg.seed)
    else:
        model, pattern = system.model, {"level": 0.0, "seed": cfg.seed}
    ctrl = instance or build_controller(cfg, system, traj, model)
    from .sim.compliance import make_simulator

    sim = make_simulator(
        system,
        cfg.grasp_spec,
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
    if described:
        config["not_rerunnable"] = described
    error = info["model_error"]
    meta = {
        "controller": info["name"],
        "controller_class": info["class"],
        "config": config,
        # the error of the model the controller used, measured (not the keyword)
        "inertia_error": cfg.inertia_error if error is None else round(error, 12),
        "speed": cfg.speed,
        "seed": cfg.seed,
        "orientation": info.get("orientation", cfg.orientation),
        "error_pattern": pattern if instance is None else None,
        "gains": info["gains"],
        "load_distribution": info["load_distribution"],
        "internal_wrench_definition": info["internal_wrench_definition"],
        "trajectory": _trajectory_record(cfg.trajectory),
        "arm": system.spec.arm_label,
        "n_arms": system.n_arms,
        "versions": versions(),
        "git_commit": git_commit(),
        "tolerances": Tolerances.from_any(cfg.tolerances).__dict__,
        "settle_default": cfg.settle_s is None,
        "grasp": cfg.grasp_spec.as_dict(),
    }
    return sim.run(ctrl, duration, cfg.rate_hz, metadata=meta, settle_s=cfg.settle_used_s)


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
