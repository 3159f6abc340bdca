"""Controllers: the report's dynamic (eqs. 12-28) and kinematic (eqs. 29-36) hybrid
controllers, and the composite (stacked) baseline; a load distribution as one object."""

from .base import Command, Controller, Desired, Measurement
from .distribution import LoadDistribution
from .dynamic import DynamicHybridController
from .gains import DynamicGains, KinematicGains, ServoGains
from .hybrid import HybridController
from .kinematic import KinematicHybridController
from .pinv import PseudoInverseController

__all__ = [
    "Command",
    "Controller",
    "Desired",
    "Measurement",
    "LoadDistribution",
    "DynamicHybridController",
    "DynamicGains",
    "KinematicGains",
    "ServoGains",
    "HybridController",
    "KinematicHybridController",
    "PseudoInverseController",
]
