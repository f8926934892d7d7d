/* SPDX-License-Identifier: BSD-3-Clause */
/* predict.c - capsule parameters from laxity and PC scores: the stepwise
 * linear models of tables/regression.c evaluated in fixed work. */
#include "hip/hip.h"
#include "pst_calibrate.h"
#include "pst_predict.h"
#include "regression_tables.h"

const pst_regression_set *pst_regression_table_set(int set)
{
    if (set < 1 || set > PST_TRAINING_SETS) return NULL;
    return &pst_regression_table[set - 1];
}

/* Metric indices selected by the masks, increasing: at most 4 x 5 x 2 = 40
 * candidates, of which a valid table selects at most PST_PREDICT_MAX_METRICS. */
static unsigned set_metrics(const pst_regression_set *t, int metric[PST_PREDICT_MAX_METRICS])
{
    unsigned n = 0;
    int d, f, q;
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < PST_METRIC_FLEXIONS; f++)
            for (q = 0; q < PST_METRIC_TORQUES; q++)
                if ((t->dof_mask >> d & 1) && (t->flexion_mask >> f & 1) &&
                    n < (unsigned)PST_PREDICT_MAX_METRICS)
                    metric[n++] = (d * PST_METRIC_FLEXIONS + f) * PST_METRIC_TORQUES + q;
    return n;
}

int pst_predict_set_metrics(int set, int metric[PST_PREDICT_MAX_METRICS], unsigned *n)
{
    const pst_regression_set *t = pst_regression_table_set(set);
    if (metric == NULL || n == NULL) return PST_E_NULL;
    if (t == NULL) return PST_E_RANGE;
    *n = set_metrics(t, metric);
    return PST_OK;
}

static int predict(const pst_regression_set *t, const pst_real laxity_deg[PST_METRIC_COUNT],
                   const pst_real scores[PST_SHAPE_MODES], pst_prediction *out);

/* A model is usable when its masks, term count and numbers agree. */
static int check_model(const pst_regression_set *t)
{
    int metric[PST_PREDICT_MAX_METRICS], o, j;
    unsigned n;
    if (t->dof_mask <= 0 || t->dof_mask >= (1 << PST_DOF_COUNT) || t->flexion_mask <= 0 ||
        t->flexion_mask >= (1 << PST_METRIC_FLEXIONS))
        return PST_E_ARG;
    n = set_metrics(t, metric);
    if (t->n_terms != (int)n + PST_SHAPE_MODES) return PST_E_ARG;
    for (j = 0; j < (int)n; j++)
        if (t->metric[j] != metric[j]) return PST_E_ARG;
    for (o = 0; o < PST_PREDICT_OUTPUTS; o++) {
        if (!pst_is_finite(t->intercept[o])) return PST_E_ARG;
        for (j = 0; j < PST_PREDICT_MAX_TERMS; j++)
            if (!pst_is_finite(t->coef[o][j]) || (j >= t->n_terms && t->coef[o][j] != PST_R(0.0)))
                return PST_E_ARG;
    }
    for (j = 0; j < t->n_terms; j++)
        if (!pst_is_finite(t->input_min[j]) || !pst_is_finite(t->input_max[j]) ||
            t->input_min[j] > t->input_max[j])
            return PST_E_ARG;
    return PST_OK;
}

/* the prediction written over the laxity or the scores it reads */
static int prediction_overlaps(const pst_prediction *out, const pst_real *laxity_deg, const pst_real *scores)
{
    return PST_OVERLAP_N(out, laxity_deg, PST_METRIC_COUNT) || PST_OVERLAP_N(out, scores, PST_SHAPE_MODES);
}

int pst_predict(int set, const pst_real laxity_deg[PST_METRIC_COUNT],
                const pst_real scores[PST_SHAPE_MODES], pst_prediction *out)
{
    const pst_regression_set *t = pst_regression_table_set(set);
    if (laxity_deg == NULL || scores == NULL || out == NULL) return PST_E_NULL;
    if (prediction_overlaps(out, laxity_deg, scores)) return PST_E_ARG;
    if (t == NULL) return PST_E_RANGE;
    /* the compiled tables are checked by tests/test_predict.c, not per call */
    return predict(t, laxity_deg, scores, out);
}

int pst_predict_with(const pst_regression_set *t, const pst_real laxity_deg[PST_METRIC_COUNT],
                     const pst_real scores[PST_SHAPE_MODES], pst_prediction *out)
{
    int rc;
    if (t == NULL || laxity_deg == NULL || scores == NULL || out == NULL) return PST_E_NULL;
    if (prediction_overlaps(out, laxity_deg, scores) || PST_OVERLAP(out, t)) return PST_E_ARG;
    if ((rc = check_model(t)) != PST_OK) return rc;
    return predict(t, laxity_deg, scores, out);
}

static int predict(const pst_regression_set *t, const pst_real laxity_deg[PST_METRIC_COUNT],
                   const pst_real scores[PST_SHAPE_MODES], pst_prediction *out)
{
    pst_real in[PST_PREDICT_MAX_TERMS], acc[PST_PREDICT_OUTPUTS];
    const int *metric = t->metric;
    int n = t->n_terms - PST_SHAPE_MODES, i, o, j, rc;
    PST_ASSERT(n >= 0 && t->n_terms <= PST_PREDICT_MAX_TERMS); /* checked tables or check_model */
    for (i = 0; i < n; i++)
        if (!pst_is_finite(laxity_deg[metric[i]])) return PST_E_NONFINITE;
    /* a non-finite input is PST_E_NONFINITE before any range error */
    if ((rc = pst_shape_scores_check(scores)) != PST_OK) return rc;
    for (i = 0; i < n; i++) {
        pst_real a = laxity_deg[metric[i]];
        if (!(a >= -(pst_real)PST_LAXITY_NEG_DEG && a <= (pst_real)PST_LAXITY_MAX_DEG))
            return PST_E_RANGE;
    }
    /* torque index 0 is 1 N*m, 1 is 5 N*m, and every set has both: pairs are adjacent */
    for (i = 0; i + 1 < n; i += 2)
        if (laxity_deg[metric[i + 1]] < laxity_deg[metric[i]]) return PST_E_ARG;

    for (i = 0; i < n; i++) in[i] = laxity_deg[metric[i]];
    for (j = 0; j < PST_SHAPE_MODES; j++) in[n + j] = scores[j];

    /* written straight into *out: every check is done, nothing can fail now.
     * Work: 12 x n_terms multiply-adds, fixed per set. */
    out->n_extrapolated = pst_linear_model_extrapolated(in, t->input_min, t->input_max, t->n_terms,
                                                        PST_PREDICT_MAX_TERMS, out->extrapolated);
    pst_linear_model_eval(t->intercept, &t->coef[0][0], PST_PREDICT_MAX_TERMS, PST_PREDICT_OUTPUTS,
                          t->n_terms, in, acc);
    out->n_out_of_bounds = 0;
    for (o = 0; o < PST_PREDICT_OUTPUTS; o++) {
        pst_real y = acc[o];
        if (o < PST_SECTORS) {
            out->params.stiffness[o] = y;
            out->out_of_bounds[o] = !(y > PST_R(0.0) && y <= PST_STIFFNESS_MAX);
        } else {
            out->params.prestrain[o - PST_SECTORS] = y;
            out->out_of_bounds[o] = !(y >= PST_PRESTRAIN_MIN && y <= PST_PRESTRAIN_MAX);
        }
        out->n_out_of_bounds += out->out_of_bounds[o];
    }
    out->params.twist_deg = PST_NOMINAL_TWIST_DEG;
    out->params.convention = PST_PRESTRAIN_OFFSET;
    return PST_OK;
}

/* Outputs the laxity does not inform: over their training ranges the laxity
 * terms move the output by less than one population SD (the calibration
 * scales, Table 4.2), an upper bound summed term by term; so the prediction is
 * the prior (intercept and PC terms) whatever the laxity says. */
static int set_uninformed(const pst_regression_set *t, int uninformed[PST_PREDICT_OUTPUTS])
{
    int n = t->n_terms - PST_SHAPE_MODES, o, j, count = 0;
    for (o = 0; o < PST_PREDICT_OUTPUTS; o++) {
        pst_real reach = PST_R(0.0);
        pst_real sd = o < PST_SECTORS ? PST_CALIB_SCALE_K : PST_CALIB_SCALE_P;
        for (j = 0; j < n; j++)
            reach += PST_M(fabs)(t->coef[o][j]) * (t->input_max[j] - t->input_min[j]);
        uninformed[o] = reach < sd;
        count += uninformed[o];
    }
    return count;
}

/* The comparison of re-simulated and input laxity over the set's metrics. */
static void compare_metrics(const pst_regression_set *t, const pst_real laxity_deg[PST_METRIC_COUNT],
                            const pst_laxity_metrics *sim, pst_prediction_check *c)
{
    int n = t->n_terms - PST_SHAPE_MODES, i;
    pst_real ss = PST_R(0.0);
    for (i = 0; i < n; i++) {
        int m = t->metric[i];
        pst_real r, a;
        if (sim->status[m] != PST_OK) {
            c->n_unreached++;
            continue;
        }
        r = sim->angle_deg[m] - laxity_deg[m];
        a = PST_M(fabs)(r);
        c->resid_deg[m] = r;
        c->compared[m] = 1;
        c->n_compared++;
        ss += r * r;
        if (a > c->max_abs_deg || c->worst_metric < 0) {
            c->max_abs_deg = a;
            c->worst_metric = m;
        }
    }
    c->rms_deg = c->n_compared > 0 ? PST_M(sqrt)(ss / (pst_real)c->n_compared) : PST_R(0.0);
}

int pst_predict_check(int set, const pst_real laxity_deg[PST_METRIC_COUNT],
                      const pst_real scores[PST_SHAPE_MODES], const pst_prediction *prediction,
                      pst_capsule *scratch, pst_prediction_check *out)
{
    const pst_regression_set *t = pst_regression_table_set(set);
    pst_prediction_check c;
    pst_laxity_metrics sim;
    pst_geometry g;
    int i, rc;
    if (laxity_deg == NULL || scores == NULL || prediction == NULL || scratch == NULL || out == NULL)
        return PST_E_NULL;
    if (PST_OVERLAP_N(out, laxity_deg, PST_METRIC_COUNT) || PST_OVERLAP_N(out, scores, PST_SHAPE_MODES) ||
        PST_OVERLAP(out, prediction) || PST_OVERLAP(out, scratch) ||
        PST_OVERLAP_N(scratch, laxity_deg, PST_METRIC_COUNT) || PST_OVERLAP_N(scratch, scores, PST_SHAPE_MODES) ||
        PST_OVERLAP(scratch, prediction))
        return PST_E_ARG;
    if (t == NULL) return PST_E_RANGE;
    for (i = 0; i < t->n_terms - PST_SHAPE_MODES; i++)
        if (!pst_is_finite(laxity_deg[t->metric[i]])) return PST_E_NONFINITE;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        c.resid_deg[i] = PST_R(0.0);
        c.compared[i] = 0;
    }
    c.rms_deg = c.max_abs_deg = PST_R(0.0);
    c.worst_metric = -1;
    c.n_compared = c.n_unreached = 0;
    c.n_uninformed = set_uninformed(t, c.uninformed);
    pst_geometry_nominal(&g);
    if ((rc = pst_shape_geometry(scores, g.wrap_diameter, &g)) != PST_OK) return rc;
    rc = pst_capsule_init(scratch, &prediction->params, &g, PST_SIDE_RIGHT);
    c.buildable = rc == PST_OK;
    if (rc != PST_OK && rc != PST_E_RANGE) return rc;
    if (c.buildable) {
        if ((rc = pst_laxity_metrics_eval(scratch, &sim)) != PST_OK) return rc;
        compare_metrics(t, laxity_deg, &sim, &c);
    }
    c.unreliable = !c.buildable || c.n_unreached > 0 || c.rms_deg > PST_PREDICT_CHECK_RMS_DEG;
    *out = c;
    return PST_OK;
}
