/*
 * test_montecarlo.c — the Monte Carlo ensemble and its statistics:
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
#include "nonlinear/sample.h"
#include "nonlinear/timehist.h"
#include "testutil.h"
#include "testengine.h"

#include <float.h>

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
    const montecarlo_rows rows = {*ms, *pk, NULL, NULL};
    assert_int_equal(montecarlo_run(*mdl, fmax, &c->prob.spectrum, o, plan, NULL, NULL, &rows,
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

/* ---- the design statistics of a history and of an ensemble -------------- */

/* The plan and history workspace of c's nonlinear model with friction fmax
   under o (the model and workspace freed by the caller). */
static montecarlo_history_ws *history_of(const config *c, const montecarlo_opts *o, double *fmax,
                                         model **mdl, montecarlo_plan *plan)
{
    assert_int_equal(timehist_model_alloc(&c->prob.model, c->prob.have_mu, c->prob.mu, mdl, fmax),
                     RFBI_OK);
    assert_int_equal(montecarlo_plan_init(*mdl, NULL, o, plan), RFBI_OK);
    montecarlo_history_ws *w;
    assert_int_equal(montecarlo_history_ws_alloc(*mdl, *fmax, o, plan, &w), RFBI_OK);
    return w;
}

static void test_a_pulse_that_slips_the_base_once_is_one_episode_with_its_offset(void **state)
{
    (void)state;
    /* a near-rigid one-story building on the isolator (M_t = 2 kg, fmax =
       0.05 M_t g = 0.98 N, k_b = M_t (2 pi / 2 s)^2 = 19.7 N/m: a base at
       rest within 50 mm of centre stays there), at rest, then one
       half-sine pulse of 0.8 m/s^2 over 0.6 s from t = 1 s: the holding
       force M_t a passes fmax once, at 0.8 sin(pi (t - 1) / 0.6) = mu' g,
       t = 1.126 s, the base slides about 15 mm, and sticks again */
    config c;
    make_config(&c, (const char *const[]){"N", "1", "Ts", "0.05", "xi", "0.05", "mu", "0.05",
                                          NULL});
    montecarlo_opts o;
    montecarlo_opts_default(&o);
    o.transient = 0.0;
    o.duration = 10.0;
    double fmax;
    model *m;
    montecarlo_plan plan;
    montecarlo_history_ws *w = history_of(&c, &o, &fmax, &m, &plan);
    const size_t nag = montecarlo_history_points(w), nq = m->nq;
    double *ag = calloc(nag, sizeof *ag), *ms = malloc(nq * sizeof *ms), *pk = malloc(nq * sizeof *pk);
    for (size_t i = 100; i <= 160; i++)
        ag[i] = 0.8 * sin(M_PI * (double)(i - 100) / 60.0);
    double base[MONTECARLO_BASE_PER];
    assert_int_equal(montecarlo_history(w, ag, ms, pk, base, NULL), RFBI_OK);
    /* the same ground motion, every row kept */
    double *x = malloc(nag * nq * sizeof *x);
    int *stuck = malloc(nag * sizeof *stuck);
    timehist_opts to;
    timehist_opts_default(&to);
    timehist_summary sum = {.peak = NULL};
    assert_int_equal(timehist_model_run(m, fmax, ag, nag, o.dt, &to, x, stuck, NULL, &sum),
                     RFBI_OK);
    const size_t kyb = model_output_first(m, 'y') + m->N, nw = plan.n_window;
    double off = 0.0;
    size_t sliding = 0, starts = 0;
    size_t first = 0;
    for (size_t i = 0; i < nw; i++) {
        off += x[i * nq + kyb];
        sliding += !stuck[i];
        starts += i > 0 && stuck[i - 1] && !stuck[i];
        if (!first && !stuck[i])
            first = i;
    }
    const double t1 = 1.0 + 0.6 / M_PI * asin(0.05 * RFBI_G / 0.8);
    assert_int_equal(first, (size_t)ceil(t1 / o.dt)); /* the first point past the start */
    const double span = (double)(nw - 1) * o.dt;
    print_message("slides %zu points, %zu start(s); offset %.6e m\n", sliding, starts, off / nw);
    assert_int_equal(starts, 1);
    assert_rel(base[MONTECARLO_EPISODES] * span, 1.0, 1e-15, "one episode");
    /* the slip time is exact; the rows see it to within a point at each end */
    assert_true(fabs(base[MONTECARLO_SLIP] * span - (double)sliding * o.dt) <= 2.0 * o.dt);
    assert_true(base[MONTECARLO_SLIP] > 0.0);
    assert_rel(base[MONTECARLO_OFFSET], off / (double)nw, 1e-14, "the offset: the window mean");
    /* at rest the base stays where it stopped: the history's last point */
    assert_true(stuck[nag - 1]);
    assert_rel(base[MONTECARLO_RESIDUAL], x[(nag - 1) * nq + kyb], 1e-15, "the residual");
    assert_true(fabs(base[MONTECARLO_RESIDUAL]) > 1e-3); /* it did move */
    free(ag);
    free(ms);
    free(pk);
    free(x);
    free(stuck);
    montecarlo_history_ws_free(w);
    model_free(m);
}

static void test_a_samples_residual_is_its_historys_last_point(void **state)
{
    (void)state;
    config c;
    make_config(&c, (const char *const[]){"mu", "0.1", NULL});
    montecarlo_opts o;
    montecarlo_opts_default(&o);
    o.samples = 10;
    o.duration = 10.0;
    o.threads = 1;
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    montecarlo_result r;
    assert_int_equal(montecarlo_problem_run(e, &c.prob, &o, NULL, NULL, &r), RFBI_OK);
    /* sample 3 again, through its whole history */
    double fmax;
    model *m;
    montecarlo_plan plan;
    montecarlo_history_ws *w = history_of(&c, &o, &fmax, &m, &plan);
    model *other;
    model_params pf = c.prob.model;
    pf.base = MODEL_BASE_FIXED;
    pf.xi_e = 0.0;
    assert_int_equal(model_alloc(pf.n_stories, pf.base, &other), RFBI_OK);
    assert_int_equal(model_build(other, &pf), RFBI_OK);
    assert_int_equal(montecarlo_plan_init(m, other, &o, &plan), RFBI_OK);
    assert_int_equal(plan.m, r.plan.m);
    const size_t nag = montecarlo_history_points(w), nq = m->nq;
    double *ag = calloc(nag > plan.m ? nag : plan.m, sizeof *ag);
    sample_workspace *sw;
    assert_int_equal(sample_workspace_alloc(&c.prob.spectrum, plan.m, o.dt, &sw), RFBI_OK);
    assert_int_equal(sample_draw(sw, o.seed, 3, ag), RFBI_OK);
    double *ms = malloc(nq * sizeof *ms), *pk = malloc(nq * sizeof *pk), base[4];
    assert_int_equal(montecarlo_history(w, ag, ms, pk, base, NULL), RFBI_OK); /* tapers ag */
    assert_memory_equal(base, r.base + 3 * MONTECARLO_BASE_PER, sizeof base);
    double *x = malloc(nag * nq * sizeof *x);
    int *stuck = malloc(nag * sizeof *stuck);
    timehist_opts to;
    timehist_opts_default(&to);
    assert_int_equal(timehist_model_run(m, fmax, ag, nag, o.dt, &to, x, stuck, NULL, NULL),
                     RFBI_OK);
    const size_t kyb = model_output_first(m, 'y') + m->N;
    assert_true(stuck[nag - 1]);
    assert_true(base[MONTECARLO_RESIDUAL] == x[(nag - 1) * nq + kyb]);
    free(ag);
    free(ms);
    free(pk);
    free(x);
    free(stuck);
    sample_workspace_free(sw);
    montecarlo_history_ws_free(w);
    model_free(m);
    model_free(other);
    montecarlo_result_free(&r);
    engine_free(e);
}

static void test_twice_the_motion_and_the_friction_give_twice_every_statistic(void **state)
{
    (void)state;
    /* Eq. (7) and the stick-slip equations are invariant under a ground
       motion and a friction both scaled by 2: the same xi_e, and in the
       Monte Carlo every displacement, velocity, acceleration and force twice,
       bit for bit (2 is a power of two), and the same slip share */
    config c1, c2;
    make_config(&c1, (const char *const[]){"mu", "0.05", NULL});
    make_config(&c2, (const char *const[]){"mu", "0.1", "scale", "2", NULL});
    montecarlo_opts o;
    montecarlo_opts_default(&o);
    o.samples = 12;
    o.duration = 8.0;
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    montecarlo_result r1, r2;
    assert_int_equal(montecarlo_problem_run(e, &c1.prob, &o, NULL, NULL, &r1), RFBI_OK);
    assert_int_equal(montecarlo_problem_run(e, &c2.prob, &o, NULL, NULL, &r2), RFBI_OK);
    assert_rel(r2.el.xi_e, r1.el.xi_e, 1e-12, "the same xi_e");
    const size_t nq = r1.nq, n = o.samples;
    for (size_t k = 0; k < nq; k++)
        assert_rel(r2.el_sigma[k], 2.0 * r1.el_sigma[k], 1e-12, "twice the EL sigma");
    for (size_t i = 0; i < n * nq; i++) {
        assert_true(r2.ms[i] == 4.0 * r1.ms[i]);
        assert_true(r2.peak[i] == 2.0 * r1.peak[i]);
    }
    for (size_t i = 0; i < n; i++) {
        const double *b1 = r1.base + i * MONTECARLO_BASE_PER, *b2 = r2.base + i * MONTECARLO_BASE_PER;
        assert_true(b2[MONTECARLO_OFFSET] == 2.0 * b1[MONTECARLO_OFFSET]);
        assert_true(b2[MONTECARLO_RESIDUAL] == 2.0 * b1[MONTECARLO_RESIDUAL]);
        assert_true(b2[MONTECARLO_SLIP] == b1[MONTECARLO_SLIP]);
        assert_true(b2[MONTECARLO_EPISODES] == b1[MONTECARLO_EPISODES]);
    }
    montecarlo_result_free(&r1);
    montecarlo_result_free(&r2);
    engine_free(e);
}

static void test_the_fixed_and_the_isolated_base_see_the_same_ground_motions(void **state)
{
    (void)state;
    /* one plan for every base and friction of a building: sample i is the same
       ground motion in each, so their difference carries its own interval */
    const char *const *kv[] = {(const char *const[]){"base", "fixed", NULL},
                               (const char *const[]){"mu", "0", NULL},
                               (const char *const[]){"mu", "0.12", NULL}};
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    montecarlo_opts o;
    montecarlo_opts_default(&o);
    o.samples = 10;
    o.duration = 4.0;
    montecarlo_plan p0;
    for (size_t j = 0; j < 3; j++) {
        config c;
        make_config(&c, kv[j]);
        montecarlo_result r;
        assert_int_equal(montecarlo_problem_run(e, &c.prob, &o, NULL, NULL, &r), RFBI_OK);
        if (j == 0)
            p0 = r.plan;
        assert_int_equal(r.plan.m, p0.m);
        assert_int_equal(r.plan.n_transient, p0.n_transient);
        assert_int_equal(r.plan.n_window, p0.n_window);
        montecarlo_result_free(&r);
    }
    engine_free(e);
}

/* W(f) = sum_j w_j e^{-2 pi i f j dt} of the periodic Hann window of L points:
   0.5 D(f) - 0.25 D(f - 1/(L dt)) - 0.25 D(f + 1/(L dt)), D the Dirichlet
   kernel sum_j e^{-2 pi i f j dt} summed in closed form */
static double complex_abs2_hann(double f, size_t L, double dt)
{
    double re = 0.0, im = 0.0;
    const double c[3] = {0.5, -0.25, -0.25}, sh[3] = {0.0, -1.0, 1.0};
    for (int t = 0; t < 3; t++) {
        const double th = M_PI * (f + sh[t] / ((double)L * dt)) * dt; /* half the phase step */
        const double sn = sin(th);
        const double mag = fabs(sn) < 1e-300 ? (double)L : sin((double)L * th) / sn;
        const double ph = -th * (double)(L - 1);
        re += c[t] * mag * cos(ph);
        im += c[t] * mag * sin(ph);
    }
    return re * re + im * im;
}

static void test_the_ensemble_psd_of_the_linear_base_is_the_exact_one_seen_by_welch(void **state)
{
    (void)state;
    /* mu' = 0: the response to each of the sampler's sinusoids (fixed
       amplitudes, random phases) is exact, so Welch's expected estimate is
       sum_j S(f_j) / P x (c_k dt / U) (|W(f_k - f_j)|^2 + |W(f_k + f_j)|^2) / 2;
       its band averages over five octaves must hold the Monte Carlo's within
       4 standard errors measured over the samples, and the integral the
       samples' variance lambda_0 within its t interval */
    config c;
    make_config(&c, (const char *const[]){"mu", "0", "duration", "163.84", "psd", "yb,a5",
                                          "psd_window", "20.48",
                                          NULL});
    montecarlo_opts o;
    config_montecarlo_opts(&c, &o);
    o.samples = 40;
    o.duration = 163.84;
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    montecarlo_result r;
    assert_int_equal(montecarlo_problem_run(e, &c.prob, &o, NULL, NULL, &r), RFBI_OK);
    const size_t L = r.plan.psd_L, B = r.psd_bins, n = o.samples, m = r.plan.m;
    const double dt = o.dt, P = r.plan.period, df = r.psd_df;
    assert_int_equal(L, 2048);
    double U = 0.0;
    for (size_t j = 0; j < L; j++) {
        const double wj = 0.5 * (1.0 - cos(2.0 * M_PI * (double)j / (double)L));
        U += wj * wj;
    }
    engine_result rp;
    full_result fr;
    assert_int_equal(full_psd_prepare(e, &c, &fr), RFBI_OK);
    (void)rp;
    double *row = malloc((r.nq + 1) * sizeof *row);
    const double edges[6] = {0.2, 0.4, 0.8, 1.6, 3.2, 6.4};
    for (size_t q = 0; q < 2; q++) {
        /* the expected estimate at each bin up to 6.4 Hz, from the sinusoids to 12.8 Hz */
        const size_t kmax = (size_t)(6.4 / df) + 2, jmax = (size_t)(12.8 * P);
        double *ES = calloc(kmax, sizeof *ES);
        for (size_t j = 1; j < m / 2 && j <= jmax; j++) {
            const double fj = (double)j / P;
            assert_int_equal(engine_psd_row(e, fj, row), RFBI_OK);
            const double pw = row[1 + o.psd_q[q]] / P;
            for (size_t k = 0; k < kmax; k++) {
                const double fk = (double)k * df, ck = k == 0 ? 1.0 : 2.0;
                ES[k] += pw * ck * dt / U * 0.5 *
                         (complex_abs2_hann(fk - fj, L, dt) + complex_abs2_hann(fk + fj, L, dt));
            }
        }
        for (size_t bnd = 0; bnd < 5; bnd++) {
            double want = 0.0, mean = 0.0, ss = 0.0;
            for (size_t k = 0; k < kmax; k++) {
                const double fk = (double)k * df;
                if (fk >= edges[bnd] && fk < edges[bnd + 1])
                    want += ES[k] * df;
            }
            for (size_t i = 0; i < n; i++) {
                double bp = 0.0;
                for (size_t k = 0; k < B; k++) {
                    const double fk = (double)k * df;
                    if (fk >= edges[bnd] && fk < edges[bnd + 1])
                        bp += r.psd[(i * 2 + q) * B + k] * df;
                }
                mean += bp / (double)n;
                ss += bp * bp;
            }
            const double se = sqrt((ss / (double)n - mean * mean) / (double)(n - 1));
            print_message("%s %.1f-%.1f Hz: Monte Carlo %.4e, Welch's expectation %.4e "
                          "(%+.2f standard errors)\n",
                          q ? "a5" : "yb", edges[bnd], edges[bnd + 1], mean, want,
                          (mean - want) / se);
            assert_true(fabs(mean - want) <= 4.0 * se);
        }
        /* the integral: each sample's Welch mean square, against lambda_0 */
        const size_t k = o.psd_q[q];
        double mean = 0.0, ss = 0.0;
        for (size_t i = 0; i < n; i++) {
            double tot = 0.0;
            for (size_t b = 0; b < B; b++)
                tot += r.psd[(i * 2 + q) * B + b] * df;
            mean += tot / (double)n;
            ss += tot * tot;
        }
        const double se = sqrt((ss / (double)n - mean * mean) / (double)(n - 1));
        print_message("integral %.5e against lambda_0 %.5e (%+.2f standard errors)\n", mean,
                      r.lambda[3 * k], (mean - r.lambda[3 * k]) / se);
        /* 3.3 standard errors: the 99.9 % level, so that one fixed seed's draw
           does not fail a test of an unbiased estimate one time in twenty */
        assert_true(fabs(mean - r.lambda[3 * k]) <= 3.3 * se);
        free(ES);
    }
    free(row);
    montecarlo_result_free(&r);
    engine_free(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_peak_factor_is_davenports_and_der_kiureghians),
        cmocka_unit_test(test_the_sigma_interval_is_the_root_of_the_mean_square_interval),
        cmocka_unit_test(test_the_automatic_plan_of_one_story),
        cmocka_unit_test(test_without_friction_the_ensemble_sigma_is_the_exact_sigma),
        cmocka_unit_test(test_the_95_percent_interval_covers_95_percent_of_the_time),
        cmocka_unit_test(test_the_numbers_do_not_depend_on_the_threads),
        cmocka_unit_test(test_the_numbers_do_not_depend_on_the_instruction_set),
        cmocka_unit_test(test_friction_makes_the_base_move_less),
        cmocka_unit_test(test_a_pulse_that_slips_the_base_once_is_one_episode_with_its_offset),
        cmocka_unit_test(test_a_samples_residual_is_its_historys_last_point),
        cmocka_unit_test(test_twice_the_motion_and_the_friction_give_twice_every_statistic),
        cmocka_unit_test(test_the_fixed_and_the_isolated_base_see_the_same_ground_motions),
        cmocka_unit_test(test_the_ensemble_psd_of_the_linear_base_is_the_exact_one_seen_by_welch),
    };
    return cmocka_run_group_tests_name("montecarlo", tests, NULL, NULL);
}
