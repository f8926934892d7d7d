/* core.h - the joint-agnostic core's internal interface (not installed):
 * vector helpers, the force law, the one path kernel, dense linear algebra and
 * the bounded Levenberg-Marquardt solver. Includes only the core's public
 * headers; a joint (src/hip, a future src/knee) builds on it, never the reverse
 * (docs/architecture.md, checked by tools/check_layers.py). */
#ifndef PST_CORE_H
#define PST_CORE_H

#include <stddef.h>

#include "pst_config.h"
#include "pst_status.h"
#include "pst_version.h"
#include "pst_fibre.h"

/* Library-internal functions shared between modules: not exported from the
 * shared library (the exported set is exactly the headers' functions, checked
 * by tests/integration/test_install.sh). */
#if defined(__GNUC__) || defined(__clang__)
#define PST_INTERNAL __attribute__((visibility("hidden")))
#else
#define PST_INTERNAL
#endif

/* A hot-path helper inlined at every call site (else static inline). */
#if defined(__GNUC__) || defined(__clang__)
#define PST_ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define PST_ALWAYS_INLINE static inline
#endif

/* An internal invariant (pst_config.h, PST_ASSERT_ENABLE): a condition the
 * code above it guarantees, never an argument check (those return a status).
 * Off by default; on in the library `make test` links. */
#if PST_ASSERT_ENABLE
#if !defined(PST_ASSERT_FAIL) && (defined(__GNUC__) || defined(__clang__))
#define PST_ASSERT_FAIL() __builtin_trap()
#endif
#define PST_ASSERT(cond)            \
    do {                            \
        if (!(cond)) PST_ASSERT_FAIL(); \
    } while (0)
#else
#define PST_ASSERT(cond) ((void)sizeof((cond) ? 1 : 0)) /* not evaluated */
#endif

/* 1 when the byte ranges [a, a + na) and [b, b + nb) share a byte (NULL or an
 * empty range never does). The addresses are compared as integers: relational
 * operators on pointers into different objects are undefined in C. Used by the
 * entry checks of every public function whose outputs must not overlap its
 * inputs (PST_E_ARG, nothing written). */
PST_INTERNAL int pst_overlaps(const void *a, size_t na, const void *b, size_t nb);
/* the same for two objects given by pointer (their pointed-to types' sizes) */
#define PST_OVERLAP(p, q) pst_overlaps((p), sizeof *(p), (q), sizeof *(q))
/* ... and for an object against an array of n pst_real */
#define PST_OVERLAP_N(p, q, n) pst_overlaps((p), sizeof *(p), (q), (size_t)(n) * sizeof(pst_real))

#define PST_PI PST_R(3.14159265358979323846)
#define PST_DEG (PST_PI / PST_R(180.0))

static inline int pst_is_finite(pst_real x) { return isfinite(x) != 0; }

static inline int pst_finite3(const pst_real v[3])
{
    return pst_is_finite(v[0]) && pst_is_finite(v[1]) && pst_is_finite(v[2]);
}

static inline pst_real pst_dot3(const pst_real a[3], const pst_real b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void pst_cross3(const pst_real a[3], const pst_real b[3], pst_real out[3])
{
    pst_real x = a[1] * b[2] - a[2] * b[1];
    pst_real y = a[2] * b[0] - a[0] * b[2];
    pst_real z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static inline pst_real pst_norm3(const pst_real v[3]) { return PST_M(sqrt)(pst_dot3(v, v)); }

/* One Illinois (modified regula falsi) bracket update after evaluating f(x) = fx,
 * for a bracket with f(a) < 0 <= f(b): the end on fx's side moves to x; when the
 * same end moves twice running, the other end's value is halved. *side remembers
 * which end moved last (-1 b, +1 a, 0 none yet). */
static inline void pst_illinois_update(pst_real x, pst_real fx, pst_real *a, pst_real *fa, pst_real *b,
                                       pst_real *fb, int *side)
{
    if (fx >= PST_R(0.0)) {
        *b = x;
        *fb = fx;
        if (*side == -1) *fa *= PST_R(0.5);
        *side = -1;
    } else {
        *a = x;
        *fa = fx;
        if (*side == 1) *fb *= PST_R(0.5);
        *side = 1;
    }
}

/* out = m * v, m row-major 3x3 */
static inline void pst_mat_vec(const pst_real m[9], const pst_real v[3], pst_real out[3])
{
    pst_real x = m[0] * v[0] + m[1] * v[1] + m[2] * v[2];
    pst_real y = m[3] * v[0] + m[4] * v[1] + m[5] * v[2];
    pst_real z = m[6] * v[0] + m[7] * v[1] + m[8] * v[2];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

/* Force law without checks (hot path); energy is the strain-integral of tension. */
PST_INTERNAL void pst_law_eval(pst_real stiffness, pst_real strain, pst_fibre_law_out *out);

/* ---- fastmath.c ------------------------------------------------------------- */

/* atan2(y, x) of finite arguments in fixed work, within a few ulp of libm
 * (tests/test_fastmath.c); 0 for (0, 0). */
PST_INTERNAL pst_real pst_atan2(pst_real y, pst_real x);

/* ---- the one path kernel (pst_path_wrap and pst_fibre_prepare: path.c) ------
 * Defined here, static inline, because it runs for every fibre at every
 * evaluation: behind a call it cost 8 % more instructions for the 40 metrics
 * on x86-64 (no callee-saved FP registers: everything live across atan2
 * spills) and 20 % more on the Cortex-M4F (make qemu-test). One definition,
 * inlined at its four call sites (bundles, neutral lengths, partials,
 * pst_path_wrap). */

/* A prepared fibre's path at one position b of its insertion (body-A frame). */
typedef struct pst_path_state {
    pst_real length;          /* mm, the path (wrapped or straight) */
    pst_real grad_a[3];       /* dL/da, unit for a straight path */
    pst_real arm[3];          /* b x dL/db, mm: moment arm vector about the origin */
    pst_real c[3];            /* a x b */
    pst_real ab;              /* a . b */
    pst_real normal[3];       /* unit normal of the wrap plane (wrap-capable fibres) */
    pst_real sc;              /* |a x b| (wrap-capable fibres) */
    pst_real arc;             /* mm of arc beyond the tangents (wrap-capable fibres) */
    int wrapped;              /* 1: tangent - arc - tangent */
    int plane_unique;         /* 0: a, b and the centre collinear, normal chosen */
} pst_path_state;

/* Unit normal of the plane through a, b and the centre (c = a x b, sc = |c|);
 * when a and b are collinear with the centre, the plane through a and the
 * global axis least aligned with a (deterministic choice; any plane gives the
 * same length). Returns 1 when the plane is the unique one. */
static inline int pst_wrap_plane_normal(const pst_real a[3], const pst_real c[3], pst_real sc, pst_real na,
                             pst_real m[3])
{
    if (sc > PST_R(64.0) * PST_REAL_EPS * na * na) {
        pst_real inv = PST_R(1.0) / sc; /* one division, not three: this runs for every wrap-capable fibre */
        m[0] = c[0] * inv;
        m[1] = c[1] * inv;
        m[2] = c[2] * inv;
        return 1;
    }
    {
        pst_real axis[3] = {PST_R(0.0), PST_R(0.0), PST_R(0.0)};
        pst_real ax = PST_M(fabs)(a[0]), ay = PST_M(fabs)(a[1]), az = PST_M(fabs)(a[2]);
        pst_real n;
        int k = (ax <= ay && ax <= az) ? 0 : (ay <= az ? 1 : 2);
        axis[k] = PST_R(1.0);
        pst_cross3(a, axis, m);
        n = pst_norm3(m);
        m[0] /= n;
        m[1] /= n;
        m[2] /= n;
    }
    return 0;
}

/*
 * Straight: L = |b - a|, dL/da = -(b - a)/L, b x dL/db = (a x b)/L.
 * Wrapped (the chord would cut the sphere): tangent - arc - tangent in the
 * plane of a, b and the centre (unit normal m): L = t_a + t_b + r (theta -
 * wrap_angle), b x dL/db = r m, dL/da = (t_a a/|a| + r (a/|a|) x m)/|a|. With
 * PST_WRAP_FIXED_WORK the wrapped path is computed for every fibre that can
 * wrap, whether or not this pose makes it wrap, so the work per call does not
 * depend on the pose or the head size.
 */
PST_ALWAYS_INLINE int pst_path_eval(const pst_fibre *f, const pst_real b[3], pst_path_state *p)
{
    const pst_real *a = f->origin;
    pst_real d[3], len, inv_len;
    p->ab = pst_dot3(a, b);
    pst_cross3(a, b, p->c);
    d[0] = b[0] - a[0];
    d[1] = b[1] - a[1];
    d[2] = b[2] - a[2];
    len = pst_norm3(d);
    if (!(len > PST_R(0.0))) return PST_E_GEOMETRY;
    inv_len = PST_R(1.0) / len;
    p->length = len;
    p->grad_a[0] = -d[0] * inv_len;
    p->grad_a[1] = -d[1] * inv_len;
    p->grad_a[2] = -d[2] * inv_len;
    p->arm[0] = p->c[0] * inv_len;
    p->arm[1] = p->c[1] * inv_len;
    p->arm[2] = p->c[2] * inv_len;
    p->wrapped = 0;
    p->plane_unique = 0;
    p->arc = PST_R(0.0);
    if (f->wraps != 0 &&
        (PST_WRAP_FIXED_WORK || p->ab < f->cos_wrap * f->origin_norm * f->insertion_norm)) {
        pst_real q[3], wg[3], wl, ia = PST_R(1.0) / f->origin_norm;
        pst_real ah[3] = {a[0] * ia, a[1] * ia, a[2] * ia};
        p->sc = pst_norm3(p->c);
        p->plane_unique = pst_wrap_plane_normal(a, p->c, p->sc, f->origin_norm, p->normal);
        pst_cross3(ah, p->normal, q);
        p->arc = f->radius * (pst_atan2(p->sc, p->ab) - f->wrap_angle);
        wl = f->tangent_origin + f->tangent_insertion + p->arc;
        wg[0] = (f->tangent_origin * ah[0] + f->radius * q[0]) * ia;
        wg[1] = (f->tangent_origin * ah[1] + f->radius * q[1]) * ia;
        wg[2] = (f->tangent_origin * ah[2] + f->radius * q[2]) * ia;
        if (p->ab < f->cos_wrap * f->origin_norm * f->insertion_norm) {
            p->wrapped = 1;
            p->length = wl;
            p->grad_a[0] = wg[0];
            p->grad_a[1] = wg[1];
            p->grad_a[2] = wg[2];
            p->arm[0] = f->radius * p->normal[0];
            p->arm[1] = f->radius * p->normal[1];
            p->arm[2] = f->radius * p->normal[2];
        }
    }
    return PST_OK;
}



/* ---- linalg.c: dense linear algebra (row-major blocks, row stride ld) ---- */

#define PST_JACOBI_SWEEPS 40        /* cyclic Jacobi sweeps of the covariance (14 x 14 converges in < 12) */
#define PST_Z975 PST_R(1.959963985) /* two-sided 95 %: the normal 97.5 % quantile */

/* In-place Cholesky of the n x n block: 0, or -1 when not positive definite. */
PST_INTERNAL int pst_cholesky_factor(pst_real *m, int n, int ld);
/* Solve m x = b by Cholesky; m is overwritten by its factor. 0, or -1. */
PST_INTERNAL int pst_cholesky_solve(pst_real *m, int n, int ld, const pst_real *b, pst_real *x);
/* Eigen-decomposition of the symmetric block a (destroyed) by cyclic Jacobi:
 * eigenvalues in eig, eigenvectors in the columns of v. At most `sweeps`
 * sweeps; stops when the off-diagonal sum of squares is <= tol times the
 * diagonal's (tol 0: only when exactly diagonal). */
PST_INTERNAL void pst_jacobi_eigen(pst_real *a, int n, int ld, int sweeps, pst_real tol,
                                   pst_real *eig, pst_real *v);
/* a = J^T J (n x n) and g = J^T r over `rows` rows of J (row stride ld). */
PST_INTERNAL void pst_normal_equations(const pst_real *jac, const pst_real *r, unsigned rows, int n,
                                       int ld, pst_real *a, pst_real *g);
/* cov = sigma^2 V diag(1 / max(eig, sigma^2 / null_sd^2)) V^T of the normal
 * matrix a: a direction the data do not determine keeps a prior SD of null_sd
 * (scaled units). rank: eigenvalues above sigma^2; cond: eig max / min.
 * work, v: n x n scratch blocks; eig: n. */
PST_INTERNAL void pst_floored_covariance(const pst_real *a, int n, int ld, pst_real sigma,
                                         pst_real null_sd, pst_real *work, pst_real *v,
                                         pst_real *eig, pst_real *cov, int *rank, pst_real *cond);
/* x^T c x, never below 0. */
PST_INTERNAL pst_real pst_quad_form(const pst_real *c, int n, int ld, const pst_real *x);
/* Two-sided 97.5 % quantile of Student's t with nu degrees of freedom
 * (Cornish-Fisher about PST_Z975; error < 1e-3 for nu >= 3). */
PST_INTERNAL pst_real pst_t975(int nu);

/* ---- linear_model.c: the stepwise-prediction table format ---------------- */

/* flags[j] = 1 for the first n_terms inputs outside [lo, hi], 0 up to
 * max_terms; returns the count. */
PST_INTERNAL int pst_linear_model_extrapolated(const pst_real *x, const pst_real *lo,
                                               const pst_real *hi, int n_terms, int max_terms,
                                               int *flags);
/* y[o] = intercept[o] + sum_{j < n_terms} coef[o * ld + j] x[j], o < n_outputs.
 * Work: n_outputs x n_terms multiply-adds. */
PST_INTERNAL void pst_linear_model_eval(const pst_real *intercept, const pst_real *coef, int ld,
                                        int n_outputs, int n_terms, const pst_real *x, pst_real *y);

/* ---- lm.c: bounded Levenberg-Marquardt by reverse communication -------------
 *
 *   fill x (np values inside [lo, hi]), r and the cost at x, then
 *   for (req = pst_lm_start(&s, cost); req != PST_LM_DONE; req = pst_lm_next(&s, ok, c))
 *       JACOBIAN: fill jac (n rows, d r / d x_j * scale_j) at x;  ok, c unused
 *       TRIAL:    evaluate the model at xt; ok = 1 and c = its cost when it
 *                 could (0: the model cannot take that point, a rejected step)
 *       ACCEPT:   x is now the trial point: refill r at x, c = its cost
 * Bound: at most max_iter JACOBIAN and ACCEPT requests and max_evals - 1
 * TRIAL requests, so a caller's loop runs at most
 * 2 * max_iter + max_evals requests. */

#define PST_LM_MAX_PARAMS 16           /* fitted parameters (stack arrays of lm_step) */
#define PST_LM_LAMBDA_START PST_R(1e-3) /* first damping, times the largest diagonal of J^T J */
#define PST_LM_LAMBDA_UP PST_R(4.0)    /* damping factor after a rejected trial */
#define PST_LM_LAMBDA_DOWN PST_R(3.0)  /* damping divisor after an accepted one */
#define PST_LM_LAMBDA_MIN PST_R(1e-12) /* smallest damping */
#define PST_LM_MIN_STEP PST_R(1e-7)    /* a step below this (scaled units): stationary */
#define PST_LM_BOUND_TOL PST_R(1e-6)   /* on a bound within this (scaled units) */
#define PST_LM_COST_FLOOR PST_R(1e-12) /* converged when cost <= floor * n */

enum { PST_LM_DONE = 0, PST_LM_JACOBIAN = 1, PST_LM_TRIAL = 2, PST_LM_ACCEPT = 3 };

typedef struct pst_lm {
    /* the problem, set by the caller */
    int np;                 /* fitted parameters, <= ld, <= PST_LM_MAX_PARAMS */
    int ld;                 /* row stride of jac, a, m (the x, xt arrays hold ld values) */
    unsigned n;             /* residuals */
    int max_iter, max_tries, max_evals;
    pst_real rel_drop;      /* converged when the cost drops by <= rel_drop * cost */
    const pst_real *lo, *hi, *scale; /* np: box and scale of each parameter */
    pst_real *x, *xt, *r, *jac, *a, *g, *m, *step;
    /* the state */
    pst_real cost, new_cost, lambda;
    int it, tries, phase;
    int evaluations, iterations, converged;
    int freeze[PST_LM_MAX_PARAMS];
} pst_lm;

PST_INTERNAL int pst_lm_start(pst_lm *s, pst_real cost);
PST_INTERNAL int pst_lm_next(pst_lm *s, int ok, pst_real cost);

#endif /* PST_CORE_H */
