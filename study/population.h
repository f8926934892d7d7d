/*
 * population.h - the Chapter-4 capsule population: a portable seedable RNG,
 * the inverse normal CDF, Latin-hypercube sampling of the 12 Table 4.2 inputs
 * and the per-metric summary over a population.
 *
 * Everything here is deterministic and platform independent for a given seed
 * (integer RNG, fixed draw order, libm only for log/sqrt/exp/erfc), so a later
 * tool can regenerate exactly the same trials (e.g. a 500-trial training set).
 */
#ifndef PST_STUDY_POPULATION_H
#define PST_STUDY_POPULATION_H

#include <stdint.h>
#include <stdio.h>

#include "pst.h"

/* ---- RNG: xoshiro256** (Blackman & Vigna 2018), state seeded by SplitMix64. ----
 * pop_rng_seed(seed): s[0..3] = four successive SplitMix64 outputs from state
 * `seed` (the recommended seeding; never all zero). */
typedef struct pop_rng {
    uint64_t s[4];
} pop_rng;

/* One SplitMix64 step: *state += 0x9e3779b97f4a7c15, return the mixed value. */
uint64_t pop_splitmix64(uint64_t *state);
void pop_rng_seed(pop_rng *rng, uint64_t seed);
uint64_t pop_rng_next(pop_rng *rng);
/* Uniform double in [0, 1): the top 53 bits of one output times 2^-53. */
double pop_rng_uniform(pop_rng *rng);
/* Uniform integer in [0, bound), bound >= 1, unbiased: draw r until
 * r >= (2^64 - bound) mod bound, return r mod bound. */
uint64_t pop_rng_below(pop_rng *rng, uint64_t bound);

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
 * Means: pst_capsule_params_nominal() (the Table 4.2 means). Standard
 * deviations: Table 4.2 gives 15.0 N/mm for every stiffness and 0.05 for every
 * pre-strain. "Each sample was selected from a normal distribution representing
 * 95% of the population" is read as: normal(mean, SD) truncated to its central
 * 95 % (mean +- 1.96 SD). */
#define POP_INPUTS (2 * PST_SECTORS)
#define POP_STIFFNESS_SD 15.0  /* N/mm, Table 4.2 */
#define POP_PRESTRAIN_SD 0.05  /* Table 4.2 */
#define POP_U_LO 0.025         /* central 95 % of the normal */
#define POP_U_HI 0.975
#define POP_TRIALS_MIN 2u
#define POP_TRIALS_MAX 100000u

/* SD of input j (0..11) as listed above. */
double pop_input_sd(int j);
/* Mean of input j taken from *mean (k_{j+1} or p_{j-5}). */
double pop_input_mean(const pst_capsule_params *mean, int j);

/*
 * Latin-hypercube sample of n trials (POP_TRIALS_MIN..POP_TRIALS_MAX).
 * For each input j = 0..11 in turn, with one RNG seeded once with `seed`:
 *   1. perm = 0..n-1, shuffled by Fisher-Yates: for i = n-1 down to 1,
 *      r = pop_rng_below(i + 1), swap perm[i], perm[r];
 *   2. for trial t = 0..n-1: u = POP_U_LO + (POP_U_HI - POP_U_LO) *
 *      (perm[t] + pop_rng_uniform()) / n, and the value is
 *      mean_j + SD_j * pop_norm_quantile(u).
 * So every input has exactly one trial in each of n equal-probability strata of
 * the truncated normal. twist_deg and convention are copied from *mean (the
 * four shape-model scores, not in pst_capsule_params, stay 0).
 * out: n entries. Returns 0, or -1 for a bad n / NULL / out of memory.
 */
int pop_sample(const pst_capsule_params *mean, unsigned n, uint64_t seed,
               pst_capsule_params *out);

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

/* Checks of the RNG (published SplitMix64 / xoshiro256** vectors), the inverse
 * normal CDF (reference quantiles to 1e-12, round trip, monotonicity) and the
 * Latin-hypercube property. Prints one line per check to out; returns the
 * number of failed checks. */
int pop_selftest(FILE *out);

#endif /* PST_STUDY_POPULATION_H */
