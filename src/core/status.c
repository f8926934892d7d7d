/* SPDX-License-Identifier: BSD-3-Clause */
/* status.c - status strings and version. */
#include "core/core.h"

const char *pst_strerror(int status)
{
    switch (status) {
    case PST_OK: return "ok";
    case PST_E_NULL: return "required pointer argument is NULL";
    case PST_E_NONFINITE: return "input is NaN or infinite";
    case PST_E_RANGE: return "input outside its documented range";
    case PST_E_ARG: return "invalid argument (enum, count or inconsistent combination)";
    case PST_E_INSIDE: return "attachment point inside the wrap sphere";
    case PST_E_GEOMETRY: return "degenerate geometry";
    case PST_E_UNREACHED: return "torque not reached within the searched rotation range";
    case PST_E_PRELOADED: return "capsule exceeds the torque already at the start of the scan (-PST_LAXITY_NEG_DEG)";
    case PST_E_NUMERIC: return "internal result not finite";
    case PST_E_UNSUPPORTED: return "not supported by this build";
    case PST_E_PARSE: return "malformed input";
    case PST_E_IMPINGED: return "the neck impinges already at the start of the search";
    default: return "unknown status";
    }
}

int pst_version(void) { return PST_VERSION_NUMBER; }

const char *pst_version_string(void) { return PST_VERSION_STRING " " PST_REAL_NAME; }
