/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_shape.h - the statistical shape-function model of the capsule's
 * attachment sites (Chapter 4): mean acetabular-rim and intertrochanteric
 * ellipses plus the first PST_SHAPE_MODES principal components of their
 * 2 x 360 x 3 node coordinates, and the ellipse fit that turns a reconstructed
 * node set back into a pst_geometry.
 *
 * The shipped modes (tables/shape_modes.c) come from a SYNTHETIC cohort of 156
 * hips (tools/gen_shape.c, README "Shape model"): no CT data comes with the
 * dissertation. They reproduce Table 4.1 and the variance fractions by
 * construction of that cohort, not from anatomy. A lab with segmented CTs
 * rebuilds them from a real cohort file with the same tool.
 *
 * Nodes: site 0 = rim (pelvis frame), site 1 = femoral (femur frame), right-hip
 * coordinates; PST_SHAPE_NODES per ellipse, equally spaced in the ellipse
 * parameter, node 0 at the most superior (+y) point, increasing towards the
 * lateral-most point's anterior side (the parameter direction of pst_ellipse).
 * Scores are in standard deviations of each mode.
 */
#ifndef PST_SHAPE_H
#define PST_SHAPE_H

#include "pst_capsule.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fixed by the compiled-in shape tables (tables/shape_modes.c). Not options. */
#define PST_SHAPE_MODES 4
#define PST_SHAPE_SITES 2
#define PST_SHAPE_NODES 360
/* Scores beyond +-PST_SHAPE_SCORE_MAX standard deviations are rejected. */
#define PST_SHAPE_SCORE_MAX PST_R(3.0)

/* What a shape table describes. sizeof = 4 * sizeof(pst_real) + 2 * sizeof(int)
 * + sizeof(const char *) (double: 48 bytes on x86-64; float: 28 on arm). */
typedef struct pst_shape_info {
    pst_real variance_fraction[PST_SHAPE_MODES]; /* of the total node variance, 0..1 */
    int cohort_size;                             /* hips in the cohort */
    int synthetic;                               /* 1: the synthetic cohort of tools/gen_shape.c */
    const char *source;                          /* one line: what made the table */
} pst_shape_info;

/* The compiled-in shape table's description (never NULL). */
const pst_shape_info *pst_shape_table_info(void);

/*
 * Reconstruct node `node` (0..PST_SHAPE_NODES-1) of `site` (0 rim, 1 femoral):
 * mean + sum_j scores[j] * mode_j. Errors: PST_E_NULL, PST_E_NONFINITE,
 * PST_E_RANGE (|score| > PST_SHAPE_SCORE_MAX, or site/node out of range).
 */
PST_NODISCARD int pst_shape_node(const pst_real scores[PST_SHAPE_MODES], int site, int node,
                                 pst_real out[3]);

/*
 * Best-fit ellipse of n equally spaced nodes (n in 3..PST_SHAPE_NODES):
 * centre = centroid; normal = the covariance eigenvector of least variance,
 * pointing away from the origin (the head centre); inclination and version
 * from the normal as pst_ellipse defines them; semi_ref and semi_perp =
 * sqrt(2 * variance) along the frame's u (lateral-most) and v axes, exact for
 * nodes equally spaced in the parameter of an ellipse with those axes.
 * Errors: PST_E_NULL, PST_E_ARG (n), PST_E_NONFINITE, PST_E_GEOMETRY
 * (degenerate: not a plane curve of positive extent, a normal through the
 * origin's plane, or a plane facing straight lateral), PST_E_RANGE (the fitted
 * ellipse is outside pst_ellipse's ranges).
 */
PST_NODISCARD int pst_ellipse_fit(const pst_real (*nodes)[3], unsigned n, pst_ellipse *out);

/*
 * Attachment geometry for PC scores: both ellipses reconstructed node by node
 * (no buffer) and fitted as pst_ellipse_fit does; wrap_diameter (mm) copied.
 * Scores all zero give the table's mean shape (for the shipped table, the
 * nominal specimen of pst_geometry_nominal, to the table's print precision).
 * Fixed work: 2 sites x 2 passes x PST_SHAPE_NODES nodes x PST_SHAPE_MODES.
 * Errors: as pst_shape_node, PST_E_RANGE (wrap diameter), PST_E_GEOMETRY.
 * *geometry is untouched on error.
 */
PST_NODISCARD int pst_shape_geometry(const pst_real scores[PST_SHAPE_MODES],
                                     pst_real wrap_diameter, pst_geometry *geometry);

#ifdef __cplusplus
}
#endif

#endif /* PST_SHAPE_H */
