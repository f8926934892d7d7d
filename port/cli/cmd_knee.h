/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_knee.h - `pst knee` (the reduced total knee, pst_knee.h). */
#ifndef PST_CLI_CMD_KNEE_H
#define PST_CLI_CMD_KNEE_H

#include <stdio.h>

#include "pst.h"

int cmd_knee(int argc, char **argv);
void knee_usage(FILE *out);

/* `pst knee calibrate` (cmd_knee_calibrate.c). */
int knee_calibrate(int argc, char **argv);
void knee_calibrate_usage(FILE *out);

/* `pst knee predict` (cmd_knee_predict.c). */
int knee_predict(int argc, char **argv);
void knee_predict_usage(FILE *out);
/* `pst knee plan` (cmd_knee_plan.c). */
int knee_plan(int argc, char **argv);
void knee_plan_usage(FILE *out);
/* The anchor knee and its PST_KNEE_ANCHOR_BUNDLES bundles for a side (a
 * pst_side: left is the mirror image). PST_OK or the library's error. */
int knee_anchor_side(int side, pst_knee *knee, pst_knee_bundle *bundles);

/* `pst knee simulate` and `pst knee diagnose` (cmd_knee_diagnose.c). */
int knee_simulate(int argc, char **argv);
int knee_diagnose(int argc, char **argv);
void knee_diagnose_usage(FILE *out);

#endif /* PST_CLI_CMD_KNEE_H */
