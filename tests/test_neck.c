/* SPDX-License-Identifier: BSD-3-Clause */
/* test_neck.c - the neck_contact effect (src/hip/neck.c): a fibre crossing
 * the neck takes the geodesic (against a brute-force shortest path over the
 * cylinder), its moment arm against central differences of that length, the
 * capsule's torques against central differences of its energy, laxity
 * solves that balance the torque, the zero effect = the base model bit for
 * bit, and the rejected inputs. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "hip/hip.h"
#include "pst.h"

#ifdef PST_REAL_FLOAT
#define TOL_L 2e-3   /* mm */
#define FD_H 2e-2    /* degrees */
#define FD_REL 3e-2
#define TOL_T 1e-4   /* N*m */
#else
#define TOL_L 1e-6
#define FD_H 1e-4
#define FD_REL 1e-5
#define TOL_T 1e-9
#endif
#define PI 3.14159265358979323846

/* 1 when the segment X -> Y enters the cylinder |x_perp| < r about z */
static int cuts(const double X[3], const double Y[3], double r)
{
    double dx = Y[0] - X[0], dy = Y[1] - X[1], dd = dx * dx + dy * dy, t = 0.0, px, py;
    if (dd > 0.0) t = -(X[0] * dx + X[1] * dy) / dd;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    px = X[0] + t * dx;
    py = X[1] + t * dy;
    return px * px + py * py < r * r * (1.0 - 1e-9);
}

/* The shortest path from A to B over the cylinder |x_perp| = r about z,
 * brute force: the two contact points (angle, height) on a grid refined
 * 30 times, the path straight - helix - straight (helix length from the
 * unrolled cylinder). Independent of neck.c's tangent construction. */
static double brute_geodesic(const double A[3], const double B[3], double r)
{
    double best = 1e30, c[4] = {0.0, 0.0, 0.0, 0.0}, span[4] = {PI, PI, 20.0, 20.0};
    double fa = atan2(A[1], A[0]), fb = atan2(B[1], B[0]);
    int it, i, j, k, l;
    c[0] = fa;
    c[1] = fb;
    c[2] = A[2];
    c[3] = B[2];
    for (it = 0; it < 30; it++) {
        double nc[4] = {c[0], c[1], c[2], c[3]};
        for (i = -4; i <= 4; i++)
            for (j = -4; j <= 4; j++)
                for (k = -4; k <= 4; k++)
                    for (l = -4; l <= 4; l++) {
                        double p1 = c[0] + span[0] * i / 4, p2 = c[1] + span[1] * j / 4;
                        double z1 = c[2] + span[2] * k / 4, z2 = c[3] + span[3] * l / 4;
                        double P[3] = {r * cos(p1), r * sin(p1), z1}, Q[3] = {r * cos(p2), r * sin(p2), z2};
                        double dphi = fabs(p2 - p1), len;
                        len = sqrt((P[0] - A[0]) * (P[0] - A[0]) + (P[1] - A[1]) * (P[1] - A[1]) +
                                   (P[2] - A[2]) * (P[2] - A[2])) +
                              sqrt(r * r * dphi * dphi + (z2 - z1) * (z2 - z1)) +
                              sqrt((Q[0] - B[0]) * (Q[0] - B[0]) + (Q[1] - B[1]) * (Q[1] - B[1]) +
                                   (Q[2] - B[2]) * (Q[2] - B[2]));
                        if (len < best && !cuts(A, P, r) && !cuts(Q, B, r)) {
                            best = len;
                            nc[0] = p1;
                            nc[1] = p2;
                            nc[2] = z1;
                            nc[3] = z2;
                        }
                    }
        for (k = 0; k < 4; k++) {
            c[k] = nc[k];
            span[k] *= 0.5;
        }
    }
    return best;
}

static void straight_fibre(pst_fibre *f, const double a[3], const double b[3])
{
    int k;
    memset(f, 0, sizeof *f);
    for (k = 0; k < 3; k++) {
        f->origin[k] = (pst_real)a[k];
        f->insertion[k] = (pst_real)b[k];
    }
    f->slack_length = PST_R(10.0);
    f->strain_length = PST_R(10.0);
    f->stiffness = PST_R(100.0);
    CHECK_RC(pst_fibre_prepare(f, PST_R(0.0)), PST_OK);
}

/* A fibre crossing the neck: the geodesic, and 0 where it clears the neck or
 * the contact leaves the cylinder's ends. */
static void test_geodesic(void)
{
    static const double cases[][7] = {
        /* origin, insertion, radius */
        {12.0, 3.0, 5.0, -9.0, 2.0, 30.0, 6.0},  /* crosses, rising along the neck */
        {15.0, -2.0, 10.0, -8.0, -6.0, 28.0, 5.0},
        {10.0, 1.0, 20.0, -11.0, 0.5, 20.0, 8.0}, /* in a cross-section (dz = 0) */
    };
    pst_neck nk;
    pst_fibre f;
    pst_path_state path;
    pst_real d[3] = {PST_R(0.0), PST_R(0.0), PST_R(1.0)}, b[3], arm[3];
    unsigned c;
    int k;
    memset(&path, 0, sizeof path);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const double *A = cases[c], *B = cases[c] + 3;
        double chord = sqrt((A[0] - B[0]) * (A[0] - B[0]) + (A[1] - B[1]) * (A[1] - B[1]) +
                            (A[2] - B[2]) * (A[2] - B[2]));
        double want = brute_geodesic(A, B, cases[c][6]) - chord;
        pst_real dl;
        straight_fibre(&f, A, B);
        nk.axis[0] = nk.axis[1] = PST_R(0.0);
        nk.axis[2] = PST_R(1.0);
        nk.radius = (pst_real)cases[c][6];
        nk.z0 = PST_R(0.0);
        nk.z1 = PST_R(40.0);
        for (k = 0; k < 3; k++) b[k] = f.insertion[k];
        CHECK_RC(pst_path_core(&f, b, &path), PST_OK);
        dl = pst_neck_fibre(&nk, d, &f, b, path.wrapped, arm);
        CHECK(want > 0.01);
        CHECK_NEAR(dl, want, TOL_L + 1e-6 * want);
        /* the contact must lie between the junction and the insertion plane */
        nk.z0 = (pst_real)(fmax(A[2], B[2]) + 1.0);
        CHECK(pst_neck_fibre(&nk, d, &f, b, path.wrapped, arm) == PST_R(0.0));
        CHECK(arm[0] == PST_R(0.0) && arm[1] == PST_R(0.0) && arm[2] == PST_R(0.0));
        /* a thinner neck the chord clears */
        nk.z0 = PST_R(0.0);
        nk.radius = PST_R(0.5);
        CHECK(pst_neck_fibre(&nk, d, &f, b, path.wrapped, arm) == PST_R(0.0));
    }
}

/* The moment arm: dDelta/dq = e . arm for a rotation of the femur (insertion
 * and axis) about e, against central differences of the extra length. */
static void test_arm_fd(void)
{
    static const double A[3] = {12.0, 3.0, 5.0}, B[3] = {-9.0, 2.0, 30.0};
    static const double axes[3][3] = {{1, 0, 0}, {0.6, 0.8, 0}, {0.3, -0.4, 0.866}};
    pst_neck nk;
    pst_fibre f;
    pst_path_state path;
    int j, k, s;
    memset(&path, 0, sizeof path);
    straight_fibre(&f, A, B);
    nk.axis[0] = nk.axis[1] = PST_R(0.0);
    nk.axis[2] = PST_R(1.0);
    nk.radius = PST_R(6.0);
    nk.z0 = PST_R(0.0);
    nk.z1 = PST_R(40.0);
    for (j = 0; j < 3; j++) {
        double e[3], n = 0.0, dl[2];
        pst_real arm[3], b0[3], d0[3] = {PST_R(0.0), PST_R(0.0), PST_R(1.0)};
        for (k = 0; k < 3; k++) n += axes[j][k] * axes[j][k];
        for (k = 0; k < 3; k++) e[k] = axes[j][k] / sqrt(n);
        for (k = 0; k < 3; k++) b0[k] = f.insertion[k];
        CHECK_RC(pst_path_core(&f, b0, &path), PST_OK);
        CHECK(pst_neck_fibre(&nk, d0, &f, b0, path.wrapped, arm) > PST_R(0.1));
        for (s = 0; s < 2; s++) { /* Rodrigues rotation by +-h about e */
            double h = (s == 0 ? 1.0 : -1.0) * FD_H * PI / 180.0, ch = cos(h), sh = sin(h);
            pst_real b[3], d[3], scratch[3];
            const pst_real *src[2] = {f.insertion, d0};
            pst_real *dst[2] = {b, d};
            int v;
            for (v = 0; v < 2; v++) {
                double x[3], ex, cr[3];
                for (k = 0; k < 3; k++) x[k] = src[v][k];
                ex = e[0] * x[0] + e[1] * x[1] + e[2] * x[2];
                cr[0] = e[1] * x[2] - e[2] * x[1];
                cr[1] = e[2] * x[0] - e[0] * x[2];
                cr[2] = e[0] * x[1] - e[1] * x[0];
                for (k = 0; k < 3; k++) dst[v][k] = (pst_real)(x[k] * ch + cr[k] * sh + e[k] * ex * (1 - ch));
            }
            CHECK_RC(pst_path_core(&f, b, &path), PST_OK);
            dl[s] = pst_neck_fibre(&nk, d, &f, b, path.wrapped, scratch);
        }
        CHECK_NEAR(e[0] * arm[0] + e[1] * arm[1] + e[2] * arm[2],
                   (dl[0] - dl[1]) / (2 * FD_H * PI / 180.0), FD_REL * 20.0);
    }
}

static void nominal_capsule(pst_capsule *cap, pst_side side)
{
    pst_capsule_params p;
    pst_geometry g;
    pst_capsule_params_nominal(&p);
    pst_geometry_nominal(&g);
    CHECK_RC(pst_capsule_init(cap, &p, &g, side), PST_OK);
}

/* The capsule's generalised torques with the neck = -dU/dq, at poses where
 * the neck changes the energy (abduction in flexion, IR at 90 deg). */
static void test_torque_energy_fd(void)
{
    pst_capsule cap;
    pst_effects fx;
    int side, a, f, q, touched = 0, total = 0;
    pst_effects_zero(&fx);
    fx.neck_contact_mm = PST_R(7.9);
    for (side = 0; side < 2; side++) {
        nominal_capsule(&cap, (pst_side)side);
        for (f = 0; f < 4; f++)
            for (a = 0; a < 6; a++) {
                pst_pose p;
                pst_capsule_load l, l0;
                double tq[3];
                p.flexion_deg = (pst_real)(30.0 * f);
                p.adduction_deg = (pst_real)(-30.0 - 6.0 * a);
                p.internal_rotation_deg = (pst_real)(f == 3 ? 20.0 : 0.0);
                CHECK_RC(pst_effects_capsule_load(&cap, &fx, &p, &l), PST_OK);
                CHECK_RC(pst_capsule_load_at(&cap, &p, &l0), PST_OK);
                total++;
                touched += l.energy_J > l0.energy_J;
                CHECK(l.energy_J >= l0.energy_J); /* the neck only lengthens fibres */
                tq[0] = l.flexion_Nm;
                tq[1] = l.adduction_Nm;
                tq[2] = l.internal_rotation_Nm;
                for (q = 0; q < 3; q++) {
                    pst_pose pa = p, pb = p;
                    pst_capsule_load la, lb;
                    pst_real *xa = q == 0 ? &pa.flexion_deg : q == 1 ? &pa.adduction_deg : &pa.internal_rotation_deg;
                    pst_real *xb = q == 0 ? &pb.flexion_deg : q == 1 ? &pb.adduction_deg : &pb.internal_rotation_deg;
                    double fd;
                    *xa = (pst_real)(*xa + FD_H);
                    *xb = (pst_real)(*xb - FD_H);
                    CHECK_RC(pst_effects_capsule_load(&cap, &fx, &pa, &la), PST_OK);
                    CHECK_RC(pst_effects_capsule_load(&cap, &fx, &pb, &lb), PST_OK);
                    fd = -(la.energy_J - lb.energy_J) / (2 * FD_H * PI / 180);
                    CHECK_NEAR(tq[q], fd, FD_REL * (fabs(fd) + 1) + 1e-7);
                }
            }
    }
    printf("  neck 7.9 mm: energy raised at %d of %d poses\n", touched, total);
    CHECK(touched >= total / 4); /* the test must see the neck */
}

/* Laxity solves with the neck balance the applied torque (the solver's slope
 * leaves out the neck arm's own derivative: the root must still be found). */
static void test_laxity_balance(void)
{
    pst_capsule cap;
    pst_effects fx;
    pst_real tq[3] = {PST_R(1.0), PST_R(3.0), PST_R(5.0)}, ang[3], base[3];
    int st[3], st0[3], d, f, i, moved = 0;
    pst_real worst = PST_R(0.0);
    nominal_capsule(&cap, PST_SIDE_RIGHT);
    pst_effects_zero(&fx);
    fx.neck_contact_mm = PST_R(7.9);
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < 4; f++) {
            pst_real flex = (pst_real)(30.0 * f);
            CHECK_RC(pst_effects_laxity_curve(&cap, &fx, (pst_dof)d, flex, tq, 3, ang, st), PST_OK);
            CHECK_RC(pst_laxity_curve(&cap, (pst_dof)d, flex, tq, 3, base, st0), PST_OK);
            for (i = 0; i < 3; i++) {
                pst_pose p;
                pst_capsule_load l;
                pst_real t;
                if (st[i] != PST_OK) continue;
                moved += ang[i] != base[i];
                CHECK_RC(pst_dof_pose((pst_dof)d, flex, ang[i], &p), PST_OK);
                CHECK_RC(pst_effects_capsule_load(&cap, &fx, &p, &l), PST_OK);
                t = (d == PST_DOF_IR || d == PST_DOF_ER) ? l.internal_rotation_Nm : l.adduction_Nm;
                t = (d == PST_DOF_IR || d == PST_DOF_AD) ? -t : t;
                if (PST_M(fabs)(t - tq[i]) > worst) worst = PST_M(fabs)(t - tq[i]);
                CHECK_NEAR(t, tq[i], TOL_T);
            }
        }
    printf("  laxity with the neck: torque balanced to %.2g N*m\n", (double)worst);
    CHECK(moved > 0);
}

/* Zero = the base model exactly; the checks. */
static void test_zero_and_errors(void)
{
    pst_capsule cap;
    pst_effects fx;
    pst_pose p = {PST_R(45.0), PST_R(-40.0), PST_R(10.0)};
    pst_capsule_load l, l0;
    pst_laxity_metrics m, m0;
    pst_real tq = PST_R(5.0), a;
    int st, i;
    nominal_capsule(&cap, PST_SIDE_RIGHT);
    pst_effects_zero(&fx);
    CHECK(fx.neck_contact_mm == PST_R(0.0));
    CHECK_RC(pst_effects_capsule_load(&cap, &fx, &p, &l), PST_OK);
    CHECK_RC(pst_capsule_load_at(&cap, &p, &l0), PST_OK);
    CHECK(memcmp(&l, &l0, sizeof l) == 0);
    CHECK_RC(pst_effects_capsule_load(&cap, NULL, &p, &l), PST_OK);
    CHECK(memcmp(&l, &l0, sizeof l) == 0);
    CHECK_RC(pst_effects_metrics_eval(&cap, &fx, &m), PST_OK);
    CHECK_RC(pst_laxity_metrics_eval(&cap, &m0), PST_OK);
    for (i = 0; i < PST_METRIC_COUNT; i++) CHECK_NEAR(m.angle_deg[i], m0.angle_deg[i], KERNEL_TOL_DEG);
    CHECK(strcmp(pst_effect_name(PST_EFFECT_NECK_CONTACT), "neck_contact") == 0);
    CHECK(strcmp(pst_effect_unit(PST_EFFECT_NECK_CONTACT), "mm") == 0);
    /* a cylinder that swallows an insertion (the nominal's nearest is 8.0 mm from the axis) */
    fx.neck_contact_mm = PST_R(9.0);
    CHECK_RC(pst_effects_capsule_load(&cap, &fx, &p, &l), PST_E_INSIDE);
    CHECK_RC(pst_effects_laxity_curve(&cap, &fx, PST_DOF_AB, PST_R(0.0), &tq, 1, &a, &st), PST_E_INSIDE);
    fx.neck_contact_mm = PST_R(-0.5);
    CHECK_RC(pst_effects_check(&fx), PST_E_RANGE);
    fx.neck_contact_mm = PST_EFFECT_NECK_MAX + PST_R(1.0);
    CHECK_RC(pst_effects_check(&fx), PST_E_RANGE);
    fx.neck_contact_mm = (pst_real)NAN;
    CHECK_RC(pst_effects_check(&fx), PST_E_NONFINITE);
    CHECK_RC(pst_effects_capsule_load(&cap, &fx, &p, &l), PST_E_NONFINITE);
    CHECK_RC(pst_effects_capsule_load(NULL, &fx, &p, &l), PST_E_NULL);
}

int main(void)
{
    test_geodesic();
    test_arm_fd();
    test_torque_energy_fd();
    test_laxity_balance();
    test_zero_and_errors();
    return check_report("test_neck");
}
