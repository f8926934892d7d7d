/* SPDX-License-Identifier: BSD-3-Clause */
/* sensitivity.c - how a balanced pose moves when the model changes, without
 * solving again: at a balance R(q, p) = 0 the implicit function theorem
 * gives dq/dp = -(dR/dq)^-1 dR/dp, with the analytic equilibrium Jacobian
 * dR/dq (jacobian.c) at the pose; a bundle's change of tension dT moves R by
 * dT times the bundle's generalised direction. In the caller's units (those
 * of pst_knee_state: residual vv, ie N*m, ap, si, ml N; coordinates vv, ie
 * deg, ap, si, ml mm). */
#include <string.h>

#include "core/lu.h"
#include "knee/knee.h"

/* Internal q of public coordinates (solve.c's mapping), and the row scale
 * from the public residual to the internal one (N*m -> N*mm, side applied). */
static void knee_sens_internal(int side, const pst_knee_coords *c, pst_real q[5], pst_real rs[5])
{
    pst_real s = (pst_real)side;
    q[0] = s * c->vv * PST_DEG;
    q[1] = s * c->ie * PST_DEG;
    q[2] = c->ap;
    q[3] = c->si;
    q[4] = s * c->ml;
    rs[0] = rs[1] = s * PST_R(1000.0);
    rs[2] = rs[3] = PST_R(1.0);
    rs[4] = s;
}

int pst_knee_balance_adjoint(const pst_knee *knee, const pst_knee_coords *at, const pst_knee_loads *loads,
                             int coord, pst_real y[5])
{
    pst_knee_iload il;
    pst_real q[5], rs[5], jac[25], e[5], t;
    const pst_real s = (pst_real)knee->side;
    const pst_real qs[5] = {s * PST_DEG, s * PST_DEG, PST_R(1.0), PST_R(1.0), s}; /* d q_int / d coord */
    int i, j;
    if (coord < 0 || coord > 4) return PST_E_ARG;
    knee_sens_internal(knee->side, at, q, rs);
    il.compression = loads->compression;
    il.vv = s * loads->vv * PST_R(1000.0);
    il.ie = s * loads->ie * PST_R(1000.0);
    il.ap = loads->ap;
    il.ml = s * loads->ml;
    pst_knee_jacobian(knee, at->flexion * PST_DEG, q, &il, jac);
    for (i = 0; i < 5; i++) {
        for (j = i + 1; j < 5; j++) { /* transposed in place */
            t = jac[5 * i + j];
            jac[5 * i + j] = jac[5 * j + i];
            jac[5 * j + i] = t;
        }
        e[i] = i == coord ? PST_R(1.0) / qs[i] : PST_R(0.0);
    }
    /* d coord = e^T dq_int = -e^T J^-1 diag(rs) dR_pub: y = -diag(rs) J^-T e */
    if (pst_lu_solve(jac, 5, 5, e, 1) != 0) return PST_E_NUMERIC;
    for (i = 0; i < 5; i++) {
        y[i] = -rs[i] * e[i];
        if (!pst_is_finite(y[i])) return PST_E_NUMERIC;
    }
    return PST_OK;
}

void pst_knee_pose_frame_at(const pst_knee *knee, const pst_knee_coords *at, pst_knee_pose_frame *f)
{
    pst_real phi = at->flexion * PST_DEG;
    knee_sens_internal(knee->side, at, f->q, f->rs);
    pst_knee_rotation(phi, f->q[0], f->q[1], f->rot);
    f->wa[0] = PST_M(cos)(phi);
    f->wa[1] = -PST_M(sin)(phi);
    f->wa[2] = PST_R(0.0);
}

int pst_knee_bundle_direction(const pst_knee *knee, const pst_knee_pose_frame *f, unsigned i, pst_real g[5],
                              pst_real *len, const pst_real *y, pst_real *ydg)
{
    const pst_knee_bundle *b;
    const pst_real *rot = f->rot;
    pst_real r[3], u[3], m[3], n;
    int j;
    if (i >= knee->n_bundles) return PST_E_ARG;
    b = &knee->bundle[i];
    pst_mat_vec(rot, b->tibia, r); /* the tibial point about the tibial origin */
    for (j = 0; j < 3; j++) u[j] = b->femur[j] - r[j] - f->q[2 + j];
    n = pst_norm3(u);
    if (!(n > PST_R(0.0))) return PST_E_GEOMETRY;
    for (j = 0; j < 3; j++) u[j] /= n;
    pst_cross3(r, u, m);
    g[0] = pst_dot3(f->wa, m) / f->rs[0];
    g[1] = (rot[1] * m[0] + rot[4] * m[1] + rot[7] * m[2]) / f->rs[1];
    for (j = 0; j < 3; j++) g[2 + j] = u[j] / f->rs[2 + j];
    if (y != NULL) {
        /* g is linear in u, y . g(v) = v . a with a = y0 / rs0 wa x r + y1 / rs1 c1 x r + y_2+k / rs_2+k
         * (c1 the rotation's second column), and d u / d femur_k = (e_k - u_k u) / n */
        const pst_real c1[3] = {rot[1], rot[4], rot[7]};
        pst_real p[3], q[3], yg = PST_R(0.0);
        pst_cross3(f->wa, r, p);
        pst_cross3(c1, r, q);
        for (j = 0; j < 5; j++) yg += y[j] * g[j];
        for (j = 0; j < 3; j++)
            ydg[j] = (y[0] / f->rs[0] * p[j] + y[1] / f->rs[1] * q[j] + y[2 + j] / f->rs[2 + j] - u[j] * yg) / n;
    }
    *len = n;
    return PST_OK;
}
