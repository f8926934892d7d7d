/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * knee_predict_study.c - the Chapter-4-style study of the knee's instant
 * calibration: which protocol subsets keep accuracy on held-out knees
 * (make knee-predict-study; docs/knee-calibration.md quotes the output).
 *
 *   knee_predict_study [--seed N]
 *
 * The dataset, training and validation of gen_knee_regression
 * (study/knee_regress.h: KR_TRIALS trials, the first KR_TRAIN train, the rest
 * held out). Per set: the held-out knees' re-simulated RMSE over the whole
 * protocol (every VV curve, deg; every AP curve, mm; so a VV-only set is
 * also judged on the AP laxity it predicts), mean +- SD; then per set 2..6
 * against set 1 the paired TOST (rg_paired_tost) against the stated margins
 * KPS_MARGIN_VV_DEG / KPS_MARGIN_AP_MM, with the mean difference, its 90 %
 * interval and the smallest margin at which the set is equivalent. Needs the
 * double build.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "knee_regress.h"
#include "regress.h"
#include "strnum.h"

/* The measurement noise of the targets (0.3 deg / 0.3 mm per point): a
 * difference in RMSE below it no single measured point resolves. */
#define KPS_MARGIN_VV_DEG 0.3
#define KPS_MARGIN_AP_MM 0.3
#define KPS_HELD (KR_TRIALS - KR_TRAIN)

static void tost_line(const char *what, const double *a, const double *b, double margin, const char *unit)
{
    double mean, lo, hi, p = rg_paired_tost(a, b, KPS_HELD, margin, &mean, &lo, &hi);
    double need = fabs(lo) > fabs(hi) ? fabs(lo) : fabs(hi);
    printf("    %s: difference %+.3f %s, 90%% interval [%+.3f, %+.3f], TOST p %.2g at +-%.2f %s: %s"
           " (equivalent above %.2f %s)\n",
           what, mean, unit, lo, hi, p, margin, unit, p < 0.05 ? "equivalent" : "NOT equivalent", need, unit);
}

int main(int argc, char **argv)
{
    static pst_knee_regression_set model;
    static double vv[PST_KNEE_PREDICT_SETS][KPS_HELD], ap[PST_KNEE_PREDICT_SETS][KPS_HELD];
    uint64_t seed = KR_SEED;
    kr_trial *trials = malloc(sizeof *trials * KR_TRIALS);
    unsigned excluded, failed;
    int s;
    if (argc == 3 && strcmp(argv[1], "--seed") == 0 && strnum_uint(argv[2], UINT64_MAX, &seed) == 0) argc = 1;
    if (argc != 1 || trials == NULL) {
        fprintf(stderr, "usage: knee_predict_study [--seed N]\n");
        return 2;
    }
    if (kr_dataset(KR_TRIALS, seed, trials, &excluded) != 0) return 1;
    printf("knee instant calibration study: %d trials (seed %llu), %d train, %d held out, %u excluded\n",
           KR_TRIALS, (unsigned long long)seed, KR_TRAIN, KPS_HELD, excluded);
    for (s = 1; s <= PST_KNEE_PREDICT_SETS; s++) {
        double mv, sv, ma, sa, xv = 0, xa = 0;
        unsigned k, i;
        if (kr_train(s, trials, KR_TRAIN, &model) != 0) return 1;
        if (kr_validate(&model, trials, KR_TRAIN, KR_TRIALS, vv[s - 1], ap[s - 1], NULL, NULL, &failed) != 0)
            return 1;
        k = rg_mean_sd(vv[s - 1], KPS_HELD, &mv, &sv);
        (void)rg_mean_sd(ap[s - 1], KPS_HELD, &ma, &sa);
        for (i = 0; i < KPS_HELD; i++) {
            if (vv[s - 1][i] > xv) xv = vv[s - 1][i];
            if (ap[s - 1][i] > xa) xa = ap[s - 1][i];
        }
        printf("  set %d (%s, %d terms): VV %.3f +- %.3f deg (max %.2f), AP %.3f +- %.3f mm (max %.2f);"
               " %u knees, %u failed\n", s, kr_set_name(s), model.n_terms, mv, sv, xv, ma, sa, xa, k, failed);
    }
    printf("equivalence with set 1 (paired TOST, margins +-%.2f deg VV, +-%.2f mm AP):\n", KPS_MARGIN_VV_DEG,
           KPS_MARGIN_AP_MM);
    for (s = 2; s <= PST_KNEE_PREDICT_SETS; s++) {
        printf("  set %d (%s):\n", s, kr_set_name(s));
        tost_line("VV", vv[s - 1], vv[0], KPS_MARGIN_VV_DEG, "deg");
        tost_line("AP", ap[s - 1], ap[0], KPS_MARGIN_AP_MM, "mm");
    }
    free(trials);
    return 0;
}
