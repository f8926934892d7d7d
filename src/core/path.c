/* SPDX-License-Identifier: BSD-3-Clause */
/* path.c - a fibre's path over the wrapping sphere: the wrap constants of a
 * fibre (pst_fibre_prepare) and the public pst_path_wrap, both on the one
 * path kernel pst_path_eval (core.h), which bundle evaluation, the capsule's
 * neutral lengths and the torque partials use too. */
#include "core/core.h"

/* every coordinate within +-PST_COORD_MAX (finite already checked) */
static int coords_in_range(const pst_real v[3])
{
    return PST_M(fabs)(v[0]) <= PST_COORD_MAX && PST_M(fabs)(v[1]) <= PST_COORD_MAX &&
           PST_M(fabs)(v[2]) <= PST_COORD_MAX;
}

/* Wrap constants of a fibre, arguments already checked (|ends| > radius). */
static void prepare(pst_fibre *f, pst_real na, pst_real nb, pst_real radius)
{
    f->origin_norm = na;
    f->insertion_norm = nb;
    f->radius = radius;
    if (radius > PST_R(0.0)) {
        f->wrap_angle = PST_M(acos)(radius / na) + PST_M(acos)(radius / nb);
        f->cos_wrap = PST_M(cos)(f->wrap_angle);
        f->tangent_origin = PST_M(sqrt)(na * na - radius * radius);
        f->tangent_insertion = PST_M(sqrt)(nb * nb - radius * radius);
        f->wraps = 1;
    } else {
        f->wrap_angle = PST_R(0.0);
        f->cos_wrap = PST_R(1.0);
        f->tangent_origin = PST_R(0.0);
        f->tangent_insertion = PST_R(0.0);
        f->wraps = 0;
    }
}

/* The checks shared by pst_path_wrap and pst_fibre_prepare: |a|, |b| in *na, *nb. */
static int check_ends(const pst_real a[3], const pst_real b[3], pst_real radius, pst_real *na,
                      pst_real *nb)
{
    if (!pst_finite3(a) || !pst_finite3(b) || !pst_is_finite(radius)) return PST_E_NONFINITE;
    if (radius < PST_R(0.0) || radius > PST_COORD_MAX || !coords_in_range(a) || !coords_in_range(b))
        return PST_E_RANGE;
    *na = pst_norm3(a);
    *nb = pst_norm3(b);
    if (radius > PST_R(0.0) && (*na <= radius || *nb <= radius)) return PST_E_INSIDE;
    return PST_OK;
}

int pst_fibre_prepare(pst_fibre *f, pst_real radius)
{
    pst_real na, nb;
    int rc;
    if (f == NULL) return PST_E_NULL;
    /* reject before writing: on error the fibre is left as it was */
    if ((rc = check_ends(f->origin, f->insertion, radius, &na, &nb)) != PST_OK) return rc;
    prepare(f, na, nb, radius);
    return PST_OK;
}

int pst_path_wrap(const pst_real a[3], const pst_real b[3], pst_real radius, pst_path *out)
{
    pst_fibre f;
    pst_path_state p;
    pst_real na, nb;
    int k, rc;
    if (a == NULL || b == NULL || out == NULL) return PST_E_NULL;
    if (PST_OVERLAP_N(out, a, 3) || PST_OVERLAP_N(out, b, 3)) return PST_E_ARG;
    if ((rc = check_ends(a, b, radius, &na, &nb)) != PST_OK) return rc;
    PST_ASSERT(radius >= PST_R(0.0) && na > radius && nb > radius); /* check_ends */
    for (k = 0; k < 3; k++) {
        f.origin[k] = a[k];
        f.insertion[k] = b[k];
    }
    prepare(&f, na, nb, radius);
    if ((rc = pst_path_eval(&f, b, &p)) != PST_OK) return rc;
    out->length = p.length;
    out->wrapped = p.wrapped;
    out->wrap_arc = p.wrapped ? p.arc : PST_R(0.0);
    if (p.wrapped) {
        /* direction at b, away from the sphere: (t_b b/|b| - r (b/|b|) x m)/|b| */
        pst_real q[3], s = PST_R(1.0) / nb;
        pst_real bh[3] = {b[0] * s, b[1] * s, b[2] * s};
        pst_cross3(bh, p.normal, q);
        for (k = 0; k < 3; k++) out->dl_db[k] = (f.tangent_insertion * bh[k] - radius * q[k]) * s;
    } else {
        for (k = 0; k < 3; k++) out->dl_db[k] = -p.grad_a[k];
    }
    return PST_OK;
}
