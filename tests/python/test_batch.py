"""lwrcollision.run_batch: lwr-batch's file for the same grid (scripts/compare_h5.py's rule: provenance
and /timing aside), whatever the number of jobs; /summary and /parameters as NumPy structured arrays
equal to the file's tables; a list of scenarios gives each scenario's own run; a Python strategy runs
with one job; bad input is a ValueError with lwr-batch's message."""
import h5py
import numpy as np
import pytest

import lwrcollision as lc
from conftest import cli_error, program, run_program, same_files

# Short runs (0.5 s simulated each), no obstacle: the grid's files, not the physics, are under test.
SHORT = {"trajectory.duration": 0.3, "trajectory.rest_before": 0.1, "trajectory.rest_after": 0.1,
         "trajectory.length": 0.4, "obstacle.enabled": False}
GRID = dict(SHORT, strategy=["none", "nullspace"], **{"control.Kp": [150, 170],
                                                      "obstacle.center": [[0.4, -0.05, 0.56], [0.4, 0.0, 0.56]]})


def decoded(column):
    return [c.decode() if isinstance(c, bytes) else c for c in column]


def assert_table_is_the_files(table, dataset):
    """Every field of the file's compound table is the array's column of the same name, bit for bit."""
    assert list(table.dtype.names) == list(dataset.dtype.names)
    for name in dataset.dtype.names:
        col = dataset[name]
        if col.dtype.kind in "SO":
            assert decoded(col) == list(table[name]), name
        else:
            assert table[name].shape == col.shape, name
            assert np.array_equal(table[name], col, equal_nan=True), name


@pytest.fixture(scope="module")
def grid_file(tmp_path_factory):
    """A grid file of 8 cases and lwr-batch's file for it."""
    d = tmp_path_factory.mktemp("grid")
    path = d / "grid.ini"
    path.write_text(lc.grid_text(GRID))
    r = run_program(program("LWR_BATCH"), "--grid", path, "--save", "summary", "-j", "2", "-o", d / "cli.h5")
    assert r.returncode == 0, r.stderr
    return d, path


def test_grid_text_is_a_grid_file_of_the_dicts_lines():
    text = lc.grid_text(GRID)
    assert text.splitlines()[:5] == ["trajectory.duration = 0.3", "trajectory.rest_before = 0.1",
                                     "trajectory.rest_after = 0.1", "trajectory.length = 0.4",
                                     "obstacle.enabled = false"]
    assert "strategy = none, nullspace" in text and "control.Kp = 150, 170" in text
    assert "obstacle.center = 0.4,-0.05,0.56; 0.4,0.0,0.56" in text
    # A flat list of numbers for a vector option is one vector; nested dicts give dotted names.
    assert lc.grid_text({"obstacle": {"center": [0.4, 0, 0.5]}}) == "obstacle.center = 0.4,0,0.5\n"
    assert lc.grid_text({"sample": {"n": 3, "obstacle.stiffness": (1e3, 1e4)}}) == \
        "[sample]\nn = 3\nobstacle.stiffness = uniform(1000.0, 10000.0)\n"


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_grid_file_gives_lwr_batchs_file_at_any_jobs(grid_file, jobs):
    d, path = grid_file
    out = d / ("py%d.h5" % jobs)
    b = lc.run_batch(str(path), jobs=jobs, output=out)
    assert same_files(d / "cli.h5", out) == []
    assert b.path == str(out) and len(b) == 8 and b.ok and b.report["jobs"] == jobs and b.runs == []
    with h5py.File(out, "r") as f:
        assert_table_is_the_files(b.summary, f["summary"][()])
        assert_table_is_the_files(b.parameters, f["parameters"][()])
        assert b.attributes["grid_file"] == f.attrs["grid_file"] == path.read_text()
    # The case order of docs/batch.md: the first varied option slowest.
    assert list(b.parameters["strategy"]) == ["none"] * 4 + ["nullspace"] * 4
    assert list(b.summary["control.Kp"]) == [150, 150, 170, 170] * 2
    assert [tuple(c) for c in b.parameters["obstacle.center"][:2]] == [(0.4, -0.05, 0.56), (0.4, 0.0, 0.56)]


def test_a_dict_is_its_grid_text_and_jobs_do_not_change_the_summary(grid_file, tmp_path):
    d, _ = grid_file
    one = lc.run_batch(GRID, jobs=1, output=tmp_path / "dict.h5")
    assert same_files(d / "cli.h5", tmp_path / "dict.h5") == []
    two = lc.run_batch(GRID, jobs=2)  # a temporary file, gone afterwards
    assert two.path is None and two.report["jobs"] == 2
    assert one.summary.dtype == two.summary.dtype
    for name in one.summary.dtype.names:
        a, b = one.summary[name], two.summary[name]
        assert (list(a) == list(b)) if a.dtype.kind == "O" else np.array_equal(a, b, equal_nan=True), name


def test_a_list_of_scenarios_runs_each_scenario():
    scenarios = [lc.Scenario(name="soft", **SHORT, strategy="nullspace", **{"control.Kp": 150}),
                 lc.Scenario(name="stiff", **SHORT, strategy="nullspace", **{"control.Kp": 190})]
    b = lc.run_batch(scenarios, jobs=2, save="series")
    assert b.names == ["soft", "stiff"] and list(b.summary.dtype.names[:2]) == ["name", "control.Kp"]
    assert list(b.summary["control.Kp"]) == [150, 190] and list(b.parameters["name"]) == ["soft", "stiff"]
    for s, row, stored in zip(scenarios, b.summary, b.runs):
        alone = lc.run(s)
        for k, v in alone.metrics.items():
            assert np.array_equal(row[k], v, equal_nan=True), (s.name, k)
        assert np.array_equal(stored.q, alone.q) and np.array_equal(stored.tau, alone.tau)
    # Names given twice: the grid's case names.
    same = lc.run_batch([scenarios[0], scenarios[0].replace(**{"control.Kp": 170})])
    assert same.names == ["case-0000", "case-0001"] and list(same.summary["control.Kp"]) == [150, 170]


class CppNullspace:
    """The built-in nullspace torque through the Python strategy interface."""

    def __init__(self):
        self.calls = 0

    def torque(self, tick):
        self.calls += 1
        return tick.strategy_torque("nullspace")


class Raises:
    def torque(self, tick):
        if tick.t > 0.05:
            raise ArithmeticError("my strategy's bug")
        return tick.strategy_torque("none")


def test_a_python_strategy_runs_with_one_job():
    grid = dict(SHORT, strategy="nullspace", **{"control.Kp": [150, 170]})
    cpp = lc.run_batch(grid, jobs=2)
    s = CppNullspace()
    py = lc.run_batch(grid, strategy=s)
    assert py.report["jobs"] == 1 and s.calls == 2 * 501  # both cases, every tick (0.5 s at 1 kHz)
    for name in cpp.summary.dtype.names:
        a, b = cpp.summary[name], py.summary[name]
        assert (list(a) == list(b)) if a.dtype.kind == "O" else np.array_equal(a, b, equal_nan=True), name
    with pytest.raises(ValueError, match="jobs: 2 with a Python strategy; allowed: 1"):
        lc.run_batch(grid, strategy=CppNullspace(), jobs=2)
    with pytest.raises(ArithmeticError, match="my strategy's bug"):
        lc.run_batch(grid, strategy=Raises())
    with pytest.raises(TypeError):
        lc.run_batch(grid, strategy=object())


def test_bad_input_is_lwr_batchs_message(tmp_path):
    cases = {
        "unknown.ini": "strategy = none, relax\nobstacle.stifness = 1e4\n",
        "range.ini": "[obstacle]\nstiffness = 1e4, -5\n",
        "syntax.ini": "[obstacle]\nradius = 0.03:0.01\n",
        "start.ini": "strategy = none, relax\n[trajectory]\nq_initial = 3,0,0,0,0,0,0\n",
    }
    for name, text in cases.items():
        path = tmp_path / name
        path.write_text(text)
        expected = cli_error(program("LWR_BATCH"), "--grid", path, "-o", tmp_path / "out.h5")
        with pytest.raises(ValueError) as e:
            lc.run_batch(str(path), output=tmp_path / "out.h5")
        assert str(e.value) == expected, name
        assert not (tmp_path / "out.h5").exists() and not (tmp_path / "out.h5.parts").exists()
    # A listed scenario failing its start checks: named by its name, with lwr-sim's message for it.
    bad = lc.Scenario(name="bad", **{"trajectory.q_initial": [3, 0, 0, 0, 0, 0, 0]})
    with pytest.raises(ValueError) as e:
        lc.run([bad])
    alone = str(e.value)
    with pytest.raises(ValueError) as e:
        lc.run_batch([lc.Scenario(name="fine", **SHORT), bad])
    assert str(e.value).startswith("run_batch scenarios: bad (") and str(e.value).endswith(": " + alone)
    with pytest.raises(ValueError, match="unknown option 'obstacle.stifness'"):
        lc.run_batch({"obstacle.stifness": [1e4, 2e4]})
    with pytest.raises(ValueError, match="'name' is set by lwr-batch"):
        lc.run_batch({"name": "x"})
    with pytest.raises(ValueError, match="save: 'everything' is not allowed; allowed: summary, series, auto"):
        lc.run_batch(SHORT, save="everything")
    with pytest.raises(ValueError, match="jobs: 0 is out of range"):
        lc.run_batch(SHORT, jobs=0)
    with pytest.raises(ValueError, match="--grid"):
        lc.run_batch(str(tmp_path / "missing.ini"))
    with pytest.raises(TypeError):
        lc.run_batch(42)
