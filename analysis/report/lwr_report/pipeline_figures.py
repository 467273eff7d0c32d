"""The pipeline study (lwr-batch --study pipeline), for lwr-report: read from
the file's /study/pipeline group and /summary (docs/schema.md), drawn only for
files that have the group.

- pipeline_confusion: one panel per noise level, cases by true link (rows,
  the most frequent true link over a case's scored ticks) and isolated link
  (columns 0..7, the most frequent isolated_link; "n/s": no scored tick, the
  case's placed link as its row), each row's share written in;
- pipeline_errors: the distributions over the cases of the per-case scores
  (identification error against the filtered force, contact point error,
  isolation and classification accuracy), one box per link and noise level;
- pipeline_groups.csv: the `groups` table as it is in the file.
"""
import csv
import os

import numpy as np

from .style import plt, save

COLUMNS = [str(j) for j in range(8)] + ["n/s"]
ERRORS = [("identification_error_filtered_median", "|F^ - F_f| / |F_f| (median per case)", True),
          ("contact_point_error_m", "contact point error (m, median per case)", True),
          ("isolation_accuracy", "isolation accuracy (share of scored ticks)", False),
          ("classification_accuracy", "classification accuracy (share of scored ticks)", False)]


def is_pipeline_study(f):
    return "study" in f and "pipeline" in f["study"]


def confusion_figure(confusion, out, formats):
    levels = sorted({int(v) for v in confusion["noise_level"]})
    fig, axes = plt.subplots(1, len(levels), figsize=(4.6 * len(levels) + 0.6, 4.4), squeeze=False)
    for ax, level in zip(axes[0], levels):
        rows = confusion[confusion["noise_level"] == level]
        m = np.array([r["cases"] for r in rows], dtype=float)  # 7 x 9
        totals = m.sum(axis=1, keepdims=True)
        share = np.divide(m, totals, out=np.zeros_like(m), where=totals > 0)
        ax.imshow(share, cmap="Blues", vmin=0.0, vmax=1.0, aspect="auto")
        for i in range(m.shape[0]):
            for j in range(m.shape[1]):
                if m[i, j] > 0:
                    ax.text(j, i, f"{int(m[i, j])}", ha="center", va="center", fontsize=8,
                            color="white" if share[i, j] > 0.6 else "black")
        ax.set_xticks(range(len(COLUMNS)))
        ax.set_xticklabels(COLUMNS)
        ax.set_yticks(range(7))
        ax.set_yticklabels([f"{k} ({int(totals[k - 1, 0])})" for k in range(1, 8)])
        ax.set_xlabel("isolated link (most frequent)")
        ax.set_ylabel("true link (cases)")
        ax.set_title(f"noise level {level}: tau {rows['tau_noise_Nm'][0]:g} N*m, q {rows['q_noise_rad'][0]:g} rad",
                     fontsize=9)
    fig.suptitle("Isolation: cases by true link and isolated link (shares shaded per row)")
    return save(fig, out, "pipeline_confusion", formats, rect=(0, 0, 1, 0.94))


def errors_figure(summary, out, formats):
    level = summary["noise_level"]
    link = np.where(np.isfinite(summary["true_link_mode"]), summary["true_link_mode"], summary["target_link"])
    levels = sorted({int(v) for v in level})
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5))
    colors = ["#5b8fd1", "#f0a04b", "#5aa469", "#c0392b", "#8e6bbf"]
    for ax, (key, label, log) in zip(axes.flat, ERRORS):
        values = summary[key]
        for li, lv in enumerate(levels):
            data, pos = [], []
            for k in range(1, 8):
                x = values[(level == lv) & (link == k)]
                x = x[np.isfinite(x) & ((x > 0) if log else True)]
                if x.size:
                    data.append(x)
                    pos.append(k + (li - (len(levels) - 1) / 2) * 0.8 / max(len(levels), 1))
            if data:
                bp = ax.boxplot(data, positions=pos, widths=0.7 / max(len(levels), 1), patch_artist=True,
                                manage_ticks=False)
                for b in bp["boxes"]:
                    b.set_facecolor(colors[li % len(colors)])
                ax.plot([], [], color=colors[li % len(colors)], lw=6, label=f"noise level {lv}")
        if log:
            ax.set_yscale("log")
        ax.set_xticks(range(1, 8))
        ax.set_xlabel("true link")
        ax.set_ylabel(label, fontsize=8)
        ax.legend(fontsize=7)
    fig.suptitle("Identification, localisation, isolation and classification per case, by link and noise level")
    return save(fig, out, "pipeline_errors", formats, rect=(0, 0, 1, 0.95))


def write_groups_csv(groups, out):
    with open(os.path.join(out, "pipeline_groups.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(groups.dtype.names)
        for row in groups:
            w.writerow([repr(float(v)) for v in row])


def pipeline_figures(f, out, formats):
    g = f["study"]["pipeline"]
    confusion, groups = g["confusion"][()], g["groups"][()]
    summary = f["summary"][()]
    written = [confusion_figure(confusion, out, formats), errors_figure(summary, out, formats)]
    write_groups_csv(groups, out)
    return written
