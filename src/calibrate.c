/* calibrate.c - bounded Levenberg-Marquardt calibration of the capsule to
 * measured laxity, implicit-derivative sensitivities, fit uncertainty and the
 * D-optimal next measurement. See pst_calibrate.h for the method. */
#include <string.h>

#include "pst_internal.h"

#define NP PST_CALIB_FIT_MAX      /* stride of the work matrices */
#define NR PST_CALIB_PARAMS       /* result arrays */
#define out (w->staged)
#define NS PST_SECTORS
/* central difference of the torque in twist: small, because the torque has
 * kinks in twist (a fibre crossing the toe-region end or a wrap transition at
 * neutral) where a 0.5 deg step is 2 % off; float needs a larger step */
#ifdef PST_REAL_FLOAT
#define TWIST_STEP_DEG PST_R(0.05)
#else
#define TWIST_STEP_DEG PST_R(0.01)
#endif
#ifdef PST_REAL_FLOAT
#define WRAP_STEP_MM PST_R(0.05)
#else
#define WRAP_STEP_MM PST_R(0.01)
#endif
#define JACOBI_SWEEPS 40                /* cyclic Jacobi sweeps (13x13 converges in < 12) */

const pst_real pst_calib_curve_flexion_deg[PST_CALIB_CURVE_FLEXION_COUNT] = {
    PST_R(-15.0), PST_R(15.0), PST_R(75.0), PST_R(105.0)};

const char *pst_calib_param_name(int j)
{
    static const char *const names[NR] = {"k1", "k2", "k3", "k4", "k5", "k6", "p1",
                                          "p2", "p3", "p4", "p5", "p6", "twist"};
    if (j < 0 || j >= NR) return NULL;
    return names[j];
}

/*
 * Which parameters are fitted and where they sit in the compact vector x:
 * x[0..11] the sector parameters, then the twist (when fitted), then the
 * effect (when fitted). Result arrays use the fixed order of pst_calibrate.h
 * (12 twist, 13 effect): res_index maps a slot to it.
 */
typedef struct layout {
    int np;               /* fitted parameters */
    int twist_slot;       /* -1: twist fixed at twist_fixed */
    int effect;           /* fitted pst_effect other than twist; PST_EFFECT_NONE */
    int effect_slot;      /* -1 when no effect is fitted */
    int convention;
    int side;
    pst_real twist_fixed;
    pst_effects fx;       /* fixed effects; the fitted one is read from x */
    const pst_geometry *g0;
} layout;

static void layout_base(layout *l, int with_twist, const pst_capsule_params *p,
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
}

static int res_index(const layout *l, int j)
{
    return j < 2 * NS ? j : (j == l->twist_slot ? 2 * NS : 2 * NS + 1);
}

/* What slot j of the fitted vector holds, and its box and scale. */
enum { SLOT_K, SLOT_P, SLOT_TWIST, SLOT_OFFSET, SLOT_WRAP, SLOT_MATRIX, SLOT_KINDS };
static const pst_real slot_lo[SLOT_KINDS] = {PST_CALIB_K_MIN, PST_CALIB_P_MIN, -PST_CALIB_TWIST_MAX,
                                             -PST_CALIB_OFFSET_MAX, PST_CALIB_WRAP_MIN, PST_R(0.0)};
static const pst_real slot_hi[SLOT_KINDS] = {PST_CALIB_K_MAX, PST_CALIB_P_MAX, PST_CALIB_TWIST_MAX,
                                             PST_CALIB_OFFSET_MAX, PST_CALIB_WRAP_MAX,
                                             PST_CALIB_MATRIX_MAX};
static const pst_real slot_scale[SLOT_KINDS] = {PST_CALIB_SCALE_K, PST_CALIB_SCALE_P,
                                                PST_CALIB_SCALE_TWIST, PST_CALIB_SCALE_OFFSET,
                                                PST_CALIB_SCALE_WRAP, PST_CALIB_SCALE_MATRIX};
static int slot_kind(const layout *l, int j)
{
    if (j < NS) return SLOT_K;
    if (j < 2 * NS) return SLOT_P;
    if (j == l->twist_slot) return SLOT_TWIST;
    if (l->effect == PST_EFFECT_NEUTRAL_OFFSET) return SLOT_OFFSET;
    if (l->effect == PST_EFFECT_WRAP_RADIUS) return SLOT_WRAP;
    return SLOT_MATRIX;
}
static pst_real param_lo(const layout *l, int j) { return slot_lo[slot_kind(l, j)]; }
static pst_real param_hi(const layout *l, int j) { return slot_hi[slot_kind(l, j)]; }
static pst_real param_scale(const layout *l, int j) { return slot_scale[slot_kind(l, j)]; }

static void params_to_x(const layout *l, const pst_capsule_params *p, pst_real x[NP])
{
    int s;
    for (s = 0; s < NP; s++) x[s] = PST_R(0.0);
    for (s = 0; s < NS; s++) {
        x[s] = p->stiffness[s];
        x[NS + s] = p->prestrain[s];
    }
    if (l->twist_slot >= 0) x[l->twist_slot] = p->twist_deg;
    if (l->effect_slot >= 0) x[l->effect_slot] = pst_effects_get(&l->fx, l->effect);
}

static void x_to_params(const layout *l, const pst_real x[NP], pst_capsule_params *p)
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
static void x_to_model(const layout *l, const pst_real x[NP], pst_capsule_params *p,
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

static pst_real dof_sign(int dof)
{
    return (dof == PST_DOF_IR || dof == PST_DOF_AD) ? PST_R(1.0) : PST_R(-1.0);
}

/*
 * Restoring torque T (N*m) at a rotation and its partials: dT/dtheta per
 * degree, dT/dk per N/mm, dT/dp per unit pre-strain, per sector.
 * For a fibre with tension t and moment arm about the dof's axis e
 * (ae = e . arm = dL/dq), T = sign * 1e-3 * sum t ae and
 * dT/dq = sign * 1e-3 * sum (slope/L_n ae^2 + t d(ae)/dq), with db/dq = e x b.
 * Straight: arm = (a x b)/L, d(ae)/dq = e.(a x (e x b))/L - ae^2/L.
 * Wrapped: arm = r m, m = (a x b)/|a x b|, d(ae)/dq = r (e.c' - (e.m)(m.c'))/|a x b|.
 */
static int torque_partials(const pst_capsule *cap, const pst_capsule_params *p, int dof,
                           pst_real flexion, pst_real angle, pst_real *T, pst_real *dT_dth,
                           pst_real dT_dk[NS], pst_real dT_dp[NS])
{
    pst_pose pose;
    pst_real r[9], e[3], st[NS], sp[NS], sq = PST_R(0.0), sg, sgn;
    int rc, i, s;
    if ((rc = pst_dof_pose((pst_dof)dof, flexion, angle, &pose)) != PST_OK) return rc;
    if ((rc = pst_pose_rotation(&pose, (pst_side)cap->side, r)) != PST_OK) return rc;
    sg = cap->side == PST_SIDE_RIGHT ? PST_R(1.0) : PST_R(-1.0);
    if (dof == PST_DOF_IR || dof == PST_DOF_ER) {
        e[0] = sg * r[1];
        e[1] = sg * r[4];
        e[2] = sg * r[7];
    } else {
        e[0] = sg * PST_M(cos)(flexion * PST_DEG);
        e[1] = sg * PST_M(sin)(flexion * PST_DEG);
        e[2] = PST_R(0.0);
    }
    for (s = 0; s < NS; s++) st[s] = sp[s] = PST_R(0.0);
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) { /* bound: PST_CAPSULE_FIBRES */
        const pst_fibre *f = &cap->fibre[i];
        const pst_real *a = f->origin;
        pst_real b[3], c[3], d[3], eb[3], cd[3], len, ae, dae, strain, dtdp, ab;
        pst_fibre_law_out law;
        s = f->group;
        pst_mat_vec(r, f->insertion, b);
        pst_cross3(a, b, c);
        d[0] = b[0] - a[0];
        d[1] = b[1] - a[1];
        d[2] = b[2] - a[2];
        len = pst_norm3(d);
        if (!(len > PST_R(0.0))) return PST_E_GEOMETRY;
        pst_cross3(e, b, eb);
        pst_cross3(a, eb, cd); /* d(a x b)/dq */
        ab = pst_dot3(a, b);
        if (f->wraps && ab < f->cos_wrap * f->origin_norm * f->insertion_norm) {
            pst_real sc = pst_norm3(c);
            len = f->tangent_origin + f->tangent_insertion +
                  f->radius * (PST_M(atan2)(sc, ab) - f->wrap_angle);
            if (sc > PST_R(64.0) * PST_REAL_EPS * f->origin_norm * f->origin_norm) {
                pst_real em, mc, m[3];
                m[0] = c[0] / sc;
                m[1] = c[1] / sc;
                m[2] = c[2] / sc;
                em = pst_dot3(e, m);
                mc = pst_dot3(m, cd);
                ae = f->radius * em;
                dae = f->radius * (pst_dot3(e, cd) - em * mc) / sc;
            } else {
                /* a, b and the centre collinear: plane not unique, no moment arm
                 * about any axis through the centre can be defined smoothly */
                ae = PST_R(0.0);
                dae = PST_R(0.0);
            }
        } else {
            ae = pst_dot3(e, c) / len;
            dae = pst_dot3(e, cd) / len - ae * ae / len;
        }
        strain = (len - f->slack_length) / f->strain_length;
        pst_law_eval(f->stiffness, strain, &law);
        if (p->convention == PST_PRESTRAIN_OFFSET) {
            dtdp = law.slope; /* strain = L/L_ref - 2 + p */
        } else {
            /* slack = L_ref/p = L_n, stiffness = k L_ref / p, strain = L p / L_ref - 1 */
            pst_real pre = p->prestrain[s];
            dtdp = -law.tension / pre + law.slope * len / (f->slack_length * pre);
        }
        st[s] += law.tension * ae;
        sp[s] += dtdp * ae;
        sq += law.slope / f->strain_length * ae * ae + law.tension * dae;
    }
    sgn = dof_sign(dof) * PST_R(1e-3);
    *T = PST_R(0.0);
    for (s = 0; s < NS; s++) {
        *T += sgn * st[s];
        dT_dk[s] = sgn * st[s] / p->stiffness[s];
        dT_dp[s] = sgn * sp[s];
    }
    /* theta = sign * q_deg: dT/dtheta = sign * dT/dq_deg = 1e-3 * DEG * sq */
    *dT_dth = PST_R(1e-3) * PST_DEG * sq;
    if (!pst_is_finite(*T) || !pst_is_finite(*dT_dth)) return PST_E_NUMERIC;
    return PST_OK;
}

/* Points per laxity scan in solve_points: a measured curve (0.5..5 N*m in 0.5
 * steps) fits in one scan; a longer group takes several. Kept small so the
 * scan buffers stay within the firmware stack budget (make stack). */
#define SOLVE_CHUNK 16

/* Solve the rotation of n points, grouping points of the same dof and flexion
 * into one laxity curve (one scan). Bound: n <= PST_CALIB_MAX_OBS, each point
 * joins exactly one group. done[]: n ints of scratch. */
static int solve_points(const pst_capsule *cap, const pst_effects *fx, const pst_observation *pts,
                        unsigned n, pst_real *angles, int *status, int *done)
{
    unsigned i, j;
    int rc;
    for (i = 0; i < n; i++) done[i] = 0;
    for (i = 0; i < n; i++) {
        pst_real tq[SOLVE_CHUNK], an[SOLVE_CHUNK];
        int st[SOLVE_CHUNK];
        unsigned idx[SOLVE_CHUNK], m = 0, k;
        if (done[i]) continue;
        for (j = i; j < n && m < SOLVE_CHUNK; j++) {
            if (done[j] || pts[j].dof != pts[i].dof || pts[j].flexion_deg != pts[i].flexion_deg)
                continue;
            idx[m] = j;
            tq[m] = pts[j].torque_Nm;
            done[j] = 1;
            m++;
        }
        rc = pst_effects_laxity_curve(cap, fx, (pst_dof)pts[i].dof, pts[i].flexion_deg, tq, m, an,
                                      st);
        if (rc != PST_OK) return rc;
        for (k = 0; k < m; k++) {
            angles[idx[k]] = an[k];
            status[idx[k]] = st[k];
        }
    }
    return PST_OK;
}

/* capsule torques at the model angles of the n points (0 where skip[i]) */
static int torques_at(const pst_capsule *cap, const pst_observation *pts, unsigned n,
                      const pst_real *theta, const int *status, pst_real *t)
{
    unsigned i;
    int rc;
    for (i = 0; i < n; i++) {
        t[i] = PST_R(0.0);
        if (status[i] != PST_OK) continue;
        rc = pst_dof_restoring_torque(cap, (pst_dof)pts[i].dof, pts[i].flexion_deg, theta[i], &t[i]);
        if (rc != PST_OK) return rc;
    }
    return PST_OK;
}

/*
 * Jacobian rows d(angle)/d(x_j) * scale_j (scaled units) of n solved points
 * (measured-space angles, i.e. with the neutral offset) at the model x of
 * layout l; rows of points whose status is not OK are 0. The capsule in
 * *scratch is rebuilt for the central differences (twist, wrap radius) and
 * finally left at x.
 */
static int jacobian(const layout *l, const pst_real *x, const pst_observation *pts, unsigned n,
                    const pst_real *angles, const int *status, pst_capsule *scratch,
                    pst_real *tplus, pst_real *tminus, pst_real *jac, pst_real *dth,
                    pst_real *theta, int *live)
{
    pst_capsule_params p;
    pst_geometry g;
    pst_effects fx;
    unsigned i;
    int j, rc;
    pst_real km;
    x_to_model(l, x, &p, &g, &fx);
    km = fx.matrix_stiffness_Nm_deg;
    if ((rc = pst_capsule_init(scratch, &p, &g, (pst_side)l->side)) != PST_OK) return rc;
    for (i = 0; i < n; i++) {
        pst_real T, dk[NS], dp[NS], *row = &jac[i * NP];
        for (j = 0; j < NP; j++) row[j] = PST_R(0.0);
        dth[i] = PST_R(0.0);
        live[i] = PST_E_NUMERIC;
        theta[i] = angles[i] - fx.neutral_offset_deg * pst_effects_offset_sign(pts[i].dof);
        if (status[i] != PST_OK) continue;
        rc = torque_partials(scratch, &p, pts[i].dof, pts[i].flexion_deg, theta[i], &T, &dth[i],
                             dk, dp);
        if (rc != PST_OK) return rc;
        dth[i] += km; /* the matrix stiffness adds to the torque's slope */
        /* a torque that does not rise through the solution carries no information
         * in the linearisation: leave the row at 0 */
        if (!(dth[i] > PST_R(1e-9))) continue;
        live[i] = PST_OK;
        for (j = 0; j < NS; j++) {
            row[j] = -dk[j] / dth[i] * PST_CALIB_SCALE_K;
            row[NS + j] = -dp[j] / dth[i] * PST_CALIB_SCALE_P;
        }
        if (l->effect == PST_EFFECT_NEUTRAL_OFFSET)
            row[l->effect_slot] = pst_effects_offset_sign(pts[i].dof) * PST_CALIB_SCALE_OFFSET;
        else if (l->effect == PST_EFFECT_MATRIX_STIFFNESS)
            row[l->effect_slot] = -theta[i] / dth[i] * PST_CALIB_SCALE_MATRIX;
    }
    if (l->twist_slot >= 0) {
        pst_capsule_params q = p;
        pst_real hp = TWIST_STEP_DEG, hm = TWIST_STEP_DEG;
        if (p.twist_deg + hp > PST_TWIST_MAX_DEG) hp = PST_R(0.0);
        if (p.twist_deg - hm < -PST_TWIST_MAX_DEG) hm = PST_R(0.0);
        q.twist_deg = p.twist_deg + hp;
        if ((rc = pst_capsule_init(scratch, &q, &g, (pst_side)l->side)) != PST_OK) return rc;
        if ((rc = torques_at(scratch, pts, n, theta, live, tplus)) != PST_OK) return rc;
        q.twist_deg = p.twist_deg - hm;
        if ((rc = pst_capsule_init(scratch, &q, &g, (pst_side)l->side)) != PST_OK) return rc;
        if ((rc = torques_at(scratch, pts, n, theta, live, tminus)) != PST_OK) return rc;
        for (i = 0; i < n; i++)
            if (live[i] == PST_OK)
                jac[i * NP + l->twist_slot] =
                    -((tplus[i] - tminus[i]) / (hp + hm)) / dth[i] * PST_CALIB_SCALE_TWIST;
    }
    if (l->effect == PST_EFFECT_WRAP_RADIUS) {
        /* one-sided at a bound or where the larger sphere swallows an attachment */
        pst_geometry q = g;
        pst_real hp = WRAP_STEP_MM, hm = WRAP_STEP_MM;
        q.wrap_diameter = g.wrap_diameter + PST_R(2.0) * hp;
        rc = q.wrap_diameter <= PST_WRAP_DIAMETER_MAX
                 ? pst_capsule_init(scratch, &p, &q, (pst_side)l->side)
                 : PST_E_RANGE;
        if (rc != PST_OK) {
            hp = PST_R(0.0);
            if ((rc = pst_capsule_init(scratch, &p, &g, (pst_side)l->side)) != PST_OK) return rc;
        }
        if ((rc = torques_at(scratch, pts, n, theta, live, tplus)) != PST_OK) return rc;
        q.wrap_diameter = g.wrap_diameter - PST_R(2.0) * hm;
        if (q.wrap_diameter < PST_WRAP_DIAMETER_MIN) {
            hm = PST_R(0.0);
            q.wrap_diameter = g.wrap_diameter;
        }
        if ((rc = pst_capsule_init(scratch, &p, &q, (pst_side)l->side)) != PST_OK) return rc;
        if ((rc = torques_at(scratch, pts, n, theta, live, tminus)) != PST_OK) return rc;
        for (i = 0; i < n; i++)
            if (live[i] == PST_OK && hp + hm > PST_R(0.0))
                jac[i * NP + l->effect_slot] =
                    -((tplus[i] - tminus[i]) / (hp + hm)) / dth[i] * PST_CALIB_SCALE_WRAP;
    }
    if (l->twist_slot >= 0 || l->effect == PST_EFFECT_WRAP_RADIUS)
        if ((rc = pst_capsule_init(scratch, &p, &g, (pst_side)l->side)) != PST_OK) return rc;
    return PST_OK;
}

/* Solve (M) x = b by Cholesky for the n x n leading block of a row-major
 * NP-stride matrix; M is overwritten by its factor. Returns 0, -1 if not
 * positive definite. */
static int cholesky_solve(pst_real *m, int n, const pst_real *b, pst_real *x)
{
    int i, j, k;
    for (j = 0; j < n; j++) {
        pst_real d = m[j * NP + j];
        for (k = 0; k < j; k++) d -= m[j * NP + k] * m[j * NP + k];
        if (!(d > PST_R(0.0))) return -1;
        d = PST_M(sqrt)(d);
        m[j * NP + j] = d;
        for (i = j + 1; i < n; i++) {
            pst_real s = m[i * NP + j];
            for (k = 0; k < j; k++) s -= m[i * NP + k] * m[j * NP + k];
            m[i * NP + j] = s / d;
        }
    }
    for (i = 0; i < n; i++) {
        pst_real s = b[i];
        for (k = 0; k < i; k++) s -= m[i * NP + k] * x[k];
        x[i] = s / m[i * NP + i];
    }
    for (i = n - 1; i >= 0; i--) {
        pst_real s = x[i];
        for (k = i + 1; k < n; k++) s -= m[k * NP + i] * x[k];
        x[i] = s / m[i * NP + i];
    }
    return 0;
}

/* Eigen-decomposition of the symmetric n x n block of a (destroyed) by cyclic
 * Jacobi rotations: eigenvalues in eig, eigenvectors in the columns of v.
 * Bound: JACOBI_SWEEPS sweeps. */
static void jacobi_eigen(pst_real *a, int n, pst_real *eig, pst_real *v)
{
    int sweep, p, q, k;
    for (p = 0; p < n; p++)
        for (q = 0; q < n; q++) v[p * NP + q] = p == q ? PST_R(1.0) : PST_R(0.0);
    for (sweep = 0; sweep < JACOBI_SWEEPS; sweep++) {
        pst_real off = PST_R(0.0), diag = PST_R(0.0);
        for (p = 0; p < n; p++) {
            diag += a[p * NP + p] * a[p * NP + p];
            for (q = p + 1; q < n; q++) off += a[p * NP + q] * a[p * NP + q];
        }
        if (!(off > PST_REAL_EPS * PST_REAL_EPS * diag)) break;
        for (p = 0; p < n; p++) {
            for (q = p + 1; q < n; q++) {
                pst_real apq = a[p * NP + q], theta, t, c, s;
                if (apq == PST_R(0.0)) continue;
                theta = (a[q * NP + q] - a[p * NP + p]) / (PST_R(2.0) * apq);
                t = (theta >= PST_R(0.0) ? PST_R(1.0) : PST_R(-1.0)) /
                    (PST_M(fabs)(theta) + PST_M(sqrt)(theta * theta + PST_R(1.0)));
                c = PST_R(1.0) / PST_M(sqrt)(t * t + PST_R(1.0));
                s = t * c;
                for (k = 0; k < n; k++) { /* columns p, q */
                    pst_real akp = a[k * NP + p], akq = a[k * NP + q];
                    a[k * NP + p] = c * akp - s * akq;
                    a[k * NP + q] = s * akp + c * akq;
                }
                for (k = 0; k < n; k++) { /* rows p, q */
                    pst_real apk = a[p * NP + k], aqk = a[q * NP + k];
                    a[p * NP + k] = c * apk - s * aqk;
                    a[q * NP + k] = s * apk + c * aqk;
                }
                for (k = 0; k < n; k++) {
                    pst_real vkp = v[k * NP + p], vkq = v[k * NP + q];
                    v[k * NP + p] = c * vkp - s * vkq;
                    v[k * NP + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    for (p = 0; p < n; p++) eig[p] = a[p * NP + p];
}

/* Two-sided 97.5 % quantile of Student's t with nu degrees of freedom
 * (Cornish-Fisher expansion about the normal 1.959964; error < 1e-3 for nu >= 3). */
static pst_real t975(int nu)
{
    pst_real z = PST_R(1.959963985), z2 = z * z, v = (pst_real)nu;
    pst_real g1 = (z2 + PST_R(1.0)) * z / PST_R(4.0);
    pst_real g2 = ((PST_R(5.0) * z2 + PST_R(16.0)) * z2 + PST_R(3.0)) * z / PST_R(96.0);
    pst_real g3 = (((PST_R(3.0) * z2 + PST_R(19.0)) * z2 + PST_R(17.0)) * z2 - PST_R(15.0)) * z /
                  PST_R(384.0);
    pst_real g4 = ((((PST_R(79.0) * z2 + PST_R(776.0)) * z2 + PST_R(1482.0)) * z2 -
                    PST_R(1920.0)) * z2 - PST_R(945.0)) * z / PST_R(92160.0);
    if (nu < 1) return z;
    if (nu == 1) return PST_R(12.7062);
    if (nu == 2) return PST_R(4.3027);
    return z + g1 / v + g2 / (v * v) + g3 / (v * v * v) + g4 / (v * v * v * v);
}

static int check_obs(const pst_observation *o)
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

int pst_laxity_sensitivity(const pst_capsule_params *params, const pst_geometry *geometry,
                           int side, int with_twist, const pst_observation *point,
                           pst_capsule *scratch, pst_real *angle_deg, pst_real grad[NR])
{
    pst_real ang, tp, tm, jac[NP], x[NP], jdth, jtheta;
    int st, done, rc, j, jlive;
    layout l;
    if (params == NULL || geometry == NULL || point == NULL || scratch == NULL ||
        angle_deg == NULL || grad == NULL)
        return PST_E_NULL;
    if ((rc = check_obs(point)) != PST_OK) return rc;
    if ((rc = pst_capsule_init(scratch, params, geometry, (pst_side)side)) != PST_OK) return rc;
    if ((rc = solve_points(scratch, NULL, point, 1, &ang, &st, &done)) != PST_OK) return rc;
    if (st != PST_OK) return st;
    layout_base(&l, with_twist != 0, params, geometry, side);
    params_to_x(&l, params, x);
    rc = jacobian(&l, x, point, 1, &ang, &st, scratch, &tp, &tm, jac, &jdth, &jtheta, &jlive);
    if (rc != PST_OK) return rc;
    {
        /* the torque must rise through the solution for the derivative to exist */
        pst_real T, dth, dk[NS], dp[NS];
        rc = torque_partials(scratch, params, point->dof, point->flexion_deg, ang, &T, &dth, dk, dp);
        if (rc != PST_OK) return rc;
        if (!(dth > PST_R(1e-9))) return PST_E_NUMERIC;
    }
    for (j = 0; j < NR; j++) grad[j] = PST_R(0.0);
    for (j = 0; j < l.np; j++) grad[res_index(&l, j)] = jac[j] / param_scale(&l, j);
    *angle_deg = ang;
    return PST_OK;
}

/* sum of squared residuals of solved angles against the observations */
static pst_real residuals(const pst_observation *obs, unsigned n, const pst_real *ang,
                          pst_real *r)
{
    pst_real ss = PST_R(0.0);
    unsigned i;
    for (i = 0; i < n; i++) {
        r[i] = ang[i] - obs[i].angle_deg;
        ss += r[i] * r[i];
    }
    return ss;
}

/* residual evaluation at x: capsule + solve; returns PST_OK with *ok = 1 when
 * every observation is reached (status OK). */
static int eval_at(const layout *l, const pst_real x[NP], const pst_observation *obs, unsigned n,
                   pst_calibrate_work *w, pst_real *angles, int *ok, unsigned *bad)
{
    pst_capsule_params p;
    pst_geometry g;
    pst_effects fx;
    unsigned i;
    int rc;
    *ok = 0;
    x_to_model(l, x, &p, &g, &fx);
    if ((rc = pst_capsule_init(&w->capsule, &p, &g, (pst_side)l->side)) != PST_OK) return rc;
    if ((rc = solve_points(&w->capsule, &fx, obs, n, angles, w->status, w->done)) != PST_OK)
        return rc;
    for (i = 0; i < n; i++) {
        if (w->status[i] != PST_OK) {
            if (bad != NULL) *bad = i;
            return w->status[i];
        }
    }
    *ok = 1;
    return PST_OK;
}

/* Normal matrix a = J^T J and gradient g = J^T r over the fitted parameters. */
static void normal_equations(const pst_real *jac, const pst_real *r, unsigned n, int np,
                             pst_real *a, pst_real *g)
{
    unsigned i;
    int j, k;
    for (j = 0; j < np; j++) {
        g[j] = PST_R(0.0);
        for (k = 0; k < np; k++) a[j * NP + k] = PST_R(0.0);
    }
    for (i = 0; i < n; i++) {
        const pst_real *row = &jac[i * NP];
        for (j = 0; j < np; j++) {
            g[j] += row[j] * r[i];
            for (k = j; k < np; k++) a[j * NP + k] += row[j] * row[k];
        }
    }
    for (j = 0; j < np; j++)
        for (k = 0; k < j; k++) a[j * NP + k] = a[k * NP + j];
}

/* LM step on the free parameters: (A + lambda I) d = -g, d = 0 for frozen ones. */
static int lm_step(pst_calibrate_work *w, int np, const int *freeze, pst_real lambda)
{
    int map[NP], nf = 0, i, j;
    pst_real rhs[NP], sol[NP];
    for (j = 0; j < np; j++)
        if (!freeze[j]) map[nf++] = j;
    for (i = 0; i < nf; i++) {
        for (j = 0; j < nf; j++) w->m[i * NP + j] = w->a[map[i] * NP + map[j]];
        w->m[i * NP + i] += lambda;
        rhs[i] = -w->g[map[i]];
    }
    for (j = 0; j < np; j++) w->step[j] = PST_R(0.0);
    if (nf == 0) return 0;
    if (cholesky_solve(w->m, nf, rhs, sol) != 0) return -1;
    for (i = 0; i < nf; i++) w->step[map[i]] = sol[i];
    return 0;
}

/*
 * Covariance (scaled units) sigma^2 V diag(1/max(eig, sigma^2/NULL_SD^2)) V^T
 * of the fitted parameters from w->a; rank and condition.
 */
static void covariance(pst_calibrate_work *w, int np, pst_real sigma, int *rank, pst_real *cond)
{
    pst_real floor_eig = sigma * sigma / (PST_CALIB_NULL_SD * PST_CALIB_NULL_SD);
    pst_real emax = PST_R(0.0), emin;
    int i, j, k;
    for (i = 0; i < np; i++)
        for (j = 0; j < np; j++) w->m[i * NP + j] = w->a[i * NP + j];
    jacobi_eigen(w->m, np, w->eig, w->v);
    for (k = 0; k < np; k++)
        if (w->eig[k] > emax) emax = w->eig[k];
    emin = emax;
    *rank = 0;
    for (k = 0; k < np; k++) {
        if (w->eig[k] < emin) emin = w->eig[k];
        if (w->eig[k] > sigma * sigma) (*rank)++; /* SD along it below 1 population SD */
    }
    if (!(emin > emax * PST_REAL_EPS)) emin = emax * PST_REAL_EPS;
    *cond = emax > PST_R(0.0) ? emax / emin : PST_R(1.0) / PST_REAL_EPS;
    for (i = 0; i < np; i++) {
        for (j = 0; j < np; j++) {
            pst_real s = PST_R(0.0);
            for (k = 0; k < np; k++) {
                pst_real e = w->eig[k] > floor_eig ? w->eig[k] : floor_eig;
                s += w->v[i * NP + k] * w->v[j * NP + k] / e;
            }
            w->cov[i * NP + j] = sigma * sigma * s;
        }
    }
}

/* row^T C row, C the scaled covariance */
static pst_real quad_form(const pst_calibrate_work *w, const pst_real *row, int np)
{
    pst_real s = PST_R(0.0);
    int i, j;
    for (i = 0; i < np; i++)
        for (j = 0; j < np; j++) s += row[i] * w->cov[i * NP + j] * row[j];
    return s > PST_R(0.0) ? s : PST_R(0.0);
}

/* The 40 metrics and the candidate curves as a point list in w->cand. */
static void candidate_points(pst_calibrate_work *w)
{
    int i, d, f, t, k = 0;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        w->cand[k].dof = i / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES);
        w->cand[k].flexion_deg = pst_metric_flexion_deg[(i / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS];
        w->cand[k].torque_Nm = pst_metric_torque_Nm[i % PST_METRIC_TORQUES];
        w->cand[k].angle_deg = PST_R(0.0);
        k++;
    }
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < PST_CALIB_CURVE_FLEXION_COUNT; f++)
            for (t = 0; t < PST_CALIB_CURVE_POINTS; t++) {
                w->cand[k].dof = d;
                w->cand[k].flexion_deg = pst_calib_curve_flexion_deg[f];
                w->cand[k].torque_Nm = (pst_real)(t + 1);
                w->cand[k].angle_deg = PST_R(0.0);
                k++;
            }
}

/* log det(I + G C G^T / sigma^2) for m rows of G (m <= PST_CALIB_CURVE_POINTS).
 * Returns -1 when a row is missing (point not reached). */
static pst_real log_det_gain(const pst_calibrate_work *w, const int *rows, int m, int np,
                             pst_real sigma)
{
    pst_real s[PST_CALIB_CURVE_POINTS * NP], ld = PST_R(0.0);
    int i, j, k, l;
    for (i = 0; i < m; i++) {
        for (j = i; j < m; j++) {
            const pst_real *ri = &w->cand_jac[rows[i] * NP], *rj = &w->cand_jac[rows[j] * NP];
            pst_real v = PST_R(0.0);
            for (k = 0; k < np; k++)
                for (l = 0; l < np; l++) v += ri[k] * w->cov[k * NP + l] * rj[l];
            v /= sigma * sigma;
            s[i * NP + j] = s[j * NP + i] = v + (i == j ? PST_R(1.0) : PST_R(0.0));
        }
    }
    /* Cholesky in place: log det = 2 sum log L_ii */
    for (j = 0; j < m; j++) {
        pst_real d = s[j * NP + j];
        for (k = 0; k < j; k++) d -= s[j * NP + k] * s[j * NP + k];
        if (!(d > PST_R(0.0))) return PST_R(0.0);
        d = PST_M(sqrt)(d);
        s[j * NP + j] = d;
        ld += PST_R(2.0) * PST_M(log)(d);
        for (i = j + 1; i < m; i++) {
            pst_real v = s[i * NP + j];
            for (k = 0; k < j; k++) v -= s[i * NP + k] * s[j * NP + k];
            s[i * NP + j] = v / d;
        }
    }
    return ld;
}

/* Predicted metrics with bands and the best next measurement at the fit. */
static int advise(const layout *l, const pst_real *x, pst_real sigma, pst_real factor,
                  pst_calibrate_work *w, pst_calibrate_result *res)
{
    int rc, i, c, best = -1, np = l->np;
    pst_real best_gain = PST_R(-1.0);
    pst_capsule_params p;
    pst_geometry g;
    pst_effects fx;
    candidate_points(w);
    x_to_model(l, x, &p, &g, &fx);
    if ((rc = pst_capsule_init(&w->capsule, &p, &g, (pst_side)l->side)) != PST_OK) return rc;
    rc = solve_points(&w->capsule, &fx, w->cand, PST_CALIB_CAND_POINTS, w->cand_angle, w->status,
                      w->done);
    if (rc != PST_OK) return rc;
    rc = jacobian(l, x, w->cand, PST_CALIB_CAND_POINTS, w->cand_angle, w->status, &w->capsule,
                  w->tplus, w->tminus, w->cand_jac, w->jac_dth, w->jac_theta, w->jac_live);
    if (rc != PST_OK) return rc;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        res->metric_status[i] = w->status[i];
        res->metric_deg[i] = w->status[i] == PST_OK ? w->cand_angle[i] : PST_R(0.0);
        res->metric_band_deg[i] =
            w->status[i] == PST_OK ? factor * PST_M(sqrt)(quad_form(w, &w->cand_jac[i * NP], np))
                                   : PST_R(0.0);
    }
    for (c = 0; c < PST_CALIB_CANDIDATES; c++) {
        int rows[PST_CALIB_CURVE_POINTS], m, k, ok = 1;
        pst_real gain;
        if (c < PST_METRIC_COUNT) {
            rows[0] = c;
            m = 1;
        } else {
            m = PST_CALIB_CURVE_POINTS;
            for (k = 0; k < m; k++) rows[k] = PST_METRIC_COUNT + (c - PST_METRIC_COUNT) * m + k;
        }
        for (k = 0; k < m; k++)
            if (w->status[rows[k]] != PST_OK) ok = 0;
        if (!ok) continue;
        gain = log_det_gain(w, rows, m, np, sigma);
        if (gain > best_gain) {
            best_gain = gain;
            best = c;
        }
    }
    if (best < 0) {
        res->next.kind = 0;
        res->next.dof = 0;
        res->next.flexion_deg = res->next.torque_Nm = PST_R(0.0);
        res->next.gain = res->next.log_det_gain = PST_R(0.0);
        return PST_OK;
    }
    res->next.kind = best < PST_METRIC_COUNT ? 0 : 1;
    {
        int row = best < PST_METRIC_COUNT ? best
                                          : PST_METRIC_COUNT + (best - PST_METRIC_COUNT) *
                                                                   PST_CALIB_CURVE_POINTS +
                                                PST_CALIB_CURVE_POINTS - 1;
        res->next.dof = w->cand[row].dof;
        res->next.flexion_deg = w->cand[row].flexion_deg;
        res->next.torque_Nm = w->cand[row].torque_Nm;
    }
    res->next.log_det_gain = best_gain;
    res->next.gain = PST_R(1.0) - PST_M(exp)(PST_R(-0.5) * best_gain / (pst_real)np);
    return PST_OK;
}

int pst_calibrate(const pst_geometry *geometry, const pst_capsule_params *start,
                  const pst_observation *obs, unsigned n, const pst_calibrate_options *opt,
                  pst_calibrate_work *w, pst_calibrate_result *res, unsigned *bad_obs)
{
    pst_calibrate_options defaults;
    pst_capsule_params pf;
    pst_geometry gf;
    pst_effects fxf;
    pst_real cost, lambda, sigma, factor, dmax;
    unsigned i;
    int np, j, k, it, rc, ok, max_iter, fit_twist, freeze[NP];
    layout lay;
    memset(&pf, 0, sizeof pf); /* padding too: it is copied into the result */
    if (geometry == NULL || start == NULL || obs == NULL || w == NULL || res == NULL)
        return PST_E_NULL;
    if (opt == NULL) {
        memset(&defaults, 0, sizeof defaults);
        opt = &defaults;
    }
    if (n == 0 || n > PST_CALIB_MAX_OBS) return PST_E_ARG;
    if ((opt->fit_twist != 0 && opt->fit_twist != 1) ||
        (unsigned)opt->side > (unsigned)PST_SIDE_LEFT || opt->max_iterations < 0 ||
        opt->max_iterations > PST_CALIB_MAX_ITER || opt->fit_effect < PST_EFFECT_NONE ||
        opt->fit_effect >= PST_EFFECT_COUNT)
        return PST_E_ARG;
    if ((rc = pst_effects_check(&opt->effects)) != PST_OK) return rc;
    if (opt->effects.twist_deg != PST_R(0.0)) return PST_E_ARG; /* the twist is a parameter */
    if (!pst_is_finite(opt->noise_deg)) return PST_E_NONFINITE;
    if (opt->noise_deg < PST_R(0.0) || opt->noise_deg > PST_R(45.0)) return PST_E_RANGE;
    for (i = 0; i < n; i++)
        if ((rc = check_obs(&obs[i])) != PST_OK) {
            if (bad_obs != NULL) *bad_obs = i;
            return rc;
        }
    if (start->convention != PST_PRESTRAIN_OFFSET && start->convention != PST_PRESTRAIN_RATIO)
        return PST_E_ARG;
    memset(&out, 0, sizeof out); /* padding too: results compare with memcmp */
    fit_twist = opt->fit_twist || opt->fit_effect == PST_EFFECT_TWIST;
    layout_base(&lay, fit_twist, start, geometry, opt->side);
    lay.fx = opt->effects;
    if (opt->fit_effect > PST_EFFECT_TWIST) {
        lay.effect = opt->fit_effect;
        lay.effect_slot = lay.np;
        lay.np++;
    }
    np = lay.np;
    if (!pst_is_finite(start->twist_deg)) return PST_E_NONFINITE;
    params_to_x(&lay, start, w->x);
    for (j = 0; j < np; j++) {
        if (!pst_is_finite(w->x[j])) return PST_E_NONFINITE;
        if (w->x[j] < param_lo(&lay, j) || w->x[j] > param_hi(&lay, j)) return PST_E_RANGE;
    }
    max_iter = opt->max_iterations > 0 ? opt->max_iterations : PST_CALIB_MAX_ITER;

    rc = eval_at(&lay, w->x, obs, n, w, w->angle, &ok, bad_obs);
    if (rc != PST_OK) return rc;
    cost = residuals(obs, n, w->angle, w->resid);
    out.start_rmse_deg = PST_M(sqrt)(cost / (pst_real)n);
    out.evaluations = 1;
    out.iterations = 0;
    out.converged = 0;
    lambda = PST_R(-1.0);
    for (it = 0; it < max_iter; it++) { /* bound: max_iter <= PST_CALIB_MAX_ITER */
        int accepted = 0, tries;
        pst_real new_cost = cost;
        for (i = 0; i < n; i++) w->status[i] = PST_OK; /* rejected trials overwrote it */
        rc = jacobian(&lay, w->x, obs, n, w->angle, w->status, &w->capsule, w->tplus, w->tminus,
                      w->jac, w->jac_dth, w->jac_theta, w->jac_live);
        if (rc != PST_OK) return rc;
        normal_equations(w->jac, w->resid, n, np, w->a, w->g);
        if (lambda < PST_R(0.0)) {
            dmax = PST_R(0.0);
            for (j = 0; j < np; j++)
                if (w->a[j * NP + j] > dmax) dmax = w->a[j * NP + j];
            lambda = PST_R(1e-3) * (dmax > PST_R(0.0) ? dmax : PST_R(1.0));
        }
        /* active set: on a bound with the descent direction pointing out */
        for (j = 0; j < np; j++) {
            pst_real s = param_scale(&lay, j);
            freeze[j] = (w->x[j] <= param_lo(&lay, j) + PST_R(1e-6) * s && w->g[j] > PST_R(0.0)) ||
                        (w->x[j] >= param_hi(&lay, j) - PST_R(1e-6) * s && w->g[j] < PST_R(0.0));
        }
        for (tries = 0; tries < PST_CALIB_MAX_TRIES && !accepted &&
                        out.evaluations < PST_CALIB_MAX_EVALS;
             tries++) {
            pst_real smax = PST_R(0.0);
            if (lm_step(w, np, freeze, lambda) != 0) {
                lambda *= PST_R(4.0);
                continue;
            }
            for (j = 0; j < NP; j++) w->xt[j] = w->x[j];
            for (j = 0; j < np; j++) {
                pst_real sc = param_scale(&lay, j), v = w->x[j] + w->step[j] * sc;
                if (v < param_lo(&lay, j)) v = param_lo(&lay, j);
                if (v > param_hi(&lay, j)) v = param_hi(&lay, j);
                if (PST_M(fabs)(v - w->x[j]) / sc > smax) smax = PST_M(fabs)(v - w->x[j]) / sc;
                w->xt[j] = v;
            }
            if (!(smax > PST_R(1e-7))) break; /* no move left: stationary */
            rc = eval_at(&lay, w->xt, obs, n, w, w->trial_angle, &ok, NULL);
            out.evaluations++;
            /* a trial the model cannot take (torque not reached, or a larger wrap
             * sphere swallowing an attachment, or a sphere outside the diameter
             * range) is a rejected step */
            if (rc != PST_OK && rc != PST_E_UNREACHED && rc != PST_E_PRELOADED &&
                !((rc == PST_E_INSIDE || rc == PST_E_RANGE) && lay.effect == PST_EFFECT_WRAP_RADIUS))
                return rc;
            if (ok) {
                pst_real r2 = PST_R(0.0);
                for (i = 0; i < n; i++) {
                    pst_real d = w->trial_angle[i] - obs[i].angle_deg;
                    r2 += d * d;
                }
                new_cost = r2;
                if (new_cost < cost) accepted = 1;
            }
            if (!accepted) lambda *= PST_R(4.0);
        }
        if (!accepted) {
            out.converged = out.evaluations < PST_CALIB_MAX_EVALS;
            break;
        }
        for (j = 0; j < NP; j++) w->x[j] = w->xt[j];
        for (i = 0; i < n; i++) w->angle[i] = w->trial_angle[i];
        out.iterations++;
        lambda = lambda / PST_R(3.0);
        if (lambda < PST_R(1e-12)) lambda = PST_R(1e-12);
        {
            pst_real drop = cost - new_cost;
            cost = residuals(obs, n, w->angle, w->resid);
            if (drop <= PST_CALIB_REL_DROP * cost || cost <= PST_R(1e-12) * (pst_real)n) {
                out.converged = 1;
                break;
            }
        }
    }
    /* uncertainty at the final point (every observation is reached there) */
    for (i = 0; i < n; i++) w->status[i] = PST_OK;
    x_to_model(&lay, w->x, &pf, &gf, &fxf);
    rc = jacobian(&lay, w->x, obs, n, w->angle, w->status, &w->capsule, w->tplus, w->tminus,
                  w->jac, w->jac_dth, w->jac_theta, w->jac_live);
    if (rc != PST_OK) return rc;
    normal_equations(w->jac, w->resid, n, np, w->a, w->g);
    out.rmse_deg = PST_M(sqrt)(cost / (pst_real)n);
    if (opt->noise_deg > PST_R(0.0)) {
        sigma = opt->noise_deg;
        out.noise_source = PST_CALIB_NOISE_GIVEN;
        factor = PST_R(1.959963985);
    } else if ((int)n > np) {
        sigma = PST_M(sqrt)(cost / (pst_real)((int)n - np));
        out.noise_source = PST_CALIB_NOISE_ESTIMATED;
        if (sigma < PST_CALIB_NOISE_FLOOR_DEG) {
            sigma = PST_CALIB_NOISE_FLOOR_DEG;
            out.noise_source = PST_CALIB_NOISE_FLOORED;
        }
        factor = t975((int)n - np);
    } else {
        sigma = PST_CALIB_DEFAULT_NOISE_DEG;
        out.noise_source = PST_CALIB_NOISE_ASSUMED;
        factor = PST_R(1.959963985);
    }
    out.noise_deg = sigma;
    out.interval_factor = factor;
    covariance(w, np, sigma, &out.rank, &out.condition);
    for (j = 0; j < NR; j++) {
        for (k = 0; k < NR; k++) out.correlation[j * NR + k] = PST_R(0.0);
        out.std_error[j] = PST_R(0.0);
        out.determined[j] = PST_CALIB_FIXED;
    }
    out.effect_determined = PST_CALIB_FIXED;
    for (j = 0; j < np; j++) {
        int rj = res_index(&lay, j);
        pst_real se = PST_M(sqrt)(w->cov[j * NP + j]) * param_scale(&lay, j);
        int det = w->cov[j * NP + j] <= PST_R(1.0) ? PST_CALIB_DETERMINED : PST_CALIB_UNDETERMINED;
        if (rj >= NR) { /* the effect: its own fields */
            out.effect_value = w->x[j];
            out.effect_std_error = se;
            out.effect_determined = det;
            continue;
        }
        out.std_error[rj] = se;
        out.determined[rj] = det;
        for (k = 0; k < np; k++)
            if (res_index(&lay, k) < NR)
                out.correlation[rj * NR + res_index(&lay, k)] =
                    w->cov[j * NP + k] / PST_M(sqrt)(w->cov[j * NP + j] * w->cov[k * NP + k]);
    }
    for (i = 0; i < n; i++) {
        out.fitted_deg[i] = w->angle[i];
        out.fitted_band_deg[i] = factor * PST_M(sqrt)(quad_form(w, &w->jac[i * NP], np));
    }
    for (; i < PST_CALIB_MAX_OBS; i++) out.fitted_deg[i] = out.fitted_band_deg[i] = PST_R(0.0);
    out.params = pf;
    out.n_params = np;
    out.n_obs = (int)n;
    out.effect = lay.effect != PST_EFFECT_NONE ? lay.effect
                                               : (fit_twist ? PST_EFFECT_TWIST : PST_EFFECT_NONE);
    out.effects = fxf;
    if ((rc = advise(&lay, w->x, sigma, factor, w, &out)) != PST_OK) return rc;
    for (j = 0; j < NR * NR; j++)
        if (!pst_is_finite(out.correlation[j])) return PST_E_NUMERIC;
    for (j = 0; j < NR; j++)
        if (!pst_is_finite(out.std_error[j])) return PST_E_NUMERIC;
    if (!pst_is_finite(out.rmse_deg) || !pst_is_finite(out.condition) ||
        !pst_is_finite(out.effect_value) || !pst_is_finite(out.effect_std_error) ||
        !pst_is_finite(out.next.gain))
        return PST_E_NUMERIC;
    memcpy(res, &out, sizeof out);
    return PST_OK;
}
