/* SPDX-License-Identifier: BSD-3-Clause */
/* bench_util.h - what every benchmark needs: a seedable uniform generator
 * (rng_xorshift_star of the study library, rng.h), a monotonic clock, and the
 * callgrind client requests (no-ops without valgrind's header) that
 * benchmarks/instructions.sh reads. */
#ifndef PST_BENCH_UTIL_H
#define PST_BENCH_UTIL_H

#include <time.h>

#include "rng.h"

#if defined(PST_HAVE_CALLGRIND)
#include <valgrind/callgrind.h>
#else
#define RUNNING_ON_VALGRIND 0
#define CALLGRIND_ZERO_STATS
#define CALLGRIND_DUMP_STATS_AT(s) ((void)(s))
#endif

static inline double bench_now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

#endif /* PST_BENCH_UTIL_H */
