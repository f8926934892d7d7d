/* SPDX-License-Identifier: BSD-3-Clause */
/* pst_version.h - library version. */
#ifndef PST_VERSION_H
#define PST_VERSION_H

#ifdef __cplusplus
extern "C" {
#endif

#define PST_VERSION_MAJOR 0
#define PST_VERSION_MINOR 1
#define PST_VERSION_PATCH 0
/* MAJOR*10000 + MINOR*100 + PATCH */
#define PST_VERSION_NUMBER (PST_VERSION_MAJOR * 10000 + PST_VERSION_MINOR * 100 + PST_VERSION_PATCH)
#define PST_VERSION_STRING "0.1.0"

/* Runtime version: returns PST_VERSION_NUMBER of the linked library. */
int pst_version(void);
/* "0.1.0 double" or "0.1.0 float": version and scalar type of the linked library. */
const char *pst_version_string(void);

#ifdef __cplusplus
}
#endif

#endif /* PST_VERSION_H */
