/* SPDX-License-Identifier: BSD-3-Clause */
/* verdict.h - the open-world verdict shared by the hip's and the knee's
 * diagnosis (not installed; used by diagnose.c and knee_diagnose.c): the
 * held-out folds' interior flexions and the adequate / cause / unexplained
 * rule. Fixed work, no heap. */
#ifndef PST_VERDICT_H
#define PST_VERDICT_H

#include <stddef.h>

#include "core/core.h"

/* The verdicts (PST_DIAG_* of pst_diagnose.h, PST_KNEE_DIAG_* of pst_knee_diagnose.h). */
#define PST_VERDICT_ADEQUATE 0
#define PST_VERDICT_CAUSE 1
#define PST_VERDICT_UNEXPLAINED 2

/* The distinct flexions strictly inside the range of the n flexions at
 * flexion[0], flexion[stride], ... (stride in bytes: a field of an array of
 * rows) into fl, in order of first appearance, at most max of them. Returns
 * their count, or max + 1 when there are more (fl then holds max). n >= 1. */
PST_INTERNAL int pst_verdict_interior(const pst_real *flexion, unsigned n, size_t stride, int max, pst_real *fl);

/* One diagnosis's figures of the baseline and of its best candidate. */
typedef struct pst_verdict_figures {
    pst_real baseline_p, baseline_criterion, baseline_heldout;
    pst_real criterion, heldout, p; /* the best candidate's */
} pst_verdict_figures;

/* The rule's levels. */
typedef struct pst_verdict_levels {
    pst_real alpha;        /* a fit passes when p >= alpha */
    pst_real bic_margin;   /* the candidate's BIC below the baseline's by more */
    pst_real heldout_gain; /* its held-out score below (1 - gain) x the baseline's */
} pst_verdict_levels;

/* PST_VERDICT_CAUSE when a best candidate exists (has_best) and beats the
 * baseline by the margin on BIC and by the gain held out and passes itself;
 * else PST_VERDICT_ADEQUATE when the baseline passes, else
 * PST_VERDICT_UNEXPLAINED. */
PST_INTERNAL int pst_verdict_of(const pst_verdict_figures *f, int has_best, const pst_verdict_levels *lv);

#endif /* PST_VERDICT_H */
