#!/usr/bin/python3
"""scripts/compare_h5.py on small synthetic files: what passes, what fails, what is listed as new.

Usage: test_compare_h5.py PATH/TO/compare_h5.py
"""
import contextlib
import importlib.util
import io
import os
import sys
import tempfile

import h5py
import numpy as np

# The script runs in this process (main(argv) -> exit code): one interpreter start, not twenty.
_spec = importlib.util.spec_from_file_location("compare_h5", sys.argv[1])
compare_h5 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(compare_h5)
failures = []


def write(path, change=None):
    """A file shaped like a result file; change(f) edits it before it is closed."""
    with h5py.File(path, "w") as f:
        f.attrs["schema_version"] = "1"
        for k in ("software_version", "git_commit", "created_utc", "command_line"):
            f.attrs[k] = "provenance of " + os.path.basename(path)
        run = f.create_group("runs/test1")
        run.attrs["status"] = "ok"
        run.attrs["peak_contact_force_N"] = 12.5
        run.attrs["detection_time_s"] = np.nan
        run.attrs["max_abs_torque_Nm"] = 0.0
        q = run.create_dataset("q", data=np.arange(21, dtype=np.float64).reshape(3, 7))
        q.attrs["unit"] = "rad"
        run.create_dataset("mode", data=np.array([0, 1, 2], dtype=np.int32))
        r = np.array([0.5, np.nan, -1.0])
        run.create_dataset("r_CD", data=r)
        summary = np.zeros(2, dtype=[("name", "S64"), ("status", "S64"), ("peak", "<f8")])
        summary["name"] = [b"test1", b"test2"]
        summary["status"] = b"ok"
        summary["peak"] = [1.0, np.nan]
        f.create_dataset("summary", data=summary)
        timing = f.create_group("timing")
        timing.attrs["wall_time_s"] = float(len(path))
        timing.create_dataset("t", data=np.array([len(path)]))
        if change:
            change(f)


def run(old, new, *extra):
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        rc = compare_h5.main([old, new, "--label", "x", *extra])
    return rc, out.getvalue()


def expect(name, change, rc_wanted, *texts):
    """Writes a changed NEW, compares it with the reference OLD, checks exit code and output."""
    new = os.path.join(tmp, name + ".h5")
    write(new, change)
    rc, out = run(ref, new)
    ok = rc == rc_wanted and all(t in out for t in texts)
    if not ok:
        failures.append("%s: exit %d (wanted %d), output lacks one of %s:\n%s" % (name, rc, rc_wanted, texts, out))
    print("%s %s" % ("ok  " if ok else "FAIL", name))


def set_value(f):
    f["runs/test1/q"][1, 2] = 9.0 + 1e-12


def negative_zero(f):
    f["runs/test1"].attrs["max_abs_torque_Nm"] = -0.0


def dtype_change(f):
    del f["runs/test1/mode"]
    f["runs/test1"].create_dataset("mode", data=np.array([0, 1, 2], dtype=np.int64))


def attr_dtype_change(f):
    f["runs/test1"].attrs["peak_contact_force_N"] = np.float32(12.5)


def summary_added_field(f):
    old = f["summary"][()]
    dt = [("name", "S64"), ("status", "S64"), ("new_metric", "<f8"), ("peak", "<f8")]
    s = np.zeros(2, dtype=dt)
    for k in ("name", "status", "peak"):
        s[k] = old[k]
    del f["summary"]
    f.create_dataset("summary", data=s)


def summary_changed_field(f):
    s = f["summary"][()]
    s["status"][1] = b"failed"
    f["summary"][...] = s


with tempfile.TemporaryDirectory() as tmp:
    ref = os.path.join(tmp, "ref.h5")
    write(ref)
    # Same content, other provenance and /timing: pass.
    expect("equal_files", None, 0, "PASS x", "0 differences, 0 additions", "schema_version 1")
    expect("changed_value", set_value, 1, "FAIL x", "/runs/test1/q", "[1, 2]")
    expect("missing_dataset", lambda f: f["runs/test1"].__delitem__("r_CD"), 1,
           "FAIL x", "/runs/test1/r_CD: dataset missing in NEW")
    expect("missing_group", lambda f: f["runs"].__delitem__("test1"), 1,
           "FAIL x", "/runs/test1: group missing in NEW")
    expect("missing_attribute", lambda f: f["runs/test1"].attrs.__delitem__("status"), 1,
           "FAIL x", "/runs/test1@status: attribute missing in NEW")
    expect("missing_dataset_attribute", lambda f: f["runs/test1/q"].attrs.__delitem__("unit"), 1,
           "/runs/test1/q@unit: attribute missing in NEW")
    expect("changed_attribute", lambda f: f["runs/test1"].attrs.__setitem__("status", "failed"), 1,
           "/runs/test1@status: old 'ok' new 'failed'")
    expect("dtype_change", dtype_change, 1, "FAIL x", "/runs/test1/mode: type int32 -> int64")
    expect("attribute_dtype_change", attr_dtype_change, 1, "/runs/test1@peak_contact_force_N: type")
    expect("negative_zero_is_not_zero", negative_zero, 1, "/runs/test1@max_abs_torque_Nm: old 0.0 new -0.0")
    expect("shape_change", lambda f: f["runs/test1/q"].attrs.__setitem__("unit", ["rad", "rad"]), 1,
           "/runs/test1/q@unit")
    expect("schema_version_change", lambda f: f.attrs.__setitem__("schema_version", "2"), 1,
           "FAIL x", "schema_version CHANGED 1 -> 2", "/@schema_version")
    expect("added_attribute", lambda f: f["runs/test1"].attrs.__setitem__("new_metric", 1.0), 0,
           "PASS x", "1 additions", "+ /runs/test1@new_metric")
    expect("added_dataset", lambda f: f["runs/test1"].create_dataset("tau", data=np.zeros(3)), 0,
           "PASS x", "+ /runs/test1/tau: dataset")
    expect("added_summary_field", summary_added_field, 0, "PASS x", "+ /summary[new_metric]")
    expect("changed_summary_field", summary_changed_field, 1, "FAIL x", "/summary[status]")
    expect("timing_and_provenance_ignored",
           lambda f: (f["timing"].attrs.__setitem__("extra", 1), f["timing"].__delitem__("t"),
                      f.attrs.__delitem__("git_commit")), 0, "PASS x", "0 differences, 0 additions")
    # NaN equals NaN at the same place (ref against itself covers it); not at another place:
    expect("nan_moved", lambda f: f["runs/test1/r_CD"].__setitem__(slice(None), [np.nan, 0.5, -1.0]), 1,
           "/runs/test1/r_CD: values differ at 2 of 3 elements")
    rc, out = run(ref, os.path.join(tmp, "changed_attribute.h5"), "--ignore", "/runs/*@status")
    if rc != 0:
        failures.append("--ignore did not ignore /runs/*@status:\n" + out)
    rc, out = run(ref, os.path.join(tmp, "does_not_exist.h5"))
    if rc != 2:
        failures.append("an unreadable file: exit %d, wanted 2:\n%s" % (rc, out))

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("compare_h5: all cases behave")
