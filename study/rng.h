/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * rng.h - every pseudo-random generator of the host side in one place: the
 * study library, the CLI (pst population, pst simulate), the offline tools,
 * the diagnose cases and the benchmarks. (The unit tests that also run on the
 * Cortex-M4F target, which has no study library, keep their own few lines.)
 *
 * Four generators, each kept bit for bit because committed outputs come from
 * its exact stream (the tables, pst population / validate / simulate, the
 * tools' figures in the README):
 *   rng_xoshiro  xoshiro256** (Blackman & Vigna 2018) seeded by SplitMix64:
 *                the Latin hypercube (pop_sample), the regression dataset,
 *                gen_shape's synthetic cohort, noise in tests and benchmarks;
 *   rng_xorshift xorshift64 (Marsaglia 2003, shifts 13, 7, 17): the
 *                Monte-Carlo population of tune_nominal and crossed_fibres;
 *   rng_lcg      the 64-bit LCG of Knuth's MMIX (multiplier
 *                6364136223846793005, increment 1442695040888963407): pst
 *                simulate's noise and shuffle, the diagnose cases;
 *   rng_xorshift_star  xorshift64* (Vigna 2016): the benchmarks' inputs.
 * Every uniform is the top 53 bits of one 64-bit output times 2^-53, in
 * [0, 1). Integer arithmetic only (libm for the normal deviates), so the
 * streams are the same on every platform and compiler.
 */
#ifndef PST_STUDY_RNG_H
#define PST_STUDY_RNG_H

#include <stdint.h>

/* One SplitMix64 step: *state += 0x9e3779b97f4a7c15, return the mixed value. */
uint64_t rng_splitmix64(uint64_t *state);

/* ---- xoshiro256** ----
 * rng_xoshiro_seed(seed): s[0..3] = four successive SplitMix64 outputs from
 * state `seed` (the recommended seeding; never all zero). */
typedef struct rng_xoshiro {
    uint64_t s[4];
} rng_xoshiro;
void rng_xoshiro_seed(rng_xoshiro *rng, uint64_t seed);
uint64_t rng_xoshiro_next(rng_xoshiro *rng);
/* Uniform double in [0, 1). */
double rng_xoshiro_uniform(rng_xoshiro *rng);
/* Uniform integer in [0, bound), bound >= 1, unbiased: draw r until
 * r >= (2^64 - bound) mod bound, return r mod bound. */
uint64_t rng_xoshiro_below(rng_xoshiro *rng, uint64_t bound);

/* ---- xorshift64 ----
 * The state is used as given (never 0); the tools start from RNG_XORSHIFT_SEED. */
typedef struct rng_xorshift {
    uint64_t s;
} rng_xorshift;
#define RNG_XORSHIFT_SEED UINT64_C(88172645463325252)
double rng_xorshift_uniform(rng_xorshift *rng);
/* Box-Muller, cosine branch: u1, u2 uniform, sqrt(-2 ln(u1 + 1e-300)) cos(2 pi u2). */
double rng_xorshift_normal(rng_xorshift *rng);

/* ---- MMIX LCG ----
 * rng_lcg_seed(seed): s = seed * 2862933555777941757 + 3037000493 (mod 2^64),
 * then one output discarded. */
typedef struct rng_lcg {
    uint64_t s;
} rng_lcg;
void rng_lcg_seed(rng_lcg *rng, uint64_t seed);
double rng_lcg_uniform(rng_lcg *rng);
/* Box-Muller, cosine branch: u uniform, drawn again while 0, then v uniform;
 * sqrt(-2 ln u) cos(2 pi v). */
double rng_lcg_normal(rng_lcg *rng);

/* ---- xorshift64* ----
 * The state is used as given (never 0). */
typedef struct rng_xorshift_star {
    uint64_t s;
} rng_xorshift_star;
double rng_xorshift_star_uniform(rng_xorshift_star *rng);

#endif /* PST_STUDY_RNG_H */
