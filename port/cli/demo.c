/* SPDX-License-Identifier: BSD-3-Clause */
/* demo.c - `pst demo`: the main job on a built-in example, in the order a
 * surgical team meets it: measured laxity -> predicted capsule with its
 * self-check -> calibrated capsule with its uncertainty -> the dislocation
 * envelope decision with both margins -> the one change that would help most.
 * The research checks (population, Table 4.1/4.2 comparisons) are `pst
 * validate`, `pst population` and `pst shape`. */
#include "demo.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cmd_envelope.h"
#include "implant_file.h"
#include "output.h"
#include "pst.h"

#define DEMO_TORQUE_INDEX 1 /* pst_metric_torque_Nm[1] = 5 N*m */
#define DEMO_SET 1
#define DEMO_NOISE_DEG 0.3  /* the example's measurement scatter, degrees */

/* The built-in patient: a right hip whose capsule differs from the population
 * mean (Table 4.2) by up to about 1 SD; its laxity, with a fixed scatter of
 * +-DEMO_NOISE_DEG, is the example's "measurement". */
static const double demo_k[PST_SECTORS] = {55.0, 62.3, 58.3, 66.0, 78.0, 46.0};
static const double demo_p[PST_SECTORS] = {1.01, 0.71, 0.62, 0.60, 0.50, 0.55};

typedef struct demo_state {
    pst_geometry geometry;
    pst_real measured[PST_METRIC_COUNT];
    pst_prediction prediction;
    pst_prediction_check check;
    pst_calibrate_result fit;
    pst_implant implant;
    pst_manoeuvre_result man[2];
    pst_alternative alts[PST_WHATIF_DEFAULT_MAX];
    pst_whatif_result whatif[PST_WHATIF_DEFAULT_MAX];
    unsigned order[PST_WHATIF_DEFAULT_MAX], n_alts;
    pst_capsule capsule, on_implant;
    pst_calibrate_work calib_work;
    pst_whatif_work whatif_work;
} demo_state;
static demo_state st; /* large: static, not on the stack */

static int fail(const char *stage, int rc)
{
    cli_error("demo: %s: %s", stage, pst_strerror(rc));
    return CLI_EXIT_DATA;
}

static int measure(void)
{
    pst_capsule_params p;
    pst_laxity_metrics m;
    int s, i, rc;
    pst_capsule_params_nominal(&p);
    for (s = 0; s < PST_SECTORS; s++) {
        p.stiffness[s] = (pst_real)demo_k[s];
        p.prestrain[s] = (pst_real)demo_p[s];
    }
    pst_geometry_nominal(&st.geometry);
    if ((rc = pst_capsule_init(&st.capsule, &p, &st.geometry, PST_SIDE_RIGHT)) != PST_OK ||
        (rc = pst_laxity_metrics_eval(&st.capsule, &m)) != PST_OK)
        return rc;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        if (m.status[i] != PST_OK) return PST_E_UNREACHED;
        st.measured[i] = m.angle_deg[i] + (pst_real)(DEMO_NOISE_DEG * sin(7.0 * (double)i));
    }
    return PST_OK;
}

static int predict_and_calibrate(void)
{
    pst_real zero[PST_SHAPE_MODES] = {0, 0, 0, 0};
    pst_observation obs[PST_METRIC_COUNT];
    pst_calibrate_options opt;
    pst_capsule_params start;
    int i, rc;
    if ((rc = pst_predict(DEMO_SET, st.measured, zero, &st.prediction)) != PST_OK) return rc;
    if ((rc = pst_predict_check(DEMO_SET, st.measured, zero, &st.prediction, &st.capsule,
                                &st.check)) != PST_OK)
        return rc;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        obs[i].dof = i / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES);
        obs[i].flexion_deg = pst_metric_flexion_deg[i / PST_METRIC_TORQUES % PST_METRIC_FLEXIONS];
        obs[i].torque_Nm = pst_metric_torque_Nm[i % PST_METRIC_TORQUES];
        obs[i].angle_deg = st.measured[i];
    }
    memset(&opt, 0, sizeof opt);
    opt.side = PST_SIDE_RIGHT;
    start = st.prediction.params;
    if (st.prediction.n_out_of_bounds > 0) pst_capsule_params_nominal(&start);
    rc = pst_calibrate(&st.geometry, &start, obs, PST_METRIC_COUNT, &opt, &st.calib_work, &st.fit, NULL);
    if (rc != PST_OK && st.prediction.n_out_of_bounds == 0) { /* the nominal start then */
        pst_capsule_params_nominal(&start);
        rc = pst_calibrate(&st.geometry, &start, obs, PST_METRIC_COUNT, &opt, &st.calib_work,
                           &st.fit, NULL);
    }
    return rc;
}

static int envelope(void)
{
    int k, rc;
    pst_implant_nominal(&st.implant);
    if ((rc = pst_capsule_init(&st.capsule, &st.fit.params, &st.geometry, PST_SIDE_RIGHT)) != PST_OK ||
        (rc = pst_implant_capsule(&st.capsule, &st.implant, &st.on_implant)) != PST_OK)
        return rc;
    for (k = 0; k < 2; k++)
        if ((rc = pst_manoeuvre_eval(&st.on_implant, &st.implant, (pst_manoeuvre)k, &st.man[k])) != PST_OK)
            return rc;
    if ((rc = pst_whatif_default_set(&st.implant, st.alts, PST_WHATIF_DEFAULT_MAX, &st.n_alts)) != PST_OK)
        return rc;
    return pst_whatif_eval(&st.fit.params, &st.geometry, PST_SIDE_RIGHT, &st.implant, st.alts,
                           st.n_alts, st.whatif, st.order, &st.whatif_work);
}

static const char *dof_label(int dof)
{
    static const char *const label[PST_DOF_COUNT] = {"IR", "ER", "Ad", "Ab"};
    return label[dof];
}

static void print_measured(void)
{
    int d, f;
    printf("1. Measured laxity (built-in example: a right hip, each dof at 0-90 deg flexion and\n"
           "   1 and 5 N*m; `pst simulate` or a lab's own pst-measured v1 file in real use)\n"
           "   at %g N*m, degrees  flexion:", (double)pst_metric_torque_Nm[DEMO_TORQUE_INDEX]);
    for (f = 0; f < PST_METRIC_FLEXIONS; f++) printf("%7g", (double)pst_metric_flexion_deg[f]);
    printf("\n");
    for (d = 0; d < PST_DOF_COUNT; d++) {
        printf("  %-2s %26s", dof_label(d), "");
        for (f = 0; f < PST_METRIC_FLEXIONS; f++)
            printf("%7.1f", (double)st.measured[(d * PST_METRIC_FLEXIONS + f) * PST_METRIC_TORQUES +
                                                DEMO_TORQUE_INDEX]);
        printf("\n");
    }
}

static void print_params_row(const char *label, const pst_capsule_params *p)
{
    int s;
    printf("   %-22s k (N/mm)", label);
    for (s = 0; s < PST_SECTORS; s++) printf("%7.1f", (double)p->stiffness[s]);
    printf("\n   %-22s p       ", "");
    for (s = 0; s < PST_SECTORS; s++) printf("%7.3f", (double)p->prestrain[s]);
    printf("\n");
}

static void print_prediction(void)
{
    const pst_prediction_check *c = &st.check;
    int o;
    printf("\n2. Predicted capsule (regression, training set %d: one multiply-add per term)\n"
           "   sector                          1      2      3      4      5      6\n", DEMO_SET);
    print_params_row("predicted", &st.prediction.params);
    if (c->buildable)
        printf("   self-check: the predicted capsule re-simulated reproduces the measurement to\n"
               "   %.2f deg RMS over %d metrics: %s (flagged above %g deg)\n", (double)c->rms_deg,
               c->n_compared, c->unreliable ? "UNRELIABLE, calibrate" : "consistent",
               (double)PST_PREDICT_CHECK_RMS_DEG);
    else
        printf("   self-check: UNRELIABLE (a parameter outside the physiological range): calibrate\n");
    if (c->n_uninformed > 0) {
        printf("   not informed by this laxity (the population prior):");
        for (o = 0; o < PST_PREDICT_OUTPUTS; o++)
            if (c->uninformed[o]) printf(" %c%d", o < PST_SECTORS ? 'k' : 'p', o % PST_SECTORS + 1);
        printf("\n");
    }
}

static void print_calibration(void)
{
    const pst_calibrate_result *r = &st.fit;
    int j;
    printf("\n3. Calibrated capsule (fitted to all %d measurements from the prediction)\n"
           "   laxity RMSE %.2f deg; 95%% intervals:\n", r->n_obs, (double)r->rmse_deg);
    for (j = 0; j < 2 * PST_SECTORS; j++) {
        double v = j < PST_SECTORS ? (double)r->params.stiffness[j]
                                   : (double)r->params.prestrain[j - PST_SECTORS];
        double h = (double)r->interval_factor * (double)r->std_error[j];
        printf("   %c%d %9.3f %-5s", j < PST_SECTORS ? 'k' : 'p', j % PST_SECTORS + 1, v,
               j < PST_SECTORS ? "N/mm" : "");
        if (r->determined[j] == PST_CALIB_DETERMINED) printf(" +- %.3f\n", h);
        else printf(" not pinned by these measurements (the population's spread remains)\n");
    }
    printf("   the measurement that would pin it best next: %s %s at %g deg flexion\n",
           r->next.kind ? "the whole curve" : "one point", pst_dof_name((pst_dof)r->next.dof),
           (double)r->next.flexion_deg);
}

static void print_margin(const char *name, const pst_manoeuvre_result *m)
{
    int d = envelope_decision(m);
    printf("   %-9s ", name);
    if (m->margin_kind == PST_MARGIN_NONE) printf("neither event within %d deg: no decision\n",
                                                  PST_PATH_SPAN_DEG);
    else if (m->margin_kind == PST_MARGIN_AT_MOST)
        printf("the capsule never holds 10 N*m: AT RISK\n");
    else
        printf("capsule holds 10 N*m at %.1f deg, the neck impinges at %.1f deg: margin %+.1f deg, %s\n",
               (double)m->capsule_limit_deg, (double)m->impingement_deg, (double)m->margin_deg,
               d > 0 ? "protected" : "AT RISK");
}

static const char *decision_text(int d0, int d1)
{
    if (d0 > 0 && d1 > 0)
        return "INSIDE THE ENVELOPE (the capsule is taut before impingement in both manoeuvres)";
    if (d0 == 0) return d1 == 0 ? "AT RISK in both manoeuvres" : "AT RISK on the anterior manoeuvre";
    if (d1 == 0) return "AT RISK on the posterior manoeuvre";
    return "NO DECISION";
}

static void print_decision(void)
{
    const pst_whatif_result *best = &st.whatif[st.order[0]];
    int d0 = envelope_decision(&st.man[0]), d1 = envelope_decision(&st.man[1]);
    char desc[96];
    printf("\n4. Dislocation envelope on the planned implant (`pst implant`: %s liner, cup %g/%g deg)\n",
           imp_liner_name(st.implant.liner), (double)st.implant.cup_inclination_deg,
           (double)st.implant.cup_anteversion_deg);
    print_margin("anterior", &st.man[0]);
    print_margin("posterior", &st.man[1]);
    printf("   Decision: %s\n", decision_text(d0, d1));
    envelope_describe_alt(desc, sizeof desc, &st.alts[st.order[0]], &st.implant);
    printf("\n5. What would change it (`pst whatif`: %u one-change alternatives, ranked by the\n"
           "   worse manoeuvre's margin)\n", st.n_alts);
    if (best->status != PST_OK || st.alts[st.order[0]].kind == PST_ALT_BASELINE)
        printf("   no single change does better than the plan as given\n");
    else
        printf("   best: %s -> anterior %+.1f, posterior %+.1f deg; %s\n", desc,
               (double)best->manoeuvre[0].margin_deg, (double)best->manoeuvre[1].margin_deg,
               envelope_decision(&best->manoeuvre[0]) > 0 && envelope_decision(&best->manoeuvre[1]) > 0
                   ? "inside the envelope" : "still at risk");
}

int demo_run(void)
{
    int rc;
    if ((rc = measure()) != PST_OK) return fail("the example's laxity", rc);
    if ((rc = predict_and_calibrate()) != PST_OK) return fail("prediction and calibration", rc);
    if ((rc = envelope()) != PST_OK) return fail("envelope", rc);
    printf("pst %s - from measured hip laxity to a dislocation decision\n\n", pst_version_string());
    print_measured();
    print_prediction();
    print_calibration();
    print_decision();
    printf("\nThe same steps on files: pst predict, pst calibrate --format params, pst envelope,\n"
           "pst whatif. Research checks: pst validate, pst population, pst shape.\n");
    return CLI_EXIT_OK;
}
