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
 * along -v/|v| on the tibia. Exact for spheres and for aligned tori. */
typedef struct pst_knee_contact {
    pst_real d;                 /* mm overlap; a dish not facing its condyle: -(|d| + 1) */
    pst_real force, slope;      /* N, N/mm (dF/dd) */
    pst_real grad[PST_KNEE_DOF];/* dd/dq */
    pst_real normal[3];         /* v / |v|, femoral frame */
    pst_real femur_coronal[3];  /* p, femoral frame */
    pst_real rc;                /* mm, femoral coronal radius */
} pst_knee_contact;
PST_INTERNAL void pst_knee_contact_at(const pst_knee *knee, int c, pst_real phi, const pst_rigid *pose,
                                      pst_knee_contact *out);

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

#endif /* PST_KNEE_INTERNAL_H */
