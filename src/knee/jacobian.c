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
 * toroidal compartment (pst_knee_contact_at) is differenced instead
 * (knee_contacts). */
#include <string.h>

#include "knee/knee.h"

/* Central-difference steps for a toroidal compartment's contact (rad, mm).
 * (One-sided steps are not accurate enough: rounding and truncation both
 * exceed 1e-5 of the entries at every step size.) */
#if defined(PST_REAL_FLOAT)
#define KNEE_FD_TR PST_R(1e-2)
#else
#define KNEE_FD_TR PST_R(1e-5)
#endif
#define KNEE_FD_ROT (KNEE_FD_TR / PST_R(50.0))

/* The contact generalised loads -F dd/dq of the toroidal compartments
 * (tor[c] != 0) at q. */
static void knee_contact_q(const pst_knee *knee, const int tor[2], pst_real phi, const pst_real wa[3],
                           const pst_real q[5], pst_real out[2][5])
{
    pst_rigid pose;
    pst_knee_contact k;
    int c, j;
    pst_knee_rotation(phi, q[0], q[1], pose.rotation);
    for (j = 0; j < 3; j++) pose.translation[j] = q[2 + j];
    for (c = 0; c < 2; c++) {
        if (tor[c] == 0) continue;
        pst_knee_contact_at(knee, c, phi, wa, &pose, &k);
        for (j = 0; j < 5; j++) out[c][j] = -k.force * k.grad[j];
    }
}

/* The toroidal compartments' contact Jacobian by central differences of
 * their closed-form generalised load (one pose per step for both). */
static void knee_contacts_fd(const pst_knee *knee, const int tor[2], pst_real phi, const pst_real wa[3],
                             const pst_real q[5], pst_real jac[25])
{
    pst_real fp[2][5], fm[2][5];
    int c, i, k;
    for (k = 0; k < 5; k++) {
        pst_real qp[5], qm[5], h = k < 2 ? KNEE_FD_ROT : KNEE_FD_TR;
        for (i = 0; i < 5; i++) qp[i] = qm[i] = q[i];
        qp[k] += h;
        qm[k] -= h;
        knee_contact_q(knee, tor, phi, wa, qp, fp);
        knee_contact_q(knee, tor, phi, wa, qm, fm);
        for (c = 0; c < 2; c++)
            for (i = 0; i < 5 && tor[c] != 0; i++) jac[5 * i + k] += (fp[c][i] - fm[c][i]) / (PST_R(2.0) * h);
    }
}

/* A spherical compartment is a tension element between the condyle and dish
 * centres (closed form, into the sums); a toroidal one is differenced
 * (knee_contacts_fd, straight into jac). */
static void knee_contacts(const pst_knee *knee, const pst_knee_axes *ax, pst_real phi, const pst_real q[5],
                          const pst_rigid *pose, pst_knee_sums *sums, pst_real jac[25])
{
    int c, i, tor[2] = {0, 0};
    for (c = 0; c < 2; c++) {
        const pst_knee_compartment *m = &knee->implant.compartment[c];
        pst_knee_surface s;
        pst_real r[3], u[3], dist, d;
        pst_knee_surface_at(knee, c, phi, &s);
        if (s.rs != s.rc || s.ri != s.ric) {
            tor[c] = 1;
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
    if (tor[0] != 0 || tor[1] != 0) knee_contacts_fd(knee, tor, phi, ax->w[0], q, jac);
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
    knee_contacts(knee, &ax, phi, q, &pose, sums, jac);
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
