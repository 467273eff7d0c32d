"""The interactive viewer (lwr-report --viewer, alias --html): one
self-contained HTML file, run.html, that works offline and alone. The page is
viewer_template.html with three.js (Debian's libjs-three, r111, and its
OrbitControls) and the viewer's scripts embedded when the project is built
(viewer_bundle.py; the launcher names the built page in LWR_VIEWER_PAGE); the
runs' data are embedded here.

The page shows the runs of the file (scene_data.py): the links' capsules
from the recorded link_pose, the obstacles (each its shape, at its recorded
position of every tick), the desired flange path and the flange's path so
far, each obstacle's contact force as a magenta arrow (2 mm per N), a time
slider, play, pause and playback speed, orbit and zoom with the mouse, and
four plots with a cursor: the residuals |r_j| with r_relax and r_abort over
the mode intervals (shaded in the figures' colours), the contact force, the
position error and the orientation error (the geodesic angle of R_d^T R). A
layout list shows one run, the chosen runs side by side (one pane each, one
camera) or overlaid (the others translucent on the selected one); the plots
follow the selected run and, with several runs, hold each one's force and
errors. The URL's fragment chooses the run, time, layout and runs shown
(run.html#run=test2&t=0.35&layout=side&runs=test1,test2). When the scene is
drawn the element #status reads "ready: <run> t = <t> s" and holds the
panes' camera matrices (data-camera); an error (no WebGL, a script error)
reads "error: ..." there (tests/apps/test_lwr_report_viewer.py).
"""
import json
import os

import numpy as np

from .io import ReportInputError
from .scene_data import FORCE_COLOR, SceneData, mode_color
from .style import JOINT_COLORS, MODE_SHADES
from .viewer_bundle import BundleError, bundled_template

# Run from the package without the build's launcher: three.js from here at run time.
THREE_DIR = os.environ.get("LWR_THREE_DIR", "/usr/share/javascript/three")


def page_template():
    """The page with three.js and the viewer's scripts: the one the build wrote (LWR_VIEWER_PAGE,
    set by the launcher build/bin/lwr-report), else bundled now from THREE_DIR; ReportInputError
    naming --viewer when it cannot be had."""
    built = os.environ.get("LWR_VIEWER_PAGE")
    if built:
        if not os.path.isfile(built):
            raise ReportInputError(f"--viewer: the viewer page '{built}' (LWR_VIEWER_PAGE) is missing; allowed: "
                                   "the page the build writes (cmake --build build --target lwr_viewer_page)")
        with open(built, encoding="utf-8") as fh:
            return fh.read()
    try:
        return bundled_template(THREE_DIR)
    except BundleError as e:
        raise ReportInputError(f"--viewer: {e}") from None


def rounded(a, digits):
    """Nested lists of floats rounded to `digits` decimals (NaN as None): a smaller page."""
    a = np.round(np.asarray(a, dtype=float), digits)
    return np.where(np.isfinite(a), a, None).tolist()


def hex_color(rgba):
    return "#" + "".join(f"{int(round(255 * c)):02x}" for c in rgba[:3])


def zyx_matrices(phi):
    """Rotation matrices [N, 3, 3] of ZYX angles [N, 3] (rad): Rz(phi_0) Ry(phi_1) Rx(phi_2)."""
    cz, sz, cy, sy, cx, sx = (f(phi[:, i]) for i in (0, 1, 2) for f in (np.cos, np.sin))
    return np.stack([np.stack([cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx], -1),
                     np.stack([sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx], -1),
                     np.stack([-sy, cy * sx, cy * cx], -1)], -2)


def geodesic_angle(phi, phi_d):
    """The angle (rad) of R_d^T R per row, R and R_d from ZYX angles of R R0^T (the same R0
    cancels), as the metric max_orientation_error_rad measures it (docs/schema.md)."""
    Rm, Rd = zyx_matrices(phi), zyx_matrices(phi_d)
    tr = np.einsum("nji,nji->n", Rd, Rm)  # trace of Rd^T R
    return np.arccos(np.clip((tr - 1) / 2, -1.0, 1.0))


def obstacle_payload(o):
    """One obstacle (scene_data.Obstacle) for the page: its shape, size, colour and positions
    (one position when it does not move)."""
    p = {"index": o.index, "shape": o.shape, "color": o.color}
    if o.shape in ("sphere", "capsule"):
        p["radius"] = o.radius
    if o.shape == "capsule":
        p.update(axis=rounded(o.axis, 6), length=o.length)
    elif o.shape == "box":
        p.update(half_extents=rounded(o.half_extents, 6), rotation=rounded(o.R, 6))
    elif o.shape == "plane":
        p["normal"] = rounded(o.normal, 6)
    if o.moving:
        p["positions"] = rounded(o.positions, 4)
    else:
        p["position"] = rounded(o.positions[0], 4)
    return p


def run_payload(s):
    """One run's data for the page: SI units, rounded to 0.1 mm, 0.01 N and 1e-4 N·m."""
    d = SceneData(s)
    n = len(d.t)
    contacts = [[rounded(np.concatenate(c), 4) for c in d.contacts(k)] or None for k in range(n)]
    return {
        "name": d.name, "title": s.title, "t": rounded(d.t, 6), "pose_source": d.pose_source,
        "capsules": rounded(d.capsules, 4), "radii": rounded(d.radii, 4),
        "obstacles": [obstacle_payload(o) for o in d.obstacles],
        "desired": rounded(d.desired, 4), "flange": None if d.flange is None else rounded(d.flange, 4),
        "contacts": contacts,
        "force": rounded(np.linalg.norm(d.force, axis=2).max(axis=1), 2),
        "mode": [int(m) for m in d.mode], "mode_names": list(d.mode_names),
        "e_pos_mm": rounded(1e3 * np.linalg.norm(s.g["e_pos"][:], axis=1), 3),
        "e_ori_deg": rounded(np.degrees(geodesic_angle(s.g["x"][:, 3:], s.g["x_d"][:, 3:])), 3),
        "r": rounded(d.r, 4), "thresholds": {k.split(".")[1]: v for k, v in d.thresholds.items()},
    }


def page(runs, template, source):
    """The HTML text of the viewer for the given run payloads (template: page_template())."""
    html = template
    style = {"joint_colors": [hex_color(c) for c in JOINT_COLORS], "force_color": FORCE_COLOR,
             "mode_colors": {n: mode_color(n) for r in runs for n in r["mode_names"]},
             "mode_shades": {n: MODE_SHADES.get(n) for r in runs for n in r["mode_names"]}}
    data = json.dumps({"source": source, "runs": runs, "style": style}, separators=(",", ":"), allow_nan=False)
    data = data.replace("</", "<\\/")  # no "</script>" may end the embedded script early
    for key, text in (("/*@RUN_DATA@*/", data), ("@TITLE@", os.path.basename(source))):
        if key not in html:
            raise ReportInputError(f"--viewer: the viewer page lacks {key}; allowed: a page written by "
                                   "viewer_bundle.py from viewer_template.html")
        html = html.replace(key, text, 1)
    return html


def write_viewer(series, template, out, source):
    """Writes OUT/run.html with the runs of `series` (RunSeries); returns its name."""
    html = page([run_payload(s) for s in series], template, source)
    with open(os.path.join(out, "run.html"), "w", encoding="utf-8") as fh:
        fh.write(html)
    return "run.html"
