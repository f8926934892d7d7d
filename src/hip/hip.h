/* SPDX-License-Identifier: BSD-3-Clause */
/* hip.h - the hip's internal interface (not installed): joint kinematics
 * shared by the capsule, laxity and envelope modules, the pre-strain
 * conventions, the matrix-stiffness laxity solver and the torque partials
 * calibration needs. Builds on the core (core/core.h) and the hip's public
 * headers only (docs/architecture.md). */
#ifndef PST_HIP_H
#define PST_HIP_H

#include "core/core.h"
#include "pst_capsule.h"
#include "pst_laxity.h"
#include "pst_effects.h"
#include "pst_implant.h"
#include "pst_envelope.h"
#include "pst_shape.h"

/* +1 for the dofs whose rotation is a positive joint coordinate (IR, AD),
 * -1 for ER and AB: the angle in a dof's direction times this is the coordinate. */
static inline pst_real pst_dof_sign(int dof)
{
    return (dof == PST_DOF_IR || dof == PST_DOF_AD) ? PST_R(1.0) : PST_R(-1.0);
}

/* A dof and its opposite scanned at once (laxity.c's pair scan, envelope.c's
 * map cells): the joint coordinate q = -PST_PAIR_SCAN_DEG..PST_PAIR_SCAN_DEG
 * covers both directions' ranges, -PST_LAXITY_NEG_DEG..PST_LAXITY_MAX_DEG. */
#define PST_PAIR_SCAN_DEG ((PST_LAXITY_NEG_DEG > PST_LAXITY_MAX_DEG) ? PST_LAXITY_NEG_DEG : PST_LAXITY_MAX_DEG)

/* capsule.c: angular velocity of the femur per unit rate of the dof's joint
 * coordinate (IR/ER: the femoral axis, sg R y; AD/AB: sg Rz(flexion) x), for
 * the pose rotation r of a hip on `side`. */
PST_INTERNAL void pst_dof_axis(int side, int dof, pst_real flexion_deg, const pst_real r[9],
                               pst_real e[3]);

/* capsule.c: the pose rotation Rz(f) Rx(a) Ry(r) from cos f, sin f, cos a,
 * sg sin a, cos r, sg sin r (sg = -1 for a left hip): what pst_pose_rotation
 * computes, for callers that hold the flexion's sine and cosine fixed. */
PST_INTERNAL void pst_rotation_cs(pst_real cf, pst_real sf, pst_real ca, pst_real sa, pst_real cr,
                                  pst_real sr, pst_real r[9]);

/* shape.c: PC scores' checks (pst_shape_geometry's): PST_OK, PST_E_NONFINITE,
 * or PST_E_RANGE (|score| > PST_SHAPE_SCORE_MAX). */
PST_INTERNAL int pst_shape_scores_check(const pst_real scores[PST_SHAPE_MODES]);

/* capsule.c: a pose's checks (pst_pose_rotation's; pose not NULL): PST_OK,
 * PST_E_NONFINITE or PST_E_RANGE (an angle beyond +-180 degrees). */
PST_INTERNAL int pst_pose_check(const pst_pose *pose);

/* capsule.c: an attachment ellipse's checks (pst_capsule_init's): PST_OK,
 * PST_E_NONFINITE or PST_E_RANGE (Table 4.1's plausible box). */
PST_INTERNAL int pst_ellipse_check(const pst_ellipse *e);
/* capsule.c: the in-plane axes of a plane of unit normal n: u the lateral
 * direction (+z) projected onto it, v = u x n; PST_E_GEOMETRY for a plane
 * facing (nearly) straight lateral, which has no lateral-most point. */
PST_INTERNAL int pst_plane_frame(const pst_real n[3], pst_real u[3], pst_real v[3]);

/* capsule.c: the pre-strain conventions (pst_capsule.h). From a fibre's
 * neutral path length and its sector pre-strain: the slack length and the
 * length that normalises the strain. */
PST_INTERNAL void pst_prestrain_lengths(int convention, pst_real prestrain, pst_real neutral_length,
                                        pst_real *slack_length, pst_real *strain_length);
/* ... and d(tension)/d(pre-strain) of that fibre at path length len, from its
 * force law result. */
PST_INTERNAL pst_real pst_prestrain_tension_partial(int convention, pst_real prestrain, pst_real len,
                                                    pst_real slack_length,
                                                    const pst_fibre_law_out *law);

/* implant.c: the pose-independent part of pst_impingement_at (the cup and neck
 * axes, the rim's azimuth frame, the two rim arcs and their neck-radius term),
 * formed once for a search over many poses; pst_imp_eval is pst_impingement_at
 * on it (same bits), without the implant and pose checks (the frame's init
 * needs a checked implant, the pose angles must be finite and within
 * +-180 degrees); full 0: neck_cup_deg is 0, not computed (a search reads the
 * clearance alone). */
typedef struct pst_imp_frame {
    pst_real a[3], df[3], p1[3], p2[3];  /* cup axis, neck in the femur, rim frame */
    pst_real r;                          /* neck radius */
    pst_real h[2], rho[2], p[2];         /* per arc (lip, rest): height, radius, distance */
    pst_real centre[2], half_width[2];   /* per arc: azimuth and half-width, deg */
    pst_real neck_term[2];               /* per arc: asin(r / p), deg */
} pst_imp_frame;
PST_INTERNAL void pst_imp_frame_init(const pst_implant *im, pst_imp_frame *fr);
PST_INTERNAL void pst_imp_eval(const pst_implant *im, const pst_imp_frame *fr, const pst_pose *pose,
                               int full, pst_impingement *out);

/* laxity.c: pst_laxity_curve with an added linear rotational stiffness
 * km >= 0 (N*m per degree in the dof's direction): balances torque =
 * capsule + km * angle. km = 0 is pst_laxity_curve exactly. Same work bound. */
/* capsule.c: the moment vector and its adduction and internal-rotation
 * components (N*m) of pst_capsule_load_at, alone, with the pose rotation on
 * pst_sincos_deg (within a few PST_REAL_EPS of libm's, relative: not the same
 * bits as pst_capsule_load_at); capsule ready and pose not NULL (checked by
 * the caller), the pose's errors as pst_pose_rotation. sector_forces_N: NULL, or PST_SECTORS
 * tensions summed per sector (pst_capsule_sector_forces, same bits). */
PST_INTERNAL int pst_capsule_moments_at(const pst_capsule *cap, const pst_pose *pose, pst_real moment_Nm[3],
                                        pst_real *adduction_Nm, pst_real *internal_rotation_Nm,
                                        pst_real *sector_forces_N);

/* laxity.c: pst_laxity_curve's argument checks (NULL, capsule, dof, n,
 * overlaps, flexion, torques), nothing written. PST_OK or the error. */
PST_INTERNAL int pst_laxity_curve_args(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg,
                                       const pst_real *torques, unsigned n, const pst_real *angles,
                                       const int *status);

PST_INTERNAL int pst_laxity_curve_matrix(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg,
                                         pst_real km, const pst_real *torques, unsigned n,
                                         pst_real *angles, int *status);
/* ... and with the neck contact of radius neck_mm (0: off, pst_laxity_curve_matrix exactly). */
PST_INTERNAL int pst_laxity_curve_neck(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg,
                                       pst_real km, pst_real neck_mm, const pst_real *torques,
                                       unsigned n, pst_real *angles, int *status);

/* laxity.c: T(angle) + km * angle and its slope per degree on the laxity
 * solver's kernel (no neck contact): the warm and local solves of the
 * calibration's trial steps (hip_model.c) iterate on it; the kernel's errors
 * (an angle beyond +-180 deg). */
PST_INTERNAL int pst_laxity_point(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg, pst_real km,
                                  pst_real angle, pst_real *torque, pst_real *slope);

/* neck.c: the neck_contact effect's cylinder (femur frame): unit axis, radius
 * (0 = off), and the axial extent from the head-neck junction z0 to the
 * insertion plane z1 (mm from the head centre). */
typedef struct pst_neck {
    pst_real axis[3];
    pst_real radius, z0, z1;
} pst_neck;
/* The cylinder of radius (mm, >= 0) on a ready capsule. Errors: PST_E_NONFINITE,
 * PST_E_RANGE (radius < 0), PST_E_GEOMETRY (insertions not on a plane beyond
 * the junction), PST_E_INSIDE (an insertion inside the cylinder); *nk off then. */
PST_INTERNAL int pst_neck_of(const pst_capsule *cap, pst_real radius, pst_neck *nk);
/* A fibre's extra length (mm, >= 0) over the neck, d the axis in the pelvis
 * frame at this pose, b the rotated insertion, wrapped: its path is on the sphere; arm:
 * dDelta/dq = e . arm for a rotation of the femur about any unit axis e (the
 * kernel's b x dL/db for the extra length). 0 and arm 0 without contact. */
PST_INTERNAL pst_real pst_neck_fibre(const pst_neck *nk, const pst_real d[3], const pst_fibre *f,
                                     const pst_real b[3], int wrapped, pst_real arm[3]);
/* capsule.c: pst_capsule_load_at with the neck contact of *nk (radius 0: the
 * same bits as pst_capsule_load_at). Capsule ready, pose and nk checked by the caller. */
PST_INTERNAL int pst_capsule_load_neck(const pst_capsule *cap, const pst_neck *nk, const pst_pose *pose,
                                       pst_capsule_load *load);

/* effects.c: the effects a curve is solved with: *fx checked, or, when *fx is
 * NULL, *zero set to no effect and *fx pointed at it. PST_OK or
 * pst_effects_check's error (*fx then unchanged). */
PST_INTERNAL int pst_effects_or_zero(const pst_effects **fx, pst_effects *zero);

/* effects.c: pst_effects_laxity_curve of torques the torque offset of *fx is
 * already added to (each in (0, PST_TORQUE_MAX_NM]): the matrix stiffness and
 * the neutral offset only. fx not NULL, checked by the caller. */
PST_INTERNAL int pst_effects_curve_shifted(const pst_capsule *cap, const pst_effects *fx,
                                           pst_dof dof, pst_real flexion_deg,
                                           const pst_real *torques, unsigned n, pst_real *angles,
                                           int *status);

/* laxity.c: the restoring torque T (N*m) of dof at (flexion, angle) and its
 * partials: dT/dtheta per degree, dT/dk per N/mm and dT/dp per unit pre-strain
 * of each sector. params: the ones cap was built from (convention, k, p). */
typedef struct pst_torque_partials {
    pst_real torque;
    pst_real d_angle;
    pst_real d_stiffness[PST_SECTORS];
    pst_real d_prestrain[PST_SECTORS];
} pst_torque_partials;
/* nk: the neck contact (NULL or radius 0: off). */
PST_INTERNAL int pst_dof_torque_partials(const pst_capsule *cap, const pst_capsule_params *params,
                                         const pst_neck *nk, int dof, pst_real flexion_deg,
                                         pst_real angle_deg, pst_torque_partials *out);

#endif /* PST_HIP_H */
