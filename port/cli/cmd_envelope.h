/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_envelope.h - `pst envelope`, `pst whatif`, `pst implant` (dislocation envelope). */
#ifndef PST_CLI_CMD_ENVELOPE_H
#define PST_CLI_CMD_ENVELOPE_H

#include <stddef.h>
#include <stdio.h>

#include "pst.h"

int cmd_envelope(int argc, char **argv);
int cmd_whatif(int argc, char **argv);
int cmd_implant(int argc, char **argv);
void envelope_usage(FILE *out);

/* The decision of one manoeuvre (docs/guide.md section 6): 1 protected (the
 * capsule taut before impingement), 0 at risk, -1 no decision (neither event). */
int envelope_decision(const pst_manoeuvre_result *r);
/* A one-change alternative in words ("cup anteversion +5 deg"). */
void envelope_describe_alt(char *buf, size_t n, const pst_alternative *a, const pst_implant *im);

#endif /* PST_CLI_CMD_ENVELOPE_H */
