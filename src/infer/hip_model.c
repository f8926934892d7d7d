/* SPDX-License-Identifier: BSD-3-Clause */
/* hip_model.c - the hip as a least-squares model for calibration and
 * diagnosis (model.h): the fitted vector's layout, box and scales, solved
 * laxity at a parameter vector, and its implicit-derivative Jacobian. */
#include "infer/model.h"

#define NP PST_MODEL_NP
#define NS PST_SECTORS
/* central difference of the torque in twist: small, because the torque has
 * kinks in twist (a fibre crossing the toe-region end or a wrap transition at
 * neutral) where a 0.5 deg step is 2 % off; float needs a larger step */
#ifdef PST_REAL_FLOAT
#define TWIST_STEP_DEG PST_R(0.05)
#define WRAP_STEP_MM PST_R(0.05)
#else
#define TWIST_STEP_DEG PST_R(0.01)
#define WRAP_STEP_MM PST_R(0.01)
#endif

void pst_model_init(pst_hip_model *l, int with_twist, const pst_capsule_params *p,
                    const pst_geometry *g, int side)
{
    l->side = side;
    l->np = 2 * NS + (with_twist ? 1 : 0);
    l->twist_slot = with_twist ? 2 * NS : -1;
    l->effect = PST_EFFECT_NONE;
    l->effect_slot = -1;
    l->convention = p->convention;
    l->twist_fixed = p->twist_deg;
    pst_effects_zero(&l->fx);
    l->g0 = g;
    PST_ASSERT(l->np <= PST_CALIB_PARAMS && (l->twist_slot < 0 || l->twist_slot < l->np));
}

int pst_model_result_index(const pst_hip_model *l, int j)
{
    return j < 2 * NS ? j : (j == l->twist_slot ? 2 * NS : 2 * NS + 1);
}

/* What slot j of the fitted vector holds, and its box and scale. */
enum { SLOT_K, SLOT_P, SLOT_TWIST, SLOT_OFFSET, SLOT_WRAP, SLOT_MATRIX, SLOT_TORQUE, SLOT_PUBO,
       SLOT_KINDS };
static const pst_real slot_lo[SLOT_KINDS] = {
    PST_CALIB_K_MIN,    PST_CALIB_P_MIN,     -PST_CALIB_TWIST_MAX,  -PST_CALIB_OFFSET_MAX,
    PST_CALIB_WRAP_MIN, PST_R(0.0),          -PST_CALIB_TORQUE_MAX, -PST_CALIB_PUBOFEMORAL_MAX};
static const pst_real slot_hi[SLOT_KINDS] = {
    PST_CALIB_K_MAX,    PST_CALIB_P_MAX,      PST_CALIB_TWIST_MAX,  PST_CALIB_OFFSET_MAX,
    PST_CALIB_WRAP_MAX, PST_CALIB_MATRIX_MAX, PST_CALIB_TORQUE_MAX, PST_CALIB_PUBOFEMORAL_MAX};
static const pst_real slot_scale[SLOT_KINDS] = {
    PST_CALIB_SCALE_K,    PST_CALIB_SCALE_P,      PST_CALIB_SCALE_TWIST,  PST_CALIB_SCALE_OFFSET,
    PST_CALIB_SCALE_WRAP, PST_CALIB_SCALE_MATRIX, PST_CALIB_SCALE_TORQUE, PST_CALIB_SCALE_PUBOFEMORAL};
static int slot_kind(const pst_hip_model *l, int j)
{
    if (j < NS) return SLOT_K;
    if (j < 2 * NS) return SLOT_P;
    if (j == l->twist_slot) return SLOT_TWIST;
    if (l->effect == PST_EFFECT_NEUTRAL_OFFSET) return SLOT_OFFSET;
    if (l->effect == PST_EFFECT_WRAP_RADIUS) return SLOT_WRAP;
    if (l->effect == PST_EFFECT_TORQUE_OFFSET) return SLOT_TORQUE;
    if (l->effect == PST_EFFECT_PUBOFEMORAL) return SLOT_PUBO;
    return SLOT_MATRIX;
}
pst_real pst_model_lo(const pst_hip_model *l, int j) { return slot_lo[slot_kind(l, j)]; }
pst_real pst_model_hi(const pst_hip_model *l, int j) { return slot_hi[slot_kind(l, j)]; }
pst_real pst_model_scale(const pst_hip_model *l, int j) { return slot_scale[slot_kind(l, j)]; }

void pst_model_params_to_x(const pst_hip_model *l, const pst_capsule_params *p, pst_real x[NP])
{
    int s;
    for (s = 0; s < NP; s++) x[s] = PST_R(0.0);
    for (s = 0; s < NS; s++) {
        x[s] = p->stiffness[s];
        x[NS + s] = p->prestrain[s];
    }
    if (l->twist_slot >= 0) x[l->twist_slot] = p->twist_deg;
    /* the effect is a valid id whenever it has a slot (pst_model_init) */
    if (l->effect_slot >= 0 && pst_effects_get(&l->fx, l->effect, &x[l->effect_slot]) != PST_OK)
        x[l->effect_slot] = PST_R(0.0);
}

static void x_to_params(const pst_hip_model *l, const pst_real x[NP], pst_capsule_params *p)
{
    int s;
    for (s = 0; s < NS; s++) {
        p->stiffness[s] = x[s];
        p->prestrain[s] = x[NS + s];
    }
    p->twist_deg = l->twist_slot >= 0 ? x[l->twist_slot] : l->twist_fixed;
    p->convention = l->convention;
}

/* The whole model at x: params, the geometry with the wrap effect, the effects. */
void pst_model_at(const pst_hip_model *l, const pst_real x[NP], pst_capsule_params *p,
                       pst_geometry *g, pst_effects *fx)
{
    x_to_params(l, x, p);
    *fx = l->fx;
    if (l->effect_slot >= 0) {
        int rc = pst_effects_set(fx, l->effect, x[l->effect_slot]); /* a valid id: PST_OK */
        (void)rc;
    }
    *g = *l->g0;
    g->wrap_diameter = l->g0->wrap_diameter + PST_R(2.0) * fx->wrap_radius_mm;
}

int pst_model_check_obs(const pst_observation *o)
{
    if ((unsigned)o->dof > (unsigned)PST_DOF_AB) return PST_E_ARG;
    if (!pst_is_finite(o->flexion_deg) || !pst_is_finite(o->torque_Nm) ||
        !pst_is_finite(o->angle_deg))
        return PST_E_NONFINITE;
    if (o->flexion_deg < PST_FLEXION_MIN_DEG || o->flexion_deg > PST_FLEXION_MAX_DEG ||
        !(o->torque_Nm > PST_R(0.0) && o->torque_Nm <= PST_TORQUE_MAX_NM) ||
        o->angle_deg < PST_R(-180.0) || o->angle_deg > PST_R(180.0))
        return PST_E_RANGE;
    return PST_OK;
}

/* Points per laxity scan: a measured curve (0.5..5 N*m in 0.5 steps) fits in
 * one scan; a longer group takes several (the same angles: each torque is
 * solved on its own from the shared scan). Kept small so the scan buffers
 * stay within the firmware stack budget (make stack). */
#define SOLVE_CHUNK 16
#define POINT_PENDING 1 /* status[] while solving: statuses are 0 or negative */
#define POINT_TAKEN 2

#define POINT_LATER 3 /* another flexion's capsule solves it */

/* The points whose status is POINT_PENDING, grouped by dof and flexion.
 * Bound: every point joins exactly one group of at most SOLVE_CHUNK. */
static int solve_pending(const pst_capsule *cap, const pst_effects *fx, const pst_observation *pts,
                         unsigned n, pst_real *angles, int *status)
{
    pst_effects zero;
    unsigned i, j;
    int rc;
    if ((rc = pst_effects_or_zero(&fx, &zero)) != PST_OK) return rc;
    for (i = 0; i < n; i++) {
        pst_real tq[SOLVE_CHUNK], an[SOLVE_CHUNK];
        int st[SOLVE_CHUNK];
        unsigned idx[SOLVE_CHUNK], m = 0, k;
        if (status[i] != POINT_PENDING) continue;
        for (j = i; j < n && m < SOLVE_CHUNK; j++) {
            pst_real t = pts[j].torque_Nm;
            if (status[j] != POINT_PENDING || pts[j].dof != pts[i].dof ||
                pts[j].flexion_deg != pts[i].flexion_deg)
                continue;
            if (!pst_is_finite(t)) return PST_E_NONFINITE;
            if (!(t > PST_R(0.0) && t <= PST_TORQUE_MAX_NM)) return PST_E_RANGE;
            t += fx->torque_offset_Nm; /* the torque the specimen carries */
            status[j] = PST_E_PRELOADED;   /* no load in the dof's direction: angle 0 */
            angles[j] = PST_R(0.0);
            if (!(t > PST_R(0.0))) continue;
            if (t > PST_TORQUE_MAX_NM) return PST_E_RANGE;
            idx[m] = j;
            tq[m] = t;
            status[j] = POINT_TAKEN;
            m++;
        }
        if (m == 0) continue;
        rc = pst_effects_curve_shifted(cap, fx, (pst_dof)pts[i].dof, pts[i].flexion_deg, tq, m, an,
                                       st);
        if (rc != PST_OK) return rc;
        for (k = 0; k < m; k++) {
            angles[idx[k]] = an[k];
            status[idx[k]] = st[k];
        }
    }
    return PST_OK;
}

int pst_model_solve_points(const pst_capsule *cap, const pst_effects *fx,
                           const pst_observation *pts, unsigned n, pst_real *angles, int *status)
{
    unsigned i;
    for (i = 0; i < n; i++) status[i] = POINT_PENDING;
    return solve_pending(cap, fx, pts, n, angles, status);
}

int pst_model_capsule_at(pst_capsule *cap, const pst_capsule_params *p, const pst_geometry *g,
                         int side, const pst_effects *fx, pst_real flexion_deg)
{
    pst_capsule_params q;
    int rc = pst_effects_params_at(p, fx, flexion_deg, &q);
    if (rc != PST_OK) return rc;
    return pst_capsule_init(cap, &q, g, (pst_side)side);
}

/* Without a pubofemoral engagement one capsule; with it, one per distinct
 * flexion (bound: each pass solves at least the point it starts from). */
int pst_model_solve_fx(pst_capsule *cap, const pst_capsule_params *p, const pst_geometry *g,
                       int side, const pst_effects *fx, const pst_observation *pts, unsigned n,
                       pst_real *angles, int *status)
{
    unsigned i, j;
    int rc;
    if (fx == NULL || fx->pubofemoral == PST_R(0.0)) {
        if ((rc = pst_capsule_init(cap, p, g, (pst_side)side)) != PST_OK) return rc;
        return pst_model_solve_points(cap, fx, pts, n, angles, status);
    }
    for (i = 0; i < n; i++) status[i] = POINT_LATER;
    for (i = 0; i < n; i++) {
        if (status[i] != POINT_LATER) continue;
        if ((rc = pst_model_capsule_at(cap, p, g, side, fx, pts[i].flexion_deg)) != PST_OK)
            return rc;
        for (j = i; j < n; j++)
            if (status[j] == POINT_LATER && pts[j].flexion_deg == pts[i].flexion_deg)
                status[j] = POINT_PENDING;
        if ((rc = solve_pending(cap, fx, pts, n, angles, status)) != PST_OK) return rc;
    }
    return PST_OK;
}

/* The torque partials with the neck contact of radius neck_mm (0: none), the
 * cylinder built here: out of line, so that neither it nor the partials sit
 * in the frames above the other torque evaluations (make stack). */
PST_NOINLINE static int neck_partials(const pst_capsule *cap, const pst_capsule_params *p,
                                      pst_real neck_mm, int dof, pst_real flexion, pst_real theta,
                                      pst_torque_partials *tp)
{
    pst_neck nk;
    int rc;
    nk.radius = PST_R(0.0);
    if (neck_mm != PST_R(0.0) && (rc = pst_neck_of(cap, neck_mm, &nk)) != PST_OK) return rc;
    return pst_dof_torque_partials(cap, p, &nk, dof, flexion, theta, tp);
}

/* The restoring torque with the neck contact (pst_dof_restoring_torque's value). */
PST_NOINLINE static int neck_torque(const pst_capsule *cap, const pst_capsule_params *p, pst_real neck_mm,
                                    int dof, pst_real flexion, pst_real theta, pst_real *t)
{
    pst_torque_partials tp;
    int rc = neck_partials(cap, p, neck_mm, dof, flexion, theta, &tp);
    *t = tp.torque;
    return rc;
}

/* capsule torques at the model angles of the n points (0 where status[i] is
 * not PST_OK), the capsule rebuilt for each flexion when fx carries a
 * pubofemoral engagement (then p and g are its params and geometry) */
static int torques_at(pst_capsule *cap, const pst_capsule_params *p, const pst_geometry *g,
                      int side, const pst_effects *fx, const pst_observation *pts, unsigned n,
                      const pst_real *theta, const int *status, pst_real *t)
{
    pst_real built = PST_R(0.0), neck = fx != NULL ? fx->neck_contact_mm : PST_R(0.0);
    unsigned i;
    int rc, per_flexion = fx != NULL && fx->pubofemoral != PST_R(0.0), have = 0;
    for (i = 0; i < n; i++) {
        t[i] = PST_R(0.0);
        if (status[i] != PST_OK) continue;
        if (per_flexion && (!have || built != pts[i].flexion_deg)) {
            rc = pst_model_capsule_at(cap, p, g, side, fx, pts[i].flexion_deg);
            if (rc != PST_OK) return rc;
            built = pts[i].flexion_deg;
            have = 1;
        }
        if (neck != PST_R(0.0)) /* the same torque with the neck's fibre lengths */
            rc = neck_torque(cap, p, neck, pts[i].dof, pts[i].flexion_deg, theta[i], &t[i]);
        else
            rc = pst_dof_restoring_torque(cap, (pst_dof)pts[i].dof, pts[i].flexion_deg, theta[i], &t[i]);
        if (rc != PST_OK) return rc;
    }
    return PST_OK;
}

void pst_model_scratch_of(pst_calibrate_work *w, pst_model_scratch *s)
{
    s->capsule = &w->capsule;
    s->tplus = w->tplus;
    s->tminus = w->tminus;
    s->dth = w->jac_dth;
    s->theta = w->jac_theta;
    s->live = w->jac_live;
}

/* Central-difference column `slot` from the torques at the two steps (hp + hm
 * apart) of the live rows. */
static void difference_column(const pst_model_scratch *sc, unsigned n, pst_real h, int slot,
                              pst_real scale, pst_real *jac)
{
    unsigned i;
    for (i = 0; i < n; i++)
        if (sc->live[i] == PST_OK && h > PST_R(0.0))
            jac[i * NP + slot] = -((sc->tplus[i] - sc->tminus[i]) / h) / sc->dth[i] * scale;
}

/* Torques at the model angles of the live points on the capsule of (p, g, fx). */
static int torques_of(const pst_hip_model *l, const pst_capsule_params *p, const pst_geometry *g,
                      const pst_effects *fx, const pst_observation *pts, unsigned n,
                      const pst_model_scratch *sc, pst_real *t)
{
    pst_capsule *cap = sc->capsule;
    int rc = pst_capsule_init(cap, p, g, (pst_side)l->side);
    if (rc != PST_OK) return rc;
    return torques_at(cap, p, g, l->side, fx, pts, n, sc->theta, sc->live, t);
}

/* The twist column: torques at twist +-TWIST_STEP_DEG (one-sided at the range). */
static int twist_column(const pst_hip_model *l, const pst_capsule_params *p, const pst_geometry *g,
                        const pst_effects *fx, const pst_observation *pts, unsigned n,
                        const pst_model_scratch *sc, pst_real *jac)
{
    pst_capsule_params q = *p;
    pst_real hp = TWIST_STEP_DEG, hm = TWIST_STEP_DEG;
    int rc;
    if (p->twist_deg + hp > PST_TWIST_MAX_DEG) hp = PST_R(0.0);
    if (p->twist_deg - hm < -PST_TWIST_MAX_DEG) hm = PST_R(0.0);
    q.twist_deg = p->twist_deg + hp;
    if ((rc = torques_of(l, &q, g, fx, pts, n, sc, sc->tplus)) != PST_OK) return rc;
    q.twist_deg = p->twist_deg - hm;
    if ((rc = torques_of(l, &q, g, fx, pts, n, sc, sc->tminus)) != PST_OK) return rc;
    difference_column(sc, n, hp + hm, l->twist_slot, PST_CALIB_SCALE_TWIST, jac);
    return PST_OK;
}

/* The wrap-radius column: one-sided at a bound or where the larger sphere
 * swallows an attachment. */
static int wrap_column(const pst_hip_model *l, const pst_capsule_params *p, const pst_geometry *g,
                       const pst_effects *fx, const pst_observation *pts, unsigned n,
                       const pst_model_scratch *sc, pst_real *jac)
{
    pst_geometry q = *g;
    pst_real hp = WRAP_STEP_MM, hm = WRAP_STEP_MM, *tplus = sc->tplus;
    int rc;
    q.wrap_diameter = g->wrap_diameter + PST_R(2.0) * hp;
    rc = q.wrap_diameter <= PST_WRAP_DIAMETER_MAX ? torques_of(l, p, &q, fx, pts, n, sc, tplus)
                                                  : PST_E_RANGE;
    if (rc != PST_OK) { /* one-sided */
        hp = PST_R(0.0);
        rc = torques_of(l, p, g, fx, pts, n, sc, tplus);
    }
    if (rc != PST_OK) return rc;
    q.wrap_diameter = g->wrap_diameter - PST_R(2.0) * hm;
    if (q.wrap_diameter < PST_WRAP_DIAMETER_MIN) {
        hm = PST_R(0.0);
        q.wrap_diameter = g->wrap_diameter;
    }
    if ((rc = torques_of(l, p, &q, fx, pts, n, sc, sc->tminus)) != PST_OK) return rc;
    difference_column(sc, n, hp + hm, l->effect_slot, PST_CALIB_SCALE_WRAP, jac);
    return PST_OK;
}

/* The effect's own column of a point's row, analytic: the neutral offset,
 * the matrix stiffness, the torque offset and the pubofemoral engagement. */
static void effect_entry(const pst_hip_model *l, const pst_observation *pt, pst_real theta,
                         pst_real dth, const pst_torque_partials *tp, pst_real *row)
{
    pst_real w;
    switch (l->effect) {
    case PST_EFFECT_NEUTRAL_OFFSET:
        row[l->effect_slot] = pst_effects_offset_sign(pt->dof) * PST_CALIB_SCALE_OFFSET;
        break;
    case PST_EFFECT_MATRIX_STIFFNESS:
        row[l->effect_slot] = -theta / dth * PST_CALIB_SCALE_MATRIX;
        break;
    case PST_EFFECT_TORQUE_OFFSET: /* T(theta) + k_m theta = torque + offset */
        row[l->effect_slot] = PST_CALIB_SCALE_TORQUE / dth;
        break;
    case PST_EFFECT_PUBOFEMORAL:
        w = PST_R(1.0) - pt->flexion_deg / PST_EFFECT_PUBOFEMORAL_ZERO_DEG;
        row[l->effect_slot] = -(tp->d_prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_A] +
                                tp->d_prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_B]) *
                              w / dth * PST_CALIB_SCALE_PUBOFEMORAL;
        break;
    default: break;
    }
}

/* The capsule of point i's flexion (rebuilt when it changes) and the
 * params it was built from, with a pubofemoral engagement; else untouched. */
static int point_capsule(const pst_hip_model *l, const pst_capsule_params *p, const pst_geometry *g,
                         const pst_effects *fx, pst_real flexion_deg, pst_capsule *cap,
                         pst_capsule_params *q, pst_real *built, int *have)
{
    int rc;
    if (fx->pubofemoral == PST_R(0.0) || (*have && *built == flexion_deg)) return PST_OK;
    if ((rc = pst_effects_params_at(p, fx, flexion_deg, q)) != PST_OK) return rc;
    if ((rc = pst_capsule_init(cap, q, g, (pst_side)l->side)) != PST_OK) return rc;
    *built = flexion_deg;
    *have = 1;
    return PST_OK;
}

/* Implicit derivatives: the solved angle keeps T(theta, x) = applied torque,
 * so d theta / d x = -(dT/dx) / (dT/dtheta); analytic for k and p, central
 * differences for the twist and the wrap radius. */
int pst_model_jacobian(const pst_hip_model *l, const pst_real *x, const pst_observation *pts,
                       unsigned n, const pst_real *angles, const int *status,
                       const pst_model_scratch *sc, pst_real *jac)
{
    pst_real *dth = sc->dth, *theta = sc->theta, km, built = PST_R(0.0);
    pst_capsule *cap = sc->capsule;
    pst_capsule_params p, q;
    pst_geometry g;
    pst_effects fx;
    unsigned i;
    int j, rc, have = 0;
    pst_model_at(l, x, &p, &g, &fx);
    km = fx.matrix_stiffness_Nm_deg;
    q = p;
    if ((rc = pst_capsule_init(sc->capsule, &p, &g, (pst_side)l->side)) != PST_OK) return rc;
    for (i = 0; i < n; i++) {
        pst_torque_partials tp;
        pst_real *row = &jac[i * NP];
        for (j = 0; j < NP; j++) row[j] = PST_R(0.0);
        dth[i] = PST_R(0.0);
        sc->live[i] = PST_E_NUMERIC;
        theta[i] = angles[i] - fx.neutral_offset_deg * pst_effects_offset_sign(pts[i].dof);
        if (status[i] != PST_OK) continue;
        rc = point_capsule(l, &p, &g, &fx, pts[i].flexion_deg, cap, &q, &built, &have);
        if (rc != PST_OK) return rc;
        rc = neck_partials(sc->capsule, &q, fx.neck_contact_mm, pts[i].dof, pts[i].flexion_deg, theta[i],
                                     &tp);
        if (rc != PST_OK) return rc;
        dth[i] = tp.d_angle + km; /* the matrix stiffness adds to the torque's slope */
        /* a torque that does not rise through the solution carries no information
         * in the linearisation: leave the row at 0 */
        if (!(dth[i] > PST_R(1e-9))) continue;
        sc->live[i] = PST_OK;
        for (j = 0; j < NS; j++) {
            row[j] = -tp.d_stiffness[j] / dth[i] * PST_CALIB_SCALE_K;
            row[NS + j] = -tp.d_prestrain[j] / dth[i] * PST_CALIB_SCALE_P;
        }
        effect_entry(l, &pts[i], theta[i], dth[i], &tp, row);
    }
    if (l->twist_slot >= 0 && (rc = twist_column(l, &p, &g, &fx, pts, n, sc, jac)) != PST_OK)
        return rc;
    if (l->effect == PST_EFFECT_WRAP_RADIUS &&
        (rc = wrap_column(l, &p, &g, &fx, pts, n, sc, jac)) != PST_OK)
        return rc;
    if (l->twist_slot >= 0 || l->effect == PST_EFFECT_WRAP_RADIUS || have)
        if ((rc = pst_capsule_init(sc->capsule, &p, &g, (pst_side)l->side)) != PST_OK) return rc;
    return PST_OK;
}

/* sum of squared residuals of solved angles against the observations */
pst_real pst_model_residuals(const pst_observation *obs, unsigned n, const pst_real *ang,
                             pst_real *r)
{
    pst_real ss = PST_R(0.0);
    unsigned i;
    for (i = 0; i < n; i++) {
        pst_real d = ang[i] - obs[i].angle_deg;
        if (r != NULL) r[i] = d;
        ss += d * d;
    }
    return ss;
}

int pst_model_solve_at(const pst_hip_model *l, const pst_real x[NP], const pst_observation *obs,
                       unsigned n, pst_calibrate_work *w, pst_real *angles, int *ok, unsigned *bad)
{
    pst_capsule_params p;
    pst_geometry g;
    pst_effects fx;
    unsigned i;
    int rc;
    *ok = 0;
    pst_model_at(l, x, &p, &g, &fx);
    rc = pst_model_solve_fx(&w->capsule, &p, &g, l->side, &fx, obs, n, angles, w->status);
    if (rc != PST_OK) return rc;
    for (i = 0; i < n; i++) {
        if (w->status[i] != PST_OK) {
            if (bad != NULL) *bad = i;
            return w->status[i];
        }
    }
    *ok = 1;
    return PST_OK;
}


/* Newton steps of a warm trial solve, and the last step (degrees) that counts
 * as converged: Newton's error after it is of order its square, below the
 * cold solver's accuracy (docs/findings.md "Calibration") */
#define WARM_STEPS 3
#ifdef PST_REAL_FLOAT
#define WARM_TOL PST_R(1e-3)
#else
#define WARM_TOL PST_R(1e-4)
#endif
/* A local solve's most torque evaluations, and its first search step (degrees)
 * towards a range end while the root is not bracketed (doubled each time: from
 * anywhere in the range an end is 4 steps away). */
#define LOCAL_EVALS 8
#define LOCAL_STEP_DEG PST_R(10.0)
/* The torque evaluations of a cold point solve (scan and refinement), charged
 * to the fallback budget. */
#define COLD_EVALS (PST_LAXITY_SCAN_POINTS + PST_LAXITY_REFINE)

/* Exactly WARM_STEPS Newton steps on point o's torque from *angle (no early
 * exit: fixed work); PST_E_NUMERIC when not converged or at a slope that is
 * not positive, PST_E_RANGE when the root leaves the solver's range; *angle
 * is written on PST_OK only. */
static int polish(const pst_capsule *cap, const pst_observation *o, pst_real km, pst_real *angle)
{
    pst_real x = *angle, d = PST_R(0.0), t, slope;
    int k;
    for (k = 0; k < WARM_STEPS; k++) { /* bound: WARM_STEPS */
        int rc;
        if ((rc = pst_laxity_point(cap, (pst_dof)o->dof, o->flexion_deg, km, x, &t, &slope)) != PST_OK) return rc;
        if (!(slope > PST_R(0.0))) return PST_E_NUMERIC; /* a kink or a falling torque: no Newton */
        d = (t - o->torque_Nm) / slope;
        x -= d;
    }
    if (!(PST_M(fabs)(d) <= WARM_TOL)) return PST_E_NUMERIC;
    if (!(x >= -(pst_real)PST_LAXITY_NEG_DEG && x <= (pst_real)PST_LAXITY_MAX_DEG)) return PST_E_RANGE;
    *angle = x;
    return PST_OK;
}

/*
 * A point the polish did not converge, solved locally from the prediction
 * *angle: safeguarded Newton on the solver's range [-NEG, MAX], the bracket
 * narrowed by every evaluation; a Newton point outside it (or a slope that is
 * not positive) becomes a step towards the unbracketed side, or the bracket's
 * midpoint. Reachability as the scan decides it for a torque rising with the
 * angle: PST_E_PRELOADED when the torque at -NEG already reaches tau (the
 * scan's first point), PST_E_UNREACHED when the torque at MAX does not.
 * *status PST_OK with *angle converged as the polish (last step <= WARM_TOL);
 * PST_E_NUMERIC when LOCAL_EVALS evaluations do not settle it (the caller
 * solves it cold). *evals counts the evaluations.
 */
static int local_solve(const pst_capsule *cap, const pst_observation *o, pst_real km, pst_real *angle,
                       int *status, int *evals)
{
    pst_real lo = -(pst_real)PST_LAXITY_NEG_DEG, hi = (pst_real)PST_LAXITY_MAX_DEG, x = *angle;
    pst_real step = LOCAL_STEP_DEG;
    int k, have_lo = 0, have_hi = 0;
    *status = PST_E_NUMERIC;
    if (!(x > lo)) x = lo; /* the prediction into the range (a NaN to its start) */
    if (x > hi) x = hi;
    for (k = 0; k < LOCAL_EVALS; k++) { /* bound: LOCAL_EVALS */
        pst_real t, slope, f, xn;
        int rc;
        if ((rc = pst_laxity_point(cap, (pst_dof)o->dof, o->flexion_deg, km, x, &t, &slope)) != PST_OK) return rc;
        (*evals)++;
        f = t - o->torque_Nm;
        if (f >= PST_R(0.0)) {
            hi = x;
            have_hi = 1;
        } else {
            lo = x;
            have_lo = 1;
        }
        if (f >= PST_R(0.0) && x <= -(pst_real)PST_LAXITY_NEG_DEG) {
            *status = PST_E_PRELOADED;
            return PST_OK;
        }
        if (f < PST_R(0.0) && x >= (pst_real)PST_LAXITY_MAX_DEG) {
            *status = PST_E_UNREACHED;
            return PST_OK;
        }
        xn = slope > PST_R(0.0) ? x - f / slope : x;
        if (slope > PST_R(0.0) && xn >= lo && xn <= hi) { /* Newton inside the bracket */
            if (PST_M(fabs)(xn - x) <= WARM_TOL) {
                *angle = xn;
                *status = PST_OK;
                return PST_OK;
            }
            x = xn;
        } else if (!(f < PST_R(0.0) ? have_hi : have_lo)) { /* a step towards the unbracketed side */
            x += f < PST_R(0.0) ? step : -step;
            x = x > hi ? hi : (x < lo ? lo : x);
            step *= PST_R(2.0);
        } else {
            x = PST_R(0.5) * (lo + hi);
        }
    }
    return PST_OK;
}

/* The capsule of xt into cap and its effects into *fx; PST_E_UNSUPPORTED for
 * the effects the warm start leaves to the cold solver. Out of line: the
 * params and geometry off the frame under which the cold fallback runs. */
PST_NOINLINE static int warm_capsule(const pst_hip_model *l, const pst_real xt[NP], pst_capsule *cap,
                                     pst_effects *fx)
{
    pst_capsule_params p;
    pst_geometry g;
    pst_model_at(l, xt, &p, &g, fx);
    /* the warm start knows the matrix stiffness; the other angle and torque effects solve cold */
    if (fx->pubofemoral != PST_R(0.0) || fx->neck_contact_mm != PST_R(0.0) ||
        fx->neutral_offset_deg != PST_R(0.0) || fx->torque_offset_Nm != PST_R(0.0))
        return PST_E_UNSUPPORTED;
    return pst_capsule_init(cap, &p, &g, (pst_side)l->side);
}

int pst_model_solve_warm(const pst_hip_model *l, const pst_real x[NP], const pst_real xt[NP],
                         const pst_observation *obs, unsigned n, unsigned slots, int *budget,
                         pst_calibrate_work *w, pst_real *angles, int *ok)
{
    pst_effects fx;
    unsigned i;
    int j, rc, st, evals, out = PST_OK, over = 0;
    *ok = 0;
    if ((rc = warm_capsule(l, xt, &w->capsule, &fx)) != PST_OK) return rc;
    for (i = 0; i < n && out == PST_OK && !over; i++) {
        pst_real a = w->angle[i];
        for (j = 0; j < l->np; j++) a += w->jac[i * NP + j] * (xt[j] - x[j]) / w->scale[j]; /* the prediction */
        angles[i] = a;
        if (polish(&w->capsule, &obs[i], fx.matrix_stiffness_Nm_deg, &angles[i]) == PST_OK) continue;
        /* not converged: a local solve, then the cold solver (its scan decides reached or not),
         * while the budget lasts; a trial beyond it is rejected */
        if (budget != NULL && *budget < LOCAL_EVALS + COLD_EVALS) {
            over = 1;
            continue;
        }
        evals = 0;
        rc = local_solve(&w->capsule, &obs[i], fx.matrix_stiffness_Nm_deg, &angles[i], &st, &evals);
        if (rc != PST_OK) return rc;
        if (st == PST_E_NUMERIC) {
            evals += COLD_EVALS;
            if ((rc = pst_model_solve_points(&w->capsule, &fx, &obs[i], 1, &angles[i], &st)) != PST_OK) return rc;
        }
        if (budget != NULL) *budget -= evals;
        out = st;
    }
    /* the slots left (padding, or the points after a rejecting one): the
     * polish of a point solved at x, results discarded (fixed work) */
    for (; i < slots; i++) {
        pst_real a = w->angle[i % n];
        rc = polish(&w->capsule, &obs[i % n], fx.matrix_stiffness_Nm_deg, &a);
        (void)rc;
    }
    if (out != PST_OK) return out;
    *ok = !over;
    return PST_OK;
}
