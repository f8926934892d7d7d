/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * params.h - the params file of the pst CLI: one specimen's capsule parameters
 * and wrap diameter as CSV "name,value" lines.
 *
 * Format (also what `pst params` and, later, `pst predict` print):
 *   - one "name,value" pair per line; an optional first line "name,value" is a
 *     header and skipped; blank lines and lines whose first non-blank character
 *     is '#' are ignored; blanks (space, tab) around fields are trimmed; LF or
 *     CRLF line ends; a UTF-8 byte-order mark at the start is skipped.
 *   - keys (any order, each at most once; missing keys keep their defaults):
 *       k1..k6            sector stiffness, N/mm, (0, 400]
 *       p1..p6            sector pre-strain, [0.2, 1.6]
 *       twist_deg         [-90, 90]
 *       pc1..pc4          shape-model scores (SDs), [-3, 3]: the attachment
 *                         geometry of pst_shape_geometry (all 0: nominal)
 *       head_diameter_mm  diameter of the sphere the capsule wraps, [20, 70]
 *     Defaults: pst_capsule_params_nominal(), pst_geometry_nominal(), pc = 0.
 *   - values: decimal numbers, the whole field read by strtod; nan, inf and
 *     hexadecimal are rejected. Ranges are checked on the value converted to
 *     pst_real, i.e. exactly as pst_capsule_init checks them.
 * Every error names the file, the line number and the key.
 */
#ifndef PST_CLI_PARAMS_H
#define PST_CLI_PARAMS_H

#include <stdio.h>

#include "pst.h"

#define PRM_PCS 4

/* One specimen: what a params file describes. */
typedef struct prm_set {
    pst_capsule_params params;
    pst_geometry geometry;   /* nominal, wrap_diameter from head_diameter_mm */
    double pc[PRM_PCS];      /* shape-model scores, SDs */
} prm_set;

/* Geometry from the pc scores (pst_shape_geometry with the set's wrap
 * diameter); all scores 0 keeps the nominal geometry exactly. 0, or -1 with
 * a message. */
int prm_apply_shape(prm_set *set);

/* The defaults: nominal params and geometry, pc scores 0. */
void prm_defaults(prm_set *set);

/* Read a params file over the defaults. On error prints
 * "pst: FILE:LINE: KEY ..." (or "pst: FILE: ...") to stderr and returns -1;
 * *set is then unspecified. Returns 0 on success. */
int prm_read_file(const char *path, prm_set *set);

/* The same for an open stream; `name` is used in the messages. */
int prm_read_stream(FILE *in, const char *name, prm_set *set);

/* Print a params set in the same format: "name,value" header, then every key
 * with the shortest decimal that reads back to the identical pst_real. */
void prm_write(FILE *out, const prm_set *set);

#endif /* PST_CLI_PARAMS_H */
