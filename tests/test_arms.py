"""Arms of any DOF: from_urdf against Pinocchio's own URDF parser and the old reader, the
7-DOF named arms, mixed arms, any L, limits, margins, and bad input."""

import dataclasses
import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

import mobicoop
from mobicoop.exceptions import ModelError, TrajectoryError
from mobicoop.model.arms import ARM_NAMES, ArmJoint, ArmSpec, Inertial, _erd_root, get_arm, puma560
from mobicoop.model.description import (
    OBJECT_RULE,
    PLATFORM_RULE,
    ObjectSpec,
    PlatformSpec,
    default_platform_mass,
    default_spec,
)
from mobicoop.model.system import build_system, holding_torques, joint_limit_margin
from mobicoop.model.urdf_writer import arm_urdf, system_urdf

ERD = {  # name: (URDF, base link, tip link)
    "ur5": ("ur_description/urdf/ur5_robot.urdf", "base_link", "tool0"),
    "ur10": ("ur_description/urdf/ur10_robot.urdf", "base_link", "tool0"),
    "panda": ("panda_description/urdf/panda.urdf", "panda_link0", "panda_link8"),
    "xarm7": ("xarm_description/urdf/xarm7.urdf", "link_base", "link_eef"),
}


# ------------------------------------------------------------------ check-only twins


def _legacy_arm(name: str) -> ArmSpec:
    """The pre-from_urdf reader of a 6-DOF ERD arm (a9ea0dc), kept as a twin: the six named
    joints verbatim, the base link's inertia, the flange composed from the fixed joints."""
    path, _, flange = ERD[name]
    root = ET.parse(_erd_root() / path).getroot()
    names = (
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    )
    joints_xml = {j.get("name"): j for j in root.findall("joint")}
    links_xml = {lk.get("name"): lk for lk in root.findall("link")}
    by_child = {j.find("child").get("link"): j for j in root.findall("joint")}

    def fl(text):
        return tuple(float(x) for x in text.split())

    def inertial_of(link_name):
        ine = links_xml[link_name].find("inertial")
        o = ine.find("origin")
        ii = ine.find("inertia").attrib
        Ic = np.array(
            [
                [float(ii["ixx"]), float(ii["ixy"]), float(ii["ixz"])],
                [float(ii["ixy"]), float(ii["iyy"]), float(ii["iyz"])],
                [float(ii["ixz"]), float(ii["iyz"]), float(ii["izz"])],
            ]
        )
        R = pin.rpy.rpyToMatrix(*fl(o.get("rpy")))
        Il = R @ Ic @ R.T
        return Inertial(
            float(ine.find("mass").get("value")),
            fl(o.get("xyz")),
            (Il[0, 0], Il[1, 1], Il[2, 2], Il[0, 1], Il[0, 2], Il[1, 2]),
        )

    joints = []
    for jn in names:
        j = joints_xml[jn]
        o, lim = j.find("origin"), j.find("limit")
        joints.append(
            ArmJoint(
                fl(o.get("xyz")),
                fl(o.get("rpy")),
                fl(j.find("axis").get("xyz")),
                float(lim.get("lower")),
                float(lim.get("upper")),
                float(lim.get("velocity")),
                float(lim.get("effort")),
                inertial_of(j.find("child").get("link")),
            )
        )
    chain, link, last = [], flange, joints_xml[names[-1]].find("child").get("link")
    while link != last:
        j = by_child[link]
        chain.append((fl(j.find("origin").get("xyz")), fl(j.find("origin").get("rpy"))))
        link = j.find("parent").get("link")
    M = pin.SE3.Identity()
    for xyz, rpy in reversed(chain):
        M = M * pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz))
    new = get_arm(name)
    return dataclasses.replace(
        new,
        base=inertial_of(joints_xml[names[0]].find("parent").get("link")),
        joints=tuple(joints),
        flange_xyz=tuple(M.translation.tolist()),
        flange_rpy=tuple(pin.rpy.matrixToRpy(M.rotation).tolist()),
    )


def _erd_model(name: str, tmp_path) -> pin.Model:
    """Pinocchio's own parse of the ERD URDF, cut at the tip link (what lies beyond it is
    the vendor's hand, replaced by our gripper)."""
    path, _, tip = ERD[name]
    root = ET.parse(_erd_root() / path).getroot()
    children = {}
    for j in root.findall("joint"):
        children.setdefault(j.find("parent").get("link"), []).append(j)
    drop, stack = set(), [tip]
    while stack:
        for j in children.get(stack.pop(), []):
            root.remove(j)
            child = j.find("child").get("link")
            drop.add(child)
            stack.append(child)
    for lk in root.findall("link"):
        if lk.get("name") in drop:
            root.remove(lk)
    for el in root.findall("ros2_control") + root.findall("transmission"):
        root.remove(el)
    out = tmp_path / f"{name}_cut.urdf"
    out.write_text(ET.tostring(root, encoding="unicode"))
    return pin.buildModelFromUrdf(str(out))


def _closed(system, q):
    d = system.model.createData()
    pin.framesForwardKinematics(system.model, d, q)
    return max(
        np.linalg.norm(pin.log6(d.oMf[a].actInv(d.oMf[o])).vector)
        for a, o in zip(system.arm_grasp_ids, system.object_grasp_ids, strict=True)
    )


# ------------------------------------------------------------------ from_urdf


@pytest.mark.parametrize("name", ["ur5", "ur10"])
def test_from_urdf_equals_the_old_reader(name):
    """ur5 / ur10 through from_urdf: the same ArmSpec as the pre-from_urdf reader (exact)."""
    assert get_arm(name) == _legacy_arm(name)


def test_ur5_system_equals_todays_ur5_model(rng):
    """Same Pinocchio quantities and the same RNEA / CRBA at random q (1e-12)."""
    obj = ObjectSpec(10.0, (0.25, 0.2, 0.5))  # today's ur5 system carried the 10 kg block
    a = build_system(default_spec(get_arm("ur5"), 2, obj=obj)).model
    b = build_system(default_spec(_legacy_arm("ur5"), 2, obj=obj)).model
    assert list(a.names) == list(b.names) and a.nv == b.nv
    for j in range(1, a.njoints):
        assert a.inertias[j].mass == pytest.approx(b.inertias[j].mass, abs=1e-12)
        np.testing.assert_allclose(a.inertias[j].lever, b.inertias[j].lever, atol=1e-12)
        np.testing.assert_allclose(a.inertias[j].inertia, b.inertias[j].inertia, atol=1e-12)
        np.testing.assert_allclose(
            a.jointPlacements[j].homogeneous, b.jointPlacements[j].homogeneous, atol=1e-12
        )
    for attr in ("lowerPositionLimit", "upperPositionLimit", "velocityLimit", "effortLimit", "armature"):
        np.testing.assert_array_equal(getattr(a, attr), getattr(b, attr))
    da, db = a.createData(), b.createData()
    for _ in range(3):
        q = pin.randomConfiguration(a, -np.ones(a.nq), np.ones(a.nq))
        q[:7] = pin.neutral(a)[:7]
        q = pin.normalize(a, q)
        v, ddq = rng.normal(size=a.nv), rng.normal(size=a.nv)
        np.testing.assert_allclose(
            pin.rnea(a, da, q, v, ddq), pin.rnea(b, db, q, v, ddq), rtol=0, atol=1e-12 * 100
        )
        np.testing.assert_allclose(pin.crba(a, da, q), pin.crba(b, db, q), atol=1e-12)


@pytest.mark.parametrize("name", ["ur5", "ur10", "panda", "xarm7"])
def test_from_urdf_against_pinocchio_parse_of_the_file(name, tmp_path, rng):
    """Our bare-arm URDF of the spec and Pinocchio's own parse of the vendor file (cut at the
    tip link): same joints, placements, merged inertias, limits, RNEA and CRBA (1e-12)."""
    spec = get_arm(name)
    a = pin.buildModelFromXML(arm_urdf(spec))
    b = _erd_model(name, tmp_path)
    assert a.nq == b.nq == a.nv == spec.dof
    for j in range(1, a.njoints):
        assert a.inertias[j].mass == pytest.approx(b.inertias[j].mass, abs=1e-12)
        np.testing.assert_allclose(a.inertias[j].lever, b.inertias[j].lever, atol=1e-12)
        np.testing.assert_allclose(a.inertias[j].inertia, b.inertias[j].inertia, atol=1e-12)
        np.testing.assert_allclose(
            a.jointPlacements[j].homogeneous, b.jointPlacements[j].homogeneous, atol=1e-12
        )
    for attr in ("lowerPositionLimit", "upperPositionLimit", "velocityLimit", "effortLimit"):
        np.testing.assert_allclose(getattr(a, attr), getattr(b, attr), rtol=0, atol=0)
    da, db = a.createData(), b.createData()
    lo, hi = spec_limits(spec)
    for _ in range(5):
        q = rng.uniform(lo, hi)
        v, ddq = rng.normal(size=a.nv), rng.normal(size=a.nv)
        ta, tb = pin.rnea(a, da, q, v, ddq), pin.rnea(b, db, q, v, ddq)
        np.testing.assert_allclose(ta, tb, rtol=0, atol=1e-12 * max(1.0, np.abs(tb).max()))
        np.testing.assert_allclose(pin.crba(a, da, q), pin.crba(b, db, q), rtol=0, atol=1e-12)
        # The flange: the tip link, then the tool bracket of the named arm.
        pin.framesForwardKinematics(a, da, q)
        pin.framesForwardKinematics(b, db, q)
        tip = db.oMf[b.getFrameId(ERD[name][2])]
        bracket = pin.SE3(pin.rpy.rpyToMatrix(*TOOL_RPY[name]), np.zeros(3))
        np.testing.assert_allclose(
            da.oMf[a.getFrameId("flange")].homogeneous, (tip * bracket).homogeneous, atol=1e-12
        )


TOOL_RPY = {
    "ur5": (0.0, 0.0, 0.0),
    "ur10": (0.0, 0.0, 0.0),
    "panda": (0.0, math.pi / 2, 0.0),
    "xarm7": (0.0, math.pi / 2, 0.0),
}


def spec_limits(spec):
    return (np.array([j.lower for j in spec.joints]), np.array([j.upper for j in spec.joints]))


TOY_URDF = """<robot name="toy">
  <link name="b"><inertial><origin xyz="0 0 0.05"/><mass value="2"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l1"><inertial><origin xyz="0.1 0 0" rpy="0.3 0 0"/><mass value="1.5"/>
    <inertia ixx="0.004" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="spacer"><inertial><origin xyz="0 0.02 0"/><mass value="0.5"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="side"><inertial><origin xyz="0 0 0"/><mass value="0.2"/>
    <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0 0 0.1"/><mass value="1"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="b"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="3" effort="40"/></joint>
  <joint name="f1" type="fixed"><parent link="l1"/><child link="spacer"/>
    <origin xyz="0.2 0 0" rpy="0 0.4 0.1"/></joint>
  <joint name="fs" type="fixed"><parent link="l1"/><child link="side"/>
    <origin xyz="0 0.1 0"/></joint>
  <joint name="j2" type="prismatic"><parent link="spacer"/><child link="l2"/>
    <origin xyz="0 0 0.05" rpy="0.2 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.3" velocity="0.5" effort="200"/></joint>
  <joint name="ft" type="fixed"><parent link="l2"/><child link="tip"/>
    <origin xyz="0 0 0.2"/></joint>
</robot>"""


def test_from_urdf_merges_fixed_joints_and_side_links(tmp_path):
    """A fixed joint between two moving ones is folded into the next origin and its link's
    mass into the previous moving link, a massive side link likewise: same dynamics as
    Pinocchio's parse of the same file."""
    urdf = TOY_URDF
    path = tmp_path / "toy.urdf"
    path.write_text(urdf)
    spec = ArmSpec.from_urdf(path, "b", "tip", reach=0.5)
    assert [j.kind for j in spec.joints] == ["revolute", "prismatic"]
    assert spec.joints[0].link.mass == pytest.approx(2.2)  # l1 + spacer (fixed, on the path) + side
    a = pin.buildModelFromXML(arm_urdf(spec))
    b = pin.buildModelFromUrdf(str(path))
    da, db = a.createData(), b.createData()
    rng = np.random.default_rng(5)
    for _ in range(4):
        q = rng.uniform([-2, -0.1], [2, 0.3])
        v, ddq = rng.normal(size=2), rng.normal(size=2)
        np.testing.assert_allclose(pin.rnea(a, da, q, v, ddq), pin.rnea(b, db, q, v, ddq), atol=1e-12)
        np.testing.assert_allclose(pin.crba(a, da, q), pin.crba(b, db, q), atol=1e-12)


def test_from_urdf_samples_the_reach_of_the_files_own_chain(tmp_path):
    """No reach given: the largest first-joint-to-tip distance over the seeded random
    configurations (numpy default_rng(0), 256 draws within the limits), against
    Pinocchio's parse of the same file."""
    path = tmp_path / "toy.urdf"
    path.write_text(TOY_URDF)
    spec = ArmSpec.from_urdf(path, "b", "tip")
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    tip = model.getFrameId("tip")
    rng = np.random.default_rng(0)
    best = 0.0
    for _ in range(256):
        pin.framesForwardKinematics(model, data, rng.uniform([-2, -0.1], [2, 0.3]))
        best = max(best, float(np.linalg.norm(data.oMf[tip].translation - data.oMi[1].translation)))
    assert spec.reach == pytest.approx(best, rel=1e-12)
    assert 0.3 < best < 0.8  # the toy's links: 0.2 m + 0.05 m + up to 0.3 m + 0.2 m


# ------------------------------------------------------------------ named arms and systems


def test_arm_names_registered():
    assert set(ARM_NAMES) == {"puma560", "ur5", "ur10", "panda", "xarm7"}
    for name in ARM_NAMES:
        a = get_arm(name)
        assert a.name == name and a.payload_kg > 0 and a.object_mass <= a.capacity_kg
    assert get_arm("panda").dof == get_arm("xarm7").dof == 7
    np.testing.assert_array_equal(get_arm("panda").effort_limits, [87] * 4 + [12] * 3)
    np.testing.assert_array_equal(get_arm("xarm7").effort_limits, [50, 50, 30, 30, 30, 20, 20])
    assert (get_arm("panda").payload_kg, get_arm("panda").object_mass) == (3.0, 3.0)
    assert get_arm("xarm7").payload_kg == 3.5 and get_arm("xarm7").object_mass == 3.0


@pytest.mark.parametrize("arm", ["panda", "xarm7"])
def test_seven_dof_pair_loads_and_closes_its_grasps(arm):
    s = mobicoop.load_system(arm)
    assert s.arm_dofs == (7, 7) and s.nv_robot == 17 and s.nv == 23 and s.nq == 25
    assert [sl.stop - sl.start for sl in s.v_arms] == [7, 7]
    assert [sl.stop - sl.start for sl in s.q_arms] == [7, 7]
    assert s.v_arms[0].start == s.v_platform.stop and s.v_arms[1].start == s.v_arms[0].stop
    assert s.v_robot.stop == s.v_arms[-1].stop
    assert _closed(s, s.q0) < 1e-10
    assert joint_limit_margin(s, s.q0) > 0.5  # rad, inside every limit with margin
    d = s.model.createData()
    for i in range(2):
        J = pin.computeFrameJacobian(s.model, d, s.q0, s.arm_grasp_ids[i], pin.LOCAL_WORLD_ALIGNED)[
            :, s.v_arms[i]
        ]
        assert J.shape == (6, 7) and np.linalg.svd(J, compute_uv=False)[-1] > 0.1
    spec = get_arm(arm)
    assert s.object_mass == pytest.approx(spec.object_mass, abs=1e-12)
    assert s.spec.obj.size == spec.object_size
    assert s.platform_mass == pytest.approx(40.0, abs=1e-9)
    np.testing.assert_array_equal(s.effort_limits[3:], np.tile(spec.effort_limits, 2))
    assert holding_torques(s, s.q0)[2][0] < 1.0


def test_mixed_arms_on_one_platform():
    s = mobicoop.load_system(("puma560", "panda"))
    assert s.arm_dofs == (6, 7) and s.nv_robot == 16 and s.spec.arm_label == "puma560+panda"
    assert mobicoop.load_system("puma560,panda").spec == s.spec
    assert _closed(s, s.q0) < 1e-10 and joint_limit_margin(s, s.q0) > 0
    np.testing.assert_array_equal(s.effort_limits[3:9], puma560().effort_limits)
    np.testing.assert_array_equal(s.effort_limits[9:], get_arm("panda").effort_limits)
    np.testing.assert_allclose(s.model.armature[s.v_arms[1]], get_arm("panda").armature)
    # shoulders levelled: the object sits each arm's own drop below its shoulder
    d = s.model.createData()
    pin.framesForwardKinematics(s.model, d, s.q0)
    z_obj = d.oMi[s.object_joint_id].translation[2]
    for i, a in enumerate(s.spec.arms):
        z_sh = d.oMf[s.frame_id(f"arm{i + 1}_base_link")].translation[2] + a.shoulder_height
        assert z_sh - z_obj == pytest.approx(a.object_drop, abs=1e-12)


def test_puma_default_unchanged(system):
    """Shipped PUMA efforts (AKB), platform drive defaults, v order of the limits."""
    assert system.arm_dofs == (6, 6) and system.nv_robot == 15
    np.testing.assert_array_equal(
        system.effort_limits, [400, 400, 150] + [97.6, 186.4, 89.4, 24.2, 20.1, 21.3] * 2
    )
    np.testing.assert_array_equal(system.velocity_limits, [1, 1, 1] + [5, 5, 5, 8, 8, 8] * 2)
    assert not system.effort_limits.flags.writeable
    m = pin.buildModelFromUrdf(str(mobicoop.urdf_path()))
    np.testing.assert_array_equal(m.effortLimit, system.model.effortLimit)
    tau, ratio, (worst, i, k) = holding_torques(system, system.q0, "equal")
    # The report's equal split loads wrist joint 5 beyond its AKB rating at rest (24 N m).
    assert k == 4 and 1.1 < worst < 1.3
    assert holding_torques(system, system.q0, "weighted")[2][0] < 0.5


def test_repr_is_short(system):
    text = repr(system)
    assert "\n" not in text and len(text) < 200
    assert "L = 2 x puma560" in text and "nv = 21" in text and "40.0 kg" in text


@pytest.mark.parametrize("L", [1, 3, 4])
def test_platform_and_object_do_not_change_with_L(L):
    s = mobicoop.load_system("puma560", L)
    assert s.platform_mass == pytest.approx(40.0, abs=1e-9)
    assert s.object_mass == pytest.approx(10.0, abs=1e-12)
    lx, ly, _ = s.spec.platform.size
    for m in s.spec.mounts:  # every pedestal stands on the chassis
        assert abs(m.xyz[0]) + 0.12 <= lx / 2 and abs(m.xyz[1]) + 0.12 <= ly / 2
    text = s.summary()
    assert PLATFORM_RULE in text and OBJECT_RULE in text


def test_ten_arms_load_in_index_order():
    s = mobicoop.load_system("puma560", 10)
    names = list(s.model.names)
    assert names.index("arm1_joint1") < names.index("arm2_joint1") < names.index("arm10_joint1")
    starts = [sl.start for sl in s.v_arms]
    assert starts == sorted(starts) and s.nv_robot == 63
    for i in range(10):
        assert s.model.frames[s.arm_grasp_ids[i]].name == f"arm{i + 1}_grasp"
        assert s.model.frames[s.object_grasp_ids[i]].name == f"object_grasp{i + 1}"
    assert _closed(s, s.q0) < 1e-10
    # The platform rule: 10 pedestals + bases (50 kg) leave no 10 kg chassis in 40 kg.
    assert s.platform_mass == pytest.approx(default_platform_mass(50.0)) == pytest.approx(60.0)
    assert "platform mass (all rigidly attached) 60.000 kg" in s.summary()


def test_joint_limit_margin(system):
    q = system.q0.copy()
    lo, hi = system.model.lowerPositionLimit, system.model.upperPositionLimit
    expect = min(np.min(np.minimum(q[s] - lo[s], hi[s] - q[s])) for s in system.q_arms)
    assert joint_limit_margin(system, q) == pytest.approx(expect, abs=0)
    k = system.q_arms[1].start + 4
    q[k] = hi[k] + 0.1
    assert joint_limit_margin(system, q) == pytest.approx(-0.1, abs=1e-12)
    with pytest.raises(ModelError, match=r"shape \(23,\)"):
        joint_limit_margin(system, q[:5])


# ------------------------------------------------------------------ reachability


def _traj(system, late_dz: float, t_late: float = 8.0):
    from mobicoop.model.trajectory import parse_trajectory
    from mobicoop.scenario import make_trajectory

    data = {
        "object_frame": "platform",
        "object": [
            {"t": 0.0, "position": [0, 0, 0], "rotation": [0, 0, 0]},
            {"t": 4.0, "position": [0.02, 0, 0], "rotation": [0, 0, 0]},
            {"t": t_late, "position": [0.02, 0, late_dz], "rotation": [0, 0, 0]},
        ],
    }
    return make_trajectory(system, parse_trajectory(data, 6 * (system.n_arms - 1)), check=False)


def test_reachability_checks_the_simulated_span_only(system):
    from mobicoop.model.reachability import check_reachable, ik_along

    traj = _traj(system, late_dz=3.0)  # the block rises 3 m by t = 8 s: out of reach
    with pytest.raises(TrajectoryError, match="arm 1 at t = "):
        check_reachable(system, traj)
    check_reachable(system, traj, duration_s=4.0)
    times, qs = ik_along(system, traj, duration_s=4.0)
    assert times[-1] == pytest.approx(4.0) and np.max(np.diff(times)) <= 0.01 + 1e-12
    assert qs.shape == (len(times), system.nq)


def test_reachability_sample_cap_is_named(system):
    from mobicoop.model.reachability import MAX_SAMPLES, check_reachable

    traj = _traj(system, late_dz=0.0, t_late=200.0)
    with pytest.raises(TrajectoryError, match=f"cap of {MAX_SAMPLES}"):
        check_reachable(system, traj)
    with pytest.raises(TrajectoryError, match="duration_s"):
        check_reachable(system, traj, duration_s=float("nan"))


@pytest.mark.parametrize("arm", ["panda", "xarm7"])
def test_seven_dof_pair_follows_the_paper_scenario(arm):
    from mobicoop.model.reachability import ik_along
    from mobicoop.scenario import make_trajectory

    s = mobicoop.load_system(arm)
    times, qs = ik_along(s, make_trajectory(s, check=False))
    assert times[-1] == pytest.approx(10.0)
    assert min(joint_limit_margin(s, q) for q in qs) > 0.5
    assert max(_closed(s, q) for q in qs[::50]) < 1e-8


# ------------------------------------------------------------------ bad input


def test_unknown_arm_lists_the_valid_names():
    with pytest.raises(ModelError, match=r"unknown arm 'kuka'.*'puma560'.*'panda'.*'xarm7'"):
        mobicoop.load_system("kuka")
    with pytest.raises(ModelError, match=r"unknown arm 'kuka'"):
        mobicoop.load_system(("puma560", "kuka"))
    with pytest.raises(ModelError, match=r"n_arms = 3 disagrees with the 2 arms"):
        mobicoop.load_system(("puma560", "panda"), 3)


def test_tip_not_below_base():
    path = _erd_root() / ERD["panda"][0]
    with pytest.raises(
        ModelError,
        match=r"tip link 'panda_link3' is not below base link "
        r"'panda_link5'",
    ):
        ArmSpec.from_urdf(path, "panda_link5", "panda_link3")
    with pytest.raises(ModelError, match=r"no link 'panda_link9'.*panda_link0"):
        ArmSpec.from_urdf(path, "panda_link0", "panda_link9")


def test_unsupported_joint_type():
    """The Kinova Jaco 2 of example-robot-data has continuous joints (no position limits)."""
    path = _erd_root() / "kinova_description/robots/kinova.urdf"
    with pytest.raises(
        ModelError,
        match=r"j2s6s200_joint_1.*type 'continuous'.*supported: "
        r"revolute, prismatic, fixed",
    ):
        ArmSpec.from_urdf(path, "j2s6s200_link_base", "j2s6s200_end_effector")


def test_object_beyond_the_payload():
    with pytest.raises(
        ModelError,
        match=r"object of 10 kg is beyond the arms' payload.*"
        r"at most 6 kg.*panda 3 kg",
    ):
        mobicoop.load_system("panda", obj=ObjectSpec(10.0, (0.2, 0.15, 0.4)))


def test_pedestal_outside_the_chassis():
    with pytest.raises(ModelError, match=r"pedestal of arm 1 .* outside the 1.000 x 1.000 m"):
        default_spec("puma560", 2, platform=PlatformSpec(size=(1.0, 1.0, 0.25)))
    # a platform given without a size is sized for the mounts (nothing floats)
    spec = default_spec("puma560", 3, platform=PlatformSpec(total_mass=40.0))
    assert spec.platform.size[0] > 1.0


def test_bad_arm_spec_values():
    a = puma560()
    with pytest.raises(ModelError, match=r"6 joints, 5 armature values"):
        dataclasses.replace(a, armature=a.armature[:5])
    with pytest.raises(ModelError, match=r"kind 'spherical'"):
        dataclasses.replace(a, joints=(dataclasses.replace(a.joints[0], kind="spherical"), *a.joints[1:]))
    with pytest.raises(ModelError, match=r"joint 1: needs lower < upper"):
        dataclasses.replace(a, joints=(dataclasses.replace(a.joints[0], effort=0.0), *a.joints[1:]))


def test_shipped_files_untouched(system):
    from mobicoop.model.models import generated_urdfs
    from mobicoop.model.system import urdf_path

    for name, text in generated_urdfs().items():
        assert urdf_path(name).read_text() == text
    assert system_urdf(default_spec()) == urdf_path().read_text()


def test_redundant_ik_keeps_the_limit_margin_and_the_posture():
    """A nominal posture with joint 1 on its upper limit: the grasp IK still closes the
    grasp and ends at least IK_LIMIT_MARGIN inside every limit (to the final Newton steps'
    1e-6); with the shipped nominal posture q0 sits at it (the null-space pull)."""
    from mobicoop.model.system import IK_LIMIT_MARGIN

    panda = get_arm("panda")
    seed = list(panda.ik_seed)
    seed[0] = panda.joints[0].upper
    s = build_system(default_spec(dataclasses.replace(panda, ik_seed=tuple(seed)), 2))
    assert _closed(s, s.q0) < 1e-10
    assert joint_limit_margin(s, s.q0) >= IK_LIMIT_MARGIN - 1e-6
    assert s.q0[s.q_arms[0]][0] < panda.joints[0].upper - IK_LIMIT_MARGIN
    nominal = mobicoop.load_system("panda")
    np.testing.assert_allclose(nominal.q0[nominal.q_arms[0]], panda.ik_seed, atol=0.05)


def test_tiago_arm_from_its_torso_and_moving_side_branches():
    """TIAGo's arm from the whole robot: the head moving on the torso (the fixed base) is
    left out; with base_link the torso lift joins the chain and the head on it is refused."""
    path = _erd_root() / "tiago_description/robots/tiago.urdf"
    arm = ArmSpec.from_urdf(path, "torso_lift_link", "arm_tool_link", name="tiago_arm")
    assert arm.dof == 7 and all(j.kind == "revolute" for j in arm.joints)
    np.testing.assert_array_equal(arm.effort_limits, [39, 39, 17.86, 17.86, 3, 6.6, 6.6])
    with pytest.raises(ModelError, match=r"moving side branch \(joint 'head_1_joint'"):
        ArmSpec.from_urdf(path, "base_link", "arm_tool_link")


def test_load_arguments_rebuild_the_system(system):
    assert system.load_arguments == {"arm": "puma560", "n_arms": 2}
    s = mobicoop.load_system(("puma560", "panda"))
    args = s.load_arguments
    assert args == {"arm": "puma560,panda", "n_arms": 2}
    assert mobicoop.load_system(**args).spec == s.spec
    custom = mobicoop.load_system("panda", obj=ObjectSpec(2.0, (0.2, 0.15, 0.4)))
    assert custom.load_arguments is None
