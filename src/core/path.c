/* path.c - the one path kernel: a fibre's path from its origin to its
 * insertion, straight or tangent - arc - tangent over a sphere at the origin,
 * with the length's gradients. Used by bundle evaluation, pst_path_wrap, the
 * capsule's neutral lengths and the torque partials of calibration. */
#include "core/core.h"

/* every coordinate within +-PST_COORD_MAX (finite already checked) */
static int coords_in_range(const pst_real v[3])
{
    return PST_M(fabs)(v[0]) <= PST_COORD_MAX && PST_M(fabs)(v[1]) <= PST_COORD_MAX &&
           PST_M(fabs)(v[2]) <= PST_COORD_MAX;
}

/* Unit normal of the plane through a, b and the centre (c = a x b, sc = |c|);
 * when a and b are collinear with the centre, the plane through a and the
 * global axis least aligned with a (deterministic choice; any plane gives the
 * same length). Returns 1 when the plane is the unique one. */
static int wrap_plane_normal(const pst_real a[3], const pst_real c[3], pst_real sc, pst_real na,
                             pst_real m[3])
{
    if (sc > PST_R(64.0) * PST_REAL_EPS * na * na) {
        pst_real inv = PST_R(1.0) / sc; /* one division, not three: this runs for every wrap-capable fibre */
        m[0] = c[0] * inv;
        m[1] = c[1] * inv;
        m[2] = c[2] * inv;
        return 1;
    }
    {
        pst_real axis[3] = {PST_R(0.0), PST_R(0.0), PST_R(0.0)};
        pst_real ax = PST_M(fabs)(a[0]), ay = PST_M(fabs)(a[1]), az = PST_M(fabs)(a[2]);
        pst_real n;
        int k = (ax <= ay && ax <= az) ? 0 : (ay <= az ? 1 : 2);
        axis[k] = PST_R(1.0);
        pst_cross3(a, axis, m);
        n = pst_norm3(m);
        m[0] /= n;
        m[1] /= n;
        m[2] /= n;
    }
    return 0;
}

/*
 * Straight: L = |b - a|, dL/da = -(b - a)/L, b x dL/db = (a x b)/L.
 * Wrapped (the chord would cut the sphere): tangent - arc - tangent in the
 * plane of a, b and the centre (unit normal m): L = t_a + t_b + r (theta -
 * wrap_angle), b x dL/db = r m, dL/da = (t_a a/|a| + r (a/|a|) x m)/|a|. With
 * PST_WRAP_FIXED_WORK the wrapped path is computed for every fibre that can
 * wrap, whether or not this pose makes it wrap, so the work per call does not
 * depend on the pose or the head size.
 */
int pst_path_eval(const pst_fibre *f, const pst_real b[3], pst_path_state *p)
{
    const pst_real *a = f->origin;
    pst_real d[3], len, inv_len;
    p->ab = pst_dot3(a, b);
    pst_cross3(a, b, p->c);
    d[0] = b[0] - a[0];
    d[1] = b[1] - a[1];
    d[2] = b[2] - a[2];
    len = pst_norm3(d);
    if (!(len > PST_R(0.0))) return PST_E_GEOMETRY;
    inv_len = PST_R(1.0) / len;
    p->straight_length = len;
    p->length = len;
    p->grad_a[0] = -d[0] * inv_len;
    p->grad_a[1] = -d[1] * inv_len;
    p->grad_a[2] = -d[2] * inv_len;
    p->arm[0] = p->c[0] * inv_len;
    p->arm[1] = p->c[1] * inv_len;
    p->arm[2] = p->c[2] * inv_len;
    p->wrapped = 0;
    p->plane_unique = 0;
    p->arc = PST_R(0.0);
    if (f->wraps != 0 &&
        (PST_WRAP_FIXED_WORK || p->ab < f->cos_wrap * f->origin_norm * f->insertion_norm)) {
        pst_real q[3], wg[3], wl, ia = PST_R(1.0) / f->origin_norm;
        pst_real ah[3] = {a[0] * ia, a[1] * ia, a[2] * ia};
        p->sc = pst_norm3(p->c);
        p->plane_unique = wrap_plane_normal(a, p->c, p->sc, f->origin_norm, p->normal);
        pst_cross3(ah, p->normal, q);
        p->arc = f->radius * (PST_M(atan2)(p->sc, p->ab) - f->wrap_angle);
        wl = f->tangent_origin + f->tangent_insertion + p->arc;
        wg[0] = (f->tangent_origin * ah[0] + f->radius * q[0]) * ia;
        wg[1] = (f->tangent_origin * ah[1] + f->radius * q[1]) * ia;
        wg[2] = (f->tangent_origin * ah[2] + f->radius * q[2]) * ia;
        if (p->ab < f->cos_wrap * f->origin_norm * f->insertion_norm) {
            p->wrapped = 1;
            p->length = wl;
            p->grad_a[0] = wg[0];
            p->grad_a[1] = wg[1];
            p->grad_a[2] = wg[2];
            p->arm[0] = f->radius * p->normal[0];
            p->arm[1] = f->radius * p->normal[1];
            p->arm[2] = f->radius * p->normal[2];
        }
    }
    return PST_OK;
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
    if ((rc = check_ends(a, b, radius, &na, &nb)) != PST_OK) return rc;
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
