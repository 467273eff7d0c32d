#!/usr/bin/python3
"""analysis/readers/read_results.m (the run's peak force attribute, and the
mode names it reads from the mode dataset's attribute names) under Octave, when an Octave with h5read,
h5readatt and h5info is installed; otherwise SKIP (exit 77, CTest
SKIP_RETURN_CODE). Octave is not part of scripts/setup.sh (too big).

Usage: test_read_results_m.py LWR-SIM SOURCE-DIR"""
import os
import re
import shutil
import sys

import h5py

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, finish, run, temp_dir  # noqa: E402 (this script's folder is on sys.path)

sim, src = sys.argv[1], sys.argv[2]
octave = shutil.which("octave-cli") or shutil.which("octave")
if octave is None:
    print("SKIP: octave is not installed (apt-get install octave; not in setup.sh)")
    sys.exit(77)
probe = run(octave, "--no-gui", "--quiet", "--eval",
            "exit(double(~(exist('h5read') && exist('h5readatt') && exist('h5info'))))")
if probe.returncode != 0:
    print("SKIP: this Octave has no h5read/h5readatt/h5info")
    sys.exit(77)

with temp_dir() as tmp:
    h5 = os.path.join(tmp, "sim.h5")
    r = run(sim, "-o", h5, cwd=tmp)
    check(r.returncode == 0, f"lwr-sim ran ({r.stderr})")
    readers = os.path.join(src, "analysis", "readers")
    r = run(octave, "--no-gui", "--quiet", "--eval", f"addpath('{readers}'); read_results('{h5}', 'test2')")
    check(r.returncode == 0, f"octave exit {r.returncode}: {r.stderr}")
    with h5py.File(h5, "r") as f:
        want = f["runs/test2"].attrs["peak_contact_force_N"]
        names = [str(n) for n in f["runs/test2/mode"].attrs.get("names", [])]
    m = re.search(r"attribute peak_contact_force_N = (\S+)", r.stdout)
    check(re.search(r"^runs: 3$", r.stdout, re.M), f"runs: 3 not printed:\n{r.stdout}")
    check(m and float(m.group(1)) == want, f"peak_contact_force_N {m.group(1) if m else None} != {want!r}")
    m = re.search(r"^  mode names: (.*)$", r.stdout, re.M)
    check(m and names and m.group(1).split(", ") == names, f"mode names {m.group(1) if m else None} != {names}")
finish('read_results.m: all checks passed')
