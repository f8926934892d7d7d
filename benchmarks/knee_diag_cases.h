/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * knee_diag_cases.h - the knee diagnosis's hidden-effect cases, shared by
 * tests/test_knee_diagnose.c and benchmarks/bench_knee_diagnose.c.
 * Header-only, deterministic from the seed.
 *
 * The protocol of pst knee simulate (study/knee_protocol.h: VV -5..5 N*m at
 * 0/30/60/90 deg, AP -50..50 N at 0/30/60 deg intact and at 0 deg
 * PCL-resected, 88 rows); the rows of a knee (bundles, implant, effects) with
 * Gaussian noise of KDC_NOISE on every row, and optionally a mechanism
 * outside the candidates (struct kdc_outside).
 */
#ifndef PST_KNEE_DIAG_CASES_H
#define PST_KNEE_DIAG_CASES_H

#include <string.h>

#include "pst.h"
#include "knee_protocol.h"
#include "rng.h"

#define KDC_NOISE 0.3 /* deg (VV) and mm (AP), given to the diagnosis */

/* Mechanisms outside the candidate family, added to the simulated rows. */
typedef struct kdc_outside {
    double vv_offset;      /* deg on every VV row: the navigation's VV zero mis-registered */
    double curve_offset;   /* SD of a random offset per curve (protocol x PCL x flexion), deg or mm */
    int outliers;          /* rows given a gross error of +-outlier_size (deg or mm) */
    double outlier_size;
    double mcl_flexion;    /* the superficial MCL's log-stiffness changed by this from 60 deg flexion up */
} kdc_outside;

/* The protocol's rows of the knee (bundles, implant of side 1, effects fx
 * or NULL) with noise and the outside mechanism oof (NULL: none) from rng,
 * into obs; resp and cw scratch; *n the count. PST_OK or the simulation's
 * error. */
static int kdc_rows(const pst_knee_bundle *bundles, unsigned nb, const pst_knee_implant *implant,
                    const pst_knee_effects *fx, const kdc_outside *oof, rng_lcg *rng, pst_knee_observation *obs,
                    unsigned *n, pst_knee_calib_work *cw, pst_real *resp)
{
    static pst_knee_bundle changed[PST_KNEE_MAX_BUNDLES];
    static pst_real resp2[PST_KNEE_CALIB_MAX_OBS];
    double curve[8] = {0};
    unsigned i;
    int rc, k;
    *n = kp_simulate_rows(obs);
    rc = pst_knee_calib_simulate_fx(bundles, nb, implant, 1, fx, obs, *n, cw, resp, NULL);
    if (rc != PST_OK) return rc;
    if (oof != NULL && oof->mcl_flexion != 0.0) { /* rows from 60 deg up from the changed knee */
        for (i = 0; i < nb; i++) {
            changed[i] = bundles[i];
            if (bundles[i].structure == PST_KNEE_MCL_SUPERFICIAL)
                changed[i].stiffness = (pst_real)((double)bundles[i].stiffness * exp(oof->mcl_flexion));
        }
        rc = pst_knee_calib_simulate_fx(changed, nb, implant, 1, fx, obs, *n, cw, resp2, NULL);
        if (rc != PST_OK) return rc;
        for (i = 0; i < *n; i++)
            if (obs[i].flexion_deg >= 60) resp[i] = resp2[i];
    }
    if (oof != NULL)
        for (k = 0; k < 8; k++) curve[k] = oof->curve_offset * rng_lcg_normal(rng);
    for (i = 0; i < *n; i++) {
        double off = 0.0;
        if (oof != NULL) {
            int cell = obs[i].protocol == PST_KNEE_PROTOCOL_VV ? (int)(obs[i].flexion_deg / 30)
                                                               : (obs[i].pcl_resected ? 7 : 4 + (int)(obs[i].flexion_deg / 30));
            off = curve[cell] + (obs[i].protocol == PST_KNEE_PROTOCOL_VV ? oof->vv_offset : 0.0);
        }
        obs[i].response = (pst_real)((double)resp[i] + off + KDC_NOISE * rng_lcg_normal(rng));
    }
    for (k = 0; oof != NULL && k < oof->outliers; k++) { /* distinct rows, every 11th + offset */
        unsigned r = (unsigned)(rng_lcg_uniform(rng) * 8.0) * 11u + (unsigned)(rng_lcg_uniform(rng) * 11.0);
        if (r >= *n) r = *n - 1u;
        obs[r].response += (pst_real)(rng_lcg_uniform(rng) < 0.5 ? -oof->outlier_size : oof->outlier_size);
    }
    return PST_OK;
}

/* The diagnosis's options: the rows' noise, given. */
static void kdc_options(pst_knee_diag_options *opt)
{
    opt->noise_vv_deg = (pst_real)KDC_NOISE;
    opt->noise_ap_mm = (pst_real)KDC_NOISE;
}

#endif /* PST_KNEE_DIAG_CASES_H */
