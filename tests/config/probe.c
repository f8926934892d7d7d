/* SPDX-License-Identifier: BSD-3-Clause */
/* tests/config/probe.c - built twice by tests/config/test_config.sh: with the
 * default configuration against the default library, and with
 * tests/config/user_config.h against a library built with the same file.
 * Prints the limits it was compiled with and what the linked library does at
 * and beyond them; the script compares the two runs.
 *   probe abi    only the ABI check (a program and a library built with
 *                different options must not go further). */
#include <stdio.h>
#include <string.h>

#include "pst.h"

#ifndef PST_TEST_USER_CONFIG_READ
#define PST_TEST_USER_CONFIG_READ 0
#endif

static pst_real torques[PST_CURVE_MAX_POINTS + 1], angles[PST_CURVE_MAX_POINTS + 1];
static int status[PST_CURVE_MAX_POINTS + 1];
static pst_observation obs[PST_CALIB_MAX_OBS + 1];
static pst_calibrate_work cwork;
static pst_calibrate_result cres;
static pst_alternative alts[PST_WHATIF_MAX + 1];
static pst_whatif_result wres[PST_WHATIF_MAX + 1];
static unsigned order[PST_WHATIF_MAX + 1];
static pst_whatif_work wwork;
static pst_envelope_map map;

int main(int argc, char **argv)
{
    pst_geometry g;
    pst_capsule_params p;
    pst_capsule cap, icap;
    pst_implant im;
    pst_laxity_metrics m;
    pst_prediction pred;
    pst_real scores[PST_SHAPE_MODES] = {0};
    pst_real gf, ga;
    unsigned i, n = 0;
    int rc, j;

    printf("user_config %d\n", PST_TEST_USER_CONFIG_READ);
    printf("limits obs=%d curve=%d whatif=%d folds=%d metrics=%d map=%dx%d from %d,%d\n",
           PST_CALIB_MAX_OBS, PST_CURVE_MAX_POINTS, PST_WHATIF_MAX, PST_DIAG_MAX_FOLDS,
           PST_PREDICT_MAX_METRICS, PST_MAP_FLEXIONS, PST_MAP_ADDUCTIONS, PST_MAP_FLEXION_MIN,
           PST_MAP_ADDUCTION_MIN);
    printf("sizeof calibrate_work=%lu envelope_map=%lu regression_set=%lu\n",
           (unsigned long)sizeof(pst_calibrate_work), (unsigned long)sizeof(pst_envelope_map),
           (unsigned long)sizeof(pst_regression_set));
    printf("abi_check %d\n", PST_ABI_CHECK());
    if (argc > 1 && strcmp(argv[1], "abi") == 0) return 0;

    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&p);
    pst_implant_nominal(&im);
    if (pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT) != PST_OK ||
        pst_implant_capsule(&cap, &im, &icap) != PST_OK) {
        printf("setup failed\n");
        return 1;
    }

    /* a curve at the limit is solved; one point more is refused */
    for (i = 0; i <= PST_CURVE_MAX_POINTS; i++) torques[i] = PST_R(0.25) * (pst_real)(i + 1);
    printf("curve_at_limit %d\n",
           pst_laxity_curve(&cap, PST_DOF_IR, 30, torques, PST_CURVE_MAX_POINTS, angles, status));
    printf("curve_beyond %d\n",
           pst_laxity_curve(&cap, PST_DOF_IR, 30, torques, PST_CURVE_MAX_POINTS + 1, angles, status));
    /* 17 points: within the default limit, beyond the user file's */
    printf("curve_17 %d\n", pst_laxity_curve(&cap, PST_DOF_IR, 30, torques, 17, angles, status));

    for (i = 0; i <= PST_CALIB_MAX_OBS; i++) {
        obs[i].dof = PST_DOF_IR;
        obs[i].flexion_deg = 30;
        obs[i].torque_Nm = 1;
        obs[i].angle_deg = 10;
    }
    printf("calibrate_beyond %d\n",
           pst_calibrate(&g, &p, obs, PST_CALIB_MAX_OBS + 1, NULL, &cwork, &cres, NULL));

    if ((rc = pst_whatif_default_set(&im, alts, PST_WHATIF_MAX, &n)) != PST_OK) {
        printf("whatif_default_set failed %d\n", rc);
        return 1;
    }
    for (i = n; i <= PST_WHATIF_MAX; i++) alts[i] = alts[0]; /* the baseline again */
    printf("whatif_beyond %d\n",
           pst_whatif_eval(&p, &g, PST_SIDE_RIGHT, &im, alts, PST_WHATIF_MAX + 1, wres, order, &wwork));
    /* 25 alternatives: within the default limit, beyond the user file's */
    printf("whatif_25 %d\n", pst_whatif_eval(&p, &g, PST_SIDE_RIGHT, &im, alts, 25, wres, order, &wwork));

    rc = pst_envelope_map_eval(&icap, &im, PST_MAP_THRESHOLD_NM, &map);
    if (pst_map_flexion_deg(PST_MAP_FLEXIONS - 1, &gf) != PST_OK ||
        pst_map_adduction_deg(PST_MAP_ADDUCTIONS - 1, &ga) != PST_OK)
        return 1;
    printf("map %d last cell flexion %g adduction %g\n", rc, (double)gf, (double)ga);
    /* the cell at flexion 30, adduction 0 exists in both grids: same result */
    for (i = 0; i < PST_MAP_FLEXIONS; i++)
        for (j = 0; j < PST_MAP_ADDUCTIONS; j++)
            if (pst_map_flexion_deg((int)i, &gf) == PST_OK && pst_map_adduction_deg(j, &ga) == PST_OK &&
                gf == 30 && ga == 0)
                printf("cell f30 a0 %.6g %.6g %d\n", (double)map.cell[i][j][0].capsule_deg,
                       (double)map.cell[i][j][0].impingement_deg, map.cell[i][j][0].protection);

    /* the shipped regression in a larger capacity predicts the same */
    if (pst_laxity_metrics_eval(&cap, &m) != PST_OK) {
        printf("metrics failed\n");
        return 1;
    }
    rc = pst_predict(1, m.angle_deg, scores, &pred);
    printf("predict %d", rc);
    for (j = 0; j < PST_SECTORS; j++)
        printf(" %.6g %.6g", (double)pred.params.stiffness[j], (double)pred.params.prestrain[j]);
    printf("\n");
    return 0;
}
