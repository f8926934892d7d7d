/* SPDX-License-Identifier: BSD-3-Clause */
/* eval.c - the knee at one pose: ligament bundles (pst_bundle_eval), the
 * elastic-foundation contact of each compartment, the external loads, and
 * their generalised load on the five free coordinates. */
#include <string.h>

#include "knee/knee.h"

/* Unit vector of u (length out) and its derivative along du; a zero u gives
 * the fallback direction and no derivative. */
static pst_real knee_unit(const pst_real u[3], const pst_real fallback[3], pst_real m[3])
{
    pst_real n = pst_norm3(u);
    int i;
    for (i = 0; i < 3; i++) m[i] = n > PST_R(0.0) ? u[i] / n : fallback[i];
    return n;
}

static void knee_unit_d(const pst_real m[3], pst_real n, const pst_real du[3], pst_real dm[3])
{
    pst_real k = pst_dot3(m, du);
    int i;
    for (i = 0; i < 3; i++) dm[i] = n > PST_R(0.0) ? (du[i] - k * m[i]) / n : PST_R(0.0);
}

/* dd/dq_j for the contact geometry of pst_knee_contact_at (knee.h). */
static void knee_contact_grad(const pst_rigid *pose, const pst_real wa[3], const pst_real axis[3], const pst_real x[3],
                              const pst_real w[3],
                              const pst_real mf[3], pst_real sf, const pst_real mt[3], pst_real st,
                              const pst_real vhat[3], pst_real a, pst_real b, pst_real grad[5])
{
    const pst_real z[3] = {pose->rotation[2], pose->rotation[5], pose->rotation[8]};
    const pst_real wr[3] = {pose->rotation[1], pose->rotation[4], pose->rotation[7]};
    pst_real r[3], zw = pst_dot3(z, w);
    int i, j;
    for (i = 0; i < 3; i++) r[i] = x[i] - pose->translation[i];
    for (j = 0; j < 5; j++) {
        pst_real vel[3] = {0, 0, 0}, dz[3] = {0, 0, 0}, du[3], dmf[3], dmt[3], k;
        if (j < 2) {
            pst_cross3(j == 0 ? wa : wr, r, vel);
            pst_cross3(j == 0 ? wa : wr, z, dz);
        } else {
            vel[j - 2] = PST_R(1.0);
        }
        k = pst_dot3(axis, vel);
        for (i = 0; i < 3; i++) du[i] = vel[i] - axis[i] * k;
        knee_unit_d(mf, sf, du, dmf);
        k = pst_dot3(dz, w) + pst_dot3(z, vel);
        for (i = 0; i < 3; i++) du[i] = vel[i] - dz[i] * zw - z[i] * k;
        knee_unit_d(mt, st, du, dmt);
        for (i = 0; i < 3; i++) du[i] = vel[i] + a * dmf[i] - b * dmt[i];
        grad[j] = pst_dot3(vhat, du);
    }
}

void pst_knee_contact_at(const pst_knee *knee, int c, pst_real phi, const pst_real wa[3], const pst_rigid *pose,
                         pst_knee_contact *out)
{
    const pst_knee_compartment *m = &knee->implant.compartment[c];
    const pst_real yt[3] = {pose->rotation[1], pose->rotation[4], pose->rotation[7]};
    pst_knee_surface s;
    pst_real x[3], w[3], u[3], mf[3], mt[3], v[3], sf, st, len, a, b, zw;
    int j;
    pst_knee_surface_at(knee, c, phi, &s);
    a = s.rs - s.rc;
    b = s.ri - s.ric;
    pst_mat_vec(pose->rotation, m->insert_centre, x);
    for (j = 0; j < 3; j++) { x[j] += pose->translation[j]; w[j] = x[j] - s.centre[j]; }
    zw = pst_dot3(w, s.axis);
    for (j = 0; j < 3; j++) u[j] = w[j] - s.axis[j] * zw;
    sf = knee_unit(u, yt, mf);
    zw = w[0] * pose->rotation[2] + w[1] * pose->rotation[5] + w[2] * pose->rotation[8];
    for (j = 0; j < 3; j++) u[j] = w[j] - pose->rotation[3 * j + 2] * zw;
    st = knee_unit(u, yt, mt);
    for (j = 0; j < 3; j++) v[j] = w[j] + a * mf[j] - b * mt[j];
    len = knee_unit(v, yt, out->normal);
    out->d = len - (s.ric - s.rc);
    /* the dish is the part of the insert below its centre: contact only with
     * the dish centre above the condyle's along the tibial axis */
    if (pst_dot3(w, yt) <= PST_R(0.0)) out->d = -PST_M(fabs)(out->d) - PST_R(1.0);
    out->force = out->slope = PST_R(0.0);
    if (out->d > PST_R(0.0)) {
        out->force = s.foundation * out->d * out->d;
        out->slope = PST_R(2.0) * s.foundation * out->d;
    }
    for (j = 0; j < 3; j++) out->femur_coronal[j] = s.centre[j] - a * mf[j];
    out->rc = s.rc;
    knee_contact_grad(pose, wa, s.axis, x, w, mf, sf, mt, st, out->normal, a, b, out->grad);
}

/* A femoral-frame point in the tibial frame. */
static void knee_to_tibia(const pst_rigid *pose, const pst_real p[3], pst_real out[3])
{
    pst_real d[3], rt[9];
    int i, j;
    for (j = 0; j < 3; j++) d[j] = p[j] - pose->translation[j];
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) rt[3 * i + j] = pose->rotation[3 * j + i];
    pst_mat_vec(rt, d, out);
}

/* Contact of compartment c: its generalised load -F dd/dq added to res;
 * force, centre, low point and overlap into st. */
static void knee_contact_eval(const pst_knee *knee, int c, pst_real phi, const pst_real wa[3],
                              const pst_rigid *pose, pst_real res[5], pst_knee_state *st)
{
    pst_knee_contact k;
    int j;
    pst_knee_contact_at(knee, c, phi, wa, pose, &k);
    for (j = 0; j < 5; j++) res[j] -= k.force * k.grad[j];
    if (st != NULL) {
        pst_real p[3];
        for (j = 0; j < 3; j++) p[j] = k.femur_coronal[j] - (k.rc - PST_R(0.5) * k.d) * k.normal[j];
        knee_to_tibia(pose, p, st->contact_centre[c]);
        for (j = 0; j < 3; j++) p[j] = k.femur_coronal[j] - k.rc * k.normal[j];
        knee_to_tibia(pose, p, st->low_point[c]);
        st->contact_force[c] = k.force;
        st->overlap[c] = k.d;
    }
}

/* External loads as a force at the tibial origin and a pure moment (femoral frame). */
static void knee_load_eval(const pst_real rot[9], pst_real phi, const pst_knee_iload *l, pst_real force[3],
                      pst_real moment[3])
{
    const pst_real floating[3] = {PST_M(cos)(phi), -PST_M(sin)(phi), PST_R(0.0)}; /* Rz(-phi) x */
    int j;
    for (j = 0; j < 3; j++) {
        /* tibial axes are the columns of rot */
        force[j] = l->compression * rot[3 * j + 1] + l->ap * rot[3 * j] + l->ml * rot[3 * j + 2];
        moment[j] = l->vv * floating[j] + l->ie * rot[3 * j + 1];
    }
}

static void knee_structure_sums(const pst_knee *knee, pst_knee_state *st)
{
    unsigned i;
    for (i = 0; i < (unsigned)PST_KNEE_STRUCTURES; i++) st->structure_force[i] = PST_R(0.0);
    for (i = 0; i < knee->n_bundles; i++) {
        int g = knee->bundle[i].structure;
        if (g >= 0 && g < PST_KNEE_STRUCTURES) st->structure_force[g] += st->tension[i];
    }
}

/* Every bundle: a straight path from its tibial point x = R x_T + t to its
 * femoral point, strain = L / L0 - 1, the core's law (tension and slope). */
static int knee_bundles(const pst_knee *knee, const pst_knee_axes *ax, const pst_rigid *pose, pst_knee_sums *s,
                        int jac, pst_real *tension)
{
    unsigned i;
    for (i = 0; i < knee->n_bundles; i++) { /* bound: n_bundles <= PST_KNEE_MAX_BUNDLES */
        const pst_knee_bundle *b = &knee->bundle[i];
        pst_real r[3], u[3], len, t, sl, inv;
        int j;
        pst_mat_vec(pose->rotation, b->tibia, r);
        for (j = 0; j < 3; j++) u[j] = b->femur[j] - r[j] - pose->translation[j];
        len = pst_dot3(u, u);
        if (!(len > PST_R(0.0))) return PST_E_GEOMETRY;
        len = PST_M(sqrt)(len);
        pst_law_tension_slope(b->stiffness, (len - b->slack_length) / b->slack_length, &t, &sl);
        if (tension != NULL) tension[i] = t;
        if (!(t > PST_R(0.0)) && PST_KNEE_FIXED_WORK == 0) continue; /* fixed work: slack ones add zeros */
        inv = PST_R(1.0) / len;
        for (j = 0; j < 3; j++) u[j] *= inv;
        pst_knee_sums_add(s, ax, u, len, r, t, sl / b->slack_length, jac);
    }
    return PST_OK;
}

int pst_knee_evaluate(const pst_knee *knee, pst_real phi, const pst_real q[PST_KNEE_DOF],
                      const pst_knee_iload *load, pst_real res[PST_KNEE_DOF], pst_knee_sums *sums, int jac,
                      pst_knee_state *st)
{
    pst_rigid pose;
    pst_knee_axes ax;
    pst_real f[3], m[3];
    int c, j, rc;
    PST_ASSERT(knee->n_bundles <= (unsigned)PST_KNEE_MAX_BUNDLES && knee->foundation[0][0] > PST_R(0.0));
    pst_knee_rotation(phi, q[0], q[1], pose.rotation);
    for (j = 0; j < 3; j++) {
        pose.translation[j] = q[2 + j];
        ax.w[1][j] = pose.rotation[3 * j + 1];
    }
    ax.w[0][0] = PST_M(cos)(phi);
    ax.w[0][1] = -PST_M(sin)(phi);
    ax.w[0][2] = PST_R(0.0);
    memset(sums, 0, sizeof *sums);
    if ((rc = knee_bundles(knee, &ax, &pose, sums, jac, st != NULL ? st->tension : NULL)) != PST_OK)
        return rc;
    /* the loads' force acts at the tibial origin t; rotations are about axes
     * through t, so the bundles' moment is taken about t */
    knee_load_eval(pose.rotation, phi, load, f, m);
    for (j = 0; j < 3; j++) {
        m[j] += sums->moment[j];
        res[2 + j] = f[j] + sums->force[j];
    }
    res[0] = pst_dot3(ax.w[0], m);
    res[1] = pst_dot3(ax.w[1], m);
    for (c = 0; c < 2; c++) knee_contact_eval(knee, c, phi, ax.w[0], &pose, res, st);
    for (j = 0; j < PST_KNEE_DOF; j++)
        if (!pst_is_finite(res[j])) return PST_E_NUMERIC;
    if (st != NULL) knee_structure_sums(knee, st);
    return PST_OK;
}

int pst_knee_residual(const pst_knee *knee, pst_real phi, const pst_real q[PST_KNEE_DOF],
                      const pst_knee_iload *load, pst_real res[PST_KNEE_DOF], pst_knee_state *st)
{
    pst_knee_sums sums;
    return pst_knee_evaluate(knee, phi, q, load, res, &sums, 0, st);
}
