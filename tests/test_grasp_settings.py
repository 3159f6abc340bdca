"""Grasp settings in the system description: strict reading, the combination rule with a
run's settings, and the round trip through results, .npz logs and the CLI."""

import json
import math

import numpy as np
import pytest

from mobicoop.exceptions import ConfigurationError, MobicoopError
from mobicoop.model.catalog import cached_system, system_from_description, system_from_file
from mobicoop.model.grasp_model import GraspSpec
from mobicoop.model.grasp_settings import combine_grasp, grasp_from_section
from mobicoop.record.results import SimulationResult, system_description
from mobicoop.scenario import run_scenario

K = [1e7, 1e7, 2e7, 3e4, 3e4, 5e3]
SECTION = {"model": "compliant", "stiffness": K, "damping": 150.0}


@pytest.mark.parametrize(
    "section, words",
    [
        ({"model": "compliant", "stiffness": [-1e6] * 6}, ["stiffness", "-1000000"]),
        ({"model": "compliant", "stiffness": [1e6] * 5}, ["stiffness", "6 numbers"]),
        ({"model": "compliant", "stiffness": [1e6] * 7}, ["stiffness", "6 numbers"]),
        ({"model": "compliant", "damping": [math.nan] * 6}, ["damping", "nan"]),
        ({"model": "compliant", "stiffness": math.inf}, ["stiffness", "inf"]),
        ({"model": "compliant", "stiffness": "1e6"}, ["stiffness", "numbers", "1e6"]),
        ({"model": "compliant", "stiffness": [True] * 6}, ["stiffness", "numbers"]),
        ({"model": "compliant", "stiffnes": K}, ["unknown keys", "stiffnes", "valid keys", "stiffness"]),
        ({"model": "complaint"}, ["complaint", "rigid", "compliant"]),
        ({"model": "compliant", "stiffness": [0, 1, 1, 1, 1, 1]}, ["> 0 on every axis"]),
        ({"model": "rigid", "friction": -0.1}, ["friction", "-0.1"]),
        ([1, 2], ["grasp section must be an object", "list"]),
    ],
)
def test_hostile_grasp_sections_are_refused_by_name(section, words):
    with pytest.raises(ConfigurationError) as err:
        system_from_description({"arm": "puma560", "n_arms": 2, "grasp": section})
    msg = str(err.value)
    assert issubclass(err.type, MobicoopError)
    for w in words:
        assert w in msg, (w, msg)


def test_unknown_key_of_the_description_is_refused():
    with pytest.raises(ConfigurationError, match="unknown keys \\['grasps'\\].*valid keys"):
        system_from_description({"arm": "puma560", "grasps": SECTION})


def test_description_round_trips_its_grasp():
    s = system_from_description({"arm": "puma560", "n_arms": 2, "grasp": SECTION})
    assert s.spec.grasp == GraspSpec("compliant", tuple(K), 150.0)
    assert s.model is cached_system("puma560", 2).model  # the grasps are not in the URDF
    assert s.load_arguments == {"arm": "puma560", "n_arms": 2}
    desc = system_description(s)
    assert desc["grasp"]["stiffness"] == K and desc["grasp"]["damping"] == [150.0] * 6
    again = system_from_description(json.loads(json.dumps(desc)))
    assert again.spec.grasp == s.spec.grasp
    assert "grasp" not in system_description(cached_system("puma560", 2))  # none described: none stored
    assert grasp_from_section(None) is None and grasp_from_section({}) == GraspSpec()


def test_combination_rule():
    described = GraspSpec("compliant", tuple(K))
    # the configuration at its defaults: the description's grasp
    assert combine_grasp(GraspSpec(), described) == described
    # set on one side each: both taken
    got = combine_grasp(GraspSpec(damping=200.0), described)
    assert got.model == "compliant" and got.stiffness == tuple(K) and got.damping == (200.0,) * 6
    # the same value on both sides is no conflict
    assert combine_grasp(GraspSpec("compliant", tuple(K)), described) == described
    # no description: the configuration alone
    assert combine_grasp(GraspSpec(damping=3.0), None) == GraspSpec(damping=3.0)
    with pytest.raises(ConfigurationError) as err:
        combine_grasp(GraspSpec(stiffness=5e6), described)
    msg = str(err.value)
    assert "grasp_stiffness=(5000000.0," in msg and "10000000.0" in msg
    with pytest.raises(ConfigurationError, match="grasp_friction=0.5.*friction=0.9"):
        combine_grasp(GraspSpec(friction=0.5), GraspSpec(friction=0.9))


def test_a_run_on_a_described_system_uses_and_records_its_grasp(tmp_path):
    s = system_from_description({"arm": "puma560", "n_arms": 2, "grasp": SECTION})
    r = run_scenario(system=s, duration_s=0.02, settle_s=0.0)
    assert r.metadata["grasp"]["model"] == "compliant" and r.metadata["grasp"]["stiffness"] == K
    assert r.metadata["system"]["grasp"] == s.spec.grasp.as_dict()
    # a compliant plant: the grasps open (a rigid run keeps its gap at the loop tolerance)
    gap = r.metrics()["grasp_gap_max"]
    assert gap > 1e-7
    # the .npz log keeps the description, grasp included
    path = r.save(tmp_path / "run.npz")
    back = SimulationResult.load(path)
    assert back.system().spec.grasp == s.spec.grasp
    # the configuration reruns it on the standard system, the same grasp and the same run
    cfg = r.metadata["config"]
    assert cfg["not_rerunnable"] is None
    again = run_scenario(**cfg)
    assert again.metadata["grasp"] == r.metadata["grasp"]
    np.testing.assert_allclose(again.arrays["q"], r.arrays["q"], rtol=0, atol=1e-12)
    # a conflicting configuration is refused before anything runs
    with pytest.raises(ConfigurationError, match="grasp_damping"):
        run_scenario(system=s, duration_s=0.02, grasp_damping=10.0)


def test_cli_system_file(tmp_path, capsys):
    from mobicoop.cli import main

    f = tmp_path / "sys.json"
    f.write_text(
        json.dumps({"arm": "puma560", "n_arms": 2, "grasp": {"model": "compliant", "stiffness": 1e7}})
    )
    assert system_from_file(f).spec.grasp.stiffness == (1e7,) * 6
    out = tmp_path / "m.json"
    rc = main(["simulate", "--system", str(f), "--duration", "0.01", "--settle", "0", "--json", str(out)])
    assert rc == 0 and json.loads(out.read_text())["verdict"]
    capsys.readouterr()
    bad = tmp_path / "bad.json"
    for text, words in [
        (
            json.dumps({"arm": "puma560", "grasp": {"model": "compliant", "stiffness": [-1.0] * 6}}),
            "stiffness",
        ),
        ("{not json", "not valid JSON"),
    ]:
        bad.write_text(text)
        out2 = tmp_path / "m2.json"
        rc = main(["simulate", "--system", str(bad), "--duration", "0.01", "--json", str(out2)])
        err = capsys.readouterr().err
        assert rc == 2 and err.startswith("mobicoop: error:") and words in err and "Traceback" not in err
        assert err.count("\n") == 1 and not out2.exists()
    rc = main(["simulate", "--system", str(f), "--grasp-stiffness", "2e7", "--duration", "0.01"])
    err = capsys.readouterr().err
    assert rc == 2 and "grasp_stiffness" in err and "10000000.0" in err
    rc = main(["simulate", "--system", str(f), "--arms", "3", "--duration", "0.01"])
    assert rc == 2 and "--arms 3" in capsys.readouterr().err


def test_check_takes_the_system_file_as_simulate_does(tmp_path, capsys):
    """``check --system FILE``: the file's arm and L, the same prediction as the flags
    naming them; a bad file and a conflicting ``--arms`` answered as ``simulate`` answers."""
    from mobicoop.cli import main

    f = tmp_path / "sys.json"
    f.write_text(json.dumps({"arm": "panda", "n_arms": 2, "grasp": {"model": "compliant"}}))
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert main(["check", "--system", str(f), "--duration", "0.2", "--json", str(a)]) == 0
    assert main(["check", "--arm", "panda", "--duration", "0.2", "--json", str(b)]) == 0
    capsys.readouterr()
    assert json.loads(a.read_text()) == json.loads(b.read_text())
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"arm": "panda", "grasp": {"model": "springy"}}))
    for cmd in ("check", "simulate"):
        rc = main([cmd, "--system", str(bad), "--duration", "0.01"])
        err = capsys.readouterr().err
        assert rc == 2 and err.startswith("mobicoop: error:") and "springy" in err and err.count("\n") == 1
    rc = main(["check", "--system", str(f), "--arms", "3", "--duration", "0.01"])
    assert rc == 2 and "--arms 3" in capsys.readouterr().err


def test_sweep_takes_the_system_file_as_simulate_does(tmp_path, capsys):
    """``sweep --system FILE``: each case runs on the described system (here compliant
    grasps), its row the metrics ``simulate --system FILE`` gives for the same case; the
    description is part of the grid (the folder of a sweep on another file is refused); a
    bad file is refused before anything is written."""
    import csv

    from mobicoop.cli import main

    f = tmp_path / "sys.json"
    f.write_text(
        json.dumps({"arm": "puma560", "n_arms": 2, "grasp": {"model": "compliant", "stiffness": 1e7}})
    )
    common = ["--duration", "0.05", "--settle", "0"]
    out = tmp_path / "sw"
    assert main(["sweep", "--system", str(f), "--rates", "1000", "--out", str(out), *common]) == 0
    m = tmp_path / "m.json"
    assert main(["simulate", "--system", str(f), "--rate", "1000", "--json", str(m), *common]) == 0
    capsys.readouterr()
    (row,) = list(csv.DictReader((out / "results.csv").open()))
    sim = json.loads(m.read_text())
    for k in ("internal_force_error_max_N", "object_position_error_max_m", "grasp_gap_max"):
        assert float(row[k]) == pytest.approx(sim[k], rel=1e-9, abs=1e-15), k
    # the same folder with another description is another sweep: refused, results kept
    f2 = tmp_path / "sys2.json"
    f2.write_text(
        json.dumps({"arm": "puma560", "n_arms": 2, "grasp": {"model": "compliant", "stiffness": 4e7}})
    )
    rc = main(["sweep", "--system", str(f2), "--rates", "1000", "--out", str(out), *common])
    err = capsys.readouterr().err
    assert rc == 2 and "holds results of a different sweep" in err and err.count("\n") == 1
    assert list(csv.DictReader((out / "results.csv").open())) == [row]
    rigid = tmp_path / "rigid"
    assert main(["sweep", "--rates", "1000", "--out", str(rigid), *common]) == 0
    capsys.readouterr()
    (row_rigid,) = list(csv.DictReader((rigid / "results.csv").open()))
    # the compliant grasps open by micrometres where the rigid loops stay closed to rounding
    assert float(row["grasp_gap_max"]) > 1e3 * float(row_rigid["grasp_gap_max"])
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"arm": "puma560", "grasp": {"model": "springy"}}))
    rc = main(["sweep", "--system", str(bad), "--rates", "1000", "--out", str(tmp_path / "no"), *common])
    err = capsys.readouterr().err
    assert rc == 2 and "springy" in err and err.count("\n") == 1 and not (tmp_path / "no").exists()


def test_a_grid_on_a_described_system_names_it_and_refuses_other_arms():
    from mobicoop.studies.sweep import _grid_entry, input_digest, make_grid

    desc = {"arm": "puma560", "n_arms": 2, "grasp": {"model": "compliant", "stiffness": 1e7}}
    (case,) = make_grid(["dynamic"], [1000.0], [0.0], [0], [1.0], 0.05, system=desc)
    cfg = case.config()
    assert (cfg.arm, cfg.n_arms) == ("puma560", 2) and case.plant().spec.grasp.stiffness == (1e7,) * 6
    with pytest.raises(ConfigurationError, match="options name arm 'panda' and n_arms 3"):
        make_grid(
            ["dynamic"], [1000.0], [0.0], [0], [1.0], 0.05, options={"arm": "panda", "n_arms": 3}, system=desc
        )
    # a case on the standard system records no system: older sweep folders stay valid
    (plain,) = make_grid(["dynamic"], [1000.0], [0.0], [0], [1.0], 0.05)
    assert "system" not in _grid_entry(plain) and _grid_entry(case)["system"] == desc
    assert input_digest(plain) != input_digest(case)
