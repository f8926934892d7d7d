/* SPDX-License-Identifier: BSD-3-Clause */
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

/* The daily-activity key points (tables/knee_adl/, one CSV per activity) by pst_knee_activity. */
PST_INTERNAL extern const pst_knee_frame pst_knee_adl_keys[PST_KNEE_ADLS][PST_KNEE_ADL_KEYS];
PST_INTERNAL extern const int pst_knee_adl_nkeys[PST_KNEE_ADLS];

#endif /* PST_KNEE_TABLES_H */
