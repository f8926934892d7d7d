/*
 * diag_cases.h - hidden-effect cases for the diagnose test and benchmark
 * (the design sizes of the diagnosis study). Header-only, deterministic from the seed.
 *
 * A case: a Table 4.2 specimen (pop_mc_specimen of the study library: normal,
 * truncated at +-1.96 SD) on the nominal geometry with a 32 mm head, one effect
 * or none, chosen uniformly (or forced), of a size drawn uniformly from the
 * design range (twist 15-30 deg and neutral offset 3-8 deg either way, wrap
 * radius +3 to +6 mm, matrix stiffness 0.02-0.06 N*m/deg),
 * rotation noise of SD uniform in 0.2-0.5 deg, internal-external curves at
 * 0/30/60/90 deg flexion with torques 0.5-5 N*m in 0.5 steps, with the
 * ad-abduction curves too when adab (80 or 160 points). Points the specimen
 * does not reach are dropped.
 */
#ifndef PST_DIAG_CASES_H
#define PST_DIAG_CASES_H

#include <math.h>
#include <stdint.h>

#include "population.h"
#include "pst.h"
#include "rng.h"

/* The geometry of every case: the nominal one with a 32 mm head (so that a
 * wrap radius 3-6 mm larger, 38-44 mm, still clears the rim). */
#define DC_HEAD_MM 32.0
static double dc_head_mm = DC_HEAD_MM;       /* a study may change these two */
static double dc_wrap_max_mm = 6.0;          /* wrap radius drawn from [3, dc_wrap_max_mm] */
static void dc_geometry(pst_geometry *g)
{
    pst_geometry_nominal(g);
    g->wrap_diameter = (pst_real)dc_head_mm;
}

typedef struct dc_case {
    pst_capsule_params truth;
    pst_effects fx;
    int effect;
    double size;
    double noise;
    int adab;
    unsigned n;
    pst_observation obs[PST_CALIB_MAX_OBS];
} dc_case;

/* effect < 0: drawn uniformly from the five (none included); adab < 0: drawn. */
static int dc_make(uint64_t seed, int effect, int adab, dc_case *c)
{
    static const double flex[4] = {0.0, 30.0, 60.0, 90.0};
    static pst_capsule cap;
    pst_geometry g;
    pst_observation pts[PST_CALIB_MAX_OBS];
    pst_real ang[PST_CALIB_MAX_OBS];
    int st[PST_CALIB_MAX_OBS], d, f, t, rc;
    unsigned i, m = 0;
    rng_lcg r;
    double sign;
    rng_lcg_seed(&r, seed);
    pop_mc_specimen(&r, &c->truth);
    c->effect = effect >= 0 ? effect : (int)(rng_lcg_uniform(&r) * PST_EFFECT_COUNT) % PST_EFFECT_COUNT;
    sign = rng_lcg_uniform(&r) < 0.5 ? -1.0 : 1.0;
    pst_effects_zero(&c->fx);
    switch (c->effect) {
    case PST_EFFECT_TWIST: c->size = sign * (15.0 + 15.0 * rng_lcg_uniform(&r)); break;
    case PST_EFFECT_NEUTRAL_OFFSET: c->size = sign * (3.0 + 5.0 * rng_lcg_uniform(&r)); break;
    case PST_EFFECT_WRAP_RADIUS: c->size = 3.0 + (dc_wrap_max_mm - 3.0) * rng_lcg_uniform(&r); break;
    case PST_EFFECT_MATRIX_STIFFNESS: c->size = 0.02 + 0.04 * rng_lcg_uniform(&r); break;
    default: c->size = 0.0; (void)rng_lcg_uniform(&r); break;
    }
    if (c->effect != PST_EFFECT_NONE &&
        pst_effects_set(&c->fx, c->effect, (pst_real)c->size) != PST_OK)
        return -1;
    c->noise = 0.2 + 0.3 * rng_lcg_uniform(&r);
    c->adab = adab >= 0 ? adab : rng_lcg_uniform(&r) < 0.5;
    for (d = 0; d < (c->adab ? 4 : 2); d++)
        for (f = 0; f < 4; f++)
            for (t = 1; t <= 10; t++) {
                pts[m].dof = d;
                pts[m].flexion_deg = (pst_real)flex[f];
                pts[m].torque_Nm = (pst_real)(0.5 * t);
                pts[m].angle_deg = PST_R(0.0);
                m++;
            }
    dc_geometry(&g);
    rc = pst_effects_predict(&c->truth, &g, &c->fx, PST_SIDE_RIGHT, pts, m, &cap, ang, st);
    if (rc != PST_OK) return -1;
    c->n = 0;
    for (i = 0; i < m; i++) {
        if (st[i] != PST_OK) continue;
        c->obs[c->n] = pts[i];
        c->obs[c->n].angle_deg = (pst_real)((double)ang[i] + c->noise * rng_lcg_normal(&r));
        c->n++;
    }
    return c->n > 20 ? 0 : -1;
}

#endif /* PST_DIAG_CASES_H */
