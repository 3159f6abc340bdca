"""The plant's imperfections (actuators, sensors) against hand-computed cases, and the
actuator issue's targets."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import mobicoop
from mobicoop.controllers import DynamicHybridController
from mobicoop.model.actuators import (
    PUMA560_COULOMB,
    PUMA560_VISCOUS,
    Actuators,
    ActuatorSpec,
    effort_limits,
    friction_torque,
)
from mobicoop.scenario import default_system, make_trajectory
from mobicoop.sim.sensors import FTSensors, FTSensorSpec
from mobicoop.sim.simulator import Simulator


def test_effort_limits_are_the_akb_ratings_and_the_platform_drives(system):
    lim = effort_limits(system)
    np.testing.assert_allclose(lim[3:9], [97.6, 186.4, 89.4, 24.2, 20.1, 21.3])
    np.testing.assert_allclose(lim[9:15], lim[3:9])
    assert lim[:3].tolist() == [400.0, 400.0, 150.0]


def test_saturation_and_delay_by_hand(system):
    lim = effort_limits(system)
    act = Actuators(system, ActuatorSpec("saturate", delay_steps=2))
    rest = np.zeros(system.nv_robot)
    act.reset(rest)
    cmds = [np.full(system.nv_robot, x) for x in (10.0, 30.0, -500.0, 1.0)]
    out = [act.apply(c) for c in cmds]
    np.testing.assert_array_equal(out[0], rest)  # K = 2: the rest command twice, then k - 2
    np.testing.assert_array_equal(out[1], rest)
    np.testing.assert_array_equal(out[2], np.clip(cmds[0], -lim, lim))
    np.testing.assert_array_equal(out[3], np.clip(cmds[1], -lim, lim))
    assert out[3][7] == 20.1 and out[3][3] == 30.0  # joint 5 clipped, joint 1 not
    plain = Actuators(system, ActuatorSpec())
    np.testing.assert_array_equal(plain.apply(cmds[2]), cmds[2])  # "report": no clipping
    assert plain.friction(np.ones(system.nv_robot)) is None


def test_friction_by_hand(system):
    v = np.zeros(system.nv_robot)
    v[3], v[4] = 0.5, -1.0
    act = Actuators(system, ActuatorSpec(friction=True))
    f = act.friction(v)
    assert f[3] == pytest.approx(PUMA560_VISCOUS[0] * 0.5 + PUMA560_COULOMB[0] * math.tanh(50.0))
    assert f[4] == pytest.approx(-PUMA560_VISCOUS[1] - PUMA560_COULOMB[1] * math.tanh(100.0))
    assert f[:3].tolist() == [0.0, 0.0, 0.0] and f[5] == 0.0
    # reflected through the AKB gear ratios: joint 1 viscous 1.48e-3 x 62.61^2 N m s/rad
    assert PUMA560_VISCOUS[0] == pytest.approx(5.80, abs=0.01)
    np.testing.assert_allclose(friction_torque(v, np.ones_like(v), np.zeros_like(v)), v)


def test_dropout_holds_the_last_valid_reading_and_the_filter_is_first_order():
    sens = FTSensors(1, FTSensorSpec(dropout=0.5, seed=3))
    x = np.arange(2000, dtype=float)
    out = np.array([sens.deliver(np.full((1, 6), xi))[0, 0] for xi in x])
    lost = out != x
    assert out[0] == 0.0 and 0.45 < lost.mean() < 0.55  # binomial(2000, 0.5)
    # a lost reading repeats the previous delivered one
    np.testing.assert_array_equal(out[1:][lost[1:]], out[:-1][lost[1:]])
    T, fc = 1e-3, 20.0
    alpha = 1.0 - math.exp(-2 * math.pi * fc * T)
    filt = FTSensors(1, FTSensorSpec(filter_hz=fc), period_s=T)
    y = [filt.deliver(np.zeros((1, 6)))[0, 0]] + [filt.deliver(np.ones((1, 6)))[0, 0] for _ in range(50)]
    np.testing.assert_allclose(y, [0.0] + [1 - (1 - alpha) ** k for k in range(1, 51)], atol=1e-14)
    for bad in (
        dict(dropout=1.0),
        dict(dropout=float("nan")),
        dict(force_noise_N=-1.0),
        dict(filter_hz=0.0),
        dict(bias=(float("nan"),) * 6),
        dict(filter_hz=math.inf),
    ):
        with pytest.raises(mobicoop.ConfigurationError):
            FTSensorSpec(**bad)


def test_integrator_unwinds_against_a_limit_it_cannot_overcome(system):
    """Anti-windup (back-calculation): with every command beyond tiny limits the internal-
    wrench integral settles (it is driven back by the excess the limits block) instead of
    growing by T e per call; without limits it grows by exactly T e per call."""
    traj = make_trajectory(system, check=False)
    sim = Simulator(system)
    f_h = np.zeros((2, 6))
    f_h[0, 0] = 10.0  # a constant internal-force error of 10 N along x (f_int = 5 N)
    meas = sim.measure(0.0, system.q0.copy(), np.zeros(system.nv), f_h)
    held = DynamicHybridController(system, traj, torque_limits=np.full(system.nv_robot, 1e-3))
    free = DynamicHybridController(system, traj)
    integrals = []
    for c in (held, free):
        c.reset(system, 1e-3)
        for k in range(400):
            c.compute(meas)
            if c is held and k in (199, 399):
                integrals.append(c.force_servo.integral.copy())
    # settled (pole 1 - T / T_t = 0.95 per call): the last 200 calls moved it by < 1e-3 of its size
    assert np.linalg.norm(integrals[1] - integrals[0]) < 1e-3 * np.linalg.norm(integrals[1])
    assert np.linalg.norm(integrals[1]) < 0.5 * np.linalg.norm(free.force_servo.integral)
    e = -free.compute(meas).measured_internal_wrench  # desired 0
    np.testing.assert_allclose(free.force_servo.integral, 400 * 1e-3 * e, rtol=1e-12)
    assert np.all(free.force_servo.excess == 0.0)  # nothing blocked, nothing driven back


def test_saturate_applies_no_torque_beyond_its_limits():
    res = mobicoop.run_scenario(
        controller="dynamic", inertia_error=0.3, torque_limits="saturate", duration_s=1.0
    )
    lim = np.array(res.metadata["torque_limits_Nm"])
    assert np.max(np.abs(res.tau_actuator) / lim) <= 1.0 + 1e-12
    m = res.metrics()
    assert m["torque_usage_max"] > 1.0 and m["torque_saturated_fraction"] == 1.0  # joint 5
    assert m["torque_feasible"] is False
    # the log keeps both: what was commanded and what was applied
    assert np.any(np.abs(res.tau_commanded) > np.abs(res.tau_actuator) + 1.0)


def test_a_5_cm_in_10_ms_motion_is_reported_infeasible(tmp_path):
    traj = {"object": [{"t": 0, "position": [0, 0, 0]}, {"t": 0.01, "position": [0.05, 0, 0]}]}
    m = mobicoop.run_scenario(controller="dynamic", trajectory=traj, duration_s=0.05).metrics()
    assert m["torque_feasible"] is False and m["torque_usage_max"] > 10.0


def test_delay_in_a_run_shifts_the_command(system):
    res = mobicoop.run_scenario(controller="dynamic", delay_steps=3, duration_s=0.2)
    np.testing.assert_array_equal(res.tau_actuator[3:], res.tau_commanded[:-3])


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_faults_target():
    """Dynamic controller, ±30 %, 1 kHz, noise 1 N, bias 5 N, dropout 0.2, one step of
    delay: stable, object position error <= 5 mm (the actuator issue's target)."""
    res = mobicoop.run_scenario(
        controller="dynamic", inertia_error=0.3, ft_noise_N=1.0, ft_bias_N=5.0, ft_dropout=0.2, delay_steps=1
    )
    m = res.metrics()
    assert m["stable"] and m["object_position_error_max_m"] <= 5e-3
    assert json.loads(json.dumps(m)) == m  # strict JSON


def test_measurement_sees_the_sensor_faults(system):
    res = mobicoop.run_scenario(controller="dynamic", ft_bias_N=5.0, duration_s=0.1)
    # the bias is in the sensor frame: the measured and true wrenches differ by 5 N on each
    # force axis; the sensors at instant k read the wrench of the physics step that just
    # ended (the row k - 1 of the log at 1 kHz, one physics step per period)
    d = np.linalg.norm((res.f_h_measured[1:] - res.f_h[:-1])[:, :, :3], axis=2)
    np.testing.assert_allclose(d, 5.0 * math.sqrt(3), rtol=1e-9)
    _ = default_system


def test_filter_cutoff_must_be_below_the_control_nyquist_rate():
    FTSensors(2, FTSensorSpec(filter_hz=499.0), 1e-3)  # below 500 Hz: accepted
    for fc, period in ((500.0, 1e-3), (120.0, 5e-3)):
        with pytest.raises(mobicoop.ConfigurationError, match="Nyquist"):
            FTSensors(2, FTSensorSpec(filter_hz=fc), period)
