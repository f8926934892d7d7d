/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tablet_calibrate.c - a minimal bedside-app-style use of pst: read measured
 * laxity points (dof flexion_deg torque_Nm angle_deg per line, on standard
 * input or built in), calibrate the capsule with its uncertainty, print JSON
 * an app can render. A tablet app calls the same functions through the C ABI
 * (see bindings/python for a stdlib-only binding).
 *
 *   make examples && build/double/examples/tablet_calibrate < points.txt
 *   build/double/examples/tablet_calibrate --builtin
 */
#include <stdio.h>
#include <string.h>

#include "pst.h"

static pst_calibrate_work work;     /* caller-owned scratch; static, no heap */
static pst_calibrate_result result;
static pst_observation obs[PST_CALIB_MAX_OBS];

static unsigned builtin(void)
{
    static pst_capsule capsule;
    pst_capsule_params p;
    pst_geometry g;
    pst_laxity_metrics m;
    unsigned i, n = 0;
    pst_capsule_params_nominal(&p);
    p.stiffness[3] = PST_R(75.0);
    pst_geometry_nominal(&g);
    if (pst_capsule_init(&capsule, &p, &g, PST_SIDE_RIGHT) != PST_OK ||
        pst_laxity_metrics_eval(&capsule, &m) != PST_OK)
        return 0;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        if (m.status[i] != PST_OK) continue;
        obs[n].dof = (int)(i / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES));
        obs[n].flexion_deg = pst_metric_flexion_deg[i / PST_METRIC_TORQUES % PST_METRIC_FLEXIONS];
        obs[n].torque_Nm = pst_metric_torque_Nm[i % PST_METRIC_TORQUES];
        obs[n].angle_deg = m.angle_deg[i];
        n++;
    }
    return n;
}

static unsigned read_points(FILE *in)
{
    char dof[8];
    double f, t, a;
    unsigned n = 0;
    while (n < PST_CALIB_MAX_OBS && fscanf(in, "%7s %lf %lf %lf", dof, &f, &t, &a) == 4) {
        int d;
        for (d = 0; d < PST_DOF_COUNT && strcmp(dof, pst_dof_name((pst_dof)d)) != 0; d++) continue;
        if (d == PST_DOF_COUNT) return 0;
        obs[n].dof = d;
        obs[n].flexion_deg = (pst_real)f;
        obs[n].torque_Nm = (pst_real)t;
        obs[n].angle_deg = (pst_real)a;
        n++;
    }
    return n;
}

int main(int argc, char **argv)
{
    pst_geometry g;
    pst_capsule_params start;
    unsigned n = argc > 1 && strcmp(argv[1], "--builtin") == 0 ? builtin() : read_points(stdin);
    int j, rc;
    if (n == 0) {
        fprintf(stderr, "tablet_calibrate: no measured points\n");
        return 1;
    }
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&start);
    if ((rc = pst_calibrate(&g, &start, obs, n, NULL, &work, &result, NULL)) != PST_OK) {
        fprintf(stderr, "tablet_calibrate: %s\n", pst_strerror(rc));
        return 1;
    }
    printf("{\"n\": %u, \"rmse_deg\": %.4f, \"params\": [", n, (double)result.rmse_deg);
    for (j = 0; j < 2 * PST_SECTORS; j++)
        printf("%s{\"name\": \"%s\", \"value\": %.4f, \"half_width_95\": %.4f, \"determined\": %s}",
               j ? ", " : "", pst_calib_param_name(j),
               j < PST_SECTORS ? (double)result.params.stiffness[j]
                               : (double)result.params.prestrain[j - PST_SECTORS],
               (double)(result.interval_factor * result.std_error[j]),
               result.determined[j] == PST_CALIB_DETERMINED ? "true" : "false");
    printf("]}\n");
    return 0;
}
