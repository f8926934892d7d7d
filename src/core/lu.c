/* SPDX-License-Identifier: BSD-3-Clause */
/* lu.c - dense LU with partial pivoting: Doolittle elimination, then back substitution. */
#include "core/lu.h"

int pst_lu_solve(pst_real *m, int n, int ld, const pst_real *b, pst_real *x)
{
    pst_real y[PST_LU_MAX];
    int i, j, k;
    if (n < 1 || n > PST_LU_MAX) return -1;
    for (i = 0; i < n; i++) y[i] = b[i];
    for (k = 0; k < n; k++) { /* bound: n <= PST_LU_MAX */
        int p = k;
        pst_real piv;
        for (i = k + 1; i < n; i++)
            if (PST_M(fabs)(m[i * ld + k]) > PST_M(fabs)(m[p * ld + k])) p = i;
        PST_ASSERT(p >= k && p < n); /* the pivot row is at or below the diagonal */
        piv = m[p * ld + k];
        if (!(PST_M(fabs)(piv) > PST_R(0.0)) || !pst_is_finite(piv)) return -1;
        if (p != k) {
            pst_real t;
            for (j = 0; j < n; j++) {
                t = m[k * ld + j]; m[k * ld + j] = m[p * ld + j]; m[p * ld + j] = t;
            }
            t = y[k]; y[k] = y[p]; y[p] = t;
        }
        for (i = k + 1; i < n; i++) {
            pst_real l = m[i * ld + k] / piv;
            for (j = k; j < n; j++) m[i * ld + j] -= l * m[k * ld + j];
            y[i] -= l * y[k];
        }
    }
    for (i = n - 1; i >= 0; i--) {
        pst_real s = y[i];
        for (j = i + 1; j < n; j++) s -= m[i * ld + j] * y[j];
        y[i] = s / m[i * ld + i];
    }
    for (i = 0; i < n; i++) x[i] = y[i];
    return 0;
}
