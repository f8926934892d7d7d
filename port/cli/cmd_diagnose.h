/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_diagnose.h - `pst diagnose`: what the base model gets wrong on measured laxity. */
#ifndef PST_CLI_CMD_DIAGNOSE_H
#define PST_CLI_CMD_DIAGNOSE_H

/* argv: the arguments after "diagnose". Returns the exit status. */
int cmd_diagnose(int argc, char **argv);

#define CMD_DIAGNOSE_USAGE \
    "  diagnose    FILE [--noise DEG] [--format text|json] [--svg FILE]: calibrate the\n" \
    "              base model to a pst-measured v1 file, show its residuals (by dof,\n" \
    "              flexion, torque), flag outlier rows, fit each extension (twist,\n" \
    "              neutral_offset, wrap_radius, matrix_stiffness, torque_offset,\n" \
    "              pubofemoral), choose by BIC and held-out prediction (leave one\n" \
    "              interior flexion out), test every fit\n" \
    "              against the measurement noise (--noise, else a \"# noise_deg=D\" line\n" \
    "              of the file, else estimated from the curves) and give the verdict:\n" \
    "              adequate, the cause, or unexplained with the residual's shape.\n" \
    "              --svg: measured against simulated curves.\n"

#endif /* PST_CLI_CMD_DIAGNOSE_H */
