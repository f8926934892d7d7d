/* SPDX-License-Identifier: BSD-3-Clause */
/* test_fibre.c - force law, wrapping path and bundle: exact values and analytic cases. */
#include "check.h"
#include "pst.h"

#if defined(PST_REAL_FLOAT)
#define TOL 2e-4 /* relative, single precision */
#else
#define TOL 1e-10
#endif
#define PI 3.14159265358979323846

static void test_law_values(void)
{
    pst_fibre_law_out o;
    const double k = 1000.0, e1 = 0.03;
    CHECK_RC(pst_fibre_law((pst_real)k, (pst_real)-0.01, &o), PST_OK);
    CHECK(o.tension == 0 && o.slope == 0 && o.energy == 0); /* tension only */
    CHECK_RC(pst_fibre_law((pst_real)k, 0, &o), PST_OK);
    CHECK(o.tension == 0);
    /* toe region: 0.25 k e^2 / e1 at e = 0.03 -> 0.25*1000*0.0009/0.03 = 7.5 N */
    CHECK_RC(pst_fibre_law((pst_real)k, (pst_real)0.03, &o), PST_OK);
    CHECK_NEAR(o.tension, 7.5, 7.5 * TOL);
    CHECK_NEAR(o.slope, 500.0, 500.0 * TOL);
    CHECK_NEAR(o.energy, k * 0.03 * 0.03 * 0.03 / (12 * e1), 1e-3 * TOL);
    /* linear region: k (e - e1) at e = 0.1 -> 70 N */
    CHECK_RC(pst_fibre_law((pst_real)k, (pst_real)0.1, &o), PST_OK);
    CHECK_NEAR(o.tension, 70.0, 70.0 * TOL);
    CHECK_NEAR(o.slope, k, k * TOL);
    /* energy = (2/3) k e1^2 + k((e-e1)^2 - e1^2)/2 */
    CHECK_NEAR(o.energy, k * (2.0 / 3.0 * e1 * e1 + 0.5 * (0.07 * 0.07 - e1 * e1)), 5e-3 * TOL * 100);
}

static void test_law_continuity(void)
{
    /* C1 at 2 e1: both sides give k e1 and slope k */
    pst_fibre_law_out lo, hi;
    const pst_real k = 250, e = (pst_real)0.06, h = (pst_real)1e-4;
    CHECK_RC(pst_fibre_law(k, e - h, &lo), PST_OK);
    CHECK_RC(pst_fibre_law(k, e + h, &hi), PST_OK);
    CHECK_NEAR(lo.tension, 250 * 0.03, 250 * 2 * 1e-4 + 1e-3);
    CHECK_NEAR(hi.tension, 250 * 0.03, 250 * 2 * 1e-4 + 1e-3);
    CHECK_NEAR(lo.slope, hi.slope, 250 * 1e-2);
    CHECK_NEAR(lo.energy, hi.energy, 250 * 0.03 * 2 * h * 1.01);
}

static void test_law_energy_derivative(void)
{
    /* d(energy)/de == tension, by central differences across all regions */
    const pst_real k = 400;
    int i;
    for (i = 0; i < 40; i++) {
        double e = -0.02 + 0.005 * i, h = 1e-4;
        pst_fibre_law_out a, b, c;
        CHECK_RC(pst_fibre_law(k, (pst_real)(e + h), &a), PST_OK);
        CHECK_RC(pst_fibre_law(k, (pst_real)(e - h), &b), PST_OK);
        CHECK_RC(pst_fibre_law(k, (pst_real)e, &c), PST_OK);
        CHECK_NEAR((a.energy - b.energy) / (2 * h), c.tension, 1e-2 + 1e-3 * c.tension);
        CHECK_NEAR((a.tension - b.tension) / (2 * h), c.slope, k * 0.02);
    }
}

static void test_law_errors(void)
{
    pst_fibre_law_out o = {123, 456, 789};
    CHECK_RC(pst_fibre_law(1, (pst_real)NAN, &o), PST_E_NONFINITE);
    CHECK_RC(pst_fibre_law((pst_real)INFINITY, 0, &o), PST_E_NONFINITE);
    CHECK_RC(pst_fibre_law(-1, (pst_real)0.1, &o), PST_E_RANGE);
    CHECK_RC(pst_fibre_law(1, (pst_real)0.1, NULL), PST_E_NULL);
    CHECK(o.tension == 123 && o.slope == 456 && o.energy == 789); /* untouched on error */
}

static void test_path_cases(void)
{
    const double R = 10.0;
    pst_path p;
    /* clear chord: a=(2R,0,0), b=(0,2R,0): chord distance sqrt(2) R > R */
    {
        pst_real a[3] = {(pst_real)(2 * R), 0, 0}, b[3] = {0, (pst_real)(2 * R), 0};
        CHECK_RC(pst_path_wrap(a, b, (pst_real)R, &p), PST_OK);
        CHECK(p.wrapped == 0);
        CHECK_NEAR(p.length, 2 * sqrt(2.0) * R, 2 * R * TOL);
    }
    /* hand case: a=(2R,0,0), b=sqrt(2) R at 150 deg: L = R (sqrt3 + 1 + pi/4) */
    {
        double phi = 150 * PI / 180;
        pst_real a[3] = {(pst_real)(2 * R), 0, 0};
        pst_real b[3] = {(pst_real)(sqrt(2.0) * R * cos(phi)), (pst_real)(sqrt(2.0) * R * sin(phi)), 0};
        CHECK_RC(pst_path_wrap(a, b, (pst_real)R, &p), PST_OK);
        CHECK(p.wrapped == 1);
        CHECK_NEAR(p.length, R * (sqrt(3.0) + 1 + PI / 4), 4 * R * TOL);
        CHECK_NEAR(p.wrap_arc, R * PI / 4, 4 * R * TOL);
        /* path leaves b along the tangent: dl_db . b = tangent length / |b| * |b| ... */
        CHECK_NEAR(p.dl_db[0] * b[0] + p.dl_db[1] * b[1] + p.dl_db[2] * b[2], R, 4 * R * TOL);
        CHECK_NEAR(p.dl_db[2], 0, TOL);
    }
    /* degenerate plane: b opposite a through the centre: L = 2 sqrt3 R + pi R / 3 */
    {
        pst_real a[3] = {(pst_real)(2 * R), 0, 0}, b[3] = {(pst_real)(-2 * R), 0, 0};
        double n;
        CHECK_RC(pst_path_wrap(a, b, (pst_real)R, &p), PST_OK);
        CHECK(p.wrapped == 1);
        CHECK_NEAR(p.length, 2 * sqrt(3.0) * R + PI * R / 3, 4 * R * TOL);
        n = sqrt(p.dl_db[0] * p.dl_db[0] + p.dl_db[1] * p.dl_db[1] + p.dl_db[2] * p.dl_db[2]);
        CHECK_NEAR(n, 1, 10 * TOL);
    }
    /* no wrap sphere (radius 0): straight even through the centre */
    {
        pst_real a[3] = {5, 0, 0}, b[3] = {-5, 0, 0};
        CHECK_RC(pst_path_wrap(a, b, 0, &p), PST_OK);
        CHECK(p.wrapped == 0);
        CHECK_NEAR(p.length, 10, 10 * TOL);
    }
}

static void test_path_gradient_fd(void)
{
    /* dl_db against central differences at random wrapped and straight configurations */
    unsigned seed = 12345;
    int n, i, j;
    for (n = 0; n < 200; n++) {
        pst_real a[3], b[3];
        pst_path p, q1, q2;
        for (i = 0; i < 3; i++) {
            seed = seed * 1103515245u + 12345u;
            a[i] = (pst_real)(((seed >> 8) % 2000) / 1000.0 - 1.0);
            seed = seed * 1103515245u + 12345u;
            b[i] = (pst_real)(((seed >> 8) % 2000) / 1000.0 - 1.0);
        }
        {
            double na = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
            double nb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
            for (i = 0; i < 3; i++) {
                a[i] = (pst_real)(a[i] * 25 / na);
                b[i] = (pst_real)(b[i] * 32 / nb);
            }
        }
        if (pst_path_wrap(a, b, 20, &p) != PST_OK) {
            CHECK(0);
            continue;
        }
        for (j = 0; j < 3; j++) {
            double h = 1e-3;
            pst_real b1[3] = {b[0], b[1], b[2]}, b2[3] = {b[0], b[1], b[2]};
            b1[j] = (pst_real)(b1[j] + h);
            b2[j] = (pst_real)(b2[j] - h);
            CHECK_RC(pst_path_wrap(a, b1, 20, &q1), PST_OK);
            CHECK_RC(pst_path_wrap(a, b2, 20, &q2), PST_OK);
#if defined(PST_REAL_FLOAT)
            CHECK_NEAR((q1.length - q2.length) / (2 * h), p.dl_db[j], 3e-2);
#else
            CHECK_NEAR((q1.length - q2.length) / (2 * h), p.dl_db[j], 1e-5);
#endif
        }
    }
}

/* The wrap arc against libm's atan2 in double on the same (rounded) ends, over
 * the domain the kernel meets: ends 1.02-3 radii out, every direction, the
 * arc theta - wrap_angle in (0, pi - wrap_angle]. The kernel's half-angle
 * form (core.h) errs by a few rounding of theta, plus the inputs' own a . b
 * rounding, eps / sin(theta) near the antipode: the bound below. */
static void test_path_arc_libm(void)
{
    unsigned seed = 12345u;
    double worst = 0;
    int n, i, wrapped = 0;
    for (n = 0; n < 20000; n++) {
        pst_real a[3], b[3];
        double r, na, nb, ca[3], th, w, ab, s, ref, tol;
        pst_path p;
        for (i = 0; i < 3; i++) {
            seed = seed * 1103515245u + 12345u;
            a[i] = (pst_real)(((seed >> 8) % 20001) / 10000.0 - 1.0);
            seed = seed * 1103515245u + 12345u;
            b[i] = (pst_real)(((seed >> 8) % 20001) / 10000.0 - 1.0);
        }
        seed = seed * 1103515245u + 12345u;
        r = 5 + ((seed >> 8) % 2501) / 100.0; /* 5-30 mm */
        na = sqrt((double)a[0] * a[0] + (double)a[1] * a[1] + (double)a[2] * a[2]);
        nb = sqrt((double)b[0] * b[0] + (double)b[1] * b[1] + (double)b[2] * b[2]);
        if (na < 1e-3 || nb < 1e-3) continue;
        seed = seed * 1103515245u + 12345u;
        for (i = 0; i < 3; i++) a[i] = (pst_real)(a[i] * r * (1.02 + ((seed >> 8) % 1000) / 500.0) / na);
        seed = seed * 1103515245u + 12345u;
        for (i = 0; i < 3; i++) b[i] = (pst_real)(b[i] * r * (1.02 + ((seed >> 8) % 1000) / 500.0) / nb);
        CHECK_RC(pst_path_wrap(a, b, (pst_real)r, &p), PST_OK);
        na = sqrt((double)a[0] * a[0] + (double)a[1] * a[1] + (double)a[2] * a[2]);
        nb = sqrt((double)b[0] * b[0] + (double)b[1] * b[1] + (double)b[2] * b[2]);
        ca[0] = (double)a[1] * b[2] - (double)a[2] * b[1];
        ca[1] = (double)a[2] * b[0] - (double)a[0] * b[2];
        ca[2] = (double)a[0] * b[1] - (double)a[1] * b[0];
        ab = (double)a[0] * b[0] + (double)a[1] * b[1] + (double)a[2] * b[2];
        s = sqrt(ca[0] * ca[0] + ca[1] * ca[1] + ca[2] * ca[2]);
        th = atan2(s, ab);
        w = acos((double)(pst_real)r / na) + acos((double)(pst_real)r / nb);
        if (!p.wrapped) continue; /* the wrap test itself: tests above */
        wrapped++;
        ref = r * (th - w);
        tol = 16 * PST_REAL_EPS * r * (1 + na * nb / (s + PST_REAL_EPS * na * nb));
        CHECK(fabs(p.wrap_arc - ref) <= tol);
        if (fabs(p.wrap_arc - ref) / tol > worst) worst = fabs(p.wrap_arc - ref) / tol;
    }
    CHECK(wrapped > 2000);
    printf("  wrap arc against libm atan2: %d wrapped paths, worst %.3f of the bound\n", wrapped, worst);
}

static void test_path_errors(void)
{
    pst_real a[3] = {30, 0, 0}, in[3] = {5, 0, 0}, nan3[3] = {0, (pst_real)NAN, 0};
    pst_path p = {1, {2, 3, 4}, 5, 6};
    CHECK_RC(pst_path_wrap(a, in, 10, &p), PST_E_INSIDE);
    CHECK_RC(pst_path_wrap(in, a, 10, &p), PST_E_INSIDE);
    CHECK_RC(pst_path_wrap(a, (pst_real[3]){10, 0, 0}, 10, &p), PST_E_INSIDE); /* on the sphere */
    CHECK_RC(pst_path_wrap(a, a, 10, &p), PST_E_GEOMETRY);
    CHECK_RC(pst_path_wrap(a, nan3, 10, &p), PST_E_NONFINITE);
    CHECK_RC(pst_path_wrap(a, in, -1, &p), PST_E_RANGE);
    CHECK_RC(pst_path_wrap(a, in, (pst_real)INFINITY, &p), PST_E_NONFINITE);
    CHECK_RC(pst_path_wrap(NULL, a, 10, &p), PST_E_NULL);
    CHECK(p.length == 1 && p.wrapped == 6);
}

/* A fibre over a sphere about a pin joint: rotating the insertion by q about the
 * plane normal lengthens it by exactly R q, with moment arm R. */
static void test_pin_joint(void)
{
    const double R = 22.0;
    pst_fibre f;
    int i;
    f.origin[0] = 40; f.origin[1] = 0; f.origin[2] = 0;
    f.insertion[0] = -30; f.insertion[1] = 25; f.insertion[2] = 0;
    f.slack_length = 10; /* taut */
    f.strain_length = 50;
    f.stiffness = 5000;
    CHECK_RC(pst_fibre_prepare(&f, (pst_real)R), PST_OK);
    {
        pst_real l0 = 0;
        for (i = 0; i <= 6; i++) {
            double q = 0.1 * i;
            pst_rigid pose = {{(pst_real)cos(q), (pst_real)-sin(q), 0, (pst_real)sin(q), (pst_real)cos(q), 0, 0, 0, 1},
                              {0, 0, 0}};
            pst_bundle_load load;
            pst_real t;
            pst_path p;
            pst_real b[3];
            b[0] = (pst_real)(cos(q) * f.insertion[0] - sin(q) * f.insertion[1]);
            b[1] = (pst_real)(sin(q) * f.insertion[0] + cos(q) * f.insertion[1]);
            b[2] = 0;
            CHECK_RC(pst_path_wrap(f.origin, b, (pst_real)R, &p), PST_OK);
            CHECK(p.wrapped == 1);
            if (i == 0) l0 = p.length;
            CHECK_NEAR(p.length - l0, R * q, 1e-3 * R);
            CHECK_RC(pst_bundle_eval(&f, 1, &pose, &load, &t), PST_OK);
            /* moment about z on the insertion body: -T * R (resists increasing q) */
            CHECK_NEAR(load.moment[2], -t * R, 1e-3 * t * R);
            CHECK_NEAR(load.moment[0], 0, 1e-3 * t);
        }
    }
}

/* Knee-style bundle: straight fibres with a translation; force and moment are
 * the gradients of the energy (virtual work). */
static void test_bundle_translation_fd(void)
{
    pst_fibre f[3];
    pst_rigid pose = {{1, 0, 0, 0, 1, 0, 0, 0, 1}, {1, -2, 3}};
    pst_bundle_load load;
    int i, j;
    const pst_real o[3][3] = {{10, 40, 5}, {-12, 38, 0}, {0, 42, -8}};
    const pst_real ins[3][3] = {{11, -30, 4}, {-10, -35, 2}, {2, -31, -6}};
    for (i = 0; i < 3; i++) {
        for (j = 0; j < 3; j++) {
            f[i].origin[j] = o[i][j];
            f[i].insertion[j] = ins[i][j];
        }
        f[i].slack_length = 66;
        f[i].strain_length = 66;
        f[i].stiffness = 3000;
        CHECK_RC(pst_fibre_prepare(&f[i], 0), PST_OK);
    }
    CHECK_RC(pst_bundle_eval(f, 3, &pose, &load, NULL), PST_OK);
    CHECK(load.energy > 0);
    for (j = 0; j < 3; j++) {
#if defined(PST_REAL_FLOAT)
        double h = 5e-2; /* energy differences need a larger step in single precision */
#else
        double h = 1e-3;
#endif
        pst_rigid p1 = pose, p2 = pose;
        pst_bundle_load l1, l2;
        p1.translation[j] = (pst_real)(p1.translation[j] + h);
        p2.translation[j] = (pst_real)(p2.translation[j] - h);
        CHECK_RC(pst_bundle_eval(f, 3, &p1, &l1, NULL), PST_OK);
        CHECK_RC(pst_bundle_eval(f, 3, &p2, &l2, NULL), PST_OK);
        CHECK_NEAR(-(l1.energy - l2.energy) / (2 * h), load.force[j], 2e-3 * fabs(load.force[j]) + 1e-2);
    }
    /* a wrapping fibre cannot be translated */
    CHECK_RC(pst_fibre_prepare(&f[0], 5), PST_OK);
    CHECK_RC(pst_bundle_eval(f, 3, &pose, &load, NULL), PST_E_ARG);
    CHECK_RC(pst_bundle_eval(f, 0, &pose, &load, NULL), PST_E_ARG);
    pose.rotation[4] = (pst_real)NAN;
    CHECK_RC(pst_bundle_eval(f, 3, &pose, &load, NULL), PST_E_NONFINITE);
    CHECK_RC(pst_fibre_prepare(&f[0], 45), PST_E_INSIDE);
}

int main(void)
{
    test_law_values();
    test_law_continuity();
    test_law_energy_derivative();
    test_law_errors();
    test_path_cases();
    test_path_gradient_fd();
    test_path_errors();
    test_path_arc_libm();
    test_pin_joint();
    test_bundle_translation_fd();
    return check_report("test_fibre");
}
