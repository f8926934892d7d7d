/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * neck.c - capsule fibres wrapping the femoral neck (the neck_contact effect,
 * pst_effects.h): a cylinder of the effect's radius about the neck axis, from
 * the head-neck junction to the insertion plane.
 *
 * The axis is the normal of the plane the femoral insertions lie on (the
 * intertrochanteric plane slid along the neck, Chapter 4; for the nominal
 * specimen the implant's neck axis at neck-shaft 124.1 deg): fixed in the
 * femur, so it turns with the pose. A straight fibre a -> b whose chord, seen
 * along the axis, cuts the circle of radius r takes the shortest path over
 * the cylinder: in the cross-section tangent - arc - tangent (2-D length s,
 * the sphere's construction in the plane), along the axis a straight line on
 * the unrolled cylinder, so L = sqrt(s^2 + dz^2) against the chord's
 * sqrt(c^2 + dz^2). Only where the contact arc lies between the junction and
 * the insertion plane (else no contact: a step in length where the arc leaves
 * the cylinder's ends). A fibre already wrapped on the sphere is left alone
 * (the two obstacles are not solved together).
 *
 * Closed form, no iteration, no loop: fixed work per fibre.
 */
#include "hip/hip.h"

int pst_neck_of(const pst_capsule *cap, pst_real radius, pst_neck *nk)
{
    const pst_real *p0 = cap->fibre[0].insertion;
    const pst_real *p1 = cap->fibre[PST_CAPSULE_FIBRES / 3].insertion;
    const pst_real *p2 = cap->fibre[2 * PST_CAPSULE_FIBRES / 3].insertion;
    pst_real u[3], v[3], n[3], len, rw = cap->wrap_radius;
    int i, k;
    nk->radius = PST_R(0.0);
    if (!pst_is_finite(radius)) return PST_E_NONFINITE;
    if (radius < PST_R(0.0)) return PST_E_RANGE;
    if (radius == PST_R(0.0)) return PST_OK;
    for (k = 0; k < 3; k++) {
        u[k] = p1[k] - p0[k];
        v[k] = p2[k] - p0[k];
    }
    pst_cross3(u, v, n);
    len = pst_norm3(n);
    if (!(len > PST_R(0.0))) return PST_E_GEOMETRY;
    if (pst_dot3(n, p0) < PST_R(0.0)) len = -len; /* away from the head centre */
    for (k = 0; k < 3; k++) nk->axis[k] = n[k] / len;
    nk->z1 = pst_dot3(nk->axis, p0);
    nk->z0 = radius < rw ? PST_M(sqrt)(rw * rw - radius * radius) : PST_R(0.0);
    if (!(nk->z1 > nk->z0)) return PST_E_GEOMETRY;
    /* every insertion must lie outside the neck (bound: PST_CAPSULE_FIBRES) */
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) {
        const pst_real *b = cap->fibre[i].insertion;
        pst_real z = pst_dot3(nk->axis, b), rho2 = pst_dot3(b, b) - z * z;
        if (!(rho2 > radius * radius)) return PST_E_INSIDE;
    }
    nk->radius = radius;
    return PST_OK;
}

pst_real pst_neck_fibre(const pst_neck *nk, const pst_real d[3], const pst_fibre *f,
                        const pst_real b[3], int wrapped, pst_real arm[3])
{
    /* few locals: this runs at the deepest point of the solvers' stack (make stack) */
    const pst_real *a = f->origin;
    pst_real r = nk->radius, za, zb, pa[3], pw[3], ra, rb, cs, ta, psi, s, dz, lw, ls, wn;
    int k;
    arm[0] = arm[1] = arm[2] = PST_R(0.0);
    if (wrapped) return PST_R(0.0);
    za = pst_dot3(a, d);
    zb = pst_dot3(b, d);
    for (k = 0; k < 3; k++) {
        pa[k] = a[k] - za * d[k];
        pw[k] = b[k] - zb * d[k];
    }
    ra = pst_norm3(pa);
    rb = pst_norm3(pw);
    if (!(ra > r && rb > r)) return PST_R(0.0); /* an end in line with the neck: no wrap */
    cs = pst_dot3(pa, pw);
    /* the angle between the ends about the axis, less the two tangent angles */
    psi = PST_M(atan2)(PST_M(sqrt)(PST_M(fmax)(ra * ra * rb * rb - cs * cs, PST_R(0.0))), cs) -
          PST_M(acos)(r / ra) - PST_M(acos)(r / rb);
    if (!(psi > PST_R(0.0))) return PST_R(0.0); /* the chord clears the circle */
    ta = PST_M(sqrt)(ra * ra - r * r);
    s = ta + PST_M(sqrt)(rb * rb - r * r) + r * psi;
    dz = zb - za;
    /* the contact arc's ends, z_in and z_out, between the junction and the plane */
    if (za + dz * ta / s < nk->z0 || za + dz * (ta + r * psi) / s < nk->z0 ||
        za + dz * ta / s > nk->z1 || za + dz * (ta + r * psi) / s > nk->z1)
        return PST_R(0.0);
    lw = PST_M(sqrt)(s * s + dz * dz);
    ls = PST_M(sqrt)(ra * ra + rb * rb - PST_R(2.0) * cs + dz * dz);
    /* w (in pw): in the cross-section, perpendicular to a's direction, towards b */
    for (k = 0; k < 3; k++) pw[k] -= cs / (ra * ra) * pa[k];
    wn = pst_norm3(pw);
    if (!(wn > PST_R(0.0))) { /* b opposite a: either way round, choose one */
        pst_cross3(d, pa, pw);
        wn = pst_norm3(pw);
    }
    /* dDelta/da (in pa): ds/da = (t_a a_perp / r_a - r w) / r_a; dz/da = -d; chord (a - b) / ls */
    for (k = 0; k < 3; k++)
        pa[k] = (s * (ta * pa[k] / ra - r * pw[k] / wn) / ra - dz * d[k]) / lw - (a[k] - b[k]) / ls;
    /* rotation invariance: dDelta/dq = e . (-(a x dDelta/da)) */
    pst_cross3(pa, a, arm);
    return lw - ls;
}
