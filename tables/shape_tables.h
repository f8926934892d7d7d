/* shape_tables.h - the generated shape-model tables compiled into the library
 * (private; the public view is pst_shape.h). Used by src/hip/shape.c. */
#ifndef PST_SHAPE_TABLES_H
#define PST_SHAPE_TABLES_H

#include "pst_shape.h"

/* Not exported from the shared library (as src/core/core.h's helpers). */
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

#endif /* PST_SHAPE_TABLES_H */
