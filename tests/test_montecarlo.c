/*
 * test_montecarlo.c — the Monte Carlo ensemble and its statistics:
 *  - Student's t quantile against tables (A&S Table 26.10; R's qt):
 *    the Cornish-Fisher expansion to 1/dof^4, 2e-5 relative allowed
 *    from 9 degrees of freedom, 1e-12 in the normal limit;
 *  - the peak factor equals Davenport's closed form at nu T = e^2, and Der
 *    Kiureghian's rate correction at a bandwidth of 0.5;
 *  - the interval of sigma is the square root of the t interval of the mean
 *    square, checked on four numbers by hand;
 *  - the automatic plan of a one-story fixed building: transient
 *    ln(1e6) / (2 xi w) rounded up to a step, omega_max h <= 0.25;
 *  - with mu' = 0 the ensemble sigma of every output of the isolated
 *    building agrees with the exact (Lyapunov) sigma within its interval at
 *    the Bonferroni level 1 - 0.05 / nq (26 outputs, so a single false
 *    alarm somewhere is 5 % likely, not 70 %), with every interval narrower
 *    than +-8 % so that the check could see an error of that size, and the
 *    sampled spectrum's sigma equals the exact one to 1e-6 (what the
 *    samples carry differs from the integral only by exp(-rho P));
 *  - the 95 % interval covers the exact sigma of a one-story building in
 *    95 % of 400 independent ensembles of 10 samples: 380 expected, the
 *    binomial standard deviation is 4.4, 4 of them allowed (362..398);
 *  - the numbers do not depend on the number of threads, bit for bit;
 *  - friction makes the base move less than the mu' = 0 ensemble does.
 */
#include "input/config.h"
#include "core/engine.h"
#include "core/model.h"
#include "nonlinear/montecarlo.h"
#include "core/errors.h"
#include "core/linalg.h"
#include "testutil.h"
#include "testengine.h"

#include <float.h>

static void test_the_t_quantile_matches_the_tables(void **state)
{
    (void)state;
    static const struct {
        double conf, dof, t;
    } ref[] = {
        {0.95, 9, 2.2621571627982053},   {0.95, 10, 2.2281388519862744},
        {0.95, 29, 2.0452296421327034},  {0.95, 199, 1.9719565442493954},
        {0.99, 20, 2.8453397097861091},  {0.90, 15, 1.7530503556925547},
    };
    for (size_t i = 0; i < sizeof ref / sizeof ref[0]; i++) {
        double t;
        assert_int_equal(montecarlo_t_quantile(ref[i].conf, ref[i].dof, &t), RFBI_OK);
        char what[64];
        snprintf(what, sizeof what, "t(%g, %g)", ref[i].conf, ref[i].dof);
        assert_rel(t, ref[i].t, 2e-5, what);
    }
    double z;
    assert_int_equal(montecarlo_t_quantile(0.95, 1e15, &z), RFBI_OK);
    assert_rel(z, 1.959963984540054, 1e-12, "the normal quantile");
    assert_int_equal(montecarlo_t_quantile(1.0, 10, &z), RFBI_EINVAL);
    assert_int_equal(montecarlo_t_quantile(0.95, 0.5, &z), RFBI_EINVAL);
}

static void test_the_peak_factor_is_davenports_and_der_kiureghians(void **state)
{
    (void)state;
    /* l0 = 1, nu = sqrt(l2) / pi = 2 Hz, T = e^2 / 2: nu T = e^2, r = 2 */
    const double nu = 2.0, T = exp(2.0) / nu, l2 = (M_PI * nu) * (M_PI * nu);
    const double gam = 0.5772156649015329;
    double p;
    /* a bandwidth delta = 0.5: l1^2 = (1 - 0.25) l0 l2 */
    const double l1 = sqrt(0.75 * l2);
    assert_int_equal(montecarlo_peak_factor(1.0, l1, l2, T, 0, &p), RFBI_OK);
    assert_rel(p, 2.0 + gam / 2.0, 1e-14, "Davenport at nu T = e^2");
    assert_int_equal(montecarlo_peak_factor(1.0, l1, l2, T, 1, &p), RFBI_OK);
    const double r = sqrt(2.0 * log((1.63 * pow(0.5, 0.45) - 0.38) * exp(2.0)));
    assert_rel(p, r + gam / r, 1e-14, "Der Kiureghian at delta = 0.5");
    /* a broad band (delta >= 0.69) keeps Davenport's rate */
    const double l1b = sqrt((1.0 - 0.7 * 0.7) * l2);
    assert_int_equal(montecarlo_peak_factor(1.0, l1b, l2, T, 1, &p), RFBI_OK);
    assert_rel(p, 2.0 + gam / 2.0, 1e-14, "Der Kiureghian at delta = 0.7");
    assert_int_equal(montecarlo_peak_factor(1.0, l1, l2, 1.0 / nu, 0, &p), RFBI_EINVAL);
}

static void test_the_sigma_interval_is_the_root_of_the_mean_square_interval(void **state)
{
    (void)state;
    /* four samples of two outputs, row-major by sample */
    const double ms[8] = {1.0, 10.0, 2.0, 10.0, 3.0, 10.0, 6.0, 10.0};
    const double pk[8] = {2.0, 5.0, 3.0, 5.0, 4.0, 5.0, 7.0, 5.0};
    montecarlo_stat s;
    assert_int_equal(montecarlo_summarize(4, 2, 0, ms, pk, 0.95, &s), RFBI_OK);
    /* mean 3, s^2 = (4 + 1 + 0 + 9) / 3, t(0.975, 3) = 3.182446305 (the
       expansion is 2e-3 low at 3 dof: the tolerance says so) */
    const double half = 3.182446305 * sqrt(14.0 / 3.0) / 2.0;
    assert_rel(s.sigma, sqrt(3.0), 1e-15, "sigma");
    assert_rel(s.sigma_hi, sqrt(3.0 + half), 2e-3, "upper bound");
    assert_true(s.sigma_lo == 0.0); /* 3 - half < 0: clipped */
    assert_rel(s.peak, 4.0, 1e-15, "mean peak");
    assert_rel(s.cv, sqrt(14.0 / 3.0) / 3.0, 1e-15, "cv");
    assert_int_equal(montecarlo_summarize(4, 2, 1, ms, pk, 0.95, &s), RFBI_OK);
    assert_true(s.sigma_lo == s.sigma && s.sigma_hi == s.sigma && s.cv == 0.0);
    assert_int_equal(montecarlo_summarize(1, 2, 0, ms, pk, 0.95, &s), RFBI_EINVAL);
}

/* a configuration from KEY=VALUE pairs */
static void make_config(config *c, const char *const *kv)
{
    config_default(c);
    char err[CONFIG_ERR_MAX];
    for (size_t i = 0; kv[i]; i += 2)
        assert_int_equal(config_set(c, kv[i], kv[i + 1], "test", err, sizeof err), RFBI_OK);
    assert_int_equal(config_finish(c, err, sizeof err), RFBI_OK);
}

static model *nonlinear_model(const config *c)
{
    model_params p = c->prob.model;
    p.xi_e = 0.0;
    model *m;
    assert_int_equal(model_alloc(p.n_stories, p.base, &m), RFBI_OK);
    assert_int_equal(model_build(m, &p), RFBI_OK);
    return m;
}

static void test_the_automatic_plan_of_one_story(void **state)
{
    (void)state;
    config c;
    make_config(&c, (const char *const[]){"N", "1", "base", "fixed", "xi", "0.05", "Ts", "0.5",
                                          NULL});
    model *m = nonlinear_model(&c);
    montecarlo_opts o;
    montecarlo_opts_default(&o);
    montecarlo_plan p;
    assert_int_equal(montecarlo_plan_init(m, NULL, &o, &p), RFBI_OK);
    const double w = 4.0 * M_PI, rho = 0.05 * w;
    assert_rel(p.rho, rho, 1e-12, "slowest decay xi w");
    assert_rel(p.transient, ceil(log(1e6) / (2.0 * rho) / o.dt) * o.dt, 1e-12, "transient");
    assert_true(p.omega_max * p.h <= o.omega_h && p.omega_max * p.h * 2.0 > o.omega_h);
    assert_true(p.period >= (p.transient + o.duration) && p.period >= log(1e6) / rho);
    assert_true(p.m * o.dt / 2.0 < fmax(p.transient + o.duration, log(1e6) / rho));
    o.samples = 5;
    assert_int_equal(montecarlo_plan_init(m, NULL, &o, &p), RFBI_EINVAL);
    model_free(m);
}

/* Run an ensemble; ms and pk are [samples x nq], freed by the caller. */
static void ensemble(const config *c, double fmax, montecarlo_opts *o, model **mdl,
                     double **ms, double **pk, montecarlo_plan *plan)
{
    *mdl = nonlinear_model(c);
    assert_int_equal(montecarlo_plan_init(*mdl, NULL, o, plan), RFBI_OK);
    const size_t nq = (*mdl)->nq;
    *ms = malloc(o->samples * nq * sizeof **ms);
    *pk = malloc(o->samples * nq * sizeof **pk);
    assert_non_null(*ms);
    assert_non_null(*pk);
    assert_int_equal(montecarlo_run(*mdl, fmax, &c->prob.spectrum, o, plan, NULL, NULL, *ms, *pk,
                                    NULL),
                     RFBI_OK);
}

static void test_without_friction_the_ensemble_sigma_is_the_exact_sigma(void **state)
{
    (void)state;
    config c;
    make_config(&c, (const char *const[]){"mu", "0", NULL});
    montecarlo_opts o;
    montecarlo_opts_default(&o);
    o.samples = 100;
    o.seed = 20261214;
    model *m;
    double *ms, *pk;
    montecarlo_plan plan;
    ensemble(&c, 0.0, &o, &m, &ms, &pk, &plan);
    engine *e;
    full_result r, rp;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    assert_int_equal(full_sigma(e, &c, &r), RFBI_OK);
    assert_int_equal(full_psd_prepare(e, &c, &rp), RFBI_OK);
    const size_t nq = m->nq;
    double *row = malloc((nq + 1) * sizeof *row), *lam = malloc(3 * nq * sizeof *lam);
    assert_int_equal(montecarlo_moments(e, nq, plan.m, o.dt, row, lam), RFBI_OK);
    const double conf = 1.0 - 0.05 / (double)nq;
    double worst = 0.0;
    for (size_t k = 0; k < nq; k++) {
        montecarlo_stat s;
        assert_int_equal(montecarlo_summarize(o.samples, nq, k, ms, pk, conf, &s), RFBI_OK);
        char name[16];
        model_output_name(m, k, name, sizeof name, NULL);
        if (!(s.sigma_lo <= r.sigma[k] && r.sigma[k] <= s.sigma_hi))
            fail_msg("%s: exact sigma %.6e outside [%.6e, %.6e]", name, r.sigma[k], s.sigma_lo,
                     s.sigma_hi);
        assert_true(s.sigma_hi / s.sigma - 1.0 < 0.08 && 1.0 - s.sigma_lo / s.sigma < 0.08);
        assert_rel(sqrt(lam[3 * k]), r.sigma[k], 1e-6, name);
        worst = fmax(worst, fabs(s.sigma / r.sigma[k] - 1.0));
    }
    print_message("largest |sigma_mc / sigma - 1| = %.4f over %zu outputs\n", worst, nq);
    free(row);
    free(lam);
    engine_free(e);
    free(ms);
    free(pk);
    model_free(m);
}

static void test_the_95_percent_interval_covers_95_percent_of_the_time(void **state)
{
    (void)state;
    config c;
    make_config(&c, (const char *const[]){"N", "1", "base", "fixed", "xi", "0.05", NULL});
    engine *e;
    full_result r;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    assert_int_equal(full_sigma(e, &c, &r), RFBI_OK);
    montecarlo_opts o;
    montecarlo_opts_default(&o);
    enum { REPS = 400, PER = 10 };
    o.samples = REPS * PER;
    o.seed = 7;
    model *m;
    double *ms, *pk;
    montecarlo_plan plan;
    ensemble(&c, 0.0, &o, &m, &ms, &pk, &plan);
    const size_t nq = m->nq; /* y1, v1, a1, d1 */
    size_t covered = 0;
    for (size_t i = 0; i < REPS; i++) {
        montecarlo_stat s;
        assert_int_equal(montecarlo_summarize(PER, nq, 0, ms + i * PER * nq, pk, 0.95, &s),
                         RFBI_OK);
        covered += s.sigma_lo <= r.sigma[0] && r.sigma[0] <= s.sigma_hi;
    }
    print_message("covered %zu of %d\n", covered, REPS);
    assert_true(covered >= 362 && covered <= 398);
    engine_free(e);
    free(ms);
    free(pk);
    model_free(m);
}

/* Two 12-sample ensembles of mu' = 0.05 that differ only in what: on one
   thread and on three (VARY_THREADS), or on one thread with the small
   products on AVX2 and on the baseline kernels (VARY_SIMD); they must
   agree bit for bit. */
enum { VARY_THREADS, VARY_SIMD };

static void two_ensembles_agree(int what)
{
    config c;
    make_config(&c, (const char *const[]){"mu", "0.05", NULL});
    montecarlo_opts o;
    montecarlo_opts_default(&o);
    o.samples = 12;
    o.duration = 5.0;
    o.threads = 1;
    const int had = linalg_simd();
    double *ms[2], *pk[2];
    model *m[2];
    montecarlo_plan plan;
    for (int t = 0; t < 2; t++) {
        if (what == VARY_THREADS)
            o.threads = t ? 3 : 1;
        else
            assert_int_equal(linalg_simd_set(t ? LINALG_SIMD_BASE : LINALG_SIMD_AVX2), RFBI_OK);
        config cc = c;
        ensemble(&cc, 0.05 * 6.0 * RFBI_G, &o, &m[t], &ms[t], &pk[t], &plan);
    }
    assert_int_equal(linalg_simd_set(had), RFBI_OK);
    assert_memory_equal(ms[0], ms[1], o.samples * m[0]->nq * sizeof(double));
    assert_memory_equal(pk[0], pk[1], o.samples * m[0]->nq * sizeof(double));
    for (int t = 0; t < 2; t++) {
        free(ms[t]);
        free(pk[t]);
        model_free(m[t]);
    }
}

static void test_the_numbers_do_not_depend_on_the_threads(void **state)
{
    (void)state;
    two_ensembles_agree(VARY_THREADS);
}

static void test_the_numbers_do_not_depend_on_the_instruction_set(void **state)
{
    (void)state;
    /* the whole ensemble, stick-slip and peaks */
    if (linalg_simd() != LINALG_SIMD_AVX2) {
        print_message("no AVX2 here: nothing to compare\n");
        skip();
    }
    two_ensembles_agree(VARY_SIMD);
}

static void test_friction_makes_the_base_move_less(void **state)
{
    (void)state;
    config c;
    make_config(&c, (const char *const[]){"mu", "0.05", NULL});
    montecarlo_opts o;
    montecarlo_opts_default(&o);
    o.samples = 20;
    o.duration = 10.0;
    double *ms[2], *pk[2];
    model *m[2];
    montecarlo_plan plan;
    const double mt = 6.0; /* N = 5 floors of 1 and a base of 1 */
    ensemble(&c, 0.0, &o, &m[0], &ms[0], &pk[0], &plan);
    ensemble(&c, 0.05 * mt * RFBI_G, &o, &m[1], &ms[1], &pk[1], &plan);
    assert_rel(m[1]->M_t, mt, 1e-15, "total mass");
    montecarlo_stat s0, s1;
    const size_t yb = model_output_first(m[0], 'y') + m[0]->N;
    montecarlo_summarize(o.samples, m[0]->nq, yb, ms[0], pk[0], 0.95, &s0);
    montecarlo_summarize(o.samples, m[0]->nq, yb, ms[1], pk[1], 0.95, &s1);
    print_message("sigma_yb %.4e without friction, %.4e with mu' = 0.05\n", s0.sigma, s1.sigma);
    assert_true(s1.sigma_hi < s0.sigma_lo);
    for (int t = 0; t < 2; t++) {
        free(ms[t]);
        free(pk[t]);
        model_free(m[t]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_t_quantile_matches_the_tables),
        cmocka_unit_test(test_the_peak_factor_is_davenports_and_der_kiureghians),
        cmocka_unit_test(test_the_sigma_interval_is_the_root_of_the_mean_square_interval),
        cmocka_unit_test(test_the_automatic_plan_of_one_story),
        cmocka_unit_test(test_without_friction_the_ensemble_sigma_is_the_exact_sigma),
        cmocka_unit_test(test_the_95_percent_interval_covers_95_percent_of_the_time),
        cmocka_unit_test(test_the_numbers_do_not_depend_on_the_threads),
        cmocka_unit_test(test_the_numbers_do_not_depend_on_the_instruction_set),
        cmocka_unit_test(test_friction_makes_the_base_move_less),
    };
    return cmocka_run_group_tests_name("montecarlo", tests, NULL, NULL);
}
