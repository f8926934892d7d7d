/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_model.h - the knee as a least-squares model (internal): the
 * parameter mapping (structure stiffness multipliers and pre-strain shifts
 * onto the bundles) and the forward model of measured rows, for
 * knee_calibrate.c. */
#ifndef PST_INFER_KNEE_MODEL_H
#define PST_INFER_KNEE_MODEL_H

#include "core/core.h"
#include "pst_knee_calibrate.h"

/* The rows' contract (pst_knee_calibrate's argument checks): PST_OK, or the
 * error with *bad the row. */
PST_INTERNAL int pst_knee_rows_check(const pst_knee_observation *obs, unsigned n, unsigned *bad);

/* The knee's definition into w: bundles copied, their reference pre-strains,
 * the solve order of the rows. Errors of pst_knee_add_bundle /
 * pst_knee_set_implant (a trial build), PST_E_ARG. */
PST_INTERNAL int pst_knee_model_setup(pst_knee_calib_work *w, const pst_knee_bundle *bundles,
                                      unsigned n_bundles, const pst_knee_implant *implant, int side,
                                      const pst_knee_observation *obs, unsigned n);

/* The solve order of n rows into w->order (setup does it for the fit's rows). */
PST_INTERNAL void pst_knee_model_order(pst_knee_calib_work *w, const pst_knee_observation *obs, unsigned n);

/* Pre-strain of a bundle at the reference pose (all joint coordinates 0):
 * L_ref / L0 - 1. slack_length > 0 (the caller checks). */
PST_INTERNAL pst_real pst_knee_ref_prestrain(const pst_knee_bundle *b);

/* One bundle with structure parameters logk, shift and the femoral
 * attachment offset (3 mm; NULL: none; the reference pre-strain kept)
 * applied (and stiffness 0 for a PCL bundle when pcl_resected). PST_OK or
 * PST_E_RANGE (no positive slack length). */
PST_INTERNAL int pst_knee_model_bundle(const pst_knee_bundle *b, pst_real ref_prestrain, pst_real logk,
                                       pst_real shift, const pst_real *offset, int pcl_resected,
                                       pst_knee_bundle *out);

/* Responses of the rows i with use[i] != 0 (use NULL: all) at the structure
 * parameters w->logk, w->shift, into resp[i]. PST_OK; PST_E_UNREACHED with
 * *bad the first row not solved; PST_E_RANGE for parameters that leave no
 * positive slack length; other errors of pst_knee_solve. */
PST_INTERNAL int pst_knee_model_responses(pst_knee_calib_work *w, int side,
                                          const pst_knee_observation *obs, unsigned n,
                                          const int *use, pst_real *resp, unsigned *bad);

/* pst_knee_model_responses, and (sens not NULL) each used row i's
 * sensitivities sens[i * PST_KNEE_CALIB_PARAMS + j] = d resp[i] / d x_j to
 * the step's np parameters (x_(per p) = ln k, x_(per p + 1) = shift,
 * x_(per p + 2..4) = femoral offset of structure w->structure[p], per =
 * w->per) by the implicit function theorem at the row's balance,
 * no solve repeated. at_warm: the rows' warm poses (w->warm, kept while
 * w->warm_on) are their balances at the current parameters, so a group whose
 * rows all have one is not solved again. Errors as pst_knee_model_responses,
 * and PST_E_NUMERIC for a singular equilibrium Jacobian (*bad not set). */
PST_INTERNAL int pst_knee_model_sensitivities(pst_knee_calib_work *w, int side, const pst_knee_observation *obs,
                                              unsigned n, const int *use, int np, pst_real *resp, pst_real *sens,
                                              int at_warm, unsigned *bad);

/* bundles with structure s's parameters logk[s], shift[s] and femoral offset
 * offset[3 s..3 s + 2] (offset NULL: none) applied (out may
 * alias bundles; written only when every bundle succeeds). PST_OK, PST_E_ARG
 * (n_bundles 0 or > PST_KNEE_MAX_BUNDLES, an unknown structure), PST_E_RANGE
 * (a slack length <= 0, or a shift that leaves none). */
PST_INTERNAL int pst_knee_model_apply(const pst_knee_bundle *bundles, unsigned n_bundles, const pst_real *logk,
                                      const pst_real *shift, const pst_real *offset, pst_knee_bundle *out);
/* pst_knee_calibrate_fx from a warm start (start NULL: the nominal knee;
 * else its fitted structures' values) and, when next is 0, without the next
 * measurement (out->next.structure = -1): knee_diagnose.c's many fits. */
PST_INTERNAL int pst_knee_calibrate_run(const pst_knee_bundle *bundles, unsigned n_bundles,
                                        const pst_knee_implant *implant, int side,
                                        const pst_knee_observation *obs, unsigned n,
                                        const pst_knee_calib_options *options, const pst_knee_effects *fx,
                                        int fit_effect, const pst_knee_calib_result *start, int next,
                                        pst_knee_calib_work *w, pst_knee_calib_result *out, unsigned *bad);

#endif /* PST_INFER_KNEE_MODEL_H */
