/* SPDX-License-Identifier: BSD-3-Clause */
/* tests/config/user_config.h - a user configuration file for
 * tests/config/test_config.sh, read through
 *     -DPST_USER_CONFIG_FILE='"tests/config/user_config.h"' -I.
 * Smaller limits than the defaults (the smallest the consistency checks allow
 * for the calibration points, curve length and what-if list), a smaller map
 * grid, and one larger capacity. Options not set here keep their defaults. */
#define PST_CALIB_MAX_OBS 120      /* = the candidate points of the next-measurement advice */
#define PST_CURVE_MAX_POINTS 16
#define PST_WHATIF_MAX 24          /* = PST_WHATIF_DEFAULT_MAX */
#define PST_DIAG_MAX_FOLDS 2
#define PST_MAP_FLEXION_MIN 0      /* flexion 0, 30, 60, 90 */
#define PST_MAP_FLEXION_STEP 30
#define PST_MAP_FLEXIONS 4
#define PST_MAP_ADDUCTION_MIN (-10) /* adduction -10, 0, 10 (default step) */
#define PST_MAP_ADDUCTIONS 3
#define PST_PREDICT_MAX_METRICS 40 /* larger: a set may use every metric */

/* lets the probe see that this file was read */
#define PST_TEST_USER_CONFIG_READ 1
