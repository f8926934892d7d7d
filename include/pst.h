/* pst.h - umbrella header of pst (patient-specific soft tissue). */
#ifndef PST_H
#define PST_H

#include "pst_config.h"
#include "pst_status.h"
#include "pst_version.h"
#include "pst_fibre.h"
#include "pst_capsule.h"
#include "pst_laxity.h"
/* new module headers go above this line: pst_abi.h names every public struct */
#include "pst_abi.h"

#endif /* PST_H */
