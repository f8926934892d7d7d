/* SPDX-License-Identifier: BSD-3-Clause */
/* implant_file.c - read and write implant files. See implant_file.h. */
#include "implant_file.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "cli.h"
#include "output.h"

typedef struct ikey {
    const char *name;
    size_t offset;   /* of the pst_real member; (size_t)-1 for the int keys */
    double lo, hi;
} ikey;

#define RK(m, lo, hi) {#m, offsetof(pst_implant, m), lo, hi}
static const ikey ikeys[] = {
    RK(cup_inclination_deg, 20, 70),   RK(cup_anteversion_deg, -30, 60),
    RK(stem_anteversion_deg, -30, 60), RK(neck_shaft_deg, 110, 150),
    RK(head_diameter_mm, 22, 48),      RK(neck_diameter_mm, 6, 20),
    {"liner", (size_t)-1, 0, 2},
    RK(lip_height_mm, 0, 8),           RK(lip_position_deg, 0, 360),
    RK(outer_diameter_mm, 36, 70),     RK(head_offset_mm, -10, 10),
    {"bone_limits", (size_t)-2, 0, 1},
    RK(bone_flexion_max_deg, 0, 180),  RK(bone_extension_max_deg, 0, 90),
    RK(bone_ir_max_deg, 0, 180),       RK(bone_er_max_deg, 0, 180),
};
#define NIKEYS ((int)(sizeof ikeys / sizeof ikeys[0]))

static const char *const liner_names[3] = {"standard", "lipped", "dual_mobility"};

const char *imp_liner_name(int liner)
{
    return liner >= 0 && liner <= 2 ? liner_names[liner] : "?";
}

static pst_real *field(pst_implant *im, const ikey *k)
{
    return (pst_real *)(void *)((char *)im + k->offset);
}

static int parse_line(char *line, const char *name, unsigned long lineno, pst_implant *im,
                      unsigned long seen[NIKEYS], int first)
{
    char *comma = strchr(line, ','), *key, *value = NULL;
    const ikey *k = NULL;
    double d;
    int i, rc;
    if (comma != NULL) {
        *comma = '\0';
        value = cli_trim(comma + 1);
    }
    key = cli_trim(line);
    if (first && strcmp(key, "name") == 0 && value != NULL && strcmp(value, "value") == 0) return 0;
    if (*key == '\0') {
        cli_error("%s:%lu: missing key name (expected name,value)", name, lineno);
        return -1;
    }
    for (i = 0; i < NIKEYS; i++)
        if (strcmp(key, ikeys[i].name) == 0) {
            k = &ikeys[i];
            break;
        }
    if (k == NULL) {
        cli_error("%s:%lu: unknown key \"%.*s%s\" (see pst --help, implant file)", name, lineno,
                  CLI_CLIP(key));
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
    if (strchr(value, ',') != NULL) {
        cli_error("%s:%lu: %s: extra field after the value (expected name,value)", name, lineno, key);
        return -1;
    }
    if (k->offset == (size_t)-1) {
        for (i = 0; i < 3; i++)
            if (strcmp(value, liner_names[i]) == 0) {
                im->liner = i;
                return 0;
            }
        cli_error("%s:%lu: liner: \"%.*s%s\" is not standard, lipped or dual_mobility", name,
                  lineno, CLI_CLIP(value));
        return -1;
    }
    rc = cli_parse_double(value, &d);
    if (rc != CLI_NUM_OK) {
        cli_error("%s:%lu: %s: \"%.*s%s\" is not a %s", name, lineno, key, CLI_CLIP(value),
                  rc == CLI_NUM_NONFINITE ? "finite number" : "number");
        return -1;
    }
    if (!(d >= k->lo && d <= k->hi)) {
        cli_error("%s:%lu: %s = %.*s%s is outside [%g, %g]", name, lineno, key, CLI_CLIP(value),
                  k->lo, k->hi);
        return -1;
    }
    if (k->offset == (size_t)-2) {
        if (d != 0.0 && d != 1.0) {
            cli_error("%s:%lu: bone_limits must be 0 or 1, not \"%.*s%s\"", name, lineno,
                      CLI_CLIP(value));
            return -1;
        }
        im->bone_limits = (int)d;
        return 0;
    }
    *field(im, k) = (pst_real)d;
    return 0;
}

int imp_read_file(const char *path, pst_implant *im)
{
    const char *name;
    FILE *in = cli_open_input(path, &name);
    int rc;
    if (in == NULL) return -1;
    rc = imp_read_stream(in, name, im);
    cli_close_input(in);
    return rc;
}

static const char *const imp_tags[] = {"pst-implant", NULL};

int imp_read_stream(FILE *in, const char *path, pst_implant *im)
{
    unsigned long seen[NIKEYS], any = 0;
    cli_lines r;
    char *line;
    int first = 1, rc = 0, got, i;
    for (i = 0; i < NIKEYS; i++) seen[i] = 0;
    pst_implant_nominal(im);
    cli_lines_open(&r, in, path, imp_tags);
    while ((got = cli_lines_next(&r, &line)) > 0) {
        if (*line == '\0' || *line == '#') continue;
        if (parse_line(line, path, r.lineno, im, seen, first) != 0) {
            rc = -1;
            break;
        }
        first = 0;
    }
    if (got < 0) rc = -1;
    cli_lines_close(&r);
    for (i = 0; i < NIKEYS; i++) any |= seen[i];
    if (rc == 0 && any == 0) {
        cli_error("%s: sets no key (an empty or failed export?); for the nominal implant leave "
                  "out --implant, or give it `pst implant` output", path);
        rc = -1;
    }
    if (rc == 0 && (i = pst_implant_check(im)) != PST_OK) {
        cli_error("%s: implant refused: %s (neck_diameter_mm <= 0.8 head_diameter_mm; dual "
                  "mobility: outer_diameter_mm >= head_diameter_mm + 8; lipped: lip must leave "
                  "more than 5 deg)", path, pst_strerror(i));
        rc = -1;
    }
    return rc;
}

void imp_write(FILE *out, const pst_implant *im)
{
    char buf[OUT_REAL_CHARS];
    int i;
    fputs("name,value\n", out);
    for (i = 0; i < NIKEYS; i++) {
        const ikey *k = &ikeys[i];
        if (k->offset == (size_t)-1) {
            fprintf(out, "liner,%s\n", imp_liner_name(im->liner));
        } else if (k->offset == (size_t)-2) {
            fprintf(out, "bone_limits,%d\n", im->bone_limits);
        } else {
            out_shortest(buf, *(const pst_real *)(const void *)((const char *)im + k->offset));
            fprintf(out, "%s,%s\n", k->name, buf);
        }
    }
}
