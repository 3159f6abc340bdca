"""A user's stages of a built-in controller: an internal-wrench law passed to the
constructor, a gain schedule by override. Each takes effect, is recorded in the metadata,
and a readable copy of the default stage gives the default run."""

from __future__ import annotations

import numpy as np
import pytest

import mobicoop
from mobicoop.controllers import DynamicHybridController, KinematicHybridController
from mobicoop.controllers.force_servo import InternalWrenchServo
from mobicoop.exceptions import ConfigurationError

DURATION_S = 0.6


class ReportServo:
    """The report's integral law (eq. 27), written out in NumPy (no anti-windup)."""

    def __init__(self, n_arms: int, gain: float):
        self.gain, self.size = gain, 6 * (n_arms - 1)

    def reset(self, period_s):
        self.period = period_s
        self.integral = np.zeros(self.size)
        self.excess = np.zeros(self.size)
        self.started = False

    def update(self, f_int, f_int_des):
        if self.started:  # a run's first call has no interval behind it
            self.integral += self.period * (np.asarray(f_int_des) - f_int)
        self.started = True
        return f_int_des + self.gain * self.integral


class ProportionalIntegralServo(ReportServo):
    """A PI law: u = f_int,des + K_i I + K_p (f_int,des - f_int)."""

    def __init__(self, n_arms: int, gain: float, kp: float):
        super().__init__(n_arms, gain)
        self.kp = kp

    def update(self, f_int, f_int_des):
        return super().update(f_int, f_int_des) + self.kp * (np.asarray(f_int_des) - f_int)


class Softer(KinematicHybridController):
    """A gain schedule: the object gains halved after t = 0.2 s."""

    def compute(self, meas):
        self._t = meas.t
        return super().compute(meas)

    def gains_at(self, R):
        K1, K2 = super().gains_at(R)
        return (K1, K2) if getattr(self, "_t", 0.0) < 0.2 else (0.5 * K1, 0.5 * K2)


@pytest.fixture(scope="module")
def setting():
    system = mobicoop.load_system()
    return system, mobicoop.make_trajectory(system)


def _run(setting, ctrl):
    system, _ = setting
    r = mobicoop.Simulator(system).run(ctrl, duration=DURATION_S, rate_hz=1000.0, settle_s=0.1)
    assert r.stable, r.reason
    return r


@pytest.mark.parametrize("cls", [DynamicHybridController, KinematicHybridController])
def test_a_readable_copy_of_the_servo_gives_the_default_run(setting, cls):
    system, traj = setting
    ref = _run(setting, cls(system, traj))
    ctrl = cls(system, traj)
    ctrl = cls(system, traj, internal_wrench_servo=ReportServo(system.n_arms, ctrl.gains.integral))
    mine = _run(setting, ctrl)
    np.testing.assert_allclose(mine.q, ref.q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(mine.internal_wrench, ref.internal_wrench, rtol=0, atol=1e-6)
    path = f"{__name__}.ReportServo"
    assert mine.metadata["controller_info"]["internal_wrench_servo"] == path
    assert ref.metadata["controller_info"]["internal_wrench_servo"] == (
        "mobicoop.controllers.force_servo.InternalWrenchServo"
    )


def test_a_user_servo_takes_effect_and_is_recorded(setting):
    system, traj = setting
    gain = DynamicHybridController(system, traj).gains.integral
    model = mobicoop.perturbed_model(system, 0.3, seed=0)[0]  # an internal-force error to act on
    ref = _run(setting, DynamicHybridController(system, traj, model=model))
    # |kp| < 1: the measured f_int feeds through in one period (pole at -kp); 5 diverges
    pi = ProportionalIntegralServo(system.n_arms, gain, kp=0.5)
    mine = _run(setting, DynamicHybridController(system, traj, model=model, internal_wrench_servo=pi))
    assert ref.metrics()["internal_force_error_max_N"] > 0.01, "no error: the case does not push"
    assert np.abs(mine.tau_commanded - ref.tau_commanded).max() > 1e-3  # it took effect
    assert mine.metadata["controller_info"]["internal_wrench_servo"].endswith("ProportionalIntegralServo")
    # the run's result is judged like any other: its internal-force error is finite and logged
    assert np.isfinite(mine.metrics()["internal_force_error_max_N"])


def test_a_gain_schedule_takes_effect_and_is_recorded(setting):
    system, traj = setting
    ref = _run(setting, KinematicHybridController(system, traj))
    ctrl = Softer(system, traj)
    assert not ctrl.fast_path and "gains_at" in ctrl.overridden
    mine = _run(setting, ctrl)
    late = mine.t > 0.25
    assert np.abs(mine.tau_commanded[late] - ref.tau_commanded[late]).max() > 1e-3
    early = mine.t < 0.15
    np.testing.assert_allclose(mine.q[early], ref.q[early], rtol=0, atol=1e-9)
    info = mine.metadata["controller_info"]
    assert info["class"] == f"{__name__}.Softer" and "gains_at" in info["overridden"]
    assert ref.metadata["controller_info"]["overridden"] == []


def test_a_servo_without_the_methods_is_refused(setting):
    system, traj = setting
    with pytest.raises(
        ConfigurationError, match=r"internal_wrench_servo object has no reset\(\), update\(\)"
    ):
        DynamicHybridController(system, traj, internal_wrench_servo=object())
    # the report's own servo class given explicitly stays on the compiled path
    servo = InternalWrenchServo(system.n_arms, 50.0)
    ctrl = DynamicHybridController(system, traj, internal_wrench_servo=servo)
    assert ctrl.force_servo is servo and not ctrl._python_force

    class NoExcess(ReportServo):
        def reset(self, period_s):
            super().reset(period_s)
            del self.excess

    with pytest.raises(ConfigurationError, match=r"must hold excess, a float array of shape \(6,\)"):
        DynamicHybridController(system, traj, internal_wrench_servo=NoExcess(2, 50.0))


def test_the_servo_follows_replaced_gains_on_every_path(setting):
    """One source for K_i: a gains object replaced between runs reaches the fused cycle and
    the readable steps alike (a fresh controller with those gains gives the same run)."""
    from dataclasses import replace

    system, traj = setting
    model = mobicoop.perturbed_model(system, 0.3, seed=0)[0]
    strong = replace(DynamicHybridController(system, traj).gains, integral=250.0)
    fresh = _run(setting, DynamicHybridController(system, traj, gains=strong, model=model))
    for patch in (False, True):
        ctrl = DynamicHybridController(system, traj, model=model)
        _run(setting, ctrl)  # a first run with the default gains
        ctrl.gains = strong
        if patch:  # the readable steps
            ctrl.force_servo_step = ctrl.force_servo_step
        r = _run(setting, ctrl)
        assert ctrl.fast_path is not patch and ctrl.force_servo.gain == 250.0
        np.testing.assert_allclose(r.tau_commanded, fresh.tau_commanded, rtol=0, atol=1e-8)
    with pytest.raises(ConfigurationError, match="has gain 250 1/s"):
        DynamicHybridController(system, traj, internal_wrench_servo=InternalWrenchServo(2, 250.0))


def test_a_user_servo_is_not_written_into_and_the_metrics_name_the_distribution(setting):
    """A servo with __slots__ (no ``first``) runs; ``metrics()["load_distribution"]`` of a
    Simulator.run names the controller's distribution (it said "equal")."""
    system, traj = setting

    class Slotted:
        __slots__ = ("integral", "excess", "period", "gain", "started")

        def __init__(self):
            self.gain = 50.0

        def reset(self, period_s):
            self.period, self.started = period_s, False
            self.integral, self.excess = np.zeros(6), np.zeros(6)

        def update(self, f_int, f_int_des):
            if self.started:
                self.integral += self.period * (f_int_des - f_int)
            self.started = True
            return f_int_des + self.gain * self.integral

    r = _run(setting, DynamicHybridController(system, traj, internal_wrench_servo=Slotted()))
    assert r.metrics()["load_distribution"] == "equal"
    mn = _run(setting, KinematicHybridController(system, traj, load_distribution="min-norm"))
    assert mn.metrics()["load_distribution"] == "min-norm"
