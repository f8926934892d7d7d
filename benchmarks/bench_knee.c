/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_knee.c - cost of the knee: one equilibrium solve of the anchor knee
 * (pst_knee_solve, 200 N compression, VV torque -5..5 N*m, flexion 0..90 deg)
 * and the laxity metric set (pst_knee_laxity_eval, 77 solves); one solve on
 * the MC and LC designs; passive flexion 0..120 (121 solves) and one ADL cycle
 * (100 frames, gait and stair descent, MC design), wall-clock us
 * on this machine and, under callgrind (benchmarks/instructions.sh),
 * instructions per call over the cases (worst/best ratio). Reported figures,
 * not pass/fail tests.
 */
#include <stdio.h>
#include "pst.h"
#include "bench_util.h"

static pst_knee knee;
static pst_knee_passive passive;
static pst_knee_frame frames[PST_KNEE_ADL_FRAMES];
static pst_knee_adl adl;
static volatile double sink;

int main(void)
{
    pst_knee_state st;
    pst_knee_laxity lx;
    pst_knee_loads l = {200, 0, 0, 0, 0};
    int f, t, r, reps = 200, solves = 0, iters = 0, maxit = 0;
    double t0, t1;
    if (pst_knee_anchor(&knee) != PST_OK) return 1;
    if (RUNNING_ON_VALGRIND) reps = 1;
    t0 = bench_now_ns();
    for (r = 0; r < reps; r++)
        for (f = 0; f <= 90; f += 10)
            for (t = -5; t <= 5; t++) {
                l.vv = (pst_real)t;
                CALLGRIND_ZERO_STATS;
                if (pst_knee_solve(&knee, (pst_real)f, &l, NULL, &st) != PST_OK) return 1;
                CALLGRIND_DUMP_STATS_AT("solve");
                sink += (double)st.coords.vv;
                solves++;
                iters += st.iterations;
                if (st.iterations > maxit) maxit = st.iterations;
            }
    t1 = bench_now_ns();
    printf("knee solve (%s): %.1f us per solve over %d solves (flexion 0..90, VV -5..5 N*m, 200 N); "
           "Newton iterations mean %.1f, max %d\n",
           PST_REAL_NAME, (t1 - t0) / solves / 1e3, solves, (double)iters / solves, maxit);
    reps = RUNNING_ON_VALGRIND ? 1 : 20;
    t0 = bench_now_ns();
    for (r = 0; r < reps; r++) {
        CALLGRIND_ZERO_STATS;
        if (pst_knee_laxity_eval(&knee, &lx) != PST_OK) return 1;
        CALLGRIND_DUMP_STATS_AT("laxity");
        sink += (double)lx.vv_deg[0][0];
    }
    t1 = bench_now_ns();
    printf("knee laxity metric set (%s): %.2f ms per set (77 solves)\n", PST_REAL_NAME, (t1 - t0) / reps / 1e6);
    for (t = PST_KNEE_DESIGN_MC; t <= PST_KNEE_DESIGN_LC; t++) {
        pst_knee_implant im;
        int n = 0;
        if (pst_knee_design(t, &im) != PST_OK || pst_knee_set_implant(&knee, &im) != PST_OK) return 1;
        reps = RUNNING_ON_VALGRIND ? 1 : 50;
        t0 = bench_now_ns();
        for (r = 0; r < reps; r++)
            for (f = 0; f <= 90; f += 10)
                for (l.vv = -5; l.vv <= 5; l.vv += 1) {
                    CALLGRIND_ZERO_STATS;
                    if (pst_knee_solve(&knee, (pst_real)f, &l, NULL, &st) != PST_OK) return 1;
                    CALLGRIND_DUMP_STATS_AT(t == PST_KNEE_DESIGN_MC ? "mc_solve" : "lc_solve");
                    n++;
                }
        t1 = bench_now_ns();
        printf("knee solve, %s design (%s): %.1f us per solve over %d solves\n", t == PST_KNEE_DESIGN_MC ? "MC" : "LC",
               PST_REAL_NAME, (t1 - t0) / n / 1e3, n);
    }
    reps = RUNNING_ON_VALGRIND ? 1 : 10;
    t0 = bench_now_ns();
    for (r = 0; r < reps; r++) {
        CALLGRIND_ZERO_STATS;
        if (pst_knee_passive_eval(&knee, &passive) != PST_OK) return 1; /* LC design */
        CALLGRIND_DUMP_STATS_AT("passive");
        sink += (double)passive.ap[120];
    }
    t1 = bench_now_ns();
    printf("knee passive flexion 0..120 in 1 deg (%s, LC design): %.2f ms\n", PST_REAL_NAME, (t1 - t0) / reps / 1e6);
    {
        pst_knee_implant im;
        if (pst_knee_design(PST_KNEE_DESIGN_MC, &im) != PST_OK || pst_knee_set_implant(&knee, &im) != PST_OK) return 1;
    }
    for (t = PST_KNEE_ADL_GAIT; t <= PST_KNEE_ADL_STAIR_DESCENT; t++) {
        if (pst_knee_adl_profile(t, frames) != PST_OK) return 1;
        t0 = bench_now_ns();
        for (r = 0; r < reps; r++) {
            CALLGRIND_ZERO_STATS;
            if (pst_knee_adl_eval(&knee, frames, PST_KNEE_ADL_FRAMES, &adl) != PST_OK) return 1;
            CALLGRIND_DUMP_STATS_AT(t == PST_KNEE_ADL_GAIT ? "adl_gait" : "adl_stair_descent");
            sink += (double)adl.ap_range[0];
        }
        t1 = bench_now_ns();
        printf("knee ADL cycle, 100 frames (%s, MC design, %s): %.2f ms\n", PST_REAL_NAME,
               t == PST_KNEE_ADL_GAIT ? "gait" : "stair descent", (t1 - t0) / reps / 1e6);
    }
    printf("sizeof(pst_knee) %lu B, sizeof(pst_knee_state) %lu B\n", (unsigned long)sizeof(pst_knee),
           (unsigned long)sizeof(pst_knee_state));
    return 0;
}
