/* SPDX-License-Identifier: BSD-3-Clause */
/* linear_model.c - the stepwise-regression table format evaluated in fixed
 * work: y_o = intercept_o + sum_j coef[o][j] x_j over the selected terms, and
 * which inputs lie outside their training range. Joint-agnostic: the hip's
 * tables (tables/regression.c) and any other joint's use it. */
#include "core/core.h"

int pst_linear_model_extrapolated(const pst_real *x, const pst_real *lo, const pst_real *hi,
                                  int n_terms, int max_terms, int *flags)
{
    int j, count = 0;
    for (j = 0; j < max_terms; j++) { /* bound: max_terms */
        flags[j] = (j < n_terms) && (x[j] < lo[j] || x[j] > hi[j]);
        count += flags[j];
    }
    return count;
}

void pst_linear_model_eval(const pst_real *intercept, const pst_real *coef, int ld, int n_outputs,
                           int n_terms, const pst_real *x, pst_real *y)
{
    int o, j;
    /* terms outer, outputs inner: the outputs' independent sums advance
     * together instead of one dependent chain per output (same order per
     * output, same result) */
    for (o = 0; o < n_outputs; o++) y[o] = intercept[o];
    for (j = 0; j < n_terms; j++)
        for (o = 0; o < n_outputs; o++) y[o] += coef[o * ld + j] * x[j];
}
