/* SPDX-License-Identifier: BSD-3-Clause */
/* seed.h - the start of a fit from measured rows: the Chapter-4 regression
 * (pst_predict) with the first training set, in Table 4.3 order (set 1 =
 * IE + AdAb at 0/30/60/90, set 2 = IE only, ...), whose metrics the rows all
 * contain (a dof at a metric flexion and 1 or 5 N*m; repeats averaged), when
 * the prediction lies inside the calibration box; else the nominal params. */
#ifndef PST_CLI_SEED_H
#define PST_CLI_SEED_H

#include "pst.h"

/* *set_used: the training set (1..9), or 0 for the nominal params. Always succeeds. */
void cli_regression_seed(const pst_observation *obs, unsigned n, const pst_real pcs[PST_SHAPE_MODES],
                         pst_capsule_params *start, int *set_used);

#endif /* PST_CLI_SEED_H */
