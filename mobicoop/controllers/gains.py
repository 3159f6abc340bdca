"""Controller gains as frozen dataclasses, with units; the same defaults for every scenario.

Dynamic controller (eqs. 19, 20, 27): after feedback linearisation each motion error
obeys e_ddot + Kv e_dot + Kp e = 0, so Kp = omega_n^2 [1/s^2] and Kv = 2 zeta omega_n
[1/s]. Default omega_n = 20 rad/s, zeta = 1 (critically damped, 0.3 s settling), for the
object and the platform. The internal-wrench integral gain K_i = 50 1/s (time constant
20 ms); its forward-Euler sampling needs |1 - K_i T| < 1, i.e. a control rate above
K_i / 2 = 25 Hz; the sampled PD needs omega_n T well below 2. The same omega_n, zeta
and K_i serve both controllers (with omega_n = 30 rad/s and K_i = 100 1/s the kinematic
controller went unstable at 200 Hz at a quarter speed with +-30 % errors: its stiffness
acts through the arms' small wrist inertias without model-based decoupling).

Kinematic controller (eqs. 32-34): gains are forces per error, so they carry an inertia.
We match closed-loop stiffness with the dynamic controller: K2 = Lambda omega_n^2 and
K1 = Lambda 2 zeta omega_n, with Lambda the apparent inertia of the closed chain at the
object (platform held; computed at the initial configuration from the controller's
model), and K3, K4 likewise with the apparent inertia of the whole system at the
platform. Same omega_n, zeta and K_i as the dynamic controller.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..exceptions import ConfigurationError

__all__ = ["ServoGains", "DynamicGains", "KinematicGains"]


def _positive(name, value):
    if isinstance(value, bool) or not (isinstance(value, int | float) and value > 0):
        raise ConfigurationError(f"gain {name} must be a positive number, got {value!r}")


@dataclass(frozen=True)
class ServoGains:
    """Closed-loop frequencies shared by both controllers.

    Attributes:
        object_omega: Natural frequency of the object servo [rad/s].
        object_zeta: Its damping ratio [-].
        platform_omega, platform_zeta: Same for the platform servo.
        integral: K_i of the internal-wrench integral servo (eqs. 27, 33) [1/s].
        null_omega, null_zeta: The null-space posture task of redundant arms (n_i > 6):
            natural frequency [rad/s] and damping ratio toward the nominal posture q0.
        limit_margin: Joint-limit avoidance acts within this distance of a limit [rad or m].
        tracking_time: T_t of the internal-wrench servo's back-calculation anti-windup [s]
            (:mod:`mobicoop.controllers.force_servo`): how fast the integral unwinds along a
            direction the actuators cannot deliver; 20 ms = 1 / K_i at the default K_i.
    """

    object_omega: float = 20.0
    object_zeta: float = 1.0
    platform_omega: float = 20.0
    platform_zeta: float = 1.0
    integral: float = 50.0
    null_omega: float = 5.0
    null_zeta: float = 1.0
    limit_margin: float = 0.15
    tracking_time: float = 0.02

    def __post_init__(self):
        for k, v in self.__dict__.items():
            _positive(k, v)
        import math

        for k, v in self.__dict__.items():
            if not math.isfinite(v):
                raise ConfigurationError(f"gain {k} must be finite, got {v!r}")

    @classmethod
    def from_dict(cls, values: dict):
        """Gains from a dict of field names (for example a ``--gains FILE.json`` object);
        :class:`ConfigurationError` names unknown fields and the valid ones."""
        if not isinstance(values, dict):
            raise ConfigurationError(f"gains must be a JSON object of fields, got {type(values).__name__}")
        valid = [f for f in cls.__dataclass_fields__]
        bad = sorted(set(values) - set(valid))
        if bad:
            raise ConfigurationError(f"unknown gain fields {bad}; valid: {valid}")
        return cls(**values)

    def as_dict(self) -> dict:
        """The fields as a plain dict (for metadata)."""
        return {k: float(v) for k, v in self.__dict__.items()}


@dataclass(frozen=True)
class DynamicGains(ServoGains):
    """Gains of the dynamic hybrid controller: object servo (eq. 20), platform servo
    (eq. 19), integral internal-wrench servo (eq. 27). Kp = omega^2, Kv = 2 zeta omega."""

    @property
    def Kp2(self) -> float:
        return self.object_omega**2

    @property
    def Kv2(self) -> float:
        return 2 * self.object_zeta * self.object_omega

    @property
    def Kp1(self) -> float:
        return self.platform_omega**2

    @property
    def Kv1(self) -> float:
        return 2 * self.platform_zeta * self.platform_omega


@dataclass(frozen=True)
class KinematicGains(ServoGains):
    """Gains of the kinematic hybrid controller, as closed-loop frequencies: the force
    gains K1, K2 (eq. 32) and K3, K4 (eq. 34) are built from these and the apparent
    inertias (module docstring); K_i is that of eq. (33)."""
