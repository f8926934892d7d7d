/* SPDX-License-Identifier: BSD-3-Clause */
/* metrics_dump.c - prints, at full precision, what the library computes for a
 * fixed set of specimens: the 40 laxity metrics with their statuses, the
 * capsule load at a few poses, the regression prediction of every training
 * set, the shape-model geometry, the two manoeuvres and the envelope map on the
 * nominal implant, a calibration, and the knee's laxity protocol and
 * equilibrium solves. `make determinism` builds it at -O0 and -O2, with gcc
 * and clang, in both precisions and at an FMA-capable -march, and compares the
 * outputs (tools/compare_dump.py): bit for bit between optimisation levels,
 * compilers' -march builds and the default build.
 * Specimens: the nominal one and 24 from a fixed xorshift sequence inside the
 * Table 4.2-like ranges (no dependence on the CLI or libc's rand).
 * Line forms: "tag index value" (a real, %.17g) or "int tag index value"
 * (an integer: compared as text). */
#include <stdio.h>

#include "pst.h"

#define SPECIMENS 25

static unsigned state = 88172645u;
static double urand(void)
{
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return (double)(state >> 8) / 16777216.0;
}

static void print_real(const char *tag, int i, pst_real v)
{
    printf("%s %d %.17g\n", tag, i, (double)v);
}

static void print_int(const char *tag, int i, int v)
{
    printf("int %s %d %d\n", tag, i, v);
}

static void print_params(const char *tag, const pst_capsule_params *p)
{
    int s;
    for (s = 0; s < PST_SECTORS; s++) {
        print_real(tag, s, p->stiffness[s]);
        print_real(tag, PST_SECTORS + s, p->prestrain[s]);
    }
    print_real(tag, 2 * PST_SECTORS, p->twist_deg);
}

static void dump_loads(const pst_capsule *cap)
{
    int i;
    for (i = 0; i < 4; i++) {
        pst_pose pose;
        pst_capsule_load load;
        pose.flexion_deg = (pst_real)(-10.0 + 100.0 * urand());
        pose.adduction_deg = (pst_real)(-20.0 + 40.0 * urand());
        pose.internal_rotation_deg = (pst_real)(-40.0 + 80.0 * urand());
        if (pst_capsule_load_at(cap, &pose, &load) != PST_OK) {
            printf("error\n");
            continue;
        }
        print_real("flexion_Nm", i, load.flexion_Nm);
        print_real("adduction_Nm", i, load.adduction_Nm);
        print_real("internal_rotation_Nm", i, load.internal_rotation_Nm);
        print_real("energy_J", i, load.energy_J);
    }
}

/* every training set's prediction from the specimen's metrics, and the
 * shape-model geometry of the same scores */
static void dump_predict(const pst_laxity_metrics *m)
{
    pst_real scores[PST_SHAPE_MODES];
    pst_prediction pr;
    pst_geometry sg;
    int set, j, rc;
    for (j = 0; j < PST_SHAPE_MODES; j++) scores[j] = (pst_real)(2.0 * urand() - 1.0);
    for (set = 1; set <= PST_TRAINING_SETS; set++) {
        rc = pst_predict(set, m->angle_deg, scores, &pr);
        print_int("predict_rc", set, rc);
        if (rc == PST_OK) {
            print_params("predict_param", &pr.params);
            print_int("predict_extrapolated", set, pr.n_extrapolated);
        }
    }
    rc = pst_shape_geometry(scores, PST_R(38.0), &sg);
    print_int("shape_rc", 0, rc);
    if (rc == PST_OK) {
        print_real("shape_rim", 0, sg.rim.centre[0]);
        print_real("shape_rim", 1, sg.rim.inclination_deg);
        print_real("shape_rim", 2, sg.rim.semi_ref);
        print_real("shape_femoral", 0, sg.femoral.centre[1]);
        print_real("shape_femoral", 1, sg.femoral.version_deg);
        print_real("shape_femoral", 2, sg.femoral.semi_perp);
    }
}

/* both manoeuvres and the 5 N*m map on the nominal implant */
static void dump_envelope(const pst_capsule *cap)
{
    static pst_capsule implanted;
    static pst_envelope_map map;
    pst_implant im;
    pst_manoeuvre_result r;
    int w, i, j, d, rc;
    pst_implant_nominal(&im);
    rc = pst_implant_capsule(cap, &im, &implanted);
    print_int("implant_rc", 0, rc);
    if (rc != PST_OK) return;
    for (w = 0; w < 2; w++) {
        rc = pst_manoeuvre_eval(&implanted, &im, (pst_manoeuvre)w, &r);
        print_int("manoeuvre_rc", w, rc);
        if (rc != PST_OK) continue;
        print_int("manoeuvre_status", w, r.capsule_status * 16 + r.impingement_status);
        print_real("manoeuvre_capsule_deg", w, r.capsule_limit_deg);
        print_real("manoeuvre_impingement_deg", w, r.impingement_deg);
        print_real("manoeuvre_torque_Nm", w, r.torque_at_impingement_Nm);
        print_real("manoeuvre_end_Nm", w, r.torque_at_profile_end_Nm);
    }
    rc = pst_envelope_map_eval(&implanted, &im, PST_MAP_THRESHOLD_NM, &map);
    print_int("map_rc", 0, rc);
    if (rc != PST_OK) return;
    print_real("map_worst_margin_deg", 0, map.worst_margin_deg);
    for (i = 0; i < PST_MAP_FLEXIONS; i++)
        for (j = 0; j < PST_MAP_ADDUCTIONS; j++)
            for (d = 0; d < 2; d++) {
                int k = (i * PST_MAP_ADDUCTIONS + j) * 2 + d;
                print_int("map_protection", k, map.cell[i][j][d].protection);
                print_real("map_capsule_deg", k, map.cell[i][j][d].capsule_deg);
                print_real("map_impingement_deg", k, map.cell[i][j][d].impingement_deg);
            }
}

/* a calibration to the specimen's own metrics from the nominal start */
static void dump_calibrate(const pst_geometry *g, const pst_laxity_metrics *m, pst_side side)
{
    static pst_calibrate_work work;
    static pst_calibrate_result res;
    pst_observation o[PST_METRIC_COUNT];
    pst_capsule_params start;
    pst_calibrate_options opt;
    unsigned n = 0;
    int j, rc;
    for (j = 0; j < PST_METRIC_COUNT; j++) {
        if (m->status[j] != PST_OK) continue;
        o[n].dof = j / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES);
        o[n].flexion_deg = pst_metric_flexion_deg[(j / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS];
        o[n].torque_Nm = pst_metric_torque_Nm[j % PST_METRIC_TORQUES];
        o[n].angle_deg = m->angle_deg[j];
        n++;
    }
    pst_capsule_params_nominal(&start);
    opt.fit_twist = 0;
    opt.side = side;
    opt.max_iterations = 0;
    opt.noise_deg = PST_R(0.0);
    opt.fit_effect = 0;
    pst_effects_zero(&opt.effects);
    rc = pst_calibrate(g, &start, o, n, &opt, &work, &res, NULL);
    print_int("calibrate_rc", 0, rc);
    if (rc != PST_OK) return;
    print_params("calibrate_param", &res.params);
    print_int("calibrate_iterations", 0, res.iterations);
    print_real("calibrate_rmse_deg", 0, res.rmse_deg);
    for (j = 0; j < PST_CALIB_PARAMS; j++) print_real("calibrate_std_error", j, res.std_error[j]);
    for (j = 0; j < PST_METRIC_COUNT; j++) print_real("calibrate_metric_deg", j, res.metric_deg[j]);
}

/* the anchor knee: the laxity protocol and a few loaded solves */
static void dump_knee(void)
{
    static pst_knee knee;
    pst_knee_laxity lx;
    pst_knee_state st;
    pst_knee_loads l = {200, 0, 0, 0, 0};
    int f, i, rc;
    rc = pst_knee_anchor(&knee);
    print_int("knee_rc", 0, rc);
    if (rc != PST_OK) return;
    rc = pst_knee_laxity_eval(&knee, &lx);
    print_int("knee_laxity_rc", 0, rc);
    for (f = 0; f < PST_KNEE_VV_FLEXIONS; f++)
        for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++) print_real("knee_vv_deg", f * 16 + i, lx.vv_deg[f][i]);
    for (f = 0; f < PST_KNEE_AP_FLEXIONS; f++)
        for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++) print_real("knee_ap_mm", f * 16 + i, lx.ap_mm[f][i]);
    for (f = 0; f <= 90; f += 15) {
        l.vv = (pst_real)(f / 15 - 3);
        rc = pst_knee_solve(&knee, (pst_real)f, &l, NULL, &st);
        print_int("knee_solve_rc", f, rc);
        print_int("knee_solve_iterations", f, st.iterations);
        print_real("knee_solve_vv", f, st.coords.vv);
        print_real("knee_solve_ap", f, st.coords.ap);
        print_real("knee_solve_contact_N", f, st.contact_force[0]);
    }
}

int main(void)
{
    static pst_capsule cap;
    static pst_laxity_metrics m;
    pst_geometry g;
    int spec, i;
    pst_geometry_nominal(&g);
    for (spec = 0; spec < SPECIMENS; spec++) {
        pst_capsule_params p;
        pst_side side = spec % 2 ? PST_SIDE_LEFT : PST_SIDE_RIGHT;
        pst_capsule_params_nominal(&p);
        if (spec > 0) {
            for (i = 0; i < PST_SECTORS; i++) {
                p.stiffness[i] = (pst_real)(20.0 + 80.0 * urand());
                p.prestrain[i] = (pst_real)(0.4 + 0.7 * urand());
            }
            p.twist_deg = (pst_real)(10.0 + 50.0 * urand());
        }
        printf("specimen %d\n", spec);
        if (pst_capsule_init(&cap, &p, &g, side) != PST_OK ||
            pst_laxity_metrics_eval(&cap, &m) != PST_OK) {
            printf("error\n");
            continue;
        }
        for (i = 0; i < PST_METRIC_COUNT; i++) {
            printf("status %d %d\n", i, m.status[i]);
            print_real("angle_deg", i, m.angle_deg[i]);
        }
        dump_loads(&cap);
        dump_predict(&m);
        if (spec % 4 == 0) dump_envelope(&cap);
        if (spec % 8 == 0) dump_calibrate(&g, &m, side);
    }
    dump_knee();
    return 0;
}
