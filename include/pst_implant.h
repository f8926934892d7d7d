/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_implant.h - the prosthesis (cup, liner, head, neck, stem) and prosthetic
 * neck-on-liner impingement in closed form.
 *
 * Frames: the capsule model's (pst_capsule.h). Pelvis: origin at the head
 * centre, x anterior, y superior, z lateral, right hip; the coronal (y-z) plane
 * is the radiographic reference plane. A left hip is the mirror image z -> -z;
 * joint angles mean the same on both sides, so every angle below and every
 * impingement result is the same for a left hip (the mirror of each vector is
 * used for the capsule).
 *
 * Cup axis (pointing out of the cup opening), radiographic inclination RI and
 * anteversion RA as defined by Murray (JBJS-B 1993): RA is the angle between the
 * axis and the coronal plane, RI the angle between the axis projected onto the
 * coronal plane and the longitudinal (y) axis:
 *     a = (sin RA, -cos RA cos RI, cos RA sin RI).
 * (The capsule's rim ellipse uses the same construction: Table 4.1's 137.9 deg /
 * 18.5 deg is RI 42.1 deg, RA 18.5 deg.)
 *
 * Neck axis in the femur frame, pointing from the head centre down the neck
 * (lateral, inferior, posterior for positive stem anteversion), with neck-shaft
 * angle NSA and stem anteversion SA (the neck's angle out of the femur's
 * coronal plane, head anterior):
 *     d_f = (-sin NSA sin SA, cos NSA, sin NSA cos SA).
 * In the pelvis d = R(pose) d_f (pst_pose_rotation, right hip).
 * (The nominal femoral insertion ellipse, 124.1 deg / 0 deg, is d_f for NSA
 * 124.1 deg and SA 0; the insertion is bone and does not turn with the stem.)
 *
 * Impingement. The neck is a cylinder of radius r = neck_diameter / 2 about d
 * through the head centre (a head-neck taper; skirts and chamfers ignored). A
 * rim point P (liner opening) touches the neck when its distance from the axis
 * is r, i.e. when the angle between d and P falls to asin(r / |P|). The
 * clearance of a rim segment is
 *     angle(d, P*) - asin(r / |P*|),   P* the segment's point nearest to d,
 * and the pose is impinged when the smallest clearance is <= 0. For a flat rim
 * through the head centre (|P| = R, the head radius) this is exactly
 *     clearance = acos(r / R) - gamma,   gamma = angle(d, a),
 * i.e. impingement when the neck-to-cup-axis angle reaches the oscillation
 * half-angle acos(r / R) (arc of motion 180 - 2 asin(r / R)).
 *  - standard liner: one flat rim at the equator, radius = head radius.
 *  - lipped liner: a lip continuing the bearing sphere by lip_height h beyond
 *    the equator over PST_LIP_ARC_DEG of the rim centred at lip_position; its
 *    rim points have |P| = R, elevation beta = asin(h / R); the half-angle there
 *    is acos(r / R) - beta. The rest of the rim is standard.
 *  - dual mobility: the inner articulation (head in the mobile liner) reaches
 *    its limit at acos(r / R_head) relative to the mobile liner, which then
 *    turns with the neck in the shell; the neck meets the shell rim (radius
 *    R_outer, the liner's outer radius) at acos(r / R_outer) from the cup axis.
 *    The liner's own rim then lies below the shell rim and does not limit.
 *    The limiting event is the outer one; the inner half-angle is reported.
 * Optional bone limits: a box in joint angles supplied by the caller (e.g. from
 * a CT-based range-of-motion study); clearance in degrees to the nearest face.
 */
#ifndef PST_IMPLANT_H
#define PST_IMPLANT_H

#include "pst_capsule.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pst_liner {
    PST_LINER_STANDARD = 0,
    PST_LINER_LIPPED = 1,
    PST_LINER_DUAL_MOBILITY = 2
} pst_liner;

/* Arc of the rim covered by a lip, degrees (fixed). */
#define PST_LIP_ARC_DEG PST_R(180.0)
/* Smallest mobile-liner wall for dual mobility: outer >= head + 2 * wall. */
#define PST_DM_MIN_WALL_MM PST_R(4.0)
/* The neck must be thinner than this fraction of the head it articulates in. */
#define PST_NECK_HEAD_MAX_RATIO PST_R(0.8)

/*
 * The implant. Every field is range-checked whatever the liner (fields a liner
 * does not use still need a value in range; pst_implant_nominal fills all).
 * sizeof = 14 * sizeof(pst_real) + 2 * sizeof(int) (double 120 B, float 64 B).
 */
typedef struct pst_implant {
    pst_real cup_inclination_deg;  /* radiographic, [20, 70] */
    pst_real cup_anteversion_deg;  /* radiographic, [-30, 60] */
    pst_real stem_anteversion_deg; /* [-30, 60] */
    pst_real neck_shaft_deg;       /* [110, 150] */
    pst_real head_diameter_mm;     /* [22, 48]; for dual mobility the inner head */
    pst_real neck_diameter_mm;     /* at the liner rim, [6, 20], <= 0.8 head */
    pst_real lip_height_mm;        /* lipped: [0, 8] beyond the equator */
    pst_real lip_position_deg;     /* lipped: [0, 360], rim azimuth of the lip centre:
                                      0 superior, 90 posterior, 180 inferior, 270 anterior */
    pst_real outer_diameter_mm;    /* dual mobility: liner outer diameter, [36, 70],
                                      >= head + 2 PST_DM_MIN_WALL_MM */
    pst_real head_offset_mm;       /* neck length change from the calibrated hip, [-10, 10] */
    pst_real bone_flexion_max_deg;   /* bone limits (when bone_limits = 1): [0, 180] */
    pst_real bone_extension_max_deg; /* [0, 90] */
    pst_real bone_ir_max_deg;        /* [0, 180] */
    pst_real bone_er_max_deg;        /* [0, 180] */
    int liner;                     /* a pst_liner (int: enums are short on arm-none-eabi) */
    int bone_limits;               /* 0 off, 1 on */
} pst_implant;

/* Documented defaults: the Chapter-3 construct as pst models it - dual mobility
 * (22 mm head in a 38 mm liner, the nominal wrap sphere), cup RI 40 / RA 20,
 * stem anteversion 15, neck-shaft 124.1 (the nominal insertion), 12 mm neck,
 * lip 2.5 mm (a ~10 deg elevated rim on a 28 mm head) posterior-superior (azimuth 45) when lipped, offset 0, no bone limits. */
void pst_implant_nominal(pst_implant *implant);

/* Errors: PST_E_NULL, PST_E_NONFINITE, PST_E_RANGE (a field or the neck/head ratio),
 * PST_E_ARG (liner, bone_limits), PST_E_GEOMETRY (dual-mobility wall thinner than
 * PST_DM_MIN_WALL_MM; lip leaving a half-angle <= 5 deg). */
PST_NODISCARD int pst_implant_check(const pst_implant *implant);

/* Oscillation half-angles, degrees. sizeof = 4 * sizeof(pst_real). */
typedef struct pst_half_angles {
    pst_real rim_deg;    /* standard rim: acos(r / R) (dual mobility: the shell rim) */
    pst_real lip_deg;    /* lipped: acos(r / R) - asin(h / R); else = rim_deg */
    pst_real inner_deg;  /* dual mobility: neck on the mobile liner, acos(r / R_head); else = rim_deg */
    pst_real arc_deg;    /* impingement-free arc of the limiting rim, 2 * rim_deg */
} pst_half_angles;
PST_NODISCARD int pst_implant_half_angles(const pst_implant *implant, pst_half_angles *out);

/* What limits: the feature with the smallest clearance. */
typedef enum pst_imp_feature {
    PST_IMP_RIM = 0,   /* liner rim (standard part), or the dual-mobility shell rim */
    PST_IMP_LIP = 1,   /* the lip */
    PST_IMP_BONE = 2   /* a face of the caller's bone-limit box */
} pst_imp_feature;

/* sizeof = 3 * sizeof(pst_real) + sizeof(int). */
typedef struct pst_impingement {
    pst_real clearance_deg;  /* > 0 free, <= 0 impinged */
    pst_real neck_cup_deg;   /* angle between the neck axis and the cup axis */
    pst_real azimuth_deg;    /* rim azimuth the neck leans towards, [0, 360) as lip_position */
    int feature;             /* a pst_imp_feature */
} pst_impingement;

/* Errors: PST_E_NULL, implant errors, pose errors (pst_pose_rotation). */
PST_NODISCARD int pst_impingement_at(const pst_implant *implant, const pst_pose *pose,
                                     pst_impingement *out);

/* Cup axis a and femoral neck axis d_f (right-hip coordinates, unit vectors). */
PST_NODISCARD int pst_implant_axes(const pst_implant *implant, pst_real cup_axis[3],
                                   pst_real neck_femur[3]);

/* The calibrated capsule on this implant: a copy of `calibrated` whose fibres
 * wrap the implant's bearing (head, or dual-mobility outer diameter) and whose
 * femoral insertions move head_offset_mm along the neck axis; slack and strain
 * lengths (the patient's tissue) are kept. *out is not ready on error, except
 * when *out overlaps *calibrated or *implant: PST_E_ARG with nothing written
 * (pst_implant_capsule(&c, &im, &c) leaves c ready and unchanged).
 * Errors: PST_E_NULL, PST_E_ARG (calibrated not ready; overlap), implant
 * errors, PST_E_RANGE (bearing outside the wrap range), PST_E_INSIDE. */
PST_NODISCARD int pst_implant_capsule(const pst_capsule *calibrated, const pst_implant *implant,
                                      pst_capsule *PST_RESTRICT out);

/* Diameter of the sphere the capsule wraps on this implant, mm. */
PST_NODISCARD int pst_implant_bearing_diameter(const pst_implant *implant, pst_real *diameter_mm);

#ifdef __cplusplus
}
#endif

#endif /* PST_IMPLANT_H */
