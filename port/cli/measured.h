/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * measured.h - the measured-laxity file of the pst CLI, format "pst-measured v1"
 * (read by `pst calibrate`; meant for the discrepancy work too).
 *
 * Format:
 *   - optional header lines "# key=value" before the column header:
 *       pcs=a,b,c,d        shape-model scores PC1..PC4, each finite in [-3, 3]
 *       side=right|left    the hip (default right)
 *       head_diameter_mm=D diameter of the wrapped sphere, [20, 70] (default:
 *                          the nominal geometry's)
 *       noise_deg=S        the measurement noise SD in degrees,
 *                          [PST_CALIB_NOISE_MIN_DEG, 45] = [1e-6, 45]; calibrate and
 *                          diagnose test the fit against it (their --noise wins)
 *     each key at most once; other "#" lines (no '=' right after a key name,
 *     e.g. "# pst-measured v1" or a remark) are comments, anywhere in the file.
 *   - the column header, exactly: dof,flexion_deg,torque_Nm,angle_deg
 *     or pst laxity's output header dof,flexion_deg,torque_Nm,angle_deg,status,
 *     whose rows carry a status: "ok" rows are measurements, "unreached" and
 *     "preloaded" rows are kept apart (msr_data.unreached), anything else is an
 *     error. So `pst laxity` output is a measured file as it stands.
 *   - one row per measurement: dof (ir, er, ad, ab), flexion in degrees
 *     [-45, 135], applied torque in N*m (0, 50], angle = rotation from neutral in
 *     that direction in degrees, inside what the laxity solver can return,
 *     [-PST_LAXITY_NEG_DEG, PST_LAXITY_MAX_DEG] = [-40, 120] (negative: the
 *     joint stayed on the other side of neutral); outside it is refused.
 *   - a "# pst-measured vN" or "# pst-laxity vN" comment is a format tag: N
 *     must be 1; another pst-KIND tag is refused.
 *   - the limits of every CLI reader (cli.h): lines of at most 4096 bytes,
 *     files of at most 4 MiB; "-" reads standard input.
 *   - blanks around fields are trimmed; blank lines are skipped; LF or CRLF; a
 *     UTF-8 byte-order mark is skipped; numbers as in params files (decimal,
 *     no nan/inf/hex). At least one measurement, at most MSR_MAX_ROWS rows.
 * Every error names the file, the line and the field.
 */
#ifndef PST_CLI_MEASURED_H
#define PST_CLI_MEASURED_H

#include <stdio.h>

#include "pst.h"

#define MSR_MAX_ROWS 1024
#define MSR_MAX_UNREACHED 64
#define MSR_PCS 4
#define MSR_PC_LIMIT 3.0
#define MSR_NOISE_MAX_DEG 45.0
#define MSR_KEYS 4               /* header keys: pcs, side, head_diameter_mm, noise_deg */

typedef struct msr_row {
    int dof;                 /* a pst_dof */
    double flexion_deg;
    double torque_Nm;
    double angle_deg;
    unsigned long line;      /* line number in the file, for messages */
} msr_row;

typedef struct msr_data {
    int has_pcs;
    double pcs[MSR_PCS];     /* 0 unless has_pcs */
    int has_side;
    int side;                /* a pst_side; right unless has_side */
    int has_head;
    double head_diameter_mm; /* 0 unless has_head */
    int has_noise;
    double noise_deg;        /* 0 unless has_noise */
    unsigned n;
    msr_row row[MSR_MAX_ROWS];
    unsigned n_unreached;    /* rows of pst laxity output whose status is not ok */
    msr_row unreached[MSR_MAX_UNREACHED]; /* the first MSR_MAX_UNREACHED of them, angle 0 */
} msr_data;

/* Read a measured file. On error prints "pst: FILE:LINE: FIELD ..." and returns -1
 * (*data then unspecified); 0 on success. */
int msr_read_file(const char *path, msr_data *data);
int msr_read_stream(FILE *in, const char *name, msr_data *data);

/* What the model cannot produce, checked before a fit: rows at one dof and
 * flexion whose angle falls by more than MSR_MONOTONE_TOL_DEG while the torque
 * rises are refused ("NAME:LINE: ... laxity cannot fall as the torque rises",
 * -1); every angle below pi (radians typed for degrees) is a warning naming the
 * file and line. 0 otherwise. */
#define MSR_MONOTONE_TOL_DEG 1.0
int msr_check_model(const msr_data *data, const char *name);

/* The attachment geometry of the file: nominal, the head diameter, the pcs
 * scores (pst_shape_geometry). 0, or -1 with a message naming `name`. */
int msr_geometry(const msr_data *m, const char *name, pst_geometry *g);

/* The measurements as pst_observation rows (obs holds m->n). */
void msr_observations(const msr_data *m, pst_observation *obs);

/* A fitted capsule as a params file (params.h) with the file's pcs and head
 * diameter (wrap_diameter_mm instead when > 0), then "# remark" when remark is
 * not NULL; path NULL writes standard output. 0, or -1 with a message naming
 * cmd when the file cannot be opened or written. */
int msr_write_params(const char *cmd, const char *path, const msr_data *m,
                     const pst_capsule_params *params, double wrap_diameter_mm, const char *remark);

#endif /* PST_CLI_MEASURED_H */
