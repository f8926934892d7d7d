/*
 * pst_config.h - compile-time configuration of the pst library.
 *
 * Every setting has a documented default and may be overridden with -D on the
 * compiler command line. Inconsistent settings are refused with #error.
 * A float and a double build are NOT ABI compatible: the library file name
 * carries the scalar type (libpst-double.a / libpst-float.a) so they cannot
 * be mixed up at link time.
 */
#ifndef PST_CONFIG_H
#define PST_CONFIG_H

#include <math.h>

/* Scalar type. Define PST_REAL_FLOAT for single precision (Cortex-M4F). */
#if defined(PST_REAL_FLOAT)
typedef float pst_real;
#define PST_R(x) x##f          /* literal of the scalar type */
#define PST_M(fn) fn##f        /* libm function of the scalar type */
#define PST_REAL_NAME "float"
#define PST_REAL_EPS 1.1920929e-07f
#else
typedef double pst_real;
#define PST_R(x) x
#define PST_M(fn) fn
#define PST_REAL_NAME "double"
#define PST_REAL_EPS 2.220446049250313e-16
#endif

/* Capsule sectors: fixed by the model (Chapter 3: six 60-degree sectors). */
#define PST_SECTORS 6

/* Fibre lines per sector (parallel). Each carries 1/M of the sector stiffness.
 * Default 6: 36 fibres, 10-degree spacing on the attachment ellipses.
 * Convergence against M = 24 is reported by tests/test_capsule.c. */
#ifndef PST_FIBRES_PER_SECTOR
#define PST_FIBRES_PER_SECTOR 6
#endif
#define PST_CAPSULE_FIBRES (PST_SECTORS * PST_FIBRES_PER_SECTOR)

/* Laxity solver: a fixed scan of the rotation range followed by a fixed
 * number of Illinois (modified regula falsi) steps inside the bracket.
 * Torque evaluations per laxity curve =
 * ((PST_LAXITY_NEG_DEG + PST_LAXITY_MAX_DEG)/PST_LAXITY_STEP_DEG + 1)
 * + PST_LAXITY_REFINE * (number of torques on the curve). */
#ifndef PST_LAXITY_MAX_DEG
#define PST_LAXITY_MAX_DEG 120     /* physiological range searched, degrees */
#endif
#ifndef PST_LAXITY_NEG_DEG
#define PST_LAXITY_NEG_DEG 40      /* scan starts this far on the other side of neutral */
#endif
#ifndef PST_LAXITY_STEP_DEG
#define PST_LAXITY_STEP_DEG 10     /* scan step, degrees */
#endif
/* 1 (default): a fibre that can wrap computes its wrapped path at every
 * evaluation, wrapped by that pose or not, so the work of a torque evaluation
 * does not depend on the pose or the head size (instruction count max/min
 * 1.03 for the envelope check against 1.16 with 0) at about twice the cost of a
 * torque evaluation. 0: the wrapped path only when the pose wraps the fibre. */
#ifndef PST_WRAP_FIXED_WORK
#define PST_WRAP_FIXED_WORK 1
#endif
#if PST_WRAP_FIXED_WORK != 0 && PST_WRAP_FIXED_WORK != 1
#error "PST_WRAP_FIXED_WORK must be 0 or 1"
#endif

#ifndef PST_LAXITY_REFINE
#define PST_LAXITY_REFINE 8        /* Illinois iterations per torque (7 reach 1e-7 N*m relative) */
#endif
#define PST_LAXITY_SCAN_POINTS ((PST_LAXITY_NEG_DEG + PST_LAXITY_MAX_DEG) / PST_LAXITY_STEP_DEG + 1)

/* Longest torque list accepted by one pst_laxity_curve call. */
#ifndef PST_CURVE_MAX_POINTS
#define PST_CURVE_MAX_POINTS 64
#endif

#if PST_FIBRES_PER_SECTOR < 1 || PST_FIBRES_PER_SECTOR > 64
#error "PST_FIBRES_PER_SECTOR must be in 1..64"
#endif
#if PST_LAXITY_STEP_DEG < 1 || (PST_LAXITY_MAX_DEG % PST_LAXITY_STEP_DEG) != 0
#error "PST_LAXITY_MAX_DEG must be a positive multiple of PST_LAXITY_STEP_DEG"
#endif
#if PST_LAXITY_NEG_DEG < 0 || (PST_LAXITY_NEG_DEG % PST_LAXITY_STEP_DEG) != 0 || PST_LAXITY_NEG_DEG > 90
#error "PST_LAXITY_NEG_DEG must be a multiple of PST_LAXITY_STEP_DEG in 0..90"
#endif
#if PST_LAXITY_MAX_DEG > 170
#error "PST_LAXITY_MAX_DEG above 170 degrees is outside any joint's range"
#endif
#if PST_LAXITY_REFINE < 1 || PST_LAXITY_REFINE > 60
#error "PST_LAXITY_REFINE must be in 1..60"
#endif

/* Mark fallible functions so ignoring their status is a warning. */
#if defined(__GNUC__) || defined(__clang__)
#define PST_NODISCARD __attribute__((warn_unused_result))
#else
#define PST_NODISCARD
#endif

#endif /* PST_CONFIG_H */
