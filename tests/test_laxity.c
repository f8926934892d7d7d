/* SPDX-License-Identifier: BSD-3-Clause */
/* test_laxity.c - the laxity solver: accuracy against the torque it balances,
 * first-crossing semantics, statuses and argument errors. */
#include "check.h"
#include "pst.h"

#if defined(PST_REAL_FLOAT)
#define TQ_TOL 2e-3
#define ROOT_TOL 2e-4
#else
#define TQ_TOL 1e-7
#define ROOT_TOL 1e-10 /* the Newton steps' root, relative torque residual */
#endif
/* relative torque residual over the calibration box (corners included);
 * float: its rounding alone leaves 4.2e-4 (any step count from 6 up), one
 * refinement step fewer (PST_LAXITY_REFINE 5) 1.3e-3 */
#if defined(PST_REAL_FLOAT)
#define BOX_TOL 1e-3
#else
#define BOX_TOL 1e-8
#endif

static void build(pst_capsule *cap, const pst_capsule_params *p)
{
    pst_geometry g;
    pst_geometry_nominal(&g);
    CHECK_RC(pst_capsule_init(cap, p, &g, PST_SIDE_RIGHT), PST_OK);
}

/* at the solved angle the capsule returns the applied torque, and no smaller
 * angle on a fine scan does */
static void test_metrics_accuracy(void)
{
    pst_capsule_params p;
    pst_capsule cap;
    pst_laxity_metrics m;
    int i;
    pst_capsule_params_nominal(&p);
    build(&cap, &p);
    CHECK_RC(pst_laxity_metrics_eval(&cap, &m), PST_OK);
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        pst_dof dof = (pst_dof)(i / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES));
        pst_real flex = pst_metric_flexion_deg[(i / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS];
        pst_real tau = pst_metric_torque_Nm[i % PST_METRIC_TORQUES];
        pst_real t;
        double a;
        CHECK_RC(m.status[i], PST_OK);
        if (m.status[i] != PST_OK) continue;
        CHECK_RC(pst_dof_restoring_torque(&cap, dof, flex, m.angle_deg[i], &t), PST_OK);
        CHECK_NEAR(t, tau, TQ_TOL * tau);
        CHECK(m.angle_deg[i] >= -PST_LAXITY_NEG_DEG && m.angle_deg[i] <= PST_LAXITY_MAX_DEG);
        for (a = -PST_LAXITY_NEG_DEG; a < m.angle_deg[i] - 0.05; a += 0.25) {
            CHECK_RC(pst_dof_restoring_torque(&cap, dof, flex, (pst_real)a, &t), PST_OK);
            if (t >= tau) {
                CHECK(0); /* an earlier crossing was missed */
                break;
            }
        }
        if (i % 2 == 1) CHECK(m.angle_deg[i] > m.angle_deg[i - 1]); /* 5 N*m beyond 1 N*m */
    }
}

/* the same over random specimens of the whole calibration box, both sides:
 * the Newton steps land on the root to rounding, not merely near it */
static unsigned long long rng_state = 0x2545F4914F6CDD1Dull;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static void test_random_accuracy(void)
{
    pst_geometry g;
    double worst = 0.0;
    int s, i, j, solved = 0;
    pst_geometry_nominal(&g);
    for (s = 0; s < 24; s++) {
        pst_capsule_params p;
        pst_capsule cap;
        pst_laxity_metrics m;
        pst_capsule_params_nominal(&p);
        for (j = 0; j < PST_SECTORS; j++) {
            p.stiffness[j] = (pst_real)(5.0 + 195.0 * urand());
            p.prestrain[j] = (pst_real)(0.3 + 0.9 * urand());
        }
        p.twist_deg = (pst_real)(-60.0 + 120.0 * urand());
        CHECK_RC(pst_capsule_init(&cap, &p, &g, (pst_side)(s & 1)), PST_OK);
        CHECK_RC(pst_laxity_metrics_eval(&cap, &m), PST_OK);
        for (i = 0; i < PST_METRIC_COUNT; i++) {
            pst_dof dof = (pst_dof)(i / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES));
            pst_real flex = pst_metric_flexion_deg[(i / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS];
            pst_real tau = pst_metric_torque_Nm[i % PST_METRIC_TORQUES], t;
            double e;
            if (m.status[i] != PST_OK) {
                CHECK(m.angle_deg[i] == PST_R(0.0)); /* no value beside a failed status */
                continue;
            }
            solved++;
            CHECK_RC(pst_dof_restoring_torque(&cap, dof, flex, m.angle_deg[i], &t), PST_OK);
            e = fabs((double)t - (double)tau) / (double)tau;
            if (e > worst) worst = e;
            CHECK(e <= ROOT_TOL);
        }
    }
    CHECK(solved > 24 * PST_METRIC_COUNT / 2);
    printf("  random specimens: %d metrics solved, worst relative torque residual %.2g\n", solved,
           worst);
}

static unsigned long long box_state = 0x2545F4914F6CDD1Dull;
static double box_rand(void)
{
    box_state ^= box_state >> 12;
    box_state ^= box_state << 25;
    box_state ^= box_state >> 27;
    return (double)((box_state * 0x2545F4914F6CDD1Dull) >> 11) / 9007199254740992.0;
}

/* |T(angle) - tau| / tau at one solved point; counts it in *solved */
static double box_residual(const pst_capsule *cap, pst_dof dof, pst_real flex, pst_real tau, pst_real angle,
                           int status, int *solved)
{
    pst_real t;
    if (status != PST_OK) return 0.0;
    (*solved)++;
    CHECK_RC(pst_dof_restoring_torque(cap, dof, flex, angle, &t), PST_OK);
    return fabs((double)t - (double)tau) / (double)tau;
}

/* The 40 metrics against the curve entry points they stand for: statuses
 * equal, angles to rounding (KERNEL_TOL_DEG: the metrics' kernel works on the
 * curves' coefficients, and each ER and AB curve reads the scan of its
 * opposite dof, mirrored). Returns the ER/AB metrics not PST_OK. */
static int metrics_match_curves(const pst_capsule *cap, const pst_laxity_metrics *m)
{
    int d, f, j, failed = 0;
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < PST_METRIC_FLEXIONS; f++) {
            int k = (d * PST_METRIC_FLEXIONS + f) * PST_METRIC_TORQUES, st[PST_METRIC_TORQUES];
            pst_real a[PST_METRIC_TORQUES];
            CHECK_RC(pst_laxity_curve(cap, (pst_dof)d, pst_metric_flexion_deg[f], pst_metric_torque_Nm,
                                      PST_METRIC_TORQUES, a, st), PST_OK);
            for (j = 0; j < PST_METRIC_TORQUES; j++) {
                CHECK_RC(m->status[k + j], st[j]);
                CHECK_NEAR(m->angle_deg[k + j], a[j], KERNEL_TOL_DEG);
                failed += (d == PST_DOF_ER || d == PST_DOF_AB) && st[j] != PST_OK;
            }
        }
    return failed;
}

/* Over the calibration box: alternately corners (every stiffness, pre-strain
 * and the twist at a bound) and uniform points, both sides and conventions;
 * the 40 metrics and three off-grid torques at a random flexion per dof. The
 * corners hold flat-then-steep torque curves where plain Newton from the flat
 * side returns slowly (7 plain Newton steps left 2.7e-4 deg here). */
static void test_box_accuracy(void)
{
    static const pst_real tq[3] = {PST_R(0.3), PST_R(2.5), PST_R(12.0)};
    pst_geometry g;
    double worst = 0.0, e;
    int i, j, d, solved = 0, mirrored_failed = 0;
    pst_geometry_nominal(&g);
    for (i = 0; i < 300; i++) {
        pst_capsule_params p;
        pst_capsule cap;
        pst_laxity_metrics m;
        int corner = i % 2;
        pst_capsule_params_nominal(&p);
        for (j = 0; j < PST_SECTORS; j++) {
            double u = corner ? (box_rand() < 0.5 ? 0 : 1) : box_rand();
            double v = corner ? (box_rand() < 0.5 ? 0 : 1) : box_rand();
            p.stiffness[j] = (pst_real)(PST_CALIB_K_MIN + u * (PST_CALIB_K_MAX - PST_CALIB_K_MIN));
            p.prestrain[j] = (pst_real)(PST_CALIB_P_MIN + v * (PST_CALIB_P_MAX - PST_CALIB_P_MIN));
        }
        p.twist_deg = (pst_real)(-PST_CALIB_TWIST_MAX +
                                 (corner ? (box_rand() < 0.5 ? 0 : 2) : 2 * box_rand()) * PST_CALIB_TWIST_MAX);
        if (i % 7 == 3) p.convention = 1 - p.convention;
        CHECK_RC(pst_capsule_init(&cap, &p, &g, i % 3 == 0 ? PST_SIDE_LEFT : PST_SIDE_RIGHT), PST_OK);
        CHECK_RC(pst_laxity_metrics_eval(&cap, &m), PST_OK);
        for (j = 0; j < PST_METRIC_COUNT; j++) {
            e = box_residual(&cap, (pst_dof)(j / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES)),
                             pst_metric_flexion_deg[(j / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS],
                             pst_metric_torque_Nm[j % PST_METRIC_TORQUES], m.angle_deg[j], m.status[j], &solved);
            if (e > worst) worst = e;
        }
        if (i % 10 < 2) mirrored_failed += metrics_match_curves(&cap, &m);
        for (d = 0; d < PST_DOF_COUNT; d++) {
            pst_real fl = (pst_real)(-30 + 150 * box_rand()), a[3];
            int st[3];
            CHECK_RC(pst_laxity_curve(&cap, (pst_dof)d, fl, tq, 3, a, st), PST_OK);
            for (j = 0; j < 3; j++) {
                e = box_residual(&cap, (pst_dof)d, fl, tq[j], a[j], st[j], &solved);
                if (e > worst) worst = e;
            }
        }
    }
    CHECK(worst <= BOX_TOL);
    CHECK(solved > 300 * (PST_METRIC_COUNT + 12) / 2);
    CHECK(mirrored_failed > 0); /* the comparison saw unreached or preloaded ER/AB metrics */
    printf("  calibration box: %d laxities solved, worst relative torque residual %.2g; metrics = curves on 60 "
           "specimens (%d ER/AB metrics not OK)\n", solved, worst, mirrored_failed);
}

static void test_curve(void)
{
    pst_capsule_params p;
    pst_capsule cap;
    pst_real tq[20], ang[20];
    int st[20], i, d;
    pst_laxity_metrics m;
    pst_capsule_params_nominal(&p);
    build(&cap, &p);
    for (i = 0; i < 20; i++) tq[i] = (pst_real)(0.25 * (i + 1));
    for (d = 0; d < PST_DOF_COUNT; d++) {
        CHECK_RC(pst_laxity_curve(&cap, (pst_dof)d, 60, tq, 20, ang, st), PST_OK);
        for (i = 0; i < 20; i++) {
            CHECK_RC(st[i], PST_OK);
            if (i > 0) CHECK(ang[i] > ang[i - 1]);
        }
    }
    /* the metrics call equals the curve call it is made of, to rounding (its
     * kernel works on the curve's coefficients) */
    CHECK_RC(pst_laxity_metrics_eval(&cap, &m), PST_OK);
    (void)metrics_match_curves(&cap, &m);
    CHECK(pst_dof_name(PST_DOF_ER) != NULL && pst_dof_name((pst_dof)4) == NULL);
}

static void test_unreached_and_preloaded(void)
{
    pst_capsule_params p;
    pst_capsule cap;
    pst_real tq[2] = {1, 50}, ang[2] = {-1, -1};
    int st[2], s, s0, d, f, found = 0;
    /* a very soft, slack capsule cannot hold 50 N*m inside 120 degrees */
    pst_capsule_params_nominal(&p);
    for (s = 0; s < PST_SECTORS; s++) {
        p.stiffness[s] = 1;
        p.prestrain[s] = (pst_real)0.5;
    }
    build(&cap, &p);
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 2, ang, st), PST_OK);
    CHECK_RC(st[1], PST_E_UNREACHED);
    CHECK(ang[1] == 0);
    /* a capsule tense at neutral pushes the femur in some direction: a torque it
     * exceeds at neutral is balanced on the other side of neutral (negative
     * angle); one it exceeds even at -PST_LAXITY_NEG_DEG is "preloaded" */
    for (s0 = 0; s0 < 2 * PST_SECTORS && found != 3; s0++) {
    /* all sectors tense, or one sector very tense and the rest slack */
    pst_capsule_params_nominal(&p);
    for (s = 0; s < PST_SECTORS; s++) p.prestrain[s] = s0 < PST_SECTORS ? (pst_real)0.3 : (pst_real)1.3;
    p.prestrain[s0 % PST_SECTORS] = (pst_real)1.6;
    p.stiffness[s0 % PST_SECTORS] = 400;
    build(&cap, &p);
    for (d = 0; d < PST_DOF_COUNT; d++) {
        for (f = 0; f < 5; f++) {
            pst_real h0, hn, tau, flex = pst_metric_flexion_deg[f], t;
            CHECK_RC(pst_dof_restoring_torque(&cap, (pst_dof)d, flex, 0, &h0), PST_OK);
            CHECK_RC(pst_dof_restoring_torque(&cap, (pst_dof)d, flex, -PST_LAXITY_NEG_DEG, &hn), PST_OK);
            if (hn > (pst_real)0.2 && !(found & 1)) {
                tau = hn / 2;
                CHECK_RC(pst_laxity_curve(&cap, (pst_dof)d, flex, &tau, 1, ang, st), PST_OK);
                CHECK_RC(st[0], PST_E_PRELOADED);
                CHECK(ang[0] == 0);
                found |= 1;
            }
            if (h0 > (pst_real)0.2 && hn < h0 / 2 && !(found & 2)) {
                tau = h0 / 2;
                CHECK_RC(pst_laxity_curve(&cap, (pst_dof)d, flex, &tau, 1, ang, st), PST_OK);
                CHECK_RC(st[0], PST_OK);
                CHECK(ang[0] < 0);
                CHECK_RC(pst_dof_restoring_torque(&cap, (pst_dof)d, flex, ang[0], &t), PST_OK);
                CHECK_NEAR(t, tau, TQ_TOL * tau + 1e-6);
                found |= 2;
            }
        }
    }
    }
    found = found == 3;
    CHECK(found);
}

/* once the capsule resists (restoring torque > 0.05 N*m), more rotation never
 * lowers the resistance, up to the 5 N*m angle; nominal and random specimens */
static void test_monotone_once_engaged(void)
{
    unsigned seed = 7;
    int n, d, f, s;
    for (n = 0; n < 12; n++) {
        pst_capsule_params p;
        pst_capsule cap;
        pst_laxity_metrics m;
        pst_capsule_params_nominal(&p);
        for (s = 0; s < PST_SECTORS && n > 0; s++) {
            seed = seed * 1103515245u + 12345u;
            p.stiffness[s] = (pst_real)(p.stiffness[s] + 30.0 * (((seed >> 8) % 2001) / 1000.0 - 1));
            seed = seed * 1103515245u + 12345u;
            p.prestrain[s] = (pst_real)(p.prestrain[s] + 0.1 * (((seed >> 8) % 2001) / 1000.0 - 1));
        }
        build(&cap, &p);
        CHECK_RC(pst_laxity_metrics_eval(&cap, &m), PST_OK);
        for (d = 0; d < PST_DOF_COUNT; d++) {
            for (f = 0; f < PST_METRIC_FLEXIONS; f++) {
                int i5 = (d * PST_METRIC_FLEXIONS + f) * 2 + 1, engaged = 0;
                double a, prev = -1e9;
                if (m.status[i5] != PST_OK) continue;
                for (a = -PST_LAXITY_NEG_DEG; a <= m.angle_deg[i5]; a += 0.5) {
                    pst_real t;
                    CHECK_RC(pst_dof_restoring_torque(&cap, (pst_dof)d, pst_metric_flexion_deg[f],
                                                      (pst_real)a, &t), PST_OK);
                    if (engaged && t < prev - 1e-4) {
                        CHECK(0);
                        fprintf(stderr, "  dof %d flexion %g: torque falls from %g to %g at %g deg\n",
                                d, (double)pst_metric_flexion_deg[f], prev, (double)t, a);
                        break;
                    }
                    if (t > 0.05) engaged = 1;
                    prev = t;
                }
                CHECK(engaged);
            }
        }
    }
}

static void test_errors(void)
{
    pst_capsule_params p;
    pst_capsule cap, bad;
    pst_real tq[2] = {1, 5}, ang[2] = {7, 7}, t;
    pst_real many[PST_CURVE_MAX_POINTS + 1];
    int st[2] = {9, 9}, i;
    pst_laxity_metrics m;
    pst_pose pose;
    pst_capsule_params_nominal(&p);
    build(&cap, &p);
    for (i = 0; i <= PST_CURVE_MAX_POINTS; i++) many[i] = 1;
    CHECK_RC(pst_laxity_curve(&cap, (pst_dof)4, 0, tq, 2, ang, st), PST_E_ARG);
    CHECK_RC(pst_laxity_curve(&cap, (pst_dof)-1, 0, tq, 2, ang, st), PST_E_ARG);
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, (pst_real)NAN, tq, 2, ang, st), PST_E_NONFINITE);
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 136, tq, 2, ang, st), PST_E_RANGE);
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, -46, tq, 2, ang, st), PST_E_RANGE);
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 0, ang, st), PST_E_ARG);
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 0, many, PST_CURVE_MAX_POINTS + 1, ang, st), PST_E_ARG);
    tq[0] = 0;
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 2, ang, st), PST_E_RANGE);
    tq[0] = -1;
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 2, ang, st), PST_E_RANGE);
    tq[0] = 51;
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 2, ang, st), PST_E_RANGE);
    tq[0] = (pst_real)INFINITY;
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 2, ang, st), PST_E_NONFINITE);
    tq[0] = 1;
    CHECK_RC(pst_laxity_curve(NULL, PST_DOF_IR, 0, tq, 2, ang, st), PST_E_NULL);
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 2, NULL, st), PST_E_NULL);
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 2, ang, NULL), PST_E_NULL);
    CHECK(ang[0] == 7 && st[0] == 9); /* outputs untouched on a rejected call */
    bad = cap;
    bad.ready = 0;
    CHECK_RC(pst_laxity_curve(&bad, PST_DOF_IR, 0, tq, 2, ang, st), PST_E_ARG);
    CHECK_RC(pst_laxity_metrics_eval(&bad, &m), PST_E_ARG);
    CHECK_RC(pst_laxity_metrics_eval(&cap, NULL), PST_E_NULL);
    CHECK_RC(pst_dof_pose(PST_DOF_ER, 0, -181, &pose), PST_E_RANGE);
    CHECK_RC(pst_dof_pose(PST_DOF_ER, 0, -1, &pose), PST_OK);
    CHECK(pose.internal_rotation_deg == 1);
    CHECK_RC(pst_dof_pose(PST_DOF_ER, 0, (pst_real)NAN, &pose), PST_E_NONFINITE);
    CHECK_RC(pst_dof_pose(PST_DOF_ER, 0, 10, NULL), PST_E_NULL);
    CHECK_RC(pst_dof_pose(PST_DOF_ER, 0, 10, &pose), PST_OK);
    CHECK(pose.internal_rotation_deg == -10 && pose.adduction_deg == 0);
    CHECK_RC(pst_dof_pose(PST_DOF_AB, 20, 10, &pose), PST_OK);
    CHECK(pose.adduction_deg == -10 && pose.flexion_deg == 20);
    CHECK_RC(pst_dof_restoring_torque(&cap, PST_DOF_IR, 0, 10, NULL), PST_E_NULL);
    CHECK_RC(pst_dof_restoring_torque(&cap, PST_DOF_IR, 200, 10, &t), PST_E_RANGE);
}

/* fibres that cannot wrap (prepared with radius 0, every other one, and their
 * slack lengths shortened by a tenth so that they engage): the metrics'
 * coefficient kernel takes them as the curve entry points' rotated kernel does */
static void test_straight_fibres(void)
{
    pst_capsule_params p;
    pst_capsule cap;
    pst_laxity_metrics m;
    int i, ok = 0;
    pst_capsule_params_nominal(&p);
    build(&cap, &p);
    for (i = 0; i < PST_CAPSULE_FIBRES; i += 2) {
        CHECK_RC(pst_fibre_prepare(&cap.fibre[i], 0), PST_OK);
        CHECK(cap.fibre[i].wraps == 0);
        cap.fibre[i].slack_length *= (pst_real)0.9;
    }
    CHECK_RC(pst_laxity_metrics_eval(&cap, &m), PST_OK);
    (void)metrics_match_curves(&cap, &m);
    for (i = 0; i < PST_METRIC_COUNT; i++) ok += m.status[i] == PST_OK;
    CHECK(ok > PST_METRIC_COUNT / 2);
}

int main(void)
{
    test_metrics_accuracy();
    test_random_accuracy();
    test_box_accuracy();
    test_curve();
    test_straight_fibres();
    test_unreached_and_preloaded();
    test_monotone_once_engaged();
    test_errors();
    return check_report("test_laxity");
}
