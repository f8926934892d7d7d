/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_diagnose.c - the knee's baseline fit, its one-parameter extensions,
 * chi2 against the noise, BIC, held-out prediction and the open-world
 * verdict (pst_knee_diagnose.h). */
#include <string.h>

#include "infer/gof.h"
#include "infer/knee_model.h"
#include "infer/verdict.h"
#include "pst_knee_diagnose.h"

#define NC PST_KNEE_DIAG_CANDIDATES

typedef struct knee_case {
    const pst_knee_bundle *bundles;
    unsigned n_bundles;
    const pst_knee_implant *implant;
    int side;
    pst_knee_calib_options copt;
} knee_case;

static pst_real row_noise(const pst_knee_diag_result *out, const pst_knee_observation *o)
{
    return o->protocol == PST_KNEE_PROTOCOL_VV ? out->noise_vv_deg : out->noise_ap_mm;
}

/* sum over rows of ((measured - model) / noise)^2 */
static pst_real chi2_of(const pst_knee_diag_result *out, const pst_knee_observation *obs, unsigned n,
                        const pst_real *model)
{
    pst_real s = PST_R(0.0);
    unsigned i;
    for (i = 0; i < n; i++) {
        pst_real z = (obs[i].response - model[i]) / row_noise(out, &obs[i]);
        s += z * z;
    }
    return s;
}

static int fit_params(const pst_knee_calib_result *r)
{
    int k, p = 0;
    for (k = 0; k < PST_KNEE_CALIB_STEPS; k++) p += r->step[k].n_params;
    return p;
}

/* The parameters the rows determine beyond their prior: the sum over fitted
 * parameters of 1 - (SE / prior SD)^2 (the diagonal of the hat matrix's
 * trace; a parameter the rows do not see, SE = prior SD, counts 0). */
static pst_real effective_params(const pst_knee_calib_result *r)
{
    pst_real p = PST_R(0.0);
    int s;
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        pst_real a = r->se_log_stiffness[s] / PST_KNEE_CALIB_PRIOR_SD_LOGK;
        pst_real b = r->se_prestrain[s] / PST_KNEE_CALIB_PRIOR_SD_SHIFT;
        if (!r->fitted[s]) continue;
        p += (a < PST_R(1.0) ? PST_R(1.0) - a * a : PST_R(0.0)) + (b < PST_R(1.0) ? PST_R(1.0) - b * b : PST_R(0.0));
    }
    return p;
}

/* One calibration of model c (-1 the baseline, else candidate c) on rows
 * obs, from start's structures (NULL: the nominal knee) and the effects fx
 * (NULL: none; a candidate's effect starts from its value there). */
static int knee_fit_model(const knee_case *kc, const pst_knee_observation *obs, unsigned n, int c,
                     const pst_knee_calib_result *start, const pst_knee_effects *fx, pst_knee_diag_work *w,
                     unsigned *bad)
{
    int effect = c < 0 ? PST_KNEE_EFFECT_NONE : c + 1;
    return pst_knee_calibrate_run(kc->bundles, kc->n_bundles, kc->implant, kc->side, obs, n, &kc->copt, fx, effect,
                                  start, 0, &w->calib, &w->fit, bad);
}

/* The prior SD of an effect. */
static pst_real effect_sd(int effect)
{
    static const pst_real sd[PST_KNEE_EFFECT_COUNT] = {PST_R(1.0), PST_KNEE_CALIB_PRIOR_SD_SLOPE,
                                                       PST_KNEE_CALIB_PRIOR_SD_JOINT_LINE,
                                                       PST_KNEE_CALIB_PRIOR_SD_PCL_FLEXION,
                                                       PST_KNEE_CALIB_PRIOR_SD_VV_OFFSET};
    return sd[effect];
}

/* The effect's share of the effective parameters: 1 - (SE / prior SD)^2. */
static pst_real effect_weight(int effect, pst_real se)
{
    pst_real a = se / effect_sd(effect);
    return a < PST_R(1.0) ? PST_R(1.0) - a * a : PST_R(0.0);
}

/* The fit in w->fit as model c (-1 the baseline) of the result, when it is
 * the first of c or has less chi2 than c's earlier one. */
static int record(int c, int first, const pst_knee_observation *obs, unsigned n, pst_knee_diag_work *w,
                  pst_knee_diag_result *out)
{
    pst_real ln = PST_M(log)((pst_real)n), chi2 = chi2_of(out, obs, n, w->fit.fitted_response);
    pst_knee_diag_candidate *cd = c < 0 ? NULL : &out->candidate[c];
    if (!first && !(chi2 < (c < 0 ? out->baseline_chi2 : cd->chi2))) return PST_OK;
    w->all[c + 1] = w->fit;
    if (c < 0) {
        out->n_params = fit_params(&w->fit);
        memcpy(out->baseline_fitted, w->fit.fitted_response, n * sizeof out->baseline_fitted[0]);
        out->baseline_chi2 = chi2;
        out->effective_params = effective_params(&w->fit);
        out->baseline_dof = (pst_real)n - out->effective_params;
        out->baseline_p = pst_gof_chi2_p(chi2, out->baseline_dof);
        out->baseline_criterion = chi2 + (pst_real)out->n_params * ln;
        return PST_OK;
    }
    if (pst_knee_effects_get(&w->fit.effects, c + 1, &cd->value) != PST_OK) return PST_E_NUMERIC;
    cd->status = PST_OK;
    cd->std_error = w->fit.effect_se;
    memcpy(w->fitted[c], w->fit.fitted_response, n * sizeof w->fitted[c][0]);
    cd->chi2 = chi2;
    cd->dof = (pst_real)n - effective_params(&w->fit) - effect_weight(c + 1, cd->std_error);
    cd->p = pst_gof_chi2_p(chi2, cd->dof);
    cd->criterion = chi2 + (pst_real)(fit_params(&w->fit) + 1) * ln;
    return PST_OK;
}

/* 1-4: the baseline and every candidate on all rows, from the nominal knee;
 * then one round of restarts against local minima (the models nest: an
 * extension can always do as well as the baseline): a candidate worse than
 * the baseline again from the baseline's fit, and a baseline that fails the
 * noise test again from the best candidate's structures; the better of each
 * pair is kept. */
static int knee_fit_all(const knee_case *kc, const pst_knee_observation *obs, unsigned n, pst_knee_diag_work *w,
                   pst_knee_diag_result *out, unsigned *bad)
{
    int c, best = -1, rc;
    if ((rc = knee_fit_model(kc, obs, n, -1, NULL, NULL, w, bad)) != PST_OK || (rc = record(-1, 1, obs, n, w, out)))
        return rc;
    for (c = 0; c < NC; c++) {
        out->candidate[c].effect = c + 1;
        out->candidate[c].status = knee_fit_model(kc, obs, n, c, NULL, NULL, w, NULL);
        if (out->candidate[c].status == PST_OK && (rc = record(c, 1, obs, n, w, out)) != PST_OK) return rc;
    }
    for (c = 0; c < NC; c++) { /* bound: NC restarts */
        pst_knee_diag_candidate *cd = &out->candidate[c];
        if (cd->status == PST_OK && !(cd->chi2 > out->baseline_chi2)) continue;
        if (knee_fit_model(kc, obs, n, c, &w->all[0], NULL, w, NULL) != PST_OK) continue;
        if ((rc = record(c, cd->status != PST_OK, obs, n, w, out)) != PST_OK) return rc;
    }
    for (c = 0; c < NC; c++)
        if (out->candidate[c].status == PST_OK && (best < 0 || out->candidate[c].chi2 < out->candidate[best].chi2))
            best = c;
    if (best >= 0 && out->candidate[best].chi2 < out->baseline_chi2 && out->baseline_p < PST_KNEE_DIAG_ALPHA &&
        knee_fit_model(kc, obs, n, -1, &w->all[best + 1], NULL, w, NULL) == PST_OK)
        if ((rc = record(-1, 0, obs, n, w, out)) != PST_OK) return rc;
    return PST_OK;
}

static int knee_in_fold(const pst_knee_observation *o, unsigned i, int split, int f, const pst_real *fl)
{
    return split ? (int)(i % 2u) == f : o->flexion_deg == fl[f];
}

/* The held-out rows of fold f predicted by model c (-1 baseline) trained on
 * the others, into pred[i] (a fold the trained model cannot solve: misses of
 * PST_KNEE_CALIB_RESPONSE_MAX). */
static int predict_fold(const knee_case *kc, const pst_knee_observation *obs, unsigned n, int split, int f,
                        const pst_real *fl, int c, pst_knee_diag_work *w, pst_real *pred)
{
    unsigned i, nt = 0, nh = 0;
    int rc;
    for (i = 0; i < n; i++) {
        if (!knee_in_fold(&obs[i], i, split, f, fl)) {
            w->train[nt++] = obs[i];
            continue;
        }
        w->held[nh] = obs[i];
        w->held_index[nh++] = i;
    }
    if (nt == 0 || nh == 0) return PST_E_ARG;
    rc = knee_fit_model(kc, w->train, nt, c, &w->all[c + 1], c < 0 ? NULL : &w->all[c + 1].effects, w, NULL);
    if (rc == PST_OK) rc = pst_knee_calib_apply(kc->bundles, kc->n_bundles, &w->fit, w->applied);
    if (rc == PST_OK)
        rc = pst_knee_calib_simulate_fx(w->applied, kc->n_bundles, kc->implant, kc->side, &w->fit.effects, w->held,
                                        nh, &w->calib, w->resp, NULL);
    if (rc != PST_OK && rc != PST_E_UNREACHED && rc != PST_E_RANGE && rc != PST_E_NUMERIC) return rc;
    for (i = 0; i < nh; i++)
        pred[w->held_index[i]] = rc == PST_OK ? w->resp[i] : w->held[i].response + PST_KNEE_CALIB_RESPONSE_MAX;
    return PST_OK;
}

/* RMS over the held-out rows of (measured - pred) / noise. */
static pst_real heldout_score(const pst_knee_diag_result *out, const pst_knee_observation *obs, unsigned n,
                              const int *held, const pst_real *pred)
{
    pst_real s = PST_R(0.0);
    unsigned i, m = 0;
    for (i = 0; i < n; i++)
        if (held[i]) {
            pst_real z = (obs[i].response - pred[i]) / row_noise(out, &obs[i]);
            s += z * z;
            m++;
        }
    return m ? PST_M(sqrt)(s / (pst_real)m) : PST_R(0.0);
}

/* The candidate of least BIC among those fitted, or -1. */
static int knee_best_candidate(const pst_knee_diag_result *out)
{
    int c, best = -1;
    for (c = 0; c < NC; c++)
        if (out->candidate[c].status == PST_OK &&
            (best < 0 || out->candidate[c].criterion < out->candidate[best].criterion))
            best = c;
    return best;
}

/* 5: held-out scores of the baseline and the best candidate. */
static int knee_heldout(const knee_case *kc, const pst_knee_observation *obs, unsigned n, int best,
                   pst_knee_diag_work *w, pst_knee_diag_result *out)
{
    pst_real fl[PST_KNEE_DIAG_MAX_FOLDS];
    int *held = w->held_mask;
    int folds = pst_verdict_interior(&obs[0].flexion_deg, n, sizeof obs[0], PST_KNEE_DIAG_MAX_FOLDS, fl), f, m, rc;
    int split = folds == 0 || folds > PST_KNEE_DIAG_MAX_FOLDS;
    unsigned i;
    if (split) folds = 2;
    out->folds = folds;
    out->heldout_points = 0;
    for (i = 0; i < n; i++) {
        held[i] = 0;
        for (f = 0; f < folds; f++) held[i] |= knee_in_fold(&obs[i], i, split, f, fl);
        out->heldout_points += held[i];
        w->pred[0][i] = w->pred[1][i] = obs[i].response;
    }
    for (m = 0; m < 2; m++) { /* bound: the baseline, the best candidate */
        int c = m == 0 ? -1 : best;
        if (m == 1 && best < 0) break;
        for (f = 0; f < folds; f++) { /* bound: PST_KNEE_DIAG_MAX_FOLDS */
            rc = predict_fold(kc, obs, n, split, f, fl, c, w, w->pred[m]);
            if (rc != PST_OK) return rc;
        }
    }
    out->baseline_heldout = heldout_score(out, obs, n, held, w->pred[0]);
    if (best >= 0) out->candidate[best].heldout = heldout_score(out, obs, n, held, w->pred[1]);
    return PST_OK;
}

/* The cell of row i: the first row of its protocol, PCL state and flexion. */
static int cell_first(const pst_knee_observation *obs, unsigned i)
{
    unsigned j;
    for (j = 0; j < i; j++) /* bound: i */
        if (obs[j].protocol == obs[i].protocol && obs[j].pcl_resected == obs[i].pcl_resected &&
            obs[j].flexion_deg == obs[i].flexion_deg)
            return 0;
    return 1;
}

/* 6: the baseline residual per protocol x PCL x flexion cell. */
static void knee_residual_cells(const pst_knee_observation *obs, unsigned n, pst_knee_diag_result *out)
{
    pst_real worst = PST_R(-1.0);
    unsigned i, j;
    int k = 0;
    out->worst_cell = -1;
    for (i = 0; i < n && k < PST_KNEE_DIAG_CELLS; i++) {
        pst_real sum = PST_R(0.0), signed_sum = PST_R(0.0), sd = row_noise(out, &obs[i]), zs, c2 = PST_R(0.0);
        int m = 0, ml = 0;
        if (!cell_first(obs, i)) continue;
        for (j = i; j < n; j++) {
            pst_real d = obs[j].response - out->baseline_fitted[j];
            if (obs[j].protocol != obs[i].protocol || obs[j].pcl_resected != obs[i].pcl_resected ||
                obs[j].flexion_deg != obs[i].flexion_deg)
                continue;
            sum += d;
            c2 += (d / sd) * (d / sd);
            m++;
            if (obs[j].load != PST_R(0.0)) {
                signed_sum += obs[j].load > PST_R(0.0) ? d : -d;
                ml++;
            }
        }
        out->cell_protocol[k] = obs[i].protocol;
        out->cell_pcl[k] = obs[i].pcl_resected;
        out->cell_flexion_deg[k] = obs[i].flexion_deg;
        out->cell_n[k] = m;
        out->cell_mean[k] = sum / (pst_real)m;
        out->cell_z[k] = out->cell_mean[k] * PST_M(sqrt)((pst_real)m) / sd;
        zs = ml ? signed_sum / PST_M(sqrt)((pst_real)ml) / sd : PST_R(0.0);
        out->cell_sense[k] = zs >= PST_KNEE_DIAG_CELL_Z ? 1 : (zs <= -PST_KNEE_DIAG_CELL_Z ? -1 : 0);
        out->cell_chi2[k] = c2;
        if (c2 / (pst_real)m > worst) {
            worst = c2 / (pst_real)m;
            out->worst_cell = k;
        }
        k++;
    }
    out->n_cells = k;
}

/* 5b. The cause's agreement across the protocols: on the VV rows alone and
 * on the AP rows alone, candidate b fitted twice from its all-data fit, the
 * structures free each time and the effect held at its all-data value v or
 * free; delta = chi2(held) - chi2(free) is the likelihood-ratio test (one
 * degree of freedom) of "this protocol asks for v". A real effect is asked
 * for by both protocols; a stand-in for a mechanism outside the family (a
 * slope for a VV registration offset) is asked for by one at the other's
 * expense. split_z: sqrt(delta), signed as (the protocol's own value - v), of
 * the protocol with the larger delta. *agree: 1 when every fit succeeds and
 * |split_z| < PST_KNEE_DIAG_SPLIT_Z, or when the rows hold one protocol only. */
static int protocol_agreement(const knee_case *kc, const pst_knee_observation *obs, unsigned n, int b,
                              pst_knee_diag_work *w, pst_knee_diag_result *out, int *agree)
{
    pst_real v, own, chi2[2], worst = PST_R(0.0);
    unsigned i, nt;
    int p, m, rc;
    *agree = 0;
    if ((rc = pst_knee_effects_get(&w->all[b + 1].effects, b + 1, &v)) != PST_OK) return rc;
    for (p = 0; p < 2; p++) { /* bound: the two protocols */
        for (i = 0, nt = 0; i < n; i++)
            if (obs[i].protocol == p) w->train[nt++] = obs[i];
        if (nt == 0) { /* one protocol only: nothing to compare, the other tests decide */
            *agree = 1;
            return PST_OK;
        }
        for (m = 0; m < 2; m++) { /* bound: the effect held, free */
            rc = knee_fit_model(kc, w->train, nt, m == 0 ? -1 : b, &w->all[b + 1], &w->all[b + 1].effects, w, NULL);
            if (rc == PST_E_UNREACHED || rc == PST_E_RANGE || rc == PST_E_NUMERIC) return PST_OK;
            if (rc != PST_OK) return rc;
            chi2[m] = chi2_of(out, w->train, nt, w->fit.fitted_response);
        }
        if ((rc = pst_knee_effects_get(&w->fit.effects, b + 1, &own)) != PST_OK) return rc;
        if (chi2[0] - chi2[1] > worst) {
            worst = chi2[0] - chi2[1];
            out->split_z = own < v ? -PST_M(sqrt)(worst) : PST_M(sqrt)(worst);
        }
    }
    if (!pst_is_finite(out->split_z)) return PST_E_NUMERIC;
    *agree = PST_M(fabs)(out->split_z) < PST_KNEE_DIAG_SPLIT_Z;
    return PST_OK;
}

/* 6: the verdict (verdict.h's rule, then 5b for a cause), the cause and the
 * closest candidate. */
static int knee_decide(const knee_case *kc, const pst_knee_observation *obs, unsigned n, int best,
                       pst_knee_diag_work *w, pst_knee_diag_result *out)
{
    static const pst_verdict_levels lv = {PST_KNEE_DIAG_ALPHA, PST_KNEE_DIAG_BIC_MARGIN,
                                          PST_KNEE_DIAG_MIN_HELDOUT_GAIN};
    pst_verdict_figures f = {0, 0, 0, 0, 0, 0};
    int c, closest = -1, agree = 0, rc;
    for (c = 0; c < NC; c++)
        if (out->candidate[c].status == PST_OK && (closest < 0 || out->candidate[c].chi2 < out->candidate[closest].chi2))
            closest = c;
    out->closest = closest < 0 ? PST_KNEE_EFFECT_NONE : closest + 1;
    out->cause = PST_KNEE_EFFECT_NONE;
    out->extended_chi2 = out->baseline_chi2;
    out->extended_p = out->baseline_p;
    memcpy(out->extended_fitted, out->baseline_fitted, n * sizeof out->extended_fitted[0]);
    f.baseline_p = out->baseline_p;
    f.baseline_criterion = out->baseline_criterion;
    f.baseline_heldout = out->baseline_heldout;
    if (best >= 0) {
        f.criterion = out->candidate[best].criterion;
        f.heldout = out->candidate[best].heldout;
        f.p = out->candidate[best].p;
    }
    out->verdict = pst_verdict_of(&f, best >= 0, &lv);
    if (out->verdict == PST_KNEE_DIAG_CAUSE && (rc = protocol_agreement(kc, obs, n, best, w, out, &agree)) != PST_OK)
        return rc;
    if (out->verdict == PST_KNEE_DIAG_CAUSE && !agree)
        out->verdict = pst_verdict_of(&f, 0, &lv);
    if (out->verdict == PST_KNEE_DIAG_CAUSE) {
        const pst_knee_diag_candidate *cd = &out->candidate[best];
        out->cause = cd->effect;
        out->effect_value = cd->value;
        out->effect_std_error = cd->std_error;
        out->extended_chi2 = cd->chi2;
        out->extended_p = cd->p;
        memcpy(out->extended_fitted, w->fitted[best], n * sizeof out->extended_fitted[0]);
    }
    knee_residual_cells(obs, n, out);
    return PST_OK;
}

/* The options into the case and the result's noise. */
static int noise_setup(const pst_knee_diag_options *opt, knee_case *kc, pst_knee_diag_result *out)
{
    const pst_real v[2] = {opt != NULL ? opt->noise_vv_deg : PST_R(0.0), opt != NULL ? opt->noise_ap_mm : PST_R(0.0)};
    int k;
    for (k = 0; k < 2; k++) {
        if (!pst_is_finite(v[k])) return PST_E_NONFINITE;
        if (v[k] != PST_R(0.0) && !(v[k] >= PST_KNEE_CALIB_NOISE_FLOOR && v[k] <= PST_KNEE_CALIB_NOISE_MAX))
            return PST_E_RANGE;
    }
    memset(&kc->copt, 0, sizeof kc->copt);
    kc->copt.noise_vv_deg = v[0];
    kc->copt.noise_ap_mm = v[1];
    out->noise_source = v[0] > PST_R(0.0) && v[1] > PST_R(0.0) ? PST_KNEE_DIAG_NOISE_GIVEN : PST_KNEE_DIAG_NOISE_ASSUMED;
    out->noise_vv_deg = v[0] > PST_R(0.0) ? v[0] : PST_KNEE_CALIB_NOISE_VV_DEG;
    out->noise_ap_mm = v[1] > PST_R(0.0) ? v[1] : PST_KNEE_CALIB_NOISE_AP_MM;
    return PST_OK;
}

int pst_knee_diagnose(const pst_knee_bundle *bundles, unsigned n_bundles, const pst_knee_implant *implant, int side,
                      const pst_knee_observation *obs, unsigned n, const pst_knee_diag_options *options,
                      pst_knee_diag_work *w, pst_knee_diag_result *res, unsigned *bad)
{
    knee_case kc;
    pst_knee_diag_result *out;
    int rc, best;
    if (bundles == NULL || implant == NULL || obs == NULL || w == NULL || res == NULL) return PST_E_NULL;
    if (n == 0 || n > PST_KNEE_CALIB_MAX_OBS) return PST_E_ARG;
    if (pst_overlaps(w, sizeof *w, obs, n * sizeof *obs) || pst_overlaps(res, sizeof *res, obs, n * sizeof *obs) ||
        PST_OVERLAP(w, res) || PST_OVERLAP(w, implant) || PST_OVERLAP(res, implant) ||
        pst_overlaps(w, sizeof *w, bundles, n_bundles * sizeof *bundles))
        return PST_E_ARG;
    out = &w->staged;
    memset(out, 0, sizeof *out);
    if ((rc = noise_setup(options, &kc, out)) != PST_OK) {
        if (bad != NULL) *bad = n;
        return rc;
    }
    kc.bundles = bundles;
    kc.n_bundles = n_bundles;
    kc.implant = implant;
    kc.side = side;
    out->n_obs = (int)n;
    if ((rc = knee_fit_all(&kc, obs, n, w, out, bad)) != PST_OK) return rc;
    best = knee_best_candidate(out);
    if ((rc = knee_heldout(&kc, obs, n, best, w, out)) != PST_OK) return rc;
    if ((rc = knee_decide(&kc, obs, n, best, w, out)) != PST_OK) return rc;
    if (!pst_is_finite(out->baseline_chi2) || !pst_is_finite(out->baseline_heldout)) return PST_E_NUMERIC;
    memcpy(res, out, sizeof *out);
    return PST_OK;
}
