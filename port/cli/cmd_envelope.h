/* cmd_envelope.h - `pst envelope`, `pst whatif`, `pst implant` (dislocation envelope). */
#ifndef PST_CLI_CMD_ENVELOPE_H
#define PST_CLI_CMD_ENVELOPE_H

#include <stdio.h>

int cmd_envelope(int argc, char **argv);
int cmd_whatif(int argc, char **argv);
int cmd_implant(int argc, char **argv);
void envelope_usage(FILE *out);

#endif /* PST_CLI_CMD_ENVELOPE_H */
