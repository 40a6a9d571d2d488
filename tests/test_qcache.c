/*
 * test_qcache.c — the keyed result cache: a value comes back only for its
 * own key, an overwrite replaces it, the table grows past its first size
 * without losing entries, and a persisted entry is served to a new cache on
 * the same folder only when it is intact and was written by this program
 * (a changed build id or a damaged file is a miss, never a stale value).
 */
#include "core/qcache.h"
#include "core/errors.h"
#include "testutil.h"

#include <dirent.h>

static void test_a_value_comes_back_only_for_its_own_key(void **state)
{
    (void)state;
    qcache *c;
    assert_int_equal(qcache_alloc(NULL, &c), RFBI_OK);
    const double v[3] = {1.5, -2.25, 1e-300};
    size_t n = 99;
    assert_null(qcache_get(c, "sigma Ts=0.5", &n));
    assert_int_equal(n, 0);
    assert_int_equal(qcache_put(c, "sigma Ts=0.5", v, 3), RFBI_OK);
    const double *g = qcache_get(c, "sigma Ts=0.5", &n);
    assert_non_null(g);
    assert_int_equal(n, 3);
    assert_memory_equal(g, v, sizeof v);
    assert_null(qcache_get(c, "sigma Ts=0.50", &n));
    assert_null(qcache_get(c, "sigma Ts=0.5 ", &n));
    const double w = 7.0;
    assert_int_equal(qcache_put(c, "sigma Ts=0.5", &w, 1), RFBI_OK);
    g = qcache_get(c, "sigma Ts=0.5", &n);
    assert_int_equal(n, 1);
    assert_true(g[0] == 7.0);
    size_t hits, misses;
    qcache_counts(c, &hits, &misses);
    assert_int_equal(hits, 2);
    assert_int_equal(misses, 3);
    qcache_free(c);
    qcache_free(NULL);
}

static void test_the_table_grows_without_losing_entries(void **state)
{
    (void)state;
    qcache *c;
    assert_int_equal(qcache_alloc(NULL, &c), RFBI_OK);
    char key[64];
    for (int i = 0; i < 5000; i++) {
        snprintf(key, sizeof key, "k%d", i);
        const double v = i;
        assert_int_equal(qcache_put(c, key, &v, 1), RFBI_OK);
    }
    for (int i = 0; i < 5000; i++) {
        snprintf(key, sizeof key, "k%d", i);
        size_t n;
        const double *g = qcache_get(c, key, &n);
        assert_non_null(g);
        assert_true(g[0] == (double)i);
    }
    qcache_free(c);
}

/* The one entry file in dir. */
static void entry_file(const char *dir, char *path, size_t size)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    path[0] = '\0';
    for (struct dirent *e = readdir(d); e; e = readdir(d))
        if (strstr(e->d_name, ".q"))
            snprintf(path, size, "%s/%s", dir, e->d_name);
    closedir(d);
    assert_true(path[0] != '\0');
}

static void test_a_persisted_entry_is_served_only_when_intact_and_ours(void **state)
{
    (void)state;
    char dir[] = "/tmp/rfbi-qcache-XXXXXX";
    assert_non_null(mkdtemp(dir));
    qcache *a, *b;
    assert_int_equal(qcache_alloc(dir, &a), RFBI_OK);
    const double v[2] = {0.1, 3.0e-7};
    assert_int_equal(qcache_put(a, "mc N=5 Ts=0.5", v, 2), RFBI_OK);
    qcache_free(a);
    /* a new cache on the same folder: the same bits, exactly */
    assert_int_equal(qcache_alloc(dir, &b), RFBI_OK);
    size_t n;
    const double *g = qcache_get(b, "mc N=5 Ts=0.5", &n);
    assert_non_null(g);
    assert_int_equal(n, 2);
    assert_memory_equal(g, v, sizeof v);
    assert_null(qcache_get(b, "mc N=5 Ts=0.6", &n));
    qcache_free(b);
    /* another program's entry (its build id changed): a miss */
    char path[1024];
    entry_file(dir, path, sizeof path);
    FILE *fp = fopen(path, "r+b");
    assert_non_null(fp);
    const int first = fgetc(fp);
    fseek(fp, 0, SEEK_SET);
    fputc(first == '0' ? '1' : '0', fp);
    fclose(fp);
    assert_int_equal(qcache_alloc(dir, &b), RFBI_OK);
    assert_null(qcache_get(b, "mc N=5 Ts=0.5", &n));
    /* rewritten, then cut short: a miss too */
    assert_int_equal(qcache_put(b, "mc N=5 Ts=0.5", v, 2), RFBI_OK);
    qcache_free(b);
    entry_file(dir, path, sizeof path);
    assert_int_equal(truncate(path, 30), 0);
    assert_int_equal(qcache_alloc(dir, &b), RFBI_OK);
    assert_null(qcache_get(b, "mc N=5 Ts=0.5", &n));
    qcache_free(b);
    char cmd[1100];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_value_comes_back_only_for_its_own_key),
        cmocka_unit_test(test_the_table_grows_without_losing_entries),
        cmocka_unit_test(test_a_persisted_entry_is_served_only_when_intact_and_ours),
    };
    return cmocka_run_group_tests_name("qcache", tests, NULL, NULL);
}
