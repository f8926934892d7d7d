/* SPDX-License-Identifier: BSD-3-Clause */
/* effects.c - the knee's one-parameter extensions (pst_knee_effects.h). */
#include <string.h>

#include "core/core.h"
#include "pst_knee_effects.h"

static const char *const knee_effect_names[PST_KNEE_EFFECT_COUNT] = {"none", "slope", "joint_line", "pcl_flexion",
                                                                       "vv_offset"};
static const char *const knee_effect_units[PST_KNEE_EFFECT_COUNT] = {"", "deg", "mm", "1", "deg"};

void pst_knee_effects_zero(pst_knee_effects *fx)
{
    if (fx != NULL) fx->slope_deg = fx->joint_line_mm = fx->pcl_flexion = fx->vv_offset_deg = PST_R(0.0);
}

int pst_knee_effects_check(const pst_knee_effects *fx)
{
    if (fx == NULL) return PST_E_NULL;
    if (!pst_is_finite(fx->slope_deg) || !pst_is_finite(fx->joint_line_mm) || !pst_is_finite(fx->pcl_flexion) ||
        !pst_is_finite(fx->vv_offset_deg))
        return PST_E_NONFINITE;
    if (PST_M(fabs)(fx->slope_deg) > PST_KNEE_EFFECT_SLOPE_MAX ||
        PST_M(fabs)(fx->joint_line_mm) > PST_KNEE_EFFECT_JOINT_LINE_MAX ||
        PST_M(fabs)(fx->pcl_flexion) > PST_KNEE_EFFECT_PCL_FLEXION_MAX ||
        PST_M(fabs)(fx->vv_offset_deg) > PST_KNEE_EFFECT_VV_OFFSET_MAX)
        return PST_E_RANGE;
    return PST_OK;
}

static pst_real *field(pst_knee_effects *fx, int effect)
{
    if (effect == PST_KNEE_EFFECT_SLOPE) return &fx->slope_deg;
    if (effect == PST_KNEE_EFFECT_JOINT_LINE) return &fx->joint_line_mm;
    if (effect == PST_KNEE_EFFECT_PCL_FLEXION) return &fx->pcl_flexion;
    if (effect == PST_KNEE_EFFECT_VV_OFFSET) return &fx->vv_offset_deg;
    return NULL;
}

int pst_knee_effects_get(const pst_knee_effects *fx, int effect, pst_real *value)
{
    pst_knee_effects copy;
    const pst_real *f;
    if (fx == NULL || value == NULL) return PST_E_NULL;
    copy = *fx;
    if ((f = field(&copy, effect)) == NULL) return PST_E_ARG;
    *value = *f;
    return PST_OK;
}

int pst_knee_effects_set(pst_knee_effects *fx, int effect, pst_real value)
{
    pst_real *f;
    if (fx == NULL) return PST_E_NULL;
    if ((f = field(fx, effect)) == NULL) return PST_E_ARG;
    *f = value;
    return PST_OK;
}

const char *pst_knee_effect_name(int effect)
{
    return effect >= 0 && effect < PST_KNEE_EFFECT_COUNT ? knee_effect_names[effect] : NULL;
}

const char *pst_knee_effect_unit(int effect)
{
    return effect >= 0 && effect < PST_KNEE_EFFECT_COUNT ? knee_effect_units[effect] : NULL;
}

int pst_knee_effect_from_name(const char *name)
{
    int k;
    if (name == NULL) return -1;
    for (k = 0; k < PST_KNEE_EFFECT_COUNT; k++) /* bound: PST_KNEE_EFFECT_COUNT */
        if (strcmp(name, knee_effect_names[k]) == 0) return k;
    return -1;
}

int pst_knee_effects_implant(const pst_knee_implant *in, const pst_knee_effects *fx, pst_knee_implant *out)
{
    pst_real a, c, s;
    int k, rc;
    if (in == NULL || out == NULL) return PST_E_NULL;
    if ((rc = pst_knee_effects_check(fx)) != PST_OK) return rc;
    if (out != in) *out = *in;
    if (fx->slope_deg == PST_R(0.0)) return PST_OK;
    a = fx->slope_deg * PST_DEG;
    c = PST_M(cos)(a);
    s = PST_M(sin)(a);
    for (k = 0; k < 2; k++) { /* the dish centre about its lowest point: (0, R) -> (-R s, R c) */
        pst_knee_compartment *m = &out->compartment[k];
        pst_real r = m->insert_radius;
        m->insert_centre[0] -= r * s;
        m->insert_centre[1] -= r * (PST_R(1.0) - c);
    }
    return PST_OK;
}

int pst_knee_effects_place(pst_knee *knee, const pst_knee_effects *fx)
{
    int rc;
    if (knee == NULL) return PST_E_NULL;
    if ((rc = pst_knee_effects_check(fx)) != PST_OK) return rc;
    knee->component.translation[1] += fx->joint_line_mm;
    return PST_OK;
}

int pst_knee_effects_shift(const pst_knee_effects *fx, int structure, pst_real flexion, pst_real *shift)
{
    int rc;
    if (shift == NULL) return PST_E_NULL;
    if ((rc = pst_knee_effects_check(fx)) != PST_OK) return rc;
    if (!pst_is_finite(flexion)) return PST_E_NONFINITE;
    *shift = PST_R(0.0);
    if (structure == PST_KNEE_PCL_AL || structure == PST_KNEE_PCL_PM)
        *shift = fx->pcl_flexion * flexion / PST_KNEE_EFFECT_PCL_ZERO_DEG;
    return PST_OK;
}
