/* SPDX-License-Identifier: BSD-3-Clause */
/* jacobian.c - the analytic Jacobian of the knee's generalised load
 * (pst_knee_residual) with respect to q = (a, r, tx, ty, tz).
 *
 * Every ligament bundle and every loaded compartment is a tension element
 * between a femoral point p and a tibial point x = R x_T + t: tension T(L)
 * along u = (p - x) / L (a compartment pulls its dish centre towards its
 * condyle centre with T = foundation d^2, L = |x - p|, d = L - (R_i - R_f)).
 * With v_j = dx/dq_j (omega_j x (x - t) for the rotations, e_j for the
 * translations), its generalised load is Q_j = T u.v_j and
 *   dQ_j/dq_k = -T'(u.v_j)(u.v_k) - (T/L)(v_j.v_k - (u.v_j)(u.v_k)) + T u.dv_j/dq_k,
 *   dv_a/dq_k = omega_a x (omega_k x (x - t)),
 *   dv_r/dq_k = (domega_r/dq_k) x (x - t) + omega_r x (omega_k x (x - t)),
 * omega_a = Rz(-phi) e_x (constant), omega_r = R e_y, domega_r/da = omega_a x omega_r,
 * and no second derivative for a translation. The external force turns with
 * the tibia (dF/dq_k = omega_k x F for the rotations); its pure moments give
 * constant Q. Summed over the elements, with alpha = T/L - T', beta = -T/L:
 *   J = sum alpha g g^T + sum beta V^T V + geometric terms,
 * V^T V: the identity on the translations, (omega_j x r)_i between rotation
 * j and translation i, (omega_j.omega_k)(r.r) - (omega_j.r)(omega_k.r) between
 * rotations; the geometric term T u.(omega_j x (omega_k x r)) =
 * T ((u.omega_k)(r.omega_j) - (u.r)(omega_j.omega_k)). So the elements only
 * add to sums (pst_knee_sums: sum alpha g g^T, sum beta, sum beta r,
 * sum beta r r^T, sum T u r^T, sum T r x u) in the same pass over the bundles
 * as the residual (eval.c), and the 5 x 5 matrix is formed once here. A
 * toroidal compartment adds -F' g g^T - F d2d/dq dq from the closed-form
 * Hessian of its overlap (pst_knee_contact_at, knee_contacts). */
#include <string.h>

#include "knee/knee.h"

/* A toroidal compartment's contact block: its generalised load is -F g
 * (g = dd/dq), so d/dq_k = -F' g g^T - F d2d/dq dq (pst_knee_contact_at's
 * closed-form Hessian of the overlap). */
static void knee_contact_torus(const pst_knee *knee, int c, pst_real phi, const pst_real wa[3],
                               const pst_rigid *pose, pst_real jac[25])
{
    pst_knee_contact k;
    pst_real h[15];
    int i, j, n;
    pst_knee_contact_at(knee, c, phi, wa, pose, &k, h);
    if (!(k.force > PST_R(0.0)) && PST_KNEE_FIXED_WORK == 0) return; /* lifted off (fixed work: adds zeros) */
    for (i = 0, n = 0; i < 5; i++)
        for (j = i; j < 5; j++, n++) {
            pst_real e = -k.slope * k.grad[i] * k.grad[j] - k.force * h[n];
            jac[5 * i + j] += e;
            if (j != i) jac[5 * j + i] += e;
        }
}

/* A spherical compartment is a tension element between the condyle and dish
 * centres (closed form, into the sums); a toroidal one is added straight
 * into jac (knee_contact_torus). */
static void knee_contacts(const pst_knee *knee, const pst_knee_axes *ax, pst_real phi, const pst_rigid *pose,
                          pst_knee_sums *sums, pst_real jac[25])
{
    int c, i;
    for (c = 0; c < 2; c++) {
        const pst_knee_compartment *m = &knee->implant.compartment[c];
        pst_knee_surface s;
        pst_real r[3], u[3], dist, d;
        pst_knee_surface_at(knee, c, phi, &s);
        if (s.rs != s.rc || s.ri != s.ric) {
            knee_contact_torus(knee, c, phi, ax->w[0], pose, jac);
            continue;
        }
        pst_mat_vec(pose->rotation, m->insert_centre, r);
        for (i = 0; i < 3; i++) u[i] = s.centre[i] - r[i] - pose->translation[i];
        dist = pst_norm3(u);
        d = dist + s.rs - s.ri;
        /* loaded, and the dish centre above the condyle's along the tibial axis */
        if (!(d > PST_R(0.0)) ||
            !(-(u[0] * pose->rotation[1] + u[1] * pose->rotation[4] + u[2] * pose->rotation[7]) > PST_R(0.0)))
            d = PST_R(0.0); /* not loaded (fixed work: added as zero) */
        if (dist > PST_R(0.0) && (d > PST_R(0.0) || PST_KNEE_FIXED_WORK != 0)) {
            for (i = 0; i < 3; i++) u[i] /= dist;
            pst_knee_sums_add(sums, ax, u, dist, r, s.foundation * d * d, PST_R(2.0) * s.foundation * d, 1);
        }
    }
}

/* The 5 x 5 matrix from the sums (the closed form above). */
static void knee_assemble(const pst_knee_axes *ax, const pst_knee_sums *s, pst_real jac[25])
{
    const pst_real *b = s->brr;
    const pst_real brr[9] = {b[0], b[1], b[2], b[1], b[3], b[4], b[2], b[4], b[5]};
    pst_real trr = b[0] + b[3] + b[5], tur = s->ur[0] + s->ur[4] + s->ur[8], v[3], dwr[3];
    int i, j, k, n;
    for (j = 0, n = 0; j < 5; j++)
        for (k = j; k < 5; k++, n++) {
            jac[5 * j + k] += s->gg[n];
            if (k != j) jac[5 * k + j] += s->gg[n];
        }
    for (i = 0; i < 3; i++) jac[5 * (2 + i) + 2 + i] += s->beta;
    for (j = 0; j < 2; j++) {
        pst_cross3(ax->w[j], s->br, v);
        for (i = 0; i < 3; i++) {
            jac[5 * j + 2 + i] += v[i];
            jac[5 * (2 + i) + j] += v[i];
        }
    }
    for (j = 0; j < 2; j++)
        for (k = 0; k < 2; k++) {
            pst_real wjk = pst_dot3(ax->w[j], ax->w[k]), bw[3], uw[3];
            pst_mat_vec(brr, ax->w[k], bw);
            pst_mat_vec(s->ur, ax->w[j], uw); /* sum T u (r . omega_j) */
            jac[5 * j + k] += wjk * trr - pst_dot3(ax->w[j], bw) + pst_dot3(ax->w[k], uw) - tur * wjk;
        }
    pst_cross3(ax->w[0], ax->w[1], dwr); /* d omega_r / da */
    jac[5] += pst_dot3(dwr, s->moment);
}

void pst_knee_jacobian_finish(const pst_knee *knee, pst_real phi, const pst_real q[PST_KNEE_DOF],
                              const pst_knee_iload *load, pst_knee_sums *sums, pst_real jac[25])
{
    pst_rigid pose;
    pst_knee_axes ax;
    pst_real f[3], wf[3];
    int i, k;
    pst_knee_rotation(phi, q[0], q[1], pose.rotation);
    for (i = 0; i < 3; i++) {
        pose.translation[i] = q[2 + i];
        ax.w[1][i] = pose.rotation[3 * i + 1];
    }
    ax.w[0][0] = PST_M(cos)(phi);
    ax.w[0][1] = -PST_M(sin)(phi);
    ax.w[0][2] = PST_R(0.0);
    for (i = 0; i < 25; i++) jac[i] = PST_R(0.0);
    knee_contacts(knee, &ax, phi, &pose, sums, jac);
    knee_assemble(&ax, sums, jac);
    for (i = 0; i < 3; i++) /* the external force, turning with the tibia */
        f[i] = load->compression * pose.rotation[3 * i + 1] + load->ap * pose.rotation[3 * i] +
               load->ml * pose.rotation[3 * i + 2];
    for (k = 0; k < 2; k++) {
        pst_cross3(ax.w[k], f, wf);
        for (i = 0; i < 3; i++) jac[5 * (2 + i) + k] += wf[i];
    }
}

void pst_knee_jacobian(const pst_knee *knee, pst_real phi, const pst_real q[PST_KNEE_DOF],
                       const pst_knee_iload *load, pst_real jac[25])
{
    pst_knee_sums sums;
    pst_real res[5];
    if (pst_knee_evaluate(knee, phi, q, load, res, &sums, 1, NULL) != PST_OK) {
        memset(jac, 0, 25 * sizeof *jac);
        return;
    }
    pst_knee_jacobian_finish(knee, phi, q, load, &sums, jac);
}
