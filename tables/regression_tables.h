/* SPDX-License-Identifier: BSD-3-Clause */
/* regression_tables.h - the generated regression tables compiled into the
 * library (private; the public view is pst_predict.h). Used by
 * src/infer/predict.c. */
#ifndef PST_REGRESSION_TABLES_H
#define PST_REGRESSION_TABLES_H

#include "core/core.h" /* PST_INTERNAL: not exported from the shared library */
#include "pst_predict.h"

/* tables/regression.c (tools/gen_regression.c): see pst_predict.h. */
PST_INTERNAL extern const pst_regression_set pst_regression_table[PST_TRAINING_SETS];
PST_INTERNAL extern const char pst_regression_source[];

#endif /* PST_REGRESSION_TABLES_H */
