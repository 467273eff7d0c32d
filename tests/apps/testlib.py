"""Shared helpers of the Python app tests (tests/apps/test_*.py), which run the
programs end to end and read what they write with h5py, not the project's reader.

- check(cond, what) records a failure; finish(message) prints every failure
  and exits 1, or prints the message and exits 0;
- run(exe, *args) runs a program with its output captured and a timeout (a
  run that times out is a failure, returned with returncode None);
- SHORT: the scenario options of short runs (0.4 s of simulated time), the
  [trajectory] section every grid of these tests starts with;
- temp_dir() and write(): a scratch directory and text files in it;
- differences(a, b): equality of two lwr-batch files outside /timing and
  the root attributes that describe the invocation.

A test puts this folder on sys.path (running tests/apps/test_x.py does) and
sets sys.dont_write_bytecode first, so that no __pycache__ lands in the source tree.
"""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

# Short runs keep every test well under a minute.
SHORT = """[trajectory]
duration = 0.3
rest_before = 0.05
rest_after = 0.05
length = 0.4
"""
TIMEOUT_S = 300  # one program run; CTest's own timeout covers the whole test

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
    return bool(cond)


def finish(message):
    """Ends the test: exit 1 listing every failure (each once), else print message and exit 0."""
    if failures:
        print("\n".join("FAIL: " + f for f in dict.fromkeys(failures)))
        sys.exit(1)
    print(message)
    sys.exit(0)


def run(exe, *args, cwd=None, timeout=TIMEOUT_S):
    """exe with args, stdout and stderr captured as text (a relative exe path is taken from here, not cwd)."""
    cmd = [os.path.abspath(exe) if os.sep in exe else exe, *map(str, args)]
    try:
        return subprocess.run(cmd, capture_output=True, text=True, errors="replace", cwd=cwd, timeout=timeout)
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
        err = e.stderr.decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or "")
        failures.append(f"{' '.join(cmd)}: timed out after {timeout} s")
        return subprocess.CompletedProcess(cmd, None, out, err + f"\n(timed out after {timeout} s)")


def temp_dir(prefix="lwr-test-"):
    """A scratch directory removed at the end of the with block."""
    return tempfile.TemporaryDirectory(prefix=prefix)


def write(path, text):
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)
    return path


def sim_refused(sim, out_dir, args, option, label):
    """lwr-sim ARGS -o OUT_DIR/bad.h5 is bad input: exit 2, a message naming
    `option`, and no output file."""
    out = os.path.join(out_dir, "bad.h5")
    r = run(sim, *args, "-o", out)
    check(r.returncode == 2, f"{label}: exit 2 (got {r.returncode}: {r.stderr.strip()[-200:]})")
    check(option in r.stderr, f"{label}: the message names {option} ({r.stderr.strip()[-200:]})")
    check(not os.path.exists(out), f"{label}: no output file")


def ini_refused(sim, out_dir, text, option, label):
    """The scenario file `text` is bad input to lwr-sim --scenario (sim_refused)."""
    sim_refused(sim, out_dir, ["--scenario", write(os.path.join(out_dir, "bad.ini"), text)], option, label)


def figure_written(out, name, formats=("png", "pdf"), min_bytes=3000):
    """OUT/NAME.<format> exists for every format and is not a blank stub."""
    paths = [os.path.join(out, f"{name}.{ext}") for ext in formats]
    return all(os.path.isfile(p) and os.path.getsize(p) > min_bytes for p in paths)


# ----------------------------------------------------------- file equality
# /timing (wall times, hosts, workers) and the root attributes that describe the
# invocation (created_utc, command_line) are never compared (docs/schema.md).
IGNORED_ROOT = {"created_utc", "command_line"}


def attrs_equal(a, b):
    if set(a.keys()) != set(b.keys()):
        return False
    for k in a.keys():
        x, y = a[k], b[k]
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            x, y = np.asarray(x), np.asarray(y)
            if x.dtype.kind == "O" or y.dtype.kind == "O":  # string arrays: NaN does not apply
                if x.shape != y.shape or list(x.flat) != list(y.flat):
                    return False
            elif not np.array_equal(x, y, equal_nan=True):
                return False
        elif isinstance(x, float) and np.isnan(x):
            if not (isinstance(y, float) and np.isnan(y)):
                return False
        elif x != y:
            return False
    return True


def run_attrs(f, name):
    """A run's parameters, status and metrics as a dict in either layout: the
    project's own h5py reader (analysis/readers/read_results.py)."""
    readers = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "analysis", "readers")
    if readers not in sys.path:
        sys.path.insert(0, readers)
    import read_results  # noqa: E402 (the path is set just above)
    return read_results.run_attributes(f, name)


def differences(path_a, path_b, skip_root=IGNORED_ROOT):
    """Every dataset and attribute outside /timing, bit for bit (NaN == NaN); [] when equal."""
    out = []
    with h5py.File(path_a, "r") as a, h5py.File(path_b, "r") as b:
        ra = {k: v for k, v in a.attrs.items() if k not in skip_root}
        rb = {k: v for k, v in b.attrs.items() if k not in skip_root}
        if not attrs_equal(ra, rb):
            out.append(f"root attributes {sorted(set(ra) ^ set(rb)) or 'values'}")
        if list(a["runs"].keys()) != list(b["runs"].keys()):
            out.append(f"run lists {list(a['runs'].keys())} != {list(b['runs'].keys())}")
            return out
        for table in ("summary", "parameters"):  # /parameters: lwr-batch (docs/schema.md)
            if (table in a) != (table in b):
                out.append(f"/{table} in one file only")
            elif table in a and (a[table].dtype != b[table].dtype or a[table][:].tobytes() != b[table][:].tobytes()):
                out.append(f"/{table}")
        for name in a["runs"]:
            out += run_differences(name, a["runs"][name], b["runs"][name])
    return out


def run_differences(name, ga, gb):
    out = []
    if not attrs_equal(dict(ga.attrs), dict(gb.attrs)):
        out.append(f"{name} attributes")
    if sorted(ga.keys()) != sorted(gb.keys()):
        return out + [f"{name} datasets"]
    for ds in ga:
        if ga[ds][()].tobytes() != gb[ds][()].tobytes() or ga[ds].dtype != gb[ds].dtype:
            out.append(f"{name}/{ds}")
        elif not attrs_equal(dict(ga[ds].attrs), dict(gb[ds].attrs)):  # unit, description, names
            out.append(f"{name}/{ds} attributes")
    return out
