/*
 * test_timehist.c — the stick-slip integrator against closed forms:
 *  - a friction oscillator in free vibration loses 4 mu g / w^2 of amplitude
 *    each cycle (2 mu g / w^2 each half cycle) and stops inside
 *    |y| <= mu g / w^2 (Den Hartog 1930); RK4 with w h = 2 pi 1e-3 leaves
 *    O((w h)^4) ~ 1e-10 relative, allowed 1e-8;
 *  - a ground motion too weak to overcome friction never slips;
 *  - with mu' = 0 the steady harmonic response of the isolated building
 *    equals the engine's frequency response: the integrator takes the
 *    ground acceleration linear within a step (exact for records and
 *    samples), which approximates cos(w t) to O((w h)^2 / 8): 1.2e-8 at
 *    20000 steps a period, allowed 1e-7;
 *  - the energy balance E_in = kinetic + strain + viscous + friction closes
 *    as the step is refined: measured 2.2e-6, 3.9e-8, 7.3e-10, 1.5e-10,
 *    3.9e-12 of the energies involved for h = 20, 10, 5, 2.5, 1.25 ms;
 *    required <= 1e-9 from h = 5 ms down, and falling;
 *  - for a fixed record-like forcing (samples every 0.02 s, linear between)
 *    the error falls as h^4 with the integration substep, through
 *    stick-slip events (ratio >= 12 of the ideal 16 per halving).
 */
#include "core/frf.h"
#include "core/model.h"
#include "core/errors.h"
#include "testutil.h"
#include "nonlinear/timehist.h"

#include <complex.h>
#include <float.h>

static const double MU = 0.05, W = 2.0 * M_PI; /* T = 1 s */

static void sdof(timehist_system *s, double *M, double *C, double *K, double *r, double c)
{
    M[0] = 1.0;
    C[0] = c;
    K[0] = W * W;
    r[0] = 1.0;
    *s = (timehist_system){1, M, C, K, r, MU * RFBI_G};
}

static void test_a_friction_oscillator_loses_4_mu_g_over_w2_per_cycle_and_stops(void **state)
{
    (void)state;
    double M[1], C[1], K[1], r[1];
    timehist_system s;
    sdof(&s, M, C, K, r, 0.0);
    timehist_workspace *w;
    assert_int_equal(timehist_workspace_alloc(1, &w), RFBI_OK);
    const double y0 = 0.1, d = 2.0 * MU * RFBI_G / (W * W);
    assert_int_equal(timehist_start(w, &s, &y0, NULL, 0.0), RFBI_OK);
    timehist_state st;
    size_t seen = 0;
    double last = y0;
    const double h = 1e-3;
    for (int i = 0; i < 6000; i++) {
        assert_int_equal(timehist_step(w, &s, h, 0.0, 0.0), RFBI_OK);
        timehist_get(w, &st);
        if (st.transitions > seen) {
            seen = st.transitions;
            /* each turning point: |y| smaller by 2 mu g / w^2, sign alternating */
            assert_rel(fabs(st.q0_event), fabs(last) - d, 1e-8, "amplitude after a half cycle");
            assert_true(st.q0_event * last < 0.0);
            last = st.q0_event;
        }
    }
    /* y0 = 0.1, d = 0.0248: four half cycles, then |y| = 6.4e-4 < mu g / w^2 */
    assert_int_equal(seen, 4);
    assert_true(st.stuck);
    assert_true(fabs(st.q[0]) <= 0.5 * d);
    assert_rel(fabs(st.q[0]), y0 - 4.0 * d, 1e-7, "resting place");
    /* energy: all the initial strain energy went into friction */
    double ke, se;
    timehist_energy(w, &s, &ke, &se);
    const double e0 = 0.5 * W * W * y0 * y0;
    assert_true(fabs(e0 - (ke + se + st.e_fric)) <= 1e-9 * e0);
    timehist_workspace_free(w);
}

static void test_a_motion_too_weak_to_overcome_friction_never_slips(void **state)
{
    (void)state;
    /* base (mass 2) with one floor (mass 1) on it; ground 0.02 g at 0.3 Hz,
       far below the floor's 2 Hz: the holding force stays near M_t * 0.02 g,
       below fmax = 0.1 * M_t * g */
    const double kf = pow(2.0 * M_PI * 2.0, 2);
    double M[4] = {3.0, 1.0, 1.0, 1.0}, C[4] = {0.0, 0.0, 0.0, 0.2}, K[4] = {1.0, 0.0, 0.0, kf};
    double r[2] = {3.0, 1.0};
    timehist_system s = {2, M, C, K, r, 0.1 * 3.0 * RFBI_G};
    timehist_workspace *w;
    assert_int_equal(timehist_workspace_alloc(2, &w), RFBI_OK);
    assert_int_equal(timehist_start(w, &s, NULL, NULL, 0.0), RFBI_OK);
    timehist_state st;
    const double h = 1e-3, A = 0.02 * RFBI_G, wg = 2.0 * M_PI * 0.3;
    for (int i = 0; i < 20000; i++) {
        const double t = i * h;
        assert_int_equal(timehist_step(w, &s, h, A * sin(wg * t), A * sin(wg * (t + h))), RFBI_OK);
        timehist_get(w, &st);
        assert_true(st.stuck);
        assert_true(st.q[0] == 0.0 && st.v[0] == 0.0);
    }
    assert_int_equal(st.transitions, 0);
    assert_true(fabs(st.F) < s.fmax);
    timehist_workspace_free(w);
}

static void test_without_friction_the_steady_response_is_the_frequency_response(void **state)
{
    (void)state;
    model_params p;
    model_params_default(&p);
    p.n_stories = 2;
    model_damping_set('A', 2, p.xi);
    p.Ts = 0.3;
    p.xi_e = 0.0;
    p.xi_b = 0.10;
    model *m;
    assert_int_equal(model_alloc(2, MODEL_BASE_ISOLATED, &m), RFBI_OK);
    assert_int_equal(model_build(m, &p), RFBI_OK);
    timehist_system s = {m->n, m->Ms, m->Cs, m->Ks, m->r, 0.0};
    timehist_workspace *w;
    assert_int_equal(timehist_workspace_alloc(m->n, &w), RFBI_OK);
    assert_int_equal(timehist_start(w, &s, NULL, NULL, 1.0), RFBI_OK);
    const double f = 0.7, om = 2.0 * M_PI * f, T = 1.0 / f;
    const int per = 20000;
    const double h = T / per;
    /* 60 periods: the slowest transient (xi >= 0.1 at 0.45 Hz) decays by e^-24 */
    int i = 0;
    for (; i < 60 * per; i++)
        timehist_step(w, &s, h, cos(om * i * h), cos(om * (i + 1) * h));
    /* one more period: Fourier coefficients of y_b and y_2 (trapezoid,
       exact to rounding for a periodic band-limited signal) */
    double complex c[3] = {0, 0, 0};
    timehist_state st;
    for (int k = 0; k < per; k++, i++) {
        timehist_get(w, &st);
        const double ph = om * i * h;
        for (size_t d = 0; d < 3; d++)
            c[d] += st.q[d] * (cos(ph) - I * sin(ph)) * (2.0 / per);
        timehist_step(w, &s, h, cos(ph), cos(om * (i + 1) * h));
    }
    frf_workspace *fw;
    double complex H[11], Q[3];
    assert_int_equal(frf_workspace_alloc(m->n, m->nq, &fw), RFBI_OK);
    assert_int_equal(frf_eval(fw, m, om, H, Q), RFBI_OK);
    for (size_t d = 0; d < 3; d++)
        if (!(cabs(c[d] - Q[d]) <= 1e-7 * cabs(Q[d])))
            fail_msg("dof %zu: time history %g%+gi, frequency response %g%+gi", d, creal(c[d]),
                     cimag(c[d]), creal(Q[d]), cimag(Q[d]));
    frf_workspace_free(fw);
    timehist_workspace_free(w);
    model_free(m);
}

/* y_b at t = 4 s of the 2-DOF isolated oscillator sliding under a strong
   ground motion sampled every 0.02 s (linear between samples, as a record),
   integrated with `sub` steps per sample. */
static double sliding_run(int sub, double *residual, size_t *transitions)
{
    double M[4] = {3.0, 1.0, 1.0, 1.0}, C[4] = {0.6, 0.0, 0.0, 0.5};
    double K[4] = {3.0 * pow(2.0 * M_PI / 2.0, 2), 0.0, 0.0, pow(2.0 * M_PI * 2.0, 2)};
    double r[2] = {3.0, 1.0};
    timehist_system s = {2, M, C, K, r, 0.1 * 3.0 * RFBI_G};
    timehist_workspace *w;
    timehist_workspace_alloc(2, &w);
    timehist_start(w, &s, NULL, NULL, 0.0);
    const double A = 0.3 * RFBI_G, wg = 2.0 * M_PI * 0.8, dt = 0.02;
    for (int i = 0; i < 200; i++) {
        const double a0 = A * sin(wg * i * dt), a1 = A * sin(wg * (i + 1) * dt);
        for (int k = 0; k < sub; k++)
            timehist_step(w, &s, dt / sub, a0 + (a1 - a0) * k / sub,
                          a0 + (a1 - a0) * (k + 1) / sub);
    }
    timehist_state st;
    timehist_get(w, &st);
    double ke, se;
    timehist_energy(w, &s, &ke, &se);
    *residual = fabs(st.e_in - (ke + se + st.e_visc + st.e_fric)) /
                (fabs(st.e_in) + st.e_visc + st.e_fric);
    *transitions = st.transitions;
    const double y = st.q[0];
    timehist_workspace_free(w);
    return y;
}

static void test_the_energy_balance_closes_and_the_error_falls_as_h_to_the_fourth(void **state)
{
    (void)state;
    double res[5], y[5];
    size_t tr;
    for (int k = 0; k < 5; k++)
        y[k] = sliding_run(1 << k, &res[k], &tr);
    print_message("energy residuals %.2e %.2e %.2e %.2e %.2e\n", res[0], res[1], res[2], res[3],
                  res[4]);
    for (int k = 2; k < 5; k++)
        assert_true(res[k] <= 1e-9);
    assert_true(res[4] < res[0] * 1e-4);
    assert_true(tr >= 4); /* it does stick and slip */
    const double e0 = fabs(y[0] - y[4]), e1 = fabs(y[1] - y[4]), e2 = fabs(y[2] - y[4]);
    print_message("errors %.3e %.3e %.3e, ratios %.1f %.1f (%zu transitions)\n", e0, e1, e2,
                  e0 / e1, e1 / e2, tr);
    assert_true(e0 / e1 >= 12.0 && e1 / e2 >= 12.0);
}

typedef struct {
    size_t nq, rows;
    const double *want;
    const int *stuck;
    int same;
} cmp_ctx;

static int compare_row(void *ctx, size_t i, double t, double ag, const double *x, int stuck,
                       double F)
{
    (void)F;
    (void)t;
    (void)ag;
    cmp_ctx *c = ctx;
    c->same = c->same && i == c->rows && memcmp(x, c->want + i * c->nq, c->nq * sizeof *x) == 0 &&
              stuck == c->stuck[i];
    c->rows++;
    return RFBI_OK;
}

/* The default building (N = 5, set A) on the isolator, mu' = 0.05: the
   model (free it) and its friction capacity *fmax. */
static model *default_building(double *fmax)
{
    model_params p;
    model_params_default(&p);
    model_damping_set('A', p.n_stories, p.xi);
    model *m = NULL;
    assert_int_equal(timehist_model_alloc(&p, 1, 0.05, &m, fmax), RFBI_OK);
    return m;
}

static void test_a_streamed_history_is_the_stored_one_row_by_row(void **state)
{
    (void)state;
    double fmax;
    model *m = default_building(&fmax);
    enum { NPTS = 600 };
    double ag[NPTS];
    for (size_t i = 0; i < NPTS; i++)
        ag[i] = 3.0 * sin(0.07 * (double)i) * exp(-0.004 * (double)i);
    double *x = malloc(NPTS * m->nq * sizeof *x);
    int stuck[NPTS];
    for (int method = TIMEHIST_EXACT; method <= TIMEHIST_RK4; method++) {
        timehist_opts o;
        timehist_opts_default(&o);
        o.method = (timehist_method)method;
        o.substeps = 2;
        assert_int_equal(timehist_model_run(m, fmax, ag, NPTS, 0.01, &o, x, stuck, NULL, NULL),
                         RFBI_OK);
        cmp_ctx c = {m->nq, 0, x, stuck, 1};
        assert_int_equal(timehist_model_stream(m, fmax, ag, NPTS, 0.01, &o, compare_row, &c,
                                               NULL),
                         RFBI_OK);
        assert_true(c.same);
        assert_int_equal(c.rows, NPTS);
    }
    free(x);
    model_free(m);
}

typedef struct {
    size_t nq, rows, nonfinite;
} finite_ctx;

static int count_nonfinite(void *ctx, size_t i, double t, double ag, const double *x, int stuck,
                           double F)
{
    (void)i;
    (void)stuck;
    finite_ctx *c = ctx;
    c->rows++;
    int bad = !isfinite(t) || !isfinite(ag) || !isfinite(F);
    for (size_t k = 0; k < c->nq; k++)
        bad |= !isfinite(x[k]);
    c->nonfinite += (size_t)bad;
    return RFBI_OK;
}

static void test_an_integration_that_overflows_is_an_error_never_a_nan_row(void **state)
{
    (void)state;
    /* issue #27 item 5: ground accelerations of +-1.7e308 m/s^2 (finite, far
       beyond any record the reader accepts, RECORD_ACC_MAX) overflow the
       integration at once; by either integrator the run stops with an error
       (RFBI_EOVERFLOW where a row would have held an inf or a nan) and every
       row delivered before it is finite */
    double fmax;
    model *m = default_building(&fmax);
    enum { NPTS = 50 };
    double ag[NPTS];
    for (size_t i = 0; i < NPTS; i++)
        ag[i] = (i % 2 ? 1.0 : -1.0) * 1.7e308;
    for (int method = TIMEHIST_EXACT; method <= TIMEHIST_RK4; method++) {
        timehist_opts o;
        timehist_opts_default(&o);
        o.method = (timehist_method)method;
        finite_ctx c = {m->nq, 0, 0};
        const int st = timehist_model_stream(m, fmax, ag, NPTS, 0.01, &o, count_nonfinite, &c, NULL);
        assert_int_not_equal(st, RFBI_OK);
        assert_int_equal(c.nonfinite, 0);
        if (method == TIMEHIST_RK4)
            assert_int_equal(st, RFBI_EOVERFLOW);
    }
    model_free(m);
}

/* A runner keeps its running peaks and their screening between steps
   (whether each output's last end came near its peak): a run after a
   stronger one must not see the earlier run's: its peaks, their times and
   its transitions are a fresh runner's, bit for bit.  (The second record is
   too weak to make the base slip, so every step goes on from the last, and
   a peak kept from the first run would hide every end of the second.) */
/* a row callback that fails at the row it is given (the peaks' log then
   holds the failed run's candidates) */
static int fail_at_row(void *ctx, size_t i, double t, double ag, const double *x, int stuck,
                       double F)
{
    (void)t;
    (void)ag;
    (void)x;
    (void)stuck;
    (void)F;
    return i == *(const size_t *)ctx ? RFBI_EIO : RFBI_OK;
}

static void test_a_runner_run_again_forgets_the_last_runs_peaks(void **state)
{
    (void)state;
    double fmax;
    model *m = default_building(&fmax);
    enum { NPTS = 1500 };
    double strong[NPTS], weak[NPTS];
    for (size_t i = 0; i < NPTS; i++) {
        strong[i] = 4.0 * sin(0.09 * (double)i) * sin(0.013 * (double)i);
        weak[i] = 0.05 * strong[i] + 0.05 * sin(0.21 * (double)i);
    }
    const size_t nq = m->nq;
    double *pk = malloc(4 * nq * sizeof *pk);
    timehist_opts o;
    timehist_opts_default(&o);
    timehist_runner *r1 = NULL, *r2 = NULL;
    assert_int_equal(timehist_runner_alloc(m, fmax, 0.01, &o, &r1), RFBI_OK);
    assert_int_equal(timehist_runner_alloc(m, fmax, 0.01, &o, &r2), RFBI_OK);
    timehist_summary a = {.peak = pk, .tpeak = pk + nq}, b = {.peak = pk + 2 * nq, .tpeak = pk + 3 * nq};
    assert_int_equal(timehist_runner_run(r1, strong, NPTS, NULL, NULL, &a), RFBI_OK);
    /* and a strong run stopped near its end, its peaks' log not flushed */
    size_t stop = NPTS - 10;
    assert_int_equal(timehist_runner_run(r1, strong, NPTS, fail_at_row, &stop, &a), RFBI_EIO);
    assert_int_equal(timehist_runner_run(r1, weak, NPTS, NULL, NULL, &a), RFBI_OK);
    assert_int_equal(timehist_runner_run(r2, weak, NPTS, NULL, NULL, &b), RFBI_OK);
    for (size_t k = 0; k < nq; k++) {
        if (memcmp(&pk[k], &pk[2 * nq + k], sizeof(double)) != 0 ||
            memcmp(&pk[nq + k], &pk[3 * nq + k], sizeof(double)) != 0)
            fail_msg("output %zu: peak %.17g at %.17g s after a stronger run, %.17g at %.17g s "
                     "fresh", k, pk[k], pk[nq + k], pk[2 * nq + k], pk[3 * nq + k]);
    }
    assert_int_equal(a.transitions, b.transitions);
    timehist_runner_free(r1);
    timehist_runner_free(r2);
    free(pk);
    model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_friction_oscillator_loses_4_mu_g_over_w2_per_cycle_and_stops),
        cmocka_unit_test(test_a_motion_too_weak_to_overcome_friction_never_slips),
        cmocka_unit_test(test_without_friction_the_steady_response_is_the_frequency_response),
        cmocka_unit_test(test_the_energy_balance_closes_and_the_error_falls_as_h_to_the_fourth),
        cmocka_unit_test(test_a_streamed_history_is_the_stored_one_row_by_row),
        cmocka_unit_test(test_an_integration_that_overflows_is_an_error_never_a_nan_row),
        cmocka_unit_test(test_a_runner_run_again_forgets_the_last_runs_peaks),
    };
    return cmocka_run_group_tests_name("timehist", tests, NULL, NULL);
}
