/* pst_tables.h - every generated const table of the library (private): what
 * the generated tables/NAME.c include. Library modules include only the part
 * their layer may see: shape_tables.h (hip), regression_tables.h (infer). */
#ifndef PST_TABLES_H
#define PST_TABLES_H

#include "shape_tables.h"
#include "regression_tables.h"

#endif /* PST_TABLES_H */
