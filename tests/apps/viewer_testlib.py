"""Helpers of the viewer's tests (test_lwr_report_viewer*.py): the page loaded in headless
Chromium with software WebGL, its #status and camera matrices read from the DOM, screenshots,
points of the model projected with the page's camera, and colour tests of pixels.

The camera is the page's (window.lwrViewer.panes, mirrored in #status's data-camera): for each
pane its run, its rectangle in page pixels and three.js's view and projection matrices
(column-major). What is projected comes from the file (link_pose), never from the page."""
import html
import json
import re
import shutil
import subprocess

import matplotlib.image
import numpy as np

BROWSER = shutil.which("chromium-headless-shell") or shutil.which("chromium")
FLAGS = ["--headless", "--no-sandbox", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--virtual-time-budget=8000", "--window-size=1000,800", "--hide-scrollbars"]
# The arm's colours: link j is matplotlib's tab10 colour j - 1 (style.py JOINT_COLORS), lit by white lights.
LINK_RGB = np.array([[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189],
                     [140, 86, 75], [227, 119, 194]], dtype=float)
# Obstacles 1..4 (scene_data.py OBSTACLE_COLORS).
OBSTACLE_RGB = np.array([[214, 39, 40], [188, 189, 34], [23, 190, 207], [127, 127, 127]], dtype=float)


def browse(url, *args):
    return subprocess.run([BROWSER, *FLAGS, *args, url], capture_output=True, text=True, errors="replace",
                          timeout=180)


def status(page, fragment):
    """(text, warnings, panes) of the page's #status after it ran; panes: the camera of each pane."""
    out = browse(f"file://{page}#{fragment}", "--dump-dom").stdout
    m = re.search(r'<div id="status"([^>]*)>([^<]*)</div>', out)
    if not m:
        return None, None, []
    warn = re.search(r'data-warnings="([^"]*)"', m.group(1))
    cam = re.search(r'data-camera="([^"]*)"', m.group(1))
    panes = json.loads(html.unescape(cam.group(1))) if cam else []
    return m.group(2), html.unescape(warn.group(1)) if warn else "", panes


def screenshot(page, fragment, path):
    """RGB pixels [800, 1000, 3] (0..255) of the page."""
    browse(f"file://{page}#{fragment}", f"--screenshot={path}")
    return (matplotlib.image.imread(path)[:, :, :3] * 255).round().astype(int)


def project(pane, p):
    """Page pixel (column, row) of world point p (m) through the pane's camera, and whether it
    lies in front of the camera and inside the pane."""
    V = np.array(pane["view"], dtype=float).reshape(4, 4).T  # three.js elements are column-major
    P = np.array(pane["projection"], dtype=float).reshape(4, 4).T
    clip = P @ V @ np.append(np.asarray(p, dtype=float), 1.0)
    ndc = clip[:3] / clip[3]
    x, y, w, h = pane["rect"]
    col, row = x + (ndc[0] + 1) / 2 * w, y + (1 - ndc[1]) / 2 * h
    return (col, row), bool(clip[3] > 0 and x <= col < x + w and y <= row < y + h)


def neighbourhood(img, at, half=2):
    """The (2 half + 1)^2 pixels around page pixel `at`, [n, 3]."""
    c, r = int(round(at[0])), int(round(at[1]))
    return img[max(r - half, 0):r + half + 1, max(c - half, 0):c + half + 1].reshape(-1, 3)


def matches(pixels, palette, min_cos=0.995):
    """Per pixel: a lit (or shaded) colour of `palette`: its RGB direction within arccos(min_cos)
    of one of the palette's (white light scales the channels alike) and saturated, unlike the
    white background, the grey grid and the black paths."""
    p = pixels.astype(float)
    norm = np.linalg.norm(p, axis=1) * np.linalg.norm(palette, axis=1)[:, None]
    cos = (palette @ p.T) / np.maximum(norm, 1e-9)
    saturation = (p.max(axis=1) - p.min(axis=1)) / np.maximum(p.max(axis=1), 1.0)
    return (cos.max(axis=0) >= min_cos) & (saturation > 0.2) & (p.max(axis=1) > 30)


def background(pixels):
    """Per pixel: the white background or the grey grid (unsaturated and light)."""
    p = pixels.astype(float)
    return (p.max(axis=1) - p.min(axis=1) < 12) & (p.min(axis=1) > 180)


def quaternion_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def flange(link_pose_k, flange_d):
    """The flange at one tick from link 7's recorded pose: its frame moved flange_d along its z
    (docs/schema.md, link_pose)."""
    return link_pose_k[6, :3] + quaternion_matrix(link_pose_k[6, 3:]) @ np.array([0.0, 0.0, flange_d])
