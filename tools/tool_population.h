/*
 * tool_population.h - the Monte-Carlo population of the offline geometry tools
 * (tune_nominal, crossed_fibres): Table 4.2 means, stiffness SD 15 N/mm and
 * pre-strain SD 0.05, normal truncated at +-1.96 SD, from a fixed xorshift64
 * seed, so every tool sees the same specimens. One translation unit each.
 */
#ifndef PST_TOOL_POPULATION_H
#define PST_TOOL_POPULATION_H

#include <math.h>
#include "pst.h"

static unsigned long long tool_rng = 88172645463325252ull;

static double tool_urand(void)
{
    tool_rng ^= tool_rng << 13;
    tool_rng ^= tool_rng >> 7;
    tool_rng ^= tool_rng << 17;
    return (double)(tool_rng >> 11) * (1.0 / 9007199254740992.0);
}

static double tool_trunc_normal(void)
{
    for (;;) {
        double u1 = tool_urand(), u2 = tool_urand();
        double z = sqrt(-2.0 * log(u1 + 1e-300)) * cos(6.283185307179586 * u2);
        if (fabs(z) <= 1.96) return z;
    }
}

/* n specimens around the nominal with the given pre-strain convention */
static void tool_population(pst_capsule_params *out, int n, int convention)
{
    int t, s;
    for (t = 0; t < n; t++) {
        pst_capsule_params_nominal(&out[t]);
        out[t].convention = convention;
        for (s = 0; s < PST_SECTORS; s++) {
            out[t].stiffness[s] += (pst_real)(15.0 * tool_trunc_normal());
            out[t].prestrain[s] += (pst_real)(0.05 * tool_trunc_normal());
        }
    }
}

#endif /* PST_TOOL_POPULATION_H */
