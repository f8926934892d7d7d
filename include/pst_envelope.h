/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_envelope.h - the dislocation envelope: does the capsule become taut before
 * the neck impinges and levers the head out?
 *
 *  - Manoeuvres (Chapter 3), prescribed kinematics on the calibrated capsule, path
 *    parameter t in degrees from the start:
 *      anterior:  flexion -t (extension 0 -> -30), adduction 0, rotation -t (1 deg ER
 *                 per degree of extension);
 *      posterior: flexion 90 + t, adduction 0.5 t, rotation +t (1 deg IR per degree).
 *    The Chapter-3 profiles end at t = 30; pst follows the same path to
 *    PST_PATH_SPAN_DEG so that both events can be found beyond it. Reported: the
 *    t where the combined torque sqrt(FE^2 + AdAb^2 + IE^2) reaches
 *    PST_DISLOCATION_TORQUE_NM (the Chapter-3 10 N*m stop), the t where
 *    impingement begins, the margin (impingement - capsule; positive = the capsule
 *    is taut first), the torques and sector forces at impingement.
 *  - Map: on a fixed flexion x adduction grid, the IR and ER (degrees from neutral
 *    rotation, in the direction's sense) at which the capsule's restoring I-E
 *    torque reaches a threshold, and at which the neck impinges; each direction
 *    protected (capsule first) or unprotected (impingement first).
 *  - What-if: a bounded list of alternatives (cup, head, liner, offset, capsule
 *    repair or release), each evaluated with both manoeuvres and ranked by the
 *    worst of the two margins.
 *
 * Fixed work (no early exit, whatever the input):
 *   manoeuvre: PST_PATH_TORQUE_SAMPLES + PST_PATH_TORQUE_SUBSTEPS - 1 capsule
 *     torques + PST_PATH_REFINE Illinois steps + 1 evaluation at impingement;
 *     PST_PATH_IMP_SAMPLES + PST_PATH_IMP_SUBSTEPS - 1 + PST_PATH_IMP_REFINE + 1
 *     impingement clearances (closed form, polynomial trigonometry).
 *   map: per cell one scan of 2 max(NEG, MAX) / PST_MAP_ROT_STEP_DEG + 1 capsule
 *     torques that both directions read (IR at x, ER at -x: one pose), per
 *     direction PST_MAP_ROT_REFINE capsule torques and PST_MAP_IMP_POINTS +
 *     PST_MAP_IMP_STEP - 1 + PST_PATH_IMP_REFINE clearances (the first bracket
 *     rescanned every degree).
 *   what-if: per alternative one capsule build and two manoeuvres.
 */
#ifndef PST_ENVELOPE_H
#define PST_ENVELOPE_H

#include "pst_config.h"
#include "pst_implant.h"
#include "pst_laxity.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pst_manoeuvre {
    PST_MANOEUVRE_ANTERIOR = 0,
    PST_MANOEUVRE_POSTERIOR = 1
} pst_manoeuvre;

/* Fixed by the model: the Chapter-3 profiles end here. Not an option. */
#define PST_PATH_PROFILE_DEG 30   /* Chapter-3 end of both profiles */
/* PST_PATH_SPAN_DEG, PST_PATH_STEP_DEG, PST_PATH_IMP_SCAN_DEG, PST_PATH_TORQUE_STEP_DEG,
 * PST_PATH_TORQUE_SCAN_DEG, PST_PATH_REFINE, PST_PATH_IMP_REFINE: build options,
 * pst_config.h. Each event is scanned at its *_SCAN_DEG and the first bracket
 * rescanned at its *_STEP_DEG: the bracket of a scan at *_STEP_DEG, unless the
 * function crosses zero and returns between two scan samples. */
#define PST_PATH_IMP_SAMPLES (PST_PATH_SPAN_DEG / PST_PATH_IMP_SCAN_DEG + 1)       /* clearances scanned */
#define PST_PATH_IMP_SUBSTEPS (PST_PATH_IMP_SCAN_DEG / PST_PATH_STEP_DEG)          /* per scan bracket */
#define PST_PATH_TORQUE_SAMPLES (PST_PATH_SPAN_DEG / PST_PATH_TORQUE_SCAN_DEG + 1) /* capsule torques scanned */
#define PST_PATH_TORQUE_SUBSTEPS (PST_PATH_TORQUE_SCAN_DEG / PST_PATH_TORQUE_STEP_DEG) /* per bracket */
/* Fixed by the model: the Chapter-3 10 N*m stop. */
#define PST_DISLOCATION_TORQUE_NM PST_R(10.0)

/* Map grid (degrees): PST_MAP_FLEXION_MIN, PST_MAP_FLEXION_STEP,
 * PST_MAP_FLEXIONS, PST_MAP_ADDUCTION_MIN, PST_MAP_ADDUCTION_STEP,
 * PST_MAP_ADDUCTIONS and the impingement scan step PST_MAP_IMP_STEP are build
 * options (pst_config.h; default grid flexion -30 .. 120, adduction -20 .. 20). */
#define PST_MAP_IMP_POINTS (PST_LAXITY_MAX_DEG / PST_MAP_IMP_STEP + 1)
#define PST_MAP_THRESHOLD_NM PST_R(5.0)   /* default threshold */

/* PST_WHATIF_MAX: build option, pst_config.h. */

#if PST_PATH_SPAN_DEG < PST_PATH_PROFILE_DEG
#error "PST_PATH_SPAN_DEG must be at least PST_PATH_PROFILE_DEG (30)"
#endif
#if (PST_PATH_PROFILE_DEG % PST_PATH_TORQUE_STEP_DEG) != 0
#error "PST_PATH_TORQUE_STEP_DEG must divide PST_PATH_PROFILE_DEG (30)"
#endif
#if (PST_PATH_PROFILE_DEG % PST_PATH_TORQUE_SCAN_DEG) != 0
#error "PST_PATH_TORQUE_SCAN_DEG must divide PST_PATH_PROFILE_DEG (30)"
#endif

/* How a margin with an event not found by PST_PATH_SPAN_DEG (or beyond the map's
 * range) is to be read: that event is placed at the end of the range. */
typedef enum pst_margin_kind {
    PST_MARGIN_EXACT = 0,
    PST_MARGIN_AT_LEAST = 1,   /* impingement not reached: margin >= value */
    PST_MARGIN_AT_MOST = 2,    /* capsule limit not reached: margin <= value */
    PST_MARGIN_NONE = 3        /* neither reached: value 0, no margin */
} pst_margin_kind;

/* Pose on a manoeuvre at path parameter t in [0, PST_PATH_SPAN_DEG].
 * Errors: PST_E_NULL, PST_E_ARG (manoeuvre), PST_E_NONFINITE, PST_E_RANGE. */
PST_NODISCARD int pst_manoeuvre_pose(pst_manoeuvre which, pst_real t_deg, pst_pose *pose);

/* Capsule torques along a manoeuvre. sizeof = 4 * sizeof(pst_real). */
typedef struct pst_path_torque {
    pst_real flexion_Nm;            /* F-E */
    pst_real adduction_Nm;          /* Ad-Ab */
    pst_real internal_rotation_Nm;  /* I-E */
    pst_real combined_Nm;           /* root of the sum of squares */
} pst_path_torque;
PST_NODISCARD int pst_manoeuvre_torque(const pst_capsule *capsule, pst_manoeuvre which,
                                       pst_real t_deg, pst_path_torque *out);

/* sizeof = 14 * sizeof(pst_real) + 4 * sizeof(int) (double 128 B, float 72 B). */
typedef struct pst_manoeuvre_result {
    pst_real capsule_limit_deg;       /* t where combined reaches 10 N*m; 0 unless capsule_status OK/PRELOADED */
    pst_real impingement_deg;         /* t where impingement begins; 0 unless OK/IMPINGED */
    pst_real margin_deg;              /* impingement - capsule limit; see margin_kind */
    pst_real torque_at_impingement_Nm;/* combined capsule torque at impingement (0 if not reached) */
    pst_real torques_at_impingement_Nm[3]; /* F-E, Ad-Ab, I-E there */
    pst_real sector_forces_N[PST_SECTORS]; /* per-sector tension at impingement */
    pst_real torque_at_profile_end_Nm;     /* combined at t = 30 (end of the Chapter-3 profile) */
    int capsule_status;     /* PST_OK, PST_E_UNREACHED, PST_E_PRELOADED (>= 10 N*m at t = 0) */
    int impingement_status; /* PST_OK, PST_E_UNREACHED, PST_E_IMPINGED (impinged at t = 0) */
    int margin_kind;        /* a pst_margin_kind */
    int feature;            /* pst_imp_feature that impinges (when reached) */
} pst_manoeuvre_result;

/* `capsule` is the capsule on this implant (pst_implant_capsule).
 * Errors: PST_E_NULL, PST_E_ARG (capsule not ready, manoeuvre), implant errors,
 * PST_E_NUMERIC. *out is untouched on error. */
PST_NODISCARD int pst_manoeuvre_eval(const pst_capsule *capsule, const pst_implant *implant,
                                     pst_manoeuvre which, pst_manoeuvre_result *out);

/* Map. */
typedef enum pst_protection {
    PST_PROTECTED = 0,    /* the capsule reaches the threshold first */
    PST_UNPROTECTED = 1,  /* the neck impinges first (or the capsule never reaches it) */
    PST_CLEAR = 2         /* neither within the searched range */
} pst_protection;

/* One direction of one cell. Angles in the direction's sense (IR or ER), degrees.
 * sizeof = 3 * sizeof(pst_real) + 4 * sizeof(int). */
typedef struct pst_map_dir {
    pst_real capsule_deg;      /* capsule reaches the threshold (-40..120; 0 if unreached) */
    pst_real impingement_deg;  /* impingement begins (0..120; 0 if unreached) */
    pst_real margin_deg;       /* impingement - capsule, see margin_kind */
    int capsule_status;        /* PST_OK, PST_E_UNREACHED, PST_E_PRELOADED */
    int impingement_status;    /* PST_OK, PST_E_UNREACHED, PST_E_IMPINGED */
    int margin_kind;
    int protection;            /* a pst_protection */
} pst_map_dir;

/* dir index 0 = IR, 1 = ER. sizeof = 2 sizeof(pst_real) + 160 sizeof(pst_map_dir)
 * (double 6416 B, float 4488 B). */
typedef struct pst_envelope_map {
    pst_real threshold_Nm;
    pst_real worst_margin_deg;  /* smallest exact-or-bound margin over the grid */
    pst_map_dir cell[PST_MAP_FLEXIONS][PST_MAP_ADDUCTIONS][2];
} pst_envelope_map;

/* Grid values of cell[i][j]: *deg = PST_MAP_FLEXION_MIN + i PST_MAP_FLEXION_STEP
 * (adduction likewise). Errors: PST_E_NULL, PST_E_RANGE (i outside
 * 0..PST_MAP_FLEXIONS - 1, j outside 0..PST_MAP_ADDUCTIONS - 1); *deg untouched. */
PST_NODISCARD int pst_map_flexion_deg(int i, pst_real *deg);
PST_NODISCARD int pst_map_adduction_deg(int j, pst_real *deg);

/* threshold_Nm in (0, PST_TORQUE_MAX_NM]. Errors as pst_manoeuvre_eval, PST_E_RANGE. */
PST_NODISCARD int pst_envelope_map_eval(const pst_capsule *capsule, const pst_implant *implant,
                                        pst_real threshold_Nm, pst_envelope_map *map);

/* What-if alternatives: one change each from the patient's plan. */
typedef enum pst_alt_kind {
    PST_ALT_BASELINE = 0,          /* the plan unchanged */
    PST_ALT_CUP_ANTEVERSION = 1,   /* value: step, degrees */
    PST_ALT_CUP_INCLINATION = 2,   /* value: step, degrees */
    PST_ALT_STEM_ANTEVERSION = 3,  /* value: step, degrees */
    PST_ALT_HEAD_DIAMETER = 4,     /* value: mm (dual mobility: the outer diameter) */
    PST_ALT_STANDARD = 5,          /* standard liner on the same head */
    PST_ALT_LIPPED = 6,            /* value: lip height mm, value2: lip position deg */
    PST_ALT_DUAL_MOBILITY = 7,     /* value: outer diameter mm, value2: inner head mm */
    PST_ALT_OFFSET = 8,            /* value: head offset mm (absolute) */
    PST_ALT_REPAIR = 9,            /* sectors: bit s-1 for sector s; stiffness raised to
                                      the Table 4.2 mean where below it */
    PST_ALT_RELEASE = 10           /* sectors as REPAIR; stiffness times value in [0.01, 1] */
} pst_alt_kind;
#define PST_ALT_KINDS 11 /* fixed: the pst_alt_kind values. Not an option. */

/* sizeof = 2 * sizeof(pst_real) + 2 * sizeof(int). */
typedef struct pst_alternative {
    int kind;        /* a pst_alt_kind */
    int sectors;     /* REPAIR / RELEASE: bit mask 1..63 */
    pst_real value;
    pst_real value2;
} pst_alternative;

/* sizeof = 2 sizeof(pst_manoeuvre_result) + 3 sizeof(pst_real) + 3 sizeof(int). */
typedef struct pst_whatif_result {
    pst_manoeuvre_result manoeuvre[2];  /* anterior, posterior */
    pst_real worst_margin_deg;          /* min of the two margins */
    pst_real d_impingement_deg;         /* on the worst manoeuvre, against the first BASELINE
                                           entry (0 when there is none); an event not
                                           reached counts as at PST_PATH_SPAN_DEG */
    pst_real d_capsule_deg;             /* likewise for the capsule limit */
    int worst;                          /* pst_manoeuvre with the smaller margin */
    int status;                         /* PST_OK or why this alternative could not be built */
    int rank;                           /* 1 = best */
} pst_whatif_result;

/* Caller-owned scratch of pst_whatif_eval: the calibrated capsule and the one
 * re-wrapped on each alternative's implant (kept off the stack so the call's
 * worst stack stays within the firmware budget). sizeof = 2 * sizeof(pst_capsule)
 * (double 9824 B, float 5208 B). */
typedef struct pst_whatif_work {
    pst_capsule calibrated;
    pst_capsule implanted;
} pst_whatif_work;

/* Evaluate n alternatives (1..PST_WHATIF_MAX) of a plan and rank them: order[k]
 * is the index of the k-th best (largest worst-case margin; alternatives with a
 * status other than PST_OK last; ties keep list order). A per-alternative
 * failure (a change taking the implant or capsule out of range) is reported in
 * its status, not as the call's result.
 * work: caller's scratch (contents on return unspecified).
 * Errors: PST_E_NULL, PST_E_ARG (n, side), the plan's own capsule/implant errors. */
PST_NODISCARD int pst_whatif_eval(const pst_capsule_params *params, const pst_geometry *geometry,
                                  pst_side side, const pst_implant *implant,
                                  const pst_alternative *alts, unsigned n,
                                  pst_whatif_result *results, unsigned *order,
                                  pst_whatif_work *work);

/* The default set for a plan (what `pst whatif` ranks): baseline, cup anteversion
 * and inclination +-5, +-10, heads, liners, posterior/anterior repair and
 * release. Writes at most max entries; *n gets the count.
 * Errors: PST_E_NULL, PST_E_ARG (max < 24), implant errors. */
#define PST_WHATIF_DEFAULT_MAX 24 /* fixed: the size of the built-in set. Not an option. */
#if PST_WHATIF_MAX < PST_WHATIF_DEFAULT_MAX
#error "PST_WHATIF_MAX must be at least PST_WHATIF_DEFAULT_MAX (the default set is ranked in one call)"
#endif
PST_NODISCARD int pst_whatif_default_set(const pst_implant *implant, pst_alternative *alts,
                                         unsigned max, unsigned *n);

#ifdef __cplusplus
}
#endif

#endif /* PST_ENVELOPE_H */
