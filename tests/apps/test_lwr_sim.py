#!/usr/bin/python3
"""lwr-sim: its contract (runs, exit codes, no half-written file) and the file
layout of docs/schema.md, read with h5py (not the project's reader)."""
import os
import sys

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, finish, run as run_program, temp_dir  # noqa: E402 (this script's folder is on sys.path)

exe = sys.argv[1]


def run(*args, cwd):
    return run_program(exe, *args, cwd=cwd)


with temp_dir() as tmp:
    out = os.path.join(tmp, "paper.h5")
    r = run("--output", out, cwd=tmp)
    check(r.returncode == 0, f"default run exits 0 (got {r.returncode}: {r.stderr})")
    check("q/range" in r.stdout and "qd/lim" in r.stdout and "warn" in r.stdout,
          f"the table shows the joint ratios and the warning count: {r.stdout}")
    with h5py.File(out, "r") as f:
        check(sorted(f["runs"].keys()) == ["test1", "test2", "test3"], f"runs: {list(f['runs'].keys())}")
        for key in ("software_version", "git_commit", "created_utc", "command_line", "schema_version"):
            check(key in f.attrs, f"root attribute {key}")
        g = f["runs/test1"]
        n = g["t"].shape[0]
        check(n == 1101, f"1101 ticks over 1.1 s at 1 kHz (got {n})")
        check(np.allclose(np.diff(g["t"][:]), 1e-3), "t is the tick grid")
        for name, shape in [("q", (n, 7)), ("tau", (n, 7)), ("x", (n, 6)), ("e_pos", (n, 3)),
                            ("contact_force", (n, 7, 3)), ("penetration", (n, 7)), ("mode", (n,)),
                            ("contact_link", (n,))]:
            check(g[name].shape == shape, f"{name} shape {g[name].shape} != {shape}")
        check(g["q"].compression == "gzip" and g["q"].chunks is not None, "datasets chunked and compressed")
        check(g.attrs["status"] == "ok", "status ok")
        check(g.attrs["obstacle.stiffness"] == 1e4, "parameters stored as attributes, SI")
        # Saturation: |tau| never above the paper's limits, and tau = tau_cmd where not saturated.
        limits = np.array([200, 200, 100, 100, 100, 40, 40.0])
        check(np.all(np.abs(g["tau"][:]) <= limits + 1e-12), "tau within the torque limits")
        cl = g["contact_link"][:]
        check(set(np.unique(cl)) <= set(range(0, 8)), "contact_link in 0..7")
        check(f["summary"].shape == (3,), "summary: one row per run")
        check("peak_contact_force_N" in f["summary"].dtype.names, "summary holds the metrics")
        ev = g["events"][:]
        check(len(ev) >= 2 and b"contact_onset" in set(ev["kind"]), "contact events recorded")
        # Warnings: one line each in the attribute, counted in num_warnings and /summary.
        check(g.attrs["strategy"] == "nullspace" and f["runs/test2"].attrs["strategy"] == "relax",
              "test 1 is nullspace (relax without thresholds), tests 2 and 3 relax")
        for name in ("test1", "test2", "test3"):
            a = f["runs"][name].attrs
            lines = a["warnings"].split("\n") if a["warnings"] else []
            check(a["num_warnings"] == len(lines), f"{name}: num_warnings = the lines of warnings")
            check(not any("does nothing" in w or "is strategy nullspace" in w for w in lines),
                  f"{name}: no setting that does nothing in the default run: {lines}")
            for w in lines:
                check(f"  {name}: {w}" in r.stdout, f"lwr-sim prints {name}'s warning {w!r}")
        s = f["summary"][:]
        check(list(s["num_warnings"]) == [f["runs"][n].attrs["num_warnings"] for n in ("test1", "test2", "test3")],
              "/summary column num_warnings")
        speed = f["runs/test1"].attrs["max_joint_speed_ratio"]
        joint = int(f["runs/test1"].attrs["max_joint_speed_ratio_joint"])
        limits = np.array([1.91986, 1.91986, 2.23402, 2.23402, 3.56047, 3.21141, 3.21141])
        qd = np.abs(g["qd"][:]) / limits
        check(np.isclose(qd.max(), speed) and int(np.argmax(qd.max(axis=0))) + 1 == joint,
              f"max_joint_speed_ratio and its joint from the rows ({speed}, joint {joint})")
    check(not os.path.exists(out + ".tmp"), "no temporary file left")

    # One test, an option override.
    out2 = os.path.join(tmp, "one.h5")
    r = run("--test", "2", "--obstacle.enabled", "false", "-o", out2, cwd=tmp)
    check(r.returncode == 0, f"--test 2 exits 0 ({r.stderr})")
    with h5py.File(out2, "r") as f:
        check(list(f["runs"].keys()) == ["test2"], "--test 2 runs test2 only")
        check(f["runs/test2"].attrs["obstacle.enabled"] == 0.0, "override applied")
        check(np.all(f["runs/test2/penetration"][:] == 0.0), "no obstacle, no contact")

    # A custom scenario from an INI file; the command line wins over it.
    ini = os.path.join(tmp, "scene.ini")
    with open(ini, "w") as fh:
        fh.write("name = mine\n[obstacle]\nradius = 0.05\nstiffness = 2e4\n")
    out3 = os.path.join(tmp, "scene.h5")
    r = run("--scenario", ini, "--obstacle.stiffness", "3e4", "-o", out3, cwd=tmp)
    check(r.returncode == 0, f"--scenario exits 0 ({r.stderr})")
    with h5py.File(out3, "r") as f:
        a = f["runs/mine"].attrs
        check(a["obstacle.radius"] == 0.05 and a["obstacle.stiffness"] == 3e4, "scenario file + command line")

    # A diverging run (K_D Δt = 5 > 2: the discrete loop is unstable) stops,
    # is marked failed in the file, and lwr-sim exits 1.
    outd = os.path.join(tmp, "diverge.h5")
    r = run("--test", "1", "--control.Kd", "5000", "--control.saturation", "false", "-o", outd, cwd=tmp)
    check(r.returncode == 1, f"diverging run exits 1 (got {r.returncode})")
    with h5py.File(outd, "r") as f:
        st = f["runs/test1"].attrs["status"]
        check(st.startswith("failed: "), f"status marks the failure (got {st!r})")
        check(f["runs/test1/t"].shape[0] < 1101, "the run stopped early")

    # Bad input: exit 2, a message naming the option, no output file.
    bad = os.path.join(tmp, "bad.h5")
    for args, needle in [
        (["--obstacle.stiffness", "-5"], "--obstacle.stiffness"),
        (["--obstacle.stiffness", "nan"], "--obstacle.stiffness"),
        (["--test", "4"], "--test"),
        (["--frobnicate", "1"], "frobnicate"),
        (["--obstacle.center", "1,2"], "--obstacle.center"),
        (["--integrator", "euler"], "--integrator"),
        (["--scenario", os.path.join(tmp, "missing.ini")], "missing.ini"),
        (["--config", os.path.join(tmp, "missing.ini")], "missing.ini"),
        (["--model.file", os.path.join(tmp, "none.yaml")], "none.yaml"),
        (["--output", os.path.join(tmp, "no-such-dir", "x.h5")], "--output"),
    ]:
        r = run(*args, "-o", bad, cwd=tmp) if args[0] != "--output" else run(*args, cwd=tmp)
        check(r.returncode == 2, f"{args}: exit 2 (got {r.returncode}; {r.stderr.strip()})")
        check(needle in r.stderr, f"{args}: message names {needle!r} (got {r.stderr.strip()!r})")
        check(not os.path.exists(bad) and not os.path.exists(bad + ".tmp"), f"{args}: no file left")

    # Start checks: exit 2 before anything runs, naming the option, no file.
    short = ["--trajectory.duration", "0.3", "--trajectory.rest_before", "0.05", "--trajectory.rest_after", "0.05",
             "--trajectory.length", "0.4"]
    overlap = ["--obstacle.center", "0.4084,-0.2939,0.4436"]  # 10 mm into link 4 at q_initial
    for args, needles in [
        (["--trajectory.q_initial=-0.543,-0.9413,-0.3881,0.7153,0.3113,-1.5245,3.2"],
         ["trajectory.q_initial: joint 7 at 3.2 rad", "2.96706"]),
        (overlap, ["obstacle.center:", "overlaps link 4 by 10.1 mm", "--allow-start-in-contact"]),
        (["--trajectory.direction", "1,0,0", "--trajectory.length", "0.6", "--trajectory.duration", "0.3"],
         ["trajectory.length:", "cannot be reached"]),
    ]:
        r = run("--test", "1", *args, "-o", bad, cwd=tmp)
        check(r.returncode == 2, f"{args}: start check exits 2 (got {r.returncode}; {r.stderr.strip()})")
        for needle in needles:
            check(needle in r.stderr, f"{args}: message names {needle!r} (got {r.stderr.strip()!r})")
        check(not os.path.exists(bad) and not os.path.exists(bad + ".tmp"), f"{args}: no file left")
    outc = os.path.join(tmp, "contact.h5")
    r = run("--test", "1", *overlap, *short, "--allow-start-in-contact", "-o", outc, cwd=tmp)
    check(r.returncode == 0, f"--allow-start-in-contact runs it ({r.returncode}: {r.stderr})")
    with h5py.File(outc, "r") as f:
        a = f["runs/test1"].attrs
        check(a["checks.allow_start_in_contact"] == 1.0, "the opt-in is stored with the run")
        check(f["runs/test1/penetration"][0, 3] > 0.009, "row 0 holds the pre-loaded overlap of link 4")

    # --strict: the first warning fails the run, exit 1; the run is stored.
    outs = os.path.join(tmp, "strict.h5")
    r = run("--test", "1", "--strategy", "nullspace", "--monitor.r_relax", "3", *short, "--strict", "-o", outs,
            cwd=tmp)
    check(r.returncode == 1, f"--strict with a warning exits 1 (got {r.returncode}: {r.stderr})")
    with h5py.File(outs, "r") as f:
        st = f["runs/test1"].attrs["status"]
        check(st.startswith("failed: strict: monitor.r_relax = 3 N*m does nothing with strategy nullspace"),
              f"strict status names the first warning: {st!r}")
        check(f["runs/test1"].attrs["checks.strict"] == 1.0, "checks.strict stored")

    # --strategy NAME without --test: the paper's path once, run NAME.
    outr = os.path.join(tmp, "reflex.h5")
    r = run("--strategy", "reflex", *short, "-o", outr, cwd=tmp)
    check(r.returncode == 0, f"--strategy reflex exits 0 ({r.returncode}: {r.stderr})")
    with h5py.File(outr, "r") as f:
        check(list(f["runs"].keys()) == ["reflex"], f"one run named reflex: {list(f['runs'].keys())}")
        check(f["runs/reflex"].attrs["strategy"] == "reflex", "with strategy reflex")
    check("reflex " in r.stdout and "paper" not in r.stdout, "its table, without the paper comparison")

    # --calibrate-thresholds FILE.ini: the fragment reads back (--config) to the thresholds of the fit,
    # the same a run with monitor.calibration dynamic uses; the calibration run is stored with the fit.
    err = ["--strategy", "none", "--model.controller_mass_scale", "1.1"]
    ini, outk = os.path.join(tmp, "thr.ini"), os.path.join(tmp, "calib.h5")
    r = run("--calibrate-thresholds", ini, *err, "-o", outk, cwd=tmp)
    check(r.returncode == 0, f"--calibrate-thresholds exits 0 ({r.returncode}: {r.stderr})")
    text = open(ini).read() if os.path.exists(ini) else ""
    check("[monitor]" in text and "r_low_tau = " in text and "calibration = off" in text, f"the fragment: {text}")
    with h5py.File(outk, "r") as f:
        check(list(f["runs"].keys()) == ["none_calibration"], f"the calibration run: {list(f['runs'].keys())}")
        a = f["runs/none_calibration"].attrs
        check(a["obstacle.enabled"] == 0.0 and a["strategy"] == "none", "without the obstacle, strategy none")
        fit_r_low = a["calibration.safety"] * a["calibration.r0"]
        fit_c = a["calibration.safety"] * a["calibration.c"]
        check(a["calibration.ticks"] == 1101.0, "the fit over every tick")
    outg, outd = os.path.join(tmp, "given.h5"), os.path.join(tmp, "dyn.h5")
    r1 = run(*err, "--config", ini, "-o", outg, cwd=tmp)
    r2 = run(*err, "--monitor.calibration", "dynamic", "-o", outd, cwd=tmp)
    check(r1.returncode == 0 and r2.returncode == 0, f"both runs exit 0 ({r1.stderr} {r2.stderr})")
    with h5py.File(outg, "r") as g, h5py.File(outd, "r") as d:
        ga, da = g["runs/none"].attrs, d["runs/none"].attrs
        check(np.array_equal(ga["monitor.r_low"], fit_r_low) and np.array_equal(ga["monitor.r_low_tau"], fit_c),
              "the fragment holds safety x fit, bit for bit")
        check(np.array_equal(g["runs/none/r_low"][:], d["runs/none/r_low"][:]) and
              np.array_equal(g["runs/none/tau"][:], d["runs/none/tau"][:]),
              "the fragment's run is the calibrated run, bit for bit")
        check("calibration.r0" in da and "calibration.r0" not in ga, "only the calibrated run stores a fit")
    r = run("--calibrate-thresholds", tmp, *err, "-o", os.path.join(tmp, "x.h5"), cwd=tmp)
    check(r.returncode == 2 and "--calibrate-thresholds" in r.stderr and not os.path.exists(os.path.join(tmp, "x.h5")),
          f"a directory as the fragment is exit 2, no file ({r.returncode}: {r.stderr})")
    r = run("--strategy", "none", "--monitor.spike_filter", "median", "--monitor.spike_ticks", "4", "-o",
            os.path.join(tmp, "y.h5"), cwd=tmp)
    check(r.returncode == 2 and "monitor.spike_ticks" in r.stderr and "odd" in r.stderr,
          f"an even median is exit 2 naming monitor.spike_ticks ({r.returncode}: {r.stderr})")

    r = run("--help", cwd=tmp)
    check(r.returncode == 0 and "obstacle.stiffness" in r.stdout and "N/m^n" in r.stdout, "--help lists options with units")

finish('lwr-sim: all checks passed')
