/*
 * test_model.c — the structural model: the built K gives the fixed-base
 * period Ts; the fixed-base and whole-system modes are mass-orthonormal;
 * the Table 2 damping sets; the classical damping matrix is diagonal in the
 * modes with 2 xi_j w_j; argument checks.
 * Tolerances: orthonormality and eigen-identities hold to rounding, so
 * 1e3 DBL_EPSILON times the matrix scale (LAPACK's dsyev/dsygv are backward
 * stable with errors of order n eps ||A||).
 */
#include "core/model.h"
#include "core/errors.h"
#include "testutil.h"

#include <float.h>

static model *built(size_t N, model_base base, const model_params *p0)
{
    model_params p;
    if (p0)
        p = *p0;
    else {
        model_params_default(&p);
        p.n_stories = N;
        model_damping_set('A', N, p.xi);
    }
    p.base = base;
    model *m = NULL;
    assert_int_equal(model_alloc(N, base, &m), RFBI_OK);
    assert_int_equal(model_build(m, &p), RFBI_OK);
    return m;
}

static void test_the_built_stiffness_gives_the_fixed_base_period_Ts(void **state)
{
    (void)state;
    const size_t Ns[] = {1, 2, 5, 10, 30, 100};
    for (size_t t = 0; t < sizeof Ns / sizeof Ns[0]; t++) {
        model *m = built(Ns[t], MODEL_BASE_FIXED, NULL);
        /* A backward-stable symmetric eigensolver perturbs the smallest
           eigenvalue by O(n eps ||K||): relative error n eps kappa(K),
           kappa = (w_N / w_1)^2 (Golub & Van Loan, Thm 8.1.4); allow 4x. */
        const double w1 = m->omega[0], wN = m->omega[m->N - 1];
        const double tol = 4.0 * (double)(m->N + 1) * DBL_EPSILON * (wN / w1) * (wN / w1);
        /* the fixed-base model's own modes (dsyev at alloc) ... */
        assert_rel(2.0 * M_PI / w1, 0.5, tol, "fundamental period (dsyev)");
        /* ... and the whole-system modes of the balanced form (dsygv) */
        assert_rel(2.0 * M_PI / m->Om[0], 0.5, tol, "fundamental period (dsygv)");
        model_free(m);
    }
}

static void test_a_single_story_has_the_closed_form_stiffness(void **state)
{
    (void)state;
    model *m = built(1, MODEL_BASE_FIXED, NULL);
    /* m = 1: k = (2 pi / Ts)^2 */
    assert_rel(m->k, pow(2.0 * M_PI / 0.5, 2), 1e3 * DBL_EPSILON, "k");
    model_free(m);
}

static void test_the_fixed_base_modes_are_mass_orthonormal_and_diagonalise_K(void **state)
{
    (void)state;
    const size_t N = 7;
    model *m = built(N, MODEL_BASE_FIXED, NULL);
    const double kscale = 4.0 * m->k;
    for (size_t a = 0; a < N; a++)
        for (size_t b = 0; b < N; b++) {
            double mm = 0.0, kk = 0.0;
            for (size_t i = 0; i < N; i++)
                for (size_t j = 0; j < N; j++) {
                    mm += m->phi[i + a * N] * m->Ms[i + j * N] * m->phi[j + b * N];
                    kk += m->phi[i + a * N] * m->Ks[i + j * N] * m->phi[j + b * N];
                }
            assert_true(fabs(mm - (a == b)) < 1e3 * DBL_EPSILON);
            const double want = a == b ? m->omega[a] * m->omega[a] : 0.0;
            assert_true(fabs(kk - want) < 1e3 * DBL_EPSILON * kscale);
        }
    model_free(m);
}

static void test_modal_damping_is_diagonal_in_the_modes_with_two_xi_omega(void **state)
{
    (void)state;
    const size_t N = 5;
    model *m = built(N, MODEL_BASE_FIXED, NULL);
    const double xiA[5] = {0.05, 0.07, 0.10, 0.12, 0.14};
    for (size_t a = 0; a < N; a++)
        for (size_t b = 0; b < N; b++) {
            double cc = 0.0;
            for (size_t i = 0; i < N; i++)
                for (size_t j = 0; j < N; j++)
                    cc += m->phi[i + a * N] * m->Cs[i + j * N] * m->phi[j + b * N];
            const double want = a == b ? 2.0 * xiA[a] * m->omega[a] : 0.0;
            assert_true(fabs(cc - want) < 1e3 * DBL_EPSILON * m->omega[N - 1]);
        }
    model_free(m);
}

static void test_the_isolated_system_modes_are_mass_orthonormal(void **state)
{
    (void)state;
    const size_t N = 5, n = N + 1;
    model *m = built(N, MODEL_BASE_ISOLATED, NULL);
    for (size_t a = 0; a < n; a++)
        for (size_t b = 0; b < n; b++) {
            double mm = 0.0;
            for (size_t i = 0; i < n; i++)
                for (size_t j = 0; j < n; j++)
                    mm += m->Psi[i + a * n] * m->Ms[i + j * n] * m->Psi[j + b * n];
            assert_true(fabs(mm - (a == b)) < 1e3 * DBL_EPSILON * m->M_t);
        }
    /* total reference mass: a rigid superstructure would have period Tb,
       so the first isolated period is a little longer than Tb */
    assert_true(2.0 * M_PI / m->Om[0] > 2.0);
    assert_rel(m->k_b, m->M_t * pow(2.0 * M_PI / 2.0, 2), 1e3 * DBL_EPSILON, "k_b");
    model_free(m);
}

static void test_story_damping_assembles_dashpots_like_K(void **state)
{
    (void)state;
    model_params p;
    model_params_default(&p);
    p.damping = MODEL_DAMPING_STORY;
    p.base = MODEL_BASE_FIXED;
    model *m = built(5, MODEL_BASE_FIXED, &p);
    const double c1 = 2.0 * 0.05 * sqrt(m->k), c2 = 2.0 * 0.07 * sqrt(m->k);
    assert_rel(m->Cs[0], c1 + c2, 1e3 * DBL_EPSILON, "C11");
    assert_rel(m->Cs[1], -c2, 1e3 * DBL_EPSILON, "C21");
    assert_rel(m->Cs[4 + 4 * 5], 2.0 * 0.14 * sqrt(m->k), 1e3 * DBL_EPSILON, "C55");
    model_free(m);
}

static void test_the_table_2_damping_sets_are_as_printed(void **state)
{
    (void)state;
    double xi[7];
    assert_int_equal(model_damping_set('B', 5, xi), RFBI_OK);
    assert_true(xi[0] == 0.10 && xi[1] == 0.14 && xi[2] == 0.20 && xi[3] == 0.24 &&
                xi[4] == 0.28);
    assert_int_equal(model_damping_set('A', 7, xi), RFBI_OK);
    assert_true(xi[4] == 0.14 && xi[5] == 0.14 && xi[6] == 0.14);
    assert_int_equal(model_damping_set('C', 5, xi), RFBI_EINVAL);
}

static void test_outputs_are_named_in_the_documented_order(void **state)
{
    (void)state;
    model *m = built(2, MODEL_BASE_ISOLATED, NULL);
    const char *want[] = {"y1", "y2", "yb", "v1", "v2", "vb", "a1",
                          "a2", "ab", "d1", "d2", "V",  "Vb", "yt"};
    assert_int_equal(m->nq, 14);
    for (size_t k = 0; k < m->nq; k++) {
        char name[16];
        const char *unit;
        assert_int_equal(model_output_name(m, k, name, sizeof name, &unit), RFBI_OK);
        assert_string_equal(name, want[k]);
    }
    model_free(m);
    m = built(2, MODEL_BASE_FIXED, NULL);
    assert_int_equal(m->nq, 10);
    char name[16];
    model_output_name(m, 4, name, sizeof name, NULL);
    assert_string_equal(name, "a1");
    model_output_name(m, 8, name, sizeof name, NULL);
    assert_string_equal(name, "V");
    model_output_name(m, 9, name, sizeof name, NULL);
    assert_string_equal(name, "yt");
    model_free(m);
}

static void test_invalid_parameters_are_refused(void **state)
{
    (void)state;
    model *m = NULL;
    assert_int_equal(model_alloc(0, MODEL_BASE_FIXED, &m), RFBI_EINVAL);
    assert_int_equal(model_alloc(MODEL_N_MAX + 1, MODEL_BASE_FIXED, &m), RFBI_EINVAL);
    assert_int_equal(model_alloc(3, MODEL_BASE_ISOLATED, &m), RFBI_OK);
    model_params p;
    model_params_default(&p);
    p.n_stories = 3;
    p.Ts = 0.0;
    assert_int_equal(model_build(m, &p), RFBI_EINVAL);
    p.Ts = 0.5;
    p.xi[1] = -0.01;
    assert_int_equal(model_build(m, &p), RFBI_EINVAL);
    p.xi[1] = 0.05;
    p.Tb = NAN;
    assert_int_equal(model_build(m, &p), RFBI_EINVAL);
    p.Tb = 2.0;
    p.n_stories = 4; /* does not match the allocation */
    assert_int_equal(model_build(m, &p), RFBI_EINVAL);
    model_free(m);
    model_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_built_stiffness_gives_the_fixed_base_period_Ts),
        cmocka_unit_test(test_a_single_story_has_the_closed_form_stiffness),
        cmocka_unit_test(test_the_fixed_base_modes_are_mass_orthonormal_and_diagonalise_K),
        cmocka_unit_test(test_modal_damping_is_diagonal_in_the_modes_with_two_xi_omega),
        cmocka_unit_test(test_the_isolated_system_modes_are_mass_orthonormal),
        cmocka_unit_test(test_story_damping_assembles_dashpots_like_K),
        cmocka_unit_test(test_the_table_2_damping_sets_are_as_printed),
        cmocka_unit_test(test_outputs_are_named_in_the_documented_order),
        cmocka_unit_test(test_invalid_parameters_are_refused),
    };
    return cmocka_run_group_tests_name("model", tests, NULL, NULL);
}
