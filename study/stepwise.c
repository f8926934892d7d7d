/* SPDX-License-Identifier: BSD-3-Clause */
/* stepwise.c - QR least squares, F distribution and stepwise regression (offline). */
#include "stepwise.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Continued fraction for I_x(a, b) (the classical expansion; converges fast
 * for x < (a + 1) / (a + b + 2)). */
static double beta_cf(double x, double a, double b)
{
    const double tiny = 1e-300;
    double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0), h;
    int m;
    if (fabs(d) < tiny) d = tiny;
    d = 1.0 / d;
    h = d;
    for (m = 1; m <= 300; m++) {
        double m2 = 2.0 * m, num, delta;
        num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
        d = 1.0 + num * d;
        if (fabs(d) < tiny) d = tiny;
        c = 1.0 + num / c;
        if (fabs(c) < tiny) c = tiny;
        d = 1.0 / d;
        h *= d * c;
        num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
        d = 1.0 + num * d;
        if (fabs(d) < tiny) d = tiny;
        c = 1.0 + num / c;
        if (fabs(c) < tiny) c = tiny;
        d = 1.0 / d;
        delta = d * c;
        h *= delta;
        if (fabs(delta - 1.0) < 1e-15) break;
    }
    return h;
}

double sw_incomplete_beta(double x, double a, double b)
{
    double front;
    if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0)) return NAN;
    if (x == 0.0 || x == 1.0) return x;
    front = exp(lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) + b * log1p(-x));
    if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_cf(x, a, b) / a;
    return 1.0 - front * beta_cf(1.0 - x, b, a) / b;
}

double sw_f_pvalue(double f, double d1, double d2)
{
    if (!(f > 0.0)) return 1.0;
    if (isinf(f)) return 0.0;
    return sw_incomplete_beta(d2 / (d2 + d1 * f), 0.5 * d2, 0.5 * d1);
}

/* Householder QR of A (n x m, column-major in a), in place: R in the upper
 * triangle, reflector k in a[k..n-1, k] with scale beta[k]. Returns -1 when a
 * column is (numerically) in the span of the previous ones. */
static int householder(double *a, int n, int m, double *beta)
{
    int k, i, j;
    for (k = 0; k < m; k++) {
        double *col = a + (size_t)k * n, norm = 0, full = 0, alpha, vtv;
        for (i = 0; i < n; i++) full += col[i] * col[i];
        for (i = k; i < n; i++) norm += col[i] * col[i];
        norm = sqrt(norm);
        if (norm <= 1e-10 * sqrt(full) || norm == 0.0) return -1;
        alpha = col[k] > 0 ? -norm : norm;
        col[k] -= alpha;
        vtv = 0;
        for (i = k; i < n; i++) vtv += col[i] * col[i];
        beta[k] = 2.0 / vtv;
        for (j = k + 1; j < m; j++) {
            double *cj = a + (size_t)j * n, s = 0;
            for (i = k; i < n; i++) s += col[i] * cj[i];
            s *= beta[k];
            for (i = k; i < n; i++) cj[i] -= s * col[i];
        }
        beta[m + k] = alpha;
    }
    return 0;
}

/* x <- Q^T x for the reflectors of householder() */
static void apply_qt(const double *a, int n, int m, const double *beta, double *x)
{
    int k, i;
    for (k = 0; k < m; k++) {
        const double *v = a + (size_t)k * n;
        double s = 0;
        for (i = k; i < n; i++) s += v[i] * x[i];
        s *= beta[k];
        for (i = k; i < n; i++) x[i] -= s * v[i];
    }
}

/* Design [1, X(:, cols)] column-major into a (n x (m + 1)). */
static void design(const double *X, int n, int ld, const int *cols, int m, double *a)
{
    int i, j;
    for (i = 0; i < n; i++) a[i] = 1.0;
    for (j = 0; j < m; j++)
        for (i = 0; i < n; i++) a[(size_t)(j + 1) * n + i] = X[(size_t)i * ld + cols[j]];
}

/* R (upper triangle of a, diagonal in beta[m + k]) times coef = (Q^T y)[0..m-1] */
static void back_substitute(const double *a, int n, int m, const double *beta, const double *qty,
                            double *coef)
{
    int k, j;
    for (k = m - 1; k >= 0; k--) {
        double s = qty[k];
        for (j = k + 1; j < m; j++) s -= a[(size_t)j * n + k] * coef[j];
        coef[k] = s / beta[m + k];
    }
}

int sw_lsq(const double *X, int n, int ld, const int *cols, int m, const double *y, double *coef,
           double *sse)
{
    int q = m + 1, i, rc = -1;
    double *a, *beta, *qty;
    if (n <= q) return -1;
    a = malloc(sizeof *a * (size_t)n * (size_t)q);
    beta = malloc(sizeof *beta * 2 * (size_t)q);
    qty = malloc(sizeof *qty * (size_t)n);
    if (a && beta && qty) {
        design(X, n, ld, cols, m, a);
        if (householder(a, n, q, beta) == 0) {
            double s = 0;
            memcpy(qty, y, sizeof *qty * (size_t)n);
            apply_qt(a, n, q, beta, qty);
            back_substitute(a, n, q, beta, qty, coef);
            for (i = q; i < n; i++) s += qty[i] * qty[i];
            *sse = s;
            rc = 0;
        }
    }
    free(a);
    free(beta);
    free(qty);
    return rc;
}

void sw_options_default(sw_options *o)
{
    o->p_enter = 0.05;
    o->p_remove = 0.10;
    o->max_steps = 400;
}

/* p-values of removing each selected term: SSE increase = b_j^2 / (R^-1 R^-T)_jj */
static void removal_pvalues(const double *a, int n, int q, const double *beta, const double *coef,
                            double sse, double *pval, double *rinv)
{
    int i, j, k;
    double df = (double)(n - q);
    /* R^-1 (upper triangular), column by column */
    for (j = 0; j < q; j++) {
        for (i = q - 1; i >= 0; i--) {
            double s = (i == j) ? 1.0 : 0.0;
            for (k = i + 1; k < q; k++) s -= a[(size_t)k * n + i] * rinv[(size_t)j * q + k];
            rinv[(size_t)j * q + i] = s / beta[q + i];
        }
    }
    for (i = 1; i < q; i++) {
        double d = 0, f;
        for (j = 0; j < q; j++) d += rinv[(size_t)j * q + i] * rinv[(size_t)j * q + i];
        f = coef[i] * coef[i] / d / (sse / df);
        pval[i] = sw_f_pvalue(f, 1.0, df);
    }
}

int sw_stepwise(const double *X, int n, int p, const double *y, const sw_options *o, sw_result *r)
{
    int *cols = malloc(sizeof *cols * (size_t)(p > 0 ? p : 1));
    double *a = malloc(sizeof *a * (size_t)n * (size_t)(p + 1));
    double *beta = malloc(sizeof *beta * 2 * (size_t)(p + 1));
    double *qty = malloc(sizeof *qty * (size_t)n), *qtx = malloc(sizeof *qtx * (size_t)n);
    double *coef = malloc(sizeof *coef * (size_t)(p + 1)), *pval = malloc(sizeof *pval * (size_t)(p + 1));
    double *rinv = malloc(sizeof *rinv * (size_t)(p + 1) * (size_t)(p + 1));
    int m = 0, steps = 0, rc = -1, i, j;
    if (!cols || !a || !beta || !qty || !qtx || !coef || !pval || !rinv || n < 3 || p < 0) goto done;
    memset(r->in_model, 0, sizeof *r->in_model * (size_t)p);
    for (;;) {
        int q, best = -1;
        double sse = 0, best_p = 2.0;
        for (i = 0, m = 0; i < p; i++)
            if (r->in_model[i]) cols[m++] = i;
        q = m + 1;
        if (n <= q + 1) goto done;
        design(X, n, p, cols, m, a);
        if (householder(a, n, q, beta) != 0) goto done;
        memcpy(qty, y, sizeof *qty * (size_t)n);
        apply_qt(a, n, q, beta, qty);
        for (i = q; i < n; i++) sse += qty[i] * qty[i];
        if (steps >= o->max_steps) goto done;
        /* (1) the best term to add */
        for (j = 0; j < p; j++) {
            double xx = 0, xy = 0, full = 0, sse_new, f, pv;
            if (r->in_model[j]) continue;
            for (i = 0; i < n; i++) {
                qtx[i] = X[(size_t)i * p + j];
                full += qtx[i] * qtx[i];
            }
            apply_qt(a, n, q, beta, qtx);
            for (i = q; i < n; i++) {
                xx += qtx[i] * qtx[i];
                xy += qtx[i] * qty[i];
            }
            if (xx <= 1e-20 * full || xx == 0.0) continue; /* collinear with the model */
            sse_new = sse - xy * xy / xx;
            if (sse_new < 0) sse_new = 0;
            f = (sse - sse_new) / (sse_new / (double)(n - q - 1));
            pv = sse_new > 0 ? sw_f_pvalue(f, 1.0, (double)(n - q - 1)) : 0.0;
            if (pv < best_p) {
                best_p = pv;
                best = j;
            }
        }
        if (best >= 0 && best_p <= o->p_enter) {
            r->in_model[best] = 1;
            steps++;
            continue;
        }
        /* (2) the worst term to remove */
        if (m > 0) {
            double worst_p = -1;
            int worst = -1;
            back_substitute(a, n, q, beta, qty, coef);
            removal_pvalues(a, n, q, beta, coef, sse, pval, rinv);
            for (i = 1; i < q; i++)
                if (pval[i] > worst_p) {
                    worst_p = pval[i];
                    worst = cols[i - 1];
                }
            if (worst >= 0 && worst_p >= o->p_remove) {
                r->in_model[worst] = 0;
                steps++;
                continue;
            }
        }
        /* final coefficients */
        back_substitute(a, n, q, beta, qty, coef);
        for (j = 0; j < p; j++) r->coef[j] = 0.0;
        for (i = 0; i < m; i++) r->coef[cols[i]] = coef[i + 1];
        r->intercept = coef[0];
        r->sse = sse;
        r->n_selected = m;
        r->steps = steps;
        rc = 0;
        break;
    }
done:
    free(cols);
    free(a);
    free(beta);
    free(qty);
    free(qtx);
    free(coef);
    free(pval);
    free(rinv);
    return rc;
}

void sw_input_range(const double *X, int n, int p, pst_real *lo, pst_real *hi)
{
    int i, j;
    for (j = 0; j < p; j++) {
        lo[j] = (pst_real)HUGE_VAL;
        hi[j] = (pst_real)-HUGE_VAL;
    }
    for (i = 0; i < n; i++)
        for (j = 0; j < p; j++) {
            pst_real v = (pst_real)X[(size_t)i * (size_t)p + (size_t)j];
            if (v < lo[j]) lo[j] = v;
            if (v > hi[j]) hi[j] = v;
        }
}

int sw_fit_real(const double *X, int n, int p, const double *y, pst_real *intercept, pst_real *coef)
{
    int *in_model = malloc(sizeof *in_model * (size_t)(p > 0 ? p : 1)), j, rc = -1;
    double *c = malloc(sizeof *c * (size_t)(p > 0 ? p : 1));
    sw_options opt;
    sw_result r;
    sw_options_default(&opt);
    r.in_model = in_model;
    r.coef = c;
    if (in_model != NULL && c != NULL && sw_stepwise(X, n, p, y, &opt, &r) == 0) {
        *intercept = (pst_real)r.intercept;
        for (j = 0; j < p; j++) coef[j] = (pst_real)r.coef[j];
        rc = 0;
    }
    free(in_model);
    free(c);
    return rc;
}
