"""The claims study (lwr-batch --study claims), for lwr-report: read from the
file's /study/claims group (docs/schema.md), drawn only for files that have it.

- claims_ratios: histograms of the three test 2 / test 1 ratios over the
  compared scenes (peak contact force, max position error, max orientation
  error), on log axes, with the paper's ratios and this project's default
  scene marked, and 1 (no change) drawn;
- claims_force_vs_position: force ratio against position-error ratio, one
  point per scene, coloured by the obstacle stiffness (log scale), the marker
  naming the link of test 1's peak force; the quadrants' shares written in;
- claims_shares: the shares of scenes where relaxing cuts the force, the
  position error, both, per group (all, stiffness bands, links);
- claims_groups.csv: the `groups` table as it is in the file.
"""
import csv
import math
import os

import numpy as np

from .io import decode
from .style import plt, save

# The paper's ratios (sec. VI): peak force 27 N against 55 N; "the position
# error is reduced by a factor of 20"; the orientation error "grows five time
# bigger than before" (peak about 30 deg).
PAPER_RATIOS = {"force_ratio": 27.0 / 55.0, "position_error_ratio": 1.0 / 20.0, "orientation_error_ratio": 5.0}
RATIOS = [("force_ratio", "peak contact force"), ("position_error_ratio", "max position error"),
          ("orientation_error_ratio", "max orientation error")]
LINK_MARKERS = {1: "v", 2: "<", 3: "^", 4: "o", 5: "s", 6: "D", 7: "P"}


def is_claims_study(f):
    return "study" in f and "claims" in f["study"]


def _compared(scenes):
    return scenes["compared"] == 1


def _mark(ax, value, color, style, label):
    ax.axvline(value, color=color, ls=style, lw=1.6, label=label)


def ratios_figure(scenes, out, formats):
    sel = _compared(scenes)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    for ax, (key, label) in zip(axes, RATIOS):
        x = scenes[key][sel]
        x = x[np.isfinite(x) & (x > 0)]
        if x.size:
            lo, hi = min(x.min(), PAPER_RATIOS[key], 1.0), max(x.max(), PAPER_RATIOS[key], 1.0)
            bins = np.logspace(math.log10(lo) - 0.05, math.log10(hi) + 0.05, 30)
            ax.hist(x, bins=bins, color="#7da7d9", edgecolor="white", label=f"{x.size} scenes")
            q1, med, q3 = np.quantile(x, [0.25, 0.5, 0.75])
            ax.axvspan(q1, q3, color="#7da7d9", alpha=0.2, label=f"quartiles {q1:.3g}-{q3:.3g}")
            _mark(ax, med, "#1f4e8c", "-", f"median {med:.3g}")
        _mark(ax, PAPER_RATIOS[key], "#c0392b", "--", f"paper {PAPER_RATIOS[key]:.3g}")
        ax.axvline(1.0, color="0.4", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel(f"{label}: test 2 / test 1")
        ax.set_ylabel("scenes")
        ax.legend(fontsize=7)
    fig.suptitle("Relaxing the orientation (test 2) against the null-space reaction (test 1), per scene")
    return save(fig, out, "claims_ratios", formats, rect=(0, 0, 1, 0.95))


def _quadrant_text(ax, x, y):
    n = x.size
    for (cx, cy, xs, ys, ha, va) in ((x < 1, y < 1, 0.02, 0.02, "left", "bottom"),
                                     (x >= 1, y < 1, 0.98, 0.02, "right", "bottom"),
                                     (x < 1, y >= 1, 0.02, 0.98, "left", "top"),
                                     (x >= 1, y >= 1, 0.98, 0.98, "right", "top")):
        k = int(np.sum(cx & cy))
        ax.text(xs, ys, f"{k} of {n} ({100.0 * k / n:.0f} %)", transform=ax.transAxes, ha=ha, va=va, fontsize=8,
                bbox=dict(facecolor="white", alpha=0.7, edgecolor="none"))


def scatter_figure(scenes, out, formats):
    sel = _compared(scenes)
    x, y = scenes["position_error_ratio"][sel], scenes["force_ratio"][sel]
    k, link = scenes["stiffness_N_per_m"][sel], scenes["link"][sel]
    fig, ax = plt.subplots(figsize=(7.5, 6))
    norm = plt.matplotlib.colors.LogNorm(vmin=max(k.min(), 1e-9), vmax=k.max()) if k.size else None
    sc = None
    for l in sorted({int(v) for v in link if np.isfinite(v)}):
        m = link == l
        marker = LINK_MARKERS.get(l, "o")
        sc = ax.scatter(x[m], y[m], c=k[m], cmap="viridis", norm=norm, marker=marker, s=30, edgecolors="k",
                        linewidths=0.3)
        ax.scatter([], [], marker=marker, s=30, facecolors="0.75", edgecolors="k", linewidths=0.3,
                   label=f"link {l} hit ({int(np.sum(m))} scenes)")  # the legend's marker, without a colour
    if sc is not None:
        fig.colorbar(sc, ax=ax, label="obstacle stiffness (N/m)")
    ax.scatter([PAPER_RATIOS["position_error_ratio"]], [PAPER_RATIOS["force_ratio"]], marker="*", s=220,
               color="#c0392b", edgecolors="k", label="paper", zorder=5)
    ax.axhline(1.0, color="0.4", lw=0.8)
    ax.axvline(1.0, color="0.4", lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    if x.size:
        _quadrant_text(ax, x, y)
    ax.set_xlabel("max position error: test 2 / test 1")
    ax.set_ylabel("peak contact force: test 2 / test 1")
    ax.set_title("Below 1 on both axes: relaxing cuts the force and the position error")
    ax.legend(fontsize=7, loc="center left")
    return save(fig, out, "claims_force_vs_position", formats)


def shares_figure(groups, out, formats):
    names = [decode(g) for g in groups["group"]]
    n = groups["scenes"]
    keep = [i for i in range(len(names)) if n[i] > 0]
    labels = [f"{names[i]}\n(n = {int(n[i])})" for i in keep]
    pos = np.arange(len(keep))
    fig, ax = plt.subplots(figsize=(max(7.0, 1.1 * len(keep) + 2), 4.5))
    for j, (key, label, color) in enumerate((("share_cuts_force", "cuts the force", "#5b8fd1"),
                                             ("share_cuts_position_error", "cuts the position error", "#f0a04b"),
                                             ("share_cuts_both", "cuts both", "#5aa469"))):
        ax.bar(pos + (j - 1) * 0.27, 100.0 * groups[key][keep], width=0.27, color=color, label=label)
    ax.set_xticks(pos)
    ax.set_xticklabels(labels, fontsize=7)
    ax.set_ylabel("scenes (%)")
    ax.set_ylim(0, 105)
    ax.axhline(50, color="0.6", lw=0.6, ls=":")
    ax.set_title("Where relaxing the orientation helps (test 2 against test 1), by stiffness (N/m) and link")
    ax.legend(fontsize=8)
    return save(fig, out, "claims_shares", formats)


def write_groups_csv(groups, out):
    with open(os.path.join(out, "claims_groups.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(groups.dtype.names)
        for row in groups:
            w.writerow([decode(v) if isinstance(v, bytes) else repr(float(v)) for v in row])


def claims_figures(f, out, formats):
    g = f["study"]["claims"]
    scenes, groups = g["scenes"][()], g["groups"][()]
    written = [ratios_figure(scenes, out, formats), scatter_figure(scenes, out, formats),
               shares_figure(groups, out, formats)]
    write_groups_csv(groups, out)
    return written
