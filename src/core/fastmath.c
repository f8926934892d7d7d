/* SPDX-License-Identifier: BSD-3-Clause */
/* fastmath.c - the out-of-line pst_atan2 and pst_sincos_deg (tests/test_fastmath.c
 * measures them against libm); the path kernel inlines pst_atan2_inline (core.h). */
#include "core/core.h"

pst_real pst_atan2(pst_real y, pst_real x) { return pst_atan2_inline(y, x); }

/* Taylor series (coefficients (-1)^k / (2k+1)! and (-1)^k / (2k)!) on
 * |u| <= pi/4 (+ rounding): the first term left out is below 6.5e-17 (double:
 * u^17/17!) and 1.7e-9 (float: u^11/11!) of the result. */
#ifdef PST_REAL_FLOAT
#define PST_SIN_POLY(z) \
    (PST_R(-0.16666666666666666) + (z) * (PST_R(0.008333333333333333) + \
    (z) * (PST_R(-0.0001984126984126984) + (z) * PST_R(2.75573192239858925e-06))))
#define PST_COS_POLY(z) \
    (PST_R(0.041666666666666664) + (z) * (PST_R(-0.001388888888888889) + \
    (z) * (PST_R(2.48015873015873016e-05) + (z) * PST_R(-2.75573192239858883e-07))))
#else
#define PST_SIN_POLY(z) \
    (PST_R(-0.16666666666666666) + (z) * (PST_R(0.008333333333333333) + \
    (z) * (PST_R(-0.0001984126984126984) + (z) * (PST_R(2.75573192239858925e-06) + \
    (z) * (PST_R(-2.50521083854417202e-08) + (z) * (PST_R(1.60590438368216133e-10) + \
    (z) * PST_R(-7.64716373181981641e-13)))))))
#define PST_COS_POLY(z) \
    (PST_R(0.041666666666666664) + (z) * (PST_R(-0.001388888888888889) + \
    (z) * (PST_R(2.48015873015873016e-05) + (z) * (PST_R(-2.75573192239858883e-07) + \
    (z) * (PST_R(2.08767569878681002e-09) + (z) * (PST_R(-1.14707455977297245e-11) + \
    (z) * PST_R(4.77947733238738525e-14)))))))
#endif

void pst_sincos_deg(pst_real deg, pst_real *s, pst_real *c)
{
    /* n = the nearest multiple of 90 degrees; the reduction is done in degrees
     * (90 n is exact), so no multiple of pi is rounded */
    pst_real q = deg * PST_R(0.011111111111111112);
    long n = (long)(q < PST_R(0.0) ? q - PST_R(0.5) : q + PST_R(0.5));
    pst_real u = (deg - PST_R(90.0) * (pst_real)n) * PST_DEG, z = u * u;
    pst_real sn = u + u * z * PST_SIN_POLY(z);
    pst_real cs = PST_R(1.0) - PST_R(0.5) * z + z * z * PST_COS_POLY(z);
    unsigned long quadrant = (unsigned long)n; /* also for n < 0: modulo 2^N */
    if ((quadrant & 1u) != 0u) { /* (s, c) of u + 90 = (c, -s) */
        pst_real t = sn;
        sn = cs;
        cs = -t;
    }
    if ((quadrant & 2u) != 0u) { /* of u + 180 = (-s, -c) */
        sn = -sn;
        cs = -cs;
    }
    *s = sn;
    *c = cs;
}
