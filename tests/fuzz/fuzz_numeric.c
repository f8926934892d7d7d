/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_numeric.c - libFuzzer harness: the numeric API fed arbitrary bit
 * patterns. The input starts from the nominal specimen and applies patches:
 * each patch is one selector byte and sizeof(pst_real) bytes. Selector bit 7
 * clear: the bytes are reinterpreted as a pst_real (any bit pattern: NaN,
 * Inf, subnormal, huge); set: a small decimal value (int16 / 100) so that
 * in-range inputs are reached often. The low bits pick the field.
 * Properties checked (abort = finding): no crash or sanitizer report; when a
 * call returns PST_OK every output is finite and every per-point status is
 * one of the documented ones. Seeds: tests/fuzz/corpus/numeric/. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "pst.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define NTORQ 4
#define NFIELDS (2 * PST_SECTORS + 1 + 15 + 3 + 1 + NTORQ + 1 + 6 + 1)

static int finite_all(const pst_real *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

#define REQUIRE(c)                                                                      \
    do {                                                                                \
        if (!(c)) abort();                                                              \
    } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static pst_capsule cap;
    pst_capsule_params p;
    pst_geometry g;
    pst_pose pose = {30, 10, -20};
    pst_real flexion = 45, angle = 20, radius = 19;
    pst_real tq[NTORQ] = {1, 5, 0.5f, 20};
    pst_real ab[6] = {30, 5, -3, -25, 20, 8};
    pst_real *field[NFIELDS];
    pst_side side;
    pst_dof dof;
    unsigned ntq, i, nf = 0;
    int rc;
    if (size < 3) return 0;
    side = (pst_side)(data[0] & 1);
    dof = (pst_dof)(data[1] % 5); /* 4 is invalid on purpose */
    ntq = 1u + data[2] % NTORQ;
    data += 3;
    size -= 3;
    pst_capsule_params_nominal(&p);
    pst_geometry_nominal(&g);
    for (i = 0; i < PST_SECTORS; i++) field[nf++] = &p.stiffness[i];
    for (i = 0; i < PST_SECTORS; i++) field[nf++] = &p.prestrain[i];
    field[nf++] = &p.twist_deg;
    field[nf++] = &g.rim.centre[0];
    field[nf++] = &g.rim.centre[1];
    field[nf++] = &g.rim.centre[2];
    field[nf++] = &g.rim.inclination_deg;
    field[nf++] = &g.rim.version_deg;
    field[nf++] = &g.rim.semi_ref;
    field[nf++] = &g.rim.semi_perp;
    field[nf++] = &g.femoral.centre[0];
    field[nf++] = &g.femoral.centre[1];
    field[nf++] = &g.femoral.centre[2];
    field[nf++] = &g.femoral.inclination_deg;
    field[nf++] = &g.femoral.version_deg;
    field[nf++] = &g.femoral.semi_ref;
    field[nf++] = &g.femoral.semi_perp;
    field[nf++] = &g.wrap_diameter;
    field[nf++] = &pose.flexion_deg;
    field[nf++] = &pose.adduction_deg;
    field[nf++] = &pose.internal_rotation_deg;
    field[nf++] = &flexion;
    for (i = 0; i < NTORQ; i++) field[nf++] = &tq[i];
    field[nf++] = &angle;
    for (i = 0; i < 6; i++) field[nf++] = &ab[i];
    field[nf++] = &radius;
    while (size >= 1 + sizeof(pst_real)) {
        uint8_t sel = data[0];
        pst_real v;
        if (sel & 0x80) {
            int16_t q;
            memcpy(&q, data + 1, sizeof q);
            v = (pst_real)q / (pst_real)100;
        } else {
            memcpy(&v, data + 1, sizeof v);
        }
        *field[(sel & 0x7f) % NFIELDS] = v;
        data += 1 + sizeof(pst_real);
        size -= 1 + sizeof(pst_real);
    }
    if (size > 0) p.convention = data[0] % 3; /* 2 is invalid on purpose */

    {   /* the fibre-level calls on the raw values */
        pst_fibre_law_out law;
        pst_path path;
        if (pst_fibre_law(ab[0], ab[1], &law) == PST_OK)
            REQUIRE(isfinite(law.tension) && isfinite(law.slope) && isfinite(law.energy));
        if (pst_path_wrap(ab, ab + 3, radius, &path) == PST_OK)
            REQUIRE(isfinite(path.length) && finite_all(path.dl_db, 3) && isfinite(path.wrap_arc));
    }
    rc = pst_capsule_init(&cap, &p, &g, side);
    if (rc != PST_OK) {
        REQUIRE(cap.ready != PST_CAPSULE_READY);
        return 0;
    }
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) {
        const pst_fibre *f = &cap.fibre[i];
        REQUIRE(finite_all(f->origin, 3) && finite_all(f->insertion, 3));
        REQUIRE(isfinite(f->slack_length) && isfinite(f->strain_length) && f->strain_length > 0);
        REQUIRE(isfinite(f->stiffness) && f->stiffness >= 0);
    }
    {
        pst_capsule_load load;
        pst_real forces[PST_SECTORS], r[9], torque;
        pst_pose dp;
        if (pst_pose_rotation(&pose, side, r) == PST_OK) REQUIRE(finite_all(r, 9));
        rc = pst_capsule_load_at(&cap, &pose, &load);
        if (rc == PST_OK) {
            REQUIRE(isfinite(load.flexion_Nm) && isfinite(load.adduction_Nm));
            REQUIRE(isfinite(load.internal_rotation_Nm) && finite_all(load.moment_Nm, 3));
            REQUIRE(isfinite(load.energy_J) && load.energy_J >= 0);
            REQUIRE(isfinite(load.max_tension_N) && load.max_tension_N >= 0);
        }
        if (pst_capsule_sector_forces(&cap, &pose, forces) == PST_OK)
            REQUIRE(finite_all(forces, PST_SECTORS));
        if (pst_dof_pose(dof, flexion, angle, &dp) == PST_OK)
            REQUIRE(isfinite(dp.flexion_deg) && isfinite(dp.adduction_deg) &&
                    isfinite(dp.internal_rotation_deg));
        if (pst_dof_restoring_torque(&cap, dof, flexion, angle, &torque) == PST_OK)
            REQUIRE(isfinite(torque));
    }
    {
        pst_real angles[NTORQ];
        int st[NTORQ];
        rc = pst_laxity_curve(&cap, dof, flexion, tq, ntq, angles, st);
        if (rc == PST_OK) {
            for (i = 0; i < ntq; i++) {
                REQUIRE(isfinite(angles[i]));
                REQUIRE(st[i] == PST_OK || st[i] == PST_E_UNREACHED || st[i] == PST_E_PRELOADED);
                REQUIRE(angles[i] >= -(pst_real)PST_LAXITY_NEG_DEG &&
                        angles[i] <= (pst_real)PST_LAXITY_MAX_DEG);
            }
        }
    }
    return 0;
}
