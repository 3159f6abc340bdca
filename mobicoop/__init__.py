"""mobicoop: cooperative control of several arms on one mobile platform holding one object.

Implements and reproduces Research Report 603 (1995), "Co-operative control of multiple
arms mounted on a mobile platform": the closed-chain model (eqs. 1-6), the dynamic hybrid
controller (eqs. 12-28) and the kinematic hybrid controller (eqs. 29-36).

Quick start::

    import mobicoop
    system = mobicoop.load_system()            # two PUMA 560 on a 40 kg platform, 10 kg block
    result = mobicoop.run_scenario(controller="dynamic", inertia_error=0.3)
    print(result.metrics())
"""

from . import grasp
from .arms import ARM_NAMES, ArmSpec, get_arm, puma560
from .description import SystemSpec, default_spec, system_urdf
from .exceptions import (
    ConfigurationError,
    FrameNotFoundError,
    MissingExtraError,
    MobicoopError,
    ModelError,
    SimulationError,
    TrajectoryError,
    UnreachableError,
)
from .model_errors import perturbed_model
from .results import METRIC_KEYS, SimulationResult
from .scenario import CONTROLLERS, ScenarioConfig, make_trajectory, run_scenario
from .sensors import FTSensorSpec
from .simulator import Simulator, StabilityBounds
from .state import SystemState, compute_state
from .system import System, build_system, load_system, urdf_path
from .trajectory import Trajectory, load_trajectory, paper_scenario_path

__version__ = "0.1.0"

__all__ = [
    "grasp", "ARM_NAMES", "ArmSpec", "get_arm", "puma560", "SystemSpec", "default_spec", "system_urdf",
    "ConfigurationError", "FrameNotFoundError", "MissingExtraError", "MobicoopError",
    "ModelError", "SimulationError", "TrajectoryError", "UnreachableError", "perturbed_model",
    "METRIC_KEYS", "SimulationResult", "CONTROLLERS", "ScenarioConfig", "make_trajectory",
    "run_scenario", "FTSensorSpec", "Simulator", "StabilityBounds", "SystemState",
    "compute_state", "System", "build_system", "load_system", "urdf_path", "Trajectory",
    "load_trajectory", "paper_scenario_path", "__version__",
]
