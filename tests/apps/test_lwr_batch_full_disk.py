#!/usr/bin/python3
"""lwr-batch on a full disk, on a small tmpfs of its own: the batch exits 1
(never a signal) with the file and "No space left on device", leaves no
output file and no temporary, and once the disk is larger `--resume` finishes
it into the file of an uninterrupted run, reusing the committed cases.
Needs root (mount -t tmpfs): otherwise exit 77, reported by CTest as skipped,
with the reason."""
import os
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import SHORT, check, differences, finish, run as run_program, temp_dir, write  # noqa: E402

SKIP = 77
exe = sys.argv[1]
# 24 cases of short runs with time series (0.4 s: ~150 kB per case in the journal).
GRID = SHORT + "[obstacle]\nstiffness = 1e4, 1.5e4, 2e4, 2.5e4\nradius = linspace(0.03, 0.05, 6)\n"


def mount(disk, size):
    return subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", disk], capture_output=True, text=True)


if os.geteuid() != 0:
    print("SKIPPED: needs root to mount a small tmpfs (mount -t tmpfs)")
    sys.exit(SKIP)

with temp_dir() as tmp:
    grid = write(os.path.join(tmp, "grid.ini"), GRID)
    ref = os.path.join(tmp, "ref.h5")
    r = run_program(exe, "--grid", grid, "-o", ref, "--quiet", cwd=tmp)
    check(r.returncode == 0, f"reference batch: {r.stderr}")
    # Sizes that fill up in the journal and in the output file at different cases.
    for size, commit in (("1m", ["--commit-seconds", "0"]), ("3m", []), ("6m", ["--commit-every", "5"])):
        disk = os.path.join(tmp, f"disk{size}")
        os.mkdir(disk)
        m = mount(disk, size)
        if m.returncode != 0:
            print(f"SKIPPED: mount -t tmpfs failed: {m.stderr.strip()}")
            sys.exit(SKIP)
        try:
            out = os.path.join(disk, "out.h5")
            r = run_program(exe, "--grid", grid, "-o", out, "--jobs", "2", "--quiet", *commit, cwd=tmp)
            what = f"tmpfs of {size} {commit}"
            check(r.returncode == 1, f"{what}: exit 1, not a signal: {r.returncode} {r.stderr}")
            check("No space left on device" in r.stderr and disk in r.stderr,
                  f"{what}: the reason and the file: {r.stderr}")
            check(r.stderr.count("\n") <= 2, f"{what}: one message, not HDF5's error stack: {r.stderr}")
            check(not os.path.exists(out) and not os.path.exists(out + ".tmp"),
                  f"{what}: no output and no temporary left: {os.listdir(disk)}")
            # More space: the same disk, remounted larger, then --resume.
            m = subprocess.run(["mount", "-o", "remount,size=64m", disk], capture_output=True, text=True)
            check(m.returncode == 0, f"remount: {m.stderr}")
            r = run_program(exe, "--grid", grid, "-o", out, "--resume", "--quiet", cwd=tmp)
            check(r.returncode == 0, f"{what}: --resume once there is space: {r.returncode} {r.stderr}")
            check("from parts" in r.stdout, f"{what}: the report line: {r.stdout}")
            d = differences(ref, out)
            check(not d, f"{what}: resumed file differs from an uninterrupted run: {d}")
            check(os.listdir(disk) == ["out.h5"], f"{what}: only the output left: {os.listdir(disk)}")
        finally:
            subprocess.run(["umount", disk], capture_output=True)

finish("ok")
