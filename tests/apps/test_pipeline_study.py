#!/usr/bin/python3
"""lwr-batch --study pipeline --quick end to end, read with h5py (not the project's reader):

- --jobs 1 and --jobs 2 give identical files outside /timing, /study/pipeline included;
- /summary holds one case per placed contact and noise level (columns target_link, contact,
  noise_level; sensors.tau_noise and sensors.q_noise the level's values in the run attributes);
- the confusion matrices and the per-group medians of /study/pipeline are recomputed here from
  the raw /summary columns with numpy, independently of the project's code, and must be equal;
- with ideal sensors (level 0) contacts on links 2 and 3 are isolated as link 2 (one line on this arm);
- lwr-report draws the pipeline figures; every attribute and field is named in docs/schema.md;
- bad input: --shard with it (exit 2, nothing written).
Usage: test_pipeline_study.py LWR_BATCH LWR_REPORT SOURCE_DIR"""
import os
import re
import sys

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, differences, figure_written, finish, run, run_attrs, temp_dir  # noqa: E402

batch, report, src = sys.argv[1:4]
TAU, QN = [0.0, 0.05, 0.2], [0.0, 1e-5, 1e-4]
SCORES = [("isolation_accuracy_median", "isolation_accuracy"),
          ("identification_error_median", "identification_error_median"),
          ("identification_error_filtered_median", "identification_error_filtered_median"),
          ("contact_point_error_m_median", "contact_point_error_m"),
          ("classification_accuracy_median", "classification_accuracy"),
          ("detection_delay_s_median", "detection_delay_s")]


def same(a, b):
    """Equal up to rounding: numpy interpolates a median from the upper value, the program from the lower."""
    return (np.isnan(a) and np.isnan(b)) or abs(a - b) <= 1e-14 * max(abs(a), abs(b))


def median(values):
    v = np.array([x for x in values if np.isfinite(x)])
    return float(np.quantile(v, 0.5)) if v.size else np.nan


def check_against_summary(path):
    with h5py.File(path, "r") as f:
        s = f["summary"][:]
        g = f["study/pipeline"]
        confusion, groups = g["confusion"][:], g["groups"][:]
        attrs = dict(g.attrs)
    scored = np.isfinite(s["true_link_mode"]) & (s["true_link_mode"] >= 1)
    row = np.where(scored, s["true_link_mode"], s["target_link"]).astype(int)
    col = np.where(scored, s["isolated_link_mode"], 8).astype(int)
    levels = sorted({int(v) for v in s["noise_level"]})
    check(levels == [0, 1, 2], f"noise levels {levels}")
    check(len(confusion) == 7 * len(levels), f"confusion rows {len(confusion)}")
    for c in confusion:
        lv, tl = int(c["noise_level"]), int(c["true_link"])
        want = [int(np.sum((s["noise_level"] == lv) & (row == tl) & (col == j))) for j in range(9)]
        check(list(c["cases"]) == want, f"level {lv} link {tl}: {list(c['cases'])} in the file, {want} recomputed")
        check(c["tau_noise_Nm"] == TAU[lv] and c["q_noise_rad"] == QN[lv], f"level {lv} noise values")
    check(len(groups) == 8 * len(levels), f"group rows {len(groups)}")
    for gr in groups:
        lv, link = int(gr["noise_level"]), int(gr["link"])
        sel = (s["noise_level"] == lv) & ((row == link) if link else True)
        check(gr["cases"] == np.sum(sel) and gr["scored_cases"] == np.sum(sel & scored),
              f"level {lv} link {link}: counts {gr['cases']}, {gr['scored_cases']}")
        for key, metric in SCORES:
            want = median(s[metric][sel & scored])
            check(same(gr[key], want), f"level {lv} link {link}: {key} {gr[key]!r} in the file, {want!r} recomputed")
    placed = np.array(attrs["placed_per_link"])
    check(np.sum(placed) * len(levels) == len(s), f"placed {placed} x levels = {len(s)} cases")
    check(np.all(placed + np.array(attrs["not_placed_per_link"]) == attrs["contacts_per_link"]), f"counts {attrs}")
    return s, confusion, groups


with temp_dir() as tmp:
    one, two = os.path.join(tmp, "one.h5"), os.path.join(tmp, "two.h5")
    r1 = run(batch, "--study", "pipeline", "--quick", "--jobs", "1", "-q", "-o", one)
    r2 = run(batch, "--study", "pipeline", "--quick", "--jobs", "2", "-q", "-o", two)
    check(r1.returncode in (0, 1) and r2.returncode == r1.returncode, f"quick study runs: {r1.stderr} {r2.stderr}")
    d = differences(one, two)
    check(not d, f"--jobs 1 vs 2 differ: {d}")
    with h5py.File(one, "r") as a, h5py.File(two, "r") as b:
        for ds in ("confusion", "groups"):
            check(a["study/pipeline"][ds][()].tobytes() == b["study/pipeline"][ds][()].tobytes(),
                  f"/study/pipeline/{ds} differs between --jobs 1 and 2")
    s, confusion, groups = check_against_summary(one)
    with h5py.File(one, "r") as f:
        for i, name in enumerate(x.decode() for x in s["name"]):
            a = run_attrs(f, name)
            lv = int(s["noise_level"][i])
            check(a["sensors.tau_noise"] == TAU[lv] and a["sensors.q_noise"] == QN[lv], f"{name}: noise of level {lv}")
    # Ideal sensors: links 2 and 3 are one line on this arm, reported as link 2 (docs/pipeline.md);
    # every scored case is in the matrix once.
    for c in confusion:
        if c["noise_level"] == 0 and c["true_link"] in (2, 3):
            check(c["cases"][2] == np.sum(c["cases"][:8]), f"link {c['true_link']} row: {c['cases']}")
    check(sum(np.sum(c["cases"]) for c in confusion) == len(s), "every case counted once")

    with open(os.path.join(src, "docs", "schema.md"), encoding="utf-8") as fh:
        documented = set(re.findall(r"`([^`]+)`", fh.read()))
    with h5py.File(one, "r") as f:
        g = f["study/pipeline"]
        names = list(g.attrs) + list(g) + list(g["confusion"].dtype.names) + list(g["groups"].dtype.names)
        names += ["target_link", "contact", "noise_level"]
        check(not [n for n in names if n not in documented],
              f"not in docs/schema.md: {[n for n in names if n not in documented]}")
    check("pipeline study (seed 1, 1 contacts per link)" in r1.stdout, f"printed: {r1.stdout[-400:]}")

    figs = os.path.join(tmp, "figs")
    r = run(report, one, "--out", figs, "--run-figures", "none", "--formats", "png")
    check(r.returncode == 0, f"lwr-report: {r.stderr}")
    for name in ("pipeline_confusion", "pipeline_errors"):
        check(figure_written(figs, name, formats=("png",)), f"lwr-report: {name}.png")
    check(os.path.isfile(os.path.join(figs, "pipeline_groups.csv")), "lwr-report: pipeline_groups.csv")

    bad = os.path.join(tmp, "bad.h5")
    r = run(batch, "--study", "pipeline", "--quick", "--shard", "0/2", "-o", bad)
    check(r.returncode == 2 and "--shard" in r.stderr, f"--shard: exit {r.returncode}, {r.stderr}")
    check(not os.path.exists(bad), "--shard: no file written")

finish("pipeline study: --jobs 1 = --jobs 2, /study/pipeline recomputed from /summary, figures drawn")
