/* guide_example.c - the calls of docs/guide.md, "from measured laxity to a
 * dislocation-envelope decision", as one program. Compiled and run by
 * tests/integration/test_guide.sh against the build tree, so the guide's code
 * cannot rot. Steps marked PLACEHOLDER wait for the prediction, calibration
 * and envelope modules. */
#include <stdio.h>

#include <pst.h>

/* what navigation measured: IR at 90 deg flexion under 1 and 5 N*m (degrees) */
static const pst_real measured_torque_Nm[2] = {PST_R(1.0), PST_R(5.0)};
static const pst_real measured_ir90_deg[2] = {PST_R(2.0), PST_R(24.0)};

int main(void)
{
    static pst_capsule capsule; /* 4912 B (double): static or caller-owned, never heap */
    pst_capsule_params params;
    pst_geometry geometry;
    pst_real model_deg[2], torque_Nm;
    int status[2], i, rc;

    /* step 0: the library the program loaded is the one it was compiled for */
    if ((rc = PST_ABI_CHECK()) != PST_OK) goto fail;

    /* step 1: parameters and geometry.
     * PLACEHOLDER (prediction branch): from the patient's shape-model scores,
     * e.g. pst_predict(...) / pst_geometry_from_pcs(...); until then the nominal specimen */
    pst_geometry_nominal(&geometry);
    pst_capsule_params_nominal(&params);
    geometry.wrap_diameter = PST_R(38.0); /* the implanted head or dual-mobility liner, mm */

    /* step 2: the capsule */
    if ((rc = pst_capsule_init(&capsule, &params, &geometry, PST_SIDE_RIGHT)) != PST_OK) goto fail;

    /* step 3: the model's laxity under the measured conditions */
    rc = pst_laxity_curve(&capsule, PST_DOF_IR, PST_R(90.0), measured_torque_Nm, 2, model_deg, status);
    if (rc != PST_OK) goto fail;
    for (i = 0; i < 2; i++) {
        if (status[i] != PST_OK) {
            printf("IR 90 at %.0f N*m: %s\n", (double)measured_torque_Nm[i], pst_strerror(status[i]));
            continue;
        }
        printf("IR 90 at %.0f N*m: model %.2f deg, measured %.2f deg, residual %+.2f deg\n",
               (double)measured_torque_Nm[i], (double)model_deg[i], (double)measured_ir90_deg[i],
               (double)(model_deg[i] - measured_ir90_deg[i]));
    }

    /* step 4: PLACEHOLDER (calibration branch): fit params to the measured
     * laxity, then pst_capsule_init again with the calibrated params. */

    /* step 5: how much the capsule resists at the measured end of range */
    rc = pst_dof_restoring_torque(&capsule, PST_DOF_IR, PST_R(90.0), measured_ir90_deg[1], &torque_Nm);
    if (rc != PST_OK) goto fail;
    printf("capsule torque resisting IR at 90 deg flexion, %.1f deg IR: %.2f N*m\n",
           (double)measured_ir90_deg[1], (double)torque_Nm);

    /* step 6: PLACEHOLDER (envelope branch): the dislocation-envelope decision,
     * e.g. pst_envelope_...(&capsule, ...) -> inside / outside the envelope. */
    printf("decision: envelope check not in this build (placeholder)\n");
    return 0;
fail:
    fprintf(stderr, "guide_example: %s\n", pst_strerror(rc));
    return 1;
}
