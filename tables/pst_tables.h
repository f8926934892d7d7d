/* SPDX-License-Identifier: BSD-3-Clause */
/* pst_tables.h - every generated const table of the library (private): what
 * the generated tables/NAME.c include. Library modules include only the part
 * their layer may see: shape_tables.h (hip), regression_tables.h and
 * knee_regression_tables.h (infer), knee_tables.h (knee). */
#ifndef PST_TABLES_H
#define PST_TABLES_H

#include "shape_tables.h"
#include "regression_tables.h"
#include "knee_tables.h"
#include "knee_regression_tables.h"

#endif /* PST_TABLES_H */
