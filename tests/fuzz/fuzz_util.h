/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_util.h - shared by the numeric harnesses (fuzz_metrics.c,
 * fuzz_predict.c, fuzz_envelope.c, fuzz_calibrate.c, fuzz_knee.c): an input
 * reader and the contract checks.
 *
 * Input: a few header bytes (enums, counts, modes: fz_byte), then patches to
 * the harness's table of real fields (every field starts at its nominal
 * value). A patch is one selector byte and sizeof(pst_real) bytes; selector
 * bit 7 clear: the bytes are the pst_real itself (any bit pattern: NaN, Inf,
 * subnormal, huge); set: a small decimal (int16 / 100, bytes 1-2) so that
 * in-range values are reached often. The low 7 bits pick the field (modulo
 * the table's length).
 *
 * Contract (a violation aborts: a finding):
 *  - the status is PST_OK or one of the error enum's values;
 *  - PST_OK: every output finite and inside its documented range (per harness);
 *  - an error: each output buffer byte-identical to the sentinel fill
 *    (FZ_SENTINEL, memset before the call), where the header documents
 *    "untouched on error". */
#ifndef PST_FUZZ_UTIL_H
#define PST_FUZZ_UTIL_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pst.h"

#define FZ_SENTINEL 0xA5

typedef struct fz_in {
    const uint8_t *p;
    size_t n;
} fz_in;

/* The failed condition and its line on stderr, then abort (libFuzzer keeps the input). */
#define REQUIRE(c)                                                                      \
    do {                                                                                \
        if (!(c)) {                                                                     \
            fprintf(stderr, "%s:%d: contract violated: %s\n", __FILE__, __LINE__, #c);  \
            abort();                                                                    \
        }                                                                               \
    } while (0)

/* Next header byte (0 once the input is used up). */
static inline unsigned fz_byte(fz_in *in)
{
    if (in->n == 0) return 0;
    in->n--;
    return *in->p++;
}

/* Apply every remaining patch to field[0..nf). */
static inline void fz_patch(fz_in *in, pst_real *const *field, unsigned nf)
{
    while (in->n >= 1 + sizeof(pst_real)) { /* bound: the input's length */
        unsigned sel = in->p[0];
        pst_real v;
        if (sel & 0x80u) {
            int16_t q;
            memcpy(&q, in->p + 1, sizeof q);
            v = (pst_real)q / (pst_real)100;
        } else {
            memcpy(&v, in->p + 1, sizeof v);
        }
        *field[(sel & 0x7fu) % nf] = v;
        in->p += 1 + sizeof(pst_real);
        in->n -= 1 + sizeof(pst_real);
    }
}

/* One of the enum's values (pst_status.h). */
static inline int fz_status_valid(int s)
{
    return s <= PST_OK && s >= PST_E_IMPINGED;
}

/* Per-point statuses of the laxity solvers. */
static inline int fz_point_status(int s)
{
    return s == PST_OK || s == PST_E_UNREACHED || s == PST_E_PRELOADED;
}

static inline int fz_finite(const pst_real *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static inline int fz_in_range(const pst_real *v, size_t n, pst_real lo, pst_real hi)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!(v[i] >= lo && v[i] <= hi)) return 0;
    return 1;
}

/* Finite and >= 0 (forces, tensions, standard errors: no upper bound documented). */
static inline int fz_nonneg(const pst_real *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!(isfinite(v[i]) && v[i] >= 0)) return 0;
    return 1;
}

static inline int fz_is_flag(int v)
{
    return v == 0 || v == 1;
}

/* The sentinel fill, and the check that n bytes still hold it. */
static inline void fz_fill(void *p, size_t n)
{
    memset(p, FZ_SENTINEL, n);
}

static inline int fz_untouched(const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++)
        if (b[i] != FZ_SENTINEL) return 0;
    return 1;
}

/* The status contract of one call: a valid status; on error the output
 * (when given) still holds the sentinel. Returns 1 for PST_OK. */
static inline int fz_call_at(int rc, const void *out, size_t size, const char *file, int line)
{
    if (!fz_status_valid(rc) || (rc != PST_OK && out != NULL && !fz_untouched(out, size))) {
        fprintf(stderr, "%s:%d: contract violated: status %d (%s)%s\n", file, line, rc,
                pst_strerror(rc), fz_status_valid(rc) ? ", output written on error" : "");
        abort();
    }
    return rc == PST_OK;
}
#define FZ_CALL(rc, out, size) fz_call_at((rc), (out), (size), __FILE__, __LINE__)

/* The nominal specimen's fields in patch order: 6 stiffness, 6 pre-strain,
 * twist, rim (7), femoral (7), wrap diameter = 28 entries. */
#define FZ_CAPSULE_FIELDS 28
static inline unsigned fz_capsule_fields(pst_capsule_params *p, pst_geometry *g, pst_real **f)
{
    pst_ellipse *e[2];
    unsigned i, k, nf = 0;
    pst_capsule_params_nominal(p);
    pst_geometry_nominal(g);
    e[0] = &g->rim;
    e[1] = &g->femoral;
    for (i = 0; i < PST_SECTORS; i++) f[nf++] = &p->stiffness[i];
    for (i = 0; i < PST_SECTORS; i++) f[nf++] = &p->prestrain[i];
    f[nf++] = &p->twist_deg;
    for (k = 0; k < 2; k++) {
        for (i = 0; i < 3; i++) f[nf++] = &e[k]->centre[i];
        f[nf++] = &e[k]->inclination_deg;
        f[nf++] = &e[k]->version_deg;
        f[nf++] = &e[k]->semi_ref;
        f[nf++] = &e[k]->semi_perp;
    }
    f[nf++] = &g->wrap_diameter;
    return nf;
}

/* The nominal specimen's 40 metrics (into *m; aborts if they fail). */
static inline void fz_nominal_metrics(pst_laxity_metrics *m)
{
    pst_capsule_params p;
    pst_geometry g;
    pst_capsule cap;
    pst_capsule_params_nominal(&p);
    pst_geometry_nominal(&g);
    if (pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT) != PST_OK) abort();
    if (pst_laxity_metrics_eval(&cap, m) != PST_OK) abort();
}

/* A built capsule's fibres are finite with positive lengths. */
static inline void fz_check_capsule(const pst_capsule *c)
{
    unsigned i;
    REQUIRE(c->ready == PST_CAPSULE_READY);
    REQUIRE(isfinite(c->wrap_radius) && c->wrap_radius > 0);
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) {
        const pst_fibre *f = &c->fibre[i];
        REQUIRE(fz_finite(f->origin, 3) && fz_finite(f->insertion, 3));
        REQUIRE(isfinite(f->slack_length) && f->slack_length > 0);
        REQUIRE(isfinite(f->strain_length) && f->strain_length > 0);
        REQUIRE(isfinite(f->stiffness) && f->stiffness >= 0);
    }
}

/* The 40 metrics of a successful evaluation: statuses of the solver, angles in
 * its range, 0 where not reached. */
static inline void fz_check_metrics(const pst_laxity_metrics *m)
{
    unsigned i;
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        REQUIRE(fz_point_status(m->status[i]));
        REQUIRE(isfinite(m->angle_deg[i]));
        REQUIRE(m->angle_deg[i] >= -(pst_real)PST_LAXITY_NEG_DEG &&
                m->angle_deg[i] <= (pst_real)PST_LAXITY_MAX_DEG);
        REQUIRE(m->status[i] == PST_OK || m->angle_deg[i] == 0);
    }
}

#endif /* PST_FUZZ_UTIL_H */
