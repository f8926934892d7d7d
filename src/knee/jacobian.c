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
 * constant Q. Cost: one path and one law evaluation per bundle. A toroidal
 * compartment (pst_knee_contact_at) is differenced instead (knee_contacts). */
#include "knee/knee.h"

typedef struct knee_axes {
    pst_real w[2][3];  /* omega_a, omega_r */
    pst_real dwr_da[3];
} knee_axes;

static void knee_element(const knee_axes *ax, const pst_real p[3], const pst_real x[3], const pst_real t[3],
                    pst_real tension, pst_real slope_per_mm, pst_real jac[25])
{
    pst_real d[3], u[3], v[5][3], uv[5], len, r[3];
    int j, k, i;
    for (i = 0; i < 3; i++) d[i] = p[i] - x[i];
    len = pst_norm3(d);
    if (!(len > PST_R(0.0))) return;
    for (i = 0; i < 3; i++) { u[i] = d[i] / len; r[i] = x[i] - t[i]; }
    pst_cross3(ax->w[0], r, v[0]);
    pst_cross3(ax->w[1], r, v[1]);
    for (j = 2; j < 5; j++)
        for (i = 0; i < 3; i++) v[j][i] = (j - 2 == i) ? PST_R(1.0) : PST_R(0.0);
    for (j = 0; j < 5; j++) uv[j] = pst_dot3(u, v[j]);
    for (j = 0; j < 5; j++)
        for (k = 0; k < 5; k++)
            jac[5 * j + k] += -slope_per_mm * uv[j] * uv[k] -
                              tension / len * (pst_dot3(v[j], v[k]) - uv[j] * uv[k]);
    for (j = 0; j < 2; j++)
        for (k = 0; k < 2; k++) {
            pst_real dv[3];
            pst_cross3(ax->w[j], v[k], dv); /* omega_j x (omega_k x r) */
            if (j == 1 && k == 0) {
                pst_real s[3];
                pst_cross3(ax->dwr_da, r, s);
                for (i = 0; i < 3; i++) dv[i] += s[i];
            }
            jac[5 * j + k] += tension * pst_dot3(u, dv);
        }
}

static void knee_ligaments(const pst_knee *knee, const knee_axes *ax, const pst_rigid *pose, pst_real jac[25])
{
    unsigned i;
    for (i = 0; i < knee->n_bundles; i++) { /* bound: n_bundles <= PST_KNEE_MAX_BUNDLES */
        const pst_fibre *f = &knee->fibre[i];
        pst_real b[3];
        pst_path_state path;
        pst_fibre_law_out law;
        pst_mat_vec(pose->rotation, f->insertion, b);
        b[0] += pose->translation[0];
        b[1] += pose->translation[1];
        b[2] += pose->translation[2];
        if (pst_path_eval(f, b, &path) != PST_OK) continue;
        pst_law_eval(f->stiffness, (path.length - f->slack_length) / f->strain_length, &law);
        if (law.slope > PST_R(0.0) || law.tension > PST_R(0.0))
            knee_element(ax, f->origin, b, pose->translation, law.tension, law.slope / f->strain_length, jac);
    }
}

/* Central-difference steps for a toroidal compartment's contact (rad, mm). */
#if defined(PST_REAL_FLOAT)
#define KNEE_FD_TR PST_R(1e-2)
#else
#define KNEE_FD_TR PST_R(1e-5)
#endif
#define KNEE_FD_ROT (KNEE_FD_TR / PST_R(50.0))

/* The contact generalised load -F dd/dq of compartment c at q. */
static void knee_contact_q(const pst_knee *knee, int c, pst_real phi, const pst_real q[5], pst_real out[5])
{
    pst_rigid pose;
    pst_knee_contact k;
    int j;
    pst_knee_rotation(phi, q[0], q[1], pose.rotation);
    for (j = 0; j < 3; j++) pose.translation[j] = q[2 + j];
    pst_knee_contact_at(knee, c, phi, &pose, &k);
    for (j = 0; j < 5; j++) out[j] = -k.force * k.grad[j];
}

/* A spherical compartment is a tension element between the condyle and dish
 * centres (closed form); a toroidal one's contact Jacobian is the central
 * difference of its closed-form generalised load (10 contact evaluations). */
static void knee_contacts(const pst_knee *knee, const knee_axes *ax, pst_real phi, const pst_real q[5],
                          const pst_rigid *pose, pst_real jac[25])
{
    int c, i, k;
    for (c = 0; c < 2; c++) {
        const pst_knee_compartment *m = &knee->implant.compartment[c];
        pst_knee_surface s;
        pst_real x[3], w[3], dist, d;
        pst_knee_surface_at(knee, c, phi, &s);
        if (s.rs != s.rc || s.ri != s.ric) {
            for (k = 0; k < 5; k++) {
                pst_real qp[5], qm[5], fp[5], fm[5], h = k < 2 ? KNEE_FD_ROT : KNEE_FD_TR;
                for (i = 0; i < 5; i++) qp[i] = qm[i] = q[i];
                qp[k] += h;
                qm[k] -= h;
                knee_contact_q(knee, c, phi, qp, fp);
                knee_contact_q(knee, c, phi, qm, fm);
                for (i = 0; i < 5; i++) jac[5 * i + k] += (fp[i] - fm[i]) / (PST_R(2.0) * h);
            }
            continue;
        }
        pst_mat_vec(pose->rotation, m->insert_centre, x);
        for (i = 0; i < 3; i++) {
            x[i] += pose->translation[i];
            w[i] = x[i] - s.centre[i];
        }
        dist = pst_norm3(w);
        d = dist + s.rs - s.ri;
        /* loaded, and the dish centre above the condyle's along the tibial axis */
        if (d > PST_R(0.0) && w[0] * pose->rotation[1] + w[1] * pose->rotation[4] + w[2] * pose->rotation[7] > PST_R(0.0))
            knee_element(ax, s.centre, x, pose->translation, s.foundation * d * d, PST_R(2.0) * s.foundation * d, jac);
    }
}

void pst_knee_jacobian(const pst_knee *knee, pst_real phi, const pst_real q[PST_KNEE_DOF],
                       const pst_knee_iload *load, pst_real jac[25])
{
    pst_rigid pose;
    knee_axes ax;
    pst_real f[3], wf[3];
    int i, k;
    pst_knee_rotation(phi, q[0], q[1], pose.rotation);
    for (i = 0; i < 3; i++) pose.translation[i] = q[2 + i];
    ax.w[0][0] = PST_M(cos)(phi);
    ax.w[0][1] = -PST_M(sin)(phi);
    ax.w[0][2] = PST_R(0.0);
    for (i = 0; i < 3; i++) ax.w[1][i] = pose.rotation[3 * i + 1];
    pst_cross3(ax.w[0], ax.w[1], ax.dwr_da);
    for (i = 0; i < 25; i++) jac[i] = PST_R(0.0);
    knee_ligaments(knee, &ax, &pose, jac);
    knee_contacts(knee, &ax, phi, q, &pose, jac);
    for (i = 0; i < 3; i++) /* the external force, turning with the tibia */
        f[i] = load->compression * pose.rotation[3 * i + 1] + load->ap * pose.rotation[3 * i] +
               load->ml * pose.rotation[3 * i + 2];
    for (k = 0; k < 2; k++) {
        pst_cross3(ax.w[k], f, wf);
        for (i = 0; i < 3; i++) jac[5 * (2 + i) + k] += wf[i];
    }
}
