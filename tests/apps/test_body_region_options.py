#!/usr/bin/python3
"""A body region in INI files (docs/options.md, "Body regions"): the example
hand_region runs with lwr-sim --scenario, carries its ISO/TS 15066 verdict
as run attributes and /summary columns, prints it in one line and is drawn
by lwr-report; a support without a region, a contact law set beside the
region's spring, the anchor's options without `anchored`, a free body on
waypoints and an unknown region are exit 2 naming the option, with no file
written."""
import os
import sys

import h5py

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, finish, ini_refused, run, temp_dir  # noqa: E402

sim, report, root = sys.argv[1:4]
examples = os.path.join(root, "experiments", "examples")
HAND = open(os.path.join(examples, "hand_region.ini"), encoding="utf-8").read()


with temp_dir() as tmp:
    out = os.path.join(tmp, "hand.h5")
    r = run(sim, "--scenario", os.path.join(examples, "hand_region.ini"), "-o", out)
    check(r.returncode == 0, f"hand_region: lwr-sim --scenario exits 0 ({r.stderr.strip()[-300:]})")
    line = [ln for ln in r.stdout.splitlines() if "ISO/TS 15066" in ln]
    check(len(line) == 1 and "hand: pass" in line[0], f"one verdict line ({line})")
    with h5py.File(out, "r") as f:
        g = f["runs/hand_region"]
        check(g.attrs["iso15066_region"] == "hand" and g.attrs["iso15066_verdict"] == "pass",
              "the verdict's run attributes")
        ratio = float(g.attrs["iso15066_force_ratio"])
        check(abs(ratio - float(g.attrs["peak_contact_force_N"]) / 280.0) < 1e-12,
              f"force ratio = F_peak / (2 x 140 N) ({ratio})")
        s = f["summary"][0]
        names = f["summary"].dtype.names
        check(all(n in names for n in ("iso15066_region", "iso15066_verdict", "iso15066_force_ratio",
                                       "iso15066_pressure_ratio", "iso15066_energy_ratio", "iso15066_speed_ratio")),
              "/summary has the iso15066 columns")
        check(s["iso15066_verdict"].decode() == "pass", "and the verdict in /summary")
        pos = g["obstacle_position"][()]
        check(abs(pos[0, 0, 2] - (0.5051 + 0.1236)) < 1e-12 and abs(pos[-1, 0, 2] - pos[0, 0, 2]) > 0.05,
              "the hand starts on its set-point and moves")
    figures = os.path.join(tmp, "figures")
    r = run(report, out, "--out", figures)
    check(r.returncode == 0, f"lwr-report draws hand.h5 ({r.stderr.strip()[-300:]})")
    check(os.path.isdir(figures) and any(n.endswith(".png") for n in os.listdir(figures)), "with figures")

    ini_refused(sim, tmp, HAND.replace("region = hand\n", ""), "obstacle.region_support", "anchored without a region")
    ini_refused(sim, tmp, HAND + "stiffness = 2e4\n", "obstacle.stiffness", "a contact law beside the region's spring")
    ini_refused(sim, tmp, HAND.replace("region_support = anchored", "region_support = clamped"),
            "obstacle.region_anchor_stiffness", "the anchor's stiffness on a clamped region")
    ini_refused(sim, tmp, HAND.replace("region_support = anchored", "region_support = free")
            .replace("region_anchor_stiffness = 500     # N/m\n", "").replace("region_anchor_damping = 35        # N*s/m\n", ""),
            "obstacle.region_support", "a free region on waypoints")
    ini_refused(sim, tmp, HAND.replace("region = hand", "region = elbow"), "obstacle.region", "an unknown region")
    r = run(sim, "--test", "1", "-o", os.path.join(tmp, "t1.h5"))
    check(r.returncode == 0 and "ISO/TS 15066" not in r.stdout, "no verdict line without a region")
    with h5py.File(os.path.join(tmp, "t1.h5"), "r") as f:
        check(f["runs/test1"].attrs["iso15066_verdict"] == "n/a", "verdict n/a without a region")

finish("apps.body_region_options: a body region in INI files, its verdict, and its bad input")
