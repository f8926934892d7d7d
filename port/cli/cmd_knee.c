/* cmd_knee.c - `pst knee laxity`: the knee laxity metric set of the anchor
 * knee (pst_knee_laxity_eval), as CSV or JSON. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cmd_knee.h"
#include "output.h"
#include "pst.h"

static pst_knee knee; /* 13 kB: not on the stack */

void knee_usage(FILE *out)
{
    fprintf(out,
            "  knee laxity the knee laxity metric set of the anchor TKA knee (OpenSim-JAM DM;\n"
            "              docs/knee.md): VV -5..5 N*m in 1 N*m steps at 0, 30, 60, 90 deg\n"
            "              and AP -50..50 N in 10 N steps at 0, 30, 60 deg, under %g N of\n"
            "              compression, the other loads zero\n"
            "              [--side right|left] [--format csv|json]\n"
            "              CSV: test,flexion_deg,load,value,status  (77 rows; test vv: load\n"
            "              N*m, value deg varus +; test ap: load N, value mm anterior +;\n"
            "              status ok|unreached: the last iterate when unreached)\n",
            (double)PST_KNEE_LAXITY_COMPRESSION);
    knee_calibrate_usage(out);
}

static void usage_stdout(FILE *out) { knee_usage(out); }

static void row(FILE *out, cli_format format, int first, const char *test, int flexion, double load,
                pst_real value, int ok)
{
    char v[OUT_REAL_CHARS];
    out_shortest(v, value);
    if (format == CLI_CSV)
        fprintf(out, "%s,%d,%g,%s,%s\n", test, flexion, load, v, ok ? "ok" : "unreached");
    else
        fprintf(out, "%s    {\"test\": \"%s\", \"flexion_deg\": %d, \"load\": %g, \"value\": %s, \"status\": \"%s\"}",
                first ? "" : ",\n", test, flexion, load, v, ok ? "ok" : "unreached");
}

static void write_laxity(FILE *out, cli_format format, pst_side side, const pst_knee_laxity *lx)
{
    int f, i;
    if (format == CLI_CSV)
        fputs("test,flexion_deg,load,value,status\n", out);
    else
        fprintf(out, "{\n  \"side\": \"%s\",\n  \"compression_N\": %g,\n  \"failed\": %d,\n  \"metrics\": [\n",
                cli_side_name(side), (double)PST_KNEE_LAXITY_COMPRESSION, lx->failed);
    for (f = 0; f < PST_KNEE_VV_FLEXIONS; f++)
        for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++)
            row(out, format, f == 0 && i == 0, "vv", 30 * f, (double)(i - 5), lx->vv_deg[f][i], lx->ok[f][i]);
    for (f = 0; f < PST_KNEE_AP_FLEXIONS; f++)
        for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++)
            row(out, format, 0, "ap", 30 * f, 10.0 * (i - 5), lx->ap_mm[f][i],
                lx->ok[PST_KNEE_VV_FLEXIONS + f][i]);
    if (format == CLI_JSON) fputs("\n  ]\n}\n", out);
}

static int knee_laxity(int argc, char **argv)
{
    static const char *const names[] = {"side", "format"};
    const char *v[2];
    pst_side side = PST_SIDE_RIGHT;
    cli_format format = CLI_CSV;
    pst_knee_laxity lx;
    int rc = cli_parse_options("knee laxity", argc, argv, names, 2, 3u, v, usage_stdout);
    if (rc >= 0) return rc;
    if (v[0] != NULL && cli_parse_side(v[0], &side) != 0) {
        cli_error("knee laxity: --side must be right or left, not '%s'", v[0]);
        return CLI_EXIT_USAGE;
    }
    if (v[1] != NULL && cli_parse_format(v[1], &format) != 0) {
        cli_error("knee laxity: --format must be csv or json, not '%s'", v[1]);
        return CLI_EXIT_USAGE;
    }
    if ((rc = pst_knee_anchor(&knee)) == PST_OK && side != PST_SIDE_RIGHT) rc = pst_knee_mirror(&knee);
    if (rc == PST_OK) rc = pst_knee_laxity_eval(&knee, &lx);
    if (rc != PST_OK && rc != PST_E_UNREACHED) {
        cli_error("knee laxity: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if (lx.failed > 0) fprintf(stderr, "pst: knee laxity: %d of 77 solves did not converge\n", lx.failed);
    write_laxity(stdout, format, side, &lx);
    return CLI_EXIT_OK;
}

int cmd_knee(int argc, char **argv)
{
    if (argc >= 1 && strcmp(argv[0], "laxity") == 0) return knee_laxity(argc - 1, argv + 1);
    if (argc >= 1 && strcmp(argv[0], "calibrate") == 0) return knee_calibrate(argc - 1, argv + 1);
    if (argc >= 1 && (strcmp(argv[0], "--help") == 0 || strcmp(argv[0], "-h") == 0)) {
        knee_usage(stdout);
        return CLI_EXIT_OK;
    }
    cli_error("knee: expected a subcommand: laxity or calibrate (pst knee --help)");
    return CLI_EXIT_USAGE;
}
