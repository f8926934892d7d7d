/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_diagnose.h - `pst diagnose`: what the base model gets wrong on measured laxity. */
#ifndef PST_CLI_CMD_DIAGNOSE_H
#define PST_CLI_CMD_DIAGNOSE_H

/* argv: the arguments after "diagnose". Returns the exit status. */
int cmd_diagnose(int argc, char **argv);

#define CMD_DIAGNOSE_USAGE \
    "  diagnose    FILE [--format text|json] [--svg FILE]: calibrate the base model to a\n" \
    "              pst-measured v1 file, show its residuals (by dof, flexion, torque),\n" \
    "              fit each extension (twist, neutral_offset, wrap_radius,\n" \
    "              matrix_stiffness), choose by BIC and held-out prediction (leave one\n" \
    "              interior flexion out), name the cause or none, report the gain.\n" \
    "              --svg: measured against simulated curves.\n"

#endif /* PST_CLI_CMD_DIAGNOSE_H */
