/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_plan.c - a balancing plan: the grid of candidate adjustments (femoral
 * component rotation and position, insert thickness, a graded release), each
 * candidate's gaps and VV laxity by warm-started equilibrium solves, the
 * ranking by the balance objective, and the top plans evaluated in full by
 * pst_knee_balance_eval and an ADL cycle (pst_knee_plan.h). */
#include <string.h>

#include "knee/knee.h"
#include "pst_knee_plan.h"

#define PLAN_ROT_MAX PST_R(10.0)     /* deg, |vv|, |ie| of one adjustment */
#define PLAN_TR_MAX PST_R(10.0)      /* mm, |ap|, |si|, |insert| */
#define PLAN_INSERT_MIN PST_R(0.5)   /* mm, the thinnest foundation */
#define PLAN_GRADE_MAX 9
#define PLAN_RAMP 8                  /* compression steps from +200 N to the distraction */
#define PLAN_VV_END 5                /* N*m of the laxity window's ends */

/* The plan's stages, not static so that the compiler does not inline them
 * (each called once) into pst_knee_plan: their registers and locals then
 * stay off the frame under pst_knee_balance_eval's deep call path, which
 * keeps the Cortex-M4F stack within make stack's gate. */
PST_INTERNAL int pst_knee_plan_sweep(const pst_knee *k, const pst_knee_plan_options *o, unsigned n,
                                     pst_knee_plan_work *w, pst_knee_plan_result *out);
PST_INTERNAL int pst_knee_plan_adl(const pst_knee *k, const pst_knee_plan_options *o, pst_knee_plan_work *w,
                                   pst_knee_plan_result *out);
PST_INTERNAL void pst_knee_plan_setup(const pst_knee_plan_options *o, int index, pst_knee_plan_work *w,
                                      pst_knee_plan_detail *d);
PST_INTERNAL void pst_knee_plan_finish(const pst_knee_plan_options *o, const pst_knee_plan_work *w,
                                       pst_knee_plan_detail *d);
PST_INTERNAL int pst_knee_plan_check(const pst_knee *knee, const pst_knee_plan_options *o, pst_knee_plan_work *w,
                                     const pst_knee_plan_result *out, unsigned *n);

int pst_knee_plan_defaults(pst_knee_plan_options *o)
{
    int d;
    if (o == NULL) return PST_E_NULL;
    memset(o, 0, sizeof *o);
    for (d = 0; d < PST_KNEE_PLAN_DIMS; d++) {
        o->levels[d] = d <= PST_KNEE_PLAN_IE ? 5 : (d <= PST_KNEE_PLAN_SI ? 3 : 1);
        o->step[d] = PST_R(1.0);
    }
    o->release_structure = PST_KNEE_MCL_SUPERFICIAL;
    o->n_top = PST_KNEE_PLAN_TOP;
    o->n_adl = 3;
    o->adl_activity = PST_KNEE_ADL_GAIT;
    o->vv_window[0] = PST_R(0.5);
    o->vv_window[1] = PST_R(5.0);
    o->w_vv = PST_R(1.0);
    o->w_change = PST_R(0.01);
    return PST_OK;
}

/* The options' contract; *n the grid's size. */
static int plan_options_ok(const pst_knee_plan_options *o, unsigned *n)
{
    int d;
    *n = 1;
    for (d = 0; d < PST_KNEE_PLAN_DIMS; d++) {
        int l = o->levels[d];
        if (l < 1 || l > PST_KNEE_PLAN_LEVELS_MAX || (d < PST_KNEE_PLAN_RELEASE && l % 2 == 0)) return PST_E_ARG;
        *n *= (unsigned)l;
    }
    if (*n > (unsigned)PST_KNEE_PLAN_MAX_CANDIDATES) return PST_E_ARG;
    if (o->release_structure < 0 || o->release_structure >= PST_KNEE_STRUCTURES) return PST_E_ARG;
    if (o->n_top < 1 || o->n_top > PST_KNEE_PLAN_TOP || o->n_adl < 0 || o->n_adl > o->n_top) return PST_E_ARG;
    if (o->adl_activity < 0 || o->adl_activity >= PST_KNEE_ADLS) return PST_E_ARG;
    for (d = 0; d < PST_KNEE_PLAN_RELEASE; d++) {
        pst_real lim = d <= PST_KNEE_PLAN_IE ? PST_KNEE_PLAN_STEP_DEG_MAX : PST_KNEE_PLAN_STEP_MM_MAX;
        if (!pst_is_finite(o->step[d])) return PST_E_NONFINITE;
        if (!(o->step[d] > PST_R(0.0)) || o->step[d] > lim) return PST_E_RANGE;
    }
    if (!pst_is_finite(o->vv_window[0]) || !pst_is_finite(o->vv_window[1]) || !pst_is_finite(o->w_vv) ||
        !pst_is_finite(o->w_change))
        return PST_E_NONFINITE;
    if (!(o->vv_window[0] >= PST_R(0.0)) || o->vv_window[1] < o->vv_window[0] ||
        o->vv_window[1] > PST_KNEE_PLAN_WINDOW_MAX || o->w_vv < PST_R(0.0) || o->w_vv > PST_KNEE_PLAN_WEIGHT_MAX ||
        o->w_change < PST_R(0.0) || o->w_change > PST_KNEE_PLAN_WEIGHT_MAX)
        return PST_E_RANGE;
    return PST_OK;
}

/* Level offsets of candidate `index` (release fastest), and the change term. */
static pst_real plan_offsets(const pst_knee_plan_options *o, unsigned index, int off[PST_KNEE_PLAN_DIMS])
{
    pst_real change = PST_R(0.0);
    int d;
    for (d = PST_KNEE_PLAN_DIMS - 1; d >= 0; d--) { /* bound: PST_KNEE_PLAN_DIMS */
        unsigned l = (unsigned)o->levels[d];
        int i = (int)(index % l);
        index /= l;
        off[d] = d == PST_KNEE_PLAN_RELEASE ? i : i - (o->levels[d] - 1) / 2;
        change += (pst_real)(off[d] * off[d]);
    }
    return change;
}

static void plan_adjust_of(const pst_knee_plan_options *o, const int off[PST_KNEE_PLAN_DIMS],
                           pst_knee_plan_adjust *a)
{
    a->vv_deg = o->step[PST_KNEE_PLAN_VV] * (pst_real)off[PST_KNEE_PLAN_VV];
    a->ie_deg = o->step[PST_KNEE_PLAN_IE] * (pst_real)off[PST_KNEE_PLAN_IE];
    a->ap_mm = o->step[PST_KNEE_PLAN_AP] * (pst_real)off[PST_KNEE_PLAN_AP];
    a->si_mm = o->step[PST_KNEE_PLAN_SI] * (pst_real)off[PST_KNEE_PLAN_SI];
    a->insert_mm = o->step[PST_KNEE_PLAN_INSERT] * (pst_real)off[PST_KNEE_PLAN_INSERT];
    a->release_structure = o->release_structure;
    a->release_grade = off[PST_KNEE_PLAN_RELEASE];
}

int pst_knee_plan_candidate_adjust(const pst_knee_plan_options *o, unsigned index, pst_knee_plan_adjust *out)
{
    int off[PST_KNEE_PLAN_DIMS], rc;
    unsigned n;
    if (o == NULL || out == NULL) return PST_E_NULL;
    if ((rc = plan_options_ok(o, &n)) != PST_OK) return rc;
    if (index >= n) return PST_E_ARG;
    (void)plan_offsets(o, index, off);
    plan_adjust_of(o, off, out);
    return PST_OK;
}

/* ---- applying an adjustment ---------------------------------------------- */

/* Reference length and the released slack length of fibre f at grade g;
 * 0 when the release leaves no positive slack length. */
static pst_real plan_released_slack(const pst_knee_bundle *f, int g)
{
    pst_real d[3], lref, e;
    int j;
    for (j = 0; j < 3; j++) d[j] = f->femur[j] - f->tibia[j];
    lref = PST_M(sqrt)(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(lref > PST_R(0.0))) return f->slack_length; /* coincident at the reference pose: no pre-strain to shift */
    e = lref / f->slack_length - PST_KNEE_PLAN_RELEASE_PRESTRAIN * (pst_real)g; /* 1 + pre-strain */
    return e > PST_R(0.0) && pst_is_finite(lref / e) ? lref / e : PST_R(0.0);
}

static int plan_adjust_ok(const pst_knee *k, const pst_knee_plan_adjust *a)
{
    unsigned i;
    int c;
    if (!(k->foundation[0][0] > PST_R(0.0)) || k->n_bundles > (unsigned)PST_KNEE_MAX_BUNDLES) return PST_E_ARG;
    if (a->release_structure < 0 || a->release_structure >= PST_KNEE_STRUCTURES || a->release_grade < 0 ||
        a->release_grade > PLAN_GRADE_MAX)
        return PST_E_ARG;
    if (!pst_is_finite(a->vv_deg) || !pst_is_finite(a->ie_deg) || !pst_is_finite(a->ap_mm) ||
        !pst_is_finite(a->si_mm) || !pst_is_finite(a->insert_mm))
        return PST_E_NONFINITE;
    if (PST_M(fabs)(a->vv_deg) > PLAN_ROT_MAX || PST_M(fabs)(a->ie_deg) > PLAN_ROT_MAX ||
        PST_M(fabs)(a->ap_mm) > PLAN_TR_MAX || PST_M(fabs)(a->si_mm) > PLAN_TR_MAX ||
        PST_M(fabs)(a->insert_mm) > PLAN_TR_MAX || k->implant.thickness + a->insert_mm < PLAN_INSERT_MIN)
        return PST_E_RANGE;
    for (c = 0; c < 2; c++)
        if (PST_M(fabs)(k->implant.compartment[c].insert_centre[1] + a->insert_mm) > PST_KNEE_COORD_MAX)
            return PST_E_RANGE;
    for (i = 0; i < k->n_bundles && a->release_grade > 0; i++) /* bound: PST_KNEE_MAX_BUNDLES */
        if (k->bundle[i].structure == a->release_structure && !(plan_released_slack(&k->bundle[i], a->release_grade) > 0))
            return PST_E_RANGE;
    return PST_OK;
}

/* The midpoint of the two condyles' surface points at `deg`, as placed now. */
static void plan_pivot(const pst_knee *k, pst_real deg, pst_real p[3])
{
    pst_real q[3], r[3];
    int c, j;
    p[0] = p[1] = p[2] = PST_R(0.0);
    for (c = 0; c < 2; c++) {
        pst_knee_design_point(k, c, deg, q);
        pst_mat_vec(k->component.rotation, q, r);
        for (j = 0; j < 3; j++) p[j] += PST_R(0.5) * (r[j] + k->component.translation[j]);
    }
}

/* Component: varus (-s about x: the medial condyle down), then external
 * rotation (-s about y: the medial posterior condyle forward), then shifts. */
static void plan_place(pst_knee *k, const pst_knee_plan_adjust *a)
{
    pst_real r[9], p[3], s = (pst_real)k->side;
    plan_pivot(k, PST_R(0.0), p);
    pst_knee_rotation(PST_R(0.0), -s * a->vv_deg * PST_DEG, PST_R(0.0), r);
    pst_knee_about(r, p, k->component.rotation, k->component.translation);
    plan_pivot(k, PST_R(90.0), p);
    pst_knee_rotation(PST_R(0.0), PST_R(0.0), -s * a->ie_deg * PST_DEG, r);
    pst_knee_about(r, p, k->component.rotation, k->component.translation);
    k->component.translation[0] += a->ap_mm;
    k->component.translation[1] += a->si_mm;
}

int pst_knee_plan_apply(const pst_knee *knee, const pst_knee_plan_adjust *a, pst_knee *out)
{
    unsigned i;
    int rc;
    if (knee == NULL || a == NULL || out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, a) || (out != knee && PST_OVERLAP(out, knee))) return PST_E_ARG;
    if ((rc = plan_adjust_ok(knee, a)) != PST_OK) return rc;
    if (out != knee) *out = *knee;
    for (i = 0; i < out->n_bundles && a->release_grade > 0; i++) { /* bound: PST_KNEE_MAX_BUNDLES */
        pst_knee_bundle *f = &out->bundle[i];
        if (f->structure != a->release_structure) continue;
        f->slack_length = plan_released_slack(f, a->release_grade);
        f->stiffness *= PST_R(1.0) - PST_KNEE_PLAN_RELEASE_STIFFNESS * (pst_real)a->release_grade;
    }
    if (a->insert_mm != PST_R(0.0)) {
        pst_rigid keep = out->component; /* pst_knee_set_implant resets the placement */
        int c;
        for (c = 0; c < 2; c++) out->implant.compartment[c].insert_centre[1] += a->insert_mm;
        out->implant.thickness += a->insert_mm;
        rc = pst_knee_set_implant(out, &out->implant); /* checked above: cannot fail */
        PST_ASSERT(rc == PST_OK);
        out->component = keep;
    }
    plan_place(out, a);
    return PST_OK;
}

/* ---- the objective -------------------------------------------------------- */

static pst_real plan_outside(pst_real x, const pst_real w[2])
{
    return x > w[1] ? x - w[1] : (x < w[0] ? w[0] - x : PST_R(0.0));
}

/* Terms from gaps (g: [0 / 90][medial, lateral] flattened) and laxities (the header comment). */
static void plan_terms(const pst_knee_plan_options *o, const pst_real *g, const pst_real lax[2],
                       pst_real change, pst_knee_plan_terms *t)
{
    t->ml_0 = g[0] - g[1];
    t->ml_90 = g[2] - g[3];
    t->ef = PST_R(0.5) * (g[0] + g[1]) - PST_R(0.5) * (g[2] + g[3]);
    t->vv_0 = plan_outside(lax[0], o->vv_window);
    t->vv_90 = plan_outside(lax[1], o->vv_window);
    t->change = change;
    t->objective = t->ml_0 * t->ml_0 + t->ml_90 * t->ml_90 + t->ef * t->ef +
                   o->w_vv * (t->vv_0 * t->vv_0 + t->vv_90 * t->vv_90) + o->w_change * change;
}

static void plan_balance_laxity(const pst_knee_balance *b, pst_real lax[2])
{
    int f;
    for (f = 0; f < 2; f++) lax[f] = b->vv_deg[f][5 + PLAN_VV_END] - b->vv_deg[f][5 - PLAN_VV_END];
}

int pst_knee_plan_terms_of(const pst_knee_plan_options *o, const pst_knee_balance *b, pst_real change,
                           pst_knee_plan_terms *out)
{
    pst_real lax[2];
    unsigned n;
    int f, c, rc;
    if (o == NULL || b == NULL || out == NULL) return PST_E_NULL;
    if ((rc = plan_options_ok(o, &n)) != PST_OK) return rc;
    if (!pst_is_finite(change)) return PST_E_NONFINITE;
    if (change < PST_R(0.0)) return PST_E_RANGE;
    for (f = 0; f < 2; f++)
        for (c = 0; c < PST_KNEE_LAXITY_STEPS; c++)
            if (!pst_is_finite(b->vv_deg[f][c]) || (c < 2 && !pst_is_finite(b->gap[f][c]))) return PST_E_NONFINITE;
    plan_balance_laxity(b, lax);
    plan_terms(o, &b->gap[0][0], lax, change, out);
    return PST_OK;
}

/* ---- evaluating candidates ------------------------------------------------ */

/* The unadjusted knee's poses the candidates start from: at 0 and 90 deg the
 * distracted pose (reached in PLAN_RAMP steps from the 200 N balance) and the
 * poses at -5 and +5 N*m (continued in 1 N*m steps). */
static int plan_starts(const pst_knee *k, pst_knee_plan_work *w)
{
    pst_knee_loads *l = &w->loads;
    int f, i, j;
    for (f = 0; f < PST_KNEE_BALANCE_FLEXIONS; f++) {
        pst_real phi = PST_R(90.0) * (pst_real)f;
        int rc;
        memset(l, 0, sizeof *l);
        l->compression = PST_KNEE_LAXITY_COMPRESSION;
        if ((rc = pst_knee_solve(k, phi, l, NULL, &w->state)) != PST_OK) return rc;
        w->neutral = w->state.coords;
        for (i = 1; i <= PLAN_RAMP; i++) { /* bound: PLAN_RAMP */
            l->compression = PST_KNEE_LAXITY_COMPRESSION - (PST_KNEE_LAXITY_COMPRESSION + PST_KNEE_GAP_DISTRACTION) *
                                                               (pst_real)i / (pst_real)PLAN_RAMP;
            if ((rc = pst_knee_solve(k, phi, l, &w->state.coords, &w->state)) != PST_OK) return rc;
        }
        w->start[f][0] = w->state.coords;
        l->compression = PST_KNEE_LAXITY_COMPRESSION;
        for (j = 1; j <= 2; j++) {
            w->state.coords = w->neutral;
            for (i = 1; i <= PLAN_VV_END; i++) { /* bound: PLAN_VV_END */
                l->vv = (pst_real)(j == 1 ? -i : i);
                if ((rc = pst_knee_solve(k, phi, l, &w->state.coords, &w->state)) != PST_OK) return rc;
            }
            w->start[f][j] = w->state.coords;
        }
    }
    return PST_OK;
}

/* Candidate on w->knee: 6 solves from the unadjusted poses. */
static int plan_fast(pst_knee_plan_work *w, const pst_knee_plan_options *o, pst_real change,
                     pst_knee_plan_candidate *cd)
{
    pst_knee_loads *l = &w->loads;
    int f, j, c, rc;
    cd->converged = 1;
    for (f = 0; f < PST_KNEE_BALANCE_FLEXIONS; f++) {
        for (j = 0; j < 3; j++) {
            memset(l, 0, sizeof *l);
            l->compression = j == 0 ? -PST_KNEE_GAP_DISTRACTION : PST_KNEE_LAXITY_COMPRESSION;
            if (j > 0) l->vv = (pst_real)(j == 1 ? -PLAN_VV_END : PLAN_VV_END);
            rc = pst_knee_solve_from(&w->knee, PST_R(90.0) * (pst_real)f, l, &w->start[f][j], &w->state);
            if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
            if (w->state.converged == 0) cd->converged = 0;
            if (j == 0)
                for (c = 0; c < 2; c++) cd->gap[f][c] = -w->state.overlap[c];
            else
                w->vv[j - 1] = w->state.coords.vv;
        }
        cd->vv_laxity[f] = w->vv[1] - w->vv[0];
    }
    plan_terms(o, &cd->gap[0][0], cd->vv_laxity, change, &cd->terms);
    return PST_OK;
}

/* a before b: converged first, then the smaller objective, then the smaller index. */
static int plan_before(const pst_knee_plan_candidate *a, const pst_knee_plan_candidate *b)
{
    if (a->converged != b->converged) return a->converged > b->converged;
    if (a->terms.objective != b->terms.objective) return a->terms.objective < b->terms.objective;
    return a->index < b->index;
}

static void plan_sort(pst_knee_plan_candidate *r, unsigned n, pst_knee_plan_candidate *x)
{
    unsigned i, j;
    for (i = 1; i < n; i++) { /* bound: PST_KNEE_PLAN_MAX_CANDIDATES (insertion sort) */
        *x = r[i];
        for (j = i; j > 0 && plan_before(x, &r[j - 1]); j--) r[j] = r[j - 1]; /* bound: i */
        r[j] = *x;
    }
}

/* ---- the plans evaluated in full ------------------------------------------ */

/* Detail of candidate `index` (-1: the unadjusted knee) before its balance;
 * its change term into w->change. */
void pst_knee_plan_setup(const pst_knee_plan_options *o, int index, pst_knee_plan_work *w, pst_knee_plan_detail *d)
{
    memset(d, 0, sizeof *d);
    d->index = index;
    d->adjust.release_structure = o->release_structure;
    w->change = PST_R(0.0);
    if (index >= 0) {
        w->change = plan_offsets(o, (unsigned)index, w->off);
        plan_adjust_of(o, w->off, &d->adjust);
    }
}

void pst_knee_plan_finish(const pst_knee_plan_options *o, const pst_knee_plan_work *w, pst_knee_plan_detail *d)
{
    plan_balance_laxity(&d->balance, d->vv_laxity);
    plan_terms(o, &d->balance.gap[0][0], d->vv_laxity, w->change, &d->terms);
}

static int plan_detail_before(const pst_knee_plan_detail *a, const pst_knee_plan_detail *b)
{
    if ((a->balance.failed == 0) != (b->balance.failed == 0)) return a->balance.failed == 0;
    if (a->terms.objective != b->terms.objective) return a->terms.objective < b->terms.objective;
    return a->index < b->index;
}

/* The top plans re-ranked on their full evaluation, then the ADL cycles. */
int pst_knee_plan_adl(const pst_knee *k, const pst_knee_plan_options *o, pst_knee_plan_work *w,
                      pst_knee_plan_result *out)
{
    int i, j, rc;
    for (i = 1; i < out->n_top; i++) /* bound: PST_KNEE_PLAN_TOP (insertion sort) */
        for (j = i; j > 0 && plan_detail_before(&out->top[j], &out->top[j - 1]); j--) { /* bound: i */
            w->swap = out->top[j]; /* in the work: no 560 B on the stack */
            out->top[j] = out->top[j - 1];
            out->top[j - 1] = w->swap;
        }
    if (o->n_adl > 0 && (rc = pst_knee_adl_profile(o->adl_activity, w->frames)) != PST_OK) return rc;
    for (i = 0; i < o->n_adl && i < out->n_top; i++) { /* bound: PST_KNEE_PLAN_TOP */
        pst_knee_plan_detail *d = &out->top[i];
        if ((rc = pst_knee_plan_apply(k, &d->adjust, &w->knee)) != PST_OK) return rc;
        rc = pst_knee_adl_eval(&w->knee, w->frames, PST_KNEE_ADL_FRAMES, &w->adl);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
        d->has_adl = 1;
        d->adl_ap_range[0] = w->adl.ap_range[0];
        d->adl_ap_range[1] = w->adl.ap_range[1];
        d->adl_failed = w->adl.failed;
    }
    return PST_OK;
}

/* The argument checks of pst_knee_plan; *n the grid's size. */
int pst_knee_plan_check(const pst_knee *knee, const pst_knee_plan_options *o, pst_knee_plan_work *w,
                        const pst_knee_plan_result *out, unsigned *n)
{
    unsigned i;
    int rc;
    if (PST_OVERLAP(w, knee) || PST_OVERLAP(w, out) || PST_OVERLAP(out, knee) || PST_OVERLAP(w, o) ||
        PST_OVERLAP(out, o))
        return PST_E_ARG;
    if ((rc = plan_options_ok(o, n)) != PST_OK) return rc;
    if (!(knee->foundation[0][0] > PST_R(0.0)) || knee->n_bundles > (unsigned)PST_KNEE_MAX_BUNDLES) return PST_E_ARG;
    for (i = 0; i < *n; i += *n - 1) { /* the grid's corners: every level lies between them; bound: 2 */
        (void)plan_offsets(o, i, w->off);
        plan_adjust_of(o, w->off, &w->adjust);
        if ((rc = plan_adjust_ok(knee, &w->adjust)) != PST_OK) return rc;
        if (*n == 1) break;
    }
    return PST_OK;
}

/* The full evaluations are called from here directly (every scratch in the
 * work): pst_knee_balance_eval's deep path gets this one small frame on top. */
int pst_knee_plan(const pst_knee *knee, const pst_knee_plan_options *o, pst_knee_plan_work *w,
                  pst_knee_plan_result *out)
{
    unsigned n;
    int i, rc;
    if (knee == NULL || o == NULL || w == NULL || out == NULL) return PST_E_NULL;
    if ((rc = pst_knee_plan_check(knee, o, w, out, &n)) != PST_OK) return rc;
    memset(out, 0, sizeof *out);
    if ((rc = pst_knee_plan_sweep(knee, o, n, w, out)) != PST_OK) return rc;
    out->n_top = o->n_top < (int)n ? o->n_top : (int)n;
    for (i = -1; i < out->n_top; i++) { /* bound: PST_KNEE_PLAN_TOP + 1 (the baseline first) */
        pst_knee_plan_detail *d = i < 0 ? &out->baseline : &out->top[i];
        pst_knee_plan_setup(o, i < 0 ? -1 : out->rank[i].index, w, d);
        if ((rc = pst_knee_plan_apply(knee, &d->adjust, &w->knee)) != PST_OK) return rc;
        rc = pst_knee_balance_eval(&w->knee, &d->balance);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
        pst_knee_plan_finish(o, w, d);
    }
    return pst_knee_plan_adl(knee, o, w, out);
}

/* Every candidate's fast evaluation, ranked. */
int pst_knee_plan_sweep(const pst_knee *k, const pst_knee_plan_options *o, unsigned n, pst_knee_plan_work *w,
                        pst_knee_plan_result *out)
{
    unsigned i;
    int rc;
    if ((rc = plan_starts(k, w)) != PST_OK) return rc;
    out->n_candidates = n;
    for (i = 0; i < n; i++) { /* bound: PST_KNEE_PLAN_MAX_CANDIDATES */
        pst_real change = plan_offsets(o, i, w->off);
        plan_adjust_of(o, w->off, &w->adjust);
        if ((rc = pst_knee_plan_apply(k, &w->adjust, &w->knee)) != PST_OK) return rc;
        out->rank[i].index = (int)i;
        if ((rc = plan_fast(w, o, change, &out->rank[i])) != PST_OK) return rc;
        if (out->rank[i].converged == 0) out->n_unconverged++;
    }
    plan_sort(out->rank, n, &w->held);
    return PST_OK;
}
