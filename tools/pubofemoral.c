/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pubofemoral.c - a flexion-dependent engagement of the pubofemoral sectors
 * (3-4) on the Chapter-4 population: the six Fig. 4.5 means at 5 N*m when the
 * pre-strain of sectors 3 and 4 is raised by A0 * (1 - f / 90) at flexion f
 * in [0, 90] (taut in extension, as before in flexion; the library's
 * pubofemoral effect, pst_effects_params_at), or by A0 at 0 deg and
 * lowered by A90 at 90 deg (the two end flexions only).
 *   make build/double/tools/pubofemoral
 *   build/double/tools/pubofemoral [TRIALS]    (default 500, seed 1: pst population's)
 * Prints, per setting, each mean and its difference from the dissertation's,
 * the sum of z^2 over the six, how many are within one SD and within 3 deg,
 * and the I-E and Ad-Ab ranges at 60 deg (the linear form only).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "population.h"
#include "pst.h"

#define MAXN 2000
static pst_capsule_params trial[MAXN];
static pst_capsule cap;
static const double target[6][2] = {{25.2, 11.3}, {47.5, 6.1}, {35.7, 6.7},
                                    {22.5, 20.0}, {32.5, 5.8}, {54.4, 6.1}};
static const int dof6[6] = {PST_DOF_ER, PST_DOF_ER, PST_DOF_IR, PST_DOF_IR, PST_DOF_AB, PST_DOF_AB};
static const double flex6[6] = {0.0, 90.0, 0.0, 90.0, 0.0, 90.0};

/* mean 5 N*m laxity of the population in dof at flexion, sectors 3-4 pre-strain + dp, or
 * (linear: the library's pubofemoral effect, pst_effects_params_at) + a0 (1 - f / 90) */
static double mean_at(int n, const pst_geometry *g, int dof, double flexion, double dp, int linear,
                      double a0)
{
    double s = 0.0;
    int t, m = 0;
    pst_effects fx;
    pst_effects_zero(&fx);
    fx.pubofemoral = (pst_real)a0;
    for (t = 0; t < n; t++) {
        pst_capsule_params q = trial[t];
        pst_real torque = 5, a;
        int st;
        if (linear) {
            if (pst_effects_params_at(&trial[t], &fx, (pst_real)flexion, &q) != PST_OK) continue;
        } else {
            q.prestrain[2] += (pst_real)dp;
            q.prestrain[3] += (pst_real)dp;
        }
        if (pst_capsule_init(&cap, &q, g, PST_SIDE_RIGHT) != PST_OK) continue;
        if (pst_laxity_curve(&cap, (pst_dof)dof, (pst_real)flexion, &torque, 1, &a, &st) != PST_OK ||
            st != PST_OK)
            continue;
        s += (double)a;
        m++;
    }
    return m ? s / m : NAN;
}

static void setting(int n, const pst_geometry *g, double a0, double a90, int linear)
{
    double z2 = 0.0;
    int k, in1 = 0, in3 = 0;
    printf("%s A0 %.3f%s", linear ? "linear" : "ends  ", a0, linear ? "          " : "");
    if (!linear) printf(" A90 %.3f", a90);
    printf(":");
    for (k = 0; k < 6; k++) {
        double dp = flex6[k] == 0.0 ? a0 : (linear ? 0.0 : -a90);
        double m = mean_at(n, g, dof6[k], flex6[k], dp, linear, a0), z = (m - target[k][0]) / target[k][1];
        z2 += z * z;
        in1 += fabs(z) <= 1.0;
        in3 += fabs(m - target[k][0]) <= 3.0;
        printf(" %s%g %.1f (%+.1f)", dof6[k] == PST_DOF_ER ? "ER" : (dof6[k] == PST_DOF_IR ? "IR" : "AB"),
               flex6[k], m, m - target[k][0]);
    }
    printf(" | z2 %.2f, 1 SD %d/6, 3 deg %d/6", z2, in1, in3);
    if (linear) {
        printf(" | 60 deg: IE range %.1f, AdAb range %.1f",
               mean_at(n, g, PST_DOF_IR, 60, 0.0, 1, a0) + mean_at(n, g, PST_DOF_ER, 60, 0.0, 1, a0),
               mean_at(n, g, PST_DOF_AB, 60, 0.0, 1, a0) + mean_at(n, g, PST_DOF_AD, 60, 0.0, 1, a0));
    }
    printf("\n");
}

int main(int argc, char **argv)
{
    static const double a0s[] = {0.0, 0.05, 0.08, 0.10, 0.12, 0.15, 0.20};
    static const double a90s[] = {0.05, 0.10};
    pst_capsule_params mean;
    pst_geometry g;
    int n = argc > 1 ? atoi(argv[1]) : 500;
    unsigned i, j;
    if (n < 2 || n > MAXN) n = 500;
    pst_capsule_params_nominal(&mean);
    pst_geometry_nominal(&g);
    if (pop_sample(&mean, (unsigned)n, 1, trial) != 0) return 1;
    printf("pubofemoral: %d Latin-hypercube trials (seed 1) on the nominal geometry; "
           "dissertation ER0 25.2, ER90 47.5, IR0 35.7, IR90 22.5, AB0 32.5, AB90 54.4\n", n);
    for (i = 0; i < sizeof a0s / sizeof a0s[0]; i++) setting(n, &g, a0s[i], 0.0, 1);
    for (i = 0; i < sizeof a0s / sizeof a0s[0]; i++)
        for (j = 0; j < sizeof a90s / sizeof a90s[0]; j++) setting(n, &g, a0s[i], a90s[j], 0);
    return 0;
}
