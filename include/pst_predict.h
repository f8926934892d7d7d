/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_predict.h - real-time prediction of the 12 capsule parameters from
 * measured laxity and the attachment-site PC scores (Chapter 4): one linear
 * model per parameter, terms chosen by stepwise regression (tools/gen_regression.c)
 * on a 500-trial probabilistic dataset simulated with pst's own forward model,
 * for each of the nine training sets of Table 4.3.
 *
 * The shipped coefficients (tables/regression.c) are trained on the synthetic
 * shape model of pst_shape.h; see README "Regression".
 */
#ifndef PST_PREDICT_H
#define PST_PREDICT_H

#include "pst_config.h"
#include "pst_laxity.h"
#include "pst_shape.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fixed by the model and the compiled-in tables (not options). */
#define PST_TRAINING_SETS 9
#define PST_PREDICT_OUTPUTS (2 * PST_SECTORS) /* k1..k6, p1..p6 */
/* PST_PREDICT_MAX_METRICS, the most laxity metrics a set may use (default 32:
 * set 1, 4 dofs x 4 flexions x 2 torques), is a build option, pst_config.h. */
#define PST_PREDICT_MAX_TERMS (PST_PREDICT_MAX_METRICS + PST_SHAPE_MODES)
#if PST_PREDICT_MAX_METRICS > PST_METRIC_COUNT
#error "PST_PREDICT_MAX_METRICS must not exceed PST_METRIC_COUNT (40)"
#endif

/*
 * One training set's model (a generated const table). Terms, in order: the
 * set's metrics in increasing metric index (pst_laxity.h), then PC1..PC4.
 * Term i of output o contributes coef[o][i] * input_i; 0 = not selected.
 * sizeof = (12 + 12*36 + 2*36) * sizeof(pst_real) + 36 * sizeof(int)
 * (double: 4272 bytes; float: 2208).
 */
typedef struct pst_regression_set {
    int dof_mask;      /* bit d set: pst_dof d included */
    int flexion_mask;  /* bit f set: pst_metric_flexion_deg[f] included */
    int n_terms;       /* metrics + PST_SHAPE_MODES */
    int training_trials;
    int metric[PST_PREDICT_MAX_METRICS]; /* the masks' metrics, increasing; unused entries 0 */
    pst_real intercept[PST_PREDICT_OUTPUTS];
    pst_real coef[PST_PREDICT_OUTPUTS][PST_PREDICT_MAX_TERMS];
    pst_real input_min[PST_PREDICT_MAX_TERMS]; /* training range of each term */
    pst_real input_max[PST_PREDICT_MAX_TERMS];
} pst_regression_set;

/*
 * The metrics (indices into pst_laxity_metrics) that training set `set`
 * (1..PST_TRAINING_SETS) reads, in term order. *n receives their count.
 * Errors: PST_E_NULL, PST_E_RANGE (set).
 */
PST_NODISCARD int pst_predict_set_metrics(int set, int metric[PST_PREDICT_MAX_METRICS],
                                          unsigned *n);

/*
 * Result of a prediction. Parameters are never clamped: a value outside the
 * physiological range of pst_capsule_init is reported in out_of_bounds[] (and
 * pst_capsule_init will reject it); an input outside the training range is
 * flagged in extrapolated[] (the prediction is still the linear model's).
 * sizeof = sizeof(pst_capsule_params) + (36 + 12 + 2) * sizeof(int)
 * (double: 312 bytes; float: 256).
 */
typedef struct pst_prediction {
    pst_capsule_params params;                 /* twist nominal, OFFSET convention */
    int extrapolated[PST_PREDICT_MAX_TERMS];   /* 1: term outside its training range */
    int out_of_bounds[PST_PREDICT_OUTPUTS];    /* 1: k or p outside pst_capsule_init's range */
    int n_extrapolated;
    int n_out_of_bounds;
} pst_prediction;

/*
 * Predict the 12 parameters with training set `set` (1..9).
 * laxity_deg: the 40 metrics in pst_laxity.h's order; only the set's metrics
 * are read (pst_predict_set_metrics), the others are ignored. scores: PC1..PC4.
 * Fixed work: 12 x PST_PREDICT_MAX_TERMS multiply-adds whatever the input.
 * Errors (*out untouched): PST_E_NULL; PST_E_RANGE (set, |score| >
 * PST_SHAPE_SCORE_MAX, a read metric outside [-PST_LAXITY_NEG_DEG,
 * PST_LAXITY_MAX_DEG], the solver's range); PST_E_NONFINITE (NaN/Inf read);
 * PST_E_ARG (impossible laxity: the 5 N*m angle below the 1 N*m angle of the
 * same dof and flexion, which no tension-only capsule produces; *out
 * overlapping laxity_deg or scores).
 */
PST_NODISCARD int pst_predict(int set, const pst_real laxity_deg[PST_METRIC_COUNT],
                              const pst_real scores[PST_SHAPE_MODES], pst_prediction *PST_RESTRICT out);

/*
 * The same with a caller-supplied model (e.g. one trained on a lab's own
 * cohort by tools/gen_regression.c, or in memory by `pst validate`).
 * Errors as pst_predict, plus PST_E_ARG when *model is inconsistent (masks out
 * of range, n_terms not the masks' metric count + PST_SHAPE_MODES, non-finite
 * or non-zero coefficients beyond n_terms, input_min > input_max).
 */
PST_NODISCARD int pst_predict_with(const pst_regression_set *model,
                                   const pst_real laxity_deg[PST_METRIC_COUNT],
                                   const pst_real scores[PST_SHAPE_MODES], pst_prediction *PST_RESTRICT out);

/* The compiled-in model of a set (1..9), or NULL. */
const pst_regression_set *pst_regression_table_set(int set);

/*
 * THE SELF-CHECK OF A PREDICTION. The regression is linear and was trained on
 * the central part of the population: outside it a prediction can be
 * confidently wrong while every input laxity is in range. pst_predict_check
 * re-simulates the predicted capsule (twist nominal) on the geometry the
 * regression was trained on (pst_shape_geometry of the scores, nominal wrap
 * diameter, right side) with one pst_laxity_metrics_eval, and compares the
 * result with the input laxity over the set's metrics.
 *
 * unreliable = 1 when the consistency residual rms_deg exceeds
 * PST_PREDICT_CHECK_RMS_DEG, when a set metric the input has is not reached by
 * the predicted capsule, or when the prediction cannot be built (a parameter
 * out of bounds: no re-simulation, rms_deg 0). Then calibrate instead
 * (pst_calibrate.h, started from this prediction).
 *
 * uninformed[o] = 1 when the laxity does not inform output o (k1..k6,
 * p1..p6): over their training ranges (input_min..input_max) the set's laxity
 * terms move it by less than one population SD (PST_CALIB_SCALE_K, _P of
 * pst_calibrate.h; bound summed term by term), so its prediction is the
 * training prior (intercept and PC terms) whatever the laxity says. A property
 * of the set (with the shipped tables: k2 and k3 in set 1, sector 2 being
 * slack in every metric), reported so that a caller does not read it as
 * measured.
 *
 * sizeof = 42 * sizeof(pst_real) + 58 * sizeof(int)
 * (double: 568 bytes; float: 400).
 */
#define PST_PREDICT_CHECK_RMS_DEG PST_R(3.0)
typedef struct pst_prediction_check {
    pst_real resid_deg[PST_METRIC_COUNT]; /* re-simulated - input, degrees; 0 where not compared */
    int compared[PST_METRIC_COUNT];       /* 1: a set metric, reached by the prediction */
    pst_real rms_deg;                     /* RMS of resid_deg over the compared metrics */
    pst_real max_abs_deg;                 /* the largest |resid_deg| */
    int worst_metric;                     /* its metric index; -1 when nothing was compared */
    int n_compared;
    int n_unreached;                      /* set metrics the predicted capsule does not reach */
    int buildable;                        /* 0: a parameter out of bounds, no re-simulation */
    int unreliable;                       /* 1: see above; calibrate instead */
    int n_uninformed;
    int uninformed[PST_PREDICT_OUTPUTS];  /* 1: the laxity does not inform output o (the prior) */
} pst_prediction_check;

/*
 * The self-check of `prediction`, which pst_predict(set, laxity_deg, scores)
 * returned. scratch: a caller-owned capsule (overwritten). Fixed work: one
 * pst_capsule_init and one pst_laxity_metrics_eval (40 metrics).
 * Errors (*out untouched): PST_E_NULL; PST_E_RANGE (set, |score| >
 * PST_SHAPE_SCORE_MAX); PST_E_NONFINITE (a read metric or score);
 * the errors of pst_shape_geometry, of pst_capsule_init other than
 * PST_E_RANGE, and of pst_laxity_metrics_eval.
 */
PST_NODISCARD int pst_predict_check(int set, const pst_real laxity_deg[PST_METRIC_COUNT],
                                    const pst_real scores[PST_SHAPE_MODES],
                                    const pst_prediction *prediction, pst_capsule *scratch,
                                    pst_prediction_check *out);

#ifdef __cplusplus
}
#endif

#endif /* PST_PREDICT_H */
