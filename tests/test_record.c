/*
 * test_record.c — recorded accelerations: the three records of
 * ../shared/data/records (read where they are; RFBI_RECORDS overrides the
 * folder) give the counts, steps and peaks their README states (PGA to its
 * three printed digits, times to the step); malformed files (no header,
 * wrong counts, a non-number, an empty file, a non-uniform step, a missing
 * column) are refused with the line and the reason; units.
 */
#include "nonlinear/record.h"
#include "core/errors.h"
#include "testutil.h"

static char err[512];

static const char *rec_path(const char *name)
{
    static char p[512];
    const char *dir = getenv("RFBI_RECORDS");
    snprintf(p, sizeof p, "%s/%s", dir ? dir : "../shared/data/records", name);
    return p;
}

static void expect(const char *name, record_format fmt, size_t col, size_t n, double dt,
                   double pga_g, double t_pga)
{
    record *r;
    int line;
    if (record_read(rec_path(name), fmt, col, 0.0, &r, &line, err, sizeof err) != RFBI_OK)
        fail_msg("%s:%d: %s", rec_path(name), line, err);
    assert_int_equal(r->n, n);
    assert_rel(r->dt, dt, 1e-12, "dt");
    /* the README prints the PGA to three digits of g */
    assert_true(fabs(r->pga / RFBI_G - pga_g) <= 0.0005 + 1e-12);
    assert_true(fabs(r->t_pga - t_pga) <= 0.5 * dt + 0.05); /* printed to 0.01 s (SCT: 0.1 s) */
    record_free(r);
}

static void test_the_shared_records_match_their_readme(void **state)
{
    (void)state;
    expect("elcentro-1940-NS.AT2", RECORD_AUTO, 0, 1559, 0.02, 0.319, 2.02);
    expect("elcentro-1940-NS-full.dat", RECORD_AUTO, 2, 2688, 0.02, 0.349, 2.12);
    expect("sct-1985-09-19.txt", RECORD_COLUMNS, 3, 8171, 0.02, 0.171, 58.1);
}

static const char *tmp(const char *suffix, const char *text)
{
    static char p[64];
    snprintf(p, sizeof p, "/tmp/rfbi-rec-test%s", suffix);
    FILE *fp = fopen(p, "w");
    fputs(text, fp);
    fclose(fp);
    return p;
}

static void bad(const char *suffix, const char *text, size_t col, int want_line, const char *needle)
{
    record *r = NULL;
    int line = -1;
    const char *p = tmp(suffix, text);
    const int st = record_read(p, RECORD_AUTO, col, 0.0, &r, &line, err, sizeof err);
    if (st != RFBI_EFORMAT || line != want_line || !strstr(err, needle))
        fail_msg("status %d, line %d (want %d), '%s' (want '%s')", st, line, want_line, err, needle);
    assert_null(r);
    unlink(p);
}

static void test_malformed_records_are_refused_with_line_and_reason(void **state)
{
    (void)state;
    bad(".AT2", "title\nmore\n", 0, 3, "header");
    bad(".AT2", "", 0, 1, "empty");
    bad(".AT2", "a\nb\nc\nNPTS is missing\n1 2 3\n", 0, 4, "NPTS");
    bad(".AT2", "a\nb\nc\nNPTS=  4, DT= .02 SEC\n0.1 0.2 0.3\n", 0, 0, "3 values but NPTS = 4");
    bad(".AT2", "a\nb\nc\nNPTS=  2, DT= .02 SEC\n0.1 0.2 0.3\n", 0, 5, "more values");
    bad(".AT2", "a\nb\nc\nNPTS=  3, DT= .02 SEC\n0.1 x 0.3\n", 0, 5, "not a number");
    bad(".txt", "", 0, 0, "no data");
    bad(".txt", "0.0 1\n0.1 2\n0.25 3\n0.3 4\n", 0, 3, "off the step");
    /* the line whose own step is off takes the blame, not the first */
    bad(".txt", "0 1\n.01 2\n.02 3\n.035 4\n", 0, 4, "off the step");
    bad(".txt", "0.0 1\n0.1 2 5\n", 0, 2, "columns");
    bad(".txt", "0.0 1\n0.1 2\n", 3, 1, "column 3");
    bad(".txt", "# comment\n0.0 1\n0.1 abc\n", 0, 3, "not a number");
    record *r;
    int line;
    assert_int_equal(record_read("/nonexistent/x.AT2", RECORD_AUTO, 0, 0.0, &r, &line, err,
                                 sizeof err),
                     RFBI_EIO);
}

static void test_units_convert_to_si(void **state)
{
    (void)state;
    double f;
    assert_int_equal(record_units("gal", &f), RFBI_OK);
    assert_true(f == 0.01);
    assert_int_equal(record_units("g", &f), RFBI_OK);
    assert_true(f == RFBI_G);
    assert_int_equal(record_units("furlongs", &f), RFBI_EINVAL);
    const char *p = tmp(".txt", "0 1\n0.5 -2\n1.0 3\n");
    record *r;
    int line;
    assert_int_equal(record_read(p, RECORD_COLUMNS, 2, 0.01, &r, &line, err, sizeof err), RFBI_OK);
    assert_true(r->n == 3 && r->dt == 0.5 && r->acc[2] == 0.03 && r->pga == 0.03);
    record_free(r);
    unlink(p);
}

static void test_long_lines_nul_bytes_overflows_and_sizes_are_refused_never_misread(void **state)
{
    (void)state;
    /* 1,000 values on one AT2 line (about 9,000 characters): refused as a
       whole, never split mid-number into a wrong value */
    static char text[16000];
    int n = snprintf(text, sizeof text, "a\nb\nc\nNPTS= 1001, DT= .01 SEC\n");
    for (int i = 0; i < 1000; i++)
        n += snprintf(text + n, sizeof text - (size_t)n, " %.6f", 0.000123 * (i % 7));
    snprintf(text + n, sizeof text - (size_t)n, "\n0.5\n");
    bad(".AT2", text, 0, 5, "longer than 4095 characters");
    /* a line of exactly the limit is read */
    n = snprintf(text, sizeof text, "a\nb\nc\nNPTS= 3, DT= .01 SEC\n0.1 0.2 0.3");
    memset(text + n, ' ', 4095 - 11);
    snprintf(text + n + 4095 - 11, 8, "\n");
    record *r = NULL;
    int line = 0;
    assert_int_equal(record_read(tmp(".AT2", text), RECORD_AUTO, 0, 0.0, &r, &line, err,
                                 sizeof err),
                     RFBI_OK);
    assert_int_equal(r->n, 3);
    record_free(r);
    /* a value that overflows once scaled from g */
    bad(".AT2", "a\nb\nc\nNPTS= 2, DT= .01 SEC\n0.1\n1.7e308\n", 0, 6, "overflows a double");
    /* issue #27's reproducers, each refused at the reader (they gave -nan
       in timehist's output, or dt = inf): a subnormal DT, values near 1e200
       (finite, but no acceleration: above RECORD_ACC_MAX), a time column at
       +-1.7e308, an NPTS beyond a long (shown as written, not as LONG_MAX) */
    bad(".AT2", "a\nb\nc\nNPTS= 2, DT= 1e-315 SEC\n0.1 0.2\n", 0, 4, "DT = 1e-315 s is outside");
    bad(".AT2", "a\nb\nc\nNPTS= 2, DT= 5 SEC\n0.1 0.2\n", 0, 4, "outside 1e-05..1 s");
    bad(".txt", "0 1e200\n0.01 1e306\n", 0, 1, "above the limit of 1000 m/s^2");
    bad(".txt", "0 0.1\n1.7e308 0.1\n", 0, 0, "the time step 1.7e+308 s is outside");
    bad(".txt", "0 0.1\n1.7e308 0.1\n-1.7e308 0\n", 0, 3, "time does not increase");
    bad(".AT2", "a\nb\nc\nNPTS= 99999999999999999999999, DT= .02 SEC\n0.1\n", 0, 4,
        "NPTS = 99999999999999999999999: more than");
    /* 100 g in the record's units of g is the limit, read; just above it is not */
    bad(".AT2", "a\nb\nc\nNPTS= 2, DT= .01 SEC\n0.1\n102\n", 0, 6, "are the units right?");
    /* more points than the limit: refused at the header, before any is read */
    bad(".AT2", "a\nb\nc\nNPTS= 1000001, DT= .01 SEC\n0.1\n", 0, 4, "the limit");
    /* a NUL byte (the rest would be lost to C strings) */
    const char nul[] = "0 1\n0.1 2\n0.2\0 9\n0.3 4\n";
    char p[] = "/tmp/rfbi-rec-nul-XXXXXX";
    const int fd = mkstemp(p);
    assert_int_equal(write(fd, nul, sizeof nul - 1), (ssize_t)(sizeof nul - 1));
    close(fd);
    assert_int_equal(record_read(p, RECORD_COLUMNS, 2, 0.0, &r, &line, err, sizeof err),
                     RFBI_EFORMAT);
    assert_int_equal(line, 3);
    assert_non_null(strstr(err, "NUL"));
    unlink(p);
    /* a folder is no record */
    assert_int_equal(record_read("/tmp", RECORD_COLUMNS, 2, 0.0, &r, &line, err, sizeof err),
                     RFBI_EIO);
    assert_non_null(strstr(err, "folder"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_shared_records_match_their_readme),
        cmocka_unit_test(test_malformed_records_are_refused_with_line_and_reason),
        cmocka_unit_test(test_long_lines_nul_bytes_overflows_and_sizes_are_refused_never_misread),
        cmocka_unit_test(test_units_convert_to_si),
    };
    return cmocka_run_group_tests_name("record", tests, NULL, NULL);
}
