"""lwrcollision.Scenario: INI files, keyword options (dotted and nested), validation with the
command line's own messages, paper_tests()."""
import configparser
import os

import numpy as np
import pytest

import lwrcollision as lc
from conftest import cli_error, program


def test_from_ini_reads_the_file_and_overrides_win(examples):
    path = os.path.join(examples, "stiff_sphere.ini")
    ini = configparser.ConfigParser(inline_comment_prefixes=("#",))
    with open(path) as f:
        ini.read_string("[top]\n" + f.read())
    s = lc.Scenario.from_ini(path)
    assert s.name == ini["top"]["name"]
    assert s["strategy"] == ini["top"]["strategy"]
    assert s["obstacle.stiffness"] == float(ini["obstacle"]["stiffness"])
    assert s["obstacle.radius"] == float(ini["obstacle"]["radius"])
    o = lc.Scenario.from_ini(path, **{"obstacle.stiffness": 2e4}, name="other")
    assert o["obstacle.stiffness"] == 2e4 and o.name == "other"
    assert o["obstacle.radius"] == s["obstacle.radius"]  # the rest of the file stays


def test_dotted_and_nested_names_are_the_same_options():
    a = lc.Scenario(**{"obstacle.stiffness": 2e4, "monitor.r_low": [0.5] * 7, "control.saturation": False})
    b = lc.Scenario(obstacle={"stiffness": 2e4}, monitor={"r_low": np.full(7, 0.5)}, control={"saturation": False})
    oa, ob = a.options(), b.options()
    assert list(oa) == list(ob)
    for k in oa:
        assert np.array_equal(oa[k], ob[k]), k
    assert a["control.saturation"] == 0.0 and a["obstacle.stiffness"] == 2e4
    assert np.array_equal(a["monitor.r_low"], np.full(7, 0.5))
    assert lc.Scenario()["obstacle.stiffness"] != 2e4  # the keyword changed it


def test_exact_numbers_survive_the_option_text():
    v = 0.1 + 0.2  # 17 significant digits needed
    assert lc.Scenario(**{"obstacle.stiffness": v})["obstacle.stiffness"] == v


@pytest.mark.parametrize("options,args", [
    ({"obstacle.stiffness": -5}, ["--obstacle.stiffness", "-5"]),
    ({"obstacle.stiffness": float("nan")}, ["--obstacle.stiffness", "nan"]),
    ({"monitor.r_relax": 3, "monitor.r_abort": 2}, ["--monitor.r_relax", "3", "--monitor.r_abort", "2"]),
    ({"strategy": "bogus"}, ["--strategy", "bogus"]),
    ({"frobnicate": 1}, ["--frobnicate", "1"]),
    ({"monitor.r_low": [1, 2]}, ["--monitor.r_low", "1,2"]),
    ({"model.file": "/nonexistent.yaml"}, ["--model.file", "/nonexistent.yaml"]),
])
def test_bad_options_raise_value_error_with_the_command_lines_message(options, args):
    sim = program("LWR_SIM")
    expected = cli_error(sim, "--test", "2", *args, "-o", "/tmp/never-written.h5")
    with pytest.raises(ValueError) as e:
        lc.Scenario(**options)
    assert str(e.value) == expected


def test_bad_ini_file_names_file_and_line(tmp_path):
    sim = program("LWR_SIM")
    bad = tmp_path / "bad.ini"
    bad.write_text("name = x\n[obstacle]\nstiffness = -1\n")
    expected = cli_error(sim, "--scenario", bad, "-o", tmp_path / "o.h5")
    with pytest.raises(ValueError) as e:
        lc.Scenario.from_ini(str(bad))
    assert str(e.value) == expected and "bad.ini" in expected
    with pytest.raises(ValueError) as e:
        lc.Scenario.from_ini(str(tmp_path / "missing.ini"))
    assert str(e.value) == cli_error(sim, "--scenario", tmp_path / "missing.ini", "-o", tmp_path / "o.h5")
    assert not (tmp_path / "o.h5").exists()


def test_to_ini_reads_back_to_the_same_scenario(tmp_path):
    s = lc.Scenario(name="x", **{"obstacle.stiffness": 0.1 + 0.2, "monitor.r_low": [0.3, 1, 2, 3, 4, 5, 6.5]})
    p = tmp_path / "x.ini"
    p.write_text(s.to_ini())
    back = lc.Scenario.from_ini(str(p))
    for k, v in s.options().items():
        assert np.array_equal(back[k], v), k


def test_paper_tests_are_the_three_tests_of_docs_design_sec_7():
    t = lc.paper_tests()
    assert [s.name for s in t] == ["test1", "test2", "test3"]
    assert [s["strategy"] for s in t] == ["nullspace", "relax", "relax"]
    assert [s["monitor.r_relax"] for s in t] == [0, 3, 3]
    assert [s["monitor.r_abort"] for s in t] == [0, 0, 4]
    t = lc.paper_tests(**{"obstacle.stiffness": 3e4})
    assert all(s["obstacle.stiffness"] == 3e4 for s in t) and t[2].name == "test3"


def test_a_robot_s_defaults_lie_under_the_options(examples, tmp_path):
    # model/robots/panda/panda.ini, read here with configparser: the start and the [paper_tests] thresholds.
    ini = configparser.ConfigParser(inline_comment_prefixes=("#",))
    ini.read(os.path.join(examples, "..", "..", "model", "robots", "panda", "panda.ini"))
    q = [float(x) for x in ini["trajectory"]["q_initial"].split(",")]
    relax, abort = float(ini["paper_tests"]["r_relax"]), float(ini["paper_tests"]["r_abort"])
    t = lc.paper_tests(**{"model.robot": "panda", "obstacle.stiffness": 2e4})
    assert [s["monitor.r_relax"] for s in t] == [0, relax, relax]
    assert [s["monitor.r_abort"] for s in t] == [0, 0, abort]
    assert all(np.array_equal(s["trajectory.q_initial"], q) and s["obstacle.stiffness"] == 2e4 for s in t)
    s = lc.Scenario(model={"robot": "panda"})
    assert np.array_equal(s["trajectory.q_initial"], q) and s["monitor.r_relax"] == 0
    # A value equal to the table's default but not to the robot's survives to_ini / from_ini.
    lwr_q = lc.Scenario()["trajectory.q_initial"]
    s = lc.Scenario(**{"model.robot": "panda", "control.K_V0": [25, 20, 15, 10, 7.5, 6.5, 5]})
    p = tmp_path / "p.ini"
    p.write_text(s.to_ini())
    back = lc.Scenario.from_ini(str(p))
    for k, v in s.options().items():
        assert np.array_equal(back[k], v), k
    assert not np.array_equal(back["trajectory.q_initial"], lwr_q)


def test_paper_tests_refuse_what_lwr_sim_refuses():
    sim = program("LWR_SIM")
    with pytest.raises(ValueError) as e:
        lc.paper_tests(**{"monitor.r_relax": 2})
    assert str(e.value) == cli_error(sim, "--monitor.r_relax", "2", "-o", "/tmp/never-written.h5")
