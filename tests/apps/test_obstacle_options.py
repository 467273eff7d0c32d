#!/usr/bin/python3
"""Several obstacles in INI files and on the command line (docs/options.md,
"Obstacles"): the examples moving_sphere, table and two_obstacles run with
lwr-sim --scenario and lwr-report draws them; a parameter of another shape
or motion, waypoint times out of order and a start inside obstacle 2 are
exit 2 naming the option, with no file written; [obstacle.2] lines are grid
axes of lwr-batch."""
import os
import sys

import h5py

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, finish, ini_refused, run, temp_dir, write  # noqa: E402

sim, batch, report, root = sys.argv[1:5]
examples = os.path.join(root, "experiments", "examples")

TWO = open(os.path.join(examples, "two_obstacles.ini"), encoding="utf-8").read()


with temp_dir() as tmp:
    for name in ("moving_sphere", "table", "two_obstacles"):
        out = os.path.join(tmp, name + ".h5")
        r = run(sim, "--scenario", os.path.join(examples, name + ".ini"), "-o", out)
        check(r.returncode == 0, f"{name}: lwr-sim --scenario exits 0 ({r.stderr.strip()[-300:]})")
    with h5py.File(os.path.join(tmp, "two_obstacles.h5"), "r") as f:
        g = f["runs/two_obstacles"]
        check(g.attrs["obstacle.shape"] == "box" and g.attrs["obstacle.2.shape"] == "sphere",
              "[obstacle] and [obstacle.2] reach their attributes")
        check(g.attrs["obstacle.2.enabled"] == 1 and g.attrs["obstacle.3.enabled"] == 0, "obstacle 3 stays out")
        check(g["obstacle_force"].shape[1:] == (4, 3) and g["obstacle_link"].shape[1:] == (4,),
              "per-obstacle datasets, one row per obstacle 1..4")
    figures = os.path.join(tmp, "figures")
    r = run(report, os.path.join(tmp, "two_obstacles.h5"), "--out", figures)
    check(r.returncode == 0, f"lwr-report draws two_obstacles.h5 ({r.stderr.strip()[-300:]})")
    check(os.path.isdir(figures) and any(n.endswith(".png") for n in os.listdir(figures)), "with figures")

    ini_refused(sim, tmp, TWO.replace("shape = sphere\n", "shape = plane\n").replace("radius = 0.04\n", "radius = 0.05\n"),
            "obstacle.2.radius", "a sphere's radius on a plane")
    ini_refused(sim, tmp, TWO + "\n[obstacle]\nvelocity = 0, 0.1, 0\n", "obstacle.velocity", "a velocity without motion velocity")
    ini_refused(sim, tmp, TWO.replace("waypoint_times = 0.8, 1.0, 1.3", "waypoint_times = 0.8, 1.0, 0.9"),
            "obstacle.2.waypoint_times", "waypoint times out of order")
    ini_refused(sim, tmp, TWO.replace("center = 0.4886, -0.1553, 0.3439", "center = 0.4884, -0.3439, 0.3384"),
            "obstacle.2.center", "a start inside obstacle 2")
    r = run(sim, "--scenario", os.path.join(examples, "table.ini"), "--obstacle.3.shape", "cube", "-o",
            os.path.join(tmp, "x.h5"))
    check(r.returncode == 2 and "obstacle.3.shape" in r.stderr, f"a shape that is none: exit 2 ({r.stderr.strip()})")

    lines = [ln.split("#", 1)[0].rstrip() for ln in TWO.splitlines()]
    text = "\n".join(ln for ln in lines if ln and not ln.startswith("name")) + "\n"  # a grid names its cases
    grid = write(os.path.join(tmp, "grid.ini"), text.replace(
        "center = 0.4886, -0.1553, 0.3439", "center = 0.4886, -0.1553, 0.3439; 0.4886, -0.1553, 0.36"))
    out = os.path.join(tmp, "grid.h5")
    r = run(batch, "--grid", grid, "-o", out, "--quiet")
    check(r.returncode == 0, f"lwr-batch sweeps obstacle.2.center ({r.stderr.strip()[-300:]})")
    if r.returncode == 0:
        with h5py.File(out, "r") as f:
            # a batch file keeps each case's parameters as a row of /parameters (docs/schema.md)
            z = sorted(float(c[2]) for c in f["parameters"]["obstacle.2.center"][()])
            check(z == [0.3439, 0.36], f"two cases, one per value ({z})")
            check("obstacle.2.center" in list(f.attrs["varied_options"]), "the varied option is named")

finish("apps.obstacle_options: several obstacles in INI files, the command line and grids")
