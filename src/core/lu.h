/* SPDX-License-Identifier: BSD-3-Clause */
/* lu.h - a small dense LU solve with partial pivoting (core, joint-agnostic;
 * for non-symmetric systems such as a finite-difference Jacobian). */
#ifndef PST_CORE_LU_H
#define PST_CORE_LU_H

#include "core/core.h"

#define PST_LU_MAX 16 /* largest n */

/* Solve m x = b for the n x n row-major block m (row stride ld; destroyed).
 * n <= PST_LU_MAX. Returns 0, or -1 when a pivot is zero or not finite
 * (singular to working precision); x untouched then. b and x may alias. */
PST_INTERNAL int pst_lu_solve(pst_real *m, int n, int ld, const pst_real *b, pst_real *x);

#endif /* PST_CORE_LU_H */
