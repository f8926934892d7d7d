/* SPDX-License-Identifier: BSD-3-Clause */
/* population.c - inverse normal CDF, Latin-hypercube and Monte-Carlo sampling
 * of the Table 4.2 population and its per-metric summary. See population.h. */
#include "population.h"

#include <math.h>
#include <stdlib.h>

/* ------------------------------------------------------- normal quantile ---- */

#define SQRT2 1.41421356237309504880
#define SQRT2PI 2.50662827463100050242

double pop_norm_cdf(double x) { return 0.5 * erfc(-x / SQRT2); }

/* Acklam's approximation for p in (0, 0.5], then one Halley step. */
static double quantile_lower(double p)
{
    static const double a[6] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                -2.759285104469687e+02, 1.383577518672690e+02,
                                -3.066479806614716e+01, 2.506628277459239e+00};
    static const double b[5] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                -1.556989798598866e+02, 6.680131188771875e+01,
                                -1.328068155288572e+01};
    static const double c[6] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                -2.400758277161838e+00, -2.549732539343734e+00,
                                4.374664141464968e+00,  2.938163982698783e+00};
    static const double d[4] = {7.784695709041462e-03, 3.224671290700398e-01,
                                2.445134137142996e+00, 3.754408661907416e+00};
    const double p_low = 0.02425;
    double x, e, u;
    if (p < p_low) {
        double q = sqrt(-2.0 * log(p));
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    } else {
        double q = p - 0.5, r = q * q;
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
    }
    /* Halley: f(x) = Phi(x) - p, f' = phi(x), f''/f' = -x */
    e = pop_norm_cdf(x) - p;
    u = e * SQRT2PI * exp(0.5 * x * x);
    x = x - u / (1.0 + 0.5 * x * u);
    return x;
}

double pop_norm_quantile(double p)
{
    if (p != p) return p; /* NaN */
    if (p <= 0.0) return -HUGE_VAL;
    if (p >= 1.0) return HUGE_VAL;
    if (p > 0.5) return -quantile_lower(1.0 - p); /* 1 - p exact for p in [0.5, 1] */
    return quantile_lower(p);
}

/* ------------------------------------------------------ Latin hypercube ---- */

double pop_input_sd(int j) { return j < PST_SECTORS ? POP_STIFFNESS_SD : POP_PRESTRAIN_SD; }

double pop_input_mean(const pst_capsule_params *mean, int j)
{
    return j < PST_SECTORS ? (double)mean->stiffness[j] : (double)mean->prestrain[j - PST_SECTORS];
}

void pop_lhs_column(rng_xoshiro *rng, unsigned n, double u_lo, double u_hi, unsigned *perm,
                    double *z)
{
    unsigned i, t;
    for (i = 0; i < n; i++) perm[i] = i;
    for (i = n - 1; i > 0; i--) {
        unsigned r = (unsigned)rng_xoshiro_below(rng, (uint64_t)i + 1);
        unsigned tmp = perm[i];
        perm[i] = perm[r];
        perm[r] = tmp;
    }
    for (t = 0; t < n; t++) {
        double u = u_lo + (u_hi - u_lo) * ((double)perm[t] + rng_xoshiro_uniform(rng)) / (double)n;
        z[t] = pop_norm_quantile(u);
    }
}

int pop_sample(const pst_capsule_params *mean, unsigned n, uint64_t seed,
               pst_capsule_params *out)
{
    rng_xoshiro rng;
    unsigned *perm;
    double *z;
    unsigned t;
    int j;
    if (mean == NULL || out == NULL || n < POP_TRIALS_MIN || n > POP_TRIALS_MAX) return -1;
    perm = malloc(n * sizeof *perm);
    z = malloc(n * sizeof *z);
    if (perm == NULL || z == NULL) {
        free(perm);
        free(z);
        return -1;
    }
    for (t = 0; t < n; t++) out[t] = *mean;
    rng_xoshiro_seed(&rng, seed);
    for (j = 0; j < POP_INPUTS; j++) {
        double m = pop_input_mean(mean, j), sd = pop_input_sd(j);
        pop_lhs_column(&rng, n, POP_U_LO, POP_U_HI, perm, z);
        for (t = 0; t < n; t++) {
            double x = m + sd * z[t];
            if (j < PST_SECTORS)
                out[t].stiffness[j] = (pst_real)x;
            else
                out[t].prestrain[j - PST_SECTORS] = (pst_real)x;
        }
    }
    free(perm);
    free(z);
    return 0;
}

/* ------------------------------------------------------------ Monte Carlo ---- */

/* the normal source of one stream */
typedef double (*mc_normal)(void *rng);
static double mc_xorshift(void *rng) { return rng_xorshift_normal(rng); }
static double mc_lcg(void *rng) { return rng_lcg_normal(rng); }

static double mc_trunc(mc_normal normal, void *rng)
{
    for (;;) {
        double z = normal(rng);
        if (fabs(z) <= POP_TRUNC_Z) return z;
    }
}

static void mc_specimen(mc_normal normal, void *rng, pst_capsule_params *p)
{
    int s;
    pst_capsule_params_nominal(p);
    for (s = 0; s < PST_SECTORS; s++) {
        p->stiffness[s] += (pst_real)(POP_STIFFNESS_SD * mc_trunc(normal, rng));
        p->prestrain[s] += (pst_real)(POP_PRESTRAIN_SD * mc_trunc(normal, rng));
    }
}

void pop_mc_population(rng_xorshift *rng, int n, int convention, pst_capsule_params *out)
{
    int t;
    for (t = 0; t < n; t++) {
        mc_specimen(mc_xorshift, rng, &out[t]);
        out[t].convention = convention;
    }
}

void pop_mc_specimen(rng_lcg *rng, pst_capsule_params *out) { mc_specimen(mc_lcg, rng, out); }

/* ------------------------------------------------------------- summary ---- */

int pop_evaluate(const pst_capsule_params *trials, unsigned n, const pst_geometry *geometry,
                 pst_side side, pop_metric_summary summary[PST_METRIC_COUNT],
                 unsigned *failed_trial, const char **stage)
{
    double m2[PST_METRIC_COUNT];
    unsigned t;
    int i, rc;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        summary[i].mean_deg = 0.0;
        summary[i].sd_deg = 0.0;
        summary[i].n = summary[i].unreached = summary[i].preloaded = 0;
        m2[i] = 0.0;
    }
    for (t = 0; t < n; t++) {
        pst_capsule cap;
        pst_laxity_metrics lm;
        if ((rc = pst_capsule_init(&cap, &trials[t], geometry, side)) != PST_OK) {
            *failed_trial = t;
            *stage = "capsule";
            return rc;
        }
        if ((rc = pst_laxity_metrics_eval(&cap, &lm)) != PST_OK) {
            *failed_trial = t;
            *stage = "laxity";
            return rc;
        }
        for (i = 0; i < PST_METRIC_COUNT; i++) {
            pop_metric_summary *s = &summary[i];
            if (lm.status[i] == PST_OK) {
                double x = (double)lm.angle_deg[i], delta;
                s->n++;
                delta = x - s->mean_deg;
                s->mean_deg += delta / (double)s->n;
                m2[i] += delta * (x - s->mean_deg);
            } else if (lm.status[i] == PST_E_PRELOADED) {
                s->preloaded++;
            } else {
                s->unreached++;
            }
        }
    }
    for (i = 0; i < PST_METRIC_COUNT; i++)
        if (summary[i].n >= 2) summary[i].sd_deg = sqrt(m2[i] / (double)(summary[i].n - 1));
    return PST_OK;
}

/* ------------------------------------------------------------ selftest ---- */

static int st_failed;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void st_check(FILE *out, int ok, const char *what)
{
    fprintf(out, "%s %s\n", ok ? "ok  " : "FAIL", what);
    if (!ok) st_failed++;
}

int pop_selftest(FILE *out)
{
    /* Published vectors: SplitMix64 from state 1234567 (Rosetta Code,
     * "Pseudo-random numbers/Splitmix64"); xoshiro256** from s = {1, 2, 3, 4}. */
    static const uint64_t sm_want[5] = {
        UINT64_C(6457827717110365317), UINT64_C(3203168211198807973),
        UINT64_C(9817491932198370423), UINT64_C(4593380528125082431),
        UINT64_C(16408922859458223821)};
    static const uint64_t xo_want[6] = {
        UINT64_C(11520), UINT64_C(0), UINT64_C(1509978240), UINT64_C(1215971899390074240),
        UINT64_C(1216172134540287360), UINT64_C(607988272756665600)};
    /* Reference quantiles (16 significant digits, standard tables / AS241). */
    static const double q_ref[][2] = {
        {0.5, 0.0},
        {0.75, 0.6744897501960817},
        {0.9, 1.2815515655446004},
        {0.975, 1.9599639845400543},
        {0.02425, -1.9729610513118845},
        {0.99, 2.3263478740408408},
        {0.3, -0.5244005127080407},
        {0.05, -1.6448536269514722},
        {0.001, -3.0902323061678132},
        {1e-5, -4.2648907939228246},
        {1e-10, -6.3613409024040557},
        {1e-300, -37.047096299361201}};
    uint64_t x;
    rng_xoshiro rng;
    int i, ok;
    double worst, prev;
    st_failed = 0;

    x = 1234567;
    ok = 1;
    for (i = 0; i < 5; i++) ok &= rng_splitmix64(&x) == sm_want[i];
    st_check(out, ok, "splitmix64 reference vector (seed 1234567)");

    rng.s[0] = 1;
    rng.s[1] = 2;
    rng.s[2] = 3;
    rng.s[3] = 4;
    ok = 1;
    for (i = 0; i < 6; i++) ok &= rng_xoshiro_next(&rng) == xo_want[i];
    st_check(out, ok, "xoshiro256** reference vector (state 1,2,3,4)");

    rng_xoshiro_seed(&rng, 7);
    ok = 1;
    for (i = 0; i < 10000; i++) {
        double u = rng_xoshiro_uniform(&rng);
        uint64_t r = rng_xoshiro_below(&rng, 7);
        ok &= u >= 0.0 && u < 1.0 && r < 7;
    }
    st_check(out, ok, "uniform in [0,1) and bounded integers in range");

    worst = 0.0;
    for (i = 0; i < (int)(sizeof q_ref / sizeof q_ref[0]); i++) {
        double got = pop_norm_quantile(q_ref[i][0]);
        double err = fabs(got - q_ref[i][1]);
        if (err > worst) worst = err;
    }
    fprintf(out, "     inverse normal: worst error against the table %.3g\n", worst);
    st_check(out, worst <= 1e-12, "inverse normal CDF matches reference quantiles to 1e-12");

    /* round trip on [1e-300, 0.5]: the x error implied by the residual,
     * |Phi(x) - p| / phi(x), must stay below 1e-13 (a relative test on p would
     * be |x| times weaker in the tails); and strict monotonicity */
    worst = 0.0;
    prev = -HUGE_VAL;
    ok = 1;
    for (i = 1; i <= 5300; i++) {
        double p = i <= 5000 ? (double)i / 10000.0 : pow(10.0, -(double)(i - 5000));
        double q = pop_norm_quantile(p);
        double err = fabs(pop_norm_cdf(q) - p) / (exp(-0.5 * q * q) / SQRT2PI);
        if (err > worst) worst = err;
        if (i <= 5000) ok &= q > prev;
        prev = q;
    }
    fprintf(out, "     inverse normal: worst round-trip error in x %.3g\n", worst);
    st_check(out, worst <= 1e-13, "Phi(Phi^-1(p)) = p to 1e-13 in x, p in [1e-300, 0.5]");
    st_check(out, ok, "inverse normal CDF strictly increasing");
    ok = 1;
    for (i = 0; i < 1000; i++) {
        double p = 0.5 + (double)i / 2000.0; /* 1 - p is exact */
        ok &= pop_norm_quantile(p) == -pop_norm_quantile(1.0 - p);
    }
    ok &= pop_norm_quantile(0.0) == -HUGE_VAL && pop_norm_quantile(1.0) == HUGE_VAL;
    st_check(out, ok, "inverse normal CDF antisymmetric, +-inf at 0 and 1");

    {
        /* Latin hypercube: for each input, map the values back to stratum
         * coordinates k = (Phi((x - mean) / SD) - U_LO) / (U_HI - U_LO) * N; sorted, the
         * i-th must lie in stratum i, [i, i + 1) (tolerance 1e-3 of a stratum for
         * the rounding of the stored value to pst_real in a float build). */
        enum { N = 97 };
        pst_capsule_params mean, s[N];
        double k[N];
        int j, t;
        const double tol = sizeof(pst_real) < sizeof(double) ? 1e-3 : 1e-9;
        pst_capsule_params_nominal(&mean);
        ok = pop_sample(&mean, N, 1, s) == 0;
        for (j = 0; ok && j < POP_INPUTS; j++) {
            for (t = 0; t < N; t++) {
                double v = j < PST_SECTORS ? (double)s[t].stiffness[j]
                                           : (double)s[t].prestrain[j - PST_SECTORS];
                double u = pop_norm_cdf((v - pop_input_mean(&mean, j)) / pop_input_sd(j));
                k[t] = (u - POP_U_LO) / (POP_U_HI - POP_U_LO) * N;
            }
            qsort(k, N, sizeof k[0], cmp_double);
            for (t = 0; t < N; t++) ok &= k[t] >= (double)t - tol && k[t] < (double)(t + 1) + tol;
            ok &= s[N - 1].twist_deg == mean.twist_deg && s[N - 1].convention == mean.convention;
        }
        st_check(out, ok, "Latin hypercube: one trial per stratum for each of the 12 inputs");
    }
    return st_failed;
}
