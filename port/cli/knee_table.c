/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_table.c - options, knee building and the table writer of `pst knee`. */
#include <string.h>

#include "knee_table.h"
#include "output.h"

static const char *const kdesigns[PST_KNEE_DESIGNS] = {"anchor", "mc", "lc"};
static const char *const krealigns[PST_KNEE_REALIGNMENTS] = {"none", "medial", "lateral", "bicondylar"};
static const char *const kactivities[PST_KNEE_ADLS] = {"gait", "stair_descent", "sit_to_stand"};
static const char *const kstructures[PST_KNEE_STRUCTURES] = {"als", "lcl", "pfl", "mcl_superficial", "mcl_deep",
                                                             "pol", "pcl_al", "pcl_pm", "pcap", "other"};

const char *kdesign_name(int d) { return d >= 0 && d < PST_KNEE_DESIGNS ? kdesigns[d] : "?"; }
const char *krealign_name(int k) { return k >= 0 && k < PST_KNEE_REALIGNMENTS ? krealigns[k] : "?"; }
const char *kstructure_name(int s) { return s >= 0 && s < PST_KNEE_STRUCTURES ? kstructures[s] : "?"; }

static int klookup(const char *s, const char *const *names, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (strcmp(s, names[i]) == 0) return i;
    return -1;
}

static int kchoice(const char *cmd, const char *opt, const char *v, const char *const *names, int n, int *out)
{
    if (v == NULL) return 0;
    if ((*out = klookup(v, names, n)) < 0) {
        cli_error("%s: --%s must be one of %s%s%s%s%s, not '%s'", cmd, opt, names[0], n > 1 ? "|" : "",
                  n > 1 ? names[1] : "", n > 2 ? "|" : "", n > 2 ? names[2] : "", v);
        return -1;
    }
    return 0;
}

int kparse(const char *cmd, int argc, char **argv, unsigned allowed, kopts *o, void (*usage)(FILE *))
{
    static const char *const names[] = {"design", "side", "format", "svg", "realign", "activity", "amount"};
    const char *v[7];
    unsigned mask = 0;
    int rc;
    if (allowed & KO_DESIGN) mask |= 1u;
    if (allowed & KO_SIDE) mask |= 2u;
    if (allowed & KO_FORMAT) mask |= 4u;
    if (allowed & KO_SVG) mask |= 8u;
    if (allowed & KO_REALIGN) mask |= 16u | 64u;
    if (allowed & KO_ACTIVITY) mask |= 32u;
    if ((rc = cli_parse_options(cmd, argc, argv, names, 7, mask, v, usage)) >= 0) return rc;
    memset(o, 0, sizeof *o);
    o->side = PST_SIDE_RIGHT;
    o->format = CLI_CSV;
    o->activity = -1;
    o->svg = v[3];
    if (v[1] != NULL && cli_parse_side(v[1], &o->side) != 0) {
        cli_error("%s: --side must be right or left, not '%s'", cmd, v[1]);
        return CLI_EXIT_USAGE;
    }
    if (v[2] != NULL && cli_parse_format(v[2], &o->format) != 0) {
        cli_error("%s: --format must be csv or json, not '%s'", cmd, v[2]);
        return CLI_EXIT_USAGE;
    }
    if (o->svg != NULL && o->svg[0] == '\0') {
        cli_error("%s: --svg needs a file name", cmd);
        return CLI_EXIT_USAGE;
    }
    if (kchoice(cmd, "design", v[0], kdesigns, PST_KNEE_DESIGNS, &o->design) != 0 ||
        kchoice(cmd, "realign", v[4], krealigns, PST_KNEE_REALIGNMENTS, &o->realign) != 0)
        return CLI_EXIT_USAGE;
    if (v[5] != NULL && strcmp(v[5], "all") != 0 &&
        kchoice(cmd, "activity", v[5], kactivities, PST_KNEE_ADLS, &o->activity) != 0)
        return CLI_EXIT_USAGE;
    if (v[6] != NULL && (cli_parse_double(v[6], &o->amount) != 0 || !(o->amount >= 0) || o->amount > 10)) {
        cli_error("%s: --amount must be a number in [0, 10] (degrees or mm), not '%s'", cmd, v[6]);
        return CLI_EXIT_USAGE;
    }
    if ((v[6] != NULL) != (o->realign != PST_KNEE_REALIGN_NONE)) {
        cli_error("%s: --realign medial|lateral|bicondylar and --amount go together", cmd);
        return CLI_EXIT_USAGE;
    }
    return -1;
}

int kbuild(const char *cmd, const kopts *o, pst_knee *k)
{
    pst_knee_implant im;
    int rc = pst_knee_anchor(k);
    if (rc == PST_OK) rc = pst_knee_design(o->design, &im);
    if (rc == PST_OK) rc = pst_knee_set_implant(k, &im);
    if (rc == PST_OK && o->side != PST_SIDE_RIGHT) rc = pst_knee_mirror(k);
    if (rc == PST_OK) rc = pst_knee_realign(k, o->realign, (pst_real)o->amount);
    if (rc != PST_OK) {
        cli_error("%s: %s", cmd, pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    return CLI_EXIT_OK;
}

void ktab_begin(ktab *t, FILE *out, const kopts *o, const char *cmd, const char *const *cols, int ncols)
{
    int c;
    t->out = out;
    t->format = o->format;
    t->cols = cols;
    t->ncols = ncols;
    t->col = t->rows = 0;
    if (t->format == CLI_CSV) {
        for (c = 0; c < ncols; c++) fprintf(out, "%s%s", c ? "," : "", cols[c]);
        fputc('\n', out);
    } else {
        fprintf(out, "{\n  \"command\": \"%s\",\n  \"design\": \"%s\",\n  \"side\": \"%s\",\n  \"realign\": \"%s\",\n"
                     "  \"amount\": %g,\n  \"rows\": [",
                cmd, kdesign_name(o->design), cli_side_name(o->side), krealign_name(o->realign), o->amount);
    }
}

static void ktab_cell(ktab *t, const char *s, int quote)
{
    if (t->format == CLI_CSV) {
        fprintf(t->out, "%s%s", t->col ? "," : "", s);
    } else {
        if (t->col == 0) fprintf(t->out, "%s\n    {", t->rows ? "," : "");
        fprintf(t->out, "%s\"%s\": %s%s%s", t->col ? ", " : "", t->cols[t->col], quote ? "\"" : "", s,
                quote ? "\"" : "");
    }
    if (++t->col == t->ncols) {
        fputs(t->format == CLI_CSV ? "\n" : "}", t->out);
        t->col = 0;
        t->rows++;
    }
}

void ktab_text(ktab *t, const char *s) { ktab_cell(t, s, 1); }

void ktab_real(ktab *t, pst_real v)
{
    char b[OUT_REAL_CHARS];
    out_shortest(b, v);
    ktab_cell(t, b, 0);
}

void ktab_int(ktab *t, int v)
{
    char b[24];
    snprintf(b, sizeof b, "%d", v);
    ktab_cell(t, b, 0);
}

void ktab_end(ktab *t)
{
    if (t->format == CLI_JSON) fputs("\n  ]\n}\n", t->out);
}
