"""The controllers' step path against the fused path (the compiled cycles against the
readable reference: tests/test_reference.py), a user's override taking effect, and a controller that sees
no truth. Tolerances: torques 1e-10 relative (the paths differ only in the order of
floating-point operations)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from closeness import close

import mobicoop
from mobicoop.controllers import DynamicHybridController, KinematicHybridController, PseudoInverseController
from mobicoop.model.model_errors import perturbed_model
from mobicoop.scenario import default_system
from mobicoop.sim.simulator import Simulator


@pytest.fixture(scope="module")
def sys2():
    return default_system()


def _traj(system):
    from mobicoop.studies.bench import _trajectory_for

    return _trajectory_for(system)


def _states(system, rng, n=4):
    sim = Simulator(system)
    for k in range(n):
        q = pin.integrate(system.model, system.q0, 0.05 * rng.standard_normal(system.nv))
        v = 0.3 * rng.standard_normal(system.nv)
        q, v = sim.project_state(q, v)  # on the constraint manifold (the object via grasp 1)
        f_h = 20 * rng.standard_normal((system.n_arms, 6))
        t = 0.3 + k * 1e-3 if k < n - 1 else 0.30037  # last: off the sampling grid
        yield sim.measure(t, q, v, f_h)


class _Steps(DynamicHybridController):
    """Overrides a step with the same computation: compute takes the step path."""

    def load_distribution(self, s, f_b, u, J=None, tau_other=None):
        return super().load_distribution(s, f_b, u, J, tau_other)


class _PSteps(PseudoInverseController):
    def joint_accelerations(self, st, vdot_b, a_h):
        return super().joint_accelerations(st, vdot_b, a_h)


class _KSteps(KinematicHybridController):
    def object_force(self, st, d):
        return super().object_force(st, d)


@pytest.mark.parametrize(
    "fast_cls, step_cls",
    [
        (DynamicHybridController, _Steps),
        (PseudoInverseController, _PSteps),
        (KinematicHybridController, _KSteps),
    ],
)
def test_step_path_equals_fused_path(sys2, fast_cls, step_cls):
    rng = np.random.default_rng(6)
    traj = _traj(sys2)
    model = perturbed_model(sys2, 0.3, seed=2)[0]
    fast = fast_cls(sys2, traj, model=model)
    slow = step_cls(sys2, traj, model=model)
    assert fast.fast_path and not slow.fast_path and slow.overridden
    for c in (fast, slow):
        c.reset(sys2, 1e-3)
    for meas in _states(sys2, rng):
        a, b = fast.compute(meas), slow.compute(meas)
        close(b.tau, a.tau, rtol=1e-10, atol=1e-9, what="tau")
        close(b.measured_internal_wrench, a.measured_internal_wrench, atol=1e-10)


def test_pinv_baseline_equals_the_decomposition_for_square_arms(sys2):
    """With six-DOF arms the stacked least squares is eq. (17)'s solution."""
    rng = np.random.default_rng(7)
    traj = _traj(sys2)
    dyn, pv = DynamicHybridController(sys2, traj), PseudoInverseController(sys2, traj)
    for c in (dyn, pv):
        c.reset(sys2, 1e-3)
    for meas in _states(sys2, rng):
        close(pv.compute(meas).tau, dyn.compute(meas).tau, rtol=1e-8, atol=1e-7, what="tau")


def test_an_overridden_step_changes_the_result_and_the_default_stays_fast(sys2):
    class Stiffer(DynamicHybridController):
        calls = 0

        def platform_acceleration(self, st, d):
            Stiffer.calls += 1
            return 2.0 * super().platform_acceleration(st, d)

    base = mobicoop.run_scenario(controller="dynamic", duration_s=0.3, inertia_error=0.3)
    traj = _traj(sys2)
    model = perturbed_model(sys2, 0.3, seed=0)[0]
    ctrl = Stiffer(sys2, traj, model=model)
    assert not ctrl.fast_path and ctrl.overridden == ("platform_acceleration",)
    assert DynamicHybridController(sys2, traj).fast_path
    res = mobicoop.run_scenario(controller=ctrl, duration_s=0.3, inertia_error=0.3)
    assert Stiffer.calls > 300  # every control instant (and the settling pre-roll)
    assert not np.allclose(res.tau, base.tau)


def test_the_controller_sees_no_truth(sys2):
    """Perturbing the object's coordinates in the measurement changes no command: the
    object pose comes from the arms' kinematics through the grasps."""
    rng = np.random.default_rng(8)
    traj = _traj(sys2)
    for cls in (DynamicHybridController, KinematicHybridController):
        a, b = cls(sys2, traj), cls(sys2, traj)
        for c in (a, b):
            c.reset(sys2, 1e-3)
        for meas in _states(sys2, rng, 2):
            q2, v2 = meas.q.copy(), meas.v.copy()
            q2[sys2.q_object] = pin.SE3ToXYZQUAT(pin.SE3.Random())
            v2[sys2.v_object] = rng.standard_normal(6)
            lie = type(meas)(meas.t, q2, v2, meas.f_h, meas.f_sensor, sys2)
            assert np.array_equal(a.compute(meas).tau, b.compute(lie).tau)
            assert lie.object_pose.isApprox(meas.object_pose, 1e-12)


def test_any_replaced_method_takes_the_readable_steps(sys2):
    """Not only the documented steps: a helper a step calls (the kinematic controller's
    ``gains_at``) overridden in a subclass, or a step patched on one instance, takes the
    steps path and changes the torques; a subclass that only adds names stays fast."""
    traj = _traj(sys2)
    rng = np.random.default_rng(11)
    meas = next(_states(sys2, rng, n=1))

    class Softer(KinematicHybridController):
        def gains_at(self, R):
            K1, K2 = super().gains_at(R)
            return 0.5 * K1, 0.5 * K2

    class Named(DynamicHybridController):
        name = "named"
        note = "a constant"

        def extra(self):  # a method the base does not have
            return 1

    base, soft = KinematicHybridController(sys2, traj), Softer(sys2, traj)
    assert base.fast_path and soft.overridden == ("gains_at",) and not soft.fast_path
    named = Named(sys2, traj)
    assert named.fast_path and named.overridden == ()
    patched = DynamicHybridController(sys2, traj)
    original = patched.platform_acceleration
    patched.platform_acceleration = lambda st, d: 2.0 * original(st, d)
    assert patched.overridden == ("platform_acceleration",) and not patched.fast_path
    plain = DynamicHybridController(sys2, traj)
    for c in (base, soft, patched, plain):
        c.reset(sys2, 1e-3)
    assert not np.allclose(soft.compute(meas).tau, base.compute(meas).tau)
    assert not np.allclose(patched.compute(meas).tau, plain.compute(meas).tau)
    # a step patched after a run counts at the next reset
    late = DynamicHybridController(sys2, traj)
    late.reset(sys2, 1e-3)
    before = late.compute(meas).tau
    first = late.platform_acceleration
    late.platform_acceleration = lambda st, d: 2.0 * first(st, d)
    late.reset(sys2, 1e-3)
    assert not late.fast_path and not np.allclose(late.compute(meas).tau, before)
