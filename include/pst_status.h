/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_status.h - the one status enum of the library.
 * 0 is success; every error is negative. pst_strerror() never returns NULL.
 */
#ifndef PST_STATUS_H
#define PST_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pst_status {
    PST_OK = 0,
    PST_E_NULL = -1,        /* a required pointer argument is NULL */
    PST_E_NONFINITE = -2,   /* an input is NaN or +-Inf */
    PST_E_RANGE = -3,       /* an input is outside its documented range */
    PST_E_ARG = -4,         /* invalid enum value, count or inconsistent arguments */
    PST_E_INSIDE = -5,      /* an attachment point lies inside (or on) the wrap sphere */
    PST_E_GEOMETRY = -6,    /* degenerate geometry (zero-length fibre, bad ellipse) */
    PST_E_UNREACHED = -7,   /* torque not reached within the searched rotation range */
    PST_E_PRELOADED = -8,   /* capsule exceeds the torque already at the start of the laxity scan (-PST_LAXITY_NEG_DEG) */
    PST_E_NUMERIC = -9,     /* an internal result was not finite (should not happen) */
    PST_E_UNSUPPORTED = -10,/* feature not available in this build */
    PST_E_PARSE = -11,      /* malformed text input (CLI parsers) */
    PST_E_IMPINGED = -12    /* the neck impinges already at the start of a search */
} pst_status;

/* Human-readable, static, never NULL; unknown codes give "unknown status". */
const char *pst_strerror(int status);

#ifdef __cplusplus
}
#endif

#endif /* PST_STATUS_H */
