/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_protocol.h - the knee's simulated measurement protocol, one definition
 * for pst knee simulate (port/cli) and the knee diagnosis's hidden-effect
 * cases (benchmarks/knee_diag_cases.h, its test and bench): VV -5..5 N*m at
 * 0/30/60/90 deg, AP -50..50 N at 0/30/60 deg with the PCL intact and at 0 deg
 * with it resected, 11 loads per curve: 88 rows. */
#ifndef PST_STUDY_KNEE_PROTOCOL_H
#define PST_STUDY_KNEE_PROTOCOL_H

#include "pst.h"

#define KP_SIMULATE_ROWS 88u

/* The protocol's rows into obs (KP_SIMULATE_ROWS of them, responses 0), in
 * the order VV intact, AP intact, AP resected, flexion then load increasing;
 * returns KP_SIMULATE_ROWS. */
unsigned kp_simulate_rows(pst_knee_observation *obs);

#endif
