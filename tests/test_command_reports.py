"""Each command carries its report: the torque-aware split's flags per control instant
(logged as ``report_<name>``, read back from the saved log), a user controller's own
names, and bad reports refused naming them."""

from __future__ import annotations

import numpy as np
import pytest

import mobicoop
from mobicoop.controllers import Command, Controller, DynamicHybridController
from mobicoop.exceptions import SimulationError
from mobicoop.scenario import cached_system, make_trajectory

DURATION_S = 0.5


@pytest.fixture(scope="module")
def setting():
    system = cached_system("puma560", 2)
    return system, make_trajectory(system, check=False)


def test_the_qp_reports_each_command_and_the_log_keeps_it(setting, tmp_path):
    """Allocation limits at 90 % of the peak torques of an unlimited run: the QP meets
    them at some instants and not at others (92 of 500 here); each command says which,
    with its violation."""
    system, traj = setting
    sim = mobicoop.Simulator(system)
    free = sim.run(DynamicHybridController(system, traj, load_distribution="qp"), DURATION_S, 1000.0)
    assert set(free.reports) == {"allocation_feasible", "allocation_fallback", "allocation_violation_Nm"}
    assert (free.reports["allocation_feasible"] == 1.0).all()
    limits = 0.9 * np.abs(free.tau_commanded).max(axis=0) + 1e-3
    ctrl = DynamicHybridController(system, traj, load_distribution="qp")
    ctrl.allocation_limits = limits
    r = sim.run(ctrl, DURATION_S, 1000.0)
    rep = r.reports
    feasible, fallback, violation = (
        rep[k] for k in ("allocation_feasible", "allocation_fallback", "allocation_violation_Nm")
    )
    assert not np.isnan(feasible).any() and len(feasible) == len(r.t)
    n_bad = int((feasible == 0.0).sum())
    assert 0 < n_bad < len(feasible), n_bad  # the case pushes: both kinds of instant
    assert (fallback[feasible == 0.0] == 1.0).all()
    assert (violation[feasible == 0.0] > 0.0).all() and (violation[feasible == 1.0] == 0.0).all()
    # after a fallback the command is clipped to the allocation limits
    late = fallback == 1.0
    assert (np.abs(r.tau_commanded[late]) <= limits + 1e-9).all()
    # the logged instants are a part of what the controller counted (the hold before t = 0 too)
    assert n_bad <= r.metadata["allocation"]["infeasible"]
    back = mobicoop.SimulationResult.load(r.save(tmp_path / "qp.npz"))
    for k, v in rep.items():
        np.testing.assert_array_equal(back.reports[k], v)


def test_other_distributions_report_nothing(setting):
    system, traj = setting
    r = mobicoop.Simulator(system).run(DynamicHybridController(system, traj), 0.05, 1000.0)
    assert r.reports == {}


class Reporting(Controller):
    """Zero torque (the arms sag: enough for a few instants) and a report of its own."""

    def __init__(self, system, report):
        self.nr, self.report, self.k = system.nv_robot, report, 0

    def reset(self, system, period_s):
        self.k = 0

    def compute(self, meas):
        self.k += 1
        rep = self.report(self.k) if callable(self.report) else self.report
        return Command(np.zeros(self.nr), report=rep)


def test_a_user_controllers_report_is_logged(setting):
    system, _ = setting
    # every third instant only: NaN at the others
    ctrl = Reporting(system, lambda k: {"phase": k % 3, "busy": True} if k % 3 == 0 else None)
    r = mobicoop.Simulator(system).run(ctrl, 0.02, 1000.0, settle_s=0.0)
    phase = r.reports["phase"]
    assert len(phase) == len(r.t) and np.isnan(phase).sum() == (len(r.t) * 2 + 2) // 3
    assert np.nanmax(r.reports["busy"]) == 1.0


@pytest.mark.parametrize(
    "report, message",
    [
        ({"bad key": 1.0}, "report name 'bad key' is not an identifier"),
        ({"_hidden": 1.0}, "report name '_hidden' is not an identifier"),
        ({"x": "fast"}, "report 'x' is a str, not a number"),
        ({f"k{i}": 0.0 for i in range(17)}, "has 17 names; at most 16"),
        ([("x", 1.0)], "is a list, not a mapping"),
    ],
)
def test_a_bad_report_is_refused_naming_it(setting, report, message):
    system, _ = setting
    with pytest.raises(SimulationError, match=message):
        mobicoop.Simulator(system).run(Reporting(system, report), 0.01, 1000.0, settle_s=0.0)


def test_a_report_beyond_the_float_range_or_too_many_series_is_refused(setting):
    system, _ = setting
    with pytest.raises(SimulationError, match="'big' is beyond the float range"):
        mobicoop.Simulator(system).run(Reporting(system, {"big": 10**400}), 0.01, 1000.0, settle_s=0.0)
    # a new name every instant: each would be a series of the whole run
    ctrl = Reporting(system, lambda k: {f"flag{k}": 1.0})
    with pytest.raises(SimulationError, match="more than 64 series in one run"):
        mobicoop.Simulator(system).run(ctrl, 0.1, 1000.0, settle_s=0.0)
