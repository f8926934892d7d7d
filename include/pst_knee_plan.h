/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * pst_knee_plan.h - a balancing plan for a knee (nominal or calibrated) on its
 * implant: candidate adjustments of the femoral component, the insert and a
 * graded release of one structure, ranked by a stated balance objective.
 * docs/knee.md ("A balancing plan") describes the method.
 *
 * Adjustments (clinical signs; a left knee is the mirror image, so the same
 * numbers mean the same surgery on either side). They compose after the
 * knee's current component placement (a realigned knee keeps its
 * realignment and is adjusted from there):
 *   vv_deg     coronal rotation of the femoral component about the midpoint
 *              of its two distal condylar points (surface points at 0 deg):
 *              + varus, the medial distal condyle lowered and the lateral
 *              raised (medial extension gap tighter, lateral looser)
 *   ie_deg     axial rotation about the midpoint of its two posterior
 *              condylar points (at 90 deg): + external, the medial posterior
 *              condyle forward and the lateral back (medial flexion gap
 *              looser, lateral tighter)
 *   ap_mm      translation along the femoral x axis: + anterior (flexion gap looser)
 *   si_mm      translation along the femoral y axis: + superior (extension gap looser)
 *   insert_mm  insert thickness: both dish centres moved along the tibial
 *              axis by this and the foundation's thickness changed by it
 *              (+ thicker: every gap tighter)
 *   release    grade g of the named structure: each of its bundles' stiffness
 *              x (1 - g PST_KNEE_PLAN_RELEASE_STIFFNESS) and pre-strain at the
 *              reference pose (all coordinates 0) lowered by
 *              g PST_KNEE_PLAN_RELEASE_PRESTRAIN (L0 = L_ref / (L_ref / L0 - g d))
 *
 * Grid: the full factorial of the levels per dimension, level i of a
 * dimension with n levels and step h at h (i - (n - 1) / 2) (n odd: centred on
 * no change), release grades 0..n-1. Candidate index order: vv slowest, then
 * ie, ap, si, insert, release fastest. At most PST_KNEE_PLAN_MAX_CANDIDATES.
 *
 * Evaluation of a candidate (the quantities of pst_knee_balance_eval): the
 * gaps at 0 and 90 deg under PST_KNEE_GAP_DISTRACTION, and the VV angles at
 * -5 and +5 N*m under PST_KNEE_LAXITY_COMPRESSION at 0 and 90 deg, each one
 * equilibrium solve warm-started from the unadjusted knee's pose under the
 * same load (6 solves). The top n_top are evaluated again in full by
 * pst_knee_balance_eval (gaps, VV rows, structure and contact forces) and
 * re-ranked on those values, and the first n_adl of them get an ADL cycle
 * (pst_knee_adl_eval, 100 frames of adl_activity).
 *
 * Objective (mm^2; smaller is better), with gaps g[f][c] (f: 0 / 90 deg, c:
 * medial / lateral), mean gap m_f, VV laxity x_f = vv(+5 N*m) - vv(-5 N*m):
 *   ml_0   = g[0][0] - g[0][1]          medial minus lateral, extension
 *   ml_90  = g[1][0] - g[1][1]          medial minus lateral, flexion
 *   ef     = m_0 - m_90                 extension minus flexion
 *   vv_f   = x_f - hi if x_f > hi, lo - x_f if x_f < lo, else 0 (deg)
 *   change = sum over the dimensions of (level offset from no change)^2
 *            (grid steps; release grade counted as its offset)
 *   J = ml_0^2 + ml_90^2 + ef^2 + w_vv (vv_0^2 + vv_90^2) + w_change change
 * A candidate whose solves do not all converge is ranked after every one that
 * does. Ties (equal J, as compared in pst_real) go to the smaller candidate
 * index: the ranking is deterministic.
 */
#ifndef PST_KNEE_PLAN_H
#define PST_KNEE_PLAN_H

#include "pst_config.h"
#include "pst_knee.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef PST_KNEE_PLAN_MAX_CANDIDATES
#define PST_KNEE_PLAN_MAX_CANDIDATES 512 /* candidates of one plan (the grid's product) */
#endif
#define PST_KNEE_PLAN_TOP 5              /* plans evaluated in full */
#define PST_KNEE_PLAN_DIMS 6             /* vv, ie, ap, si, insert, release */
#define PST_KNEE_PLAN_LEVELS_MAX 9       /* levels of one dimension */
#define PST_KNEE_PLAN_STEP_DEG_MAX PST_R(2.0) /* degrees per rotation level */
#define PST_KNEE_PLAN_STEP_MM_MAX PST_R(2.0)  /* mm per translation or insert level */
#define PST_KNEE_PLAN_RELEASE_STIFFNESS PST_R(0.1)  /* stiffness fraction removed per release grade */
#define PST_KNEE_PLAN_RELEASE_PRESTRAIN PST_R(0.01) /* pre-strain removed per release grade */
#define PST_KNEE_PLAN_WEIGHT_MAX PST_R(1e3)
#define PST_KNEE_PLAN_WINDOW_MAX PST_R(45.0) /* degrees, the VV laxity window's bound */

/* The grid's dimensions: indices into levels[] and step[] of the options. */
typedef enum pst_knee_plan_dim {
    PST_KNEE_PLAN_VV = 0,
    PST_KNEE_PLAN_IE = 1,
    PST_KNEE_PLAN_AP = 2,
    PST_KNEE_PLAN_SI = 3,
    PST_KNEE_PLAN_INSERT = 4,
    PST_KNEE_PLAN_RELEASE = 5
} pst_knee_plan_dim;

/* Options (pst_knee_plan_defaults fills them). levels[d]: 1..PST_KNEE_PLAN_LEVELS_MAX,
 * odd for d < PST_KNEE_PLAN_RELEASE (release: grades 0..levels-1); step[d] > 0
 * (degrees for vv, ie, mm otherwise; release: unused). vv_window[0] <= [1] in
 * [0, PST_KNEE_PLAN_WINDOW_MAX]. n_adl <= n_top <= PST_KNEE_PLAN_TOP, n_top >= 1.
 * sizeof = (PST_KNEE_PLAN_DIMS + 4) * sizeof(pst_real) + (PST_KNEE_PLAN_DIMS + 4) * sizeof(int)
 * (120 / 80 B). */
typedef struct pst_knee_plan_options {
    int levels[PST_KNEE_PLAN_DIMS];
    pst_real step[PST_KNEE_PLAN_DIMS];
    int release_structure;     /* pst_knee_structure released by the release dimension */
    int n_top;                 /* plans evaluated in full */
    int n_adl;                 /* of those, the first n_adl get an ADL cycle */
    int adl_activity;          /* pst_knee_activity */
    pst_real vv_window[2];     /* deg, target window of the VV laxity at 0 and 90 deg */
    pst_real w_vv;             /* mm^2 per deg^2 */
    pst_real w_change;         /* mm^2 per squared grid step */
} pst_knee_plan_options;

/* One adjustment (the header comment). sizeof = 5 * sizeof(pst_real) + 2 * sizeof(int) (48 / 28 B). */
typedef struct pst_knee_plan_adjust {
    pst_real vv_deg, ie_deg, ap_mm, si_mm, insert_mm;
    int release_structure;     /* pst_knee_structure */
    int release_grade;         /* 0: no release */
} pst_knee_plan_adjust;

/* The objective's terms (the header comment). sizeof = 7 * sizeof(pst_real) (56 / 28 B). */
typedef struct pst_knee_plan_terms {
    pst_real ml_0, ml_90, ef;  /* mm, signed */
    pst_real vv_0, vv_90;      /* deg outside the window, >= 0 */
    pst_real change;           /* squared grid steps */
    pst_real objective;        /* mm^2 */
} pst_knee_plan_terms;

/* A ranked candidate (fast evaluation). sizeof = 13 * sizeof(pst_real) + 2 * sizeof(int)
 * (112 / 60 B). */
typedef struct pst_knee_plan_candidate {
    int index;                 /* in the grid's order */
    int converged;             /* 1 when its 6 solves converged */
    pst_knee_plan_terms terms;
    pst_real gap[2][2];        /* mm, [0 / 90 deg][medial, lateral] */
    pst_real vv_laxity[2];     /* deg at 0 / 90 deg */
} pst_knee_plan_candidate;

/* A plan evaluated in full. sizeof (x86-64) = 560 B double, 288 B float
 * (tests/test_knee_plan.c prints it). */
typedef struct pst_knee_plan_detail {
    int index;                 /* candidate index */
    int has_adl;               /* 1 when adl_ap_range was computed */
    pst_knee_plan_adjust adjust;
    pst_knee_plan_terms terms; /* from balance */
    pst_knee_balance balance;  /* pst_knee_balance_eval of the adjusted knee */
    pst_real vv_laxity[2];     /* deg at 0 / 90 deg (from balance) */
    pst_real adl_ap_range[2];  /* mm, medial / lateral low point over the cycle */
    int adl_failed;            /* ADL frames that did not converge */
} pst_knee_plan_detail;

/* The plan: every candidate ranked (rank[0] best), the baseline (no change:
 * the terms of the unadjusted knee from pst_knee_balance_eval) and the top
 * n_top in full; baseline.index is -1. sizeof (x86-64) = 60720 B double, 32460 B float by default
 * (tests/test_knee_plan.c prints it). */
typedef struct pst_knee_plan_result {
    unsigned n_candidates;
    unsigned n_unconverged;    /* candidates whose solves did not all converge */
    int n_top;
    pst_knee_plan_detail baseline;
    pst_knee_plan_detail top[PST_KNEE_PLAN_TOP];
    pst_knee_plan_candidate rank[PST_KNEE_PLAN_MAX_CANDIDATES];
} pst_knee_plan_result;

/* Scratch of one plan (caller-owned; contents unspecified after).
 * sizeof (x86-64) = 23344 B double, 12092 B float (tests/test_knee_plan.c prints it). */
typedef struct pst_knee_plan_work {
    pst_knee knee;             /* the adjusted knee */
    pst_knee_state state;
    pst_knee_coords start[2][3]; /* unadjusted poses: [0 / 90][distracted, -5, +5 N*m] */
    pst_knee_adl adl;
    pst_knee_frame frames[PST_KNEE_ADL_FRAMES];
    pst_knee_plan_detail swap;   /* the scratch below keeps the Cortex-M4F stack of pst_knee_plan */
    pst_knee_plan_candidate held; /* within a few words of pst_knee_balance_eval's */
    pst_knee_plan_adjust adjust;
    pst_knee_coords neutral;
    pst_knee_loads loads;
    pst_real vv[2];
    pst_real change;
    int off[PST_KNEE_PLAN_DIMS];
} pst_knee_plan_work;

/* The default options: vv and ie 5 levels of 1 deg, ap and si 3 levels of
 * 1 mm, insert and release 1 level (none; insert step 1 mm, release the
 * superficial MCL): 225 candidates; n_top 5, n_adl 3 (gait), VV window
 * [0.5, 5] deg, w_vv 1, w_change 0.01. Errors: PST_E_NULL. */
PST_NODISCARD int pst_knee_plan_defaults(pst_knee_plan_options *out);

/* The adjustment of candidate `index` of the grid. Errors: PST_E_NULL,
 * PST_E_ARG (index beyond the grid), the option errors of pst_knee_plan. */
PST_NODISCARD int pst_knee_plan_candidate_adjust(const pst_knee_plan_options *options, unsigned index,
                                                 pst_knee_plan_adjust *out);

/* out = knee with the adjustment applied (out may be knee). Errors: PST_E_NULL,
 * PST_E_ARG (out overlapping adjust, or knee without being it; no implant set, an unknown release structure, release_grade
 * outside 0..9), PST_E_NONFINITE, PST_E_RANGE (|vv|, |ie| > 10 deg, |ap|,
 * |si|, |insert| > 10 mm, an insert thinner than 0.5 mm, a release that
 * leaves no positive slack length); out untouched on error. */
PST_NODISCARD int pst_knee_plan_apply(const pst_knee *knee, const pst_knee_plan_adjust *adjust, pst_knee *out);

/* The objective's terms of a balance (the header comment). Errors: PST_E_NULL,
 * PST_E_NONFINITE (a non-finite balance), the option errors of pst_knee_plan. */
PST_NODISCARD int pst_knee_plan_terms_of(const pst_knee_plan_options *options, const pst_knee_balance *balance,
                                         pst_real change, pst_knee_plan_terms *out);

/* Rank the grid for the knee. Returns PST_OK (out filled), or PST_E_NULL;
 * PST_E_ARG (options: a level count outside 1..PST_KNEE_PLAN_LEVELS_MAX, an
 * even one for vv..insert, a grid above PST_KNEE_PLAN_MAX_CANDIDATES, an
 * unknown release structure or activity, n_top / n_adl; work overlapping
 * knee or out); PST_E_NONFINITE, PST_E_RANGE (a step outside
 * (0, PST_KNEE_PLAN_STEP_*_MAX], the window or a weight outside its range,
 * a grid reaching an adjustment pst_knee_plan_apply refuses); PST_E_UNREACHED
 * when the unadjusted knee's balance is not reached; other errors of
 * pst_knee_solve. out untouched on argument errors. */
PST_NODISCARD int pst_knee_plan(const pst_knee *knee, const pst_knee_plan_options *options,
                                pst_knee_plan_work *work, pst_knee_plan_result *out);

#ifdef __cplusplus
}
#endif

#endif /* PST_KNEE_PLAN_H */
