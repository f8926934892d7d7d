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
