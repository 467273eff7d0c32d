"""Figures of one run (the paper's Figs. 2-12) and of several runs side by side.

Per run: position error, orientation error, residuals with the thresholds
drawn, control torques with the torque limits, contact force with the contact
link, the scene (scene_figures.py), the observer's accuracy
(observer_figures.py) and the joints against their limits
(limits_figures.py). The collision monitor's mode intervals are shaded by
mode name (style.MODE_SHADES), the names read from the file, and each
shaded mode the run visits has a legend entry. Titles name the run and, in a
batch, its values of the varied options (run_title).
"""
import numpy as np
from matplotlib.patches import Patch

from .io import decode, label_of, mode_names
from .limits_figures import joint_limits_figure, limit_lines
from .observer_figures import observer_figure
from .run_model import RunModel
from .scene_figures import scene_figure
from .style import JOINT_COLORS, MODE_SHADES, OTHER_MODE_SHADE, plt, save

RUN_FIGURES = ("position_error", "orientation_error", "residuals", "torques", "contact_force", "scene",
               "observer_accuracy", "joint_limits")


def mode_shade(name):
    return MODE_SHADES.get(name, OTHER_MODE_SHADE)


def mark_modes(ax, t, mode, names):
    """Shades each interval of constant mode whose name has a shade."""
    if len(t) == 0:
        return
    changes = np.flatnonzero(np.diff(mode)) + 1
    for a, b in zip(np.r_[0, changes], np.r_[changes, len(t)]):
        shade = mode_shade(names[mode[a]])
        if shade is not None:
            ax.axvspan(t[a], t[min(b, len(t) - 1)], color=shade, lw=0, zorder=0)


class RunSeries:
    """The per-tick datasets of one run that its figures share, its model (run_model.py) and
    its title: the run's name and, in a batch, the values of what the batch varies."""

    def __init__(self, path, name, g):
        self.name, self.g = name, g
        self.t = g["t"][:]
        self.mode = g["mode"][:]
        self.mode_names = mode_names(path, name, g)
        self.model = RunModel(g)
        self.title = run_title(name, g)
        self.values = run_values(g)

    def heading(self, what):
        """A figure's title: `NAME: WHAT`, and in a batch a second line with the run's values."""
        return f"{self.name}: {what}" + (f"\n{self.values}" if self.values else "")

    def title_size(self):
        return 10 if self.values else 12

    def shade(self, ax):
        mark_modes(ax, self.t, self.mode, self.mode_names)

    def axes(self, figsize):
        fig, ax = plt.subplots(figsize=figsize)
        self.shade(ax)
        return fig, ax

    def shaded_modes(self):
        """The names of the shaded modes this run visits, in order of mode value."""
        seen = sorted(set(int(v) for v in np.unique(self.mode)))
        return [self.mode_names[v] for v in seen if mode_shade(self.mode_names[v]) is not None]

    def mode_handles(self):
        return [Patch(color=mode_shade(n), label=f"mode {n}") for n in self.shaded_modes()]

    def mode_labels(self):
        return [f"mode {n}" for n in self.shaded_modes()]

    def legend(self, ax, outside=False, **kw):
        """The axes' legend with the shaded modes added (the shading explained); outside: right
        of the axes, for legends long enough to hide the curves."""
        handles, labels = ax.get_legend_handles_labels()
        if outside:
            kw.update(loc="center left", bbox_to_anchor=(1.01, 0.5), ncol=1)
        ax.legend(handles + self.mode_handles(), labels + self.mode_labels(), **kw)


def run_values(g):
    """In a batch file (root attributes varied_options, sampled_options) the run's values of
    the varied and sampled options, `obstacle.stiffness=1e+05, strategy=relax`; else ""."""
    root = g.file.attrs
    keys = []
    for key in ("varied_options", "sampled_options"):
        if key in root:
            keys += [decode(x) for x in np.atleast_1d(root[key])]
    return ", ".join(f"{k}={label_of(g.attrs[k])}" for k in dict.fromkeys(keys) if k in g.attrs)


def run_title(name, g):
    """NAME, and in a batch its values: `case-0003 (obstacle.stiffness=1e+05, strategy=relax)`."""
    values = run_values(g)
    return f"{name} ({values})" if values else name


def position_error_figure(s, out, formats):
    fig, ax = s.axes((7, 3.2))
    for i, c in enumerate("xyz"):
        ax.plot(s.t, 1e3 * s.g["e_pos"][:, i], label=f"e_{c}")
    ax.set(xlabel="t (s)", ylabel="position error (mm)")
    ax.set_title(s.heading("position error"), fontsize=s.title_size())
    s.legend(ax, ncol=3, fontsize=8)
    return save(fig, out, f"{s.name}_position_error", formats)


def orientation_error_figure(s, out, formats):
    fig, ax = s.axes((7, 3.2))
    for i, c in enumerate(["phi_1 (z)", "phi_2 (y)", "phi_3 (x)"]):
        ax.plot(s.t, np.degrees(s.g["e_ori"][:, i]), label=c)
    ax.set(xlabel="t (s)", ylabel="orientation error (deg)")
    ax.set_title(s.heading("orientation error (ZYX of R R0^T)"), fontsize=s.title_size())
    s.legend(ax, ncol=3, fontsize=8)
    return save(fig, out, f"{s.name}_orientation_error", formats)


def residuals_figure(s, out, formats):
    fig, ax = s.axes((8.4, 3.6))
    r = s.g["r"][:]
    a = s.g.attrs
    for j in range(7):
        ax.plot(s.t, r[:, j], color=JOINT_COLORS[j], label=f"r_{j + 1}")
    if "r_low" in s.g:  # the thresholds the monitor used, per tick (dynamic thresholds)
        rlow_t = s.g["r_low"][:]
        for j in range(7):
            ax.plot(s.t, rlow_t[:, j], color=JOINT_COLORS[j], ls=":", lw=0.8)
            ax.plot(s.t, -rlow_t[:, j], color=JOINT_COLORS[j], ls=":", lw=0.8)
    else:
        rlow = np.atleast_1d(a.get("monitor.r_low", np.zeros(7)))
        for j in range(7):
            ax.axhline(rlow[j], color=JOINT_COLORS[j], ls=":", lw=0.8)
            ax.axhline(-rlow[j], color=JOINT_COLORS[j], ls=":", lw=0.8)
    for key, style in (("monitor.r_relax", "--"), ("monitor.r_abort", "-.")):
        v = float(a.get(key, 0.0))
        if v > 0:
            ax.axhline(v, color="k", ls=style, lw=1, label=key.split(".")[1])
            ax.axhline(-v, color="k", ls=style, lw=1)
    ax.set(xlabel="t (s)", ylabel="residual r (N m)")
    ax.set_title(s.heading("residuals (dotted: r_low)"), fontsize=s.title_size())
    s.legend(ax, outside=True, fontsize=7)
    return save(fig, out, f"{s.name}_residuals", formats)


def torques_figure(s, out, formats):
    fig, ax = s.axes((8.4, 3.6))
    tau = s.g["tau"][:]
    for j in range(7):
        ax.plot(s.t, tau[:, j], color=JOINT_COLORS[j], label=f"tau_{j + 1}")
    limit_lines(ax, s.model.tau_max, "torque limits\n(dashed, joint colours)")
    ax.set(xlabel="t (s)", ylabel="torque (N m)")
    ax.set_title(s.heading("applied control torques (dashed: limits ±tau_max,j)"), fontsize=s.title_size())
    s.legend(ax, outside=True, fontsize=7)
    return save(fig, out, f"{s.name}_torques", formats)


def iso15066_verdict(ax, attrs):
    """The run's ISO/TS 15066 verdict (docs/schema.md), when it has a body region: the
    transient force limit F_T as a dashed line and the ratios as text."""
    verdict = attrs.get("iso15066_verdict")
    if verdict is None or str(verdict) == "n/a":
        return
    ratio = float(attrs["iso15066_force_ratio"])
    if ratio > 0:
        limit = float(attrs["iso15066_peak_force_N"]) / ratio
        ax.axhline(limit, color="0.4", ls="--", lw=1, label="ISO/TS 15066 transient limit")
        ax.set_ylim(top=max(ax.get_ylim()[1], 1.2 * limit))  # room for the text above the line
    names = ("force", "pressure", "energy", "speed")
    values = [float(attrs.get(f"iso15066_{n}_ratio", np.nan)) for n in names]
    text = ", ".join(f"{n} {v:.2f}" for n, v in zip(names, values) if np.isfinite(v))
    ax.text(0.01, 0.97, f"ISO/TS 15066 {attrs['iso15066_region']}: {verdict} ({text})", transform=ax.transAxes,
            va="top", fontsize=8, color="firebrick" if str(verdict) == "fail" else "darkgreen")


def contact_force_figure(s, out, formats):
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 4.2), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    s.shade(ax1)
    f = np.linalg.norm(s.g["contact_force"][:], axis=2)
    for j in range(7):
        if f[:, j].max() > 0:
            ax1.plot(s.t, f[:, j], color=JOINT_COLORS[j], label=f"link {j + 1}")
    ax1.set(ylabel="contact force (N)")
    ax1.set_title(s.heading("contact force"), fontsize=s.title_size())
    iso15066_verdict(ax1, s.g.attrs)
    if f.max() > 0 or s.shaded_modes():
        s.legend(ax1, fontsize=8)
    ax2.step(s.t, s.g["contact_link"][:], where="post", color="k")
    ax2.set(xlabel="t (s)", ylabel="link", yticks=range(0, 8), ylim=(-0.5, 7.5))
    return save(fig, out, f"{s.name}_contact_force", formats)


def run_figures(s, arm, out, formats):
    """Every figure of one run (RunSeries) its datasets allow; returns their names."""
    names = [position_error_figure(s, out, formats), orientation_error_figure(s, out, formats),
             residuals_figure(s, out, formats), torques_figure(s, out, formats),
             contact_force_figure(s, out, formats), scene_figure(s, arm, out, formats),
             observer_figure(s, s.model.arm, out, formats), joint_limits_figure(s, out, formats)]
    return [n for n in names if n is not None]


def comparison_figure(runs, out, formats):
    """Peak contact force, |e_pos| and |e_ori| of several runs ((name, group) pairs) over time."""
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
    return save(fig, out, "comparison", formats)
