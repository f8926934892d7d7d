/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_knee_calibrate.c - cost of the knee's sequential calibration
 * (pst_knee_calibrate) on the 66-row protocol of tests/test_knee_calibrate.c
 * (VV at 0/30/60, AP at 30/60 intact, AP at 0 resected) of a hidden knee
 * (MCL-deep and capsule pre-strain -0.04, PCL-AL +0.04): nearly noise-free
 * (noise given 0.01 deg / 0.02 mm) and with seeded noise 0.3 deg / 0.3 mm
 * (given). Prints each fit's parameters, SEs and RMSEs (to compare two builds)
 * and, under callgrind (benchmarks/instructions.sh), instructions per call.
 * Reported figures, not pass/fail tests.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "pst.h"
#include "bench_util.h"
#include "knee_rows.h"

static pst_knee knee;
static pst_knee_bundle nominal[PST_KNEE_ANCHOR_BUNDLES], truth[PST_KNEE_ANCHOR_BUNDLES];
static pst_knee_observation obs[PST_KNEE_CALIB_MAX_OBS];
static pst_knee_calib_work work;
static pst_knee_calib_result fit;

static void edit(int s, double shift)
{
    unsigned i;
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++) {
        pst_knee_bundle *b = &truth[i];
        double d0 = b->femur[0] - b->tibia[0], d1 = b->femur[1] - b->tibia[1], d2 = b->femur[2] - b->tibia[2];
        double ref = sqrt(d0 * d0 + d1 * d1 + d2 * d2);
        if (b->structure == s) b->slack_length = (pst_real)(ref / (ref / b->slack_length + shift));
    }
}

static int rows(void)
{
    static pst_knee k;
    pst_knee_laxity lx;
    unsigned i;
    int pass, n = 0;
    for (pass = 0; pass < 2; pass++) {
        if (pst_knee_init(&k, 1) != PST_OK) return -1;
        for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++) {
            pst_knee_bundle x = truth[i];
            if (pass == 1 && (x.structure == PST_KNEE_PCL_AL || x.structure == PST_KNEE_PCL_PM)) x.stiffness = 0;
            if (pst_knee_add_bundle(&k, &x) != PST_OK) return -1;
        }
        if (pst_knee_set_implant(&k, &knee.implant) != PST_OK || pst_knee_laxity_eval(&k, &lx) != PST_OK) return -1;
        n += knee_pass_rows(&lx, pass, 1, obs + n);
    }
    return n;
}

static void print_fit(const char *what)
{
    int s;
    printf("%s: rmse %.6f deg, %.6f mm, %.6f mm; iterations %d %d %d, evaluations %d %d %d\n", what,
           (double)fit.step[0].rmse, (double)fit.step[1].rmse, (double)fit.step[2].rmse, fit.step[0].iterations,
           fit.step[1].iterations, fit.step[2].iterations, fit.step[0].evaluations, fit.step[1].evaluations,
           fit.step[2].evaluations);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++)
        if (fit.fitted[s])
            printf("  s%d ln k %+.6f +- %.6f  shift %+.6f +- %.6f\n", s, (double)fit.log_stiffness[s],
                   (double)fit.se_log_stiffness[s], (double)fit.prestrain[s], (double)fit.se_prestrain[s]);
    printf("  next: s%d p%d %g deg, SE %.4f -> %.4f\n", fit.next.structure, fit.next.parameter,
           (double)fit.next.flexion_deg, (double)fit.next.se_before, (double)fit.next.se_after);
}

int main(void)
{
    unsigned i, seed = 12345u;
    int n;
    double t0, t1;
    pst_knee_calib_options quiet = {PST_R(0.01), PST_R(0.02), 0, 0}, noisy = {PST_R(0.3), PST_R(0.3), 0, 0};
    if (pst_knee_anchor(&knee) != PST_OK) return 1;
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++)
        if (pst_knee_anchor_bundle(i, &nominal[i]) != PST_OK) return 1;
    memcpy(truth, nominal, sizeof truth);
    edit(PST_KNEE_MCL_DEEP, -0.04);
    edit(PST_KNEE_PCAP, -0.04);
    edit(PST_KNEE_PCL_AL, 0.04);
    if ((n = rows()) != 66) return 1;
    t0 = bench_now_ns();
    CALLGRIND_ZERO_STATS;
    if (pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, (unsigned)n, &quiet, &work, &fit,
                           NULL) != PST_OK)
        return 1;
    CALLGRIND_DUMP_STATS_AT("calibrate_quiet");
    t1 = bench_now_ns();
    print_fit("knee calibrate (noise-free)");
    printf("knee calibrate (%s, %d rows, noise-free): %.1f ms\n", PST_REAL_NAME, n, (t1 - t0) / 1e6);
    quiet.offsets = 1; /* the same with the femoral attachment offsets fitted */
    CALLGRIND_ZERO_STATS;
    if (pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, (unsigned)n, &quiet, &work, &fit,
                           NULL) != PST_OK)
        return 1;
    CALLGRIND_DUMP_STATS_AT("calibrate_quiet_offsets");
    print_fit("knee calibrate (noise-free, offsets fitted)");
    for (i = 0; i < (unsigned)n; i++) { /* Box-Muller on a fixed LCG: reproducible */
        double u1, u2, z;
        seed = seed * 1103515245u + 12345u;
        u1 = ((seed >> 8) + 0.5) / 16777216.0;
        seed = seed * 1103515245u + 12345u;
        u2 = ((seed >> 8) + 0.5) / 16777216.0;
        z = sqrt(-2 * log(u1)) * cos(6.283185307179586 * u2);
        obs[i].response += (pst_real)(0.3 * z);
    }
    t0 = bench_now_ns();
    CALLGRIND_ZERO_STATS;
    if (pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, (unsigned)n, &noisy, &work, &fit,
                           NULL) != PST_OK)
        return 1;
    CALLGRIND_DUMP_STATS_AT("calibrate_noisy");
    t1 = bench_now_ns();
    print_fit("knee calibrate (noise 0.3 deg / 0.3 mm)");
    printf("knee calibrate (%s, %d rows, noisy): %.1f ms\n", PST_REAL_NAME, n, (t1 - t0) / 1e6);
    noisy.offsets = 1;
    CALLGRIND_ZERO_STATS;
    if (pst_knee_calibrate(nominal, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, (unsigned)n, &noisy, &work, &fit,
                           NULL) != PST_OK)
        return 1;
    CALLGRIND_DUMP_STATS_AT("calibrate_noisy_offsets");
    print_fit("knee calibrate (noise 0.3 deg / 0.3 mm, offsets fitted)");
    return 0;
}
