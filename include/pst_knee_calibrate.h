/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_knee_calibrate.h - the knee's ligaments fitted to measured laxity, in
 * Chapter 6's three sequential steps, with standard errors and what the
 * protocol cannot see. docs/knee.md describes the method.
 *
 * Parameters. Per structure s (pst_knee_structure, except PST_KNEE_OTHER):
 *   log_stiffness[s]  ln of a multiplier of every bundle's stiffness of s
 *                     (0: the nominal knee's); box [PST_KNEE_CALIB_LOGK_MIN,
 *                     PST_KNEE_CALIB_LOGK_MAX]
 *   prestrain[s]      a shift of every bundle's pre-strain at the reference
 *                     pose (all joint coordinates 0: tibial and femoral frames
 *                     coincide), e_ref = L_ref / L0 - 1, so L0 = L_ref /
 *                     (1 + e_ref_nominal + shift); box +-PST_KNEE_CALIB_SHIFT_MAX
 *   offset[s][0..2]   with options.offsets: a displacement (mm, the bundles'
 *                     coordinates) of every femoral attachment of s, keeping
 *                     each bundle's reference pre-strain (L0 follows the
 *                     reference length); box +-PST_KNEE_CALIB_OFFSET_MAX per
 *                     component, so its length is at most 5 mm (Chapter 6's
 *                     attachment freedom); prior SD PST_KNEE_CALIB_PRIOR_SD_OFFSET
 *                     (sqrt 2 mm) per component
 * A structure without bundles in the knee is not fitted.
 *
 * Steps (Chapter 6; each a bounded Levenberg-Marquardt fit of its structures
 * with the others held at the previous steps' values). Each minimises
 *     sum over its rows (model - measured)^2 + sum over its parameters
 *     (sigma_p (x - nominal) / prior SD)^2,
 * sigma_p the step's given noise, else PST_KNEE_CALIB_NOISE_VV_DEG / _AP_MM:
 * the most probable parameters under a Gaussian prior, so a structure the
 * rows hardly see stays near the nominal knee instead of drifting to a bound
 * and spoiling the next step. The steps:
 *   1  ALS, LCL, PFL, MCL (superficial and deep), POL on the VV rows
 *   2  the posterior capsule on the AP rows of the PCL-resected knee
 *   3  the PCL bundles (AL, PM) on the AP rows of the PCL-intact knee
 * A step without rows leaves its structures nominal (fitted = 0). The rows of
 * one step also feel the other steps' structures (the PCL and the capsule
 * act on VV laxity too), so the three steps are swept PST_KNEE_CALIB_PASSES
 * times, each from the previous values (block coordinate descent); the
 * result's step records are the last sweep's, except start_rmse (the
 * first sweep's: the nominal knee's misfit).
 * Joint fit: when two or more steps were fitted, one bounded LM over all the
 * fitted parameters at once follows the sweeps, from their estimate, on all
 * the steps' rows (each step's residuals divided by its prior weight sigma_p,
 * so the cost is the sum of the steps' costs over sigma_p^2, the same priors
 * and box; an effect fitted by pst_knee_calibrate_fx is held). The LM accepts
 * only steps that lower that cost, so the estimate changes only when the
 * joint cost falls; then the standard errors are the joint covariance's
 * (each step's rows in units of its step's sigma) and each step's rmse is
 * its rows' at the joint estimate. The sequential steps do not reach the
 * joint optimum (docs/knee-calibration.md). When the joint cost stays above
 * twice its expectation (rows + parameters) the joint fit runs once more
 * from the nominal knee and keeps the lower cost (the sweeps can lead into
 * another basin of the joint cost).
 * Attachment offsets (options.offsets): the sweeps fit ln k and shift as
 * above; the joint fit adds each fitted structure's femoral offset (even
 * when only one step has rows), from 0, and its covariance gives them their
 * standard errors (step records' n_params stay 2 per structure). Most
 * offsets are not determined by a laxity protocol: their SE stays near the
 * prior's, and they are flagged undetermined.
 *
 * Forward model of a row: the balance of pst_knee_solve at the row's flexion
 * under PST_KNEE_LAXITY_COMPRESSION and the row's load (VV torque, or AP
 * force), the other loads zero; the response is the pose's vv (deg) or ap
 * (mm) coordinate, as pst_knee_laxity_eval reports it. Rows of one protocol,
 * PCL state and flexion are solved from the unloaded balance outwards in
 * |load|, each from the previous pose (as the laxity protocol does). A
 * resected PCL is the knee with its PCL bundles' stiffness 0.
 *
 * Uncertainty, per step: sigma = the caller's noise for the step's protocol,
 * else sqrt(RSS / (n - p)) (floored at PST_KNEE_CALIB_NOISE_FLOOR), else
 * assumed (PST_KNEE_CALIB_NOISE_VV_DEG / _AP_MM) when n <= p; covariance
 * sigma^2 (J^T J)^-1 in units of the prior SDs with every eigenvalue floored
 * so a direction the data do not see keeps one prior SD
 * (PST_KNEE_CALIB_PRIOR_SD_LOGK, _SHIFT). A parameter is "determined" when
 * its standard error is below half its prior SD and it is not on a bound of
 * its box (at_bound; there the local covariance says nothing). Determined
 * means the data pin that parameter; a fit whose laxity matches the data can
 * still trade undetermined structures against each other.
 */
#ifndef PST_KNEE_CALIBRATE_H
#define PST_KNEE_CALIBRATE_H

#include "pst_config.h"
#include "pst_knee.h"
#include "pst_knee_effects.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef PST_KNEE_CALIB_MAX_OBS
#define PST_KNEE_CALIB_MAX_OBS 160       /* rows of one calibration */
#endif
#define PST_KNEE_CALIB_STEPS 3
#ifndef PST_KNEE_CALIB_PASSES
#define PST_KNEE_CALIB_PASSES 3          /* sweeps of the three steps */
#endif
#ifndef PST_KNEE_CALIB_MAX_ITER
#define PST_KNEE_CALIB_MAX_ITER 30       /* LM iterations per step */
#endif
#define PST_KNEE_CALIB_MAX_TRIES 8       /* trial steps per iteration */
#ifndef PST_KNEE_CALIB_MAX_EVALS
#define PST_KNEE_CALIB_MAX_EVALS 120     /* residual evaluations per step */
#endif

/* The parameter box and the prior SDs (scales of the fit). The stiffness
 * multiplier spans x1/4..x4 of the nominal; Table 2.1's knee pre-strains
 * spread over about 0.92-1.14, so +-0.15 covers it. */
#define PST_KNEE_CALIB_LOGK_MIN PST_R(-1.3862943611198906) /* ln 1/4 */
#define PST_KNEE_CALIB_LOGK_MAX PST_R(1.3862943611198906)  /* ln 4 */
#define PST_KNEE_CALIB_SHIFT_MAX PST_R(0.15)
#define PST_KNEE_CALIB_PRIOR_SD_LOGK PST_R(0.5)
#define PST_KNEE_CALIB_PRIOR_SD_SHIFT PST_R(0.05)
/* Attachment offsets (options.offsets): the box 5 / sqrt(3) mm per component
 * is the cube inscribed in the 5 mm ball, so no accepted offset is longer
 * than 5 mm. The femoral offset stands for the bundle's displacement
 * relative to its tibial attachment; with each attachment uncertain by 1 mm
 * per coordinate (the instant calibration's hypercube,
 * docs/knee-calibration.md) that is sqrt(2) mm, the prior SD per component.
 * Per structure PST_KNEE_CALIB_STRUCT_PARAMS parameters: ln k, shift,
 * offset x, y, z. */
#define PST_KNEE_CALIB_OFFSET_MAX PST_R(2.8867513459481287)
#define PST_KNEE_CALIB_PRIOR_SD_OFFSET PST_R(1.4142135623730951)
#define PST_KNEE_CALIB_STRUCT_PARAMS 5

/* Row ranges: flexion [0, 120] deg, |VV torque| <= 10 N*m, |AP force| <= 100 N,
 * |response| <= 45 deg or 45 mm. */
#define PST_KNEE_CALIB_FLEXION_MAX PST_R(120.0)
#define PST_KNEE_CALIB_VV_LOAD_MAX PST_R(10.0)
#define PST_KNEE_CALIB_AP_LOAD_MAX PST_R(100.0)
#define PST_KNEE_CALIB_RESPONSE_MAX PST_R(45.0)

/* Noise: floor of an estimate, and the assumed value when n <= p. */
#define PST_KNEE_CALIB_NOISE_FLOOR PST_R(1e-3)   /* deg or mm */
#define PST_KNEE_CALIB_NOISE_VV_DEG PST_R(0.5)
#define PST_KNEE_CALIB_NOISE_AP_MM PST_R(1.0)
#define PST_KNEE_CALIB_NOISE_MAX PST_R(45.0)

typedef enum pst_knee_protocol {
    PST_KNEE_PROTOCOL_VV = 0,   /* load: VV torque, N*m (varus +); response: vv, deg */
    PST_KNEE_PROTOCOL_AP = 1    /* load: AP force, N (anterior +); response: ap, mm */
} pst_knee_protocol;

/* One measured row. sizeof = 2 * sizeof(int) + 3 * sizeof(pst_real) (32 / 20 B). */
typedef struct pst_knee_observation {
    int protocol;             /* a pst_knee_protocol */
    int pcl_resected;         /* 0 intact, 1 resected */
    pst_real flexion_deg;
    pst_real load;
    pst_real response;
} pst_knee_observation;

/* Options. noise_vv_deg / noise_ap_mm: 0 = estimate; else in
 * [PST_KNEE_CALIB_NOISE_FLOOR, PST_KNEE_CALIB_NOISE_MAX]. steps: bit k runs
 * step k + 1 (0 = all three). offsets: 1 fits each structure's femoral
 * attachment offset too (0: not; the default). sizeof = 2 * sizeof(pst_real)
 * + 2 * sizeof(int) (24 / 16 B). */
typedef struct pst_knee_calib_options {
    pst_real noise_vv_deg;
    pst_real noise_ap_mm;
    int steps;
    int offsets;
} pst_knee_calib_options;

/* Noise sources (per step). */
typedef enum pst_knee_noise_source {
    PST_KNEE_NOISE_GIVEN = 0,      /* the options' noise */
    PST_KNEE_NOISE_ESTIMATED = 1,  /* sqrt(RSS / (n - p)) */
    PST_KNEE_NOISE_FLOORED = 2,    /* an estimate below PST_KNEE_CALIB_NOISE_FLOOR, floored */
    PST_KNEE_NOISE_ASSUMED = 3     /* n <= p: PST_KNEE_CALIB_NOISE_VV_DEG / _AP_MM */
} pst_knee_noise_source;

/* One step's fit. sizeof = 6 * sizeof(int) + 3 * sizeof(pst_real), padded. */
typedef struct pst_knee_calib_step {
    int n_obs;                /* rows the step fitted */
    int n_params;             /* parameters it fitted (2 per structure present) */
    int iterations, evaluations, converged;
    int noise_source;         /* PST_KNEE_NOISE_* */
    pst_real start_rmse;      /* deg (step 1) or mm (2, 3), at the nominal start */
    pst_real rmse;            /* at the fit */
    pst_real noise;           /* sigma of the step's uncertainty */
} pst_knee_calib_step;

/* The next measurement: the curve (protocol, PCL state, flexion; loads 1..5
 * N*m or 10..50 N each way, the protocol's steps) that most shrinks the
 * standard error of the least-determined fitted parameter (largest SE / prior
 * SD, not on a bound) among those some candidate curve informs (shrinks by at
 * least PST_KNEE_CALIB_NEXT_GAIN), by the linearised update C' = C - C G^T
 * (s^2 I + G C G^T)^-1 G C of its step's covariance (G the curve's
 * sensitivities). Candidates: every curve of the step's kind at 0, 30, 60
 * and 90 degrees. structure = -1 when no parameter is informed; uninformable
 * counts the fitted parameters no candidate informs.
 * sizeof = 5 * sizeof(int) + 3 * sizeof(pst_real), padded. */
#define PST_KNEE_CALIB_NEXT_GAIN PST_R(0.1)
typedef struct pst_knee_calib_next {
    int structure;            /* the parameter's structure, -1: none */
    int parameter;            /* 0 stiffness, 1 pre-strain, 2..4 offset x, y, z */
    int protocol, pcl_resected;
    int uninformable;
    pst_real flexion_deg;
    pst_real se_before, se_after; /* that parameter's SE now, and with the curve added */
} pst_knee_calib_next;

/* The fit. sizeof (x86-64) = 2768 B double, 1648 B float (tests/test_knee_calibrate.c prints it). */
typedef struct pst_knee_calib_result {
    pst_real log_stiffness[PST_KNEE_STRUCTURES];
    pst_real prestrain[PST_KNEE_STRUCTURES];
    pst_real se_log_stiffness[PST_KNEE_STRUCTURES]; /* 0 where not fitted */
    pst_real se_prestrain[PST_KNEE_STRUCTURES];
    int fitted[PST_KNEE_STRUCTURES];     /* the step (1..3) that fitted s; 0 none */
    pst_real offset[PST_KNEE_STRUCTURES][3];    /* femoral attachment offset, mm (0 unless options.offsets) */
    pst_real se_offset[PST_KNEE_STRUCTURES][3];
    /* [s][0] stiffness, [s][1] pre-strain, [s][2..4] offset (0 when not fitted) */
    int determined[PST_KNEE_STRUCTURES][PST_KNEE_CALIB_STRUCT_PARAMS];
    int at_bound[PST_KNEE_STRUCTURES][PST_KNEE_CALIB_STRUCT_PARAMS];
    pst_knee_calib_step step[PST_KNEE_CALIB_STEPS];
    pst_knee_calib_next next;
    int n_obs;
    pst_real fitted_response[PST_KNEE_CALIB_MAX_OBS]; /* the model's response per row at the fit */
    pst_knee_effects effects; /* the effects of the fit (pst_knee_calibrate_fx): held, or fitted */
    int fit_effect;           /* the effect fitted (a pst_knee_effect); NONE */
    pst_real effect_se;       /* its standard error; 0 when none fitted */
} pst_knee_calib_result;

/* Scratch of one calibration (caller-owned; contents unspecified after).
 * sizeof (x86-64) = 186448 B double, 94200 B float (tests/test_knee_calibrate.c prints it). */
#ifndef PST_KNEE_CALIB_OFFSETS
#define PST_KNEE_CALIB_OFFSETS 1      /* 0: no attachment offsets (options.offsets 1 is PST_E_ARG), the work 40 % */
#endif
#if PST_KNEE_CALIB_OFFSETS
#define PST_KNEE_CALIB_PARAMS 45      /* the joint fit's: 5 per structure of the three steps (9) */
#else
#define PST_KNEE_CALIB_PARAMS 18      /* 2 per structure */
#endif
typedef struct pst_knee_calib_work {
    pst_knee knee;
    pst_knee_state state;
    pst_knee_implant implant;
    unsigned n_bundles;
    pst_knee_bundle bundle[PST_KNEE_MAX_BUNDLES];
    pst_real ref_prestrain[PST_KNEE_MAX_BUNDLES];
    pst_real ref_len[PST_KNEE_MAX_BUNDLES]; /* the built knee's reference lengths, attachments moved (0: none) */
    int order[PST_KNEE_CALIB_MAX_OBS];
    int rows[PST_KNEE_CALIB_MAX_OBS];
    pst_real resp[PST_KNEE_CALIB_MAX_OBS], trial[PST_KNEE_CALIB_MAX_OBS];
    pst_real resid[PST_KNEE_CALIB_MAX_OBS + PST_KNEE_CALIB_PARAMS];        /* rows, then the prior's */
    pst_real jac[(PST_KNEE_CALIB_MAX_OBS + PST_KNEE_CALIB_PARAMS) * PST_KNEE_CALIB_PARAMS];
    pst_real prior_weight;              /* sigma_p of the step (header comment) */
    unsigned step_rows;                 /* rows of the step being fitted */
    pst_real x[PST_KNEE_CALIB_PARAMS], xt[PST_KNEE_CALIB_PARAMS], lo[PST_KNEE_CALIB_PARAMS];
    pst_real x_keep[PST_KNEE_CALIB_PARAMS]; /* the sweeps' joint estimate while the joint fit restarts */
    pst_real hi[PST_KNEE_CALIB_PARAMS], scale[PST_KNEE_CALIB_PARAMS], g[PST_KNEE_CALIB_PARAMS];
    pst_real step[PST_KNEE_CALIB_PARAMS], eig[PST_KNEE_CALIB_PARAMS];
    pst_real a[PST_KNEE_CALIB_PARAMS * PST_KNEE_CALIB_PARAMS], m[PST_KNEE_CALIB_PARAMS * PST_KNEE_CALIB_PARAMS];
    pst_real cov[PST_KNEE_CALIB_PARAMS * PST_KNEE_CALIB_PARAMS], v[PST_KNEE_CALIB_PARAMS * PST_KNEE_CALIB_PARAMS];
    int structure[PST_KNEE_STRUCTURES]; /* the structures of the step being fitted */
    int per;                            /* parameters per structure: 2, or 5 with offsets */
    pst_knee_calib_result staged;       /* the result until it is complete */
    pst_knee_observation curve[10];     /* a candidate curve of the next measurement */
    pst_real curve_resp[PST_KNEE_CALIB_PARAMS + 1][10]; /* its responses at x and each x + h e_j */
    pst_real gc[10 * PST_KNEE_CALIB_PARAMS], sgc[10 * 10]; /* G C and s^2 I + G C G^T */
    pst_real best_se[PST_KNEE_CALIB_STEPS][PST_KNEE_CALIB_PARAMS];      /* per parameter, the best curve's SE */
    pst_real best_flexion[PST_KNEE_CALIB_STEPS][PST_KNEE_CALIB_PARAMS]; /* and its flexion; -1: none helps */
    pst_real logk[PST_KNEE_STRUCTURES], shift[PST_KNEE_STRUCTURES];
    pst_real offset[PST_KNEE_STRUCTURES][3]; /* femoral attachment offsets of the forward model */
    pst_knee_effects fx;                /* the effects of the forward model */
    int fit_effect;                     /* the effect step's effect (pst_knee_calibrate_fx); NONE */
    int effect_step;                    /* 1 while the effect step is fitted */
    pst_real weight[PST_KNEE_CALIB_STEPS]; /* per row kind (a step's rows), on the residuals (1 but in the effect and joint fits) */
    pst_knee_coords warm[PST_KNEE_CALIB_MAX_OBS]; /* each fitted row's last balance (flexion < 0: none) */
    int warm_on;                        /* 1 while the fit's rows are solved from warm[] */
} pst_knee_calib_work;

/* Fit the ligaments of a knee given by its n_bundles bundles, its implant and
 * side (+1 right, -1 left) to n measured rows. Returns PST_OK (out filled),
 * or: PST_E_NULL; PST_E_ARG (n = 0 or > PST_KNEE_CALIB_MAX_OBS, n_bundles 0
 * or > PST_KNEE_MAX_BUNDLES, an unknown protocol, pcl_resected not 0/1,
 * options.steps outside 0..7 or options.offsets not 0/1; *bad = the row); PST_E_NONFINITE, PST_E_RANGE
 * (a row or option outside its range; *bad = the row, or n for an option);
 * the errors of pst_knee_add_bundle and pst_knee_set_implant; PST_E_UNREACHED
 * when a row cannot be solved at the nominal start (*bad = the row); out
 * untouched on every error. bad may be NULL. */
PST_NODISCARD int pst_knee_calibrate(const pst_knee_bundle *bundles, unsigned n_bundles,
                                     const pst_knee_implant *implant, int side,
                                     const pst_knee_observation *obs, unsigned n,
                                     const pst_knee_calib_options *options,
                                     pst_knee_calib_work *work, pst_knee_calib_result *out,
                                     unsigned *bad);

/* The calibrated bundles: bundles with the fit's multipliers, pre-strain
 * shifts and femoral attachment offsets applied (out may alias bundles). Errors: PST_E_NULL, PST_E_ARG
 * (n_bundles 0 or > PST_KNEE_MAX_BUNDLES), PST_E_RANGE (a shift that leaves
 * no positive slack length). */
PST_NODISCARD int pst_knee_calib_apply(const pst_knee_bundle *bundles, unsigned n_bundles,
                                       const pst_knee_calib_result *fit, pst_knee_bundle *out);

/* The model's responses to n rows for a knee given by its bundles, implant
 * and side (the forward model of the fit; work as for pst_knee_calibrate).
 * Errors as pst_knee_calibrate's argument checks, and PST_E_UNREACHED (*bad
 * = the row) when a row's balance is not reached. */
PST_NODISCARD int pst_knee_calib_simulate(const pst_knee_bundle *bundles, unsigned n_bundles,
                                          const pst_knee_implant *implant, int side,
                                          const pst_knee_observation *obs, unsigned n,
                                          pst_knee_calib_work *work, pst_real *response,
                                          unsigned *bad);

/* The fit with the knee's model extensions (pst_knee_effects.h): the
 * effects *fx (NULL: none) are part of the forward model, and when
 * fit_effect is not PST_KNEE_EFFECT_NONE that effect's value is fitted too,
 * from fx's value, in a fourth step run first in every sweep: its one
 * parameter on all rows (residuals weighted by 1 / the protocol's noise,
 * given or PST_KNEE_CALIB_NOISE_VV_DEG / _AP_MM, in units of the VV noise),
 * box +-PST_KNEE_EFFECT_*_MAX, Gaussian prior of SD PST_KNEE_CALIB_PRIOR_SD_*
 * below. out->effects holds the effects at the fit, out->effect_se the fitted
 * one's standard error (from that step's covariance, the structures held).
 * pst_knee_calibrate is this with fx NULL and no effect fitted. Errors as
 * pst_knee_calibrate, plus pst_knee_effects_check's (*bad = n) and PST_E_ARG
 * for an unknown fit_effect (*bad = n). */
#define PST_KNEE_CALIB_PRIOR_SD_SLOPE PST_R(3.0)       /* deg */
#define PST_KNEE_CALIB_PRIOR_SD_JOINT_LINE PST_R(3.0)  /* mm */
#define PST_KNEE_CALIB_PRIOR_SD_PCL_FLEXION PST_R(0.05)
#define PST_KNEE_CALIB_PRIOR_SD_VV_OFFSET PST_R(1.0)   /* deg */
PST_NODISCARD int pst_knee_calibrate_fx(const pst_knee_bundle *bundles, unsigned n_bundles,
                                        const pst_knee_implant *implant, int side,
                                        const pst_knee_observation *obs, unsigned n,
                                        const pst_knee_calib_options *options, const pst_knee_effects *fx,
                                        int fit_effect, pst_knee_calib_work *work,
                                        pst_knee_calib_result *out, unsigned *bad);

/* pst_knee_calib_simulate with the effects *fx (NULL: none) in the forward
 * model. Errors as pst_knee_calib_simulate, plus pst_knee_effects_check's. */
PST_NODISCARD int pst_knee_calib_simulate_fx(const pst_knee_bundle *bundles, unsigned n_bundles,
                                             const pst_knee_implant *implant, int side,
                                             const pst_knee_effects *fx, const pst_knee_observation *obs,
                                             unsigned n, pst_knee_calib_work *work, pst_real *response,
                                             unsigned *bad);

#ifdef __cplusplus
}
#endif

#endif /* PST_KNEE_CALIBRATE_H */
