/* SPDX-License-Identifier: BSD-3-Clause */
/* test_alias.c - overlapping arguments. Every public function whose output could
 * share bytes with an input either rejects the overlap (PST_E_ARG, nothing
 * written: the whole arena holding inputs and outputs is byte-identical after
 * the call) or, where the header documents it, works in place with the same
 * result as with separate objects. Each rejection case first runs the same call
 * with the output elsewhere and checks it succeeds, so the PST_E_ARG is the
 * overlap's and not another argument's. */
#include <stddef.h>
#include <string.h>

#include "check.h"
#include "pst.h"

#define ARENA_BYTES (1u << 18)
/* inputs and the overlapping output live here; aligned for any pst type */
static union {
    double d;
    long double ld;
    void *p;
    unsigned char b[ARENA_BYTES];
} arena, snapshot;
/* a second arena for the outputs of the control calls */
static union {
    double d;
    long double ld;
    unsigned char b[ARENA_BYTES];
} spare;

#define AT(type, off) ((type *)(void *)(arena.b + (off)))
#define SPARE(type) ((type *)(void *)spare.b)
/* the same address, hidden from gcc's -Wrestrict (the call is meant to alias) */
static void *launder(void *p)
{
    void *volatile q = p;
    return q;
}
static void take(void) { memcpy(snapshot.b, arena.b, ARENA_BYTES); }
static int untouched(void) { return memcmp(snapshot.b, arena.b, ARENA_BYTES) == 0; }
/* the rejection check: PST_E_ARG and the arena unchanged */
#define REJECTS(call)                      \
    do {                                   \
        take();                            \
        CHECK_RC((call), PST_E_ARG);       \
        CHECK(untouched());                \
    } while (0)

static pst_capsule nominal_cap;
static pst_implant nominal_im;
static pst_geometry nominal_g;
static pst_capsule_params nominal_p;

static void test_core(void)
{
    pst_real *a = AT(pst_real, 0), *b = AT(pst_real, 64);
    pst_rigid *pose;
    unsigned i;
    memset(arena.b, 0, ARENA_BYTES);
    a[0] = PST_R(30.0); a[1] = PST_R(5.0); a[2] = PST_R(0.0);
    b[0] = PST_R(-30.0); b[1] = PST_R(4.0); b[2] = PST_R(1.0);
    CHECK_RC(pst_path_wrap(a, b, PST_R(20.0), SPARE(pst_path)), PST_OK);
    CHECK(SPARE(pst_path)->wrapped == 1);
    REJECTS(pst_path_wrap(a, b, PST_R(20.0), AT(pst_path, 0)));       /* out over a */
    REJECTS(pst_path_wrap(a, b, PST_R(20.0), AT(pst_path, 64 - 8)));  /* out ending inside b */
    /* a bundle: the capsule's fibres, the identity pose after them */
    memcpy(arena.b, nominal_cap.fibre, sizeof nominal_cap.fibre);
    pose = AT(pst_rigid, sizeof nominal_cap.fibre);
    for (i = 0; i < 9; i++) pose->rotation[i] = (i % 4 == 0) ? PST_R(1.0) : PST_R(0.0);
    CHECK_RC(pst_bundle_eval(AT(pst_fibre, 0), PST_CAPSULE_FIBRES, pose, SPARE(pst_bundle_load), NULL), PST_OK);
    REJECTS(pst_bundle_eval(AT(pst_fibre, 0), PST_CAPSULE_FIBRES, pose, AT(pst_bundle_load, 8), NULL));
    REJECTS(pst_bundle_eval(AT(pst_fibre, 0), PST_CAPSULE_FIBRES, pose, SPARE(pst_bundle_load),
                            pose->translation));
}

static void test_capsule(void)
{
    pst_ellipse *e = AT(pst_ellipse, 0);
    pst_pose *pose;
    pst_real n[3], u[3], v[3];
    memset(arena.b, 0, ARENA_BYTES);
    *e = nominal_g.rim;
    CHECK_RC(pst_ellipse_frame(e, n, u, v), PST_OK);
    REJECTS(pst_ellipse_frame(e, e->centre, u, v));   /* normal over the ellipse */
    REJECTS(pst_ellipse_frame(e, n, u, u));           /* u and v the same array */
    /* params and geometry in the arena, the capsule built over them */
    *AT(pst_capsule_params, 0) = nominal_p;
    *AT(pst_geometry, 1024) = nominal_g; /* inside the capsule built at 0 in either precision */
    CHECK_RC(pst_capsule_init(SPARE(pst_capsule), AT(pst_capsule_params, 0), AT(pst_geometry, 1024),
                              PST_SIDE_RIGHT), PST_OK);
    REJECTS(pst_capsule_init(AT(pst_capsule, 0), AT(pst_capsule_params, 0), AT(pst_geometry, 1024),
                             PST_SIDE_RIGHT));
    REJECTS(pst_capsule_init(AT(pst_capsule, 0), &nominal_p, AT(pst_geometry, 1024), PST_SIDE_RIGHT));
    /* pose inputs */
    memset(arena.b, 0, ARENA_BYTES);
    *AT(pst_capsule, 0) = nominal_cap;
    pose = AT(pst_pose, 8192);
    pose->flexion_deg = PST_R(60.0);
    pose->adduction_deg = PST_R(5.0);
    pose->internal_rotation_deg = PST_R(30.0);
    CHECK_RC(pst_pose_rotation(pose, PST_SIDE_RIGHT, SPARE(pst_real)), PST_OK);
    REJECTS(pst_pose_rotation(pose, PST_SIDE_RIGHT, AT(pst_real, 8192 + sizeof(pst_real))));
    CHECK_RC(pst_capsule_load_at(AT(pst_capsule, 0), pose, SPARE(pst_capsule_load)), PST_OK);
    REJECTS(pst_capsule_load_at(AT(pst_capsule, 0), pose, AT(pst_capsule_load, 8192)));
    REJECTS(pst_capsule_load_at(AT(pst_capsule, 0), pose, AT(pst_capsule_load, 0)));
    CHECK_RC(pst_capsule_sector_forces(AT(pst_capsule, 0), pose, SPARE(pst_real)), PST_OK);
    REJECTS(pst_capsule_sector_forces(AT(pst_capsule, 0), pose, AT(pst_real, 8192)));
}

static void test_laxity(void)
{
    pst_capsule *cap = AT(pst_capsule, 0);
    pst_real *t = AT(pst_real, 8192);
    int *st = AT(int, 9000);
    memset(arena.b, 0, ARENA_BYTES);
    *cap = nominal_cap;
    t[0] = PST_R(1.0);
    t[1] = PST_R(5.0);
    CHECK_RC(pst_laxity_metrics_eval(cap, SPARE(pst_laxity_metrics)), PST_OK);
    REJECTS(pst_laxity_metrics_eval(cap, AT(pst_laxity_metrics, 64)));
    CHECK_RC(pst_dof_restoring_torque(cap, PST_DOF_IR, PST_R(30.0), PST_R(20.0), SPARE(pst_real)), PST_OK);
    REJECTS(pst_dof_restoring_torque(cap, PST_DOF_IR, PST_R(30.0), PST_R(20.0), &cap->wrap_radius));
    CHECK_RC(pst_laxity_curve(cap, PST_DOF_IR, PST_R(30.0), t, 2, SPARE(pst_real), st), PST_OK);
    REJECTS(pst_laxity_curve(cap, PST_DOF_IR, PST_R(30.0), t, 2, t, st));            /* angles over torques */
    REJECTS(pst_laxity_curve(cap, PST_DOF_IR, PST_R(30.0), t, 2, SPARE(pst_real), (int *)(void *)t));
    CHECK_RC(pst_effects_metrics_eval(cap, NULL, SPARE(pst_laxity_metrics)), PST_OK);
    REJECTS(pst_effects_metrics_eval(cap, NULL, AT(pst_laxity_metrics, 0)));
}

static void test_implant(void)
{
    pst_implant *im = AT(pst_implant, 0);
    pst_capsule *c = AT(pst_capsule, 4096);
    pst_pose *pose = AT(pst_pose, 2048);
    pst_real axis[3];
    memset(arena.b, 0, ARENA_BYTES);
    *im = nominal_im;
    *c = nominal_cap;
    pose->flexion_deg = PST_R(90.0);
    pose->internal_rotation_deg = PST_R(40.0);
    CHECK_RC(pst_implant_half_angles(im, SPARE(pst_half_angles)), PST_OK);
    REJECTS(pst_implant_half_angles(im, AT(pst_half_angles, 8)));
    CHECK_RC(pst_implant_axes(im, axis, SPARE(pst_real)), PST_OK);
    REJECTS(pst_implant_axes(im, AT(pst_real, sizeof(pst_real)), SPARE(pst_real)));
    REJECTS(pst_implant_axes(im, axis, axis));
    CHECK_RC(pst_impingement_at(im, pose, SPARE(pst_impingement)), PST_OK);
    REJECTS(pst_impingement_at(im, pose, AT(pst_impingement, 2048)));
    CHECK_RC(pst_implant_bearing_diameter(im, SPARE(pst_real)), PST_OK);
    REJECTS(pst_implant_bearing_diameter(im, &im->head_diameter_mm));
    /* the capsule re-wrapped onto itself: rejected, and the input stays ready */
    CHECK_RC(pst_implant_capsule(c, im, SPARE(pst_capsule)), PST_OK);
    REJECTS(pst_implant_capsule(c, im, (pst_capsule *)launder(c)));
    CHECK(c->ready == PST_CAPSULE_READY);
    REJECTS(pst_implant_capsule(c, im, AT(pst_capsule, 0))); /* over the implant */
}

static void test_envelope(void)
{
    pst_implant *im = AT(pst_implant, 0);
    pst_capsule *c = AT(pst_capsule, 4096);
    pst_alternative *alts;
    unsigned n = 0;
    memset(arena.b, 0, ARENA_BYTES);
    *im = nominal_im;
    CHECK_RC(pst_implant_capsule(&nominal_cap, im, c), PST_OK);
    CHECK_RC(pst_manoeuvre_torque(c, PST_MANOEUVRE_ANTERIOR, PST_R(10.0), SPARE(pst_path_torque)), PST_OK);
    REJECTS(pst_manoeuvre_torque(c, PST_MANOEUVRE_ANTERIOR, PST_R(10.0), AT(pst_path_torque, 4096)));
    CHECK_RC(pst_manoeuvre_eval(c, im, PST_MANOEUVRE_POSTERIOR, SPARE(pst_manoeuvre_result)), PST_OK);
    REJECTS(pst_manoeuvre_eval(c, im, PST_MANOEUVRE_POSTERIOR, AT(pst_manoeuvre_result, 8)));
    CHECK_RC(pst_envelope_map_eval(c, im, PST_R(5.0), SPARE(pst_envelope_map)), PST_OK);
    REJECTS(pst_envelope_map_eval(c, im, PST_R(5.0), AT(pst_envelope_map, 0)));
    /* what-if: the plan and its alternatives in the arena */
    alts = AT(pst_alternative, 65536);
    CHECK_RC(pst_whatif_default_set(im, alts, PST_WHATIF_DEFAULT_MAX, &n), PST_OK);
    REJECTS(pst_whatif_default_set(im, AT(pst_alternative, 8), PST_WHATIF_DEFAULT_MAX, &n));
    *AT(pst_capsule_params, 32768) = nominal_p;
    *AT(pst_geometry, 36864) = nominal_g;
    {
        static pst_whatif_result res[4];
        static unsigned order[4];
        static pst_whatif_work work;
        CHECK_RC(pst_whatif_eval(AT(pst_capsule_params, 32768), AT(pst_geometry, 36864), PST_SIDE_RIGHT, im,
                                 alts, 2, res, order, &work), PST_OK);
        REJECTS(pst_whatif_eval(AT(pst_capsule_params, 32768), AT(pst_geometry, 36864), PST_SIDE_RIGHT, im,
                                alts, 2, res, order, AT(pst_whatif_work, 32768)));
        REJECTS(pst_whatif_eval(AT(pst_capsule_params, 32768), AT(pst_geometry, 36864), PST_SIDE_RIGHT, im,
                                alts, 2, res, AT(unsigned, 65536), &work));
    }
}

static void test_shape_effects(void)
{
    pst_real *scores = AT(pst_real, 0);
    pst_real (*nodes)[3] = (pst_real (*)[3])(void *)arena.b;
    pst_capsule_params *p = AT(pst_capsule_params, 0);
    pst_geometry *g = AT(pst_geometry, 1024);
    pst_effects fx;
    int i;
    memset(arena.b, 0, ARENA_BYTES);
    CHECK_RC(pst_shape_node(scores, 0, 3, SPARE(pst_real)), PST_OK);
    REJECTS(pst_shape_node(scores, 0, 3, scores + 1));
    CHECK_RC(pst_shape_geometry(scores, PST_R(38.0), SPARE(pst_geometry)), PST_OK);
    REJECTS(pst_shape_geometry(scores, PST_R(38.0), AT(pst_geometry, 0)));
    for (i = 0; i < 8; i++) CHECK_RC(pst_shape_node(scores + 16, 0, 45 * i, nodes[8 + i]), PST_OK);
    CHECK_RC(pst_ellipse_fit((const pst_real (*)[3])(nodes + 8), 8, SPARE(pst_ellipse)), PST_OK);
    REJECTS(pst_ellipse_fit((const pst_real (*)[3])(nodes + 8), 8, AT(pst_ellipse, 8 * 3 * sizeof(pst_real) + 16)));
    /* effects: in place is supported and gives the separate result */
    memset(arena.b, 0, ARENA_BYTES);
    *p = nominal_p;
    *g = nominal_g;
    pst_effects_zero(&fx);
    fx.twist_deg = PST_R(5.0);
    fx.wrap_radius_mm = PST_R(1.0);
    CHECK_RC(pst_effects_apply(p, g, &fx, SPARE(pst_capsule_params), (pst_geometry *)(void *)(spare.b + 1024)),
             PST_OK);
    REJECTS(pst_effects_apply(p, g, &fx, AT(pst_capsule_params, 1024 - 8), SPARE(pst_geometry)));
    REJECTS(pst_effects_apply(p, g, &fx, SPARE(pst_capsule_params), AT(pst_geometry, 8)));
    CHECK_RC(pst_effects_apply(p, g, &fx, p, g), PST_OK);
    CHECK(memcmp(p, spare.b, sizeof *p) == 0);
    CHECK(memcmp(g, spare.b + 1024, sizeof *g) == 0);
}

static void test_predict(void)
{
    static pst_laxity_metrics m;
    pst_real *lax = AT(pst_real, 0), *scores = AT(pst_real, 2048);
    pst_prediction pr;
    memset(arena.b, 0, ARENA_BYTES);
    CHECK_RC(pst_laxity_metrics_eval(&nominal_cap, &m), PST_OK);
    memcpy(lax, m.angle_deg, sizeof m.angle_deg);
    CHECK_RC(pst_predict(1, lax, scores, SPARE(pst_prediction)), PST_OK);
    REJECTS(pst_predict(1, lax, scores, AT(pst_prediction, 8 * sizeof(pst_real))));   /* over the laxity */
    REJECTS(pst_predict(1, lax, scores, AT(pst_prediction, 2048 - 16)));              /* over the scores */
    CHECK_RC(pst_predict_with(pst_regression_table_set(1), lax, scores, SPARE(pst_prediction)), PST_OK);
    REJECTS(pst_predict_with(pst_regression_table_set(1), lax, scores, AT(pst_prediction, 0)));
    CHECK_RC(pst_predict(1, lax, scores, &pr), PST_OK);
    *AT(pst_prediction, 4096) = pr;
    {   /* the struct's padding defined (after params.convention, and at the tail), so the
         * arena's byte compare reads no undefined byte under valgrind */
        size_t end = offsetof(pst_prediction, n_out_of_bounds) + sizeof pr.n_out_of_bounds;
        size_t pend = offsetof(pst_capsule_params, convention) + sizeof pr.params.convention;
        memset(arena.b + 4096 + end, 0, sizeof pr - end);
        memset(arena.b + 4096 + offsetof(pst_prediction, params) + pend, 0, sizeof pr.params - pend);
    }
    CHECK_RC(pst_predict_check(1, lax, scores, AT(pst_prediction, 4096), SPARE(pst_capsule),
                               (pst_prediction_check *)(void *)(spare.b + 8192)), PST_OK);
    REJECTS(pst_predict_check(1, lax, scores, AT(pst_prediction, 4096), AT(pst_capsule, 4096),
                              (pst_prediction_check *)(void *)(spare.b + 8192)));
    REJECTS(pst_predict_check(1, lax, scores, AT(pst_prediction, 4096), SPARE(pst_capsule),
                              AT(pst_prediction_check, 0)));
}

/* n observations of the nominal capsule's metrics at off */
static unsigned observations(pst_observation *o)
{
    static pst_laxity_metrics m;
    unsigned n = 0;
    int j;
    if (pst_laxity_metrics_eval(&nominal_cap, &m) != PST_OK) return 0;
    for (j = 0; j < PST_METRIC_COUNT; j++) {
        if (m.status[j] != PST_OK) continue;
        o[n].dof = j / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES);
        o[n].flexion_deg = pst_metric_flexion_deg[(j / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS];
        o[n].torque_Nm = pst_metric_torque_Nm[j % PST_METRIC_TORQUES];
        o[n].angle_deg = m.angle_deg[j];
        n++;
    }
    return n;
}

static void test_calibrate(void)
{
    static pst_calibrate_work work;
    static pst_diagnose_work dwork;
    pst_observation *o = AT(pst_observation, 0);
    pst_capsule_params *start = AT(pst_capsule_params, 4096);
    pst_real grad[PST_CALIB_PARAMS], ang;
    int status[4];
    unsigned n;
    memset(arena.b, 0, ARENA_BYTES);
    n = observations(o);
    CHECK(n > (unsigned)PST_CALIB_PARAMS);
    *start = nominal_p;
    start->stiffness[0] = PST_R(40.0);
    CHECK_RC(pst_calibrate(&nominal_g, start, o, 4, NULL, &work, SPARE(pst_calibrate_result), NULL), PST_OK);
    REJECTS(pst_calibrate(&nominal_g, start, o, 4, NULL, &work, AT(pst_calibrate_result, 4096), NULL));
    REJECTS(pst_calibrate(&nominal_g, start, o, 4, NULL, AT(pst_calibrate_work, 32), SPARE(pst_calibrate_result),
                          NULL));
    REJECTS(pst_calibrate(&nominal_g, start, o, 4, NULL, &work, SPARE(pst_calibrate_result), AT(unsigned, 16)));
    CHECK_RC(pst_laxity_sensitivity(start, &nominal_g, PST_SIDE_RIGHT, 0, o, SPARE(pst_capsule), &ang, grad),
             PST_OK);
    REJECTS(pst_laxity_sensitivity(start, &nominal_g, PST_SIDE_RIGHT, 0, o, AT(pst_capsule, 4096), &ang, grad));
    REJECTS(pst_laxity_sensitivity(start, &nominal_g, PST_SIDE_RIGHT, 0, o, SPARE(pst_capsule), &ang,
                                   AT(pst_real, offsetof(pst_observation, angle_deg))));
    CHECK_RC(pst_effects_predict(start, &nominal_g, NULL, PST_SIDE_RIGHT, o, 4, SPARE(pst_capsule),
                                 (pst_real *)(void *)(spare.b + 8192), status), PST_OK);
    REJECTS(pst_effects_predict(start, &nominal_g, NULL, PST_SIDE_RIGHT, o, 4, SPARE(pst_capsule),
                                &o[1].torque_Nm, status));
    REJECTS(pst_effects_predict(start, &nominal_g, NULL, PST_SIDE_RIGHT, o, 4, AT(pst_capsule, 0),
                                (pst_real *)(void *)(spare.b + 8192), status));
    /* the diagnosis: its result or work over the observations (argument checks run first: no fit) */
    REJECTS(pst_diagnose(&nominal_g, start, o, n, NULL, &dwork, AT(pst_diagnose_result, 64)));
    REJECTS(pst_diagnose(&nominal_g, start, o, n, NULL, AT(pst_diagnose_work, 0), SPARE(pst_diagnose_result)));
}

static void test_knee(void)
{
    static pst_knee knee;
    pst_knee_coords *q = AT(pst_knee_coords, 0);
    pst_knee_loads *l = AT(pst_knee_loads, 1024);
    pst_knee_state st, again;
    pst_knee_coords start;
    memset(arena.b, 0, ARENA_BYTES);
    CHECK_RC(pst_knee_anchor(&knee), PST_OK);
    q->flexion = PST_R(30.0);
    l->compression = PST_R(200.0);
    CHECK_RC(pst_knee_pose(1, q, SPARE(pst_rigid)), PST_OK);
    REJECTS(pst_knee_pose(1, q, AT(pst_rigid, 8)));
    *AT(pst_knee_implant, 4096) = knee.implant;
    CHECK_RC(pst_knee_conformity(AT(pst_knee_implant, 4096), PST_R(0.0), SPARE(pst_real), SPARE(pst_real) + 2), PST_OK);
    REJECTS(pst_knee_conformity(AT(pst_knee_implant, 4096), PST_R(0.0), AT(pst_real, 4096 + 8), SPARE(pst_real)));
    REJECTS(pst_knee_conformity(AT(pst_knee_implant, 4096), PST_R(0.0), SPARE(pst_real), AT(pst_real, 4096 + 8)));
    CHECK_RC(pst_knee_eval(&knee, q, l, SPARE(pst_knee_state)), PST_OK);
    REJECTS(pst_knee_eval(&knee, q, l, AT(pst_knee_state, 0)));
    REJECTS(pst_knee_solve(&knee, PST_R(30.0), l, NULL, AT(pst_knee_state, 1024 - 16)));
    REJECTS(pst_knee_laxity_eval(&knee, (pst_knee_laxity *)(void *)&knee));
    /* solve from the state's own pose (in place) = solve from a copy of it */
    CHECK_RC(pst_knee_solve(&knee, PST_R(30.0), l, NULL, &st), PST_OK);
    start = st.coords;
    l->vv = PST_R(3.0);
    CHECK_RC(pst_knee_solve(&knee, PST_R(30.0), l, &start, &again), PST_OK);
    CHECK_RC(pst_knee_solve(&knee, PST_R(30.0), l, &st.coords, &st), PST_OK);
    CHECK(memcmp(&st, &again, sizeof st) == 0);
    /* the implant set from the knee's own copy (in place) changes nothing */
    memcpy(spare.b, &knee, sizeof knee);
    CHECK_RC(pst_knee_set_implant(&knee, &knee.implant), PST_OK);
    CHECK(memcmp(spare.b, &knee, sizeof knee) == 0);
}

int main(void)
{
    pst_geometry_nominal(&nominal_g);
    pst_capsule_params_nominal(&nominal_p);
    pst_implant_nominal(&nominal_im);
    if (pst_capsule_init(&nominal_cap, &nominal_p, &nominal_g, PST_SIDE_RIGHT) != PST_OK) return 1;
    test_core();
    test_capsule();
    test_laxity();
    test_implant();
    test_envelope();
    test_shape_effects();
    test_predict();
    test_calibrate();
    test_knee();
    return check_report("test_alias");
}
