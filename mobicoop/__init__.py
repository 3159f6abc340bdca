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

from . import _moved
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

_moved.install()  # mobicoop.simulator and the other former flat names still import

# modules reachable as attributes of the package (``mobicoop.distribution``...), loaded lazily
_MODULES = {
    "grasp": "kernels.grasp",
    "distribution": "kernels.distribution",
    "verdict": "record.verdict",
    "visualization": "show.visualization",
}

# public name -> module that defines it (loaded lazily, PEP 562)
_LAZY = {
    "ARM_NAMES": "model.arms",
    "ArmSpec": "model.arms",
    "get_arm": "model.arms",
    "puma560": "model.arms",
    "SystemSpec": "model.description",
    "default_spec": "model.description",
    "system_urdf": "model.urdf_writer",
    "perturbed_model": "model.model_errors",
    "preflight": "scenario",
    "METRIC_KEYS": "record.results",
    "SimulationResult": "record.results",
    "CONTROLLERS": "scenario",
    "ScenarioConfig": "scenario",
    "make_trajectory": "scenario",
    "run_scenario": "scenario",
    "FTSensorSpec": "sim.sensors",
    "ActuatorSpec": "model.actuators",
    "Simulator": "sim.simulator",
    "StabilityBounds": "sim.runlog",
    "Tolerances": "record.verdict",
    "SystemState": "model.state",
    "compute_state": "model.state",
    "System": "model.system",
    "build_system": "model.system",
    "load_system": "model.system",
    "urdf_path": "model.system",
    "Trajectory": "model.trajectory",
    "load_trajectory": "model.trajectory",
    "paper_scenario_path": "model.trajectory",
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
    *_MODULES,
    *_LAZY,
]


def __getattr__(name: str):
    if name in _MODULES:
        value = importlib.import_module(f".{_MODULES[name]}", __name__)
    elif name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    else:
        raise AttributeError(f"module 'mobicoop' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
