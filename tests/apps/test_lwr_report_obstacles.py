#!/usr/bin/python3
"""The obstacles of the shipped examples in lwr-report's viewer and animation:
experiments/examples/two_obstacles.ini (a box and a sphere that moves along
waypoints), table.ini (a box) and moving_sphere.ini (a sphere at constant
velocity), each run with lwr-sim.

- viewer (--viewer): the page holds every enabled obstacle with its shape and
  size (the run's attributes), a fixed one with one position, a moving one with
  its recorded obstacle_position at every tick (to its 0.1 mm rounding); the
  moving sphere's positions are also the closed form of its motion, centre +
  velocity (t - start_time) from start_time on; each page draws without errors
  or warnings; seen from above (view=top), the page's camera projects the moving
  sphere's recorded centre onto its red at two times, and the pixel there
  changes between them; obstacle 2 of two_obstacles (olive) is on its pixel;
- animation (animation.py's frames, drawn here with and without each obstacle's
  artists): an obstacle changes pixels around its recorded position projected
  with the frame's own 3-D axes (the box and both spheres), and the moving
  sphere's pixels move with its recorded position: their centroid follows its
  projection between two frames.
Skipped (exit 77) without a Chromium for the viewer part.

Usage: test_lwr_report_obstacles.py LWR-SIM LWR-REPORT SOURCE-DIR"""
import json
import os
import sys

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, finish, run, temp_dir  # noqa: E402
from viewer_testlib import BROWSER, neighbourhood, project, screenshot, status  # noqa: E402

sim, report, src = sys.argv[1], sys.argv[2], sys.argv[3]
sys.path.insert(0, os.path.join(src, "analysis", "report"))
from lwr_report import animation  # noqa: E402
from lwr_report.io import RunView, open_file  # noqa: E402
from lwr_report.run_figures import RunSeries  # noqa: E402
from lwr_report.scene_data import SceneData  # noqa: E402
from mpl_toolkits.mplot3d import proj3d  # noqa: E402

EXAMPLES = {"two_obstacles": [(1, "box"), (2, "sphere")], "table": [(1, "box")], "moving_sphere": [(1, "sphere")]}


def page_data(page):
    with open(page, encoding="utf-8") as fh:
        text = fh.read()
    start = text.index("const DATA = ") + len("const DATA = ")
    return json.JSONDecoder().raw_decode(text[start:])[0]["runs"][0]


def payload_checks(name, rd, g):
    a, pos = g.attrs, g["obstacle_position"][:]
    got = [(o["index"], o["shape"]) for o in rd["obstacles"]]
    check(got == EXAMPLES[name], f"{name}: obstacles {got}; expected {EXAMPLES[name]}")
    for o in rd["obstacles"]:
        prefix = "obstacle." if o["index"] == 1 else f"obstacle.{o['index']}."
        if o["shape"] == "sphere":
            check(o["radius"] == float(a[prefix + "radius"]), f"{name}: obstacle {o['index']} radius {o['radius']}")
        if o["shape"] == "box":
            check(np.allclose(o["half_extents"], a[prefix + "half_extents"]) and np.allclose(o["rotation"], np.eye(3)),
                  f"{name}: obstacle {o['index']} half extents {o['half_extents']}, rotation {o['rotation']}")
        moving = bool((pos[:, o["index"] - 1] != pos[0, o["index"] - 1]).any())
        shown = np.array(o["positions"] if moving else [o.get("position")] * len(pos), dtype=float)
        check(("positions" in o) == moving and np.abs(shown - pos[:, o["index"] - 1]).max() <= 5.1e-5,
              f"{name}: obstacle {o['index']} (moving: {moving}) at its recorded positions")
    return pos


def closed_form_motion(g, pos):
    """The moving sphere: centre + velocity (t - start_time) from start_time (docs/options.md)."""
    a, t = g.attrs, g["t"][:]
    expected = np.asarray(a["obstacle.center"]) + np.outer(np.maximum(t - float(a["obstacle.start_time"]), 0.0),
                                                           np.asarray(a["obstacle.velocity"]))
    err = float(np.abs(pos[:, 0] - expected).max())
    check(err < 1e-9, f"moving_sphere: obstacle_position is centre + v (t - start): max error {err:.2e} m")


def reddish(p):
    return (p[:, 0] > p[:, 1] + 80) & (p[:, 0] > p[:, 2] + 80)


def olive(p):
    return (np.minimum(p[:, 0], p[:, 1]) > p[:, 2] + 80) & (np.abs(p[:, 0] - p[:, 1]) < 40)


def viewer_pixels(tmp, page, name, g, pos):
    t = g["t"][:]
    ticks = [int(np.argmin(np.abs(t - time))) for time in (0.0, 0.6)]
    shots = []
    for k in ticks:
        fragment = f"t={t[k]}&view=top"
        text, warnings, panes = status(page, fragment)
        check(text == f"ready: {name} t = {t[k]:.3f} s" and warnings == "" and len(panes) == 1,
              f"{name} #{fragment}: status '{text}', warnings '{warnings}'")
        shots.append((screenshot(page, fragment, os.path.join(tmp, f"{name}_{k}.png")), panes[0] if panes else None, k))
    if not all(p for _, p, _ in shots):
        return
    if name == "moving_sphere":
        (img0, pane0, k0), (img1, pane1, k1) = shots
        at0, in0 = project(pane0, pos[k0, 0])
        at1, in1 = project(pane1, pos[k1, 0])
        red0, red1 = reddish(neighbourhood(img0, at0)).mean(), reddish(neighbourhood(img1, at1)).mean()
        changed = np.abs(neighbourhood(img0, at0) - neighbourhood(img1, at0)).max(axis=1) > 60
        check(in0 and in1 and red0 >= 0.6 and red1 >= 0.6 and changed.mean() >= 0.6,
              f"moving_sphere from above: its centre on red at t = {t[k0]:.2f} s ({100 * red0:.0f} %) and "
              f"t = {t[k1]:.2f} s ({100 * red1:.0f} %); changed where it was: {100 * changed.mean():.0f} %")
    if name == "two_obstacles":
        img, pane, k = shots[0]
        at, inside = project(pane, pos[k, 1])
        share = olive(neighbourhood(img, at)).mean()
        check(inside and share >= 0.6, f"two_obstacles from above: obstacle 2 olive at its centre: {100 * share:.0f} %")


def projected(frame, p):
    """Pixel (column, row) of world point p in the animation's frame (its own 3-D axes)."""
    x, y, _ = proj3d.proj_transform(p[0], p[1], p[2], frame.ax.get_proj())
    disp = frame.ax.transData.transform((x, y))
    return disp[0], animation.HEIGHT - disp[1]


def obstacle_mask(frame, k, index):
    """Pixels obstacle `index`'s artists change in the frame of tick k (drawn with and without them)."""
    full = frame.draw(k).astype(int)
    entry = next(e for e in frame.obstacles if e[0].index == index)
    for art in entry[1]:
        art.set_visible(False)
    frame.fig.canvas.draw()
    bare = np.asarray(frame.fig.canvas.buffer_rgba())[:, :, :3].astype(int)
    for art in entry[1]:
        art.set_visible(True)
    return np.abs(full - bare).max(axis=2) > 30


def animation_checks(h5, name):
    f = open_file(h5)
    d = SceneData(RunSeries(h5, name, RunView(f, name)))
    frame = animation.Frame(d)
    try:
        n = len(d.t)
        for o in d.obstacles:
            k = n // 3
            mask = obstacle_mask(frame, k, o.index)
            col, row = projected(frame, o.positions[k])
            rows, cols = np.nonzero(mask)
            near = np.hypot(cols - col, rows - row) < 40 if len(rows) else np.array([False])
            check(mask.sum() > 50 and near.mean() > 0.5, f"{name} animation: obstacle {o.index} ({o.shape}) "
                  f"changes {mask.sum()} pixels, {100 * near.mean():.0f} % within 40 px of its position")
        if name == "moving_sphere":
            moved = []
            for k in (0, int(np.argmin(np.abs(d.t - 0.6)))):
                rows, cols = np.nonzero(obstacle_mask(frame, k, 1))
                moved.append((cols.mean(), rows.mean(), *projected(frame, d.obstacles[0].positions[k])))
            (c0, r0, p0c, p0r), (c1, r1, p1c, p1r) = moved
            err = np.hypot((c1 - c0) - (p1c - p0c), (r1 - r0) - (p1r - p0r))
            check(np.hypot(p1c - p0c, p1r - p0r) > 20 and err < 6,
                  f"moving_sphere animation: its pixels moved ({c1 - c0:.1f}, {r1 - r0:.1f}) px, its recorded "
                  f"position ({p1c - p0c:.1f}, {p1r - p0r:.1f}) px")
    finally:
        frame.close()
        f.close()


with temp_dir() as tmp:
    for name in EXAMPLES:
        h5 = os.path.join(tmp, f"{name}.h5")
        r = run(sim, "--scenario", os.path.join(src, "experiments", "examples", f"{name}.ini"), "-o", h5)
        if not check(r.returncode == 0, f"lwr-sim {name}: exit {r.returncode}: {r.stderr}"):
            continue
        with h5py.File(h5, "r") as f:
            g = f["runs"][name]
            pos = g["obstacle_position"][:]
            if name == "moving_sphere":
                closed_form_motion(g, pos)
            if BROWSER is not None:
                out = os.path.join(tmp, f"{name}_fig")
                r = run(report, h5, "--out", out, "--run-figures", "none", "--viewer")
                if check(r.returncode == 0, f"lwr-report {name} --viewer: exit {r.returncode}: {r.stderr}"):
                    page = os.path.join(out, "run.html")
                    payload_checks(name, page_data(page), g)
                    viewer_pixels(tmp, page, name, g, pos)
        animation_checks(h5, name)
    if BROWSER is None:
        finish("the animation's obstacles checked; the viewer part not (no headless Chromium)")

finish("the examples' obstacles: in the viewer with their shapes at their recorded positions, drawn where the "
       "camera puts them; in the animation where its axes put them, the moving sphere moving")
