/* SPDX-License-Identifier: BSD-3-Clause */
/* measured.c - reader of "pst-measured v1" files. See measured.h for the format. */
#include "measured.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "cli.h"
#include "params.h"

#define HEADER "dof,flexion_deg,torque_Nm,angle_deg"

/* "# key=value": 1 when it is a header key line (parsed into *d), 0 for a
 * comment, -1 on error. */
static int key_line(char *text, const char *name, unsigned long line, int after_header,
                    unsigned long seen[MSR_KEYS], msr_data *d)
{
    static const char *const keys[MSR_KEYS] = {"pcs", "side", "head_diameter_mm", "noise_deg"};
    char *value;
    int k = cli_header_key(text, name, line, keys, MSR_KEYS, after_header, &value);
    if (k <= 0) return k; /* a comment, or the error */
    k--;
    if (seen[k] != 0) {
        cli_error("%s:%lu: duplicate header key %s (first given on line %lu)", name, line, keys[k],
                  seen[k]);
        return -1;
    }
    seen[k] = line;
    if (k == 0) {
        char *f[MSR_PCS + 1];
        int n = cli_split(value, f, MSR_PCS), i;
        if (n != MSR_PCS) {
            cli_error("%s:%lu: pcs: expected 4 comma-separated scores pc1,pc2,pc3,pc4", name, line);
            return -1;
        }
        for (i = 0; i < MSR_PCS; i++) {
            char field[16];
            snprintf(field, sizeof field, "pc%d", i + 1);
            if (cli_number_field(name, line, field, f[i], -MSR_PC_LIMIT, MSR_PC_LIMIT, 0, &d->pcs[i]) != 0)
                return -1;
        }
        d->has_pcs = 1;
    } else if (k == 1) {
        pst_side side;
        if (cli_parse_side(value, &side) != 0) {
            cli_error("%s:%lu: side: must be right or left, not \"%.*s%s\"", name, line,
                      CLI_CLIP(value));
            return -1;
        }
        d->side = (int)side;
        d->has_side = 1;
    } else if (k == 2) {
        if (cli_number_field(name, line, "head_diameter_mm", value, (double)PST_WRAP_DIAMETER_MIN,
                         (double)PST_WRAP_DIAMETER_MAX, 0, &d->head_diameter_mm) != 0)
            return -1;
        d->has_head = 1;
    } else {
        if (cli_number_field(name, line, "noise_deg", value, (double)PST_CALIB_NOISE_MIN_DEG,
                         MSR_NOISE_MAX_DEG, 0, &d->noise_deg) != 0)
            return -1;
        d->has_noise = 1;
    }
    return 1;
}

/* One data row; ncol 4 (pst-measured) or 5 (pst laxity output, with status:
 * rows not "ok" are kept apart in d->unreached). */
static int data_row(char *text, const char *name, unsigned long line, int ncol, msr_data *d)
{
    char *f[6];
    int n = cli_split(text, f, ncol), ok = 1;
    pst_dof dof;
    msr_row *r, tmp;
    if (n != ncol) {
        cli_error("%s:%lu: expected %d fields %s, got %s", name, line, ncol,
                  ncol == 4 ? HEADER : HEADER ",status", n > ncol ? "more" : "fewer");
        return -1;
    }
    if (ncol == 5) {
        f[4] = cli_trim(f[4]);
        if (strcmp(f[4], "unreached") == 0 || strcmp(f[4], "preloaded") == 0) {
            ok = 0;
        } else if (strcmp(f[4], "ok") != 0) {
            cli_error("%s:%lu: status: \"%.*s%s\" is not ok, unreached or preloaded", name, line,
                      CLI_CLIP(f[4]));
            return -1;
        }
    }
    if (d->n + d->n_unreached >= MSR_MAX_ROWS) {
        cli_error("%s:%lu: more than %d rows", name, line, MSR_MAX_ROWS);
        return -1;
    }
    r = ok ? &d->row[d->n] : &tmp;
    f[0] = cli_trim(f[0]);
    if (cli_parse_dof(f[0], &dof) != 0) {
        cli_error("%s:%lu: dof: must be ir, er, ad or ab, not \"%.*s%s\"", name, line,
                  CLI_CLIP(f[0]));
        return -1;
    }
    r->dof = (int)dof;
    if (cli_number_field(name, line, "flexion_deg", f[1], (double)PST_FLEXION_MIN_DEG,
                     (double)PST_FLEXION_MAX_DEG, 0, &r->flexion_deg) != 0 ||
        cli_number_field(name, line, "torque_Nm", f[2], 0.0, (double)PST_TORQUE_MAX_NM, 1,
                     &r->torque_Nm) != 0)
        return -1;
    /* the angle: inside what the laxity solver can return (an unreached row's is not read) */
    if (ok && cli_number_field(name, line, "angle_deg", f[3], (double)CLI_LAXITY_MIN_DEG,
                           (double)PST_LAXITY_MAX_DEG, 0, &r->angle_deg) != 0) {
        cli_error("%s:%lu: angle_deg: the model's laxity lies in [%d, %d] deg; a value outside "
                  "is a unit or sign mistake or a joint the model cannot represent",
                  name, line, CLI_LAXITY_MIN_DEG, PST_LAXITY_MAX_DEG);
        return -1;
    }
    /* a float build must see a torque above 0 too */
    if (!((pst_real)r->torque_Nm > PST_R(0.0))) {
        cli_error("%s:%lu: torque_Nm: %g N*m is not above 0 in this build", name, line, r->torque_Nm);
        return -1;
    }
    r->line = line;
    if (ok) {
        d->n++;
    } else {
        r->angle_deg = 0.0;
        if (d->n_unreached < MSR_MAX_UNREACHED) d->unreached[d->n_unreached] = *r;
        d->n_unreached++;
    }
    return 0;
}

/* The column header: 4 (pst-measured), 5 (pst laxity output) or 0 (neither). */
static int header_columns(const char *line)
{
    char *f[6], copy[80];
    int nf, k;
    static const char *const cols[5] = {"dof", "flexion_deg", "torque_Nm", "angle_deg", "status"};
    if (strlen(line) >= sizeof copy) return 0;
    strcpy(copy, line);
    nf = cli_split(copy, f, 5);
    if (nf != 4 && nf != 5) return 0;
    for (k = 0; k < nf; k++)
        if (strcmp(cli_trim(f[k]), cols[k]) != 0) return 0;
    return nf;
}

static const char *const msr_tags[] = {"pst-measured", "pst-laxity", NULL};

int msr_read_stream(FILE *in, const char *name, msr_data *d)
{
    unsigned long seen[MSR_KEYS] = {0, 0, 0, 0};
    cli_lines r;
    char *line;
    int ncol = 0, rc = 0, got, i;
    d->has_pcs = d->has_side = d->has_head = d->has_noise = 0;
    d->noise_deg = 0.0;
    for (i = 0; i < MSR_PCS; i++) d->pcs[i] = 0.0;
    d->side = (int)PST_SIDE_RIGHT;
    d->head_diameter_mm = 0.0;
    d->n = 0;
    d->n_unreached = 0;
    cli_lines_open(&r, in, name, msr_tags);
    while ((got = cli_lines_next(&r, &line)) > 0) {
        if (*line == '\0') continue;
        if (*line == '#') {
            if (key_line(line, name, r.lineno, ncol != 0, seen, d) < 0) {
                rc = -1;
                break;
            }
            continue;
        }
        if (ncol == 0) {
            if ((ncol = header_columns(line)) == 0) {
                cli_error("%s:%lu: expected the column header \"%s\" (or pst laxity's \"%s,status\")",
                          name, r.lineno, HEADER, HEADER);
                rc = -1;
                break;
            }
            continue;
        }
        if (data_row(line, name, r.lineno, ncol, d) != 0) {
            rc = -1;
            break;
        }
    }
    if (got < 0) rc = -1;
    cli_lines_close(&r);
    if (rc == 0 && ncol == 0) {
        cli_error("%s: no column header \"%s\"", name, HEADER);
        rc = -1;
    }
    if (rc == 0 && d->n == 0) {
        cli_error("%s: no measurements after the column header%s", name,
                  d->n_unreached ? " (every row is unreached or preloaded)" : "");
        rc = -1;
    }
    return rc;
}

int msr_read_file(const char *path, msr_data *d)
{
    const char *name;
    FILE *in = cli_open_input(path, &name);
    int rc;
    if (in == NULL) return -1;
    rc = msr_read_stream(in, name, d);
    cli_close_input(in);
    return rc;
}

/* Rows at the same dof and flexion whose angle falls by more than
 * MSR_MONOTONE_TOL_DEG as the torque rises: -1 at the first, after the message. */
static int check_monotone(const msr_data *d, const char *name)
{
    unsigned i, j;
    for (i = 0; i < d->n; i++) /* bounded: n <= MSR_MAX_ROWS */
        for (j = 0; j < d->n; j++) {
            const msr_row *a = &d->row[i], *b = &d->row[j];
            if (a->dof != b->dof || a->flexion_deg != b->flexion_deg || !(a->torque_Nm < b->torque_Nm))
                continue;
            if (b->angle_deg < a->angle_deg - MSR_MONOTONE_TOL_DEG) {
                cli_error("%s:%lu: %s at %g deg flexion: %g deg at %g N*m is below the %g deg at "
                          "%g N*m of line %lu; laxity cannot fall as the torque rises (rows "
                          "swapped or mislabelled?)",
                          name, b->line, pst_dof_name((pst_dof)b->dof), b->flexion_deg,
                          b->angle_deg, b->torque_Nm, a->angle_deg, a->torque_Nm, a->line);
                return -1;
            }
        }
    return 0;
}

int msr_check_model(const msr_data *d, const char *name)
{
    unsigned i;
    double amax = 0.0;
    if (check_monotone(d, name) != 0) return -1;
    for (i = 0; i < d->n; i++)
        if (fabs(d->row[i].angle_deg) > amax) amax = fabs(d->row[i].angle_deg);
    if (d->n >= 4 && amax < 3.1416)
        cli_error("%s:%lu: warning: every angle is below pi (largest %g): degrees expected, "
                  "these look like radians", name, d->row[0].line, amax);
    return 0;
}

int msr_geometry(const msr_data *m, const char *name, pst_geometry *g)
{
    pst_real pcs[MSR_PCS];
    int i, any = 0, rc;
    pst_geometry_nominal(g);
    if (m->has_head) g->wrap_diameter = (pst_real)m->head_diameter_mm;
    for (i = 0; i < MSR_PCS; i++) {
        pcs[i] = m->has_pcs ? (pst_real)m->pcs[i] : PST_R(0.0);
        any |= pcs[i] != PST_R(0.0);
    }
    if (!any) return 0;
    if ((rc = pst_shape_geometry(pcs, g->wrap_diameter, g)) != PST_OK) {
        cli_error("%s: pcs: no valid attachment geometry for these scores: %s", name, pst_strerror(rc));
        return -1;
    }
    return 0;
}

void msr_observations(const msr_data *m, pst_observation *obs)
{
    unsigned i;
    for (i = 0; i < m->n; i++) {
        obs[i].dof = m->row[i].dof;
        obs[i].flexion_deg = (pst_real)m->row[i].flexion_deg;
        obs[i].torque_Nm = (pst_real)m->row[i].torque_Nm;
        obs[i].angle_deg = (pst_real)m->row[i].angle_deg;
    }
}

int msr_write_params(const char *cmd, const char *path, const msr_data *m,
                     const pst_capsule_params *params, double wrap_diameter_mm, const char *remark)
{
    prm_set set;
    FILE *out = path != NULL ? cli_output_open(cmd, path) : stdout;
    int k;
    if (out == NULL) return -1;
    prm_defaults(&set);
    set.params = *params;
    if (m->has_head) set.geometry.wrap_diameter = (pst_real)m->head_diameter_mm;
    if (wrap_diameter_mm > 0.0) set.geometry.wrap_diameter = (pst_real)wrap_diameter_mm;
    for (k = 0; k < PRM_PCS; k++) set.pc[k] = m->has_pcs ? m->pcs[k] : 0.0;
    prm_write(out, &set);
    if (remark != NULL) fprintf(out, "# %s\n", remark);
    if (path != NULL) return cli_output_close(cmd, out, path);
    if (ferror(out) || fflush(out) != 0) {
        cli_error("%s: standard output: write error", cmd);
        return -1;
    }
    return 0;
}
