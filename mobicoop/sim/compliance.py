"""Grasp models: the report's rigid loops, or compliant 6-D spring-dampers, and the
pad-contact (friction) limits of a grasp.

Compliant grasp i: a spring-damper between the gripper frame ``arm{i}_grasp`` (a) and the
object frame ``object_grasp{i}`` (o). Its displacement is e = log6(aMo) (6,) [m, rad]
(the SE(3) logarithm, exact for large rotations) in the grasp frame's axes, its rate
e_dot = G v with G = Jlog6(aMo) (J_o - Ad(oMa) J_a) (LOCAL frame Jacobians: the exact
derivative of e, so the spring is the gradient of the potential V = 1/2 e^T K e and the
system is conservative with zero damping). The generalized force is Q = -G^T (K e + D
e_dot); on the object at o it is the wrench w_o = -Jlog6^T (K e + D e_dot) in o's axes,
and f_h (the F/T sensors' true wrench, same convention as the rigid loops: applied BY
arm i ON the object at ``object_grasp{i}``, world axes [N, N m]) is w_o rotated to
world axes. K, D: diagonal, per grasp-frame axis (x, y, z, rx, ry, rz).

The system is then a tree (no loop constraints, no projection). Dynamics: M(q) a =
tau - h(q, v) + Q(q, v) (Pinocchio ``crba``, ``nonLinearEffects`` and
``computeJointJacobians``: the three terms the step reads). Integrator: linearised
trapezoidal (implicit midpoint) treatment of the grasp springs, explicit in the rest of the dynamics::

    (M + dt/2 D_g + dt^2/4 K_g) dv = dt (M a - dt/2 K_g v),   K_g = sum G^T K G, D_g = sum G^T D G
    v+ = v + dv,  q+ = integrate(q, dt (v + v+)/2)

(the spring force taken at the step's midpoint, linearised; the geometric stiffness of
Jlog6 neglected). For a linear spring on a constant inertia this is the trapezoidal rule:
unconditionally stable and conserving the spring's energy for any K, where the
semi-implicit Euler of the rigid simulator is stable only for omega dt < 2 (a 9.6e6 N/m
grasp on the PUMA wrist link, 1.39 kg, has omega ~ 2.6e3 rad/s: omega dt = 2.6 at 1 ms,
and x100 stiffer grasps 26). The stability and the energy conservation are
tested (tests/test_compliance.py).

The grasp settings, their defaults and the slip limits are in :mod:`mobicoop.model.grasp_model`.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..exceptions import ConfigurationError
from ..kernels.chains import parent_placements, place, placements_at
from ..kernels.lie import jlog6, log6, quat_to_matrix
from ..kernels.linalg import cholesky_solve, jit, mm, mtv, mv
from ..model.grasp_model import (  # noqa: F401 - the grasp settings, re-exported
    COMPLIANT_GAP_BOUND,
    DEFAULT_DAMPING,
    DEFAULT_STIFFNESS,
    GRASP_MODELS,
    GraspSpec,
    grasp_slip_metrics,
    slip_check,
    slip_margins,
)
from .runlog import StabilityBounds
from .simulator import Simulator, loop_jacobian_into

__all__ = [
    "GRASP_MODELS",
    "GraspSpec",
    "DEFAULT_STIFFNESS",
    "DEFAULT_DAMPING",
    "CompliantSimulator",
    "grasp_displacements",
    "grasp_energy",
    "slip_margins",
    "grasp_slip_metrics",
    "slip_check",
]


@jit
def grasp_kinematics(q, Jw, H, tables, E, G, JL, RO, AR, AP):
    """The grasps' relative kinematics at q, compiled: per grasp the displacement
    E[i] = log6(aMo), G[i] = J_o - Ad(oMa) J_a (the relative twist of o in o's axes,
    LOCAL Jacobians, from the loop Jacobian of the rigid projection), JL[i] = Jlog6(aMo)
    (:func:`~mobicoop.kernels.lie.jlog6`), RO[i] the object grasp frame's world rotation
    and (AR[i], AP[i]) = aMo. ``Jw``: Pinocchio's WORLD joint
    Jacobians at q; ``H``: the grasp parents' placements
    (:func:`~mobicoop.kernels.chains.placements_at`)."""
    tb = tables
    placements_at(q, H, tb)
    iq, iv = tb.iq_object, tb.iv_object
    Rb = quat_to_matrix(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6])
    pb = np.array([q[iq], q[iq + 1], q[iq + 2]])
    nv = Jw.shape[1]
    cols = np.arange(nv)
    for i in range(H.shape[0]):
        Ra, pa = place(H[i], tb.Rl[i], tb.pl[i])
        Ro = mm(Rb, tb.Ro[i])
        po = mv(Rb, tb.po[i]) + pb
        R = mm(Ra.T, Ro)
        p = mtv(Ra, po - pa)
        E[i] = log6(R, p)
        JL[i] = jlog6(R, p)
        Ga = np.zeros((6, nv))
        loop_jacobian_into(Ga, Jw, tb.mask[i], Ra, pa, Rb, pb, iv, cols)
        # Ad(oMa) = [[R^T, -R^T [p]x], [0, R^T]] applied to Ga (a's axes -> o's axes)
        for c in range(nv):
            ax, ay, az = Ga[3, c], Ga[4, c], Ga[5, c]
            lx = Ga[0, c] - (p[1] * az - p[2] * ay)
            ly = Ga[1, c] - (p[2] * ax - p[0] * az)
            lz = Ga[2, c] - (p[0] * ay - p[1] * ax)
            for r in range(3):
                G[i, r, c] = R[0, r] * lx + R[1, r] * ly + R[2, r] * lz
                G[i, 3 + r, c] = R[0, r] * ax + R[1, r] * ay + R[2, r] * az
        RO[i] = Ro
        AR[i] = R
        AP[i] = p


def _grasp_terms(sim, q):
    """Fill the simulator's buffers (E, G, Jlog6, RO) at q after ``computeJointJacobians``
    (data.oMi and data.J at q)."""
    E, G, JL, RO = sim._buf
    tb = sim.tables
    if not tb.chains_ok:
        parent_placements(sim.data, tb, sim.model, out=sim._H)
    grasp_kinematics(q, sim.data.J, sim._H, sim._ctables, E, G, JL, RO, sim._AR, sim._AP)


@jit
def spring_dynamics(Mu, nle, tau, v, E, Gr, JL, RO, K, D):
    """The tree's dynamics under the grasp springs (module docstring), compiled.

    Args: Mu (nv, nv) Pinocchio's mass matrix (upper triangle read), nle (nv,) h(q, v),
    tau (nv,), v (nv,); per grasp E the displacements log6(aMo), Gr the relative LOCAL
    Jacobian J_o - Ad(oMa) J_a (Jlog6 applied here), JL Jlog6(aMo), RO the object grasp
    frames' world rotations; K, D (6,). Returns (M, f0 = tau - h + Q, K_g, D_g, a (nv,),
    f_h (L, 6): arm ON object at object_grasp{i}, world axes)."""
    nv = v.shape[0]
    L = E.shape[0]
    M = np.empty((nv, nv))
    for r in range(nv):
        for c in range(r, nv):
            M[r, c] = Mu[r, c]
            M[c, r] = Mu[r, c]
    f0 = tau - nle
    Kg = np.zeros((nv, nv))
    Dg = np.zeros((nv, nv))
    f_h = np.empty((L, 6))
    for i in range(L):
        G = mm(np.ascontiguousarray(JL[i]), np.ascontiguousarray(Gr[i]))  # (6, nv): de/dq
        sp = np.empty(6)
        for r in range(6):
            ed = 0.0
            for c in range(nv):
                ed += G[r, c] * v[c]
            sp[r] = K[r] * E[i, r] + D[r] * ed
        for c in range(nv):
            acc = 0.0
            for r in range(6):
                acc += G[r, c] * sp[r]
            f0[c] -= acc
        w = -mtv(np.ascontiguousarray(JL[i]), sp)  # on the object at o, o's axes
        f_h[i, :3] = mv(np.ascontiguousarray(RO[i]), w[:3].copy())
        f_h[i, 3:] = mv(np.ascontiguousarray(RO[i]), w[3:].copy())
        for r in range(6):  # G^T diag(K) G, G^T diag(D) G
            kr, dr = K[r], D[r]
            for a_ in range(nv):
                ga = G[r, a_]
                if ga == 0.0:
                    continue
                for b in range(a_, nv):
                    Kg[a_, b] += kr * ga * G[r, b]
                    Dg[a_, b] += dr * ga * G[r, b]
    for a_ in range(nv):  # the lower triangles
        for b in range(a_):
            Kg[a_, b] = Kg[b, a_]
            Dg[a_, b] = Dg[b, a_]
    a = cholesky_solve(M, f0.reshape(nv, 1))[:, 0]
    return M, f0, Kg, Dg, a, f_h


@jit
def implicit_velocity_step(M, Kg, Dg, a, v, dt, theta):
    """dv of the linearised theta-method on the grasp springs (module docstring):
    (M + theta dt D_g + theta^2 dt^2 K_g) dv = dt (M a - theta dt K_g v)."""
    nv = v.shape[0]
    A = M + (theta * dt) * Dg + (theta * theta * dt * dt) * Kg
    rhs = dt * (mv(M, a) - (theta * dt) * mv(Kg, v))
    return cholesky_solve(A, rhs.reshape(nv, 1))[:, 0]


def grasp_displacements(system, q: np.ndarray) -> np.ndarray:
    """(L, 6) e_i = log6(arm_grasp^-1 object_grasp) [m, rad] at q, grasp-frame axes."""
    model = system.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.asarray(q, float))
    return np.array(
        [
            pin.log6(data.oMf[fa].actInv(data.oMf[fo])).vector
            for fa, fo in zip(system.arm_grasp_ids, system.object_grasp_ids, strict=True)
        ]
    )


def grasp_energy(system, q: np.ndarray, v: np.ndarray, stiffness=None) -> dict:
    """Mechanical energy at (q, v) [J]: kinetic 1/2 v^T M v, gravity potential -m g.c
    (Pinocchio's ``computePotentialEnergy``, zero at the world origin) and the grasp
    springs' 1/2 e^T K e (stiffness: a :class:`GraspSpec` stiffness; None: the default)."""
    model = system.model
    data = model.createData()
    q, v = np.asarray(q, float), np.asarray(v, float)
    K = np.array(GraspSpec("compliant", stiffness).stiffness)
    kin = float(pin.computeKineticEnergy(model, data, q, v))
    pot = float(pin.computePotentialEnergy(model, data, q))
    e = grasp_displacements(system, q)
    spring = float(0.5 * np.sum(K * e**2))
    return {"kinetic": kin, "gravity": pot, "spring": spring, "total": kin + pot + spring}


# ----------------------------------------------------------------------------- simulator
class CompliantSimulator(Simulator):
    """:class:`~mobicoop.sim.simulator.Simulator` with compliant grasps (module docstring):
    a tree driven by the grasp spring-dampers, the linearised trapezoidal integrator, no
    projection. Sensors, actuators, bounds, control timing and the log are the rigid
    simulator's; the logged grasp gap is the largest compliant displacement (translation
    [m], rotation [rad]) and its stability bound :data:`COMPLIANT_GAP_BOUND` by default.

    Args:
        system: The plant.
        grasp: A :class:`GraspSpec` (its model must be "compliant"; None: the defaults).
        **kwargs: :class:`~mobicoop.sim.simulator.Simulator`'s (``project`` is not taken).
    """

    def __init__(self, system, grasp: GraspSpec | None = None, theta: float = 1.0, **kwargs):
        if isinstance(theta, bool) or not isinstance(theta, int | float) or not 0.5 <= theta <= 1.0:
            raise ConfigurationError(
                f"integrator theta must be in [0.5, 1] (0.5 trapezoidal, 1 implicit Euler), got {theta!r}"
            )
        self.theta = float(theta)
        if "project" in kwargs:
            raise ConfigurationError("compliant grasps have no loops to project: 'project' is not an option")
        if kwargs.get("bounds") is None:
            kwargs["bounds"] = StabilityBounds(grasp_gap=COMPLIANT_GAP_BOUND)
        super().__init__(system, project=False, **kwargs)
        grasp = grasp or GraspSpec("compliant")
        if grasp.model != "compliant":
            raise ConfigurationError(
                f"CompliantSimulator needs a compliant GraspSpec, got model {grasp.model!r}"
            )
        self.grasp = grasp
        self.K = np.array(grasp.stiffness)
        self.D = np.array(grasp.damping)
        self._cache: tuple | None = None  # (q, v, M, f0, K_g, D_g) of the last _dynamics call
        L, nv = system.n_arms, self.model.nv
        self._buf = (np.empty((L, 6)), np.empty((L, 6, nv)), np.empty((L, 6, 6)), np.empty((L, 3, 3)))
        self._AR, self._AP = np.empty((L, 3, 3)), np.empty((L, 3))

    def _dynamics(self, q, v, tau):
        model, data = self.model, self.data
        if self.contact is not None:
            tau = self._with_contact(q, v, tau)
        pin.crba(model, data, q)  # M (upper triangle, armature included)
        pin.nonLinearEffects(model, data, q, v)
        pin.computeJointJacobians(model, data, q)  # data.J and data.oMi at q, last
        _grasp_terms(self, q)
        M, f0, Kg, Dg, a, f_h = spring_dynamics(data.M, data.nle, tau, v, *self._buf, self.K, self.D)
        self._cache = (q, v, M, f0, Kg, Dg)
        return a, f_h

    def _advance(self, q, v, a, dt):
        c = self._cache
        if c is None or c[0] is not q or c[1] is not v:
            _, _, M, f0, Kg, Dg = self._terms_at(q, v, a)
        else:
            _, _, M, f0, Kg, Dg = c
        dv = implicit_velocity_step(M, Kg, Dg, a, v, dt, self.theta)
        q_new = pin.integrate(self.model, q, dt * (v + self.theta * dv))
        return q_new, v + dv

    def _terms_at(self, q, v, a):
        """(q, v, M, M a, K_g, D_g) at (q, v) for an acceleration given from outside."""
        tau = np.zeros(self.model.nv)  # only M, K_g, D_g are used with a given
        self._dynamics(q, v, tau)
        c = self._cache
        assert c is not None
        return c[0], c[1], c[2], c[2] @ a, c[4], c[5]

    def run(self, controller, duration, rate_hz=1000.0, q0=None, v0=None, metadata=None, settle_s=0.0):
        meta = dict(metadata or {})
        meta.setdefault("grasp", self.grasp.as_dict())
        return super().run(controller, duration, rate_hz, q0, v0, meta, settle_s)


def make_simulator(system, grasp: GraspSpec | None, **kwargs) -> Simulator:
    """The simulator of a grasp model: :class:`~mobicoop.sim.simulator.Simulator` (rigid) or
    :class:`CompliantSimulator`."""
    if grasp is None or grasp.model == "rigid":
        return Simulator(system, **kwargs)
    return CompliantSimulator(system, grasp, **kwargs)
