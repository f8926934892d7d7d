/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_capsule.h - the implanted hip capsule: attachment geometry, six sectors
 * of tension-only fibres wrapping the bearing, hip joint kinematics and the
 * capsule's torques in each joint coordinate.
 *
 * Frames (right hip; a left hip is the mirror image z -> -z):
 *   pelvis: origin at the head centre, x anterior, y superior, z lateral.
 *   femur:  origin at the head centre, coincides with the pelvis at neutral;
 *           y along the shaft (superior), x anterior.
 * Joint coordinates (Grood & Suntay): flexion about the pelvic medio-lateral
 * axis, adduction about the floating axis, internal rotation about the femoral
 * long axis; pure rotation about the head centre, R = Rz(flex) Rx(add) Ry(rot)
 * for the right hip. Positive = flexion, adduction, internal rotation, on both
 * sides.
 */
#ifndef PST_CAPSULE_H
#define PST_CAPSULE_H

#include "pst_config.h"
#include "pst_fibre.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pst_side { PST_SIDE_RIGHT = 0, PST_SIDE_LEFT = 1 } pst_side;

/*
 * How a sector "pre-strain" p becomes the fibre's zero-force length, with
 * L_ref the fibre path length at neutral (the dissertation never defines it):
 *  PST_PRESTRAIN_OFFSET (default): p - 1 is the strain at neutral measured on
 *      L_ref: e = (L - (2 - p) L_ref) / L_ref. Slack length (2 - p) L_ref.
 *  PST_PRESTRAIN_RATIO: p = L_ref / L0, e = L / L0 - 1. Slack length L_ref / p.
 * Both agree near p = 1. README ("pre-strain convention") gives the evidence for
 * the default: with RATIO the Table 4.2 population cannot reach the Chapter-4
 * laxity means with any plausible geometry.
 */
typedef enum pst_prestrain_convention {
    PST_PRESTRAIN_OFFSET = 0,
    PST_PRESTRAIN_RATIO = 1
} pst_prestrain_convention;

/* Capsule material parameters. sizeof = 13 * sizeof(pst_real) + sizeof(int). */
typedef struct pst_capsule_params {
    pst_real stiffness[PST_SECTORS]; /* N/mm, total per sector, (0, 400] */
    pst_real prestrain[PST_SECTORS]; /* dimensionless, [0.2, 1.6] */
    pst_real twist_deg;              /* femoral ends rotated along the femoral ellipse, [-90, 90] */
    int convention;                  /* a pst_prestrain_convention (int: enums are short on arm-none-eabi) */
} pst_capsule_params;

/*
 * An attachment ellipse in its bone's frame (right-hip coordinates).
 * Orientation as in Table 4.1: the ellipse normal n points away from the head
 * centre; inclination = angle in the coronal (y-z) plane from +y (superior) to n,
 * version = angle of n out of the coronal plane, positive anterior:
 *   n = (sin v, cos i cos v, sin i cos v).
 * Parameter t = 0 is the lateral-most point (direction of +z projected onto the
 * plane); t increases towards anterior. semi_ref is the semi-axis along t = 0,
 * semi_perp the one along t = 90 degrees.
 * sizeof = 7 * sizeof(pst_real).
 */
typedef struct pst_ellipse {
    pst_real centre[3];       /* mm */
    pst_real inclination_deg; /* (0, 180) */
    pst_real version_deg;     /* [-60, 60] */
    pst_real semi_ref;        /* mm, (0, 80] */
    pst_real semi_perp;       /* mm, (0, 80] */
} pst_ellipse;

/* The ellipse's unit normal n (from inclination and version), u towards the
 * lateral-most point (t = 0) and v = u x n (t = 90 degrees). Errors: PST_E_NULL,
 * PST_E_NONFINITE, PST_E_GEOMETRY (a plane facing straight lateral has no
 * lateral-most point). Outputs untouched on error. */
PST_NODISCARD int pst_ellipse_frame(const pst_ellipse *ellipse, pst_real normal[3], pst_real u[3],
                                    pst_real v[3]);

/* Attachment geometry and the sphere the capsule wraps (for dual mobility the
 * liner's outer surface). sizeof = 15 * sizeof(pst_real). */
typedef struct pst_geometry {
    pst_ellipse rim;          /* acetabular origin, pelvis frame */
    pst_ellipse femoral;      /* intertrochanteric insertion, femur frame */
    pst_real wrap_diameter;   /* mm, [20, 70] */
} pst_geometry;

/* Documented defaults: the nominal specimen (see README "Nominal specimen"). */
void pst_geometry_nominal(pst_geometry *geometry);
/* Table 4.2 means, twist PST_NOMINAL_TWIST_DEG, OFFSET convention. */
void pst_capsule_params_nominal(pst_capsule_params *params);
/* Nominal twist: the mean of the ten calibrated Chapter-3 hips (33.5 deg). */
#define PST_NOMINAL_TWIST_DEG PST_R(33.5)

/* Physiological/physical input ranges checked by pst_capsule_init. */
#define PST_STIFFNESS_MAX PST_R(400.0)
#define PST_PRESTRAIN_MIN PST_R(0.2)
#define PST_PRESTRAIN_MAX PST_R(1.6)
#define PST_TWIST_MAX_DEG PST_R(90.0)
#define PST_WRAP_DIAMETER_MIN PST_R(20.0)
#define PST_WRAP_DIAMETER_MAX PST_R(70.0)

/* A built capsule: caller-owned, filled by pst_capsule_init, read-only after.
 * sizeof = PST_CAPSULE_FIBRES * sizeof(pst_fibre) + sizeof(pst_real) + 2 * sizeof(int)
 * (double, 6 fibres per sector: 4912 bytes; float: 2604 bytes on x86-64 and arm). */
typedef struct pst_capsule {
    pst_fibre fibre[PST_CAPSULE_FIBRES]; /* group = sector index 0..5 */
    pst_real wrap_radius;                /* mm */
    int side;                            /* a pst_side */
    int ready;                           /* PST_CAPSULE_READY after a successful init */
} pst_capsule;
#define PST_CAPSULE_READY 0x70737463

/* Build the fibres: ends on the two ellipses, sector stiffness split over its
 * PST_FIBRES_PER_SECTOR parallel fibres, slack lengths from the pre-strain and the
 * neutral path lengths. On error *capsule is marked not ready.
 * Errors: PST_E_NULL, PST_E_NONFINITE, PST_E_RANGE, PST_E_ARG (side/convention),
 * PST_E_INSIDE (an attachment inside the wrap sphere), PST_E_GEOMETRY. */
PST_NODISCARD int pst_capsule_init(pst_capsule *capsule, const pst_capsule_params *params,
                                   const pst_geometry *geometry, pst_side side);

/* Joint angles, degrees. Each in [-180, 180]. sizeof = 3 * sizeof(pst_real). */
typedef struct pst_pose {
    pst_real flexion_deg;
    pst_real adduction_deg;
    pst_real internal_rotation_deg;
} pst_pose;

/* Rotation of the femur in the pelvis frame for a pose (row-major).
 * Errors: PST_E_NULL, PST_E_NONFINITE, PST_E_RANGE, PST_E_ARG. */
PST_NODISCARD int pst_pose_rotation(const pst_pose *pose, pst_side side, pst_real rotation[9]);

/*
 * The capsule's load on the femur at a pose. The generalised torques are the
 * virtual-work conjugates of the joint coordinates: torque_i = moment . e_i =
 * -dU/dq_i (per radian), e_i the flexion, floating and femoral axes.
 * A capsule resisting internal rotation gives internal_rotation_Nm < 0.
 * sizeof = 8 * sizeof(pst_real).
 */
typedef struct pst_capsule_load {
    pst_real flexion_Nm;
    pst_real adduction_Nm;
    pst_real internal_rotation_Nm;
    pst_real moment_Nm[3];     /* about the head centre, pelvis frame */
    pst_real energy_J;         /* strain energy stored in the fibres */
    pst_real max_tension_N;    /* largest single-fibre tension */
} pst_capsule_load;

/* Errors: PST_E_NULL, PST_E_ARG (capsule not ready), pose errors as pst_pose_rotation. */
PST_NODISCARD int pst_capsule_load_at(const pst_capsule *capsule, const pst_pose *pose,
                                      pst_capsule_load *load);

/* Sum of fibre tensions per sector (N) at a pose (the recruitment view, Fig. 3.7). */
PST_NODISCARD int pst_capsule_sector_forces(const pst_capsule *capsule, const pst_pose *pose,
                                            pst_real forces_N[PST_SECTORS]);

#ifdef __cplusplus
}
#endif

#endif /* PST_CAPSULE_H */
