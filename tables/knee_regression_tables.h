/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_regression_tables.h - the generated knee regression tables compiled
 * into the library (private; the public view is pst_knee_predict.h). Used by
 * src/infer/knee_predict.c. */
#ifndef PST_KNEE_REGRESSION_TABLES_H
#define PST_KNEE_REGRESSION_TABLES_H

#include "core/core.h" /* PST_INTERNAL: not exported from the shared library */
#include "pst_knee_predict.h"

/* tables/knee_regression.c (tools/gen_knee_regression.c): see pst_knee_predict.h. */
PST_INTERNAL extern const pst_knee_regression_set pst_knee_regression_table[PST_KNEE_PREDICT_SETS];
PST_INTERNAL extern const char pst_knee_regression_source[];

#endif /* PST_KNEE_REGRESSION_TABLES_H */
