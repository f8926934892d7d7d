/* SPDX-License-Identifier: BSD-3-Clause */
/* implant.c - implant description, closed-form neck-on-liner impingement, and the
 * calibrated capsule placed on an implant. Conventions in pst_implant.h. */
#include "hip/hip.h"

void pst_implant_nominal(pst_implant *im)
{
    if (im == NULL) return;
    im->cup_inclination_deg = PST_R(40.0);
    im->cup_anteversion_deg = PST_R(20.0);
    im->stem_anteversion_deg = PST_R(15.0);
    im->neck_shaft_deg = PST_R(124.1);
    im->head_diameter_mm = PST_R(22.0);
    im->neck_diameter_mm = PST_R(12.0);
    im->lip_height_mm = PST_R(2.5);
    im->lip_position_deg = PST_R(45.0);
    im->outer_diameter_mm = PST_R(38.0);
    im->head_offset_mm = PST_R(0.0);
    im->bone_flexion_max_deg = PST_R(120.0);
    im->bone_extension_max_deg = PST_R(40.0);
    im->bone_ir_max_deg = PST_R(60.0);
    im->bone_er_max_deg = PST_R(60.0);
    im->liner = PST_LINER_DUAL_MOBILITY; /* as the Chapter-3 hips */
    im->bone_limits = 0;
}

/* radius the neck articulates against at the limiting rim */
static pst_real limiting_radius(const pst_implant *im)
{
    PST_ASSERT(im->head_diameter_mm > PST_R(0.0)); /* pst_implant_check ran */
    return PST_R(0.5) * (im->liner == PST_LINER_DUAL_MOBILITY ? im->outer_diameter_mm
                                                               : im->head_diameter_mm);
}

/* through the fixed-work pst_atan2 (|c|, |s| <= 1): libm's acosf and asinf were a
 * tenth of a manoeuvre's cycles on the Cortex-M4F; (1 - c)(1 + c) keeps the
 * root accurate near |c| = 1 */
static pst_real acos_deg(pst_real c)
{
    return pst_atan2(PST_M(sqrt)((PST_R(1.0) - c) * (PST_R(1.0) + c)), c) / PST_DEG;
}
static pst_real asin_deg(pst_real s)
{
    return pst_atan2(s, PST_M(sqrt)((PST_R(1.0) - s) * (PST_R(1.0) + s))) / PST_DEG;
}

int pst_implant_check(const pst_implant *im)
{
    /* each real field's accepted range, in the struct's order (pst_implant.h) */
    static const pst_real lo[14] = {PST_R(20.0), PST_R(-30.0), PST_R(-30.0), PST_R(110.0), PST_R(22.0),
                                    PST_R(6.0),  PST_R(0.0),   PST_R(0.0),   PST_R(36.0),  PST_R(-10.0),
                                    PST_R(0.0),  PST_R(0.0),   PST_R(0.0),   PST_R(0.0)};
    static const pst_real hi[14] = {PST_R(70.0), PST_R(60.0),  PST_R(60.0),  PST_R(150.0), PST_R(48.0),
                                    PST_R(20.0), PST_R(8.0),   PST_R(360.0), PST_R(70.0),  PST_R(10.0),
                                    PST_R(180.0), PST_R(90.0), PST_R(180.0), PST_R(180.0)};
    if (im == NULL) return PST_E_NULL;
    {
        int i;
        const pst_real v[14] = {im->cup_inclination_deg, im->cup_anteversion_deg,
                                im->stem_anteversion_deg, im->neck_shaft_deg, im->head_diameter_mm,
                                im->neck_diameter_mm, im->lip_height_mm, im->lip_position_deg,
                                im->outer_diameter_mm, im->head_offset_mm,
                                im->bone_flexion_max_deg, im->bone_extension_max_deg,
                                im->bone_ir_max_deg, im->bone_er_max_deg};
        for (i = 0; i < 14; i++)
            if (!pst_is_finite(v[i])) return PST_E_NONFINITE;
        if (im->liner < PST_LINER_STANDARD || im->liner > PST_LINER_DUAL_MOBILITY) return PST_E_ARG;
        if (im->bone_limits != 0 && im->bone_limits != 1) return PST_E_ARG;
        for (i = 0; i < 14; i++)
            if (!(v[i] >= lo[i] && v[i] <= hi[i])) return PST_E_RANGE;
    }
    if (im->neck_diameter_mm > PST_NECK_HEAD_MAX_RATIO * im->head_diameter_mm) return PST_E_RANGE;
    if (im->liner == PST_LINER_DUAL_MOBILITY &&
        im->outer_diameter_mm < im->head_diameter_mm + PST_R(2.0) * PST_DM_MIN_WALL_MM)
        return PST_E_GEOMETRY;
    if (im->liner == PST_LINER_LIPPED) {
        pst_real R = PST_R(0.5) * im->head_diameter_mm, r = PST_R(0.5) * im->neck_diameter_mm;
        if (acos_deg(r / R) - asin_deg(im->lip_height_mm / R) <= PST_R(5.0)) return PST_E_GEOMETRY;
    }
    return PST_OK;
}

int pst_implant_half_angles(const pst_implant *im, pst_half_angles *out)
{
    pst_real r, R, rim;
    int rc;
    if (out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, im)) return PST_E_ARG;
    if ((rc = pst_implant_check(im)) != PST_OK) return rc;
    r = PST_R(0.5) * im->neck_diameter_mm;
    R = limiting_radius(im);
    rim = acos_deg(r / R);
    out->rim_deg = rim;
    out->lip_deg = im->liner == PST_LINER_LIPPED
                       ? rim - asin_deg(im->lip_height_mm / R)
                       : rim;
    out->inner_deg = im->liner == PST_LINER_DUAL_MOBILITY
                         ? acos_deg(r / (PST_R(0.5) * im->head_diameter_mm))
                         : rim;
    out->arc_deg = PST_R(2.0) * rim;
    return PST_OK;
}

/* axes without checks */
static void axes(const pst_implant *im, pst_real a[3], pst_real d[3])
{
    pst_real si, ci, sa, ca, sn, cn, ss, cs;
    pst_sincos_deg(im->cup_inclination_deg, &si, &ci);
    pst_sincos_deg(im->cup_anteversion_deg, &sa, &ca);
    pst_sincos_deg(im->neck_shaft_deg, &sn, &cn);
    pst_sincos_deg(im->stem_anteversion_deg, &ss, &cs);
    a[0] = sa;
    a[1] = -ca * ci;
    a[2] = ca * si;
    d[0] = -sn * ss;
    d[1] = cn;
    d[2] = sn * cs;
}

int pst_implant_axes(const pst_implant *im, pst_real cup_axis[3], pst_real neck_femur[3])
{
    int rc;
    if (cup_axis == NULL || neck_femur == NULL) return PST_E_NULL;
    if (pst_overlaps(cup_axis, 3 * sizeof *cup_axis, im, sizeof *im) ||
        pst_overlaps(neck_femur, 3 * sizeof *neck_femur, im, sizeof *im) ||
        pst_overlaps(cup_axis, 3 * sizeof *cup_axis, neck_femur, 3 * sizeof *neck_femur))
        return PST_E_ARG;
    if ((rc = pst_implant_check(im)) != PST_OK) return rc;
    axes(im, cup_axis, neck_femur);
    return PST_OK;
}

/* wrap an angle difference to (-180, 180] degrees, one step (|x| < 540 here) */
static pst_real wrap180(pst_real x)
{
    if (x > PST_R(180.0)) x -= PST_R(360.0);
    if (x <= PST_R(-180.0)) x += PST_R(360.0);
    return x;
}

/* clearance (deg) of arc k of the frame for a neck at angle gamma leaning towards phi */
static pst_real arc_clearance(const pst_imp_frame *fr, int k, pst_real cg, pst_real sg, pst_real phi)
{
    pst_real h = fr->h[k], rho = fr->rho[k], p = fr->p[k];
    pst_real off = PST_M(fabs)(wrap180(phi - fr->centre[k])) - fr->half_width[k];
    pst_real cosd, sind;
    int inside = off <= PST_R(0.0); /* the neck leans towards this arc */
    if (off < PST_R(0.0)) off = PST_R(0.0);
    pst_sincos_deg(off, &sind, &cosd); /* always computed: the same work whatever the pose */
    pst_real cp = (h * cg + rho * sg * cosd) / p;
    pst_real theta;
    if (cp > PST_R(1.0)) cp = PST_R(1.0); /* rounding only: |cp| <= 1 exactly */
    if (cp < PST_R(-1.0)) cp = PST_R(-1.0);
    theta = acos_deg(cp);
    /* on the arc the neck leans towards, signed: negative once the neck axis has
     * passed the rim point (gamma beyond 90 deg - elevation), so the clearance keeps
     * falling with gamma (exactly acos(r/R) - gamma for a flat rim). Off the arc the
     * nearest point is an end of the arc and the angle stays unsigned: that arc can
     * only be the minimum while the neck is short of the rim plane. */
    if (inside && cg < h / p) theta = -theta;
    return theta - fr->neck_term[k];
}

void pst_imp_frame_init(const pst_implant *im, pst_imp_frame *fr)
{
    pst_real len, R, w = PST_R(0.5) * PST_LIP_ARC_DEG;
    int k;
    axes(im, fr->a, fr->df);
    /* rim azimuth frame: p1 superior projected onto the opening plane, p2 posterior */
    for (k = 0; k < 3; k++) fr->p1[k] = -fr->a[1] * fr->a[k];
    fr->p1[1] += PST_R(1.0);
    len = pst_norm3(fr->p1); /* >= sin(20 deg) for the accepted cup angles */
    for (k = 0; k < 3; k++) fr->p1[k] /= len;
    pst_cross3(fr->a, fr->p1, fr->p2);
    if (fr->p2[0] > PST_R(0.0))
        for (k = 0; k < 3; k++) fr->p2[k] = -fr->p2[k];
    fr->r = PST_R(0.5) * im->neck_diameter_mm;
    R = limiting_radius(im);
    /* two rim arcs whatever the liner (same work for every implant): the lip arc
     * (height 0 unless lipped, when it is the plain rim) and the rest of the rim */
    fr->h[0] = im->liner == PST_LINER_LIPPED ? im->lip_height_mm : PST_R(0.0);
    fr->rho[0] = PST_M(sqrt)(R * R - fr->h[0] * fr->h[0]);
    fr->centre[0] = im->lip_position_deg;
    fr->half_width[0] = w;
    fr->h[1] = PST_R(0.0);
    fr->rho[1] = R;
    fr->centre[1] = im->lip_position_deg + PST_R(180.0);
    fr->half_width[1] = PST_R(180.0) - w;
    for (k = 0; k < 2; k++) {
        fr->p[k] = PST_M(sqrt)(fr->h[k] * fr->h[k] + fr->rho[k] * fr->rho[k]);
        fr->neck_term[k] = asin_deg(fr->r / fr->p[k]);
    }
}

/* d = R(pose) v of a right hip, R = Rz(f) Rx(a) Ry(r) (pst_pose_rotation) applied
 * one axis at a time, with pst_sincos_deg: without libm's sinf/cosf, a third of
 * a clearance's cycles on the M4F (pose checked by the caller) */
static void rotate_pose(const pst_pose *pose, const pst_real v[3], pst_real d[3])
{
    pst_real sf, cf, sa, ca, sr, cr, x, y, z;
    pst_sincos_deg(pose->flexion_deg, &sf, &cf);
    pst_sincos_deg(pose->adduction_deg, &sa, &ca);
    pst_sincos_deg(pose->internal_rotation_deg, &sr, &cr);
    /* a - b written a + (-s) t (the same bits): gcc's SLP vectoriser turns an
     * add/sub pair into a fused multiply-addsub despite -ffp-contract=off
     * (seen with -march=native, make determinism) */
    x = cr * v[0] + sr * v[2];    /* Ry(r) */
    z = cr * v[2] + (-sr) * v[0];
    y = ca * v[1] + (-sa) * z;    /* Rx(a) */
    z = sa * v[1] + ca * z;
    d[0] = cf * x + (-sf) * y;    /* Rz(f) */
    d[1] = sf * x + cf * y;
    d[2] = z;
}

void pst_imp_eval(const pst_implant *im, const pst_imp_frame *fr, const pst_pose *pose, int full,
                  pst_impingement *out)
{
    pst_real d[3], dp[3], cg, sg, phi, c, lip, b[4];
    int k, feature = PST_IMP_RIM;
    rotate_pose(pose, fr->df, d);
    cg = pst_dot3(fr->a, d);
    if (cg > PST_R(1.0)) cg = PST_R(1.0);
    if (cg < PST_R(-1.0)) cg = PST_R(-1.0);
    for (k = 0; k < 3; k++) dp[k] = d[k] - cg * fr->a[k];
    sg = pst_norm3(dp);
    phi = pst_atan2(pst_dot3(dp, fr->p2), pst_dot3(dp, fr->p1)) / PST_DEG;
    if (phi < PST_R(0.0)) phi += PST_R(360.0);
    lip = arc_clearance(fr, 0, cg, sg, phi);
    c = arc_clearance(fr, 1, cg, sg, phi);
    if (lip < c && im->liner == PST_LINER_LIPPED) feature = PST_IMP_LIP;
    if (lip < c) c = lip;
    b[0] = im->bone_flexion_max_deg - pose->flexion_deg;
    b[1] = im->bone_extension_max_deg + pose->flexion_deg;
    b[2] = im->bone_ir_max_deg - pose->internal_rotation_deg;
    b[3] = im->bone_er_max_deg + pose->internal_rotation_deg;
    for (k = 0; k < 4; k++) {
        if (im->bone_limits && b[k] < c) {
            c = b[k];
            feature = PST_IMP_BONE;
        }
    }
    out->clearance_deg = c;
    out->neck_cup_deg = full ? pst_atan2(sg, cg) / PST_DEG : PST_R(0.0); /* accurate near 0, unlike acos */
    out->azimuth_deg = phi;
    out->feature = feature;
}

int pst_impingement_at(const pst_implant *im, const pst_pose *pose, pst_impingement *out)
{
    pst_imp_frame fr;
    int rc;
    if (out == NULL || pose == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, im) || PST_OVERLAP(out, pose)) return PST_E_ARG;
    if ((rc = pst_implant_check(im)) != PST_OK) return rc;
    if ((rc = pst_pose_check(pose)) != PST_OK) return rc; /* pst_imp_eval rotates it */
    pst_imp_frame_init(im, &fr);
    pst_imp_eval(im, &fr, pose, 1, out);
    return PST_OK;
}

int pst_implant_bearing_diameter(const pst_implant *im, pst_real *diameter_mm)
{
    int rc;
    if (diameter_mm == NULL) return PST_E_NULL;
    if (PST_OVERLAP(diameter_mm, im)) return PST_E_ARG;
    if ((rc = pst_implant_check(im)) != PST_OK) return rc;
    *diameter_mm = PST_R(2.0) * limiting_radius(im);
    return PST_OK;
}

int pst_implant_capsule(const pst_capsule *cal, const pst_implant *im, pst_capsule *out)
{
    pst_real a[3], df[3], dia, radius;
    int rc, i, k;
    if (out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, cal) || PST_OVERLAP(out, im)) return PST_E_ARG; /* nothing written */
    out->ready = 0;
    if (cal == NULL) return PST_E_NULL;
    if (cal->ready != PST_CAPSULE_READY) return PST_E_ARG;
    if ((rc = pst_implant_bearing_diameter(im, &dia)) != PST_OK) return rc;
    if (!(dia >= PST_WRAP_DIAMETER_MIN && dia <= PST_WRAP_DIAMETER_MAX)) return PST_E_RANGE;
    axes(im, a, df);
    if (cal->side == PST_SIDE_LEFT) df[2] = -df[2];
    radius = PST_R(0.5) * dia;
    *out = *cal;
    out->ready = 0;
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) {
        pst_fibre *f = &out->fibre[i];
        for (k = 0; k < 3; k++) f->insertion[k] += im->head_offset_mm * df[k];
        if ((rc = pst_fibre_prepare(f, radius)) != PST_OK) return rc;
    }
    out->wrap_radius = radius;
    out->ready = PST_CAPSULE_READY;
    return PST_OK;
}
