"""Controllers: the report's dynamic (eqs. 12-28) and kinematic (eqs. 29-36) hybrid
controllers, and the composite pseudo-inverse baseline."""

from .base import Command, Controller, Desired, Measurement
from .dynamic import DynamicHybridController
from .gains import DynamicGains, KinematicGains
from .kinematic import KinematicHybridController
from .pinv import PseudoInverseController

__all__ = ["Command", "Controller", "Desired", "Measurement", "DynamicHybridController",
           "DynamicGains", "KinematicGains", "KinematicHybridController", "PseudoInverseController"]
