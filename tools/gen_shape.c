/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * gen_shape.c - the attachment-site shape model: a cohort of hips (the
 * documented synthetic one, or a real one from a CSV file), PCA of the
 * 2 x 360 x 3 node coordinates, and the generated table tables/shape_modes.c.
 *
 *   gen_shape --synthetic [--seed N] [--cohort-out FILE] --out tables/shape_modes.c
 *   gen_shape --cohort FILE --out FILE
 *
 * Cohort CSV (what a lab with segmented CTs provides), one node per row:
 *   # comment lines allowed
 *   hip,site,node,x_mm,y_mm,z_mm
 *   <hip id: any token without commas>,rim|femoral,<0..359>,x,y,z
 * Right-hip coordinates (pelvis frame for the rim, femur frame for the
 * intertrochanteric ellipse; x anterior, y superior, z lateral, origin at the
 * head centre; mirror left hips z -> -z first). Node 0 is the most superior
 * point, 360 nodes equally spaced in the ellipse parameter, increasing from the
 * lateral side towards anterior. Every hip needs all 720 nodes exactly once.
 *
 * THE SYNTHETIC COHORT (what the shipped table is made of). No CT data comes
 * with the dissertation, so 156 hips are built as
 *     X_i = mean + sum_j z_ij D_j + sum_k y_ik r_k
 * where
 *   - mean: the nominal specimen's ellipses (pst_geometry_nominal; Table 4.1
 *     mean orientations, sizes/positions from tools/tune_nominal.c);
 *   - D_1..D_4: four designed displacement fields per unit score with the
 *     meanings Chapter 4 gives the PCs:
 *       PC1 overall capsule size (both ellipses scaled 8 % per SD: a 60 mm rim
 *           +-4.8 mm, in line with the mm-scale footprint SDs Tamaki et al. 2020
 *           report, 1.1-4.1 mm) with acetabular version;
 *       PC2 antero-posterior (x) translation of the intertrochanteric crest;
 *       PC3 supero-inferior (y) translation of the crest;
 *       PC4 rim scaling against crest scaling, with rim version;
 *     plus, on each ellipse, tilts about its two in-plane axes and in-plane /
 *     out-of-plane bends whose amplitudes are SOLVED (Newton) so that the ellipses
 *     fitted at +-2 SD reproduce Table 4.1 exactly and the variances give the
 *     fractions 36.8/18.0/13.0/9.1 %. The D_j are Gram-Schmidt orthogonalised
 *     inside that solve, so PCA returns them as its leading modes.
 *   - r_k: 48 random smooth deformations (Fourier orders 2-6 of each ellipse),
 *     orthogonal to the D_j and to each other, sharing the remaining 23.1 % of
 *     the variance equally (each 0.48 %, far below PC4).
 *   - scores z (156 x 4) and y (156 x 48): seeded normal draws, centred and
 *     orthogonalised so the sample covariance is exactly sum_j D_j D_j^T + sum_k
 *     w_k r_k r_k^T.
 * So the match with Table 4.1 and the variance fractions is BY CONSTRUCTION of
 * this cohort; it says nothing about real anatomy. PCA method: Sarkalkan et al.
 * 2014 (as cited by the dissertation); angle conventions: pst_ellipse.
 *
 * PCA: subspace iteration (block of 8) on the sample covariance X_c^T X_c/(n-1),
 * Rayleigh-Ritz by cyclic Jacobi, until the leading 4 eigenvalues change by
 * < 1e-13 relatively (at most 2000 iterations). Sign of each mode: its
 * largest-magnitude coordinate is positive. The table stores the mean and each
 * mode times its SD (displacement per unit score). Needs the double build.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pst.h"
#include "strnum.h"
#include "population.h"

#ifdef PST_REAL_FLOAT
#error "gen_shape writes the tables from the double build"
#endif

#define NODES PST_SHAPE_NODES
#define DIM (PST_SHAPE_SITES * NODES * 3)
#define MODES PST_SHAPE_MODES
#define COHORT 156
#define RESID 48
#define BLOCK 8
#define PI 3.14159265358979323846

static const double target_fraction[MODES] = {0.368, 0.180, 0.130, 0.091};
/* Table 4.1: [pc][+2SD, -2SD][rim incl, rim version, femoral incl, femoral version] */
static const double table41[MODES][2][4] = {
    {{138.5, 20.7, 127.2, 0.0}, {137.5, 16.6, 122.5, 0.0}},
    {{138.0, 17.7, 123.3, 0.0}, {137.8, 19.4, 125.0, 0.0}},
    {{136.6, 14.4, 124.4, 0.0}, {138.9, 22.7, 123.9, 0.0}},
    {{137.5, 21.7, 124.4, 0.0}, {137.4, 15.6, 124.0, 0.0}},
};
#define SIZE_PER_SD 0.08  /* PC1: fractional scale per SD */

static void die(const char *msg)
{
    fprintf(stderr, "gen_shape: %s\n", msg);
    exit(1);
}

static double *alloc(size_t n)
{
    double *p = calloc(n, sizeof *p);
    if (p == NULL) die("out of memory");
    return p;
}

static double dot(const double *a, const double *b, size_t n)
{
    double s = 0;
    size_t i;
    for (i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}

static void axpy(double *y, double a, const double *x, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) y[i] += a * x[i];
}

/* ---- the mean shape and the elementary displacement fields ---- */
typedef struct site_frame {
    double c[3], n[3], u[3], v[3], a, b, t0;
} site_frame;

static site_frame frame_of(const pst_ellipse *e)
{
    site_frame f;
    int k;
    if (pst_ellipse_frame(e, f.n, f.u, f.v) != PST_OK) die("nominal ellipse has no frame");
    for (k = 0; k < 3; k++) f.c[k] = e->centre[k];
    f.a = e->semi_ref;
    f.b = e->semi_perp;
    /* most superior point: maximise y = a cos t u_y + b sin t v_y */
    f.t0 = atan2(f.b * f.v[1], f.a * f.u[1]);
    return f;
}

static double node_t(const site_frame *f, int i) { return f->t0 + 2.0 * PI * i / NODES; }

enum field {
    F_SCALE, F_TILT_U, F_TILT_V, F_BEND_IN_U, F_BEND_IN_V, F_BEND_OUT_U, F_BEND_OUT_V,
    F_TX, F_TY, F_TZ, F_COUNT
};

/* Elementary field on one site, per unit coefficient, written into x (DIM). */
static void field(const site_frame *f, int site, enum field which, double *x)
{
    int i, k;
    for (i = 0; i < NODES; i++) {
        double t = node_t(f, i), al = f->a * cos(t), be = f->b * sin(t), d[3] = {0, 0, 0};
        double cu = 0.5 * cos(2.0 * t), sv = 0.5 * sin(2.0 * t);
        for (k = 0; k < 3; k++) {
            switch (which) {
            case F_SCALE: d[k] = al * f->u[k] + be * f->v[k]; break;
            case F_TILT_U: d[k] = be * f->n[k]; break;
            case F_TILT_V: d[k] = al * f->n[k]; break;
            /* bends: cos 2t / sin 2t shapes, so the u pair and the v pair are
             * uncorrelated and each in-plane bend couples only with its own
             * out-of-plane bend (a second-order tilt, even in the score) */
            case F_BEND_IN_U: d[k] = cu * f->a * f->u[k]; break;
            case F_BEND_IN_V: d[k] = sv * f->b * f->v[k]; break;
            case F_BEND_OUT_U: d[k] = cu * f->a * f->n[k]; break;
            case F_BEND_OUT_V: d[k] = sv * f->b * f->n[k]; break;
            case F_TX: d[k] = k == 0; break;
            case F_TY: d[k] = k == 1; break;
            case F_TZ: d[k] = k == 2; break;
            default: break;
            }
            x[(site * NODES + i) * 3 + k] += d[k];
        }
    }
}

typedef struct design {
    site_frame f[2];
    double mean[DIM];
    double elem[2][F_COUNT][DIM];
} design;

static void make_design(design *d)
{
    pst_geometry g;
    int s, i, k, w;
    pst_geometry_nominal(&g);
    d->f[0] = frame_of(&g.rim);
    d->f[1] = frame_of(&g.femoral);
    for (s = 0; s < 2; s++) {
        for (i = 0; i < NODES; i++) {
            double t = node_t(&d->f[s], i);
            for (k = 0; k < 3; k++)
                d->mean[(s * NODES + i) * 3 + k] = d->f[s].c[k] + d->f[s].a * cos(t) * d->f[s].u[k] +
                                                   d->f[s].b * sin(t) * d->f[s].v[k];
        }
        for (w = 0; w < F_COUNT; w++) {
            memset(d->elem[s][w], 0, sizeof d->elem[s][w]);
            field(&d->f[s], s, (enum field)w, d->elem[s][w]);
        }
    }
}

/* Unknowns: per mode and site the tilts about u and v (16); four bend
 * amplitudes where Table 4.1's +-2 SD values are asymmetric about the mean
 * beyond what tilts give (PC1 femoral inclination +0.75, PC4 rim inclination
 * -0.45, and PC1 rim version and inclination, whose small asymmetries grow to
 * ~0.3-0.5 once PC1's own 8 % scaling is accounted for); every other asymmetry
 * is <= 0.15 and left to the least-squares fit; the meaning amplitudes of
 * PC2..PC4 (3). */
#define UNKNOWNS (MODES * 2 * 2 + 4 + 3)
#define TARGETS (MODES * 2 * 4 + 3)
#define X_BEND 16
#define X_MEANING 20

/* A bend pair: in-plane bend along u (cos 2t) or v (sin 2t) and the
 * out-of-plane bend of the same shape (amplitudes amp * BEND_SPLIT and
 * sign * amp / BEND_SPLIT): a
 * second-order tilt (towards u, resp. v) of about sign*amp^2/4 radians at unit
 * score, even in the score. */
#define BEND_SPLIT 2.0 /* in-plane part x2, out-of-plane part /2: keeps the plane
                          * well defined out to +-3 SD on the narrow femoral ellipse */
static void add_bend(double *m, const design *d, int site, int along_v, double amp, double sign)
{
    axpy(m, BEND_SPLIT * amp, d->elem[site][along_v ? F_BEND_IN_V : F_BEND_IN_U], DIM);
    axpy(m, sign * amp / BEND_SPLIT, d->elem[site][along_v ? F_BEND_OUT_V : F_BEND_OUT_U], DIM);
}

static void build_modes(const design *d, const double *x, double modes[MODES][DIM])
{
    int j, s, k;
    for (j = 0; j < MODES; j++) {
        double *m = modes[j];
        memset(m, 0, sizeof modes[j]);
        switch (j) {
        case 0:
            axpy(m, SIZE_PER_SD, d->elem[0][F_SCALE], DIM);
            axpy(m, SIZE_PER_SD, d->elem[1][F_SCALE], DIM);
            add_bend(m, d, 1, 0, x[X_BEND], 1.0);
            add_bend(m, d, 0, 1, x[X_BEND + 2], -1.0);
            add_bend(m, d, 0, 0, x[X_BEND + 3], 1.0);
            break;
        case 1: axpy(m, x[X_MEANING], d->elem[1][F_TX], DIM); break;
        case 2: axpy(m, x[X_MEANING + 1], d->elem[1][F_TY], DIM); break;
        default:
            axpy(m, x[X_MEANING + 2], d->elem[0][F_SCALE], DIM);
            axpy(m, -x[X_MEANING + 2], d->elem[1][F_SCALE], DIM);
            add_bend(m, d, 0, 0, x[X_BEND + 1], -1.0);
            break;
        }
        for (s = 0; s < 2; s++) {
            const double *p = x + (j * 2 + s) * 2;
            axpy(m, p[0], d->elem[s][F_TILT_U], DIM);
            axpy(m, p[1], d->elem[s][F_TILT_V], DIM);
        }
        /* Gram-Schmidt against the earlier modes, keeping this mode's scale */
        for (k = 0; k < j; k++) axpy(m, -dot(m, modes[k], DIM) / dot(modes[k], modes[k], DIM), modes[k], DIM);
    }
}

/* Fitted orientation of mean + c * mode: rim incl, rim version, fem incl, fem version. */
static int fit_failed; /* set when a fit fails (the offline tool's only mutable global) */

static void orientation(const double *mean, const double *mode, double c, double out[4])
{
    pst_real nodes[NODES][3];
    pst_ellipse e;
    int s, i, k;
    for (s = 0; s < 2; s++) {
        for (i = 0; i < NODES; i++)
            for (k = 0; k < 3; k++) {
                size_t at = (size_t)(s * NODES + i) * 3 + (size_t)k;
                nodes[i][k] = mean[at] + c * (mode ? mode[at] : 0.0);
            }
        if (pst_ellipse_fit((const pst_real(*)[3])nodes, NODES, &e) != PST_OK) {
            fit_failed = 1;
            e.inclination_deg = e.version_deg = 1e3;
        }
        out[2 * s] = e.inclination_deg;
        out[2 * s + 1] = e.version_deg;
    }
}

static void residual(const design *d, const double *x, double *r)
{
    static double modes[MODES][DIM];
    double var[MODES], o[4], total;
    int j, q, k, at = 0;
    build_modes(d, x, modes);
    for (j = 0; j < MODES; j++) {
        for (q = 0; q < 2; q++) {
            orientation(d->mean, modes[j], q == 0 ? 2.0 : -2.0, o);
            for (k = 0; k < 4; k++) r[at++] = o[k] - table41[j][q][k];
        }
        var[j] = dot(modes[j], modes[j], DIM);
    }
    total = var[0] / target_fraction[0];
    for (j = 1; j < MODES; j++) r[at++] = 100.0 * (var[j] / total - target_fraction[j]);
}

static int trial_ok(const design *d, const double *x, double *r)
{
    fit_failed = 0;
    residual(d, x, r);
    return !fit_failed;
}

/* Gaussian elimination with partial pivoting, a (n x n) overwritten. */
static int solve(double *a, double *b, int n)
{
    int i, j, k;
    for (k = 0; k < n; k++) {
        int p = k;
        for (i = k + 1; i < n; i++)
            if (fabs(a[i * n + k]) > fabs(a[p * n + k])) p = i;
        if (a[p * n + k] == 0.0) return -1;
        if (p != k) {
            for (j = 0; j < n; j++) {
                double t = a[k * n + j];
                a[k * n + j] = a[p * n + j];
                a[p * n + j] = t;
            }
            { double t = b[k]; b[k] = b[p]; b[p] = t; }
        }
        for (i = k + 1; i < n; i++) {
            double f = a[i * n + k] / a[k * n + k];
            for (j = k; j < n; j++) a[i * n + j] -= f * a[k * n + j];
            b[i] -= f * b[k];
        }
    }
    for (k = n - 1; k >= 0; k--) {
        for (j = k + 1; j < n; j++) b[k] -= a[k * n + j] * b[j];
        b[k] /= a[k * n + k];
    }
    return 0;
}

/* residual(), or 0 when a trial design leaves pst_ellipse's ranges */
static int trial_ok(const design *d, const double *x, double *r);

static void solve_design(const design *d, double *x)
{
    /* Newton with a forward-difference Jacobian and backtracking */
    double r[TARGETS], r2[TARGETS], g[UNKNOWNS], *jac = alloc(TARGETS * UNKNOWNS);
    double *jtj = alloc(UNKNOWNS * UNKNOWNS);
    int it, i, k;
    memset(x, 0, UNKNOWNS * sizeof *x);
    x[X_BEND] = x[X_BEND + 1] = x[X_BEND + 2] = x[X_BEND + 3] = 0.1; /* starting guesses */
    x[X_MEANING] = 1.8; /* mm per SD */
    x[X_MEANING + 1] = 1.5;
    x[X_MEANING + 2] = -0.03; /* rim shrinks, crest grows at +SD (keeps PC4's sign rule) */
    for (it = 0; it < 50; it++) {
        double norm;
        residual(d, x, r);
        norm = sqrt(dot(r, r, TARGETS));
        fprintf(stderr, "  design Gauss-Newton %2d: |r| = %.6e\n", it, norm);
        for (k = 0; k < UNKNOWNS; k++) {
            double h = 1e-7, keep = x[k];
            x[k] = keep + h;
            residual(d, x, r2);
            x[k] = keep;
            for (i = 0; i < TARGETS; i++) jac[i * UNKNOWNS + k] = (r2[i] - r[i]) / h;
        }
        /* normal equations of the small least-squares step (21 unknowns) */
        for (i = 0; i < UNKNOWNS; i++) {
            int q, t;
            g[i] = 0;
            for (t = 0; t < TARGETS; t++) g[i] -= jac[t * UNKNOWNS + i] * r[t];
            for (q = 0; q < UNKNOWNS; q++) {
                double sum = 0;
                for (t = 0; t < TARGETS; t++) sum += jac[t * UNKNOWNS + i] * jac[t * UNKNOWNS + q];
                jtj[i * UNKNOWNS + q] = sum;
            }
        }
        if (solve(jtj, g, UNKNOWNS) != 0) die("design Jacobian singular");
        memcpy(r, g, sizeof g);
        {
            /* backtracking: halve the step until |r| decreases */
            double trial[UNKNOWNS], f = 1.0;
            int half;
            for (half = 0; half < 30; half++, f *= 0.5) {
                for (i = 0; i < UNKNOWNS; i++) trial[i] = x[i] + f * r[i];
                if (trial_ok(d, trial, r2) && sqrt(dot(r2, r2, TARGETS)) < norm * (1 - 1e-12)) break;
            }
            if (half == 30) break; /* converged: no step improves the fit */
            memcpy(x, trial, sizeof trial);
        }
    }
    residual(d, x, r);
    fprintf(stderr, "  design residuals (deg; last three: variance-fraction points):");
    for (i = 0; i < TARGETS; i++) fprintf(stderr, "%s%.3f", i % 8 ? " " : "\n    ", r[i]);
    fprintf(stderr, "\n");
    free(jac);
    free(jtj);
}

/* ---- synthetic cohort ---- */
static double normal(rng_xoshiro *rng)
{
    double u = rng_xoshiro_uniform(rng);
    while (u <= 0.0) u = rng_xoshiro_uniform(rng);
    return pop_norm_quantile(u);
}

/* Columns (length n, stride 1, ncol of them) centred and orthogonalised in
 * order against `fixed` earlier columns too; each scaled to norm^2 = n - 1. */
static void orthonormal_scores(double *cols, int ncol, int n)
{
    int c, k, i;
    for (c = 0; c < ncol; c++) {
        double *x = cols + (size_t)c * n, m = 0, s;
        for (i = 0; i < n; i++) m += x[i];
        for (i = 0; i < n; i++) x[i] -= m / n;
        for (k = 0; k < c; k++) axpy(x, -dot(x, cols + (size_t)k * n, n) / (n - 1.0), cols + (size_t)k * n, n);
        s = sqrt(dot(x, x, n) / (n - 1.0));
        for (i = 0; i < n; i++) x[i] /= s;
    }
}

static double *synthetic_cohort(const design *d, const double modes[MODES][DIM], uint64_t seed)
{
    double *X = alloc((size_t)COHORT * DIM), *scores = alloc((size_t)(MODES + RESID) * COHORT);
    double *resid = alloc((size_t)RESID * DIM), total = 0, w;
    rng_xoshiro rng;
    int j, k, i, h, s;
    rng_xoshiro_seed(&rng, seed);
    /* the design gives PC1 36.8 % of the total; the rest beyond PC4 is residual */
    total = dot(modes[0], modes[0], DIM) / target_fraction[0];
    w = (1.0 - target_fraction[0] - target_fraction[1] - target_fraction[2] - target_fraction[3]) *
        total / RESID;
    /* residual fields: random Fourier orders 2..6 along u, v, n of one site
     * (30 dimensions per site, so the 24 fields per site stay independent) */
    for (k = 0; k < RESID; k++) {
        double *r = resid + (size_t)k * DIM, coef[5][3][2];
        const site_frame *f;
        s = k % 2;
        f = &d->f[s];
        for (h = 0; h < 5; h++)
            for (j = 0; j < 3; j++) {
                coef[h][j][0] = normal(&rng);
                coef[h][j][1] = normal(&rng);
            }
        for (i = 0; i < NODES; i++) {
            double t = node_t(f, i);
            for (h = 0; h < 5; h++) {
                double cc = cos((h + 2) * t), ss = sin((h + 2) * t);
                int q;
                for (q = 0; q < 3; q++) {
                    double amp = coef[h][0][0] * cc + coef[h][0][1] * ss;
                    double bmp = coef[h][1][0] * cc + coef[h][1][1] * ss;
                    double nmp = coef[h][2][0] * cc + coef[h][2][1] * ss;
                    r[(s * NODES + i) * 3 + q] += amp * f->u[q] + bmp * f->v[q] + nmp * f->n[q];
                }
            }
        }
        for (j = 0; j < MODES; j++) axpy(r, -dot(r, modes[j], DIM) / dot(modes[j], modes[j], DIM), modes[j], DIM);
        for (j = 0; j < k; j++) axpy(r, -dot(r, resid + (size_t)j * DIM, DIM), resid + (size_t)j * DIM, DIM);
        {
            double nr = sqrt(dot(r, r, DIM));
            for (i = 0; i < DIM; i++) r[i] /= nr;
        }
    }
    for (k = 0; k < MODES + RESID; k++)
        for (i = 0; i < COHORT; i++) scores[(size_t)k * COHORT + i] = normal(&rng);
    orthonormal_scores(scores, MODES + RESID, COHORT);
    for (i = 0; i < COHORT; i++) {
        double *x = X + (size_t)i * DIM;
        memcpy(x, d->mean, sizeof d->mean);
        for (j = 0; j < MODES; j++) axpy(x, scores[(size_t)j * COHORT + i], modes[j], DIM);
        for (k = 0; k < RESID; k++)
            axpy(x, sqrt(w) * scores[(size_t)(MODES + k) * COHORT + i], resid + (size_t)k * DIM, DIM);
    }
    free(scores);
    free(resid);
    return X;
}

/* ---- cohort CSV ---- */
static void write_cohort(const char *path, const double *X, int n)
{
    FILE *f = fopen(path, "w");
    int i, s, k;
    if (f == NULL) die("cannot write the cohort file");
    fprintf(f, "# synthetic attachment-site cohort (tools/gen_shape.c --synthetic): NOT anatomy\n");
    fprintf(f, "hip,site,node,x_mm,y_mm,z_mm\n");
    for (i = 0; i < n; i++)
        for (s = 0; s < 2; s++)
            for (k = 0; k < NODES; k++) {
                const double *p = X + (size_t)i * DIM + (size_t)(s * NODES + k) * 3;
                fprintf(f, "S%03d,%s,%d,%.9g,%.9g,%.9g\n", i + 1, s ? "femoral" : "rim", k, p[0], p[1], p[2]);
            }
    if (fclose(f) != 0) die("error writing the cohort file");
}

/* The cohort file's limits: lines of at most 510 bytes, 64 MiB in all; a
 * UTF-8 byte-order mark and CRLF line ends are accepted; a read error is an error. */
#define COHORT_MAX_BYTES (64 * 1024 * 1024)

static double *read_cohort(const char *path, int *n_out)
{
    FILE *f = fopen(path, "r");
    char line[512], prev[64] = "", *tok[6];
    double *X = NULL;
    unsigned char *seen = NULL;
    int n = 0, cap = 0, lineno = 0, header = 0;
    size_t bytes = 0;
    if (f == NULL) {
        fprintf(stderr, "gen_shape: %s: %s\n", path, strerror(errno));
        exit(1);
    }
    while (fgets(line, sizeof line, f)) { /* bound: COHORT_MAX_BYTES of input */
        int nt = 0, node, site, k;
        char *p = line, *end;
        lineno++;
        bytes += strlen(line);
        if (bytes > COHORT_MAX_BYTES) {
            fprintf(stderr, "gen_shape: %s:%d: file larger than %d bytes\n", path, lineno, COHORT_MAX_BYTES);
            exit(1);
        }
        if (strchr(line, '\n') == NULL && !feof(f)) {
            fprintf(stderr, "gen_shape: %s:%d: line longer than %d bytes\n", path, lineno, (int)sizeof line - 2);
            exit(1);
        }
        if (lineno == 1 && memcmp(line, "\xEF\xBB\xBF", 3) == 0) memmove(line, line + 3, strlen(line + 3) + 1);
        line[strcspn(line, "\r\n")] = 0;
        if (line[0] == '#' || line[0] == 0) continue;
        if (!header) {
            if (strcmp(line, "hip,site,node,x_mm,y_mm,z_mm") != 0) {
                fprintf(stderr, "gen_shape: %s:%d: expected header hip,site,node,x_mm,y_mm,z_mm\n", path, lineno);
                exit(1);
            }
            header = 1;
            continue;
        }
        while (nt < 6) {
            tok[nt++] = p;
            p = strchr(p, ',');
            if (p == NULL) break;
            *p++ = 0;
        }
        if (nt != 6 || p != NULL) {
            fprintf(stderr, "gen_shape: %s:%d: expected 6 fields\n", path, lineno);
            exit(1);
        }
        if (tok[0][0] == 0 || strlen(tok[0]) >= sizeof prev) {
            fprintf(stderr, "gen_shape: %s:%d: field hip: empty or too long\n", path, lineno);
            exit(1);
        }
        if (strcmp(tok[0], prev) != 0) {
            if (n > 0) {
                for (k = 0; k < 2 * NODES; k++)
                    if (!seen[(size_t)(n - 1) * 2 * NODES + k]) {
                        fprintf(stderr, "gen_shape: %s:%d: hip %s lacks %s node %d\n", path, lineno, prev,
                                k < NODES ? "rim" : "femoral", k % NODES);
                        exit(1);
                    }
            }
            if (n == cap) {
                cap = cap ? 2 * cap : 64;
                X = realloc(X, (size_t)cap * DIM * sizeof *X);
                seen = realloc(seen, (size_t)cap * 2 * NODES);
                if (X == NULL || seen == NULL) die("out of memory");
            }
            memset(seen + (size_t)n * 2 * NODES, 0, 2 * NODES);
            strcpy(prev, tok[0]);
            n++;
        }
        if (strcmp(tok[1], "rim") == 0) site = 0;
        else if (strcmp(tok[1], "femoral") == 0) site = 1;
        else {
            fprintf(stderr, "gen_shape: %s:%d: field site: '%s' is not rim or femoral\n", path, lineno, tok[1]);
            exit(1);
        }
        errno = 0;
        node = (int)strtol(tok[2], &end, 10);
        if (*tok[2] == 0 || *end != 0 || errno || node < 0 || node >= NODES) {
            fprintf(stderr, "gen_shape: %s:%d: field node: '%s' is not in 0..359\n", path, lineno, tok[2]);
            exit(1);
        }
        if (seen[(size_t)(n - 1) * 2 * NODES + site * NODES + node]++) {
            fprintf(stderr, "gen_shape: %s:%d: hip %s %s node %d given twice\n", path, lineno, prev, tok[1], node);
            exit(1);
        }
        for (k = 0; k < 3; k++) {
            double v;
            static const char *const name[3] = {"x_mm", "y_mm", "z_mm"};
            if (strnum_double(tok[3 + k], &v) != STRNUM_OK) {
                fprintf(stderr, "gen_shape: %s:%d: field %s: '%s' is not a finite number\n", path, lineno,
                        name[k], tok[3 + k]);
                exit(1);
            }
            X[(size_t)(n - 1) * DIM + (size_t)(site * NODES + node) * 3 + (size_t)k] = v;
        }
    }
    if (ferror(f)) {
        fprintf(stderr, "gen_shape: %s:%d: read error\n", path, lineno);
        exit(1);
    }
    fclose(f);
    if (!header) die("cohort file has no header");
    if (n < MODES + 2) die("cohort needs at least 6 hips");
    {
        int k;
        for (k = 0; k < 2 * NODES; k++)
            if (!seen[(size_t)(n - 1) * 2 * NODES + k]) {
                fprintf(stderr, "gen_shape: %s: hip %s lacks %s node %d\n", path, prev,
                        k < NODES ? "rim" : "femoral", k % NODES);
                exit(1);
            }
    }
    free(seen);
    *n_out = n;
    return X;
}

/* ---- PCA ---- */
/* Cyclic Jacobi on a symmetric m x m matrix a (overwritten), eigenvectors in
 * the columns of v, eigenvalues on a's diagonal. */
static void jacobi(double *a, double *v, int m)
{
    int sweep, p, q, k;
    for (p = 0; p < m; p++)
        for (q = 0; q < m; q++) v[p * m + q] = p == q;
    for (sweep = 0; sweep < 100; sweep++) {
        double off = 0;
        for (p = 0; p < m; p++)
            for (q = p + 1; q < m; q++) off += a[p * m + q] * a[p * m + q];
        if (off < 1e-300) break;
        for (p = 0; p < m; p++)
            for (q = p + 1; q < m; q++) {
                double th, t, c, s;
                if (a[p * m + q] == 0) continue;
                th = (a[q * m + q] - a[p * m + p]) / (2 * a[p * m + q]);
                t = 1 / (fabs(th) + sqrt(th * th + 1));
                if (th < 0) t = -t;
                c = 1 / sqrt(t * t + 1);
                s = t * c;
                for (k = 0; k < m; k++) {
                    double akp = a[k * m + p], akq = a[k * m + q];
                    a[k * m + p] = c * akp - s * akq;
                    a[k * m + q] = s * akp + c * akq;
                }
                for (k = 0; k < m; k++) {
                    double apk = a[p * m + k], aqk = a[q * m + k];
                    a[p * m + k] = c * apk - s * aqk;
                    a[q * m + k] = s * apk + c * aqk;
                }
                for (k = 0; k < m; k++) {
                    double vkp = v[k * m + p], vkq = v[k * m + q];
                    v[k * m + p] = c * vkp - s * vkq;
                    v[k * m + q] = s * vkp + c * vkq;
                }
            }
    }
}

typedef struct pca_result {
    double mean[DIM];
    double mode[MODES][DIM]; /* unit vectors */
    double var[MODES], total;
    int iterations;
} pca_result;

/* y = C x with C = Xc^T Xc / (n - 1), Xc the centred rows of X */
static void cov_apply(const double *X, const double *mean, int n, const double *x, double *y, double *tmp)
{
    int i, k;
    memset(y, 0, DIM * sizeof *y);
    for (i = 0; i < n; i++) {
        const double *r = X + (size_t)i * DIM;
        double s = 0;
        for (k = 0; k < DIM; k++) tmp[k] = r[k] - mean[k];
        s = dot(tmp, x, DIM);
        axpy(y, s / (n - 1.0), tmp, DIM);
    }
}

static void pca(const double *X, int n, pca_result *out)
{
    double *Q = alloc((size_t)BLOCK * DIM), *W = alloc((size_t)BLOCK * DIM), *tmp = alloc(DIM);
    double h[BLOCK * BLOCK], v[BLOCK * BLOCK], prev[MODES] = {0};
    rng_xoshiro rng;
    int i, k, j, it, order[BLOCK];
    memset(out->mean, 0, sizeof out->mean);
    for (i = 0; i < n; i++) axpy(out->mean, 1.0 / n, X + (size_t)i * DIM, DIM);
    out->total = 0;
    for (i = 0; i < n; i++) {
        for (k = 0; k < DIM; k++) tmp[k] = X[(size_t)i * DIM + k] - out->mean[k];
        out->total += dot(tmp, tmp, DIM) / (n - 1.0);
    }
    rng_xoshiro_seed(&rng, 12345);
    for (k = 0; k < BLOCK * DIM; k++) Q[k] = rng_xoshiro_uniform(&rng) - 0.5;
    for (it = 0; it < 2000; it++) {
        double change = 0;
        /* orthonormalise Q (modified Gram-Schmidt, twice for stability) */
        for (j = 0; j < BLOCK; j++) {
            int pass;
            for (pass = 0; pass < 2; pass++)
                for (k = 0; k < j; k++) axpy(Q + (size_t)j * DIM, -dot(Q + (size_t)j * DIM, Q + (size_t)k * DIM, DIM), Q + (size_t)k * DIM, DIM);
            {
                double nr = sqrt(dot(Q + (size_t)j * DIM, Q + (size_t)j * DIM, DIM));
                for (k = 0; k < DIM; k++) Q[(size_t)j * DIM + k] /= nr;
            }
        }
        for (j = 0; j < BLOCK; j++) cov_apply(X, out->mean, n, Q + (size_t)j * DIM, W + (size_t)j * DIM, tmp);
        /* Rayleigh-Ritz: H = Q^T C Q, rotate Q to H's eigenvectors, then Q <- C Q */
        for (j = 0; j < BLOCK; j++)
            for (k = 0; k < BLOCK; k++) h[j * BLOCK + k] = dot(Q + (size_t)j * DIM, W + (size_t)k * DIM, DIM);
        jacobi(h, v, BLOCK);
        for (j = 0; j < BLOCK; j++) order[j] = j;
        for (j = 0; j < BLOCK; j++)
            for (k = j + 1; k < BLOCK; k++)
                if (h[order[k] * BLOCK + order[k]] > h[order[j] * BLOCK + order[j]]) {
                    int t = order[j];
                    order[j] = order[k];
                    order[k] = t;
                }
        for (j = 0; j < MODES; j++) {
            double l = h[order[j] * BLOCK + order[j]];
            change = fmax(change, fabs(l - prev[j]) / fmax(l, 1e-300));
            prev[j] = l;
        }
        /* new block: C Q v (the Ritz vectors advanced one power step) */
        {
            double *N = alloc((size_t)BLOCK * DIM);
            for (j = 0; j < BLOCK; j++)
                for (k = 0; k < BLOCK; k++) axpy(N + (size_t)j * DIM, v[k * BLOCK + order[j]], W + (size_t)k * DIM, DIM);
            if (change < 1e-13 && it > 5) {
                for (j = 0; j < MODES; j++) {
                    memset(out->mode[j], 0, sizeof out->mode[j]);
                    for (k = 0; k < BLOCK; k++) axpy(out->mode[j], v[k * BLOCK + order[j]], Q + (size_t)k * DIM, DIM);
                    out->var[j] = prev[j];
                }
                free(N);
                break;
            }
            memcpy(Q, N, (size_t)BLOCK * DIM * sizeof *Q);
            free(N);
        }
    }
    if (it == 2000) die("PCA did not converge in 2000 iterations");
    out->iterations = it + 1;
    for (j = 0; j < MODES; j++) {
        double nr = sqrt(dot(out->mode[j], out->mode[j], DIM)), big = 0;
        for (k = 0; k < DIM; k++) out->mode[j][k] /= nr;
        for (k = 0; k < DIM; k++)
            if (fabs(out->mode[j][k]) > fabs(big)) big = out->mode[j][k];
        if (big < 0)
            for (k = 0; k < DIM; k++) out->mode[j][k] = -out->mode[j][k];
    }
    free(Q);
    free(W);
    free(tmp);
}

/* ---- the generated table ---- */
static void print_real(FILE *f, double x) { fprintf(f, "PST_R(%.9e)", x); }

static void write_table(const char *path, const pca_result *p, int n, int synthetic, const char *from)
{
    FILE *f = fopen(path, "w");
    int j, s, i, k;
    if (f == NULL) die("cannot write the table");
    fprintf(f, "/* SPDX-License-Identifier: BSD-3-Clause */\n"
               "/* shape_modes.c - GENERATED by tools/gen_shape.c with the study library\n"
               " * (study/; make tables); do not edit.\n");
    fprintf(f, " * From: %s.\n", from);
    if (synthetic)
        fprintf(f, " * SYNTHETIC cohort: matches Table 4.1 and the variance fractions by\n"
                   " * construction (tools/gen_shape.c), not measured anatomy.\n");
    fprintf(f, " * %d hips; PCA of %d node coordinates; modes stored times their SD (mm per\n"
               " * unit score). Variance fractions:", n, DIM);
    for (j = 0; j < MODES; j++) fprintf(f, " %.2f%%", 100 * p->var[j] / p->total);
    fprintf(f, ". */\n#include \"pst_tables.h\"\n\n");
    fprintf(f, "const pst_shape_info pst_shape_table = {\n    {");
    for (j = 0; j < MODES; j++) {
        print_real(f, p->var[j] / p->total);
        fprintf(f, j + 1 < MODES ? ", " : "},\n");
    }
    fprintf(f, "    %d, %d,\n    \"%s\"};\n\n", n, synthetic, from);
    fprintf(f, "const pst_real pst_shape_mean[PST_SHAPE_SITES][PST_SHAPE_NODES][3] = {\n");
    for (s = 0; s < 2; s++) {
        fprintf(f, "    {\n");
        for (i = 0; i < NODES; i++) {
            fprintf(f, "        {");
            for (k = 0; k < 3; k++) {
                print_real(f, p->mean[(s * NODES + i) * 3 + k]);
                fprintf(f, k < 2 ? ", " : "},\n");
            }
        }
        fprintf(f, "    },\n");
    }
    fprintf(f, "};\n\nconst pst_real pst_shape_mode[PST_SHAPE_MODES][PST_SHAPE_SITES][PST_SHAPE_NODES][3] = {\n");
    for (j = 0; j < MODES; j++) {
        double sd = sqrt(p->var[j]);
        fprintf(f, "    { /* PC%d */\n", j + 1);
        for (s = 0; s < 2; s++) {
            fprintf(f, "        {\n");
            for (i = 0; i < NODES; i++) {
                fprintf(f, "            {");
                for (k = 0; k < 3; k++) {
                    print_real(f, sd * p->mode[j][(s * NODES + i) * 3 + k]);
                    fprintf(f, k < 2 ? ", " : "},\n");
                }
            }
            fprintf(f, "        },\n");
        }
        fprintf(f, "    },\n");
    }
    fprintf(f, "};\n");
    if (fclose(f) != 0) die("error writing the table");
}

static void report(const pca_result *p)
{
    int j, q;
    double o[4], *m = alloc(DIM);
    fprintf(stderr, "  PCA: %d iterations; variance fractions", p->iterations);
    for (j = 0; j < MODES; j++) fprintf(stderr, " %.2f%%", 100 * p->var[j] / p->total);
    fprintf(stderr, "\n  orientation at +-2 SD (rim incl, rim version, femoral incl, femoral version):\n");
    orientation(p->mean, NULL, 0, o);
    fprintf(stderr, "    mean      %7.2f %7.2f %7.2f %7.2f\n", o[0], o[1], o[2], o[3]);
    for (j = 0; j < MODES; j++)
        for (q = 0; q < 2; q++) {
            int k;
            for (k = 0; k < DIM; k++) m[k] = sqrt(p->var[j]) * p->mode[j][k];
            orientation(p->mean, m, q ? -2.0 : 2.0, o);
            fprintf(stderr, "    PC%d %s  %7.2f %7.2f %7.2f %7.2f\n", j + 1, q ? "-2SD" : "+2SD", o[0], o[1], o[2], o[3]);
        }
    free(m);
}

int main(int argc, char **argv)
{
    const char *out = NULL, *cohort = NULL, *cohort_out = NULL;
    uint64_t seed = 20240101;
    int synthetic = 0, i, n;
    double *X;
    static pca_result p;
    char from[256];
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--synthetic") == 0) synthetic = 1;
        else if (strcmp(argv[i], "--cohort") == 0 && i + 1 < argc) cohort = argv[++i];
        else if (strcmp(argv[i], "--cohort-out") == 0 && i + 1 < argc) cohort_out = argv[++i];
        else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
        else if (strcmp(argv[i], "--seed") == 0 && i + 1 < argc) {
            if (strnum_uint(argv[++i], UINT64_MAX, &seed) != 0) die("bad --seed");
        } else {
            fprintf(stderr, "usage: gen_shape (--synthetic [--seed N] [--cohort-out FILE] | --cohort FILE) --out FILE\n");
            return 2;
        }
    }
    if (out == NULL || synthetic == (cohort != NULL)) {
        fprintf(stderr, "usage: gen_shape (--synthetic [--seed N] [--cohort-out FILE] | --cohort FILE) --out FILE\n");
        return 2;
    }
    if (synthetic) {
        static design d;
        static double modes[MODES][DIM];
        double x[UNKNOWNS];
        make_design(&d);
        solve_design(&d, x);
        build_modes(&d, x, modes);
        fprintf(stderr, "  design per SD: PC2 crest A-P %.3f mm, PC3 crest S-I %.3f mm, PC4 rim/crest scale %.4f,"
                " bends %.4f %.4f %.4f\n", x[X_MEANING], x[X_MEANING + 1], x[X_MEANING + 2], x[X_BEND], x[X_BEND + 1], x[X_BEND + 2]);
        X = synthetic_cohort(&d, (const double(*)[DIM])modes, seed);
        n = COHORT;
        if (cohort_out) write_cohort(cohort_out, X, n);
        snprintf(from, sizeof from, "SYNTHETIC cohort of tools/gen_shape.c, %d hips, seed %llu", n, (unsigned long long)seed);
    } else {
        X = read_cohort(cohort, &n);
        snprintf(from, sizeof from, "cohort file %s, %d hips", cohort, n);
    }
    pca(X, n, &p);
    report(&p);
    write_table(out, &p, n, synthetic, from);
    free(X);
    return 0;
}
