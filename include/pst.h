/* pst.h - umbrella header of pst (patient-specific soft tissue). */
#ifndef PST_H
#define PST_H

/* C++: C linkage for every declaration. <math.h> first, outside the block:
 * C++'s <math.h> declares templates, which cannot have C linkage. */
#include <math.h>
#ifdef __cplusplus
extern "C" {
#endif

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
/* new module headers go above this line: pst_abi.h names every public struct */
#include "pst_abi.h"

#ifdef __cplusplus
}
#endif

#endif /* PST_H */
