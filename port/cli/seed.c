/* SPDX-License-Identifier: BSD-3-Clause */
/* seed.c - regression seed of a calibration (seed.h). */
#include "seed.h"

static int metric_of(const pst_observation *o)
{
    int f, t;
    for (f = 0; f < PST_METRIC_FLEXIONS; f++)
        for (t = 0; t < PST_METRIC_TORQUES; t++)
            if (o->flexion_deg == pst_metric_flexion_deg[f] && o->torque_Nm == pst_metric_torque_Nm[t])
                return (o->dof * PST_METRIC_FLEXIONS + f) * PST_METRIC_TORQUES + t;
    return -1;
}

void cli_regression_seed(const pst_observation *obs, unsigned n, const pst_real pcs[PST_SHAPE_MODES],
                         pst_capsule_params *start, int *set_used)
{
    pst_real lax[PST_METRIC_COUNT];
    int cnt[PST_METRIC_COUNT], set, j;
    unsigned i;
    pst_capsule_params_nominal(start);
    *set_used = 0;
    for (j = 0; j < PST_METRIC_COUNT; j++) {
        lax[j] = PST_R(0.0);
        cnt[j] = 0;
    }
    for (i = 0; i < n; i++) {
        int m = metric_of(&obs[i]);
        if (m < 0) continue;
        lax[m] += obs[i].angle_deg;
        cnt[m]++;
    }
    for (j = 0; j < PST_METRIC_COUNT; j++)
        if (cnt[j] > 0) lax[j] /= (pst_real)cnt[j];
    for (set = 1; set <= PST_TRAINING_SETS; set++) {
        int metric[PST_PREDICT_MAX_METRICS], ok = 1;
        unsigned nm, k;
        pst_prediction pr;
        if (pst_predict_set_metrics(set, metric, &nm) != PST_OK) continue;
        for (k = 0; k < nm; k++)
            if (cnt[metric[k]] == 0) ok = 0;
        if (!ok) continue;
        if (pst_predict(set, lax, pcs, &pr) != PST_OK) continue;
        for (j = 0; j < PST_SECTORS; j++) {
            if (!(pr.params.stiffness[j] >= PST_CALIB_K_MIN && pr.params.stiffness[j] <= PST_CALIB_K_MAX))
                ok = 0;
            if (!(pr.params.prestrain[j] >= PST_CALIB_P_MIN && pr.params.prestrain[j] <= PST_CALIB_P_MAX))
                ok = 0;
        }
        if (!ok) continue;
        for (j = 0; j < PST_SECTORS; j++) {
            start->stiffness[j] = pr.params.stiffness[j];
            start->prestrain[j] = pr.params.prestrain[j];
        }
        *set_used = set;
        return;
    }
}
