"""The one closed loop (mobicoop.sim.loop) against the loop body written out plainly with
the simulator's public pieces: the same arithmetic, so the logs agree bit for bit, on
rigid and compliant grasps, with the plant's imperfections active, several physics steps
per control period, a hold before t = 0 and a run that fails between control instants."""

from __future__ import annotations

import numpy as np
import pytest

from mobicoop.controllers import DynamicHybridController
from mobicoop.controllers.base import controller_info
from mobicoop.kernels.chains import compiled_tables, kinematic_tables
from mobicoop.kernels.distribution import distribution_code
from mobicoop.model.actuators import Actuators, ActuatorSpec
from mobicoop.model.grasp_model import GraspSpec
from mobicoop.scenario import make_trajectory
from mobicoop.sim.compliance import CompliantSimulator
from mobicoop.sim.loop import ControlLoop
from mobicoop.sim.runlog import StabilityBounds, first_violation, tracking_errors
from mobicoop.sim.sensors import FTSensors, FTSensorSpec
from mobicoop.sim.simulator import Simulator


def _errors(sim, q, f, d, dist):
    tables = compiled_tables(kinematic_tables(sim.system))
    return tracking_errors(
        q,
        f,
        np.asarray(d.object_position, float),
        np.ascontiguousarray(d.object_rotation, dtype=float),
        np.asarray(d.platform_pose, float),
        np.asarray(d.internal_wrench, float),
        tables,
        dist,
    )


def _judge(sim, q, a, f, d, dist):
    """The run's verdict on one physics step's start, from the public pieces."""
    if not np.isfinite(a).all():
        return "non-finite acceleration"
    gap = sim.grasp_errors(q).max(axis=0)
    return first_violation(_errors(sim, q, f, d, dist)[0], gap, sim.bounds)


def reference_run(sim, ctrl, duration_s, rate_hz, settle_periods=0):
    """The closed loop as the module docstring of mobicoop.sim.simulator states it:
    rest reading under a dry command; at each control instant sense, command, the
    actuators; then under the held actuator torque, per physics step: friction, dynamics,
    the checks, the step. Returns (logged rows, reason, failure time [s])."""
    system = sim.system
    L, nv, vr = system.n_arms, system.nv, system.v_robot
    n_sub, dt = sim.control_steps(rate_hz)
    period = 1.0 / rate_hz
    dist = distribution_code(controller_info(ctrl)["internal_wrench_definition"])
    act = Actuators(system, sim.actuator_spec)
    q, v = np.array(system.q0, float), np.zeros(nv)
    ctrl.reset(system, period)
    dry = ctrl.compute(sim.measure(0.0, q, v, np.zeros((L, 6))))
    tau = np.zeros(nv)
    tau[vr] = dry.tau
    _, f = sim.dynamics(q, v, tau)
    ctrl.reset(system, period)
    act.reset(dry.tau)
    sensors = FTSensors(L, sim.sensor_spec, period)
    rows = []
    for k in range(-settle_periods, round(duration_s * rate_hz)):
        t = max(k, 0) * period
        meas = sim.measure(t, q, v, f, sensors)
        cmd = ctrl.compute(meas)
        tau_act = act.apply(np.asarray(cmd.tau, float))
        for j in range(n_sub):
            fr = act.friction(v[vr])
            tau = np.zeros(nv)
            tau[vr] = tau_act if fr is None else tau_act - fr
            a, f = sim.dynamics(q, v, tau)
            if j == 0 and k >= 0:
                rows.append({"q": q, "v": v, "a": a, "tau": tau, "f_h": f, "f_h_measured": meas.f_h})
            bad = _judge(sim, q, a, f, cmd.desired, dist)
            if bad:
                where = "" if j == 0 else " (between control instants)"
                return rows, bad + where, t + j * dt
            q, v, _, _ = sim.step(q, v, tau, dt, a=a)
    return rows, "", None


def _controller(system, duration_s=0.1):
    return DynamicHybridController(system, make_trajectory(system, duration_s=duration_s))


def _agree(result, rows):
    assert len(result.t) == len(rows)
    for key in ("q", "v", "a", "tau", "f_h", "f_h_measured"):
        np.testing.assert_array_equal(result.arrays[key], np.array([r[key] for r in rows]), err_msg=key)


def _plant(system):
    return {
        "actuators": ActuatorSpec("saturate", friction=True, delay_steps=2),
        "sensors": FTSensorSpec(force_noise_N=0.5, seed=3),
    }


@pytest.mark.parametrize("physics", ["rigid", "compliant"])
def test_the_loop_equals_the_loop_body_written_out(system, physics):
    # 250 Hz: 4 physics steps per period, so the hold's steps are exercised
    kw = _plant(system)
    sim = (
        Simulator(system, **kw)
        if physics == "rigid"
        else CompliantSimulator(system, GraspSpec("compliant"), **kw)
    )
    result = sim.run(_controller(system), 0.06, rate_hz=250.0)
    assert result.stable, result.reason
    assert result.metadata["substeps"] == 4
    ref = _plant(system)
    sim_ref = (
        Simulator(system, **ref)
        if physics == "rigid"
        else CompliantSimulator(system, GraspSpec("compliant"), **ref)
    )
    rows, reason, _ = reference_run(sim_ref, _controller(system), 0.06, 250.0)
    assert reason == ""
    _agree(result, rows)
    # the imperfections acted: the delay held the rest command, friction moved tau off it
    assert not np.array_equal(result.arrays["tau"][3], result.arrays["tau_actuator"][3])


def test_the_hold_before_t0_is_the_same_loop(system):
    sim = Simulator(system, **_plant(system))
    result = sim.run(_controller(system), 0.04, rate_hz=250.0, settle_s=0.02)
    assert result.metadata["settled_s"] == pytest.approx(0.02)
    rows, reason, _ = reference_run(Simulator(system, **_plant(system)), _controller(system), 0.04, 250.0, 5)
    assert reason == ""
    _agree(result, rows)
    # the hold moved the state: the logged start is not the rest pose
    assert not np.array_equal(result.arrays["q"][0], system.q0)


def test_a_failure_between_control_instants_has_the_reference_reason_and_time(system):
    # a tight object-position bound breaks between two instants of a 100 Hz loop (10 steps)
    bounds = StabilityBounds(object_position_m=3e-7)
    result = Simulator(system, bounds=bounds).run(_controller(system), 0.1, rate_hz=100.0)
    rows, reason, when = reference_run(Simulator(system, bounds=bounds), _controller(system), 0.1, 100.0)
    assert not result.stable
    assert reason and "between control instants" in reason
    assert result.reason == reason
    assert result.fail_time_s == pytest.approx(when, abs=1e-12)
    _agree(result, rows)


def test_a_period_reports_the_controller_failure_without_logging(system):
    class Failing(DynamicHybridController):
        def compute(self, meas):
            raise np.linalg.LinAlgError("singular on purpose")

    sim = Simulator(system)
    ctrl = Failing(system, make_trajectory(system, duration_s=0.1))
    ctrl.reset(system, 1e-3)
    loop = ControlLoop(sim, ctrl, Actuators(system), 1e-3, 1, 1e-3, ctrl.distribution)
    q, v = np.array(system.q0, float), np.zeros(system.nv)
    p = loop.period_at(0.0, q, v, np.zeros((system.n_arms, 6)), FTSensors(system.n_arms))
    assert p.reason == "the controller failed: singular on purpose"
    assert not p.logged and p.errors is None and p.when_s == 0.0
    assert p.q is q and p.v is v


def test_the_analysis_equilibrium_runs_the_same_loop(system):
    # equilibrium(): IK at the frozen pose, then periods of the closed loop; here written
    # out with the public pieces (ideal sensors, the held torque over 4 physics steps)
    from mobicoop.model.reachability import ik_along
    from mobicoop.studies.analysis import FrozenTrajectory, equilibrium

    traj = make_trajectory(system)

    def make(s, tr):
        return DynamicHybridController(s, tr)

    pose = equilibrium(system, traj, 1.0, make, settle_s=0.02, settle_rate_hz=250.0)
    frozen = FrozenTrajectory(traj, 1.0)
    sim = Simulator(system)
    q, v = sim.project_state(np.array(ik_along(system, frozen, step=1.0)[1][-1], float), np.zeros(system.nv))
    ctrl = make(system, frozen)
    ctrl.reset(system, 4e-3)
    L, vr = system.n_arms, system.v_robot
    tau = np.zeros(system.nv)
    tau[vr] = ctrl.compute(sim.measure(0.0, q, v, np.zeros((L, 6)))).tau
    _, f = sim.dynamics(q, v, tau)
    ctrl.reset(system, 4e-3)
    integral = np.array(ctrl.force_servo.integral, float)
    for _ in range(5):
        ctrl.force_servo.integral[:] = integral
        ctrl.force_servo.first = False
        tau[vr] = ctrl.compute(sim.measure(0.0, q, v, f)).tau
        for _ in range(4):
            q, v, _, f = sim.step(q, v, tau, 1e-3, wrenches=True)
        integral = np.array(ctrl.force_servo.integral, float)
    for name, ours, ref in (
        ("q", pose.q, q),
        ("v", pose.v, v),
        ("I", pose.integral, integral),
        ("f", pose.f_h, f),
    ):
        np.testing.assert_array_equal(ours, ref, err_msg=name)
    assert np.any(pose.integral)  # the force servo acted


def test_without_desired_values_the_grasp_gap_is_still_checked_between_instants(system):
    # a limp controller (zero torque, no desired values) on compliant grasps: the arms sag,
    # the grasp springs stretch, and a 1e-6 m gap bound trips inside the first period
    from mobicoop.controllers.base import Command

    class Limp(DynamicHybridController):
        def compute(self, meas):
            return Command(np.zeros(system.nv_robot))

    def run(gap):
        sim = CompliantSimulator(system, GraspSpec("compliant"), bounds=StabilityBounds(grasp_gap=gap))
        return sim.run(Limp(system, make_trajectory(system, duration_s=0.1)), 0.02, rate_hz=100.0)

    free = run(1.0)
    assert free.stable and not free.has_desired
    assert 1e-6 < free.arrays["grasp_gap"][1].max()  # the sag a tight bound catches
    tight = run(1e-6)
    assert not tight.stable and len(tight.t) == 1
    assert tight.reason.startswith("grasp gap") and tight.reason.endswith("(between control instants)")
    assert 0.0 < tight.fail_time_s < 0.01
