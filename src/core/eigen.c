/* SPDX-License-Identifier: BSD-3-Clause */
/* eigen.c - cyclic Jacobi eigen-decomposition of a small symmetric block (row
 * stride `ld`): the shape model's plane fit and linalg.c's floored covariance.
 * Its own module so that the hip console set, which fits planes but solves no
 * least-squares problem, links it without linalg.c. Every loop is bounded by
 * n or the sweep count. */
#include "core/core.h"

void pst_jacobi_eigen(pst_real *a, int n, int ld, int sweeps, pst_real tol, pst_real *eig,
                      pst_real *v)
{
    int sweep, p, q, k;
    for (p = 0; p < n; p++)
        for (q = 0; q < n; q++) v[p * ld + q] = p == q ? PST_R(1.0) : PST_R(0.0);
    for (sweep = 0; sweep < sweeps; sweep++) {
        pst_real off = PST_R(0.0), diag = PST_R(0.0);
        for (p = 0; p < n; p++) {
            diag += a[p * ld + p] * a[p * ld + p];
            for (q = p + 1; q < n; q++) off += a[p * ld + q] * a[p * ld + q];
        }
        if (!(off > tol * diag)) break;
        for (p = 0; p < n; p++) {
            for (q = p + 1; q < n; q++) {
                pst_real apq = a[p * ld + q], theta, t, c, s;
                if (apq == PST_R(0.0)) continue;
                theta = (a[q * ld + q] - a[p * ld + p]) / (PST_R(2.0) * apq);
                t = (theta >= PST_R(0.0) ? PST_R(1.0) : PST_R(-1.0)) /
                    (PST_M(fabs)(theta) + PST_M(sqrt)(theta * theta + PST_R(1.0)));
                c = PST_R(1.0) / PST_M(sqrt)(t * t + PST_R(1.0));
                s = t * c;
                for (k = 0; k < n; k++) { /* columns p, q */
                    pst_real akp = a[k * ld + p], akq = a[k * ld + q];
                    a[k * ld + p] = c * akp - s * akq;
                    a[k * ld + q] = s * akp + c * akq;
                }
                for (k = 0; k < n; k++) { /* rows p, q */
                    pst_real apk = a[p * ld + k], aqk = a[q * ld + k];
                    a[p * ld + k] = c * apk - s * aqk;
                    a[q * ld + k] = s * apk + c * aqk;
                }
                for (k = 0; k < n; k++) {
                    pst_real vkp = v[k * ld + p], vkq = v[k * ld + q];
                    v[k * ld + p] = c * vkp - s * vkq;
                    v[k * ld + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    for (p = 0; p < n; p++) eig[p] = a[p * ld + p];
}
