/*
 * test_nlstats.c — the cached nonlinear statistics: a record's peaks are
 * the continuous peaks of the stick-slip history computed directly, and
 * never below the largest |x| at the record's points; a second
 * request is served from the cache, bit for bit; a change of any option
 * (the record's substeps, the Monte Carlo's seed or sample count, the
 * problem) is a different entry, never the cached one; the Monte Carlo
 * vector holds the linearization's sigma of the same problem.
 */
#include "core/errors.h"
#include "core/qcache.h"
#include "nonlinear/nlstats.h"
#include "nonlinear/timehist.h"
#include "testutil.h"

#include <float.h>
#include "testengine.h"

static const char *rec_path(void)
{
    const char *dir = getenv("RFBI_RECORDS");
    static char path[512];
    snprintf(path, sizeof path, "%s/elcentro-1940-NS.AT2", dir ? dir : "../shared/data/records");
    return path;
}

static problem a_problem(double mu)
{
    problem p = test_problem_default();
    p.have_mu = 1;
    p.mu = mu;
    return p;
}

static void test_record_peaks_are_the_history_s_and_a_second_request_is_cached(void **state)
{
    (void)state;
    record *rec = NULL;
    int line = 0;
    char err[512];
    if (record_read(rec_path(), RECORD_AUTO, 0, RFBI_G, &rec, &line, err, sizeof err) != RFBI_OK)
        fail_msg("%s: %s", rec_path(), err);
    engine *e;
    qcache *qc;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    assert_int_equal(qcache_alloc(NULL, &qc), RFBI_OK);
    const problem p = a_problem(0.05);
    const double *v = NULL, *w = NULL, *u = NULL;
    size_t nq = 0, nq2 = 0;
    timehist_opts to, to8;
    timehist_opts_default(&to);
    to8 = to;
    to8.substeps = 8;
    assert_int_equal(nlstats_record(e, &p, rec, "elcentro", &to, qc, &v, &nq), RFBI_OK);
    assert_int_equal(nq, model_nq(5, MODEL_BASE_ISOLATED));
    /* the peaks, directly */
    model *m = NULL;
    double fcap;
    assert_int_equal(timehist_model_alloc(&p.model, 1, 0.05, &m, &fcap), RFBI_OK);
    double *x = malloc(rec->n * m->nq * sizeof *x), *peak = malloc(m->nq * sizeof *peak);
    timehist_summary sum = {.peak = peak};
    assert_int_equal(timehist_model_run(m, fcap, rec->acc, rec->n, rec->dt, &to, x, NULL, NULL,
                                        &sum),
                     RFBI_OK);
    for (size_t k = 0; k < nq; k++) {
        double pk = 0.0;
        for (size_t i = 0; i < rec->n; i++)
            pk = fmax(pk, fabs(x[i * m->nq + k]));
        assert_true(v[NLSTATS_REC_PER * k + NLSTATS_REC_PEAK] == peak[k]);
        assert_true(peak[k] >= pk);
    }
    assert_true(v[NLSTATS_REC_PGA(nq)] == rec->pga);
    /* served again: the same entry */
    size_t hits0, misses0, hits1, misses1;
    qcache_counts(qc, &hits0, &misses0);
    assert_int_equal(nlstats_record(e, &p, rec, "elcentro", &to, qc, &w, &nq2), RFBI_OK);
    qcache_counts(qc, &hits1, &misses1);
    assert_int_equal(hits1, hits0 + 1);
    assert_ptr_equal(w, v);
    /* another substep count, another friction: other entries */
    assert_int_equal(nlstats_record(e, &p, rec, "elcentro", &to8, qc, &u, &nq2), RFBI_OK);
    assert_ptr_not_equal(u, v);
    const problem p2 = a_problem(0.08);
    assert_int_equal(nlstats_record(e, &p2, rec, "elcentro", &to, qc, &u, &nq2), RFBI_OK);
    assert_true(u[NLSTATS_REC_PEAK] != v[NLSTATS_REC_PEAK]);
    free(x);
    free(peak);
    model_free(m);
    record_free(rec);
    qcache_free(qc);
    engine_free(e);
}

static void test_a_monte_carlo_entry_is_keyed_by_every_option_that_changes_it(void **state)
{
    (void)state;
    engine *e;
    qcache *qc;
    assert_int_equal(engine_alloc(&e), RFBI_OK);
    assert_int_equal(qcache_alloc(NULL, &qc), RFBI_OK);
    const problem p = a_problem(0.05);
    montecarlo_opts o;
    montecarlo_opts_default(&o);
    o.samples = 12;
    o.duration = 4.0;
    const double *v, *w;
    size_t nq;
    assert_int_equal(nlstats_mc(e, &p, &o, qc, &v, &nq), RFBI_OK);
    const double mc = v[NLSTATS_MC_SIGMA], el = v[NLSTATS_MC_EL];
    /* the EL sigma is the engine's for the same problem */
    double *sigma = malloc(nq * sizeof *sigma);
    engine_result r;
    assert_int_equal(engine_sigma(e, &p, &r, sigma), RFBI_OK);
    assert_true(el == sigma[0]);
    /* the thread count is no part of the key: served */
    o.threads = 1;
    assert_int_equal(nlstats_mc(e, &p, &o, qc, &w, &nq), RFBI_OK);
    assert_ptr_equal(w, v);
    /* another seed, another sample count: computed anew, and different */
    o.seed = 7;
    assert_int_equal(nlstats_mc(e, &p, &o, qc, &w, &nq), RFBI_OK);
    assert_true(w[NLSTATS_MC_SIGMA] != mc);
    o.seed = 1;
    o.samples = 13;
    assert_int_equal(nlstats_mc(e, &p, &o, qc, &w, &nq), RFBI_OK);
    assert_true(w[NLSTATS_MC_SIGMA] != mc);
    free(sigma);
    qcache_free(qc);
    engine_free(e);
}

static void test_a_base_that_neither_model_moves_has_no_linearization_error(void **state)
{
    (void)state;
    double o[NLSTATS_MC_PER] = {0};
    double x = -5.0;
    /* both sigma 0: the friction never yields, the locked linearization is exact */
    assert_int_equal(nlstats_mc_stat(o, "elerr", &x), RFBI_OK);
    assert_true(x == 0.0);
    assert_int_equal(nlstats_mc_stat(o, "rel", &x), RFBI_OK);
    assert_true(x == 0.0);
    /* a locked linearization of a base that moves: -1, the form that stays finite */
    o[NLSTATS_MC_SIGMA] = 2e-3;
    o[NLSTATS_MC_LO] = 1e-3;
    o[NLSTATS_MC_HI] = 4e-3;
    assert_int_equal(nlstats_mc_stat(o, "elerr", &x), RFBI_OK);
    assert_true(x == -1.0);
    o[NLSTATS_MC_EL] = 3e-3;
    assert_int_equal(nlstats_mc_stat(o, "elerr", &x), RFBI_OK);
    assert_true(fabs(x - 0.5) <= 4 * DBL_EPSILON);
    /* its interval through sigma's: el / hi - 1 to el / lo - 1 */
    assert_int_equal(nlstats_mc_stat(o, "elerr_lo", &x), RFBI_OK);
    assert_true(fabs(x + 0.25) <= 4 * DBL_EPSILON);
    assert_int_equal(nlstats_mc_stat(o, "elerr_hi", &x), RFBI_OK);
    assert_true(fabs(x - 2.0) <= 4 * DBL_EPSILON);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_record_peaks_are_the_history_s_and_a_second_request_is_cached),
        cmocka_unit_test(test_a_monte_carlo_entry_is_keyed_by_every_option_that_changes_it),
        cmocka_unit_test(test_a_base_that_neither_model_moves_has_no_linearization_error),
    };
    return cmocka_run_group_tests_name("nlstats", tests, NULL, NULL);
}
