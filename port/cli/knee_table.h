/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_table.h - shared pieces of the `pst knee` commands: the options
 * (design, side, realignment, format, SVG file, activity), building the knee,
 * and a CSV / JSON table writer. */
#ifndef PST_CLI_KNEE_TABLE_H
#define PST_CLI_KNEE_TABLE_H

#include <stdio.h>

#include "cli.h"
#include "pst.h"

enum { KO_DESIGN = 1, KO_SIDE = 2, KO_FORMAT = 4, KO_SVG = 8, KO_REALIGN = 16, KO_ACTIVITY = 32 };

typedef struct kopts {
    pst_side side;
    cli_format format;
    int design;      /* pst_knee_design_id */
    int realign;     /* pst_knee_realignment */
    double amount;   /* degrees or mm */
    int activity;    /* pst_knee_activity, -1 all */
    const char *svg; /* NULL: none */
} kopts;

/* Parse the allowed options (KO_REALIGN also allows --amount); exit status,
 * or -1 to go on. */
int kparse(const char *cmd, int argc, char **argv, unsigned allowed, kopts *o, void (*usage)(FILE *));
/* The anchor knee's ligaments on the design, mirrored for a left knee, then
 * realigned. CLI_EXIT_OK or an exit status (message printed). */
int kbuild(const char *cmd, const kopts *o, pst_knee *k);
const char *kdesign_name(int design);
const char *krealign_name(int kind);
const char *kstructure_name(int s);

/* A table: CSV (header, rows) or JSON ({"command", "design", "side", "rows": [...]});
 * cells in column order, text cells quoted in JSON. */
typedef struct ktab {
    FILE *out;
    cli_format format;
    const char *const *cols;
    int ncols, col, rows;
} ktab;
void ktab_begin(ktab *t, FILE *out, const kopts *o, const char *cmd, const char *const *cols, int ncols);
void ktab_text(ktab *t, const char *s);
void ktab_real(ktab *t, pst_real v);
void ktab_int(ktab *t, int v);
void ktab_end(ktab *t);

/* cmd_knee_balance.c */
int knee_recruitment(int argc, char **argv);
int knee_gaps(int argc, char **argv);
int knee_whatif(int argc, char **argv);
int knee_adl(int argc, char **argv);

#endif /* PST_CLI_KNEE_TABLE_H */
