/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_knee_diagnose.c - the knee diagnosis over many seeded hidden knees
 * (not in make test or make bench: minutes of CPU). Each case: the anchor
 * knee with every structure's stiffness multiplied by exp(N(0, 0.1)) and its
 * pre-strain shifted by N(0, 0.01), one hidden effect of random sign and
 * magnitude (slope 2-4 deg, joint line 1.5-3 mm, PCL pre-strain 0.05-0.09 per
 * 90 deg; outside the candidates: a VV registration offset 0.5-1 deg), the
 * 88 rows of pst knee simulate, noise 0.3 deg / 0.3 mm (given to the
 * diagnosis). Prints one line per case and the confusion table.
 *   bench_knee_diagnose [N_PER_CLASS [FIRST_SEED [CLASS]]]   (CLASS 0..4, default all) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pst.h"
#include "rng.h"

#define CLASSES 5 /* none, slope, joint_line, pcl_flexion, vv_offset (outside) */

static pst_knee knee;
static pst_knee_bundle anchor[PST_KNEE_ANCHOR_BUNDLES], hidden[PST_KNEE_ANCHOR_BUNDLES];
static pst_knee_calib_work cwork;
static pst_knee_calib_result fake;
static pst_knee_diag_work dwork;
static pst_knee_diag_result res;
static pst_knee_observation obs[PST_KNEE_CALIB_MAX_OBS];
static pst_real resp[PST_KNEE_CALIB_MAX_OBS];

static const char *const class_name[CLASSES] = {"none", "slope", "joint_line", "pcl_flexion", "vv_offset*"};

static unsigned protocol(void)
{
    unsigned n = 0;
    int g, f, k;
    for (g = 0; g < 3; g++)
        for (f = 0; f < (g == 0 ? 4 : (g == 1 ? 3 : 1)); f++)
            for (k = -5; k <= 5; k++) {
                obs[n].protocol = g == 0 ? PST_KNEE_PROTOCOL_VV : PST_KNEE_PROTOCOL_AP;
                obs[n].pcl_resected = g == 2;
                obs[n].flexion_deg = (pst_real)(30 * f);
                obs[n].load = (pst_real)(g == 0 ? k : 10 * k);
                n++;
            }
    return n;
}

/* One case of class cls from seed; its diagnosis in res. 0 or the error. */
static int run_case(int cls, unsigned long long seed, double *value)
{
    static const double lo[CLASSES] = {0, 2.0, 1.5, 0.05, 0.5}, hi[CLASSES] = {0, 4.0, 3.0, 0.09, 1.0};
    pst_knee_effects fx;
    pst_knee_diag_options opt;
    rng_lcg rng;
    unsigned i, n = protocol();
    int s, rc;
    double v, off = 0;
    rng_lcg_seed(&rng, seed * 7919u + (unsigned long long)cls);
    memset(&fake, 0, sizeof fake);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        fake.log_stiffness[s] = (pst_real)(0.1 * rng_lcg_normal(&rng));
        fake.prestrain[s] = (pst_real)(0.01 * rng_lcg_normal(&rng));
    }
    if ((rc = pst_knee_calib_apply(anchor, PST_KNEE_ANCHOR_BUNDLES, &fake, hidden)) != PST_OK) return rc;
    v = lo[cls] + (hi[cls] - lo[cls]) * rng_lcg_uniform(&rng);
    if (rng_lcg_uniform(&rng) < 0.5) v = -v;
    pst_knee_effects_zero(&fx);
    if (cls >= 1 && cls <= 3 && (rc = pst_knee_effects_set(&fx, cls, (pst_real)v)) != PST_OK) return rc;
    if (cls == 4) off = v;
    *value = cls == 0 ? 0.0 : v;
    rc = pst_knee_calib_simulate_fx(hidden, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, &fx, obs, n, &cwork, resp,
                                    NULL);
    if (rc != PST_OK) return rc;
    for (i = 0; i < n; i++)
        obs[i].response = (pst_real)((double)resp[i] + (obs[i].protocol == PST_KNEE_PROTOCOL_VV ? off : 0.0) +
                                     0.3 * rng_lcg_normal(&rng));
    opt.noise_vv_deg = PST_R(0.3);
    opt.noise_ap_mm = PST_R(0.3);
    return pst_knee_diagnose(anchor, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &opt, &dwork, &res, NULL);
}

int main(int argc, char **argv)
{
    static int table[CLASSES][CLASSES + 1]; /* truth x (adequate, slope, joint_line, pcl_flexion, unexplained, error) */
    int per = argc > 1 ? atoi(argv[1]) : 10, first = argc > 2 ? atoi(argv[2]) : 1, only = argc > 3 ? atoi(argv[3]) : -1;
    int cls, k, j;
    unsigned i;
    double cpu = 0;
    if (pst_knee_anchor(&knee) != PST_OK) return 1;
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++)
        if (pst_knee_anchor_bundle(i, &anchor[i]) != PST_OK) return 1;
    for (cls = 0; cls < CLASSES; cls++) {
        if (only >= 0 && cls != only) continue;
        for (k = 0; k < per; k++) {
            double v = 0;
            clock_t t0 = clock();
            int rc = run_case(cls, (unsigned long long)(first + k), &v), col;
            double t = (double)(clock() - t0) / CLOCKS_PER_SEC;
            cpu += t;
            col = rc != PST_OK ? 5 : (res.verdict == PST_KNEE_DIAG_CAUSE ? res.cause : (res.verdict == 0 ? 0 : 4));
            table[cls][col]++;
            printf("case %-11s seed %3d value %+8.4f -> %-11s", class_name[cls], first + k, v,
                   col == 5 ? "error" : (col == 4 ? "unexplained" : (col == 0 ? "adequate" : pst_knee_effect_name(col))));
            if (rc == PST_OK)
                printf(" est %+8.4f split_z %+6.2f chi2 %6.1f/%5.1f p %8.2g closest %-11s (%.1f s)\n",
                       (double)res.effect_value, (double)res.split_z, (double)res.baseline_chi2, (double)res.baseline_dof, (double)res.baseline_p,
                       pst_knee_effect_name(res.closest), t);
            else
                printf(" rc %d\n", rc);
            fflush(stdout);
        }
    }
    printf("\nconfusion (rows: hidden; columns: verdict), %d per class from seed %d:\n", per, first);
    printf("%-12s %9s %6s %11s %12s %12s %6s\n", "hidden", "adequate", "slope", "joint_line", "pcl_flexion",
           "unexplained", "error");
    for (cls = 0; cls < CLASSES; cls++) {
        if (only >= 0 && cls != only) continue;
        printf("%-12s", class_name[cls]);
        for (j = 0; j <= 5; j++) printf(" %*d", j == 0 ? 9 : (j == 1 ? 6 : (j == 2 ? 11 : (j == 5 ? 6 : 12))), table[cls][j]);
        printf("\n");
    }
    printf("cpu %.1f s in all\n", cpu);
    return 0;
}
