/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * table4_2.h - the spread of the Chapter-4 population (Table 4.2 of the
 * dissertation), the one place the study library, the CLI, the tools, the
 * tests and the benchmarks take it from.
 *
 * Inputs: stiffness k1..k6 (N/mm), pre-strain p1..p6, and the four shape-model
 * scores PC1..PC4. The means are the library's: pst_capsule_params_nominal()
 * (the Table 4.2 means); the scores have mean 0 and SD 1 by definition.
 * Standard deviations: Table 4.2 gives 15.0 N/mm for every stiffness and 0.05
 * for every pre-strain. "Each sample was selected from a normal distribution
 * representing 95% of the population" is read as: normal(mean, SD) truncated
 * to its central 95 % -- probabilities POP_U_LO..POP_U_HI where the sampling
 * is stratified (the Latin hypercube, pop_sample), |z| <= POP_TRUNC_Z = 1.96
 * where it rejects (the Monte-Carlo specimens, pop_mc_population /
 * pop_mc_specimen). "PC scores within +-2.0 SD": the standard normal truncated
 * to +-POP_PC_TRUNC_Z.
 */
#ifndef PST_STUDY_TABLE4_2_H
#define PST_STUDY_TABLE4_2_H

#define POP_STIFFNESS_SD 15.0  /* N/mm */
#define POP_PRESTRAIN_SD 0.05
#define POP_U_LO 0.025         /* central 95 % of the normal, as probabilities */
#define POP_U_HI 0.975
#define POP_TRUNC_Z 1.96       /* central 95 %, as a bound on |z| */
#define POP_PC_TRUNC_Z 2.0     /* shape-model scores: +-2 SD */

#endif /* PST_STUDY_TABLE4_2_H */
