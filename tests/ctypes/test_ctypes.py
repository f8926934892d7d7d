#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""pst's C ABI from Python's standard ctypes (no third-party packages).

    python3 tests/ctypes/test_ctypes.py LIBPST_SO PROBE

LIBPST_SO: the shared library (build/REAL/libpst-REAL.so.X.Y.Z); its scalar type
is read from the library itself (pst_abi_sizeof(PST_ABI_REAL)).
PROBE: tests/integration/probe.c built for the same precision; its output is
the C side of every comparison.

1. Every mirrored struct below has the size the library reports
   (pst_abi_sizeof), and pst_abi_check accepts the whole table: the check a
   tablet app does once at start-up.
2. Each CASE calls the library through ctypes and compares with the probe,
   exactly (the same compiled code; %.17g round-trips).

Adding a module: mirror its structs in make_types(),
append them to ABI_KINDS in pst_abi_kind order, declare the functions in
PROTOTYPES, add a print_* line to probe.c and a @case function here.
Ends with "test_ctypes (REAL): N passed, N failed"; exit 0 only if none failed.
"""
import ctypes as C
import subprocess
import sys

# mirrored from the headers (defaults of include/pst_config.h)
PST_ABI_VERSION = 4
PST_SECTORS = 6
PST_FIBRES_PER_SECTOR = 6
PST_CAPSULE_FIBRES = PST_SECTORS * PST_FIBRES_PER_SECTOR
PST_METRIC_COUNT = 40
PST_SHAPE_MODES = 4
PST_PREDICT_OUTPUTS = 2 * PST_SECTORS
PST_PREDICT_MAX_METRICS = 32
PST_PREDICT_MAX_TERMS = PST_PREDICT_MAX_METRICS + PST_SHAPE_MODES
PST_CALIB_PARAMS = 13
PST_CALIB_MAX_OBS = 160
PST_CALIB_FIT_MAX = 14
PST_CALIB_CAND_POINTS = PST_METRIC_COUNT + 4 * 4 * 5
PST_MAP_FLEXIONS = 16
PST_DIAG_CANDIDATES = 7
DIAG_LD = 2 * 6 + PST_SHAPE_MODES  # the sector parameters and the shape scores
PST_DIAG_MAX_FOLDS = 8
PST_DIAG_CELLS = 40
PST_MAP_ADDUCTIONS = 5
PST_MANOEUVRE_ANTERIOR, PST_MANOEUVRE_POSTERIOR = 0, 1
PST_LINER_DUAL_MOBILITY = 2
PST_KNEE_MAX_BUNDLES = 96
PST_KNEE_STRUCTURES = 10
PST_KNEE_CALIB_MAX_OBS = 160
PST_KNEE_CALIB_PARAMS = 45
PST_KNEE_ARCS = 6
PST_KNEE_PLAN_DIMS = 6
PST_KNEE_PLAN_MAX_CANDIDATES = 512
PST_KNEE_PLAN_TOP = 5
# the probe's shape-model scores (tests/integration/probe.c, probe_scores)
PROBE_SCORES = (0.5, -1.0, 0.25, 1.5)
PST_OK, PST_E_NULL, PST_E_RANGE, PST_E_ARG, PST_E_UNSUPPORTED = 0, -1, -3, -4, -10
PST_SIDE_RIGHT = 0

passed = 0
failed = 0


def check(cond, what):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print("FAIL: " + what)


def make_types(real):
    """ctypes mirrors of the public structs, for pst_real = real."""
    def s(name, fields):
        return type(name, (C.Structure,), {"_fields_": fields})

    t = {}
    t["pst_fibre_law_out"] = s("pst_fibre_law_out", [("tension", real), ("slope", real), ("energy", real)])
    t["pst_path"] = s("pst_path", [("length", real), ("dl_db", real * 3), ("wrap_arc", real),
                                   ("wrapped", C.c_int)])
    t["pst_fibre"] = s("pst_fibre", [("origin", real * 3), ("insertion", real * 3)] +
                       [(n, real) for n in ("slack_length", "strain_length", "stiffness", "radius",
                                            "origin_norm", "insertion_norm", "tangent_origin",
                                            "tangent_insertion", "wrap_angle", "cos_wrap")] +
                       [("group", C.c_int), ("wraps", C.c_int)])
    t["pst_rigid"] = s("pst_rigid", [("rotation", real * 9), ("translation", real * 3)])
    t["pst_bundle_load"] = s("pst_bundle_load", [("force", real * 3), ("moment", real * 3),
                                                 ("energy", real)])
    t["pst_capsule_params"] = s("pst_capsule_params", [
        ("stiffness", real * PST_SECTORS), ("prestrain", real * PST_SECTORS),
        ("twist_deg", real), ("convention", C.c_int)])
    t["pst_ellipse"] = s("pst_ellipse", [("centre", real * 3), ("inclination_deg", real),
                                         ("version_deg", real), ("semi_ref", real),
                                         ("semi_perp", real)])
    t["pst_geometry"] = s("pst_geometry", [("rim", t["pst_ellipse"]), ("femoral", t["pst_ellipse"]),
                                           ("wrap_diameter", real)])
    t["pst_capsule"] = s("pst_capsule", [("fibre", t["pst_fibre"] * PST_CAPSULE_FIBRES),
                                         ("wrap_radius", real), ("side", C.c_int),
                                         ("ready", C.c_int)])
    t["pst_pose"] = s("pst_pose", [("flexion_deg", real), ("adduction_deg", real),
                                   ("internal_rotation_deg", real)])
    t["pst_capsule_load"] = s("pst_capsule_load", [
        ("flexion_Nm", real), ("adduction_Nm", real), ("internal_rotation_Nm", real),
        ("moment_Nm", real * 3), ("energy_J", real), ("max_tension_N", real)])
    t["pst_laxity_metrics"] = s("pst_laxity_metrics", [("angle_deg", real * PST_METRIC_COUNT),
                                                       ("status", C.c_int * PST_METRIC_COUNT)])
    t["pst_shape_info"] = s("pst_shape_info", [("variance_fraction", real * PST_SHAPE_MODES),
                                               ("cohort_size", C.c_int), ("synthetic", C.c_int),
                                               ("source", C.c_char_p)])
    t["pst_regression_set"] = s("pst_regression_set", [
        ("dof_mask", C.c_int), ("flexion_mask", C.c_int), ("n_terms", C.c_int),
        ("training_trials", C.c_int), ("metric", C.c_int * PST_PREDICT_MAX_METRICS),
        ("intercept", real * PST_PREDICT_OUTPUTS),
        ("coef", (real * PST_PREDICT_MAX_TERMS) * PST_PREDICT_OUTPUTS),
        ("input_min", real * PST_PREDICT_MAX_TERMS), ("input_max", real * PST_PREDICT_MAX_TERMS)])
    t["pst_prediction"] = s("pst_prediction", [
        ("params", t["pst_capsule_params"]), ("extrapolated", C.c_int * PST_PREDICT_MAX_TERMS),
        ("out_of_bounds", C.c_int * PST_PREDICT_OUTPUTS), ("n_extrapolated", C.c_int),
        ("n_out_of_bounds", C.c_int)])
    t["pst_prediction_check"] = s("pst_prediction_check", [
        ("resid_deg", real * PST_METRIC_COUNT), ("compared", C.c_int * PST_METRIC_COUNT),
        ("rms_deg", real), ("max_abs_deg", real), ("worst_metric", C.c_int),
        ("n_compared", C.c_int), ("n_unreached", C.c_int), ("buildable", C.c_int),
        ("unreliable", C.c_int), ("n_uninformed", C.c_int),
        ("uninformed", C.c_int * PST_PREDICT_OUTPUTS)])
    t["pst_observation"] = s("pst_observation", [("dof", C.c_int), ("flexion_deg", real),
                                                 ("torque_Nm", real), ("angle_deg", real)])
    t["pst_effects"] = s("pst_effects", [(n, real) for n in (
        "twist_deg", "neutral_offset_deg", "wrap_radius_mm", "matrix_stiffness_Nm_deg",
        "torque_offset_Nm", "pubofemoral", "neck_contact_mm")])
    t["pst_calibrate_options"] = s("pst_calibrate_options", [
        ("fit_twist", C.c_int), ("side", C.c_int), ("max_iterations", C.c_int),
        ("noise_deg", real), ("fit_effect", C.c_int), ("effects", t["pst_effects"])])
    t["pst_calib_next"] = s("pst_calib_next", [("kind", C.c_int), ("dof", C.c_int),
                                               ("flexion_deg", real), ("torque_Nm", real),
                                               ("gain", real), ("log_det_gain", real)])
    NP, NO = PST_CALIB_PARAMS, PST_CALIB_MAX_OBS
    t["pst_calibrate_result"] = s("pst_calibrate_result", [
        ("params", t["pst_capsule_params"]), ("n_params", C.c_int), ("n_obs", C.c_int),
        ("std_error", real * NP), ("correlation", real * (NP * NP)), ("determined", C.c_int * NP),
        ("rank", C.c_int), ("condition", real), ("start_rmse_deg", real), ("rmse_deg", real),
        ("noise_deg", real), ("noise_source", C.c_int), ("interval_factor", real),
        ("iterations", C.c_int), ("evaluations", C.c_int), ("converged", C.c_int),
        ("fitted_deg", real * NO), ("fitted_band_deg", real * NO),
        ("metric_deg", real * PST_METRIC_COUNT), ("metric_band_deg", real * PST_METRIC_COUNT),
        ("metric_status", C.c_int * PST_METRIC_COUNT), ("next", t["pst_calib_next"]),
        ("effect", C.c_int), ("effects", t["pst_effects"]), ("effect_value", real),
        ("effect_std_error", real), ("effect_determined", C.c_int)])
    NF = PST_CALIB_FIT_MAX
    t["pst_calibrate_work"] = s("pst_calibrate_work", [
        ("capsule", t["pst_capsule"]), ("jac", real * (NO * NF))] +
        [(n, real * NO) for n in ("resid", "trial_angle", "angle", "tplus", "tminus")] +
        [("status", C.c_int * NO),
         ("cand", t["pst_observation"] * PST_CALIB_CAND_POINTS),
         ("cand_angle", real * PST_CALIB_CAND_POINTS),
         ("cand_jac", real * (PST_CALIB_CAND_POINTS * NF))] +
        [(n, real * (NF * NF)) for n in ("a", "m", "v", "cov")] +
        [(n, real * NF) for n in ("g", "x", "xt", "step", "eig", "lo", "hi", "scale")] +
        [("staged", t["pst_calibrate_result"]), ("jac_dth", real * NO), ("jac_theta", real * NO),
         ("jac_live", C.c_int * NO)])
    # pst_implant.h
    t["pst_implant"] = s("pst_implant", [(n, real) for n in (
        "cup_inclination_deg", "cup_anteversion_deg", "stem_anteversion_deg", "neck_shaft_deg",
        "head_diameter_mm", "neck_diameter_mm", "lip_height_mm", "lip_position_deg",
        "outer_diameter_mm", "head_offset_mm", "bone_flexion_max_deg", "bone_extension_max_deg",
        "bone_ir_max_deg", "bone_er_max_deg")] + [("liner", C.c_int), ("bone_limits", C.c_int)])
    t["pst_half_angles"] = s("pst_half_angles", [(n, real) for n in (
        "rim_deg", "lip_deg", "inner_deg", "arc_deg")])
    t["pst_impingement"] = s("pst_impingement", [("clearance_deg", real), ("neck_cup_deg", real),
                                                 ("azimuth_deg", real), ("feature", C.c_int)])
    # pst_envelope.h
    t["pst_path_torque"] = s("pst_path_torque", [(n, real) for n in (
        "flexion_Nm", "adduction_Nm", "internal_rotation_Nm", "combined_Nm")])
    t["pst_manoeuvre_result"] = s("pst_manoeuvre_result", [
        ("capsule_limit_deg", real), ("impingement_deg", real), ("margin_deg", real),
        ("torque_at_impingement_Nm", real), ("torques_at_impingement_Nm", real * 3),
        ("sector_forces_N", real * PST_SECTORS), ("torque_at_profile_end_Nm", real)] +
        [(n, C.c_int) for n in ("capsule_status", "impingement_status", "margin_kind", "feature")])
    t["pst_map_dir"] = s("pst_map_dir", [("capsule_deg", real), ("impingement_deg", real),
                                         ("margin_deg", real)] +
                         [(n, C.c_int) for n in ("capsule_status", "impingement_status",
                                                 "margin_kind", "protection")])
    t["pst_envelope_map"] = s("pst_envelope_map", [
        ("threshold_Nm", real), ("worst_margin_deg", real),
        ("cell", ((t["pst_map_dir"] * 2) * PST_MAP_ADDUCTIONS) * PST_MAP_FLEXIONS)])
    t["pst_alternative"] = s("pst_alternative", [("kind", C.c_int), ("sectors", C.c_int),
                                                 ("value", real), ("value2", real)])
    t["pst_whatif_result"] = s("pst_whatif_result", [
        ("manoeuvre", t["pst_manoeuvre_result"] * 2), ("worst_margin_deg", real),
        ("d_impingement_deg", real), ("d_capsule_deg", real)] +
        [(n, C.c_int) for n in ("worst", "status", "rank")])
    t["pst_whatif_work"] = s("pst_whatif_work", [("calibrated", t["pst_capsule"]),
                                                 ("implanted", t["pst_capsule"])])
    # pst_diagnose.h
    t["pst_diag_candidate"] = s("pst_diag_candidate", [("effect", C.c_int), ("status", C.c_int)] +
                                [(n, real) for n in ("criterion", "rmse_deg", "heldout_rmse_deg",
                                                     "value", "std_error")] + [("screened", C.c_int)])
    t["pst_diagnose_options"] = s("pst_diagnose_options", [("side", C.c_int),
                                                           ("max_iterations", C.c_int),
                                                           ("noise_deg", real),
                                                           ("pcs", real * PST_SHAPE_MODES)])
    t["pst_diagnose_result"] = s("pst_diagnose_result", [
        (n, C.c_int) for n in ("cause", "n_obs", "folds", "split", "heldout_points")] +
        [(n, real) for n in ("effect_value", "effect_std_error", "baseline_criterion",
                             "baseline_rmse_deg", "extended_rmse_deg", "heldout_baseline_rmse_deg",
                             "heldout_extended_rmse_deg")] +
        [("candidate", t["pst_diag_candidate"] * PST_DIAG_CANDIDATES),
         ("baseline_params", t["pst_capsule_params"]), ("extended_params", t["pst_capsule_params"]),
         ("extended_effects", t["pst_effects"])] +
        [(n, real * NO) for n in ("baseline_fitted_deg", "extended_fitted_deg",
                                  "heldout_baseline_deg", "heldout_extended_deg")] +
        [("heldout", C.c_int * NO)] +
        [(n, C.c_int) for n in ("verdict", "noise_source", "closest", "n_outliers", "n_cells",
                                "worst_cell")] +
        [(n, real) for n in ("noise_deg", "noise_dof", "noise_std_error_deg", "baseline_chi2",
                             "baseline_chi2_dof", "baseline_p", "extended_chi2", "extended_p")] +
        [("candidate_chi2", real * PST_DIAG_CANDIDATES), ("candidate_p", real * PST_DIAG_CANDIDATES)] +
        [(n, C.c_int * PST_DIAG_CELLS) for n in ("cell_dof", "cell_n", "cell_sense")] +
        [(n, real * PST_DIAG_CELLS) for n in ("cell_flexion_deg", "cell_mean_deg", "cell_z")] +
        [("outlier", C.c_int * NO), ("geometry_scores", real * PST_SHAPE_MODES),
         ("geometry_std_error", real * PST_SHAPE_MODES), ("extended_geometry", t["pst_geometry"])])
    t["pst_diagnose_work"] = s("pst_diagnose_work", [
        ("calib", t["pst_calibrate_work"]), ("fit", t["pst_calibrate_result"]),
        ("train", t["pst_observation"] * NO), ("train_index", C.c_uint * NO),
        ("pred", (real * NO) * (PST_DIAG_CANDIDATES + 1)), ("staged", t["pst_diagnose_result"]),
        ("kept", t["pst_observation"] * NO), ("resid", real * NO), ("twist_shift_deg", real),
        ("effect_start", real * PST_DIAG_CANDIDATES),
        ("cand_params", t["pst_capsule_params"] * PST_DIAG_CANDIDATES),
        ("cand_effects", t["pst_effects"] * PST_DIAG_CANDIDATES),
        ("fit_options", t["pst_calibrate_options"]), ("fit_start", t["pst_capsule_params"]),
        ("jac", real * (NO * DIAG_LD)), ("na", real * (DIAG_LD * DIAG_LD)),
        ("nm", real * (DIAG_LD * DIAG_LD))] +
        [(n, real * DIAG_LD) for n in ("ng", "nx", "ny")] +
        [(n, real * PST_SHAPE_MODES) for n in ("nv", "score", "score_try", "score_start")] +
        [("geo_angle", real * NO), ("geo_noise", real), ("geo_rmse", real), ("geo_bound", real), ("geo_warm", C.c_int)] +
        [(n, t["pst_geometry"]) for n in ("geo_mean", "geo_shape", "geo_try", "geo", "cand_geo")] +
        [(n, C.c_int * (PST_DIAG_CANDIDATES + 1)) for n in ("model_ok", "wanted", "run")] +
        [("fold_flexion", real * (PST_DIAG_MAX_FOLDS + 1))])
    # pst_knee.h
    t["pst_knee_bundle"] = s("pst_knee_bundle", [("structure", C.c_int), ("femur", real * 3),
                                                 ("tibia", real * 3), ("stiffness", real),
                                                 ("slack_length", real)])
    t["pst_knee_compartment"] = s("pst_knee_compartment", [
        ("femur_centre", real * 3), ("femur_radius", real * PST_KNEE_ARCS), ("arc_end", real * PST_KNEE_ARCS),
        ("femur_coronal", real), ("insert_centre", real * 3), ("insert_radius", real),
        ("insert_coronal", real), ("n_arcs", C.c_int)])
    t["pst_knee_implant"] = s("pst_knee_implant", [("compartment", t["pst_knee_compartment"] * 2)] +
                              [(n, real) for n in ("modulus", "poisson", "thickness")])
    t["pst_knee"] = s("pst_knee", [("bundle", t["pst_knee_bundle"] * PST_KNEE_MAX_BUNDLES),
                                   ("implant", t["pst_knee_implant"]),
                                   ("arc_centre", ((real * 2) * PST_KNEE_ARCS) * 2),
                                   ("foundation", (real * PST_KNEE_ARCS) * 2), ("component", t["pst_rigid"]),
                                   ("n_bundles", C.c_uint), ("side", C.c_int)])
    t["pst_knee_coords"] = s("pst_knee_coords", [(n, real) for n in (
        "flexion", "vv", "ie", "ap", "si", "ml")])
    t["pst_knee_loads"] = s("pst_knee_loads", [(n, real) for n in (
        "compression", "vv", "ie", "ap", "ml")])
    t["pst_knee_state"] = s("pst_knee_state", [
        ("coords", t["pst_knee_coords"]), ("tension", real * PST_KNEE_MAX_BUNDLES),
        ("structure_force", real * PST_KNEE_STRUCTURES), ("contact_force", real * 2),
        ("contact_centre", (real * 3) * 2), ("low_point", (real * 3) * 2), ("overlap", real * 2),
        ("residual", real * 5), ("iterations", C.c_int), ("converged", C.c_int)])
    t["pst_knee_laxity"] = s("pst_knee_laxity", [("vv_deg", (real * 11) * 4), ("ap_mm", (real * 11) * 3),
                                                 ("ok", (C.c_int * 11) * 7), ("failed", C.c_int)])
    t["pst_knee_passive"] = s("pst_knee_passive", [(n, real * 121) for n in ("vv", "ie", "ap", "si", "ml")] +
                              [("low_ap", (real * 2) * 121), ("ok", C.c_int * 121), ("failed", C.c_int)])
    t["pst_knee_balance"] = s("pst_knee_balance", [
        ("gap", (real * 2) * 2), ("vv_deg", (real * 11) * 2), ("structure_force", (real * PST_KNEE_STRUCTURES) * 2),
        ("contact_force", (real * 2) * 2), ("failed", C.c_int)])
    t["pst_knee_whatif"] = s("pst_knee_whatif", [("kind", C.c_int), ("tried", C.c_int), ("amount", real),
                                                 ("balance", t["pst_knee_balance"])])
    t["pst_knee_frame"] = s("pst_knee_frame", [("percent", real), ("flexion", real), ("loads", t["pst_knee_loads"])])
    t["pst_knee_adl"] = s("pst_knee_adl", [("low_ap", (real * 2) * 100), ("ap_range", real * 2),
                                           ("peak_structure_force", real * PST_KNEE_STRUCTURES), ("failed", C.c_int)])
    KS, KO, KP = PST_KNEE_STRUCTURES, PST_KNEE_CALIB_MAX_OBS, PST_KNEE_CALIB_PARAMS
    t["pst_knee_observation"] = s("pst_knee_observation", [
        ("protocol", C.c_int), ("pcl_resected", C.c_int), ("flexion_deg", real), ("load", real),
        ("response", real)])
    t["pst_knee_calib_options"] = s("pst_knee_calib_options", [
        ("noise_vv_deg", real), ("noise_ap_mm", real), ("steps", C.c_int), ("offsets", C.c_int)])
    t["pst_knee_calib_step"] = s("pst_knee_calib_step", [
        ("n_obs", C.c_int), ("n_params", C.c_int), ("iterations", C.c_int), ("evaluations", C.c_int),
        ("converged", C.c_int), ("noise_source", C.c_int), ("start_rmse", real), ("rmse", real),
        ("noise", real)])
    t["pst_knee_calib_next"] = s("pst_knee_calib_next", [
        ("structure", C.c_int), ("parameter", C.c_int), ("protocol", C.c_int), ("pcl_resected", C.c_int),
        ("uninformable", C.c_int), ("flexion_deg", real), ("se_before", real), ("se_after", real)])
    t["pst_knee_effects"] = s("pst_knee_effects", [(n, real) for n in (
        "slope_deg", "joint_line_mm", "pcl_flexion", "vv_offset_deg")])
    t["pst_knee_calib_result"] = s("pst_knee_calib_result", [
        ("log_stiffness", real * KS), ("prestrain", real * KS), ("se_log_stiffness", real * KS),
        ("se_prestrain", real * KS), ("fitted", C.c_int * KS), ("offset", (real * 3) * KS),
        ("se_offset", (real * 3) * KS), ("determined", (C.c_int * 5) * KS), ("at_bound", (C.c_int * 5) * KS), ("step", t["pst_knee_calib_step"] * 3),
        ("next", t["pst_knee_calib_next"]), ("n_obs", C.c_int), ("fitted_response", real * KO),
        ("effects", t["pst_knee_effects"]), ("fit_effect", C.c_int), ("effect_se", real)])
    t["pst_knee_calib_work"] = s("pst_knee_calib_work", [
        ("knee", t["pst_knee"]), ("state", t["pst_knee_state"]), ("implant", t["pst_knee_implant"]),
        ("n_bundles", C.c_uint), ("bundle", t["pst_knee_bundle"] * PST_KNEE_MAX_BUNDLES),
        ("ref_prestrain", real * PST_KNEE_MAX_BUNDLES), ("ref_len", real * PST_KNEE_MAX_BUNDLES), ("order", C.c_int * KO), ("rows", C.c_int * KO),
        ("resp", real * KO), ("trial", real * KO), ("resid", real * (KO + KP)), ("jac", real * ((KO + KP) * KP)),
        ("prior_weight", real), ("step_rows", C.c_uint), ("x", real * KP), ("xt", real * KP), ("lo", real * KP),
        ("x_keep", real * KP), ("hi", real * KP), ("scale", real * KP), ("g", real * KP), ("step", real * KP), ("eig", real * KP),
        ("a", real * (KP * KP)), ("m", real * (KP * KP)), ("cov", real * (KP * KP)), ("v", real * (KP * KP)),
        ("structure", C.c_int * KS), ("per", C.c_int), ("staged", t["pst_knee_calib_result"]),
        ("curve", t["pst_knee_observation"] * 10), ("curve_resp", (real * 10) * (KP + 1)),
        ("gc", real * (10 * KP)), ("sgc", real * 100), ("best_se", (real * KP) * 3),
        ("best_flexion", (real * KP) * 3), ("logk", real * KS), ("shift", real * KS),
        ("offset", (real * 3) * KS),
        ("fx", t["pst_knee_effects"]), ("fit_effect", C.c_int), ("effect_step", C.c_int), ("weight", real * 3),
        ("warm", t["pst_knee_coords"] * KO), ("warm_on", C.c_int)])
    KT, KR = 35, 2 * PST_KNEE_STRUCTURES  # PST_KNEE_PREDICT_MAX_TERMS, PST_KNEE_PREDICT_OUTPUTS
    t["pst_knee_regression_set"] = s("pst_knee_regression_set", [
        ("vv_mask", C.c_int), ("ap_mask", C.c_int), ("n_terms", C.c_int), ("training_trials", C.c_int),
        ("intercept", real * KR), ("coef", (real * KT) * KR), ("input_min", real * KT), ("input_max", real * KT)])
    t["pst_knee_prediction"] = s("pst_knee_prediction", [
        ("log_stiffness", real * KS), ("prestrain", real * KS), ("predicted", C.c_int * KS),
        ("out_of_bounds", C.c_int * KR), ("extrapolated", C.c_int * KT), ("n_out_of_bounds", C.c_int),
        ("n_extrapolated", C.c_int), ("set", C.c_int)])
    t["pst_knee_prediction_check"] = s("pst_knee_prediction_check", [
        ("resid", (real * 11) * 7), ("compared", (C.c_int * 11) * 7), ("vv_rmse_deg", real), ("ap_rmse_mm", real),
        ("n_vv", C.c_int), ("n_ap", C.c_int), ("n_unreached", C.c_int), ("buildable", C.c_int),
        ("unreliable", C.c_int)])
    t["pst_knee_predict_work"] = s("pst_knee_predict_work", [
        ("knee", t["pst_knee"]), ("implant", t["pst_knee_implant"]),
        ("bundle", t["pst_knee_bundle"] * PST_KNEE_MAX_BUNDLES), ("sim", t["pst_knee_laxity"]),
        ("staged", t["pst_knee_prediction_check"])])
    PD, PC = PST_KNEE_PLAN_DIMS, PST_KNEE_PLAN_MAX_CANDIDATES
    t["pst_knee_plan_options"] = s("pst_knee_plan_options", [
        ("levels", C.c_int * PD), ("step", real * PD), ("release_structure", C.c_int), ("n_top", C.c_int),
        ("n_adl", C.c_int), ("adl_activity", C.c_int), ("vv_window", real * 2), ("w_vv", real), ("w_change", real)])
    t["pst_knee_plan_adjust"] = s("pst_knee_plan_adjust", [(n, real) for n in (
        "vv_deg", "ie_deg", "ap_mm", "si_mm", "insert_mm")] + [("release_structure", C.c_int),
                                                               ("release_grade", C.c_int)])
    t["pst_knee_plan_terms"] = s("pst_knee_plan_terms", [(n, real) for n in (
        "ml_0", "ml_90", "ef", "vv_0", "vv_90", "change", "objective")])
    t["pst_knee_plan_candidate"] = s("pst_knee_plan_candidate", [
        ("index", C.c_int), ("converged", C.c_int), ("terms", t["pst_knee_plan_terms"]), ("gap", (real * 2) * 2),
        ("vv_laxity", real * 2)])
    t["pst_knee_plan_detail"] = s("pst_knee_plan_detail", [
        ("index", C.c_int), ("has_adl", C.c_int), ("adjust", t["pst_knee_plan_adjust"]),
        ("terms", t["pst_knee_plan_terms"]), ("balance", t["pst_knee_balance"]), ("vv_laxity", real * 2),
        ("adl_ap_range", real * 2), ("adl_failed", C.c_int)])
    t["pst_knee_plan_result"] = s("pst_knee_plan_result", [
        ("n_candidates", C.c_uint), ("n_unconverged", C.c_uint), ("n_top", C.c_int),
        ("baseline", t["pst_knee_plan_detail"]), ("top", t["pst_knee_plan_detail"] * PST_KNEE_PLAN_TOP),
        ("rank", t["pst_knee_plan_candidate"] * PC)])
    t["pst_knee_plan_work"] = s("pst_knee_plan_work", [
        ("knee", t["pst_knee"]), ("state", t["pst_knee_state"]), ("start", (t["pst_knee_coords"] * 3) * 2),
        ("adl", t["pst_knee_adl"]), ("frames", t["pst_knee_frame"] * 100), ("swap", t["pst_knee_plan_detail"]),
        ("held", t["pst_knee_plan_candidate"]), ("adjust", t["pst_knee_plan_adjust"]),
        ("neutral", t["pst_knee_coords"]), ("loads", t["pst_knee_loads"]), ("vv", real * 2), ("change", real),
        ("off", C.c_int * PD)])
    KC, KD = 4, 24  # PST_KNEE_DIAG_CANDIDATES, PST_KNEE_DIAG_CELLS
    t["pst_knee_diag_candidate"] = s("pst_knee_diag_candidate", [("effect", C.c_int), ("status", C.c_int)] + [
        (n, real) for n in ("value", "std_error", "chi2", "dof", "p", "criterion", "heldout")])
    t["pst_knee_diag_options"] = s("pst_knee_diag_options", [("noise_vv_deg", real), ("noise_ap_mm", real)])
    t["pst_knee_diag_result"] = s("pst_knee_diag_result", [(n, C.c_int) for n in (
        "verdict", "cause", "closest", "n_obs", "n_params", "folds", "heldout_points", "noise_source", "n_cells",
        "worst_cell")] + [(n, real) for n in (
            "noise_vv_deg", "noise_ap_mm", "effective_params", "baseline_chi2", "baseline_dof", "baseline_p",
            "baseline_criterion", "baseline_heldout", "effect_value", "effect_std_error", "extended_chi2",
            "extended_p", "split_z")] + [
        ("candidate", t["pst_knee_diag_candidate"] * KC)] + [
        (n, C.c_int * KD) for n in ("cell_protocol", "cell_pcl", "cell_n", "cell_sense")] + [
        (n, real * KD) for n in ("cell_flexion_deg", "cell_mean", "cell_z", "cell_chi2")] + [
        ("baseline_fitted", real * KO), ("extended_fitted", real * KO)])
    t["pst_knee_diag_work"] = s("pst_knee_diag_work", [
        ("calib", t["pst_knee_calib_work"]), ("fit", t["pst_knee_calib_result"]),
        ("all", t["pst_knee_calib_result"] * (1 + KC)), ("train", t["pst_knee_observation"] * KO),
        ("held", t["pst_knee_observation"] * KO), ("held_index", C.c_uint * KO), ("held_mask", C.c_int * KO),
        ("applied", t["pst_knee_bundle"] * PST_KNEE_MAX_BUNDLES), ("pred", (real * KO) * 2), ("resp", real * KO),
        ("fitted", (real * KO) * KC), ("staged", t["pst_knee_diag_result"])])
    return t


# pst_abi_kind order (include/pst_abi.h); None = the scalar itself
ABI_KINDS = [None, "pst_fibre_law_out", "pst_path", "pst_fibre", "pst_rigid", "pst_bundle_load",
             "pst_capsule_params", "pst_ellipse", "pst_geometry", "pst_capsule", "pst_pose",
             "pst_capsule_load", "pst_laxity_metrics", "pst_shape_info", "pst_regression_set",
             "pst_prediction", "pst_observation", "pst_calibrate_options", "pst_calibrate_result",
             "pst_calibrate_work", "pst_calib_next", "pst_implant", "pst_half_angles",
             "pst_impingement", "pst_path_torque", "pst_manoeuvre_result", "pst_map_dir",
             "pst_envelope_map", "pst_alternative", "pst_whatif_result", "pst_whatif_work",
             "pst_effects", "pst_diag_candidate", "pst_diagnose_options", "pst_diagnose_result",
             "pst_diagnose_work", "pst_knee_bundle", "pst_knee_compartment", "pst_knee_implant",
             "pst_knee", "pst_knee_coords", "pst_knee_loads", "pst_knee_state", "pst_knee_laxity", "pst_prediction_check",
             "pst_knee_passive", "pst_knee_balance", "pst_knee_whatif", "pst_knee_frame", "pst_knee_adl",
             "pst_knee_observation", "pst_knee_calib_options", "pst_knee_calib_step", "pst_knee_calib_next",
             "pst_knee_calib_result", "pst_knee_calib_work", "pst_knee_regression_set", "pst_knee_prediction",
             "pst_knee_prediction_check", "pst_knee_predict_work",
             "pst_knee_plan_options", "pst_knee_plan_adjust", "pst_knee_plan_terms", "pst_knee_plan_candidate",
             "pst_knee_plan_detail", "pst_knee_plan_result", "pst_knee_plan_work",
             "pst_knee_effects", "pst_knee_diag_candidate", "pst_knee_diag_options", "pst_knee_diag_result",
             "pst_knee_diag_work"]


def PROTOTYPES(t, real):
    P = C.POINTER
    return {
        "pst_abi_sizeof": (C.c_ulong, [C.c_int]),
        "pst_abi_version": (C.c_int, []),
        "pst_abi_check": (C.c_int, [C.c_int, P(C.c_ulong), C.c_uint]),
        "pst_version_string": (C.c_char_p, []),
        "pst_strerror": (C.c_char_p, [C.c_int]),
        "pst_geometry_nominal": (None, [P(t["pst_geometry"])]),
        "pst_capsule_params_nominal": (None, [P(t["pst_capsule_params"])]),
        "pst_capsule_init": (C.c_int, [P(t["pst_capsule"]), P(t["pst_capsule_params"]),
                                       P(t["pst_geometry"]), C.c_int]),
        "pst_capsule_load_at": (C.c_int, [P(t["pst_capsule"]), P(t["pst_pose"]),
                                          P(t["pst_capsule_load"])]),
        "pst_laxity_metrics_eval": (C.c_int, [P(t["pst_capsule"]), P(t["pst_laxity_metrics"])]),
        "pst_shape_table_info": (P(t["pst_shape_info"]), []),
        "pst_shape_geometry": (C.c_int, [P(real), real, P(t["pst_geometry"])]),
        "pst_predict": (C.c_int, [C.c_int, P(real), P(real), P(t["pst_prediction"])]),
        "pst_implant_nominal": (None, [P(t["pst_implant"])]),
        "pst_implant_check": (C.c_int, [P(t["pst_implant"])]),
        "pst_implant_capsule": (C.c_int, [P(t["pst_capsule"]), P(t["pst_implant"]),
                                          P(t["pst_capsule"])]),
        "pst_manoeuvre_eval": (C.c_int, [P(t["pst_capsule"]), P(t["pst_implant"]), C.c_int,
                                         P(t["pst_manoeuvre_result"])]),
    }


def load(path):
    lib = C.CDLL(path)
    lib.pst_abi_sizeof.restype = C.c_ulong
    lib.pst_abi_sizeof.argtypes = [C.c_int]
    nreal = lib.pst_abi_sizeof(0)
    real = {8: C.c_double, 4: C.c_float}.get(nreal)
    if real is None:
        sys.exit("test_ctypes: library reports sizeof(pst_real) = %d" % nreal)
    t = make_types(real)
    for name, (res, args) in PROTOTYPES(t, real).items():
        fn = getattr(lib, name)
        fn.restype = res
        fn.argtypes = args
    return lib, t, real


def probe_output(probe):
    """{key: [list of value lists]} from the probe's "key values..." lines."""
    out = subprocess.run([probe], check=True, capture_output=True, text=True).stdout
    d = {}
    for line in out.splitlines():
        key, *vals = line.split()
        d.setdefault(key, []).append(vals)
    return d


CASES = []


def case(fn):
    CASES.append(fn)
    return fn


def nominal_capsule(lib, t):
    g, p, cap = t["pst_geometry"](), t["pst_capsule_params"](), t["pst_capsule"]()
    lib.pst_geometry_nominal(C.byref(g))
    lib.pst_capsule_params_nominal(C.byref(p))
    rc = lib.pst_capsule_init(C.byref(cap), C.byref(p), C.byref(g), PST_SIDE_RIGHT)
    check(rc == PST_OK, "pst_capsule_init: %d" % rc)
    return cap


@case
def abi(lib, t, real, ref):
    sizes = []
    for kind, name in enumerate(ABI_KINDS):
        mine = C.sizeof(real if name is None else t[name])
        theirs = lib.pst_abi_sizeof(kind)
        check(mine == theirs, "sizeof %s: ctypes %d, library %d" % (name or "pst_real", mine, theirs))
        check(int(ref["sizeof"][kind][1]) == theirs, "sizeof kind %d: probe and library" % kind)
        sizes.append(mine)
    # a newer library may know more kinds than mirrored here; never fewer
    check(lib.pst_abi_sizeof(len(ABI_KINDS) - 1) != 0, "library knows every mirrored kind")
    arr = (C.c_ulong * len(sizes))(*sizes)
    check(lib.pst_abi_version() == PST_ABI_VERSION, "abi version")
    check(lib.pst_abi_check(PST_ABI_VERSION, arr, len(sizes)) == PST_OK, "pst_abi_check accepts ctypes")
    wrong = (C.c_ulong * len(sizes))(*sizes)
    wrong[0] = 12 - sizes[0]  # the other precision
    check(lib.pst_abi_check(PST_ABI_VERSION, wrong, len(sizes)) == PST_E_UNSUPPORTED,
          "pst_abi_check refuses the other precision")
    check(lib.pst_version_string().decode() == " ".join(ref["version"][0]), "version string")


@case
def errors(lib, t, real, ref):
    p, g = t["pst_capsule_params"](), t["pst_geometry"]()
    rc = lib.pst_capsule_init(None, C.byref(p), C.byref(g), PST_SIDE_RIGHT)
    check(rc == PST_E_NULL, "init(NULL) = %d" % rc)
    check(lib.pst_strerror(rc) == b"required pointer argument is NULL", "pst_strerror")


@case
def laxity_metrics(lib, t, real, ref):
    cap = nominal_capsule(lib, t)
    m = t["pst_laxity_metrics"]()
    check(lib.pst_laxity_metrics_eval(C.byref(cap), C.byref(m)) == PST_OK, "metrics_eval")
    rows = ref["metric"]
    check(len(rows) == PST_METRIC_COUNT, "probe metrics count")
    worst = 0.0
    for i, angle, status in rows:
        i = int(i)
        worst = max(worst, abs(m.angle_deg[i] - float(angle)))
        check(m.status[i] == int(status), "metric %d status" % i)
    check(worst == 0.0, "metrics: ctypes vs C, max |diff| %.3g deg" % worst)


@case
def capsule_load(lib, t, real, ref):
    cap = nominal_capsule(lib, t)
    pose = t["pst_pose"](90.0, 0.0, 20.0)
    ld = t["pst_capsule_load"]()
    check(lib.pst_capsule_load_at(C.byref(cap), C.byref(pose), C.byref(ld)) == PST_OK, "load_at")
    mine = [ld.flexion_Nm, ld.adduction_Nm, ld.internal_rotation_Nm] + list(ld.moment_Nm) + \
           [ld.energy_J, ld.max_tension_N]
    theirs = [float(v) for v in ref["load"][0]]
    worst = max(abs(a - b) for a, b in zip(mine, theirs))
    check(worst == 0.0, "load: ctypes vs C, max |diff| %.3g" % worst)


def ellipse_values(e):
    return list(e.centre) + [e.inclination_deg, e.version_deg, e.semi_ref, e.semi_perp]


@case
def shape_geometry(lib, t, real, ref):
    scores = (real * PST_SHAPE_MODES)(*PROBE_SCORES)
    g = t["pst_geometry"]()
    rc = lib.pst_shape_geometry(scores, 38.0, C.byref(g))
    check(rc == PST_OK, "pst_shape_geometry: %d" % rc)
    mine = ellipse_values(g.rim) + ellipse_values(g.femoral) + [g.wrap_diameter]
    theirs = [float(v) for v in ref["geometry"][0]]
    check(len(theirs) == len(mine), "probe geometry line: %d values" % len(theirs))
    worst = max(abs(a - b) for a, b in zip(mine, theirs))
    check(worst == 0.0, "shape geometry: ctypes vs C, max |diff| %.3g" % worst)
    nominal = t["pst_geometry"]()
    lib.pst_geometry_nominal(C.byref(nominal))
    check(ellipse_values(g.rim) != ellipse_values(nominal.rim), "non-zero scores move the rim")
    info = lib.pst_shape_table_info()
    check(bool(info) and info.contents.synthetic == 1, "pst_shape_table_info: synthetic table")


@case
def prediction(lib, t, real, ref):
    cap = nominal_capsule(lib, t)
    m = t["pst_laxity_metrics"]()
    check(lib.pst_laxity_metrics_eval(C.byref(cap), C.byref(m)) == PST_OK, "metrics_eval")
    scores = (real * PST_SHAPE_MODES)(*PROBE_SCORES)
    rows = {int(r[0]): r[1:] for r in ref.get("predict", [])}
    for set_ in (1, 8):
        p = t["pst_prediction"]()
        rc = lib.pst_predict(set_, m.angle_deg, scores, C.byref(p))
        check(rc == PST_OK, "pst_predict set %d: %d" % (set_, rc))
        if set_ not in rows:
            check(False, "probe printed no predict line for set %d" % set_)
            continue
        theirs = rows[set_]
        q = p.params
        reals = list(q.stiffness) + list(q.prestrain) + [q.twist_deg]
        ints = [q.convention, p.n_extrapolated, p.n_out_of_bounds] + list(p.extrapolated) + \
            list(p.out_of_bounds)
        check(len(theirs) == len(reals) + len(ints), "probe predict %d: %d values" % (set_, len(theirs)))
        worst = max(abs(a - float(b)) for a, b in zip(reals, theirs))
        check(worst == 0.0, "predict set %d: ctypes vs C, max |diff| %.3g" % (set_, worst))
        check(ints == [int(v) for v in theirs[len(reals):]], "predict set %d: flags and counts" % set_)
    # an invalid set is refused and leaves the output untouched
    p = t["pst_prediction"]()
    p.n_extrapolated = 77
    check(lib.pst_predict(0, m.angle_deg, scores, C.byref(p)) == PST_E_RANGE and p.n_extrapolated == 77,
          "pst_predict set 0: PST_E_RANGE, output untouched")


ZERO_SCORES = (0.0, 0.0, 0.0, 0.0)  # the probe's zero_scores: the predicted capsule's shape


def manoeuvre_values(r):
    reals = [r.capsule_limit_deg, r.impingement_deg, r.margin_deg, r.torque_at_impingement_Nm] + \
        list(r.torques_at_impingement_Nm) + list(r.sector_forces_N) + [r.torque_at_profile_end_Nm]
    ints = [r.capsule_status, r.impingement_status, r.margin_kind, r.feature]
    return reals, ints


@case
def envelope(lib, t, real, ref):
    """The dislocation-envelope check from Python: pst_implant_nominal,
    pst_implant_capsule, both manoeuvres, on the nominal capsule and on the
    capsule predicted (set 1, scores 0) from its metrics; the probe's
    "envelope nominal|predicted M ..." lines, exactly."""
    nominal = nominal_capsule(lib, t)
    m = t["pst_laxity_metrics"]()
    check(lib.pst_laxity_metrics_eval(C.byref(nominal), C.byref(m)) == PST_OK, "metrics_eval")
    p = t["pst_prediction"]()
    scores = (real * PST_SHAPE_MODES)(*ZERO_SCORES)
    check(lib.pst_predict(1, m.angle_deg, scores, C.byref(p)) == PST_OK, "pst_predict set 1, scores 0")
    g = t["pst_geometry"]()
    lib.pst_geometry_nominal(C.byref(g))
    predicted = t["pst_capsule"]()
    rc = lib.pst_capsule_init(C.byref(predicted), C.byref(p.params), C.byref(g), PST_SIDE_RIGHT)
    check(rc == PST_OK, "pst_capsule_init (predicted params): %d" % rc)
    implant = t["pst_implant"]()
    lib.pst_implant_nominal(C.byref(implant))
    check(lib.pst_implant_check(C.byref(implant)) == PST_OK, "pst_implant_check(nominal)")
    check(implant.liner == PST_LINER_DUAL_MOBILITY, "pst_implant_nominal: dual mobility")
    rows = {(r[0], int(r[1])): r[2:] for r in ref.get("envelope", [])}
    margins = {}
    for name, cal in (("nominal", nominal), ("predicted", predicted)):
        on_implant = t["pst_capsule"]()
        rc = lib.pst_implant_capsule(C.byref(cal), C.byref(implant), C.byref(on_implant))
        check(rc == PST_OK, "pst_implant_capsule (%s): %d" % (name, rc))
        for which in (PST_MANOEUVRE_ANTERIOR, PST_MANOEUVRE_POSTERIOR):
            r = t["pst_manoeuvre_result"]()
            rc = lib.pst_manoeuvre_eval(C.byref(on_implant), C.byref(implant), which, C.byref(r))
            check(rc == PST_OK, "pst_manoeuvre_eval (%s, %d): %d" % (name, which, rc))
            if (name, which) not in rows:
                check(False, "probe printed no envelope line for %s %d" % (name, which))
                continue
            theirs = rows[(name, which)]
            reals, ints = manoeuvre_values(r)
            check(len(theirs) == len(reals) + len(ints),
                  "probe envelope %s %d: %d values" % (name, which, len(theirs)))
            worst = max(abs(a - float(b)) for a, b in zip(reals, theirs))
            check(worst == 0.0, "envelope %s %d: ctypes vs C, max |diff| %.3g" % (name, which, worst))
            check(ints == [int(v) for v in theirs[len(reals):]],
                  "envelope %s %d: statuses, margin kind, feature" % (name, which))
            margins[(name, which)] = r.margin_deg
    check(len(margins) == 4 and margins[("nominal", 1)] != margins[("predicted", 1)],
          "the predicted capsule's envelope differs from the nominal one")
    # an invalid manoeuvre is refused and leaves the output untouched
    on_implant = t["pst_capsule"]()
    check(lib.pst_implant_capsule(C.byref(nominal), C.byref(implant), C.byref(on_implant)) == PST_OK,
          "pst_implant_capsule")
    r = t["pst_manoeuvre_result"]()
    r.feature = 77
    check(lib.pst_manoeuvre_eval(C.byref(on_implant), C.byref(implant), 2, C.byref(r)) == PST_E_ARG
          and r.feature == 77, "pst_manoeuvre_eval manoeuvre 2: PST_E_ARG, output untouched")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    lib, t, real = load(sys.argv[1])
    ref = probe_output(sys.argv[2])
    for fn in CASES:
        fn(lib, t, real, ref)
    name = "float" if real is C.c_float else "double"
    print("test_ctypes (%s): %d passed, %d failed" % (name, passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
