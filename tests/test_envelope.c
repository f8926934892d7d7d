/* SPDX-License-Identifier: BSD-3-Clause */
/* test_envelope.c - implant impingement against hand-derived cases, the Chapter-3
 * manoeuvres, the envelope map and the what-if ranking: checks of sense. */
#include <string.h>

#include "check.h"
#include "pst.h"

/* pst_whatif_eval's scratch: two capsules, kept off the stack */
static pst_whatif_work whatif_work;

#if defined(PST_REAL_FLOAT)
#define TOL_DEG 2e-3
#define TOL_NM 2e-3
#else
#define TOL_DEG 1e-7
#define TOL_NM 1e-7
#endif
#define DEG (3.14159265358979323846 / 180.0)

/* a cup whose axis is the neck axis at neutral: RA 0, SA 0, NSA = 180 - RI */
static void aligned(pst_implant *im, int liner)
{
    pst_implant_nominal(im);
    im->cup_inclination_deg = PST_R(45.0);
    im->cup_anteversion_deg = PST_R(0.0);
    im->stem_anteversion_deg = PST_R(0.0);
    im->neck_shaft_deg = PST_R(135.0);
    im->head_diameter_mm = PST_R(28.0);
    im->neck_diameter_mm = PST_R(12.0);
    im->outer_diameter_mm = PST_R(44.0);
    im->lip_height_mm = PST_R(3.0);
    im->liner = liner;
}

static void test_hand_cases(void)
{
    pst_implant im;
    pst_impingement imp;
    pst_half_angles h;
    pst_pose pose = {PST_R(0.0), PST_R(0.0), PST_R(0.0)};
    double alpha = acos(6.0 / 14.0) / DEG, outer = acos(6.0 / 22.0) / DEG, beta = asin(3.0 / 14.0) / DEG;
    double star;
    aligned(&im, PST_LINER_STANDARD);
    CHECK_RC(pst_implant_half_angles(&im, &h), PST_OK);
    CHECK_NEAR(h.rim_deg, alpha, TOL_DEG);
    CHECK_NEAR(h.arc_deg, 180.0 - 2.0 * asin(6.0 / 14.0) / DEG, TOL_DEG);
    /* centred straight neck at neutral: clearance is the whole half-angle */
    CHECK_RC(pst_impingement_at(&im, &pose, &imp), PST_OK);
    CHECK_NEAR(imp.neck_cup_deg, 0.0, 1e-2);
    CHECK_NEAR(imp.clearance_deg, alpha, 1e-2);
    /* rotation r about the femoral axis: cos(gamma) = 0.5 + 0.5 cos r (both axes at 45 deg
     * to it), so impingement at r* = acos(2 cos(alpha) - 1), in IR and in ER alike */
    star = acos(2.0 * cos(alpha * DEG) - 1.0) / DEG;
    pose.internal_rotation_deg = (pst_real)star;
    CHECK_RC(pst_impingement_at(&im, &pose, &imp), PST_OK);
    CHECK_NEAR(imp.clearance_deg, 0.0, TOL_DEG * 10);
    CHECK_NEAR(imp.neck_cup_deg, alpha, TOL_DEG * 10);
    pose.internal_rotation_deg = (pst_real)(-star);
    CHECK_RC(pst_impingement_at(&im, &pose, &imp), PST_OK);
    CHECK_NEAR(imp.clearance_deg, 0.0, TOL_DEG * 10);
    /* pure flexion f: the same relation */
    pose.internal_rotation_deg = PST_R(0.0);
    pose.flexion_deg = (pst_real)star;
    CHECK_RC(pst_impingement_at(&im, &pose, &imp), PST_OK);
    CHECK_NEAR(imp.clearance_deg, 0.0, TOL_DEG * 10);
    pose.flexion_deg = PST_R(0.0);
    /* lipped: at neutral every lip point is nearest; clearance = alpha - beta */
    aligned(&im, PST_LINER_LIPPED);
    CHECK_RC(pst_implant_half_angles(&im, &h), PST_OK);
    CHECK_NEAR(h.lip_deg, alpha - beta, TOL_DEG);
    CHECK_RC(pst_impingement_at(&im, &pose, &imp), PST_OK);
    CHECK_NEAR(imp.clearance_deg, alpha - beta, 1e-2);
    CHECK(imp.feature == PST_IMP_LIP);
    /* dual mobility: the shell rim at the outer radius; inner half-angle reported */
    aligned(&im, PST_LINER_DUAL_MOBILITY);
    CHECK_RC(pst_implant_half_angles(&im, &h), PST_OK);
    CHECK_NEAR(h.rim_deg, outer, TOL_DEG);
    CHECK_NEAR(h.inner_deg, alpha, TOL_DEG);
    CHECK_RC(pst_impingement_at(&im, &pose, &imp), PST_OK);
    CHECK_NEAR(imp.clearance_deg, outer, 1e-2);
    /* the map finds r* in both directions at flexion 0, adduction 0 */
    {
        static pst_envelope_map map;
        pst_capsule_params p;
        pst_geometry g;
        pst_capsule cal, cap;
        aligned(&im, PST_LINER_STANDARD);
        pst_capsule_params_nominal(&p);
        pst_geometry_nominal(&g);
        CHECK_RC(pst_capsule_init(&cal, &p, &g, PST_SIDE_RIGHT), PST_OK);
        CHECK_RC(pst_implant_capsule(&cal, &im, &cap), PST_OK);
        CHECK_RC(pst_envelope_map_eval(&cap, &im, PST_R(5.0), &map), PST_OK);
        {
            pst_real gf = PST_R(-1.0), ga = PST_R(-1.0);
            CHECK_RC(pst_map_flexion_deg(3, &gf), PST_OK);
            CHECK_RC(pst_map_adduction_deg(2, &ga), PST_OK);
            CHECK(gf == PST_R(0.0) && ga == PST_R(0.0));
            /* outside the grid: an error, *deg untouched (was 960 for index 99) */
            gf = ga = PST_R(-1.0);
            CHECK_RC(pst_map_flexion_deg(99, &gf), PST_E_RANGE);
            CHECK_RC(pst_map_flexion_deg(PST_MAP_FLEXIONS, &gf), PST_E_RANGE);
            CHECK_RC(pst_map_flexion_deg(-1, &gf), PST_E_RANGE);
            CHECK_RC(pst_map_adduction_deg(PST_MAP_ADDUCTIONS, &ga), PST_E_RANGE);
            CHECK_RC(pst_map_adduction_deg(-1, &ga), PST_E_RANGE);
            CHECK(gf == PST_R(-1.0) && ga == PST_R(-1.0));
            CHECK_RC(pst_map_flexion_deg(0, NULL), PST_E_NULL);
            CHECK_RC(pst_map_adduction_deg(0, NULL), PST_E_NULL);
            CHECK_RC(pst_map_flexion_deg(PST_MAP_FLEXIONS - 1, &gf), PST_OK);
            CHECK(gf == (pst_real)(PST_MAP_FLEXION_MIN + (PST_MAP_FLEXIONS - 1) * PST_MAP_FLEXION_STEP));
        }
        CHECK(map.cell[3][2][0].impingement_status == PST_OK);
        CHECK_NEAR(map.cell[3][2][0].impingement_deg, star, 1e-3);
        CHECK_NEAR(map.cell[3][2][1].impingement_deg, star, 1e-3);
    }
}

/* independent re-derivation of the neck-cup angle at a random pose */
static void test_angle_formula(void)
{
    pst_implant im;
    pst_impingement imp;
    pst_real R[9];
    int i;
    unsigned long long s = 12345;
    pst_implant_nominal(&im);
    im.liner = PST_LINER_STANDARD;
    im.head_diameter_mm = PST_R(32.0);
    for (i = 0; i < 200; i++) {
        pst_pose pose;
        double ri = im.cup_inclination_deg * DEG, ra = im.cup_anteversion_deg * DEG;
        double ns = im.neck_shaft_deg * DEG, sa = im.stem_anteversion_deg * DEG;
        double a[3], d[3], e[3], c, alpha = acos(6.0 / 16.0) / DEG;
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        pose.flexion_deg = (pst_real)(-30.0 + 150.0 * (double)(s >> 11) / 9007199254740992.0);
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        pose.adduction_deg = (pst_real)(-30.0 + 60.0 * (double)(s >> 11) / 9007199254740992.0);
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        pose.internal_rotation_deg = (pst_real)(-60.0 + 120.0 * (double)(s >> 11) / 9007199254740992.0);
        a[0] = sin(ra); a[1] = -cos(ra) * cos(ri); a[2] = cos(ra) * sin(ri);
        d[0] = -sin(ns) * sin(sa); d[1] = cos(ns); d[2] = sin(ns) * cos(sa);
        if (pst_pose_rotation(&pose, PST_SIDE_RIGHT, R) != PST_OK) { CHECK(0); return; }
        e[0] = R[0] * d[0] + R[1] * d[1] + R[2] * d[2];
        e[1] = R[3] * d[0] + R[4] * d[1] + R[5] * d[2];
        e[2] = R[6] * d[0] + R[7] * d[1] + R[8] * d[2];
        c = acos(a[0] * e[0] + a[1] * e[1] + a[2] * e[2]) / DEG;
        CHECK_RC(pst_impingement_at(&im, &pose, &imp), PST_OK);
        CHECK_NEAR(imp.neck_cup_deg, c, 2e-2);
        CHECK_NEAR(imp.clearance_deg, alpha - c, 2e-2);
    }
}

/* The two implant axes against their definitions: the cup axis at radiographic
 * inclination RI (from the inferior vertical towards lateral, coronal) and
 * anteversion RA (out of the coronal plane, anterior); the neck axis at the
 * neck-shaft angle from the shaft, running from the head down the neck
 * (lateral, inferior) and posterior when the stem is anteverted (head in
 * front). At neutral the neck-to-cup angle pst_impingement_at reports is the
 * angle between the two. */
static void test_implant_axes(void)
{
    pst_implant im, bad;
    pst_real a[3], d[3], a0[3] = {9, 9, 9}, d0[3] = {9, 9, 9};
    pst_pose neutral = {PST_R(0.0), PST_R(0.0), PST_R(0.0)};
    pst_impingement imp;
    double tol = sizeof(pst_real) == 8 ? 1e-9 : 1e-4, dot;
    pst_implant_nominal(&im);
    im.cup_inclination_deg = PST_R(45.0);
    im.cup_anteversion_deg = PST_R(15.0);
    im.stem_anteversion_deg = PST_R(12.0);
    im.neck_shaft_deg = PST_R(130.0);
    CHECK_RC(pst_implant_axes(&im, a, d), PST_OK);
    CHECK_NEAR(a[0] * a[0] + a[1] * a[1] + a[2] * a[2], 1.0, tol);
    CHECK_NEAR(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 1.0, tol);
    CHECK_NEAR(asin((double)a[0]) / DEG, 15.0, 1e4 * tol);
    CHECK_NEAR(atan2((double)a[2], -(double)a[1]) / DEG, 45.0, 1e4 * tol);
    CHECK_NEAR(acos((double)d[1]) / DEG, 130.0, 1e4 * tol); /* from the shaft axis (+y) */
    CHECK_NEAR(atan2(-(double)d[0], (double)d[2]) / DEG, 12.0, 1e4 * tol);
    CHECK(d[0] < 0 && d[1] < 0 && d[2] > 0);
    CHECK(a[1] < 0 && a[2] > 0 && a[0] > 0); /* the cup opens inferior, lateral, anterior */
    CHECK_RC(pst_impingement_at(&im, &neutral, &imp), PST_OK);
    dot = (double)(a[0] * d[0] + a[1] * d[1] + a[2] * d[2]);
    CHECK_NEAR(imp.neck_cup_deg, acos(dot) / DEG, 1e5 * tol);
    /* errors: outputs untouched */
    CHECK_RC(pst_implant_axes(NULL, a0, d0), PST_E_NULL);
    CHECK_RC(pst_implant_axes(&im, NULL, d0), PST_E_NULL);
    CHECK_RC(pst_implant_axes(&im, a0, NULL), PST_E_NULL);
    bad = im;
    bad.neck_shaft_deg = (pst_real)NAN;
    CHECK_RC(pst_implant_axes(&bad, a0, d0), PST_E_NONFINITE);
    bad = im;
    bad.cup_inclination_deg = PST_R(71.0);
    CHECK_RC(pst_implant_axes(&bad, a0, d0), PST_E_RANGE);
    CHECK(a0[0] == 9 && a0[1] == 9 && a0[2] == 9 && d0[0] == 9 && d0[1] == 9 && d0[2] == 9);
}

static void test_errors(void)
{
    pst_implant im, bad;
    pst_impingement imp, keep;
    pst_pose pose = {PST_R(0.0), PST_R(0.0), PST_R(0.0)};
    pst_implant_nominal(&im);
    CHECK_RC(pst_implant_check(&im), PST_OK);
    CHECK_RC(pst_implant_check(NULL), PST_E_NULL);
    bad = im; bad.cup_anteversion_deg = (pst_real)NAN;
    CHECK_RC(pst_implant_check(&bad), PST_E_NONFINITE);
    bad = im; bad.bone_er_max_deg = (pst_real)INFINITY;
    CHECK_RC(pst_implant_check(&bad), PST_E_NONFINITE);
    bad = im; bad.cup_inclination_deg = PST_R(71.0);
    CHECK_RC(pst_implant_check(&bad), PST_E_RANGE);
    bad = im; bad.liner = 3;
    CHECK_RC(pst_implant_check(&bad), PST_E_ARG);
    bad = im; bad.bone_limits = 2;
    CHECK_RC(pst_implant_check(&bad), PST_E_ARG);
    bad = im; bad.outer_diameter_mm = PST_R(29.0) + PST_R(7.0); bad.head_diameter_mm = PST_R(29.0);
    CHECK_RC(pst_implant_check(&bad), PST_E_GEOMETRY);
    bad = im; bad.liner = PST_LINER_LIPPED; bad.head_diameter_mm = PST_R(22.0);
    bad.neck_diameter_mm = PST_R(17.0); bad.lip_height_mm = PST_R(8.0);
    CHECK_RC(pst_implant_check(&bad), PST_E_GEOMETRY);
    bad = im; bad.neck_diameter_mm = PST_R(18.0);
    CHECK_RC(pst_implant_check(&bad), PST_E_RANGE);
    memset(&keep, 0x5a, sizeof keep);
    imp = keep;
    bad = im; bad.head_offset_mm = PST_R(11.0);
    CHECK_RC(pst_impingement_at(&bad, &pose, &imp), PST_E_RANGE);
    CHECK(memcmp(&imp, &keep, sizeof imp) == 0);
    pose.flexion_deg = (pst_real)NAN;
    CHECK_RC(pst_impingement_at(&im, &pose, &imp), PST_E_NONFINITE);
    CHECK(memcmp(&imp, &keep, sizeof imp) == 0);
    {
        pst_pose q;
        CHECK_RC(pst_manoeuvre_pose(PST_MANOEUVRE_POSTERIOR, PST_R(61.0), &q), PST_E_RANGE);
        CHECK_RC(pst_manoeuvre_pose((pst_manoeuvre)2, PST_R(1.0), &q), PST_E_ARG);
        CHECK_RC(pst_manoeuvre_pose(PST_MANOEUVRE_POSTERIOR, PST_R(10.0), &q), PST_OK);
        CHECK(q.flexion_deg == PST_R(100.0) && q.adduction_deg == PST_R(5.0) &&
              q.internal_rotation_deg == PST_R(10.0));
        CHECK_RC(pst_manoeuvre_pose(PST_MANOEUVRE_ANTERIOR, PST_R(10.0), &q), PST_OK);
        CHECK(q.flexion_deg == PST_R(-10.0) && q.adduction_deg == PST_R(0.0) &&
              q.internal_rotation_deg == PST_R(-10.0));
    }
}

typedef struct plan {
    pst_capsule_params p;
    pst_geometry g;
    pst_implant im;
    pst_capsule cap;
} plan;

static int build(plan *pl, pst_side side)
{
    pst_capsule cal;
    int rc = pst_capsule_init(&cal, &pl->p, &pl->g, side);
    if (rc == PST_OK) rc = pst_implant_capsule(&cal, &pl->im, &pl->cap);
    return rc;
}

static void nominal_plan(plan *pl)
{
    pst_capsule_params_nominal(&pl->p);
    pst_geometry_nominal(&pl->g);
    pst_implant_nominal(&pl->im);
}

/* The first zero of f along a manoeuvre by a scan every `step` degrees (finer than
 * the library's) and 60 bisections: f = -clearance (kind 0) or combined torque - 10
 * (kind 1). *status as pst_manoeuvre_result's (at_start for f(0) >= 0). */
static double scan_f(const plan *pl, int m, int kind, double t)
{
    pst_pose q;
    pst_impingement imp;
    pst_path_torque a;
    if (kind == 0) {
        if (pst_manoeuvre_pose((pst_manoeuvre)m, (pst_real)t, &q) != PST_OK ||
            pst_impingement_at(&pl->im, &q, &imp) != PST_OK)
            return 0.0 / 0.0;
        return -(double)imp.clearance_deg;
    }
    if (pst_manoeuvre_torque(&pl->cap, (pst_manoeuvre)m, (pst_real)t, &a) != PST_OK) return 0.0 / 0.0;
    return (double)a.combined_Nm - 10.0;
}
static double first_zero(const plan *pl, int m, int kind, double step, int at_start, int *status)
{
    double a = 0.0, fa = scan_f(pl, m, kind, 0.0), b = 0.0, fb = fa;
    int k, n = (int)(PST_PATH_SPAN_DEG / step + 0.5);
    if (fa >= 0.0) {
        *status = at_start;
        return 0.0;
    }
    for (k = 1; k <= n; k++, a = b, fa = fb) {
        b = step * k;
        fb = scan_f(pl, m, kind, b);
        if (fb >= 0.0) break;
    }
    if (k > n) {
        *status = PST_E_UNREACHED;
        return 0.0;
    }
    for (k = 0; k < 60; k++) {
        double x = 0.5 * (a + b);
        if (scan_f(pl, m, kind, x) >= 0.0) b = x;
        else a = x;
    }
    *status = PST_OK;
    return 0.5 * (a + b);
}

/* the coarse scans with one rescanned bracket (clearance 5 -> 1 degree, torque
 * 10 -> 5) find the events a fine scan finds, over cups, stems, liners, bone limits
 * and capsules from slack to stiff */
static void test_scan_reference(void)
{
    plan pl;
    double worst_imp = 0.0, worst_cap = 0.0;
    int i, m, cases = 0, reached[2] = {0, 0};
    for (i = 0; i < 48; i++) {
        int s;
        nominal_plan(&pl);
        pl.im.cup_inclination_deg = (pst_real)(30 + 5 * (i % 6));
        pl.im.cup_anteversion_deg = (pst_real)(-10 + 7 * (i % 7));
        pl.im.stem_anteversion_deg = (pst_real)(-5 + 9 * (i % 5));
        pl.im.liner = i % 3;
        if (pl.im.liner != PST_LINER_DUAL_MOBILITY) pl.im.head_diameter_mm = PST_R(32.0);
        pl.im.bone_limits = (i / 3) % 2;
        for (s = 0; s < PST_SECTORS; s++) pl.p.stiffness[s] *= (pst_real)(0.5 + 0.5 * (i % 8));
        pl.p.twist_deg = (pst_real)(-40 + 13 * (i % 9));
        if (build(&pl, i % 4 == 3 ? PST_SIDE_LEFT : PST_SIDE_RIGHT) != PST_OK) continue;
        cases++;
        for (m = 0; m < 2; m++) {
            pst_manoeuvre_result r;
            double t;
            int st;
            CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, (pst_manoeuvre)m, &r), PST_OK);
            t = first_zero(&pl, m, 0, 0.25, PST_E_IMPINGED, &st);
            CHECK_RC(r.impingement_status, st);
            if (st == PST_OK && fabs((double)r.impingement_deg - t) > worst_imp)
                worst_imp = fabs((double)r.impingement_deg - t);
            t = first_zero(&pl, m, 1, 0.5, PST_E_PRELOADED, &st);
            CHECK_RC(r.capsule_status, st);
            if (st == PST_OK && fabs((double)r.capsule_limit_deg - t) > worst_cap)
                worst_cap = fabs((double)r.capsule_limit_deg - t);
            reached[0] += r.impingement_status == PST_OK;
            reached[1] += r.capsule_status == PST_OK;
        }
    }
    CHECK(cases >= 40);
    CHECK(reached[0] >= cases && reached[1] >= cases); /* most events are inside the path */
    CHECK(worst_imp <= 10 * TOL_DEG);
    CHECK(worst_cap <= 10 * TOL_DEG);
    printf("  coarse scans against a 0.25/0.5-degree scan, %d plans x 2 manoeuvres (%d impingements, "
           "%d capsule limits inside the path): worst %.2g deg (impingement), %.2g deg (capsule)\n",
           cases, reached[0], reached[1], worst_imp, worst_cap);
}

/* The capsule torque of a map direction by pst_capsule_load_at: -sign x the
 * internal-rotation moment at rotation sign * x, minus the threshold. */
static double map_f(const plan *pl, double flex, double add, double sign, double thr, double x)
{
    pst_pose q;
    pst_capsule_load l;
    q.flexion_deg = (pst_real)flex;
    q.adduction_deg = (pst_real)add;
    q.internal_rotation_deg = (pst_real)(sign * x);
    if (pst_capsule_load_at(&pl->cap, &q, &l) != PST_OK) return 0.0 / 0.0;
    return -sign * (double)l.internal_rotation_Nm - thr;
}

/* each map cell's two directions (IR and ER read one shared scan of the cell)
 * against their own torque: the first sign change on the map's scan grid,
 * bisected 60 times; status and angle must match */
static void test_map_capsule_reference(void)
{
    static pst_envelope_map map;
    plan pl;
    double worst = 0.0;
    int i, f, a, s, k, n[3] = {0, 0, 0};
    for (i = 0; i < 4; i++) {
        double thr = 2.0 + 2.0 * i;
        nominal_plan(&pl);
        for (s = 0; s < PST_SECTORS; s++) pl.p.stiffness[s] *= (pst_real)(0.6 + 0.3 * ((i + s) % 4));
        pl.p.twist_deg = (pst_real)(-30 + 20 * i);
        pl.im.cup_anteversion_deg += (pst_real)(-8 + 5 * i);
        CHECK_RC(build(&pl, i % 2 ? PST_SIDE_LEFT : PST_SIDE_RIGHT), PST_OK);
        CHECK_RC(pst_envelope_map_eval(&pl.cap, &pl.im, (pst_real)thr, &map), PST_OK);
        for (f = 0; f < PST_MAP_FLEXIONS; f++)
            for (a = 0; a < PST_MAP_ADDUCTIONS; a++)
                for (s = 0; s < 2; s++) {
                    const pst_map_dir *d = &map.cell[f][a][s];
                    double flex = PST_MAP_FLEXION_MIN + f * PST_MAP_FLEXION_STEP;
                    double add = PST_MAP_ADDUCTION_MIN + a * PST_MAP_ADDUCTION_STEP, sign = s ? -1.0 : 1.0;
                    double lo = -PST_LAXITY_NEG_DEG, hi = lo, flo = map_f(&pl, flex, add, sign, thr, lo), fhi = flo;
                    int st = PST_E_PRELOADED;
                    if (flo < 0.0) {
                        st = PST_E_UNREACHED;
                        for (k = 1; k < PST_MAP_ROT_POINTS; k++, lo = hi, flo = fhi) {
                            hi = -PST_LAXITY_NEG_DEG + k * PST_MAP_ROT_STEP_DEG;
                            fhi = map_f(&pl, flex, add, sign, thr, hi);
                            if (fhi >= 0.0) break;
                        }
                        if (k < PST_MAP_ROT_POINTS) st = PST_OK;
                    }
                    CHECK_RC(d->capsule_status, st);
                    if (st != PST_OK || d->capsule_status != PST_OK) continue;
                    for (k = 0; k < 60; k++) {
                        double x = 0.5 * (lo + hi);
                        if (map_f(&pl, flex, add, sign, thr, x) >= 0.0) hi = x;
                        else lo = x;
                    }
                    if (fabs((double)d->capsule_deg - 0.5 * (lo + hi)) > worst)
                        worst = fabs((double)d->capsule_deg - 0.5 * (lo + hi));
                    n[s]++;
                }
        n[2]++;
    }
    CHECK(n[0] >= 100 && n[1] >= 100); /* most directions reach the threshold */
    CHECK(worst <= 10 * TOL_DEG);
    printf("  map capsule events against their own torque, %d maps (%d IR, %d ER reached): worst %.2g deg\n",
           n[2], n[0], n[1], worst);
}

static void test_manoeuvres(void)
{
    plan pl, left;
    pst_manoeuvre_result r[2], l, keep;
    int m, k;
    nominal_plan(&pl);
    CHECK_RC(build(&pl, PST_SIDE_RIGHT), PST_OK);
    for (m = 0; m < 2; m++) {
        pst_path_torque a, b;
        double maxjump = 0.0, at = 0.0, sub = 0.0;
        CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, (pst_manoeuvre)m, &r[m]), PST_OK);
        /* the margin is the difference of the two events */
        if (r[m].margin_kind == PST_MARGIN_EXACT)
            CHECK_NEAR(r[m].margin_deg, r[m].impingement_deg - r[m].capsule_limit_deg, 1e-5);
        /* the located events are where they say */
        if (r[m].capsule_status == PST_OK) {
            CHECK_RC(pst_manoeuvre_torque(&pl.cap, (pst_manoeuvre)m, r[m].capsule_limit_deg, &a), PST_OK);
            CHECK_NEAR(a.combined_Nm, 10.0, 1e-3);
        }
        if (r[m].impingement_status == PST_OK) {
            pst_pose q;
            pst_impingement imp;
            CHECK_RC(pst_manoeuvre_pose((pst_manoeuvre)m, r[m].impingement_deg, &q), PST_OK);
            CHECK_RC(pst_impingement_at(&pl.im, &q, &imp), PST_OK);
            CHECK_NEAR(imp.clearance_deg, 0.0, 1e-3);
            CHECK_RC(pst_manoeuvre_torque(&pl.cap, (pst_manoeuvre)m, r[m].impingement_deg, &a), PST_OK);
            CHECK_NEAR(a.combined_Nm, r[m].torque_at_impingement_Nm, TOL_NM);
        }
        /* continuity: no step larger than 0.05 N*m over 0.01 deg along the whole path */
        CHECK_RC(pst_manoeuvre_torque(&pl.cap, (pst_manoeuvre)m, PST_R(0.0), &a), PST_OK);
        for (k = 1; k <= 6000; k++) {
            if (pst_manoeuvre_torque(&pl.cap, (pst_manoeuvre)m, (pst_real)(0.01 * k), &b) != PST_OK) {
                CHECK(0);
                break;
            }
            if (fabs((double)(b.combined_Nm - a.combined_Nm)) > maxjump) {
                maxjump = fabs((double)(b.combined_Nm - a.combined_Nm));
                at = 0.01 * (k - 1);
            }
            a = b;
        }
        /* the steepest step, split in ten: a jump would keep one sub-step near the whole */
        CHECK_RC(pst_manoeuvre_torque(&pl.cap, (pst_manoeuvre)m, (pst_real)at, &a), PST_OK);
        for (k = 1; k <= 10; k++) {
            CHECK_RC(pst_manoeuvre_torque(&pl.cap, (pst_manoeuvre)m, (pst_real)(at + 0.001 * k), &b), PST_OK);
            if (fabs((double)(b.combined_Nm - a.combined_Nm)) > sub)
                sub = fabs((double)(b.combined_Nm - a.combined_Nm));
            a = b;
        }
        CHECK(maxjump < 0.2);
        CHECK(sub < 0.2 * maxjump + 1e-4);
        printf("  %s: capsule 10 N*m at %.2f deg, impingement at %.2f deg, margin %.2f deg, "
               "%.2f N*m at impingement; largest step %.4f N*m per 0.01 deg\n",
               m ? "posterior" : "anterior", (double)r[m].capsule_limit_deg,
               (double)r[m].impingement_deg, (double)r[m].margin_deg,
               (double)r[m].torque_at_impingement_Nm, maxjump);
    }
    /* posterior dislocation is resisted by the posterior capsule (sectors 4-6) */
    CHECK(r[1].sector_forces_N[4] + r[1].sector_forces_N[5] + r[1].sector_forces_N[3] >
          r[1].sector_forces_N[0] + r[1].sector_forces_N[1] + r[1].sector_forces_N[2]);
    /* a left hip is the mirror image: same results */
    left = pl;
    CHECK_RC(build(&left, PST_SIDE_LEFT), PST_OK);
    for (m = 0; m < 2; m++) {
        CHECK_RC(pst_manoeuvre_eval(&left.cap, &left.im, (pst_manoeuvre)m, &l), PST_OK);
        CHECK_NEAR(l.capsule_limit_deg, r[m].capsule_limit_deg, 1e-3);
        CHECK_NEAR(l.impingement_deg, r[m].impingement_deg, 1e-3);
        CHECK_NEAR(l.torque_at_impingement_Nm, r[m].torque_at_impingement_Nm, 1e-3);
    }
    /* errors leave the output untouched */
    memset(&keep, 0x5a, sizeof keep);
    l = keep;
    pl.im.liner = 7;
    CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, PST_MANOEUVRE_ANTERIOR, &l), PST_E_ARG);
    CHECK(memcmp(&l, &keep, sizeof l) == 0);
    pl.im.liner = PST_LINER_STANDARD;
    CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, (pst_manoeuvre)5, &l), PST_E_ARG);
    pl.cap.ready = 0;
    CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, PST_MANOEUVRE_ANTERIOR, &l), PST_E_ARG);
    CHECK(memcmp(&l, &keep, sizeof l) == 0);
}

/* a larger head, or dual mobility, never reduces the impingement-free range */
static void test_monotone_range(void)
{
    pst_implant small, big, dm;
    int i, j, k, bad_head = 0, bad_dm = 0;
    pst_implant_nominal(&small);
    small.liner = PST_LINER_STANDARD;
    small.head_diameter_mm = PST_R(28.0);
    big = small;
    big.head_diameter_mm = PST_R(36.0);
    dm = small;
    dm.liner = PST_LINER_DUAL_MOBILITY;
    dm.outer_diameter_mm = PST_R(44.0);
    for (i = 0; i <= 30; i++)
        for (j = 0; j <= 8; j++)
            for (k = 0; k <= 24; k++) {
                pst_pose q;
                pst_impingement a, b, c;
                q.flexion_deg = (pst_real)(-30 + 5 * i);
                q.adduction_deg = (pst_real)(-20 + 5 * j);
                q.internal_rotation_deg = (pst_real)(-60 + 5 * k);
                if (pst_impingement_at(&small, &q, &a) != PST_OK ||
                    pst_impingement_at(&big, &q, &b) != PST_OK ||
                    pst_impingement_at(&dm, &q, &c) != PST_OK) {
                    CHECK(0);
                    return;
                }
                if (b.clearance_deg < a.clearance_deg) bad_head++;
                if (c.clearance_deg < a.clearance_deg) bad_dm++;
            }
    CHECK(bad_head == 0);
    CHECK(bad_dm == 0);
    /* the same on the map's impingement limits */
    {
        static pst_envelope_map ms, mb, md;
        plan pl;
        int f, a, s, worse = 0;
        nominal_plan(&pl);
        pl.im = small;
        CHECK_RC(build(&pl, PST_SIDE_RIGHT), PST_OK);
        CHECK_RC(pst_envelope_map_eval(&pl.cap, &small, PST_R(5.0), &ms), PST_OK);
        CHECK_RC(pst_envelope_map_eval(&pl.cap, &big, PST_R(5.0), &mb), PST_OK);
        CHECK_RC(pst_envelope_map_eval(&pl.cap, &dm, PST_R(5.0), &md), PST_OK);
        for (f = 0; f < PST_MAP_FLEXIONS; f++)
            for (a = 0; a < PST_MAP_ADDUCTIONS; a++)
                for (s = 0; s < 2; s++) {
                    const pst_map_dir *x = &ms.cell[f][a][s], *y = &mb.cell[f][a][s],
                                      *z = &md.cell[f][a][s];
                    if (x->impingement_status == PST_E_UNREACHED) {
                        if (y->impingement_status != PST_E_UNREACHED ||
                            z->impingement_status != PST_E_UNREACHED)
                            worse++;
                    } else if (x->impingement_status == PST_OK) {
                        if ((y->impingement_status == PST_OK &&
                             y->impingement_deg < x->impingement_deg - 1e-4) ||
                            (z->impingement_status == PST_OK &&
                             z->impingement_deg < x->impingement_deg - 1e-4) ||
                            y->impingement_status == PST_E_IMPINGED ||
                            z->impingement_status == PST_E_IMPINGED)
                            worse++;
                    }
                }
        CHECK(worse == 0);
    }
}

/* weakening posterior sectors lowers posterior-profile resistance; repair restores it */
static void test_release_repair(void)
{
    plan pl, weak;
    pst_manoeuvre_result rn, rw;
    pst_alternative alts[2];
    pst_whatif_result res[2];
    unsigned order[2];
    int k, lower = 0, higher = 0;
    nominal_plan(&pl);
    CHECK_RC(build(&pl, PST_SIDE_RIGHT), PST_OK);
    weak = pl;
    weak.p.stiffness[4] *= PST_R(0.2);
    weak.p.stiffness[5] *= PST_R(0.2);
    CHECK_RC(build(&weak, PST_SIDE_RIGHT), PST_OK);
    for (k = 0; k <= 30; k++) {
        pst_path_torque a, b;
        if (pst_manoeuvre_torque(&pl.cap, PST_MANOEUVRE_POSTERIOR, (pst_real)k, &a) != PST_OK ||
            pst_manoeuvre_torque(&weak.cap, PST_MANOEUVRE_POSTERIOR, (pst_real)k, &b) != PST_OK) {
            CHECK(0);
            return;
        }
        if (b.combined_Nm < a.combined_Nm - 1e-9) lower++;
        if (b.combined_Nm > a.combined_Nm + 1e-6) higher++;
    }
    CHECK(lower > 10);
    CHECK(higher == 0);
    CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, PST_MANOEUVRE_POSTERIOR, &rn), PST_OK);
    CHECK_RC(pst_manoeuvre_eval(&weak.cap, &weak.im, PST_MANOEUVRE_POSTERIOR, &rw), PST_OK);
    CHECK(rw.torque_at_impingement_Nm < rn.torque_at_impingement_Nm);
    CHECK(rw.capsule_limit_deg > rn.capsule_limit_deg);
    alts[0].kind = PST_ALT_BASELINE; alts[0].sectors = 0; alts[0].value = alts[0].value2 = PST_R(0.0);
    alts[1] = alts[0];
    alts[1].kind = PST_ALT_REPAIR;
    alts[1].sectors = 0x30;
    CHECK_RC(pst_whatif_eval(&weak.p, &weak.g, PST_SIDE_RIGHT, &weak.im, alts, 2, res, order, &whatif_work), PST_OK);
    CHECK(res[0].status == PST_OK && res[1].status == PST_OK);
    CHECK_NEAR(res[1].manoeuvre[1].torque_at_impingement_Nm, rn.torque_at_impingement_Nm, TOL_NM);
    CHECK_NEAR(res[1].manoeuvre[1].capsule_limit_deg, rn.capsule_limit_deg, TOL_DEG);
    CHECK_NEAR(res[0].manoeuvre[1].torque_at_impingement_Nm, rw.torque_at_impingement_Nm, TOL_NM);
    CHECK(res[1].manoeuvre[1].margin_deg >= res[0].manoeuvre[1].margin_deg);
    printf("  posterior sectors 5-6 at 20%%: posterior torque at impingement %.2f -> %.2f N*m "
           "(%.0f%%), repaired %.2f\n", (double)rn.torque_at_impingement_Nm,
           (double)rw.torque_at_impingement_Nm,
           100.0 * (double)(rw.torque_at_impingement_Nm / rn.torque_at_impingement_Nm - 1),
           (double)res[1].manoeuvre[1].torque_at_impingement_Nm);
}

static void test_whatif(void)
{
    plan pl;
    pst_alternative alts[PST_WHATIF_DEFAULT_MAX];
    pst_whatif_result res[PST_WHATIF_DEFAULT_MAX];
    unsigned order[PST_WHATIF_DEFAULT_MAX], n = 0, i;
    nominal_plan(&pl);
    CHECK_RC(pst_whatif_default_set(&pl.im, alts, PST_WHATIF_DEFAULT_MAX, &n), PST_OK);
    CHECK(n >= 15 && n <= PST_WHATIF_DEFAULT_MAX);
    CHECK_RC(pst_whatif_default_set(&pl.im, alts, 3, &n), PST_E_ARG);
    CHECK_RC(pst_whatif_default_set(&pl.im, alts, PST_WHATIF_DEFAULT_MAX, &n), PST_OK);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, n, res, order, &whatif_work), PST_OK);
    for (i = 0; i < n; i++) {
        CHECK(res[order[i]].rank == (int)i + 1);
        if (i > 0 && res[order[i]].status == PST_OK)
            CHECK(res[order[i - 1]].worst_margin_deg >= res[order[i]].worst_margin_deg);
        if (res[i].status == PST_OK) {
            double mm = res[i].manoeuvre[0].margin_deg < res[i].manoeuvre[1].margin_deg
                            ? res[i].manoeuvre[0].margin_deg : res[i].manoeuvre[1].margin_deg;
            CHECK_NEAR(res[i].worst_margin_deg, mm, 0.0);
        }
    }
    CHECK(res[0].d_impingement_deg == PST_R(0.0) && res[0].d_capsule_deg == PST_R(0.0));
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, 0, res, order, &whatif_work), PST_E_ARG);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, PST_WHATIF_MAX + 1, res,
                             order, &whatif_work), PST_E_ARG);
    /* an alternative out of range fails alone and ranks last */
    alts[1].kind = PST_ALT_CUP_INCLINATION;
    alts[1].value = PST_R(45.0);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, n, res, order, &whatif_work), PST_OK);
    CHECK(res[1].status == PST_E_RANGE);
    for (i = 0; i < n; i++)
        if (res[i].status != PST_OK && i != 1) printf("  alternative %u kind %d: %s\n", i, alts[i].kind, pst_strerror(res[i].status));
    CHECK(res[order[n - 1]].status != PST_OK);
    CHECK(res[1].rank > (int)n - 3);
}

/* pst's resistance figures beside the literature's (reported, not asserted) */
/* Each kind of alternative does what pst_envelope.h says: its result equals
 * the manoeuvres evaluated by hand on the changed plan, bit for bit; invalid
 * alternatives fail in their own status and rank last. */
static void whatif_by_hand(const plan *base, const pst_implant *im, const pst_capsule_params *p,
                           const pst_whatif_result *r)
{
    plan pl = *base;
    pst_manoeuvre_result want;
    int m;
    pl.im = *im;
    pl.p = *p;
    CHECK_RC(build(&pl, PST_SIDE_RIGHT), PST_OK);
    CHECK_RC(r->status, PST_OK);
    for (m = 0; m < 2; m++) {
        CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, (pst_manoeuvre)m, &want), PST_OK);
        CHECK(r->manoeuvre[m].margin_deg == want.margin_deg);
        CHECK(r->manoeuvre[m].capsule_limit_deg == want.capsule_limit_deg);
        CHECK(r->manoeuvre[m].impingement_deg == want.impingement_deg);
    }
}

static void test_whatif_kinds(void)
{
    static pst_whatif_work work;
    plan pl;
    pst_alternative alts[9] = {
        {PST_ALT_BASELINE, 0, 0, 0},
        {PST_ALT_HEAD_DIAMETER, 0, PST_R(36.0), 0},        /* standard liner: the head */
        {PST_ALT_DUAL_MOBILITY, 0, PST_R(44.0), PST_R(28.0)},
        {PST_ALT_RELEASE, 1 << 4, PST_R(0.5), 0},          /* sector 5 at half stiffness */
        {PST_ALT_REPAIR, 0, 0, 0},                         /* no sector: invalid */
        {PST_ALT_RELEASE, 1 << 4, PST_R(0.0), 0},          /* release to nothing: out of range */
        {(pst_alt_kind)99, 0, 0, 0},                       /* unknown kind */
        {PST_ALT_CUP_INCLINATION, 0, PST_R(40.0), 0},      /* 80 deg cup: the implant refuses */
        {PST_ALT_OFFSET, 0, PST_R(4.0), 0},
    };
    pst_whatif_result res[9];
    unsigned order[9], i, n = 9;
    pst_implant im;
    pst_capsule_params p;
    int nd = 0;
    nominal_plan(&pl);
    pl.im.liner = PST_LINER_STANDARD;
    pl.im.head_diameter_mm = PST_R(32.0);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, n, res, order, &work),
             PST_OK);
    whatif_by_hand(&pl, &pl.im, &pl.p, &res[0]);
    im = pl.im;
    im.head_diameter_mm = PST_R(36.0);
    whatif_by_hand(&pl, &im, &pl.p, &res[1]);
    im = pl.im;
    im.liner = PST_LINER_DUAL_MOBILITY;
    im.outer_diameter_mm = PST_R(44.0);
    im.head_diameter_mm = PST_R(28.0);
    whatif_by_hand(&pl, &im, &pl.p, &res[2]);
    p = pl.p;
    p.stiffness[4] *= PST_R(0.5);
    whatif_by_hand(&pl, &pl.im, &p, &res[3]);
    im = pl.im;
    im.head_offset_mm = PST_R(4.0);
    whatif_by_hand(&pl, &im, &pl.p, &res[8]);
    CHECK_RC(res[4].status, PST_E_ARG);
    CHECK_RC(res[5].status, PST_E_RANGE);
    CHECK_RC(res[6].status, PST_E_ARG);
    CHECK_RC(res[7].status, PST_E_RANGE);
    for (i = 4; i < 8; i++) CHECK(res[i].manoeuvre[0].margin_kind == PST_MARGIN_NONE);
    /* failed alternatives rank after every valid one */
    for (i = 0; i < n; i++) {
        if (res[order[i]].status != PST_OK) nd++;
        else CHECK(nd == 0);
    }
    CHECK(nd == 4);
    /* the call's own errors */
    CHECK_RC(pst_whatif_eval(NULL, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, n, res, order, &work), PST_E_NULL);
    CHECK_RC(pst_whatif_eval(&pl.p, NULL, PST_SIDE_RIGHT, &pl.im, alts, n, res, order, &work), PST_E_NULL);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, NULL, alts, n, res, order, &work), PST_E_NULL);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, NULL, n, res, order, &work), PST_E_NULL);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, n, NULL, order, &work), PST_E_NULL);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, n, res, NULL, &work), PST_E_NULL);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, n, res, order, NULL), PST_E_NULL);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, 0, res, order, &work), PST_E_ARG);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, PST_SIDE_RIGHT, &pl.im, alts, PST_WHATIF_MAX + 1, res, order,
                             &work), PST_E_ARG);
    CHECK_RC(pst_whatif_eval(&pl.p, &pl.g, (pst_side)2, &pl.im, alts, n, res, order, &work), PST_E_ARG);
    /* the default set offers dual mobility for a standard plan, and not for a dual-mobility one */
    {
        pst_alternative set[PST_WHATIF_DEFAULT_MAX];
        unsigned ns, k, dm = 0, st = 0;
        CHECK_RC(pst_whatif_default_set(&pl.im, set, PST_WHATIF_DEFAULT_MAX, &ns), PST_OK);
        for (k = 0; k < ns; k++) {
            dm += set[k].kind == PST_ALT_DUAL_MOBILITY;
            st += set[k].kind == PST_ALT_STANDARD;
            if (set[k].kind == PST_ALT_DUAL_MOBILITY) {
                CHECK_NEAR(set[k].value, 40.0, 1e-6);  /* same cup: the 32 mm bearing + 8 */
                CHECK_NEAR(set[k].value2, 22.0, 1e-6);
            }
        }
        CHECK(dm == 1 && st == 0);
        pst_implant_nominal(&im);
        CHECK_RC(pst_whatif_default_set(&im, set, PST_WHATIF_DEFAULT_MAX, &ns), PST_OK);
        for (dm = st = 0, k = 0; k < ns; k++) {
            dm += set[k].kind == PST_ALT_DUAL_MOBILITY;
            st += set[k].kind == PST_ALT_STANDARD;
        }
        CHECK(dm == 0 && st == 1);
    }
}

/* A capsule too soft to reach the threshold on either path: the margin is
 * then only bounded, impingement minus the end of the path (AT_MOST). */
static void test_soft_capsule(void)
{
    plan pl;
    pst_manoeuvre_result r;
    int m, s;
    nominal_plan(&pl);
    for (s = 0; s < PST_SECTORS; s++) pl.p.stiffness[s] = PST_R(1.0);
    CHECK_RC(build(&pl, PST_SIDE_RIGHT), PST_OK);
    for (m = 0; m < 2; m++) {
        CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, (pst_manoeuvre)m, &r), PST_OK);
        CHECK_RC(r.capsule_status, PST_E_UNREACHED);
        CHECK_RC(r.impingement_status, PST_OK);
        CHECK(r.margin_kind == PST_MARGIN_AT_MOST);
        CHECK_NEAR(r.margin_deg, r.impingement_deg - (pst_real)PST_PATH_SPAN_DEG, 1e-9);
        CHECK(r.capsule_limit_deg == PST_R(0.0));
    }
}

static void report_literature(void)
{
    plan pl;
    pst_manoeuvre_result r28[2], r36[2], rl[2], rd[2];
    int m;
    nominal_plan(&pl);
    pl.im.liner = PST_LINER_STANDARD;
    pl.im.head_diameter_mm = PST_R(28.0);
    if (build(&pl, PST_SIDE_RIGHT) != PST_OK) { CHECK(0); return; }
    for (m = 0; m < 2; m++) CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, (pst_manoeuvre)m, &r28[m]), PST_OK);
    pl.im.head_diameter_mm = PST_R(36.0);
    if (build(&pl, PST_SIDE_RIGHT) != PST_OK) { CHECK(0); return; }
    for (m = 0; m < 2; m++) CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, (pst_manoeuvre)m, &r36[m]), PST_OK);
    pl.im.head_diameter_mm = PST_R(28.0);
    pl.im.liner = PST_LINER_LIPPED;
    if (build(&pl, PST_SIDE_RIGHT) != PST_OK) { CHECK(0); return; }
    for (m = 0; m < 2; m++) CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, (pst_manoeuvre)m, &rl[m]), PST_OK);
    pl.im.liner = PST_LINER_DUAL_MOBILITY;
    pl.im.head_diameter_mm = PST_R(22.0);
    pl.im.outer_diameter_mm = PST_R(36.0);
    if (build(&pl, PST_SIDE_RIGHT) != PST_OK) { CHECK(0); return; }
    for (m = 0; m < 2; m++) CHECK_RC(pst_manoeuvre_eval(&pl.cap, &pl.im, (pst_manoeuvre)m, &rd[m]), PST_OK);
    printf("  torque at impingement, 28 mm standard -> 36 mm: anterior %+.0f%%, posterior %+.0f%% "
           "(literature +22%% both)\n",
           100.0 * (double)(r36[0].torque_at_impingement_Nm / r28[0].torque_at_impingement_Nm - 1),
           100.0 * (double)(r36[1].torque_at_impingement_Nm / r28[1].torque_at_impingement_Nm - 1));
    printf("  28 mm lipped: posterior %+.0f%% (literature +47%%); dual mobility 22/36: posterior "
           "%+.0f%% (literature +38%%)\n",
           100.0 * (double)(rl[1].torque_at_impingement_Nm / r28[1].torque_at_impingement_Nm - 1),
           100.0 * (double)(rd[1].torque_at_impingement_Nm / r28[1].torque_at_impingement_Nm - 1));
    /* larger head: later impingement on both profiles */
    CHECK(r36[0].impingement_deg > r28[0].impingement_deg);
    CHECK(r36[1].impingement_deg > r28[1].impingement_deg);
}

int main(void)
{
    test_hand_cases();
    test_angle_formula();
    test_errors();
    test_implant_axes();
    test_manoeuvres();
    test_scan_reference();
    test_map_capsule_reference();
    test_monotone_range();
    test_release_repair();
    test_whatif();
    test_whatif_kinds();
    test_soft_capsule();
    report_literature();
    return check_report("test_envelope");
}
