/* SPDX-License-Identifier: BSD-3-Clause */
/* test_knee.c - the reduced knee: pose, one ligament, one compartment, the
 * lift-off torque, equilibrium balance, left/right mirror, the anchor knee's
 * data and argument errors. Hand-derived expectations; no study library. */
#include <string.h>

#include "check.h"
#include "pst.h"

#if defined(PST_REAL_FLOAT)
#define TOL 2e-4      /* relative */
#define BAL_F 0.1     /* N at a solved pose */
#define BAL_M 0.01    /* N*m */
#define MIRROR 2e-3   /* degrees, mm */
#else
#define TOL 1e-9
#define BAL_F 1e-6
#define BAL_M 1e-6
#define MIRROR 1e-7
#endif
#define PI 3.14159265358979323846

static pst_knee knee_a, knee_b; /* 13 kB each: static, not on the stack */

/* Symmetric implant: condyles at (0, 0, +-s/2), dishes at (0, g + lift_c, +-s/2)
 * with g = ri - rf, so at vv = ie = ap = ml = 0 the overlap is si - lift_c. */
static pst_knee_implant sym_implant(double s, double rf, double ri, double e, double lift_med, double lift_lat)
{
    pst_knee_implant m;
    int c;
    memset(&m, 0, sizeof m);
    for (c = 0; c < 2; c++) {
        double z = (c == PST_KNEE_MEDIAL ? -0.5 : 0.5) * s;
        m.compartment[c].femur_centre[2] = (pst_real)z;
        m.compartment[c].femur_radius[0] = (pst_real)rf;
        m.compartment[c].femur_coronal = (pst_real)rf;
        m.compartment[c].n_arcs = 1;
        m.compartment[c].insert_centre[1] = (pst_real)(ri - rf + (c == PST_KNEE_MEDIAL ? lift_med : lift_lat));
        m.compartment[c].insert_centre[2] = (pst_real)z;
        m.compartment[c].insert_radius = (pst_real)ri;
        m.compartment[c].insert_coronal = (pst_real)ri;
    }
    m.modulus = (pst_real)e;
    m.poisson = 0; /* K = E / h */
    m.thickness = 5;
    return m;
}

static void test_pose(void)
{
    pst_rigid p;
    pst_knee_coords q = {90, 0, 0, 0, 0, 0};
    pst_real v[3] = {0, -10, 0}, o[3];
    CHECK_RC(pst_knee_pose(1, &q, &p), PST_OK);
    /* Rz(-90): the distal tibia swings posterior */
    o[0] = p.rotation[0] * v[0] + p.rotation[1] * v[1] + p.rotation[2] * v[2];
    o[1] = p.rotation[3] * v[0] + p.rotation[4] * v[1] + p.rotation[5] * v[2];
    CHECK_NEAR(o[0], -10, 1e-5);
    CHECK_NEAR(o[1], 0, 1e-5);
    q.flexion = 0;
    q.vv = 10; /* varus: the distal tibia moves medial (-z right, +z left) */
    q.ml = 3;
    CHECK_RC(pst_knee_pose(1, &q, &p), PST_OK);
    CHECK_NEAR(p.rotation[5] * -10, -10 * -sin(10 * PI / 180), 1e-5);
    CHECK_NEAR(p.translation[2], 3, 1e-6);
    CHECK_RC(pst_knee_pose(-1, &q, &p), PST_OK);
    CHECK_NEAR(p.rotation[5] * -10, 10 * -sin(10 * PI / 180), 1e-5);
    CHECK_NEAR(p.translation[2], -3, 1e-6);
    q.flexion = 200;
    CHECK_RC(pst_knee_pose(1, &q, &p), PST_E_RANGE);
    q.flexion = (pst_real)NAN;
    CHECK_RC(pst_knee_pose(1, &q, &p), PST_E_NONFINITE);
    CHECK_RC(pst_knee_pose(0, &q, &p), PST_E_ARG);
}

/* One vertical bundle: L = 50 - si, strain L/50 - 1, tension by the law;
 * the implant is lifted off (dishes 30 mm low). */
static void test_one_ligament(void)
{
    pst_knee_bundle b = {PST_KNEE_LCL, {0, 0, 0}, {0, -50, 0}, 1000, 50};
    pst_knee_implant m = sym_implant(40, 20, 25, 10, -30, -30);
    pst_knee_coords q = {0, 0, 0, 0, -5, 0};
    pst_knee_loads l = {0, 0, 0, 0, 0};
    pst_knee_state st;
    CHECK_RC(pst_knee_init(&knee_a, 1), PST_OK);
    CHECK_RC(pst_knee_add_bundle(&knee_a, &b), PST_OK);
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_OK);
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
    CHECK_NEAR(st.tension[0], 1000 * (0.1 - 0.03), 70 * TOL); /* linear region */
    CHECK_NEAR(st.structure_force[PST_KNEE_LCL], st.tension[0], 1e-6);
    CHECK_NEAR(st.residual[3], 70, 70 * TOL); /* pulls the tibia up */
    CHECK_NEAR(st.residual[0], 0, 1e-9);
    CHECK_NEAR(st.residual[2], 0, 1e-9);
    CHECK(st.contact_force[0] == 0 && st.contact_force[1] == 0);
    q.si = -1; /* toe: 0.25 k e^2 / e1 at e = 0.02 */
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
    CHECK_NEAR(st.tension[0], 0.25 * 1000 * 0.0004 / 0.03, 3.4 * TOL);
    q.si = 1; /* shorter than slack: no force */
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
    CHECK(st.tension[0] == 0);
    /* distraction of 70 N balances at strain 0.1 once the dishes keep the rest in place:
     * a compressive preload is needed for that, so check the eval identity only */
}

/* One compartment in contact: F = pi K R* d^2, K = E / h (nu = 0), R* = rf ri / (ri - rf). */
static void test_one_compartment(void)
{
    const double s = 40, rf = 20, ri = 25, e = 10, d = 0.1;
    const double f = PI * (e / 5) * (rf * ri / (ri - rf)) * d * d;
    pst_knee_implant m = sym_implant(s, rf, ri, e, 0, -10);
    pst_knee_coords q = {0, 0, 0, 0, (pst_real)d, 0};
    pst_knee_loads l = {0, 0, 0, 0, 0};
    pst_knee_state st;
    pst_real ratio[2], coronal[2];
    CHECK_RC(pst_knee_init(&knee_a, 1), PST_OK);
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_OK);
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
    CHECK_NEAR(st.overlap[PST_KNEE_MEDIAL], d, 1e-5);
    CHECK_NEAR(st.contact_force[PST_KNEE_MEDIAL], f, f * 1e-3);
    CHECK(st.contact_force[PST_KNEE_LATERAL] == 0 && st.overlap[PST_KNEE_LATERAL] < 0);
    CHECK_NEAR(st.residual[3], -f, f * 1e-3);                    /* pushes the tibia down */
    CHECK_NEAR(st.residual[0], -0.5 * s * f / 1000, f * 1e-5);   /* at z = -s/2: N*m */
    CHECK_NEAR(st.contact_centre[0][1], -(rf - d / 2) - d, 1e-4); /* mid-overlap, tibial frame */
    CHECK_NEAR(st.contact_centre[0][2], -s / 2, 1e-4);
    CHECK_RC(pst_knee_conformity(&m, 45, ratio, coronal), PST_OK);
    CHECK_NEAR(ratio[0], rf / ri, 1e-6);
    CHECK_NEAR(coronal[1], rf / ri, 1e-6);
}

/* Two compartments, no ligaments: compression C splits evenly; under a varus
 * torque T each carries C/2 -+ T/s, so one lifts off at T = C s / 2. */
static void test_liftoff(void)
{
    const double s = 40, c = 200, t0 = c * s / 2 / 1000; /* N*m */
    pst_knee_implant m = sym_implant(s, 20, 25, 1000, 0, 0);
    pst_knee_loads l = {(pst_real)c, 0, 0, 0, 0};
    pst_knee_state st;
    double f1, f2, t_lift;
    const double foundation = PI * 200 * 100;
    CHECK_RC(pst_knee_init(&knee_a, 1), PST_OK);
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_OK);
    CHECK_RC(pst_knee_solve(&knee_a, 0, &l, NULL, &st), PST_OK);
    CHECK_NEAR(st.contact_force[0], c / 2, c * 1e-6 + BAL_F);
    CHECK_NEAR(st.contact_force[1], c / 2, c * 1e-6 + BAL_F);
    CHECK_NEAR(st.coords.si, sqrt(c / 2 / foundation), 1e-5);
    CHECK_NEAR(st.coords.vv, 0, 1e-4);
    CHECK_NEAR(st.coords.ml, 0, 1e-4);
    l.vv = (pst_real)(0.25 * t0);
    CHECK_RC(pst_knee_solve(&knee_a, 0, &l, NULL, &st), PST_OK);
    f1 = st.contact_force[PST_KNEE_LATERAL];
    CHECK(st.contact_force[PST_KNEE_MEDIAL] > f1); /* varus loads the medial side */
    l.vv = (pst_real)(0.5 * t0);
    CHECK_RC(pst_knee_solve(&knee_a, 0, &l, NULL, &st), PST_OK);
    f2 = st.contact_force[PST_KNEE_LATERAL];
    t_lift = 0.25 * t0 + (0.25 * t0) * f1 / (f1 - f2); /* where the lateral force reaches 0 */
    CHECK_NEAR(t_lift, t0, 0.005 * t0);
    CHECK_NEAR(f1, c / 2 - 0.25 * t0 * 1000 / s, 0.005 * c);
    l.vv = (pst_real)(1.1 * t0); /* beyond: no balance (dislocation) */
    CHECK_RC(pst_knee_solve(&knee_a, 0, &l, NULL, &st), PST_E_UNREACHED);
    CHECK(st.converged == 0);
}

static void check_balance(const pst_knee *k, const pst_knee_state *st, const pst_knee_loads *l)
{
    pst_knee_state ev;
    int j;
    CHECK_RC(pst_knee_eval(k, &st->coords, l, &ev), PST_OK);
    for (j = 0; j < 2; j++) CHECK_NEAR(ev.residual[j], 0, BAL_M);
    for (j = 2; j < 5; j++) CHECK_NEAR(ev.residual[j], 0, BAL_F);
}

/* The anchor knee: 89 bundles by structure; at the OpenSim model's default
 * pose each structure's bundles share one strain (its slack lengths were set
 * that way), which pins the pose convention; solved poses balance. */
static void test_anchor(void)
{
    static const int count[PST_KNEE_STRUCTURES] = {0, 10, 10, 20, 10, 10, 10, 10, 8, 1};
    int n[PST_KNEE_STRUCTURES] = {0}, i, fl;
    pst_knee_coords def = {(pst_real)(3.4697146e-05 * -180 / PI), (pst_real)(-0.071510118805 * 180 / PI),
                           (pst_real)(-0.016737044302 * 180 / PI), (pst_real)-4.326, (pst_real)7.976,
                           (pst_real)-9.608};
    pst_rigid p;
    double lo[PST_KNEE_STRUCTURES], hi[PST_KNEE_STRUCTURES];
    pst_real ratio[2], coronal[2];
    CHECK_RC(pst_knee_anchor(&knee_a), PST_OK);
    CHECK(knee_a.n_bundles == 89);
    CHECK_RC(pst_knee_pose(1, &def, &p), PST_OK);
    for (i = 0; i < PST_KNEE_STRUCTURES; i++) { lo[i] = 1e9; hi[i] = -1e9; }
    for (i = 0; i < 89; i++) {
        const pst_knee_bundle *f = &knee_a.bundle[i];
        double b[3], d2 = 0, e;
        int j;
        for (j = 0; j < 3; j++) {
            b[j] = p.rotation[3 * j] * f->tibia[0] + p.rotation[3 * j + 1] * f->tibia[1] +
                   p.rotation[3 * j + 2] * f->tibia[2] + p.translation[j];
            d2 += (b[j] - f->femur[j]) * (b[j] - f->femur[j]);
        }
        e = sqrt(d2) / f->slack_length - 1;
        n[f->structure]++;
        if (e < lo[f->structure]) lo[f->structure] = e;
        if (e > hi[f->structure]) hi[f->structure] = e;
    }
    for (i = 0; i < PST_KNEE_STRUCTURES; i++) CHECK(n[i] == count[i]);
    CHECK(hi[PST_KNEE_MCL_DEEP] - lo[PST_KNEE_MCL_DEEP] < 0.002);
    CHECK(hi[PST_KNEE_LCL] - lo[PST_KNEE_LCL] < 0.002);
    CHECK(hi[PST_KNEE_PCL_AL] - lo[PST_KNEE_PCL_AL] < 0.002);
    CHECK(hi[PST_KNEE_PFL] - lo[PST_KNEE_PFL] < 0.002);
    CHECK_RC(pst_knee_conformity(&knee_a.implant, 0, ratio, coronal), PST_OK);
    CHECK(ratio[0] > 0 && ratio[0] < 1 && ratio[1] > ratio[0]); /* the lateral dish is the closer fit */
    CHECK(coronal[0] == ratio[0] && coronal[1] == ratio[1]);    /* spheres */
    for (fl = 0; fl <= 90; fl += 30) {
        pst_knee_loads l = {200, 0, 0, 0, 0};
        pst_knee_state st;
        for (i = -5; i <= 5; i += 5) {
            l.vv = (pst_real)i;
            l.ap = (pst_real)(i * 4);
            CHECK_RC(pst_knee_solve(&knee_a, (pst_real)fl, &l, NULL, &st), PST_OK);
            CHECK(st.converged == 1 && st.iterations <= PST_KNEE_NEWTON_ITER);
            check_balance(&knee_a, &st, &l);
        }
    }
}

/* From the default start the full Newton steps are corrected for the
 * contacts' curvature: over the benchmark box (flexion 0..90, VV -5..5 N*m
 * under 200 N) every anchor solve balances in at most 9 Newton iterations
 * (12 with straight steps, the slow ones at high VV torque where a condyle
 * slid off its conforming dish; 9 at 90 degrees, VV -5 N*m, since the
 * correction is clipped per coordinate), and balances. */
static void test_default_start_steps(void)
{
    pst_knee_loads l = {200, 0, 0, 0, 0};
    pst_knee_state st;
    int fl, t, worst = 0;
    CHECK_RC(pst_knee_anchor(&knee_a), PST_OK);
    for (fl = 0; fl <= 90; fl += 10)
        for (t = -5; t <= 5; t++) {
            l.vv = (pst_real)t;
            CHECK_RC(pst_knee_solve(&knee_a, (pst_real)fl, &l, NULL, &st), PST_OK);
            CHECK(st.converged == 1);
            if (st.iterations > worst) worst = st.iterations;
            check_balance(&knee_a, &st, &l);
        }
    CHECK(worst <= 9);
}

/* The left knee (mirror image) under the same clinical loads takes the same
 * clinical pose and carries the same forces. */
static void test_mirror(void)
{
    pst_knee_loads l = {200, 3, -2, 20, 10};
    pst_knee_state r, lf;
    int fl;
    CHECK_RC(pst_knee_anchor(&knee_a), PST_OK);
    knee_b = knee_a;
    CHECK_RC(pst_knee_mirror(&knee_b), PST_OK);
    CHECK(knee_b.side == -1);
    for (fl = 0; fl <= 60; fl += 60) {
        CHECK_RC(pst_knee_solve(&knee_a, (pst_real)fl, &l, NULL, &r), PST_OK);
        CHECK_RC(pst_knee_solve(&knee_b, (pst_real)fl, &l, NULL, &lf), PST_OK);
        CHECK_NEAR(lf.coords.vv, r.coords.vv, MIRROR);
        CHECK_NEAR(lf.coords.ie, r.coords.ie, MIRROR);
        CHECK_NEAR(lf.coords.ap, r.coords.ap, MIRROR);
        CHECK_NEAR(lf.coords.si, r.coords.si, MIRROR);
        CHECK_NEAR(lf.coords.ml, r.coords.ml, MIRROR);
        CHECK_NEAR(lf.contact_force[0], r.contact_force[0], 1e3 * MIRROR);
        CHECK_NEAR(lf.structure_force[PST_KNEE_MCL_SUPERFICIAL], r.structure_force[PST_KNEE_MCL_SUPERFICIAL],
                   1e3 * MIRROR);
    }
}

static void test_errors(void)
{
    pst_knee_bundle b = {PST_KNEE_PCAP, {0, 0, 0}, {0, -40, 0}, 100, 40};
    pst_knee_implant m = sym_implant(40, 20, 25, 10, 0, 0);
    pst_knee_loads l = {200, 0, 0, 0, 0};
    pst_knee_coords q = {0, 0, 0, 0, 0, 0};
    pst_knee_state st;
    unsigned i;
    CHECK_RC(pst_knee_init(NULL, 1), PST_E_NULL);
    CHECK_RC(pst_knee_init(&knee_a, 2), PST_E_ARG);
    CHECK_RC(pst_knee_init(&knee_a, 1), PST_OK);
    CHECK_RC(pst_knee_solve(&knee_a, 0, &l, NULL, &st), PST_E_ARG); /* no implant */
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_E_ARG);
    b.structure = PST_KNEE_STRUCTURES;
    CHECK_RC(pst_knee_add_bundle(&knee_a, &b), PST_E_ARG);
    b.structure = PST_KNEE_PCAP;
    b.slack_length = 0;
    CHECK_RC(pst_knee_add_bundle(&knee_a, &b), PST_E_RANGE);
    b.slack_length = 40;
    b.tibia[1] = (pst_real)NAN;
    CHECK_RC(pst_knee_add_bundle(&knee_a, &b), PST_E_NONFINITE);
    b.tibia[1] = -40;
    for (i = 0; i < (unsigned)PST_KNEE_MAX_BUNDLES; i++) CHECK_RC(pst_knee_add_bundle(&knee_a, &b), PST_OK);
    CHECK_RC(pst_knee_add_bundle(&knee_a, &b), PST_E_ARG); /* full */
    m.compartment[1].insert_radius = 20;                     /* not above the condyle's */
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_E_RANGE);
    m = sym_implant(40, 20, 25, 10, 0, 0);
    m.compartment[0].n_arcs = 2;                             /* arc 1's radius 0 */
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_E_RANGE);
    m.compartment[0].femur_radius[1] = 21;
    m.compartment[0].arc_end[0] = -5;                        /* arc 0 must contain 0 degrees */
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_E_RANGE);
    m.compartment[0].arc_end[0] = 30;
    m.compartment[0].arc_end[4] = (pst_real)NAN;
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_E_NONFINITE);
    m.compartment[0].arc_end[4] = 0;
    m.compartment[0].insert_coronal = 19;                    /* the dish tighter than the condyle */
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_E_RANGE);
    m = sym_implant(40, 20, 25, 10, 0, 0);
    m.poisson = (pst_real)0.5;
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_E_RANGE);
    m.poisson = 0;
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_OK);
    l.vv = (pst_real)NAN;
    CHECK_RC(pst_knee_solve(&knee_a, 0, &l, NULL, &st), PST_E_NONFINITE);
    l.vv = 0;
    l.compression = (pst_real)2e4;
    CHECK_RC(pst_knee_solve(&knee_a, 0, &l, NULL, &st), PST_E_RANGE);
    l.compression = 200;
    CHECK_RC(pst_knee_solve(&knee_a, 170, &l, NULL, &st), PST_E_RANGE);
    CHECK_RC(pst_knee_anchor_bundle(89, &b), PST_E_ARG);
    CHECK_RC(pst_knee_anchor_bundle(0, &b), PST_OK);
    CHECK(b.structure == PST_KNEE_PCAP && b.stiffness == 500);
    CHECK_RC(pst_knee_conformity(NULL, 0, NULL, NULL), PST_E_NULL);
    CHECK_RC(pst_knee_conformity(&m, 200, st.overlap, st.overlap), PST_E_RANGE);
    CHECK_RC(pst_knee_conformity(&m, (pst_real)NAN, st.overlap, st.overlap), PST_E_NONFINITE);
    CHECK_RC(pst_knee_design(3, &m), PST_E_ARG);
    CHECK_RC(pst_knee_design(0, NULL), PST_E_NULL);
}

/* The protocol on the anchor knee: every solve converges, each curve rises
 * with its load, index 5 is the unloaded balance and every point balances. */
static void test_laxity(void)
{
    static pst_knee_laxity lx;
    pst_knee_loads l = {PST_KNEE_LAXITY_COMPRESSION, 0, 0, 0, 0};
    pst_knee_state st;
    int f, i;
    CHECK_RC(pst_knee_anchor(&knee_a), PST_OK);
    CHECK_RC(pst_knee_laxity_eval(&knee_a, &lx), PST_OK);
    CHECK(lx.failed == 0);
    for (f = 0; f < PST_KNEE_VV_FLEXIONS; f++)
        for (i = 1; i < PST_KNEE_LAXITY_STEPS; i++) CHECK(lx.vv_deg[f][i] > lx.vv_deg[f][i - 1]);
    for (f = 0; f < PST_KNEE_AP_FLEXIONS; f++)
        for (i = 1; i < PST_KNEE_LAXITY_STEPS; i++) CHECK(lx.ap_mm[f][i] > lx.ap_mm[f][i - 1]);
    CHECK_RC(pst_knee_solve(&knee_a, 30, &l, NULL, &st), PST_OK);
    CHECK_NEAR(lx.vv_deg[1][5], st.coords.vv, 10 * MIRROR);
    CHECK_NEAR(lx.ap_mm[1][5], st.coords.ap, 10 * MIRROR);
    l.vv = 3; /* a point of the curve is a balanced pose under its load */
    st.coords.vv = lx.vv_deg[2][8];
    CHECK_RC(pst_knee_solve(&knee_a, 60, &l, NULL, &st), PST_OK);
    CHECK_NEAR(st.coords.vv, lx.vv_deg[2][8], 10 * MIRROR);
    CHECK_RC(pst_knee_laxity_eval(NULL, &lx), PST_E_NULL);
}

int main(void)
{
    test_pose();
    test_one_ligament();
    test_one_compartment();
    test_liftoff();
    test_anchor();
    test_default_start_steps();
    test_mirror();
    test_errors();
    test_laxity();
    return check_report("test_knee");
}
