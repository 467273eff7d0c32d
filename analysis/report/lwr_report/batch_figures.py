"""Analysis figures of parameter studies (lwr-batch files), from /summary and a
few run attributes (strategy, and varied options that are not /summary
columns, such as vectors and strings):

- trade-off: peak contact force against max position error and its Pareto
  front over the controller's parameters (tradeoff_figures.py, re-exported
  here), written to pareto_front.csv;
- heat maps of a metric over two varied parameters (mean over the others);
- histograms of metrics of Monte-Carlo samples (grids with a [sample] section).

The detection study's ROC figure is in detection_figures.py.
"""
import math

import numpy as np

from .io import fmt_value
from .style import cases, metric_display, plt, save
from .tradeoff_figures import TRADEOFF, pareto_front, tradeoff_figure  # noqa: F401 (the analysis' entry points)

# Default metric lists (each used when present in /summary).
HEATMAP_METRICS = ["peak_contact_force_N", "max_position_error_m", "max_orientation_error_rad",
                   "impact_speed_m_per_s", "task_completed", "detection_delay_s", "contact_detection_delay_s",
                   "false_alarm_count", "false_alarm_tick_fraction"]
HISTOGRAM_METRICS = ["peak_contact_force_N", "max_position_error_m", "max_orientation_error_rad",
                     "impact_speed_m_per_s", "first_contact_s", "detection_delay_s", "num_impacts",
                     "false_alarm_count", "rest_time_s"]
# Parameters above this many distinct values are binned on a heat map axis.
MAX_HEATMAP_LEVELS = 15
HEATMAP_BINS = 10


# ------------------------------------------------------------- heat maps
def parse_heatmap_spec(spec):
    parts = spec.split(":")
    if len(parts) != 3 or not all(parts):
        raise ValueError(f"--heatmap '{spec}': expected METRIC:PARAM_X:PARAM_Y")
    return tuple(parts)


def check_heatmap(data, spec):
    """(metric, x, y) of a --heatmap spec; ValueError naming what is wrong and what is allowed."""
    metric, px, py = parse_heatmap_spec(spec)
    if metric not in data.metric_columns:
        raise ValueError(f"--heatmap '{spec}': no metric '{metric}' in /summary; allowed: "
                         + ", ".join(data.metric_columns))
    allowed = list(data.varied)
    for p in (px, py):
        if p not in data.varied:
            raise ValueError(f"--heatmap '{spec}': '{p}' is not a varied parameter of this file; allowed: "
                             + (", ".join(allowed) if allowed else "none"))
    if px == py:
        raise ValueError(f"--heatmap '{spec}': PARAM_X and PARAM_Y must differ")
    return metric, px, py


def default_heatmaps(data):
    """Every default metric that varies, over the first two numeric varied parameters."""
    numeric = data.numeric_varied()
    if len(numeric) < 2:
        return []
    px, py = numeric[0].name, numeric[1].name
    out = []
    for m in HEATMAP_METRICS:
        if m not in data.metric_columns:
            continue
        v = data.metric(m)[data.ok]
        v = v[np.isfinite(v)]
        if v.size == 0 or np.all(v == v[0]):
            continue  # nothing to see: all NaN or constant
        out.append((m, px, py))
    return out


def axis_bins(p):
    """(per-case bin index, tick labels, binned?) of one heat-map axis."""
    levels = p.levels()
    if p.numeric and len(levels) > MAX_HEATMAP_LEVELS:
        lo, hi = float(np.nanmin(p.values)), float(np.nanmax(p.values))
        # Few enough bins that a cell holds a few cases on average (two binned axes).
        nb = int(max(3, min(HEATMAP_BINS, math.sqrt(p.values.size / 2.0))))
        edges = np.linspace(lo, hi, nb + 1)
        idx = np.clip(np.searchsorted(edges, p.values, side="right") - 1, 0, nb - 1)
        return idx, [f"{0.5 * (edges[k] + edges[k + 1]):.3g}" for k in range(nb)], True
    index = {v: k for k, v in enumerate(levels)}
    idx = np.array([index.get(v, -1) for v in p.values])
    return idx, [fmt_value(v) for v in levels], False


def cell_means(data, v, ix, iy, nx, ny):
    """(mean of v per cell, cases per cell) over the cases that did not fail."""
    grid = np.full((ny, nx), np.nan)
    count = np.zeros((ny, nx), dtype=int)
    for a in range(ny):
        for b in range(nx):
            sel = data.ok & (ix == b) & (iy == a) & np.isfinite(v)
            count[a, b] = int(sel.sum())
            if count[a, b]:
                grid[a, b] = float(np.mean(v[sel]))
    return grid, count


def annotate_cells(ax, grid):
    finite = grid[np.isfinite(grid)]
    mid = 0.5 * (finite.min() + finite.max()) if finite.size else 0
    for a in range(grid.shape[0]):
        for b in range(grid.shape[1]):
            if np.isfinite(grid[a, b]):
                ax.text(b, a, f"{grid[a, b]:.3g}", ha="center", va="center", fontsize=7,
                        color="white" if grid[a, b] < mid else "black")


def heatmap_title(data, label, unit, count, others):
    title = f"{label} ({unit})"
    filled = count[count > 0]
    per_cell = (f"{filled.min()}" if filled.min() == filled.max() else f"{filled.min()}-{filled.max()}") if filled.size else "0"
    if others:
        title += "\nmean over " + ", ".join(f"{p.name} ({len(p.levels())} values)" for p in others)
        title += f", {per_cell} cases per cell"
    elif max(count.max(), 0) > 1:
        title += f"\nmean per cell ({per_cell} cases)"
    n_failed = int((~data.ok).sum())
    if n_failed:
        title += f"; {cases(n_failed)} failed, excluded"
    return title


def heatmap_figure(data, metric, px, py, out, formats):
    X, Y = data.varied[px], data.varied[py]
    ix, xt, xbinned = axis_bins(X)
    iy, yt, ybinned = axis_bins(Y)
    label, factor, unit = metric_display(metric)
    grid, count = cell_means(data, factor * data.metric(metric), ix, iy, len(xt), len(yt))
    others = [p for p in data.varied.values() if p.name not in (px, py)]
    fig, ax = plt.subplots(figsize=(max(5.0, 0.8 * len(xt) + 2.5), max(3.8, 0.5 * len(yt) + 2.2)))
    im = ax.imshow(np.ma.masked_invalid(grid), origin="lower", aspect="auto", cmap="viridis")
    fig.colorbar(im, ax=ax).set_label(f"{label} ({unit})")
    ax.set_xticks(range(len(xt)), xt, rotation=45 if len(xt) > 6 else 0, fontsize=8)
    ax.set_yticks(range(len(yt)), yt, fontsize=8)
    ax.set_xlabel(X.label() + (" (binned)" if xbinned else ""))
    ax.set_ylabel(Y.label() + (" (binned)" if ybinned else ""))
    if len(xt) * len(yt) <= 225:
        annotate_cells(ax, grid)
    ax.set_title(heatmap_title(data, label, unit, count, others), fontsize=9)
    return [save(fig, out, f"heatmap_{metric}__{px}__{py}", formats)]


# ------------------------------------------------------------ histograms
def histograms_wanted(data):
    """A grid with a [sample] section, or many runs that no grid describes."""
    return bool(data.sampled) or (not data.batch and data.n >= 20)


def product_cells(data):
    """Per case the label of its product cell (the varied parameters that are not sampled)."""
    cell_params = [p for p in data.varied.values() if p.name not in data.sampled]
    return [data.case_label(i, cell_params) if cell_params else "all" for i in range(data.n)]


def draws_note(cells):
    """The Monte-Carlo draws per product cell, counted in the file (as the grid's [sample] n
    unless `invalid = skip` dropped cases or the file is a shard)."""
    counts = sorted(set(cells.count(c) for c in dict.fromkeys(cells)))
    if not counts:
        return ""
    n = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    return f" ({n} draws per cell)"


def histogram_panel(ax, data, m, cells, levels):
    label, factor, unit = metric_display(m)
    v = factor * data.metric(m)
    all_finite = v[data.ok & np.isfinite(v)]
    bins = np.histogram_bin_edges(all_finite, bins=min(30, max(5, int(math.sqrt(all_finite.size)))))
    for c in levels:
        sel = data.ok & (cells == c) & np.isfinite(v)
        ax.hist(v[sel], bins=bins, histtype="stepfilled" if len(levels) == 1 else "step", lw=1.3,
                alpha=0.8 if len(levels) == 1 else 1.0, label=c if len(levels) > 1 else None)
    n_nan = int((data.ok & ~np.isfinite(v)).sum())
    sd = all_finite.std(ddof=1) if all_finite.size > 1 else 0
    stats = f"n = {all_finite.size}, mean {all_finite.mean():.3g}, sd {sd:.2g}"
    if n_nan:
        stats += f", {n_nan} NaN"
    ax.set(xlabel=f"{label} ({unit})", ylabel="cases")
    ax.ticklabel_format(axis="x", useOffset=False, style="plain")
    ax.set_title(stats, fontsize=8)


def histogram_figure(data, metrics, out, formats):
    metrics = [m for m in metrics if m in data.metric_columns and np.isfinite(data.metric(m)[data.ok]).any()]
    if not metrics:
        return []
    all_cells = product_cells(data)
    levels = list(dict.fromkeys(all_cells))
    cells = all_cells
    # One histogram per product cell only when there are few cells, each with a real sample.
    if len(levels) > 6 or min(cells.count(c) for c in levels) < 5:
        cells, levels = ["all"] * data.n, ["all"]
    cells = np.array(cells, dtype=object)
    ncol = min(3, len(metrics))
    nrow = math.ceil(len(metrics) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.2 * nrow), squeeze=False)
    for k, m in enumerate(metrics):
        ax = axes[k // ncol][k % ncol]
        histogram_panel(ax, data, m, cells, levels)
        if len(levels) > 1 and k == 0:
            ax.legend(fontsize=6)
    for k in range(len(metrics), nrow * ncol):
        axes[k // ncol][k % ncol].axis("off")
    if data.sampled:
        what = f"Monte-Carlo histograms, {data.n} cases; sampled: {', '.join(data.sampled)}" + draws_note(all_cells)
    else:
        what = f"histograms of {data.n} cases"
    n_failed = int((~data.ok).sum())
    fig.suptitle(what + (f"; {n_failed} failed excluded" if n_failed else ""), fontsize=10)
    return [save(fig, out, "histograms", formats)]
