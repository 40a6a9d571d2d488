/*
 * test_sweep.c — sweep axes and the sweep runner: a point is the decimal
 * start + i step rounded once (0.1:1:0.1 gives the double of 0.3, not
 * 0.1 + 0.1 + 0.1), the count reaches the stop when it is on the grid, and
 * a start of more digits falls back to start + i step; bad axes are
 * refused; a grid's last axis varies fastest; the runner gives exactly the
 * engine's sigma at every point, the same for any thread count, and names
 * the lowest failing point.
 */
#include "core/errors.h"
#include "core/sweep.h"
#include "testutil.h"
#include "testengine.h"

static void test_points_are_the_decimals_written(void **state)
{
    (void)state;
    sweep_axis ax;
    assert_int_equal(sweep_axis_init(PROBLEM_TS, 0.1, 1.0, 0.1, 100, &ax), RFBI_OK);
    assert_int_equal(ax.count, 10);
    assert_true(0.1 + 0.1 + 0.1 != 0.3); /* why it matters */
    assert_true(sweep_axis_value(&ax, 2) == 0.3);
    assert_true(sweep_axis_value(&ax, 6) == 0.7);
    assert_true(sweep_axis_value(&ax, 9) == 1.0);
    assert_int_equal(sweep_axis_init(PROBLEM_TS, 0.5, 2.0, 0.05, 100, &ax), RFBI_OK);
    assert_int_equal(ax.count, 31);
    assert_true(sweep_axis_value(&ax, 30) == 2.0);
    assert_true(sweep_axis_value(&ax, 13) == 1.15);
    /* 1/3 is no decimal of at most 15 digits: start + i step */
    const double third = 1.0 / 3.0;
    assert_int_equal(sweep_axis_init(PROBLEM_TS, third, 1.0, 0.25, 100, &ax), RFBI_OK);
    assert_false(ax.exact);
    assert_true(sweep_axis_value(&ax, 2) == third + 2.0 * 0.25);
}

static void test_bad_axes_are_refused(void **state)
{
    (void)state;
    sweep_axis ax;
    assert_int_equal(sweep_axis_init(PROBLEM_TS, 0.1, 1.0, 0.0, 100, &ax), RFBI_EINVAL);
    assert_int_equal(sweep_axis_init(PROBLEM_TS, 0.1, 1.0, -0.1, 100, &ax), RFBI_EINVAL);
    assert_int_equal(sweep_axis_init(PROBLEM_TS, 1.0, 0.1, 0.1, 100, &ax), RFBI_EINVAL);
    assert_int_equal(sweep_axis_init(PROBLEM_TS, 0.1, 1.0, 0.1, 9, &ax), RFBI_EINVAL);
    assert_int_equal(sweep_axis_init(PROBLEM_TS, NAN, 1.0, 0.1, 100, &ax), RFBI_EINVAL);
    assert_int_equal(sweep_axis_init(PROBLEM_NPARAMS, 0.1, 1.0, 0.1, 100, &ax), RFBI_EINVAL);
}

static void test_the_last_axis_of_a_grid_varies_fastest(void **state)
{
    (void)state;
    sweep_axis ax[2];
    assert_int_equal(sweep_axis_init(PROBLEM_TS, 0.2, 0.4, 0.1, 100, &ax[0]), RFBI_OK);
    assert_int_equal(sweep_axis_init(PROBLEM_MU, 0.01, 0.02, 0.01, 100, &ax[1]), RFBI_OK);
    assert_int_equal(sweep_grid_points(ax, 2), 6);
    const problem base = test_problem_default();
    problem p;
    double x[2];
    assert_int_equal(sweep_grid_problem(&base, ax, 2, 3, &p, x), RFBI_OK);
    assert_true(x[0] == 0.3 && x[1] == 0.02);
    assert_true(p.model.Ts == 0.3 && p.mu == 0.02 && p.have_mu);
    assert_int_equal(sweep_grid_problem(&base, ax, 2, 6, &p, x), RFBI_EINVAL);
}

static void test_the_runner_gives_the_engine_s_sigma_for_any_thread_count(void **state)
{
    (void)state;
    sweep_axis ax[2];
    assert_int_equal(sweep_axis_init(PROBLEM_TS, 0.1, 1.5, 0.1, 100, &ax[0]), RFBI_OK);
    assert_int_equal(sweep_axis_init(PROBLEM_MU, 0.02, 0.1, 0.04, 100, &ax[1]), RFBI_OK);
    const problem base = test_problem_default();
    const size_t np = sweep_grid_points(ax, 2), nq = model_nq(5, MODEL_BASE_ISOLATED);
    double *s1 = malloc(np * nq * sizeof *s1), *s3 = malloc(np * nq * sizeof *s3);
    engine_result *i1 = malloc(np * sizeof *i1), *i3 = malloc(np * sizeof *i3);
    assert_int_equal(sweep_sigma(&base, ax, 2, 1, s1, i1, NULL), RFBI_OK);
    assert_int_equal(sweep_sigma(&base, ax, 2, 3, s3, i3, NULL), RFBI_OK);
    assert_memory_equal(s1, s3, np * nq * sizeof *s1);
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    double *one = malloc(nq * sizeof *one);
    for (size_t k = 0; k < np; k += 7) {
        problem p;
        engine_result r;
        assert_int_equal(sweep_grid_problem(&base, ax, 2, k, &p, NULL), RFBI_OK);
        assert_int_equal(engine_sigma(e, &p, &r, one), RFBI_OK);
        assert_memory_equal(one, s1 + k * nq, nq * sizeof *one);
        assert_true(r.xi_e == i3[k].xi_e && r.iterations == i3[k].iterations);
    }
    /* an undamped building (every ratio 0) has no stationary response: the
       first point of this axis of xi_e fails, and is named */
    problem und = base;
    und.model.xi_b = 0.0;
    for (size_t j = 0; j < und.model.n_stories; j++)
        und.model.xi[j] = 0.0;
    sweep_axis xe;
    assert_int_equal(sweep_axis_init(PROBLEM_XI_E, 0.0, 0.1, 0.05, 100, &xe), RFBI_OK);
    size_t bad = 99;
    assert_int_not_equal(sweep_sigma(&und, &xe, 1, 2, s1, NULL, &bad), RFBI_OK);
    assert_int_equal(bad, 0);
    free(one);
    engine_free(e);
    free(s1);
    free(s3);
    free(i1);
    free(i3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_points_are_the_decimals_written),
        cmocka_unit_test(test_bad_axes_are_refused),
        cmocka_unit_test(test_the_last_axis_of_a_grid_varies_fastest),
        cmocka_unit_test(test_the_runner_gives_the_engine_s_sigma_for_any_thread_count),
    };
    return cmocka_run_group_tests_name("sweep", tests, NULL, NULL);
}
