/* SPDX-License-Identifier: BSD-3-Clause */
/* test_knee_predict.c - the knee's instant calibration: the compiled tables'
 * invariants, the library's reading of the terms against the training
 * code's (a fresh fit on a small fixed-seed dataset), prediction on knees the
 * tables never saw re-simulated within the validation figures, left knees,
 * and bad input. */
#include <string.h>

#include "check.h"
#include "knee_regress.h"
#include "pst.h"

#define N_FRESH 40u    /* the small dataset (seed FRESH_SEED), a different Latin hypercube from the tables' */
#define FRESH_SEED 777u
#define N_TRAIN 32u    /* of them, the fresh fit's training trials */

/* Held-out figures of gen_knee_regression (docs/knee-calibration.md): set 1
 * re-simulated RMSE VV 0.21 +- 0.10 deg, AP 0.24 +- 0.13 mm per knee; the
 * mean of the N_FRESH knees (none seen by the tables) within mean + 4 SD /
 * sqrt(N_FRESH), rounded up; each knee within the targets. */
#define TOL_MEAN_VV_DEG 0.30
#define TOL_MEAN_AP_MM 0.35
#define TOL_VV_DEG 0.75
#define TOL_AP_MM 1.5

static kr_trial trials[N_FRESH];
static pst_knee_predict_work work;
static pst_knee knee;

static int present(int s) { return s != PST_KNEE_ALS && s != PST_KNEE_OTHER; }

static void test_tables(void)
{
    int set, o, j;
    for (set = 1; set <= PST_KNEE_PREDICT_SETS; set++) {
        const pst_knee_regression_set *t = pst_knee_regression_table_set(set);
        pst_knee_prediction p;
        pst_knee_laxity lx;
        int vv, ap;
        CHECK(t != NULL);
        if (t == NULL) continue;
        kr_set_masks(set, &vv, &ap);
        CHECK(t->vv_mask == vv && t->ap_mask == ap);
        CHECK(t->training_trials > KR_TRAIN * 9 / 10 && t->training_trials <= KR_TRAIN);
        /* the consistency check of a caller's model accepts every compiled one */
        memset(&lx, 0, sizeof lx);
        CHECK_RC(pst_knee_predict_with(t, &lx, &p), PST_OK);
        for (o = 0; o < PST_KNEE_PREDICT_OUTPUTS; o++) {
            int s = o % PST_KNEE_STRUCTURES, nz = t->intercept[o] != 0;
            for (j = 0; j < PST_KNEE_PREDICT_MAX_TERMS; j++) nz |= t->coef[o][j] != 0;
            CHECK(nz == present(s));
        }
    }
    CHECK(pst_knee_regression_table_set(0) == NULL);
    CHECK(pst_knee_regression_table_set(PST_KNEE_PREDICT_SETS + 1) == NULL);
}

/* A fresh fit: the library's term order and evaluation against the training
 * code's design matrix, evaluated here by hand in double. */
static void test_fresh_fit(void)
{
    static const int step[PST_KNEE_PREDICT_STEPS] = PST_KNEE_PREDICT_STEP_INDEX;
    static pst_knee_regression_set m;
    pst_knee_prediction p;
    int set, o;
    for (set = 1; set <= PST_KNEE_PREDICT_SETS; set += 4) { /* sets 1 and 5 */
        unsigned i;
        CHECK_RC(kr_train(set, trials, N_TRAIN, &m), 0);
        CHECK_RC(pst_knee_predict_with(&m, &trials[0].laxity, &p), PST_OK);
        CHECK(p.set == 0 && p.n_extrapolated == 0);
        for (o = 0; o < PST_KNEE_PREDICT_OUTPUTS; o++) {
            int s = o % PST_KNEE_STRUCTURES, r, f, k = 0;
            double y = (double)m.intercept[o];
            for (r = 0; r < PST_KNEE_PREDICT_CURVES; r++) {
                int vv = r < PST_KNEE_VV_FLEXIONS;
                if (!(vv ? m.vv_mask >> r & 1 : m.ap_mask >> (r - PST_KNEE_VV_FLEXIONS) & 1)) continue;
                for (f = 0; f < PST_KNEE_PREDICT_STEPS; f++, k++)
                    y += (double)m.coef[o][k] * (double)(vv ? trials[0].laxity.vv_deg[r][step[f]]
                                                            : trials[0].laxity.ap_mm[r - PST_KNEE_VV_FLEXIONS][step[f]]);
            }
            CHECK(k == m.n_terms);
            CHECK_NEAR(o < PST_KNEE_STRUCTURES ? p.log_stiffness[s] : p.prestrain[s], y, 1e-4);
        }
        /* the training range covers every training trial */
        for (i = 0; i < N_TRAIN; i++) {
            CHECK_RC(pst_knee_predict_with(&m, &trials[i].laxity, &p), PST_OK);
            CHECK(p.n_extrapolated == 0);
        }
    }
}

/* Knees the compiled tables never saw: predicted, re-simulated, compared. */
static void test_held_out(void)
{
    double sum_vv = 0, sum_ap = 0;
    unsigned i;
    for (i = 0; i < N_FRESH; i++) {
        pst_knee_prediction p;
        pst_knee_prediction_check c;
        int set = 0;
        CHECK(trials[i].ok);
        CHECK_RC(pst_knee_predict_choose(&trials[i].laxity, &set), PST_OK);
        CHECK(set == 1);
        CHECK_RC(pst_knee_predict(set, &trials[i].laxity, &p), PST_OK);
        CHECK(p.set == 1);
        CHECK_RC(pst_knee_predict_check(&trials[i].laxity, &p, 1, &work, &c), PST_OK);
        CHECK(c.buildable && !c.unreliable && c.n_unreached == 0);
        CHECK(c.n_vv == PST_KNEE_VV_FLEXIONS * PST_KNEE_LAXITY_STEPS && c.n_ap == PST_KNEE_AP_FLEXIONS * PST_KNEE_LAXITY_STEPS);
        CHECK(c.vv_rmse_deg <= TOL_VV_DEG && c.ap_rmse_mm <= TOL_AP_MM);
        sum_vv += (double)c.vv_rmse_deg;
        sum_ap += (double)c.ap_rmse_mm;
        if (i == N_FRESH - 1) { /* the left knee reads the same and checks alike */
            pst_knee_prediction_check cl;
            CHECK_RC(kr_trial_knee(&trials[i], &knee), PST_OK);
            CHECK_RC(pst_knee_mirror(&knee), PST_OK);
            CHECK_RC(pst_knee_laxity_eval(&knee, &work.sim), PST_OK);
            {
                pst_knee_laxity left = work.sim;
                pst_knee_prediction pl;
                CHECK_RC(pst_knee_predict(set, &left, &pl), PST_OK);
                CHECK_NEAR(pl.prestrain[PST_KNEE_PCL_AL], p.prestrain[PST_KNEE_PCL_AL], 1e-3);
                CHECK_RC(pst_knee_predict_check(&left, &pl, -1, &work, &cl), PST_OK);
                CHECK_NEAR(cl.vv_rmse_deg, c.vv_rmse_deg, 0.02);
                CHECK_NEAR(cl.ap_rmse_mm, c.ap_rmse_mm, 0.02);
            }
        }
    }
    printf("  held-out knees (%u, set 1): mean re-simulated RMSE VV %.3f deg, AP %.3f mm\n", N_FRESH,
           sum_vv / N_FRESH, sum_ap / N_FRESH);
    CHECK(sum_vv / N_FRESH <= TOL_MEAN_VV_DEG);
    CHECK(sum_ap / N_FRESH <= TOL_MEAN_AP_MM);
}

static void test_bad_input(void)
{
    pst_knee_laxity lx = trials[0].laxity, bad;
    pst_knee_prediction p, keep;
    pst_knee_prediction_check c;
    pst_knee_regression_set m = *pst_knee_regression_table_set(1);
    pst_knee_bundle b[2];
    int set;
    memset(&keep, 0x5a, sizeof keep);
    p = keep;
    CHECK_RC(pst_knee_predict(1, NULL, &p), PST_E_NULL);
    CHECK_RC(pst_knee_predict(1, &lx, NULL), PST_E_NULL);
    CHECK_RC(pst_knee_predict(0, &lx, &p), PST_E_RANGE);
    CHECK_RC(pst_knee_predict(PST_KNEE_PREDICT_SETS + 1, &lx, &p), PST_E_RANGE);
    bad = lx;
    bad.vv_deg[2][7] = (pst_real)NAN; /* a read term (load +2) */
    CHECK_RC(pst_knee_predict(1, &bad, &p), PST_E_NONFINITE);
    bad.vv_deg[2][7] = (pst_real)INFINITY;
    CHECK_RC(pst_knee_predict(1, &bad, &p), PST_E_NONFINITE);
    bad = lx;
    bad.ap_mm[1][10] = (pst_real)46.0;
    CHECK_RC(pst_knee_predict(1, &bad, &p), PST_E_RANGE);
    bad = lx;
    bad.vv_deg[0][0] = bad.vv_deg[0][10] + 1; /* -5 N*m beyond +5 N*m */
    CHECK_RC(pst_knee_predict(1, &bad, &p), PST_E_ARG);
    CHECK(memcmp(&p, &keep, sizeof p) == 0); /* untouched by every error */
    bad = lx;
    bad.vv_deg[2][6] = (pst_real)NAN; /* load +1: not a term */
    CHECK_RC(pst_knee_predict(1, &bad, &p), PST_OK);
    bad.vv_deg[3][0] = (pst_real)NAN; /* VV at 90: not read by set 2 */
    CHECK_RC(pst_knee_predict(2, &bad, &p), PST_OK);
    /* choose: the richest complete subset, none when nothing is */
    bad = lx;
    bad.ok[3][5] = 0; /* VV at 90 incomplete: set 2 */
    CHECK_RC(pst_knee_predict_choose(&bad, &set), PST_OK);
    CHECK(set == 2);
    memset(bad.ok, 0, sizeof bad.ok);
    CHECK_RC(pst_knee_predict_choose(&bad, &set), PST_E_ARG);
    CHECK(set == 0);
    CHECK_RC(pst_knee_predict_choose(NULL, &set), PST_E_NULL);
    /* an inconsistent caller model */
    m.n_terms--;
    CHECK_RC(pst_knee_predict_with(&m, &lx, &p), PST_E_ARG);
    m.n_terms++;
    m.vv_mask = 16;
    CHECK_RC(pst_knee_predict_with(&m, &lx, &p), PST_E_ARG);
    m.vv_mask = 0xF;
    m.coef[3][2] = (pst_real)NAN;
    CHECK_RC(pst_knee_predict_with(&m, &lx, &p), PST_E_ARG);
    CHECK_RC(pst_knee_predict_with(NULL, &lx, &p), PST_E_NULL);
    /* apply and check */
    CHECK_RC(pst_knee_predict(1, &lx, &p), PST_OK);
    CHECK_RC(pst_knee_predict_check(&lx, &p, 0, &work, &c), PST_E_ARG);
    keep = p;
    keep.set = 0;
    CHECK_RC(pst_knee_predict_check(&lx, &keep, 1, &work, &c), PST_E_ARG);
    CHECK_RC(pst_knee_predict_check(&lx, &p, 1, NULL, &c), PST_E_NULL);
    CHECK_RC(pst_knee_anchor_bundle(0, &b[0]), PST_OK);
    keep = p;
    keep.prestrain[b[0].structure] = (pst_real)NAN;
    CHECK_RC(pst_knee_predict_apply(b, 1, &keep, b), PST_E_NONFINITE);
    keep.prestrain[b[0].structure] = (pst_real)-2.0; /* no slack length left */
    CHECK_RC(pst_knee_predict_apply(b, 1, &keep, b), PST_E_RANGE);
    CHECK_RC(pst_knee_predict_apply(b, 0, &p, b), PST_E_ARG);
    CHECK_RC(pst_knee_predict_check(&lx, &keep, 1, &work, &c), PST_OK);
    CHECK(!c.buildable && c.unreliable && c.n_vv == 0);
    CHECK_RC(pst_knee_predict_build(&keep, 1, &work), PST_E_RANGE);
    CHECK_RC(pst_knee_predict_build(&p, 2, &work), PST_E_ARG);
    /* a prediction far from the truth is caught by the self-check */
    keep = p;
    keep.prestrain[PST_KNEE_MCL_SUPERFICIAL] += (pst_real)0.3; /* twice the box: a tight medial side */
    keep.prestrain[PST_KNEE_MCL_DEEP] += (pst_real)0.3;
    keep.prestrain[PST_KNEE_POL] += (pst_real)0.3;
    CHECK_RC(pst_knee_predict_check(&lx, &keep, 1, &work, &c), PST_OK);
    printf("  perturbed prediction: self-check VV %.3f deg, AP %.3f mm\n", (double)c.vv_rmse_deg, (double)c.ap_rmse_mm);
    CHECK(c.buildable && c.unreliable);
}

int main(void)
{
    unsigned excluded = 0;
    printf("  sizeof: pst_knee_regression_set %u, pst_knee_prediction %u, pst_knee_prediction_check %u, "
           "pst_knee_predict_work %u B\n", (unsigned)sizeof(pst_knee_regression_set),
           (unsigned)sizeof(pst_knee_prediction), (unsigned)sizeof(pst_knee_prediction_check),
           (unsigned)sizeof(pst_knee_predict_work));
    test_tables();
    CHECK_RC(kr_dataset(N_FRESH, FRESH_SEED, trials, &excluded), 0);
    CHECK(excluded == 0);
    test_fresh_fit();
    test_held_out();
    test_bad_input();
    return check_report("test_knee_predict");
}
