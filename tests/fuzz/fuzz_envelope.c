/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_envelope.c - libFuzzer harness: the implant, the manoeuvres, the map
 * and the what-if ranking on arbitrary numbers (fuzz_util.h).
 * Header: side (2 invalid), liner (3 invalid), bone_limits (2 invalid),
 * manoeuvre (2 invalid), mode (bit 0: the map, bit 1: up to PST_WHATIF_MAX + 1
 * alternatives, else 0..4), alternative count, default-set size, then kind
 * (11 invalid) and sector mask of the first four alternatives.
 * Fields: the capsule (28, fuzz_util.h), the implant's 14 reals, the pose
 * (3), t, the map threshold, value and value2 of the first four alternatives.
 * Calls: pst_implant_nominal, pst_implant_check, pst_implant_half_angles,
 * pst_impingement_at, pst_implant_axes, pst_implant_bearing_diameter,
 * pst_implant_capsule, pst_manoeuvre_pose, pst_manoeuvre_torque,
 * pst_manoeuvre_eval, pst_envelope_map_eval, pst_whatif_default_set,
 * pst_whatif_eval. Seeds: tests/fuzz/corpus/envelope/ (tests/fuzz/make_seeds.py). */
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define NALT 4
#define NRES (PST_WHATIF_MAX + 2)
#define NF (FZ_CAPSULE_FIELDS + 14 + 3 + 2 + 2 * NALT)

typedef struct fz_case {
    pst_capsule_params p;
    pst_geometry g;
    pst_implant im;
    pst_pose pose;
    pst_real t, threshold;
    pst_alternative alt[NRES];
    pst_side side;
    int which;
    unsigned mode, n_alt, max_default;
} fz_case;

static void read_case(fz_in *in, fz_case *c)
{
    pst_real *f[NF];
    unsigned i, nf;
    c->side = (pst_side)(fz_byte(in) % 3);
    pst_implant_nominal(&c->im);
    c->im.liner = (int)(fz_byte(in) % 4);
    c->im.bone_limits = (int)(fz_byte(in) % 3);
    c->which = (int)(fz_byte(in) % 3);
    c->mode = fz_byte(in);
    c->n_alt = fz_byte(in) % ((c->mode & 2u) ? NRES : NALT + 1);
    c->max_default = fz_byte(in) % (PST_WHATIF_DEFAULT_MAX + 3);
    memset(c->alt, 0, sizeof c->alt);
    for (i = 0; i < NRES; i++) c->alt[i].kind = (int)(i % PST_ALT_KINDS);
    for (i = 0; i < NALT; i++) {
        c->alt[i].kind = (int)(fz_byte(in) % (PST_ALT_KINDS + 1));
        c->alt[i].sectors = (int)(fz_byte(in) % 66);
    }
    for (i = 0; i < NRES; i++) {
        c->alt[i].value = (pst_real)(c->alt[i].kind == PST_ALT_RELEASE ? 0.5 : 2);
        c->alt[i].value2 = 45;
        if (c->alt[i].sectors == 0) c->alt[i].sectors = 1;
    }
    nf = fz_capsule_fields(&c->p, &c->g, f);
    {
        pst_implant *m = &c->im;
        pst_real *r[14];
        r[0] = &m->cup_inclination_deg;
        r[1] = &m->cup_anteversion_deg;
        r[2] = &m->stem_anteversion_deg;
        r[3] = &m->neck_shaft_deg;
        r[4] = &m->head_diameter_mm;
        r[5] = &m->neck_diameter_mm;
        r[6] = &m->lip_height_mm;
        r[7] = &m->lip_position_deg;
        r[8] = &m->outer_diameter_mm;
        r[9] = &m->head_offset_mm;
        r[10] = &m->bone_flexion_max_deg;
        r[11] = &m->bone_extension_max_deg;
        r[12] = &m->bone_ir_max_deg;
        r[13] = &m->bone_er_max_deg;
        for (i = 0; i < 14; i++) f[nf++] = r[i];
    }
    c->pose.flexion_deg = 90;
    c->pose.adduction_deg = 0;
    c->pose.internal_rotation_deg = 30;
    c->t = 20;
    c->threshold = PST_MAP_THRESHOLD_NM;
    f[nf++] = &c->pose.flexion_deg;
    f[nf++] = &c->pose.adduction_deg;
    f[nf++] = &c->pose.internal_rotation_deg;
    f[nf++] = &c->t;
    f[nf++] = &c->threshold;
    for (i = 0; i < NALT; i++) {
        f[nf++] = &c->alt[i].value;
        f[nf++] = &c->alt[i].value2;
    }
    fz_patch(in, f, nf);
}

static int unit(const pst_real v[3])
{
    pst_real n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return fabs(n - 1) < (pst_real)1e-4;
}

static void implant_calls(const fz_case *c)
{
    pst_half_angles h;
    pst_impingement imp;
    pst_real a[3], d[3], dia;
    REQUIRE(fz_status_valid(pst_implant_check(&c->im)));
    fz_fill(&h, sizeof h);
    if (FZ_CALL(pst_implant_half_angles(&c->im, &h), &h, sizeof h)) {
        REQUIRE(fz_finite(&h.rim_deg, 4) && h.rim_deg > 0 && h.rim_deg <= 90);
        REQUIRE(h.lip_deg <= h.rim_deg && h.lip_deg > 0 && h.inner_deg > 0 && h.inner_deg <= 90);
    }
    fz_fill(&imp, sizeof imp);
    if (FZ_CALL(pst_impingement_at(&c->im, &c->pose, &imp), &imp, sizeof imp)) {
        REQUIRE(isfinite(imp.clearance_deg) && imp.neck_cup_deg >= 0 && imp.neck_cup_deg <= 180);
        REQUIRE(imp.azimuth_deg >= 0 && imp.azimuth_deg < 360);
        REQUIRE(imp.feature >= PST_IMP_RIM && imp.feature <= PST_IMP_BONE);
    }
    fz_fill(a, sizeof a);
    fz_fill(d, sizeof d);
    if (FZ_CALL(pst_implant_axes(&c->im, a, d), a, sizeof a)) REQUIRE(unit(a) && unit(d));
    else REQUIRE(fz_untouched(d, sizeof d));
    fz_fill(&dia, sizeof dia);
    if (FZ_CALL(pst_implant_bearing_diameter(&c->im, &dia), &dia, sizeof dia))
        REQUIRE(isfinite(dia) && dia > 0);
}

static void check_manoeuvre(const pst_manoeuvre_result *m)
{
    const pst_real span = (pst_real)PST_PATH_SPAN_DEG;
    REQUIRE(fz_finite(&m->capsule_limit_deg, 4) && fz_finite(m->torques_at_impingement_Nm, 3));
    REQUIRE(fz_finite(m->sector_forces_N, PST_SECTORS) && isfinite(m->torque_at_profile_end_Nm));
    REQUIRE(m->capsule_status == PST_OK || m->capsule_status == PST_E_UNREACHED ||
            m->capsule_status == PST_E_PRELOADED);
    REQUIRE(m->impingement_status == PST_OK || m->impingement_status == PST_E_UNREACHED ||
            m->impingement_status == PST_E_IMPINGED);
    REQUIRE(m->margin_kind >= PST_MARGIN_EXACT && m->margin_kind <= PST_MARGIN_NONE);
    REQUIRE(m->feature >= PST_IMP_RIM && m->feature <= PST_IMP_BONE);
    REQUIRE(m->capsule_limit_deg >= 0 && m->capsule_limit_deg <= span);
    REQUIRE(m->impingement_deg >= 0 && m->impingement_deg <= span);
    REQUIRE(m->margin_deg >= -span && m->margin_deg <= span);
    REQUIRE(m->margin_kind != PST_MARGIN_NONE || m->margin_deg == 0);
    REQUIRE(m->torque_at_impingement_Nm >= 0 && m->torque_at_profile_end_Nm >= 0);
    REQUIRE(fz_nonneg(m->sector_forces_N, PST_SECTORS));
}

static void manoeuvre_calls(const pst_capsule *cap, const fz_case *c)
{
    pst_pose pose;
    pst_path_torque tq;
    pst_manoeuvre_result m;
    fz_fill(&pose, sizeof pose);
    if (FZ_CALL(pst_manoeuvre_pose((pst_manoeuvre)c->which, c->t, &pose), &pose, sizeof pose))
        REQUIRE(fz_finite(&pose.flexion_deg, 3));
    fz_fill(&tq, sizeof tq);
    if (FZ_CALL(pst_manoeuvre_torque(cap, (pst_manoeuvre)c->which, c->t, &tq), &tq, sizeof tq))
        REQUIRE(fz_finite(&tq.flexion_Nm, 4) && tq.combined_Nm >= 0);
    fz_fill(&m, sizeof m);
    if (FZ_CALL(pst_manoeuvre_eval(cap, &c->im, (pst_manoeuvre)c->which, &m), &m, sizeof m))
        check_manoeuvre(&m);
}

static void map_call(const pst_capsule *cap, const fz_case *c)
{
    static pst_envelope_map map;
    int i, j, k;
    fz_fill(&map, sizeof map);
    if (!FZ_CALL(pst_envelope_map_eval(cap, &c->im, c->threshold, &map), &map, sizeof map)) return;
    REQUIRE(map.threshold_Nm == c->threshold && isfinite(map.worst_margin_deg));
    for (i = 0; i < PST_MAP_FLEXIONS; i++)
        for (j = 0; j < PST_MAP_ADDUCTIONS; j++)
            for (k = 0; k < 2; k++) {
                const pst_map_dir *d = &map.cell[i][j][k];
                REQUIRE(fz_finite(&d->capsule_deg, 3));
                REQUIRE(d->capsule_deg >= -(pst_real)PST_LAXITY_NEG_DEG && d->capsule_deg <= PST_LAXITY_MAX_DEG);
                REQUIRE(d->impingement_deg >= 0 && d->impingement_deg <= PST_LAXITY_MAX_DEG);
                REQUIRE(fz_point_status(d->capsule_status));
                REQUIRE(d->impingement_status == PST_OK || d->impingement_status == PST_E_UNREACHED ||
                        d->impingement_status == PST_E_IMPINGED);
                REQUIRE(d->margin_kind >= PST_MARGIN_EXACT && d->margin_kind <= PST_MARGIN_NONE);
                REQUIRE(d->protection >= PST_PROTECTED && d->protection <= PST_CLEAR);
            }
}

static void whatif_calls(const fz_case *c, pst_alternative *alt)
{
    static pst_whatif_result res[NRES];
    static pst_whatif_work work;
    static pst_alternative def[PST_WHATIF_DEFAULT_MAX + 2];
    unsigned order[NRES], n, k, seen[NRES];
    int rc;
    fz_fill(def, sizeof def);
    fz_fill(&n, sizeof n);
    if (FZ_CALL(pst_whatif_default_set(&c->im, def, c->max_default, &n), def, sizeof def)) {
        REQUIRE(n >= 1 && n <= c->max_default && n <= PST_WHATIF_DEFAULT_MAX);
        REQUIRE(fz_untouched(def + n, (PST_WHATIF_DEFAULT_MAX + 2 - n) * sizeof *def));
        for (k = NALT; k < n && k < PST_WHATIF_DEFAULT_MAX; k++) alt[k] = def[k]; /* the first NALT stay fuzzed */
    }
    fz_fill(res, sizeof res);
    fz_fill(order, sizeof order);
    rc = pst_whatif_eval(&c->p, &c->g, c->side, &c->im, alt, c->n_alt, res, order, &work);
    FZ_CALL(rc, order, sizeof order);
    if (rc != PST_OK) {
        REQUIRE(fz_untouched(res, sizeof res));
        return;
    }
    REQUIRE(c->n_alt >= 1 && c->n_alt <= PST_WHATIF_MAX);
    REQUIRE(fz_untouched(res + c->n_alt, (NRES - c->n_alt) * sizeof *res));
    memset(seen, 0, sizeof seen);
    for (k = 0; k < c->n_alt; k++) {
        const pst_whatif_result *r;
        REQUIRE(order[k] < c->n_alt && !seen[order[k]]);
        seen[order[k]] = 1;
        r = &res[order[k]];
        REQUIRE(r->rank == (int)k + 1 && fz_status_valid(r->status));
        if (r->status != PST_OK) continue;
        check_manoeuvre(&r->manoeuvre[0]);
        check_manoeuvre(&r->manoeuvre[1]);
        REQUIRE(fz_finite(&r->worst_margin_deg, 3) && fz_is_flag(r->worst));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static pst_capsule cap, icap;
    static fz_case c;
    fz_in in;
    int rc;
    in.p = data;
    in.n = size;
    read_case(&in, &c);
    implant_calls(&c);
    if (pst_capsule_init(&cap, &c.p, &c.g, c.side) != PST_OK) fz_fill(&cap, sizeof cap);
    fz_fill(&icap, sizeof icap);
    rc = pst_implant_capsule(&cap, &c.im, &icap);
    REQUIRE(fz_status_valid(rc));
    if (rc == PST_OK) fz_check_capsule(&icap);
    else REQUIRE(icap.ready != PST_CAPSULE_READY);
    manoeuvre_calls(&icap, &c);
    if (c.mode & 1u) map_call(&icap, &c);
    whatif_calls(&c, c.alt);
    return 0;
}
