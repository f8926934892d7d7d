#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Coefficients of pst_atan2's polynomial (PST_ATAN_POLY, src/core/core.h) and
of the path kernel's (PST_ATAN8_POLY).

atan(u) / u as a polynomial in z = u^2 on [0, tan(pi/16)^2] (pst_atan2's
three-way reduction) and on [0, tan(pi/8)^2] (the path kernel's one-point
reduction), interpolated at the Chebyshev nodes of that interval in 50-digit
arithmetic (near-minimax), for n = 8 / 4 terms and 12 / 5 terms (double /
float). Prints each set and its worst relative error over 2001 points. Needs
mpmath (Debian: python3-mpmath)."""
import mpmath as mp

mp.mp.dps = 50


def target(z):
    if z == 0:
        return mp.mpf(1)
    s = mp.sqrt(z)
    return mp.atan(s) / s


def fit(n, zmax):
    nodes = [zmax / 2 * (1 - mp.cos((2 * k + 1) * mp.pi / (2 * n))) for k in range(n)]
    a = mp.matrix([[x ** j for j in range(n)] for x in nodes])
    c = mp.lu_solve(a, mp.matrix([target(x) for x in nodes]))
    grid = [zmax * i / 2000 for i in range(2001)]
    err = max(abs(sum(c[j] * z ** j for j in range(n)) / target(z) - 1) for z in grid)
    return c, err


for k, terms in ((16, ((8, "double"), (4, "float"))), (8, ((12, "double"), (5, "float")))):
    for n, name in terms:
        c, err = fit(n, mp.tan(mp.pi / k) ** 2)
        print("z <= tan(pi/%d)^2, %s (%d terms, worst relative error %s):" % (k, name, n, mp.nstr(err, 3)))
        for j in range(n):
            print("  A%d %s" % (j, mp.nstr(c[j], 21)))
