#!/usr/bin/python3
"""lwr-dynamics answers in JSON a script can read, and rejects bad input with exit 2.

The numbers are checked against independent facts, not against the program's
own earlier output: the reference gravity vector of the Gaz et al. model,
the flange height at the candle pose, symmetry of M, and q̇ᵀ Cᵀq̇ = q̇ᵀ C q̇
(the skew part of Ṁ − 2C vanishes along q̇)."""
import json
import math
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from testlib import check, finish, run as run_program  # noqa: E402 (this script's folder is on sys.path)

exe = sys.argv[1]


def run(*args):
    return run_program(exe, *args)


# Reference gravity torques at q = (0, pi/2, 0, 0, 0, 0, 0), N*m (Gaz et al. model).
r = run("--q", "0,1.5707963267948966,0,0,0,0,0")
check(r.returncode == 0, f"valid call exits 0 (got {r.returncode}: {r.stderr})")
out = json.loads(r.stdout)
ref = [0, -47.257, -0.404, 13.354, -0.408, -0.280, -0.009]
check(max(abs(a - b) for a, b in zip(out["g_Nm"], ref)) <= 1e-3, f"g at arm horizontal: {out['g_Nm']}")
M = out["M_kg_m2"]
check(len(M) == 7 and all(len(row) == 7 for row in M), "M is 7x7")
check(all(abs(M[i][j] - M[j][i]) <= 1e-15 for i in range(7) for j in range(7)), "M symmetric")
check(len(out["J_geo"]) == 6 and len(out["J_geo"][0]) == 7, "J_geo is 6x7")
for key in ("software_version", "git_commit", "model_file"):
    check(key in out, f"output names its {key}")

r = run("--q", "0,0,0,0,0,0,0")
flange = json.loads(r.stdout)["flange"]["position_m"]
check(math.dist(flange, [0, 0, 1.1785]) < 1e-12, f"flange at q = 0: {flange}")

# Power identity: q̇ᵀ (Cᵀq̇) = q̇ᵀ (C q̇) for any factorisation (the skew part of
# Ṁ − 2C is invisible along q̇), and T = ½ q̇ᵀ M q̇.
qd = [0.3, -0.5, 0.8, 1.1, -0.7, 0.4, 0.9]
r = run("--q", "0.2,0.7,-0.4,-1.2,0.5,0.9,-0.3", "--qd", ",".join(map(str, qd)))
out = json.loads(r.stdout)
a = sum(x * y for x, y in zip(qd, out["CT_qd_Nm"]))
b = sum(x * y for x, y in zip(qd, out["C_qd_Nm"]))
check(abs(a - b) <= 1e-12 * max(1, abs(a)), f"q̇ᵀCᵀq̇ = q̇ᵀCq̇ ({a} vs {b})")
T = 0.5 * sum(qd[i] * out["M_kg_m2"][i][j] * qd[j] for i in range(7) for j in range(7))
check(abs(T - out["kinetic_energy_J"]) <= 1e-12 * max(1, T), "T = ½ q̇ᵀ M q̇")

# Bad input: exit 2, a message naming the option, nothing on stdout.
for args, needle in [
    (["--q", "0,0,0"], "--q: expected 7"),
    (["--q", "0,0,0,0,0,0,x"], "--q: 'x' is not a number"),
    (["--q", "0,0,0,0,0,0,nan"], "--q: values must be finite"),
    (["--q", "0,0,0,0,0,0,0", "--qd", "1,2"], "--qd: expected 7"),
    (["--frobnicate"], "frobnicate"),
    ([], "--q is required"),
    (["--q", "0,0,0,0,0,0,0", "--model", "/nonexistent.yaml"], "--model: /nonexistent.yaml: cannot open"),
]:
    r = run(*args)
    check(r.returncode == 2, f"{args}: exit 2 (got {r.returncode})")
    check(needle in r.stderr, f"{args}: message mentions {needle!r} (got {r.stderr.strip()!r})")
    check(r.stdout == "", f"{args}: nothing on stdout")

r = run("--help")
check(r.returncode == 0 and "rad/s" in r.stdout, "--help explains units")

finish('lwr-dynamics: all checks passed')
