/* fastmath.c - atan2 in fixed work for the path kernel, which needs the wrap
 * angle of every wrap-capable fibre at every evaluation (libm's atan2 was
 * 37 % of all instructions of the 40 laxity metrics on x86-64).
 *
 * Method: t = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; t is moved next to 0
 * by atan(t) = c_k + atan((t - tan c_k) / (1 + t tan c_k)) with c_k = k pi/8,
 * k = 0, 1, 2 chosen so that |u| <= tan(pi/16) = 0.199; atan(u) is then its
 * Taylor series in u^2 <= 0.0396, summed by Horner: 12 terms reach 1.5e-17
 * relative (double), 6 terms 3.8e-9 (float). The quadrant follows from the
 * signs. Every path does the same operations (k = 0 divides by 1 too), so the
 * instruction count does not depend on the arguments. Error against libm:
 * tests/test_fastmath.c. */
#include "core/core.h"

#define TAN_PI_16 PST_R(0.19891236737965800691)
#define TAN_3PI_16 PST_R(0.66817863791929891999)
#define TAN_PI_8 PST_R(0.41421356237309504880)
#define PI_8 PST_R(0.39269908169872415481)
#define PI_4 PST_R(0.78539816339744830962)
#define PI_2 PST_R(1.57079632679489661923)
#define PI PST_R(3.14159265358979323846)

/* Horner in z = u^2 of the Taylor coefficients (-1)^k / (2k + 1), written
 * out: a loop over a table costs twice the instructions */
#define C(k) (PST_R(1.0) / (pst_real)(2 * (k) + 1))
#ifdef PST_REAL_FLOAT
#define ATAN_SERIES(z)                                                                             \
    (C(0) - (z) * (C(1) - (z) * (C(2) - (z) * (C(3) - (z) * (C(4) - (z) * C(5))))))
#else
#define ATAN_SERIES(z)                                                                             \
    (C(0) - (z) * (C(1) - (z) * (C(2) - (z) * (C(3) - (z) * (C(4) - (z) * (C(5) - (z) *            \
    (C(6) - (z) * (C(7) - (z) * (C(8) - (z) * (C(9) - (z) * (C(10) - (z) * C(11))))))))))))
#endif

pst_real pst_atan2(pst_real y, pst_real x)
{
    pst_real ax = PST_M(fabs)(x), ay = PST_M(fabs)(y);
    pst_real hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
    pst_real t, c, base, u, z, a;
    if (!(hi > PST_R(0.0))) return PST_R(0.0); /* both zero */
    t = lo / hi;
    c = t <= TAN_PI_16 ? PST_R(0.0) : (t <= TAN_3PI_16 ? TAN_PI_8 : PST_R(1.0));
    base = t <= TAN_PI_16 ? PST_R(0.0) : (t <= TAN_3PI_16 ? PI_8 : PI_4);
    u = (t - c) / (PST_R(1.0) + t * c);
    z = u * u;
    a = base + u * ATAN_SERIES(z);
    if (ay > ax) a = PI_2 - a;
    if (x < PST_R(0.0)) a = PI - a;
    return y < PST_R(0.0) ? -a : a;
}
