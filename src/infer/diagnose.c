/* SPDX-License-Identifier: BSD-3-Clause */
/* diagnose.c - outlier rows, baseline fit, one-parameter extensions, BIC and
 * held-out prediction, goodness of fit against the noise, the verdict and the
 * named cause (pst_diagnose.h). */
#include <string.h>

#include "infer/gof.h"
#include "infer/model.h"
#include "infer/verdict.h"
#include "pst_diagnose.h"

#define NC PST_DIAG_CANDIDATES

/* The screening's frame kept out of fit_all's, which lies on the deepest
 * stack path (fit_all > fit_model > pst_calibrate > ...). */
#if defined(__GNUC__)
#define DIAG_NOINLINE __attribute__((noinline))
#define DIAG_INLINE __attribute__((always_inline)) inline
#else
#define DIAG_NOINLINE
#define DIAG_INLINE
#endif

/* in pst_effect order: candidate c is effect c + 1 */
static const int candidate_effect[NC] = {PST_EFFECT_TWIST,           PST_EFFECT_NEUTRAL_OFFSET,
                                         PST_EFFECT_WRAP_RADIUS,     PST_EFFECT_MATRIX_STIFFNESS,
                                         PST_EFFECT_TORQUE_OFFSET,   PST_EFFECT_PUBOFEMORAL,
                                         PST_DIAG_GEOMETRY};
#define GEO (NC - 1)                  /* the geometry candidate's index */
#define NS (2 * PST_SECTORS)          /* the sector parameters */
#define LD (NS + PST_SHAPE_MODES)     /* row stride of w->jac and the normal matrices */

/* Parameters candidate c adds to the 12. */
static int cand_np(int c)
{
    return c == GEO ? PST_SHAPE_MODES : 1;
}

int pst_effects_predict(const pst_capsule_params *params, const pst_geometry *geometry,
                        const pst_effects *fx, int side, const pst_observation *pts, unsigned n,
                        pst_capsule *scratch, pst_real *angles, int *status)
{
    pst_capsule_params p;
    pst_geometry g;
    pst_effects zero;
    int rc;
    if (params == NULL || geometry == NULL || pts == NULL || scratch == NULL || angles == NULL ||
        status == NULL)
        return PST_E_NULL;
    if (PST_OVERLAP(scratch, params) || PST_OVERLAP(scratch, geometry) || PST_OVERLAP(scratch, fx) ||
        (n <= PST_CALIB_MAX_OBS && (pst_overlaps(scratch, sizeof *scratch, pts, n * sizeof *pts) ||
                                    pst_overlaps(angles, n * sizeof *angles, pts, n * sizeof *pts) ||
                                    pst_overlaps(status, n * sizeof *status, pts, n * sizeof *pts) ||
                                    pst_overlaps(angles, n * sizeof *angles, scratch, sizeof *scratch) ||
                                    pst_overlaps(status, n * sizeof *status, scratch, sizeof *scratch) ||
                                    pst_overlaps(status, n * sizeof *status, angles, n * sizeof *angles))))
        return PST_E_ARG;
    if (fx == NULL) {
        pst_effects_zero(&zero);
        fx = &zero;
    }
    if ((rc = pst_effects_apply(params, geometry, fx, &p, &g)) != PST_OK) return rc;
    return pst_model_solve_fx(scratch, &p, &g, side, fx, pts, n, angles, status);
}

/* A solved angle, or the solver's range end where it was not reached. */
static pst_real reached(pst_real a, int st)
{
    if (st == PST_E_UNREACHED) return (pst_real)PST_LAXITY_MAX_DEG;
    if (st == PST_E_PRELOADED) return -(pst_real)PST_LAXITY_NEG_DEG;
    return a;
}

/* field by field, so that the zeroed padding of the result stays zero
 * (results compare with memcmp) */
static void copy_params(pst_capsule_params *dst, const pst_capsule_params *src)
{
    int s;
    for (s = 0; s < PST_SECTORS; s++) {
        dst->stiffness[s] = src->stiffness[s];
        dst->prestrain[s] = src->prestrain[s];
    }
    dst->twist_deg = src->twist_deg;
    dst->convention = src->convention;
}

static pst_real bic(pst_real rss, unsigned n, int np)
{
    pst_real nn = (pst_real)n, r = rss / nn;
    /* floor: a perfect fit must not give -inf (1e-8 deg^2 per point) */
    if (r < PST_R(1e-8)) r = PST_R(1e-8);
    return nn * PST_M(log)(r) + (pst_real)np * PST_M(log)(nn);
}

static int fit_geometry(const pst_geometry *g, const pst_capsule_params *start,
                        const pst_observation *pts, unsigned n, const pst_diagnose_options *opt,
                        pst_diagnose_work *w);

/* One calibration of model c (-1 baseline, else a candidate but the geometry) on pts. */
static int calib_of(const pst_geometry *g, const pst_capsule_params *start,
                     const pst_observation *pts, unsigned n, const pst_diagnose_options *opt,
                     int c, pst_diagnose_work *w)
{
    pst_calibrate_options *co = &w->fit_options; /* in the work: off the deepest stack path */
    unsigned bad = 0;
    if (c >= 0 && candidate_effect[c] == PST_EFFECT_TWIST && w->twist_shift_deg != PST_R(0.0)) {
        w->fit_start = *start; /* the twist's start of twist_restarts */
        w->fit_start.twist_deg += w->twist_shift_deg;
        start = &w->fit_start;
    }
    memset(co, 0, sizeof *co);
    co->side = opt->side;
    co->max_iterations = opt->max_iterations;
    co->noise_deg = opt->noise_deg;
    co->fit_effect = c < 0 ? PST_EFFECT_NONE : candidate_effect[c];
    if (c >= 0 && candidate_effect[c] > PST_EFFECT_TWIST && w->effect_start[c] != PST_R(0.0))
        if (pst_effects_set(&co->effects, candidate_effect[c], w->effect_start[c]) != PST_OK)
            return PST_E_ARG;
    return pst_calibrate_run(g, start, pts, n, co, &w->calib, &w->fit, &bad, 0);
}

/* The fit of model c (-1 baseline, else candidate index) on pts (inlined: one
 * frame less on the deepest stack path). */
static DIAG_INLINE int fit_model(const pst_geometry *g, const pst_capsule_params *start,
                     const pst_observation *pts, unsigned n, const pst_diagnose_options *opt,
                     int c, pst_diagnose_work *w)
{
    if (c == GEO) return fit_geometry(g, start, pts, n, opt, w);
    return calib_of(g, start, pts, n, opt, c, w);
}

/* RSS of predictions against the observations over the points flagged in mask
 * (all when mask is NULL) */
static pst_real rss_masked(const pst_observation *pts, unsigned n, const pst_real *pred,
                           const int *mask)
{
    pst_real s = PST_R(0.0);
    unsigned i;
    for (i = 0; i < n; i++) {
        pst_real d = pred[i] - pts[i].angle_deg;
        if (mask == NULL || mask[i]) s += d * d;
    }
    return s;
}

static int in_fold(const pst_observation *o, unsigned i, int split, int f, const pst_real *fl)
{
    return split == 0 ? o->flexion_deg == fl[f] : (int)(i % 2u) == f;
}

/* Held-out predictions of the baseline and of each candidate with wanted[c + 1],
 * fold by fold, into w->pred[model][i]. */
static int heldout(const pst_geometry *g, const pst_capsule_params *start,
                   const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                   int split, int folds, const pst_real *fl, int *model_ok, const int *wanted,
                   pst_diagnose_work *w)
{
    int f, c, rc;
    unsigned i;
    for (f = 0; f < folds; f++) { /* bound: folds <= PST_DIAG_MAX_FOLDS */
        unsigned nt = 0;
        for (i = 0; i < n; i++)
            if (!in_fold(&obs[i], i, split, f, fl)) w->train[nt++] = obs[i];
        for (c = -1; c < NC; c++) {
            pst_real *pred = w->pred[c + 1];
            int *st = w->calib.status; /* free after the fit, as trial_angle (kept off the stack) */
            unsigned nh = 0;
            pst_observation *held = w->train + nt; /* the tail of train[] as scratch */
            if (!model_ok[c + 1] || !wanted[c + 1]) continue;
            /* every fold must leave enough to fit the largest model */
            if (nt <= (unsigned)PST_CALIB_PARAMS + 1u) return PST_E_ARG;
            rc = fit_model(g, start, w->train, nt, opt, c, w);
            if (rc != PST_OK) {
                if (c < 0) return rc; /* the baseline must train on every fold */
                model_ok[c + 1] = 0;
                continue;
            }
            for (i = 0; i < n; i++)
                if (in_fold(&obs[i], i, split, f, fl)) {
                    held[nh] = obs[i];
                    w->train_index[nh] = i;
                    nh++;
                }
            PST_ASSERT(nt + nh <= n && n <= PST_CALIB_MAX_OBS); /* held[] is the tail of train[] */
            rc = pst_effects_predict(&w->fit.params, c == GEO ? &w->geo : g, &w->fit.effects,
                                     opt->side, held, nh,
                                     &w->calib.capsule, w->calib.trial_angle, st);
            if (rc != PST_OK) {
                if (c < 0) return rc;
                model_ok[c + 1] = 0;
                continue;
            }
            for (i = 0; i < nh; i++) pred[w->train_index[i]] = reached(w->calib.trial_angle[i], st[i]);
        }
    }
    return PST_OK;
}

/* |d| of the m extra parameters' change d (the step's units) and its
 * standard error noise sqrt(sum d_j^2 v_j) / |d|, v the inverse's diagonal
 * (the parameters' correlations left out; one parameter: exact). */
static pst_real change_se(const pst_real *d, const pst_real *v, int m, pst_real noise, pst_real *se)
{
    pst_real l = PST_R(0.0), e = PST_R(0.0);
    int j;
    for (j = 0; j < m; j++) {
        l += d[j] * d[j];
        e += d[j] * d[j] * v[j];
    }
    *se = noise * PST_M(sqrt)(l > PST_R(0.0) ? e / l : v[0]);
    return PST_M(sqrt)(l);
}

/* Candidate c's fields from its fit in w->fit (on obs, n). */
static void record_candidate(int c, const pst_observation *obs, unsigned n,
                             const pst_capsule_params *start, pst_diagnose_work *w,
                             pst_diagnose_result *out)
{
    pst_diag_candidate *cd = &out->candidate[c];
    unsigned i;
    for (i = 0; i < n; i++) w->pred[c + 1][i] = w->fit.fitted_deg[i]; /* for the outliers */
    copy_params(&w->cand_params[c], &w->fit.params); /* the cause's model, for decide */
    w->cand_effects[c] = w->fit.effects;
    cd->screened = 0;
    cd->rmse_deg = w->fit.rmse_deg;
    cd->criterion = bic(rss_masked(obs, n, w->fit.fitted_deg, NULL), n, w->fit.n_params);
    if (c == GEO) {
        int j;
        for (j = 0; j < PST_SHAPE_MODES; j++) {
            w->score_try[j] = w->score[j] - w->score_start[j];
            out->geometry_scores[j] = w->score[j];
            out->geometry_std_error[j] = w->geo_noise * PST_M(sqrt)(w->nv[j]);
        }
        w->cand_geo = w->geo;
        cd->value = change_se(w->score_try, w->nv, PST_SHAPE_MODES, w->geo_noise, &cd->std_error);
    } else if (candidate_effect[c] == PST_EFFECT_TWIST) {
        cd->value = w->fit.params.twist_deg - start->twist_deg;
        cd->std_error = w->fit.std_error[2 * PST_SECTORS];
    } else {
        cd->value = w->fit.effect_value;
        cd->std_error = w->fit.effect_std_error;
    }
}

/* The twist's fit can stop in a local minimum (a twist 25-30 deg off, with
 * ad-abduction measured). When it misses by more than
 * PST_DIAG_RESTART_FACTOR x the noise (given, or the baseline curves'
 * roughness), it is fitted again from the start twist +- PST_DIAG_TWIST_RESTART_DEG
 * and the best of the starts kept (w->twist_shift_deg: every later fit of the
 * twist starts there). */
static void twist_restarts(const pst_geometry *g, const pst_capsule_params *start,
                           const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                           int c, pst_diagnose_work *w, pst_diagnose_result *out)
{
    pst_real noise = opt->noise_deg, dof, best = out->candidate[c].rmse_deg, shift = PST_R(0.0);
    int k;
    if (!(noise > PST_R(0.0))) {
        unsigned i;
        for (i = 0; i < n; i++) w->resid[i] = obs[i].angle_deg - out->baseline_fitted_deg[i];
        if (pst_gof_noise(obs, n, w->resid, NULL, &noise, &dof) < PST_DIAG_MIN_NOISE_POINTS) return;
    }
    if (!(best > PST_DIAG_RESTART_FACTOR * noise)) return;
    for (k = 0; k < 2; k++) {
        w->twist_shift_deg = k == 0 ? PST_DIAG_TWIST_RESTART_DEG : -PST_DIAG_TWIST_RESTART_DEG;
        if (fit_model(g, start, obs, n, opt, c, w) != PST_OK || !(w->fit.rmse_deg < best)) continue;
        best = w->fit.rmse_deg;
        shift = w->twist_shift_deg;
        record_candidate(c, obs, n, start, w, out);
    }
    w->twist_shift_deg = shift;
}

/* The upper-tail p of a fit's chi2 on dof degrees of freedom against the
 * noise of the test: chi-square when the noise is given or assumed, F when it
 * is estimated (on out->noise_dof degrees of freedom). */
static pst_real fit_p(const pst_diagnose_result *out, pst_real chi2, pst_real dof)
{
    if (!(dof > PST_R(0.0))) return PST_R(1.0);
    if (out->noise_source == PST_CALIB_NOISE_ESTIMATED)
        return pst_gof_f_p(chi2 / dof, dof, out->noise_dof);
    return pst_gof_chi2_p(chi2, dof);
}

/* 1 when a fit of RMSE rmse with np parameters beyond the 12 passes the test
 * of 6 against the noise of the test (out->noise_*, set by noise_of_test). */
static int fits_noise(const pst_diagnose_result *out, unsigned n, pst_real rmse, int np)
{
    return fit_p(out, (pst_real)n * rmse * rmse / (out->noise_deg * out->noise_deg),
                 (pst_real)n - (pst_real)(NS + np)) >= PST_DIAG_ALPHA;
}

/* Candidate c's all-data fit passes the test of 6. */
static int cand_fits(const pst_diagnose_result *out, unsigned n, int c)
{
    return fits_noise(out, n, out->candidate[c].rmse_deg, cand_np(c));
}

static const pst_verdict_levels diag_levels = {PST_DIAG_ALPHA, PST_DIAG_BIC_MARGIN,
                                          PST_DIAG_MIN_HELDOUT_GAIN};

/* 5's rule for candidate c, the same for every candidate: its BIC below the
 * baseline's by the margin, its held-out RMSE `heldout` below the baseline's
 * (out->heldout_baseline_rmse_deg) by the gain, its fit's p past the level. */
static int cause_rule(const pst_diagnose_result *out, int c, pst_real heldout, pst_real p)
{
    pst_verdict_figures f = {0, 0, 0, 0, 0, 0};
    f.baseline_criterion = out->baseline_criterion;
    f.baseline_heldout = out->heldout_baseline_rmse_deg;
    f.criterion = out->candidate[c].criterion;
    f.heldout = heldout;
    f.p = p;
    return pst_verdict_of(&f, 1, &diag_levels) == PST_VERDICT_CAUSE;
}

/* 6a. The noise of the test: given, estimated from the baseline residuals'
 * roughness along torque (w->resid, measured - model), or assumed. */
static void noise_of_test(const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                          pst_diagnose_work *w, pst_diagnose_result *out)
{
    pst_real sd, dof;
    unsigned i, m;
    for (i = 0; i < n; i++) w->resid[i] = obs[i].angle_deg - out->baseline_fitted_deg[i];
    if (opt->noise_deg > PST_R(0.0)) {
        out->noise_source = PST_CALIB_NOISE_GIVEN;
        out->noise_deg = opt->noise_deg;
        return;
    }
    m = pst_gof_noise(obs, n, w->resid, NULL, &sd, &dof);
    if (m >= PST_DIAG_MIN_NOISE_POINTS && sd >= PST_CALIB_NOISE_FLOOR_DEG) {
        out->noise_source = PST_CALIB_NOISE_ESTIMATED;
        out->noise_deg = sd;
        out->noise_dof = dof;
        out->noise_std_error_deg = sd / PST_M(sqrt)(PST_R(2.0) * dof);
    } else if (m >= PST_DIAG_MIN_NOISE_POINTS) { /* rougher than the floor: not estimable */
        out->noise_source = PST_CALIB_NOISE_FLOORED;
        out->noise_deg = PST_CALIB_NOISE_FLOOR_DEG;
    } else {
        out->noise_source = PST_CALIB_NOISE_ASSUMED;
        out->noise_deg = PST_CALIB_DEFAULT_NOISE_DEG;
    }
}

/* The geometry of shape scores s: *g moved by the shape model's change from
 * opt->pcs to s (w->geo_mean), field by field, so that s = opt->pcs is *g
 * itself whatever *g was built from. */
static DIAG_NOINLINE int geo_at(const pst_geometry *g, const pst_real *s, pst_diagnose_work *w,
                                pst_geometry *out)
{
    pst_ellipse *o[2];
    const pst_ellipse *a[2], *m[2];
    int k, j, rc = pst_shape_geometry(s, g->wrap_diameter, &w->geo_shape);
    if (rc != PST_OK) return rc;
    *out = *g;
    o[0] = &out->rim, o[1] = &out->femoral, a[0] = &w->geo_shape.rim, a[1] = &w->geo_shape.femoral;
    m[0] = &w->geo_mean.rim, m[1] = &w->geo_mean.femoral;
    for (k = 0; k < 2; k++) {
        for (j = 0; j < 3; j++) o[k]->centre[j] += a[k]->centre[j] - m[k]->centre[j];
        o[k]->inclination_deg += a[k]->inclination_deg - m[k]->inclination_deg;
        o[k]->version_deg += a[k]->version_deg - m[k]->version_deg;
        o[k]->semi_ref += a[k]->semi_ref - m[k]->semi_ref;
        o[k]->semi_perp += a[k]->semi_perp - m[k]->semi_perp;
    }
    return PST_OK;
}

/* The Jacobian of candidate c at a fit (params p on geometry gc, angles f
 * on pts) into w->jac (stride LD): the 12 sector columns and the effect's
 * (the calibration's, population-SD units), or for the geometry the 12 and
 * the PST_SHAPE_MODES score columns (forward differences of
 * PST_DIAG_GEOMETRY_DIFF_SD SD about w->score, deg per SD). Returns the count of
 * columns, or a negative error. Scratch: the calibration work. */
static int cand_jacobian(const pst_geometry *g, const pst_geometry *gc, const pst_capsule_params *p,
                         const pst_real *f,
                         const pst_observation *pts, unsigned n, const pst_diagnose_options *opt,
                         int c, pst_diagnose_work *w, pst_real *scale)
{
    pst_calibrate_work *cw = &w->calib;
    pst_hip_model lay;
    pst_model_scratch sc;
    unsigned i;
    int j, k, rc, np;
    pst_model_init(&lay, candidate_effect[c] == PST_EFFECT_TWIST, p, gc, opt->side);
    if (c != GEO && candidate_effect[c] != PST_EFFECT_TWIST) {
        lay.effect = candidate_effect[c];
        lay.effect_slot = lay.np++;
    }
    pst_model_params_to_x(&lay, p, cw->x);
    if (lay.effect_slot >= 0) cw->x[lay.effect_slot] = PST_R(0.0);
    for (i = 0; i < n; i++) cw->status[i] = PST_OK;
    pst_model_scratch_of(cw, &sc);
    rc = pst_model_jacobian(&lay, cw->x, pts, n, f, cw->status, &sc, cw->jac);
    if (rc != PST_OK) return rc;
    np = lay.np;
    *scale = c == GEO ? PST_R(1.0) : pst_model_scale(&lay, NS);
    for (i = 0; i < n; i++)
        for (j = 0; j < np; j++) w->jac[i * LD + (unsigned)j] = cw->jac[i * PST_MODEL_NP + (unsigned)j];
    if (c != GEO) return np;
    for (k = 0; k < PST_SHAPE_MODES; k++) { /* bound: PST_SHAPE_MODES predictions */
        for (j = 0; j < PST_SHAPE_MODES; j++) w->score_try[j] = w->score[j];
        w->score_try[k] += w->score[k] > PST_R(0.0) ? -PST_DIAG_GEOMETRY_DIFF_SD : PST_DIAG_GEOMETRY_DIFF_SD;
        if ((rc = geo_at(g, w->score_try, w, &w->geo_try)) != PST_OK) return rc;
        rc = pst_effects_predict(p, &w->geo_try, NULL, opt->side, pts, n, &cw->capsule,
                                 cw->trial_angle, cw->status);
        if (rc != PST_OK) return rc;
        for (i = 0; i < n; i++) {
            if (cw->status[i] != PST_OK) return PST_E_NUMERIC;
            w->jac[i * LD + (unsigned)(NS + k)] = (cw->trial_angle[i] - f[i]) /
                                                  (w->score_try[k] - w->score[k]);
        }
    }
    return NS + PST_SHAPE_MODES;
}

/* The linearised (Gauss-Newton) step of np columns in w->jac against the
 * residuals w->resid, on J'J + ridge: the calibration's eigenvalue floor
 * noise^2 / PST_CALIB_NULL_SD^2 on the 12 and on an effect, noise^2 on a
 * shape score (its prior: normal of SD 1 about opt->pcs, the step's right
 * side less noise^2 (s - pcs)). The step into w->nx, the diagonal of the
 * inverse of the extra columns into w->nv; returns in *gain the drop in
 * (penalised) RSS beyond the 12 parameters' own step, g'A^-1 g - g12'A12^-1 g12. */
static DIAG_NOINLINE int lin_step(unsigned n, int np, pst_real noise, const pst_real *prior,
                                  pst_real damp, pst_diagnose_work *w, pst_real *gain)
{
    pst_real s2 = noise * noise, ridge = s2 / (PST_CALIB_NULL_SD * PST_CALIB_NULL_SD), sum = PST_R(0.0);
    int j, k, m;
    pst_normal_equations(w->jac, w->resid, n, np, LD, w->na, w->ng);
    for (j = 0; j < np; j++)
        w->na[j * LD + j] = np > NS + 1 && j >= NS ? w->na[j * LD + j] * (PST_R(1.0) + damp) + s2
                                                   : w->na[j * LD + j] + ridge;
    if (np > NS + 1)
        for (j = NS; j < np; j++) w->ng[j] -= s2 * (w->score[j - NS] - prior[j - NS]);
    for (m = -1; m <= np - NS; m++) { /* the 12, the full step, each extra column's variance */
        int q = m < 0 ? NS : np;
        for (j = 0; j < q; j++) {
            for (k = 0; k < q; k++) w->nm[j * LD + k] = w->na[j * LD + k];
            w->ny[j] = m <= 0 ? w->ng[j] : (j == NS + m - 1 ? PST_R(1.0) : PST_R(0.0));
        }
        if (pst_cholesky_solve(w->nm, q, LD, w->ny, m == 0 ? w->nx : w->ny) != 0) return PST_E_NUMERIC;
        for (j = 0; m <= 0 && j < q; j++) sum += (m < 0 ? -w->ny[j] : w->nx[j]) * w->ng[j];
        if (m > 0 && damp == PST_R(0.0)) w->nv[m - 1] = w->ny[NS + m - 1];
    }
    *gain = sum;
    return PST_OK;
}

/* Penalised RSS of the fit in w->fit at scores s: RSS + noise^2 |s - pcs|^2. */
static pst_real geo_phi(unsigned n, const pst_real *s, const pst_diagnose_options *opt,
                        const pst_diagnose_work *w)
{
    pst_real p = (pst_real)n * w->fit.rmse_deg * w->fit.rmse_deg;
    int j;
    for (j = 0; j < PST_SHAPE_MODES; j++)
        p += w->geo_noise * w->geo_noise * (s[j] - opt->pcs[j]) * (s[j] - opt->pcs[j]);
    return p;
}

/* The geometry fit's accepted fit: kept from w->fit (keep = 1) into
 * w->fit_start, w->geo_angle, w->geo_rmse, or put back (0). */
static void geo_keep(unsigned n, int keep, pst_diagnose_work *w)
{
    unsigned i;
    if (keep) {
        copy_params(&w->fit_start, &w->fit.params);
        w->geo_rmse = w->fit.rmse_deg;
    } else {
        copy_params(&w->fit.params, &w->fit_start);
        w->fit.rmse_deg = w->geo_rmse;
    }
    for (i = 0; i < n; i++) {
        if (keep) w->geo_angle[i] = w->fit.fitted_deg[i];
        else w->fit.fitted_deg[i] = w->geo_angle[i];
    }
}

/* The linearisation of the geometry fit at the accepted fit (geo_keep): the
 * Jacobian and the undamped step (lin_step). Returns the columns, or 0 when
 * the fit is done (the linearised drop below PST_DIAG_GEOMETRY_TOL x
 * noise^2, or no step). */
static DIAG_NOINLINE int geo_linearise(const pst_geometry *g, const pst_observation *pts,
                                       unsigned n, const pst_diagnose_options *opt,
                                       pst_diagnose_work *w)
{
    pst_real scale, gain;
    unsigned i;
    int np;
    for (i = 0; i < n; i++) w->resid[i] = pts[i].angle_deg - w->geo_angle[i];
    np = cand_jacobian(g, &w->geo, &w->fit_start, w->geo_angle, pts, n, opt, GEO, w, &scale);
    if (np < 0 || lin_step(n, np, w->geo_noise, opt->pcs, PST_R(0.0), w, &gain) != PST_OK ||
        !(gain > PST_DIAG_GEOMETRY_TOL * w->geo_noise * w->geo_noise))
        return 0;
    /* the screening's margin at this iterate: when even PST_DIAG_SCREEN_FACTOR x the drop
       cannot bring its BIC below a candidate that already fits (w->geo_bound), it stops */
    gain = (pst_real)n * w->geo_rmse * w->geo_rmse - PST_DIAG_SCREEN_FACTOR * gain;
    if (bic(gain > PST_R(0.0) ? gain : PST_R(0.0), n, np) > w->geo_bound) return 0;
    return np;
}

/* A trial of the geometry fit: the step of damping `damp` (0: lin_step's of
 * geo_linearise), at most PST_DIAG_GEOMETRY_STEP_SD long, projected on the
 * scores' box, into w->score_try and its geometry w->geo_try. Returns 1 when
 * the trial is worth a calibration: a valid geometry and a linearised drop of
 * at least PST_DIAG_GEOMETRY_TOL x noise^2. */
static DIAG_NOINLINE int geo_trial(const pst_geometry *g, unsigned n, int np, pst_real damp,
                                   const pst_diagnose_options *opt, pst_diagnose_work *w)
{
    pst_real len = PST_R(0.0), cut, gain = PST_R(1e30);
    int j;
    if (damp > PST_R(0.0) && lin_step(n, np, w->geo_noise, opt->pcs, damp, w, &gain) != PST_OK)
        return 0;
    if (!(gain > PST_DIAG_GEOMETRY_TOL * w->geo_noise * w->geo_noise)) return 0;
    for (j = 0; j < PST_SHAPE_MODES; j++) len += w->nx[NS + j] * w->nx[NS + j];
    len = PST_M(sqrt)(len);
    cut = len > PST_DIAG_GEOMETRY_STEP_SD ? PST_DIAG_GEOMETRY_STEP_SD / len : PST_R(1.0);
    for (j = 0; j < PST_SHAPE_MODES; j++) { /* projected on the box */
        pst_real t = w->score[j] + cut * w->nx[NS + j];
        w->score_try[j] = t > PST_SHAPE_SCORE_MAX ? PST_SHAPE_SCORE_MAX
                          : (t < -PST_SHAPE_SCORE_MAX ? -PST_SHAPE_SCORE_MAX : t);
    }
    return geo_at(g, w->score_try, w, &w->geo_try) == PST_OK;
}

/* Whether the geometry fit gets a second run of steps: its accepted fit
 * (w->geo_rmse) is outside the noise of the test (in w->staged: the result
 * being built) and no candidate fitted before it is within the noise
 * (w->geo_bound: then its first run's bound decides). */
static int geo_more(unsigned n, const pst_diagnose_work *w)
{
    return !(w->geo_bound < PST_R(1e30)) && !fits_noise(&w->staged, n, w->geo_rmse, PST_SHAPE_MODES);
}

/* 2b. The geometry candidate: Levenberg-Marquardt on the shape scores from
 * w->score_start (lin_step: the prior normal of SD 1 about opt->pcs), the 12
 * sector parameters refitted at every trial (pst_calibrate from *start on the
 * trial's geometry: warm starts from a fit on another geometry stopped in the
 * distorted minimum of the baseline). A trial is accepted when it lowers RSS +
 * noise^2 |s - pcs|^2; else the damping (of the scores' diagonal) goes 0.1,
 * 1, 10, ... at most PST_DIAG_GEOMETRY_TRIES trials a step; after an
 * accepted one it falls tenfold. Stops as geo_linearise / geo_trial say or
 * after PST_DIAG_GEOMETRY_STEPS steps, or, when the fit is still outside the
 * noise then and no candidate before it fits (geo_more), after as many again:
 * along a face of the score box the projected steps are short, and 8 ran out
 * while it still descended.
 * Leaves the accepted fit in w->fit
 * (params, fitted_deg, rmse_deg), w->score, w->geo; the standard errors of
 * the last linearisation in w->nv. */
static DIAG_NOINLINE int fit_geometry(const pst_geometry *g, const pst_capsule_params *start,
                                      const pst_observation *pts, unsigned n,
                                      const pst_diagnose_options *opt, pst_diagnose_work *w)
{
    pst_real phi, p2 = PST_R(0.0), damp = PST_R(0.0);
    int it, h, j, rc, np;
    for (j = 0; j < PST_SHAPE_MODES; j++) w->score[j] = w->score_start[j];
    if ((rc = geo_at(g, w->score, w, &w->geo)) != PST_OK) return rc;
    if (w->geo_warm) /* fit_all: the baseline fit, kept by geo_keep's fields */
        geo_keep(n, 0, w);
    else if ((rc = calib_of(&w->geo, start, pts, n, opt, -1, w)) != PST_OK)
        return rc;
    phi = geo_phi(n, w->score, opt, w);
    geo_keep(n, 1, w);
    for (it = 0; it < 2 * PST_DIAG_GEOMETRY_STEPS && !(it == PST_DIAG_GEOMETRY_STEPS && !geo_more(n, w)) &&
                (np = geo_linearise(g, pts, n, opt, w)) > 0; it++) {
        for (h = 0; h < PST_DIAG_GEOMETRY_TRIES && geo_trial(g, n, np, damp, opt, w); h++) {
            if (calib_of(&w->geo_try, start, pts, n, opt, -1, w) == PST_OK &&
                (p2 = geo_phi(n, w->score_try, opt, w)) < phi)
                break;
            damp = damp > PST_R(0.0) ? PST_R(10.0) * damp : PST_R(0.1);
        }
        if (!(p2 < phi)) break; /* none lowered it */
        damp = damp > PST_R(0.01) ? PST_R(0.1) * damp : PST_R(0.0);
        phi = p2;
        geo_keep(n, 1, w);
        for (j = 0; j < PST_SHAPE_MODES; j++) w->score[j] = w->score_try[j];
        w->geo = w->geo_try;
    }
    geo_keep(n, 0, w);
    pst_effects_zero(&w->fit.effects);
    w->fit.n_params = NS + PST_SHAPE_MODES;
    return PST_OK;
}

/* The score test of candidate c at the baseline fit (out->baseline_params and
 * its angles on obs; w->resid = measured - model): the RSS drop of lin_step,
 * and that step's effect (*value, effect units; the twist: from the start
 * twist; the geometry: |score change|, SD) with its standard error; the
 * angles of the full step into w->pred[c + 1] (flag_outliers). */
static int screen_gain(const pst_geometry *g, const pst_observation *obs, unsigned n,
                       const pst_diagnose_options *opt, int c, pst_real noise,
                       pst_diagnose_work *w, const pst_diagnose_result *out, pst_real *gain,
                       pst_real *value, pst_real *se)
{
    pst_real scale, v, e;
    unsigned i;
    int j, rc, np;
    for (j = 0; j < PST_SHAPE_MODES; j++) w->score[j] = w->score_start[j];
    np = cand_jacobian(g, g, &out->baseline_params, out->baseline_fitted_deg, obs, n, opt, c, w,
                       &scale);
    if (np < 0) return np;
    for (i = 0; i < n; i++) w->resid[i] = obs[i].angle_deg - out->baseline_fitted_deg[i];
    if ((rc = lin_step(n, np, noise, opt->pcs, PST_R(0.0), w, gain)) != PST_OK) return rc;
    for (i = 0; i < n; i++) {
        pst_real a = out->baseline_fitted_deg[i];
        for (j = 0; j < np; j++) a += w->jac[i * LD + (unsigned)j] * w->nx[j];
        w->pred[c + 1][i] = a;
    }
    v = change_se(w->nx + NS, w->nv, np - NS, noise, &e);
    *value = c == GEO ? v : w->nx[NS] * scale;
    *se = c == GEO ? e : e * scale;
    return PST_OK;
}

/* The least BIC of the candidates before c that were fitted and fit within
 * the noise (1e30 when none): a candidate that cannot get below it cannot
 * become the cause. */
static pst_real bic_to_beat(const pst_diagnose_result *out, unsigned n, int c)
{
    pst_real b = PST_R(1e30);
    int k;
    for (k = 0; k < c; k++) {
        const pst_diag_candidate *o = &out->candidate[k];
        if (o->status == PST_OK && !o->screened && o->criterion < b && cand_fits(out, n, k))
            b = o->criterion;
    }
    return b;
}

/* 2a. Whether candidate c is screened out: even PST_DIAG_SCREEN_FACTOR times
 * its linearised gain (screen_gain) would leave its fit rejected by the
 * goodness-of-fit test (6) against the noise of the test, and its RSS above
 * PST_DIAG_SCREEN_MISS times the noise's expectation, so that it cannot
 * become the cause. Then its linearised values are recorded instead of
 * a fit. Needs out's baseline and noise (noise_of_test: w->resid). */
static DIAG_NOINLINE int screened_out(const pst_geometry *g, const pst_observation *obs, unsigned n,
                        const pst_diagnose_options *opt, int c, pst_diagnose_work *w,
                        pst_diagnose_result *out)
{
    pst_diag_candidate *cd = &out->candidate[c];
    pst_real gain, value, se, rss = (pst_real)n * out->baseline_rmse_deg * out->baseline_rmse_deg;
    pst_real s2 = out->noise_deg * out->noise_deg, left;
    pst_real dof = (pst_real)n - (pst_real)(NS + cand_np(c));
    int j;
    for (j = 0; c == GEO && j < PST_SHAPE_MODES; j++) { /* the assumed scores until its fit */
        w->score_start[j] = out->geometry_scores[j] = opt->pcs[j];
        out->geometry_std_error[j] = PST_R(0.0);
    }
    if (screen_gain(g, obs, n, opt, c, out->noise_deg, w, out, &gain, &value, &se) != PST_OK)
        return 0; /* no screening: the full fit decides */
    left = rss - PST_DIAG_SCREEN_FACTOR * gain;
    if (!(bic(left > PST_R(0.0) ? left : PST_R(0.0), n, NS + cand_np(c)) > bic_to_beat(out, n, c)) &&
        (!(left > PST_DIAG_SCREEN_MISS * s2 * dof) || !(fit_p(out, left / s2, dof) < PST_DIAG_ALPHA)))
        return 0;
    left = rss - gain > PST_R(0.0) ? rss - gain : PST_R(0.0);
    cd->status = PST_OK;
    cd->screened = 1;
    cd->rmse_deg = PST_M(sqrt)(left / (pst_real)n);
    cd->criterion = bic(left, n, NS + cand_np(c));
    cd->value = value;
    cd->std_error = se;
    return 1;
}

/* The geometry candidate's all-data fit starts at the assumed scores, whose
 * fit is the baseline's (geo_keep's fields), and stops when it cannot beat a
 * candidate that fits (bic_to_beat). Out of fit_all's frame (the deepest
 * stack path). */
static DIAG_NOINLINE void geo_warm_start(unsigned n, const pst_diagnose_result *out,
                                         pst_diagnose_work *w)
{
    unsigned i;
    copy_params(&w->fit_start, &out->baseline_params);
    for (i = 0; i < n; i++) w->geo_angle[i] = out->baseline_fitted_deg[i];
    w->geo_rmse = out->baseline_rmse_deg;
    w->geo_warm = 1;
    w->geo_bound = bic_to_beat(out, n, GEO);
}

/* 1-3. The baseline and each extension on all data; model_ok[c + 1]: the
 * extension c was fitted (not screened out, 2a). */
static int fit_all(const pst_geometry *g, const pst_capsule_params *start,
                   const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                   int *model_ok, pst_diagnose_work *w, pst_diagnose_result *out)
{
    unsigned i;
    int c, rc;
    w->twist_shift_deg = PST_R(0.0);
    if ((rc = fit_model(g, start, obs, n, opt, -1, w)) != PST_OK) return rc;
    copy_params(&out->baseline_params, &w->fit.params);
    out->baseline_rmse_deg = w->fit.rmse_deg;
    for (i = 0; i < n; i++) out->baseline_fitted_deg[i] = w->fit.fitted_deg[i];
    out->baseline_criterion = bic(rss_masked(obs, n, w->fit.fitted_deg, NULL), n, w->fit.n_params);
    model_ok[0] = 1;
    noise_of_test(obs, n, opt, w, out); /* the noise the screening tests against */
    w->geo_noise = out->noise_deg;     /* and the geometry's prior weighs with */
    w->geo_bound = PST_R(1e30);
    for (c = 0; c < NC; c++) {
        pst_diag_candidate *cd = &out->candidate[c];
        cd->effect = candidate_effect[c];
        model_ok[c + 1] = 0;
        if (screened_out(g, obs, n, opt, c, w, out)) continue;
        if (c == GEO) geo_warm_start(n, out, w);
        cd->status = fit_model(g, start, obs, n, opt, c, w);
        w->geo_warm = 0;
        w->geo_bound = PST_R(1e30); /* its fold fits and fit_closest run to the end */
        model_ok[c + 1] = cd->status == PST_OK;
        if (cd->status != PST_OK) continue;
        record_candidate(c, obs, n, start, w, out);
        if (candidate_effect[c] == PST_EFFECT_TWIST) twist_restarts(g, start, obs, n, opt, c, w, out);
    }
    return PST_OK;
}

/* The held-out RMSE of the predictions pred over the held-out points (out->heldout). */
static pst_real heldout_rmse(const pst_observation *obs, unsigned n, const pst_real *pred,
                             const pst_diagnose_result *out)
{
    return PST_M(sqrt)(rss_masked(obs, n, pred, out->heldout) / (pst_real)out->heldout_points);
}

/* The held-out predictions the decision needs: the baseline's, then, in order
 * of BIC, those of the candidates that can become the cause (past the BIC
 * margin, their all-data fit within the noise), until one passes 5's rule
 * (cause_rule) held out: the first predicted on every fold; one that fails
 * on a fold hands on to the next. One that fails the held-out gain ends the
 * search (trying the next would be multiple testing, and on the studies it
 * named a wrong effect 3 times in 4). wanted[c + 1] = 1 for the models predicted. Needs
 * out->heldout and heldout_points. Bound: NC + 1 rounds (each predicts a
 * candidate not predicted before, or ends). */
static int predict_cause(const pst_geometry *g, const pst_capsule_params *start,
                         const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                         int split, int folds, const pst_real *fl, int *model_ok, int *wanted,
                         pst_diagnose_work *w, pst_diagnose_result *out)
{
    const pst_real bar = out->baseline_criterion - PST_DIAG_BIC_MARGIN;
    int *run = w->run, c, k;
    for (c = 0; c <= NC; c++) run[c] = wanted[c] = 0;
    run[0] = wanted[0] = 1;
    for (k = 0; k <= NC; k++) {
        int b = -1, rc;
        for (c = 0; c < NC; c++)
            if (model_ok[c + 1] && !wanted[c + 1] && out->candidate[c].criterion < bar &&
                cand_fits(out, n, c) &&
                (b < 0 || out->candidate[c].criterion < out->candidate[b].criterion))
                b = c;
        if (b >= 0) run[b + 1] = wanted[b + 1] = 1;
        if (b < 0 && !run[0]) break;
        rc = heldout(g, start, obs, n, opt, split, folds, fl, model_ok, run, w);
        if (rc != PST_OK) return rc;
        if (run[0]) out->heldout_baseline_rmse_deg = heldout_rmse(obs, n, w->pred[0], out);
        run[0] = 0;
        if (b < 0) break;
        run[b + 1] = 0;
        /* pass or fail, the search ends at the first candidate predicted on
         * every fold: handing over to the next after a failed gain named a
         * wrong effect 3 times in 4 and the right one never (docs/findings.md) */
        if (model_ok[b + 1]) break;
    }
    return PST_OK;
}

/* 4. Held-out prediction: leave one interior flexion out (else alternate
 * points), each model's RMSE pooled over the held-out points. A candidate
 * that fails on a fold is dropped (model_ok 0, status PST_E_NUMERIC). */
static int heldout_summary(const pst_geometry *g, const pst_capsule_params *start,
                           const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                           int *model_ok, pst_diagnose_work *w, pst_diagnose_result *out)
{
    pst_real *fl = w->fold_flexion;
    unsigned i;
    int c, rc, split = 0, *wanted = w->wanted,
               folds = pst_verdict_interior(&obs[0].flexion_deg, n, sizeof obs[0], PST_DIAG_MAX_FOLDS, fl);
    if (folds < 1 || folds > PST_DIAG_MAX_FOLDS) {
        split = 1;
        folds = 2;
    }
    out->split = split;
    out->folds = folds;
    out->heldout_points = 0;
    for (i = 0; i < n; i++) {
        int f, h = 0;
        for (f = 0; f < folds; f++)
            if (in_fold(&obs[i], i, split, f, fl)) h = 1;
        out->heldout[i] = h;
        out->heldout_points += h;
    }
    if (out->heldout_points == 0) return PST_E_ARG;
    for (c = 0; c < NC; c++)
        w->effect_start[c] = candidate_effect[c] > PST_EFFECT_TWIST ? out->candidate[c].value : PST_R(0.0);
    for (c = 0; c < PST_SHAPE_MODES; c++) w->score_start[c] = out->geometry_scores[c];
    rc = predict_cause(g, start, obs, n, opt, split, folds, fl, model_ok, wanted, w, out);
    memset(w->effect_start, 0, sizeof w->effect_start);
    for (c = 0; c < PST_SHAPE_MODES; c++) w->score_start[c] = opt->pcs[c];
    if (rc != PST_OK) return rc;
    for (i = 0; i < n; i++)
        if (!out->heldout[i]) /* not held out: the all-data fit stands in */
            for (c = 0; c <= NC; c++) w->pred[c][i] = out->baseline_fitted_deg[i];
    for (i = 0; i < n; i++) out->heldout_baseline_deg[i] = w->pred[0][i];
    for (c = 0; c < NC; c++) {
        if (!model_ok[c + 1]) {
            if (out->candidate[c].status == PST_OK && !out->candidate[c].screened)
                out->candidate[c].status = PST_E_NUMERIC;
            continue;
        }
        if (!wanted[c + 1]) continue; /* held-out RMSE 0: not predicted */
        out->candidate[c].heldout_rmse_deg = heldout_rmse(obs, n, w->pred[c + 1], out);
    }
    return PST_OK;
}

/* The cause's candidate: of those predicted held out and fitted on every
 * fold, the one that passes 5's rule (predict_cause stops at the first, in
 * BIC order), or -1. */
static int best_candidate(const pst_diagnose_result *out, const int *model_ok, const int *wanted)
{
    int c;
    for (c = 0; c < NC; c++)
        if (model_ok[c + 1] && wanted[c + 1] &&
            cause_rule(out, c, out->candidate[c].heldout_rmse_deg, out->candidate_p[c]))
            return c;
    return -1;
}

/* 6b. The baseline residual by dof x flexion (w->resid), flexions ascending. */
static void residual_cells(const pst_observation *obs, unsigned n, const pst_real *resid,
                           pst_diagnose_result *out)
{
    pst_real last = -PST_R(1e30), worst = PST_R(-1.0);
    int d, k = 0;
    unsigned i, pass;
    out->worst_cell = -1;
    for (pass = 0; pass < n && k < PST_DIAG_CELLS; pass++) { /* one per distinct flexion */
        pst_real f = PST_R(1e30);
        for (i = 0; i < n; i++)
            if (obs[i].flexion_deg > last && obs[i].flexion_deg < f) f = obs[i].flexion_deg;
        if (!(f < PST_R(1e30))) break;
        last = f;
        for (d = 0; d < PST_DOF_COUNT && k < PST_DIAG_CELLS; d++) {
            pst_real sum = PST_R(0.0), z;
            int m = 0;
            for (i = 0; i < n; i++)
                if (obs[i].dof == d && obs[i].flexion_deg == f) {
                    sum += resid[i];
                    m++;
                }
            if (m == 0) continue;
            out->cell_dof[k] = d;
            out->cell_n[k] = m;
            out->cell_flexion_deg[k] = f;
            out->cell_mean_deg[k] = sum / (pst_real)m;
            z = out->cell_mean_deg[k] * PST_M(sqrt)((pst_real)m) / out->noise_deg;
            out->cell_z[k] = z;
            out->cell_sense[k] = z >= PST_DIAG_CELL_Z ? 1 : (z <= -PST_DIAG_CELL_Z ? -1 : 0);
            if (PST_M(fabs)(z) > worst) {
                worst = PST_M(fabs)(z);
                out->worst_cell = k;
            }
            k++;
        }
    }
    out->n_cells = k;
}

/* 6. Every fit against the noise; the closest candidate (least chi2). */
static void goodness(const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                     pst_diagnose_work *w, pst_diagnose_result *out)
{
    pst_real s2, dof;
    int c, best = -1;
    noise_of_test(obs, n, opt, w, out);
    s2 = out->noise_deg * out->noise_deg;
    dof = (pst_real)n - (pst_real)(2 * PST_SECTORS);
    out->baseline_chi2 = (pst_real)n * out->baseline_rmse_deg * out->baseline_rmse_deg / s2;
    out->baseline_chi2_dof = dof;
    out->baseline_p = fit_p(out, out->baseline_chi2, dof);
    for (c = 0; c < NC; c++) {
        const pst_diag_candidate *cd = &out->candidate[c];
        if (cd->status != PST_OK) continue; /* fitted, or screened out: chi2 of its step */
        out->candidate_chi2[c] = (pst_real)n * cd->rmse_deg * cd->rmse_deg / s2;
        out->candidate_p[c] = fit_p(out, out->candidate_chi2[c], dof - (pst_real)cand_np(c));
        if (best < 0 || out->candidate_chi2[c] < out->candidate_chi2[best]) best = c;
    }
    out->closest = best < 0 ? PST_EFFECT_NONE : candidate_effect[best];
    residual_cells(obs, n, w->resid, out);
}

/* 6c. The closest candidate fitted: while it is one screened out (2a),
 * whose chi2 is its linearised step's, it is fitted (from *start, as in
 * fit_all) and the goodness of fit taken again. It is not predicted held out
 * (the screening showed it cannot become the cause). Bound: NC rounds. */
static int fit_closest(const pst_geometry *g, const pst_capsule_params *start,
                       const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                       pst_diagnose_work *w, pst_diagnose_result *out)
{
    int k;
    for (k = 0; k < NC && out->closest != PST_EFFECT_NONE; k++) {
        int c = PST_DIAG_INDEX(out->closest);
        pst_diag_candidate *cd = &out->candidate[c];
        if (!cd->screened) break;
        w->twist_shift_deg = PST_R(0.0);
        cd->status = fit_model(g, start, obs, n, opt, c, w);
        if (cd->status == PST_OK) {
            record_candidate(c, obs, n, start, w, out);
        } else {
            cd->screened = 0;
            cd->criterion = cd->rmse_deg = cd->value = cd->std_error = PST_R(0.0);
            out->candidate_chi2[c] = out->candidate_p[c] = PST_R(0.0);
        }
        goodness(obs, n, opt, w, out);
    }
    return PST_OK;
}

/* 5. The cause: the best extension when it beats the baseline on BIC by the
 * margin and on held-out prediction by the minimum gain and fits within the
 * noise, refitted on all data; then the verdict. */
static int decide(const pst_geometry *g, const pst_observation *obs, unsigned n,
                  const pst_diagnose_options *opt, int best, pst_diagnose_work *w,
                  pst_diagnose_result *out)
{
    pst_verdict_figures f = {0, 0, 0, 0, 0, 0};
    unsigned i;
    f.baseline_p = out->baseline_p;
    f.baseline_criterion = out->baseline_criterion;
    f.baseline_heldout = out->heldout_baseline_rmse_deg;
    out->cause = PST_EFFECT_NONE;
    copy_params(&out->extended_params, &out->baseline_params);
    pst_effects_zero(&out->extended_effects);
    out->extended_geometry = *g;
    out->extended_rmse_deg = out->baseline_rmse_deg;
    out->heldout_extended_rmse_deg = out->heldout_baseline_rmse_deg;
    out->extended_chi2 = out->baseline_chi2;
    out->extended_p = out->baseline_p;
    for (i = 0; i < n; i++) {
        out->extended_fitted_deg[i] = out->baseline_fitted_deg[i];
        out->heldout_extended_deg[i] = out->heldout_baseline_deg[i];
    }
    if (best >= 0) {
        f.criterion = out->candidate[best].criterion;
        f.heldout = out->candidate[best].heldout_rmse_deg;
        f.p = out->candidate_p[best];
    }
    out->verdict = pst_verdict_of(&f, best >= 0, &diag_levels);
    if (out->verdict == PST_DIAG_CAUSE) {
        pst_diag_candidate *cd = &out->candidate[best];
        int rc;
        out->cause = cd->effect;
        out->effect_value = cd->value;
        out->effect_std_error = cd->std_error;
        out->heldout_extended_rmse_deg = cd->heldout_rmse_deg;
        out->extended_chi2 = out->candidate_chi2[best];
        out->extended_p = out->candidate_p[best];
        for (i = 0; i < n; i++) out->heldout_extended_deg[i] = w->pred[best + 1][i];
        /* its all-data fit (fit_all), solved again for the angles */
        copy_params(&out->extended_params, &w->cand_params[best]);
        out->extended_effects = w->cand_effects[best];
        if (best == GEO) out->extended_geometry = w->cand_geo;
        out->extended_rmse_deg = cd->rmse_deg;
        rc = pst_effects_predict(&out->extended_params, &out->extended_geometry,
                                 &out->extended_effects, opt->side, obs,
                                 n, &w->calib.capsule, w->calib.angle, w->calib.status);
        if (rc != PST_OK) return rc;
        for (i = 0; i < n; i++)
            out->extended_fitted_deg[i] = reached(w->calib.angle[i], w->calib.status[i]);
    }
    return PST_OK;
}

/* 0. The outlier rows (out->outlier) from the fits of every model on every
 * row (fit_all: the baseline's angles in out, each candidate's in w->pred, a
 * screened candidate's from its linearised step): a
 * row is flagged only when it is an outlier to every model that could be
 * fitted, so that a misfit one of the models explains is not taken for a
 * gross error. The rows kept in w->kept. Returns the count flagged. */
static unsigned flag_outliers(const pst_observation *obs, unsigned n, const int *model_ok,
                              pst_diagnose_work *w, pst_diagnose_result *out)
{
    unsigned i, k = 0, count = 0;
    int c;
    for (i = 0; i < n; i++) out->outlier[i] = 1;
    for (c = -1; c < NC; c++) {
        const pst_real *fitted = c < 0 ? out->baseline_fitted_deg : w->pred[c + 1];
        /* a screened candidate by its linearised step's angles */
        if (!model_ok[c + 1] && (c < 0 || !out->candidate[c].screened)) continue;
        for (i = 0; i < n; i++) w->resid[i] = obs[i].angle_deg - fitted[i];
        (void)pst_gof_outliers(obs, n, w->resid, PST_DIAG_OUTLIER_Z,
                               n / PST_DIAG_MAX_OUTLIER_DIV, w->calib.trial_angle, w->train_index,
                               w->calib.status, out->heldout);
        for (i = 0; i < n; i++) out->outlier[i] &= out->heldout[i];
    }
    for (i = 0; i < n; i++) {
        out->heldout[i] = 0;
        count += (unsigned)out->outlier[i];
        if (!out->outlier[i]) w->kept[k++] = obs[i];
    }
    out->n_outliers = (int)count;
    return count;
}


/* The per-row arrays, computed on the kept rows, back in the rows' order;
 * an outlier row gets the baseline's and the extended model's angles. */
static int expand_rows(const pst_geometry *g, const pst_observation *obs, unsigned n,
                       const pst_diagnose_options *opt, pst_diagnose_work *w,
                       pst_diagnose_result *out)
{
    pst_calibrate_work *cw = &w->calib;
    unsigned i, j, k = n - (unsigned)out->n_outliers;
    int rc;
    rc = pst_effects_predict(&out->baseline_params, g, NULL, opt->side, obs, n, &cw->capsule,
                             cw->trial_angle, cw->status);
    if (rc != PST_OK) return rc;
    for (i = 0; i < n; i++) cw->trial_angle[i] = reached(cw->trial_angle[i], cw->status[i]);
    rc = pst_effects_predict(&out->extended_params, &out->extended_geometry, &out->extended_effects,
                             opt->side, obs, n, &cw->capsule, cw->angle, cw->status);
    if (rc != PST_OK) return rc;
    for (j = 0; j < n; j++) { /* backwards: the kept index k never passes i */
        i = n - 1u - j;
        if (!out->outlier[i]) {
            k--;
            out->baseline_fitted_deg[i] = out->baseline_fitted_deg[k];
            out->extended_fitted_deg[i] = out->extended_fitted_deg[k];
            out->heldout_baseline_deg[i] = out->heldout_baseline_deg[k];
            out->heldout_extended_deg[i] = out->heldout_extended_deg[k];
            out->heldout[i] = out->heldout[k];
            continue;
        }
        out->baseline_fitted_deg[i] = out->heldout_baseline_deg[i] = cw->trial_angle[i];
        out->extended_fitted_deg[i] = out->heldout_extended_deg[i] =
            reached(cw->angle[i], cw->status[i]);
        out->heldout[i] = 0;
    }
    return PST_OK;
}

int pst_diagnose(const pst_geometry *g, const pst_capsule_params *start,
                 const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                 pst_diagnose_work *w, pst_diagnose_result *res)
{
    static const pst_diagnose_options defaults; /* zero: the defaults */
    pst_diagnose_result *out;
    const pst_observation *use = obs;
    int *model_ok, rc;
    unsigned n_out = 0, nk;
    if (g == NULL || start == NULL || obs == NULL || w == NULL || res == NULL) return PST_E_NULL;
    model_ok = w->model_ok;
    if (n <= PST_CALIB_MAX_OBS && (pst_overlaps(w, sizeof *w, obs, n * sizeof *obs) ||
                                   pst_overlaps(res, sizeof *res, obs, n * sizeof *obs)))
        return PST_E_ARG;
    if (PST_OVERLAP(w, g) || PST_OVERLAP(w, start) || PST_OVERLAP(w, opt) || PST_OVERLAP(w, res) ||
        PST_OVERLAP(res, g) || PST_OVERLAP(res, start) || PST_OVERLAP(res, opt))
        return PST_E_ARG;
    if (opt == NULL) {
        opt = &defaults;
    }
    if (n <= (unsigned)PST_CALIB_PARAMS || n > PST_CALIB_MAX_OBS) return PST_E_ARG;
    /* the assumed shape: the geometry candidate's start and its prior's centre */
    if ((rc = pst_shape_geometry(opt->pcs, g->wrap_diameter, &w->geo_mean)) != PST_OK) return rc;
    out = &w->staged;
    memset(out, 0, sizeof *out);

    memset(w->pred, 0, sizeof w->pred);
    memset(w->effect_start, 0, sizeof w->effect_start);
    out->n_obs = (int)n;
    if ((rc = fit_all(g, start, obs, n, opt, model_ok, w, out)) != PST_OK) return rc;
    n_out = flag_outliers(obs, n, model_ok, w, out);
    nk = n - n_out;
    if (n_out > 0) { /* everything again on the rows kept */
        use = w->kept;
        memset(out->candidate, 0, sizeof out->candidate);
        if (nk <= (unsigned)PST_CALIB_PARAMS) return PST_E_ARG;
        if ((rc = fit_all(g, start, use, nk, opt, model_ok, w, out)) != PST_OK) return rc;
    }
    if ((rc = heldout_summary(g, start, use, nk, opt, model_ok, w, out)) != PST_OK) return rc;
    goodness(use, nk, opt, w, out);
    if ((rc = fit_closest(g, start, use, nk, opt, w, out)) != PST_OK) return rc;
    rc = decide(g, use, nk, opt, best_candidate(out, model_ok, w->wanted), w, out);
    if (rc != PST_OK) return rc;
    if (n_out > 0 && (rc = expand_rows(g, obs, n, opt, w, out)) != PST_OK) return rc;
    if (!pst_is_finite(out->heldout_baseline_rmse_deg) || !pst_is_finite(out->baseline_criterion) ||
        !pst_is_finite(out->baseline_chi2) || !pst_is_finite(out->baseline_p))
        return PST_E_NUMERIC;
    memcpy(res, out, sizeof *out);
    return PST_OK;
}
