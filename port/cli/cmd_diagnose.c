/* cmd_diagnose.c - `pst diagnose FILE [--format text|json] [--svg FILE]`:
 * baseline calibration, residuals, the extensions of pst_effects.h compared by
 * BIC and held-out prediction (pst_diagnose.h), the named cause and the gain. */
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
    fprintf(out, ". %s: %s", r->cause == PST_EFFECT_NONE ? "Verdict" : "Cause",
            cause_text(r->cause));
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
    fprintf(out, "\n");
    reading(out, s, r);
    fprintf(out, "\ncandidates (one parameter each; held-out split: %s, %d folds, %d points):\n",
            split_text(r), r->folds, r->heldout_points);
    fprintf(out, "  %-17s %9s %9s %10s %12s %10s\n", "name", "RMSE", "BIC", "dBIC", "held-out",
                 "estimate");
    fprintf(out, "  %-17s %9.3f %9.1f %10s %12.3f\n", "none (baseline)",
            (double)r->baseline_rmse_deg, (double)r->baseline_criterion, "",
            (double)r->heldout_baseline_rmse_deg);
    for (c = 0; c < PST_DIAG_CANDIDATES; c++) {
        const pst_diag_candidate *cd = &r->candidate[c];
        if (cd->status != PST_OK) {
            fprintf(out, "  %-17s failed: %s\n", pst_effect_name(cd->effect), pst_strerror(cd->status));
            continue;
        }
        fprintf(out, "  %-17s %9.3f %9.1f %10.1f %12.3f %10.4g +- %.2g %s\n",
                pst_effect_name(cd->effect), (double)cd->rmse_deg, (double)cd->criterion,
                (double)(cd->criterion - r->baseline_criterion), (double)cd->heldout_rmse_deg,
                (double)cd->value, (double)cd->std_error, pst_effect_unit(cd->effect));
    }
    fprintf(out, "\ncause: %s", pst_effect_name(r->cause));
    if (r->cause != PST_EFFECT_NONE)
        fprintf(out, " = %.4g +- %.2g %s", (double)r->effect_value, (double)r->effect_std_error,
                pst_effect_unit(r->cause));
    fprintf(out, "\n  rule: lowest BIC, more than %g below the baseline, and held-out RMSE at least "
                 "%g%% below the baseline's\n",
            (double)PST_DIAG_BIC_MARGIN, 100.0 * (double)PST_DIAG_MIN_HELDOUT_GAIN);
    fprintf(out, "extended fit: RMSE %.3f deg (baseline %.3f); held-out %.3f deg (baseline %.3f), "
                 "gain %.1f%%\n",
            (double)r->extended_rmse_deg, (double)r->baseline_rmse_deg,
            (double)r->heldout_extended_rmse_deg, (double)r->heldout_baseline_rmse_deg,
            r->heldout_baseline_rmse_deg > 0
                ? 100.0 * (1.0 - (double)r->heldout_extended_rmse_deg /
                                     (double)r->heldout_baseline_rmse_deg)
                : 0.0);
}

static void json_str(FILE *out, const char *s) { fprintf(out, "\"%s\"", s); }

static void print_json(FILE *out, const char *path, const summary *s, const pst_diagnose_result *r,
                       int seed_set)
{
    int c, d, f;
    (void)path;
    fprintf(out, "{\n  \"cause\": ");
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
    fprintf(out, "  \"candidates\": [");
    for (c = 0; c < PST_DIAG_CANDIDATES; c++) {
        const pst_diag_candidate *cd = &r->candidate[c];
        fprintf(out, "%s\n    {\"name\": \"%s\", \"criterion\": %.6g, \"heldout_rmse_deg\": %.6g, "
                     "\"rmse_deg\": %.6g, \"value\": %.6g, \"stderr\": %.6g, \"ok\": %s}",
                c ? "," : "", pst_effect_name(cd->effect), (double)cd->criterion,
                (double)cd->heldout_rmse_deg, (double)cd->rmse_deg, (double)cd->value,
                (double)cd->std_error, cd->status == PST_OK ? "true" : "false");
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
    fprintf(out, "\n  ]\n}\n");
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

int cmd_diagnose(int argc, char **argv)
{
    const char *path = NULL, *format = NULL, *svg = NULL;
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
    if (msr_read_file(path, &measured) != 0) return CLI_EXIT_DATA;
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
