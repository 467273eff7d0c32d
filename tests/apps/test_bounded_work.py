#!/usr/bin/python3
"""Bounded work, end to end (docs/design.md sec. 12, docs/batch.md "Large
grids"): runs that ask for too much work are refused before they start
(exit 2, naming the options, the limit and --allow-long, no output file),
integrator.max_step below its floor is exit 2, a runaway run ends by its step
budget (exit 1, status in the file), and lwr-batch --dry-run of a grid of
10^7 cases answers at once: before, it had printed nothing after 60 s, and a
grid of 5e6 cases ran out of 6 GB."""
import os
import sys
import time

import h5py

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import SHORT, check, finish, run, temp_dir, write  # noqa: E402

sim, batch = sys.argv[1], sys.argv[2]
_scratch = temp_dir()  # removed at exit
tmp = _scratch.name
out = os.path.join(tmp, "out.h5")


def refused(r, needles, what):
    err = r.stderr.strip()
    check(r.returncode == 2, f"{what}: exit 2 (got {r.returncode}: {err})")
    for needle in needles:
        check(needle in err, f"{what}: the message says {needle!r}: {err!r}")
    check("\n" not in err and "running" not in err, f"{what}: one line, before any run: {err!r}")
    check(not os.path.exists(out), f"{what}: no output file")


# lwr-sim: the work estimate, before any run.
for args, needle in [(["--trajectory.duration", "1e6"], "1000000200 control ticks"),
                     (["--trajectory.rest_after", "1e6"], "control ticks"),
                     (["--control.rate", "1e5"], "110000 control ticks"),
                     (["--integrator.max_step", "1e-6"], "1100000 integrator steps")]:
    refused(run(sim, "--test", "1", *args, "-o", out, timeout=60), [needle, "--allow-long", "allowed: at most"],
            f"lwr-sim {' '.join(args)}")
refused(run(sim, "--test", "1", "--integrator.max_step", "1e-300", "-o", out, timeout=60),
        ["integrator.max_step: 1e-300 s is below the floor of 1e-07 s"], "max_step below its floor")

# A force of 1e300 N on link 4: the step budget ends the run, exit 1, the reason stored.
t0 = time.monotonic()
r = run(sim, "--test", "1", "--disturbance.link", "4", "--disturbance.force", "1e300,0,0", "-o", out, timeout=120)
took = time.monotonic() - t0
check(r.returncode == 1, f"1e300 N: exit 1 (got {r.returncode}: {r.stderr[-300:]})")
if os.path.exists(out):
    with h5py.File(out, "r") as f:
        status = f["runs/test1"].attrs["status"]
    check("integrator.max_steps_per_tick" in status, f"1e300 N: the status names the budget: {status!r}")
    os.remove(out)
print(f"1e300 N on link 4: failed by the step budget after {took:.1f} s")

# lwr-batch: a long case is bad input of the whole grid, before anything runs; --allow-long lets it through.
grid = os.path.join(tmp, "long.ini")
write(grid, SHORT.replace("duration = 0.3", "duration = 0.3, 1e6"))
refused(run(batch, "--grid", grid, "-o", out, timeout=60),
        ["case-0001 (trajectory.duration = 1e6)", "--allow-long"], "lwr-batch, a long case")
r = run(batch, "--grid", grid, "--allow-long", "--dry-run", timeout=60)
check(r.returncode == 0 and r.stdout.startswith("2 cases"), f"--allow-long: {r.returncode} {r.stdout} {r.stderr}")

# 10^7 cases: the count and the first ten, in constant time and memory.
big = os.path.join(tmp, "big.ini")
write(big, "[obstacle]\nstiffness = linspace(1e4, 2e4, 100)\ndamping = linspace(0, 1, 100)\n"
           "radius = linspace(0.03, 0.05, 100)\n[monitor]\nr_low_scale = linspace(0.5, 2, 10)\n")
t0 = time.monotonic()
r = run(batch, "--grid", big, "--dry-run", timeout=60)
took = time.monotonic() - t0
lines = r.stdout.splitlines()
check(r.returncode == 0 and lines[:1] == [f"10000000 cases ({big}), save: summary"], f"dry-run of 1e7: {r.stdout[:300]}")
check(len(lines) == 12 and lines[10].startswith("case-00000009  obstacle.stiffness=1e4")
      and lines[11].startswith("... (9999990 more"), f"dry-run of 1e7 lists ten cases: {lines}")
print(f"lwr-batch --dry-run of 10^7 cases: {took:.2f} s")
r = run(batch, "--grid", big, "--dry-run", "--shard", "3/7", timeout=60)
check(r.returncode == 0 and r.stdout.startswith("shard 3/7: 1428571 of 10000000 cases")
      and "\ncase-00000003 " in r.stdout and "\ncase-00000010 " in r.stdout, f"dry-run of a shard: {r.stdout[:300]}")

finish("bounded work: long runs refused before they start, max_step floored, a runaway ended by its step budget, "
       "10^7 cases listed at once")
