/*
 * test_poly.c — polynomial values and roots: Horner's value is exact on
 * integers; the bracketed Newton root of a cubic with known roots is found
 * to the tolerance asked, from either side and when the bracket starts at
 * a root-free zero; a bracket without a sign change is refused.
 */
#include "core/errors.h"
#include "core/poly.h"
#include "testutil.h"

#include <float.h>

static void test_the_value_by_horner_is_exact_on_integers(void **state)
{
    (void)state;
    const double c[4] = {-6.0, 11.0, -6.0, 1.0}; /* (t - 1)(t - 2)(t - 3) */
    assert_true(poly_eval(c, 3, 4.0) == 6.0);
    assert_true(poly_eval(c, 3, 0.0) == -6.0);
    assert_true(poly_eval(c, 0, 5.0) == -6.0);
}

static void test_a_bracketed_root_is_found_to_the_tolerance(void **state)
{
    (void)state;
    /* roots 0.3, 0.9 and 2: the middle one from (0.5, 1.5), both ways round */
    const double r1 = 0.3, r2 = 0.9, r3 = 2.0;
    const double c[4] = {-r1 * r2 * r3, r1 * r2 + r1 * r3 + r2 * r3, -(r1 + r2 + r3), 1.0};
    double t;
    const double tol = 64.0 * DBL_EPSILON;
    assert_int_equal(poly_root(c, 3, 0.5, 1.5, poly_eval(c, 3, 0.5), poly_eval(c, 3, 1.5), tol,
                               &t),
                     RFBI_OK);
    assert_true(fabs(t - r2) <= tol);
    const double m[4] = {-c[0], -c[1], -c[2], -c[3]};
    assert_int_equal(poly_root(m, 3, 0.5, 1.5, poly_eval(m, 3, 0.5), poly_eval(m, 3, 1.5), tol,
                               &t),
                     RFBI_OK);
    assert_true(fabs(t - r2) <= tol);
    /* a bracket from a zero end: the root inside, not the end */
    const double q[3] = {0.0, -1.0, 1.0}; /* t (t - 1) */
    assert_int_equal(poly_root(q, 2, 0.0, 2.0, 0.0, poly_eval(q, 2, 2.0), tol, &t), RFBI_OK);
    assert_true(fabs(t - 1.0) <= tol);
}

static void test_a_bracket_without_a_sign_change_is_refused(void **state)
{
    (void)state;
    const double c[2] = {1.0, 1.0};
    double t;
    assert_int_equal(poly_root(c, 1, 0.0, 1.0, 1.0, 2.0, 1e-12, &t), RFBI_EINVAL);
    assert_int_equal(poly_root(c, 1, 0.0, 1.0, -1.0, 2.0, 0.0, &t), RFBI_EINVAL);
    assert_int_equal(poly_root(c, 1, 1.0, 0.0, -1.0, 2.0, 1e-12, &t), RFBI_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_value_by_horner_is_exact_on_integers),
        cmocka_unit_test(test_a_bracketed_root_is_found_to_the_tolerance),
        cmocka_unit_test(test_a_bracket_without_a_sign_change_is_refused),
    };
    return cmocka_run_group_tests_name("poly", tests, NULL, NULL);
}
