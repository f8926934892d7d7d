/* SPDX-License-Identifier: BSD-3-Clause */
/* test_fastmath.c - the library's fixed-work atan2 against libm: exact
 * values, every quadrant and axis, and random arguments over 14 decades; its
 * sine and cosine in degrees against a wider reference. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "core/core.h"

#ifdef PST_REAL_FLOAT
#define LIBM_ATAN2(y, x) atan2f(y, x)
#define ULP_OF(v) ((double)(nextafterf((float)(v), INFINITY) - (float)(v)))
#define MAX_ULP 3.0
#else
#define LIBM_ATAN2(y, x) atan2(y, x)
#define ULP_OF(v) (nextafter((v), INFINITY) - (v))
#define MAX_ULP 3.0
#endif

static const double pi_deg = 3.14159265358979323846 / 180.0;
static unsigned long long rng = 0x9E3779B97F4A7C15ull;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) * (1.0 / 9007199254740992.0);
}

/* error of pst_atan2(y, x) in ulp of libm's result */
static double ulp_error(pst_real y, pst_real x)
{
    pst_real want = LIBM_ATAN2(y, x), got = pst_atan2(y, x);
    double aw = fabs((double)want);
    double ulp = aw > 0.0 ? ULP_OF(fabs(want)) : ULP_OF((pst_real)1e-30);
    return fabs((double)got - (double)want) / ulp;
}

/* pst_sincos_deg against sin/cos of the next wider type (the reduction is in
 * degrees: the reference reduces modulo 360 exactly, then rounds deg * pi / 180
 * in that type) */
#ifdef PST_REAL_FLOAT
typedef double wide;
#define WSIN(x) sin(x)
#define WCOS(x) cos(x)
#define WFMOD(x, y) fmod(x, y)
#else
typedef long double wide;
#define WSIN(x) sinl(x)
#define WCOS(x) cosl(x)
#define WFMOD(x, y) fmodl(x, y)
#endif
/* whether the reference type is wider than pst_real at run time */
static int wide_is_wider(void)
{
    volatile wide one = (wide)1, tiny = (wide)PST_REAL_EPS / (wide)4;
    return one + tiny != one;
}

static double sincos_error(pst_real deg)
{
    const wide rad = (wide)3.14159265358979323846264338327950288L / (wide)180;
    const wide x = WFMOD((wide)deg, (wide)360) * rad;
    pst_real s, c;
    double es, ec;
    pst_sincos_deg(deg, &s, &c);
    es = fabs((double)((wide)s - WSIN(x)));
    ec = fabs((double)((wide)c - WCOS(x)));
    return (es > ec ? es : ec) / (double)PST_REAL_EPS;
}

static void test_sincos(void)
{
    static const double ends[] = {0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 360.0, 540.0};
    pst_real s, c;
    double worst = 0.0;
    int i, k;
    /* exact at the multiples of 90 degrees, the signs of every quadrant */
    pst_sincos_deg(PST_R(0.0), &s, &c);
    CHECK(s == PST_R(0.0) && c == PST_R(1.0));
    pst_sincos_deg(PST_R(90.0), &s, &c);
    CHECK(s == PST_R(1.0) && c == PST_R(0.0));
    pst_sincos_deg(PST_R(-90.0), &s, &c);
    CHECK(s == PST_R(-1.0) && c == PST_R(0.0));
    pst_sincos_deg(PST_R(180.0), &s, &c);
    CHECK(s == PST_R(0.0) && c == PST_R(-1.0));
    pst_sincos_deg(PST_R(-270.0), &s, &c);
    CHECK(s == PST_R(1.0) && c == PST_R(0.0));
    pst_sincos_deg(PST_R(30.0), &s, &c);
    CHECK_NEAR(s, 0.5, 2 * PST_REAL_EPS);
    pst_sincos_deg(PST_R(-150.0), &s, &c);
    CHECK_NEAR(s, -0.5, 2 * PST_REAL_EPS);
    CHECK_NEAR(c, -0.8660254037844386, 2 * PST_REAL_EPS);
    pst_sincos_deg(PST_R(1e-20), &s, &c);
    CHECK(s > PST_R(0.0) && fabs((double)s / (1e-20 * pi_deg) - 1.0) < 4 * PST_REAL_EPS);
    /* both sides of the quadrant boundaries (the reduction switches at 45 + 90 k) */
    for (k = 0; k < 9; k++)
        for (i = -3; i <= 3; i++) {
            double e1 = sincos_error((pst_real)(ends[k] * (1.0 + i * 1e-6)));
            double e2 = sincos_error((pst_real)(-ends[k] * (1.0 + i * 1e-6)));
            if (e1 > worst) worst = e1;
            if (e2 > worst) worst = e2;
        }
    /* random angles over the poses' range and far beyond it */
    for (i = 0; i < 200000; i++) {
        double span = i % 4 == 0 ? 1e6 : 540.0;
        double e = sincos_error((pst_real)((2.0 * urand() - 1.0) * span));
        if (e > worst) worst = e;
    }
    /* valgrind runs long double as double: the reference then carries its own
     * rounding (up to ~1 eps), so the bound widens by that */
    CHECK(worst <= (wide_is_wider() ? 2.0 : 3.0));
    printf("  pst_sincos_deg against the wider type%s: worst %.2f eps (absolute) over 200,127 angles\n",
           wide_is_wider() ? "" : " (not wider at run time)", worst);
}

int main(void)
{
    const double pi = 3.14159265358979323846;
    double worst = 0.0;
    int i;
    /* exact values and the axes */
    CHECK(pst_atan2(PST_R(0.0), PST_R(0.0)) == PST_R(0.0));
    CHECK(pst_atan2(PST_R(0.0), PST_R(2.0)) == PST_R(0.0));
    CHECK_NEAR(pst_atan2(PST_R(1.0), PST_R(1.0)), pi / 4, 2 * PST_REAL_EPS);
    CHECK_NEAR(pst_atan2(PST_R(3.0), PST_R(0.0)), pi / 2, 2 * PST_REAL_EPS);
    CHECK_NEAR(pst_atan2(PST_R(0.0), PST_R(-1.0)), pi, 4 * PST_REAL_EPS);
    CHECK_NEAR(pst_atan2(PST_R(-1.0), PST_R(-1.0)), -3 * pi / 4, 4 * PST_REAL_EPS);
    CHECK_NEAR(pst_atan2(PST_R(-2.0), PST_R(0.0)), -pi / 2, 2 * PST_REAL_EPS);
    CHECK(pst_atan2(PST_R(-1e-30), PST_R(1.0)) < PST_R(0.0));
    /* the reduction's interval ends, both sides */
    {
        static const double ends[] = {0.19891236737965800691, 0.66817863791929891999, 1.0};
        int k, s;
        for (k = 0; k < 3; k++)
            for (s = -2; s <= 2; s++) {
                double t = ends[k] * (1.0 + s * 1e-7);
                double e = ulp_error((pst_real)t, PST_R(1.0));
                if (e > worst) worst = e;
                CHECK(e <= MAX_ULP);
            }
    }
    /* random arguments, all quadrants, magnitudes 1e-7 .. 1e7 */
    for (i = 0; i < 200000; i++) {
        pst_real y = (pst_real)((2.0 * urand() - 1.0) * pow(10.0, 14.0 * urand() - 7.0));
        pst_real x = (pst_real)((2.0 * urand() - 1.0) * pow(10.0, 14.0 * urand() - 7.0));
        double e = ulp_error(y, x);
        if (e > worst) worst = e;
        if (e > MAX_ULP) CHECK(e <= MAX_ULP); /* one line per bad case */
    }
    CHECK(worst <= MAX_ULP);
    printf("  pst_atan2 against libm: worst %.2f ulp over 200,015 arguments\n", worst);
    test_sincos();
    return check_report("test_fastmath");
}
