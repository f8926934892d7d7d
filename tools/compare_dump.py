#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Compare two metrics_dump outputs line by line.

usage: compare_dump.py A B [--rel TOL] [--abs-angle DEG] [--label TEXT] [--only TAG,...]

Lines are "tag index value" (numbers) or other text that must match exactly
(statuses, specimen markers). Prints the largest absolute difference of the
laxity angles (degrees) and the largest relative difference of the loads
(relative to the largest magnitude of that quantity in A, so near-zero values
do not inflate it), and how many values are bit-identical. Fails (exit 1) when
the text differs, an angle differs by more than --abs-angle, or a load by
more than --rel. --only keeps the lines of those tags (and the specimen
markers), for comparisons where the rest is not expected to match (float
against double: iteration counts and fits differ).
"""
import argparse
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--rel", type=float, default=0.0)
    ap.add_argument("--abs-angle", type=float, default=0.0)
    ap.add_argument("--label", default="")
    ap.add_argument("--only", default="")
    x = ap.parse_args()
    la = open(x.a).read().split("\n")
    lb = open(x.b).read().split("\n")
    if x.only:
        keep = set(x.only.split(",")) | {"specimen", "error"}
        la = [l for l in la if l.split()[:1] and l.split()[0] in keep]
        lb = [l for l in lb if l.split()[:1] and l.split()[0] in keep]
    if len(la) != len(lb):
        print("%s: FAIL: %d lines against %d" % (x.label, len(la), len(lb)))
        return 1
    scale = {}
    for line in la:
        f = line.split()
        if len(f) == 3 and f[0] not in ("status",):
            try:
                scale[f[0]] = max(scale.get(f[0], 0.0), abs(float(f[2])))
            except ValueError:
                pass
    same = total = 0
    worst_angle = 0.0
    worst_rel = 0.0
    where = ""
    for i, (p, q) in enumerate(zip(la, lb)):
        fp, fq = p.split(), q.split()
        numeric = len(fp) == 3 and fp[0] not in ("status",) and fp[:2] == fq[:2]
        if numeric:
            try:
                u, v = float(fp[2]), float(fq[2])
            except ValueError:
                numeric = False
        if not numeric:
            if p != q:
                print("%s: FAIL: line %d differs: %r / %r" % (x.label, i + 1, p, q))
                return 1
            continue
        total += 1
        same += fp[2] == fq[2]
        d = abs(u - v)
        if fp[0] == "angle_deg":
            if d > worst_angle:
                worst_angle, where = d, p
        else:
            r = d / scale[fp[0]] if scale[fp[0]] > 0 else d
            worst_rel = max(worst_rel, r)
    ok = worst_angle <= x.abs_angle and worst_rel <= x.rel
    print("%s: %d of %d values bit-identical; max |angle diff| %.3g deg; max relative load diff %.3g%s"
          % (x.label, same, total, worst_angle, worst_rel, "" if ok else "  FAIL (tolerance %g deg, %g rel)"
             % (x.abs_angle, x.rel)))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
