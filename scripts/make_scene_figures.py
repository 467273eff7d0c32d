#!/usr/bin/python3
"""Re-makes the README's figures of the scene examples (README, "Other robots, other scenes").

Runs each example of experiments/examples/ with lwr-sim, draws it with lwr-report (PNG only) and
copies one figure per example into docs/figures/; then prints the numbers the README quotes next to
it, read from the run's file (the physics itself is asserted by
tests/experiments/sim/test_obstacle_examples.cpp, not here):

  moving_sphere.ini   docs/figures/moving_sphere_residuals.png      contact onset, detection delay, impacts
  table.ini           docs/figures/table_contact_force.png          the table's normal force at rest
  two_obstacles.ini   docs/figures/two_obstacles_contact_force.png  ticks on which both obstacles push
  hand_region.ini     docs/figures/hand_region_contact_force.png    the hand's peak force and ISO/TS 15066 verdict
  waypoints.ini       docs/figures/waypoints_scene.png              the flange at each waypoint, tracking errors

Usage (from the source tree, after the build):
  scripts/make_scene_figures.py [--build build] [--out docs/figures]
About 45 s of CPU (five runs of 1.3-2.4 s simulated and their figures).
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

SOURCE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES = (("moving_sphere", "residuals"), ("table", "contact_force"), ("two_obstacles", "contact_force"),
            ("hand_region", "contact_force"), ("waypoints", "scene"))


def events(g, kind, link=None):
    ev = g["events"][()]
    return [e for e in ev if e["kind"].decode() == kind and (link is None or e["index"] == link)]


def detection_tick(g):
    """The first tick the monitor leaves tracking (mode 0)."""
    mode = g["mode"][()]
    moved = np.nonzero(mode != 0)[0]
    return int(moved[0]) if len(moved) else None


def moving_sphere_numbers(g):
    onsets = events(g, "contact_onset", 4)
    t = g["t"][()]
    k = detection_tick(g)
    reacting = [e["t"] for e in events(g, "mode_reacting")]
    delays = ["%.1f" % (1e3 * min(r for r in reacting if r >= o["t"]) - 1e3 * o["t"]) for o in onsets]
    return ("contact onset on link 4 at %.4f s, detection at %.4f s (%.2f ms later); %d impacts, peaks %s N, "
            "each detected %s ms after its onset"
            % (onsets[0]["t"], t[k], 1e3 * (t[k] - onsets[0]["t"]), len(onsets),
               ", ".join("%.1f" % p["value"] for p in events(g, "contact_peak", 4)), ", ".join(delays)))


def table_numbers(g):
    F = g["obstacle_force"][-1, 0]
    qd = np.abs(g["qd"][-1]).max()
    first = events(g, "contact_onset", 7)[0]
    return ("the push detected at %.3f s; first contact (link 7) at %.4f s, peak %.1f N; at rest (t = %.2f s, "
            "max |qd| = %.1e rad/s) the table's force (%.3g, %.3g, %.6f) N"
            % (g["t"][detection_tick(g)], first["t"], g.attrs["peak_contact_force_N"], g["t"][-1], qd,
               F[0], F[1], F[2]))


def two_obstacles_numbers(g):
    F = g["obstacle_force"][()]
    table, hand = np.linalg.norm(F[:, 0], axis=1), np.linalg.norm(F[:, 1], axis=1)
    both = np.nonzero((table > 1.0) & (hand > 1.0))[0]
    t = g["t"][()]
    k = int(np.argmax(hand))
    return ("both push on %d ticks (%.3f-%.3f s); the sphere's peak %.1f N on link %d at %.3f s, the table's "
            "force then %.1f N; at the end the table carries %.3f N"
            % (len(both), t[both[0]], t[both[-1]], hand[k], g["obstacle_link"][k, 1], t[k], table[k], table[-1]))


def hand_region_numbers(g):
    a = g.attrs
    onset = events(g, "contact_onset")[0]
    return ("first contact on link %d at %.3f s, normal speed %.2f m/s; peak %.1f N; ISO/TS 15066 %s (%s): force %.2f, "
            "pressure %.2f, energy %.2f, speed %.2f (%.2f with the arm's effective mass)"
            % (onset["index"], onset["t"], a["impact_speed_normal_m_per_s"], a["iso15066_peak_force_N"],
               a["iso15066_verdict"], a["iso15066_region"], a["iso15066_force_ratio"], a["iso15066_pressure_ratio"],
               a["iso15066_energy_ratio"], a["iso15066_speed_ratio"], a["iso15066_speed_ratio_effective_mass"]))


def waypoints_numbers(g):
    e_pos, e_ori = np.linalg.norm(g["e_pos"][()], axis=1), np.linalg.norm(g["e_ori"][()], axis=1)
    return ("worst tracking error %.3f mm and %.3f deg over the run; top reference speed %.2f m/s"
            % (1e3 * e_pos.max(), np.degrees(e_ori.max()),
               np.linalg.norm(np.diff(g["x_d"][:, :3], axis=0), axis=1).max() / np.diff(g["t"][()]).min()))


NUMBERS = {"moving_sphere": moving_sphere_numbers, "table": table_numbers, "two_obstacles": two_obstacles_numbers,
           "hand_region": hand_region_numbers, "waypoints": waypoints_numbers}


def run(*args):
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("%s failed (exit %d):\n%s" % (" ".join(map(str, args)), r.returncode, r.stderr))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(SOURCE, "build"), help="the build folder (bin/lwr-sim, ...)")
    ap.add_argument("--out", default=os.path.join(SOURCE, "docs", "figures"), help="where the figures go")
    a = ap.parse_args()
    sim, report = os.path.join(a.build, "bin", "lwr-sim"), os.path.join(a.build, "bin", "lwr-report")
    for p in (sim, report):
        if not os.access(p, os.X_OK):
            sys.exit("%s: not found; build the project first (or give --build)" % p)
    os.makedirs(a.out, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="scene_figures_") as tmp:
        for name, figure in EXAMPLES:
            h5 = os.path.join(tmp, name + ".h5")
            run(sim, "--scenario", os.path.join(SOURCE, "experiments", "examples", name + ".ini"), "-o", h5)
            run(report, h5, "--formats", "png", "--out", os.path.join(tmp, name))
            target = os.path.join(a.out, "%s_%s.png" % (name, figure))
            shutil.copyfile(os.path.join(tmp, name, "%s_%s.png" % (name, figure)), target)
            with h5py.File(h5, "r") as f:
                print("%s: %s\n  wrote %s" % (name, NUMBERS[name](f["runs"][name]), os.path.relpath(target)))


if __name__ == "__main__":
    main()
