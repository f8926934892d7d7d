/* SPDX-License-Identifier: BSD-3-Clause */
/* knee.h - the knee's internal interface (not installed): the pose rotation
 * and the generalised-load evaluation the solver iterates on. Builds on the
 * joint-agnostic core (core/core.h) and the knee's public header only. */
#ifndef PST_KNEE_INTERNAL_H
#define PST_KNEE_INTERNAL_H

#include "core/core.h"
#include "pst_knee.h"

/* Internal coordinates in the knee's own frame: q = (a, r) rad about the
 * floating and tibial axes, (tx, ty, tz) mm along the femoral axes;
 * R = Rz(-phi) Rx(a) Ry(r). A left knee's clinical vv, ie, ml are s * a,
 * s * r, s * tz (s = side). */
#define PST_KNEE_DOF 5

/* Row-major R = Rz(-phi) Rx(a) Ry(r). */
PST_INTERNAL void pst_knee_rotation(pst_real phi, pst_real a, pst_real r, pst_real rot[9]);

/* Loads in the knee frame: compression N, vv and ie N*mm (sign of the side
 * applied), ap N, ml N (side applied). */
typedef struct pst_knee_iload {
    pst_real compression, vv, ie, ap, ml;
} pst_knee_iload;

/* The surfaces of compartment c in contact at flexion phi (rad): the
 * femoral arc spanning phi (its centre, femoral frame), the radii and the
 * foundation constant. */
typedef struct pst_knee_surface {
    pst_real centre[3];         /* mm, femoral sagittal centre of the arc (component placement applied) */
    pst_real axis[3];           /* the condyle's medio-lateral axis (normal of its sagittal plane), femoral frame */
    pst_real rs, rc;            /* mm, femoral sagittal and coronal radius */
    pst_real ri, ric;           /* mm, insert sagittal and coronal radius */
    pst_real foundation;        /* N/mm^2 */
} pst_knee_surface;
PST_INTERNAL void pst_knee_surface_at(const pst_knee *knee, int c, pst_real phi, pst_knee_surface *s);
/* The same for the component as designed (knee->component not applied). */
PST_INTERNAL void pst_knee_surface_design(const pst_knee *knee, int c, pst_real phi, pst_knee_surface *s);

/* One compartment's contact at a pose (eval.c). With w = x - c (x the dish's
 * sagittal centre, c the femoral arc's, femoral frame), m_F and m_T its unit
 * projections on the femoral and the tibial sagittal planes, the coronal
 * centres are p = c - (rs - rc) m_F (femur) and x - (ri - ric) m_T (insert);
 * m_F in the condyle's sagittal plane (normal `axis`, pst_knee_surface);
 * v = their difference, overlap d = |v| - (ric - rc), force foundation d^2
 * along -v/|v| on the tibia. Exact for spheres and for aligned tori. wa is
 * the floating axis Rz(-phi) e_x (the caller's: no trigonometry down here).
 * hess (may be NULL): d2d/dq_j dq_k, upper triangle by rows, in closed form
 * (the toroidal contact's Jacobian, jacobian.c). */
typedef struct pst_knee_contact {
    pst_real d;                 /* mm overlap; a dish not facing its condyle: -(|d| + 1) */
    pst_real force, slope;      /* N, N/mm (dF/dd) */
    pst_real foundation;        /* N/mm^2: force = foundation max(d, 0)^2 */
    pst_real grad[PST_KNEE_DOF];/* dd/dq */
    pst_real normal[3];         /* v / |v|, femoral frame */
    pst_real femur_coronal[3];  /* p, femoral frame */
    pst_real rc;                /* mm, femoral coronal radius */
} pst_knee_contact;
PST_INTERNAL void pst_knee_contact_at(const pst_knee *knee, int c, pst_real phi, const pst_real wa[3],
                                      const pst_rigid *pose, pst_knee_contact *out, pst_real hess[15]);

/* Sums over the tension elements at one pose (eval.c): every bundle and, in
 * the Jacobian, every loaded spherical compartment is a tension T along the
 * unit u from its tibial point x towards its femoral point, r = x - t (t the
 * tibial origin), g = (omega_a . (r x u), omega_r . (r x u), u) its
 * generalised direction. The residual needs force and moment; the Jacobian
 * (jacobian.c) the rest, from which every element's 5 x 5 block follows in
 * closed form once per pose instead of once per element. */
typedef struct pst_knee_sums {
    pst_real force[3], moment[3]; /* sum T u; sum T r x u (about t) */
    pst_real gg[15];              /* sum (T / L - dT/dL) g g^T, upper triangle by rows */
    pst_real beta, br[3], brr[6]; /* sum -T / L; times r; times r r^T (xx, xy, xz, yy, yz, zz) */
    pst_real ur[9];               /* sum T u r^T, row-major */
    unsigned taut;                /* bundles summed (the work of the pass, pst_knee_solve's work floor) */
} pst_knee_sums;

/* The rotation axes at a pose: omega_a = Rz(-phi) e_x, omega_r = R e_y. */
typedef struct pst_knee_axes {
    pst_real w[2][3];
} pst_knee_axes;

/* Add one tension element (tension T, slope dT/dL per mm, unit u from the
 * tibial point x = r + t towards the femoral point, length L, r = x - t) to
 * the sums; jac = 0: force and moment only. Inlined (the bundles' hot loop);
 * u and r read into locals first, so no store to the sums reloads them. */
PST_ALWAYS_INLINE void pst_knee_sums_add(pst_knee_sums *s, const pst_knee_axes *ax, const pst_real u[3],
                                         pst_real len, const pst_real r[3], pst_real tension, pst_real slope,
                                         int jac)
{
    const pst_real u0 = u[0], u1 = u[1], u2 = u[2], r0 = r[0], r1 = r[1], r2 = r[2];
    const pst_real m0 = r1 * u2 - r2 * u1, m1 = r2 * u0 - r0 * u2, m2 = r0 * u1 - r1 * u0; /* r x u */
    pst_real g[5], a, b, t0, t1, t2, b0, b1, b2;
    int i, j, k;
    s->force[0] += tension * u0;
    s->force[1] += tension * u1;
    s->force[2] += tension * u2;
    s->moment[0] += tension * m0;
    s->moment[1] += tension * m1;
    s->moment[2] += tension * m2;
    if (jac == 0) return;
    g[0] = ax->w[0][0] * m0 + ax->w[0][1] * m1 + ax->w[0][2] * m2;
    g[1] = ax->w[1][0] * m0 + ax->w[1][1] * m1 + ax->w[1][2] * m2;
    g[2] = u0;
    g[3] = u1;
    g[4] = u2;
    b = -tension / len;
    a = -b - slope;
    for (j = 0, k = 0; j < 5; j++) { /* upper triangle, 15 entries */
        pst_real ag = a * g[j];
        for (i = j; i < 5; i++) s->gg[k++] += ag * g[i];
    }
    t0 = tension * u0;
    t1 = tension * u1;
    t2 = tension * u2;
    b0 = b * r0;
    b1 = b * r1;
    b2 = b * r2;
    s->beta += b;
    s->br[0] += b0;
    s->br[1] += b1;
    s->br[2] += b2;
    s->brr[0] += b0 * r0;
    s->brr[1] += b0 * r1;
    s->brr[2] += b0 * r2;
    s->brr[3] += b1 * r1;
    s->brr[4] += b1 * r2;
    s->brr[5] += b2 * r2;
    s->ur[0] += t0 * r0;
    s->ur[1] += t0 * r1;
    s->ur[2] += t0 * r2;
    s->ur[3] += t1 * r0;
    s->ur[4] += t1 * r1;
    s->ur[5] += t1 * r2;
    s->ur[6] += t2 * r0;
    s->ur[7] += t2 * r1;
    s->ur[8] += t2 * r2;
}

/* Evaluate at q: res (as pst_knee_residual); sums (the caller's, overwritten)
 * the bundles' force and moment and, when jac != 0, their Jacobian sums at q,
 * which pst_knee_jacobian_finish turns into the Jacobian; st (may be NULL) as
 * pst_knee_residual. One pass over the bundles for both. */
PST_INTERNAL int pst_knee_evaluate(const pst_knee *knee, pst_real phi, const pst_real q[PST_KNEE_DOF],
                                   const pst_knee_iload *load, pst_real res[PST_KNEE_DOF],
                                   pst_knee_sums *sums, int jac, pst_knee_state *st);

/* The Jacobian at q (row-major 5 x 5, d res / d q) from the bundles' sums at
 * q (pst_knee_evaluate; spherical contacts are added to them here) plus the
 * toroidal contacts (differenced) and the turning external force (jacobian.c). */
PST_INTERNAL void pst_knee_jacobian_finish(const pst_knee *knee, pst_real phi, const pst_real q[PST_KNEE_DOF],
                                           const pst_knee_iload *load, pst_knee_sums *sums, pst_real jac[25]);

/* Generalised load at q: res = (vv, ie: N*mm; x, y, z: N), the virtual work
 * of ligaments, contact and loads per unit change of each coordinate.
 * st (may be NULL) gets tensions, structure sums and contact. No argument
 * checks (the callers check). Returns PST_OK, PST_E_GEOMETRY or PST_E_NUMERIC. */
PST_INTERNAL int pst_knee_residual(const pst_knee *knee, pst_real phi, const pst_real q[PST_KNEE_DOF],
                                   const pst_knee_iload *load, pst_real res[PST_KNEE_DOF],
                                   pst_knee_state *st);

/* d res / d q (row-major 5 x 5, res as pst_knee_residual) in closed form
 * (jacobian.c). The contact's on/off switch is not differentiated. */
PST_INTERNAL void pst_knee_jacobian(const pst_knee *knee, pst_real phi, const pst_real q[PST_KNEE_DOF],
                                    const pst_knee_iload *load, pst_real jac[25]);

/* One laxity curve (laxity.c): at `flexion` under the protocol's compression,
 * the VV torque (vv_row) or AP force step * (i - 5), i = 0..10, continued
 * outwards from the unloaded balance; value[i] the VV angle or AP
 * translation, ok[i] converged, *failed counts the others. */
PST_INTERNAL int pst_knee_laxity_row(const pst_knee *knee, pst_real flexion, int vv_row, pst_real step,
                                     pst_real *value, int *ok, int *failed);

/* pst_knee_solve from `start`, and once more from the default start when
 * that does not converge (continuation across a branch the step control
 * cannot follow). */
PST_INTERNAL int pst_knee_solve_from(const pst_knee *knee, pst_real flexion, const pst_knee_loads *loads,
                                     const pst_knee_coords *start, pst_knee_state *out);

/* Rotation r (row-major) about pivot p composed after the placement (rot, t):
 * x -> r (rot x + t - p) + p (balance.c). */
PST_INTERNAL void pst_knee_about(const pst_real r[9], const pst_real p[3], pst_real rot[9], pst_real t[3]);

/* Surface point of compartment c, as designed (knee->component not applied),
 * facing the tibia at `deg` degrees of flexion (balance.c). */
PST_INTERNAL void pst_knee_design_point(const pst_knee *knee, int c, pst_real deg, pst_real p[3]);

/* Sensitivities of a balance (sensitivity.c), in pst_knee_state's units
 * (residual vv, ie N*m, ap, si, ml N; coordinates vv, ie deg, ap, si, ml mm).
 * pst_knee_balance_adjoint: y with d at[coord] = y . dR for a change dR of
 * the residual at the balanced pose `at` under `loads` (the implicit function
 * theorem: -(dR/dq)^-T e_coord with the analytic Jacobian at the pose); coord
 * 0..4 = vv, ie, ap, si, ml. PST_OK, PST_E_ARG (coord), PST_E_NUMERIC (a
 * singular Jacobian). pst_knee_bundle_direction: bundle i's generalised
 * direction g at the pose of frame f (pst_knee_pose_frame_at: the rotation once
 * per pose; the change of the residual per newton of the bundle's tension)
 * and its length, mm; with y (NULL: not wanted) ydg[k] = y . d g / d femur_k,
 * g's change with the femoral attachment's coordinate k. PST_OK,
 * PST_E_ARG (i), PST_E_GEOMETRY (coincident points). */
typedef struct pst_knee_pose_frame {
    pst_real q[5], rs[5];       /* internal coordinates; public-to-internal residual scale */
    pst_real rot[9], wa[3];     /* the tibia's rotation; the floating axis */
} pst_knee_pose_frame;
PST_INTERNAL int pst_knee_balance_adjoint(const pst_knee *knee, const pst_knee_coords *at,
                                          const pst_knee_loads *loads, int coord, pst_real y[5]);
PST_INTERNAL void pst_knee_pose_frame_at(const pst_knee *knee, const pst_knee_coords *at, pst_knee_pose_frame *f);
PST_INTERNAL int pst_knee_bundle_direction(const pst_knee *knee, const pst_knee_pose_frame *f, unsigned i,
                                           pst_real g[5], pst_real *len, const pst_real *y, pst_real *ydg);

#endif /* PST_KNEE_INTERNAL_H */
