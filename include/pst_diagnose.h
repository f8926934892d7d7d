/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_diagnose.h - what the base model gets wrong on measured laxity, and which
 * one-parameter extension (pst_effects.h) explains it.
 *
 * Procedure (fixed work bound, no heap, caller-owned work):
 *  1. Baseline: pst_calibrate of the 12 sector parameters from *start.
 *  2. Each candidate extension, PST_DIAG_CANDIDATES of them (twist,
 *     neutral_offset, wrap_radius, matrix_stiffness, torque_offset,
 *     pubofemoral; candidate c is pst_effect c + 1; then the geometry, 2b): the same fit with that
 *     one parameter added (pst_calibrate_options.fit_effect), from *start and
 *     the effect at 0. The twist, when its fit misses by more than
 *     PST_DIAG_RESTART_FACTOR x the noise (step 6's, from the baseline), is
 *     fitted again from the start twist +- PST_DIAG_TWIST_RESTART_DEG; the best
 *     start is kept for its held-out fits too.
 * 2a. Screening (before each candidate's fit): the score test at the
 *     baseline fit, the RSS drop of one Gauss-Newton step with the effect
 *     beyond the 12 parameters' own step (Jacobian at the baseline, the
 *     calibration's eigenvalue floor as a ridge). When RSS minus
 *     PST_DIAG_SCREEN_FACTOR x that gain still exceeds PST_DIAG_SCREEN_MISS x
 *     noise^2 x (n - 13) and fails the test of 6 (the noise of 6, from the
 *     baseline), the candidate cannot become the cause: it is not fitted
 *     (candidate.screened = 1; its fields the linearised step's). So is a
 *     candidate when one fitted before it passes the test of 6 with a BIC
 *     below bic(RSS - PST_DIAG_SCREEN_FACTOR x gain) of its own.
 * 2b. The attachment geometry (PST_DIAG_GEOMETRY): the PST_SHAPE_MODES shape
 *     scores refitted about opt->pcs, *geometry moved by the shape model's
 *     change (pst_shape_geometry(s) - pst_shape_geometry(pcs), field by
 *     field); prior normal of SD 1 about pcs (noise^2 |s - pcs|^2 added to the
 *     RSS); Levenberg-Marquardt on the scores (PST_DIAG_GEOMETRY_* below),
 *     the 12 sector parameters calibrated from *start at every trial; p = 16.
 *     Its all-data fit stops where PST_DIAG_SCREEN_FACTOR x its linearised
 *     drop could not bring its BIC below a candidate that passes the test.
 *     A fit still outside the noise (the test of 6) after
 *     PST_DIAG_GEOMETRY_STEPS steps runs as many again from where it stopped.
 *  3. Penalised criterion: BIC = n ln(RSS/n) + p ln n of each fit (p = 12, 13, 16).
 *  4. Held-out prediction, leave one interior flexion out: for each flexion
 *     strictly inside the measured range (30 and 60 deg of the Chapter-3
 *     protocol 0/30/60/90), fit every model (baseline and candidates, from
 *     *start) to the other flexions and predict the held-out one; the held-out
 *     RMSE pools those points. A candidate's fold fits start from its
 *     all-data estimate (from 0 they stop in local minima, e.g. the
 *     pubofemoral engagement). Only the baseline and the candidates that
 *     can become the cause in 5 are predicted, in order of BIC: those below
 *     the baseline's by more than PST_DIAG_BIC_MARGIN whose all-data fit
 *     passes the test of 6, until one passes 5; after one that fails on a
 *     fold the next such one, after one that fails the held-out gain the
 *     next only when its BIC is within PST_DIAG_BIC_MARGIN of the failed
 *     one's (at most PST_DIAG_CANDIDATES of them); the others' held-out RMSE
 *     is 0. (Extrapolating to 0 or 90 deg is not asked: a
 *     12-parameter capsule fitted without its end flexion is not determined
 *     there, whatever the model.) Without an interior flexion: two folds,
 *     observations of even and odd index. A held-out point the trained model
 *     cannot reach counts with the solver's range end as its prediction.
 *  5. Cause: the first candidate predicted in 4 (in order of BIC) whose BIC
 *     is below the baseline's by more than PST_DIAG_BIC_MARGIN, whose held-out
 *     RMSE is below (1 - PST_DIAG_MIN_HELDOUT_GAIN) times the baseline's and
 *     whose fit passes the goodness-of-fit test (6): the same rule for every
 *     candidate. Its extended fields are its all-data fit of 2 (no refit).
 *  0. Outliers (before 1): on the residuals of a first baseline fit, a row
 *     whose residual departs from the line through its curve's neighbours
 *     (same dof and flexion, nearest torques) by more than PST_DIAG_OUTLIER_Z
 *     robust SDs is flagged, the largest first, at most n / 10 rows; steps
 *     1-6 then run on the rows kept (a skipped, i.e. hard-rejecting robust
 *     loss). Flagged rows are reported, never fitted.
 *  6. Goodness of fit of every model against the measurement noise: given
 *     (opt->noise_deg > 0), chi2 = RSS / noise^2 on n - p degrees of freedom
 *     and its upper-tail p; else estimated from the roughness of the
 *     baseline residuals along torque within each curve (second differences,
 *     effective dof m / 1.944 for m interior points) and the F test of
 *     (RSS / (n - p)) / noise^2; with fewer than PST_DIAG_MIN_NOISE_POINTS
 *     interior points, PST_CALIB_DEFAULT_NOISE_DEG assumed. A fit passes when
 *     p >= PST_DIAG_ALPHA. Verdict: cause (5 holds); else adequate (the
 *     baseline passes); else unexplained, with the baseline residual per dof
 *     x flexion (mean, its z against the noise, the sense: too stiff or too
 *     lax) and the candidate of least chi2 (the closest; one screened out in
 *     2a is fitted then, and the test taken again, so that the closest
 *     candidate's chi2 is a fit's).
 * Work: at most (1 + PST_DIAG_CANDIDATES) * (1 + folds) calibrations, folds <=
 * PST_DIAG_MAX_FOLDS, twice the all-data ones when outliers are flagged, plus
 * one Jacobian per candidate for the screening; a geometry fit is up to
 * 1 + 2 x PST_DIAG_GEOMETRY_STEPS x PST_DIAG_GEOMETRY_TRIES calibrations and a
 * Jacobian (PST_SHAPE_MODES + 1 solves) per step; each calibration is
 * bounded by pst_calibrate.h; the outlier search O(n^3 / 10), the rest O(n^2).
 */
#ifndef PST_DIAGNOSE_H
#define PST_DIAGNOSE_H

#include "pst_config.h"
#include "pst_calibrate.h"
#include "pst_shape.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fixed by the model (not options): the six extensions of pst_effects.h and
 * the decision thresholds. PST_DIAG_MAX_FOLDS (distinct flexions held out one
 * at a time, default 8) is a build option, pst_config.h. */
#define PST_DIAG_CANDIDATES 7
/* The seventh candidate is not a pst_effect: the attachment geometry's shape
 * scores (all PST_SHAPE_MODES of them) refitted about opt->pcs, step 2b. Its
 * id in candidate[].effect, cause and closest: */
#define PST_DIAG_GEOMETRY PST_EFFECT_COUNT
/* The candidate[] index of a candidate id (a pst_effect of the list, or PST_DIAG_GEOMETRY). */
#define PST_DIAG_INDEX(id) ((id) == PST_DIAG_GEOMETRY ? PST_DIAG_CANDIDATES - 1 : (id) - 1)
#define PST_DIAG_GEOMETRY_STEPS 8         /* its Levenberg-Marquardt steps on the scores */
#define PST_DIAG_GEOMETRY_TRIES 4         /* trials per step (damping 0, 0.1, 1, 10) */
#define PST_DIAG_GEOMETRY_STEP_SD PST_R(1.0) /* longest step, SD (a trust region) */
#define PST_DIAG_GEOMETRY_TOL PST_R(0.5)  /* stop: linearised drop below this x noise^2 */
#define PST_DIAG_GEOMETRY_DIFF_SD PST_R(0.05)   /* SD: forward difference of the score columns */
#define PST_DIAG_BIC_MARGIN PST_R(10.0) /* BIC units (log-likelihood x 2) */
#define PST_DIAG_MIN_HELDOUT_GAIN PST_R(0.10)
#define PST_DIAG_ALPHA PST_R(0.01)        /* level of the goodness-of-fit test */
#define PST_DIAG_OUTLIER_Z PST_R(6.0)     /* robust SDs off the curve's local line */
#define PST_DIAG_MAX_OUTLIER_DIV 10u      /* at most n / 10 rows flagged */
#define PST_DIAG_MIN_NOISE_POINTS 8u      /* interior points to estimate the noise */
#define PST_DIAG_CELL_Z PST_R(3.0)        /* |z| of a cell that counts as a miss */
#define PST_DIAG_CELLS 40                 /* dof x flexion cells reported, at most */
#define PST_DIAG_RESTART_FACTOR PST_R(1.5) /* twist fit worse than this x noise: restarts */
#define PST_DIAG_TWIST_RESTART_DEG PST_R(20.0) /* the restarts' start twists, +- */
#define PST_DIAG_SCREEN_FACTOR PST_R(4.0) /* score-test margin: a candidate is fitted unless
                                             this x its linearised gain still fails (2a) */
#define PST_DIAG_SCREEN_MISS PST_R(2.0)   /* ... and misses by this x the noise variance */

/* The verdict of pst_diagnose. */
typedef enum pst_diag_verdict {
    PST_DIAG_ADEQUATE = 0,    /* the base model fits within the noise */
    PST_DIAG_CAUSE = 1,       /* an extension fits within the noise and earns its parameter */
    PST_DIAG_UNEXPLAINED = 2  /* no model reaches the noise */
} pst_diag_verdict;

/* sizeof = 5 * sizeof(pst_real) + 3 * sizeof(int) (+ padding): 56 bytes double, 32 float
 * (x86-64 and the Cortex-M4F alike). */
typedef struct pst_diag_candidate {
    int effect;                /* a pst_effect */
    int status;                /* PST_OK, or the calibration's error (then the rest is 0) */
    pst_real criterion;        /* BIC of the fit on all the data */
    pst_real rmse_deg;         /* fit on all the data */
    pst_real heldout_rmse_deg; /* pooled over the folds; 0 when status != OK or step 4 did
                                  not predict it */
    pst_real value;            /* effect estimate (twist: fitted minus start twist), effect units */
    pst_real std_error;
    int screened;              /* 1: not fitted; the score test at the baseline fit (step 2a)
                                  showed it cannot reach the noise: criterion, rmse_deg, value
                                  and std_error are that linearised step's */
} pst_diag_candidate;
/* (PST_DIAG_GEOMETRY: value = the length of the score change in SD, |s - pcs|; std_error
 * its standard error; the scores themselves in pst_diagnose_result.geometry_scores.) */

/* Zero value = defaults. sizeof = (1 + PST_SHAPE_MODES) * sizeof(pst_real) + 2 * sizeof(int)
 * (+ padding): 48 bytes double, 28 float. */
typedef struct pst_diagnose_options {
    int side;                  /* a pst_side */
    int max_iterations;        /* per calibration, as pst_calibrate_options */
    pst_real noise_deg;        /* measurement noise SD, deg; 0: estimated (step 6); also the
                                  calibrations' standard errors */
    pst_real pcs[PST_SHAPE_MODES]; /* the shape scores *geometry is assumed to have (all 0: the
                                  mean shape); finite, |score| <= PST_SHAPE_SCORE_MAX */
} pst_diagnose_options;

/* sizeof (x86-64) = 8976 bytes double, 5416 bytes float (tests/test_diagnose.c checks it). */
typedef struct pst_diagnose_result {
    int cause;                                 /* a pst_effect; PST_EFFECT_NONE */
    int n_obs;
    int folds;
    int split;                                 /* 0: leave one interior flexion out; 1: even/odd index */
    int heldout_points;                        /* observations predicted held out */
    pst_real effect_value;                     /* of the cause; 0 for none */
    pst_real effect_std_error;
    pst_real baseline_criterion;               /* BIC */
    pst_real baseline_rmse_deg;
    pst_real extended_rmse_deg;                /* = baseline for none */
    pst_real heldout_baseline_rmse_deg;
    pst_real heldout_extended_rmse_deg;        /* = baseline for none */
    pst_diag_candidate candidate[PST_DIAG_CANDIDATES];
    pst_capsule_params baseline_params;
    pst_capsule_params extended_params;
    pst_effects extended_effects;
    pst_real baseline_fitted_deg[PST_CALIB_MAX_OBS];  /* model angle per observation */
    pst_real extended_fitted_deg[PST_CALIB_MAX_OBS];
    pst_real heldout_baseline_deg[PST_CALIB_MAX_OBS]; /* held-out predictions */
    pst_real heldout_extended_deg[PST_CALIB_MAX_OBS];
    int heldout[PST_CALIB_MAX_OBS];                   /* 1 when the point was held out */
    /* goodness of fit (step 6) and outliers (step 0) */
    int verdict;                               /* a pst_diag_verdict */
    int noise_source;                          /* PST_CALIB_NOISE_GIVEN, _ESTIMATED or _ASSUMED */
    int closest;                               /* the candidate of least chi2 (a pst_effect); NONE */
    int n_outliers;                            /* rows flagged in outlier[] */
    int n_cells;                               /* entries of the cell_* arrays */
    int worst_cell;                            /* cell of largest |z|; -1 when none */
    pst_real noise_deg;                        /* noise SD of the test */
    pst_real noise_dof;                        /* its degrees of freedom; 0 when given or assumed */
    pst_real noise_std_error_deg;              /* noise_deg / sqrt(2 noise_dof); 0 likewise */
    pst_real baseline_chi2;                    /* RSS / noise^2 */
    pst_real baseline_chi2_dof;                /* n - n_outliers - 12 */
    pst_real baseline_p;
    pst_real extended_chi2;                    /* of the cause; = baseline otherwise */
    pst_real extended_p;
    pst_real candidate_chi2[PST_DIAG_CANDIDATES]; /* on n - n_outliers - 13 dof; 0 when failed */
    pst_real candidate_p[PST_DIAG_CANDIDATES];
    int cell_dof[PST_DIAG_CELLS];              /* baseline residual by dof x flexion */
    int cell_n[PST_DIAG_CELLS];
    int cell_sense[PST_DIAG_CELLS];            /* +1 model too stiff (mean > 0, |z| >= CELL_Z),
                                                  -1 too lax, 0 within the noise */
    pst_real cell_flexion_deg[PST_DIAG_CELLS];
    pst_real cell_mean_deg[PST_DIAG_CELLS];    /* mean of measured - model */
    pst_real cell_z[PST_DIAG_CELLS];           /* mean / (noise / sqrt(cell_n)) */
    int outlier[PST_CALIB_MAX_OBS];            /* 1 for a flagged row */
    /* the geometry candidate (2b): its fitted scores and their standard errors (SD units);
       opt->pcs and 0 when it was screened out or failed */
    pst_real geometry_scores[PST_SHAPE_MODES];
    pst_real geometry_std_error[PST_SHAPE_MODES];
    pst_geometry extended_geometry;            /* the cause's geometry; = *geometry otherwise */
} pst_diagnose_result;

/* Caller-owned scratch; contents meaningless between calls.
 * sizeof (x86-64) = 128832 bytes double, 66744 bytes float (tests/test_diagnose.c checks it). */
typedef struct pst_diagnose_work {
    pst_calibrate_work calib;
    pst_calibrate_result fit;
    pst_observation train[PST_CALIB_MAX_OBS];
    unsigned train_index[PST_CALIB_MAX_OBS];
    pst_real pred[PST_DIAG_CANDIDATES + 1][PST_CALIB_MAX_OBS];
    pst_diagnose_result staged;
    pst_observation kept[PST_CALIB_MAX_OBS];   /* the rows not flagged as outliers */
    pst_real resid[PST_CALIB_MAX_OBS];         /* measured - model of the model tested */
    pst_real twist_shift_deg;                  /* start twist of the twist candidate, + start's */
    pst_real effect_start[PST_DIAG_CANDIDATES]; /* start of each candidate's fold fits: its
                                                   all-data estimate (0: the effect at 0) */
    pst_capsule_params cand_params[PST_DIAG_CANDIDATES]; /* each candidate's all-data fit */
    pst_effects cand_effects[PST_DIAG_CANDIDATES];
    pst_calibrate_options fit_options;         /* the options and start of the calibration */
    pst_capsule_params fit_start;              /* running (kept off the stack) */
    /* the linearised step (2a) and the geometry candidate's Gauss-Newton (2b) */
    pst_real jac[PST_CALIB_MAX_OBS * (2 * PST_SECTORS + PST_SHAPE_MODES)];
    pst_real na[(2 * PST_SECTORS + PST_SHAPE_MODES) * (2 * PST_SECTORS + PST_SHAPE_MODES)];
    pst_real nm[(2 * PST_SECTORS + PST_SHAPE_MODES) * (2 * PST_SECTORS + PST_SHAPE_MODES)];
    pst_real ng[2 * PST_SECTORS + PST_SHAPE_MODES];
    pst_real nx[2 * PST_SECTORS + PST_SHAPE_MODES]; /* the step */
    pst_real ny[2 * PST_SECTORS + PST_SHAPE_MODES];
    pst_real nv[PST_SHAPE_MODES];              /* diagonal of the inverse, the extra columns */
    pst_real score[PST_SHAPE_MODES];           /* the geometry fit's scores, running */
    pst_real score_try[PST_SHAPE_MODES];
    pst_real score_start[PST_SHAPE_MODES];     /* start of its fits: opt->pcs, then the all-data fit */
    pst_real geo_angle[PST_CALIB_MAX_OBS];     /* angles of the accepted geometry fit */
    pst_real geo_noise;                        /* the noise of the test (the prior's weight) */
    pst_real geo_rmse;                         /* of the accepted geometry fit */
    pst_real geo_bound;                        /* BIC it must be able to beat (fit_all), else it stops */
    int geo_warm;                              /* 1: its start fit is the baseline's (fit_all) */
    pst_geometry geo_mean;                     /* the shape at opt->pcs */
    pst_geometry geo_shape;                    /* pst_shape_geometry of a trial's scores */
    pst_geometry geo_try;                      /* a trial's geometry */
    pst_geometry geo;                          /* the geometry fit's geometry, running */
    pst_geometry cand_geo;                     /* its all-data fit's */
    /* bookkeeping (kept off the stack) */
    int model_ok[PST_DIAG_CANDIDATES + 1];     /* model fitted on every fold (0 baseline) */
    int wanted[PST_DIAG_CANDIDATES + 1];       /* model predicted held out */
    int run[PST_DIAG_CANDIDATES + 1];          /* model refitted in this round of folds */
    pst_real fold_flexion[PST_DIAG_MAX_FOLDS + 1];
} pst_diagnose_work;

/*
 * Diagnose n observations (PST_CALIB_PARAMS < n <= PST_CALIB_MAX_OBS) on
 * `geometry` from *start (the regression seed or the nominal params).
 * Errors: PST_E_NULL; PST_E_ARG (n, options, or a held-out fold leaves
 * PST_CALIB_PARAMS + 1 observations or fewer to train on); the baseline
 * calibration's errors
 * (a candidate's failure is recorded in its status instead). *result written
 * only on success.
 */
PST_NODISCARD int pst_diagnose(const pst_geometry *geometry, const pst_capsule_params *start,
                               const pst_observation *obs, unsigned n,
                               const pst_diagnose_options *opt, pst_diagnose_work *work,
                               pst_diagnose_result *result);

/* Model angles of n points for params + effects on geometry (the capsule built
 * into *scratch): measured-space angles (with the neutral offset). status[i]
 * as pst_laxity_curve. Errors as pst_effects_apply, pst_capsule_init,
 * pst_effects_laxity_curve. */
PST_NODISCARD int pst_effects_predict(const pst_capsule_params *params,
                                      const pst_geometry *geometry, const pst_effects *fx,
                                      int side, const pst_observation *pts, unsigned n,
                                      pst_capsule *scratch, pst_real *angles, int *status);

#ifdef __cplusplus
}
#endif

#endif /* PST_DIAGNOSE_H */
