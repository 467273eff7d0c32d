#!/usr/bin/python3
"""The README's table of the paper's three tests on every shipped robot
(README, "Other robots, other scenes"), measured with each robot's shipped
defaults (model/robots/NAME/NAME.ini; docs/options.md, "A robot's defaults").

    scripts/robots_table.py [--bin build/bin] [--out DIR] [--robots lwr4,iiwa14,panda]

Runs `lwr-sim --robot NAME -o DIR/NAME.h5` for each robot (or reuses the
file when it exists and --reuse is given) and prints one Markdown table:
per robot and test, the first contact link and time, detection delay, peak
contact force, the largest position and orientation errors, the relax,
abort and rest times and whether the task was completed. The contact link
is read from the recorded ground truth (`contact_link`), not from a verdict.
"""
import argparse
import math
import os
import subprocess
import sys

import h5py
import numpy as np


def metric(g, name):
    v = g.attrs.get(name)
    return float(v) if v is not None else math.nan


def cell(v, fmt):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(v)


def first_link(g):
    links = g["contact_link"][()]
    hit = links[links > 0]
    return int(hit[0]) if hit.size else 0


def rows(robot, path):
    out = []
    with h5py.File(path, "r") as f:
        for name in ("test1", "test2", "test3"):
            g = f["runs"][name]
            rest, abort = metric(g, "rest_time_s"), metric(g, "abort_time_s")
            out.append("| {} | {} | {} ({}) | {} | {} | {} | {} | {} | {} | {} | {} |".format(
                robot, name[-1],
                cell(metric(g, "first_contact_s"), "{:.3f}"), first_link(g),
                cell(1e3 * metric(g, "detection_delay_s"), "{:.1f}"),
                cell(metric(g, "peak_contact_force_N"), "{:.1f}"),
                cell(1e3 * metric(g, "max_position_error_m"), "{:.1f}"),
                cell(math.degrees(metric(g, "max_orientation_error_rad")), "{:.1f}"),
                cell(metric(g, "relax_time_s"), "{:.3f}"), cell(abort, "{:.3f}"),
                cell(rest, "{:.3f}"),
                "yes" if metric(g, "task_completed") == 1 else "no"))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default="build/bin")
    ap.add_argument("--out", default="results/robots")
    ap.add_argument("--robots", default="lwr4,iiwa14,panda")
    ap.add_argument("--reuse", action="store_true", help="use DIR/NAME.h5 when it exists")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    table = ["| robot | test | first contact, s (link) | detection delay, ms | peak force, N | "
             "max position error, mm | max orientation error, ° | relax, s | abort, s | at rest, s | task completed |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for robot in a.robots.split(","):
        path = os.path.join(a.out, robot + ".h5")
        if not (a.reuse and os.path.exists(path)):
            r = subprocess.run([os.path.join(a.bin, "lwr-sim"), "--robot", robot, "-o", path],
                               capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f"lwr-sim --robot {robot}: exit {r.returncode}\n{r.stderr}")
        table += rows(robot, path)
    print("\n".join(table))


if __name__ == "__main__":
    main()
