#!/usr/bin/python3
"""docs/schema.md cannot fall behind the writer: files generated here with
lwr-sim (sensor model on, so q_meas/qd_meas exist) and lwr-batch (series and
summary-only, paper_test, and a shard and its merge when lwr-batch has
--shard) are walked with h5py, and every root attribute, group, dataset,
dataset attribute, events field, /summary field, /timing attribute or
/timing/cases field, and run attribute or /parameters field must be named in
docs/schema.md (run parameters: a row of docs/options.md); lwr-batch files
keep their runs' values in the tables only. The per-tick table's shapes, dtypes and units are compared
with the datasets' own, and with the field list of analysis/run_record.h
(names, order, shapes, dtypes, units; the datasets' `unit` and `description`
are the list's text); the `names` of `mode` are those of model/mode.h, those of
`contact_class` analysis/run_record.h's kContactClassNames.

Usage: test_schema_doc.py LWR-SIM LWR-BATCH SOURCE-DIR"""
import hashlib
import os
import re
import sys

import h5py

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import SHORT, check, finish, run as run_program, temp_dir, write  # noqa: E402

sim, batch, src = sys.argv[1], sys.argv[2], sys.argv[3]

with open(os.path.join(src, "docs", "schema.md"), encoding="utf-8") as fh:
    schema = fh.read()
with open(os.path.join(src, "docs", "options.md"), encoding="utf-8") as fh:
    options_text = fh.read()
options = {m.group(1) for m in re.finditer(r"^\|\s*`([^`]+)`\s*\|", options_text, re.M)}
# An indexed section (`| obstacle[4] |` in the Sections table) has the rows of instances 2..N too.
for m in re.finditer(r"^\|\s*([a-z_]+)\[(\d)\]\s*\|", options_text, re.M):
    section, count = m.group(1), int(m.group(2))
    options |= {f"{section}.{i}.{o.split('.', 1)[1]}" for o in list(options) if o.startswith(section + ".")
                for i in range(2, count + 1)}
documented = set(re.findall(r"`([^`]+)`", schema))
check(len(options) > 50, f"options.md table parsed ({len(options)} rows)")

# The per-tick table: | `name` | [N×7] (int32) | unit | ... |
TICK_ROW = re.compile(r"^\|\s*`(\w+)`\s*\|\s*\[([^\]]+)\]\s*(int32)?\s*\|\s*([^|]*?)\s*\|", re.M)
tick_table = {m.group(1): (m.group(2), m.group(3), m.group(4)) for m in TICK_ROW.finditer(schema)}
check(len(tick_table) >= 20, f"per-tick table parsed ({sorted(tick_table)})")


# The field list: X(name, type, "unit", "description", presence, value_names).
SHAPE_OF_TYPE = {"double": ("N", False), "int": ("N", True), "Vec3": ("N×3", False), "Vec6": ("N×6", False),
                 "Vec7": ("N×7", False), "LinkVec3": ("N×7×3", False),
                 "LinkPose": ("N×7×7", False),
                 "ObstacleVec3": ("N×4×3", False), "ObstacleInt": ("N×4", True)}
with open(os.path.join(src, "analysis", "run_record.h"), encoding="utf-8") as fh:
    header = fh.read()
start = header.index("#define LWR_RUN_RECORD_FIELDS(X)")
lines = []
for line in header[start:].splitlines()[1:]:
    lines.append(line.rstrip().rstrip("\\"))
    if not line.rstrip().endswith("\\"):
        break
body = " ".join(lines)
FIELD = re.compile(r'X\(\s*(\w+)\s*,\s*(\w+)\s*,\s*"([^"]*)"\s*,\s*"([^"]*)"\s*,\s*(\w+)\s*,\s*(\w+)\s*\)')
record = [m.groups() for m in FIELD.finditer(body)]
check(len(record) == body.count("X(") and len(record) >= 20, f"run_record.h field list parsed ({len(record)} fields)")
record_by_name = {r[0]: r for r in record}
check(list(record_by_name) == list(tick_table),
      f"per-tick table of schema.md {list(tick_table)} != field list of run_record.h {list(record_by_name)}")
with open(os.path.join(src, "model", "mode.h"), encoding="utf-8") as fh:
    mode_names = re.findall(r'"(\w+)"', re.search(r"kModeNames = \{([^}]*)\}", fh.read()).group(1))
check(len(mode_names) == 5, f"model/mode.h kModeNames parsed ({mode_names})")
with open(os.path.join(src, "analysis", "run_record.h"), encoding="utf-8") as fh:
    class_names = re.findall(r'"(\w+)"', re.search(r"kContactClassNames = \{([^}]*)\}", fh.read()).group(1))
check(class_names == ["none", "accidental", "intentional"], f"kContactClassNames parsed ({class_names})")
VALUE_NAMES = {"kModeNames": mode_names, "kContactClassNames": class_names}


def norm_unit(u):
    u = u.replace("·", "*").replace(" ", "")
    return "1" if u in ("-", "") else u


for name, ctype, unit, _, presence, value_names in record:
    if name not in tick_table:
        continue
    shape, is_int, doc_unit = tick_table[name]
    check(SHAPE_OF_TYPE.get(ctype) == (shape, bool(is_int)),
          f"{name}: run_record.h type {ctype}, schema.md says [{shape}] {is_int or ''}")
    check(norm_unit(unit) == norm_unit(doc_unit), f"{name}: run_record.h unit '{unit}', schema.md says '{doc_unit}'")
    check(presence in ("Always", "WithSensors"), f"{name}: presence {presence}")
    check(value_names == "kNoValueNames" or value_names in VALUE_NAMES, f"{name}: value names {value_names}")


def is_vlen_utf8_list(obj, name):
    """A 1-D attribute of variable-length UTF-8 strings."""
    aid = h5py.h5a.open(obj.id, name.encode())
    t = aid.get_type()
    return (isinstance(t, h5py.h5t.TypeStringID) and t.is_variable_str() and t.get_cset() == h5py.h5t.CSET_UTF8
            and len(aid.shape) == 1)


def doc(name, where):
    check(name in documented, f"{where}: '{name}' is not named in docs/schema.md")


def walk_timing(f, where, tables, run_names):
    """/timing's groups (lwr-sim: none) or lwr-batch's table /timing/cases."""
    for case, g in f["timing"].items():
        if isinstance(g, h5py.Dataset):  # /timing/cases
            check(tables and case == "cases", f"{where} /timing/{case}: only lwr-batch's /timing/cases is a table")
            check([x.decode() for x in g["name"]] == run_names, f"{where} /timing/cases rows are the runs'")
            for field in g.dtype.names:
                doc(field, f"{where} /timing/cases field")
            for k in g.attrs:
                doc(k, f"{where} /timing/cases attribute")
            continue
        check(case in f["runs"], f"{where} /timing/{case} names a run")
        for k in g.attrs:
            doc(k, f"{where} /timing/<case> attribute")


def walk_parameters(f, where, run_names, stored):
    """lwr-batch's /parameters: row i is case i, every field an option or named in schema.md."""
    p = f["parameters"]
    check([x.decode() for x in p["name"]] == run_names, f"{where} /parameters row i is /summary row i")
    for k in p.attrs:
        doc(k, f"{where} /parameters attribute")
    for field in p.dtype.names:
        check(field in options or field in documented, f"{where} /parameters field '{field}' unknown")
        dt = p.dtype[field]
        check(dt.kind == "S" and dt.itemsize >= 64 or dt.base == "<f8",
              f"{where} /parameters field '{field}': fixed-length string (>= 64 bytes), float64 or float64[N]")
    for k in ("model.file_sha256", "model.controller_file_sha256"):
        for sha in p[k]:
            check(sha.decode() in stored, f"{where} /parameters {k} names an entry of /model_files")


def walk_model_files(f, where):
    """/model_files: each entry named by the SHA-256 of its content (hashlib: an independent
    implementation); the caller checks that every run's hashes name one."""
    stored = f["model_files"]
    for sha, entry in stored.items():
        for k in entry.attrs:
            doc(k, f"{where} /model_files/<sha256> attribute")
        check(hashlib.sha256(entry.attrs["content"].encode("utf-8")).hexdigest() == sha,
              f"{where} /model_files/{sha}: the name is the SHA-256 of the content")
    return stored


def walk(path):
    with h5py.File(path, "r") as f:
        where = os.path.basename(path)
        for k in f.attrs:
            doc(k, f"{where} root attribute")
            if not isinstance(f.attrs[k], str):
                check(is_vlen_utf8_list(f, k), f"{where} root attribute '{k}': a string or a 1-D list of strings")
        for k in f:
            doc(f"/{k}" if f"/{k}" in documented else k, f"{where} top-level object")
        summary = f["summary"]
        for k in summary.attrs:
            doc(k, f"{where} /summary attribute")
        names = list(summary.dtype.names)
        params = names[names.index("name") + 1:names.index("status")]
        for field in names:
            if field in params:
                check(field in options or field in documented, f"{where} /summary parameter field '{field}' unknown")
            else:
                doc(field, f"{where} /summary field")
        metrics = set(names[names.index("status") + 1:])
        for k in f["timing"].attrs:
            doc(k, f"{where} /timing attribute")
        tables = "parameters" in f  # lwr-batch (docs/schema.md, "/parameters")
        run_names = [x.decode() for x in summary["name"]]
        walk_timing(f, where, tables, run_names)
        stored = walk_model_files(f, where)
        if tables:
            walk_parameters(f, where, run_names, stored)
        for run, g in f["runs"].items():
            if tables:
                check(run in run_names, f"{where} /runs/{run} is a row of /parameters")
                check(len(g.attrs) == 0, f"{where} /runs/{run}: no attributes in a file with tables")
                check("t" in g, f"{where} /runs/{run}: a batch's run group holds time series")
            for k in ("model.file_sha256", "model.controller_file_sha256"):
                if not tables:
                    check(g.attrs.get(k) in stored, f"{where} {run}: {k} names an entry of /model_files")
            for k in g.attrs:
                if k in metrics or k == "status":
                    doc(k, f"{where} run attribute")
                else:
                    check(k in options or k in documented, f"{where} run attribute '{k}': not in options.md or schema.md")
            n = g["t"].shape[0] if "t" in g else None
            if n is not None:
                for name, _, _, _, presence, _ in record:
                    check(name in g or presence == "WithSensors", f"{where} {run}: field '{name}' not written")
            for ds_name, ds in g.items():
                doc(ds_name, f"{where} run dataset")
                for k in ds.attrs:
                    doc(k, f"{where} dataset attribute ({ds_name})")
                if ds.dtype.names:  # events
                    for field in ds.dtype.names:
                        doc(field, f"{where} events field")
                    for kind in {x.decode() for x in ds["kind"]}:
                        doc(kind, f"{where} event kind")
                    continue
                if ds_name not in tick_table:
                    check(False, f"{where}: dataset '{ds_name}' is not a row of the per-tick table")
                    continue
                shape, is_int, unit = tick_table[ds_name]
                want = tuple(n if d == "N" else int(d) for d in shape.split("×"))
                check(ds.shape == want, f"{where} {run}/{ds_name}: shape {ds.shape}, schema.md says [{shape}]")
                check((ds.dtype == "<i4") if is_int else (ds.dtype == "<f8"), f"{where} {run}/{ds_name}: dtype {ds.dtype}")
                check(norm_unit(ds.attrs["unit"]) == norm_unit(unit),
                      f"{where} {run}/{ds_name}: unit '{ds.attrs['unit']}', schema.md says '{unit}'")
                field = record_by_name.get(ds_name)
                if field:
                    check(ds.attrs["unit"] == field[2] and ds.attrs["description"] == field[3],
                          f"{where} {run}/{ds_name}: unit/description are not those of run_record.h")
                    want_names = VALUE_NAMES.get(field[5])
                    check(("names" in ds.attrs) == (want_names is not None), f"{where} {run}/{ds_name}: `names`")
                    if want_names is not None and "names" in ds.attrs:
                        check(is_vlen_utf8_list(ds, "names"), f"{where} {run}/{ds_name}: names is a vlen UTF-8 list")
                        check(list(ds.attrs["names"]) == want_names,
                              f"{where} {run}/{ds_name}: names {list(ds.attrs['names'])} != {want_names}")
            if "status" in g.attrs:
                check(g.attrs["status"] == "ok" or g.attrs["status"].startswith("failed: "), f"{where} {run} status")
        check(f.attrs["schema_version"] == "2", f"{where}: schema_version 2 (the version schema.md describes)")
        check(tables == ("grid_file" in f.attrs), f"{where}: lwr-batch files, and only they, have /parameters")


with temp_dir() as tmp:
    def run(*cmd):
        r = run_program(*cmd, cwd=tmp)
        check(r.returncode == 0, f"{' '.join(cmd)}: exit {r.returncode} ({r.stderr[-500:]})")
        return r

    files = []
    sim_h5 = os.path.join(tmp, "sim.h5")
    run(sim, "--test", "2", "--sensors.tau_noise", "0.05", "--sensors.encoder_bits", "20", "-o", sim_h5)
    files.append(sim_h5)
    grid = write(os.path.join(tmp, "grid.ini"), "paper_test = 1, 3\n" + SHORT + "[obstacle]\nstiffness = 1e4, 2e4\n")
    for mode in ("series", "summary"):
        out = os.path.join(tmp, f"batch_{mode}.h5")
        run(batch, "--grid", grid, "-o", out, "--save", mode, "--quiet")
        files.append(out)
    # Shards and their merge hold attributes of their own: always checked.
    shards = [os.path.join(tmp, f"shard{k}.h5") for k in range(2)]
    for k, path in enumerate(shards):
        run(batch, "--grid", grid, "-o", path, "--shard", f"{k}/2", "--quiet")
    merged = os.path.join(tmp, "merged.h5")
    run(batch, "merge", merged, *shards)
    files += shards + [merged]
    for path in files:
        if os.path.isfile(path):
            walk(path)
        else:
            check(False, f"{path} not written")
    with h5py.File(sim_h5, "r") as f:
        check("q_meas" in f["runs/test2"], "the sensor model adds q_meas (so the walk saw it)")
        for name, _, _, _, presence, _ in record:
            check(name in f["runs/test2"], f"the sensor run writes every field of run_record.h ({name})")
    with h5py.File(files[1], "r") as f:
        check("paper_test" in f["summary"].dtype.names, "the grid's paper_test column was seen")

finish(f"schema.md names everything in {len(files)} generated files")
