/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_abi.h - ABI discipline for callers that do not see pst's headers at
 * compile time of the library they load (ctypes, other languages, a firmware
 * image linked against a prebuilt library).
 *
 * A caller checks once, at start-up, that the struct sizes it was built with
 * (or mirrors by hand) match the library it loaded:
 *
 *     static const unsigned long sizes[] = PST_ABI_SIZES;
 *     int rc = pst_abi_check(PST_ABI_VERSION, sizes, PST_ABI_SIZES_COUNT);
 *
 * or, from C, simply PST_ABI_CHECK(). A float caller loading a double library
 * (or the other way round) fails on the first entry, sizeof(pst_real).
 *
 * Rules (append-only, so a caller built against an older header still checks
 * the part it knows):
 *  - pst_abi_kind values are never renumbered; a new public struct gets the
 *    next value and an entry at the end of PST_ABI_SIZES;
 *  - PST_ABI_VERSION is bumped whenever an existing public struct changes
 *    layout or an existing function changes signature or meaning.
 * This header is included last by pst.h: PST_ABI_SIZES names every struct.
 */
#ifndef PST_ABI_H
#define PST_ABI_H

#include "pst_laxity.h"
#include "pst_shape.h"
#include "pst_predict.h"
#include "pst_calibrate.h"
#include "pst_implant.h"
#include "pst_envelope.h"
#include "pst_diagnose.h"
#include "pst_knee.h"
#include "pst_knee_calibrate.h"
#include "pst_knee_predict.h"
#include "pst_knee_plan.h"
#include "pst_knee_effects.h"
#include "pst_knee_diagnose.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Version of the binary interface (struct layouts, signatures). */
#define PST_ABI_VERSION 4

/* What pst_abi_sizeof reports. Values are stable (append only). */
typedef enum pst_abi_kind {
    PST_ABI_REAL = 0,            /* sizeof(pst_real): 8 double, 4 float */
    PST_ABI_FIBRE_LAW_OUT = 1,   /* pst_fibre_law_out */
    PST_ABI_PATH = 2,            /* pst_path */
    PST_ABI_FIBRE = 3,           /* pst_fibre */
    PST_ABI_RIGID = 4,           /* pst_rigid */
    PST_ABI_BUNDLE_LOAD = 5,     /* pst_bundle_load */
    PST_ABI_CAPSULE_PARAMS = 6,  /* pst_capsule_params */
    PST_ABI_ELLIPSE = 7,         /* pst_ellipse */
    PST_ABI_GEOMETRY = 8,        /* pst_geometry */
    PST_ABI_CAPSULE = 9,         /* pst_capsule */
    PST_ABI_POSE = 10,           /* pst_pose */
    PST_ABI_CAPSULE_LOAD = 11,   /* pst_capsule_load */
    PST_ABI_LAXITY_METRICS = 12, /* pst_laxity_metrics */
    PST_ABI_SHAPE_INFO = 13,     /* pst_shape_info */
    PST_ABI_REGRESSION_SET = 14, /* pst_regression_set */
    PST_ABI_PREDICTION = 15,     /* pst_prediction */
    PST_ABI_OBSERVATION = 16,    /* pst_observation */
    PST_ABI_CALIBRATE_OPTIONS = 17, /* pst_calibrate_options */
    PST_ABI_CALIBRATE_RESULT = 18,  /* pst_calibrate_result */
    PST_ABI_CALIBRATE_WORK = 19,    /* pst_calibrate_work */
    PST_ABI_CALIB_NEXT = 20,        /* pst_calib_next */
    PST_ABI_IMPLANT = 21,           /* pst_implant */
    PST_ABI_HALF_ANGLES = 22,       /* pst_half_angles */
    PST_ABI_IMPINGEMENT = 23,       /* pst_impingement */
    PST_ABI_PATH_TORQUE = 24,       /* pst_path_torque */
    PST_ABI_MANOEUVRE_RESULT = 25,  /* pst_manoeuvre_result */
    PST_ABI_MAP_DIR = 26,           /* pst_map_dir */
    PST_ABI_ENVELOPE_MAP = 27,      /* pst_envelope_map */
    PST_ABI_ALTERNATIVE = 28,       /* pst_alternative */
    PST_ABI_WHATIF_RESULT = 29,     /* pst_whatif_result */
    PST_ABI_WHATIF_WORK = 30,       /* pst_whatif_work */
    PST_ABI_EFFECTS = 31,           /* pst_effects */
    PST_ABI_DIAG_CANDIDATE = 32,    /* pst_diag_candidate */
    PST_ABI_DIAGNOSE_OPTIONS = 33,  /* pst_diagnose_options */
    PST_ABI_DIAGNOSE_RESULT = 34,   /* pst_diagnose_result */
    PST_ABI_DIAGNOSE_WORK = 35,     /* pst_diagnose_work */
    PST_ABI_KNEE_BUNDLE = 36,       /* pst_knee_bundle */
    PST_ABI_KNEE_COMPARTMENT = 37,  /* pst_knee_compartment */
    PST_ABI_KNEE_IMPLANT = 38,      /* pst_knee_implant */
    PST_ABI_KNEE = 39,              /* pst_knee */
    PST_ABI_KNEE_COORDS = 40,       /* pst_knee_coords */
    PST_ABI_KNEE_LOADS = 41,        /* pst_knee_loads */
    PST_ABI_KNEE_STATE = 42,        /* pst_knee_state */
    PST_ABI_KNEE_LAXITY = 43,       /* pst_knee_laxity */
    PST_ABI_PREDICTION_CHECK = 44,  /* pst_prediction_check */
    PST_ABI_KNEE_PASSIVE = 45,      /* pst_knee_passive */
    PST_ABI_KNEE_BALANCE = 46,      /* pst_knee_balance */
    PST_ABI_KNEE_WHATIF = 47,       /* pst_knee_whatif */
    PST_ABI_KNEE_FRAME = 48,        /* pst_knee_frame */
    PST_ABI_KNEE_ADL = 49,          /* pst_knee_adl */
    PST_ABI_KNEE_OBSERVATION = 50,  /* pst_knee_observation */
    PST_ABI_KNEE_CALIB_OPTIONS = 51, /* pst_knee_calib_options */
    PST_ABI_KNEE_CALIB_STEP = 52,   /* pst_knee_calib_step */
    PST_ABI_KNEE_CALIB_NEXT = 53,   /* pst_knee_calib_next */
    PST_ABI_KNEE_CALIB_RESULT = 54, /* pst_knee_calib_result */
    PST_ABI_KNEE_CALIB_WORK = 55,   /* pst_knee_calib_work */
    PST_ABI_KNEE_REGRESSION_SET = 56, /* pst_knee_regression_set */
    PST_ABI_KNEE_PREDICTION = 57,   /* pst_knee_prediction */
    PST_ABI_KNEE_PREDICTION_CHECK = 58, /* pst_knee_prediction_check */
    PST_ABI_KNEE_PREDICT_WORK = 59, /* pst_knee_predict_work */
    PST_ABI_KNEE_PLAN_OPTIONS = 60, /* pst_knee_plan_options */
    PST_ABI_KNEE_PLAN_ADJUST = 61,  /* pst_knee_plan_adjust */
    PST_ABI_KNEE_PLAN_TERMS = 62,   /* pst_knee_plan_terms */
    PST_ABI_KNEE_PLAN_CANDIDATE = 63, /* pst_knee_plan_candidate */
    PST_ABI_KNEE_PLAN_DETAIL = 64,  /* pst_knee_plan_detail */
    PST_ABI_KNEE_PLAN_RESULT = 65,  /* pst_knee_plan_result */
    PST_ABI_KNEE_PLAN_WORK = 66,    /* pst_knee_plan_work */
    PST_ABI_KNEE_EFFECTS = 67,      /* pst_knee_effects */
    PST_ABI_KNEE_DIAG_CANDIDATE = 68, /* pst_knee_diag_candidate */
    PST_ABI_KNEE_DIAG_OPTIONS = 69, /* pst_knee_diag_options */
    PST_ABI_KNEE_DIAG_RESULT = 70,  /* pst_knee_diag_result */
    PST_ABI_KNEE_DIAG_WORK = 71     /* pst_knee_diag_work */
    /* next: 72 (add here and at the end of PST_ABI_SIZES) */
} pst_abi_kind;

/* Sizes as the caller's compiler sees them, in pst_abi_kind order. */
#define PST_ABI_SIZES                                                                  \
    {                                                                                  \
        sizeof(pst_real), sizeof(pst_fibre_law_out), sizeof(pst_path), sizeof(pst_fibre), \
            sizeof(pst_rigid), sizeof(pst_bundle_load), sizeof(pst_capsule_params),       \
            sizeof(pst_ellipse), sizeof(pst_geometry), sizeof(pst_capsule),               \
            sizeof(pst_pose), sizeof(pst_capsule_load), sizeof(pst_laxity_metrics),       \
            sizeof(pst_shape_info), sizeof(pst_regression_set), sizeof(pst_prediction),   \
            sizeof(pst_observation), sizeof(pst_calibrate_options),                       \
            sizeof(pst_calibrate_result), sizeof(pst_calibrate_work), sizeof(pst_calib_next), \
            sizeof(pst_implant), sizeof(pst_half_angles), sizeof(pst_impingement),            \
            sizeof(pst_path_torque), sizeof(pst_manoeuvre_result), sizeof(pst_map_dir),       \
            sizeof(pst_envelope_map), sizeof(pst_alternative), sizeof(pst_whatif_result),     \
            sizeof(pst_whatif_work), sizeof(pst_effects), sizeof(pst_diag_candidate),        \
            sizeof(pst_diagnose_options), sizeof(pst_diagnose_result), sizeof(pst_diagnose_work), \
            sizeof(pst_knee_bundle), sizeof(pst_knee_compartment), sizeof(pst_knee_implant),     \
            sizeof(pst_knee), sizeof(pst_knee_coords), sizeof(pst_knee_loads), sizeof(pst_knee_state), \
            sizeof(pst_knee_laxity), sizeof(pst_prediction_check), sizeof(pst_knee_passive),          \
            sizeof(pst_knee_balance), sizeof(pst_knee_whatif), sizeof(pst_knee_frame), sizeof(pst_knee_adl), \
            sizeof(pst_knee_observation), sizeof(pst_knee_calib_options), sizeof(pst_knee_calib_step), \
            sizeof(pst_knee_calib_next), sizeof(pst_knee_calib_result), sizeof(pst_knee_calib_work), \
            sizeof(pst_knee_regression_set), sizeof(pst_knee_prediction), sizeof(pst_knee_prediction_check), \
            sizeof(pst_knee_predict_work), \
            sizeof(pst_knee_plan_options), sizeof(pst_knee_plan_adjust), sizeof(pst_knee_plan_terms),   \
            sizeof(pst_knee_plan_candidate), sizeof(pst_knee_plan_detail), sizeof(pst_knee_plan_result), \
            sizeof(pst_knee_plan_work), \
            sizeof(pst_knee_effects), sizeof(pst_knee_diag_candidate), sizeof(pst_knee_diag_options),   \
            sizeof(pst_knee_diag_result), sizeof(pst_knee_diag_work)                                  \
    }
/* Number of entries in PST_ABI_SIZES (and of pst_abi_kind values); fixed, not an option. */
#define PST_ABI_SIZES_COUNT 72

/* Size in bytes of a public type in the linked library; 0 for an unknown kind. */
unsigned long pst_abi_sizeof(int kind);

/* PST_ABI_VERSION of the linked library. */
int pst_abi_version(void);

/* Compare the caller's ABI with the linked library's. sizes[i] is the caller's
 * size of kind i, for i < n; n may be smaller than the library's count (an
 * older caller checks what it knows) but not larger.
 * Errors: PST_E_NULL (sizes NULL with n > 0), PST_E_UNSUPPORTED (abi_version
 * differs, n larger than the library knows, or a size differs). */
PST_NODISCARD int pst_abi_check(int abi_version, const unsigned long *sizes, unsigned n);

/* The check with the including translation unit's own sizes:
 * if (PST_ABI_CHECK() != PST_OK) ...  (a static inline function so that it is
 * valid C99 and C++ alike). */
#define PST_ABI_CHECK() pst_abi_check_here_()
static inline int pst_abi_check_here_(void)
{
    static const unsigned long sizes[] = PST_ABI_SIZES;
    return pst_abi_check(PST_ABI_VERSION, sizes, (unsigned)(sizeof sizes / sizeof sizes[0]));
}

#ifdef __cplusplus
}
#endif

#endif /* PST_ABI_H */
