/* SPDX-License-Identifier: BSD-3-Clause */
/* test_badinput.c - every public function against NaN, +-Inf, out-of-range,
 * inconsistent and NULL arguments: one check per rejection for the status, and
 * one that the output is untouched (a sentinel-filled output compared byte for
 * byte) or, where documented, marked invalid. */
#include <string.h>

#include "check.h"
#include "pst.h"

#define SENTINEL 0xA5

static int rejections; /* rejection cases exercised (each gives >= 2 checks) */

/* rc must be `want` and the `size` bytes at `out` must equal `copy` */
#define REJECT(expr, want, out, copy, size)                                             \
    do {                                                                                \
        rejections++;                                                                   \
        CHECK_RC((expr), (want));                                                       \
        CHECK(memcmp((out), (copy), (size)) == 0);                                      \
    } while (0)

static pst_real nan_(void) { return (pst_real)NAN; }
static pst_real inf_(void) { return (pst_real)INFINITY; }

/* the non-finite values tried for every real argument */
#define NBAD 3
static pst_real bad_real(int i) { return i == 0 ? nan_() : (i == 1 ? inf_() : -inf_()); }

static void test_fibre_law(void)
{
    pst_fibre_law_out o, c;
    int i;
    memset(&o, SENTINEL, sizeof o);
    c = o;
    REJECT(pst_fibre_law(1, 0.1f, NULL), PST_E_NULL, &o, &c, sizeof o);
    for (i = 0; i < NBAD; i++) {
        REJECT(pst_fibre_law(bad_real(i), 0.1f, &o), PST_E_NONFINITE, &o, &c, sizeof o);
        REJECT(pst_fibre_law(1, bad_real(i), &o), PST_E_NONFINITE, &o, &c, sizeof o);
    }
    REJECT(pst_fibre_law(-1, 0.1f, &o), PST_E_RANGE, &o, &c, sizeof o);
    REJECT(pst_fibre_law(-PST_REAL_EPS, 0.1f, &o), PST_E_RANGE, &o, &c, sizeof o);
    /* finite but so large that the results would overflow (found by fuzz_numeric) */
    REJECT(pst_fibre_law(PST_FIBRE_STIFFNESS_MAX * 2, 0.1f, &o), PST_E_RANGE, &o, &c, sizeof o);
    REJECT(pst_fibre_law(1, PST_FIBRE_STRAIN_MAX * 2, &o), PST_E_RANGE, &o, &c, sizeof o);
    REJECT(pst_fibre_law(1, -PST_FIBRE_STRAIN_MAX * 2, &o), PST_E_RANGE, &o, &c, sizeof o);
}

static void test_path_wrap(void)
{
    pst_path o, c;
    pst_real a[3] = {30, 0, 0}, b[3] = {-30, 1, 0}, x[3];
    int i, k;
    memset(&o, SENTINEL, sizeof o);
    c = o;
    REJECT(pst_path_wrap(NULL, b, 10, &o), PST_E_NULL, &o, &c, sizeof o);
    REJECT(pst_path_wrap(a, NULL, 10, &o), PST_E_NULL, &o, &c, sizeof o);
    REJECT(pst_path_wrap(a, b, 10, NULL), PST_E_NULL, &o, &c, sizeof o);
    for (i = 0; i < NBAD; i++) {
        for (k = 0; k < 3; k++) {
            memcpy(x, a, sizeof x);
            x[k] = bad_real(i);
            REJECT(pst_path_wrap(x, b, 10, &o), PST_E_NONFINITE, &o, &c, sizeof o);
            REJECT(pst_path_wrap(a, x, 10, &o), PST_E_NONFINITE, &o, &c, sizeof o);
        }
        REJECT(pst_path_wrap(a, b, bad_real(i), &o), PST_E_NONFINITE, &o, &c, sizeof o);
    }
    REJECT(pst_path_wrap(a, b, -1, &o), PST_E_RANGE, &o, &c, sizeof o);
    REJECT(pst_path_wrap(a, b, PST_COORD_MAX * 2, &o), PST_E_RANGE, &o, &c, sizeof o);
    for (k = 0; k < 3; k++) {
        memcpy(x, a, sizeof x);
        x[k] = PST_COORD_MAX * 2;
        REJECT(pst_path_wrap(x, b, 10, &o), PST_E_RANGE, &o, &c, sizeof o);
        REJECT(pst_path_wrap(a, x, 10, &o), PST_E_RANGE, &o, &c, sizeof o);
    }
    REJECT(pst_path_wrap(a, b, 30, &o), PST_E_INSIDE, &o, &c, sizeof o);  /* a on the sphere */
    REJECT(pst_path_wrap(a, b, 40, &o), PST_E_INSIDE, &o, &c, sizeof o);  /* both inside */
    REJECT(pst_path_wrap(a, a, 10, &o), PST_E_GEOMETRY, &o, &c, sizeof o); /* a == b */
    REJECT(pst_path_wrap(a, a, 0, &o), PST_E_GEOMETRY, &o, &c, sizeof o);
}

static void test_fibre_prepare(void)
{
    pst_fibre f, c;
    int i, k;
    memset(&f, SENTINEL, sizeof f);
    f.origin[0] = 30;
    f.origin[1] = f.origin[2] = 0;
    f.insertion[0] = -30;
    f.insertion[1] = 1;
    f.insertion[2] = 0;
    c = f;
    REJECT(pst_fibre_prepare(NULL, 10), PST_E_NULL, &f, &c, sizeof f);
    for (i = 0; i < NBAD; i++) {
        REJECT(pst_fibre_prepare(&f, bad_real(i)), PST_E_NONFINITE, &f, &c, sizeof f);
        for (k = 0; k < 3; k++) {
            pst_real keep = f.origin[k];
            f.origin[k] = bad_real(i);
            c = f;
            REJECT(pst_fibre_prepare(&f, 10), PST_E_NONFINITE, &f, &c, sizeof f);
            f.origin[k] = keep;
            keep = f.insertion[k];
            f.insertion[k] = bad_real(i);
            c = f;
            REJECT(pst_fibre_prepare(&f, 10), PST_E_NONFINITE, &f, &c, sizeof f);
            f.insertion[k] = keep;
            c = f;
        }
    }
    REJECT(pst_fibre_prepare(&f, -1), PST_E_RANGE, &f, &c, sizeof f);
    REJECT(pst_fibre_prepare(&f, PST_COORD_MAX * 2), PST_E_RANGE, &f, &c, sizeof f);
    for (k = 0; k < 3; k++) {
        pst_real keep = f.origin[k];
        f.origin[k] = -PST_COORD_MAX * 2;
        c = f;
        REJECT(pst_fibre_prepare(&f, 10), PST_E_RANGE, &f, &c, sizeof f);
        f.origin[k] = keep;
        keep = f.insertion[k];
        f.insertion[k] = PST_COORD_MAX * 2;
        c = f;
        REJECT(pst_fibre_prepare(&f, 10), PST_E_RANGE, &f, &c, sizeof f);
        f.insertion[k] = keep;
        c = f;
    }
    REJECT(pst_fibre_prepare(&f, 30), PST_E_INSIDE, &f, &c, sizeof f);
    REJECT(pst_fibre_prepare(&f, 31), PST_E_INSIDE, &f, &c, sizeof f);
}

static void identity(pst_rigid *r)
{
    int i;
    for (i = 0; i < 9; i++) r->rotation[i] = (i % 4 == 0) ? 1 : 0;
    r->translation[0] = r->translation[1] = r->translation[2] = 0;
}

static void test_bundle(void)
{
    pst_fibre f[2];
    pst_rigid pose;
    pst_bundle_load o, c;
    pst_real t[2], tc[2], zero[2] = {0, 0};
    int i, k;
    memset(f, 0, sizeof f);
    for (k = 0; k < 2; k++) {
        f[k].origin[0] = 30;
        f[k].insertion[0] = -30;
        f[k].insertion[1] = (pst_real)(1 + k);
        f[k].slack_length = 50;
        f[k].strain_length = 50;
        f[k].stiffness = 1000;
        CHECK_RC(pst_fibre_prepare(&f[k], 10), PST_OK);
    }
    identity(&pose);
    memset(&o, SENTINEL, sizeof o);
    c = o;
    memset(t, SENTINEL, sizeof t);
    memcpy(tc, t, sizeof t);
    REJECT(pst_bundle_eval(NULL, 2, &pose, &o, t), PST_E_NULL, &o, &c, sizeof o);
    REJECT(pst_bundle_eval(f, 2, NULL, &o, t), PST_E_NULL, t, tc, sizeof t);
    REJECT(pst_bundle_eval(f, 2, &pose, NULL, t), PST_E_NULL, t, tc, sizeof t);
    REJECT(pst_bundle_eval(f, 0, &pose, &o, t), PST_E_ARG, &o, &c, sizeof o);
    REJECT(pst_bundle_eval(f, 4097, &pose, &o, t), PST_E_ARG, &o, &c, sizeof o);
    for (i = 0; i < NBAD; i++) {
        for (k = 0; k < 9; k++) {
            identity(&pose);
            pose.rotation[k] = bad_real(i);
            REJECT(pst_bundle_eval(f, 2, &pose, &o, t), PST_E_NONFINITE, &o, &c, sizeof o);
            CHECK(memcmp(t, tc, sizeof t) == 0);
        }
        for (k = 0; k < 3; k++) {
            identity(&pose);
            pose.translation[k] = bad_real(i);
            REJECT(pst_bundle_eval(f, 2, &pose, &o, t), PST_E_NONFINITE, &o, &c, sizeof o);
            CHECK(memcmp(t, tc, sizeof t) == 0);
        }
    }
    /* a translation with wrapping fibres is inconsistent: tensions cleared */
    identity(&pose);
    pose.translation[1] = 1;
    REJECT(pst_bundle_eval(f, 2, &pose, &o, t), PST_E_ARG, &o, &c, sizeof o);
    CHECK(memcmp(t, zero, sizeof t) == 0);
    /* a zero-length fibre (second one, so the first tension was written) */
    identity(&pose);
    f[1].insertion[0] = f[1].origin[0];
    f[1].insertion[1] = f[1].origin[1];
    f[1].insertion[2] = f[1].origin[2];
    memset(t, SENTINEL, sizeof t);
    REJECT(pst_bundle_eval(f, 2, &pose, &o, t), PST_E_GEOMETRY, &o, &c, sizeof o);
    CHECK(memcmp(t, zero, sizeof t) == 0);
    /* non-finite fibre fields give PST_E_NUMERIC, never a NaN load */
    f[1] = f[0];
    f[1].stiffness = nan_();
    memset(t, SENTINEL, sizeof t);
    REJECT(pst_bundle_eval(f, 2, &pose, &o, t), PST_E_NUMERIC, &o, &c, sizeof o);
    CHECK(memcmp(t, zero, sizeof t) == 0);
    f[1].stiffness = 1000;
    f[1].strain_length = 0; /* the strain would divide by zero */
    memset(t, SENTINEL, sizeof t);
    REJECT(pst_bundle_eval(f, 2, &pose, &o, t), PST_E_ARG, &o, &c, sizeof o);
    CHECK(memcmp(t, zero, sizeof t) == 0);
    f[1].strain_length = nan_();
    REJECT(pst_bundle_eval(f, 2, &pose, &o, NULL), PST_E_ARG, &o, &c, sizeof o);
    f[1].strain_length = -1;
    REJECT(pst_bundle_eval(f, 2, &pose, &o, NULL), PST_E_ARG, &o, &c, sizeof o);
}

static void nominal_inputs(pst_capsule_params *p, pst_geometry *g)
{
    pst_capsule_params_nominal(p);
    pst_geometry_nominal(g);
}

/* init must fail with `want` and leave the (sentinel) capsule marked not ready */
static void reject_init(const pst_capsule_params *p, const pst_geometry *g, pst_side side, int want)
{
    static pst_capsule cap;
    memset(&cap, SENTINEL, sizeof cap);
    cap.ready = PST_CAPSULE_READY;
    rejections++;
    CHECK_RC(pst_capsule_init(&cap, p, g, side), want);
    CHECK(cap.ready != PST_CAPSULE_READY);
}

static void test_capsule_init(void)
{
    pst_capsule_params p;
    pst_geometry g;
    pst_capsule cap;
    int i, s, side_e;
    nominal_inputs(&p, &g);
    rejections++;
    CHECK_RC(pst_capsule_init(NULL, &p, &g, PST_SIDE_RIGHT), PST_E_NULL);
    reject_init(NULL, &g, PST_SIDE_RIGHT, PST_E_NULL);
    reject_init(&p, NULL, PST_SIDE_RIGHT, PST_E_NULL);
    side_e = 2;
    reject_init(&p, &g, (pst_side)side_e, PST_E_ARG);
    side_e = -1;
    reject_init(&p, &g, (pst_side)side_e, PST_E_ARG);
    p.convention = 2;
    reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_ARG);
    p.convention = -1;
    reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_ARG);
    nominal_inputs(&p, &g);
    for (i = 0; i < NBAD; i++) {
        for (s = 0; s < PST_SECTORS; s++) {
            nominal_inputs(&p, &g);
            p.stiffness[s] = bad_real(i);
            reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_NONFINITE);
            nominal_inputs(&p, &g);
            p.prestrain[s] = bad_real(i);
            reject_init(&p, &g, PST_SIDE_LEFT, PST_E_NONFINITE);
        }
        nominal_inputs(&p, &g);
        p.twist_deg = bad_real(i);
        reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_NONFINITE);
        nominal_inputs(&p, &g);
        g.wrap_diameter = bad_real(i);
        reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_NONFINITE);
    }
    for (s = 0; s < PST_SECTORS; s++) {
        static const float bad_k[3] = {0.0f, -1.0f, 400.5f};
        static const float bad_p[2] = {0.19f, 1.61f};
        int j;
        for (j = 0; j < 3; j++) {
            nominal_inputs(&p, &g);
            p.stiffness[s] = (pst_real)bad_k[j];
            reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_RANGE);
        }
        for (j = 0; j < 2; j++) {
            nominal_inputs(&p, &g);
            p.prestrain[s] = (pst_real)bad_p[j];
            reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_RANGE);
        }
    }
    nominal_inputs(&p, &g);
    p.twist_deg = (pst_real)90.01;
    reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_RANGE);
    p.twist_deg = (pst_real)-90.01;
    reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_RANGE);
    nominal_inputs(&p, &g);
    g.wrap_diameter = (pst_real)19.99;
    reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_RANGE);
    g.wrap_diameter = (pst_real)70.01;
    reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_RANGE);
    /* each ellipse field: non-finite, then below and above its range */
    for (s = 0; s < 2; s++) {
        int k;
        for (i = 0; i < NBAD; i++) {
            for (k = 0; k < 7; k++) {
                pst_ellipse *e;
                pst_real *field[7];
                nominal_inputs(&p, &g);
                e = s == 0 ? &g.rim : &g.femoral;
                field[0] = &e->centre[0];
                field[1] = &e->centre[1];
                field[2] = &e->centre[2];
                field[3] = &e->inclination_deg;
                field[4] = &e->version_deg;
                field[5] = &e->semi_ref;
                field[6] = &e->semi_perp;
                *field[k] = bad_real(i);
                reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_NONFINITE);
            }
        }
        {
            static const float lo[5] = {0.0f, -60.1f, 0.0f, 0.0f, 0.0f};
            static const float hi[5] = {180.0f, 60.1f, 80.1f, 80.1f, 0.0f};
            for (k = 0; k < 5; k++) {
                pst_ellipse *e;
                pst_real *field[4];
                nominal_inputs(&p, &g);
                e = s == 0 ? &g.rim : &g.femoral;
                if (k == 4) { /* centre farther than 150 mm */
                    e->centre[0] = 151;
                    reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_RANGE);
                    continue;
                }
                field[0] = &e->inclination_deg;
                field[1] = &e->version_deg;
                field[2] = &e->semi_ref;
                field[3] = &e->semi_perp;
                *field[k] = (pst_real)lo[k];
                reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_RANGE);
                *field[k] = (pst_real)hi[k];
                reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_RANGE);
                *field[k] = -(pst_real)hi[k];
                reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_RANGE);
            }
        }
        /* an ellipse facing straight lateral has no lateral-most point */
        nominal_inputs(&p, &g);
        if (s == 0) {
            g.rim.inclination_deg = 90;
            g.rim.version_deg = 0;
        } else {
            g.femoral.inclination_deg = 90;
            g.femoral.version_deg = 0;
        }
        reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_GEOMETRY);
    }
    /* attachments inside the wrap sphere */
    nominal_inputs(&p, &g);
    g.rim.centre[0] = g.rim.centre[1] = g.rim.centre[2] = 0;
    g.rim.semi_ref = g.rim.semi_perp = 5;
    reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_INSIDE);
    /* rim and insertion on the same ellipse: zero-length fibres */
    nominal_inputs(&p, &g);
    g.femoral = g.rim;
    p.twist_deg = 0;
    reject_init(&p, &g, PST_SIDE_RIGHT, PST_E_GEOMETRY);
    /* a valid init still works after all that */
    nominal_inputs(&p, &g);
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    CHECK(cap.ready == PST_CAPSULE_READY);
}

static void test_pose_rotation(void)
{
    pst_pose pose = {10, 5, -5}, bad;
    pst_real r[9], rc[9];
    int i, k, side_e;
    memset(r, SENTINEL, sizeof r);
    memcpy(rc, r, sizeof r);
    REJECT(pst_pose_rotation(NULL, PST_SIDE_RIGHT, r), PST_E_NULL, r, rc, sizeof r);
    REJECT(pst_pose_rotation(&pose, PST_SIDE_RIGHT, NULL), PST_E_NULL, r, rc, sizeof r);
    side_e = 2;
    REJECT(pst_pose_rotation(&pose, (pst_side)side_e, r), PST_E_ARG, r, rc, sizeof r);
    for (k = 0; k < 3; k++) {
        pst_real *field;
        for (i = 0; i < NBAD; i++) {
            bad = pose;
            field = k == 0 ? &bad.flexion_deg : (k == 1 ? &bad.adduction_deg : &bad.internal_rotation_deg);
            *field = bad_real(i);
            REJECT(pst_pose_rotation(&bad, PST_SIDE_LEFT, r), PST_E_NONFINITE, r, rc, sizeof r);
        }
        bad = pose;
        field = k == 0 ? &bad.flexion_deg : (k == 1 ? &bad.adduction_deg : &bad.internal_rotation_deg);
        *field = (pst_real)180.01;
        REJECT(pst_pose_rotation(&bad, PST_SIDE_RIGHT, r), PST_E_RANGE, r, rc, sizeof r);
        *field = (pst_real)-180.01;
        REJECT(pst_pose_rotation(&bad, PST_SIDE_RIGHT, r), PST_E_RANGE, r, rc, sizeof r);
    }
}

static void test_capsule_calls(void)
{
    static pst_capsule cap, unready;
    pst_capsule_params p;
    pst_geometry g;
    pst_pose pose = {30, 0, 0}, bad;
    pst_capsule_load o, c;
    pst_real f[PST_SECTORS], fc[PST_SECTORS];
    int i, k;
    nominal_inputs(&p, &g);
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    unready = cap;
    unready.ready = 0;
    memset(&o, SENTINEL, sizeof o);
    c = o;
    memset(f, SENTINEL, sizeof f);
    memcpy(fc, f, sizeof f);
    REJECT(pst_capsule_load_at(NULL, &pose, &o), PST_E_NULL, &o, &c, sizeof o);
    REJECT(pst_capsule_load_at(&cap, NULL, &o), PST_E_NULL, &o, &c, sizeof o);
    REJECT(pst_capsule_load_at(&cap, &pose, NULL), PST_E_NULL, &o, &c, sizeof o);
    REJECT(pst_capsule_load_at(&unready, &pose, &o), PST_E_ARG, &o, &c, sizeof o);
    REJECT(pst_capsule_sector_forces(NULL, &pose, f), PST_E_NULL, f, fc, sizeof f);
    REJECT(pst_capsule_sector_forces(&cap, NULL, f), PST_E_NULL, f, fc, sizeof f);
    REJECT(pst_capsule_sector_forces(&cap, &pose, NULL), PST_E_NULL, f, fc, sizeof f);
    REJECT(pst_capsule_sector_forces(&unready, &pose, f), PST_E_ARG, f, fc, sizeof f);
    unready.side = 7; /* a corrupted capsule marked ready */
    unready.ready = PST_CAPSULE_READY;
    REJECT(pst_capsule_load_at(&unready, &pose, &o), PST_E_ARG, &o, &c, sizeof o);
    for (k = 0; k < 3; k++) {
        pst_real *field;
        for (i = 0; i < NBAD; i++) {
            bad = pose;
            field = k == 0 ? &bad.flexion_deg : (k == 1 ? &bad.adduction_deg : &bad.internal_rotation_deg);
            *field = bad_real(i);
            REJECT(pst_capsule_load_at(&cap, &bad, &o), PST_E_NONFINITE, &o, &c, sizeof o);
            REJECT(pst_capsule_sector_forces(&cap, &bad, f), PST_E_NONFINITE, f, fc, sizeof f);
        }
        bad = pose;
        field = k == 0 ? &bad.flexion_deg : (k == 1 ? &bad.adduction_deg : &bad.internal_rotation_deg);
        *field = (pst_real)-181;
        REJECT(pst_capsule_load_at(&cap, &bad, &o), PST_E_RANGE, &o, &c, sizeof o);
        REJECT(pst_capsule_sector_forces(&cap, &bad, f), PST_E_RANGE, f, fc, sizeof f);
    }
}

static void test_laxity_calls(void)
{
    static pst_capsule cap, unready;
    static pst_laxity_metrics m, mc;
    pst_capsule_params p;
    pst_geometry g;
    pst_real tq[2] = {1, 5}, badtq[2], a[2], ac[2], t, tc;
    int st[2], stc[2], i, dof_e;
    pst_pose pose, posec;
    nominal_inputs(&p, &g);
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    unready = cap;
    unready.ready = 0;
    memset(a, SENTINEL, sizeof a);
    memcpy(ac, a, sizeof a);
    memset(st, SENTINEL, sizeof st);
    memcpy(stc, st, sizeof st);
#define CURVE_REJECT(expr, want)                                                        \
    do {                                                                                \
        REJECT(expr, want, a, ac, sizeof a);                                            \
        CHECK(memcmp(st, stc, sizeof st) == 0);                                         \
    } while (0)
    CURVE_REJECT(pst_laxity_curve(NULL, PST_DOF_IR, 0, tq, 2, a, st), PST_E_NULL);
    CURVE_REJECT(pst_laxity_curve(&cap, PST_DOF_IR, 0, NULL, 2, a, st), PST_E_NULL);
    CURVE_REJECT(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 2, NULL, st), PST_E_NULL);
    CURVE_REJECT(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 2, a, NULL), PST_E_NULL);
    CURVE_REJECT(pst_laxity_curve(&unready, PST_DOF_IR, 0, tq, 2, a, st), PST_E_ARG);
    dof_e = 4;
    CURVE_REJECT(pst_laxity_curve(&cap, (pst_dof)dof_e, 0, tq, 2, a, st), PST_E_ARG);
    dof_e = -1;
    CURVE_REJECT(pst_laxity_curve(&cap, (pst_dof)dof_e, 0, tq, 2, a, st), PST_E_ARG);
    CURVE_REJECT(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, 0, a, st), PST_E_ARG);
    CURVE_REJECT(pst_laxity_curve(&cap, PST_DOF_IR, 0, tq, PST_CURVE_MAX_POINTS + 1, a, st),
                 PST_E_ARG);
    for (i = 0; i < NBAD; i++) {
        CURVE_REJECT(pst_laxity_curve(&cap, PST_DOF_ER, bad_real(i), tq, 2, a, st), PST_E_NONFINITE);
        badtq[0] = 1;
        badtq[1] = bad_real(i);
        CURVE_REJECT(pst_laxity_curve(&cap, PST_DOF_AD, 0, badtq, 2, a, st), PST_E_NONFINITE);
    }
    CURVE_REJECT(pst_laxity_curve(&cap, PST_DOF_AB, (pst_real)-45.01, tq, 2, a, st), PST_E_RANGE);
    CURVE_REJECT(pst_laxity_curve(&cap, PST_DOF_AB, (pst_real)135.01, tq, 2, a, st), PST_E_RANGE);
    {
        static const float badt[3] = {0.0f, -1.0f, 50.01f};
        for (i = 0; i < 3; i++) {
            badtq[0] = 1;
            badtq[1] = (pst_real)badt[i];
            CURVE_REJECT(pst_laxity_curve(&cap, PST_DOF_IR, 0, badtq, 2, a, st), PST_E_RANGE);
        }
    }
    memset(&m, SENTINEL, sizeof m);
    mc = m;
    REJECT(pst_laxity_metrics_eval(NULL, &m), PST_E_NULL, &m, &mc, sizeof m);
    REJECT(pst_laxity_metrics_eval(&cap, NULL), PST_E_NULL, &m, &mc, sizeof m);
    REJECT(pst_laxity_metrics_eval(&unready, &m), PST_E_ARG, &m, &mc, sizeof m);

    memset(&pose, SENTINEL, sizeof pose);
    posec = pose;
    REJECT(pst_dof_pose(PST_DOF_IR, 0, 0, NULL), PST_E_NULL, &pose, &posec, sizeof pose);
    dof_e = 4;
    REJECT(pst_dof_pose((pst_dof)dof_e, 0, 0, &pose), PST_E_ARG, &pose, &posec, sizeof pose);
    for (i = 0; i < NBAD; i++) {
        REJECT(pst_dof_pose(PST_DOF_IR, bad_real(i), 0, &pose), PST_E_NONFINITE, &pose, &posec,
               sizeof pose);
        REJECT(pst_dof_pose(PST_DOF_IR, 0, bad_real(i), &pose), PST_E_NONFINITE, &pose, &posec,
               sizeof pose);
    }
    REJECT(pst_dof_pose(PST_DOF_ER, -46, 0, &pose), PST_E_RANGE, &pose, &posec, sizeof pose);
    REJECT(pst_dof_pose(PST_DOF_ER, 136, 0, &pose), PST_E_RANGE, &pose, &posec, sizeof pose);
    REJECT(pst_dof_pose(PST_DOF_ER, 0, -181, &pose), PST_E_RANGE, &pose, &posec, sizeof pose);
    REJECT(pst_dof_pose(PST_DOF_ER, 0, 181, &pose), PST_E_RANGE, &pose, &posec, sizeof pose);

    memset(&t, SENTINEL, sizeof t);
    tc = t;
    REJECT(pst_dof_restoring_torque(NULL, PST_DOF_IR, 0, 0, &t), PST_E_NULL, &t, &tc, sizeof t);
    REJECT(pst_dof_restoring_torque(&cap, PST_DOF_IR, 0, 0, NULL), PST_E_NULL, &t, &tc, sizeof t);
    REJECT(pst_dof_restoring_torque(&unready, PST_DOF_IR, 0, 0, &t), PST_E_ARG, &t, &tc, sizeof t);
    REJECT(pst_dof_restoring_torque(&cap, (pst_dof)dof_e, 0, 0, &t), PST_E_ARG, &t, &tc, sizeof t);
    for (i = 0; i < NBAD; i++) {
        REJECT(pst_dof_restoring_torque(&cap, PST_DOF_AB, bad_real(i), 0, &t), PST_E_NONFINITE, &t,
               &tc, sizeof t);
        REJECT(pst_dof_restoring_torque(&cap, PST_DOF_AB, 0, bad_real(i), &t), PST_E_NONFINITE, &t,
               &tc, sizeof t);
    }
    REJECT(pst_dof_restoring_torque(&cap, PST_DOF_AD, 140, 0, &t), PST_E_RANGE, &t, &tc, sizeof t);
    REJECT(pst_dof_restoring_torque(&cap, PST_DOF_AD, 0, 200, &t), PST_E_RANGE, &t, &tc, sizeof t);
}

/* pst_effects_laxity_curve with a torque offset (its own solve path) and
 * pst_effects_params_at: every rejection leaves the outputs untouched, also
 * when the bad value is not the first (the checks run before any write). */
static void test_effects_calls(void)
{
    static pst_capsule cap, unready;
    pst_capsule_params p, q, qc;
    pst_geometry g, go, goc;
    pst_effects fx, bad;
    pst_real tq[3] = {1, 2, 5}, badtq[3], a[3], ac[3];
    int st[3], stc[3], i, dof_e = 4;
    pst_effects_zero(NULL); /* accepted, nothing to do */
    nominal_inputs(&p, &g);
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    unready = cap;
    unready.ready = 0;
    pst_effects_zero(&fx);
    fx.torque_offset_Nm = PST_R(0.5);
    memset(a, SENTINEL, sizeof a);
    memcpy(ac, a, sizeof a);
    memset(st, SENTINEL, sizeof st);
    memcpy(stc, st, sizeof st);
    /* CURVE_REJECT (test_laxity_calls): rc, and a and st untouched */
    CURVE_REJECT(pst_effects_laxity_curve(NULL, &fx, PST_DOF_IR, 0, tq, 3, a, st), PST_E_NULL);
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_IR, 0, NULL, 3, a, st), PST_E_NULL);
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_IR, 0, tq, 3, NULL, st), PST_E_NULL);
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_IR, 0, tq, 3, a, NULL), PST_E_NULL);
    CURVE_REJECT(pst_effects_laxity_curve(&unready, &fx, PST_DOF_IR, 0, tq, 3, a, st), PST_E_ARG);
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, (pst_dof)dof_e, 0, tq, 3, a, st), PST_E_ARG);
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_IR, 0, tq, 0, a, st), PST_E_ARG);
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_IR, 0, tq, PST_CURVE_MAX_POINTS + 1, a, st),
              PST_E_ARG);
    /* the angles written over the torques they are solved from */
    memcpy(badtq, tq, sizeof tq);
    REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_IR, 0, badtq, 3, badtq, st), PST_E_ARG, badtq, tq,
           sizeof tq);
    CHECK(memcmp(st, stc, sizeof st) == 0);
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_IR, 136, tq, 3, a, st), PST_E_RANGE);
    for (i = 0; i < NBAD; i++) {
        CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_ER, bad_real(i), tq, 3, a, st), PST_E_NONFINITE);
        memcpy(badtq, tq, sizeof tq);
        badtq[2] = bad_real(i); /* the last point: the first two are valid */
        CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_ER, 0, badtq, 3, a, st), PST_E_NONFINITE);
    }
    memcpy(badtq, tq, sizeof tq);
    badtq[2] = 0;
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_ER, 0, badtq, 3, a, st), PST_E_RANGE);
    badtq[2] = PST_TORQUE_MAX_NM * PST_R(1.01);
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_ER, 0, badtq, 3, a, st), PST_E_RANGE);
    /* in range, but the offset takes it past the solver's range */
    badtq[2] = PST_TORQUE_MAX_NM;
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &fx, PST_DOF_ER, 0, badtq, 3, a, st), PST_E_RANGE);
    bad = fx;
    bad.matrix_stiffness_Nm_deg = nan_();
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &bad, PST_DOF_ER, 0, tq, 3, a, st), PST_E_NONFINITE);
    bad.matrix_stiffness_Nm_deg = PST_R(-1.0);
    CURVE_REJECT(pst_effects_laxity_curve(&cap, &bad, PST_DOF_ER, 0, tq, 3, a, st), PST_E_RANGE);

    /* pst_effects_check: each field non-finite on its own */
    for (i = 0; i < 6; i++) {
        pst_effects e;
        pst_effects_zero(&e);
        CHECK_RC(pst_effects_set(&e, i + 1, nan_()), PST_OK);
        rejections++;
        CHECK_RC(pst_effects_check(&e), PST_E_NONFINITE);
    }

    /* pst_effects_params_at */
    fx.pubofemoral = PST_R(0.5);
    memset(&q, SENTINEL, sizeof q);
    qc = q;
    REJECT(pst_effects_params_at(NULL, &fx, 0, &q), PST_E_NULL, &q, &qc, sizeof q);
    REJECT(pst_effects_params_at(&p, &fx, 0, NULL), PST_E_NULL, &q, &qc, sizeof q);
    for (i = 0; i < NBAD; i++) REJECT(pst_effects_params_at(&p, &fx, bad_real(i), &q), PST_E_NONFINITE, &q, &qc, sizeof q);
    {
        pst_capsule_params hi = p;
        /* sector A stays in range, sector B leaves it: nothing written, not even sector A */
        hi.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_A] = PST_R(1.0);
        hi.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_B] = PST_PRESTRAIN_MAX - PST_R(0.1);
        REJECT(pst_effects_params_at(&hi, &fx, 0, &q), PST_E_RANGE, &q, &qc, sizeof q);
        hi.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_B] = nan_();
        REJECT(pst_effects_params_at(&hi, &fx, 0, &q), PST_E_NONFINITE, &q, &qc, sizeof q);
        /* in place: the two sectors move by pubofemoral * (1 - f / 90), the rest is kept */
        hi = p;
        q = p;
        CHECK_RC(pst_effects_params_at(&q, &fx, 45, &q), PST_OK);
        CHECK_NEAR(q.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_A], p.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_A] + 0.25,
                   1e-6);
        CHECK_NEAR(q.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_B], p.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_B] + 0.25,
                   1e-6);
        q.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_A] = p.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_A];
        q.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_B] = p.prestrain[PST_EFFECT_PUBOFEMORAL_SECTOR_B];
        /* field by field: the struct's tail padding is not a value (valgrind) */
        CHECK(memcmp(q.stiffness, hi.stiffness, sizeof q.stiffness) == 0);
        CHECK(memcmp(q.prestrain, hi.prestrain, sizeof q.prestrain) == 0);
        CHECK(q.twist_deg == hi.twist_deg && q.convention == hi.convention);
    }

    /* pst_effects_apply: the wrap diameter leaves the capsule's range */
    pst_effects_zero(&fx);
    memset(&go, SENTINEL, sizeof go);
    goc = go;
    g.wrap_diameter = PST_WRAP_DIAMETER_MAX - PST_R(1.0);
    fx.wrap_radius_mm = PST_R(1.0);
    REJECT(pst_effects_apply(&p, &g, &fx, &q, &go), PST_E_RANGE, &go, &goc, sizeof go);
    g.wrap_diameter = PST_WRAP_DIAMETER_MIN + PST_R(1.0);
    fx.wrap_radius_mm = PST_R(-1.0);
    REJECT(pst_effects_apply(&p, &g, &fx, &q, &go), PST_E_RANGE, &go, &goc, sizeof go);
}

/* A torque offset: a point it takes to no load is preloaded (angle 0), the
 * others are the base curve at the shifted torque; more points than one
 * solve chunk; all points preloaded. */
static void test_effects_offset_curve(void)
{
    static pst_capsule cap;
    pst_capsule_params p;
    pst_geometry g;
    pst_effects fx;
    pst_real tq[20], a[20], one;
    int st[20], s1, i;
    nominal_inputs(&p, &g);
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    pst_effects_zero(&fx);
    fx.torque_offset_Nm = PST_R(-0.5);
    for (i = 0; i < 20; i++) tq[i] = PST_R(0.25) * (pst_real)(i + 1);
    CHECK_RC(pst_effects_laxity_curve(&cap, &fx, PST_DOF_IR, 30, tq, 20, a, st), PST_OK);
    for (i = 0; i < 20; i++) {
        pst_real t = tq[i] + fx.torque_offset_Nm;
        if (!(t > 0)) {
            CHECK(st[i] == PST_E_PRELOADED && a[i] == 0);
            continue;
        }
        CHECK_RC(pst_laxity_curve(&cap, PST_DOF_IR, 30, &t, 1, &one, &s1), PST_OK);
        CHECK(st[i] == s1);
        CHECK_NEAR(a[i], one, 1e-4); /* a curve warm-starts each torque: agreement, not bits */
    }
    CHECK(st[0] == PST_E_PRELOADED && st[1] == PST_E_PRELOADED && st[2] == PST_OK);
    /* every point preloaded: no solve at all, still a valid call */
    CHECK_RC(pst_effects_laxity_curve(&cap, &fx, PST_DOF_ER, 30, tq, 2, a, st), PST_OK);
    CHECK(st[0] == PST_E_PRELOADED && st[1] == PST_E_PRELOADED && a[0] == 0 && a[1] == 0);
}

/* The envelope, what-if and implant entry points against NULL, non-finite
 * and out-of-range arguments: the status, and the output untouched. */
static void test_envelope_calls(void)
{
    static pst_capsule cap, unready;
    static pst_envelope_map map, mapc;
    static pst_whatif_work work;
    pst_capsule_params p;
    pst_geometry g;
    pst_implant im;
    pst_pose pose, posec;
    pst_path_torque pt, ptc;
    pst_manoeuvre_result mr, mrc;
    pst_half_angles ha, hac;
    pst_impingement ip, ipc;
    pst_alternative alts[PST_WHATIF_DEFAULT_MAX], altsc[PST_WHATIF_DEFAULT_MAX];
    pst_whatif_result res[2];
    pst_real d, dc;
    unsigned n, nc, order[2];
    int i, which_e = 2;
    nominal_inputs(&p, &g);
    pst_implant_nominal(&im);
    pst_implant_nominal(NULL); /* accepted, nothing to do */
    CHECK_RC(pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
    unready = cap;
    unready.ready = 0;

    memset(&pose, SENTINEL, sizeof pose);
    posec = pose;
    REJECT(pst_manoeuvre_pose(PST_MANOEUVRE_ANTERIOR, 0, NULL), PST_E_NULL, &pose, &posec, sizeof pose);
    REJECT(pst_manoeuvre_pose((pst_manoeuvre)which_e, 0, &pose), PST_E_ARG, &pose, &posec, sizeof pose);
    for (i = 0; i < NBAD; i++)
        REJECT(pst_manoeuvre_pose(PST_MANOEUVRE_POSTERIOR, bad_real(i), &pose), PST_E_NONFINITE, &pose, &posec,
               sizeof pose);
    REJECT(pst_manoeuvre_pose(PST_MANOEUVRE_POSTERIOR, PST_R(-0.01), &pose), PST_E_RANGE, &pose, &posec,
           sizeof pose);
    REJECT(pst_manoeuvre_pose(PST_MANOEUVRE_POSTERIOR, (pst_real)PST_PATH_SPAN_DEG + PST_R(0.01), &pose),
           PST_E_RANGE, &pose, &posec, sizeof pose);

    memset(&pt, SENTINEL, sizeof pt);
    ptc = pt;
    REJECT(pst_manoeuvre_torque(NULL, PST_MANOEUVRE_ANTERIOR, 10, &pt), PST_E_NULL, &pt, &ptc, sizeof pt);
    REJECT(pst_manoeuvre_torque(&cap, PST_MANOEUVRE_ANTERIOR, 10, NULL), PST_E_NULL, &pt, &ptc, sizeof pt);
    REJECT(pst_manoeuvre_torque(&cap, PST_MANOEUVRE_ANTERIOR, nan_(), &pt), PST_E_NONFINITE, &pt, &ptc, sizeof pt);

    memset(&mr, SENTINEL, sizeof mr);
    mrc = mr;
    REJECT(pst_manoeuvre_eval(&cap, &im, PST_MANOEUVRE_ANTERIOR, NULL), PST_E_NULL, &mr, &mrc, sizeof mr);
    REJECT(pst_manoeuvre_eval(NULL, &im, PST_MANOEUVRE_ANTERIOR, &mr), PST_E_NULL, &mr, &mrc, sizeof mr);
    REJECT(pst_manoeuvre_eval(&cap, NULL, PST_MANOEUVRE_ANTERIOR, &mr), PST_E_NULL, &mr, &mrc, sizeof mr);
    REJECT(pst_manoeuvre_eval(&unready, &im, PST_MANOEUVRE_ANTERIOR, &mr), PST_E_ARG, &mr, &mrc, sizeof mr);
    REJECT(pst_manoeuvre_eval(&cap, &im, (pst_manoeuvre)which_e, &mr), PST_E_ARG, &mr, &mrc, sizeof mr);

    memset(&map, SENTINEL, sizeof map);
    mapc = map;
    REJECT(pst_envelope_map_eval(&cap, &im, 2, NULL), PST_E_NULL, &map, &mapc, sizeof map);
    REJECT(pst_envelope_map_eval(NULL, &im, 2, &map), PST_E_NULL, &map, &mapc, sizeof map);
    for (i = 0; i < NBAD; i++)
        REJECT(pst_envelope_map_eval(&cap, &im, bad_real(i), &map), PST_E_NONFINITE, &map, &mapc, sizeof map);
    REJECT(pst_envelope_map_eval(&cap, &im, 0, &map), PST_E_RANGE, &map, &mapc, sizeof map);
    REJECT(pst_envelope_map_eval(&cap, &im, PST_TORQUE_MAX_NM * PST_R(1.01), &map), PST_E_RANGE, &map, &mapc,
           sizeof map);

    memset(alts, SENTINEL, sizeof alts);
    memcpy(altsc, alts, sizeof alts);
    memset(&n, SENTINEL, sizeof n);
    nc = n;
    REJECT(pst_whatif_default_set(&im, NULL, PST_WHATIF_DEFAULT_MAX, &n), PST_E_NULL, &n, &nc, sizeof n);
    REJECT(pst_whatif_default_set(&im, alts, PST_WHATIF_DEFAULT_MAX, NULL), PST_E_NULL, alts, altsc, sizeof alts);
    REJECT(pst_whatif_default_set(&im, alts, PST_WHATIF_DEFAULT_MAX - 1, &n), PST_E_ARG, alts, altsc, sizeof alts);
    /* a non-finite alternative: that alternative's status, not the call's */
    memset(alts, 0, sizeof alts);
    alts[0].kind = PST_ALT_CUP_ANTEVERSION;
    alts[0].value = nan_();
    alts[1].kind = PST_ALT_LIPPED;
    alts[1].value = PST_R(2.0);
    alts[1].value2 = inf_();
    CHECK_RC(pst_whatif_eval(&p, &g, PST_SIDE_RIGHT, &im, alts, 2, res, order, &work), PST_OK);
    CHECK(res[0].status == PST_E_NONFINITE && res[1].status == PST_E_NONFINITE);

    memset(&d, SENTINEL, sizeof d);
    dc = d;
    REJECT(pst_implant_bearing_diameter(&im, NULL), PST_E_NULL, &d, &dc, sizeof d);
    memset(&ha, SENTINEL, sizeof ha);
    hac = ha;
    REJECT(pst_implant_half_angles(&im, NULL), PST_E_NULL, &ha, &hac, sizeof ha);
    memset(&ip, SENTINEL, sizeof ip);
    ipc = ip;
    CHECK_RC(pst_manoeuvre_pose(PST_MANOEUVRE_ANTERIOR, 10, &pose), PST_OK);
    REJECT(pst_impingement_at(&im, &pose, NULL), PST_E_NULL, &ip, &ipc, sizeof ip);
    REJECT(pst_impingement_at(&im, NULL, &ip), PST_E_NULL, &ip, &ipc, sizeof ip);
    {
        pst_implant bad = im;
        bad.liner = PST_LINER_DUAL_MOBILITY + 1;
        REJECT(pst_implant_half_angles(&bad, &ha), PST_E_ARG, &ha, &hac, sizeof ha);
        bad = im;
        bad.cup_inclination_deg = PST_R(70.5);
        REJECT(pst_implant_half_angles(&bad, &ha), PST_E_RANGE, &ha, &hac, sizeof ha);
    }
    {
        static pst_capsule out;
        memset(&out, SENTINEL, sizeof out);
        out.ready = PST_CAPSULE_READY;
        rejections++;
        CHECK_RC(pst_implant_capsule(&cap, &im, NULL), PST_E_NULL);
        CHECK_RC(pst_implant_capsule(NULL, &im, &out), PST_E_NULL);
        CHECK(out.ready != PST_CAPSULE_READY); /* documented: marked not ready */
    }
}

/* The regression models of pst_predict_with / pst_knee_predict_with: a copy
 * of a shipped table corrupted one way at a time is refused (PST_E_ARG,
 * output untouched); NULL arguments of the prediction helpers. */
static void test_prediction_models(void)
{
    static pst_regression_set hip, hipc;
    static pst_knee_regression_set knee, kneec;
    static pst_knee_laxity lax;
    static pst_knee_prediction kp, kpc;
    static pst_knee_predict_work kw;
    static pst_knee_prediction_check kc, kcc;
    static pst_knee_bundle b[2], bc[2];
    pst_prediction pr, prc;
    pst_real laxity[PST_METRIC_COUNT], scores[PST_SHAPE_MODES];
    int metric[PST_PREDICT_MAX_METRICS], i, set;
    unsigned n;
    memset(laxity, 0, sizeof laxity);
    memset(scores, 0, sizeof scores);
    memset(&pr, SENTINEL, sizeof pr);
    prc = pr;
    hipc = *pst_regression_table_set(1);
    REJECT(pst_predict_with(&hipc, NULL, scores, &pr), PST_E_NULL, &pr, &prc, sizeof pr);
    REJECT(pst_predict_with(&hipc, laxity, NULL, &pr), PST_E_NULL, &pr, &prc, sizeof pr);
    rejections++;
    CHECK_RC(pst_predict_with(&hipc, laxity, scores, NULL), PST_E_NULL);
    for (i = 0; i < 8; i++) {
        hip = hipc;
        switch (i) {
        case 0: hip.dof_mask = 0; break;
        case 1: hip.dof_mask = 1 << PST_DOF_COUNT; break;
        case 2: hip.flexion_mask = 0; break;
        case 3: hip.flexion_mask = 1 << PST_METRIC_FLEXIONS; break;
        case 4: hip.input_min[0] = nan_(); break;
        case 5: hip.input_max[hip.n_terms - 1] = inf_(); break;
        case 6: hip.intercept[PST_PREDICT_OUTPUTS - 1] = nan_(); break;
        default: hip.input_min[1] = hip.input_max[1] + 1; break;
        }
        REJECT(pst_predict_with(&hip, laxity, scores, &pr), PST_E_ARG, &pr, &prc, sizeof pr);
    }
    memset(metric, SENTINEL, sizeof metric);
    memset(&n, SENTINEL, sizeof n);
    rejections += 2;
    CHECK_RC(pst_predict_set_metrics(1, NULL, &n), PST_E_NULL);
    CHECK_RC(pst_predict_set_metrics(1, metric, NULL), PST_E_NULL);

    memset(&kp, SENTINEL, sizeof kp);
    kpc = kp;
    kneec = *pst_knee_regression_table_set(PST_KNEE_PREDICT_SETS); /* the fewest terms */
    REJECT(pst_knee_predict_with(&kneec, NULL, &kp), PST_E_NULL, &kp, &kpc, sizeof kp);
    rejections++;
    CHECK_RC(pst_knee_predict_with(&kneec, &lax, NULL), PST_E_NULL);
    for (i = 0; i < 7; i++) {
        knee = kneec;
        switch (i) {
        case 0: knee.vv_mask = 1 << PST_KNEE_VV_FLEXIONS; break;
        case 1: knee.ap_mask = 1 << PST_KNEE_AP_FLEXIONS; break;
        case 2: knee.vv_mask = knee.ap_mask = 0; break;
        case 3: knee.intercept[0] = nan_(); break;
        case 4: knee.coef[0][PST_KNEE_PREDICT_MAX_TERMS - 1] = PST_R(1.0); break; /* beyond n_terms */
        case 5: knee.input_max[0] = nan_(); break;
        default: knee.n_terms--; break;
        }
        REJECT(pst_knee_predict_with(&knee, &lax, &kp), PST_E_ARG, &kp, &kpc, sizeof kp);
    }
    rejections += 3;
    CHECK_RC(pst_knee_predict_choose(&lax, NULL), PST_E_NULL);
    CHECK_RC(pst_knee_predict_choose(NULL, &set), PST_E_NULL);
    CHECK_RC(pst_knee_predict_build(NULL, 1, &kw), PST_E_NULL);
    rejections++;
    CHECK_RC(pst_knee_predict_build(&kp, 1, NULL), PST_E_NULL);

    /* apply: NULLs and a non-finite pre-strain shift, out untouched */
    memset(&kp, 0, sizeof kp);
    CHECK_RC(pst_knee_anchor_bundle(0, &b[0]), PST_OK);
    CHECK_RC(pst_knee_anchor_bundle(1, &b[1]), PST_OK);
    memcpy(bc, b, sizeof b);
    REJECT(pst_knee_predict_apply(b, 2, NULL, b), PST_E_NULL, b, bc, sizeof b);
    REJECT(pst_knee_predict_apply(b, 2, &kp, NULL), PST_E_NULL, b, bc, sizeof b);
    kp.prestrain[PST_KNEE_STRUCTURES - 1] = nan_();
    REJECT(pst_knee_predict_apply(b, 2, &kp, b), PST_E_NONFINITE, b, bc, sizeof b);

    memset(&kc, SENTINEL, sizeof kc);
    kcc = kc;
    REJECT(pst_knee_predict_check(&lax, NULL, 1, &kw, &kc), PST_E_NULL, &kc, &kcc, sizeof kc);
    REJECT(pst_knee_predict_check(&lax, &kp, 1, NULL, &kc), PST_E_NULL, &kc, &kcc, sizeof kc);
    rejections++;
    CHECK_RC(pst_knee_predict_check(&lax, &kp, 1, &kw, NULL), PST_E_NULL);
}

/* pst_calibrate's request checks that no other case reaches (a non-finite
 * start twist; a bad observation with bad_obs NULL), pst_laxity_sensitivity's
 * NULL arguments and pst_ellipse_frame's: status, outputs untouched. */
static void test_calibrate_requests(void)
{
    static pst_calibrate_work w;
    static pst_calibrate_result r, rc_;
    static pst_capsule scratch;
    pst_capsule_params p, start;
    pst_geometry g;
    pst_observation obs[2] = {{PST_DOF_IR, 0, 2, 20}, {PST_DOF_ER, 0, 2, 30}};
    pst_real ang, angc, grad[PST_CALIB_PARAMS], gradc[PST_CALIB_PARAMS];
    pst_real nrm[3], u[3], v[3], nc[3];
    pst_ellipse e;
    int i;
    nominal_inputs(&p, &g);
    memset(&r, SENTINEL, sizeof r);
    rc_ = r;
    start = p;
    start.twist_deg = nan_();
    REJECT(pst_calibrate(&g, &start, obs, 2, NULL, &w, &r, NULL), PST_E_NONFINITE, &r, &rc_, sizeof r);
    obs[1].angle_deg = nan_();
    REJECT(pst_calibrate(&g, &p, obs, 2, NULL, &w, &r, NULL), PST_E_NONFINITE, &r, &rc_, sizeof r);
    obs[1].angle_deg = PST_R(30.0);
    {
        /* a torque offset: a valid torque it takes past the solver's range is
         * PST_E_RANGE; one it takes to no load is preloaded at the start (bad_obs) */
        pst_calibrate_options o;
        unsigned bad = 99;
        memset(&o, 0, sizeof o);
        o.effects.torque_offset_Nm = PST_R(1.0);
        obs[1].torque_Nm = PST_TORQUE_MAX_NM;
        REJECT(pst_calibrate(&g, &p, obs, 2, &o, &w, &r, &bad), PST_E_RANGE, &r, &rc_, sizeof r);
        o.effects.torque_offset_Nm = PST_R(-1.0);
        obs[1].torque_Nm = PST_R(0.5);
        REJECT(pst_calibrate(&g, &p, obs, 2, &o, &w, &r, &bad), PST_E_PRELOADED, &r, &rc_, sizeof r);
        CHECK(bad == 1);
        obs[1].torque_Nm = PST_R(2.0);
    }

    memset(&ang, SENTINEL, sizeof ang);
    angc = ang;
    memset(grad, SENTINEL, sizeof grad);
    memcpy(gradc, grad, sizeof grad);
    for (i = 0; i < 6; i++) {
        const pst_capsule_params *pp = i == 0 ? NULL : &p;
        const pst_geometry *gg = i == 1 ? NULL : &g;
        const pst_observation *oo = i == 2 ? NULL : &obs[0];
        pst_capsule *ss = i == 3 ? NULL : &scratch;
        pst_real *aa = i == 4 ? NULL : &ang;
        pst_real *dd = i == 5 ? NULL : grad;
        REJECT(pst_laxity_sensitivity(pp, gg, PST_SIDE_RIGHT, 1, oo, ss, aa, dd), PST_E_NULL, grad, gradc,
               sizeof grad);
        CHECK(memcmp(&ang, &angc, sizeof ang) == 0);
    }

    memset(&e, 0, sizeof e);
    e.inclination_deg = 60;
    e.version_deg = 20;
    memset(nrm, SENTINEL, sizeof nrm);
    memcpy(nc, nrm, sizeof nrm);
    memcpy(u, nrm, sizeof nrm);
    memcpy(v, nrm, sizeof nrm);
    REJECT(pst_ellipse_frame(NULL, nrm, u, v), PST_E_NULL, nrm, nc, sizeof nrm);
    REJECT(pst_ellipse_frame(&e, NULL, u, v), PST_E_NULL, u, nc, sizeof u);
    REJECT(pst_ellipse_frame(&e, nrm, NULL, v), PST_E_NULL, nrm, nc, sizeof nrm);
    REJECT(pst_ellipse_frame(&e, nrm, u, NULL), PST_E_NULL, nrm, nc, sizeof nrm);
}

static void test_names_and_defaults(void)
{
    int dof_e = 4;
    rejections += 4;
    CHECK(pst_dof_name((pst_dof)dof_e) == NULL);
    dof_e = -1;
    CHECK(pst_dof_name((pst_dof)dof_e) == NULL);
    CHECK(strcmp(pst_strerror(1), "unknown status") == 0);
    CHECK(strcmp(pst_strerror(-12345), "unknown status") == 0);
    {
        /* every status has its own message */
        int a, b;
        for (a = PST_OK; a >= PST_E_IMPINGED; a--) {
            CHECK(strcmp(pst_strerror(a), "unknown status") != 0);
            for (b = PST_OK; b > a; b--) CHECK(strcmp(pst_strerror(a), pst_strerror(b)) != 0);
        }
        CHECK(strcmp(pst_strerror(PST_E_IMPINGED - 1), "unknown status") == 0);
    }
    /* the defaults fillers accept NULL without crashing */
    pst_geometry_nominal(NULL);
    pst_capsule_params_nominal(NULL);
    CHECK(pst_version() == PST_VERSION_NUMBER);
}

int main(void)
{
    test_fibre_law();
    test_path_wrap();
    test_fibre_prepare();
    test_bundle();
    test_capsule_init();
    test_pose_rotation();
    test_capsule_calls();
    test_laxity_calls();
    test_effects_calls();
    test_effects_offset_curve();
    test_envelope_calls();
    test_prediction_models();
    test_calibrate_requests();
    test_names_and_defaults();
    printf("test_badinput: %d rejection cases exercised\n", rejections);
    return check_report("test_badinput");
}
