#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Line and branch coverage of src/ from a gcc --coverage build, with gcov alone.

usage: coverage_report.py LIST OBJDIR... [--write] [--aim PCT]

Each OBJDIR is an object tree of the coverage build (build/cov-double/obj for
the CLI's library, build/cov-double/obj-assert for the tests' one), holding
core/path.o, path.gcno, path.gcda, ...; their counts are added. For every src/**.c it runs
`gcov --json-format --stdout --branch-probabilities` (gcc 9 or later; no lcov),
merges the counts of each source line and branch over the translation units
(headers' inline functions count once, covered if any unit covers them) and
prints line and branch coverage per module (src/core, src/hip, src/infer,
src/knee, the top-level files) and per file, then the total.

LIST (tests/coverage/uncovered-branches.txt) holds one line per branch not
taken, "KEY<TAB>REASON", KEY = file|function|source line text|branch number in
the line (line numbers are left out, so edits elsewhere in a file do not
move it). The check fails (exit 1) when a branch is not taken that LIST does
not hold: a new uncovered branch needs a test or a written reason. A listed
branch that is now taken is reported (remove it from LIST). --write rewrites
LIST from this run, keeping the reasons of the branches already there and
giving new ones a reason by the form of their line (see classify). Modules
below --aim (default 95) percent branch coverage are named.
"""
import collections
import glob
import json
import os
import re
import subprocess
import sys


def gcov_json(objdir, src):
    rel = os.path.relpath(src, "src")
    obj = os.path.join(objdir, os.path.dirname(rel))
    out = subprocess.run(["gcov", "--json-format", "--stdout", "--branch-probabilities", "--branch-counts",
                          "-o", obj, src], capture_output=True, text=True, check=False)
    docs = []
    for chunk in out.stdout.splitlines():
        chunk = chunk.strip()
        if chunk.startswith("{"):
            docs.append(json.loads(chunk))
    return docs


def classify(text):
    """a reason by the form of an uncovered branch's line (a class, not a proof)"""
    t = text.strip()
    if "PST_ASSERT" in t:
        return "invariant: the failing side of PST_ASSERT traps by design"
    if "pst_overlaps" in t or "PST_OVERLAP" in t:
        return "overlap check: each overlap pair is not tested separately (tests/test_alias.c tests one per function)"
    if "PST_E_NUMERIC" in t:
        return "defensive: a non-finite internal result; no input found reaches it (fuzzed with raw doubles)"
    if re.search(r"\(rc = [^;]*\) != PST_OK\) return rc;", t) or re.match(r"if \(rc != PST_OK\)", t):
        return "propagates a callee's error; the callee's own error paths are tested, this caller's arguments were checked before"
    if t.startswith("for (") or t.startswith("while ("):
        return "loop bound: the other exit of a loop over fixed-size or already-checked data"
    if "return PST_E_" in t or t.startswith("if (") and ("PST_E_" in t or t.endswith("||") or t.endswith("&&")):
        return "to be tested: an argument check (or one condition of it) that no bad-input case reaches"
    if "&&" in t or "||" in t or "?" in t:
        return "short-circuit combination: each condition is tested, not every combination of them"
    return "to be tested: no reason recorded yet"


def key_text(key):
    """the source line text of a KEY (file|function|text|k; the text may hold '|')"""
    return key.split("|", 2)[2].rsplit("|", 1)[0]


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    write = "--write" in sys.argv
    aim = 95.0
    if "--aim" in sys.argv:
        aim = float(sys.argv[sys.argv.index("--aim") + 1])
        args.remove(sys.argv[sys.argv.index("--aim") + 1])
    if len(args) < 2:
        print(__doc__)
        return 2
    listfile, objdirs = args[0], args[1:]
    lines = collections.defaultdict(int)      # (file, line) -> count
    branches = collections.defaultdict(int)   # (file, line, k) -> count
    info = {}                                  # (file, line) -> (function, text)
    texts = {}
    docs = []
    for objdir in objdirs:
        for src in sorted(glob.glob("src/*.c") + glob.glob("src/*/*.c")):
            docs.extend(gcov_json(objdir, src))
    for doc in docs:
        if True:
            for f in doc.get("files", []):
                path = os.path.normpath(f["file"])
                if not path.startswith("src" + os.sep):
                    continue
                if path not in texts:
                    texts[path] = open(path, encoding="utf-8").read().split("\n")
                for ln in f["lines"]:
                    key = (path, ln["line_number"])
                    lines[key] += ln["count"]
                    info[key] = (ln.get("function_name", "?"), texts[path][ln["line_number"] - 1])
                    for k, b in enumerate(ln["branches"]):
                        branches[key + (k,)] += b["count"]
    if not lines:
        print("coverage: no gcov data under %s (build and run the tests with --coverage first)" % " ".join(objdirs))
        return 2
    per = collections.defaultdict(lambda: [0, 0, 0, 0])  # unit -> lines hit, lines, branches hit, branches
    def units(path):
        parts = path.split(os.sep)
        return [path, os.sep.join(parts[:2]) if len(parts) > 2 else path, "total"]
    for (path, _), c in lines.items():
        for u in set(units(path)):
            per[u][0] += c > 0
            per[u][1] += 1
    uncovered = {}
    for (path, line, k), c in branches.items():
        for u in set(units(path)):
            per[u][2] += c > 0
            per[u][3] += 1
        if c == 0:
            fn, text = info[(path, line)]
            uncovered["%s|%s|%s|%d" % (path, fn, " ".join(text.split()), k)] = (path, line)
    pct = lambda a, b: 100.0 * a / b if b else 100.0
    mods = [u for u in per if u != "total" and (u.count(os.sep) == 1)]
    print("%-26s %18s %18s" % ("module", "lines", "branches"))
    for u in sorted(set(mods)):
        h, n, bh, bn = per[u]
        print("%-26s %6.1f %% %4d/%-5d %6.1f %% %4d/%-5d%s" % (u, pct(h, n), h, n, pct(bh, bn), bh, bn,
              "" if pct(bh, bn) >= aim else "  below %g %%" % aim))
    print("per file:")
    for u in sorted(x for x in per if x.endswith(".c") or x.endswith(".h")):
        h, n, bh, bn = per[u]
        print("  %-24s %6.1f %% %4d/%-5d %6.1f %% %4d/%-5d" % (u, pct(h, n), h, n, pct(bh, bn), bh, bn))
    h, n, bh, bn = per["total"]
    print("coverage of src/: lines %.1f %% (%d/%d), branches %.1f %% (%d/%d)" % (pct(h, n), h, n, pct(bh, bn), bh, bn))
    listed = {}
    if os.path.exists(listfile):
        for raw in open(listfile, encoding="utf-8"):
            if raw.startswith("#") or "\t" not in raw:
                continue
            key, reason = raw.rstrip("\n").split("\t", 1)
            listed[key] = reason
    new = sorted(k for k in uncovered if k not in listed)
    gone = sorted(k for k in listed if k not in uncovered)
    if write:
        with open(listfile, "w", encoding="utf-8") as out:
            out.write("# Branches the test suite does not take, each with its reason (tools/coverage_report.py,\n"
                      "# make coverage). KEY = file|function|line text|branch number in the line, TAB, reason.\n"
                      "# make coverage fails on an uncovered branch not listed here.\n")
            for key in sorted(uncovered):
                out.write("%s\t%s\n" % (key, listed.get(key) or classify(key_text(key))))
        print("coverage: wrote %d uncovered branches to %s" % (len(uncovered), listfile))
        new = []
    reasons = collections.Counter((listed.get(k) or classify(key_text(k))).split(":")[0] for k in uncovered)
    print("uncovered branches: %d, by reason: %s" % (len(uncovered), ", ".join(
        "%s %d" % (r, c) for r, c in reasons.most_common())))
    if gone:
        print("coverage: %d listed branches are now taken (remove them from %s)" % (len(gone), listfile))
    if new:
        for k in new:
            print("  NEW uncovered branch %s:%d: %s" % (uncovered[k] + (k,)))
        print("coverage: FAIL: %d uncovered branches not in %s (add a test or a reason)" % (len(new), listfile))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
