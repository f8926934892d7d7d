#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Function sizes of the library: no function over --max lines, at most
--allowed over --warn lines (defaults 80, 3, 60).

    python3 tools/check_functions.py [--max 80] [--warn 60] [--allowed 3] [--list] FILES

A function is counted from the line of its name to its closing brace at column
0 (the C style of src/). Prints the longest functions with --list, and
"N passed, N failed"; exit status 1 when a limit is broken.
"""
import argparse
import re
import sys

START_RE = re.compile(r'^[A-Za-z_][\w \*]*\b([A-Za-z_]\w*)\s*\(')


def functions(path):
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    out, name, start = [], None, 0
    for n, line in enumerate(lines, 1):
        if name is None:
            m = START_RE.match(line)
            if m and not line.rstrip().endswith(";") and not line.startswith(("typedef", "return")):
                name, start = m.group(1), n
        elif line.startswith("}"):
            out.append((n - start + 1, path, name, start))
            name = None
        elif line.rstrip().endswith(";") and not line.startswith((" ", "\t", "{")) and n == start + 1:
            name = None  # a prototype spread over lines
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max", type=int, default=80)
    ap.add_argument("--warn", type=int, default=60)
    ap.add_argument("--allowed", type=int, default=3)
    ap.add_argument("--list", action="store_true")
    ap.add_argument("files", nargs="+")
    args = ap.parse_args()
    funcs = sorted((f for p in args.files for f in functions(p)), reverse=True)
    over_max = [f for f in funcs if f[0] > args.max]
    over_warn = [f for f in funcs if f[0] > args.warn]
    for length, path, name, start in (funcs[:10] if args.list else over_warn):
        print("  %4d lines  %s (%s:%d)" % (length, name, path, start))
    failed = len(over_max) + (1 if len(over_warn) > args.allowed else 0)
    for length, path, name, start in over_max:
        print("FAIL: %s (%s:%d) has %d lines (> %d)" % (name, path, start, length, args.max))
    if len(over_warn) > args.allowed:
        print("FAIL: %d functions over %d lines (at most %d)" % (len(over_warn), args.warn, args.allowed))
    print("check_functions: %d functions, %d passed, %d failed" % (len(funcs), 1 if not failed else 0, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
