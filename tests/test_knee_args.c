/* SPDX-License-Identifier: BSD-3-Clause */
/* test_knee_args.c - every argument check of the knee's public functions, one
 * field at a time: NaN and +-Inf (PST_E_NONFINITE), just beyond each bound
 * (PST_E_RANGE), bad ids and counts (PST_E_ARG), NULL (PST_E_NULL); each
 * rejected call leaves its output (or the knee) byte-identical. */
#include <string.h>

#include "check.h"
#include "pst.h"

static pst_knee knee, before;

#define KNEE_REJECT(call, want)                          \
    do {                                                 \
        memcpy(&before, &knee, sizeof knee);             \
        CHECK_RC((call), (want));                        \
        CHECK(memcmp(&before, &knee, sizeof knee) == 0); \
    } while (0)

/* NaN, +Inf, -Inf (C99's macros: a division by zero would trip the
 * sanitizer build's float-divide-by-zero check) */
static pst_real bad_value(int k)
{
    return k == 0 ? (pst_real)NAN : (k == 1 ? (pst_real)INFINITY : -(pst_real)INFINITY);
}

static void test_pose(void)
{
    pst_knee_coords q0 = {30, 1, 2, 3, 4, 5}, q;
    pst_rigid out, keep;
    pst_real *f[6];
    const pst_real lim[6] = {PST_KNEE_FLEXION_MAX, PST_R(90.0), PST_R(90.0), PST_KNEE_COORD_MAX,
                             PST_KNEE_COORD_MAX, PST_KNEE_COORD_MAX};
    int i, k;
    memset(&out, 0x5a, sizeof out);
    keep = out;
    f[0] = &q.flexion; f[1] = &q.vv; f[2] = &q.ie; f[3] = &q.ap; f[4] = &q.si; f[5] = &q.ml;
    CHECK_RC(pst_knee_pose(1, NULL, &out), PST_E_NULL);
    CHECK_RC(pst_knee_pose(1, &q0, NULL), PST_E_NULL);
    CHECK_RC(pst_knee_pose(0, &q0, &out), PST_E_ARG);
    for (i = 0; i < 6; i++) {
        for (k = 0; k < 3; k++) {
            q = q0;
            *f[i] = bad_value(k);
            CHECK_RC(pst_knee_pose(1, &q, &out), PST_E_NONFINITE);
        }
        q = q0;
        *f[i] = lim[i] * PST_R(1.01);
        CHECK_RC(pst_knee_pose(1, &q, &out), PST_E_RANGE);
        q = q0;
        *f[i] = i == 0 ? PST_KNEE_FLEXION_MIN - PST_R(1.0) : -lim[i] * PST_R(1.01);
        CHECK_RC(pst_knee_pose(1, &q, &out), PST_E_RANGE);
    }
    CHECK(memcmp(&out, &keep, sizeof out) == 0);
    CHECK_RC(pst_knee_pose(-1, &q0, &out), PST_OK);
}

static void test_bundle(void)
{
    pst_knee_bundle b0, b;
    int i, k;
    CHECK_RC(pst_knee_anchor_bundle(0, &b0), PST_OK);
    CHECK_RC(pst_knee_anchor_bundle(0, NULL), PST_E_NULL);
    CHECK_RC(pst_knee_anchor_bundle(100000u, &b), PST_E_ARG);
    CHECK_RC(pst_knee_init(&knee, 1), PST_OK);
    CHECK_RC(pst_knee_init(NULL, 1), PST_E_NULL);
    KNEE_REJECT(pst_knee_init(&knee, 2), PST_E_ARG);
    KNEE_REJECT(pst_knee_add_bundle(NULL, &b0), PST_E_NULL);
    KNEE_REJECT(pst_knee_add_bundle(&knee, NULL), PST_E_NULL);
    b = b0;
    b.structure = -1;
    KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_ARG);
    b.structure = PST_KNEE_STRUCTURES;
    KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_ARG);
    for (i = 0; i < 3; i++)
        for (k = 0; k < 3; k++) {
            b = b0;
            b.femur[i] = bad_value(k);
            KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_NONFINITE);
            b = b0;
            b.tibia[i] = bad_value(k);
            KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_NONFINITE);
            b = b0;
            b.femur[i] = (k == 2 ? -PST_R(1.01) : PST_R(1.01)) * PST_KNEE_COORD_MAX;
            KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_RANGE);
            b = b0;
            b.tibia[i] = (k == 2 ? -PST_R(1.01) : PST_R(1.01)) * PST_KNEE_COORD_MAX;
            KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_RANGE);
        }
    for (k = 0; k < 3; k++) {
        b = b0;
        b.stiffness = bad_value(k);
        KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_NONFINITE);
        b = b0;
        b.slack_length = bad_value(k);
        KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_NONFINITE);
    }
    b = b0;
    b.stiffness = PST_R(-1.0);
    KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_RANGE);
    b.stiffness = PST_FIBRE_STIFFNESS_MAX * PST_R(1.01);
    KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_RANGE);
    b = b0;
    b.slack_length = PST_R(0.0);
    KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_RANGE);
    b.slack_length = PST_R(4.1) * PST_KNEE_COORD_MAX;
    KNEE_REJECT(pst_knee_add_bundle(&knee, &b), PST_E_RANGE);
    for (i = 0; i < PST_KNEE_MAX_BUNDLES; i++) CHECK_RC(pst_knee_add_bundle(&knee, &b0), PST_OK);
    KNEE_REJECT(pst_knee_add_bundle(&knee, &b0), PST_E_ARG); /* full */
}

static void test_implant(void)
{
    pst_knee_implant i0, im;
    pst_real r[2] = {PST_R(-1.0), PST_R(-1.0)}, r2[2] = {PST_R(-1.0), PST_R(-1.0)};
    int c, j, k;
    CHECK_RC(pst_knee_anchor(&knee), PST_OK);
    CHECK_RC(pst_knee_anchor(NULL), PST_E_NULL);
    CHECK_RC(pst_knee_mirror(NULL), PST_E_NULL);
    i0 = knee.implant;
    KNEE_REJECT(pst_knee_set_implant(NULL, &i0), PST_E_NULL);
    KNEE_REJECT(pst_knee_set_implant(&knee, NULL), PST_E_NULL);
    CHECK_RC(pst_knee_conformity(NULL, PST_R(0.0), r, r2), PST_E_NULL);
    CHECK_RC(pst_knee_conformity(&i0, PST_R(0.0), NULL, r2), PST_E_NULL);
    for (c = 0; c < 2; c++) {
        pst_knee_compartment *m = &im.compartment[c];
        for (k = 0; k < 3; k++) {
            for (j = 0; j < 3; j++) {
                im = i0;
                m->femur_centre[j] = bad_value(k);
                KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_NONFINITE);
                CHECK_RC(pst_knee_conformity(&im, PST_R(0.0), r, r2), PST_E_NONFINITE);
                im = i0;
                m->insert_centre[j] = (k == 2 ? -PST_R(1.01) : PST_R(1.01)) * PST_KNEE_COORD_MAX;
                KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_RANGE);
            }
            im = i0;
            m->femur_radius[0] = bad_value(k);
            KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_NONFINITE);
            im = i0;
            m->insert_radius = bad_value(k);
            KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_NONFINITE);
        }
        im = i0;
        m->femur_radius[0] = PST_R(0.0);
        KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_RANGE);
        CHECK_RC(pst_knee_conformity(&im, PST_R(0.0), r, r2), PST_E_RANGE);
        im = i0;
        m->insert_radius = m->femur_radius[0];
        KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_RANGE);
        im = i0;
        m->insert_radius = PST_KNEE_COORD_MAX * PST_R(1.01);
        KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_RANGE);
    }
    for (k = 0; k < 3; k++) {
        im = i0;
        im.modulus = bad_value(k);
        KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_NONFINITE);
        im = i0;
        im.poisson = bad_value(k);
        KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_NONFINITE);
        im = i0;
        im.thickness = bad_value(k);
        KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_NONFINITE);
    }
    {
        const pst_real mod[2] = {PST_R(0.0), PST_R(2e6)}, poi[2] = {PST_R(-0.1), PST_R(0.5)},
                       thk[2] = {PST_R(0.0), PST_R(2e3)};
        for (k = 0; k < 2; k++) {
            im = i0;
            im.modulus = mod[k];
            KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_RANGE);
            im = i0;
            im.poisson = poi[k];
            KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_RANGE);
            im = i0;
            im.thickness = thk[k];
            KNEE_REJECT(pst_knee_set_implant(&knee, &im), PST_E_RANGE);
        }
    }
    CHECK(r[0] == PST_R(-1.0) && r[1] == PST_R(-1.0));
}

static void test_loads(void)
{
    pst_knee_loads l0 = {200, 0, 0, 0, 0}, l;
    pst_knee_coords q = {30, 0, 0, 0, 0, 0};
    pst_knee_state st, keep;
    pst_real *f[5];
    const pst_real lim[5] = {PST_KNEE_FORCE_MAX, PST_KNEE_TORQUE_MAX, PST_KNEE_TORQUE_MAX, PST_KNEE_FORCE_MAX,
                             PST_KNEE_FORCE_MAX};
    int i, k;
    CHECK_RC(pst_knee_anchor(&knee), PST_OK);
    memset(&st, 0x33, sizeof st);
    keep = st;
    f[0] = &l.compression; f[1] = &l.vv; f[2] = &l.ie; f[3] = &l.ap; f[4] = &l.ml;
    for (i = 0; i < 5; i++) {
        for (k = 0; k < 3; k++) {
            l = l0;
            *f[i] = bad_value(k);
            CHECK_RC(pst_knee_solve(&knee, PST_R(30.0), &l, NULL, &st), PST_E_NONFINITE);
            CHECK_RC(pst_knee_eval(&knee, &q, &l, &st), PST_E_NONFINITE);
        }
        for (k = 0; k < 2; k++) {
            l = l0;
            *f[i] = (k ? -lim[i] : lim[i]) * PST_R(1.01);
            CHECK_RC(pst_knee_solve(&knee, PST_R(30.0), &l, NULL, &st), PST_E_RANGE);
            CHECK_RC(pst_knee_eval(&knee, &q, &l, &st), PST_E_RANGE);
        }
    }
    CHECK_RC(pst_knee_solve(NULL, PST_R(30.0), &l0, NULL, &st), PST_E_NULL);
    CHECK_RC(pst_knee_solve(&knee, PST_R(30.0), NULL, NULL, &st), PST_E_NULL);
    CHECK_RC(pst_knee_solve(&knee, PST_R(30.0), &l0, NULL, NULL), PST_E_NULL);
    CHECK_RC(pst_knee_solve(&knee, bad_value(0), &l0, NULL, &st), PST_E_NONFINITE);
    CHECK_RC(pst_knee_solve(&knee, PST_KNEE_FLEXION_MAX + PST_R(1.0), &l0, NULL, &st), PST_E_RANGE);
    CHECK_RC(pst_knee_eval(NULL, &q, &l0, &st), PST_E_NULL);
    CHECK_RC(pst_knee_eval(&knee, NULL, &l0, &st), PST_E_NULL);
    CHECK_RC(pst_knee_eval(&knee, &q, NULL, &st), PST_E_NULL);
    CHECK_RC(pst_knee_laxity_eval(NULL, NULL), PST_E_NULL);
    CHECK(memcmp(&st, &keep, sizeof st) == 0);
    /* a knee without an implant */
    CHECK_RC(pst_knee_init(&knee, 1), PST_OK);
    CHECK_RC(pst_knee_solve(&knee, PST_R(30.0), &l0, NULL, &st), PST_E_ARG);
    CHECK_RC(pst_knee_eval(&knee, &q, &l0, &st), PST_E_ARG);
    CHECK(memcmp(&st, &keep, sizeof st) == 0);
}

int main(void)
{
    test_pose();
    test_bundle();
    test_implant();
    test_loads();
    return check_report("test_knee_args");
}
