/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_diagnose.c - `pst diagnose FILE [--noise DEG] [--format text|json] [--svg FILE]`:
 * baseline calibration, residuals, the extensions of pst_effects.h compared by
 * BIC and held-out prediction (pst_diagnose.h), the goodness of fit against
 * the measurement noise, outlier rows, the verdict (adequate, a named cause,
 * or unexplained with the residual's shape) and the gain.
 * The noise: --noise, else the file's "# noise_deg=D" header key, else estimated. */
#include "cmd_diagnose.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "measured.h"
#include "pst.h"
#include "seed.h"

static msr_data measured;
static pst_diagnose_work work;
static pst_diagnose_result result;
static pst_observation obs[PST_CALIB_MAX_OBS];

/* residual statistics of one group (measured - model) */
typedef struct grp {
    double sum, sum2;
    int n;
} grp;

static void grp_add(grp *g, double r)
{
    g->sum += r;
    g->sum2 += r * r;
    g->n++;
}
static double grp_mean(const grp *g) { return g->n ? g->sum / g->n : 0.0; }
static double grp_rms(const grp *g) { return g->n ? sqrt(g->sum2 / g->n) : 0.0; }

#define MAXF 16
#define MAXT 64
typedef struct summary {
    grp dof[PST_DOF_COUNT];
    double flex[MAXF];
    int nflex;
    grp by_flex[PST_DOF_COUNT][MAXF];
    double torque[MAXT];
    int ntorque;
    grp by_torque[PST_DOF_COUNT][MAXT];
    double slope[PST_DOF_COUNT]; /* least-squares slope of residual on torque, deg per N*m */
} summary;

/* insertion sort (n <= MAXT) of key[0..n), carrying each dof's group along */
static void sort_by_key(double *key, int n, grp *rows[PST_DOF_COUNT])
{
    int a, b, d;
    for (a = 1; a < n; a++)
        for (b = a; b > 0 && key[b - 1] > key[b]; b--) {
            double t = key[b];
            key[b] = key[b - 1];
            key[b - 1] = t;
            for (d = 0; d < PST_DOF_COUNT; d++) {
                grp g = rows[d][b];
                rows[d][b] = rows[d][b - 1];
                rows[d][b - 1] = g;
            }
        }
}

static int index_of(double *v, int *n, int max, double x)
{
    int k;
    for (k = 0; k < *n; k++)
        if (v[k] == x) return k;
    if (*n == max) return -1;
    v[*n] = x;
    return (*n)++;
}

static void summarise(const pst_real *fitted, unsigned n, summary *s)
{
    double st[PST_DOF_COUNT] = {0}, str[PST_DOF_COUNT] = {0}, stt[PST_DOF_COUNT] = {0},
           sr[PST_DOF_COUNT] = {0};
    unsigned i;
    int d;
    memset(s, 0, sizeof *s);
    for (i = 0; i < n; i++) {
        double r = (double)obs[i].angle_deg - (double)fitted[i];
        int dd = obs[i].dof;
        if (result.outlier[i]) continue; /* reported on their own */
        int f = index_of(s->flex, &s->nflex, MAXF, (double)obs[i].flexion_deg);
        int t = index_of(s->torque, &s->ntorque, MAXT, (double)obs[i].torque_Nm);
        grp_add(&s->dof[dd], r);
        if (f >= 0) grp_add(&s->by_flex[dd][f], r);
        if (t >= 0) grp_add(&s->by_torque[dd][t], r);
        st[dd] += (double)obs[i].torque_Nm;
        stt[dd] += (double)obs[i].torque_Nm * (double)obs[i].torque_Nm;
        str[dd] += (double)obs[i].torque_Nm * r;
        sr[dd] += r;
    }
    for (d = 0; d < PST_DOF_COUNT; d++) {
        int m = s->dof[d].n;
        double den = m * stt[d] - st[d] * st[d];
        s->slope[d] = m > 1 && den > 0.0 ? (m * str[d] - st[d] * sr[d]) / den : 0.0;
    }
    /* sort flexions and torques for printing */
    {
        grp *rows[PST_DOF_COUNT];
        for (d = 0; d < PST_DOF_COUNT; d++) rows[d] = s->by_flex[d];
        sort_by_key(s->flex, s->nflex, rows);
        for (d = 0; d < PST_DOF_COUNT; d++) rows[d] = s->by_torque[d];
        sort_by_key(s->torque, s->ntorque, rows);
    }
}

/* A candidate's name and unit: a pst_effect's, or the attachment geometry's
 * (shape scores, SD). */
static const char *cand_name(int e)
{
    return e == PST_DIAG_GEOMETRY ? "geometry" : pst_effect_name(e);
}

static const char *cand_unit(int e)
{
    return e == PST_DIAG_GEOMETRY ? "SD" : pst_effect_unit(e);
}

static const char *cause_text(int e)
{
    switch (e) {
    case PST_DIAG_GEOMETRY: return "the attachment geometry differs from the assumed shape scores";
    case PST_EFFECT_TWIST: return "the fibre twist differs from the nominal";
    case PST_EFFECT_NEUTRAL_OFFSET: return "the neutral internal-external rotation is mis-registered";
    case PST_EFFECT_WRAP_RADIUS: return "the capsule wraps a larger sphere than the head";
    case PST_EFFECT_MATRIX_STIFFNESS: return "an isotropic matrix stiffness the fibre-only model lacks";
    case PST_EFFECT_TORQUE_OFFSET: return "the specimen carries a different torque than recorded";
    case PST_EFFECT_PUBOFEMORAL: return "the pubofemoral sectors engage differently with flexion";
    default: return "no extension earns its parameter";
    }
}

/* The one-paragraph reading of the baseline residuals. */
/* The tests of the cause's rule (pst_diagnose.h step 5) candidate index c
 * fails, as flags: FAIL_BIC (not more than the margin below the baseline),
 * FAIL_NOISE (its fit outside the noise), FAIL_GAIN (held out, less than the
 * gain), FAIL_UNTRIED (passed those it was given but not predicted held out:
 * one the BIC preferred by the margin failed first). 0: it passes. */
#define FAIL_BIC 1
#define FAIL_NOISE 2
#define FAIL_GAIN 4
#define FAIL_UNTRIED 8
static int failed_tests(const pst_diagnose_result *r, int c)
{
    const pst_diag_candidate *cd = &r->candidate[c];
    int f = 0;
    if (!(cd->criterion < r->baseline_criterion - PST_DIAG_BIC_MARGIN)) f |= FAIL_BIC;
    if (!(r->candidate_p[c] >= PST_DIAG_ALPHA)) f |= FAIL_NOISE;
    if (cd->heldout_rmse_deg > PST_R(0.0)) {
        if (!(cd->heldout_rmse_deg < (PST_R(1.0) - PST_DIAG_MIN_HELDOUT_GAIN) * r->heldout_baseline_rmse_deg))
            f |= FAIL_GAIN;
    } else if (f == 0) {
        f = FAIL_UNTRIED;
    }
    return f;
}

/* The failed tests of candidate c in words (text) or as a JSON list's items. */
static void print_failed(FILE *out, const pst_diagnose_result *r, int c, int json)
{
    static const char *const word[2][4] = {
        {"BIC", "noise", "held-out gain", "not predicted held out (a candidate of BIC lower by the margin failed)"},
        {"\"bic\"", "\"noise\"", "\"heldout_gain\"", "\"not_predicted\""}};
    int f = failed_tests(r, c), k, m = 0;
    for (k = 0; k < 4; k++)
        if (f & (1 << k)) fprintf(out, "%s%s", m++ ? ", " : "", word[json][k]);
    if (!json && (f & FAIL_GAIN))
        fprintf(out, " (%.1f%% < %g%%)",
                100.0 * (1.0 - (double)r->candidate[c].heldout_rmse_deg /
                                   (double)r->heldout_baseline_rmse_deg),
                100.0 * (double)PST_DIAG_MIN_HELDOUT_GAIN);
}

/* Why no cause: the closest candidate, and the tests it fails. */
static void print_why_none(FILE *out, const pst_diagnose_result *r)
{
    int c = r->closest > 0 ? PST_DIAG_INDEX(r->closest) : -1;
    if (c < 0) {
        fprintf(out, "no candidate could be fitted");
        return;
    }
    fprintf(out, "%s; closest: %s, chi2 %.1f, p = %.3g, fails: ",
            failed_tests(r, c) & FAIL_NOISE ? "no model fits within the noise"
                                            : "no candidate passes the rule",
            cand_name(r->closest), (double)r->candidate_chi2[c], (double)r->candidate_p[c]);
    print_failed(out, r, c, 0);
}

static void reading(FILE *out, const summary *s, const pst_diagnose_result *r)
{
    int d, worst_d = -1, worst_f = -1, f;
    double worst = 0.0, noise_like = r->baseline_rmse_deg;
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < s->nflex; f++)
            if (s->by_flex[d][f].n && fabs(grp_mean(&s->by_flex[d][f])) > worst) {
                worst = fabs(grp_mean(&s->by_flex[d][f]));
                worst_d = d;
                worst_f = f;
            }
    fprintf(out, "Reading: the calibrated base model misses the data by %.2f deg RMS over %d "
                 "points",
            noise_like, r->n_obs);
    if (worst_d >= 0)
        fprintf(out, "; the largest systematic miss is %s at %g deg flexion (measured - model "
                     "%+.2f deg on average)",
                pst_dof_name((pst_dof)worst_d), s->flex[worst_f],
                grp_mean(&s->by_flex[worst_d][worst_f]));
    fprintf(out, ". Across torque the residual changes by");
    for (d = 0; d < PST_DOF_COUNT; d++)
        if (s->dof[d].n) fprintf(out, " %s %+.2f", pst_dof_name((pst_dof)d), s->slope[d]);
    fprintf(out, " deg per N*m");
    if (s->dof[PST_DOF_IR].n && s->dof[PST_DOF_ER].n) {
        double a = grp_mean(&s->dof[PST_DOF_IR]), b = grp_mean(&s->dof[PST_DOF_ER]);
        if (a * b < 0.0 && fabs(a) > 0.1 && fabs(b) > 0.1)
            fprintf(out, "; IR and ER miss in opposite senses (%+.2f / %+.2f deg), a shift of the "
                         "whole internal-external curve",
                    a, b);
        else if (a * b > 0.0 && fabs(a) > 0.1 && fabs(b) > 0.1)
            fprintf(out, "; IR and ER miss in the same sense (%+.2f / %+.2f deg): the range, not "
                         "its position, is wrong",
                    a, b);
    }
    if (r->verdict == PST_DIAG_ADEQUATE)
        fprintf(out, ". Verdict: adequate, the base model fits within the noise (p = %.3g)",
                (double)r->baseline_p);
    else if (r->verdict == PST_DIAG_UNEXPLAINED) {
        fprintf(out, ". Verdict: unexplained (");
        print_why_none(out, r);
        fprintf(out, "): the model is wrong in a way it cannot name");
    } else
        fprintf(out, ". Cause: %s", cause_text(r->cause));
    if (r->cause != PST_EFFECT_NONE)
        fprintf(out, " (BIC %.1f below the baseline; held-out RMSE %.2f -> %.2f deg)",
                (double)(r->baseline_criterion - r->candidate[PST_DIAG_INDEX(r->cause)].criterion),
                (double)r->heldout_baseline_rmse_deg, (double)r->heldout_extended_rmse_deg);
    fprintf(out, ".\n");
}

static const char *split_text(const pst_diagnose_result *r)
{
    return r->split == 0 ? "leave one interior flexion out (fit on the other flexions, predict it)"
                         : "two folds, observations of even and odd index";
}

static const char *noise_text(int source)
{
    switch (source) {
    case PST_CALIB_NOISE_GIVEN: return "given";
    case PST_CALIB_NOISE_ESTIMATED: return "estimated";
    case PST_CALIB_NOISE_FLOORED: return "floored";
    default: return "assumed";
    }
}

static const char *verdict_name(int v)
{
    return v == PST_DIAG_CAUSE ? "cause" : (v == PST_DIAG_UNEXPLAINED ? "unexplained" : "adequate");
}

static const char *sense_text(int sense)
{
    return sense > 0 ? "model too stiff" : (sense < 0 ? "model too lax" : "within noise");
}

static void print_noise(FILE *out, const pst_diagnose_result *r)
{
    fprintf(out, "\nnoise: %.3f deg (%s", (double)r->noise_deg, noise_text(r->noise_source));
    if (r->noise_source == PST_CALIB_NOISE_ESTIMATED)
        fprintf(out, " from the roughness of the residuals along torque, +- %.3f deg, %.0f dof",
                (double)r->noise_std_error_deg, (double)r->noise_dof);
    fprintf(out, "); test: %s, level %g\n",
            r->noise_source == PST_CALIB_NOISE_ESTIMATED ? "F of (RSS / dof) / noise^2"
                                                           : "chi2 = RSS / noise^2",
            (double)PST_DIAG_ALPHA);
    fprintf(out, "baseline: chi2 %.1f on %.0f dof, p = %.3g (%s)\n", (double)r->baseline_chi2,
            (double)r->baseline_chi2_dof, (double)r->baseline_p,
            r->baseline_p >= PST_DIAG_ALPHA ? "within the noise" : "rejected");
}

/* The baseline residual by dof x flexion, as pst_diagnose reports it. */
static void print_cells(FILE *out, const pst_diagnose_result *r)
{
    int k;
    fprintf(out, "\nresidual structure (baseline, measured - model; z = mean / (noise / sqrt n)):\n");
    for (k = 0; k < r->n_cells; k++)
        fprintf(out, "  %-3s %5g deg: %+7.2f deg  z %+7.1f  %-15s%s\n",
                pst_dof_name((pst_dof)r->cell_dof[k]), (double)r->cell_flexion_deg[k],
                (double)r->cell_mean_deg[k], (double)r->cell_z[k], sense_text(r->cell_sense[k]),
                k == r->worst_cell ? "  <- largest" : "");
}

static void print_outliers(FILE *out, const pst_diagnose_result *r)
{
    int i;
    if (r->n_outliers == 0) {
        fprintf(out, "\noutliers: none flagged\n");
        return;
    }
    fprintf(out, "\noutliers: %d rows flagged (off their curve by more than %g robust SDs for "
                 "every model; left out of every fit):\n",
            r->n_outliers, (double)PST_DIAG_OUTLIER_Z);
    for (i = 0; i < r->n_obs; i++)
        if (r->outlier[i])
            fprintf(out, "  line %lu: %s %g deg flexion, %g N*m: measured %.2f, baseline %.2f deg\n",
                    measured.row[i].line, pst_dof_name((pst_dof)obs[i].dof),
                    (double)obs[i].flexion_deg, (double)obs[i].torque_Nm,
                    (double)obs[i].angle_deg, (double)r->baseline_fitted_deg[i]);
}

static void print_text(FILE *out, const char *path, const summary *s, const pst_diagnose_result *r,
                       int seed_set)
{
    int d, f, t, c;
    fprintf(out, "pst diagnose %s: %d measurements\n", path, r->n_obs);
    if (seed_set > 0) fprintf(out, "start: regression, training set %d\n", seed_set);
    else fprintf(out, "start: nominal params (no training set's metrics all present)\n");
    fprintf(out, "\nbaseline (12 sector parameters): RMSE %.3f deg, BIC %.1f, held-out %.3f deg\n",
            (double)r->baseline_rmse_deg, (double)r->baseline_criterion,
            (double)r->heldout_baseline_rmse_deg);
    fprintf(out, "\nresiduals, measured - model (deg): mean / RMS\n");
    fprintf(out, "  by dof:");
    for (d = 0; d < PST_DOF_COUNT; d++)
        if (s->dof[d].n)
            fprintf(out, "  %s %+.2f / %.2f (%d)", pst_dof_name((pst_dof)d), grp_mean(&s->dof[d]),
                    grp_rms(&s->dof[d]), s->dof[d].n);
    fprintf(out, "\n  by flexion:\n");
    for (f = 0; f < s->nflex; f++) {
        fprintf(out, "    %5g deg:", s->flex[f]);
        for (d = 0; d < PST_DOF_COUNT; d++)
            if (s->by_flex[d][f].n)
                fprintf(out, "  %s %+6.2f / %5.2f", pst_dof_name((pst_dof)d),
                        grp_mean(&s->by_flex[d][f]), grp_rms(&s->by_flex[d][f]));
        fprintf(out, "\n");
    }
    fprintf(out, "  by torque:\n");
    for (t = 0; t < s->ntorque; t++) {
        fprintf(out, "    %5g N*m:", s->torque[t]);
        for (d = 0; d < PST_DOF_COUNT; d++)
            if (s->by_torque[d][t].n)
                fprintf(out, "  %s %+6.2f / %5.2f", pst_dof_name((pst_dof)d),
                        grp_mean(&s->by_torque[d][t]), grp_rms(&s->by_torque[d][t]));
        fprintf(out, "\n");
    }
    print_noise(out, r);
    print_outliers(out, r);
    fprintf(out, "\n");
    reading(out, s, r);
    fprintf(out, "\ncandidates (one parameter each; held-out split: %s, %d folds, %d points):\n",
            split_text(r), r->folds, r->heldout_points);
    fprintf(out, "  %-17s %9s %9s %10s %12s %9s %9s  %s\n", "name", "RMSE", "BIC", "dBIC",
            "held-out", "chi2", "p", "estimate");
    fprintf(out, "  %-17s %9.3f %9.1f %10s %12.3f %9.1f %9.2g\n", "none (baseline)",
            (double)r->baseline_rmse_deg, (double)r->baseline_criterion, "",
            (double)r->heldout_baseline_rmse_deg, (double)r->baseline_chi2,
            (double)r->baseline_p);
    for (c = 0; c < PST_DIAG_CANDIDATES; c++) {
        const pst_diag_candidate *cd = &r->candidate[c];
        char held[32];
        if (cd->status != PST_OK) {
            fprintf(out, "  %-17s failed: %s\n", cand_name(cd->effect), pst_strerror(cd->status));
            continue;
        }
        if (cd->heldout_rmse_deg > PST_R(0.0)) /* 0: not predicted (BIC not past the margin) */
            snprintf(held, sizeof held, "%.3f", (double)cd->heldout_rmse_deg);
        else
            snprintf(held, sizeof held, "-");
        fprintf(out, "  %-17s %9.3f %9.1f %10.1f %12s %9.1f %9.2g  %.4g +- %.2g %s%s",
                cand_name(cd->effect), (double)cd->rmse_deg, (double)cd->criterion,
                (double)(cd->criterion - r->baseline_criterion), held,
                (double)r->candidate_chi2[c], (double)r->candidate_p[c], (double)cd->value,
                (double)cd->std_error, cand_unit(cd->effect),
                cd->screened ? " (screened: linearised)" : "");
        if (failed_tests(r, c) != 0) {
            fprintf(out, "; fails: ");
            print_failed(out, r, c, 0);
        }
        fprintf(out, "\n");
    }
    fprintf(out, "  (screened: not fitted; the score test at the baseline fit shows it cannot "
                 "reach the noise; its figures are the linearised step's)\n");
    fprintf(out, "\nverdict: %s", verdict_name(r->verdict));
    if (r->verdict == PST_DIAG_UNEXPLAINED) {
        fprintf(out, " (");
        print_why_none(out, r);
        fprintf(out, ")");
    }
    fprintf(out, "\ncause: %s", cand_name(r->cause));
    if (r->cause != PST_EFFECT_NONE)
        fprintf(out, " = %.4g +- %.2g %s", (double)r->effect_value, (double)r->effect_std_error,
                cand_unit(r->cause));
    if (r->cause == PST_DIAG_GEOMETRY)
        for (c = 0; c < PST_SHAPE_MODES; c++)
            fprintf(out, "%s pc%d %.3g +- %.2g", c ? "," : " (shape scores:", c + 1,
                    (double)r->geometry_scores[c], (double)r->geometry_std_error[c]);
    if (r->cause == PST_DIAG_GEOMETRY) fprintf(out, ")");
    fprintf(out, "\n  rule: in order of BIC, the first candidate more than %g below the baseline "
                 "with its fit within the noise (p >= %g) and a held-out RMSE at least %g%% below "
                 "the baseline's; one that fails held out hands on only to one within %g of its BIC\n",
            (double)PST_DIAG_BIC_MARGIN, (double)PST_DIAG_ALPHA,
            100.0 * (double)PST_DIAG_MIN_HELDOUT_GAIN, (double)PST_DIAG_BIC_MARGIN);
    fprintf(out, "extended fit: RMSE %.3f deg (baseline %.3f); held-out %.3f deg (baseline %.3f), "
                 "gain %.1f%%\n",
            (double)r->extended_rmse_deg, (double)r->baseline_rmse_deg,
            (double)r->heldout_extended_rmse_deg, (double)r->heldout_baseline_rmse_deg,
            r->heldout_baseline_rmse_deg > 0
                ? 100.0 * (1.0 - (double)r->heldout_extended_rmse_deg /
                                     (double)r->heldout_baseline_rmse_deg)
                : 0.0);
    if (r->verdict != PST_DIAG_ADEQUATE || r->baseline_p < PST_DIAG_ALPHA) print_cells(out, r);
}

static void json_str(FILE *out, const char *s) { fprintf(out, "\"%s\"", s); }

/* goodness of fit, the closest candidate and the outlier rows */
static void print_json_fit(FILE *out, const pst_diagnose_result *r)
{
    int i, k = 0;
    fprintf(out, "  \"noise\": {\"deg\": %.6g, \"source\": \"%s\", \"dof\": %.6g, \"stderr\": %.6g},\n",
            (double)r->noise_deg, noise_text(r->noise_source), (double)r->noise_dof,
            (double)r->noise_std_error_deg);
    fprintf(out, "  \"test\": \"%s\",\n  \"alpha\": %g,\n",
            r->noise_source == PST_CALIB_NOISE_ESTIMATED ? "F" : "chi2", (double)PST_DIAG_ALPHA);
    fprintf(out, "  \"baseline_chi2\": %.6g,\n  \"baseline_chi2_dof\": %.6g,\n  \"baseline_p\": %.6g,\n",
            (double)r->baseline_chi2, (double)r->baseline_chi2_dof, (double)r->baseline_p);
    fprintf(out, "  \"extended_chi2\": %.6g,\n  \"extended_p\": %.6g,\n", (double)r->extended_chi2,
            (double)r->extended_p);
    fprintf(out, "  \"closest\": {\"name\": \"%s\", \"chi2\": %.6g, \"p\": %.6g, \"fails\": [",
            cand_name(r->closest),
            r->closest > 0 ? (double)r->candidate_chi2[PST_DIAG_INDEX(r->closest)] : 0.0,
            r->closest > 0 ? (double)r->candidate_p[PST_DIAG_INDEX(r->closest)] : 0.0);
    if (r->closest > 0) print_failed(out, r, PST_DIAG_INDEX(r->closest), 1);
    fprintf(out, "]},\n");
    fprintf(out, "  \"outliers\": [");
    for (i = 0; i < r->n_obs; i++)
        if (r->outlier[i])
            fprintf(out, "%s\n    {\"row\": %d, \"line\": %lu, \"dof\": \"%s\", \"flexion_deg\": %g, "
                         "\"torque_Nm\": %g, \"angle_deg\": %.6g, \"baseline_deg\": %.6g}",
                    k++ ? "," : "", i, measured.row[i].line, pst_dof_name((pst_dof)obs[i].dof),
                    (double)obs[i].flexion_deg, (double)obs[i].torque_Nm,
                    (double)obs[i].angle_deg, (double)r->baseline_fitted_deg[i]);
    fprintf(out, "%s],\n", k ? "\n  " : "");
}

/* the residual structure: baseline residual per dof x flexion against the noise */
static void print_json_cells(FILE *out, const pst_diagnose_result *r)
{
    int k;
    fprintf(out, "  \"structure\": [");
    for (k = 0; k < r->n_cells; k++)
        fprintf(out, "%s\n    {\"dof\": \"%s\", \"flexion_deg\": %g, \"n\": %d, \"mean_deg\": %.4f, "
                     "\"z\": %.3f, \"sense\": \"%s\", \"largest\": %s}",
                k ? "," : "", pst_dof_name((pst_dof)r->cell_dof[k]),
                (double)r->cell_flexion_deg[k], r->cell_n[k], (double)r->cell_mean_deg[k],
                (double)r->cell_z[k],
                r->cell_sense[k] > 0 ? "too_stiff" : (r->cell_sense[k] < 0 ? "too_lax" : "within_noise"),
                k == r->worst_cell ? "true" : "false");
    fprintf(out, "\n  ]\n");
}

static void print_json(FILE *out, const char *path, const summary *s, const pst_diagnose_result *r,
                       int seed_set)
{
    int c, d, f;
    (void)path;
    fprintf(out, "{\n  \"verdict\": ");
    json_str(out, verdict_name(r->verdict));
    fprintf(out, ",\n  \"cause\": ");
    json_str(out, cand_name(r->cause));
    fprintf(out, ",\n  \"effect_estimate\": {\"value\": %.6g, \"stderr\": %.6g},\n",
            (double)r->effect_value, (double)r->effect_std_error);
    fprintf(out, "  \"effect_unit\": \"%s\",\n  \"geometry_scores\": [", cand_unit(r->cause));
    for (c = 0; c < PST_SHAPE_MODES; c++)
        fprintf(out, "%s{\"value\": %.6g, \"stderr\": %.6g}", c ? ", " : "",
                (double)r->geometry_scores[c], (double)r->geometry_std_error[c]);
    fprintf(out, "],\n");
    fprintf(out, "  \"baseline_rmse_deg\": %.6g,\n  \"extended_rmse_deg\": %.6g,\n",
            (double)r->baseline_rmse_deg, (double)r->extended_rmse_deg);
    fprintf(out, "  \"heldout_baseline_rmse_deg\": %.6g,\n  \"heldout_extended_rmse_deg\": %.6g,\n",
            (double)r->heldout_baseline_rmse_deg, (double)r->heldout_extended_rmse_deg);
    fprintf(out, "  \"baseline_criterion\": %.6g,\n  \"criterion\": \"BIC\",\n",
            (double)r->baseline_criterion);
    fprintf(out, "  \"heldout_split\": \"%s\",\n  \"heldout_points\": %d,\n",
            r->split == 0 ? "leave_one_interior_flexion_out" : "even_odd", r->heldout_points);
    fprintf(out, "  \"start\": \"%s\",\n  \"start_set\": %d,\n  \"n\": %d,\n",
            seed_set > 0 ? "regression" : "nominal", seed_set, r->n_obs);
    print_json_fit(out, r);
    fprintf(out, "  \"candidates\": [");
    for (c = 0; c < PST_DIAG_CANDIDATES; c++) {
        const pst_diag_candidate *cd = &r->candidate[c];
        fprintf(out, "%s\n    {\"name\": \"%s\", \"criterion\": %.6g, \"heldout_rmse_deg\": %.6g, "
                     "\"rmse_deg\": %.6g, \"value\": %.6g, \"stderr\": %.6g, \"chi2\": %.6g, "
                     "\"p\": %.6g, \"ok\": %s, \"screened\": %s, \"fails\": [",
                c ? "," : "", cand_name(cd->effect), (double)cd->criterion,
                (double)cd->heldout_rmse_deg, (double)cd->rmse_deg, (double)cd->value,
                (double)cd->std_error, (double)r->candidate_chi2[c], (double)r->candidate_p[c],
                cd->status == PST_OK ? "true" : "false", cd->screened ? "true" : "false");
        if (cd->status == PST_OK) print_failed(out, r, c, 1);
        fprintf(out, "]}");
    }
    fprintf(out, "\n  ],\n  \"residuals\": [");
    c = 0;
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < s->nflex; f++)
            if (s->by_flex[d][f].n) {
                fprintf(out, "%s\n    {\"dof\": \"%s\", \"flexion_deg\": %g, \"mean_deg\": %.4f, "
                             "\"rms_deg\": %.4f, \"n\": %d}",
                        c++ ? "," : "", pst_dof_name((pst_dof)d), s->flex[f],
                        grp_mean(&s->by_flex[d][f]), grp_rms(&s->by_flex[d][f]),
                        s->by_flex[d][f].n);
            }
    fprintf(out, "\n  ],\n");
    print_json_cells(out, r);
    fprintf(out, "}\n");
}

/* SVG: one panel per dof; x torque, y angle; measured points, baseline (dashed)
 * and extended (solid) fitted curves per flexion. */
/* The SVG's plot frames: angle vs torque above, residual vs torque below. */
typedef struct svg_frame {
    double x0, y0, w, h;     /* pixels */
    double xmax, ylo, yhi;   /* data range: torque 0..xmax, value ylo..yhi */
} svg_frame;

static double svg_x(const svg_frame *f, double t) { return f->x0 + f->w * t / f->xmax; }
static double svg_y(const svg_frame *f, double v)
{
    return f->y0 + f->h * (f->yhi - v) / (f->yhi - f->ylo);
}

/* A tick step of 1, 2 or 5 times a power of ten giving at most 8 intervals. */
static double nice_step(double span)
{
    double p = pow(10.0, floor(log10(span / 8.0))), m;
    for (m = 1.0; m < 10.0 && span / (m * p) > 8.0;) m = m < 2.0 ? 2.0 : (m < 5.0 ? 5.0 : 10.0);
    return m * p;
}

/* Frame, gridlines and tick labels on both axes, the title above, the axis
 * titles. Tick loops are bounded: at most 8 intervals by nice_step (+1). */
static void svg_axes(FILE *out, const svg_frame *f, const char *title, const char *ylabel)
{
    double sx = nice_step(f->xmax), sy = nice_step(f->yhi - f->ylo), v;
    int k;
    fprintf(out, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#999\"/>\n",
            f->x0, f->y0, f->w, f->h);
    for (k = 0, v = 0.0; k <= 9 && v <= f->xmax + 1e-9 * sx; k++, v = k * sx)
        fprintf(out, "<line x1=\"%.1f\" y1=\"%g\" x2=\"%.1f\" y2=\"%g\" stroke=\"#e4e4e4\"/>"
                     "<text x=\"%.1f\" y=\"%g\" text-anchor=\"middle\">%g</text>\n",
                svg_x(f, v), f->y0, svg_x(f, v), f->y0 + f->h, svg_x(f, v), f->y0 + f->h + 12, v);
    for (k = 0, v = ceil(f->ylo / sy) * sy; k <= 9 && v <= f->yhi + 1e-9 * sy; k++, v += sy)
        fprintf(out, "<line x1=\"%g\" y1=\"%.1f\" x2=\"%g\" y2=\"%.1f\" stroke=\"%s\"/>"
                     "<text x=\"%g\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n",
                f->x0, svg_y(f, v), f->x0 + f->w, svg_y(f, v), fabs(v) < 1e-9 * sy ? "#aaa" : "#e4e4e4",
                f->x0 - 3, svg_y(f, v) + 4, fabs(v) < 1e-9 * sy ? 0.0 : v);
    fprintf(out, "<text x=\"%g\" y=\"%g\">%s</text>\n", f->x0, f->y0 - 6, title);
    fprintf(out, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">torque (N*m)</text>\n",
            f->x0 + f->w / 2, f->y0 + f->h + 26);
    fprintf(out, "<text transform=\"translate(%g,%g) rotate(-90)\" text-anchor=\"middle\">%s</text>\n",
            f->x0 - 30, f->y0 + f->h / 2, ylabel);
}

/* One fitted curve of dof d at flexion flex, in increasing torque (bounded:
 * n_obs passes over n_obs). */
static void svg_curve(FILE *out, const svg_frame *f, const pst_real *fit, int n, int d, double flex,
                      const char *colour, int dashed)
{
    double tprev = -1.0;
    int first = 1, i;
    fprintf(out, "<polyline fill=\"none\" stroke=\"%s\"%s points=\"", colour,
            dashed ? " stroke-dasharray=\"4 3\"" : "");
    for (;;) {
        double tnext = 1e300;
        int found = -1;
        for (i = 0; i < n; i++)
            if (obs[i].dof == d && (double)obs[i].flexion_deg == flex &&
                (double)obs[i].torque_Nm > tprev && (double)obs[i].torque_Nm < tnext) {
                tnext = (double)obs[i].torque_Nm;
                found = i;
            }
        if (found < 0) break;
        fprintf(out, "%s%.1f,%.1f", first ? "" : " ", svg_x(f, tnext), svg_y(f, (double)fit[found]));
        first = 0;
        tprev = tnext;
    }
    fprintf(out, "\"/>\n");
}

/* The ranges of the SVG: largest torque, angle range (10-degree multiples),
 * largest |residual| of either fit (at least 1 degree). */
static void svg_ranges(const pst_diagnose_result *r, double *tmax, double *amin, double *amax,
                       double *rmax)
{
    int i, k;
    *tmax = 0.0;
    *amin = 1e9;
    *amax = -1e9;
    *rmax = 1.0;
    for (i = 0; i < r->n_obs; i++) {
        const double m = (double)obs[i].angle_deg, b = (double)r->baseline_fitted_deg[i],
                     e = (double)r->extended_fitted_deg[i], v[3] = {m, b, e};
        if ((double)obs[i].torque_Nm > *tmax) *tmax = (double)obs[i].torque_Nm;
        for (k = 0; k < 3; k++) {
            if (v[k] < *amin) *amin = v[k];
            if (v[k] > *amax) *amax = v[k];
        }
        if (fabs(m - b) > *rmax) *rmax = fabs(m - b);
        if (fabs(m - e) > *rmax) *rmax = fabs(m - e);
    }
    *amin = floor(*amin / 10.0) * 10.0;
    *amax = ceil(*amax / 10.0) * 10.0;
    if (!(*amax > *amin)) *amax = *amin + 10.0;
    if (!(*tmax > 0.0)) *tmax = 1.0;
    *rmax = ceil(*rmax);
}

/* The panels of dof d: curves, measured points, then the residual panel with
 * measured - baseline (open) and measured - extended (filled) per point. */
static void svg_dof(FILE *out, const summary *s, const pst_diagnose_result *r, int d,
                    const svg_frame *top, const svg_frame *bottom)
{
    static const char *const colour[8] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                          "#66a61e", "#e6ab02", "#a6761d", "#666666"};
    char title[96];
    int f, i;
    snprintf(title, sizeof title, "%s", pst_dof_name((pst_dof)d));
    svg_axes(out, top, title, "angle (deg)");
    svg_axes(out, bottom, "residual: measured - fit", "residual (deg)");
    for (f = 0; f < s->nflex && f < 8; f++) {
        svg_curve(out, top, r->baseline_fitted_deg, r->n_obs, d, s->flex[f], colour[f], 1);
        svg_curve(out, top, r->extended_fitted_deg, r->n_obs, d, s->flex[f], colour[f], 0);
        for (i = 0; i < r->n_obs; i++) {
            double t = (double)obs[i].torque_Nm, m = (double)obs[i].angle_deg;
            if (obs[i].dof != d || (double)obs[i].flexion_deg != s->flex[f]) continue;
            fprintf(out, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.2\" fill=\"%s\"/>\n", svg_x(top, t),
                    svg_y(top, m), colour[f]);
            fprintf(out, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.2\" fill=\"none\" stroke=\"%s\"/>"
                         "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.6\" fill=\"%s\"/>\n",
                    svg_x(bottom, t), svg_y(bottom, m - (double)r->baseline_fitted_deg[i]), colour[f],
                    svg_x(bottom, t), svg_y(bottom, m - (double)r->extended_fitted_deg[i]), colour[f]);
        }
        fprintf(out, "<text x=\"%g\" y=\"%g\" fill=\"%s\">%g deg</text>\n", top->x0 + 6,
                top->y0 + 14 + 12 * f, colour[f], s->flex[f]);
    }
}

static int write_svg(const char *path, const summary *s, const pst_diagnose_result *r)
{
    FILE *out = cli_output_open("diagnose", path);
    int d, panels = 0, p = 0;
    double tmax, amin, amax, rmax;
    const double pw = 360.0, ph = 300.0, rh = 120.0, m = 60.0;
    if (out == NULL) return -1;
    for (d = 0; d < PST_DOF_COUNT; d++) panels += s->dof[d].n > 0;
    svg_ranges(r, &tmax, &amin, &amax, &rmax);
    fprintf(out, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                 "font-family=\"sans-serif\" font-size=\"11\">\n",
            panels * (pw + m) + m, ph + rh + 3 * m + 30);
    fprintf(out, "<text x=\"%g\" y=\"16\">measured (points), baseline fit (dashed; residual: open), "
                 "extended fit: %s (solid; residual: filled); colour = flexion; verdict: %s</text>\n",
            m, cand_name(r->cause), verdict_name(r->verdict));
    for (d = 0; d < PST_DOF_COUNT; d++) {
        svg_frame top, bottom;
        if (!s->dof[d].n) continue;
        top.x0 = bottom.x0 = m + p * (pw + m);
        top.y0 = m;
        bottom.y0 = m + ph + m;
        top.w = bottom.w = pw;
        top.h = ph;
        bottom.h = rh;
        top.xmax = bottom.xmax = tmax;
        top.ylo = amin;
        top.yhi = amax;
        bottom.ylo = -rmax;
        bottom.yhi = rmax;
        svg_dof(out, s, r, d, &top, &bottom);
        p++;
    }
    fprintf(out, "</svg>\n");
    return cli_output_close("diagnose", out, path);
}

/* The command line of diagnose. */
typedef struct diag_args {
    const char *path, *format, *svg, *noise, *ofile;
    double noise_deg;                        /* 0 unless noise */
    int mode;                                /* 0 text, 1 json, 2 params */
} diag_args;

/* One "--name VALUE" / "--name=VALUE" option into *dst (once). 1 matched, 0 not, -1 error. */
static int diag_option(int argc, char **argv, int *k, const char *name, const char **dst)
{
    size_t len = strlen(name);
    const char *a = argv[*k];
    if (strncmp(a, "--", 2) != 0 || strncmp(a + 2, name, len) != 0 ||
        (a[2 + len] != '\0' && a[2 + len] != '='))
        return 0;
    if (*dst != NULL) {
        cli_error("diagnose: --%s given twice", name);
        return -1;
    }
    return cli_option_value("diagnose", argc, argv, k, name, dst) != 0 ? -1 : 1;
}

/* 0, 1 for --help (printed), -1 for a usage error (message printed). */
static int diag_parse(int argc, char **argv, diag_args *o)
{
    static const char *const names[3] = {"format", "noise", "svg"};
    int k, j;
    memset(o, 0, sizeof *o);
    for (k = 0; k < argc; k++)
        if (strcmp(argv[k], "--help") == 0 || strcmp(argv[k], "-h") == 0) {
            printf(CMD_DIAGNOSE_USAGE);
            return 1;
        }
    for (k = 0; k < argc; k++) {
        const char **dst[3];
        int got = 0;
        dst[0] = &o->format;
        dst[1] = &o->noise;
        dst[2] = &o->svg;
        for (j = 0; j < 3 && got == 0; j++) got = diag_option(argc, argv, &k, names[j], dst[j]);
        if (got < 0) return -1;
        if (got > 0) continue;
        if (strcmp(argv[k], "-o") == 0) {
            if (o->ofile != NULL || k + 1 >= argc) {
                cli_error("diagnose: -o %s", o->ofile != NULL ? "given twice" : "needs a file name");
                return -1;
            }
            o->ofile = argv[++k];
        } else if (strncmp(argv[k], "--", 2) == 0 || o->path != NULL) {
            cli_error("diagnose: unexpected argument \"%s\" (see pst diagnose --help)", argv[k]);
            return -1;
        } else {
            o->path = argv[k];
        }
    }
    if (o->path == NULL) {
        cli_error("diagnose: a measured FILE is required");
        return -1;
    }
    if (o->noise != NULL &&
        (cli_parse_double(o->noise, &o->noise_deg) != CLI_NUM_OK ||
         !(o->noise_deg >= (double)PST_CALIB_NOISE_MIN_DEG) || !(o->noise_deg <= 45.0))) {
        cli_error("diagnose: --noise must be a number of degrees in [%g, 45], not \"%.*s%s\"",
                  (double)PST_CALIB_NOISE_MIN_DEG, CLI_CLIP(o->noise));
        return -1;
    }
    if (o->format != NULL && strcmp(o->format, "params") == 0) {
        o->mode = 2;
        return 0;
    }
    if (o->format != NULL && strcmp(o->format, "text") != 0 && strcmp(o->format, "json") != 0) {
        cli_error("diagnose: --format must be text, json or params, not \"%.*s%s\"", CLI_CLIP(o->format));
        return -1;
    }
    return cli_parse_text_json("diagnose", o->format, &o->mode) != 0 ? -1 : 0;
}

/* The params file of the verdict's model: the extended fit for a cause (the
 * twist and wrap-radius effects folded into twist_deg and head_diameter_mm),
 * the baseline fit otherwise. An effect a params file cannot carry (it acts in
 * the laxity solve) and a model the verdict rejects are said on stderr and in
 * a remark of the file, never dropped silently. */
static int diag_params(const char *cmd_path, const char *ofile, const pst_geometry *g,
                       const pst_diagnose_result *r)
{
    pst_capsule_params p = r->baseline_params;
    pst_geometry ge = *g;
    pst_effects fx = r->extended_effects;
    char remark[160] = "";
    double pcs[MSR_PCS];
    int k, has = measured.has_pcs, rc;
    if (r->cause == PST_DIAG_GEOMETRY) { /* the fitted scores: the file's pcs, for the write */
        for (k = 0; k < MSR_PCS; k++) {
            pcs[k] = measured.pcs[k];
            measured.pcs[k] = (double)r->geometry_scores[k];
        }
        measured.has_pcs = 1;
        p = r->extended_params;
    } else if (r->verdict == PST_DIAG_CAUSE) {
        pst_real value = PST_R(0.0);
        if (pst_effects_apply(&r->extended_params, g, &fx, &p, &ge) != PST_OK ||
            pst_effects_get(&fx, r->cause, &value) != PST_OK) {
            cli_error("%s: diagnose: the extended model's parameters: cannot build them", cmd_path);
            return -1;
        }
        if (value != PST_R(0.0) && r->cause != PST_EFFECT_TWIST && r->cause != PST_EFFECT_WRAP_RADIUS)
            snprintf(remark, sizeof remark, "the cause %s = %.6g %s is not carried by a params file",
                     cand_name(r->cause), (double)value, cand_unit(r->cause));
    } else if (r->verdict == PST_DIAG_UNEXPLAINED) {
        snprintf(remark, sizeof remark, "verdict unexplained: these params are the baseline fit, "
                 "which does not reach the noise");
    }
    if (remark[0] != '\0') cli_error("%s: warning: %s", cmd_path, remark);
    rc = msr_write_params("diagnose", ofile, &measured, &p, (double)ge.wrap_diameter,
                          remark[0] != '\0' ? remark : NULL);
    if (r->cause == PST_DIAG_GEOMETRY) {
        for (k = 0; k < MSR_PCS; k++) measured.pcs[k] = pcs[k];
        measured.has_pcs = has;
    }
    return rc;
}

/* The fit, from the regression seed, else (when that start fails) the nominal params. */
static int diag_run(const diag_args *o, const pst_geometry *g, int *seed_set)
{
    pst_capsule_params start;
    pst_diagnose_options opt;
    pst_real pcs[PST_SHAPE_MODES];
    int k, rc;
    for (k = 0; k < PST_SHAPE_MODES; k++) pcs[k] = (pst_real)measured.pcs[k];
    msr_observations(&measured, obs);
    cli_regression_seed(obs, measured.n, pcs, &start, seed_set);
    memset(&opt, 0, sizeof opt);
    opt.side = measured.side;
    for (k = 0; k < PST_SHAPE_MODES; k++) opt.pcs[k] = pcs[k]; /* the geometry candidate's centre */
    opt.noise_deg = (pst_real)(o->noise != NULL ? o->noise_deg : measured.noise_deg); /* 0: estimated */
    rc = pst_diagnose(g, &start, obs, measured.n, &opt, &work, &result);
    if (rc != PST_OK && *seed_set > 0) {
        pst_capsule_params_nominal(&start);
        *seed_set = 0;
        rc = pst_diagnose(g, &start, obs, measured.n, &opt, &work, &result);
    }
    if (rc == PST_E_ARG)
        cli_error("%s: diagnose: too few measurements outside a held-out fold (each fold must "
                  "leave at least %d to fit)", o->path, PST_CALIB_PARAMS + 2);
    else if (rc != PST_OK)
        cli_error("%s: diagnose: %s", o->path, pst_strerror(rc));
    return rc == PST_OK ? 0 : -1;
}

int cmd_diagnose(int argc, char **argv)
{
    diag_args o;
    pst_geometry g;
    static summary sum;
    int seed_set = 0, rc = diag_parse(argc, argv, &o);
    if (rc != 0) return rc > 0 ? CLI_EXIT_OK : CLI_EXIT_USAGE;
    if (msr_read_file(o.path, &measured) != 0) return CLI_EXIT_DATA;
    if (measured.n > PST_CALIB_MAX_OBS || measured.n <= PST_CALIB_PARAMS) {
        cli_error("%s: %u measurements; diagnose takes %d to %d", o.path, measured.n,
                  PST_CALIB_PARAMS + 1, PST_CALIB_MAX_OBS);
        return CLI_EXIT_DATA;
    }
    if (msr_geometry(&measured, o.path, &g) != 0) return CLI_EXIT_DATA;
    if (diag_run(&o, &g, &seed_set) != 0) return CLI_EXIT_DATA;
    summarise(result.baseline_fitted_deg, measured.n, &sum);
    if (o.svg != NULL && write_svg(o.svg, &sum, &result) != 0) return CLI_EXIT_DATA;
    if (o.ofile != NULL && diag_params(o.path, o.ofile, &g, &result) != 0) return CLI_EXIT_DATA;
    if (o.mode == 2) return diag_params(o.path, NULL, &g, &result) != 0 ? CLI_EXIT_DATA : CLI_EXIT_OK;
    if (o.mode == 1) print_json(stdout, o.path, &sum, &result, seed_set);
    else print_text(stdout, o.path, &sum, &result, seed_set);
    return CLI_EXIT_OK;
}
