/* SPDX-License-Identifier: BSD-3-Clause */
/* guide_example.c - the calls of docs/guide.md, "from measured laxity to a
 * dislocation-envelope decision", as one program. Compiled and run by
 * tests/integration/test_guide.sh against the build tree, so the guide's code
 * cannot rot. */
#include <stdio.h>

#include <pst.h>

/* the patient's shape-model scores (from the segmented CT), SDs */
static const pst_real scores[PST_SHAPE_MODES] = {PST_R(0.8), PST_R(-0.5), PST_R(0.3), PST_R(0.0)};

/* what navigation measured: IR and ER at 0 and 90 deg flexion under 1 and 5 N*m,
 * degrees from neutral: the 8 metrics of training set 8 */
static const pst_observation measured[8] = {
    {PST_DOF_IR, PST_R(0.0), PST_R(1.0), PST_R(25.1)},  {PST_DOF_IR, PST_R(0.0), PST_R(5.0), PST_R(34.3)},
    {PST_DOF_IR, PST_R(90.0), PST_R(1.0), PST_R(-1.6)}, {PST_DOF_IR, PST_R(90.0), PST_R(5.0), PST_R(23.4)},
    {PST_DOF_ER, PST_R(0.0), PST_R(1.0), PST_R(16.8)},  {PST_DOF_ER, PST_R(0.0), PST_R(5.0), PST_R(30.5)},
    {PST_DOF_ER, PST_R(90.0), PST_R(1.0), PST_R(28.7)}, {PST_DOF_ER, PST_R(90.0), PST_R(5.0), PST_R(39.5)}};

/* index of a point in the 40-metric grid: (dof * 5 + flexion index) * 2 + torque index */
static int metric_index(const pst_observation *o)
{
    int f, t = o->torque_Nm > PST_R(1.0) ? 1 : 0;
    for (f = 0; f < PST_METRIC_FLEXIONS; f++)
        if (pst_metric_flexion_deg[f] == o->flexion_deg) break;
    return (o->dof * PST_METRIC_FLEXIONS + f) * PST_METRIC_TORQUES + t;
}

static int print_ir90(const pst_capsule *capsule, const char *when)
{
    static const pst_real torque_Nm[2] = {PST_R(1.0), PST_R(5.0)};
    pst_real model_deg[2];
    int status[2], i;
    int rc = pst_laxity_curve(capsule, PST_DOF_IR, PST_R(90.0), torque_Nm, 2, model_deg, status);
    if (rc != PST_OK) return rc;
    for (i = 0; i < 2; i++) {
        if (status[i] != PST_OK) {
            printf("%s: IR 90 at %.0f N*m: %s\n", when, (double)torque_Nm[i], pst_strerror(status[i]));
            continue;
        }
        printf("%s: IR 90 at %.0f N*m: model %.1f deg, measured %.1f deg, residual %+.1f deg\n", when,
               (double)torque_Nm[i], (double)model_deg[i], (double)measured[2 + i].angle_deg,
               (double)(model_deg[i] - measured[2 + i].angle_deg));
    }
    return PST_OK;
}

int main(void)
{
    static pst_capsule capsule;          /* 4912 B (double): static or caller-owned, never heap */
    static pst_calibrate_work work;      /* 63664 B (double) of scratch */
    static pst_calibrate_result result;  /* 5184 B (double) */
    pst_geometry geometry;
    pst_prediction prediction;
    pst_capsule_params start;
    pst_real laxity_deg[PST_METRIC_COUNT] = {0}, torque_Nm;
    unsigned i, bad = 0;
    int j, rc, determined = 0;

    /* step 0: the library the program loaded is the one it was compiled for */
    if ((rc = PST_ABI_CHECK()) != PST_OK) goto fail;

    /* step 1: geometry from the shape model, the implanted head's diameter */
    if ((rc = pst_shape_geometry(scores, PST_R(38.0), &geometry)) != PST_OK) goto fail;

    /* step 2: capsule parameters from the measured laxity (regression, set 8) */
    for (i = 0; i < 8; i++) laxity_deg[metric_index(&measured[i])] = measured[i].angle_deg;
    if ((rc = pst_predict(8, laxity_deg, scores, &prediction)) != PST_OK) goto fail;
    printf("predicted: k1 %.1f N/mm, p1 %.3f; %d terms extrapolated, %d params out of bounds\n",
           (double)prediction.params.stiffness[0], (double)prediction.params.prestrain[0],
           prediction.n_extrapolated, prediction.n_out_of_bounds);
    start = prediction.params;
    if (prediction.n_out_of_bounds > 0) pst_capsule_params_nominal(&start); /* never clamped */

    /* step 3: the capsule, and the model against the measurement */
    if ((rc = pst_capsule_init(&capsule, &start, &geometry, PST_SIDE_RIGHT)) != PST_OK) goto fail;
    if ((rc = print_ir90(&capsule, "predicted")) != PST_OK) goto fail;

    /* step 4: calibrate to the measured points, starting from the prediction */
    rc = pst_calibrate(&geometry, &start, measured, 8, NULL, &work, &result, &bad);
    if (rc != PST_OK) {
        fprintf(stderr, "guide_example: pst_calibrate: observation %u\n", bad);
        goto fail;
    }
    for (j = 0; j < PST_CALIB_PARAMS; j++)
        if (result.determined[j] == PST_CALIB_DETERMINED) determined++;
    printf("calibrated: rmse %.2f -> %.2f deg, %d of %d parameters determined\n",
           (double)result.start_rmse_deg, (double)result.rmse_deg, determined, result.n_params);
    printf("next measurement: %s %s at %.0f deg flexion up to %.0f N*m\n",
           result.next.kind == 1 ? "curve" : "metric", pst_dof_name((pst_dof)result.next.dof),
           (double)result.next.flexion_deg, (double)result.next.torque_Nm);
    if ((rc = pst_capsule_init(&capsule, &result.params, &geometry, PST_SIDE_RIGHT)) != PST_OK)
        goto fail;
    if ((rc = print_ir90(&capsule, "calibrated")) != PST_OK) goto fail;

    /* step 5: how much the calibrated capsule resists at the measured end of range */
    rc = pst_dof_restoring_torque(&capsule, PST_DOF_IR, PST_R(90.0), measured[3].angle_deg, &torque_Nm);
    if (rc != PST_OK) goto fail;
    printf("capsule torque resisting IR at 90 deg flexion, %.1f deg IR: %.1f N*m\n",
           (double)measured[3].angle_deg, (double)torque_Nm);

    /* step 6: the dislocation-envelope decision. The implant: documented defaults,
     * then what the plan says; the capsule put on it; both Chapter-3 manoeuvres. */
    {
        static pst_capsule on_implant; /* the capsule on the implant's bearing */
        pst_implant implant;
        pst_manoeuvre_result man[2];
        int prot[2], m;
        pst_implant_nominal(&implant);
        implant.cup_inclination_deg = PST_R(40.0); /* the planned cup, radiographic */
        implant.cup_anteversion_deg = PST_R(20.0);
        if ((rc = pst_implant_capsule(&capsule, &implant, &on_implant)) != PST_OK) goto fail;
        for (m = 0; m < 2; m++) { /* PST_MANOEUVRE_ANTERIOR, PST_MANOEUVRE_POSTERIOR */
            const pst_manoeuvre_result *r = &man[m];
            if ((rc = pst_manoeuvre_eval(&on_implant, &implant, (pst_manoeuvre)m, &man[m])) != PST_OK)
                goto fail;
            /* protected: the capsule is taut before the neck impinges (as pst_protection) */
            prot[m] = (r->margin_kind == PST_MARGIN_EXACT && r->margin_deg > PST_R(0.0)) ||
                      r->margin_kind == PST_MARGIN_AT_LEAST;
            printf("%s: capsule 10 N*m at %.2f deg, impingement at %.2f deg, margin %+.2f deg: %s\n",
                   m == PST_MANOEUVRE_ANTERIOR ? "anterior" : "posterior",
                   (double)r->capsule_limit_deg, (double)r->impingement_deg, (double)r->margin_deg,
                   r->margin_kind == PST_MARGIN_NONE ? "no decision (neither event by 60 deg)"
                   : prot[m]                         ? "protected"
                                                     : "unprotected");
        }
        if (prot[0] && prot[1])
            printf("decision: inside the envelope (capsule taut first on both manoeuvres)\n");
        else
            printf("decision: outside the envelope on the %s\n",
                   !prot[0] && !prot[1] ? "anterior and posterior manoeuvres"
                   : !prot[0]           ? "anterior manoeuvre"
                                        : "posterior manoeuvre");
    }
    return 0;
fail:
    fprintf(stderr, "guide_example: %s\n", pst_strerror(rc));
    return 1;
}
