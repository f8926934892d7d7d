#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Coefficients of pst_atan2's polynomial (src/core/fastmath.c).

atan(u) / u as a polynomial in z = u^2 on [0, tan(pi/16)^2], interpolated at
the Chebyshev nodes of that interval in 50-digit arithmetic (near-minimax),
for n = 8 terms (double) and 4 terms (float). Prints each set and its worst
relative error over 2001 points. Needs mpmath (Debian: python3-mpmath)."""
import mpmath as mp

mp.mp.dps = 50
ZMAX = mp.tan(mp.pi / 16) ** 2


def target(z):
    if z == 0:
        return mp.mpf(1)
    s = mp.sqrt(z)
    return mp.atan(s) / s


def fit(n):
    nodes = [ZMAX / 2 * (1 - mp.cos((2 * k + 1) * mp.pi / (2 * n))) for k in range(n)]
    a = mp.matrix([[x ** j for j in range(n)] for x in nodes])
    c = mp.lu_solve(a, mp.matrix([target(x) for x in nodes]))
    grid = [ZMAX * i / 2000 for i in range(2001)]
    err = max(abs(sum(c[j] * z ** j for j in range(n)) / target(z) - 1) for z in grid)
    return c, err


for n, name in ((8, "double"), (4, "float")):
    c, err = fit(n)
    print("%s (%d terms, worst relative error %s):" % (name, n, mp.nstr(err, 3)))
    for j in range(n):
        print("  A%d %s" % (j, mp.nstr(c[j], 21)))
