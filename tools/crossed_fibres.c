/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * crossed_fibres.c - offline experiment behind README "Why abduction at 0 deg
 * stays too lax". Not part of the library.
 *
 * Adds a second family of fibres to every capsule of a Monte-Carlo population
 * over Table 4.2 (the same population as tools/tune_nominal.c: 40 specimens of
 * pop_mc_population, the SDs of study/table4_2.h, truncated at +-1.96 SD, fixed
 * seed), on the nominal geometry: a stand-in for the membrane matrix the FE capsule
 * has and pst has not. The family has one stiffness (N/mm per sector), one
 * pre-strain and its own twist, and lives only in the sectors of a bit mask
 * (bit 0 = sector 1; 63 = all). The laxity (5 N*m) is solved on the sum of the
 * two capsules' restoring torques: a 0.5 deg scan from -40 to 120 deg, then 40
 * bisections. Prints the six Chapter-4 population means and their differences.
 *
 * usage: crossed_fibres K_NMM PRESTRAIN TWIST_DEG [SECTOR_MASK]
 *        crossed_fibres 0 1 0          (no second family: the shipped model)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "population.h"
#include "pst.h"

#define TRIALS 40

/* restoring torque of the capsule plus the second family (NULL: none) */
static double torque(const pst_capsule *a, const pst_capsule *b, pst_dof d, double flexion, double angle)
{
    pst_real ta = 0, tb = 0;
    if (pst_dof_restoring_torque(a, d, (pst_real)flexion, (pst_real)angle, &ta) != PST_OK) return NAN;
    if (b != NULL && pst_dof_restoring_torque(b, d, (pst_real)flexion, (pst_real)angle, &tb) != PST_OK)
        return NAN;
    return (double)ta + (double)tb;
}

/* first rotation at which the torque reaches target; NAN if none in [-40, 120] */
static double solve(const pst_capsule *a, const pst_capsule *b, pst_dof d, double flexion, double target)
{
    double x;
    int i;
    if (!(torque(a, b, d, flexion, -40.0) < target)) return NAN;
    for (x = -39.5; x <= 120.0; x += 0.5) {
        if (torque(a, b, d, flexion, x) >= target) {
            double lo = x - 0.5, hi = x;
            for (i = 0; i < 40; i++) {
                double m = 0.5 * (lo + hi);
                if (torque(a, b, d, flexion, m) >= target) hi = m;
                else lo = m;
            }
            return 0.5 * (lo + hi);
        }
    }
    return NAN;
}

int main(int argc, char **argv)
{
    static const char *name[6] = {"ER0", "ER90", "IR0", "IR90", "AB0", "AB90"};
    static const double target[6] = {25.2, 47.5, 35.7, 22.5, 32.5, 54.4};
    static const pst_dof dof[6] = {PST_DOF_ER, PST_DOF_ER, PST_DOF_IR, PST_DOF_IR, PST_DOF_AB, PST_DOF_AB};
    static const double flexion[6] = {0, 90, 0, 90, 0, 90};
    double k, p, twist, sum[6] = {0};
    int mask = 63, cnt[6] = {0}, t, s, j;
    pst_geometry g;
    pst_capsule_params fp, trials[TRIALS];
    pst_capsule family;
    rng_xorshift rng = {RNG_XORSHIFT_SEED}; /* the population of tune_nominal */
    if (argc < 4) {
        fprintf(stderr, "usage: crossed_fibres K_NMM PRESTRAIN TWIST_DEG [SECTOR_MASK]\n");
        return 2;
    }
    k = atof(argv[1]);
    p = atof(argv[2]);
    twist = atof(argv[3]);
    if (argc > 4) mask = atoi(argv[4]);
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&fp);
    for (s = 0; s < PST_SECTORS; s++) {
        int on = (mask >> s) & 1;
        /* a sector without the family: negligible and slack (the library wants k > 0) */
        fp.stiffness[s] = (pst_real)(on ? k : 1e-3);
        fp.prestrain[s] = (pst_real)(on ? p : 0.2);
    }
    fp.twist_deg = (pst_real)twist;
    if (k > 0 && pst_capsule_init(&family, &fp, &g, PST_SIDE_RIGHT) != PST_OK) {
        fprintf(stderr, "crossed_fibres: the family's capsule is invalid\n");
        return 1;
    }
    pop_mc_population(&rng, TRIALS, PST_PRESTRAIN_OFFSET, trials);
    for (t = 0; t < TRIALS; t++) {
        pst_capsule cap;
        if (pst_capsule_init(&cap, &trials[t], &g, PST_SIDE_RIGHT) != PST_OK) return 1;
        for (j = 0; j < 6; j++) {
            double a = solve(&cap, k > 0 ? &family : NULL, dof[j], flexion[j], 5.0);
            if (!isnan(a)) {
                sum[j] += a;
                cnt[j]++;
            }
        }
    }
    printf("k %.1f N/mm, pre-strain %.2f, twist %.1f deg, sectors mask %d:", k, p, twist, mask);
    for (j = 0; j < 6; j++) {
        if (cnt[j] == 0) printf(" %s none", name[j]);
        else printf(" %s %.1f (%+.1f)", name[j], sum[j] / cnt[j], sum[j] / cnt[j] - target[j]);
    }
    printf("\n");
    return 0;
}
