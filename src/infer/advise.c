/* SPDX-License-Identifier: BSD-3-Clause */
/* advise.c - after a calibration: the 40 metrics with their bands and the
 * D-optimal next measurement (the candidate point or curve that most shrinks
 * the parameter covariance, pst_calibrate.h). */
#include "infer/model.h"

#define NP PST_MODEL_NP

const pst_real pst_calib_curve_flexion_deg[PST_CALIB_CURVE_FLEXION_COUNT] = {
    PST_R(-15.0), PST_R(15.0), PST_R(75.0), PST_R(105.0)};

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

/* log det(I + G C G^T / sigma^2) for m rows of G (m <= PST_CALIB_CURVE_POINTS);
 * 0 when the matrix is not positive definite. */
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
    /* log det = 2 sum log L_ii of the Cholesky factor */
    if (pst_cholesky_factor(s, m, NP) != 0) return PST_R(0.0);
    for (j = 0; j < m; j++) ld += PST_R(2.0) * PST_M(log)(s[j * NP + j]);
    return ld;
}

/* Predicted metrics with bands and the best next measurement at the fit. */
int pst_calib_advise(const pst_hip_model *l, const pst_real *x, pst_real sigma, pst_real factor,
                     pst_calibrate_work *w, pst_calibrate_result *res)
{
    int rc, i, c, best = -1, np = l->np;
    pst_real best_gain = PST_R(-1.0);
    pst_capsule_params p;
    pst_geometry g;
    pst_effects fx;
    pst_model_scratch sc;
    candidate_points(w);
    pst_model_at(l, x, &p, &g, &fx);
    rc = pst_model_solve_fx(&w->capsule, &p, &g, l->side, &fx, w->cand, PST_CALIB_CAND_POINTS,
                            w->cand_angle, w->status);
    if (rc != PST_OK) return rc;
    pst_model_scratch_of(w, &sc);
    rc = pst_model_jacobian(l, x, w->cand, PST_CALIB_CAND_POINTS, w->cand_angle, w->status, &sc,
                            w->cand_jac);
    if (rc != PST_OK) return rc;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        res->metric_status[i] = w->status[i];
        res->metric_deg[i] = w->status[i] == PST_OK ? w->cand_angle[i] : PST_R(0.0);
        res->metric_band_deg[i] =
            w->status[i] == PST_OK
                ? factor * PST_M(sqrt)(pst_quad_form(w->cov, np, NP, &w->cand_jac[i * NP]))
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
        for (k = 0; k < m; k++) {
            PST_ASSERT(rows[k] >= 0 && rows[k] < PST_CALIB_CAND_POINTS);
            if (w->status[rows[k]] != PST_OK) ok = 0;
        }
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

