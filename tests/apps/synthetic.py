"""Synthetic result files written with h5py in the layout of lwr-sim and
lwr-batch (docs/schema.md), for report tests that need cases a real batch
cannot give cheaply (a detection study, Monte-Carlo samples, failed cases) or
files without the self-description (as written before it existed).

The self-description the report reads:
- root attributes of lwr-batch files: varied_options, sampled_options,
  parameter_columns, parameter_units, each a 1-D array of variable-length
  UTF-8 strings (shape (0,) when empty);
- attribute names of /runs/<run>/mode: names[v] = the name of mode value v.
"""
import h5py
import numpy as np

STRING = h5py.string_dtype("utf-8")
BATCH_ATTRIBUTES = ("varied_options", "sampled_options", "parameter_columns", "parameter_units")
# As the C++ collision monitor spells them (strategies/collision_monitor.cpp, modeName).
MODE_NAMES = ["tracking", "reacting", "relaxed", "aborted", "stopped"]


def string_array(obj, key, values):
    """Attribute key = 1-D array of variable-length UTF-8 strings (shape (0,) when empty)."""
    values = list(values)
    obj.attrs.create(key, np.array(values, dtype=object), shape=(len(values),), dtype=STRING)


def write_root(f, grid_text, n_cases):
    for k, v in (("software_version", "0.1.0"), ("git_commit", "test"), ("created_utc", "2026-01-01T00:00:00Z"),
                 ("command_line", "synthetic"), ("schema_version", "1"), ("grid_file", grid_text),
                 ("batch_cases", str(n_cases)), ("batch_assembled", str(n_cases))):
        f.attrs.create(k, v, dtype=STRING)


def write_batch(path, params, rows, grid_text, run_attrs=None, varied=None, sampled=(), units=None, omit=()):
    """A batch-like file: root attributes, /runs/<name> attributes only, /summary.

    params: the parameter columns of /summary; rows: dicts with name, status,
    parameters and metrics; varied: varied_options (default: params, plus
    strategy when run_attrs gives it); sampled: sampled_options; units: the
    unit of each parameter column (default "-"); omit: attributes of
    BATCH_ATTRIBUTES not to write (a file from before they existed)."""
    metrics = [k for k in rows[0] if k not in params and k not in ("name", "status")]
    dt = np.dtype([("name", "S64")] + [(p, "<f8") for p in params] + [("status", "S64")] + [(m, "<f8") for m in metrics])
    table = np.zeros(len(rows), dtype=dt)
    units = units or {}
    description = {"varied_options": list(varied) if varied is not None else [p for p in params if p not in sampled],
                   "sampled_options": list(sampled), "parameter_columns": list(params),
                   "parameter_units": [units.get(p, "-") for p in params]}
    with h5py.File(path, "w") as f:
        write_root(f, grid_text, len(rows))
        for key in BATCH_ATTRIBUTES:
            if key not in omit:
                string_array(f, key, description[key])
        runs = f.create_group("runs")
        for i, r in enumerate(rows):
            g = runs.create_group(r["name"])
            for k, v in (run_attrs(r) if run_attrs else {}).items():
                g.attrs.create(k, v, dtype=STRING) if isinstance(v, str) else g.attrs.create(k, v)
            for p in params:
                g.attrs[p] = r[p]
            g.attrs.create("status", r["status"], dtype=STRING)
            for m in metrics:
                g.attrs[m] = r[m]
            table[i]["name"] = r["name"].encode()
            table[i]["status"] = r["status"].encode()
            for k in params + metrics:
                table[i][k] = r[k]
        f.create_dataset("summary", data=table)
        f.create_group("timing")


def write_series(g, n, mode, mode_names=MODE_NAMES, contact_from=None):
    """The per-tick datasets the run figures read, for n ticks of 1 ms (SI units).
    mode: n int32 values; mode_names: the mode dataset's attribute names (None: none)."""
    t = 1e-3 * np.arange(n)
    s = np.sin(2 * np.pi * t)[:, None]
    g["t"] = t
    ds = g.create_dataset("mode", data=np.asarray(mode, dtype="<i4"))
    if mode_names is not None:
        string_array(ds, "names", mode_names)
    g["q"] = 0.3 * s * np.ones((1, 7))
    g["e_pos"] = 1e-3 * s * np.ones((1, 3))
    g["e_ori"] = 1e-3 * s * np.ones((1, 3))
    g["r"] = s * np.arange(1, 8)
    g["tau"] = 10 * s * np.ones((1, 7))
    x_d = np.zeros((n, 6))
    x_d[:, 0], x_d[:, 2] = 0.4 + 0.1 * t, 0.6
    g["x_d"] = x_d
    force, pen, link = np.zeros((n, 7, 3)), np.zeros((n, 7)), np.zeros(n, dtype="<i4")
    if contact_from is not None:  # link 4 touches from tick contact_from on
        force[contact_from:, 3, 0] = 50.0 * np.arange(1, n - contact_from + 1) / (n - contact_from)
        pen[contact_from:, 3] = 1e-3
        link[contact_from:] = 4
    g["contact_force"], g["penetration"], g["contact_link"] = force, pen, link


def write_sim(path, runs):
    """An lwr-sim-like file: runs = {name: (mode values, mode names or None)}, with time series."""
    with h5py.File(path, "w") as f:
        for k, v in (("software_version", "0.1.0"), ("git_commit", "test"), ("schema_version", "1")):
            f.attrs.create(k, v, dtype=STRING)
        for name, (mode, names) in runs.items():
            g = f.create_group(f"runs/{name}")
            write_series(g, len(mode), mode, names, contact_from=len(mode) // 2)
            g.attrs["obstacle.center"] = np.array([0.45, 0.0, 0.6])
            g.attrs["obstacle.radius"] = 0.05
            g.attrs["monitor.r_low"] = np.array([2, 2, 1, 1, 1, 0.4, 0.4])
            g.attrs.create("status", "ok", dtype=STRING)
