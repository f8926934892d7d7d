/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_box.c - instruction counts per call over the whole allowed parameter
 * box, corners included (benchmarks/instructions.sh reads the callgrind dumps;
 * without valgrind it only checks that every case runs). Reported figures, not
 * pass/fail tests.
 *
 * The design, per entry point, over a box of k parameters:
 *   nominal   the nominal point;
 *   oat       one at a time: each parameter at its lower and at its upper bound,
 *             the others nominal (2 k points);
 *   corner    seeded random corners: every parameter at its lower or upper
 *             bound, chosen by a fixed xorshift64* sequence (CORNERS points;
 *             all 2^k corners when 2^k <= CORNERS);
 *   uniform   seeded uniform points inside the box (UNIFORM points).
 * Boxes:
 *   capsule (40 metrics, torque, manoeuvres, map, calibrate): the calibration
 *     box of pst_calibrate.h, inside pst_capsule_init's ranges: stiffness
 *     [PST_CALIB_K_MIN, PST_CALIB_K_MAX] = [1, 400] N/mm, pre-strain
 *     [0.2, 1.6], twist [-80, 80] deg (k = 13); nominal geometry, right side;
 *     the torque at one pose per case from the pose box flexion [-20, 110],
 *     adduction [-40, 30], rotation [-60, 60]; the envelope on the nominal
 *     implant.
 *   predict (set 1): the 4 shape scores in [-PST_SHAPE_SCORE_MAX, +MAX] (k = 4,
 *     all 16 corners) with the nominal capsule's metrics, then every read metric
 *     pair (1 and 5 N*m) at a corner or uniform point of [-PST_LAXITY_NEG_DEG,
 *     PST_LAXITY_MAX_DEG] with the 1 N*m angle not above the 5 N*m one.
 *   knee solve (anchor knee; knee_mc_solve, knee_lc_solve: the MC and LC
 *     designs): flexion [0, 120] deg, compression [0, 1000] N,
 *     varus-valgus and internal-external torque [-10, 10] N*m, anterior and
 *     medial force [-100, 100] N (k = 6, all 64 corners).
 * Labels "ENTRY.GROUP" (e.g. metrics.corner); instructions.sh reports each
 * label and each entry over all its groups. Cases whose call fails (e.g. a
 * corner capsule the nominal implant cannot wrap) are counted in the summary
 * line this program prints and still measured: the work of a failing call is
 * part of the spread a caller sees.
 * Usage: bench_box [CORNERS [UNIFORM [EXPENSIVE]]]  (defaults 64 64 8: calibrate
 * and the map use EXPENSIVE corners and EXPENSIVE uniform points, plus nominal
 * and the one-at-a-time points).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pst.h"
#include "bench_util.h"

#define NK 13 /* capsule box dimensions */
#define NKNEE 6
#define MAX_POINTS 2048

typedef struct box {
    int k;
    double lo[NK], hi[NK], nominal[NK];
} box;

static rng_xorshift_star rng = {0x2545F4914F6CDD1Dull};
static double urand(void) { return rng_xorshift_star_uniform(&rng); }

/* the design's points as fractions of the box (0 = lower bound, 1 = upper);
 * group[i] names the group of point i. Returns the count. */
static const char *groups[4] = {"nominal", "oat", "corner", "uniform"};
static double pts[MAX_POINTS][NK];
static int group_of[MAX_POINTS];
static int design(const box *b, int corners, int uniform)
{
    int n = 0, j, i, all = b->k < 12 && (1 << b->k) <= corners;
    for (j = 0; j < b->k; j++) pts[n][j] = (b->nominal[j] - b->lo[j]) / (b->hi[j] - b->lo[j]);
    group_of[n++] = 0;
    for (i = 0; i < 2 * b->k; i++, n++) {
        memcpy(pts[n], pts[0], sizeof pts[0]);
        pts[n][i / 2] = (double)(i % 2);
        group_of[n] = 1;
    }
    if (all) corners = 1 << b->k;
    for (i = 0; i < corners && n < MAX_POINTS; i++, n++) {
        for (j = 0; j < b->k; j++) pts[n][j] = all ? (double)((i >> j) & 1) : (urand() < 0.5 ? 0.0 : 1.0);
        group_of[n] = 2;
    }
    for (i = 0; i < uniform && n < MAX_POINTS; i++, n++) {
        for (j = 0; j < b->k; j++) pts[n][j] = urand();
        group_of[n] = 3;
    }
    return n;
}

static double at(const box *b, int i, int j) { return b->lo[j] + pts[i][j] * (b->hi[j] - b->lo[j]); }

static void capsule_box(box *b)
{
    pst_capsule_params p;
    int s;
    pst_capsule_params_nominal(&p);
    b->k = NK;
    for (s = 0; s < PST_SECTORS; s++) {
        b->lo[s] = (double)PST_CALIB_K_MIN;
        b->hi[s] = (double)PST_CALIB_K_MAX;
        b->nominal[s] = (double)p.stiffness[s];
        b->lo[PST_SECTORS + s] = (double)PST_CALIB_P_MIN;
        b->hi[PST_SECTORS + s] = (double)PST_CALIB_P_MAX;
        b->nominal[PST_SECTORS + s] = (double)p.prestrain[s];
    }
    b->lo[12] = -(double)PST_CALIB_TWIST_MAX;
    b->hi[12] = (double)PST_CALIB_TWIST_MAX;
    b->nominal[12] = (double)p.twist_deg;
}

static void params_at(const box *b, int i, pst_capsule_params *p)
{
    int s;
    pst_capsule_params_nominal(p);
    for (s = 0; s < PST_SECTORS; s++) {
        p->stiffness[s] = (pst_real)at(b, i, s);
        p->prestrain[s] = (pst_real)at(b, i, PST_SECTORS + s);
    }
    p->twist_deg = (pst_real)at(b, i, 12);
}

static char label[64];
static const char *lab(const char *entry, int i)
{
    snprintf(label, sizeof label, "%s.%s", entry, groups[group_of[i]]);
    return label;
}

static volatile double sink;
static int failed;

/* 40 metrics, one torque evaluation, both manoeuvres and (on the cheap
 * design's first `expensive` points of each group) the map and a calibration */
static void run_capsule(const box *b, int n, int expensive)
{
    static pst_capsule cap, imp;
    static pst_laxity_metrics m;
    static pst_envelope_map map;
    static pst_calibrate_work work;
    static pst_calibrate_result res;
    pst_observation o[PST_METRIC_COUNT];
    pst_geometry g;
    pst_capsule_params p, start;
    pst_implant im;
    int i, j, seen[4] = {0, 0, 0, 0};
    pst_geometry_nominal(&g);
    pst_implant_nominal(&im);
    pst_capsule_params_nominal(&start);
    for (i = 0; i < n; i++) {
        pst_pose pose;
        pst_capsule_load load;
        pst_manoeuvre_result r[2];
        unsigned no = 0;
        int big = group_of[i] < 2 || seen[group_of[i]]++ < expensive;
        params_at(b, i, &p);
        pose.flexion_deg = (pst_real)(-20 + 130 * urand());
        pose.adduction_deg = (pst_real)(-40 + 70 * urand());
        pose.internal_rotation_deg = (pst_real)(-60 + 120 * urand());
        if (pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT) != PST_OK) {
            failed++;
            continue;
        }
        CALLGRIND_ZERO_STATS;
        failed += pst_laxity_metrics_eval(&cap, &m) != PST_OK;
        CALLGRIND_DUMP_STATS_AT(lab("metrics", i));
        failed += pst_capsule_load_at(&cap, &pose, &load) != PST_OK;
        CALLGRIND_DUMP_STATS_AT(lab("torque", i));
        sink += (double)m.angle_deg[0] + (double)load.flexion_Nm;
        if (pst_implant_capsule(&cap, &im, &imp) != PST_OK) {
            failed++;
            continue;
        }
        CALLGRIND_ZERO_STATS;
        failed += pst_manoeuvre_eval(&imp, &im, PST_MANOEUVRE_ANTERIOR, &r[0]) != PST_OK;
        failed += pst_manoeuvre_eval(&imp, &im, PST_MANOEUVRE_POSTERIOR, &r[1]) != PST_OK;
        CALLGRIND_DUMP_STATS_AT(lab("manoeuvres", i));
        if (!big) continue;
        CALLGRIND_ZERO_STATS;
        failed += pst_envelope_map_eval(&imp, &im, PST_MAP_THRESHOLD_NM, &map) != PST_OK;
        CALLGRIND_DUMP_STATS_AT(lab("map", i));
        for (j = 0; j < PST_METRIC_COUNT; j++) {
            if (m.status[j] != PST_OK) continue;
            o[no].dof = j / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES);
            o[no].flexion_deg = pst_metric_flexion_deg[(j / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS];
            o[no].torque_Nm = pst_metric_torque_Nm[j % PST_METRIC_TORQUES];
            o[no].angle_deg = m.angle_deg[j];
            no++;
        }
        if (no == 0) {
            failed++;
            continue;
        }
        CALLGRIND_ZERO_STATS;
        failed += pst_calibrate(&g, &start, o, no, NULL, &work, &res, NULL) != PST_OK;
        CALLGRIND_DUMP_STATS_AT(lab("calibrate", i));
        sink += (double)map.worst_margin_deg + (double)res.rmse_deg;
    }
}

/* set 1 over the score box (nominal metrics), then over metric boxes */
static void run_predict(int corners, int uniform)
{
    static pst_capsule cap;
    static pst_laxity_metrics m;
    pst_capsule_params p;
    pst_geometry g;
    pst_prediction out;
    pst_real lax[PST_METRIC_COUNT], sc[PST_SHAPE_MODES];
    box b;
    int n, i, j;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&p);
    if (pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT) != PST_OK ||
        pst_laxity_metrics_eval(&cap, &m) != PST_OK)
        exit(1);
    b.k = PST_SHAPE_MODES;
    for (j = 0; j < b.k; j++) {
        b.lo[j] = -(double)PST_SHAPE_SCORE_MAX;
        b.hi[j] = (double)PST_SHAPE_SCORE_MAX;
        b.nominal[j] = 0.0;
    }
    n = design(&b, corners, uniform);
    for (i = 0; i < n; i++) {
        for (j = 0; j < b.k; j++) sc[j] = (pst_real)at(&b, i, j);
        CALLGRIND_ZERO_STATS;
        failed += pst_predict(1, m.angle_deg, sc, &out) != PST_OK;
        CALLGRIND_DUMP_STATS_AT(lab("predict", i));
        sink += (double)out.params.stiffness[0];
    }
    /* metric pairs: (1 N*m, 5 N*m) at (lo, lo), (lo, hi), (hi, hi) corners, or uniform sorted */
    for (i = 0; i < corners + uniform; i++) {
        for (j = 0; j < PST_METRIC_COUNT; j += 2) {
            double lo = -(double)PST_LAXITY_NEG_DEG, hi = (double)PST_LAXITY_MAX_DEG, a, c;
            if (i < corners) {
                double u = urand();
                a = u < 2.0 / 3.0 ? lo : hi;
                c = u < 1.0 / 3.0 ? lo : hi;
            } else {
                a = lo + (hi - lo) * urand();
                c = lo + (hi - lo) * urand();
                if (a > c) {
                    double t = a;
                    a = c;
                    c = t;
                }
            }
            lax[j] = (pst_real)a;
            lax[j + 1] = (pst_real)c;
        }
        for (j = 0; j < PST_SHAPE_MODES; j++) sc[j] = PST_R(0.0);
        CALLGRIND_ZERO_STATS;
        failed += pst_predict(1, lax, sc, &out) != PST_OK;
        CALLGRIND_DUMP_STATS_AT(i < corners ? "predict.metric_corner" : "predict.metric_uniform");
        sink += (double)out.params.prestrain[0];
    }
}

static void run_knee(int corners, int uniform)
{
    static pst_knee knee;
    static const double lo[NKNEE] = {0, 0, -10, -10, -100, -100}, hi[NKNEE] = {120, 1000, 10, 10, 100, 100},
                        nom[NKNEE] = {30, 200, 0, 0, 0, 0};
    static const char *const entry[3] = {"knee_solve", "knee_mc_solve", "knee_lc_solve"};
    pst_knee_state st;
    box b;
    int n, i, d;
    b.k = NKNEE;
    memcpy(b.lo, lo, sizeof lo);
    memcpy(b.hi, hi, sizeof hi);
    memcpy(b.nominal, nom, sizeof nom);
    n = design(&b, corners, uniform); /* the same points for every design */
    for (d = PST_KNEE_DESIGN_ANCHOR; d <= PST_KNEE_DESIGN_LC; d++) {
        pst_knee_implant im;
        if (pst_knee_anchor(&knee) != PST_OK) exit(1);
        if (d != PST_KNEE_DESIGN_ANCHOR &&
            (pst_knee_design(d, &im) != PST_OK || pst_knee_set_implant(&knee, &im) != PST_OK))
            exit(1);
        for (i = 0; i < n; i++) {
            pst_knee_loads l;
            int rc;
            l.compression = (pst_real)at(&b, i, 1);
            l.vv = (pst_real)at(&b, i, 2);
            l.ie = (pst_real)at(&b, i, 3);
            l.ap = (pst_real)at(&b, i, 4);
            l.ml = (pst_real)at(&b, i, 5);
            CALLGRIND_ZERO_STATS;
            rc = pst_knee_solve(&knee, (pst_real)at(&b, i, 0), &l, NULL, &st);
            CALLGRIND_DUMP_STATS_AT(lab(entry[d], i));
            failed += rc != PST_OK;
            sink += (double)st.coords.vv;
        }
    }
}

int main(int argc, char **argv)
{
    int corners = argc > 1 ? atoi(argv[1]) : 64, uniform = argc > 2 ? atoi(argv[2]) : 64;
    int expensive = argc > 3 ? atoi(argv[3]) : 8, n;
    box b;
    if (corners < 0 || uniform < 0 || expensive < 0 || corners + uniform > MAX_POINTS - 64) return 2;
    capsule_box(&b);
    n = design(&b, corners, uniform);
    run_capsule(&b, n, expensive);
    run_predict(corners, uniform);
    run_knee(corners, uniform);
    printf("bench_box: capsule box %d points (1 nominal, %d one-at-a-time, %d corners, %d uniform; map and "
           "calibrate on %d + %d of them), %d calls that did not return PST_OK (measured too)\n",
           n, 2 * NK, corners, uniform, expensive, expensive, failed);
    return 0;
}
