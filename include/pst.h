/* pst.h - umbrella header of pst (patient-specific soft tissue). */
#ifndef PST_H
#define PST_H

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

#endif /* PST_H */
