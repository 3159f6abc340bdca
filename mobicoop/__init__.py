"""mobicoop: cooperative control of several arms on one mobile platform holding one object.

Implements and reproduces Research Report 603 (1995), "Co-operative control of multiple
arms mounted on a mobile platform": the closed-chain model (eqs. 1-6), the dynamic hybrid
controller (eqs. 12-28) and the kinematic hybrid controller (eqs. 29-36).

Quick start::

    import mobicoop
    system = mobicoop.load_system()            # two PUMA 560 on a 40 kg platform, 10 kg block
    result = mobicoop.run_scenario(controller="dynamic", inertia_error=0.3)
    print(result.metrics())

``import mobicoop`` is light: the names below load their modules (Pinocchio, the
compiled formulas) on first use.
"""

from __future__ import annotations

import importlib

from .exceptions import (
    ConfigurationError,
    FrameNotFoundError,
    MissingExtraError,
    MobicoopError,
    MobicoopWarning,
    ModelError,
    SimulationError,
    TrajectoryError,
    UnreachableError,
)

__version__ = "0.2.0.dev0"

# public name -> module that defines it (loaded lazily, PEP 562)
_LAZY = {
    "grasp": None,
    "distribution": None,
    "ARM_NAMES": "arms",
    "ArmSpec": "arms",
    "get_arm": "arms",
    "puma560": "arms",
    "SystemSpec": "description",
    "default_spec": "description",
    "system_urdf": "description",
    "perturbed_model": "model_errors",
    "preflight": "scenario",
    "METRIC_KEYS": "results",
    "SimulationResult": "results",
    "CONTROLLERS": "scenario",
    "ScenarioConfig": "scenario",
    "make_trajectory": "scenario",
    "run_scenario": "scenario",
    "FTSensorSpec": "sensors",
    "ActuatorSpec": "actuators",
    "Simulator": "simulator",
    "StabilityBounds": "runlog",
    "Tolerances": "verdict",
    "SystemState": "state",
    "compute_state": "state",
    "System": "system",
    "build_system": "system",
    "load_system": "system",
    "urdf_path": "system",
    "Trajectory": "trajectory",
    "load_trajectory": "trajectory",
    "paper_scenario_path": "trajectory",
}

__all__ = [
    "ConfigurationError",
    "FrameNotFoundError",
    "MissingExtraError",
    "MobicoopError",
    "MobicoopWarning",
    "ModelError",
    "SimulationError",
    "TrajectoryError",
    "UnreachableError",
    "__version__",
    *_LAZY,
]


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module 'mobicoop' has no attribute {name!r}")
    mod = _LAZY[name]
    if mod is None:
        value = importlib.import_module(f".{name}", __name__)
    else:
        value = getattr(importlib.import_module(f".{mod}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
