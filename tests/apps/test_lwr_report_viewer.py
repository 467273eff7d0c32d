#!/usr/bin/python3
"""lwr-report --viewer on real lwr-sim runs (the paper's three tests), loaded in
headless Chromium with software WebGL (SwiftShader):

- run.html is one file that needs nothing else: no script, style or image is
  loaded from elsewhere (no src= or href= attributes); it is written with
  LWR_THREE_DIR naming a folder that does not exist (three.js comes from the
  page the build bundled, not from /usr/share/javascript at run time); --html
  writes the same bytes as --viewer; a missing built page (LWR_VIEWER_PAGE) is
  exit 2 naming --viewer, with no output folder;
- the embedded data of the error plots reach the run's metrics
  max_position_error_m and max_orientation_error_rad (the C++ metrics);
- the page draws without errors: #status reads "ready: <run> t = <time> s" for
  the run and time of the URL's fragment, with no script error and no console
  warning, in the three layouts (one run, side by side, overlaid);
- the pixel test: the flange at a tick, from the recorded link_pose (link 7's
  frame moved along its z by the model file's flange_d_along_z7; equal to the
  recorded x), projected with the page's own camera matrices, lands on pixels
  of the arm's colours, not the background: test 3 at t = 0 and at its end, and
  test 2 at t = 0 and at its peak force; where the flange was at t = 0 the
  screenshot at test 3's end shows no arm (it moved away);
- side by side: one pane per run, each run's flange in its own pane on the arm;
  overlaid: test 3's flange at its end lands on its translucent ghost (not the
  background) on test 2's scene, test 2's on test 2's arm;
- the magenta force arrow at test 2's peak force only.
The build's bundler (viewer_bundle.py) without three.js is exit 1 naming the
missing file and LWR_THREE_DIR, writing nothing. The rest is skipped (exit
77) without a Chromium (Debian's chromium-headless-shell or chromium).

Usage: test_lwr_report_viewer.py LWR-SIM LWR-REPORT SOURCE-DIR"""
import json
import os
import re
import sys

import h5py
import numpy as np
import yaml

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, failures, finish, run, temp_dir  # noqa: E402
from viewer_testlib import (BROWSER, LINK_RGB, background, flange, matches, neighbourhood, project,  # noqa: E402
                            screenshot, status)

sim, report, src = sys.argv[1], sys.argv[2], sys.argv[3]
with temp_dir() as tmp:  # the build's bundler without three.js: exit 1 naming the file, nothing written
    bundler = os.path.join(src, "analysis", "report", "lwr_report", "viewer_bundle.py")
    r = run("/usr/bin/python3", "-B", bundler, os.path.join(tmp, "no-three"), os.path.join(tmp, "page.html"))
    check(r.returncode == 1 and "no-three/three.min.js' not found" in r.stderr and "LWR_THREE_DIR" in r.stderr,
          f"viewer_bundle.py without three.js: exit {r.returncode}, {r.stderr.strip()}")
    check(not os.listdir(tmp), f"viewer_bundle.py without three.js: wrote {os.listdir(tmp)}")
if BROWSER is None:
    if failures:
        finish("")
    print("SKIP: no headless Chromium (scripts/setup.sh installs Debian's chromium-headless-shell)")
    sys.exit(77)
with open(os.path.join(src, "model", "lwr4_params.yaml"), encoding="utf-8") as fh:
    FLANGE_D = float(yaml.safe_load(fh)["kinematics"]["flange_d_along_z7"])


def magenta(p):
    return int(((p[:, :, 0] > 190) & (p[:, :, 1] < 100) & (p[:, :, 2] > 190)).sum())


def page_checks(page, h5):
    with open(page, encoding="utf-8") as fh:
        text = fh.read()
    check(not re.search(r"<(script|link|img)[^>]*\s(src|href)=", text), "run.html loads no other file")
    check("REVISION" in text and "OrbitControls" in text, "three.js and OrbitControls embedded")
    start = text.index("const DATA = ") + len("const DATA = ")
    data = json.JSONDecoder().raw_decode(text[start:])[0]
    check([r["name"] for r in data["runs"]] == ["test1", "test2", "test3"], "the three runs embedded")
    with h5py.File(h5, "r") as f:
        for rd in data["runs"]:  # the error plots against the C++ metrics (rounded to 1e-3 mm, deg)
            a = f["runs"][rd["name"]].attrs
            check(abs(max(rd["e_pos_mm"]) - 1e3 * a["max_position_error_m"]) < 1e-3,
                  f"{rd['name']}: max |e_pos| {max(rd['e_pos_mm'])} mm, metric {1e3 * a['max_position_error_m']}")
            check(abs(max(rd["e_ori_deg"]) - np.degrees(a["max_orientation_error_rad"])) < 1e-3,
                  f"{rd['name']}: max orientation error {max(rd['e_ori_deg'])} deg, metric "
                  f"{np.degrees(a['max_orientation_error_rad'])}")


def loaded(page, fragment, run_name, time, n_panes):
    """Checks the status of the page at `fragment`; returns its panes' cameras."""
    text, warnings, panes = status(page, fragment)
    check(text == f"ready: {run_name} t = {time:.3f} s", f"#{fragment}: status '{text}'")
    check(warnings == "", f"#{fragment}: console warnings '{warnings}'")
    check(len(panes) == n_panes, f"#{fragment}: {len(panes)} panes; expected {n_panes}")
    return panes


def on_arm(img, pane, p, what, palette=LINK_RGB, share=0.5, **kw):
    """Checks that world point p projects into the pane onto pixels of `palette`; returns the pixel."""
    at, inside = project(pane, p)
    nb = neighbourhood(img, at)
    hit = float(matches(nb, palette, **kw).mean())
    check(inside and hit >= share, f"{what}: pixel ({at[0]:.0f}, {at[1]:.0f}) in the pane: {inside}, "
          f"{100 * hit:.0f} % of its 5x5 neighbourhood the arm's colours: {nb[::6].tolist()}")
    return at


with temp_dir() as tmp:
    h5 = os.path.join(tmp, "paper.h5")
    r = run(sim, "-o", h5)
    check(r.returncode == 0, f"lwr-sim: exit {r.returncode}: {r.stderr}")
    with h5py.File(h5, "r") as f:
        runs = {n: {k: f["runs"][n][k][:] for k in ("t", "link_pose", "x", "contact_force")} for n in f["runs"]}
    for n, d in runs.items():
        fl = np.array([flange(p, FLANGE_D) for p in d["link_pose"]])
        check(np.abs(fl - d["x"][:, :3]).max() < 1e-9, f"{n}: flange from link_pose is the recorded x")
        d["flange"], d["force"] = fl, np.linalg.norm(d["contact_force"], axis=2).max(axis=1)
    t2, t3 = runs["test2"], runs["test3"]
    k_peak, k_end = int(np.argmax(t2["force"])), len(t3["t"]) - 1
    os.environ["LWR_THREE_DIR"] = os.path.join(tmp, "no-three")  # the built page must not need it
    out = os.path.join(tmp, "fig")
    r = run(report, h5, "--out", out, "--run-figures", "none", "--viewer")
    check(r.returncode == 0, f"lwr-report --viewer: exit {r.returncode}: {r.stderr}")
    r = run(report, h5, "--out", os.path.join(tmp, "alias"), "--run-figures", "none", "--html")
    check(r.returncode == 0, f"lwr-report --html: exit {r.returncode}: {r.stderr}")
    page = os.path.join(out, "run.html")
    if check(os.path.isfile(page), "run.html written"):
        with open(page, "rb") as a, open(os.path.join(tmp, "alias", "run.html"), "rb") as b:
            check(a.read() == b.read(), "--html writes the page --viewer writes")
        page_checks(page, h5)
        os.environ["LWR_VIEWER_PAGE"] = os.path.join(tmp, "nosuch.html")
        r = run(report, h5, "--out", os.path.join(tmp, "bad"), "--run-figures", "none", "--viewer")
        check(r.returncode == 2 and r.stderr.startswith("lwr-report: --viewer:") and "nosuch.html" in r.stderr,
              f"a missing viewer page: exit {r.returncode}, {r.stderr.strip()}")
        check(not os.path.exists(os.path.join(tmp, "bad")), "a missing viewer page: no output folder")
        del os.environ["LWR_VIEWER_PAGE"]

        # One run: the flange where the model puts it, at two times of test 3 and of test 2.
        shots = {}
        for name, k in (("test3", 0), ("test3", k_end), ("test2", 0), ("test2", k_peak)):
            time = float(runs[name]["t"][k])
            fragment = f"run={name}&t={time}"
            panes = loaded(page, fragment, name, time, 1)
            img = screenshot(page, fragment, os.path.join(tmp, f"{name}_{k}.png"))
            shots[name, k] = (img, panes)
            if panes:
                on_arm(img, panes[0], runs[name]["flange"][k], f"{name} at t = {time:.3f} s: the flange")
        (img0, panes0), (img1, _) = shots["test3", 0], shots["test3", k_end]
        if panes0:
            at0, _ = project(panes0[0], t3["flange"][0])
            at1, _ = project(panes0[0], t3["flange"][k_end])
            moved = float(np.hypot(at1[0] - at0[0], at1[1] - at0[1]))
            left = float(matches(neighbourhood(img1, at0), LINK_RGB).mean())
            check(moved > 40 and left == 0.0, f"test 3: the flange moved {moved:.0f} pixels; where it was at t = 0 "
                  f"the end's screenshot has {100 * left:.0f} % arm pixels")
        view = lambda img: img[40:480]  # noqa: E731  (the 3-D canvas)
        start, peak = view(shots["test2", 0][0]), view(shots["test2", k_peak][0])
        check(magenta(peak) > 20 and magenta(start) == 0,
              f"force arrow: {magenta(peak)} magenta pixels at the peak, {magenta(start)} at t = 0")

        # Side by side: a pane per run, each run's flange in its own pane.
        time = 0.6
        fragment = f"run=test2&t={time}&layout=side"
        panes = loaded(page, fragment, "test2", time, 3)
        img = screenshot(page, fragment, os.path.join(tmp, "side.png"))
        check([p["run"] for p in panes] == ["test1", "test2", "test3"], f"side by side: panes {panes}")
        for pane in panes:
            d = runs[pane["run"]]
            k = int(np.argmin(np.abs(d["t"] - time)))
            on_arm(img, pane, d["flange"][k], f"side by side, {pane['run']} at t = {time}: the flange")
        # Overlaid on test 2: test 3 as a ghost (translucent: a paler colour, not the background).
        fragment = f"run=test2&t={t3['t'][k_end]}&layout=overlay&runs=test2,test3"
        panes = loaded(page, fragment, "test2", float(t2["t"][-1]), 1)
        img = screenshot(page, fragment, os.path.join(tmp, "overlay.png"))
        if panes:
            on_arm(img, panes[0], t2["flange"][-1], "overlaid: test 2's flange")
            at, _ = project(panes[0], t3["flange"][k_end])
            nb = neighbourhood(img, at)
            ghost = float((~background(nb)).mean())
            check(ghost >= 0.6, f"overlaid: test 3's ghost at its flange ({at[0]:.0f}, {at[1]:.0f}): "
                  f"{100 * ghost:.0f} % not background: {nb[::6].tolist()}")

finish(f"lwr-report --viewer: drawn in {os.path.basename(BROWSER)} without errors, the flange where the model "
       "puts it in every layout, the arrow at the peak")
