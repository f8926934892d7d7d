/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_calibrate.h - `pst calibrate`: fit the capsule to a measured-laxity file. */
#ifndef PST_CLI_CMD_CALIBRATE_H
#define PST_CLI_CMD_CALIBRATE_H

/* argv: the arguments after "calibrate". Returns the exit status. */
int cmd_calibrate(int argc, char **argv);

/* The usage lines of the command (part of `pst --help`). */
#define CMD_CALIBRATE_USAGE \
    "  calibrate   fit k1..k6, p1..p6 (and the twist) to measured laxity\n" \
    "              --measured FILE [--twist] [--effect NAME] [--noise DEG]\n" \
    "              [--format text|json|params] [-o PARAMS_FILE]\n" \
    "              FILE: pst-measured v1 (# pcs=a,b,c,d / # side=right|left /\n" \
    "              # head_diameter_mm=D header lines, then dof,flexion_deg,torque_Nm,\n" \
    "              angle_deg rows; or pst laxity output; at most 160; - is stdin).\n" \
    "              Start: the regression seed (first\n" \
    "              training set the rows support), else the nominal params; bounded\n" \
    "              Levenberg-Marquardt.\n" \
    "              --noise: measurement SD in deg, [1e-6, 45] (default: from the\n" \
    "              residuals). --format params: the fitted capsule as a params file\n" \
    "              (pcs and head from the measured file) for laxity, envelope and\n" \
    "              whatif; -o FILE writes that params file as well as the report.\n" \
    "              Parameters that end on a bound of the fit's box are flagged\n" \
    "              (at_bound): a unit mistake or a hip the model cannot represent.\n" \
    "              --effect NAME: fit one extension too (twist, neutral_offset,\n" \
    "              wrap_radius, matrix_stiffness, torque_offset, pubofemoral; see\n" \
    "              pst diagnose).\n" \
    "              Prints the fit, standard errors, correlations, the parameters the\n" \
    "              data leaves undetermined, 95%% laxity bands and the next measurement.\n"

#endif /* PST_CLI_CMD_CALIBRATE_H */
