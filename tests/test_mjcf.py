"""MJCF export: the MuJoCo model is the same physics as the Pinocchio model."""

import sys

import numpy as np
import pinocchio as pin
import pytest

from mobicoop.exceptions import MissingExtraError
from mobicoop.model import mjcf

mujoco = pytest.importorskip("mujoco")


@pytest.fixture(scope="module")
def mj(system):
    return mjcf.load_mujoco(system)


def _crba(system, q):
    data = system.model.createData()
    pin.crba(system.model, data, q)
    M = data.M
    return np.triu(M) + np.triu(M, 1).T


def test_export_writes_a_loadable_file(system, tmp_path):
    path = tmp_path / "system.xml"
    text = mjcf.export_mjcf(system, path)
    assert path.read_text() == text
    m = mujoco.MjModel.from_xml_path(str(path))
    assert m.nv == system.nv
    assert np.allclose(m.opt.gravity, [0.0, 0.0, -9.81])
    assert m.opt.timestep == pytest.approx(1e-3)


def test_bodies_joints_sites_and_welds(system, mj):
    m, _ = mj
    model = system.model
    # One body per Pinocchio joint (plus the world), same merged masses and inertias.
    assert m.nbody == model.njoints
    for j in range(1, model.njoints):
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{model.names[j]}_body")
        assert m.body_mass[b] == pytest.approx(model.inertias[j].mass, rel=1e-12)
        # Principal moments are invariant: compare the spectra.
        assert np.allclose(
            np.sort(m.body_inertia[b]), np.sort(np.linalg.eigvalsh(model.inertias[j].inertia)), rtol=1e-9
        )
    assert sum(m.body_mass) == pytest.approx(sum(i.mass for i in model.inertias), rel=1e-12)
    # free (object) + 3 (platform) + 6 L hinges
    assert m.njnt == 1 + 3 + 6 * system.n_arms
    assert m.nq == 7 + 3 + 6 * system.n_arms
    assert m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    arm_dofs = np.r_[tuple(system.v_arms)]
    assert np.allclose(m.dof_armature[arm_dofs], model.armature[arm_dofs])
    assert m.neq == system.n_arms
    assert all(t == mujoco.mjtEq.mjEQ_WELD for t in m.eq_type)
    for name in [f"arm{i}_grasp" for i in (1, 2)] + [f"object_grasp{i}" for i in (1, 2)]:
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, name) >= 0
    assert np.all(m.geom_contype == 0) and np.all(m.geom_conaffinity == 0)


def test_welds_hold_at_q0(system, mj):
    m, d = mj
    d.qpos[:] = mjcf.qpos_from_pinocchio(system, system.q0)
    d.qvel[:] = 0.0
    mujoco.mj_forward(m, d)
    assert np.max(mjcf.weld_gaps(system, m, d)) < 1e-9
    eq_rows = d.efc_type[: d.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    assert eq_rows.sum() == 6 * system.n_arms
    assert np.max(np.abs(d.efc_pos[: d.nefc][eq_rows])) < 1e-9


def test_mass_matrix_matches_crba(system, mj, rng):
    m, d = mj
    for q in (system.q0, pin.integrate(system.model, system.q0, 0.5 * rng.normal(size=system.nv))):
        Mp = _crba(system, q)
        Mm = mjcf.mass_matrix_pinocchio_coords(system, m, d, q)
        assert np.max(np.abs(Mm - Mp)) <= 1e-8 * np.max(np.abs(Mp))


def test_unconstrained_dynamics_match_aba(system, mj, rng):
    """Bias forces and accelerations (gravity, Coriolis, the planar and free-flyer velocity
    maps, qfrc mapping of the platform forces) against Pinocchio at a random state."""
    m, d = mj
    model = system.model
    data = model.createData()
    q = pin.integrate(model, system.q0, 0.5 * rng.normal(size=system.nv))
    v = rng.normal(size=system.nv)
    tau = 10 * rng.normal(size=system.nv)
    S = mjcf.velocity_map(system, q)
    assert np.allclose(S @ S.T, np.eye(system.nv))
    d.qpos[:] = mjcf.qpos_from_pinocchio(system, q)
    d.qvel[:] = mjcf.qvel_from_pinocchio(system, q, v)
    d.qfrc_applied[:] = mjcf.qfrc_from_pinocchio(system, q, tau)
    saved = m.opt.disableflags
    m.opt.disableflags = saved | mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    try:
        mujoco.mj_forward(m, d)
    finally:
        m.opt.disableflags = saved
    Sdv = mjcf.velocity_map_rate(system, q, v)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    h = pin.nonLinearEffects(model, data, q, v)
    assert np.allclose(S.T @ (d.qfrc_bias + M @ Sdv), h, atol=1e-9 * max(1.0, np.abs(h).max()))
    a = pin.aba(model, data, q, v, tau)
    assert np.allclose(S.T @ (d.qacc - Sdv), a, atol=1e-8 * max(1.0, np.abs(a).max()))


def test_qpos_round_trip(system, rng):
    q = pin.integrate(system.model, system.q0, rng.normal(size=system.nv))
    qpos = mjcf.qpos_from_pinocchio(system, q)
    assert qpos.shape == (7 + 3 + 6 * system.n_arms,)
    o = system.q_object
    assert np.allclose(qpos[3:7], np.r_[q[o][6], q[o][3:6]])  # wxyz from xyzw
    assert np.allclose(mjcf.pinocchio_from_qpos(system, qpos), q, atol=1e-14)


def test_platform_force_is_rotated(system):
    """A force along the platform's own x axis at yaw 90 deg pushes along world y."""
    q = system.q0.copy()
    q[system.q_platform] = [0.0, 0.0, 0.0, 1.0]
    tau = np.zeros(system.nv)
    tau[system.v_platform.start] = 5.0
    f = mjcf.qfrc_from_pinocchio(system, q, tau)
    vp = system.v_platform
    assert np.allclose(f[vp], [0.0, 5.0, 0.0])


def test_missing_mujoco_is_reported(system, monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)
    with pytest.raises(MissingExtraError, match=r"mobicoop\[mujoco\]"):
        mjcf.load_mujoco(system)
    assert "<mujoco" in mjcf.export_mjcf(system)  # writing needs no MuJoCo


def test_other_arm_counts_export(rng):
    import mobicoop

    for L in (1, 4):
        system = mobicoop.load_system("puma560", L)
        m, d = mjcf.load_mujoco(system)
        d.qpos[:] = mjcf.qpos_from_pinocchio(system, system.q0)
        mujoco.mj_forward(m, d)
        assert m.neq == L and np.max(mjcf.weld_gaps(system, m, d)) < 1e-9
        Mp = _crba(system, system.q0)
        Mm = mjcf.mass_matrix_pinocchio_coords(system, m, d, system.q0)
        assert np.max(np.abs(Mm - Mp)) <= 1e-8 * np.max(np.abs(Mp))


@pytest.mark.parametrize("arm", ["panda", "puma560,xarm7"])
def test_seven_dof_and_mixed_arms_export(arm):
    """n_i = 7 and mixed arms: one hinge per arm joint, welds closed at q0, same M."""
    import mobicoop

    system = mobicoop.load_system(arm)
    m, d = mjcf.load_mujoco(system)
    assert m.njnt == 1 + 3 + sum(system.arm_dofs) and m.nv == system.nv
    arm_dofs = np.r_[tuple(system.v_arms)]
    assert np.allclose(m.dof_armature[arm_dofs], system.model.armature[arm_dofs])
    d.qpos[:] = mjcf.qpos_from_pinocchio(system, system.q0)
    mujoco.mj_forward(m, d)
    assert np.max(mjcf.weld_gaps(system, m, d)) < 1e-9
    Mp = _crba(system, system.q0)
    Mm = mjcf.mass_matrix_pinocchio_coords(system, m, d, system.q0)
    assert np.max(np.abs(Mm - Mp)) <= 1e-8 * np.max(np.abs(Mp))
