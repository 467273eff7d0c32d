"""The observer's accuracy: the residual r against what it estimates.

The momentum observer (eq. 7, strategies/momentum_observer.h) is a
first-order filter, ṙ = K_I (τ_u − r) (eq. 8), of every joint torque τ_u the
controller's model does not know. In a run that is (docs/schema.md,
docs/options.md):
  - tau_ext, the contacts' Σ J_Kᵀ F_K;
  - tau_stop, the joint end stops;
  - the disturbance: disturbance.torque, and J_Pᵀ disturbance.force at
    disturbance.point of disturbance.link (its DH frame), from
    disturbance.start on;
  - the plant's friction −f(q̇) less the part the observer models,
    observer.friction_scale · f (model/joint_friction.h).
Model errors (model.controller_*, model.rotor_inertia_scale) and sensor
noise are not torques of the plant and are not in τ_u: with them r differs
from the reference by what they cause.

The reference is discrete as the observer is: over the tick [t_{k−1}, t_k]
the observer sees the mean of τ_u (its τ̂_k), taken here as the trapezoid
of the rows k−1 and k, and r_k = decay·r_{k−1} + gain·τ̂_k with the
coefficients of observer.filter (explicit, implicit, exact) from
observer.K_I and control.rate; r_0 = 0 as the observer's first tick.
"""
import math

import numpy as np

from .style import JOINT_COLORS, plt, save

FILTERS = ("explicit", "implicit", "exact")


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def filter_coefficients(attrs):
    """(decay, gain) per joint of the observer's discrete filter (strategies/momentum_observer.cpp)."""
    a = np.broadcast_to(np.asarray(attrs["observer.K_I"], dtype=float), (7,)) / float(attrs["control.rate"])
    kind = _text(attrs.get("observer.filter", "exact"))
    if kind == "explicit":
        return 1.0 - a, a
    if kind == "implicit":
        return 1.0 / (1.0 + a), a / (1.0 + a)
    if kind == "exact":
        decay = np.exp(-a)
        return decay, 1.0 - decay
    raise ValueError(f"observer.filter '{kind}' is not one of {', '.join(FILTERS)}")


def friction(attrs, qd):
    """f(q̇) of the plant (model/joint_friction.h), N·m, rows of qd."""
    fv = np.broadcast_to(np.asarray(attrs.get("friction.viscous", 0.0), dtype=float), (7,))
    fc = np.broadcast_to(np.asarray(attrs.get("friction.coulomb", 0.0), dtype=float), (7,))
    eps = float(attrs.get("friction.smoothing", 0.01))
    return fv * qd + fc * np.tanh(qd / eps)


def point_force_torque(arm, q, link, point, force):
    """J_Pᵀ F: the joint torques of a world force F at a point of link `link` (1..7) given in
    its DH frame; standard DH, joint i turns about z_{i−1} through o_{i−1}."""
    frames = arm.frames(q)
    p = frames[link - 1][:3, :3] @ point + frames[link - 1][:3, 3]
    tau = np.zeros(7)
    for i in range(link):
        T = np.eye(4) if i == 0 else frames[i - 1]
        tau[i] = np.cross(T[:3, 2], p - T[:3, 3]) @ force
    return tau


def disturbance_torque(g, arm):
    """The disturbance's joint torque per row, N·m (zero before disturbance.start)."""
    a, t = g.attrs, g["t"][:]
    out = np.zeros((len(t), 7))
    on = t >= float(a.get("disturbance.start", 0.0))
    out[on] += np.broadcast_to(np.asarray(a.get("disturbance.torque", 0.0), dtype=float), (7,))
    link = int(a.get("disturbance.link", 0))
    force = np.asarray(a.get("disturbance.force", np.zeros(3)), dtype=float)
    if link and np.any(force != 0):
        q, point = g["q"][:], np.asarray(a["disturbance.point"], dtype=float)
        for k in np.flatnonzero(on):
            out[k] += point_force_torque(arm, q[k], link, point, force)
    return out


def unknown_torque(g, arm):
    """τ_u per row (N·m): every plant torque the controller's model does not know, and the
    names of the terms that are not zero in this run."""
    terms = {"tau_ext": g["tau_ext"][:]}
    if "tau_stop" in g:
        terms["tau_stop"] = g["tau_stop"][:]
    terms["disturbance"] = disturbance_torque(g, arm)
    scale = float(g.attrs.get("observer.friction_scale", 0.0))
    terms["friction"] = -(1.0 - scale) * friction(g.attrs, g["qd"][:])
    total = sum(terms.values())
    return total, [k for k, v in terms.items() if np.any(v != 0)]


def filtered(u, decay, gain):
    """The observer's filter applied to τ_u: r_ref,0 = 0, r_ref,k = decay r_ref,k−1 + gain (u_{k−1} + u_k)/2."""
    ref = np.zeros_like(u)
    for k in range(1, len(u)):
        ref[k] = decay * ref[k - 1] + gain * 0.5 * (u[k - 1] + u[k])
    return ref


def observer_reference(g, arm):
    """(r_ref per row, the terms of τ_u present): what the residual of run group g estimates."""
    u, terms = unknown_torque(g, arm)
    decay, gain = filter_coefficients(g.attrs)
    return filtered(u, decay, gain), terms


NEEDS = ("r", "q", "qd", "tau_ext")  # datasets; and the attributes observer.K_I, control.rate


def observer_figure(s, arm, out, formats):
    """Per joint: r and the filtered unknown torque (top), and their difference (bottom);
    None for a run without the datasets and attributes it needs (files written by hand)."""
    if any(k not in s.g for k in NEEDS) or any(k not in s.g.attrs for k in ("observer.K_I", "control.rate")):
        return None
    r = s.g["r"][:]
    ref, terms = observer_reference(s.g, arm)
    fig, axes = plt.subplots(4, 4, figsize=(12, 7.2), sharex=True, gridspec_kw={"height_ratios": [3, 1.4, 3, 1.4]})
    for j in range(7):
        top, bottom = axes[2 * (j // 4)][j % 4], axes[2 * (j // 4) + 1][j % 4]
        s.shade(top)
        top.plot(s.t, ref[:, j], color="k", lw=1.6, label="filtered τ_u")
        top.plot(s.t, r[:, j], color=JOINT_COLORS[j], lw=1.0, ls="--", label="r")
        top.set_title(f"joint {j + 1}", fontsize=9)
        bottom.plot(s.t, r[:, j] - ref[:, j], color=JOINT_COLORS[j], lw=0.9)
        err = float(np.max(np.abs(r[:, j] - ref[:, j]))) if len(r) else math.nan
        bottom.set_title(f"r − ref, max |.| = {err:.2g} N·m", fontsize=7)
        if j % 4 == 0:
            top.set_ylabel("torque (N·m)")
            bottom.set_ylabel("N·m")
    axes[1][3].set_xlabel("t (s)")
    for j in range(3, 7):
        axes[3][j % 4].set_xlabel("t (s)")
    top_last, bottom_last = axes[2][3], axes[3][3]
    top_last.axis("off")
    bottom_last.axis("off")
    handles, labels = axes[0][0].get_legend_handles_labels()
    top_last.legend(handles + s.mode_handles(), labels + s.mode_labels(), loc="center", fontsize=8)
    what = " + ".join(terms) if terms else "nothing (zero in this run)"
    fig.suptitle(f"{s.title}: observer accuracy, r against the first-order filter of τ_u = {what}\n"
                 f"(K_I, observer.filter = {_text(s.g.attrs.get('observer.filter', 'exact'))}, "
                 f"at control.rate = {float(s.g.attrs['control.rate']):g} Hz)", fontsize=10)
    return save(fig, out, f"{s.name}_observer_accuracy", formats, rect=(0, 0, 1, 0.93))
