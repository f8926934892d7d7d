/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * laxity_accuracy.c - dump laxity solver outputs over the calibration box and
 * a Monte-Carlo population, to compare two builds of the solver (offline; its
 * figures are in docs/findings.md "Benchmarks").
 *
 * Specimens: NB box points (every parameter at a random bound, or uniform
 * inside the box [PST_CALIB_K_MIN, PST_CALIB_K_MAX] N/mm, [PST_CALIB_P_MIN,
 * PST_CALIB_P_MAX], twist +-PST_CALIB_TWIST_MAX; alternating), both sides and
 * both pre-strain conventions; then NP specimens of pop_mc_population (each
 * convention half of them). Per specimen: the 40 metrics, and 12 off-grid
 * curve points (dof x flexion 15 / 75 deg x torques 0.4, 2.5, 9 N*m... below).
 * Output: one line per laxity, "status angle" (%.17g); a specimen that cannot
 * be built prints one line "build rc". On stderr: the largest difference of
 * the 40 metrics from the same curves by pst_laxity_curve (the solver's two
 * torque kernels).
 *   laxity_accuracy [NB [NP [ONLY]]] > dump  (defaults 200 1000; ONLY: that specimen alone)
 *   compare two dumps: tools/laxity_compare.py A B (max |difference|, statuses)
 */
#include <stdio.h>
#include <stdlib.h>

#include "pst.h"
#include "population.h"
#include "rng.h"

/* max |pst_laxity_metrics_eval - pst_laxity_curve| over the run (the two kernels) and status mismatches */
static double kernel_diff;
static int kernel_mismatch;

static void dump_capsule(const pst_capsule_params *p, int side)
{
    static const pst_real flex[2] = {PST_R(15.0), PST_R(75.0)};
    static const pst_real tq[3] = {PST_R(0.4), PST_R(2.5), PST_R(9.0)};
    pst_capsule cap;
    pst_geometry g;
    pst_laxity_metrics m;
    int rc, i, d, f;
    pst_geometry_nominal(&g);
    if ((rc = pst_capsule_init(&cap, p, &g, (pst_side)side)) != PST_OK) {
        printf("build %d\n", rc);
        return;
    }
    if ((rc = pst_laxity_metrics_eval(&cap, &m)) != PST_OK) {
        printf("metrics %d\n", rc);
        return;
    }
    for (i = 0; i < PST_METRIC_COUNT; i++) printf("%d %.17g\n", m.status[i], (double)m.angle_deg[i]);
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < PST_METRIC_FLEXIONS; f++) {
            int idx = (d * PST_METRIC_FLEXIONS + f) * PST_METRIC_TORQUES, st[PST_METRIC_TORQUES];
            pst_real a[PST_METRIC_TORQUES];
            if (pst_laxity_curve(&cap, (pst_dof)d, pst_metric_flexion_deg[f], pst_metric_torque_Nm,
                                 PST_METRIC_TORQUES, a, st) != PST_OK) {
                kernel_mismatch++;
                continue;
            }
            for (i = 0; i < PST_METRIC_TORQUES; i++) {
                double e = (double)a[i] - (double)m.angle_deg[idx + i];
                if (st[i] != m.status[idx + i]) kernel_mismatch++;
                if (e < 0) e = -e;
                if (e > kernel_diff) kernel_diff = e;
            }
        }
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < 2; f++) {
            pst_real a[3];
            int st[3];
            if ((rc = pst_laxity_curve(&cap, (pst_dof)d, flex[f], tq, 3, a, st)) != PST_OK) {
                printf("curve %d\n", rc);
                continue;
            }
            for (i = 0; i < 3; i++) printf("%d %.17g\n", st[i], (double)a[i]);
        }
}

int main(int argc, char **argv)
{
    int nb = argc > 1 ? atoi(argv[1]) : 200, np = argc > 2 ? atoi(argv[2]) : 1000, i, s;
    int only = argc > 3 ? atoi(argv[3]) : -1; /* dump this specimen only */
    rng_xorshift xr = {RNG_XORSHIFT_SEED};
    rng_xorshift_star br = {0x9E3779B97F4A7C15ull};
    pst_capsule_params p, *pop;
    for (i = 0; i < nb; i++) {
        int corner = i % 2 == 0;
        pst_capsule_params_nominal(&p);
        for (s = 0; s < 2 * PST_SECTORS + 1; s++) {
            double u = rng_xorshift_star_uniform(&br);
            if (corner) u = u < 0.5 ? 0.0 : 1.0;
            if (s < PST_SECTORS)
                p.stiffness[s] = (pst_real)((double)PST_CALIB_K_MIN +
                                            u * (double)(PST_CALIB_K_MAX - PST_CALIB_K_MIN));
            else if (s < 2 * PST_SECTORS)
                p.prestrain[s - PST_SECTORS] = (pst_real)((double)PST_CALIB_P_MIN +
                                                          u * (double)(PST_CALIB_P_MAX - PST_CALIB_P_MIN));
            else
                p.twist_deg = (pst_real)((2.0 * u - 1.0) * (double)PST_CALIB_TWIST_MAX);
        }
        p.convention = (i / 2) % 2;
        if (only < 0 || only == i) dump_capsule(&p, (i / 4) % 2 == 0 ? PST_SIDE_RIGHT : PST_SIDE_LEFT);
    }
    if (np <= 0) return 0;
    pop = malloc((size_t)np * sizeof *pop);
    if (pop == NULL) return 1;
    pop_mc_population(&xr, np / 2, 0, pop);
    pop_mc_population(&xr, np - np / 2, 1, pop + np / 2);
    for (i = 0; i < np; i++)
        if (only < 0 || only == nb + i) dump_capsule(&pop[i], PST_SIDE_RIGHT);
    free(pop);
    fprintf(stderr, "40 metrics against pst_laxity_curve's: max |difference| %.3g deg, %d status mismatches\n",
            kernel_diff, kernel_mismatch);
    return 0;
}
