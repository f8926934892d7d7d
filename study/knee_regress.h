/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * knee_regress.h - the knee's instant calibration (offline): a Latin-hypercube
 * dataset of simulated knees, stepwise training of the protocol subsets of
 * pst_knee_predict.h, and validation by re-simulating the predicted knee.
 *
 * Dataset. KR_TRIALS trials on the anchor knee with its implant (right side).
 * Per structure the anchor has (PST_KNEE_OTHER excepted), each input one
 * pop_lhs_column of one xoshiro256** stream seeded KR_SEED, standard normal
 * truncated to its central 95 % (POP_U_LO..POP_U_HI), in this order per
 * structure: log stiffness multiplier (SD KR_LOGK_SD), pre-strain shift (SD
 * KR_SHIFT_SD), femoral attachment offset x, y, z and tibial offset x, y, z
 * (SD KR_OFFSET_SD_MM each). docs/knee-calibration.md cites the ranges.
 * A trial's knee: every bundle of a structure moved by the structure's
 * offsets keeping its reference pre-strain (L0 = L_ref' / (1 + e_ref), L_ref'
 * the moved attachments' distance at the reference pose), then the
 * structure's multiplier and shift applied (pst_knee_predict_apply, as the
 * calibration's parameters), then pst_knee_laxity_eval. A trial whose
 * protocol does not converge everywhere is excluded (counted).
 * Split: trials 0..KR_TRAIN-1 train, the rest are held out.
 */
#ifndef PST_STUDY_KNEE_REGRESS_H
#define PST_STUDY_KNEE_REGRESS_H

#include <stdint.h>

#include "pst.h"

#define KR_TRIALS 600
#define KR_TRAIN 500
#define KR_SEED 20260619u
#define KR_LOGK_SD 0.5       /* ln of the stiffness multiplier: x0.38..x2.7 at 95 % */
#define KR_SHIFT_SD 0.05     /* pre-strain shift: +-0.098 at 95 % */
#define KR_OFFSET_SD_MM 1.0  /* attachment offset per coordinate: +-1.96 mm at 95 % */

typedef struct kr_trial {
    double logk[PST_KNEE_STRUCTURES], shift[PST_KNEE_STRUCTURES];
    double offset[PST_KNEE_STRUCTURES][2][3]; /* mm: [s][0 femoral, 1 tibial][x, y, z] */
    pst_knee_laxity laxity;
    int ok;                                   /* every solve of the protocol converged */
} kr_trial;

/* Protocol subsets of set s (1..PST_KNEE_PREDICT_SETS): VV and AP curve masks. */
void kr_set_masks(int set, int *vv_mask, int *ap_mask);
/* A one-line description of set s ("VV 0/30/60/90 + AP 0/30/60"). */
const char *kr_set_name(int set);

/* The knee of a trial (offsets, multipliers and shifts on the anchor's
 * bundles) into *knee. PST_OK or the library's error. */
int kr_trial_knee(const kr_trial *t, pst_knee *knee);

/* Sample and simulate n trials (at most KR_TRIALS). Returns 0, or -1 with a
 * message. *excluded: trials with ok == 0. progress: print a dot per 50. */
int kr_dataset(unsigned n, uint64_t seed, kr_trial *out, unsigned *excluded);

/* Train set `set` on the ok trials among the first n_train: stepwise per
 * output of the structures the anchor has (study/stepwise.h defaults). */
int kr_train(int set, const kr_trial *trials, unsigned n_train, pst_knee_regression_set *model);

/* Validation on trials [from, to): predict with *model, re-simulate the
 * predicted knee (anchor attachments) and take the RMSE against the trial's
 * laxity over ALL the protocol's VV entries (deg) and AP entries (mm), and
 * over the set's own curves (set_vv, set_ap; NULL to skip; NaN where the set
 * has no such curve). Arrays of to - from, NaN for excluded trials and
 * failed re-simulations (counted in *failed). Returns 0/-1. */
int kr_validate(const pst_knee_regression_set *model, const kr_trial *trials, unsigned from, unsigned to,
                double *vv, double *ap, double *set_vv, double *set_ap, unsigned *failed);

#endif /* PST_STUDY_KNEE_REGRESS_H */
