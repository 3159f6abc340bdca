"""The compiled controllers and distributions against their readable reference
(mobicoop.controllers.reference), case by case, in the style of Crocoddyl's
unittest/bindings/factory.py + test_actions.py: one abstract test class holds a MODEL
(the compiled controller) and a MODEL_DER (the reference), and a concrete class per case
(controller x load distribution x six- or seven-DOF arms, and three arms) fills them in.

Tolerances: torques 1e-10 relative + 1e-9 N m absolute, internal wrenches and integrals
1e-10 relative (the two forms differ only in the order of floating-point operations:
Numba loops and solves against NumPy and Pinocchio calls)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from closeness import close

from mobicoop.controllers import DynamicHybridController, KinematicHybridController, PseudoInverseController
from mobicoop.controllers import reference as ref
from mobicoop.kernels.distribution import distribution_code
from mobicoop.kernels.distribution import internal as compiled_internal
from mobicoop.kernels.distribution import motion_inverse as compiled_motion_inverse
from mobicoop.kernels.distribution import split as compiled_split
from mobicoop.model.model_errors import perturbed_model
from mobicoop.scenario import cached_system
from mobicoop.sim.simulator import Simulator
from mobicoop.studies.bench import _trajectory_for

#: (arm, L) of each case
ARMS = {"six-DOF": ("puma560", 2), "seven-DOF": ("panda", 2), "three-arms": ("puma560", 3)}


def measurements(system, seed, n=4):
    """n measurements at seeded random states on the constraint manifold with random F/T
    wrenches; the second with arm 1's fourth joint then set 0.05 rad inside its upper limit
    (the joint-limit avoidance of redundant arms acts), the last one off the control grid."""
    rng = np.random.default_rng(seed)
    sim = Simulator(system)
    j = system.q_arms[0].start + 3
    for k in range(n):
        q = pin.integrate(system.model, system.q0, 0.05 * rng.standard_normal(system.nv))
        v = 0.3 * rng.standard_normal(system.nv)
        q, v = sim.project_state(q, v)
        if k == 1:  # off the manifold by this joint alone: both forms read only q, v
            q[j] = system.model.upperPositionLimit[j] - 0.05
        f_h = 20 * rng.standard_normal((system.n_arms, 6))
        yield sim.measure(0.3 + k * 1e-3 if k < n - 1 else 0.30037, q, v, f_h)


class ControllerAbstractTestCase:
    """MODEL (compiled) and MODEL_DER (reference) built alike on ARM's system with a
    +-30 % model, DISTRIBUTION, and OPTIONS; every step of a short sequence must agree."""

    MODEL: type | None = None
    MODEL_DER: type | None = None
    ARM = ("puma560", 2)
    DISTRIBUTION = "equal"
    OPTIONS: dict = {}

    def build(self, **extra):
        system = cached_system(*self.ARM)
        traj = _trajectory_for(system)
        model = perturbed_model(system, 0.3, seed=1)[0]
        kw = dict(model=model, load_distribution=self.DISTRIBUTION, **self.OPTIONS, **extra)
        fast, slow = self.MODEL(system, traj, **kw), self.MODEL_DER(system, traj, **kw)
        for c in (fast, slow):
            c.reset(system, 1e-3)
        return system, fast, slow

    def compare(self, system, fast, slow, seed):
        for meas in measurements(system, seed):
            a, b = fast.compute(meas), slow.compute(meas)
            close(a.tau, b.tau, rtol=1e-10, atol=1e-9, what="tau")
            close(
                a.measured_internal_wrench, b.measured_internal_wrench, rtol=1e-10, atol=1e-10, what="f_int"
            )
            close(fast.force_servo.integral, slow.integral, rtol=1e-10, atol=1e-13, what="integral")
            for x, y in zip(a.desired, b.desired, strict=True):
                np.testing.assert_array_equal(x, y)

    def test_compute_matches_the_reference(self):
        system, fast, slow = self.build()
        assert fast.fast_path  # the compiled cycle, not the Python steps
        self.compare(system, fast, slow, seed=5)
        assert np.abs(slow.integral).max() > 0  # the servo integrated

    def test_back_calculation_agrees_with_every_joint_saturated(self):
        system, fast, slow = self.build(torque_limits=np.full(cached_system(*self.ARM).nv_robot, 1e-3))
        self.compare(system, fast, slow, seed=6)
        assert np.abs(slow.excess).max() > 0  # the limits blocked the command: driven back
        close(fast.force_servo.excess, slow.excess, rtol=1e-9, atol=1e-9, what="excess")

    def test_back_calculation_agrees_with_one_joint_per_arm_limited(self):
        """Only each arm's fifth joint limited (2 N m): the directions the other joints
        reach keep integrating, the blocked ones are driven back, in both forms."""
        system = cached_system(*self.ARM)
        lim = np.full(system.nv_robot, np.inf)
        iv = system.v_platform.start
        for sl in system.v_arms:
            lim[sl.start - iv + 4] = 2.0
        system, fast, slow = self.build(torque_limits=lim)
        self.compare(system, fast, slow, seed=7)
        assert np.abs(slow.excess).max() > 0 and np.abs(slow.integral).max() > 0

    def test_info_agrees(self):
        _, fast, slow = self.build()
        a, b = fast.info(), slow.info()
        for k in ("gains", "model_error", "load_distribution", "internal_wrench_definition"):
            assert a[k] == b[k], k


_CONTROLLERS = {
    "Dynamic": (DynamicHybridController, ref.ReferenceDynamicController, {}),
    "PseudoInverse": (PseudoInverseController, ref.ReferencePseudoInverseController, {}),
    "Kinematic": (KinematicHybridController, ref.ReferenceKinematicController, {}),
    "KinematicTurningGains": (
        KinematicHybridController,
        ref.ReferenceKinematicController,
        {"gain_mode": "current"},
    ),
}
# the factory: one concrete test class per case, collected by pytest as Test<...>
for _ctrl, (_model, _der, _opts) in _CONTROLLERS.items():
    for _dist in ref.REFERENCE_DISTRIBUTIONS:
        for _arm_kind, _arm in ARMS.items():
            _name = f"Test{_ctrl}_{_dist.replace('-', '_')}_{_arm_kind.replace('-', '_')}"
            globals()[_name] = type(
                _name,
                (ControllerAbstractTestCase,),
                {"MODEL": _model, "MODEL_DER": _der, "ARM": _arm, "DISTRIBUTION": _dist, "OPTIONS": _opts},
            )


# ----------------------------------------------------------------------------- distributions
@pytest.mark.parametrize("name", ref.REFERENCE_DISTRIBUTIONS)
@pytest.mark.parametrize("L", [1, 2, 3, 4])
def test_compiled_distributions_match_the_reference(name, L):
    rng = np.random.default_rng(200 + L)
    s = rng.normal(scale=0.4, size=(L, 3))
    f_b = np.concatenate([rng.normal(scale=50.0, size=3), rng.normal(scale=10.0, size=3)])
    f_int = rng.normal(scale=20.0, size=6 * (L - 1))
    code = distribution_code(name)
    G = ref.motion_inverse(name, s)
    np.testing.assert_allclose(ref.grasp_map(s) @ G, np.eye(6), rtol=0, atol=1e-12)  # W G# = I
    np.testing.assert_allclose(compiled_motion_inverse(code, s), G, rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        compiled_split(code, f_b, f_int, s), ref.split(name, f_b, f_int, s), atol=1e-10
    )
    f_h = rng.normal(scale=30.0, size=(L, 6))  # arbitrary wrenches, not from a split
    np.testing.assert_allclose(compiled_internal(code, f_h, s), ref.internal(name, f_h, s), atol=1e-10)
    # the measured form inverts the split
    np.testing.assert_allclose(
        ref.internal(name, ref.split(name, f_b, f_int, s).reshape(L, 6), s), f_int, atol=1e-10
    )


def test_the_reference_runs_in_the_simulator_like_the_compiled_controller():
    """The readable form is a controller: 0.05 s of the paper scenario, same trajectory."""
    system = cached_system("puma560", 2)
    traj = _trajectory_for(system)
    sim = Simulator(system)
    a = sim.run(DynamicHybridController(system, traj), 0.05, 1000.0, settle_s=0.0)
    b = sim.run(ref.ReferenceDynamicController(system, traj), 0.05, 1000.0, settle_s=0.0)
    close(b.q, a.q, rtol=1e-9, atol=1e-11, what="joint trajectory")
    assert b.metadata["controller_info"]["name"] == "dynamic-reference"


def test_the_reference_refuses_what_it_does_not_write():
    system = cached_system("puma560", 2)
    traj = _trajectory_for(system)
    with pytest.raises(ref.ConfigurationError, match="valid choices"):
        ref.ReferenceDynamicController(system, traj, load_distribution="qp")
    with pytest.raises(ref.ConfigurationError, match="SO\\(3\\)"):
        ref.ReferenceDynamicController(system, traj, orientation="euler")
