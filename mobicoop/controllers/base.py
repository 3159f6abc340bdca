"""The controller interface of the simulator, and what the report's controllers share.

At each control instant the simulator hands a :class:`Measurement` to
:meth:`Controller.compute`, which returns a :class:`Command`: the platform and joint
torques (held until the next instant, zero-order hold) and, optionally, the desired
values it servoed to (logged and used for the metrics and stability checks).

A controller sees only what a robot has: joint encoders (platform and arm coordinates
and rates) and the F/T readings. The object pose and twist it uses come from the arms'
forward kinematics through the rigid grasps (:func:`mobicoop.model.state.compute_state`), never
from the simulator's object coordinates.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, NamedTuple, Protocol, runtime_checkable

import numpy as np
import pinocchio as pin

from ..exceptions import ConfigurationError, SimulationError

if TYPE_CHECKING:
    from ..model.system import System

__all__ = [
    "Measurement",
    "Desired",
    "Command",
    "REPORT_KEY",
    "MAX_REPORT_KEYS",
    "MAX_REPORT_SERIES",
    "check_report",
    "Controller",
    "INFO_KEYS",
    "check_measurement",
    "controller_info",
    "recorded_info",
    "class_path",
    "controller_class",
    "overridden_steps",
]

#: The keys every :meth:`Controller.info` returns (what the plant, the log and the
#: metadata read): ``class`` the class path (module.qualname), ``name``, ``gains`` (a
#: dict, or None), ``model_error`` (the largest relative inertia difference of the
#: controller's model from the plant's nominal one, measured; None when the controller
#: holds no model), ``load_distribution`` (a name of
#: :data:`mobicoop.kernels.distribution.DISTRIBUTIONS`, a
#: :class:`~mobicoop.controllers.distribution.LoadDistribution`, or None),
#: ``internal_wrench_definition`` (the distribution, a name or a ``LoadDistribution``,
#: whose internal wrench its force servo regulates and the metrics judge),
#: ``allocation`` (the torque-aware distribution's flags, or None).
INFO_KEYS = (
    "class",
    "name",
    "gains",
    "model_error",
    "load_distribution",
    "internal_wrench_definition",
    "allocation",
)


@dataclass(frozen=True)
class Measurement:
    """What a controller sees at one control instant.

    Attributes:
        t: Time [s].
        q, v: Configuration and velocity in Pinocchio coordinates (nq,), (nv,). The
            platform and arm entries are the encoders; the object's free-flyer entries are
            NOT a measurement (a robot has no such sensor): the report's controllers never
            read them.
        f_h: (L, 6) F/T readings converted to the wrench each arm applies on the object at
            its grasp point, world axes [N, N m] (noise, bias, dropout, filter included).
        f_sensor: (L, 6) the raw readings: the same wrenches in each sensor's own frame at
            its origin [N, N m].
        system: The system measured (for the derived properties below).

    Derived on first access (Pinocchio forward kinematics of the robot coordinates):
    :attr:`object_pose` and :attr:`object_velocity`.
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    f_h: np.ndarray
    f_sensor: np.ndarray
    system: System | None = field(default=None, repr=False, compare=False)
    #: True when the simulator made it (shapes and finiteness of q, v, f_h guaranteed
    #: for ``system``): controllers skip :func:`check_measurement`.
    checked: bool = field(default=False, repr=False, compare=False)

    @cached_property
    def _grasp1(self):
        sysm = self.system
        if sysm is None:
            raise ConfigurationError("this measurement has no system: its object pose cannot be derived")
        m = sysm.model
        d = m.createData()
        pin.forwardKinematics(m, d, self.q, self.v)
        fid = sysm.arm_grasp_ids[0]
        oMg = pin.updateFramePlacement(m, d, fid)
        v_g = pin.getFrameVelocity(m, d, fid, pin.LOCAL_WORLD_ALIGNED).vector
        return oMg, v_g, m.frames[sysm.object_grasp_ids[0]].placement

    @cached_property
    def object_pose(self) -> pin.SE3:
        """Object COM frame {E} in the world, from the arms' forward kinematics through
        grasp 1 (what a robot can compute; the object's coordinates are not read)."""
        oMg, _, bMe = self._grasp1
        return oMg * bMe.inverse()

    @cached_property
    def object_velocity(self) -> np.ndarray:
        """[r_dot_b; omega_b] (6,) at the object COM, world axes [m/s, rad/s], through
        grasp 1's frame velocity (robot encoders only)."""
        from ..kernels.grasp import object_twist_from_grasp

        oMg, v_g, _ = self._grasp1
        s0 = oMg.translation - self.object_pose.translation
        return object_twist_from_grasp(v_g, s0)


class Desired(NamedTuple):
    """Desired values at one instant (world frame).

    Attributes:
        object_position: (3,) [m]. object_rotation: (3, 3).
        platform_pose: (x, y, phi) [m, m, rad]. internal_wrench: (6(L-1),) [N, N m], in
        the internal-wrench definition of the controller's load distribution.
    """

    object_position: np.ndarray
    object_rotation: np.ndarray
    platform_pose: np.ndarray
    internal_wrench: np.ndarray


class Command(NamedTuple):
    """A controller's output: ``tau`` (nv_robot,) platform forces along its own x, y [N],
    yaw torque [N m] and joint torques [N m] in Pinocchio v order of the robot; ``desired``
    optional; ``measured_internal_wrench`` the f_int its force servo used; ``report``
    optional flags of this command, {name: number} (:data:`REPORT_KEY`-shaped names, at
    most :data:`MAX_REPORT_KEYS`): the simulator logs each as the series
    ``report_<name>`` (NaN at instants without it). The built-in controllers on the
    torque-aware ``"qp"`` distribution report ``allocation_feasible`` (1 when the QP met
    every limit), ``allocation_fallback`` (1 when the split fell back: infeasible or failed
    QP) and ``allocation_violation_Nm`` (the largest limit violation left [N m], 0 when
    feasible); otherwise they report nothing (None)."""

    tau: np.ndarray
    desired: Desired | None = None
    measured_internal_wrench: np.ndarray | None = None
    report: Mapping[str, float] | None = None


#: The form of a report name (:class:`Command`): an identifier of at most 40 characters (no leading _).
REPORT_KEY = r"[A-Za-z][A-Za-z0-9_]{0,39}"
_REPORT_NAME = re.compile(REPORT_KEY)
#: At most this many names in one command's report.
MAX_REPORT_KEYS = 16
#: At most this many distinct report names in one run (each is a logged series).
MAX_REPORT_SERIES = 64


@runtime_checkable
class Controller(Protocol):
    """Anything with ``reset``, ``compute`` and ``info`` drives the simulator.

    Subclass it (``class Mine(Controller): ...``) to inherit the default :meth:`info`, or
    write your own ``info`` returning the keys of :data:`INFO_KEYS`.
    """

    def reset(self, system, period_s: float) -> None:
        """Called once before a run with the control period T [s]."""

    def compute(self, measurement: Measurement) -> Command:
        """Torques for the coming hold interval."""

    def info(self) -> dict:
        """What the plant, the log and the metadata need (:data:`INFO_KEYS`).

        This default describes a controller that holds no model, gains or load
        distribution the package knows of, and whose internal wrench is the report's
        (equal split, eq. 25): override it to state yours."""
        cls = type(self)
        return {
            "class": class_path(cls),
            "name": controller_name(cls),
            "gains": None,
            "model_error": None,
            "load_distribution": None,
            "internal_wrench_definition": "equal",
            "allocation": None,
        }


_CONTROLLER_METHODS = ("reset", "compute", "info")


def class_path(cls: type) -> str:
    """``module.qualname`` of a class (what :func:`controller_class` imports back)."""
    return f"{cls.__module__}.{cls.__qualname__}"


def controller_name(cls: type) -> str:
    """The ``name`` a class defines itself (``"dynamic"``...), else its class name: a
    subclass that does not name itself is not recorded as its parent."""
    name = cls.__dict__.get("name")
    return name if isinstance(name, str) else cls.__name__


def controller_class(path: str) -> type:
    """The class at ``path`` (``module.qualname``, :func:`class_path`), imported;
    :class:`ConfigurationError` saying why when it cannot be."""
    import importlib

    if "<locals>" in path:
        raise ConfigurationError(
            f"controller class {path!r} is defined inside a function: it cannot be imported"
        )
    parts = path.split(".")
    for k in range(len(parts) - 1, 0, -1):
        try:
            obj: object = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        try:
            for attr in parts[k:]:
                obj = vars(obj)[attr]
        except (KeyError, TypeError):
            break
        if isinstance(obj, type):
            return obj
        break
    raise ConfigurationError(f"controller class {path!r} cannot be imported")


def controller_info(controller) -> dict:
    """``controller.info()``, checked: :class:`ConfigurationError` naming what is missing
    (a method of ``reset``, ``compute``, ``info``; a key of :data:`INFO_KEYS`) or wrong."""
    import inspect

    from ..kernels.distribution import DISTRIBUTIONS
    from .distribution import LoadDistribution

    cls = type(controller)
    missing = [m for m in _CONTROLLER_METHODS if not callable(inspect.getattr_static(cls, m, None))]
    if missing:
        raise ConfigurationError(
            f"controller {cls.__name__} has no {', '.join(m + '()' for m in missing)}; a controller "
            "needs reset(), compute() and info() (subclass mobicoop.controllers.Controller for a "
            "default info())"
        )
    info = controller.info()
    if not isinstance(info, dict):
        raise ConfigurationError(f"{cls.__name__}.info() must return a dict, got {type(info).__name__}")
    absent = [k for k in INFO_KEYS if k not in info]
    if absent:
        raise ConfigurationError(
            f"{cls.__name__}.info() lacks the keys {absent}; required: {list(INFO_KEYS)}"
        )
    iw = info["internal_wrench_definition"]
    if not (isinstance(iw, LoadDistribution) or (isinstance(iw, str) and iw in DISTRIBUTIONS)):
        raise ConfigurationError(
            f"{cls.__name__}.info() internal_wrench_definition {iw!r} is neither one of "
            f"{list(DISTRIBUTIONS)} nor a mobicoop.controllers.distribution.LoadDistribution"
        )
    return info


def recorded_info(info: dict) -> dict:
    """``info`` as the metadata records it: a user's distribution object as its
    ``{"name", "class"}`` (:func:`~mobicoop.controllers.distribution.distribution_record`)."""
    from .distribution import distribution_record

    out = dict(info)
    for key in ("load_distribution", "internal_wrench_definition"):
        out[key] = distribution_record(out[key])
    return out


def check_measurement(meas: Measurement, system) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, v, f_h) of a measurement as C-contiguous float arrays of the system's shapes,
    finite; :class:`SimulationError` naming the bad field otherwise."""
    from ..kernels.linalg import all_finite

    L = system.n_arms
    out = []
    for name, shape in (("q", (system.nq,)), ("v", (system.nv,)), ("f_h", (L, 6))):
        x = getattr(meas, name)
        if not (isinstance(x, np.ndarray) and x.dtype == np.float64 and x.flags.c_contiguous):
            try:
                x = np.ascontiguousarray(x, dtype=float)
            except (TypeError, ValueError) as exc:
                raise SimulationError(f"measurement {name} is not a numeric array: {exc}") from None
        if x.shape != shape:
            raise SimulationError(f"measurement {name} must have shape {shape}, got {x.shape}")
        if not all_finite(x.reshape(-1)):
            raise SimulationError(f"measurement {name} has non-finite values")
        out.append(x)
    return out[0], out[1], out[2]


def check_report(report, t: float) -> dict[str, float]:
    """A command's ``report`` (:class:`Command`) as {name: float}, checked:
    :class:`SimulationError` naming the bad name or value (a bug of the controller)."""
    if not isinstance(report, Mapping):
        raise SimulationError(
            f"the controller's command report at t = {t:.4f} s is a {type(report).__name__}, "
            "not a mapping of names to numbers"
        )
    if len(report) > MAX_REPORT_KEYS:
        raise SimulationError(
            f"the controller's command report at t = {t:.4f} s has {len(report)} names; at most "
            f"{MAX_REPORT_KEYS}"
        )
    out = {}
    for key, val in report.items():
        if not (isinstance(key, str) and _REPORT_NAME.fullmatch(key)):
            raise SimulationError(
                f"the controller's command report name {str(key)[:60]!r} is not an identifier "
                "of at most 40 characters (letters, digits, _)"
            )
        if not isinstance(val, int | float | np.integer | np.floating | np.bool_):
            raise SimulationError(
                f"the controller's command report {key!r} is a {type(val).__name__}, not a number"
            )
        try:
            out[key] = float(val)
        except OverflowError:
            raise SimulationError(
                f"the controller's command report {key!r} is beyond the float range"
            ) from None
    return out


def overridden_steps(obj, base: type, steps: tuple[str, ...]) -> tuple[str, ...]:
    """The methods of ``base`` that ``obj`` replaces: the documented ``steps`` first, then
    any other method or property (``gains_at``, a helper a step calls), whether a
    subclass overrides it or it is set on the instance itself. The fused fast path
    computes ``base``'s own methods, so any replacement sends :meth:`compute` down the
    readable steps, which call it; a subclass that only adds attributes or methods
    ``base`` does not have keeps the fast path."""
    import inspect

    cls = type(obj)
    own = getattr(obj, "__dict__", {})
    names = []
    for name in dict.fromkeys([*steps, *sorted(dir(base))]):
        if name.startswith("__"):
            continue
        ref = inspect.getattr_static(base, name, None)
        if not (inspect.isfunction(ref) or isinstance(ref, property | staticmethod | classmethod)):
            continue
        if inspect.getattr_static(cls, name, None) is not ref or callable(own.get(name)):
            names.append(name)
    return tuple(names)


def check_choice(name: str, value, choices) -> None:
    """:class:`ConfigurationError` unless ``value`` is one of ``choices``."""
    if value not in choices:
        raise ConfigurationError(f"unknown {name} {value!r}; valid choices: {list(choices)}")
