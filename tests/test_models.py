"""Foundation: the PUMA 560 model, the generated URDFs, the system description."""

import math

import numpy as np
import pinocchio as pin
import pytest

import mobicoop
from mobicoop.model.arms import puma560
from mobicoop.model.description import default_spec
from mobicoop.model.models import generated_urdfs
from mobicoop.model.system import build_system, urdf_path

G = 9.81


@pytest.fixture(scope="module")
def puma():
    model = pin.buildModelFromUrdf(str(urdf_path("puma560.urdf")))
    return model, model.createData()


def test_shipped_urdfs_equal_generator_output():
    for name, text in generated_urdfs().items():
        assert urdf_path(name).read_text() == text, name


def test_puma_forward_kinematics_at_zero(puma):
    # MDH chain at q = 0: wrist centre at (a2 + a3, d2 + d3, d4) in frame 0.
    model, data = puma
    pin.framesForwardKinematics(model, data, np.zeros(6))
    p = data.oMf[model.getFrameId("link6")].translation
    np.testing.assert_allclose(p, [0.4318 - 0.0203, 0.2435 - 0.0934, 0.4331], atol=1e-12)
    # joint 2 and 3 axes along +y of frame 0, joint 1 along z
    np.testing.assert_allclose(data.oMi[1].rotation[:, 2], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(data.oMi[2].rotation[:, 2], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(data.oMi[3].rotation[:, 2], [0, 1, 0], atol=1e-12)


def test_puma_gravity_torques_closed_form(puma):
    # At q = 0 the upper arm is horizontal along x, the forearm vertical. Holding torque
    # about +y of a mass at horizontal lever x is -m g x (AKB table values).
    model, data = puma
    m2, m3, m456 = 17.4, 4.8, 0.82 + 0.34 + 0.09
    tau = pin.computeGeneralizedGravity(model, data, np.zeros(6))
    tau2 = -G * (m2 * 0.068 + m3 * 0.4318 + m456 * (0.4318 - 0.0203))
    tau3 = -G * (m3 * 0.0 + m456 * (-0.0203))
    assert tau[0] == pytest.approx(0.0, abs=1e-12)
    assert tau[1] == pytest.approx(tau2, rel=1e-9)
    assert tau[2] == pytest.approx(tau3, rel=1e-9)


def test_puma_mass_matrix_entries(puma):
    model, data = puma
    model = model.copy()
    model.armature = np.array(puma560().armature)
    data = model.createData()
    M = pin.crba(model, data, np.zeros(6))
    # joint 6: link 6 spins about its own z with the COM on the axis
    assert M[5, 5] == pytest.approx(0.04e-3 + 0.193, rel=1e-9)
    # joint 1 at q = 0: all links about the vertical axis through frame 0
    pin.forwardKinematics(model, data, np.zeros(6))
    expect = 0.35 + 1.14
    for j in range(2, 7):
        I = model.inertias[j]
        oMi = data.oMi[j]
        c = oMi.act(I.lever)
        Iw = oMi.rotation @ I.inertia @ oMi.rotation.T
        expect += Iw[2, 2] + I.mass * (c[0] ** 2 + c[1] ** 2)
    assert M[0, 0] == pytest.approx(expect, rel=1e-9)


def test_system_masses_and_object(system):
    assert system.platform_mass == pytest.approx(40.0, abs=1e-9)
    assert system.object_mass == pytest.approx(10.0, abs=1e-12)
    a, b, c = system.spec.obj.size
    np.testing.assert_allclose(
        np.diag(system.object_inertia_body),
        [10 * (b * b + c * c) / 12, 10 * (a * a + c * c) / 12, 10 * (a * a + b * b) / 12],
        rtol=1e-12,
    )
    assert system.nq == 23 and system.nv == 21 and system.nv_robot == 15
    m = pin.buildModelFromUrdf(str(urdf_path()))
    assert list(m.names) == list(system.model.names)


def test_every_body_physical(system):
    for j in range(1, system.model.njoints):
        I = system.model.inertias[j]
        ev = np.linalg.eigvalsh(I.inertia)
        assert I.mass > 0 and ev[0] > 0 and ev[0] + ev[1] >= ev[2] * (1 - 1e-9)


@pytest.mark.parametrize(
    "arm,L", [("puma560", 1), ("puma560", 2), ("puma560", 3), ("puma560", 4), ("ur5", 2)]
)
def test_initial_configuration_closes_grasps(arm, L):
    s = mobicoop.load_system(arm, L)
    d = s.model.createData()
    pin.framesForwardKinematics(s.model, d, s.q0)
    for i in range(L):
        err = pin.log6(d.oMf[s.arm_grasp_ids[i]].actInv(d.oMf[s.object_grasp_ids[i]])).vector
        assert np.linalg.norm(err) <= 1e-10
        J = pin.computeFrameJacobian(s.model, d, s.q0, s.arm_grasp_ids[i], pin.LOCAL_WORLD_ALIGNED)[
            :, s.v_arms[i]
        ]
        assert np.linalg.cond(J) < 20
    assert s.model.armature[s.v_arms[0]].min() > 0


def test_two_ur5_system_loads():
    s = mobicoop.load_system("ur5", 2)
    assert s.spec.arm.name == "ur5" and s.nv == 21
    assert s.platform_mass == pytest.approx(40.0)


def test_bad_input_errors(system):
    with pytest.raises(mobicoop.ModelError, match="unknown arm 'abb'.*puma560"):
        mobicoop.load_system("abb")
    with pytest.raises(mobicoop.ModelError, match=r"in \[1, 32\]"):
        mobicoop.load_system("puma560", 0)
    with pytest.raises(mobicoop.UnreachableError, match="arm 1"):
        build_system(default_spec("puma560", 2, mount_radius=3.0))
    with pytest.raises(mobicoop.FrameNotFoundError, match="arm9_grasp"):
        system.frame_id("arm9_grasp")
    assert issubclass(mobicoop.UnreachableError, mobicoop.MobicoopError)


def test_summary_mentions_dof_masses_frames(system):
    text = system.summary()
    assert "nv = 21" in text and "40.000 kg" in text and "arm2_grasp" in text
    assert "4.71" in text  # AKB joint-2 motor inertia in the armature line
    assert math.isfinite(system.object_mass)
