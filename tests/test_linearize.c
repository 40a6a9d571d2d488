/*
 * test_linearize.c — equivalent linearization (Eqs. 4-8):
 *  - Eq. (8) reproduced by the general solver with the superstructure made
 *    rigid (Ts = 1e-6 s), white noise, mu given, to 1e-6 relative, for both
 *    reference masses as MODEL.md reads them.  The flexibility correction is
 *    second order in Ts: measured (mu = 0.1, xi_b = 0.05, G0 = 2e-3) at
 *    1.8e-6, 1.8e-8, 1.8e-10 for Ts = 1e-4, 1e-5, 1e-6 s, so Ts = 1e-6 s
 *    leaves the tolerance to the solver;
 *  - the root satisfies Eq. (7) itself, and it is plain bisection's to
 *    within a few ulps (an independent second method), in few evaluations;
 *  - Eq. (8)'s white-noise root is the start: a rigid building under white
 *    noise is solved in at most three evaluations;
 *  - MODEL.md's locking case (M 7.3, N = 3, Ts = 1.9 s, Tb = 2.5 s,
 *    xi_b = 0.04): a root for mu = 0.05, none for mu = 0.08, with the
 *    threshold in between; mu = 0 gives xi_e = 0.
 */
#include "core/covariance.h"
#include "core/linearize.h"
#include "core/model.h"
#include "core/errors.h"
#include "core/spectrum.h"
#include "testutil.h"

#include <float.h>
#include <string.h>

typedef struct {
    model *iso, *fixed;
    covariance_workspace *w;
    double var[64];
} fixture;

static fixture *fx_new(size_t N)
{
    fixture *x = calloc(1, sizeof *x);
    assert_int_equal(model_alloc(N, MODEL_BASE_ISOLATED, &x->iso), RFBI_OK);
    assert_int_equal(model_alloc(N, MODEL_BASE_FIXED, &x->fixed), RFBI_OK);
    assert_int_equal(covariance_workspace_alloc(N + 1, MODEL_NQ(N, MODEL_BASE_ISOLATED), 0, &x->w), RFBI_OK);
    return x;
}

static void fx_free(fixture *x)
{
    model_free(x->iso);
    model_free(x->fixed);
    covariance_workspace_free(x->w);
    free(x);
}

/* White noise of two-sided PSD G0 (per rad/s) and its (empty) filter. */
static void white_noise(double G0, spectrum_params *sp, spectrum_filter *f)
{
    memset(sp, 0, sizeof *sp);
    sp->kind = SPECTRUM_WHITE;
    sp->G0 = G0;
    assert_int_equal(spectrum_filter_init(sp, f), RFBI_OK);
}

/* Eq. (8) with beta = (1 + N alpha) where MODEL.md keeps it:
   sigma = (sqrt((2/pi) b^2 mu^2 g^2 + 8 xi_b w_b pi b' G0) - sqrt(2/pi) b mu g) / (4 xi_b w_b)
   with b = b' = 1 for m_ref = M_t, and b = b' = 1 + N alpha for m_ref = m_b. */
static double eq8(double beta, double mu, double xi_b, double wb, double G0)
{
    const double g = RFBI_G;
    return (sqrt(2.0 / M_PI * beta * beta * mu * mu * g * g + 8.0 * xi_b * wb * M_PI * beta * G0) -
            sqrt(2.0 / M_PI) * beta * mu * g) /
           (4.0 * xi_b * wb);
}

static void test_a_rigid_superstructure_reproduces_eq_8_for_both_reference_masses(void **state)
{
    (void)state;
    const size_t N = 5;
    fixture *x = fx_new(N);
    /* Ts = 1e-6 s, far below the domain's 1e-3 s (at 1e-3 the superstructure's
       flexibility still moves sigma_vb by 1e-5): the covariance check's
       estimate, eps times a condition of 1e7, is pessimistic there, so it is
       widened, and Eq. (8)'s closed form to 1e-6 below is this test's check */
    assert_int_equal(covariance_workspace_set_rtol(x->w, 1e-2), RFBI_OK);
    spectrum_params sp;
    spectrum_filter f;
    white_noise(2e-3, &sp, &f);
    const double mus[3] = {0.02, 0.05, 0.10};
    const double alphas[2] = {1.0, 0.5};
    for (int mref = 0; mref < 2; mref++)
        for (size_t a = 0; a < 2; a++)
            for (size_t k = 0; k < 3; k++) {
                model_params p;
                model_params_default(&p);
                p.Ts = 1e-6;
                p.Tb = 2.0;
                p.xi_b = 0.05;
                p.alpha = alphas[a];
                p.mref = mref ? MODEL_MREF_BASE : MODEL_MREF_TOTAL;
                linearize_result r;
                assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, mus[k],
                                                 NULL, x->var, NULL, &r),
                                 RFBI_OK);
                assert_false(r.locked); /* white noise never locks */
                const double beta = mref ? 1.0 + (double)N * p.alpha : 1.0;
                const double want = eq8(beta, mus[k], p.xi_b, 2.0 * M_PI / p.Tb, sp.G0);
                assert_rel(r.sigma_vb, want, 1e-6, mref ? "Eq. (8), m_ref = m_b" : "Eq. (8), m_ref = M_t");
                assert_rel(sqrt(x->var[model_output_first(x->iso, 'v') + N]), r.sigma_vb, 1e-12,
                           "var[vb] left at the root");
            }
    fx_free(x);
}

static void test_the_root_satisfies_eq_7(void **state)
{
    (void)state;
    const size_t N = 5;
    fixture *x = fx_new(N);
    spectrum_params sp;
    spectrum_filter f;
    spectrum_table1("M7.3", &sp);
    spectrum_filter_init(&sp, &f);
    model_params p;
    model_params_default(&p);
    linearize_result r;
    const double mu = 0.01;
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, mu, NULL, x->var, NULL, &r),
                     RFBI_OK);
    assert_false(r.locked);
    assert_true(r.iterations > 1 && r.iterations < 60);
    /* rebuild at the root independently and evaluate the right side of (7) */
    p.xi_e = r.xi_e;
    assert_int_equal(model_build(x->iso, &p), RFBI_OK);
    assert_int_equal(covariance_lyapunov(x->w, x->iso, &f, x->var), RFBI_OK);
    const double svb = sqrt(x->var[model_output_first(x->iso, 'v') + N]);
    const double rhs = (x->iso->M_t / x->iso->m_ref) * mu * RFBI_G /
                       (sqrt(2.0 * M_PI) * x->iso->omega_b * svb);
    /* |d xi_e| <= 1e-10 at convergence; (7)'s right side moves less than xi_e */
    assert_true(fabs(r.xi_e - rhs) <= 2e-10);
    fx_free(x);
}

/* g(x) = x sigma_vb(x) - K of (7) at x, by a model and workspace of its own */
static double g_of(fixture *y, model_params p, const spectrum_filter *f, double mu, double x)
{
    p.xi_e = x;
    assert_int_equal(model_build(y->iso, &p), RFBI_OK);
    assert_int_equal(covariance_lyapunov(y->w, y->iso, f, y->var), RFBI_OK);
    const double svb = sqrt(y->var[model_output_first(y->iso, 'v') + p.n_stories]);
    const double K = (y->iso->M_t / y->iso->m_ref) * mu * RFBI_G /
                     (sqrt(2.0 * M_PI) * y->iso->omega_b);
    return x * svb - K;
}

static void test_the_root_is_bisections_to_the_last_bits_in_few_evaluations(void **state)
{
    (void)state;
    /* an independent second method: plain bisection on g of (7), from a
       bracket of a factor 2 about the solver's root down to adjacent
       doubles (about 60 halvings); the solver's root must agree with it to
       the root's own condition (the secant stops where its correction falls
       below x's rounding, or on a proven crossing within 2 eps x + 5e-11), for
       inputs and periods whose roots span 0.9 to 140 */
    const size_t N = 5;
    fixture *x = fx_new(N), *y = fx_new(N);
    const char *inputs[4] = {"M7.3", "M6.0", "M6.7", "M7.3"};
    const double Ts[4] = {0.5, 0.1, 1.5, 0.3}, mus[4] = {0.05, 0.01, 0.03, 0.15};
    for (int i = 0; i < 4; i++) {
        spectrum_params sp;
        spectrum_filter f;
        spectrum_table1(inputs[i], &sp);
        spectrum_filter_init(&sp, &f);
        model_params p;
        model_params_default(&p);
        p.Ts = Ts[i];
        linearize_result r;
        assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, mus[i], NULL,
                                         x->var, NULL, &r),
                         RFBI_OK);
        assert_false(r.locked);
        double lo = 0.5 * r.xi_e, hi = 2.0 * r.xi_e;
        const double glo = g_of(y, p, &f, mus[i], lo), ghi = g_of(y, p, &f, mus[i], hi);
        assert_true(glo < 0.0 && ghi > 0.0);
        /* the root's condition: h = x sigma_vb carries the covariance
           solve's rounding, measured at about 60 eps h here, and moves as
           x^s, s = d ln h / d ln x (1 for light damping, towards 0 near
           locking), so any method's root is fixed only to about 60 eps / s
           relative: s from the bracket's ends, and 256 eps / s allowed */
        const double K = hi * sqrt(y->var[model_output_first(y->iso, 'v') + N]) - ghi;
        const double slope = log((ghi + K) / (glo + K)) / log(4.0);
        for (;;) {
            const double mid = 0.5 * (lo + hi);
            if (!(mid > lo && mid < hi))
                break;
            if (g_of(y, p, &f, mus[i], mid) < 0.0)
                lo = mid;
            else
                hi = mid;
        }
        assert_rel(r.xi_e, lo, 256.0 * DBL_EPSILON / slope, "the root to its condition");
        /* Brent's method from a factor-4 bracket took 11 evaluations for
           the first of these; the secant from Eq. (8)'s start takes 5 */
        if (i == 0)
            assert_true(r.iterations <= 6);
        assert_true(r.iterations <= 12);
    }
    fx_free(x);
    fx_free(y);
}

static void test_a_rigid_building_under_white_noise_starts_at_its_root(void **state)
{
    (void)state;
    /* the start is Eq. (8)'s root itself, so the solver only confirms it:
       at most three evaluations (the start, one correction of the
       superstructure's 1e-10 flexibility, and the crossing or the
       negligible correction that ends it) */
    const size_t N = 3;
    fixture *x = fx_new(N);
    spectrum_params sp;
    spectrum_filter f;
    white_noise(2e-3, &sp, &f);
    for (int mref = 0; mref < 2; mref++) {
        model_params p;
        model_params_default(&p);
        p.n_stories = N;
        p.Ts = 1e-6;
        p.alpha = 0.5;
        p.mref = mref ? MODEL_MREF_BASE : MODEL_MREF_TOTAL;
        linearize_result r;
        assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, 0.05, NULL, x->var, NULL,
                                         &r),
                         RFBI_OK);
        assert_true(r.iterations <= 3);
    }
    fx_free(x);
}

static void test_zero_friction_gives_zero_equivalent_damping(void **state)
{
    (void)state;
    fixture *x = fx_new(5);
    spectrum_params sp;
    spectrum_filter f;
    spectrum_table1("M7.3", &sp);
    spectrum_filter_init(&sp, &f);
    model_params p;
    model_params_default(&p);
    linearize_result r;
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, 0.0, NULL, x->var, NULL, &r),
                     RFBI_OK);
    assert_true(r.xi_e == 0.0 && !r.locked);
    fx_free(x);
}

static void test_the_model_md_case_has_a_root_at_0_05_and_locks_at_0_08(void **state)
{
    (void)state;
    fixture *x = fx_new(3);
    spectrum_params sp;
    spectrum_filter f;
    spectrum_table1("M7.3", &sp);
    spectrum_filter_init(&sp, &f);
    model_params p;
    model_params_default(&p);
    p.n_stories = 3;
    model_damping_set('A', 3, p.xi);
    p.Ts = 1.9;
    p.Tb = 2.5;
    p.xi_b = 0.04;
    linearize_result r;
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, 0.05, NULL, x->var, NULL, &r),
                     RFBI_OK);
    assert_false(r.locked);
    assert_true(isfinite(r.xi_e) && r.xi_e > 0.0);
    const double mu_lock = r.mu_lock;
    assert_true(mu_lock > 0.05 && mu_lock < 0.08);
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, 0.08, NULL, x->var, NULL, &r),
                     RFBI_OK);
    assert_true(r.locked);
    assert_true(isinf(r.xi_e));
    assert_rel(r.mu_lock, mu_lock, 1e-15, "the threshold does not depend on mu");
    /* just below the threshold a root still exists, with a large xi_e */
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, 0.98 * mu_lock, NULL,
                                     x->var, NULL, &r),
                     RFBI_OK);
    assert_false(r.locked);
    assert_true(r.xi_e > 1.0);
    fx_free(x);
}

static void test_the_locking_limit_is_the_large_xi_e_limit_of_xi_e_sigma_vb(void **state)
{
    (void)state;
    /* h(x) = x sigma_vb(x) -> sigma_F / (2 w_b m_ref) as x -> inf, with
       sigma_F from the fixed-base building (covariance_lock_force); the
       approach is O(1/x): measured 3.6e-2, 3.8e-3, 3.8e-4, 3.8e-5 at
       x = 1e2 .. 1e5 for this configuration, hence 1e-4 at x = 1e5. */
    fixture *x = fx_new(5);
    spectrum_params sp;
    spectrum_filter f;
    spectrum_table1("M7.3", &sp);
    spectrum_filter_init(&sp, &f);
    model_params p;
    model_params_default(&p);
    p.Ts = 0.9;
    p.alpha = 0.7;
    model_params pf = p;
    pf.base = MODEL_BASE_FIXED;
    assert_int_equal(model_build(x->fixed, &pf), RFBI_OK);
    p.xi_e = 1e5; /* far outside the domain (xi_e <= 100), where the covariance check's
                     estimate is pessimistic: the locking limit to 1e-4 below is the check */
    assert_int_equal(covariance_workspace_set_rtol(x->w, 1e-2), RFBI_OK);
    assert_int_equal(model_build(x->iso, &p), RFBI_OK);
    double vF;
    assert_int_equal(covariance_lock_force(x->w, x->fixed, x->iso->m_b, &f, &vF), RFBI_OK);
    assert_int_equal(covariance_lyapunov(x->w, x->iso, &f, x->var), RFBI_OK);
    const double h = p.xi_e * sqrt(x->var[model_output_first(x->iso, 'v') + 5]);
    assert_rel(h, sqrt(vF) / (2.0 * x->iso->omega_b * x->iso->m_ref), 1e-4, "locking limit");
    fx_free(x);
}

/* The paper's building (N = 5, Table 1's M 6.7, the defaults) and its
   locking threshold. */
static double paper_building(fixture *x, model_params *p, spectrum_params *sp, spectrum_filter *f)
{
    spectrum_table1("M6.7", sp);
    spectrum_filter_init(sp, f);
    model_params_default(p);
    linearize_result r;
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, p, sp, f, 0.05, NULL, x->var, NULL, &r),
                     RFBI_OK);
    return r.mu_lock;
}

static void test_near_locking_sigma_comes_from_the_locked_limit_expansion_continuously(void **state)
{
    (void)state;
    fixture *x = fx_new(5);
    model_params p;
    spectrum_params sp;
    spectrum_filter f;
    const double mu_lock = paper_building(x, &p, &sp, &f);
    const size_t nq = x->iso->nq, vb = model_output_first(x->iso, 'v') + 5;
    /* a friction whose root is solved directly near 2000 (below
       LINEARIZE_XI_EXPAND, where the covariance is accurate): the root
       grows as 1 / (mu_lock - mu) */
    linearize_result r, e;
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, 0.999 * mu_lock, NULL,
                                     x->var, NULL, &r), RFBI_OK);
    const double mu = mu_lock * (1.0 - 1e-3 * r.xi_e / 2000.0);
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, mu, NULL, x->var, NULL,
                                     &r), RFBI_OK);
    assert_false(r.expanded);
    assert_true(r.xi_e > 1000.0 && r.xi_e < LINEARIZE_XI_EXPAND);
    double direct[64];
    memcpy(direct, x->var, nq * sizeof *direct);
    /* the same friction by the expansion, fitted at 250 and 500 */
    linearize_opts o;
    linearize_opts_default(&o);
    o.xi_expand = 500.0;
    double half[64], lock[64];
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, mu, &o, x->var, half,
                                     &e), RFBI_OK);
    assert_true(e.expanded);
    printf("    root %.9g solved, %.9g expanded (%.2g)\n", r.xi_e, e.xi_e, e.xi_e / r.xi_e - 1.0);
    assert_rel(e.xi_e, r.xi_e, 1e-3, "the expanded root");
    assert_rel(e.sigma_vb, r.sigma_vb, 1e-3, "the expanded sigma_vb");
    /* the displacements' expansion against the solved variances, with the
       locked limit the fixed base's */
    model_params pf = p;
    pf.base = MODEL_BASE_FIXED;
    assert_int_equal(model_build(x->fixed, &pf), RFBI_OK);
    assert_int_equal(covariance_lyapunov(x->w, x->fixed, &f, lock), RFBI_OK);
    double worst = 0.0;
    for (size_t i = 0; i < 5; i++) {
        const double v = linearize_expand(x->var[i], half[i], lock[i], o.xi_expand, e.xi_e);
        worst = fmax(worst, fabs(sqrt(v / direct[i]) - 1.0));
    }
    const double vyb = linearize_expand(x->var[5], half[5], 0.0, o.xi_expand, e.xi_e);
    printf("    sigma y1..y5 expanded within %.2g, yb within %.2g\n", worst,
           fabs(sqrt(vyb / direct[5]) - 1.0));
    assert_true(worst < 1e-6);
    assert_rel(sqrt(vyb), sqrt(direct[5]), 1e-3, "sigma_yb expanded");
    /* as mu -> mu_lock the root leaves for infinity and the displacements
       reach the fixed base's */
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, mu_lock * (1.0 - 1e-10),
                                     NULL, x->var, half, &e), RFBI_OK);
    assert_true(e.expanded && e.xi_e > 1e9 && isfinite(e.xi_e));
    for (size_t i = 0; i < 5; i++)
        assert_rel(sqrt(linearize_expand(x->var[i], half[i], lock[i], LINEARIZE_XI_EXPAND, e.xi_e)),
                   sqrt(lock[i]), 1e-8, "the locked limit");
    (void)vb;
    fx_free(x);
}

static void test_tiny_friction_is_continuous_with_the_frictionless_case(void **state)
{
    (void)state;
    fixture *x = fx_new(5);
    model_params p;
    spectrum_params sp;
    spectrum_filter f;
    paper_building(x, &p, &sp, &f);
    linearize_result r0, r;
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, 0.0, NULL, x->var, NULL,
                                     &r0), RFBI_OK);
    /* mu = 1e-300 failed with "no convergence" (issue #27): the solve now
       starts at K / sigma_vb(0) and stops there, within a few evaluations */
    const double mus[] = {1e-300, 1e-100, 1e-20};
    for (size_t k = 0; k < 3; k++) {
        assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, mus[k], NULL, x->var,
                                         NULL, &r), RFBI_OK);
        assert_true(r.xi_e > 0.0 && isfinite(r.xi_e));
        assert_true(r.iterations <= 3);
        assert_rel(r.sigma_vb, r0.sigma_vb, 64 * DBL_EPSILON, "sigma_vb, frictionless");
    }
    fx_free(x);
}

static void test_bad_arguments_are_refused(void **state)
{
    (void)state;
    fixture *x = fx_new(2);
    spectrum_params sp;
    spectrum_filter f;
    spectrum_table1("M7.3", &sp);
    spectrum_filter_init(&sp, &f);
    model_params p;
    model_params_default(&p); /* N = 5: does not match the models */
    linearize_result r;
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, 0.05, NULL, x->var, NULL, &r),
                     RFBI_EINVAL);
    p.n_stories = 2;
    assert_int_equal(linearize_solve(x->iso, x->fixed, x->w, &p, &sp, &f, -0.05, NULL, x->var, NULL, &r),
                     RFBI_EINVAL);
    fx_free(x);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_rigid_superstructure_reproduces_eq_8_for_both_reference_masses),
        cmocka_unit_test(test_the_root_satisfies_eq_7),
        cmocka_unit_test(test_the_root_is_bisections_to_the_last_bits_in_few_evaluations),
        cmocka_unit_test(test_a_rigid_building_under_white_noise_starts_at_its_root),
        cmocka_unit_test(test_zero_friction_gives_zero_equivalent_damping),
        cmocka_unit_test(test_the_model_md_case_has_a_root_at_0_05_and_locks_at_0_08),
        cmocka_unit_test(test_the_locking_limit_is_the_large_xi_e_limit_of_xi_e_sigma_vb),
        cmocka_unit_test(test_near_locking_sigma_comes_from_the_locked_limit_expansion_continuously),
        cmocka_unit_test(test_tiny_friction_is_continuous_with_the_frictionless_case),
        cmocka_unit_test(test_bad_arguments_are_refused),
    };
    return cmocka_run_group_tests_name("linearize", tests, NULL, NULL);
}
