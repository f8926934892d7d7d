/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_config.h - compile-time configuration of the pst library.
 *
 * Every build option below has a documented default and is guarded by
 * #ifndef, so it can be set in either of two ways:
 *  - one at a time with -D on the compiler command line (-DPST_WHATIF_MAX=32);
 *  - several at once in a header of your own, named on the command line:
 *        -DPST_USER_CONFIG_FILE='"my_pst_config.h"'
 *    (as Mbed TLS's MBEDTLS_USER_CONFIG_FILE). The name is looked up as any
 *    #include "..." from this header is: give its directory with -I. That
 *    file is included first, before any default, and may #define any option
 *    guarded by #ifndef below; what it leaves undefined keeps its default.
 *    The #error consistency checks run after it: here for the options among
 *    themselves, and in the module headers for an option against a constant
 *    of the model declared there (e.g. PST_CALIB_MAX_OBS against the
 *    candidate points of pst_calibrate.h). tests/config/user_config.h is an
 *    example.
 *
 * The library and every program using it must be compiled with the same
 * options: most of them size public structs. PST_ABI_CHECK() (pst_abi.h)
 * catches a mismatch at start-up. Memory figures below: "double / float",
 * the double build on x86-64 and the float build (x86-64 and Cortex-M alike).
 *
 * C++: this header declares no function or object (a typedef and macros), so
 * it has no extern "C" block; the other headers include it, with the standard
 * headers, outside theirs.
 *
 * Not options: constants fixed by the model or by the compiled-in tables
 * (PST_SECTORS here; PST_DOF_COUNT, PST_METRIC_COUNT, PST_CALIB_PARAMS,
 * PST_SHAPE_MODES, PST_TRAINING_SETS, ... in their module headers) and the
 * physical input ranges. Quantities derived from options (PST_CAPSULE_FIBRES,
 * PST_LAXITY_SCAN_POINTS, PST_PATH_IMP_SAMPLES, PST_PATH_TORQUE_SAMPLES, PST_MAP_IMP_POINTS,
 * PST_PREDICT_MAX_TERMS) follow them.
 *
 * A float and a double build are NOT ABI compatible: the library file name
 * carries the scalar type (libpst-double.a / libpst-float.a) so they cannot
 * be mixed up at link time.
 */
#ifndef PST_CONFIG_H
#define PST_CONFIG_H

/* The user's configuration file, before any default. */
#if defined(PST_USER_CONFIG_FILE)
#include PST_USER_CONFIG_FILE
#endif

#include <limits.h>
#include <math.h>

/* Scalar type. Define PST_REAL_FLOAT for single precision (Cortex-M4F). */
#if defined(PST_REAL_FLOAT)
typedef float pst_real;
#define PST_R(x) x##f          /* literal of the scalar type */
#define PST_M(fn) fn##f        /* libm function of the scalar type */
#define PST_REAL_NAME "float"
#define PST_REAL_EPS 1.1920929e-07f
#else
typedef double pst_real;
#define PST_R(x) x
#define PST_M(fn) fn
#define PST_REAL_NAME "double"
#define PST_REAL_EPS 2.220446049250313e-16
#endif

/* Capsule sectors: fixed by the model (Chapter 3: six 60-degree sectors). Not an option. */
#define PST_SECTORS 6

/* ---- capsule ------------------------------------------------------------ */

/* Fibre lines per sector (parallel). Each carries 1/M of the sector stiffness.
 * Default 6: 36 fibres, 10-degree spacing on the attachment ellipses.
 * Convergence against M = 24 is reported by tests/test_capsule.c. */
#ifndef PST_FIBRES_PER_SECTOR
#define PST_FIBRES_PER_SECTOR 6    /* 1..64; each adds 6 fibres: pst_capsule +816 / +432 B (and every work struct
                                    * holding one), and the work of every torque evaluation */
#endif
#define PST_CAPSULE_FIBRES (PST_SECTORS * PST_FIBRES_PER_SECTOR)

/* ---- laxity solver ------------------------------------------------------ */

/* A fixed scan of the rotation range (the torque and its slope at every
 * point), then for each torque a fixed number of refinement steps on the
 * torque and its analytic slope inside the first bracket rising through it
 * (from the cubic Hermite root of the bracket's ends; the cubic Hermite root
 * of the last two points where it refines Newton's, else safeguarded Newton).
 * Torque evaluations per laxity curve = ((PST_LAXITY_NEG_DEG +
 * PST_LAXITY_MAX_DEG)/PST_LAXITY_STEP_DEG + 1) + PST_LAXITY_REFINE * (number
 * of torques on the curve); in pst_laxity_metrics_eval the second torque
 * (5 N*m, warm-started from the 1 N*m root) takes PST_LAXITY_REFINE_WARM,
 * and the two dofs of an axis (IR/ER, AD/AB: one joint coordinate) share
 * one scan per flexion, 2 * max(NEG, MAX) / STEP + 1 points for both.
 * Defaults: 9 scan points, 6 and 5 steps: 20 evaluations per curve; per
 * metrics call 10 pair scans of 13 points and 20 x (6 + 5) steps, 350
 * evaluations (400 with a scan per curve); within 8e-12 deg of the converged
 * root on 76,800 laxities over the calibration box and a population
 * (docs/findings.md "Benchmarks"; not on every curve: over 1,000 specimens
 * of the test's box 3 off-grid laxities stay up to 2.5e-2 deg off). The float build keeps the step counts:
 * there 5 steps leave 9.6e-3 deg, 4 warm steps 1.1e-4 deg on the test's box,
 * against float's own 8.5e-4 deg from double. */
#ifndef PST_LAXITY_MAX_DEG
#define PST_LAXITY_MAX_DEG 120     /* physiological range searched, degrees */
#endif
#ifndef PST_LAXITY_NEG_DEG
#define PST_LAXITY_NEG_DEG 40      /* scan starts this far on the other side of neutral */
#endif
#ifndef PST_LAXITY_STEP_DEG
#define PST_LAXITY_STEP_DEG 20     /* scan step, degrees */
#endif
/* 1 (default): a fibre that can wrap computes its wrapped path at every
 * evaluation, wrapped by that pose or not, so the work of a torque evaluation
 * does not depend on the pose or the head size (instruction count max/min
 * 1.03 for the envelope check against 1.16 with 0) at about twice the cost of a
 * torque evaluation. 0: the wrapped path only when the pose wraps the fibre. */
#ifndef PST_WRAP_FIXED_WORK
#define PST_WRAP_FIXED_WORK 1
#endif
/* 1: the library's internal invariants (PST_ASSERT in src/, a handful per
 * module: indices inside their arrays, counts within their bounds, solver
 * brackets and states) trap when violated (__builtin_trap on gcc/clang;
 * elsewhere define PST_ASSERT_FAIL() too). 0 (default): compiled out. `make
 * test` links its test binaries against a library built with 1. Not an ABI
 * option: no struct changes. */
#ifndef PST_ASSERT_ENABLE
#define PST_ASSERT_ENABLE 0
#endif
#ifndef PST_LAXITY_REFINE
#define PST_LAXITY_REFINE 6        /* refinement steps per torque (box: 5: 4e-5 deg, 6: 8e-12 deg worst) */
#endif
#ifndef PST_LAXITY_REFINE_WARM
#define PST_LAXITY_REFINE_WARM 5   /* steps, the metrics' 5 N*m (box residual: 4: 3e-5, 5: 3e-11) */
#endif
/* Scan points per curve; each is one pst_real of stack in the laxity and map solvers. */
#define PST_LAXITY_SCAN_POINTS ((PST_LAXITY_NEG_DEG + PST_LAXITY_MAX_DEG) / PST_LAXITY_STEP_DEG + 1)

/* Longest torque list accepted by one pst_laxity_curve call. */
#ifndef PST_CURVE_MAX_POINTS
#define PST_CURVE_MAX_POINTS 64    /* >= 16; no struct, 24 / 16 B of stack per point in pst_effects_predict */
#endif

/* ---- dislocation envelope (pst_envelope.h) ------------------------------- */

#ifndef PST_PATH_SPAN_DEG
#define PST_PATH_SPAN_DEG 60       /* manoeuvre path followed this far, degrees (30..90) */
#endif
#ifndef PST_PATH_STEP_DEG
#define PST_PATH_STEP_DEG 1        /* resolution of the impingement clearance's bracket along the path, degrees */
#endif
/* clearance scan spacing, degrees; its first bracket is rescanned every PST_PATH_STEP_DEG */
#ifndef PST_PATH_IMP_SCAN_DEG
#if PST_PATH_STEP_DEG >= 1 && (5 % PST_PATH_STEP_DEG) == 0 && (PST_PATH_SPAN_DEG % 5) == 0
#define PST_PATH_IMP_SCAN_DEG 5
#else
#define PST_PATH_IMP_SCAN_DEG PST_PATH_STEP_DEG
#endif
#endif
#ifndef PST_PATH_TORQUE_STEP_DEG
#define PST_PATH_TORQUE_STEP_DEG 5 /* path sample spacing of the capsule torque, degrees; one capsule torque per sample */
#endif
/* capsule-torque scan spacing, degrees; its first bracket is rescanned every
 * PST_PATH_TORQUE_STEP_DEG */
#ifndef PST_PATH_TORQUE_SCAN_DEG
#if PST_PATH_TORQUE_STEP_DEG >= 1 && (10 % PST_PATH_TORQUE_STEP_DEG) == 0 && (PST_PATH_SPAN_DEG % 10) == 0
#define PST_PATH_TORQUE_SCAN_DEG 10
#else
#define PST_PATH_TORQUE_SCAN_DEG PST_PATH_TORQUE_STEP_DEG
#endif
#endif
#ifndef PST_PATH_REFINE
#define PST_PATH_REFINE 8          /* Illinois steps on the combined torque */
#endif
#ifndef PST_PATH_IMP_REFINE
#define PST_PATH_IMP_REFINE 8      /* Illinois steps on the impingement clearance from a 1-degree bracket (paths and map) */
#endif

/* Map grid, degrees: PST_MAP_FLEXIONS flexions from PST_MAP_FLEXION_MIN in
 * PST_MAP_FLEXION_STEP steps (default -30 .. 120), likewise adductions
 * (default -20 .. 20). Each cell costs 2 pst_map_dir in pst_envelope_map and
 * 2 directions of map work. */
#ifndef PST_MAP_FLEXION_MIN
#define PST_MAP_FLEXION_MIN (-30)  /* first flexion of the map grid */
#endif
#ifndef PST_MAP_FLEXION_STEP
#define PST_MAP_FLEXION_STEP 10    /* flexion spacing of the map grid */
#endif
#ifndef PST_MAP_FLEXIONS
#define PST_MAP_FLEXIONS 16        /* flexions of the map grid; each costs pst_envelope_map +400 / +280 B */
#endif
#ifndef PST_MAP_ADDUCTION_MIN
#define PST_MAP_ADDUCTION_MIN (-20) /* first adduction of the map grid */
#endif
#ifndef PST_MAP_ADDUCTION_STEP
#define PST_MAP_ADDUCTION_STEP 10  /* adduction spacing of the map grid */
#endif
#ifndef PST_MAP_ADDUCTIONS
#define PST_MAP_ADDUCTIONS 5       /* adductions of the map grid; each costs pst_envelope_map +1280 / +896 B */
#endif
#ifndef PST_MAP_ROT_STEP_DEG
#define PST_MAP_ROT_STEP_DEG 10    /* map: scan step of the rotation where the capsule reaches the threshold */
#endif
#ifndef PST_MAP_ROT_REFINE
#define PST_MAP_ROT_REFINE 8       /* map: Illinois steps on that bracket */
#endif
#define PST_MAP_ROT_POINTS ((PST_LAXITY_NEG_DEG + PST_LAXITY_MAX_DEG) / PST_MAP_ROT_STEP_DEG + 1)
#ifndef PST_MAP_IMP_STEP
#define PST_MAP_IMP_STEP 5         /* map impingement scan step, degrees (0 .. PST_LAXITY_MAX_DEG); stack 1 pst_real per point */
#endif

#ifndef PST_WHATIF_MAX
#define PST_WHATIF_MAX 64          /* alternatives per pst_whatif_eval call (>= PST_WHATIF_DEFAULT_MAX); no struct, bounds the work */
#endif

/* ---- calibration (pst_calibrate.h) and diagnosis (pst_diagnose.h) -------- */

#ifndef PST_CALIB_MAX_OBS
#define PST_CALIB_MAX_OBS 160      /* observations per calibration (>= the 120 candidate points); each costs
                                    * pst_calibrate_work +196 / +104 B, pst_calibrate_result +16 / +8 B,
                                    * pst_diagnose_work +324 / +172 B, pst_diagnose_result +36 / +20 B,
                                    * 4 B of stack in pst_diagnose */
#endif
#ifndef PST_CALIB_MAX_ITER
#define PST_CALIB_MAX_ITER 40      /* LM iterations (default and upper limit of max_iterations); no memory */
#endif
#ifndef PST_CALIB_MAX_TRIES
#define PST_CALIB_MAX_TRIES 12     /* trial steps per LM iteration; no memory */
#endif
/* Residual evaluations (a laxity solve of every observation) in one fit, all
 * iterations together: the hard bound on the work (about 0.35 ms each for the
 * 40 metrics on the benchmark machine). */
#ifndef PST_CALIB_MAX_EVALS
#define PST_CALIB_MAX_EVALS 100    /* >= 2 (the start and one trial step); no memory */
#endif
/* The fixed schedule of pst_calibrate (pst_calibrate.h): every call pays this
 * many Jacobians (with max_iterations 0) and this many trial solves less one,
 * used or not. At most PST_CALIB_MAX_ITER and PST_CALIB_MAX_EVALS. */
#ifndef PST_CALIB_FIXED_ITER
#define PST_CALIB_FIXED_ITER 24    /* no memory */
#endif
#ifndef PST_CALIB_FIXED_EVALS
#define PST_CALIB_FIXED_EVALS 41   /* >= 2; no memory */
#endif
/* Torque evaluations the trial steps of one pst_calibrate call may spend on
 * the points their warm start does not converge (local and cold point
 * solves); a trial beyond it is rejected. The bound on the fixed schedule's
 * variable work (docs/findings.md "Fixed-work calibration"). */
#ifndef PST_CALIB_FALLBACK_EVALS
#define PST_CALIB_FALLBACK_EVALS 1200 /* no memory */
#endif
#ifndef PST_DIAG_MAX_FOLDS
#define PST_DIAG_MAX_FOLDS 8       /* interior flexions held out one at a time; 1 pst_real of pst_diagnose_work each,
                                    * and up to 5 calibrations each; more flexions: the even/odd split */
#endif

/* ---- prediction (pst_predict.h) ------------------------------------------ */

#ifndef PST_PREDICT_MAX_METRICS
#define PST_PREDICT_MAX_METRICS 32 /* laxity metrics one regression set may use (32..40: the shipped set 1
                                    * uses 32); each costs pst_regression_set +116 / +60 B, pst_prediction +4 B */
#endif

/* ---- knee (pst_knee.h) ----------------------------------------------------- */

/* Ligament bundles one pst_knee holds (the anchor knee has 89). Each costs
 * pst_knee +136 / +72 B (one pst_fibre) and pst_knee_state +8 / +4 B (its
 * tension), and one fibre of work per equilibrium evaluation. */
#ifndef PST_KNEE_MAX_BUNDLES
#define PST_KNEE_MAX_BUNDLES 96    /* 1..4096 (pst_bundle_eval's bound); >= 89 to load the anchor knee */
#endif

/* ---- consistency checks (after the user's file and the defaults) ---------- */

#if PST_WRAP_FIXED_WORK != 0 && PST_WRAP_FIXED_WORK != 1
#error "PST_WRAP_FIXED_WORK must be 0 or 1"
#endif
#if PST_ASSERT_ENABLE != 0 && PST_ASSERT_ENABLE != 1
#error "PST_ASSERT_ENABLE must be 0 or 1"
#endif
#if PST_FIBRES_PER_SECTOR < 1 || PST_FIBRES_PER_SECTOR > 64
#error "PST_FIBRES_PER_SECTOR must be in 1..64"
#endif
#if PST_LAXITY_STEP_DEG < 1 || (PST_LAXITY_MAX_DEG % PST_LAXITY_STEP_DEG) != 0
#error "PST_LAXITY_MAX_DEG must be a positive multiple of PST_LAXITY_STEP_DEG"
#endif
#if PST_LAXITY_NEG_DEG < 0 || (PST_LAXITY_NEG_DEG % PST_LAXITY_STEP_DEG) != 0 || PST_LAXITY_NEG_DEG > 90
#error "PST_LAXITY_NEG_DEG must be a multiple of PST_LAXITY_STEP_DEG in 0..90"
#endif
#if PST_LAXITY_MAX_DEG > 170
#error "PST_LAXITY_MAX_DEG above 170 degrees is outside any joint's range"
#endif
#if PST_LAXITY_REFINE < 1 || PST_LAXITY_REFINE > 60
#error "PST_LAXITY_REFINE must be in 1..60"
#endif
#if PST_LAXITY_REFINE_WARM < 1 || PST_LAXITY_REFINE_WARM > PST_LAXITY_REFINE
#error "PST_LAXITY_REFINE_WARM must be in 1..PST_LAXITY_REFINE"
#endif
/* pst_calibrate and pst_diagnose solve up to 16 points of one curve per call
 * (SOLVE_CHUNK in src/infer/hip_model.c). */
#if PST_CURVE_MAX_POINTS < 16 || PST_CURVE_MAX_POINTS > INT_MAX / 2
#error "PST_CURVE_MAX_POINTS must be at least 16 (the points pst_calibrate solves in one curve)"
#endif

#if PST_PATH_STEP_DEG < 1 || (PST_PATH_SPAN_DEG % PST_PATH_STEP_DEG) != 0 || PST_PATH_SPAN_DEG > 90
#error "PST_PATH_SPAN_DEG must be a multiple of PST_PATH_STEP_DEG in 30..90"
#endif
#if PST_PATH_STEP_DEG < 1 || PST_PATH_IMP_SCAN_DEG < PST_PATH_STEP_DEG || \
    (PST_PATH_IMP_SCAN_DEG % PST_PATH_STEP_DEG) != 0 || (PST_PATH_SPAN_DEG % PST_PATH_IMP_SCAN_DEG) != 0
#error "PST_PATH_IMP_SCAN_DEG must be a multiple of PST_PATH_STEP_DEG that divides PST_PATH_SPAN_DEG"
#endif
#if PST_PATH_TORQUE_STEP_DEG < 1 || PST_PATH_TORQUE_SCAN_DEG < PST_PATH_TORQUE_STEP_DEG || \
    (PST_PATH_TORQUE_SCAN_DEG % PST_PATH_TORQUE_STEP_DEG) != 0 || \
    (PST_PATH_SPAN_DEG % PST_PATH_TORQUE_SCAN_DEG) != 0
#error "PST_PATH_TORQUE_SCAN_DEG must be a multiple of PST_PATH_TORQUE_STEP_DEG that divides PST_PATH_SPAN_DEG"
#endif
#if PST_PATH_TORQUE_STEP_DEG < 1 || (PST_PATH_SPAN_DEG % PST_PATH_TORQUE_STEP_DEG) != 0
#error "PST_PATH_SPAN_DEG must be a multiple of PST_PATH_TORQUE_STEP_DEG"
#endif
#if PST_PATH_REFINE < 1 || PST_PATH_REFINE > 60 || PST_PATH_IMP_REFINE < 1 || PST_PATH_IMP_REFINE > 60
#error "PST_PATH_REFINE and PST_PATH_IMP_REFINE must be in 1..60"
#endif
#if PST_MAP_ROT_STEP_DEG < 1 || (PST_LAXITY_MAX_DEG % PST_MAP_ROT_STEP_DEG) != 0 || \
    (PST_LAXITY_NEG_DEG % PST_MAP_ROT_STEP_DEG) != 0
#error "PST_LAXITY_MAX_DEG and PST_LAXITY_NEG_DEG must be multiples of PST_MAP_ROT_STEP_DEG"
#endif
#if PST_MAP_ROT_REFINE < 1 || PST_MAP_ROT_REFINE > 60
#error "PST_MAP_ROT_REFINE must be in 1..60"
#endif
#if PST_MAP_IMP_STEP < 1 || (PST_LAXITY_MAX_DEG % PST_MAP_IMP_STEP) != 0
#error "PST_LAXITY_MAX_DEG must be a multiple of PST_MAP_IMP_STEP"
#endif
/* Map poses stay inside pst_pose's [-180, 180] (this also keeps the grid
 * values' int arithmetic far from overflow). */
#if PST_MAP_FLEXIONS < 1 || PST_MAP_FLEXION_STEP < 1 || PST_MAP_FLEXION_MIN < -180 || \
    PST_MAP_FLEXION_MIN + (PST_MAP_FLEXIONS - 1) * PST_MAP_FLEXION_STEP > 180
#error "PST_MAP_FLEXIONS, PST_MAP_FLEXION_STEP must be >= 1 and the flexion grid inside -180..180"
#endif
/* The adduction grid must contain neutral adduction (0): the row the
 * envelope summary reads. */
#if PST_MAP_ADDUCTIONS < 1 || PST_MAP_ADDUCTION_STEP < 1 || PST_MAP_ADDUCTION_MIN > 0 || \
    PST_MAP_ADDUCTION_MIN < -180 || ((0 - PST_MAP_ADDUCTION_MIN) % PST_MAP_ADDUCTION_STEP) != 0 || \
    PST_MAP_ADDUCTION_MIN + (PST_MAP_ADDUCTIONS - 1) * PST_MAP_ADDUCTION_STEP < 0 || \
    PST_MAP_ADDUCTION_MIN + (PST_MAP_ADDUCTIONS - 1) * PST_MAP_ADDUCTION_STEP > 180
#error "PST_MAP_ADDUCTION_*: the adduction grid must lie inside -180..180 and contain 0"
#endif
#if PST_WHATIF_MAX < 1 || PST_WHATIF_MAX > INT_MAX
#error "PST_WHATIF_MAX must be in 1..INT_MAX"
#endif

#if PST_CALIB_MAX_OBS < 1 || PST_CALIB_MAX_ITER < 1 || PST_CALIB_MAX_TRIES < 1
#error "PST_CALIB_MAX_OBS, PST_CALIB_MAX_ITER and PST_CALIB_MAX_TRIES must be positive"
#endif
#if PST_CALIB_FIXED_ITER < 1 || PST_CALIB_FIXED_ITER > PST_CALIB_MAX_ITER || PST_CALIB_FIXED_EVALS < 2 || \
    PST_CALIB_FIXED_EVALS > PST_CALIB_MAX_EVALS
#error "PST_CALIB_FIXED_ITER and PST_CALIB_FIXED_EVALS must lie in 1..PST_CALIB_MAX_ITER and 2..PST_CALIB_MAX_EVALS"
#endif
#if PST_CALIB_MAX_EVALS < 2 || PST_CALIB_MAX_EVALS > INT_MAX
#error "PST_CALIB_MAX_EVALS must be at least 2 (the start and one trial step)"
#endif
#if PST_DIAG_MAX_FOLDS < 1 || PST_DIAG_MAX_FOLDS > INT_MAX - 1
#error "PST_DIAG_MAX_FOLDS must be positive"
#endif
/* The compiled-in regression tables (tables/regression.c): set 1 uses 32 metrics. */
#if PST_PREDICT_MAX_METRICS < 32
#error "PST_PREDICT_MAX_METRICS must be at least 32 (the metrics of the shipped training set 1)"
#endif

#if PST_KNEE_MAX_BUNDLES < 1 || PST_KNEE_MAX_BUNDLES > 4096
#error "PST_KNEE_MAX_BUNDLES must be in 1..4096"
#endif

/* Mark fallible functions so ignoring their status is a warning. */
#if defined(__GNUC__) || defined(__clang__)
#define PST_NODISCARD __attribute__((warn_unused_result))
#else
#define PST_NODISCARD
#endif

/* An output parameter that must not overlap the inputs: the function checks
 * the address ranges and returns PST_E_ARG (nothing written). C99 restrict;
 * empty in C++, which has no restrict. */
#if defined(__cplusplus)
#define PST_RESTRICT
#else
#define PST_RESTRICT restrict
#endif

#endif /* PST_CONFIG_H */
