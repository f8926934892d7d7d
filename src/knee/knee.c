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
    memset(&f, 0, sizeof f);
    memcpy(f.origin, b->femur, sizeof f.origin);
    memcpy(f.insertion, b->tibia, sizeof f.insertion);
    f.slack_length = b->slack_length;
    f.strain_length = b->slack_length; /* strain = L / L0 - 1 */
    f.stiffness = b->stiffness;
    f.group = b->structure;
    if ((rc = pst_fibre_prepare(&f, PST_R(0.0))) != PST_OK) return rc; /* straight path */
    PST_ASSERT(knee->n_bundles < (unsigned)PST_KNEE_MAX_BUNDLES);
    knee->fibre[knee->n_bundles++] = f;
    return PST_OK;
}

static int knee_compartment_ok(const pst_knee_compartment *c)
{
    int rc;
    if ((rc = knee_coord_ok(c->femur_centre)) != PST_OK || (rc = knee_coord_ok(c->insert_centre)) != PST_OK)
        return rc;
    if (!pst_is_finite(c->femur_radius) || !pst_is_finite(c->insert_radius)) return PST_E_NONFINITE;
    if (!(c->femur_radius > PST_R(0.0)) || !(c->insert_radius > c->femur_radius) ||
        c->insert_radius > PST_KNEE_COORD_MAX)
        return PST_E_RANGE;
    return PST_OK;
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
    for (c = 0; c < 2; c++) { /* F = pi K R* d^2 for a sphere in a spherical dish (conforming) */
        const pst_knee_compartment *m = &imp->compartment[c];
        pst_real rstar = m->femur_radius * m->insert_radius / (m->insert_radius - m->femur_radius);
        knee->foundation[c] = PST_PI * k * rstar;
    }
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
    return pst_knee_set_implant(knee, &pst_knee_anchor_implant);
}

int pst_knee_mirror(pst_knee *knee)
{
    unsigned i;
    int c;
    if (knee == NULL) return PST_E_NULL;
    for (i = 0; i < knee->n_bundles && i < (unsigned)PST_KNEE_MAX_BUNDLES; i++) {
        knee->fibre[i].origin[2] = -knee->fibre[i].origin[2];
        knee->fibre[i].insertion[2] = -knee->fibre[i].insertion[2];
    }
    for (c = 0; c < 2; c++) {
        knee->implant.compartment[c].femur_centre[2] = -knee->implant.compartment[c].femur_centre[2];
        knee->implant.compartment[c].insert_centre[2] = -knee->implant.compartment[c].insert_centre[2];
    }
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

int pst_knee_conformity(const pst_knee_implant *imp, pst_real ratio[2])
{
    int c;
    if (imp == NULL || ratio == NULL) return PST_E_NULL;
    if (pst_overlaps(ratio, 2 * sizeof *ratio, imp, sizeof *imp)) return PST_E_ARG;
    for (c = 0; c < 2; c++) {
        int rc = knee_compartment_ok(&imp->compartment[c]);
        if (rc != PST_OK) return rc;
    }
    for (c = 0; c < 2; c++)
        ratio[c] = imp->compartment[c].femur_radius / imp->compartment[c].insert_radius;
    return PST_OK;
}
