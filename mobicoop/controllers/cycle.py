"""The compiled cycles' model and data.

A fused cycle (``dynamic_cycle``, ``kinematic_cycle``) takes six arguments: the
system's kinematic *tables* (:class:`~mobicoop.kernels.chains.CompiledTables`), its
*model*, its *data*, the *kinematics* Pinocchio computed at the measured state, the
*desired* sample (:class:`~mobicoop.model.trajectory.TrajectorySample`) and the
*measurement* ``(q, v, f_h)``.

* A cycle model holds what is fixed during a run: the object's mass and inertia, the gains, the load
  distribution's code, the force servo's period, gain and back-calculation factor, and
  the limits the anti-windup knows. :class:`DynamicCycleModel` and
  :class:`KinematicCycleModel`; a controller builds its own at the first fused cycle of a
  run (again when its gains object is replaced).
* :class:`CycleData` holds what a cycle changes: the internal-wrench integral, the
  anti-windup excess and whether the servo integrates (``started[0]``, False at a run's
  first cycle). They are the arrays of the controller's
  :class:`~mobicoop.controllers.force_servo.InternalWrenchServo`, not copies: the Python
  steps and the compiled cycle advance the same state.

They are NamedTuples: Numba unboxes them field by field, as it did the separate
arguments before. A structure reference would unbox as one pointer, but its
constructor is compiled again in every process (about 0.2 s per structure, not
cacheable); the tables stay one (built once per controller) and go as their own
argument, because a structure reference inside a NamedTuple is typed in Python at
every call (about 34 us). The model/data
pair is also the seam where a backend running many control periods per call would plug
in without changing the Python side.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

__all__ = [
    "DynamicCycleModel",
    "KinematicCycleModel",
    "CycleData",
    "FORCE_FIELDS",
    "DYNAMIC_FIELDS",
    "KINEMATIC_FIELDS",
]

#: The force part's constants, in both models: integral gain K_i [1/s], the distribution
#: code, the limits [N, N m] and whether they bound anything (``back``), the control
#: period T [s] and the back-calculation factor min(1, T / T_t) / K_i [s].
FORCE_FIELDS = ("Ki", "dist", "limits", "back", "period", "unwind")

#: The dynamic cycle's model: the object's mass [kg], body inertia
#: [kg m^2] and gravity [m/s^2] in the controller's model; the platform (Kp1, Kv1) and
#: object (Kp2, Kv2) servo gains; the acceleration resolution (0 eq. 17, 1 stacked).
DYNAMIC_FIELDS = (
    "mass",
    "I_body",
    "gravity",
    "Kp1",
    "Kv1",
    "Kp2",
    "Kv2",
    "resolution",
    *FORCE_FIELDS,
)

#: The kinematic cycle's model: the object (K1, K2, 6 x 6) and platform
#: (K3, K4, 3 x 3) gains, the object orientation R0 they were built at and whether they
#: turn with the object (``rotate``); the weight compensation f_g (6,) [N]; the
#: null-space posture task (q index of each robot v entry, nominal q, K_n, D_n).
KINEMATIC_FIELDS = (
    "K1",
    "K2",
    "K3",
    "K4",
    "R0",
    "rotate",
    "f_g",
    "iq",
    "q_nom",
    "K_n",
    "D_n",
    *FORCE_FIELDS,
)


class DynamicCycleModel(NamedTuple):
    """The dynamic cycle's model (:data:`DYNAMIC_FIELDS`, module docstring)."""

    mass: float
    I_body: np.ndarray
    gravity: np.ndarray
    Kp1: Any
    Kv1: Any
    Kp2: Any
    Kv2: Any
    resolution: int
    Ki: float
    dist: int
    limits: np.ndarray
    back: bool
    period: float
    unwind: float


class KinematicCycleModel(NamedTuple):
    """The kinematic cycle's model (:data:`KINEMATIC_FIELDS`, module docstring)."""

    K1: np.ndarray
    K2: np.ndarray
    K3: np.ndarray
    K4: np.ndarray
    R0: np.ndarray
    rotate: bool
    f_g: np.ndarray
    iq: np.ndarray
    q_nom: np.ndarray
    K_n: Any
    D_n: Any
    Ki: float
    dist: int
    limits: np.ndarray
    back: bool
    period: float
    unwind: float


class CycleData(NamedTuple):
    """A cycle's data: ``integral``, ``excess`` (6(L-1),) and ``started`` (1,) bool
    (module docstring)."""

    integral: np.ndarray
    excess: np.ndarray
    started: np.ndarray


assert DynamicCycleModel._fields == DYNAMIC_FIELDS and KinematicCycleModel._fields == KINEMATIC_FIELDS
