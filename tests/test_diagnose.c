/* SPDX-License-Identifier: BSD-3-Clause */
/* test_diagnose.c - the effects of pst_effects.h, the effect fit of
 * pst_calibrate, and pst_diagnose on data with a hidden effect. */
#include <string.h>
#include <time.h>

#include "../benchmarks/diag_cases.h"
#include "check.h"
#include "pst.h"

#ifdef PST_REAL_FLOAT
#define TOL_DEG 2e-3
#else
#define TOL_DEG 1e-6
#endif

/* internal to the library (src/infer/gof.h), tested here for their values */
pst_real pst_gof_chi2_p(pst_real chi2, pst_real nu);
pst_real pst_gof_f_p(pst_real f, pst_real nu1, pst_real nu2);

static pst_capsule cap;
static pst_calibrate_work cwork;
static pst_calibrate_result cres;
static pst_diagnose_work dwork;
static pst_diagnose_result dres, dres2;
static dc_case cs;

/* The decision's order (pst_diagnose.h steps 4-5) on the figures of a result:
 * of the candidates that can become the cause (fitted, BIC past the margin,
 * fit within the noise) the one of least BIC is predicted held out, and no
 * other: it is the cause when it passes the gain, else there is none.
 * Returns how many were predicted; -1 when the result departs from the rule. */
static int handover_order(const pst_diagnose_result *r)
{
    int used[PST_DIAG_CANDIDATES] = {0}, k, c, predicted = 0, stop = 0;
    double bar = (double)r->baseline_criterion - (double)PST_DIAG_BIC_MARGIN;
    for (k = 0; k < PST_DIAG_CANDIDATES; k++) {
        int b = -1;
        for (c = 0; c < PST_DIAG_CANDIDATES; c++) {
            const pst_diag_candidate *cd = &r->candidate[c];
            if (used[c] || cd->status != PST_OK || cd->screened ||
                !((double)cd->criterion < bar) || !(r->candidate_p[c] >= PST_DIAG_ALPHA))
                continue;
            if (b < 0 || cd->criterion < r->candidate[b].criterion) b = c;
        }
        if (b < 0) break;
        used[b] = 1;
        if (stop) { /* past the cause, or beyond the bar: not predicted */
            if (r->candidate[b].heldout_rmse_deg != PST_R(0.0)) return -1;
            continue;
        }
        if (!(r->candidate[b].heldout_rmse_deg > PST_R(0.0))) return -1;
        predicted++;
        if (r->candidate[b].heldout_rmse_deg <
            (PST_R(1.0) - PST_DIAG_MIN_HELDOUT_GAIN) * r->heldout_baseline_rmse_deg) {
            if (r->cause != r->candidate[b].effect) return -1; /* the first to pass is the cause */
            stop = 1;
            continue;
        }
        stop = 1; /* a failed gain ends the search: nothing after it predicted */
    }
    if (!stop && r->cause != PST_EFFECT_NONE) return -1;
    return predicted;
}

static void test_effects_forward(void)
{
    pst_geometry g, g2;
    pst_capsule_params p, p2;
    pst_effects fx;
    pst_real tq[3] = {PST_R(1.0), PST_R(3.0), PST_R(5.0)}, a0[3], a1[3];
    int s0[3], s1[3], d, i;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&p);
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    /* neutral offset: +value on IR, -value on ER, nothing on ad/ab */
    pst_effects_zero(&fx);
    fx.neutral_offset_deg = PST_R(5.0);
    for (d = 0; d < PST_DOF_COUNT; d++) {
        pst_real want = d == PST_DOF_IR ? PST_R(5.0) : (d == PST_DOF_ER ? PST_R(-5.0) : PST_R(0.0));
        CHECK_RC(pst_laxity_curve(&cap, (pst_dof)d, PST_R(30.0), tq, 3, a0, s0), PST_OK);
        CHECK_RC(pst_effects_laxity_curve(&cap, &fx, (pst_dof)d, PST_R(30.0), tq, 3, a1, s1), PST_OK);
        for (i = 0; i < 3; i++) CHECK_NEAR(a1[i] - a0[i], want, TOL_DEG);
    }
    /* matrix stiffness: capsule torque + k theta balances the applied torque;
     * stiffer, so smaller angles */
    pst_effects_zero(&fx);
    fx.matrix_stiffness_Nm_deg = PST_R(0.04);
    for (d = 0; d < PST_DOF_COUNT; d++) {
        CHECK_RC(pst_laxity_curve(&cap, (pst_dof)d, PST_R(60.0), tq, 3, a0, s0), PST_OK);
        CHECK_RC(pst_effects_laxity_curve(&cap, &fx, (pst_dof)d, PST_R(60.0), tq, 3, a1, s1), PST_OK);
        for (i = 0; i < 3; i++) {
            pst_real t;
            CHECK(s1[i] == PST_OK && a1[i] < a0[i]);
            CHECK_RC(pst_dof_restoring_torque(&cap, (pst_dof)d, PST_R(60.0), a1[i], &t), PST_OK);
            CHECK_NEAR(t + PST_R(0.04) * a1[i], tq[i], 2e-3);
        }
    }
    /* zero effects = the base model exactly */
    pst_effects_zero(&fx);
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_AB, PST_R(0.0), tq, 3, a0, s0), PST_OK);
    CHECK_RC(pst_effects_laxity_curve(&cap, &fx, PST_DOF_AB, PST_R(0.0), tq, 3, a1, s1), PST_OK);
    CHECK(memcmp(a0, a1, sizeof a0) == 0);
    /* twist and wrap radius act on params and geometry */
    fx.twist_deg = PST_R(-20.0);
    fx.wrap_radius_mm = PST_R(3.0);
    CHECK_RC(pst_effects_apply(&p, &g, &fx, &p2, &g2), PST_OK);
    CHECK_NEAR(p2.twist_deg, p.twist_deg - PST_R(20.0), 1e-6);
    CHECK_NEAR(g2.wrap_diameter, g.wrap_diameter + PST_R(6.0), 1e-6);
    /* ranges, NaN, names */
    fx.matrix_stiffness_Nm_deg = PST_R(-0.01);
    CHECK_RC(pst_effects_check(&fx), PST_E_RANGE);
    fx.matrix_stiffness_Nm_deg = (pst_real)NAN;
    CHECK_RC(pst_effects_check(&fx), PST_E_NONFINITE);
    CHECK_RC(pst_effects_check(NULL), PST_E_NULL);
    CHECK_RC(pst_effects_laxity_curve(&cap, &fx, PST_DOF_IR, PST_R(0.0), tq, 3, a1, s1),
             PST_E_NONFINITE);
    pst_effects_zero(&fx);
    fx.twist_deg = PST_R(80.0);
    CHECK_RC(pst_effects_apply(&p, &g, &fx, &p2, &g2), PST_E_RANGE); /* 33.5 + 80 > 90 */
    for (d = 0; d < PST_EFFECT_COUNT; d++) CHECK(pst_effect_from_name(pst_effect_name(d)) == d);
    CHECK(pst_effect_from_name("matrix") == -1 && pst_effect_name(PST_EFFECT_COUNT) == NULL);
    CHECK_RC(pst_effects_set(&fx, PST_EFFECT_NONE, PST_R(1.0)), PST_E_ARG);
}

/* The torque offset is the base curve at the shifted torque; a point it
 * leaves without load is preloaded. The pubofemoral engagement is the base
 * model with the sectors' 3-4 pre-strain changed at that flexion. */
static void test_new_effects_forward(void)
{
    pst_capsule_params p, q;
    pst_geometry g;
    pst_effects fx;
    pst_laxity_metrics m;
    pst_real tq[3] = {PST_R(0.5), PST_R(2.0), PST_R(5.0)}, ts[3], a0[3], a1[3];
    int s0[3], s1[3], d, k;
    pst_capsule_params_nominal(&p);
    dc_geometry(&g);
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    pst_effects_zero(&fx);
    fx.torque_offset_Nm = PST_R(0.4);
    for (k = 0; k < 3; k++) ts[k] = tq[k] + fx.torque_offset_Nm;
    for (d = 0; d < PST_DOF_COUNT; d++) {
        CHECK_RC(pst_effects_laxity_curve(&cap, &fx, (pst_dof)d, PST_R(30.0), tq, 3, a1, s1), PST_OK);
        CHECK_RC(pst_laxity_curve(&cap, (pst_dof)d, PST_R(30.0), ts, 3, a0, s0), PST_OK);
        for (k = 0; k < 3; k++) CHECK(s0[k] == s1[k] && a0[k] == a1[k]);
    }
    fx.torque_offset_Nm = PST_R(-1.0); /* 0.5 N*m carries no load: preloaded, angle 0 */
    CHECK_RC(pst_effects_laxity_curve(&cap, &fx, PST_DOF_IR, PST_R(0.0), tq, 3, a1, s1), PST_OK);
    CHECK(s1[0] == PST_E_PRELOADED && a1[0] == PST_R(0.0) && s1[1] == PST_OK && a1[1] > PST_R(0.0));
    fx.torque_offset_Nm = PST_R(3.0);
    CHECK_RC(pst_effects_check(&fx), PST_E_RANGE);
    pst_effects_zero(&fx);
    fx.pubofemoral = PST_R(0.1);
    CHECK_RC(pst_effects_params_at(&p, &fx, PST_R(30.0), &q), PST_OK);
    CHECK_NEAR(q.prestrain[2] - p.prestrain[2], 0.1 * (1.0 - 30.0 / 90.0), 1e-6);
    CHECK_NEAR(q.prestrain[3] - p.prestrain[3], 0.1 * (1.0 - 30.0 / 90.0), 1e-6);
    CHECK(q.prestrain[0] == p.prestrain[0] && q.prestrain[4] == p.prestrain[4]);
    CHECK_RC(pst_effects_params_at(&p, &fx, PST_R(90.0), &q), PST_OK);
    CHECK(q.prestrain[2] == p.prestrain[2]);
    CHECK_RC(pst_effects_metrics_eval(&cap, &fx, &m), PST_E_ARG); /* one capsule per flexion */
    p.prestrain[2] = PST_R(1.55); /* + 0.1 at 0 deg leaves the pre-strain range */
    CHECK_RC(pst_effects_params_at(&p, &fx, PST_R(0.0), &q), PST_E_RANGE);
    CHECK_RC(pst_effects_params_at(&p, &fx, PST_R(0.0), NULL), PST_E_NULL);
    fx.pubofemoral = PST_R(0.6);
    CHECK_RC(pst_effects_params_at(&p, &fx, PST_R(0.0), &q), PST_E_RANGE);
    CHECK(strcmp(pst_effect_name(PST_EFFECT_TORQUE_OFFSET), "torque_offset") == 0 &&
          pst_effect_from_name("pubofemoral") == PST_EFFECT_PUBOFEMORAL);
}

/* Noise-free data with one effect, fit from the true capsule with the effect at 0:
 * the effect is recovered and the fit is exact. */
static void test_effect_fit(void)
{
    static const struct { int effect; double value, head, tol; } c[] = {
        {PST_EFFECT_NEUTRAL_OFFSET, -6.0, 32.0, 0.01},
        {PST_EFFECT_MATRIX_STIFFNESS, 0.045, 32.0, 1e-4},
        {PST_EFFECT_WRAP_RADIUS, 3.5, 38.0, 0.05}, /* where the larger sphere is touched */
        {PST_EFFECT_TWIST, 18.0, 32.0, 0.05},
        {PST_EFFECT_TORQUE_OFFSET, 0.3, 32.0, 1e-3},
        {PST_EFFECT_PUBOFEMORAL, -0.12, 32.0, 1e-3}};
    unsigned k;
    for (k = 0; k < sizeof c / sizeof c[0]; k++) {
        pst_geometry g;
        pst_calibrate_options o;
        unsigned bad = 0, i;
        CHECK(dc_make(4242u + k, PST_EFFECT_NONE, 1, &cs) == 0);
        dc_geometry(&g);
        g.wrap_diameter = (pst_real)c[k].head;
        pst_effects_zero(&cs.fx);
        CHECK_RC(pst_effects_set(&cs.fx, c[k].effect, (pst_real)c[k].value), PST_OK);
        CHECK_RC(pst_effects_predict(&cs.truth, &g, &cs.fx, PST_SIDE_RIGHT, cs.obs, cs.n, &cap,
                                     cwork.angle, cwork.status),
                 PST_OK);
        for (i = 0; i < cs.n; i++) {
            CHECK(cwork.status[i] == PST_OK);
            cs.obs[i].angle_deg = cwork.angle[i];
        }
        memset(&o, 0, sizeof o);
        o.fit_effect = c[k].effect;
        CHECK_RC(pst_calibrate(&g, &cs.truth, cs.obs, cs.n, &o, &cwork, &cres, &bad), PST_OK);
        if (c[k].effect == PST_EFFECT_TWIST) {
            CHECK_NEAR(cres.params.twist_deg - cs.truth.twist_deg, c[k].value, c[k].tol);
            CHECK(cres.n_params == 13 && cres.effect == PST_EFFECT_TWIST);
        } else {
            CHECK_NEAR(cres.effect_value, c[k].value, c[k].tol);
            {
                pst_real v = PST_R(0.0);
                CHECK_RC(pst_effects_get(&cres.effects, c[k].effect, &v), PST_OK);
                CHECK_NEAR(v, c[k].value, c[k].tol);
            }
            CHECK(cres.n_params == 13 && cres.effect == c[k].effect);
            CHECK(cres.effect_determined == PST_CALIB_DETERMINED);
        }
        CHECK(cres.rmse_deg < 0.05);
        if (cres.rmse_deg >= 0.05)
            printf("  effect fit %s: rmse %g, value %g\n", pst_effect_name(c[k].effect),
                   (double)cres.rmse_deg, (double)cres.effect_value);
    }
}

/* Hidden effects at the design sizes, fixed seeds: named, and the held-out
 * error improves; effect-free data gives none. The wrap radius is
 * unidentifiable on this geometry (docs/findings.md): it must not be blamed on another cause. */
static void test_hidden(void)
{
    pst_geometry g;
    pst_capsule_params start;
    int e, k, named = 0, total = 0;
    double worst_ms = 0.0;
    dc_geometry(&g);
    pst_capsule_params_nominal(&start);
    for (e = 0; e < PST_EFFECT_COUNT; e++) {
        int cases = e == PST_EFFECT_NONE ? 4 : (e == PST_EFFECT_WRAP_RADIUS ? 1 : 3);
        /* not a candidate: where a fibre touches the neck it moves the angles by
         * < 0.3 deg on this geometry; never named as another cause */
        int neck = e == PST_EFFECT_NECK_CONTACT;
        for (k = 0; k < cases; k++) {
            uint64_t seed = 910000u + 100u * (uint64_t)e + (uint64_t)k;
            clock_t t0;
            double ms;
            /* the pubofemoral sectors carry ad-abduction, hardly I-E: measured with ad-ab */
            CHECK(dc_make(seed, e, e == PST_EFFECT_PUBOFEMORAL || neck ? 1 : k % 2, &cs) == 0);
            t0 = clock();
            CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, NULL, &dwork, &dres), PST_OK);
            ms = 1e3 * (double)(clock() - t0) / CLOCKS_PER_SEC;
            CHECK(handover_order(&dres) >= 0);
            if (ms > worst_ms) worst_ms = ms;
            if (e == PST_EFFECT_WRAP_RADIUS) {
                CHECK(dres.cause == PST_EFFECT_NONE || dres.cause == PST_EFFECT_WRAP_RADIUS);
                continue;
            }
            if (neck) {
                CHECK(dres.cause == PST_EFFECT_NONE && dres.verdict != PST_DIAG_CAUSE);
                continue;
            }
            total++;
            named += dres.cause == e;
            CHECK(dres.cause == e);
            if (e != PST_EFFECT_NONE) CHECK(!dres.candidate[e - 1].screened); /* never screened */
            /* in family: the base model (none) or the named extension fits within the noise */
            CHECK(dres.verdict == (e == PST_EFFECT_NONE ? PST_DIAG_ADEQUATE : PST_DIAG_CAUSE));
            CHECK(dres.noise_source == PST_CALIB_NOISE_ESTIMATED && dres.n_outliers == 0);
            /* the noise from the curves' roughness: near the truth without misfit (a misfit
             * curved in torque inflates it: conservative) */
            if (e == PST_EFFECT_NONE)
                CHECK(dres.noise_deg > 0.7 * cs.noise && dres.noise_deg < 1.4 * cs.noise);
            CHECK(dres.extended_p >= PST_DIAG_ALPHA);
            if (dres.cause != e)
                printf("  hidden %s %.4g (seed %lu): named %s\n", pst_effect_name(e), cs.size,
                       (unsigned long)seed, pst_effect_name(dres.cause));
            if (e == PST_EFFECT_NONE) continue;
            if (dres.heldout_extended_rmse_deg >= 0.75 * dres.heldout_baseline_rmse_deg)
                printf("  hidden %s %.4g (seed %lu): held out %.3f -> %.3f deg\n",
                       pst_effect_name(e), cs.size, (unsigned long)seed,
                       (double)dres.heldout_baseline_rmse_deg,
                       (double)dres.heldout_extended_rmse_deg);
            /* held-out error at least 40 % lower (the torque offset 25 %: the sectors'
             * pre-strains absorb part of it), the estimate within 10 % (or 4 SE) */
            CHECK(dres.heldout_extended_rmse_deg <
                  (e == PST_EFFECT_TORQUE_OFFSET ? 0.75 : 0.6) * dres.heldout_baseline_rmse_deg);
            CHECK(fabs((double)dres.effect_value - cs.size) <
                  fmax(0.1 * fabs(cs.size), 4.0 * (double)dres.effect_std_error));
            CHECK(dres.extended_rmse_deg < 2.0 * cs.noise);
        }
    }
    printf("  hidden effects: %d / %d named; worst CPU per diagnose %.0f ms\n", named, total,
           worst_ms);
    /* I-E curves only: the pubofemoral sectors hardly act in I-E; a hidden engagement must
     * not be blamed on another cause */
    for (k = 0; k < 2; k++) {
        CHECK(dc_make(910610u + (uint64_t)k, PST_EFFECT_PUBOFEMORAL, 0, &cs) == 0);
        CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, NULL, &dwork, &dres), PST_OK);
        CHECK(dres.cause == PST_EFFECT_NONE || dres.cause == PST_EFFECT_PUBOFEMORAL);
    }
    /* the 1 s target is a benchmark figure (bench_diagnose), printed here only */
    /* determinism and errors */
    CHECK(dc_make(910001u, PST_EFFECT_TWIST, 0, &cs) == 0);
    CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, NULL, &dwork, &dres), PST_OK);
    CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, NULL, &dwork, &dres2), PST_OK);
    CHECK(memcmp(&dres, &dres2, sizeof dres) == 0);
    CHECK(dres.split == 0 && dres.folds == 2 && dres.heldout_points > 0);
    memset(&dres2, 0x5a, sizeof dres2);
    memcpy(&dres, &dres2, sizeof dres);
    CHECK_RC(pst_diagnose(&g, &start, cs.obs, PST_CALIB_PARAMS, NULL, &dwork, &dres), PST_E_ARG);
    CHECK_RC(pst_diagnose(NULL, &start, cs.obs, cs.n, NULL, &dwork, &dres), PST_E_NULL);
    CHECK(memcmp(&dres, &dres2, sizeof dres) == 0); /* untouched on error */
}

/* The tail probabilities against tabulated quantiles. */
static void test_gof_stats(void)
{
    CHECK_NEAR(pst_gof_chi2_p(PST_R(3.841459), PST_R(1.0)), 0.05, 1e-4);
    CHECK_NEAR(pst_gof_chi2_p(PST_R(18.307), PST_R(10.0)), 0.05, 1e-4);
    CHECK_NEAR(pst_gof_chi2_p(PST_R(100.425), PST_R(70.0)), 0.01, 2e-4);
    CHECK_NEAR(pst_gof_chi2_p(PST_R(23.5), PST_R(3.0)) / 3.18e-5, 1.0, 0.02);
    CHECK(pst_gof_chi2_p(PST_R(0.0), PST_R(5.0)) == PST_R(1.0));
    CHECK_NEAR(pst_gof_f_p(PST_R(1.0), PST_R(10.0), PST_R(10.0)), 0.5, 1e-4);
    CHECK_NEAR(pst_gof_f_p(PST_R(2.978), PST_R(10.0), PST_R(10.0)), 0.05, 2e-4);
    CHECK_NEAR(pst_gof_f_p(PST_R(1.53), PST_R(60.0), PST_R(120.0)), 0.025, 2e-3);
    CHECK(pst_gof_f_p(PST_R(50.0), PST_R(60.0), PST_R(40.0)) < 1e-10);
}

/* Mechanisms outside the candidate list (diag_cases.h, dc_make_oof): never a
 * named cause; where the baseline misses by more than 1.5 x the noise the
 * verdict is unexplained, the closest candidate's fit rejected too, and the
 * worst residual cell sits where the mechanism acts (pubofemoral: abduction
 * at the ends of the flexion range). Gross errors are flagged as outliers, not
 * taken as physics. */
static void test_open_world(void)
{
    pst_geometry g;
    pst_capsule_params start;
    pst_diagnose_options opt;
    int m, k, unexplained = 0, bad = 0;
    dc_geometry(&g);
    pst_capsule_params_nominal(&start);
    for (m = 0; m < DC_OOF_COUNT; m++)
        for (k = 0; k < 2; k++) {
            uint64_t seed = 930000u + 100u * (uint64_t)m + (uint64_t)k;
            unsigned i, hit = 0, want = 0, wrong = 0;
            CHECK(dc_make_oof(seed, m, k % 2, &cs) == 0);
            memset(&opt, 0, sizeof opt);
            if (k == 1) opt.noise_deg = (pst_real)cs.noise; /* stated in the file */
            CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, &opt, &dwork, &dres), PST_OK);
            /* the torque offset and the pubofemoral engagement are candidates now: their
             * own name or none (a small one within the noise); any other name is wrong */
            if (dc_oof_effect[m] == PST_EFFECT_NONE)
                CHECK(dres.verdict != PST_DIAG_CAUSE && dres.cause == PST_EFFECT_NONE);
            else
                CHECK(dres.cause == PST_EFFECT_NONE || dres.cause == dc_oof_effect[m]);
            if (dres.verdict == PST_DIAG_CAUSE && dres.cause != dc_oof_effect[m])
                printf("  %s (seed %lu): named %d\n", dc_oof_name[m], (unsigned long)seed,
                       dres.cause);
            CHECK(dres.noise_source == (k == 1 ? PST_CALIB_NOISE_GIVEN : PST_CALIB_NOISE_ESTIMATED));
            for (i = 0; i < cs.n; i++) {
                want += cs.outlier[i];
                hit += cs.outlier[i] && dres.outlier[i];
                wrong += !cs.outlier[i] && dres.outlier[i];
            }
            if (m == DC_OOF_OUTLIERS) {
                CHECK(hit * 4 >= want * 3 && wrong <= 1);
                CHECK((unsigned)dres.n_outliers == hit + wrong);
                continue;
            }
            CHECK(wrong <= 1);
            if (!((double)dres.baseline_rmse_deg > 1.5 * cs.noise) || dres.verdict == PST_DIAG_CAUSE)
                continue;
            bad++;
            unexplained += dres.verdict == PST_DIAG_UNEXPLAINED;
            CHECK(dres.verdict == PST_DIAG_UNEXPLAINED);
            CHECK(dres.baseline_p < PST_DIAG_ALPHA && dres.closest != PST_EFFECT_NONE);
            CHECK(dres.candidate_p[PST_DIAG_INDEX(dres.closest)] < PST_DIAG_ALPHA);
            CHECK(!dres.candidate[PST_DIAG_INDEX(dres.closest)].screened); /* the closest is a fit */
            CHECK(dres.worst_cell >= 0 && dres.worst_cell < dres.n_cells);
            if (dres.worst_cell < 0) continue;
            if (m == DC_OOF_PUBOFEMORAL) { /* its signature, when not named */
                CHECK(dres.cell_dof[dres.worst_cell] == PST_DOF_AB);
                CHECK(dres.cell_flexion_deg[dres.worst_cell] == PST_R(0.0) ||
                      dres.cell_flexion_deg[dres.worst_cell] == PST_R(90.0));
            }
        }
    printf("  out of family: %d / %d with a baseline worse than 1.5 x noise unexplained\n",
           unexplained, bad);
    CHECK(bad >= 2); /* the curve offsets: the geometry is a candidate now (test_geometry) */
}

/* A specimen of dc_make (no effect) measured on the shape geometry of scores
 * truth[] (a 32 mm head) with its noise: its angles replaced. */
static int geometry_case(uint64_t seed, const pst_real *truth, int adab)
{
    pst_geometry g;
    rng_lcg r;
    unsigned i, k = 0;
    if (dc_make(seed, PST_EFFECT_NONE, adab, &cs) != 0) return -1;
    if (pst_shape_geometry(truth, (pst_real)DC_HEAD_MM, &g) != PST_OK ||
        pst_effects_predict(&cs.truth, &g, NULL, PST_SIDE_RIGHT, cs.obs, cs.n, &cap, cwork.angle,
                            cwork.status) != PST_OK)
        return -1;
    rng_lcg_seed(&r, seed + 17u);
    for (i = 0; i < cs.n; i++) {
        if (cwork.status[i] != PST_OK) continue;
        cs.obs[k] = cs.obs[i];
        cs.obs[k++].angle_deg = (pst_real)((double)cwork.angle[i] + cs.noise * rng_lcg_normal(&r));
    }
    cs.n = k;
    return 0;
}

/* The geometry candidate (step 2b): a specimen whose attachments have other
 * shape scores than the ones assumed is named geometry, with the scores
 * recovered and the held-out error lower; on the assumed geometry (also away
 * from the mean shape) nothing is named; invalid assumed scores are errors. */
static void test_geometry(void)
{
    static const struct { pst_real assumed[4], truth[4]; int adab, named; } c[] = {
        {{0, 0, 0, 0}, {PST_R(1.5), 0, PST_R(-1.2), 0}, 1, 1},
        {{0, 0, 0, 0}, {0, PST_R(-1.4), 0, PST_R(1.3)}, 0, 1},
        {{PST_R(1.0), 0, 0, PST_R(-0.5)}, {PST_R(1.0), PST_R(1.5), 0, PST_R(-0.5)}, 0, 1},
        {{PST_R(1.0), 0, 0, PST_R(-0.5)}, {PST_R(1.0), 0, 0, PST_R(-0.5)}, 1, 0},
        {{0, 0, 0, 0}, {0, 0, 0, 0}, 0, 0}};
    pst_capsule_params start;
    pst_diagnose_options opt;
    pst_geometry g;
    unsigned k;
    int j;
    pst_capsule_params_nominal(&start);
    for (k = 0; k < sizeof c / sizeof c[0]; k++) {
        CHECK(geometry_case(950000u + k, c[k].truth, c[k].adab) == 0);
        memset(&opt, 0, sizeof opt);
        for (j = 0; j < PST_SHAPE_MODES; j++) opt.pcs[j] = c[k].assumed[j];
        CHECK_RC(pst_shape_geometry(opt.pcs, (pst_real)DC_HEAD_MM, &g), PST_OK);
        CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, &opt, &dwork, &dres), PST_OK);
        if (!c[k].named) {
            CHECK(dres.verdict == PST_DIAG_ADEQUATE && dres.cause == PST_EFFECT_NONE);
            continue;
        }
        CHECK(dres.verdict == PST_DIAG_CAUSE && dres.cause == PST_DIAG_GEOMETRY);
        CHECK(!dres.candidate[PST_DIAG_INDEX(PST_DIAG_GEOMETRY)].screened);
        CHECK(dres.heldout_extended_rmse_deg < 0.6 * dres.heldout_baseline_rmse_deg);
        CHECK(dres.extended_p >= PST_DIAG_ALPHA && dres.extended_rmse_deg < 1.5 * cs.noise);
        for (j = 0; j < PST_SHAPE_MODES; j++) {
            double e = fabs((double)(dres.geometry_scores[j] - c[k].truth[j]));
            CHECK(e < fmax(0.25, 4.0 * (double)dres.geometry_std_error[j]));
            if (e >= 0.25) printf("  geometry case %u: pc%d %.3f, truth %.3f (se %.3f)\n", k, j + 1,
                                  (double)dres.geometry_scores[j], (double)c[k].truth[j],
                                  (double)dres.geometry_std_error[j]);
        }
        /* the extended model is the fitted geometry: its angles on it */
        CHECK(memcmp(&dres.extended_geometry, &g, sizeof g) != 0);
    }
    opt.pcs[1] = PST_R(3.5);
    CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, &opt, &dwork, &dres), PST_E_RANGE);
    opt.pcs[1] = (pst_real)NAN;
    CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, &opt, &dwork, &dres), PST_E_NONFINITE);
    /* the out-of-family geometry case whose fit ran along the score box's face (PC1 at +3)
     * and out of steps outside the noise (docs/findings.md): its second run reaches the
     * noise; nothing else is named */
    CHECK(dc_make_oof(8300002u, DC_OOF_GEOMETRY, -1, &cs) == 0);
    dc_geometry(&g);
    CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, NULL, &dwork, &dres), PST_OK);
    CHECK(dres.candidate_p[PST_DIAG_INDEX(PST_DIAG_GEOMETRY)] >= PST_DIAG_ALPHA);
    CHECK(dres.cause == PST_EFFECT_NONE || dres.cause == PST_DIAG_GEOMETRY);
    CHECK(dres.closest == PST_DIAG_GEOMETRY);
}

/* The screening (step 2a) keeps its promise: on a hidden pubofemoral
 * engagement with ad-ab curves (the diagnosis whose wrong candidates miss the
 * noise by far), the candidates it leaves unfitted are refitted here in full;
 * each must fail the goodness-of-fit test as its screening said, with a BIC
 * not past the margin, while the cause is still named. */
static void test_screening(void)
{
    pst_geometry g;
    pst_capsule_params start;
    pst_calibrate_options co;
    int c, screened = 0;
    unsigned bad;
    dc_geometry(&g);
    pst_capsule_params_nominal(&start);
    CHECK(dc_make(7600019u, PST_EFFECT_PUBOFEMORAL, 1, &cs) == 0);
    CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, NULL, &dwork, &dres), PST_OK);
    CHECK(dres.verdict == PST_DIAG_CAUSE && dres.cause == PST_EFFECT_PUBOFEMORAL);
    CHECK(!dres.candidate[PST_EFFECT_PUBOFEMORAL - 1].screened);
    for (c = 0; c < PST_DIAG_CANDIDATES; c++) {
        const pst_diag_candidate *cd = &dres.candidate[c];
        pst_real chi2, p;
        if (!cd->screened) continue;
        screened++;
        CHECK(cd->status == PST_OK && cd->heldout_rmse_deg == PST_R(0.0));
        CHECK(dres.candidate_p[c] < PST_DIAG_ALPHA);
        if (cd->effect == PST_DIAG_GEOMETRY) continue; /* not one calibration: test_geometry */
        memset(&co, 0, sizeof co);
        co.fit_effect = cd->effect;
        CHECK_RC(pst_calibrate(&g, &start, cs.obs, cs.n, &co, &cwork, &cres, &bad), PST_OK);
        chi2 = (pst_real)cs.n * cres.rmse_deg * cres.rmse_deg / (dres.noise_deg * dres.noise_deg);
        p = pst_gof_f_p(chi2 / (pst_real)(cs.n - 13u), (pst_real)(cs.n - 13u), dres.noise_dof);
        CHECK(p < PST_DIAG_ALPHA);
        CHECK(cres.rmse_deg > PST_R(2.0) * dres.extended_rmse_deg);
    }
    printf("  screening: %d of %d candidates not fitted\n", screened, PST_DIAG_CANDIDATES);
    CHECK(screened >= 3);
}

/* No hand-over after a failed held-out gain. Mechanism: a torque offset
 * measured on I-E curves alone, where the matrix stiffness changes the steep
 * low-torque end of every curve nearly alike, so that the two fit within
 * the noise with BICs less than the margin apart: whichever has the lower
 * BIC is predicted held out; when it fails the gain the other is not tried
 * (on the studies trying it named a wrong effect 3 times in 4,
 * docs/findings.md), and nothing is named. Every diagnosis of the suite
 * obeys the same order (handover_order). */
static void test_handover(void)
{
    pst_geometry g;
    pst_capsule_params start;
    const pst_diag_candidate *m = &dres.candidate[PST_EFFECT_MATRIX_STIFFNESS - 1],
                             *t = &dres.candidate[PST_EFFECT_TORQUE_OFFSET - 1];
    dc_geometry(&g);
    pst_capsule_params_nominal(&start);
    CHECK(dc_make(7500004u, PST_EFFECT_TORQUE_OFFSET, -1, &cs) == 0 && cs.adab == 0);
    CHECK_RC(pst_diagnose(&g, &start, cs.obs, cs.n, NULL, &dwork, &dres), PST_OK);
    CHECK(m->status == PST_OK && t->status == PST_OK && !m->screened && !t->screened);
    CHECK(fabs((double)(m->criterion - t->criterion)) < (double)PST_DIAG_BIC_MARGIN);
    CHECK(dres.candidate_p[PST_EFFECT_MATRIX_STIFFNESS - 1] >= PST_DIAG_ALPHA &&
          dres.candidate_p[PST_EFFECT_TORQUE_OFFSET - 1] >= PST_DIAG_ALPHA);
    CHECK(handover_order(&dres) == 1); /* one predicted, the other not */
    CHECK((m->heldout_rmse_deg > PST_R(0.0)) != (t->heldout_rmse_deg > PST_R(0.0)));
    CHECK(dres.cause == PST_EFFECT_NONE || dres.cause == PST_EFFECT_TORQUE_OFFSET);
    printf("  no hand-over: matrix BIC %.1f held out %.3f, torque offset BIC %.1f held out %.3f "
           "(baseline %.3f): cause %s\n",
           (double)m->criterion, (double)m->heldout_rmse_deg, (double)t->criterion,
           (double)t->heldout_rmse_deg, (double)dres.heldout_baseline_rmse_deg,
           pst_effect_name(dres.cause));
}

int main(void)
{
    test_effects_forward();
    test_new_effects_forward();
    test_effect_fit();
    test_gof_stats();
    test_open_world();
    test_hidden();
    test_screening();
    test_geometry();
    test_handover();
    printf("  sizeof(pst_diagnose_work) = %u, sizeof(pst_diagnose_result) = %u, "
           "sizeof(pst_effects) = %u\n",
           (unsigned)sizeof(pst_diagnose_work), (unsigned)sizeof(pst_diagnose_result),
           (unsigned)sizeof(pst_effects));
    CHECK(sizeof(pst_effects) == 7 * sizeof(pst_real));
    if (sizeof(void *) == 8) { /* the sizes documented in pst_diagnose.h (x86-64) */
        CHECK(sizeof(pst_diagnose_work) == (sizeof(pst_real) == 8 ? 128832u : 66744u));
        CHECK(sizeof(pst_diagnose_result) == (sizeof(pst_real) == 8 ? 8976u : 5416u));
    }
    return check_report("test_diagnose");
}
