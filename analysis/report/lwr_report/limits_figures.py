"""The joints against their limits (the run's model file, run_model.py):
positions as (q_j − m_j)/h_j, m_j the middle and h_j the half-width of joint
j's range, and speeds as q̇_j / q̇_max,j, so that ±1 is the limit on both
panels (the metrics max_joint_position_ratio and max_joint_speed_ratio of
docs/schema.md are the largest |value| of these curves). The legend gives
each joint's limit in degrees and its largest ratio."""
import numpy as np

from .style import DEG_PER_RAD, JOINT_COLORS, plt, save


def limit_lines(ax, limits, label):
    """Dashed ±limit_j in joint j's colour; one legend entry for them all."""
    for j, v in enumerate(limits):
        for sign in (1, -1):
            ax.axhline(sign * v, color=JOINT_COLORS[j], ls="--", lw=0.8,
                       label=label if (j == 0 and sign == 1) else None)


def position_ratio(q, q_min, q_max):
    middle, half = 0.5 * (q_min + q_max), 0.5 * (q_max - q_min)
    return (q - middle) / half


def joint_limits_figure(s, out, formats):
    """None for a run without q and qd (files written by hand)."""
    if "q" not in s.g or "qd" not in s.g:
        return None
    m = s.model
    pos = position_ratio(s.g["q"][:], m.q_min, m.q_max)
    speed = s.g["qd"][:] / m.qd_max
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9.5, 6.2), sharex=True)
    for ax, ratio, what in ((ax1, pos, "position"), (ax2, speed, "speed")):
        s.shade(ax)
        for j in range(7):
            if what == "position":
                lim = f"[{DEG_PER_RAD * m.q_min[j]:.0f}, {DEG_PER_RAD * m.q_max[j]:.0f}]°"
            else:
                lim = f"±{DEG_PER_RAD * m.qd_max[j]:.0f}°/s"
            peak = float(np.max(np.abs(ratio[:, j]))) if len(ratio) else float("nan")
            ax.plot(s.t, ratio[:, j], color=JOINT_COLORS[j], label=f"q{'d' if what == 'speed' else ''}_{j + 1} "
                    f"{lim}, max {peak:.2f}")
        for v in (1.0, -1.0):
            ax.axhline(v, color="k", ls="--", lw=1.0, label="limit" if v > 0 else None)
        top = max(1.1, float(np.max(np.abs(ratio))) * 1.05 if ratio.size else 1.1)
        ax.set_ylim(-top, top)
        s.legend(ax, fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    ax1.set(ylabel="(q − middle) / half-range")
    ax1.set_title(s.heading(f"joints against their limits\n(limits: {m.source})"), fontsize=10)
    ax2.set(ylabel="qd / qd_max", xlabel="t (s)")
    return save(fig, out, f"{s.name}_joint_limits", formats)
