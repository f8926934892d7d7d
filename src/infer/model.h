/* SPDX-License-Identifier: BSD-3-Clause */
/* model.h - the hip as a least-squares model (not installed): a parameter
 * vector x (the sector parameters, optionally the twist and one effect) with
 * its box and scales, the residuals of solved laxity against observations,
 * and their Jacobian. The generic solver (core/lm.c) and the uncertainty
 * (core/linalg.c) see only x, r and J; this is where the hip meets them. A
 * second joint supplies the same few functions (docs/architecture.md). */
#ifndef PST_MODEL_H
#define PST_MODEL_H

#include "hip/hip.h"
#include "pst_calibrate.h"

#define PST_MODEL_NP PST_CALIB_FIT_MAX /* row stride of the Jacobian and the work matrices */

/* Which parameters are fitted and where they sit in x: x[0..11] the sector
 * parameters, then the twist (when fitted), then the effect (when fitted). */
typedef struct pst_hip_model {
    int np;               /* fitted parameters */
    int twist_slot;       /* -1: twist fixed at twist_fixed */
    int effect;           /* fitted pst_effect other than twist; PST_EFFECT_NONE */
    int effect_slot;      /* -1 when no effect is fitted */
    int convention;
    int side;
    pst_real twist_fixed;
    pst_effects fx;       /* fixed effects; the fitted one is read from x */
    const pst_geometry *g0;
} pst_hip_model;

/* The sector parameters (and the twist when with_twist) of start on g. */
PST_INTERNAL void pst_model_init(pst_hip_model *l, int with_twist, const pst_capsule_params *start,
                                 const pst_geometry *g, int side);
/* Index of slot j in the fixed result order of pst_calibrate.h (12 twist, 13 effect). */
PST_INTERNAL int pst_model_result_index(const pst_hip_model *l, int j);
/* Box and scale of slot j. */
PST_INTERNAL pst_real pst_model_lo(const pst_hip_model *l, int j);
PST_INTERNAL pst_real pst_model_hi(const pst_hip_model *l, int j);
PST_INTERNAL pst_real pst_model_scale(const pst_hip_model *l, int j);
PST_INTERNAL void pst_model_params_to_x(const pst_hip_model *l, const pst_capsule_params *p,
                                        pst_real x[PST_MODEL_NP]);
/* The whole model at x: params, the geometry with the wrap effect, the effects. */
PST_INTERNAL void pst_model_at(const pst_hip_model *l, const pst_real x[PST_MODEL_NP],
                               pst_capsule_params *p, pst_geometry *g, pst_effects *fx);

/* An observation's fields in range: PST_OK, PST_E_ARG, PST_E_NONFINITE, PST_E_RANGE. */
PST_INTERNAL int pst_model_check_obs(const pst_observation *o);

/* Solved angles (measured space: with the effects) and statuses of n points
 * on cap, points of the same dof and flexion solved as one laxity curve (one
 * scan). status[] doubles as the bookkeeping while solving. */
PST_INTERNAL int pst_model_solve_points(const pst_capsule *cap, const pst_effects *fx,
                                        const pst_observation *pts, unsigned n, pst_real *angles,
                                        int *status);

/* The capsule at a flexion: p with the pubofemoral engagement of fx (NULL:
 * none) at that flexion, on g. Errors as pst_effects_params_at, pst_capsule_init. */
PST_INTERNAL int pst_model_capsule_at(pst_capsule *cap, const pst_capsule_params *p,
                                      const pst_geometry *g, int side, const pst_effects *fx,
                                      pst_real flexion_deg);
/* pst_model_solve_points on the capsule(s) of (p, g, fx) built into *cap: one
 * capsule, or one per distinct flexion with a pubofemoral engagement. */
PST_INTERNAL int pst_model_solve_fx(pst_capsule *cap, const pst_capsule_params *p,
                                    const pst_geometry *g, int side, const pst_effects *fx,
                                    const pst_observation *pts, unsigned n, pst_real *angles,
                                    int *status);

/* Residual evaluation at x into w->capsule and angles: PST_OK with *ok = 1
 * when every observation is reached; the first unreached one in *bad. */
PST_INTERNAL int pst_model_solve_at(const pst_hip_model *l, const pst_real x[PST_MODEL_NP],
                                    const pst_observation *obs, unsigned n, pst_calibrate_work *w,
                                    pst_real *angles, int *ok, unsigned *bad);
/* The residuals at xt warm-started from the solved angles w->angle at x and
 * the Jacobian w->jac there: the linear prediction, then a fixed number of
 * Newton steps on each point's torque (no scan). A point they do not
 * converge is solved locally (safeguarded Newton from the prediction on the
 * solver's range, reachability from the torque at its ends), and cold
 * (pst_model_solve_points: its scan decides whether it is reached) when that
 * does not settle it; their torque evaluations are taken from *budget (NULL:
 * no limit), and a trial the budget cannot cover is rejected (PST_OK, *ok = 0).
 * Slots n..slots-1 pay a polish each, results discarded (fixed work for n <
 * slots). PST_OK with *ok = 1 when every point is solved; the point's
 * status (PST_E_UNREACHED, PST_E_PRELOADED) when one is not;
 * PST_E_UNSUPPORTED (solve cold) with an effect other than the matrix
 * stiffness and the geometric ones (twist, wrap radius). w->scale must hold
 * the slots' scales. w->capsule is left built at xt. */
PST_INTERNAL int pst_model_solve_warm(const pst_hip_model *l, const pst_real x[PST_MODEL_NP],
                                      const pst_real xt[PST_MODEL_NP], const pst_observation *obs,
                                      unsigned n, unsigned slots, int *budget, pst_calibrate_work *w,
                                      pst_real *angles, int *ok);
/* r = angles - observed; returns the sum of squares (r may be NULL). */
PST_INTERNAL pst_real pst_model_residuals(const pst_observation *obs, unsigned n,
                                          const pst_real *angles, pst_real *r);

/* Scratch of a Jacobian over n points: a capsule and n-entry arrays. */
typedef struct pst_model_scratch {
    pst_capsule *capsule;
    pst_real *tplus, *tminus; /* torques of the central differences */
    pst_real *dth;            /* dT/dtheta at each point */
    pst_real *theta;          /* model angle (measured angle less the neutral offset) */
    int *live;                /* PST_OK: the row carries information */
} pst_model_scratch;
/* The scratch arrays of the calibration work area. */
PST_INTERNAL void pst_model_scratch_of(pst_calibrate_work *w, pst_model_scratch *s);

/* Jacobian rows d(angle)/d(x_j) * scale_j (n rows, stride PST_MODEL_NP) of
 * points solved at x with the given angles and statuses (rows of points not
 * OK are 0), into jac; s->capsule is left built at x. */
PST_INTERNAL int pst_model_jacobian(const pst_hip_model *l, const pst_real *x,
                                    const pst_observation *pts, unsigned n, const pst_real *angles,
                                    const int *status, const pst_model_scratch *s, pst_real *jac);

/* calibrate.c: pst_calibrate, on the fixed schedule when padded; else
 * without its padding and with the iteration limits PST_CALIB_MAX_ITER and
 * PST_CALIB_MAX_EVALS (the diagnosis: many fits, its own time bound). */
PST_INTERNAL int pst_calibrate_run(const pst_geometry *geometry, const pst_capsule_params *start,
                                   const pst_observation *obs, unsigned n, const pst_calibrate_options *opt,
                                   pst_calibrate_work *w, pst_calibrate_result *res, unsigned *bad_obs,
                                   int padded);

/* advise.c: the 40 metrics with bands (factor * SD) and the D-optimal next
 * measurement at the fit x with covariance w->cov, into res. */
PST_INTERNAL int pst_calib_advise(const pst_hip_model *l, const pst_real *x, pst_real sigma,
                                  pst_real factor, pst_calibrate_work *w, pst_calibrate_result *res);

#endif /* PST_MODEL_H */
