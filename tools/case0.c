/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * case0.c - Case 0 of the hidden-effect study (pst diagnose): the
 * dissertation's own measurements.
 *
 * Part A: the ten Table 3.1 specimens (their calibrated k, p and twist, on the
 * nominal geometry) against the Chapter-3 measured 5 N*m laxity means (IR 76.0
 * +- 19.3 at 30 deg, 47.8 +- 19.7 at 90; ER 26.3 +- 9.1 at 30, 39.7 +- 15.9 at
 * 90). Only these four group means (and SDs) are published, so the comparison
 * is of means: chi2 = sum ((pst mean - measured mean) / (SD / sqrt 10))^2.
 * Each extension of pst_effects.h, one value common to all ten hips, is fitted
 * by a fine grid over its range: on all four means (criterion: chi2 and BIC =
 * chi2 + ln 4 per parameter) and, held out, on the 30 deg pair only to predict
 * the 90 deg pair (and the reverse).
 * Part B: the Chapter-4 population (500 Latin-hypercube trials of Table 4.2,
 * seed 1, as `pst population`) with a matrix stiffness, then with neck
 * contact: the six 5 N*m means against the dissertation's, to test whether
 * either explains abduction at 0 deg being ~9 deg too lax.
 *   build/double/tools/case0 [tables/seed_table3_1.csv]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "population.h"
#include "pst.h"

#define HIPS 10
static pst_capsule_params hip[HIPS];
static pst_capsule cap;
static const double meas_mean[4] = {76.0, 47.8, 26.3, 39.7}; /* ir30 ir90 er30 er90 */
static const double meas_sd[4] = {19.3, 19.7, 9.1, 15.9};
static const char *const meas_name[4] = {"IR 30", "IR 90", "ER 30", "ER 90"};

static int read_table(const char *path)
{
    FILE *in = fopen(path, "r");
    char line[512];
    int n = 0;
    if (in == NULL) return -1;
    while (fgets(line, sizeof line, in) && n < HIPS) {
        double v[14];
        int s;
        if (line[0] == '#' || strncmp(line, "id", 2) == 0) continue;
        if (sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1],
                   &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &v[11], &v[12],
                   &v[13]) != 14)
            continue;
        pst_capsule_params_nominal(&hip[n]);
        for (s = 0; s < PST_SECTORS; s++) {
            hip[n].prestrain[s] = (pst_real)v[1 + s];
            hip[n].stiffness[s] = (pst_real)v[7 + s];
        }
        hip[n].twist_deg = (pst_real)v[13];
        n++;
    }
    fclose(in);
    return n == HIPS ? 0 : -1;
}

/* the four 5 N*m means over the ten hips with effect e = value; -1 if infeasible */
static int hip_means(int e, double value, double mean[4], int *unreached)
{
    static const pst_dof dof[4] = {PST_DOF_IR, PST_DOF_IR, PST_DOF_ER, PST_DOF_ER};
    static const pst_real flex[4] = {PST_R(30.0), PST_R(90.0), PST_R(30.0), PST_R(90.0)};
    pst_geometry g0, g;
    pst_effects fx;
    int h, k;
    pst_geometry_nominal(&g0);
    pst_effects_zero(&fx);
    if (e != PST_EFFECT_NONE && pst_effects_set(&fx, e, (pst_real)value) != PST_OK) return -1;
    for (k = 0; k < 4; k++) mean[k] = 0.0;
    *unreached = 0;
    for (h = 0; h < HIPS; h++) {
        pst_capsule_params p;
        if (pst_effects_apply(&hip[h], &g0, &fx, &p, &g) != PST_OK) return -1;
        for (k = 0; k < 4; k++) {
            pst_real t = PST_R(5.0), a;
            pst_capsule_params pf; /* the pubofemoral engagement: the capsule of this flexion */
            int st;
            if (pst_effects_params_at(&p, &fx, flex[k], &pf) != PST_OK) return -1;
            if (pst_capsule_init(&cap, &pf, &g, PST_SIDE_RIGHT) != PST_OK) return -1;
            if (pst_effects_laxity_curve(&cap, &fx, dof[k], flex[k], &t, 1, &a, &st) != PST_OK)
                return -1;
            if (st == PST_E_UNREACHED) {
                a = (pst_real)PST_LAXITY_MAX_DEG;
                (*unreached)++;
            } else if (st != PST_OK) {
                return -1;
            }
            mean[k] += (double)a / HIPS;
        }
    }
    return 0;
}

/* chi2 of the means flagged in use[] */
static double chi2(const double mean[4], const int use[4])
{
    double s = 0.0;
    int k;
    for (k = 0; k < 4; k++)
        if (use[k]) {
            double z = (mean[k] - meas_mean[k]) / (meas_sd[k] / sqrt((double)HIPS));
            s += z * z;
        }
    return s;
}

static double rms_diff(const double mean[4], const int use[4])
{
    double s = 0.0;
    int k, n = 0;
    for (k = 0; k < 4; k++)
        if (use[k]) {
            s += (mean[k] - meas_mean[k]) * (mean[k] - meas_mean[k]);
            n++;
        }
    return sqrt(s / n);
}

static void effect_range(int e, double *lo, double *hi, double *step)
{
    switch (e) {
    case PST_EFFECT_TWIST: *lo = -50.0; *hi = 50.0; *step = 0.25; break;
    case PST_EFFECT_NEUTRAL_OFFSET: *lo = -30.0; *hi = 30.0; *step = 0.1; break;
    case PST_EFFECT_WRAP_RADIUS: *lo = -8.0; *hi = 12.0; *step = 0.05; break;
    case PST_EFFECT_TORQUE_OFFSET: *lo = -2.0; *hi = 2.0; *step = 0.005; break;
    case PST_EFFECT_PUBOFEMORAL: *lo = -0.5; *hi = 0.5; *step = 0.002; break;
    /* up to the nominal insertions' 8.04 mm from the neck axis */
    case PST_EFFECT_NECK_CONTACT: *lo = 0.0; *hi = 8.0; *step = 0.05; break;
    default: *lo = 0.0; *hi = 0.3; *step = 0.0005; break;
    }
}

/* upper-tail p of chi2 on 3 or 4 degrees of freedom (closed forms) */
static double chi2_p(double x, int dof)
{
    if (dof == 4) return exp(-x / 2.0) * (1.0 + x / 2.0);
    return erfc(sqrt(x / 2.0)) + sqrt(2.0 * x / acos(-1.0)) * exp(-x / 2.0);
}

/* best value of effect e on the means in use[] (grid); returns chi2, *best */
static double fit_effect(int e, const int use[4], double *best)
{
    double lo, hi, step, v, bc = 1e300, m[4];
    int un;
    effect_range(e, &lo, &hi, &step);
    *best = 0.0;
    for (v = lo; v <= hi + 1e-9; v += step) {
        double c;
        if (hip_means(e, v, m, &un) != 0) continue;
        c = chi2(m, use);
        if (c < bc) {
            bc = c;
            *best = v;
        }
    }
    return bc;
}

static void part_a(void)
{
    static const int all[4] = {1, 1, 1, 1}, at30[4] = {1, 0, 1, 0}, at90[4] = {0, 1, 0, 1};
    double m[4], base_chi, base_ho30, base_ho90;
    int e, k, un;
    if (hip_means(PST_EFFECT_NONE, 0.0, m, &un) != 0) return;
    printf("Part A: ten Table 3.1 hips (calibrated k, p, twist) on the nominal geometry, 5 N*m\n");
    printf("  base model:");
    for (k = 0; k < 4; k++) printf("  %s %.1f (measured %.1f)", meas_name[k], m[k], meas_mean[k]);
    base_chi = chi2(m, all);
    base_ho30 = rms_diff(m, at90); /* the base model has nothing to fit: held out = all */
    base_ho90 = rms_diff(m, at30);
    printf("\n  base: chi2 %.1f (4 means), RMS difference %.1f deg; unreached %d\n", base_chi,
           rms_diff(m, all), un);
    printf("  %-17s %10s %9s %9s %8s %8s | %-26s | %-26s\n", "extension", "value", "chi2", "p",
           "BIC", "RMS", "fit 30 -> predict 90 RMS", "fit 90 -> predict 30 RMS");
    printf("  %-17s %10s %9.1f %9.2g %8.1f %8.1f | %26.1f | %26.1f\n", "none", "", base_chi,
           chi2_p(base_chi, 4), base_chi, rms_diff(m, all), base_ho30, base_ho90);
    for (e = PST_EFFECT_TWIST; e < PST_EFFECT_COUNT; e++) {
        double v, v30, v90, c, m30[4], m90[4];
        c = fit_effect(e, all, &v);
        if (hip_means(e, v, m, &un) != 0) continue;
        fit_effect(e, at30, &v30);
        fit_effect(e, at90, &v90);
        if (hip_means(e, v30, m30, &un) != 0 || hip_means(e, v90, m90, &un) != 0) continue;
        printf("  %-17s %10.4g %9.1f %9.2g %8.1f %8.1f | %10.4g -> %13.1f | %10.4g -> %13.1f\n",
               pst_effect_name(e), v, c, chi2_p(c, 3), c + log(4.0), rms_diff(m, all), v30,
               rms_diff(m30, at90), v90, rms_diff(m90, at30));
        printf("  %17s    means:", "");
        for (k = 0; k < 4; k++) printf("  %s %.1f", meas_name[k], m[k]);
        printf("\n");
    }
    { /* neck contact at the implant's own neck (no free parameter): a model alternative */
        pst_implant im;
        double c;
        pst_implant_nominal(&im);
        if (hip_means(PST_EFFECT_NECK_CONTACT, 0.5 * (double)im.neck_diameter_mm, m, &un) != 0) return;
        c = chi2(m, all);
        printf("  neck_contact at the nominal implant's neck radius %.1f mm (no free parameter): "
               "chi2 %.1f on 4 dof, p %.2g, RMS %.1f deg\n",
               0.5 * (double)im.neck_diameter_mm, c, chi2_p(c, 4), rms_diff(m, all));
    }
}

/* Part B: the population's six 5 N*m means with effect e at each of the values. */
static void part_b(int e, const double *vals, unsigned nv)
{
    static pst_capsule_params trials[500];
    static const int idx[6][2] = {{PST_DOF_ER, 0}, {PST_DOF_ER, 4}, {PST_DOF_IR, 0},
                                  {PST_DOF_IR, 4}, {PST_DOF_AB, 0}, {PST_DOF_AB, 4}};
    static const double ref[6] = {25.2, 47.5, 35.7, 22.5, 32.5, 54.4};
    static const double ref_sd[6] = {11.3, 6.1, 6.7, 20.0, 5.8, 6.1};
    static const char *const nm[6] = {"ER 0", "ER 90", "IR 0", "IR 90", "AB 0", "AB 90"};
    pst_capsule_params mean;
    pst_geometry g;
    unsigned t, j;
    int k;
    pst_capsule_params_nominal(&mean);
    pst_geometry_nominal(&g);
    if (pop_sample(&mean, 500, 1, trials) != 0) return;
    printf("\nPart B: Chapter-4 population (500 LHS trials of Table 4.2, seed 1), 5 N*m means with "
           "%s\n  %-8s", pst_effect_name(e), pst_effect_unit(e));
    for (k = 0; k < 6; k++) printf(" %8s", nm[k]);
    printf(" %10s %8s\n  %-8s", "sum z^2", "AB0 z", "ref");
    for (k = 0; k < 6; k++) printf(" %8.1f", ref[k]);
    printf("\n");
    for (j = 0; j < nv; j++) {
        double s[6] = {0}, z2 = 0.0;
        int n[6] = {0}, bad = 0;
        pst_effects fx;
        pst_effects_zero(&fx);
        if (pst_effects_set(&fx, e, (pst_real)vals[j]) != PST_OK) return;
        for (t = 0; t < 500; t++) {
            pst_laxity_metrics m;
            if (pst_capsule_init(&cap, &trials[t], &g, PST_SIDE_RIGHT) != PST_OK) continue;
            if (pst_effects_metrics_eval(&cap, &fx, &m) != PST_OK) {
                bad++; /* e.g. an insertion inside the neck cylinder */
                continue;
            }
            for (k = 0; k < 6; k++) {
                int i = (idx[k][0] * PST_METRIC_FLEXIONS + idx[k][1]) * PST_METRIC_TORQUES + 1;
                if (m.status[i] == PST_OK) {
                    s[k] += (double)m.angle_deg[i];
                    n[k]++;
                }
            }
        }
        printf("  %-8.3f", vals[j]);
        for (k = 0; k < 6; k++) {
            double mu = n[k] ? s[k] / n[k] : 0.0, z = (mu - ref[k]) / ref_sd[k];
            z2 += z * z;
            printf(" %8.1f", mu);
        }
        printf(" %10.2f %+8.2f  (%d trials rejected)\n", z2,
               ((n[4] ? s[4] / n[4] : 0.0) - ref[4]) / ref_sd[4], bad);
    }
    printf("  (z = (pst mean - dissertation mean) / dissertation SD)\n");
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "tables/seed_table3_1.csv";
    if (read_table(path) != 0) {
        fprintf(stderr, "case0: cannot read ten specimens from %s\n", path);
        return 1;
    }
    static const double kms[] = {0.0, 0.005, 0.01, 0.015, 0.02, 0.03, 0.04, 0.06};
    static const double necks[] = {0.0, 4.0, 6.0, 7.0, 7.5, 8.0};
    part_a();
    part_b(PST_EFFECT_MATRIX_STIFFNESS, kms, sizeof kms / sizeof kms[0]);
    part_b(PST_EFFECT_NECK_CONTACT, necks, sizeof necks / sizeof necks[0]);
    return 0;
}
