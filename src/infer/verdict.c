/* SPDX-License-Identifier: BSD-3-Clause */
/* verdict.c - the open-world verdict and the held-out folds' flexions shared
 * by diagnose.c and knee_diagnose.c (verdict.h). */
#include "infer/verdict.h"

static pst_real flexion_at(const pst_real *flexion, unsigned i, size_t stride)
{
    return *(const pst_real *)(const void *)((const unsigned char *)flexion + (size_t)i * stride);
}

int pst_verdict_interior(const pst_real *flexion, unsigned n, size_t stride, int max, pst_real *fl)
{
    pst_real lo = flexion[0], hi = lo;
    unsigned i;
    int k, m = 0;
    for (i = 1; i < n; i++) { /* bound: n */
        pst_real x = flexion_at(flexion, i, stride);
        if (x < lo) lo = x;
        if (x > hi) hi = x;
    }
    for (i = 0; i < n; i++) { /* bound: n */
        pst_real x = flexion_at(flexion, i, stride);
        int seen = 0;
        if (!(x > lo && x < hi)) continue;
        for (k = 0; k < m; k++) seen |= fl[k] == x; /* bound: max */
        if (seen) continue;
        if (m == max) return max + 1;
        fl[m++] = x;
    }
    return m;
}

int pst_verdict_of(const pst_verdict_figures *f, int has_best, const pst_verdict_levels *lv)
{
    if (has_best && f->criterion < f->baseline_criterion - lv->bic_margin &&
        f->heldout < (PST_R(1.0) - lv->heldout_gain) * f->baseline_heldout && f->p >= lv->alpha)
        return PST_VERDICT_CAUSE;
    return f->baseline_p >= lv->alpha ? PST_VERDICT_ADEQUATE : PST_VERDICT_UNEXPLAINED;
}
