/* cmd_diagnose.c - `pst diagnose FILE [--noise DEG] [--format text|json] [--svg FILE]`:
 * baseline calibration, residuals, the extensions of pst_effects.h compared by
 * BIC and held-out prediction (pst_diagnose.h), the goodness of fit against
 * the measurement noise, outlier rows, the verdict (adequate, a named cause,
 * or unexplained with the residual's shape) and the gain.
 * The noise: --noise, else a "# noise_deg=D" line of the file (read here and
 * blanked before the measured-file reader sees the file), else estimated. */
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

static const char *cause_text(int e)
{
    switch (e) {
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
    else if (r->verdict == PST_DIAG_UNEXPLAINED)
        fprintf(out, ". Verdict: unexplained, no candidate fits within the noise (closest %s, "
                     "p = %.3g): the model is wrong in a way it cannot name",
                pst_effect_name(r->closest),
                r->closest > 0 ? (double)r->candidate_p[r->closest - 1] : 0.0);
    else
        fprintf(out, ". Cause: %s", cause_text(r->cause));
    if (r->cause != PST_EFFECT_NONE)
        fprintf(out, " (BIC %.1f below the baseline; held-out RMSE %.2f -> %.2f deg)",
                (double)(r->baseline_criterion - r->candidate[r->cause - 1].criterion),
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
            fprintf(out, "  %-17s failed: %s\n", pst_effect_name(cd->effect), pst_strerror(cd->status));
            continue;
        }
        if (cd->heldout_rmse_deg > PST_R(0.0)) /* 0: not predicted (BIC not past the margin) */
            snprintf(held, sizeof held, "%.3f", (double)cd->heldout_rmse_deg);
        else
            snprintf(held, sizeof held, "-");
        fprintf(out, "  %-17s %9.3f %9.1f %10.1f %12s %9.1f %9.2g  %.4g +- %.2g %s\n",
                pst_effect_name(cd->effect), (double)cd->rmse_deg, (double)cd->criterion,
                (double)(cd->criterion - r->baseline_criterion), held,
                (double)r->candidate_chi2[c], (double)r->candidate_p[c], (double)cd->value,
                (double)cd->std_error, pst_effect_unit(cd->effect));
    }
    fprintf(out, "\nverdict: %s", verdict_name(r->verdict));
    if (r->verdict == PST_DIAG_UNEXPLAINED)
        fprintf(out, " (no model fits within the noise; closest: %s, chi2 %.1f, p = %.3g)",
                pst_effect_name(r->closest),
                r->closest > 0 ? (double)r->candidate_chi2[r->closest - 1] : 0.0,
                r->closest > 0 ? (double)r->candidate_p[r->closest - 1] : 0.0);
    fprintf(out, "\ncause: %s", pst_effect_name(r->cause));
    if (r->cause != PST_EFFECT_NONE)
        fprintf(out, " = %.4g +- %.2g %s", (double)r->effect_value, (double)r->effect_std_error,
                pst_effect_unit(r->cause));
    fprintf(out, "\n  rule: lowest BIC, more than %g below the baseline, held-out RMSE at least "
                 "%g%% below the baseline's, and its fit within the noise (p >= %g)\n",
            (double)PST_DIAG_BIC_MARGIN, 100.0 * (double)PST_DIAG_MIN_HELDOUT_GAIN,
            (double)PST_DIAG_ALPHA);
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
    fprintf(out, "  \"closest\": {\"name\": \"%s\", \"chi2\": %.6g, \"p\": %.6g},\n",
            pst_effect_name(r->closest),
            r->closest > 0 ? (double)r->candidate_chi2[r->closest - 1] : 0.0,
            r->closest > 0 ? (double)r->candidate_p[r->closest - 1] : 0.0);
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
    json_str(out, pst_effect_name(r->cause));
    fprintf(out, ",\n  \"effect_estimate\": {\"value\": %.6g, \"stderr\": %.6g},\n",
            (double)r->effect_value, (double)r->effect_std_error);
    fprintf(out, "  \"effect_unit\": \"%s\",\n", pst_effect_unit(r->cause));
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
                     "\"p\": %.6g, \"ok\": %s}",
                c ? "," : "", pst_effect_name(cd->effect), (double)cd->criterion,
                (double)cd->heldout_rmse_deg, (double)cd->rmse_deg, (double)cd->value,
                (double)cd->std_error, (double)r->candidate_chi2[c], (double)r->candidate_p[c],
                cd->status == PST_OK ? "true" : "false");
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
static int write_svg(const char *path, const summary *s, const pst_diagnose_result *r)
{
    static const char *const colour[8] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                          "#66a61e", "#e6ab02", "#a6761d", "#666666"};
    FILE *out = fopen(path, "w");
    int d, f, panels = 0, p = 0, pass;
    double tmax = 0.0, amin = 1e9, amax = -1e9;
    const double pw = 360.0, ph = 300.0, m = 45.0;
    unsigned i;
    if (out == NULL) {
        cli_error("diagnose: --svg %s: cannot open for writing", path);
        return -1;
    }
    for (d = 0; d < PST_DOF_COUNT; d++) panels += s->dof[d].n > 0;
    for (i = 0; i < (unsigned)r->n_obs; i++) {
        const double v[3] = {(double)obs[i].angle_deg, (double)r->baseline_fitted_deg[i],
                       (double)r->extended_fitted_deg[i]};
        int k;
        if ((double)obs[i].torque_Nm > tmax) tmax = (double)obs[i].torque_Nm;
        for (k = 0; k < 3; k++) {
            if (v[k] < amin) amin = v[k];
            if (v[k] > amax) amax = v[k];
        }
    }
    amin = floor(amin / 10.0) * 10.0;
    amax = ceil(amax / 10.0) * 10.0;
    if (!(amax > amin)) amax = amin + 10.0;
    if (!(tmax > 0.0)) tmax = 1.0;
    fprintf(out, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                 "font-family=\"sans-serif\" font-size=\"11\">\n",
            panels * (pw + m) + m, ph + 2 * m + 20);
    fprintf(out, "<text x=\"%g\" y=\"16\">measured (points), baseline fit (dashed), extended fit: %s "
                 "(solid); colour = flexion</text>\n",
            m, pst_effect_name(r->cause));
    for (d = 0; d < PST_DOF_COUNT; d++) {
        double x0, y0;
        if (!s->dof[d].n) continue;
        x0 = m + p * (pw + m);
        y0 = m;
        p++;
        fprintf(out, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" "
                     "stroke=\"#999\"/>\n", x0, y0, pw, ph);
        fprintf(out, "<text x=\"%g\" y=\"%g\">%s: angle (deg, %g..%g) vs torque (N*m, 0..%g)</text>\n",
                x0, y0 - 6, pst_dof_name((pst_dof)d), amin, amax, tmax);
        for (f = 0; f < s->nflex && f < 8; f++) {
            for (pass = 0; pass < 2; pass++) {
                const pst_real *fit = pass ? r->extended_fitted_deg : r->baseline_fitted_deg;
                double tprev = -1.0;
                int first = 1;
                fprintf(out, "<polyline fill=\"none\" stroke=\"%s\"%s points=\"", colour[f],
                        pass ? "" : " stroke-dasharray=\"4 3\"");
                /* points in increasing torque (bounded: n_obs passes over n_obs) */
                for (;;) {
                    double tnext = 1e300;
                    int found = -1;
                    for (i = 0; i < (unsigned)r->n_obs; i++)
                        if (obs[i].dof == d && (double)obs[i].flexion_deg == s->flex[f] &&
                            (double)obs[i].torque_Nm > tprev && (double)obs[i].torque_Nm < tnext) {
                            tnext = (double)obs[i].torque_Nm;
                            found = (int)i;
                        }
                    if (found < 0) break;
                    fprintf(out, "%s%.1f,%.1f", first ? "" : " ", x0 + pw * tnext / tmax,
                            y0 + ph * (amax - (double)fit[found]) / (amax - amin));
                    first = 0;
                    tprev = tnext;
                }
                fprintf(out, "\"/>\n");
            }
            for (i = 0; i < (unsigned)r->n_obs; i++)
                if (obs[i].dof == d && (double)obs[i].flexion_deg == s->flex[f])
                    fprintf(out, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.2\" fill=\"%s\"/>\n",
                            x0 + pw * (double)obs[i].torque_Nm / tmax,
                            y0 + ph * (amax - (double)obs[i].angle_deg) / (amax - amin), colour[f]);
            fprintf(out, "<text x=\"%g\" y=\"%g\" fill=\"%s\">%g deg</text>\n", x0 + 6,
                    y0 + 14 + 12 * f, colour[f], s->flex[f]);
        }
    }
    fprintf(out, "</svg>\n");
    if (fclose(out) != 0) {
        cli_error("diagnose: --svg %s: write failed", path);
        return -1;
    }
    return 0;
}

/* A "# noise_deg=D" line (blanks allowed around the key and the value):
 * 1 with *value set, 0 for another line, -1 (message printed) for a bad value. */
static int noise_line(const char *line, const char *path, unsigned long lineno, double *value)
{
    char buf[256], *key, *eq, *val;
    size_t len = strlen(line);
    if (line[0] != '#' || len >= sizeof buf) return 0;
    memcpy(buf, line + 1, len);
    buf[strcspn(buf, "\r\n")] = '\0';
    if ((eq = strchr(buf, '=')) == NULL) return 0;
    *eq = '\0';
    key = cli_trim(buf);
    if (strcmp(key, "noise_deg") != 0) return 0;
    val = cli_trim(eq + 1);
    if (cli_parse_double(val, value) != CLI_NUM_OK || !(*value > 0.0) || *value > 45.0) {
        cli_error("%s:%lu: noise_deg: \"%s\" is not a number in (0, 45] degrees", path, lineno, val);
        return -1;
    }
    return 1;
}

/* The measured file with its "# noise_deg=" line read here (*noise, 0 when
 * absent) and blanked to "#" for the measured-file reader (line numbers kept). */
static int read_measured(const char *path, msr_data *d, double *noise)
{
    char line[4096];
    unsigned long lineno = 0;
    int at_start = 1, rc, seen = 0, bad = 0;
    FILE *in = fopen(path, "rb"), *tmp;
    *noise = 0.0;
    if (in == NULL) return msr_read_file(path, d); /* the reader's own message */
    if ((tmp = tmpfile()) == NULL) {
        fclose(in);
        cli_error("%s: cannot make a temporary copy", path);
        return -1;
    }
    while (!bad && fgets(line, sizeof line, in) != NULL) { /* bound: the file's length */
        int got = 0;
        size_t len = strlen(line);
        if (at_start) {
            lineno++;
            got = noise_line(line, path, lineno, noise);
            if (got < 0) bad = 1;
            if (got > 0 && seen++) {
                cli_error("%s:%lu: duplicate header key noise_deg", path, lineno);
                bad = 1;
            }
        }
        fputs(got > 0 ? "#\n" : line, tmp);
        at_start = len > 0 && line[len - 1] == '\n';
    }
    fclose(in);
    if (bad || ferror(tmp)) {
        fclose(tmp);
        return -1;
    }
    rewind(tmp);
    rc = msr_read_stream(tmp, path, d);
    fclose(tmp);
    return rc;
}

int cmd_diagnose(int argc, char **argv)
{
    const char *path = NULL, *format = NULL, *svg = NULL, *noise_arg = NULL;
    double noise_file = 0.0, noise_opt = 0.0;
    pst_geometry g;
    pst_capsule_params start;
    pst_diagnose_options opt;
    pst_real pcs[PST_SHAPE_MODES];
    static summary sum;
    int json = 0, k, rc, seed_set = 0;
    unsigned i;
    for (k = 0; k < argc; k++) {
        const char *a = argv[k];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf(CMD_DIAGNOSE_USAGE);
            return CLI_EXIT_OK;
        }
        if (strcmp(a, "--format") == 0 || strncmp(a, "--format=", 9) == 0) {
            if (format != NULL) {
                cli_error("diagnose: --format given twice");
                return CLI_EXIT_USAGE;
            }
            if (cli_option_value("diagnose", argc, argv, &k, "format", &format) != 0) return CLI_EXIT_USAGE;
        } else if (strcmp(a, "--noise") == 0 || strncmp(a, "--noise=", 8) == 0) {
            if (noise_arg != NULL) {
                cli_error("diagnose: --noise given twice");
                return CLI_EXIT_USAGE;
            }
            if (cli_option_value("diagnose", argc, argv, &k, "noise", &noise_arg) != 0)
                return CLI_EXIT_USAGE;
            if (cli_parse_double(noise_arg, &noise_opt) != CLI_NUM_OK || !(noise_opt > 0.0) ||
                noise_opt > 45.0) {
                cli_error("diagnose: --noise \"%s\": a number in (0, 45] degrees", noise_arg);
                return CLI_EXIT_USAGE;
            }
        } else if (strcmp(a, "--svg") == 0 || strncmp(a, "--svg=", 6) == 0) {
            if (svg != NULL) {
                cli_error("diagnose: --svg given twice");
                return CLI_EXIT_USAGE;
            }
            if (cli_option_value("diagnose", argc, argv, &k, "svg", &svg) != 0) return CLI_EXIT_USAGE;
        } else if (strncmp(a, "--", 2) == 0 || path != NULL) {
            cli_error("diagnose: unexpected argument \"%s\" (see pst diagnose --help)", a);
            return CLI_EXIT_USAGE;
        } else {
            path = a;
        }
    }
    if (path == NULL) {
        cli_error("diagnose: a measured FILE is required");
        return CLI_EXIT_USAGE;
    }
    if (cli_parse_text_json("diagnose", format, &json) != 0) return CLI_EXIT_USAGE;
    if (read_measured(path, &measured, &noise_file) != 0) return CLI_EXIT_DATA;
    if (measured.n > PST_CALIB_MAX_OBS || measured.n <= PST_CALIB_PARAMS) {
        cli_error("%s: %u measurements; diagnose takes %d to %d", path, measured.n,
                  PST_CALIB_PARAMS + 1, PST_CALIB_MAX_OBS);
        return CLI_EXIT_DATA;
    }
    pst_geometry_nominal(&g);
    if (measured.has_head) g.wrap_diameter = (pst_real)measured.head_diameter_mm;
    for (k = 0; k < PST_SHAPE_MODES; k++) pcs[k] = (pst_real)measured.pcs[k];
    if (measured.has_pcs) {
        int any = 0;
        for (k = 0; k < PST_SHAPE_MODES; k++) any |= pcs[k] != PST_R(0.0);
        if (any && (rc = pst_shape_geometry(pcs, g.wrap_diameter, &g)) != PST_OK) {
            cli_error("%s: pcs: %s", path, pst_strerror(rc));
            return CLI_EXIT_DATA;
        }
    }
    for (i = 0; i < measured.n; i++) {
        obs[i].dof = measured.row[i].dof;
        obs[i].flexion_deg = (pst_real)measured.row[i].flexion_deg;
        obs[i].torque_Nm = (pst_real)measured.row[i].torque_Nm;
        obs[i].angle_deg = (pst_real)measured.row[i].angle_deg;
    }
    cli_regression_seed(obs, measured.n, pcs, &start, &seed_set);
    memset(&opt, 0, sizeof opt);
    opt.side = measured.side;
    opt.noise_deg = (pst_real)(noise_arg != NULL ? noise_opt : noise_file); /* 0: estimated */
    rc = pst_diagnose(&g, &start, obs, measured.n, &opt, &work, &result);
    if (rc != PST_OK && seed_set > 0) { /* the regression start failed: the nominal one */
        pst_capsule_params_nominal(&start);
        seed_set = 0;
        rc = pst_diagnose(&g, &start, obs, measured.n, &opt, &work, &result);
    }
    if (rc == PST_E_ARG) {
        cli_error("%s: diagnose: too few measurements outside a held-out fold (each fold must "
                  "leave at least %d to fit)", path, PST_CALIB_PARAMS + 2);
        return CLI_EXIT_DATA;
    }
    if (rc != PST_OK) {
        cli_error("%s: diagnose: %s", path, pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    summarise(result.baseline_fitted_deg, measured.n, &sum);
    if (svg != NULL && write_svg(svg, &sum, &result) != 0) return CLI_EXIT_DATA;
    if (json) print_json(stdout, path, &sum, &result, seed_set);
    else print_text(stdout, path, &sum, &result, seed_set);
    return CLI_EXIT_OK;
}
