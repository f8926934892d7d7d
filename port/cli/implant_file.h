/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * implant_file.h - the implant file of the pst CLI (`--implant FILE`): the
 * same CSV "name,value" format as the params file (params.h): optional
 * "name,value" header, blank lines and # comments ignored, blanks trimmed,
 * LF/CRLF, UTF-8 BOM skipped, each key at most once, missing keys keep the
 * defaults of pst_implant_nominal(). Keys and ranges (pst_implant.h):
 *   cup_inclination_deg [20, 70]   cup_anteversion_deg [-30, 60]  (radiographic, Murray)
 *   stem_anteversion_deg [-30, 60] neck_shaft_deg [110, 150]
 *   head_diameter_mm [22, 48]      neck_diameter_mm [6, 20] (<= 0.8 head)
 *   liner standard|lipped|dual_mobility
 *   lip_height_mm [0, 8]           lip_position_deg [0, 360] (0 sup, 90 post, 180 inf, 270 ant)
 *   outer_diameter_mm [36, 70] (dual mobility, >= head + 8)
 *   head_offset_mm [-10, 10]
 *   bone_limits 0|1, bone_flexion_max_deg [0, 180], bone_extension_max_deg [0, 90],
 *   bone_ir_max_deg [0, 180], bone_er_max_deg [0, 180]
 * Errors name the file, the line and the key; a combination the library refuses
 * (e.g. a dual-mobility wall under 4 mm) names the file and the reason.
 */
#ifndef PST_CLI_IMPLANT_FILE_H
#define PST_CLI_IMPLANT_FILE_H

#include <stdio.h>

#include "pst.h"

/* 0 on success; on error prints "pst: FILE:LINE: KEY ..." and returns -1. */
int imp_read_file(const char *path, pst_implant *implant);
/* The same from an open stream; `name` is used in the messages. */
int imp_read_stream(FILE *in, const char *name, pst_implant *implant);
void imp_write(FILE *out, const pst_implant *implant);
const char *imp_liner_name(int liner);

#endif /* PST_CLI_IMPLANT_FILE_H */
