/* SPDX-License-Identifier: BSD-3-Clause */
/* params.c - read and write params files. See params.h for the format. */
#include "params.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "cli.h"
#include "output.h"

typedef enum key_kind { KEY_STIFFNESS, KEY_PRESTRAIN, KEY_TWIST, KEY_PC, KEY_HEAD } key_kind;

typedef struct key_def {
    const char *name;
    key_kind kind;
    int index;
} key_def;

static const key_def keys[] = {
    {"k1", KEY_STIFFNESS, 0}, {"k2", KEY_STIFFNESS, 1}, {"k3", KEY_STIFFNESS, 2},
    {"k4", KEY_STIFFNESS, 3}, {"k5", KEY_STIFFNESS, 4}, {"k6", KEY_STIFFNESS, 5},
    {"p1", KEY_PRESTRAIN, 0}, {"p2", KEY_PRESTRAIN, 1}, {"p3", KEY_PRESTRAIN, 2},
    {"p4", KEY_PRESTRAIN, 3}, {"p5", KEY_PRESTRAIN, 4}, {"p6", KEY_PRESTRAIN, 5},
    {"twist_deg", KEY_TWIST, 0},
    {"pc1", KEY_PC, 0},       {"pc2", KEY_PC, 1},       {"pc3", KEY_PC, 2},
    {"pc4", KEY_PC, 3},
    {"head_diameter_mm", KEY_HEAD, 0},
};
#define NKEYS ((int)(sizeof keys / sizeof keys[0]))

#define PC_LIMIT PST_R(3.0)

void prm_defaults(prm_set *set)
{
    int i;
    pst_capsule_params_nominal(&set->params);
    pst_geometry_nominal(&set->geometry);
    for (i = 0; i < PRM_PCS; i++) set->pc[i] = 0.0;
}

int prm_apply_shape(prm_set *set)
{
    pst_real pcs[PRM_PCS];
    int i, any = 0, rc;
    for (i = 0; i < PRM_PCS; i++) {
        pcs[i] = (pst_real)set->pc[i];
        any |= pcs[i] != PST_R(0.0);
    }
    if (!any) return 0; /* exactly the nominal specimen */
    rc = pst_shape_geometry(pcs, set->geometry.wrap_diameter, &set->geometry);
    if (rc != PST_OK) {
        cli_error("shape model: %s", pst_strerror(rc));
        return -1;
    }
    return 0;
}

/* Range of a key, on pst_real values as pst_capsule_init checks them. */
static void key_range(key_kind kind, pst_real *lo, pst_real *hi, int *lo_open)
{
    *lo_open = 0;
    switch (kind) {
    case KEY_STIFFNESS:
        *lo = PST_R(0.0);
        *hi = PST_STIFFNESS_MAX;
        *lo_open = 1;
        break;
    case KEY_PRESTRAIN:
        *lo = PST_PRESTRAIN_MIN;
        *hi = PST_PRESTRAIN_MAX;
        break;
    case KEY_TWIST:
        *lo = -PST_TWIST_MAX_DEG;
        *hi = PST_TWIST_MAX_DEG;
        break;
    case KEY_PC:
        *lo = -PC_LIMIT;
        *hi = PC_LIMIT;
        break;
    default:
        *lo = PST_WRAP_DIAMETER_MIN;
        *hi = PST_WRAP_DIAMETER_MAX;
        break;
    }
}

static void key_store(prm_set *set, const key_def *k, pst_real v)
{
    switch (k->kind) {
    case KEY_STIFFNESS: set->params.stiffness[k->index] = v; break;
    case KEY_PRESTRAIN: set->params.prestrain[k->index] = v; break;
    case KEY_TWIST: set->params.twist_deg = v; break;
    case KEY_PC: set->pc[k->index] = (double)v; break;
    default: set->geometry.wrap_diameter = v; break;
    }
}

/* One content line (already without its line end, not blank, not a comment). */
static int parse_line(char *line, const char *name, unsigned long lineno, prm_set *set,
                      unsigned long seen[NKEYS], int first_content)
{
    char *comma = strchr(line, ',');
    char *key, *value = NULL;
    const key_def *k = NULL;
    double d;
    pst_real v, lo, hi;
    int i, lo_open, rc;
    if (comma != NULL) {
        *comma = '\0';
        value = comma + 1;
    }
    key = cli_trim(line);
    if (value != NULL) {
        char *extra = strchr(value, ',');
        if (extra != NULL) {
            *extra = '\0';
            if (first_content && strcmp(key, "name") == 0) {
                cli_error("%s:%lu: the header has extra fields (expected name,value)", name, lineno);
                return -1;
            }
            for (i = 0; i < NKEYS; i++)
                if (strcmp(key, keys[i].name) == 0) break;
            if (i < NKEYS) {
                cli_error("%s:%lu: %s: extra field after the value (expected name,value)", name,
                          lineno, key);
                return -1;
            }
            /* unknown key with extra fields: report the key below */
        }
        value = cli_trim(value);
    }
    if (first_content && strcmp(key, "name") == 0 && value != NULL && strcmp(value, "value") == 0)
        return 0; /* header */
    if (*key == '\0') {
        cli_error("%s:%lu: missing key name (expected name,value)", name, lineno);
        return -1;
    }
    for (i = 0; i < NKEYS; i++) {
        if (strcmp(key, keys[i].name) == 0) {
            k = &keys[i];
            break;
        }
    }
    if (k == NULL) {
        cli_error("%s:%lu: unknown key \"%.*s%s\" (known: k1..k6, p1..p6, twist_deg, pc1..pc4, "
                  "head_diameter_mm)",
                  name, lineno, CLI_CLIP(key));
        return -1;
    }
    if (seen[i] != 0) {
        cli_error("%s:%lu: duplicate key %s (first given on line %lu)", name, lineno, key, seen[i]);
        return -1;
    }
    seen[i] = lineno;
    if (value == NULL || *value == '\0') {
        cli_error("%s:%lu: %s: missing value (expected name,value)", name, lineno, key);
        return -1;
    }
    rc = cli_parse_double(value, &d);
    if (rc == CLI_NUM_NONFINITE) {
        cli_error("%s:%lu: %s: \"%.*s%s\" is not a finite number", name, lineno, key,
                  CLI_CLIP(value));
        return -1;
    }
    if (rc != CLI_NUM_OK) {
        cli_error("%s:%lu: %s: \"%.*s%s\" is not a number", name, lineno, key, CLI_CLIP(value));
        return -1;
    }
    key_range(k->kind, &lo, &hi, &lo_open);
    /* every range is small: avoid converting a huge double to float */
    v = fabs(d) > 1e30 ? (pst_real)(d > 0 ? 1e30 : -1e30) : (pst_real)d;
    if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
        cli_error("%s:%lu: %s = %.*s%s is outside %c%g, %g]", name, lineno, key, CLI_CLIP(value),
                  lo_open ? '(' : '[', (double)lo, (double)hi);
        return -1;
    }
    key_store(set, k, v);
    if (k->kind == KEY_STIFFNESS && v < PST_R(1.0))
        cli_error("%s:%lu: warning: %s = %.*s%s is below 1 N/mm: N/mm expected (kN/mm typed?)",
                  name, lineno, key, CLI_CLIP(value));
    return 0;
}

static const char *const prm_tags[] = {"pst-params", NULL};

int prm_read_stream(FILE *in, const char *name, prm_set *set)
{
    unsigned long seen[NKEYS], any = 0;
    cli_lines r;
    char *line;
    int first_content = 1, rc = 0, got, i;
    for (i = 0; i < NKEYS; i++) seen[i] = 0;
    prm_defaults(set);
    cli_lines_open(&r, in, name, prm_tags);
    while ((got = cli_lines_next(&r, &line)) > 0) {
        if (*line == '\0' || *line == '#') continue;
        if (parse_line(line, name, r.lineno, set, seen, first_content) != 0) {
            rc = -1;
            break;
        }
        first_content = 0;
    }
    if (got < 0) rc = -1;
    cli_lines_close(&r);
    for (i = 0; i < NKEYS; i++) any |= seen[i];
    if (rc == 0 && any == 0) {
        cli_error("%s: sets no key (an empty or failed export?); for the nominal specimen leave "
                  "out --params, or give it `pst params` output", name);
        rc = -1;
    }
    if (rc == 0 && prm_apply_shape(set) != 0) {
        cli_error("%s: pc1..pc4 give no valid attachment geometry", name);
        rc = -1;
    }
    return rc;
}

int prm_read_file(const char *path, prm_set *set)
{
    const char *name;
    FILE *in = cli_open_input(path, &name);
    int rc;
    if (in == NULL) return -1;
    rc = prm_read_stream(in, name, set);
    cli_close_input(in);
    return rc;
}

void prm_write(FILE *out, const prm_set *set)
{
    char buf[OUT_REAL_CHARS];
    int i;
    fputs("name,value\n", out);
    for (i = 0; i < NKEYS; i++) {
        const key_def *k = &keys[i];
        pst_real v;
        switch (k->kind) {
        case KEY_STIFFNESS: v = set->params.stiffness[k->index]; break;
        case KEY_PRESTRAIN: v = set->params.prestrain[k->index]; break;
        case KEY_TWIST: v = set->params.twist_deg; break;
        case KEY_PC: v = (pst_real)set->pc[k->index]; break;
        default: v = set->geometry.wrap_diameter; break;
        }
        out_shortest(buf, v);
        fprintf(out, "%s,%s\n", k->name, buf);
    }
}
