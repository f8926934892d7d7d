/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_knee_diagnose.c - `pst knee simulate`: a measured-knee file of the
 * anchor knee with hidden effects (pst_knee_effects.h, and a VV registration
 * offset outside the model) and seeded noise; `pst knee diagnose`: the base
 * model's fit, each extension, chi2 against the noise and the open-world
 * verdict (pst_knee_diagnose.h). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cmd_knee.h"
#include "knee_measured.h"
#include "knee_protocol.h"
#include "pst.h"
#include "rng.h"

static kmsr_data measured;
static pst_knee knee;
static pst_knee_bundle bundles[PST_KNEE_ANCHOR_BUNDLES];
static pst_knee_calib_work cwork;
static pst_knee_diag_work dwork;
static pst_knee_diag_result diag;
static pst_knee_observation rows[PST_KNEE_CALIB_MAX_OBS];
static pst_real resp[PST_KNEE_CALIB_MAX_OBS];


void knee_diagnose_usage(FILE *out)
{
    fputs("  knee simulate [--slope DEG] [--joint-line MM] [--pcl-flexion X] [--vv-offset DEG]\n"
          "              [--noise-vv DEG] [--noise-ap MM] [--seed N] [--side right|left]:\n"
          "              a pst-knee-measured v1 file of the anchor knee with hidden effects:\n"
          "              the insert's posterior slope off by DEG, the femoral component\n"
          "              MM superior (joint line), the PCL's pre-strain changing by X per\n"
          "              90 deg of flexion, and a VV registration offset DEG added to\n"
          "              every VV row (|DEG| <= 5); Gaussian noise of the\n"
          "              given SDs (seeded, default seed 1; stated in the file's header).\n"
          "              Rows: VV -5..5 N*m at 0/30/60/90 deg, AP -50..50 N at 0/30/60 deg\n"
          "              (PCL intact) and at 0 deg (PCL resected): 88 rows.\n"
          "  knee diagnose --measured FILE [--format text|json]: what the base knee model\n"
          "              gets wrong: the baseline calibration, each extension (slope,\n"
          "              joint_line, pcl_flexion, vv_offset) fitted beside it, chi2 and p\n"
          "              against the file's noise, BIC and held-out prediction; verdict\n"
          "              adequate, cause (the extension fits within the noise, earns its\n"
          "              parameter and both tests agree on it) or\n"
          "              unexplained (the residual per test x PCL x flexion and the closest\n"
          "              candidate).\n", out);
}

/* ------------------------------------------------------------ simulate ---- */

static int number_option(const char *name, const char *s, double lo, double hi, double *out)
{
    if (s == NULL) return 0;
    if (cli_parse_double(s, out) != CLI_NUM_OK || !(*out >= lo && *out <= hi)) {
        cli_error("knee simulate: --%s must be a number in [%g, %g], not \"%.*s%s\"", name, lo, hi, CLI_CLIP(s));
        return -1;
    }
    return 0;
}

static void write_file(FILE *out, int side, const pst_knee_effects *fx, double nvv, double nap,
                       unsigned long long seed, unsigned n)
{
    unsigned i;
    fprintf(out, "# pst-knee-measured v1\n"
                 "# made by pst knee simulate: the anchor knee with hidden effects slope %g deg, joint_line %g mm,\n"
                 "# pcl_flexion %g, vv_offset %g deg; noise %g deg / %g mm, seed %llu\n",
            (double)fx->slope_deg, (double)fx->joint_line_mm, (double)fx->pcl_flexion, (double)fx->vv_offset_deg, nvv, nap,
            seed);
    fprintf(out, "# side=%s\n", side == (int)PST_SIDE_LEFT ? "left" : "right");
    if (nvv > 0.0) fprintf(out, "# noise_vv_deg=%g\n", nvv);
    if (nap > 0.0) fprintf(out, "# noise_ap_mm=%g\n", nap);
    fputs("test,flexion_deg,load,response,pcl\n", out);
    for (i = 0; i < n; i++)
        fprintf(out, "%s,%g,%g,%.10g,%s\n", rows[i].protocol == PST_KNEE_PROTOCOL_VV ? "vv" : "ap",
                (double)rows[i].flexion_deg, (double)rows[i].load, (double)resp[i],
                rows[i].pcl_resected ? "resected" : "intact");
}

int knee_simulate(int argc, char **argv)
{
    static const char *const names[] = {"slope", "joint-line", "pcl-flexion", "vv-offset", "noise-vv", "noise-ap",
                                        "seed", "side"};
    const char *v[8];
    double x[6] = {0, 0, 0, 0, 0, 0};
    uint64_t seed = 1;
    pst_side side = PST_SIDE_RIGHT;
    pst_knee_effects fx;
    rng_lcg rng;
    unsigned i, n, bad = 0;
    int rc = cli_parse_options("knee simulate", argc, argv, names, 8, 0xffu, v, knee_diagnose_usage);
    if (rc >= 0) return rc;
    if (number_option(names[0], v[0], -(double)PST_KNEE_EFFECT_SLOPE_MAX, (double)PST_KNEE_EFFECT_SLOPE_MAX, &x[0]) ||
        number_option(names[1], v[1], -(double)PST_KNEE_EFFECT_JOINT_LINE_MAX, (double)PST_KNEE_EFFECT_JOINT_LINE_MAX,
                      &x[1]) ||
        number_option(names[2], v[2], -(double)PST_KNEE_EFFECT_PCL_FLEXION_MAX,
                      (double)PST_KNEE_EFFECT_PCL_FLEXION_MAX, &x[2]) ||
        number_option(names[3], v[3], -(double)PST_KNEE_EFFECT_VV_OFFSET_MAX, (double)PST_KNEE_EFFECT_VV_OFFSET_MAX,
                      &x[3]) ||
        number_option(names[4], v[4], 0.0, (double)PST_KNEE_CALIB_NOISE_MAX, &x[4]) ||
        number_option(names[5], v[5], 0.0, (double)PST_KNEE_CALIB_NOISE_MAX, &x[5]))
        return CLI_EXIT_USAGE;
    if ((x[4] > 0.0 && x[4] < (double)PST_KNEE_CALIB_NOISE_FLOOR) ||
        (x[5] > 0.0 && x[5] < (double)PST_KNEE_CALIB_NOISE_FLOOR)) {
        cli_error("knee simulate: a noise SD must be 0 or at least %g", (double)PST_KNEE_CALIB_NOISE_FLOOR);
        return CLI_EXIT_USAGE;
    }
    if (v[6] != NULL && cli_parse_uint(v[6], UINT64_MAX, &seed) != 0) {
        cli_error("knee simulate: --seed must be a non-negative integer, not \"%.*s%s\"", CLI_CLIP(v[6]));
        return CLI_EXIT_USAGE;
    }
    if (v[7] != NULL && cli_parse_side(v[7], &side) != 0) {
        cli_error("knee simulate: --side must be right or left, not \"%.*s%s\"", CLI_CLIP(v[7]));
        return CLI_EXIT_USAGE;
    }
    fx.slope_deg = (pst_real)x[0];
    fx.joint_line_mm = (pst_real)x[1];
    fx.pcl_flexion = (pst_real)x[2];
    fx.vv_offset_deg = (pst_real)x[3];
    n = kp_simulate_rows(rows);
    rc = knee_anchor_side((int)side, &knee, bundles);
    if (rc == PST_OK)
        rc = pst_knee_calib_simulate_fx(bundles, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, knee.side, &fx, rows, n,
                                        &cwork, resp, &bad);
    if (rc != PST_OK) {
        cli_error("knee simulate: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    rng_lcg_seed(&rng, seed);
    for (i = 0; i < n; i++) { /* fixed draw order: one normal per row */
        int vv = rows[i].protocol == PST_KNEE_PROTOCOL_VV;
        double z = rng_lcg_normal(&rng);
        resp[i] = (pst_real)((double)resp[i] + (vv ? x[4] : x[5]) * z);
    }
    write_file(stdout, (int)side, &fx, x[4], x[5], (unsigned long long)seed, n);
    return CLI_EXIT_OK;
}

/* ------------------------------------------------------------ diagnose ---- */

static const char *const verdict_name[3] = {"adequate", "cause", "unexplained"};

static const char *effect_or_null(int e)
{
    return e == PST_KNEE_EFFECT_NONE ? NULL : pst_knee_effect_name(e);
}

static const char *sense_name(int s)
{
    return s > 0 ? "model too stiff" : (s < 0 ? "model too lax" : "stiffness within the noise");
}

static void print_verdict(FILE *out)
{
    const char *closest = effect_or_null(diag.closest);
    if (diag.verdict == PST_KNEE_DIAG_CAUSE)
        fprintf(out, "verdict: cause: %s %+.4g +- %.2g %s (extended chi2 %.1f, p %.3g)\n",
                pst_knee_effect_name(diag.cause), (double)diag.effect_value, (double)diag.effect_std_error,
                pst_knee_effect_unit(diag.cause), (double)diag.extended_chi2, (double)diag.extended_p);
    else if (diag.verdict == PST_KNEE_DIAG_ADEQUATE)
        fprintf(out, "verdict: adequate: the base model fits within the noise (chi2 %.1f on %g dof, p %.3g)\n",
                (double)diag.baseline_chi2, (double)diag.baseline_dof, (double)diag.baseline_p);
    else
        fprintf(out, "verdict: unexplained: no model reaches the noise (baseline chi2 %.1f on %g dof, p %.3g);\n"
                     "  closest candidate: %s (chi2 %.1f)\n",
                (double)diag.baseline_chi2, (double)diag.baseline_dof, (double)diag.baseline_p,
                closest != NULL ? closest : "none",
                closest != NULL ? (double)diag.candidate[diag.closest - 1].chi2 : 0.0);
}

static void print_text(FILE *out, const char *path)
{
    int c, k;
    fprintf(out, "knee diagnose: %s, %u rows (%s knee, anchor geometry and implant), noise %g deg / %g mm (%s)\n",
            path, measured.n, measured.side == (int)PST_SIDE_LEFT ? "left" : "right", (double)diag.noise_vv_deg,
            (double)diag.noise_ap_mm, diag.noise_source == PST_KNEE_DIAG_NOISE_GIVEN ? "given" : "assumed");
    print_verdict(out);
    fprintf(out, "\nmodel        params    chi2   dof          p      BIC  held-out (RMS / noise)  value (+- SE)\n");
    fprintf(out, "baseline     %6d %7.1f %5.0f %10.3g %8.1f  %.3f\n", diag.n_params, (double)diag.baseline_chi2,
            (double)diag.baseline_dof, (double)diag.baseline_p, (double)diag.baseline_criterion,
            (double)diag.baseline_heldout);
    for (c = 0; c < PST_KNEE_DIAG_CANDIDATES; c++) {
        const pst_knee_diag_candidate *cd = &diag.candidate[c];
        if (cd->status != PST_OK) {
            fprintf(out, "%-12s failed: %s\n", pst_knee_effect_name(cd->effect), pst_strerror(cd->status));
            continue;
        }
        char held[32];
        if (cd->heldout > 0) snprintf(held, sizeof held, "%.3f", (double)cd->heldout);
        else snprintf(held, sizeof held, "(not predicted)");
        fprintf(out, "%-12s %6d %7.1f %5.0f %10.3g %8.1f  %-22s  %+.4g +- %.2g %s\n", pst_knee_effect_name(cd->effect),
                diag.n_params + 1, (double)cd->chi2, (double)cd->dof, (double)cd->p,
                (double)cd->criterion, held, (double)cd->value, (double)cd->std_error,
                pst_knee_effect_unit(cd->effect));
    }
    fprintf(out, "\nbaseline residual (measured - model) per test x PCL x flexion:\n");
    for (k = 0; k < diag.n_cells; k++)
        fprintf(out, "  %s %-8s %5g deg: %2d rows, chi2 %6.1f, mean %+.3f %s (z %+.1f), under load: %s%s\n",
                diag.cell_protocol[k] == PST_KNEE_PROTOCOL_VV ? "vv" : "ap", diag.cell_pcl[k] ? "resected" : "intact",
                (double)diag.cell_flexion_deg[k], diag.cell_n[k], (double)diag.cell_chi2[k], (double)diag.cell_mean[k],
                diag.cell_protocol[k] == PST_KNEE_PROTOCOL_VV ? "deg" : "mm", (double)diag.cell_z[k],
                sense_name(diag.cell_sense[k]), k == diag.worst_cell ? "  <- worst" : "");
}

static void json_name(FILE *out, const char *s)
{
    if (s == NULL) fputs("null", out);
    else cli_json_string(out, s);
}

static void print_json(FILE *out, const char *path)
{
    int c, k;
    fputs("{\"measured\":", out);
    cli_json_string(out, path);
    fprintf(out, ",\"rows\":%u,\"side\":\"%s\",\"noise\":{\"vv_deg\":%.6g,\"ap_mm\":%.6g,\"source\":\"%s\"},"
                 "\"verdict\":\"%s\",\"cause\":",
            measured.n, measured.side == (int)PST_SIDE_LEFT ? "left" : "right", (double)diag.noise_vv_deg,
            (double)diag.noise_ap_mm, diag.noise_source == PST_KNEE_DIAG_NOISE_GIVEN ? "given" : "assumed",
            verdict_name[diag.verdict]);
    json_name(out, effect_or_null(diag.cause));
    fprintf(out, ",\"effect_value\":%.6g,\"effect_se\":%.6g,\"closest\":", (double)diag.effect_value,
            (double)diag.effect_std_error);
    json_name(out, effect_or_null(diag.closest));
    fprintf(out, ",\"baseline\":{\"params\":%d,\"chi2\":%.6g,\"dof\":%g,\"p\":%.6g,\"bic\":%.6g,\"heldout\":%.6g},"
                 "\"candidates\":[",
            diag.n_params, (double)diag.baseline_chi2, (double)diag.baseline_dof, (double)diag.baseline_p,
            (double)diag.baseline_criterion, (double)diag.baseline_heldout);
    for (c = 0; c < PST_KNEE_DIAG_CANDIDATES; c++) {
        const pst_knee_diag_candidate *cd = &diag.candidate[c];
        fprintf(out, "%s{\"effect\":\"%s\",\"status\":\"%s\",\"value\":%.6g,\"se\":%.6g,\"chi2\":%.6g,\"dof\":%.6g,"
                     "\"p\":%.6g,\"bic\":%.6g,\"heldout\":%.6g}",
                c ? "," : "", pst_knee_effect_name(cd->effect), cd->status == PST_OK ? "ok" : pst_strerror(cd->status),
                (double)cd->value, (double)cd->std_error, (double)cd->chi2, (double)cd->dof, (double)cd->p,
                (double)cd->criterion, (double)cd->heldout);
    }
    fputs("],\"cells\":[", out);
    for (k = 0; k < diag.n_cells; k++)
        fprintf(out, "%s{\"test\":\"%s\",\"pcl\":\"%s\",\"flexion_deg\":%g,\"n\":%d,\"chi2\":%.6g,"
                     "\"mean\":%.6g,\"z\":%.6g,\"sense\":%d}",
                k ? "," : "", diag.cell_protocol[k] == PST_KNEE_PROTOCOL_VV ? "vv" : "ap",
                diag.cell_pcl[k] ? "resected" : "intact", (double)diag.cell_flexion_deg[k], diag.cell_n[k],
                (double)diag.cell_chi2[k], (double)diag.cell_mean[k], (double)diag.cell_z[k], diag.cell_sense[k]);
    fputs("]}\n", out);
}

int knee_diagnose(int argc, char **argv)
{
    static const char *const names[] = {"measured", "format"};
    const char *v[2];
    pst_knee_diag_options opt;
    unsigned bad = 0;
    int json = 0, rc = cli_parse_options("knee diagnose", argc, argv, names, 2, 3u, v, knee_diagnose_usage);
    if (rc >= 0) return rc;
    if ((rc = kmsr_load("knee diagnose", v[0], v[1], &measured, &knee, bundles, &json)) >= 0) return rc;
    opt.noise_vv_deg = (pst_real)measured.noise_vv_deg;
    opt.noise_ap_mm = (pst_real)measured.noise_ap_mm;
    rc = pst_knee_diagnose(bundles, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, knee.side, measured.row, measured.n, &opt,
                           &dwork, &diag, &bad);
    if (rc != PST_OK) {
        kmsr_fit_error("knee diagnose", v[0], &measured, bad, rc);
        return CLI_EXIT_DATA;
    }
    if (json) print_json(stdout, v[0]);
    else print_text(stdout, v[0]);
    return CLI_EXIT_OK;
}
