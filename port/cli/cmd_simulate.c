/* SPDX-License-Identifier: BSD-3-Clause */
/* cmd_simulate.c - `pst simulate`: measured-laxity data (pst-measured v1) from
 * a params file or shape scores, with effects of pst_effects.h hidden in it,
 * Gaussian rotation noise, shuffled rows and optionally dropped rows. */
#include "cmd_simulate.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "params.h"
#include "pst.h"
#include "rng.h"

#define SIM_MAX_FLEXIONS 16
#define SIM_MAX_ROWS (PST_DOF_COUNT * SIM_MAX_FLEXIONS * PST_CURVE_MAX_POINTS)

static pst_capsule capsule;
static pst_observation rows[SIM_MAX_ROWS];

static int is_opt(const char *a, const char *name)
{
    size_t len = strlen(name);
    return strncmp(a, "--", 2) == 0 && strncmp(a + 2, name, len) == 0 &&
           (a[2 + len] == '\0' || a[2 + len] == '=');
}

/* comma list of numbers */
static int number_list(const char *name, const char *spec, double *v, int max, int *n)
{
    char buf[512], *p, *next;
    if (strlen(spec) >= sizeof buf) {
        cli_error("simulate: --%s: too long", name);
        return -1;
    }
    strcpy(buf, spec);
    *n = 0;
    for (p = buf; p != NULL; p = next) {
        int rc;
        next = strchr(p, ',');
        if (next != NULL) *next++ = '\0';
        if (*n == max) {
            cli_error("simulate: --%s: more than %d values", name, max);
            return -1;
        }
        rc = cli_parse_double(p, &v[*n]);
        if (rc != CLI_NUM_OK) {
            cli_error("simulate: --%s: \"%s\" is not a %s", name, p,
                      rc == CLI_NUM_NONFINITE ? "finite number" : "number");
            return -1;
        }
        (*n)++;
    }
    return 0;
}

static int dof_list(const char *spec, int used[PST_DOF_COUNT])
{
    char buf[64], *p, *next;
    int d;
    for (d = 0; d < PST_DOF_COUNT; d++) used[d] = 0;
    if (strlen(spec) >= sizeof buf) {
        cli_error("simulate: --dof: too long");
        return -1;
    }
    strcpy(buf, spec);
    for (p = buf; p != NULL; p = next) {
        pst_dof dof;
        next = strchr(p, ',');
        if (next != NULL) *next++ = '\0';
        if (cli_parse_dof(p, &dof) != 0) {
            cli_error("simulate: --dof: \"%s\" is not ir, er, ad or ab", p);
            return -1;
        }
        if (used[dof]) {
            cli_error("simulate: --dof: %s given twice", p);
            return -1;
        }
        used[dof] = 1;
    }
    return 0;
}

static int torque_range(const char *spec, pst_real *t, unsigned *n)
{
    double v[3], q;
    char buf[128], *a, *b;
    unsigned i;
    if (strlen(spec) >= sizeof buf) return -1;
    strcpy(buf, spec);
    a = strchr(buf, ':');
    if (a == NULL) return -1;
    *a++ = '\0';
    b = strchr(a, ':');
    if (b == NULL) return -1;
    *b++ = '\0';
    if (cli_parse_double(buf, &v[0]) || cli_parse_double(a, &v[1]) || cli_parse_double(b, &v[2]))
        return -1;
    if (!(v[0] > 0.0) || !(v[1] >= v[0]) || !(v[1] <= (double)PST_TORQUE_MAX_NM) || !(v[2] > 0.0))
        return -1;
    q = (v[1] - v[0]) / v[2];
    if (!(q + 1e-9 < (double)PST_CURVE_MAX_POINTS)) return -1;
    *n = (unsigned)floor(q + 1e-9) + 1;
    for (i = 0; i < *n; i++) {
        double x = v[0] + (double)i * v[2];
        t[i] = (pst_real)(x > v[1] ? v[1] : x);
    }
    return 0;
}

static int effect_arg(const char *spec, pst_effects *fx, int seen[PST_EFFECT_COUNT])
{
    char buf[128], *eq;
    double v;
    int e;
    if (strlen(spec) >= sizeof buf || (eq = strchr(strcpy(buf, spec), '=')) == NULL) {
        cli_error("simulate: --effect must be NAME=VALUE, not \"%s\"", spec);
        return -1;
    }
    *eq++ = '\0';
    e = pst_effect_from_name(buf);
    if (e <= PST_EFFECT_NONE) {
        cli_error("simulate: --effect: unknown effect \"%s\" (twist, neutral_offset, wrap_radius, "
                  "matrix_stiffness, torque_offset, pubofemoral, neck_contact)", buf);
        return -1;
    }
    if (seen[e]) {
        cli_error("simulate: --effect %s given twice", buf);
        return -1;
    }
    seen[e] = 1;
    if (cli_parse_double(eq, &v) != CLI_NUM_OK) {
        cli_error("simulate: --effect %s: \"%s\" is not a finite number", buf, eq);
        return -1;
    }
    if (pst_effects_set(fx, e, (pst_real)v) != PST_OK || pst_effects_check(fx) != PST_OK) {
        cli_error("simulate: --effect %s=%s is out of range", buf, eq);
        return -1;
    }
    return 0;
}

/* --pcs / --header-pcs: exactly PRM_PCS scores, each within the shape model's range. */
static int pcs_arg(const char *name, const char *v, double *pc)
{
    int npc, k;
    if (number_list(name, v, pc, PRM_PCS, &npc) != 0) return -1;
    if (npc != PRM_PCS) {
        cli_error("simulate: --%s needs exactly %d comma-separated scores", name, PRM_PCS);
        return -1;
    }
    for (k = 0; k < PRM_PCS; k++)
        if (!(fabs(pc[k]) <= (double)PST_SHAPE_SCORE_MAX)) {
            cli_error("simulate: --%s: score %d is outside [-%g, %g] SD", name, k + 1,
                      (double)PST_SHAPE_SCORE_MAX, (double)PST_SHAPE_SCORE_MAX);
            return -1;
        }
    return 0;
}

int cmd_simulate(int argc, char **argv)
{
    const char *params = NULL, *pcs = NULL, *side_s = NULL, *dof_s = NULL, *flex_s = NULL,
               *torq_s = NULL, *noise_s = NULL, *seed_s = NULL, *drop_s = NULL, *hpcs = NULL;
    prm_set set;
    pst_effects fx;
    pst_capsule_params p;
    pst_geometry g;
    pst_side side = PST_SIDE_RIGHT;
    pst_real torques[PST_CURVE_MAX_POINTS], ang[PST_CURVE_MAX_POINTS];
    int st[PST_CURVE_MAX_POINTS], used[PST_DOF_COUNT], seen[PST_EFFECT_COUNT] = {0};
    double flex[SIM_MAX_FLEXIONS], noise = 0.0, drop = 0.0, pc[PRM_PCS] = {0, 0, 0, 0},
           hpc[PRM_PCS];
    uint64_t seed = 1;
    unsigned nt = 0, n = 0, i, kept;
    int nf = 0, d, f, k, rc;
    rng_lcg rng; /* the noise, the shuffle and the drops */
    pst_effects_zero(&fx);
    for (k = 0; k < argc; k++) {
        const char *a = argv[k], **dst = NULL, *name = NULL;
        static const char *const names[] = {"params", "pcs",   "side", "dof",  "flexion",
                                            "torques", "noise", "seed", "drop", "header-pcs",
                                            "effect"};
        const char **dsts[] = {&params, &pcs, &side_s, &dof_s, &flex_s,
                               &torq_s, &noise_s, &seed_s, &drop_s, &hpcs, NULL};
        unsigned o;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            printf(CMD_SIMULATE_USAGE);
            return CLI_EXIT_OK;
        }
        for (o = 0; o < sizeof names / sizeof names[0]; o++)
            if (is_opt(a, names[o])) break;
        if (o == sizeof names / sizeof names[0]) {
            cli_error("simulate: unexpected argument \"%s\" (see pst simulate --help)", a);
            return CLI_EXIT_USAGE;
        }
        name = names[o];
        if (dsts[o] == NULL) { /* --effect, repeatable */
            const char *v;
            if (cli_option_value("simulate", argc, argv, &k, name, &v) != 0) return CLI_EXIT_USAGE;
            if (effect_arg(v, &fx, seen) != 0) return CLI_EXIT_USAGE;
            continue;
        }
        dst = dsts[o];
        if (*dst != NULL) {
            cli_error("simulate: --%s given twice", name);
            return CLI_EXIT_USAGE;
        }
        if (cli_option_value("simulate", argc, argv, &k, name, dst) != 0) return CLI_EXIT_USAGE;
    }
    if (side_s != NULL && cli_parse_side(side_s, &side) != 0) {
        cli_error("simulate: --side must be right or left, not \"%s\"", side_s);
        return CLI_EXIT_USAGE;
    }
    if (dof_list(dof_s != NULL ? dof_s : "ir,er", used) != 0) return CLI_EXIT_USAGE;
    if (number_list("flexion", flex_s != NULL ? flex_s : "0,30,60,90", flex, SIM_MAX_FLEXIONS,
                    &nf) != 0)
        return CLI_EXIT_USAGE;
    for (f = 0; f < nf; f++)
        if (!(flex[f] >= (double)PST_FLEXION_MIN_DEG && flex[f] <= (double)PST_FLEXION_MAX_DEG)) {
            cli_error("simulate: --flexion %g is outside [%g, %g] deg", flex[f],
                      (double)PST_FLEXION_MIN_DEG, (double)PST_FLEXION_MAX_DEG);
            return CLI_EXIT_USAGE;
        }
    if (torque_range(torq_s != NULL ? torq_s : "0.5:5:0.5", torques, &nt) != 0) {
        cli_error("simulate: --torques must be START:STOP:STEP with 0 < START <= STOP <= %g N*m, "
                  "at most %d points", (double)PST_TORQUE_MAX_NM, PST_CURVE_MAX_POINTS);
        return CLI_EXIT_USAGE;
    }
    if (noise_s != NULL && (cli_parse_double(noise_s, &noise) != CLI_NUM_OK || !(noise >= 0.0) ||
                            !(noise <= 45.0))) {
        cli_error("simulate: --noise must be degrees in [0, 45], not \"%s\"", noise_s);
        return CLI_EXIT_USAGE;
    }
    if (drop_s != NULL &&
        (cli_parse_double(drop_s, &drop) != CLI_NUM_OK || !(drop >= 0.0) || !(drop < 1.0))) {
        cli_error("simulate: --drop must be a fraction in [0, 1), not \"%s\"", drop_s);
        return CLI_EXIT_USAGE;
    }
    if (seed_s != NULL && cli_parse_uint(seed_s, UINT64_MAX, &seed) != 0) {
        cli_error("simulate: --seed must be a non-negative integer, not \"%s\"", seed_s);
        return CLI_EXIT_USAGE;
    }
    if ((pcs != NULL && pcs_arg("pcs", pcs, pc) != 0) ||
        (hpcs != NULL && pcs_arg("header-pcs", hpcs, hpc) != 0))
        return CLI_EXIT_USAGE;
    if (params != NULL) {
        if (prm_read_file(params, &set) != 0) return CLI_EXIT_DATA;
    } else {
        prm_defaults(&set);
    }
    if (pcs != NULL) {
        for (k = 0; k < PRM_PCS; k++) set.pc[k] = pc[k];
        pst_geometry_nominal(&g);
        g.wrap_diameter = set.geometry.wrap_diameter;
        set.geometry = g;
        if (prm_apply_shape(&set) != 0) return CLI_EXIT_DATA;
    }
    rc = pst_effects_apply(&set.params, &set.geometry, &fx, &p, &g);
    if (rc == PST_OK) rc = pst_capsule_init(&capsule, &p, &g, side);
    if (rc != PST_OK) {
        cli_error("simulate: the specimen with these effects: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    rng_lcg_seed(&rng, seed);
    for (d = 0; d < PST_DOF_COUNT; d++) {
        if (!used[d]) continue;
        for (f = 0; f < nf; f++) {
            pst_capsule_params pf; /* the pubofemoral engagement: a capsule per flexion */
            rc = pst_effects_params_at(&p, &fx, (pst_real)flex[f], &pf);
            if (rc == PST_OK && fx.pubofemoral != PST_R(0.0))
                rc = pst_capsule_init(&capsule, &pf, &g, side);
            if (rc == PST_OK)
                rc = pst_effects_laxity_curve(&capsule, &fx, (pst_dof)d, (pst_real)flex[f],
                                              torques, nt, ang, st);
            if (rc != PST_OK) {
                cli_error("simulate: %s at %g deg: %s", pst_dof_name((pst_dof)d), flex[f],
                          pst_strerror(rc));
                return CLI_EXIT_DATA;
            }
            for (i = 0; i < nt; i++) {
                if (st[i] != PST_OK) continue; /* not reached: the row is missing */
                rows[n].dof = d;
                rows[n].flexion_deg = (pst_real)flex[f];
                rows[n].torque_Nm = torques[i];
                rows[n].angle_deg = ang[i];
                n++;
            }
        }
    }
    /* noise in generation order, then shuffle (Fisher-Yates), then drop */
    for (i = 0; i < n; i++)
        rows[i].angle_deg = (pst_real)((double)rows[i].angle_deg + noise * rng_lcg_normal(&rng));
    for (i = n; i > 1; i--) {
        unsigned j = (unsigned)(rng_lcg_uniform(&rng) * (double)i);
        pst_observation t = rows[i - 1];
        if (j >= i) j = i - 1;
        rows[i - 1] = rows[j];
        rows[j] = t;
    }
    kept = n - (unsigned)floor(drop * (double)n);
    if (kept == 0) {
        cli_error("simulate: no rows left");
        return CLI_EXIT_DATA;
    }
    printf("# pst-measured v1\n# side=%s\n# head_diameter_mm=%.10g\n# pcs=%.10g,%.10g,%.10g,%.10g\n",
           cli_side_name(side), (double)set.geometry.wrap_diameter, hpcs ? hpc[0] : set.pc[0],
           hpcs ? hpc[1] : set.pc[1], hpcs ? hpc[2] : set.pc[2], hpcs ? hpc[3] : set.pc[3]);
    printf("dof,flexion_deg,torque_Nm,angle_deg\n");
    for (i = 0; i < kept; i++)
        printf("%s,%.10g,%.10g,%.4f\n", pst_dof_name((pst_dof)rows[i].dof),
               (double)rows[i].flexion_deg, (double)rows[i].torque_Nm, (double)rows[i].angle_deg);
    return CLI_EXIT_OK;
}
