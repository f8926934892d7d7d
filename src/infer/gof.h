/* SPDX-License-Identifier: BSD-3-Clause */
/* gof.h - goodness of fit of a laxity model against the measurement noise
 * (not installed; used by diagnose.c): tail probabilities of the chi-square
 * and F distributions, the noise of laxity curves from the roughness of the
 * residuals along torque, outlier rows, and the residual structure by dof and
 * flexion. Fixed work, no heap. */
#ifndef PST_GOF_H
#define PST_GOF_H

#include "hip/hip.h"
#include "pst_calibrate.h"

/* P(X >= chi2) for X ~ chi-square(nu), nu > 0; 1 for chi2 <= 0. */
PST_INTERNAL pst_real pst_gof_chi2_p(pst_real chi2, pst_real nu);

/* P(X >= f) for X ~ F(nu1, nu2), nu1, nu2 > 0; 1 for f <= 0. */
PST_INTERNAL pst_real pst_gof_f_p(pst_real f, pst_real nu1, pst_real nu2);

/* The local roughness of residuals r[i] (measured - model) along torque on the
 * laxity curve of row i (same dof and flexion; rows with skip[i] != 0 left
 * out): e = r_i - the line through the two nearest other points of the curve
 * (the neighbours below and above when both exist), divided by
 * sqrt(1 + wa^2 + wb^2), so that e has the noise SD when the model misfit is
 * linear in torque over the three points. *interior = 1 when the neighbours
 * bracket the point. Returns 0 when the curve has fewer than 3 such points
 * (e then 0). Work O(n). */
PST_INTERNAL int pst_gof_roughness(const pst_observation *obs, unsigned n, const pst_real *r,
                                   const int *skip, unsigned i, pst_real *e, int *interior);

/* Noise SD from the interior roughness of every curve (mean square), with
 * its effective degrees of freedom (m interior points overlap: m / 1.944, the
 * second-difference efficiency at equal spacing). Returns the number m of
 * interior points used (the estimate is 0 when m is 0). Work O(n^2). */
PST_INTERNAL unsigned pst_gof_noise(const pst_observation *obs, unsigned n, const pst_real *r,
                                    const int *skip, pst_real *sd, pst_real *dof);

/* Outlier rows: on each curve (same dof and flexion, at least 5 rows) the
 * residuals r[] are fitted by a polynomial in torque (cubic from 9 rows,
 * quadratic from 7, else a line); the set of at most two rows (one below 7
 * rows; three from 9) whose removal lowers its residual sum of squares by more than
 * (z_limit s)^2 per row is flagged, s = 1.4826 x the median |roughness| over
 * all rows (a robust noise scale). More than max_flags in all: none flagged
 * (not gross errors). flag[i] = 1 for a flagged row, else 0. scratch: n
 * reals, idx and out: n entries. Returns the count. Work O(n^2) per curve's pairs. */
PST_INTERNAL unsigned pst_gof_outliers(const pst_observation *obs, unsigned n, const pst_real *r,
                                       pst_real z_limit, unsigned max_flags, pst_real *scratch,
                                       unsigned *idx, int *out, int *flag);

#endif /* PST_GOF_H */
