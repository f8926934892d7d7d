/* SPDX-License-Identifier: BSD-3-Clause */
/* calibrate.c - calibration of the capsule to measured laxity: the hip model
 * (model.h) fitted by the bounded Levenberg-Marquardt solver (core/lm.c), then
 * the fit's uncertainty, the metrics' bands and the next measurement
 * (advise.c). See pst_calibrate.h for the method. */
#include <string.h>

#include "infer/model.h"

#define NP PST_MODEL_NP       /* stride of the work matrices */
#define NR PST_CALIB_PARAMS   /* result arrays */
/* largest number of solver requests: max_iter Jacobians and accepts, and the trials */
#define LM_REQUESTS (2 * PST_CALIB_MAX_ITER + PST_CALIB_MAX_EVALS)

const char *pst_calib_param_name(int j)
{
    static const char *const names[NR] = {"k1", "k2", "k3", "k4", "k5", "k6", "p1",
                                          "p2", "p3", "p4", "p5", "p6", "twist"};
    if (j < 0 || j >= NR) return NULL;
    return names[j];
}

/* The arguments and options of pst_calibrate (opt not NULL). */
static int check_request(const pst_capsule_params *start, const pst_observation *obs, unsigned n,
                         const pst_calibrate_options *opt, unsigned *bad_obs)
{
    unsigned i;
    int rc;
    if (n == 0 || n > PST_CALIB_MAX_OBS) return PST_E_ARG;
    if ((opt->fit_twist != 0 && opt->fit_twist != 1) ||
        (unsigned)opt->side > (unsigned)PST_SIDE_LEFT || opt->max_iterations < 0 ||
        opt->max_iterations > PST_CALIB_MAX_ITER || opt->fit_effect < PST_EFFECT_NONE ||
        opt->fit_effect >= PST_EFFECT_COUNT)
        return PST_E_ARG;
    if ((rc = pst_effects_check(&opt->effects)) != PST_OK) return rc;
    if (opt->effects.twist_deg != PST_R(0.0)) return PST_E_ARG; /* the twist is a parameter */
    /* no fitted column: where no fibre touches the neck it is not identifiable (docs/findings.md) */
    if (opt->fit_effect == PST_EFFECT_NECK_CONTACT) return PST_E_UNSUPPORTED;
    if (!pst_is_finite(opt->noise_deg)) return PST_E_NONFINITE;
    if (opt->noise_deg < PST_R(0.0) || opt->noise_deg > PST_R(45.0) ||
        (opt->noise_deg > PST_R(0.0) && opt->noise_deg < PST_CALIB_NOISE_MIN_DEG))
        return PST_E_RANGE;
    for (i = 0; i < n; i++) {
        if ((rc = pst_model_check_obs(&obs[i])) != PST_OK) {
            if (bad_obs != NULL) *bad_obs = i;
            return rc;
        }
        /* an angle the laxity solver cannot return: no capsule explains it */
        if (obs[i].angle_deg < -(pst_real)PST_LAXITY_NEG_DEG ||
            obs[i].angle_deg > (pst_real)PST_LAXITY_MAX_DEG) {
            if (bad_obs != NULL) *bad_obs = i;
            return PST_E_RANGE;
        }
    }
    if (start->convention != PST_PRESTRAIN_OFFSET && start->convention != PST_PRESTRAIN_RATIO)
        return PST_E_ARG;
    if (!pst_is_finite(start->twist_deg)) return PST_E_NONFINITE;
    return PST_OK;
}

/* The fitted layout, the start vector in w->x and the box of every slot. */
static int setup(pst_hip_model *lay, const pst_geometry *geometry, const pst_capsule_params *start,
                 const pst_calibrate_options *opt, pst_calibrate_work *w)
{
    int j, fit_twist = opt->fit_twist || opt->fit_effect == PST_EFFECT_TWIST;
    pst_model_init(lay, fit_twist, start, geometry, opt->side);
    lay->fx = opt->effects;
    if (opt->fit_effect > PST_EFFECT_TWIST) {
        lay->effect = opt->fit_effect;
        lay->effect_slot = lay->np;
        lay->np++;
    }
    pst_model_params_to_x(lay, start, w->x);
    for (j = 0; j < lay->np; j++) {
        w->lo[j] = pst_model_lo(lay, j);
        w->hi[j] = pst_model_hi(lay, j);
        w->scale[j] = pst_model_scale(lay, j);
        if (!pst_is_finite(w->x[j])) return PST_E_NONFINITE;
        if (w->x[j] < w->lo[j] || w->x[j] > w->hi[j]) return PST_E_RANGE;
    }
    return PST_OK;
}

/* A trial the model cannot take (torque not reached, or a larger wrap sphere
 * swallowing an attachment, or a sphere outside the diameter range) is a
 * rejected step, not an error. */
static int trial_rejected(const pst_hip_model *lay, int rc)
{
    return rc == PST_E_UNREACHED || rc == PST_E_PRELOADED ||
           ((rc == PST_E_INSIDE || rc == PST_E_RANGE) && lay->effect == PST_EFFECT_WRAP_RADIUS) ||
           (rc == PST_E_RANGE && lay->effect == PST_EFFECT_PUBOFEMORAL); /* a pre-strain bound */
}

/* What a padded fit pays whatever it needs: every trial and Jacobian the
 * observation slots max(n, PST_METRIC_COUNT), the trials' fallbacks (local
 * and cold point solves) out of a budget of torque evaluations (NULL: no
 * limit, the diagnosis's fits). */
typedef struct calib_schedule {
    unsigned slots;
    int *budget;
} calib_schedule;

/* How many of the first points slot i starts a repeat of: the padding
 * slots i..slots-1 repeat the n points from the first, n at a time. */
static unsigned pad_points(const calib_schedule *sch, unsigned i, unsigned n)
{
    return sch->slots - i < n ? sch->slots - i : n;
}

/* The residuals at w->xt into w->trial_angle: warm-started from x (the
 * Jacobian's prediction, then Newton), cold (scan and refinement) where the
 * warm start cannot be used (pst_model_solve_warm). */
static int trial(const pst_hip_model *lay, const pst_observation *obs, unsigned n, calib_schedule *sch,
                 pst_calibrate_work *w, int *ok)
{
    int rc = pst_model_solve_warm(lay, w->x, w->xt, obs, n, sch->slots, sch->budget, w, w->trial_angle, ok);
    if (rc == PST_E_UNSUPPORTED) rc = pst_model_solve_at(lay, w->xt, obs, n, w, w->trial_angle, ok, NULL);
    return rc;
}

/* The Jacobian at w->x into w->jac, statuses reset (rejected trials
 * overwrote them); rows n..slots-1 repeat the first points, discarded. */
static int calib_jacobian(const pst_hip_model *lay, const pst_observation *obs, unsigned n, calib_schedule *sch,
                    pst_calibrate_work *w)
{
    pst_model_scratch sc;
    unsigned i, m;
    int rc;
    pst_model_scratch_of(w, &sc);
    for (i = 0; i < n; i++) w->status[i] = PST_OK;
    rc = pst_model_jacobian(lay, w->x, obs, n, w->angle, w->status, &sc, w->jac);
    for (i = n; rc == PST_OK && i < sch->slots; i += m) { /* bound: slots <= PST_CALIB_MAX_OBS rows */
        m = pad_points(sch, i, n);
        rc = pst_model_jacobian(lay, w->x, obs, m, w->angle, w->status, &sc, &w->jac[i * NP]);
    }
    return rc;
}

/* The cold solve at x into angles (pst_model_solve_at); slots n..slots-1
 * repeat the first points, results discarded. */
static int calib_cold(const pst_hip_model *lay, const pst_observation *obs, unsigned n, calib_schedule *sch,
                pst_calibrate_work *w, pst_real *angles, int *ok, unsigned *bad)
{
    unsigned i, m;
    int rc = pst_model_solve_at(lay, w->x, obs, n, w, angles, ok, bad), pad_ok;
    for (i = n; rc == PST_OK && i < sch->slots; i += m) { /* bound: slots <= PST_CALIB_MAX_OBS */
        m = pad_points(sch, i, n);
        rc = pst_model_solve_at(lay, w->x, obs, m, w, w->trial_angle, &pad_ok, NULL);
    }
    return rc;
}

/* The end of a fit at w->x: the fixed schedule's padding (the Jacobians and
 * trials the fit did not use, at the final point, results discarded), then
 * the final angles by the cold solver (what pst_laxity_curve returns) and
 * their cost. */
static int finish(const pst_hip_model *lay, const pst_observation *obs, unsigned n, calib_schedule *sch,
                  int jacobians, int trials, pst_calibrate_work *w, pst_real *cost, unsigned *bad)
{
    unsigned i;
    int rc, k, ok;
    for (k = 0; k < jacobians; k++) /* bound: max_iter */
        if ((rc = calib_jacobian(lay, obs, n, sch, w)) != PST_OK) return rc;
    for (i = 0; i < NP; i++) w->xt[i] = w->x[i];
    for (k = 0; k < trials; k++) /* bound: max_evals */
        if ((rc = trial(lay, obs, n, sch, w, &ok)) != PST_OK && !trial_rejected(lay, rc)) return rc;
    if ((rc = calib_cold(lay, obs, n, sch, w, w->angle, &ok, bad)) != PST_OK) return rc;
    *cost = pst_model_residuals(obs, n, w->angle, w->resid);
    return PST_OK;
}

/* The fit from w->x: the solver's requests answered by the hip model, at most
 * max_iter Jacobians and max_evals - 1 trials; when padded, every call pays
 * exactly that (the fixed schedule of pst_calibrate.h), on max(n,
 * PST_METRIC_COUNT) observation slots, with at most PST_CALIB_FALLBACK_EVALS
 * torque evaluations of the trials' fallbacks. On return w->x, w->angle (the
 * cold solver's) and w->resid are at the final point, *cost its cost. */
PST_NOINLINE static int fit(const pst_hip_model *lay, const pst_observation *obs, unsigned n, int max_iter,
               int max_evals, int padded, pst_calibrate_work *w, pst_calibrate_result *out,
               pst_real *cost, unsigned *bad)
{
    pst_lm s;
    calib_schedule sch;
    unsigned i;
    int rc, ok, req, k, jacobians = 0, budget = PST_CALIB_FALLBACK_EVALS;
    sch.slots = padded && n < PST_METRIC_COUNT ? PST_METRIC_COUNT : n;
    sch.budget = padded ? &budget : NULL;
    s.np = lay->np;
    s.ld = NP;
    s.n = n;
    s.max_iter = max_iter;
    s.max_tries = PST_CALIB_MAX_TRIES;
    s.max_evals = max_evals;
    s.rel_drop = PST_CALIB_REL_DROP;
    s.lo = w->lo;
    s.hi = w->hi;
    s.scale = w->scale;
    s.x = w->x;
    s.xt = w->xt;
    s.r = w->resid;
    s.jac = w->jac;
    s.a = w->a;
    s.g = w->g;
    s.m = w->m;
    s.step = w->step;
    if ((rc = calib_cold(lay, obs, n, &sch, w, w->angle, &ok, bad)) != PST_OK) return rc;
    *cost = pst_model_residuals(obs, n, w->angle, w->resid);
    out->start_rmse_deg = PST_M(sqrt)(*cost / (pst_real)n);
    req = pst_lm_start(&s, *cost);
    for (k = 0; req != PST_LM_DONE && k < LM_REQUESTS; k++) { /* bound: see LM_REQUESTS */
        pst_real c = PST_R(0.0);
        ok = 0;
        if (req == PST_LM_JACOBIAN) {
            if ((rc = calib_jacobian(lay, obs, n, &sch, w)) != PST_OK) return rc;
            jacobians++;
        } else if (req == PST_LM_TRIAL) {
            rc = trial(lay, obs, n, &sch, w, &ok);
            if (rc != PST_OK && !trial_rejected(lay, rc)) return rc;
            if (ok) c = pst_model_residuals(obs, n, w->trial_angle, NULL);
        } else { /* PST_LM_ACCEPT: x is the trial point */
            for (i = 0; i < n; i++) w->angle[i] = w->trial_angle[i];
            c = pst_model_residuals(obs, n, w->angle, w->resid);
        }
        req = pst_lm_next(&s, ok, c);
    }
    out->evaluations = s.evaluations;
    out->iterations = s.iterations;
    out->converged = req == PST_LM_DONE && s.converged;
    return finish(lay, obs, n, &sch, padded ? max_iter - jacobians : 0, padded ? max_evals - s.evaluations : 0,
                  w, cost, bad);
}

/* Measurement noise: given, estimated from the residuals (floored), or assumed
 * when the data leave no degrees of freedom; and the 95 % interval factor. */
static void noise_model(const pst_calibrate_options *opt, unsigned n, int np, pst_real cost,
                        pst_calibrate_result *out)
{
    if (opt->noise_deg > PST_R(0.0)) {
        out->noise_deg = opt->noise_deg;
        out->noise_source = PST_CALIB_NOISE_GIVEN;
        out->interval_factor = PST_Z975;
    } else if ((int)n > np) {
        out->noise_deg = PST_M(sqrt)(cost / (pst_real)((int)n - np));
        out->noise_source = PST_CALIB_NOISE_ESTIMATED;
        if (out->noise_deg < PST_CALIB_NOISE_FLOOR_DEG) {
            out->noise_deg = PST_CALIB_NOISE_FLOOR_DEG;
            out->noise_source = PST_CALIB_NOISE_FLOORED;
        }
        out->interval_factor = pst_t975((int)n - np);
    } else {
        out->noise_deg = PST_CALIB_DEFAULT_NOISE_DEG;
        out->noise_source = PST_CALIB_NOISE_ASSUMED;
        out->interval_factor = PST_Z975;
    }
}

/* Standard errors, determinacy and correlations of the fitted slots from
 * w->cov, in the result's fixed order; the effect in its own fields. */
static void parameter_errors(const pst_hip_model *lay, const pst_calibrate_work *w,
                             pst_calibrate_result *out)
{
    int j, k, np = lay->np;
    for (j = 0; j < NR; j++) {
        for (k = 0; k < NR; k++) out->correlation[j * NR + k] = PST_R(0.0);
        out->std_error[j] = PST_R(0.0);
        out->determined[j] = PST_CALIB_FIXED;
    }
    out->effect_determined = PST_CALIB_FIXED;
    for (j = 0; j < np; j++) {
        int rj = pst_model_result_index(lay, j);
        pst_real se = PST_M(sqrt)(w->cov[j * NP + j]) * pst_model_scale(lay, j);
        int det = w->cov[j * NP + j] <= PST_R(1.0) ? PST_CALIB_DETERMINED : PST_CALIB_UNDETERMINED;
        if (rj >= NR) { /* the effect: its own fields */
            out->effect_value = w->x[j];
            out->effect_std_error = se;
            out->effect_determined = det;
            continue;
        }
        out->std_error[rj] = se;
        out->determined[rj] = det;
        for (k = 0; k < np; k++)
            if (pst_model_result_index(lay, k) < NR)
                out->correlation[rj * NR + pst_model_result_index(lay, k)] =
                    w->cov[j * NP + k] / PST_M(sqrt)(w->cov[j * NP + j] * w->cov[k * NP + k]);
    }
}

/* The fit's uncertainty at the final point (every observation is reached there). */
static int uncertainty(const pst_hip_model *lay, const pst_observation *obs, unsigned n,
                       const pst_calibrate_options *opt, pst_real cost, pst_calibrate_work *w,
                       pst_calibrate_result *out)
{
    pst_model_scratch sc;
    unsigned i;
    int rc, np = lay->np;
    for (i = 0; i < n; i++) w->status[i] = PST_OK;
    pst_model_scratch_of(w, &sc);
    rc = pst_model_jacobian(lay, w->x, obs, n, w->angle, w->status, &sc, w->jac);
    if (rc != PST_OK) return rc;
    pst_normal_equations(w->jac, w->resid, n, np, NP, w->a, w->g);
    out->rmse_deg = PST_M(sqrt)(cost / (pst_real)n);
    noise_model(opt, n, np, cost, out);
    pst_floored_covariance(w->a, np, NP, out->noise_deg, PST_CALIB_NULL_SD, w->m, w->v, w->eig,
                           w->cov, &out->rank, &out->condition);
    parameter_errors(lay, w, out);
    for (i = 0; i < n; i++) {
        out->fitted_deg[i] = w->angle[i];
        out->fitted_band_deg[i] =
            out->interval_factor * PST_M(sqrt)(pst_quad_form(w->cov, np, NP, &w->jac[i * NP]));
    }
    for (; i < PST_CALIB_MAX_OBS; i++) out->fitted_deg[i] = out->fitted_band_deg[i] = PST_R(0.0);
    return PST_OK;
}

/* Nothing non-finite leaves pst_calibrate with status OK. */
static int result_finite(const pst_calibrate_result *out)
{
    int j;
    for (j = 0; j < NR * NR; j++)
        if (!pst_is_finite(out->correlation[j])) return 0;
    for (j = 0; j < NR; j++)
        if (!pst_is_finite(out->std_error[j])) return 0;
    return pst_is_finite(out->rmse_deg) && pst_is_finite(out->condition) &&
           pst_is_finite(out->effect_value) && pst_is_finite(out->effect_std_error) &&
           pst_is_finite(out->next.gain);
}

/* 1 when an output (work, result, bad_obs) overlaps an input or another output */
static int calib_overlaps(const pst_geometry *g, const pst_capsule_params *start,
                          const pst_observation *obs, unsigned n, const pst_calibrate_options *opt,
                          const pst_calibrate_work *w, const pst_calibrate_result *res,
                          const unsigned *bad_obs)
{
    const void *p[7];
    size_t len[7];
    p[0] = w;
    len[0] = sizeof *w;
    p[1] = res;
    len[1] = sizeof *res;
    p[2] = bad_obs;
    len[2] = sizeof *bad_obs;
    p[3] = g;
    len[3] = sizeof *g;
    p[4] = start;
    len[4] = sizeof *start;
    p[5] = obs;
    len[5] = (n <= PST_CALIB_MAX_OBS ? n : 0u) * sizeof *obs;
    p[6] = opt;
    len[6] = sizeof *opt;
    return pst_overlaps_any(p, len, 3, 7);
}

int pst_calibrate_run(const pst_geometry *geometry, const pst_capsule_params *start,
                      const pst_observation *obs, unsigned n, const pst_calibrate_options *opt,
                      pst_calibrate_work *w, pst_calibrate_result *res, unsigned *bad_obs, int padded)
{
    pst_calibrate_options defaults;
    pst_calibrate_result *out;
    pst_capsule_params pf;
    pst_geometry gf;
    pst_real cost;
    int rc, max_iter, max_evals = padded ? PST_CALIB_FIXED_EVALS : PST_CALIB_MAX_EVALS;
    pst_hip_model lay;
    memset(&pf, 0, sizeof pf); /* padding too: it is copied into the result */
    if (geometry == NULL || start == NULL || obs == NULL || w == NULL || res == NULL)
        return PST_E_NULL;
    if (calib_overlaps(geometry, start, obs, n, opt, w, res, bad_obs)) return PST_E_ARG;
    if (opt == NULL) {
        memset(&defaults, 0, sizeof defaults);
        opt = &defaults;
    }
    if ((rc = check_request(start, obs, n, opt, bad_obs)) != PST_OK) return rc;
    out = &w->staged;
    memset(out, 0, sizeof *out); /* padding too: results compare with memcmp */
    if ((rc = setup(&lay, geometry, start, opt, w)) != PST_OK) return rc;
    PST_ASSERT(lay.np >= 2 * PST_SECTORS && lay.np <= PST_CALIB_FIT_MAX);
    PST_ASSERT(n >= 1u && n <= PST_CALIB_MAX_OBS); /* check_request */
    max_iter = opt->max_iterations > 0 ? opt->max_iterations
                                       : (padded ? PST_CALIB_FIXED_ITER : PST_CALIB_MAX_ITER);
    rc = fit(&lay, obs, n, max_iter, max_evals, padded, w, out, &cost, bad_obs);
    if (rc != PST_OK) return rc;
    if ((rc = uncertainty(&lay, obs, n, opt, cost, w, out)) != PST_OK) return rc;
    pst_model_at(&lay, w->x, &pf, &gf, &out->effects);
    out->params = pf;
    out->n_params = lay.np;
    out->n_obs = (int)n;
    out->effect = lay.effect != PST_EFFECT_NONE ? lay.effect
                                                : (lay.twist_slot >= 0 ? PST_EFFECT_TWIST
                                                                       : PST_EFFECT_NONE);
    rc = pst_calib_advise(&lay, w->x, out->noise_deg, out->interval_factor, w, out);
    if (rc != PST_OK) return rc;
    if (!result_finite(out)) return PST_E_NUMERIC;
    memcpy(res, out, sizeof *out);
    return PST_OK;
}

int pst_calibrate(const pst_geometry *geometry, const pst_capsule_params *start,
                  const pst_observation *obs, unsigned n, const pst_calibrate_options *opt,
                  pst_calibrate_work *w, pst_calibrate_result *res, unsigned *bad_obs)
{
    return pst_calibrate_run(geometry, start, obs, n, opt, w, res, bad_obs, 1);
}

int pst_laxity_sensitivity(const pst_capsule_params *params, const pst_geometry *geometry,
                           int side, int with_twist, const pst_observation *point,
                           pst_capsule *scratch, pst_real *angle_deg, pst_real grad[NR])
{
    pst_real ang, tp, tm, jac[NP], x[NP], jdth, jtheta;
    int st, rc, j, jlive;
    pst_hip_model l;
    pst_model_scratch sc;
    const void *p[6];
    size_t len[6];
    if (params == NULL || geometry == NULL || point == NULL || scratch == NULL ||
        angle_deg == NULL || grad == NULL)
        return PST_E_NULL;
    p[0] = scratch;
    len[0] = sizeof *scratch;
    p[1] = angle_deg;
    len[1] = sizeof *angle_deg;
    p[2] = grad;
    len[2] = NR * sizeof *grad;
    p[3] = params;
    len[3] = sizeof *params;
    p[4] = geometry;
    len[4] = sizeof *geometry;
    p[5] = point;
    len[5] = sizeof *point;
    if (pst_overlaps_any(p, len, 3, 6)) return PST_E_ARG;
    if ((rc = pst_model_check_obs(point)) != PST_OK) return rc;
    if ((rc = pst_capsule_init(scratch, params, geometry, (pst_side)side)) != PST_OK) return rc;
    if ((rc = pst_model_solve_points(scratch, NULL, point, 1, &ang, &st)) != PST_OK) return rc;
    if (st != PST_OK) return st;
    pst_model_init(&l, with_twist != 0, params, geometry, side);
    pst_model_params_to_x(&l, params, x);
    sc.capsule = scratch;
    sc.tplus = &tp;
    sc.tminus = &tm;
    sc.dth = &jdth;
    sc.theta = &jtheta;
    sc.live = &jlive;
    if ((rc = pst_model_jacobian(&l, x, point, 1, &ang, &st, &sc, jac)) != PST_OK) return rc;
    /* the torque must rise through the solution for the derivative to exist */
    if (jlive != PST_OK) return PST_E_NUMERIC;
    for (j = 0; j < NR; j++) grad[j] = PST_R(0.0);
    for (j = 0; j < l.np; j++) grad[pst_model_result_index(&l, j)] = jac[j] / pst_model_scale(&l, j);
    *angle_deg = ang;
    return PST_OK;
}
