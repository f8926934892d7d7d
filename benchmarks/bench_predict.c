/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_predict.c - cost of one regression prediction (pst_predict, set 1 and
 * set 9) and of one shape-model geometry (pst_shape_geometry), wall-clock ns
 * on this machine and, under callgrind (benchmarks/instructions.sh),
 * instructions per call over 200 random valid specimens (worst/best ratio).
 * Reported figures, not pass/fail tests.
 */
#include <stdio.h>
#include <stdlib.h>
#include "pst.h"
#include "bench_util.h"
#include "table4_2.h"

#define SPECIMENS 200

static rng_xorshift_star rng = {0x2545F4914F6CDD1Dull};
static double urand(void) { return rng_xorshift_star_uniform(&rng); }

static double now_ns(void) { return bench_now_ns(); }

static volatile double sink;

int main(void)
{
    static pst_real lax[SPECIMENS][PST_METRIC_COUNT], pcs[SPECIMENS][PST_SHAPE_MODES];
    pst_capsule_params p;
    pst_capsule cap;
    pst_geometry g;
    pst_laxity_metrics m;
    pst_prediction out;
    int i, j, k, n = 0, reps = 5000;
    double t0, t1;
    /* specimens inside the training population: Table 4.2 +-1.5 SD, scores +-1.5 */
    while (n < SPECIMENS) {
        pst_capsule_params_nominal(&p);
        for (k = 0; k < PST_SECTORS; k++) {
            p.stiffness[k] = (pst_real)(p.stiffness[k] + 1.5 * POP_STIFFNESS_SD * (2 * urand() - 1));
            p.prestrain[k] = (pst_real)(p.prestrain[k] + 1.5 * POP_PRESTRAIN_SD * (2 * urand() - 1));
        }
        for (j = 0; j < PST_SHAPE_MODES; j++) pcs[n][j] = (pst_real)(1.5 * (2 * urand() - 1));
        if (pst_shape_geometry(pcs[n], PST_R(38.0), &g) != PST_OK ||
            pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT) != PST_OK ||
            pst_laxity_metrics_eval(&cap, &m) != PST_OK)
            continue;
        for (k = 0; k < PST_METRIC_COUNT; k++)
            if (m.status[k] != PST_OK) break;
        if (k < PST_METRIC_COUNT) continue;
        for (k = 0; k < PST_METRIC_COUNT; k++) lax[n][k] = m.angle_deg[k];
        n++;
    }
    printf("pst %s: sizeof(pst_prediction) = %u, sizeof(pst_regression_set) = %u bytes\n",
           pst_version_string(), (unsigned)sizeof(pst_prediction), (unsigned)sizeof(pst_regression_set));
    if (!RUNNING_ON_VALGRIND) {
        int set;
        for (set = 1; set <= PST_TRAINING_SETS; set += 8) {
            t0 = now_ns();
            for (i = 0; i < reps; i++)
                for (j = 0; j < SPECIMENS; j++) {
                    if (pst_predict(set, lax[j], pcs[j], &out) != PST_OK) return 1;
                    sink += out.params.stiffness[0];
                }
            t1 = now_ns();
            printf("pst_predict set %d:        %6.1f ns/call   [target <= 1000 ns, aim <= 200 ns]\n", set,
                   (t1 - t0) / ((double)reps * SPECIMENS));
        }
        t0 = now_ns();
        for (i = 0; i < 20; i++)
            for (j = 0; j < SPECIMENS; j++) {
                if (pst_shape_geometry(pcs[j], PST_R(38.0), &g) != PST_OK) return 1;
                sink += g.rim.inclination_deg;
            }
        t1 = now_ns();
        printf("pst_shape_geometry:         %6.2f us/call\n", (t1 - t0) / (20.0 * SPECIMENS) / 1e3);
    }
    for (j = 0; j < SPECIMENS; j++) {
        CALLGRIND_ZERO_STATS;
        if (pst_predict(1, lax[j], pcs[j], &out) != PST_OK) return 1;
        CALLGRIND_DUMP_STATS_AT("predict");
        if (pst_shape_geometry(pcs[j], PST_R(38.0), &g) != PST_OK) return 1;
        CALLGRIND_DUMP_STATS_AT("shape");
        sink += out.params.prestrain[0] + g.femoral.semi_ref;
    }
    return 0;
}
