/* SPDX-License-Identifier: BSD-3-Clause */
/* regress.c - dataset, stepwise training and validation of the Chapter-4 study. */
#include "regress.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "population.h"
#include "stepwise.h"

void rg_set_masks(int set, int *dof_mask, int *flexion_mask)
{
    /* dof bits: IR 1, ER 2, AD 4, AB 8; flexion bits over 0, 30, 45, 60, 90 */
    static const int dof[9] = {0xF, 0x3, 0xC, 0xF, 0x3, 0xC, 0xF, 0x3, 0xC};
    static const int flex[9] = {0x1B, 0x1B, 0x1B, 0x15, 0x15, 0x15, 0x11, 0x11, 0x11};
    *dof_mask = dof[set - 1];
    *flexion_mask = flex[set - 1];
}

/* the sphere every trial wraps: the nominal specimen's */
static pst_real nominal_wrap_diameter(void)
{
    pst_geometry g;
    pst_geometry_nominal(&g);
    return g.wrap_diameter;
}

/* Stratified truncated-normal scores, as pop_sample does for the 12 inputs. */
static int sample_scores(unsigned n, uint64_t seed, rg_trial *out)
{
    unsigned *perm = malloc(sizeof *perm * n), i;
    double *z = malloc(sizeof *z * n);
    double lo = pop_norm_cdf(-POP_PC_TRUNC_Z), hi = pop_norm_cdf(POP_PC_TRUNC_Z);
    rng_xoshiro rng;
    int j;
    if (perm == NULL || z == NULL) {
        free(perm);
        free(z);
        return -1;
    }
    rng_xoshiro_seed(&rng, seed);
    for (j = 0; j < PST_SHAPE_MODES; j++) {
        pop_lhs_column(&rng, n, lo, hi, perm, z);
        for (i = 0; i < n; i++) out[i].pcs[j] = (pst_real)z[i];
    }
    free(perm);
    free(z);
    return 0;
}

int rg_dataset(unsigned n, uint64_t seed, rg_trial *out, unsigned *excluded)
{
    pst_capsule_params mean, *p = malloc(sizeof *p * n);
    pst_capsule cap;
    pst_laxity_metrics m;
    pst_geometry g;
    unsigned i, bad = 0;
    int k, rc;
    if (p == NULL) return -1;
    pst_capsule_params_nominal(&mean);
    if (pop_sample(&mean, n, seed, p) != 0 || sample_scores(n, seed + 1, out) != 0) {
        free(p);
        return -1;
    }
    for (i = 0; i < n; i++) {
        out[i].params = p[i];
        out[i].ok = 0;
        for (k = 0; k < PST_METRIC_COUNT; k++) out[i].metric[k] = (pst_real)0;
        if ((rc = pst_shape_geometry(out[i].pcs, nominal_wrap_diameter(), &g)) != PST_OK ||
            (rc = pst_capsule_init(&cap, &p[i], &g, PST_SIDE_RIGHT)) != PST_OK) {
            /* an attachment inside the wrapped head: no capsule to simulate */
            if (rc == PST_E_INSIDE) {
                bad++;
                continue;
            }
            fprintf(stderr, "pst: dataset trial %u: %s\n", i, pst_strerror(rc));
            free(p);
            return -1;
        }
        if ((rc = pst_laxity_metrics_eval(&cap, &m)) != PST_OK) {
            fprintf(stderr, "pst: dataset trial %u: %s\n", i, pst_strerror(rc));
            free(p);
            return -1;
        }
        out[i].ok = 1;
        for (k = 0; k < PST_METRIC_COUNT; k++) {
            out[i].metric[k] = m.angle_deg[k];
            if (m.status[k] != PST_OK) out[i].ok = 0;
        }
        bad += !out[i].ok;
    }
    free(p);
    *excluded = bad;
    return 0;
}

static double output_value(const pst_capsule_params *p, int o)
{
    return o < PST_SECTORS ? (double)p->stiffness[o] : (double)p->prestrain[o - PST_SECTORS];
}

int rg_train(int set, const rg_trial *trials, unsigned n_train, pst_regression_set *model)
{
    int metric[PST_PREDICT_MAX_METRICS] = {0}, o, j, rc = -1, p;
    unsigned n_metrics, i, rows = 0;
    double *X = NULL, *y = NULL;
    memset(model, 0, sizeof *model);
    rg_set_masks(set, &model->dof_mask, &model->flexion_mask);
    {
        /* the library's own reading of the masks gives the term order */
        int d, f, q;
        n_metrics = 0;
        for (d = 0; d < PST_DOF_COUNT; d++)
            for (f = 0; f < PST_METRIC_FLEXIONS; f++)
                for (q = 0; q < PST_METRIC_TORQUES; q++)
                    if ((model->dof_mask >> d & 1) && (model->flexion_mask >> f & 1))
                        metric[n_metrics++] = (d * PST_METRIC_FLEXIONS + f) * PST_METRIC_TORQUES + q;
    }
    p = (int)n_metrics + PST_SHAPE_MODES;
    model->n_terms = p;
    for (j = 0; j < (int)n_metrics; j++) model->metric[j] = metric[j];
    X = malloc(sizeof *X * n_train * (size_t)p);
    y = malloc(sizeof *y * n_train);
    if (X == NULL || y == NULL) goto done;
    for (i = 0; i < n_train; i++) {
        if (!trials[i].ok) continue;
        for (j = 0; j < p; j++)
            X[(size_t)rows * (size_t)p + (size_t)j] = j < (int)n_metrics ? (double)trials[i].metric[metric[j]]
                                                                         : (double)trials[i].pcs[j - (int)n_metrics];
        rows++;
    }
    sw_input_range(X, (int)rows, p, model->input_min, model->input_max);
    model->training_trials = (int)rows;
    for (o = 0; o < PST_PREDICT_OUTPUTS; o++) {
        unsigned k = 0;
        for (i = 0; i < n_train; i++)
            if (trials[i].ok) y[k++] = output_value(&trials[i].params, o);
        if (sw_fit_real(X, (int)rows, p, y, &model->intercept[o], model->coef[o]) != 0) {
            fprintf(stderr, "pst: stepwise fit failed (set %d, output %d)\n", set, o);
            goto done;
        }
    }
    rc = 0;
done:
    free(X);
    free(y);
    return rc;
}

int rg_validate(const pst_regression_set *model, const rg_trial *trials, unsigned from, unsigned to,
                double *rmse, double *per_metric_sq, unsigned *n_used, unsigned *failed)
{
    int metric[PST_PREDICT_MAX_METRICS];
    unsigned n_metrics, t, i;
    pst_prediction pr;
    pst_capsule cap;
    pst_laxity_metrics m;
    pst_geometry g;
    int rc;
    *n_used = 0;
    *failed = 0;
    if (per_metric_sq) memset(per_metric_sq, 0, sizeof *per_metric_sq * PST_METRIC_COUNT);
    n_metrics = (unsigned)(model->n_terms - PST_SHAPE_MODES);
    memcpy(metric, model->metric, sizeof metric);
    for (t = from; t < to; t++) {
        double sq = 0;
        int ok = 1;
        rmse[t - from] = NAN;
        if (!trials[t].ok) continue;
        if ((rc = pst_predict_with(model, trials[t].metric, trials[t].pcs, &pr)) != PST_OK) {
            fprintf(stderr, "pst: predict trial %u: %s\n", t, pst_strerror(rc));
            return -1;
        }
        if (pr.n_out_of_bounds > 0 ||
            pst_shape_geometry(trials[t].pcs, nominal_wrap_diameter(), &g) != PST_OK ||
            pst_capsule_init(&cap, &pr.params, &g, PST_SIDE_RIGHT) != PST_OK ||
            pst_laxity_metrics_eval(&cap, &m) != PST_OK) {
            (*failed)++;
            continue;
        }
        for (i = 0; i < n_metrics; i++)
            if (m.status[metric[i]] != PST_OK) ok = 0;
        if (!ok) {
            (*failed)++;
            continue;
        }
        for (i = 0; i < n_metrics; i++) {
            double e = (double)m.angle_deg[metric[i]] - (double)trials[t].metric[metric[i]];
            sq += e * e;
            if (per_metric_sq) per_metric_sq[metric[i]] += e * e;
        }
        rmse[t - from] = sqrt(sq / n_metrics);
        (*n_used)++;
    }
    return 0;
}

unsigned rg_mean_sd(const double *x, unsigned n, double *mean, double *sd)
{
    double s = 0, ss = 0;
    unsigned i, k = 0;
    for (i = 0; i < n; i++)
        if (isfinite(x[i])) {
            s += x[i];
            k++;
        }
    *mean = k ? s / k : NAN;
    for (i = 0; i < n; i++)
        if (isfinite(x[i])) ss += (x[i] - *mean) * (x[i] - *mean);
    *sd = k > 1 ? sqrt(ss / (k - 1)) : 0.0;
    return k;
}

double rg_paired_t(const double *a, const double *b, unsigned n, double *t_out, unsigned *df_out)
{
    double d[RG_TRIALS], mean, sd, t;
    unsigned i, k = 0;
    for (i = 0; i < n && k < RG_TRIALS; i++)
        if (isfinite(a[i]) && isfinite(b[i])) d[k++] = a[i] - b[i];
    if (k < 2) return NAN;
    rg_mean_sd(d, k, &mean, &sd);
    t = sd > 0 ? mean / (sd / sqrt((double)k)) : 0.0;
    *t_out = t;
    *df_out = k - 1;
    /* two-sided: P(|T| > t) = I_{df/(df+t^2)}(df/2, 1/2) */
    return sw_incomplete_beta((k - 1.0) / (k - 1.0 + t * t), 0.5 * (k - 1.0), 0.5);
}

/* P(T > t) for Student's t on df degrees of freedom */
static double t_upper(double t, double df)
{
    double half = 0.5 * sw_incomplete_beta(df / (df + t * t), 0.5 * df, 0.5);
    return t >= 0.0 ? half : 1.0 - half;
}

double rg_paired_tost(const double *a, const double *b, unsigned n, double margin, double *mean_out,
                      double *lo_out, double *hi_out)
{
    double d[RG_TRIALS], mean, sd, se, p_lo, p_hi, tq;
    unsigned i, k = 0;
    for (i = 0; i < n && k < RG_TRIALS; i++)
        if (isfinite(a[i]) && isfinite(b[i])) d[k++] = a[i] - b[i];
    if (k < 3 || !(margin > 0.0)) return NAN;
    rg_mean_sd(d, k, &mean, &sd);
    se = sd / sqrt((double)k);
    if (!(se > 0.0)) return fabs(mean) < margin ? 0.0 : 1.0;
    /* H0: mean <= -margin (rejected by a large t) and H0: mean >= margin */
    p_lo = t_upper((mean + margin) / se, k - 1.0);
    p_hi = t_upper((margin - mean) / se, k - 1.0);
    /* the 90 % interval (two one-sided 5 % tests): t quantile by bisection on t_upper */
    {
        double lo = 0.0, hi = 50.0;
        int it;
        for (it = 0; it < 200; it++) { /* bound: 200 halvings */
            double mid = 0.5 * (lo + hi);
            if (t_upper(mid, k - 1.0) > 0.05) lo = mid;
            else hi = mid;
        }
        tq = 0.5 * (lo + hi);
    }
    if (mean_out != NULL) *mean_out = mean;
    if (lo_out != NULL) *lo_out = mean - tq * se;
    if (hi_out != NULL) *hi_out = mean + tq * se;
    return p_lo > p_hi ? p_lo : p_hi;
}
