/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_laxity.h - laxity: the rotation from neutral at which an applied torque
 * is balanced by the capsule, the other rotations held (flexion at its value,
 * the remaining coordinate at 0), as in the Chapter 3/4 laxity protocols.
 *
 * The angle is measured from neutral in the dof's direction. It is negative
 * when the capsule, tense at neutral, holds the joint on the other side of
 * neutral even under the applied torque (e.g. the nominal hip at 90 degrees
 * flexion sits in external rotation, so 1 N*m of IR leaves it short of neutral).
 *
 * Solver (fixed work, no early exit): the restoring torque is sampled at
 * PST_LAXITY_SCAN_POINTS rotations -PST_LAXITY_NEG_DEG, ..., PST_LAXITY_MAX_DEG
 * in PST_LAXITY_STEP_DEG steps; for each torque the first interval (from the
 * low end) where it rises through the torque is refined by PST_LAXITY_REFINE
 * steps on the torque and its analytic slope (from the cubic Hermite root of
 * the bracket's ends, then the cubic Hermite root of the last two points where
 * it refines Newton's, else safeguarded Newton; the previous torque's last
 * point narrows the bracket). Torque evaluations per curve = SCAN_POINTS +
 * REFINE * n_torques, whatever the input (default 9 + 6 n);
 * pst_laxity_metrics_eval's 5 N*m takes PST_LAXITY_REFINE_WARM (9 + 6 + 5),
 * and it scans each axis once per flexion for both of its dofs (IR/ER,
 * AD/AB: 13 points for the two curves' 2 x 9, the same evaluations).
 */
#ifndef PST_LAXITY_H
#define PST_LAXITY_H

#include "pst_config.h"
#include "pst_capsule.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum pst_dof {
    PST_DOF_IR = 0,  /* internal rotation */
    PST_DOF_ER = 1,  /* external rotation */
    PST_DOF_AD = 2,  /* adduction */
    PST_DOF_AB = 3   /* abduction */
} pst_dof;
#define PST_DOF_COUNT 4

/* Flexion range accepted by the laxity calls, degrees. */
#define PST_FLEXION_MIN_DEG PST_R(-45.0)
#define PST_FLEXION_MAX_DEG PST_R(135.0)
/* Largest applied torque accepted, N*m. */
#define PST_TORQUE_MAX_NM PST_R(50.0)

/* The 40 Chapter-4 metrics: index = (dof * 5 + flexion_index) * 2 + torque_index,
 * flexions 0, 30, 45, 60, 90 degrees, torques 1 and 5 N*m. Fixed by the model
 * (as PST_DOF_COUNT). Not options. */
#define PST_METRIC_FLEXIONS 5
#define PST_METRIC_TORQUES 2
#define PST_METRIC_COUNT (PST_DOF_COUNT * PST_METRIC_FLEXIONS * PST_METRIC_TORQUES)
extern const pst_real pst_metric_flexion_deg[PST_METRIC_FLEXIONS];
extern const pst_real pst_metric_torque_Nm[PST_METRIC_TORQUES];

/* sizeof = 40 * sizeof(pst_real) + 40 * sizeof(int). */
typedef struct pst_laxity_metrics {
    pst_real angle_deg[PST_METRIC_COUNT]; /* rotation in the dof's direction, degrees; 0 when status != OK */
    int status[PST_METRIC_COUNT];          /* PST_OK, PST_E_UNREACHED or PST_E_PRELOADED */
} pst_laxity_metrics;

/* Rotation (degrees, in the dof's direction, in [-PST_LAXITY_NEG_DEG,
 * PST_LAXITY_MAX_DEG]) balancing each torque.
 * torques_Nm: n values in (0, PST_TORQUE_MAX_NM], n in 1..PST_CURVE_MAX_POINTS.
 * Per point, status[i] is PST_OK, PST_E_UNREACHED (not reached by
 * PST_LAXITY_MAX_DEG; angle set to 0) or PST_E_PRELOADED (the capsule exceeds
 * the torque already at -PST_LAXITY_NEG_DEG; angle 0).
 * Returns PST_OK when the call was valid (check status[]), else the error:
 * PST_E_NULL, PST_E_ARG (capsule not ready, dof, n), PST_E_NONFINITE,
 * PST_E_RANGE (flexion, a torque) leave angles and status untouched; an
 * internal PST_E_NUMERIC sets every angle to 0 and every status to the error. */
PST_NODISCARD int pst_laxity_curve(const pst_capsule *capsule, pst_dof dof, pst_real flexion_deg,
                                   const pst_real *torques_Nm, unsigned n, pst_real *angles_deg,
                                   int *status);

/* All 40 metrics in one call (20 curves of 2 torques): the curves' solver on
 * per-curve fibre coefficients (1152 B of stack in float, 2304 B in double),
 * equal to the pst_laxity_curve calls to rounding (docs/findings.md "Benchmarks"). */
PST_NODISCARD int pst_laxity_metrics_eval(const pst_capsule *capsule, pst_laxity_metrics *metrics);

/* Pose of a dof at rotation angle (degrees in the dof's direction, [-180, 180]) and flexion. */
PST_NODISCARD int pst_dof_pose(pst_dof dof, pst_real flexion_deg, pst_real angle_deg,
                               pst_pose *pose);

/* Restoring torque (N*m, positive resists the motion) of the capsule along dof. */
PST_NODISCARD int pst_dof_restoring_torque(const pst_capsule *capsule, pst_dof dof,
                                           pst_real flexion_deg, pst_real angle_deg,
                                           pst_real *torque_Nm);

/* "ir", "er", "ad", "ab"; NULL for an invalid dof. */
const char *pst_dof_name(pst_dof dof);

#ifdef __cplusplus
}
#endif

#endif /* PST_LAXITY_H */
