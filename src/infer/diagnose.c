/* diagnose.c - baseline fit, one-parameter extensions, BIC and held-out
 * prediction, the named cause (pst_diagnose.h). */
#include <string.h>

#include "infer/model.h"
#include "pst_diagnose.h"

#define NC PST_DIAG_CANDIDATES

static const int candidate_effect[NC] = {PST_EFFECT_TWIST, PST_EFFECT_NEUTRAL_OFFSET,
                                         PST_EFFECT_WRAP_RADIUS, PST_EFFECT_MATRIX_STIFFNESS};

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
    if (fx == NULL) {
        pst_effects_zero(&zero);
        fx = &zero;
    }
    if ((rc = pst_effects_apply(params, geometry, fx, &p, &g)) != PST_OK) return rc;
    if ((rc = pst_capsule_init(scratch, &p, &g, (pst_side)side)) != PST_OK) return rc;
    return pst_model_solve_points(scratch, fx, pts, n, angles, status);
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

/* One calibration of model c (-1 baseline, else candidate index) on pts. */
static int fit_model(const pst_geometry *g, const pst_capsule_params *start,
                     const pst_observation *pts, unsigned n, const pst_diagnose_options *opt,
                     int c, pst_diagnose_work *w)
{
    pst_calibrate_options co;
    unsigned bad = 0;
    memset(&co, 0, sizeof co);
    co.side = opt->side;
    co.max_iterations = opt->max_iterations;
    co.noise_deg = opt->noise_deg;
    co.fit_effect = c < 0 ? PST_EFFECT_NONE : candidate_effect[c];
    return pst_calibrate(g, start, pts, n, &co, &w->calib, &w->fit, &bad);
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

/* The interior flexions (strictly between the smallest and the largest
 * measured one), up to PST_DIAG_MAX_FOLDS; returns their count, or
 * PST_DIAG_MAX_FOLDS + 1 when there are more. */
static int interior_flexions(const pst_observation *obs, unsigned n, pst_real *fl)
{
    pst_real lo = obs[0].flexion_deg, hi = lo;
    unsigned i;
    int k, m = 0;
    for (i = 1; i < n; i++) {
        if (obs[i].flexion_deg < lo) lo = obs[i].flexion_deg;
        if (obs[i].flexion_deg > hi) hi = obs[i].flexion_deg;
    }
    for (i = 0; i < n; i++) {
        int seen = 0;
        if (!(obs[i].flexion_deg > lo && obs[i].flexion_deg < hi)) continue;
        for (k = 0; k < m; k++)
            if (fl[k] == obs[i].flexion_deg) seen = 1;
        if (seen) continue;
        if (m == PST_DIAG_MAX_FOLDS) return PST_DIAG_MAX_FOLDS + 1;
        fl[m++] = obs[i].flexion_deg;
    }
    return m;
}

static int in_fold(const pst_observation *o, unsigned i, int split, int f, const pst_real *fl)
{
    return split == 0 ? o->flexion_deg == fl[f] : (int)(i % 2u) == f;
}

/* Held-out predictions of every model, fold by fold, into w->pred[model][i]. */
static int heldout(const pst_geometry *g, const pst_capsule_params *start,
                   const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                   int split, int folds, const pst_real *fl, int *model_ok, pst_diagnose_work *w)
{
    int f, c, rc;
    unsigned i;
    for (f = 0; f < folds; f++) { /* bound: folds <= PST_DIAG_MAX_FOLDS */
        unsigned nt = 0;
        for (i = 0; i < n; i++)
            if (!in_fold(&obs[i], i, split, f, fl)) w->train[nt++] = obs[i];
        for (c = -1; c < NC; c++) {
            pst_real *pred = w->pred[c + 1];
            int st[PST_CALIB_MAX_OBS];
            unsigned nh = 0;
            pst_observation *held = w->train + nt; /* the tail of train[] as scratch */
            if (!model_ok[c + 1]) continue;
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
            rc = pst_effects_predict(&w->fit.params, g, &w->fit.effects, opt->side, held, nh,
                                     &w->calib.capsule, w->calib.trial_angle, st);
            if (rc != PST_OK) {
                if (c < 0) return rc;
                model_ok[c + 1] = 0;
                continue;
            }
            for (i = 0; i < nh; i++) {
                pst_real a = w->calib.trial_angle[i];
                if (st[i] == PST_E_UNREACHED) a = (pst_real)PST_LAXITY_MAX_DEG;
                if (st[i] == PST_E_PRELOADED) a = -(pst_real)PST_LAXITY_NEG_DEG;
                pred[w->train_index[i]] = a;
            }
        }
    }
    return PST_OK;
}

/* 1-3. The baseline and each extension on all data; model_ok[c + 1]: the
 * extension c could be fitted. */
static int fit_all(const pst_geometry *g, const pst_capsule_params *start,
                   const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                   int *model_ok, pst_diagnose_work *w, pst_diagnose_result *out)
{
    unsigned i;
    int c, rc;
    if ((rc = fit_model(g, start, obs, n, opt, -1, w)) != PST_OK) return rc;
    copy_params(&out->baseline_params, &w->fit.params);
    out->baseline_rmse_deg = w->fit.rmse_deg;
    for (i = 0; i < n; i++) out->baseline_fitted_deg[i] = w->fit.fitted_deg[i];
    out->baseline_criterion = bic(rss_masked(obs, n, w->fit.fitted_deg, NULL), n, w->fit.n_params);
    model_ok[0] = 1;
    for (c = 0; c < NC; c++) {
        pst_diag_candidate *cd = &out->candidate[c];
        cd->effect = candidate_effect[c];
        cd->status = fit_model(g, start, obs, n, opt, c, w);
        model_ok[c + 1] = cd->status == PST_OK;
        if (cd->status != PST_OK) continue;
        cd->rmse_deg = w->fit.rmse_deg;
        cd->criterion = bic(rss_masked(obs, n, w->fit.fitted_deg, NULL), n, w->fit.n_params);
        if (candidate_effect[c] == PST_EFFECT_TWIST) {
            cd->value = w->fit.params.twist_deg - start->twist_deg;
            cd->std_error = w->fit.std_error[2 * PST_SECTORS];
        } else {
            cd->value = w->fit.effect_value;
            cd->std_error = w->fit.effect_std_error;
        }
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
    pst_real fl[PST_DIAG_MAX_FOLDS + 1];
    unsigned i;
    int c, rc, split = 0, folds = interior_flexions(obs, n, fl);
    if (folds < 1 || folds > PST_DIAG_MAX_FOLDS) {
        split = 1;
        folds = 2;
    }
    out->split = split;
    out->folds = folds;
    if ((rc = heldout(g, start, obs, n, opt, split, folds, fl, model_ok, w)) != PST_OK) return rc;
    out->heldout_points = 0;
    for (i = 0; i < n; i++) {
        int f, h = 0;
        for (f = 0; f < folds; f++)
            if (in_fold(&obs[i], i, split, f, fl)) h = 1;
        out->heldout[i] = h;
        out->heldout_points += h;
        if (!h) /* not held out: the all-data fit stands in */
            for (c = 0; c <= NC; c++) w->pred[c][i] = out->baseline_fitted_deg[i];
    }
    if (out->heldout_points == 0) return PST_E_ARG;
    out->heldout_baseline_rmse_deg =
        PST_M(sqrt)(rss_masked(obs, n, w->pred[0], out->heldout) / (pst_real)out->heldout_points);
    for (i = 0; i < n; i++) out->heldout_baseline_deg[i] = w->pred[0][i];
    for (c = 0; c < NC; c++) {
        if (!model_ok[c + 1]) {
            if (out->candidate[c].status == PST_OK) out->candidate[c].status = PST_E_NUMERIC;
            continue;
        }
        out->candidate[c].heldout_rmse_deg =
            PST_M(sqrt)(rss_masked(obs, n, w->pred[c + 1], out->heldout) /
                        (pst_real)out->heldout_points);
    }
    return PST_OK;
}

/* The candidate of least BIC among those fitted on every fold, or -1. */
static int best_candidate(const pst_diagnose_result *out, const int *model_ok)
{
    int c, best = -1;
    for (c = 0; c < NC; c++)
        if (model_ok[c + 1] &&
            (best < 0 || out->candidate[c].criterion < out->candidate[best].criterion))
            best = c;
    return best;
}

/* 5. The cause: the best extension when it beats the baseline on BIC by the
 * margin and on held-out prediction by the minimum gain, refitted on all data. */
static int decide(const pst_geometry *g, const pst_capsule_params *start,
                  const pst_observation *obs, unsigned n, const pst_diagnose_options *opt, int best,
                  pst_diagnose_work *w, pst_diagnose_result *out)
{
    unsigned i;
    out->cause = PST_EFFECT_NONE;
    copy_params(&out->extended_params, &out->baseline_params);
    pst_effects_zero(&out->extended_effects);
    out->extended_rmse_deg = out->baseline_rmse_deg;
    out->heldout_extended_rmse_deg = out->heldout_baseline_rmse_deg;
    for (i = 0; i < n; i++) {
        out->extended_fitted_deg[i] = out->baseline_fitted_deg[i];
        out->heldout_extended_deg[i] = out->heldout_baseline_deg[i];
    }
    if (best >= 0 &&
        out->candidate[best].criterion < out->baseline_criterion - PST_DIAG_BIC_MARGIN &&
        out->candidate[best].heldout_rmse_deg <
            (PST_R(1.0) - PST_DIAG_MIN_HELDOUT_GAIN) * out->heldout_baseline_rmse_deg) {
        pst_diag_candidate *cd = &out->candidate[best];
        int rc;
        out->cause = cd->effect;
        out->effect_value = cd->value;
        out->effect_std_error = cd->std_error;
        out->heldout_extended_rmse_deg = cd->heldout_rmse_deg;
        for (i = 0; i < n; i++) out->heldout_extended_deg[i] = w->pred[best + 1][i];
        if ((rc = fit_model(g, start, obs, n, opt, best, w)) != PST_OK) return rc;
        copy_params(&out->extended_params, &w->fit.params);
        out->extended_effects = w->fit.effects;
        out->extended_rmse_deg = w->fit.rmse_deg;
        for (i = 0; i < n; i++) out->extended_fitted_deg[i] = w->fit.fitted_deg[i];
    }
    return PST_OK;
}

int pst_diagnose(const pst_geometry *g, const pst_capsule_params *start,
                 const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                 pst_diagnose_work *w, pst_diagnose_result *res)
{
    pst_diagnose_options defaults;
    pst_diagnose_result *out;
    int model_ok[NC + 1], rc;
    if (g == NULL || start == NULL || obs == NULL || w == NULL || res == NULL) return PST_E_NULL;
    if (opt == NULL) {
        memset(&defaults, 0, sizeof defaults);
        opt = &defaults;
    }
    if (n <= (unsigned)PST_CALIB_PARAMS || n > PST_CALIB_MAX_OBS) return PST_E_ARG;
    out = &w->staged;
    memset(out, 0, sizeof *out);
    memset(w->pred, 0, sizeof w->pred);
    out->n_obs = (int)n;
    if ((rc = fit_all(g, start, obs, n, opt, model_ok, w, out)) != PST_OK) return rc;
    if ((rc = heldout_summary(g, start, obs, n, opt, model_ok, w, out)) != PST_OK) return rc;
    rc = decide(g, start, obs, n, opt, best_candidate(out, model_ok), w, out);
    if (rc != PST_OK) return rc;
    if (!pst_is_finite(out->heldout_baseline_rmse_deg) || !pst_is_finite(out->baseline_criterion))
        return PST_E_NUMERIC;
    memcpy(res, out, sizeof *out);
    return PST_OK;
}
