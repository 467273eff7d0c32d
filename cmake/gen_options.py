#!/usr/bin/python3
"""Turns the option table of docs/options.md into a C++ include.

    gen_options.py docs/options.md OUT.inc

docs/options.md is the single source of every scenario option (name, type,
unit, default, allowed range, description); the C++ side (experiments/
options.cpp) includes OUT.inc and never repeats any of it. The generator
checks each row (type and range syntax, default against type and range) so a
typo in the docs fails the build with the file and line, not a run.
"""
import math
import re
import sys

HEADER = ["option", "type", "unit", "default", "allowed range", "description"]
NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$")
# Same number syntax the C++ parser accepts (no '_', no hex, no nan/inf).
NUMBER_RE = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")
VECTOR_RE = re.compile(r"^double\[(?:(1) or )?([1-9][0-9]*)\]$")
INTERVAL_RE = re.compile(r"^([(\[])\s*(\S+?)\s*,\s*(\S+?)\s*([)\]])$")
BOUND_RE = re.compile(r"^(>=|<=|>|<)\s*(\S+)$")
BOOL_WORDS = {"true", "false", "1", "0", "yes", "no", "on", "off"}


class TableError(Exception):
    pass


def split_row(line):
    """Cells of a markdown table row; '\\|' is a literal '|' inside a cell."""
    body = line.strip()
    if not (body.startswith("|") and body.endswith("|")):
        return None
    cells, cell, i = [], "", 1
    while i < len(body) - 1:
        if body[i] == "\\" and body[i + 1] == "|":
            cell += "|"
            i += 2
            continue
        if body[i] == "|":
            cells.append(cell.strip())
            cell = ""
        else:
            cell += body[i]
        i += 1
    cells.append(cell.strip())
    return cells


def unquote(cell):
    """`text` -> text; "" -> the empty string."""
    if len(cell) >= 2 and cell[0] == "`" and cell[-1] == "`":
        cell = cell[1:-1]
    return "" if cell == '""' else cell


def number(text):
    if text in ("inf", "+inf"):
        return math.inf
    if text == "-inf":
        return -math.inf
    if not NUMBER_RE.match(text):
        raise TableError(f"'{text}' is not a number")
    return float(text)


def parse_type(text):
    """-> (type, count, broadcast)."""
    if text in ("double", "int", "bool", "string"):
        return text, 0, False
    m = VECTOR_RE.match(text)
    if not m:
        raise TableError(f"unknown type '{text}' (double, int, bool, string, double[N], double[1 or N])")
    count = int(m.group(2))
    if m.group(1) and count == 1:
        raise TableError("double[1 or 1] is just double[1]")
    return "vector", count, bool(m.group(1))


def parse_numeric_range(text):
    """-> dict(min, max, min_inclusive, max_inclusive, nonzero)."""
    r = dict(min=-math.inf, max=math.inf, min_inclusive=True, max_inclusive=True, nonzero=False)
    if text == "any":
        return r
    if text == "nonzero":
        r["nonzero"] = True
        return r
    m = INTERVAL_RE.match(text)
    if m:
        r.update(min=number(m.group(2)), max=number(m.group(3)),
                 min_inclusive=m.group(1) == "[", max_inclusive=m.group(4) == "]")
        if not r["min"] < r["max"]:
            raise TableError(f"empty interval '{text}'")
        return r
    m = BOUND_RE.match(text)
    if not m:
        raise TableError(f"bad range '{text}' (any, nonzero, > a, >= a, < b, <= b, (a, b], ...)")
    op, value = m.group(1), number(m.group(2))
    if op[0] == ">":
        r.update(min=value, min_inclusive=op == ">=")
    else:
        r.update(max=value, max_inclusive=op == "<=")
    return r


def in_range(v, r):
    lo_ok = v >= r["min"] if r["min_inclusive"] else v > r["min"]
    hi_ok = v <= r["max"] if r["max_inclusive"] else v < r["max"]
    return lo_ok and hi_ok


def check_default(row):
    """The default must be a valid value of the row, as the C++ parser sees it."""
    text, kind = row["default"], row["type"]
    if kind == "bool":
        if text not in BOOL_WORDS:
            raise TableError(f"bool default '{text}' is not one of {sorted(BOOL_WORDS)}")
        return
    if kind == "string":
        choices = row["choices"].split("|") if row["choices"] else []
        if choices and text not in choices:
            raise TableError(f"default '{text}' is not one of the choices")
        if row["nonzero"] and not text:
            raise TableError("default is empty but the range says non-empty")
        return
    parts = text.split(",") if kind == "vector" else [text]
    if kind == "vector" and len(parts) != row["count"]:
        raise TableError(f"default has {len(parts)} values, type says {row['count']}")
    values = [number(p.strip()) for p in parts]
    if kind == "int" and any(v != int(v) for v in values):
        raise TableError(f"int default '{text}' is not an integer")
    if not all(in_range(v, row) for v in values):
        raise TableError(f"default '{text}' is outside '{row['range_text']}'")
    if row["nonzero"] and all(v == 0 for v in values):
        raise TableError("default is zero but the range says nonzero")


def parse_row(cells):
    name, type_text, unit, default, range_text, description = cells
    name, range_text = unquote(name), range_text.replace("`", "")
    if not NAME_RE.match(name):
        raise TableError(f"bad option name '{name}'")
    kind, count, broadcast = parse_type(unquote(type_text))
    row = dict(name=name, type=kind, count=count, broadcast=broadcast, unit=unquote(unit),
               default=unquote(default), range_text=range_text, choices="",
               description=description.replace("`", ""))
    if not row["unit"] or not description:
        raise TableError("unit and description must not be empty ('-' for no unit)")
    if kind == "string":
        row.update(parse_numeric_range("any"))
        if "|" in range_text:
            choices = [c.strip() for c in range_text.split("|")]
            if not all(choices) or len(set(choices)) != len(choices):
                raise TableError(f"bad choice list '{range_text}'")
            row["choices"] = "|".join(choices)
            row["range_text"] = " | ".join(choices)
        elif range_text.split(";")[0].strip() == "non-empty":
            row["nonzero"] = True  # the note after ';' is checked in code
        elif range_text != "any":
            raise TableError(f"string range must be 'any', 'non-empty' or 'a | b | c', got '{range_text}'")
    elif kind == "bool":
        if range_text != "any":
            raise TableError("bool range must be 'any'")
        row.update(parse_numeric_range("any"))
    else:
        row.update(parse_numeric_range(range_text))
        if row["nonzero"] and kind != "vector":
            raise TableError("'nonzero' applies to vectors only")
    check_default(row)
    return row


def read_table(path):
    rows, in_table, tables = [], False, 0
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    for lineno, line in enumerate(lines, 1):
        cells = split_row(line)
        if cells is None:
            in_table = False
            continue
        if [c.lower() for c in cells] == HEADER:
            tables += 1
            in_table = True
            continue
        if not in_table or set("".join(cells)) <= set("-: "):
            continue  # another table, or the |---| separator line
        try:
            if len(cells) != len(HEADER):
                raise TableError(f"{len(cells)} cells, expected {len(HEADER)}")
            row = parse_row(cells)
            if any(r["name"] == row["name"] for r in rows):
                raise TableError(f"option '{row['name']}' appears twice")
            rows.append(row)
        except TableError as e:
            raise TableError(f"{path}:{lineno}: {e}") from None
    if tables != 1 or not rows:
        raise TableError(f"{path}: expected exactly one table with header {' | '.join(HEADER)}")
    return rows


def c_string(text):
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def c_double(v):
    if math.isinf(v):
        return "kInf" if v > 0 else "-kInf"
    return repr(v)


def c_bool(b):
    return "true" if b else "false"


CPP_TYPES = dict(double="Double", int="Int", bool="Bool", string="String", vector="DoubleVector")


def emit(rows, source):
    out = [
        f"// Generated by cmake/gen_options.py from {source}: do not edit.",
        "// Included by experiments/scenario/options.cpp (namespace lwr); one OptionSpec per row, in",
        "// table order: name, type, count, broadcast, unit, default_text, range_text,",
        "// min, max, min_inclusive, max_inclusive, nonzero, choices, description.",
        "constexpr double kInf = std::numeric_limits<double>::infinity();",
        "constexpr OptionSpec kGeneratedOptionTable[] = {",
    ]
    for r in rows:
        fields = [c_string(r["name"]), "OptionType::" + CPP_TYPES[r["type"]], str(r["count"]),
                  c_bool(r["broadcast"]), c_string(r["unit"]), c_string(r["default"]),
                  c_string(r["range_text"]), c_double(r["min"]), c_double(r["max"]),
                  c_bool(r["min_inclusive"]), c_bool(r["max_inclusive"]), c_bool(r["nonzero"]),
                  c_string(r["choices"]), c_string(r["description"])]
        out.append("    {" + ", ".join(fields) + "},")
    out.append("};")
    return "\n".join(out) + "\n"


def main(argv):
    if len(argv) != 3:
        print("usage: gen_options.py docs/options.md OUT.inc", file=sys.stderr)
        return 2
    try:
        rows = read_table(argv[1])
    except (TableError, OSError) as e:
        print(f"gen_options.py: {e}", file=sys.stderr)
        return 1
    with open(argv[2], "w", encoding="utf-8") as f:
        f.write(emit(rows, "docs/options.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
