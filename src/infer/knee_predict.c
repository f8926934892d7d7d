/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_predict.c - the knee's ligament parameters from its laxity: the
 * stepwise linear models of tables/knee_regression.c evaluated in fixed work
 * (core/linear_model.c), and the prediction's re-simulation self-check. */
#include <string.h>

#include "infer/knee_model.h"
#include "knee_regression_tables.h"
#include "pst_knee_predict.h"

static const int step_index[PST_KNEE_PREDICT_STEPS] = PST_KNEE_PREDICT_STEP_INDEX;

const pst_knee_regression_set *pst_knee_regression_table_set(int set)
{
    if (set < 1 || set > PST_KNEE_PREDICT_SETS) return NULL;
    return &pst_knee_regression_table[set - 1];
}

/* The laxity rows (0..3 VV, 4..6 AP) a set reads, in term order; their count. */
static int set_rows(const pst_knee_regression_set *t, int row[PST_KNEE_PREDICT_CURVES])
{
    int f, n = 0;
    for (f = 0; f < PST_KNEE_VV_FLEXIONS; f++)
        if (t->vv_mask >> f & 1) row[n++] = f;
    for (f = 0; f < PST_KNEE_AP_FLEXIONS; f++)
        if (t->ap_mask >> f & 1) row[n++] = PST_KNEE_VV_FLEXIONS + f;
    return n;
}

/* Entry i of laxity row r. */
static pst_real laxity_value(const pst_knee_laxity *lx, int r, int i)
{
    return r < PST_KNEE_VV_FLEXIONS ? lx->vv_deg[r][i] : lx->ap_mm[r - PST_KNEE_VV_FLEXIONS][i];
}

int pst_knee_predict_choose(const pst_knee_laxity *measured, int *set)
{
    int s;
    if (measured == NULL || set == NULL) return PST_E_NULL;
    for (s = 1; s <= PST_KNEE_PREDICT_SETS; s++) {
        int row[PST_KNEE_PREDICT_CURVES], n = set_rows(&pst_knee_regression_table[s - 1], row), c, i, all = 1;
        for (c = 0; c < n; c++)
            for (i = 0; i < PST_KNEE_PREDICT_STEPS; i++) all &= measured->ok[row[c]][step_index[i]] != 0;
        if (all) {
            *set = s;
            return PST_OK;
        }
    }
    *set = 0;
    return PST_E_ARG;
}

/* The set's terms from the measured laxity: PST_OK or the input's error. */
static int read_terms(const pst_knee_regression_set *t, const pst_knee_laxity *lx,
                      pst_real in[PST_KNEE_PREDICT_MAX_TERMS])
{
    int row[PST_KNEE_PREDICT_CURVES], n = set_rows(t, row), c, i;
    for (c = 0; c < n; c++)
        for (i = 0; i < PST_KNEE_PREDICT_STEPS; i++) {
            pst_real v = laxity_value(lx, row[c], step_index[i]);
            if (!pst_is_finite(v)) return PST_E_NONFINITE;
            in[c * PST_KNEE_PREDICT_STEPS + i] = v;
        }
    for (c = 0; c < n * PST_KNEE_PREDICT_STEPS; c++)
        if (!(PST_M(fabs)(in[c]) <= PST_KNEE_CALIB_RESPONSE_MAX)) return PST_E_RANGE;
    for (c = 0; c < n; c++) /* larger load, larger response: the knee's laxity is monotonic */
        for (i = 0; i + 1 < PST_KNEE_PREDICT_STEPS; i++)
            if (in[c * PST_KNEE_PREDICT_STEPS + i + 1] < in[c * PST_KNEE_PREDICT_STEPS + i]) return PST_E_ARG;
    return PST_OK;
}

/* A model is usable when its masks, term count and numbers agree. */
static int knee_model_ok(const pst_knee_regression_set *t)
{
    int row[PST_KNEE_PREDICT_CURVES], o, j;
    if (t->vv_mask < 0 || t->vv_mask >= (1 << PST_KNEE_VV_FLEXIONS) || t->ap_mask < 0 ||
        t->ap_mask >= (1 << PST_KNEE_AP_FLEXIONS) || (t->vv_mask == 0 && t->ap_mask == 0))
        return PST_E_ARG;
    if (t->n_terms != set_rows(t, row) * PST_KNEE_PREDICT_STEPS) return PST_E_ARG;
    for (o = 0; o < PST_KNEE_PREDICT_OUTPUTS; o++) {
        if (!pst_is_finite(t->intercept[o])) return PST_E_ARG;
        for (j = 0; j < PST_KNEE_PREDICT_MAX_TERMS; j++)
            if (!pst_is_finite(t->coef[o][j]) || (j >= t->n_terms && t->coef[o][j] != PST_R(0.0))) return PST_E_ARG;
    }
    for (j = 0; j < t->n_terms; j++)
        if (!pst_is_finite(t->input_min[j]) || !pst_is_finite(t->input_max[j]) || t->input_min[j] > t->input_max[j])
            return PST_E_ARG;
    return PST_OK;
}

static int knee_predict_eval(const pst_knee_regression_set *t, int set, const pst_knee_laxity *measured,
                   pst_knee_prediction *out);

int pst_knee_predict(int set, const pst_knee_laxity *measured, pst_knee_prediction *out)
{
    const pst_knee_regression_set *t = pst_knee_regression_table_set(set);
    if (measured == NULL || out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, measured)) return PST_E_ARG;
    if (t == NULL) return PST_E_RANGE;
    /* the compiled tables are checked by tests/test_knee_predict.c, not per call */
    return knee_predict_eval(t, set, measured, out);
}

int pst_knee_predict_with(const pst_knee_regression_set *t, const pst_knee_laxity *measured,
                          pst_knee_prediction *out)
{
    int rc;
    if (t == NULL || measured == NULL || out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, measured) || PST_OVERLAP(out, t)) return PST_E_ARG;
    if ((rc = knee_model_ok(t)) != PST_OK) return rc;
    return knee_predict_eval(t, 0, measured, out);
}

static int knee_predict_eval(const pst_knee_regression_set *t, int set, const pst_knee_laxity *measured,
                   pst_knee_prediction *out)
{
    pst_real in[PST_KNEE_PREDICT_MAX_TERMS], y[PST_KNEE_PREDICT_OUTPUTS];
    int o, s, rc;
    if ((rc = read_terms(t, measured, in)) != PST_OK) return rc;
    /* every check is done: nothing can fail now. Work: 20 x n_terms multiply-adds. */
    out->n_extrapolated = pst_linear_model_extrapolated(in, t->input_min, t->input_max, t->n_terms,
                                                        PST_KNEE_PREDICT_MAX_TERMS, out->extrapolated);
    pst_linear_model_eval(t->intercept, &t->coef[0][0], PST_KNEE_PREDICT_MAX_TERMS, PST_KNEE_PREDICT_OUTPUTS,
                          t->n_terms, in, y);
    out->n_out_of_bounds = 0;
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        pst_real lk = y[s], sh = y[PST_KNEE_STRUCTURES + s];
        out->log_stiffness[s] = lk;
        out->prestrain[s] = sh;
        /* a structure the table does not fit has intercepts and coefficients 0 */
        out->predicted[s] = t->intercept[s] != PST_R(0.0) || t->intercept[PST_KNEE_STRUCTURES + s] != PST_R(0.0);
        for (o = 0; o < t->n_terms; o++)
            out->predicted[s] |= t->coef[s][o] != PST_R(0.0) || t->coef[PST_KNEE_STRUCTURES + s][o] != PST_R(0.0);
        out->out_of_bounds[s] = !(lk >= PST_KNEE_CALIB_LOGK_MIN && lk <= PST_KNEE_CALIB_LOGK_MAX);
        out->out_of_bounds[PST_KNEE_STRUCTURES + s] = !(PST_M(fabs)(sh) <= PST_KNEE_CALIB_SHIFT_MAX);
        out->n_out_of_bounds += out->out_of_bounds[s] + out->out_of_bounds[PST_KNEE_STRUCTURES + s];
    }
    out->set = set;
    return PST_OK;
}

int pst_knee_predict_apply(const pst_knee_bundle *bundles, unsigned n_bundles, const pst_knee_prediction *p,
                           pst_knee_bundle *out)
{
    int s;
    if (bundles == NULL || p == NULL || out == NULL) return PST_E_NULL;
    for (s = 0; s < PST_KNEE_STRUCTURES; s++)
        if (!pst_is_finite(p->log_stiffness[s]) || !pst_is_finite(p->prestrain[s])) return PST_E_NONFINITE;
    return pst_knee_model_apply(bundles, n_bundles, p->log_stiffness, p->prestrain, NULL, out);
}

/* Compare the re-simulated laxity with the measured one over the set's curves. */
static int compare(const pst_knee_regression_set *t, const pst_knee_laxity *m, const pst_knee_laxity *sim,
                   pst_knee_prediction_check *c)
{
    int row[PST_KNEE_PREDICT_CURVES], n = set_rows(t, row), k, i;
    pst_real ss[2] = {PST_R(0.0), PST_R(0.0)};
    for (k = 0; k < n; k++)
        for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++) {
            int r = row[k], ap = r >= PST_KNEE_VV_FLEXIONS;
            pst_real d;
            if (!m->ok[r][i]) continue;
            if (!pst_is_finite(laxity_value(m, r, i))) return PST_E_NONFINITE;
            if (!sim->ok[r][i]) {
                c->n_unreached++;
                continue;
            }
            d = laxity_value(sim, r, i) - laxity_value(m, r, i);
            c->resid[r][i] = d;
            c->compared[r][i] = 1;
            ss[ap] += d * d;
            if (ap) c->n_ap++; else c->n_vv++;
        }
    c->vv_rmse_deg = c->n_vv > 0 ? PST_M(sqrt)(ss[0] / (pst_real)c->n_vv) : PST_R(0.0);
    c->ap_rmse_mm = c->n_ap > 0 ? PST_M(sqrt)(ss[1] / (pst_real)c->n_ap) : PST_R(0.0);
    return PST_OK;
}

int pst_knee_predict_build(const pst_knee_prediction *p, int side, pst_knee_predict_work *w)
{
    unsigned i;
    int rc;
    if (p == NULL || w == NULL) return PST_E_NULL;
    if (PST_OVERLAP(w, p)) return PST_E_ARG;
    if (side != 1 && side != -1) return PST_E_ARG;
    if (PST_KNEE_MAX_BUNDLES < PST_KNEE_ANCHOR_BUNDLES) return PST_E_ARG; /* as pst_knee_anchor */
    rc = pst_knee_design(PST_KNEE_DESIGN_ANCHOR, &w->implant);
    for (i = 0; rc == PST_OK && i < PST_KNEE_ANCHOR_BUNDLES; i++) /* bound: PST_KNEE_ANCHOR_BUNDLES */
        rc = pst_knee_anchor_bundle(i, &w->bundle[i]);
    if (rc == PST_OK) rc = pst_knee_predict_apply(w->bundle, PST_KNEE_ANCHOR_BUNDLES, p, w->bundle);
    if (rc == PST_OK) rc = pst_knee_init(&w->knee, 1);
    for (i = 0; rc == PST_OK && i < PST_KNEE_ANCHOR_BUNDLES; i++) /* bound: PST_KNEE_ANCHOR_BUNDLES */
        rc = pst_knee_add_bundle(&w->knee, &w->bundle[i]);
    if (rc == PST_OK) rc = pst_knee_set_implant(&w->knee, &w->implant);
    if (rc == PST_OK && side == -1) rc = pst_knee_mirror(&w->knee);
    return rc;
}

int pst_knee_predict_check(const pst_knee_laxity *measured, const pst_knee_prediction *p, int side,
                           pst_knee_predict_work *w, pst_knee_prediction_check *out)
{
    const pst_knee_regression_set *t;
    pst_knee_prediction_check *c;
    int rc;
    if (measured == NULL || p == NULL || w == NULL || out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(w, measured) || PST_OVERLAP(w, p) || PST_OVERLAP(w, out) || PST_OVERLAP(out, measured) ||
        PST_OVERLAP(out, p))
        return PST_E_ARG;
    if (side != 1 && side != -1) return PST_E_ARG;
    if ((t = pst_knee_regression_table_set(p->set)) == NULL) return PST_E_ARG;
    c = &w->staged; /* the result until it is complete: *out untouched on errors */
    memset(c, 0, sizeof *c);
    rc = pst_knee_predict_build(p, side, w);
    c->buildable = rc == PST_OK;
    if (rc != PST_OK && rc != PST_E_RANGE) return rc;
    if (c->buildable) {
        rc = pst_knee_laxity_eval(&w->knee, &w->sim);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
        if ((rc = compare(t, measured, &w->sim, c)) != PST_OK) return rc;
    }
    c->unreliable = !c->buildable || c->n_unreached > 0 || c->vv_rmse_deg > PST_KNEE_PREDICT_CHECK_VV_DEG ||
                    c->ap_rmse_mm > PST_KNEE_PREDICT_CHECK_AP_MM;
    *out = *c;
    return PST_OK;
}
