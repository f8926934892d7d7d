/* SPDX-License-Identifier: BSD-3-Clause */
/* fastmath.c - the out-of-line pst_atan2 (tests/test_fastmath.c measures it
 * against libm); the path kernel inlines pst_atan2_inline (core.h). */
#include "core/core.h"

pst_real pst_atan2(pst_real y, pst_real x) { return pst_atan2_inline(y, x); }
