"""Sampled-data linear analysis of a controller about the desired path: predicted rate limits.

At a *frozen pose* (the desired motion at time t of the trajectory, held with zero
velocities and accelerations) the closed loop is a discrete-time map over one control
period T, from the state at instant k to the state at instant k + 1:

    x = (q, v, I, f)  ->  x+ ,

with q, v the configuration and velocity on the constraint manifold (loops closed), I
the internal-wrench integral (``controller.force_servo.integral``) and f (L, 6) the
grasp wrenches the F/T sensors will report at the instant (those of the last physics
step of the interval, :class:`~mobicoop.sim.simulator.Simulator`). One step of the map is
the real code: ``Simulator.measure`` -> ``controller.compute`` -> the torque held over
``Simulator.control_steps(rate)`` physics steps of ``Simulator.step``. Its Jacobian A is
taken by central finite differences about the closed-loop equilibrium at the pose:

* positions: dq along an orthonormal basis Z (nv x (nv - 6L)) of the loops' tangent
  space at q* (null space of the constraint Jacobian, the grasp frames' LOCAL Jacobian
  differences), q = project(integrate(q*, eps Z e_j)) with the simulator's projection;
  outputs read back as Z^T difference(q*_+, q_+) (pinocchio.difference);
* velocities: v = v* + eps Z e_j, outputs Z^T (v_+ - v*_+);
* the integral and the wrench readings directly.

So A is (2 (nv - 6L) + 6 (L - 1) + 6 L) square (36 for two 6-DOF arms). The
equilibrium (q*, v*, I*, f*) is found by IK at the pose
(:func:`mobicoop.model.reachability.ik_along`) and a closed-loop hold at ``settle_rate_hz``
for ``settle_s`` (the static equilibrium of a zero-order-hold loop does not depend on
the rate, so one equilibrium serves every rate).

From the eigenvalues z of A: the spectral radius rho = max |z| and, per pole, the
damping ratio of its continuous-time equivalent s = ln(z) / T, zeta = -Re(s) / |s|
(1 for z = 0 and real positive z < 1). Two boundaries are reported apart: the
**spectral-radius boundary** (rho < 1: the sampled loop is stable at the pose,
``rho_min_rate_hz``) and the **damped** limit (rho < 1 and every pole has zeta >=
``ZETA_MIN`` = 0.05, a margin: a Nyquist pole with zeta = 0.05 has |z| = 0.855 and
decays by 1/e in about 6.4 control periods; ``min_rate_hz``, the "ok" of a pose). Each
lowest rate of a pose is found by bisection over the rate (assumed monotone, checked at
the bracket ends); the controller's predicted limit is the largest over the poses. The
controller is built as the run builds it (:func:`controller_factory`: its gains, load
distribution and kinematic gain mode).

Scope: ideal sensors, no computation delay, no torque saturation (the map is the
current Simulator/controller pair with those defaults); a delay of K samples adds K
torque vectors to the state and is not modelled here.

Measured (paper scenario, dynamic controller, ±30 %, seed 0; predicted at the poses
t = 0, 5, 10 s, bisection at 1 %; simulated = 10 s runs after the default settle,
max(50 periods, 0.2 s)): two PUMAs, equal split: predicted rho < 1 above 26.2 Hz, damped
above 27.7 Hz; simulated oscillatory at 26 Hz, ok at 26.5 and 27 Hz. Two UR5, equal
split: 25.9 / 27.4 Hz; simulated unstable at 25 Hz, ok at 26 Hz. Two Pandas,
non-squeezing: 26.3 / 27.9 Hz; simulated growing at 26 Hz (2 s settle), ok at 27 Hz.

Cost: one map evaluation is one controller cycle and n physics steps; A needs
2 x 36 of them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ..controllers.force_servo import InternalWrenchServo
from ..exceptions import ConfigurationError, SimulationError
from ..model.trajectory import TrajectorySample

if TYPE_CHECKING:
    from ..model.system import System

__all__ = [
    "FrozenTrajectory",
    "FrozenPose",
    "PoleReport",
    "ZETA_MIN",
    "controller_factory",
    "equilibrium",
    "closed_loop_jacobian",
    "poles",
    "pose_min_rate",
    "predicted_min_rate",
]

ZETA_MIN = 0.05
"""Smallest damping ratio [-] of any closed-loop pole for a pose to be "ok"."""


class FrozenTrajectory:
    """The desired motion of ``trajectory`` at time ``t_s`` [s], held: every sample is the
    one at t_s with zero velocities and accelerations (world axes).

    Provides what controllers read (``sampler(period_s)``, ``duration``) and what the
    current controllers and :func:`mobicoop.model.reachability.ik_along` also call
    (``packed_sampler``, ``sample``, ``sample_many``). ``duration`` is 0 s: the held
    sample is the whole trajectory."""

    def __init__(self, trajectory, t_s: float):
        d = trajectory.sample(float(t_s))
        z6, z3 = np.zeros(6), np.zeros(3)
        self.t_s = float(t_s)
        self.held = TrajectorySample(
            np.array(d.object_position, float),
            np.array(d.object_rotation, float),
            z6.copy(),
            z6.copy(),
            np.array(d.platform_pose, float),
            z3.copy(),
            z3.copy(),
            np.array(d.internal_wrench, float),
        )
        h = self.held
        self._packed = (
            np.concatenate([h.object_position, z6, z6]),
            np.ascontiguousarray(h.object_rotation),
            np.concatenate([h.platform_pose, z3, z3]),
            np.ascontiguousarray(h.internal_wrench),
        )
        self.duration = 0.0
        self.speed = getattr(trajectory, "speed", 1.0)

    def sample(self, t: float) -> TrajectorySample:
        return self.held

    def sample_many(self, times) -> TrajectorySample:
        n = len(np.asarray(times))
        return TrajectorySample(*(np.repeat(np.asarray(f)[None], n, axis=0) for f in self.held))

    def sampler(self, period_s: float) -> Callable[[float], TrajectorySample]:
        held = self.held
        return lambda t: held

    def packed_sampler(self, period_s: float):
        p = self._packed
        return lambda t: p


def controller_factory(
    name: str,
    model: pin.Model | None = None,
    kinematic_model_error: bool = True,
    *,
    gains=None,
    load_distribution: str = "equal",
    kinematic_gains: str = "fixed",
    orientation: str = "so3",
):
    """A function (system, trajectory) -> controller for ``name`` ("dynamic",
    "kinematic" or "pinv") built as a run builds it
    (:func:`mobicoop.scenario.build_controller`): its ``gains`` (dict or dataclass; None:
    the defaults), ``load_distribution``, ``kinematic_gains`` mode and ``orientation``,
    and the controller's model ``model`` (None: exact); the kinematic controller gets
    ``model`` only when ``kinematic_model_error`` (its gravity model)."""
    from ..scenario import CONTROLLERS, ScenarioConfig, build_controller

    if name not in CONTROLLERS:
        raise ConfigurationError(f"unknown controller {name!r}; valid choices: {list(CONTROLLERS)}")
    cfg = ScenarioConfig(
        controller=name,
        gains=gains,
        load_distribution=load_distribution,
        kinematic_gains=kinematic_gains,
        orientation=orientation,
        kinematic_model_error=kinematic_model_error,
    )

    def make(system, trajectory):
        return build_controller(cfg, system, trajectory, model if model is not None else system.model)

    return make


@dataclass
class FrozenPose:
    """A closed-loop equilibrium at a frozen pose, ready to be linearised.

    Attributes:
        t_s: Time of the pose on the trajectory [s].
        q, v: Configuration and velocity (loops closed) at a control instant.
        integral: The internal-wrench integral I (6(L-1)) [N s, N m s].
        f_h: (L, 6) the wrenches the sensors report at that instant, world axes [N, N m].
        residual: Largest change of q (tangent norm) over the last settle period [m|rad].
        Z: Orthonormal basis (nv, nv - 6L) of the loops' tangent space at q.
    """

    t_s: float
    q: np.ndarray
    v: np.ndarray
    integral: np.ndarray
    f_h: np.ndarray
    residual: float
    Z: np.ndarray
    system: System | None = field(repr=False, default=None)
    trajectory: FrozenTrajectory | None = field(repr=False, default=None)


def _tangent_basis(system, q: np.ndarray) -> np.ndarray:
    """Orthonormal basis of {dq : G dq = 0}, G the loops' constraint Jacobian at q (closed
    loops: the grasp frames coincide, G_i = J_object_grasp_i - J_arm_grasp_i, LOCAL)."""
    model = system.model
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    rows = []
    for fa, fo in zip(system.arm_grasp_ids, system.object_grasp_ids, strict=True):
        Ja = pin.getFrameJacobian(model, data, fa, pin.LOCAL)
        aMo = data.oMf[fa].actInv(data.oMf[fo])
        Jo = aMo.action @ pin.getFrameJacobian(model, data, fo, pin.LOCAL)
        rows.append(Jo - Ja)
    G = np.vstack(rows)
    _, sv, Vt = np.linalg.svd(G)
    rank = int(np.sum(sv > 1e-9 * sv[0]))
    return Vt[rank:].T.copy()


class _Loop:
    """One control period of the closed loop (:meth:`mobicoop.sim.loop.ControlLoop.period_at`,
    ideal sensors, the simulator's actuators) from a state (q, v, force-servo integral,
    grasp wrenches of the last physics step)."""

    def __init__(self, sim, controller, rate_hz: float):
        from ..controllers.base import controller_info
        from ..controllers.distribution import as_distribution
        from ..model.actuators import Actuators
        from ..sim.loop import ControlLoop
        from ..sim.sensors import FTSensors

        self.sim, self.ctrl = sim, controller
        self.system = sim.system
        n_sub, dt = sim.control_steps(rate_hz)
        self.period = 1.0 / rate_hz
        controller.reset(self.system, self.period)
        dist = as_distribution(controller_info(controller)["internal_wrench_definition"])
        act = Actuators(self.system, sim.actuator_spec)
        self.loop = ControlLoop(sim, controller, act, self.period, n_sub, dt, dist)
        self.sensors = FTSensors(self.system.n_arms)

    def rest(self, q, v) -> np.ndarray:
        """The grasp wrenches (L, 6) at (q, v) under the controller's dry command
        (:meth:`~mobicoop.sim.loop.ControlLoop.rest`); the controller is reset after it."""
        _, fail, f = self.loop.rest(q, v)
        if fail:
            raise SimulationError(f"the rest command at the frozen pose failed: {fail}")
        self.ctrl.reset(self.system, self.period)
        return f

    def __call__(self, q, v, integral, f_h):
        sv = self.ctrl.force_servo
        if type(sv) is not InternalWrenchServo:
            raise ConfigurationError(
                f"the one-period map covers the report's internal-wrench servo (InternalWrenchServo); "
                f"this controller's is {type(sv).__name__}, whose state it cannot set"
            )
        held = [k for k, st in self.ctrl.stages.items() if callable(getattr(st, "reset", None))]
        if held:
            raise ConfigurationError(
                f"the one-period map sets the controller's state, and its {', '.join(held)} stage "
                "holds state of its own (it has reset()): give a memoryless stage (no reset) to map it"
            )
        sv.integral[:] = integral
        sv.first = False
        p = self.loop.period_at(0.0, q, v, np.ascontiguousarray(f_h, dtype=float), self.sensors)
        if p.reason:
            raise SimulationError(f"the one-period map at the frozen pose failed: {p.reason}")
        return p.q, p.v, np.array(sv.integral, float), np.array(p.f_true, float)


def equilibrium(
    system,
    trajectory,
    t_s: float,
    make_controller,
    *,
    settle_s: float = 1.5,
    settle_rate_hz: float = 1000.0,
    max_step: float = 1e-3,
) -> FrozenPose:
    """The closed-loop equilibrium at the frozen pose of ``trajectory`` at ``t_s`` [s]:
    IK at the pose, then ``settle_s`` [s] of closed loop at ``settle_rate_hz`` holding it.

    Args:
        make_controller: (system, trajectory) -> controller (:func:`controller_factory`).
    """
    from ..model.reachability import ik_along
    from ..sim.simulator import Simulator

    frozen = FrozenTrajectory(trajectory, t_s)
    _, qs = ik_along(system, frozen, step=1.0)
    sim = Simulator(system, max_step=max_step)
    q, v = sim.project_state(np.array(qs[-1], float), np.zeros(system.nv))
    ctrl = make_controller(system, frozen)
    loop = _Loop(sim, ctrl, settle_rate_hz)
    f = loop.rest(q, v)  # sensor readings at the first instant: the wrenches under the dry command
    integral = np.array(ctrl.force_servo.integral, float)
    residual = math.inf
    n = max(2, int(round(settle_s * settle_rate_hz)))
    for k in range(n):
        q1, v, integral, f = loop(q, v, integral, f)
        if k == n - 1:
            residual = float(np.linalg.norm(pin.difference(system.model, q, q1)))
        q = q1
    return FrozenPose(float(t_s), q, v, integral, f, residual, _tangent_basis(system, q), system, frozen)


def closed_loop_jacobian(
    pose: FrozenPose,
    make_controller,
    rate_hz: float,
    *,
    eps: Sequence[float] = (1e-6, 1e-5, 1e-5, 1e-3),
    max_step: float = 1e-3,
) -> np.ndarray:
    """A (n x n): the Jacobian of the one-period map at ``pose`` and ``rate_hz`` by central
    differences (module docstring); ``eps`` = steps for (q [rad|m], v [rad/s|m/s],
    I [N s], f [N])."""
    from ..sim.simulator import Simulator

    system = pose.system
    assert system is not None, "a FrozenPose of frozen_pose carries its system"
    model = system.model
    sim = Simulator(system, max_step=max_step)
    ctrl = make_controller(system, pose.trajectory)
    loop = _Loop(sim, ctrl, rate_hz)
    Z = pose.Z
    m = Z.shape[1]
    nI = len(pose.integral)
    nf = pose.f_h.size
    n = 2 * m + nI + nf

    def perturbed(j, h):
        q, v, integral, f = pose.q, pose.v.copy(), pose.integral.copy(), pose.f_h.copy()
        if j < m:
            q = pin.integrate(model, q, h * eps[0] * Z[:, j])
        elif j < 2 * m:
            v = v + h * eps[1] * Z[:, j - m]
        elif j < 2 * m + nI:
            integral[j - 2 * m] += h * eps[2]
        else:
            f.reshape(-1)[j - 2 * m - nI] += h * eps[3]
        q, v = sim.project_state(q, v)
        return loop(q, v, integral, f)

    def scale(j):
        return eps[0] if j < m else eps[1] if j < 2 * m else eps[2] if j < 2 * m + nI else eps[3]

    A = np.empty((n, n))
    for j in range(n):
        qp, vp, ip, fp = perturbed(j, 1.0)
        qm, vm, im, fm = perturbed(j, -1.0)
        col = np.concatenate(
            [Z.T @ pin.difference(model, qm, qp), Z.T @ (vp - vm), ip - im, (fp - fm).reshape(-1)]
        )
        A[:, j] = col / (2.0 * scale(j))
    # express every state in units of its step so that A is well balanced (similarity)
    s = np.array([scale(j) for j in range(n)])
    return A * (1.0 / s)[:, None] * s[None, :]


@dataclass(frozen=True)
class PoleReport:
    """The poles of one closed-loop map.

    Attributes:
        rate_hz: Control rate [Hz]. spectral_radius: max |z| [-].
        zeta_min: Smallest damping ratio over the poles [-].
        dominant: The poles (complex) of the smallest damping ratio (up to 4, with |z|).
        ok: spectral_radius < 1 and zeta_min >= ZETA_MIN.
        bounded: spectral_radius < 1 alone (the sampled loop's stability boundary).
    """

    rate_hz: float
    spectral_radius: float
    zeta_min: float
    dominant: tuple
    ok: bool
    bounded: bool = False


def _zeta(z: complex, T: float) -> float:
    if abs(z) < 1e-12:
        return 1.0
    s = np.log(complex(z)) / T
    if abs(s) == 0:
        return 0.0
    return float(-s.real / abs(s))


def poles(A: np.ndarray, rate_hz: float, zeta_min: float = ZETA_MIN) -> PoleReport:
    """Spectral radius, damping ratios and the dominant poles of A at ``rate_hz``."""
    T = 1.0 / rate_hz
    z = np.linalg.eigvals(A)
    zs = np.array([_zeta(x, T) for x in z])
    order = np.argsort(zs)
    rho = float(np.max(np.abs(z)))
    dom = tuple((complex(z[i]), float(abs(z[i])), float(zs[i])) for i in order[:4])
    zmin = float(zs[order[0]])
    return PoleReport(float(rate_hz), rho, zmin, dom, bool(rho < 1.0 and zmin >= zeta_min), bool(rho < 1.0))


def pose_min_rate(
    pose: FrozenPose,
    make_controller,
    rate_range: tuple[float, float] = (10.0, 1000.0),
    rel_resolution: float = 0.01,
    zeta_min: float = ZETA_MIN,
    max_step: float = 1e-3,
) -> dict:
    """The lowest ok rate [Hz] of one frozen pose by bisection over the rate, and apart
    from it the spectral-radius boundary (rho < 1 alone).

    Returns a dict: ``min_rate_hz`` (the ok end of the final bracket of "rho < 1 and
    every zeta >= zeta_min", None when even the top of the range is not ok; the bottom of
    the range when it is already ok), ``not_ok_rate_hz`` (the other end),
    ``rho_min_rate_hz`` / ``rho_not_ok_rate_hz`` (the same for rho < 1 alone, searched
    below the ok end: a damped pose is bounded), ``zeta_min_at_min_rate`` (the damping
    margin at ``min_rate_hz``), ``evaluated`` (a list of PoleReport summaries).
    """
    lo0, hi0 = float(rate_range[0]), float(rate_range[1])
    evaluated = []
    reports: dict[float, PoleReport] = {}

    def report(r):
        if r not in reports:
            rep = poles(closed_loop_jacobian(pose, make_controller, r, max_step=max_step), r, zeta_min)
            reports[r] = rep
            evaluated.append(
                {
                    "rate_hz": r,
                    "spectral_radius": rep.spectral_radius,
                    "zeta_min": rep.zeta_min,
                    "ok": rep.ok,
                    "bounded": rep.bounded,
                    "dominant": [[p.real, p.imag] for p, _, _ in rep.dominant[:2]],
                }
            )
        return reports[r]

    def bisect(test, lo, hi):
        """(lowest passing end, failing end) of [lo, hi]; (None, hi) if hi fails."""
        if not test(report(hi)):
            return None, hi
        if test(report(lo)):
            return lo, None
        while hi - lo > rel_resolution * hi:
            mid = math.sqrt(lo * hi)
            if test(report(mid)):
                hi = mid
            else:
                lo = mid
        return hi, lo

    ok_rate, not_ok = bisect(lambda rep: rep.ok, lo0, hi0)
    # rho < 1 alone: bracketed by the rates already evaluated (an ok rate is bounded)
    seen_bounded = [r for r, rep in reports.items() if rep.bounded]
    seen_not = [r for r, rep in reports.items() if not rep.bounded]
    hi1 = min(seen_bounded) if seen_bounded else hi0
    lo1 = max([r for r in seen_not if r < hi1], default=lo0)
    rho_rate, rho_not = bisect(lambda rep: rep.bounded, lo1, hi1)
    return {
        "t_s": pose.t_s,
        "rate_range": [lo0, hi0],
        "min_rate_hz": ok_rate,
        "not_ok_rate_hz": not_ok,
        "rho_min_rate_hz": rho_rate,
        "rho_not_ok_rate_hz": rho_not,
        "zeta_min_at_min_rate": reports[ok_rate].zeta_min if ok_rate is not None else None,
        "evaluated": evaluated,
    }


def predicted_min_rate(
    controller: str,
    *,
    system=None,
    trajectory=None,
    inertia_error: float = 0.3,
    seed: int = 0,
    speed: float = 1.0,
    times_s: Sequence[float] | None = None,
    n_poses: int = 11,
    refine: int = 2,
    rate_range: tuple[float, float] = (10.0, 1000.0),
    rel_resolution: float = 0.01,
    kinematic_model_error: bool = True,
    make_controller=None,
    settle_s: float = 1.5,
    gains=None,
    load_distribution: str = "equal",
    kinematic_gains: str = "fixed",
) -> dict:
    """The predicted lowest "ok" control rate [Hz] of ``controller`` along a trajectory.

    Frozen poses at ``times_s`` (default: ``n_poses`` evenly spread over the trajectory
    at ``speed``), then ``refine`` rounds of two more poses halfway to the neighbours of
    the worst one. Model error: :func:`mobicoop.model.model_errors.perturbed_model` at
    ``inertia_error`` and ``seed``. The controller is the run's own
    (:func:`controller_factory`: ``gains``, ``load_distribution``, ``kinematic_gains``)
    unless ``make_controller`` is given.

    Returns a dict: ``min_rate_hz`` (max over the poses of the lowest rate with rho < 1
    and every pole's zeta >= ZETA_MIN; None when a pose is not ok at the top of the
    range), ``worst_t_s``; apart from it the spectral-radius boundary
    ``rho_min_rate_hz`` (rho < 1 alone, max over the poses) with ``rho_worst_t_s``, and
    ``zeta_min_at_min_rate`` (the damping margin at the worst pose's ok rate);
    ``poses`` (per pose: t_s, both rates, the evaluated rates) and the conditions.
    """
    from ..model.model_errors import perturbed_model
    from ..scenario import default_system, make_trajectory

    system = system or default_system()
    traj = trajectory if trajectory is not None else make_trajectory(system, None, speed)
    custom = make_controller is not None
    if make_controller is None:
        model = perturbed_model(system, inertia_error, seed)[0] if inertia_error > 0 else None
        make_controller = controller_factory(
            controller,
            model,
            kinematic_model_error,
            gains=gains,
            load_distribution=load_distribution,
            kinematic_gains=kinematic_gains,
        )
    if times_s is None:
        times_s = list(np.linspace(0.0, traj.duration, n_poses))
    results: dict[float, dict] = {}

    def at(t):
        t = float(t)
        if t not in results:
            pose = equilibrium(system, traj, t, make_controller, settle_s=settle_s)
            r = pose_min_rate(pose, make_controller, rate_range, rel_resolution)
            r["settle_residual"] = pose.residual
            results[t] = r
        return results[t]

    for t in times_s:
        at(t)

    def key(t, name="min_rate_hz"):
        r = results[t][name]
        return math.inf if r is None else r

    ts = sorted(results)
    spacing = (ts[-1] - ts[0]) / max(1, len(ts) - 1) if len(ts) > 1 else 0.0
    for _ in range(refine if len(ts) > 1 else 0):
        worst = max(ts, key=key)
        spacing /= 2
        for t in (worst - spacing, worst + spacing):
            if ts[0] <= t <= ts[-1]:
                at(t)
        ts = sorted(results)
    worst = max(ts, key=key)
    rho_worst = max(ts, key=lambda t: key(t, "rho_min_rate_hz"))
    rates = [results[t]["min_rate_hz"] for t in ts]
    rho_rates = [results[t]["rho_min_rate_hz"] for t in ts]
    return {
        "controller": controller,
        "inertia_error": inertia_error,
        "seed": seed,
        "speed": speed,
        "controller_built": "given make_controller" if custom else "the run's (controller_factory)",
        "load_distribution": None if custom else load_distribution,
        "gains": None if custom else (gains.as_dict() if hasattr(gains, "as_dict") else gains),
        "kinematic_gains": None if custom else kinematic_gains,
        "zeta_min": ZETA_MIN,
        "criterion": f"rho < 1 and every pole zeta >= {ZETA_MIN}",
        "min_rate_hz": None if any(r is None for r in rates) else max(rates),
        "worst_t_s": worst,
        "rho_criterion": "rho < 1 (the spectral-radius boundary, no damping margin)",
        "rho_min_rate_hz": None if any(r is None for r in rho_rates) else max(rho_rates),
        "rho_worst_t_s": rho_worst,
        "zeta_min_at_min_rate": results[worst]["zeta_min_at_min_rate"],
        "poses": [results[t] for t in ts],
    }
