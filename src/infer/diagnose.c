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
#else
#define DIAG_NOINLINE
#endif

/* in pst_effect order: candidate c is effect c + 1 */
static const int candidate_effect[NC] = {PST_EFFECT_TWIST,           PST_EFFECT_NEUTRAL_OFFSET,
                                         PST_EFFECT_WRAP_RADIUS,     PST_EFFECT_MATRIX_STIFFNESS,
                                         PST_EFFECT_TORQUE_OFFSET,   PST_EFFECT_PUBOFEMORAL};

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
    if (candidate_effect[c] == PST_EFFECT_TWIST) {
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

/* The score test of candidate c at the baseline fit (out->baseline_params and
 * its angles on obs; w->resid = measured - model): the drop in RSS that one
 * Gauss-Newton step of the 12 sector parameters and the effect makes beyond
 * the step of the 12 alone, gain = (g_e - a_e' A12^-1 g12)^2 / (a_ee - a_e'
 * A12^-1 a_e) on J'J + ridge (the calibration's eigenvalue floor, noise^2 /
 * PST_CALIB_NULL_SD^2), and that step's effect (*value, effect units; the
 * twist: from the start twist) with its standard error; the angles of the
 * full 13-parameter step into w->pred[c + 1] (flag_outliers). Scratch: the
 * calibration work's Jacobian and small matrices (free between fits). */
static int screen_gain(const pst_geometry *g, const pst_observation *obs, unsigned n,
                       const pst_diagnose_options *opt, int c, pst_real noise,
                       pst_diagnose_work *w, const pst_diagnose_result *out, pst_real *gain,
                       pst_real *value, pst_real *se)
{
    pst_calibrate_work *cw = &w->calib;
    pst_hip_model lay;
    pst_model_scratch sc;
    pst_real schur, num, ridge = noise * noise / (PST_CALIB_NULL_SD * PST_CALIB_NULL_SD);
    const int ld = PST_MODEL_NP, ns = 2 * PST_SECTORS;
    unsigned i;
    int j, k, rc;
    pst_model_init(&lay, candidate_effect[c] == PST_EFFECT_TWIST, &out->baseline_params, g,
                   opt->side);
    if (candidate_effect[c] != PST_EFFECT_TWIST) {
        lay.effect = candidate_effect[c];
        lay.effect_slot = lay.np++;
    }
    pst_model_params_to_x(&lay, &out->baseline_params, cw->x);
    if (lay.effect_slot >= 0) cw->x[lay.effect_slot] = PST_R(0.0);
    for (i = 0; i < n; i++) cw->status[i] = PST_OK;
    pst_model_scratch_of(cw, &sc);
    rc = pst_model_jacobian(&lay, cw->x, obs, n, out->baseline_fitted_deg, cw->status, &sc,
                            cw->jac);
    if (rc != PST_OK) return rc;
    pst_normal_equations(cw->jac, w->resid, n, ns + 1, ld, cw->a, cw->g);
    for (j = 0; j <= ns; j++) cw->a[j * ld + j] += ridge;
    for (j = 0; j < ns; j++) /* the 12 x 12 block, twice: Cholesky works in place */
        for (k = 0; k < ns; k++) cw->m[j * ld + k] = cw->v[j * ld + k] = cw->a[j * ld + k];
    for (j = 0; j < ns; j++) cw->eig[j] = cw->a[j * ld + ns];
    if (pst_cholesky_solve(cw->m, ns, ld, cw->eig, cw->step) != 0 ||
        pst_cholesky_solve(cw->v, ns, ld, cw->g, cw->xt) != 0)
        return PST_E_NUMERIC;
    schur = cw->a[ns * ld + ns];
    num = cw->g[ns];
    for (j = 0; j < ns; j++) {
        schur -= cw->eig[j] * cw->step[j];
        num -= cw->eig[j] * cw->xt[j];
    }
    if (!(schur > PST_R(0.0))) return PST_E_NUMERIC;
    /* the linearised model's angles (the full 13-parameter step), for the outliers */
    for (j = 0; j <= ns; j++)
        for (k = 0; k <= ns; k++) cw->m[j * ld + k] = cw->a[j * ld + k];
    if (pst_cholesky_solve(cw->m, ns + 1, ld, cw->g, cw->xt) != 0) return PST_E_NUMERIC;
    for (i = 0; i < n; i++) {
        pst_real a = out->baseline_fitted_deg[i];
        for (j = 0; j <= ns; j++) a += cw->jac[i * (unsigned)ld + (unsigned)j] * cw->xt[j];
        w->pred[c + 1][i] = a;
    }
    *gain = num * num / schur;
    *value = num / schur * pst_model_scale(&lay, ns);
    *se = noise / PST_M(sqrt)(schur) * pst_model_scale(&lay, ns);
    return PST_OK;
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
    pst_real dof = (pst_real)n - (pst_real)(2 * PST_SECTORS) - PST_R(1.0);
    if (screen_gain(g, obs, n, opt, c, out->noise_deg, w, out, &gain, &value, &se) != PST_OK)
        return 0; /* no screening: the full fit decides */
    left = rss - PST_DIAG_SCREEN_FACTOR * gain;
    if (!(left > PST_DIAG_SCREEN_MISS * s2 * dof) || !(fit_p(out, left / s2, dof) < PST_DIAG_ALPHA))
        return 0;
    left = rss - gain > PST_R(0.0) ? rss - gain : PST_R(0.0);
    cd->status = PST_OK;
    cd->screened = 1;
    cd->rmse_deg = PST_M(sqrt)(left / (pst_real)n);
    cd->criterion = bic(left, n, 2 * PST_SECTORS + 1);
    cd->value = value;
    cd->std_error = se;
    return 1;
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
    for (c = 0; c < NC; c++) {
        pst_diag_candidate *cd = &out->candidate[c];
        cd->effect = candidate_effect[c];
        model_ok[c + 1] = 0;
        if (screened_out(g, obs, n, opt, c, w, out)) continue;
        cd->status = fit_model(g, start, obs, n, opt, c, w);
        model_ok[c + 1] = cd->status == PST_OK;
        if (cd->status != PST_OK) continue;
        record_candidate(c, obs, n, start, w, out);
        if (candidate_effect[c] == PST_EFFECT_TWIST) twist_restarts(g, start, obs, n, opt, c, w, out);
    }
    return PST_OK;
}

/* The held-out predictions the decision needs: the baseline's and those of
 * the candidate of least BIC past the margin (the only one that can become
 * the cause), the next one when it fails on a fold; wanted[c + 1] = 1 for the
 * candidates predicted. Bound: NC + 1 rounds. */
static int predict_cause(const pst_geometry *g, const pst_capsule_params *start,
                         const pst_observation *obs, unsigned n, const pst_diagnose_options *opt,
                         int split, int folds, const pst_real *fl, int *model_ok, int *wanted,
                         pst_diagnose_work *w, const pst_diagnose_result *out)
{
    int run[NC + 1], c, k;
    for (c = 0; c <= NC; c++) run[c] = wanted[c] = 0;
    run[0] = wanted[0] = 1;
    for (k = 0; k <= NC; k++) {
        int b = -1, rc;
        for (c = 0; c < NC; c++)
            if (model_ok[c + 1] && !wanted[c + 1] &&
                out->candidate[c].criterion < out->baseline_criterion - PST_DIAG_BIC_MARGIN &&
                (b < 0 || out->candidate[c].criterion < out->candidate[b].criterion))
                b = c;
        if (b >= 0) run[b + 1] = wanted[b + 1] = 1;
        if (b < 0 && !run[0]) break;
        rc = heldout(g, start, obs, n, opt, split, folds, fl, model_ok, run, w);
        if (rc != PST_OK) return rc;
        run[0] = 0;
        if (b < 0 || model_ok[b + 1]) break;
        run[b + 1] = 0;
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
    int c, rc, split = 0, folds = pst_verdict_interior(&obs[0].flexion_deg, n, sizeof obs[0], PST_DIAG_MAX_FOLDS, fl), wanted[NC + 1];
    if (folds < 1 || folds > PST_DIAG_MAX_FOLDS) {
        split = 1;
        folds = 2;
    }
    out->split = split;
    out->folds = folds;
    for (c = 0; c < NC; c++)
        w->effect_start[c] = candidate_effect[c] > PST_EFFECT_TWIST ? out->candidate[c].value : PST_R(0.0);
    rc = predict_cause(g, start, obs, n, opt, split, folds, fl, model_ok, wanted, w, out);
    memset(w->effect_start, 0, sizeof w->effect_start);
    if (rc != PST_OK) return rc;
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
            if (out->candidate[c].status == PST_OK && !out->candidate[c].screened)
                out->candidate[c].status = PST_E_NUMERIC;
            continue;
        }
        if (!wanted[c + 1]) continue; /* held-out RMSE 0: not predicted */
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
        out->candidate_p[c] = fit_p(out, out->candidate_chi2[c], dof - PST_R(1.0));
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
        int c = out->closest - 1;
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

/* A solved angle, or the solver's range end where it was not reached. */
static pst_real reached(pst_real a, int st)
{
    if (st == PST_E_UNREACHED) return (pst_real)PST_LAXITY_MAX_DEG;
    if (st == PST_E_PRELOADED) return -(pst_real)PST_LAXITY_NEG_DEG;
    return a;
}

/* 5. The cause: the best extension when it beats the baseline on BIC by the
 * margin and on held-out prediction by the minimum gain and fits within the
 * noise, refitted on all data; then the verdict. */
static int decide(const pst_geometry *g, const pst_observation *obs, unsigned n,
                  const pst_diagnose_options *opt, int best, pst_diagnose_work *w,
                  pst_diagnose_result *out)
{
    static const pst_verdict_levels lv = {PST_DIAG_ALPHA, PST_DIAG_BIC_MARGIN, PST_DIAG_MIN_HELDOUT_GAIN};
    pst_verdict_figures f = {0, 0, 0, 0, 0, 0};
    unsigned i;
    f.baseline_p = out->baseline_p;
    f.baseline_criterion = out->baseline_criterion;
    f.baseline_heldout = out->heldout_baseline_rmse_deg;
    out->cause = PST_EFFECT_NONE;
    copy_params(&out->extended_params, &out->baseline_params);
    pst_effects_zero(&out->extended_effects);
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
    out->verdict = pst_verdict_of(&f, best >= 0, &lv);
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
        out->extended_rmse_deg = cd->rmse_deg;
        rc = pst_effects_predict(&out->extended_params, g, &out->extended_effects, opt->side, obs,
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
    rc = pst_effects_predict(&out->extended_params, g, &out->extended_effects, opt->side, obs, n,
                             &cw->capsule, cw->angle, cw->status);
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
    pst_diagnose_options defaults;
    pst_diagnose_result *out;
    const pst_observation *use = obs;
    int model_ok[NC + 1], rc;
    unsigned n_out = 0, nk;
    if (g == NULL || start == NULL || obs == NULL || w == NULL || res == NULL) return PST_E_NULL;
    if (n <= PST_CALIB_MAX_OBS && (pst_overlaps(w, sizeof *w, obs, n * sizeof *obs) ||
                                   pst_overlaps(res, sizeof *res, obs, n * sizeof *obs)))
        return PST_E_ARG;
    if (PST_OVERLAP(w, g) || PST_OVERLAP(w, start) || PST_OVERLAP(w, opt) || PST_OVERLAP(w, res) ||
        PST_OVERLAP(res, g) || PST_OVERLAP(res, start) || PST_OVERLAP(res, opt))
        return PST_E_ARG;
    if (opt == NULL) {
        memset(&defaults, 0, sizeof defaults);
        opt = &defaults;
    }
    if (n <= (unsigned)PST_CALIB_PARAMS || n > PST_CALIB_MAX_OBS) return PST_E_ARG;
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
    rc = decide(g, use, nk, opt, best_candidate(out, model_ok), w, out);
    if (rc != PST_OK) return rc;
    if (n_out > 0 && (rc = expand_rows(g, obs, n, opt, w, out)) != PST_OK) return rc;
    if (!pst_is_finite(out->heldout_baseline_rmse_deg) || !pst_is_finite(out->baseline_criterion) ||
        !pst_is_finite(out->baseline_chi2) || !pst_is_finite(out->baseline_p))
        return PST_E_NUMERIC;
    memcpy(res, out, sizeof *out);
    return PST_OK;
}
