#!/usr/bin/python3
"""lwr-report writes every figure and the CSV for an lwr-sim file, the CSV
round-trips the /summary table, and bad input exits 2."""
import csv
import math
import os
import sys

import h5py

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, finish, run, temp_dir  # noqa: E402 (this script's folder is on sys.path)

sim, report = sys.argv[1], sys.argv[2]

with temp_dir() as tmp:
    h5 = os.path.join(tmp, "one.h5")
    r = run(sim, "--test", "1", "-o", h5, cwd=tmp)
    check(r.returncode == 0, f"lwr-sim ran ({r.stderr})")
    out = os.path.join(tmp, "figs")
    r = run(report, h5, "--out", out)
    check(r.returncode == 0, f"lwr-report exits 0 ({r.stderr})")
    for fig in ("position_error", "orientation_error", "residuals", "torques", "contact_force", "scene"):
        for ext in ("png", "pdf"):
            path = os.path.join(out, f"test1_{fig}.{ext}")
            check(os.path.isfile(path) and os.path.getsize(path) > 5000, f"{path} written")
    csv_path = os.path.join(out, "summary.csv")
    rows = []
    if check(os.path.isfile(csv_path), "summary.csv written"):
        with open(csv_path) as fh:
            rows = list(csv.reader(fh))
    with h5py.File(h5, "r") as f:
        s = f["summary"][:]
        check(rows and rows[0] == list(s.dtype.names), "CSV header = /summary fields")
        for name, value in zip(s.dtype.names, s[0]):
            if len(rows) < 2:
                break
            cell = rows[1][rows[0].index(name)]
            if isinstance(value, bytes):
                check(cell == value.decode(), f"CSV {name}")
            else:
                v = float(cell)
                check((math.isnan(v) and math.isnan(value)) or v == float(value), f"CSV {name}: {cell} vs {value}")
    for args, needle in [([os.path.join(tmp, "none.h5")], "no such file"), ([h5, "--runs", "test9"], "--runs"),
                         ([h5, "--formats", "bmp"], "--formats")]:
        r = run(report, *args, "--out", os.path.join(tmp, "bad"))
        check(r.returncode == 2 and needle in r.stderr, f"{args}: exit 2 naming {needle!r} (got {r.returncode}: {r.stderr})")

finish("lwr-report: all checks passed")
