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

static void test_names_and_defaults(void)
{
    int dof_e = 4;
    rejections += 4;
    CHECK(pst_dof_name((pst_dof)dof_e) == NULL);
    dof_e = -1;
    CHECK(pst_dof_name((pst_dof)dof_e) == NULL);
    CHECK(strcmp(pst_strerror(1), "unknown status") == 0);
    CHECK(strcmp(pst_strerror(-12345), "unknown status") == 0);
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
    test_names_and_defaults();
    printf("test_badinput: %d rejection cases exercised\n", rejections);
    return check_report("test_badinput");
}
