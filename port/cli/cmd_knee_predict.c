/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_knee_predict.c - `pst knee predict`: the anchor knee's ligaments
 * predicted instantly from a measured knee-laxity file by the stepwise tables
 * (pst_knee_predict.h), with the re-simulation self-check. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cmd_knee.h"
#include "knee_measured.h"
#include "pst.h"

static kmsr_data measured;
static pst_knee_laxity laxity;
static pst_knee_prediction pred;
static pst_knee_prediction_check check;
static pst_knee_predict_work work;

static const char *const structure_name[PST_KNEE_STRUCTURES] = {
    "ALS", "LCL", "PFL", "MCL-superficial", "MCL-deep", "POL", "PCL-AL", "PCL-PM", "PCAP", "other"};

void knee_predict_usage(FILE *out)
{
    fputs("  knee predict --measured FILE [--set N] [--format text|json]: the anchor\n"
          "              knee's ligaments (stiffness multiplier and pre-strain shift per\n"
          "              structure) predicted instantly from measured laxity by the stepwise\n"
          "              tables, then re-simulated as a self-check (VV and AP RMSE against the\n"
          "              file; UNRELIABLE: calibrate instead). FILE as knee calibrate; the\n"
          "              rows read: PCL intact, VV at 0/30/60/90 deg and -5..5 N*m, AP at\n"
          "              0/30/60 deg and -50..50 N (the protocol of knee laxity); other rows\n"
          "              are skipped. --set: the protocol subset (1 VV 0/30/60/90 + AP\n"
          "              0/30/60, 2 VV 0/30/60 + AP 0/30/60, 3 VV 0/30/60/90, 4 VV 0/30/60,\n"
          "              5 VV 0/90 + AP 30, 6 VV 0 + AP 0); default the richest the file has.\n", out);
}

/* Row i of the file into the laxity grid: 1 placed, 0 skipped, -1 duplicate. */
static int place_row(const pst_knee_observation *o)
{
    int vv = o->protocol == PST_KNEE_PROTOCOL_VV, nf = vv ? PST_KNEE_VV_FLEXIONS : PST_KNEE_AP_FLEXIONS;
    double f = (double)o->flexion_deg / 30.0, l = (double)o->load / (vv ? 1.0 : 10.0);
    int fi = (int)floor(f + 0.5), li = (int)floor(l + 0.5) + 5, r;
    if (o->pcl_resected || f != (double)fi || l != floor(l + 0.5) || fi < 0 || fi >= nf || li < 0 ||
        li >= PST_KNEE_LAXITY_STEPS)
        return 0;
    r = vv ? fi : PST_KNEE_VV_FLEXIONS + fi;
    if (laxity.ok[r][li]) return -1;
    laxity.ok[r][li] = 1;
    if (vv) laxity.vv_deg[fi][li] = o->response;
    else laxity.ap_mm[fi][li] = o->response;
    return 1;
}

static void print_text(FILE *out, const char *path, unsigned skipped)
{
    int s;
    fprintf(out, "knee predict: %s, set %d (%s knee, anchor geometry and implant; %u rows skipped)\n", path,
            pred.set, measured.side == (int)PST_SIDE_LEFT ? "left" : "right", skipped);
    fprintf(out, "\nstructure          stiffness x   pre-strain shift\n");
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        if (!pred.predicted[s]) continue;
        fprintf(out, "%-18s %6.3f%-13s %+8.4f%s\n", structure_name[s], exp((double)pred.log_stiffness[s]),
                pred.out_of_bounds[s] ? " OUT OF BOX" : "", (double)pred.prestrain[s],
                pred.out_of_bounds[PST_KNEE_STRUCTURES + s] ? " OUT OF BOX" : "");
    }
    fprintf(out, "\ninputs outside the training range: %d\n", pred.n_extrapolated);
    if (!check.buildable) {
        fputs("self-check: the predicted knee cannot be built: UNRELIABLE (calibrate instead)\n", out);
        return;
    }
    fprintf(out, "self-check (re-simulated - measured over the set's curves): VV RMSE %.3f deg (%d values), ",
            (double)check.vv_rmse_deg, check.n_vv);
    if (check.n_ap > 0) fprintf(out, "AP RMSE %.3f mm (%d values), ", (double)check.ap_rmse_mm, check.n_ap);
    else fputs("no AP curve in the set, ", out);
    fprintf(out, "%d unreached%s\n", check.n_unreached, check.unreliable ? ": UNRELIABLE (calibrate instead)" : "");
}

static void print_json(FILE *out, const char *path, unsigned skipped)
{
    int s, first = 1;
    fputs("{\"measured\":", out);
    cli_json_string(out, path);
    fprintf(out, ",\"set\":%d,\"side\":\"%s\",\"skipped_rows\":%u,\"structures\":[", pred.set,
            measured.side == (int)PST_SIDE_LEFT ? "left" : "right", skipped);
    for (s = 0; s < PST_KNEE_STRUCTURES; s++) {
        if (!pred.predicted[s]) continue;
        fprintf(out, "%s{\"name\":\"%s\",\"log_stiffness\":%.6g,\"prestrain_shift\":%.6g,\"out_of_box\":[%s,%s]}",
                first ? "" : ",", structure_name[s], (double)pred.log_stiffness[s], (double)pred.prestrain[s],
                pred.out_of_bounds[s] ? "true" : "false",
                pred.out_of_bounds[PST_KNEE_STRUCTURES + s] ? "true" : "false");
        first = 0;
    }
    fprintf(out, "],\"extrapolated\":%d,\"check\":{\"buildable\":%s,\"vv_rmse_deg\":%.6g,\"vv_values\":%d,"
                 "\"ap_rmse_mm\":%.6g,\"ap_values\":%d,\"unreached\":%d,\"unreliable\":%s}}\n",
            pred.n_extrapolated, check.buildable ? "true" : "false", (double)check.vv_rmse_deg, check.n_vv,
            (double)check.ap_rmse_mm, check.n_ap, check.n_unreached, check.unreliable ? "true" : "false");
}

/* The file's rows into the laxity grid; -1 after a message. */
static int read_grid(const char *path, unsigned *skipped)
{
    unsigned i;
    memset(&laxity, 0, sizeof laxity);
    *skipped = 0;
    for (i = 0; i < measured.n; i++) {
        int r = place_row(&measured.row[i]);
        if (r < 0) {
            cli_error("%s:%lu: knee predict: a second row for the same test, flexion and load", path,
                      measured.line[i]);
            return -1;
        }
        *skipped += r == 0;
    }
    return 0;
}

int knee_predict(int argc, char **argv)
{
    static const char *const names[] = {"measured", "format", "set"};
    const char *v[3];
    unsigned skipped;
    uint64_t set = 0;
    int json = 0, s, rc = cli_parse_options("knee predict", argc, argv, names, 3, 7u, v, knee_predict_usage);
    if (rc >= 0) return rc;
    if (v[0] == NULL) {
        cli_error("knee predict: --measured FILE is required");
        return CLI_EXIT_USAGE;
    }
    if (cli_parse_text_json("knee predict", v[1], &json) != 0) return CLI_EXIT_USAGE;
    if (v[2] != NULL && (cli_parse_uint(v[2], PST_KNEE_PREDICT_SETS, &set) != 0 || set == 0)) {
        cli_error("knee predict: --set must be 1..%d", PST_KNEE_PREDICT_SETS);
        return CLI_EXIT_USAGE;
    }
    if (kmsr_read_file(v[0], &measured) != 0 || read_grid(v[0], &skipped) != 0) return CLI_EXIT_DATA;
    s = (int)set;
    if (s == 0 && pst_knee_predict_choose(&laxity, &s) != PST_OK) {
        cli_error("%s: knee predict: the file has no protocol subset complete (pst knee predict --help)", v[0]);
        return CLI_EXIT_DATA;
    }
    if ((rc = pst_knee_predict(s, &laxity, &pred)) == PST_OK)
        rc = pst_knee_predict_check(&laxity, &pred, measured.side == (int)PST_SIDE_LEFT ? -1 : 1, &work, &check);
    if (rc != PST_OK) {
        cli_error("%s: knee predict (set %d): %s", v[0], s, pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if (json) print_json(stdout, v[0], skipped);
    else print_text(stdout, v[0], skipped);
    return CLI_EXIT_OK;
}
