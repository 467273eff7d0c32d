"""Analysis figures of lwr-batch files (parameter studies), for lwr-report.

- trade-off: peak contact force against max position error, one point per
  case, coloured by strategy, the Pareto front (minimise both) marked;
- heat maps of a metric over two varied parameters (mean over the others);
- histograms of metrics of Monte-Carlo samples (grids with a [sample] section);
- an ROC-style figure of detection studies (monitor.r_low_scale varied).

Everything is read from /summary, the root attribute grid_file and a few run
attributes (strategy, and varied options that are not /summary columns such
as vectors and strings). See docs/schema.md for the file layout.
"""
import csv
import math
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
OPTIONS_MD = os.path.normpath(os.path.join(HERE, "..", "..", "docs", "options.md"))

# Default metric lists (each used when present in /summary).
HEATMAP_METRICS = ["peak_contact_force_N", "max_position_error_m", "max_orientation_error_rad",
                   "impact_speed_m_per_s", "task_completed", "detection_delay_s", "contact_detection_delay_s",
                   "false_alarm_count", "false_alarm_tick_fraction"]
HISTOGRAM_METRICS = ["peak_contact_force_N", "max_position_error_m", "max_orientation_error_rad",
                     "impact_speed_m_per_s", "first_contact_s", "detection_delay_s", "num_impacts",
                     "false_alarm_count", "rest_time_s"]
# Repetitions rather than curve families in the ROC figure.
REPEAT_PARAMETERS = {"sensors.seed"}
SCALE = "monitor.r_low_scale"
# Parameters above this many distinct values are binned on a heat map axis.
MAX_HEATMAP_LEVELS = 15
HEATMAP_BINS = 10

# name: (label, factor from the stored SI value, unit on the axis)
METRICS = {
    "peak_contact_force_N": ("peak contact force", 1.0, "N"),
    "impact_speed_m_per_s": ("impact speed", 1.0, "m/s"),
    "impact_speed_normal_m_per_s": ("normal impact speed", 1.0, "m/s"),
    "first_contact_s": ("first contact", 1.0, "s"),
    "num_impacts": ("impacts", 1.0, "count"),
    "links_hit_mask": ("links hit (bit j-1 = link j)", 1.0, "-"),
    "detection_delay_s": ("detection delay", 1e3, "ms"),
    "contact_detection_delay_s": ("contact detection delay", 1e3, "ms"),
    "detection_time_s": ("first detection", 1.0, "s"),
    "relax_time_s": ("relax time", 1.0, "s"),
    "abort_time_s": ("abort time", 1.0, "s"),
    "rest_time_s": ("at rest from", 1.0, "s"),
    "max_position_error_m": ("max position error", 1e3, "mm"),
    "final_position_error_m": ("final position error", 1e3, "mm"),
    "max_orientation_error_rad": ("max orientation error", 180.0 / math.pi, "deg"),
    "final_orientation_error_rad": ("final orientation error", 180.0 / math.pi, "deg"),
    "max_abs_residual_Nm": ("max |r|", 1.0, "N·m"),
    "max_abs_torque_Nm": ("max |tau|", 1.0, "N·m"),
    "saturated_ticks": ("saturated ticks", 1.0, "count"),
    "max_joint_speed_ratio": ("max joint speed / limit", 1.0, "-"),
    "max_joint_position_ratio": ("max joint position / limit", 1.0, "-"),
    "task_completed": ("task completed (fraction)", 1.0, "-"),
    "peak_contact_link": ("link of the peak force", 1.0, "1..7"),
    "peak_contact_time_s": ("time of the peak force", 1.0, "s"),
    "false_alarm_count": ("false alarms", 1.0, "count"),
    "false_alarm_tick_fraction": ("free-motion ticks in false alarm", 100.0, "%"),
    "integrator_steps": ("integrator steps", 1.0, "count"),
    "integrator_realizations": ("integrator realizations", 1.0, "count"),
}


def metric_display(name):
    """(label, factor, unit) of a /summary metric, with SI-suffix fallbacks."""
    if name in METRICS:
        return METRICS[name]
    m = re.fullmatch(r"free_motion_residual_rms_Nm_(\d)", name)
    if m:
        return (f"free-motion RMS of r_{m.group(1)}", 1.0, "N·m")
    for suffix, factor, unit in (("_m_per_s", 1.0, "m/s"), ("_Nm", 1.0, "N·m"), ("_N", 1.0, "N"),
                                 ("_rad", 180.0 / math.pi, "deg"), ("_m", 1e3, "mm"), ("_s", 1.0, "s")):
        if name.endswith(suffix):
            return (name[: -len(suffix)].replace("_", " "), factor, unit)
    return (name, 1.0, "-")


def metric_label(name):
    label, _, unit = metric_display(name)
    return f"{label} ({unit})"


def option_units(path=OPTIONS_MD):
    """Units of every option of docs/options.md (the single table), by name."""
    units = {"paper_test": "-"}
    try:
        with open(path) as fh:
            for line in fh:
                m = re.match(r"\|\s*`([^`]+)`\s*\|[^|]*\|\s*([^|]*?)\s*\|", line)
                if m:
                    units[m.group(1)] = m.group(2)
    except OSError:
        pass
    return units


def decode(v):
    return v.decode("utf-8") if isinstance(v, bytes) else v


def parse_grid(text):
    """Option names of a grid file, in file order, and its [sample] section:
    (keys, sampled, sample_n). Same rules as experiments/batch/grid.cpp: a [section]
    prefixes the names after it, [grid] holds settings, [sample] full names
    (n and seed are settings)."""
    keys, sampled, sample_n, section, has_sample = [], [], None, "", False
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"\[([^\]]*)\]", line)
        if m:
            section = m.group(1).strip()
            has_sample = has_sample or section == "sample"
            continue
        if "=" not in line:
            continue
        key, value = (x.strip() for x in line.split("=", 1))
        if section == "grid":
            continue
        if section == "sample":
            if key == "n":
                sample_n = int(float(value))
            elif key != "seed":
                sampled.append(key)
                keys.append(key)
            continue
        full = key if not section else f"{section}.{key}"
        if full not in keys:
            keys.append(full)
    return keys, sampled, (sample_n if has_sample else None)


class Parameter:
    """One varied parameter: numeric (a float per case) or categorical (a label per case)."""

    def __init__(self, name, raw, unit, column):
        self.name, self.unit, self.column = name, unit, column
        scalars = []
        for v in raw:
            a = np.atleast_1d(np.asarray(v))
            if a.dtype.kind in "fiub" and a.size >= 1 and np.all(a == a.flat[0]):
                scalars.append(float(a.flat[0]))
            else:
                scalars = None
                break
        if scalars is not None:
            self.numeric = True
            self.values = np.array(scalars)
        else:
            self.numeric = False
            self.values = np.array([label_of(v) for v in raw], dtype=object)
        self.uniform_vector = scalars is not None and any(np.ndim(v) > 0 for v in raw)

    def levels(self):
        if self.numeric:
            return list(np.unique(self.values[np.isfinite(self.values)]))
        seen = []
        for v in self.values:
            if v not in seen:
                seen.append(v)
        return seen

    def label(self):
        extra = " (all joints)" if self.uniform_vector else ""
        unit = f" ({self.unit})" if self.unit and self.unit != "-" else ""
        return f"{self.name}{extra}{unit}"

    def short(self):
        return self.name.split(".")[-1]


def label_of(v):
    if isinstance(v, (bytes, str)):
        return decode(v)
    a = np.atleast_1d(np.asarray(v))
    return ",".join(f"{x:g}" for x in a.flat)


def fmt_value(v):
    if isinstance(v, str):
        return v
    return f"{v:g}"


class BatchData:
    """The cases of one file: /summary columns, status, strategy and the varied parameters."""

    def __init__(self, f):
        self.f = f
        self.units = option_units()
        s = f["summary"][:] if "summary" in f else None
        self.summary = s
        if s is not None and s.dtype.names and "name" in s.dtype.names and "status" in s.dtype.names:
            names = list(s.dtype.names)
            i_status = names.index("status")
            self.param_columns = names[names.index("name") + 1: i_status]
            self.metric_columns = [n for n in names[i_status + 1:] if s.dtype[n].kind in "fiu"]
            self.text_columns = [n for n in names[i_status + 1:] if s.dtype[n].kind not in "fiu"]
            self.names = [decode(x) for x in s["name"]]
            self.status = [decode(x) for x in s["status"]]
        else:
            self.param_columns, self.metric_columns, self.text_columns = [], [], []
            self.names = list(f["runs"].keys()) if "runs" in f else []
            self.status = [decode(f["runs"][n].attrs.get("status", "ok")) for n in self.names]
        self.n = len(self.names)
        self.ok = np.array([st == "ok" for st in self.status], dtype=bool)
        grid = f.attrs.get("grid_file", None)
        self.grid_text = decode(grid) if grid is not None else None
        if self.grid_text is not None:
            self.grid_keys, self.sampled, self.sample_n = parse_grid(self.grid_text)
        else:
            self.grid_keys, self.sampled, self.sample_n = None, [], None
        self._attr_cache = {}
        self.varied = self._find_varied()

    # ----------------------------------------------------------- reading
    def metric(self, name):
        return np.asarray(self.summary[name], dtype=float)

    def attr(self, key):
        """The run attribute `key` of every case (None where a run lacks it)."""
        if key not in self._attr_cache:
            runs = self.f["runs"] if "runs" in self.f else {}
            out = []
            for n in self.names:
                g = runs[n] if n in runs else None
                out.append(g.attrs[key] if g is not None and key in g.attrs else None)
            self._attr_cache[key] = out
        return self._attr_cache[key]

    def strategies(self):
        return [decode(v) if v is not None else "?" for v in self.attr("strategy")]

    def _candidate_keys(self):
        keys = list(self.param_columns)
        if self.grid_keys is not None:
            keys += [k for k in self.grid_keys if k not in keys]
        elif self.n > 0 and "runs" in self.f:
            first = self.f["runs"][self.names[0]]
            skip = set(self.metric_columns) | set(self.text_columns) | {"status"}
            keys += [k for k in first.attrs.keys() if k not in skip and k not in keys]
        return keys

    def _find_varied(self):
        varied = {}
        for key in self._candidate_keys():
            if key in self.param_columns:
                raw = list(np.asarray(self.summary[key], dtype=float))
            else:
                raw = self.attr(key)
                if any(v is None for v in raw):
                    continue
            if len({label_of(v) for v in raw}) < 2:
                continue
            varied[key] = Parameter(key, raw, self.units.get(key, ""), key in self.param_columns)
        return varied

    def numeric_varied(self):
        """Numeric varied parameters: /summary columns first (file order), then the others."""
        cols = [p for p in self.varied.values() if p.numeric and p.column]
        return cols + [p for p in self.varied.values() if p.numeric and not p.column]

    def case_label(self, i, params):
        return ", ".join(f"{p.short()}={fmt_value(p.values[i])}" for p in params)


def is_batch(f, data):
    return ("grid_file" in f.attrs or "batch_cases" in f.attrs or len(data.param_columns) > 0
            or data.n > 20)


def save(fig, out, name, formats):
    fig.tight_layout()
    for fmt in formats:
        fig.savefig(os.path.join(out, f"{name}.{fmt}"), dpi=120)
    plt.close(fig)
    return name


def cases(n):
    return f"{n} case" if n == 1 else f"{n} cases"


def failed_note(data, n_failed, n_nan):
    parts = []
    if n_failed:
        parts.append(f"{cases(n_failed)} failed, excluded")
    if n_nan:
        parts.append(f"{cases(n_nan)} without a value, excluded")
    return "; ".join(parts)


# ------------------------------------------------------------ trade-off
def pareto_front(x, y):
    """Indices of the points not dominated when minimising x and y, sorted by x."""
    order = sorted(range(len(x)), key=lambda i: (x[i], y[i]))
    front, best_y = [], math.inf
    for i in order:
        if y[i] < best_y:
            front.append(i)
            best_y = y[i]
    return front


def tradeoff_figure(data, out, formats):
    need = ("peak_contact_force_N", "max_position_error_m")
    if data.summary is None or any(m not in data.metric_columns for m in need):
        return []
    force = data.metric("peak_contact_force_N")
    err_mm = 1e3 * data.metric("max_position_error_m")
    finite = np.isfinite(force) & np.isfinite(err_mm)
    use = data.ok & finite
    n_failed = int((~data.ok).sum())
    n_nan = int((data.ok & ~finite).sum())
    idx = np.flatnonzero(use)
    strategies = data.strategies()
    completed = data.metric("task_completed") if "task_completed" in data.metric_columns else np.full(data.n, np.nan)
    params = [p for p in data.varied.values() if p.name != "strategy"]

    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    colors = plt.cm.tab10(np.arange(10))
    for k, st in enumerate(dict.fromkeys(strategies[i] for i in idx)):
        sel = [i for i in idx if strategies[i] == st]
        done = [i for i in sel if completed[i] == 1]
        notdone = [i for i in sel if completed[i] != 1]
        c = colors[k % 10]
        if done:
            ax.scatter(err_mm[done], force[done], color=c, s=28, label=f"{st}: task completed ({len(done)})", zorder=3)
        if notdone:
            ax.scatter(err_mm[notdone], force[notdone], facecolors="none", edgecolors=c, s=28,
                       label=f"{st}: task not completed ({len(notdone)})", zorder=3)
    front = [int(idx[i]) for i in pareto_front(list(err_mm[idx]), list(force[idx]))]
    rows = []
    if front:
        ax.plot(err_mm[front], force[front], "k-", lw=1.2, drawstyle="steps-post", zorder=2)
        ax.scatter(err_mm[front], force[front], s=120, facecolors="none", edgecolors="k", lw=1.5, zorder=4,
                   label=f"Pareto front ({cases(len(front))})")
        for i in front:
            rows.append(i)
            if len(front) <= 8:
                text = data.case_label(i, params) if params else data.names[i]
                ax.annotate(text, (err_mm[i], force[i]), textcoords="offset points", xytext=(8, 5), fontsize=7)
    note = failed_note(data, n_failed, n_nan)
    ax.scatter([], [], s=0, label=note or "no case excluded")
    ax.set(xlabel="max position error (mm)", ylabel="peak contact force (N)",
           title=f"trade-off: peak force vs position error ({len(idx)} of {data.n} cases)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    written = [save(fig, out, "tradeoff_force_vs_position_error", formats)]
    # The front as a table (the figure's highlighted points).
    with open(os.path.join(out, "pareto_front.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["name", "strategy"] + [p.name for p in params] + ["max_position_error_m", "peak_contact_force_N"])
        for i in rows:
            w.writerow([data.names[i], strategies[i]] + [fmt_value(p.values[i]) for p in params]
                       + [repr(float(data.metric("max_position_error_m")[i])), repr(float(force[i]))])
    return written


# ------------------------------------------------------------- heat maps
def parse_heatmap_spec(spec):
    parts = spec.split(":")
    if len(parts) != 3 or not all(parts):
        raise ValueError(f"--heatmap '{spec}': expected METRIC:PARAM_X:PARAM_Y")
    return tuple(parts)


def check_heatmap(data, spec):
    """Raises ValueError naming what is wrong and what is allowed."""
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


def heatmap_figure(data, metric, px, py, out, formats):
    X, Y = data.varied[px], data.varied[py]
    ix, xt, xbinned = axis_bins(X)
    iy, yt, ybinned = axis_bins(Y)
    label, factor, unit = metric_display(metric)
    v = factor * data.metric(metric)
    grid = np.full((len(yt), len(xt)), np.nan)
    count = np.zeros((len(yt), len(xt)), dtype=int)
    for a in range(len(yt)):
        for b in range(len(xt)):
            sel = data.ok & (ix == b) & (iy == a) & np.isfinite(v)
            count[a, b] = int(sel.sum())
            if count[a, b]:
                grid[a, b] = float(np.mean(v[sel]))
    others = [p for p in data.varied.values() if p.name not in (px, py)]
    fig, ax = plt.subplots(figsize=(max(5.0, 0.8 * len(xt) + 2.5), max(3.8, 0.5 * len(yt) + 2.2)))
    masked = np.ma.masked_invalid(grid)
    im = ax.imshow(masked, origin="lower", aspect="auto", cmap="viridis")
    cb = fig.colorbar(im, ax=ax)
    cb.set_label(f"{label} ({unit})")
    ax.set_xticks(range(len(xt)), xt, rotation=45 if len(xt) > 6 else 0, fontsize=8)
    ax.set_yticks(range(len(yt)), yt, fontsize=8)
    ax.set_xlabel(X.label() + (" (binned)" if xbinned else ""))
    ax.set_ylabel(Y.label() + (" (binned)" if ybinned else ""))
    if len(xt) * len(yt) <= 225:
        finite = grid[np.isfinite(grid)]
        mid = 0.5 * (finite.min() + finite.max()) if finite.size else 0
        for a in range(len(yt)):
            for b in range(len(xt)):
                if np.isfinite(grid[a, b]):
                    ax.text(b, a, f"{grid[a, b]:.3g}", ha="center", va="center", fontsize=7,
                            color="white" if grid[a, b] < mid else "black")
    title = f"{label} ({unit})"
    several = max(count.max(), 0) > 1
    filled = count[count > 0]
    per_cell = (f"{filled.min()}" if filled.min() == filled.max() else f"{filled.min()}-{filled.max()}") if filled.size else "0"
    if others:
        title += "\nmean over " + ", ".join(f"{p.name} ({len(p.levels())} values)" for p in others)
        title += f", {per_cell} cases per cell"
    elif several:
        title += f"\nmean per cell ({per_cell} cases)"
    n_failed = int((~data.ok).sum())
    if n_failed:
        title += f"; {cases(n_failed)} failed, excluded"
    ax.set_title(title, fontsize=9)
    name = f"heatmap_{metric}__{px}__{py}"
    return [save(fig, out, name, formats)]


# ------------------------------------------------------------ histograms
def histograms_wanted(data):
    return bool(data.sampled) or (data.grid_text is None and data.n >= 20)


def histogram_figure(data, metrics, out, formats):
    metrics = [m for m in metrics if m in data.metric_columns
               and np.isfinite(data.metric(m)[data.ok]).any()]
    if not metrics:
        return []
    # Product cells (non-sampled varied parameters) as separate histograms when few.
    cell_params = [p for p in data.varied.values() if p.name not in data.sampled]
    cells = [data.case_label(i, cell_params) if cell_params else "all" for i in range(data.n)]
    levels = list(dict.fromkeys(cells))
    # One histogram per product cell only when there are few cells, each with a real sample.
    if len(levels) > 6 or min(cells.count(c) for c in levels) < 5:
        cells, levels = ["all"] * data.n, ["all"]
    cells = np.array(cells, dtype=object)
    ncol = min(3, len(metrics))
    nrow = math.ceil(len(metrics) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.2 * nrow), squeeze=False)
    for k, m in enumerate(metrics):
        ax = axes[k // ncol][k % ncol]
        label, factor, unit = metric_display(m)
        v = factor * data.metric(m)
        all_finite = v[data.ok & np.isfinite(v)]
        bins = np.histogram_bin_edges(all_finite, bins=min(30, max(5, int(math.sqrt(all_finite.size)))))
        for c in levels:
            sel = data.ok & (cells == c) & np.isfinite(v)
            ax.hist(v[sel], bins=bins, histtype="stepfilled" if len(levels) == 1 else "step", lw=1.3,
                    alpha=0.8 if len(levels) == 1 else 1.0, label=c if len(levels) > 1 else None)
        n_nan = int((data.ok & ~np.isfinite(v)).sum())
        stats = f"n = {all_finite.size}, mean {all_finite.mean():.3g}, sd {all_finite.std(ddof=1) if all_finite.size > 1 else 0:.2g}"
        if n_nan:
            stats += f", {n_nan} NaN"
        ax.set(xlabel=f"{label} ({unit})", ylabel="cases")
        ax.ticklabel_format(axis="x", useOffset=False, style="plain")
        ax.set_title(stats, fontsize=8)
        if len(levels) > 1 and k == 0:
            ax.legend(fontsize=6)
    for k in range(len(metrics), nrow * ncol):
        axes[k // ncol][k % ncol].axis("off")
    if data.sampled:
        what = f"Monte-Carlo histograms, {data.n} cases; sampled: {', '.join(data.sampled)}"
        if data.sample_n:
            what += f" ({data.sample_n} draws per cell)"
    else:
        what = f"histograms of {data.n} cases"
    n_failed = int((~data.ok).sum())
    fig.suptitle(what + (f"; {n_failed} failed excluded" if n_failed else ""), fontsize=10)
    return [save(fig, out, "histograms", formats)]


# ------------------------------------------------------------------- ROC
FA_COUNT, FA_FRACTION = "false_alarm_count", "false_alarm_tick_fraction"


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


def roc_points(data):
    """Per curve (family label): points (scale, cases, false alarms per run,
    false-alarm tick fraction, mean delay in ms, detected fraction), over the
    cases that did not fail; repetitions (sensors.seed, [sample] draws) averaged."""
    scale = np.asarray(data.summary[SCALE], dtype=float)
    delay_metric = roc_delay_metric(data)
    nan = np.full(data.n, np.nan)
    fa = data.metric(FA_COUNT) if FA_COUNT in data.metric_columns else nan
    frac = data.metric(FA_FRACTION) if FA_FRACTION in data.metric_columns else nan
    delay = 1e3 * data.metric(delay_metric) if delay_metric else nan
    family = [p for p in data.varied.values()
              if p.name != SCALE and p.name not in REPEAT_PARAMETERS and p.name not in data.sampled]
    labels = [", ".join(f"{p.name} = {fmt_value(p.values[i])}" + (f" {p.unit}" if p.unit not in ("", "-") else "")
                        for p in family) or "all cases" for i in range(data.n)]

    def key(i):  # curves in the order of the family's values (numeric ascending)
        return tuple((p.values[i] if p.numeric else 0, str(p.values[i])) for p in family)

    def mean(v):
        return float(np.mean(v[np.isfinite(v)])) if np.isfinite(v).any() else math.nan

    curves = {}
    for i in sorted(range(data.n), key=key):
        curves.setdefault(labels[i], [])
    for lab in curves:
        members = [i for i in range(data.n) if labels[i] == lab and data.ok[i] and np.isfinite(scale[i])]
        for sc in sorted({scale[i] for i in members}):
            sel = [i for i in members if scale[i] == sc]
            d = delay[sel]
            curves[lab].append((sc, len(sel), mean(fa[sel]), mean(frac[sel]), mean(d),
                                np.isfinite(d).sum() / len(sel)))
    return curves, delay_metric, family


def roc_figure(data, out, formats, x_choice="auto"):
    if data.summary is None or SCALE not in data.param_columns:
        return []
    curves, delay_metric, family = roc_points(data)
    x_metric = roc_x_metric(data, x_choice)
    xi, xfactor = (2, 1.0) if x_metric == FA_COUNT else (3, 100.0)
    xlabel = ("false alarms per run (false_alarm_count)" if x_metric == FA_COUNT
              else "free-motion ticks in false alarm (%, false_alarm_tick_fraction)")
    has_fraction = FA_FRACTION in data.metric_columns
    fig = plt.figure(figsize=(13, 6.2))
    rows = 3 if has_fraction else 2
    gs = fig.add_gridspec(rows, 2, width_ratios=[1.3, 1])
    ax = fig.add_subplot(gs[:, 0])
    ax_d = fig.add_subplot(gs[0, 1])
    ax_f = fig.add_subplot(gs[1, 1], sharex=ax_d)
    ax_p = fig.add_subplot(gs[2, 1], sharex=ax_d) if has_fraction else None
    colors = plt.cm.viridis(np.linspace(0, 0.9, max(1, len(curves))))
    finite_delays = [p[4] for pts in curves.values() for p in pts if np.isfinite(p[4])]
    top = max(finite_delays) if finite_delays else 1.0
    missed_y = top * 1.15 + 1.0
    any_missed = False
    xs = [xfactor * p[xi] for pts in curves.values() for p in pts if np.isfinite(p[xi])]
    xspan = (max(xs) - min(xs)) if xs else 1.0
    yspan = (missed_y - min(finite_delays + [0.0])) or 1.0
    placed = []
    for c, (lab, pts) in zip(colors, curves.items()):
        sc = np.array([p[0] for p in pts])
        x = xfactor * np.array([p[xi] for p in pts])
        d = np.array([p[4] for p in pts])
        det = np.isfinite(d)
        ax.plot(x[det], d[det], "o-", color=c, label=lab, ms=5)
        if (~det).any():
            any_missed = True
            ax.plot(x[~det], np.full((~det).sum(), missed_y), "v", color=c, ms=7)
        for k in range(len(pts)):
            y = d[k] if det[k] else missed_y
            if not np.isfinite(x[k]):
                continue
            # Skip a label that would sit on top of one already drawn.
            u, v = x[k] / (xspan or 1.0), y / yspan
            if any(abs(u - a) < 0.035 and abs(v - b) < 0.035 for a, b in placed):
                continue
            placed.append((u, v))
            ax.annotate(f"×{sc[k]:g}", (x[k], y), textcoords="offset points", xytext=(4, 4), fontsize=6.5, color=c)
        ax_d.plot(sc[det], d[det], "o-", color=c, ms=4, label=lab)
        if (~det).any():
            ax_d.plot(sc[~det], np.full((~det).sum(), missed_y), "v", color=c, ms=6)
        ax_f.plot(sc, [p[2] for p in pts], "o-", color=c, ms=4)
        if ax_p is not None:
            ax_p.plot(sc, [100.0 * p[3] for p in pts], "o-", color=c, ms=4)
    if any_missed:
        for a in (ax, ax_d):
            a.axhline(missed_y, color="0.6", ls=":", lw=0.8)
        ax.plot([], [], "v", color="0.4", label="not detected (drawn at the top)")
    if finite_delays and min(finite_delays) < 0:
        for a in (ax, ax_d):
            a.axhline(0, color="0.3", lw=0.8)
    dlabel = metric_display(delay_metric)[0] if delay_metric else "detection delay"
    repeats = max((p[1] for pts in curves.values() for p in pts), default=1)
    per = " (mean per point)" if repeats > 1 else ""
    ax.set(xlabel=xlabel + per, ylabel=f"{dlabel} (ms)",
           title="detection: delay vs false alarms (labels: r_low scale; better: lower left)")
    positive = [v for v in xs if v > 0]
    if positive and max(positive) > 20 * min(positive):
        # Symmetric log: the knee (few false alarms) and the noise floor (all ticks) both readable.
        ax.set_xscale("symlog", linthresh=1.0, linscale=0.5)
        ax.set_xlabel(ax.get_xlabel() + ", symlog")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax_d.set(ylabel=f"{dlabel} (ms)", title="against the threshold scale")
    ax_f.set(ylabel="false alarms per run")
    last = ax_p if ax_p is not None else ax_f
    if ax_p is not None:
        ax_p.set(ylabel="ticks in false alarm (%)")
    last.set_xlabel("monitor.r_low_scale (-): thresholds = scale × r_low")
    for a in (ax_d, ax_f, ax_p):
        if a is not None:
            a.grid(alpha=0.3)
            if a is not last:
                a.tick_params(labelbottom=False)
    n_failed = int((~data.ok).sum())
    if n_failed:
        fig.suptitle(f"{cases(n_failed)} failed, excluded", fontsize=9)
    written = [save(fig, out, "detection_roc", formats)]
    with open(os.path.join(out, "detection_roc.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["curve", SCALE, "cases", "false_alarms_per_run", "false_alarm_tick_fraction",
                    f"{delay_metric or 'detection_delay'}_ms_mean", "detected_fraction"])
        for lab, pts in curves.items():
            for p in pts:
                w.writerow([lab] + [repr(float(p[0])), p[1]] + [repr(float(v)) for v in p[2:]])
    return written
