/*
 * test_stickslip.c — the exact stick-slip stepper and the continuous peaks
 * (stickslip.h, timehist.h), against closed forms and against RK4, the
 * independent route of timehist.c:
 *  - a forced friction oscillator, sticking and slipping: the exact step at
 *    the record's step agrees with RK4 at 1600 substeps (omega h = 2e-5,
 *    its error ~1e-11 of the motion) to 1e-8 of the largest |y|;
 *  - the building (N = 5, mu' = 0.05) under El Centro 1940 and under 30 s
 *    of SCT 1985 E-W (its strong part): every output at every record point
 *    within 1e-8 of its largest value of RK4 at 256 substeps
 *    (omega_max h = 0.007; measured 1.6e-10 and 3e-11);
 *  - the energy balance E_in = kinetic + strain + viscous + friction closes
 *    to 1e-12 of the energies involved (measured 1.2e-14), where RK4 leaves
 *    1e-9 at 5 ms;
 *  - a step of omega h = 1 in which the motion slips, sticks and slips again
 *    gives three segments, the same end state when cut into 2, 4 or 8 steps,
 *    and RK4's at 200000 substeps to 1e-10 (RK4's located transitions
 *    converge at second order here: 7e-9, 3e-11, 3e-13 at 1e4, 1e5, 1e6);
 *  - the continuous peak of a damped oscillator's step response is the
 *    closed form (A / w^2)(1 + e^(-xi pi / sqrt(1 - xi^2))) at t = pi / w_d,
 *    and its velocity's, to 1e-12 and 1e-9 s, whatever the output sampling,
 *    where the record's points miss it by percents;
 *  - the peaks under El Centro do not depend on the substeps (1, 2, 4) or the
 *    output sampling (output_dt 5 ms and 50 ms) beyond 1e-10 of their value;
 *  - a stick or a slip of a few ms that begins and ends inside one record
 *    step (both ends of the step on the same side) is found: the transitions
 *    and the slip time do not depend on the steps a record step;
 *  - the in-step states on the series' map (the default for small systems)
 *    are the recurrence's to rounding in every segment under El Centro
 *    (within 256 units of a half's last place; measured 18), a whole run on
 *    each gives the same transitions and end states 7e-15 apart, the map's
 *    kept product is never served for another step's segment, and a system
 *    too large for the map runs on the recurrence, its energy balance
 *    closed to 1e-11 (measured 1.8e-13).
 */
#include "core/errors.h"
#include "core/model.h"
#include "core/poly.h"
#include "nonlinear/record.h"
#include "nonlinear/stickslip.h"
#include "nonlinear/timehist.h"
#include "testutil.h"

#include <float.h>

static const double MU = 0.05, W = 2.0 * M_PI; /* T = 1 s */

static void test_a_forced_friction_oscillator_is_rk4_s_motion_to_1e_8(void **state)
{
    (void)state;
    double M[1] = {1.0}, C[1] = {0.3}, K[1] = {W * W}, r[1] = {1.0};
    const stickslip_system s = {1, M, C, K, r, MU * RFBI_G};
    const double dt = 0.02;
    enum { NPTS = 1000, SUB = 1600 };
    double ag[NPTS];
    for (size_t i = 0; i < NPTS; i++)
        ag[i] = 3.0 * sin(1.3 * (double)i * dt) + 2.0 * sin(5.1 * (double)i * dt);
    stickslip *w;
    timehist_workspace *tw;
    assert_int_equal(stickslip_alloc(&s, dt, &w), RFBI_OK);
    assert_int_equal(timehist_workspace_alloc(1, &tw), RFBI_OK);
    assert_int_equal(stickslip_start(w, NULL, NULL, ag[0], 0), RFBI_OK);
    assert_int_equal(timehist_start(tw, &s, NULL, NULL, ag[0]), RFBI_OK);
    double worst = 0.0, ymax = 0.0;
    for (size_t i = 0; i + 1 < NPTS; i++) {
        assert_int_equal(stickslip_step(w, ag[i], ag[i + 1]), RFBI_OK);
        assert_int_equal(timehist_advance(tw, &s, dt, SUB, ag[i], ag[i + 1]), RFBI_OK);
        stickslip_state a;
        timehist_state b;
        stickslip_get(w, &a);
        timehist_get(tw, &b);
        worst = fmax(worst, fabs(a.x[0] - b.q[0]));
        ymax = fmax(ymax, fabs(b.q[0]));
    }
    stickslip_state a;
    timehist_state b;
    stickslip_get(w, &a);
    timehist_get(tw, &b);
    print_message("exact vs rk4: %.2e of %.3f m; %zu transitions\n", worst / ymax, ymax,
                  a.transitions);
    assert_true(worst <= 1e-8 * ymax);
    assert_int_equal(a.transitions, b.transitions);
    assert_true(a.transitions >= 10);
    timehist_workspace_free(tw);
    stickslip_free(w);
}

static const char *rec_path(const char *name)
{
    const char *dir = getenv("RFBI_RECORDS");
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", dir ? dir : "../shared/data/records", name);
    return path;
}

static record *read_rec(const char *name, size_t column)
{
    record *rec = NULL;
    int line = 0;
    char err[512];
    if (record_read(rec_path(name), RECORD_AUTO, column, RFBI_G, &rec, &line, err, sizeof err) !=
        RFBI_OK)
        fail_msg("%s: %s", rec_path(name), err);
    return rec;
}

/* The largest difference of the two routes over outputs and points, each
   relative to the output's largest |value|. */
static double routes_differ(const double *ag, size_t npts, double dt)
{
    model_params p;
    model_params_default(&p);
    model_damping_set('A', p.n_stories, p.xi);
    model *m = NULL;
    double fcap;
    assert_int_equal(timehist_model_alloc(&p, 1, 0.05, &m, &fcap), RFBI_OK);
    double *x = malloc(npts * m->nq * sizeof *x), *y = malloc(npts * m->nq * sizeof *y);
    timehist_opts o;
    timehist_opts_default(&o);
    assert_int_equal(timehist_model_run(m, fcap, ag, npts, dt, &o, x, NULL, NULL, NULL), RFBI_OK);
    o.method = TIMEHIST_RK4;
    o.substeps = 256;
    assert_int_equal(timehist_model_run(m, fcap, ag, npts, dt, &o, y, NULL, NULL, NULL), RFBI_OK);
    double worst = 0.0;
    for (size_t k = 0; k < m->nq; k++) {
        double d = 0.0, big = 0.0;
        for (size_t i = 0; i < npts; i++) {
            d = fmax(d, fabs(x[i * m->nq + k] - y[i * m->nq + k]));
            big = fmax(big, fabs(y[i * m->nq + k]));
        }
        worst = fmax(worst, d / big);
    }
    free(x);
    free(y);
    model_free(m);
    return worst;
}

static void test_under_el_centro_and_sct_the_exact_step_is_rk4_s_to_1e_8(void **state)
{
    (void)state;
    record *el = read_rec("elcentro-1940-NS.AT2", 0), *sct = read_rec("sct-1985-09-19.txt", 3);
    const double de = routes_differ(el->acc, el->n, el->dt);
    /* SCT from 45 s to 75 s, its strong part */
    const size_t i0 = (size_t)(45.0 / sct->dt);
    const double ds = routes_differ(sct->acc + i0, (size_t)(30.0 / sct->dt) + 1, sct->dt);
    print_message("exact vs rk4: El Centro %.1e, SCT %.1e of each output's peak\n", de, ds);
    assert_true(de <= 1e-8);
    assert_true(ds <= 1e-8);
    record_free(el);
    record_free(sct);
}

static void test_the_energy_balance_closes_to_rounding(void **state)
{
    (void)state;
    double M[4] = {3.0, 1.0, 1.0, 1.0}, C[4] = {0.6, 0.0, 0.0, 0.5};
    double K[4] = {3.0 * pow(2.0 * M_PI / 2.0, 2), 0.0, 0.0, pow(2.0 * M_PI * 2.0, 2)};
    double r[2] = {3.0, 1.0};
    const stickslip_system s = {2, M, C, K, r, 0.1 * 3.0 * RFBI_G};
    const double A = 0.3 * RFBI_G, wg = 2.0 * M_PI * 0.8, dt = 0.02;
    stickslip *w;
    assert_int_equal(stickslip_alloc(&s, dt, &w), RFBI_OK);
    assert_int_equal(stickslip_start(w, NULL, NULL, 0.0, 1), RFBI_OK);
    for (int i = 0; i < 200; i++)
        assert_int_equal(stickslip_step(w, A * sin(wg * i * dt), A * sin(wg * (i + 1) * dt)),
                         RFBI_OK);
    stickslip_state st;
    stickslip_get(w, &st);
    const double *q = st.x, *v = st.x + 2;
    double ke = 0.0, se = 0.0;
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            ke += 0.5 * v[i] * M[i + 2 * j] * v[j];
            se += 0.5 * q[i] * K[i + 2 * j] * q[j];
        }
    const double res = fabs(st.e_in - (ke + se + st.e_visc + st.e_fric)) /
                       (fabs(st.e_in) + st.e_visc + st.e_fric);
    print_message("energy residual %.1e (%zu transitions)\n", res, st.transitions);
    assert_true(res <= 1e-12);
    assert_true(st.transitions >= 4);
    stickslip_free(w);
}

static void test_a_step_that_slips_sticks_and_slips_again_is_resolved(void **state)
{
    (void)state;
    /* w = 1, h = 1 (omega h = 1), capacity 1: from q' = 0.3 sliding, the
       friction and the ground ramp (0 to 3) stop the mass near t = 0.23,
       the friction holds it until the holding force -(q + yg'') reaches -1
       near t = 0.32, and it slides back */
    double M[1] = {1.0}, C[1] = {0.0}, K[1] = {1.0}, r[1] = {1.0};
    const stickslip_system s = {1, M, C, K, r, 1.0};
    const double v0 = 0.3, a0 = 0.0, a1 = 3.0;
    stickslip *w;
    assert_int_equal(stickslip_alloc(&s, 1.0, &w), RFBI_OK);
    assert_int_equal(stickslip_start(w, NULL, &v0, a0, 0), RFBI_OK);
    assert_int_equal(stickslip_step(w, a0, a1), RFBI_OK);
    const stickslip_segment *sg;
    const size_t nseg = stickslip_segments(w, &sg);
    assert_true(nseg >= 3);
    assert_int_equal(sg[0].phase, STICKSLIP_SLIP);
    assert_int_equal(sg[1].phase, STICKSLIP_STICK);
    assert_int_equal(sg[2].phase, STICKSLIP_SLIP);
    assert_int_equal(sg[0].dir, 1);
    assert_int_equal(sg[2].dir, -1);
    stickslip_state one;
    stickslip_get(w, &one);
    const double q1 = one.x[0], v1 = one.x[1];
    for (int nh = 2; nh <= 8; nh *= 2) {
        stickslip *u;
        assert_int_equal(stickslip_alloc(&s, 1.0 / nh, &u), RFBI_OK);
        assert_int_equal(stickslip_start(u, NULL, &v0, a0, 0), RFBI_OK);
        for (int k = 0; k < nh; k++)
            assert_int_equal(stickslip_step(u, a0 + (a1 - a0) * k / nh,
                                            a0 + (a1 - a0) * (k + 1) / nh),
                             RFBI_OK);
        stickslip_state us;
        stickslip_get(u, &us);
        assert_true(fabs(us.x[0] - q1) <= 1e-14 && fabs(us.x[1] - v1) <= 1e-14);
        stickslip_free(u);
    }
    timehist_workspace *tw;
    assert_int_equal(timehist_workspace_alloc(1, &tw), RFBI_OK);
    assert_int_equal(timehist_start(tw, &s, NULL, &v0, a0), RFBI_OK);
    assert_int_equal(timehist_advance(tw, &s, 1.0, 200000, a0, a1), RFBI_OK);
    stickslip_state a;
    timehist_state b;
    stickslip_get(w, &a);
    timehist_get(tw, &b);
    print_message("%zu segments; q %.12f vs %.12f, q' %.12f vs %.12f\n", nseg, a.x[0], b.q[0],
                  a.x[1], b.v[0]);
    assert_true(fabs(a.x[0] - b.q[0]) <= 1e-10 && fabs(a.x[1] - b.v[0]) <= 1e-10);
    assert_int_equal(a.transitions, b.transitions);
    timehist_workspace_free(tw);
    stickslip_free(w);
}

typedef struct {
    size_t rows;
    double dmax; /* the largest |y1| of the rows */
} rows_seen;

static int count_row(void *ctx, size_t i, double t, double ag, const double *x, int stuck,
                     double F)
{
    (void)i;
    (void)t;
    (void)ag;
    (void)stuck;
    (void)F;
    rows_seen *c = ctx;
    c->rows++;
    c->dmax = fmax(c->dmax, fabs(x[0]));
    return RFBI_OK;
}

static void test_a_step_response_peaks_at_the_closed_form_whatever_the_sampling(void **state)
{
    (void)state;
    model_params p;
    model_params_default(&p);
    p.n_stories = 1;
    p.base = MODEL_BASE_FIXED;
    p.Ts = 1.3;
    p.xi[0] = 0.05;
    model *m = NULL;
    double fcap;
    assert_int_equal(timehist_model_alloc(&p, 0, 0.0, &m, &fcap), RFBI_OK);
    const double A = 2.0, w = 2.0 * M_PI / p.Ts, xi = 0.05, wd = w * sqrt(1.0 - xi * xi);
    const double ypk = A / (w * w) * (1.0 + exp(-xi * M_PI / sqrt(1.0 - xi * xi))), ty = M_PI / wd;
    const double tv = atan(sqrt(1.0 - xi * xi) / xi) / wd;
    const double vpk = A / wd * exp(-xi * w * tv) * sin(wd * tv);
    enum { NPTS = 31 };
    double ag[NPTS];
    for (size_t i = 0; i < NPTS; i++)
        ag[i] = A;
    size_t vi = 0;
    assert_int_equal(model_output_index(1, MODEL_BASE_FIXED, "v1", &vi), RFBI_OK);
    const double odt[] = {0.0, 0.01, 0.25};
    for (size_t c = 0; c < 3; c++) {
        timehist_opts o;
        timehist_opts_default(&o);
        o.output_dt = odt[c];
        double pk[8], tp[8];
        timehist_summary sum = {.peak = pk, .tpeak = tp};
        rows_seen seen = {0, 0.0};
        assert_int_equal(
            timehist_model_stream(m, fcap, ag, NPTS, 0.1, &o, count_row, &seen, &sum), RFBI_OK);
        print_message("output_dt %g: %zu rows, peak y1 %.15e at %.12f (closed form %.15e at "
                      "%.12f), rows' %.6e\n",
                      odt[c], seen.rows, pk[0], tp[0], ypk, ty, seen.dmax);
        assert_true(fabs(pk[0] - ypk) <= 1e-12 * ypk);
        assert_true(fabs(tp[0] - ty) <= 1e-9);
        assert_true(fabs(pk[vi] - vpk) <= 1e-12 * vpk);
        assert_true(fabs(tp[vi] - tv) <= 1e-9);
        assert_int_equal(seen.rows, c == 0 ? NPTS : c == 1 ? 301 : 13);
        assert_true(seen.dmax <= pk[0]);
        if (c == 0)
            assert_true(seen.dmax < (1.0 - 1e-3) * ypk); /* the points miss it */
    }
    model_free(m);
}

static void test_peaks_do_not_depend_on_the_substeps_or_the_output_sampling(void **state)
{
    (void)state;
    record *el = read_rec("elcentro-1940-NS.AT2", 0);
    model_params p;
    model_params_default(&p);
    model_damping_set('A', p.n_stories, p.xi);
    model *m = NULL;
    double fcap;
    assert_int_equal(timehist_model_alloc(&p, 1, 0.05, &m, &fcap), RFBI_OK);
    const size_t nq = m->nq;
    double ref[64], tref[64], pk[64], tp[64];
    const size_t sub[] = {1, 2, 4, 1, 1};
    const double odt[] = {0.0, 0.0, 0.0, 0.005, 0.05};
    double worst = 0.0, tworst = 0.0;
    for (size_t c = 0; c < 5; c++) {
        timehist_opts o;
        timehist_opts_default(&o);
        o.substeps = sub[c];
        o.output_dt = odt[c];
        timehist_summary sum = {.peak = c ? pk : ref, .tpeak = c ? tp : tref};
        assert_int_equal(timehist_model_stream(m, fcap, el->acc, el->n, el->dt, &o, NULL, NULL,
                                               &sum),
                         RFBI_OK);
        for (size_t k = 0; c && k < nq; k++) {
            worst = fmax(worst, fabs(pk[k] - ref[k]) / ref[k]);
            tworst = fmax(tworst, fabs(tp[k] - tref[k]));
        }
    }
    print_message("peaks within %.1e, their times within %.1e s\n", worst, tworst);
    assert_true(worst <= 1e-10);
    assert_true(tworst <= 1e-6);
    model_free(m);
    record_free(el);
}

/* Transitions, slip time and end state of the building (N = 5, set A, or
   undamped) under El Centro with `sub` steps a record step. */
static void el_centro_run(const record *el, double mu, int undamped, size_t sub,
                          size_t *transitions, double *slip, double *yb)
{
    model_params p;
    model_params_default(&p);
    model_damping_set('A', p.n_stories, p.xi);
    if (undamped) {
        for (size_t j = 0; j < p.n_stories; j++)
            p.xi[j] = 0.0;
        p.xi_b = 0.0;
    }
    model *m = NULL;
    double fcap;
    assert_int_equal(timehist_model_alloc(&p, 1, mu, &m, &fcap), RFBI_OK);
    double *x = malloc(el->n * m->nq * sizeof *x);
    timehist_opts o;
    timehist_opts_default(&o);
    o.substeps = sub;
    timehist_summary sum = {.peak = NULL};
    assert_int_equal(timehist_model_run(m, fcap, el->acc, el->n, el->dt, &o, x, NULL, NULL, &sum),
                     RFBI_OK);
    *transitions = sum.transitions;
    *slip = sum.slip_time;
    *yb = x[(el->n - 1) * m->nq + m->N]; /* y_b at the end */
    free(x);
    model_free(m);
}

static void test_a_short_stick_or_slip_inside_one_step_is_found(void **state)
{
    (void)state;
    /* under El Centro at mu' = 0.02 a 3.3 ms stick near 18.76 s, and in the
       undamped building at 0.05 slips of a few ms near 7.08 s and 9.23 s,
       fall inside one record step with both its ends on the same side: the
       event function's excursion is found all the same, so the run does
       not depend on the steps a record step (RK4 at 40 substeps counts 166
       and 208 transitions too) */
    record *el = read_rec("elcentro-1940-NS.AT2", 0);
    const double mus[2] = {0.02, 0.05};
    const size_t want[2] = {166, 208};
    for (int c = 0; c < 2; c++) {
        size_t t1, t8;
        double s1, s8, y1, y8;
        el_centro_run(el, mus[c], c, 1, &t1, &s1, &y1);
        el_centro_run(el, mus[c], c, 8, &t8, &s8, &y8);
        print_message("mu %.2f%s: %zu / %zu transitions, slip %.9f / %.9f s, yb %.3e / %.3e\n",
                      mus[c], c ? " undamped" : "", t1, t8, s1, s8, y1, y8);
        assert_int_equal(t1, want[c]);
        assert_int_equal(t8, want[c]);
        assert_true(fabs(s1 - s8) <= 1e-9);
        assert_true(fabs(y1 - y8) <= 1e-10 * 0.1);
    }
    record_free(el);
}

static void test_a_functionals_series_from_its_rows_is_the_states_projected(void **state)
{
    (void)state;
    /* two degrees of freedom, friction on the first, a step that starts
       sliding; a functional y = l . x + la yg'' + d lf of the state: its
       series from its rows (stickslip_fseries), from the rows as columns
       (stickslip_fseries_cols: the same bits), and the state's own series
       projected on l (a second route: K products with A, then the dot
       products) agree to rounding at a quarter, half and all of the
       segment */
    double M[4] = {2.0, 0.0, 0.0, 1.0}, C[4] = {0.2, -0.05, -0.05, 0.1},
           K[4] = {3.0, -1.0, -1.0, 1.0}, r[2] = {2.0, 1.0};
    const stickslip_system s = {2, M, C, K, r, 0.4};
    const double v0[2] = {0.5, -0.2}, a0 = 0.3, a1 = 0.9;
    stickslip *w;
    assert_int_equal(stickslip_alloc(&s, 0.25, &w), RFBI_OK);
    assert_int_equal(stickslip_start(w, NULL, v0, a0, 0), RFBI_OK);
    assert_int_equal(stickslip_step(w, a0, a1), RFBI_OK);
    const stickslip_segment *sg;
    assert_true(stickslip_segments(w, &sg) >= 1);
    assert_int_equal(sg[0].phase, STICKSLIP_SLIP);
    const size_t Kw = stickslip_order(w), ns = 4;
    const double l[4] = {0.3, -1.1, 0.7, 0.2}, la = 0.4, lf = 0.25;
    double R[41 * 4], RT[41 * 4], Rb[41], Rf[41], p1[41], p2[41];
    assert_true(Kw + 1 <= 41);
    stickslip_rows(w, sg[0].phase, l, Kw, R, Rb, Rf);
    stickslip_rows_cols(w, R, RT);
    stickslip_fseries(w, &sg[0], R, Rb, Rf, la, lf, p1);
    stickslip_fseries_cols(w, &sg[0], RT, Rb, Rf, la, lf, p2);
    assert_memory_equal(p1, p2, (Kw + 1) * sizeof *p1);
    size_t Ks = 0;
    const double *c = stickslip_series(w, 0, &Ks);
    assert_non_null(c);
    for (int q = 1; q <= 4; q *= 2) {
        const double tau = sg[0].len * (double)q / 4.0;
        double x[4], scale = 0.0, ys = la * (sg[0].a0 + sg[0].s * tau) + sg[0].dir * lf;
        for (size_t i = 0; i < ns; i++) {
            x[i] = c[Ks * ns + i];
            for (size_t k = Ks; k-- > 0;)
                x[i] = x[i] * tau + c[k * ns + i];
            ys += l[i] * x[i];
            scale += fabs(l[i] * x[i]);
        }
        scale += fabs(la * (sg[0].a0 + sg[0].s * tau)) + fabs(lf);
        const double yr = poly_eval(p1, Kw, tau);
        print_message("tau = %.4f: rows %.17g, the state's %.17g (%.1e of the scale)\n", tau, yr,
                      ys, fabs(yr - ys) / scale);
        /* two sums of some twenty terms each rounded: a few units of the
           scale's last place */
        assert_true(fabs(yr - ys) <= 64.0 * DBL_EPSILON * scale);
    }
    stickslip_free(w);
}

/* The building's stepper (N = 5, set A, mu' = 0.05) at El Centro's step cut
   into the substeps omega_max h needs; *sub receives their count. */
static stickslip *building_stepper(const record *el, model **mdl, size_t *sub)
{
    model_params p;
    model_params_default(&p);
    model_damping_set('A', p.n_stories, p.xi);
    double fcap;
    assert_int_equal(timehist_model_alloc(&p, 1, 0.05, mdl, &fcap), RFBI_OK);
    timehist_opts o;
    timehist_opts_default(&o);
    assert_int_equal(timehist_model_substeps(*mdl, fcap, el->dt, &o, sub), RFBI_OK);
    const model *m = *mdl;
    const stickslip_system s = {m->n, m->Ms, m->Cs, m->Ks, m->r, fcap};
    stickslip *w = NULL;
    assert_int_equal(stickslip_alloc(&s, el->dt / (double)*sub, &w), RFBI_OK);
    return w;
}

/* The largest difference of x and y in each half (q, then q'), relative to
   that half's largest |y|. */
static double halves_differ(const double *x, const double *y, size_t n)
{
    double worst = 0.0;
    for (size_t h = 0; h < 2; h++) {
        double d = 0.0, big = 0.0;
        for (size_t i = h * n; i < (h + 1) * n; i++) {
            d = fmax(d, fabs(x[i] - y[i]));
            big = fmax(big, fabs(y[i]));
        }
        if (big > 0.0)
            worst = fmax(worst, d / big);
    }
    return worst;
}

static void test_the_series_map_and_the_recurrence_agree_inside_every_segment(void **state)
{
    (void)state;
    /* the building under El Centro: every segment of every step (those of
       the steps with transitions included) evaluated at its start, a third
       and its end on the map and on the recurrence; the two sum the same
       series in other orders (the map's coefficients from products made
       once, the recurrence's from K products in a row): within rounding's
       bound of each half's largest value */
    record *el = read_rec("elcentro-1940-NS.AT2", 0);
    model *m = NULL;
    size_t sub;
    stickslip *w = building_stepper(el, &m, &sub);
    const size_t n = m->n, ns = 2 * n;
    double xm[64], xr[64], worst = 0.0;
    assert_true(ns <= 64);
    size_t cut = 0;
    assert_int_equal(stickslip_start(w, NULL, NULL, el->acc[0], 0), RFBI_OK);
    for (size_t i = 0; i + 1 < el->n; i++)
        for (size_t k = 0; k < sub; k++) {
            const double d = el->acc[i + 1] - el->acc[i];
            assert_int_equal(stickslip_step(w, el->acc[i] + d * (double)k / (double)sub,
                                            el->acc[i] + d * (double)(k + 1) / (double)sub),
                             RFBI_OK);
            const stickslip_segment *sg;
            const size_t nseg = stickslip_segments(w, &sg);
            cut += nseg > 1;
            for (size_t j = 0; j < nseg; j++)
                for (int q = 0; q <= 3; q += 1 + (q == 1)) {
                    const double tau = sg[j].len * (double)q / 3.0;
                    stickslip_eval(w, j, tau, xm);
                    assert_int_equal(stickslip_map_set(w, 0), RFBI_OK);
                    stickslip_eval(w, j, tau, xr);
                    assert_int_equal(stickslip_map_set(w, 1), RFBI_OK);
                    worst = fmax(worst, halves_differ(xm, xr, n));
                }
        }
    print_message("%zu steps with transitions; map against recurrence: %.1e of a half's "
                  "largest |value|\n",
                  cut, worst);
    assert_true(cut > 100);
    /* (a coefficient takes about K ns = 19 x 12 = 228 rounded operations by
       either route, and the series some twelve terms at an event: 256 units
       of a half's last place, an empirical margin, the differences scaling
       with the base rather than with the result; measured 18) */
    assert_true(worst <= 256.0 * DBL_EPSILON);
    stickslip_free(w);
    model_free(m);
    record_free(el);
}

static void test_a_run_on_the_map_is_the_run_on_the_recurrence_to_rounding(void **state)
{
    (void)state;
    /* the same record through two steppers, one evaluating on the map (the
       events' states and the steps after them) and one on the recurrence:
       the same transitions, the end states within rounding's growth over
       5000 steps (measured 7e-15; each event's state back from its
       segment's end, the map's other base, is in it) */
    record *el = read_rec("elcentro-1940-NS.AT2", 0);
    model *m = NULL, *m2 = NULL;
    size_t sub, sub2;
    stickslip *a = building_stepper(el, &m, &sub), *b = building_stepper(el, &m2, &sub2);
    assert_int_equal(stickslip_map_set(b, 0), RFBI_OK);
    stickslip *ws[2] = {a, b};
    for (int r = 0; r < 2; r++) {
        assert_int_equal(stickslip_start(ws[r], NULL, NULL, el->acc[0], 0), RFBI_OK);
        for (size_t i = 0; i + 1 < el->n; i++)
            for (size_t k = 0; k < sub; k++) {
                const double d = el->acc[i + 1] - el->acc[i];
                assert_int_equal(stickslip_step(ws[r], el->acc[i] + d * (double)k / (double)sub,
                                                el->acc[i] + d * (double)(k + 1) / (double)sub),
                                 RFBI_OK);
            }
    }
    stickslip_state sa, sb;
    stickslip_get(a, &sa);
    stickslip_get(b, &sb);
    const double dx = halves_differ(sa.x, sb.x, m->n);
    print_message("%zu / %zu transitions, slip %.12f / %.12f s, end states %.1e apart\n",
                  sa.transitions, sb.transitions, sa.slip_time, sb.slip_time, dx);
    assert_true(sa.transitions > 100);
    assert_int_equal(sa.transitions, sb.transitions);
    assert_true(fabs(sa.slip_time - sb.slip_time) <= 1e-12);
    assert_true(dx <= 1e-12);
    stickslip_free(a);
    stickslip_free(b);
    model_free(m);
    model_free(m2);
    record_free(el);
}

static void test_an_evaluation_after_a_step_is_not_the_last_steps_kept_product(void **state)
{
    (void)state;
    /* the map's product for a base is kept for the next evaluation on it:
       after a step (and on another segment of the same step) it must be
       made anew.  Each evaluation on the map, right after another on a
       different base, is the recurrence's to rounding; a kept stale product
       would give the other base's motion (off by the step's change) */
    record *el = read_rec("elcentro-1940-NS.AT2", 0);
    model *m = NULL;
    size_t sub;
    stickslip *w = building_stepper(el, &m, &sub);
    const size_t n = m->n;
    double xm[64], xr[64], worst = 0.0, moved = 0.0, last[64] = {0};
    size_t checked = 0;
    assert_int_equal(stickslip_start(w, NULL, NULL, el->acc[0], 0), RFBI_OK);
    for (size_t i = 0; i + 1 < 1000 && i + 1 < el->n; i++) {
        assert_int_equal(stickslip_step(w, el->acc[i], el->acc[i + 1]), RFBI_OK);
        const stickslip_segment *sg;
        const size_t nseg = stickslip_segments(w, &sg);
        for (size_t j = 0; j < nseg; j++) {
            /* half the segment, or of the step when it runs whole: a
               stale product would answer with the last step's motion */
            const double tau = 0.5 * fmin(sg[j].len, el->dt / (double)sub);
            stickslip_eval(w, j, tau, xm);
            /* (switching routes keeps what the map kept: the next
               evaluation on the map may find it) */
            assert_int_equal(stickslip_map_set(w, 0), RFBI_OK);
            stickslip_eval(w, j, tau, xr);
            assert_int_equal(stickslip_map_set(w, 1), RFBI_OK);
            worst = fmax(worst, halves_differ(xm, xr, n));
            moved += checked > 0 && halves_differ(last, xr, n) > 1e-9;
            memcpy(last, xr, 2 * n * sizeof *xr);
            checked++;
        }
    }
    print_message("%zu evaluations: map against recurrence %.1e; %.0f moved past 1e-9 from "
                  "the one before\n",
                  checked, worst, moved);
    assert_true(worst <= 256.0 * DBL_EPSILON);
    /* nearly every one moved far past the tolerance: a stale product could
       not pass */
    assert_true(moved >= 0.9 * (double)checked);
    stickslip_free(w);
    model_free(m);
    record_free(el);
}

static void test_a_system_too_large_for_the_map_runs_on_the_recurrence(void **state)
{
    (void)state;
    /* 60 masses in a chain: the map would take K 60 123 doubles a phase,
       past its 64 KiB for any K >= 2, so none is kept: the stepper refuses
       the map, and runs on the recurrence with its energy balance closed */
    enum { NB = 60 };
    double *M = calloc(NB * NB, sizeof *M), *K = calloc(NB * NB, sizeof *K),
           *C = calloc(NB * NB, sizeof *C), r[NB];
    for (size_t i = 0; i < NB; i++) {
        M[i + i * NB] = 1.0;
        K[i + i * NB] = i + 1 < NB ? 2.0 : 1.0;
        if (i + 1 < NB)
            K[i + (i + 1) * NB] = K[i + 1 + i * NB] = -1.0;
        r[i] = 1.0;
    }
    for (size_t i = 0; i < NB * NB; i++)
        C[i] = 0.02 * K[i];
    const stickslip_system s = {NB, M, C, K, r, 5.0};
    double wmax;
    assert_int_equal(stickslip_omega_max(&s, &wmax), RFBI_OK);
    stickslip *w = NULL;
    assert_int_equal(stickslip_alloc(&s, 0.5 / wmax, &w), RFBI_OK);
    assert_int_equal(stickslip_map_set(w, 1), RFBI_EINVAL);
    assert_int_equal(stickslip_map_set(w, 0), RFBI_OK);
    /* (energies tracked: their Gauss sums evaluate every segment inside, on
       the recurrence here, and the balance closes only if those states are
       the motion's) */
    assert_int_equal(stickslip_start(w, NULL, NULL, 0.0, 1), RFBI_OK);
    size_t cut = 0;
    for (int i = 0; i < 200; i++) {
        assert_int_equal(stickslip_step(w, 10.0 * sin(0.3 * i), 10.0 * sin(0.3 * (i + 1))),
                         RFBI_OK);
        const stickslip_segment *sg;
        cut += stickslip_segments(w, &sg) > 1;
    }
    stickslip_state st;
    stickslip_get(w, &st);
    double kin = 0.0, strain = 0.0;
    for (size_t i = 0; i < NB; i++) {
        kin += 0.5 * st.x[NB + i] * st.x[NB + i];
        for (size_t j = 0; j < NB; j++)
            strain += 0.5 * st.x[i] * K[i + j * NB] * st.x[j];
    }
    const double stored = kin + strain + st.e_visc + st.e_fric;
    print_message("%zu steps with transitions (%zu in all); E_in %.6e, stored and spent %.6e "
                  "(%.1e apart)\n",
                  cut, st.transitions, st.e_in, stored, fabs(st.e_in - stored) / st.e_in);
    assert_true(cut > 10);
    /* (the balance closes to 1.2e-14 for N = 5; sixty masses sum more
       terms: measured 1.8e-13, tolerance 1e-11) */
    assert_true(fabs(st.e_in - stored) <= 1e-11 * st.e_in);
    stickslip_free(w);
    assert_int_equal(stickslip_map_set(NULL, 0), RFBI_EINVAL);
    free(M);
    free(K);
    free(C);
}

static void test_bad_steps_are_refused(void **state)
{
    (void)state;
    double M[1] = {1.0}, C[1] = {0.0}, K[1] = {W * W}, r[1] = {1.0};
    const stickslip_system s = {1, M, C, K, r, 1.0};
    stickslip *w = NULL;
    /* omega h = 2 pi * 0.2 > 1: the series would not be summed to rounding */
    assert_int_equal(stickslip_alloc(&s, 0.2, &w), RFBI_EINVAL);
    assert_null(w);
    assert_int_equal(stickslip_alloc(&s, 0.0, &w), RFBI_EINVAL);
    const stickslip_system neg = {1, M, C, K, r, -1.0};
    assert_int_equal(stickslip_alloc(&neg, 0.01, &w), RFBI_EINVAL);
    assert_int_equal(stickslip_alloc(&s, 0.01, &w), RFBI_OK);
    assert_int_equal(stickslip_start(w, NULL, NULL, 0.0, 0), RFBI_OK);
    assert_int_equal(stickslip_step(w, NAN, 0.0), RFBI_EINVAL);
    stickslip_free(w);
    stickslip_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_forced_friction_oscillator_is_rk4_s_motion_to_1e_8),
        cmocka_unit_test(test_under_el_centro_and_sct_the_exact_step_is_rk4_s_to_1e_8),
        cmocka_unit_test(test_the_energy_balance_closes_to_rounding),
        cmocka_unit_test(test_a_step_that_slips_sticks_and_slips_again_is_resolved),
        cmocka_unit_test(test_a_step_response_peaks_at_the_closed_form_whatever_the_sampling),
        cmocka_unit_test(test_peaks_do_not_depend_on_the_substeps_or_the_output_sampling),
        cmocka_unit_test(test_a_short_stick_or_slip_inside_one_step_is_found),
        cmocka_unit_test(test_a_functionals_series_from_its_rows_is_the_states_projected),
        cmocka_unit_test(test_the_series_map_and_the_recurrence_agree_inside_every_segment),
        cmocka_unit_test(test_a_run_on_the_map_is_the_run_on_the_recurrence_to_rounding),
        cmocka_unit_test(test_an_evaluation_after_a_step_is_not_the_last_steps_kept_product),
        cmocka_unit_test(test_a_system_too_large_for_the_map_runs_on_the_recurrence),
        cmocka_unit_test(test_bad_steps_are_refused),
    };
    return cmocka_run_group_tests_name("stickslip", tests, NULL, NULL);
}
