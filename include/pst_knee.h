/* SPDX-License-Identifier: BSD-3-Clause */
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

/* Sagittal arcs per femoral condyle (a multi-radius profile). Fixed. */
#define PST_KNEE_ARCS 6

/* One compartment: a femoral condyle with a multi-radius sagittal profile and
 * one coronal radius, on an insert dish with one sagittal and one coronal
 * radius (both surfaces toroidal; equal sagittal and coronal radii make them
 * spheres). Sagittal profile in the femoral x-y plane: arc k spans flexion
 * angles [arc_end[k-1], arc_end[k]) (arc 0 from -inf, the last used arc to
 * +inf); at flexion phi the condyle's point facing the tibia (outward normal
 * (-sin phi, -cos phi, 0)) is on the arc spanning phi. Arcs join tangentially,
 * so their centres follow from arc 0's (femur_centre).
 * Conformity ratios (pst_knee_conformity): femoral radius / insert radius.
 * sizeof = 21 * sizeof(pst_real) + sizeof(int), padded (176 / 88 B). */
typedef struct pst_knee_compartment {
    pst_real femur_centre[3];             /* mm, femoral frame: centre of sagittal arc 0 */
    pst_real femur_radius[PST_KNEE_ARCS]; /* mm, sagittal radius of arc k (>= femur_coronal) */
    pst_real arc_end[PST_KNEE_ARCS];      /* degrees: arc k ends (ascending, arc_end[0] > 0; the last used one ignored) */
    pst_real femur_coronal;               /* mm, coronal radius of the condyle */
    pst_real insert_centre[3];            /* mm, tibial frame: centre of the dish's sagittal arc (above the dish) */
    pst_real insert_radius;               /* mm, sagittal radius of the dish (> every femur_radius, >= insert_coronal) */
    pst_real insert_coronal;              /* mm, coronal radius of the dish (> femur_coronal) */
    int n_arcs;                           /* sagittal arcs used, 1..PST_KNEE_ARCS */
} pst_knee_compartment;

/* The implant: two compartments and the insert's elastic foundation
 * (linear: pressure = K * local overlap, K = (1 - nu) E / ((1 + nu)(1 - 2 nu) h)).
 * sizeof = 2 * sizeof(pst_knee_compartment) + 3 * sizeof(pst_real) (376 / 188 B). */
typedef struct pst_knee_implant {
    pst_knee_compartment compartment[2]; /* PST_KNEE_MEDIAL, PST_KNEE_LATERAL */
    pst_real modulus;         /* MPa (N/mm^2), > 0 */
    pst_real poisson;         /* [0, 0.5) */
    pst_real thickness;       /* mm, > 0 */
} pst_knee_implant;

/* The bundled implant designs (pst_knee_design). */
typedef enum pst_knee_design_id {
    PST_KNEE_DESIGN_ANCHOR = 0, /* the anchor knee's, spheres fitted to its STL */
    PST_KNEE_DESIGN_MC = 1,     /* moderate conformity: gradually varying sagittal radius */
    PST_KNEE_DESIGN_LC = 2      /* low conformity: single sagittal radius */
} pst_knee_design_id;
#define PST_KNEE_DESIGNS 3

/* A knee: bundles (pst_knee_bundle as added: straight paths need nothing
 * more per bundle) and an implant.
 * Caller-owned; fill with pst_knee_init / pst_knee_add_bundle /
 * pst_knee_set_implant, or pst_knee_anchor.
 * sizeof = PST_KNEE_MAX_BUNDLES * sizeof(pst_knee_bundle) + sizeof(pst_knee_implant)
 *          + (6 * PST_KNEE_ARCS + 12) * sizeof(pst_real) + 2 * sizeof(int) (7680 / 3844 B by default). */
typedef struct pst_knee {
    pst_knee_bundle bundle[PST_KNEE_MAX_BUNDLES]; /* as added (checked by pst_knee_add_bundle) */
    pst_knee_implant implant;
    pst_real arc_centre[2][PST_KNEE_ARCS][2]; /* mm: x, y of each sagittal arc's centre (z: femur_centre's) */
    pst_real foundation[2][PST_KNEE_ARCS];    /* N/mm^2: pi K sqrt(Rs* Rc*) per compartment and arc (force = foundation * overlap^2) */
    pst_rigid component;      /* the femoral component's placement on the femur (identity unless pst_knee_realign) */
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

/* Everything at one pose. sizeof = (PST_KNEE_MAX_BUNDLES + 37) * sizeof(pst_real)
 * + 2 * sizeof(int) (1072 / 540 B by default). */
typedef struct pst_knee_state {
    pst_knee_coords coords;                     /* the pose */
    pst_real tension[PST_KNEE_MAX_BUNDLES];     /* N per bundle */
    pst_real structure_force[PST_KNEE_STRUCTURES]; /* N, sum of its bundles' tensions */
    pst_real contact_force[2];                  /* N, magnitude; 0 = lifted off */
    pst_real contact_centre[2][3];              /* mm, tibial frame (mid-overlap, on the contact normal) */
    pst_real low_point[2][3];                   /* mm, tibial frame: the condyle's point nearest the insert (deepest when in contact) */
    pst_real overlap[2];                        /* mm; <= 0 lifted off */
    pst_real residual[5];                       /* unbalanced generalised load: vv, ie (N*m), ap, si, ml (N) */
    int iterations;                             /* Newton iterations (pst_knee_solve) */
    int converged;                              /* 1 when |residual| is within the tolerance */
} pst_knee_state;

/* Newton iterations of pst_knee_solve (each a Jacobian and one or more
 * residual evaluations of every bundle and both compartments), and the balance
 * it stops at. Fixed, not options. */
#define PST_KNEE_NEWTON_ITER 80
/* Fixed work (compile-time option, default 0). 1: every pst_knee_solve pays
 * the same budget: PST_KNEE_WORK_STEPS Newton steps (a residual with the
 * bundles' Jacobian sums, the Jacobian, one 5 x 5 solve) and
 * PST_KNEE_WORK_SHORTER residual evaluations of shortened line-search steps;
 * what a solve does not use is paid at its final pose (results unchanged);
 * a solve stops (PST_E_UNREACHED) before a Newton step the rest of the
 * budget could not pay, and its line search takes no more shortened steps
 * than are left. The budget covers every default-start solve of the
 * benchmark box (docs/knee.md "Cost"; at most 16 steps and no shortened one
 * there). 0: a solve stops when balanced, its full steps corrected for the
 * contacts' curvature; one from the default start keeps the contacts'
 * quadratic law in its steps (an unbalanced end runs once more with the plain
 * step) and pays at least a floor of work (about 6.25 Newton steps with every
 * bundle taut, 6.75 on a toroidal implant) at its final pose, so its cost
 * varies little with the loads (docs/knee.md "Equilibrium"). Not an ABI
 * change. */
#ifndef PST_KNEE_FIXED_WORK
#define PST_KNEE_FIXED_WORK 0
#endif
#if PST_KNEE_FIXED_WORK != 0 && PST_KNEE_FIXED_WORK != 1
#error "PST_KNEE_FIXED_WORK must be 0 or 1"
#endif
#define PST_KNEE_WORK_STEPS 18
#define PST_KNEE_WORK_SHORTER 4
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

/* Set the implant (the component at its designed placement: any
 * realignment is reset). Errors: PST_E_NULL, PST_E_NONFINITE (any entry of
 * the arc arrays too), PST_E_RANGE (a radius <= 0, insert_radius <= a
 * femur_radius, a coronal radius above its sagittal one, insert_coronal <=
 * femur_coronal, n_arcs outside 1..PST_KNEE_ARCS, arc ends not ascending or
 * arc_end[0] <= 0, modulus or thickness <= 0, poisson outside [0, 0.5)). */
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

/* Conformity ratios per compartment at a flexion angle, the dissertation's
 * convention (femoral radius of curvature / insert radius of curvature at the
 * contact, 1 = fully conforming): sagittal[c] = femoral sagittal radius of the
 * arc spanning `flexion` / insert sagittal radius; coronal[c] = femoral coronal
 * / insert coronal radius. Errors: PST_E_NULL, PST_E_NONFINITE, PST_E_RANGE
 * (flexion outside its range, or an implant pst_knee_set_implant refuses). */
PST_NODISCARD int pst_knee_conformity(const pst_knee_implant *implant, pst_real flexion, pst_real sagittal[2],
                                      pst_real coronal[2]);

/* A bundled implant design (pst_knee_design_id), right knee, placed on the
 * anchor knee's joint line (docs/knee.md). Errors: PST_E_NULL, PST_E_ARG. */
PST_NODISCARD int pst_knee_design(int design, pst_knee_implant *out);

/* Evaluate ligaments, contact and loads at a pose; out->residual is the
 * unbalanced generalised load (0 at equilibrium). iterations and converged
 * are set to 0. Errors: PST_E_NULL, PST_E_NONFINITE, PST_E_RANGE, PST_E_ARG
 * (no implant set), PST_E_GEOMETRY (a zero-length bundle), PST_E_NUMERIC;
 * out untouched for argument errors, partly written after PST_E_GEOMETRY or
 * PST_E_NUMERIC (read nothing of it then). */
PST_NODISCARD int pst_knee_eval(const pst_knee *knee, const pst_knee_coords *coords,
                                const pst_knee_loads *loads, pst_knee_state *out);

/* The pose at the given flexion where ligaments, contact and loads balance:
 * damped Newton on the 5 free coordinates with the analytic Jacobian (a
 * toroidal compartment's contact block by central differences of its
 * closed-form generalised load),
 * at most PST_KNEE_NEWTON_ITER iterations (and as many again in the plain
 * second pass of a solve the first leaves unbalanced; out->iterations is the
 * last pass's), from `start` (its flexion is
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

/* ---- passive flexion --------------------------------------------------------
 * 0..120 degrees in 1 degree steps under PST_KNEE_PASSIVE_COMPRESSION along
 * the tibial axis and no other load (secondary kinematics), each solve from
 * the previous pose. Fixed, not options. */
#define PST_KNEE_PASSIVE_STEPS 121
#define PST_KNEE_PASSIVE_COMPRESSION PST_R(20.0) /* N */

/* Passive flexion: row i is flexion i degrees. low_ap[i][c] is the AP (tibial
 * x) position of compartment c's condylar low point, mm. ok[i] = 1 where the
 * solve converged; failed counts the others.
 * sizeof = 7 * 121 * sizeof(pst_real) + 122 * sizeof(int) (7264 / 3876 B). */
typedef struct pst_knee_passive {
    pst_real vv[PST_KNEE_PASSIVE_STEPS], ie[PST_KNEE_PASSIVE_STEPS]; /* degrees */
    pst_real ap[PST_KNEE_PASSIVE_STEPS], si[PST_KNEE_PASSIVE_STEPS], ml[PST_KNEE_PASSIVE_STEPS]; /* mm */
    pst_real low_ap[PST_KNEE_PASSIVE_STEPS][2];                          /* mm */
    int ok[PST_KNEE_PASSIVE_STEPS];
    int failed;
} pst_knee_passive;

/* Run passive flexion (121 solves). PST_OK when all converged,
 * PST_E_UNREACHED when some did not (out filled); errors of pst_knee_solve. */
PST_NODISCARD int pst_knee_passive_eval(const pst_knee *knee, pst_knee_passive *out);

/* ---- balance: gaps, VV laxity at 0 and 90 degrees, ligament forces ------------
 * Gaps: the tibia pulled off the femur by PST_KNEE_GAP_DISTRACTION along its
 * axis through its origin, other loads zero (VV, IE, AP, ML free, as a
 * spreader that pushes both compartments equally); the gap of a compartment
 * is the clearance between condyle and dish (-overlap), mm. VV laxity as the
 * protocol (-5..+5 N*m, 200 N) at 0 and 90 degrees; structure forces and
 * contact forces at the unloaded 200 N balance. Fixed, not options. */
#define PST_KNEE_GAP_DISTRACTION PST_R(200.0) /* N (a tensor: 100 N per compartment) */
#define PST_KNEE_BALANCE_FLEXIONS 2           /* 0 and 90 degrees */

/* sizeof = (4 + 22 + 2 * PST_KNEE_STRUCTURES + 4) * sizeof(pst_real) + sizeof(int), padded (408 / 204 B). */
typedef struct pst_knee_balance {
    pst_real gap[PST_KNEE_BALANCE_FLEXIONS][2];     /* mm, [0 / 90 degrees][medial, lateral] */
    pst_real vv_deg[PST_KNEE_BALANCE_FLEXIONS][PST_KNEE_LAXITY_STEPS]; /* degrees at (i - 5) N*m */
    pst_real structure_force[PST_KNEE_BALANCE_FLEXIONS][PST_KNEE_STRUCTURES]; /* N */
    pst_real contact_force[PST_KNEE_BALANCE_FLEXIONS][2];                  /* N */
    int failed;                                     /* solves that did not converge */
} pst_knee_balance;

/* Evaluate the balance (26 solves). PST_OK, or PST_E_UNREACHED when some
 * solve did not converge (out filled, failed > 0); errors of pst_knee_solve. */
PST_NODISCARD int pst_knee_balance_eval(const pst_knee *knee, pst_knee_balance *out);

/* Realignments of the femoral component (Table 6.2 of the dissertation). For
 * a right knee (a left one is the mirror image):
 *  MEDIAL_SLACK: valgus by `amount` degrees about the lateral condyle's
 *    inferior-most point (its surface point at 0 degrees: the medial condyle
 *    rises), then external rotation by `amount` about the lateral condyle's
 *    posterior-most point (at 90 degrees: the medial posterior condyle moves
 *    anterior); both points of the component as designed.
 *  LATERAL_SLACK: the mirror: varus about the medial inferior-most point,
 *    internal rotation about the medial posterior-most point.
 *  BICONDYLAR_SLACK: translation by `amount` mm anterior and `amount` mm superior.
 *  NONE: as designed. */
typedef enum pst_knee_realignment {
    PST_KNEE_REALIGN_NONE = 0,
    PST_KNEE_REALIGN_MEDIAL_SLACK = 1,
    PST_KNEE_REALIGN_LATERAL_SLACK = 2,
    PST_KNEE_REALIGN_BICONDYLAR_SLACK = 3
} pst_knee_realignment;
#define PST_KNEE_REALIGNMENTS 4
#define PST_KNEE_REALIGN_MAX PST_R(4.0)  /* degrees or mm: the search starts here */
#define PST_KNEE_REALIGN_STEP PST_R(0.5) /* and steps down by this */

/* Place the femoral component (knee->component) by a realignment of the
 * design, replacing any earlier one. Errors: PST_E_NULL, PST_E_ARG (kind, or
 * no implant set), PST_E_NONFINITE, PST_E_RANGE (amount outside [0, 10]). */
PST_NODISCARD int pst_knee_realign(pst_knee *knee, int kind, pst_real amount);

/* A what-if: the largest amount of PST_KNEE_REALIGN_MAX, MAX - STEP, ...,
 * STEP at which the knee does not dislocate (every solve of flexion 0..120 in
 * 10 degree steps under 200 N and of the VV laxity rows at 0 and 90 degrees
 * converges), and its balance (balance.failed counts its unconverged solves).
 * amount 0 when none is stable (balance then of the design). `work` is the
 * caller's scratch knee. sizeof = sizeof(pst_knee_balance) + sizeof(pst_real)
 * + 2 * sizeof(int), padded (424 / 216 B). */
typedef struct pst_knee_whatif {
    int kind;                   /* pst_knee_realignment */
    int tried;                  /* amounts tried */
    pst_real amount;            /* degrees (MEDIAL / LATERAL) or mm (BICONDYLAR) */
    pst_knee_balance balance;
} pst_knee_whatif;

/* Errors: PST_E_NULL, PST_E_ARG (kind NONE or unknown, work == knee), errors
 * of pst_knee_solve. */
PST_NODISCARD int pst_knee_whatif_eval(const pst_knee *knee, int kind, pst_knee *work, pst_knee_whatif *out);

/* ---- stability in daily activities ------------------------------------------
 * A cycle of frames (flexion and loads), each solved quasi-statically from the
 * previous pose; the stability measure is the AP range of each condylar low
 * point (tibial x) over the cycle. Bundled profiles (tables/knee_adl/, cited
 * approximations: docs/knee.md): key points resampled linearly to
 * PST_KNEE_ADL_FRAMES frames 1 % apart. */
typedef enum pst_knee_activity {
    PST_KNEE_ADL_GAIT = 0,          /* ISO 14243-1 force-controlled walking */
    PST_KNEE_ADL_STAIR_DESCENT = 1, /* after Kutzner et al. 2010 / Bergmann et al. 2014 */
    PST_KNEE_ADL_SIT_TO_STAND = 2   /* after Kutzner et al. 2010 */
} pst_knee_activity;
#define PST_KNEE_ADLS 3
#define PST_KNEE_ADL_FRAMES 100
#define PST_KNEE_ADL_KEYS 16

/* One frame (or key point) of a cycle. sizeof = 7 * sizeof(pst_real) (56 / 28 B). */
typedef struct pst_knee_frame {
    pst_real percent;         /* of the cycle, [0, 100] */
    pst_real flexion;         /* degrees */
    pst_knee_loads loads;
} pst_knee_frame;

/* The bundled profile of an activity, resampled. Errors: PST_E_NULL, PST_E_ARG. */
PST_NODISCARD int pst_knee_adl_profile(int activity, pst_knee_frame frames[PST_KNEE_ADL_FRAMES]);

/* A cycle's result. low_ap[i][c]: AP position of compartment c's low point
 * at frame i (mm, tibial frame); ap_range[c] = max - min over the converged
 * frames; peak_structure_force the largest force of each structure.
 * sizeof = (2 * PST_KNEE_ADL_FRAMES + 2 + PST_KNEE_STRUCTURES) * sizeof(pst_real)
 * + sizeof(int), padded (1704 / 852 B). */
typedef struct pst_knee_adl {
    pst_real low_ap[PST_KNEE_ADL_FRAMES][2];
    pst_real ap_range[2];
    pst_real peak_structure_force[PST_KNEE_STRUCTURES];
    int failed;               /* frames whose solve did not converge */
} pst_knee_adl;

/* Run n (1..PST_KNEE_ADL_FRAMES) frames. PST_OK, or PST_E_UNREACHED when some
 * frame did not converge (out filled); errors: PST_E_NULL, PST_E_ARG (n),
 * those of pst_knee_solve for a frame's flexion or loads. */
PST_NODISCARD int pst_knee_adl_eval(const pst_knee *knee, const pst_knee_frame *frames, unsigned n,
                                    pst_knee_adl *out);

#ifdef __cplusplus
}
#endif

#endif /* PST_KNEE_H */
