/* SPDX-License-Identifier: BSD-3-Clause */
/* cycles_m4.c - the calls `make cycles` costs on the emulated Cortex-M4F that
 * the firmware example does not make: pst_calibrate of the 40 metrics of a
 * capsule off the nominal (from the nominal start), after the 40 metrics
 * themselves; the envelope map (5 N*m) and the what-if ranking of the default
 * set on the nominal capsule and implant. main makes each call directly (tools/m4_cycles.py attributes the
 * blocks executed between two blocks of main to the call made there). */
#include <stdio.h>

#include "pst.h"

int main(void)
{
    static pst_capsule cap;
    static pst_calibrate_work work;
    static pst_calibrate_result result;
    static pst_observation obs[PST_METRIC_COUNT];
    static pst_laxity_metrics m;
    static pst_capsule implanted;
    static pst_envelope_map map;
    static pst_whatif_work wwork;
    static pst_whatif_result wres[PST_WHATIF_DEFAULT_MAX];
    static pst_alternative alts[PST_WHATIF_DEFAULT_MAX];
    static unsigned order[PST_WHATIF_DEFAULT_MAX];
    pst_implant im;
    unsigned nalt = 0;
    pst_geometry g;
    pst_capsule_params truth, start;
    pst_calibrate_options opt = {0};
    unsigned n = 0, bad = 0;
    int i, rc;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&truth);
    pst_capsule_params_nominal(&start);
    for (i = 0; i < PST_SECTORS; i++) {
        truth.stiffness[i] *= (i % 2) ? 1.2f : 0.85f;
        truth.prestrain[i] += (i % 3) ? 0.05f : -0.04f;
    }
    rc = pst_capsule_init(&cap, &truth, &g, PST_SIDE_RIGHT);
    if (rc == PST_OK) rc = pst_laxity_metrics_eval(&cap, &m);
    if (rc != PST_OK) return 1;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        if (m.status[i] != PST_OK) continue;
        obs[n].dof = i / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES);
        obs[n].flexion_deg = pst_metric_flexion_deg[(i / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS];
        obs[n].torque_Nm = pst_metric_torque_Nm[i % PST_METRIC_TORQUES];
        obs[n].angle_deg = m.angle_deg[i];
        n++;
    }
    opt.side = PST_SIDE_RIGHT;
    rc = pst_calibrate(&g, &start, obs, n, &opt, &work, &result, &bad);
    printf("cycles_m4: %u observations, calibrate %s, rmse %g deg, %d iterations\n", n,
           pst_strerror(rc), (double)result.rmse_deg, result.iterations);
    if (rc != PST_OK) return 1;
    pst_implant_nominal(&im);
    pst_capsule_params_nominal(&truth);
    rc = pst_capsule_init(&cap, &truth, &g, PST_SIDE_RIGHT);
    if (rc == PST_OK) rc = pst_implant_capsule(&cap, &im, &implanted);
    if (rc == PST_OK) rc = pst_envelope_map_eval(&implanted, &im, PST_MAP_THRESHOLD_NM, &map);
    if (rc == PST_OK) rc = pst_whatif_default_set(&im, alts, PST_WHATIF_DEFAULT_MAX, &nalt);
    if (rc == PST_OK) rc = pst_whatif_eval(&truth, &g, PST_SIDE_RIGHT, &im, alts, nalt, wres, order, &wwork);
    printf("cycles_m4: map %s, worst margin %g deg; what-if of %u alternatives\n", pst_strerror(rc),
           (double)map.worst_margin_deg, nalt);
    return rc == PST_OK ? 0 : 1;
}
