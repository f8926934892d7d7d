#!/usr/bin/env python3
"""MISRA C:2012 findings of cppcheck's misra addon, held against a deviation list.

usage: misra_check.py DEVIATIONS.md FILE.c...

Runs `cppcheck --addon=misra` on the files in both scalar configurations,
counts findings per rule and prints them. A rule is accepted when
DEVIATIONS.md has a table row starting "| R.N |" for it; any finding of a rule
not listed there fails (exit 1), so a new kind of deviation needs a written
reason. Counts are printed, not gated: modules added later add findings of the
already-deviated rules without editing the list.
"""
import collections
import re
import subprocess
import sys


def findings(files, define):
    cmd = ["cppcheck", "--quiet", "--std=c99", "-Iinclude", "-Isrc", "-Itables", "-UPST_USER_CONFIG_FILE", "-DINT_MAX=2147483647", define, "--addon=misra",
           "--template={file}:{line}:{id}"] + files
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    hits = set()
    for line in (out.stdout + out.stderr).splitlines():
        m = re.match(r"^(.+?):(\d+):misra-c2012-([0-9.]+)$", line.strip())
        if m:
            hits.add((m.group(1), int(m.group(2)), m.group(3)))
    return hits


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    deviations = set()
    with open(sys.argv[1], encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^\|\s*([0-9]+\.[0-9]+)\s*\|", line)
            if m:
                deviations.add(m.group(1))
    hits = findings(sys.argv[2:], "-UPST_REAL_FLOAT") | findings(sys.argv[2:], "-DPST_REAL_FLOAT")
    per_rule = collections.Counter(rule for _, _, rule in hits)
    key = lambda r: tuple(int(x) for x in r.split("."))
    bad = []
    print("misra: %d findings (both precisions, duplicates merged) in %d rules" %
          (len(hits), len(per_rule)))
    for rule in sorted(per_rule, key=key):
        listed = rule in deviations
        print("  rule %-6s %4d  %s" % (rule, per_rule[rule], "deviation listed" if listed else "NOT LISTED"))
        if not listed:
            bad.append(rule)
    if bad:
        for file, line, rule in sorted(hits):
            if rule in bad:
                print("  %s:%d: misra-c2012-%s" % (file, line, rule))
        print("misra: FAIL: rules without a written deviation: " + ", ".join(bad))
        return 1
    print("misra: every finding is of a rule with a written deviation (%s)" % sys.argv[1])
    return 0


if __name__ == "__main__":
    sys.exit(main())
