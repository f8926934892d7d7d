/* SPDX-License-Identifier: BSD-3-Clause */
/* probe.c - a small user program of pst: prints the linked library's version,
 * ABI sizes and the results of the public calls, one "key values..." line each,
 * with %.17g so two builds can be compared exactly.
 * Built against the installed copy (test_install.sh), against the single-file
 * build (test_single.sh) and read by the ctypes test (tests/ctypes).
 * New modules add a print_* function and a line in main. */
#include <stdio.h>

#include <pst.h>

static int print_abi(void)
{
    int k, rc = PST_ABI_CHECK();
    printf("version %s\n", pst_version_string());
    printf("abi %d %d\n", pst_abi_version(), rc);
    for (k = 0; k < PST_ABI_SIZES_COUNT; k++) printf("sizeof %d %lu\n", k, pst_abi_sizeof(k));
    return rc;
}

/* shape-model scores of the geometry and prediction lines (tests/ctypes uses the same) */
static const pst_real probe_scores[PST_SHAPE_MODES] = {PST_R(0.5), PST_R(-1.0), PST_R(0.25),
                                                       PST_R(1.5)};

static int print_laxity(const pst_capsule *capsule, pst_laxity_metrics *m)
{
    int i, rc = pst_laxity_metrics_eval(capsule, m);
    if (rc != PST_OK) return rc;
    for (i = 0; i < PST_METRIC_COUNT; i++)
        printf("metric %d %.17g %d\n", i, (double)m->angle_deg[i], m->status[i]);
    return PST_OK;
}

static void print_ellipse(const pst_ellipse *e)
{
    printf(" %.17g %.17g %.17g %.17g %.17g %.17g %.17g", (double)e->centre[0], (double)e->centre[1],
           (double)e->centre[2], (double)e->inclination_deg, (double)e->version_deg,
           (double)e->semi_ref, (double)e->semi_perp);
}

/* "geometry rim(7) femoral(7) wrap_diameter" for probe_scores, 38 mm */
static int print_shape_geometry(void)
{
    pst_geometry g;
    int rc = pst_shape_geometry(probe_scores, PST_R(38.0), &g);
    if (rc != PST_OK) return rc;
    printf("geometry");
    print_ellipse(&g.rim);
    print_ellipse(&g.femoral);
    printf(" %.17g\n", (double)g.wrap_diameter);
    return PST_OK;
}

/* "predict SET k1..k6 p1..p6 twist convention n_extrapolated n_out_of_bounds
 * extrapolated[36] out_of_bounds[12]": the nominal capsule's 40 metrics with probe_scores */
static int print_prediction(const pst_laxity_metrics *m, int set)
{
    pst_prediction p;
    int j, rc = pst_predict(set, m->angle_deg, probe_scores, &p);
    if (rc != PST_OK) return rc;
    printf("predict %d", set);
    for (j = 0; j < PST_SECTORS; j++) printf(" %.17g", (double)p.params.stiffness[j]);
    for (j = 0; j < PST_SECTORS; j++) printf(" %.17g", (double)p.params.prestrain[j]);
    printf(" %.17g %d %d %d", (double)p.params.twist_deg, p.params.convention, p.n_extrapolated,
           p.n_out_of_bounds);
    for (j = 0; j < PST_PREDICT_MAX_TERMS; j++) printf(" %d", p.extrapolated[j]);
    for (j = 0; j < PST_PREDICT_OUTPUTS; j++) printf(" %d", p.out_of_bounds[j]);
    printf("\n");
    return PST_OK;
}

static int print_load(const pst_capsule *capsule)
{
    pst_pose pose = {PST_R(90.0), PST_R(0.0), PST_R(20.0)};
    pst_capsule_load l;
    int rc = pst_capsule_load_at(capsule, &pose, &l);
    if (rc != PST_OK) return rc;
    printf("load %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", (double)l.flexion_Nm,
           (double)l.adduction_Nm, (double)l.internal_rotation_Nm, (double)l.moment_Nm[0],
           (double)l.moment_Nm[1], (double)l.moment_Nm[2], (double)l.energy_J,
           (double)l.max_tension_N);
    return PST_OK;
}

/* the nominal specimen's shape (PC scores 0): the predicted capsule of the
 * envelope lines, as in port/firmware/main.c */
static const pst_real zero_scores[PST_SHAPE_MODES] = {PST_R(0.0), PST_R(0.0), PST_R(0.0),
                                                      PST_R(0.0)};

/* "envelope WHICH M capsule_limit impingement margin torque_at_impingement
 * torques_at_impingement(3) sector_forces(6) torque_at_profile_end capsule_status
 * impingement_status margin_kind feature" for both manoeuvres (M 0 anterior,
 * 1 posterior) of `calibrated` on pst_implant_nominal; WHICH names the capsule */
static int print_envelope(const char *which, const pst_capsule *calibrated)
{
    static pst_capsule on_implant;
    pst_implant implant;
    pst_manoeuvre_result r;
    int m, j, rc;
    pst_implant_nominal(&implant);
    if ((rc = pst_implant_capsule(calibrated, &implant, &on_implant)) != PST_OK) return rc;
    for (m = PST_MANOEUVRE_ANTERIOR; m <= PST_MANOEUVRE_POSTERIOR; m++) {
        if ((rc = pst_manoeuvre_eval(&on_implant, &implant, (pst_manoeuvre)m, &r)) != PST_OK) return rc;
        printf("envelope %s %d %.17g %.17g %.17g %.17g", which, m, (double)r.capsule_limit_deg,
               (double)r.impingement_deg, (double)r.margin_deg, (double)r.torque_at_impingement_Nm);
        for (j = 0; j < 3; j++) printf(" %.17g", (double)r.torques_at_impingement_Nm[j]);
        for (j = 0; j < PST_SECTORS; j++) printf(" %.17g", (double)r.sector_forces_N[j]);
        printf(" %.17g %d %d %d %d\n", (double)r.torque_at_profile_end_Nm, r.capsule_status,
               r.impingement_status, r.margin_kind, r.feature);
    }
    return PST_OK;
}

/* the envelope of the nominal capsule, then of the capsule predicted (set 1,
 * scores 0) from the nominal capsule's metrics, on the nominal geometry */
static int print_envelopes(const pst_capsule *nominal, const pst_laxity_metrics *m)
{
    static pst_capsule predicted;
    pst_prediction p;
    pst_geometry g;
    int rc;
    if ((rc = print_envelope("nominal", nominal)) != PST_OK) return rc;
    if ((rc = pst_predict(1, m->angle_deg, zero_scores, &p)) != PST_OK) return rc;
    pst_geometry_nominal(&g);
    if ((rc = pst_capsule_init(&predicted, &p.params, &g, PST_SIDE_RIGHT)) != PST_OK) return rc;
    return print_envelope("predicted", &predicted);
}

int main(void)
{
    static pst_capsule capsule;
    pst_capsule_params params;
    pst_geometry geometry;
    pst_laxity_metrics metrics;
    int rc;
    if ((rc = print_abi()) != PST_OK) goto fail;
    pst_geometry_nominal(&geometry);
    pst_capsule_params_nominal(&params);
    if ((rc = pst_capsule_init(&capsule, &params, &geometry, PST_SIDE_RIGHT)) != PST_OK) goto fail;
    if ((rc = print_laxity(&capsule, &metrics)) != PST_OK) goto fail;
    if ((rc = print_load(&capsule)) != PST_OK) goto fail;
    if ((rc = print_shape_geometry()) != PST_OK) goto fail;
    if ((rc = print_prediction(&metrics, 1)) != PST_OK) goto fail;
    if ((rc = print_prediction(&metrics, 8)) != PST_OK) goto fail;
    if ((rc = print_envelopes(&capsule, &metrics)) != PST_OK) goto fail;
    return 0;
fail:
    fprintf(stderr, "probe: %s\n", pst_strerror(rc));
    return 1;
}
