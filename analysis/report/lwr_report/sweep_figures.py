"""Metric-against-parameter line plots of one- and two-parameter sweeps
(lwr-batch files whose grid varies one or two options, docs/batch.md).

One parameter: per metric a panel with the metric over the parameter. Two:
the same with one line per value of the other parameter; when both are
numeric, a second figure swaps their roles. The x axis is always a numeric
parameter (a sweep over strategies alone is the heat maps' and the
trade-off's business). A point with several cases (Monte-Carlo draws of a
[sample] section, or shards merged) is their mean, with a bar from their
minimum to their maximum; failed cases and NaN values are left out, and the
title says how many. Metrics: batch_figures.HEATMAP_METRICS that vary in the
file. Files: sweep_<x>.<fmt>, sweep_<x>__by__<other>.<fmt>.
"""
import math

import numpy as np

from .io import fmt_value
from .style import cases, metric_display, plt, save

MAX_LINES = 8  # above this many values of the other parameter the figure would be unreadable
SWEEP_METRICS = ["peak_contact_force_N", "max_position_error_m", "max_orientation_error_rad",
                 "impact_speed_m_per_s", "detection_delay_s", "contact_detection_delay_s", "task_completed",
                 "false_alarm_count", "max_abs_torque_Nm", "saturated_ticks"]


def sweep_params(data):
    """The varied parameters of a one- or two-parameter sweep ([] otherwise)."""
    params = [p for p in data.varied.values() if p.name not in data.sampled]
    return params if 1 <= len(params) <= 2 else []


def sweep_metrics(data):
    out = []
    for m in SWEEP_METRICS:
        if m in data.metric_columns:
            v = data.metric(m)[data.ok]
            v = v[np.isfinite(v)]
            if v.size and not np.all(v == v[0]):
                out.append(m)
    return out


def line_points(data, v, x, sel):
    """(x levels, mean, min, max) of v over the cases `sel`, per level of the numeric parameter x."""
    xs, mean, lo, hi = [], [], [], []
    for level in x.levels():
        pick = sel & (x.values == level) & np.isfinite(v)
        if pick.any():
            xs.append(level)
            mean.append(float(np.mean(v[pick])))
            lo.append(float(np.min(v[pick])))
            hi.append(float(np.max(v[pick])))
    return np.array(xs), np.array(mean), np.array(lo), np.array(hi)


def sweep_panel(ax, data, metric, x, other):
    label, factor, unit = metric_display(metric)
    v = factor * data.metric(metric)
    groups = [(None, data.ok)] if other is None else [
        (level, data.ok & (other.values == level)) for level in other.levels()]
    for level, sel in groups:
        xs, mean, lo, hi = line_points(data, v, x, sel)
        if xs.size == 0:
            continue
        name = None if other is None else f"{other.short()} = {fmt_value(level)}"
        line = ax.plot(xs, mean, "o-", ms=4, lw=1.3, label=name)[0]
        if np.any(hi > lo):
            ax.errorbar(xs, mean, yerr=[mean - lo, hi - mean], fmt="none", ecolor=line.get_color(), lw=0.8, capsize=2)
    positive = x.values[np.isfinite(x.values)]
    if positive.size and positive.min() > 0 and positive.max() / positive.min() >= 25:
        ax.set_xscale("log")  # stiffness-like sweeps over decades
    ax.set(xlabel=x.label(), ylabel=f"{label} ({unit})")
    ax.grid(alpha=0.3)


def sweep_figure(data, metrics, x, other, out, formats):
    ncol = min(3, len(metrics))
    nrow = math.ceil(len(metrics) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.3 * ncol, 3.3 * nrow), squeeze=False)
    for k, m in enumerate(metrics):
        sweep_panel(axes[k // ncol][k % ncol], data, m, x, other)
    for k in range(len(metrics), nrow * ncol):
        axes[k // ncol][k % ncol].axis("off")
    if other is not None:
        axes[0][0].legend(fontsize=7)
    n_failed = int((~data.ok).sum())
    title = f"sweep over {x.name}" + (f", one line per {other.name}" if other is not None else "")
    title += f" ({data.n} cases" + (f"; {cases(n_failed)} failed, excluded" if n_failed else "") + ")"
    if data.sampled:
        title += f"\npoints: mean over the draws of {', '.join(data.sampled)}, bars: min to max"
    fig.suptitle(title, fontsize=10)
    name = f"sweep_{x.name}" + (f"__by__{other.name}" if other is not None else "")
    return save(fig, out, name, formats)


def sweep_figures(data, out, formats):
    """The line plots of a one- or two-parameter sweep; the names written ([] for other files)."""
    params = sweep_params(data)
    metrics = sweep_metrics(data) if data.summary is not None else []
    if not params or not metrics:
        return []
    written = []
    for x in params:
        if not x.numeric:
            continue
        others = [p for p in params if p is not x]
        other = others[0] if others else None
        if other is not None and len(other.levels()) > MAX_LINES:
            continue
        written.append(sweep_figure(data, metrics, x, other, out, formats))
    return written
