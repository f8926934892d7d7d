/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_model.c - the knee as a least-squares model: structure parameters
 * onto bundles, and measured rows answered by equilibrium solves continued
 * outwards from the unloaded balance (as the laxity protocol does). */
#include <string.h>

#include "infer/knee_model.h"
#include "knee/knee.h"

static pst_real load_max(int protocol)
{
    return protocol == PST_KNEE_PROTOCOL_VV ? PST_KNEE_CALIB_VV_LOAD_MAX : PST_KNEE_CALIB_AP_LOAD_MAX;
}

int pst_knee_rows_check(const pst_knee_observation *obs, unsigned n, unsigned *bad)
{
    unsigned i;
    for (i = 0; i < n; i++) { /* bound: n */
        const pst_knee_observation *o = &obs[i];
        int rc = PST_OK;
        if ((o->protocol != PST_KNEE_PROTOCOL_VV && o->protocol != PST_KNEE_PROTOCOL_AP) ||
            (o->pcl_resected != 0 && o->pcl_resected != 1))
            rc = PST_E_ARG;
        else if (!pst_is_finite(o->flexion_deg) || !pst_is_finite(o->load) || !pst_is_finite(o->response))
            rc = PST_E_NONFINITE;
        else if (o->flexion_deg < PST_R(0.0) || o->flexion_deg > PST_KNEE_CALIB_FLEXION_MAX ||
                 PST_M(fabs)(o->load) > load_max(o->protocol) ||
                 PST_M(fabs)(o->response) > PST_KNEE_CALIB_RESPONSE_MAX)
            rc = PST_E_RANGE;
        if (rc != PST_OK) {
            if (bad != NULL) *bad = i;
            return rc;
        }
    }
    return PST_OK;
}

/* Solve order: PCL state, protocol, flexion, then the non-negative loads
 * ascending, then the negative ones by ascending magnitude. */
static int row_before(const pst_knee_observation *a, const pst_knee_observation *b)
{
    int na = a->load < PST_R(0.0), nb = b->load < PST_R(0.0);
    if (a->pcl_resected != b->pcl_resected) return a->pcl_resected < b->pcl_resected;
    if (a->protocol != b->protocol) return a->protocol < b->protocol;
    if (a->flexion_deg != b->flexion_deg) return a->flexion_deg < b->flexion_deg;
    if (na != nb) return na < nb;
    return PST_M(fabs)(a->load) < PST_M(fabs)(b->load);
}

static int same_group(const pst_knee_observation *a, const pst_knee_observation *b)
{
    return a->pcl_resected == b->pcl_resected && a->protocol == b->protocol &&
           a->flexion_deg == b->flexion_deg;
}

/* The bundle's length at the reference pose (all joint coordinates 0: the
 * tibial frame on the femoral one), its femoral attachment moved by off
 * (NULL: none). */
static pst_real ref_length_at(const pst_knee_bundle *b, const pst_real *off)
{
    pst_real d[3];
    int j;
    for (j = 0; j < 3; j++) d[j] = b->femur[j] + (off != NULL ? off[j] : PST_R(0.0)) - b->tibia[j];
    return PST_M(sqrt)(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

pst_real pst_knee_ref_prestrain(const pst_knee_bundle *b)
{
    return ref_length_at(b, NULL) / b->slack_length - PST_R(1.0);
}

static int any_offset(const pst_real *off)
{
    return off != NULL && (off[0] != PST_R(0.0) || off[1] != PST_R(0.0) || off[2] != PST_R(0.0));
}

int pst_knee_model_bundle(const pst_knee_bundle *b, pst_real ref_prestrain, pst_real logk, pst_real shift,
                          const pst_real *offset, int pcl_resected, pst_knee_bundle *out)
{
    int moved = any_offset(offset), j;
    pst_real denom = PST_R(1.0) + ref_prestrain + shift;
    *out = *b;
    for (j = 0; moved && j < 3; j++) out->femur[j] += offset[j];
    if (logk != PST_R(0.0)) out->stiffness = b->stiffness * PST_M(exp)(logk);
    if (shift != PST_R(0.0) || moved) {
        /* a moved attachment keeps the reference pre-strain (L0 follows L_ref); a
         * coincident-attachment bundle (ref_prestrain -1) has no reference length: keep its L0 */
        pst_real ref = ref_length_at(out, NULL);
        if (!(denom > PST_R(0.05))) return PST_E_RANGE;
        if (ref_prestrain != PST_R(-1.0) && ref > PST_R(0.0)) out->slack_length = ref / denom;
    }
    if (pcl_resected && (b->structure == PST_KNEE_PCL_AL || b->structure == PST_KNEE_PCL_PM))
        out->stiffness = PST_R(0.0);
    return PST_OK;
}

/* w->knee from the bundles at w->logk, w->shift, the PCL state and the
 * effects w->fx at the flexion. */
static int build_knee(pst_knee_calib_work *w, int side, int pcl_resected, pst_real flexion)
{
    unsigned i;
    pst_knee_implant imp;
    int rc = pst_knee_init(&w->knee, side);
    for (i = 0; rc == PST_OK && i < w->n_bundles; i++) { /* bound: PST_KNEE_MAX_BUNDLES */
        const pst_knee_bundle *b = &w->bundle[i];
        pst_knee_bundle nb;
        pst_real fs = PST_R(0.0);
        int s = b->structure;
        rc = pst_knee_effects_shift(&w->fx, s, flexion, &fs);
        if (rc == PST_OK)
            rc = pst_knee_model_bundle(b, w->ref_prestrain[i], w->logk[s], w->shift[s] + fs, w->offset[s], pcl_resected,
                                       &nb);
        if (rc == PST_OK) rc = pst_knee_add_bundle(&w->knee, &nb);
        /* the reference length for the sensitivities (0: none, the bundle keeps its L0) */
        w->ref_len[i] = w->ref_prestrain[i] != PST_R(-1.0) ? ref_length_at(b, w->offset[s]) : PST_R(0.0);
    }
    if (rc == PST_OK) rc = pst_knee_effects_implant(&w->implant, &w->fx, &imp);
    if (rc == PST_OK) rc = pst_knee_set_implant(&w->knee, &imp);
    if (rc == PST_OK) rc = pst_knee_effects_place(&w->knee, &w->fx);
    return rc;
}

int pst_knee_model_setup(pst_knee_calib_work *w, const pst_knee_bundle *bundles, unsigned n_bundles,
                         const pst_knee_implant *implant, int side, const pst_knee_observation *obs,
                         unsigned n)
{
    unsigned i;
    int s;
    if (n_bundles == 0 || n_bundles > PST_KNEE_MAX_BUNDLES) return PST_E_ARG;
    memcpy(w->bundle, bundles, n_bundles * sizeof *bundles);
    w->n_bundles = n_bundles;
    w->implant = *implant;
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) w->logk[s] = w->shift[s] = PST_R(0.0);
    memset(w->offset, 0, sizeof w->offset);
    w->per = 2;
    for (i = 0; i < n_bundles; i++) { /* bound: PST_KNEE_MAX_BUNDLES */
        const pst_knee_bundle *b = &bundles[i];
        if (!pst_is_finite(b->slack_length)) return PST_E_NONFINITE;
        if (!(b->slack_length > PST_R(0.0))) return PST_E_RANGE;
        w->ref_prestrain[i] = pst_knee_ref_prestrain(b);
    }
    pst_knee_model_order(w, obs, n);
    for (i = 0; i < n; i++) w->warm[i].flexion = PST_R(-1.0); /* bound: n; no warm pose yet */
    w->warm_on = 0;
    return build_knee(w, side, 0, PST_R(0.0)); /* the argument checks of bundles and implant */
}

void pst_knee_model_order(pst_knee_calib_work *w, const pst_knee_observation *obs, unsigned n)
{
    unsigned i, j;
    for (i = 0; i < n; i++) w->order[i] = (int)i;
    for (i = 1; i < n; i++) /* insertion sort, bound: n^2 / 2 */
        for (j = i; j > 0 && row_before(&obs[w->order[j]], &obs[w->order[j - 1]]); j--) {
            int t = w->order[j];
            w->order[j] = w->order[j - 1];
            w->order[j - 1] = t;
        }
}

/* The loads of a row at load. */
static void row_loads(const pst_knee_observation *o, pst_real load, pst_knee_loads *l)
{
    memset(l, 0, sizeof *l);
    l->compression = PST_KNEE_LAXITY_COMPRESSION;
    if (o->protocol == PST_KNEE_PROTOCOL_VV) l->vv = load;
    else l->ap = load;
}

/* One solve of a row's loads from start (NULL: the unloaded default). */
static int solve_row(pst_knee_calib_work *w, const pst_knee_observation *o, const pst_knee_coords *start,
                     pst_real load)
{
    pst_knee_loads l;
    row_loads(o, load, &l);
    return pst_knee_solve(&w->knee, o->flexion_deg, &l, start, &w->state);
}

/* Row i's solve at load: from its last balance while the fit's rows are
 * solved (w->warm_on; the parameters moved little since), else or when that
 * fails from start (the continuation); the row's warm pose updated. */
static int solve_warm(pst_knee_calib_work *w, const pst_knee_observation *o, int i, const pst_knee_coords *start,
                      pst_real load)
{
    int rc = PST_E_UNREACHED;
    if (w->warm_on && w->warm[i].flexion >= PST_R(0.0)) rc = solve_row(w, o, &w->warm[i], load);
    if (rc != PST_OK) rc = solve_row(w, o, start, load);
    if (rc == PST_OK && w->warm_on) w->warm[i] = w->state.coords;
    return rc;
}

/* d response / d x_j of a row balanced at c under load, x_j the step's
 * parameters (w->per per structure w->structure[p]: ln k, shift, and with
 * offsets the femoral attachment's x, y, z), by the implicit function
 * theorem (knee/sensitivity.c): y . dR/dx_j. A bundle's part of R is T g
 * (g its generalised direction); with T = k f(e), e = L / L0 - 1 and
 * L0 = L_ref / (1 + e_ref + shift): dT/d ln k = T, dT/d shift = f'(e) k L /
 * L_ref; moving the femoral point by d_k changes L by u_k (u the unit
 * direction at the pose), L_ref by u_ref,k (at the reference pose) and g by
 * dg_k, so dR/dd_k = f'(e) k (u_k - (L / L_ref) u_ref,k) / L0 g + T dg_k.
 * A bundle without reference length keeps its L0 (0 in the shift). */
static int row_sensitivity(pst_knee_calib_work *w, const pst_knee_observation *o, const pst_knee_coords *c,
                           pst_real load, int np, pst_real *sens)
{
    pst_knee_loads l;
    pst_knee_pose_frame f;
    pst_real y[5];
    unsigned i;
    int p, rc, per = w->per, ns = np / w->per;
    row_loads(o, load, &l);
    pst_knee_pose_frame_at(&w->knee, c, &f);
    rc = pst_knee_balance_adjoint(&w->knee, c, &l, o->protocol == PST_KNEE_PROTOCOL_VV ? 0 : 2, y);
    if (rc != PST_OK) return rc;
    for (p = 0; p < np; p++) sens[p] = PST_R(0.0);
    for (i = 0; i < w->knee.n_bundles; i++) { /* bound: PST_KNEE_MAX_BUNDLES */
        const pst_knee_bundle *b = &w->knee.bundle[i];
        pst_real g[5], ydg[3], ur[3], len, t, sl, yg, ref;
        int k;
        p = 0;
        while (p < ns && w->structure[p] != b->structure) p++; /* bound: ns */
        if (p == ns || !(b->stiffness > PST_R(0.0))) continue;
        if ((rc = pst_knee_bundle_direction(&w->knee, &f, i, g, &len, per > 2 ? y : NULL, ydg)) != PST_OK) return rc;
        pst_law_tension_slope(b->stiffness, (len - b->slack_length) / b->slack_length, &t, &sl);
        yg = y[0] * g[0] + y[1] * g[1] + y[2] * g[2] + y[3] * g[3] + y[4] * g[4];
        ref = w->ref_len[i];
        for (k = 0; k < per - 2; k++) /* the unit direction at the reference pose, moved */
            ur[k] = ref > PST_R(0.0) ? (w->bundle[i].femur[k] + w->offset[b->structure][k] - w->bundle[i].tibia[k]) / ref
                                     : PST_R(0.0);
        sens[per * p] += t * yg;
        if (ref > PST_R(0.0)) sens[per * p + 1] += sl * len / ref * yg;
        for (k = 0; k < per - 2; k++) /* the femoral offset: u_k = g[2 + k] * rs[2 + k] */
            sens[per * p + 2 + k] +=
                sl * (g[2 + k] * f.rs[2 + k] - (ref > PST_R(0.0) ? len / ref * ur[k] : PST_R(0.0))) / b->slack_length * yg +
                t * ydg[k];
    }
    return PST_OK;
}

static pst_real response_of(const pst_knee_observation *o, const pst_knee_coords *c)
{
    return o->protocol == PST_KNEE_PROTOCOL_VV ? c->vv : c->ap;
}

/* The rows order[g0..g1) of one group at their warm poses, no solve (they
 * are the balances at the current parameters: the caller knows). 0 when a
 * row has none (then the group is solved). */
static int warm_group(pst_knee_calib_work *w, const pst_knee_observation *obs, unsigned g0, unsigned g1,
                      pst_real *resp, int np, pst_real *sens, int *rc)
{
    unsigned j;
    for (j = g0; j < g1; j++) /* bound: the group's rows */
        if (!(w->warm[w->order[j]].flexion >= PST_R(0.0))) return 0;
    *rc = PST_OK;
    for (j = g0; j < g1 && *rc == PST_OK; j++) { /* bound: the group's rows */
        int i = w->order[j];
        resp[i] = response_of(&obs[i], &w->warm[i]);
        *rc = row_sensitivity(w, &obs[i], &w->warm[i], obs[i].load, np, &sens[(unsigned)i * PST_KNEE_CALIB_PARAMS]);
    }
    return 1;
}

/* The rows order[g0..g1) of one group: the unloaded balance, then each row
 * from the previous pose of its sign (the first of a sign from the unloaded);
 * at_warm (with sens): the rows' warm poses are their balances already. */
static int solve_group(pst_knee_calib_work *w, const pst_knee_observation *obs, unsigned g0, unsigned g1,
                       pst_real *resp, int np, pst_real *sens, int at_warm, unsigned *bad)
{
    pst_knee_coords neutral, prev;
    int prev_sign = 0, rc;
    unsigned j;
    if (at_warm && sens != NULL && warm_group(w, obs, g0, g1, resp, np, sens, &rc)) return rc;
    /* the unloaded balance: warm from the group's first row when that is unloaded */
    if (obs[w->order[g0]].load == PST_R(0.0)) rc = solve_warm(w, &obs[w->order[g0]], w->order[g0], NULL, PST_R(0.0));
    else rc = solve_row(w, &obs[w->order[g0]], NULL, PST_R(0.0));
    if (rc != PST_OK) {
        if (bad != NULL) *bad = (unsigned)w->order[g0];
        return rc;
    }
    neutral = prev = w->state.coords;
    for (j = g0; j < g1; j++) { /* bound: the group's rows */
        const pst_knee_observation *o = &obs[w->order[j]];
        int sign = o->load > PST_R(0.0) ? 1 : (o->load < PST_R(0.0) ? -1 : 0);
        if (sign == 0) {
            resp[w->order[j]] = response_of(o, &neutral);
            if (w->warm_on) w->warm[w->order[j]] = neutral;
        } else {
            rc = solve_warm(w, o, w->order[j], sign == prev_sign ? &prev : &neutral, o->load);
            if (rc != PST_OK) {
                if (bad != NULL) *bad = (unsigned)w->order[j];
                return rc;
            }
            prev = w->state.coords;
            prev_sign = sign;
            resp[w->order[j]] = response_of(o, &prev);
        }
        if (sens != NULL &&
            (rc = row_sensitivity(w, o, sign == 0 ? &neutral : &prev, sign == 0 ? PST_R(0.0) : o->load, np,
                                  &sens[(unsigned)w->order[j] * PST_KNEE_CALIB_PARAMS])) != PST_OK)
            return rc;
    }
    return PST_OK;
}

int pst_knee_model_responses(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n,
                             const int *use, pst_real *resp, unsigned *bad)
{
    return pst_knee_model_sensitivities(w, side, obs, n, use, 0, resp, NULL, 0, bad);
}

int pst_knee_model_sensitivities(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n,
                                 const int *use, int np, pst_real *resp, pst_real *sens, int at_warm,
                                 unsigned *bad)
{
    unsigned k = 0;
    int built = -1, rc;
    pst_real built_flexion = PST_R(-1.0);
    while (k < n) { /* bound: every pass consumes one group, at least one row */
        unsigned g0 = k;
        int any = 0;
        const pst_knee_observation *o0 = &obs[w->order[g0]];
        for (; k < n && same_group(o0, &obs[w->order[k]]); k++) any |= use == NULL || use[w->order[k]];
        if (!any) continue;
        if (built != o0->pcl_resected || (w->fx.pcl_flexion != PST_R(0.0) && built_flexion != o0->flexion_deg)) {
            if ((rc = build_knee(w, side, o0->pcl_resected, o0->flexion_deg)) != PST_OK) return rc;
            built = o0->pcl_resected;
            built_flexion = o0->flexion_deg;
        }
        if ((rc = solve_group(w, obs, g0, k, resp, np, sens, at_warm, bad)) != PST_OK) return rc;
        for (; g0 < k; g0++) /* the VV offset is the reading's, not the knee's */
            if (obs[w->order[g0]].protocol == PST_KNEE_PROTOCOL_VV) resp[w->order[g0]] += w->fx.vv_offset_deg;
    }
    return PST_OK;
}

int pst_knee_model_apply(const pst_knee_bundle *bundles, unsigned n_bundles, const pst_real *logk,
                         const pst_real *shift, const pst_real *offset, pst_knee_bundle *out)
{
    unsigned i;
    int pass;
    if (n_bundles == 0 || n_bundles > PST_KNEE_MAX_BUNDLES) return PST_E_ARG;
    for (pass = 0; pass < 2; pass++) /* check all before writing: out may alias bundles */
        for (i = 0; i < n_bundles; i++) { /* bound: PST_KNEE_MAX_BUNDLES */
            pst_knee_bundle nb;
            int s = bundles[i].structure, rc;
            if (s < 0 || s >= PST_KNEE_STRUCTURES) return PST_E_ARG;
            if (!(bundles[i].slack_length > PST_R(0.0))) return PST_E_RANGE;
            rc = pst_knee_model_bundle(&bundles[i], pst_knee_ref_prestrain(&bundles[i]), logk[s], shift[s],
                                       offset != NULL ? &offset[3 * s] : NULL, 0, &nb);
            if (rc != PST_OK) return rc;
            if (pass == 1) out[i] = nb;
        }
    return PST_OK;
}
