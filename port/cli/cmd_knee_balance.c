/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_knee_balance.c - `pst knee recruitment | gaps | whatif | adl`: ligament
 * recruitment over flexion (with its SVG), the balance at 0 and 90 degrees,
 * the realignment what-ifs and the daily-activity stability. */
#include <string.h>

#include "knee_svg.h"
#include "knee_table.h"
#include "pst.h"

static pst_knee knee, work; /* 13 kB each: not on the stack */

void knee_usage(FILE *out);
static void usage_stdout(FILE *out) { knee_usage(out); }

static int kfail(const char *cmd, int rc)
{
    cli_error("%s: %s", cmd, pst_strerror(rc));
    return CLI_EXIT_DATA;
}

/* -------------------------------------------------------- recruitment ---- */

#define KREC_STEPS 13 /* 0..120 degrees, 10 apart */

static int recruitment_svg(const char *path, const kopts *o, pst_real force[KREC_STEPS][PST_KNEE_STRUCTURES])
{
    static ksvg_panel p;
    char caption[160];
    FILE *f;
    int i, s;
    memset(&p, 0, sizeof p);
    p.title = "Ligament recruitment (200 N compression)";
    p.xlabel = "flexion, deg";
    p.ylabel = "structure force, N";
    p.n = KREC_STEPS;
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        double peak = 0;
        for (i = 0; i < KREC_STEPS; i++)
            if ((double)force[i][s] > peak) peak = (double)force[i][s];
        if (peak <= 0) continue; /* a structure the knee lacks or never recruits */
        for (i = 0; i < KREC_STEPS; i++) p.y[p.nseries][i] = (double)force[i][s];
        p.names[p.nseries++] = kstructure_name(s);
    }
    for (i = 0; i < KREC_STEPS; i++) p.x[i] = 10.0 * i;
    snprintf(caption, sizeof caption, "pst knee recruitment: design %s, %s knee, realignment %s %g; docs/knee.md",
             kdesign_name(o->design), cli_side_name(o->side), krealign_name(o->realign), o->amount);
    if ((f = ksvg_open(path, 700, 440, caption)) == NULL) {
        cli_error("knee recruitment: cannot write %s", path);
        return -1;
    }
    ksvg_panel_draw(f, &p, 80, 40, 480, 320);
    return ksvg_close(f);
}

int knee_recruitment(int argc, char **argv)
{
    static const char *const cols[] = {"flexion_deg", "als_N", "lcl_N", "pfl_N", "mcl_superficial_N", "mcl_deep_N",
                                       "pol_N", "pcl_al_N", "pcl_pm_N", "pcap_N", "other_N", "contact_medial_N",
                                       "contact_lateral_N", "status"};
    static pst_real force[KREC_STEPS][PST_KNEE_STRUCTURES];
    pst_knee_loads l = {PST_KNEE_LAXITY_COMPRESSION, 0, 0, 0, 0};
    pst_knee_state st;
    pst_knee_coords last;
    kopts o;
    ktab t;
    int i, s, rc = kparse("knee recruitment", argc, argv, KO_DESIGN | KO_SIDE | KO_FORMAT | KO_SVG | KO_REALIGN, &o,
                          usage_stdout);
    if (rc >= 0) return rc;
    if ((rc = kbuild("knee recruitment", &o, &knee)) != CLI_EXIT_OK) return rc;
    ktab_begin(&t, stdout, &o, "knee recruitment", cols, 14);
    for (i = 0; i < KREC_STEPS; i++) {
        rc = pst_knee_solve(&knee, (pst_real)(10 * i), &l, i > 0 && st.converged ? &last : NULL, &st);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return kfail("knee recruitment", rc);
        last = st.coords;
        ktab_int(&t, 10 * i);
        for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
            force[i][s] = st.structure_force[s];
            ktab_real(&t, st.structure_force[s]);
        }
        ktab_real(&t, st.contact_force[0]);
        ktab_real(&t, st.contact_force[1]);
        ktab_text(&t, st.converged ? "ok" : "unreached");
    }
    ktab_end(&t);
    if (o.svg != NULL && recruitment_svg(o.svg, &o, force) != 0) return CLI_EXIT_DATA;
    return CLI_EXIT_OK;
}

/* --------------------------------------------------------------- gaps ---- */

static const char *const gap_cols[] = {
    "case", "amount", "flexion_deg", "gap_medial_mm", "gap_lateral_mm", "vv_at_valgus5_deg", "vv_at_varus5_deg",
    "vv_laxity_deg", "contact_medial_N", "contact_lateral_N", "als_N", "lcl_N", "pfl_N", "mcl_superficial_N",
    "mcl_deep_N", "pol_N", "pcl_al_N", "pcl_pm_N", "pcap_N", "other_N", "status"};
#define GAP_COLS 21

static void gap_rows(ktab *t, const char *name, double amount, const pst_knee_balance *b)
{
    int f, s;
    for (f = 0; f < PST_KNEE_BALANCE_FLEXIONS; f++) {
        ktab_text(t, name);
        ktab_real(t, (pst_real)amount);
        ktab_int(t, 90 * f);
        ktab_real(t, b->gap[f][0]);
        ktab_real(t, b->gap[f][1]);
        ktab_real(t, b->vv_deg[f][0]);
        ktab_real(t, b->vv_deg[f][PST_KNEE_LAXITY_STEPS - 1]);
        ktab_real(t, b->vv_deg[f][PST_KNEE_LAXITY_STEPS - 1] - b->vv_deg[f][0]);
        ktab_real(t, b->contact_force[f][0]);
        ktab_real(t, b->contact_force[f][1]);
        for (s = 0; s < PST_KNEE_STRUCTURES; s++) ktab_real(t, b->structure_force[f][s]);
        ktab_text(t, b->failed == 0 ? "ok" : "unreached");
    }
}

int knee_gaps(int argc, char **argv)
{
    static pst_knee_balance b;
    kopts o;
    ktab t;
    int rc = kparse("knee gaps", argc, argv, KO_DESIGN | KO_SIDE | KO_FORMAT | KO_REALIGN, &o, usage_stdout);
    if (rc >= 0) return rc;
    if ((rc = kbuild("knee gaps", &o, &knee)) != CLI_EXIT_OK) return rc;
    rc = pst_knee_balance_eval(&knee, &b);
    if (rc != PST_OK && rc != PST_E_UNREACHED) return kfail("knee gaps", rc);
    if (b.failed > 0) fprintf(stderr, "pst: knee gaps: %d solves did not converge\n", b.failed);
    ktab_begin(&t, stdout, &o, "knee gaps", gap_cols, GAP_COLS);
    gap_rows(&t, krealign_name(o.realign), o.amount, &b);
    ktab_end(&t);
    return CLI_EXIT_OK;
}

int knee_whatif(int argc, char **argv)
{
    static pst_knee_balance b;
    static pst_knee_whatif w;
    kopts o;
    ktab t;
    int kind, rc = kparse("knee whatif", argc, argv, KO_DESIGN | KO_SIDE | KO_FORMAT, &o, usage_stdout);
    if (rc >= 0) return rc;
    if ((rc = kbuild("knee whatif", &o, &knee)) != CLI_EXIT_OK) return rc;
    rc = pst_knee_balance_eval(&knee, &b);
    if (rc != PST_OK && rc != PST_E_UNREACHED) return kfail("knee whatif", rc);
    ktab_begin(&t, stdout, &o, "knee whatif", gap_cols, GAP_COLS);
    gap_rows(&t, "none", 0, &b);
    for (kind = PST_KNEE_REALIGN_MEDIAL_SLACK; kind < PST_KNEE_REALIGNMENTS; kind++) {
        if ((rc = pst_knee_whatif_eval(&knee, kind, &work, &w)) != PST_OK) return kfail("knee whatif", rc);
        if (w.amount <= 0) fprintf(stderr, "pst: knee whatif: %s: no amount is stable\n", krealign_name(kind));
        gap_rows(&t, krealign_name(kind), (double)w.amount, &w.balance);
    }
    ktab_end(&t);
    return CLI_EXIT_OK;
}

/* ---------------------------------------------------------------- adl ---- */

int knee_adl(int argc, char **argv)
{
    static const char *const names[PST_KNEE_ADLS] = {"gait", "stair_descent", "sit_to_stand"};
    static const char *const cols[] = {"activity", "ap_range_medial_mm", "ap_range_lateral_mm", "ap_range_mean_mm",
                                       "frames_failed", "peak_lcl_N", "peak_mcl_superficial_N", "peak_mcl_deep_N",
                                       "peak_pcl_al_N", "peak_pcl_pm_N", "peak_pcap_N"};
    static const int peak_of[6] = {PST_KNEE_LCL, PST_KNEE_MCL_SUPERFICIAL, PST_KNEE_MCL_DEEP, PST_KNEE_PCL_AL,
                                   PST_KNEE_PCL_PM, PST_KNEE_PCAP};
    static pst_knee_frame fr[PST_KNEE_ADL_FRAMES];
    static pst_knee_adl a;
    kopts o;
    ktab t;
    int act, k, rc = kparse("knee adl", argc, argv, KO_DESIGN | KO_SIDE | KO_FORMAT | KO_REALIGN | KO_ACTIVITY, &o,
                            usage_stdout);
    if (rc >= 0) return rc;
    if ((rc = kbuild("knee adl", &o, &knee)) != CLI_EXIT_OK) return rc;
    ktab_begin(&t, stdout, &o, "knee adl", cols, 11);
    for (act = 0; act < PST_KNEE_ADLS; act++) {
        if (o.activity >= 0 && act != o.activity) continue;
        if ((rc = pst_knee_adl_profile(act, fr)) != PST_OK) return kfail("knee adl", rc);
        rc = pst_knee_adl_eval(&knee, fr, PST_KNEE_ADL_FRAMES, &a);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return kfail("knee adl", rc);
        ktab_text(&t, names[act]);
        ktab_real(&t, a.ap_range[0]);
        ktab_real(&t, a.ap_range[1]);
        ktab_real(&t, (pst_real)0.5 * (a.ap_range[0] + a.ap_range[1]));
        ktab_int(&t, a.failed);
        for (k = 0; k < 6; k++) ktab_real(&t, a.peak_structure_force[peak_of[k]]);
    }
    ktab_end(&t);
    return CLI_EXIT_OK;
}
