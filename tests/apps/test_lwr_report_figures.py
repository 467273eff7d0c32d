#!/usr/bin/python3
"""lwr-report's figures of the observer's accuracy, the joint limits and the
torque limits, on real lwr-sim runs, checked independently:

- the reference the observer figure draws (the observer's discrete filter of
  every torque the controller's model does not know, observer_figures.py)
  equals, to 1e-12 N·m, the same filter recomputed here with scipy.signal.lfilter
  from tau_ext, tau_stop and the run's attributes;
- r tracks that reference on a contact run and on a disturbance run within a
  bound from the observer's theory: per tick the observer sees the tick mean
  of τ_u, which differs from the trapezoid of the two rows by at most half
  their difference when τ_u is monotone over the tick; the filter (positive
  weights, sum ≤ 1) passes that bound on, filtered the same way; add 1e-3 N·m
  for the observer's own trapezoid quadrature of β = Cᵀq̇ − g (error
  Δt²/12 |β̈| ≤ 1e-3 N·m for |β̈| ≤ 1.2e4 N·m/s² at 1 kHz). A reference of
  zero (or a wrong J_Pᵀ F of the disturbance) breaks the bound by far;
- the joint-limit figure's ratios reach the metrics max_joint_position_ratio
  and max_joint_speed_ratio of the run (computed by the C++ metrics), the
  limits read from the model file stored in the output.

Usage: test_lwr_report_figures.py LWR-SIM LWR-REPORT SOURCE_DIR"""
import os
import sys

import h5py
import numpy as np
from scipy.signal import lfilter

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, figure_written, finish, run, temp_dir  # noqa: E402

sim, report, src = sys.argv[1], sys.argv[2], sys.argv[3]
sys.path.insert(0, os.path.join(src, "analysis", "report"))
from lwr_report import limits_figures, observer_figures  # noqa: E402
from lwr_report.run_model import RunModel  # noqa: E402

QUADRATURE_FLOOR_NM = 1e-3


def lfilter_reference(g):
    """The observer's filter of tau_ext + tau_stop, recomputed: r_0 = 0, then
    r_k = decay r_{k-1} + gain (u_{k-1} + u_k)/2 as a linear filter of the tick means."""
    a = g.attrs
    K = np.broadcast_to(np.asarray(a["observer.K_I"], dtype=float), (7,))
    x = K / float(a["control.rate"])
    decay = np.exp(-x)  # observer.filter = exact (the default; checked below)
    u = g["tau_ext"][:] + g["tau_stop"][:]
    mean = 0.5 * (u[1:] + u[:-1])
    ref = np.zeros_like(u)
    for j in range(7):
        ref[1:, j] = lfilter([1.0 - decay[j]], [1.0, -decay[j]], mean[:, j])
    return ref


def theory_bound(g, u):
    decay, gain = observer_figures.filter_coefficients(g.attrs)
    half_jump = np.vstack([np.zeros((1, 7)), 0.5 * np.abs(np.diff(u, axis=0))])
    bound = np.zeros_like(u)
    for k in range(1, len(u)):
        bound[k] = decay * bound[k - 1] + gain * half_jump[k]
    return bound + QUADRATURE_FLOOR_NM


def check_tracking(g, arm, what):
    ref, terms = observer_figures.observer_reference(g, arm)
    u, _ = observer_figures.unknown_torque(g, arm)
    r = g["r"][:]
    bound = theory_bound(g, u)
    ratio = (np.abs(r - ref) / bound).max(axis=0)
    check(np.all(ratio <= 1.0), f"{what}: |r - ref| within the observer bound per joint (ratio {np.round(ratio, 3)})")
    big = np.abs(ref).max(axis=0) > 0.5
    check(big.any() and np.all((np.abs(r) / bound).max(axis=0)[big] > 5),
          f"{what}: the bound is tight enough that r = 0 would fail it (joints {np.flatnonzero(big) + 1})")
    return ref, terms


with temp_dir() as tmp:
    contact = os.path.join(tmp, "contact.h5")
    r = run(sim, "--test", "2", "-o", contact, cwd=tmp)
    check(r.returncode == 0, f"lwr-sim --test 2 ran ({r.stderr})")
    dist = os.path.join(tmp, "dist.h5")
    r = run(sim, "--test", "1", "--obstacle.enabled", "false", "--disturbance.link", "4", "--disturbance.force",
            "0,0,-20", "--disturbance.point", "0,0.05,0.1", "--disturbance.torque", "0.5,0,0,1,0,0,0.2",
            "--disturbance.start", "0.2", "-o", dist, cwd=tmp)
    check(r.returncode == 0, f"lwr-sim with a disturbance ran ({r.stderr})")
    out = os.path.join(tmp, "figs")
    r = run(report, contact, "--out", out)
    check(r.returncode == 0, f"lwr-report exits 0 ({r.stderr})")
    for fig in ("observer_accuracy", "joint_limits", "torques", "scene", "residuals", "contact_force"):
        check(figure_written(out, f"test2_{fig}"), f"test2_{fig}.png/.pdf written")
    r = run(report, dist, "--out", os.path.join(tmp, "figs_dist"), "--formats", "png")
    check(r.returncode == 0 and figure_written(os.path.join(tmp, "figs_dist"), "test1_observer_accuracy", ("png",)),
          f"observer figure of the disturbance run ({r.stderr})")

    with h5py.File(contact, "r") as f:
        g = f["runs"]["test2"]
        check(g.attrs["observer.filter"] == "exact", "the default observer filter is exact")
        model = RunModel(g)
        check("stored in the output" in model.source, f"limits from the stored model file ({model.source})")
        ref, terms = check_tracking(g, model.arm, "test 2 (contact)")
        diff = float(np.abs(ref - lfilter_reference(g)).max())
        check(diff <= 1e-12, f"the figure's filtered tau_ext equals scipy's lfilter of the file's rows ({diff:.3g} N·m)")
        check(terms == ["tau_ext"], f"test 2: only the contacts are unknown torques ({terms})")
        # Joint limits: the figure's ratios and the C++ metrics agree.
        pos = np.abs(limits_figures.position_ratio(g["q"][:], model.q_min, model.q_max)).max()
        spd = np.abs(g["qd"][:] / model.qd_max).max()
        for name, v in (("max_joint_position_ratio", pos), ("max_joint_speed_ratio", spd)):
            check(abs(v - float(g.attrs[name])) <= 1e-12, f"{name}: figure {v!r} vs metric {float(g.attrs[name])!r}")
        # The torque limits drawn are those the run saturated at: |tau| never exceeds them and
        # touches them where saturated_ticks says it did.
        tau = np.abs(g["tau"][:])
        check(np.all(tau <= model.tau_max), "applied |tau| within the model file's torque limits")
        at_limit = int(np.any(np.abs(g["tau_cmd"][:]) > model.tau_max, axis=1).sum())
        check(at_limit == int(g.attrs["saturated_ticks"]), f"ticks beyond the limits {at_limit} = saturated_ticks")
    with h5py.File(dist, "r") as f:
        g = f["runs"]["test1"]
        model = RunModel(g)
        ref, terms = check_tracking(g, model.arm, "disturbance run")
        check(terms == ["disturbance"], f"disturbance run: the disturbance is the unknown torque ({terms})")
        late = g["t"][:] > 0.35  # the step at disturbance.start has faded through the filter (15 time constants)
        err = float(np.abs(g["r"][:][late] - ref[late]).max())
        check(err <= QUADRATURE_FLOOR_NM, f"after the step, r = filtered J_P^T F + torque to {err:.3g} N·m")

finish("lwr-report figures: all checks passed")
