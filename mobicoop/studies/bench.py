"""Speed benchmark: controllers, physics step, paper scenario, scaling in L, MuJoCo.

:func:`run_bench` measures, with ``time.perf_counter``, the median over repeated batches
(one untimed warm-up batch first) of the following. Calls compared with each other are
timed round-robin, one batch of each per round (the L = 2 controllers, physics step,
floor and ``constraintDynamics``; all sizes of the scaling together; the parts of the
step breakdown), so that a slow spell of a shared host falls on all of them alike:

* ``floor_us``: the bare Pinocchio calls any dynamic controller needs per cycle, L = 2:
  ``crba``, ``nonLinearEffects``, ``computeJointJacobians`` + the L grasp frame Jacobians,
  ``forwardKinematics`` with zero acceleration + ``getFrameClassicalAcceleration`` of
  each grasp;
* ``dynamic_controller_us``, ``kinematic_controller_us``, ``pinv_controller_us``: one
  ``compute(measurement)`` call, L = 2, at a state of the paper run (the measurement built
  the way the simulator builds it, with the true grasp wrenches);
* ``constraint_dynamics_us``: bare ``pin.constraintDynamics`` with the grasp loops of
  :func:`mobicoop.sim.physics.constraint_models` (the simulator's proximal settings);
* ``physics_step_us``: one full simulator physics step, ``Simulator.step(...,
  wrenches=True)``: constrained dynamics, the grasp wrenches the F/T sensors read,
  semi-implicit Euler and the loop projection, from a state on the manifold (the sensor
  model itself, frames, bias and noise, runs once per control instant, in
  ``Simulator.measure``);
* ``compliant_physics_step_us``: that step of the compliant plant (default pads, same state,
  torques and rounds); ``compliant_physics_ratio`` = it / ``physics_step_us`` (target <= 1);
* ``paper_scenario_wall_s``: wall time of one ``run_scenario()`` call (dynamic
  controller, paper scenario, 1 kHz, end to end: trajectory check, 0.2 s settling
  pre-roll and the run), the median of five after one untimed warm-up run (the first
  call of a process loads the compiled kernels, ~0.3 s; a fresh install compiles them
  once, ~25 s); ``real_time_factor`` = simulated (logged) time / that wall time;
* ``scaling_*_us``: the same per-call timings for L = 1, 2, 4, 8 PUMA 560 arms
  (``load_system("puma560", L)``, the paper motion with a zero internal wrench of size
  6(L-1), at the initial configuration q0, at rest), and
  ``scaling_constraint_dynamics_us`` of the bare ``constraintDynamics`` there (the
  physics step's largest part: its own t(8)/t(2) is what the step's tends to);
* ``mujoco_step_us``: one ``mj_step`` of the L = 2 system exported by
  :func:`mobicoop.model.mjcf.export_mjcf` (1 ms step, Euler, welds with solref = (2 x step, 1),
  the stiffest MuJoCo recommends),
  replaying open loop the torques logged in the paper run (one logged sample per 1 ms
  step, platform forces rotated by the current yaw) from the run's first logged state;
  ``mujoco_grasp_gap_max``: the largest weld violation (site translation [m] or rotation
  angle [rad]) over that replay; ``grasp_gap_max``: ours, from the paper run.

``tiny=True`` (smoke test) shortens the paper run to 0.5 s and the repetitions, and adds
``"tiny": true``. Timings depend on the machine: ``machine`` records it.
"""

from __future__ import annotations

import math
import os
import platform as _platform
import statistics
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any, cast

import numpy as np
import pinocchio as pin

from ..controllers.dynamic import DynamicHybridController
from ..controllers.gains import DynamicGains, KinematicGains
from ..controllers.kinematic import KinematicHybridController
from ..controllers.pinv import PseudoInverseController
from ..model.system import System, load_system
from ..model.trajectory import load_trajectory, paper_scenario_path, parse_trajectory
from ..outputs import check_writable
from ..record.results import write_json_atomic
from ..scenario import default_system, make_trajectory, run_scenario
from ..sim.compliance import CompliantSimulator
from ..sim.simulator import Simulator, constraint_datas, constraint_models

__all__ = ["run_bench", "BENCH_KEYS", "SCALING_SIZES", "format_table", "main_bench"]

SCALING_SIZES = (1, 2, 4, 8)

BENCH_KEYS = (
    "floor_us",
    "dynamic_controller_us",
    "kinematic_controller_us",
    "pinv_controller_us",
    "constraint_dynamics_us",
    "physics_step_us",
    "compliant_physics_step_us",
    "compliant_physics_ratio",
    "paper_scenario_wall_s",
    "real_time_factor",
    "scaling_dynamic_us",
    "scaling_kinematic_us",
    "scaling_pinv_us",
    "scaling_physics_us",
    "scaling_constraint_dynamics_us",
    "mujoco_step_us",
    "mujoco_grasp_gap_max",
    "grasp_gap_max",
    "step_breakdown_us",
    "distribution_us",
    "machine",
)

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


# ----------------------------------------------------------------------------- timing
def _medians_us(fns: dict, repeat: int, batch_s: float) -> dict[str, float]:
    """Median over ``repeat`` rounds of the per-call time [us] of each ``fns[name]()``.

    The functions are timed round-robin, one batch of each per round, so that a slow
    spell of the machine (a shared host) falls on all of them alike and their ratios
    hold. One first call and one warm-up batch each are run and discarded; each batch size
    is chosen from the warm-up so that a batch lasts about ``batch_s``."""
    inner = {}
    for name, fn in fns.items():
        fn()  # a first call may load or compile kernels: not part of the estimate
        t0 = time.perf_counter()
        n_warm = 0
        while n_warm < 3 or time.perf_counter() - t0 < 0.2 * batch_s:
            fn()
            n_warm += 1
        est = (time.perf_counter() - t0) / n_warm
        inner[name] = max(1, int(batch_s / max(est, 1e-9)))
    times: dict[str, list[float]] = {name: [] for name in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            n = inner[name]
            t0 = time.perf_counter()
            for _ in range(n):
                fn()
            times[name].append((time.perf_counter() - t0) / n)
    return {name: 1e6 * statistics.median(ts) for name, ts in times.items()}


def _median_us(fn, repeat: int, batch_s: float) -> float:
    """:func:`_medians_us` of one function."""
    return _medians_us({"fn": fn}, repeat, batch_s)["fn"]


# ----------------------------------------------------------------------------- pieces
def floor_call(system: System, model: pin.Model, data: pin.Data):
    """The bare per-cycle Pinocchio work of a dynamic controller, as a closure over (q, v)."""
    ids = system.arm_grasp_ids
    a0 = np.zeros(model.nv)

    def run(q, v):
        pin.crba(model, data, q)
        pin.nonLinearEffects(model, data, q, v)
        pin.computeJointJacobians(model, data, q)
        for f in ids:
            pin.getFrameJacobian(model, data, f, _LWA)
        pin.forwardKinematics(model, data, q, v, a0)
        for f in ids:
            pin.getFrameClassicalAcceleration(model, data, f, _LWA)

    return run


def _trajectory_for(system: System):
    """The paper motion for any L: internal wrench zero of size 6(L-1), not IK-checked
    except for the shipped L = 2 (where it is the paper scenario itself)."""
    if system.n_arms == 2:
        return make_trajectory(system, load_trajectory(paper_scenario_path(), 6), check=False)
    import json

    data = json.loads(paper_scenario_path().read_text())
    data["internal_wrench"] = [0.0] * (6 * (system.n_arms - 1))
    return make_trajectory(system, parse_trajectory(data, 6 * (system.n_arms - 1)), check=False)


def _controllers(system: System, traj):
    return {
        "dynamic": DynamicHybridController(system, traj, DynamicGains()),
        "kinematic": KinematicHybridController(system, traj, KinematicGains()),
        "pinv": PseudoInverseController(system, traj, DynamicGains()),
    }


def _physics_step(sim: Simulator, dt: float):
    def step(q, v, tau):  # with the grasp wrenches the F/T sensors read; the run loop's path
        return sim._step(q, v, tau, dt, wrenches=True)

    return step


def _step_breakdown(system: System, result, k: int, repeat, batch_s) -> dict:
    """Where one control step's time goes [us], at sample k of the paper run (1 kHz, one
    physics step per period): the measurement (sensors, grasp gaps), the dynamic
    controller, the constrained dynamics with the grasp wrenches, the integration with the
    loop projection, the tracking errors and the log row; ``sum`` of the parts and
    ``loop`` (the whole control step as the run loop does it)."""
    from ..sim.loop import ControlLoop
    from ..sim.runlog import RunLog
    from ..sim.sensors import FTSensors

    q, v, t = result.q[k].copy(), result.v[k].copy(), float(result.t[k])
    tau = result.tau[k].copy()
    sim = Simulator(system)
    traj = _trajectory_for(system)
    ctrl = DynamicHybridController(system, traj, DynamicGains())
    ctrl.reset(system, 1e-3)
    sensors = FTSensors(system.n_arms)
    a, f = sim.dynamics(q, v, tau)
    meas, gap = sim._sense(t, q, v, f, sensors)
    cmd = ctrl.compute(meas)
    loop = ControlLoop(sim, ctrl, sim_actuators(sim, system), 1e-3, 1, 1e-3, ctrl.distribution)
    tau_act = tau[system.v_robot].copy()
    log = RunLog(4, system.nq, system.nv, system.nv_robot, system.n_arms)
    errors, internal = loop.errors(q, f, cmd.desired)
    q1 = pin.integrate(system.model, q, 1e-3 * (v + 1e-3 * a))
    v1 = v + 1e-3 * a
    parts = {
        "measurement": lambda: sim._sense(t, q, v, f, sensors),
        "controller": lambda: ctrl.compute(meas),
        "dynamics": lambda: loop.plant(q, v, tau_act),
        "projection": lambda: sim._project(q1, v1, 1e-6),
        "errors": lambda: loop.errors(q, f, cmd.desired),
        "log": lambda: log.record(
            1,
            t=t,
            q=q,
            v=v,
            a=a,
            tau=tau,
            tau_commanded=cmd.tau,
            tau_actuator=cmd.tau,
            f_true=f,
            f_meas=meas.f_h,
            gap=gap,
            desired=cmd.desired,
            errors=errors,
            internal=internal,
        ),
    }
    out = _medians_us(parts, repeat, batch_s)
    out["sum"] = sum(out.values())
    n = len(result.t)
    out["loop"] = 1e6 * result.wall_time_s / max(n, 1)
    return out


def sim_actuators(sim: Simulator, system: System):
    from ..model.actuators import Actuators

    return Actuators(system, sim.actuator_spec)


def _distribution_costs(system: System, result, k: int, repeat, batch_s) -> dict:
    """What each load distribution's split costs in one control cycle [us], L = 2, at
    sample k of the paper run: the compiled split for equal, min-norm and non-squeezing;
    for qp the torque-aware call with no limit active (its fast path) and with the PUMA's
    joint-5 limit tightened until it is active (a proxsuite solve)."""
    from ..kernels.distribution import distribution_code, split
    from ..kernels.torque_aware import TorqueAwareSplit
    from ..model.actuators import effort_limits
    from ..model.state import compute_state

    q, v = result.q[k].copy(), result.v[k].copy()
    st = compute_state(system, system.model, system.model.createData(), q, v)
    s = np.ascontiguousarray(st.s)
    f_b = np.array([0.0, 0.0, 98.1, 0.0, 0.0, 0.0])
    u = np.zeros(6 * (system.n_arms - 1))
    out = {}
    for name in ("equal", "min-norm", "non-squeezing"):
        c = distribution_code(name)
        out[name] = _median_us(lambda c=c: split(c, f_b, u, s), repeat, batch_s)
    lim = effort_limits(system)
    tau_m = np.zeros(system.nv_robot)
    J = np.ascontiguousarray(st.J)
    qp = TorqueAwareSplit()
    out["qp"] = _median_us(lambda: qp(f_b, u, s, J, tau_m, lim), repeat, batch_s)
    f_ref = split(distribution_code("non-squeezing"), f_b, u, s)
    tight = lim.copy()
    tight[7] = 0.9 * abs(J.T @ f_ref)[7]  # arm 1, joint 5 below its need: a limit active
    qp2 = TorqueAwareSplit()
    out["qp_limit_active"] = _median_us(lambda: qp2(f_b, u, s, J, tau_m, tight), repeat, batch_s)
    return out


def _size_timings(system: System, q, v, t, repeat, batch_s, tau_full=None, extra=None) -> dict:
    """Per-call times [us] of the three controllers and the physics step at (q, v), and
    of the ``extra`` named calls, timed round-robin (:func:`_medians_us`)."""
    return _medians_us({**_size_calls(system, q, v, t, tau_full), **(extra or {})}, repeat, batch_s)


def _bare_constraint_dynamics(system: System, q, v, tau):
    """A closure: bare ``pin.constraintDynamics`` at (q, v, tau) with the grasp loops of
    :func:`mobicoop.sim.physics.constraint_models` and the simulator's proximal settings."""
    model = system.model
    cms = constraint_models(system)
    cds = constraint_datas(cms)
    data = model.createData()
    pin.initConstraintDynamics(model, data, cms, cds)
    prox = pin.ProximalSettings(1e-12, 0.0, 1)
    return lambda: pin.constraintDynamics(model, data, q, v, tau, cms, cds, prox)


def _size_calls(system: System, q, v, t, tau_full=None) -> dict:
    """The calls :func:`_size_timings` times: each controller's ``compute`` and the physics
    step at (q, v), as closures."""
    traj = _trajectory_for(system)
    sim = Simulator(system)
    ctrls = _controllers(system, traj)
    vr = system.v_robot
    if tau_full is None:  # the dynamic controller's torque at rest, wrenches from it
        tau_full = np.zeros(system.nv)
        dry = sim.measure(t, q, v, np.zeros((system.n_arms, 6)))
        tau_full[vr] = ctrls["dynamic"].compute(dry).tau
        ctrls["dynamic"].reset(system, 1e-3)
    _, f_h = sim.dynamics(q, v, tau_full)
    meas = sim.measure(t, q, v, f_h)
    calls: dict[str, Callable[[], Any]] = {}
    for name, c in ctrls.items():
        c.reset(system, 1e-3)
        calls[name] = partial(c.compute, meas)
    step = _physics_step(sim, 1e-3)
    calls["physics"] = partial(step, q, v, tau_full)
    return calls


def _mujoco_replay(
    system: System, result, timestep: float, solref: tuple[float, float]
) -> tuple[float, float, float]:
    """(median mj_step [us], max weld gap, max object position drift from our run [m])
    replaying ``result.tau`` open loop in MuJoCo."""
    from ..model import mjcf

    mujoco = mjcf.import_mujoco()
    m, d = mjcf.load_mujoco(system, timestep=timestep, weld_solref=solref)
    layout = mjcf.mjcf_layout(system)
    ids = mjcf.weld_site_ids(system, m)
    q0, v0 = result.q[0], result.v[0]
    d.qpos[:] = mjcf.qpos_from_pinocchio(system, q0, layout)
    d.qvel[:] = mjcf.qvel_from_pinocchio(system, q0, v0, layout)
    mujoco.mj_forward(m, d)
    gap = float(np.max(mjcf.weld_gaps(system, m, d, ids)))
    vp = system.v_platform
    yaw_adr = [adr for kind, _, _, adr in layout.joints if kind == "planar"][0] + 2
    times = []
    drift = 0.0
    qo = system.q_object
    for k, tau in enumerate(result.tau):
        # Pinocchio's platform forces act along the platform's axes: rotate by the yaw.
        frc = np.array(tau, float)
        th = d.qpos[yaw_adr]
        c, s = math.cos(th), math.sin(th)
        fx, fy = frc[vp.start], frc[vp.start + 1]
        frc[vp.start], frc[vp.start + 1] = c * fx - s * fy, s * fx + c * fy
        d.qfrc_applied[:] = frc  # object rows are zero: no object rotation needed
        t0 = time.perf_counter()
        mujoco.mj_step(m, d)
        times.append(time.perf_counter() - t0)
        gap = max(gap, float(np.max(mjcf.weld_gaps(system, m, d, ids))))
        if k + 1 < len(result.q):
            drift = max(drift, float(np.linalg.norm(d.qpos[:3] - result.q[k + 1][qo][:3])))
    mujoco.mj_forward(m, d)  # the state after the last step
    gap = max(gap, float(np.max(mjcf.weld_gaps(system, m, d, ids))))
    if not np.all(np.isfinite(d.qpos)):
        gap = math.inf
    warm = min(10, len(times) // 10)
    return 1e6 * statistics.median(times[warm:]), gap, drift


def _machine() -> dict:
    out = {
        "platform": _platform.platform(),
        "machine": _platform.machine(),
        "processor": _platform.processor(),
        "cpu_count": os.cpu_count(),
        "python": sys.version.split()[0],
        "pin": pin.__version__,
        "numpy": np.__version__,
    }
    import numba

    out["numba"] = numba.__version__
    try:
        import mujoco

        out["mujoco"] = mujoco.__version__
    except ImportError:
        out["mujoco"] = None
    return out


# ----------------------------------------------------------------------------- bench
def run_bench(
    json_path: str | os.PathLike,
    tiny: bool = False,
    *,
    verbose: bool = True,
    mujoco_solref: tuple[float, float] | None = None,
) -> dict:
    """Run the benchmark, write it to ``json_path`` (atomically) and return the dict.

    Args:
        json_path: Output JSON file (its folder must exist).
        tiny: Smoke-test mode: a 0.5 s paper run and few repetitions (adds ``"tiny": true``).
        verbose: Print progress and the table.
        mujoco_solref: Weld (timeconst [s], damping ratio) for the MuJoCo replay; default
            (2 x step, 1), the stiffest MuJoCo recommends at that step (its own default,
            (0.02, 1), gives about 10x larger gaps).
    """
    json_path = check_writable(Path(json_path))
    repeat, batch_s = (5, 0.004) if tiny else (21, 0.03)

    def say(msg):
        if verbose:
            print(msg, flush=True)

    system = default_system()
    out: dict = {}

    # Paper run (also provides the states and the torques used below).
    say("paper scenario run ...")
    kw: dict[str, Any] = {"duration_s": 0.5} if tiny else {}
    # one untimed warm-up run (loads the compiled kernels from numba's cache, or
    # compiles them on a fresh install), then the median of timed runs
    result = run_scenario(controller="dynamic", rate_hz=1000.0, system=system, **kw)
    walls = []
    for _ in range(1 if tiny else 5):  # five: a 1 s run is exposed to the host's slow spells
        t0 = time.perf_counter()
        result = run_scenario(controller="dynamic", rate_hz=1000.0, system=system, **kw)
        walls.append(time.perf_counter() - t0)
    wall = statistics.median(walls)
    if not result.stable:
        raise RuntimeError(f"the paper run is unstable: {result.reason}")
    out["paper_scenario_wall_s"] = wall
    out["real_time_factor"] = result.sim_time_s / wall
    out["grasp_gap_max"] = float(result.metrics()["grasp_gap_max"])

    # L = 2 micro-benchmarks at a mid-run state.
    say("L = 2 micro-benchmarks ...")
    k = len(result.t) // 2
    q, v, t = result.q[k].copy(), result.v[k].copy(), float(result.t[k])
    tau_k = result.tau[k].copy()
    model = system.model
    data = model.createData()
    floor = floor_call(system, model, data)
    # the floor and bare constraintDynamics timed in the same rounds as the calls they
    # are the references of (the controllers, the physics step)
    two = _size_timings(
        system,
        q,
        v,
        t,
        repeat,
        batch_s,
        tau_full=tau_k,
        extra={
            "floor": lambda: floor(q, v),
            "constraint_dynamics": _bare_constraint_dynamics(system, q, v, tau_k),
            "compliant_physics": partial(_physics_step(CompliantSimulator(system), 1e-3), q, v, tau_k),
        },
    )
    out["floor_us"] = two["floor"]
    out["constraint_dynamics_us"] = two["constraint_dynamics"]
    out["dynamic_controller_us"] = two["dynamic"]
    out["kinematic_controller_us"] = two["kinematic"]
    out["pinv_controller_us"] = two["pinv"]
    out["physics_step_us"] = two["physics"]
    out["compliant_physics_step_us"] = two["compliant_physics"]
    out["compliant_physics_ratio"] = two["compliant_physics"] / two["physics"]

    # Scaling in L (at q0, at rest): every size's calls in the same rounds, so that the
    # ratios t(8)/t(2) hold on a shared host.
    say(f"scaling L = {', '.join(map(str, SCALING_SIZES))} ...")
    names = ("dynamic", "kinematic", "pinv", "physics", "constraint_dynamics")
    calls = {}
    for L in SCALING_SIZES:
        sysL = system if L == 2 else load_system("puma560", L)
        qL, vL = np.array(sysL.q0), np.zeros(sysL.nv)
        for name, fn in _size_calls(sysL, qL, vL, 0.0).items():
            calls[f"{name}/{L}"] = fn
        calls[f"constraint_dynamics/{L}"] = _bare_constraint_dynamics(sysL, qL, vL, np.zeros(sysL.nv))
    r = _medians_us(calls, repeat, batch_s)
    scaling = {name: {str(L): r[f"{name}/{L}"] for L in SCALING_SIZES} for name in names}
    for name, d in scaling.items():
        out[f"scaling_{name}_us"] = d

    # MuJoCo replay.
    say("MuJoCo replay ...")
    dt = float(result.metadata.get("physics_step_s", 1e-3))
    solref = cast(tuple[float, float], tuple(mujoco_solref)) if mujoco_solref is not None else (2 * dt, 1.0)
    out["mujoco_step_us"], out["mujoco_grasp_gap_max"], drift = _mujoco_replay(system, result, dt, solref)
    say(f"  MuJoCo replay (weld solref {solref}, open loop): object drifts up to {drift:.3g} m from our run")

    out["machine"] = _machine()
    if tiny:
        out["tiny"] = True
    say("step breakdown and distributions ...")
    out["step_breakdown_us"] = _step_breakdown(system, result, k, repeat, batch_s)
    out["distribution_us"] = _distribution_costs(system, result, k, repeat, batch_s)

    out = {key: out[key] for key in BENCH_KEYS + (("tiny",) if tiny else ())}
    write_json_atomic(json_path, out)
    if verbose:
        print(format_table(out))
    return out


def format_table(b: dict) -> str:
    """A readable table of a bench dict, with the target ratios."""
    f = b["floor_us"]
    lines = [
        "mobicoop bench" + ("  (TINY: 0.5 s paper run, few repeats)" if b.get("tiny") else ""),
        f"  machine: {b['machine']['platform']}, {b['machine']['cpu_count']} CPUs, "
        f"Python {b['machine']['python']}, pin {b['machine']['pin']}, "
        f"numpy {b['machine']['numpy']}, numba {b['machine'].get('numba')}, "
        f"mujoco {b['machine'].get('mujoco')}",
        "",
        f"  {'quantity (L = 2)':38s} {'value':>12s}   ratio / target",
    ]

    def row(name, val, unit, ratio=""):
        lines.append(f"  {name:38s} {val:12.2f} {unit:3s} {ratio}")

    row("floor (bare Pinocchio per cycle)", f, "us")
    row(
        "dynamic controller compute",
        b["dynamic_controller_us"],
        "us",
        f"{b['dynamic_controller_us'] / f:5.2f} x floor (target <= 6)",
    )
    row(
        "kinematic controller compute",
        b["kinematic_controller_us"],
        "us",
        f"{b['kinematic_controller_us'] / f:5.2f} x floor (target <= 4)",
    )
    row(
        "pinv controller compute",
        b["pinv_controller_us"],
        "us",
        f"{b['pinv_controller_us'] / b['dynamic_controller_us']:5.2f} x dynamic",
    )
    row("pin.constraintDynamics", b["constraint_dynamics_us"], "us")
    row(
        "physics step (dyn+wrench+Euler+proj)",
        b["physics_step_us"],
        "us",
        f"{b['physics_step_us'] / b['constraint_dynamics_us']:5.2f} x constraintDynamics (target <= 2.5)",
    )
    cr, cs = b["compliant_physics_ratio"], b["compliant_physics_step_us"]
    row("compliant physics step", cs, "us", f"{cr:5.2f} x the rigid step (target <= 1)")
    row(
        "MuJoCo mj_step",
        b["mujoco_step_us"],
        "us",
        f"ours {b['physics_step_us'] / b['mujoco_step_us']:5.2f} x MuJoCo (target <= 3)",
    )
    row("paper scenario wall time", b["paper_scenario_wall_s"], "s")
    row("real-time factor", b["real_time_factor"], "", "(target >= 20, goal 50)")
    gm, go = b["mujoco_grasp_gap_max"], b["grasp_gap_max"]
    lines.append(
        f"  {'grasp gap max: ours / MuJoCo':38s} {go:12.3g} / {gm:.3g}   "
        f"MuJoCo/ours = {gm / go if go > 0 else math.inf:.3g} (target >= 1000)"
    )
    lines += [
        "",
        f"  {'scaling [us]':20s}"
        + "".join(f"{'L=' + k:>11s}" for k in ("1", "2", "4", "8"))
        + "   t(8)/t(2) (target <= 4.5)",
    ]
    for name in ("dynamic", "kinematic", "pinv", "physics", "constraint_dynamics"):
        d = b[f"scaling_{name}_us"]
        lines.append(
            f"  {name:20s}"
            + "".join(f"{d[k]:11.1f}" for k in ("1", "2", "4", "8"))
            + f"   {d['8'] / d['2']:.2f}"
        )
    dyn, pv = b["scaling_dynamic_us"], b["scaling_pinv_us"]
    cheaper = all(dyn[k] < pv[k] for k in dyn)
    lines.append(f"  decomposition (dynamic) cheaper than pinv at every L: {'yes' if cheaper else 'NO'}")
    sb = b.get("step_breakdown_us")
    if sb:
        lines += ["", "  one control step at 1 kHz [us]: " + ", ".join(f"{k} {v:.1f}" for k, v in sb.items())]
    dist = b.get("distribution_us")
    if dist:
        lines += [
            "  load distribution per cycle [us] (target <= 30 added): "
            + ", ".join(f"{k} {v:.1f}" for k, v in dist.items())
        ]
    return "\n".join(lines)


def main_bench(argv: list[str] | None = None) -> int:
    """``python -m mobicoop.studies.bench --json PATH [--tiny]``."""
    import argparse

    p = argparse.ArgumentParser(prog="mobicoop bench", description=__doc__.splitlines()[0])
    p.add_argument("--json", required=True, help="output JSON file")
    p.add_argument("--tiny", action="store_true", help="smoke-test mode (0.5 s paper run)")
    args = p.parse_args(argv)
    run_bench(args.json, tiny=args.tiny)
    return 0


if __name__ == "__main__":
    raise SystemExit(main_bench())
