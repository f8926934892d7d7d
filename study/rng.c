/* SPDX-License-Identifier: BSD-3-Clause */
/* rng.c - the pseudo-random generators. See rng.h. */
#include "rng.h"

#include <math.h>

/* 2^-53: the top 53 bits of an output as a double in [0, 1) */
#define UNIT53 (1.0 / 9007199254740992.0)

static double box_muller(double u, double v) { return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v); }

/* ------------------------------------------------------------- SplitMix64 ---- */

uint64_t rng_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += UINT64_C(0x9e3779b97f4a7c15));
    z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
    return z ^ (z >> 31);
}

/* ------------------------------------------------------------ xoshiro256** ---- */

void rng_xoshiro_seed(rng_xoshiro *rng, uint64_t seed)
{
    uint64_t x = seed;
    int i;
    for (i = 0; i < 4; i++) rng->s[i] = rng_splitmix64(&x);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t rng_xoshiro_next(rng_xoshiro *rng)
{
    uint64_t *s = rng->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double rng_xoshiro_uniform(rng_xoshiro *rng) { return (double)(rng_xoshiro_next(rng) >> 11) * UNIT53; }

uint64_t rng_xoshiro_below(rng_xoshiro *rng, uint64_t bound)
{
    uint64_t threshold, r;
    if (bound <= 1) return 0;
    threshold = (UINT64_C(0) - bound) % bound; /* (2^64 - bound) mod bound */
    do {
        r = rng_xoshiro_next(rng);
    } while (r < threshold);
    return r % bound;
}

/* -------------------------------------------------------------- xorshift64 ---- */

double rng_xorshift_uniform(rng_xorshift *rng)
{
    rng->s ^= rng->s << 13;
    rng->s ^= rng->s >> 7;
    rng->s ^= rng->s << 17;
    return (double)(rng->s >> 11) * UNIT53;
}

double rng_xorshift_normal(rng_xorshift *rng)
{
    double u1 = rng_xorshift_uniform(rng), u2 = rng_xorshift_uniform(rng);
    return box_muller(u1 + 1e-300, u2);
}

/* ---------------------------------------------------------------- MMIX LCG ---- */

double rng_lcg_uniform(rng_lcg *rng)
{
    rng->s = rng->s * UINT64_C(6364136223846793005) + UINT64_C(1442695040888963407);
    return (double)(rng->s >> 11) * UNIT53;
}

void rng_lcg_seed(rng_lcg *rng, uint64_t seed)
{
    rng->s = seed * UINT64_C(2862933555777941757) + UINT64_C(3037000493);
    (void)rng_lcg_uniform(rng);
}

double rng_lcg_normal(rng_lcg *rng)
{
    double u, v;
    do u = rng_lcg_uniform(rng); while (u <= 0.0);
    v = rng_lcg_uniform(rng);
    return box_muller(u, v);
}

/* ------------------------------------------------------------- xorshift64* ---- */

double rng_xorshift_star_uniform(rng_xorshift_star *rng)
{
    rng->s ^= rng->s >> 12;
    rng->s ^= rng->s << 25;
    rng->s ^= rng->s >> 27;
    return (double)((rng->s * UINT64_C(2685821657736338717)) >> 11) * UNIT53;
}
