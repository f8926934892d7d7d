/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_knee.c - `pst knee ...`: the reduced TKA knee (pst_knee.h) of the
 * anchor knee's ligaments on a chosen implant design, as CSV or JSON, with
 * SVG pictures of the laxity curves and ligament recruitment:
 *   laxity      the knee laxity metric set (pst_knee_laxity_eval)
 *   conformity  sagittal and coronal conformity ratios, 0..120 degrees
 *   passive     passive flexion 0..120 degrees (pst_knee_passive_eval)
 *   recruitment structure forces over flexion under the protocol's compression
 *   gaps        gaps, VV laxity and forces at 0 and 90 degrees (pst_knee_balance_eval)
 *   whatif      the Table 6.2 realignments (pst_knee_whatif_eval)
 *   adl         AP range of the condylar low points in daily activities
 *   plan        a balancing plan (cmd_knee_plan.c)
 * Tables and the shared options are in knee_table.c. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cmd_knee.h"
#include "knee_svg.h"
#include "knee_table.h"
#include "output.h"
#include "pst.h"

static pst_knee knee; /* 13 kB: not on the stack */

void knee_usage(FILE *out)
{
    fprintf(out,
            "  knee laxity the knee laxity metric set (docs/knee.md): VV -5..5 N*m in 1 N*m\n"
            "              steps at 0, 30, 60, 90 deg and AP -50..50 N in 10 N steps at\n"
            "              0, 30, 60 deg, under %g N of compression, the other loads zero\n"
            "              [--design anchor|mc|lc] [--side right|left] [--realign KIND\n"
            "              --amount X] [--format csv|json] [--svg FILE: the curves]\n"
            "              CSV: test,flexion_deg,load,value,status  (77 rows; test vv: load\n"
            "              N*m, value deg varus +; test ap: load N, value mm anterior +;\n"
            "              status ok|unreached: the last iterate when unreached)\n"
            "  knee conformity  sagittal and coronal conformity ratios (femoral / insert\n"
            "              radius) per compartment at 0..120 deg  [--design] [--format]\n"
            "  knee passive  passive flexion 0..120 deg in 1 deg steps under %g N:\n"
            "              coordinates and the condylar low points' AP positions\n"
            "              [--design] [--side] [--realign --amount] [--format]\n"
            "  knee recruitment  ligament structure forces at 0..120 deg (10 deg steps)\n"
            "              under %g N  [--design] [--side] [--realign --amount] [--format]\n"
            "              [--svg FILE: recruitment curves]\n"
            "  knee gaps   medial and lateral gaps under %g N of distraction, VV laxity,\n"
            "              structure and contact forces at 0 and 90 deg\n"
            "              [--design] [--side] [--realign none|medial|lateral|bicondylar\n"
            "              --amount DEG_OR_MM] [--format]\n"
            "  knee whatif the realignments (medial, lateral, bicondylar slack) from 4\n"
            "              down in 0.5 steps until the knee does not dislocate, each with\n"
            "              its gaps rows  [--design] [--side] [--format]\n"
            "  knee adl    AP range of the condylar low points over a cycle of gait,\n"
            "              stair descent and sit-to-stand (cited approximations,\n"
            "              tables/knee_adl/)  [--activity gait|stair_descent|sit_to_stand|all]\n"
            "              [--design] [--side] [--realign --amount] [--format]\n",
            (double)PST_KNEE_LAXITY_COMPRESSION, (double)PST_KNEE_PASSIVE_COMPRESSION,
            (double)PST_KNEE_LAXITY_COMPRESSION, (double)PST_KNEE_GAP_DISTRACTION);
    knee_calibrate_usage(out);
    knee_predict_usage(out);
    knee_plan_usage(out);
    knee_diagnose_usage(out);
}

static void usage_stdout(FILE *out) { knee_usage(out); }

/* ------------------------------------------------------------- laxity ---- */

static int laxity_svg(const char *path, const kopts *o, const pst_knee_laxity *lx)
{
    static ksvg_panel vv, ap;
    static const char *const fl[4] = {"0 deg", "30 deg", "60 deg", "90 deg"};
    char caption[160];
    FILE *f;
    int i, k;
    memset(&vv, 0, sizeof vv);
    memset(&ap, 0, sizeof ap);
    vv.title = "VV laxity (200 N compression)";
    vv.xlabel = "VV torque, N*m (varus +)";
    vv.ylabel = "VV angle, deg (varus +)";
    ap.title = "AP laxity (200 N compression)";
    ap.xlabel = "AP force, N (anterior +)";
    ap.ylabel = "AP translation, mm";
    vv.n = ap.n = PST_KNEE_LAXITY_STEPS;
    vv.nseries = PST_KNEE_VV_FLEXIONS;
    ap.nseries = PST_KNEE_AP_FLEXIONS;
    for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++) {
        vv.x[i] = i - 5;
        ap.x[i] = 10.0 * (i - 5);
        for (k = 0; k < PST_KNEE_VV_FLEXIONS; k++) vv.y[k][i] = (double)lx->vv_deg[k][i];
        for (k = 0; k < PST_KNEE_AP_FLEXIONS; k++) ap.y[k][i] = (double)lx->ap_mm[k][i];
    }
    for (k = 0; k < 4; k++) vv.names[k] = ap.names[k] = fl[k];
    snprintf(caption, sizeof caption, "pst knee laxity: design %s, %s knee, realignment %s %g; docs/knee.md",
             kdesign_name(o->design), cli_side_name(o->side), krealign_name(o->realign), o->amount);
    if ((f = ksvg_open(path, 980, 420, caption)) == NULL) {
        cli_error("knee laxity: cannot write %s", path);
        return -1;
    }
    ksvg_panel_draw(f, &vv, 70, 40, 330, 300);
    ksvg_panel_draw(f, &ap, 560, 40, 330, 300);
    return ksvg_close(f);
}

static void laxity_row(FILE *out, cli_format format, int first, const char *test, int flexion, double load,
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

static void write_laxity(FILE *out, const kopts *o, const pst_knee_laxity *lx)
{
    int f, i;
    if (o->format == CLI_CSV)
        fputs("test,flexion_deg,load,value,status\n", out);
    else
        fprintf(out, "{\n  \"side\": \"%s\",\n  \"design\": \"%s\",\n  \"compression_N\": %g,\n  \"failed\": %d,\n"
                     "  \"metrics\": [\n",
                cli_side_name(o->side), kdesign_name(o->design), (double)PST_KNEE_LAXITY_COMPRESSION, lx->failed);
    for (f = 0; f < PST_KNEE_VV_FLEXIONS; f++)
        for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++)
            laxity_row(out, o->format, f == 0 && i == 0, "vv", 30 * f, (double)(i - 5), lx->vv_deg[f][i],
                       lx->ok[f][i]);
    for (f = 0; f < PST_KNEE_AP_FLEXIONS; f++)
        for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++)
            laxity_row(out, o->format, 0, "ap", 30 * f, 10.0 * (i - 5), lx->ap_mm[f][i],
                       lx->ok[PST_KNEE_VV_FLEXIONS + f][i]);
    if (o->format == CLI_JSON) fputs("\n  ]\n}\n", out);
}

static int knee_laxity(int argc, char **argv)
{
    pst_knee_laxity lx;
    kopts o;
    int rc = kparse("knee laxity", argc, argv, KO_DESIGN | KO_SIDE | KO_FORMAT | KO_SVG | KO_REALIGN, &o,
                    usage_stdout);
    if (rc >= 0) return rc;
    if ((rc = kbuild("knee laxity", &o, &knee)) != CLI_EXIT_OK) return rc;
    rc = pst_knee_laxity_eval(&knee, &lx);
    if (rc != PST_OK && rc != PST_E_UNREACHED) {
        cli_error("knee laxity: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if (lx.failed > 0) fprintf(stderr, "pst: knee laxity: %d of 77 solves did not converge\n", lx.failed);
    if (o.svg != NULL && laxity_svg(o.svg, &o, &lx) != 0) return CLI_EXIT_DATA;
    write_laxity(stdout, &o, &lx);
    return CLI_EXIT_OK;
}

/* --------------------------------------------------------- conformity ---- */

static int knee_conformity(int argc, char **argv)
{
    static const char *const cols[] = {"flexion_deg", "compartment", "sagittal", "coronal"};
    pst_knee_implant im;
    kopts o;
    ktab t;
    int f, c, rc = kparse("knee conformity", argc, argv, KO_DESIGN | KO_FORMAT, &o, usage_stdout);
    if (rc >= 0) return rc;
    if ((rc = pst_knee_design(o.design, &im)) != PST_OK) {
        cli_error("knee conformity: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    ktab_begin(&t, stdout, &o, "knee conformity", cols, 4);
    for (f = 0; f <= 120; f += 10) {
        pst_real sag[2], cor[2];
        if ((rc = pst_knee_conformity(&im, (pst_real)f, sag, cor)) != PST_OK) {
            cli_error("knee conformity: %s", pst_strerror(rc));
            return CLI_EXIT_DATA;
        }
        for (c = 0; c < 2; c++) {
            ktab_int(&t, f);
            ktab_text(&t, c == 0 ? "medial" : "lateral");
            ktab_real(&t, sag[c]);
            ktab_real(&t, cor[c]);
        }
    }
    ktab_end(&t);
    return CLI_EXIT_OK;
}

/* ------------------------------------------------------------ passive ---- */

static int knee_passive(int argc, char **argv)
{
    static const char *const cols[] = {"flexion_deg", "vv_deg", "ie_deg", "ap_mm", "si_mm", "ml_mm",
                                       "low_ap_medial_mm", "low_ap_lateral_mm", "status"};
    static pst_knee_passive p;
    kopts o;
    ktab t;
    int i, rc = kparse("knee passive", argc, argv, KO_DESIGN | KO_SIDE | KO_FORMAT | KO_REALIGN, &o, usage_stdout);
    if (rc >= 0) return rc;
    if ((rc = kbuild("knee passive", &o, &knee)) != CLI_EXIT_OK) return rc;
    rc = pst_knee_passive_eval(&knee, &p);
    if (rc != PST_OK && rc != PST_E_UNREACHED) {
        cli_error("knee passive: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if (p.failed > 0) fprintf(stderr, "pst: knee passive: %d of 121 solves did not converge\n", p.failed);
    ktab_begin(&t, stdout, &o, "knee passive", cols, 9);
    for (i = 0; i < PST_KNEE_PASSIVE_STEPS; i++) {
        ktab_int(&t, i);
        ktab_real(&t, p.vv[i]);
        ktab_real(&t, p.ie[i]);
        ktab_real(&t, p.ap[i]);
        ktab_real(&t, p.si[i]);
        ktab_real(&t, p.ml[i]);
        ktab_real(&t, p.low_ap[i][0]);
        ktab_real(&t, p.low_ap[i][1]);
        ktab_text(&t, p.ok[i] ? "ok" : "unreached");
    }
    ktab_end(&t);
    return CLI_EXIT_OK;
}

int cmd_knee(int argc, char **argv)
{
    static const struct { const char *name; int (*run)(int, char **); } sub[] = {
        {"laxity", knee_laxity},   {"conformity", knee_conformity}, {"passive", knee_passive},
        {"recruitment", knee_recruitment}, {"gaps", knee_gaps},   {"whatif", knee_whatif},
        {"adl", knee_adl}, {"calibrate", knee_calibrate}, {"predict", knee_predict},
        {"plan", knee_plan}, {"simulate", knee_simulate}, {"diagnose", knee_diagnose}};
    size_t i;
    for (i = 0; argc >= 1 && i < sizeof sub / sizeof sub[0]; i++)
        if (strcmp(argv[0], sub[i].name) == 0) return sub[i].run(argc - 1, argv + 1);
    if (argc >= 1 && (strcmp(argv[0], "--help") == 0 || strcmp(argv[0], "-h") == 0)) {
        knee_usage(stdout);
        return CLI_EXIT_OK;
    }
    cli_error("knee: expected a subcommand: laxity, conformity, passive, recruitment, gaps, whatif, adl, "
              "calibrate, predict, plan, simulate, diagnose (pst knee --help)");
    return CLI_EXIT_USAGE;
}
