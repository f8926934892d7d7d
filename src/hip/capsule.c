/* SPDX-License-Identifier: BSD-3-Clause */
/* capsule.c - hip capsule geometry (attachment ellipses, sectors, twist), joint
 * kinematics and the capsule's generalised torques. */
#include "hip/hip.h"

void pst_capsule_params_nominal(pst_capsule_params *p)
{
    /* Table 4.2 means (Chapter 4) */
    static const pst_real k[PST_SECTORS] = {PST_R(61.0), PST_R(62.3), PST_R(58.5),
                                            PST_R(53.9), PST_R(70.5), PST_R(50.4)};
    static const pst_real e[PST_SECTORS] = {PST_R(0.99), PST_R(0.71), PST_R(0.62),
                                            PST_R(0.57), PST_R(0.48), PST_R(0.57)};
    int s;
    if (p == NULL) return;
    for (s = 0; s < PST_SECTORS; s++) {
        p->stiffness[s] = k[s];
        p->prestrain[s] = e[s];
    }
    p->twist_deg = PST_NOMINAL_TWIST_DEG;
    p->convention = PST_PRESTRAIN_OFFSET;
}

int pst_ellipse_check(const pst_ellipse *e)
{
    if (!pst_finite3(e->centre) || !pst_is_finite(e->inclination_deg) ||
        !pst_is_finite(e->version_deg) || !pst_is_finite(e->semi_ref) ||
        !pst_is_finite(e->semi_perp))
        return PST_E_NONFINITE;
    if (!(e->inclination_deg > PST_R(0.0) && e->inclination_deg < PST_R(180.0)) ||
        !(e->version_deg >= PST_R(-60.0) && e->version_deg <= PST_R(60.0)) ||
        !(e->semi_ref > PST_R(0.0) && e->semi_ref <= PST_R(80.0)) ||
        !(e->semi_perp > PST_R(0.0) && e->semi_perp <= PST_R(80.0)) ||
        pst_norm3(e->centre) > PST_R(150.0))
        return PST_E_RANGE;
    return PST_OK;
}

int pst_plane_frame(const pst_real n[3], pst_real u[3], pst_real v[3])
{
    pst_real len;
    /* lateral (+z) projected onto the plane */
    u[0] = -n[2] * n[0];
    u[1] = -n[2] * n[1];
    u[2] = PST_R(1.0) - n[2] * n[2];
    len = pst_norm3(u);
    /* a plane facing straight lateral has no lateral-most point */
    if (len < PST_R(0.05)) return PST_E_GEOMETRY;
    u[0] /= len;
    u[1] /= len;
    u[2] /= len;
    pst_cross3(u, n, v);
    return PST_OK;
}

/* In-plane frame of an ellipse: n normal, u towards the lateral-most point,
 * v = u x n (anterior for both attachment ellipses). */
static int frame(const pst_ellipse *e, pst_real n[3], pst_real u[3], pst_real v[3])
{
    pst_real i = e->inclination_deg * PST_DEG, w = e->version_deg * PST_DEG;
    n[0] = PST_M(sin)(w);
    n[1] = PST_M(cos)(i) * PST_M(cos)(w);
    n[2] = PST_M(sin)(i) * PST_M(cos)(w);
    return pst_plane_frame(n, u, v);
}

int pst_ellipse_frame(const pst_ellipse *e, pst_real normal[3], pst_real u[3], pst_real v[3])
{
    pst_real n[3], a[3], b[3];
    int rc;
    if (e == NULL || normal == NULL || u == NULL || v == NULL) return PST_E_NULL;
    if (pst_overlaps(normal, 3 * sizeof *normal, e, sizeof *e) || pst_overlaps(u, 3 * sizeof *u, e, sizeof *e) ||
        pst_overlaps(v, 3 * sizeof *v, e, sizeof *e) || pst_overlaps(normal, 3 * sizeof *normal, u, 3 * sizeof *u) ||
        pst_overlaps(normal, 3 * sizeof *normal, v, 3 * sizeof *v) || pst_overlaps(u, 3 * sizeof *u, v, 3 * sizeof *v))
        return PST_E_ARG;
    if (!pst_is_finite(e->inclination_deg) || !pst_is_finite(e->version_deg))
        return PST_E_NONFINITE;
    if ((rc = frame(e, n, a, b)) != PST_OK) return rc;
    for (rc = 0; rc < 3; rc++) {
        normal[rc] = n[rc];
        u[rc] = a[rc];
        v[rc] = b[rc];
    }
    return PST_OK;
}

/* Place an ellipse's centre at `offset` mm along its normal from the head
 * centre plus (du, dv) mm along its in-plane axes u, v. */
static void place_centre(pst_ellipse *e, pst_real offset, pst_real du, pst_real dv)
{
    pst_real u[3], v[3], n[3];
    int k;
    for (k = 0; k < 3; k++) e->centre[k] = PST_R(0.0);
    if (frame(e, n, u, v) != PST_OK) return; /* not reached for the nominal angles */
    for (k = 0; k < 3; k++) e->centre[k] = offset * n[k] + du * u[k] + dv * v[k];
}

/*
 * Nominal specimen (README "Nominal specimen"): Table 4.1 mean orientations;
 * sizes and positions chosen by tools/tune_nominal.c inside a plausible
 * anatomical box so that the Table 4.2 population approaches the Chapter-4
 * population laxity. The rim: 60 x 60 mm just beyond the labrum, its plane
 * 10 mm out of the head centre, shifted 8 mm inferior and 4.3 mm anterior.
 * The insertion: 56 mm superior-inferior (greater to lesser trochanter) by
 * 20 mm antero-posterior, 33.3 mm down the neck, its centre 11.1 mm below
 * the neck axis. Wrapped sphere: a 38 mm dual-mobility liner.
 */
void pst_geometry_nominal(pst_geometry *g)
{
    if (g == NULL) return;
    g->rim.inclination_deg = PST_R(137.9);
    g->rim.version_deg = PST_R(18.5);
    g->rim.semi_ref = PST_R(29.9);
    g->rim.semi_perp = PST_R(30.0);
    place_centre(&g->rim, PST_R(10.0), PST_R(-8.0), PST_R(4.3));
    g->femoral.inclination_deg = PST_R(124.1);
    g->femoral.version_deg = PST_R(0.0);
    g->femoral.semi_ref = PST_R(28.0);
    g->femoral.semi_perp = PST_R(10.0);
    place_centre(&g->femoral, PST_R(33.3), PST_R(-11.1), PST_R(-1.3));
    g->wrap_diameter = PST_R(38.0);
}

static void ellipse_point(const pst_ellipse *e, const pst_real u[3], const pst_real v[3],
                          pst_real t, pst_real out[3])
{
    pst_real cu = e->semi_ref * PST_M(cos)(t), sv = e->semi_perp * PST_M(sin)(t);
    out[0] = e->centre[0] + cu * u[0] + sv * v[0];
    out[1] = e->centre[1] + cu * u[1] + sv * v[1];
    out[2] = e->centre[2] + cu * u[2] + sv * v[2];
}

static int check_params(const pst_capsule_params *p)
{
    int s;
    if (!pst_is_finite(p->twist_deg)) return PST_E_NONFINITE;
    for (s = 0; s < PST_SECTORS; s++)
        if (!pst_is_finite(p->stiffness[s]) || !pst_is_finite(p->prestrain[s]))
            return PST_E_NONFINITE;
    if (p->convention != PST_PRESTRAIN_OFFSET && p->convention != PST_PRESTRAIN_RATIO)
        return PST_E_ARG;
    for (s = 0; s < PST_SECTORS; s++) {
        if (!(p->stiffness[s] > PST_R(0.0) && p->stiffness[s] <= PST_STIFFNESS_MAX))
            return PST_E_RANGE;
        if (!(p->prestrain[s] >= PST_PRESTRAIN_MIN && p->prestrain[s] <= PST_PRESTRAIN_MAX))
            return PST_E_RANGE;
    }
    if (PST_M(fabs)(p->twist_deg) > PST_TWIST_MAX_DEG) return PST_E_RANGE;
    return PST_OK;
}

void pst_prestrain_lengths(int convention, pst_real pre, pst_real neutral_length,
                           pst_real *slack_length, pst_real *strain_length)
{
    if (convention == PST_PRESTRAIN_OFFSET) {
        /* strain = L / L_ref - 2 + p: slack (2 - p) L_ref, normalised by L_ref */
        *slack_length = (PST_R(2.0) - pre) * neutral_length;
        *strain_length = neutral_length;
    } else {
        /* ratio: slack = L_ref / p, strain = L p / L_ref - 1 */
        *slack_length = neutral_length / pre;
        *strain_length = *slack_length;
    }
}

pst_real pst_prestrain_tension_partial(int convention, pst_real pre, pst_real len,
                                       pst_real slack_length, const pst_fibre_law_out *law)
{
    if (convention == PST_PRESTRAIN_OFFSET) return law->slope; /* d strain / d p = 1 */
    /* stiffness k L_ref / p and strain L p / L_ref - 1 both depend on p */
    return -law->tension / pre + law->slope * len / (slack_length * pre);
}

int pst_capsule_init(pst_capsule *cap, const pst_capsule_params *p, const pst_geometry *g,
                     pst_side side)
{
    pst_real ur[3], vr[3], uf[3], vf[3], n[3];
    pst_real radius;
    int s, j, rc;
    if (cap == NULL) return PST_E_NULL;
    if (PST_OVERLAP(cap, p) || PST_OVERLAP(cap, g)) return PST_E_ARG; /* nothing written */
    cap->ready = 0;
    if (p == NULL || g == NULL) return PST_E_NULL;
    if ((unsigned)side > (unsigned)PST_SIDE_LEFT) return PST_E_ARG;
    if ((rc = check_params(p)) != PST_OK) return rc;
    if ((rc = pst_ellipse_check(&g->rim)) != PST_OK) return rc;
    if ((rc = pst_ellipse_check(&g->femoral)) != PST_OK) return rc;
    if (!pst_is_finite(g->wrap_diameter)) return PST_E_NONFINITE;
    if (!(g->wrap_diameter >= PST_WRAP_DIAMETER_MIN && g->wrap_diameter <= PST_WRAP_DIAMETER_MAX))
        return PST_E_RANGE;
    if ((rc = frame(&g->rim, n, ur, vr)) != PST_OK) return rc;
    if ((rc = frame(&g->femoral, n, uf, vf)) != PST_OK) return rc;
    radius = PST_R(0.5) * g->wrap_diameter;
    for (s = 0; s < PST_SECTORS; s++) {
        /* sector stiffness shared by its parallel fibres (N/mm each) */
        pst_real k_fibre = p->stiffness[s] / (pst_real)PST_FIBRES_PER_SECTOR;
        pst_real pre = p->prestrain[s];
        for (j = 0; j < PST_FIBRES_PER_SECTOR; j++) {
            pst_fibre *f = &cap->fibre[s * PST_FIBRES_PER_SECTOR + j];
            pst_real t = (PST_R(60.0) * (pst_real)s +
                          PST_R(60.0) * ((pst_real)j + PST_R(0.5)) / (pst_real)PST_FIBRES_PER_SECTOR) *
                         PST_DEG;
            pst_path_state path;
            ellipse_point(&g->rim, ur, vr, t, f->origin);
            ellipse_point(&g->femoral, uf, vf, t + p->twist_deg * PST_DEG, f->insertion);
            if (side == PST_SIDE_LEFT) { /* mirror through the sagittal plane */
                f->origin[2] = -f->origin[2];
                f->insertion[2] = -f->insertion[2];
            }
            f->group = s;
            if ((rc = pst_fibre_prepare(f, radius)) != PST_OK) return rc;
            /* the neutral path, by the kernel every evaluation uses */
            if ((rc = pst_path_eval(f, f->insertion, &path)) != PST_OK) return rc;
            pst_prestrain_lengths(p->convention, pre, path.length, &f->slack_length,
                                  &f->strain_length);
            f->stiffness = k_fibre * f->strain_length;
            PST_ASSERT(f->strain_length > PST_R(0.0) && f->stiffness >= PST_R(0.0)); /* checked params */
        }
    }
    PST_ASSERT(radius > PST_R(0.0));
    cap->wrap_radius = radius;
    cap->side = (int)side;
    cap->ready = PST_CAPSULE_READY;
    return PST_OK;
}

/* Rz(f) Rx(a) Ry(r) from the cosines and (side-signed) sines. */
void pst_rotation_cs(pst_real cf, pst_real sf, pst_real ca, pst_real sa, pst_real cr, pst_real sr,
                     pst_real r[9])
{
    r[0] = cf * cr - sf * sa * sr;
    r[1] = -sf * ca;
    r[2] = cf * sr + sf * sa * cr;
    r[3] = sf * cr + cf * sa * sr;
    r[4] = cf * ca;
    r[5] = sf * sr - cf * sa * cr;
    r[6] = -ca * sr;
    r[7] = sa;
    r[8] = ca * cr;
}

int pst_pose_check(const pst_pose *pose)
{
    if (!pst_is_finite(pose->flexion_deg) || !pst_is_finite(pose->adduction_deg) ||
        !pst_is_finite(pose->internal_rotation_deg))
        return PST_E_NONFINITE;
    if (PST_M(fabs)(pose->flexion_deg) > PST_R(180.0) ||
        PST_M(fabs)(pose->adduction_deg) > PST_R(180.0) ||
        PST_M(fabs)(pose->internal_rotation_deg) > PST_R(180.0))
        return PST_E_RANGE;
    return PST_OK;
}

int pst_pose_rotation(const pst_pose *pose, pst_side side, pst_real r[9])
{
    pst_real sg, cf, sf, ca, sa, cr, sr;
    int rc;
    if (pose == NULL || r == NULL) return PST_E_NULL;
    if (pst_overlaps(r, 9 * sizeof *r, pose, sizeof *pose)) return PST_E_ARG;
    if ((unsigned)side > (unsigned)PST_SIDE_LEFT) return PST_E_ARG;
    if ((rc = pst_pose_check(pose)) != PST_OK) return rc;
    /* mirrored hip: adduction and internal rotation turn the other way about x, y */
    sg = side == PST_SIDE_RIGHT ? PST_R(1.0) : PST_R(-1.0);
    cf = PST_M(cos)(pose->flexion_deg * PST_DEG);
    sf = PST_M(sin)(pose->flexion_deg * PST_DEG);
    ca = PST_M(cos)(pose->adduction_deg * PST_DEG);
    sa = sg * PST_M(sin)(pose->adduction_deg * PST_DEG);
    cr = PST_M(cos)(pose->internal_rotation_deg * PST_DEG);
    sr = sg * PST_M(sin)(pose->internal_rotation_deg * PST_DEG);
    pst_rotation_cs(cf, sf, ca, sa, cr, sr, r);
    return PST_OK;
}

void pst_dof_axis(int side, int dof, pst_real flexion_deg, const pst_real r[9], pst_real e[3])
{
    pst_real sg = side == PST_SIDE_RIGHT ? PST_R(1.0) : PST_R(-1.0);
    if (dof == PST_DOF_IR || dof == PST_DOF_ER) {
        e[0] = sg * r[1];
        e[1] = sg * r[4];
        e[2] = sg * r[7];
    } else {
        e[0] = sg * PST_M(cos)(flexion_deg * PST_DEG);
        e[1] = sg * PST_M(sin)(flexion_deg * PST_DEG);
        e[2] = PST_R(0.0);
    }
}

/* Evaluate the fibres at a pose: bundle load, rotation and per-fibre tensions. */
static int capsule_eval(const pst_capsule *cap, const pst_pose *pose, pst_rigid *rigid,
                        pst_bundle_load *bl, pst_real *tensions)
{
    int rc;
    if (cap == NULL || pose == NULL) return PST_E_NULL;
    if (cap->ready != PST_CAPSULE_READY) return PST_E_ARG;
    if ((rc = pst_pose_rotation(pose, (pst_side)cap->side, rigid->rotation)) != PST_OK) return rc;
    rigid->translation[0] = PST_R(0.0);
    rigid->translation[1] = PST_R(0.0);
    rigid->translation[2] = PST_R(0.0);
    return pst_bundle_eval(cap->fibre, PST_CAPSULE_FIBRES, rigid, bl, tensions);
}

/* The load's fields from the bundle's moment (N*mm) and energy (N*mm) at
 * rotation r: angular velocity per unit rate of each coordinate: z; sg*Rz x;
 * sg*R y. */
static void capsule_fill_load(int side, pst_real flexion_deg, const pst_real r[9], const pst_real m_Nmm[3],
                              pst_real energy_Nmm, pst_real max_tension_N, pst_capsule_load *load)
{
    pst_real e_add[3], e_rot[3];
    int k;
    pst_dof_axis(side, PST_DOF_AD, flexion_deg, r, e_add);
    pst_dof_axis(side, PST_DOF_IR, flexion_deg, r, e_rot);
    for (k = 0; k < 3; k++) load->moment_Nm[k] = m_Nmm[k] * PST_R(1e-3);
    load->flexion_Nm = load->moment_Nm[2];
    load->adduction_Nm = pst_dot3(load->moment_Nm, e_add);
    load->internal_rotation_Nm = pst_dot3(load->moment_Nm, e_rot);
    load->energy_J = energy_Nmm * PST_R(1e-3);
    load->max_tension_N = max_tension_N;
}

int pst_capsule_load_at(const pst_capsule *cap, const pst_pose *pose, pst_capsule_load *load)
{
    pst_rigid rigid;
    pst_bundle_load bl;
    pst_real tensions[PST_CAPSULE_FIBRES];
    pst_real tmax;
    int rc, i;
    if (load == NULL) return PST_E_NULL;
    if (PST_OVERLAP(load, cap) || PST_OVERLAP(load, pose)) return PST_E_ARG;
    if ((rc = capsule_eval(cap, pose, &rigid, &bl, tensions)) != PST_OK) return rc;
    tmax = PST_R(0.0);
    for (i = 0; i < PST_CAPSULE_FIBRES; i++)
        if (tensions[i] > tmax) tmax = tensions[i];
    capsule_fill_load(cap->side, pose->flexion_deg, rigid.rotation, bl.moment, bl.energy, tmax, load);
    return PST_OK;
}

/* The load with the neck contact: each fibre's path (pst_path_wrap: out of
 * line, this is not a solver's loop), its moment arm plus the neck's, the
 * energy from the force law. */
int pst_capsule_load_neck(const pst_capsule *cap, const pst_neck *nk, const pst_pose *pose,
                          pst_capsule_load *load)
{
    pst_real r[9], m[3] = {PST_R(0.0), PST_R(0.0), PST_R(0.0)}, nd[3], en = PST_R(0.0), tmax = PST_R(0.0);
    int rc, i, k;
    if (!(nk->radius > PST_R(0.0))) return pst_capsule_load_at(cap, pose, load);
    if ((rc = pst_pose_rotation(pose, (pst_side)cap->side, r)) != PST_OK) return rc;
    pst_mat_vec(r, nk->axis, nd);
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) { /* bound: PST_CAPSULE_FIBRES */
        const pst_fibre *f = &cap->fibre[i];
        pst_real b[3], narm[3], arm[3];
        pst_path path;
        pst_fibre_law_out law;
        pst_mat_vec(r, f->insertion, b);
        if ((rc = pst_path_wrap(f->origin, b, f->radius, &path)) != PST_OK) return rc;
        path.length += pst_neck_fibre(nk, nd, f, b, path.wrapped, narm);
        pst_law_eval(f->stiffness, (path.length - f->slack_length) / f->strain_length, &law);
        pst_cross3(b, path.dl_db, arm);
        for (k = 0; k < 3; k++) m[k] -= law.tension * (arm[k] + narm[k]);
        en += law.energy * f->strain_length;
        if (law.tension > tmax) tmax = law.tension;
    }
    if (!pst_finite3(m) || !pst_is_finite(en)) return PST_E_NUMERIC;
    capsule_fill_load(cap->side, pose->flexion_deg, r, m, en, tmax, load);
    return PST_OK;
}

/*
 * The joint moments alone (N*m: about the global z = flexion, the adduction and
 * the internal-rotation axes) of a ready capsule at a checked pose: what the
 * envelope's torque searches read from pst_capsule_load_at, without the force,
 * the energy or the tensions (no gradient dL/da, no strain energy). The same
 * expressions as pst_bundle_eval's moment, so the same bits.
 */
int pst_capsule_moments_at(const pst_capsule *cap, const pst_pose *pose, pst_real moment_Nm[3],
                           pst_real *adduction_Nm, pst_real *internal_rotation_Nm,
                           pst_real *sector_forces_N)
{
    pst_real r[9], m[3] = {PST_R(0.0), PST_R(0.0), PST_R(0.0)}, sg, cf, sf, ca, sa, cr, sr;
    int rc, i;
    if ((rc = pst_pose_check(pose)) != PST_OK) return rc;
    /* the rotation of pst_pose_rotation on pst_sincos_deg: newlib's sinf/cosf
     * were 2-4 % of a manoeuvre's cycles on the M4F (make cycles) */
    sg = cap->side == PST_SIDE_RIGHT ? PST_R(1.0) : PST_R(-1.0);
    pst_sincos_deg(pose->flexion_deg, &sf, &cf);
    pst_sincos_deg(pose->adduction_deg, &sa, &ca);
    pst_sincos_deg(pose->internal_rotation_deg, &sr, &cr);
    pst_rotation_cs(cf, sf, ca, sg * sa, cr, sg * sr, r);
    if (sector_forces_N != NULL)
        for (i = 0; i < PST_SECTORS; i++) sector_forces_N[i] = PST_R(0.0);
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) { /* bound: PST_CAPSULE_FIBRES */
        const pst_fibre *f = &cap->fibre[i];
        pst_real b[3], tension, slope, arm[3], s;
        pst_path_state path;
        if (!(f->strain_length > PST_R(0.0))) return PST_E_ARG;
        pst_mat_vec(r, f->insertion, b);
        if ((rc = pst_path_core(f, b, &path)) != PST_OK) return rc;
        pst_law_tension_slope(f->stiffness, (path.length - f->slack_length) / f->strain_length, &tension,
                              &slope);
        arm[0] = path.c[0] * path.inv;
        arm[1] = path.c[1] * path.inv;
        arm[2] = path.c[2] * path.inv;
        if (path.wrapped && !path.plane_unique) pst_wrap_fallback_normal(f->origin, arm);
        s = path.wrapped ? f->radius : PST_R(1.0);
        m[0] -= tension * (path.wrapped ? s * arm[0] : arm[0]);
        m[1] -= tension * (path.wrapped ? s * arm[1] : arm[1]);
        m[2] -= tension * (path.wrapped ? s * arm[2] : arm[2]);
        if (sector_forces_N != NULL) sector_forces_N[i / PST_FIBRES_PER_SECTOR] += tension;
    }
    if (!pst_finite3(m)) return PST_E_NUMERIC;
    moment_Nm[0] = m[0] * PST_R(1e-3);
    moment_Nm[1] = m[1] * PST_R(1e-3);
    moment_Nm[2] = m[2] * PST_R(1e-3);
    /* the axes of pst_dof_axis: sg Rz(f) x and sg R y */
    *adduction_Nm = sg * (moment_Nm[0] * cf + moment_Nm[1] * sf);
    *internal_rotation_Nm = sg * (moment_Nm[0] * r[1] + moment_Nm[1] * r[4] + moment_Nm[2] * r[7]);
    return PST_OK;
}

int pst_capsule_sector_forces(const pst_capsule *cap, const pst_pose *pose,
                              pst_real forces_N[PST_SECTORS])
{
    pst_real m[3], add, rot, f[PST_SECTORS];
    int rc, s;
    if (forces_N == NULL) return PST_E_NULL;
    if (pst_overlaps(forces_N, PST_SECTORS * sizeof *forces_N, cap, sizeof *cap) ||
        pst_overlaps(forces_N, PST_SECTORS * sizeof *forces_N, pose, sizeof *pose))
        return PST_E_ARG;
    if (cap == NULL || pose == NULL) return PST_E_NULL;
    if (cap->ready != PST_CAPSULE_READY) return PST_E_ARG;
    /* the moments' pass sums the same tensions as pst_bundle_eval (same bits) */
    if ((rc = pst_capsule_moments_at(cap, pose, m, &add, &rot, f)) != PST_OK) return rc;
    for (s = 0; s < PST_SECTORS; s++) forces_N[s] = f[s];
    return PST_OK;
}
