/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * output.h - the machine-readable outputs of the pst CLI (a contract other
 * tools parse). CSV lines end with "\n"; angles "%.4f", forces "%.3f",
 * flexion / torque inputs "%g". A metric that is not ok has an empty CSV field
 * and a JSON null, never "nan".
 */
#ifndef PST_CLI_OUTPUT_H
#define PST_CLI_OUTPUT_H

#include <stdint.h>
#include <stdio.h>

#include "cli.h"
#include "population.h"
#include "pst.h"

/* Shortest "%.*g" text that strtod reads back to the identical pst_real. */
#define OUT_REAL_CHARS 40
void out_shortest(char buf[OUT_REAL_CHARS], pst_real v);

/* "ok", "unreached", "preloaded" (any other status: "error"). */
const char *out_status_name(int status);

/* laxity: dof,flexion_deg,torque_Nm,angle_deg,status - 40 rows in metric order. */
void out_laxity(FILE *out, cli_format format, pst_side side, const pst_laxity_metrics *m);

/* curve: torque_Nm,angle_deg - one row per torque. */
void out_curve(FILE *out, cli_format format, pst_side side, pst_dof dof, double flexion_deg,
               unsigned n, const pst_real *torques, const pst_real *angles, const int *status);

/* recruit: sector,force_N - 6 rows. */
void out_recruit(FILE *out, cli_format format, pst_side side, pst_dof dof, double flexion_deg,
                 double torque_Nm, double angle_deg, const pst_real forces[PST_SECTORS]);

/* population: dof,flexion_deg,torque_Nm,mean_deg,sd_deg,n - 40 rows. */
void out_population(FILE *out, cli_format format, pst_side side, unsigned trials, uint64_t seed,
                    const pst_capsule_params *nominal,
                    const pop_metric_summary summary[PST_METRIC_COUNT]);

/* --dump: trial,k1..k6,p1..p6 - one row per trial, trial numbered from 1. */
void out_trials(FILE *out, const pst_capsule_params *trials, unsigned n);

#endif /* PST_CLI_OUTPUT_H */
