"""Closed-chain simulator checked against physics."""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from reference_dynamics import report_forward_dynamics

import mobicoop
from mobicoop.controllers.base import Command, Controller
from mobicoop.kernels.grasp import grasp_map
from mobicoop.kernels.payload import object_bias, object_inertia_matrix
from mobicoop.model.state import compute_state
from mobicoop.sim.simulator import Simulator


class Torques(Controller):
    """Open-loop controller: a fixed torque, or a seeded random one per call."""

    def __init__(self, n, scale=0.0, seed=0, tau=None):
        self.n, self.scale, self.seed, self.tau = n, scale, seed, tau
        self.calls = []

    def reset(self, system, period_s):
        self.rng = np.random.default_rng(self.seed)
        self.calls = []

    def compute(self, meas):
        if meas is not None:
            self.calls.append(meas.t)
        if self.tau is not None:
            return Command(np.array(self.tau))
        return Command(self.scale * self.rng.standard_normal(self.n))


def with_model(system, **changes):
    model = system.model.copy()
    for k, val in changes.items():
        setattr(model, k, val)
    return dataclasses.replace(system, model=model)


@pytest.mark.parametrize("L", [1, 2, 3])
def test_constraint_dynamics_equals_report_eq6(L, rng):
    s = mobicoop.load_system("puma560", L)
    sim = Simulator(s)
    for _ in range(3):
        q = pin.integrate(s.model, s.q0, 0.1 * rng.standard_normal(s.nv))
        q, v = sim.project_state(q, rng.standard_normal(s.nv))
        tau = np.zeros(s.nv)
        tau[s.v_robot] = 30 * rng.standard_normal(s.nv_robot)
        a, f = sim.dynamics(q, v, tau)
        a2, f2 = report_forward_dynamics(s, q, v, tau[s.v_robot])
        assert np.max(np.abs(a - a2)) <= 1e-8 * np.max(np.abs(a))
        assert np.max(np.abs(f - f2)) <= 1e-8 * np.max(np.abs(f))


def test_loops_stay_closed_in_a_passive_drop(system):
    sim = Simulator(system)
    res = sim.run(Torques(system.nv_robot), 1.0, 1000.0)
    assert res.stable
    assert np.max(res.grasp_gap) <= 1e-8
    # without projection the same fall opens the loops (drift), which projection prevents
    free = Simulator(system, project=False).run(Torques(system.nv_robot), 1.0, 1000.0)
    assert np.max(free.grasp_gap) > 100 * max(np.max(res.grasp_gap), 1e-14)


def kinetic_energy(system, q, v):
    return pin.computeKineticEnergy(system.model, system.model.createData(), q, v)


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_energy_conserved_without_gravity(system, rng):
    s = with_model(system, gravity=pin.Motion.Zero())
    sim = Simulator(s, max_step=2.5e-4)
    q0, v0 = sim.project_state(s.q0, 0.5 * rng.standard_normal(s.nv))
    res = sim.run(Torques(s.nv_robot), 2.0, 1000.0, q0=q0, v0=v0)
    E = np.array([kinetic_energy(s, q, v) for q, v in zip(res.q, res.v, strict=True)])
    assert E[0] > 0.1
    assert np.max(np.abs(E - E[0])) <= 0.02 * E[0]  # 2 % over 2 s (semi-implicit Euler)


def test_energy_conserved_with_gravity(system, rng):
    sim = Simulator(system, max_step=2.5e-4)
    q0, v0 = sim.project_state(system.q0, 0.2 * rng.standard_normal(system.nv))
    res = sim.run(Torques(system.nv_robot), 1.0, 1000.0, q0=q0, v0=v0)
    d = system.model.createData()
    E = np.array(
        [
            pin.computeKineticEnergy(system.model, d, q, v) + pin.computePotentialEnergy(system.model, d, q)
            for q, v in zip(res.q, res.v, strict=True)
        ]
    )
    scale = np.max(np.abs(E - pin.computePotentialEnergy(system.model, d, res.q[-1]))) + 1.0
    assert np.max(np.abs(E - E[0])) <= 0.02 * scale


def test_newton_euler_holds_on_the_log(system):
    sim = Simulator(system)
    res = sim.run(Torques(system.nv_robot, scale=20.0, seed=3), 0.2, 500.0)
    d = system.model.createData()
    for k in range(0, len(res.t), 7):
        q, v, a, tau, f = res.q[k], res.v[k], res.a[k], res.tau[k], res.f_h[k]
        st = compute_state(system, system.model, d, q, v)
        lhs = st.M @ a[system.v_robot] + st.h + st.J.T @ f.ravel()
        np.testing.assert_allclose(lhs, tau[system.v_robot], atol=1e-7 * (1 + np.abs(tau).max()))
        R = st.object_pose.rotation
        vo = v[system.v_object]
        ao = a[system.v_object]
        a_b = np.concatenate([R @ (ao[:3] + np.cross(vo[3:], vo[:3])), R @ ao[3:]])
        Mb = object_inertia_matrix(system.object_mass, system.object_inertia_body, R)
        qb = object_bias(
            system.object_mass,
            system.object_inertia_body,
            R,
            st.object_velocity[3:],
            system.model.gravity.linear,
        )
        np.testing.assert_allclose(Mb @ a_b + qb, grasp_map(st.s) @ f.ravel(), atol=1e-7)
        assert np.all(tau[system.v_object] == 0.0)


def test_zero_order_hold_and_call_count(system):
    ctrl = Torques(system.nv_robot, scale=5.0, seed=1)
    res = Simulator(system, max_step=1e-3).run(ctrl, 1.0, 120.0)
    # 120 calls per simulated second, exactly at the control instants (the t = 0 dry
    # call that sets the first sensor reading is discarded by reset)
    assert len(ctrl.calls) == 120
    np.testing.assert_allclose(ctrl.calls, np.arange(120) / 120, atol=1e-12)
    assert len(res.t) == 120
    # held torques: what was applied over each interval is what the controller returned
    ctrl2 = Torques(system.nv_robot, scale=5.0, seed=1)
    ctrl2.reset(system, 1 / 120)
    expected = np.array([ctrl2.compute(None).tau for _ in range(120)])
    np.testing.assert_array_equal(res.tau[:, system.v_robot], expected)
    np.testing.assert_allclose(np.diff(res.t), 1 / 120, atol=1e-12)
    assert res.metadata["substeps"] == 9  # ceil(8.33 ms / 1 ms)


def test_determinism(system):
    a = mobicoop.run_scenario(inertia_error=0.3, seed=7, duration_s=0.3)
    b = mobicoop.run_scenario(inertia_error=0.3, seed=7, duration_s=0.3)
    for key in ("q", "v", "tau", "f_h"):
        assert np.array_equal(a.arrays[key], b.arrays[key])


def test_sensor_frames_round_trip(system, rng):
    from mobicoop.kernels.chains import kinematic_tables
    from mobicoop.sim.sensors import FTSensors, FTSensorSpec, readings_to_world, sensor_readings

    d = system.model.createData()
    pin.framesForwardKinematics(system.model, d, system.q0)
    tb = kinematic_tables(system)
    H = np.array([d.oMi[int(j)].homogeneous for j in tb.parent_joints])
    f = rng.standard_normal((2, 6))
    zero = np.zeros((2, 6))
    r = sensor_readings(f, H, tb.Rl, tb.pl, tb.Rs, tb.ps, np.zeros(6), zero)
    # the reading is the same wrench in the sensor frame at its origin (Pinocchio's Force)
    for i in range(2):
        g, sF = d.oMf[system.arm_grasp_ids[i]], d.oMf[system.ft_sensor_ids[i]]
        fw = pin.Force(f[i, :3], f[i, 3:])  # at the grasp point, world axes
        at_sensor = pin.SE3(sF.rotation, sF.translation).actInv(pin.SE3(np.eye(3), g.translation).act(fw))
        np.testing.assert_allclose(r[i], at_sensor.vector, atol=1e-12)
    np.testing.assert_allclose(readings_to_world(r, H, tb.Rl, tb.pl, tb.Rs, tb.ps), f, atol=1e-12)
    spec = FTSensorSpec(force_noise_N=1.0, moment_noise_Nm=0.1, seed=5)
    n1, n2 = FTSensors(2, spec).noise(), FTSensors(2, spec).noise()
    assert np.array_equal(n1, n2) and np.abs(n1).max() > 0
    assert not FTSensors(2).noise().any()


def test_bad_input(system):
    sim = Simulator(system, max_step=1e-3)
    with pytest.raises(mobicoop.ConfigurationError, match="positive"):
        sim.run(Torques(system.nv_robot), 0.1, 0.0)
    with pytest.raises(mobicoop.ConfigurationError, match="above the physics rate"):
        sim.run(Torques(system.nv_robot), 0.1, 5000.0)
    nan = np.full(system.nv_robot, np.nan)
    res = sim.run(Torques(system.nv_robot, tau=nan), 0.1, 100.0)  # a result, not a crash
    assert not res.stable and "non-finite" in res.reason and res.fail_time_s == 0.0
    with pytest.raises(mobicoop.SimulationError, match="shape"):
        sim.run(Torques(system.nv_robot - 1), 0.1, 100.0)
    with pytest.raises(mobicoop.ConfigurationError, match="no control instant"):
        sim.run(Torques(system.nv_robot), 1e-6, 100.0)
    for e in (-0.1, 1.0, float("nan")):
        with pytest.raises(mobicoop.ConfigurationError, match=r"\[0, 1\)"):
            mobicoop.perturbed_model(system, e)


def test_modelling_errors_pattern(system):
    m, pat = mobicoop.perturbed_model(system, 0.3, seed=2)
    m2, pat2 = mobicoop.perturbed_model(system, 0.3, seed=2)
    assert pat == pat2
    factors = np.array(list(pat["bodies"].values()))
    np.testing.assert_allclose(np.abs(factors - 1.0), 0.3)
    for j in range(1, m.njoints):
        f = pat["bodies"][m.names[j]]
        assert m.inertias[j].mass == pytest.approx(system.model.inertias[j].mass * f)
    assert system.model.inertias[1].mass != m.inertias[1].mass  # plant untouched, copy changed


def merged_tree_urdf(system):
    """The L = 1 system with the object welded (fixed joint) to the gripper instead of free."""
    import re

    pl = system.model.frames[system.object_grasp_ids[0]].placement.inverse()  # object in grasp
    rpy = pin.rpy.matrixToRpy(pl.rotation)
    xyz = " ".join(repr(float(x)) for x in pl.translation)
    rpys = " ".join(repr(float(x)) for x in rpy)
    text, n = re.subn(
        r'<joint name="object_joint" type="floating">.*?</joint>',
        f'<joint name="object_joint" type="fixed"><origin xyz="{xyz}" rpy="{rpys}"/>'
        f'<parent link="arm1_grasp"/><child link="object"/></joint>',
        system.urdf,
        flags=re.S,
    )
    assert n == 1
    return text


def test_one_arm_closed_loop_equals_merged_tree():
    """L = 1: the simulator (object free, 6-D loop, projection) against a plain tree model with
    the object's inertia merged into the last link (Pinocchio ABA, armature included), under
    the same torque sequence (100 Hz zero-order hold, 1 s). Both are first-order integrators,
    so both must converge to the same fine-step tree solution (dt = 10 us) as dt shrinks."""
    s = mobicoop.load_system("puma560", 1)
    tree = pin.buildModelFromXML(merged_tree_urdf(s))
    assert tree.nv == s.nv_robot
    tree.armature = np.array(s.model.armature[s.v_robot])
    td = tree.createData()
    q_tree0 = s.q0[s.q_robot].copy()
    tau_g = pin.computeGeneralizedGravity(tree, td, q_tree0)
    taus = tau_g + 5.0 * np.random.default_rng(11).standard_normal((100, s.nv_robot))

    class Replay(Torques):
        def reset(self, system, period_s):
            self.k = -1

        def compute(self, meas):
            self.k += 1
            return Command(taus[min(self.k, 99)])

    def tree_run(dt):
        q, v, out = q_tree0.copy(), np.zeros(tree.nv), []
        for k in range(100):
            out.append(q.copy())
            for _ in range(int(round(0.01 / dt))):
                a = pin.aba(tree, td, q, v, taus[k])
                v = v + dt * a
                q = pin.integrate(tree, q, dt * v)
        return np.array(out)

    ref = tree_run(1e-5)
    assert np.max(np.abs(ref - q_tree0)) > 0.05  # the arm really moved
    err = {}
    for dt in (1e-3, 2.5e-4):
        res = Simulator(s, max_step=dt).run(Replay(s.nv_robot), 1.0, 100.0)
        sim_q = res.q[:, s.q_robot]
        err[dt] = np.max(np.abs(sim_q - ref))
        # same step: closed loop and merged tree agree far below their own step error
        assert np.max(np.abs(sim_q - tree_run(dt))) <= 0.1 * np.max(np.abs(tree_run(dt) - ref))
    # measured: 1.5e-3 rad at 1 ms, 3.6e-4 rad at 0.25 ms (first order)
    assert err[2.5e-4] <= 5e-4
    assert err[1e-3] / err[2.5e-4] > 3.0


def test_public_physics_methods_refuse_bad_arrays(system):
    sim = Simulator(system)
    q, v, tau = system.q0.copy(), np.zeros(system.nv), np.zeros(system.nv)
    cases = [
        (lambda: sim.step(q, v, np.zeros(3), 1e-3), mobicoop.SimulationError, "tau must have shape"),
        (
            lambda: sim.dynamics(np.full(system.nq, np.nan), v, tau),
            mobicoop.SimulationError,
            "q has non-finite",
        ),
        (lambda: sim.measure(0.0, q, v, np.zeros((3, 6))), mobicoop.SimulationError, "f_h must have shape"),
        (lambda: sim.step(q, v, tau, -1.0), mobicoop.ConfigurationError, "positive"),
        (lambda: sim.project_state(q[:3], v), mobicoop.SimulationError, "q must have shape"),
        (lambda: sim.dynamics(q, "fast", tau), mobicoop.SimulationError, "not a numeric array"),
    ]
    for fn, exc, needle in cases:
        with pytest.raises(exc, match=needle):
            fn()


def test_projection_step_reads_pinocchio_placements_when_chains_are_not_compiled(system):
    """A system whose chains the compiled forward kinematics does not know projects with
    Pinocchio's data.oMi: the same Newton step as the compiled chains, to 1e-12."""
    from mobicoop.kernels.chains import compiled_tables, kinematic_tables, parent_placements
    from mobicoop.sim.simulator import projection_step

    rng = np.random.default_rng(11)
    m = system.model
    d = m.createData()
    q = pin.integrate(m, system.q0, 1e-3 * rng.standard_normal(m.nv))  # loops opened a little
    v = rng.standard_normal(m.nv)
    tb = kinematic_tables(system)
    Minv = pin.computeMinverse(m, d, q)
    e1, out1 = projection_step(q, v, Minv, d.J, np.empty((system.n_arms, 4, 4)), compiled_tables(tb))
    H = parent_placements(d, tb, m)  # data.oMi, left at q by computeMinverse
    e2, out2 = projection_step(q, v, Minv, d.J, H, compiled_tables(tb._replace(chains_ok=False)))
    assert e1 > 1e-5 and abs(e1 - e2) <= 1e-12 * e1
    assert np.max(np.abs(out1 - out2)) <= 1e-12 * np.max(np.abs(out1))


def test_physics_results_are_not_views_of_pinocchio_data(system, rng):
    """dynamics() and step() hand out arrays the next call does not overwrite."""
    sim = Simulator(system)
    q, v = sim.project_state(system.q0, np.zeros(system.nv))
    tau = np.zeros(system.nv)
    tau[system.v_robot] = 20 * rng.standard_normal(system.nv_robot)
    a, f = sim.dynamics(q, v, tau)
    q1, v1, a1, f1 = sim.step(q, v, tau, 1e-3, wrenches=True)
    kept = [x.copy() for x in (a, f, q1, v1, a1, f1)]
    sim.dynamics(q, v, -tau)
    sim.step(q1, v1, -tau, 1e-3, wrenches=True)
    for x, y in zip((a, f, q1, v1, a1, f1), kept, strict=True):
        assert np.array_equal(x, y)
    assert np.array_equal(a, a1) and np.array_equal(f, f1)
