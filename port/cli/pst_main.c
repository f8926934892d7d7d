/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_main.c - the pst command-line tool: main, option parsing and the
 * subcommands. `pst --help` documents the commands and their output formats.
 *
 * Rules every command follows: errors print "pst: <message>" on stderr; exit
 * status 2 for a usage error (unknown option, bad or out-of-range option value),
 * 1 for a data or computation error (params file, capsule, solver); the result is
 * computed completely before anything is written to stdout, so a failing command
 * prints no partial result.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd_calibrate.h"
#include "cmd_envelope.h"
#include "cmd_knee.h"
#include "cmd_diagnose.h"
#include "cmd_simulate.h"
#include "demo.h"
#include "output.h"
#include "params.h"
#include "population.h"
#include "pst.h"
#include "study.h"

#define CURVE_DEFAULT_TORQUES "0.25:5:0.25"
#define POP_DEFAULT_TRIALS 500u
#define POP_DEFAULT_SEED 1u
#define SEED_MAX UINT64_C(9007199254740991) /* 2^53 - 1: exact in every JSON reader */

static void usage(FILE *out)
{
    fprintf(out,
            "pst %s - the implanted hip capsule as six sectors of tension-only fibres\n"
            "\n"
            "usage: pst COMMAND [OPTIONS]     (options as --name VALUE or --name=VALUE)\n"
            "\n"
            "commands:\n"
            "  laxity      the 40 Chapter-4 laxity metrics: dof ir, er, ad, ab x flexion\n"
            "              0, 30, 45, 60, 90 deg x torque 1, 5 N*m\n"
            "              [--params FILE] [--side right|left] [--format csv|json]\n"
            "              CSV: dof,flexion_deg,torque_Nm,angle_deg,status  (40 rows;\n"
            "              status ok|unreached|preloaded, angle empty unless ok)\n"
            "              The rotation balancing a torque is searched from %d to %d deg in\n"
            "              the dof's direction (negative: the capsule, tense at neutral, holds\n"
            "              the joint on the other side of neutral); unreached = not reached by\n"
            "              %d deg, preloaded = already exceeded at %d deg.\n"
            "  curve       laxity curve: the rotation balancing each applied torque\n"
            "              --dof ir|er|ad|ab --flexion DEG [--torques START:STOP:STEP]\n"
            "              [--params FILE] [--side right|left] [--format csv|json]\n"
            "              flexion in [%g, %g] deg; torques default %s,\n"
            "              0 < torque <= %g N*m, at most %d points\n"
            "              CSV: torque_Nm,angle_deg  (angle empty when the torque is unreached\n"
            "              or preloaded; a note goes to stderr)\n"
            "  recruit     per-sector capsule force at the pose balancing a torque\n"
            "              --dof ir|er|ad|ab --flexion DEG --torque NM\n"
            "              [--params FILE] [--side right|left] [--format csv|json]\n"
            "              CSV: sector,force_N  (6 rows; exit 1 if the torque is not reached)\n"
            "  population  Latin-hypercube population over Table 4.2 (Chapter 4): k1..k6 with\n"
            "              SD %g N/mm, p1..p6 with SD %g about the nominal means, each normal\n"
            "              truncated to its central 95%%; twist fixed at the nominal; shape\n"
            "              scores 0 (the 16-input dataset with shape variation: pst validate)\n"
            "              [--trials N] (%u..%u, default %u) [--seed S] (0..2^53-1, default %u)\n"
            "              [--side right|left] [--format csv|json]\n"
            "              [--dump FILE]  write the sampled trials: trial,k1..k6,p1..p6\n"
            "              CSV: dof,flexion_deg,torque_Nm,mean_deg,sd_deg,n  (40 rows; mean and\n"
            "              sample SD over the n trials whose metric is ok)\n"
            ,
            pst_version_string(), CLI_LAXITY_MIN_DEG, PST_LAXITY_MAX_DEG, PST_LAXITY_MAX_DEG,
            CLI_LAXITY_MIN_DEG, (double)PST_FLEXION_MIN_DEG, (double)PST_FLEXION_MAX_DEG,
            CURVE_DEFAULT_TORQUES, (double)PST_TORQUE_MAX_NM, PST_CURVE_MAX_POINTS, POP_STIFFNESS_SD, POP_PRESTRAIN_SD, POP_TRIALS_MIN,
            POP_TRIALS_MAX, POP_DEFAULT_TRIALS, POP_DEFAULT_SEED);
    fputs(
            "  predict     the 12 capsule parameters from laxity (Chapter 4 regression)\n"
            "              --set N (1..9, Table 4.3) --laxity FILE [--pcs a,b,c,d]\n"
            "              [--format csv|json]\n"
            "              FILE: the `pst laxity` CSV or a pst-measured v1 file (- is stdin);\n"
            "              the rows the set uses must be there (status ok), others are\n"
            "              ignored. --pcs: shape scores, SDs in [-3, 3] (default: the file's\n"
            "              # pcs=, else 0). CSV: name,value rows k1..k6, p1..p6, pc1..pc4\n"
            "              (a params file). Inputs outside the training range and parameters\n"
            "              outside the physiological range are warned about on stderr (JSON:\n"
            "              extrapolated, out_of_bounds), never clamped. The self-check\n"
            "              re-simulates the prediction: above 3 deg RMS from the input it is\n"
            "              UNRELIABLE (calibrate instead); parameters the laxity does not\n"
            "              inform are listed (JSON self_check; CSV # comments).\n"
            "  shape       attachment ellipse orientations from the (SYNTHETIC) shape model\n"
            "              [--pcs a,b,c,d] [--format csv|json]; without --pcs the Table 4.1\n"
            "              rows (mean, +-2 SD of each PC) beside the dissertation's values\n"
            "  validate    Chapter 4 with pst's own model: per-set validation RMSE with paired\n"
            "              t-tests against set 1, the convergence study, per-metric errors\n"
            "              [--format text|json]\n"
            CMD_CALIBRATE_USAGE
            , out);
    fputs(CMD_SIMULATE_USAGE CMD_DIAGNOSE_USAGE, out);
    fprintf(out,
            "  params      print the default params file (with --params FILE: that file, checked)\n"
            "  demo        the main job on a built-in example: measured laxity, prediction\n"
            "              and its self-check, calibration, envelope decision, best what-if\n"
            "  selftest    check the RNG, the inverse normal CDF and the Latin hypercube\n"
            "  help        this text (also --help, -h; COMMAND --help)\n"
            "  --version   print the library version and scalar type\n"
            "\n"
            "params file (--params FILE): CSV name,value, one pair per line; optional first\n"
            "line \"name,value\"; blank lines and lines starting with # are ignored. Keys:\n"
            "  k1..k6 stiffness N/mm (0, %g]      p1..p6 pre-strain [%g, %g]\n"
            "  twist_deg [%g, %g]                 head_diameter_mm wrap diameter [%g, %g]\n"
            "  pc1..pc4 shape-model scores, SDs [-3, 3] (the attachment geometry)\n"
            "Missing keys keep the defaults (`pst params`); a file that sets no key is an\n"
            "error (for the nominal specimen leave --params out). A stiffness below 1 N/mm\n"
            "is warned about (N/mm expected).\n"
            "Every input file (params, implant, measured, laxity): - reads stdin; lines of\n"
            "at most 4096 bytes, files of at most 4 MiB; UTF-8 BOM and CRLF accepted; a\n"
            "# pst-KIND vN tag must name the file's kind and v1.\n"
            "\n"
            "exit status: 0 ok, 1 data or computation error, 2 usage error.\n",
            (double)PST_STIFFNESS_MAX,
            (double)PST_PRESTRAIN_MIN, (double)PST_PRESTRAIN_MAX, -(double)PST_TWIST_MAX_DEG,
            (double)PST_TWIST_MAX_DEG, (double)PST_WRAP_DIAMETER_MIN,
            (double)PST_WRAP_DIAMETER_MAX);
    fputs("\ndislocation envelope commands:\n", out);
    envelope_usage(out);
    fputs("\nknee commands:\n", out);
    knee_usage(out);
}

/* ------------------------------------------------------------- options ---- */

enum opt_id {
    OPT_PARAMS,
    OPT_SIDE,
    OPT_FORMAT,
    OPT_DOF,
    OPT_FLEXION,
    OPT_TORQUES,
    OPT_TORQUE,
    OPT_TRIALS,
    OPT_SEED,
    OPT_DUMP,
    OPT_SET,
    OPT_LAXITY,
    OPT_PCS,
    OPT_COUNT
};
static const char *const opt_name[OPT_COUNT] = {"params",  "side",   "format", "dof",
                                                "flexion", "torques", "torque", "trials",
                                                "seed",    "dump",    "set",    "laxity",
                                                "pcs"};
#define BIT(o) (1u << (o))
#define COMMON (BIT(OPT_PARAMS) | BIT(OPT_SIDE) | BIT(OPT_FORMAT))

typedef struct args {
    const char *v[OPT_COUNT];
} args;
typedef char opt_bits_fit[OPT_COUNT <= 32 ? 1 : -1]; /* the allowed masks are 32-bit */

/* Returns -1 when the command should run, else the exit status (0: help shown). */
static int parse_args(const char *cmd, int argc, char **argv, unsigned allowed, args *a)
{
    return cli_parse_options(cmd, argc, argv, opt_name, OPT_COUNT, allowed, a->v, usage);
}

static int need(const char *cmd, const args *a, enum opt_id o)
{
    if (a->v[o] != NULL) return 0;
    cli_error("%s: option --%s is required (see pst --help)", cmd, opt_name[o]);
    return -1;
}

/* A finite number in [lo, hi] (lo excluded when lo_open), converted to pst_real. */
static int real_arg(const char *cmd, enum opt_id o, const char *s, pst_real lo, pst_real hi,
                    int lo_open, const char *unit, pst_real *out)
{
    double d;
    pst_real v;
    int rc = cli_parse_double(s, &d);
    if (rc != CLI_NUM_OK) {
        cli_error("%s: --%s: \"%s\" is not a %s", cmd, opt_name[o], s,
                  rc == CLI_NUM_NONFINITE ? "finite number" : "number");
        return -1;
    }
    v = fabs(d) > 1e30 ? (pst_real)(d > 0 ? 1e30 : -1e30) : (pst_real)d;
    if ((lo_open ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
        cli_error("%s: --%s %s is outside %c%g, %g] %s", cmd, opt_name[o], s, lo_open ? '(' : '[',
                  (double)lo, (double)hi, unit);
        return -1;
    }
    *out = v;
    return 0;
}

static int side_format(const char *cmd, const args *a, pst_side *side, cli_format *format)
{
    *side = PST_SIDE_RIGHT;
    *format = CLI_CSV;
    if (a->v[OPT_SIDE] != NULL && cli_parse_side(a->v[OPT_SIDE], side) != 0) {
        cli_error("%s: --side must be right or left, not \"%s\"", cmd, a->v[OPT_SIDE]);
        return -1;
    }
    if (a->v[OPT_FORMAT] != NULL && cli_parse_format(a->v[OPT_FORMAT], format) != 0) {
        cli_error("%s: --format must be csv or json, not \"%s\"", cmd, a->v[OPT_FORMAT]);
        return -1;
    }
    return 0;
}

static int dof_arg(const char *cmd, const args *a, pst_dof *dof)
{
    if (need(cmd, a, OPT_DOF) != 0) return -1;
    if (cli_parse_dof(a->v[OPT_DOF], dof) != 0) {
        cli_error("%s: --dof must be ir, er, ad or ab, not \"%s\"", cmd, a->v[OPT_DOF]);
        return -1;
    }
    return 0;
}

static int flexion_arg(const char *cmd, const args *a, pst_real *flexion)
{
    if (need(cmd, a, OPT_FLEXION) != 0) return -1;
    return real_arg(cmd, OPT_FLEXION, a->v[OPT_FLEXION], PST_FLEXION_MIN_DEG, PST_FLEXION_MAX_DEG,
                    0, "deg", flexion);
}

/* The specimen (params file or defaults) and its capsule: exit status or -1. */
static int load_capsule(const args *a, pst_side side, prm_set *set, pst_capsule *cap)
{
    int rc;
    if (a->v[OPT_PARAMS] != NULL) {
        if (prm_read_file(a->v[OPT_PARAMS], set) != 0) return CLI_EXIT_DATA;
    } else {
        prm_defaults(set);
    }
    rc = pst_capsule_init(cap, &set->params, &set->geometry, side);
    if (rc != PST_OK) {
        cli_error("capsule: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    return -1;
}

/* ------------------------------------------------------------ commands ---- */

static int cmd_laxity(int argc, char **argv)
{
    args a;
    pst_side side;
    cli_format format;
    prm_set set;
    pst_capsule cap;
    pst_laxity_metrics m;
    int rc;
    if ((rc = parse_args("laxity", argc, argv, COMMON, &a)) >= 0) return rc;
    if (side_format("laxity", &a, &side, &format) != 0) return CLI_EXIT_USAGE;
    if ((rc = load_capsule(&a, side, &set, &cap)) >= 0) return rc;
    if ((rc = pst_laxity_metrics_eval(&cap, &m)) != PST_OK) {
        cli_error("laxity: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    out_laxity(stdout, format, side, &m);
    return CLI_EXIT_OK;
}

/* START:STOP:STEP -> n torques start + i * step (i = 0..n-1), none beyond STOP. */
static int torques_arg(const char *cmd, const char *spec, pst_real *torques, unsigned *n)
{
    char buf[256], *part[3], *p;
    double v[3], q;
    unsigned count, i;
    int k, rc;
    if (strlen(spec) >= sizeof buf) {
        cli_error("%s: --torques: too long", cmd);
        return -1;
    }
    strcpy(buf, spec);
    p = buf;
    for (k = 0; k < 3; k++) {
        part[k] = p;
        p = strchr(p, ':');
        if (k < 2) {
            if (p == NULL) break;
            *p++ = '\0';
        }
    }
    if (k < 3 || p != NULL) {
        cli_error("%s: --torques must be START:STOP:STEP, not \"%s\"", cmd, spec);
        return -1;
    }
    for (k = 0; k < 3; k++) {
        if ((rc = cli_parse_double(part[k], &v[k])) != CLI_NUM_OK) {
            cli_error("%s: --torques: \"%s\" is not a %s", cmd, part[k],
                      rc == CLI_NUM_NONFINITE ? "finite number" : "number");
            return -1;
        }
    }
    if (!(v[0] > 0.0) || !(v[1] <= (double)PST_TORQUE_MAX_NM) || !(v[1] >= v[0]) ||
        !(v[2] > 0.0)) {
        cli_error("%s: --torques %s: need 0 < START <= STOP <= %g N*m and STEP > 0", cmd, spec,
                  (double)PST_TORQUE_MAX_NM);
        return -1;
    }
    q = (v[1] - v[0]) / v[2];
    /* the tolerance absorbs rounding in e.g. 0.1:1:0.1 (9 steps, not 8.999...) */
    if (!(q + 1e-9 < (double)PST_CURVE_MAX_POINTS)) {
        cli_error("%s: --torques %s gives more than %d points", cmd, spec, PST_CURVE_MAX_POINTS);
        return -1;
    }
    count = (unsigned)floor(q + 1e-9) + 1;
    for (i = 0; i < count; i++) {
        double t = v[0] + (double)i * v[2];
        if (t > v[1]) t = v[1];
        torques[i] = (pst_real)t;
        if (!(torques[i] > PST_R(0.0))) { /* a float build may flush a tiny START */
            cli_error("%s: --torques: %g N*m is not above 0 in this build", cmd, t);
            return -1;
        }
    }
    *n = count;
    return 0;
}

static int cmd_curve(int argc, char **argv)
{
    args a;
    pst_side side;
    cli_format format;
    pst_dof dof;
    pst_real flexion;
    pst_real torques[PST_CURVE_MAX_POINTS], angles[PST_CURVE_MAX_POINTS];
    int status[PST_CURVE_MAX_POINTS];
    unsigned n, i, unreached = 0, preloaded = 0;
    prm_set set;
    pst_capsule cap;
    int rc;
    if ((rc = parse_args("curve", argc, argv, COMMON | BIT(OPT_DOF) | BIT(OPT_FLEXION) |
                                                  BIT(OPT_TORQUES), &a)) >= 0)
        return rc;
    if (side_format("curve", &a, &side, &format) != 0 || dof_arg("curve", &a, &dof) != 0 ||
        flexion_arg("curve", &a, &flexion) != 0 ||
        torques_arg("curve", a.v[OPT_TORQUES] != NULL ? a.v[OPT_TORQUES] : CURVE_DEFAULT_TORQUES,
                    torques, &n) != 0)
        return CLI_EXIT_USAGE;
    if ((rc = load_capsule(&a, side, &set, &cap)) >= 0) return rc;
    if ((rc = pst_laxity_curve(&cap, dof, flexion, torques, n, angles, status)) != PST_OK) {
        cli_error("curve: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    out_curve(stdout, format, side, dof, (double)flexion, n, torques, angles, status);
    for (i = 0; i < n; i++) {
        if (status[i] == PST_E_PRELOADED) preloaded++;
        else if (status[i] != PST_OK) unreached++;
    }
    if (unreached > 0)
        cli_error("%u of %u torques not reached within %d deg", unreached, n, PST_LAXITY_MAX_DEG);
    if (preloaded > 0)
        cli_error("%u of %u torques already exceeded at %d deg (preloaded)", preloaded, n,
                  CLI_LAXITY_MIN_DEG);
    return CLI_EXIT_OK;
}

static int cmd_recruit(int argc, char **argv)
{
    args a;
    pst_side side;
    cli_format format;
    pst_dof dof;
    pst_real flexion, torque, angle, forces[PST_SECTORS];
    pst_pose pose;
    prm_set set;
    pst_capsule cap;
    int rc, status;
    if ((rc = parse_args("recruit", argc, argv, COMMON | BIT(OPT_DOF) | BIT(OPT_FLEXION) |
                                                    BIT(OPT_TORQUE), &a)) >= 0)
        return rc;
    if (side_format("recruit", &a, &side, &format) != 0 || dof_arg("recruit", &a, &dof) != 0 ||
        flexion_arg("recruit", &a, &flexion) != 0 || need("recruit", &a, OPT_TORQUE) != 0 ||
        real_arg("recruit", OPT_TORQUE, a.v[OPT_TORQUE], PST_R(0.0), PST_TORQUE_MAX_NM, 1, "N*m",
                 &torque) != 0)
        return CLI_EXIT_USAGE;
    if ((rc = load_capsule(&a, side, &set, &cap)) >= 0) return rc;
    if ((rc = pst_laxity_curve(&cap, dof, flexion, &torque, 1, &angle, &status)) != PST_OK) {
        cli_error("recruit: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if (status != PST_OK) {
        cli_error("recruit: %g N*m %s at %g deg flexion is %s: %s", (double)torque,
                  pst_dof_name(dof), (double)flexion, out_status_name(status), pst_strerror(status));
        return CLI_EXIT_DATA;
    }
    if ((rc = pst_dof_pose(dof, flexion, angle, &pose)) != PST_OK ||
        (rc = pst_capsule_sector_forces(&cap, &pose, forces)) != PST_OK) {
        cli_error("recruit: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    out_recruit(stdout, format, side, dof, (double)flexion, (double)torque, (double)angle, forces);
    return CLI_EXIT_OK;
}

static int cmd_population(int argc, char **argv)
{
    args a;
    pst_side side;
    cli_format format;
    uint64_t trials = POP_DEFAULT_TRIALS, seed = POP_DEFAULT_SEED;
    pst_capsule_params nominal, *sample;
    pst_geometry geometry;
    pop_metric_summary summary[PST_METRIC_COUNT];
    unsigned failed = 0;
    const char *stage = "";
    int rc;
    if ((rc = parse_args("population", argc, argv,
                         BIT(OPT_TRIALS) | BIT(OPT_SEED) | BIT(OPT_SIDE) | BIT(OPT_FORMAT) |
                             BIT(OPT_DUMP),
                         &a)) >= 0)
        return rc;
    if (side_format("population", &a, &side, &format) != 0) return CLI_EXIT_USAGE;
    if (a.v[OPT_TRIALS] != NULL &&
        (cli_parse_uint(a.v[OPT_TRIALS], POP_TRIALS_MAX, &trials) != 0 || trials < POP_TRIALS_MIN)) {
        cli_error("population: --trials must be an integer in %u..%u, not \"%s\"", POP_TRIALS_MIN,
                  POP_TRIALS_MAX, a.v[OPT_TRIALS]);
        return CLI_EXIT_USAGE;
    }
    if (a.v[OPT_SEED] != NULL && cli_parse_uint(a.v[OPT_SEED], SEED_MAX, &seed) != 0) {
        cli_error("population: --seed must be an integer in 0..%llu, not \"%s\"",
                  (unsigned long long)SEED_MAX, a.v[OPT_SEED]);
        return CLI_EXIT_USAGE;
    }
    if (a.v[OPT_DUMP] != NULL && a.v[OPT_DUMP][0] == '\0') {
        cli_error("population: --dump needs a file name");
        return CLI_EXIT_USAGE;
    }
    pst_capsule_params_nominal(&nominal);
    pst_geometry_nominal(&geometry);
    sample = malloc((size_t)trials * sizeof *sample);
    if (sample == NULL || pop_sample(&nominal, (unsigned)trials, seed, sample) != 0) {
        cli_error("population: out of memory");
        free(sample);
        return CLI_EXIT_DATA;
    }
    if (a.v[OPT_DUMP] != NULL) {
        FILE *f = cli_output_open("population", a.v[OPT_DUMP]);
        if (f == NULL) {
            free(sample);
            return CLI_EXIT_DATA;
        }
        out_trials(f, sample, (unsigned)trials);
        if (cli_output_close("population", f, a.v[OPT_DUMP]) != 0) {
            free(sample);
            return CLI_EXIT_DATA;
        }
    }
    rc = pop_evaluate(sample, (unsigned)trials, &geometry, side, summary, &failed, &stage);
    free(sample);
    if (rc != PST_OK) {
        cli_error("%s: trial %u: %s", stage, failed + 1, pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    out_population(stdout, format, side, (unsigned)trials, seed, &nominal, summary);
    return CLI_EXIT_OK;
}

static int cmd_params(int argc, char **argv)
{
    args a;
    prm_set set;
    int rc;
    if ((rc = parse_args("params", argc, argv, BIT(OPT_PARAMS), &a)) >= 0) return rc;
    if (a.v[OPT_PARAMS] != NULL) {
        if (prm_read_file(a.v[OPT_PARAMS], &set) != 0) return CLI_EXIT_DATA;
    } else {
        prm_defaults(&set);
    }
    prm_write(stdout, &set);
    return CLI_EXIT_OK;
}

/* "a,b,c,d": four finite numbers in [-PST_SHAPE_SCORE_MAX, PST_SHAPE_SCORE_MAX] */
static int pcs_arg(const char *cmd, const char *spec, pst_real pcs[PST_SHAPE_MODES])
{
    char buf[256], *p, *next;
    int j;
    if (strlen(spec) >= sizeof buf) {
        cli_error("%s: --pcs: too long", cmd);
        return -1;
    }
    strcpy(buf, spec);
    for (j = 0, p = buf; j < PST_SHAPE_MODES; j++, p = next) {
        double d;
        int rc;
        next = strchr(p, ',');
        if ((next == NULL) != (j == PST_SHAPE_MODES - 1)) {
            cli_error("%s: --pcs needs exactly %d comma-separated scores, not \"%s\"", cmd, PST_SHAPE_MODES, spec);
            return -1;
        }
        if (next != NULL) *next++ = '\0';
        rc = cli_parse_double(p, &d);
        if (rc != CLI_NUM_OK) {
            cli_error("%s: --pcs: score %d \"%s\" is not a %s", cmd, j + 1, p,
                      rc == CLI_NUM_NONFINITE ? "finite number" : "number");
            return -1;
        }
        if (!(fabs(d) <= (double)PST_SHAPE_SCORE_MAX)) {
            cli_error("%s: --pcs: score %d = %s is outside [-%g, %g] SD", cmd, j + 1, p,
                      (double)PST_SHAPE_SCORE_MAX, (double)PST_SHAPE_SCORE_MAX);
            return -1;
        }
        pcs[j] = (pst_real)d;
    }
    return 0;
}

static int cmd_predict(int argc, char **argv)
{
    args a;
    cli_format format = CLI_CSV;
    pst_real pcs[PST_SHAPE_MODES] = {0, 0, 0, 0};
    uint64_t set;
    int rc;
    if ((rc = parse_args("predict", argc, argv, BIT(OPT_SET) | BIT(OPT_LAXITY) | BIT(OPT_PCS) | BIT(OPT_FORMAT), &a)) >= 0)
        return rc;
    if (need("predict", &a, OPT_SET) != 0 || need("predict", &a, OPT_LAXITY) != 0) return CLI_EXIT_USAGE;
    if (cli_parse_uint(a.v[OPT_SET], PST_TRAINING_SETS, &set) != 0 || set < 1) {
        cli_error("predict: --set must be 1..%d, not \"%s\"", PST_TRAINING_SETS, a.v[OPT_SET]);
        return CLI_EXIT_USAGE;
    }
    if (a.v[OPT_PCS] != NULL && pcs_arg("predict", a.v[OPT_PCS], pcs) != 0) return CLI_EXIT_USAGE;
    if (a.v[OPT_FORMAT] != NULL && cli_parse_format(a.v[OPT_FORMAT], &format) != 0) {
        cli_error("predict: --format must be csv or json, not \"%s\"", a.v[OPT_FORMAT]);
        return CLI_EXIT_USAGE;
    }
    return study_predict((int)set, a.v[OPT_LAXITY], a.v[OPT_PCS] != NULL ? pcs : NULL, format);
}

static int cmd_shape(int argc, char **argv)
{
    args a;
    cli_format format = CLI_CSV;
    pst_real pcs[PST_SHAPE_MODES];
    int rc;
    if ((rc = parse_args("shape", argc, argv, BIT(OPT_PCS) | BIT(OPT_FORMAT), &a)) >= 0) return rc;
    if (a.v[OPT_PCS] != NULL && pcs_arg("shape", a.v[OPT_PCS], pcs) != 0) return CLI_EXIT_USAGE;
    if (a.v[OPT_FORMAT] != NULL && cli_parse_format(a.v[OPT_FORMAT], &format) != 0) {
        cli_error("shape: --format must be csv or json, not \"%s\"", a.v[OPT_FORMAT]);
        return CLI_EXIT_USAGE;
    }
    return study_shape(a.v[OPT_PCS] != NULL ? pcs : NULL, format);
}

static int cmd_validate(int argc, char **argv)
{
    args a;
    int rc, json = 0;
    if ((rc = parse_args("validate", argc, argv, BIT(OPT_FORMAT), &a)) >= 0) return rc;
    if (cli_parse_text_json("validate", a.v[OPT_FORMAT], &json) != 0) return CLI_EXIT_USAGE;
    return study_validate(json);
}

static int cmd_noargs(const char *cmd, int argc, char **argv, int (*run)(void))
{
    args a;
    int rc;
    if ((rc = parse_args(cmd, argc, argv, 0u, &a)) >= 0) return rc;
    return run();
}

static int run_selftest(void)
{
    int failed = pop_selftest(stdout);
    printf("selftest: %d failed\n", failed);
    return failed == 0 ? CLI_EXIT_OK : CLI_EXIT_DATA;
}

/* ---------------------------------------------------------------- main ---- */

int main(int argc, char **argv)
{
    const char *cmd;
    int rc;
    if (argc < 2) {
        cli_error("missing command (see pst --help)");
        return CLI_EXIT_USAGE;
    }
    cmd = argv[1];
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "version") == 0) {
        if (argc > 2) {
            cli_error("%s takes no arguments", cmd);
            return CLI_EXIT_USAGE;
        }
        printf("%s\n", pst_version_string());
        rc = CLI_EXIT_OK;
    } else if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        usage(stdout);
        rc = CLI_EXIT_OK;
    } else if (strcmp(cmd, "laxity") == 0) {
        rc = cmd_laxity(argc - 2, argv + 2);
    } else if (strcmp(cmd, "curve") == 0) {
        rc = cmd_curve(argc - 2, argv + 2);
    } else if (strcmp(cmd, "recruit") == 0) {
        rc = cmd_recruit(argc - 2, argv + 2);
    } else if (strcmp(cmd, "population") == 0) {
        rc = cmd_population(argc - 2, argv + 2);
    } else if (strcmp(cmd, "predict") == 0) {
        rc = cmd_predict(argc - 2, argv + 2);
    } else if (strcmp(cmd, "shape") == 0) {
        rc = cmd_shape(argc - 2, argv + 2);
    } else if (strcmp(cmd, "validate") == 0) {
        rc = cmd_validate(argc - 2, argv + 2);
    } else if (strcmp(cmd, "calibrate") == 0) {
        rc = cmd_calibrate(argc - 2, argv + 2);
    } else if (strcmp(cmd, "envelope") == 0) {
        rc = cmd_envelope(argc - 2, argv + 2);
    } else if (strcmp(cmd, "whatif") == 0) {
        rc = cmd_whatif(argc - 2, argv + 2);
    } else if (strcmp(cmd, "implant") == 0) {
        rc = cmd_implant(argc - 2, argv + 2);
    } else if (strcmp(cmd, "knee") == 0) {
        rc = cmd_knee(argc - 2, argv + 2);
    } else if (strcmp(cmd, "simulate") == 0) {
        rc = cmd_simulate(argc - 2, argv + 2);
    } else if (strcmp(cmd, "diagnose") == 0) {
        rc = cmd_diagnose(argc - 2, argv + 2);
    } else if (strcmp(cmd, "params") == 0) {
        rc = cmd_params(argc - 2, argv + 2);
    } else if (strcmp(cmd, "demo") == 0) {
        rc = cmd_noargs("demo", argc - 2, argv + 2, demo_run);
    } else if (strcmp(cmd, "selftest") == 0) {
        rc = cmd_noargs("selftest", argc - 2, argv + 2, run_selftest);
    } else {
        cli_error("unknown command \"%s\" (see pst --help)", cmd);
        return CLI_EXIT_USAGE;
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_error("write error on standard output: %s", strerror(errno != 0 ? errno : EIO));
        rc = CLI_EXIT_DATA;
    }
    if (rc != CLI_EXIT_OK) cli_outputs_discard(); /* a failed command leaves no output file */
    return rc;
}
