/* fibre.c - Blankevoort-Huiskes force law, wrapping path over a sphere, fibre bundles. */
#include "pst_internal.h"

#define TOE PST_FIBRE_TOE_STRAIN

void pst_law_eval(pst_real k, pst_real e, pst_fibre_law_out *out)
{
    if (e <= PST_R(0.0)) {
        out->tension = PST_R(0.0);
        out->slope = PST_R(0.0);
        out->energy = PST_R(0.0);
    } else if (e <= PST_R(2.0) * TOE) {
        out->tension = PST_R(0.25) * k * e * e / TOE;
        out->slope = PST_R(0.5) * k * e / TOE;
        out->energy = k * e * e * e / (PST_R(12.0) * TOE);
    } else {
        pst_real d = e - TOE;
        out->tension = k * d;
        out->slope = k;
        /* energy at 2*e1 is (2/3) k e1^2; the linear part adds k((e-e1)^2 - e1^2)/2 */
        out->energy = k * (TOE * TOE / PST_R(6.0) + PST_R(0.5) * d * d);
    }
}

int pst_fibre_law(pst_real stiffness, pst_real strain, pst_fibre_law_out *out)
{
    if (out == NULL) return PST_E_NULL;
    if (!pst_is_finite(stiffness) || !pst_is_finite(strain)) return PST_E_NONFINITE;
    if (!(stiffness >= PST_R(0.0) && stiffness <= PST_FIBRE_STIFFNESS_MAX)) return PST_E_RANGE;
    if (PST_M(fabs)(strain) > PST_FIBRE_STRAIN_MAX) return PST_E_RANGE;
    pst_law_eval(stiffness, strain, out);
    return PST_OK;
}

/* every coordinate within +-PST_COORD_MAX (finite already checked) */
static int coords_in_range(const pst_real v[3])
{
    return PST_M(fabs)(v[0]) <= PST_COORD_MAX && PST_M(fabs)(v[1]) <= PST_COORD_MAX &&
           PST_M(fabs)(v[2]) <= PST_COORD_MAX;
}

/* Unit normal of the plane through a, b and the centre; when a and b are
 * collinear with the centre, the plane through a and the global axis least
 * aligned with a (deterministic choice; any plane gives the same length). */
static void wrap_plane_normal(const pst_real a[3], const pst_real c[3], pst_real sc, pst_real na,
                              pst_real m[3])
{
    if (sc > PST_R(64.0) * PST_REAL_EPS * na * na) {
        pst_real inv = PST_R(1.0) / sc; /* one division, not three: this runs for every wrap-capable fibre */
        m[0] = c[0] * inv;
        m[1] = c[1] * inv;
        m[2] = c[2] * inv;
        return;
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
}

/* Unit direction of the path at end p (|p| = np, tangent length tp), pointing
 * away from the sphere, for a path in the plane with unit normal m.
 * toward = +1 for the end b (in-plane perpendicular b x m points to a),
 * -1 for the end a. */
static void tangent_direction(const pst_real p[3], pst_real np, pst_real tp, pst_real radius,
                              const pst_real m[3], pst_real toward, pst_real out[3])
{
    pst_real q[3];
    pst_real s = PST_R(1.0) / np;
    pst_real ph[3] = {p[0] * s, p[1] * s, p[2] * s};
    pst_cross3(ph, m, q); /* unit, in plane, perpendicular to p */
    out[0] = (tp * ph[0] - toward * radius * q[0]) * s;
    out[1] = (tp * ph[1] - toward * radius * q[1]) * s;
    out[2] = (tp * ph[2] - toward * radius * q[2]) * s;
}

int pst_path_wrap(const pst_real a[3], const pst_real b[3], pst_real radius, pst_path *out)
{
    pst_real d[3];
    pst_real na, nb, len;
    if (a == NULL || b == NULL || out == NULL) return PST_E_NULL;
    if (!pst_finite3(a) || !pst_finite3(b) || !pst_is_finite(radius)) return PST_E_NONFINITE;
    if (radius < PST_R(0.0) || radius > PST_COORD_MAX || !coords_in_range(a) || !coords_in_range(b))
        return PST_E_RANGE;
    na = pst_norm3(a);
    nb = pst_norm3(b);
    if (radius > PST_R(0.0) && (na <= radius || nb <= radius)) return PST_E_INSIDE;
    d[0] = b[0] - a[0];
    d[1] = b[1] - a[1];
    d[2] = b[2] - a[2];
    len = pst_norm3(d);
    if (!(len > PST_R(0.0))) return PST_E_GEOMETRY;
    if (radius > PST_R(0.0)) {
        pst_real c[3], sc, theta, alpha, beta;
        pst_cross3(a, b, c);
        sc = pst_norm3(c);
        theta = PST_M(atan2)(sc, pst_dot3(a, b));
        alpha = PST_M(acos)(radius / na);
        beta = PST_M(acos)(radius / nb);
        if (theta > alpha + beta) {
            pst_real m[3];
            pst_real tb = PST_M(sqrt)(nb * nb - radius * radius);
            pst_real ta = PST_M(sqrt)(na * na - radius * radius);
            wrap_plane_normal(a, c, sc, na, m);
            tangent_direction(b, nb, tb, radius, m, PST_R(1.0), out->dl_db);
            out->wrap_arc = radius * (theta - alpha - beta);
            out->length = ta + tb + out->wrap_arc;
            out->wrapped = 1;
            return PST_OK;
        }
    }
    out->length = len;
    out->dl_db[0] = d[0] / len;
    out->dl_db[1] = d[1] / len;
    out->dl_db[2] = d[2] / len;
    out->wrap_arc = PST_R(0.0);
    out->wrapped = 0;
    return PST_OK;
}

int pst_fibre_prepare(pst_fibre *f, pst_real radius)
{
    pst_real na, nb;
    if (f == NULL) return PST_E_NULL;
    if (!pst_finite3(f->origin) || !pst_finite3(f->insertion) || !pst_is_finite(radius))
        return PST_E_NONFINITE;
    if (radius < PST_R(0.0) || radius > PST_COORD_MAX || !coords_in_range(f->origin) ||
        !coords_in_range(f->insertion))
        return PST_E_RANGE;
    na = pst_norm3(f->origin);
    nb = pst_norm3(f->insertion);
    /* reject before writing: on error the fibre is left as it was */
    if (radius > PST_R(0.0) && (na <= radius || nb <= radius)) return PST_E_INSIDE;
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
    return PST_OK;
}

/* Error exit of pst_bundle_eval once tensions may have been written: clear them
 * so a caller never reads a partial or non-finite set (load stays untouched). */
static int bundle_fail(pst_real *tensions, unsigned n, int rc)
{
    if (tensions != NULL) {
        unsigned i;
        for (i = 0; i < n; i++) tensions[i] = PST_R(0.0);
    }
    return rc;
}

int pst_bundle_eval(const pst_fibre *fibres, unsigned n, const pst_rigid *pose,
                    pst_bundle_load *load, pst_real *tensions)
{
    unsigned i;
    int translated;
    pst_bundle_load acc = {{0, 0, 0}, {0, 0, 0}, 0};
    if (fibres == NULL || pose == NULL || load == NULL) return PST_E_NULL;
    if (n == 0 || n > 4096u) return PST_E_ARG;
    for (i = 0; i < 9; i++)
        if (!pst_is_finite(pose->rotation[i])) return PST_E_NONFINITE;
    if (!pst_finite3(pose->translation)) return PST_E_NONFINITE;
    translated = (pose->translation[0] != PST_R(0.0) || pose->translation[1] != PST_R(0.0) ||
                  pose->translation[2] != PST_R(0.0)) ? 1 : 0;
    for (i = 0; i < n; i++) { /* bound: n <= 4096 */
        const pst_fibre *f = &fibres[i];
        const pst_real *a = f->origin;
        pst_real b[3], c[3], d[3], grad_a[3], arm[3];
        pst_real len, inv_len, strain, ab;
        pst_fibre_law_out law;
        if (f->wraps != 0 && translated != 0) return bundle_fail(tensions, n, PST_E_ARG);
        /* the strain divides by it: never divide by zero (also catches NaN) */
        if (!(f->strain_length > PST_R(0.0))) return bundle_fail(tensions, n, PST_E_ARG);
        pst_mat_vec(pose->rotation, f->insertion, b);
        b[0] += pose->translation[0];
        b[1] += pose->translation[1];
        b[2] += pose->translation[2];
        ab = pst_dot3(a, b);
        pst_cross3(a, b, c);
        d[0] = b[0] - a[0];
        d[1] = b[1] - a[1];
        d[2] = b[2] - a[2];
        len = pst_norm3(d);
        if (!(len > PST_R(0.0))) return bundle_fail(tensions, n, PST_E_GEOMETRY);
        inv_len = PST_R(1.0) / len;
        /* straight: dL/da = -d/L and b x dL/db = (a x b)/L */
        grad_a[0] = -d[0] * inv_len;
        grad_a[1] = -d[1] * inv_len;
        grad_a[2] = -d[2] * inv_len;
        arm[0] = c[0] * inv_len;
        arm[1] = c[1] * inv_len;
        arm[2] = c[2] * inv_len;
        /* tangent - arc - tangent in the plane of a, b and the centre (unit
         * normal m): L = t_a + t_b + r (theta - wrap_angle), b x dL/db = r m,
         * dL/da = (t_a a/|a| + r (a/|a|) x m)/|a|, used when the chord would cut
         * the sphere. With PST_WRAP_FIXED_WORK it is computed for every fibre
         * that can wrap, whether or not this pose makes it wrap, so the work per
         * call does not depend on the pose or the head size. */
        if (f->wraps != 0 &&
            (PST_WRAP_FIXED_WORK || ab < f->cos_wrap * f->origin_norm * f->insertion_norm)) {
            pst_real m[3], q[3], wg[3], sc, wl, ia = PST_R(1.0) / f->origin_norm;
            pst_real ah[3] = {a[0] * ia, a[1] * ia, a[2] * ia};
            sc = pst_norm3(c);
            wrap_plane_normal(a, c, sc, f->origin_norm, m);
            pst_cross3(ah, m, q);
            wl = f->tangent_origin + f->tangent_insertion +
                 f->radius * (PST_M(atan2)(sc, ab) - f->wrap_angle);
            wg[0] = (f->tangent_origin * ah[0] + f->radius * q[0]) * ia;
            wg[1] = (f->tangent_origin * ah[1] + f->radius * q[1]) * ia;
            wg[2] = (f->tangent_origin * ah[2] + f->radius * q[2]) * ia;
            if (ab < f->cos_wrap * f->origin_norm * f->insertion_norm) {
                len = wl;
                grad_a[0] = wg[0];
                grad_a[1] = wg[1];
                grad_a[2] = wg[2];
                arm[0] = f->radius * m[0];
                arm[1] = f->radius * m[1];
                arm[2] = f->radius * m[2];
            }
        }
        strain = (len - f->slack_length) / f->strain_length;
        pst_law_eval(f->stiffness, strain, &law);
        /* fibre pulls B back along its path: force T dL/da on B, moment -T b x dL/db */
        acc.force[0] += law.tension * grad_a[0];
        acc.force[1] += law.tension * grad_a[1];
        acc.force[2] += law.tension * grad_a[2];
        acc.moment[0] -= law.tension * arm[0];
        acc.moment[1] -= law.tension * arm[1];
        acc.moment[2] -= law.tension * arm[2];
        acc.energy += law.energy * f->strain_length;
        if (tensions != NULL) tensions[i] = law.tension;
    }
    if (!pst_finite3(acc.force) || !pst_finite3(acc.moment) || !pst_is_finite(acc.energy))
        return bundle_fail(tensions, n, PST_E_NUMERIC);
    *load = acc;
    return PST_OK;
}
