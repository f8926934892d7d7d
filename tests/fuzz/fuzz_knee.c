/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_knee.c - libFuzzer harness: the knee model (pst_knee.h) on arbitrary
 * numbers (fuzz_util.h).
 * Header: side (+1 right, -1 left, else invalid), mode (bit 0: start from the
 * empty knee, else the anchor; bit 1: mirror; bit 2: the implant from the
 * fields, else the anchor's; bit 3: pst_knee_laxity_eval, the expensive part),
 * the bundle's structure (10 invalid), copies of the bundle appended (0..3).
 * Fields: the bundle (femur, tibia, stiffness, slack length: 8), the implant
 * (2 x 8 + modulus, poisson, thickness), the coordinates (6), the loads (5),
 * the solve's flexion.
 * Calls: pst_knee_init, pst_knee_anchor, pst_knee_anchor_bundle,
 * pst_knee_add_bundle, pst_knee_set_implant, pst_knee_mirror, pst_knee_pose,
 * pst_knee_conformity, pst_knee_eval, pst_knee_solve, pst_knee_laxity_eval.
 * Seeds: tests/fuzz/corpus/knee/ (tests/fuzz/make_seeds.py). */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define NF (8 + 23 + 6 + 5 + 1)

typedef struct fz_case {
    pst_knee_bundle bundle;
    pst_knee_implant implant;
    pst_knee_coords coords;
    pst_knee_loads loads;
    pst_real flexion;
    int side;
    unsigned mode, copies;
} fz_case;

static void read_case(fz_in *in, fz_case *c, const pst_knee *anchor)
{
    pst_real *f[NF];
    unsigned i, k, nf = 0, s = fz_byte(in) % 4;
    c->side = s == 0 ? 1 : s == 1 ? -1 : (int)s;
    c->mode = fz_byte(in);
    if (pst_knee_anchor_bundle(fz_byte(in) % PST_KNEE_ANCHOR_BUNDLES, &c->bundle) != PST_OK) abort();
    c->bundle.structure = (int)(fz_byte(in) % (PST_KNEE_STRUCTURES + 1));
    c->copies = fz_byte(in) % 4;
    c->implant = anchor->implant;
    memset(&c->coords, 0, sizeof c->coords);
    c->coords.flexion = 30;
    memset(&c->loads, 0, sizeof c->loads);
    c->loads.compression = PST_KNEE_LAXITY_COMPRESSION;
    c->flexion = 30;
    for (i = 0; i < 3; i++) f[nf++] = &c->bundle.femur[i];
    for (i = 0; i < 3; i++) f[nf++] = &c->bundle.tibia[i];
    f[nf++] = &c->bundle.stiffness;
    f[nf++] = &c->bundle.slack_length;
    for (k = 0; k < 2; k++) {
        pst_knee_compartment *m = &c->implant.compartment[k];
        for (i = 0; i < 3; i++) f[nf++] = &m->femur_centre[i];
        f[nf++] = &m->femur_radius[0];
        f[nf++] = &m->femur_coronal;
        for (i = 0; i < 3; i++) f[nf++] = &m->insert_centre[i];
        f[nf++] = &m->insert_radius;
        f[nf++] = &m->insert_coronal;
    }
    f[nf++] = &c->implant.modulus;
    f[nf++] = &c->implant.poisson;
    f[nf++] = &c->implant.thickness;
    f[nf++] = &c->coords.flexion;
    f[nf++] = &c->coords.vv;
    f[nf++] = &c->coords.ie;
    f[nf++] = &c->coords.ap;
    f[nf++] = &c->coords.si;
    f[nf++] = &c->coords.ml;
    f[nf++] = &c->loads.compression;
    f[nf++] = &c->loads.vv;
    f[nf++] = &c->loads.ie;
    f[nf++] = &c->loads.ap;
    f[nf++] = &c->loads.ml;
    f[nf++] = &c->flexion;
    fz_patch(in, f, nf);
}

static void check_state(const pst_knee_state *s, unsigned n_bundles)
{
    REQUIRE(fz_finite(&s->coords.flexion, 6) && fz_finite(s->residual, 5));
    REQUIRE(fz_nonneg(s->tension, n_bundles));
    REQUIRE(fz_nonneg(s->structure_force, PST_KNEE_STRUCTURES));
    REQUIRE(fz_nonneg(s->contact_force, 2));
    REQUIRE(fz_finite(&s->contact_centre[0][0], 6) && fz_finite(s->overlap, 2));
    REQUIRE(s->iterations >= 0 && s->iterations <= PST_KNEE_NEWTON_ITER && fz_is_flag(s->converged));
}

/* Builds *knee from the case; the calls that fail leave it as it was. */
static void build(pst_knee *knee, const pst_knee *anchor, const fz_case *c)
{
    unsigned k;
    int rc;
    if (c->mode & 1u) {
        rc = pst_knee_init(knee, c->side);
        REQUIRE(fz_status_valid(rc));
        if (rc != PST_OK) *knee = *anchor;
    } else {
        *knee = *anchor;
    }
    for (k = 0; k < c->copies; k++) {
        unsigned n0 = knee->n_bundles;
        rc = pst_knee_add_bundle(knee, &c->bundle);
        REQUIRE(fz_status_valid(rc) && knee->n_bundles == n0 + (rc == PST_OK));
    }
    if (c->mode & 4u) REQUIRE(fz_status_valid(pst_knee_set_implant(knee, &c->implant)));
    if (c->mode & 2u) REQUIRE(pst_knee_mirror(knee) == PST_OK);
}

/* The protocol: OK or UNREACHED fill the set (flags, finite values), any
 * other error leaves it untouched. */
static void laxity_call(const pst_knee *knee)
{
    static pst_knee_laxity lax;
    int rc, f, i;
    fz_fill(&lax, sizeof lax);
    rc = pst_knee_laxity_eval(knee, &lax);
    REQUIRE(fz_status_valid(rc));
    if (rc != PST_OK && rc != PST_E_UNREACHED) {
        REQUIRE(fz_untouched(&lax, sizeof lax));
        return;
    }
    for (f = 0; f < PST_KNEE_VV_FLEXIONS + PST_KNEE_AP_FLEXIONS; f++)
        for (i = 0; i < PST_KNEE_LAXITY_STEPS; i++) {
            REQUIRE(fz_is_flag(lax.ok[f][i]));
            REQUIRE(f < PST_KNEE_VV_FLEXIONS ? isfinite(lax.vv_deg[f][i])
                                             : isfinite(lax.ap_mm[f - PST_KNEE_VV_FLEXIONS][i]));
        }
    REQUIRE((rc == PST_OK) == (lax.failed == 0));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static pst_knee anchor, knee;
    static int ready;
    static fz_case c;
    pst_rigid pose;
    pst_real ratio[4];
    pst_knee_state st;
    fz_in in;
    int rc;
    if (!ready) {
        if (pst_knee_anchor(&anchor) != PST_OK) abort();
        ready = 1;
    }
    in.p = data;
    in.n = size;
    read_case(&in, &c, &anchor);
    build(&knee, &anchor, &c);
    fz_fill(&pose, sizeof pose);
    if (FZ_CALL(pst_knee_pose(c.side, &c.coords, &pose), &pose, sizeof pose))
        REQUIRE(fz_finite(pose.rotation, 9) && fz_finite(pose.translation, 3));
    fz_fill(ratio, sizeof ratio);
    if (FZ_CALL(pst_knee_conformity(&c.implant, c.flexion, ratio, ratio + 2), ratio, sizeof ratio))
        REQUIRE(fz_nonneg(ratio, 4));
    fz_fill(&st, sizeof st);
    if (FZ_CALL(pst_knee_eval(&knee, &c.coords, &c.loads, &st), &st, sizeof st))
        check_state(&st, knee.n_bundles);
    fz_fill(&st, sizeof st);
    rc = pst_knee_solve(&knee, c.flexion, &c.loads, &c.coords, &st);
    if (rc == PST_E_UNREACHED) { /* the last iterate, not converged */
        check_state(&st, knee.n_bundles);
        REQUIRE(st.converged == 0);
    } else if (FZ_CALL(rc, &st, sizeof st)) {
        check_state(&st, knee.n_bundles);
        REQUIRE(st.converged == 1);
    }
    if (c.mode & 8u) laxity_call(&knee);
    return 0;
}
