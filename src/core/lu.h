/* SPDX-License-Identifier: BSD-3-Clause */
/* lu.h - a small dense LU solve with partial pivoting (core, joint-agnostic;
 * for non-symmetric systems such as a finite-difference Jacobian). */
#ifndef PST_CORE_LU_H
#define PST_CORE_LU_H

#include "core/core.h"

#define PST_LU_MAX 16    /* largest n */
#define PST_LU_RHS_MAX 4 /* most right-hand sides at once */

/* Solve m x = b for the n x n row-major block m (row stride ld; destroyed)
 * and nrhs <= PST_LU_RHS_MAX right-hand sides at once, in place: bx holds
 * them one after another (bx[k * n + i]) and gets the solutions (one
 * factorisation for all). n <= PST_LU_MAX. Returns 0, or -1 when a pivot is
 * zero or not finite (singular to working precision); bx is left
 * part-eliminated then. */
PST_INTERNAL int pst_lu_solve(pst_real *m, int n, int ld, pst_real *bx, int nrhs);

#endif /* PST_CORE_LU_H */
