/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_calibrate.c - Chapter 6's sequential ligament calibration as bounded
 * least squares on the core's Levenberg-Marquardt: per step the structures'
 * stiffness multipliers and pre-strain shifts, the rows the step sees, the
 * Jacobian of the equilibrium responses by the implicit function theorem
 * (knee_model.c; forward differences for the effect step), then the
 * uncertainty (pst_knee_calibrate.h). */
#include <string.h>

#include "infer/knee_model.h"

#define NP PST_KNEE_CALIB_PARAMS
#define LM_REQUESTS (2 * PST_KNEE_CALIB_MAX_ITER + PST_KNEE_CALIB_MAX_EVALS)
#define REL_DROP PST_R(1e-4)

/* Forward-difference step in prior SDs: float's solver balances to 0.1 N,
 * so its responses carry ~1e-3 of noise and need a longer step. */
#ifndef FD_STEP
#if defined(PST_REAL_FLOAT)
#define FD_STEP PST_R(0.05)
#else
#define FD_STEP PST_R(1e-4)
#endif
#endif

/* The structures of each step (Chapter 6), and the rows each step sees. */
#define STEP_STRUCTURES 6 /* most structures of one step (step 1) */
static const int step_structures[PST_KNEE_CALIB_STEPS][STEP_STRUCTURES] = {
    {PST_KNEE_ALS, PST_KNEE_LCL, PST_KNEE_PFL, PST_KNEE_MCL_SUPERFICIAL, PST_KNEE_MCL_DEEP, PST_KNEE_POL},
    {PST_KNEE_PCAP, -1, -1, -1, -1, -1},
    {PST_KNEE_PCL_AL, PST_KNEE_PCL_PM, -1, -1, -1, -1}};

#define EFFECT_STEP PST_KNEE_CALIB_STEPS /* the effect's step (pst_knee_calibrate_fx) */

/* The step whose rows o is of (0 VV, 1 AP resected, 2 AP intact): its residual weight's index. */
static int row_kind(const pst_knee_observation *o)
{
    if (o->protocol == PST_KNEE_PROTOCOL_VV) return 0;
    return o->pcl_resected ? 1 : 2;
}

static pst_real row_weight(const pst_knee_calib_work *w, const pst_knee_observation *o)
{
    return w->weight[row_kind(o)];
}

static int step_row(int step, const pst_knee_observation *o)
{
    if (step == EFFECT_STEP) return 1;
    return row_kind(o) == step;
}

/* x (2 per structure of the step) onto w->logk, w->shift. */
static void set_params(pst_knee_calib_work *w, int np, const pst_real *x)
{
    int p;
    if (w->effect_step) {
        if (pst_knee_effects_set(&w->fx, w->fit_effect, x[0]) != PST_OK) PST_ASSERT(0); /* the id was checked */
        return;
    }
    for (p = 0; p < np / w->per; p++) {
        int s = w->structure[p], k;
        w->logk[s] = x[w->per * p];
        w->shift[s] = x[w->per * p + 1];
        for (k = 0; k < w->per - 2; k++) w->offset[s][k] = x[w->per * p + 2 + k];
    }
}

/* The fit's value (se 0) or standard error (se 1) of structure s's
 * parameter k (0 ln k, 1 shift, 2..4 offset) in r. */
static pst_real *result_at(pst_knee_calib_result *r, int se, int s, int k)
{
    if (k >= 2) return se ? &r->se_offset[s][k - 2] : &r->offset[s][k - 2];
    return k == 0 ? (se ? &r->se_log_stiffness[s] : &r->log_stiffness[s]) : (se ? &r->se_prestrain[s] : &r->prestrain[s]);
}

/* The cost over the step's rows of responses resp (resid: model - measured
 * per used row, compacted; may be NULL). */
static pst_real residuals(const pst_knee_calib_work *w, const pst_knee_observation *obs, unsigned n,
                          const pst_real *resp, pst_real *resid)
{
    unsigned i, k = 0;
    pst_real ss = PST_R(0.0);
    for (i = 0; i < n; i++)
        if (w->rows[i]) {
            pst_real d = (resp[i] - obs[i].response) * row_weight(w, &obs[i]);
            if (resid != NULL) resid[k] = d;
            k++;
            ss += d * d;
        }
    return ss;
}

/* The prior's residuals of x after the k rows' (resid may be NULL) and their sum of squares. */
static pst_real prior_residuals(const pst_knee_calib_work *w, int np, const pst_real *x, unsigned k,
                                pst_real *resid)
{
    pst_real ss = PST_R(0.0);
    int j;
    for (j = 0; j < np; j++) { /* the nominal is x = 0 */
        pst_real d = w->prior_weight * x[j] / w->scale[j];
        if (resid != NULL) resid[k + (unsigned)j] = d;
        ss += d * d;
    }
    return ss;
}

/* Responses at x (into resp) and the cost: the rows' and the prior's. */
static int cost_at(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n, int np,
                   const pst_real *x, pst_real *resp, pst_real *resid, pst_real *cost, unsigned *bad)
{
    int rc;
    set_params(w, np, x);
    if ((rc = pst_knee_model_responses(w, side, obs, n, w->rows, resp, bad)) != PST_OK) return rc;
    *cost = residuals(w, obs, n, resp, resid) + prior_residuals(w, np, x, w->step_rows, resid);
    return PST_OK;
}

/* The prior's rows of the Jacobian after its k rows: sigma_p on the diagonal. */
static void prior_jacobian(pst_knee_calib_work *w, int np, unsigned k)
{
    int i, j;
    for (i = 0; i < np; i++)
        for (j = 0; j < np; j++) w->jac[(k + (unsigned)i) * NP + (unsigned)j] = i == j ? w->prior_weight : PST_R(0.0);
}

/* The structures' Jacobian at w->x by the implicit function theorem at each
 * row's balance (knee_model.c; at_x: the warm poses are those balances, else
 * one solve per row), scaled (d r / d x_j * scale_j), the used rows compacted
 * in place (row k <= row i), then the prior's rows. */
static int ift_jacobian(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n, int np,
                        int at_x)
{
    unsigned i, k = 0;
    int j, rc;
    set_params(w, np, w->x);
    rc = pst_knee_model_sensitivities(w, side, obs, n, w->rows, np, w->trial, w->jac, at_x, NULL);
    if (rc != PST_OK) return rc;
    for (i = 0; i < n; i++) /* bound: n */
        if (w->rows[i]) {
            for (j = 0; j < np; j++)
                w->jac[k * NP + (unsigned)j] = w->jac[i * NP + (unsigned)j] * w->scale[j] * row_weight(w, &obs[i]);
            k++;
        }
    prior_jacobian(w, np, k);
    return PST_OK;
}

/* The Jacobian at w->x, scaled, with the prior's rows: by the implicit
 * function theorem for the structures; for the effect step (or where that
 * fails: a singular balance), forward differences, where a column the model
 * cannot take either way is zero in the rows (the covariance then keeps the
 * prior). */
static int jacobian(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n, int np,
                    int *at_x)
{
    pst_real c;
    int j, dir;
    if (!w->effect_step) {
        int rc = ift_jacobian(w, side, obs, n, np, *at_x);
        if (rc != PST_E_NUMERIC) return rc;
    }
    *at_x = 0; /* the differences leave the warm poses elsewhere */
    for (j = 0; j < np; j++) { /* bound: NP */
        unsigned i, k = 0;
        pst_real h = FD_STEP * w->scale[j];
        int rc = PST_E_UNREACHED;
        for (i = 0; i < (unsigned)np; i++) w->xt[i] = w->x[i];
        for (dir = 0; dir < 2 && rc != PST_OK; dir++) { /* inward first, then the other way */
            pst_real hs = (w->x[j] + h > w->hi[j]) != (dir == 1) ? -h : h;
            w->xt[j] = w->x[j] + hs;
            rc = cost_at(w, side, obs, n, np, w->xt, w->trial, NULL, &c, NULL);
            if (rc != PST_OK && rc != PST_E_UNREACHED && rc != PST_E_RANGE) return rc;
            if (rc == PST_OK) h = hs;
        }
        for (i = 0; i < n; i++)
            if (w->rows[i]) {
                w->jac[k * NP + (unsigned)j] =
                    rc == PST_OK ? (w->trial[i] - w->resp[i]) / h * w->scale[j] * row_weight(w, &obs[i])
                                 : PST_R(0.0);
                k++;
            }
        if (j == np - 1) prior_jacobian(w, np, k);
    }
    set_params(w, np, w->x);
    return PST_OK;
}

static void lm_setup(pst_knee_calib_work *w, int np, unsigned rows, pst_lm *s)
{
    s->np = np;
    s->ld = NP;
    s->n = rows + (unsigned)np;
    s->max_iter = PST_KNEE_CALIB_MAX_ITER;
    s->max_tries = PST_KNEE_CALIB_MAX_TRIES;
    s->max_evals = PST_KNEE_CALIB_MAX_EVALS;
    s->rel_drop = REL_DROP;
    s->lo = w->lo;
    s->hi = w->hi;
    s->scale = w->scale;
    s->x = w->x;
    s->xt = w->xt;
    s->r = w->resid;
    s->jac = w->jac;
    s->a = w->a;
    s->g = w->g;
    s->m = w->m;
    s->step = w->step;
}

/* Whether the Gauss-Newton model at w->x (w->jac, w->resid: rows and prior)
 * predicts a decrease g^T A^-1 g of at most REL_DROP * cost: then no trial
 * step can pass the LM's own test, and the fit stops there instead of
 * spending its trials. (A parameter on its bound with the descent pointing
 * out only makes the prediction larger: the LM then runs, holding it.)
 * Scratch: w->a, w->g (the LM forms them again), w->m, w->step. */
static int gn_stationary(pst_knee_calib_work *w, int np, unsigned n_res, pst_real cost)
{
    int i;
    pst_real drop = PST_R(0.0);
    pst_normal_equations(w->jac, w->resid, n_res, np, NP, w->a, w->g);
    memcpy(w->m, w->a, sizeof w->m);
    if (pst_cholesky_solve(w->m, np, NP, w->g, w->step) != 0) return 0;
    for (i = 0; i < np; i++) drop += w->g[i] * w->step[i];
    return drop <= REL_DROP * cost;
}

/* The step's fit from w->x; on return w->x, w->resp, w->resid at the end.
 * *at_x: whether the warm poses are the balances at w->x (in and out). */
static int knee_fit(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n, int np,
               unsigned rows, pst_knee_calib_step *st, pst_real *cost, int *at_x)
{
    pst_lm s;
    int req, k, rc;
    lm_setup(w, np, rows, &s);
    req = pst_lm_start(&s, *cost);
    for (k = 0; req != PST_LM_DONE && k < LM_REQUESTS; k++) { /* bound: LM_REQUESTS */
        pst_real c = PST_R(0.0);
        int ok = 0;
        if (req == PST_LM_JACOBIAN) {
            if ((rc = jacobian(w, side, obs, n, np, at_x)) != PST_OK) return rc;
            if (gn_stationary(w, np, rows + (unsigned)np, s.cost)) {
                s.converged = 1;
                req = PST_LM_DONE;
                break;
            }
        } else if (req == PST_LM_TRIAL) {
            rc = cost_at(w, side, obs, n, np, w->xt, w->trial, NULL, &c, NULL);
            if (rc != PST_OK && rc != PST_E_UNREACHED && rc != PST_E_RANGE) return rc;
            ok = rc == PST_OK;
            *at_x = 0; /* until accepted */
        } else { /* ACCEPT: x is the trial point, whose responses are in w->trial */
            *at_x = 1;
            memcpy(w->resp, w->trial, n * sizeof w->resp[0]);
            c = residuals(w, obs, n, w->resp, w->resid) + prior_residuals(w, np, w->x, rows, w->resid);
        }
        req = pst_lm_next(&s, ok, c);
    }
    *cost = s.cost;
    st->iterations = s.iterations;
    st->evaluations = s.evaluations;
    st->converged = req == PST_LM_DONE && s.converged;
    return PST_OK;
}

/* sigma of the step: given, estimated (floored), or assumed when n <= p. */
static void step_noise(const pst_knee_calib_options *opt, int step, unsigned rows, int np, pst_real cost,
                       pst_knee_calib_step *st)
{
    pst_real given = step == 0 ? opt->noise_vv_deg : opt->noise_ap_mm;
    if (given > PST_R(0.0)) {
        st->noise = given;
        st->noise_source = PST_KNEE_NOISE_GIVEN;
    } else if ((int)rows > np) {
        st->noise = PST_M(sqrt)(cost / (pst_real)((int)rows - np));
        st->noise_source = PST_KNEE_NOISE_ESTIMATED;
        if (st->noise < PST_KNEE_CALIB_NOISE_FLOOR) {
            st->noise = PST_KNEE_CALIB_NOISE_FLOOR;
            st->noise_source = PST_KNEE_NOISE_FLOORED;
        }
    } else {
        st->noise = step == 0 ? PST_KNEE_CALIB_NOISE_VV_DEG : PST_KNEE_CALIB_NOISE_AP_MM;
        st->noise_source = PST_KNEE_NOISE_ASSUMED;
    }
}

/* Standard errors (the rows' noise sigma), determined and at-bound flags of
 * the fitted parameters w->x. */
static void step_errors(pst_knee_calib_work *w, pst_real sigma, int np, unsigned rows, pst_knee_calib_result *out)
{
    int p, rank, k;
    pst_real cond;
    pst_normal_equations(w->jac, w->resid, rows, np, NP, w->a, w->g);
    pst_floored_covariance(w->a, np, NP, sigma, PST_R(1.0), w->m, w->v, w->eig, w->cov, &rank, &cond);
    for (p = 0; p < np / w->per; p++) {
        int s = w->structure[p];
        for (k = 0; k < w->per; k++) { /* at a bound the local covariance says nothing: not determined */
            int j = w->per * p + k;
            pst_real x = w->x[j], tol = PST_LM_BOUND_TOL * w->scale[j];
            pst_real se = PST_M(sqrt)(w->cov[j * NP + j]) * w->scale[j];
            *result_at(out, 0, s, k) = x;
            *result_at(out, 1, s, k) = se;
            out->at_bound[s][k] = x <= w->lo[j] + tol || x >= w->hi[j] - tol;
            out->determined[s][k] = !out->at_bound[s][k] && se < PST_R(0.5) * w->scale[j];
        }
    }
}

/* The parameters of step: structures present in the knee, their box and scale. */
static int effect_params(pst_knee_calib_work *w)
{
    static const pst_real box[PST_KNEE_EFFECT_COUNT] = {PST_R(0.0), PST_KNEE_EFFECT_SLOPE_MAX,
                                                        PST_KNEE_EFFECT_JOINT_LINE_MAX,
                                                        PST_KNEE_EFFECT_PCL_FLEXION_MAX,
                                                        PST_KNEE_EFFECT_VV_OFFSET_MAX};
    static const pst_real sd[PST_KNEE_EFFECT_COUNT] = {PST_R(1.0), PST_KNEE_CALIB_PRIOR_SD_SLOPE,
                                                       PST_KNEE_CALIB_PRIOR_SD_JOINT_LINE,
                                                       PST_KNEE_CALIB_PRIOR_SD_PCL_FLEXION,
                                                       PST_KNEE_CALIB_PRIOR_SD_VV_OFFSET};
    int e = w->fit_effect;
    if (e <= PST_KNEE_EFFECT_NONE || e >= PST_KNEE_EFFECT_COUNT) return 0;
    if (pst_knee_effects_get(&w->fx, e, &w->x[0]) != PST_OK) return 0;
    w->lo[0] = -box[e];
    w->hi[0] = box[e];
    w->scale[0] = sd[e];
    return 1;
}

/* The box and scale of parameter j of a structure's w->per. */
static void param_box(pst_knee_calib_work *w, int j)
{
    static const pst_real box[3] = {PST_KNEE_CALIB_LOGK_MAX, PST_KNEE_CALIB_SHIFT_MAX, PST_KNEE_CALIB_OFFSET_MAX};
    static const pst_real sd[3] = {PST_KNEE_CALIB_PRIOR_SD_LOGK, PST_KNEE_CALIB_PRIOR_SD_SHIFT,
                                   PST_KNEE_CALIB_PRIOR_SD_OFFSET};
    int k = j % w->per < 2 ? j % w->per : 2;
    w->lo[j] = -box[k]; /* ln 1/4 = -ln 4 */
    w->hi[j] = box[k];
    w->scale[j] = sd[k];
}

/* The parameters of step's structures present in the knee after the np
 * already set: their box and scale; the new count. */
static int add_step_params(pst_knee_calib_work *w, int step, int np)
{
    int p, k;
    unsigned i;
    for (p = 0; p < STEP_STRUCTURES; p++) {
        int s = step_structures[step][p], present = 0;
        if (s < 0) break;
        for (i = 0; i < w->n_bundles; i++) present |= w->bundle[i].structure == s;
        if (!present) continue;
        w->structure[np / w->per] = s;
        for (k = 0; k < w->per; k++) {
            w->x[np + k] = k == 0 ? w->logk[s] : k == 1 ? w->shift[s] : w->offset[s][k - 2];
            param_box(w, np + k);
        }
        np += w->per;
    }
    return np;
}

static int step_params(pst_knee_calib_work *w, int step)
{
    if (step == EFFECT_STEP) return effect_params(w);
    return add_step_params(w, step, 0);
}

/* The prior weight sigma_p of a step (header comment): the given noise, else assumed. */
static pst_real step_prior_weight(const pst_knee_calib_options *opt, int step)
{
    pst_real given = step == 0 ? opt->noise_vv_deg : opt->noise_ap_mm;
    if (given > PST_R(0.0)) return given;
    return step == 0 ? PST_KNEE_CALIB_NOISE_VV_DEG : PST_KNEE_CALIB_NOISE_AP_MM;
}

/* One step: its rows, the fit, the uncertainty. A step without rows or
 * parameters leaves its structures as they are. */
static int run_step(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n,
                    const pst_knee_calib_options *opt, int step, int first, pst_knee_calib_result *out,
                    unsigned *bad)
{
    pst_knee_calib_step *st = &out->step[step];
    unsigned i, rows = 0;
    pst_real cost;
    int np = step_params(w, step), rc, at_x = 1;
    for (i = 0; i < n; i++) rows += (unsigned)(w->rows[i] = step_row(step, &obs[i]));
    if (rows == 0 || np == 0) return PST_OK;
    st->n_obs = (int)rows;
    st->n_params = np;
    w->step_rows = rows;
    w->prior_weight = step_prior_weight(opt, step);
    rc = cost_at(w, side, obs, n, np, w->x, w->resp, w->resid, &cost, bad);
    if (rc != PST_OK) return rc;
    if (first) { /* the start's RMSE; then phase 1, from the start only: the pre-strain shifts alone (the other boxes
                  * closed at the start; later sweeps start from fitted values, which those boxes would throw away) */
        int j;
        pst_knee_calib_step st1;
        st->start_rmse = PST_M(sqrt)(residuals(w, obs, n, w->resp, NULL) / (pst_real)rows);
        st1 = *st;
        for (j = 0; j < np; j++)
            if (j % w->per != 1) w->lo[j] = w->hi[j] = PST_R(0.0);
        if ((rc = knee_fit(w, side, obs, n, np, rows, &st1, &cost, &at_x)) != PST_OK) return rc;
        for (j = 0; j < np; j++) param_box(w, j);
    }
    if ((rc = knee_fit(w, side, obs, n, np, rows, st, &cost, &at_x)) != PST_OK) return rc;
    if ((rc = jacobian(w, side, obs, n, np, &at_x)) != PST_OK) return rc;
    cost = residuals(w, obs, n, w->resp, w->resid); /* the rows alone from here on */
    st->rmse = PST_M(sqrt)(cost / (pst_real)rows);
    step_noise(opt, step, rows, np, cost, st);
    for (i = 0; i < (unsigned)(np / w->per); i++) out->fitted[w->structure[i]] = step + 1;
    step_errors(w, st->noise, np, rows, out);
    return PST_OK;
}

/* The joint fit (header comment) after the sweeps: every fitted step's
 * structures on all those steps' rows, each step's residuals over its sigma_p
 * (prior weight 1), from the sequential estimate; when the LM lowered the
 * cost (always with the offsets, which only this fit fits, even for one
 * step), the joint standard errors and each step's rmse at the estimate.
 * A joint cost above twice its expectation (rows + parameters when sigma_p
 * is the noise; 6 SD of that chi-square at the 66-row protocol) says the
 * sweeps led into another basin, which the LM leaves no more (one noise-free
 * knee of 100 stopped at 0.105 mm there, docs/knee-calibration.md): the
 * joint fit runs again from the nominal knee, kept when its cost is lower. */
static int run_joint(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n,
                     const pst_knee_calib_options *opt, pst_knee_calib_result *r, unsigned *bad)
{
    pst_knee_calib_step st;
    unsigned i, rows = 0;
    int k, np = 0, steps = 0, rc, at_x = 1;
    pst_real cost0, cost;
    w->per = opt->offsets ? PST_KNEE_CALIB_STRUCT_PARAMS : 2;
    for (k = 0; k < PST_KNEE_CALIB_STEPS; k++) {
        int on = r->step[k].n_obs > 0 && r->step[k].n_params > 0;
        w->weight[k] = PST_R(1.0) / step_prior_weight(opt, k);
        if (on) np = add_step_params(w, k, np);
        steps += on;
    }
    if (steps < 1 || (steps < 2 && w->per == 2)) return PST_OK; /* one step: its own fit is the joint one */
    for (i = 0; i < n; i++) {
        const pst_knee_calib_step *sk = &r->step[row_kind(&obs[i])];
        rows += (unsigned)(w->rows[i] = sk->n_obs > 0 && sk->n_params > 0);
    }
    w->step_rows = rows;
    w->prior_weight = PST_R(1.0);
    memset(&st, 0, sizeof st);
    rc = cost_at(w, side, obs, n, np, w->x, w->resp, w->resid, &cost0, bad);
    cost = cost0;
    if (rc == PST_OK) rc = knee_fit(w, side, obs, n, np, rows, &st, &cost, &at_x);
    if (rc == PST_OK && cost > PST_R(2.0) * (pst_real)(rows + (unsigned)np)) {
        pst_real c2;
        memcpy(w->x_keep, w->x, sizeof w->x_keep);
        memset(w->x, 0, sizeof w->x);
        rc = cost_at(w, side, obs, n, np, w->x, w->resp, w->resid, &c2, bad);
        at_x = 1;
        if (rc == PST_OK) rc = knee_fit(w, side, obs, n, np, rows, &st, &c2, &at_x);
        if (rc == PST_OK && c2 < cost) cost = c2;
        else if (rc == PST_OK) { /* the sweeps' basin stays: its responses and warm poses again */
            memcpy(w->x, w->x_keep, sizeof w->x_keep);
            rc = cost_at(w, side, obs, n, np, w->x, w->resp, w->resid, &c2, bad);
            at_x = 1;
        }
    }
    if (rc == PST_OK && (cost < cost0 || w->per > 2)) { /* the joint covariance: rows in units of their step's sigma */
        for (k = 0; k < PST_KNEE_CALIB_STEPS; k++)
            w->weight[k] = r->step[k].noise > PST_R(0.0) ? PST_R(1.0) / r->step[k].noise : PST_R(1.0);
        rc = jacobian(w, side, obs, n, np, &at_x);
        if (rc == PST_OK) {
            pst_real ss[PST_KNEE_CALIB_STEPS] = {PST_R(0.0), PST_R(0.0), PST_R(0.0)};
            step_errors(w, PST_R(1.0), np, rows, r);
            for (i = 0; i < n; i++)
                if (w->rows[i]) {
                    pst_real d = w->resp[i] - obs[i].response;
                    ss[row_kind(&obs[i])] += d * d;
                }
            for (k = 0; k < PST_KNEE_CALIB_STEPS; k++)
                if (r->step[k].n_obs > 0) r->step[k].rmse = PST_M(sqrt)(ss[k] / (pst_real)r->step[k].n_obs);
        }
    }
    set_params(w, np, w->x);
    for (k = 0; k < PST_KNEE_CALIB_STEPS; k++) w->weight[k] = PST_R(1.0);
    return rc;
}

/* The effect step: the fitted effect's one parameter on every row, the
 * residuals in units of the VV noise; its standard error into r->effect_se
 * (noise given, else estimated from the weighted rows). */
static int run_effect_step(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n,
                           const pst_knee_calib_options *opt, pst_knee_calib_result *r, unsigned *bad)
{
    pst_knee_calib_step st;
    pst_real cost = PST_R(0.0), s_vv = step_prior_weight(opt, 0), cond;
    unsigned i;
    int rc, rank, at_x = 1;
    if (effect_params(w) == 0) return PST_OK;
    w->weight[0] = PST_R(1.0);
    w->weight[1] = w->weight[2] = s_vv / step_prior_weight(opt, 1);
    for (i = 0; i < n; i++) w->rows[i] = 1;
    w->step_rows = n;
    w->prior_weight = s_vv;
    w->effect_step = 1;
    memset(&st, 0, sizeof st);
    rc = cost_at(w, side, obs, n, 1, w->x, w->resp, w->resid, &cost, bad);
    if (rc == PST_OK) rc = knee_fit(w, side, obs, n, 1, n, &st, &cost, &at_x);
    if (rc == PST_OK) rc = jacobian(w, side, obs, n, 1, &at_x);
    if (rc == PST_OK) {
        pst_real sigma;
        cost = residuals(w, obs, n, w->resp, w->resid);
        sigma = opt->noise_vv_deg > PST_R(0.0) || n < 2u ? s_vv : PST_M(sqrt)(cost / (pst_real)(n - 1u));
        if (sigma < PST_KNEE_CALIB_NOISE_FLOOR) sigma = PST_KNEE_CALIB_NOISE_FLOOR;
        pst_normal_equations(w->jac, w->resid, n, 1, NP, w->a, w->g);
        pst_floored_covariance(w->a, 1, NP, sigma, PST_R(1.0), w->m, w->v, w->eig, w->cov, &rank, &cond);
        r->effect_se = PST_M(sqrt)(w->cov[0]) * w->scale[0];
    }
    w->effect_step = 0;
    w->weight[0] = w->weight[1] = w->weight[2] = PST_R(1.0);
    return rc;
}

/* ---- the next measurement ------------------------------------------------ */

/* The step's covariance at the fit, again (each step overwrote w->cov). */
static int step_covariance(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n,
                           int step, pst_real sigma, int *np)
{
    unsigned i, rows = 0;
    int rank, rc, at_x = 1;
    pst_real cost, cond;
    *np = step_params(w, step);
    for (i = 0; i < n; i++) rows += (unsigned)(w->rows[i] = step_row(step, &obs[i]));
    w->step_rows = rows;
    w->warm_on = 1; /* the fit's rows: from their last balances, then no second solve */
    rc = cost_at(w, side, obs, n, *np, w->x, w->resp, w->resid, &cost, NULL);
    if (rc == PST_OK) rc = jacobian(w, side, obs, n, *np, &at_x);
    w->warm_on = 0;
    if (rc != PST_OK) return rc;
    pst_normal_equations(w->jac, w->resid, rows, *np, NP, w->a, w->g);
    pst_floored_covariance(w->a, *np, NP, sigma, PST_R(1.0), w->m, w->v, w->eig, w->cov, &rank, &cond);
    return PST_OK;
}

/* The candidate curve of step at flexion: 10 rows, loads 1..5 steps each way. */
static void candidate_curve(pst_knee_calib_work *w, int step, pst_real flexion)
{
    int i;
    for (i = 0; i < 10; i++) {
        pst_knee_observation *o = &w->curve[i];
        o->protocol = step == 0 ? PST_KNEE_PROTOCOL_VV : PST_KNEE_PROTOCOL_AP;
        o->pcl_resected = step == 1;
        o->flexion_deg = flexion;
        o->load = (pst_real)(i < 5 ? i + 1 : 4 - i) * (step == 0 ? PST_R(1.0) : PST_R(10.0));
        o->response = PST_R(0.0);
    }
}

/* The candidate curve's responses at w->x and its scaled sensitivities
 * (curve_resp[1 + p]; a side the model cannot take: 0). -1 when the curve
 * itself cannot be solved. */
static int curve_sensitivities(pst_knee_calib_work *w, int side, int np)
{
    int p, r, q;
    set_params(w, np, w->x);
    pst_knee_model_order(w, w->curve, 10);
    /* the implicit function theorem at each row's balance, into gc first */
    if (pst_knee_model_sensitivities(w, side, w->curve, 10, NULL, np, w->curve_resp[0], w->gc, 0, NULL) != PST_OK)
        return -1;
    for (p = 0; p < np; p++)
        for (r = 0; r < 10; r++) w->curve_resp[p + 1][r] = w->gc[r * NP + p] * w->scale[p];
    for (r = 0; r < 10; r++) /* G C */
        for (q = 0; q < np; q++) {
            pst_real acc = PST_R(0.0);
            for (p = 0; p < np; p++) acc += w->curve_resp[p + 1][r] * w->cov[p * NP + q];
            w->gc[r * NP + q] = acc;
        }
    return 0;
}

/* SE of parameter j after adding the curve: C_jj - c^T S^-1 c with c = (G C)_j,
 * S = s^2 I + G C G^T; -1 when S is not positive definite. */
static pst_real se_after_curve(pst_knee_calib_work *w, int np, int j, pst_real sigma)
{
    pst_real y[10], col[10], var;
    int p, r, q;
    for (r = 0; r < 10; r++)
        for (q = 0; q < 10; q++) {
            pst_real acc = r == q ? sigma * sigma : PST_R(0.0);
            for (p = 0; p < np; p++) acc += w->gc[r * NP + p] * w->curve_resp[p + 1][q];
            w->sgc[r * 10 + q] = acc;
        }
    for (r = 0; r < 10; r++) col[r] = w->gc[r * NP + j];
    if (pst_cholesky_solve(w->sgc, 10, 10, col, y) != 0) return PST_R(-1.0);
    var = w->cov[j * NP + j];
    for (r = 0; r < 10; r++) var -= col[r] * y[r];
    return PST_M(sqrt)(var > PST_R(0.0) ? var : PST_R(0.0)) * w->scale[j];
}

/* Every parameter of step: its SE now and the best curve's (w->best_*). */
static int step_candidates(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n,
                           int step, pst_real sigma, int *np_out)
{
    int np, f, j, rc = step_covariance(w, side, obs, n, step, sigma, &np);
    *np_out = np;
    if (rc != PST_OK) return rc;
    for (j = 0; j < np; j++) {
        w->best_se[step][j] = PST_M(sqrt)(w->cov[j * NP + j]) * w->scale[j];
        w->best_flexion[step][j] = PST_R(-1.0);
    }
    for (f = 0; f < 4; f++) { /* candidates: 0, 30, 60, 90 degrees */
        candidate_curve(w, step, PST_R(30.0) * (pst_real)f);
        if (curve_sensitivities(w, side, np) != 0) continue;
        for (j = 0; j < np; j++) {
            pst_real se = se_after_curve(w, np, j, sigma);
            if (se >= PST_R(0.0) && se < w->best_se[step][j]) {
                w->best_se[step][j] = se;
                w->best_flexion[step][j] = PST_R(30.0) * (pst_real)f;
            }
        }
    }
    return PST_OK;
}

/* The next measurement of the fit r (its steps done, w->logk / w->shift at the
 * fit): the least-determined parameter some candidate curve informs (SE down
 * by PST_KNEE_CALIB_NEXT_GAIN at least); the others are counted uninformable. */
static int next_measurement(pst_knee_calib_work *w, int side, const pst_knee_observation *obs, unsigned n,
                            pst_knee_calib_result *r)
{
    pst_knee_calib_next *nx = &r->next;
    pst_real worst = PST_R(-1.0);
    int step, p, k, rc, np;
    memset(nx, 0, sizeof *nx);
    nx->structure = -1;
    for (step = 0; step < PST_KNEE_CALIB_STEPS; step++) {
        if (r->step[step].n_obs == 0 || r->step[step].n_params == 0) continue;
        if ((rc = step_candidates(w, side, obs, n, step, r->step[step].noise, &np)) != PST_OK) return rc;
        for (p = 0; p < np / w->per; p++) /* with offsets: 5 per structure (the step record's n_params: 2) */
            for (k = 0; k < w->per; k++) {
                int s = w->structure[p], j = w->per * p + k;
                pst_real se = *result_at(r, 1, s, k);
                pst_real ratio = se / w->scale[j];
                if (r->at_bound[s][k]) continue;
                if (!(w->best_se[step][j] <= (PST_R(1.0) - PST_KNEE_CALIB_NEXT_GAIN) * se)) {
                    nx->uninformable++;
                    continue;
                }
                if (!(ratio > worst)) continue;
                worst = ratio;
                nx->structure = s;
                nx->parameter = k;
                nx->protocol = step == 0 ? PST_KNEE_PROTOCOL_VV : PST_KNEE_PROTOCOL_AP;
                nx->pcl_resected = step == 1;
                nx->flexion_deg = w->best_flexion[step][j];
                nx->se_before = se;
                nx->se_after = w->best_se[step][j];
            }
    }
    return PST_OK;
}

static int options_check(const pst_knee_calib_options *opt)
{
    int k;
    const pst_real v[2] = {opt->noise_vv_deg, opt->noise_ap_mm};
    if (opt->steps < 0 || opt->steps > 7 || (opt->offsets != 0 && opt->offsets != PST_KNEE_CALIB_OFFSETS))
        return PST_E_ARG;
    for (k = 0; k < 2; k++) {
        if (!pst_is_finite(v[k])) return PST_E_NONFINITE;
        if (v[k] != PST_R(0.0) && !(v[k] >= PST_KNEE_CALIB_NOISE_FLOOR && v[k] <= PST_KNEE_CALIB_NOISE_MAX))
            return PST_E_RANGE;
    }
    return PST_OK;
}

static int knee_result_finite(pst_knee_calib_result *r)
{
    int s, k;
    for (s = 0; s < PST_KNEE_STRUCTURES; s++)
        for (k = 0; k < PST_KNEE_CALIB_STRUCT_PARAMS; k++)
            if (!pst_is_finite(*result_at(r, 1, s, k))) return 0;
    for (k = 0; k < PST_KNEE_CALIB_STEPS; k++)
        if (!pst_is_finite(r->step[k].rmse) || !pst_is_finite(r->step[k].start_rmse)) return 0;
    for (k = 0; k < r->n_obs; k++)
        if (!pst_is_finite(r->fitted_response[k])) return 0;
    return pst_is_finite(r->next.se_before) && pst_is_finite(r->next.se_after) && pst_is_finite(r->effect_se) &&
           pst_knee_effects_check(&r->effects) == PST_OK;
}

int pst_knee_calibrate(const pst_knee_bundle *bundles, unsigned n_bundles, const pst_knee_implant *implant,
                       int side, const pst_knee_observation *obs, unsigned n,
                       const pst_knee_calib_options *options, pst_knee_calib_work *w,
                       pst_knee_calib_result *out, unsigned *bad)
{
    return pst_knee_calibrate_fx(bundles, n_bundles, implant, side, obs, n, options, NULL, PST_KNEE_EFFECT_NONE, w,
                                 out, bad);
}

/* The effects of a call into w (fx NULL: none). PST_OK or the check's error. */
static int effects_setup(pst_knee_calib_work *w, const pst_knee_effects *fx, int fit_effect)
{
    int rc = PST_OK;
    if (fit_effect < PST_KNEE_EFFECT_NONE || fit_effect >= PST_KNEE_EFFECT_COUNT) return PST_E_ARG;
    if (fx != NULL) rc = pst_knee_effects_check(fx);
    if (rc != PST_OK) return rc;
    if (fx != NULL) w->fx = *fx;
    else pst_knee_effects_zero(&w->fx);
    w->fit_effect = fit_effect;
    w->effect_step = 0;
    w->weight[0] = w->weight[1] = w->weight[2] = PST_R(1.0);
    return PST_OK;
}

int pst_knee_calibrate_fx(const pst_knee_bundle *bundles, unsigned n_bundles, const pst_knee_implant *implant,
                          int side, const pst_knee_observation *obs, unsigned n,
                          const pst_knee_calib_options *options, const pst_knee_effects *fx, int fit_effect,
                          pst_knee_calib_work *w, pst_knee_calib_result *out, unsigned *bad)
{
    return pst_knee_calibrate_run(bundles, n_bundles, implant, side, obs, n, options, fx, fit_effect, NULL, 1, w, out,
                                  bad);
}

int pst_knee_calibrate_run(const pst_knee_bundle *bundles, unsigned n_bundles, const pst_knee_implant *implant,
                           int side, const pst_knee_observation *obs, unsigned n,
                           const pst_knee_calib_options *options, const pst_knee_effects *fx, int fit_effect,
                           const pst_knee_calib_result *start, int next, pst_knee_calib_work *w,
                           pst_knee_calib_result *out, unsigned *bad)
{
    static pst_knee_calib_options const defaults = {PST_R(0.0), PST_R(0.0), 0, 0};
    pst_knee_calib_result *r;
    const pst_knee_calib_options *opt = options != NULL ? options : &defaults;
    int rc, step, steps, pass, s;
    if (bundles == NULL || implant == NULL || obs == NULL || w == NULL || out == NULL) return PST_E_NULL;
    if (n == 0 || n > PST_KNEE_CALIB_MAX_OBS) return PST_E_ARG;
    if ((rc = options_check(opt)) != PST_OK || (rc = effects_setup(w, fx, fit_effect)) != PST_OK) {
        if (bad != NULL) *bad = n;
        return rc;
    }
    if ((rc = pst_knee_rows_check(obs, n, bad)) != PST_OK) return rc;
    if ((rc = pst_knee_model_setup(w, bundles, n_bundles, implant, side, obs, n)) != PST_OK) return rc;
    w->per = 2; /* the sweeps: ln k and shift; the offsets join in the joint fit */
    for (s = 0; start != NULL && s < PST_KNEE_STRUCTURES; s++) /* a warm start: the fitted structures */
        if (start->fitted[s]) {
            w->logk[s] = start->log_stiffness[s];
            w->shift[s] = start->prestrain[s];
            memcpy(w->offset[s], start->offset[s], sizeof w->offset[s]);
        }
    r = &w->staged;
    memset(r, 0, sizeof *r);
    r->n_obs = (int)n;
    steps = opt->steps == 0 ? 7 : opt->steps;
    w->warm_on = 1; /* the fit's solves start from each row's last balance */
    for (pass = 0; pass < PST_KNEE_CALIB_PASSES; pass++) { /* bound: passes x (steps + 1) */
        if ((rc = run_effect_step(w, side, obs, n, opt, r, bad)) != PST_OK) return rc;
        for (step = 0; step < PST_KNEE_CALIB_STEPS; step++)
            if ((steps >> step) & 1)
                if ((rc = run_step(w, side, obs, n, opt, step, pass == 0, r, bad)) != PST_OK) return rc;
    }
    if ((rc = run_joint(w, side, obs, n, opt, r, bad)) != PST_OK) return rc;
    w->warm_on = 0; /* the fitted responses and the candidates by continuation, as pst_knee_calib_simulate */
    r->effects = w->fx;
    r->fit_effect = w->fit_effect;
    if ((rc = pst_knee_model_responses(w, side, obs, n, NULL, r->fitted_response, bad)) != PST_OK) return rc;
    if (next) {
        if ((rc = next_measurement(w, side, obs, n, r)) != PST_OK) return rc;
    } else {
        r->next.structure = -1;
    }
    if (!knee_result_finite(r)) return PST_E_NUMERIC;
    *out = *r;
    return PST_OK;
}

int pst_knee_calib_apply(const pst_knee_bundle *bundles, unsigned n_bundles, const pst_knee_calib_result *fit,
                         pst_knee_bundle *out)
{
    if (bundles == NULL || fit == NULL || out == NULL) return PST_E_NULL;
    return pst_knee_model_apply(bundles, n_bundles, fit->log_stiffness, fit->prestrain, &fit->offset[0][0], out);
}

int pst_knee_calib_simulate(const pst_knee_bundle *bundles, unsigned n_bundles, const pst_knee_implant *implant,
                            int side, const pst_knee_observation *obs, unsigned n, pst_knee_calib_work *w,
                            pst_real *response, unsigned *bad)
{
    return pst_knee_calib_simulate_fx(bundles, n_bundles, implant, side, NULL, obs, n, w, response, bad);
}

int pst_knee_calib_simulate_fx(const pst_knee_bundle *bundles, unsigned n_bundles,
                               const pst_knee_implant *implant, int side, const pst_knee_effects *fx,
                               const pst_knee_observation *obs, unsigned n, pst_knee_calib_work *w,
                               pst_real *response, unsigned *bad)
{
    int rc;
    if (bundles == NULL || implant == NULL || obs == NULL || w == NULL || response == NULL) return PST_E_NULL;
    if (n == 0 || n > PST_KNEE_CALIB_MAX_OBS) return PST_E_ARG;
    if ((rc = effects_setup(w, fx, PST_KNEE_EFFECT_NONE)) != PST_OK) return rc;
    if ((rc = pst_knee_rows_check(obs, n, bad)) != PST_OK) return rc;
    if ((rc = pst_knee_model_setup(w, bundles, n_bundles, implant, side, obs, n)) != PST_OK) return rc;
    if ((rc = pst_knee_model_responses(w, side, obs, n, NULL, w->resp, bad)) != PST_OK) return rc;
    memcpy(response, w->resp, n * sizeof *response);
    return PST_OK;
}
