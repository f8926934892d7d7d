/* knee_tables.h - the generated anchor-knee tables compiled into the library
 * (private; the public view is pst_knee.h). Used by src/knee/knee.c. */
#ifndef PST_KNEE_TABLES_H
#define PST_KNEE_TABLES_H

#include "core/core.h" /* PST_INTERNAL: not exported from the shared library */
#include "pst_knee.h"

/* tables/knee_anchor.c (tools/gen_knee.c from the CSV files in tables/knee_anchor/):
 * mm, right-knee joint frames; stiffness N per unit strain. */
PST_INTERNAL extern const pst_knee_bundle pst_knee_anchor_table[PST_KNEE_ANCHOR_BUNDLES];
/* The implant designs by pst_knee_design_id: the anchor's sphere fit
 * (implant.csv) and the moderate- and low-conformity designs (designs.csv). */
PST_INTERNAL extern const pst_knee_implant pst_knee_design_table[PST_KNEE_DESIGNS];

#endif /* PST_KNEE_TABLES_H */
