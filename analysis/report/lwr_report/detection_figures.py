"""The ROC-style figure of detection studies (/summary parameter column
monitor.r_low_scale): the delay of detecting the collision against false
alarms, one curve per setting of the other varied parameters (repetitions:
sensors.seed and [sample] draws are averaged), each point a threshold scale;
and the same data against the scale. Written with its points as
detection_roc.csv. A study of detection methods (detection_methods.py) gets
one curve per method, coloured by its thresholds and drawn by its spike
rejection, and the table of delays at false-alarm budgets."""
import csv
import math
import os

import numpy as np

from . import detection_methods
from .io import fmt_value
from .style import cases, metric_display, plt, save

# Repetitions rather than curve families in the ROC figure.
REPEAT_PARAMETERS = {"sensors.seed"}
SCALE = "monitor.r_low_scale"
FA_COUNT, FA_FRACTION = "false_alarm_count", "false_alarm_tick_fraction"
# A point: (scale, cases, false alarms per run, false-alarm tick fraction, mean delay in ms, detected fraction)
P_SCALE, P_CASES, P_COUNT, P_FRACTION, P_DELAY, P_DETECTED = range(6)


def roc_delay_metric(data):
    """The delay of detecting the real collision: contact_detection_delay_s (not
    fooled by false alarms before the contact) when the file has it."""
    for m in ("contact_detection_delay_s", "detection_delay_s"):
        if m in data.metric_columns:
            return m
    return None


def roc_x_metric(data, choice="auto"):
    """The ROC's false-alarm axis. auto: the tick fraction when present (it is
    monotone in the thresholds; the count of rising edges is not: far below the
    noise floor |r| stays above r_low and the edges merge), else the count."""
    if choice == "count" or (choice == "auto" and FA_FRACTION not in data.metric_columns):
        return FA_COUNT
    return FA_FRACTION


def _mean(v):
    return float(np.mean(v[np.isfinite(v)])) if np.isfinite(v).any() else math.nan


def curve_labels(data, family):
    if detection_methods.is_method_study(family):
        rest = [p for p in family if p.name not in detection_methods.METHOD_PARAMS]
        return [", ".join([detection_methods.method_label(data, i)] +
                          [f"{p.name} = {fmt_value(p.values[i])}" for p in rest]) for i in range(data.n)]
    return [", ".join(f"{p.name} = {fmt_value(p.values[i])}" + (f" {p.unit}" if p.unit not in ("", "-") else "")
                      for p in family) or "all cases" for i in range(data.n)]


def roc_points(data):
    """Per curve (family label): its points (see P_*), over the cases that did not fail."""
    scale = np.asarray(data.summary[SCALE], dtype=float)
    delay_metric = roc_delay_metric(data)
    nan = np.full(data.n, np.nan)
    fa = data.metric(FA_COUNT) if FA_COUNT in data.metric_columns else nan
    frac = data.metric(FA_FRACTION) if FA_FRACTION in data.metric_columns else nan
    delay = 1e3 * data.metric(delay_metric) if delay_metric else nan
    family = [p for p in data.varied.values()
              if p.name != SCALE and p.name not in REPEAT_PARAMETERS and p.name not in data.sampled]
    labels = curve_labels(data, family)
    styles = detection_methods.method_styles(data, labels) if detection_methods.is_method_study(family) else None

    def key(i):  # curves in the order of the family's values (numeric ascending)
        return tuple((p.values[i] if p.numeric else 0, str(p.values[i])) for p in family)

    curves = {}
    for i in sorted(range(data.n), key=key):
        curves.setdefault(labels[i], [])
    for lab in curves:
        members = [i for i in range(data.n) if labels[i] == lab and data.ok[i] and np.isfinite(scale[i])]
        for sc in sorted({scale[i] for i in members}):
            sel = [i for i in members if scale[i] == sc]
            d = delay[sel]
            curves[lab].append((sc, len(sel), _mean(fa[sel]), _mean(frac[sel]), _mean(d),
                                np.isfinite(d).sum() / len(sel)))
    return curves, delay_metric, styles


class RocAxes:
    """The main panel (delay vs false alarms) and the panels against the scale."""

    def __init__(self, has_fraction, wide=False):
        self.fig = plt.figure(figsize=(16, 9) if wide else (13, 6.2))
        gs = self.fig.add_gridspec(3 if has_fraction else 2, 2, width_ratios=[1.3, 1])
        self.main = self.fig.add_subplot(gs[:, 0])
        self.delay = self.fig.add_subplot(gs[0, 1])
        self.count = self.fig.add_subplot(gs[1, 1], sharex=self.delay)
        self.fraction = self.fig.add_subplot(gs[2, 1], sharex=self.delay) if has_fraction else None


def draw_curves(axs, curves, xi, xfactor, styles=None):
    """Every curve on every panel, undetected points at missed_y: (missed_y, any missed, xs, finite delays)."""
    finite_delays = [p[P_DELAY] for pts in curves.values() for p in pts if np.isfinite(p[P_DELAY])]
    top = max(finite_delays) if finite_delays else 1.0
    missed_y = top * 1.15 + 1.0
    xs = [xfactor * p[xi] for pts in curves.values() for p in pts if np.isfinite(p[xi])]
    span = ((max(xs) - min(xs)) if xs else 1.0) or 1.0, (missed_y - min(finite_delays + [0.0])) or 1.0
    placed, any_missed = [], False
    colors = plt.cm.viridis(np.linspace(0, 0.9, max(1, len(curves))))
    for c, (lab, pts) in zip(colors, curves.items()):
        ls, mk = "-", "o"
        if styles:
            c, ls, mk = styles[lab]
        sc = np.array([p[P_SCALE] for p in pts])
        x = xfactor * np.array([p[xi] for p in pts])
        d = np.array([p[P_DELAY] for p in pts])
        det = np.isfinite(d)
        axs.main.plot(x[det], d[det], marker=mk, ls=ls, color=c, label=lab, ms=5)
        axs.delay.plot(sc[det], d[det], marker=mk, ls=ls, color=c, ms=4, label=lab)
        if (~det).any():
            any_missed = True
            axs.main.plot(x[~det], np.full((~det).sum(), missed_y), "v", color=c, ms=7)
            axs.delay.plot(sc[~det], np.full((~det).sum(), missed_y), "v", color=c, ms=6)
        if not styles:  # a methods study has too many points to label
            label_scales(axs.main, sc, x, np.where(det, d, missed_y), c, span, placed)
        axs.count.plot(sc, [p[P_COUNT] for p in pts], marker=mk, ls=ls, color=c, ms=4)
        if axs.fraction is not None:
            axs.fraction.plot(sc, [100.0 * p[P_FRACTION] for p in pts], marker=mk, ls=ls, color=c, ms=4)
    return missed_y, any_missed, xs, finite_delays


def label_scales(ax, sc, x, y, color, span, placed):
    """"×scale" next to each point, skipping a label that would sit on one already drawn."""
    for k in range(len(sc)):
        if not np.isfinite(x[k]):
            continue
        u, v = x[k] / span[0], y[k] / span[1]
        if any(abs(u - a) < 0.035 and abs(v - b) < 0.035 for a, b in placed):
            continue
        placed.append((u, v))
        ax.annotate(f"×{sc[k]:g}", (x[k], y[k]), textcoords="offset points", xytext=(4, 4), fontsize=6.5, color=color)


def finish_axes(axs, xlabel, dlabel, repeats, drawn):
    missed_y, any_missed, xs, finite_delays = drawn
    if any_missed:
        for a in (axs.main, axs.delay):
            a.axhline(missed_y, color="0.6", ls=":", lw=0.8)
        axs.main.plot([], [], "v", color="0.4", label="not detected (drawn at the top)")
    if finite_delays and min(finite_delays) < 0:
        for a in (axs.main, axs.delay):
            a.axhline(0, color="0.3", lw=0.8)
    per = " (mean per point)" if repeats > 1 else ""
    axs.main.set(xlabel=xlabel + per, ylabel=f"{dlabel} (ms)",
                 title="detection: delay vs false alarms (labels: r_low scale; better: lower left)")
    positive = [v for v in xs if v > 0]
    if positive and max(positive) > 20 * min(positive):
        # Symmetric log: the knee (few false alarms) and the noise floor (all ticks) both readable.
        axs.main.set_xscale("symlog", linthresh=1.0, linscale=0.5)
        axs.main.set_xlabel(axs.main.get_xlabel() + ", symlog")
    axs.main.grid(alpha=0.3)
    axs.main.legend(fontsize=7 if len(axs.main.get_lines()) < 20 else 5.5, ncol=1)
    axs.delay.set(ylabel=f"{dlabel} (ms)", title="against the threshold scale")
    axs.count.set(ylabel="false alarms per run")
    last = axs.fraction if axs.fraction is not None else axs.count
    if axs.fraction is not None:
        axs.fraction.set(ylabel="ticks in false alarm (%)")
    last.set_xlabel("monitor.r_low_scale (-): thresholds = scale × r_low")
    for a in (axs.delay, axs.count, axs.fraction):
        if a is not None:
            a.grid(alpha=0.3)
            if a is not last:
                a.tick_params(labelbottom=False)


def write_roc_csv(curves, delay_metric, out):
    with open(os.path.join(out, "detection_roc.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["curve", SCALE, "cases", "false_alarms_per_run", "false_alarm_tick_fraction",
                    f"{delay_metric or 'detection_delay'}_ms_mean", "detected_fraction"])
        for lab, pts in curves.items():
            for p in pts:
                w.writerow([lab] + [repr(float(p[0])), p[1]] + [repr(float(v)) for v in p[2:]])


def roc_figure(data, out, formats, x_choice="auto"):
    if data.summary is None or SCALE not in data.param_columns:
        return []
    curves, delay_metric, styles = roc_points(data)
    x_metric = roc_x_metric(data, x_choice)
    xi, xfactor = (P_COUNT, 1.0) if x_metric == FA_COUNT else (P_FRACTION, 100.0)
    xlabel = ("false alarms per run (false_alarm_count)" if x_metric == FA_COUNT
              else "free-motion ticks in false alarm (%, false_alarm_tick_fraction)")
    axs = RocAxes(FA_FRACTION in data.metric_columns, wide=bool(styles))
    drawn = draw_curves(axs, curves, xi, xfactor, styles)
    dlabel = metric_display(delay_metric)[0] if delay_metric else "detection delay"
    repeats = max((p[P_CASES] for pts in curves.values() for p in pts), default=1)
    finish_axes(axs, xlabel, dlabel, repeats, drawn)
    n_failed = int((~data.ok).sum())
    if n_failed:
        axs.fig.suptitle(f"{cases(n_failed)} failed, excluded", fontsize=9)
    written = [save(axs.fig, out, "detection_roc", formats)]
    write_roc_csv(curves, delay_metric, out)
    if styles:
        detection_methods.write_method_table(curves, out, P_FRACTION, P_DELAY, P_SCALE)
    return written
