#!/usr/bin/python3
"""The report's file contract, on synthetic files (synthetic.py): what a batch
varies, samples and tabulates is read from the root attributes varied_options,
sampled_options, parameter_columns and parameter_units, the mode names from
the attribute names of /runs/<run>/mode; a file without one of them, or with
inconsistent ones, is refused with exit 2 naming the attribute, and nothing
is written. The loader (analysis/report/lwr_report/io.py) is checked directly,
the rest through lwr-report.

Usage: test_lwr_report_io.py SOURCE-DIR LWR-REPORT"""
import contextlib
import io
import os
import sys

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from synthetic import BATCH_ATTRIBUTES, MODE_NAMES, string_array, write_batch, write_sim  # noqa: E402
from testlib import check, figure_written, finish, run, temp_dir  # noqa: E402

src, report = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(src, "analysis", "report"))
from lwr_report import cli  # noqa: E402
from lwr_report.io import BatchData, ReportInputError, mode_names  # noqa: E402

PARAMS = ["monitor.r_low_scale", "sensors.tau_noise", "obstacle.radius"]
UNITS = {"monitor.r_low_scale": "-", "sensors.tau_noise": "N*m", "obstacle.radius": "m"}
VARIED = ["strategy", "monitor.r_low_scale", "sensors.tau_noise", "obstacle.center"]


def rows():
    out = []
    for i in range(8):
        out.append({"name": f"case-{i:04d}", "monitor.r_low_scale": [0.5, 1.0][i % 2], "sensors.tau_noise": [0, 0.5][i // 4],
                    "obstacle.radius": 0.05, "status": "ok", "peak_contact_force_N": 80.0 + i,
                    "max_position_error_m": 0.02 - 0.001 * i, "false_alarm_count": float(i % 3)})
    return out


def run_attrs(r):
    i = int(r["name"][-4:])
    return {"strategy": ["relax", "reflex"][(i // 2) % 2], "obstacle.center": np.array([0.4, 0.0, 0.6 + 0.01 * (i // 4)])}


def refused(path, needles, what, launcher=False):
    """lwr-report exits 2 naming every needle and writes nothing. Through the
    launcher, or (faster: no interpreter start) its main() in this process."""
    out = path + "_figures"
    args = [path, "--out", out, "--formats", "png"]
    if launcher:
        r = run(report, *args)
        code, err = r.returncode, r.stderr
    else:
        buf = io.StringIO()
        with contextlib.redirect_stderr(buf), contextlib.redirect_stdout(io.StringIO()):
            code = cli.main(args)
        err = buf.getvalue()
    check(code == 2 and all(n in err for n in needles), f"{what}: exit 2 naming {needles} (got {code}: {err.strip()})")
    check(not os.path.exists(out), f"{what}: nothing written")


def loader_error(path):
    with h5py.File(path, "r") as f:
        try:
            BatchData(f, path)
        except ReportInputError as e:
            return str(e)
    return None


def check_batch_loader(tmp):
    path = os.path.join(tmp, "batch.h5")
    write_batch(path, PARAMS, rows(), "(grid text: not read)", run_attrs=run_attrs, varied=VARIED, units=UNITS)
    with h5py.File(path, "r") as f:
        check(f.attrs["sampled_options"].shape == (0,), "an empty list is a (0,) string array")
        d = BatchData(f, path)
        check(d.batch and d.param_columns == PARAMS and d.units == UNITS and d.sampled == [],
              f"batch description read ({d.param_columns}, {d.units}, {d.sampled})")
        check(d.varied_options == VARIED, f"varied_options in grid order: {d.varied_options}")
        check(list(d.varied) == ["monitor.r_low_scale", "sensors.tau_noise", "strategy", "obstacle.center"],
              f"varied: parameter columns first, then the other varied options; obstacle.radius (one value) "
              f"left out ({list(d.varied)})")
        check(d.metric_columns == ["peak_contact_force_N", "max_position_error_m", "false_alarm_count"],
              f"metrics: every numeric column that is not a parameter ({d.metric_columns})")
        noise, strategy, centre = d.varied["sensors.tau_noise"], d.varied["strategy"], d.varied["obstacle.center"]
        check(noise.numeric and noise.unit == "N*m" and noise.label() == "sensors.tau_noise (N*m)",
              f"column unit from parameter_units: {noise.label()}")
        check(not strategy.numeric and list(strategy.values[:4]) == ["relax", "relax", "reflex", "reflex"],
              f"strategy from the run attributes: {list(strategy.values)}")
        check(not centre.numeric and centre.values[4] == "0.4,0,0.61", f"a vector option as text: {centre.values[4]}")
    # Monte Carlo: the sampled options.
    mc = os.path.join(tmp, "mc.h5")
    write_batch(mc, ["obstacle.stiffness"], [{"name": f"case-{i:04d}", "obstacle.stiffness": 1e4 + i, "status": "ok",
                                              "peak_contact_force_N": 1.0 * i} for i in range(6)],
                "", varied=[], sampled=["obstacle.stiffness"])
    with h5py.File(mc, "r") as f:
        d = BatchData(f, mc)
        check(d.sampled == ["obstacle.stiffness"] and list(d.varied) == ["obstacle.stiffness"], "sampled_options read")
    return path


def check_old_and_bad_batches(tmp, good):
    for key in BATCH_ATTRIBUTES:
        path = os.path.join(tmp, f"without_{key}.h5")
        write_batch(path, PARAMS, rows(), "", run_attrs=run_attrs, varied=VARIED, units=UNITS, omit=(key,))
        e = loader_error(path)
        check(e is not None and f"no attribute '{key}'" in e, f"a batch file without {key} is refused: {e}")
        refused(path, [f"'{key}'", path], f"lwr-report on a batch file without {key}", launcher=key == "varied_options")
    bad_units = os.path.join(tmp, "bad_units.h5")
    write_batch(bad_units, PARAMS, rows(), "", run_attrs=run_attrs, varied=VARIED, units=UNITS)
    with h5py.File(bad_units, "a") as f:
        string_array(f, "parameter_units", ["-"])
    refused(bad_units, ["parameter_units", "one unit per column"], "parameter_units shorter than parameter_columns")
    bad_column = os.path.join(tmp, "bad_column.h5")
    write_batch(bad_column, PARAMS, rows(), "", run_attrs=run_attrs, varied=VARIED, units=UNITS)
    with h5py.File(bad_column, "a") as f:
        string_array(f, "parameter_columns", PARAMS[:2] + ["obstacle.stiffness"])
    refused(bad_column, ["parameter_columns", "obstacle.stiffness", "not /summary columns"], "a column /summary lacks")
    not_strings = os.path.join(tmp, "not_strings.h5")
    write_batch(not_strings, PARAMS, rows(), "", run_attrs=run_attrs, varied=VARIED, units=UNITS)
    with h5py.File(not_strings, "a") as f:
        f.attrs["varied_options"] = np.array([1.0, 2.0])
    refused(not_strings, ["varied_options", "1-D array of strings"], "varied_options of numbers")
    # The good file: the analysis figures, and --heatmap over a column and a run attribute.
    out = os.path.join(tmp, "good")
    r = run(report, good, "--out", out, "--formats", "png", "--heatmap", "peak_contact_force_N:sensors.tau_noise:strategy")
    check(r.returncode == 0, f"lwr-report on the synthetic batch exits 0 ({r.stderr})")
    for fig in ("tradeoff_force_vs_position_error", "heatmap_peak_contact_force_N__sensors.tau_noise__strategy",
                "detection_roc"):
        check(figure_written(out, fig, formats=("png",)), f"synthetic batch: {fig}.png")
    r = run(report, good, "--out", os.path.join(tmp, "bad"), "--heatmap", "peak_contact_force_N:obstacle.radius:strategy")
    check(r.returncode == 2 and "'obstacle.radius' is not a varied parameter" in r.stderr,
          f"a parameter column with one value is not varied ({r.stderr})")


def check_mode_names(tmp):
    n = 400
    standard = np.repeat(np.arange(5, dtype="<i4"), n // 5)
    custom = np.r_[np.zeros(n // 2), np.ones(n // 2)].astype("<i4")
    path = os.path.join(tmp, "sim.h5")
    write_sim(path, {"std": (standard, MODE_NAMES), "custom": (custom, ["free", "braking"])})
    with h5py.File(path, "r") as f:
        check(mode_names(path, "std", f["runs/std"]) == MODE_NAMES, "mode names read from the attribute")
        check(mode_names(path, "custom", f["runs/custom"]) == ["free", "braking"], "any mode names, none hard-coded")
    # The figures of a run whose modes have names the report has never seen (the
    # paper's modes are drawn by apps.lwr_report on a real file).
    out = os.path.join(tmp, "sim_figs")
    r = run(report, path, "--out", out, "--formats", "png", "--runs", "custom")
    check(r.returncode == 0, f"lwr-report on runs with mode names exits 0 ({r.stderr})")
    for fig in ("position_error", "orientation_error", "residuals", "torques", "contact_force", "scene"):
        check(figure_written(out, f"custom_{fig}", formats=("png",)), f"custom_{fig}.png written")
    old = os.path.join(tmp, "old_sim.h5")
    write_sim(old, {"test1": (standard, None)})
    refused(old, ["/runs/test1/mode", "'names'"], "a run whose mode has no names", launcher=True)
    r = run(report, old, "--out", os.path.join(tmp, "old_none"), "--run-figures", "none")
    check(r.returncode == 0, f"--run-figures none does not need the mode names ({r.stderr})")
    short = os.path.join(tmp, "short_names.h5")
    write_sim(short, {"test1": (standard, MODE_NAMES[:3])})
    refused(short, ["/runs/test1/mode", "mode value 4 has no name"], "a mode value without a name")


with temp_dir() as tmp:
    good = check_batch_loader(tmp)
    check_old_and_bad_batches(tmp, good)
    check_mode_names(tmp)

finish("lwr-report file contract: all checks passed")
