/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_knee_plan.c - `pst knee plan`: the balancing plan (pst_knee_plan.h) of
 * the anchor knee's ligaments, or of those calibrated to a measured-knee file,
 * on a chosen design: the ranked adjustments with their objective terms,
 * gaps, VV laxity, ligament forces and ADL AP range, as text, CSV or JSON,
 * and an SVG of the top plans' gaps and terms. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cmd_knee.h"
#include "knee_measured.h"
#include "knee_svg.h"
#include "knee_table.h"
#include "pst.h"

static pst_knee knee;                  /* 13 kB: not on the stack */
static pst_knee_plan_work work;
static pst_knee_plan_result plan;
static kmsr_data measured;
static pst_knee_bundle bundles[PST_KNEE_ANCHOR_BUNDLES];
static pst_knee_calib_work cwork;
static pst_knee_calib_result fit;

enum { PO_DESIGN, PO_SIDE, PO_REALIGN, PO_AMOUNT, PO_FORMAT, PO_SVG, PO_MEASURED, PO_WINDOW, PO_RELEASE,
       PO_LEVELS, PO_ADL, PO_ACTIVITY, PO_COUNT };

void knee_plan_usage(FILE *out)
{
    fputs("  knee plan   a balancing plan: rank a grid of femoral-component VV and IE\n"
          "              rotation, AP and SI position, insert thickness and a graded\n"
          "              release by J = ml_0^2 + ml_90^2 + ef^2 + w_vv (VV laxity outside\n"
          "              its window)^2 + 0.01 change (docs/knee.md \"A balancing plan\");\n"
          "              the top 5 evaluated in full (gaps, VV laxity, ligament forces),\n"
          "              the first --adl of them with an ADL cycle's AP range\n"
          "              [--design] [--side] [--realign --amount: the component as placed]\n"
          "              [--measured FILE: the ligaments calibrated to a pst-knee-measured\n"
          "              file first, as pst knee calibrate] [--vv-window LO,HI deg, default\n"
          "              0.5,5] [--levels VV,IE,AP,SI,INSERT odd counts, default 5,5,3,3,1;\n"
          "              1 deg or 1 mm apart] [--release STRUCTURE:GRADES, default\n"
          "              mcl_superficial:1 (none)] [--adl 0..5, default 3]\n"
          "              [--activity gait|stair_descent|sit_to_stand] [--format text|csv|json]\n"
          "              [--svg FILE]\n", out);
}

static int pfail(const char *what, int rc)
{
    cli_error("knee plan: %s: %s", what, pst_strerror(rc));
    return CLI_EXIT_DATA;
}

static int lookup(const char *s, const char *(*name)(int), int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (strcmp(s, name(i)) == 0) return i;
    return -1;
}

static const char *activity_name(int a)
{
    static const char *const n[PST_KNEE_ADLS] = {"gait", "stair_descent", "sit_to_stand"};
    return a >= 0 && a < PST_KNEE_ADLS ? n[a] : "?";
}

/* --levels A,B,C,D,E and --vv-window LO,HI */
static int parse_list(const char *opt, const char *v, double *out, int n)
{
    char buf[128], *f[8];
    int i;
    if (strlen(v) >= sizeof buf) return -1;
    strcpy(buf, v);
    if (cli_split(buf, f, 8) != n) return -1;
    for (i = 0; i < n; i++)
        if (cli_parse_double(cli_trim(f[i]), &out[i]) != CLI_NUM_OK) return -1;
    (void)opt;
    return 0;
}

static int parse_release(const char *v, pst_knee_plan_options *po)
{
    char buf[64], *colon;
    uint64_t g;
    if (strlen(v) >= sizeof buf) return -1;
    strcpy(buf, v);
    if ((colon = strchr(buf, ':')) == NULL) return -1;
    *colon = '\0';
    if ((po->release_structure = lookup(buf, kstructure_name, PST_KNEE_STRUCTURES)) < 0) return -1;
    if (cli_parse_uint(colon + 1, PST_KNEE_PLAN_LEVELS_MAX, &g) != 0 || g < 1) return -1;
    po->levels[PST_KNEE_PLAN_RELEASE] = (int)g;
    return 0;
}

static int parse_plan_options(const char *const *v, pst_knee_plan_options *po)
{
    double d[5];
    uint64_t n;
    int k;
    if (pst_knee_plan_defaults(po) != PST_OK) return -1;
    if (v[PO_WINDOW] != NULL) {
        if (parse_list("vv-window", v[PO_WINDOW], d, 2) != 0) {
            cli_error("knee plan: --vv-window must be LO,HI (degrees), not '%s'", v[PO_WINDOW]);
            return -1;
        }
        po->vv_window[0] = (pst_real)d[0];
        po->vv_window[1] = (pst_real)d[1];
    }
    if (v[PO_LEVELS] != NULL) {
        if (parse_list("levels", v[PO_LEVELS], d, 5) != 0) {
            cli_error("knee plan: --levels must be five counts VV,IE,AP,SI,INSERT, not '%s'", v[PO_LEVELS]);
            return -1;
        }
        for (k = 0; k < 5; k++) {
            if (d[k] != (double)(int)d[k] || d[k] < 1 || d[k] > PST_KNEE_PLAN_LEVELS_MAX || (int)d[k] % 2 == 0) {
                cli_error("knee plan: --levels: each count odd in 1..%d, not '%s'", PST_KNEE_PLAN_LEVELS_MAX,
                          v[PO_LEVELS]);
                return -1;
            }
            po->levels[k] = (int)d[k];
        }
    }
    if (v[PO_RELEASE] != NULL && parse_release(v[PO_RELEASE], po) != 0) {
        cli_error("knee plan: --release must be STRUCTURE:GRADES (e.g. mcl_superficial:4, grades 1..%d), not '%s'",
                  PST_KNEE_PLAN_LEVELS_MAX, v[PO_RELEASE]);
        return -1;
    }
    if (v[PO_ADL] != NULL) {
        if (cli_parse_uint(v[PO_ADL], PST_KNEE_PLAN_TOP, &n) != 0) {
            cli_error("knee plan: --adl must be 0..%d, not '%s'", PST_KNEE_PLAN_TOP, v[PO_ADL]);
            return -1;
        }
        po->n_adl = (int)n;
    }
    if (v[PO_ACTIVITY] != NULL && (po->adl_activity = lookup(v[PO_ACTIVITY], activity_name, PST_KNEE_ADLS)) < 0) {
        cli_error("knee plan: --activity must be gait|stair_descent|sit_to_stand, not '%s'", v[PO_ACTIVITY]);
        return -1;
    }
    return 0;
}

static int parse_knee_options(const char *const *v, kopts *o)
{
    memset(o, 0, sizeof *o);
    o->side = PST_SIDE_RIGHT;
    if (v[PO_DESIGN] != NULL && (o->design = lookup(v[PO_DESIGN], kdesign_name, PST_KNEE_DESIGNS)) < 0) {
        cli_error("knee plan: --design must be anchor|mc|lc, not '%s'", v[PO_DESIGN]);
        return -1;
    }
    if (v[PO_SIDE] != NULL && cli_parse_side(v[PO_SIDE], &o->side) != 0) {
        cli_error("knee plan: --side must be right or left, not '%s'", v[PO_SIDE]);
        return -1;
    }
    if (v[PO_REALIGN] != NULL && (o->realign = lookup(v[PO_REALIGN], krealign_name, PST_KNEE_REALIGNMENTS)) < 0) {
        cli_error("knee plan: --realign must be none|medial|lateral|bicondylar, not '%s'", v[PO_REALIGN]);
        return -1;
    }
    if (v[PO_AMOUNT] != NULL && (cli_parse_double(v[PO_AMOUNT], &o->amount) != 0 || !(o->amount >= 0) ||
                                 o->amount > 10)) {
        cli_error("knee plan: --amount must be a number in [0, 10] (degrees or mm), not '%s'", v[PO_AMOUNT]);
        return -1;
    }
    if ((v[PO_AMOUNT] != NULL) != (o->realign != PST_KNEE_REALIGN_NONE)) {
        cli_error("knee plan: --realign medial|lateral|bicondylar and --amount go together");
        return -1;
    }
    if (v[PO_SVG] != NULL && v[PO_SVG][0] == '\0') {
        cli_error("knee plan: --svg needs a file name");
        return -1;
    }
    return 0;
}

/* The knee calibrated to the measured file (its side), on the design, realigned. */
static int build_calibrated(const char *path, kopts *o)
{
    pst_knee_implant im;
    unsigned i, bad = 0;
    int rc;
    if (kmsr_read_file(path, &measured) != 0) return CLI_EXIT_DATA;
    o->side = (pst_side)measured.side;
    if ((rc = kbuild("knee plan", o, &knee)) != CLI_EXIT_OK) return rc; /* the design, mirrored */
    im = knee.implant;
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++) {
        if ((rc = pst_knee_anchor_bundle(i, &bundles[i])) != PST_OK) return pfail("anchor", rc);
        if (knee.side < 0) bundles[i].femur[2] = -bundles[i].femur[2], bundles[i].tibia[2] = -bundles[i].tibia[2];
    }
    rc = pst_knee_calibrate(bundles, PST_KNEE_ANCHOR_BUNDLES, &im, knee.side, measured.row, measured.n, NULL, &cwork,
                            &fit, &bad);
    if (rc != PST_OK) {
        if (bad < measured.n) cli_error("%s:%lu: knee plan: calibrate: %s", path, measured.line[bad], pst_strerror(rc));
        else cli_error("%s: knee plan: calibrate: %s", path, pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if ((rc = pst_knee_calib_apply(bundles, PST_KNEE_ANCHOR_BUNDLES, &fit, bundles)) != PST_OK)
        return pfail("calibrated bundles", rc);
    if ((rc = pst_knee_init(&knee, knee.side)) != PST_OK) return pfail("knee", rc);
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++)
        if ((rc = pst_knee_add_bundle(&knee, &bundles[i])) != PST_OK) return pfail("calibrated bundle", rc);
    if ((rc = pst_knee_set_implant(&knee, &im)) != PST_OK) return pfail("implant", rc);
    if ((rc = pst_knee_realign(&knee, o->realign, (pst_real)o->amount)) != PST_OK) return pfail("realign", rc);
    return CLI_EXIT_OK;
}

/* ------------------------------------------------------------ output ---- */

static const pst_knee_plan_detail *row_of(int r) { return r == 0 ? &plan.baseline : &plan.top[r - 1]; }

static void print_adjust(FILE *out, const pst_knee_plan_adjust *a)
{
    int any = 0;
    if (a->vv_deg != 0) any = fprintf(out, " %s %g deg;", a->vv_deg > 0 ? "varus" : "valgus", (double)(a->vv_deg > 0 ? a->vv_deg : -a->vv_deg));
    if (a->ie_deg != 0) any = fprintf(out, " %s rotation %g deg;", a->ie_deg > 0 ? "external" : "internal", (double)(a->ie_deg > 0 ? a->ie_deg : -a->ie_deg));
    if (a->ap_mm != 0) any = fprintf(out, " %s %g mm;", a->ap_mm > 0 ? "anterior" : "posterior", (double)(a->ap_mm > 0 ? a->ap_mm : -a->ap_mm));
    if (a->si_mm != 0) any = fprintf(out, " %s %g mm;", a->si_mm > 0 ? "superior (more distal resection)" : "inferior (less distal resection)", (double)(a->si_mm > 0 ? a->si_mm : -a->si_mm));
    if (a->insert_mm != 0) any = fprintf(out, " insert %+g mm;", (double)a->insert_mm);
    if (a->release_grade > 0) any = fprintf(out, " release %s grade %d;", kstructure_name(a->release_structure), a->release_grade);
    fputs(any ? "\n" : " no change\n", out);
}

static void print_text(FILE *out, const kopts *o, const pst_knee_plan_options *po)
{
    int r, f, s;
    fprintf(out, "knee plan: %s knee, design %s, realignment %s %g; %u candidates (%u not converged), objective J =\n"
                 "  ml_0^2 + ml_90^2 + ef^2 + %g (VV laxity outside [%g, %g] deg)^2 + %g change (mm^2)\n",
            cli_side_name(o->side), kdesign_name(o->design), krealign_name(o->realign), o->amount, plan.n_candidates,
            plan.n_unconverged, (double)po->w_vv, (double)po->vv_window[0], (double)po->vv_window[1],
            (double)po->w_change);
    for (r = 0; r <= plan.n_top; r++) {
        const pst_knee_plan_detail *d = row_of(r);
        if (r == 0) fputs("\nas is:", out);
        else fprintf(out, "\nplan %d (candidate %d):", r, d->index);
        print_adjust(out, &d->adjust);
        fprintf(out, "  J %.4f mm^2: ml_0 %+.3f mm, ml_90 %+.3f mm, ef %+.3f mm, VV outside %.2f / %.2f deg, change %g\n",
                (double)d->terms.objective, (double)d->terms.ml_0, (double)d->terms.ml_90, (double)d->terms.ef,
                (double)d->terms.vv_0, (double)d->terms.vv_90, (double)d->terms.change);
        for (f = 0; f < 2; f++) {
            fprintf(out, "  %2d deg: gaps medial %.3f lateral %.3f mm, VV laxity %.2f deg; forces N:", 90 * f,
                    (double)d->balance.gap[f][0], (double)d->balance.gap[f][1], (double)d->vv_laxity[f]);
            for (s = 0; s < PST_KNEE_STRUCTURES; s++)
                if (d->balance.structure_force[f][s] > 0)
                    fprintf(out, " %s %.0f", kstructure_name(s), (double)d->balance.structure_force[f][s]);
            fputc('\n', out);
        }
        if (d->has_adl)
            fprintf(out, "  %s: AP range medial %.2f lateral %.2f mm%s\n", activity_name(po->adl_activity),
                    (double)d->adl_ap_range[0], (double)d->adl_ap_range[1], d->adl_failed ? " (frames unreached)" : "");
        if (d->balance.failed) fprintf(out, "  %d solves did not converge\n", d->balance.failed);
    }
}

static const char *const plan_cols[] = {
    "rank", "candidate", "vv_deg", "ie_deg", "ap_mm", "si_mm", "insert_mm", "release", "release_grade", "objective",
    "ml_0_mm", "ml_90_mm", "ef_mm", "vv_out_0_deg", "vv_out_90_deg", "change", "gap_medial_0_mm", "gap_lateral_0_mm",
    "gap_medial_90_mm", "gap_lateral_90_mm", "vv_laxity_0_deg", "vv_laxity_90_deg", "adl_ap_medial_mm",
    "adl_ap_lateral_mm", "als_0_N", "lcl_0_N", "pfl_0_N", "mcl_superficial_0_N", "mcl_deep_0_N", "pol_0_N",
    "pcl_al_0_N", "pcl_pm_0_N", "pcap_0_N", "other_0_N", "status"};
#define PLAN_COLS 35

static void write_table(const kopts *o)
{
    ktab t;
    int r, s;
    ktab_begin(&t, stdout, o, "knee plan", plan_cols, PLAN_COLS);
    for (r = 0; r <= plan.n_top; r++) {
        const pst_knee_plan_detail *d = row_of(r);
        const pst_knee_plan_terms *m = &d->terms;
        const pst_real v[] = {d->adjust.vv_deg, d->adjust.ie_deg, d->adjust.ap_mm, d->adjust.si_mm,
                              d->adjust.insert_mm};
        const pst_real w[] = {m->objective, m->ml_0, m->ml_90, m->ef, m->vv_0, m->vv_90, m->change,
                              d->balance.gap[0][0], d->balance.gap[0][1], d->balance.gap[1][0], d->balance.gap[1][1],
                              d->vv_laxity[0], d->vv_laxity[1]};
        ktab_int(&t, r);
        ktab_int(&t, d->index);
        for (s = 0; s < 5; s++) ktab_real(&t, v[s]);
        ktab_text(&t, kstructure_name(d->adjust.release_structure));
        ktab_int(&t, d->adjust.release_grade);
        for (s = 0; s < 13; s++) ktab_real(&t, w[s]);
        ktab_real(&t, d->has_adl ? d->adl_ap_range[0] : (pst_real)-1);
        ktab_real(&t, d->has_adl ? d->adl_ap_range[1] : (pst_real)-1);
        for (s = 0; s < PST_KNEE_STRUCTURES; s++) ktab_real(&t, d->balance.structure_force[0][s]);
        ktab_text(&t, d->balance.failed == 0 && d->adl_failed == 0 ? "ok" : "unreached");
    }
    ktab_end(&t);
}

static int write_svg(const char *path, const kopts *o)
{
    static ksvg_panel g, j;
    char caption[160];
    FILE *f;
    int r;
    memset(&g, 0, sizeof g);
    memset(&j, 0, sizeof j);
    g.title = "Gaps under 200 N distraction";
    j.title = "Objective terms";
    g.xlabel = j.xlabel = "plan (0: as is)";
    g.ylabel = "gap, mm";
    j.ylabel = "mm or mm^2";
    g.n = j.n = plan.n_top + 1;
    g.nseries = j.nseries = 4;
    g.names[0] = "medial 0 deg", g.names[1] = "lateral 0 deg", g.names[2] = "medial 90 deg",
    g.names[3] = "lateral 90 deg";
    j.names[0] = "ml_0", j.names[1] = "ml_90", j.names[2] = "ef", j.names[3] = "J";
    for (r = 0; r <= plan.n_top; r++) {
        const pst_knee_plan_detail *d = row_of(r);
        g.x[r] = j.x[r] = r;
        g.y[0][r] = (double)d->balance.gap[0][0], g.y[1][r] = (double)d->balance.gap[0][1];
        g.y[2][r] = (double)d->balance.gap[1][0], g.y[3][r] = (double)d->balance.gap[1][1];
        j.y[0][r] = (double)d->terms.ml_0, j.y[1][r] = (double)d->terms.ml_90;
        j.y[2][r] = (double)d->terms.ef, j.y[3][r] = (double)d->terms.objective;
    }
    snprintf(caption, sizeof caption, "pst knee plan: design %s, %s knee, realignment %s %g; docs/knee.md",
             kdesign_name(o->design), cli_side_name(o->side), krealign_name(o->realign), o->amount);
    if ((f = ksvg_open(path, 980, 420, caption)) == NULL) {
        cli_error("knee plan: cannot write %s", path);
        return -1;
    }
    ksvg_panel_draw(f, &g, 70, 40, 330, 300);
    ksvg_panel_draw(f, &j, 560, 40, 330, 300);
    return ksvg_close(f);
}

int knee_plan(int argc, char **argv)
{
    static const char *const names[PO_COUNT] = {"design", "side", "realign", "amount", "format", "svg", "measured",
                                                "vv-window", "release", "levels", "adl", "activity"};
    const char *v[PO_COUNT];
    pst_knee_plan_options po;
    kopts o;
    int text = 1, rc = cli_parse_options("knee plan", argc, argv, names, PO_COUNT, (1u << PO_COUNT) - 1u, v,
                                         knee_plan_usage);
    if (rc >= 0) return rc;
    if (parse_knee_options(v, &o) != 0 || parse_plan_options(v, &po) != 0) return CLI_EXIT_USAGE;
    if (v[PO_FORMAT] != NULL && strcmp(v[PO_FORMAT], "text") != 0) {
        if (cli_parse_format(v[PO_FORMAT], &o.format) != 0) {
            cli_error("knee plan: --format must be text, csv or json, not '%s'", v[PO_FORMAT]);
            return CLI_EXIT_USAGE;
        }
        text = 0;
    }
    if (v[PO_MEASURED] != NULL && v[PO_SIDE] != NULL) {
        cli_error("knee plan: --side comes from the --measured file");
        return CLI_EXIT_USAGE;
    }
    rc = v[PO_MEASURED] != NULL ? build_calibrated(v[PO_MEASURED], &o) : kbuild("knee plan", &o, &knee);
    if (rc != CLI_EXIT_OK) return rc;
    if ((rc = pst_knee_plan(&knee, &po, &work, &plan)) != PST_OK) return pfail("plan", rc);
    if (text) print_text(stdout, &o, &po);
    else write_table(&o);
    if (v[PO_SVG] != NULL && write_svg(v[PO_SVG], &o) != 0) return CLI_EXIT_DATA;
    return CLI_EXIT_OK;
}
