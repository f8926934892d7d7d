/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * population.h - the Chapter-4 capsule population: the inverse normal CDF,
 * Latin-hypercube sampling of the 12 Table 4.2 inputs, the Monte-Carlo
 * specimens of the tools and the diagnose cases, and the per-metric summary
 * over a population.
 *
 * Everything here is deterministic and platform independent for a given seed
 * (the integer generators of rng.h, fixed draw order, libm only for
 * log/sqrt/exp/erfc), so a later tool can regenerate exactly the same trials
 * (e.g. a 500-trial training set).
 */
#ifndef PST_STUDY_POPULATION_H
#define PST_STUDY_POPULATION_H

#include <stdint.h>
#include <stdio.h>

#include "pst.h"
#include "rng.h"
#include "table4_2.h"

/* ---- Standard normal distribution (double precision whatever pst_real is). ---- */
/* Phi(x) = erfc(-x / sqrt 2) / 2. */
double pop_norm_cdf(double x);
/* Phi^-1(p) for p in (0, 1): Acklam's rational approximation (relative error
 * 1.15e-9) refined by one Halley step on Phi(x) - p using erfc, which brings the
 * error down to the accuracy of erfc: the residual |Phi(x) - p| / phi(x) is below
 * 1e-14 for p in [1e-300, 0.5]; pop_selftest checks reference quantiles to 1e-12
 * and that residual to 1e-13. For p > 0.5 it returns -Phi^-1(1 - p) (1 - p is
 * exact there), so it is exactly antisymmetric. p <= 0 gives -HUGE_VAL,
 * p >= 1 gives HUGE_VAL, NaN gives NaN. */
double pop_norm_quantile(double p);

/* ---- Table 4.2 population (Chapter 4 of the dissertation) ----
 * 12 inputs, in this order: stiffness k1..k6 (N/mm), pre-strain p1..p6.
 * Means: pst_capsule_params_nominal() (the Table 4.2 means); standard
 * deviations and truncation: table4_2.h. */
#define POP_INPUTS (2 * PST_SECTORS)
#define POP_TRIALS_MIN 2u
#define POP_TRIALS_MAX 100000u

/* SD of input j (0..11): POP_STIFFNESS_SD for k1..k6, POP_PRESTRAIN_SD for p1..p6. */
double pop_input_sd(int j);
/* Mean of input j taken from *mean (k_{j+1} or p_{j-5}). */
double pop_input_mean(const pst_capsule_params *mean, int j);

/*
 * One Latin-hypercube column of n standard-normal values, truncated to
 * [Phi^-1(u_lo), Phi^-1(u_hi)]:
 *   1. perm = 0..n-1, shuffled by Fisher-Yates: for i = n-1 down to 1,
 *      r = rng_xoshiro_below(i + 1), swap perm[i], perm[r];
 *   2. for t = 0..n-1: u = u_lo + (u_hi - u_lo) * (perm[t] +
 *      rng_xoshiro_uniform()) / n, z[t] = pop_norm_quantile(u).
 * perm: n entries of scratch. n >= 1.
 */
void pop_lhs_column(rng_xoshiro *rng, unsigned n, double u_lo, double u_hi, unsigned *perm,
                    double *z);

/*
 * Latin-hypercube sample of n trials (POP_TRIALS_MIN..POP_TRIALS_MAX).
 * With one generator seeded once with `seed` (rng_xoshiro_seed), for each
 * input j = 0..11 in turn one pop_lhs_column over [POP_U_LO, POP_U_HI]; trial
 * t's value is mean_j + SD_j * z[t].
 * So every input has exactly one trial in each of n equal-probability strata of
 * the truncated normal. twist_deg and convention are copied from *mean (the
 * four shape-model scores, not in pst_capsule_params, stay 0).
 * out: n entries. Returns 0, or -1 for a bad n / NULL / out of memory.
 */
int pop_sample(const pst_capsule_params *mean, unsigned n, uint64_t seed,
               pst_capsule_params *out);

/*
 * Monte-Carlo Table 4.2 specimens (rejection sampling, not stratified): the
 * nominal params (pst_capsule_params_nominal), then for each sector in turn
 * stiffness += POP_STIFFNESS_SD * z, pre-strain += POP_PRESTRAIN_SD * z, each
 * z a fresh normal deviate drawn until |z| <= POP_TRUNC_Z. Two streams, as
 * committed figures come from both:
 *   pop_mc_population: n specimens with the given pre-strain convention, z
 *     from rng_xorshift_normal (tune_nominal and crossed_fibres, which start
 *     rng at RNG_XORSHIFT_SEED so both see the same specimens);
 *   pop_mc_specimen: one specimen, z from rng_lcg_normal (the hidden-effect
 *     cases of pst diagnose, benchmarks/diag_cases.h).
 */
void pop_mc_population(rng_xorshift *rng, int n, int convention, pst_capsule_params *out);
void pop_mc_specimen(rng_lcg *rng, pst_capsule_params *out);

/* Summary of one metric over a population: statistics over the trials whose
 * status is PST_OK. sd is the sample SD (n - 1); 0 when n < 2. */
typedef struct pop_metric_summary {
    double mean_deg;
    double sd_deg;
    unsigned n;          /* trials with status ok */
    unsigned unreached;  /* trials with PST_E_UNREACHED */
    unsigned preloaded;  /* trials with PST_E_PRELOADED */
} pop_metric_summary;

/*
 * Build each trial's capsule on `geometry` for `side`, evaluate the 40 metrics
 * and summarise them (Welford's running mean / variance in double).
 * Returns PST_OK, or the library error of the first failing trial, whose index
 * (0-based) is stored in *failed_trial and the failing stage ("capsule" or
 * "laxity") in *stage.
 */
int pop_evaluate(const pst_capsule_params *trials, unsigned n, const pst_geometry *geometry,
                 pst_side side, pop_metric_summary summary[PST_METRIC_COUNT],
                 unsigned *failed_trial, const char **stage);

/* Checks of the generator (published SplitMix64 / xoshiro256** vectors), the inverse
 * normal CDF (reference quantiles to 1e-12, round trip, monotonicity) and the
 * Latin-hypercube property. Prints one line per check to out; returns the
 * number of failed checks. */
int pop_selftest(FILE *out);

#endif /* PST_STUDY_POPULATION_H */
