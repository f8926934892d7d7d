/* SPDX-License-Identifier: BSD-3-Clause */
/* main.c - pst on a Cortex-M4F, as navigation firmware would use it: every
 * object in static memory (no heap), the ABI checked at start-up, the capsule
 * built, its 40 laxity metrics evaluated, the Chapter-4 regression (set 1)
 * applied to them and the dislocation envelope of the predicted capsule
 * checked, each step timed with the DWT cycle counter when the core has one.
 *
 * Output (semihosting console): "key value [unit]" lines, angles in
 * millidegrees (no printf, so no float formatting and no heap), then
 * "firmware: ok" and exit status 0. Exit status 1 when a pst call fails.
 *
 * Prediction: pst_predict(set 1, the 40 metrics, PC scores 0 = the nominal
 * specimen's shape) -> capsule params, printed as "predict k1 N mN/mm"
 * (stiffness x 1000) and "predict p1 N ppm" (pre-strain x 1e6), truncated.
 *
 * Envelope: the predicted parameters on the nominal geometry
 * (pst_capsule_init), that capsule on pst_implant_nominal (pst_implant_capsule),
 * then pst_manoeuvre_eval for the anterior and the posterior manoeuvre, each
 * call between a now() pair. Printed per manoeuvre: "envelope anterior
 * capsule N mdeg", "... impingement N mdeg", "... margin N mdeg" (truncated),
 * "... margin kind N", "... status C I" as two lines ("... capsule status",
 * "... impingement status"), "... feature N"; then "envelope decision": 1 when
 * the capsule is taut before the neck impinges on both manoeuvres (both
 * margins exact and positive), else 0. The host's float probe prints the same
 * capsule's "envelope predicted" lines (test_firmware.sh compares them). */
#include <pst.h>

#include "fw.h"

/* the whole model state: 2604 B capsule + 320 B metrics + 256 B prediction, and for
 * the envelope two more capsules (predicted, and on the implant) + 2 x 72 B results,
 * in .bss */
static pst_capsule capsule;
static pst_capsule predicted;
static pst_capsule on_implant;
static pst_implant implant;
static pst_manoeuvre_result manoeuvre[2];
static pst_laxity_metrics metrics;
static pst_capsule_params params;
static pst_geometry geometry;
static pst_prediction prediction; /* 256 B */
static const pst_real nominal_scores[PST_SHAPE_MODES] = {PST_R(0.0), PST_R(0.0), PST_R(0.0),
                                                         PST_R(0.0)};

static int have_cycles;

/* "envelope NAME WHAT" labels (no snprintf in the image) */
static void put_envelope(const char *name, const char *what, long value, const char *unit)
{
    char label[48];
    const char *parts[3] = {"envelope ", name, what};
    unsigned i = 0, k;
    for (k = 0; k < 3; k++) {
        const char *p;
        for (p = parts[k]; *p && i < sizeof label - 1; p++) label[i++] = *p;
    }
    label[i] = '\0';
    pst_fw_put_int(label, value, unit);
}

static uint32_t now(void) { return have_cycles ? pst_fw_cycles() : 0u; }

static void report_cycles(const char *what, uint32_t t0, uint32_t t1)
{
    if (have_cycles) pst_fw_put_int(what, (long)(t1 - t0), "cycles");
}

static int fail(const char *what, int rc)
{
    pst_fw_puts(what);
    pst_fw_puts(": ");
    pst_fw_puts(pst_strerror(rc));
    pst_fw_puts("\n");
    return 1;
}

int main(void)
{
    static const pst_pose pose = {PST_R(90.0), PST_R(0.0), PST_R(20.0)};
    pst_capsule_load load;
    uint32_t t0, t1;
    int i, rc, ok_count = 0;

    pst_fw_puts("pst ");
    pst_fw_puts(pst_version_string());
    pst_fw_puts(" on Cortex-M4F\n");
    if ((rc = PST_ABI_CHECK()) != PST_OK) return fail("pst_abi_check", rc);
    pst_fw_put_int("sizeof(pst_capsule)", (long)sizeof capsule, "B");

    have_cycles = pst_fw_cycles_start();
    if (!have_cycles) pst_fw_puts("dwt: CYCCNT absent or not counting (emulator?): no cycle figures\n");

    pst_geometry_nominal(&geometry);
    pst_capsule_params_nominal(&params);
    t0 = now();
    rc = pst_capsule_init(&capsule, &params, &geometry, PST_SIDE_RIGHT);
    t1 = now();
    if (rc != PST_OK) return fail("pst_capsule_init", rc);
    report_cycles("pst_capsule_init", t0, t1);

    t0 = now();
    rc = pst_capsule_load_at(&capsule, &pose, &load);
    t1 = now();
    if (rc != PST_OK) return fail("pst_capsule_load_at", rc);
    report_cycles("pst_capsule_load_at", t0, t1);
    pst_fw_put_int("load ir at 90 flex 20 ir", (long)(load.internal_rotation_Nm * PST_R(1000.0)), "mN*m");

    t0 = now();
    rc = pst_laxity_metrics_eval(&capsule, &metrics);
    t1 = now();
    if (rc != PST_OK) return fail("pst_laxity_metrics_eval", rc);
    report_cycles("pst_laxity_metrics_eval", t0, t1);

    for (i = 0; i < PST_METRIC_COUNT; i++) {
        char label[32] = "metric ";
        int d = i / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES);
        int f = (i / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS;
        int t = i % PST_METRIC_TORQUES;
        const char *name = pst_dof_name((pst_dof)d);
        label[7] = name[0];
        label[8] = name[1];
        label[9] = ' ';
        label[10] = (char)('0' + f);
        label[11] = ' ';
        label[12] = (char)('0' + t);
        label[13] = '\0';
        if (metrics.status[i] == PST_OK) {
            ok_count++;
            pst_fw_put_int(label, (long)(metrics.angle_deg[i] * PST_R(1000.0)), "mdeg");
        } else {
            pst_fw_put_int(label, (long)metrics.status[i], "status");
        }
    }
    pst_fw_put_int("metrics ok", ok_count, "of 40");

    /* the regression's capsule parameters from the metrics just computed */
    t0 = now();
    rc = pst_predict(1, metrics.angle_deg, nominal_scores, &prediction);
    t1 = now();
    if (rc != PST_OK) return fail("pst_predict", rc);
    report_cycles("pst_predict", t0, t1);
    for (i = 0; i < 2 * PST_SECTORS; i++) {
        char label[16] = "predict ";
        int s = i % PST_SECTORS;
        label[8] = i < PST_SECTORS ? 'k' : 'p';
        label[9] = (char)('1' + s);
        label[10] = '\0';
        if (i < PST_SECTORS)
            pst_fw_put_int(label, (long)(prediction.params.stiffness[s] * PST_R(1000.0)), "mN/mm");
        else
            pst_fw_put_int(label, (long)(prediction.params.prestrain[s] * PST_R(1000000.0)), "ppm");
    }
    pst_fw_put_int("predict extrapolated", prediction.n_extrapolated, "terms");
    pst_fw_put_int("predict out of bounds", prediction.n_out_of_bounds, "params");

    /* the dislocation envelope of the predicted capsule on the nominal implant */
    t0 = now();
    rc = pst_capsule_init(&predicted, &prediction.params, &geometry, PST_SIDE_RIGHT);
    t1 = now();
    if (rc != PST_OK) return fail("pst_capsule_init (predicted)", rc);
    report_cycles("pst_capsule_init (predicted)", t0, t1);

    pst_implant_nominal(&implant);
    t0 = now();
    rc = pst_implant_capsule(&predicted, &implant, &on_implant);
    t1 = now();
    if (rc != PST_OK) return fail("pst_implant_capsule", rc);
    report_cycles("pst_implant_capsule", t0, t1);

    {
        static const char *const names[2] = {"anterior", "posterior"};
        int m, protected_both = 1;
        for (m = 0; m < 2; m++) {
            const pst_manoeuvre_result *r = &manoeuvre[m];
            t0 = now();
            rc = pst_manoeuvre_eval(&on_implant, &implant, (pst_manoeuvre)m, &manoeuvre[m]);
            t1 = now();
            if (rc != PST_OK) return fail("pst_manoeuvre_eval", rc);
            report_cycles(m == 0 ? "pst_manoeuvre_eval anterior" : "pst_manoeuvre_eval posterior",
                          t0, t1);
            put_envelope(names[m], " capsule", (long)(r->capsule_limit_deg * PST_R(1000.0)), "mdeg");
            put_envelope(names[m], " impingement", (long)(r->impingement_deg * PST_R(1000.0)), "mdeg");
            put_envelope(names[m], " margin", (long)(r->margin_deg * PST_R(1000.0)), "mdeg");
            put_envelope(names[m], " margin kind", (long)r->margin_kind, "");
            put_envelope(names[m], " capsule status", (long)r->capsule_status, "");
            put_envelope(names[m], " impingement status", (long)r->impingement_status, "");
            put_envelope(names[m], " feature", (long)r->feature, "");
            if (!(r->margin_kind == PST_MARGIN_EXACT && r->margin_deg > PST_R(0.0))) protected_both = 0;
        }
        pst_fw_put_int("envelope decision", protected_both, "(1 = capsule taut first on both)");
    }
    pst_fw_put_int("stack used", (long)pst_fw_stack_used(), "B");
    pst_fw_puts("firmware: ok\n");
    return 0;
}
