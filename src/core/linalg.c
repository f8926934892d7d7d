/* SPDX-License-Identifier: BSD-3-Clause */
/* linalg.c - dense linear algebra for small least-squares problems: Cholesky,
 * normal equations, the eigenvalue-floored covariance (on eigen.c's Jacobi)
 * and the Student-t quantile: the calibrations' and the advice's, which the
 * hip console set does not call (make size checks it). Matrices are row-major
 * n x n blocks of a matrix with row stride `ld` (n <= ld); every loop is
 * bounded by n. */
#include "core/core.h"

int pst_cholesky_factor(pst_real *m, int n, int ld)
{
    int i, j, k;
    PST_ASSERT(m != NULL && n >= 1 && n <= ld);
    for (j = 0; j < n; j++) {
        pst_real d = m[j * ld + j];
        for (k = 0; k < j; k++) d -= m[j * ld + k] * m[j * ld + k];
        if (!(d > PST_R(0.0))) return -1;
        d = PST_M(sqrt)(d);
        m[j * ld + j] = d;
        for (i = j + 1; i < n; i++) {
            pst_real s = m[i * ld + j];
            for (k = 0; k < j; k++) s -= m[i * ld + k] * m[j * ld + k];
            m[i * ld + j] = s / d;
        }
    }
    return 0;
}

int pst_cholesky_solve(pst_real *m, int n, int ld, const pst_real *b, pst_real *x)
{
    int i, k;
    if (pst_cholesky_factor(m, n, ld) != 0) return -1;
    for (i = 0; i < n; i++) {
        pst_real s = b[i];
        for (k = 0; k < i; k++) s -= m[i * ld + k] * x[k];
        x[i] = s / m[i * ld + i];
    }
    for (i = n - 1; i >= 0; i--) {
        pst_real s = x[i];
        for (k = i + 1; k < n; k++) s -= m[k * ld + i] * x[k];
        x[i] = s / m[i * ld + i];
    }
    return 0;
}

void pst_normal_equations(const pst_real *jac, const pst_real *r, unsigned rows, int n, int ld,
                          pst_real *a, pst_real *g)
{
    unsigned i;
    int j, k;
    for (j = 0; j < n; j++) {
        g[j] = PST_R(0.0);
        for (k = 0; k < n; k++) a[j * ld + k] = PST_R(0.0);
    }
    for (i = 0; i < rows; i++) {
        const pst_real *row = &jac[i * (unsigned)ld];
        for (j = 0; j < n; j++) {
            g[j] += row[j] * r[i];
            for (k = j; k < n; k++) a[j * ld + k] += row[j] * row[k];
        }
    }
    for (j = 0; j < n; j++)
        for (k = 0; k < j; k++) a[j * ld + k] = a[k * ld + j];
}

void pst_floored_covariance(const pst_real *a, int n, int ld, pst_real sigma, pst_real null_sd,
                            pst_real *work, pst_real *v, pst_real *eig, pst_real *cov, int *rank,
                            pst_real *cond)
{
    pst_real floor_eig = sigma * sigma / (null_sd * null_sd);
    pst_real emax = PST_R(0.0), emin;
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) work[i * ld + j] = a[i * ld + j];
    pst_jacobi_eigen(work, n, ld, PST_JACOBI_SWEEPS, PST_REAL_EPS * PST_REAL_EPS, eig, v);
    for (k = 0; k < n; k++)
        if (eig[k] > emax) emax = eig[k];
    emin = emax;
    *rank = 0;
    for (k = 0; k < n; k++) {
        if (eig[k] < emin) emin = eig[k];
        if (eig[k] > sigma * sigma) (*rank)++; /* SD along it below one scale unit */
    }
    if (!(emin > emax * PST_REAL_EPS)) emin = emax * PST_REAL_EPS;
    *cond = emax > PST_R(0.0) ? emax / emin : PST_R(1.0) / PST_REAL_EPS;
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) {
            pst_real s = PST_R(0.0);
            for (k = 0; k < n; k++) {
                pst_real e = eig[k] > floor_eig ? eig[k] : floor_eig;
                s += v[i * ld + k] * v[j * ld + k] / e;
            }
            cov[i * ld + j] = sigma * sigma * s;
        }
    }
}

pst_real pst_quad_form(const pst_real *c, int n, int ld, const pst_real *x)
{
    pst_real s = PST_R(0.0);
    int i, j;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) s += x[i] * c[i * ld + j] * x[j];
    return s > PST_R(0.0) ? s : PST_R(0.0);
}

/* Cornish-Fisher expansion about the normal quantile; exact table values for
 * nu = 1, 2 where the expansion is poor. */
pst_real pst_t975(int nu)
{
    pst_real z = PST_Z975, z2 = z * z, v = (pst_real)nu;
    pst_real g1 = (z2 + PST_R(1.0)) * z / PST_R(4.0);
    pst_real g2 = ((PST_R(5.0) * z2 + PST_R(16.0)) * z2 + PST_R(3.0)) * z / PST_R(96.0);
    pst_real g3 = (((PST_R(3.0) * z2 + PST_R(19.0)) * z2 + PST_R(17.0)) * z2 - PST_R(15.0)) * z /
                  PST_R(384.0);
    pst_real g4 = ((((PST_R(79.0) * z2 + PST_R(776.0)) * z2 + PST_R(1482.0)) * z2 -
                    PST_R(1920.0)) * z2 - PST_R(945.0)) * z / PST_R(92160.0);
    if (nu < 1) return z;
    if (nu == 1) return PST_R(12.7062);
    if (nu == 2) return PST_R(4.3027);
    return z + g1 / v + g2 / (v * v) + g3 / (v * v * v) + g4 / (v * v * v * v);
}
