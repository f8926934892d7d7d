/* SPDX-License-Identifier: BSD-3-Clause */
/* tests/config/bad_config.h - an inconsistent user configuration: fewer
 * observations than the next-measurement advice of pst_calibrate needs
 * (PST_CALIB_CAND_POINTS = 120). The build must stop with #error. */
#define PST_CALIB_MAX_OBS 100
