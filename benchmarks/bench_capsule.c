/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_capsule.c - cost of one capsule torque evaluation and of the 40 laxity
 * metrics, in wall-clock ns (this machine) and, when run under callgrind
 * (benchmarks/instructions.sh), in instructions per call over 1,000 random
 * valid specimens (worst/best ratio). Reported figures, not pass/fail tests.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "pst.h"
#include "bench_util.h"
#include "table4_2.h"

#define SPECIMENS 1000

static rng_xorshift_star rng = {0x9E3779B97F4A7C15ull};
static double urand(void) { return rng_xorshift_star_uniform(&rng); }

static double now_ns(void) { return bench_now_ns(); }

/* a random specimen inside Table 4.2's +-2 SD box, twist over Table 3.1's range */
static void random_specimen(pst_capsule_params *p)
{
    int s;
    pst_capsule_params_nominal(p);
    for (s = 0; s < PST_SECTORS; s++) {
        p->stiffness[s] = (pst_real)(p->stiffness[s] + 2.0 * POP_STIFFNESS_SD * (2 * urand() - 1));
        p->prestrain[s] = (pst_real)(p->prestrain[s] + 2.0 * POP_PRESTRAIN_SD * (2 * urand() - 1));
    }
    p->twist_deg = (pst_real)(18.7 + (63.9 - 18.7) * urand());
}

static volatile double sink;

int main(void)
{
    pst_geometry g;
    pst_capsule_params p;
    pst_capsule cap;
    pst_laxity_metrics m;
    pst_capsule_load load;
    int i, n_poses = 200000, n_metrics = 300;
    double t0, t1, ns_eval, us_metrics, worst = 0, best = 1e30;
    pst_pose *poses = malloc(sizeof *poses * (size_t)n_poses);
    if (poses == NULL) return 1;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&p);
    if (pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT) != PST_OK) return 1;
    for (i = 0; i < n_poses; i++) {
        poses[i].flexion_deg = (pst_real)(-20 + 130 * urand());
        poses[i].adduction_deg = (pst_real)(-40 + 70 * urand());
        poses[i].internal_rotation_deg = (pst_real)(-60 + 120 * urand());
    }
    printf("pst %s, %d fibres (%d per sector), sizeof(pst_capsule) = %u bytes\n",
           pst_version_string(), PST_CAPSULE_FIBRES, PST_FIBRES_PER_SECTOR,
           (unsigned)sizeof(pst_capsule));
    if (!RUNNING_ON_VALGRIND) {
        t0 = now_ns();
        for (i = 0; i < n_poses; i++) {
            if (pst_capsule_load_at(&cap, &poses[i], &load) != PST_OK) return 1;
            sink += load.internal_rotation_Nm;
        }
        t1 = now_ns();
        ns_eval = (t1 - t0) / n_poses;
        t0 = now_ns();
        for (i = 0; i < n_metrics; i++) {
            if (pst_laxity_metrics_eval(&cap, &m) != PST_OK) return 1;
            sink += m.angle_deg[3];
        }
        t1 = now_ns();
        us_metrics = (t1 - t0) / n_metrics / 1e3;
        printf("torque evaluation (nominal, random poses): %.0f ns   [target <= 2000 ns]\n", ns_eval);
        printf("40 laxity metrics (nominal):               %.1f us   [target <= 1000 us]\n", us_metrics);
    }
    /* per-specimen cost of the 40 metrics over random valid specimens */
    for (i = 0; i < SPECIMENS; i++) {
        double a, b;
        random_specimen(&p);
        if (pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT) != PST_OK) return 1;
        CALLGRIND_ZERO_STATS;
        a = now_ns();
        if (pst_laxity_metrics_eval(&cap, &m) != PST_OK) return 1;
        b = now_ns();
        CALLGRIND_DUMP_STATS_AT("metrics");
        if (pst_capsule_load_at(&cap, &poses[i], &load) != PST_OK) return 1;
        CALLGRIND_DUMP_STATS_AT("torque");
        sink += m.angle_deg[0] + load.flexion_Nm;
        if (b - a > worst) worst = b - a;
        if (b - a < best) best = b - a;
    }
    if (!RUNNING_ON_VALGRIND)
        printf("40 metrics over %d random specimens: best %.1f us, worst %.1f us (wall clock, "
               "includes scheduler noise; instruction ratio: benchmarks/instructions.sh)\n",
               SPECIMENS, best / 1e3, worst / 1e3);
    free(poses);
    return 0;
}
