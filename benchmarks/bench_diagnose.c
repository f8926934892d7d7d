/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_diagnose.c - hidden-effect study of pst_diagnose (docs/findings.md):
 * N cases per true effect (default 100; none, twist, neutral_offset,
 * wrap_radius, matrix_stiffness), design sizes and noise of diag_cases.h,
 * ad-abduction curves in a random half of the cases. Prints the confusion
 * matrix, the false-discovery rate on effect-free data, per effect the
 * median held-out gain and the estimate error, the effect's own size in the
 * data (RMS of the noise-free change it makes) and how much of it the
 * baseline absorbs, and CPU time per diagnose.
 *   build/double/bench/bench_diagnose [N] [adab: 0 | 1 | -1 random (default)]
 *                                     [HEAD_MM WRAP_MAX_MM] [EFFECT]
 *   build/double/bench/bench_diagnose oof [N] [adab] [GIVEN_NOISE: 0 | 1]
 *   build/double/bench/bench_diagnose case|oofcase EFFECT|MECHANISM SEED [REPEAT [FILE]]
 *     (one case, REPEAT times, and written to FILE as a pst-measured v1 file)
 * The verdict columns: adequate, a named cause, unexplained (the goodness of
 * fit). "oof": N cases per mechanism outside the candidate list
 * (dc_make_oof), the verdicts, how many with a baseline worse than 1.5 x the
 * noise are unexplained with the worst cell where the mechanism acts, the
 * outlier rows found.
 * e.g. "100 -1 38 4 3": the wrap radius alone, 3-4 mm on the nominal 38 mm
 * sphere (6 mm would put the rim inside it).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "diag_cases.h"
#include "pst.h"

#define NE PST_EFFECT_COUNT
#define MAXN 1000

static dc_case cs;
static pst_diagnose_work work;
static pst_diagnose_result res;
static double gain[NE][MAXN], est_err[NE][MAXN], effect_rms[NE][MAXN], base_rmse[NE][MAXN],
    noise[NE][MAXN];

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n)
{
    if (n == 0) return 0.0;
    qsort(v, (size_t)n, sizeof *v, cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* RMS over the case's points of (with effect - without), noise-free */
static double effect_size_rms(const dc_case *c)
{
    static pst_capsule cap;
    pst_geometry g;
    pst_real a[PST_CALIB_MAX_OBS], b[PST_CALIB_MAX_OBS];
    int sa[PST_CALIB_MAX_OBS], sb[PST_CALIB_MAX_OBS];
    double s = 0.0;
    unsigned i, n = 0;
    dc_geometry(&g);
    if (pst_effects_predict(&c->truth, &g, &c->fx, PST_SIDE_RIGHT, c->obs, c->n, &cap, a, sa) ||
        pst_effects_predict(&c->truth, &g, NULL, PST_SIDE_RIGHT, c->obs, c->n, &cap, b, sb))
        return -1.0;
    for (i = 0; i < c->n; i++)
        if (sa[i] == PST_OK && sb[i] == PST_OK) {
            double d = (double)a[i] - (double)b[i];
            s += d * d;
            n++;
        }
    return n ? sqrt(s / n) : -1.0;
}

/* columns of the verdict tables: adequate, a cause per effect, the geometry
 * (PST_DIAG_GEOMETRY = NE), unexplained (UX) */
#define UX (NE + 1)
#define NV (NE + 2)
static int verdict_column(const pst_diagnose_result *r)
{
    if (r->verdict == PST_DIAG_UNEXPLAINED) return UX;
    return r->verdict == PST_DIAG_CAUSE ? r->cause : 0;
}

static void verdict_header(void)
{
    int c;
    printf("%18s %12s", "", "adequate");
    for (c = 1; c < NE; c++) printf(" %16s", pst_effect_name(c));
    printf(" %9s %12s", "geometry", "unexplained");
}

/* 1 when the worst baseline cell lies where the mechanism's own noise-free
 * change (clean - base, mean per dof x flexion) is at least half its largest */
static int right_region(const dc_case *c, const pst_diagnose_result *r)
{
    double eff[PST_DOF_COUNT][4] = {{0}}, big = 0.0;
    int cnt[PST_DOF_COUNT][4] = {{0}}, d, f, w = r->worst_cell;
    unsigned i;
    if (w < 0) return 0;
    for (i = 0; i < c->n; i++) {
        int ff = (int)(c->obs[i].flexion_deg / 30);
        eff[c->obs[i].dof][ff] += c->clean[i] - c->base[i];
        cnt[c->obs[i].dof][ff]++;
    }
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < 4; f++) {
            if (cnt[d][f]) eff[d][f] /= cnt[d][f];
            if (fabs(eff[d][f]) > big) big = fabs(eff[d][f]);
        }
    f = (int)(r->cell_flexion_deg[w] / 30);
    return fabs(eff[r->cell_dof[w]][f]) >= 0.5 * big;
}

/* Out-of-family study: mechanisms outside the candidate list (diag_cases.h). */
static int out_of_family(int n, int adab, int given_noise)
{
    int conf[DC_OOF_COUNT][NV], cnt[DC_OOF_COUNT], bad[DC_OOF_COUNT], bad_unexpl[DC_OOF_COUNT],
        region[DC_OOF_COUNT], bad_named[DC_OOF_COUNT], m, k, c, fails = 0, wrong = 0, total = 0,
        out_hit = 0, out_true = 0, out_false = 0, bad_all = 0, bad_right = 0;
    double cpu_max = 0.0, cpu = 0.0;
    uint64_t worst_seed = 0;
    int worst_row = 0;
    unsigned worst_n = 0;
    pst_geometry g;
    pst_capsule_params start;
    pst_diagnose_options opt;
    memset(conf, 0, sizeof conf);
    memset(cnt, 0, sizeof cnt);
    memset(bad, 0, sizeof bad);
    memset(bad_unexpl, 0, sizeof bad_unexpl);
    memset(region, 0, sizeof region);
    memset(bad_named, 0, sizeof bad_named);
    dc_geometry(&g);
    pst_capsule_params_nominal(&start);
    for (m = 0; m < DC_OOF_COUNT; m++)
        for (k = 0; k < n; k++) {
            uint64_t seed = 8000000u + (uint64_t)m * 100000u + (uint64_t)k;
            clock_t t0;
            double ms;
            unsigned i;
            int rc, tries = 0;
            while (dc_make_oof(seed, m, adab, &cs) != 0 && tries < 10) {
                seed += 50000u;
                tries++;
            }
            if (tries == 10) {
                fails++;
                continue;
            }
            memset(&opt, 0, sizeof opt);
            if (given_noise) opt.noise_deg = (pst_real)cs.noise;
            t0 = clock();
            rc = pst_diagnose(&g, &start, cs.obs, cs.n, &opt, &work, &res);
            ms = 1e3 * (double)(clock() - t0) / CLOCKS_PER_SEC;
            cpu += ms;
            if (ms > cpu_max) {
                cpu_max = ms;
                worst_seed = seed;
                worst_row = m;
                worst_n = cs.n;
            }
            if (rc != PST_OK) {
                fails++;
                continue;
            }
            cnt[m]++;
            total++;
            c = verdict_column(&res);
            conf[m][c]++;
            /* wrong: a cause other than the mechanism's own candidate (dc_oof_effect) */
            if (res.verdict == PST_DIAG_CAUSE && res.cause != dc_oof_effect[m]) wrong++;
            if ((double)res.baseline_rmse_deg > 1.5 * cs.noise) {
                bad[m]++;
                bad_all++;
                if (res.verdict == PST_DIAG_UNEXPLAINED) {
                    int rr = right_region(&cs, &res);
                    bad_unexpl[m]++;
                    region[m] += rr;
                    bad_right += rr;
                } else if (res.verdict == PST_DIAG_CAUSE && res.cause == dc_oof_effect[m]) {
                    bad_named[m]++;
                    bad_right++;
                }
            }
            for (i = 0; i < cs.n; i++) {
                out_true += cs.outlier[i];
                out_hit += cs.outlier[i] && res.outlier[i];
                out_false += !cs.outlier[i] && res.outlier[i];
            }
        }
    printf("bench_diagnose oof: %d cases per mechanism outside the candidate list, adab %s, "
           "noise %s\n", n, adab < 0 ? "random half" : (adab ? "all" : "none"),
           given_noise ? "given (the true SD)" : "estimated from the curves");
    printf("verdicts (rows: hidden mechanism)\n");
    verdict_header();
    printf("   baseline>1.5 noise: unexplained, right region; named its own candidate\n");
    for (m = 0; m < DC_OOF_COUNT; m++) {
        printf("%18s %12d", dc_oof_name[m], conf[m][0]);
        for (c = 1; c < NE; c++) printf(" %16d", conf[m][c]);
        printf(" %9d %12d   %3d: %3d (%5.1f %%), %3d; %3d\n", conf[m][NE], conf[m][UX], bad[m], bad_unexpl[m],
               bad[m] ? 100.0 * bad_unexpl[m] / bad[m] : 0.0, region[m], bad_named[m]);
    }
    printf("attributed to a wrong candidate: %d / %d = %.1f %% (torque_offset and pubofemoral "
           "are candidates of their own mechanisms)\n", wrong, total,
           total ? 100.0 * wrong / total : 0.0);
    printf("baseline worse than 1.5 x noise: %d; right (own candidate named, or unexplained with "
           "the worst cell in the right region): %d = %.1f %%\n", bad_all, bad_right,
           bad_all ? 100.0 * bad_right / bad_all : 0.0);
    printf("outlier rows: %d of %d flagged; %d good rows flagged\n", out_hit, out_true, out_false);
    printf("CPU per diagnose: mean %.1f ms, worst %.1f ms (%s, seed %llu, %u rows); failures %d\n",
           total ? cpu / total : 0.0, cpu_max, dc_oof_name[worst_row],
           (unsigned long long)worst_seed, worst_n, fails);
    return 0;
}

/* One case (dc_make, or dc_make_oof with oof), diagnosed REPEAT times: the
 * verdict and the CPU time of each run (for profiling the worst case). */
static int one_case(int oof, int e, uint64_t seed, int repeat, const char *file)
{
    pst_geometry g;
    pst_capsule_params start;
    int k, rc = PST_OK;
    dc_geometry(&g);
    pst_capsule_params_nominal(&start);
    if ((oof ? dc_make_oof(seed, e, -1, &cs) : dc_make(seed, e, -1, &cs)) != 0) return 1;
    if (file != NULL) { /* the case as a pst-measured v1 file, for the CLI */
        FILE *f = fopen(file, "w");
        unsigned i;
        if (f == NULL) return 1;
        fprintf(f, "# pst-measured v1\n# side=right\n# head_diameter_mm=%g\n"
                   "dof,flexion_deg,torque_Nm,angle_deg\n", dc_head_mm);
        for (i = 0; i < cs.n; i++)
            fprintf(f, "%s,%.17g,%.17g,%.17g\n", pst_dof_name((pst_dof)cs.obs[i].dof),
                    (double)cs.obs[i].flexion_deg, (double)cs.obs[i].torque_Nm,
                    (double)cs.obs[i].angle_deg);
        if (fclose(f) != 0) return 1;
    }
    for (k = 0; k < repeat; k++) {
        clock_t t0 = clock();
        rc = pst_diagnose(&g, &start, cs.obs, cs.n, NULL, &work, &res);
        printf("case %s %llu, %u rows: rc %d, verdict %d, cause %s, outliers %d, %.1f ms\n",
               oof ? dc_oof_name[e] : pst_effect_name(e), (unsigned long long)seed, cs.n, rc,
               res.verdict, res.cause == PST_DIAG_GEOMETRY ? "geometry" : pst_effect_name(res.cause),
               res.n_outliers,
               1e3 * (double)(clock() - t0) / CLOCKS_PER_SEC);
    }
    return rc != PST_OK;
}

int main(int argc, char **argv)
{
    int n, adab;
    int conf[NE][NV], cnt[NE], e, k, c, fails = 0;
    double cpu = 0.0, cpu_max = 0.0;
    long runs = 0;
    uint64_t worst_seed = 0;
    int worst_row = 0;
    unsigned worst_n = 0;
    pst_geometry g;
    pst_capsule_params start;
    int only = argc > 5 ? atoi(argv[5]) : -1;
    if (argc > 3 && (strcmp(argv[1], "case") == 0 || strcmp(argv[1], "oofcase") == 0))
        return one_case(argv[1][0] == 'o', atoi(argv[2]), strtoull(argv[3], NULL, 10),
                        argc > 4 ? atoi(argv[4]) : 1, argc > 5 ? argv[5] : NULL);
    if (argc > 1 && strcmp(argv[1], "oof") == 0) {
        n = argc > 2 ? atoi(argv[2]) : 50;
        if (n < 1 || n > MAXN) n = 50;
        return out_of_family(n, argc > 3 ? atoi(argv[3]) : -1, argc > 4 ? atoi(argv[4]) : 0);
    }
    n = argc > 1 ? atoi(argv[1]) : 100;
    adab = argc > 2 ? atoi(argv[2]) : -1;
    if (argc > 4) {
        dc_head_mm = atof(argv[3]);
        dc_wrap_max_mm = atof(argv[4]);
    }
    if (n < 1 || n > MAXN) n = 100;
    memset(conf, 0, sizeof conf);
    memset(cnt, 0, sizeof cnt);
    dc_geometry(&g);
    pst_capsule_params_nominal(&start);
    for (e = 0; e < NE; e++) {
        for (k = 0; k < n && (only < 0 || only == e); k++) {
            uint64_t seed = 7000000u + (uint64_t)e * 100000u + (uint64_t)k;
            clock_t t0;
            double ms;
            int rc, tries = 0;
            while (dc_make(seed, e, adab, &cs) != 0 && tries < 10) {
                seed += 50000u;
                tries++;
            }
            if (tries == 10) {
                fails++;
                continue;
            }
            t0 = clock();
            rc = pst_diagnose(&g, &start, cs.obs, cs.n, NULL, &work, &res);
            ms = 1e3 * (double)(clock() - t0) / CLOCKS_PER_SEC;
            cpu += ms;
            runs++;
            if (ms > cpu_max) {
                cpu_max = ms;
                worst_seed = seed;
                worst_row = e;
                worst_n = cs.n;
            }
            if (rc != PST_OK) {
                fails++;
                continue;
            }
            conf[e][verdict_column(&res)]++;
            gain[e][cnt[e]] = res.heldout_baseline_rmse_deg > 0
                                  ? 1.0 - (double)res.heldout_extended_rmse_deg /
                                              (double)res.heldout_baseline_rmse_deg
                                  : 0.0;
            est_err[e][cnt[e]] = res.cause == e ? fabs((double)res.effect_value - cs.size) : -1.0;
            effect_rms[e][cnt[e]] = effect_size_rms(&cs);
            base_rmse[e][cnt[e]] = (double)res.baseline_rmse_deg;
            noise[e][cnt[e]] = (double)res.noise_deg / cs.noise;
            cnt[e]++;
        }
    }
    printf("bench_diagnose: %d cases per effect, adab %s, nominal geometry with a %.0f mm head, "
           "wrap radius 3-%.0f mm, start nominal params, noise estimated\n", n,
           adab < 0 ? "random half" : (adab ? "all" : "none"), dc_head_mm, dc_wrap_max_mm);
    printf("verdicts (rows: hidden effect; columns: adequate, the named cause, unexplained)\n");
    verdict_header();
    printf("   correct\n");
    for (e = 0; e < NE; e++) {
        printf("%18s %12d", pst_effect_name(e), conf[e][0]);
        for (c = 1; c < NE; c++) printf(" %16d", conf[e][c]);
        printf(" %9d %12d   %5.1f %%\n", conf[e][NE], conf[e][UX], cnt[e] ? 100.0 * conf[e][e] / cnt[e] : 0.0);
    }
    printf("false discoveries on effect-free data (a cause named): %d / %d = %.1f %%; "
           "unexplained: %d\n", cnt[0] - conf[0][0] - conf[0][UX], cnt[0],
           cnt[0] ? 100.0 * (cnt[0] - conf[0][0] - conf[0][UX]) / cnt[0] : 0.0, conf[0][UX]);
    printf("%18s %14s %16s %16s %16s %14s\n", "effect", "median gain", "median |est-true|",
           "effect in data", "baseline RMSE", "noise est/true");
    for (e = 0; e < NE; e++) {
        double ee[MAXN];
        int m = 0, i;
        for (i = 0; i < cnt[e]; i++)
            if (est_err[e][i] >= 0.0) ee[m++] = est_err[e][i];
        printf("%18s %13.1f%% %16.4g %15.3f° %15.3f° %14.3f\n", pst_effect_name(e),
               100.0 * median(gain[e], cnt[e]), e ? median(ee, m) : 0.0,
               median(effect_rms[e], cnt[e]), median(base_rmse[e], cnt[e]),
               median(noise[e], cnt[e]));
    }
    printf("(gain = 1 - held-out extended / held-out baseline RMSE, medians over all cases of the "
           "row; effect in data = RMS change the hidden effect makes, noise-free; baseline RMSE = "
           "after calibrating the 12 sector parameters; noise est/true = median ratio of the "
           "diagnosis's noise estimate to the true SD)\n");
    printf("CPU per diagnose: mean %.1f ms, worst %.1f ms (%s, seed %llu, %u rows) over %ld runs; "
           "failures %d\n", runs ? cpu / runs : 0.0, cpu_max, pst_effect_name(worst_row),
           (unsigned long long)worst_seed, worst_n, runs, fails);
    return 0;
}
