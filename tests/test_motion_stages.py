"""A user's motion stages (platform servo, object servo, null-space task) passed to the
dynamic and kinematic controllers' constructors: a readable NumPy copy of the report's
stage gives the default (compiled) run, a changed stage takes effect and is recorded,
the path follows from what was passed (not from method identity), and bad stages are
refused or end the run as a result."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

import mobicoop
from mobicoop.controllers import DynamicHybridController, KinematicHybridController
from mobicoop.controllers import reference as ref_forms
from mobicoop.exceptions import ConfigurationError
from mobicoop.scenario import cached_system, make_trajectory
from mobicoop.studies.analysis import equilibrium

DURATION_S = 0.6
#: steps path (Pinocchio kinematics) against the fused cycle (compiled chains): the
#: same formulas, rounding apart, over 600 control periods
ATOL_Q = 1e-9


def _pose_error(pose_des, pose):
    e = np.asarray(pose_des, float) - pose
    e[2] = math.remainder(e[2], 2 * math.pi)
    return e


def _pose_twist_error(st, d):
    """(6,) [p_des - p; log(R_des R^T)] and (6,) twist error, world axes at the COM."""
    R = st.object_pose.rotation
    e = np.concatenate([d.object_position - st.object_pose.translation, pin.log3(d.object_rotation @ R.T)])
    return e, d.object_velocity - st.object_velocity


class PlatformAcceleration:
    """Eq. (19) in NumPy: u1 = a_des + Kv (rates_des - rates) + Kp (pose_des - pose)."""

    def __init__(self, Kp, Kv):
        self.Kp, self.Kv = Kp, Kv

    def __call__(self, st, d):
        e = _pose_error(d.platform_pose, st.platform_pose)
        return d.platform_acceleration + self.Kv * (d.platform_rates - st.platform_rates) + self.Kp * e


class ObjectAcceleration:
    """Eqs. (15), (20) with the SO(3) error, in NumPy; ``scale`` multiplies Kp."""

    def __init__(self, Kp, Kv, scale=1.0):
        self.Kp, self.Kv, self.scale = Kp, Kv, scale

    def __call__(self, st, d):
        e, de = _pose_twist_error(st, d)
        return d.object_acceleration + self.Kv * de + self.scale * self.Kp * e


class PlatformForce:
    """Eq. (34) in NumPy: f_p = K3 (pose_des - pose) + K4 (rates_des - rates)."""

    def __init__(self, K3, K4):
        self.K3, self.K4 = K3, K4

    def __call__(self, st, d):
        return self.K3 @ _pose_error(d.platform_pose, st.platform_pose) + self.K4 @ (
            d.platform_rates - st.platform_rates
        )


def object_force(K1, K2):
    """Eq. (32) in NumPy, fixed gains, as a plain function stage."""

    def stage(st, d):
        e, de = _pose_twist_error(st, d)
        return K2 @ e + K1 @ de

    return stage


@pytest.fixture(scope="module")
def puma():
    system = mobicoop.load_system()
    return system, mobicoop.make_trajectory(system)


@pytest.fixture(scope="module")
def panda():
    system = cached_system("panda", 2)
    return system, make_trajectory(system)


def _run(system, ctrl, duration=DURATION_S):
    r = mobicoop.Simulator(system).run(ctrl, duration=duration, rate_hz=1000.0, settle_s=0.1)
    assert r.stable, r.reason
    return r


def test_readable_report_stages_give_the_compiled_run_dynamic(puma):
    system, traj = puma
    default = DynamicHybridController(system, traj)
    assert default.fast_path
    g = default.gains
    ctrl = DynamicHybridController(
        system,
        traj,
        platform_servo=PlatformAcceleration(g.Kp1, g.Kv1),
        object_servo=ObjectAcceleration(g.Kp2, g.Kv2),
    )
    # decided by what was passed: no method is replaced, yet the readable steps run
    assert ctrl.overridden == () and not ctrl.fast_path
    ref, mine = _run(system, default), _run(system, ctrl)
    np.testing.assert_allclose(mine.q, ref.q, rtol=0, atol=ATOL_Q)
    stages = mine.metadata["controller_info"]["stages"]
    assert stages == {
        "platform_servo": f"{__name__}.PlatformAcceleration",
        "object_servo": f"{__name__}.ObjectAcceleration",
        "null_space_task": None,
    }
    assert ref.metadata["controller_info"]["stages"] == dict.fromkeys(stages)


def test_readable_report_stages_give_the_compiled_run_kinematic(puma):
    system, traj = puma
    default = KinematicHybridController(system, traj)
    ctrl = KinematicHybridController(
        system,
        traj,
        platform_servo=PlatformForce(default.K3, default.K4),
        object_servo=object_force(default.K1, default.K2),
    )
    assert ctrl.overridden == () and not ctrl.fast_path
    ref, mine = _run(system, default), _run(system, ctrl)
    np.testing.assert_allclose(mine.q, ref.q, rtol=0, atol=ATOL_Q)
    # a function's record is its module.qualname
    assert mine.metadata["controller_info"]["stages"]["object_servo"] == (
        f"{__name__}.object_force.<locals>.stage"
    )


@pytest.mark.parametrize("cls", [DynamicHybridController, KinematicHybridController])
def test_a_readable_null_space_task_gives_the_compiled_run(panda, cls):
    """Redundant Panda arms: the posture task as a stage (the report's, in NumPy) gives
    the compiled run; a different posture target takes effect on the self-motion only."""
    system, traj = panda
    default = cls(system, traj)
    iq, q_nom, lo, hi = default.null_space_constants
    arms = [
        slice(sl.start - system.v_platform.start, sl.stop - system.v_platform.start) for sl in system.v_arms
    ]
    g = default.gains

    def posture(target):
        if cls is DynamicHybridController:  # z [rad/s^2]

            def z(st, d):
                vr = st.v[system.v_robot]
                return ref_forms.null_space_acceleration(st.q, vr, arms, iq, target, lo, hi, g)

            return z
        K_n, D_n = default.K_n, default.D_n

        def tau0(st, d):  # the unprojected posture torque [N m]; the controller projects it
            vr = st.v[system.v_robot]
            out = np.zeros(system.nv_robot)
            for sl in arms:
                out[sl] = K_n[sl] * (target[iq[sl]] - st.q[iq[sl]]) - D_n[sl] * vr[sl]
            return out

        return tau0

    ref = _run(system, default)
    mine = _run(system, cls(system, traj, null_space_task=posture(q_nom)))
    np.testing.assert_allclose(mine.q, ref.q, rtol=0, atol=ATOL_Q)
    moved = np.array(q_nom)
    moved[system.q_arms[0]] += 0.3  # another posture target for arm 1
    other = _run(system, cls(system, traj, null_space_task=posture(moved)))
    assert np.abs(other.q[-1] - ref.q[-1])[system.q_arms[0]].max() > 1e-3  # it took effect
    # the grasps and the object are not what the self-motion moves
    assert (
        other.metrics()["object_position_error_max_m"]
        < 2 * ref.metrics()["object_position_error_max_m"] + 1e-3
    )


def test_a_changed_stage_takes_effect_and_makes_the_run_not_rerunnable(puma):
    system, traj = puma
    g = DynamicHybridController(system, traj).gains
    ref = mobicoop.run_scenario(controller="dynamic", duration_s=DURATION_S)
    ctrl = DynamicHybridController(system, traj, object_servo=ObjectAcceleration(g.Kp2, g.Kv2, scale=0.25))
    mine = mobicoop.run_scenario(controller=ctrl, duration_s=DURATION_S)
    assert mine.stable
    e_ref = ref.metrics()["object_position_error_max_m"]
    e_mine = mine.metrics()["object_position_error_max_m"]
    assert e_mine > 1.5 * e_ref, (e_mine, e_ref)  # a quarter of the stiffness tracks worse
    why = mine.metadata["config"]["not_rerunnable"]
    assert "stages" in why and "ObjectAcceleration" in why


class Counting(PlatformAcceleration):
    """Eq. (19) with state: it counts its calls and the periods it was reset with."""

    def reset(self, period_s):
        self.periods = [*getattr(self, "periods", []), period_s]
        self.calls = 0

    def __call__(self, st, d):
        self.calls += 1
        return super().__call__(st, d)


def test_a_stage_with_state_is_reset_with_the_period(puma):
    system, traj = puma
    g = DynamicHybridController(system, traj).gains
    stage = Counting(g.Kp1, g.Kv1)
    ctrl = DynamicHybridController(system, traj, platform_servo=stage)
    mobicoop.Simulator(system).run(ctrl, duration=0.05, rate_hz=500.0, settle_s=0.0)
    assert stage.periods[-1] == pytest.approx(2e-3) and stage.calls >= 25


def test_the_one_period_map_takes_memoryless_stages_and_refuses_stateful_ones(puma):
    """The stability analysis sets the controller's state: a stage without reset() maps
    like the report's (the same equilibrium), a stage with state is refused."""
    system, traj = puma
    g = DynamicHybridController(system, traj).gains

    def report(system, traj):
        return DynamicHybridController(system, traj)

    def memoryless(system, traj):
        return DynamicHybridController(system, traj, platform_servo=PlatformAcceleration(g.Kp1, g.Kv1))

    def stateful(system, traj):
        return DynamicHybridController(system, traj, platform_servo=Counting(g.Kp1, g.Kv1))

    a = equilibrium(system, traj, 0.0, report, settle_s=0.02, settle_rate_hz=250.0)
    b = equilibrium(system, traj, 0.0, memoryless, settle_s=0.02, settle_rate_hz=250.0)
    np.testing.assert_allclose(b.q, a.q, rtol=0, atol=1e-10)
    np.testing.assert_allclose(b.integral, a.integral, rtol=0, atol=1e-9)
    with pytest.raises(ConfigurationError, match="its platform_servo stage holds state of its own"):
        equilibrium(system, traj, 0.0, stateful, settle_s=0.02, settle_rate_hz=250.0)


def test_bad_stages_are_refused_naming_them(puma, panda):
    system, traj = puma
    with pytest.raises(ConfigurationError, match="object_servo int is not callable"):
        DynamicHybridController(system, traj, object_servo=42)
    with pytest.raises(
        ConfigurationError, match="null_space_task given, but every arm of this system has at most 6"
    ):
        KinematicHybridController(system, traj, null_space_task=lambda st, d: np.zeros(system.nv_robot))
    ctrl = KinematicHybridController(system, traj, platform_servo=lambda st, d: np.zeros(2))
    with pytest.raises(
        ConfigurationError, match=r"platform_servo \S*<lambda> returned shape \(2,\); it must return \(3,\)"
    ):
        mobicoop.Simulator(system).run(ctrl, duration=0.01, rate_hz=1000.0, settle_s=0.0)
    ctrl = DynamicHybridController(system, traj, object_servo=lambda st, d: "fast")
    with pytest.raises(ConfigurationError, match=r"object_servo \S*<lambda> returned a str"):
        mobicoop.Simulator(system).run(ctrl, duration=0.01, rate_hz=1000.0, settle_s=0.0)


class FailsAfter(ObjectAcceleration):
    """The report's object servo for ``n`` calls, then failing: NaN (its own arithmetic
    broke) or, with ``raises``, a numerical exception."""

    def __init__(self, Kp, Kv, n, raises=False):
        super().__init__(Kp, Kv)
        self.n, self.raises, self.calls = n, raises, 0

    def __call__(self, st, d):
        self.calls += 1
        a = super().__call__(st, d)
        if self.calls <= self.n:
            return a
        if self.raises:
            raise np.linalg.LinAlgError("the stage's matrix is singular")
        return a * np.nan


@pytest.mark.parametrize("raises", [False, True])
def test_a_failing_stage_ends_the_run_as_a_result_not_a_crash(puma, raises):
    system, traj = puma
    g = DynamicHybridController(system, traj).gains
    ctrl = DynamicHybridController(system, traj, object_servo=FailsAfter(g.Kp2, g.Kv2, 50, raises))
    r = mobicoop.Simulator(system).run(ctrl, duration=0.2, rate_hz=1000.0, settle_s=0.0)
    why = "the stage's matrix is singular" if raises else "object_servo FailsAfter returned non-finite values"
    why = f"the controller failed: {why}"
    assert not r.stable and why in r.reason, r.reason
    assert 0.045 <= r.t[-1] <= 0.055, r.t[-1]  # it ended at the 51st control instant


def test_a_stage_the_controller_cannot_take_is_refused(puma, panda):
    from mobicoop.controllers import PseudoInverseController

    system, traj = panda
    with pytest.raises(ConfigurationError, match="null_space_task given to PseudoInverseController"):
        PseudoInverseController(system, traj, null_space_task=lambda st, d: np.zeros(system.nv_robot))
    system, traj = puma
    with pytest.raises(
        ConfigurationError, match=r"object_servo is the class ObjectAcceleration.*an instance"
    ):
        DynamicHybridController(system, traj, object_servo=ObjectAcceleration)

    class BadReset(PlatformAcceleration):
        def reset(self):  # no period
            pass

    g = DynamicHybridController(system, traj).gains
    with pytest.raises(
        ConfigurationError, match=r"platform_servo \S*BadReset.reset\(period_s\) cannot be called"
    ):
        DynamicHybridController(system, traj, platform_servo=BadReset(g.Kp1, g.Kv1))


def test_the_stages_cannot_be_swapped_behind_the_record(puma):
    system, traj = puma
    ctrl = DynamicHybridController(system, traj)
    with pytest.raises(TypeError):
        ctrl.stages["object_servo"] = ObjectAcceleration(1.0, 1.0)
    assert ctrl.fast_path and ctrl.info()["stages"]["object_servo"] is None


def test_an_override_that_drops_a_stage_is_refused_and_one_that_keeps_it_runs(panda):
    """A subclass's joint_accelerations (the step that calls the null-space task) with the
    documented signature: calling the parent's step keeps the stage; not calling it would
    ignore the stage, and is refused after the first cycle."""
    system, traj = panda
    default = DynamicHybridController(system, traj)
    iq, q_nom, lo, hi = default.null_space_constants
    arms = [
        slice(sl.start - system.v_platform.start, sl.stop - system.v_platform.start) for sl in system.v_arms
    ]
    calls = []

    def z(st, d):
        calls.append(d is not None)
        vr = st.v[system.v_robot]
        return ref_forms.null_space_acceleration(st.q, vr, arms, iq, q_nom, lo, hi, default.gains)

    class Keeps(DynamicHybridController):
        def joint_accelerations(self, st, vdot_b, a_h):
            return super().joint_accelerations(st, vdot_b, a_h)

    class Drops(DynamicHybridController):
        def joint_accelerations(self, st, vdot_b, a_h):
            return np.zeros(system.nv_robot)

    ref = _run(system, default, duration=0.2)
    kept = _run(system, Keeps(system, traj, null_space_task=z), duration=0.2)
    np.testing.assert_allclose(kept.q, ref.q, rtol=0, atol=ATOL_Q)
    assert calls and all(calls)  # the stage saw each cycle's desired sample
    with pytest.raises(ConfigurationError, match="null_space_task given, but no step of Drops called it"):
        mobicoop.Simulator(system).run(Drops(system, traj, null_space_task=z), 0.01, 1000.0, settle_s=0.0)


def test_a_stage_cannot_write_into_the_shared_desired_motion(puma):
    """The desired samples are read-only views of the trajectory's cache: a stage that
    adds in place fails at once instead of changing every later run at that period."""
    system, traj = puma

    def in_place(st, d):
        a = d.object_acceleration
        a += 1.0  # the user's bug: writes into the cached sample
        return a

    before = _run(system, DynamicHybridController(system, traj), duration=0.1)
    with pytest.raises(ValueError, match="read-only"):
        mobicoop.Simulator(system).run(
            DynamicHybridController(system, traj, object_servo=in_place), 0.1, 1000.0, settle_s=0.0
        )
    after = _run(system, DynamicHybridController(system, traj), duration=0.1)
    np.testing.assert_array_equal(after.q, before.q)
