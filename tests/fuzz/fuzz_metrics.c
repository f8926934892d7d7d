/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_metrics.c - libFuzzer harness: the laxity solvers and the effects on
 * arbitrary numbers (fuzz_util.h: header bytes, then real patches).
 * Header: side, dof (4 = invalid), curve size (0..PST_CURVE_MAX_POINTS + 2),
 * mode (bit 0: the 40-metric evaluations, the expensive part; bits 1-2: the
 * convention, 2 and 3 invalid; bit 3: a translation in pst_bundle_eval's
 * pose), sensitivity twist flag.
 * Fields: the capsule (28, fuzz_util.h), the pose (3), flexion, angle, the
 * four effects, the observation point (flexion, torque, angle), the curve's
 * torques (PST_CURVE_MAX_POINTS).
 * Calls: pst_capsule_init, pst_pose_rotation, pst_capsule_load_at,
 * pst_capsule_sector_forces, pst_dof_pose, pst_dof_restoring_torque,
 * pst_laxity_curve, pst_laxity_metrics_eval, pst_effects_check,
 * pst_effects_apply, pst_effects_laxity_curve, pst_effects_metrics_eval,
 * pst_laxity_sensitivity, pst_effects_predict, pst_bundle_eval,
 * pst_fibre_prepare, pst_ellipse_frame.
 * Seeds: tests/fuzz/corpus/metrics/ (tests/fuzz/make_seeds.py). */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define NCURVE (PST_CURVE_MAX_POINTS + 2)
#define NF (FZ_CAPSULE_FIELDS + 3 + 2 + 4 + 3 + PST_CURVE_MAX_POINTS)

typedef struct fz_case {
    pst_capsule_params p;
    pst_geometry g;
    pst_pose pose;
    pst_real flexion, angle;
    pst_effects fx;
    pst_observation point;
    pst_real tq[NCURVE];
    pst_side side;
    pst_dof dof;
    unsigned n, mode;
    int with_twist;
} fz_case;

static void read_case(fz_in *in, fz_case *c)
{
    pst_real *f[NF];
    unsigned i, nf;
    c->side = (pst_side)(fz_byte(in) % 3); /* 2 is invalid */
    c->dof = (pst_dof)(fz_byte(in) % 5);
    c->n = fz_byte(in) % (NCURVE + 1);
    c->mode = fz_byte(in);
    c->with_twist = (int)(fz_byte(in) & 1u);
    nf = fz_capsule_fields(&c->p, &c->g, f);
    c->p.convention = (int)((c->mode >> 1) & 3u);
    c->pose.flexion_deg = 30;
    c->pose.adduction_deg = 10;
    c->pose.internal_rotation_deg = -20;
    c->flexion = 45;
    c->angle = 20;
    pst_effects_zero(&c->fx);
    c->point.dof = (int)c->dof;
    c->point.flexion_deg = 30;
    c->point.torque_Nm = 5;
    c->point.angle_deg = 20;
    for (i = 0; i < NCURVE; i++) c->tq[i] = (pst_real)(1 + i % 10) * (pst_real)0.5;
    f[nf++] = &c->pose.flexion_deg;
    f[nf++] = &c->pose.adduction_deg;
    f[nf++] = &c->pose.internal_rotation_deg;
    f[nf++] = &c->flexion;
    f[nf++] = &c->angle;
    f[nf++] = &c->fx.twist_deg;
    f[nf++] = &c->fx.neutral_offset_deg;
    f[nf++] = &c->fx.wrap_radius_mm;
    f[nf++] = &c->fx.matrix_stiffness_Nm_deg;
    f[nf++] = &c->point.flexion_deg;
    f[nf++] = &c->point.torque_Nm;
    f[nf++] = &c->point.angle_deg;
    for (i = 0; i < PST_CURVE_MAX_POINTS; i++) f[nf++] = &c->tq[i];
    fz_patch(in, f, nf);
}

static void pose_calls(const pst_capsule *cap, const fz_case *c)
{
    pst_capsule_load load;
    pst_real forces[PST_SECTORS], r[9], torque;
    pst_pose dp;
    fz_fill(r, sizeof r);
    if (FZ_CALL(pst_pose_rotation(&c->pose, c->side, r), r, sizeof r)) {
        REQUIRE(fz_in_range(r, 9, -1 - (pst_real)1e-4, 1 + (pst_real)1e-4));
    }
    fz_fill(&load, sizeof load);
    if (FZ_CALL(pst_capsule_load_at(cap, &c->pose, &load), &load, sizeof load)) {
        REQUIRE(isfinite(load.flexion_Nm) && isfinite(load.adduction_Nm));
        REQUIRE(isfinite(load.internal_rotation_Nm) && fz_finite(load.moment_Nm, 3));
        REQUIRE(isfinite(load.energy_J) && load.energy_J >= 0);
        REQUIRE(isfinite(load.max_tension_N) && load.max_tension_N >= 0);
    }
    fz_fill(forces, sizeof forces);
    if (FZ_CALL(pst_capsule_sector_forces(cap, &c->pose, forces), forces, sizeof forces))
        REQUIRE(fz_nonneg(forces, PST_SECTORS));
    fz_fill(&dp, sizeof dp);
    if (FZ_CALL(pst_dof_pose(c->dof, c->flexion, c->angle, &dp), &dp, sizeof dp))
        REQUIRE(isfinite(dp.flexion_deg) && isfinite(dp.adduction_deg) &&
                isfinite(dp.internal_rotation_deg));
    fz_fill(&torque, sizeof torque);
    if (FZ_CALL(pst_dof_restoring_torque(cap, c->dof, c->flexion, c->angle, &torque), &torque,
                sizeof torque))
        REQUIRE(isfinite(torque));
}

/* pst_laxity_curve and pst_effects_laxity_curve: on OK per-point statuses and
 * angles (the effects curve is shifted by the neutral offset); on an error
 * other than PST_E_NUMERIC both buffers untouched. */
static void check_curve(int rc, unsigned n, const pst_real *angles, const int *st, pst_real shift)
{
    unsigned i;
    REQUIRE(fz_status_valid(rc));
    if (rc == PST_OK) {
        for (i = 0; i < n; i++) {
            REQUIRE(fz_point_status(st[i]) && isfinite(angles[i]));
            REQUIRE(angles[i] >= -(pst_real)PST_LAXITY_NEG_DEG - fabs(shift) &&
                    angles[i] <= (pst_real)PST_LAXITY_MAX_DEG + fabs(shift));
            REQUIRE(st[i] == PST_OK || angles[i] == 0);
        }
    } else if (rc == PST_E_NUMERIC) {
        for (i = 0; i < n; i++) REQUIRE(angles[i] == 0 && st[i] == rc);
    } else {
        REQUIRE(fz_untouched(angles, NCURVE * sizeof *angles));
        REQUIRE(fz_untouched(st, NCURVE * sizeof *st));
    }
}

static void curve_calls(const pst_capsule *cap, const fz_case *c)
{
    pst_real angles[NCURVE];
    int st[NCURVE];
    fz_fill(angles, sizeof angles);
    fz_fill(st, sizeof st);
    check_curve(pst_laxity_curve(cap, c->dof, c->flexion, c->tq, c->n, angles, st), c->n, angles,
                st, 0);
    fz_fill(angles, sizeof angles);
    fz_fill(st, sizeof st);
    check_curve(pst_effects_laxity_curve(cap, &c->fx, c->dof, c->flexion, c->tq, c->n, angles, st),
                c->n, angles, st, c->fx.neutral_offset_deg);
    if (c->mode & 1u) {
        pst_laxity_metrics m;
        fz_fill(&m, sizeof m);
        if (FZ_CALL(pst_laxity_metrics_eval(cap, &m), &m, sizeof m)) fz_check_metrics(&m);
    }
}

/* The effects on the parameters and geometry; with the effects applied, the
 * effects' metrics and point predictions on the re-built capsule. */
/* pst_effects_predict at the case's point, one per torque of the curve. */
static void predict_call(const fz_case *c, pst_capsule *scratch)
{
    pst_observation pts[NCURVE];
    pst_real angles[NCURVE];
    int st[NCURVE], rc;
    unsigned i;
    for (i = 0; i < c->n; i++) {
        pts[i] = c->point;
        pts[i].torque_Nm = c->tq[i];
    }
    fz_fill(angles, sizeof angles);
    fz_fill(st, sizeof st);
    rc = pst_effects_predict(&c->p, &c->g, &c->fx, (int)c->side, pts, c->n, scratch, angles, st);
    REQUIRE(fz_status_valid(rc));
    if (rc == PST_OK)
        for (i = 0; i < c->n; i++) REQUIRE(fz_point_status(st[i]) && isfinite(angles[i]));
}

static void effects_calls(const fz_case *c, pst_capsule *scratch)
{
    pst_capsule_params p2;
    pst_geometry g2;
    int rc = pst_effects_check(&c->fx);
    REQUIRE(fz_status_valid(rc));
    fz_fill(&p2, sizeof p2);
    fz_fill(&g2, sizeof g2);
    rc = pst_effects_apply(&c->p, &c->g, &c->fx, &p2, &g2);
    REQUIRE(FZ_CALL(rc, &p2, sizeof p2) == FZ_CALL(rc, &g2, sizeof g2));
    if (rc == PST_OK) {
        REQUIRE(p2.twist_deg >= -PST_TWIST_MAX_DEG && p2.twist_deg <= PST_TWIST_MAX_DEG);
        REQUIRE(g2.wrap_diameter >= PST_WRAP_DIAMETER_MIN && g2.wrap_diameter <= PST_WRAP_DIAMETER_MAX);
        if ((c->mode & 1u) && pst_capsule_init(scratch, &p2, &g2, c->side) == PST_OK) {
            pst_laxity_metrics m;
            fz_fill(&m, sizeof m);
            if (FZ_CALL(pst_effects_metrics_eval(scratch, &c->fx, &m), &m, sizeof m)) {
                unsigned i;
                for (i = 0; i < PST_METRIC_COUNT; i++)
                    REQUIRE(fz_point_status(m.status[i]) && isfinite(m.angle_deg[i]));
            }
        }
    }
    predict_call(c, scratch);
}

static void sensitivity_call(const fz_case *c, pst_capsule *scratch)
{
    pst_real grad[PST_CALIB_PARAMS + 1], angle;
    int rc;
    fz_fill(grad, sizeof grad);
    fz_fill(&angle, sizeof angle);
    rc = pst_laxity_sensitivity(&c->p, &c->g, (int)c->side, c->with_twist, &c->point, scratch,
                                &angle, grad);
    REQUIRE(fz_status_valid(rc));
    if (rc == PST_OK) {
        REQUIRE(fz_finite(grad, PST_CALIB_PARAMS) && isfinite(angle));
        REQUIRE(angle >= -(pst_real)PST_LAXITY_NEG_DEG && angle <= (pst_real)PST_LAXITY_MAX_DEG);
        REQUIRE(c->with_twist || grad[PST_CALIB_PARAMS - 1] == 0);
    }
    REQUIRE(fz_untouched(&grad[PST_CALIB_PARAMS], sizeof grad[0])); /* writes 13 entries only */
}

/* The fibre-level calls on the capsule's fibres (a capsule that failed to
 * build holds the sentinel pattern: non-finite fields): pst_bundle_eval over
 * the first n fibres (header bit 3: a translation, which wrapping fibres
 * reject), pst_fibre_prepare, pst_ellipse_frame of the rim. */
static void fibre_calls(const pst_capsule *cap, const fz_case *c)
{
    pst_rigid rig;
    pst_bundle_load bl;
    pst_real t[PST_CAPSULE_FIBRES], nrm[3], u[3], v[3];
    pst_fibre f = cap->fibre[0], f0 = cap->fibre[0];
    unsigned i, n = c->n % (PST_CAPSULE_FIBRES + 1);
    int rc;
    memset(&rig, 0, sizeof rig);
    if (pst_pose_rotation(&c->pose, c->side, rig.rotation) != PST_OK) rig.rotation[0] = c->angle;
    if (c->mode & 8u) {
        rig.translation[0] = c->angle;
        rig.translation[1] = c->flexion;
    }
    fz_fill(&bl, sizeof bl);
    fz_fill(t, sizeof t);
    rc = pst_bundle_eval(cap->fibre, n, &rig, &bl, t);
    if (FZ_CALL(rc, &bl, sizeof bl)) {
        REQUIRE(fz_finite(bl.force, 3) && fz_finite(bl.moment, 3) && isfinite(bl.energy) && bl.energy >= 0);
        REQUIRE(fz_nonneg(t, n) && fz_untouched(t + n, (PST_CAPSULE_FIBRES - n) * sizeof *t));
    } else if (!fz_untouched(t, sizeof t)) {
        for (i = 0; i < n; i++) REQUIRE(t[i] == 0);
    }
    rc = pst_fibre_prepare(&f, c->fx.wrap_radius_mm);
    REQUIRE(fz_status_valid(rc) && (rc == PST_OK || memcmp(&f, &f0, sizeof f) == 0));
    if (rc == PST_OK) REQUIRE(isfinite(f.origin_norm) && isfinite(f.insertion_norm) && isfinite(f.cos_wrap));
    fz_fill(nrm, sizeof nrm);
    fz_fill(u, sizeof u);
    fz_fill(v, sizeof v);
    if (FZ_CALL(pst_ellipse_frame(&c->g.rim, nrm, u, v), nrm, sizeof nrm)) {
        REQUIRE(fz_in_range(nrm, 3, -1 - (pst_real)1e-4, 1 + (pst_real)1e-4));
        REQUIRE(fz_in_range(u, 3, -1 - (pst_real)1e-4, 1 + (pst_real)1e-4));
        REQUIRE(fz_in_range(v, 3, -1 - (pst_real)1e-4, 1 + (pst_real)1e-4));
    } else {
        REQUIRE(fz_untouched(u, sizeof u) && fz_untouched(v, sizeof v));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static pst_capsule cap, scratch;
    fz_case c;
    fz_in in;
    int rc;
    in.p = data;
    in.n = size;
    read_case(&in, &c);
    fz_fill(&cap, sizeof cap);
    rc = pst_capsule_init(&cap, &c.p, &c.g, c.side);
    REQUIRE(fz_status_valid(rc));
    if (rc == PST_OK) fz_check_capsule(&cap);
    else REQUIRE(cap.ready != PST_CAPSULE_READY);
    pose_calls(&cap, &c); /* a capsule not ready must give PST_E_ARG */
    fibre_calls(&cap, &c);
    curve_calls(&cap, &c);
    effects_calls(&c, &scratch);
    sensitivity_call(&c, &scratch);
    return 0;
}
