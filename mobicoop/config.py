"""One run's settings, validated on construction (:class:`ScenarioConfig`), and the names
they choose from: the controllers (:data:`CONTROLLERS`) and the default settle.
:func:`mobicoop.scenario.run_scenario` runs them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from .controllers.base import controller_class
from .controllers.dynamic import ORIENTATIONS, DynamicHybridController
from .controllers.gains import DynamicGains, KinematicGains, ServoGains
from .controllers.impedance import ImpedanceController
from .controllers.kinematic import GAIN_MODES, KinematicHybridController
from .controllers.pinv import PseudoInverseController
from .exceptions import ConfigurationError
from .kernels.distribution import DISTRIBUTIONS
from .model.actuators import TORQUE_LIMIT_MODES, ActuatorSpec
from .model.model_errors import check_error_level
from .sim.sensors import FTSensorSpec, check_filter_cutoff

__all__ = [
    "CONTROLLERS",
    "ScenarioConfig",
    "controller_type",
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
            :data:`mobicoop.sim.loop.SETTLE_CONVERGED`, at most 2 s), or None: the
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
            from it); :func:`~mobicoop.scenario.run_scenario` refuses such a configuration with this reason.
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
        _check_choices(self)
        _check_times(self)
        _check_system(self)
        _check_plant(self)
        _check_task(self)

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


def _choice(name, value, valid) -> None:
    if not isinstance(value, str) or value not in valid:
        raise ConfigurationError(f"unknown {name} {value!r}; valid choices: {list(valid)}")


def _check_choices(cfg: ScenarioConfig) -> None:
    """The named options: controller, orientation, torque limits, distribution, gain mode."""
    kinematic = issubclass(controller_type(cfg.controller), KinematicHybridController)
    _choice("orientation", cfg.orientation, ORIENTATIONS)
    if cfg.orientation == "euler" and kinematic:
        raise ConfigurationError(
            "orientation 'euler' is an option of the dynamic controller "
            "(and pinv); the kinematic controller servos on SO(3)"
        )
    _choice("torque-limit mode", cfg.torque_limits, TORQUE_LIMIT_MODES)
    if not isinstance(cfg.load_distribution, str):
        raise ConfigurationError(
            f"load_distribution {cfg.load_distribution!r}: a configuration names one of "
            f"{list(DISTRIBUTIONS)}; a LoadDistribution of your own goes to the controller "
            "(run_scenario(controller=DynamicHybridController(system, traj, load_distribution=...)))"
        )
    _choice("load distribution", cfg.load_distribution, DISTRIBUTIONS)
    _choice("kinematic gain mode", cfg.kinematic_gains, GAIN_MODES)


def _check_times(cfg: ScenarioConfig) -> None:
    """Rates, speeds and times [Hz, s]."""
    _number("control rate [Hz]", cfg.rate_hz, 0.0, lo_open=True)
    check_error_level(cfg.inertia_error)
    _number("speed", cfg.speed, 0.0, lo_open=True)
    _number("hold time [s]", cfg.hold_s, 0.0)
    _number("max_step [s]", cfg.max_step, 0.0, 0.1, lo_open=True)
    _number("duration [s]", cfg.duration_s, 0.0, lo_open=True, allow_none=True)
    settle = cfg.settle_s
    if settle is not None and settle != "converged":
        _number("settle_s [s] (a number or 'converged')", settle, 0.0)
        if not isinstance(settle, str) and settle > 60.0:
            raise ConfigurationError(f"settle_s {cfg.settle_s!r} s is above the cap of 60 s")


def _check_system(cfg: ScenarioConfig) -> None:
    """Seed, arms and their number (resolves ``n_arms``)."""
    s = cfg.seed
    if isinstance(s, bool) or not isinstance(s, int | np.integer) or not 0 <= s <= 2**63 - 1:
        raise ConfigurationError(f"seed must be an integer in [0, 2**63 - 1], got {_short(s)}")
    n = cfg.n_arms
    if n is not None and (isinstance(n, bool) or not isinstance(n, int | np.integer) or not 1 <= n <= 32):
        raise ConfigurationError(f"number of arms must be an integer in [1, 32], got {_short(n)}")
    from .model.arms import ARM_NAMES

    names = cfg.arm.split(",") if isinstance(cfg.arm, str) else cfg.arm
    if not isinstance(names, tuple | list) or not names or any(a not in ARM_NAMES for a in names):
        raise ConfigurationError(
            f"unknown arm {_short(cfg.arm)}; valid choices: {list(ARM_NAMES)} "
            "(or several, comma-separated, for mixed arms)"
        )
    if n is None:  # resolved here: 2, or the number of arms named
        object.__setattr__(cfg, "n_arms", len(names) if len(names) > 1 else 2)
    elif len(names) > 1 and n != len(names):
        raise ConfigurationError(f"n_arms = {n} disagrees with the {len(names)} arms {cfg.arm!r}")


def _check_plant(cfg: ScenarioConfig) -> None:
    """Friction, delay, F/T sensor and actuator settings."""
    if not isinstance(cfg.friction, bool):
        raise ConfigurationError(f"friction must be true or false, got {cfg.friction!r}")
    if not isinstance(cfg.kinematic_model_error, bool):
        raise ConfigurationError("kinematic_model_error must be true or false")
    k = cfg.delay_steps
    if isinstance(k, bool) or not isinstance(k, int | np.integer) or k < 0:
        raise ConfigurationError(f"delay_steps must be an integer >= 0, got {_short(k)}")
    if k > 1000:
        raise ConfigurationError(f"delay_steps {_short(k)} is above the cap of 1000 control periods")
    _number("ft_noise_N [N]", cfg.ft_noise_N, 0.0)
    _number("ft_bias_N [N]", cfg.ft_bias_N, 0.0)
    _number("ft_dropout", cfg.ft_dropout, 0.0)
    if not cfg.ft_dropout < 1.0:
        raise ConfigurationError(f"ft_dropout must be in [0, 1), got {cfg.ft_dropout!r}")
    _number("ft_filter_hz [Hz]", cfg.ft_filter_hz, 0.0, lo_open=True, allow_none=True)
    check_filter_cutoff(cfg.ft_filter_hz, 1.0 / cfg.rate_hz)
    ActuatorSpec(cfg.torque_limits, cfg.friction, int(cfg.delay_steps))


def _check_task(cfg: ScenarioConfig) -> None:
    """Trajectory, gains, tolerances and grasp settings."""
    if cfg.trajectory is not None and not isinstance(cfg.trajectory, str | dict | Path):
        raise ConfigurationError(
            "trajectory must be a file path, a dict in the trajectory-"
            f"file format or None, got {type(cfg.trajectory).__name__}"
        )
    try:
        cfg.gains_for(cfg.controller)  # validates
    except (OverflowError, TypeError) as exc:  # an integer beyond float range, a bad type
        raise ConfigurationError(f"gains: every value must be a finite number ({exc})") from exc
    from .record.verdict import Tolerances

    Tolerances.from_any(cfg.tolerances)  # validates
    spec = cfg.grasp_spec  # validates the grasp fields
    for name in ("grasp_stiffness", "grasp_damping"):
        if isinstance(getattr(cfg, name), list):
            object.__setattr__(cfg, name, getattr(spec, name[6:]))
