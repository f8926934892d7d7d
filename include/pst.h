/* pst.h - umbrella header of pst (patient-specific soft tissue). */
#ifndef PST_H
#define PST_H

#include "pst_config.h"
#include "pst_status.h"
#include "pst_version.h"
#include "pst_fibre.h"
#include "pst_capsule.h"
#include "pst_laxity.h"
#include "pst_implant.h"
#include "pst_envelope.h"

#endif /* PST_H */
