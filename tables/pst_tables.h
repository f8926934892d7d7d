/* pst_tables.h - the generated const tables compiled into the library
 * (private; the public view is pst_shape.h and pst_predict.h). */
#ifndef PST_TABLES_H
#define PST_TABLES_H

#include "pst_predict.h"
#include "pst_shape.h"

/* Not exported from the shared library (as src/pst_internal.h's helpers). */
#ifndef PST_INTERNAL
#if defined(__GNUC__) || defined(__clang__)
#define PST_INTERNAL __attribute__((visibility("hidden")))
#else
#define PST_INTERNAL
#endif
#endif

/* tables/shape_modes.c (tools/gen_shape.c): mm, right-hip coordinates. */
PST_INTERNAL extern const pst_real pst_shape_mean[PST_SHAPE_SITES][PST_SHAPE_NODES][3];
/* Mode j scaled by its standard deviation: the displacement per unit score. */
PST_INTERNAL extern const pst_real pst_shape_mode[PST_SHAPE_MODES][PST_SHAPE_SITES][PST_SHAPE_NODES][3];
PST_INTERNAL extern const pst_shape_info pst_shape_table;

/* tables/regression.c (tools/gen_regression.c): see pst_predict.h. */
PST_INTERNAL extern const pst_regression_set pst_regression_table[PST_TRAINING_SETS];
PST_INTERNAL extern const char pst_regression_source[];

#endif /* PST_TABLES_H */
