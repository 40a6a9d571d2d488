/*
 * test_problem.c — the typed problem: every sweepable field is found by its
 * key's name and back, set and read in its key's units (S0 in cm^2/s^3
 * held as m^2/s^3), refused outside its domain with the problem unchanged;
 * setting mu turns on the solve of xi_e; the canonical text tells any two
 * problems that compute different things apart.
 */
#include "core/errors.h"
#include "core/problem.h"
#include "testutil.h"
#include "testengine.h"

static void test_every_field_is_found_by_name_and_set_in_its_key_s_units(void **state)
{
    (void)state;
    for (int k = 0; k < PROBLEM_NPARAMS; k++) {
        const char *name = problem_param_name((problem_param)k);
        assert_non_null(name);
        problem_param back;
        assert_int_equal(problem_param_find(name, &back), RFBI_OK);
        assert_int_equal((int)back, k);
        problem p = test_problem_default();
        /* 0.375 round-trips S0's unit exactly; Tb's domain starts at 0.5 s */
        const double v = problem_param_in_domain((problem_param)k, 0.375) ? 0.375 : 0.75;
        assert_int_equal(problem_set(&p, (problem_param)k, v), RFBI_OK);
        assert_true(problem_get(&p, (problem_param)k) == v);
    }
    problem p = test_problem_default();
    assert_int_equal(problem_set(&p, PROBLEM_S0, 865.8), RFBI_OK);
    assert_true(p.spectrum.S0 == 865.8 * 1e-4); /* what config_finish computes */
    assert_int_equal(problem_param_find("N", NULL), RFBI_EINVAL);
    assert_int_equal(problem_param_find("h", NULL), RFBI_EINVAL);
    assert_null(problem_param_name(PROBLEM_NPARAMS));
    assert_true(isnan(problem_get(&p, PROBLEM_NPARAMS)));
}

static void test_a_value_outside_its_domain_is_refused_and_changes_nothing(void **state)
{
    (void)state;
    problem p = test_problem_default(), q = p;
    assert_int_equal(problem_set(&p, PROBLEM_TS, 0.0), RFBI_EINVAL);
    assert_int_equal(problem_set(&p, PROBLEM_TB, -1.0), RFBI_EINVAL);
    assert_int_equal(problem_set(&p, PROBLEM_XI_B, -1e-300), RFBI_EINVAL);
    assert_int_equal(problem_set(&p, PROBLEM_ALPHA, NAN), RFBI_EINVAL);
    assert_int_equal(problem_set(&p, PROBLEM_FG, INFINITY), RFBI_EINVAL);
    assert_int_equal(problem_set(NULL, PROBLEM_TS, 1.0), RFBI_EINVAL);
    assert_memory_equal(&p, &q, sizeof p);
    /* the domain's ends (problem_param_domain): Ts 0.01..10 s, mu 0..0.5 */
    assert_int_equal(problem_set(&p, PROBLEM_TS, 0.01), RFBI_OK);
    assert_int_equal(problem_set(&p, PROBLEM_TS, 10.0), RFBI_OK);
    q = p;
    assert_int_equal(problem_set(&p, PROBLEM_TS, 1e-6), RFBI_EINVAL);
    assert_int_equal(problem_set(&p, PROBLEM_TS, 10.5), RFBI_EINVAL);
    assert_int_equal(problem_set(&p, PROBLEM_MU, 0.5000001), RFBI_EINVAL);
    assert_memory_equal(&p, &q, sizeof p);
    /* the non-negative fields take 0 */
    assert_int_equal(problem_set(&p, PROBLEM_XI_B, 0.0), RFBI_OK);
    assert_int_equal(problem_set(&p, PROBLEM_XI_G, 0.0), RFBI_OK);
}

static void test_setting_mu_turns_on_the_solve_of_xi_e(void **state)
{
    (void)state;
    problem p = test_problem_default();
    assert_false(p.have_mu);
    assert_int_equal(problem_set(&p, PROBLEM_MU, 0.04), RFBI_OK);
    assert_true(p.have_mu && p.mu == 0.04);
}

static void test_the_canonical_text_changes_with_every_field(void **state)
{
    (void)state;
    problem p = test_problem_default();
    sbuf a;
    sbuf_init(&a);
    assert_int_equal(problem_canonical(&p, &a), RFBI_OK);
    for (int k = 0; k < PROBLEM_NPARAMS; k++) {
        problem q = p;
        const double v = problem_get(&q, (problem_param)k);
        assert_int_equal(problem_set(&q, (problem_param)k, (v > 0.0 ? v : 0.25) * (1.0 + 1e-15)),
                         RFBI_OK);
        sbuf b;
        sbuf_init(&b);
        assert_int_equal(problem_canonical(&q, &b), RFBI_OK);
        if (strcmp(sbuf_text(&a), sbuf_text(&b)) == 0)
            fail_msg("%s: a different value gives the same canonical text",
                     problem_param_name((problem_param)k));
        sbuf_free(&b);
    }
    /* the same problem, the same text */
    problem q = p;
    sbuf c;
    sbuf_init(&c);
    assert_int_equal(problem_canonical(&q, &c), RFBI_OK);
    assert_string_equal(sbuf_text(&a), sbuf_text(&c));
    sbuf_free(&a);
    sbuf_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_field_is_found_by_name_and_set_in_its_key_s_units),
        cmocka_unit_test(test_a_value_outside_its_domain_is_refused_and_changes_nothing),
        cmocka_unit_test(test_setting_mu_turns_on_the_solve_of_xi_e),
        cmocka_unit_test(test_the_canonical_text_changes_with_every_field),
    };
    return cmocka_run_group_tests_name("problem", tests, NULL, NULL);
}
