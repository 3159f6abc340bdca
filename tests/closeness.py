"""The one closeness check of the suite."""

from __future__ import annotations

import numpy as np


def close(actual, expected, rtol=1e-11, atol=1e-12, what=""):
    """|a - e| <= atol + rtol |e| elementwise, with the worst entry named on failure."""
    a, e = np.asarray(actual, float), np.asarray(expected, float)
    assert a.shape == e.shape, f"{what}: shape {a.shape} != {e.shape}"
    err = np.abs(a - e)
    tol = atol + rtol * np.abs(e)
    assert np.all(err <= tol), (
        f"{what}: max error {err.max():.3g} (at {np.unravel_index(np.argmax(err - tol), err.shape)})"
    )
