/*
 * test_mcstats.c — the design statistics of a Monte Carlo ensemble:
 *  - Student's t quantile against tables (A&S Table 26.10; R's qt): the
 *    Cornish-Fisher expansion to 1/dof^4, 2e-5 relative allowed from 9
 *    degrees of freedom, 1e-12 in the normal limit;
 *  - the order-statistic ranks of a fractile's interval against the
 *    binomial tables (the median of 20: ranks 6 and 15, coverage 95.86 %);
 *  - the fractile of known values is the order statistic ceil(n p);
 *  - the 95 % interval of the 84 % fractile of an exponential distribution
 *    holds the true fractile -ln(0.16) in the share of 2000 seeded
 *    ensembles of 50 that the ranks' own exact coverage predicts, within
 *    four binomial standard deviations (0.45 % of 2000 each);
 *  - a reduction of exactly proportional pairs is the proportion, with an
 *    interval of zero width, for the mean, the RMS and a fractile;
 *  - the paired bootstrap's 95 % interval of a mean reduction holds the
 *    true reduction 0.4 in 90 % to 99 % of 400 seeded ensembles (the
 *    percentile bootstrap is approximate at n = 40: its coverage is checked
 *    loosely, its width tightly: a paired interval is narrower than the
 *    unpaired spread);
 *  - Welch: the integral of the estimate is the windowed mean square of
 *    the segments exactly for a sinusoid on a bin, with the peak in that
 *    bin, and for white noise the integral is its variance within the
 *    estimator's own spread.
 */
#include "nonlinear/mcstats.h"
#include "nonlinear/sample.h"
#include "core/errors.h"
#include "testutil.h"

#include <float.h>

static double uniform(uint64_t *s)
{
    return ((double)(sample_splitmix64(s) >> 11) + 0.5) * 0x1.0p-53; /* (0, 1) */
}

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
        assert_int_equal(mcstats_t_quantile(ref[i].conf, ref[i].dof, &t), RFBI_OK);
        char what[64];
        snprintf(what, sizeof what, "t(%g, %g)", ref[i].conf, ref[i].dof);
        assert_rel(t, ref[i].t, 2e-5, what);
    }
    double z;
    assert_int_equal(mcstats_t_quantile(0.95, 1e15, &z), RFBI_OK);
    assert_rel(z, 1.959963984540054, 1e-12, "the normal quantile");
    assert_int_equal(mcstats_t_quantile(1.0, 10, &z), RFBI_EINVAL);
    assert_int_equal(mcstats_t_quantile(0.95, 0.5, &z), RFBI_EINVAL);
}

/* P(l <= B <= u - 1), B ~ Binomial(n, p), summed directly */
static double coverage_of(size_t n, double p, size_t l, size_t u)
{
    double c = 0.0;
    for (size_t j = l; j + 1 <= u && j <= n; j++)
        c += exp(lgamma((double)n + 1) - lgamma((double)j + 1) - lgamma((double)(n - j) + 1) +
                 (double)j * log(p) + (double)(n - j) * log1p(-p));
    return c;
}

static void test_the_fractile_ranks_follow_the_binomial_tables(void **state)
{
    (void)state;
    size_t l, u;
    /* the median of 20 at 95 %: X(6) .. X(15) (e.g. Conover, Practical
       Nonparametric Statistics, Table A3), coverage 0.9586 */
    assert_int_equal(mcstats_fractile_ranks(20, 0.5, 0.95, &l, &u), RFBI_OK);
    assert_int_equal(l, 6);
    assert_int_equal(u, 15);
    assert_rel(coverage_of(20, 0.5, l, u), 0.958610535, 1e-8, "coverage of X(6)..X(15)");
    /* every tail at most 2.5 %, and one rank further each way would break it */
    for (size_t n = 10; n <= 400; n += 13)
        for (double p = 0.5; p < 0.95; p += 0.17) {
            assert_int_equal(mcstats_fractile_ranks(n, p, 0.95, &l, &u), RFBI_OK);
            const double below = 1.0 - coverage_of(n, p, l, n + 1); /* P(B < l) */
            const double above = 1.0 - coverage_of(n, p, 0, u);     /* P(B >= u) */
            assert_true(below <= 0.025 + 1e-12 && above <= 0.025 + 1e-12);
            assert_true(1.0 - coverage_of(n, p, l + 1, n + 1) > 0.025 - 1e-12 || l == n);
            assert_true(u == 1 || 1.0 - coverage_of(n, p, 0, u - 1) > 0.025 - 1e-12);
        }
    /* ten values cannot bound a 90 % fractile from above */
    assert_int_equal(mcstats_fractile_ranks(10, 0.9, 0.95, &l, &u), RFBI_OK);
    assert_int_equal(u, 11);
    assert_int_equal(mcstats_fractile_ranks(0, 0.5, 0.95, &l, &u), RFBI_EINVAL);
    assert_int_equal(mcstats_fractile_ranks(10, 1.0, 0.95, &l, &u), RFBI_EINVAL);
}

static void test_the_fractile_is_the_order_statistic_ceil_n_p(void **state)
{
    (void)state;
    /* 200 values 1..200 in a scrambled order, every other one used (stride 2) */
    double x[400], work[200];
    for (size_t i = 0; i < 200; i++) {
        x[2 * i] = (double)((i * 37) % 200 + 1);
        x[2 * i + 1] = -1.0;
    }
    mcstats_ci c;
    assert_int_equal(mcstats_fractile(200, x, 2, 0.84, 0.95, work, &c), RFBI_OK);
    assert_true(c.v == 168.0); /* 200 x 0.84 = 168 exactly, not 169 */
    size_t l, u;
    mcstats_fractile_ranks(200, 0.84, 0.95, &l, &u);
    assert_true(c.lo == (double)l && c.hi == (double)u);
    assert_int_equal(mcstats_fractile(200, x, 2, 0.5, 0.95, work, &c), RFBI_OK);
    assert_true(c.v == 100.0);
    assert_int_equal(mcstats_fractile(10, x, 2, 0.9, 0.95, work, &c), RFBI_OK);
    assert_true(isnan(c.hi) && !isnan(c.lo));
}

static void test_the_fractile_interval_covers_as_its_ranks_promise(void **state)
{
    (void)state;
    enum { REPS = 2000, N = 50 };
    const double p = 0.84, truth = -log(1.0 - p); /* Exp(1) */
    uint64_t s = 20261221;
    double x[N], work[N];
    size_t held = 0;
    for (size_t r = 0; r < REPS; r++) {
        for (size_t i = 0; i < N; i++)
            x[i] = -log(uniform(&s));
        mcstats_ci c;
        assert_int_equal(mcstats_fractile(N, x, 1, p, 0.95, work, &c), RFBI_OK);
        held += c.lo <= truth && truth <= c.hi;
    }
    size_t l, u;
    mcstats_fractile_ranks(N, p, 0.95, &l, &u);
    const double want = coverage_of(N, p, l, u), sd = sqrt(want * (1.0 - want) / REPS);
    print_message("held %zu of %d; the ranks promise %.4f (sd %.4f)\n", held, REPS, want, sd);
    assert_true(want >= 0.95);
    assert_true(fabs((double)held / REPS - want) <= 4.0 * sd);
}

static void test_a_proportional_pair_reduces_by_the_proportion_exactly(void **state)
{
    (void)state;
    enum { N = 30 };
    double a[N], b[N], work[3 * N + 200];
    uint64_t s = 5;
    for (size_t i = 0; i < N; i++) {
        b[i] = 1.0 + uniform(&s);
        a[i] = 0.25 * b[i]; /* exact: a power of two */
    }
    /* the RMS compares mean squares: a sixteenth of each gives a quarter */
    const mcstats_by by[] = {MCSTATS_BY_MEAN, MCSTATS_BY_RMS, MCSTATS_BY_FRACTILE};
    for (size_t k = 0; k < 3; k++) {
        mcstats_ci c;
        double aa[N];
        for (size_t i = 0; i < N; i++)
            aa[i] = (by[k] == MCSTATS_BY_RMS ? 0.0625 : 0.25) * b[i];
        assert_int_equal(mcstats_reduction(N, aa, 1, b, 1, by[k], 0.84, 0.95, 1, 200, work, &c),
                         RFBI_OK);
        assert_rel(c.v, 0.75, 1e-15, "the reduction");
        assert_rel(c.lo, 0.75, 1e-15, "its lower end");
        assert_rel(c.hi, 0.75, 1e-15, "its upper end");
    }
    mcstats_ci c;
    double zero[N] = {0};
    assert_int_equal(mcstats_reduction(N, a, 1, zero, 1, MCSTATS_BY_MEAN, 0, 0.95, 1, 200, work,
                                       &c),
                     RFBI_EINVAL);
}

static void test_the_paired_bootstrap_covers_a_mean_reduction(void **state)
{
    (void)state;
    enum { REPS = 400, N = 40, B = 1000 };
    uint64_t s = 99;
    double a[N], b[N], work[3 * N + B];
    size_t held = 0;
    double width = 0.0;
    for (size_t r = 0; r < REPS; r++) {
        for (size_t i = 0; i < N; i++) {
            b[i] = -log(uniform(&s));                 /* Exp(1): mean 1 */
            a[i] = b[i] * (0.4 + 0.4 * uniform(&s)); /* mean 0.6: reduction 0.4 */
        }
        mcstats_ci c;
        assert_int_equal(mcstats_reduction(N, a, 1, b, 1, MCSTATS_BY_MEAN, 0, 0.95, r + 1, B,
                                           work, &c),
                         RFBI_OK);
        held += c.lo <= 0.4 && 0.4 <= c.hi;
        width += (c.hi - c.lo) / REPS;
    }
    print_message("held %zu of %d; mean width %.4f\n", held, REPS, width);
    assert_true(held >= 360 && held <= 396);
    /* unpaired, 1 - mean(a) / mean(b) would spread by about 2 x 1.96 x 0.2 */
    assert_true(width < 0.2);
}

static void test_welch_integrates_to_the_mean_square(void **state)
{
    (void)state;
    enum { L = 256, SEG = 9, NP = L + (SEG - 1) * L / 2 };
    const double dt = 0.01, f0 = 32.0 / (L * dt), amp = 3.0;
    mcstats_welch *w;
    assert_int_equal(mcstats_welch_alloc(L, 2, dt, &w), RFBI_OK);
    assert_int_equal(mcstats_welch_bins(w), L / 2 + 1);
    assert_rel(mcstats_welch_df(w), 1.0 / (L * dt), 1e-15, "df");
    uint64_t s = 17;
    double var = 0.0;
    for (size_t i = 0; i < NP; i++) {
        /* a sinusoid on bin 32, and white noise of variance 1/12 */
        const double v[2] = {amp * sin(2.0 * M_PI * f0 * (double)i * dt), uniform(&s) - 0.5};
        mcstats_welch_push(w, v);
    }
    var = 1.0 / 12.0;
    assert_int_equal(mcstats_welch_segments(w), SEG);
    double S[2 * (L / 2 + 1)];
    assert_int_equal(mcstats_welch_result(w, S), RFBI_OK);
    double sum[2] = {0, 0};
    size_t top = 0;
    for (size_t k = 0; k < 2; k++)
        for (size_t j = 0; j <= L / 2; j++)
            sum[k] += S[k * (L / 2 + 1) + j] * mcstats_welch_df(w);
    for (size_t j = 0; j <= L / 2; j++)
        if (S[j] > S[top])
            top = j;
    assert_int_equal(top, 32);
    /* a Hann-windowed sinusoid on a bin: Parseval is exact, A^2 / 2 */
    assert_rel(sum[0], amp * amp / 2.0, 1e-12, "the sinusoid's mean square");
    /* white noise: each segment's windowed mean square has a spread of about
       sqrt(2 / (L x 0.375)) ~ 15 % over 9 half-overlapping segments: 8 % */
    assert_rel(sum[1], var, 0.08, "white noise's variance");
    mcstats_welch_reset(w);
    assert_int_equal(mcstats_welch_result(w, S), RFBI_EINVAL);
    mcstats_welch_free(w);
    assert_int_equal(mcstats_welch_alloc(100, 1, dt, &w), RFBI_EINVAL);
    mcstats_welch_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_t_quantile_matches_the_tables),
        cmocka_unit_test(test_the_fractile_ranks_follow_the_binomial_tables),
        cmocka_unit_test(test_the_fractile_is_the_order_statistic_ceil_n_p),
        cmocka_unit_test(test_the_fractile_interval_covers_as_its_ranks_promise),
        cmocka_unit_test(test_a_proportional_pair_reduces_by_the_proportion_exactly),
        cmocka_unit_test(test_the_paired_bootstrap_covers_a_mean_reduction),
        cmocka_unit_test(test_welch_integrates_to_the_mean_square),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
