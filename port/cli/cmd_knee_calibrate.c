/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_knee_calibrate.c - `pst knee calibrate`: the anchor knee's ligaments
 * fitted to a measured knee-laxity file (pst_knee_calibrate.h), with standard
 * errors and what the protocol cannot see. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cmd_knee.h"
#include "knee_measured.h"
#include "pst.h"

static kmsr_data measured;
static pst_knee knee;
static pst_knee_bundle bundles[PST_KNEE_ANCHOR_BUNDLES];
static pst_knee_calib_work work;
static pst_knee_calib_result fit;
static int fit_offsets; /* --offsets fit */

static const char *const structure_name[PST_KNEE_STRUCTURES] = {
    "ALS", "LCL", "PFL", "MCL-superficial", "MCL-deep", "POL", "PCL-AL", "PCL-PM", "PCAP", "other"};
static const char *const step_what[PST_KNEE_CALIB_STEPS] = {
    "collaterals and corners on the VV rows", "posterior capsule on the PCL-resected AP rows",
    "PCL bundles on the PCL-intact AP rows"};

void knee_calibrate_usage(FILE *out)
{
    fputs("  knee calibrate --measured FILE [--format text|json] [--offsets none|fit]: fit the anchor knee's\n"
          "              ligaments (stiffness multiplier and pre-strain shift per structure)\n"
          "              to measured laxity in Chapter 6's three steps: collaterals on VV,\n"
          "              posterior capsule on PCL-resected AP, PCL on PCL-intact AP rows.\n"
          "              FILE: pst-knee-measured v1 (# side= / # noise_vv_deg= /\n"
          "              # noise_ap_mm= header lines, then test,flexion_deg,load,response,pcl\n"
          "              rows), or pst knee laxity output; - is stdin. Reports each fit with\n"
          "              standard errors, the parameters the rows do not determine and those\n"
          "              on a bound of the box, and the next measurement: the protocol curve\n"
          "              that most informs the least-determined parameter it can inform.\n"
          "              --offsets fit: each structure's femoral attachment offset too (mm,\n"
          "              at most 5 mm long; prior SD 1.41 mm per component), reported with its\n"
          "              standard errors; the laxity protocol leaves most of them undetermined.\n", out);
}

static const char *noise_name(int source)
{
    static const char *const n[4] = {"given", "estimated", "floored", "assumed"};
    return source >= 0 && source < 4 ? n[source] : "?";
}

static const char *parameter_name(int k)
{
    static const char *const n[PST_KNEE_CALIB_STRUCT_PARAMS] = {"log stiffness", "pre-strain shift", "femoral offset x",
                                                                "femoral offset y", "femoral offset z"};
    return k >= 0 && k < PST_KNEE_CALIB_STRUCT_PARAMS ? n[k] : "?";
}

static void print_next(FILE *out)
{
    const pst_knee_calib_next *nx = &fit.next;
    if (nx->structure < 0) {
        fprintf(out, "\nnext measurement: no curve of the protocol informs any fitted parameter by %.0f%%\n",
                100.0 * (double)PST_KNEE_CALIB_NEXT_GAIN);
        return;
    }
    fprintf(out, "\nnext measurement: the %s curve at %g deg flexion%s (%s, each way)\n"
                 "  would shrink the SE of %s's %s from %.4f to %.4f (linearised);\n"
                 "  %d fitted parameter(s) no protocol curve informs\n",
            nx->protocol == PST_KNEE_PROTOCOL_VV ? "VV" : "AP", (double)nx->flexion_deg,
            nx->pcl_resected ? ", PCL resected" : "",
            nx->protocol == PST_KNEE_PROTOCOL_VV ? "1..5 N*m" : "10..50 N", structure_name[nx->structure],
            parameter_name(nx->parameter), (double)nx->se_before, (double)nx->se_after,
            nx->uninformable);
}

static void print_text(FILE *out, const char *path)
{
    int k, s;
    fprintf(out, "knee calibrate: %s, %u rows (%s knee, anchor geometry and implant)\n", path, measured.n,
            measured.side == (int)PST_SIDE_LEFT ? "left" : "right");
    for (k = 0; k < PST_KNEE_CALIB_STEPS; k++) {
        const pst_knee_calib_step *st = &fit.step[k];
        const char *u = k == 0 ? "deg" : "mm";
        if (st->n_obs == 0) {
            fprintf(out, "step %d (%s): no rows: its structures stay nominal\n", k + 1, step_what[k]);
            continue;
        }
        fprintf(out, "step %d (%s): %d rows, %d parameters, rmse %.3f -> %.3f %s, noise %.3f %s (%s)%s\n",
                k + 1, step_what[k], st->n_obs, st->n_params, (double)st->start_rmse, (double)st->rmse, u,
                (double)st->noise, u, noise_name(st->noise_source), st->converged ? "" : ", NOT converged");
    }
    fprintf(out, "\nstructure          step  stiffness x (95%% range)      pre-strain shift (+- 1.96 SE)\n");
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        double lk = (double)fit.log_stiffness[s], se = (double)fit.se_log_stiffness[s];
        if (!fit.fitted[s]) continue;
        fprintf(out, "%-18s %4d  %5.2f (%4.2f..%5.2f)%-14s %+7.4f +- %.4f%s\n", structure_name[s], fit.fitted[s],
                exp(lk), exp(lk - 1.96 * se), exp(lk + 1.96 * se),
                fit.at_bound[s][0] ? " AT BOUND" : fit.determined[s][0] ? "" : " undetermined",
                (double)fit.prestrain[s], 1.96 * (double)fit.se_prestrain[s],
                fit.at_bound[s][1] ? " AT BOUND" : fit.determined[s][1] ? "" : " undetermined");
    }
    if (fit_offsets) fprintf(out, "\nstructure          femoral attachment offset x, y, z mm (+- 1.96 SE)\n");
    for (s = 0; fit_offsets && s < PST_KNEE_STRUCTURES; s++) {
        if (!fit.fitted[s]) continue;
        fprintf(out, "%-18s", structure_name[s]);
        for (k = 0; k < 3; k++)
            fprintf(out, " %+6.2f +- %4.2f%s", (double)fit.offset[s][k], 1.96 * (double)fit.se_offset[s][k],
                    fit.at_bound[s][2 + k] ? " AT BOUND" : fit.determined[s][2 + k] ? "" : " undetermined");
        fputc('\n', out);
    }
    fputs("\nundetermined: the rows pin it no better than its prior (stiffness x/ 1.65, shift +- 0.05);\n"
          "such structures can trade against each other while the laxity still matches.\n", out);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++)
        if (!fit.fitted[s] && s != PST_KNEE_OTHER)
            fprintf(out, "not fitted: %s (%s)\n", structure_name[s],
                    s == PST_KNEE_ALS ? "no bundles in the knee" : "no rows for its step");
    if (measured.unreached > 0)
        fprintf(out, "skipped: %u unreached rows of the laxity file\n", measured.unreached);
    print_next(out);
}

static void print_json(FILE *out, const char *path)
{
    static const char *const json_parameter[PST_KNEE_CALIB_STRUCT_PARAMS] = {
        "log_stiffness", "prestrain_shift", "femoral_offset_x", "femoral_offset_y", "femoral_offset_z"};
    int k, s, first = 1;
    fputs("{\"measured\":", out);
    cli_json_string(out, path);
    fprintf(out, ",\"rows\":%u,\"side\":\"%s\",\"steps\":[", measured.n,
            measured.side == (int)PST_SIDE_LEFT ? "left" : "right");
    for (k = 0; k < PST_KNEE_CALIB_STEPS; k++) {
        const pst_knee_calib_step *st = &fit.step[k];
        fprintf(out, "%s{\"step\":%d,\"rows\":%d,\"params\":%d,\"start_rmse\":%.6g,\"rmse\":%.6g,"
                     "\"noise\":%.6g,\"noise_source\":\"%s\",\"iterations\":%d,\"converged\":%s}",
                k ? "," : "", k + 1, st->n_obs, st->n_params, (double)st->start_rmse, (double)st->rmse,
                (double)st->noise, noise_name(st->noise_source), st->iterations, st->converged ? "true" : "false");
    }
    fputs("],\"structures\":[", out);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        if (!fit.fitted[s]) continue;
        fprintf(out, "%s{\"name\":\"%s\",\"step\":%d,\"log_stiffness\":%.6g,\"log_stiffness_se\":%.6g,"
                     "\"prestrain_shift\":%.6g,\"prestrain_shift_se\":%.6g,\"determined\":[%s,%s],"
                     "\"at_bound\":[%s,%s]",
                first ? "" : ",", structure_name[s], fit.fitted[s], (double)fit.log_stiffness[s],
                (double)fit.se_log_stiffness[s], (double)fit.prestrain[s], (double)fit.se_prestrain[s],
                fit.determined[s][0] ? "true" : "false", fit.determined[s][1] ? "true" : "false",
                fit.at_bound[s][0] ? "true" : "false", fit.at_bound[s][1] ? "true" : "false");
        for (k = 0; fit_offsets && k < 3; k++) /* femoral_offset_mm, _se, _determined, _at_bound: x, y, z */
            fprintf(out, "%s%.6g", k ? "," : ",\"femoral_offset_mm\":[", (double)fit.offset[s][k]);
        for (k = 0; fit_offsets && k < 3; k++)
            fprintf(out, "%s%.6g", k ? "," : "],\"femoral_offset_se\":[", (double)fit.se_offset[s][k]);
        for (k = 0; fit_offsets && k < 3; k++)
            fprintf(out, "%s%s", k ? "," : "],\"femoral_offset_determined\":[", fit.determined[s][2 + k] ? "true" : "false");
        for (k = 0; fit_offsets && k < 3; k++)
            fprintf(out, "%s%s", k ? "," : "],\"femoral_offset_at_bound\":[", fit.at_bound[s][2 + k] ? "true" : "false");
        fputs(fit_offsets ? "]}" : "}", out);
        first = 0;
    }
    fprintf(out, "],\"skipped_unreached\":%u,\"next\":", measured.unreached);
    if (fit.next.structure < 0) {
        fprintf(out, "null}\n");
        return;
    }
    fprintf(out, "{\"test\":\"%s\",\"flexion_deg\":%g,\"pcl\":\"%s\",\"structure\":\"%s\",\"parameter\":\"%s\","
                 "\"se_before\":%.6g,\"se_after\":%.6g,\"uninformable\":%d}}\n",
            fit.next.protocol == PST_KNEE_PROTOCOL_VV ? "vv" : "ap", (double)fit.next.flexion_deg,
            fit.next.pcl_resected ? "resected" : "intact", structure_name[fit.next.structure],
            json_parameter[fit.next.parameter >= 0 && fit.next.parameter < PST_KNEE_CALIB_STRUCT_PARAMS ? fit.next.parameter : 0],
            (double)fit.next.se_before,
            (double)fit.next.se_after, fit.next.uninformable);
}

int knee_anchor_side(int side, pst_knee *k, pst_knee_bundle *b)
{
    unsigned i;
    int rc = pst_knee_anchor(k);
    if (rc == PST_OK && side == (int)PST_SIDE_LEFT) rc = pst_knee_mirror(k);
    for (i = 0; rc == PST_OK && i < PST_KNEE_ANCHOR_BUNDLES; i++) rc = pst_knee_anchor_bundle(i, &b[i]);
    if (rc == PST_OK && side == (int)PST_SIDE_LEFT)
        for (i = 0; i < PST_KNEE_ANCHOR_BUNDLES; i++) { /* the mirror image, as pst_knee_mirror */
            b[i].femur[2] = -b[i].femur[2];
            b[i].tibia[2] = -b[i].tibia[2];
        }
    return rc;
}

int knee_calibrate(int argc, char **argv)
{
    static const char *const names[] = {"measured", "format", "offsets"};
    const char *v[3];
    pst_knee_calib_options opt;
    unsigned bad = 0;
    int json = 0, rc = cli_parse_options("knee calibrate", argc, argv, names, 3, 7u, v, knee_calibrate_usage);
    if (rc >= 0) return rc;
    fit_offsets = v[2] != NULL && strcmp(v[2], "fit") == 0;
    if (v[2] != NULL && !fit_offsets && strcmp(v[2], "none") != 0) {
        fprintf(stderr, "pst: knee calibrate: --offsets: expected none or fit, got '%s'\n", v[2]);
        return CLI_EXIT_USAGE;
    }
    if ((rc = kmsr_load("knee calibrate", v[0], v[1], &measured, &knee, bundles, &json)) >= 0) return rc;
    memset(&opt, 0, sizeof opt);
    opt.noise_vv_deg = (pst_real)measured.noise_vv_deg;
    opt.noise_ap_mm = (pst_real)measured.noise_ap_mm;
    opt.offsets = fit_offsets;
    rc = pst_knee_calibrate(bundles, PST_KNEE_ANCHOR_BUNDLES, &knee.implant, knee.side, measured.row, measured.n,
                            &opt, &work, &fit, &bad);
    if (rc != PST_OK) {
        kmsr_fit_error("knee calibrate", v[0], &measured, bad, rc);
        return CLI_EXIT_DATA;
    }
    if (json) print_json(stdout, v[0]);
    else print_text(stdout, v[0]);
    return CLI_EXIT_OK;
}
