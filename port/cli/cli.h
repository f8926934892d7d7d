/* SPDX-License-Identifier: BSD-3-Clause */
/* cli.h - small helpers shared by the pst command-line tool: error reporting,
 * strict number parsing and the names of sides, dofs and formats. */
#ifndef PST_CLI_CLI_H
#define PST_CLI_CLI_H

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "pst.h"
#include "strnum.h"

/* The rotation range the laxity solver searches, degrees in the dof's
 * direction (pst_laxity.h): from CLI_LAXITY_MIN_DEG (negative: the capsule,
 * tense at neutral, holds the joint on the other side of neutral) to
 * PST_LAXITY_MAX_DEG. */
#ifdef PST_LAXITY_NEG_DEG
#define CLI_LAXITY_MIN_DEG (-(PST_LAXITY_NEG_DEG))
#else
#define CLI_LAXITY_MIN_DEG 0
#endif

/* Exit statuses: 1 data / computation error, 2 usage error. */
#define CLI_EXIT_OK 0
#define CLI_EXIT_DATA 1
#define CLI_EXIT_USAGE 2

#if defined(__GNUC__) || defined(__clang__)
#define CLI_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define CLI_PRINTF(a, b)
#endif

/* Print "pst: <message>\n" to stderr. */
void cli_error(const char *fmt, ...) CLI_PRINTF(1, 2);

/* Strict decimal number (strnum_double of the study library, strnum.h): the
 * whole string is consumed by strtod, no leading or trailing blanks, no
 * hexadecimal. Returns CLI_NUM_OK, CLI_NUM_BAD (not a number) or
 * CLI_NUM_NONFINITE (nan, inf, or overflows a double). */
#define CLI_NUM_OK STRNUM_OK
#define CLI_NUM_BAD STRNUM_BAD
#define CLI_NUM_NONFINITE STRNUM_NONFINITE
int cli_parse_double(const char *s, double *out);

/* Unsigned decimal integer, digits only, <= max (strnum_uint). Returns 0 or -1. */
int cli_parse_uint(const char *s, uint64_t max, uint64_t *out);

/* Trim blanks (space, tab) at both ends, in place; returns the start. */
char *cli_trim(char *s);

/* Names: 0 on success, -1 when the name is unknown. */
int cli_parse_side(const char *s, pst_side *side);
int cli_parse_dof(const char *s, pst_dof *dof);
const char *cli_side_name(pst_side side);

typedef enum cli_format { CLI_CSV = 0, CLI_JSON = 1 } cli_format;
int cli_parse_format(const char *s, cli_format *format);

/* --format text|json of the report commands: *json = 1 for json, unchanged for
 * text or s NULL. 0, or -1 with "pst: CMD: --format must be text or json, ...". */
int cli_parse_text_json(const char *cmd, const char *s, int *json);

/* The value of option --NAME at argv[*i] (which starts "--NAME"): after '='
 * in the same argument, or the next argument (*i advances). 0, or -1 with
 * "pst: CMD: --NAME needs a value". */
int cli_option_value(const char *cmd, int argc, char **argv, int *i, const char *name,
                     const char **out);

/* "--name value" / "--name=value" options of one command. names[0..count)
 * are the option names (count <= 32), allowed a bit mask of those the command
 * takes; v[o] receives the value of names[o] or NULL. --help / -h anywhere
 * prints usage(stdout) and returns CLI_EXIT_OK. An argument that is not an
 * option, an unknown or repeated option, or a missing value is reported as
 * "pst: CMD: ..." and returns CLI_EXIT_USAGE. -1 when the command should run. */
int cli_parse_options(const char *cmd, int argc, char **argv, const char *const *names, int count,
                      unsigned allowed, const char **v, void (*usage)(FILE *));

/* s as a JSON string literal, quotes included. */
void cli_json_string(FILE *out, const char *s);

/* A number field of a data file: finite, inside [lo, hi] (lo open when
 * lo_open); 0 with *out set, or -1 after "NAME:LINE: FIELD: ...". text is
 * trimmed in place. */
int cli_number_field(const char *name, unsigned long line, const char *field, char *text, double lo,
                     double hi, int lo_open, double *out);

/* Split s at commas into at most max fields (s is cut in place); returns the
 * count, max + 1 when there are more. */
int cli_split(char *s, char **f, int max);

/* A "# key=value" header line of a data file (text at its '#'), the keys
 * keys[0..n) (n <= 8). 0 for a comment: no '=', or what precedes it is not a
 * lowercase name (a remark that happens to hold '='; the line is left as it
 * was). 1 + k for keys[k], *value its trimmed value (the line is cut in
 * place). -1 after "NAME:LINE: unknown header key ... (known: ...)" or, when
 * after_header, "NAME:LINE: KEY: header keys must come before the column
 * header". Keys given twice are the caller's to refuse. */
int cli_header_key(char *text, const char *name, unsigned long line, const char *const *keys, int n,
                   int after_header, char **value);

/* Line reader shared by every file reader of the CLI (params, implant,
 * measured data, laxity):
 *   - at most CLI_LINE_MAX bytes per line (without its line end) and
 *     CLI_FILE_MAX bytes per file: beyond either, "NAME:LINE: line longer
 *     than ..." / "NAME: larger than ..." and -1 (the reader holds one line in
 *     a fixed buffer: no allocation, so no out-of-memory case);
 *   - each line without its LF / CRLF, a UTF-8 byte-order mark dropped from
 *     the first, blanks trimmed; a NUL byte is an error;
 *   - a read error is an error ("NAME: read error: ..."), never the end of
 *     the file;
 *   - a comment "# pst-KIND vN" is a format tag: KIND must be one of the
 *     reader's kinds (tags, NULL-terminated; NULL accepts none) and N 1,
 *     otherwise "NAME:LINE: ... not a ... file" and -1.
 * cli_lines_next returns 1 with *line set, 0 at the end of the input, -1 after
 * reporting the error. lineno is the number of the line returned last. */
#define CLI_LINE_MAX 4096
#define CLI_FILE_MAX (4L * 1024L * 1024L)
typedef struct cli_lines {
    FILE *in;
    const char *name;
    const char *const *tags;
    unsigned long lineno;
    long bytes;
    char buf[CLI_LINE_MAX + 1];
} cli_lines;
void cli_lines_open(cli_lines *r, FILE *in, const char *name, const char *const *tags);
int cli_lines_next(cli_lines *r, char **line);
void cli_lines_close(cli_lines *r);

/* Open a file to read: "-" is standard input (*name becomes "<stdin>"),
 * otherwise *name = path. NULL after "pst: PATH: cannot open: ...".
 * cli_close_input closes it unless it is stdin. */
FILE *cli_open_input(const char *path, const char **name);
void cli_close_input(FILE *in);

/* Output files (-o, --svg, --dump): a failed command leaves none behind.
 * cli_output_open creates path for writing and records it (NULL with
 * "pst: CMD: PATH: cannot write: ..."); cli_output_close checks the stream's
 * error flag and the close, 0 or -1 with "pst: CMD: PATH: write error: ..." and
 * the file removed; cli_outputs_discard removes every file recorded (main calls
 * it when the command fails after writing one, e.g. on a write error on
 * stdout). At most CLI_MAX_OUTPUTS recorded per run; path must outlive it. */
#define CLI_MAX_OUTPUTS 4
FILE *cli_output_open(const char *cmd, const char *path);
int cli_output_close(const char *cmd, FILE *out, const char *path);
void cli_outputs_discard(void);

/* A value echoed in a message, clipped: use "%.*s%s" with CLI_CLIP(s); at
 * most CLI_CLIP_MAX characters, then "..." when s was longer. */
#define CLI_CLIP_MAX 60
#define CLI_CLIP(s) CLI_CLIP_MAX, (s), (strlen(s) > (size_t)CLI_CLIP_MAX ? "..." : "")

#endif /* PST_CLI_CLI_H */
