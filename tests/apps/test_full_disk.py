#!/usr/bin/python3
"""A full disk: lwr-sim, lwr-batch merge and lwr-report writing onto a small
tmpfs that fills up at different moments of the write (before the file
exists, during the data, at the final flush). Each ends in exit 1 (never a
signal) with one line naming the output and the system's reason, and leaves
nothing behind: no output, no temporary. The same commands with room enough
write a readable file, so the failures above are the disk's. Also lwr-report
--out on a read-only file system (exit 2, nothing made).

Needs root to mount the tmpfs: otherwise, or when mounting fails, it prints
the reason and exits 77 (CTest: skipped)."""
import contextlib
import os
import subprocess
import sys

import h5py

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import SHORT, check, finish, run, temp_dir, write  # noqa: E402

SKIP = 77
sim, batch, report = sys.argv[1], sys.argv[2], sys.argv[3]
NO_SPACE = "No space left on device"


def skip(reason):
    print(f"SKIP: {reason}")
    sys.exit(SKIP)


@contextlib.contextmanager
def tmpfs(where, size_kb, filled=False, read_only=False):
    """A tmpfs of size_kb at `where` for the with block; `filled`: a filler file takes all of it."""
    os.makedirs(where, exist_ok=True)
    opts = f"size={size_kb}k" + (",ro" if read_only else "")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", where], capture_output=True, text=True)
    if r.returncode != 0:
        skip(f"mount -t tmpfs failed: {r.stderr.strip()}")
    try:
        if filled:
            fd = os.open(os.path.join(where, "filler"), os.O_WRONLY | os.O_CREAT)
            with contextlib.suppress(OSError):
                while os.write(fd, b"\0" * 4096) > 0:
                    pass
            os.close(fd)
        yield where
    finally:
        subprocess.run(["umount", where], check=True)


def failing(exe, *args):
    """exe with args, expected to fail writing. Under scripts/test-sanitizers.sh without leak
    checks: HDF5 1.10.8 loses its metadata accumulator and the file's cache when a write fails
    (third-party, the failure path only; its frames cannot be named in a suppression). Every
    other sanitizer check stays on, and the runs that succeed are leak-checked."""
    saved = os.environ.get("ASAN_OPTIONS")
    if saved is not None:
        os.environ["ASAN_OPTIONS"] = saved + ":detect_leaks=0"
    try:
        return run(exe, *args)
    finally:
        if saved is not None:
            os.environ["ASAN_OPTIONS"] = saved


def failed_cleanly(r, output, mount, what, extra=()):
    """Exit 1 (not a signal), one line naming `output` and the reason, nothing left in the mount."""
    err = r.stderr.strip()
    last = err.splitlines()[-1] if err else ""
    check(r.returncode == 1, f"{what}: exit 1 (got {r.returncode}; a negative code is a signal): {err[-600:]}")
    check(output in last and NO_SPACE in last, f"{what}: the message names {output} and {NO_SPACE!r}: {last!r}")
    check(all(line.startswith("lwr-") for line in err.splitlines()),
          f"{what}: only the program's own lines on stderr (no HDF5 dump): {err[-600:]!r}")
    left = sorted(set(os.listdir(mount)) - {"filler", *extra})
    check(left == [], f"{what}: nothing left behind (found {left})")


if os.geteuid() != 0:
    skip("not root: mounting a small tmpfs needs root")

with temp_dir() as tmp:
    mount = os.path.join(tmp, "disk")
    config = write(os.path.join(tmp, "short.ini"), SHORT)

    # lwr-sim: the paper's three tests (about 1.4 MB) onto disks that fill at different points.
    for size_kb, filled in [(64, True), (16, False), (96, False), (400, False), (1000, False)]:
        what = f"lwr-sim onto a {'full ' if filled else ''}{size_kb} KiB disk"
        with tmpfs(mount, size_kb, filled) as disk:
            out = os.path.join(disk, "out.h5")
            failed_cleanly(failing(sim, "-o", out), out, disk, what)
    with tmpfs(mount, 8192) as disk:  # room enough: the same command writes the file
        out = os.path.join(disk, "out.h5")
        r = run(sim, "-o", out)
        check(r.returncode == 0, f"lwr-sim with room: exit 0 (got {r.returncode}: {r.stderr[-300:]})")
        with h5py.File(out, "r") as f:
            check(list(f["runs"]) == ["test1", "test2", "test3"], "lwr-sim with room: the three runs")
        local = os.path.join(tmp, "sim.h5")
        with open(out, "rb") as src, open(local, "wb") as dst:
            dst.write(src.read())

    # lwr-batch merge of two shards (about 1 MB merged).
    grid = write(os.path.join(tmp, "g.ini"), SHORT + "[obstacle]\nstiffness = 1e4, 2e4, 3e4, 4e4\n")
    shards = [os.path.join(tmp, f"s{k}.h5") for k in (0, 1)]
    for k, shard in enumerate(shards):
        r = run(batch, "--grid", grid, "--shard", f"{k}/2", "-q", "-o", shard)
        check(r.returncode == 0, f"shard {k}/2 runs (got {r.returncode}: {r.stderr[-300:]})")
    for size_kb, filled in [(64, True), (256, False), (900, False)]:
        what = f"lwr-batch merge onto a {'full ' if filled else ''}{size_kb} KiB disk"
        with tmpfs(mount, size_kb, filled) as disk:
            merged = os.path.join(disk, "merged.h5")
            failed_cleanly(failing(batch, "merge", merged, *shards), merged, disk, what)
    with tmpfs(mount, 8192) as disk:
        merged = os.path.join(disk, "merged.h5")
        r = run(batch, "merge", merged, *shards)
        check(r.returncode == 0, f"merge with room: exit 0 (got {r.returncode}: {r.stderr[-300:]})")
        with h5py.File(merged, "r") as f:
            check(len(f["runs"]) == 4, "merge with room: the four runs")

    # lwr-report: the figures of the three runs (a few MB) onto small disks.
    for size_kb, filled in [(64, True), (128, False), (1024, False)]:
        what = f"lwr-report onto a {'full ' if filled else ''}{size_kb} KiB disk"
        with tmpfs(mount, size_kb, filled) as disk:
            figures = os.path.join(disk, "figures")
            failed_cleanly(failing(report, local, "--out", figures), figures, disk, what)
    with tmpfs(mount, 32768) as disk:
        figures = os.path.join(disk, "figures")
        r = run(report, local, "--out", figures, "--formats", "png")
        check(r.returncode == 0, f"lwr-report with room: exit 0 (got {r.returncode}: {r.stderr[-300:]})")
        check(os.path.isfile(os.path.join(figures, "summary.csv")), "lwr-report with room: summary.csv written")
        check(sorted(os.listdir(disk)) == ["figures"], f"lwr-report with room: only the folder ({os.listdir(disk)})")
    # A read-only place is bad input: exit 2, nothing made.
    with tmpfs(mount, 64, read_only=True) as disk:
        figures = os.path.join(disk, "figures")
        r = run(report, local, "--out", figures)
        err = r.stderr.strip()
        check(r.returncode == 2 and "--out" in err and "Read-only file system" in err and "\n" not in err,
              f"lwr-report --out on a read-only disk: exit 2, one line naming --out and the reason "
              f"(got {r.returncode}: {err!r})")
        check(os.listdir(disk) == [], "lwr-report --out read-only: nothing made")

finish("full disk: exit 1 naming the file and the reason, no signal, nothing left behind")
