/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_calibrate.c - libFuzzer harness: the calibration and the diagnosis on
 * arbitrary numbers (fuzz_util.h), in a cheap mode by default so that both
 * get thousands of executions a minute: few observations and 1-3 LM
 * iterations per fit.
 * Header: mode (bit 0: n up to PST_CALIB_MAX_OBS + 1, else 0..24; bit 1: any
 * max_iterations 0..PST_CALIB_MAX_ITER + 1, else 1..3; bit 3: the left
 * side; bit 4: an invalid side), n, max_iterations,
 * fit_twist, fit_effect (5 invalid), diagnosis n (14..24 in the cheap mode),
 * then the dof (4 invalid) of the first NPATCH observations.
 * Observations: metric (7 i) mod 40 of the nominal capsule, its angle, so that
 * a fit starts near a solution (the diagnosis's cheap mode: the metrics at
 * flexions 0, 45 and 90 only); fields patch the first NPATCH.
 * Fields: the start parameters and geometry (28, fuzz_util.h), noise_deg, the
 * four effects, flexion, torque and angle of the first NPATCH observations.
 * Calls: pst_calibrate, pst_calib_param_name; built as fuzz_diagnose.c,
 * pst_diagnose (its n from the diagnosis-n byte) instead.
 * Seeds: tests/fuzz/corpus/calibrate/ (tests/fuzz/make_seeds.py). */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* fuzz_diagnose.c defines FZ_DIAGNOSE 1: the same input, pst_diagnose instead. */
#ifndef FZ_DIAGNOSE
#define FZ_DIAGNOSE 0
#endif
#define NPATCH 8
#define NOBS (PST_CALIB_MAX_OBS + 1)
#define NF (FZ_CAPSULE_FIELDS + 1 + 4 + 3 * NPATCH)

typedef struct fz_case {
    pst_capsule_params start;
    pst_geometry g;
    pst_calibrate_options opt;
    pst_observation obs[NOBS];
    unsigned mode, n, n_diag;
} fz_case;

static pst_laxity_metrics nominal_m;
static void init_once(void)
{
    static int done;
    if (done) return;
    done = 1;
    fz_nominal_metrics(&nominal_m);
}

static void read_case(fz_in *in, fz_case *c)
{
    pst_real *f[NF];
    unsigned i, nf, it;
    c->mode = fz_byte(in);
    c->n = fz_byte(in) % ((c->mode & 1u) ? NOBS + 1 : 25);
    it = fz_byte(in);
    memset(&c->opt, 0, sizeof c->opt);
    c->opt.max_iterations = (int)((c->mode & 2u) ? it % (PST_CALIB_MAX_ITER + 2) : 1 + it % 3);
    c->opt.fit_twist = (int)(fz_byte(in) & 1u);
    c->opt.fit_effect = (int)(fz_byte(in) % (PST_EFFECT_COUNT + 1));
    c->opt.side = (c->mode & 16u) ? 2 : (int)((c->mode >> 3) & 1u);
    c->n_diag = fz_byte(in) % ((c->mode & 1u) ? NOBS + 1 : 11);
    if (!(c->mode & 1u)) c->n_diag += PST_CALIB_PARAMS + 1;
    for (i = 0; i < NOBS; i++) {
        /* the diagnosis's cheap mode: flexions 0, 45, 90 only, so one interior
         * flexion, one held-out fold (5 x 2 fits instead of 5 x 4) */
        unsigned m = FZ_DIAGNOSE && !(c->mode & 1u)
                         ? ((i / 6 % PST_DOF_COUNT) * PST_METRIC_FLEXIONS + 2 * (i / 2 % 3)) * 2 + i % 2
                         : (7u * i) % PST_METRIC_COUNT;
        c->obs[i].dof = (int)(m / (2 * PST_METRIC_FLEXIONS));
        c->obs[i].flexion_deg = pst_metric_flexion_deg[(m / 2) % PST_METRIC_FLEXIONS];
        c->obs[i].torque_Nm = pst_metric_torque_Nm[m % 2];
        c->obs[i].angle_deg = nominal_m.angle_deg[m];
    }
    for (i = 0; i < NPATCH; i++) {
        unsigned d = fz_byte(in);
        if (d >= 0x80u) c->obs[i].dof = (int)(d % 5);
    }
    nf = fz_capsule_fields(&c->start, &c->g, f);
    f[nf++] = &c->opt.noise_deg;
    f[nf++] = &c->opt.effects.twist_deg;
    f[nf++] = &c->opt.effects.neutral_offset_deg;
    f[nf++] = &c->opt.effects.wrap_radius_mm;
    f[nf++] = &c->opt.effects.matrix_stiffness_Nm_deg;
    for (i = 0; i < NPATCH; i++) {
        f[nf++] = &c->obs[i].flexion_deg;
        f[nf++] = &c->obs[i].torque_Nm;
        f[nf++] = &c->obs[i].angle_deg;
    }
    fz_patch(in, f, nf);
}

static void check_result(const pst_calibrate_result *r, const fz_case *c)
{
    int j, n_fit = 0;
    int fx = r->effect > PST_EFFECT_TWIST;
    REQUIRE(r->n_obs == (int)c->n && r->n_params >= 12 && r->n_params <= PST_CALIB_FIT_MAX);
    REQUIRE(fz_in_range(r->params.stiffness, PST_SECTORS, PST_CALIB_K_MIN, PST_CALIB_K_MAX));
    REQUIRE(fz_in_range(r->params.prestrain, PST_SECTORS, PST_CALIB_P_MIN, PST_CALIB_P_MAX));
    REQUIRE(isfinite(r->params.twist_deg) && r->params.convention == c->start.convention);
    REQUIRE(fz_nonneg(r->std_error, PST_CALIB_PARAMS));
    REQUIRE(fz_in_range(r->correlation, PST_CALIB_PARAMS * PST_CALIB_PARAMS, -1 - (pst_real)1e-3,
                        1 + (pst_real)1e-3));
    for (j = 0; j < PST_CALIB_PARAMS; j++) {
        REQUIRE(r->determined[j] >= PST_CALIB_FIXED && r->determined[j] <= PST_CALIB_DETERMINED);
        n_fit += r->determined[j] != PST_CALIB_FIXED;
        REQUIRE(pst_calib_param_name(j) != NULL);
    }
    REQUIRE(n_fit + fx == r->n_params && r->rank >= 0 && r->rank <= PST_CALIB_FIT_MAX);
    REQUIRE(isfinite(r->condition) && r->condition >= 1);
    REQUIRE(isfinite(r->start_rmse_deg) && r->start_rmse_deg >= 0);
    REQUIRE(isfinite(r->rmse_deg) && r->rmse_deg >= 0);
    REQUIRE(isfinite(r->noise_deg) && r->noise_deg > 0);
    REQUIRE(r->noise_source >= PST_CALIB_NOISE_GIVEN && r->noise_source <= PST_CALIB_NOISE_ASSUMED);
    REQUIRE(isfinite(r->interval_factor) && r->interval_factor > 0);
    REQUIRE(r->iterations >= 0 && r->evaluations >= 1 && r->evaluations <= PST_CALIB_MAX_EVALS);
    REQUIRE(c->opt.max_iterations == 0 || r->iterations <= c->opt.max_iterations);
    REQUIRE(fz_is_flag(r->converged));
    REQUIRE(fz_finite(r->fitted_deg, c->n) && fz_nonneg(r->fitted_band_deg, c->n));
    REQUIRE(fz_finite(r->metric_deg, PST_METRIC_COUNT));
    REQUIRE(fz_nonneg(r->metric_band_deg, PST_METRIC_COUNT));
    for (j = 0; j < PST_METRIC_COUNT; j++) REQUIRE(fz_point_status(r->metric_status[j]));
    REQUIRE(fz_is_flag(r->next.kind) && r->next.dof >= 0 && r->next.dof < PST_DOF_COUNT);
    REQUIRE(r->next.gain >= 0 && r->next.gain < 1 && isfinite(r->next.log_det_gain));
    REQUIRE(r->effect >= PST_EFFECT_NONE && r->effect < PST_EFFECT_COUNT);
    REQUIRE(pst_effects_check(&r->effects) == PST_OK);
    REQUIRE(isfinite(r->effect_value) && isfinite(r->effect_std_error) && r->effect_std_error >= 0);
    REQUIRE(fx ? r->effect_determined != PST_CALIB_FIXED : r->effect_value == 0);
}

static void check_diagnosis(const pst_diagnose_result *r, unsigned n)
{
    int i, no = 0;
    REQUIRE(r->n_obs == (int)n && r->verdict >= PST_DIAG_ADEQUATE && r->verdict <= PST_DIAG_UNEXPLAINED);
    REQUIRE(r->cause >= PST_EFFECT_NONE && r->cause <= PST_DIAG_GEOMETRY);
    REQUIRE((r->cause != PST_EFFECT_NONE) == (r->verdict == PST_DIAG_CAUSE));
    REQUIRE(r->closest >= PST_EFFECT_NONE && r->closest <= PST_DIAG_GEOMETRY);
    REQUIRE(fz_finite(r->geometry_scores, PST_SHAPE_MODES) &&
            fz_nonneg(r->geometry_std_error, PST_SHAPE_MODES));
    REQUIRE(r->folds >= 1 && fz_is_flag(r->split) && r->heldout_points >= 0);
    REQUIRE(isfinite(r->baseline_criterion) && isfinite(r->effect_value));
    REQUIRE(fz_nonneg(&r->baseline_rmse_deg, 4));
    REQUIRE(fz_in_range(&r->baseline_p, 1, 0, 1) && fz_in_range(&r->extended_p, 1, 0, 1));
    REQUIRE(fz_in_range(r->candidate_p, PST_DIAG_CANDIDATES, 0, 1));
    for (i = 0; i < PST_DIAG_CANDIDATES; i++) {
        const pst_diag_candidate *k = &r->candidate[i];
        REQUIRE(fz_status_valid(k->status) && k->effect > PST_EFFECT_NONE && k->effect <= PST_DIAG_GEOMETRY);
        REQUIRE(isfinite(k->criterion) && k->rmse_deg >= 0 && k->heldout_rmse_deg >= 0);
    }
    REQUIRE(fz_finite(r->baseline_fitted_deg, n) && fz_finite(r->extended_fitted_deg, n));
    REQUIRE(fz_finite(r->heldout_baseline_deg, n) && fz_finite(r->heldout_extended_deg, n));
    for (i = 0; i < (int)n; i++) {
        REQUIRE(fz_is_flag(r->heldout[i]) && fz_is_flag(r->outlier[i]));
        no += r->outlier[i];
    }
    REQUIRE(no == r->n_outliers && (unsigned)no <= n / PST_DIAG_MAX_OUTLIER_DIV);
    REQUIRE(r->n_cells >= 0 && r->n_cells <= PST_DIAG_CELLS);
    REQUIRE(r->worst_cell >= -1 && r->worst_cell < r->n_cells);
    REQUIRE(isfinite(r->noise_deg) && r->noise_deg > 0 && isfinite(r->noise_std_error_deg));
    REQUIRE(fz_finite(r->cell_z, (size_t)r->n_cells) && fz_finite(r->cell_mean_deg, (size_t)r->n_cells));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static pst_calibrate_work work;
    static pst_calibrate_result res;
    static pst_diagnose_work dwork;
    static pst_diagnose_result dres;
    static fz_case c;
    unsigned bad;
    fz_in in;
    init_once();
    in.p = data;
    in.n = size;
    read_case(&in, &c);
    if (!FZ_DIAGNOSE) {
        fz_fill(&res, sizeof res);
        fz_fill(&bad, sizeof bad);
        if (FZ_CALL(pst_calibrate(&c.g, &c.start, c.obs, c.n, &c.opt, &work, &res, &bad), &res,
                    sizeof res))
            check_result(&res, &c);
        REQUIRE(fz_untouched(&bad, sizeof bad) || bad < c.n);
    } else {
        pst_diagnose_options dopt;
        memset(&dopt, 0, sizeof dopt); /* the mean shape assumed */
        dopt.side = c.opt.side;
        dopt.max_iterations = c.opt.max_iterations;
        dopt.noise_deg = c.opt.noise_deg;
        fz_fill(&dres, sizeof dres);
        if (FZ_CALL(pst_diagnose(&c.g, &c.start, c.obs, c.n_diag, &dopt, &dwork, &dres), &dres,
                    sizeof dres))
            check_diagnosis(&dres, c.n_diag);
    }
    return 0;
}
