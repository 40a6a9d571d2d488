/*
 * test_frf.c — complex frequency responses (Eq. 11): the SDOF closed form;
 * absolute accelerations equal 1 - w^2 (Y_b + Y_i) (Eqs. 12-13); and, with
 * story damping and the base reference mass, the paper's own Eqs. (16)-(20)
 * coded here separately from the displacement responses, to 1e-12 at sampled
 * frequencies (MODEL.md's reading: story w_i, xi_i; mu_i = m_i / m_{i-1};
 * Eq. (20)'s w_2 read as w_b).
 */
#include "core/frf.h"
#include "core/model.h"
#include "core/errors.h"
#include "testutil.h"

#include <complex.h>
#include <float.h>

static const double omegas[] = {0.3, 1.0, 3.7, 9.0, 12.566, 25.0, 60.0};

static void test_a_single_story_matches_the_sdof_closed_form(void **state)
{
    (void)state;
    model_params p;
    model_params_default(&p);
    p.n_stories = 1;
    p.base = MODEL_BASE_FIXED;
    p.Ts = 0.7;
    p.xi[0] = 0.03;
    model *m;
    frf_workspace *w;
    assert_int_equal(model_alloc(1, MODEL_BASE_FIXED, &m), RFBI_OK);
    assert_int_equal(model_build(m, &p), RFBI_OK);
    assert_int_equal(frf_workspace_alloc(1, m->nq, &w), RFBI_OK);
    const double wn = 2.0 * M_PI / 0.7;
    for (size_t i = 0; i < sizeof omegas / sizeof omegas[0]; i++) {
        const double om = omegas[i];
        double complex H[4];
        assert_int_equal(frf_eval(w, m, om, H, NULL), RFBI_OK);
        const double complex y = -1.0 / (wn * wn - om * om + 2.0 * I * 0.03 * wn * om);
        const double complex a = (wn * wn + 2.0 * I * 0.03 * wn * om) / (wn * wn - om * om + 2.0 * I * 0.03 * wn * om);
        /* a 1x1 complex solve: a few eps */
        assert_true(cabs(H[0] - y) <= 64 * DBL_EPSILON * cabs(y));
        assert_true(cabs(H[1] - I * om * y) <= 64 * DBL_EPSILON * cabs(om * y));
        assert_true(cabs(H[2] - a) <= 64 * DBL_EPSILON * cabs(a));
    }
    frf_workspace_free(w);
    model_free(m);
}

static void test_absolute_accelerations_equal_one_minus_omega_squared_displacements(void **state)
{
    (void)state;
    model_params p;
    model_params_default(&p);
    model *m;
    frf_workspace *w;
    assert_int_equal(model_alloc(5, MODEL_BASE_ISOLATED, &m), RFBI_OK);
    assert_int_equal(model_build(m, &p), RFBI_OK);
    assert_int_equal(frf_workspace_alloc(m->n, m->nq, &w), RFBI_OK);
    for (size_t i = 0; i < sizeof omegas / sizeof omegas[0]; i++) {
        const double om = omegas[i];
        double complex H[26];
        assert_int_equal(frf_eval(w, m, om, H, NULL), RFBI_OK);
        const double complex Yb = H[5];
        for (size_t f = 0; f < 5; f++) {
            const double complex want = 1.0 - om * om * (Yb + H[f]);
            /* 1 - w^2 Y cancels as w grows: allow eps times the cancelled size */
            const double scale = 1.0 + om * om * cabs(Yb + H[f]);
            assert_true(cabs(H[12 + f] - want) <= 1e3 * DBL_EPSILON * scale);
        }
        assert_true(cabs(H[17] - (1.0 - om * om * Yb)) <= 1e3 * DBL_EPSILON * (1.0 + om * om * cabs(Yb)));
    }
    frf_workspace_free(w);
    model_free(m);
}

static void test_story_damping_with_base_mass_reproduces_eqs_16_to_20(void **state)
{
    (void)state;
    const size_t n = 5;
    const double alphas[] = {1.0, 0.6};
    for (size_t t = 0; t < 2; t++) {
        model_params p;
        model_params_default(&p);
        p.damping = MODEL_DAMPING_STORY;
        p.mref = MODEL_MREF_BASE;
        p.alpha = alphas[t];
        p.xi_b = 0.08;
        p.xi_e = 0.12;
        p.Ts = 0.8;
        model *m;
        frf_workspace *w;
        assert_int_equal(model_alloc(n, MODEL_BASE_ISOLATED, &m), RFBI_OK);
        assert_int_equal(model_build(m, &p), RFBI_OK);
        assert_int_equal(frf_workspace_alloc(m->n, m->nq, &w), RFBI_OK);
        /* story quantities of Eqs. (16)-(20): floor masses 1, m_b = 1/alpha */
        double wi[6], xii[6], mu[6];
        for (size_t i = 1; i <= n; i++) {
            wi[i] = sqrt(m->k / 1.0);
            xii[i] = p.xi[i - 1];
            mu[i] = i == 1 ? p.alpha : 1.0; /* m_i / m_{i-1} */
        }
        const double wb = sqrt(m->k_b / m->m_b); /* m_ref = m_b */
        for (size_t s = 0; s < sizeof omegas / sizeof omegas[0]; s++) {
            const double om = omegas[s];
            const double complex io = I * om;
            double complex H[26], Q[6];
            assert_int_equal(frf_eval(w, m, om, H, Q), RFBI_OK);
            double complex Hy[7]; /* Hy[0] = 0 (the base itself, relative), 1..n floors */
            Hy[0] = 0.0;
            for (size_t i = 1; i <= n; i++)
                Hy[i] = Q[i];
            const double complex Hyb = Q[0];
            double complex Ha[6];
            /* Eq. (16): the top floor */
            Ha[n] = -wi[n] * wi[n] * Hy[n] - 2.0 * xii[n] * wi[n] * io * Hy[n] +
                    wi[n] * wi[n] * Hy[n - 1] + 2.0 * xii[n] * wi[n] * io * Hy[n - 1];
            /* Eqs. (17)-(19): floors n-1 .. 1 */
            for (size_t j = n - 1; j >= 1; j--)
                Ha[j] = mu[j + 1] * wi[j + 1] * wi[j + 1] * Hy[j + 1] +
                        2.0 * xii[j + 1] * wi[j + 1] * io * mu[j + 1] * Hy[j + 1] -
                        (wi[j] * wi[j] + wi[j + 1] * wi[j + 1] * mu[j + 1]) * Hy[j] -
                        (2.0 * xii[j] * wi[j] + 2.0 * xii[j + 1] * wi[j + 1] * mu[j + 1]) * io * Hy[j] +
                        wi[j] * wi[j] * Hy[j - 1] + 2.0 * xii[j] * wi[j] * io * Hy[j - 1];
            /* Eq. (20), with its w_2 read as w_b */
            Ha[0] = mu[1] * wi[1] * wi[1] * Hy[1] + 2.0 * xii[1] * wi[1] * io * mu[1] * Hy[1] -
                    wb * wb * Hyb - 2.0 * wb * (p.xi_e + p.xi_b) * io * Hyb;
            /* The equations give the acceleration of each mass relative to
               the ground in the paper's Eq. (14)-(15) sense: floors include
               the base motion, so compare with the engine's a_i and a_b. */
            double amax = 0.0;
            for (size_t i = 0; i <= n; i++)
                amax = fmax(amax, cabs(Ha[i]));
            for (size_t i = 1; i <= n; i++)
                if (!(cabs(H[12 + i - 1] - Ha[i]) <= 1e-12 * amax))
                    fail_msg("alpha %g, w %g, floor %zu: engine %g%+gi, Eqs. 16-19 %g%+gi", p.alpha,
                             om, i, creal(H[12 + i - 1]), cimag(H[12 + i - 1]), creal(Ha[i]),
                             cimag(Ha[i]));
            if (!(cabs(H[17] - Ha[0]) <= 1e-12 * amax))
                fail_msg("alpha %g, w %g, base: engine %g%+gi, Eq. 20 %g%+gi", p.alpha, om,
                         creal(H[17]), cimag(H[17]), creal(Ha[0]), cimag(Ha[0]));
        }
        frf_workspace_free(w);
        model_free(m);
    }
}

static void test_a_negative_frequency_is_refused(void **state)
{
    (void)state;
    model_params p;
    model_params_default(&p);
    model *m;
    frf_workspace *w;
    assert_int_equal(model_alloc(5, MODEL_BASE_ISOLATED, &m), RFBI_OK);
    assert_int_equal(model_build(m, &p), RFBI_OK);
    assert_int_equal(frf_workspace_alloc(m->n, m->nq, &w), RFBI_OK);
    double complex H[26];
    assert_int_equal(frf_eval(w, m, -1.0, H, NULL), RFBI_EINVAL);
    assert_int_equal(frf_eval(w, m, NAN, H, NULL), RFBI_EINVAL);
    frf_workspace_free(w);
    model_free(m);
}

static void test_a_model_of_modes_only_is_refused_until_its_matrices_are_built(void **state)
{
    (void)state;
    model_params p;
    model_params_default(&p);
    model *m;
    frf_workspace *w;
    assert_int_equal(model_alloc(5, MODEL_BASE_ISOLATED, &m), RFBI_OK);
    assert_int_equal(frf_workspace_alloc(6, m->nq, &w), RFBI_OK);
    double complex H[MODEL_NQ(5, MODEL_BASE_ISOLATED)], H2[MODEL_NQ(5, MODEL_BASE_ISOLATED)];
    assert_int_equal(model_build(m, &p), RFBI_OK);
    assert_int_equal(frf_eval(w, m, 3.7, H2, NULL), RFBI_OK);
    p.Ts = 1.1; /* the matrices left in m are this one's */
    assert_int_equal(model_build(m, &p), RFBI_OK);
    p.Ts = 0.5;
    assert_int_equal(model_build_modes(m, &p), RFBI_OK);
    assert_int_equal(frf_eval(w, m, 3.7, H, NULL), RFBI_EINVAL);
    assert_int_equal(model_build_matrices(m), RFBI_OK);
    assert_int_equal(frf_eval(w, m, 3.7, H, NULL), RFBI_OK);
    for (size_t k = 0; k < m->nq; k++)
        assert_true(H[k] == H2[k]);
    frf_workspace_free(w);
    model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_single_story_matches_the_sdof_closed_form),
        cmocka_unit_test(test_absolute_accelerations_equal_one_minus_omega_squared_displacements),
        cmocka_unit_test(test_story_damping_with_base_mass_reproduces_eqs_16_to_20),
        cmocka_unit_test(test_a_negative_frequency_is_refused),
        cmocka_unit_test(test_a_model_of_modes_only_is_refused_until_its_matrices_are_built),
    };
    return cmocka_run_group_tests_name("frf", tests, NULL, NULL);
}
