/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_fibre.h - the tension-only fibre (Blankevoort & Huiskes 1996), its path
 * over a wrapping sphere, and bundles of fibres between two rigid bodies.
 *
 * Used by the hip capsule (six sector bundles wrapping the bearing) and meant
 * for knee ligaments (collaterals, cruciates, posterior capsule) unchanged.
 *
 * Force law, strain e, toe strain e1 = PST_FIBRE_TOE_STRAIN = 0.03:
 *   f = 0                      e < 0
 *   f = 0.25 k e^2 / e1        0 <= e <= 2 e1
 *   f = k (e - e1)             e > 2 e1
 * Here k is the stiffness per unit strain (N). pst quotes sector stiffness in
 * N/mm as the dissertation does; a fibre converts it with k = k_Nmm * L_n,
 * where L_n is the length the strain is normalised by (see pst_fibre).
 */
#ifndef PST_FIBRE_H
#define PST_FIBRE_H

#include "pst_config.h"
#include "pst_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PST_FIBRE_TOE_STRAIN PST_R(0.03)

/* Result of the force law at one strain. sizeof = 3 * sizeof(pst_real). */
typedef struct pst_fibre_law_out {
    pst_real tension;  /* N */
    pst_real slope;    /* dN / d(strain), N */
    pst_real energy;   /* integral of tension over strain from 0, N (times L_n gives N*mm) */
} pst_fibre_law_out;

/* Ranges that keep every result finite in both precisions (the force law's
 * tension, slope and energy; squared lengths of the wrap path). */
#define PST_FIBRE_STIFFNESS_MAX PST_R(1e9) /* N per unit strain */
#define PST_FIBRE_STRAIN_MAX PST_R(1e3)    /* |strain| */
#define PST_COORD_MAX PST_R(1e6)           /* mm, |coordinate| of a path end, wrap radius */

/* The force law. stiffness: N per unit strain in [0, PST_FIBRE_STIFFNESS_MAX];
 * strain in [-PST_FIBRE_STRAIN_MAX, PST_FIBRE_STRAIN_MAX].
 * Returns PST_OK, PST_E_NULL, PST_E_NONFINITE or PST_E_RANGE; *out untouched on error. */
PST_NODISCARD int pst_fibre_law(pst_real stiffness, pst_real strain, pst_fibre_law_out *out);

/* Shortest path from a to b that does not enter the sphere of the given radius
 * centred at the origin. sizeof = 5 * sizeof(pst_real) + sizeof(int). */
typedef struct pst_path {
    pst_real length;       /* mm */
    pst_real dl_db[3];     /* unit gradient of length w.r.t. end b (path direction at b) */
    pst_real wrap_arc;     /* mm of arc on the sphere; 0 when the straight line is clear */
    int wrapped;           /* 1 when the path touches the sphere */
} pst_path;

/* Closed form: tangent - great-circle arc - tangent in the plane of a, b and the
 * centre; straight line when it misses the sphere. radius = 0 disables wrapping.
 * When a, b and the centre are collinear with the sphere between them the plane
 * is not unique: the length is still exact, dl_db is chosen in the plane that
 * contains the global axis least aligned with a (documented, deterministic).
 * Errors: PST_E_NULL, PST_E_NONFINITE, PST_E_RANGE (radius < 0, or a
 * coordinate or the radius beyond PST_COORD_MAX), PST_E_INSIDE (|a| or
 * |b| <= radius), PST_E_GEOMETRY (a == b), PST_E_ARG (*out overlaps a or b);
 * *out untouched on error. */
PST_NODISCARD int pst_path_wrap(const pst_real a[3], const pst_real b[3], pst_real radius,
                                pst_path *PST_RESTRICT out);

/*
 * One fibre between body A (fixed, e.g. pelvis) and body B (moving, e.g. femur).
 * Body B moves by a rotation about A's origin (the joint centre) and, for
 * ligaments that do not wrap, an optional translation. The wrap sphere, when
 * used, is centred at that origin and fixed in both bodies (a spherical joint).
 * Strain e = (L - slack_length) / strain_length.
 * sizeof(pst_fibre) = 16 * sizeof(pst_real) + 2 * sizeof(int)
 * (136 bytes double, 72 bytes float on the usual ABIs).
 */
typedef struct pst_fibre {
    pst_real origin[3];          /* mm, body-A frame */
    pst_real insertion[3];       /* mm, body-B frame */
    pst_real slack_length;       /* mm; tension starts above it */
    pst_real strain_length;      /* mm; normalises the strain, > 0 */
    pst_real stiffness;          /* N per unit strain (= k_Nmm * strain_length), >= 0 */
    /* filled by pst_fibre_prepare */
    pst_real radius;             /* wrap sphere radius, mm; 0 = straight line */
    pst_real origin_norm;        /* |origin| */
    pst_real insertion_norm;     /* |insertion| */
    pst_real tangent_origin;     /* tangent length from the origin to the sphere */
    pst_real tangent_insertion;  /* tangent length from the insertion to the sphere */
    pst_real wrap_angle;         /* angle at the centre beyond which the path wraps, rad */
    pst_real cos_wrap;           /* cos(wrap_angle) */
    int group;                   /* caller's label (sector, ligament); not used by pst */
    int wraps;                   /* 1 when prepared with a radius > 0 */
} pst_fibre;

/* Fill the wrap constants of a fibre whose origin/insertion are set.
 * radius = 0: no wrap. Errors: PST_E_NULL, PST_E_NONFINITE, PST_E_RANGE
 * (radius < 0, or beyond PST_COORD_MAX as a coordinate is), PST_E_INSIDE;
 * on error the fibre is left unchanged. */
PST_NODISCARD int pst_fibre_prepare(pst_fibre *fibre, pst_real radius);

/* Rigid pose of body B in body A: x_A = rotation * x_B + translation. */
typedef struct pst_rigid {
    pst_real rotation[9];      /* row-major, proper rotation */
    pst_real translation[3];   /* mm; must be zero for wrapping fibres */
} pst_rigid;

/* Sum over a bundle at one pose. sizeof = 7 * sizeof(pst_real). */
typedef struct pst_bundle_load {
    pst_real force[3];   /* N, on body B, A frame */
    pst_real moment[3];  /* N*mm, on body B about A's origin, A frame */
    pst_real energy;     /* N*mm, stored in the fibres */
} pst_bundle_load;

/* Evaluate n fibres (n <= 4096) at a pose. tensions (optional, n entries) gets
 * each fibre's tension in N. Errors: PST_E_NULL, PST_E_ARG (n, a translation
 * with a wrapping fibre, or a fibre whose strain_length is not > 0),
 * PST_E_NONFINITE, PST_E_GEOMETRY (a zero-length fibre),
 * PST_E_NUMERIC (a non-finite sum, e.g. from a fibre with non-finite fields).
 * On error *load is untouched; tensions is untouched for argument errors and
 * all 0 for the errors found while evaluating (GEOMETRY, NUMERIC, ARG per fibre). */
PST_NODISCARD int pst_bundle_eval(const pst_fibre *fibres, unsigned n, const pst_rigid *pose,
                                  pst_bundle_load *load, pst_real *tensions);

#ifdef __cplusplus
}
#endif

#endif /* PST_FIBRE_H */
