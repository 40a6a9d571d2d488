/*
 * test_pool.c — the thread pool: every item runs exactly once whatever the
 * thread count; after a failure the lowest failing item and its status are
 * reported, the same for any count, and every item below it has run; the
 * progress count rises by one at a time to the number of items; the thread
 * count is clamped to the items and to POOL_THREADS_MAX.
 */
#include "core/errors.h"
#include "core/pool.h"
#include "testutil.h"

#include <pthread.h>

typedef struct {
    int *runs;           /* [items] */
    size_t fail_from;    /* items >= this fail (items: none) */
    size_t fail_also;    /* and this one */
    pthread_mutex_t lock;
    size_t last_done, calls;
    int monotone;
} job_ctx;

static int task(void *ctx, void *ws, size_t i)
{
    job_ctx *c = ctx;
    (void)ws;
    pthread_mutex_lock(&c->lock);
    c->runs[i]++;
    pthread_mutex_unlock(&c->lock);
    if (i >= c->fail_from || i == c->fail_also)
        return i == c->fail_also ? RFBI_ESING : RFBI_ENOCONV;
    return RFBI_OK;
}

static void progress(void *ctx, size_t done, size_t total)
{
    job_ctx *c = ctx;
    (void)total;
    c->monotone = c->monotone && done == c->last_done + 1;
    c->last_done = done;
    c->calls++;
}

static void test_every_item_runs_exactly_once_whatever_the_thread_count(void **state)
{
    (void)state;
    enum { N = 1000 };
    for (size_t nt = 1; nt <= 8; nt++) {
        job_ctx c = {calloc(N, sizeof(int)), N, N, PTHREAD_MUTEX_INITIALIZER, 0, 0, 1};
        const pool_job j = {pool_threads(nt, N), N, task, &c, NULL, progress};
        assert_int_equal(pool_run(&j, NULL), RFBI_OK);
        for (size_t i = 0; i < N; i++)
            assert_int_equal(c.runs[i], 1);
        assert_true(c.monotone);
        assert_int_equal(c.calls, N);
        assert_int_equal(c.last_done, N);
        free(c.runs);
    }
}

static void test_the_lowest_failure_is_reported_for_any_thread_count(void **state)
{
    (void)state;
    enum { N = 400 };
    for (size_t nt = 1; nt <= 6; nt++) {
        job_ctx c = {calloc(N, sizeof(int)), 250, 137, PTHREAD_MUTEX_INITIALIZER, 0, 0, 1};
        const pool_job j = {pool_threads(nt, N), N, task, &c, NULL, NULL};
        size_t bad = 0;
        assert_int_equal(pool_run(&j, &bad), RFBI_ESING);
        assert_int_equal(bad, 137);
        for (size_t i = 0; i < 137; i++)
            assert_int_equal(c.runs[i], 1);
        free(c.runs);
    }
}

static void test_the_thread_count_is_clamped(void **state)
{
    (void)state;
    assert_int_equal(pool_threads(4, 2), 2);
    assert_int_equal(pool_threads(1000, 5000), POOL_THREADS_MAX);
    assert_int_equal(pool_threads(3, 0), 1);
    assert_true(pool_threads(0, 1000) >= 1);
    const pool_job none = {1, 0, task, NULL, NULL, NULL};
    assert_int_equal(pool_run(&none, NULL), RFBI_OK);
    const pool_job bad = {0, 10, task, NULL, NULL, NULL};
    assert_int_equal(pool_run(&bad, NULL), RFBI_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_item_runs_exactly_once_whatever_the_thread_count),
        cmocka_unit_test(test_the_lowest_failure_is_reported_for_any_thread_count),
        cmocka_unit_test(test_the_thread_count_is_clamped),
    };
    return cmocka_run_group_tests_name("pool", tests, NULL, NULL);
}
