/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_calibrate.c - `pst calibrate --measured FILE [--twist] [--noise DEG]
 * [--format text|json]`: calibration of the capsule to measured laxity with
 * its uncertainty and the advised next measurement (pst_calibrate.h). */
#include "cmd_calibrate.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "measured.h"
#include "output.h"
#include "params.h"
#include "pst.h"
#include "seed.h"

static msr_data measured;            /* 40 KB: static, not on the stack */
static pst_calibrate_work work;
static pst_calibrate_result result;

/*
 * THE START OF THE FIT: the Chapter-4 regression (pst_predict) with the first
 * training set whose metrics the measured rows contain (seed.h), else the
 * nominal params (Table 4.2 means, nominal twist). seed_set records which.
 */
static int seed_set;
static int calib_seed(const msr_data *m, const pst_observation *o, pst_capsule_params *start)
{
    pst_real pcs[PST_SHAPE_MODES];
    int k;
    for (k = 0; k < PST_SHAPE_MODES; k++) pcs[k] = (pst_real)m->pcs[k];
    cli_regression_seed(o, m->n, pcs, start, &seed_set);
    return 0;
}
static const char *seed_name(void)
{
    static char buf[64];
    if (seed_set == 0) return "nominal params (Table 4.2 means)";
    snprintf(buf, sizeof buf, "regression, training set %d", seed_set);
    return buf;
}

/*
 * The geometry: the shape model's (pst_shape_geometry) for the file's pcs, or
 * the nominal specimen when there are none (all zero), with the measured head
 * diameter.
 */
static const char *noise_text(int source)
{
    switch (source) {
    case PST_CALIB_NOISE_GIVEN: return "given (--noise or the file's noise_deg)";
    case PST_CALIB_NOISE_ESTIMATED: return "estimated from the residuals";
    case PST_CALIB_NOISE_FLOORED: return "residuals smaller: floored at the measurement resolution";
    default: return "assumed: too few measurements to estimate it";
    }
}

static const char *noise_key(int source)
{
    switch (source) {
    case PST_CALIB_NOISE_GIVEN: return "given";
    case PST_CALIB_NOISE_ESTIMATED: return "estimated";
    case PST_CALIB_NOISE_FLOORED: return "floored";
    default: return "assumed";
    }
}

static double param_of(const pst_capsule_params *p, int j)
{
    return j < 6 ? (double)p->stiffness[j]
                 : (j < 12 ? (double)p->prestrain[j - 6] : (double)p->twist_deg);
}

/* The key of parameter j in reports and params files (the twist: twist_deg). */
static const char *key_of(int j) { return j == 12 ? "twist_deg" : pst_calib_param_name(j); }

/* -1 / +1 when fitted parameter j ends on the lower / upper bound of the fit's
 * box (within 1e-6 of its scale), else 0. */
static int at_bound(const pst_calibrate_result *r, int j)
{
    double v = param_of(&r->params, j), lo, hi, tol;
    if (r->determined[j] == PST_CALIB_FIXED) return 0;
    if (j < 6) {
        lo = (double)PST_CALIB_K_MIN;
        hi = (double)PST_CALIB_K_MAX;
        tol = 1e-6 * (double)PST_CALIB_SCALE_K;
    } else if (j < 12) {
        lo = (double)PST_CALIB_P_MIN;
        hi = (double)PST_CALIB_P_MAX;
        tol = 1e-6 * (double)PST_CALIB_SCALE_P;
    } else {
        lo = -(double)PST_CALIB_TWIST_MAX;
        hi = (double)PST_CALIB_TWIST_MAX;
        tol = 1e-6 * (double)PST_CALIB_SCALE_TWIST;
    }
    if ((double)(pst_real)(lo + tol) >= v) return -1;
    if ((double)(pst_real)(hi - tol) <= v) return 1;
    return 0;
}

static int count_at_bound(const pst_calibrate_result *r)
{
    int j, n = 0;
    for (j = 0; j < PST_CALIB_PARAMS; j++) n += at_bound(r, j) != 0;
    return n;
}

static const char *unit_of(int j) { return j < 6 ? "N/mm" : (j < 12 ? "" : "deg"); }

static void print_json(FILE *out, const char *path, const pst_calibrate_result *r)
{
    char buf[OUT_REAL_CHARS];
    int j, k, first;
    fprintf(out, "{\"measured\":");
    cli_json_string(out, path);
    fprintf(out, ",\"n_measurements\":%d,\"n_params\":%d,\"params\":{", r->n_obs, r->n_params);
    for (j = 0; j < PST_CALIB_PARAMS; j++) {
        out_shortest(buf, (pst_real)param_of(&r->params, j));
        fprintf(out, "%s\"%s\":%s", j ? "," : "", key_of(j), buf);
    }
    fprintf(out, "},\"stderr\":{");
    for (j = 0, first = 1; j < PST_CALIB_PARAMS; j++) {
        if (r->determined[j] == PST_CALIB_FIXED) continue; /* the twist when held */
        fprintf(out, "%s\"%s\":%.6g", first ? "" : ",", key_of(j), (double)r->std_error[j]);
        first = 0;
    }
    fprintf(out, "},\"correlation\":{");
    for (j = 0, first = 1; j < PST_CALIB_PARAMS; j++) {
        int kf = 1;
        if (r->determined[j] == PST_CALIB_FIXED) continue;
        fprintf(out, "%s\"%s\":[", first ? "" : ",", key_of(j));
        first = 0;
        for (k = 0; k < PST_CALIB_PARAMS; k++) {
            if (r->determined[k] == PST_CALIB_FIXED) continue;
            fprintf(out, "%s%.4f", kf ? "" : ",", (double)r->correlation[j * PST_CALIB_PARAMS + k]);
            kf = 0;
        }
        fputc(']', out);
    }
    fprintf(out, "},\"start_rmse_deg\":%.6f,\"rmse_deg\":%.6f,\"iterations\":%d,\"evaluations\":%d,"
                 "\"converged\":%s,\"noise_deg\":%.6g,\"noise_source\":\"%s\",\"interval_factor\":%.6g,"
                 "\"rank\":%d,\"condition\":%.6g,\"undetermined\":[",
            (double)r->start_rmse_deg, (double)r->rmse_deg, r->iterations, r->evaluations,
            r->converged ? "true" : "false", (double)r->noise_deg, noise_key(r->noise_source),
            (double)r->interval_factor, r->rank, (double)r->condition);
    for (j = 0, first = 1; j < PST_CALIB_PARAMS; j++)
        if (r->determined[j] == PST_CALIB_UNDETERMINED) {
            fprintf(out, "%s\"%s\"", first ? "" : ",", key_of(j));
            first = 0;
        }
    fprintf(out, "],\"at_bound\":[");
    for (j = 0, first = 1; j < PST_CALIB_PARAMS; j++)
        if (at_bound(r, j) != 0) {
            fprintf(out, "%s{\"param\":\"%s\",\"bound\":\"%s\"}", first ? "" : ",", key_of(j),
                    at_bound(r, j) < 0 ? "lower" : "upper");
            first = 0;
        }
    if (r->effect > PST_EFFECT_TWIST)
        fprintf(out, "],\"effect\":{\"name\":\"%s\",\"value\":%.6g,\"stderr\":%.6g,\"unit\":\"%s\"}",
                pst_effect_name(r->effect), (double)r->effect_value, (double)r->effect_std_error,
                pst_effect_unit(r->effect));
    else
        fprintf(out, "],\"effect\":null");
    fprintf(out, ",\"next_measurement\":{\"kind\":\"%s\",\"dof\":\"%s\",\"flexion_deg\":%g,"
                 "\"torque_Nm\":%g,\"gain\":%.6f},\"metrics\":[",
            r->next.kind ? "curve" : "metric", pst_dof_name((pst_dof)r->next.dof),
            (double)r->next.flexion_deg, (double)r->next.torque_Nm, (double)r->next.gain);
    for (j = 0; j < PST_METRIC_COUNT; j++) {
        int ok = r->metric_status[j] == PST_OK;
        fprintf(out, "%s{\"dof\":\"%s\",\"flexion_deg\":%g,\"torque_Nm\":%g,", j ? "," : "",
                pst_dof_name((pst_dof)(j / 10)), (double)pst_metric_flexion_deg[(j / 2) % 5],
                (double)pst_metric_torque_Nm[j % 2]);
        if (ok)
            fprintf(out, "\"angle_deg\":%.4f,\"band_deg\":%.4f,\"status\":\"ok\"}",
                    (double)r->metric_deg[j], (double)r->metric_band_deg[j]);
        else
            fprintf(out, "\"angle_deg\":null,\"band_deg\":null,\"status\":\"%s\"}",
                    out_status_name(r->metric_status[j]));
    }
    fprintf(out, "]}\n");
}

static void print_text(FILE *out, const char *path, const msr_data *m, const pst_calibrate_result *r)
{
    int j, k, und = 0, shown = 0;
    fprintf(out, "pst calibrate: %s, %d measurements, %s hip, %d parameters%s\n", path, r->n_obs,
            cli_side_name((pst_side)m->side), r->n_params,
            r->determined[12] == PST_CALIB_FIXED ? " (twist held at the start's value)" : " (twist fitted)");
    if (r->effect > PST_EFFECT_TWIST)
        fprintf(out, "effect: %s fitted too (pst_effects.h): %.6g +- %.3g %s%s\n",
                pst_effect_name(r->effect), (double)r->effect_value, (double)r->effect_std_error,
                pst_effect_unit(r->effect),
                r->effect_determined == PST_CALIB_DETERMINED ? "" : " (UNDETERMINED)");
    fprintf(out, "start: %s, laxity RMSE %.3f deg\n", seed_name(), (double)r->start_rmse_deg);
    fprintf(out, "fit:   %d Levenberg-Marquardt iterations (%d evaluations, %s), RMSE %.3f deg\n",
            r->iterations, r->evaluations, r->converged ? "converged" : "iteration limit",
            (double)r->rmse_deg);
    fprintf(out, "noise: %.3f deg, %s; 95%% intervals = +- %.3f standard errors\n\n",
            (double)r->noise_deg, noise_text(r->noise_source), (double)r->interval_factor);
    fprintf(out, "param        value   std.error   95%% interval             status\n");
    for (j = 0; j < PST_CALIB_PARAMS; j++) {
        double v = param_of(&r->params, j), se = (double)r->std_error[j];
        double h = (double)r->interval_factor * se;
        if (r->determined[j] == PST_CALIB_FIXED) {
            fprintf(out, "%-6s %11.4f %-5s                                   held\n",
                    pst_calib_param_name(j), v, unit_of(j));
            continue;
        }
        if (r->determined[j] == PST_CALIB_DETERMINED)
            fprintf(out, "%-6s %11.4f %-5s %8.4f   [%9.4f, %9.4f]   determined%s\n",
                    pst_calib_param_name(j), v, unit_of(j), se, v - h, v + h,
                    at_bound(r, j) ? ", AT BOUND" : "");
        else /* the linear interval would leave the physical range: not printed */
            fprintf(out, "%-6s %11.4f %-5s %8.4f   (not pinned by these data)  UNDETERMINED%s\n",
                    pst_calib_param_name(j), v, unit_of(j), se, at_bound(r, j) ? ", AT BOUND" : "");
        und += r->determined[j] == PST_CALIB_UNDETERMINED;
    }
    fprintf(out, "\nWhat the data pins down: %d of %d independent parameter combinations are\n"
                 "known better than the population spread (Table 4.2 SD); condition number %.3g",
            r->rank, r->n_params, (double)r->condition);
    if ((double)r->condition >= 0.01 / (double)PST_REAL_EPS)
        fprintf(out, "\n(singular: some combination of parameters changes none of these measurements).\n");
    else
        fprintf(out, ".\n");
    if (und > 0) {
        fprintf(out, "Undetermined (standard error above the population SD, so these measurements\n"
                     "do not tell this hip's value apart from an average hip's):");
        for (j = 0; j < PST_CALIB_PARAMS; j++)
            if (r->determined[j] == PST_CALIB_UNDETERMINED) fprintf(out, " %s", pst_calib_param_name(j));
        fprintf(out, "\n");
    } else {
        fprintf(out, "Every fitted parameter is determined.\n");
    }
    if (count_at_bound(r) > 0) {
        fprintf(out, "AT BOUND (the fit stopped on the edge of the allowed box, so the data ask for\n"
                     "a value the model does not allow: check units and signs):");
        for (j = 0; j < PST_CALIB_PARAMS; j++)
            if (at_bound(r, j) != 0)
                fprintf(out, " %s (%s)", key_of(j), at_bound(r, j) < 0 ? "lower" : "upper");
        fprintf(out, "\n");
    }
    fprintf(out, "Strong correlations (|r| >= 0.9: the data fixes a combination, not each):");
    for (j = 0; j < PST_CALIB_PARAMS; j++)
        for (k = j + 1; k < PST_CALIB_PARAMS; k++) {
            double c = (double)r->correlation[j * PST_CALIB_PARAMS + k];
            if (c >= 0.9 || c <= -0.9) {
                fprintf(out, " %s-%s %+.2f", pst_calib_param_name(j), pst_calib_param_name(k), c);
                shown++;
            }
        }
    fprintf(out, "%s\n\n", shown ? "" : " none");
    fprintf(out, "predicted laxity (40 metrics, 95%% band):\n");
    fprintf(out, "dof flexion torque    angle_deg   band_deg\n");
    for (j = 0; j < PST_METRIC_COUNT; j++) {
        fprintf(out, "%-3s %7g %6g ", pst_dof_name((pst_dof)(j / 10)),
                (double)pst_metric_flexion_deg[(j / 2) % 5], (double)pst_metric_torque_Nm[j % 2]);
        if (r->metric_status[j] == PST_OK)
            fprintf(out, "%12.2f   +- %5.2f\n", (double)r->metric_deg[j], (double)r->metric_band_deg[j]);
        else
            fprintf(out, "%12s\n", out_status_name(r->metric_status[j]));
    }
    if (r->next.kind)
        fprintf(out, "\nnext measurement: the whole %s curve at %g deg flexion (1 to %g N*m in 1 N*m "
                     "steps)\n", pst_dof_name((pst_dof)r->next.dof), (double)r->next.flexion_deg,
                (double)r->next.torque_Nm);
    else
        fprintf(out, "\nnext measurement: %s at %g deg flexion, %g N*m\n",
                pst_dof_name((pst_dof)r->next.dof), (double)r->next.flexion_deg,
                (double)r->next.torque_Nm);
    fprintf(out, "  would shrink the parameters' 95%% confidence region by %.1f%% per parameter\n"
                 "  (geometric mean of its axes; D-optimal among the 40 metrics and curves at\n"
                 "  -15, 15, 75, 105 deg flexion)\n",
            100.0 * (double)r->next.gain);
}

int cmd_calibrate(int argc, char **argv)
{
    const char *path = NULL, *noise = NULL, *format = NULL, *effect = NULL, *ofile = NULL;
    pst_calibrate_options opt;
    pst_capsule_params start;
    pst_geometry g;
    pst_observation obs[PST_CALIB_MAX_OBS];
    unsigned bad = 0;
    int json = 0, rc;
    memset(&opt, 0, sizeof opt);
    for (rc = 0; rc < argc; rc++)
        if (strcmp(argv[rc], "--help") == 0 || strcmp(argv[rc], "-h") == 0) {
            printf(CMD_CALIBRATE_USAGE);
            return CLI_EXIT_OK;
        }
    for (rc = 0; rc < argc; rc++) {
        const char *a = argv[rc];
        const char **dst = NULL;
        const char *name = NULL;
        if (strcmp(a, "--twist") == 0) {
            if (opt.fit_twist) {
                cli_error("calibrate: --twist given twice");
                return CLI_EXIT_USAGE;
            }
            opt.fit_twist = 1;
            continue;
        }
        if (strncmp(a, "--twist=", 8) == 0) {
            cli_error("calibrate: --twist takes no value");
            return CLI_EXIT_USAGE;
        }
        if (strcmp(a, "--effect") == 0 || strncmp(a, "--effect=", 9) == 0) {
            dst = &effect;
            name = "effect";
        } else if (strcmp(a, "--measured") == 0 || strncmp(a, "--measured=", 11) == 0) {
            dst = &path;
            name = "measured";
        } else if (strcmp(a, "--noise") == 0 || strncmp(a, "--noise=", 8) == 0) {
            dst = &noise;
            name = "noise";
        } else if (strcmp(a, "--format") == 0 || strncmp(a, "--format=", 9) == 0) {
            dst = &format;
            name = "format";
        } else if (strcmp(a, "-o") == 0) {
            if (ofile != NULL || rc + 1 >= argc) {
                cli_error("calibrate: -o %s", ofile != NULL ? "given twice" : "needs a file name");
                return CLI_EXIT_USAGE;
            }
            ofile = argv[++rc];
            continue;
        } else {
            cli_error("calibrate: unexpected argument \"%s\" (see pst calibrate --help)", a);
            return CLI_EXIT_USAGE;
        }
        if (*dst != NULL) {
            cli_error("calibrate: --%s given twice", name);
            return CLI_EXIT_USAGE;
        }
        if (cli_option_value("calibrate", argc, argv, &rc, name, dst) != 0) return CLI_EXIT_USAGE;
    }
    if (path == NULL) {
        cli_error("calibrate: --measured FILE is required");
        return CLI_EXIT_USAGE;
    }
    if (format != NULL && strcmp(format, "params") == 0) json = 2;
    else if (format != NULL && strcmp(format, "text") != 0 && strcmp(format, "json") != 0) {
        cli_error("calibrate: --format must be text, json or params, not \"%.*s%s\"",
                  CLI_CLIP(format));
        return CLI_EXIT_USAGE;
    } else if (cli_parse_text_json("calibrate", format, &json) != 0) return CLI_EXIT_USAGE;
    if (effect != NULL) {
        int e = pst_effect_from_name(effect);
        if (e <= PST_EFFECT_NONE || e == PST_EFFECT_NECK_CONTACT) { /* neck: no fitted column */
            cli_error("calibrate: --effect must be twist, neutral_offset, wrap_radius, "
                      "matrix_stiffness, torque_offset or pubofemoral, not \"%s\"", effect);
            return CLI_EXIT_USAGE;
        }
        opt.fit_effect = e;
    }
    if (noise != NULL) {
        double v;
        int prc = cli_parse_double(noise, &v);
        if (prc != CLI_NUM_OK || !(v >= (double)PST_CALIB_NOISE_MIN_DEG) || !(v <= 45.0)) {
            cli_error("calibrate: --noise must be a number of degrees in [%g, 45], not \"%.*s%s\"",
                      (double)PST_CALIB_NOISE_MIN_DEG, CLI_CLIP(noise));
            return CLI_EXIT_USAGE;
        }
        opt.noise_deg = (pst_real)v;
    }
    if (msr_read_file(path, &measured) != 0) return CLI_EXIT_DATA;
    if (msr_check_model(&measured, path) != 0) return CLI_EXIT_DATA;
    if (noise == NULL && measured.has_noise) opt.noise_deg = (pst_real)measured.noise_deg;
    if (measured.n > PST_CALIB_MAX_OBS) {
        cli_error("%s: %u measurements; calibrate takes at most %d", path, measured.n,
                  PST_CALIB_MAX_OBS);
        return CLI_EXIT_DATA;
    }
    if (msr_geometry(&measured, path, &g) != 0) return CLI_EXIT_DATA;
    opt.side = measured.side;
    msr_observations(&measured, obs);
    if (calib_seed(&measured, obs, &start) != 0) return CLI_EXIT_DATA;
    bad = measured.n;
    rc = pst_calibrate(&g, &start, obs, measured.n, &opt, &work, &result, &bad);
    if (rc != PST_OK && seed_set > 0) { /* the regression start failed: the nominal one */
        pst_capsule_params_nominal(&start);
        seed_set = 0;
        bad = measured.n;
        rc = pst_calibrate(&g, &start, obs, measured.n, &opt, &work, &result, &bad);
    }
    if (rc != PST_OK) {
        if (bad < measured.n)
            cli_error("%s:%lu: calibrate: %s (at the start of the fit)", path,
                      measured.row[bad].line, pst_strerror(rc));
        else
            cli_error("%s: calibrate: %s", path, pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if (count_at_bound(&result) > 0)
        cli_error("%s: warning: %d fitted parameter(s) on a bound of the fit's box (at_bound)",
                  path, count_at_bound(&result));
    if (ofile != NULL &&
        msr_write_params("calibrate", ofile, &measured, &result.params, 0.0, NULL) != 0)
        return CLI_EXIT_DATA;
    if (json == 2) {
        if (msr_write_params("calibrate", NULL, &measured, &result.params, 0.0, NULL) != 0)
            return CLI_EXIT_DATA;
    } else if (json) print_json(stdout, path, &result);
    else print_text(stdout, path, &measured, &result);
    return CLI_EXIT_OK;
}
