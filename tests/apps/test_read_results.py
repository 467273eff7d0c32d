#!/usr/bin/python3
"""analysis/readers/read_results.py on generated files: an lwr-sim file (three
runs with time series) and a small lwr-batch file (summary only, one varied
parameter). Its output names the right number of runs and parameters, the
mode names (the mode dataset's attribute names) and the mode changes by name,
the stored model files with their SHA-256 checked (recomputed here),
and the peak contact force it prints (run attribute and /summary row) is the
value h5py reads directly, to the last digit.

Usage: test_read_results.py LWR-SIM LWR-BATCH SOURCE-DIR"""
import hashlib
import os
import re
import sys

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import SHORT, check, finish, run, temp_dir, write  # noqa: E402 (this script's folder is on sys.path)

sim, batch, src = sys.argv[1], sys.argv[2], sys.argv[3]
reader = os.path.join(src, "analysis", "readers", "read_results.py")


def read(*args):
    r = run("/usr/bin/python3", reader, *args)
    check(r.returncode == 0, f"read_results.py {args}: exit {r.returncode} ({r.stderr})")
    return r.stdout


def value(out, pattern):
    m = re.search(pattern, out, re.M)
    return m.group(1) if m else None


with temp_dir() as tmp:
    sim_h5 = os.path.join(tmp, "sim.h5")
    r = run(sim, "-o", sim_h5, cwd=tmp)
    check(r.returncode == 0, f"lwr-sim ran ({r.stderr})")
    png = os.path.join(tmp, "r.png")
    out = read(sim_h5, "test2", "--plot", png)
    with h5py.File(sim_h5, "r") as f:
        g = f["runs/test2"]
        check(value(out, r"^runs: (\d+)$") == "3", f"prints 3 runs:\n{out}")
        check(value(out, r"^run test2: (\d+) ticks") == str(g["t"].shape[0]), "prints the run's tick count")
        check(value(out, r"attribute peak_contact_force_N = (\S+)") == repr(g.attrs["peak_contact_force_N"]),
              "prints the run attribute exactly")
        peak = np.linalg.norm(g["contact_force_total"][:], axis=1).max()
        check(value(out, r"peak \|contact_force_total\| = (\S+) N") == f"{peak:.3f}", "peak of the loaded series")
        mode = g["mode"]
        names = [str(n) for n in mode.attrs["names"]] if "names" in mode.attrs else None
        check(names is not None, "the mode dataset has the attribute names")
        check(names and value(out, r"^  mode names: (.*)$") == ", ".join(names), f"prints the mode names {names}")
        m = mode[:]
        starts = [0] + [k for k in range(1, m.size) if m[k] != m[k - 1]]
        changes = ", ".join(f"{g['t'][k]:.3f} s {names[m[k]]}" for k in starts) if names else None
        check(value(out, r"^  mode changes: (.*)$") == changes, f"prints the mode changes by name ({changes})")
        s = f["summary"][:]
        check(value(out, r"^summary test1 peak_contact_force_N = (\S+)$") == repr(float(s[0]["peak_contact_force_N"])),
              "prints /summary's first row exactly")
        check(value(out, r"^summary: (\d+) rows") == "3", "summary row count")
        stored = f["model_files"]
        check(value(out, r"^model files: (\d+)$") == str(len(stored)), f"prints the model file count:\n{out}")
        for sha in stored:
            content = stored[sha].attrs["content"]
            check(hashlib.sha256(content.encode("utf-8")).hexdigest() == sha, "stored under its SHA-256")
            check(re.search(rf"^  {sha}  .*  SHA-256 verified$", out, re.M) is not None, f"prints {sha[:12]} verified")
        check(f"model={g.attrs['model.file_sha256'][:12]}" in out, "names each run's model file by its hash")
    check(os.path.isfile(png) and os.path.getsize(png) > 5000, "--plot writes the PNG")

    grid = write(os.path.join(tmp, "grid.ini"), SHORT + "[obstacle]\nstiffness = 1e4, 2e4\n")
    batch_h5 = os.path.join(tmp, "batch.h5")
    r = run(batch, "--grid", grid, "-o", batch_h5, "--save", "summary", "--quiet", cwd=tmp)
    check(r.returncode == 0, f"lwr-batch ran ({r.stderr})")
    out = read(batch_h5)
    with h5py.File(batch_h5, "r") as f:
        s = f["summary"][:]
        check(value(out, r"^runs: (\d+)$") == "2", f"batch: prints 2 runs:\n{out}")
        check(value(out, r"parameters: (.*)$") == "obstacle.stiffness", "batch: names the varied parameter")
        check(value(out, r"^batch: (\d+) of") == "2", "batch: assembled count")
        check(value(out, r"^summary case-0000 peak_contact_force_N = (\S+)$") == repr(float(s[0]["peak_contact_force_N"])),
              "batch: /summary value exactly")
        check("ticks=0" in out and "run case-" not in out, "batch (summary only): no time series loaded")

finish('read_results.py: all checks passed')
