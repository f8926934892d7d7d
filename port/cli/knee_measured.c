/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_measured.c - reader of "pst-knee-measured v1" files. See knee_measured.h. */
#include "knee_measured.h"

#include <string.h>

#include "cli.h"
#include "cmd_knee.h"

#define HEADER "test,flexion_deg,load,response,pcl"
#define LAXITY_HEADER "test,flexion_deg,load,value,status"
#define KEYS 3

/* "# key=value": 1 for a header key (parsed), 0 for a comment, -1 on error. */
static int key_line(char *text, const char *name, unsigned long line, int after_header,
                    unsigned long seen[KEYS], kmsr_data *d)
{
    static const char *const keys[KEYS] = {"side", "noise_vv_deg", "noise_ap_mm"};
    char *value;
    int k = cli_header_key(text, name, line, keys, KEYS, after_header, &value);
    pst_side side;
    if (k <= 0) return k; /* a comment, or the error */
    k--;
    if (seen[k] != 0) {
        cli_error("%s:%lu: %s: given twice", name, line, keys[k]);
        return -1;
    }
    seen[k] = line;
    if (k == 0) {
        if (cli_parse_side(value, &side) != 0) {
            cli_error("%s:%lu: side: must be right or left, not \"%.*s%s\"", name, line, CLI_CLIP(value));
            return -1;
        }
        d->side = (int)side;
        return 1;
    }
    return cli_number_field(name, line, keys[k], value, (double)PST_KNEE_CALIB_NOISE_FLOOR,
                            (double)PST_KNEE_CALIB_NOISE_MAX, 0, k == 1 ? &d->noise_vv_deg : &d->noise_ap_mm)
               ? -1 : 1;
}

/* The column header: 1 (pst-knee-measured), 2 (pst knee laxity output), 0 neither. */
static int header_kind(const char *line)
{
    char copy[64], *f[6];
    int k, kind;
    static const char *const cols[2][5] = {{"test", "flexion_deg", "load", "response", "pcl"},
                                           {"test", "flexion_deg", "load", "value", "status"}};
    if (strlen(line) >= sizeof copy) return 0;
    for (kind = 0; kind < 2; kind++) {
        strcpy(copy, line);
        if (cli_split(copy, f, 5) != 5) return 0;
        for (k = 0; k < 5 && strcmp(cli_trim(f[k]), cols[kind][k]) == 0; k++) {}
        if (k == 5) return kind + 1;
    }
    return 0;
}

/* The fifth field: pcl (kind 1) or status (kind 2). 1 a measurement, 0 an
 * unreached laxity row, -1 error. */
static int fifth_field(char *text, int kind, const char *name, unsigned long line, int *resected)
{
    text = cli_trim(text);
    *resected = 0;
    if (kind == 2) {
        if (strcmp(text, "ok") == 0) return 1;
        if (strcmp(text, "unreached") == 0) return 0;
        cli_error("%s:%lu: status: \"%.*s%s\" is not ok or unreached", name, line, CLI_CLIP(text));
        return -1;
    }
    if (strcmp(text, "intact") == 0 || strcmp(text, "resected") == 0) {
        *resected = text[0] == 'r';
        return 1;
    }
    cli_error("%s:%lu: pcl: must be intact or resected, not \"%.*s%s\"", name, line, CLI_CLIP(text));
    return -1;
}

static int data_row(char *text, const char *name, unsigned long line, int kind, kmsr_data *d)
{
    char *f[6];
    double flex, load, resp;
    int n = cli_split(text, f, 5), vv, got, resected;
    pst_knee_observation *o;
    if (n != 5) {
        cli_error("%s:%lu: expected 5 fields %s, got %s", name, line, kind == 1 ? HEADER : LAXITY_HEADER,
                  n > 5 ? "more" : "fewer");
        return -1;
    }
    f[0] = cli_trim(f[0]);
    if (strcmp(f[0], "vv") != 0 && strcmp(f[0], "ap") != 0) {
        cli_error("%s:%lu: test: must be vv or ap, not \"%.*s%s\"", name, line, CLI_CLIP(f[0]));
        return -1;
    }
    vv = f[0][0] == 'v';
    if ((got = fifth_field(f[4], kind, name, line, &resected)) < 0) return -1;
    if (cli_number_field(name, line, "flexion_deg", f[1], 0.0, (double)PST_KNEE_CALIB_FLEXION_MAX, 0, &flex) ||
        cli_number_field(name, line, "load", f[2], -(double)(vv ? PST_KNEE_CALIB_VV_LOAD_MAX : PST_KNEE_CALIB_AP_LOAD_MAX),
                         (double)(vv ? PST_KNEE_CALIB_VV_LOAD_MAX : PST_KNEE_CALIB_AP_LOAD_MAX), 0, &load) ||
        cli_number_field(name, line, "response", f[3], -(double)PST_KNEE_CALIB_RESPONSE_MAX,
                         (double)PST_KNEE_CALIB_RESPONSE_MAX, 0, &resp))
        return -1;
    if (got == 0) {
        d->unreached++;
        return 0;
    }
    if (d->n >= PST_KNEE_CALIB_MAX_OBS) {
        cli_error("%s:%lu: more than %d rows", name, line, PST_KNEE_CALIB_MAX_OBS);
        return -1;
    }
    o = &d->row[d->n];
    o->protocol = vv ? PST_KNEE_PROTOCOL_VV : PST_KNEE_PROTOCOL_AP;
    o->pcl_resected = resected;
    o->flexion_deg = (pst_real)flex;
    o->load = (pst_real)load;
    o->response = (pst_real)resp;
    d->line[d->n++] = line;
    return 0;
}

static const char *const kmsr_tags[] = {"pst-knee-measured", "pst-knee-laxity", NULL};

static int read_stream(FILE *in, const char *name, kmsr_data *d)
{
    unsigned long seen[KEYS] = {0, 0, 0};
    cli_lines r;
    char *line;
    int kind = 0, rc = 0, got = 0;
    memset(d, 0, sizeof *d);
    d->side = (int)PST_SIDE_RIGHT;
    cli_lines_open(&r, in, name, kmsr_tags);
    while (rc == 0 && (got = cli_lines_next(&r, &line)) > 0) { /* bound: CLI_FILE_MAX */
        if (*line == '\0') continue;
        if (*line == '#') {
            rc = key_line(line, name, r.lineno, kind != 0, seen, d) < 0 ? -1 : 0;
        } else if (kind == 0) {
            if ((kind = header_kind(line)) == 0) {
                cli_error("%s:%lu: expected the column header \"%s\" (or pst knee laxity's \"%s\")", name,
                          r.lineno, HEADER, LAXITY_HEADER);
                rc = -1;
            }
        } else {
            rc = data_row(line, name, r.lineno, kind, d);
        }
    }
    if (got < 0) rc = -1;
    cli_lines_close(&r);
    if (rc == 0 && kind == 0) cli_error("%s: no column header \"%s\"", name, HEADER);
    else if (rc == 0 && d->n == 0) cli_error("%s: no measurements after the column header", name);
    return rc == 0 && kind != 0 && d->n > 0 ? 0 : -1;
}

int kmsr_read_file(const char *path, kmsr_data *d)
{
    const char *name;
    FILE *in = cli_open_input(path, &name);
    int rc;
    if (in == NULL) return -1;
    rc = read_stream(in, name, d);
    cli_close_input(in);
    return rc;
}

int kmsr_load(const char *cmd, const char *path, const char *format, kmsr_data *d, pst_knee *knee,
              pst_knee_bundle *bundles, int *json)
{
    int rc;
    if (path == NULL) {
        cli_error("%s: --measured FILE is required", cmd);
        return CLI_EXIT_USAGE;
    }
    if (cli_parse_text_json(cmd, format, json) != 0) return CLI_EXIT_USAGE;
    if (kmsr_read_file(path, d) != 0) return CLI_EXIT_DATA;
    if ((rc = knee_anchor_side(d->side, knee, bundles)) != PST_OK) {
        cli_error("%s: the anchor knee: %s", cmd, pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    return -1;
}

void kmsr_fit_error(const char *cmd, const char *path, const kmsr_data *d, unsigned bad, int rc)
{
    if (bad < d->n) cli_error("%s:%lu: %s: %s", path, d->line[bad], cmd, pst_strerror(rc));
    else cli_error("%s: %s: %s", path, cmd, pst_strerror(rc));
}
