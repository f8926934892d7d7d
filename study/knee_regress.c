/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_regress.c - dataset, stepwise training and validation of the knee's
 * instant calibration (knee_regress.h). */
#include "knee_regress.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "population.h"
#include "stepwise.h"

#define KR_INPUTS_PER_STRUCTURE 8

static const int step_index[PST_KNEE_PREDICT_STEPS] = PST_KNEE_PREDICT_STEP_INDEX;

void kr_set_masks(int set, int *vv_mask, int *ap_mask)
{
    /* bit f: the curve at 30 f degrees */
    static const int vv[PST_KNEE_PREDICT_SETS] = {0xF, 0x7, 0xF, 0x7, 0x9, 0x1};
    static const int ap[PST_KNEE_PREDICT_SETS] = {0x7, 0x7, 0x0, 0x0, 0x2, 0x1};
    *vv_mask = vv[set - 1];
    *ap_mask = ap[set - 1];
}

const char *kr_set_name(int set)
{
    static const char *const name[PST_KNEE_PREDICT_SETS] = {
        "VV 0/30/60/90 + AP 0/30/60", "VV 0/30/60 + AP 0/30/60", "VV 0/30/60/90",
        "VV 0/30/60", "VV 0/90 + AP 30", "VV 0 + AP 0"};
    return set >= 1 && set <= PST_KNEE_PREDICT_SETS ? name[set - 1] : "?";
}

/* the structures of the anchor knee that are fitted (bundles present, not OTHER) */
static void anchor_structures(int present[PST_KNEE_STRUCTURES])
{
    unsigned i;
    int s;
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) present[s] = 0;
    for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++) {
        pst_knee_bundle b;
        if (pst_knee_anchor_bundle(i, &b) == PST_OK && b.structure != PST_KNEE_OTHER) present[b.structure] = 1;
    }
}

int kr_trial_knee(const kr_trial *t, pst_knee *knee)
{
    static pst_knee_bundle b[PST_KNEE_ANCHOR_BUNDLES];
    pst_knee_prediction p;
    pst_knee_implant im;
    unsigned i;
    int s, k, rc = PST_OK;
    memset(&p, 0, sizeof p);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        p.log_stiffness[s] = (pst_real)t->logk[s];
        p.prestrain[s] = (pst_real)t->shift[s];
    }
    for (i = 0; rc == PST_OK && i < PST_KNEE_ANCHOR_BUNDLES; i++) {
        double d0 = 0, d1 = 0, e;
        if ((rc = pst_knee_anchor_bundle(i, &b[i])) != PST_OK) break;
        s = b[i].structure;
        for (k = 0; k < 3; k++) {
            double a = (double)b[i].femur[k] - (double)b[i].tibia[k];
            d0 += a * a;
            b[i].femur[k] = (pst_real)((double)b[i].femur[k] + t->offset[s][0][k]);
            b[i].tibia[k] = (pst_real)((double)b[i].tibia[k] + t->offset[s][1][k]);
            a = (double)b[i].femur[k] - (double)b[i].tibia[k];
            d1 += a * a;
        }
        /* the reference pre-strain kept: the slack length scales with the reference length */
        e = sqrt(d0) / (double)b[i].slack_length;
        if (d0 > 0 && d1 > 0) b[i].slack_length = (pst_real)(sqrt(d1) / e);
    }
    if (rc == PST_OK) rc = pst_knee_predict_apply(b, PST_KNEE_ANCHOR_BUNDLES, &p, b);
    if (rc == PST_OK) rc = pst_knee_init(knee, 1);
    for (i = 0; rc == PST_OK && i < PST_KNEE_ANCHOR_BUNDLES; i++) rc = pst_knee_add_bundle(knee, &b[i]);
    if (rc == PST_OK) rc = pst_knee_design(PST_KNEE_DESIGN_ANCHOR, &im);
    if (rc == PST_OK) rc = pst_knee_set_implant(knee, &im);
    return rc;
}

/* Latin-hypercube inputs of n trials (knee_regress.h's order). */
static int sample(unsigned n, uint64_t seed, kr_trial *out)
{
    unsigned *perm = malloc(sizeof *perm * n), i;
    double *z = malloc(sizeof *z * n);
    int present[PST_KNEE_STRUCTURES], s, j;
    rng_xoshiro rng;
    if (perm == NULL || z == NULL) {
        free(perm);
        free(z);
        return -1;
    }
    anchor_structures(present);
    memset(out, 0, sizeof *out * n);
    rng_xoshiro_seed(&rng, seed);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        if (!present[s]) continue;
        for (j = 0; j < KR_INPUTS_PER_STRUCTURE; j++) {
            pop_lhs_column(&rng, n, POP_U_LO, POP_U_HI, perm, z);
            for (i = 0; i < n; i++) {
                if (j == 0) out[i].logk[s] = KR_LOGK_SD * z[i];
                else if (j == 1) out[i].shift[s] = KR_SHIFT_SD * z[i];
                else out[i].offset[s][(j - 2) / 3][(j - 2) % 3] = KR_OFFSET_SD_MM * z[i];
            }
        }
    }
    free(perm);
    free(z);
    return 0;
}

int kr_dataset(unsigned n, uint64_t seed, kr_trial *out, unsigned *excluded)
{
    static pst_knee knee;
    unsigned i, bad = 0;
    int rc;
    if (n == 0 || n > KR_TRIALS || sample(n, seed, out) != 0) {
        fprintf(stderr, "pst: knee dataset: bad size or out of memory\n");
        return -1;
    }
    for (i = 0; i < n; i++) {
        if ((rc = kr_trial_knee(&out[i], &knee)) != PST_OK) {
            fprintf(stderr, "pst: knee dataset: trial %u: %s\n", i, pst_strerror(rc));
            return -1;
        }
        rc = pst_knee_laxity_eval(&knee, &out[i].laxity);
        if (rc != PST_OK && rc != PST_E_UNREACHED) {
            fprintf(stderr, "pst: knee dataset: trial %u laxity: %s\n", i, pst_strerror(rc));
            return -1;
        }
        out[i].ok = rc == PST_OK;
        bad += rc != PST_OK;
    }
    *excluded = bad;
    return 0;
}

/* Laxity rows (0..3 VV, 4..6 AP) of a model, in term order; their count. */
static int model_rows(const pst_knee_regression_set *m, int row[PST_KNEE_PREDICT_CURVES])
{
    int f, n = 0;
    for (f = 0; f < PST_KNEE_VV_FLEXIONS; f++)
        if (m->vv_mask >> f & 1) row[n++] = f;
    for (f = 0; f < PST_KNEE_AP_FLEXIONS; f++)
        if (m->ap_mask >> f & 1) row[n++] = PST_KNEE_VV_FLEXIONS + f;
    return n;
}

static double laxity_value(const pst_knee_laxity *lx, int r, int i)
{
    return r < PST_KNEE_VV_FLEXIONS ? (double)lx->vv_deg[r][i] : (double)lx->ap_mm[r - PST_KNEE_VV_FLEXIONS][i];
}

int kr_train(int set, const kr_trial *trials, unsigned n_train, pst_knee_regression_set *model)
{
    int row[PST_KNEE_PREDICT_CURVES], present[PST_KNEE_STRUCTURES];
    int n_rows, p, o, j, rc = -1;
    unsigned i, rows = 0;
    double *X = NULL, *y = NULL;
    memset(model, 0, sizeof *model);
    kr_set_masks(set, &model->vv_mask, &model->ap_mask);
    n_rows = model_rows(model, row);
    p = n_rows * PST_KNEE_PREDICT_STEPS;
    model->n_terms = p;
    anchor_structures(present);
    X = malloc(sizeof *X * n_train * (size_t)p);
    y = malloc(sizeof *y * n_train);
    if (X == NULL || y == NULL) goto done;
    for (i = 0; i < n_train; i++) {
        if (!trials[i].ok) continue;
        for (j = 0; j < p; j++)
            X[(size_t)rows * (size_t)p + (size_t)j] = laxity_value(&trials[i].laxity, row[j / PST_KNEE_PREDICT_STEPS],
                                                                   step_index[j % PST_KNEE_PREDICT_STEPS]);
        rows++;
    }
    sw_input_range(X, (int)rows, p, model->input_min, model->input_max);
    model->training_trials = (int)rows;
    for (o = 0; o < PST_KNEE_PREDICT_OUTPUTS; o++) {
        int s = o % PST_KNEE_STRUCTURES;
        unsigned k = 0;
        if (!present[s]) continue;
        for (i = 0; i < n_train; i++)
            if (trials[i].ok) y[k++] = o < PST_KNEE_STRUCTURES ? trials[i].logk[s] : trials[i].shift[s];
        if (sw_fit_real(X, (int)rows, p, y, &model->intercept[o], model->coef[o]) != 0) {
            fprintf(stderr, "pst: knee stepwise fit failed (set %d, output %d)\n", set, o);
            goto done;
        }
    }
    rc = 0;
done:
    free(X);
    free(y);
    return rc;
}

/* RMSE of sim - truth over rows [r0, r1) (all 11 steps), and over the model's rows among them. */
static void rmse_rows(const pst_knee_laxity *sim, const pst_knee_laxity *truth, int r0, int r1, int mask,
                      double *all, double *own)
{
    double ss = 0, so = 0;
    int r, i, n = 0, no = 0;
    for (r = r0; r < r1; r++)
        for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++) {
            double e = laxity_value(sim, r, i) - laxity_value(truth, r, i);
            ss += e * e;
            n++;
            if (mask >> (r - r0) & 1) {
                so += e * e;
                no++;
            }
        }
    *all = sqrt(ss / n);
    *own = no > 0 ? sqrt(so / no) : (double)NAN;
}

int kr_validate(const pst_knee_regression_set *model, const kr_trial *trials, unsigned from, unsigned to,
                double *vv, double *ap, double *set_vv, double *set_ap, unsigned *failed)
{
    static pst_knee_predict_work w;
    pst_knee_prediction pr;
    unsigned t;
    int rc;
    *failed = 0;
    for (t = from; t < to; t++) {
        double a, o;
        vv[t - from] = ap[t - from] = (double)NAN;
        if (set_vv) set_vv[t - from] = (double)NAN;
        if (set_ap) set_ap[t - from] = (double)NAN;
        if (!trials[t].ok) continue;
        if ((rc = pst_knee_predict_with(model, &trials[t].laxity, &pr)) != PST_OK) {
            fprintf(stderr, "pst: knee predict trial %u: %s\n", t, pst_strerror(rc));
            return -1;
        }
        rc = pst_knee_predict_build(&pr, 1, &w);
        if (rc == PST_OK) rc = pst_knee_laxity_eval(&w.knee, &w.sim);
        if (rc != PST_OK) {
            (*failed)++;
            continue;
        }
        rmse_rows(&w.sim, &trials[t].laxity, 0, PST_KNEE_VV_FLEXIONS, model->vv_mask, &a, &o);
        vv[t - from] = a;
        if (set_vv) set_vv[t - from] = o;
        rmse_rows(&w.sim, &trials[t].laxity, PST_KNEE_VV_FLEXIONS, PST_KNEE_PREDICT_CURVES, model->ap_mask, &a, &o);
        ap[t - from] = a;
        if (set_ap) set_ap[t - from] = o;
    }
    return 0;
}
