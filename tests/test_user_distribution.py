"""A load distribution of the user's own, as one object (its G#): it takes effect in the
split, the force servo's measurement, the anti-windup and the metrics, is recorded in the
metadata, and is refused with a clear error when it is not a motion-inducing inverse."""

from __future__ import annotations

import json

import numpy as np
import pytest

import mobicoop
from mobicoop.controllers import DynamicHybridController, KinematicHybridController
from mobicoop.controllers.distribution import LoadDistribution, NamedDistribution, as_distribution
from mobicoop.controllers.impedance import ImpedanceController
from mobicoop.exceptions import ConfigurationError

DURATION_S = 0.6


def grasp_map(s: np.ndarray) -> np.ndarray:
    """W (6 x 6L) at the object COM, plain NumPy: block i = [[I, 0], [S(s_i), I]] (eq. 3)."""
    blocks = []
    for si in s:
        S = np.array([[0, -si[2], si[1]], [si[2], 0, -si[0]], [-si[1], si[0], 0]])
        blocks.append(np.block([[np.eye(3), np.zeros((3, 3))], [S, np.eye(3)]]))
    return np.hstack(blocks)


class MoorePenrose(LoadDistribution):
    """The built-in "min-norm" written by a user: G# = W^+."""

    name = "my-min-norm"

    def motion_inverse(self, s):
        return np.linalg.pinv(grasp_map(s))


class Weighted(LoadDistribution):
    """G# = D W^T (W D W^T)^-1 with D = diag(I, rho^2 I) per grasp: gripper moments cost
    1 / rho^2 as much as forces (rho = 0.3 m: moments are moved into force couples)."""

    name = "weighted"

    def __init__(self, rho: float = 0.3):
        self.rho = rho

    def motion_inverse(self, s):
        W = grasp_map(s)
        D = np.kron(np.eye(len(s)), np.diag([1, 1, 1, self.rho**2, self.rho**2, self.rho**2]))
        return D @ W.T @ np.linalg.inv(W @ D @ W.T)


class Doubled(MoorePenrose):
    """Not a motion-inducing inverse: W G# = 2 I."""

    name = "doubled"

    def motion_inverse(self, s):
        return 2.0 * super().motion_inverse(s)


@pytest.fixture(scope="module")
def setting():
    system = mobicoop.load_system()
    return system, mobicoop.make_trajectory(system)


def _run(setting, cls, dist, **kw):
    system, traj = setting
    ctrl = cls(system, traj, load_distribution=dist, **kw)
    r = mobicoop.Simulator(system).run(ctrl, duration=DURATION_S, rate_hz=1000.0, settle_s=0.1)
    assert r.stable, r.reason
    return ctrl, r


def _offsets(system, r) -> np.ndarray:
    """s (K, L, 3) from the logged object attitude, world axes [m]."""
    import pinocchio as pin

    R = [pin.XYZQUATToSE3(p).rotation for p in r.object_pose]
    return np.array([system.grasp_offsets_body @ Rk.T for Rk in R])


def test_the_named_objects_are_the_compiled_formulas():
    rng = np.random.default_rng(0)
    s = rng.normal(size=(3, 3))
    f_b, f_int, f_h = rng.normal(size=6), rng.normal(size=12), rng.normal(size=(3, 6))
    for name in ("equal", "min-norm", "non-squeezing"):
        named = as_distribution(name)
        generic = LoadDistribution.__new__(LoadDistribution)
        generic.motion_inverse = named.motion_inverse  # the generic formulas on the same G#
        np.testing.assert_allclose(named.split(f_b, f_int, s), generic.split(f_b, f_int, s), atol=1e-12)
        np.testing.assert_allclose(named.internal(f_h, s), generic.internal(f_h, s), atol=1e-12)
        named.check(s)
    # the user's W^+ is the built-in min-norm; the split and the measured form invert each other
    mine = MoorePenrose()
    G_ref = as_distribution("min-norm").motion_inverse(s)
    np.testing.assert_allclose(mine.motion_inverse(s), G_ref, atol=1e-12)
    np.testing.assert_allclose(mine.internal(mine.split(f_b, f_int, s), s), f_int, atol=1e-10)
    assert as_distribution("qp") == NamedDistribution("qp") and as_distribution(mine) is mine


@pytest.mark.parametrize("cls", [DynamicHybridController, KinematicHybridController, ImpedanceController])
def test_a_users_copy_of_a_built_in_runs_as_the_built_in(setting, cls):
    """The force part in Python with the user's G# = W^+ against the compiled "min-norm"."""
    _, ref = _run(setting, cls, "min-norm")
    ctrl, mine = _run(setting, cls, MoorePenrose())
    np.testing.assert_allclose(mine.q, ref.q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(mine.internal_wrench, ref.internal_wrench, rtol=0, atol=1e-6)
    info = mine.metadata["controller_info"]
    assert info["load_distribution"] == {"name": "my-min-norm", "class": f"{__name__}.MoorePenrose"}
    assert info["internal_wrench_definition"] == info["load_distribution"]
    json.dumps(mine.metadata["controller_info"])  # recorded as data, not as the object


def test_a_user_distribution_takes_effect_and_is_judged_in_its_own_definition(setting):
    system, _ = setting
    _, equal = _run(setting, DynamicHybridController, "equal")
    dist = Weighted()
    _, r = _run(setting, DynamicHybridController, dist)
    s = _offsets(system, r)
    # the metrics' internal wrench is the user's definition of the true grasp wrenches ...
    mine = np.array([dist.internal(r.f_h[k], s[k]) for k in range(len(r.t))])
    np.testing.assert_allclose(r.internal_wrench, mine, rtol=0, atol=1e-9)
    # ... not the report's (the same true wrenches differ by newtons in that one)
    report = np.array([as_distribution("equal").internal(r.f_h[k], s[k]) for k in range(len(r.t))])
    assert np.abs(report - mine).max() > 1.0
    # it takes effect: the grasp wrenches differ from the equal split's by newtons
    assert np.abs(r.f_h - equal.f_h).max() > 1.0
    # and its servo regulates the internal wrench in that definition as well as the report's does
    m, m_eq = r.metrics(), equal.metrics()
    assert m["internal_force_error_max_N"] < max(2.0 * m_eq["internal_force_error_max_N"], 1.0)


def test_the_anti_windup_maps_back_in_the_users_definition(setting):
    """Limits the controller knows at 40 % of the efforts: the back-calculation is active
    (nonzero excess); the user's copy of "min-norm" gives the built-in's run."""
    system, _ = setting
    from mobicoop.model.actuators import effort_limits

    lim = 0.4 * effort_limits(system)
    ref_ctrl, ref = _run(setting, DynamicHybridController, "min-norm", torque_limits=lim)
    ctrl, mine = _run(setting, DynamicHybridController, MoorePenrose(), torque_limits=lim)
    assert np.abs(ref.tau_commanded).max(axis=0).max() > 0  # sanity
    assert (np.abs(ref.tau_commanded) > lim).any(), "no limit was active: the case does not push"
    np.testing.assert_allclose(mine.q, ref.q, rtol=0, atol=1e-9)
    np.testing.assert_allclose(ctrl.force_servo.integral, ref_ctrl.force_servo.integral, atol=1e-6)


def test_a_user_distribution_is_recorded_and_not_rerun_from_a_config(setting):
    system, traj = setting
    r = mobicoop.run_scenario(
        controller=DynamicHybridController(system, traj, load_distribution=Weighted()),
        duration_s=0.2,
    )
    assert r.metadata["load_distribution"] == {"name": "weighted", "class": f"{__name__}.Weighted"}
    why = r.metadata["config"]["not_rerunnable"]
    assert "the user's own" in why
    with pytest.raises(ConfigurationError, match="cannot be rerun"):
        mobicoop.run_scenario(**r.metadata["config"])


def test_bad_distributions_are_refused(setting):
    system, traj = setting
    for bad in ("squeeze", 3, None):
        with pytest.raises(ConfigurationError, match=r"valid: one of \['equal'"):
            DynamicHybridController(system, traj, load_distribution=bad)
    with pytest.raises(ConfigurationError, match="goes to the controller"):
        mobicoop.run_scenario(load_distribution=Weighted(), duration_s=0.1)
    with pytest.raises(ConfigurationError, match="differs from the identity by 1"):
        _run(setting, DynamicHybridController, Doubled())

    class WrongShape(LoadDistribution):
        def motion_inverse(self, s):
            return np.zeros((6, 6))

    with pytest.raises(ConfigurationError, match=r"finite \(12, 6\) array, got shape \(6, 6\)"):
        _run(setting, KinematicHybridController, WrongShape())


def test_the_preflight_predicts_with_the_instances_distribution(setting):
    """With a controller instance the preflight uses its distribution, not the config's:
    the report's equal split bends the block past joint 5's rating at rest (warned), the
    min-norm and the user's weighted splits do not (no warning; it said "equal split")."""
    import warnings

    system, traj = setting
    said = {}
    for name, dist in (("equal", "equal"), ("min-norm", "min-norm"), ("weighted", Weighted())):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            mobicoop.run_scenario(
                controller=DynamicHybridController(system, traj, load_distribution=dist), duration_s=0.1
            )
        said[name] = [str(w.message) for w in caught if "preflight" in str(w.message)]
    assert len(said["equal"]) == 1 and "equal split" in said["equal"][0]
    assert said["min-norm"] == [] and said["weighted"] == []
