/* SPDX-License-Identifier: BSD-3-Clause */
/* test_knee_calibrate.c - the knee's sequential ligament calibration: the
 * forward model against the laxity protocol, hidden ligament changes
 * recovered from data made by an independent path (bundles edited by hand,
 * pst_knee_laxity_eval), what a protocol cannot see, bad input. */
#include <string.h>

#include "check.h"
#include "../benchmarks/knee_rows.h"
#include "pst.h"
#include "infer/knee_model.h"

#if defined(PST_REAL_FLOAT)
#define TOL_RESP 2e-2   /* float balances to 0.1 N */
#define TOL_FIT 0.1
#else
#define TOL_RESP 1e-6
#define TOL_FIT 0.05
#endif

static pst_knee_bundle nominal[PST_KNEE_ANCHOR_BUNDLES], truth[PST_KNEE_ANCHOR_BUNDLES];
static pst_knee knee;
static pst_knee_calib_work work;
static pst_knee_calib_result fit;
static pst_knee_observation obs[PST_KNEE_CALIB_MAX_OBS];
static pst_real resp[PST_KNEE_CALIB_MAX_OBS];

static void load_anchor(void)
{
    unsigned i;
    CHECK_RC(pst_knee_anchor(&knee), PST_OK);
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++) CHECK_RC(pst_knee_anchor_bundle(i, &nominal[i]), PST_OK);
}

/* The truth by hand: a structure's stiffness times mult, its pre-strain at the
 * reference pose (the frames coinciding) shifted by shift. */
static void edit(pst_knee_bundle *b, unsigned n, int s, double mult, double shift)
{
    unsigned i;
    for (i = 0; i < n; i++) {
        double d0 = b[i].femur[0] - b[i].tibia[0], d1 = b[i].femur[1] - b[i].tibia[1];
        double d2 = b[i].femur[2] - b[i].tibia[2], ref = sqrt(d0 * d0 + d1 * d1 + d2 * d2);
        if (b[i].structure != s) continue;
        b[i].stiffness = (pst_real)(b[i].stiffness * mult);
        b[i].slack_length = (pst_real)(ref / (ref / b[i].slack_length + shift));
    }
}

/* The protocol rows of a knee made from bundles b (PCL stiffness 0 for the
 * resected rows): VV at 0/30/60 and AP at 30/60 intact, AP at 0 resected. */
static unsigned protocol_rows(const pst_knee_bundle *b, int with_ap)
{
    static pst_knee k;
    pst_knee_laxity lx;
    unsigned i, n = 0, pass;
    for (pass = 0; pass < (with_ap ? 2u : 1u); pass++) {
        CHECK_RC(pst_knee_init(&k, 1), PST_OK);
        for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++) {
            pst_knee_bundle x = b[i];
            if (pass == 1 && (x.structure == PST_KNEE_PCL_AL || x.structure == PST_KNEE_PCL_PM)) x.stiffness = 0;
            CHECK_RC(pst_knee_add_bundle(&k, &x), PST_OK);
        }
        CHECK_RC(pst_knee_set_implant(&k, &knee.implant), PST_OK);
        CHECK_RC(pst_knee_laxity_eval(&k, &lx), PST_OK);
        n += (unsigned)knee_pass_rows(&lx, (int)pass, with_ap, obs + n);
    }
    return n;
}

static void test_forward_model(void)
{
    unsigned n = protocol_rows(nominal, 1), i, bad = 99;
    double worst = 0;
    CHECK(n == 66);
    CHECK_RC(pst_knee_calib_simulate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &work, resp,
                                     &bad), PST_OK);
    for (i = 0; i < n; i++)
        if (fabs((double)(resp[i] - obs[i].response)) > worst) worst = fabs((double)(resp[i] - obs[i].response));
    CHECK_NEAR(worst, 0, TOL_RESP); /* the same solves as the laxity protocol, in the same order */
    /* rows in any order give the same responses */
    {
        pst_knee_observation o = obs[0];
        pst_real first = resp[0];
        obs[0] = obs[n - 1];
        obs[n - 1] = o;
        CHECK_RC(pst_knee_calib_simulate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &work,
                                         resp, &bad), PST_OK);
        CHECK_NEAR(resp[n - 1], first, TOL_RESP);
    }
}

/* The fit's Jacobian by the implicit function theorem against central
 * differences of re-solved responses, for every structure of step 1 and the
 * PCL, on the VV and AP rows of a calibrated-looking knee (parameters off the
 * nominal), and for a left knee too; without and with the femoral attachment
 * offsets (per = 2, 5 parameters per structure; offsets of up to 1.5 mm). */
static void test_sensitivities(void)
{
    static const int st[6] = {PST_KNEE_LCL, PST_KNEE_MCL_DEEP, PST_KNEE_PCAP, PST_KNEE_PCL_AL, PST_KNEE_POL,
                              PST_KNEE_MCL_SUPERFICIAL};
    static const double sd[5] = {0.5, 0.05, 1.414, 1.414, 1.414}; /* prior SDs: ln k, shift, offset mm */
    static pst_real sens[PST_KNEE_CALIB_MAX_OBS * PST_KNEE_CALIB_PARAMS], up[PST_KNEE_CALIB_MAX_OBS],
        dn[PST_KNEE_CALIB_MAX_OBS];
    const double h = 1e-4;
    unsigned n = protocol_rows(nominal, 1), i;
    int side, p, j, big = 0, per, big_offset = 0;
    for (per = 2; per <= 5; per += 3)
    for (side = 1; side >= -1; side -= 2) {
        double worst = 0, scale = 0;
        CHECK_RC(pst_knee_model_setup(&work, nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, side, obs, n), PST_OK);
        work.per = per;
        for (p = 0; p < 6; p++) {
            work.structure[p] = st[p];
            work.logk[st[p]] = (pst_real)(0.1 * (p - 2));
            work.shift[st[p]] = (pst_real)(0.01 * (p - 3));
            for (j = 0; per == 5 && j < 3; j++) work.offset[st[p]][j] = (pst_real)(0.5 * ((p + j) % 4) - 0.75);
        }
        CHECK_RC(pst_knee_model_sensitivities(&work, side, obs, n, NULL, 6 * per, resp, sens, 0, NULL), PST_OK);
        for (j = 0; j < 6 * per; j++) {
            int k = j % per, s = st[j / per];
            pst_real *x = k == 0 ? &work.logk[s] : k == 1 ? &work.shift[s] : &work.offset[s][k - 2], keep = *x;
            double step = sd[k] * h * 1e2;
#if defined(PST_REAL_FLOAT)
            step *= 10; /* float balances to 0.1 N: a longer step, a looser check */
#endif
            *x = (pst_real)(keep + step);
            CHECK_RC(pst_knee_model_responses(&work, side, obs, n, NULL, up, NULL), PST_OK);
            *x = (pst_real)(keep - step);
            CHECK_RC(pst_knee_model_responses(&work, side, obs, n, NULL, dn, NULL), PST_OK);
            *x = keep;
            for (i = 0; i < n; i++) {
                double fd = ((double)up[i] - (double)dn[i]) / (2 * step), d = (double)sens[i * PST_KNEE_CALIB_PARAMS + j];
                double e = fabs(fd - d) * sd[k]; /* per prior SD */
                if (e > worst) worst = e;
                if (fabs(d) * sd[k] > scale) scale = fabs(d) * sd[k];
                big += fabs(d) * sd[k] > 0.1;
                big_offset += k >= 2 && fabs(d) * sd[k] > 0.1;
            }
        }
        printf("knee calibrate sensitivities (side %+d, %d per structure): largest %.4g per prior SD, worst "
               "difference from re-solved central differences %.3g\n", side, per, scale, worst);
#if defined(PST_REAL_FLOAT)
        CHECK(worst < 0.05 * scale);
#else
        CHECK(worst < 1e-3 * scale);
#endif
    }
    CHECK(big_offset > 0); /* the offsets' columns are not all zero */
    CHECK(big > 20); /* the rows do see the parameters */
}

static void print_fit(const char *what)
{
    int s;
    printf("%s: rmse %.4g -> %.4g deg, %.4g -> %.4g mm, %.4g -> %.4g mm\n", what,
           (double)fit.step[0].start_rmse, (double)fit.step[0].rmse, (double)fit.step[1].start_rmse,
           (double)fit.step[1].rmse, (double)fit.step[2].start_rmse, (double)fit.step[2].rmse);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++)
        if (fit.fitted[s])
            printf("  structure %d (step %d): ln k %+.4f +- %.4f%s%s, shift %+.4f +- %.4f%s%s\n", s, fit.fitted[s],
                   (double)fit.log_stiffness[s], (double)fit.se_log_stiffness[s], fit.determined[s][0] ? "" : " undetermined",
                   fit.at_bound[s][0] ? " at bound" : "", (double)fit.prestrain[s], (double)fit.se_prestrain[s],
                   fit.determined[s][1] ? "" : " undetermined", fit.at_bound[s][1] ? " at bound" : "");
}

static const double true_shift[PST_KNEE_STRUCTURES] = {0, 0, 0, 0, -0.04, 0, 0.04, 0, -0.04, 0};

static void make_truth(void)
{
    int s;
    memcpy(truth, nominal, sizeof truth);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++)
        if (true_shift[s] != 0) edit(truth, PST_KNEE_ANCHOR_BUNDLES, s, 1.0, true_shift[s]);
}

/* Nearly noise-free rows: the laxity is matched, the well-seen change found. */
static void test_recovery(void)
{
    unsigned n, bad = 0, i;
    pst_knee_calib_options opt = {PST_R(0.01), PST_R(0.02), 0, 0}; /* a weak prior */
    pst_knee_bundle cal[PST_KNEE_ANCHOR_BUNDLES];
    double worst = 0;
    make_truth();
    n = protocol_rows(truth, 1);
    CHECK_RC(pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &opt, &work, &fit,
                                &bad), PST_OK);
    print_fit("knee calibrate, 3 hidden pre-strain shifts");
    CHECK(fit.step[0].n_obs == 33 && fit.step[1].n_obs == 11 && fit.step[2].n_obs == 22);
    CHECK(fit.step[0].noise_source == PST_KNEE_NOISE_GIVEN);
    CHECK(fit.fitted[PST_KNEE_LCL] == 1 && fit.fitted[PST_KNEE_PCAP] == 2 && fit.fitted[PST_KNEE_PCL_PM] == 3);
    CHECK(fit.fitted[PST_KNEE_ALS] == 0 && fit.fitted[PST_KNEE_OTHER] == 0); /* no ALS in the anchor */
    /* the laxity is matched far inside any measurement noise */
    CHECK(fit.step[0].rmse < TOL_FIT && fit.step[1].rmse < TOL_FIT && fit.step[2].rmse < TOL_FIT);
    CHECK(fit.step[2].rmse < 0.1 * fit.step[2].start_rmse || fit.step[2].start_rmse < TOL_FIT);
    /* the PCL change is what step 3's rows see best */
    CHECK(fit.determined[PST_KNEE_PCL_AL][1]);
    CHECK_NEAR(fit.prestrain[PST_KNEE_PCL_AL], 0.04, 0.005);
    /* the fitted responses are the calibrated knee's */
    CHECK_RC(pst_knee_calib_apply(nominal, PST_KNEE_ANCHOR_BUNDLES, &fit, cal), PST_OK);
    CHECK_RC(pst_knee_calib_simulate(cal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &work, resp, &bad),
             PST_OK);
    for (i = 0; i < n; i++)
        if (fabs((double)(resp[i] - fit.fitted_response[i])) > worst)
            worst = fabs((double)(resp[i] - fit.fitted_response[i]));
    CHECK_NEAR(worst, 0, TOL_RESP);
}

/* Changes in every structure at once, stiffness and pre-strain,
 * nearly noise-free: the calibrated knee re-simulates every row kind within
 * 0.1 deg / 0.1 mm. The capsule's resected AP rows also feel the
 * collaterals, which only the VV step moves: the sequential sweeps alone stop
 * short of that (the joint fit after them reaches it). */
static void test_joint(void)
{
    /* one draw of the coverage study's hypercube (ln k, shift per structure) */
    static const int s_[8] = {PST_KNEE_LCL,  PST_KNEE_PFL,    PST_KNEE_MCL_SUPERFICIAL, PST_KNEE_MCL_DEEP,
                              PST_KNEE_POL,  PST_KNEE_PCL_AL, PST_KNEE_PCL_PM,          PST_KNEE_PCAP};
    static const double logk[8] = {-0.21, -0.58, 0.07, -0.30, 0.53, 0.19, -0.20, 0.40};
    static const double shift[8] = {0.023, -0.018, 0.053, -0.023, -0.051, 0.007, 0.014, -0.056};
    unsigned n, bad = 0, i, cnt[3] = {0, 0, 0};
    pst_knee_calib_options opt = {PST_R(0.01), PST_R(0.02), 0, 0};
    pst_knee_bundle cal[PST_KNEE_ANCHOR_BUNDLES];
    double ss[3] = {0, 0, 0};
    int k;
    memcpy(truth, nominal, sizeof truth);
    for (k = 0; k < 8; k++) edit(truth, PST_KNEE_ANCHOR_BUNDLES, s_[k], exp(logk[k]), shift[k]);
    n = protocol_rows(truth, 1);
    CHECK_RC(pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &opt, &work, &fit,
                                &bad), PST_OK);
    print_fit("knee calibrate, hidden changes in every structure");
    CHECK_RC(pst_knee_calib_apply(nominal, PST_KNEE_ANCHOR_BUNDLES, &fit, cal), PST_OK);
    CHECK_RC(pst_knee_calib_simulate(cal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &work, resp, &bad),
             PST_OK);
    for (i = 0; i < n; i++) {
        int kind = obs[i].protocol == PST_KNEE_PROTOCOL_VV ? 0 : obs[i].pcl_resected ? 1 : 2;
        double d = (double)(resp[i] - obs[i].response);
        ss[kind] += d * d;
        cnt[kind]++;
    }
    for (k = 0; k < 3; k++) {
        double rmse = sqrt(ss[k] / cnt[k]);
        printf("  row kind %d: re-simulated rmse %.4f (step record %.4f)\n", k, rmse, (double)fit.step[k].rmse);
        CHECK(rmse < 0.1);
        CHECK_NEAR(fit.step[k].rmse, rmse, 0.01); /* the step records are the joint estimate's */
    }
    for (k = 0; k < PST_KNEE_STRUCTURES; k++) /* joint standard errors: positive, at most the prior's */
        if (fit.fitted[k]) {
            CHECK(fit.se_log_stiffness[k] > 0 && fit.se_log_stiffness[k] <= 1.0001 * PST_KNEE_CALIB_PRIOR_SD_LOGK);
            CHECK(fit.se_prestrain[k] > 0 && fit.se_prestrain[k] <= 1.0001 * PST_KNEE_CALIB_PRIOR_SD_SHIFT);
        }
}

/* Two of the three steps (VV and the resected AP rows) on the nominal knee's
 * own rows: the joint fit takes those two steps' rows only, the third step's
 * structures stay unfitted, the misfit stays nil. */
static void test_joint_subset(void)
{
    unsigned n = protocol_rows(nominal, 1), bad = 0;
    pst_knee_calib_options opt = {PST_R(0.01), PST_R(0.02), 3, 0};
    CHECK_RC(pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &opt, &work, &fit, &bad),
             PST_OK);
    CHECK(fit.fitted[PST_KNEE_LCL] == 1 && fit.fitted[PST_KNEE_PCAP] == 2 && fit.fitted[PST_KNEE_PCL_AL] == 0);
    CHECK(fit.step[2].n_obs == 0 && fit.se_prestrain[PST_KNEE_PCL_AL] == 0 && fit.prestrain[PST_KNEE_PCL_AL] == 0);
    CHECK_NEAR(fit.step[0].rmse, 0, TOL_RESP * 10);
    CHECK_NEAR(fit.step[1].rmse, 0, TOL_RESP * 10);
    CHECK(fit.se_prestrain[PST_KNEE_PCAP] > 0 && fit.se_prestrain[PST_KNEE_PCAP] <= 1.0001 * PST_KNEE_CALIB_PRIOR_SD_SHIFT);
}

/* The suggested curve, measured on the truth and added, shrinks that
 * parameter's standard error in the refit (as the linearised update said). */
static void next_measurement_refit(unsigned n, const pst_knee_calib_options *opt)
{
    pst_knee_calib_next nx = fit.next;
    unsigned i, bad = 0;
    int s = nx.structure, k = nx.parameter;
    double before, after;
    printf("  next measurement: %s at %g deg%s for structure %d's %s: SE %.4f -> %.4f predicted\n",
           nx.protocol == PST_KNEE_PROTOCOL_VV ? "VV" : "AP", (double)nx.flexion_deg,
           nx.pcl_resected ? " (PCL resected)" : "", s, k ? "pre-strain" : "stiffness", (double)nx.se_before,
           (double)nx.se_after);
    CHECK(s >= 0 && s < PST_KNEE_STRUCTURES && fit.fitted[s] && !fit.at_bound[s][k]);
    CHECK(nx.se_after <= nx.se_before);
    if (s < 0 || n + 10 > PST_KNEE_CALIB_MAX_OBS) return;
    before = k ? (double)fit.se_prestrain[s] : (double)fit.se_log_stiffness[s];
    for (i = 0; i < 10; i++) {
        pst_knee_observation *o = &obs[n + i];
        o->protocol = nx.protocol;
        o->pcl_resected = nx.pcl_resected;
        o->flexion_deg = nx.flexion_deg;
        o->load = (pst_real)(i < 5 ? (int)i + 1 : 4 - (int)i) * (nx.protocol == PST_KNEE_PROTOCOL_VV ? 1 : 10);
    }
    CHECK_RC(pst_knee_calib_simulate(truth, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs + n, 10, &work, resp,
                                     &bad), PST_OK);
    for (i = 0; i < 10; i++) obs[n + i].response = resp[i];
    CHECK_RC(pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n + 10, opt, &work, &fit,
                                &bad), PST_OK);
    after = k ? (double)fit.se_prestrain[s] : (double)fit.se_log_stiffness[s];
    printf("  refit with it: SE %.4f -> %.4f\n", before, after);
    CHECK(after < before);
}

/* Seeded noise at a clinical level: every determined parameter's interval
 * holds the truth, and the noise estimate is near the noise added. */
static void test_noisy(void)
{
    unsigned n, bad = 0, i, seed = 12345u;
    int s, k, covered = 0, determined = 0;
    const double sd_vv = 0.3, sd_ap = 0.5;
    pst_knee_calib_options opt = {0, 0, 0, 0};
    make_truth();
    n = protocol_rows(truth, 1);
    for (i = 0; i < n; i++) { /* Box-Muller on a fixed LCG: reproducible */
        double u1, u2, z;
        seed = seed * 1103515245u + 12345u;
        u1 = ((seed >> 8) + 0.5) / 16777216.0;
        seed = seed * 1103515245u + 12345u;
        u2 = ((seed >> 8) + 0.5) / 16777216.0;
        z = sqrt(-2 * log(u1)) * cos(6.283185307179586 * u2);
        obs[i].response += (pst_real)(z * (obs[i].protocol == PST_KNEE_PROTOCOL_VV ? sd_vv : sd_ap));
    }
    CHECK_RC(pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &opt, &work, &fit,
                                &bad), PST_OK);
    print_fit("knee calibrate, the same with noise 0.3 deg / 0.5 mm");
    CHECK(fit.step[0].noise_source == PST_KNEE_NOISE_ESTIMATED);
    CHECK(fit.step[0].noise > 0.5 * sd_vv && fit.step[0].noise < 1.6 * sd_vv);
    CHECK(fit.step[2].noise > 0.5 * sd_ap && fit.step[2].noise < 1.6 * sd_ap);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++)
        for (k = 0; k < 2; k++) {
            double est = k ? (double)fit.prestrain[s] : (double)fit.log_stiffness[s];
            double se = k ? (double)fit.se_prestrain[s] : (double)fit.se_log_stiffness[s];
            double t = k ? true_shift[s] : 0.0;
            if (!fit.fitted[s] || !fit.determined[s][k]) continue;
            determined++;
            covered += fabs(est - t) <= 3 * se;
        }
    printf("  determined %d, truth inside 3 SE: %d\n", determined, covered);
    CHECK(determined >= 1 && covered == determined);
    next_measurement_refit(n, &opt);
    /* fewer parameters are determined than with nearly noise-free rows */
    CHECK(!fit.determined[PST_KNEE_POL][1] && !fit.determined[PST_KNEE_MCL_SUPERFICIAL][0]);
}

/* VV rows alone: the capsule and the PCL are not fitted, and say so. */
static void test_protocol_sees(void)
{
    unsigned n = protocol_rows(nominal, 0), bad = 0;
    CHECK(n == 33);
    CHECK_RC(pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, NULL, &work, &fit, &bad),
             PST_OK);
    CHECK(fit.fitted[PST_KNEE_MCL_DEEP] == 1 && fit.fitted[PST_KNEE_PCAP] == 0 && fit.fitted[PST_KNEE_PCL_AL] == 0);
    CHECK(fit.step[1].n_obs == 0 && fit.step[2].n_obs == 0 && fit.se_prestrain[PST_KNEE_PCAP] == 0);
    CHECK_NEAR(fit.step[0].rmse, 0, TOL_RESP * 10); /* the nominal knee's own rows */
}

/* Hidden femoral attachment offsets (with pre-strain shifts), made by hand
 * on the bundles (each bundle's reference pre-strain kept, as the hypercube
 * and the model do) and measured by pst_knee_laxity_eval: fitted with and
 * without options.offsets, nearly noise-free. With them the calibrated knee
 * (pst_knee_calib_apply, offsets included) re-simulates the rows; the
 * offsets stay inside their box (so no longer than 5 mm); the protocol does
 * not determine them all, and says so; without the option they stay 0. */
static void test_offsets(void)
{
    static const double d[3][3] = {{1.5, -1.0, 0.8}, {-1.2, 0.6, 0.0}, {0.0, 1.0, -1.4}};
    static const int st[3] = {PST_KNEE_MCL_SUPERFICIAL, PST_KNEE_PCL_AL, PST_KNEE_LCL};
    static pst_knee_bundle applied[PST_KNEE_ANCHOR_BUNDLES];
    pst_knee_calib_options opt = {PST_R(0.01), PST_R(0.02), 0, 1};
    double rmse_on[3] = {0, 0, 0}, rmse_off[3] = {0, 0, 0}, worst = 0;
    unsigned n, i, bad = 0;
    int s, k, pass, undetermined = 0, determined = 0, cnt[3] = {0, 0, 0};
    memcpy(truth, nominal, sizeof truth);
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++)
        for (k = 0; k < 3; k++) {
            pst_knee_bundle *b = &truth[i];
            double e = 0, r0 = 0, r1 = 0, x;
            if (b->structure != st[k]) continue;
            for (s = 0; s < 3; s++) {
                x = b->femur[s] - b->tibia[s];
                r0 += x * x;
                r1 += (x + d[k][s]) * (x + d[k][s]);
                b->femur[s] = (pst_real)(b->femur[s] + d[k][s]);
            }
            e = sqrt(r0) / b->slack_length;
            b->slack_length = (pst_real)(sqrt(r1) / e);
        }
    edit(truth, PST_KNEE_ANCHOR_BUNDLES, PST_KNEE_MCL_DEEP, 1.0, -0.03);
    n = protocol_rows(truth, 1);
    for (pass = 0; pass < 2; pass++) {
        double *rm = pass ? rmse_on : rmse_off;
        opt.offsets = pass;
        CHECK_RC(pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &opt, &work, &fit,
                                    &bad), PST_OK);
        for (k = 0; k < 3; k++) rm[k] = cnt[k] = 0;
        for (i = 0; i < n; i++) {
            int kind = obs[i].protocol == PST_KNEE_PROTOCOL_VV ? 0 : obs[i].pcl_resected ? 1 : 2;
            double e = (double)fit.fitted_response[i] - (double)obs[i].response;
            rm[kind] += e * e;
            cnt[kind]++;
        }
        for (k = 0; k < 3; k++) rm[k] = sqrt(rm[k] / cnt[k]);
        for (s = 0; s < PST_KNEE_STRUCTURES; s++)
            for (k = 0; k < 3; k++) {
                double o = (double)fit.offset[s][k];
                if (!pass) {
                    CHECK(o == 0 && fit.se_offset[s][k] == 0 && !fit.determined[s][2 + k]);
                    continue;
                }
                if (!fit.fitted[s]) continue;
                CHECK(fabs(o) <= (double)PST_KNEE_CALIB_OFFSET_MAX && fit.se_offset[s][k] > 0);
                undetermined += !fit.determined[s][2 + k];
                determined += fit.determined[s][2 + k];
            }
    }
    printf("knee calibrate, hidden femoral offsets: re-simulated rmse %.4g deg, %.4g mm, %.4g mm with the offsets "
           "fitted (%.4g, %.4g, %.4g without); %d offsets determined, %d not\n", rmse_on[0], rmse_on[1], rmse_on[2],
           rmse_off[0], rmse_off[1], rmse_off[2], determined, undetermined);
    for (k = 0; k < 3; k++) {
        CHECK(rmse_on[k] < TOL_FIT);
        printf("  %d: fitted offset %+.3f %+.3f %+.3f +- %.3f %.3f %.3f mm (hidden %+.1f %+.1f %+.1f)\n", st[k],
               (double)fit.offset[st[k]][0], (double)fit.offset[st[k]][1], (double)fit.offset[st[k]][2],
               (double)fit.se_offset[st[k]][0], (double)fit.se_offset[st[k]][1], (double)fit.se_offset[st[k]][2],
               d[k][0], d[k][1], d[k][2]);
    }
    CHECK(undetermined > 0); /* the laxity protocol cannot see every offset */
    /* the calibrated bundles carry the offsets: they re-simulate the fit's responses */
    CHECK_RC(pst_knee_calib_apply(nominal, PST_KNEE_ANCHOR_BUNDLES, &fit, applied), PST_OK);
    CHECK_RC(pst_knee_calib_simulate(applied, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &work, resp, &bad),
             PST_OK);
    for (i = 0; i < n; i++)
        if (fabs((double)(resp[i] - fit.fitted_response[i])) > worst) worst = fabs((double)(resp[i] - fit.fitted_response[i]));
    CHECK_NEAR(worst, 0, TOL_RESP);
}

static void test_bad_input(void)
{
    static pst_knee_calib_result sentinel;
    pst_knee_calib_options opt = {0, 0, 0, 0};
    unsigned n = protocol_rows(nominal, 1), bad = 999;
    pst_knee_observation keep;
    memset(&sentinel, 0xA5, sizeof sentinel);
    fit = sentinel;
#define CALL(o, nn) pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, nn, o, &work, &fit, &bad)
    CHECK_RC(CALL(&opt, 0), PST_E_ARG);
    CHECK_RC(CALL(&opt, PST_KNEE_CALIB_MAX_OBS + 1), PST_E_ARG);
    CHECK_RC(pst_knee_calibrate(NULL, 1, &knee.implant, 1, obs, n, &opt, &work, &fit, &bad), PST_E_NULL);
    CHECK_RC(pst_knee_calibrate(nominal, 0, &knee.implant, 1, obs, n, &opt, &work, &fit, &bad), PST_E_ARG);
    keep = obs[7];
    obs[7].response = (pst_real)NAN;
    CHECK_RC(CALL(&opt, n), PST_E_NONFINITE);
    CHECK(bad == 7);
    obs[7] = keep;
    obs[9].flexion_deg = PST_R(130.0);
    CHECK_RC(CALL(&opt, n), PST_E_RANGE);
    CHECK(bad == 9);
    obs[9] = keep;
    obs[9].flexion_deg = obs[9].flexion_deg; /* restore the row fully */
    obs[9] = obs[9];
    obs[3].protocol = 2;
    CHECK_RC(CALL(&opt, n), PST_E_ARG);
    obs[3].protocol = PST_KNEE_PROTOCOL_VV;
    obs[3].pcl_resected = 2;
    CHECK_RC(CALL(&opt, n), PST_E_ARG);
    obs[3].pcl_resected = 0;
    obs[4].load = PST_R(10.5); /* beyond the VV torque range */
    CHECK_RC(CALL(&opt, n), PST_E_RANGE);
    obs[4].load = PST_R(-1.0);
    opt.noise_vv_deg = PST_R(1e-9);
    CHECK_RC(CALL(&opt, n), PST_E_RANGE);
    CHECK(bad == n);
    opt.noise_vv_deg = (pst_real)INFINITY;
    CHECK_RC(CALL(&opt, n), PST_E_NONFINITE);
    opt.noise_vv_deg = 0;
    opt.steps = 8;
    CHECK_RC(CALL(&opt, n), PST_E_ARG);
    opt.steps = 0;
    opt.offsets = 2;
    CHECK_RC(CALL(&opt, n), PST_E_ARG);
    CHECK(bad == n);
#undef CALL
    CHECK(memcmp(&fit, &sentinel, sizeof fit) == 0); /* untouched on every error */
}

int main(void)
{
    load_anchor();
    test_forward_model();
    test_sensitivities();
    test_recovery();
    test_joint();
    test_joint_subset();
    test_noisy();
    test_protocol_sees();
    test_offsets();
    test_bad_input();
    printf("sizeof pst_knee_calib_work %u B, pst_knee_calib_result %u B\n", (unsigned)sizeof work,
           (unsigned)sizeof fit);
    return check_report("test_knee_calibrate");
}
