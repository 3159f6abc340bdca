"""Six-axis force/torque sensors at the wrists.

Each sensor reports the wrench that arm i applies to the object, expressed in the
sensor's own frame ``arm{i}_ft_sensor`` at its origin (an ideal sensor whose gripper
load is compensated), plus optional Gaussian noise and a constant bias, drawn from a
seeded generator. :meth:`FTSensors.to_world` maps readings back to the grasp point in
world axes, as a controller would with its kinematics.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .exceptions import ConfigurationError
from .grasp import cross

__all__ = ["FTSensorSpec", "FTSensors"]


@dataclass(frozen=True)
class FTSensorSpec:
    """Sensor imperfections.

    Attributes:
        force_noise_N, moment_noise_Nm: Standard deviation of white Gaussian noise.
        bias: Constant bias (6,) added to every reading, sensor axes [N, N m].
        seed: Seed of the noise generator.
    """

    force_noise_N: float = 0.0
    moment_noise_Nm: float = 0.0
    bias: tuple[float, ...] = (0.0,) * 6
    seed: int = 0

    def __post_init__(self):
        if self.force_noise_N < 0 or self.moment_noise_Nm < 0:
            raise ConfigurationError(
                f"sensor noise must be >= 0, got {self.force_noise_N}, {self.moment_noise_Nm}"
            )
        if len(self.bias) != 6:
            raise ConfigurationError(f"sensor bias needs 6 values, got {len(self.bias)}")


class FTSensors:
    """The L wrist sensors of one system."""

    def __init__(self, n_arms: int, spec: FTSensorSpec | None = None):
        self.spec = spec or FTSensorSpec()
        self.n_arms = n_arms
        self._rng = np.random.default_rng(self.spec.seed)
        self._sigma = np.array([self.spec.force_noise_N] * 3 + [self.spec.moment_noise_Nm] * 3)
        self._bias = np.asarray(self.spec.bias, float)
        self._noisy = bool(np.any(self._sigma > 0))
        self._zeros = np.zeros((n_arms, 6))  # shared: callers must not write into it

    @property
    def bias(self) -> np.ndarray:
        """(6,) constant bias, sensor axes [N, N m]."""
        return self._bias

    def noise(self) -> np.ndarray:
        """(L, 6) the noise of the next reading [N, N m]: shared zeros (not to be modified)
        for noise-free sensors, else the next draw of the seeded generator (the draw :meth:`read` makes)."""
        if self._noisy:
            return self._rng.standard_normal((self.n_arms, 6)) * self._sigma
        return self._zeros

    def read(self, f_h_world: np.ndarray, grasp_poses, sensor_poses) -> np.ndarray:
        """Readings (L, 6) in sensor frames from true wrenches at the grasp points.

        Args:
            f_h_world: (L, 6) wrenches on the object at the grasp points, world axes.
            grasp_poses, sensor_poses: world placements of ``arm{i}_grasp`` and
                ``arm{i}_ft_sensor``.
        """
        out = np.empty((self.n_arms, 6))
        for i in range(self.n_arms):
            # world (at grasp point) -> sensor frame at sensor origin:
            # f_s = R^T f, n_s = R^T (n + (p_grasp - p_sensor) x f)
            Rt = sensor_poses[i].rotation.T
            f = f_h_world[i, :3]
            lever = grasp_poses[i].translation - sensor_poses[i].translation
            out[i, :3] = Rt @ f
            out[i, 3:] = Rt @ (f_h_world[i, 3:] + cross(lever, f))
        out += self._bias
        if self._noisy:
            out += self.noise()
        return out

    @staticmethod
    def to_world(readings: np.ndarray, grasp_poses, sensor_poses) -> np.ndarray:
        """Readings (L, 6) back to the grasp points in world axes (the inverse map)."""
        out = np.empty_like(readings)
        for i in range(len(readings)):
            R = sensor_poses[i].rotation
            p = grasp_poses[i].translation - sensor_poses[i].translation  # world axes
            f = R @ readings[i, :3]
            n_sensor_origin = R @ readings[i, 3:]
            out[i, :3] = f
            out[i, 3:] = n_sensor_origin - cross(p, f)
        return out
