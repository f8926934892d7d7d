#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""MISRA C:2012 findings of cppcheck's misra addon, held against a deviation list.

usage: misra_check.py DEVIATIONS.md FILE.c...

Runs `cppcheck --addon=misra` on the files in both scalar configurations,
counts findings per rule (duplicates of the two configurations merged) and
prints them beside the recorded deviation count. DEVIATIONS.md has one table
row per deviated rule, "| R.N | COUNT | ...": a rule with findings and no row
fails (exit 1), and so does a rule whose count exceeds its recorded COUNT, so
a new finding of an already-deviated rule needs the count raised with its
reason too. A count below the record is reported (lower the record to lock the
gain in).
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
    recorded = {}
    with open(sys.argv[1], encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^\|\s*([0-9]+\.[0-9]+)\s*\|\s*([0-9]+)\s*\|", line)
            if m:
                recorded[m.group(1)] = int(m.group(2))
    hits = findings(sys.argv[2:], "-UPST_REAL_FLOAT") | findings(sys.argv[2:], "-DPST_REAL_FLOAT")
    per_rule = collections.Counter(rule for _, _, rule in hits)
    key = lambda r: tuple(int(x) for x in r.split("."))
    bad = []
    print("misra: %d findings (both precisions, duplicates merged) in %d rules; recorded %d in %d rules" %
          (len(hits), len(per_rule), sum(recorded.values()), len(recorded)))
    for rule in sorted(set(per_rule) | set(recorded), key=key):
        n, cap = per_rule.get(rule, 0), recorded.get(rule)
        if cap is None:
            verdict = "NOT LISTED"
        elif n > cap:
            verdict = "ABOVE the recorded %d" % cap
        elif n < cap:
            verdict = "recorded %d (below: lower the record)" % cap
        else:
            verdict = "recorded %d" % cap
        print("  rule %-6s %4d  %s" % (rule, n, verdict))
        if cap is None or n > cap:
            bad.append(rule)
    if bad:
        for file, line, rule in sorted(hits):
            if rule in bad:
                print("  %s:%d: misra-c2012-%s" % (file, line, rule))
        print("misra: FAIL: rules without a written deviation or above their recorded count: " + ", ".join(bad))
        return 1
    print("misra: every rule within its recorded deviation count (%s)" % sys.argv[1])
    return 0


if __name__ == "__main__":
    sys.exit(main())
