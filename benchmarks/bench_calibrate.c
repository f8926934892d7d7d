/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_calibrate.c - the calibration targets (docs/findings.md "Calibration") over held-out
 * synthetic specimens (Table 4.2 Latin hypercube, a seed the CLI population
 * and its training trials (seed 1) do not use):
 *   1. noise-free: laxity RMSE over the 40 metrics after refinement
 *      (target <= 0.2 deg), beside the start's (nominal params: no regression
 *      in this build) and the dissertation's regression 1.8 +- 0.8 deg;
 *   2. 0.5 deg Gaussian rotation noise: how often the 95 % bands contain the
 *      true laxity and the 95 % intervals the true parameters (target 90-99 %),
 *      noise estimated from the residuals, and given;
 *   3. wall-clock ms per calibration (target <= 50, aim <= 10) and the ratio to
 *      the dissertation's 72 h of simulated annealing.
 * Usage: bench_calibrate [SPECIMENS]   (default 200; reported, not pass/fail)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "population.h"
#include "pst.h"

#define HELDOUT_SEED 5005u
#define NOISE_SEED 4242u
#define NOISE_DEG 0.5
#define MAX_SPECIMENS 5000

static pst_calibrate_work work;
static pst_calibrate_result result;
static pst_capsule_params trials[MAX_SPECIMENS];

static double now_ms(clockid_t c)
{
    struct timespec t;
    clock_gettime(c, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

static double param_value(const pst_capsule_params *p, int j)
{
    return j < 6 ? (double)p->stiffness[j]
                 : (j < 12 ? (double)p->prestrain[j - 6] : (double)p->twist_deg);
}

typedef struct stats {
    double sum, sum2, max;
    long n;
} stats;
static void add(stats *s, double v)
{
    s->sum += v;
    s->sum2 += v * v;
    if (s->n == 0 || v > s->max) s->max = v;
    s->n++;
}
static double mean(const stats *s) { return s->n ? s->sum / (double)s->n : 0.0; }
static double sd(const stats *s)
{
    double m = mean(s);
    return s->n > 1 ? sqrt(fmax(0.0, (s->sum2 - (double)s->n * m * m) / (double)(s->n - 1))) : 0.0;
}

typedef struct study {
    stats rmse, start, ms, cpu, iters;
    long cover_m, n_m, cover_p, n_p, cover_all, n_all, undetermined, failed;
    int max_evals;
} study;

/* one study: n specimens, noise (deg, 0 = none), noise given to the fit or not,
 * twist random and fitted or held */
static void run_study(int n, double noise, int give_noise, int twist, study *st)
{
    pst_geometry g;
    pst_capsule_params nominal;
    rng_xoshiro rng;
    int i, j;
    memset(st, 0, sizeof *st);
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&nominal);
    rng_xoshiro_seed(&rng, NOISE_SEED + (uint64_t)(twist * 2 + give_noise));
    for (i = 0; i < n; i++) {
        pst_capsule_params truth = trials[i];
        pst_capsule cap;
        pst_laxity_metrics m;
        pst_observation o[PST_METRIC_COUNT];
        pst_calibrate_options opt;
        double t0, t1, c0, c1, se = 0.0;
        int k = 0, ne = 0, rc;
        if (twist) truth.twist_deg = (pst_real)(33.5 + 10.0 * (2.0 * rng_xoshiro_uniform(&rng) - 1.0));
        if (pst_capsule_init(&cap, &truth, &g, PST_SIDE_RIGHT) != PST_OK ||
            pst_laxity_metrics_eval(&cap, &m) != PST_OK) {
            st->failed++;
            continue;
        }
        for (j = 0; j < PST_METRIC_COUNT; j++) {
            double z = 0.0;
            if (m.status[j] != PST_OK) continue;
            if (noise > 0.0)
                z = pop_norm_quantile(rng_xoshiro_uniform(&rng) * (1.0 - 1e-12) + 5e-13);
            o[k].dof = j / 10;
            o[k].flexion_deg = pst_metric_flexion_deg[(j / 2) % 5];
            o[k].torque_Nm = pst_metric_torque_Nm[j % 2];
            o[k].angle_deg = (pst_real)((double)m.angle_deg[j] + noise * z);
            k++;
        }
        memset(&opt, 0, sizeof opt);
        opt.fit_twist = twist;
        opt.noise_deg = give_noise ? (pst_real)noise : PST_R(0.0);
        t0 = now_ms(CLOCK_MONOTONIC);
        c0 = now_ms(CLOCK_THREAD_CPUTIME_ID);
        rc = pst_calibrate(&g, &nominal, o, (unsigned)k, &opt, &work, &result, NULL);
        c1 = now_ms(CLOCK_THREAD_CPUTIME_ID);
        t1 = now_ms(CLOCK_MONOTONIC);
        if (rc != PST_OK) {
            st->failed++;
            continue;
        }
        add(&st->ms, t1 - t0);
        add(&st->cpu, c1 - c0);
        add(&st->iters, result.iterations);
        if (result.evaluations > st->max_evals) st->max_evals = result.evaluations;
        add(&st->start, (double)result.start_rmse_deg);
        for (j = 0; j < PST_METRIC_COUNT; j++) {
            double d;
            if (m.status[j] != PST_OK || result.metric_status[j] != PST_OK) continue;
            d = (double)result.metric_deg[j] - (double)m.angle_deg[j];
            se += d * d;
            ne++;
            st->n_m++;
            if (fabs(d) <= (double)result.metric_band_deg[j]) st->cover_m++;
        }
        add(&st->rmse, sqrt(se / (ne ? ne : 1)));
        for (j = 0; j < result.n_params; j++) {
            int in = fabs(param_value(&result.params, j) - param_value(&truth, j)) <=
                     (double)result.interval_factor * (double)result.std_error[j];
            st->n_all++;
            st->cover_all += in;
            if (result.determined[j] == PST_CALIB_DETERMINED) {
                st->n_p++;
                st->cover_p += in;
            } else {
                st->undetermined++;
            }
        }
    }
}

static void report(const char *title, int n, const study *st)
{
    printf("%s (%d specimens, %ld failed):\n", title, n, st->failed);
    printf("  laxity RMSE vs truth after refinement: %.4f +- %.4f deg, worst %.4f deg\n",
           mean(&st->rmse), sd(&st->rmse), st->rmse.max);
    printf("  start (nominal params, no regression seed yet): %.2f +- %.2f deg, worst %.2f deg\n",
           mean(&st->start), sd(&st->start), st->start.max);
    printf("  95%% laxity bands cover the truth: %.1f %% (%ld/%ld)\n",
           st->n_m ? 100.0 * (double)st->cover_m / (double)st->n_m : 0.0, st->cover_m, st->n_m);
    printf("  95%% intervals cover the true parameter: determined %.1f %% (%ld/%ld), "
           "all fitted %.1f %% (%ld/%ld); undetermined per specimen %.2f\n",
           st->n_p ? 100.0 * (double)st->cover_p / (double)st->n_p : 0.0, st->cover_p, st->n_p,
           st->n_all ? 100.0 * (double)st->cover_all / (double)st->n_all : 0.0, st->cover_all,
           st->n_all, n ? (double)st->undetermined / (double)(n - st->failed) : 0.0);
    printf("  time per calibration: CPU mean %.2f ms, worst %.2f ms; wall clock mean %.2f ms, "
           "worst %.2f ms\n", mean(&st->cpu), st->cpu.max, mean(&st->ms), st->ms.max);
    printf("  %.1f +- %.1f iterations, at most %d residual evaluations (hard limit %d)\n",
           mean(&st->iters), sd(&st->iters), st->max_evals, PST_CALIB_MAX_EVALS);
    printf("  ratio to the dissertation's 72 h per specimen (CPU): %.2g (mean), %.2g (worst)\n",
           72.0 * 3600e3 / mean(&st->cpu), 72.0 * 3600e3 / st->cpu.max);
}

int main(int argc, char **argv)
{
    pst_capsule_params nominal;
    study st;
    int n = argc > 1 ? atoi(argv[1]) : 200;
    if (n < 2 || n > MAX_SPECIMENS) {
        fprintf(stderr, "usage: bench_calibrate [SPECIMENS 2..%d]\n", MAX_SPECIMENS);
        return 2;
    }
    pst_capsule_params_nominal(&nominal);
    if (pop_sample(&nominal, (unsigned)n, HELDOUT_SEED, trials) != 0) return 1;
    printf("pst %s calibration benchmark: held-out Table 4.2 specimens (LHS seed %u), "
           "all 40 metrics measured\n", pst_version_string(), HELDOUT_SEED);
    printf("dissertation: regression 1.8 +- 0.8 deg (set 1, synthetic), cadavers 4.5 deg; "
           "optimised FE models 5.0 deg after ~72 h each\n");
    run_study(n, 0.0, 0, 0, &st);
    report("noise-free, 12 parameters", n, &st);
    run_study(n, NOISE_DEG, 0, 0, &st);
    report("0.5 deg noise, estimated from the residuals, 12 parameters", n, &st);
    run_study(n, NOISE_DEG, 1, 0, &st);
    report("0.5 deg noise, given (--noise 0.5), 12 parameters", n, &st);
    run_study(n, NOISE_DEG, 0, 1, &st);
    report("0.5 deg noise, estimated, twist random 33.5 +- 10 deg and fitted (13 parameters)", n, &st);
    return 0;
}
