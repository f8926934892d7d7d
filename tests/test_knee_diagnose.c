/* SPDX-License-Identifier: BSD-3-Clause */
/* test_knee_diagnose.c - the knee's model extensions (pst_knee_effects.h)
 * against knees built by hand, and pst_knee_diagnose on hidden effects: each
 * in-family effect named (the VV registration offset too), clean data
 * adequate, a mechanism outside the candidates (an offset per curve) never
 * named, bad input refused.
 * The diagnoses run on a reduced anchor knee (every fifth bundle of each
 * structure, stiffness scaled to keep the structure's total) to stay cheap;
 * the benchmark (benchmarks/bench_knee_diagnose.c) uses the full anchor. */
#include <string.h>

#include "../benchmarks/knee_diag_cases.h"
#include "check.h"

#if defined(PST_REAL_FLOAT)
#define TOL_RESP 3e-2 /* float balances to 0.1 N */
#else
#define TOL_RESP 1e-6
#endif

static pst_knee knee, hand;
static pst_knee_bundle anchor[PST_KNEE_ANCHOR_BUNDLES], reduced[PST_KNEE_ANCHOR_BUNDLES];
static unsigned n_reduced;
static pst_knee_calib_work cwork;
static pst_knee_calib_result fit;
static pst_knee_diag_work dwork;
static pst_knee_diag_result res;
static pst_knee_observation obs[PST_KNEE_CALIB_MAX_OBS];
static pst_real resp[PST_KNEE_CALIB_MAX_OBS];

static void load(void)
{
    unsigned i, count[PST_KNEE_STRUCTURES] = {0}, seen[PST_KNEE_STRUCTURES] = {0};
    CHECK_RC(pst_knee_anchor(&knee), PST_OK);
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++) {
        CHECK_RC(pst_knee_anchor_bundle(i, &anchor[i]), PST_OK);
        count[anchor[i].structure]++;
    }
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++) {
        pst_knee_bundle b = anchor[i];
        unsigned s = (unsigned)b.structure, kept = (count[s] + 4u) / 5u;
        if (seen[s]++ % 5u != 0) continue;
        b.stiffness = (pst_real)((double)b.stiffness * (double)count[s] / (double)kept);
        reduced[n_reduced++] = b;
    }
}

static void test_effects_api(void)
{
    pst_knee_effects fx;
    pst_real v = 0, s = 0;
    pst_knee_effects_zero(&fx);
    CHECK_RC(pst_knee_effects_check(&fx), PST_OK);
    CHECK_RC(pst_knee_effects_check(NULL), PST_E_NULL);
    CHECK_RC(pst_knee_effects_set(&fx, PST_KNEE_EFFECT_JOINT_LINE, 2), PST_OK);
    CHECK_RC(pst_knee_effects_get(&fx, PST_KNEE_EFFECT_JOINT_LINE, &v), PST_OK);
    CHECK(v == 2 && fx.joint_line_mm == 2 && fx.slope_deg == 0);
    CHECK_RC(pst_knee_effects_set(&fx, PST_KNEE_EFFECT_NONE, 1), PST_E_ARG);
    CHECK_RC(pst_knee_effects_get(&fx, PST_KNEE_EFFECT_COUNT, &v), PST_E_ARG);
    CHECK_RC(pst_knee_effects_get(NULL, PST_KNEE_EFFECT_SLOPE, &v), PST_E_NULL);
    fx.slope_deg = PST_KNEE_EFFECT_SLOPE_MAX * 2;
    CHECK_RC(pst_knee_effects_check(&fx), PST_E_RANGE);
    fx.slope_deg = (pst_real)NAN;
    CHECK_RC(pst_knee_effects_check(&fx), PST_E_NONFINITE);
    CHECK_RC(pst_knee_effects_implant(&knee.implant, &fx, &hand.implant), PST_E_NONFINITE);
    CHECK_RC(pst_knee_effects_place(&hand, &fx), PST_E_NONFINITE);
    pst_knee_effects_zero(&fx);
    fx.pcl_flexion = PST_R(0.06);
    CHECK_RC(pst_knee_effects_shift(&fx, PST_KNEE_PCL_AL, 45, &s), PST_OK);
    CHECK_NEAR(s, 0.03, 1e-6);
    CHECK_RC(pst_knee_effects_shift(&fx, PST_KNEE_MCL_SUPERFICIAL, 45, &s), PST_OK);
    CHECK(s == 0);
    CHECK_RC(pst_knee_effects_shift(&fx, PST_KNEE_PCL_PM, (pst_real)INFINITY, &s), PST_E_NONFINITE);
    CHECK(strcmp(pst_knee_effect_name(PST_KNEE_EFFECT_PCL_FLEXION), "pcl_flexion") == 0);
    CHECK(pst_knee_effect_from_name("joint_line") == PST_KNEE_EFFECT_JOINT_LINE);
    CHECK(pst_knee_effect_from_name("twist") == -1 && pst_knee_effect_name(9) == NULL);
    CHECK(pst_knee_effect_from_name("vv_offset") == PST_KNEE_EFFECT_VV_OFFSET);
    CHECK(strcmp(pst_knee_effect_unit(PST_KNEE_EFFECT_VV_OFFSET), "deg") == 0);
    pst_knee_effects_zero(&fx);
    fx.vv_offset_deg = PST_KNEE_EFFECT_VV_OFFSET_MAX * 2;
    CHECK_RC(pst_knee_effects_check(&fx), PST_E_RANGE);
    fx.vv_offset_deg = (pst_real)NAN;
    CHECK_RC(pst_knee_effects_check(&fx), PST_E_NONFINITE);
    CHECK(strcmp(pst_knee_effect_unit(PST_KNEE_EFFECT_SLOPE), "deg") == 0);
}

/* simulate_fx against a knee built by hand: the dishes rotated about their
 * lowest points, the component raised, the PCL's slack lengths shortened at
 * the flexion; responses from pst_knee_laxity_eval. */
static void test_effects_by_hand(void)
{
    static pst_knee_laxity lx;
    pst_knee_effects fx;
    unsigned i, n = 0;
    int c, k;
    double a = 2.5 * 3.14159265358979323846 / 180.0, jl = 1.5, pf = 0.06, flex = 60.0;
    pst_knee_effects_zero(&fx);
    fx.slope_deg = (pst_real)2.5;
    fx.joint_line_mm = (pst_real)jl;
    fx.pcl_flexion = (pst_real)pf;
    fx.vv_offset_deg = (pst_real)0.7; /* a reading offset: added to the VV response */
    CHECK_RC(pst_knee_init(&hand, 1), PST_OK);
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++) {
        pst_knee_bundle b = anchor[i];
        if (b.structure == PST_KNEE_PCL_AL || b.structure == PST_KNEE_PCL_PM) {
            double d0 = b.femur[0] - b.tibia[0], d1 = b.femur[1] - b.tibia[1], d2 = b.femur[2] - b.tibia[2];
            double ref = sqrt(d0 * d0 + d1 * d1 + d2 * d2);
            b.slack_length = (pst_real)(ref / (ref / (double)b.slack_length + pf * flex / 90.0));
        }
        CHECK_RC(pst_knee_add_bundle(&hand, &b), PST_OK);
    }
    hand.implant = knee.implant;
    for (c = 0; c < 2; c++) {
        pst_knee_compartment *m = &hand.implant.compartment[c];
        double r = m->insert_radius, px = m->insert_centre[0], py = m->insert_centre[1] - r;
        m->insert_centre[0] = (pst_real)(px - r * sin(a));
        m->insert_centre[1] = (pst_real)(py + r * cos(a));
    }
    CHECK_RC(pst_knee_set_implant(&hand, &hand.implant), PST_OK);
    hand.component.translation[1] = (pst_real)jl;
    CHECK_RC(pst_knee_laxity_eval(&hand, &lx), PST_OK);
    for (k = 0; k < PST_KNEE_LAXITY_STEPS; k++) { /* the 60-degree VV and AP rows */
        obs[n].protocol = PST_KNEE_PROTOCOL_VV;
        obs[n].pcl_resected = 0;
        obs[n].flexion_deg = (pst_real)flex;
        obs[n].load = (pst_real)(k - 5);
        obs[n].response = 0;
        obs[n + 1] = obs[n];
        obs[n + 1].protocol = PST_KNEE_PROTOCOL_AP;
        obs[n + 1].load = (pst_real)(10 * (k - 5));
        n += 2;
    }
    CHECK_RC(pst_knee_calib_simulate_fx(anchor, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, &fx, obs, n, &cwork,
                                        resp, NULL),
             PST_OK);
    for (k = 0; k < PST_KNEE_LAXITY_STEPS; k++) {
        CHECK_NEAR(resp[2 * k], lx.vv_deg[2][k] + 0.7, TOL_RESP);
        CHECK_NEAR(resp[2 * k + 1], lx.ap_mm[2][k], TOL_RESP);
    }
    fx.slope_deg = (pst_real)NAN;
    CHECK_RC(pst_knee_calib_simulate_fx(anchor, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, &fx, obs, n, &cwork,
                                        resp, NULL),
             PST_E_NONFINITE);
}

/* The reduced knee's rows with effect e of value v and the outside
 * mechanism oof (NULL: none), noise 0.3 / 0.3 (knee_diag_cases.h). */
static unsigned hidden(int e, double v, const kdc_outside *oof, unsigned long long seed)
{
    pst_knee_effects fx;
    rng_lcg rng;
    unsigned n = 0;
    pst_knee_effects_zero(&fx);
    if (e != PST_KNEE_EFFECT_NONE) CHECK_RC(pst_knee_effects_set(&fx, e, (pst_real)v), PST_OK);
    rng_lcg_seed(&rng, seed);
    CHECK_RC(kdc_rows(reduced, n_reduced, &knee.implant, &fx, oof, &rng, obs, &n, &cwork, resp), PST_OK);
    return n;
}

static int diagnose(unsigned n)
{
    pst_knee_diag_options opt;
    kdc_options(&opt);
    return pst_knee_diagnose(reduced, n_reduced, &knee.implant, 1, obs, n, &opt, &dwork, &res, NULL);
}

static void test_named(int e, double v, double tol)
{
    unsigned n = hidden(e, v, NULL, 11u + (unsigned)e);
    CHECK_RC(diagnose(n), PST_OK);
    CHECK(res.verdict == PST_KNEE_DIAG_CAUSE);
    CHECK(res.cause == e);
    CHECK_NEAR(res.effect_value, v, tol);
    CHECK(res.extended_p >= PST_KNEE_DIAG_ALPHA && res.extended_chi2 < res.baseline_chi2);
    CHECK(res.candidate[e - 1].heldout < res.baseline_heldout);
    if (res.cause != e)
        fprintf(stderr, "hidden %s %g: verdict %d cause %d split_z %g\n", pst_knee_effect_name(e), v, res.verdict,
                res.cause, (double)res.split_z);
}

static void test_clean_and_outside(void)
{
    kdc_outside oof;
    unsigned n = hidden(PST_KNEE_EFFECT_NONE, 0.0, NULL, 4u), k;
    double sum;
    CHECK_RC(diagnose(n), PST_OK);
    CHECK(res.verdict == PST_KNEE_DIAG_ADEQUATE && res.cause == PST_KNEE_EFFECT_NONE);
    CHECK(res.baseline_p >= PST_KNEE_DIAG_ALPHA);
    CHECK(res.n_cells == 8 && res.n_params == 16 && res.n_obs == 88);
    CHECK(res.effective_params > 1 && res.effective_params < 16);
    /* an offset per curve (SD 0.5): no candidate moves each curve its own way */
    memset(&oof, 0, sizeof oof);
    oof.curve_offset = 0.5;
    n = hidden(PST_KNEE_EFFECT_NONE, 0.0, &oof, 6u);
    CHECK_RC(diagnose(n), PST_OK);
    CHECK(res.verdict == PST_KNEE_DIAG_UNEXPLAINED && res.cause == PST_KNEE_EFFECT_NONE);
    CHECK(res.closest != PST_KNEE_EFFECT_NONE);
    CHECK(res.worst_cell >= 0 && res.worst_cell < res.n_cells);
    for (k = 0, sum = 0; k < (unsigned)res.n_cells; k++) sum += res.cell_chi2[k]; /* the cells hold every row */
    CHECK_NEAR(sum, res.baseline_chi2, 1e-3 * res.baseline_chi2);
    CHECK(res.cell_chi2[res.worst_cell] > 2 * (pst_real)res.cell_n[res.worst_cell]);
}

static void test_bad_input(void)
{
    pst_knee_diag_options opt;
    unsigned bad = 0, n = kp_simulate_rows(obs);
    memset(&opt, 0, sizeof opt);
    CHECK_RC(pst_knee_diagnose(NULL, n_reduced, &knee.implant, 1, obs, n, &opt, &dwork, &res, &bad), PST_E_NULL);
    CHECK_RC(pst_knee_diagnose(reduced, n_reduced, &knee.implant, 1, obs, 0, &opt, &dwork, &res, &bad), PST_E_ARG);
    CHECK_RC(pst_knee_diagnose(reduced, n_reduced, &knee.implant, 1, obs, PST_KNEE_CALIB_MAX_OBS + 1u, &opt, &dwork,
                               &res, &bad),
             PST_E_ARG);
    CHECK_RC(pst_knee_diagnose(reduced, n_reduced, &knee.implant, 1, dwork.train, n, &opt, &dwork, &res, &bad),
             PST_E_ARG);
    opt.noise_vv_deg = (pst_real)NAN;
    CHECK_RC(pst_knee_diagnose(reduced, n_reduced, &knee.implant, 1, obs, n, &opt, &dwork, &res, &bad),
             PST_E_NONFINITE);
    CHECK(bad == n);
    opt.noise_vv_deg = PST_R(1e-6);
    CHECK_RC(pst_knee_diagnose(reduced, n_reduced, &knee.implant, 1, obs, n, &opt, &dwork, &res, &bad), PST_E_RANGE);
    opt.noise_vv_deg = 0;
    obs[3].flexion_deg = (pst_real)INFINITY;
    CHECK_RC(pst_knee_diagnose(reduced, n_reduced, &knee.implant, 1, obs, n, &opt, &dwork, &res, &bad),
             PST_E_NONFINITE);
    CHECK(bad == 3);
    obs[3].flexion_deg = 0;
    CHECK_RC(pst_knee_calibrate_fx(reduced, n_reduced, &knee.implant, 1, obs, n, NULL, NULL, PST_KNEE_EFFECT_COUNT,
                                   &cwork, &fit, &bad),
             PST_E_ARG);
    CHECK(bad == n);
}

int main(void)
{
    load();
    printf("sizeof pst_knee_diag_result %u, pst_knee_diag_work %u, pst_knee_calib_work %u, "
           "pst_knee_calib_result %u\n",
           (unsigned)sizeof(pst_knee_diag_result), (unsigned)sizeof(pst_knee_diag_work),
           (unsigned)sizeof(pst_knee_calib_work), (unsigned)sizeof(pst_knee_calib_result));
    CHECK(n_reduced == 19);
    test_effects_api();
    test_effects_by_hand();
    test_bad_input();
    test_named(PST_KNEE_EFFECT_SLOPE, 3.0, 0.5);
    test_named(PST_KNEE_EFFECT_JOINT_LINE, 2.0, 0.5);
    test_named(PST_KNEE_EFFECT_PCL_FLEXION, 0.08, 0.02);
    test_named(PST_KNEE_EFFECT_VV_OFFSET, 0.8, 0.1);
    test_clean_and_outside();
    return check_report("test_knee_diagnose");
}
