#!/usr/bin/python3
"""tests/check_sizes.py and tests/check_layering.py on small synthetic trees: they find what they
must find (so that a green check means something) and accept what is allowed.

Usage: test_checks.py PATH/TO/tests
"""
import contextlib
import importlib.util
import io
import os
import sys
import tempfile


def load(name):
    spec = importlib.util.spec_from_file_location(name, os.path.join(sys.argv[1], name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


check_sizes, check_layering = load("check_sizes"), load("check_layering")
failures = []


def run(module, argv):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        rc = module.main(argv)
    return rc, out.getvalue()


def tree(root, files):
    for rel, text in files.items():
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            f.write(text)


def expect(what, rc, out, rc_wanted, present=(), absent=()):
    bad = [p for p in present if p not in out] + ["unexpected: " + a for a in absent if a in out]
    if rc != rc_wanted or bad:
        failures.append("%s: exit %d (wanted %d); %s\n%s" % (what, rc, rc_wanted, bad, out))
    print("%s %s" % ("ok  " if rc == rc_wanted and not bad else "FAIL", what))


def body(n):
    return "".join("  x += %d;\n" % i for i in range(n))


CXX = (
    "#include <vector>\n#define M(x) { x }\nnamespace lwr {\n"
    "const char* s = \"{{{\"; const char* r = R\"d(}})d\";  // {\n"
    "struct Foo : Base {\n  Foo(int a) : x_{a}, y_(a) {\n" + body(79) + "  }\n"   # 81 lines: too long
    "  int x_{0};\n  enum class M : int { A, B };\n  int f() const { return 1; }\n};\n"
    "int ok(int x) {\n" + body(77) + "  return x;\n}\n"                            # 80 lines: allowed
    "template <typename T>\nT lam(T x) {\n  auto l = [](int y) {\n" + body(80) + "  };\n  return x;\n}\n"
    "TEST(Suite, Long) {\n  int a = 1'000; char c = '{';\n" + body(80) + "}\n"
    "const int table[] = {\n" + "  1,\n" * 100 + "};\n}  // namespace lwr\n")
PY = "def short():\n    return 1\n\n\ndef long():\n" + "    x = 1\n" * 80 + "\n\nclass A:\n    def m(self):\n" + "        y = 2\n" * 80


def test_sizes(root):
    tree(root, {"model/a.cpp": CXX, "scripts/b.py": PY, "apps/big.h": "int x;\n" * 451,
                "docs/ignored.py": PY, "apps/fine.h": "int y;\n" * 450})
    rc, out = run(check_sizes, [root])
    expect("sizes: constructor with brace initialisers", rc, out, 1, ["model/a.cpp:6: function Foo is 81 lines"])
    expect("sizes: a function of 80 lines passes", rc, out, 1, absent=["function ok"])
    expect("sizes: lambdas count within their function", rc, out, 1, ["function lam is 86 lines"])
    expect("sizes: gtest TEST named by its arguments", rc, out, 1, ["function TEST(Suite, Long) is 83 lines"])
    expect("sizes: initialisers are not functions", rc, out, 1, absent=["table", "function x_", "function M"])
    expect("sizes: python functions and methods", rc, out, 1,
           ["scripts/b.py:5: function long is 81 lines", "function m is 81 lines"], ["function short"])
    expect("sizes: files over 450 lines", rc, out, 1, ["apps/big.h:1: file is 451 lines (max 450)"],
           ["apps/fine.h", "docs/"])


def test_layering(root):
    tree(root, {
        "model/simbody_plant.h": "#include <Simbody.h>\n",
        "model/a.h": '#include "model/simbody_plant.h"\n',
        "model/types.h": "#pragma once\n",
        "strategies/s.h": '#include "model/a.h"\n#include "model/types.h"\n#include "strategies/t.h"\n',
        "strategies/t.h": '#include "analysis/r.h"\n',
        "contact/c.h": '#include "strategies/t.h"\n#include "model/simbody_plant.h"\n',
        "analysis/r.h": '#include "model/types.h"\n',
        "analysis/m.h": '#include "experiments/sim/x.h"\n',
        "experiments/sim/x.h": '#include "experiments/io/w.h"\n#include "foo.h"\n#include "lwr_version.h"\n',
        "experiments/io/w.h": '#include "experiments/sim/x.h"\n#include "options_table.inc"\n',
        "apps/main.cpp": '#include "experiments/sim/x.h"\n#include "options_table.inc"\n',
        "tests/t.cpp": '#include "model/simbody_plant.h"\n#include "apps/x.h"\n#include "lwr_version.h"\n'})
    rc, out = run(check_layering, [root])
    expect("layering: Simbody through a model header", rc, out, 1,
           ['strategies/s.h:1: strategies/ must not see Simbody', "via model/a.h -> model/simbody_plant.h"])
    expect("layering: strategies -> analysis", rc, out, 1, ['strategies/t.h:1: strategies/ may not include "analysis/r.h"'])
    expect("layering: contact -> strategies", rc, out, 1, ['contact/c.h:1: contact/ may not include "strategies/t.h"'])
    expect("layering: analysis -> experiments", rc, out, 1, ['analysis/m.h:1: analysis/ may not include'])
    expect("layering: generated headers where listed only", rc, out, 1,
           ['experiments/sim/x.h:2: includes "foo.h"', 'apps/main.cpp:2: includes "options_table.inc" (allowed only in experiments/)'],
           ['x.h:3', 'w.h:2'])
    expect("layering: cycles among sub-folders and files", rc, out, 1,
           ["include cycle among folders: experiments/sim -> experiments/io -> experiments/sim",
            "include cycle among files"])
    expect("layering: tests and allowed edges pass", rc, out, 1, absent=["tests/t.cpp", "contact/c.h:2", "strategies/s.h:2"])
    rc, out = run(check_layering, [root, "--rules", "controller"])
    expect("layering: --rules controller reports only that rule", rc, out, 1,
           ["strategies/s.h:1"], ["strategies/t.h", "contact/c.h", "cycle"])
    rc, out = run(check_layering, [root, "--rules", "bogus"])
    expect("layering: an unknown rule", rc, out, 2, ["allowed: controller, edges, generated, cycles"])


with tempfile.TemporaryDirectory() as tmp:
    test_sizes(os.path.join(tmp, "sizes"))
    test_layering(os.path.join(tmp, "layering"))
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("check_sizes and check_layering: all cases behave")
