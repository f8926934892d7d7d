/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_knee_diagnose.h - what the base knee model gets wrong on measured
 * laxity, and which extension of pst_knee_effects.h explains it: the hip's
 * open-world verdict (adequate / cause / unexplained) for the knee.
 * docs/knee-diagnosis.md describes the method and its measured accuracy.
 *
 * Procedure (fixed work, no heap, caller-owned work):
 *  1. Baseline: the calibration of pst_knee_calibrate on the rows, from the
 *     nominal knee (p parameters: the sum of the steps' n_params).
 *  2. Each candidate (PST_KNEE_DIAG_CANDIDATES: slope, joint_line,
 *     pcl_flexion, vv_offset; candidate c is pst_knee_effect c + 1): pst_knee_calibrate_fx
 *     with that effect fitted, from the nominal knee and the effect at 0
 *     (p + 1 parameters). Then one round of restarts against local minima:
 *     a candidate whose chi2 (3) exceeds the baseline's is fitted again from
 *     the baseline's fit, and a baseline that fails the test (3) again from
 *     the structures of the candidate of least chi2; the better fit is kept.
 *  3. Goodness of fit against the noise: chi2 = sum over rows of (residual /
 *     noise of its protocol)^2 on n - p_eff degrees of freedom and its
 *     upper-tail p (chi-square). p_eff, the parameters the rows determine
 *     beyond their prior, is the sum over the fit's parameters (the effect's
 *     too) of 1 - (SE / prior SD)^2: a parameter the rows do not see keeps
 *     its prior SD and counts 0. The noise: the options' per protocol (a
 *     measured file's # noise_vv_deg / # noise_ap_mm), else assumed
 *     PST_KNEE_CALIB_NOISE_VV_DEG / _AP_MM (noise_source says which). A fit
 *     passes when p >= PST_KNEE_DIAG_ALPHA.
 *  4. Criterion: BIC = chi2 + p ln n (the noise known).
 *  5. Held-out prediction: each interior flexion (strictly between the least
 *     and the largest of the rows, at most PST_KNEE_DIAG_MAX_FOLDS) is left
 *     out in turn; the baseline and the candidate of least BIC are fitted to
 *     the rest (each from its all-data fit) and predict it; the held-out
 *     score is the RMS of (residual / noise) over those rows. Without an
 *     interior flexion: two folds, rows of even and odd index. A fold the
 *     trained model cannot solve counts each of its rows as a miss of
 *     PST_KNEE_CALIB_RESPONSE_MAX.
 *  6. Verdict. cause: the candidate of least BIC, when its BIC is below the
 *     baseline's by more than PST_KNEE_DIAG_BIC_MARGIN, its held-out score
 *     below (1 - PST_KNEE_DIAG_MIN_HELDOUT_GAIN) x the baseline's, its fit
 *     passes (3) and both protocols ask for it (6b). Else adequate when the
 *     baseline passes; else unexplained.
 * 6b. Agreement across the protocols, of a would-be cause: on the VV rows
 *     alone and on the AP rows alone, fitted twice from its all-data fit
 *     (structures free; the effect held at its all-data value, and free);
 *     delta = chi2(held) - chi2(free), the likelihood-ratio test of "this
 *     protocol asks for that value" (1 dof). split_z = sqrt of the larger
 *     delta, signed as (the protocol's own value - the all-data one); the
 *     cause stands when |split_z| < PST_KNEE_DIAG_SPLIT_Z and all four fits
 *     solve (a fit that does not: no cause). Rows of one protocol only: not
 *     tested, split_z 0. An effect that fits one protocol at the other's
 *     expense is refused.
 *     Always reported: the baseline residual per protocol x PCL state x
 *     flexion cell (its chi2: where the misfit lives; the mean of measured -
 *     model and its z against the noise: an offset; the sense from the mean
 *     of (measured - model) x sign(load) over the loaded rows: +1 the model
 *     too stiff, the knee moving further than the model under load, -1 too
 *     lax, 0 within PST_KNEE_DIAG_CELL_Z), and the candidate of least chi2
 *     (closest).
 * Work: at most 2 + 2 * PST_KNEE_DIAG_CANDIDATES + 2 * folds + 4 calibrations, each
 * bounded by pst_knee_calibrate.h (without its next measurement).
 */
#ifndef PST_KNEE_DIAGNOSE_H
#define PST_KNEE_DIAGNOSE_H

#include "pst_config.h"
#include "pst_knee_calibrate.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PST_KNEE_DIAG_CANDIDATES 4
#define PST_KNEE_DIAG_BIC_MARGIN PST_R(10.0)
#define PST_KNEE_DIAG_MIN_HELDOUT_GAIN PST_R(0.10)
#define PST_KNEE_DIAG_ALPHA PST_R(0.01)
#define PST_KNEE_DIAG_CELL_Z PST_R(3.0)
#define PST_KNEE_DIAG_CELLS 24      /* protocol x PCL x flexion cells reported, at most */
#define PST_KNEE_DIAG_MAX_FOLDS 8   /* interior flexions held out, at most */
#define PST_KNEE_DIAG_SPLIT_Z PST_R(3.0) /* |split_z| a cause must stay below */

/* Noise sources of the test. */
#define PST_KNEE_DIAG_NOISE_GIVEN 0
#define PST_KNEE_DIAG_NOISE_ASSUMED 1

/* The verdicts (the hip's pst_diag_verdict values). */
#define PST_KNEE_DIAG_ADEQUATE 0
#define PST_KNEE_DIAG_CAUSE 1
#define PST_KNEE_DIAG_UNEXPLAINED 2

/* One candidate's fit. sizeof = 2 * sizeof(int) + 7 * sizeof(pst_real) (64 / 36 B). */
typedef struct pst_knee_diag_candidate {
    int effect;               /* a pst_knee_effect */
    int status;               /* PST_OK, or the calibration's error (then the rest is 0) */
    pst_real value;           /* the fitted effect, its unit */
    pst_real std_error;
    pst_real chi2, dof, p;    /* dof: n - its own effective parameters (3) */
    pst_real criterion;       /* BIC */
    pst_real heldout;         /* RMS of held-out residual / noise; 0 when not predicted */
} pst_knee_diag_candidate;

/* Zero value = noise assumed. sizeof = 2 * sizeof(pst_real) (16 / 8 B). */
typedef struct pst_knee_diag_options {
    pst_real noise_vv_deg;    /* 0 or [PST_KNEE_CALIB_NOISE_FLOOR, PST_KNEE_CALIB_NOISE_MAX] */
    pst_real noise_ap_mm;
} pst_knee_diag_options;

/* The diagnosis. sizeof (x86-64) = 4112 B double, 2284 B float
 * (tests/test_knee_diagnose.c prints it). */
typedef struct pst_knee_diag_result {
    int verdict;              /* PST_KNEE_DIAG_ADEQUATE, _CAUSE, _UNEXPLAINED */
    int cause;                /* a pst_knee_effect; NONE unless verdict is CAUSE */
    int closest;              /* the candidate of least chi2; NONE when none could be fitted */
    int n_obs, n_params;      /* rows; baseline parameters */
    int folds, heldout_points;
    int noise_source;         /* PST_KNEE_DIAG_NOISE_* */
    int n_cells, worst_cell;  /* worst_cell: largest cell_chi2 / cell_n, -1 when none */
    pst_real noise_vv_deg, noise_ap_mm;
    pst_real effective_params; /* the baseline's parameters the rows determine (3) */
    pst_real baseline_chi2, baseline_dof, baseline_p, baseline_criterion, baseline_heldout;
    pst_real effect_value, effect_std_error; /* of the cause; 0 otherwise */
    pst_real extended_chi2, extended_p;      /* of the cause; = baseline otherwise */
    pst_real split_z;         /* a would-be cause's VV-versus-AP agreement (6b); 0 untested */
    pst_knee_diag_candidate candidate[PST_KNEE_DIAG_CANDIDATES];
    int cell_protocol[PST_KNEE_DIAG_CELLS], cell_pcl[PST_KNEE_DIAG_CELLS];
    int cell_n[PST_KNEE_DIAG_CELLS], cell_sense[PST_KNEE_DIAG_CELLS];
    pst_real cell_flexion_deg[PST_KNEE_DIAG_CELLS];
    pst_real cell_mean[PST_KNEE_DIAG_CELLS];  /* deg or mm, measured - model */
    pst_real cell_z[PST_KNEE_DIAG_CELLS];     /* mean / (noise / sqrt(cell_n)) */
    pst_real cell_chi2[PST_KNEE_DIAG_CELLS];  /* sum of (residual / noise)^2 over the cell's rows */
    pst_real baseline_fitted[PST_KNEE_CALIB_MAX_OBS]; /* the baseline's response per row */
    pst_real extended_fitted[PST_KNEE_CALIB_MAX_OBS]; /* the cause's (= baseline otherwise) */
} pst_knee_diag_result;

/* Caller-owned scratch (contents unspecified after).
 * sizeof (x86-64) = 97952 B double, 52688 B float (tests/test_knee_diagnose.c prints it). */
typedef struct pst_knee_diag_work {
    pst_knee_calib_work calib;
    pst_knee_calib_result fit;
    pst_knee_calib_result all[1 + PST_KNEE_DIAG_CANDIDATES]; /* all-data fits: the folds' starts */
    pst_knee_observation train[PST_KNEE_CALIB_MAX_OBS];
    pst_knee_observation held[PST_KNEE_CALIB_MAX_OBS];
    unsigned held_index[PST_KNEE_CALIB_MAX_OBS];
    int held_mask[PST_KNEE_CALIB_MAX_OBS];          /* 1 for a row some fold holds out */
    pst_knee_bundle applied[PST_KNEE_MAX_BUNDLES];  /* a fold's fitted bundles */
    pst_real pred[2][PST_KNEE_CALIB_MAX_OBS];  /* held-out predictions: baseline, best candidate */
    pst_real resp[PST_KNEE_CALIB_MAX_OBS];
    pst_real fitted[PST_KNEE_DIAG_CANDIDATES][PST_KNEE_CALIB_MAX_OBS]; /* each candidate's response per row */
    pst_knee_diag_result staged;
} pst_knee_diag_work;

/* Diagnose n rows (as pst_knee_calibrate: 1..PST_KNEE_CALIB_MAX_OBS) for a
 * knee given by its bundles, implant and side. Errors: PST_E_NULL; PST_E_ARG
 * (n, an overlap of work or result with the inputs); PST_E_NONFINITE /
 * PST_E_RANGE (an option, *bad = n); the baseline calibration's errors (*bad
 * as there); a candidate's failure is recorded in its status instead. The
 * result is written only on success. bad may be NULL. */
PST_NODISCARD int pst_knee_diagnose(const pst_knee_bundle *bundles, unsigned n_bundles,
                                    const pst_knee_implant *implant, int side,
                                    const pst_knee_observation *obs, unsigned n,
                                    const pst_knee_diag_options *options, pst_knee_diag_work *work,
                                    pst_knee_diag_result *result, unsigned *bad);

#ifdef __cplusplus
}
#endif

#endif /* PST_KNEE_DIAGNOSE_H */
