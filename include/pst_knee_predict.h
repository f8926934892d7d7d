/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_knee_predict.h - instant calibration of the knee: the ligament
 * parameters of pst_knee_calibrate.h (per structure a log stiffness
 * multiplier and a pre-strain shift on the anchor knee) predicted from the
 * laxity metric set (pst_knee_laxity) by one linear model per parameter,
 * terms chosen by stepwise regression (tools/gen_knee_regression.c) on a
 * Latin-hypercube dataset of simulated knees (study/knee_regress.h), for each
 * protocol subset below. docs/knee-calibration.md "Instant calibration".
 *
 * Terms. A protocol subset reads, of each of its curves (VV at 0/30/60/90
 * degrees, AP at 0/30/60, PCL intact, the pst_knee_laxity rows), the values
 * at the load steps PST_KNEE_PREDICT_STEP_INDEX (-5, -2, 0, +2, +5 N*m, or
 * ten times that in N): term t = 5 c + i for the c-th curve of the subset
 * (VV curves first, in flexion order, then AP) and load i.
 *
 * The tables are trained on the anchor knee with its implant (right side; a
 * left knee is its mirror image and reads the same): a knee of another
 * geometry needs pst_knee_calibrate.
 */
#ifndef PST_KNEE_PREDICT_H
#define PST_KNEE_PREDICT_H

#include "pst_config.h"
#include "pst_knee.h"
#include "pst_knee_calibrate.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fixed by the model and the compiled-in tables (not options). */
#define PST_KNEE_PREDICT_SETS 6
#define PST_KNEE_PREDICT_CURVES (PST_KNEE_VV_FLEXIONS + PST_KNEE_AP_FLEXIONS) /* 7 */
#define PST_KNEE_PREDICT_STEPS 5 /* load steps read per curve */
#define PST_KNEE_PREDICT_MAX_TERMS (PST_KNEE_PREDICT_CURVES * PST_KNEE_PREDICT_STEPS) /* 35 */
#define PST_KNEE_PREDICT_OUTPUTS (2 * PST_KNEE_STRUCTURES) /* log_stiffness[s], then prestrain[s] */
/* The pst_knee_laxity load index (0..10) of each read step: -5, -2, 0, +2, +5. */
#define PST_KNEE_PREDICT_STEP_INDEX {0, 3, 5, 7, 10}

/*
 * One protocol subset's model (a generated const table). vv_mask bit f:
 * the VV curve at 30 f degrees; ap_mask bit f: the AP curve at 30 f degrees.
 * Output o < PST_KNEE_STRUCTURES is log_stiffness[o], else
 * prestrain[o - PST_KNEE_STRUCTURES]; an output whose structure the anchor
 * knee lacks (or PST_KNEE_OTHER) has intercept and coefficients 0.
 * sizeof = (20 + 20 * 35 + 2 * 35) * sizeof(pst_real) + 4 * sizeof(int)
 * (double: 6336 bytes; float: 3176).
 */
typedef struct pst_knee_regression_set {
    int vv_mask;        /* 1..15 or 0 */
    int ap_mask;        /* 1..7 or 0 (not both 0) */
    int n_terms;        /* 5 x curves of the masks */
    int training_trials;
    pst_real intercept[PST_KNEE_PREDICT_OUTPUTS];
    pst_real coef[PST_KNEE_PREDICT_OUTPUTS][PST_KNEE_PREDICT_MAX_TERMS];
    pst_real input_min[PST_KNEE_PREDICT_MAX_TERMS]; /* training range of each term, deg or mm */
    pst_real input_max[PST_KNEE_PREDICT_MAX_TERMS];
} pst_knee_regression_set;

/* The compiled-in model of a set (1..PST_KNEE_PREDICT_SETS), or NULL. */
const pst_knee_regression_set *pst_knee_regression_table_set(int set);

/*
 * The richest set (lowest number: the sets are ordered from the full protocol
 * down) whose terms all have ok[row][step] = 1 in *measured. Errors:
 * PST_E_NULL; PST_E_ARG when no set's terms are all present (*set = 0).
 */
PST_NODISCARD int pst_knee_predict_choose(const pst_knee_laxity *measured, int *set);

/*
 * A prediction. Parameters are never clamped: a value outside the
 * calibration box (PST_KNEE_CALIB_LOGK_MIN..MAX, +-PST_KNEE_CALIB_SHIFT_MAX)
 * is flagged in out_of_bounds and pst_knee_predict_apply still applies it;
 * an input outside the training range is flagged in extrapolated.
 * sizeof = 20 * sizeof(pst_real) + (10 + 20 + 35 + 3) * sizeof(int)
 * (double: 432 bytes; float: 352).
 */
typedef struct pst_knee_prediction {
    pst_real log_stiffness[PST_KNEE_STRUCTURES];
    pst_real prestrain[PST_KNEE_STRUCTURES];
    int predicted[PST_KNEE_STRUCTURES];          /* 1: the table fits s (the anchor's structures but OTHER) */
    int out_of_bounds[PST_KNEE_PREDICT_OUTPUTS]; /* 1: outside the calibration box */
    int extrapolated[PST_KNEE_PREDICT_MAX_TERMS]; /* 1: term outside its training range */
    int n_out_of_bounds;
    int n_extrapolated;
    int set;                                     /* the set used */
} pst_knee_prediction;

/*
 * Predict with set `set` (1..PST_KNEE_PREDICT_SETS) from the measured laxity
 * (the pst_knee_laxity layout, vv_deg and ap_mm; only the set's terms are
 * read, their ok flags are not). Fixed work: 20 x 35 multiply-adds.
 * Errors (*out untouched): PST_E_NULL; PST_E_RANGE (set; a read value with
 * |value| > PST_KNEE_CALIB_RESPONSE_MAX); PST_E_NONFINITE (NaN/Inf read);
 * PST_E_ARG (a curve not monotonic in its load: a larger load with a smaller
 * response, which the knee does not produce; *out overlapping *measured).
 */
PST_NODISCARD int pst_knee_predict(int set, const pst_knee_laxity *measured, pst_knee_prediction *PST_RESTRICT out);

/*
 * The same with a caller-supplied model (e.g. one trained in memory by
 * study/knee_regress.h); out->set = 0. Errors as pst_knee_predict, plus
 * PST_E_ARG when *model is inconsistent (masks out of range or both 0,
 * n_terms not 5 x the masks' curves, non-finite coefficients or non-zero
 * ones beyond n_terms, input_min > input_max).
 */
PST_NODISCARD int pst_knee_predict_with(const pst_knee_regression_set *model, const pst_knee_laxity *measured,
                                        pst_knee_prediction *PST_RESTRICT out);

/*
 * The bundles of the predicted knee: bundles (the anchor's, or its mirror)
 * with each predicted structure's multiplier and pre-strain shift applied as
 * pst_knee_calib_apply does (out may alias bundles). Errors: PST_E_NULL,
 * PST_E_ARG (n_bundles 0 or > PST_KNEE_MAX_BUNDLES), PST_E_NONFINITE,
 * PST_E_RANGE (a shift that leaves no positive slack length).
 */
PST_NODISCARD int pst_knee_predict_apply(const pst_knee_bundle *bundles, unsigned n_bundles,
                                         const pst_knee_prediction *prediction, pst_knee_bundle *out);

/*
 * THE SELF-CHECK OF A PREDICTION. The regression is linear and trained on
 * the central part of a population; pst_knee_predict_check rebuilds the
 * predicted knee (the anchor knee, mirrored when side is left, with
 * pst_knee_predict_apply), runs the laxity protocol (pst_knee_laxity_eval)
 * and compares it with the measured laxity: every entry of the set's curves
 * (all 11 load steps) with ok = 1 in *measured and a converged re-simulation.
 * unreliable = 1 when vv_rmse_deg > PST_KNEE_PREDICT_CHECK_VV_DEG, ap_rmse_mm >
 * PST_KNEE_PREDICT_CHECK_AP_MM, a compared entry did not converge, or the
 * prediction cannot be built (buildable 0: no re-simulation, RMSEs 0); then
 * calibrate (pst_knee_calibrate) instead.
 * sizeof = 79 * sizeof(pst_real) + 82 * sizeof(int), padded (double: 968
 * bytes; float: 644).
 */
#define PST_KNEE_PREDICT_CHECK_VV_DEG PST_R(0.75)
#define PST_KNEE_PREDICT_CHECK_AP_MM PST_R(1.5)
typedef struct pst_knee_prediction_check {
    pst_real resid[PST_KNEE_PREDICT_CURVES][PST_KNEE_LAXITY_STEPS]; /* re-simulated - measured; 0 where not compared */
    int compared[PST_KNEE_PREDICT_CURVES][PST_KNEE_LAXITY_STEPS];
    pst_real vv_rmse_deg;     /* over the compared VV entries; 0 when none */
    pst_real ap_rmse_mm;      /* over the compared AP entries */
    int n_vv, n_ap;           /* entries compared */
    int n_unreached;          /* entries of the set's curves the predicted knee did not reach */
    int buildable;            /* 0: the predicted parameters leave a bundle without slack length */
    int unreliable;
} pst_knee_prediction_check;

/* Scratch of the self-check (caller-owned; contents unspecified after).
 * sizeof = sizeof(pst_knee) + sizeof(pst_knee_implant) + PST_KNEE_MAX_BUNDLES
 * * sizeof(pst_knee_bundle) + sizeof(pst_knee_laxity) +
 * sizeof(pst_knee_prediction_check) (by default: double 23008 bytes, float 12208;
 * tests/test_knee_predict.c prints it). */
typedef struct pst_knee_predict_work {
    pst_knee knee;
    pst_knee_implant implant;
    pst_knee_bundle bundle[PST_KNEE_MAX_BUNDLES];
    pst_knee_laxity sim;
    pst_knee_prediction_check staged;   /* the result until it is complete */
} pst_knee_predict_work;

/*
 * The predicted knee into work->knee: the anchor knee's bundles with the
 * prediction applied (pst_knee_predict_apply), its implant, mirrored when side
 * is left (-1). Errors: PST_E_NULL; PST_E_ARG (side; PST_KNEE_MAX_BUNDLES
 * below the anchor's 89); PST_E_RANGE, PST_E_NONFINITE as
 * pst_knee_predict_apply.
 */
PST_NODISCARD int pst_knee_predict_build(const pst_knee_prediction *prediction, int side,
                                         pst_knee_predict_work *work);

/*
 * Self-check `prediction` (from pst_knee_predict on *measured) for a knee of
 * `side` (+1 right, -1 left). Fixed work: one knee build and one
 * pst_knee_laxity_eval (77 solves). Errors (*out untouched): PST_E_NULL;
 * PST_E_ARG (side; prediction->set not 1..PST_KNEE_PREDICT_SETS, e.g. a
 * pst_knee_predict_with prediction; overlapping arguments);
 * PST_E_NONFINITE (a compared measured value); the errors of pst_knee_anchor,
 * pst_knee_add_bundle other than PST_E_RANGE and of pst_knee_laxity_eval
 * other than PST_E_UNREACHED.
 */
PST_NODISCARD int pst_knee_predict_check(const pst_knee_laxity *measured, const pst_knee_prediction *prediction,
                                         int side, pst_knee_predict_work *work, pst_knee_prediction_check *out);

#ifdef __cplusplus
}
#endif

#endif /* PST_KNEE_PREDICT_H */
