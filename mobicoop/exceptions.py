"""Exceptions of mobicoop: one root, narrow subclasses.

Every error raised on bad user input derives from :class:`MobicoopError`, names the
bad value and, where there is a finite set, the valid choices.
"""


class MobicoopError(Exception):
    """Root of every error mobicoop raises on purpose."""


class ModelError(MobicoopError):
    """The robot or system description is invalid (unknown arm, L < 1, bad inertia...)."""


class FrameNotFoundError(ModelError):
    """A frame name asked for does not exist in the model."""


class UnreachableError(ModelError):
    """A grasp or trajectory pose cannot be reached by an arm (IK failed, limits, singular)."""


class ConfigurationError(MobicoopError):
    """A simulation, controller or sweep parameter is out of its valid range."""


class TrajectoryError(MobicoopError):
    """A trajectory specification or file is malformed or not reachable."""


class ResultFileError(MobicoopError):
    """A saved result (``.npz`` log) cannot be read: missing, not a regular file, damaged
    or edited; the message names the file and what is wrong."""


class EnvironmentProblem(MobicoopError):
    """The environment stops mobicoop (an environment variable, a missing or unusable
    system facility); the message names the variable or facility and the fix."""


class SimulationError(MobicoopError):
    """The simulation could not proceed (for example a controller returned non-finite torque)."""


class MissingExtraError(MobicoopError, ImportError):
    """An optional dependency is needed; the message names the extra to install."""

    def __init__(self, package: str, extra: str):
        super().__init__(
            f"this feature needs the optional package '{package}': "
            f"install it with  pip install 'mobicoop[{extra}]'"
        )
        self.package = package
        self.extra = extra


class MobicoopWarning(UserWarning):
    """A condition a user should know of that does not stop the work (for example a
    desired motion that needs more torque or speed than the limits allow)."""
