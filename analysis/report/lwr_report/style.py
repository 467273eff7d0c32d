"""How the report draws: labels, units and scale factors of the /summary
metrics, colours, and the one figure writer (save) every figure goes through.

Values are SI in the file (docs/schema.md); the axes show mm, degrees, ms and
N·m where that reads better. Joints and links are numbered 1..7.
"""
import math
import os
import re

import matplotlib

matplotlib.use("Agg")  # files only, no display: before pyplot is imported anywhere
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

JOINT_COLORS = plt.cm.tab10(np.arange(7))  # joint / link j is JOINT_COLORS[j - 1]

# Shading of a mode interval in the time-series figures, by the mode's name (the
# names come from the file: attribute `names` of /runs/<run>/mode). None: not
# shaded (the normal mode); a name not listed here gets OTHER_MODE_SHADE.
MODE_SHADES = {"tracking": None, "reacting": "#fff2cc", "relaxed": "#dde8ff", "aborted": "#ffd9d9",
               "stopped": "#e6e6e6"}
OTHER_MODE_SHADE = "#f0e0f0"

DEG_PER_RAD = 180.0 / math.pi

# /summary metric name: (label, factor from the stored SI value, unit on the axis)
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
    "max_orientation_error_rad": ("max orientation error", DEG_PER_RAD, "deg"),
    "final_orientation_error_rad": ("final orientation error", DEG_PER_RAD, "deg"),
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
# Metrics not listed above: the unit from the name's SI suffix (units are in
# the names, docs/schema.md), longest suffix first.
SUFFIX_UNITS = (("_m_per_s", 1.0, "m/s"), ("_Nm", 1.0, "N·m"), ("_N", 1.0, "N"), ("_rad", DEG_PER_RAD, "deg"),
                ("_m", 1e3, "mm"), ("_s", 1.0, "s"))


def metric_display(name):
    """(label, factor, unit) of a /summary metric."""
    if name in METRICS:
        return METRICS[name]
    m = re.fullmatch(r"free_motion_residual_rms_Nm_(\d)", name)
    if m:
        return (f"free-motion RMS of r_{m.group(1)}", 1.0, "N·m")
    for suffix, factor, unit in SUFFIX_UNITS:
        if name.endswith(suffix):
            return (name[: -len(suffix)].replace("_", " "), factor, unit)
    return (name, 1.0, "-")


def metric_label(name):
    label, _, unit = metric_display(name)
    return f"{label} ({unit})"


def cases(n):
    return f"{n} case" if n == 1 else f"{n} cases"


def failed_note(n_failed, n_nan):
    """What a figure left out, for its legend ("" when nothing)."""
    parts = []
    if n_failed:
        parts.append(f"{cases(n_failed)} failed, excluded")
    if n_nan:
        parts.append(f"{cases(n_nan)} without a value, excluded")
    return "; ".join(parts)


def save(fig, out, name, formats, rect=None, layout=True):
    """Writes OUT/NAME.<format> for every format and closes the figure; returns NAME.
    layout=False: the caller placed the axes (tight_layout ignores 3-D axis labels)."""
    if not layout:
        pass
    elif rect is None:
        fig.tight_layout()
    else:
        fig.tight_layout(rect=rect)
    for fmt in formats:
        fig.savefig(os.path.join(out, f"{name}.{fmt}"), dpi=120)
    plt.close(fig)
    return name
