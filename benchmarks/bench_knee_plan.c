/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_knee_plan.c - cost of a balancing plan (pst_knee_plan) of the anchor
 * knee, as is and with its component realigned for 2 deg of medial slack, on
 * the default grid (225 candidates: 6 warm-started solves each, the top 5
 * re-evaluated by pst_knee_balance_eval): wall-clock ms per plan (best and
 * median of the repetitions) without ADL, and with the default 3 ADL gait
 * cycles, wall-clock and this process's CPU time; under callgrind (benchmarks/instructions.sh) instructions per plan.
 * Reported figures, not pass/fail tests.
 */
#include <stdio.h>
#include <stdlib.h>

#include "pst.h"
#include "bench_util.h"

#define REPS 9

static pst_knee knee;
static pst_knee_plan_work work;
static pst_knee_plan_result res;

/* CPU time of this process: the machine's other jobs do not count. */
static double cpu_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static int time_plan(const char *what, const pst_knee_plan_options *o, int reps)
{
    double ms[REPS], cpu[REPS];
    int r;
    for (r = 0; r < reps; r++) {
        double t0 = bench_now_ns(), c0 = cpu_ns();
        CALLGRIND_ZERO_STATS;
        if (pst_knee_plan(&knee, o, &work, &res) != PST_OK) return 1;
        CALLGRIND_DUMP_STATS_AT(what);
        ms[r] = (bench_now_ns() - t0) / 1e6;
        cpu[r] = (cpu_ns() - c0) / 1e6;
    }
    qsort(ms, (size_t)reps, sizeof ms[0], cmp);
    qsort(cpu, (size_t)reps, sizeof cpu[0], cmp);
    printf("knee plan, %s (%s): %u candidates (%u unconverged), top %d, ADL for %d: wall best %.1f, median %.1f ms; "
           "CPU best %.1f, median %.1f ms over %d plans; top plan J %.4f (as is %.4f)\n",
           what, PST_REAL_NAME, res.n_candidates, res.n_unconverged, res.n_top, o->n_adl, ms[0], ms[reps / 2], cpu[0],
           cpu[reps / 2], reps,
           (double)res.top[0].terms.objective, (double)res.baseline.terms.objective);
    return 0;
}

int main(void)
{
    pst_knee_plan_options o;
    int reps = RUNNING_ON_VALGRIND ? 1 : REPS;
    if (pst_knee_anchor(&knee) != PST_OK || pst_knee_plan_defaults(&o) != PST_OK) return 1;
    o.n_adl = 0;
    if (time_plan("anchor", &o, reps) != 0) return 1;
    if (pst_knee_realign(&knee, PST_KNEE_REALIGN_MEDIAL_SLACK, 2) != PST_OK) return 1;
    if (time_plan("medial_slack", &o, reps) != 0) return 1;
    o.n_adl = 3;
    if (time_plan("medial_slack_adl", &o, RUNNING_ON_VALGRIND ? 1 : 3) != 0) return 1;
    printf("sizeof(pst_knee_plan_result) %u B, sizeof(pst_knee_plan_work) %u B\n", (unsigned)sizeof res,
           (unsigned)sizeof work);
    return 0;
}
