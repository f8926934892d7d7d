/* eval.c - the knee at one pose: ligament bundles (pst_bundle_eval), the
 * elastic-foundation contact of each compartment, the external loads, and
 * their generalised load on the five free coordinates. */
#include <string.h>

#include "knee/knee.h"

/* Contact of one compartment, femoral frame: a sphere (centre cf, radius rf)
 * in a dish (centre ci = R ci_T + t, radius ri). Overlap d = |ci - cf| + rf - ri;
 * force foundation * d^2 on the tibia along -n, n = (ci - cf) / |ci - cf|, its
 * line of action through both centres. A dish centre below the condyle's
 * (along the tibial axis) is no contact; its overlap is reported as
 * -(|d| + 1) mm. */
static void knee_contact_eval(const pst_knee *knee, int c, const pst_rigid *pose, pst_real force[3],
                         pst_real moment[3], pst_knee_state *st)
{
    const pst_knee_compartment *m = &knee->implant.compartment[c];
    pst_real ci[3], n[3], dist, d, f = PST_R(0.0);
    int j;
    pst_mat_vec(pose->rotation, m->insert_centre, ci);
    for (j = 0; j < 3; j++) n[j] = ci[j] + pose->translation[j] - m->femur_centre[j];
    dist = pst_norm3(n);
    d = dist + m->femur_radius - m->insert_radius;
    if (dist > PST_R(0.0)) {
        for (j = 0; j < 3; j++) n[j] /= dist;
    } else {
        n[0] = PST_R(0.0); n[1] = PST_R(1.0); n[2] = PST_R(0.0);
    }
    /* the dish is the part of its sphere below the centre: contact only with
     * the dish centre above the condyle's along the tibial axis (column 1 of R) */
    if (n[0] * pose->rotation[1] + n[1] * pose->rotation[4] + n[2] * pose->rotation[7] <= PST_R(0.0))
        d = -PST_M(fabs)(d) - PST_R(1.0);
    if (d > PST_R(0.0)) f = knee->foundation[c] * d * d;
    for (j = 0; j < 3; j++) force[j] = -f * n[j];
    pst_cross3(m->femur_centre, force, moment);
    if (st != NULL) {
        pst_real p[3], rt[9];
        int i;
        for (j = 0; j < 3; j++) /* mid-overlap point on the line of centres, femoral frame */
            p[j] = m->femur_centre[j] - (m->femur_radius - PST_R(0.5) * d) * n[j] - pose->translation[j];
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) rt[3 * i + j] = pose->rotation[3 * j + i];
        pst_mat_vec(rt, p, st->contact_centre[c]);
        st->contact_force[c] = f;
        st->overlap[c] = d;
    }
}

/* External loads as a force at the tibial origin and a pure moment (femoral frame). */
static void knee_load_eval(const pst_real rot[9], pst_real phi, const pst_knee_iload *l, pst_real force[3],
                      pst_real moment[3])
{
    const pst_real floating[3] = {PST_M(cos)(phi), -PST_M(sin)(phi), PST_R(0.0)}; /* Rz(-phi) x */
    int j;
    for (j = 0; j < 3; j++) {
        /* tibial axes are the columns of rot */
        force[j] = l->compression * rot[3 * j + 1] + l->ap * rot[3 * j] + l->ml * rot[3 * j + 2];
        moment[j] = l->vv * floating[j] + l->ie * rot[3 * j + 1];
    }
}

static void knee_structure_sums(const pst_knee *knee, pst_knee_state *st)
{
    unsigned i;
    for (i = 0; i < (unsigned)PST_KNEE_STRUCTURES; i++) st->structure_force[i] = PST_R(0.0);
    for (i = 0; i < knee->n_bundles; i++) {
        int g = knee->fibre[i].group;
        if (g >= 0 && g < PST_KNEE_STRUCTURES) st->structure_force[g] += st->tension[i];
    }
}

int pst_knee_residual(const pst_knee *knee, pst_real phi, const pst_real q[PST_KNEE_DOF],
                      const pst_knee_iload *load, pst_real res[PST_KNEE_DOF], pst_knee_state *st)
{
    pst_rigid pose;
    pst_bundle_load lig = {{0, 0, 0}, {0, 0, 0}, 0};
    pst_real f[3], m[3], cf[3], cm[3], mt[3], wa[3], wr[3];
    int c, j;
    PST_ASSERT(knee->n_bundles <= (unsigned)PST_KNEE_MAX_BUNDLES && knee->foundation[0] > PST_R(0.0));
    pst_knee_rotation(phi, q[0], q[1], pose.rotation);
    for (j = 0; j < 3; j++) pose.translation[j] = q[2 + j];
    if (knee->n_bundles > 0) {
        int rc = pst_bundle_eval(knee->fibre, knee->n_bundles, &pose, &lig, st != NULL ? st->tension : NULL);
        if (rc != PST_OK) return rc;
    }
    knee_load_eval(pose.rotation, phi, load, f, m);
    pst_cross3(pose.translation, f, mt); /* the load's force acts at the tibial origin t */
    for (j = 0; j < 3; j++) {
        m[j] += mt[j] + lig.moment[j];
        f[j] += lig.force[j];
    }
    for (c = 0; c < 2; c++) {
        knee_contact_eval(knee, c, &pose, cf, cm, st);
        for (j = 0; j < 3; j++) { f[j] += cf[j]; m[j] += cm[j]; }
    }
    /* rotations are about axes through t: moment about t = m - t x f */
    pst_cross3(pose.translation, f, mt);
    for (j = 0; j < 3; j++) mt[j] = m[j] - mt[j];
    wa[0] = PST_M(cos)(phi); wa[1] = -PST_M(sin)(phi); wa[2] = PST_R(0.0);
    for (j = 0; j < 3; j++) wr[j] = pose.rotation[3 * j + 1];
    res[0] = pst_dot3(wa, mt);
    res[1] = pst_dot3(wr, mt);
    for (j = 0; j < 3; j++) res[2 + j] = f[j];
    for (j = 0; j < PST_KNEE_DOF; j++)
        if (!pst_is_finite(res[j])) return PST_E_NUMERIC;
    if (st != NULL) knee_structure_sums(knee, st);
    return PST_OK;
}
