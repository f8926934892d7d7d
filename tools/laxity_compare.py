#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Compare two tools/laxity_accuracy dumps: max |angle difference| where both
statuses are OK, the count above a threshold, status mismatches.
usage: laxity_compare.py REF NEW [THRESHOLD_DEG]"""
import sys


def main():
    ref = open(sys.argv[1]).read().split("\n")
    new = open(sys.argv[2]).read().split("\n")
    thr = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-9
    if len(ref) != len(new):
        print("line counts differ: %d %d" % (len(ref), len(new)))
        return 1
    worst, at, above, mism, n = 0.0, -1, 0, 0, 0
    for i, (a, b) in enumerate(zip(ref, new)):
        if not a:
            continue
        sa, va = a.split()
        sb, vb = b.split()
        if sa != sb:
            mism += 1
            continue
        if sa != "0":
            continue
        n += 1
        d = abs(float(va) - float(vb))
        above += d > thr
        if d > worst:
            worst, at = d, i
    print("laxities %d (status OK in both), max |diff| %.3g deg (line %d), %d above %g, "
          "status mismatches %d" % (n, worst, at + 1, above, thr, mism))
    return 0


if __name__ == "__main__":
    sys.exit(main())
