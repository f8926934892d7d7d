/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_knee_effects.h - one-parameter extensions of the reduced knee: three
 * mechanisms a real knee (or a real implantation) has that the base model of
 * pst_knee.h lacks. Each acts in the forward model (the implant, the femoral
 * component's placement, a bundle's pre-strain or the VV reading) and can be fitted beside
 * the ligaments (pst_knee_calibrate_fx). docs/knee-diagnosis.md justifies
 * each and says what the protocol cannot tell apart.
 *
 *   slope        deg  the insert's posterior slope differs from the design
 *                     by value: each compartment's dish is rotated by value
 *                     about the medio-lateral (tibial z) axis through its
 *                     lowest point (value > 0: more posterior slope, the
 *                     anterior rim up). Side-independent in the x-y plane.
 *   joint_line   mm   the femoral component sits value superior of its
 *                     planned position along the femoral y axis (value > 0:
 *                     the joint line raised, a thicker distal resection
 *                     not made up by the component); added to any
 *                     realignment's translation.
 *   pcl_flexion  1    the PCL bundles' (AL and PM) pre-strain changes with
 *                     flexion: shift at flexion f = value * f / 90 (value > 0:
 *                     tighter in flexion). Linear in f, so with the bundles'
 *                     own pre-strains free the anchor flexion is a convention.
 *   vv_offset    deg  every VV reading is value too valgus (value > 0; the
 *                     navigation's VV zero mis-registered): added to the VV
 *                     response, the knee itself unchanged.
 *
 * Ranges (checked, never clamped): PST_KNEE_EFFECT_*_MAX below (symmetric).
 * No heap, no recursion, fixed work.
 */
#ifndef PST_KNEE_EFFECTS_H
#define PST_KNEE_EFFECTS_H

#include "pst_config.h"
#include "pst_status.h"
#include "pst_knee.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pst_knee_effect {
    PST_KNEE_EFFECT_NONE = 0,
    PST_KNEE_EFFECT_SLOPE = 1,
    PST_KNEE_EFFECT_JOINT_LINE = 2,
    PST_KNEE_EFFECT_PCL_FLEXION = 3,
    PST_KNEE_EFFECT_VV_OFFSET = 4
} pst_knee_effect;
#define PST_KNEE_EFFECT_COUNT 5 /* including NONE; fixed by the model */

#define PST_KNEE_EFFECT_SLOPE_MAX PST_R(10.0)      /* deg */
#define PST_KNEE_EFFECT_JOINT_LINE_MAX PST_R(8.0)  /* mm */
#define PST_KNEE_EFFECT_PCL_FLEXION_MAX PST_R(0.1) /* pre-strain per 90 deg */
#define PST_KNEE_EFFECT_VV_OFFSET_MAX PST_R(5.0)   /* deg */
#define PST_KNEE_EFFECT_PCL_ZERO_DEG PST_R(90.0)   /* the flexion per unit of pcl_flexion */

/* The effect values; all 0 = the base model. sizeof = 4 * sizeof(pst_real) (32 / 16 B). */
typedef struct pst_knee_effects {
    pst_real slope_deg;
    pst_real joint_line_mm;
    pst_real pcl_flexion;
    pst_real vv_offset_deg;
} pst_knee_effects;

/* All zero (NULL: nothing). */
void pst_knee_effects_zero(pst_knee_effects *fx);

/* PST_OK, PST_E_NULL, PST_E_NONFINITE or PST_E_RANGE. */
PST_NODISCARD int pst_knee_effects_check(const pst_knee_effects *fx);

/* One effect's value (get into *value; set: not range-checked here). Errors:
 * PST_E_NULL, PST_E_ARG for NONE or an unknown id (nothing written). */
PST_NODISCARD int pst_knee_effects_get(const pst_knee_effects *fx, int effect, pst_real *value);
PST_NODISCARD int pst_knee_effects_set(pst_knee_effects *fx, int effect, pst_real value);

/* "none", "slope", "joint_line", "pcl_flexion", "vv_offset" (NULL for an
 * unknown id); units "", "deg", "mm", "1", "deg"; pst_knee_effect_from_name:
 * the id or -1. */
const char *pst_knee_effect_name(int effect);
const char *pst_knee_effect_unit(int effect);
int pst_knee_effect_from_name(const char *name);

/* The implant with the slope effect (out may alias in). Errors: PST_E_NULL,
 * pst_knee_effects_check's. */
PST_NODISCARD int pst_knee_effects_implant(const pst_knee_implant *in, const pst_knee_effects *fx,
                                           pst_knee_implant *out);

/* The joint-line effect on a knee whose implant is set (after
 * pst_knee_set_implant or pst_knee_realign, which reset the placement).
 * Errors: PST_E_NULL, pst_knee_effects_check's. */
PST_NODISCARD int pst_knee_effects_place(pst_knee *knee, const pst_knee_effects *fx);

/* The pre-strain shift the effects add to a bundle of `structure` at
 * `flexion` degrees into *shift (0 for structures the effects do not touch).
 * Errors: PST_E_NULL, pst_knee_effects_check's, PST_E_NONFINITE (flexion). */
PST_NODISCARD int pst_knee_effects_shift(const pst_knee_effects *fx, int structure, pst_real flexion,
                                         pst_real *shift);

#ifdef __cplusplus
}
#endif

#endif /* PST_KNEE_EFFECTS_H */
