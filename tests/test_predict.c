/* SPDX-License-Identifier: BSD-3-Clause */
/* test_predict.c - the compiled regression tables and pst_predict: table
 * consistency with Table 4.3, input checks, flags, and accuracy on fresh
 * specimens that were never training trials. */
#include <string.h>

#include "check.h"
#include "pst.h"
#include "regress.h"

static const int sizes[PST_TRAINING_SETS] = {32, 16, 16, 24, 12, 12, 16, 8, 8}; /* Table 4.3 */

static void test_tables(void)
{
    int s, o, j;
    for (s = 1; s <= PST_TRAINING_SETS; s++) {
        const pst_regression_set *t = pst_regression_table_set(s);
        int metric[PST_PREDICT_MAX_METRICS], dm, fm, nonzero = 0;
        unsigned n;
        CHECK(t != NULL);
        CHECK_RC(pst_predict_set_metrics(s, metric, &n), PST_OK);
        CHECK((int)n == sizes[s - 1]);
        CHECK(t->n_terms == (int)n + PST_SHAPE_MODES);
        rg_set_masks(s, &dm, &fm);
        CHECK(t->dof_mask == dm && t->flexion_mask == fm);
        CHECK(t->training_trials > 400 && t->training_trials <= RG_TRAIN);
        for (o = 0; o < PST_PREDICT_OUTPUTS; o++)
            for (j = 0; j < PST_PREDICT_MAX_TERMS; j++) {
                if (j >= t->n_terms) CHECK(t->coef[o][j] == PST_R(0.0));
                nonzero += t->coef[o][j] != PST_R(0.0);
            }
        CHECK(nonzero >= PST_PREDICT_OUTPUTS); /* every output uses some term */
        for (j = 0; j < t->n_terms; j++) CHECK(t->input_min[j] < t->input_max[j]);
        /* metric order: increasing index, the set's dofs and flexions only */
        for (j = 1; j < (int)n; j++) CHECK(metric[j] > metric[j - 1]);
    }
    CHECK(pst_regression_table_set(0) == NULL && pst_regression_table_set(10) == NULL);
}

static void nominal_metrics(pst_laxity_metrics *m)
{
    pst_capsule cap;
    pst_capsule_params p;
    pst_geometry g;
    pst_capsule_params_nominal(&p);
    pst_geometry_nominal(&g);
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    CHECK_RC(pst_laxity_metrics_eval(&cap, m), PST_OK);
}

static void test_errors(void)
{
    pst_laxity_metrics m;
    pst_real lax[PST_METRIC_COUNT], pcs[PST_SHAPE_MODES] = {0, 0, 0, 0};
    pst_prediction out, keep;
    pst_regression_set bad;
    int i;
    nominal_metrics(&m);
    memcpy(lax, m.angle_deg, sizeof lax);
    memset(&keep, 0x6b, sizeof keep);
    out = keep;
    CHECK_RC(pst_predict(0, lax, pcs, &out), PST_E_RANGE);
    CHECK_RC(pst_predict(10, lax, pcs, &out), PST_E_RANGE);
    CHECK_RC(pst_predict(1, NULL, pcs, &out), PST_E_NULL);
    CHECK_RC(pst_predict(1, lax, NULL, &out), PST_E_NULL);
    CHECK_RC(pst_predict(1, lax, pcs, NULL), PST_E_NULL);
    pcs[2] = PST_R(3.5);
    CHECK_RC(pst_predict(1, lax, pcs, &out), PST_E_RANGE);
    pcs[2] = (pst_real)NAN;
    CHECK_RC(pst_predict(1, lax, pcs, &out), PST_E_NONFINITE);
    pcs[2] = PST_R(0.0);
    lax[12] = (pst_real)NAN; /* ir at 60, 1 N*m: used by set 1 */
    CHECK_RC(pst_predict(1, lax, pcs, &out), PST_E_NONFINITE);
    lax[12] = (pst_real)INFINITY;
    CHECK_RC(pst_predict(1, lax, pcs, &out), PST_E_NONFINITE);
    lax[12] = PST_R(121.0);
    CHECK_RC(pst_predict(1, lax, pcs, &out), PST_E_RANGE);
    lax[12] = PST_R(-41.0);
    CHECK_RC(pst_predict(1, lax, pcs, &out), PST_E_RANGE);
    /* impossible: more rotation at 1 N*m than at 5 N*m */
    lax[12] = lax[13] + PST_R(1.0);
    CHECK_RC(pst_predict(1, lax, pcs, &out), PST_E_ARG);
    CHECK(memcmp(&out, &keep, sizeof out) == 0);
    /* metrics a set does not read are ignored, even NaN (45 deg for set 1) */
    memcpy(lax, m.angle_deg, sizeof lax);
    for (i = 0; i < PST_DOF_COUNT; i++) lax[(i * 5 + 2) * 2] = (pst_real)NAN;
    CHECK_RC(pst_predict(1, lax, pcs, &out), PST_OK);
    CHECK_RC(pst_predict(4, lax, pcs, &out), PST_E_NONFINITE);
    /* inconsistent caller-supplied models */
    memcpy(lax, m.angle_deg, sizeof lax);
    bad = *pst_regression_table_set(2);
    CHECK_RC(pst_predict_with(&bad, lax, pcs, &out), PST_OK);
    bad.n_terms = 19;
    CHECK_RC(pst_predict_with(&bad, lax, pcs, &out), PST_E_ARG);
    bad = *pst_regression_table_set(2);
    bad.coef[3][30] = PST_R(1.0);
    CHECK_RC(pst_predict_with(&bad, lax, pcs, &out), PST_E_ARG);
    bad = *pst_regression_table_set(2);
    bad.dof_mask = 0;
    CHECK_RC(pst_predict_with(&bad, lax, pcs, &out), PST_E_ARG);
    bad = *pst_regression_table_set(2);
    bad.intercept[0] = (pst_real)NAN;
    CHECK_RC(pst_predict_with(&bad, lax, pcs, &out), PST_E_ARG);
    bad = *pst_regression_table_set(2);
    bad.input_min[0] = bad.input_max[0] + 1;
    CHECK_RC(pst_predict_with(&bad, lax, pcs, &out), PST_E_ARG);
    CHECK_RC(pst_predict_with(NULL, lax, pcs, &out), PST_E_NULL);
    /* flags: an intercept-only model predicting an impossible stiffness */
    bad = *pst_regression_table_set(2);
    memset(bad.coef, 0, sizeof bad.coef);
    for (i = 0; i < PST_PREDICT_OUTPUTS; i++) bad.intercept[i] = i < PST_SECTORS ? PST_R(60.0) : PST_R(0.7);
    bad.intercept[2] = PST_R(-5.0);
    bad.intercept[9] = PST_R(1.7);
    bad.input_max[0] = bad.input_min[0]; /* any laxity above it is extrapolated */
    lax[0] = bad.input_min[0] + PST_R(1.0);
    if (lax[1] < lax[0]) lax[1] = lax[0];
    CHECK_RC(pst_predict_with(&bad, lax, pcs, &out), PST_OK);
    CHECK(out.params.stiffness[2] == PST_R(-5.0) && out.params.prestrain[3] == PST_R(1.7)); /* not clamped */
    CHECK(out.out_of_bounds[2] == 1 && out.out_of_bounds[9] == 1 && out.n_out_of_bounds == 2);
    CHECK(out.extrapolated[0] == 1 && out.n_extrapolated >= 1);
}

/* Accuracy on fresh specimens drawn like the dataset but from another seed. */
static void test_fresh_specimens(void)
{
    enum { N = 40 };
    static rg_trial t[N];
    unsigned excluded, used, failed;
    double rmse[N], mean, sd;
    int s;
    CHECK_RC(rg_dataset(N, 777u, t, &excluded), 0);
    for (s = 1; s <= PST_TRAINING_SETS; s++) {
        CHECK_RC(rg_validate(pst_regression_table_set(s), t, 0, N, rmse, NULL, &used, &failed), 0);
        rg_mean_sd(rmse, N, &mean, &sd);
        CHECK(failed == 0);
        CHECK(used + excluded == N);
        /* the dissertation's set-1 figure is 1.8 deg; pst's own model does better */
        CHECK(mean < (s == 1 ? 1.2 : 2.0));
    }
    {
        /* the nominal specimen predicts close to the Table 4.2 means */
        pst_laxity_metrics m;
        pst_real pcs[PST_SHAPE_MODES] = {0, 0, 0, 0};
        pst_prediction out;
        pst_capsule_params p;
        int k;
        nominal_metrics(&m);
        pst_capsule_params_nominal(&p);
        CHECK_RC(pst_predict(1, m.angle_deg, pcs, &out), PST_OK);
        for (k = 0; k < PST_SECTORS; k++) {
            CHECK_NEAR(out.params.stiffness[k], p.stiffness[k], 8.0);
            CHECK_NEAR(out.params.prestrain[k], p.prestrain[k], 0.03);
        }
        CHECK(out.n_out_of_bounds == 0 && out.n_extrapolated == 0);
    }
}

/* The dissertation's finding that training sets 4 (0/45/90) and 7 (0/90) are as
 * good as set 1 (0/30/60/90) tested as equivalence, not as a failed
 * significance test: TOST of the paired per-specimen RMSE differences against
 * a margin of 0.5 deg (pst validate uses the same margin on its validation
 * trials), on 40 fresh specimens. */
static void test_equivalent_sets(void)
{
    enum { N = 40 };
    static rg_trial t[N];
    static const int sets[2] = {4, 7};
    double rmse1[N], rmse[N], mean, lo, hi, p;
    unsigned excluded, used, failed;
    int k;
    CHECK_RC(rg_dataset(N, 777u, t, &excluded), 0);
    CHECK_RC(rg_validate(pst_regression_table_set(1), t, 0, N, rmse1, NULL, &used, &failed), 0);
    for (k = 0; k < 2; k++) {
        CHECK_RC(rg_validate(pst_regression_table_set(sets[k]), t, 0, N, rmse, NULL, &used, &failed),
                 0);
        p = rg_paired_tost(rmse, rmse1, N, 0.5, &mean, &lo, &hi);
        printf("  set %d vs set 1: RMSE difference %+.3f deg, 90%% interval [%+.3f, %+.3f], TOST "
               "p %.3g (margin 0.5 deg)\n", sets[k], mean, lo, hi, p);
        CHECK(p < 0.05 && lo > -0.5 && hi < 0.5);
    }
}

/* The laxity of params on the shape-model geometry of zero scores, computed here
 * independently of pst_predict_check; 0 when not every metric is reached. */
static int specimen_metrics(const pst_capsule_params *p, pst_laxity_metrics *m)
{
    static pst_capsule cap;
    pst_real zero[PST_SHAPE_MODES] = {0, 0, 0, 0};
    pst_geometry g;
    int i, ok = 1;
    pst_geometry_nominal(&g);
    if (pst_shape_geometry(zero, g.wrap_diameter, &g) != PST_OK) return 0;
    if (pst_capsule_init(&cap, p, &g, PST_SIDE_RIGHT) != PST_OK) return 0;
    if (pst_laxity_metrics_eval(&cap, m) != PST_OK) return 0;
    for (i = 0; i < PST_METRIC_COUNT; i++) ok &= m->status[i] == PST_OK;
    return ok;
}

/* One specimen through predict and its self-check; the check's residual is
 * recomputed from an independent re-simulation of the prediction. Returns the
 * check's unreliable flag (-1 when the specimen is unusable). */
static int self_check_one(const pst_capsule_params *truth, pst_prediction_check *c)
{
    static pst_capsule scratch;
    pst_real zero[PST_SHAPE_MODES] = {0, 0, 0, 0};
    pst_laxity_metrics in, sim;
    pst_prediction pr;
    int metric[PST_PREDICT_MAX_METRICS], i, reached;
    unsigned n;
    double ss = 0.0;
    if (!specimen_metrics(truth, &in) || pst_predict(1, in.angle_deg, zero, &pr) != PST_OK) return -1;
    CHECK_RC(pst_predict_check(1, in.angle_deg, zero, &pr, &scratch, c), PST_OK);
    CHECK_RC(pst_predict_set_metrics(1, metric, &n), PST_OK);
    if (pr.n_out_of_bounds > 0) {
        CHECK(c->buildable == 0 && c->unreliable == 1);
        return c->unreliable;
    }
    reached = specimen_metrics(&pr.params, &sim);
    CHECK(c->buildable == 1);
    CHECK(c->n_compared + c->n_unreached == (int)n);
    if (reached) {
        for (i = 0; i < (int)n; i++) {
            double r = (double)sim.angle_deg[metric[i]] - (double)in.angle_deg[metric[i]];
            CHECK(c->compared[metric[i]] == 1);
            CHECK_NEAR(c->resid_deg[metric[i]], r, 1e-4);
            ss += r * r;
        }
        CHECK_NEAR(c->rms_deg, sqrt(ss / (double)n), 1e-4);
    }
    CHECK(c->unreliable == (c->n_unreached > 0 || c->rms_deg > PST_PREDICT_CHECK_RMS_DEG));
    return c->unreliable;
}

static void test_self_check(void)
{
    pst_capsule_params p;
    pst_prediction_check c;
    pst_prediction pr;
    pst_laxity_metrics m;
    pst_real zero[PST_SHAPE_MODES] = {0, 0, 0, 0};
    static pst_capsule scratch;
    int a, b, sa, sb, flagged = 0, tried = 0, s, o, j;
    /* the population mean: consistent */
    pst_capsule_params_nominal(&p);
    CHECK(self_check_one(&p, &c) == 0);
    CHECK(c.rms_deg < PST_PREDICT_CHECK_RMS_DEG && c.n_compared == 32 && c.worst_metric >= 0);
    /* outside the central 95 % of Table 4.2 (k1 -2.3 SD, p5 +2.4 SD): every input
     * laxity in range, the prediction inconsistent with it */
    p.stiffness[0] = PST_R(26.0);
    p.prestrain[4] = PST_R(0.60);
    CHECK(self_check_one(&p, &c) == 1);
    CHECK(c.rms_deg > PST_PREDICT_CHECK_RMS_DEG);
    /* every pair of parameters at +-2.4 SD: the flag follows the residual */
    for (a = 0; a < 12; a++)
        for (b = a + 1; b < 12; b++)
            for (sa = -1; sa <= 1; sa += 2)
                for (sb = -1; sb <= 1; sb += 2) {
                    int f;
                    pst_capsule_params_nominal(&p);
                    if (a < 6) p.stiffness[a] += (pst_real)(sa * 2.4 * 15.0);
                    else p.prestrain[a - 6] += (pst_real)(sa * 2.4 * 0.05);
                    if (b < 6) p.stiffness[b] += (pst_real)(sb * 2.4 * 15.0);
                    else p.prestrain[b - 6] += (pst_real)(sb * 2.4 * 0.05);
                    if ((f = self_check_one(&p, &c)) < 0) continue;
                    tried++;
                    flagged += f;
                }
    CHECK(tried > 200 && flagged > 0 && flagged < tried);
    printf("ok self-check: %d of %d specimens with two parameters at 2.4 SD flagged\n", flagged, tried);
    /* uninformed: an output with no laxity term is always flagged; set 1 informs k1 */
    for (s = 1; s <= PST_TRAINING_SETS; s++) {
        const pst_regression_set *t = pst_regression_table_set(s);
        nominal_metrics(&m);
        CHECK_RC(pst_predict(s, m.angle_deg, zero, &pr), PST_OK);
        CHECK_RC(pst_predict_check(s, m.angle_deg, zero, &pr, &scratch, &c), PST_OK);
        for (o = 0; o < PST_PREDICT_OUTPUTS; o++) {
            int any = 0;
            for (j = 0; j < t->n_terms - PST_SHAPE_MODES; j++) any |= t->coef[o][j] != PST_R(0.0);
            if (!any) CHECK(c.uninformed[o] == 1);
        }
        if (s == 1) CHECK(c.uninformed[0] == 0 && c.uninformed[1] == 1 && c.n_uninformed >= 1);
    }
    /* errors leave *out untouched */
    nominal_metrics(&m);
    CHECK_RC(pst_predict(1, m.angle_deg, zero, &pr), PST_OK);
    memset(&c, 0x5a, sizeof c);
    CHECK_RC(pst_predict_check(1, NULL, zero, &pr, &scratch, &c), PST_E_NULL);
    CHECK_RC(pst_predict_check(1, m.angle_deg, zero, &pr, NULL, &c), PST_E_NULL);
    CHECK_RC(pst_predict_check(0, m.angle_deg, zero, &pr, &scratch, &c), PST_E_RANGE);
    CHECK_RC(pst_predict_check(PST_TRAINING_SETS + 1, m.angle_deg, zero, &pr, &scratch, &c), PST_E_RANGE);
    m.angle_deg[1] = (pst_real)NAN;
    CHECK_RC(pst_predict_check(1, m.angle_deg, zero, &pr, &scratch, &c), PST_E_NONFINITE);
    CHECK(((unsigned char *)&c)[0] == 0x5a && ((unsigned char *)&c)[sizeof c - 1] == 0x5a);
    CHECK(sizeof(pst_prediction_check) == (sizeof(pst_real) == 8 ? 568u : 400u));
}

int main(void)
{
    test_tables();
    test_errors();
    test_fresh_specimens();
    test_equivalent_sets();
    test_self_check();
    return check_report("test_predict");
}
