"""The run log: one row per control instant, the stability bounds and the tracking
errors checked against them (the schema of the saved log is in :mod:`mobicoop.record.results`).

Tracking errors (:func:`tracking_errors`), from the plant's true state: object position
[m] and orientation angle [rad] against the controller's desired values, platform
position [m] and yaw [rad], and the internal force [N] and moment [N m] errors: the true
internal wrench (of the plant's grasp wrenches, in the definition of the controller's
load distribution, at {E}, world axes) against the desired one. The simulator checks the
bounds at every control instant and, between them, at every physics step against the
desired values held since the last instant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import lru_cache

import numpy as np

from ..controllers.base import MAX_REPORT_SERIES
from ..exceptions import SimulationError
from ..kernels.distribution import internal as dist_internal
from ..kernels.lie import quat_to_matrix, rotation_angle
from ..kernels.linalg import jit, mm
from ..kernels.platform import wrap_angle

__all__ = ["StabilityBounds", "RunLog", "tracking_errors", "errors_of", "grasp_offsets", "ERROR_SERIES"]

#: (log key, bound field, unit) of the six tracking errors, in tracking_errors order.
ERROR_SERIES = (
    ("object_position_error", "object_position_m", "m"),
    ("object_orientation_error", "object_orientation_rad", "rad"),
    ("platform_position_error", "platform_position_m", "m"),
    ("platform_yaw_error", "platform_yaw_rad", "rad"),
    ("internal_force_error", "internal_force_N", "N"),
    ("internal_moment_error", "internal_moment_Nm", "N m"),
)


@dataclass(frozen=True)
class StabilityBounds:
    """The divergence bounds: a run is declared unstable (and stopped) when any error
    leaves them. They mark a numerical blow-up, far outside any task (ten times the
    default performance tolerances of :class:`mobicoop.record.verdict.Tolerances`, which judge
    whether a run did its task).

    Attributes:
        object_position_m: Object position error [m] (0.5 m).
        object_orientation_rad: Object orientation error angle [rad] (1 rad).
        platform_position_m: Platform position error [m] (0.5 m).
        platform_yaw_rad: Platform yaw error [rad] (1 rad).
        internal_force_N: Internal force error norm [N] (1000 N).
        internal_moment_Nm: Internal moment error norm [N m] (500 N m).
        grasp_gap: Grasp loop error [m or rad] (1 mm: the loops are held closed to 1e-12 by
            projection, so a millimetre is a numerical failure).
    """

    object_position_m: float = 0.5
    object_orientation_rad: float = 1.0
    platform_position_m: float = 0.5
    platform_yaw_rad: float = 1.0
    internal_force_N: float = 1000.0
    internal_moment_Nm: float = 500.0
    grasp_gap: float = 1e-3

    def __post_init__(self):
        from ..exceptions import ConfigurationError

        for f in fields(self):
            x = getattr(self, f.name)
            if isinstance(x, bool) or not isinstance(x, int | float) or not x > 0:
                raise ConfigurationError(f"stability bound {f.name} must be > 0, got {x!r}")

    def error_bounds(self) -> np.ndarray:
        """(6,) the bounds in :data:`ERROR_SERIES` order."""
        return np.array([getattr(self, name) for _, name, _ in ERROR_SERIES])

    def describe(self) -> str:
        """The bounds in words, for verdicts and reports."""
        return (
            f"object {self.object_position_m * 100:g} cm / {self.object_orientation_rad:g} rad, "
            f"platform {self.platform_position_m * 100:g} cm / {self.platform_yaw_rad:g} rad, "
            f"internal {self.internal_force_N:g} N / {self.internal_moment_Nm:g} N m, "
            f"grasp gap {self.grasp_gap:g} m|rad"
        )


@jit
def grasp_offsets(q, tables):
    """s (L, 3): the grasp offsets from the object COM {E} at the plant state q, world axes [m]."""
    tb = tables
    iq = tb.iq_object
    R = quat_to_matrix(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6])
    return mm(tb.s_body, R.T)


@jit
def errors_of(q, w, d_pos, d_R, d_plat, d_w, tables):
    """The six tracking errors (:data:`ERROR_SERIES` order, module docstring) at the plant
    state q with true internal wrench w (6(L-1),) against the desired values."""
    tb = tables
    iq, iqp = tb.iq_object, tb.iq_platform
    R = quat_to_matrix(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6])
    err = np.zeros(6)
    err[0] = math.sqrt((d_pos[0] - q[iq]) ** 2 + (d_pos[1] - q[iq + 1]) ** 2 + (d_pos[2] - q[iq + 2]) ** 2)
    err[1] = rotation_angle(d_R, R)
    err[2] = math.hypot(d_plat[0] - q[iqp], d_plat[1] - q[iqp + 1])
    err[3] = abs(wrap_angle(d_plat[2] - math.atan2(q[iqp + 3], q[iqp + 2])))
    ef = 0.0
    em = 0.0
    for i in range(w.shape[0] // 6):
        for r in range(3):
            ef += (d_w[6 * i + r] - w[6 * i + r]) ** 2
            em += (d_w[6 * i + 3 + r] - w[6 * i + 3 + r]) ** 2
    err[4] = math.sqrt(ef)
    err[5] = math.sqrt(em)
    return err


@jit
def tracking_errors(q, f_true, d_pos, d_R, d_plat, d_w, tables, dist):
    """(errors (6,), true internal wrench (6(L-1),)) at the plant state q with true grasp
    wrenches f_true (L, 6) (grasp points, world axes), the internal wrench in the definition
    of the compiled distribution ``dist`` (its code); errors as :func:`errors_of`."""
    w = dist_internal(dist, f_true, grasp_offsets(q, tables))
    return errors_of(q, w, d_pos, d_R, d_plat, d_w, tables), w


class RunLog:
    """The run log of K control instants, written row by row in place.

    Per instant: time, state, accelerations, the net generalized force the plant applied
    (``tau``: actuator torque minus friction, zero on the object) and the controller's
    command (``tau_commanded``, robot DOF), true and measured wrenches, grasp gaps, the
    true internal wrench, the desired values (NaN without them) and the six tracking
    errors (zeros without desired values)."""

    def __init__(self, K: int, nq: int, nv: int, nv_robot: int, n_arms: int):
        L = n_arms
        nI = 6 * (L - 1)
        self.K = K
        self.arrays = {
            "t": np.zeros(K),
            "q": np.zeros((K, nq)),
            "v": np.zeros((K, nv)),
            "a": np.zeros((K, nv)),
            "tau": np.zeros((K, nv)),
            "tau_commanded": np.zeros((K, nv_robot)),
            "tau_actuator": np.zeros((K, nv_robot)),
            "f_h": np.zeros((K, L, 6)),
            "f_h_measured": np.zeros((K, L, 6)),
            "grasp_gap": np.zeros((K, 2)),
            "internal_wrench": np.zeros((K, nI)),
            "object_position_des": np.full((K, 3), np.nan),
            "object_rotation_des": np.full((K, 3, 3), np.nan),
            "platform_pose_des": np.full((K, 3), np.nan),
            "internal_wrench_des": np.full((K, nI), np.nan),
        }
        self.errors = np.zeros((K, len(ERROR_SERIES)))
        self.has_desired = False
        #: the commands' reports (:class:`~mobicoop.controllers.base.Command`): name ->
        #: (K,), NaN at instants without that name; made at the name's first instant
        self.reports: dict[str, np.ndarray] = {}

    def record(
        self,
        k: int,
        *,
        t,
        q,
        v,
        a,
        tau,
        tau_commanded,
        tau_actuator,
        f_true,
        f_meas,
        gap,
        desired,
        errors,
        internal,
        report=None,
    ) -> None:
        """Write row k (``desired``: a :class:`~mobicoop.controllers.base.Desired` or None;
        ``report``: the command's checked {name: float}, or None)."""
        A = self.arrays
        A["t"][k] = t
        A["q"][k] = q
        A["v"][k] = v
        A["a"][k] = a
        A["tau"][k] = tau
        A["tau_commanded"][k] = tau_commanded
        A["tau_actuator"][k] = tau_actuator
        A["f_h"][k] = f_true
        A["f_h_measured"][k] = f_meas
        A["grasp_gap"][k] = gap
        A["internal_wrench"][k] = internal
        if desired is not None:
            self.has_desired = True
            A["object_position_des"][k] = desired.object_position
            A["object_rotation_des"][k] = desired.object_rotation
            A["platform_pose_des"][k] = desired.platform_pose
            A["internal_wrench_des"][k] = desired.internal_wrench
            self.errors[k] = errors
        if report:
            for key, val in report.items():
                series = self.reports.get(key)
                if series is None:
                    if len(self.reports) >= MAX_REPORT_SERIES:
                        raise SimulationError(
                            f"the controller's command reports name more than {MAX_REPORT_SERIES} series in "
                            f"one run (the next: {key!r}); each name is a logged series: report flags, "
                            "not data"
                        )
                    series = self.reports[key] = np.full(self.K, np.nan)
                series[k] = val

    def series(self, n: int) -> dict:
        """The first n rows as a dict of arrays (copies), with the error series and the
        commands' reports (``report_<name>``)."""
        out = {key: val[:n].copy() for key, val in self.arrays.items()}
        for j, (key, _, _) in enumerate(ERROR_SERIES):
            out[key] = self.errors[:n, j].copy()
        for key, val in self.reports.items():
            out[f"report_{key}"] = val[:n].copy()
        return out


def first_violation(errors: np.ndarray, gap, bounds: StabilityBounds) -> str:
    """ "" when the errors (6,) and the grasp gap are within the bounds (NaN is not), else
    the first bound exceeded, in words."""
    if _within(errors, gap, _limits_of(bounds), bounds.grasp_gap):
        return ""
    g = float(max(gap))
    checks = [("grasp gap", g, bounds.grasp_gap, "m|rad")] + [
        (key.replace("_", " "), float(errors[j]), getattr(bounds, name), unit)
        for j, (key, name, unit) in enumerate(ERROR_SERIES)
    ]
    for name, val, lim, unit in checks:
        if not val <= lim:
            return f"{name} {val:.4g} {unit} exceeds the bound {lim:g} {unit}"
    return ""


@lru_cache(maxsize=32)
def _limits_of(bounds: StabilityBounds) -> np.ndarray:
    """The error bounds (6,) of a (frozen, hashable) StabilityBounds, computed once."""
    return bounds.error_bounds()


@jit
def _within(errors, gap, limits, gap_limit):
    """Every error and both gaps within their bounds (False for NaN)."""
    for k in range(errors.shape[0]):
        if not errors[k] <= limits[k]:
            return False
    return gap[0] <= gap_limit and gap[1] <= gap_limit
