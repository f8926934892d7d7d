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

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 100, adab = argc > 2 ? atoi(argv[2]) : -1;
    int conf[NE][NE], cnt[NE], e, k, c, fails = 0;
    double cpu = 0.0, cpu_max = 0.0;
    long runs = 0;
    pst_geometry g;
    pst_capsule_params start;
    int only = argc > 5 ? atoi(argv[5]) : -1;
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
            if (ms > cpu_max) cpu_max = ms;
            if (rc != PST_OK) {
                fails++;
                continue;
            }
            conf[e][res.cause]++;
            gain[e][cnt[e]] = res.heldout_baseline_rmse_deg > 0
                                  ? 1.0 - (double)res.heldout_extended_rmse_deg /
                                              (double)res.heldout_baseline_rmse_deg
                                  : 0.0;
            est_err[e][cnt[e]] = res.cause == e ? fabs((double)res.effect_value - cs.size) : -1.0;
            effect_rms[e][cnt[e]] = effect_size_rms(&cs);
            base_rmse[e][cnt[e]] = (double)res.baseline_rmse_deg;
            noise[e][cnt[e]] = cs.noise;
            cnt[e]++;
        }
    }
    printf("bench_diagnose: %d cases per effect, adab %s, nominal geometry with a %.0f mm head, "
           "wrap radius 3-%.0f mm, start nominal params\n", n,
           adab < 0 ? "random half" : (adab ? "all" : "none"), dc_head_mm, dc_wrap_max_mm);
    printf("confusion matrix (rows: hidden effect, columns: named cause)\n%18s", "");
    for (c = 0; c < NE; c++) printf(" %16s", pst_effect_name(c));
    printf("   correct\n");
    for (e = 0; e < NE; e++) {
        printf("%18s", pst_effect_name(e));
        for (c = 0; c < NE; c++) printf(" %16d", conf[e][c]);
        printf("   %5.1f %%\n", cnt[e] ? 100.0 * conf[e][e] / cnt[e] : 0.0);
    }
    printf("false discoveries on effect-free data: %d / %d = %.1f %%\n", cnt[0] - conf[0][0],
           cnt[0], cnt[0] ? 100.0 * (cnt[0] - conf[0][0]) / cnt[0] : 0.0);
    printf("%18s %14s %16s %16s %16s %12s\n", "effect", "median gain", "median |est-true|",
           "effect in data", "baseline RMSE", "noise SD");
    for (e = 0; e < NE; e++) {
        double ee[MAXN];
        int m = 0, i;
        for (i = 0; i < cnt[e]; i++)
            if (est_err[e][i] >= 0.0) ee[m++] = est_err[e][i];
        printf("%18s %13.1f%% %16.4g %15.3f° %15.3f° %11.3f°\n", pst_effect_name(e),
               100.0 * median(gain[e], cnt[e]), e ? median(ee, m) : 0.0,
               median(effect_rms[e], cnt[e]), median(base_rmse[e], cnt[e]),
               median(noise[e], cnt[e]));
    }
    printf("(gain = 1 - held-out extended / held-out baseline RMSE, medians over all cases of the "
           "row; effect in data = RMS change the hidden effect makes, noise-free; baseline RMSE = "
           "after calibrating the 12 sector parameters)\n");
    printf("CPU per diagnose: mean %.1f ms, worst %.1f ms over %ld runs; failures %d\n",
           runs ? cpu / runs : 0.0, cpu_max, runs, fails);
    return 0;
}
