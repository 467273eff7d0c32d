"""Detection methods in a detection study that varies how the thresholds are
made (monitor.calibration, monitor.r_low_qd/_qdd/_tau) or the spike rejection
(monitor.spike_filter, monitor.spike_ticks): a readable name per case
("calibrated dynamic, median 5"), a style per method for the ROC figure (colour:
the thresholds, line: the spike rejection), and the table of the delay each
method reaches at a false-alarm budget (detection_methods.csv and .md): per
method the smallest mean delay over its threshold scales whose false-alarm tick
fraction is at most the budget (docs/studies.md)."""
import csv
import math
import os

import numpy as np

from .io import decode
from .style import plt

THRESHOLD_PARAMS = ("monitor.calibration", "monitor.r_low_qd", "monitor.r_low_qdd", "monitor.r_low_tau")
SPIKE_PARAMS = ("monitor.spike_filter", "monitor.spike_ticks")
METHOD_PARAMS = THRESHOLD_PARAMS + SPIKE_PARAMS
# False-alarm budgets of the table: fractions of the free-motion ticks.
BUDGETS = (0.0, 0.001, 0.01)
THRESHOLD_ORDER = ("static", "dynamic", "calibrated static", "calibrated static + dynamic", "calibrated dynamic")
SPIKE_STYLE = {"consecutive": "--", "median": ":"}


def is_method_study(family):
    return any(p.name in METHOD_PARAMS for p in family)


def _value(data, key, i, default):
    v = data.attr(key)[i]
    return default if v is None else v


def _coeff_text(data, i):
    """The nonzero given coefficients, e.g. "c = 0.1" (one value when all joints share it)."""
    parts = []
    for key, sym in (("monitor.r_low_qd", "a"), ("monitor.r_low_qdd", "b"), ("monitor.r_low_tau", "c")):
        v = np.atleast_1d(np.asarray(_value(data, key, i, 0.0), dtype=float))
        if np.any(v > 0):
            parts.append(f"{sym} = {v[0]:g}" if np.all(v == v[0]) else f"{sym} per joint")
    return ", ".join(parts)


def threshold_method(data, i):
    """static | dynamic (given coefficients) | calibrated static | calibrated static + dynamic | calibrated dynamic."""
    cal = decode(_value(data, "monitor.calibration", i, "off"))
    coeffs = _coeff_text(data, i)
    if cal == "dynamic":
        return "calibrated dynamic", ""
    base = "calibrated static" if cal == "static" else "static"
    if coeffs:
        return ("calibrated static + dynamic" if cal == "static" else "dynamic"), coeffs
    return base, ""


def spike_method(data, i):
    m = int(float(_value(data, "monitor.spike_ticks", i, 1)))
    kind = decode(_value(data, "monitor.spike_filter", i, "consecutive"))
    return "no spike rejection" if m == 1 else f"{kind} {m}"


def method_label(data, i):
    thr, coeffs = threshold_method(data, i)
    return f"{thr}{f' ({coeffs})' if coeffs else ''}, {spike_method(data, i)}"


def method_styles(data, labels):
    """label -> (colour, line style, marker): colour by the thresholds, line by the spike filter."""
    colors = plt.cm.tab10(np.arange(10))
    out = {}
    for i, lab in enumerate(labels):
        if lab in out:
            continue
        thr = threshold_method(data, i)[0]
        spike = spike_method(data, i)
        c = colors[THRESHOLD_ORDER.index(thr) % 10] if thr in THRESHOLD_ORDER else colors[9]
        kind, _, m = spike.partition(" ")
        ls = SPIKE_STYLE.get(kind, "-")
        marker = {"": "o", "3": "s", "5": "^"}.get(m, "D")
        out[lab] = (c, ls, marker)
    return out


def delay_at_budget(points, budget, i_fraction, i_delay, i_scale):
    """(smallest mean delay in ms, its scale) over the points with a false-alarm fraction <= budget."""
    ok = [p for p in points if np.isfinite(p[i_fraction]) and p[i_fraction] <= budget and np.isfinite(p[i_delay])]
    if not ok:
        return math.nan, math.nan
    best = min(ok, key=lambda p: (p[i_delay], p[i_scale]))
    return best[i_delay], best[i_scale]


def write_method_table(curves, out, i_fraction, i_delay, i_scale):
    """detection_methods.csv and .md: per method the delay at each budget, and the winner per budget."""
    rows = []
    for lab, pts in curves.items():
        rows.append([lab] + [v for b in BUDGETS for v in delay_at_budget(pts, b, i_fraction, i_delay, i_scale)])
    header = ["method"] + [f"{col}_at_fa_{b:g}" for b in BUDGETS for col in ("delay_ms", "scale")]
    with open(os.path.join(out, "detection_methods.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow([r[0]] + [repr(float(v)) for v in r[1:]])
    cell = lambda d, s: "-" if not np.isfinite(d) else f"{d:.1f} (×{s:g})"  # noqa: E731
    lines = ["| method | " + " | ".join(f"delay at ≤ {100 * b:g} % false-alarm ticks (ms, scale)" for b in BUDGETS)
             + " |", "|---|" + "---|" * len(BUDGETS)]
    for r in rows:
        lines.append(f"| {r[0]} | " + " | ".join(cell(r[1 + 2 * k], r[2 + 2 * k]) for k in range(len(BUDGETS))) + " |")
    for k, b in enumerate(BUDGETS):
        finite = [(r[1 + 2 * k], r[0]) for r in rows if np.isfinite(r[1 + 2 * k])]
        if finite:
            d, lab = min(finite)
            lines.append(f"\nbest at ≤ {100 * b:g} %: {lab}, {d:.1f} ms")
    with open(os.path.join(out, "detection_methods.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
