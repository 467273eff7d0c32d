"""Figures of one run (the paper's Figs. 2-12) and of several runs side by side.

Per run: position error, orientation error, residuals with the thresholds
drawn, control torques, contact force with the contact link, and the scene
(the paper's Fig. 1: the arm's capsules and the sphere at t = 0, at first
contact and at peak force). The collision monitor's mode intervals are shaded
by mode name (style.MODE_SHADES), the names read from the file.
"""
import numpy as np

from .io import mode_names
from .style import JOINT_COLORS, MODE_SHADES, OTHER_MODE_SHADE, plt, save

RUN_FIGURES = ("position_error", "orientation_error", "residuals", "torques", "contact_force", "scene")


def mark_modes(ax, t, mode, names):
    """Shades each interval of constant mode whose name has a shade."""
    if len(t) == 0:
        return
    changes = np.flatnonzero(np.diff(mode)) + 1
    for a, b in zip(np.r_[0, changes], np.r_[changes, len(t)]):
        shade = MODE_SHADES.get(names[mode[a]], OTHER_MODE_SHADE)
        if shade is not None:
            ax.axvspan(t[a], t[min(b, len(t) - 1)], color=shade, lw=0, zorder=0)


class RunSeries:
    """The per-tick datasets of one run that its figures share."""

    def __init__(self, path, name, g):
        self.name, self.g = name, g
        self.t = g["t"][:]
        self.mode = g["mode"][:]
        self.mode_names = mode_names(path, name, g)

    def axes(self, figsize):
        fig, ax = plt.subplots(figsize=figsize)
        mark_modes(ax, self.t, self.mode, self.mode_names)
        return fig, ax


def position_error_figure(s, out, formats):
    fig, ax = s.axes((7, 3.2))
    for i, c in enumerate("xyz"):
        ax.plot(s.t, 1e3 * s.g["e_pos"][:, i], label=f"e_{c}")
    ax.set(xlabel="t (s)", ylabel="position error (mm)", title=f"{s.name}: position error")
    ax.legend(ncol=3, fontsize=8)
    return save(fig, out, f"{s.name}_position_error", formats)


def orientation_error_figure(s, out, formats):
    fig, ax = s.axes((7, 3.2))
    for i, c in enumerate(["phi_1 (z)", "phi_2 (y)", "phi_3 (x)"]):
        ax.plot(s.t, np.degrees(s.g["e_ori"][:, i]), label=c)
    ax.set(xlabel="t (s)", ylabel="orientation error (deg)", title=f"{s.name}: orientation error (ZYX of R R0^T)")
    ax.legend(ncol=3, fontsize=8)
    return save(fig, out, f"{s.name}_orientation_error", formats)


def residuals_figure(s, out, formats):
    fig, ax = s.axes((7, 3.6))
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
    ax.set(xlabel="t (s)", ylabel="residual r (N m)", title=f"{s.name}: residuals (dotted: r_low)")
    ax.legend(ncol=5, fontsize=7)
    return save(fig, out, f"{s.name}_residuals", formats)


def torques_figure(s, out, formats):
    fig, ax = s.axes((7, 3.6))
    tau = s.g["tau"][:]
    for j in range(7):
        ax.plot(s.t, tau[:, j], color=JOINT_COLORS[j], label=f"tau_{j + 1}")
    ax.set(xlabel="t (s)", ylabel="torque (N m)", title=f"{s.name}: applied control torques")
    ax.legend(ncol=7, fontsize=7)
    return save(fig, out, f"{s.name}_torques", formats)


def contact_force_figure(s, out, formats):
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 4.2), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    f = np.linalg.norm(s.g["contact_force"][:], axis=2)
    for j in range(7):
        if f[:, j].max() > 0:
            ax1.plot(s.t, f[:, j], color=JOINT_COLORS[j], label=f"link {j + 1}")
    ax1.set(ylabel="contact force (N)", title=f"{s.name}: contact force")
    if f.max() > 0:
        ax1.legend(fontsize=8)
    ax2.step(s.t, s.g["contact_link"][:], where="post", color="k")
    ax2.set(xlabel="t (s)", ylabel="link", yticks=range(0, 8), ylim=(-0.5, 7.5))
    return save(fig, out, f"{s.name}_contact_force", formats)


def scene_ticks(s):
    """(title, tick) of the scene's panels: t = 0, first contact and peak force."""
    f = np.linalg.norm(s.g["contact_force"][:], axis=2).max(axis=1)
    pen = s.g["penetration"][:].max(axis=1)
    ticks = [("t = 0", 0)]
    if (pen > 0).any():
        ticks.append((f"first contact, t = {s.t[np.argmax(pen > 0)]:.3f} s", int(np.argmax(pen > 0))))
        ticks.append((f"peak force, t = {s.t[np.argmax(f)]:.3f} s", int(np.argmax(f))))
    return ticks


def scene_figure(s, arm, out, formats):
    q = s.g["q"][:]
    a = s.g.attrs
    centre = np.array(a["obstacle.center"])
    radius = float(a["obstacle.radius"])
    ticks = scene_ticks(s)
    fig = plt.figure(figsize=(4.2 * len(ticks), 4.4))
    u, v = np.mgrid[0:2 * np.pi:24j, 0:np.pi:12j]
    for i, (label, k) in enumerate(ticks):
        ax = fig.add_subplot(1, len(ticks), i + 1, projection="3d")
        for link, p0, p1, r in arm.capsule_segments(q[k]):
            ax.plot(*zip(p0, p1), color=JOINT_COLORS[link - 1], lw=max(2.0, 120 * r), solid_capstyle="round",
                    label=f"link {link}" if i == 0 else None)
        if a.get("obstacle.enabled", 1.0):
            ax.plot_surface(centre[0] + radius * np.cos(u) * np.sin(v), centre[1] + radius * np.sin(u) * np.sin(v),
                            centre[2] + radius * np.cos(v), color="tab:red", alpha=0.6)
        path = s.g["x_d"][:, :3]
        ax.plot(path[:, 0], path[:, 1], path[:, 2], "k--", lw=1)
        ax.set(xlim=(-0.1, 0.9), ylim=(-0.6, 0.6), zlim=(0, 1.0), xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
        ax.set_box_aspect((1.0, 1.2, 1.0))
        ax.view_init(elev=20, azim=-130)
        ax.set_title(label, fontsize=9)
    fig.legend(loc="lower center", ncol=7, fontsize=7)
    return save(fig, out, f"{s.name}_scene", formats)


def run_figures(s, arm, out, formats):
    """Every figure of one run (RunSeries); returns their names."""
    return [position_error_figure(s, out, formats), orientation_error_figure(s, out, formats),
            residuals_figure(s, out, formats), torques_figure(s, out, formats),
            contact_force_figure(s, out, formats), scene_figure(s, arm, out, formats)]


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
