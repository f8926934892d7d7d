/* SPDX-License-Identifier: BSD-3-Clause */
/* test_stepwise.c - the offline regression machinery against independent
 * computations: F-distribution tails with closed forms and published critical
 * values, QR least squares against normal equations in long double, and the
 * stepwise selection on data with a known model. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "population.h"
#include "regress.h"
#include "stepwise.h"

#define PI 3.14159265358979323846

static void test_f_distribution(void)
{
    double f, d2;
    /* F(1, 1): P(F > f) = 1 - (2/pi) atan(sqrt f) */
    for (f = 0.05; f < 200; f *= 1.7) CHECK_NEAR(sw_f_pvalue(f, 1, 1), 1 - 2 / PI * atan(sqrt(f)), 1e-12);
    /* F(2, d2): P(F > f) = (1 + 2 f / d2)^(-d2 / 2) */
    for (d2 = 1; d2 <= 400; d2 *= 3)
        for (f = 0.01; f < 50; f *= 2.3) CHECK_NEAR(sw_f_pvalue(f, 2, d2), pow(1 + 2 * f / d2, -d2 / 2), 1e-12);
    /* published critical values (upper 5 % and 1 % points) */
    CHECK_NEAR(sw_f_pvalue(4.9646, 1, 10), 0.05, 1e-5);
    CHECK_NEAR(sw_f_pvalue(3.9361, 1, 100), 0.05, 1e-5);
    CHECK_NEAR(sw_f_pvalue(3.4928, 2, 20), 0.05, 1e-5);
    CHECK_NEAR(sw_f_pvalue(7.5625, 1, 30), 0.01, 1e-5);
    CHECK_NEAR(sw_f_pvalue(3.3258, 5, 10), 0.05, 1e-5);
    CHECK_NEAR(sw_f_pvalue(2.8661, 4, 20), 0.05, 1e-5);
    CHECK_NEAR(sw_f_pvalue(3.8415 * 1.0, 1, 1e7), 0.05, 1e-5); /* chi-square(1) limit */
    CHECK(sw_f_pvalue(0, 1, 10) == 1.0 && sw_f_pvalue(-1, 1, 10) == 1.0);
    CHECK(sw_f_pvalue(INFINITY, 1, 10) == 0.0);
    /* incomplete beta: symmetry and I_x(1, 1) = x */
    CHECK_NEAR(sw_incomplete_beta(0.3, 1, 1), 0.3, 1e-14);
    CHECK_NEAR(sw_incomplete_beta(0.3, 2.5, 4) + sw_incomplete_beta(0.7, 4, 2.5), 1.0, 1e-13);
    CHECK_NEAR(sw_incomplete_beta(0.5, 3, 3), 0.5, 1e-14);
    CHECK(isnan(sw_incomplete_beta(1.5, 1, 1)) && isnan(sw_incomplete_beta(0.5, 0, 1)));
}

/* normal equations in long double with Gauss-Jordan: an independent route */
static void normal_equations(const double *X, int n, int p, const int *cols, int m, const double *y,
                             long double *coef)
{
    long double a[16][17];
    int i, j, k, r;
    for (j = 0; j <= m; j++)
        for (k = 0; k <= m + 1; k++) a[j][k] = 0;
    for (r = 0; r < n; r++) {
        long double row[16];
        row[0] = 1;
        for (j = 0; j < m; j++) row[j + 1] = X[r * p + cols[j]];
        for (j = 0; j <= m; j++) {
            for (k = 0; k <= m; k++) a[j][k] += row[j] * row[k];
            a[j][m + 1] += row[j] * y[r];
        }
    }
    for (i = 0; i <= m; i++) {
        long double piv = a[i][i];
        for (k = 0; k <= m + 1; k++) a[i][k] /= piv;
        for (j = 0; j <= m; j++)
            if (j != i) {
                long double f = a[j][i];
                for (k = 0; k <= m + 1; k++) a[j][k] -= f * a[i][k];
            }
    }
    for (i = 0; i <= m; i++) coef[i] = a[i][m + 1];
}

static void test_lsq_and_stepwise(void)
{
    enum { N = 300, P = 12 };
    static double X[N * P], y[N];
    double coef[P + 1], sse, coef_sw[P];
    long double ref[P + 1];
    int cols[P], in_model[P], i, j, rep, exact_terms = 0, spurious = 0;
    rng_xoshiro rng;
    sw_options o;
    sw_result r;
    rng_xoshiro_seed(&rng, 99);
    sw_options_default(&o);
    CHECK(o.p_enter == 0.05 && o.p_remove == 0.10);
    for (rep = 0; rep < 20; rep++) {
        for (i = 0; i < N * P; i++) X[i] = pop_norm_quantile(0.001 + 0.998 * rng_xoshiro_uniform(&rng));
        /* x5 nearly collinear with x1 + x2 (stepwise must pick the true ones) */
        for (i = 0; i < N; i++) X[i * P + 5] = X[i * P + 1] + X[i * P + 2] + 0.3 * X[i * P + 5];
        for (i = 0; i < N; i++)
            y[i] = 2.0 + 3.0 * X[i * P + 0] - 1.5 * X[i * P + 3] + 0.8 * X[i * P + 7] +
                   0.5 * pop_norm_quantile(0.001 + 0.998 * rng_xoshiro_uniform(&rng));
        /* QR least squares on a term set vs normal equations */
        for (j = 0; j < 6; j++) cols[j] = j * 2;
        CHECK_RC(sw_lsq(X, N, P, cols, 6, y, coef, &sse), 0);
        normal_equations(X, N, P, cols, 6, y, ref);
        for (j = 0; j <= 6; j++) CHECK_NEAR(coef[j], (double)ref[j], 1e-9);
        /* stepwise */
        r.in_model = in_model;
        r.coef = coef_sw;
        CHECK_RC(sw_stepwise(X, N, P, y, &o, &r), 0);
        exact_terms += in_model[0] && in_model[3] && in_model[7];
        for (j = 0; j < P; j++)
            if (j != 0 && j != 3 && j != 7) spurious += in_model[j];
        /* its coefficients are the plain least-squares fit on the selected terms */
        {
            int m = 0;
            for (j = 0; j < P; j++)
                if (in_model[j]) cols[m++] = j;
            normal_equations(X, N, P, cols, m, y, ref);
            CHECK_NEAR(r.intercept, (double)ref[0], 1e-9);
            for (j = 0; j < m; j++) CHECK_NEAR(coef_sw[cols[j]], (double)ref[j + 1], 1e-9);
            CHECK(r.n_selected == m);
        }
        /* every selected term is significant at p-remove, every other fails p-enter */
        {
            int m = 0, k;
            double sse_full, sse_less;
            for (j = 0; j < P; j++)
                if (in_model[j]) cols[m++] = j;
            CHECK_RC(sw_lsq(X, N, P, cols, m, y, coef, &sse_full), 0);
            for (k = 0; k < m; k++) {
                int less[P], q = 0, t;
                for (t = 0; t < m; t++)
                    if (t != k) less[q++] = cols[t];
                CHECK_RC(sw_lsq(X, N, P, less, q, y, coef, &sse_less), 0);
                CHECK(sw_f_pvalue((sse_less - sse_full) / (sse_full / (N - m - 1)), 1, N - m - 1) < o.p_remove);
            }
            for (j = 0; j < P; j++) {
                int more[P + 1], t;
                if (in_model[j]) continue;
                for (t = 0; t < m; t++) more[t] = cols[t];
                more[m] = j;
                CHECK_RC(sw_lsq(X, N, P, more, m + 1, y, coef, &sse_less), 0);
                CHECK(sw_f_pvalue((sse_full - sse_less) / (sse_less / (N - m - 2)), 1, N - m - 2) > o.p_enter);
            }
        }
    }
    CHECK(exact_terms == 20);
    /* at alpha 0.05 and 9 null terms, about 0.45 false entries per fit */
    CHECK(spurious <= 25);
    /* rank deficiency and bad sizes */
    for (i = 0; i < N; i++) X[i * P + 4] = 2 * X[i * P + 1];
    cols[0] = 1;
    cols[1] = 4;
    CHECK_RC(sw_lsq(X, N, P, cols, 2, y, coef, &sse), -1);
    CHECK_RC(sw_lsq(X, 3, P, cols, 2, y, coef, &sse), -1);
}

/* TOST on differences built to sit at the published t quantile: k = 10
 * alternating mean +- c have se = c / 3; with (margin - mean) / se =
 * t(0.95, 9) = 1.833113 the upper one-sided p is 0.05, the lower far smaller. */
static void test_tost(void)
{
    double a[10], b[10], mean, lo, hi, c = 3.0 * 0.4 / 1.833113, p;
    int i;
    for (i = 0; i < 10; i++) {
        b[i] = 1.0 + 0.1 * i;
        a[i] = b[i] + 0.1 + (i % 2 ? c : -c);
    }
    p = rg_paired_tost(a, b, 10, 0.5, &mean, &lo, &hi);
    CHECK_NEAR(p, 0.05, 2e-4);
    CHECK_NEAR(mean, 0.1, 1e-12);
    CHECK_NEAR(hi, 0.5, 1e-3); /* the 90 % interval touches the margin at p = 0.05 */
    CHECK_NEAR(lo, 0.1 - 0.4, 1e-3);
    CHECK(rg_paired_tost(a, b, 10, 0.45, NULL, NULL, NULL) > 0.05); /* a tighter margin fails */
    CHECK(rg_paired_tost(a, b, 10, 0.8, NULL, NULL, NULL) < 0.01);
    for (i = 0; i < 10; i++) a[i] = b[i] + 0.6 + (i % 2 ? c : -c); /* mean past the margin */
    CHECK(rg_paired_tost(a, b, 10, 0.5, NULL, NULL, NULL) > 0.5);
    CHECK(isnan(rg_paired_tost(a, b, 2, 0.5, NULL, NULL, NULL)));
    CHECK(isnan(rg_paired_tost(a, b, 10, 0.0, NULL, NULL, NULL)));
}

int main(void)
{
    test_f_distribution();
    test_tost();
    test_lsq_and_stepwise();
    return check_report("test_stepwise");
}
