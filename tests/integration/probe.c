/* probe.c - a small user program of pst: prints the linked library's version,
 * ABI sizes and the results of the public calls, one "key values..." line each,
 * with %.17g so two builds can be compared exactly.
 * Built against the installed copy (test_install.sh), against the single-file
 * build (test_single.sh) and read by the ctypes test (tests/ctypes).
 * New modules (prediction, envelope) add a print_* function and a line in main. */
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

static int print_laxity(const pst_capsule *capsule)
{
    pst_laxity_metrics m;
    int i, rc = pst_laxity_metrics_eval(capsule, &m);
    if (rc != PST_OK) return rc;
    for (i = 0; i < PST_METRIC_COUNT; i++)
        printf("metric %d %.17g %d\n", i, (double)m.angle_deg[i], m.status[i]);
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
    int rc;
    if ((rc = print_abi()) != PST_OK) goto fail;
    pst_geometry_nominal(&geometry);
    pst_capsule_params_nominal(&params);
    if ((rc = pst_capsule_init(&capsule, &params, &geometry, PST_SIDE_RIGHT)) != PST_OK) goto fail;
    if ((rc = print_laxity(&capsule)) != PST_OK) goto fail;
    if ((rc = print_load(&capsule)) != PST_OK) goto fail;
    /* TODO(prediction, envelope): print_prediction(), print_envelope() here */
    return 0;
fail:
    fprintf(stderr, "probe: %s\n", pst_strerror(rc));
    return 1;
}
