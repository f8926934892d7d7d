/* SPDX-License-Identifier: BSD-3-Clause */
/* shape_tables.h - the generated shape-model tables compiled into the library
 * (private; the public view is pst_shape.h). Used by src/hip/shape.c. */
#ifndef PST_SHAPE_TABLES_H
#define PST_SHAPE_TABLES_H

#include "core/core.h" /* PST_INTERNAL: not exported from the shared library */
#include "pst_shape.h"

/* tables/shape_modes.c (tools/gen_shape.c): mm, right-hip coordinates. */
PST_INTERNAL extern const pst_real pst_shape_mean[PST_SHAPE_SITES][PST_SHAPE_NODES][3];
/* Mode j scaled by its standard deviation: the displacement per unit score. */
PST_INTERNAL extern const pst_real pst_shape_mode[PST_SHAPE_MODES][PST_SHAPE_SITES][PST_SHAPE_NODES][3];
PST_INTERNAL extern const pst_shape_info pst_shape_table;

#endif /* PST_SHAPE_TABLES_H */
