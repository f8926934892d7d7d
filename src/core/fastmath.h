/* fastmath.h - atan2 in fixed work (included by core.h; pst_atan2 in
 * fastmath.c is its out-of-line copy) for the path kernel, which needs the wrap
 * angle of every wrap-capable fibre at every evaluation (libm's atan2 was
 * 37 % of all instructions of the 40 laxity metrics on x86-64).
 *
 * Method: t = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; t is moved next to 0
 * by atan(t) = c_k + atan((t - tan c_k) / (1 + t tan c_k)) with c_k = k pi/8
 * (one division: (lo - hi tan c_k) / (hi + lo tan c_k)),
 * k = 0, 1, 2 chosen so that |u| <= tan(pi/16) = 0.199; atan(u) is then u
 * times a polynomial in u^2 <= 0.0396 (below). The quadrant follows from the
 * signs. Every path does the same operations (k = 0 divides too), so the
 * instruction count does not depend on the arguments. Error against libm:
 * tests/test_fastmath.c. Inlined in the path kernel: behind a call every
 * live floating-point value spilled around it (x86-64 has no callee-saved
 * FP registers), 8 % of the 40 metrics' instructions. */
#ifndef PST_FASTMATH_H
#define PST_FASTMATH_H

#define PST_ATAN_TAN_PI_16 PST_R(0.19891236737965800691)
#define PST_ATAN_TAN_3PI_16 PST_R(0.66817863791929891999)
#define PST_ATAN_TAN_PI_8 PST_R(0.41421356237309504880)
#define PST_ATAN_PI_8 PST_R(0.39269908169872415481)
#define PST_ATAN_PI_4 PST_R(0.78539816339744830962)
#define PST_ATAN_PI_2 PST_R(1.57079632679489661923)
#define PST_ATAN_PI PST_R(3.14159265358979323846)

/* atan(u) / u as a polynomial in z = u^2 <= tan(pi/16)^2, interpolated at the
 * Chebyshev nodes of that interval (tools/atan_coeffs.py; near-minimax): 8
 * terms reach 9.4e-18 relative (double), 4 terms 2.0e-9 (float), against 12 and
 * 6 of the Taylor series. Horner written out: a loop over a table costs twice
 * the instructions. */
#ifdef PST_REAL_FLOAT
#define PST_ATAN_POLY(z) \
    (PST_R(0.999999998004278285087) + (z) * (PST_R(-0.333331717619079141437) + \
    (z) * (PST_R(0.199794707824339963962) + (z) * PST_R(-0.134441114519825747279))))
#else
#define PST_ATAN_POLY(z) \
    (PST_R(0.999999999999999990623) + (z) * (PST_R(-0.333333333333302990654) + \
    (z) * (PST_R(0.199999999983872750648) + (z) * (PST_R(-0.142857139587397061761) + \
    (z) * (PST_R(0.111110784963278976362) + (z) * (PST_R(-0.0908913717269654270829) + \
    (z) * (PST_R(0.0763866863087169712023) + (z) * PST_R(-0.0580909140881853937995))))))))
#endif

PST_ALWAYS_INLINE pst_real pst_atan2_inline(pst_real y, pst_real x)
{
    pst_real ax = PST_M(fabs)(x), ay = PST_M(fabs)(y);
    pst_real hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
    pst_real c, base, u, z, a;
    int k;
    if (!(hi > PST_R(0.0))) return PST_R(0.0); /* both zero */
    /* t = lo / hi against the thresholds without dividing; then one division:
     * (t - c) / (1 + t c) = (lo - c hi) / (hi + c lo) */
    k = (lo <= PST_ATAN_TAN_PI_16 * hi) ? 0 : (lo <= PST_ATAN_TAN_3PI_16 * hi ? 1 : 2);
    c = k == 0 ? PST_R(0.0) : (k == 1 ? PST_ATAN_TAN_PI_8 : PST_R(1.0));
    base = k == 0 ? PST_R(0.0) : (k == 1 ? PST_ATAN_PI_8 : PST_ATAN_PI_4);
    u = (lo - c * hi) / (hi + c * lo);
    z = u * u;
    a = base + u * PST_ATAN_POLY(z);
    if (ay > ax) a = PST_ATAN_PI_2 - a;
    if (x < PST_R(0.0)) a = PST_ATAN_PI - a;
    return y < PST_R(0.0) ? -a : a;
}

#endif /* PST_FASTMATH_H */
