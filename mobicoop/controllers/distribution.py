r"""A load distribution as one object: its motion-inducing inverse G#.

:mod:`mobicoop.kernels.distribution` derives that a load distribution is fully given by
one matrix G# (6L x 6) with W G# = I_6, from which both of its uses follow:

.. math::

    \text{split:}\quad f_h = G^\# f_b + \bar W^{-1} N f_{int}, \qquad
    \text{measured:}\quad f_{int} = N^+ \bar W (f_h - G^\# W f_h).

A :class:`LoadDistribution` is that object. The controller's force servo measures the
internal wrench with its :meth:`~LoadDistribution.internal`, its force part splits with
its :meth:`~LoadDistribution.split`, its anti-windup maps the saturated command back
with the same :meth:`~LoadDistribution.internal`, and the simulator's metrics judge the
true grasp wrenches with it too: a distribution of the user's own is consistent in all
four places by construction (the split and the measured form are exact inverses, the
derivation in :mod:`mobicoop.kernels.distribution`).

Write your own by subclassing and giving :meth:`~LoadDistribution.motion_inverse`::

    class Weighted(LoadDistribution):
        name = "weighted"
        def motion_inverse(self, s):   # s (L, 3): grasp offsets from {E}, world axes [m]
            ...                        # G# (6L, 6), W G# = I_6

and pass an instance as ``load_distribution`` to a built-in controller. The built-in
names (:data:`mobicoop.kernels.distribution.DISTRIBUTIONS`) are :class:`NamedDistribution`
objects whose methods are the compiled formulas; a controller whose distribution has
no compiled ``code`` runs its force part in Python (its motion part stays compiled).

Conventions: f_h (L, 6) or (6L,) applied BY arm i ON the object at its grasp point, world
axes [N, N m]; f_b (6,) the wrench the arms must apply on the object at {E}, world axes;
f_int (6(L-1),) internal-wrench coordinates (report's basis N, eq. 25).
"""

from __future__ import annotations

import numpy as np

from ..exceptions import ConfigurationError
from ..kernels import distribution as kd
from ..kernels.grasp import basis_apply, basis_pinv_apply, from_com, resultant, to_com

__all__ = ["LoadDistribution", "NamedDistribution", "as_distribution", "distribution_record"]

#: Largest |W G# - I_6| a distribution may show at the grasp offsets of a run.
MOTION_INVERSE_TOL = 1e-9


class LoadDistribution:
    """A load distribution given by its motion-inducing inverse G# (module docstring).

    Subclass it and define :meth:`motion_inverse`; :meth:`split` and :meth:`internal`
    follow from it. ``name`` is recorded in the result's metadata with the class path.
    """

    #: The name recorded in the metadata (with the class path).
    name: str = "custom"
    #: Int code of the compiled formulas (:data:`mobicoop.kernels.distribution.DISTRIBUTION_CODES`)
    #: for the built-ins; None for a distribution of the user's own (run in Python).
    code: int | None = None

    def motion_inverse(self, s: np.ndarray) -> np.ndarray:
        """G# (6L, 6) at the grasp offsets ``s`` (L, 3) from {E}, world axes [m]: the grasp
        wrenches (stacked, grasp points, world axes) of each unit object wrench at {E};
        W G# = I_6."""
        raise NotImplementedError(f"{type(self).__name__} must define motion_inverse(s)")

    def motion(self, f_b: np.ndarray, s: np.ndarray) -> np.ndarray:
        """G# f_b as (L, 6): the grasp wrenches that apply the object wrench f_b (6,) at {E}
        with no internal wrench."""
        s = np.ascontiguousarray(s, dtype=float)
        return (self.motion_inverse(s) @ np.asarray(f_b, float)).reshape(s.shape[0], 6)

    def split(self, f_b: np.ndarray, f_int: np.ndarray, s: np.ndarray) -> np.ndarray:
        """f_h (6L,) = G# f_b + W_bar^-1 N f_int (eqs. 25, 26, 31 for the report's G#)."""
        s = np.ascontiguousarray(s, dtype=float)
        L = s.shape[0]
        null = from_com(basis_apply(np.ascontiguousarray(f_int, dtype=float), L), s)
        return (self.motion(f_b, s) + null).reshape(6 * L)

    def internal(self, f_h: np.ndarray, s: np.ndarray) -> np.ndarray:
        """f_int (6(L-1),) = N^+ W_bar (f_h - G# W f_h): the internal wrench of the grasp
        wrenches f_h (L, 6) in this distribution's definition (the exact left inverse of
        :meth:`split`)."""
        s = np.ascontiguousarray(s, dtype=float)
        f = np.ascontiguousarray(f_h, dtype=float).reshape(s.shape[0], 6)
        return basis_pinv_apply(to_com(f - self.motion(resultant(f, s), s), s))

    def check(self, s: np.ndarray) -> None:
        """:class:`ConfigurationError` unless G# at ``s`` has shape (6L, 6), is finite and
        satisfies W G# = I_6 to :data:`MOTION_INVERSE_TOL` (every split then realises the
        object wrench)."""
        s = np.ascontiguousarray(s, dtype=float)
        L = s.shape[0]
        G = np.asarray(self.motion_inverse(s), float)
        label = f"load distribution {self.name!r} ({type(self).__name__})"
        if G.shape != (6 * L, 6) or not np.isfinite(G).all():
            raise ConfigurationError(
                f"{label}: motion_inverse(s) must be a finite ({6 * L}, 6) array, got shape {G.shape}"
            )
        WG = np.column_stack([resultant(np.ascontiguousarray(G[:, k].reshape(L, 6)), s) for k in range(6)])
        err = float(np.abs(WG - np.eye(6)).max())
        if not err <= MOTION_INVERSE_TOL:
            raise ConfigurationError(
                f"{label}: W G# differs from the identity by {err:.3g} (at most "
                f"{MOTION_INVERSE_TOL:g}): its splits would not apply the object wrench"
            )

    def record(self) -> str | dict:
        """What the metadata records: ``{"name", "class"}`` (a built-in: its name)."""
        cls = type(self)
        return {"name": self.name, "class": f"{cls.__module__}.{cls.__qualname__}"}

    def __repr__(self) -> str:
        return f"{type(self).__name__}(name={self.name!r})"


class NamedDistribution(LoadDistribution):
    """A built-in distribution (:data:`mobicoop.kernels.distribution.DISTRIBUTIONS`): its
    methods are the compiled formulas of :mod:`mobicoop.kernels.distribution` (``qp``: the
    non-squeezing definition, its torque-aware split is the controller's QP)."""

    def __init__(self, name: str):
        self.name = kd.check_distribution(name)
        self.code = kd.DISTRIBUTION_CODES[name]

    def motion_inverse(self, s):
        return kd.motion_inverse(self.code, np.ascontiguousarray(s, dtype=float))

    def split(self, f_b, f_int, s):
        return kd.split(
            self.code,
            np.asarray(f_b, float),
            np.asarray(f_int, float),
            np.ascontiguousarray(s, dtype=float),
        )

    def internal(self, f_h, s):
        s = np.ascontiguousarray(s, dtype=float)
        return kd.internal(self.code, np.ascontiguousarray(f_h, dtype=float).reshape(s.shape[0], 6), s)

    def record(self) -> str:
        return self.name

    def __eq__(self, other) -> bool:
        return isinstance(other, NamedDistribution) and other.name == self.name

    def __hash__(self) -> int:
        return hash(self.name)


def as_distribution(value) -> LoadDistribution:
    """A :class:`LoadDistribution` of a name of :data:`~mobicoop.kernels.distribution.DISTRIBUTIONS`
    or of a :class:`LoadDistribution` (returned as is); :class:`ConfigurationError` naming
    the value and the valid choices otherwise."""
    if isinstance(value, LoadDistribution):
        return value
    if isinstance(value, str) and value in kd.DISTRIBUTIONS:
        return NamedDistribution(value)
    raise ConfigurationError(
        f"unknown load distribution {value!r}; valid: one of {list(kd.DISTRIBUTIONS)} or a "
        "mobicoop.controllers.distribution.LoadDistribution"
    )


def distribution_record(value):
    """What the metadata records of a distribution (a name, ``{"name", "class"}``, or None)."""
    return value.record() if isinstance(value, LoadDistribution) else value
