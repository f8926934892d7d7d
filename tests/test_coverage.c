/* SPDX-License-Identifier: BSD-3-Clause */
/* test_coverage.c - cases that close branch-coverage gaps found by
 * `make coverage`: degenerate wrap planes along each axis, a translation along
 * z only, bundle sums that overflow in one component only, and a capsule
 * corrupted after init (the laxity calls must return the internal error, not
 * a result). */
#include <string.h>

#include "check.h"
#include "pst.h"

#if defined(PST_REAL_FLOAT)
#define BIG ((pst_real)1e30)
#define FAR ((pst_real)1e10)
#else
#define BIG ((pst_real)1e300)
#define FAR ((pst_real)1e10)
#endif

/* a and b = -a on opposite sides of the sphere: every plane through them is
 * a shortest path; the length is exact whichever axis the plane is built on */
static void test_collinear_axes(void)
{
    static const pst_real dirs[3][3] = {{0, 30, 0}, {30, 0, 0}, {30, 30, 0}};
    int i;
    for (i = 0; i < 3; i++) {
        pst_real b[3];
        pst_path p;
        double na = sqrt((double)(dirs[i][0] * dirs[i][0] + dirs[i][1] * dirs[i][1]));
        double want = 2 * sqrt(na * na - 100.0) + 10.0 * (3.14159265358979323846 - 2 * acos(10.0 / na));
        b[0] = -dirs[i][0];
        b[1] = -dirs[i][1];
        b[2] = -dirs[i][2];
        CHECK_RC(pst_path_wrap(dirs[i], b, 10, &p), PST_OK);
        CHECK(p.wrapped == 1);
        CHECK_NEAR(p.length, want, 1e-3);
        CHECK_NEAR(p.dl_db[0] * p.dl_db[0] + p.dl_db[1] * p.dl_db[1] + p.dl_db[2] * p.dl_db[2], 1, 1e-4);
    }
}

static void identity(pst_rigid *r)
{
    int i;
    memset(r, 0, sizeof *r);
    for (i = 0; i < 9; i += 4) r->rotation[i] = 1;
}

static pst_fibre straight(pst_real ax, pst_real bx, pst_real by)
{
    pst_fibre f;
    memset(&f, 0, sizeof f);
    f.origin[0] = ax;
    f.insertion[0] = bx;
    f.insertion[1] = by;
    f.strain_length = 1;
    f.stiffness = 1;
    return f;
}

static void test_bundle_edges(void)
{
    pst_fibre f = straight(30, -30, 1);
    pst_rigid pose;
    pst_bundle_load out, copy;
    pst_real t = 7;
    identity(&pose);
    /* only the z translation set: still a translated pose, fine for a straight fibre */
    pose.translation[2] = 5;
    f.slack_length = 10;
    CHECK_RC(pst_bundle_eval(&f, 1, &pose, &out, &t), PST_OK);
    CHECK(t > 0);
    /* a wrapping fibre under that pose is refused */
    CHECK_RC(pst_fibre_prepare(&f, 10), PST_OK);
    CHECK_RC(pst_bundle_eval(&f, 1, &pose, &out, &t), PST_E_ARG);
    CHECK(t == 0);
    identity(&pose);
    memset(&out, 0xA5, sizeof out);
    copy = out;
    /* force finite, moment overflows: a long lever arm */
    f = straight(FAR, -FAR, FAR);
    f.strain_length = FAR * (pst_real)2.2360679;
    f.slack_length = 0;
    f.stiffness = BIG;
    CHECK_RC(pst_bundle_eval(&f, 1, &pose, &out, NULL), PST_E_NUMERIC);
    CHECK(memcmp(&out, &copy, sizeof out) == 0);
    /* force and moment finite, only the stored energy overflows */
    f = straight(30, -30, 1);
    f.strain_length = 1000;
    f.slack_length = (pst_real)60 - (pst_real)1e6;
    f.stiffness = BIG;
    CHECK_RC(pst_bundle_eval(&f, 1, &pose, &out, &t), PST_E_NUMERIC);
    CHECK(memcmp(&out, &copy, sizeof out) == 0);
    CHECK(t == 0);
}

static void test_corrupted_capsule(void)
{
    static pst_capsule cap;
    static pst_laxity_metrics m, mc;
    pst_capsule_params p;
    pst_geometry g;
    pst_real tq[1] = {1}, a[1] = {7}, tor = 7;
    int st[1] = {7};
    pst_capsule_params_nominal(&p);
    pst_geometry_nominal(&g);
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    cap.fibre[3].slack_length = (pst_real)NAN; /* after init: still marked ready */
    CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 1, a, st), PST_E_NUMERIC);
    CHECK(a[0] == 7 && st[0] == 7);
    memset(&m, 0xA5, sizeof m);
    mc = m;
    CHECK_RC(pst_laxity_metrics_eval(&cap, &m), PST_E_NUMERIC);
    CHECK(memcmp(&m, &mc, sizeof m) == 0);
    CHECK_RC(pst_dof_restoring_torque(&cap, PST_DOF_AB, 30, 10, &tor), PST_E_NUMERIC);
    CHECK(tor == 7);
}

int main(void)
{
    test_collinear_axes();
    test_bundle_edges();
    test_corrupted_capsule();
    return check_report("test_coverage");
}
