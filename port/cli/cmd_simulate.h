/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_simulate.h - `pst simulate`: pst-measured v1 data for a specimen, with hidden effects. */
#ifndef PST_CLI_CMD_SIMULATE_H
#define PST_CLI_CMD_SIMULATE_H

/* argv: the arguments after "simulate". Returns the exit status. */
int cmd_simulate(int argc, char **argv);

#define CMD_SIMULATE_USAGE \
    "  simulate    pst-measured v1 laxity of a specimen, optionally with effects the\n" \
    "              base model lacks: [--params FILE] [--pcs a,b,c,d] [--side right|left]\n" \
    "              [--dof ir,er,ad,ab] (default ir,er) [--flexion 0,30,60,90]\n" \
    "              [--torques 0.5:5:0.5] [--effect NAME=VALUE]... (twist deg added,\n" \
    "              neutral_offset deg, wrap_radius mm, matrix_stiffness N*m/deg,\n" \
    "              torque_offset N*m added to the applied torque, pubofemoral: sectors\n" \
    "              3-4 pre-strain + VALUE * (1 - flexion / 90))\n" \
    "              [--noise DEG] (Gaussian SD) [--seed N] [--drop FRACTION] (rows lost)\n" \
    "              [--header-pcs a,b,c,d] (the # pcs= header states these instead of the\n" \
    "              specimen's: a mis-registered attachment geometry)\n" \
    "              Rows in shuffled order; unreached points are missing; the output\n" \
    "              carries no trace of the effects.\n"

#endif /* PST_CLI_CMD_SIMULATE_H */
