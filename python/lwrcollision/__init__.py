"""lwrcollision: lwr-collision from Python (docs/python.md).

De Luca & Ferrajoli, "Exploiting Robot Redundancy in Collision Detection and Reaction" (IROS 2008),
on a simulated KUKA LWR4: scenarios (the options of docs/options.md), runs with the C++ strategies or
one written in Python, results as NumPy arrays, the HDF5 files of lwr-sim, and the controller's model.

    import lwrcollision as lc
    s = lc.Scenario.from_ini("experiments/examples/stiff_sphere.ini", **{"obstacle.stiffness": 2e4})
    r = lc.run(s)                      # a Result: r.q, r.tau, r.contact_force, r.metrics, r.warnings
    lc.save(r, "out.h5")               # the file lwr-sim writes
    f = lc.read("out.h5")              # f["stiff_sphere"].q, f.summary

    class Mine:
        def torque(self, tick):        # every controller tick; tick.q, tick.r, tick.M, tick.J_A, ...
            return tick.task_torque(tick.null_space_torque())
    r = lc.run(s, strategy=Mine())

    b = lc.run_batch({"strategy": ["none", "relax"], "obstacle.stiffness": [1e4, 3e4]}, jobs=2)
    b.summary["peak_contact_force_N"], b.parameters["strategy"]   # lwr-batch's /summary, /parameters

SI units; arrays index joints 0..6 for the joints 1..7 of every file and message.
"""
from ._lwrcollision import Model, Result, Scenario, Tick, paper_tests, run, save
from ._lwrcollision import _cores, _grid_text, _read, _read_tables, _run_batch

import os
import sys
import tempfile

__all__ = ["BatchResult", "Model", "Result", "ResultFile", "Scenario", "Tick", "grid_text", "paper_tests", "read",
           "run", "run_batch", "save"]


class ResultFile:
    """The runs of a file lwr-sim or lwr-batch wrote, as Result objects, with its /summary.

    f["test1"] or f[0]: a run; iterating gives the runs in file order; f.names their names;
    f.summary: /summary as a NumPy structured array (name, summary parameters, status, metrics);
    f.attributes: the root string attributes (software_version, git_commit, command_line, ...).
    The runs of a batch written without time series have their attributes only (empty arrays).
    """

    def __init__(self, path, runs, summary, attributes):
        self.path = path
        self.runs = list(runs)
        self.summary = summary
        self.attributes = attributes
        self._by_name = {r.name: r for r in self.runs}

    @property
    def names(self):
        return [r.name for r in self.runs]

    def __getitem__(self, key):
        if isinstance(key, int):
            return self.runs[key]
        try:
            return self._by_name[key]
        except KeyError:
            raise KeyError("%r: no run %r; runs: %s" % (self.path, key, ", ".join(self.names))) from None

    def __iter__(self):
        return iter(self.runs)

    def __len__(self):
        return len(self.runs)

    def __repr__(self):
        return "<lwrcollision.ResultFile %r: %d runs>" % (self.path, len(self.runs))


def read(path):
    """Reads a file lwr-sim, lwr-batch or save() wrote (docs/schema.md) into a ResultFile.

    Each run is a Result as run() returns it (fields, metrics, text metrics, events, parameters,
    status); save(read(p).runs, q) writes the same runs again. Raises ValueError for a missing file,
    RuntimeError for one that is not such a file.
    """
    d = _read(str(path))
    return ResultFile(str(path), d["runs"], d["summary"], d["attributes"])


class BatchResult:
    """What run_batch() returns: the batch file's tables and the batch's counts.

    summary: /summary as a NumPy structured array (name, the summary parameters, status, every
    metric, links_hit, warnings; column names as in the file); parameters: /parameters likewise (name,
    then every run attribute: float64, float64 arrays for vector options, str for strings);
    path: the file (None when run_batch wrote to a temporary one); attributes: its root string
    attributes; runs: with save="series", every case as a Result with its time series (else []);
    report: cases, ran, reused, failed, warned, warnings, jobs, wall_s, parts_kept.
    """

    def __init__(self, path, tables, runs, report):
        self.path = path
        self.summary = tables["summary"]
        self.parameters = tables["parameters"]
        self.attributes = tables["attributes"]
        self.runs = list(runs)
        self.report = report

    @property
    def names(self):
        return list(self.summary["name"])

    @property
    def ok(self):
        """Whether every case's status is ok."""
        return all(s == "ok" for s in self.summary["status"])

    def __len__(self):
        return len(self.summary)

    def __repr__(self):
        return "<lwrcollision.BatchResult %d cases, %d failed%s>" % (
            len(self), self.report["failed"], ", %r" % self.path if self.path else "")


def grid_text(grid):
    """The grid file text (docs/batch.md) that run_batch(grid) runs for a dict of options.

    One `name = values` line per entry, full option names, in the dict's order (the case order: the
    first varied option slowest); nested dicts give dotted names ({"obstacle": {"stiffness": ...}});
    lists are the listed values (for a vector option, a list of vectors, or one vector as a flat list
    of numbers); strings are grid syntax as they are ("1e4, 2e4", "0.03:0.01:0.05", "linspace(0, 1, 5)");
    the keys "grid" and "sample" take dicts of the [grid] and [sample] settings ((low, high) for
    uniform(low, high)). lwr-batch --grid on a file of this text writes the same file as run_batch.
    """
    return _grid_text(dict(grid))


def run_batch(grid, jobs=None, output=None, save="summary", strategy=None, resume=False, keep_parts=False,
              command_line=None):
    """Runs a grid of scenarios on lwr-batch's runner (docs/batch.md) and returns a BatchResult.

    grid: an INI grid file's path (as lwr-batch --grid FILE), a dict of option name -> value(s)
    (see grid_text(); {"strategy": ["none", "relax"], "obstacle": {"stiffness": "1e4, 3e4"}}), or a
    list of Scenario objects (cases in list order, named by their names when these are distinct,
    else case-0000, ...).
    jobs: worker threads (default: every core); the simulations run with the GIL released and the
    result does not depend on jobs. strategy: an object with torque(tick) as for run(), used in every
    case instead of its strategy; it needs the GIL at every tick, so it runs one case at a time: jobs
    must be 1 or None (else ValueError). An exception it raises fails its case and the later ones
    and is raised again here once the batch has ended.
    output: the HDF5 file to write, the file lwr-batch writes for the same grid (with its journal
    OUT.parts/ while it runs; resume=True, keep_parts=True as lwr-batch --resume, --keep-parts);
    None: a temporary file, removed after reading. save: "summary" (/parameters and /summary only),
    "series" (also every case's time series, and BatchResult.runs) or "auto" (lwr-batch's default:
    series up to 100 cases). command_line: the root attribute (default: python3 and sys.argv).
    Bad input (an unknown option, a value out of range, a bad grid line, a case failing its start
    checks) raises ValueError with lwr-batch's message; a case that fails is a row with its status.
    """
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise ValueError("jobs: %r is out of range; allowed: an integer >= 1, or None (every core)" % (jobs,))
    if command_line is None:
        command_line = "python3 " + " ".join(sys.argv)
    if output is None:
        with tempfile.TemporaryDirectory(prefix="lwr_batch_") as d:
            return _batch(grid, os.path.join(d, "batch.h5"), jobs, save, strategy, resume, keep_parts,
                          command_line, None)
    output = os.fspath(output)
    if output == "" or os.path.isdir(output):
        raise ValueError("output: %r is not a file name; allowed: a file path (FILE.h5)" % output)
    if isinstance(grid, (str, os.PathLike)) and os.path.exists(output) and os.path.exists(grid) \
            and os.path.samefile(output, grid):
        raise ValueError("output: %r is the grid file; allowed: another file (an input is never overwritten)" % output)
    return _batch(grid, output, jobs, save, strategy, resume, keep_parts, command_line, output)


def _batch(grid, path, jobs, save, strategy, resume, keep_parts, command_line, shown_path):
    report = _run_batch(grid, path, 0 if jobs is None else jobs, save, strategy, resume, keep_parts, command_line)
    runs = read(path).runs if save == "series" or (save == "auto" and report["cases"] <= 100) else []
    return BatchResult(shown_path, _read_tables(path), runs, report)
