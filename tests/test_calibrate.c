/* SPDX-License-Identifier: BSD-3-Clause */
/* test_calibrate.c - calibration: implicit-derivative sensitivities against
 * central differences, noise-free recovery of held-out specimens, a small
 * coverage study with 0.5 deg noise, argument checking and the work bounds.
 * The big coverage study (>= 200 specimens) is benchmarks/bench_calibrate.c. */
#include <string.h>
#include <time.h>

#include "check.h"
#include "infer/model.h"
#include "population.h"
#include "pst.h"

#ifdef PST_REAL_FLOAT
#define FD_REL 0.06
#define TWIST_H 0.2
#else
#define FD_REL 0.01
#define TWIST_H 0.05
#endif

/* held-out specimens: a seed the CLI's population (seed 1) does not use */
#define HELDOUT_SEED 20260505u
#define NOISE_SEED 77u

static pst_calibrate_work work;
static pst_calibrate_result result;

static int metric_obs(const pst_laxity_metrics *m, const int *use, pst_observation *o)
{
    int j, k = 0;
    for (j = 0; j < PST_METRIC_COUNT; j++) {
        if (m->status[j] != PST_OK || (use != NULL && !use[j])) continue;
        o[k].dof = j / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES);
        o[k].flexion_deg = pst_metric_flexion_deg[(j / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS];
        o[k].torque_Nm = pst_metric_torque_Nm[j % PST_METRIC_TORQUES];
        o[k].angle_deg = m->angle_deg[j];
        k++;
    }
    return k;
}

static double param_value(const pst_capsule_params *p, int j)
{
    return j < 6 ? (double)p->stiffness[j] : (j < 12 ? (double)p->prestrain[j - 6] : (double)p->twist_deg);
}

static void set_param(pst_capsule_params *p, int j, double v)
{
    if (j < 6) p->stiffness[j] = (pst_real)v;
    else if (j < 12) p->prestrain[j - 6] = (pst_real)v;
    else p->twist_deg = (pst_real)v;
}

static int solve_one(const pst_capsule_params *p, const pst_geometry *g, int side,
                     const pst_observation *o, double *angle)
{
    pst_capsule cap;
    pst_real a;
    int st, rc;
    if ((rc = pst_capsule_init(&cap, p, g, (pst_side)side)) != PST_OK) return rc;
    if ((rc = pst_laxity_curve(&cap, (pst_dof)o->dof, o->flexion_deg, &o->torque_Nm, 1, &a, &st)) !=
        PST_OK)
        return rc;
    *angle = (double)a;
    return st;
}

/* d(angle)/d(param) against central differences of the solved laxity */
static void test_sensitivity(int convention, int side)
{
    static const pst_observation pts[] = {{PST_DOF_IR, PST_R(0.0), PST_R(5.0), PST_R(0.0)},
                                          {PST_DOF_ER, PST_R(90.0), PST_R(1.0), PST_R(0.0)},
                                          {PST_DOF_AD, PST_R(45.0), PST_R(5.0), PST_R(0.0)},
                                          {PST_DOF_AB, PST_R(30.0), PST_R(1.0), PST_R(0.0)},
                                          {PST_DOF_IR, PST_R(90.0), PST_R(5.0), PST_R(0.0)},
                                          {PST_DOF_ER, PST_R(15.0), PST_R(3.0), PST_R(0.0)}};
    pst_geometry g;
    pst_capsule_params p;
    pst_capsule scratch;
    unsigned i;
    int j, worst_j = -1;
    double worst = 0.0;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&p);
    p.convention = convention;
    if (convention == PST_PRESTRAIN_RATIO)
        for (j = 0; j < 6; j++) p.prestrain[j] = (pst_real)(0.5 * (1.0 + (double)p.prestrain[j]));
    for (i = 0; i < sizeof pts / sizeof pts[0]; i++) {
        pst_real angle, grad[PST_CALIB_PARAMS];
        double a0;
        int rc = pst_laxity_sensitivity(&p, &g, side, 1, &pts[i], &scratch, &angle, grad);
        CHECK_RC(rc, PST_OK);
        if (rc != PST_OK) continue;
        CHECK_RC(solve_one(&p, &g, side, &pts[i], &a0), PST_OK);
        CHECK_NEAR(angle, a0, 1e-9);
        for (j = 0; j < PST_CALIB_PARAMS; j++) {
            double h = j < 6 ? 0.5 : (j < 12 ? 2e-3 : TWIST_H), ap, am, fd, err;
            pst_capsule_params q = p;
            set_param(&q, j, param_value(&p, j) + h);
            if (solve_one(&q, &g, side, &pts[i], &ap) != PST_OK) continue;
            set_param(&q, j, param_value(&p, j) - h);
            if (solve_one(&q, &g, side, &pts[i], &am) != PST_OK) continue;
            fd = (ap - am) / (2.0 * h);
            /* absolute floor: the solver's resolution divided by the step */
            err = fabs(fd - (double)grad[j]) / (FD_REL * fabs(fd) + 2e-4 / h + 1e-3);
            if (err > worst) {
                worst = err;
                worst_j = j;
            }
            CHECK(err <= 1.0);
            if (err > 1.0)
                fprintf(stderr, "  point %u %s: analytic %.6g, central difference %.6g\n", i,
                        pst_calib_param_name(j), (double)grad[j], fd);
        }
    }
    printf("ok sensitivity (%s, %s): worst |analytic - central difference| / tolerance = %.3f (%s)\n",
           convention == PST_PRESTRAIN_OFFSET ? "offset" : "ratio", side ? "left" : "right", worst,
           worst_j >= 0 ? pst_calib_param_name(worst_j) : "-");
}

/* Noise-free held-out specimens: laxity RMSE over the 40 metrics <= 0.2 deg. */
static void test_noise_free(void)
{
    enum { N = 8 };
    pst_capsule_params trials[N], nominal;
    pst_geometry g;
    double worst = 0.0, worst_start = 0.0, cpu = 0.0;
    clock_t c0;
    int i, j;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&nominal);
    CHECK(pop_sample(&nominal, N, HELDOUT_SEED, trials) == 0);
    for (i = 0; i < N; i++) {
        pst_capsule cap;
        pst_laxity_metrics truth;
        pst_observation o[PST_METRIC_COUNT];
        double se = 0.0;
        int n, ne = 0;
        CHECK_RC(pst_capsule_init(&cap, &trials[i], &g, PST_SIDE_RIGHT), PST_OK);
        CHECK_RC(pst_laxity_metrics_eval(&cap, &truth), PST_OK);
        n = metric_obs(&truth, NULL, o);
        c0 = clock();
        CHECK_RC(pst_calibrate(&g, &nominal, o, (unsigned)n, NULL, &work, &result, NULL), PST_OK);
        cpu += (double)(clock() - c0) / CLOCKS_PER_SEC;
        for (j = 0; j < PST_METRIC_COUNT; j++) {
            if (truth.status[j] != PST_OK) continue;
            CHECK(result.metric_status[j] == PST_OK);
            if (result.metric_status[j] != PST_OK) continue;
            se += pow((double)result.metric_deg[j] - (double)truth.angle_deg[j], 2.0);
            ne++;
        }
        se = sqrt(se / (ne > 0 ? ne : 1));
        CHECK(se <= 0.2);
        CHECK((double)result.rmse_deg <= 0.2);
        CHECK(result.rmse_deg <= result.start_rmse_deg);
        CHECK(result.evaluations <= PST_CALIB_MAX_EVALS);
        CHECK(result.converged == 1);
        if (se > worst) worst = se;
        if ((double)result.start_rmse_deg > worst_start) worst_start = (double)result.start_rmse_deg;
    }
    /* time is a benchmark figure (bench_calibrate), not a test: printed only */
    printf("ok noise-free held-out (%d specimens, seed %u): worst laxity RMSE %.4f deg after "
           "refinement (start, nominal params: worst %.2f deg); %.2f ms CPU per fit\n",
           N, HELDOUT_SEED, worst, worst_start, 1e3 * cpu / N);
}

/* Twist fitted too: a specimen with twist 45 deg from the nominal 33.5. */
static void test_twist(void)
{
    pst_capsule_params truth_p, nominal;
    pst_geometry g;
    pst_capsule cap;
    pst_laxity_metrics truth;
    pst_observation o[PST_METRIC_COUNT];
    pst_calibrate_options opt;
    int n;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&nominal);
    truth_p = nominal;
    truth_p.twist_deg = PST_R(45.0);
    truth_p.stiffness[0] = PST_R(75.0);
    truth_p.prestrain[2] = PST_R(0.66);
    CHECK_RC(pst_capsule_init(&cap, &truth_p, &g, PST_SIDE_LEFT), PST_OK);
    CHECK_RC(pst_laxity_metrics_eval(&cap, &truth), PST_OK);
    n = metric_obs(&truth, NULL, o);
    memset(&opt, 0, sizeof opt);
    opt.fit_twist = 1;
    opt.side = PST_SIDE_LEFT;
    CHECK_RC(pst_calibrate(&g, &nominal, o, (unsigned)n, &opt, &work, &result, NULL), PST_OK);
    CHECK(result.n_params == 13);
    CHECK((double)result.rmse_deg <= 0.2);
    CHECK(result.determined[12] != PST_CALIB_FIXED);
    printf("ok twist fitted (left hip): rmse %.4f deg, twist %.2f deg (truth 45), %d iterations\n",
           (double)result.rmse_deg, (double)result.params.twist_deg, result.iterations);
}

/* 0.5 deg noise: the 95 % bands cover the true laxity and the true (determined)
 * parameters at a rate inside [0.90, 0.99], the design target (small study; bench:
 * >= 200). Scaling the covariance by 0.6 or 1.6 makes it fail. */
static void test_coverage(void)
{
    enum { N = 40 };
    pst_capsule_params trials[N], nominal;
    pst_geometry g;
    rng_xoshiro rng;
    long cm = 0, nm = 0, cp = 0, np = 0;
    int i, j;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&nominal);
    CHECK(pop_sample(&nominal, N, HELDOUT_SEED + 1u, trials) == 0);
    rng_xoshiro_seed(&rng, NOISE_SEED);
    for (i = 0; i < N; i++) {
        pst_capsule cap;
        pst_laxity_metrics truth;
        pst_observation o[PST_METRIC_COUNT];
        int n, k, rc;
        CHECK_RC(pst_capsule_init(&cap, &trials[i], &g, PST_SIDE_RIGHT), PST_OK);
        CHECK_RC(pst_laxity_metrics_eval(&cap, &truth), PST_OK);
        n = metric_obs(&truth, NULL, o);
        for (k = 0; k < n; k++)
            o[k].angle_deg = (pst_real)((double)o[k].angle_deg +
                                        0.5 * pop_norm_quantile(rng_xoshiro_uniform(&rng) * (1.0 - 1e-12) + 5e-13));
        rc = pst_calibrate(&g, &nominal, o, (unsigned)n, NULL, &work, &result, NULL);
        CHECK_RC(rc, PST_OK);
        if (rc != PST_OK) continue;
        CHECK(result.noise_source == PST_CALIB_NOISE_ESTIMATED);
        for (j = 0; j < PST_METRIC_COUNT; j++) {
            if (truth.status[j] != PST_OK || result.metric_status[j] != PST_OK) continue;
            nm++;
            if (fabs((double)result.metric_deg[j] - (double)truth.angle_deg[j]) <=
                (double)result.metric_band_deg[j])
                cm++;
        }
        for (j = 0; j < result.n_params; j++) {
            if (result.determined[j] != PST_CALIB_DETERMINED) continue;
            np++;
            if (fabs(param_value(&result.params, j) - param_value(&trials[i], j)) <=
                (double)result.interval_factor * (double)result.std_error[j])
                cp++;
        }
    }
    CHECK(nm > 0 && np > 0);
    if (nm > 0 && np > 0) {
        double fm = (double)cm / (double)nm, fp = (double)cp / (double)np;
        CHECK(fm >= 0.90 && fm <= 0.99);
        CHECK(fp >= 0.90 && fp <= 0.99);
        printf("ok coverage, 0.5 deg noise, %d specimens: laxity %.3f (%ld/%ld), determined "
               "parameters %.3f (%ld/%ld)\n", N, fm, cm, nm, fp, cp, np);
    }
}

/* A subset (Table 4.3 set 8: IE at 0 and 90 deg): fewer observations than
 * parameters, the noise is assumed, the data leaves parameters undetermined. */
static void test_subset(void)
{
    pst_capsule_params nominal, truth_p;
    pst_geometry g;
    pst_capsule cap;
    pst_laxity_metrics truth;
    pst_observation o[PST_METRIC_COUNT];
    int use[PST_METRIC_COUNT], j, n, und = 0;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&nominal);
    truth_p = nominal;
    truth_p.stiffness[4] = PST_R(80.0);
    CHECK_RC(pst_capsule_init(&cap, &truth_p, &g, PST_SIDE_RIGHT), PST_OK);
    CHECK_RC(pst_laxity_metrics_eval(&cap, &truth), PST_OK);
    for (j = 0; j < PST_METRIC_COUNT; j++) {
        int dof = j / 10, f = (j / 2) % 5;
        use[j] = dof <= PST_DOF_ER && (f == 0 || f == 4);
    }
    n = metric_obs(&truth, use, o);
    CHECK(n == 8);
    CHECK_RC(pst_calibrate(&g, &nominal, o, (unsigned)n, NULL, &work, &result, NULL), PST_OK);
    CHECK(result.noise_source == PST_CALIB_NOISE_ASSUMED);
    CHECK_NEAR(result.noise_deg, PST_CALIB_DEFAULT_NOISE_DEG, 0.0);
    for (j = 0; j < 12; j++) und += result.determined[j] == PST_CALIB_UNDETERMINED;
    CHECK(und >= 4);
    CHECK(result.rank <= 8);
    CHECK(result.determined[12] == PST_CALIB_FIXED && result.std_error[12] == PST_R(0.0));
    CHECK(result.next.gain > PST_R(0.0) && result.next.gain < PST_R(1.0));
    CHECK(result.next.dof >= 0 && result.next.dof <= 3);
    for (j = 0; j < 12; j++) CHECK_NEAR(result.correlation[j * 13 + j], 1.0, 1e-5);
    printf("ok subset of 8 (IE at 0/90): rank %d, %d undetermined, next %s %s at %g deg (gain %.3f)\n",
           result.rank, und, result.next.kind ? "curve" : "metric",
           pst_dof_name((pst_dof)result.next.dof), (double)result.next.flexion_deg,
           (double)result.next.gain);
}

/* log det of the covariance D R D of a result's fitted parameters (Cholesky of R) */
static double log_det_cov(const pst_calibrate_result *r)
{
    double l[PST_CALIB_PARAMS][PST_CALIB_PARAMS], ld = 0.0;
    int i, j, k, np = r->n_params;
    for (i = 0; i < np; i++) {
        for (j = 0; j <= i; j++) {
            double v = (double)r->correlation[i * PST_CALIB_PARAMS + j];
            for (k = 0; k < j; k++) v -= l[i][k] * l[j][k];
            if (i == j) {
                if (!(v > 0.0)) return NAN;
                l[i][i] = sqrt(v);
            } else {
                l[i][j] = v / l[j][j];
            }
        }
        ld += 2.0 * log(l[i][i]) + 2.0 * log((double)r->std_error[i]);
    }
    return ld;
}

/* The advised next measurement's predicted gain is what adding it delivers:
 * calibrate on the IE metrics at 0/30/60/90 deg (Table 4.3 set 2) with the noise
 * given, add the advised measurement (noise-free truth), calibrate again and
 * compare the shrink of the confidence region (det of the covariance, per
 * parameter) with the prediction. */
static void test_next_gain(void)
{
    pst_capsule_params nominal, truth_p;
    pst_geometry g;
    pst_capsule cap;
    pst_laxity_metrics truth;
    pst_observation o[PST_METRIC_COUNT + PST_CALIB_CURVE_POINTS];
    pst_calibrate_options opt;
    pst_calib_next next;
    int use[PST_METRIC_COUNT], j, n, m, np;
    double ld0, realised;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&nominal);
    truth_p = nominal;
    truth_p.stiffness[3] = PST_R(45.0);
    truth_p.prestrain[5] = PST_R(0.6);
    CHECK_RC(pst_capsule_init(&cap, &truth_p, &g, PST_SIDE_RIGHT), PST_OK);
    CHECK_RC(pst_laxity_metrics_eval(&cap, &truth), PST_OK);
    for (j = 0; j < PST_METRIC_COUNT; j++) {
        int dof = j / 10, f = (j / 2) % 5;
        use[j] = dof <= PST_DOF_ER && f != 2;
    }
    n = metric_obs(&truth, use, o);
    memset(&opt, 0, sizeof opt);
    opt.noise_deg = PST_R(0.5);
    CHECK_RC(pst_calibrate(&g, &nominal, o, (unsigned)n, &opt, &work, &result, NULL), PST_OK);
    ld0 = log_det_cov(&result);
    next = result.next;
    np = result.n_params;
    /* the advised measurement, measured on the true capsule */
    m = next.kind ? PST_CALIB_CURVE_POINTS : 1;
    for (j = 0; j < m; j++) {
        pst_real tq = next.kind ? (pst_real)(j + 1) : next.torque_Nm, a;
        int st;
        CHECK_RC(pst_laxity_curve(&cap, (pst_dof)next.dof, next.flexion_deg, &tq, 1, &a, &st), PST_OK);
        CHECK(st == PST_OK);
        o[n + j].dof = next.dof;
        o[n + j].flexion_deg = next.flexion_deg;
        o[n + j].torque_Nm = tq;
        o[n + j].angle_deg = a;
    }
    CHECK_RC(pst_calibrate(&g, &nominal, o, (unsigned)(n + m), &opt, &work, &result, NULL), PST_OK);
    realised = 1.0 - exp((log_det_cov(&result) - ld0) / (2.0 * np));
    CHECK(next.gain > PST_R(0.0));
    CHECK_NEAR(realised, next.gain, 0.05);
    printf("ok next measurement after IE 0/30/60/90: %s %s at %g deg, predicted gain %.3f, "
           "realised %.3f\n", next.kind ? "curve" : "metric", pst_dof_name((pst_dof)next.dof),
           (double)next.flexion_deg, (double)next.gain, realised);
}

/* Whole curves (several torques per dof and flexion: one laxity scan each) and
 * the ratio pre-strain convention, noise-free: recovered to <= 0.2 deg. */
static void test_curves_ratio(void)
{
    pst_capsule_params start, truth_p;
    pst_geometry g;
    pst_capsule cap;
    pst_observation o[64];
    int d, f, t, j, n = 0;
    static const pst_real flex[3] = {PST_R(0.0), PST_R(45.0), PST_R(90.0)};
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&start);
    start.convention = PST_PRESTRAIN_RATIO;
    for (j = 0; j < 6; j++) start.prestrain[j] = (pst_real)(0.5 * (1.0 + (double)start.prestrain[j]));
    truth_p = start;
    truth_p.stiffness[0] = PST_R(70.0);
    truth_p.prestrain[3] = truth_p.prestrain[3] + PST_R(0.03);
    CHECK_RC(pst_capsule_init(&cap, &truth_p, &g, PST_SIDE_RIGHT), PST_OK);
    for (d = 0; d < 4; d++)
        for (f = 0; f < 3; f++)
            for (t = 0; t < 5; t++) {
                pst_real tq = (pst_real)(t + 1), a;
                int st;
                CHECK_RC(pst_laxity_curve(&cap, (pst_dof)d, flex[f], &tq, 1, &a, &st), PST_OK);
                if (st != PST_OK) continue;
                /* interleave the order: the grouping must not depend on it */
                o[n].dof = d;
                o[n].flexion_deg = flex[f];
                o[n].torque_Nm = tq;
                o[n].angle_deg = a;
                n++;
            }
    for (j = 0; j + 7 < n; j += 7) { /* shuffle deterministically */
        pst_observation tmp = o[j];
        o[j] = o[n - 1 - j];
        o[n - 1 - j] = tmp;
    }
    CHECK(n >= 40);
    CHECK_RC(pst_calibrate(&g, &start, o, (unsigned)n, NULL, &work, &result, NULL), PST_OK);
    CHECK((double)result.rmse_deg <= 0.2);
    CHECK(result.params.convention == PST_PRESTRAIN_RATIO);
    for (j = 0; j < n; j++) CHECK_NEAR(result.fitted_deg[j], o[j].angle_deg, 0.2);
    printf("ok curves, ratio convention: %d points, rmse %.5f deg, k1 %.2f (truth 70)\n", n,
           (double)result.rmse_deg, (double)result.params.stiffness[0]);
}

static void test_errors(void)
{
    pst_capsule_params nominal, bad;
    pst_geometry g;
    pst_observation o[2] = {{PST_DOF_IR, PST_R(0.0), PST_R(5.0), PST_R(30.0)},
                            {PST_DOF_ER, PST_R(30.0), PST_R(5.0), PST_R(20.0)}};
    pst_observation q[2];
    pst_calibrate_options opt;
    pst_calibrate_result before;
    unsigned bad_obs = 99;
    int j;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&nominal);
    memset(&result, 0x5a, sizeof result);
    before = result;
    CHECK_RC(pst_calibrate(NULL, &nominal, o, 2, NULL, &work, &result, NULL), PST_E_NULL);
    CHECK_RC(pst_calibrate(&g, NULL, o, 2, NULL, &work, &result, NULL), PST_E_NULL);
    CHECK_RC(pst_calibrate(&g, &nominal, NULL, 2, NULL, &work, &result, NULL), PST_E_NULL);
    CHECK_RC(pst_calibrate(&g, &nominal, o, 2, NULL, NULL, &result, NULL), PST_E_NULL);
    CHECK_RC(pst_calibrate(&g, &nominal, o, 2, NULL, &work, NULL, NULL), PST_E_NULL);
    CHECK_RC(pst_calibrate(&g, &nominal, o, 0, NULL, &work, &result, NULL), PST_E_ARG);
    CHECK_RC(pst_calibrate(&g, &nominal, o, PST_CALIB_MAX_OBS + 1, NULL, &work, &result, NULL),
             PST_E_ARG);
    memcpy(q, o, sizeof q);
    q[1].angle_deg = (pst_real)NAN;
    CHECK_RC(pst_calibrate(&g, &nominal, q, 2, NULL, &work, &result, &bad_obs), PST_E_NONFINITE);
    CHECK(bad_obs == 1);
    memcpy(q, o, sizeof q);
    q[0].torque_Nm = PST_R(0.0);
    CHECK_RC(pst_calibrate(&g, &nominal, q, 2, NULL, &work, &result, &bad_obs), PST_E_RANGE);
    CHECK(bad_obs == 0);
    memcpy(q, o, sizeof q);
    q[0].flexion_deg = PST_R(140.0);
    CHECK_RC(pst_calibrate(&g, &nominal, q, 2, NULL, &work, &result, NULL), PST_E_RANGE);
    memcpy(q, o, sizeof q);
    q[1].dof = 4;
    CHECK_RC(pst_calibrate(&g, &nominal, q, 2, NULL, &work, &result, NULL), PST_E_ARG);
    memcpy(q, o, sizeof q);
    q[1].torque_Nm = (pst_real)INFINITY;
    CHECK_RC(pst_calibrate(&g, &nominal, q, 2, NULL, &work, &result, NULL), PST_E_NONFINITE);
    bad = nominal;
    bad.stiffness[2] = PST_R(0.5); /* valid capsule, outside the fit's box: not clamped */
    CHECK_RC(pst_calibrate(&g, &bad, o, 2, NULL, &work, &result, NULL), PST_E_RANGE);
    bad = nominal;
    bad.prestrain[0] = (pst_real)NAN;
    CHECK_RC(pst_calibrate(&g, &bad, o, 2, NULL, &work, &result, NULL), PST_E_NONFINITE);
    bad = nominal;
    bad.convention = 7;
    CHECK_RC(pst_calibrate(&g, &bad, o, 2, NULL, &work, &result, NULL), PST_E_ARG);
    memset(&opt, 0, sizeof opt);
    opt.noise_deg = PST_R(-1.0);
    CHECK_RC(pst_calibrate(&g, &nominal, o, 2, &opt, &work, &result, NULL), PST_E_RANGE);
    opt.noise_deg = (pst_real)NAN;
    CHECK_RC(pst_calibrate(&g, &nominal, o, 2, &opt, &work, &result, NULL), PST_E_NONFINITE);
    /* an angle the laxity solver cannot return (once accepted and "fitted") */
    memcpy(q, o, sizeof q);
    q[1].angle_deg = (pst_real)(PST_LAXITY_MAX_DEG + 1);
    bad_obs = 99;
    CHECK_RC(pst_calibrate(&g, &nominal, q, 2, NULL, &work, &result, &bad_obs), PST_E_RANGE);
    CHECK(bad_obs == 1);
    q[1].angle_deg = (pst_real)(-PST_LAXITY_NEG_DEG - 1);
    CHECK_RC(pst_calibrate(&g, &nominal, q, 2, NULL, &work, &result, &bad_obs), PST_E_RANGE);
    /* a given noise below the floor (1e-100 once gave an internal non-finite result) */
    opt.noise_deg = PST_CALIB_NOISE_MIN_DEG * PST_R(0.5);
    CHECK_RC(pst_calibrate(&g, &nominal, o, 2, &opt, &work, &result, NULL), PST_E_RANGE);
    memset(&opt, 0, sizeof opt);
    opt.max_iterations = PST_CALIB_MAX_ITER + 1;
    CHECK_RC(pst_calibrate(&g, &nominal, o, 2, &opt, &work, &result, NULL), PST_E_ARG);
    opt.max_iterations = 0;
    opt.fit_twist = 2;
    CHECK_RC(pst_calibrate(&g, &nominal, o, 2, &opt, &work, &result, NULL), PST_E_ARG);
    opt.fit_twist = 0;
    opt.side = 2;
    CHECK_RC(pst_calibrate(&g, &nominal, o, 2, &opt, &work, &result, NULL), PST_E_ARG);
    /* a torque the start capsule cannot reach within the searched range: a
     * start at the fit box's softest stiffness holds no 10 N*m anywhere */
    memcpy(q, o, sizeof q);
    q[1].torque_Nm = PST_TORQUE_MAX_NM;
    bad = nominal;
    for (j = 0; j < PST_SECTORS; j++) bad.stiffness[j] = PST_CALIB_K_MIN;
    CHECK_RC(pst_calibrate(&g, &bad, q + 1, 1, NULL, &work, &result, &bad_obs), PST_E_UNREACHED);
    CHECK(bad_obs == 0);
    CHECK(memcmp(&before, &result, sizeof result) == 0); /* untouched on every error */
    memset(&opt, 0, sizeof opt);
    opt.noise_deg = PST_CALIB_NOISE_MIN_DEG; /* the smallest given noise works */
    CHECK_RC(pst_calibrate(&g, &nominal, o, 2, &opt, &work, &result, NULL), PST_OK);
    CHECK(isfinite((double)result.std_error[0]));
    /* sensitivity errors */
    {
        pst_capsule scratch;
        pst_real a, gr[PST_CALIB_PARAMS];
        CHECK_RC(pst_laxity_sensitivity(NULL, &g, 0, 0, &o[0], &scratch, &a, gr), PST_E_NULL);
        memcpy(q, o, sizeof q);
        q[0].torque_Nm = PST_R(-1.0);
        CHECK_RC(pst_laxity_sensitivity(&nominal, &g, 0, 0, &q[0], &scratch, &a, gr), PST_E_RANGE);
    }
    CHECK(pst_calib_param_name(0) != NULL && strcmp(pst_calib_param_name(12), "twist") == 0);
    CHECK(pst_calib_param_name(13) == NULL && pst_calib_param_name(-1) == NULL);
}

/* The same input gives bit-identical output. */
static void test_deterministic(void)
{
    pst_capsule_params nominal, truth_p;
    pst_geometry g;
    pst_capsule cap;
    pst_laxity_metrics truth;
    pst_observation o[PST_METRIC_COUNT];
    static pst_calibrate_result r2;
    int n;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&nominal);
    truth_p = nominal;
    truth_p.prestrain[1] = PST_R(0.76);
    CHECK_RC(pst_capsule_init(&cap, &truth_p, &g, PST_SIDE_RIGHT), PST_OK);
    CHECK_RC(pst_laxity_metrics_eval(&cap, &truth), PST_OK);
    n = metric_obs(&truth, NULL, o);
    memset(&result, 0, sizeof result);
    memset(&r2, 0, sizeof r2);
    CHECK_RC(pst_calibrate(&g, &nominal, o, (unsigned)n, NULL, &work, &result, NULL), PST_OK);
    memset(&work, 0x33, sizeof work);
    CHECK_RC(pst_calibrate(&g, &nominal, o, (unsigned)n, NULL, &work, &r2, NULL), PST_OK);
    CHECK(memcmp(&result, &r2, sizeof r2) == 0);
}

/* The warm-started trial solve (the Jacobian's prediction, then Newton)
 * against the cold solver at points a step away, on held-out specimens and
 * both sides: the same root wherever the warm start converges; a point it
 * does not converge (the larger steps) is solved locally or cold, the same
 * root again; padding slots change no angle; a fallback budget too small
 * for a fallback rejects the trial (ok 0). Then the fixed schedule's padding
 * changes nothing in a fit that converges within it: pst_calibrate and the
 * diagnosis's unpadded fit give the same bytes, on all 40 metrics and on a
 * subset (padded to 40 slots). */
static pst_calibrate_work work2;
static pst_calibrate_result result2;
static void test_warm_start(void)
{
    enum { N = 6 };
    pst_capsule_params trials[N], nominal;
    pst_geometry g;
    pst_hip_model lay;
    pst_model_scratch sc;
    pst_real cold[PST_METRIC_COUNT];
    double worst = 0.0, tol = sizeof(pst_real) == 8 ? 1e-7 : 5e-3;
    int i, j, k, warm_ok = 0, ok, side, fallbacks = 0, rejected = 0;
    unsigned n;
    pst_geometry_nominal(&g);
    pst_capsule_params_nominal(&nominal);
    CHECK(pop_sample(&nominal, N, HELDOUT_SEED + 1u, trials) == 0);
    for (i = 0; i < N; i++) {
        pst_capsule cap;
        pst_laxity_metrics m;
        pst_observation o[PST_METRIC_COUNT];
        side = i % 2 ? PST_SIDE_LEFT : PST_SIDE_RIGHT;
        CHECK_RC(pst_capsule_init(&cap, &trials[i], &g, (pst_side)side), PST_OK);
        CHECK_RC(pst_laxity_metrics_eval(&cap, &m), PST_OK);
        n = (unsigned)metric_obs(&m, NULL, o);
        pst_model_init(&lay, 0, &trials[i], &g, side);
        pst_model_params_to_x(&lay, &trials[i], work.x);
        for (j = 0; j < lay.np; j++) work.scale[j] = pst_model_scale(&lay, j);
        CHECK_RC(pst_model_solve_at(&lay, work.x, o, n, &work, work.angle, &ok, NULL), PST_OK);
        pst_model_scratch_of(&work, &sc);
        CHECK_RC(pst_model_jacobian(&lay, work.x, o, n, work.angle, work.status, &sc, work.jac), PST_OK);
        for (k = 0; k < 5; k++) { /* steps of 0.1, 0.3, 1, 2 and 3 population SD in every parameter */
            static const double hs[5] = {0.1, 0.3, 1.0, 2.0, 3.0};
            int budget = 0;
            for (j = 0; j < lay.np; j++) {
                work.xt[j] = work.x[j] + (pst_real)(((j + k + i) % 3 - 1) * hs[k]) * pst_model_scale(&lay, j);
                if (work.xt[j] < pst_model_lo(&lay, j)) work.xt[j] = pst_model_lo(&lay, j);
            }
            if (pst_model_solve_at(&lay, work.xt, o, n, &work, cold, &ok, NULL) != PST_OK || !ok) continue;
            CHECK_RC(pst_model_solve_warm(&lay, work.x, work.xt, o, n, n, NULL, &work, work.trial_angle, &ok), PST_OK);
            CHECK(ok == 1);
            for (j = 0; j < (int)n; j++) {
                double d = fabs((double)work.trial_angle[j] - (double)cold[j]);
                CHECK(d <= tol);
                if (d > worst) worst = d;
            }
            /* padding slots and the budget: the same angles, or a rejected trial */
            memcpy(cold, work.trial_angle, n * sizeof cold[0]);
            CHECK_RC(pst_model_solve_warm(&lay, work.x, work.xt, o, n, n + 7u, &budget, &work, work.trial_angle, &ok),
                     PST_OK);
            if (ok)
                CHECK(memcmp(cold, work.trial_angle, n * sizeof cold[0]) == 0);
            else
                rejected++;
            fallbacks += !ok;
            warm_ok++;
        }
    }
    CHECK(warm_ok >= N); /* the steps mostly keep every point reached */
    CHECK(fallbacks >= 1 && rejected == fallbacks); /* some steps need a fallback: no budget, rejected */
    /* padded against unpadded: a noise-free fit that converges inside the schedule */
    {
        pst_capsule cap;
        pst_laxity_metrics m;
        pst_observation o[PST_METRIC_COUNT];
        unsigned sizes[2], k;
        CHECK_RC(pst_capsule_init(&cap, &trials[0], &g, PST_SIDE_RIGHT), PST_OK);
        CHECK_RC(pst_laxity_metrics_eval(&cap, &m), PST_OK);
        sizes[0] = (unsigned)metric_obs(&m, NULL, o);
        sizes[1] = 21u; /* a subset: its trials, Jacobians and cold solves padded to 40 slots */
        for (k = 0; k < 2; k++) {
            n = sizes[k];
            memset(&result, 0, sizeof result);
            memset(&result2, 0, sizeof result2);
            CHECK_RC(pst_calibrate(&g, &nominal, o, n, NULL, &work, &result, NULL), PST_OK);
            CHECK_RC(pst_calibrate_run(&g, &nominal, o, n, NULL, &work2, &result2, NULL, 0), PST_OK);
            CHECK(result.converged == 1 && result.evaluations < PST_CALIB_FIXED_EVALS);
            CHECK(memcmp(&result, &result2, sizeof result) == 0);
        }
    }
    printf("ok warm-started trial solves against the cold solver (%d steps of %d specimens, both sides, %d "
           "needing a fallback): worst %.2e deg; padded and unpadded fits identical\n", warm_ok, N, fallbacks, worst);
}

int main(void)
{
    printf("ok sizes: pst_calibrate_work %u B, pst_calibrate_result %u B, pst_observation %u B (%s)\n",
           (unsigned)sizeof(pst_calibrate_work), (unsigned)sizeof(pst_calibrate_result),
           (unsigned)sizeof(pst_observation), PST_REAL_NAME);
    CHECK(sizeof(pst_calibrate_work) <= 64u * 1024u);
    if (sizeof(void *) == 8) { /* the sizes documented in pst_calibrate.h (x86-64) */
        CHECK(sizeof(pst_calibrate_work) == (sizeof(pst_real) == 8 ? 63664u : 32740u));
        CHECK(sizeof(pst_calibrate_result) == (sizeof(pst_real) == 8 ? 5184u : 2712u));
    }
    test_sensitivity(PST_PRESTRAIN_OFFSET, PST_SIDE_RIGHT);
    test_sensitivity(PST_PRESTRAIN_RATIO, PST_SIDE_LEFT);
    test_errors();
    test_noise_free();
    test_twist();
    test_subset();
    test_next_gain();
    test_curves_ratio();
    test_coverage();
    test_deterministic();
    test_warm_start();
    return check_report("test_calibrate");
}
