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

#endif /* PST_KNEE_INTERNAL_H */
