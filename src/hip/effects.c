/* SPDX-License-Identifier: BSD-3-Clause */
/* effects.c - one-parameter extensions of the base model (pst_effects.h). */
#include <string.h>

#include "hip/hip.h"

static const char *const effect_names[PST_EFFECT_COUNT] = {
    "none", "twist", "neutral_offset", "wrap_radius", "matrix_stiffness", "torque_offset",
    "pubofemoral", "neck_contact"};
static const char *const effect_units[PST_EFFECT_COUNT] = {"",        "deg", "deg", "mm",
                                                           "N*m/deg", "N*m", "1",   "mm"};

void pst_effects_zero(pst_effects *fx)
{
    if (fx == NULL) return;
    fx->twist_deg = PST_R(0.0);
    fx->neutral_offset_deg = PST_R(0.0);
    fx->wrap_radius_mm = PST_R(0.0);
    fx->matrix_stiffness_Nm_deg = PST_R(0.0);
    fx->torque_offset_Nm = PST_R(0.0);
    fx->pubofemoral = PST_R(0.0);
    fx->neck_contact_mm = PST_R(0.0);
}

int pst_effects_check(const pst_effects *fx)
{
    if (fx == NULL) return PST_E_NULL;
    if (!pst_is_finite(fx->twist_deg) || !pst_is_finite(fx->neutral_offset_deg) ||
        !pst_is_finite(fx->wrap_radius_mm) || !pst_is_finite(fx->matrix_stiffness_Nm_deg) ||
        !pst_is_finite(fx->torque_offset_Nm) || !pst_is_finite(fx->pubofemoral) ||
        !pst_is_finite(fx->neck_contact_mm))
        return PST_E_NONFINITE;
    if (fx->twist_deg < PST_EFFECT_TWIST_MIN || fx->twist_deg > PST_EFFECT_TWIST_MAX ||
        fx->neutral_offset_deg < PST_EFFECT_OFFSET_MIN ||
        fx->neutral_offset_deg > PST_EFFECT_OFFSET_MAX || fx->wrap_radius_mm < PST_EFFECT_WRAP_MIN ||
        fx->wrap_radius_mm > PST_EFFECT_WRAP_MAX ||
        fx->matrix_stiffness_Nm_deg < PST_EFFECT_MATRIX_MIN ||
        fx->matrix_stiffness_Nm_deg > PST_EFFECT_MATRIX_MAX ||
        fx->torque_offset_Nm < PST_EFFECT_TORQUE_MIN || fx->torque_offset_Nm > PST_EFFECT_TORQUE_MAX ||
        fx->pubofemoral < PST_EFFECT_PUBOFEMORAL_MIN || fx->pubofemoral > PST_EFFECT_PUBOFEMORAL_MAX ||
        fx->neck_contact_mm < PST_EFFECT_NECK_MIN || fx->neck_contact_mm > PST_EFFECT_NECK_MAX)
        return PST_E_RANGE;
    return PST_OK;
}

int pst_effects_get(const pst_effects *fx, int effect, pst_real *value)
{
    if (fx == NULL || value == NULL) return PST_E_NULL;
    switch (effect) {
    case PST_EFFECT_TWIST: *value = fx->twist_deg; break;
    case PST_EFFECT_NEUTRAL_OFFSET: *value = fx->neutral_offset_deg; break;
    case PST_EFFECT_WRAP_RADIUS: *value = fx->wrap_radius_mm; break;
    case PST_EFFECT_MATRIX_STIFFNESS: *value = fx->matrix_stiffness_Nm_deg; break;
    case PST_EFFECT_TORQUE_OFFSET: *value = fx->torque_offset_Nm; break;
    case PST_EFFECT_PUBOFEMORAL: *value = fx->pubofemoral; break;
    case PST_EFFECT_NECK_CONTACT: *value = fx->neck_contact_mm; break;
    default: return PST_E_ARG;
    }
    return PST_OK;
}

int pst_effects_set(pst_effects *fx, int effect, pst_real value)
{
    if (fx == NULL) return PST_E_NULL;
    switch (effect) {
    case PST_EFFECT_TWIST: fx->twist_deg = value; break;
    case PST_EFFECT_NEUTRAL_OFFSET: fx->neutral_offset_deg = value; break;
    case PST_EFFECT_WRAP_RADIUS: fx->wrap_radius_mm = value; break;
    case PST_EFFECT_MATRIX_STIFFNESS: fx->matrix_stiffness_Nm_deg = value; break;
    case PST_EFFECT_TORQUE_OFFSET: fx->torque_offset_Nm = value; break;
    case PST_EFFECT_PUBOFEMORAL: fx->pubofemoral = value; break;
    case PST_EFFECT_NECK_CONTACT: fx->neck_contact_mm = value; break;
    default: return PST_E_ARG;
    }
    return PST_OK;
}

const char *pst_effect_name(int effect)
{
    if (effect < 0 || effect >= PST_EFFECT_COUNT) return NULL;
    return effect_names[effect];
}

const char *pst_effect_unit(int effect)
{
    if (effect < 0 || effect >= PST_EFFECT_COUNT) return NULL;
    return effect_units[effect];
}

int pst_effect_from_name(const char *name)
{
    int e;
    if (name == NULL) return -1;
    for (e = 0; e < PST_EFFECT_COUNT; e++) /* bound: PST_EFFECT_COUNT */
        if (strcmp(name, effect_names[e]) == 0) return e;
    return -1;
}

int pst_effects_apply(const pst_capsule_params *params, const pst_geometry *geometry,
                      const pst_effects *fx, pst_capsule_params *params_out,
                      pst_geometry *geometry_out)
{
    pst_real twist, diameter;
    int rc;
    if (params == NULL || geometry == NULL || params_out == NULL || geometry_out == NULL)
        return PST_E_NULL;
    /* in place (params_out == params, geometry_out == geometry) is supported; other overlaps not */
    if ((params_out != params && PST_OVERLAP(params_out, params)) || PST_OVERLAP(params_out, geometry) ||
        PST_OVERLAP(params_out, fx) || (geometry_out != geometry && PST_OVERLAP(geometry_out, geometry)) ||
        PST_OVERLAP(geometry_out, params) || PST_OVERLAP(geometry_out, fx) || PST_OVERLAP(geometry_out, params_out))
        return PST_E_ARG;
    if ((rc = pst_effects_check(fx)) != PST_OK) return rc;
    if (!pst_is_finite(params->twist_deg) || !pst_is_finite(geometry->wrap_diameter))
        return PST_E_NONFINITE;
    twist = params->twist_deg + fx->twist_deg;
    diameter = geometry->wrap_diameter + PST_R(2.0) * fx->wrap_radius_mm;
    if (twist < -PST_TWIST_MAX_DEG || twist > PST_TWIST_MAX_DEG) return PST_E_RANGE;
    if (diameter < PST_WRAP_DIAMETER_MIN || diameter > PST_WRAP_DIAMETER_MAX) return PST_E_RANGE;
    if (params_out != params) *params_out = *params;
    if (geometry_out != geometry) *geometry_out = *geometry;
    params_out->twist_deg = twist;
    geometry_out->wrap_diameter = diameter;
    return PST_OK;
}

int pst_effects_params_at(const pst_capsule_params *params, const pst_effects *fx,
                          pst_real flexion_deg, pst_capsule_params *out)
{
    static const int sector[2] = {PST_EFFECT_PUBOFEMORAL_SECTOR_A, PST_EFFECT_PUBOFEMORAL_SECTOR_B};
    pst_real dp, pre[2];
    int k, rc;
    if (params == NULL || out == NULL) return PST_E_NULL;
    if (fx != NULL && (rc = pst_effects_check(fx)) != PST_OK) return rc;
    if (!pst_is_finite(flexion_deg)) return PST_E_NONFINITE;
    if (fx == NULL || fx->pubofemoral == PST_R(0.0)) {
        if (out != params) *out = *params;
        return PST_OK;
    }
    dp = fx->pubofemoral * (PST_R(1.0) - flexion_deg / PST_EFFECT_PUBOFEMORAL_ZERO_DEG);
    for (k = 0; k < 2; k++) { /* both checked before *out is written: a rejected call leaves it untouched */
        pre[k] = params->prestrain[sector[k]] + dp;
        if (!pst_is_finite(pre[k])) return PST_E_NONFINITE;
        if (pre[k] < PST_PRESTRAIN_MIN || pre[k] > PST_PRESTRAIN_MAX) return PST_E_RANGE;
    }
    if (out != params) *out = *params;
    for (k = 0; k < 2; k++) out->prestrain[sector[k]] = pre[k];
    return PST_OK;
}

pst_real pst_effects_offset_sign(int dof)
{
    if (dof == PST_DOF_IR) return PST_R(1.0);
    if (dof == PST_DOF_ER) return PST_R(-1.0);
    return PST_R(0.0);
}

/* Points per solve of a torque-offset curve (the shifted torques on the stack). */
#define OFFSET_CHUNK 16u

/* The curve with the applied torques shifted by the torque offset: chunks of
 * OFFSET_CHUNK shifted torques, a point carrying no load (torque + offset <= 0)
 * preloaded. */
static int shifted_curve(const pst_capsule *cap, const pst_effects *fx, pst_dof dof,
                         pst_real flexion_deg, const pst_real *torques, unsigned n,
                         pst_real *angles, int *status)
{
    unsigned i0, i;
    int rc;
    /* every check before the first write: a rejected call leaves angles and status untouched */
    if ((rc = pst_laxity_curve_args(cap, dof, flexion_deg, torques, n, angles, status)) != PST_OK) return rc;
    for (i = 0; i < n; i++) /* bound: n <= PST_CURVE_MAX_POINTS */
        if (torques[i] + fx->torque_offset_Nm > PST_TORQUE_MAX_NM) return PST_E_RANGE;
    for (i0 = 0; i0 < n; i0 += OFFSET_CHUNK) { /* bound: n / OFFSET_CHUNK + 1 */
        pst_real tq[OFFSET_CHUNK], an[OFFSET_CHUNK];
        int st[OFFSET_CHUNK];
        unsigned idx[OFFSET_CHUNK], m = 0, k;
        for (i = i0; i < n && i < i0 + OFFSET_CHUNK; i++) {
            pst_real t = torques[i] + fx->torque_offset_Nm;
            angles[i] = PST_R(0.0);
            status[i] = PST_E_PRELOADED;
            if (!(t > PST_R(0.0))) continue;
            tq[m] = t;
            idx[m++] = i;
        }
        if (m == 0) continue;
        rc = pst_effects_curve_shifted(cap, fx, dof, flexion_deg, tq, m, an, st);
        if (rc != PST_OK) return rc;
        for (k = 0; k < m; k++) {
            angles[idx[k]] = an[k];
            status[idx[k]] = st[k];
        }
    }
    return PST_OK;
}

int pst_effects_curve_shifted(const pst_capsule *cap, const pst_effects *fx, pst_dof dof,
                              pst_real flexion_deg, const pst_real *torques, unsigned n,
                              pst_real *angles, int *status)
{
    pst_real off = fx->neutral_offset_deg * pst_effects_offset_sign((int)dof);
    unsigned i;
    int rc = pst_laxity_curve_neck(cap, dof, flexion_deg, fx->matrix_stiffness_Nm_deg,
                                   fx->neck_contact_mm, torques, n, angles, status);
    if (rc != PST_OK) return rc;
    PST_ASSERT(n <= PST_CURVE_MAX_POINTS); /* pst_laxity_curve_neck returned PST_OK */
    for (i = 0; i < n; i++) /* bound: n <= PST_CURVE_MAX_POINTS */
        if (status[i] == PST_OK) angles[i] += off;
    return PST_OK;
}

int pst_effects_or_zero(const pst_effects **fx, pst_effects *zero)
{
    if (*fx != NULL) return pst_effects_check(*fx);
    pst_effects_zero(zero);
    *fx = zero;
    return PST_OK;
}

int pst_effects_laxity_curve(const pst_capsule *cap, const pst_effects *fx, pst_dof dof,
                             pst_real flexion_deg, const pst_real *torques, unsigned n,
                             pst_real *angles, int *status)
{
    pst_effects zero;
    int rc;
    if ((rc = pst_effects_or_zero(&fx, &zero)) != PST_OK) return rc;
    if (fx->torque_offset_Nm != PST_R(0.0))
        return shifted_curve(cap, fx, dof, flexion_deg, torques, n, angles, status);
    return pst_effects_curve_shifted(cap, fx, dof, flexion_deg, torques, n, angles, status);
}

int pst_effects_capsule_load(const pst_capsule *cap, const pst_effects *fx, const pst_pose *pose,
                             pst_capsule_load *load)
{
    pst_neck nk;
    int rc;
    if (cap == NULL || pose == NULL || load == NULL) return PST_E_NULL;
    if (fx == NULL || fx->neck_contact_mm == PST_R(0.0)) return pst_capsule_load_at(cap, pose, load);
    if (PST_OVERLAP(load, cap) || PST_OVERLAP(load, pose) || PST_OVERLAP(load, fx)) return PST_E_ARG;
    if ((rc = pst_effects_check(fx)) != PST_OK) return rc;
    if (cap->ready != PST_CAPSULE_READY) return PST_E_ARG;
    if ((rc = pst_neck_of(cap, fx->neck_contact_mm, &nk)) != PST_OK) return rc;
    return pst_capsule_load_neck(cap, &nk, pose, load);
}

int pst_effects_metrics_eval(const pst_capsule *cap, const pst_effects *fx, pst_laxity_metrics *m)
{
    int d, f, rc;
    if (cap == NULL || m == NULL) return PST_E_NULL;
    if (PST_OVERLAP(m, cap) || PST_OVERLAP(m, fx)) return PST_E_ARG;
    if (fx != NULL && (rc = pst_effects_check(fx)) != PST_OK) return rc;
    if (fx != NULL && fx->pubofemoral != PST_R(0.0)) return PST_E_ARG; /* a capsule per flexion */
    for (d = 0; d < PST_DOF_COUNT; d++) {
        for (f = 0; f < PST_METRIC_FLEXIONS; f++) {
            int idx = (d * PST_METRIC_FLEXIONS + f) * PST_METRIC_TORQUES;
            rc = pst_effects_laxity_curve(cap, fx, (pst_dof)d, pst_metric_flexion_deg[f],
                                          pst_metric_torque_Nm, PST_METRIC_TORQUES,
                                          &m->angle_deg[idx], &m->status[idx]);
            if (rc != PST_OK) return rc;
        }
    }
    return PST_OK;
}
