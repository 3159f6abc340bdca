"""Run one scenario: a system, a trajectory, a controller, a rate, a model error, a plant.

:func:`run_scenario` is what users, ``mobicoop simulate``, ``paper`` and ``sweep`` call.
The run lasts the trajectory's duration at the given speed plus ``hold_s`` at rest
(or ``duration_s``).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, fields
from functools import lru_cache
from pathlib import Path
from typing import cast

import numpy as np
import pinocchio as pin

from . import platform as plat
from .actuators import TORQUE_LIMIT_MODES, ActuatorSpec, effort_limits
from .controllers.base import Controller
from .controllers.dynamic import ORIENTATIONS, DynamicHybridController
from .controllers.gains import DynamicGains, KinematicGains, ServoGains
from .controllers.kinematic import GAIN_MODES, KinematicHybridController
from .controllers.pinv import PseudoInverseController
from .distribution import DISTRIBUTIONS
from .exceptions import ConfigurationError
from .model_errors import check_error_level, perturbed_model
from .results import SimulationResult
from .sensors import FTSensorSpec, check_filter_cutoff
from .simulator import Simulator
from .system import System, load_system
from .trajectory import Trajectory, TrajectorySpec, load_trajectory, paper_scenario_path, parse_trajectory

__all__ = [
    "CONTROLLERS",
    "ScenarioConfig",
    "run_scenario",
    "make_trajectory",
    "default_system",
    "cached_system",
    "system_from_description",
    "build_controller",
]

CONTROLLERS = ("dynamic", "kinematic", "pinv")


@lru_cache(maxsize=4)
def default_system() -> System:
    """The shipped two-PUMA system (cached)."""
    return load_system()


@lru_cache(maxsize=8)
def cached_system(arm="puma560", n_arms: int | None = 2) -> System:
    """The standard layout for an arm model (a name, "name1,name2" or a tuple of names for
    mixed arms) and L (None: 2, or the number of arms named); cached, the shipped one for
    two PUMAs."""
    if arm == "puma560" and n_arms in (None, 2):
        return default_system()
    return load_system(arm, n_arms)


def system_from_description(desc: dict) -> System:
    """The system of a result's ``metadata["system"]`` (default: the shipped one).

    The description is checked like a :class:`ScenarioConfig`'s ``arm`` and ``n_arms``
    (known arm names, 1 <= L <= 32) before anything is built: :class:`ConfigurationError`
    otherwise (an edited file asking for 1000 arms is refused, not built)."""
    if not isinstance(desc, dict):
        raise ConfigurationError(f"a system description must be a dict, got {type(desc).__name__}")
    arm = desc.get("arm", "puma560")
    if isinstance(arm, list):
        arm = tuple(arm)
    n = desc.get("n_arms")
    ScenarioConfig(arm=arm, n_arms=n)  # validates both (raises ConfigurationError)
    return cached_system(arm, None if n is None else int(n))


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
        controller: "dynamic", "kinematic" or "pinv" (the composite stacked baseline).
        rate_hz: Control rate [Hz]. inertia_error: e in [0, 1). speed: time-stretch factor.
        seed: Seed of the inertia-error sign pattern (and of the sensor noise), >= 0.
        orientation: "so3" or "euler" (dynamic controller only).
        trajectory: Path of a trajectory file, or a dict in the file's format (None: the
            paper scenario).
        hold_s: Rest time after the trajectory ends [s].
        settle_s: Time the controller holds the start pose before t = 0, not logged [s]
            (0: a cold start), or "converged" (until the internal-wrench error is below
            :data:`mobicoop.simulator.SETTLE_CONVERGED`, at most 2 s).
        max_step: Largest physics step [s].
        kinematic_model_error: Give the kinematic controller's gravity model the error too.
        arm, n_arms: The system (standard layout of :func:`mobicoop.load_system`): an arm
            name of :data:`mobicoop.arms.ARM_NAMES`, "name1,name2" or a tuple for mixed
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
    """

    controller: str = "dynamic"
    rate_hz: float = 1000.0
    inertia_error: float = 0.0
    speed: float = 1.0
    seed: int = 0
    orientation: str = "so3"
    trajectory: str | dict | None = None
    hold_s: float = 0.0
    settle_s: float | str = 0.2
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

    def __post_init__(self):
        def choice(name, value, valid):
            if not isinstance(value, str) or value not in valid:
                raise ConfigurationError(f"unknown {name} {value!r}; valid choices: {list(valid)}")

        choice("controller", self.controller, CONTROLLERS)
        choice("orientation", self.orientation, ORIENTATIONS)
        if self.orientation == "euler" and self.controller == "kinematic":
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
        if self.settle_s != "converged":
            _number("settle_s [s] (a number or 'converged')", self.settle_s, 0.0)
            if self.settle_s > 60.0:
                raise ConfigurationError(f"settle_s {self.settle_s!r} s is above the cap of 60 s")
        s = self.seed
        if isinstance(s, bool) or not isinstance(s, int | np.integer) or not 0 <= s <= 2**63 - 1:
            raise ConfigurationError(f"seed must be an integer in [0, 2**63 - 1], got {_short(s)}")
        n = self.n_arms
        if n is not None and (isinstance(n, bool) or not isinstance(n, int | np.integer) or not 1 <= n <= 32):
            raise ConfigurationError(f"number of arms must be an integer in [1, 32], got {_short(n)}")
        from .arms import ARM_NAMES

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

    def gains_for(self, controller: str) -> ServoGains:
        """The gains dataclass of ``controller`` from :attr:`gains`."""
        cls = KinematicGains if controller == "kinematic" else DynamicGains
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
        from .reachability import check_reachable

        check_reachable(system, traj, duration_s=duration_s)
    return traj


def _content_stamp(path: str | None) -> str:
    """sha256 of a trajectory file's bytes (None: the paper scenario's)."""
    import hashlib

    from ._reading import read_regular
    from .exceptions import TrajectoryError
    from .trajectory import MAX_FILE_BYTES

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


def build_controller(cfg: ScenarioConfig, system: System, traj: Trajectory, model: pin.Model) -> Controller:
    """The controller of ``cfg`` on ``system`` with the controller's ``model``."""
    # the controller knows its actuators' limits (anti-windup) where the plant saturates
    limits = effort_limits(system) if cfg.torque_limits == "saturate" else None
    gains = cfg.gains_for(cfg.controller)
    if cfg.controller in ("dynamic", "pinv"):
        cls = DynamicHybridController if cfg.controller == "dynamic" else PseudoInverseController
        # gains_for gives DynamicGains for every controller but "kinematic"
        return cls(
            system, traj, cast(DynamicGains, gains), model, cfg.orientation, cfg.load_distribution, limits
        )
    kin_model = model if cfg.kinematic_model_error else system.model
    return KinematicHybridController(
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
    """The CLI's limits, for the API too, before any work: :func:`mobicoop.sweep.check_plan`
    (physics steps, trajectory span, control instants, delay...) on the config, with the
    span of a trajectory given apart; a given system of at most ``MAX_ARMS`` arms."""
    from ._env import check_numba
    from .sweep import MAX_ARMS, check_plan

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
            :class:`~mobicoop.trajectory.TrajectorySpec` or an anchored
            :class:`~mobicoop.trajectory.Trajectory` (default: ``cfg.trajectory``).
        controller: A name of :data:`CONTROLLERS` or a controller instance (anything with
            ``reset`` and ``compute``; it then owns its model and gains).
        gains: The controller's gains (dict or dataclass).
        sensors: F/T sensors (default: from the config's ``ft_*`` fields).
    """
    if controller is not None and not isinstance(controller, str):
        if not isinstance(controller, Controller):
            raise ConfigurationError(
                "controller must be a name of "
                f"{list(CONTROLLERS)} or an object with reset() and "
                f"compute(), got {type(controller).__name__}"
            )
        instance, name = controller, getattr(controller, "name", type(controller).__name__)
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
            raise ConfigurationError(
                f"unknown scenario fields {bad}; valid: {[f.name for f in fields(ScenarioConfig)]}"
            )
        cfg = ScenarioConfig(**given)
    else:
        if not isinstance(cfg, ScenarioConfig):
            raise ConfigurationError(f"cfg must be a ScenarioConfig, got {type(cfg).__name__}")
        bad = sorted(set(given) - {f.name for f in fields(ScenarioConfig)})
        if bad:
            raise ConfigurationError(
                f"unknown scenario fields {bad}; valid: {[f.name for f in fields(ScenarioConfig)]}"
            )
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

    announce_first_compile()  # the settings are valid: the run will start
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
    if cfg.inertia_error > 0:
        model, pattern = perturbed_model(system, cfg.inertia_error, cfg.seed)
    else:
        model, pattern = system.model, {"level": 0.0, "seed": cfg.seed}
    ctrl = instance or build_controller(cfg, system, traj, model)
    sim = Simulator(
        system, max_step=cfg.max_step, sensors=sensors or cfg.sensor_spec, actuators=cfg.actuator_spec
    )
    duration = cfg.duration_s if cfg.duration_s is not None else traj.duration + cfg.hold_s
    ctrl_gains = getattr(ctrl, "gains", None)
    meta = {
        "controller": getattr(ctrl, "name", name or cfg.controller),
        "config": cfg.as_dict(),
        "inertia_error": cfg.inertia_error,
        "speed": cfg.speed,
        "seed": cfg.seed,
        "orientation": getattr(ctrl, "orientation", cfg.orientation),
        "error_pattern": pattern,
        "gains": ctrl_gains.as_dict() if isinstance(ctrl_gains, ServoGains) else None,
        "load_distribution": getattr(ctrl, "load_distribution_name", cfg.load_distribution),
        "internal_wrench_definition": getattr(ctrl, "load_distribution_name", "equal"),
        "trajectory": _trajectory_record(cfg.trajectory),
        "arm": system.spec.arm_label,
        "n_arms": system.n_arms,
    }
    return sim.run(ctrl, duration, cfg.rate_hz, metadata=meta, settle_s=cfg.settle_s)
