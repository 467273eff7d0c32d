#!/usr/bin/python3
"""lwr-scene-search: its contract (exit codes naming the option, --help starts
nothing, no file written on bad input), the scenario file it writes runs with
lwr-sim and meets the target link at the target time (the run's events, read
with h5py), and --random writes reproducible scenes whose counts add up."""
import csv
import filecmp
import os
import sys

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, finish, run, temp_dir, write  # noqa: E402 (this script's folder is on sys.path)

search, sim = sys.argv[1], sys.argv[2]

with temp_dir() as tmp:
    r = run(search, "--help", cwd=tmp)
    check(r.returncode == 0 and "--scenario" in r.stdout and "--random" in r.stdout and "--search" in r.stdout,
          f"--help exits 0 and explains the modes: {r.returncode} {r.stdout}")
    check("candidates" not in r.stderr and r.stderr == "", f"--help starts no search: {r.stderr}")

    for args, option in ((["--link", "9", "--time", "0.4"], "--link"),
                         (["--time", "0.4", "--time-fraction", "0.3"], "--time, --time-fraction"),
                         (["--time-fraction", "1.5"], "--time-fraction"),
                         (["--time", "0.4", "--distance", "0.5"], "--distance"),
                         (["--random", "0", "--out-dir", "d"], "--random"),
                         (["--random", "2"], "--out-dir"),
                         (["--random", "2", "--out-dir", "d", "--seed", "-1"], "--seed"),
                         (["--random", "2", "--out-dir", "d", "--threads", "0"], "--threads"),
                         (["--quick"], "--quick"),
                         (["--search", "--time", "0.4"], "--time"),
                         (["--bogus"], "--bogus")):
        r = run(search, *args, cwd=tmp)
        check(r.returncode == 2 and option in r.stderr, f"{args}: exit 2 naming {option}: {r.returncode} {r.stderr}")
    check(not os.path.exists(os.path.join(tmp, "d")), "no output folder on bad input")

    # A scenario of its own: a slower, shorter line and another stiffness.
    base = write(os.path.join(tmp, "base.ini"), "name = mine\n[trajectory]\nduration = 1.2\nlength = 0.8\n"
                                  "[obstacle]\nstiffness = 2e4\nradius = 0.08\n")
    out = os.path.join(tmp, "placed.ini")
    r = run(search, "--scenario", base, "--link", "4", "--time-fraction", "0.3", "--distance", "0.12",
            "--out", out, cwd=tmp)
    check(r.returncode == 0 and os.path.exists(out), f"placement exits 0 and writes the file: {r.stderr}")
    centre = [float(v) for v in r.stdout.split("--obstacle.center ")[1].split()[0].split(",")]

    bad_out = os.path.join(tmp, "overlap.ini")
    r = run(search, "--scenario", base, "--time-fraction", "0.05", "--lift", "-0.1", "--out", bad_out, cwd=tmp)
    check(r.returncode == 2 and "overlaps the arm at t = 0" in r.stderr and "--lift" in r.stderr,
          f"an overlapping placement: exit 2 naming the options: {r.stderr}")
    check(not os.path.exists(bad_out), "no scenario file for a refused placement")

    h5 = os.path.join(tmp, "placed.h5")
    r = run(sim, "--scenario", out, "-o", h5, cwd=tmp)
    check(r.returncode == 0, f"lwr-sim runs the written scenario: {r.returncode} {r.stderr}")
    with h5py.File(h5, "r") as f:
        g = f["runs/mine"]
        check(np.allclose(g.attrs["obstacle.center"], centre, atol=1e-5), "the run has the printed centre")
        check(g.attrs["obstacle.stiffness"] == 2e4 and g.attrs["trajectory.duration"] == 1.2,
              "the written scenario keeps the input's options")
        onsets = [e for e in g["events"][:] if e["kind"] == b"contact_onset"]
        t_target = 0.1 + 0.3 * 1.2  # rest_before + f * duration
        check(onsets and onsets[0]["index"] == 4 and abs(onsets[0]["t"] - t_target) < 2e-3,
              f"first contact on link 4 at {t_target} s: {onsets[:1]}")

    # Random scenes: the same files at one and two threads; the counts add up.
    dirs = []
    for threads in ("1", "2"):
        d = os.path.join(tmp, "random" + threads)
        r = run(search, "--random", "2", "--seed", "11", "--threads", threads, "--out-dir", d, cwd=tmp)
        check(r.returncode == 0 and "joint_range" in r.stdout, f"--random exits 0 and prints the counts: {r.stderr}")
        dirs.append(d)
    names = ["scene_0000.ini", "scene_0001.ini", "scenes.csv", "rejections.csv"]
    match, mismatch, errors = filecmp.cmpfiles(dirs[0], dirs[1], names, shallow=False)
    check(match == names, f"the same scenes at any thread count: differ {mismatch} {errors}")
    with open(os.path.join(dirs[0], "scenes.csv")) as f:
        attempts = sum(int(row["attempts"]) for row in csv.DictReader(f))
    with open(os.path.join(dirs[0], "rejections.csv")) as f:
        counts = {row["reason"]: int(row["attempts"]) for row in csv.DictReader(f)}
    check(counts["accepted"] == 2 and sum(counts.values()) == attempts, f"counts add up: {counts} vs {attempts}")
    r = run(sim, "--scenario", os.path.join(dirs[0], "scene_0001.ini"), "-o", os.path.join(tmp, "s1.h5"), cwd=tmp)
    check(r.returncode == 0, f"lwr-sim runs a generated scene: {r.returncode} {r.stderr}")

finish("lwr-scene-search: OK")
