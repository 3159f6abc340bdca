"""The compiled cycles' model and data, each behind one reference.

A fused cycle (``dynamic_cycle``, ``kinematic_cycle``) takes five arguments: its
*model*, its *data*, the *kinematics* Pinocchio computed at the measured state, the
*desired* sample (:class:`~mobicoop.model.trajectory.TrajectorySample`) and the
*measurement* ``(q, v, f_h)``.

* A cycle model holds what is fixed during a run: the kinematic tables of the system and
  the controller's model, the object's mass and inertia, the gains, the load
  distribution's code, the force servo's period, gain and back-calculation factor, and
  the limits the anti-windup knows. :class:`DynamicCycleModel` and
  :class:`KinematicCycleModel`; a controller builds its own at the first fused cycle of a
  run (again when its gains object is replaced).
* :class:`CycleData` holds what a cycle changes: the internal-wrench integral, the
  anti-windup excess and whether the servo integrates (``started[0]``, False at a run's
  first cycle). They are the arrays of the controller's
  :class:`~mobicoop.controllers.force_servo.InternalWrenchServo`, not copies: the Python
  steps and the compiled cycle advance the same state.

Numba unboxes a structure reference as one pointer where it unboxes a tuple field by
field, so the grouping costs no time per call (docs/development.md); the
model/data pair is also the seam where a backend running many control periods per call
would plug in without changing the Python side.
"""

from __future__ import annotations

from numba.core import types
from numba.experimental import structref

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

#: The dynamic cycle's model: kinematic tables; the object's mass [kg], body inertia
#: [kg m^2] and gravity [m/s^2] in the controller's model; the platform (Kp1, Kv1) and
#: object (Kp2, Kv2) servo gains; the acceleration resolution (0 eq. 17, 1 stacked).
DYNAMIC_FIELDS = (
    "tables",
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

#: The kinematic cycle's model: kinematic tables; the object (K1, K2, 6 x 6) and platform
#: (K3, K4, 3 x 3) gains, the object orientation R0 they were built at and whether they
#: turn with the object (``rotate``); the weight compensation f_g (6,) [N]; the
#: null-space posture task (q index of each robot v entry, nominal q, K_n, D_n).
KINEMATIC_FIELDS = (
    "tables",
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


class _Struct(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


@structref.register
class _DynamicModelType(_Struct):
    pass


@structref.register
class _KinematicModelType(_Struct):
    pass


@structref.register
class _DataType(_Struct):
    pass


class DynamicCycleModel(structref.StructRefProxy):
    """The dynamic cycle's model (:data:`DYNAMIC_FIELDS`, module docstring)."""


class KinematicCycleModel(structref.StructRefProxy):
    """The kinematic cycle's model (:data:`KINEMATIC_FIELDS`, module docstring)."""


class CycleData(structref.StructRefProxy):
    """A cycle's data: ``integral``, ``excess`` (6(L-1),) and ``started`` (1,) bool
    (module docstring)."""


structref.define_proxy(DynamicCycleModel, _DynamicModelType, list(DYNAMIC_FIELDS))
structref.define_proxy(KinematicCycleModel, _KinematicModelType, list(KINEMATIC_FIELDS))
structref.define_proxy(CycleData, _DataType, ["integral", "excess", "started"])
