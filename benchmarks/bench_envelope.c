/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_envelope.c - cost of the dislocation envelope: both manoeuvres, the full
 * map, a 50-alternative what-if. Wall clock on this machine and, under callgrind
 * (benchmarks/instructions.sh), instructions per call over random valid
 * specimens and implants (worst/best ratio). Reported figures, not tests.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "pst.h"
#include "bench_util.h"
#include "table4_2.h"

/* pst_whatif_eval's scratch: two capsules, kept off the stack */
static pst_whatif_work whatif_work;

static rng_xorshift_star rng = {0x9E3779B97F4A7C15ull};
static double urand(void) { return rng_xorshift_star_uniform(&rng); }
static int fixed_bearing; /* argv[1] == "fixed-bearing" */
static double uni(double lo, double hi) { return lo + (hi - lo) * urand(); }

static double now_ns(void) { return bench_now_ns(); }

/* Table 4.2 means +-2 SD box, twist over Table 3.1's range; an implant over the
 * clinical range of every field and all three liners */
static void random_case(pst_capsule_params *p, pst_implant *im)
{
    int s;
    pst_capsule_params_nominal(p);
    for (s = 0; s < PST_SECTORS; s++) {
        p->stiffness[s] = (pst_real)(p->stiffness[s] + 2.0 * POP_STIFFNESS_SD * (2 * urand() - 1));
        p->prestrain[s] = (pst_real)(p->prestrain[s] + 2.0 * POP_PRESTRAIN_SD * (2 * urand() - 1));
    }
    p->twist_deg = (pst_real)uni(18.7, 63.9);
    pst_implant_nominal(im);
    im->cup_inclination_deg = (pst_real)uni(30, 55);
    im->cup_anteversion_deg = (pst_real)uni(5, 30);
    im->stem_anteversion_deg = (pst_real)uni(0, 30);
    im->neck_shaft_deg = (pst_real)uni(120, 140);
    im->neck_diameter_mm = (pst_real)uni(10, 13);
    im->head_offset_mm = (pst_real)uni(-3, 3);
    im->liner = (int)(3 * urand());
    if (im->liner > 2) im->liner = 2;
    if (im->liner == PST_LINER_DUAL_MOBILITY) {
        im->head_diameter_mm = PST_R(22.0);
        im->outer_diameter_mm = (pst_real)uni(36, 44);
    } else {
        im->head_diameter_mm = (pst_real)uni(28, 40);
    }
    if (fixed_bearing) { /* only the cup, stem, rim and tissue vary: the wrap sphere stays 38 mm */
        im->head_offset_mm = PST_R(0.0);
        if (im->liner == PST_LINER_DUAL_MOBILITY) im->outer_diameter_mm = PST_R(38.0);
        else im->head_diameter_mm = PST_R(38.0);
    }
    im->lip_height_mm = (pst_real)uni(1, 3);
    im->lip_position_deg = (pst_real)uni(0, 360);
}

static volatile double sink;
static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}
static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp);
    return v[n / 2];
}
static double tm_man[200], tm_map[200], tm_wi[20];
#define CASES 200
#define ALTS 50

int main(int argc, char **argv)
{
    pst_geometry g;
    pst_capsule_params p;
    pst_implant im;
    pst_capsule cal, cap;
    pst_manoeuvre_result r[2];
    static pst_envelope_map map;
    pst_alternative alts[ALTS];
    static pst_whatif_result res[ALTS];
    unsigned order[ALTS];
    int i, k, reps;
    double man_best = 1e30, man_worst = 0, map_best = 1e30, map_worst = 0;
    double wi_best = 1e30, wi_worst = 0;
    fixed_bearing = argc > 1 && argv[1][0] == 'f';
    pst_geometry_nominal(&g);
    /* 50 alternatives: the default set padded with finer cup and head steps */
    {
        unsigned n = 0;
        pst_implant_nominal(&im);
        if (pst_whatif_default_set(&im, alts, PST_WHATIF_DEFAULT_MAX, &n) != PST_OK) return 1;
        for (k = 0; n < ALTS; k++, n++) {
            alts[n].kind = k % 2 ? PST_ALT_CUP_ANTEVERSION : PST_ALT_CUP_INCLINATION;
            alts[n].sectors = 0;
            alts[n].value = (pst_real)(-13 + k);
            alts[n].value2 = PST_R(0.0);
        }
    }
    printf("pst %s: sizeof pst_envelope_map %u B, pst_whatif_result %u B, pst_implant %u B\n",
           pst_version_string(), (unsigned)sizeof(pst_envelope_map),
           (unsigned)sizeof(pst_whatif_result), (unsigned)sizeof(pst_implant));
    for (i = 0; i < CASES; i++) {
        double a, b;
        random_case(&p, &im);
        if (pst_capsule_init(&cal, &p, &g, PST_SIDE_RIGHT) != PST_OK ||
            pst_implant_capsule(&cal, &im, &cap) != PST_OK) {
            printf("case %d not buildable\n", i);
            return 1;
        }
        /* each case timed reps times, its fastest run kept: input-dependent cost
         * without the scheduler's preemptions (callgrind: one run, counts exact) */
        reps = RUNNING_ON_VALGRIND ? 1 : 5;
        tm_man[i] = 1e30;
        for (k = 0; k < reps; k++) {
            CALLGRIND_ZERO_STATS;
            a = now_ns();
            if (pst_manoeuvre_eval(&cap, &im, PST_MANOEUVRE_ANTERIOR, &r[0]) != PST_OK ||
                pst_manoeuvre_eval(&cap, &im, PST_MANOEUVRE_POSTERIOR, &r[1]) != PST_OK)
                return 1;
            b = now_ns();
            CALLGRIND_DUMP_STATS_AT("manoeuvres");
            if (b - a < tm_man[i]) tm_man[i] = b - a;
        }
        if (tm_man[i] > man_worst) man_worst = tm_man[i];
        if (tm_man[i] < man_best) man_best = tm_man[i];
        sink += r[0].margin_deg + r[1].margin_deg;
        tm_map[i] = 1e30;
        for (k = 0; k < (RUNNING_ON_VALGRIND ? 1 : 3); k++) {
            CALLGRIND_ZERO_STATS;
            a = now_ns();
            if (pst_envelope_map_eval(&cap, &im, PST_R(5.0), &map) != PST_OK) return 1;
            b = now_ns();
            CALLGRIND_DUMP_STATS_AT("map");
            if (b - a < tm_map[i]) tm_map[i] = b - a;
        }
        if (tm_map[i] > map_worst) map_worst = tm_map[i];
        if (tm_map[i] < map_best) map_best = tm_map[i];
        sink += map.worst_margin_deg;
        if (i % 10 == 0) { /* what-if on every tenth case (wall time) */
            tm_wi[i / 10] = 1e30;
            for (k = 0; k < (RUNNING_ON_VALGRIND ? 1 : 2); k++) {
                CALLGRIND_ZERO_STATS;
                a = now_ns();
                if (pst_whatif_eval(&p, &g, PST_SIDE_RIGHT, &im, alts, ALTS, res, order, &whatif_work) != PST_OK) return 1;
                b = now_ns();
                CALLGRIND_DUMP_STATS_AT("whatif");
                if (b - a < tm_wi[i / 10]) tm_wi[i / 10] = b - a;
            }
            if (tm_wi[i / 10] > wi_worst) wi_worst = tm_wi[i / 10];
            if (tm_wi[i / 10] < wi_best) wi_best = tm_wi[i / 10];
            sink += res[order[0]].worst_margin_deg;
        }
    }
    if (!RUNNING_ON_VALGRIND) {
        printf("(per case: fastest of 5 / 3 / 2 runs)\n");
        printf("both manoeuvres, %d random cases: best %.1f us, worst %.1f us   [target <= 1000 us]\n",
               CASES, man_best / 1e3, man_worst / 1e3);
        printf("full map (%d x %d x 2 directions), %d random cases: best %.2f ms, worst %.2f ms   "
               "[target <= 16 ms]\n", PST_MAP_FLEXIONS, PST_MAP_ADDUCTIONS, CASES, map_best / 1e6,
               map_worst / 1e6);
        printf("what-if, %d alternatives, %d random plans: best %.1f ms, worst %.1f ms   "
               "[target <= 100 ms]\n", ALTS, CASES / 10, wi_best / 1e6, wi_worst / 1e6);
        printf("medians: manoeuvres %.1f us, map %.2f ms, what-if %.1f ms\n", median(tm_man, CASES) / 1e3,
               median(tm_map, CASES) / 1e6, median(tm_wi, CASES / 10) / 1e6);
        printf("(wall clock includes scheduler noise; instruction ratio: "
               "benchmarks/instructions.sh)\n");
    }
    return 0;
}
