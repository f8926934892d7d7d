/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_calibrate.h - calibration of the capsule parameters to measured laxity,
 * with the uncertainty of the fit and advice on the next measurement.
 *
 * Parameters fitted (index j, the order of every per-parameter array here):
 *   0..5  k1..k6   sector stiffness, N/mm
 *   6..11 p1..p6   sector pre-strain
 *   12    twist    degrees (only with pst_calibrate_options.fit_twist)
 *   (13)  effect   the one extension of pst_effects.h named by
 *                  pst_calibrate_options.fit_effect, in its units; its
 *                  value, standard error and status are in the result's effect_*
 *                  fields (the per-parameter arrays are 13 wide)
 *
 * Method (fixed work bounds, no heap, caller-owned workspace):
 *  - Residual r_i = model rotation - measured rotation (degrees) for each
 *    observation; the model rotation is pst_laxity_curve's solution.
 *  - Jacobian by the implicit derivative of the solved rotation,
 *    d(theta)/d(beta) = -(dT/dbeta) / (dT/dtheta): dT/dk exact (tension is
 *    linear in k), dT/dp from the force law's slope, dT/dtheta from the fibre
 *    law slope and the analytic derivative of each fibre's moment arm (straight
 *    and wrapped paths). The twist column alone is a central difference of the
 *    torque (the fibre ends move along the femoral ellipse), 2 capsule builds.
 *    Effects: the matrix stiffness k_m adds k_m to dT/dtheta in every row and
 *    its own column is -theta/(dT/dtheta + k_m); the neutral offset's column is
 *    +-1 (IR/ER); the wrap radius's is a central difference of the torque
 *    (2 capsule builds), like the twist.
 *  - Levenberg-Marquardt in scaled units (each parameter divided by its
 *    population SD: PST_CALIB_SCALE_*), box bounds PST_CALIB_*_MIN/MAX by an
 *    active set (a parameter on its bound whose gradient pushes outward is
 *    frozen for the step) and projection; at most PST_CALIB_MAX_ITER
 *    iterations of at most PST_CALIB_MAX_TRIES trial steps each, and at most
 *    PST_CALIB_MAX_EVALS residual evaluations in all.
 *  - Fixed schedule: every call pays PST_CALIB_FIXED_ITER Jacobians (or
 *    max_iterations) and PST_CALIB_FIXED_EVALS - 1 trial steps, the unused
 *    ones computed at the final point and discarded. Trial steps are
 *    warm-started (the Jacobian's prediction, then 3 Newton steps of the
 *    torque; a point that does not converge is solved locally, else cold,
 *    out of a budget of PST_CALIB_FALLBACK_EVALS torque evaluations per
 *    call: a trial beyond it is rejected); every trial, Jacobian and cold
 *    solve pays for max(n, 40) observation slots; the final angles are the
 *    cold solver's.
 *  - Uncertainty: sigma = the caller's noise, or sqrt(RSS / (n - n_params))
 *    floored at PST_CALIB_NOISE_FLOOR_DEG; covariance sigma^2 (J^T J)^-1 from a
 *    Jacobi eigen-decomposition of the scaled J^T J, every eigenvalue floored at
 *    sigma^2 / PST_CALIB_NULL_SD^2 so that a direction the data says nothing
 *    about gets PST_CALIB_NULL_SD population SDs instead of infinity.
 *    A parameter is "undetermined" when its standard error exceeds its
 *    population SD (the data pins it no better than Table 4.2 already does).
 *    Intervals use Student's t (n - n_params degrees of freedom) when sigma is
 *    estimated, the normal 1.96 when it is given.
 *  - Next measurement: over the 40 metrics and whole curves (1..5 N*m in 1 N*m
 *    steps) at flexions pst_calib_curve_flexion_deg (-15, 15, 75, 105), the one maximising the
 *    D-optimal gain log det(I + G C G^T / sigma^2); reported as the fraction by
 *    which it shrinks the axes of the parameter confidence ellipsoid
 *    (geometric mean), 1 - exp(-gain / (2 n_params)). tests/test_calibrate.c
 *    checks the prediction against the refit with the measurement added.
 */
#ifndef PST_CALIBRATE_H
#define PST_CALIBRATE_H

#include "pst_config.h"
#include "pst_effects.h"
#include "pst_laxity.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fixed by the model (not options): the parameters and the work arrays' stride. */
#define PST_CALIB_PARAMS 13        /* k1..k6, p1..p6, twist: the per-parameter result arrays */
#define PST_CALIB_FIT_MAX 14       /* + one effect: the fitted vector and the work arrays */
/* PST_CALIB_MAX_OBS (default 160: IE + AdAb, 4 flexions, 10 torques),
 * PST_CALIB_MAX_ITER, PST_CALIB_MAX_TRIES and PST_CALIB_MAX_EVALS (the hard
 * bound on the work of one fit): build options, pst_config.h. */
/* Stop when an accepted step lowers the sum of squares by less than this
 * fraction (1e-6 of the RSS moves the fit by far less than its standard errors). */
#define PST_CALIB_REL_DROP PST_R(1e-6)

/* Box bounds of the fit (inside pst_capsule_init's ranges). */
#define PST_CALIB_K_MIN PST_R(1.0)
#define PST_CALIB_K_MAX PST_STIFFNESS_MAX
#define PST_CALIB_P_MIN PST_PRESTRAIN_MIN
#define PST_CALIB_P_MAX PST_PRESTRAIN_MAX
#define PST_CALIB_TWIST_MAX PST_R(80.0)
/* Scales: the Table 4.2 SDs; 10 degrees for the twist (Table 3.1 spread). */
#define PST_CALIB_SCALE_K PST_R(15.0)
#define PST_CALIB_SCALE_P PST_R(0.05)
#define PST_CALIB_SCALE_TWIST PST_R(10.0)
/* Bounds and scales of a fitted effect (pst_effects.h units). */
#define PST_CALIB_OFFSET_MAX PST_R(20.0)
#define PST_CALIB_WRAP_MIN PST_R(-6.0)
#define PST_CALIB_WRAP_MAX PST_R(10.0)
#define PST_CALIB_MATRIX_MAX PST_R(0.3)
#define PST_CALIB_TORQUE_MAX PST_R(0.45)      /* +-: the protocol's 0.5 N*m still carries load */
#define PST_CALIB_PUBOFEMORAL_MAX PST_R(0.3)  /* +- */
#define PST_CALIB_SCALE_OFFSET PST_R(5.0)
#define PST_CALIB_SCALE_WRAP PST_R(3.0)
#define PST_CALIB_SCALE_MATRIX PST_R(0.03)
#define PST_CALIB_SCALE_TORQUE PST_R(0.1)
#define PST_CALIB_SCALE_PUBOFEMORAL PST_R(0.05)  /* the Table 4.2 pre-strain SD */
/* Uncertainty constants (see the method above). */
#define PST_CALIB_NOISE_FLOOR_DEG PST_R(0.05)
#define PST_CALIB_NULL_SD PST_R(10.0)
/* The noise assumed when it can be neither given nor estimated (n <= n_params). */
#define PST_CALIB_DEFAULT_NOISE_DEG PST_R(0.5)
/* Candidate whole curves for the next measurement: every dof at these flexions.
 * Fixed by the candidate design (pst_calib_curve_flexion_deg, 1..5 N*m). Not options. */
#define PST_CALIB_CURVE_FLEXION_COUNT 4
#define PST_CALIB_CURVE_POINTS 5
#define PST_CALIB_CANDIDATES (PST_METRIC_COUNT + PST_DOF_COUNT * PST_CALIB_CURVE_FLEXION_COUNT)
#define PST_CALIB_CAND_POINTS \
    (PST_METRIC_COUNT + PST_DOF_COUNT * PST_CALIB_CURVE_FLEXION_COUNT * PST_CALIB_CURVE_POINTS)
#if PST_CALIB_CAND_POINTS > PST_CALIB_MAX_OBS
#error "PST_CALIB_MAX_OBS must hold the candidate points"
#endif
#if PST_CALIB_FIT_MAX < PST_CALIB_PARAMS + 1
#error "PST_CALIB_FIT_MAX (the work arrays' stride) must hold the parameters and one effect"
#endif
#if PST_CALIB_MAX_OBS > INT_MAX / PST_CALIB_FIT_MAX
#error "PST_CALIB_MAX_OBS too large: the Jacobian index (observation x PST_CALIB_FIT_MAX) overflows int"
#endif
extern const pst_real pst_calib_curve_flexion_deg[PST_CALIB_CURVE_FLEXION_COUNT];

/* One measured (or to be predicted) laxity point. sizeof = 3 * sizeof(pst_real) + sizeof(int). */
typedef struct pst_observation {
    int dof;                /* a pst_dof */
    pst_real flexion_deg;   /* [PST_FLEXION_MIN_DEG, PST_FLEXION_MAX_DEG] */
    pst_real torque_Nm;     /* (0, PST_TORQUE_MAX_NM] */
    pst_real angle_deg;     /* rotation from neutral in the dof's direction, [-180, 180] */
} pst_observation;

/* Zero value = defaults. sizeof = 8 * sizeof(pst_real) + 4 * sizeof(int) (+ padding). */
typedef struct pst_calibrate_options {
    int fit_twist;          /* 0: twist held at start->twist_deg; 1: fitted (13 params) */
    int side;               /* a pst_side */
    int max_iterations;     /* 0 = PST_CALIB_MAX_ITER; else 1..PST_CALIB_MAX_ITER */
    pst_real noise_deg;     /* 0 = estimate from the residuals; else in
                             * [PST_CALIB_NOISE_MIN_DEG, 45] */
    int fit_effect;         /* a pst_effect fitted too (index 13); PST_EFFECT_TWIST = fit_twist */
    pst_effects effects;    /* effects applied throughout (twist_deg must be 0: the twist is a
                             * parameter); the fitted one starts from its value here, which must
                             * lie inside the PST_CALIB bounds of that effect */
} pst_calibrate_options;

/* How result.noise_deg was obtained. */
#define PST_CALIB_NOISE_GIVEN 0
#define PST_CALIB_NOISE_ESTIMATED 1
#define PST_CALIB_NOISE_FLOORED 2   /* estimate below PST_CALIB_NOISE_FLOOR_DEG */
#define PST_CALIB_NOISE_ASSUMED 3   /* n <= n_params: PST_CALIB_DEFAULT_NOISE_DEG */

/* determined[j] values */
#define PST_CALIB_FIXED (-1)        /* not fitted (twist without fit_twist) */
#define PST_CALIB_UNDETERMINED 0
#define PST_CALIB_DETERMINED 1

/* The advised next measurement. kind 0: one metric (torque_Nm); kind 1: a
 * whole curve from 1 to torque_Nm = 5 N*m in 1 N*m steps. */
typedef struct pst_calib_next {
    int kind;
    int dof;                /* a pst_dof */
    pst_real flexion_deg;
    pst_real torque_Nm;
    pst_real gain;          /* 1 - (det C_after / det C_now)^(1/(2 n_params)), in [0, 1):
                             * how much the axes of the parameter confidence ellipsoid
                             * shrink, geometric mean over the fitted parameters */
    pst_real log_det_gain;  /* log det(I + G C G^T / sigma^2), nats */
} pst_calib_next;

/*
 * Result of a calibration.
 * sizeof (x86-64) = 5184 bytes double, 2712 bytes float (tests/test_calibrate.c checks it).
 */
typedef struct pst_calibrate_result {
    pst_capsule_params params;                 /* fitted (twist = start's when not fitted) */
    int n_params;                              /* fitted: 12, + 1 with the twist, + 1 with an effect */
    int n_obs;
    pst_real std_error[PST_CALIB_PARAMS];      /* natural units; 0 for a fixed parameter */
    pst_real correlation[PST_CALIB_PARAMS * PST_CALIB_PARAMS]; /* row-major, 0 rows for fixed */
    int determined[PST_CALIB_PARAMS];          /* PST_CALIB_DETERMINED / _UNDETERMINED / _FIXED */
    int rank;                                  /* eigen-directions pinned better than 1 population SD */
    pst_real condition;                        /* largest / smallest eigenvalue of scaled J^T J (<= 1/eps) */
    pst_real start_rmse_deg;                   /* RMSE at the start */
    pst_real rmse_deg;                         /* RMSE after refinement */
    pst_real noise_deg;                        /* sigma used for the uncertainty */
    int noise_source;                          /* PST_CALIB_NOISE_* */
    pst_real interval_factor;                  /* multiplier of a standard error for 95 % */
    int iterations;                            /* accepted LM steps */
    int evaluations;                           /* residual evaluations (laxity solves of all obs) */
    int converged;                             /* 1 when a stopping test was met before the limit */
    pst_real fitted_deg[PST_CALIB_MAX_OBS];    /* model rotation per observation */
    pst_real fitted_band_deg[PST_CALIB_MAX_OBS]; /* 95 % half-width of the model rotation */
    pst_real metric_deg[PST_METRIC_COUNT];     /* the 40 metrics of the fitted capsule */
    pst_real metric_band_deg[PST_METRIC_COUNT];/* 95 % half-width; 0 when status != OK */
    int metric_status[PST_METRIC_COUNT];
    pst_calib_next next;
    int effect;                                /* the fitted pst_effect (0 none; twist: 1) */
    pst_effects effects;                       /* effects at the fit (the fitted one updated) */
    pst_real effect_value;                     /* fitted effect (effect > PST_EFFECT_TWIST), else 0 */
    pst_real effect_std_error;                 /* its standard error, effect units */
    int effect_determined;                     /* PST_CALIB_DETERMINED / _UNDETERMINED / _FIXED */
} pst_calibrate_result;

/*
 * Caller-owned scratch. Contents are meaningless between calls.
 * sizeof (x86-64) = 63664 bytes double, 32740 bytes float (tests/test_calibrate.c checks it).
 */
typedef struct pst_calibrate_work {
    pst_capsule capsule;
    pst_real jac[PST_CALIB_MAX_OBS * PST_CALIB_FIT_MAX];   /* scaled units */
    pst_real resid[PST_CALIB_MAX_OBS];
    pst_real trial_angle[PST_CALIB_MAX_OBS];
    pst_real angle[PST_CALIB_MAX_OBS];
    pst_real tplus[PST_CALIB_MAX_OBS];
    pst_real tminus[PST_CALIB_MAX_OBS];
    int status[PST_CALIB_MAX_OBS];
    pst_observation cand[PST_CALIB_CAND_POINTS];
    pst_real cand_angle[PST_CALIB_CAND_POINTS];
    pst_real cand_jac[PST_CALIB_CAND_POINTS * PST_CALIB_FIT_MAX];
    pst_real a[PST_CALIB_FIT_MAX * PST_CALIB_FIT_MAX];
    pst_real m[PST_CALIB_FIT_MAX * PST_CALIB_FIT_MAX];
    pst_real v[PST_CALIB_FIT_MAX * PST_CALIB_FIT_MAX];
    pst_real cov[PST_CALIB_FIT_MAX * PST_CALIB_FIT_MAX];   /* scaled units */
    pst_real g[PST_CALIB_FIT_MAX];
    pst_real x[PST_CALIB_FIT_MAX];
    pst_real xt[PST_CALIB_FIT_MAX];
    pst_real step[PST_CALIB_FIT_MAX];
    pst_real eig[PST_CALIB_FIT_MAX];
    pst_real lo[PST_CALIB_FIT_MAX];      /* box and scale of each fitted parameter */
    pst_real hi[PST_CALIB_FIT_MAX];
    pst_real scale[PST_CALIB_FIT_MAX];
    pst_calibrate_result staged;   /* copied to *result on success only */
    pst_real jac_dth[PST_CALIB_MAX_OBS];   /* Jacobian scratch: dT/dtheta, model angle, row status */
    pst_real jac_theta[PST_CALIB_MAX_OBS];
    int jac_live[PST_CALIB_MAX_OBS];
} pst_calibrate_work;

/*
 * Fit the capsule to n observations (1..PST_CALIB_MAX_OBS) on `geometry`,
 * starting from *start (the regression prediction, or the nominal params).
 * start->convention is kept; the start must lie inside the PST_CALIB box
 * (else PST_E_RANGE: never clamped silently).
 * opt may be NULL (defaults).
 * Errors: PST_E_NULL; PST_E_ARG (n, dof, options, convention); PST_E_NONFINITE,
 * PST_E_RANGE (an observation or option value); capsule errors of
 * pst_capsule_init; PST_E_UNREACHED / PST_E_PRELOADED when the start capsule
 * does not reach an observation's torque (index in *bad_obs when not NULL);
 * PST_E_NUMERIC. *result is written only on success.
 */
PST_NODISCARD int pst_calibrate(const pst_geometry *geometry, const pst_capsule_params *start,
                                const pst_observation *obs, unsigned n,
                                const pst_calibrate_options *opt, pst_calibrate_work *work,
                                pst_calibrate_result *result, unsigned *bad_obs);

/*
 * Sensitivity of the laxity rotation at one point to the parameters: builds
 * the capsule from *params on *geometry for `side` into *scratch, solves the
 * point's rotation (*angle_deg, degrees) and gives d(angle)/d(param) per
 * natural unit (deg per N/mm, deg per unit pre-strain, deg per deg of twist)
 * by the implicit derivative described above; grad[12] (twist) is a central
 * difference and needs two more capsule builds, skipped (0) when with_twist = 0.
 * Errors: NULL, capsule errors, point errors as pst_laxity_curve,
 * PST_E_UNREACHED / PST_E_PRELOADED for the point, PST_E_NUMERIC when the
 * torque does not rise through the solved rotation.
 */
PST_NODISCARD int pst_laxity_sensitivity(const pst_capsule_params *params,
                                         const pst_geometry *geometry, int side, int with_twist,
                                         const pst_observation *point, pst_capsule *scratch,
                                         pst_real *angle_deg, pst_real grad[PST_CALIB_PARAMS]);

/* "k1".."k6", "p1".."p6", "twist"; NULL outside 0..12. */
const char *pst_calib_param_name(int j);

/* The smallest noise a caller may give (pst_calibrate_options.noise_deg):
 * below it the covariance (sigma squared over eigenvalues) leaves the range of a
 * float; far below any goniometer's resolution. pst_calibrate returns
 * PST_E_RANGE for 0 < noise_deg < PST_CALIB_NOISE_MIN_DEG. */
#define PST_CALIB_NOISE_MIN_DEG PST_R(1e-6)

/* pst_calibrate also returns PST_E_RANGE (with *bad_obs) for an observation
 * angle outside the laxity solver's range [-PST_LAXITY_NEG_DEG,
 * PST_LAXITY_MAX_DEG]: no capsule produces it, so no fit can explain it. */

#ifdef __cplusplus
}
#endif

#endif /* PST_CALIBRATE_H */
