"""The impedance controller's steps path computes what it computed with NumPy's cross
product and LAPACK's solve (the compiled cross3 and cholesky_solve in their place): the
same run on a fixed seed."""

import numpy as np
import pytest

import mobicoop.controllers.impedance as impedance
from mobicoop.scenario import run_scenario


@pytest.mark.parametrize("grasp", ["rigid", "compliant"])
def test_impedance_run_unchanged_by_the_compiled_cross(grasp, monkeypatch):
    opts = dict(controller="impedance", grasp=grasp, inertia_error=0.3, seed=3, duration_s=0.15)
    now = run_scenario(**opts)
    monkeypatch.setattr(impedance, "cross3", np.cross)  # the previous behaviour
    monkeypatch.setattr(impedance, "cholesky_solve", np.linalg.solve)
    before = run_scenario(**opts)
    assert len(now.arrays["t"]) == len(before.arrays["t"]) > 100
    for key in ("q", "v", "tau_commanded", "f_h"):
        a, b = now.arrays[key], before.arrays[key]
        # relative to the series' largest value: a stiff grasp spring (1e7 N/m) turns a
        # rounding difference of the solve (1e-16 m) into 1e-9 N on a component near 0
        assert np.max(np.abs(a - b)) <= 1e-9 * np.max(np.abs(b)), key
    assert np.abs(now.arrays["tau_commanded"]).max() > 1.0  # the controller did act


def test_contact_task_unchanged_by_the_compiled_cross(monkeypatch):
    from mobicoop.studies.grasp_study import contact_task

    now = contact_task(duration_s=0.15, settle_s=0.0)
    monkeypatch.setattr(impedance, "cross3", np.cross)
    monkeypatch.setattr(impedance, "cholesky_solve", np.linalg.solve)
    before = contact_task(duration_s=0.15, settle_s=0.0)
    np.testing.assert_allclose(
        now.arrays["tau_commanded"], before.arrays["tau_commanded"], rtol=1e-9, atol=1e-9
    )
    np.testing.assert_allclose(now.arrays["q"], before.arrays["q"], rtol=1e-9, atol=1e-12)
