/* SPDX-License-Identifier: BSD-3-Clause */
/* knee.c - a knee's bundles and implant, the anchor knee, the mirror image,
 * the Grood-Suntay pose and the conformity ratio. */
#include <string.h>

#include "knee/knee.h"
#include "knee_tables.h"

static int knee_coord_ok(const pst_real v[3])
{
    if (!pst_finite3(v)) return PST_E_NONFINITE;
    if (PST_M(fabs)(v[0]) > PST_KNEE_COORD_MAX || PST_M(fabs)(v[1]) > PST_KNEE_COORD_MAX ||
        PST_M(fabs)(v[2]) > PST_KNEE_COORD_MAX)
        return PST_E_RANGE;
    return PST_OK;
}

int pst_knee_init(pst_knee *knee, int side)
{
    if (knee == NULL) return PST_E_NULL;
    if (side != 1 && side != -1) return PST_E_ARG;
    memset(knee, 0, sizeof *knee);
    knee->side = side;
    knee->component.rotation[0] = knee->component.rotation[4] = knee->component.rotation[8] = PST_R(1.0);
    return PST_OK;
}

int pst_knee_add_bundle(pst_knee *knee, const pst_knee_bundle *b)
{
    pst_fibre f;
    int rc;
    if (knee == NULL || b == NULL) return PST_E_NULL;
    if (knee->n_bundles >= (unsigned)PST_KNEE_MAX_BUNDLES) return PST_E_ARG;
    if (b->structure < 0 || b->structure >= PST_KNEE_STRUCTURES) return PST_E_ARG;
    if ((rc = knee_coord_ok(b->femur)) != PST_OK || (rc = knee_coord_ok(b->tibia)) != PST_OK) return rc;
    if (!pst_is_finite(b->stiffness) || !pst_is_finite(b->slack_length)) return PST_E_NONFINITE;
    if (b->stiffness < PST_R(0.0) || b->stiffness > PST_FIBRE_STIFFNESS_MAX) return PST_E_RANGE;
    if (!(b->slack_length > PST_R(0.0)) || b->slack_length > PST_R(4.0) * PST_KNEE_COORD_MAX)
        return PST_E_RANGE;
    memset(&f, 0, sizeof f); /* the core's checks of a straight fibre, as the hip's */
    memcpy(f.origin, b->femur, sizeof f.origin);
    memcpy(f.insertion, b->tibia, sizeof f.insertion);
    f.slack_length = f.strain_length = b->slack_length;
    f.stiffness = b->stiffness;
    if ((rc = pst_fibre_prepare(&f, PST_R(0.0))) != PST_OK) return rc; /* straight path */
    PST_ASSERT(knee->n_bundles < (unsigned)PST_KNEE_MAX_BUNDLES);
    knee->bundle[knee->n_bundles++] = *b;
    return PST_OK;
}

static int knee_compartment_ok(const pst_knee_compartment *c)
{
    int rc, k;
    if ((rc = knee_coord_ok(c->femur_centre)) != PST_OK || (rc = knee_coord_ok(c->insert_centre)) != PST_OK)
        return rc;
    if (!pst_is_finite(c->femur_coronal) || !pst_is_finite(c->insert_radius) || !pst_is_finite(c->insert_coronal))
        return PST_E_NONFINITE;
    for (k = 0; k < PST_KNEE_ARCS; k++)
        if (!pst_is_finite(c->femur_radius[k]) || !pst_is_finite(c->arc_end[k])) return PST_E_NONFINITE;
    if (c->n_arcs < 1 || c->n_arcs > PST_KNEE_ARCS) return PST_E_RANGE;
    if (!(c->femur_coronal > PST_R(0.0)) || !(c->insert_coronal > c->femur_coronal) ||
        c->insert_coronal > c->insert_radius || c->insert_radius > PST_KNEE_COORD_MAX)
        return PST_E_RANGE;
    for (k = 0; k < c->n_arcs; k++) { /* bound: PST_KNEE_ARCS */
        if (c->femur_radius[k] < c->femur_coronal || !(c->insert_radius > c->femur_radius[k])) return PST_E_RANGE;
        if (k + 1 < c->n_arcs &&
            (c->arc_end[k] > PST_KNEE_FLEXION_MAX || !(c->arc_end[k] > (k == 0 ? PST_R(0.0) : c->arc_end[k - 1]))))
            return PST_E_RANGE;
    }
    return PST_OK;
}

/* Arc centres (tangent arcs: c_{k+1} = c_k + (R_k - R_{k+1}) n(end_k), n the
 * outward normal at the joint's angle) and foundation constants
 * pi K sqrt(Rs* Rc*), R* = R_f R_i / (R_i - R_f) per direction. */
static void knee_arcs(pst_knee *knee, int c, pst_real k_found)
{
    const pst_knee_compartment *m = &knee->implant.compartment[c];
    pst_real rc = m->femur_coronal * m->insert_coronal / (m->insert_coronal - m->femur_coronal);
    int k;
    knee->arc_centre[c][0][0] = m->femur_centre[0];
    knee->arc_centre[c][0][1] = m->femur_centre[1];
    for (k = 0; k < PST_KNEE_ARCS; k++) { /* bound: PST_KNEE_ARCS */
        pst_real rs;
        if (k >= m->n_arcs) {
            knee->arc_centre[c][k][0] = knee->arc_centre[c][k][1] = knee->foundation[c][k] = PST_R(0.0);
            continue;
        }
        if (k > 0) {
            pst_real e = m->arc_end[k - 1] * PST_DEG, dr = m->femur_radius[k - 1] - m->femur_radius[k];
            knee->arc_centre[c][k][0] = knee->arc_centre[c][k - 1][0] - dr * PST_M(sin)(e);
            knee->arc_centre[c][k][1] = knee->arc_centre[c][k - 1][1] - dr * PST_M(cos)(e);
        }
        rs = m->femur_radius[k] * m->insert_radius / (m->insert_radius - m->femur_radius[k]);
        knee->foundation[c][k] = PST_PI * k_found * PST_M(sqrt)(rs * rc);
    }
}

void pst_knee_surface_design(const pst_knee *knee, int c, pst_real phi, pst_knee_surface *s)
{
    const pst_knee_compartment *m = &knee->implant.compartment[c];
    pst_real deg = phi / PST_DEG;
    int k = 0;
    while (k + 1 < m->n_arcs && k + 1 < PST_KNEE_ARCS && !(deg < m->arc_end[k])) k++; /* bound: PST_KNEE_ARCS */
    s->centre[0] = knee->arc_centre[c][k][0];
    s->centre[1] = knee->arc_centre[c][k][1];
    s->centre[2] = m->femur_centre[2];
    s->axis[0] = s->axis[1] = PST_R(0.0);
    s->axis[2] = PST_R(1.0);
    s->rs = m->femur_radius[k];
    s->rc = m->femur_coronal;
    s->ri = m->insert_radius;
    s->ric = m->insert_coronal;
    s->foundation = knee->foundation[c][k];
}

void pst_knee_surface_at(const pst_knee *knee, int c, pst_real phi, pst_knee_surface *s)
{
    const pst_real *r = knee->component.rotation;
    pst_real local[3];
    int j;
    pst_knee_surface_design(knee, c, phi, s);
    memcpy(local, s->centre, sizeof local);
    pst_mat_vec(r, local, s->centre);
    for (j = 0; j < 3; j++) {
        s->centre[j] += knee->component.translation[j];
        s->axis[j] = r[3 * j + 2];
    }
}

int pst_knee_set_implant(pst_knee *knee, const pst_knee_implant *imp)
{
    pst_real nu, k;
    int c;
    if (knee == NULL || imp == NULL) return PST_E_NULL;
    for (c = 0; c < 2; c++) {
        int rc = knee_compartment_ok(&imp->compartment[c]);
        if (rc != PST_OK) return rc;
    }
    if (!pst_is_finite(imp->modulus) || !pst_is_finite(imp->poisson) || !pst_is_finite(imp->thickness))
        return PST_E_NONFINITE;
    if (!(imp->modulus > PST_R(0.0)) || imp->modulus > PST_R(1e6) || !(imp->poisson >= PST_R(0.0)) ||
        !(imp->poisson < PST_R(0.5)) || !(imp->thickness > PST_R(0.0)) || imp->thickness > PST_R(1e3))
        return PST_E_RANGE;
    nu = imp->poisson;
    k = (PST_R(1.0) - nu) * imp->modulus / ((PST_R(1.0) + nu) * (PST_R(1.0) - PST_R(2.0) * nu) * imp->thickness);
    knee->implant = *imp;
    memset(&knee->component, 0, sizeof knee->component); /* a new component sits as designed */
    knee->component.rotation[0] = knee->component.rotation[4] = knee->component.rotation[8] = PST_R(1.0);
    for (c = 0; c < 2; c++) knee_arcs(knee, c, k);
    return PST_OK;
}

int pst_knee_anchor_bundle(unsigned i, pst_knee_bundle *out)
{
    if (out == NULL) return PST_E_NULL;
    if (i >= (unsigned)PST_KNEE_ANCHOR_BUNDLES) return PST_E_ARG;
    *out = pst_knee_anchor_table[i];
    return PST_OK;
}

int pst_knee_anchor(pst_knee *knee)
{
    unsigned i;
    int rc;
    if (knee == NULL) return PST_E_NULL;
    if (PST_KNEE_MAX_BUNDLES < PST_KNEE_ANCHOR_BUNDLES) return PST_E_ARG;
    if ((rc = pst_knee_init(knee, 1)) != PST_OK) return rc;
    for (i = 0; i < (unsigned)PST_KNEE_ANCHOR_BUNDLES; i++) /* bound: 89 */
        if ((rc = pst_knee_add_bundle(knee, &pst_knee_anchor_table[i])) != PST_OK) return rc;
    return pst_knee_set_implant(knee, &pst_knee_design_table[PST_KNEE_DESIGN_ANCHOR]);
}

int pst_knee_mirror(pst_knee *knee)
{
    unsigned i;
    int c;
    if (knee == NULL) return PST_E_NULL;
    for (i = 0; i < knee->n_bundles && i < (unsigned)PST_KNEE_MAX_BUNDLES; i++) {
        knee->bundle[i].femur[2] = -knee->bundle[i].femur[2];
        knee->bundle[i].tibia[2] = -knee->bundle[i].tibia[2];
    }
    for (c = 0; c < 2; c++) {
        knee->implant.compartment[c].femur_centre[2] = -knee->implant.compartment[c].femur_centre[2];
        knee->implant.compartment[c].insert_centre[2] = -knee->implant.compartment[c].insert_centre[2];
    }
    /* the component's placement as seen in the mirror: M R M, M t (M: z -> -z) */
    for (c = 0; c < 9; c++)
        if ((c % 3 == 2) != (c / 3 == 2)) knee->component.rotation[c] = -knee->component.rotation[c];
    knee->component.translation[2] = -knee->component.translation[2];
    knee->side = -knee->side;
    return PST_OK;
}

void pst_knee_rotation(pst_real phi, pst_real a, pst_real r, pst_real m[9])
{
    pst_real cf = PST_M(cos)(phi), sf = -PST_M(sin)(phi); /* Rz(-phi) */
    pst_real ca = PST_M(cos)(a), sa = PST_M(sin)(a), cr = PST_M(cos)(r), sr = PST_M(sin)(r);
    /* Rx(a) Ry(r) */
    const pst_real xy[9] = {cr, PST_R(0.0), sr, sa * sr, ca, -sa * cr, -ca * sr, sa, ca * cr};
    int j;
    for (j = 0; j < 3; j++) {
        m[j] = cf * xy[j] - sf * xy[3 + j];
        m[3 + j] = sf * xy[j] + cf * xy[3 + j];
        m[6 + j] = xy[6 + j];
    }
}

int pst_knee_pose(int side, const pst_knee_coords *q, pst_rigid *out)
{
    pst_real s;
    if (q == NULL || out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, q)) return PST_E_ARG;
    if (side != 1 && side != -1) return PST_E_ARG;
    if (!pst_is_finite(q->flexion) || !pst_is_finite(q->vv) || !pst_is_finite(q->ie) ||
        !pst_is_finite(q->ap) || !pst_is_finite(q->si) || !pst_is_finite(q->ml))
        return PST_E_NONFINITE;
    if (q->flexion < PST_KNEE_FLEXION_MIN || q->flexion > PST_KNEE_FLEXION_MAX ||
        PST_M(fabs)(q->vv) > PST_R(90.0) || PST_M(fabs)(q->ie) > PST_R(90.0) ||
        PST_M(fabs)(q->ap) > PST_KNEE_COORD_MAX || PST_M(fabs)(q->si) > PST_KNEE_COORD_MAX ||
        PST_M(fabs)(q->ml) > PST_KNEE_COORD_MAX)
        return PST_E_RANGE;
    s = (pst_real)side;
    pst_knee_rotation(q->flexion * PST_DEG, s * q->vv * PST_DEG, s * q->ie * PST_DEG, out->rotation);
    out->translation[0] = q->ap;
    out->translation[1] = q->si;
    out->translation[2] = s * q->ml;
    return PST_OK;
}

int pst_knee_conformity(const pst_knee_implant *imp, pst_real flexion, pst_real sagittal[2], pst_real coronal[2])
{
    pst_real s[2], co[2];
    int c;
    if (imp == NULL || sagittal == NULL || coronal == NULL) return PST_E_NULL;
    if (!pst_is_finite(flexion)) return PST_E_NONFINITE;
    if (flexion < PST_KNEE_FLEXION_MIN || flexion > PST_KNEE_FLEXION_MAX) return PST_E_RANGE;
    if (pst_overlaps(sagittal, 2 * sizeof *sagittal, imp, sizeof *imp) ||
        pst_overlaps(coronal, 2 * sizeof *coronal, imp, sizeof *imp) ||
        pst_overlaps(sagittal, 2 * sizeof *sagittal, coronal, 2 * sizeof *coronal))
        return PST_E_ARG;
    for (c = 0; c < 2; c++) { /* both compartments checked before anything is written */
        const pst_knee_compartment *m = &imp->compartment[c];
        int k = 0, rc = knee_compartment_ok(m);
        if (rc != PST_OK) return rc;
        while (k + 1 < m->n_arcs && !(flexion < m->arc_end[k])) k++; /* bound: n_arcs <= PST_KNEE_ARCS */
        s[c] = m->femur_radius[k] / m->insert_radius;
        co[c] = m->femur_coronal / m->insert_coronal;
    }
    for (c = 0; c < 2; c++) {
        sagittal[c] = s[c];
        coronal[c] = co[c];
    }
    return PST_OK;
}

int pst_knee_design(int design, pst_knee_implant *out)
{
    if (out == NULL) return PST_E_NULL;
    if (design < 0 || design >= PST_KNEE_DESIGNS) return PST_E_ARG;
    *out = pst_knee_design_table[design];
    return PST_OK;
}
