/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_knee_diagnose.c - the knee diagnosis over many seeded hidden knees
 * (not in make test or make bench: minutes of CPU). Each case: the anchor
 * knee with every structure's stiffness multiplied by exp(N(0, 0.1)) and its
 * pre-strain shifted by N(0, 0.01), one hidden effect of random sign and
 * magnitude (slope 2-4 deg, joint line 1.5-3 mm, PCL pre-strain 0.05-0.09 per
 * 90 deg, VV offset 0.5-1 deg) or a mechanism outside the candidates (a
 * random offset per curve of SD 0.3-0.6; three gross outliers of 2-4 deg or
 * mm; the superficial MCL's stiffness x exp(+-(0.3-0.6)) from 60 deg flexion
 * up), the 88 rows of pst knee simulate, noise 0.3 deg / 0.3 mm (given to the
 * diagnosis; knee_diag_cases.h). Prints one line per case and the confusion table.
 *   bench_knee_diagnose [N_PER_CLASS [FIRST_SEED [CLASS]]]   (CLASS 0..7, default all) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "knee_diag_cases.h"

#define CLASSES 8 /* none, the four candidates, three outside (*) */
#define COLS (PST_KNEE_DIAG_CANDIDATES + 3) /* adequate, each candidate, unexplained, error */

static pst_knee knee;
static pst_knee_bundle anchor[PST_KNEE_ANCHOR_BUNDLES], hidden[PST_KNEE_ANCHOR_BUNDLES];
static pst_knee_calib_work cwork;
static pst_knee_calib_result fake;
static pst_knee_diag_work dwork;
static pst_knee_diag_result res;
static pst_knee_observation obs[PST_KNEE_CALIB_MAX_OBS];
static pst_real resp[PST_KNEE_CALIB_MAX_OBS];

static const char *const class_name[CLASSES] = {"none", "slope", "joint_line", "pcl_flexion", "vv_offset",
                                                "curve_off*", "outliers*", "mcl_flex*"};

/* One case of class cls from seed; its diagnosis in res. 0 or the error. */
static int run_case(int cls, unsigned long long seed, double *value)
{
    static const double lo[CLASSES] = {0, 2.0, 1.5, 0.05, 0.5, 0.3, 2.0, 0.3};
    static const double hi[CLASSES] = {0, 4.0, 3.0, 0.09, 1.0, 0.6, 4.0, 0.6};
    pst_knee_effects fx;
    pst_knee_diag_options opt;
    kdc_outside oof;
    rng_lcg rng;
    unsigned n;
    int s, rc;
    double v;
    rng_lcg_seed(&rng, seed * 7919u + (unsigned long long)cls);
    memset(&fake, 0, sizeof fake);
    memset(&oof, 0, sizeof oof);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        fake.log_stiffness[s] = (pst_real)(0.1 * rng_lcg_normal(&rng));
        fake.prestrain[s] = (pst_real)(0.01 * rng_lcg_normal(&rng));
    }
    if ((rc = pst_knee_calib_apply(anchor, PST_KNEE_ANCHOR_BUNDLES, &fake, hidden)) != PST_OK) return rc;
    v = lo[cls] + (hi[cls] - lo[cls]) * rng_lcg_uniform(&rng);
    if (rng_lcg_uniform(&rng) < 0.5 && cls != 5 && cls != 6) v = -v;
    pst_knee_effects_zero(&fx);
    if (cls >= 1 && cls <= 4 && (rc = pst_knee_effects_set(&fx, cls, (pst_real)v)) != PST_OK) return rc;
    if (cls == 5) oof.curve_offset = v;
    if (cls == 6) {
        oof.outliers = 3;
        oof.outlier_size = v;
    }
    if (cls == 7) oof.mcl_flexion = v;
    *value = cls == 0 ? 0.0 : v;
    rc = kdc_rows(hidden, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, &fx, cls >= 5 ? &oof : NULL, &rng, obs, &n, &cwork,
                  resp);
    if (rc != PST_OK) return rc;
    kdc_options(&opt);
    return pst_knee_diagnose(anchor, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, 1, obs, n, &opt, &dwork, &res, NULL);
}

int main(int argc, char **argv)
{
    static int table[CLASSES][COLS]; /* truth x verdict column */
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
            col = rc != PST_OK ? COLS - 1 : (res.verdict == PST_KNEE_DIAG_CAUSE ? res.cause : (res.verdict == 0 ? 0 : COLS - 2));
            table[cls][col]++;
            printf("case %-11s seed %3d value %+8.4f -> %-11s", class_name[cls], first + k, v,
                   col == COLS - 1 ? "error" : (col == COLS - 2 ? "unexplained" : (col == 0 ? "adequate" : pst_knee_effect_name(col))));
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
    printf("%-12s %9s", "hidden", "adequate");
    for (j = 1; j <= PST_KNEE_DIAG_CANDIDATES; j++) printf(" %11s", pst_knee_effect_name(j));
    printf(" %11s %6s\n", "unexplained", "error");
    for (cls = 0; cls < CLASSES; cls++) {
        if (only >= 0 && cls != only) continue;
        printf("%-12s %9d", class_name[cls], table[cls][0]);
        for (j = 1; j < COLS; j++) printf(" %*d", j == COLS - 1 ? 6 : 11, table[cls][j]);
        printf("\n");
    }
    printf("cpu %.1f s in all\n", cpu);
    return 0;
}
