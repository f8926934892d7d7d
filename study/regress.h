/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * regress.h - the Chapter-4 study with pst's own model (offline): the
 * 500-trial probabilistic dataset, stepwise training of the nine Table 4.3
 * sets, and validation by re-simulating laxity with the predicted parameters.
 *
 * Dataset. 500 Latin-hypercube trials over the 16 Table 4.2 inputs:
 *   - k1..k6, p1..p6: pop_sample (population.h) with seed RG_SEED: normal
 *     (Table 4.2 mean, SD) truncated to its central 95 % ("a normal
 *     distribution representing 95% of the population");
 *   - PC1..PC4: the same stratified scheme with an RNG seeded RG_SEED + 1,
 *     standard normal truncated to +-2 SD ("PC scores within +-2.0 SD").
 *   Twist stays at PST_NOMINAL_TWIST_DEG (Table 4.2 has none); right hip;
 *   the nominal wrap diameter (pst_geometry_nominal). Each trial: pst_shape_geometry for its
 *   scores, pst_capsule_init, the 40 metrics (pst_laxity_metrics_eval).
 *   A trial whose geometry puts an attachment inside the wrapped head
 *   (PST_E_INSIDE), or with any metric not PST_OK (unreached within the solver
 *   range, or preloaded), is excluded from training and validation, and counted.
 * Split (the text's 90/10): trials 0..449 train, 450..499 validate; the
 * convergence study trains on the first 100, 200, 300, 400, 450.
 */
#ifndef PST_STUDY_REGRESS_H
#define PST_STUDY_REGRESS_H

#include <stdint.h>

#include "pst.h"

#define RG_TRIALS 500
#define RG_TRAIN 450
#define RG_SEED 20240037u

typedef struct rg_trial {
    pst_capsule_params params;
    pst_real pcs[PST_SHAPE_MODES];
    pst_real metric[PST_METRIC_COUNT];
    int ok; /* all 40 metrics PST_OK */
} rg_trial;

/* Table 4.3: dof and flexion masks of set s (1..9), as pst_regression_set. */
void rg_set_masks(int set, int *dof_mask, int *flexion_mask);

/* Sample and simulate n trials. Returns 0, or -1 (allocation / library error;
 * a message is printed). *excluded: trials with ok == 0. */
int rg_dataset(unsigned n, uint64_t seed, rg_trial *out, unsigned *excluded);

/* Train set `set` on the ok trials among the first n_train: stepwise per
 * output. *model is filled (double values rounded to pst_real). Returns 0/-1. */
int rg_train(int set, const rg_trial *trials, unsigned n_train, pst_regression_set *model);

/* Validation of a model on trials [from, to): per ok trial the RMSE (degrees)
 * over the set's metrics between the input laxity and the laxity re-simulated
 * with the predicted parameters (on the trial's own geometry).
 * rmse: to - from entries, NaN for excluded trials and for trials whose
 * prediction is out of bounds or fails to re-simulate (counted in *failed).
 * per_metric_sq (optional, 40): summed squared error per metric; *n_used.
 * Returns 0/-1. */
int rg_validate(const pst_regression_set *model, const rg_trial *trials, unsigned from, unsigned to,
                double *rmse, double *per_metric_sq, unsigned *n_used, unsigned *failed);

/* mean and sample SD of the finite entries; returns their count */
unsigned rg_mean_sd(const double *x, unsigned n, double *mean, double *sd);
/* Two-sided paired Student t-test over entries finite in both; p-value. */
double rg_paired_t(const double *a, const double *b, unsigned n, double *t_out, unsigned *df_out);

/* Equivalence of paired samples (two one-sided t-tests, TOST): the
 * differences a - b over entries finite in both against +-margin (same units).
 * Returns the TOST p-value (the larger of the two one-sided p's: equivalence
 * at level alpha when p < alpha); the mean difference and its 90 % interval
 * (the interval inside +-margin is the same 5 % decision) when the outputs are
 * not NULL. NaN with fewer than 3 pairs or margin <= 0. */
double rg_paired_tost(const double *a, const double *b, unsigned n, double margin, double *mean_out,
                      double *lo_out, double *hi_out);

#endif /* PST_STUDY_REGRESS_H */
