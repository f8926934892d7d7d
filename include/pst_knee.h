/*
 * pst_knee.h - a reduced total-knee model: ligament bundles (pst_fibre, the
 * same tension-only law as the hip capsule), a two-compartment implant with
 * elastic-foundation contact, and the quasi-static 5-dof equilibrium at a
 * prescribed flexion. docs/knee.md describes the model.
 *
 * Frames and units. Femur (body A, fixed) and tibia (body B, moving) frames
 * as the anchor knee's joint frames: x anterior, y superior, z lateral for a
 * right knee (medial for a left one, the mirror image). Lengths mm, angles
 * degrees at the interface, forces N, torques N*m.
 *
 * Pose (Grood-Suntay): a tibial point x_T maps to the femoral frame as
 *     x_F = Rz(-flexion) Rx(s * vv) Ry(s * ie) x_T + (ap, si, s * ml)
 * with s = +1 right knee, -1 left knee. Flexion is about the femoral
 * medio-lateral axis, ie about the tibial long axis, vv about the floating
 * axis perpendicular to both; translations along the femoral axes (as the
 * anchor's OpenSim joint). Positive: flexion, varus (tibia adducted),
 * internal rotation of the tibia, tibia anterior, superior, lateral.
 *
 * Ligaments. strain = L / L0 - 1 with L0 the slack length (the fibre's
 * strain_length is L0); stiffness in N per unit strain (the anchor's
 * linear_stiffness); a stiffness k_Nmm in N/mm (the dissertation's) is
 * k = k_Nmm * L0. Straight paths (no wrap surfaces).
 */
#ifndef PST_KNEE_H
#define PST_KNEE_H

#include "pst_config.h"
#include "pst_status.h"
#include "pst_fibre.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Structure tag of a bundle (the fibre's group). Fixed, not an option. */
typedef enum pst_knee_structure {
    PST_KNEE_ALS = 0,              /* antero-lateral structure */
    PST_KNEE_LCL = 1,              /* lateral collateral ligament */
    PST_KNEE_PFL = 2,              /* popliteofibular ligament */
    PST_KNEE_MCL_SUPERFICIAL = 3,  /* superficial medial collateral */
    PST_KNEE_MCL_DEEP = 4,         /* deep medial collateral */
    PST_KNEE_POL = 5,              /* posterior oblique ligament (postero-medial capsule) */
    PST_KNEE_PCL_AL = 6,           /* posterior cruciate, antero-lateral bundle */
    PST_KNEE_PCL_PM = 7,           /* posterior cruciate, postero-medial bundle */
    PST_KNEE_PCAP = 8,             /* posterior capsule */
    PST_KNEE_OTHER = 9             /* anything else (the anchor's iliotibial band) */
} pst_knee_structure;
#define PST_KNEE_STRUCTURES 10

/* Bundles of the anchor knee (OpenSim-JAM Grand Challenge subject DM). */
#define PST_KNEE_ANCHOR_BUNDLES 89

/* Compartments: 0 medial, 1 lateral. */
#define PST_KNEE_MEDIAL 0
#define PST_KNEE_LATERAL 1

/* Input ranges (finite values outside them are PST_E_RANGE). */
#define PST_KNEE_COORD_MAX PST_R(500.0)     /* mm, |attachment or centre coordinate| */
#define PST_KNEE_FLEXION_MIN PST_R(-30.0)   /* degrees */
#define PST_KNEE_FLEXION_MAX PST_R(150.0)   /* degrees */
#define PST_KNEE_FORCE_MAX PST_R(1e4)       /* N, |any external force| */
#define PST_KNEE_TORQUE_MAX PST_R(1e3)      /* N*m, |any external torque| */

/* One bundle. sizeof = 8 * sizeof(pst_real) + sizeof(int), padded (72 / 36 B). */
typedef struct pst_knee_bundle {
    int structure;            /* pst_knee_structure */
    pst_real femur[3];        /* mm, femoral attachment, femoral frame */
    pst_real tibia[3];        /* mm, tibial attachment, tibial frame */
    pst_real stiffness;       /* N per unit strain, [0, PST_FIBRE_STIFFNESS_MAX] */
    pst_real slack_length;    /* mm, L0 > 0 */
} pst_knee_bundle;

/* One compartment: a spherical femoral condyle on a spherical insert dish
 * (insert_radius > femur_radius: the condyle sits inside the dish).
 * sizeof = 8 * sizeof(pst_real) (64 / 32 B). */
typedef struct pst_knee_compartment {
    pst_real femur_centre[3]; /* mm, femoral frame */
    pst_real femur_radius;    /* mm */
    pst_real insert_centre[3];/* mm, tibial frame (above the dish) */
    pst_real insert_radius;   /* mm */
} pst_knee_compartment;

/* The implant: two compartments and the insert's elastic foundation
 * (linear: pressure = K * local overlap, K = (1 - nu) E / ((1 + nu)(1 - 2 nu) h)).
 * sizeof = 19 * sizeof(pst_real) (152 / 76 B). */
typedef struct pst_knee_implant {
    pst_knee_compartment compartment[2]; /* PST_KNEE_MEDIAL, PST_KNEE_LATERAL */
    pst_real modulus;         /* MPa (N/mm^2), > 0 */
    pst_real poisson;         /* [0, 0.5) */
    pst_real thickness;       /* mm, > 0 */
} pst_knee_implant;

/* A knee: bundles as prepared fibres (group = structure) and an implant.
 * Caller-owned; fill with pst_knee_init / pst_knee_add_bundle /
 * pst_knee_set_implant, or pst_knee_anchor.
 * sizeof = PST_KNEE_MAX_BUNDLES * sizeof(pst_fibre) + sizeof(pst_knee_implant)
 *          + 2 * sizeof(pst_real) + 2 * sizeof(int) (13232 / 7004 B by default). */
typedef struct pst_knee {
    pst_fibre fibre[PST_KNEE_MAX_BUNDLES];
    pst_knee_implant implant;
    pst_real foundation[2];   /* N/mm^2: pi K R* per compartment (force = foundation * overlap^2) */
    unsigned n_bundles;
    int side;                 /* +1 right, -1 left */
} pst_knee;

/* Joint coordinates. sizeof = 6 * sizeof(pst_real). */
typedef struct pst_knee_coords {
    pst_real flexion, vv, ie; /* degrees */
    pst_real ap, si, ml;      /* mm */
} pst_knee_coords;

/* External loads on the tibia. compression acts along the tibial long axis
 * (positive pushes the tibia onto the femur; negative distracts); ap and ml
 * along the tibial x and z (anterior, lateral positive) through the tibial
 * origin; vv about the floating axis (varus positive), ie about the tibial
 * long axis (internal positive). sizeof = 5 * sizeof(pst_real). */
typedef struct pst_knee_loads {
    pst_real compression;     /* N */
    pst_real vv, ie;          /* N*m */
    pst_real ap, ml;          /* N */
} pst_knee_loads;

/* Everything at one pose. sizeof = (PST_KNEE_MAX_BUNDLES + 31) * sizeof(pst_real)
 * + 2 * sizeof(int) (1024 / 516 B by default). */
typedef struct pst_knee_state {
    pst_knee_coords coords;                     /* the pose */
    pst_real tension[PST_KNEE_MAX_BUNDLES];     /* N per bundle */
    pst_real structure_force[PST_KNEE_STRUCTURES]; /* N, sum of its bundles' tensions */
    pst_real contact_force[2];                  /* N, magnitude; 0 = lifted off */
    pst_real contact_centre[2][3];              /* mm, tibial frame (on the line of centres) */
    pst_real overlap[2];                        /* mm; <= 0 lifted off */
    pst_real residual[5];                       /* unbalanced generalised load: vv, ie (N*m), ap, si, ml (N) */
    int iterations;                             /* Newton iterations (pst_knee_solve) */
    int converged;                              /* 1 when |residual| is within the tolerance */
} pst_knee_state;

/* Newton iterations of pst_knee_solve (each a Jacobian and one or more
 * residual evaluations of every bundle and both compartments), and the balance
 * it stops at. Fixed, not options. */
#define PST_KNEE_NEWTON_ITER 80
#if defined(PST_REAL_FLOAT)
#define PST_KNEE_TOL_FORCE PST_R(0.1)   /* N: float rounds the contact overlap to ~1e-5 mm */
#define PST_KNEE_TOL_TORQUE PST_R(0.01) /* N*m */
#else
#define PST_KNEE_TOL_FORCE PST_R(1e-8)
#define PST_KNEE_TOL_TORQUE PST_R(1e-9)
#endif

/* An empty knee (no bundles, no implant: pst_knee_solve needs one), side
 * +1 right or -1 left. Errors: PST_E_NULL, PST_E_ARG. */
PST_NODISCARD int pst_knee_init(pst_knee *knee, int side);

/* Append a bundle. Errors: PST_E_NULL, PST_E_ARG (full, or an unknown
 * structure), PST_E_NONFINITE, PST_E_RANGE, PST_E_GEOMETRY (coincident
 * attachments at the identity pose is allowed; slack length <= 0 is not). */
PST_NODISCARD int pst_knee_add_bundle(pst_knee *knee, const pst_knee_bundle *bundle);

/* Set the implant. Errors: PST_E_NULL, PST_E_NONFINITE, PST_E_RANGE
 * (a radius <= 0, insert_radius <= femur_radius, modulus or thickness <= 0,
 * poisson outside [0, 0.5)). */
PST_NODISCARD int pst_knee_set_implant(pst_knee *knee, const pst_knee_implant *implant);

/* The anchor knee (right): its 89 bundles and the implant fitted to its STL
 * surfaces (tables/knee_anchor.c). Errors: PST_E_NULL, PST_E_ARG when
 * PST_KNEE_MAX_BUNDLES < 89. */
PST_NODISCARD int pst_knee_anchor(pst_knee *knee);

/* Bundle i (< PST_KNEE_ANCHOR_BUNDLES) of the anchor knee. Errors: PST_E_NULL, PST_E_ARG. */
PST_NODISCARD int pst_knee_anchor_bundle(unsigned i, pst_knee_bundle *out);

/* The mirror image (z -> -z of every point; side flips). Errors: PST_E_NULL. */
PST_NODISCARD int pst_knee_mirror(pst_knee *knee);

/* Rigid pose of the tibia in the femoral frame (the formula above).
 * Errors: PST_E_NULL, PST_E_NONFINITE, PST_E_RANGE (flexion outside its range,
 * |vv| or |ie| > 90, a translation beyond PST_KNEE_COORD_MAX), PST_E_ARG (side). */
PST_NODISCARD int pst_knee_pose(int side, const pst_knee_coords *coords, pst_rigid *out);

/* Conformity ratio per compartment: femoral / insert radius (sagittal and
 * coronal alike for spherical surfaces). Errors: PST_E_NULL, PST_E_RANGE. */
PST_NODISCARD int pst_knee_conformity(const pst_knee_implant *implant, pst_real ratio[2]);

/* Evaluate ligaments, contact and loads at a pose; out->residual is the
 * unbalanced generalised load (0 at equilibrium). iterations and converged
 * are set to 0. Errors: PST_E_NULL, PST_E_NONFINITE, PST_E_RANGE, PST_E_ARG
 * (no implant set), PST_E_GEOMETRY (a zero-length bundle), PST_E_NUMERIC. */
PST_NODISCARD int pst_knee_eval(const pst_knee *knee, const pst_knee_coords *coords,
                                const pst_knee_loads *loads, pst_knee_state *out);

/* The pose at the given flexion where ligaments, contact and loads balance:
 * damped Newton on the 5 free coordinates with the analytic Jacobian,
 * at most PST_KNEE_NEWTON_ITER iterations, from `start` (its flexion is
 * ignored; NULL: the condyles touching the insert at vv = ie = ap = ml = 0).
 * Returns PST_OK with out->converged = 1, or PST_E_UNREACHED (out holds the
 * last iterate, converged = 0) when the balance is not reached: no
 * equilibrium within the iterations, e.g. a compartment lifted off under a
 * VV torque the contact cannot carry (dislocation). Other errors as
 * pst_knee_eval; out untouched for argument errors. start may be
 * &out->coords (continuation: it is copied first); any other overlap of *out
 * with the inputs is PST_E_ARG. */
PST_NODISCARD int pst_knee_solve(const pst_knee *knee, pst_real flexion, const pst_knee_loads *loads,
                                 const pst_knee_coords *start, pst_knee_state *out);

/* ---- the laxity protocol (Chapter 6) ----------------------------------------
 * VV: torques -5..+5 N*m in 1 N*m steps at 0, 30, 60, 90 degrees of flexion;
 * AP: forces -50..+50 N in 10 N steps at 0, 30, 60 degrees; both under 200 N
 * of compression, the other loads zero. Each flexion starts from the unloaded
 * balance and steps outwards, each solve from the previous pose. Fixed, not
 * options. */
#define PST_KNEE_VV_FLEXIONS 4
#define PST_KNEE_AP_FLEXIONS 3
#define PST_KNEE_LAXITY_STEPS 11
#define PST_KNEE_LAXITY_COMPRESSION PST_R(200.0) /* N */

/* The knee laxity metric set: 77 values. vv_deg[f][i] is the VV angle at
 * flexion 30 f degrees and torque (i - 5) N*m; ap_mm[f][i] the AP translation
 * at flexion 30 f and force 10 (i - 5) N; index 5 is the unloaded balance.
 * ok[f][i] = 1 where the solve converged (VV rows 0..3, then AP rows 4..6);
 * a value whose solve failed is its last iterate. failed counts them.
 * sizeof = 77 * sizeof(pst_real) + 78 * sizeof(int) (928 / 620 B). */
typedef struct pst_knee_laxity {
    pst_real vv_deg[PST_KNEE_VV_FLEXIONS][PST_KNEE_LAXITY_STEPS];
    pst_real ap_mm[PST_KNEE_AP_FLEXIONS][PST_KNEE_LAXITY_STEPS];
    int ok[PST_KNEE_VV_FLEXIONS + PST_KNEE_AP_FLEXIONS][PST_KNEE_LAXITY_STEPS];
    int failed;
} pst_knee_laxity;

/* Run the protocol (77 equilibrium solves). Returns PST_OK when every solve
 * converged, PST_E_UNREACHED when some did not (out filled, failed > 0);
 * errors of pst_knee_solve otherwise. */
PST_NODISCARD int pst_knee_laxity_eval(const pst_knee *knee, pst_knee_laxity *out);

#ifdef __cplusplus
}
#endif

#endif /* PST_KNEE_H */
