#!/usr/bin/python3
"""Paths through waypoints (docs/options.md, "Paths"): the example
waypoints.ini runs with lwr-sim --scenario, its reference passes through the
waypoints it names (x_d against the INI's positions, not a line), and
lwr-report draws its scene with the reference, the flange's path and the
waypoints; bad paths are exit 2 naming the option, with no file written; a
[waypoint.2] line is a grid axis of lwr-batch, and a joint move runs from
the command line."""
import os
import sys

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, finish, run, sim_refused, temp_dir, write  # noqa: E402

sim, batch, report, root = sys.argv[1:5]
example = os.path.join(root, "experiments", "examples", "waypoints.ini")
TEXT = open(example, encoding="utf-8").read()


with temp_dir() as tmp:
    out = os.path.join(tmp, "waypoints.h5")
    r = run(sim, "--scenario", example, "-o", out)
    check(r.returncode == 0, f"lwr-sim --scenario waypoints.ini exits 0 ({r.stderr.strip()[-300:]})")
    with h5py.File(out, "r") as f:
        g = f["runs/waypoints"]
        a = g.attrs
        check(a["trajectory.type"] == "waypoints" and a["trajectory.timing"] == "path", "[trajectory] applied")
        check(a["waypoint.3.enabled"] == 1 and a["waypoint.4.enabled"] == 0, "waypoints 1..3 on the path")
        t, xd, x = g["t"][:], g["x_d"][:], g["x"][:]
        start = xd[0, :3]
        for i, prefix in enumerate(("waypoint.", "waypoint.2.", "waypoint.3.")):
            k = int(np.argmin(abs(t - (a["trajectory.rest_before"] + a[prefix + "time"]))))
            target = start + np.asarray(a[prefix + "position"])
            check(np.linalg.norm(xd[k, :3] - target) < 1e-9, f"x_d passes waypoint {i + 1} at its time")
            check(np.linalg.norm(x[k, :3] - target) < 1e-3, f"the flange is within 1 mm of waypoint {i + 1}")
        # Not a line: the reference leaves the chord from start to end by centimetres.
        chord = xd[-1, :3] - start
        off = np.linalg.norm(np.cross(xd[:, :3] - start, chord / np.linalg.norm(chord)), axis=1).max()
        check(off > 0.03, f"the reference is not a straight line ({off:.3f} m off its chord)")
        check(np.degrees(abs(xd[:, 3]).max()) > 19, "the orientation reference turns about z (20 deg)")
    figures = os.path.join(tmp, "figures")
    r = run(report, out, "--out", figures)
    check(r.returncode == 0, f"lwr-report draws waypoints.h5 ({r.stderr.strip()[-300:]})")
    check(os.path.exists(os.path.join(figures, "waypoints_scene.png")), "with its scene")
    sys.path.insert(0, os.path.join(root, "analysis", "report"))
    from lwr_report.scene_figures import waypoint_positions  # noqa: E402
    with h5py.File(out, "r") as f:
        g = f["runs/waypoints"]
        drawn = waypoint_positions(g.attrs, g["x_d"][0, :3])
        check(drawn.shape == (3, 3) and np.linalg.norm(drawn[2] - g["x_d"][-1, :3]) < 1e-9,
              "the scene marks the three waypoints where the reference passes")

    bad = write(os.path.join(tmp, "bad.ini"), TEXT.replace("time = 1.8", "time = 0.5"))
    sim_refused(sim, tmp, ["--scenario", bad], "waypoint.2.time", "waypoint times out of order")
    sim_refused(sim, tmp, ["--scenario", example, "--trajectory.length", "0.5"], "trajectory.length", "a line option on a path")
    sim_refused(sim, tmp, ["--scenario", example, "--waypoint.2.position", "0.1,1.5,0"], "waypoint.2.position",
            "a waypoint out of reach")
    sim_refused(sim, tmp, ["--waypoint.position", "0.5,0,0.5"], "waypoint.position", "a waypoint on the line")
    sim_refused(sim, tmp, ["--trajectory.type", "joint", "--trajectory.q_final", "0,0,0,2.5,0,0,0"], "trajectory.q_final",
            "q_final beyond joint 4's limit")

    out = os.path.join(tmp, "joint.h5")
    r = run(sim, "--trajectory.type", "joint", "--trajectory.q_final",
            "-0.34,-1.27,0.30,0.47,-0.24,-1.72,-0.16", "--trajectory.duration", "1.5", "--obstacle.enabled", "false",
            "-o", out)
    check(r.returncode == 0, f"a joint move from the command line exits 0 ({r.stderr.strip()[-300:]})")

    lines = [ln.split("#", 1)[0].rstrip() for ln in TEXT.splitlines()]
    text = "\n".join(ln for ln in lines if ln and not ln.startswith("name")) + "\n"  # a grid names its cases
    grid = write(os.path.join(tmp, "grid.ini"), text.replace("position = 0.1, 0.55, 0",
                                                              "position = 0.1, 0.55, 0; 0.1, 0.5, 0.05"))
    out = os.path.join(tmp, "grid.h5")
    r = run(batch, "--grid", grid, "-o", out, "--quiet")
    check(r.returncode == 0, f"lwr-batch sweeps waypoint.2.position ({r.stderr.strip()[-300:]})")
    if r.returncode == 0:
        with h5py.File(out, "r") as f:
            z = sorted(float(c[2]) for c in f["parameters"]["waypoint.2.position"][()])
            check(z == [0.0, 0.05], f"two cases, one per value ({z})")
            check("waypoint.2.position" in list(f.attrs["varied_options"]), "the varied option is named")

finish("apps.paths: paths through waypoints in INI files, the command line, lwr-report and grids")
