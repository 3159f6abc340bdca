"""Force control within the limits: back-calculation anti-windup, the torque-aware split's
fallback, velocity feasibility (issue "Force control within the limits").

Each case pushes the claim: a limit active from the first cycle, an internal wrench the
joints cannot deliver, a solver that cannot solve."""

from __future__ import annotations

import numpy as np
import pytest

import mobicoop
from mobicoop.controllers.dynamic import DynamicHybridController
from mobicoop.kernels.distribution import internal_non_squeezing
from mobicoop.kernels.grasp import resultant
from mobicoop.kernels.torque_aware import TorqueAwareSplit
from mobicoop.model.model_errors import perturbed_model
from mobicoop.scenario import ScenarioConfig, build_controller, cached_system, make_trajectory

TWIST_AXIS_WORLD = np.array([0.0, -1.0, 0.0])  # the grasp line (object z) at the start pose


def _twist(w, duration):
    return {
        "object": [{"t": 0}, {"t": duration}],
        "internal_wrench": [0, 0, 0, 0, 0, w],  # a twist about the grasp line [N m]
        "internal_wrench_frame": "object",
    }


def _run_with_controller(**fields):
    """run_scenario with the controller built here, so that its servo state can be read."""
    cfg = ScenarioConfig(**fields)
    system = cached_system(cfg.arm, cfg.n_arms)
    traj = make_trajectory(system, cfg.trajectory, cfg.speed, duration_s=cfg.duration_s)
    model, _ = perturbed_model(system, cfg.inertia_error, cfg.seed)
    ctrl = build_controller(cfg, system, traj, model)
    return mobicoop.run_scenario(cfg, system=system, trajectory=traj, controller=ctrl), ctrl


@pytest.mark.parametrize("controller,speed", [("dynamic", 1.0), ("kinematic", 0.25)])
def test_two_pandas_under_saturate_track_as_unlimited(controller, speed):
    """Two Pandas, +-30 %, equal split: the unlimited run needs 0.85 of the ratings; with the
    limits applied the force loop must not freeze (it did: 92 % of instants saturated and
    5.3 N instead of 0.058 N)."""
    kw = dict(arm="panda", controller=controller, speed=speed, inertia_error=0.3, duration_s=2.0)
    free = mobicoop.run_scenario(torque_limits="report", **kw).metrics()
    sat = mobicoop.run_scenario(torque_limits="saturate", **kw).metrics()
    assert free["torque_usage_max"] < 1.0
    assert sat["torque_saturated_fraction"] <= 0.01
    assert sat["internal_force_error_max_N"] <= 2 * free["internal_force_error_max_N"] + 0.1
    assert sat["verdict"] == free["verdict"] == "ok"


def test_a_saturated_cold_start_recovers():
    """Cold start (no settle) of two Pandas with their limits applied and the equal split:
    the first cycles exceed a limit (1.1 of it); the integral must go on correcting once
    they do not (conditional integration held it for the whole run)."""
    res = mobicoop.run_scenario(
        arm="panda", inertia_error=0.3, torque_limits="saturate", settle_s=0, duration_s=1.0
    )
    t, use = res.t, res.torque_usage.max(axis=1)
    assert use[0] > 1.05  # the start is saturated
    assert np.all(use[t > 0.3] <= 1.0)
    assert np.max(res.internal_force_error[t > 0.7]) < 0.05  # [N]: corrected, not frozen


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_qp_keeps_its_limits_and_its_integral_against_an_unrealisable_twist():
    """30 N m about the grasp line against joint 6's 21.3 N m: every command within the
    limits, the twist realised at the limit, and the integral the same after 1 s and 2 s
    (it grew 86 -> 172 N m before)."""
    K_iI, realised = [], []
    for dur in (1.0, 2.0):
        res, ctrl = _run_with_controller(
            inertia_error=0.3,
            torque_limits="saturate",
            load_distribution="qp",
            trajectory=_twist(30.0, dur),
            duration_s=dur,
        )
        lim = np.asarray(res.metadata["torque_limits_Nm"])
        assert np.max(np.abs(res.tau_commanded) / lim) <= 1.0 + 1e-6
        m = res.metrics()
        # bounded; the pads' torsional friction (0.8 x 0.38 x 60 mm x 800 N = 14.6 N m) cannot
        # hold the 21.3 N m the QP delivers: the grasps would slip, and the verdict says so
        assert m["stability"] == "stable" and m["verdict"] == "slipped" and m["grasp_slipped"]
        K_iI.append(ctrl.gains.integral * np.linalg.norm(ctrl.force_servo.integral))
        realised.append(float(res.internal_wrench[-1, 3:6] @ TWIST_AXIS_WORLD))
    assert abs(K_iI[1] - K_iI[0]) < 1e-3 * K_iI[0]
    # at the limit: joint 6 (21.3 N m) carries the twist, within the QP's margin
    assert realised[0] == pytest.approx(21.3, abs=0.01) and realised[1] == pytest.approx(21.3, abs=0.01)


def test_equal_split_under_saturate_with_an_unrealisable_twist_stays_bounded():
    res = mobicoop.run_scenario(
        inertia_error=0.3,
        torque_limits="saturate",
        load_distribution="equal",
        trajectory=_twist(30.0, 2.0),
        duration_s=2.0,
    )
    m = res.metrics()
    assert m["stable"] and m["torque_saturated_fraction"] > 0.5  # the limit is active
    lim = np.asarray(res.metadata["torque_limits_Nm"])
    assert np.max(np.abs(res.tau_actuator) / lim) <= 1.0 + 1e-12


def _qp_case(system):
    """Grasp data of the two-PUMA system at rest: s, J (world axes at the grasp points),
    the robot's gravity torque and the object's weight compensation f_b."""
    st = mobicoop.compute_state(
        system, system.model, system.model.createData(), system.q0, np.zeros(system.nv)
    )
    inert = system.model.inertias[system.object_joint_id]
    f_b = np.array([0, 0, inert.mass * 9.81, 0, 0, 0])
    return np.ascontiguousarray(st.s), np.asarray(st.J), np.asarray(st.h), f_b


def test_qp_fallback_never_hands_out_the_unconstrained_reference():
    """A cycle no stage can solve (a non-finite torque input) returns the last feasible
    split's internal wrench with this cycle's object wrench, flagged as a fallback."""
    system = cached_system("puma560", 2)
    s, J, tau_o, f_b = _qp_case(system)
    lim = np.asarray(system.effort_limits, float)
    qp = TorqueAwareSplit()
    w_ok = np.zeros(6)
    first = qp(f_b, w_ok, s, J, tau_o, lim)
    assert first.feasible and not first.fallback
    wild = np.array([0, 0, 0, 0, 0, 500.0])  # a wound-up twist request [N m]
    bad_tau = tau_o.copy()
    bad_tau[5] = np.nan
    res = qp(f_b, wild, s, J, bad_tau, lim)
    assert res.fallback and not res.solved
    f_h = res.f_h.reshape(2, 6)
    np.testing.assert_allclose(resultant(f_h, s), f_b, atol=1e-9)  # object wrench kept
    np.testing.assert_allclose(internal_non_squeezing(f_h, s), w_ok, atol=1e-9)  # last feasible


def test_qp_infeasible_limits_give_a_clipped_command_and_are_counted():
    """Limits no split can meet (the motion part alone exceeds them): the least-violating
    split, the controller's command clipped to the limits, each cycle counted."""
    system = cached_system("puma560", 2)
    traj = make_trajectory(system, check=False)
    sim = mobicoop.Simulator(system)
    meas = sim.measure(0.0, system.q0.copy(), np.zeros(system.nv), np.zeros((2, 6)))
    ctrl = DynamicHybridController(system, traj, load_distribution="qp")
    ctrl.allocation_limits = np.full(system.nv_robot, 1.0)  # 1 N m: gravity alone needs more
    ctrl.reset(system, 1e-3)
    for _ in range(3):
        tau = ctrl.compute(meas).tau
        assert np.max(np.abs(tau)) <= 1.0 + 1e-12
    assert ctrl.allocation_report["fallback"] == 3 and ctrl.allocation_report["infeasible"] == 3


def test_velocity_feasibility_is_reported():
    """A motion too fast for the joints: velocity usage above 1 is infeasible, per joint."""
    traj = {"object": [{"t": 0}, {"t": 0.12, "position": [0.1, 0, 0]}]}  # 10 cm in 0.12 s
    res = mobicoop.run_scenario(arm="panda", trajectory=traj, duration_s=0.12)
    m = res.metrics()
    assert m["velocity_feasible"] is False and m["joint_velocity_usage_max"] > 1.1
    per = m["joint_velocity_usage_by_joint"]
    assert set(per) == {"platform", "arm1", "arm2"} and len(per["arm1"]) == 7
    top = max(max(v) for v in per.values())
    assert top == pytest.approx(m["joint_velocity_usage_max"])
    assert m["velocity_feasible"] is (top <= 1.0)
    assert "velocity use 1.2" in repr(res) and "(infeasible)" in repr(res)
