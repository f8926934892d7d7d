/* SPDX-License-Identifier: BSD-3-Clause */
/* check.h - the test harness: CHECK macros and a closing "N passed, N failed" line. */
#ifndef PST_CHECK_H
#define PST_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int check_passed, check_failed;

#define CHECK(cond)                                                                     \
    do {                                                                                \
        if (cond) {                                                                     \
            check_passed++;                                                             \
        } else {                                                                        \
            check_failed++;                                                             \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);    \
        }                                                                               \
    } while (0)

/* |a - b| <= tol, printing both values on failure */
#define CHECK_NEAR(a, b, tol)                                                           \
    do {                                                                                \
        double check_a_ = (double)(a), check_b_ = (double)(b), check_t_ = (double)(tol); \
        if (fabs(check_a_ - check_b_) <= check_t_) {                                    \
            check_passed++;                                                             \
        } else {                                                                        \
            check_failed++;                                                             \
            fprintf(stderr, "%s:%d: CHECK_NEAR failed: %s = %.9g, %s = %.9g, tol %.3g\n", \
                    __FILE__, __LINE__, #a, check_a_, #b, check_b_, check_t_);          \
        }                                                                               \
    } while (0)

/* pst_laxity_metrics_eval (its curves' coefficient kernel) against the curve
 * entry points (the kernel on the rotated insertions): the same solver on the
 * same torque, rounding apart, degrees (tools/laxity_accuracy measures it). */
#if defined(PST_REAL_FLOAT)
#define KERNEL_TOL_DEG 2e-3
#else
#define KERNEL_TOL_DEG 1e-9
#endif

#define CHECK_RC(expr, want)                                                            \
    do {                                                                                \
        int check_rc_ = (expr);                                                         \
        if (check_rc_ == (want)) {                                                      \
            check_passed++;                                                             \
        } else {                                                                        \
            check_failed++;                                                             \
            fprintf(stderr, "%s:%d: %s returned %d, want %d\n", __FILE__, __LINE__,      \
                    #expr, check_rc_, (int)(want));                                     \
        }                                                                               \
    } while (0)

static int check_report(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, check_passed, check_failed);
    return check_failed == 0 ? 0 : 1;
}

#endif /* PST_CHECK_H */
