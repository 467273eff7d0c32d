"""Equality of lwr-batch files, read with h5py (not the project's reader):
shared by test_lwr_batch.py, test_lwr_batch_shards.py and test_slurm.py.
/timing (wall times, hosts, workers) and the root attributes that describe the
invocation (created_utc, command_line) are never compared (design.md sec. 7)."""
import h5py
import numpy as np

IGNORED_ROOT = {"created_utc", "command_line"}


def attrs_equal(a, b):
    if set(a.keys()) != set(b.keys()):
        return False
    for k in a.keys():
        x, y = a[k], b[k]
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            x, y = np.asarray(x), np.asarray(y)
            numeric = x.dtype.kind in "fc" and y.dtype.kind in "fc"  # NaN == NaN only where NaN exists
            if not np.array_equal(x, y, equal_nan=numeric):  # lists of strings (mode names) too
                return False
        elif isinstance(x, float) and np.isnan(x):
            if not (isinstance(y, float) and np.isnan(y)):
                return False
        elif x != y:
            return False
    return True


def differences(path_a, path_b, skip_root=IGNORED_ROOT):
    """Every dataset and attribute outside /timing, bit for bit (NaN == NaN)."""
    out = []
    with h5py.File(path_a, "r") as a, h5py.File(path_b, "r") as b:
        ra = {k: v for k, v in a.attrs.items() if k not in skip_root}
        rb = {k: v for k, v in b.attrs.items() if k not in skip_root}
        if not attrs_equal(ra, rb):
            out.append(f"root attributes {sorted(set(ra) ^ set(rb)) or 'values'}")
        if list(a["runs"].keys()) != list(b["runs"].keys()):
            out.append(f"run lists {list(a['runs'].keys())} != {list(b['runs'].keys())}")
            return out
        sa, sb = a["summary"][:], b["summary"][:]
        if sa.dtype != sb.dtype or sa.tobytes() != sb.tobytes():
            out.append("/summary")
        for name in a["runs"]:
            ga, gb = a["runs"][name], b["runs"][name]
            if not attrs_equal(dict(ga.attrs), dict(gb.attrs)):
                out.append(f"{name} attributes")
            if sorted(ga.keys()) != sorted(gb.keys()):
                out.append(f"{name} datasets")
                continue
            for ds in ga:
                if ga[ds][()].tobytes() != gb[ds][()].tobytes() or ga[ds].dtype != gb[ds].dtype:
                    out.append(f"{name}/{ds}")
                elif not attrs_equal(dict(ga[ds].attrs), dict(gb[ds].attrs)):  # unit, description
                    out.append(f"{name}/{ds} attributes")
    return out
