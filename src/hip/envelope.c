/* SPDX-License-Identifier: BSD-3-Clause */
/* envelope.c - Chapter-3 manoeuvres, the envelope map and the what-if ranking.
 * Fixed work everywhere: fixed scans and fixed Illinois iterations, no early exit
 * (an unbracketed search still spends its refinement on a dummy bracket). */
#include "hip/hip.h"

/* ------------------------------------------------------------ searches ---- */

enum fn_kind { FN_PATH_TORQUE, FN_PATH_CLEAR, FN_ROT_TORQUE, FN_ROT_CLEAR };

typedef struct search_ctx {
    const pst_capsule *cap;
    const pst_implant *im;
    int which;          /* manoeuvre */
    pst_real flexion;   /* map cell */
    pst_real adduction;
    pst_real sign;      /* +1 IR, -1 ER */
    pst_real target;    /* torque threshold, N*m */
    pst_imp_frame fr;   /* the implant's pose-independent impingement terms */
} search_ctx;

static void path_pose(int which, pst_real t, pst_pose *p)
{
    if (which == PST_MANOEUVRE_ANTERIOR) {
        p->flexion_deg = -t;
        p->adduction_deg = PST_R(0.0);
        p->internal_rotation_deg = -t;
    } else {
        p->flexion_deg = PST_R(90.0) + t;
        p->adduction_deg = PST_R(0.5) * t;
        p->internal_rotation_deg = t;
    }
}

/* sectors: NULL or the sector forces there (N) */
static int path_torque(const pst_capsule *cap, int which, pst_real t, pst_path_torque *out,
                       pst_real *sectors)
{
    pst_pose pose;
    pst_real m[3], add, rot;
    int rc;
    path_pose(which, t, &pose);
    if ((rc = pst_capsule_moments_at(cap, &pose, m, &add, &rot, sectors)) != PST_OK) return rc;
    out->flexion_Nm = m[2];
    out->adduction_Nm = add;
    out->internal_rotation_Nm = rot;
    out->combined_Nm = PST_M(sqrt)(m[2] * m[2] + add * add + rot * rot);
    return PST_OK;
}

/* f(x) < 0 before the event, >= 0 at and after it */
static int fn_eval(const search_ctx *c, int kind, pst_real x, pst_real *fx)
{
    pst_pose pose;
    pst_impingement imp;
    pst_path_torque pt;
    int rc;
    switch (kind) {
    case FN_PATH_TORQUE:
        if ((rc = path_torque(c->cap, c->which, x, &pt, NULL)) != PST_OK) return rc;
        *fx = pt.combined_Nm - c->target;
        return PST_OK;
    case FN_PATH_CLEAR:
        path_pose(c->which, x, &pose);
        break;
    default:
        pose.flexion_deg = c->flexion;
        pose.adduction_deg = c->adduction;
        pose.internal_rotation_deg = c->sign * x;
        if (kind == FN_ROT_TORQUE) {
            pst_real m[3], add, rot;
            if ((rc = pst_capsule_moments_at(c->cap, &pose, m, &add, &rot, NULL)) != PST_OK) return rc;
            *fx = -c->sign * rot - c->target;
            return PST_OK;
        }
        break;
    }
    pst_imp_eval(c->im, &c->fr, &pose, 0, &imp); /* poses of the path or grid: within +-180 */
    *fx = -imp.clearance_deg;
    return PST_OK;
}

/* Illinois on [a, b] with fa < 0 <= fb, exactly `iters` evaluations. */
static int refine(const search_ctx *c, int kind, pst_real a, pst_real b, pst_real fa, pst_real fb,
                  int iters, pst_real *root)
{
    pst_real x = b;
    int it, side = 0;
    for (it = 0; it < iters; it++) {
        pst_real fx;
        int rc;
        x = (a * fb - b * fa) / (fb - fa);
        if ((rc = fn_eval(c, kind, x, &fx)) != PST_OK) return rc;
        pst_illinois_update(x, fx, &a, &fa, &b, &fb, &side);
    }
    if (!pst_is_finite(x)) return PST_E_NUMERIC;
    *root = x;
    return PST_OK;
}

/* Event on a sampled function f[0..n-1] at x0 + k*step: status PST_OK (root refined),
 * `at_start` (f[0] >= 0: *x = x0) or PST_E_UNREACHED (*x = 0). With sub > 1 the first
 * bracket is rescanned at step/sub (sub - 1 more evaluations, on a dummy bracket when
 * there is none) and its first sub-bracket refined: the same bracket as a scan of the
 * whole range at step/sub, unless f rises to >= 0 and falls back between two samples
 * of the coarse scan. Fixed work. */
static int locate(const search_ctx *c, int kind, const pst_real *f, int n, pst_real x0,
                  pst_real step, int sub, int iters, int at_start, pst_real *x, int *status)
{
    int k, first = -1, rc, found = 0;
    pst_real root, a, b, fa, fb, lo, h = step / (pst_real)sub;
    PST_ASSERT(n >= 2 && iters >= 1 && sub >= 1 && step > PST_R(0.0));
    for (k = 1; k < n; k++)
        if (first < 0 && f[k] >= PST_R(0.0) && f[k - 1] < PST_R(0.0)) first = k;
    if (f[0] >= PST_R(0.0)) first = -1;
    PST_ASSERT(first < n); /* a bracket index inside the scan */
    if (first > 0) {
        a = x0 + step * (pst_real)(first - 1);
        fa = f[first - 1];
        fb = f[first];
    } else { /* same work on a dummy bracket, result discarded */
        a = x0 + step * (pst_real)(n - 2);
        fa = PST_R(-1.0);
        fb = PST_R(1.0);
    }
    lo = a;
    b = a + step;
    for (k = 1; k < sub; k++) { /* bound: sub - 1 interior points */
        pst_real xk = lo + h * (pst_real)k, fk;
        if ((rc = fn_eval(c, kind, xk, &fk)) != PST_OK) return rc;
        if (found == 0) { /* the first sub-bracket with a sign change */
            if (fk >= PST_R(0.0)) {
                b = xk;
                fb = fk;
                found = 1;
            } else {
                a = xk;
                fa = fk;
            }
        }
    }
    if ((rc = refine(c, kind, a, b, fa, fb, iters, &root)) != PST_OK) return rc;
    if (f[0] >= PST_R(0.0)) {
        *x = x0;
        *status = at_start;
    } else if (first > 0) {
        *x = root;
        *status = PST_OK;
    } else {
        *x = PST_R(0.0);
        *status = PST_E_UNREACHED;
    }
    return PST_OK;
}

/* margin between an impingement and a capsule event on a range ending at end */
static void margin_of(pst_real cap_x, int cap_st, pst_real imp_x, int imp_st, pst_real end,
                      pst_real *margin, int *kind)
{
    int have_cap = cap_st != PST_E_UNREACHED, have_imp = imp_st != PST_E_UNREACHED;
    if (have_cap && have_imp) {
        *margin = imp_x - cap_x;
        *kind = PST_MARGIN_EXACT;
    } else if (have_cap) {
        *margin = end - cap_x;
        *kind = PST_MARGIN_AT_LEAST;
    } else if (have_imp) {
        *margin = imp_x - end;
        *kind = PST_MARGIN_AT_MOST;
    } else {
        *margin = PST_R(0.0);
        *kind = PST_MARGIN_NONE;
    }
}

/* ---------------------------------------------------------- manoeuvres ---- */

static int which_valid(pst_manoeuvre w) { return (unsigned)w <= (unsigned)PST_MANOEUVRE_POSTERIOR; }

int pst_manoeuvre_pose(pst_manoeuvre which, pst_real t, pst_pose *pose)
{
    if (pose == NULL) return PST_E_NULL;
    if (!which_valid(which)) return PST_E_ARG;
    if (!pst_is_finite(t)) return PST_E_NONFINITE;
    if (!(t >= PST_R(0.0) && t <= (pst_real)PST_PATH_SPAN_DEG)) return PST_E_RANGE;
    path_pose((int)which, t, pose);
    return PST_OK;
}

int pst_manoeuvre_torque(const pst_capsule *cap, pst_manoeuvre which, pst_real t,
                         pst_path_torque *out)
{
    pst_pose pose;
    int rc;
    if (cap == NULL || out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, cap)) return PST_E_ARG;
    if ((rc = pst_manoeuvre_pose(which, t, &pose)) != PST_OK) return rc;
    return path_torque(cap, (int)which, t, out, NULL);
}

static int check_cap_implant(const pst_capsule *cap, const pst_implant *im)
{
    if (cap == NULL || im == NULL) return PST_E_NULL;
    if (cap->ready != PST_CAPSULE_READY) return PST_E_ARG;
    return pst_implant_check(im);
}

int pst_manoeuvre_eval(const pst_capsule *cap, const pst_implant *im, pst_manoeuvre which,
                       pst_manoeuvre_result *out)
{
    pst_real tq[PST_PATH_TORQUE_SAMPLES], cl[PST_PATH_IMP_SAMPLES];
    pst_manoeuvre_result r;
    search_ctx c;
    pst_path_torque pt;
    pst_impingement imp;
    pst_pose pose;
    pst_real t_imp, cap_end, forces[PST_SECTORS];
    int k, rc;
    if (out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, cap) || PST_OVERLAP(out, im)) return PST_E_ARG;
    if ((rc = check_cap_implant(cap, im)) != PST_OK) return rc;
    if (!which_valid(which)) return PST_E_ARG;
    c.cap = cap;
    c.im = im;
    c.which = (int)which;
    c.flexion = c.adduction = PST_R(0.0);
    c.sign = PST_R(1.0);
    c.target = PST_DISLOCATION_TORQUE_NM;
    pst_imp_frame_init(im, &c.fr);
    /* the torque on a coarser grid than the clearance (10 degrees, its bracket
     * rescanned at 5): it is smooth along the path and the Illinois refinement
     * converges from a 5-degree bracket as from a 1-degree one; the clearance has
     * kinks (rim, bone box): 5 degrees, its bracket rescanned at 1 */
    for (k = 0; k < PST_PATH_TORQUE_SAMPLES; k++) /* bound: PST_PATH_TORQUE_SAMPLES */
        if ((rc = fn_eval(&c, FN_PATH_TORQUE, (pst_real)(k * PST_PATH_TORQUE_SCAN_DEG), &tq[k])) != PST_OK)
            return rc;
    for (k = 0; k < PST_PATH_IMP_SAMPLES; k++) /* bound: PST_PATH_IMP_SAMPLES */
        if ((rc = fn_eval(&c, FN_PATH_CLEAR, (pst_real)(k * PST_PATH_IMP_SCAN_DEG), &cl[k])) != PST_OK)
            return rc;
    r.torque_at_profile_end_Nm = tq[PST_PATH_PROFILE_DEG / PST_PATH_TORQUE_SCAN_DEG] + c.target;
    if ((rc = locate(&c, FN_PATH_TORQUE, tq, PST_PATH_TORQUE_SAMPLES, PST_R(0.0),
                     (pst_real)PST_PATH_TORQUE_SCAN_DEG, PST_PATH_TORQUE_SUBSTEPS, PST_PATH_REFINE,
                     PST_E_PRELOADED,
                     &r.capsule_limit_deg, &r.capsule_status)) != PST_OK)
        return rc;
    if ((rc = locate(&c, FN_PATH_CLEAR, cl, PST_PATH_IMP_SAMPLES, PST_R(0.0),
                     (pst_real)PST_PATH_IMP_SCAN_DEG, PST_PATH_IMP_SUBSTEPS, PST_PATH_IMP_REFINE,
                     PST_E_IMPINGED,
                     &r.impingement_deg, &r.impingement_status)) != PST_OK)
        return rc;
    cap_end = (pst_real)PST_PATH_SPAN_DEG;
    margin_of(r.capsule_limit_deg, r.capsule_status, r.impingement_deg, r.impingement_status,
              cap_end, &r.margin_deg, &r.margin_kind);
    /* the capsule at impingement (at the end of the path when not reached: same work) */
    t_imp = r.impingement_status == PST_E_UNREACHED ? cap_end : r.impingement_deg;
    path_pose(c.which, t_imp, &pose);
    if ((rc = path_torque(cap, c.which, t_imp, &pt, forces)) != PST_OK) return rc;
    pst_imp_eval(im, &c.fr, &pose, 0, &imp);
    if (r.impingement_status == PST_E_UNREACHED) {
        r.torque_at_impingement_Nm = PST_R(0.0);
        r.torques_at_impingement_Nm[0] = r.torques_at_impingement_Nm[1] =
            r.torques_at_impingement_Nm[2] = PST_R(0.0);
        for (k = 0; k < PST_SECTORS; k++) r.sector_forces_N[k] = PST_R(0.0);
        r.feature = PST_IMP_RIM;
    } else {
        r.torque_at_impingement_Nm = pt.combined_Nm;
        r.torques_at_impingement_Nm[0] = pt.flexion_Nm;
        r.torques_at_impingement_Nm[1] = pt.adduction_Nm;
        r.torques_at_impingement_Nm[2] = pt.internal_rotation_Nm;
        for (k = 0; k < PST_SECTORS; k++) r.sector_forces_N[k] = forces[k];
        r.feature = imp.feature;
    }
    *out = r;
    return PST_OK;
}

/* ----------------------------------------------------------------- map ---- */

static pst_real grid_flexion(int i) { return (pst_real)(PST_MAP_FLEXION_MIN + i * PST_MAP_FLEXION_STEP); }
static pst_real grid_adduction(int j) { return (pst_real)(PST_MAP_ADDUCTION_MIN + j * PST_MAP_ADDUCTION_STEP); }

int pst_map_flexion_deg(int i, pst_real *deg)
{
    if (deg == NULL) return PST_E_NULL;
    if (i < 0 || i >= PST_MAP_FLEXIONS) return PST_E_RANGE;
    *deg = grid_flexion(i);
    return PST_OK;
}

int pst_map_adduction_deg(int j, pst_real *deg)
{
    if (deg == NULL) return PST_E_NULL;
    if (j < 0 || j >= PST_MAP_ADDUCTIONS) return PST_E_RANGE;
    *deg = grid_adduction(j);
    return PST_OK;
}

/* h: the direction's PST_MAP_ROT_POINTS torque values (-sign moment - threshold at
 * x = -PST_LAXITY_NEG_DEG, ... in PST_MAP_ROT_STEP_DEG steps); g: room for the
 * clearance scan, which may be h itself (h is read before g is written) */
static int map_direction(search_ctx *c, const pst_real *h, pst_real *g, pst_map_dir *d)
{
    int k, rc;
    if ((rc = locate(c, FN_ROT_TORQUE, h, PST_MAP_ROT_POINTS, (pst_real)(-PST_LAXITY_NEG_DEG),
                     (pst_real)PST_MAP_ROT_STEP_DEG, 1, PST_MAP_ROT_REFINE, PST_E_PRELOADED,
                     &d->capsule_deg, &d->capsule_status)) != PST_OK)
        return rc;
    for (k = 0; k < PST_MAP_IMP_POINTS; k++)
        if ((rc = fn_eval(c, FN_ROT_CLEAR, (pst_real)(k * PST_MAP_IMP_STEP), &g[k])) != PST_OK)
            return rc;
    if ((rc = locate(c, FN_ROT_CLEAR, g, PST_MAP_IMP_POINTS, PST_R(0.0),
                     (pst_real)PST_MAP_IMP_STEP, PST_MAP_IMP_STEP, PST_PATH_IMP_REFINE, PST_E_IMPINGED,
                     &d->impingement_deg, &d->impingement_status)) != PST_OK)
        return rc;
    margin_of(d->capsule_deg, d->capsule_status, d->impingement_deg, d->impingement_status,
              (pst_real)PST_LAXITY_MAX_DEG, &d->margin_deg, &d->margin_kind);
    if (d->margin_kind == PST_MARGIN_NONE)
        d->protection = PST_CLEAR;
    else if (d->margin_kind == PST_MARGIN_AT_LEAST ||
             (d->margin_kind == PST_MARGIN_EXACT && d->margin_deg > PST_R(0.0)))
        d->protection = PST_PROTECTED;
    else
        d->protection = PST_UNPROTECTED;
    return PST_OK;
}

/* One scan of a cell for both directions: IR at x and ER at -x are the same
 * pose q = sign x, so the moment at q = -R..R (R = PST_PAIR_SCAN_DEG) gives both directions'
 * torque values, each -sign moment - threshold on the same number as
 * fn_eval's (ER at x = 0 was q = -0, now +0: the sine's zero differs in sign,
 * which changes no sum but one that is itself zero). MAP_CELL_POINTS capsule
 * evaluations per cell instead of 2 PST_MAP_ROT_POINTS (25 for 34). */
#define MAP_CELL_POINTS (((2 * PST_PAIR_SCAN_DEG) / PST_MAP_ROT_STEP_DEG) + 1)
#define MAP_BUF ((PST_MAP_IMP_POINTS > PST_MAP_ROT_POINTS) ? PST_MAP_IMP_POINTS : PST_MAP_ROT_POINTS)

static int cell_scan(search_ctx *c, pst_real ir[PST_MAP_ROT_POINTS], pst_real er[PST_MAP_ROT_POINTS])
{
    pst_real threshold = c->target;
    int k, rc = PST_OK;
    c->sign = PST_R(1.0); /* fn_eval at x = q: -rot - 0, which is -rot exactly */
    c->target = PST_R(0.0);
    for (k = 0; k < MAP_CELL_POINTS && rc == PST_OK; k++) { /* bound: MAP_CELL_POINTS */
        /* q = k STEP - PST_PAIR_SCAN_DEG: IR's point x = q, ER's x = -q */
        unsigned i = (unsigned)(k - ((PST_PAIR_SCAN_DEG - PST_LAXITY_NEG_DEG) / PST_MAP_ROT_STEP_DEG));
        unsigned e = (unsigned)(((PST_PAIR_SCAN_DEG + PST_LAXITY_NEG_DEG) / PST_MAP_ROT_STEP_DEG) - k);
        pst_real v = PST_R(0.0);
        rc = fn_eval(c, FN_ROT_TORQUE, (pst_real)((k * PST_MAP_ROT_STEP_DEG) - PST_PAIR_SCAN_DEG), &v);
        if (i < (unsigned)PST_MAP_ROT_POINTS) ir[i] = v - threshold;  /* -(+1) rot - threshold */
        if (e < (unsigned)PST_MAP_ROT_POINTS) er[e] = -v - threshold; /* -(-1) rot - threshold */
    }
    c->target = threshold;
    return rc;
}

int pst_envelope_map_eval(const pst_capsule *cap, const pst_implant *im, pst_real threshold,
                          pst_envelope_map *map)
{
    /* er: ER's torque values; buf: IR's, then each direction's clearance scan */
    pst_real er[PST_MAP_ROT_POINTS], buf[MAP_BUF];
    search_ctx c;
    pst_real worst = PST_R(1e30);
    int i, j, s, rc;
    if (map == NULL) return PST_E_NULL;
    if (PST_OVERLAP(map, cap) || PST_OVERLAP(map, im)) return PST_E_ARG;
    if ((rc = check_cap_implant(cap, im)) != PST_OK) return rc;
    if (!pst_is_finite(threshold)) return PST_E_NONFINITE;
    if (!(threshold > PST_R(0.0) && threshold <= PST_TORQUE_MAX_NM)) return PST_E_RANGE;
    c.cap = cap;
    c.im = im;
    c.which = 0;
    c.target = threshold;
    pst_imp_frame_init(im, &c.fr);
    /* the map is written in place: on a (not expected) solver error it is marked invalid */
    for (i = 0; i < PST_MAP_FLEXIONS; i++) {
        for (j = 0; j < PST_MAP_ADDUCTIONS; j++) {
            c.flexion = grid_flexion(i);
            c.adduction = grid_adduction(j);
            rc = cell_scan(&c, buf, er);
            for (s = 0; s < 2 && rc == PST_OK; s++) {
                pst_map_dir *d = &map->cell[i][j][s];
                c.sign = s == 0 ? PST_R(1.0) : PST_R(-1.0);
                rc = map_direction(&c, s == 0 ? buf : er, buf, d);
                if (rc == PST_OK && d->margin_kind != PST_MARGIN_NONE && d->margin_deg < worst)
                    worst = d->margin_deg;
            }
            if (rc != PST_OK) {
                map->threshold_Nm = PST_R(0.0);
                return rc;
            }
        }
    }
    map->threshold_Nm = threshold;
    map->worst_margin_deg = worst < PST_R(1e29) ? worst : PST_R(0.0);
    return PST_OK;
}

/* ------------------------------------------------------------- what-if ---- */

static int in_range(pst_real v, pst_real lo, pst_real hi)
{
    return pst_is_finite(v) && v >= lo && v <= hi;
}

/* Apply one alternative to copies of the plan. */
static int apply_alt(const pst_alternative *a, pst_capsule_params *p, pst_implant *im)
{
    pst_capsule_params nominal;
    pst_real bearing = im->liner == PST_LINER_DUAL_MOBILITY ? im->outer_diameter_mm
                                                            : im->head_diameter_mm;
    int s;
    if (!pst_is_finite(a->value) || !pst_is_finite(a->value2)) return PST_E_NONFINITE;
    switch (a->kind) {
    case PST_ALT_BASELINE: break;
    case PST_ALT_CUP_ANTEVERSION: im->cup_anteversion_deg += a->value; break;
    case PST_ALT_CUP_INCLINATION: im->cup_inclination_deg += a->value; break;
    case PST_ALT_STEM_ANTEVERSION: im->stem_anteversion_deg += a->value; break;
    case PST_ALT_HEAD_DIAMETER:
        if (im->liner == PST_LINER_DUAL_MOBILITY) im->outer_diameter_mm = a->value;
        else im->head_diameter_mm = a->value;
        break;
    case PST_ALT_STANDARD:
    case PST_ALT_LIPPED:
        /* same bearing size the capsule wraps: a dual-mobility plan becomes a head of its outer diameter */
        im->head_diameter_mm = bearing;
        im->liner = a->kind == PST_ALT_STANDARD ? PST_LINER_STANDARD : PST_LINER_LIPPED;
        if (a->kind == PST_ALT_LIPPED) {
            im->lip_height_mm = a->value;
            im->lip_position_deg = a->value2;
        }
        break;
    case PST_ALT_DUAL_MOBILITY:
        im->liner = PST_LINER_DUAL_MOBILITY;
        im->outer_diameter_mm = a->value;
        im->head_diameter_mm = a->value2;
        break;
    case PST_ALT_OFFSET: im->head_offset_mm = a->value; break;
    case PST_ALT_REPAIR:
    case PST_ALT_RELEASE:
        if (a->sectors < 1 || a->sectors > 63) return PST_E_ARG;
        if (a->kind == PST_ALT_RELEASE && !in_range(a->value, PST_R(0.01), PST_R(1.0)))
            return PST_E_RANGE;
        pst_capsule_params_nominal(&nominal);
        for (s = 0; s < PST_SECTORS; s++) {
            if (!(a->sectors & (1 << s))) continue;
            if (a->kind == PST_ALT_RELEASE) p->stiffness[s] *= a->value;
            else if (p->stiffness[s] < nominal.stiffness[s]) p->stiffness[s] = nominal.stiffness[s];
        }
        break;
    default: return PST_E_ARG;
    }
    return PST_OK;
}

/* cal, cap: the caller's pst_whatif_work */
static int eval_plan(const pst_capsule_params *p, const pst_geometry *g, pst_side side,
                     const pst_implant *im, pst_capsule *cal, pst_capsule *cap,
                     pst_whatif_result *r)
{
    int rc, m;
    if ((rc = pst_capsule_init(cal, p, g, side)) != PST_OK) return rc;
    if ((rc = pst_implant_capsule(cal, im, cap)) != PST_OK) return rc;
    for (m = 0; m < 2; m++)
        if ((rc = pst_manoeuvre_eval(cap, im, (pst_manoeuvre)m, &r->manoeuvre[m])) != PST_OK)
            return rc;
    r->worst = r->manoeuvre[1].margin_deg < r->manoeuvre[0].margin_deg ? 1 : 0;
    r->worst_margin_deg = r->manoeuvre[r->worst].margin_deg;
    return PST_OK;
}

/* an event for differences: one not reached is placed at the end of the path */
static pst_real event_at(pst_real x, int status)
{
    return status == PST_E_UNREACHED ? (pst_real)PST_PATH_SPAN_DEG : x;
}

/* a ranks before b */
static int better(const pst_whatif_result *a, unsigned ia, const pst_whatif_result *b, unsigned ib)
{
    if ((a->status == PST_OK) != (b->status == PST_OK)) return a->status == PST_OK;
    if (a->status == PST_OK && a->worst_margin_deg != b->worst_margin_deg)
        return a->worst_margin_deg > b->worst_margin_deg;
    return ia < ib;
}

/* 1 when an output (results, order, work) overlaps an input or another output */
static int whatif_overlaps(const pst_capsule_params *params, const pst_geometry *geometry,
                           const pst_implant *implant, const pst_alternative *alts, unsigned n,
                           const pst_whatif_result *results, const unsigned *order,
                           const pst_whatif_work *work)
{
    const void *out[3];
    size_t out_n[3];
    int k;
    out[0] = results;
    out_n[0] = n * sizeof *results;
    out[1] = order;
    out_n[1] = n * sizeof *order;
    out[2] = work;
    out_n[2] = sizeof *work;
    for (k = 0; k < 3; k++) /* bound: 3 outputs */
        if (pst_overlaps(out[k], out_n[k], params, sizeof *params) ||
            pst_overlaps(out[k], out_n[k], geometry, sizeof *geometry) ||
            pst_overlaps(out[k], out_n[k], implant, sizeof *implant) ||
            pst_overlaps(out[k], out_n[k], alts, n * sizeof *alts))
            return 1;
    return pst_overlaps(results, out_n[0], order, out_n[1]) || pst_overlaps(results, out_n[0], work, out_n[2]) ||
           pst_overlaps(order, out_n[1], work, out_n[2]);
}

int pst_whatif_eval(const pst_capsule_params *params, const pst_geometry *geometry, pst_side side,
                    const pst_implant *implant, const pst_alternative *alts, unsigned n,
                    pst_whatif_result *results, unsigned *order, pst_whatif_work *work)
{
    unsigned i, base = n;
    int rc;
    if (params == NULL || geometry == NULL || implant == NULL || alts == NULL ||
        results == NULL || order == NULL || work == NULL)
        return PST_E_NULL;
    if (n == 0 || n > PST_WHATIF_MAX) return PST_E_ARG;
    if ((unsigned)side > (unsigned)PST_SIDE_LEFT) return PST_E_ARG;
    if (whatif_overlaps(params, geometry, implant, alts, n, results, order, work)) return PST_E_ARG;
    /* the plan itself must be valid: its errors are the call's */
    if ((rc = pst_implant_check(implant)) != PST_OK) return rc;
    if ((rc = pst_capsule_init(&work->calibrated, params, geometry, side)) != PST_OK) return rc;
    for (i = 0; i < n; i++) { /* bound: n <= PST_WHATIF_MAX */
        pst_capsule_params p = *params;
        pst_implant im = *implant;
        pst_whatif_result *r = &results[i];
        r->d_impingement_deg = r->d_capsule_deg = PST_R(0.0);
        r->worst_margin_deg = PST_R(0.0);
        r->worst = 0;
        r->rank = 0;
        rc = apply_alt(&alts[i], &p, &im);
        if (rc == PST_OK) rc = eval_plan(&p, geometry, side, &im, &work->calibrated, &work->implanted, r);
        if (rc != PST_OK) {
            int m;
            for (m = 0; m < 2; m++) { /* defined contents for a failed alternative */
                pst_manoeuvre_result *z = &r->manoeuvre[m];
                int s;
                z->capsule_limit_deg = z->impingement_deg = z->margin_deg = PST_R(0.0);
                z->torque_at_impingement_Nm = z->torque_at_profile_end_Nm = PST_R(0.0);
                z->torques_at_impingement_Nm[0] = z->torques_at_impingement_Nm[1] =
                    z->torques_at_impingement_Nm[2] = PST_R(0.0);
                for (s = 0; s < PST_SECTORS; s++) z->sector_forces_N[s] = PST_R(0.0);
                z->capsule_status = z->impingement_status = rc;
                z->margin_kind = PST_MARGIN_NONE;
                z->feature = PST_IMP_RIM;
            }
        }
        r->status = rc;
        if (base == n && alts[i].kind == PST_ALT_BASELINE && rc == PST_OK) base = i;
    }
    if (base < n) {
        for (i = 0; i < n; i++) {
            pst_whatif_result *r = &results[i];
            const pst_manoeuvre_result *m, *b;
            if (r->status != PST_OK) continue;
            m = &r->manoeuvre[r->worst];
            b = &results[base].manoeuvre[r->worst];
            r->d_impingement_deg = event_at(m->impingement_deg, m->impingement_status) -
                                   event_at(b->impingement_deg, b->impingement_status);
            r->d_capsule_deg = event_at(m->capsule_limit_deg, m->capsule_status) -
                               event_at(b->capsule_limit_deg, b->capsule_status);
        }
    }
    /* insertion sort of the indices (n <= PST_WHATIF_MAX: at most 2016 comparisons) */
    for (i = 0; i < n; i++) {
        unsigned v = i, j;
        j = i;
        while (j > 0 && better(&results[v], v, &results[order[j - 1]], order[j - 1])) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = v;
    }
    for (i = 0; i < n; i++) results[order[i]].rank = (int)i + 1;
    return PST_OK;
}

static void alt(pst_alternative *a, unsigned *n, int kind, int sectors, pst_real v, pst_real v2)
{
    a[*n].kind = kind;
    a[*n].sectors = sectors;
    a[*n].value = v;
    a[*n].value2 = v2;
    (*n)++;
}

int pst_whatif_default_set(const pst_implant *im, pst_alternative *a, unsigned max, unsigned *n)
{
    static const pst_real steps[4] = {PST_R(-10.0), PST_R(-5.0), PST_R(5.0), PST_R(10.0)};
    static const pst_real heads[4] = {PST_R(28.0), PST_R(32.0), PST_R(36.0), PST_R(40.0)};
    static const pst_real outers[4] = {PST_R(36.0), PST_R(40.0), PST_R(44.0), PST_R(46.0)};
    unsigned k = 0;
    int i, rc;
    pst_real bearing;
    if (a == NULL || n == NULL) return PST_E_NULL;
    if (max < PST_WHATIF_DEFAULT_MAX) return PST_E_ARG;
    if (pst_overlaps(a, PST_WHATIF_DEFAULT_MAX * sizeof *a, im, sizeof *im) || PST_OVERLAP(n, im) ||
        pst_overlaps(n, sizeof *n, a, PST_WHATIF_DEFAULT_MAX * sizeof *a))
        return PST_E_ARG;
    if ((rc = pst_implant_bearing_diameter(im, &bearing)) != PST_OK) return rc;
    alt(a, &k, PST_ALT_BASELINE, 0, PST_R(0.0), PST_R(0.0));
    for (i = 0; i < 4; i++) alt(a, &k, PST_ALT_CUP_ANTEVERSION, 0, steps[i], PST_R(0.0));
    for (i = 0; i < 4; i++) alt(a, &k, PST_ALT_CUP_INCLINATION, 0, steps[i], PST_R(0.0));
    for (i = 0; i < 4; i++) {
        pst_real d = im->liner == PST_LINER_DUAL_MOBILITY ? outers[i] : heads[i];
        if (d != bearing) alt(a, &k, PST_ALT_HEAD_DIAMETER, 0, d, PST_R(0.0));
    }
    if (im->liner != PST_LINER_STANDARD) alt(a, &k, PST_ALT_STANDARD, 0, PST_R(0.0), PST_R(0.0));
    if (im->liner != PST_LINER_LIPPED)
        alt(a, &k, PST_ALT_LIPPED, 0, im->lip_height_mm, im->lip_position_deg);
    if (im->liner != PST_LINER_DUAL_MOBILITY) /* same cup: outer = head + 8 mm, 22 mm inner head */
        alt(a, &k, PST_ALT_DUAL_MOBILITY, 0, bearing + PST_R(8.0), PST_R(22.0));
    alt(a, &k, PST_ALT_OFFSET, 0, im->head_offset_mm + PST_R(4.0), PST_R(0.0));
    alt(a, &k, PST_ALT_OFFSET, 0, im->head_offset_mm - PST_R(4.0), PST_R(0.0));
    alt(a, &k, PST_ALT_REPAIR, 0x30, PST_R(0.0), PST_R(0.0));  /* posterior: sectors 5, 6 */
    alt(a, &k, PST_ALT_REPAIR, 0x03, PST_R(0.0), PST_R(0.0));  /* anterior: sectors 1, 2 */
    alt(a, &k, PST_ALT_RELEASE, 0x30, PST_R(0.2), PST_R(0.0)); /* posterior release, 80% loss */
    alt(a, &k, PST_ALT_RELEASE, 0x03, PST_R(0.2), PST_R(0.0)); /* anterior release */
    *n = k;
    return PST_OK;
}
