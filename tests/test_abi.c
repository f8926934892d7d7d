/* SPDX-License-Identifier: BSD-3-Clause */
/* test_abi.c - pst_abi.h: sizes reported by the library match this
 * translation unit's, and mismatches are refused. */
#include "check.h"
#include "pst.h"

int main(void)
{
    static const unsigned long sizes[] = PST_ABI_SIZES;
    unsigned long bad[PST_ABI_SIZES_COUNT];
    unsigned i;
    CHECK(sizeof sizes / sizeof sizes[0] == PST_ABI_SIZES_COUNT);
    for (i = 0; i < PST_ABI_SIZES_COUNT; i++) {
        CHECK(pst_abi_sizeof((int)i) == sizes[i]);
        CHECK(sizes[i] > 0);
        bad[i] = sizes[i];
    }
    CHECK(pst_abi_sizeof(PST_ABI_REAL) == sizeof(pst_real));
    CHECK(pst_abi_sizeof(PST_ABI_CAPSULE) == sizeof(pst_capsule));
    CHECK(pst_abi_sizeof(PST_ABI_SHAPE_INFO) == sizeof(pst_shape_info));
    CHECK(pst_abi_sizeof(PST_ABI_REGRESSION_SET) == sizeof(pst_regression_set));
    CHECK(pst_abi_sizeof(PST_ABI_PREDICTION) == sizeof(pst_prediction));
    CHECK(pst_abi_sizeof(PST_ABI_OBSERVATION) == sizeof(pst_observation));
    CHECK(pst_abi_sizeof(PST_ABI_CALIBRATE_OPTIONS) == sizeof(pst_calibrate_options));
    CHECK(pst_abi_sizeof(PST_ABI_CALIBRATE_RESULT) == sizeof(pst_calibrate_result));
    CHECK(pst_abi_sizeof(PST_ABI_CALIBRATE_WORK) == sizeof(pst_calibrate_work));
    CHECK(pst_abi_sizeof(PST_ABI_CALIB_NEXT) == sizeof(pst_calib_next));
    CHECK(pst_abi_sizeof(PST_ABI_IMPLANT) == sizeof(pst_implant));
    CHECK(pst_abi_sizeof(PST_ABI_HALF_ANGLES) == sizeof(pst_half_angles));
    CHECK(pst_abi_sizeof(PST_ABI_IMPINGEMENT) == sizeof(pst_impingement));
    CHECK(pst_abi_sizeof(PST_ABI_PATH_TORQUE) == sizeof(pst_path_torque));
    CHECK(pst_abi_sizeof(PST_ABI_MANOEUVRE_RESULT) == sizeof(pst_manoeuvre_result));
    CHECK(pst_abi_sizeof(PST_ABI_MAP_DIR) == sizeof(pst_map_dir));
    CHECK(pst_abi_sizeof(PST_ABI_ENVELOPE_MAP) == sizeof(pst_envelope_map));
    CHECK(pst_abi_sizeof(PST_ABI_ALTERNATIVE) == sizeof(pst_alternative));
    CHECK(pst_abi_sizeof(PST_ABI_WHATIF_RESULT) == sizeof(pst_whatif_result));
    CHECK(pst_abi_sizeof(PST_ABI_WHATIF_WORK) == sizeof(pst_whatif_work));
    CHECK(pst_abi_sizeof(PST_ABI_EFFECTS) == sizeof(pst_effects));
    CHECK(pst_abi_sizeof(PST_ABI_DIAG_CANDIDATE) == sizeof(pst_diag_candidate));
    CHECK(pst_abi_sizeof(PST_ABI_DIAGNOSE_OPTIONS) == sizeof(pst_diagnose_options));
    CHECK(pst_abi_sizeof(PST_ABI_DIAGNOSE_RESULT) == sizeof(pst_diagnose_result));
    CHECK(pst_abi_sizeof(PST_ABI_DIAGNOSE_WORK) == sizeof(pst_diagnose_work));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE) == sizeof(pst_knee));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_STATE) == sizeof(pst_knee_state));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_LAXITY) == sizeof(pst_knee_laxity));
    CHECK(pst_abi_sizeof(PST_ABI_PREDICTION_CHECK) == sizeof(pst_prediction_check));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_ADL) == sizeof(pst_knee_adl));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_WHATIF) == sizeof(pst_knee_whatif));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_OBSERVATION) == sizeof(pst_knee_observation));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_CALIB_RESULT) == sizeof(pst_knee_calib_result));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_CALIB_WORK) == sizeof(pst_knee_calib_work));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_REGRESSION_SET) == sizeof(pst_knee_regression_set));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_PREDICTION) == sizeof(pst_knee_prediction));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_PREDICTION_CHECK) == sizeof(pst_knee_prediction_check));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_PREDICT_WORK) == sizeof(pst_knee_predict_work));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_PLAN_OPTIONS) == sizeof(pst_knee_plan_options));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_PLAN_CANDIDATE) == sizeof(pst_knee_plan_candidate));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_PLAN_RESULT) == sizeof(pst_knee_plan_result));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_PLAN_WORK) == sizeof(pst_knee_plan_work));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_EFFECTS) == sizeof(pst_knee_effects));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_DIAG_CANDIDATE) == sizeof(pst_knee_diag_candidate));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_DIAG_OPTIONS) == sizeof(pst_knee_diag_options));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_DIAG_RESULT) == sizeof(pst_knee_diag_result));
    CHECK(pst_abi_sizeof(PST_ABI_KNEE_DIAG_WORK) == sizeof(pst_knee_diag_work));
    CHECK(PST_ABI_KNEE_DIAG_WORK + 1 == PST_ABI_SIZES_COUNT);
    CHECK(pst_abi_sizeof(-1) == 0);
    CHECK(pst_abi_sizeof(PST_ABI_SIZES_COUNT) == 0);
    CHECK(pst_abi_version() == PST_ABI_VERSION);
    CHECK_RC(PST_ABI_CHECK(), PST_OK);
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, sizes, PST_ABI_SIZES_COUNT), PST_OK);
    /* an older caller knowing only the first kinds */
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, sizes, 1), PST_OK);
    /* a caller built before the shape, prediction and calibration kinds (13 entries) */
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, sizes, PST_ABI_LAXITY_METRICS + 1), PST_OK);
    /* a caller built before the implant and envelope kinds (21 entries) */
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, sizes, PST_ABI_CALIB_NEXT + 1), PST_OK);
    /* a caller built before the effect and diagnosis kinds (31 entries) */
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, sizes, PST_ABI_WHATIF_WORK + 1), PST_OK);
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, NULL, 0), PST_OK);
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, NULL, 1), PST_E_NULL);
    CHECK_RC(pst_abi_check(PST_ABI_VERSION + 1, sizes, PST_ABI_SIZES_COUNT), PST_E_UNSUPPORTED);
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, sizes, PST_ABI_SIZES_COUNT + 1), PST_E_UNSUPPORTED);
    /* a float caller on a double library (or the reverse) */
    bad[PST_ABI_REAL] = sizeof(pst_real) == 8 ? 4 : 8;
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, bad, PST_ABI_SIZES_COUNT), PST_E_UNSUPPORTED);
    bad[PST_ABI_REAL] = sizes[PST_ABI_REAL];
    bad[PST_ABI_CAPSULE] += 8;
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, bad, PST_ABI_SIZES_COUNT), PST_E_UNSUPPORTED);
    bad[PST_ABI_CAPSULE] = sizes[PST_ABI_CAPSULE];
    /* a mismatch in one of the envelope kinds is caught too */
    bad[PST_ABI_MANOEUVRE_RESULT] += 4;
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, bad, PST_ABI_SIZES_COUNT), PST_E_UNSUPPORTED);
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, bad, PST_ABI_CALIB_NEXT + 1), PST_OK);
    bad[PST_ABI_MANOEUVRE_RESULT] = sizes[PST_ABI_MANOEUVRE_RESULT];
    /* and in a diagnosis kind, which an older caller does not check */
    bad[PST_ABI_DIAGNOSE_RESULT] += 8;
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, bad, PST_ABI_SIZES_COUNT), PST_E_UNSUPPORTED);
    CHECK_RC(pst_abi_check(PST_ABI_VERSION, bad, PST_ABI_WHATIF_WORK + 1), PST_OK);
    return check_report("test_abi");
}
