/* SPDX-License-Identifier: BSD-3-Clause */
/* test_knee_designs.c - the knee's toroidal, multi-radius implant surfaces:
 * hand-derived overlaps and low points, the contact load as the gradient of
 * its energy, the overlap's Hessian and the Jacobian against central
 * differences, the MC and LC
 * designs' conformity ratios against the dissertation's comparison, balance
 * and mirror identity with them. */
#include <string.h>

#include "check.h"
#include "knee/knee.h"
#include "pst.h"

#if defined(PST_REAL_FLOAT)
#define LP_TOL 5e-5
#define TOL 2e-4
#define BAL_F 0.1
#define BAL_M 0.01
#define MIRROR 2e-3
#define JAC_REL 1.5e-1 /* float differences of the residual are coarse */
#else
#define LP_TOL 1e-5
#define TOL 1e-9
#define BAL_F 1e-6
#define BAL_M 1e-6
#define MIRROR 1e-7
#define JAC_REL 1e-5
#endif
#define PI 3.14159265358979323846

static pst_knee knee_a, knee_b;

/* Two-arc toroidal compartments at z = -+20: arc 0 (radius r0) up to 30
 * degrees, arc 1 (r1) beyond; coronal rc; dish sagittal ri, coronal ric
 * centred at (0, h, z) in the tibial frame. Lateral dish lowered by lat_drop. */
static pst_knee_implant torus_implant(double r0, double r1, double rc, double ri, double ric, double h,
                                      double lat_drop)
{
    pst_knee_implant m;
    int c;
    memset(&m, 0, sizeof m);
    for (c = 0; c < 2; c++) {
        pst_knee_compartment *k = &m.compartment[c];
        k->femur_centre[2] = (pst_real)(c == 0 ? -20 : 20);
        k->femur_radius[0] = (pst_real)r0;
        k->femur_radius[1] = (pst_real)r1;
        k->arc_end[0] = 30;
        k->n_arcs = 2;
        k->femur_coronal = (pst_real)rc;
        k->insert_centre[1] = (pst_real)(h - (c == 1 ? lat_drop : 0));
        k->insert_centre[2] = k->femur_centre[2];
        k->insert_radius = (pst_real)ri;
        k->insert_coronal = (pst_real)ric;
    }
    m.modulus = 10;
    m.poisson = 0; /* K = E / h = 2 N/mm^3 */
    m.thickness = 5;
    return m;
}

/* Overlap and force of an aligned torus in a toroidal dish, with and
 * without a medio-lateral offset e: d = sqrt((gs + delta - gamma)^2 + e^2) - gc. */
static void test_torus_overlap(void)
{
    const double rs = 30, rc = 20, ri = 40, ric = 25, delta = 0.2, e = 1.5;
    const double gs = ri - rs, gc = ric - rc, gamma = (ri - ric) - (rs - rc);
    const double found = PI * 2 * sqrt((rs * ri / (ri - rs)) * (rc * ric / (ric - rc)));
    pst_knee_implant m = torus_implant(rs, rs, rc, ri, ric, 0, 30);
    pst_knee_loads l = {0, 0, 0, 0, 0};
    pst_knee_coords q = {0, 0, 0, 0, 0, 0};
    pst_knee_state st;
    double d;
    q.si = (pst_real)(gs + delta); /* dish centre gs + delta above the condyle's */
    CHECK_RC(pst_knee_init(&knee_a, 1), PST_OK);
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_OK);
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
    CHECK_NEAR(st.overlap[0], delta, 1e-5);
    CHECK_NEAR(st.contact_force[0], found * delta * delta, found * delta * delta * 1e-4);
    CHECK(st.contact_force[1] == 0);
    CHECK_NEAR(st.residual[3], -found * delta * delta, found * delta * delta * 1e-4); /* pushes down */
    CHECK_NEAR(st.low_point[0][1], -rs - gs - delta, 1e-4);                        /* tibial frame */
    q.ml = (pst_real)e;
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
    d = sqrt((gs + delta - gamma) * (gs + delta - gamma) + e * e) - gc;
    CHECK_NEAR(st.overlap[0], d, 1e-5);
    CHECK_NEAR(st.residual[4], -found * d * d * e / (d + gc), found * d * d * 1e-3); /* coronal normal */
}

/* The arc spanning the flexion is the one in contact; arc 1's centre is arc
 * 0's moved by (r0 - r1) n(30 deg), so its surface is tangent to arc 0's. */
static void test_arcs(void)
{
    const double r0 = 20, r1 = 30, rc = 15, ri = 45, ric = 25, h = 50, delta = 0.1;
    pst_knee_implant m = torus_implant(r0, r1, rc, ri, ric, h, 40);
    pst_knee_loads l = {0, 0, 0, 0, 0};
    pst_knee_state st;
    pst_knee_coords q = {0, 0, 0, 0, 0, 0};
    double phi, c1[2], g, yt[2];
    pst_real sag[2], cor[2];
    int k;
    c1[0] = -(r0 - r1) * sin(30 * PI / 180); /* c0 = (0, 0) */
    c1[1] = -(r0 - r1) * cos(30 * PI / 180);
    CHECK_RC(pst_knee_init(&knee_a, 1), PST_OK);
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_OK);
    for (k = 0; k < 2; k++) {
        double c[2], r = k == 0 ? r0 : r1;
        phi = k == 0 ? 20 : 60;
        c[0] = k == 0 ? 0 : c1[0];
        c[1] = k == 0 ? 0 : c1[1];
        yt[0] = sin(phi * PI / 180); /* the tibial axis in the femoral frame */
        yt[1] = cos(phi * PI / 180);
        g = ri - r + delta;
        q.flexion = (pst_real)phi; /* t = c + (g - h) yt: dish centre g above c */
        q.ap = (pst_real)(c[0] + (g - h) * yt[0]);
        q.si = (pst_real)(c[1] + (g - h) * yt[1]);
        CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
        /* mm-scale coordinates: float rounds them to a few 1e-6 mm, the Cortex-M4F's
         * libm a little more (1.0e-5 seen under qemu) */
        CHECK_NEAR(st.overlap[0], delta, LP_TOL);
        CHECK_NEAR(st.low_point[0][0], 0, LP_TOL);
        CHECK_NEAR(st.low_point[0][1], h - g - r, LP_TOL);
        CHECK_NEAR(st.low_point[0][2], -20, LP_TOL);
        CHECK_RC(pst_knee_conformity(&m, (pst_real)phi, sag, cor), PST_OK);
        CHECK_NEAR(sag[0], r / ri, 1e-6);
        CHECK_NEAR(cor[1], rc / ric, 1e-6);
    }
}

/* Contact energy E = sum foundation d^3 / 3; the residual is -dE/dq
 * (double only: float cannot difference the energy finely enough). */
#if !defined(PST_REAL_FLOAT)
static double contact_energy(const pst_knee *k, const pst_knee_coords *q)
{
    pst_knee_loads l = {0, 0, 0, 0, 0};
    pst_knee_state st;
    pst_knee_surface s;
    double e = 0;
    int c;
    if (pst_knee_eval(k, q, &l, &st) != PST_OK) return NAN;
    for (c = 0; c < 2; c++) {
        pst_knee_surface_at(k, c, q->flexion * PST_DEG, &s);
        if (st.overlap[c] > 0) e += s.foundation * pow(st.overlap[c], 3) / 3;
    }
    return e;
}
#endif

static void test_contact_gradient(void)
{
    pst_knee_implant m = torus_implant(25, 32, 18, 40, 24, 0, 0);
    pst_knee_coords q = {45, 0.5, -2.0, 0, 0, -0.6}, a, b;
    pst_knee_loads l = {0, 0, 0, 0, 0};
    pst_knee_state st;
    const double h[5] = {1e-3, 1e-3, 1e-3, 1e-3, 1e-3}; /* degrees, mm */
    int j;
    CHECK_RC(pst_knee_init(&knee_a, 1), PST_OK);
    CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_OK);
    /* put both dishes about 1 mm into their condyles (arc 1 at 45 degrees) */
    q.ap = (pst_real)(-(25 - 32) * sin(PI / 6) + (40 - 32 + 1.0) * sin(PI / 4));
    q.si = (pst_real)(-(25 - 32) * cos(PI / 6) + (40 - 32 + 1.0) * cos(PI / 4));
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
    CHECK(st.contact_force[0] > 0 && st.contact_force[1] > 0);
#if !defined(PST_REAL_FLOAT)
    for (j = 0; j < 5; j++) {
        double g, scale = j < 2 ? 1000.0 * PI / 180 : 1.0; /* residual N*m per rad -> N*mm per degree */
        pst_real *pa = j == 0 ? &a.vv : j == 1 ? &a.ie : j == 2 ? &a.ap : j == 3 ? &a.si : &a.ml;
        pst_real *pb = j == 0 ? &b.vv : j == 1 ? &b.ie : j == 2 ? &b.ap : j == 3 ? &b.si : &b.ml;
        a = b = q;
        *pa += (pst_real)h[j];
        *pb -= (pst_real)h[j];
        g = (contact_energy(&knee_a, &a) - contact_energy(&knee_a, &b)) / (2 * h[j]);
        CHECK_NEAR(st.residual[j] * (j < 2 ? scale : 1.0), -g, 1e-5 * (fabs(g) + 1));
    }
#else
    (void)h; (void)j; (void)a; (void)b;
#endif
}

/* The Jacobian (closed form for bundles, spheres and tori)
 * against central differences of the residual. */
static void check_jacobian(const pst_knee *k, pst_real phi, const pst_real q[5])
{
    pst_knee_iload il = {200, 1500, -800, 20, -10};
    pst_real jac[25], rp[5], rm[5], qp[5], qm[5];
    int i, j;
    pst_knee_jacobian(k, phi, q, &il, jac);
    for (j = 0; j < 5; j++) {
        pst_real h = j < 2 ? (pst_real)1e-6 : (pst_real)1e-4;
#if defined(PST_REAL_FLOAT)
        h = j < 2 ? (pst_real)1e-3 : (pst_real)5e-2;
#endif
        memcpy(qp, q, sizeof qp);
        memcpy(qm, q, sizeof qm);
        qp[j] += h;
        qm[j] -= h;
        CHECK_RC(pst_knee_residual(k, phi, qp, &il, rp, NULL), PST_OK);
        CHECK_RC(pst_knee_residual(k, phi, qm, &il, rm, NULL), PST_OK);
        for (i = 0; i < 5; i++) {
            double fd = (rp[i] - rm[i]) / (2 * h), an = jac[5 * i + j];
            CHECK_NEAR(an, fd, JAC_REL * (fabs(fd) + 1e3));
        }
    }
}

/* The closed-form Hessian of a toroidal overlap (the contact's Jacobian
 * block) against central differences of its closed-form gradient, for both
 * compartments of MC and LC at 0..120 degrees, away from the balance (a
 * pose with vv, ie, ap, si, ml all off it). */
static void test_contact_hessian(void)
{
#if !defined(PST_REAL_FLOAT)
    pst_knee_implant im;
    pst_knee_state st;
    pst_knee_loads l = {200, 2, -1, 20, 0};
    int d, f, c, j, k, checked = 0;
    CHECK_RC(pst_knee_anchor(&knee_b), PST_OK);
    for (d = PST_KNEE_DESIGN_MC; d <= PST_KNEE_DESIGN_LC; d++) {
        CHECK_RC(pst_knee_design(d, &im), PST_OK);
        CHECK_RC(pst_knee_set_implant(&knee_b, &im), PST_OK);
        for (f = 0; f <= 120; f += 30) {
            pst_real phi = (pst_real)f * PST_DEG, wa[3], q[5];
            CHECK_RC(pst_knee_solve(&knee_b, (pst_real)f, &l, NULL, &st), PST_OK);
            q[0] = st.coords.vv * PST_DEG + 0.02;
            q[1] = st.coords.ie * PST_DEG - 0.03;
            q[2] = st.coords.ap + 0.3;
            q[3] = st.coords.si + 0.1;
            q[4] = st.coords.ml - 0.2;
            wa[0] = cos(phi);
            wa[1] = -sin(phi);
            wa[2] = 0;
            for (c = 0; c < 2; c++) {
                pst_rigid pose;
                pst_knee_contact kc, kp, km;
                pst_real hs[15];
                pst_knee_rotation(phi, q[0], q[1], pose.rotation);
                for (j = 0; j < 3; j++) pose.translation[j] = q[2 + j];
                pst_knee_contact_at(&knee_b, c, phi, wa, &pose, &kc, hs);
                for (k = 0; k < 5; k++) {
                    pst_real qs[5], e = k < 2 ? 1e-6 : 1e-5;
                    int sg;
                    for (sg = 0; sg < 2; sg++) {
                        for (j = 0; j < 5; j++) qs[j] = q[j];
                        qs[k] += sg == 0 ? e : -e;
                        pst_knee_rotation(phi, qs[0], qs[1], pose.rotation);
                        for (j = 0; j < 3; j++) pose.translation[j] = qs[2 + j];
                        pst_knee_contact_at(&knee_b, c, phi, wa, &pose, sg == 0 ? &kp : &km, NULL);
                    }
                    for (j = 0; j < 5; j++) {
                        int a = j < k ? j : k, b = j < k ? k : j;
                        double fd = (kp.grad[j] - km.grad[j]) / (2 * e);
                        CHECK_NEAR(hs[5 * a - a * (a - 1) / 2 + (b - a)], fd, 1e-6 * (fabs(fd) + 1e-2));
                        checked++;
                    }
                }
            }
        }
    }
    CHECK(checked == 2 * 5 * 2 * 25);
#endif
}

static void test_jacobian(void)
{
    static const int designs[3] = {PST_KNEE_DESIGN_ANCHOR, PST_KNEE_DESIGN_MC, PST_KNEE_DESIGN_LC};
    pst_knee_implant m;
    pst_knee_loads l = {200, 2, -1, 20, 0};
    pst_knee_state st;
    int d, f;
    CHECK_RC(pst_knee_anchor(&knee_a), PST_OK);
    for (d = 0; d < 3; d++) {
        CHECK_RC(pst_knee_design(designs[d], &m), PST_OK);
        CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_OK);
        for (f = 0; f <= 90; f += 45) {
            pst_real q[5];
            CHECK_RC(pst_knee_solve(&knee_a, (pst_real)f, &l, NULL, &st), PST_OK);
            q[0] = st.coords.vv * PST_DEG;
            q[1] = st.coords.ie * PST_DEG;
            q[2] = st.coords.ap;
            q[3] = st.coords.si;
            q[4] = st.coords.ml;
            check_jacobian(&knee_a, (pst_real)f * PST_DEG, q);
        }
    }
}

/* MC's sagittal conformity ratio above LC's by 133.2 / 256.6 / 199.0 / 206.5 %
 * at 0 / 30 / 60 / 90 degrees, the coronal one by 83.2 % (Sintini et al. 2018
 * as quoted by the dissertation); MC's sagittal radius varies, LC's does not. */
static void test_design_conformity(void)
{
    static const double above[4] = {133.2, 256.6, 199.0, 206.5};
    pst_knee_implant mc, lc;
    pst_real smc[2], slc[2], cmc[2], clc[2];
    int f, c;
    CHECK_RC(pst_knee_design(PST_KNEE_DESIGN_MC, &mc), PST_OK);
    CHECK_RC(pst_knee_design(PST_KNEE_DESIGN_LC, &lc), PST_OK);
    CHECK(mc.compartment[0].n_arcs > 3 && lc.compartment[0].n_arcs == 1);
    for (f = 0; f < 4; f++) {
        CHECK_RC(pst_knee_conformity(&mc, (pst_real)(30 * f), smc, cmc), PST_OK);
        CHECK_RC(pst_knee_conformity(&lc, (pst_real)(30 * f), slc, clc), PST_OK);
        for (c = 0; c < 2; c++) {
            CHECK_NEAR(100 * (smc[c] / slc[c] - 1), above[f], 0.05);
            CHECK_NEAR(100 * (cmc[c] / clc[c] - 1), 83.2, 0.05);
            CHECK(smc[c] < 1 && cmc[c] < 1); /* the condyle inside its dish */
        }
    }
}

/* Both designs balance at 0-120 degrees under VV, IE and AP loads; LC moves
 * further under the same AP force (lower conformity). Mirror identity. */
static void test_design_balance(void)
{
    static const int designs[2] = {PST_KNEE_DESIGN_MC, PST_KNEE_DESIGN_LC};
    double ap_range[2];
    int d, f, i;
    for (d = 0; d < 2; d++) {
        pst_knee_implant m;
        CHECK_RC(pst_knee_anchor(&knee_a), PST_OK);
        CHECK_RC(pst_knee_design(designs[d], &m), PST_OK);
        CHECK_RC(pst_knee_set_implant(&knee_a, &m), PST_OK);
        knee_b = knee_a;
        CHECK_RC(pst_knee_mirror(&knee_b), PST_OK);
        ap_range[d] = 0;
        for (f = 0; f <= 120; f += 30) {
            double ap[2] = {0, 0};
            for (i = -1; i <= 1; i += 2) {
                pst_knee_loads l = {200, 0, 0, 0, 0};
                pst_knee_state st, sm, ev;
                int j;
                l.vv = (pst_real)(3 * i);
                l.ie = (pst_real)(-2 * i);
                l.ap = (pst_real)(30 * i);
                CHECK_RC(pst_knee_solve(&knee_a, (pst_real)f, &l, NULL, &st), PST_OK);
                CHECK_RC(pst_knee_eval(&knee_a, &st.coords, &l, &ev), PST_OK);
                for (j = 0; j < 2; j++) CHECK_NEAR(ev.residual[j], 0, BAL_M);
                for (j = 2; j < 5; j++) CHECK_NEAR(ev.residual[j], 0, BAL_F);
                CHECK_RC(pst_knee_solve(&knee_b, (pst_real)f, &l, NULL, &sm), PST_OK);
                CHECK_NEAR(sm.coords.vv, st.coords.vv, MIRROR);
                CHECK_NEAR(sm.coords.ie, st.coords.ie, MIRROR);
                CHECK_NEAR(sm.coords.ap, st.coords.ap, MIRROR);
                CHECK_NEAR(sm.coords.ml, st.coords.ml, MIRROR);
                CHECK_NEAR(sm.low_point[0][0], st.low_point[0][0], MIRROR);
                CHECK_NEAR(sm.low_point[0][2], -st.low_point[0][2], MIRROR);
                ap[(i + 1) / 2] = st.coords.ap;
            }
            ap_range[d] += ap[1] - ap[0];
        }
    }
    CHECK(ap_range[1] > 1.5 * ap_range[0]);
}

int main(void)
{
    test_torus_overlap();
    test_arcs();
    test_contact_gradient();
    test_contact_hessian();
    test_jacobian();
    test_design_conformity();
    test_design_balance();
    return check_report("test_knee_designs");
}
