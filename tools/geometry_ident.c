/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * geometry_ident.c - how well the diagnosis's laxity data determine the four
 * shape scores (the attachment geometry's PCA modes) beside the 12 sector
 * parameters: the linearised standard error of each score, in SD, on the
 * grids of the diagnosis studies (benchmarks/diag_cases.h: I-E curves at
 * 0/30/60/90 deg, 0.5-5 N*m, 80 rows; with the ad-ab curves, 160 rows).
 *   make build/double/tools/geometry_ident
 *   build/double/tools/geometry_ident [SPECIMENS] [NOISE_DEG]   (default 20, 0.35)
 * Per grid, the median over Table 4.2 specimens (dc_make, no effect, seeds
 * 960000 + k) on the mean shape with a 32 mm head: the SE of score j when
 * fitted alone (the sector parameters known), and with the 12 sector
 * parameters fitted too (sqrt of the diagonal of the inverse of J'J / noise^2,
 * J by central differences: 2 % of each stiffness, 0.005 of each pre-strain,
 * 0.05 SD of each score; inverted with a unit diagonal and a 1e-9 ridge, which
 * keeps an unloaded sector's 0 columns invertible).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../benchmarks/diag_cases.h"

#define NP (2 * PST_SECTORS + PST_SHAPE_MODES)

static dc_case cs;
static pst_capsule cap;
static double jac[PST_CALIB_MAX_OBS][NP];

static int solve_at(const pst_capsule_params *p, const pst_real *pcs, const pst_observation *pts,
                    unsigned m, pst_real *a)
{
    pst_geometry g;
    int st[PST_CALIB_MAX_OBS];
    unsigned i;
    if (pst_shape_geometry(pcs, (pst_real)DC_HEAD_MM, &g) != PST_OK) return -1;
    if (pst_effects_predict(p, &g, NULL, PST_SIDE_RIGHT, pts, m, &cap, a, st) != PST_OK) return -1;
    for (i = 0; i < m; i++)
        if (st[i] != PST_OK) return -1;
    return 0;
}

/* a := inverse of the n x n matrix a (Gauss-Jordan, partial pivoting) */
static int invert(double a[NP][NP], int n)
{
    double b[NP][NP];
    int i, j, k;
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) b[i][j] = i == j;
    for (k = 0; k < n; k++) {
        int p = k;
        for (i = k + 1; i < n; i++)
            if (fabs(a[i][k]) > fabs(a[p][k])) p = i;
        if (a[p][k] == 0.0) return -1;
        for (j = 0; j < n; j++) {
            double t = a[k][j];
            a[k][j] = a[p][j];
            a[p][j] = t;
            t = b[k][j];
            b[k][j] = b[p][j];
            b[p][j] = t;
        }
        for (i = 0; i < n; i++) {
            double f = a[i][k] / a[k][k];
            if (i == k) continue;
            for (j = 0; j < n; j++) {
                a[i][j] -= f * a[k][j];
                b[i][j] -= f * b[k][j];
            }
        }
        for (j = 0; j < n; j++) {
            b[k][j] /= a[k][k];
            a[k][j] /= a[k][k];
        }
    }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) a[i][j] = b[i][j];
    return 0;
}

/* diag_cases.h's other generator, not used here */
static int (*const unused_oof)(uint64_t, int, int, dc_case *) = dc_make_oof;

static int cmp(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return a < b ? -1 : a > b;
}

int main(int argc, char **argv)
{
    int ns = argc > 1 ? atoi(argv[1]) : 20, adab, k, j, l;
    double noise = argc > 2 ? atof(argv[2]) : 0.35;
    static double alone[PST_SHAPE_MODES][1000], joint[PST_SHAPE_MODES][1000];
    (void)unused_oof;
    if (ns < 1 || ns > 1000 || !(noise > 0.0)) return 2;
    printf("geometry_ident: %d specimens, noise %.3g deg; median SE of each shape score, SD\n", ns,
           noise);
    printf("%-26s %9s %9s %9s %9s\n", "grid / fit", "pc1", "pc2", "pc3", "pc4");
    for (adab = 0; adab <= 1; adab++) {
        int got = 0;
        for (k = 0; k < ns; k++) {
            static pst_observation pts[PST_CALIB_MAX_OBS];
            static pst_real ap[PST_CALIB_MAX_OBS], am[PST_CALIB_MAX_OBS];
            double a[NP][NP], d[NP];
            unsigned m, i;
            int ok = 1;
            if (dc_make(960000u + (uint64_t)k, PST_EFFECT_NONE, adab, &cs) != 0) continue;
            m = dc_grid(adab, pts);
            for (j = 0; j < NP && ok; j++) {
                pst_capsule_params pp = cs.truth, pm = cs.truth;
                pst_real sp[PST_SHAPE_MODES] = {0, 0, 0, 0}, sm[PST_SHAPE_MODES] = {0, 0, 0, 0};
                double h;
                if (j < PST_SECTORS) {
                    h = 0.02 * (double)pp.stiffness[j];
                    pp.stiffness[j] += (pst_real)h;
                    pm.stiffness[j] -= (pst_real)h;
                } else if (j < 2 * PST_SECTORS) {
                    h = 0.005;
                    pp.prestrain[j - PST_SECTORS] += (pst_real)h;
                    pm.prestrain[j - PST_SECTORS] -= (pst_real)h;
                } else {
                    h = 0.05;
                    sp[j - 2 * PST_SECTORS] = (pst_real)h;
                    sm[j - 2 * PST_SECTORS] = (pst_real)-h;
                }
                ok = solve_at(&pp, sp, pts, m, ap) == 0 && solve_at(&pm, sm, pts, m, am) == 0;
                for (i = 0; ok && i < m; i++) jac[i][j] = ((double)ap[i] - (double)am[i]) / (2.0 * h);
            }
            if (!ok) continue;
            for (j = 0; j < NP; j++)
                for (l = 0; l < NP; l++) {
                    double s = 0.0;
                    for (i = 0; i < m; i++) s += jac[i][j] * jac[i][l];
                    a[j][l] = s / (noise * noise);
                }
            for (j = 0; j < NP; j++) d[j] = a[j][j] > 0.0 ? sqrt(a[j][j]) : 1.0;
            for (j = 0; j < PST_SHAPE_MODES; j++)
                alone[j][got] = 1.0 / sqrt(a[2 * PST_SECTORS + j][2 * PST_SECTORS + j]);
            for (j = 0; j < NP; j++) /* unit diagonal; a ridge for an unloaded sector's 0 column */
                for (l = 0; l < NP; l++) a[j][l] = a[j][l] / (d[j] * d[l]) + (j == l ? 1e-9 : 0.0);
            if (invert(a, NP) != 0) continue;
            for (j = 0; j < PST_SHAPE_MODES; j++)
                joint[j][got] = sqrt(a[2 * PST_SECTORS + j][2 * PST_SECTORS + j]) / d[2 * PST_SECTORS + j];
            got++;
        }
        for (l = 0; l < 2; l++) {
            printf("%-7s %3u rows, %-8s", adab ? "IE+AdAb" : "IE", adab ? 160u : 80u,
                   l ? "with 12" : "alone");
            for (j = 0; j < PST_SHAPE_MODES; j++) {
                double *v = l ? joint[j] : alone[j];
                qsort(v, (size_t)got, sizeof *v, cmp);
                printf(" %9.3f", got ? v[got / 2] : -1.0);
            }
            printf("   (%d specimens)\n", got);
        }
    }
    return 0;
}
