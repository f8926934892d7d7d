/* SPDX-License-Identifier: BSD-3-Clause */
/* cli_util.c - error reporting, strict number parsing, names, the line reader. See cli.h. */
#include "cli.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cli_error(const char *fmt, ...)
{
    va_list ap;
    fputs("pst: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int cli_parse_double(const char *s, double *out) { return strnum_double(s, out); }

int cli_parse_uint(const char *s, uint64_t max, uint64_t *out) { return strnum_uint(s, max, out); }

char *cli_trim(char *s)
{
    size_t n;
    while (*s == ' ' || *s == '\t') s++;
    n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t')) s[--n] = '\0';
    return s;
}

int cli_parse_side(const char *s, pst_side *side)
{
    if (strcmp(s, "right") == 0) {
        *side = PST_SIDE_RIGHT;
        return 0;
    }
    if (strcmp(s, "left") == 0) {
        *side = PST_SIDE_LEFT;
        return 0;
    }
    return -1;
}

const char *cli_side_name(pst_side side) { return side == PST_SIDE_LEFT ? "left" : "right"; }

int cli_parse_dof(const char *s, pst_dof *dof)
{
    int d;
    for (d = 0; d < PST_DOF_COUNT; d++) {
        if (strcmp(s, pst_dof_name((pst_dof)d)) == 0) {
            *dof = (pst_dof)d;
            return 0;
        }
    }
    return -1;
}

int cli_parse_format(const char *s, cli_format *format)
{
    if (strcmp(s, "csv") == 0) {
        *format = CLI_CSV;
        return 0;
    }
    if (strcmp(s, "json") == 0) {
        *format = CLI_JSON;
        return 0;
    }
    return -1;
}

int cli_parse_text_json(const char *cmd, const char *s, int *json)
{
    if (s == NULL || strcmp(s, "text") == 0) return 0;
    if (strcmp(s, "json") == 0) {
        *json = 1;
        return 0;
    }
    cli_error("%s: --format must be text or json, not \"%s\"", cmd, s);
    return -1;
}

int cli_option_value(const char *cmd, int argc, char **argv, int *i, const char *name,
                     const char **out)
{
    const char *arg = argv[*i] + 2;
    size_t len = strlen(name);
    if (arg[len] == '=') {
        *out = arg + len + 1;
        return 0;
    }
    if (*i + 1 >= argc) {
        cli_error("%s: --%s needs a value", cmd, name);
        return -1;
    }
    *out = argv[++*i];
    return 0;
}

int cli_parse_options(const char *cmd, int argc, char **argv, const char *const *names, int count,
                      unsigned allowed, const char **v, void (*usage)(FILE *))
{
    int i, o;
    for (o = 0; o < count; o++) v[o] = NULL;
    for (i = 0; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return CLI_EXIT_OK;
        }
    for (i = 0; i < argc; i++) {
        const char *arg = argv[i], *name, *eq;
        size_t len;
        if (strncmp(arg, "--", 2) != 0 || arg[2] == '\0') {
            cli_error("%s: unexpected argument \"%s\" (see pst --help)", cmd, arg);
            return CLI_EXIT_USAGE;
        }
        name = arg + 2;
        eq = strchr(name, '=');
        len = eq != NULL ? (size_t)(eq - name) : strlen(name);
        for (o = 0; o < count; o++)
            if ((allowed & (1u << o)) && strlen(names[o]) == len && strncmp(name, names[o], len) == 0)
                break;
        if (o == count) {
            cli_error("%s: unknown option --%.*s (see pst --help)", cmd, (int)len, name);
            return CLI_EXIT_USAGE;
        }
        if (v[o] != NULL) {
            cli_error("%s: option --%s given twice", cmd, names[o]);
            return CLI_EXIT_USAGE;
        }
        if (eq != NULL) {
            v[o] = eq + 1;
        } else if (i + 1 < argc) {
            v[o] = argv[++i];
        } else {
            cli_error("%s: option --%s needs a value", cmd, names[o]);
            return CLI_EXIT_USAGE;
        }
    }
    return -1;
}

void cli_lines_open(cli_lines *r, FILE *in, const char *name, const char *const *tags)
{
    r->in = in;
    r->name = name;
    r->tags = tags;
    r->lineno = 0;
    r->bytes = 0;
    r->buf[0] = '\0';
}

/* "# pst-KIND vN ...": 0 when the line is no tag or an accepted one, -1 after
 * the message. */
static int check_tag(const cli_lines *r, const char *s)
{
    const char *kind, *v;
    size_t klen;
    int i;
    s++;
    while (*s == ' ' || *s == '\t') s++;
    if (strncmp(s, "pst-", 4) != 0) return 0;
    kind = s;
    klen = strspn(kind + 4, "abcdefghijklmnopqrstuvwxyz_") + 4;
    if (klen == 4 || kind[klen] != ' ' || kind[klen + 1] != 'v') return 0;
    v = kind + klen + 2;
    if (strspn(v, "0123456789") == 0) return 0;
    for (i = 0; r->tags != NULL && r->tags[i] != NULL; i++)
        if (strlen(r->tags[i]) == klen && strncmp(kind, r->tags[i], klen) == 0) break;
    if (r->tags == NULL || r->tags[i] == NULL) {
        char want[128];
        size_t used = 0;
        want[0] = '\0';
        for (i = 0; r->tags != NULL && r->tags[i] != NULL && used < sizeof want; i++)
            used += (size_t)snprintf(want + used, sizeof want - used, "%s%s v1", i ? " or " : "",
                                     r->tags[i]);
        cli_error("%s:%lu: a \"%.*s\" file, not one this command reads%s%s%s", r->name,
                  r->lineno, (int)klen, kind, used ? " (" : "", want, used ? ")" : "");
        return -1;
    }
    if (strncmp(v, "1", 1) != 0 || (v[1] >= '0' && v[1] <= '9')) {
        cli_error("%s:%lu: %.*s version v%.*s is not supported (this pst reads v1)", r->name,
                  r->lineno, (int)klen, kind, (int)strspn(v, "0123456789"), v);
        return -1;
    }
    return 0;
}

/* Read one raw line into r->buf; its length, or -1 (error) / -2 (end of input). */
static long read_raw(cli_lines *r)
{
    long n = 0;
    int c;
    for (;;) { /* bounded: at most CLI_LINE_MAX + 1 bytes */
        c = getc(r->in);
        if (c == EOF) break;
        if (++r->bytes > CLI_FILE_MAX) {
            cli_error("%s: larger than %ld bytes (the limit of a pst input file)", r->name,
                      (long)CLI_FILE_MAX);
            return -1;
        }
        if (c == '\n') {
            r->buf[n] = '\0';
            return n;
        }
        if (c == '\0') {
            cli_error("%s:%lu: line contains a NUL byte", r->name, r->lineno + 1);
            return -1;
        }
        if (n == CLI_LINE_MAX) {
            cli_error("%s:%lu: line longer than %d bytes", r->name, r->lineno + 1, CLI_LINE_MAX);
            return -1;
        }
        r->buf[n++] = (char)c;
    }
    if (ferror(r->in)) {
        cli_error("%s: read error: %s", r->name, strerror(errno != 0 ? errno : EIO));
        return -1;
    }
    r->buf[n] = '\0';
    return n > 0 ? n : -2;
}

int cli_lines_next(cli_lines *r, char **line)
{
    long n;
    char *s;
    errno = 0;
    n = read_raw(r);
    if (n == -2) return 0;
    if (n < 0) return -1;
    r->lineno++;
    s = r->buf;
    if (n > 0 && s[n - 1] == '\r') s[--n] = '\0';
    if (r->lineno == 1 && n >= 3 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
        (unsigned char)s[2] == 0xBF)
        s += 3;
    s = cli_trim(s);
    if (*s == '#' && check_tag(r, s) != 0) return -1;
    *line = s;
    return 1;
}

void cli_lines_close(cli_lines *r) { r->buf[0] = '\0'; }

FILE *cli_open_input(const char *path, const char **name)
{
    FILE *in;
    if (strcmp(path, "-") == 0) {
        *name = "<stdin>";
        return stdin;
    }
    *name = path;
    in = fopen(path, "r");
    if (in == NULL) cli_error("%s: cannot open: %s", path, strerror(errno));
    return in;
}

void cli_close_input(FILE *in)
{
    if (in != NULL && in != stdin) fclose(in);
}

/* A number field: finite, inside [lo, hi] (lo open when lo_open). */
int cli_number_field(const char *name, unsigned long line, const char *field, char *text,
                        double lo, double hi, int lo_open, double *out)
{
    double v;
    int rc;
    text = cli_trim(text);
    if (*text == '\0') {
        cli_error("%s:%lu: %s: missing value", name, line, field);
        return -1;
    }
    rc = cli_parse_double(text, &v);
    if (rc != CLI_NUM_OK) {
        cli_error("%s:%lu: %s: \"%.*s%s\" is not a %s", name, line, field, CLI_CLIP(text),
                  rc == CLI_NUM_NONFINITE ? "finite number" : "number");
        return -1;
    }
    if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
        cli_error("%s:%lu: %s = %.*s%s is outside %c%g, %g]", name, line, field, CLI_CLIP(text),
                  lo_open ? '(' : '[', lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

/* Split s at commas into at most max fields; returns the count (max + 1 when more). */
int cli_split(char *s, char **f, int max)
{
    int n = 0;
    for (;;) {
        char *c = strchr(s, ',');
        if (n == max) return max + 1;
        f[n++] = s;
        if (c == NULL) return n;
        *c = '\0';
        s = c + 1;
    }
}

int cli_header_key(char *text, const char *name, unsigned long line, const char *const *keys, int n,
                   int after_header, char **value)
{
    char *eq, *key, known[160] = "";
    int k;
    text = cli_trim(text + 1);
    if ((eq = strchr(text, '=')) == NULL) return 0;
    *eq = '\0';
    key = cli_trim(text);
    if (*key == '\0' || strspn(key, "abcdefghijklmnopqrstuvwxyz_0123456789") != strlen(key)) {
        *eq = '=';
        return 0; /* a remark that happens to contain '=' */
    }
    *value = cli_trim(eq + 1);
    for (k = 0; k < n && strcmp(key, keys[k]) != 0; k++) {} /* bound: n keys */
    if (k == n) {
        for (k = 0; k < n && k < 8; k++) { /* bound: n <= 8 short key names */
            if (k > 0) strncat(known, ", ", sizeof known - strlen(known) - 1);
            strncat(known, keys[k], sizeof known - strlen(known) - 1);
        }
        cli_error("%s:%lu: unknown header key \"%.*s%s\" (known: %s)", name, line, CLI_CLIP(key), known);
        return -1;
    }
    if (after_header) {
        cli_error("%s:%lu: %s: header keys must come before the column header", name, line, key);
        return -1;
    }
    return 1 + k;
}

void cli_json_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (; *s != '\0'; s++) { /* bound: the string's length */
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(out, "\\%c", c);
        else if (c < 0x20) fprintf(out, "\\u%04x", c);
        else fputc(c, out);
    }
    fputc('"', out);
}

static const char *outputs[CLI_MAX_OUTPUTS];
static unsigned n_outputs;

FILE *cli_output_open(const char *cmd, const char *path)
{
    FILE *out;
    if (n_outputs == CLI_MAX_OUTPUTS) {
        cli_error("%s: %s: too many output files", cmd, path);
        return NULL;
    }
    errno = 0;
    out = fopen(path, "w");
    if (out == NULL) {
        cli_error("%s: %s: cannot write: %s", cmd, path, strerror(errno != 0 ? errno : EIO));
        return NULL;
    }
    outputs[n_outputs++] = path;
    return out;
}

int cli_output_close(const char *cmd, FILE *out, const char *path)
{
    int bad, err;
    errno = 0;
    bad = fflush(out) != 0 || ferror(out);
    err = errno;
    if (fclose(out) != 0 && !bad) {
        bad = 1;
        err = errno;
    }
    if (!bad) return 0;
    cli_error("%s: %s: write error: %s", cmd, path, strerror(err != 0 ? err : EIO));
    (void)remove(path);
    return -1;
}

void cli_outputs_discard(void)
{
    unsigned i;
    for (i = 0; i < n_outputs; i++) (void)remove(outputs[i]);
    n_outputs = 0;
}
