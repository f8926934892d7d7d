/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware_decision.c - a minimal firmware-style use of pst: fixed memory (every
 * object static, no heap), one status check per call, no stdio but one
 * report function a console would replace by its own display or log.
 *
 * Job: from the 40 laxity metrics a navigation system measured (here: a
 * built-in table), predict the capsule, check the prediction (fall back to the
 * population mean when the self-check flags it), and give the dislocation
 * decision on the planned implant.
 *
 *   make examples && build/double/examples/firmware_decision
 */
#include <stdio.h>

#include "pst.h"

static pst_capsule capsule, on_implant; /* 4912 B each in double; no heap */
static pst_laxity_metrics measured;

static void report(const char *what, double value) { printf("%-34s %8.2f\n", what, value); }

/* The "measurement": a hip somewhat stiffer than average, simulated. */
static int measure(const pst_geometry *g)
{
    pst_capsule_params p;
    pst_capsule_params_nominal(&p);
    p.stiffness[0] = PST_R(70.0);
    p.prestrain[4] = PST_R(0.52);
    if (pst_capsule_init(&capsule, &p, g, PST_SIDE_RIGHT) != PST_OK) return -1;
    return pst_laxity_metrics_eval(&capsule, &measured) == PST_OK ? 0 : -1;
}

int main(void)
{
    static const pst_real scores[PST_SHAPE_MODES] = {0, 0, 0, 0};
    pst_geometry g;
    pst_prediction pred;
    pst_prediction_check chk;
    pst_capsule_params use;
    pst_implant implant;
    pst_manoeuvre_result man[2];
    int k, inside = 1;
    if (PST_ABI_CHECK() != PST_OK) return 1;
    pst_geometry_nominal(&g);
    if (measure(&g) != 0) return 1;
    if (pst_predict(1, measured.angle_deg, scores, &pred) != PST_OK) return 1;
    if (pst_predict_check(1, measured.angle_deg, scores, &pred, &capsule, &chk) != PST_OK) return 1;
    report("self-check residual, deg RMS", (double)chk.rms_deg);
    report("prediction unreliable (0/1)", (double)chk.unreliable);
    use = pred.params;
    if (chk.unreliable) pst_capsule_params_nominal(&use); /* a console would calibrate here */
    pst_implant_nominal(&implant);
    if (pst_capsule_init(&capsule, &use, &g, PST_SIDE_RIGHT) != PST_OK ||
        pst_implant_capsule(&capsule, &implant, &on_implant) != PST_OK)
        return 1;
    for (k = 0; k < 2; k++) {
        if (pst_manoeuvre_eval(&on_implant, &implant, (pst_manoeuvre)k, &man[k]) != PST_OK) return 1;
        report(k ? "posterior margin, deg" : "anterior margin, deg", (double)man[k].margin_deg);
        if (!((man[k].margin_kind == PST_MARGIN_EXACT && man[k].margin_deg > PST_R(0.0)) ||
              man[k].margin_kind == PST_MARGIN_AT_LEAST))
            inside = 0;
    }
    report("decision: inside the envelope (0/1)", (double)inside);
    return 0;
}
