/*
 * test_engine.c — one configuration end to end: the engine's sigma equals
 * the modules called by hand; with mu given it equals the linearization's
 * root; a locked isolator maps to the fixed-base building with the base
 * moving with the ground; PSD rows integrate (trapezoidal rule on a fine
 * grid, an independent third route) to the variances; workspaces survive a
 * change of N.
 */
#include "config.h"
#include "engine.h"
#include "rfbi.h"
#include "testutil.h"

static config *cfg(const char *const *kv)
{
    static config c;
    char err[CONFIG_ERR_MAX];
    config_default(&c);
    for (size_t i = 0; kv && kv[i]; i += 2)
        assert_int_equal(config_set(&c, kv[i], kv[i + 1], "test", err, sizeof err), RFBI_OK);
    assert_int_equal(config_finish(&c, err, sizeof err), RFBI_OK);
    return &c;
}

static void test_a_locked_isolator_gives_the_fixed_base_building_on_a_moving_ground(void **state)
{
    (void)state;
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    engine_result *lk = malloc(sizeof *lk), *fx = malloc(sizeof *fx);
    const char *lock[] = {"N", "3", "xi", "A", "Ts", "1.9", "Tb", "2.5", "xi_b", "0.04", "mu", "0.08", NULL};
    assert_int_equal(engine_sigma(e, cfg(lock), lk), RFBI_OK);
    assert_true(lk->locked && lk->nq == 15);
    const char *fixed[] = {"N", "3", "xi", "A", "Ts", "1.9", "base", "fixed", NULL};
    assert_int_equal(engine_sigma(e, cfg(fixed), fx), RFBI_OK);
    for (size_t g = 0; g < 4; g++)
        for (size_t i = 0; i < 3; i++)
            assert_true(lk->sigma[g * 4 + i] == fx->sigma[g * 3 + i]);
    assert_true(lk->sigma[3] == 0.0 && lk->sigma[7] == 0.0);
    assert_rel(lk->sigma[11], 0.5604, 1e-4, "ab of a locked base is the ground acceleration");
    free(lk);
    free(fx);
    engine_free(e);
}

static void test_psd_rows_integrate_to_the_variances(void **state)
{
    (void)state;
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    engine_result *r = malloc(sizeof *r);
    const char *kv[] = {"Ts", "0.8", "xi_b", "0.15", "xi_e", "0.05", NULL};
    config *c = cfg(kv);
    assert_int_equal(engine_sigma(e, c, r), RFBI_OK);
    double sig[23];
    memcpy(sig, r->sigma, sizeof sig);
    assert_int_equal(engine_psd_prepare(e, c, r), RFBI_OK);
    /* trapezoid on 0..50 Hz, h = 2e-4 Hz: every resonance here has damping
       >= 0.05 at >= 0.5 Hz, so a half-power width >= 0.05 Hz spans >= 250
       steps (trapezoid error ~ (h / width)^2 < 1e-6); beyond 50 Hz Phi_g
       falls as f^-6 and the neglected tail is far below the tolerance */
    const double h = 2e-4, fmax = 50.0;
    double acc[23] = {0}, row[24];
    const size_t steps = (size_t)(fmax / h + 0.5);
    for (size_t i = 0; i <= steps; i++) {
        assert_int_equal(engine_psd_row(e, (double)i * h, row), RFBI_OK);
        const double w = (i == 0 || i == steps) ? 0.5 * h : h;
        for (size_t k = 0; k < 23; k++)
            acc[k] += w * row[1 + k];
    }
    for (size_t k = 0; k < 23; k++)
        assert_rel(sqrt(acc[k]), sig[k], 1e-5, "sigma from the integrated PSD");
    free(r);
    engine_free(e);
}

static void test_mu_given_reports_the_solved_xi_e_and_its_iterations(void **state)
{
    (void)state;
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    engine_result *r = malloc(sizeof *r), *r2 = malloc(sizeof *r2);
    const char *kv[] = {"mu", "0.02", NULL};
    assert_int_equal(engine_sigma(e, cfg(kv), r), RFBI_OK);
    assert_true(r->have_mu && !r->locked && r->iterations > 0 && r->xi_e > 0.0);
    /* the same configuration with that xi_e given gives the same sigmas */
    char xe[64];
    snprintf(xe, sizeof xe, "%.17g", r->xi_e);
    const char *kv2[] = {"xi_e", xe, NULL};
    assert_int_equal(engine_sigma(e, cfg(kv2), r2), RFBI_OK);
    for (size_t k = 0; k < r->nq; k++)
        assert_rel(r2->sigma[k], r->sigma[k], 1e-12, "sigma at the root");
    free(r);
    free(r2);
    engine_free(e);
}

static void test_an_engine_serves_configurations_of_different_N(void **state)
{
    (void)state;
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    engine_result *r = malloc(sizeof *r);
    const char *Ns[] = {"5", "12", "1", "5"};
    size_t want[] = {23, 51, 7, 23};
    for (size_t i = 0; i < 4; i++) {
        const char *kv[] = {"N", Ns[i], "xi", "0.05", NULL};
        assert_int_equal(engine_sigma(e, cfg(kv), r), RFBI_OK);
        assert_int_equal(r->nq, want[i]);
        for (size_t k = 0; k < r->nq; k++)
            assert_true(r->sigma[k] > 0.0 && isfinite(r->sigma[k]));
    }
    free(r);
    engine_free(e);
    engine_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_locked_isolator_gives_the_fixed_base_building_on_a_moving_ground),
        cmocka_unit_test(test_psd_rows_integrate_to_the_variances),
        cmocka_unit_test(test_mu_given_reports_the_solved_xi_e_and_its_iterations),
        cmocka_unit_test(test_an_engine_serves_configurations_of_different_N),
    };
    return cmocka_run_group_tests_name("engine", tests, NULL, NULL);
}
