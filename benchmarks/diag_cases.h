/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * diag_cases.h - hidden-effect cases for the diagnose test and benchmark
 * (the design sizes of the diagnosis study). Header-only, deterministic from the seed.
 *
 * A case: a Table 4.2 specimen (pop_mc_specimen of the study library: normal,
 * truncated at +-1.96 SD) on the nominal geometry with a 32 mm head, one effect
 * or none, chosen uniformly (or forced), of a size drawn uniformly from the
 * design range (twist 15-30 deg and neutral offset 3-8 deg either way, wrap
 * radius +3 to +6 mm, matrix stiffness 0.02-0.06 N*m/deg, torque offset
 * 0.15-0.4 N*m and pubofemoral engagement 0.08-0.16 either way),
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
    /* out-of-family cases (dc_make_oof) only: */
    int mech;                            /* a dc_oof; -1 for dc_make's cases */
    double clean[PST_CALIB_MAX_OBS];     /* noise-free angle with the mechanism */
    double base[PST_CALIB_MAX_OBS];      /* noise-free angle of the truth without it */
    int outlier[PST_CALIB_MAX_OBS];      /* 1 for a row given a gross error */
} dc_case;

/* The measurement grid: IE (and ad-ab when adab) at 0/30/60/90 deg flexion,
 * 0.5-5 N*m in 0.5 steps. Returns the count. */
static unsigned dc_grid(int adab, pst_observation *pts)
{
    static const double flex[4] = {0.0, 30.0, 60.0, 90.0};
    unsigned m = 0;
    int d, f, t;
    for (d = 0; d < (adab ? 4 : 2); d++)
        for (f = 0; f < 4; f++)
            for (t = 1; t <= 10; t++) {
                pts[m].dof = d;
                pts[m].flexion_deg = (pst_real)flex[f];
                pts[m].torque_Nm = (pst_real)(0.5 * t);
                pts[m].angle_deg = PST_R(0.0);
                m++;
            }
    return m;
}

/* effect < 0: drawn uniformly from the five (none included); adab < 0: drawn. */
static int dc_make(uint64_t seed, int effect, int adab, dc_case *c)
{
    static pst_capsule cap;
    pst_geometry g;
    pst_observation pts[PST_CALIB_MAX_OBS];
    pst_real ang[PST_CALIB_MAX_OBS];
    int st[PST_CALIB_MAX_OBS], rc;
    unsigned i, m;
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
    case PST_EFFECT_TORQUE_OFFSET: c->size = sign * (0.15 + 0.25 * rng_lcg_uniform(&r)); break;
    case PST_EFFECT_PUBOFEMORAL: c->size = sign * (0.08 + 0.08 * rng_lcg_uniform(&r)); break;
    /* the nominal femoral insertions lie >= 8.04 mm from the neck axis */
    case PST_EFFECT_NECK_CONTACT: c->size = 4.0 + 3.9 * rng_lcg_uniform(&r); break;
    default: c->size = 0.0; (void)rng_lcg_uniform(&r); break;
    }
    if (c->effect != PST_EFFECT_NONE &&
        pst_effects_set(&c->fx, c->effect, (pst_real)c->size) != PST_OK)
        return -1;
    c->noise = 0.2 + 0.3 * rng_lcg_uniform(&r);
    c->adab = adab >= 0 ? adab : rng_lcg_uniform(&r) < 0.5;
    c->mech = -1;
    m = dc_grid(c->adab, pts);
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

/*
 * Out-of-family cases: a mechanism that was not among the candidates of
 * pst_diagnose, hidden on the same specimens, grid and noise as dc_make. The
 * torque offset, the pubofemoral engagement and the attachment geometry are
 * candidates now (torque_offset, pubofemoral = 2 a with the sectors'
 * pre-strain - a: the same family; geometry, PST_DIAG_GEOMETRY);
 * dc_oof_effect gives the cause each should be named.
 *   torque_offset  the torque sensor reads T while the specimen carries
 *                  T + d, d = +-(0.15-0.4) N*m (kept > 0.05 N*m)
 *   curve_offsets  every (dof, flexion) curve shifted by its own angle,
 *                  normal, SD 1.5-3 deg (re-registration per curve)
 *   pubofemoral    sectors 3-4 (the pubofemoral ligament) tighter in
 *                  extension and slacker in flexion: pre-strain + a (45 - f) / 45
 *                  at flexion f, a = 0.04-0.08; ad-abduction always measured
 *   geometry       the specimen's attachments from shape scores of 1-2 SD
 *                  (two random modes, random sign), diagnosed on the nominal
 *                  geometry (a header that misregisters the shape)
 *   outliers       5 % of the rows (at least 2) off by +-10 deg
 */
enum { DC_OOF_TORQUE_OFFSET, DC_OOF_CURVE_OFFSETS, DC_OOF_PUBOFEMORAL, DC_OOF_GEOMETRY,
       DC_OOF_OUTLIERS, DC_OOF_COUNT };
static const char *const dc_oof_name[DC_OOF_COUNT] = {"torque_offset", "curve_offsets",
                                                      "pubofemoral", "geometry", "outliers"};
static const int dc_oof_effect[DC_OOF_COUNT] = {PST_EFFECT_TORQUE_OFFSET, PST_EFFECT_NONE,
                                                PST_EFFECT_PUBOFEMORAL, PST_DIAG_GEOMETRY,
                                                PST_EFFECT_NONE};

/* noise-free angles of the mechanism into ang/st (base: the truth without it) */
static int dc_oof_clean(rng_lcg *r, int mech, const pst_capsule_params *truth, pst_observation *pts,
                        unsigned m, pst_real *ang, int *st, double *size)
{
    static pst_capsule cap;
    static pst_observation shifted[PST_CALIB_MAX_OBS];
    static pst_real a2[PST_CALIB_MAX_OBS];
    static int s2[PST_CALIB_MAX_OBS];
    pst_geometry g;
    unsigned i;
    int f, rc = PST_OK;
    double sign = rng_lcg_uniform(r) < 0.5 ? -1.0 : 1.0;
    dc_geometry(&g);
    if (mech == DC_OOF_TORQUE_OFFSET) {
        *size = sign * (0.15 + 0.25 * rng_lcg_uniform(r));
        for (i = 0; i < m; i++) {
            shifted[i] = pts[i];
            shifted[i].torque_Nm = (pst_real)fmax(0.05, (double)pts[i].torque_Nm + *size);
        }
        return pst_effects_predict(truth, &g, NULL, PST_SIDE_RIGHT, shifted, m, &cap, ang, st);
    }
    if (mech == DC_OOF_GEOMETRY) {
        pst_real pcs[PST_SHAPE_MODES] = {0, 0, 0, 0};
        int a = (int)(rng_lcg_uniform(r) * 4) % 4, b = (a + 1 + (int)(rng_lcg_uniform(r) * 3)) % 4;
        *size = 1.0 + rng_lcg_uniform(r);
        pcs[a] = (pst_real)(sign * *size);
        pcs[b] = (pst_real)((rng_lcg_uniform(r) < 0.5 ? -1.0 : 1.0) * (1.0 + rng_lcg_uniform(r)));
        if (pst_shape_geometry(pcs, g.wrap_diameter, &g) != PST_OK) return PST_E_RANGE;
        return pst_effects_predict(truth, &g, NULL, PST_SIDE_RIGHT, pts, m, &cap, ang, st);
    }
    rc = pst_effects_predict(truth, &g, NULL, PST_SIDE_RIGHT, pts, m, &cap, ang, st);
    if (rc != PST_OK || mech != DC_OOF_PUBOFEMORAL) {
        if (mech == DC_OOF_CURVE_OFFSETS) *size = 1.5 + 1.5 * rng_lcg_uniform(r);
        return rc;
    }
    *size = 0.04 + 0.04 * rng_lcg_uniform(r);
    for (f = 0; f < 4; f++) {
        pst_capsule_params q = *truth;
        double fl = 30.0 * f;
        q.prestrain[2] += (pst_real)(*size * (45.0 - fl) / 45.0);
        q.prestrain[3] += (pst_real)(*size * (45.0 - fl) / 45.0);
        rc = pst_effects_predict(&q, &g, NULL, PST_SIDE_RIGHT, pts, m, &cap, a2, s2);
        if (rc != PST_OK) return rc;
        for (i = 0; i < m; i++)
            if ((double)pts[i].flexion_deg == fl) {
                ang[i] = a2[i];
                st[i] = s2[i];
            }
    }
    return PST_OK;
}

static int dc_make_oof(uint64_t seed, int mech, int adab, dc_case *c)
{
    static pst_capsule cap;
    pst_geometry g;
    pst_observation pts[PST_CALIB_MAX_OBS];
    pst_real ang[PST_CALIB_MAX_OBS], ang0[PST_CALIB_MAX_OBS];
    int st[PST_CALIB_MAX_OBS], st0[PST_CALIB_MAX_OBS];
    double curve_off[4][4];
    unsigned i, m, want;
    int d, f;
    rng_lcg r;
    rng_lcg_seed(&r, seed ^ 0x5bd1e995u);
    pop_mc_specimen(&r, &c->truth);
    c->effect = PST_EFFECT_NONE;
    c->mech = mech;
    pst_effects_zero(&c->fx);
    c->noise = 0.2 + 0.3 * rng_lcg_uniform(&r);
    c->adab = mech == DC_OOF_PUBOFEMORAL ? 1 : (adab >= 0 ? adab : rng_lcg_uniform(&r) < 0.5);
    m = dc_grid(c->adab, pts);
    dc_geometry(&g);
    if (pst_effects_predict(&c->truth, &g, NULL, PST_SIDE_RIGHT, pts, m, &cap, ang0, st0) != PST_OK)
        return -1;
    if (dc_oof_clean(&r, mech, &c->truth, pts, m, ang, st, &c->size) != PST_OK) return -1;
    for (d = 0; d < 4; d++)
        for (f = 0; f < 4; f++) curve_off[d][f] = c->size * rng_lcg_normal(&r);
    c->n = 0;
    for (i = 0; i < m; i++) {
        double a = (double)ang[i];
        if (st[i] != PST_OK || st0[i] != PST_OK) continue;
        if (mech == DC_OOF_CURVE_OFFSETS) a += curve_off[pts[i].dof][(int)(pts[i].flexion_deg / 30)];
        c->obs[c->n] = pts[i];
        c->clean[c->n] = a;
        c->base[c->n] = (double)ang0[i];
        c->outlier[c->n] = 0;
        c->obs[c->n].angle_deg = (pst_real)(a + c->noise * rng_lcg_normal(&r));
        c->n++;
    }
    if (c->n <= 20) return -1;
    if (mech == DC_OOF_OUTLIERS) { /* 5 % of the rows, at least 2, distinct */
        want = c->n / 20 < 2 ? 2 : c->n / 20;
        c->size = 10.0;
        for (i = 0; i < want; i++) {
            unsigned k = (unsigned)(rng_lcg_uniform(&r) * c->n) % c->n;
            while (c->outlier[k]) k = (k + 1) % c->n;
            c->outlier[k] = 1;
            c->obs[k].angle_deg += (pst_real)(rng_lcg_uniform(&r) < 0.5 ? -10.0 : 10.0);
        }
    }
    return 0;
}

#endif /* PST_DIAG_CASES_H */
