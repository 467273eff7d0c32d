#!/usr/bin/python3
"""lwr-report: figures and tables from an lwr-sim / lwr-batch HDF5 file.

For every run: position error, orientation error, residuals with the
thresholds drawn, control torques, and contact force with the contact link
(the paper's Figs. 2-12), as PNG and PDF; one figure comparing the runs; a
scene figure like the paper's Fig. 1 (the arm's capsules and the sphere at
t = 0, at first contact and at peak force); and the summary as CSV
(summary.csv: every /summary column, floats as repr, NaN as nan).
Units: SI in the file; mm, degrees and N*m on the axes. Joints and links 1..7.

Batch files (lwr-batch: a grid_file attribute, /summary parameter columns or
more than 20 runs) also get analysis figures: the trade-off of peak contact
force against max position error (Pareto front, pareto_front.csv), heat maps
of metrics over two varied parameters, histograms of Monte-Carlo samples
(grids with a [sample] section), and for detection studies (/summary column
monitor.r_low_scale) an ROC-style figure (detection_roc.csv). Per-run figures
are drawn for at most 20 runs unless --run-figures all (or --runs).

Usage: lwr-report FILE.h5 [--out DIR] [--runs test1,test2] [--formats png,pdf]
       [--run-figures auto|all|none] [--analysis auto|on|off]
       [--heatmap METRIC:PARAM_X:PARAM_Y]... [--histograms auto|on|off]
       [--histogram-metrics m1,m2] [--roc-x auto|count|fraction]
Exit codes: 0 success, 2 bad input (missing or unreadable file, unknown run,
unknown metric or parameter).
"""
import argparse
import csv
import math
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

import batch_analysis as batch  # noqa: E402  (same directory)
import integrator_study as integrators  # noqa: E402  (same directory)

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_MODEL = os.path.normpath(os.path.join(HERE, "..", "..", "model", "lwr4_params.yaml"))
JOINT_COLORS = plt.cm.tab10(np.arange(7))
MODES = {0: "tracking", 1: "reacting", 2: "relaxed", 3: "aborted", 4: "stopped"}


def fail(message):
    print(f"lwr-report: {message}", file=sys.stderr)
    sys.exit(2)


# ---------------------------------------------------------------- kinematics
class Arm:
    """Standard-DH forward kinematics of the model file, independent of the C++ code."""

    def __init__(self, path):
        with open(path) as fh:
            p = yaml.safe_load(fh)
        self.dh = [(r["a"], r["alpha"], r["d"], r.get("theta_offset", 0.0)) for r in p["kinematics"]["dh"]]
        shapes = [s for s in p["collision_geometry"]["shapes"] if s["link"] >= 1]
        self.capsules = {s["link"]: (np.array(s["p0_dh"]), np.array(s["p1_dh"]), s["radius"]) for s in shapes}

    def frames(self, q):
        T = np.eye(4)
        out = []
        for (a, alpha, d, th0), qi in zip(self.dh, q):
            ct, st = math.cos(qi + th0), math.sin(qi + th0)
            ca, sa = math.cos(alpha), math.sin(alpha)
            A = np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])
            T = T @ A
            out.append(T.copy())
        return out

    def capsule_segments(self, q):
        segs = []
        for k, T in enumerate(self.frames(q), start=1):
            p0, p1, r = self.capsules[k]
            segs.append((k, T[:3, :3] @ p0 + T[:3, 3], T[:3, :3] @ p1 + T[:3, 3], r))
        return segs


# ------------------------------------------------------------------- figures
save = batch.save  # one figure writer for every report figure


def mark_modes(ax, t, mode):
    """Shade the reacting / relaxed / aborted intervals."""
    colors = {1: "#fff2cc", 2: "#dde8ff", 3: "#ffd9d9", 4: "#e6e6e6"}
    start = None
    for k in range(len(t) + 1):
        m = mode[k] if k < len(t) else -1
        if start is not None and (k == len(t) or m != mode[start]):
            if mode[start] in colors:
                ax.axvspan(t[start], t[min(k, len(t) - 1)], color=colors[mode[start]], lw=0, zorder=0)
            start = None
        if start is None and k < len(t) and m != 0:
            start = k


def run_figures(name, g, out, formats):
    t = g["t"][:]
    mode = g["mode"][:]
    a = g.attrs
    figs = []
    # Position error.
    fig, ax = plt.subplots(figsize=(7, 3.2))
    mark_modes(ax, t, mode)
    for i, c in enumerate("xyz"):
        ax.plot(t, 1e3 * g["e_pos"][:, i], label=f"e_{c}")
    ax.set(xlabel="t (s)", ylabel="position error (mm)", title=f"{name}: position error")
    ax.legend(ncol=3, fontsize=8)
    save(fig, out, f"{name}_position_error", formats)
    figs.append(f"{name}_position_error")
    # Orientation error.
    fig, ax = plt.subplots(figsize=(7, 3.2))
    mark_modes(ax, t, mode)
    for i, c in enumerate(["phi_1 (z)", "phi_2 (y)", "phi_3 (x)"]):
        ax.plot(t, np.degrees(g["e_ori"][:, i]), label=c)
    ax.set(xlabel="t (s)", ylabel="orientation error (deg)", title=f"{name}: orientation error (ZYX of R R0^T)")
    ax.legend(ncol=3, fontsize=8)
    save(fig, out, f"{name}_orientation_error", formats)
    figs.append(f"{name}_orientation_error")
    # Residuals with thresholds.
    fig, ax = plt.subplots(figsize=(7, 3.6))
    mark_modes(ax, t, mode)
    r = g["r"][:]
    for j in range(7):
        ax.plot(t, r[:, j], color=JOINT_COLORS[j], label=f"r_{j + 1}")
    rlow = np.atleast_1d(a.get("monitor.r_low", np.zeros(7)))
    for j in range(7):
        ax.axhline(rlow[j], color=JOINT_COLORS[j], ls=":", lw=0.8)
        ax.axhline(-rlow[j], color=JOINT_COLORS[j], ls=":", lw=0.8)
    for key, style in (("monitor.r_relax", "--"), ("monitor.r_abort", "-.")):
        v = float(a.get(key, 0.0))
        if v > 0:
            ax.axhline(v, color="k", ls=style, lw=1, label=key.split(".")[1])
            ax.axhline(-v, color="k", ls=style, lw=1)
    ax.set(xlabel="t (s)", ylabel="residual r (N m)", title=f"{name}: residuals (dotted: r_low)")
    ax.legend(ncol=5, fontsize=7)
    save(fig, out, f"{name}_residuals", formats)
    figs.append(f"{name}_residuals")
    # Control torques.
    fig, ax = plt.subplots(figsize=(7, 3.6))
    mark_modes(ax, t, mode)
    tau = g["tau"][:]
    for j in range(7):
        ax.plot(t, tau[:, j], color=JOINT_COLORS[j], label=f"tau_{j + 1}")
    ax.set(xlabel="t (s)", ylabel="torque (N m)", title=f"{name}: applied control torques")
    ax.legend(ncol=7, fontsize=7)
    save(fig, out, f"{name}_torques", formats)
    figs.append(f"{name}_torques")
    # Contact force and contact link.
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 4.2), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    f = np.linalg.norm(g["contact_force"][:], axis=2)
    for j in range(7):
        if f[:, j].max() > 0:
            ax1.plot(t, f[:, j], color=JOINT_COLORS[j], label=f"link {j + 1}")
    ax1.set(ylabel="contact force (N)", title=f"{name}: contact force")
    if f.max() > 0:
        ax1.legend(fontsize=8)
    ax2.step(t, g["contact_link"][:], where="post", color="k")
    ax2.set(xlabel="t (s)", ylabel="link", yticks=range(0, 8), ylim=(-0.5, 7.5))
    save(fig, out, f"{name}_contact_force", formats)
    figs.append(f"{name}_contact_force")
    return figs


def comparison_figure(runs, out, formats):
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for name, g in runs:
        t = g["t"][:]
        axes[0].plot(t, np.linalg.norm(g["contact_force"][:], axis=2).max(axis=1), label=name)
        axes[1].plot(t, 1e3 * np.linalg.norm(g["e_pos"][:], axis=1), label=name)
        axes[2].plot(t, np.degrees(np.linalg.norm(g["e_ori"][:], axis=1)), label=name)
    axes[0].set(ylabel="contact force (N)", title="comparison")
    axes[1].set(ylabel="|e_pos| (mm)")
    axes[2].set(ylabel="|e_ori| (deg)", xlabel="t (s)")
    axes[0].legend(fontsize=8)
    save(fig, out, "comparison", formats)


def scene_figure(name, g, arm, out, formats):
    t = g["t"][:]
    q = g["q"][:]
    f = np.linalg.norm(g["contact_force"][:], axis=2).max(axis=1)
    pen = g["penetration"][:].max(axis=1)
    ticks = [("t = 0", 0)]
    if (pen > 0).any():
        ticks.append((f"first contact, t = {t[np.argmax(pen > 0)]:.3f} s", int(np.argmax(pen > 0))))
        ticks.append((f"peak force, t = {t[np.argmax(f)]:.3f} s", int(np.argmax(f))))
    centre = np.array(g.attrs["obstacle.center"])
    radius = float(g.attrs["obstacle.radius"])
    fig = plt.figure(figsize=(4.2 * len(ticks), 4.4))
    u, v = np.mgrid[0:2 * np.pi:24j, 0:np.pi:12j]
    for i, (label, k) in enumerate(ticks):
        ax = fig.add_subplot(1, len(ticks), i + 1, projection="3d")
        for link, p0, p1, r in arm.capsule_segments(q[k]):
            ax.plot(*zip(p0, p1), color=JOINT_COLORS[link - 1], lw=max(2.0, 120 * r), solid_capstyle="round",
                    label=f"link {link}" if i == 0 else None)
        if g.attrs.get("obstacle.enabled", 1.0):
            ax.plot_surface(centre[0] + radius * np.cos(u) * np.sin(v), centre[1] + radius * np.sin(u) * np.sin(v),
                            centre[2] + radius * np.cos(v), color="tab:red", alpha=0.6)
        path = g["x_d"][:, :3]
        ax.plot(path[:, 0], path[:, 1], path[:, 2], "k--", lw=1)
        ax.set(xlim=(-0.1, 0.9), ylim=(-0.6, 0.6), zlim=(0, 1.0), xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
        ax.set_box_aspect((1.0, 1.2, 1.0))
        ax.view_init(elev=20, azim=-130)
        ax.set_title(label, fontsize=9)
    fig.legend(loc="lower center", ncol=7, fontsize=7)
    save(fig, out, f"{name}_scene", formats)


def csv_cell(v):
    """One /summary value as CSV text that reads back exactly: strings as
    UTF-8 text, integers as digits, floats as repr (shortest round-trip form,
    NaN as nan, infinities as inf/-inf)."""
    if isinstance(v, bytes):
        return v.decode("utf-8")
    if isinstance(v, str):
        return v
    if isinstance(v, (np.integer, int)):
        return str(int(v))
    return repr(float(v))


def write_summary_csv(f, out):
    if "summary" not in f:
        return False
    s = f["summary"][:]
    with open(os.path.join(out, "summary.csv"), "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(s.dtype.names)
        for row in s:
            w.writerow([csv_cell(v) for v in row])
    return True


MAX_AUTO_RUN_FIGURES = 20


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("file", help="HDF5 file written by lwr-sim or lwr-batch")
    ap.add_argument("--out", default=None, help="output directory (default: FILE without .h5, plus _figures)")
    ap.add_argument("--runs", default=None, help="comma-separated run names for the per-run figures (default: all)")
    ap.add_argument("--formats", default="png,pdf", help="figure formats (default png,pdf)")
    ap.add_argument("--model", default=DEFAULT_MODEL, help="model file for the scene figure (default: the shipped one)")
    ap.add_argument("--run-figures", default="auto", choices=["auto", "all", "none"],
                    help=f"per-run figures: auto = when at most {MAX_AUTO_RUN_FIGURES} runs are selected "
                         "(or --runs is given), all, none")
    ap.add_argument("--analysis", default="auto", choices=["auto", "on", "off"],
                    help="batch analysis figures (trade-off, heat maps, histograms, ROC): auto = for batch files")
    ap.add_argument("--heatmap", action="append", default=[], metavar="METRIC:PARAM_X:PARAM_Y",
                    help="heat map of a /summary metric over two varied parameters (repeatable; "
                         "replaces the default heat maps)")
    ap.add_argument("--histograms", default="auto", choices=["auto", "on", "off"],
                    help="histograms of metrics: auto = when the grid has a [sample] section "
                         "(or, without a grid, at least 20 runs)")
    ap.add_argument("--roc-x", default="auto", choices=["auto", "count", "fraction"],
                    help="false-alarm axis of the ROC figure: count = false alarms per run (false_alarm_count), "
                         "fraction = false_alarm_tick_fraction; auto = fraction when the file has it "
                         "(monotone in the thresholds)")
    ap.add_argument("--histogram-metrics", default=None, help="comma-separated /summary metrics for the histograms")
    args = ap.parse_args()
    if not os.path.isfile(args.file):
        fail(f"{args.file}: no such file")
    try:
        f = h5py.File(args.file, "r")
    except OSError as e:
        fail(f"{args.file}: not an HDF5 file ({e})")
    if "runs" not in f:
        fail(f"{args.file}: no /runs group (not written by lwr-sim?)")
    names = list(f["runs"].keys())
    if "summary" in f:  # /summary row order is the case order
        order = [batch.decode(x) for x in f["summary"]["name"]]
        names = [n for n in order if n in f["runs"]] + [n for n in names if n not in order]
    if args.runs:
        wanted = args.runs.split(",")
        for w in wanted:
            if w not in names:
                fail(f"--runs: no run '{w}' in {args.file}; allowed: {', '.join(names)}")
        names = wanted
    formats = [x for x in args.formats.split(",") if x]
    for fmt in formats:
        if fmt not in ("png", "pdf", "svg"):
            fail(f"--formats: '{fmt}' is not allowed; allowed: png, pdf, svg")

    data = batch.BatchData(f)
    analysis = args.analysis == "on" or (args.analysis == "auto" and (batch.is_batch(f, data) or args.heatmap))
    heatmaps = []
    for spec in args.heatmap:
        try:
            heatmaps.append(batch.check_heatmap(data, spec))
        except ValueError as e:
            fail(str(e))
    hist_metrics = batch.HISTOGRAM_METRICS
    if args.histogram_metrics:
        hist_metrics = [m for m in args.histogram_metrics.split(",") if m]
        for m in hist_metrics:
            if m not in data.metric_columns:
                fail(f"--histogram-metrics: no metric '{m}' in /summary; allowed: {', '.join(data.metric_columns)}")

    out = args.out or (os.path.splitext(args.file)[0] + "_figures")
    os.makedirs(out, exist_ok=True)
    runs = [(n, f["runs"][n]) for n in names]
    series = [(n, g) for n, g in runs if "t" in g and g["t"].shape[0] > 0]
    draw_runs = args.run_figures == "all" or (args.run_figures == "auto" and (
        args.runs is not None or len(runs) <= MAX_AUTO_RUN_FIGURES))
    drawn = 0
    if draw_runs and series:
        arm = Arm(args.model)
        for name, g in series:
            run_figures(name, g, out, formats)
            scene_figure(name, g, arm, out, formats)
            drawn += 1
        if len(series) > 1:
            comparison_figure(series, out, formats)
    elif series and args.run_figures == "auto":
        print(f"lwr-report: {len(runs)} runs: no per-run figures (--run-figures all or --runs to draw them)")
    written = []
    if analysis:
        written += batch.tradeoff_figure(data, out, formats)
        for metric, px, py in (heatmaps or batch.default_heatmaps(data)):
            written += batch.heatmap_figure(data, metric, px, py, out, formats)
        if args.histograms == "on" or (args.histograms == "auto" and batch.histograms_wanted(data)):
            written += batch.histogram_figure(data, hist_metrics, out, formats)
        written += batch.roc_figure(data, out, formats, args.roc_x)
        if integrators.is_integrator_study(f):
            written += integrators.integrator_figure(f, out, formats)
    has_csv = write_summary_csv(f, out)
    print(f"lwr-report: wrote figures for {drawn} run(s)" + (f", {len(written)} analysis figure(s)" if analysis else "")
          + (", summary.csv" if has_csv else "") + f" to {out}")
    for w in written:
        print(f"  {w}")


if __name__ == "__main__":
    main()
