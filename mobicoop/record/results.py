"""Simulation results, their metrics and the ``.npz`` log.

Log schema (``SimulationResult.save``; keys marked * are the public contract), N samples
at the control instants, joint order of ``pin.buildModelFromUrdf`` on the system URDF:

==================================  ==============  ==========================================
key                                 shape           meaning
==================================  ==============  ==========================================
``t`` *                             (N,)            time [s]
``q`` *                             (N, nq)         configuration
``v`` *                             (N, nv)         velocity (Pinocchio coordinates)
``a`` *                             (N, nv)         acceleration at (q, v, tau) of the sample
``tau`` *                           (N, nv)         generalized forces the plant applied: actuator
                                                    torque minus joint friction, 0 on the object
``f_h`` *                           (N, L, 6)       [force, moment] by arm i ON the object at
                                                    ``object_grasp{i}``, world axes [N, N m]
``armature`` *                      (nv,)           motor + drive inertias [kg m^2]
``gravity`` *                       (3,)            [m/s^2]
``tau_commanded`` *                 (N, nv_robot)   the controller's command (robot DOF)
``tau_actuator``                    (N, nv_robot)   what the actuators delivered (after delay
                                                    and saturation, before friction)
``torque_usage``                    (N, nv_robot)   |tau_commanded| / effort limit
``f_h_measured``                    (N, L, 6)       what the controller saw (noise, bias, dropout,
                                                    filter), grasp points, world axes
``object_pose``                     (N, 7)          object COM xyz + quaternion xyzw (plant truth)
``object_velocity``                 (N, 6)          [r_dot; omega] world axes
``platform_pose``                   (N, 3)          (x, y, phi)
``internal_wrench``                 (N, 6(L-1))     true internal wrench of f_h at {E}, world
                                                    axes, in the controller's distribution's
                                                    definition (report: N^+ W_bar f_h)
``*_des``                           ...             desired values (NaN when no controller gave any)
``*_error``                         (N,)            error norms used by the metrics
``object_position_error_xyz``       (N, 3)          desired - actual object position, world [m]
``object_orientation_error_xyz``    (N, 3)          log(R_des R^T), world axes [rad]
``grasp_gap``                       (N, 2)          max loop gap: translation [m], rotation [rad]
``joint_limit_margin``              (N,)            smallest distance of an arm joint to a limit
``joint_velocity_normalised``       (N, sum n_i)    the arms' joint velocities over their limits
                                                    (arm order) [-], judged by the growth test
``internal_loading_*``              (N,)            the Erhart-Hirche internal loading of f_h:
                                                    largest gripper force [N] / moment [N m]
                                                    (:func:`mobicoop.kernels.distribution.internal_loading`)
``system``                          ()              JSON of the system description (rebuild with
                                                    :meth:`SimulationResult.system`)
``stable``, ``reason``,             ()              run outcome; ``fail_time_s`` is NaN if stable
``fail_time_s``, ``metadata``
==================================  ==============  ==========================================
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..outputs import write_atomic

#: Largest result file read by :meth:`SimulationResult.load` [bytes].
MAX_RESULT_BYTES = 2_000_000_000

__all__ = [
    "SimulationResult",
    "METRIC_KEYS",
    "TRACKING_KEYS",
    "write_json_atomic",
    "strict_json",
]

#: Tracking metrics: null when the run has no desired values (verdict "untracked").
TRACKING_KEYS = (
    "object_position_error_max_m",
    "object_position_error_rms_m",
    "object_orientation_error_max_rad",
    "platform_position_error_max_m",
    "platform_yaw_error_max_rad",
    "internal_force_error_max_N",
    "internal_force_error_rms_N",
    "internal_moment_error_max_Nm",
)

METRIC_KEYS = (
    "stable",
    "reason",
    "verdict",
    "stability",
    "performance",
    *TRACKING_KEYS,
    "grasp_gap_max",
    "wall_time_s",
    "sim_time_s",
    "settle_s",
    "torque_usage_max",
    "torque_usage_by_joint",
    "torque_saturated_fraction",
    "torque_feasible",
    "joint_velocity_usage_max",
    "joint_velocity_usage_by_joint",
    "velocity_feasible",
    "allocation_fallback_cycles",
    "joint_limit_margin_min",
    "internal_loading_force_max_N",
    "internal_loading_moment_max_Nm",
    "gripper_moment_max_Nm",
    "load_distribution",
    "grasp_slip_margin_min",
    "grasp_slipped",
    "contact_force_error_max_N",
    "contact_force_error_rms_N",
    "contact_force_mean_N",
)


@dataclass(repr=False)
class SimulationResult:
    """Time series of one run plus its outcome.

    The log series are attributes (``result.t``, ``result.object_position_error``, ...;
    see the module table for keys, shapes and units) and are held in ``arrays``.
    ``metadata`` records what reruns it: controller, gains, trajectory, system
    description, plant options, seed, settle.
    """

    arrays: dict
    n_arms: int
    armature: np.ndarray
    gravity: np.ndarray
    stable: bool
    reason: str
    fail_time_s: float | None
    wall_time_s: float
    has_desired: bool
    metadata: dict = field(default_factory=dict)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_log(
        cls,
        log,
        n: int,
        system,
        *,
        stable: bool,
        reason: str,
        fail_time_s: float | None,
        wall_time_s: float,
        metadata: dict,
    ) -> SimulationResult:
        """The result of the first n rows of a :class:`~mobicoop.sim.runlog.RunLog`."""
        import pinocchio as pin

        from ..kernels.distribution import internal_loading

        A = log.series(n)
        qo, vo = A["q"][:, system.q_object], A["v"][:, system.v_object]
        pose = np.empty((n, 7))
        vel = np.empty((n, 6))
        e_pos = np.full((n, 3), np.nan)
        e_rot = np.full((n, 3), np.nan)
        loading = np.zeros((n, 2))  # the Erhart-Hirche internal loading of the true f_h
        s_body = system.grasp_offsets_body
        for k in range(n):
            M = pin.XYZQUATToSE3(qo[k])
            pose[k] = pin.SE3ToXYZQUAT(M)
            R = M.rotation
            vel[k, :3] = R @ vo[k, :3]
            vel[k, 3:] = R @ vo[k, 3:]
            if log.has_desired and np.isfinite(A["object_position_des"][k]).all():
                e_pos[k] = A["object_position_des"][k] - M.translation
                e_rot[k] = pin.log3(A["object_rotation_des"][k] @ R.T)
            loading[k] = internal_loading(
                np.ascontiguousarray(A["f_h"][k]), np.ascontiguousarray(s_body @ R.T)
            )
        A["object_pose"], A["object_velocity"] = pose, vel
        A["object_position_error_xyz"], A["object_orientation_error_xyz"] = e_pos, e_rot
        qp = A["q"][:, system.q_platform]
        A["platform_pose"] = np.column_stack([qp[:, 0], qp[:, 1], np.arctan2(qp[:, 3], qp[:, 2])])
        lim = np.asarray(metadata.get("torque_limits_Nm"), float)
        A["torque_usage"] = np.abs(A["tau_commanded"]) / lim
        model = system.model
        lo, hi = model.lowerPositionLimit, model.upperPositionLimit
        arm_q = np.concatenate([np.arange(s.start, s.stop) for s in system.q_arms])
        margin = np.minimum(A["q"][:, arm_q] - lo[arm_q], hi[arm_q] - A["q"][:, arm_q])
        A["joint_limit_margin"] = margin.min(axis=1) if n else np.zeros(0)
        # |v| / velocity limit per robot velocity entry (platform body twist, then the arm
        # joints), in v_robot order like torque_usage
        A["joint_velocity_usage_per"] = np.abs(A["v"][:, system.v_robot]) / system.velocity_limits
        A["joint_velocity_usage"] = A["joint_velocity_usage_per"].max(axis=1) if n else np.zeros(0)
        arm_v = np.concatenate([np.arange(s.start, s.stop) for s in system.v_arms])
        A["joint_velocity_normalised"] = A["v"][:, arm_v] / np.asarray(model.velocityLimit)[arm_v]
        A["internal_loading_force"], A["internal_loading_moment"] = loading[:, 0], loading[:, 1]
        meta = dict(metadata)
        meta.setdefault("system", system_description(system))
        return cls(
            arrays=A,
            n_arms=system.n_arms,
            armature=np.array(model.armature),
            gravity=np.array(model.gravity.linear),
            stable=stable,
            reason=reason,
            fail_time_s=fail_time_s,
            wall_time_s=wall_time_s,
            has_desired=log.has_desired,
            metadata=meta,
        )

    def __getattr__(self, name):
        arrays = self.__dict__.get("arrays", {})
        if name in arrays:
            return arrays[name]
        raise AttributeError(
            f"{type(self).__name__!r} has no attribute or log series {name!r}; series: {sorted(arrays)}"
        )

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.__dict__.get("arrays", {})))

    def __repr__(self) -> str:
        m = self.metadata
        sysd = m.get("system", {})
        head = (
            f"SimulationResult({m.get('controller', '?')} controller, "
            f"{sysd.get('n_arms', self.n_arms)} x {sysd.get('arm', '?')}, "
            f"{self.sim_time_s:g} s at {m.get('rate_hz', float('nan')):g} Hz, "
            f"{self.verdict}"
        )
        if not self.stable:
            head += f" at t = {self.fail_time_s:.3g} s: {self.reason}"
        head += "; " + self.feasibility_summary()
        if self.has_desired and len(self.arrays["t"]):
            head += (
                f"; object error max {1e3 * float(np.max(self.object_position_error)):.3g} mm"
                f" / {1e3 * float(np.max(self.object_orientation_error)):.3g} mrad, "
                f"internal force max {float(np.max(self.internal_force_error)):.3g} N"
            )
        return head + ")"

    def feasibility_summary(self) -> str:
        """ "torque use X (feasible | infeasible), velocity use Y (...)": the largest
        |tau_cmd| / effort limit and |v| / velocity limit over the run (platform drives and
        arm joints), against 1."""
        A = self.arrays
        if not len(A["t"]):
            return "no samples"
        parts = []
        for what, x in (("torque", A.get("torque_usage")), ("velocity", A.get("joint_velocity_usage_per"))):
            if x is None:  # a log written before the key existed
                continue
            u = float(np.max(x))
            parts.append(f"{what} use {u:.3g} ({'feasible' if u <= 1.0 else 'infeasible'})")
        return ", ".join(parts)

    @property
    def reports(self) -> dict[str, np.ndarray]:
        """The commands' reports (:class:`~mobicoop.controllers.base.Command`): name ->
        (N,) series at the logged instants, NaN where a command did not report it (the
        log's ``report_<name>`` entries)."""
        return {k[len("report_") :]: v for k, v in self.arrays.items() if k.startswith("report_")}

    # ------------------------------------------------------------------ metrics
    @property
    def sim_time_s(self) -> float:
        """Simulated time covered [s]."""
        t = self.arrays["t"]
        if len(t) == 0:
            return 0.0
        return float(t[-1] + 1.0 / self.metadata.get("rate_hz", 1.0))

    @property
    def verdict(self) -> str:
        """The one-word summary of :mod:`mobicoop.record.verdict` ("ok", "out-of-tolerance",
        "oscillatory", "growing", "unstable", "untracked"; table there)."""
        return self._verdict()["verdict"]

    @property
    def stability(self) -> str:
        """ "stable", "oscillatory", "growing" or "unstable" (:mod:`mobicoop.record.verdict`)."""
        return self._verdict()["stability"]

    @property
    def performance(self) -> dict | None:
        """Errors against the run's tolerances (:func:`mobicoop.record.verdict.performance`)."""
        return self._verdict()["performance"]

    def _distribution_name(self) -> str:
        """The run's load distribution: ``run_scenario``'s record, else the controller's
        ``info()`` (a run of ``Simulator.run``); a user's distribution by its name."""
        rec = self.metadata.get("load_distribution")
        if rec is None:
            rec = self.metadata.get("controller_info", {}).get("load_distribution") or "equal"
        return rec["name"] if isinstance(rec, dict) else rec

    def _slip_metrics(self) -> dict:
        """``grasp_slip_margin_min`` and ``grasp_slipped``
        (:func:`mobicoop.model.grasp_model.grasp_slip_metrics`), computed once."""
        cached = self.__dict__.get("_slip_cache")
        if cached is None:
            from ..model.grasp_model import grasp_slip_metrics

            cached = self.__dict__["_slip_cache"] = grasp_slip_metrics(self)
        return cached

    def _verdict(self) -> dict:
        cached = self.__dict__.get("_verdict_cache")
        if cached is None:
            from .verdict import classify_result

            v = classify_result(self)  # the run's metadata["tolerances"], else the defaults
            reason, word = v.reason, v.verdict
            if word in ("ok", "out-of-tolerance", "untracked"):  # stable: would a grasp slip?
                from ..model.grasp_model import slip_check

                slipped, why = slip_check(self._slip_metrics())
                if slipped:
                    word, reason = "slipped", why
            fallback = int(self.metadata.get("allocation", {}).get("fallback", 0))
            if fallback:  # the torque-aware split could not meet the limits in these cycles
                reason = (reason + "; " if reason else "") + (
                    f"{fallback} allocation fallback cycles (QP infeasible or failed: the "
                    "least-violating or last feasible split, command clipped to the limits)"
                )
            cached = {
                "verdict": word,
                "reason": reason,
                "stability": v.stability,
                "performance": v.performance,
            }
            self.__dict__["_verdict_cache"] = cached
        return cached

    def metrics(self) -> dict:
        """The metrics dict (keys :data:`METRIC_KEYS`), over every logged sample; strict
        JSON values (None, never NaN)."""
        A = self.arrays
        n = len(A["t"])

        def mx(key):
            return float(np.max(A[key])) if n else None

        def rms(key):
            return float(np.sqrt(np.mean(A[key] ** 2))) if n else None

        tracked = self.has_desired and n > 0
        usage = A["torque_usage"]
        u_max = float(np.max(usage)) if n else None
        sysd = self.metadata.get("system", {})
        dofs = sysd.get("arm_dofs") or [(usage.shape[1] - 3) // self.n_arms] * self.n_arms
        by_joint = usage_by_joint(usage.max(axis=0), dofs) if n else None
        vel = A.get("joint_velocity_usage_per")
        v_max, v_by_joint = None, None
        if n and vel is not None:
            v_max, v_by_joint = float(np.max(vel)), usage_by_joint(vel.max(axis=0), dofs)
        f = A["f_h"]
        out = {
            "stable": bool(self.stable),
            "reason": self.reason if not self.stable else "",
            "verdict": self.verdict,
            "verdict_reason": self._verdict()["reason"],
            "stability": self.stability,
            "performance": self.performance,
            "tolerances": self.metadata.get("tolerances"),
            "cold_start": self.metadata.get("settle_s") == 0.0,
            "failed_while_settling": bool(self.metadata.get("failed_while_settling", False)),
            "object_position_error_max_m": mx("object_position_error") if tracked else None,
            "object_position_error_rms_m": rms("object_position_error") if tracked else None,
            "object_orientation_error_max_rad": mx("object_orientation_error") if tracked else None,
            "platform_position_error_max_m": mx("platform_position_error") if tracked else None,
            "platform_yaw_error_max_rad": mx("platform_yaw_error") if tracked else None,
            "internal_force_error_max_N": mx("internal_force_error") if tracked else None,
            "internal_force_error_rms_N": rms("internal_force_error") if tracked else None,
            "internal_moment_error_max_Nm": mx("internal_moment_error") if tracked else None,
            "grasp_gap_max": float(np.max(A["grasp_gap"])) if n else None,
            "wall_time_s": float(self.wall_time_s),
            "sim_time_s": self.sim_time_s,
            "settle_s": self.metadata.get("settle_s"),
            "torque_usage_max": u_max,
            "torque_usage_by_joint": by_joint,
            "torque_saturated_fraction": float(np.mean((usage > 1.0).any(axis=1))) if n else None,
            "torque_feasible": (u_max is not None and u_max <= 1.0) if n else None,  # u_max: set if n
            "joint_velocity_usage_max": v_max,
            "joint_velocity_usage_by_joint": v_by_joint,
            "velocity_feasible": (v_max <= 1.0) if v_max is not None else None,
            "allocation_fallback_cycles": int(self.metadata.get("allocation", {}).get("fallback", 0)),
            "joint_limit_margin_min": float(np.min(A["joint_limit_margin"])) if n else None,
            "internal_loading_force_max_N": mx("internal_loading_force"),
            "internal_loading_moment_max_Nm": mx("internal_loading_moment"),
            "gripper_moment_max_Nm": float(np.max(np.linalg.norm(f[:, :, 3:], axis=2))) if n else None,
            "load_distribution": self._distribution_name(),
        }
        from ..model.contact import contact_metrics

        out.update(self._slip_metrics())  # the grasps' friction/pad limits (rigid or compliant)
        out.update(contact_metrics(self))  # the environment contact's force error (None without)
        if not self.stable:
            out["fail_time_s"] = float(self.fail_time_s) if self.fail_time_s is not None else None
        return strict_json(out)

    def system(self):
        """The :class:`~mobicoop.model.system.System` this run simulated, rebuilt from its
        description."""
        from ..model.catalog import system_from_description

        return system_from_description(self.metadata.get("system", {}))

    # ------------------------------------------------------------------ plots
    def plot_errors(self, title: str | None = None):
        """Tracking errors against time: a matplotlib ``Figure`` (the session's backend is
        not touched)."""
        from ..show.plotting import plot_errors

        return plot_errors(self, None, title or _title(self))

    def plot_trajectories(self, path: str | os.PathLike | None = None, title: str = ""):
        """The run's object and platform motion (solid) and the desired motion (dashed)
        against time and from above: a matplotlib ``Figure``, also written as PNG at
        ``path`` when given (:func:`mobicoop.show.plotting.plot_trajectories`)."""
        from ..show.plotting import plot_trajectories

        return plot_trajectories(self, None if path is None else Path(path), title=title)

    # ------------------------------------------------------------------ files
    def save(self, path: str | os.PathLike) -> Path:
        """Write the ``.npz`` log atomically (temp file in the same folder, then rename)."""
        path = Path(path)
        payload = dict(self.arrays)
        payload.update(
            armature=self.armature,
            gravity=self.gravity,
            stable=np.array(self.stable),
            reason=np.array(self.reason),
            fail_time_s=np.array(np.nan if self.fail_time_s is None else self.fail_time_s),
            metadata=np.array(json.dumps(strict_json(self.metadata))),
            system=np.array(json.dumps(strict_json(self.metadata.get("system", {})))),
        )

        def write(f):
            np.savez_compressed(f, **payload)

        write_atomic(path, write, binary=True)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike) -> SimulationResult:
        """Read a log written by :meth:`save`.

        Raises:
            ResultFileError: the file is missing, not a regular file (a FIFO, a device),
                not an ``.npz`` archive, holds pickled objects (never loaded:
                ``allow_pickle=False``), or lacks or garbles an entry; the message names
                the file and the entry.
        """
        from .._reading import open_regular
        from ..exceptions import MobicoopError, ResultFileError

        where = f"result file {str(path)[:80]!r}"
        with open_regular(path, where, ResultFileError, MAX_RESULT_BYTES) as f:
            try:
                with np.load(f, allow_pickle=False) as z:
                    if not hasattr(z, "files"):
                        raise ResultFileError(f"{where} is a single array, not an .npz result archive")
                    d = {k: z[k] for k in z.files}
            except MobicoopError:
                raise
            except Exception as exc:  # noqa: BLE001 - any damage: one error, naming the file
                raise ResultFileError(
                    f"{where} is not a readable .npz result ({type(exc).__name__}: {str(exc)[:120]})"
                ) from exc
        try:
            return cls._from_arrays(d, where)
        except MobicoopError:
            raise
        except Exception as exc:  # noqa: BLE001 - an entry of the wrong kind or shape
            raise ResultFileError(
                f"{where} holds a damaged result ({type(exc).__name__}: {str(exc)[:120]})"
            ) from exc

    @classmethod
    def _from_arrays(cls, d: dict, where: str) -> SimulationResult:
        from ..exceptions import ResultFileError

        def need(key, kinds, ndim=None):
            if key not in d:
                raise ResultFileError(f"{where} lacks the entry {key!r}")
            a = d[key]
            if a.dtype.kind not in kinds or (ndim is not None and a.ndim != ndim):
                raise ResultFileError(
                    f"{where}: entry {key!r} has dtype {a.dtype} and shape {a.shape}, not a "
                    f"{'number' if 'f' in kinds else 'text'} entry of {ndim} dimensions"
                )
            return a

        def text_json(key):
            try:
                return json.loads(str(need(key, "U", 0)))
            except (ValueError, RecursionError) as exc:
                raise ResultFileError(f"{where}: entry {key!r} is not valid JSON") from exc

        meta = text_json("metadata")
        if not isinstance(meta, dict):
            raise ResultFileError(f"{where}: entry 'metadata' is not a JSON object")
        if "system" in d:
            meta["system"] = text_json("system")
            if not isinstance(meta["system"], dict):
                raise ResultFileError(f"{where}: entry 'system' is not a JSON object")
            d.pop("system")
        d.pop("metadata")
        arm, grav = need("armature", "fiu", 1), need("gravity", "fiu", 1)
        stable = bool(need("stable", "biu", 0))
        reason, ft = str(need("reason", "U", 0)), float(need("fail_time_s", "fiu", 0))
        for k in ("armature", "gravity", "stable", "reason", "fail_time_s"):
            d.pop(k)
        t = need("t", "fiu", 1)
        f_h = need("f_h", "f", 3)
        need("object_position_des", "f", 2)
        for k, a in d.items():
            if a.dtype.kind not in "fiub" or a.ndim < 1 or a.shape[0] != t.shape[0]:
                raise ResultFileError(
                    f"{where}: entry {k!r} (dtype {a.dtype}, shape {a.shape}) is not a numeric "
                    f"series of the {t.shape[0]} logged instants"
                )
        from ..model.description import MAX_ARMS

        if not 1 <= f_h.shape[1] <= MAX_ARMS or f_h.shape[2] != 6:
            raise ResultFileError(f"{where}: entry 'f_h' has shape {f_h.shape}, not (T, L <= {MAX_ARMS}, 6)")
        wall = meta.get("wall_time_s", 0.0)
        if isinstance(wall, bool) or not isinstance(wall, int | float):
            raise ResultFileError(f"{where}: metadata wall_time_s is {wall!r}, not a number")
        return cls(
            arrays=d,
            n_arms=f_h.shape[1],
            armature=arm,
            gravity=grav,
            stable=stable,
            reason=reason,
            fail_time_s=None if math.isnan(ft) else ft,
            wall_time_s=float(wall),
            has_desired=bool(np.isfinite(d["object_position_des"]).any()),
            metadata=meta,
        )


def usage_by_joint(per: np.ndarray, arm_dofs) -> dict:
    """Per-entry usage (nv_robot,) in v_robot order as ``{"platform": [x, y, yaw], "arm1":
    [...], ...}`` (the layout of ``torque_usage_by_joint`` and ``joint_velocity_usage_by_joint``)."""
    out = {"platform": [float(x) for x in per[:3]]}
    k = 3
    for i, ni in enumerate(arm_dofs):
        out[f"arm{i + 1}"] = [float(x) for x in per[k : k + ni]]
        k += ni
    return out


def system_description(system) -> dict:
    """What rebuilds a system: arm name(s), L, its DOF per arm, the layout options, and
    the grasp settings it describes (``"grasp"``, :mod:`mobicoop.model.grasp_settings`)."""
    args = system.load_arguments or {"arm": system.spec.arm_label, "n_arms": system.n_arms, "custom": True}
    out = {**args, "arm_dofs": list(system.arm_dofs), "name": system.spec.name}
    if system.spec.grasp is not None:
        out["grasp"] = system.spec.grasp.as_dict()
    return out


def _title(result) -> str:
    m = result.metadata
    return (
        f"{m.get('controller', '?')} controller, ±{100 * m.get('inertia_error', 0):g} % "
        f"inertia errors, {m.get('rate_hz', 0):g} Hz"
    )


def strict_json(obj):
    """``obj`` with every float NaN or infinity replaced by None (strict JSON), numpy
    scalars and arrays as Python values."""
    if isinstance(obj, dict):
        return {str(k): strict_json(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [strict_json(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return strict_json(obj.tolist())
    if isinstance(obj, np.generic):
        return strict_json(obj.item())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, bool | int | float | str) or obj is None:
        return obj
    return str(obj)


def write_json_atomic(path: Path, obj) -> None:
    """Strict JSON (no NaN literals) written atomically."""
    write_atomic(Path(path), lambda f: json.dump(strict_json(obj), f, indent=2, allow_nan=False))
