"""Compliant grasps (mobicoop.sim.compliance): stability of the stiff springs at the default
step, energy conservation, the rigid limit, the sensors' sign, the slip limits."""

import numpy as np
import pinocchio as pin
import pytest

from mobicoop.controllers.dynamic import DynamicHybridController
from mobicoop.exceptions import ConfigurationError
from mobicoop.scenario import ScenarioConfig, default_system, make_trajectory, run_scenario
from mobicoop.sim.compliance import (
    DEFAULT_STIFFNESS,
    CompliantSimulator,
    GraspSpec,
    grasp_displacements,
    grasp_energy,
    slip_check,
    slip_margins,
)
from mobicoop.sim.simulator import Simulator

STIFF = tuple(100 * k for k in DEFAULT_STIFFNESS)


@pytest.fixture(scope="module")
def hold():
    """(system, q0, holding torque (nv,)): the dynamic controller's t = 0 command at rest."""
    s = default_system()
    c = DynamicHybridController(s, make_trajectory(s))
    c.reset(s, 1e-3)
    q, v = s.q0.copy(), np.zeros(s.model.nv)
    cmd = c.compute(Simulator(s).measure(0.0, q, v, np.zeros((s.n_arms, 6))))
    tau = np.zeros(s.model.nv)
    tau[s.v_robot] = cmd.tau
    return s, q, tau


def _energy_series(s, q, tau, sim, K, steps=1000, dt=1e-3):
    """Total energy minus the work of the constant torque, kinetic and spring energies."""
    v = np.zeros(s.model.nv)
    E0 = grasp_energy(s, q, v, K)["total"]
    W, tot, kin, spr = 0.0, [], [], []
    for _ in range(steps):
        qn, v, _, _ = sim.step(q, v, tau, dt)
        W += tau @ pin.difference(s.model, q, qn)  # constant generalised force: exact work
        q = qn
        E = grasp_energy(s, q, v, K)
        tot.append(E["total"] - W)
        kin.append(E["kinetic"])
        spr.append(E["spring"])
    return E0, np.array(tot), np.array(kin), np.array(spr), q


def test_trapezoidal_conserves_energy_of_the_stiffest_grasp(hold):
    """Zero damping, 100 x the default stiffness, holding torque, 1 s at 1 ms (omega dt ~ 26
    on the wrist link: semi-implicit Euler's bound is 2): the total energy drifts <= 1e-3 of
    the largest kinetic or spring energy reached (not of the gravity potential's datum)."""
    s, q, tau = hold
    sim = CompliantSimulator(s, GraspSpec("compliant", stiffness=STIFF, damping=0.0), theta=0.5)
    E0, tot, kin, spr, qe = _energy_series(s, q, tau, sim, STIFF)
    scale = max(kin.max(), spr.max())
    assert scale > 1e-5  # the springs did load and oscillate
    assert np.abs(tot - E0).max() <= 1e-3 * scale
    assert np.abs(grasp_displacements(s, qe)).max() < 1e-3  # bounded: no blow-up


def test_implicit_euler_default_is_stable_and_never_gains_energy(hold):
    """The default integrator (theta = 1) at 1 ms with the stiffest grasp and no damping:
    bounded, the energy never rises above its start (dissipative, stable), and its drift is
    <= 1e-3 of the total energy (gravity from the world origin, the floor)."""
    s, q, tau = hold
    sim = CompliantSimulator(s, GraspSpec("compliant", stiffness=STIFF, damping=0.0))
    E0, tot, kin, _, qe = _energy_series(s, q, tau, sim, STIFF)
    assert tot.max() <= E0 * (1 + 1e-12)
    assert np.abs(tot - E0).max() <= 1e-3 * abs(E0)
    assert np.abs(grasp_displacements(s, qe)).max() < 1e-3
    assert kin.max() < 1.0


def test_explicit_step_of_the_same_grasp_diverges(hold):
    """The case that motivates the implicit step: the same spring with semi-implicit Euler
    (the trapezoid's acceleration, v += dt a, q += dt v) leaves every bound."""
    s, q, tau = hold
    sim = CompliantSimulator(s, GraspSpec("compliant", stiffness=STIFF, damping=0.0))
    v = np.zeros(s.model.nv)
    for _ in range(200):
        a, _ = sim.dynamics(q, v, tau)
        v = v + 1e-3 * a
        q = pin.integrate(s.model, q, 1e-3 * v)
        if not np.isfinite(q).all() or np.abs(grasp_displacements(s, q)).max() > 0.1:
            break
    assert not np.isfinite(q).all() or np.abs(grasp_displacements(s, q)).max() > 0.1


def test_sensor_wrench_is_the_spring_on_the_object():
    """Object moved 1 mm along world x from the closed grasps: each f_h (arm ON object,
    world axes) pulls it back, -K e rotated to world axes."""
    s = default_system()
    sim = CompliantSimulator(s, GraspSpec("compliant", damping=0.0))
    q = s.q0.copy()
    q[s.q_object.start] += 1e-3
    _, f = sim.dynamics(q, np.zeros(s.model.nv), np.zeros(s.model.nv))
    assert np.all(f[:, 0] < 0)
    assert np.allclose(f[:, 1:3], 0, atol=1e-6 * abs(f[0, 0]))
    e = grasp_displacements(s, q)
    K = np.array(DEFAULT_STIFFNESS)
    assert np.allclose(np.linalg.norm(f[:, :3], axis=1), np.linalg.norm(K[:3] * e[:, :3], axis=1), rtol=1e-3)


def test_stiff_compliant_run_converges_to_the_rigid_one():
    """Dynamic controller, paper scenario, 2 s: with 100 x the default stiffness the object
    error is within 5 % of the rigid run's and the internal-force error within 0.5 N (the
    rigid run's is ~1e-10 N, so a relative 5 % is not measurable)."""
    rig = run_scenario(controller="dynamic", duration_s=2.0).metrics()
    com = run_scenario(
        controller="dynamic", grasp="compliant", grasp_stiffness=STIFF, duration_s=2.0
    ).metrics()
    assert rig["stable"] and com["stable"]
    e_r, e_c = rig["object_position_error_max_m"], com["object_position_error_max_m"]
    assert abs(e_c - e_r) <= 0.05 * e_r
    assert com["internal_force_error_max_N"] <= 0.5
    assert com["grasp_gap_max"] < 1e-3  # the compliant displacement, small


def test_slip_margins():
    g = GraspSpec(friction=0.5, pad_m=(0.02, 0.03), preload_N=100.0)
    assert slip_margins(np.zeros((1, 6)), g)[0] == 1.0
    on_cone = np.array([[30.0, 40.0, 0.0, 0, 0, 0]])  # ||f_t|| = 50 = mu N
    assert slip_margins(on_cone, g)[0] == pytest.approx(0.0)
    assert slip_margins(on_cone * 1.2, g)[0] < 0
    assert slip_margins(np.array([[0, 0, -150.0, 0, 0, 0]]), g)[0] < -1  # pulled off the pads
    cop = np.array([[0, 0, 0, 0, 2.0, 0]])  # m_y = b_x N
    assert slip_margins(cop, g)[0] == pytest.approx(0.0)
    torsion = np.array([[0, 0, 0, 0, 0, 0.5 * g.torsion_radius_m * 100]])
    assert slip_margins(torsion, g)[0] == pytest.approx(0.0)
    assert slip_check({"grasp_slip_margin_min": -0.2})[0]
    assert slip_check({"grasp_slip_margin_min": 0.3}) == (False, "")


def test_slip_metrics_of_a_rigid_run_and_a_weak_grip():
    """The rigid paper run holds (margin in (0, 1)); the same run with a 40 N grip would
    slip (the 49 N weight share exceeds mu N = 32 N)."""
    m = run_scenario(controller="dynamic", duration_s=0.2).metrics()
    assert 0 < m["grasp_slip_margin_min"] < 1 and m["grasp_slipped"] is False
    assert m["verdict"] == "ok"
    w = run_scenario(controller="dynamic", duration_s=0.2, grasp_preload_N=40.0).metrics()
    assert w["grasp_slipped"] is True and w["grasp_slip_margin_min"] < 0
    # a run whose grasps would slip is not ok, and says why
    assert w["verdict"] == "slipped" and "slip" in w["verdict_reason"] and w["stability"] == "stable"


@pytest.mark.parametrize(
    "kw, word",
    [
        ({"grasp": "soft"}, "compliant"),
        ({"grasp": "compliant", "grasp_stiffness": 0.0}, "stiffness"),
        ({"grasp_stiffness": (1.0, 2.0)}, "6 numbers"),
        ({"grasp_damping": -1.0}, "damping"),
        ({"grasp_friction": 0.0}, "friction"),
        ({"grasp_preload_N": float("nan")}, "preload"),
    ],
)
def test_bad_grasp_settings(kw, word):
    with pytest.raises(ConfigurationError, match=word):
        ScenarioConfig(**kw)


def test_cli_compliant_flags(tmp_path):
    from mobicoop.cli import main

    out = tmp_path / "m.json"
    rc = main(["simulate", "--grasp", "compliant", "--grasp-stiffness", "1e7", "--duration", "0.05",
               "--json", str(out)])  # fmt: skip
    assert rc == 0
    import json

    m = json.loads(out.read_text())
    assert "grasp_slip_margin_min" in json.dumps(m)


# ----------------------------------------------------------------------------- impedance
@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_impedance_on_compliant_grasps_with_inertia_errors(seed):
    """Impedance controller, +-30 % inertia errors, 1 kHz, compliant default grasps, the
    paper scenario's first 5 s (its acceleration and cruise): ok, object error <= 5 mm,
    the grasps hold."""
    m = run_scenario(
        controller="impedance", grasp="compliant", inertia_error=0.3, seed=seed, duration_s=5.0
    ).metrics()
    assert m["stable"] and m["verdict"] == "ok", m["reason"]
    assert m["object_position_error_max_m"] <= 5e-3
    assert m["grasp_slipped"] is False


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_impedance_internal_feedback_is_what_holds_the_internal_wrench():
    """With k_f = 0 (no internal impedance, motion loops only) the +-30 % error's internal
    force is larger than with the default k_f = 0.5 on rigid grasps (the feedback acts)."""
    from mobicoop.controllers.impedance import ImpedanceController
    from mobicoop.model.model_errors import perturbed_model

    s = default_system()
    traj = make_trajectory(s)
    model, _ = perturbed_model(s, 0.3, 0)
    errs = []
    for kf in (0.0, 0.5):
        c = ImpedanceController(s, traj, model=model, force_feedback=kf)
        errs.append(run_scenario(controller=c, inertia_error=0.3, duration_s=1.0).metrics())
    assert errs[1]["internal_force_error_max_N"] < 0.7 * errs[0]["internal_force_error_max_N"]
    with pytest.raises(ConfigurationError, match="force_feedback"):
        ImpedanceController(s, traj, force_feedback=1.0)


def test_impedance_has_the_controllers_attributes():
    from mobicoop.controllers.impedance import ImpedanceController

    s = default_system()
    c = ImpedanceController(s, make_trajectory(s), load_distribution="min-norm")
    assert c.name == "impedance" and c.load_distribution_name == "min-norm"
    for attr in ("gains", "distribution_code", "allocation_report", "force_servo"):
        assert hasattr(c, attr)
    assert "impedance" in __import__("mobicoop.scenario", fromlist=["CONTROLLERS"]).CONTROLLERS


# ----------------------------------------------------------------------------- contact
def _contact_task():
    import json
    from importlib import resources

    return json.loads((resources.files("mobicoop") / "data" / "contact_scenario.json").read_text())


@pytest.mark.parametrize("grasp, seed", [("compliant", 0), ("compliant", 1), ("compliant", 2), ("rigid", 0)])
@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_impedance_contact_task(grasp, seed):
    """Press on a wall with 20 N while lifting 10 cm along it (contact_scenario.json),
    +-30 % inertia errors, 1 kHz, 1 s settling in contact: ok, contact-force error <= 2 N
    at every logged instant, object error <= 5 mm, the grasps hold."""
    m = run_scenario(
        controller="impedance",
        grasp=grasp,
        inertia_error=0.3,
        seed=seed,
        trajectory=_contact_task(),
        settle_s=1.0,
    ).metrics()
    assert m["stable"] and m["verdict"] == "ok", m["reason"]
    assert m["contact_force_error_max_N"] <= 2.0
    assert abs(m["contact_force_mean_N"] - 20.0) <= 0.5
    assert m["object_position_error_max_m"] <= 5e-3
    assert m["grasp_slipped"] is False


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_contact_without_force_control_misses_the_force():
    """The report's dynamic controller does not regulate a contact force: in the same task
    its contact-force error is far above 2 N (the metric measures what it claims)."""
    m = run_scenario(
        controller="dynamic", inertia_error=0.3, trajectory=_contact_task(), settle_s=1.0
    ).metrics()
    assert m["contact_force_error_max_N"] > 10.0


@pytest.mark.e2e  # long: runs in the end-to-end lane
def test_contact_pushes_the_object_out_of_the_plane():
    from mobicoop.model.contact import anchored, contact_force, parse_contact

    s = default_system()
    sec = parse_contact({"point": [0.0, 0.0, 0.0], "normal": [0, 0, 2.0], "stiffness": 1e4, "friction": 0.5})
    assert sec["normal"] == [0.0, 0.0, 1.0]
    p0 = s.q0[s.q_object][:3]
    c = anchored(sec, p0 + np.array([0, 0, 1e-3]))  # plane 1 mm above the COM: 1 mm deep
    v = np.zeros(s.model.nv)
    v[s.v_object.start] = 1.0  # sliding along the object's local x (world x)
    Q, f, depth = contact_force(s.q0, v, s.q_object.start, s.v_object.start, np.zeros(3), *c.arrays())
    assert depth == pytest.approx(1e-3) and f[2] == pytest.approx(10.0)
    R = pin.XYZQUATToSE3(s.q0[s.q_object]).rotation
    slide = R @ np.array([1.0, 0, 0])
    assert f[:3] @ slide == pytest.approx(-0.5 * 10.0, rel=1e-5)  # Coulomb, against the slip


@pytest.mark.parametrize(
    "section, word",
    [
        ({"point": [0, 0, 0], "normal": [0, 0, 1]}, "stiffness"),
        ({"point": [0, 0, 0], "normal": [0, 0, 0], "stiffness": 1.0}, "non-zero"),
        ({"point": [0, 0], "normal": [0, 0, 1], "stiffness": 1.0}, "3 finite"),
        ({"point": [0, 0, 0], "normal": [0, 0, 1], "stiffness": 1.0, "force": -1}, "force"),
        ({"point": [0, 0, 0], "normal": [0, 0, 1], "stiffness": 1.0, "sticky": True}, "valid keys"),
        ([1, 2], "JSON object"),
    ],
)
def test_bad_contact_sections(section, word):
    from mobicoop.exceptions import TrajectoryError
    from mobicoop.model.trajectory import parse_trajectory

    with pytest.raises(TrajectoryError, match=word):
        parse_trajectory({"contact": section})


def test_grasp_study_helpers():
    """The comparison's runner and the contact figure, on a short cut of the plan."""
    from mobicoop.studies.grasp_study import contact_task, grasp_comparison, plot_contact_task

    out = grasp_comparison(
        {"controllers": ("impedance",), "scenarios": {"paper": None}, "seeds": (0,)}, duration_s=0.1
    )
    cell = out["paper"]["impedance"]["compliant"]
    assert cell["summary"]["ok_rate"] == 1.0 and set(cell["runs"]) == {0}
    assert cell["summary"]["grasp_slip_margin_min"] == cell["runs"][0]["grasp_slip_margin_min"]
    r = contact_task(duration_s=0.1, settle_s=0.0)
    fig = plot_contact_task({"impedance, compliant": r})
    assert len(fig.axes[0].lines) == 2


def test_compiled_grasp_kinematics_match_pinocchio():
    """E = log6(aMo) and G = J_o - Ad(oMa) J_a (LOCAL) of the compiled kernel against
    Pinocchio's frames at a configuration with the grasps opened by 2 cm / 0.3 rad."""
    from mobicoop.sim.compliance import _grasp_terms

    s = default_system()
    m = s.model
    sim = CompliantSimulator(s)
    q = pin.integrate(m, s.q0, np.random.default_rng(3).normal(0, 0.02, m.nv))
    iq = s.q_object.start
    q[iq + 3 : iq + 7] = pin.Quaternion(
        pin.exp3(np.array([0.3, -0.1, 0.2])) @ pin.Quaternion(q[iq + 3 : iq + 7]).matrix()
    ).coeffs()
    d = sim.data
    pin.computeAllTerms(m, d, q, np.zeros(m.nv))
    _grasp_terms(sim, q)
    E, G, JL, _ = sim._buf
    pin.updateFramePlacements(m, d)
    for i, (fa, fo) in enumerate(zip(s.arm_grasp_ids, s.object_grasp_ids, strict=True)):
        aMo = d.oMf[fa].actInv(d.oMf[fo])
        Gp = pin.getFrameJacobian(m, d, fo, pin.LOCAL) - aMo.inverse().action @ pin.getFrameJacobian(
            m, d, fa, pin.LOCAL
        )
        assert np.allclose(E[i], pin.log6(aMo).vector, atol=1e-12)
        assert np.allclose(G[i], Gp, atol=1e-12)
        assert np.allclose(JL[i], pin.Jlog6(aMo), atol=1e-12)
    assert np.abs(E[:, 3:]).max() > 0.2  # a large relative rotation was tested


def test_html_export_draws_the_contact_plane_and_the_grasp_displacement(tmp_path):
    """A compliant run with a contact: the page holds the plane and, per grasp, an arrow
    from the arm's grasp point to the object's, magnified so the largest is 8 cm."""
    import base64
    import re

    pytest.importorskip("meshcat")
    import umsgpack

    from mobicoop import visualization as viz
    from mobicoop.show import overlays

    r = run_scenario(controller="impedance", grasp="compliant", trajectory=_contact_task(), duration_s=0.2)
    html = viz.export_html(r, tmp_path / "c.html").read_text(encoding="utf-8")
    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([^"]*)"\)', html)
    cmds = [umsgpack.unpackb(base64.b64decode(b)) for b in blobs]
    objects = {c["path"] for c in cmds if c["type"] == "set_object"}
    assert "/meshcat/overlays/contact_plane" in objects
    clips = {a["path"]: a["clip"] for c in cmds if c["type"] == "set_animation" for a in c["animations"]}
    assert "/meshcat/overlays/gap1_shaft" in clips and "/meshcat/overlays/gap2_head" in clips
    ov = overlays._Overlays(r.system(), r)
    k = int(np.argmax(r.arrays["grasp_gap"][:, 0]))
    poses = ov.poses(k)
    lengths = [
        poses[f"gap{i}_shaft"].scale[1] + overlays._HEAD_LENGTH * poses[f"gap{i}_head"].scale[0]
        for i in (1, 2)
    ]
    assert max(lengths) == pytest.approx(0.08, rel=1e-3)  # origin distance vs the log6 translation
    rigid = run_scenario(controller="impedance", duration_s=0.05)
    assert viz._Overlays(rigid.system(), rigid).gap_scale is None  # nothing to draw on rigid loops


@pytest.mark.parametrize(
    "argv, word",
    [
        (["--grasp-stiffness", "1,2"], "6 comma-separated"),
        (["--grasp-friction", "0"], "friction"),
        (["--grasp", "soft"], "invalid choice"),
        (["--grasp", "compliant", "--grasp-damping", "-1"], "damping"),
    ],
)
def test_cli_bad_grasp_flags(argv, word, capsys, tmp_path, monkeypatch):
    """One line 'mobicoop: error: ...' naming the bad value, exit 2, nothing written."""
    from mobicoop.cli import main

    monkeypatch.chdir(tmp_path)
    try:
        rc = main(["simulate", "--duration", "0.01", "--json", "m.json", *argv])
    except SystemExit as exc:  # argparse's own refusals
        rc = exc.code
    assert rc == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err and err[-1].startswith("mobicoop") and word in err[-1]
    assert not (tmp_path / "m.json").exists()
