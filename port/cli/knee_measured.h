/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * knee_measured.h - the measured knee-laxity file of the pst CLI, format
 * "pst-knee-measured v1" (read by `pst knee calibrate`).
 *
 * Format:
 *   - optional header lines "# key=value" before the column header, each key
 *     at most once:
 *       side=right|left     the knee (default right)
 *       noise_vv_deg=S      measurement SD of the VV rows, degrees
 *       noise_ap_mm=S       measurement SD of the AP rows, mm
 *                           (both in [PST_KNEE_CALIB_NOISE_FLOOR, 45]; default:
 *                           estimated from the fit)
 *     other "#" lines are comments; "# pst-knee-measured vN" (or pst knee
 *     laxity's "# pst-knee-laxity vN") is a format tag, N must be 1.
 *   - the column header, exactly: test,flexion_deg,load,response,pcl
 *     or pst knee laxity's output header test,flexion_deg,load,value,status,
 *     whose rows are PCL-intact, "ok" rows measurements and "unreached" rows
 *     counted apart (kmsr_data.unreached); so `pst knee laxity` output is a
 *     measured file as it stands.
 *   - one row per measurement: test vv (load: VV torque N*m, varus +;
 *     response: VV angle deg, varus +) or ap (load: AP force N, anterior +;
 *     response: AP translation mm, anterior +); flexion in degrees
 *     [0, PST_KNEE_CALIB_FLEXION_MAX]; |load| at most 10 N*m (vv) or 100 N (ap);
 *     |response| at most 45; pcl intact or resected.
 *   - the limits of every CLI reader (cli.h): lines of at most 4096 bytes,
 *     files of at most 4 MiB, "-" reads standard input, a UTF-8 BOM and CRLF
 *     accepted; numbers as in params files. 1 to PST_KNEE_CALIB_MAX_OBS rows.
 * Every error names the file, the line and the field.
 */
#ifndef PST_CLI_KNEE_MEASURED_H
#define PST_CLI_KNEE_MEASURED_H

#include "pst.h"

typedef struct kmsr_data {
    int side;                                   /* a pst_side; right unless given */
    double noise_vv_deg, noise_ap_mm;           /* 0 unless given */
    unsigned n;
    pst_knee_observation row[PST_KNEE_CALIB_MAX_OBS];
    unsigned long line[PST_KNEE_CALIB_MAX_OBS]; /* line of each row, for messages */
    unsigned unreached;                         /* pst knee laxity rows whose status is not ok */
} kmsr_data;

/* Read a measured knee file ("-": standard input). 0, or -1 after
 * "pst: FILE:LINE: FIELD ...". */
int kmsr_read_file(const char *path, kmsr_data *data);

/* What `pst knee calibrate` and `pst knee diagnose` do with their --measured
 * PATH and --format FORMAT values (NULL: not given) before fitting: PATH
 * required, FORMAT text or json (*json), the file read into *data and the
 * anchor knee of its side built into *knee and bundles (knee_anchor_side).
 * -1 when the command should go on, else its exit code after "pst: CMD: ...". */
int kmsr_load(const char *cmd, const char *path, const char *format, kmsr_data *data, pst_knee *knee,
              pst_knee_bundle *bundles, int *json);
/* A fit's error rc: "pst: PATH:LINE: CMD: STATUS" with the line of row bad,
 * or "pst: PATH: CMD: STATUS" when bad is no row of *data. */
void kmsr_fit_error(const char *cmd, const char *path, const kmsr_data *data, unsigned bad, int rc);

#endif /* PST_CLI_KNEE_MEASURED_H */
