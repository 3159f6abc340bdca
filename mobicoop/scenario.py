"""Run one scenario: a system, a trajectory, a controller, a rate, a model error.

:func:`run_scenario` is what ``mobicoop simulate``, ``paper`` and ``sweep`` call. The
run lasts the trajectory's duration at the given speed plus ``hold_s`` at rest.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import pinocchio as pin

from . import platform as plat
from .controllers.dynamic import ORIENTATIONS, DynamicHybridController
from .controllers.gains import DynamicGains, KinematicGains
from .controllers.kinematic import KinematicHybridController
from .controllers.pinv import PseudoInverseController
from .exceptions import ConfigurationError
from .model_errors import check_error_level, perturbed_model
from .results import SimulationResult
from .sensors import FTSensorSpec
from .simulator import Simulator
from .system import System, load_system
from .trajectory import Trajectory, TrajectorySpec, load_trajectory, paper_scenario_path

__all__ = ["CONTROLLERS", "ScenarioConfig", "run_scenario", "make_trajectory", "default_system"]

CONTROLLERS = ("dynamic", "kinematic", "pinv")


@lru_cache(maxsize=4)
def default_system() -> System:
    """The shipped two-PUMA system (cached)."""
    return load_system()


@lru_cache(maxsize=8)
def cached_system(arm: str = "puma560", n_arms: int = 2) -> System:
    """The standard layout for an arm model and L (cached; the shipped one for 2 PUMAs)."""
    if arm == "puma560" and n_arms == 2:
        return default_system()
    return load_system(arm, n_arms)


@dataclass(frozen=True)
class ScenarioConfig:
    """One run's settings (validated on construction).

    Attributes:
        controller: "dynamic", "kinematic" or "pinv" (the composite pseudo-inverse baseline).
        rate_hz: Control rate [Hz]. inertia_error: e in [0, 1). speed: time-stretch factor.
        seed: Seed of the inertia-error sign pattern (and sensor noise).
        orientation: "so3" or "euler" (dynamic controller).
        trajectory: Path of a trajectory file (None: the paper scenario).
        hold_s: Rest time after the trajectory ends [s].
        settle_s: Time the controller holds the start pose before t = 0, not logged [s]
            (starts the run in equilibrium; 0 gives a cold start).
        max_step: Largest physics step [s].
        kinematic_model_error: Give the kinematic controller's gravity model the error too.
        arm, n_arms: The system (standard layout of :func:`mobicoop.load_system`).
        duration_s: Simulated time [s] (None: the trajectory's duration plus ``hold_s``).
    """

    controller: str = "dynamic"
    rate_hz: float = 1000.0
    inertia_error: float = 0.0
    speed: float = 1.0
    seed: int = 0
    orientation: str = "so3"
    trajectory: str | None = None
    hold_s: float = 0.0
    settle_s: float = 0.2
    max_step: float = 1e-3
    kinematic_model_error: bool = True
    duration_s: float | None = None
    arm: str = "puma560"
    n_arms: int = 2

    def __post_init__(self):
        if self.controller not in CONTROLLERS:
            raise ConfigurationError(
                f"unknown controller {self.controller!r}; valid choices: {list(CONTROLLERS)}")
        if self.orientation not in ORIENTATIONS:
            raise ConfigurationError(
                f"unknown orientation {self.orientation!r}; valid choices: {list(ORIENTATIONS)}")
        r = self.rate_hz
        if isinstance(r, bool) or not isinstance(r, int | float) or not np.isfinite(r) or r <= 0:
            raise ConfigurationError(f"control rate must be a positive number of Hz, got {r!r}")
        check_error_level(self.inertia_error)
        s = self.speed
        if isinstance(s, bool) or not isinstance(s, int | float) or not np.isfinite(s) or s <= 0:
            raise ConfigurationError(f"speed must be a positive number, got {s!r}")


def make_trajectory(system: System, spec: TrajectorySpec | str | Path | None = None,
                    speed: float = 1.0, check: bool = True) -> Trajectory:
    """Anchor a trajectory at the system's initial poses (and check it is reachable)."""
    if spec is None:
        spec = paper_scenario_path()
    if not isinstance(spec, TrajectorySpec):
        spec = load_trajectory(spec, 6 * (system.n_arms - 1))
    data = system.model.createData()
    pin.forwardKinematics(system.model, data, system.q0)
    traj = Trajectory(spec, data.oMi[system.object_joint_id].copy(),
                      plat.pose_from_q(system.q0[system.q_platform]), speed)
    if check:
        from .reachability import check_reachable

        check_reachable(system, traj)
    return traj


@lru_cache(maxsize=16)
def _default_trajectory(path: str | None, speed: float, arm: str, n_arms: int) -> Trajectory:
    """Anchored (and reachability-checked) trajectory on a standard system, cached."""
    return make_trajectory(cached_system(arm, n_arms), path, speed)


def _controller(system, cfg: ScenarioConfig, traj, model):
    if cfg.controller == "dynamic":
        return DynamicHybridController(system, traj, DynamicGains(), model, cfg.orientation)
    if cfg.controller == "pinv":
        return PseudoInverseController(system, traj, DynamicGains(), model, cfg.orientation)
    kin_model = model if cfg.kinematic_model_error else system.model
    return KinematicHybridController(system, traj, KinematicGains(), kin_model)


def run_scenario(cfg: ScenarioConfig | None = None, *, system: System | None = None,
                 trajectory: Trajectory | None = None, sensors: FTSensorSpec | None = None,
                 **kwargs) -> SimulationResult:
    """Simulate one scenario and return its result (metrics via ``result.metrics()``).

    Args:
        cfg: Settings; or give them as keyword arguments (``controller="kinematic"``...).
        system: The plant (default: the shipped two-PUMA system).
        trajectory: An anchored trajectory (default: from ``cfg.trajectory``).
    """
    cfg = cfg or ScenarioConfig(**kwargs)
    if trajectory is None:
        trajectory = (_default_trajectory(cfg.trajectory, float(cfg.speed), cfg.arm, cfg.n_arms)
                      if system is None else make_trajectory(system, cfg.trajectory, cfg.speed))
    system = system or cached_system(cfg.arm, cfg.n_arms)
    traj = trajectory
    if cfg.inertia_error > 0:
        model, pattern = perturbed_model(system, cfg.inertia_error, cfg.seed)
    else:
        model, pattern = system.model, {"level": 0.0, "seed": cfg.seed}
    ctrl = _controller(system, cfg, traj, model)
    sim = Simulator(system, max_step=cfg.max_step, sensors=sensors)
    duration = cfg.duration_s if cfg.duration_s is not None else traj.duration + cfg.hold_s
    meta = {"controller": cfg.controller, "inertia_error": cfg.inertia_error, "speed": cfg.speed,
            "seed": cfg.seed, "orientation": cfg.orientation, "error_pattern": pattern,
            "gains": ctrl.gains.__dict__, "arm": system.spec.arm.name, "n_arms": system.n_arms}
    return sim.run(ctrl, duration, cfg.rate_hz, metadata=meta, settle_s=cfg.settle_s)
