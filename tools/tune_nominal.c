/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tune_nominal.c - offline search for the nominal attachment geometry
 * (README "Nominal specimen"). Not part of the library.
 *
 * Objective: the mean 5 N*m laxity of a Monte-Carlo population over Table 4.2
 * (pop_mc_population of the study library: the SDs of study/table4_2.h, normal
 * truncated at +-1.96 SD, fixed seed) against the six Chapter-4 population
 * means. Nelder-Mead with random restarts, fixed budget. Table 4.1 mean
 * orientations are fixed.
 *
 * The default search box is the one behind the shipped nominal: rim just
 * beyond the labrum (acetabular diameter 46-60 mm), its plane at most 10 mm
 * lateral of the head centre (the acetabulum covers about a hemisphere),
 * insertion along the intertrochanteric line (superior-inferior 30-70 mm,
 * AP 20-44 mm, centre up to 15 mm below the neck axis), dual-mobility liner
 * 38-52 mm. --wide opens every bound (rim plane up to 18 mm out, shifts to
 * +-16 mm, liner fixed at 38 mm: a larger one swallows the attachments of the
 * smaller shape-model hips).
 *
 * --constrained adds, as penalties, what the six means cannot see (always
 * printed for the start and the results):
 *   - attachment points where the capsule attaches (Radiopaedia "hip joint
 *     capsule"; Gray's femoral neck ~5 cm): origin 22-38 mm from the head
 *     centre (5-6 mm beyond the labrum; inferiorly the transverse acetabular
 *     ligament and the obturator rim), insertion 32-52 mm (the neck base, the
 *     intertrochanteric line, near the lesser trochanter below);
 *   - free flexion: the mean specimen resists flexion with less than 0.5 N*m
 *     from 0 to 90 deg at neutral ab/adduction and rotation (otherwise the
 *     search finds capsules that block flexion);
 *   - sector roles as the text reports them (Chapter 4 discussion, after
 *     Anantha Krishnan et al. 2023 and van Arkel et al. 2014): the dominant
 *     pair at 5 N*m for ER 0/90, IR 0/90, abduction 0/90, adduction 0/90 is
 *     1&2, 1&6, 1&6, 4&5, 3&4, 1&2, 1&2, 2&3; on the mean specimen the named
 *     pair must carry at least ROLE_SHARE of the sector force;
 *   - the capsule wraps the liner: at one of those eight equilibria a fibre of
 *     the dominant pair touches it (else a penalty on the clearance, mm).
 * --twist-free searches the twist over the Table 3.1 range (18.7-63.9 deg)
 * instead of fixing it at the nominal 33.5 deg.
 *
 * usage: tune_nominal [--wide] [--constrained] [--twist-free]
 *                     [offset|ratio] [trials] [restarts] [restart-seed]
 *        (ratio: the PST_PRESTRAIN_RATIO reading; the seed moves only the
 *        random restarts, the population is the same)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include "population.h"
#include "pst.h"

#define NP 12
static const char *names[NP] = {"rim_ref", "rim_perp", "rim_offset", "fem_ref", "fem_perp",
                                "fem_dist", "wrap_diam", "twist", "rim_shift_u", "rim_shift_v",
                                "fem_shift_u", "fem_shift_v"};
/* search boxes (see the header) */
static double lo[NP] = {23, 23, -2, 15, 10, 18, 38, 33.5, -8, -8, -15, -10};
static double hi[NP] = {30, 30, 10, 35, 22, 40, 52, 33.5, 8, 8, 10, 10};
static const double wide_lo[NP] = {18, 18, -5, 10, 5, 12, 38, 33.5, -16, -16, -22, -16};
static const double wide_hi[NP] = {36, 36, 18, 40, 26, 46, 38, 33.5, 16, 16, 16, 16};
static int constrained = 0;
#define RIM_MIN_MM 22.0
#define RIM_MAX_MM 38.0
#define FEM_MIN_MM 32.0
#define FEM_MAX_MM 52.0
#define FREE_FLEXION_NM 0.5
#define ROLE_SHARE 0.5
#define ROLE_WEIGHT 20.0
#define WRAP_WEIGHT 1.0
/* dof (0 ir, 1 er, 2 ad, 3 ab), flexion index (0 = 0 deg, 4 = 90 deg), the pair (1-based) */
static const int roles[8][4] = {{1, 0, 1, 2}, {1, 4, 1, 6}, {0, 0, 1, 6}, {0, 4, 4, 5},
                                {3, 0, 3, 4}, {3, 4, 1, 2}, {2, 0, 1, 2}, {2, 4, 2, 3}};
/* twist is not tuned unless --twist-free: fixed at the Table 3.1 mean (33.5 deg), the documented nominal */
/* targets: ER0, ER90, IR0, IR90, AB0, AB90 (5 N*m) and their SDs */
static const double target[6] = {25.2, 47.5, 35.7, 22.5, 32.5, 54.4};
static const double tsd[6] = {11.3, 6.1, 6.7, 20.0, 5.8, 6.1};
static const int tidx[6] = {(1 * 5 + 0) * 2 + 1, (1 * 5 + 4) * 2 + 1, (0 * 5 + 0) * 2 + 1,
                            (0 * 5 + 4) * 2 + 1, (3 * 5 + 0) * 2 + 1, (3 * 5 + 4) * 2 + 1};

static int convention = PST_PRESTRAIN_OFFSET;
static int ntrials = 40;
static pst_capsule_params *trials;
/* the population and the random restarts (pop_mc_population: the same specimens as crossed_fibres) */
static rng_xorshift rng = {RNG_XORSHIFT_SEED};

/* in-plane axes of an ellipse as the library defines them (u lateral-most, v = u x n) */
static void plane_axes(const pst_ellipse *e, double u[3], double v[3])
{
    double i = e->inclination_deg * 3.14159265358979 / 180, w = e->version_deg * 3.14159265358979 / 180;
    double n[3] = {sin(w), cos(i) * cos(w), sin(i) * cos(w)}, l;
    u[0] = -n[2] * n[0]; u[1] = -n[2] * n[1]; u[2] = 1 - n[2] * n[2];
    l = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    u[0] /= l; u[1] /= l; u[2] /= l;
    v[0] = u[1] * n[2] - u[2] * n[1]; v[1] = u[2] * n[0] - u[0] * n[2]; v[2] = u[0] * n[1] - u[1] * n[0];
}

static void make_geometry(const double *x, pst_geometry *g)
{
    pst_geometry_nominal(g);
    g->rim.semi_ref = (pst_real)x[0];
    g->rim.semi_perp = (pst_real)x[1];
    g->femoral.semi_ref = (pst_real)x[3];
    g->femoral.semi_perp = (pst_real)x[4];
    g->wrap_diameter = (pst_real)x[6];
    {
        double i = g->rim.inclination_deg * 3.14159265358979 / 180, v = g->rim.version_deg * 3.14159265358979 / 180;
        g->rim.centre[0] = (pst_real)(x[2] * sin(v));
        g->rim.centre[1] = (pst_real)(x[2] * cos(i) * cos(v));
        g->rim.centre[2] = (pst_real)(x[2] * sin(i) * cos(v));
        i = g->femoral.inclination_deg * 3.14159265358979 / 180;
        v = g->femoral.version_deg * 3.14159265358979 / 180;
        g->femoral.centre[0] = (pst_real)(x[5] * sin(v));
        g->femoral.centre[1] = (pst_real)(x[5] * cos(i) * cos(v));
        g->femoral.centre[2] = (pst_real)(x[5] * sin(i) * cos(v));
    }
    {
        double u[3], v[3];
        int k;
        plane_axes(&g->rim, u, v);
        for (k = 0; k < 3; k++) g->rim.centre[k] += (pst_real)(x[8] * u[k] + x[9] * v[k]);
        plane_axes(&g->femoral, u, v);
        for (k = 0; k < 3; k++) g->femoral.centre[k] += (pst_real)(x[10] * u[k] + x[11] * v[k]);
    }
}

static double outside(double d, double a, double b)
{
    return d < a ? a - d : (d > b ? d - b : 0.0);
}

/* smallest distance, less the liner radius, from the head centre to the
 * straight path of any fibre of sectors a, b at a pose (<= 0: it wraps) */
static double pair_clearance(const pst_capsule *cap, const pst_pose *q, int a, int b)
{
    pst_real r[9];
    double best = 1e9;
    int i, k;
    if (pst_pose_rotation(q, PST_SIDE_RIGHT, r) != PST_OK) return 1e9;
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) {
        const pst_fibre *f = &cap->fibre[i];
        double o[3], p[3], d[3], t, dd = 0, od = 0, c[3], dist = 0;
        int s = i / PST_FIBRES_PER_SECTOR;
        if (s != a && s != b) continue;
        for (k = 0; k < 3; k++) {
            o[k] = f->origin[k];
            p[k] = r[3 * k] * f->insertion[0] + r[3 * k + 1] * f->insertion[1] + r[3 * k + 2] * f->insertion[2];
            d[k] = p[k] - o[k];
            dd += d[k] * d[k];
            od += o[k] * d[k];
        }
        t = dd > 0 ? fmin(1.0, fmax(0.0, -od / dd)) : 0.0;
        for (k = 0; k < 3; k++) {
            c[k] = o[k] + t * d[k];
            dist += c[k] * c[k];
        }
        best = fmin(best, sqrt(dist) - cap->wrap_radius);
    }
    return best;
}

/* squared distance (mm, N*m) by which the geometry leaves the anatomy above */
static double anatomy_penalty(const pst_geometry *g, int verbose)
{
    pst_capsule_params p;
    pst_capsule cap;
    double pen = 0, rim_lo = 1e9, rim_hi = 0, fem_lo = 1e9, fem_hi = 0, flex_max = 0;
    int i, k, f;
    pst_capsule_params_nominal(&p);
    if (pst_capsule_init(&cap, &p, g, PST_SIDE_RIGHT) != PST_OK) return 1e9;
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) {
        double ro = 0, fi = 0;
        for (k = 0; k < 3; k++) {
            ro += (double)cap.fibre[i].origin[k] * cap.fibre[i].origin[k];
            fi += (double)cap.fibre[i].insertion[k] * cap.fibre[i].insertion[k];
        }
        ro = sqrt(ro);
        fi = sqrt(fi);
        rim_lo = fmin(rim_lo, ro); rim_hi = fmax(rim_hi, ro);
        fem_lo = fmin(fem_lo, fi); fem_hi = fmax(fem_hi, fi);
        pen += pow(outside(ro, RIM_MIN_MM, RIM_MAX_MM), 2) + pow(outside(fi, FEM_MIN_MM, FEM_MAX_MM), 2);
    }
    for (f = 0; f <= 90; f += 10) {
        pst_pose q = {0, 0, 0};
        pst_capsule_load load;
        q.flexion_deg = (pst_real)f;
        if (pst_capsule_load_at(&cap, &q, &load) != PST_OK) return 1e9;
        flex_max = fmax(flex_max, fabs((double)load.flexion_Nm));
    }
    pen += 100 * pow(outside(flex_max, 0, FREE_FLEXION_NM), 2);
    {
        pst_laxity_metrics m;
        double clearance = 1e9;
        if (pst_laxity_metrics_eval(&cap, &m) != PST_OK) return 1e9;
        for (i = 0; i < 8; i++) {
            int idx = (roles[i][0] * 5 + roles[i][1]) * 2 + 1;
            pst_real force[PST_SECTORS];
            double total = 0, share;
            pst_pose q;
            if (m.status[idx] != PST_OK) { pen += ROLE_WEIGHT; continue; }
            if (pst_dof_pose((pst_dof)roles[i][0], pst_metric_flexion_deg[roles[i][1]], m.angle_deg[idx], &q) != PST_OK ||
                pst_capsule_sector_forces(&cap, &q, force) != PST_OK) return 1e9;
            for (k = 0; k < PST_SECTORS; k++) total += force[k];
            clearance = fmin(clearance, pair_clearance(&cap, &q, roles[i][2] - 1, roles[i][3] - 1));
            share = total > 0 ? (force[roles[i][2] - 1] + force[roles[i][3] - 1]) / total : 0;
            pen += ROLE_WEIGHT * pow(outside(share, ROLE_SHARE, 1.0), 2);
            if (verbose) printf("  %s %2.0f deg: sectors %d&%d carry %3.0f %%\n",
                                pst_dof_name((pst_dof)roles[i][0]), (double)pst_metric_flexion_deg[roles[i][1]],
                                roles[i][2], roles[i][3], 100 * share);
        }
        if (verbose) {
            /* how much the bearing size matters: the metrics on a 4 mm larger sphere (printed only) */
            pst_geometry big = *g;
            pst_capsule cap2;
            pst_laxity_metrics m2;
            double ss = 0;
            int nm = 0;
            big.wrap_diameter += (pst_real)4.0;
            printf("  closest dominant-sector fibre passes %.2f mm outside the liner\n", clearance);
            if (pst_capsule_init(&cap2, &p, &big, PST_SIDE_RIGHT) == PST_OK &&
                pst_laxity_metrics_eval(&cap2, &m2) == PST_OK) {
                for (k = 0; k < PST_METRIC_COUNT; k++)
                    if (m.status[k] == PST_OK && m2.status[k] == PST_OK) {
                        double dd = (double)m.angle_deg[k] - m2.angle_deg[k];
                        ss += dd * dd;
                        nm++;
                    }
                printf("  a 4 mm larger sphere moves the mean specimen's 40 metrics by %.3f deg RMS\n",
                       nm ? sqrt(ss / nm) : 0.0);
            } else {
                printf("  a 4 mm larger sphere swallows an attachment\n");
            }
        }
        pen += WRAP_WEIGHT * pow(outside(clearance, -1e9, 0.0), 2);
    }
    if (verbose)
        printf("  origin %.1f-%.1f mm, insertion %.1f-%.1f mm from the head centre, "
               "flexion torque 0..90 deg <= %.2f N*m\n", rim_lo, rim_hi, fem_lo, fem_hi, flex_max);
    return pen;
}

/* population means of the six targets; returns the objective */
static double evaluate(const double *x, double means[6], int verbose)
{
    pst_geometry g;
    double sum[6] = {0}, obj = 0;
    int cnt[6] = {0}, t, j, bad = 0;
    for (j = 0; j < NP; j++)
        if (x[j] < lo[j] || x[j] > hi[j]) obj += 100 * pow(x[j] < lo[j] ? lo[j] - x[j] : x[j] - hi[j], 2);
    make_geometry(x, &g);
    if (constrained || verbose) { /* printed for every result; costs a capsule's 40 metrics */
        double pen = anatomy_penalty(&g, verbose);
        if (pen >= 1e9) return 1e9;
        if (constrained) obj += pen;
    }
    for (t = 0; t < ntrials; t++) {
        pst_capsule cap;
        pst_laxity_metrics m;
        pst_capsule_params p = trials[t];
        p.twist_deg = (pst_real)x[7];
        if (pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT) != PST_OK) return 1e9;
        if (pst_laxity_metrics_eval(&cap, &m) != PST_OK) return 1e9;
        for (j = 0; j < 6; j++) {
            if (m.status[tidx[j]] == PST_OK) {
                sum[j] += m.angle_deg[tidx[j]];
                cnt[j]++;
            } else {
                bad++;
            }
        }
    }
    for (j = 0; j < 6; j++) {
        means[j] = cnt[j] ? sum[j] / cnt[j] : 999;
        /* within one SD is required, within 3 degrees is the aim */
        obj += 4.0 * pow((means[j] - target[j]) / tsd[j], 2) + pow((means[j] - target[j]) / 3.0, 2);
    }
    obj += 5.0 * bad; /* every metric must be reached */
    if (verbose) {
        printf("  geometry:");
        for (j = 0; j < NP; j++) printf(" %s=%.2f", names[j], x[j]);
        printf("\n  ER0 %.1f (25.2)  ER90 %.1f (47.5)  IR0 %.1f (35.7)  IR90 %.1f (22.5)  AB0 %.1f (32.5)  AB90 %.1f (54.4)  unreached %d  obj %.3f\n",
               means[0], means[1], means[2], means[3], means[4], means[5], bad, obj);
    }
    return obj;
}

static void nelder_mead(double *x0, double step, int iters)
{
    double s[NP + 1][NP], f[NP + 1], m[6];
    int i, j, it;
    for (i = 0; i <= NP; i++) {
        memcpy(s[i], x0, sizeof(double) * NP);
        if (i > 0) s[i][i - 1] += step * (hi[i - 1] - lo[i - 1]);
        f[i] = evaluate(s[i], m, 0);
    }
    for (it = 0; it < iters; it++) {
        int w = 0, b = 0;
        double c[NP] = {0}, xr[NP], fr;
        for (i = 0; i <= NP; i++) {
            if (f[i] > f[w]) w = i;
            if (f[i] < f[b]) b = i;
        }
        for (i = 0; i <= NP; i++)
            if (i != w)
                for (j = 0; j < NP; j++) c[j] += s[i][j] / NP;
        for (j = 0; j < NP; j++) xr[j] = c[j] + (c[j] - s[w][j]);
        fr = evaluate(xr, m, 0);
        if (fr < f[b]) {
            double xe[NP], fe;
            for (j = 0; j < NP; j++) xe[j] = c[j] + 2 * (c[j] - s[w][j]);
            fe = evaluate(xe, m, 0);
            if (fe < fr) { memcpy(s[w], xe, sizeof xe); f[w] = fe; }
            else { memcpy(s[w], xr, sizeof xr); f[w] = fr; }
        } else {
            int second = 0;
            for (i = 0; i <= NP; i++) if (i != w && f[i] > fr) second = 1;
            if (second) { memcpy(s[w], xr, sizeof xr); f[w] = fr; }
            else {
                double xc[NP], fc;
                for (j = 0; j < NP; j++) xc[j] = c[j] + 0.5 * (s[w][j] - c[j]);
                fc = evaluate(xc, m, 0);
                if (fc < f[w]) { memcpy(s[w], xc, sizeof xc); f[w] = fc; }
                else {
                    for (i = 0; i <= NP; i++) if (i != b) {
                        for (j = 0; j < NP; j++) s[i][j] = s[b][j] + 0.5 * (s[i][j] - s[b][j]);
                        f[i] = evaluate(s[i], m, 0);
                    }
                }
            }
        }
    }
    {
        int b = 0;
        for (i = 0; i <= NP; i++) if (f[i] < f[b]) b = i;
        memcpy(x0, s[b], sizeof(double) * NP);
    }
}

int main(int argc, char **argv)
{
    /* start: the shipped nominal (pst_geometry_nominal) */
    double x[NP] = {29.9, 30.0, 10, 28.0, 10.0, 33.3, 38, 33.5, -8, 4.3, -11.1, -1.3}, m[6], best[NP], fbest = 1e30;
    int start, restarts = 6, a = 1;
    for (; a < argc && strncmp(argv[a], "--", 2) == 0; a++) {
        if (strcmp(argv[a], "--wide") == 0) {
            memcpy(lo, wide_lo, sizeof lo);
            memcpy(hi, wide_hi, sizeof hi);
        } else if (strcmp(argv[a], "--constrained") == 0) {
            constrained = 1;
        } else if (strcmp(argv[a], "--twist-free") == 0) {
            lo[7] = 18.7;
            hi[7] = 63.9;
        } else {
            fprintf(stderr, "tune_nominal: unknown option %s\n", argv[a]);
            return 2;
        }
    }
    argc -= a - 1;
    argv += a - 1;
    if (argc > 1 && strcmp(argv[1], "ratio") == 0) convention = PST_PRESTRAIN_RATIO;
    if (argc > 2) ntrials = atoi(argv[2]);
    trials = calloc((size_t)ntrials, sizeof *trials);
    pop_mc_population(&rng, ntrials, convention, trials);
    printf("start:\n");
    evaluate(x, m, 1);
    if (argc > 3) restarts = atoi(argv[3]);
    if (argc > 4) rng.s ^= (uint64_t)strtoull(argv[4], NULL, 10) * UINT64_C(0x9E3779B97F4A7C15);
    for (start = 0; start < restarts; start++) {
        double f;
        int j;
        if (start > 0) {
            /* a random start that builds a capsule (most of the box does not) */
            int tries = 0;
            do {
                for (j = 0; j < NP; j++) x[j] = lo[j] + (hi[j] - lo[j]) * rng_xorshift_uniform(&rng);
            } while (evaluate(x, m, 0) >= 1e9 && ++tries < 1000);
        }
        nelder_mead(x, 0.2, 250);
        nelder_mead(x, 0.05, 250);
        printf("restart %d:\n", start);
        f = evaluate(x, m, 1);
        if (f < fbest) { fbest = f; memcpy(best, x, sizeof best); }
        fflush(stdout);
    }
    printf("best:\n");
    evaluate(best, m, 1);
    free(trials);
    return 0;
}
