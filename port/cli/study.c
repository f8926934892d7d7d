/* SPDX-License-Identifier: BSD-3-Clause */
/* study.c - pst predict, pst shape, pst validate (Chapter 4). */
#include "study.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "measured.h"
#include "output.h"
#include "regress.h"

void study_metric_name(int metric, char buf[24])
{
    int dof = metric / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES);
    int f = metric / PST_METRIC_TORQUES % PST_METRIC_FLEXIONS, q = metric % PST_METRIC_TORQUES;
    /* flexions and torques are small whole numbers */
    snprintf(buf, 24, "%s_%d_%d", pst_dof_name((pst_dof)dof), (int)pst_metric_flexion_deg[f],
             (int)pst_metric_torque_Nm[q]);
}

/* tiny negative values print as -0.00; show them as 0 */
static double tidy(double x) { return fabs(x) < 0.005 ? 0.0 : x; }

static int find_index(const pst_real *list, int n, double v)
{
    int i;
    for (i = 0; i < n; i++)
        if ((double)list[i] == v) return i;
    return -1;
}

/* The metric index of a measured row; -2 when the row is at no metric's
 * flexion and torque (ignored), -1 after the message (given twice). */
static int row_metric(const msr_row *r, const char *name, int present[PST_METRIC_COUNT])
{
    int f = find_index(pst_metric_flexion_deg, PST_METRIC_FLEXIONS, r->flexion_deg);
    int q = find_index(pst_metric_torque_Nm, PST_METRIC_TORQUES, r->torque_Nm), idx;
    if (f < 0 || q < 0) return -2;
    idx = (r->dof * PST_METRIC_FLEXIONS + f) * PST_METRIC_TORQUES + q;
    if (present[idx]) {
        cli_error("%s:%lu: %s at %g deg, %g N*m given twice", name, r->line,
                  pst_dof_name((pst_dof)r->dof), r->flexion_deg, r->torque_Nm);
        return -1;
    }
    return idx;
}

static msr_data laxity_rows; /* 50 KB: static, not on the stack */

static int laxity_from_rows(const msr_data *d, const char *name, pst_real angle[PST_METRIC_COUNT],
                            int present[PST_METRIC_COUNT])
{
    unsigned i, ignored = 0;
    int idx;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        present[i] = 0;
        angle[i] = PST_R(0.0);
    }
    if (d->n_unreached > MSR_MAX_UNREACHED) {
        cli_error("%s: more than %d rows not reached", name, MSR_MAX_UNREACHED);
        return -1;
    }
    for (i = 0; i < d->n + d->n_unreached; i++) {
        const msr_row *r = i < d->n ? &d->row[i] : &d->unreached[i - d->n];
        if ((idx = row_metric(r, name, present)) == -1) return -1;
        if (idx == -2) {
            ignored++;
            continue;
        }
        angle[idx] = i < d->n ? (pst_real)r->angle_deg : PST_R(0.0);
        present[idx] = i < d->n ? 1 : 2;
    }
    if (ignored > 0)
        cli_error("%s: note: %u rows are not at a metric's flexion (0, 30, 45, 60, 90 deg) and "
                  "torque (1, 5 N*m); the regression reads none of them", name, ignored);
    return 0;
}

int study_read_laxity(const char *path, pst_real angle[PST_METRIC_COUNT],
                      int present[PST_METRIC_COUNT])
{
    if (msr_read_file(path, &laxity_rows) != 0) return -1;
    return laxity_from_rows(&laxity_rows, strcmp(path, "-") == 0 ? "<stdin>" : path, angle, present);
}

int study_read_laxity_stream(FILE *in, const char *path, pst_real angle[PST_METRIC_COUNT],
                             int present[PST_METRIC_COUNT])
{
    if (msr_read_stream(in, path, &laxity_rows) != 0) return -1;
    return laxity_from_rows(&laxity_rows, path, angle, present);
}

static void param_name(int o, char buf[8]) { snprintf(buf, 8, "%c%d", o < PST_SECTORS ? 'k' : 'p', o % PST_SECTORS + 1); }

static void term_name(const int *metric, unsigned n, int j, char buf[24])
{
    if (j < (int)n) study_metric_name(metric[j], buf);
    else snprintf(buf, 24, "pc%d", j - (int)n + 1);
}

/* The self-check's parameters not informed by the laxity, space-separated
 * (JSON: quoted, comma-separated). */
static void print_uninformed(const pst_prediction_check *c, int json)
{
    char name[8];
    int o, k = 0;
    for (o = 0; o < PST_PREDICT_OUTPUTS; o++)
        if (c->uninformed[o]) {
            param_name(o, name);
            printf(json ? "%s\"%s\"" : "%s%s", k++ ? (json ? ", " : " ") : "", name);
        }
}

static void print_check_json(const pst_prediction_check *c)
{
    char name[24];
    if (c->worst_metric >= 0) study_metric_name(c->worst_metric, name);
    printf(", \"self_check\": {\"rms_deg\": %.4f, \"max_abs_deg\": %.4f, \"worst_metric\": %s%s%s, "
           "\"n_compared\": %d, \"n_unreached\": %d, \"buildable\": %s, \"threshold_deg\": %g, "
           "\"unreliable\": %s, \"uninformed\": [",
           (double)c->rms_deg, (double)c->max_abs_deg, c->worst_metric >= 0 ? "\"" : "",
           c->worst_metric >= 0 ? name : "null", c->worst_metric >= 0 ? "\"" : "", c->n_compared,
           c->n_unreached, c->buildable ? "true" : "false", (double)PST_PREDICT_CHECK_RMS_DEG,
           c->unreliable ? "true" : "false");
    print_uninformed(c, 1);
    printf("]}");
}

/* The self-check as comment lines of the params file (ignored when read back). */
static void print_check_comments(const pst_prediction_check *c)
{
    char name[24];
    if (!c->buildable) {
        printf("# self-check: UNRELIABLE: a predicted parameter is outside the physiological range; "
               "calibrate instead\n");
    } else {
        if (c->worst_metric >= 0) study_metric_name(c->worst_metric, name);
        printf("# self-check: the predicted capsule re-simulated gives laxity %.2f deg RMS from the "
               "input over %d metrics (worst %s, %.2f deg)%s; %s (threshold %g deg RMS)\n",
               (double)c->rms_deg, c->n_compared, c->worst_metric >= 0 ? name : "none",
               (double)c->max_abs_deg, c->n_unreached ? ", some metrics not reached" : "",
               c->unreliable ? "UNRELIABLE: calibrate instead" : "consistent",
               (double)PST_PREDICT_CHECK_RMS_DEG);
    }
    if (c->n_uninformed > 0) {
        printf("# not informed by the laxity (the training prior): ");
        print_uninformed(c, 0);
        printf("\n");
    }
}

static void print_prediction_json(int set, const pst_prediction *pr, const pst_real pcs[PST_SHAPE_MODES],
                                  const int *metric, unsigned n, const pst_prediction_check *c)
{
    char name[24], num[OUT_REAL_CHARS];
    int o, j;
    unsigned i;
    printf("{\"set\": %d, \"params\": {", set);
    for (o = 0; o < PST_PREDICT_OUTPUTS; o++) {
        param_name(o, name);
        out_shortest(num, o < PST_SECTORS ? pr->params.stiffness[o] : pr->params.prestrain[o - PST_SECTORS]);
        printf("%s\"%s\": %s", o ? ", " : "", name, num);
    }
    printf("}, \"pcs\": [");
    for (j = 0; j < PST_SHAPE_MODES; j++) {
        out_shortest(num, pcs[j]);
        printf("%s%s", j ? ", " : "", num);
    }
    printf("], \"extrapolated\": [");
    for (j = 0, i = 0; j < PST_PREDICT_MAX_TERMS; j++)
        if (pr->extrapolated[j]) {
            term_name(metric, n, j, name);
            printf("%s\"%s\"", i++ ? ", " : "", name);
        }
    printf("], \"out_of_bounds\": [");
    for (o = 0, i = 0; o < PST_PREDICT_OUTPUTS; o++)
        if (pr->out_of_bounds[o]) {
            param_name(o, name);
            printf("%s\"%s\"", i++ ? ", " : "", name);
        }
    printf("]");
    print_check_json(c);
    printf("}\n");
}

static void print_prediction_csv(const pst_prediction *pr, const pst_real pcs[PST_SHAPE_MODES],
                                 const pst_prediction_check *c)
{
    char name[24], num[OUT_REAL_CHARS];
    int o, j;
    printf("name,value\n");
    for (o = 0; o < PST_PREDICT_OUTPUTS; o++) {
        param_name(o, name);
        out_shortest(num, o < PST_SECTORS ? pr->params.stiffness[o] : pr->params.prestrain[o - PST_SECTORS]);
        printf("%s,%s\n", name, num);
    }
    /* the scores, so the file fed back to --params rebuilds the same geometry */
    for (j = 0; j < PST_SHAPE_MODES; j++) {
        out_shortest(num, pcs[j]);
        printf("pc%d,%s\n", j + 1, num);
    }
    print_check_comments(c);
}

static int predict_needs(int set, const char *laxity_path, const int present[PST_METRIC_COUNT],
                         int *metric, unsigned *n)
{
    char name[24];
    unsigned i;
    if (pst_predict_set_metrics(set, metric, n) != PST_OK) {
        cli_error("predict: no training set %d", set);
        return CLI_EXIT_USAGE;
    }
    for (i = 0; i < *n; i++)
        if (present[metric[i]] != 1) {
            study_metric_name(metric[i], name);
            cli_error("%s: set %d needs %s, which is %s", laxity_path, set, name,
                      present[metric[i]] == 0 ? "missing" : "not reached (status not ok)");
            return CLI_EXIT_DATA;
        }
    return 0;
}

int study_predict(int set, const char *laxity_path, const pst_real *pcs_given, cli_format format)
{
    static pst_capsule scratch;
    pst_real angle[PST_METRIC_COUNT], pcs[PST_SHAPE_MODES];
    int present[PST_METRIC_COUNT], metric[PST_PREDICT_MAX_METRICS], rc, o, j;
    unsigned n;
    pst_prediction pr;
    pst_prediction_check chk;
    char name[24];
    if (study_read_laxity(laxity_path, angle, present) != 0) return CLI_EXIT_DATA;
    for (j = 0; j < PST_SHAPE_MODES; j++) /* --pcs, else the measured file's # pcs= */
        pcs[j] = pcs_given != NULL ? pcs_given[j]
                 : (laxity_rows.has_pcs ? (pst_real)laxity_rows.pcs[j] : PST_R(0.0));
    if ((rc = predict_needs(set, laxity_path, present, metric, &n)) != 0) return rc;
    if ((rc = pst_predict(set, angle, pcs, &pr)) != PST_OK) {
        cli_error("predict: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if ((rc = pst_predict_check(set, angle, pcs, &pr, &scratch, &chk)) != PST_OK) {
        cli_error("predict: self-check: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    for (j = 0; j < PST_PREDICT_MAX_TERMS; j++)
        if (pr.extrapolated[j]) {
            term_name(metric, n, j, name);
            cli_error("predict: warning: %s is outside the training range (extrapolated)", name);
        }
    for (o = 0; o < PST_PREDICT_OUTPUTS; o++)
        if (pr.out_of_bounds[o]) {
            param_name(o, name);
            cli_error("predict: warning: predicted %s is outside the physiological range (reported, not clamped)", name);
        }
    if (chk.unreliable)
        cli_error("predict: warning: UNRELIABLE prediction: the predicted capsule %s; calibrate "
                  "instead: pst calibrate --measured %s",
                  chk.buildable ? "re-simulated does not reproduce the input laxity" : "cannot be built",
                  laxity_path);
    if (chk.buildable && chk.unreliable)
        cli_error("predict: self-check residual %.2f deg RMS over %d metrics (threshold %g)",
                  (double)chk.rms_deg, chk.n_compared, (double)PST_PREDICT_CHECK_RMS_DEG);
    if (format == CLI_JSON) print_prediction_json(set, &pr, pcs, metric, n, &chk);
    else print_prediction_csv(&pr, pcs, &chk);
    return CLI_EXIT_OK;
}

/* Table 4.1 of the dissertation: mean, then +2 SD / -2 SD of PC1..PC4. */
static const double table41[9][4] = {
    {137.9, 18.5, 124.1, 0.0}, {138.5, 20.7, 127.2, 0.0}, {137.5, 16.6, 122.5, 0.0},
    {138.0, 17.7, 123.3, 0.0}, {137.8, 19.4, 125.0, 0.0}, {136.6, 14.4, 124.4, 0.0},
    {138.9, 22.7, 123.9, 0.0}, {137.5, 21.7, 124.4, 0.0}, {137.4, 15.6, 124.0, 0.0},
};

int study_shape(const pst_real *pcs, cli_format format)
{
    pst_geometry g[9], nominal;
    pst_real s[9][PST_SHAPE_MODES];
    char label[9][24];
    const pst_shape_info *info = pst_shape_table_info();
    int rows = pcs ? 1 : 9, r, j, rc;
    double worst = 0;
    pst_geometry_nominal(&nominal);
    for (r = 0; r < rows; r++) {
        for (j = 0; j < PST_SHAPE_MODES; j++) s[r][j] = pcs ? pcs[j] : PST_R(0.0);
        if (pcs) snprintf(label[r], 24, "pcs");
        else if (r == 0) snprintf(label[r], 24, "mean");
        else {
            s[r][(r - 1) / 2] = (r % 2) ? PST_R(2.0) : PST_R(-2.0);
            snprintf(label[r], 24, "pc%d%s", (r - 1) / 2 + 1, (r % 2) ? "+2sd" : "-2sd");
        }
        if ((rc = pst_shape_geometry(s[r], nominal.wrap_diameter, &g[r])) != PST_OK) {
            cli_error("shape: %s", pst_strerror(rc));
            return CLI_EXIT_DATA;
        }
        if (!pcs) {
            const double d[4] = {(double)g[r].rim.inclination_deg, (double)g[r].rim.version_deg,
                           (double)g[r].femoral.inclination_deg, (double)g[r].femoral.version_deg};
            for (j = 0; j < 4; j++) worst = fmax(worst, fabs(d[j] - table41[r][j]));
        }
    }
    if (format == CLI_JSON) {
        printf("{\"synthetic\": %s, \"source\": \"%s\", \"cohort_size\": %d, \"variance_fraction\": [",
               info->synthetic ? "true" : "false", info->source, info->cohort_size);
        for (j = 0; j < PST_SHAPE_MODES; j++) printf("%s%.4f", j ? ", " : "", (double)info->variance_fraction[j]);
        printf("], \"rows\": [");
        for (r = 0; r < rows; r++) {
            printf("%s{\"shape\": \"%s\", \"rim_inclination_deg\": %.3f, \"rim_version_deg\": %.3f, "
                   "\"femoral_inclination_deg\": %.3f, \"femoral_version_deg\": %.3f, "
                   "\"rim_semi_mm\": [%.3f, %.3f], \"femoral_semi_mm\": [%.3f, %.3f], "
                   "\"rim_centre_mm\": [%.3f, %.3f, %.3f], \"femoral_centre_mm\": [%.3f, %.3f, %.3f]",
                   r ? ", " : "", label[r], (double)g[r].rim.inclination_deg, (double)g[r].rim.version_deg,
                   (double)g[r].femoral.inclination_deg, tidy((double)g[r].femoral.version_deg),
                   (double)g[r].rim.semi_ref, (double)g[r].rim.semi_perp, (double)g[r].femoral.semi_ref,
                   (double)g[r].femoral.semi_perp, (double)g[r].rim.centre[0], (double)g[r].rim.centre[1],
                   (double)g[r].rim.centre[2], (double)g[r].femoral.centre[0], (double)g[r].femoral.centre[1],
                   (double)g[r].femoral.centre[2]);
            if (!pcs)
                printf(", \"text\": [%.1f, %.1f, %.1f, %.1f]", table41[r][0], table41[r][1], table41[r][2], table41[r][3]);
            printf("}");
        }
        printf("]");
        if (!pcs) printf(", \"max_abs_diff_deg\": %.3f", worst);
        printf("}\n");
        return CLI_EXIT_OK;
    }
    printf("shape,rim_inclination_deg,rim_version_deg,femoral_inclination_deg,femoral_version_deg,"
           "rim_semi_ref_mm,rim_semi_perp_mm,femoral_semi_ref_mm,femoral_semi_perp_mm%s\n",
           pcs ? "" : ",text_rim_inclination_deg,text_rim_version_deg,text_femoral_inclination_deg,text_femoral_version_deg");
    for (r = 0; r < rows; r++) {
        printf("%s,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f", label[r], (double)g[r].rim.inclination_deg,
               tidy((double)g[r].rim.version_deg), (double)g[r].femoral.inclination_deg,
               tidy((double)g[r].femoral.version_deg), (double)g[r].rim.semi_ref, (double)g[r].rim.semi_perp,
               (double)g[r].femoral.semi_ref, (double)g[r].femoral.semi_perp);
        if (!pcs) printf(",%.1f,%.1f,%.1f,%.1f", table41[r][0], table41[r][1], table41[r][2], table41[r][3]);
        printf("\n");
    }
    return CLI_EXIT_OK;
}

/* Chapter 4's figures (mean +- SD RMSE, degrees; NaN: not given in the text). */
static const double text_set_mean[PST_TRAINING_SETS] = {1.8, 2.2, 2.3, 1.8, NAN, NAN, 1.8, NAN, NAN};
static const double text_set_sd[PST_TRAINING_SETS] = {0.8, 0.6, 0.9, 0.4, NAN, NAN, 0.6, NAN, NAN};
static const unsigned conv_trials[5] = {100, 200, 300, 400, 450};
static const double text_conv_mean[5] = {2.3, NAN, NAN, NAN, 1.8};

static void json_num(double x)
{
    if (isfinite(x)) printf("%.4f", x);
    else printf("null");
}

/* Equivalence to set 1 (TOST on the paired per-trial RMSE differences, margin
 * STUDY_EQUIV_MARGIN_DEG): the sets the text calls as good as set 1 (4, 7) and
 * the others, as JSON (a key of the validate object) or text. */
#define STUDY_EQUIV_MARGIN_DEG 0.5
static void print_equivalence(int json, double (*rmse)[RG_TRIALS - RG_TRAIN], unsigned nv)
{
    int s;
    if (json)
        printf(",\n \"equivalence_vs_set1\": {\"margin_deg\": %.2f, \"test\": \"TOST, paired\", "
               "\"sets\": [", STUDY_EQUIV_MARGIN_DEG);
    else
        printf("\nequivalence to set 1 (TOST of the paired RMSE differences, margin +-%.2f deg; "
               "equivalent when p < 0.05)\nset  diff deg  90%% interval     p\n",
               STUDY_EQUIV_MARGIN_DEG);
    for (s = 1; s < PST_TRAINING_SETS; s++) {
        double m = NAN, lo = NAN, hi = NAN;
        double p = rg_paired_tost(rmse[s], rmse[0], nv, STUDY_EQUIV_MARGIN_DEG, &m, &lo, &hi);
        if (json) {
            printf("%s{\"set\": %d, \"diff_deg\": ", s > 1 ? ", " : "", s + 1);
            json_num(m);
            printf(", \"ci90_deg\": [");
            json_num(lo);
            printf(", ");
            json_num(hi);
            printf("], \"p\": ");
            json_num(p);
            printf(", \"equivalent\": %s}", p < 0.05 ? "true" : "false");
        } else {
            printf("%-4d %+7.3f  [%+6.3f, %+6.3f]  %.3g%s\n", s + 1, m, lo, hi, p,
                   p < 0.05 ? " (equivalent)" : "");
        }
    }
    if (json) printf("]}");
}

int study_validate(int json)
{
    enum { NV = RG_TRIALS - RG_TRAIN };
    rg_trial *trials = malloc(sizeof *trials * RG_TRIALS);
    static double rmse[PST_TRAINING_SETS][NV];
    double mean[PST_TRAINING_SETS], sd[PST_TRAINING_SETS], pval[PST_TRAINING_SETS], tval[PST_TRAINING_SETS];
    double cmean[5], csd[5], per_metric[PST_METRIC_COUNT] = {0}, conv_rmse[NV];
    unsigned used[PST_TRAINING_SETS], failed[PST_TRAINING_SETS], excluded, df, k, cused[5], cfailed[5];
    static pst_regression_set model;
    int s, c, j, reproduced = 1, code = CLI_EXIT_DATA;
    unsigned n_metric_used = 0;
    if (trials == NULL) {
        cli_error("validate: out of memory");
        return CLI_EXIT_DATA;
    }
    if (rg_dataset(RG_TRIALS, RG_SEED, trials, &excluded) != 0) goto done;
    for (s = 0; s < PST_TRAINING_SETS; s++) {
        const pst_regression_set *t = pst_regression_table_set(s + 1);
        if (rg_validate(t, trials, RG_TRAIN, RG_TRIALS, rmse[s], s == 0 ? per_metric : NULL,
                        s == 0 ? &n_metric_used : &used[s], &failed[s]) != 0)
            goto done;
        if (s == 0) used[0] = n_metric_used;
        rg_mean_sd(rmse[s], NV, &mean[s], &sd[s]);
        pval[s] = s == 0 ? NAN : rg_paired_t(rmse[s], rmse[0], NV, &tval[s], &df);
        if (s == 0) tval[s] = NAN;
        /* the committed table must be what training on this dataset gives
         * (double build only: the tables are generated in double) */
#ifndef PST_REAL_FLOAT
        int o;
        if (rg_train(s + 1, trials, RG_TRAIN, &model) != 0) goto done;
        for (o = 0; o < PST_PREDICT_OUTPUTS; o++) {
            /* the table is printed with 10 significant digits: compare at 8 */
            if (fabs((double)model.intercept[o] - (double)t->intercept[o]) >
                1e-8 * fmax(1.0, fabs((double)t->intercept[o])))
                reproduced = 0;
            for (j = 0; j < PST_PREDICT_MAX_TERMS; j++)
                if (fabs((double)model.coef[o][j] - (double)t->coef[o][j]) >
                    1e-8 * fmax(1e-6, fabs((double)t->coef[o][j])) + 1e-12)
                    reproduced = 0;
        }
#else
        reproduced = -1;
#endif
    }
    for (c = 0; c < 5; c++) {
        if (rg_train(1, trials, conv_trials[c], &model) != 0 ||
            rg_validate(&model, trials, RG_TRAIN, RG_TRIALS, conv_rmse, NULL, &cused[c], &cfailed[c]) != 0)
            goto done;
        rg_mean_sd(conv_rmse, NV, &cmean[c], &csd[c]);
    }
    if (json) {
        printf("{\"synthetic_shape_model\": true, \"dataset\": {\"trials\": %d, \"excluded\": %u, \"seed\": %u, "
               "\"training\": %d, \"validation\": %d}, \"tables_reproduced\": %s,\n \"sets\": [",
               RG_TRIALS, excluded, (unsigned)RG_SEED, RG_TRAIN, NV,
               reproduced < 0 ? "null" : reproduced ? "true" : "false");
        for (s = 0; s < PST_TRAINING_SETS; s++) {
            printf("%s\n  {\"set\": %d, \"rmse_deg\": ", s ? "," : "", s + 1);
            json_num(mean[s]);
            printf(", \"sd_deg\": ");
            json_num(sd[s]);
            printf(", \"n\": %u, \"failed\": %u, \"t_vs_set1\": ", used[s], failed[s]);
            json_num(tval[s]);
            printf(", \"p_vs_set1\": ");
            json_num(pval[s]);
            printf(", \"significantly_worse\": %s, \"text_rmse_deg\": ",
                   s > 0 && pval[s] < 0.05 && mean[s] > mean[0] ? "true" : "false");
            json_num(text_set_mean[s]);
            printf(", \"text_sd_deg\": ");
            json_num(text_set_sd[s]);
            printf("}");
        }
        printf("],\n \"convergence\": [");
        for (c = 0; c < 5; c++) {
            printf("%s{\"trials\": %u, \"rmse_deg\": ", c ? ", " : "", conv_trials[c]);
            json_num(cmean[c]);
            printf(", \"sd_deg\": ");
            json_num(csd[c]);
            printf(", \"text_rmse_deg\": ");
            json_num(text_conv_mean[c]);
            printf("}");
        }
        printf("],\n \"per_metric_set1\": [");
        for (k = 0, j = 0; j < PST_METRIC_COUNT; j++) {
            char name[24];
            if (per_metric[j] == 0.0) continue;
            study_metric_name(j, name);
            printf("%s{\"metric\": \"%s\", \"rmse_deg\": ", k++ ? ", " : "", name);
            json_num(sqrt(per_metric[j] / n_metric_used));
            printf("}");
        }
        printf("]");
        print_equivalence(1, rmse, NV);
        printf("}\n");
    } else {
        printf("Chapter 4 with pst's own model (SYNTHETIC shape model; %d trials, %u excluded,\n"
               "trained on trials 0-%d, validated on %d-%d by re-simulating laxity)\n\n",
               RG_TRIALS, excluded, RG_TRAIN - 1, RG_TRAIN, RG_TRIALS - 1);
        printf("set  RMSE deg (pst)   text        n  failed  paired t vs set 1\n");
        for (s = 0; s < PST_TRAINING_SETS; s++) {
            printf("%-4d %5.2f +- %4.2f  ", s + 1, mean[s], sd[s]);
            if (isfinite(text_set_mean[s])) printf("%4.1f +- %3.1f ", text_set_mean[s], text_set_sd[s]);
            else printf("   -        ");
            printf("%3u  %3u     ", used[s], failed[s]);
            if (s == 0) printf("-\n");
            else printf("t %+.2f p %.3g%s\n", tval[s], pval[s], pval[s] < 0.05 && mean[s] > mean[0] ? " (worse)" : "");
        }
        print_equivalence(0, rmse, NV);
        printf("\nconvergence (set 1)\ntrials  RMSE deg (pst)   text\n");
        for (c = 0; c < 5; c++) {
            printf("%-6u  %5.2f +- %4.2f  ", conv_trials[c], cmean[c], csd[c]);
            if (isfinite(text_conv_mean[c])) printf("%4.1f\n", text_conv_mean[c]);
            else printf("  -\n");
        }
        printf("\ncommitted tables reproduced by retraining: %s\n",
               reproduced < 0 ? "not checked (float build)" : reproduced ? "yes" : "NO");
    }
    code = CLI_EXIT_OK;
done:
    free(trials);
    return code;
}
