/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * stepwise.h - least squares by Householder QR, the F distribution, and
 * stepwise linear regression equivalent to MATLAB's stepwiselm with a linear
 * upper model ('constant' start, 'linear' upper, Criterion 'sse').
 * Offline code (the table generator, pst validate): double precision, heap.
 */
#ifndef PST_STUDY_STEPWISE_H
#define PST_STUDY_STEPWISE_H

#include "pst.h" /* pst_real: the regression tables the fits fill */

/* Regularised incomplete beta I_x(a, b), a, b > 0, x in [0, 1]: continued
 * fraction (modified Lentz, at most 300 terms, relative step 1e-15) on the
 * side where it converges, lgamma from libm. NaN for bad arguments. */
double sw_incomplete_beta(double x, double a, double b);
/* Upper tail P(F > f) of the F(d1, d2) distribution; 1 for f <= 0. */
double sw_f_pvalue(double f, double d1, double d2);

/*
 * Least squares y ~ [1, X(:, cols)] by Householder QR. X is n x ld row-major
 * (column c of row i at X[i * ld + c]); cols: m column indices (m may be 0).
 * coef: 1 + m (intercept first). *sse: residual sum of squares.
 * Returns 0, or -1 when n <= m + 1 or the columns are rank deficient
 * (|R_kk| < 1e-10 * |column|).
 */
int sw_lsq(const double *X, int n, int ld, const int *cols, int m, const double *y, double *coef,
           double *sse);

typedef struct sw_options {
    double p_enter;   /* add the best term while its p <= p_enter (0.05) */
    double p_remove;  /* remove the worst term while its p >= p_remove (0.10) */
    int max_steps;    /* bound on add + remove steps (guards against cycling) */
} sw_options;
void sw_options_default(sw_options *o);

typedef struct sw_result {
    int *in_model;    /* p flags, 1 = selected (caller-allocated, p entries) */
    double *coef;     /* p coefficients, 0 for terms not selected */
    double intercept;
    double sse;
    int n_selected;
    int steps;        /* adds + removes performed */
} sw_result;

/*
 * Stepwise fit of y (n) on the p columns of X (n x p, row-major):
 *   start from the constant model; (1) among the terms not in the model take
 *   the one with the smallest F-test p-value for adding it (F = the SSE drop
 *   over the larger model's MSE, 1 and n - k - 1 degrees of freedom); add it
 *   if p <= p_enter and repeat (1); (2) otherwise, among the terms in the model
 *   take the one with the largest p-value for removing it; remove it if
 *   p >= p_remove and go to (1); else stop. The final coefficients are the
 *   QR least-squares fit on the selected terms.
 * Returns 0, or -1 on bad arguments / rank failure / max_steps reached.
 */
int sw_stepwise(const double *X, int n, int p, const double *y, const sw_options *o, sw_result *r);

/*
 * The training the hip's and the knee's regressions share (study/regress.c,
 * study/knee_regress.c). sw_input_range: lo[j], hi[j] = the least and the
 * greatest (pst_real)X[i * p + j] over the n rows (+HUGE_VAL, -HUGE_VAL when
 * n = 0), the box the prediction checks its inputs against. sw_fit_real:
 * sw_stepwise with sw_options_default of y on X (n x p), the intercept into
 * *intercept and the p coefficients (0 for terms not selected) into coef;
 * 0, or -1 (sw_stepwise's failure or out of memory; outputs then unspecified).
 */
void sw_input_range(const double *X, int n, int p, pst_real *lo, pst_real *hi);
int sw_fit_real(const double *X, int n, int p, const double *y, pst_real *intercept, pst_real *coef);

#endif /* PST_STUDY_STEPWISE_H */
