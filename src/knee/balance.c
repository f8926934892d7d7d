/* SPDX-License-Identifier: BSD-3-Clause */
/* balance.c - medial and lateral gaps under distraction, the balance at 0
 * and 90 degrees (gaps, VV laxity, ligament and contact forces), the
 * femoral-component realignments of the dissertation's Table 6.2 and the
 * what-if search for the largest one at which the knee does not dislocate. */
#include <string.h>

#include "knee/knee.h"

#define KNEE_WHATIF_FLEX_STEP 10 /* degrees: the dislocation check flexes 0..120 in these steps */
#define KNEE_REALIGN_LIMIT PST_R(10.0)
#define KNEE_GAP_RAMP 8 /* compression steps from +200 N to the distraction */

/* The unloaded 200 N balance at `flexion` (forces into b at row f), then the
 * distracted pose reached from it (gaps), then the VV row. */
static int knee_balance_at(const pst_knee *knee, pst_real flexion, int f, pst_knee_balance *b)
{
    pst_knee_loads l = {PST_KNEE_LAXITY_COMPRESSION, 0, 0, 0, 0};
    pst_knee_state st;
    pst_knee_coords start;
    int c, rc = pst_knee_solve(knee, flexion, &l, NULL, &st);
    if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
    if (st.converged == 0) b->failed++;
    memcpy(b->structure_force[f], st.structure_force, sizeof b->structure_force[f]);
    b->contact_force[f][0] = st.contact_force[0];
    b->contact_force[f][1] = st.contact_force[1];
    /* the distraction reached in KNEE_GAP_RAMP steps from the 200 N balance,
     * each solve from the previous pose (ligaments take over from the contact) */
    for (c = 1; c <= KNEE_GAP_RAMP; c++) { /* bound: KNEE_GAP_RAMP */
        start = st.coords;
        l.compression = PST_KNEE_LAXITY_COMPRESSION -
                        (PST_KNEE_LAXITY_COMPRESSION + PST_KNEE_GAP_DISTRACTION) * (pst_real)c / (pst_real)KNEE_GAP_RAMP;
        rc = pst_knee_solve(knee, flexion, &l, &start, &st);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return rc; /* an unconverged step goes on from its iterate */
    }
    if (st.converged == 0) b->failed++;
    for (c = 0; c < 2; c++) b->gap[f][c] = -st.overlap[c];
    {
        int ok[PST_KNEE_LAXITY_STEPS];
        rc = pst_knee_laxity_row(knee, flexion, 1, PST_R(1.0), b->vv_deg[f], ok, &b->failed);
    }
    return rc;
}

int pst_knee_balance_eval(const pst_knee *knee, pst_knee_balance *out)
{
    int f;
    if (knee == NULL || out == NULL) return PST_E_NULL;
    memset(out, 0, sizeof *out); /* filled in place */
    for (f = 0; f < PST_KNEE_BALANCE_FLEXIONS; f++) {
        int rc = knee_balance_at(knee, PST_R(90.0) * (pst_real)f, f, out);
        if (rc != PST_OK) return rc;
    }
    return out->failed == 0 ? PST_OK : PST_E_UNREACHED;
}

/* Row-major rotations about x and y. */
static void knee_rot_x(pst_real a, pst_real m[9])
{
    pst_real c = PST_M(cos)(a), s = PST_M(sin)(a);
    const pst_real r[9] = {1, 0, 0, 0, c, -s, 0, s, c};
    memcpy(m, r, sizeof r);
}

static void knee_rot_y(pst_real a, pst_real m[9])
{
    pst_real c = PST_M(cos)(a), s = PST_M(sin)(a);
    const pst_real r[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
    memcpy(m, r, sizeof r);
}

/* Rotation r about pivot p composed after the placement (rot, t) (knee.h). */
void pst_knee_about(const pst_real r[9], const pst_real p[3], pst_real rot[9], pst_real t[3])
{
    pst_real nr[9], nt[3], rp[3];
    int i, j, k;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) {
            nr[3 * i + j] = PST_R(0.0);
            for (k = 0; k < 3; k++) nr[3 * i + j] += r[3 * i + k] * rot[3 * k + j];
        }
    pst_mat_vec(r, t, nt);
    pst_mat_vec(r, p, rp);
    for (i = 0; i < 3; i++) t[i] = nt[i] + p[i] - rp[i];
    memcpy(rot, nr, sizeof nr);
}

/* Surface point of compartment c, as designed, facing the tibia at `deg` degrees (knee.h). */
void pst_knee_design_point(const pst_knee *knee, int c, pst_real deg, pst_real p[3])
{
    pst_knee_surface s;
    pst_knee_surface_design(knee, c, deg * PST_DEG, &s);
    p[0] = s.centre[0] - s.rs * PST_M(sin)(deg * PST_DEG);
    p[1] = s.centre[1] - s.rs * PST_M(cos)(deg * PST_DEG);
    p[2] = s.centre[2];
}

int pst_knee_realign(pst_knee *knee, int kind, pst_real amount)
{
    pst_real r[9], p[3], a, s;
    int piv;
    if (knee == NULL) return PST_E_NULL;
    if (kind < 0 || kind >= PST_KNEE_REALIGNMENTS || !(knee->foundation[0][0] > PST_R(0.0))) return PST_E_ARG;
    if (!pst_is_finite(amount)) return PST_E_NONFINITE;
    if (amount < PST_R(0.0) || amount > KNEE_REALIGN_LIMIT) return PST_E_RANGE;
    memset(&knee->component, 0, sizeof knee->component);
    knee->component.rotation[0] = knee->component.rotation[4] = knee->component.rotation[8] = PST_R(1.0);
    if (kind == PST_KNEE_REALIGN_NONE) return PST_OK;
    if (kind == PST_KNEE_REALIGN_BICONDYLAR_SLACK) {
        knee->component.translation[0] = amount; /* anterior */
        knee->component.translation[1] = amount; /* superior */
        return PST_OK;
    }
    /* right knee, medial slack: the pivots on the lateral condyle, +x rotation
     * raises the medial condyle, -y rotation brings its posterior condyle forward;
     * lateral slack and a left knee flip the signs */
    s = (pst_real)knee->side * (kind == PST_KNEE_REALIGN_MEDIAL_SLACK ? PST_R(1.0) : PST_R(-1.0));
    piv = kind == PST_KNEE_REALIGN_MEDIAL_SLACK ? PST_KNEE_LATERAL : PST_KNEE_MEDIAL;
    a = amount * PST_DEG;
    pst_knee_design_point(knee, piv, PST_R(0.0), p);
    knee_rot_x(s * a, r);
    pst_knee_about(r, p, knee->component.rotation, knee->component.translation);
    pst_knee_design_point(knee, piv, PST_R(90.0), p);
    knee_rot_y(-s * a, r);
    pst_knee_about(r, p, knee->component.rotation, knee->component.translation);
    return PST_OK;
}

/* The dissertation's dislocation check: flexion 0..120 in
 * KNEE_WHATIF_FLEX_STEP steps under the protocol's compression, continued,
 * and the VV laxity rows at 0 and 90 degrees; *stable = 1 when every solve
 * converges. */
static int knee_stable(const pst_knee *knee, int *stable)
{
    pst_knee_loads l = {PST_KNEE_LAXITY_COMPRESSION, 0, 0, 0, 0};
    pst_knee_state st;
    pst_knee_coords last;
    pst_real vv[PST_KNEE_LAXITY_STEPS];
    int ok[PST_KNEE_LAXITY_STEPS], f, failed = 0;
    *stable = 0;
    for (f = 0; f <= 120; f += KNEE_WHATIF_FLEX_STEP) { /* bound: 13 */
        int rc = pst_knee_solve_from(knee, (pst_real)f, &l, f == 0 ? NULL : &last, &st);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
        if (st.converged == 0) return PST_OK;
        last = st.coords;
    }
    for (f = 0; f < PST_KNEE_BALANCE_FLEXIONS; f++) {
        int rc = pst_knee_laxity_row(knee, PST_R(90.0) * (pst_real)f, 1, PST_R(1.0), vv, ok, &failed);
        if (rc != PST_OK) return rc;
    }
    *stable = failed == 0;
    return PST_OK;
}

int pst_knee_whatif_eval(const pst_knee *knee, int kind, pst_knee *work, pst_knee_whatif *out)
{
    int n, rc;
    if (knee == NULL || work == NULL || out == NULL) return PST_E_NULL;
    if (kind <= PST_KNEE_REALIGN_NONE || kind >= PST_KNEE_REALIGNMENTS || work == knee) return PST_E_ARG;
    memset(out, 0, sizeof *out); /* filled in place */
    out->kind = kind;
    for (n = 0; n < 8; n++) { /* bound: 8 amounts, 4.0 down to 0.5 */
        pst_real amount = PST_KNEE_REALIGN_MAX - PST_KNEE_REALIGN_STEP * (pst_real)n;
        int stable;
        *work = *knee;
        if ((rc = pst_knee_realign(work, kind, amount)) != PST_OK) return rc;
        out->tried++;
        if ((rc = knee_stable(work, &stable)) != PST_OK) return rc;
        if (stable == 0) continue;
        rc = pst_knee_balance_eval(work, &out->balance);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
        out->amount = amount;
        break;
    }
    if (out->amount == PST_R(0.0)) {
        *work = *knee;
        if ((rc = pst_knee_realign(work, PST_KNEE_REALIGN_NONE, PST_R(0.0))) != PST_OK) return rc;
        rc = pst_knee_balance_eval(work, &out->balance);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
    }
    return PST_OK;
}
