/*
 * test_engine.c — one configuration end to end: the engine's sigma equals
 * the modules called by hand; with mu given it equals the linearization's
 * root; a locked isolator maps to the fixed-base building with the base
 * moving with the ground; PSD rows integrate (trapezoidal rule on a fine
 * grid, an independent third route) to the variances; workspaces survive a
 * change of N; the combined outputs (the shears V, Vb and the roof-to-ground
 * displacement yt) equal the forces that carry them (closed forms); at the
 * extreme corners and over the documented domain the two exact routes give
 * one answer or an error, never two answers (covariance_checked).
 */
#include "input/config.h"
#include "core/engine.h"
#include "core/covariance.h"
#include "core/frf.h"
#include "core/model.h"
#include "core/spectrum.h"
#include "core/problem.h"

#include <stdint.h>

#include <complex.h>
#include "core/errors.h"
#include "testutil.h"
#include "testengine.h"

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
    full_result *lk = malloc(sizeof *lk), *fx = malloc(sizeof *fx);
    const char *lock[] = {"N", "3", "xi", "A", "Ts", "1.9", "Tb", "2.5", "xi_b", "0.04", "mu", "0.08", NULL};
    assert_int_equal(full_sigma(e, cfg(lock), lk), RFBI_OK);
    assert_true(lk->locked && lk->nq == 18);
    const char *fixed[] = {"N", "3", "xi", "A", "Ts", "1.9", "base", "fixed", NULL};
    assert_int_equal(full_sigma(e, cfg(fixed), fx), RFBI_OK);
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
    full_result *r = malloc(sizeof *r);
    const char *kv[] = {"Ts", "0.8", "xi_b", "0.15", "xi_e", "0.05", NULL};
    config *c = cfg(kv);
    assert_int_equal(full_sigma(e, c, r), RFBI_OK);
    double sig[26];
    memcpy(sig, r->sigma, sizeof sig);
    assert_int_equal(full_psd_prepare(e, c, r), RFBI_OK);
    /* trapezoid on 0..50 Hz, h = 2e-4 Hz: every resonance here has damping
       >= 0.05 at >= 0.5 Hz, so a half-power width >= 0.05 Hz spans >= 250
       steps (trapezoid error ~ (h / width)^2 < 1e-6); beyond 50 Hz Phi_g
       falls as f^-6 and the neglected tail is far below the tolerance */
    const double h = 2e-4, fmax = 50.0;
    double acc[26] = {0}, row[27];
    const size_t steps = (size_t)(fmax / h + 0.5);
    for (size_t i = 0; i <= steps; i++) {
        assert_int_equal(engine_psd_row(e, (double)i * h, row), RFBI_OK);
        const double w = (i == 0 || i == steps) ? 0.5 * h : h;
        for (size_t k = 0; k < 26; k++)
            acc[k] += w * row[1 + k];
    }
    for (size_t k = 0; k < 26; k++)
        assert_rel(sqrt(acc[k]), sig[k], 1e-5, "sigma from the integrated PSD");
    free(r);
    engine_free(e);
}

static void test_mu_given_reports_the_solved_xi_e_and_its_iterations(void **state)
{
    (void)state;
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    full_result *r = malloc(sizeof *r), *r2 = malloc(sizeof *r2);
    const char *kv[] = {"mu", "0.02", NULL};
    assert_int_equal(full_sigma(e, cfg(kv), r), RFBI_OK);
    assert_true(r->have_mu && !r->locked && r->iterations > 0 && r->xi_e > 0.0);
    /* the same configuration with that xi_e given gives the same sigmas */
    char xe[64];
    snprintf(xe, sizeof xe, "%.17g", r->xi_e);
    const char *kv2[] = {"xi_e", xe, NULL};
    assert_int_equal(full_sigma(e, cfg(kv2), r2), RFBI_OK);
    for (size_t k = 0; k < r->nq; k++)
        assert_rel(r2->sigma[k], r->sigma[k], 1e-12, "sigma at the root");
    free(r);
    free(r2);
    engine_free(e);
}

static void test_an_engine_serves_configurations_of_different_N(void **state)
{
    (void)state;
    /* one engine through N = 5, 12, 1, 5 (its workspaces resized each time)
       gives exactly what a fresh engine gives for each */
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    full_result *r = malloc(sizeof *r), *f = malloc(sizeof *f);
    const char *Ns[] = {"5", "12", "1", "5"};
    size_t want[] = {26, 54, 10, 26};
    for (size_t i = 0; i < 4; i++) {
        const char *kv[] = {"N", Ns[i], "xi", "0.05", NULL};
        assert_int_equal(full_sigma(e, cfg(kv), r), RFBI_OK);
        assert_int_equal(r->nq, want[i]);
        engine *fresh;
        assert_int_equal(engine_alloc(&fresh), RFBI_OK);
        assert_int_equal(full_sigma(fresh, cfg(kv), f), RFBI_OK);
        engine_free(fresh);
        assert_memory_equal(r->sigma, f->sigma, r->nq * sizeof(double));
    }
    free(r);
    free(f);
    engine_free(e);
    engine_free(NULL);
}

static void test_the_engine_s_sigma_equals_the_modules_called_by_hand(void **state)
{
    (void)state;
    /* model_build, spectrum_filter_init and covariance_lyapunov by hand, for
       an isolated and a fixed base: the same numbers, bit for bit */
    const char *iso[] = {"Ts", "0.6", "xi_b", "0.07", "xi_e", "0.09", "input", "M6.7", NULL};
    const char *fix[] = {"Ts", "0.6", "base", "fixed", "damping", "story", NULL};
    const char *const *cases[] = {iso, fix};
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    full_result *r = malloc(sizeof *r);
    for (size_t c = 0; c < 2; c++) {
        const config *cf = cfg(cases[c]);
        assert_int_equal(full_sigma(e, cf, r), RFBI_OK);
        const model_params *mp = &cf->prob.model;
        model *m;
        assert_int_equal(model_alloc(mp->n_stories, mp->base, &m), RFBI_OK);
        assert_int_equal(model_build(m, mp), RFBI_OK);
        spectrum_filter flt;
        assert_int_equal(spectrum_filter_init(&cf->prob.spectrum, &flt), RFBI_OK);
        covariance_workspace *w;
        assert_int_equal(covariance_workspace_alloc(mp->n_stories + 1,
                                                    model_nq(mp->n_stories, MODEL_BASE_ISOLATED),
                                                    0, &w),
                         RFBI_OK);
        double *var = malloc(m->nq * sizeof *var);
        assert_int_equal(covariance_lyapunov(w, m, &flt, var), RFBI_OK);
        assert_int_equal(r->nq, m->nq);
        for (size_t k = 0; k < m->nq; k++)
            assert_true(r->sigma[k] == sqrt(var[k]));
        free(var);
        covariance_workspace_free(w);
        model_free(m);
    }
    free(r);
    engine_free(e);
}

/* The keys of a configuration and the values a sweep takes: every input key
   of the engine, the spectrum's included. */
typedef struct {
    const char *key;
    const char *base[8];   /* the keys the sweep needs (NULL-ended) */
    const char *values[3];
    int changes;           /* 1: every value gives other sigmas */
} key_sweep;

static void test_a_reused_engine_gives_what_a_fresh_engine_gives_for_every_input_key(void **state)
{
    (void)state;
    /* One engine runs every sweep of every key in turn, so any cached input
       (the filter, the workspaces, a linearization's start) that outlived
       its configuration would show as a difference from a fresh engine; and
       each sweep must change the outputs, or the key never reached them. */
    static const key_sweep sweeps[] = {
        {"N", {NULL}, {"3", "5", "4"}, 1},
        {"Ts", {NULL}, {"0.3", "0.6", "1.2"}, 1},
        {"Tb", {NULL}, {"1.5", "2.5", "3"}, 1},
        {"xi", {NULL}, {"A", "B", "0.04"}, 1},
        {"xi_b", {NULL}, {"0.05", "0.1", "0.2"}, 1},
        {"xi_e", {NULL}, {"0.02", "0.1", "0.3"}, 1},
        {"mu", {NULL}, {"0.01", "0.03", "0.06"}, 1},
        {"alpha", {NULL}, {"0.5", "1", "2"}, 1},
        {"damping", {NULL}, {"modal", "story", "modal"}, 0},
        {"mref", {"mu", "0.03", NULL}, {"total", "base", "total"}, 0},
        {"base", {NULL}, {"isolated", "fixed", "isolated"}, 0},
        {"input", {NULL}, {"M7.3", "M6.7", "M6.0"}, 1},
        {"G0", {"input", "white", NULL}, {"0.01", "0.02", "0.05"}, 1},
        {"S0", {"input", "cp", NULL}, {"500", "800", "1200"}, 1},
        {"fc", {"input", "cp", NULL}, {"0.1", "0.2", "0.4"}, 1},
        {"xi_c", {"input", "cp", NULL}, {"0.4", "0.6", "0.9"}, 1},
        {"fg", {"input", "cp", NULL}, {"1.5", "3", "5"}, 1},
        {"xi_g", {"input", "cp", NULL}, {"0.3", "0.6", "1.2"}, 1},
        {"fm", {"input", "cp", NULL}, {"1", "2", "4"}, 1},
        {"xi_m", {"input", "cp", NULL}, {"0.3", "0.5", "0.8"}, 1},
        {"method", {NULL}, {"lyapunov", "quadrature", "lyapunov"}, 0},
    };
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    full_result *r = malloc(sizeof *r), *f = malloc(sizeof *f), *prev = malloc(sizeof *prev);
    for (size_t s = 0; s < sizeof sweeps / sizeof sweeps[0]; s++)
        for (size_t v = 0; v < 3; v++) {
            const char *kv[16];
            size_t n = 0;
            for (size_t b = 0; sweeps[s].base[b]; b++)
                kv[n++] = sweeps[s].base[b];
            kv[n++] = sweeps[s].key;
            kv[n++] = sweeps[s].values[v];
            kv[n] = NULL;
            assert_int_equal(full_sigma(e, cfg(kv), r), RFBI_OK);
            engine *fresh;
            assert_int_equal(engine_alloc(&fresh), RFBI_OK);
            assert_int_equal(full_sigma(fresh, cfg(kv), f), RFBI_OK);
            engine_free(fresh);
            if (r->nq != f->nq || memcmp(r->sigma, f->sigma, r->nq * sizeof(double)) != 0)
                fail_msg("%s=%s: the reused engine differs from a fresh one", sweeps[s].key,
                         sweeps[s].values[v]);
            if (v > 0 && sweeps[s].changes && r->nq == prev->nq &&
                memcmp(r->sigma, prev->sigma, r->nq * sizeof(double)) == 0)
                fail_msg("%s=%s gives the sigmas of %s=%s: the key does not reach the outputs",
                         sweeps[s].key, sweeps[s].values[v], sweeps[s].key,
                         sweeps[s].values[v - 1]);
            *prev = *r;
        }
    free(r);
    free(f);
    free(prev);
    engine_free(e);
}

/* sigma of output name in r (N stories, base), by its label. */
static double out_sigma(const full_result *r, size_t N, model_base b, const char *name)
{
    for (size_t k = 0; k < r->nq; k++) {
        char nm[16];
        model_output_label(N, b, k, nm, sizeof nm, NULL);
        if (strcmp(nm, name) == 0)
            return r->sigma[k];
    }
    fail_msg("no output %s", name);
    return NAN;
}

static void test_the_shears_equal_the_forces_that_carry_them_by_both_routes(void **state)
{
    (void)state;
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    full_result *r = malloc(sizeof *r);
    for (int route = 0; route < 2; route++) {
        const char *method = route ? "quadrature" : "lyapunov";
        /* the isolator's shear is -(k_b y_b + (c_b + c_e) y_b'), and y_b, y_b'
           are uncorrelated in a stationary response */
        const char *iso[] = {"Ts", "0.7", "xi_b", "0.08", "xi_e", "0.12", "alpha", "0.8",
                             "method", method, NULL};
        assert_int_equal(full_sigma(e, cfg(iso), r), RFBI_OK);
        const double Mt = 1.0 / 0.8 + 5.0, wb = 2.0 * M_PI / 2.0;
        const double kb = Mt * wb * wb, cb = 2.0 * (0.08 + 0.12) * wb * Mt;
        const double yb = out_sigma(r, 5, MODEL_BASE_ISOLATED, "yb");
        const double vb = out_sigma(r, 5, MODEL_BASE_ISOLATED, "vb");
        assert_rel(out_sigma(r, 5, MODEL_BASE_ISOLATED, "Vb"), sqrt(kb * kb * yb * yb + cb * cb * vb * vb),
                   1e-9, "sigma of the isolator shear");
        /* a fixed base with story dashpots: the base shear is the first
           story's force k y_1 + c_1 y_1' */
        const char *fix[] = {"Ts", "0.6", "base", "fixed", "damping", "story", "xi", "0.05",
                             "method", method, NULL};
        assert_int_equal(full_sigma(e, cfg(fix), r), RFBI_OK);
        /* k from Eq. (1): the fixed period of unit-stiffness K0 scaled to Ts */
        model *m;
        assert_int_equal(model_alloc(5, MODEL_BASE_FIXED, &m), RFBI_OK);
        assert_int_equal(model_build(m, &cfg(fix)->prob.model), RFBI_OK);
        const double k = m->k, c1 = 2.0 * 0.05 * sqrt(k * m->m);
        model_free(m);
        const double y1 = out_sigma(r, 5, MODEL_BASE_FIXED, "y1");
        const double v1 = out_sigma(r, 5, MODEL_BASE_FIXED, "v1");
        assert_rel(out_sigma(r, 5, MODEL_BASE_FIXED, "V"), sqrt(k * k * y1 * y1 + c1 * c1 * v1 * v1),
                   1e-9, "sigma of the base shear");
        /* on a fixed base the roof moves relative to the ground as y_N */
        assert_true(out_sigma(r, 5, MODEL_BASE_FIXED, "yt") == out_sigma(r, 5, MODEL_BASE_FIXED, "y5"));
    }
    free(r);
    engine_free(e);
}

static void test_the_roof_to_ground_sigma_is_the_cross_spectral_integral_not_a_sum_of_sigmas(void **state)
{
    (void)state;
    /* sigma of y_b + y_5 from |H_yb + H_y5|^2 Phi_g integrated by the
       trapezoid rule (as the PSD test above; every resonance >= 0.05 damped
       at >= 0.4 Hz), against the engine's yt */
    const char *kv[] = {"Ts", "0.9", "xi_b", "0.12", "xi_e", "0.06", NULL};
    config *c = cfg(kv);
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    full_result *r = malloc(sizeof *r);
    assert_int_equal(full_sigma(e, c, r), RFBI_OK);
    model *m;
    frf_workspace *w;
    assert_int_equal(model_alloc(5, MODEL_BASE_ISOLATED, &m), RFBI_OK);
    assert_int_equal(model_build(m, &c->prob.model), RFBI_OK);
    assert_int_equal(frf_workspace_alloc(m->n, m->nq, &w), RFBI_OK);
    double complex *H = malloc(m->nq * sizeof *H);
    const double h = 2e-4, fmax = 50.0;
    const size_t steps = (size_t)(fmax / h + 0.5);
    double acc = 0.0;
    for (size_t i = 0; i <= steps; i++) {
        const double f = (double)i * h;
        assert_int_equal(frf_eval(w, m, 2.0 * M_PI * f, H, NULL), RFBI_OK);
        const double complex s = H[5] + H[4]; /* yb (output N) + y5 (output N - 1) */
        const double wt = (i == 0 || i == steps) ? 0.5 * h : h;
        acc += wt * (creal(s) * creal(s) + cimag(s) * cimag(s)) * spectrum_phi(&c->prob.spectrum, f);
    }
    const double yt = out_sigma(r, 5, MODEL_BASE_ISOLATED, "yt");
    assert_rel(yt, sqrt(acc), 1e-5, "sigma of y_b + y_5");
    /* and it is not the sum of the two sigmas */
    const double sum = out_sigma(r, 5, MODEL_BASE_ISOLATED, "yb") + out_sigma(r, 5, MODEL_BASE_ISOLATED, "y5");
    assert_true(fabs(yt - sum) > 1e-3 * sum);
    free(H);
    frf_workspace_free(w);
    model_free(m);
    free(r);
    engine_free(e);
}

/* p by both routes (the problem's fields set directly: no domain check).
   Returns 1 when both succeed, with the largest relative difference of any
   sigma in *worst; 0 when either fails, whose status must then be an error
   the documentation names for it, never RFBI_OK with a number that is not
   finite. */
static int both_routes(engine *e, problem p, double *worst, int *sl, int *sq)
{
    double a[MODEL_NQ_MAX], b[MODEL_NQ_MAX];
    engine_result ra, rb;
    p.method = PROBLEM_LYAPUNOV;
    *sl = engine_sigma(e, &p, &ra, a);
    p.method = PROBLEM_QUADRATURE;
    *sq = engine_sigma(e, &p, &rb, b);
    const int *st[2] = {sl, sq};
    for (int r = 0; r < 2; r++)
        if (*st[r] != RFBI_OK && *st[r] != RFBI_EILLCOND && *st[r] != RFBI_EUNSTABLE &&
            *st[r] != RFBI_ESING)
            fail_msg("route %d: status %d (%s)", r, *st[r], rfbi_strerror(*st[r]));
    for (size_t k = 0; *sl == RFBI_OK && k < ra.nq; k++)
        assert_true(isfinite(a[k]) && a[k] >= 0.0);
    for (size_t k = 0; *sq == RFBI_OK && k < rb.nq; k++)
        assert_true(isfinite(b[k]) && b[k] >= 0.0);
    if (*sl != RFBI_OK || *sq != RFBI_OK)
        return 0;
    *worst = 0.0;
    for (size_t k = 0; k < ra.nq; k++) {
        const double d = fabs(a[k] - b[k]) / fmax(a[k], b[k]);
        if (d > *worst)
            *worst = d;
    }
    return 1;
}

static void test_every_extreme_corner_gives_one_answer_or_a_clear_error(void **state)
{
    (void)state;
    /* the corners of issue #27's attack (xi -> 1e-15, Tb and Ts -> 1e5 and
       1e-6, xi_b = 0) and their combinations, on both bases and both damping
       models: where both routes answer they agree to 1e-6 (the promise of
       the documentation), else one of them says why */
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    const double xis[3] = {1e-15, 1e-12, 0.05}, Tbs[4] = {1e-6, 2.0, 1e5, 3e5};
    const double Tss[3] = {1e-6, 0.5, 1e5}, xibs[2] = {0.0, 0.1};
    size_t answered = 0, refused = 0;
    for (int base = 0; base < 2; base++)
        for (int damping = 0; damping < 2; damping++)
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 4; j++)
                    for (int k = 0; k < 3; k++)
                        for (int l = 0; l < 2; l++) {
                            problem p = test_problem_default();
                            p.model.base = base ? MODEL_BASE_FIXED : MODEL_BASE_ISOLATED;
                            p.model.damping = damping ? MODEL_DAMPING_STORY : MODEL_DAMPING_MODAL;
                            for (size_t s = 0; s < p.model.n_stories; s++)
                                p.model.xi[s] = xis[i];
                            p.model.Tb = Tbs[j];
                            p.model.Ts = Tss[k];
                            p.model.xi_b = xibs[l];
                            p.model.xi_e = xibs[l] == 0.0 ? xis[i] : 0.1;
                            double worst;
                            int sl, sq;
                            if (both_routes(e, p, &worst, &sl, &sq)) {
                                if (!(worst <= 1e-6))
                                    fail_msg("base %d damping %d xi %g Tb %g Ts %g xi_b %g: the "
                                             "routes differ by %.3g", base, damping, xis[i],
                                             Tbs[j], Tss[k], xibs[l], worst);
                                answered++;
                            } else {
                                refused++;
                            }
                        }
    print_message("corners: %zu answered alike by both routes, %zu refused by one\n", answered,
                  refused);
    assert_true(answered > 0 && refused > 0);
    engine_free(e);
}

static void test_the_attack_s_wrong_sigmas_are_now_the_quadrature_s(void **state)
{
    (void)state;
    /* issue #27's table: the default route returned ab 0 (xi = 1e-15),
       yb 0 (Tb = 3e5 s) and d3 0 (Ts = 1e5 s), exit 0; now it returns what
       the quadrature gives, which the table printed beside them (these
       inputs lie outside the keys' domain: set here directly) */
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    struct {
        double xi, Tb, Ts;
        const char *out;
        double want; /* the quadrature column, 3 digits */
        covariance_route route; /* the route that now answers */
    } cases[3] = {{1e-15, 2.0, 0.5, "ab", 0.393, COVARIANCE_ROUTE_SCHUR},
                  {0.0, 3e5, 0.5, "yb", 0.0943, COVARIANCE_ROUTE_QUADRATURE},
                  {0.0, 2.0, 1e5, "d3", 1.76e-3, COVARIANCE_ROUTE_QUADRATURE}};
    for (int c = 0; c < 3; c++) {
        problem p = test_problem_default();
        if (cases[c].xi > 0.0)
            for (size_t s = 0; s < p.model.n_stories; s++)
                p.model.xi[s] = cases[c].xi;
        p.model.Tb = cases[c].Tb;
        p.model.Ts = cases[c].Ts;
        double sig[MODEL_NQ_MAX];
        engine_result r;
        assert_int_equal(engine_sigma(e, &p, &r, sig), RFBI_OK);
        size_t k;
        assert_int_equal(model_output_index(5, MODEL_BASE_ISOLATED, cases[c].out, &k), RFBI_OK);
        assert_rel(sig[k], cases[c].want, 5e-3, cases[c].out);
        /* the modal route failed its check (its undamped blocks, or cancellation
           in the output): the Schur route, or where that fails too, the quadrature */
        assert_int_equal(r.check.route, cases[c].route);
    }
    engine_free(e);
}

/* uniform in [0, 1) from a 64-bit state (splitmix64: Steele, Lea & Flood 2014) */
static double unit_rand(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (double)((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

static double log_uniform(uint64_t *s, double lo, double hi)
{
    return lo * exp(unit_rand(s) * log(hi / lo));
}

static void test_over_the_documented_domain_both_routes_agree_wherever_both_answer(void **state)
{
    (void)state;
    /* 1000 configurations drawn over the domain that problem_param_domain
       documents (every value set through problem_set, so inside it), seed
       fixed: both routes' sigmas agree to 1e-6 wherever both succeed */
    engine *e;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    uint64_t seed = 27;
    /* N up to 20 here, for the test suite's time (a quadrature at N = 50
       costs 25 ms where it converges, and a minute where it cannot);
       the same scan at N = 30 and 50 is in the note */
    const size_t Ns[8] = {1, 2, 3, 5, 8, 10, 15, 20};
    const char *inputs[3] = {"M7.3", "M6.7", "M6.0"};
    size_t both = 0, one = 0;
    double worst_all = 0.0;
    for (int i = 0; i < 1000; i++) {
        problem p = test_problem_default();
        p.model.n_stories = Ns[(size_t)(unit_rand(&seed) * 8)];
        const double xi = log_uniform(&seed, 1e-3, 1.0);
        for (size_t s = 0; s < p.model.n_stories; s++)
            p.model.xi[s] = xi;
        spectrum_table1(inputs[(size_t)(unit_rand(&seed) * 3)], &p.spectrum);
        p.model.damping = unit_rand(&seed) < 0.3 ? MODEL_DAMPING_STORY : MODEL_DAMPING_MODAL;
        p.model.mref = unit_rand(&seed) < 0.3 ? MODEL_MREF_BASE : MODEL_MREF_TOTAL;
        p.model.base = unit_rand(&seed) < 0.2 ? MODEL_BASE_FIXED : MODEL_BASE_ISOLATED;
        assert_int_equal(problem_set(&p, PROBLEM_TS, log_uniform(&seed, 0.01, 10.0)), RFBI_OK);
        assert_int_equal(problem_set(&p, PROBLEM_TB, log_uniform(&seed, 0.5, 20.0)), RFBI_OK);
        assert_int_equal(problem_set(&p, PROBLEM_ALPHA, log_uniform(&seed, 0.1, 10.0)), RFBI_OK);
        const double xb = unit_rand(&seed) < 0.2 ? 0.0 : log_uniform(&seed, 1e-3, 1.0);
        assert_int_equal(problem_set(&p, PROBLEM_XI_B, xb), RFBI_OK);
        if (unit_rand(&seed) < 0.4)
            assert_int_equal(problem_set(&p, PROBLEM_MU, 0.5 * unit_rand(&seed)), RFBI_OK);
        else
            assert_int_equal(problem_set(&p, PROBLEM_XI_E, unit_rand(&seed) < 0.2
                                                               ? 0.0
                                                               : log_uniform(&seed, 1e-3, 10.0)),
                             RFBI_OK);
        double worst;
        int sl, sq;
        if (both_routes(e, p, &worst, &sl, &sq)) {
            if (!(worst <= 1e-6))
                fail_msg("configuration %d: the routes differ by %.3g", i, worst);
            if (worst > worst_all)
                worst_all = worst;
            both++;
        } else {
            one++;
        }
    }
    print_message("domain scan: %zu of 1000 answered by both routes (largest difference %.2g), "
                  "%zu refused by one\n", both, worst_all, one);
    assert_true(both >= 980); /* 990 now: 4 undamped isolators, 6 within a few per cent of locking */
    engine_free(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_shears_equal_the_forces_that_carry_them_by_both_routes),
        cmocka_unit_test(test_the_roof_to_ground_sigma_is_the_cross_spectral_integral_not_a_sum_of_sigmas),
        cmocka_unit_test(test_a_locked_isolator_gives_the_fixed_base_building_on_a_moving_ground),
        cmocka_unit_test(test_psd_rows_integrate_to_the_variances),
        cmocka_unit_test(test_mu_given_reports_the_solved_xi_e_and_its_iterations),
        cmocka_unit_test(test_an_engine_serves_configurations_of_different_N),
        cmocka_unit_test(test_the_engine_s_sigma_equals_the_modules_called_by_hand),
        cmocka_unit_test(test_a_reused_engine_gives_what_a_fresh_engine_gives_for_every_input_key),
        cmocka_unit_test(test_every_extreme_corner_gives_one_answer_or_a_clear_error),
        cmocka_unit_test(test_the_attack_s_wrong_sigmas_are_now_the_quadrature_s),
        cmocka_unit_test(test_over_the_documented_domain_both_routes_agree_wherever_both_answer),
    };
    return cmocka_run_group_tests_name("engine", tests, NULL, NULL);
}
