/* SPDX-License-Identifier: BSD-3-Clause */
/* lu.c - dense LU with partial pivoting: Doolittle elimination, then back substitution. */
#include "core/lu.h"

int pst_lu_solve(pst_real *m, int n, int ld, pst_real *bx, int nrhs)
{
    int i, j, k, c;
    if (n < 1 || n > PST_LU_MAX) return -1;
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
            for (c = 0; c < nrhs * n; c += n) { /* bound: nrhs <= PST_LU_RHS_MAX (the callers' constants) */
                t = bx[c + k]; bx[c + k] = bx[c + p]; bx[c + p] = t;
            }
        }
        for (i = k + 1; i < n; i++) {
            pst_real l = m[i * ld + k] / piv;
            for (j = k; j < n; j++) m[i * ld + j] -= l * m[k * ld + j];
            for (c = 0; c < nrhs * n; c += n) bx[c + i] -= l * bx[c + k];
        }
    }
    for (c = 0; c < nrhs * n; c += n)
        for (i = n - 1; i >= 0; i--) {
            pst_real s = bx[c + i];
            for (j = i + 1; j < n; j++) s -= m[i * ld + j] * bx[c + j];
            bx[c + i] = s / m[i * ld + i];
        }
    return 0;
}
