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

/* The contact geometry of pst_knee_contact_at (knee.h) at one pose, and the
 * first derivatives along coordinate j: x (dish centre) moves by vel, the
 * tibial z axis by dz, the projections u_F = P_F w, u_T = w - z (z . w) by
 * uf, ut, their unit vectors by dmf, dmt, and v = w + a m_F - b m_T by dv. */
typedef struct knee_cgeom {
    pst_real r[3], z[3], wr[3], w[3], axis[3], mf[3], mt[3], vhat[3];
    pst_real sf, st, len, a, b, zw;
    const pst_real *wa;
} knee_cgeom;

typedef struct knee_cd1 {
    pst_real vel[3], dz[3], uf[3], ut[3], dmf[3], dmt[3], dv[3];
} knee_cd1;

static void knee_contact_d1(const knee_cgeom *g, int j, knee_cd1 *o)
{
    pst_real k;
    int i;
    for (i = 0; i < 3; i++) o->vel[i] = o->dz[i] = PST_R(0.0);
    if (j < 2) {
        pst_cross3(j == 0 ? g->wa : g->wr, g->r, o->vel);
        pst_cross3(j == 0 ? g->wa : g->wr, g->z, o->dz);
    } else {
        o->vel[j - 2] = PST_R(1.0);
    }
    k = pst_dot3(g->axis, o->vel);
    for (i = 0; i < 3; i++) o->uf[i] = o->vel[i] - g->axis[i] * k;
    knee_unit_d(g->mf, g->sf, o->uf, o->dmf);
    k = pst_dot3(o->dz, g->w) + pst_dot3(g->z, o->vel);
    for (i = 0; i < 3; i++) o->ut[i] = o->vel[i] - o->dz[i] * g->zw - g->z[i] * k;
    knee_unit_d(g->mt, g->st, o->ut, o->dmt);
    for (i = 0; i < 3; i++) o->dv[i] = o->vel[i] + g->a * o->dmf[i] - g->b * o->dmt[i];
}

/* d2y/dq_j dq_k of a tibia-fixed direction y = R y_T (zero for a
 * translation): omega_j x (omega_k x y), the floating axis first in the
 * mixed one (d omega_r / da = omega_a x omega_r makes both orders equal). */
static void knee_second(const knee_cgeom *g, int j, int k, const pst_real y[3], pst_real out[3])
{
    pst_real t[3];
    if (j >= 2 || k >= 2) {
        out[0] = out[1] = out[2] = PST_R(0.0);
        return;
    }
    pst_cross3(j == 0 && k == 0 ? g->wa : g->wr, y, t);
    pst_cross3(j == 1 && k == 1 ? g->wr : g->wa, t, out);
}

/* Second derivative of a unit vector m = u / s along (j, k): u_jk, u_j, u_k
 * the derivatives of u, dm_j, dm_k those of m. */
static void knee_unit_dd(const pst_real m[3], pst_real s, const pst_real ujk[3], const pst_real uj[3],
                         const pst_real uk[3], const pst_real dmj[3], const pst_real dmk[3], pst_real out[3])
{
    pst_real a = pst_dot3(m, ujk) + pst_dot3(dmk, uj), bj = pst_dot3(m, uj), bk = pst_dot3(m, uk);
    int i;
    for (i = 0; i < 3; i++)
        out[i] = s > PST_R(0.0) ? (ujk[i] - m[i] * a - dmk[i] * bj - dmj[i] * bk) / s : PST_R(0.0);
}

/* The Hessian of the overlap, d2d/dq_j dq_k (upper triangle by rows):
 * d = |v| - const, so (dv_j . dv_k - (vhat . dv_j)(vhat . dv_k)) / |v| +
 * vhat . d2v_jk, d2v = d2x + a d2m_F - b d2m_T. */
static void knee_contact_hess(const knee_cgeom *g, pst_real hess[15])
{
    knee_cd1 d[2]; /* j's and k's first derivatives, k's recomputed: 5 stored would cost 250 B of M4F stack */
    int j, k, i, n;
    for (j = 0, n = 0; j < 5; j++)
        for (k = j; k < 5; k++, n++) { /* bound: 15 pairs */
            pst_real xjk[3], zjk[3], u[3], dm[3], d2v[3], cj, ck, h;
            if (k == j) {
                knee_contact_d1(g, j, &d[0]);
                d[1] = d[0];
            } else {
                knee_contact_d1(g, k, &d[1]);
            }
            knee_second(g, j, k, g->r, xjk);
            knee_second(g, j, k, g->z, zjk);
            for (i = 0; i < 3; i++) u[i] = xjk[i] - g->axis[i] * pst_dot3(g->axis, xjk);
            knee_unit_dd(g->mf, g->sf, u, d[0].uf, d[1].uf, d[0].dmf, d[1].dmf, dm);
            for (i = 0; i < 3; i++) d2v[i] = xjk[i] + g->a * dm[i];
            cj = pst_dot3(d[0].dz, g->w) + pst_dot3(g->z, d[0].vel);
            ck = pst_dot3(d[1].dz, g->w) + pst_dot3(g->z, d[1].vel);
            h = pst_dot3(zjk, g->w) + pst_dot3(d[0].dz, d[1].vel) + pst_dot3(d[1].dz, d[0].vel) + pst_dot3(g->z, xjk);
            for (i = 0; i < 3; i++)
                u[i] = xjk[i] - zjk[i] * g->zw - d[0].dz[i] * ck - d[1].dz[i] * cj - g->z[i] * h;
            knee_unit_dd(g->mt, g->st, u, d[0].ut, d[1].ut, d[0].dmt, d[1].dmt, dm);
            for (i = 0; i < 3; i++) d2v[i] -= g->b * dm[i];
            h = pst_dot3(g->vhat, d2v);
            if (g->len > PST_R(0.0))
                h += (pst_dot3(d[0].dv, d[1].dv) - pst_dot3(g->vhat, d[0].dv) * pst_dot3(g->vhat, d[1].dv)) / g->len;
            hess[n] = h;
        }
}

void pst_knee_contact_at(const pst_knee *knee, int c, pst_real phi, const pst_real wa[3], const pst_rigid *pose,
                         pst_knee_contact *out, pst_real hess[15])
{
    const pst_knee_compartment *m = &knee->implant.compartment[c];
    pst_knee_surface s;
    knee_cgeom g;
    pst_real x[3], u[3], v[3];
    int j;
    pst_knee_surface_at(knee, c, phi, &s);
    g.wa = wa;
    g.a = s.rs - s.rc;
    g.b = s.ri - s.ric;
    for (j = 0; j < 3; j++) {
        g.axis[j] = s.axis[j];
        g.z[j] = pose->rotation[3 * j + 2];
        g.wr[j] = pose->rotation[3 * j + 1];
    }
    pst_mat_vec(pose->rotation, m->insert_centre, g.r);
    for (j = 0; j < 3; j++) { x[j] = g.r[j] + pose->translation[j]; g.w[j] = x[j] - s.centre[j]; }
    g.zw = pst_dot3(g.w, s.axis);
    for (j = 0; j < 3; j++) u[j] = g.w[j] - s.axis[j] * g.zw;
    g.sf = knee_unit(u, g.wr, g.mf);
    g.zw = pst_dot3(g.w, g.z);
    for (j = 0; j < 3; j++) u[j] = g.w[j] - g.z[j] * g.zw;
    g.st = knee_unit(u, g.wr, g.mt);
    for (j = 0; j < 3; j++) v[j] = g.w[j] + g.a * g.mf[j] - g.b * g.mt[j];
    g.len = knee_unit(v, g.wr, g.vhat);
    for (j = 0; j < 3; j++) out->normal[j] = g.vhat[j];
    out->d = g.len - (s.ric - s.rc);
    /* the dish is the part of the insert below its centre: contact only with
     * the dish centre above the condyle's along the tibial axis */
    if (pst_dot3(g.w, g.wr) <= PST_R(0.0)) out->d = -PST_M(fabs)(out->d) - PST_R(1.0);
    out->force = out->slope = PST_R(0.0);
    out->foundation = s.foundation;
    if (out->d > PST_R(0.0)) {
        out->force = s.foundation * out->d * out->d;
        out->slope = PST_R(2.0) * s.foundation * out->d;
    }
    for (j = 0; j < 3; j++) out->femur_coronal[j] = s.centre[j] - g.a * g.mf[j];
    out->rc = s.rc;
    for (j = 0; j < 5; j++) {
        knee_cd1 d1;
        knee_contact_d1(&g, j, &d1);
        out->grad[j] = pst_dot3(g.vhat, d1.dv);
    }
    if (hess != NULL) knee_contact_hess(&g, hess);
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
    pst_knee_contact_at(knee, c, phi, wa, pose, &k, NULL);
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
        s->taut++;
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
