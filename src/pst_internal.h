/* pst_internal.h - small helpers shared by the library's modules (not installed). */
#ifndef PST_INTERNAL_H
#define PST_INTERNAL_H

#include <stddef.h>

#include "pst.h"

/* Library-internal functions shared between modules: not exported from the
 * shared library (the exported set is exactly the headers' functions, checked
 * by tests/integration/test_install.sh). */
#if defined(__GNUC__) || defined(__clang__)
#define PST_INTERNAL __attribute__((visibility("hidden")))
#else
#define PST_INTERNAL
#endif

#define PST_PI PST_R(3.14159265358979323846)
#define PST_DEG (PST_PI / PST_R(180.0))

static inline int pst_is_finite(pst_real x) { return isfinite(x) != 0; }

static inline int pst_finite3(const pst_real v[3])
{
    return pst_is_finite(v[0]) && pst_is_finite(v[1]) && pst_is_finite(v[2]);
}

static inline pst_real pst_dot3(const pst_real a[3], const pst_real b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void pst_cross3(const pst_real a[3], const pst_real b[3], pst_real out[3])
{
    pst_real x = a[1] * b[2] - a[2] * b[1];
    pst_real y = a[2] * b[0] - a[0] * b[2];
    pst_real z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static inline pst_real pst_norm3(const pst_real v[3]) { return PST_M(sqrt)(pst_dot3(v, v)); }

/* +1 for the dofs whose rotation is a positive joint coordinate (IR, AD),
 * -1 for ER and AB: the angle in a dof's direction times this is the coordinate. */
static inline pst_real pst_dof_sign(int dof)
{
    return (dof == PST_DOF_IR || dof == PST_DOF_AD) ? PST_R(1.0) : PST_R(-1.0);
}

/* One Illinois (modified regula falsi) bracket update after evaluating f(x) = fx,
 * for a bracket with f(a) < 0 <= f(b): the end on fx's side moves to x; when the
 * same end moves twice running, the other end's value is halved. *side remembers
 * which end moved last (-1 b, +1 a, 0 none yet). */
static inline void pst_illinois_update(pst_real x, pst_real fx, pst_real *a, pst_real *fa, pst_real *b,
                                       pst_real *fb, int *side)
{
    if (fx >= PST_R(0.0)) {
        *b = x;
        *fb = fx;
        if (*side == -1) *fa *= PST_R(0.5);
        *side = -1;
    } else {
        *a = x;
        *fa = fx;
        if (*side == 1) *fb *= PST_R(0.5);
        *side = 1;
    }
}

/* out = m * v, m row-major 3x3 */
static inline void pst_mat_vec(const pst_real m[9], const pst_real v[3], pst_real out[3])
{
    pst_real x = m[0] * v[0] + m[1] * v[1] + m[2] * v[2];
    pst_real y = m[3] * v[0] + m[4] * v[1] + m[5] * v[2];
    pst_real z = m[6] * v[0] + m[7] * v[1] + m[8] * v[2];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

/* Force law without checks (hot path); energy is the strain-integral of tension. */
PST_INTERNAL void pst_law_eval(pst_real stiffness, pst_real strain, pst_fibre_law_out *out);

/* pst_laxity_curve with an added linear rotational stiffness km >= 0 (N*m per
 * degree in the dof's direction): balances torque = capsule + km * angle.
 * km = 0 is pst_laxity_curve exactly. Same work bound. */
PST_INTERNAL int pst_laxity_curve_matrix(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg, pst_real km,
                            const pst_real *torques, unsigned n, pst_real *angles, int *status);

#endif /* PST_INTERNAL_H */
