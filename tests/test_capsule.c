/* SPDX-License-Identifier: BSD-3-Clause */
/* test_capsule.c - geometry, kinematics and generalised torques of the hip capsule. */
#include "check.h"
#include "pst.h"

#define PI 3.14159265358979323846
#if defined(PST_REAL_FLOAT)
#define FD_H 2e-2   /* degrees */
#define FD_REL 2e-2
#else
#define FD_H 1e-4
#define FD_REL 1e-6
#endif

static unsigned rng_state = 2463534242u;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return (rng_state >> 8) / 16777216.0;
}

static pst_pose random_pose(void)
{
    pst_pose p;
    p.flexion_deg = (pst_real)(-20 + 120 * urand());
    p.adduction_deg = (pst_real)(-30 + 50 * urand());
    p.internal_rotation_deg = (pst_real)(-50 + 100 * urand());
    return p;
}

static void nominal(pst_capsule *cap, pst_side side)
{
    pst_geometry g;
    pst_capsule_params p;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&p);
    CHECK_RC(pst_capsule_init(cap, &p, &g, side), PST_OK);
}

static void test_rotation(void)
{
    pst_pose p = {30, 0, 0};
    pst_real r[9], l[9];
    int i, n;
    CHECK_RC(pst_pose_rotation(&p, PST_SIDE_RIGHT, r), PST_OK);
    /* pure flexion about +z: the knee (-y) moves anterior (+x) */
    CHECK_NEAR(-r[1], sin(30 * PI / 180), 1e-6);
    CHECK_NEAR(r[8], 1, 1e-6);
    for (n = 0; n < 50; n++) {
        double det;
        p = random_pose();
        CHECK_RC(pst_pose_rotation(&p, PST_SIDE_RIGHT, r), PST_OK);
        CHECK_RC(pst_pose_rotation(&p, PST_SIDE_LEFT, l), PST_OK);
        det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
              r[2] * (r[3] * r[7] - r[4] * r[6]);
        CHECK_NEAR(det, 1, 1e-5);
        /* left = M R M with M = diag(1, 1, -1) */
        for (i = 0; i < 9; i++) {
            double s = ((i % 3 == 2) != (i / 3 == 2)) ? -1 : 1;
            CHECK_NEAR(l[i], s * r[i], 1e-6);
        }
    }
    /* internal rotation moves the anterior femur (+x) medially (-z) on the right */
    p.flexion_deg = 0;
    p.adduction_deg = 0;
    p.internal_rotation_deg = 10;
    CHECK_RC(pst_pose_rotation(&p, PST_SIDE_RIGHT, r), PST_OK);
    CHECK(r[6] < 0);
    /* adduction moves the knee (-y) medially (-z) on the right */
    p.internal_rotation_deg = 0;
    p.adduction_deg = 10;
    CHECK_RC(pst_pose_rotation(&p, PST_SIDE_RIGHT, r), PST_OK);
    CHECK(-r[7] < 0);
    p.adduction_deg = (pst_real)NAN;
    CHECK_RC(pst_pose_rotation(&p, PST_SIDE_RIGHT, r), PST_E_NONFINITE);
    p.adduction_deg = 181;
    CHECK_RC(pst_pose_rotation(&p, PST_SIDE_RIGHT, r), PST_E_RANGE);
    p.adduction_deg = 0;
    CHECK_RC(pst_pose_rotation(&p, (pst_side)2, r), PST_E_ARG);
    CHECK_RC(pst_pose_rotation(NULL, PST_SIDE_RIGHT, r), PST_E_NULL);
}

/* generalised torques == -dU/dq (virtual work), both sides */
static void test_torque_energy_fd(void)
{
    pst_capsule cap;
    int side, n, q;
    for (side = 0; side < 2; side++) {
        nominal(&cap, (pst_side)side);
        for (n = 0; n < 60; n++) {
            pst_pose p = random_pose();
            pst_capsule_load l;
            double tq[3];
            CHECK_RC(pst_capsule_load_at(&cap, &p, &l), PST_OK);
            tq[0] = l.flexion_Nm;
            tq[1] = l.adduction_Nm;
            tq[2] = l.internal_rotation_Nm;
            CHECK(l.energy_J >= 0);
            for (q = 0; q < 3; q++) {
                pst_pose a = p, b = p;
                pst_capsule_load la, lb;
                pst_real *pa = q == 0 ? &a.flexion_deg : q == 1 ? &a.adduction_deg : &a.internal_rotation_deg;
                pst_real *pb = q == 0 ? &b.flexion_deg : q == 1 ? &b.adduction_deg : &b.internal_rotation_deg;
                double fd;
                *pa = (pst_real)(*pa + FD_H);
                *pb = (pst_real)(*pb - FD_H);
                CHECK_RC(pst_capsule_load_at(&cap, &a, &la), PST_OK);
                CHECK_RC(pst_capsule_load_at(&cap, &b, &lb), PST_OK);
                fd = -(la.energy_J - lb.energy_J) / (2 * FD_H * PI / 180);
                CHECK_NEAR(tq[q], fd, FD_REL * (fabs(fd) + 1) + 1e-7);
            }
        }
    }
}

static void test_mirror(void)
{
    pst_capsule r, l;
    int n, s;
    nominal(&r, PST_SIDE_RIGHT);
    nominal(&l, PST_SIDE_LEFT);
    for (n = 0; n < 100; n++) {
        pst_pose p = random_pose();
        pst_capsule_load a, b;
        pst_real fa[PST_SECTORS], fb[PST_SECTORS];
        CHECK_RC(pst_capsule_load_at(&r, &p, &a), PST_OK);
        CHECK_RC(pst_capsule_load_at(&l, &p, &b), PST_OK);
        CHECK_NEAR(a.flexion_Nm, b.flexion_Nm, 1e-4 * (fabs(a.flexion_Nm) + 1));
        CHECK_NEAR(a.adduction_Nm, b.adduction_Nm, 1e-4 * (fabs(a.adduction_Nm) + 1));
        CHECK_NEAR(a.internal_rotation_Nm, b.internal_rotation_Nm, 1e-4 * (fabs(a.internal_rotation_Nm) + 1));
        CHECK_NEAR(a.moment_Nm[2], b.moment_Nm[2], 1e-4 * (fabs(a.moment_Nm[2]) + 1));
        CHECK_NEAR(a.moment_Nm[0], -b.moment_Nm[0], 1e-4 * (fabs(a.moment_Nm[0]) + 1));
        CHECK_RC(pst_capsule_sector_forces(&r, &p, fa), PST_OK);
        CHECK_RC(pst_capsule_sector_forces(&l, &p, fb), PST_OK);
        for (s = 0; s < PST_SECTORS; s++) CHECK_NEAR(fa[s], fb[s], 1e-4 * (fa[s] + 1));
    }
}

/* slack at neutral when every p <= 1 (OFFSET convention); taut when p > 1 */
static void test_neutral(void)
{
    pst_geometry g;
    pst_capsule_params p;
    pst_capsule cap;
    pst_pose zero = {0, 0, 0};
    pst_capsule_load l;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&p);
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    CHECK_RC(pst_capsule_load_at(&cap, &zero, &l), PST_OK);
    CHECK(l.max_tension_N == 0 && l.energy_J == 0);
    p.prestrain[0] = (pst_real)1.05; /* 5 % strain at neutral on sector 1 */
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    CHECK_RC(pst_capsule_load_at(&cap, &zero, &l), PST_OK);
    /* each fibre at e = 0.05 (toe region): 0.25 k L_n e^2/e1 with k = 61/6 N/mm; L_n > 20 mm */
    CHECK(l.max_tension_N > 0.25 * 61.0 / 6 * 20 * 0.05 * 0.05 / 0.03);
    /* RATIO convention: p = 1 is slack length = neutral length too */
    p.prestrain[0] = 1;
    p.convention = PST_PRESTRAIN_RATIO;
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    CHECK_RC(pst_capsule_load_at(&cap, &zero, &l), PST_OK);
    CHECK(l.max_tension_N == 0);
}

/* tension is proportional to stiffness at a fixed pose (f = k g(e), L_n from geometry) */
static void test_stiffness_scaling(void)
{
    pst_geometry g;
    pst_capsule_params p;
    pst_capsule a, b;
    int n, s;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&p);
    CHECK_RC(pst_capsule_init(&a, &p, &g, PST_SIDE_RIGHT), PST_OK);
    for (s = 0; s < PST_SECTORS; s++) p.stiffness[s] = (pst_real)(p.stiffness[s] * 2);
    CHECK_RC(pst_capsule_init(&b, &p, &g, PST_SIDE_RIGHT), PST_OK);
    for (n = 0; n < 30; n++) {
        pst_pose q = random_pose();
        pst_real fa[PST_SECTORS], fb[PST_SECTORS];
        CHECK_RC(pst_capsule_sector_forces(&a, &q, fa), PST_OK);
        CHECK_RC(pst_capsule_sector_forces(&b, &q, fb), PST_OK);
        for (s = 0; s < PST_SECTORS; s++) CHECK_NEAR(fb[s], 2 * fa[s], 1e-4 * fa[s] + 1e-9);
    }
}

/* torque is continuous in the pose: no jumps between 0.05-degree steps */
static void test_continuity(void)
{
    pst_capsule cap;
    int i;
    double prev = 0;
    nominal(&cap, PST_SIDE_RIGHT);
    for (i = 0; i <= 2400; i++) {
        pst_pose p = {30, 5, (pst_real)(-60 + 0.05 * i)};
        pst_capsule_load l;
        CHECK_RC(pst_capsule_load_at(&cap, &p, &l), PST_OK);
        if (i > 0) CHECK(fabs(l.internal_rotation_Nm - prev) < 0.05 + 0.01 * fabs(prev));
        prev = l.internal_rotation_Nm;
    }
}

static void test_init_errors(void)
{
    pst_geometry g, g0;
    pst_capsule_params p, p0;
    pst_capsule cap;
    pst_pose zero = {0, 0, 0};
    pst_capsule_load l;
    pst_geometry_nominal(&g0);
    pst_capsule_params_nominal(&p0);
#define EXPECT_PARAMS(field, value, want)                                   \
    do {                                                                    \
        p = p0;                                                             \
        p.field = (value);                                                  \
        CHECK_RC(pst_capsule_init(&cap, &p, &g0, PST_SIDE_RIGHT), want);    \
        CHECK(cap.ready == 0);                                              \
    } while (0)
#define EXPECT_GEOM(field, value, want)                                     \
    do {                                                                    \
        g = g0;                                                             \
        g.field = (value);                                                  \
        CHECK_RC(pst_capsule_init(&cap, &p0, &g, PST_SIDE_RIGHT), want);    \
        CHECK(cap.ready == 0);                                              \
    } while (0)
    EXPECT_PARAMS(stiffness[2], (pst_real)NAN, PST_E_NONFINITE);
    EXPECT_PARAMS(stiffness[0], 0, PST_E_RANGE);
    EXPECT_PARAMS(stiffness[5], (pst_real)400.5, PST_E_RANGE);
    EXPECT_PARAMS(prestrain[1], (pst_real)INFINITY, PST_E_NONFINITE);
    EXPECT_PARAMS(prestrain[4], (pst_real)0.19, PST_E_RANGE);
    EXPECT_PARAMS(prestrain[3], (pst_real)1.61, PST_E_RANGE);
    EXPECT_PARAMS(twist_deg, (pst_real)-90.5, PST_E_RANGE);
    EXPECT_PARAMS(twist_deg, (pst_real)NAN, PST_E_NONFINITE);
    EXPECT_PARAMS(convention, 7, PST_E_ARG);
    EXPECT_GEOM(wrap_diameter, (pst_real)NAN, PST_E_NONFINITE);
    EXPECT_GEOM(wrap_diameter, 19, PST_E_RANGE);
    EXPECT_GEOM(wrap_diameter, 71, PST_E_RANGE);
    EXPECT_GEOM(rim.semi_ref, 0, PST_E_RANGE);
    EXPECT_GEOM(femoral.semi_perp, (pst_real)-3, PST_E_RANGE);
    EXPECT_GEOM(rim.inclination_deg, 180, PST_E_RANGE);
    EXPECT_GEOM(femoral.version_deg, 61, PST_E_RANGE);
    EXPECT_GEOM(rim.centre[1], (pst_real)NAN, PST_E_NONFINITE);
    EXPECT_GEOM(femoral.centre[0], 151, PST_E_RANGE);
    /* a rim facing straight lateral has no lateral-most point */
    g = g0;
    g.rim.inclination_deg = 90;
    g.rim.version_deg = 0;
    CHECK_RC(pst_capsule_init(&cap, &p0, &g, PST_SIDE_RIGHT), PST_E_GEOMETRY);
    /* attachment inside the wrap sphere */
    g = g0;
    g.wrap_diameter = 70;
    g.femoral.semi_ref = 5;
    g.femoral.semi_perp = 5;
    CHECK_RC(pst_capsule_init(&cap, &p0, &g, PST_SIDE_RIGHT), PST_E_INSIDE);
    CHECK_RC(pst_capsule_init(&cap, &p0, &g0, (pst_side)5), PST_E_ARG);
    CHECK_RC(pst_capsule_init(&cap, NULL, &g0, PST_SIDE_RIGHT), PST_E_NULL);
    CHECK_RC(pst_capsule_init(NULL, &p0, &g0, PST_SIDE_RIGHT), PST_E_NULL);
    /* a capsule that failed init refuses to evaluate */
    CHECK_RC(pst_capsule_load_at(&cap, &zero, &l), PST_E_ARG);
    CHECK_RC(pst_capsule_init(&cap, &p0, &g0, PST_SIDE_RIGHT), PST_OK);
    CHECK_RC(pst_capsule_load_at(&cap, NULL, &l), PST_E_NULL);
    CHECK_RC(pst_capsule_load_at(&cap, &zero, NULL), PST_E_NULL);
    CHECK_RC(pst_capsule_sector_forces(&cap, &zero, NULL), PST_E_NULL);
    CHECK(sizeof(pst_capsule) <= 8192);
}

static void test_strerror(void)
{
    int s;
    for (s = 0; s >= -11; s--) CHECK(pst_strerror(s) != NULL && pst_strerror(s)[0] != 0);
    CHECK(pst_strerror(-99) != NULL);
    CHECK(pst_version() == PST_VERSION_NUMBER);
    CHECK(pst_version_string() != NULL);
}

int main(void)
{
    test_rotation();
    test_torque_energy_fd();
    test_mirror();
    test_neutral();
    test_stiffness_scaling();
    test_continuity();
    test_init_errors();
    test_strerror();
    printf("sizeof(pst_capsule) = %u, sizeof(pst_fibre) = %u\n", (unsigned)sizeof(pst_capsule),
           (unsigned)sizeof(pst_fibre));
    return check_report("test_capsule");
}
