/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_knee_predict.c - cost of the knee's instant calibration: one
 * pst_knee_predict (every protocol subset, on the anchor knee's laxity with a
 * small varying offset so no call repeats the last), and one self-check
 * (pst_knee_predict_check: a knee build and the 77-solve laxity protocol),
 * wall-clock us on this machine and, under callgrind
 * (benchmarks/instructions.sh), instructions per call. Reported figures, not
 * pass/fail tests.
 */
#include <stdio.h>
#include "pst.h"
#include "bench_util.h"

static pst_knee knee;
static pst_knee_laxity lx[4];
static pst_knee_predict_work work;
static volatile double sink;

int main(void)
{
    pst_knee_prediction p;
    pst_knee_prediction_check c;
    int r, s, k, i, reps = 20000, calls = 0;
    double t0, t1;
    if (pst_knee_anchor(&knee) != PST_OK || pst_knee_laxity_eval(&knee, &lx[0]) != PST_OK) return 1;
    for (k = 1; k < 4; k++) { /* a uniform offset keeps every curve monotonic */
        lx[k] = lx[0];
        for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++) {
            for (s = 0; s < PST_KNEE_VV_FLEXIONS; s++) lx[k].vv_deg[s][i] += (pst_real)(0.05 * k);
            for (s = 0; s < PST_KNEE_AP_FLEXIONS; s++) lx[k].ap_mm[s][i] += (pst_real)(0.1 * k);
        }
    }
    if (RUNNING_ON_VALGRIND) reps = 4;
    t0 = bench_now_ns();
    for (r = 0; r < reps; r++)
        for (s = 1; s <= PST_KNEE_PREDICT_SETS; s++) {
            CALLGRIND_ZERO_STATS;
            if (pst_knee_predict(s, &lx[r & 3], &p) != PST_OK) return 1;
            CALLGRIND_DUMP_STATS_AT("predict");
            sink += (double)p.prestrain[PST_KNEE_LCL];
            calls++;
        }
    t1 = bench_now_ns();
    printf("knee predict (%s): %.3f us per prediction over %d (sets 1..%d)\n", PST_REAL_NAME,
           (t1 - t0) / calls / 1e3, calls, PST_KNEE_PREDICT_SETS);
    reps = RUNNING_ON_VALGRIND ? 1 : 20;
    t0 = bench_now_ns();
    for (r = 0; r < reps; r++) {
        if (pst_knee_predict(1, &lx[r & 3], &p) != PST_OK) return 1;
        CALLGRIND_ZERO_STATS;
        if (pst_knee_predict_check(&lx[r & 3], &p, 1, &work, &c) != PST_OK) return 1;
        CALLGRIND_DUMP_STATS_AT("check");
        sink += (double)c.vv_rmse_deg;
    }
    t1 = bench_now_ns();
    printf("knee predict self-check (%s, set 1): %.2f ms (a knee build and 77 solves)\n", PST_REAL_NAME,
           (t1 - t0) / reps / 1e6);
    return 0;
}
