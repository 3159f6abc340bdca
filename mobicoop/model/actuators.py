"""The robot's actuators in the plant: effort limits, saturation, joint friction and the
computation/communication delay between a measurement and the torque it produces.

Every imperfection is an option, off (or "report only") by default, so that the report's
experiments stay as they are (:class:`ActuatorSpec`).

* Effort limits: the arms' joint efforts from their descriptions (the PUMA 560's are the
  AKB ratings in ``models/urdf/puma560.urdf``: 97.6, 186.4, 89.4, 24.2, 20.1, 21.3 N m),
  and drive limits for the platform (:data:`PLATFORM_DRIVE_LIMITS`: force along its own
  x and y [N], yaw torque [N m]). ``torque_limits="report"`` applies the commanded torque
  and only measures the excess; ``"saturate"`` clips the command at the limits.
* Friction (``friction=True``), unknown to the controllers' models: viscous b v and
  Coulomb c tanh(v / v_s) on every arm joint (v_s = 0.01 rad/s smooths the sign for the
  explicit integrator). PUMA 560 values: the motor-side viscous and Coulomb coefficients
  of Armstrong, Khatib & Burdick (ICRA 1986) and B. Armstrong, "Friction: experimental
  determination, modeling and compensation" (ICRA 1988), as tabulated with the gear
  ratios in Corke's Robotics Toolbox (``mdl_puma560``), reflected to the links (b G^2,
  |c| G, the mean of the positive and negative Coulomb levels). Other arms: a stated
  rule, viscous 0.5 % and Coulomb 2 % of the joint's effort limit (per rad/s, in N m).
* Delay (``delay_steps=K``): the torque computed from the measurement at instant k reaches
  the plant at instant k + K (K = 0: at once). Before the first command has arrived, the
  plant holds the command that the controller gives at rest (the simulator's dry call).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from ..exceptions import ConfigurationError
from ..kernels.linalg import jit

__all__ = [
    "ActuatorSpec",
    "Actuators",
    "TORQUE_LIMIT_MODES",
    "PLATFORM_DRIVE_LIMITS",
    "effort_limits",
    "friction_coefficients",
    "friction_torque",
]

TORQUE_LIMIT_MODES = ("report", "saturate")
#: Default platform drive limits: force along its x and y [N], yaw torque [N m] (sized for
#: the 40 kg platform carrying two PUMAs and the 10 kg block: 1 m/s^2 of the whole ~130 kg
#: system needs about 130 N).
PLATFORM_DRIVE_LIMITS = (400.0, 400.0, 150.0)
#: PUMA 560 link-side friction, joints 1..6 (module docstring): viscous [N m s/rad] and
#: Coulomb [N m].
PUMA560_VISCOUS = tuple(
    b * g * g
    for b, g in zip(
        (1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6),
        (62.6111, 107.815, 53.7063, 76.0364, 71.923, 76.686),
        strict=True,
    )
)
PUMA560_COULOMB = tuple(
    0.5 * (cp + cn) * g
    for cp, cn, g in zip(
        (0.395, 0.126, 0.132, 11.2e-3, 9.26e-3, 3.96e-3),
        (0.435, 0.071, 0.105, 16.9e-3, 14.5e-3, 10.5e-3),
        (62.6111, 107.815, 53.7063, 76.0364, 71.923, 76.686),
        strict=True,
    )
)
_V_SMOOTH = 0.01  # rad/s


def effort_limits(system) -> np.ndarray:
    """(nv_robot,) actuator limits in the robot's v order: the platform's three drives
    (:data:`PLATFORM_DRIVE_LIMITS`) then every arm joint's effort [N, N m]."""
    lim = getattr(system, "effort_limits", None)
    if lim is not None:
        return np.asarray(lim, float)
    model = system.model
    vr = system.v_robot
    out = np.array(model.effortLimit[vr], float)
    out[:3] = PLATFORM_DRIVE_LIMITS
    return out


def friction_coefficients(system) -> tuple[np.ndarray, np.ndarray]:
    """(viscous [N m s/rad], Coulomb [N m]) per robot v entry, zero on the platform."""
    b = np.zeros(system.nv_robot)
    c = np.zeros(system.nv_robot)
    lim = effort_limits(system)
    iv = system.v_platform.start
    arms = getattr(system.spec, "arms", None) or (system.spec.arm,) * system.n_arms
    for arm, vs in zip(arms, system.v_arms, strict=True):
        sl = slice(vs.start - iv, vs.stop - iv)
        if arm.name == "puma560":
            b[sl], c[sl] = PUMA560_VISCOUS, PUMA560_COULOMB
        else:
            b[sl], c[sl] = 0.005 * lim[sl], 0.02 * lim[sl]
    return b, c


@jit
def friction_torque(v_robot, viscous, coulomb):
    """Joint friction (nv_robot,) opposing the motion: b v + c tanh(v / 0.01 rad/s) [N m]."""
    out = np.empty(v_robot.shape[0])
    for k in range(v_robot.shape[0]):
        out[k] = viscous[k] * v_robot[k] + coulomb[k] * math.tanh(v_robot[k] / _V_SMOOTH)
    return out


@dataclass(frozen=True)
class ActuatorSpec:
    """Actuator options of the plant (module docstring).

    Attributes:
        torque_limits: "report" (apply the command, measure the excess) or "saturate".
        friction: Joint friction in the plant.
        delay_steps: K control periods between a measurement and its torque (>= 0).
    """

    torque_limits: str = "report"
    friction: bool = False
    delay_steps: int = 0

    def __post_init__(self):
        if self.torque_limits not in TORQUE_LIMIT_MODES:
            raise ConfigurationError(
                f"unknown torque-limit mode {self.torque_limits!r}; valid choices: {list(TORQUE_LIMIT_MODES)}"
            )
        if not isinstance(self.friction, bool):
            raise ConfigurationError(f"friction must be true or false, got {self.friction!r}")
        k = self.delay_steps
        if isinstance(k, bool) or not isinstance(k, int | np.integer) or not 0 <= k <= 1000:
            raise ConfigurationError(f"delay steps must be an integer in [0, 1000], got {k!r}")


class Actuators:
    """The actuators of one run: delay line, saturation and friction.

    Args:
        system: The plant. spec: :class:`ActuatorSpec`.
    """

    def __init__(self, system, spec: ActuatorSpec | None = None):
        self.spec = spec or ActuatorSpec()
        self.limits = effort_limits(system)
        self.saturate = self.spec.torque_limits == "saturate"
        self.viscous: np.ndarray | None
        self.coulomb: np.ndarray | None
        if self.spec.friction:
            self.viscous, self.coulomb = friction_coefficients(system)
        else:
            self.viscous = self.coulomb = None
        self._line: deque = deque()

    def reset(self, rest_command: np.ndarray) -> None:
        """Fill the delay line with the command at rest."""
        self._line = deque([np.array(rest_command, float)] * self.spec.delay_steps)

    def apply(self, tau_cmd: np.ndarray) -> np.ndarray:
        """The actuator torque (nv_robot,) this instant: the command of K instants ago,
        clipped at the limits under "saturate"."""
        if self.spec.delay_steps:
            self._line.append(np.array(tau_cmd, float))
            tau = self._line.popleft()
        else:
            tau = tau_cmd
        if self.saturate:
            tau = np.clip(tau, -self.limits, self.limits)
        return tau

    def friction(self, v_robot: np.ndarray) -> np.ndarray | None:
        """Friction torque (nv_robot,) at the robot velocity, or None without friction."""
        if self.viscous is None:
            return None
        return friction_torque(v_robot, self.viscous, self.coulomb)
