/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * knee_coverage_study.c - do the 95 % intervals of pst_knee_calibrate cover
 * the truth? (make knee-coverage-study; docs/knee-calibration.md quotes the
 * output.)
 *
 *   knee_coverage_study [--n N] [--seed S] [--offsets] [--femoral-only] [--fit-offsets] [--noise SD] [--knee K]
 *
 * (--knee K: only trial K of the N, to look at one knee.)
 *
 * Hidden knees: N trials (default 100, at most KR_TRIALS) of the instant
 * calibration's Latin hypercube (study/knee_regress.h: per structure of the
 * anchor a log stiffness multiplier, SD 0.5, and a pre-strain shift, SD 0.05,
 * truncated normals; seed S, default 20261222, not the training seed), the
 * attachment offsets zeroed unless --offsets (then they are an unmodelled
 * nuisance, SD 1 mm per coordinate; --femoral-only: the tibial ones zeroed).
 * --fit-offsets: the calibration fits each structure's femoral attachment
 * offset too (options.offsets); its truth is the hidden femoral minus
 * tibial offset (the bundle's displacement at the reference pose, what a
 * femoral offset can represent there). Per knee the 66 rows of
 * tests/test_knee_calibrate.c by pst_knee_laxity_eval (VV at 0/30/60, AP at
 * 30/60 PCL intact, AP at 0 resected), Gaussian noise of SD deg / mm added
 * (default 0.3; seeded per knee), calibrated from the anchor with that noise
 * given. Per fitted parameter: at a bound, determined, and whether
 * |estimate - truth| <= 1.96 SE. Coverage per parameter class (ln k,
 * pre-strain) and overall: over every fitted parameter, over those not at a
 * bound, and over the determined ones. Then the same knees noise-free
 * (noise given 0.01 deg / 0.02 mm, as the test): the re-simulated RMSE of
 * each step (the fit's responses are the calibrated knee's). Deterministic;
 * needs the double build.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "knee_regress.h"
#include "rng.h"
#include "strnum.h"
#include "../benchmarks/knee_rows.h"

#define KCS_SEED 20261222u
#define KCS_Z 1.959963985

static pst_knee anchor;
static pst_knee_bundle nominal[PST_KNEE_ANCHOR_BUNDLES];
static pst_knee_calib_work work;
static pst_knee_calib_result fit;

/* The 66 protocol rows of a knee (PCL bundles' stiffness 0 for the resected rows). */
static int protocol_rows(const pst_knee *k, pst_knee_observation *obs)
{
    static pst_knee r;
    pst_knee_laxity lx[2];
    unsigned i;
    int pass, n = 0;
    r = *k;
    for (i = 0; i < r.n_bundles; i++)
        if (r.bundle[i].structure == PST_KNEE_PCL_AL || r.bundle[i].structure == PST_KNEE_PCL_PM)
            r.bundle[i].stiffness = 0;
    if (pst_knee_laxity_eval(k, &lx[0]) != PST_OK || pst_knee_laxity_eval(&r, &lx[1]) != PST_OK) return -1;
    for (pass = 0; pass < 2; pass++) n += knee_pass_rows(&lx[pass], pass, 1, obs + n);
    return n;
}

typedef struct kcs_count {
    int fitted, at_bound, determined, cov_all, cov_free, free_n, cov_det;
} kcs_count;

static void tally(kcs_count *c, int at_bound, int determined, int covered)
{
    c->fitted++;
    c->at_bound += at_bound;
    c->determined += determined;
    c->cov_all += covered;
    if (!at_bound) {
        c->free_n++;
        c->cov_free += covered;
    }
    if (determined) c->cov_det += covered;
}

static double pct(int a, int b)
{
    return b > 0 ? 100.0 * a / b : NAN;
}

static void row(const char *what, const kcs_count *c)
{
    printf("| %s | %d | %d | %d | %.1f %% (%d) | %.1f %% (%d) | %.1f %% (%d) |\n", what, c->fitted, c->at_bound,
           c->determined, pct(c->cov_all, c->fitted), c->fitted, pct(c->cov_free, c->free_n), c->free_n,
           pct(c->cov_det, c->determined), c->determined);
}

static void stats(const char *what, const double *v, int n)
{
    double m = 0, mx = 0;
    int i;
    for (i = 0; i < n; i++) {
        m += v[i];
        if (v[i] > mx) mx = v[i];
    }
    printf("  %s: mean %.4f, max %.4f over %d knees\n", what, n > 0 ? m / n : NAN, mx, n);
}

int main(int argc, char **argv)
{
    static pst_knee_observation obs[PST_KNEE_CALIB_MAX_OBS];
    static const char *names[PST_KNEE_STRUCTURES] = {"ALS", "LCL", "PFL", "MCL superficial", "MCL deep", "POL",
                                                     "PCL-AL", "PCL-PM", "posterior capsule", "other"};
    uint64_t seed = KCS_SEED, n = 100, only = UINT64_MAX;
    double noise = 0.3, *rmse[3];
    kcs_count cls[3], all, per[PST_KNEE_STRUCTURES][3];
    kr_trial *trials;
    unsigned excluded = 0, failed = 0, i;
    int offsets = 0, femoral_only = 0, fit_offsets = 0, a, t, s, k, m, done = 0, quiet_n = 0;
    static const char *const kind[3] = {"ln k", "pre-strain", "offset (3)"};
    for (a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--offsets") == 0) offsets = 1;
        else if (strcmp(argv[a], "--femoral-only") == 0) femoral_only = 1;
        else if (strcmp(argv[a], "--fit-offsets") == 0) fit_offsets = 1;
        else if (a + 1 < argc && strcmp(argv[a], "--n") == 0 && strnum_uint(argv[a + 1], KR_TRIALS, &n) == 0 && n > 0) a++;
        else if (a + 1 < argc && strcmp(argv[a], "--knee") == 0 && strnum_uint(argv[a + 1], KR_TRIALS - 1, &only) == 0) a++;
        else if (a + 1 < argc && strcmp(argv[a], "--seed") == 0 && strnum_uint(argv[a + 1], UINT64_MAX, &seed) == 0) a++;
        else if (a + 1 < argc && strcmp(argv[a], "--noise") == 0 && (noise = atof(argv[a + 1])) >= 0.01 && noise <= 5) a++;
        else {
            fprintf(stderr, "usage: knee_coverage_study [--n N<=%d] [--seed S] [--offsets] [--femoral-only] [--fit-offsets] "
                            "[--noise SD] [--knee K]\n", KR_TRIALS);
            return 2;
        }
    }
    trials = malloc(sizeof *trials * (size_t)n);
    for (k = 0; k < 3; k++) rmse[k] = malloc(sizeof(double) * (size_t)n);
    if (trials == NULL || rmse[0] == NULL || rmse[1] == NULL || rmse[2] == NULL) return 1;
    if (pst_knee_anchor(&anchor) != PST_OK) return 1;
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++)
        if (pst_knee_anchor_bundle(i, &nominal[i]) != PST_OK) return 1;
    if (kr_dataset((unsigned)n, seed, trials, &excluded) != 0) return 1;
    memset(cls, 0, sizeof cls);
    memset(&all, 0, sizeof all);
    memset(per, 0, sizeof per);
    for (t = 0; t < (int)n; t++) {
        static pst_knee hidden;
        rng_xoshiro rng;
        pst_knee_calib_options opt, quiet = {PST_R(0.01), PST_R(0.02), 0, 0};
        int rows, rc;
        unsigned bad = 0;
        if (only != UINT64_MAX && (uint64_t)t != only) continue;
        quiet.offsets = fit_offsets;
        if (!offsets) memset(trials[t].offset, 0, sizeof trials[t].offset);
        for (s = 0; femoral_only && s < PST_KNEE_STRUCTURES; s++) memset(trials[t].offset[s][1], 0, sizeof trials[t].offset[s][1]);
        if (kr_trial_knee(&trials[t], &hidden) != PST_OK || (rows = protocol_rows(&hidden, obs)) != 66) {
            failed++;
            continue;
        }
        /* noise-free first: the laxity re-simulated */
        if ((rc = pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &anchor.implant, 1, obs, (unsigned)rows, &quiet,
                                     &work, &fit, &bad)) != PST_OK)
            fprintf(stderr, "knee %d: the noise-free calibration failed: %s (row %u)\n", t, pst_strerror(rc), bad);
        else {
            double ss[3] = {0, 0, 0};
            int cnt[3] = {0, 0, 0};
            for (m = 0; m < rows; m++) { /* the fitted responses: the calibrated knee solved by continuation */
                int kind = obs[m].protocol == PST_KNEE_PROTOCOL_VV ? 0 : obs[m].pcl_resected ? 1 : 2;
                double d = (double)fit.fitted_response[m] - (double)obs[m].response;
                ss[kind] += d * d;
                cnt[kind]++;
            }
            for (k = 0; k < 3; k++) {
                rmse[k][quiet_n] = cnt[k] > 0 ? sqrt(ss[k] / cnt[k]) : 0;
                if (rmse[k][quiet_n] > 0.1) /* above the 0.1 deg / mm target: which knee, and how the fit stopped */
                    fprintf(stderr, "knee %d: noise-free re-simulated rmse of row kind %d %.4f; step %d iterations, "
                            "evaluations, converged: %d %d %d\n", t, k, rmse[k][quiet_n], k + 1, fit.step[k].iterations,
                            fit.step[k].evaluations, fit.step[k].converged);
            }
            quiet_n++;
        }
        rng_xoshiro_seed(&rng, seed * 1000003u + (uint64_t)t);
        for (m = 0; m < rows; m++) { /* Box-Muller */
            double u1 = rng_xoshiro_uniform(&rng), u2 = rng_xoshiro_uniform(&rng);
            if (u1 <= 0) u1 = 1e-300;
            obs[m].response += (pst_real)(noise * sqrt(-2 * log(u1)) * cos(6.283185307179586 * u2));
        }
        opt.noise_vv_deg = opt.noise_ap_mm = (pst_real)noise;
        opt.steps = 0;
        opt.offsets = fit_offsets;
        if (pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &anchor.implant, 1, obs, (unsigned)rows, &opt, &work,
                               &fit, NULL) != PST_OK) {
            failed++;
            continue;
        }
        done++;
        for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
            if (!fit.fitted[s]) continue;
            for (k = 0; k < (fit_offsets ? PST_KNEE_CALIB_STRUCT_PARAMS : 2); k++) {
                double est = k >= 2 ? (double)fit.offset[s][k - 2] : k ? (double)fit.prestrain[s] : (double)fit.log_stiffness[s];
                double se = k >= 2 ? (double)fit.se_offset[s][k - 2] : k ? (double)fit.se_prestrain[s]
                                                                         : (double)fit.se_log_stiffness[s];
                double truth = k >= 2 ? trials[t].offset[s][0][k - 2] - trials[t].offset[s][1][k - 2]
                                      : k ? trials[t].shift[s] : trials[t].logk[s];
                int cov = fabs(est - truth) <= KCS_Z * se, c = k < 2 ? k : 2;
                tally(&cls[c], fit.at_bound[s][k], fit.determined[s][k], cov);
                tally(&all, fit.at_bound[s][k], fit.determined[s][k], cov);
                tally(&per[s][c], fit.at_bound[s][k], fit.determined[s][k], cov);
            }
        }
    }
    printf("knee calibration coverage study: %d hidden knees (seed %llu), noise %.2f deg / %.2f mm given, "
           "attachment offsets %s%s; %u not simulated (of the hypercube), %u failed, %d calibrated\n",
           (int)n, (unsigned long long)seed, noise, noise,
           !offsets ? "zero" : femoral_only ? "SD 1 mm, femoral only" : "SD 1 mm, femoral and tibial",
           fit_offsets ? ", femoral offsets fitted" : " (unmodelled)", excluded, failed, done);
    printf("\n| parameters | fitted | at bound | determined | 95 %% interval covers: all | not at bound | determined |\n");
    printf("|---|---|---|---|---|---|---|\n");
    for (k = 0; k < (fit_offsets ? 3 : 2); k++) row(kind[k], &cls[k]);
    row("all", &all);
    printf("\nper structure:\n\n");
    printf("| structure | parameter | fitted | at bound | determined | covers: all | not at bound | determined |\n");
    printf("|---|---|---|---|---|---|---|---|\n");
    for (s = 0; s < PST_KNEE_STRUCTURES; s++)
        for (k = 0; k < 3; k++) {
            char what[64];
            if (per[s][k].fitted == 0) continue;
            snprintf(what, sizeof what, "%s | %s", names[s], kind[k]);
            row(what, &per[s][k]);
        }
    printf("\nnoise-free (noise given 0.01 deg / 0.02 mm), re-simulated RMSE of each step:\n");
    stats("step 1 VV (deg)", rmse[0], quiet_n);
    stats("step 2 AP resected (mm)", rmse[1], quiet_n);
    stats("step 3 AP intact (mm)", rmse[2], quiet_n);
    free(trials);
    for (k = 0; k < 3; k++) free(rmse[k]);
    return 0;
}
