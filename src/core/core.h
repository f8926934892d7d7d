/* SPDX-License-Identifier: BSD-3-Clause */
/* core.h - the joint-agnostic core's internal interface (not installed):
 * vector helpers, the force law, the one path kernel, dense linear algebra and
 * the bounded Levenberg-Marquardt solver. Includes only the core's public
 * headers; a joint (src/hip, a future src/knee) builds on it, never the reverse
 * (docs/architecture.md, checked by tools/check_layers.py). */
#ifndef PST_CORE_H
#define PST_CORE_H

#include <stddef.h>
#include <stdint.h>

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

/* A function kept out of line: its locals stay off its callers' frames (the
 * worst call-path stack of `make stack`). */
#if defined(__GNUC__) || defined(__clang__)
#define PST_NOINLINE __attribute__((noinline))
#else
#define PST_NOINLINE
#endif

/* A hot kernel compiled for speed in a size-optimised gcc build (-Os, as the
 * Cortex-M4F library and its flash budgets are): at -Os gcc fuses multiplies
 * and adds into VMLA (3 cycles on the Cortex-M4F against 2 for VMUL + VADD),
 * reloads constants every iteration and branches where -O2 keeps straight
 * code. On the laxity kernel that is 16 % of its cycles for about 370 B, on
 * its per-curve coefficients 17 % for 92 B (docs/findings.md "Benchmarks").
 * The command line's floating-point options (-ffp-contract=off,
 * -fno-math-errno) still apply. Nothing elsewhere. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__OPTIMIZE_SIZE__)
#define PST_HOT __attribute__((optimize("O2")))
#else
#define PST_HOT
#endif

/* A condition the hot path expects false: its branch laid out of line (gcc,
 * clang), so the common case falls through (a taken branch costs the
 * Cortex-M4 a pipeline refill). */
#if defined(__GNUC__) || defined(__clang__)
#define PST_UNLIKELY(x) __builtin_expect(!!(x), 0)
#else
#define PST_UNLIKELY(x) (x)
#endif

/* PST_WRAP_FIXED_WORK made a guarantee: the value x is formed on every path
 * through the code above this point, also where only a branch that was not
 * taken would read it (else gcc -O2 moves the wrap angle's polynomial into the
 * wrapped branch, and the work depends on the pose again). An empty asm that
 * takes x in a floating-point register: no instruction of its own. */
#if defined(__GNUC__) || defined(__clang__)
#if (defined(__arm__) && defined(__ARM_FP)) || defined(__aarch64__)
#define PST_KEEP(x) __asm__ __volatile__("" : : "w"(x))
#elif defined(__x86_64__) || defined(__SSE2__)
#define PST_KEEP(x) __asm__ __volatile__("" : : "x"(x))
#else
#define PST_KEEP(x) __asm__ __volatile__("" : : "g"(x))
#endif
#else
#define PST_KEEP(x) ((void)(x))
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
/* 1 when one of the first nout ranges (p[i], len[i]) of n (the outputs, then
 * the inputs) overlaps another of the n. */
PST_INTERNAL int pst_overlaps_any(const void *const *p, const size_t *len, int nout, int n);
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

PST_ALWAYS_INLINE pst_real pst_dot3(const pst_real a[3], const pst_real b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

PST_ALWAYS_INLINE void pst_cross3(const pst_real a[3], const pst_real b[3], pst_real out[3])
{
    pst_real x = a[1] * b[2] - a[2] * b[1];
    pst_real y = a[2] * b[0] - a[0] * b[2];
    pst_real z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

PST_ALWAYS_INLINE pst_real pst_norm3(const pst_real v[3]) { return PST_M(sqrt)(pst_dot3(v, v)); }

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
PST_ALWAYS_INLINE void pst_mat_vec(const pst_real m[9], const pst_real v[3], pst_real out[3])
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

/* The force law's tension and slope only (what a torque and its slope need),
 * inlined; pst_law_eval adds the energy on the same expressions. */
PST_ALWAYS_INLINE void pst_law_tension_slope(pst_real k, pst_real e, pst_real *tension, pst_real *slope)
{
    const pst_real toe = PST_FIBRE_TOE_STRAIN;
    if (e <= PST_R(0.0)) {
        *tension = PST_R(0.0);
        *slope = PST_R(0.0);
    } else if (e <= PST_R(2.0) * toe) {
        *slope = (PST_R(0.5) / toe) * k * e;
        *tension = PST_R(0.5) * *slope * e;
    } else {
        *tension = k * (e - toe);
        *slope = k;
    }
}

/* ---- fastmath: atan2 in fixed work ------------------------------------------ */

/* atan2(y, x) of finite arguments in fixed work, within a few ulp of libm
 * (tests/test_fastmath.c); 0 for (0, 0). pst_atan2_inline (below) is the
 * same function inlined. */
PST_INTERNAL pst_real pst_atan2(pst_real y, pst_real x);

/* sin and cos of an angle in degrees, |deg| <= 1e6, in fixed work: an exact
 * reduction to |u| <= 45 degrees and two polynomials, within 1 PST_REAL_EPS
 * (absolute) of the exact values (tests/test_fastmath.c: 0.78). For the
 * impingement clearance, where newlib's sinf/cosf were a third of a
 * manoeuvre's cycles on the Cortex-M4F. */
PST_INTERNAL void pst_sincos_deg(pst_real deg, pst_real *s, pst_real *c);

/* The path kernel needs the wrap angle of every wrap-capable fibre at every
 * evaluation (libm's atan2 was 37 % of all instructions of the 40 laxity
 * metrics on x86-64).
 *
 * Method: t = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; t is moved next to 0
 * by atan(t) = c_k + atan((t - tan c_k) / (1 + t tan c_k)) with c_k = k pi/8
 * (one division: (lo - hi tan c_k) / (hi + lo tan c_k)),
 * k = 0, 1, 2 chosen so that |u| <= tan(pi/16) = 0.199; atan(u) is then u
 * times a polynomial in u^2 <= 0.0396 (below). The quadrant follows from the
 * signs. Every path does the same operations (k = 0 divides too), so the
 * instruction count does not depend on the arguments. Error against libm:
 * tests/test_fastmath.c. Inlined in the path kernel: behind a call every
 * live floating-point value spilled around it (x86-64 has no callee-saved
 * FP registers), 8 % of the 40 metrics' instructions. */
#define PST_ATAN_TAN_PI_16 PST_R(0.19891236737965800691)
#define PST_ATAN_TAN_3PI_16 PST_R(0.66817863791929891999)
#define PST_ATAN_TAN_PI_8 PST_R(0.41421356237309504880)
#define PST_ATAN_PI_8 PST_R(0.39269908169872415481)
#define PST_ATAN_PI_4 PST_R(0.78539816339744830962)
#define PST_ATAN_PI_2 PST_R(1.57079632679489661923)
#define PST_ATAN_PI PST_R(3.14159265358979323846)

/* atan(u) / u as a polynomial in z = u^2 <= tan(pi/16)^2, interpolated at the
 * Chebyshev nodes of that interval (tools/atan_coeffs.py; near-minimax): 8
 * terms reach 9.4e-18 relative (double), 4 terms 2.0e-9 (float), against 12 and
 * 6 of the Taylor series. Horner written out: a loop over a table costs twice
 * the instructions. */
#ifdef PST_REAL_FLOAT
#define PST_ATAN_POLY(z) \
    (PST_R(0.999999998004278285087) + (z) * (PST_R(-0.333331717619079141437) + \
    (z) * (PST_R(0.199794707824339963962) + (z) * PST_R(-0.134441114519825747279))))
#else
#define PST_ATAN_POLY(z) \
    (PST_R(0.999999999999999990623) + (z) * (PST_R(-0.333333333333302990654) + \
    (z) * (PST_R(0.199999999983872750648) + (z) * (PST_R(-0.142857139587397061761) + \
    (z) * (PST_R(0.111110784963278976362) + (z) * (PST_R(-0.0908913717269654270829) + \
    (z) * (PST_R(0.0763866863087169712023) + (z) * PST_R(-0.0580909140881853937995))))))))
#endif

/* atan(lo / hi), 0 <= lo <= hi, hi > 0, as the returned c_k plus atan(*num /
 * *den), |*num / *den| <= tan(pi/16): pst_atan2_inline's reduction, without
 * its division. */
PST_ALWAYS_INLINE pst_real pst_atan_reduce(pst_real lo, pst_real hi, pst_real *num, pst_real *den)
{
    /* t = lo / hi against the thresholds without dividing:
     * (t - c) / (1 + t c) = (lo - c hi) / (hi + c lo) */
    int k = (lo <= PST_ATAN_TAN_PI_16 * hi) ? 0 : (lo <= PST_ATAN_TAN_3PI_16 * hi ? 1 : 2);
    pst_real c = k == 0 ? PST_R(0.0) : (k == 1 ? PST_ATAN_TAN_PI_8 : PST_R(1.0));
    *num = lo - c * hi;
    *den = hi + c * lo;
    return k == 0 ? PST_R(0.0) : (k == 1 ? PST_ATAN_PI_8 : PST_ATAN_PI_4);
}

/* atan(u), |u| <= tan(pi/16): the polynomial */
PST_ALWAYS_INLINE pst_real pst_atan_small(pst_real u)
{
    pst_real z = u * u;
    return u * PST_ATAN_POLY(z);
}

/* atan(u) / u as a polynomial in z = u^2 <= tan(pi/8)^2, the same way
 * (tools/atan_coeffs.py): 12 terms reach 1.3e-18 relative (double), 5 terms
 * 1.9e-8 (float, a sixth of its rounding unit). For the path kernel's half angle, t = lo / hi in [0, 1]:
 * atan(t) = pi/8 + atan((lo - tan(pi/8) hi) / (hi + tan(pi/8) lo)), |u| <=
 * tan(pi/8), one reduction point, so no comparison or select (on the
 * Cortex-M4F each costs a VCMP, a VMRS and an IT block; the two longer
 * polynomials cost less than the three-way reduction: docs/findings.md). */
#ifdef PST_REAL_FLOAT
#define PST_ATAN8_POLY(z) \
    (PST_R(0.999999981264611120964) + (z) * (PST_R(-0.333327857719248436474) + \
    (z) * (PST_R(0.199740824155076671054) + (z) * (PST_R(-0.138484902122692076586) + \
    (z) * PST_R(0.079762918067945579104)))))
#else
#define PST_ATAN8_POLY(z) \
    (PST_R(0.999999999999999998737) + (z) * (PST_R(-0.333333333333331211634) + \
    (z) * (PST_R(0.199999999999408914622) + (z) * (PST_R(-0.14285714279250244942) + \
    (z) * (PST_R(0.111111107449196582369) + (z) * (PST_R(-0.0909089680906402707612) + \
    (z) * (PST_R(0.0769204533090222495211) + (z) * (PST_R(-0.0666295181362919008814) + \
    (z) * (PST_R(0.0584687829733087252005) + (z) * (PST_R(-0.0503510245660155184283) + \
    (z) * (PST_R(0.037965257453865936236) + (z) * PST_R(-0.0178053972054194452284))))))))))))
#endif

PST_ALWAYS_INLINE pst_real pst_atan2_inline(pst_real y, pst_real x)
{
    pst_real ax = PST_M(fabs)(x), ay = PST_M(fabs)(y);
    pst_real hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
    pst_real num, den, a;
    if (!(hi > PST_R(0.0))) return PST_R(0.0); /* both zero */
    a = pst_atan_reduce(lo, hi, &num, &den);
    a += pst_atan_small(num / den);
    if (ay > ax) a = PST_ATAN_PI_2 - a;
    if (x < PST_R(0.0)) a = PST_ATAN_PI - a;
    return y < PST_R(0.0) ? -a : a;
}

/* ---- the one path kernel (pst_path_wrap and pst_fibre_prepare: path.c) ------
 * Defined here, static inline, because it runs for every fibre at every
 * evaluation: behind a call it cost 8 % more instructions for the 40 metrics
 * on x86-64 (no callee-saved FP registers: everything live across atan2
 * spills) and 20 % more on the Cortex-M4F (make qemu-test). One definition in
 * two layers: pst_path_core (length, wrap state, a x b and the one reciprocal
 * every derived quantity scales by: what a projected torque needs) and
 * pst_path_eval (core + the gradients a load needs), inlined at their call
 * sites (bundles, neutral lengths, partials, the laxity solver, pst_path_wrap). */

/* A prepared fibre's path at one position b of its insertion (body-A frame). */
typedef struct pst_path_state {
    /* pst_path_core */
    pst_real length;          /* mm, the path (wrapped or straight) */
    pst_real c[3];            /* a x b */
    pst_real ab;              /* a . b */
    pst_real sc;              /* |a x b| when wrapped, |b - a| when straight */
    pst_real inv;             /* 1 / sc (1 when wrapped with a, b and the centre collinear) */
    pst_real arc;             /* mm of arc beyond the tangents; 0 when straight */
    int wrapped;              /* 1: tangent - arc - tangent */
    int plane_unique;         /* wrapped: 0 when a, b and the centre are collinear (normal chosen); straight: 1 */
    /* pst_path_eval only */
    pst_real grad_a[3];       /* dL/da, unit for a straight path */
    pst_real arm[3];          /* b x dL/db, mm: moment arm vector about the origin */
    pst_real normal[3];       /* wrapped: unit normal of the wrap plane */
} pst_path_state;

/* The plane through a and the global axis least aligned with a: the wrap
 * plane's unit normal when a, b and the centre are collinear (deterministic
 * choice; any plane gives the same length). */
static inline void pst_wrap_fallback_normal(const pst_real a[3], pst_real m[3])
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

/*
 * Straight: L = |b - a|, dL/da = -(b - a)/L, b x dL/db = (a x b)/L.
 * Wrapped (the chord would cut the sphere: a . b < cos(wrap_angle) |a| |b|):
 * tangent - arc - tangent in the plane of a, b and the centre (unit normal
 * m = (a x b)/|a x b|): L = t_a + t_b + r (theta - wrap_angle), theta the
 * angle of a and b. One square root (of |b - a|^2 or |a x b|^2, selected) and
 * one division whichever the case; with PST_WRAP_FIXED_WORK theta is formed
 * for every fibre that can wrap, wrapped by this pose or not, so the work per
 * call does not depend on the pose or the head size.
 *
 * theta from its half angle, with n = |a| |b| and s = |a x b|: tan(theta/2)
 * = (n - a . b)/s when a . b >= 0, cot(theta/2) = (n + a . b)/s below, so
 * theta = 2 atan(t) or pi - 2 atan(t) with t = (n - |a . b|)/s in [0, 1]
 * (n - |a . b| <= sqrt((n - |a . b|)(n + |a . b|)) = s): no quadrant logic,
 * and the reduction's division (one reduction point: atan(t) = pi/8 +
 * atan(num / den), PST_ATAN8_POLY) shares its reciprocal with 1/s: q = 1/(s
 * den), 1/s = q den, num/den = num s q (on the Cortex-M4F a VDIV is 14
 * cycles). Wrapped with a, b and the centre collinear (s at the level of
 * rounding: the plane is not unique), theta is 0 or pi, to rounding. Against
 * libm's atan2: tests/test_fibre.c (a few rounding errors of theta, and
 * a . b's own rounding near the antipode).
 */
/* pst_path_core from p->ab = a . b, dd = |b - a|^2 and cc = |a x b|^2 alone
 * (p->c is not read), with the fibre's nn = |a| |b|, its wrap test (wraps:
 * f->wraps != 0; wrapped when a . b < cw, cos(wrap_angle) |a| |b|): what a
 * caller that has these scalars without b needs. A caller may pass wraps = 1
 * for a fibre that cannot wrap with cw = -infinity: never wrapped, its wrap
 * angle formed all the same (fixed work) and 1 / L from that division. */
PST_ALWAYS_INLINE int pst_path_scalars(const pst_fibre *f, int wraps, pst_real nn, pst_real cw, pst_real dd,
                                       pst_real cc, pst_path_state *p)
{
    pst_real s, inv, arc = PST_R(0.0);
    if (!(dd > PST_R(0.0))) return PST_E_GEOMETRY;
    p->wrapped = (wraps && p->ab < cw) ? 1 : 0;
    s = dd;
    if (PST_UNLIKELY(p->wrapped)) s = cc > PST_R(0.0) ? cc : PST_R(0.0); /* below 0 by rounding only */
    s = PST_M(sqrt)(s);
    p->plane_unique = 1; /* read only when wrapped */
    if (PST_UNLIKELY(p->wrapped))
        p->plane_unique = s > PST_R(64.0) * PST_REAL_EPS * f->origin_norm * f->origin_norm ? 1 : 0;
    p->sc = s;
    if (wraps && (PST_WRAP_FIXED_WORK || p->wrapped)) {
        /* t = (|a| |b| - |a . b|) / s; |a . b| above |a| |b| by rounding only,
         * where a, b and the centre are collinear (flat, below) or the fibre is
         * straight (theta unused) */
        pst_real lo = PST_M(fabs)(nn - PST_M(fabs)(p->ab)), hi = s;
        pst_real num, den, q, u, z, half;
        if (PST_UNLIKELY(!p->plane_unique)) { /* flat: theta 0 or pi, to rounding */
            lo = PST_R(0.0);
            hi = PST_R(1.0);
        }
        num = lo - PST_ATAN_TAN_PI_8 * hi; /* atan(lo / hi) = pi/8 + atan(num / den) */
        den = hi + PST_ATAN_TAN_PI_8 * lo;
        q = PST_R(1.0) / (hi * den);
        u = num * (hi * q);
        z = u * u;
        half = PST_ATAN_PI_8 + u * PST_ATAN8_POLY(z);
        inv = q * den;
        half += half; /* 2 atan(t) */
        if (p->ab < PST_R(0.0)) half = PST_ATAN_PI - half;
        arc = f->radius * (half - f->wrap_angle);
        PST_KEEP(arc);
    } else {
        inv = PST_R(1.0) / s;
    }
    p->inv = inv;
    p->arc = PST_R(0.0);
    p->length = s;
    if (PST_UNLIKELY(p->wrapped)) { /* out of line where the compiler can */
        if (!p->plane_unique) p->inv = PST_R(1.0);
        p->arc = arc;
        p->length = f->tangent_origin + f->tangent_insertion + arc;
    }
    return PST_OK;
}

PST_ALWAYS_INLINE int pst_path_core(const pst_fibre *f, const pst_real b[3], pst_path_state *p)
{
    const pst_real *a = f->origin;
    pst_real d[3];
    p->ab = pst_dot3(a, b);
    pst_cross3(a, b, p->c);
    d[0] = b[0] - a[0];
    d[1] = b[1] - a[1];
    d[2] = b[2] - a[2];
    return pst_path_scalars(f, f->wraps != 0, f->origin_norm * f->insertion_norm,
                            f->cos_wrap * f->origin_norm * f->insertion_norm, pst_dot3(d, d),
                            pst_dot3(p->c, p->c), p);
}

/* The core and the gradients: dL/da and the moment arm b x dL/db. Wrapped:
 * b x dL/db = r m, dL/da = (t_a a/|a| + r (a/|a|) x m)/|a|. Both gradients are
 * formed for a wrap-capable fibre (fixed work) and the pose's one selected.
 * Written out in scalars: as loops over k through p, a capsule load cost 20 %
 * more instructions (gcc -O2 neither unrolled them nor kept p's fields in
 * registers). */
PST_ALWAYS_INLINE int pst_path_eval(const pst_fibre *f, const pst_real b[3], pst_path_state *p)
{
    const pst_real *a = f->origin;
    pst_real inv, m0, m1, m2;
    int rc = pst_path_core(f, b, p);
    if (rc != PST_OK) return rc;
    inv = p->inv;
    m0 = p->c[0] * inv;
    m1 = p->c[1] * inv;
    m2 = p->c[2] * inv;
    p->grad_a[0] = (a[0] - b[0]) * inv;
    p->grad_a[1] = (a[1] - b[1]) * inv;
    p->grad_a[2] = (a[2] - b[2]) * inv;
    p->arm[0] = m0;
    p->arm[1] = m1;
    p->arm[2] = m2;
    if (p->wrapped && !p->plane_unique) {
        pst_wrap_fallback_normal(a, p->normal);
        m0 = p->normal[0];
        m1 = p->normal[1];
        m2 = p->normal[2];
    }
    p->normal[0] = m0;
    p->normal[1] = m1;
    p->normal[2] = m2;
    if (f->wraps != 0 && (PST_WRAP_FIXED_WORK || p->wrapped)) {
        /* dL/da = (t_a a + r a x m) / |a|^2 */
        pst_real ia = PST_R(1.0) / f->origin_norm, r = f->radius;
        pst_real sa = f->tangent_origin * ia * ia, sr = r * ia * ia;
        pst_real g0 = sa * a[0] + sr * (a[1] * m2 - a[2] * m1);
        pst_real g1 = sa * a[1] + sr * (a[2] * m0 - a[0] * m2);
        pst_real g2 = sa * a[2] + sr * (a[0] * m1 - a[1] * m0);
        if (p->wrapped) {
            p->grad_a[0] = g0;
            p->grad_a[1] = g1;
            p->grad_a[2] = g2;
            p->arm[0] = r * m0;
            p->arm[1] = r * m1;
            p->arm[2] = r * m2;
        }
    }
    return PST_OK;
}

/* ---- linalg.c, eigen.c: dense linear algebra (row-major blocks, row stride ld) ---- */

/* eigen.c: eigen-decomposition of the symmetric block a (destroyed) by cyclic Jacobi:
 * eigenvalues in eig, eigenvectors in the columns of v. At most `sweeps`
 * sweeps; stops when the off-diagonal sum of squares is <= tol times the
 * diagonal's (tol 0: only when exactly diagonal). */
PST_INTERNAL void pst_jacobi_eigen(pst_real *a, int n, int ld, int sweeps, pst_real tol,
                                   pst_real *eig, pst_real *v);

#define PST_JACOBI_SWEEPS 40        /* cyclic Jacobi sweeps of the covariance (14 x 14 converges in < 12) */
#define PST_Z975 PST_R(1.959963985) /* two-sided 95 %: the normal 97.5 % quantile */

/* In-place Cholesky of the n x n block: 0, or -1 when not positive definite. */
PST_INTERNAL int pst_cholesky_factor(pst_real *m, int n, int ld);
/* Solve m x = b by Cholesky; m is overwritten by its factor. 0, or -1. */
PST_INTERNAL int pst_cholesky_solve(pst_real *m, int n, int ld, const pst_real *b, pst_real *x);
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

#define PST_LM_MAX_PARAMS 64           /* fitted parameters (the bits of freeze) */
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
    uint64_t freeze;        /* bit j: parameter j held on its bound this iteration */
} pst_lm;

PST_INTERNAL int pst_lm_start(pst_lm *s, pst_real cost);
PST_INTERNAL int pst_lm_next(pst_lm *s, int ok, pst_real cost);

#endif /* PST_CORE_H */
