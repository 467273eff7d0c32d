"""The trade-off of a parameter study: peak contact force against max
position error, and its Pareto front (minimise both), over the controller's
parameters only.

What a case's numbers depend on is partly chosen (the controller: its
gains, strategy, observer, thresholds) and partly not (the environment: the
obstacle's stiffness, the disturbances, the model errors; the numerics). A
front across the obstacle's stiffness would prefer soft obstacles, which
nobody chooses, so the cases are grouped by their controller setting (the
values of the varied options whose role is `controller`, root attributes
varied_roles / sampled_roles, docs/options.md "Columns") and each setting is
one point: the worst case (largest force, largest error) over the other
varied options, the guarantee a designer gets. A setting with a failed case
or a missing value is left out. When the file varies controller options
only, each case is its own setting (the front over cases). Files without the
roles (written before them, or not by lwr-batch) take every varied option as
a controller option, and the title says so.

Points are coloured by the first numeric varied controller parameter (a
colour bar), else by strategy; filled: the task completed in every case of
the setting. The front is written to pareto_front.csv: the cases of each
setting (`name`, space-separated), its strategy, its controller parameters
and its worst-case metrics.
"""
import csv
import math
import os

import numpy as np

from .io import decode, fmt_value
from .style import cases, failed_note, plt, save

TRADEOFF = ("peak_contact_force_N", "max_position_error_m")


def pareto_front(x, y):
    """Indices of the points not dominated when minimising x and y, sorted by x."""
    order = sorted(range(len(x)), key=lambda i: (x[i], y[i]))
    front, best_y = [], math.inf
    for i in order:
        if y[i] < best_y:
            front.append(i)
            best_y = y[i]
    return front


def option_roles(f):
    """{option: role} from the root lists varied_roles and sampled_roles; None without them."""
    a = f.attrs
    if "varied_roles" not in a or "sampled_roles" not in a:
        return None
    roles = {}
    for names, values in (("varied_options", "varied_roles"), ("sampled_options", "sampled_roles")):
        keys = [decode(x) for x in np.atleast_1d(a.get(names, []))]
        vals = [decode(x) for x in np.atleast_1d(a[values])]
        roles.update(zip(keys, vals))
    return roles


def split_params(data):
    """(controller parameters, other parameters, roles known?) among the varied ones."""
    roles = option_roles(data.f)
    params = list(data.varied.values())
    if roles is None:
        return params, [], False
    ctrl = [p for p in params if roles.get(p.name, "controller") == "controller"]
    return ctrl, [p for p in params if p not in ctrl], True


class Settings:
    """The controller settings of a file: per setting its cases and worst-case metrics."""

    def __init__(self, data, ctrl):
        force, err = data.metric("peak_contact_force_N"), data.metric("max_position_error_m")
        done = data.metric("task_completed") if "task_completed" in data.metric_columns else np.full(data.n, np.nan)
        groups = {}
        for i in range(data.n):
            key = tuple(fmt_value(p.values[i]) for p in ctrl) if ctrl else (data.names[i],)
            groups.setdefault(key, []).append(i)
        self.members, self.force, self.err, self.done, self.excluded = [], [], [], [], 0
        for idx in groups.values():
            if not all(data.ok[i] and np.isfinite(force[i]) and np.isfinite(err[i]) for i in idx):
                self.excluded += 1
                continue
            self.members.append(idx)
            self.force.append(float(np.max(force[idx])))
            self.err.append(float(np.max(err[idx])))
            self.done.append(bool(np.all(done[idx] == 1)))
        self.force, self.err = np.array(self.force), np.array(self.err)


def color_points(ax, fig, data, st, ctrl, err_mm):
    """Scatter of the settings, coloured by the first numeric controller parameter, else by strategy."""
    first = [i[0] for i in st.members]
    numeric = [p for p in ctrl if p.numeric and len(p.levels()) > 1]
    done = np.array(st.done, dtype=bool)
    if numeric:
        p = numeric[0]
        v = np.array([p.values[i] for i in first])
        norm = plt.Normalize(float(np.min(v)), float(np.max(v)))
        cmap = plt.cm.viridis
        if done.any():
            ax.scatter(err_mm[done], st.force[done], c=v[done], cmap=cmap, norm=norm, s=34, zorder=3,
                       label=f"setting: task completed ({int(done.sum())})")
        if (~done).any():
            ax.scatter(err_mm[~done], st.force[~done], facecolors="none", edgecolors=cmap(norm(v[~done])), s=34,
                       zorder=3, label=f"setting: task not completed ({int((~done).sum())})")
        fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax).set_label(p.label())
        return
    strategies = data.strategies()
    names = [strategies[i] for i in first]
    colors = plt.cm.tab10(np.arange(10))
    for k, s in enumerate(dict.fromkeys(names)):
        sel = np.array([n == s for n in names])
        for want, face in ((True, colors[k % 10]), (False, "none")):
            pick = sel & (done == want)
            if pick.any():
                ax.scatter(err_mm[pick], st.force[pick], facecolors=face, edgecolors=colors[k % 10], s=34, zorder=3,
                           label=f"{s}: task {'' if want else 'not '}completed ({int(pick.sum())})")


def mark_front(ax, data, st, front, err_mm, ctrl):
    if not front:
        return
    ax.plot(err_mm[front], st.force[front], "k-", lw=1.2, drawstyle="steps-post", zorder=2)
    ax.scatter(err_mm[front], st.force[front], s=120, facecolors="none", edgecolors="k", lw=1.5, zorder=4,
               label=f"Pareto front ({len(front)} of {len(st.members)} settings)")
    if len(front) <= 8:
        for k in front:
            i = st.members[k][0]
            text = data.case_label(i, ctrl) if ctrl else data.names[i]
            right = err_mm[k] > 0.5 * (np.min(err_mm) + np.max(err_mm))  # text towards the middle: not clipped
            ax.annotate(text, (err_mm[k], st.force[k]), textcoords="offset points", xytext=(-8 if right else 8, 5),
                        ha="right" if right else "left", fontsize=7)


def write_front_csv(data, st, front, ctrl, out):
    strategies = data.strategies()
    with open(os.path.join(out, "pareto_front.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["name", "strategy"] + [p.name for p in ctrl] + ["max_position_error_m", "peak_contact_force_N"])
        for k in front:
            idx = st.members[k]
            w.writerow([" ".join(data.names[i] for i in idx), strategies[idx[0]]]
                       + [fmt_value(p.values[idx[0]]) for p in ctrl] + [repr(st.err[k]), repr(st.force[k])])


def tradeoff_title(data, st, others, known):
    title = f"trade-off: peak force vs position error ({len(st.members)} controller settings, {cases(data.n)})"
    if others:
        title += "\neach point: the worst case over " + ", ".join(p.name for p in others)
    elif not known:
        title += "\n(the file gives no option roles: every varied option taken as a controller option)"
    return title


def tradeoff_figure(data, out, formats):
    if data.summary is None or any(m not in data.metric_columns for m in TRADEOFF):
        return []
    ctrl, others, known = split_params(data)
    st = Settings(data, ctrl)
    err_mm = 1e3 * st.err
    fig, ax = plt.subplots(figsize=(8.2, 5.4))
    if others:
        ok = data.ok & np.isfinite(data.metric(TRADEOFF[0])) & np.isfinite(data.metric(TRADEOFF[1]))
        ax.scatter(1e3 * data.metric(TRADEOFF[1])[ok], data.metric(TRADEOFF[0])[ok], marker="x", s=14,
                   color="0.6", zorder=1, label=f"single cases ({int(ok.sum())})")
    color_points(ax, fig, data, st, ctrl, err_mm)
    front = pareto_front(list(err_mm), list(st.force))
    params = [p for p in ctrl if p.name != "strategy"]
    mark_front(ax, data, st, front, err_mm, ctrl)
    n_nan = int((data.ok & ~(np.isfinite(data.metric(TRADEOFF[0])) & np.isfinite(data.metric(TRADEOFF[1])))).sum())
    note = failed_note(int((~data.ok).sum()), n_nan)
    if st.excluded:
        note = (note + "; " if note else "") + f"{st.excluded} setting(s) with such a case excluded"
    ax.scatter([], [], s=0, label=note or "no case excluded")
    ax.set(xlabel="max position error (mm)", ylabel="peak contact force (N)")
    ax.set_title(tradeoff_title(data, st, others, known), fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    written = [save(fig, out, "tradeoff_force_vs_position_error", formats)]
    write_front_csv(data, st, front, params, out)
    return written
