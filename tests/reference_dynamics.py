"""The report's closed-chain forward dynamics, eq. (6): an independent second implementation,
kept in the tests (a check only: the simulator uses Pinocchio's constrained dynamics).

f_h = (W^T M_b^-1 W + J M^-1 J^T)^-1 {J M^-1 (tau - h) + W^T M_b^-1 q - a_c + J_dot theta_dot}

then theta_ddot = M^-1 (tau - h - J^T f_h) (eq. 1) and a_b = M_b^-1 (W f_h - q) (eq. 2).
Built only from M, h, J, J_dot theta_dot of platform + arms and the object's M_b, q, W,
a_c; used to check the simulator's ``pin.constraintDynamics``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from mobicoop.kernels.grasp import centripetal_accelerations, grasp_map
from mobicoop.kernels.payload import object_bias, object_inertia_matrix
from mobicoop.model.state import compute_state
from mobicoop.model.system import System

__all__ = ["report_forward_dynamics"]


def report_forward_dynamics(
    system: System, q: np.ndarray, v: np.ndarray, tau_robot: np.ndarray, model: pin.Model | None = None
):
    """Accelerations and grasp wrenches from eq. (6).

    Returns:
        a: (nv,) accelerations in Pinocchio coordinates (object: derivative of its LOCAL
            twist), f_h: (L, 6) wrenches by the arms on the object at the grasp points,
            world axes [N, N m].
    """
    model = model or system.model
    data = model.createData()
    st = compute_state(system, model, data, q, v)
    assert st.M is not None and st.h is not None, "compute_state(dynamics=True) computes M and h"
    # the plant's object state (the controllers' compute_state estimates it through grasp 1)
    R = data.oMi[system.object_joint_id].rotation
    vo = v[system.v_object]
    omega = R @ vo[3:]
    s = system.grasp_offsets_body @ R.T
    Mb = object_inertia_matrix(system.object_mass, system.object_inertia_body, R)
    qb = object_bias(system.object_mass, system.object_inertia_body, R, omega, np.array(model.gravity.linear))
    W = grasp_map(s)
    a_c = centripetal_accelerations(omega, s)
    Mi_Jt = np.linalg.solve(st.M, st.J.T)
    Mi_th = np.linalg.solve(st.M, tau_robot - st.h)
    Mbi = np.linalg.inv(Mb)
    A = W.T @ Mbi @ W + st.J @ Mi_Jt
    rhs = st.J @ Mi_th + W.T @ Mbi @ qb - a_c + st.drift
    f_h = np.linalg.solve(A, rhs)  # eq. (6)
    th_dd = Mi_th - Mi_Jt @ f_h  # eq. (1)
    a_b = Mbi @ (W @ f_h - qb)  # eq. (2)
    a = np.zeros(model.nv)
    a[system.v_robot] = th_dd
    # classical world acceleration -> derivative of the LOCAL twist of the free-flyer
    lin = R.T @ a_b[:3] - np.cross(vo[3:], vo[:3])
    a[system.v_object] = np.concatenate([lin, R.T @ a_b[3:]])
    return a, f_h.reshape(system.n_arms, 6)
