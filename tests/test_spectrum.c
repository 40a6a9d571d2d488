/*
 * test_spectrum.c — the ground-motion input: Table 1 as printed and
 * converted; the M 7.3 RMS ground acceleration 0.5604 m/s^2 (MODEL.md's
 * sanity figure, given to 4 digits); the 6-state shaping filter reproducing
 * Eq. (27) at sampled frequencies; white noise conventions.
 */
#include "core/spectrum.h"
#include "core/errors.h"
#include "testutil.h"

#include <complex.h>
#include <float.h>

/* |c' (i w - A)^-1 b|^2 by Gaussian elimination in complex arithmetic: an
   independent evaluation of the filter's frequency response. */
static double filter_gain2(const spectrum_filter *f, double w)
{
    enum { n = SPECTRUM_NF };
    double complex M[n][n + 1];
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++)
            M[i][j] = (i == j ? I * w : 0.0) - f->A[i + j * n];
        M[i][n] = f->bf[i];
    }
    for (size_t k = 0; k < n; k++) {
        size_t p = k;
        for (size_t i = k + 1; i < n; i++)
            if (cabs(M[i][k]) > cabs(M[p][k]))
                p = i;
        for (size_t j = 0; j <= n; j++) {
            double complex t = M[k][j];
            M[k][j] = M[p][j];
            M[p][j] = t;
        }
        for (size_t i = k + 1; i < n; i++) {
            double complex l = M[i][k] / M[k][k];
            for (size_t j = k; j <= n; j++)
                M[i][j] -= l * M[k][j];
        }
    }
    double complex x[n];
    for (size_t i = n; i-- > 0;) {
        double complex s = M[i][n];
        for (size_t j = i + 1; j < n; j++)
            s -= M[i][j] * x[j];
        x[i] = s / M[i][i];
    }
    double complex y = 0.0;
    for (size_t i = 0; i < n; i++)
        y += f->cf[i] * x[i];
    return creal(y * conj(y));
}

static void test_table_1_is_read_in_SI_units(void **state)
{
    (void)state;
    spectrum_params p;
    assert_int_equal(spectrum_table1("M6.0", &p), RFBI_OK);
    assert_rel(p.S0, 134.88e-4, 4 * DBL_EPSILON, "S0 of M6.0 in m^2/s^3");
    assert_true(p.fm == 10.22 && p.xi_m == 1.42 && p.xi_g == 0.75);
    assert_int_equal(spectrum_table1("M9.9", &p), RFBI_EINVAL);
}

static void test_the_M73_rms_ground_acceleration_is_0_5604(void **state)
{
    (void)state;
    spectrum_params p;
    spectrum_filter f;
    spectrum_table1("M7.3", &p);
    assert_int_equal(spectrum_filter_init(&p, &f), RFBI_OK);
    /* MODEL.md prints 0.5604: agreement to the printed half-unit 5e-5 */
    assert_true(fabs(sqrt(f.var_g) - 0.5604) <= 0.5e-4);
}

static void test_the_shaping_filter_reproduces_eq_27(void **state)
{
    (void)state;
    const char *names[] = {"M7.3", "M6.7", "M6.0"};
    const double fs[] = {0.01, 0.17, 0.5, 1.0, 3.56, 4.03, 7.0, 10.22, 25.0, 100.0};
    for (size_t m = 0; m < 3; m++) {
        spectrum_params p;
        spectrum_filter f;
        spectrum_table1(names[m], &p);
        assert_int_equal(spectrum_filter_init(&p, &f), RFBI_OK);
        for (size_t i = 0; i < sizeof fs / sizeof fs[0]; i++) {
            const double phi = spectrum_phi(&p, fs[i]);
            const double g2 = 2.0 * f.q * filter_gain2(&f, 2.0 * M_PI * fs[i]);
            /* both are rational-function evaluations; elimination on a
               6x6 system loses at most a few hundred eps */
            assert_rel(g2, phi, 1e-12, names[m]);
        }
    }
}

static void test_an_overdamped_kanai_tajimi_ratio_is_legal(void **state)
{
    (void)state;
    spectrum_params p;
    spectrum_filter f;
    spectrum_table1("M7.3", &p);
    assert_true(p.xi_g > 1.0);
    assert_int_equal(spectrum_check(&p), RFBI_OK);
    assert_int_equal(spectrum_filter_init(&p, &f), RFBI_OK);
    p.fc = 0.0;
    assert_int_equal(spectrum_check(&p), RFBI_EINVAL);
}

static void test_white_noise_of_G0_is_4_pi_G0_one_sided_per_Hz(void **state)
{
    (void)state;
    spectrum_params p = {0};
    spectrum_filter f;
    p.kind = SPECTRUM_WHITE;
    p.G0 = 0.02;
    assert_int_equal(spectrum_filter_init(&p, &f), RFBI_OK);
    assert_int_equal((int)f.nf, 0);
    assert_rel(spectrum_phi(&p, 3.0), 4.0 * M_PI * 0.02, 4 * DBL_EPSILON, "Phi_g");
    assert_rel(f.q, 2.0 * M_PI * 0.02, 4 * DBL_EPSILON, "intensity");
    assert_true(isinf(f.var_g));
    p.G0 = -1.0;
    assert_int_equal(spectrum_filter_init(&p, &f), RFBI_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_1_is_read_in_SI_units),
        cmocka_unit_test(test_the_M73_rms_ground_acceleration_is_0_5604),
        cmocka_unit_test(test_the_shaping_filter_reproduces_eq_27),
        cmocka_unit_test(test_an_overdamped_kanai_tajimi_ratio_is_legal),
        cmocka_unit_test(test_white_noise_of_G0_is_4_pi_G0_one_sided_per_Hz),
    };
    return cmocka_run_group_tests_name("spectrum", tests, NULL, NULL);
}
