/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * study.h - the Chapter-4 commands of the pst tool: predict (capsule
 * parameters from a laxity file), shape (Table 4.1 from the shape table) and
 * validate (the convergence and training-set study with pst's own model).
 * Each returns a CLI exit status and prints nothing to stdout on error.
 */
#ifndef PST_CLI_STUDY_H
#define PST_CLI_STUDY_H

#include <stdio.h>

#include "cli.h"
#include "pst.h"

/* Read a `pst laxity` CSV (dof,flexion_deg,torque_Nm,angle_deg,status) into
 * the 40 metrics; present[i] = 1 for rows given with status ok, 2 for rows
 * given unreached/preloaded. Errors name the file, line and field. 0 / -1. */
int study_read_laxity(const char *path, pst_real angle[PST_METRIC_COUNT],
                      int present[PST_METRIC_COUNT]);

/* The same from an open stream; `name` is used in the messages. */
int study_read_laxity_stream(FILE *in, const char *name, pst_real angle[PST_METRIC_COUNT],
                             int present[PST_METRIC_COUNT]);

/* "ir_30_5" style name of metric i (dof, flexion, torque). */
void study_metric_name(int metric, char buf[24]);

/* The Chapter-4 prediction with its self-check (pst_predict_check): a params
 * file (CSV, the check as comment lines) or JSON ("self_check"). pcs NULL: the
 * laxity file's "# pcs=" scores, else 0. */
int study_predict(int set, const char *laxity_path, const pst_real *pcs,
                  cli_format format);
/* pcs NULL: the Table 4.1 rows (mean, +-2 SD of each PC) beside the text's. */
int study_shape(const pst_real *pcs, cli_format format);
/* json: 0 text, 1 json */
int study_validate(int json);

#endif /* PST_CLI_STUDY_H */
