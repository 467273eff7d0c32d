#!/usr/bin/python3
"""A robot's own defaults (model/robots/NAME/NAME.ini; docs/options.md, "A
robot's defaults") end to end.

Per robot (panda, iiwa14): `lwr-sim --robot NAME` runs the paper's three tests
(exit 0) from a start inside the URDF's limits by 0.1 rad (the limits read
from the URDF with xml.etree, q from the recorded row 0), its first contact
on link 4 (from the recorded ground truth `contact_link`, not from a verdict),
detected (max_j |r_j| / r_low,j > 1 in the recorded residual within 20 ms of
that contact), test 1 never relaxed, test 2 relaxed and never aborted, test
3 aborted, each after the detection; r_low 1 % of the URDF's efforts and
r_relax, r_abort those of the file's [paper_tests]; the file itself stored
in /model_files under its SHA-256 (hashlib). The default run (no robot) keeps
the table's start (docs/options.md's row) and records no defaults file.
The layers: robot file < --scenario file < command line, and the command
line's robot over the scenario file's. A grid varying model.robot gives each
case its robot's scene and thresholds; `lwr-batch --study claims --quick
--robot panda` runs on the Panda's thresholds. Bad lines of a defaults file
exit 2 naming the file, line and option."""
import hashlib
import os
import re
import shutil
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, finish, run, temp_dir, write  # noqa: E402

sim, batch, robots, options_md = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3]), sys.argv[4]
MARGIN = 0.1  # rad: the start inside the limits by this much (lwr-scene-search --random's margin)


def urdf_limits(name):
    root = ET.parse(os.path.join(robots, name, name + ".urdf")).getroot()
    lims = [j.find("limit") for j in root.iter("joint") if j.get("type") == "revolute"]
    return (np.array([float(l.get("lower")) for l in lims]), np.array([float(l.get("upper")) for l in lims]),
            np.array([float(l.get("effort")) for l in lims]))


def ini_values(text):
    """section.name -> value text of an INI file (comments dropped)."""
    out, section = {}, ""
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line.startswith("["):
            section = line.strip("[]") + "."
        elif "=" in line:
            k, v = (s.strip() for s in line.split("=", 1))
            out[section + k] = v
    return out


def vec(text):
    return np.array([float(x) for x in text.split(",")])


def check_robot(name, tmp):
    out = os.path.join(tmp, name + ".h5")
    r = run(sim, "--robot", name, "-o", out, cwd=tmp)
    if not check(r.returncode == 0, f"lwr-sim --robot {name} exits 0 ({r.stderr[-400:]})"):
        return
    lo, hi, effort = urdf_limits(name)
    text = open(os.path.join(robots, name, name + ".ini"), encoding="utf-8").read()
    ini = ini_values(text)
    sha = hashlib.sha256(text.encode()).hexdigest()
    with h5py.File(out, "r") as f:
        check(sha in f["model_files"] and f["model_files"][sha].attrs["content"] == text,
              f"{name}: /model_files holds {name}.ini by its SHA-256")
        for test in ("test1", "test2", "test3"):
            g, where = f["runs"][test], f"{name}/{test}"
            a = g.attrs
            check(a["model.robot_defaults_sha256"] == sha, f"{where}: model.robot_defaults_sha256 names {name}.ini")
            q0 = g["q"][0]
            check(np.all(q0 >= lo + MARGIN) and np.all(q0 <= hi - MARGIN),
                  f"{where}: the start {q0} is inside the limits by {MARGIN} rad")
            check(np.allclose(a["trajectory.q_initial"], vec(ini["trajectory.q_initial"]), rtol=0, atol=0),
                  f"{where}: q_initial is the file's")
            check(np.allclose(a["monitor.r_low"], effort / 100, rtol=1e-15, atol=0), f"{where}: r_low = 1 % of the efforts")
            want_relax = 0.0 if test == "test1" else float(ini["paper_tests.r_relax"])
            want_abort = float(ini["paper_tests.r_abort"]) if test == "test3" else 0.0
            check(a["monitor.r_relax"] == want_relax and a["monitor.r_abort"] == want_abort,
                  f"{where}: r_relax, r_abort = {a['monitor.r_relax']}, {a['monitor.r_abort']}")
            link, t = g["contact_link"][()], g["t"][()]
            touching = np.nonzero(link > 0)[0]
            if not check(touching.size > 0, f"{where}: a contact"):
                continue
            k0 = touching[0]
            check(link[k0] == 4, f"{where}: first contact on link {link[k0]}, intended 4")
            cd = np.max(np.abs(g["r"][()]) / g["r_low"][()], axis=1)
            above = np.nonzero((cd > 1) & (np.arange(len(cd)) >= k0))[0]
            if not check(above.size > 0 and t[above[0]] - t[k0] <= 0.02,
                         f"{where}: detected within 20 ms of the contact at {t[k0]:.3f} s"):
                continue
            mode = g["mode"][()]
            relaxed, aborted = np.nonzero(mode == 2)[0], np.nonzero(mode == 3)[0]
            check((relaxed.size > 0) == (test != "test1"), f"{where}: relaxed {relaxed.size} ticks")
            check((aborted.size > 0) == (test == "test3"), f"{where}: aborted {aborted.size} ticks")
            if relaxed.size:
                check(relaxed[0] >= above[0], f"{where}: relaxed after the detection")


def check_default_run(tmp):
    row = next(l for l in open(options_md, encoding="utf-8") if l.startswith("| `trajectory.q_initial`"))
    default_q = vec(re.findall(r"`([^`]*)`", row)[1])
    out = os.path.join(tmp, "default.h5")
    r = run(sim, "--test", "1", "-o", out, cwd=tmp)
    if check(r.returncode == 0, f"lwr-sim --test 1 exits 0 ({r.stderr[-300:]})"):
        with h5py.File(out, "r") as f:
            a = f["runs"]["test1"].attrs
            check(np.array_equal(a["trajectory.q_initial"], default_q), "default run: the table's q_initial")
            check(a["model.robot_defaults_sha256"] == "" and len(f["model_files"]) == 1,
                  "default run: no robot defaults recorded")


def check_layers(tmp):
    panda = ini_values(open(os.path.join(robots, "panda", "panda.ini"), encoding="utf-8").read())
    iiwa = ini_values(open(os.path.join(robots, "iiwa14", "iiwa14.ini"), encoding="utf-8").read())
    scen = write(os.path.join(tmp, "s.ini"), "[model]\nrobot = panda\n[obstacle]\nstiffness = 2e4\n[control]\nK_V0 = 9\n")
    for extra, want_q in (([], panda), (["--robot", "iiwa14"], iiwa)):
        out = os.path.join(tmp, "layers.h5")
        r = run(sim, "--scenario", scen, "--control.Kp", "150", *extra, "-o", out, cwd=tmp)
        if not check(r.returncode == 0, f"--scenario {extra} exits 0 ({r.stderr[-300:]})"):
            continue
        with h5py.File(out, "r") as f:
            a = f["runs"][list(f["runs"])[0]].attrs
            check(np.array_equal(a["trajectory.q_initial"], vec(want_q["trajectory.q_initial"])),
                  f"{extra}: the robot's start under the scenario file")
            check(a["obstacle.stiffness"] == 2e4 and np.all(a["control.K_V0"] == 9), f"{extra}: the scenario file's values")
            check(a["control.Kp"] == 150, f"{extra}: the command line's value")


def check_grid(tmp):
    grid = write(os.path.join(tmp, "g.ini"), "paper_test = 3\n[model]\nrobot = lwr4, panda, iiwa14\n")
    out = os.path.join(tmp, "g.h5")
    r = run(batch, "--grid", grid, "-o", out, "--quiet", cwd=tmp)
    if not check(r.returncode == 0, f"a grid over model.robot exits 0 ({r.stderr[-300:]})"):
        return
    with h5py.File(out, "r") as f:
        p = f["parameters"][()]
        for i, name in enumerate(("lwr4", "panda", "iiwa14")):
            ini = ini_values(open(os.path.join(robots, name, name + ".ini"), encoding="utf-8").read())
            check(p["model.robot"][i].decode() == name, f"grid case {i}: {name}")
            check(p["monitor.r_relax"][i] == float(ini["paper_tests.r_relax"]) and
                  p["monitor.r_abort"][i] == float(ini["paper_tests.r_abort"]), f"grid case {i}: {name}'s thresholds")
            if "trajectory.q_initial" in ini:
                check(np.array_equal(p["trajectory.q_initial"][i], vec(ini["trajectory.q_initial"])),
                      f"grid case {i}: {name}'s start")


def check_claims(tmp):
    out = os.path.join(tmp, "claims.h5")
    r = run(batch, "--study", "claims", "--quick", "--robot", "panda", "-o", out, "--quiet", cwd=tmp)
    if not check(r.returncode == 0, f"--study claims --robot panda exits 0 ({r.stderr[-300:]})"):
        return
    with h5py.File(out, "r") as f:
        p = f["parameters"][()]
        check(len(p) > 0 and all(x == b"panda" for x in p["model.robot"]), "claims: every case on the Panda")
        check(set(p["monitor.r_relax"]) == {0.0, 1.3} and set(p["monitor.r_abort"]) == {0.0, 1.75},
              f"claims: the Panda's thresholds ({set(p['monitor.r_relax'])})")
        check("claims" in f["study"], "claims: /study/claims written")


def check_bad_files(tmp):
    arm = os.path.join(tmp, "arm")
    shutil.copytree(os.path.join(robots, "panda"), arm)
    os.rename(os.path.join(arm, "panda.urdf"), os.path.join(arm, "arm.urdf"))
    side = open(os.path.join(arm, "panda.yaml")).read().replace("urdf: panda.urdf", "urdf: arm.urdf")
    write(os.path.join(arm, "arm.yaml"), side)
    for text, needle in (("[obstacle]\nstiffness = -1\n", "arm.ini:2: obstacle.stiffness"),
                         ("[model]\nfile = x.yaml\n", "arm.ini:2: model.file: not allowed"),
                         ("[paper_tests]\nr_relax = 2\nr_abort = 1\n", "paper_tests.r_abort"),
                         ("[paper_tests]\nr_low = 2\n", "arm.ini:2: unknown [paper_tests] setting 'r_low'")):
        write(os.path.join(arm, "arm.ini"), text)
        out = os.path.join(tmp, "bad.h5")
        r = run(sim, "--robot", "arm/arm.urdf", "--test", "1", "-o", out, cwd=tmp)
        check(r.returncode == 2 and needle in r.stderr and not os.path.exists(out),
              f"bad defaults {text!r}: exit 2 naming '{needle}' ({r.returncode}: {r.stderr[-300:]})")


with temp_dir() as tmp:
    for robot in ("panda", "iiwa14"):
        check_robot(robot, tmp)
    check_default_run(tmp)
    check_layers(tmp)
    check_grid(tmp)
    check_bad_files(tmp)
    check_claims(tmp)
finish("robot defaults: panda and iiwa14 run the paper's tests inside their limits, contact on link 4, detected")
