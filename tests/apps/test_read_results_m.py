#!/usr/bin/python3
"""analysis/readers/read_results.m under Octave, when an Octave with h5read,
h5readatt and h5info is installed; otherwise SKIP (exit 77, CTest
SKIP_RETURN_CODE). Octave is not part of scripts/setup.sh (too big).

Usage: test_read_results_m.py LWR-SIM SOURCE-DIR"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py

sim, src = sys.argv[1], sys.argv[2]
octave = shutil.which("octave-cli") or shutil.which("octave")
if octave is None:
    print("SKIP: octave is not installed (apt-get install octave; not in setup.sh)")
    sys.exit(77)
probe = subprocess.run([octave, "--no-gui", "--quiet", "--eval",
                        "exit(double(~(exist('h5read') && exist('h5readatt') && exist('h5info'))))"],
                       capture_output=True, text=True)
if probe.returncode != 0:
    print("SKIP: this Octave has no h5read/h5readatt/h5info")
    sys.exit(77)

failures = []
with tempfile.TemporaryDirectory() as tmp:
    h5 = os.path.join(tmp, "sim.h5")
    subprocess.run([sim, "-o", h5], capture_output=True, check=True, cwd=tmp)
    readers = os.path.join(src, "analysis", "readers")
    r = subprocess.run([octave, "--no-gui", "--quiet", "--eval", f"addpath('{readers}'); read_results('{h5}', 'test2')"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        failures.append(f"octave exit {r.returncode}: {r.stderr}")
    with h5py.File(h5, "r") as f:
        want = f["runs/test2"].attrs["peak_contact_force_N"]
    m = re.search(r"attribute peak_contact_force_N = (\S+)", r.stdout)
    if not re.search(r"^runs: 3$", r.stdout, re.M):
        failures.append(f"runs: 3 not printed:\n{r.stdout}")
    if not m or float(m.group(1)) != want:
        failures.append(f"peak_contact_force_N {m.group(1) if m else None} != {want!r}")
if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("read_results.m: all checks passed")
