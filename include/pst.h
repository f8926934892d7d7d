/* SPDX-License-Identifier: BSD-3-Clause */
/* pst.h - umbrella header of pst (patient-specific soft tissue). */
#ifndef PST_H
#define PST_H

/* C++: every header gives its own declarations C linkage (an extern "C"
 * block after its #includes), so each can be included alone. The standard
 * headers (<limits.h>, <math.h> from pst_config.h) stay outside those blocks:
 * C++'s <math.h> declares templates, which cannot have C linkage. */
#include "pst_config.h"
#include "pst_status.h"
#include "pst_version.h"
#include "pst_fibre.h"
#include "pst_capsule.h"
#include "pst_laxity.h"
#include "pst_shape.h"
#include "pst_predict.h"
#include "pst_effects.h"
#include "pst_calibrate.h"
#include "pst_diagnose.h"
#include "pst_implant.h"
#include "pst_envelope.h"
#include "pst_knee.h"
#include "pst_knee_effects.h"
#include "pst_knee_calibrate.h"
#include "pst_knee_predict.h"
#include "pst_knee_plan.h"
#include "pst_knee_diagnose.h"
/* new module headers go above this line: pst_abi.h names every public struct */
#include "pst_abi.h"

#endif /* PST_H */
