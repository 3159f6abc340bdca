"""The compiled Jlog6 (mobicoop.kernels.lie.jlog6) against Pinocchio's."""

import numpy as np
import pinocchio as pin
import pytest

from mobicoop.kernels.lie import jlog6

# rotation angles [rad]: zero, the series branch (< 1e-2), both sides of its edge, large, near pi
ANGLES = [0.0, 1e-12, 1e-9, 1e-6, 1e-4, 5e-3, 0.0099, 0.0101, 0.05, 0.5, 1.5, 2.5, 3.0]


@pytest.mark.parametrize("angle", ANGLES)
def test_jlog6_matches_pinocchio(angle):
    rng = np.random.default_rng(int(1e6 * angle) % 1000)
    for _ in range(5):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        R = pin.exp3(angle * axis)
        p = rng.normal(scale=0.5, size=3)
        ref = pin.Jlog6(pin.SE3(R, p))
        np.testing.assert_allclose(jlog6(R, p), ref, rtol=0, atol=1e-12)


@pytest.mark.parametrize("gap", [1e-2, 2e-3])
def test_jlog6_near_pi(gap):
    """Near pi the logarithm itself loses digits (1 / sin t): a relative 1e-11 there."""
    rng = np.random.default_rng(7)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    R, p = pin.exp3((np.pi - gap) * axis), rng.normal(size=3)
    ref = pin.Jlog6(pin.SE3(R, p))
    np.testing.assert_allclose(jlog6(R, p), ref, rtol=0, atol=1e-11 * np.abs(ref).max())


def test_jlog6_inverts_jexp6():
    """Jlog6(exp6(nu)) Jexp6(nu) = I: the derivative of the logarithm, not only Pinocchio's copy."""
    rng = np.random.default_rng(3)
    for _ in range(10):
        nu = rng.normal(scale=0.5, size=6)  # |w| < pi: log6(exp6(nu)) = nu
        M = pin.exp6(pin.Motion(nu))
        prod = jlog6(M.rotation, M.translation) @ pin.Jexp6(pin.Motion(nu))
        np.testing.assert_allclose(prod, np.eye(6), rtol=0, atol=1e-12)
