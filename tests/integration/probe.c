/* probe.c - a small user program of pst: prints the linked library's version,
 * ABI sizes and the results of the public calls, one "key values..." line each,
 * with %.17g so two builds can be compared exactly.
 * Built against the installed copy (test_install.sh), against the single-file
 * build (test_single.sh) and read by the ctypes test (tests/ctypes).
 * New modules (envelope) add a print_* function and a line in main. */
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
    /* TODO(envelope): print_envelope() here */
    return 0;
fail:
    fprintf(stderr, "probe: %s\n", pst_strerror(rc));
    return 1;
}
