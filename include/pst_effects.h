/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_effects.h - one-parameter extensions of the base capsule model: the
 * physical or experimental effects the fibre-only model lacks.
 * Each is a first-class part of the forward model (pst_effects_apply,
 * pst_effects_laxity_curve) and of the calibration (pst_calibrate_options
 * .fit_effect fits one of them together with the capsule parameters).
 *
 *   twist            deg      the fibre twist differs from the params' twist:
 *                             twist used = params.twist_deg + value. In a
 *                             calibration the twist is a capsule parameter
 *                             (fit_twist / PST_EFFECT_TWIST), so a fixed
 *                             effects.twist_deg must be 0 there.
 *   neutral_offset   deg      the experiment's neutral internal-external
 *                             rotation is mis-registered by a constant angle:
 *                             measured = model + value for IR, model - value
 *                             for ER (value > 0: the recorded neutral lies in
 *                             external rotation of the true one, so IR reads
 *                             larger and ER smaller). Ad/ab are unaffected.
 *   wrap_radius      mm       the capsule wraps a sphere larger than the head
 *                             (dual-mobility liner, capsule thickness): radius
 *                             used = geometry.wrap_diameter / 2 + value.
 *   matrix_stiffness N*m/deg  the membrane matrix adds an isotropic linear
 *                             rotational stiffness about neutral: the laxity
 *                             solve balances torque = capsule + value * angle
 *                             (angle in the dof's direction), every dof.
 *   torque_offset    N*m      the specimen carries the recorded torque plus
 *                             value in the loading direction of every dof (a
 *                             tare taken under load, friction of the rig or a
 *                             magnitude bias of the torque reading; one value
 *                             shared by the four dofs): the laxity solve
 *                             balances torque + value. A point where
 *                             torque + value <= 0 carries no load in its
 *                             direction: status PST_E_PRELOADED, angle 0.
 *                             A signed bias of one sensor channel (IR reads
 *                             +b, ER -b) is not this effect: it moves IR and
 *                             ER apart like neutral_offset and is not
 *                             separable from it on I-E curves.
 *   pubofemoral      1        flexion-dependent engagement of the
 *                             pubofemoral sectors (3 and 4): their pre-strain
 *                             at flexion f is the params' + value * (1 - f / 90)
 *                             (value > 0: taut in extension, unchanged at
 *                             90 deg; linear in f, so that with the sectors'
 *                             own pre-strains free the anchor flexion is a
 *                             convention). Acts in the capsule itself: the
 *                             capsule of a flexion is built from
 *                             pst_effects_params_at's params.
 *   neck_contact     mm       the capsule wraps the femoral neck: radius of a
 *                             cylinder about the neck axis (the normal of the
 *                             femoral insertion plane) from the head-neck
 *                             junction to that plane; 0 = no contact. The
 *                             implant's neck_diameter_mm / 2 (6 mm nominal) is
 *                             the prosthetic neck; a larger value the capsule's
 *                             thickness or a bony neck. A straight fibre whose
 *                             chord cuts the cylinder takes its geodesic
 *                             (tangent, helix): acts in every solve (laxity,
 *                             pst_effects_capsule_load). An insertion inside
 *                             the cylinder: PST_E_INSIDE from the solve.
 *
 * Ranges (checked, never clamped): PST_EFFECT_*_MIN/MAX below.
 * No heap, no recursion, fixed work (the laxity solve of pst_laxity.h).
 */
#ifndef PST_EFFECTS_H
#define PST_EFFECTS_H

#include "pst_laxity.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pst_effect {
    PST_EFFECT_NONE = 0,
    PST_EFFECT_TWIST = 1,
    PST_EFFECT_NEUTRAL_OFFSET = 2,
    PST_EFFECT_WRAP_RADIUS = 3,
    PST_EFFECT_MATRIX_STIFFNESS = 4,
    PST_EFFECT_TORQUE_OFFSET = 5,
    PST_EFFECT_PUBOFEMORAL = 6,
    PST_EFFECT_NECK_CONTACT = 7
} pst_effect;
#define PST_EFFECT_COUNT 8   /* including PST_EFFECT_NONE; fixed by the model, not an option */

#define PST_EFFECT_TWIST_MIN PST_R(-90.0)
#define PST_EFFECT_TWIST_MAX PST_R(90.0)
#define PST_EFFECT_OFFSET_MIN PST_R(-30.0)
#define PST_EFFECT_OFFSET_MAX PST_R(30.0)
#define PST_EFFECT_WRAP_MIN PST_R(-8.0)
#define PST_EFFECT_WRAP_MAX PST_R(12.0)
#define PST_EFFECT_MATRIX_MIN PST_R(0.0)
#define PST_EFFECT_MATRIX_MAX PST_R(0.5)
#define PST_EFFECT_TORQUE_MIN PST_R(-2.0)
#define PST_EFFECT_TORQUE_MAX PST_R(2.0)
#define PST_EFFECT_PUBOFEMORAL_MIN PST_R(-0.5)
#define PST_EFFECT_PUBOFEMORAL_MAX PST_R(0.5)
#define PST_EFFECT_NECK_MIN PST_R(0.0)
#define PST_EFFECT_NECK_MAX PST_R(20.0)
/* The pubofemoral sectors (0-based indices of sectors 3 and 4) and the
 * flexion at which their engagement change is 0. */
#define PST_EFFECT_PUBOFEMORAL_SECTOR_A 2
#define PST_EFFECT_PUBOFEMORAL_SECTOR_B 3
#define PST_EFFECT_PUBOFEMORAL_ZERO_DEG PST_R(90.0)

/* The effect values; all 0 (the zero value) = the base model.
 * sizeof = 7 * sizeof(pst_real). */
typedef struct pst_effects {
    pst_real twist_deg;              /* added to params.twist_deg */
    pst_real neutral_offset_deg;     /* IE neutral mis-registration, sign above */
    pst_real wrap_radius_mm;         /* added to the wrapped sphere's radius */
    pst_real matrix_stiffness_Nm_deg;/* isotropic rotational stiffness, >= 0 */
    pst_real torque_offset_Nm;       /* added to the applied torque, every dof */
    pst_real pubofemoral;            /* sectors 3-4 pre-strain change at 0 deg flexion */
    pst_real neck_contact_mm;        /* neck cylinder radius, 0 = no neck contact */
} pst_effects;

/* All zero. */
void pst_effects_zero(pst_effects *fx);

/* PST_OK, PST_E_NULL, PST_E_NONFINITE or PST_E_RANGE. */
PST_NODISCARD int pst_effects_check(const pst_effects *fx);

/* Value of one effect into *value; set one (the value is not range-checked
 * here). Both: PST_E_NULL, PST_E_ARG for an invalid id or PST_EFFECT_NONE
 * (*value untouched). */
PST_NODISCARD int pst_effects_get(const pst_effects *fx, int effect, pst_real *value);
PST_NODISCARD int pst_effects_set(pst_effects *fx, int effect, pst_real value);

/* "none", "twist", "neutral_offset", "wrap_radius", "matrix_stiffness",
 * "torque_offset", "pubofemoral", "neck_contact"; NULL
 * for an invalid id. pst_effect_from_name returns the id or -1. */
const char *pst_effect_name(int effect);
const char *pst_effect_unit(int effect);
int pst_effect_from_name(const char *name);

/* The capsule parameters and geometry with the twist and wrap-radius effects
 * applied (the pubofemoral engagement depends on the flexion:
 * pst_effects_params_at; the others act in the laxity solve). In place is
 * supported: params_out == params and/or geometry_out == geometry; any other
 * overlap of the outputs with the inputs or each other is PST_E_ARG (nothing
 * written).
 * Errors: NULL, pst_effects_check's, PST_E_RANGE when the resulting twist or
 * wrap diameter leaves the capsule's range. */
PST_NODISCARD int pst_effects_apply(const pst_capsule_params *params, const pst_geometry *geometry,
                                    const pst_effects *fx, pst_capsule_params *params_out,
                                    pst_geometry *geometry_out);

/* The params at a flexion with the pubofemoral engagement of *fx (fx NULL or
 * its engagement 0: a copy). out may alias params. Errors: PST_E_NULL,
 * pst_effects_check's, PST_E_NONFINITE (flexion), PST_E_RANGE when a
 * resulting pre-strain leaves [PST_PRESTRAIN_MIN, PST_PRESTRAIN_MAX]. */
PST_NODISCARD int pst_effects_params_at(const pst_capsule_params *params, const pst_effects *fx,
                                        pst_real flexion_deg, pst_capsule_params *out);

/* Sign of the neutral offset in a dof's measured angle: +1 IR, -1 ER; 0 for ad/ab and
 * for any other value (a documented sentinel: the offset enters no other dof). */
pst_real pst_effects_offset_sign(int dof);

/*
 * pst_laxity_curve with the neutral-offset, matrix-stiffness, torque-offset and
 * neck-contact effects of *fx (the capsule already built with pst_effects_apply's geometry
 * and, at this flexion, pst_effects_params_at's params): the rotation theta
 * balancing torque + torque_offset = capsule(theta) + k_m theta, reported as
 * theta + offset_sign(dof) * neutral_offset. Same work, statuses and errors as
 * pst_laxity_curve (plus PST_E_PRELOADED where torque + torque_offset <= 0);
 * fx NULL = the base model.
 */
PST_NODISCARD int pst_effects_laxity_curve(const pst_capsule *capsule, const pst_effects *fx,
                                           pst_dof dof, pst_real flexion_deg,
                                           const pst_real *torques_Nm, unsigned n,
                                           pst_real *angles_deg, int *status);

/* pst_capsule_load_at with the neck contact of *fx (fx NULL or its
 * neck_contact_mm 0: pst_capsule_load_at exactly; the other effects do not act
 * in a capsule load). Errors: pst_capsule_load_at's, pst_effects_check's,
 * PST_E_INSIDE (an insertion inside the neck cylinder). */
PST_NODISCARD int pst_effects_capsule_load(const pst_capsule *capsule, const pst_effects *fx,
                                           const pst_pose *pose, pst_capsule_load *load);

/* The 40 Chapter-4 metrics with the effects (see pst_laxity_metrics_eval).
 * PST_E_ARG when fx carries a pubofemoral engagement (one capsule cannot hold
 * it at every flexion: build one per flexion with pst_effects_params_at). */
PST_NODISCARD int pst_effects_metrics_eval(const pst_capsule *capsule, const pst_effects *fx,
                                           pst_laxity_metrics *metrics);

#ifdef __cplusplus
}
#endif

#endif /* PST_EFFECTS_H */
