/*
 * test_sbuf.c — the string builder: appends, growth past its first block,
 * doubles that round-trip, and the sticky error.
 */
#include "core/errors.h"
#include "core/sbuf.h"
#include "testutil.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static void test_appends_accumulate_and_grow(void **state)
{
    (void)state;
    sbuf sb;
    sbuf_init(&sb);
    assert_string_equal(sbuf_text(&sb), "");
    for (int i = 0; i < 1000; i++)
        sbuf_printf(&sb, "%d,", i);
    assert_int_equal(sbuf_status(&sb), RFBI_OK);
    assert_true(strncmp(sbuf_text(&sb), "0,1,2,", 6) == 0);
    assert_non_null(strstr(sbuf_text(&sb), ",999,"));
    sbuf_free(&sb);
    sbuf_free(NULL);
}

static void test_doubles_round_trip_exactly(void **state)
{
    (void)state;
    const double xs[] = {0.1, 1.0 / 3.0, 6.02214076e23, 5e-324, -2.5};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        sbuf sb;
        sbuf_init(&sb);
        sbuf_double(&sb, xs[i]);
        assert_true(strtod(sbuf_text(&sb), NULL) == xs[i]);
        sbuf_free(&sb);
    }
}

static void test_the_first_error_sticks(void **state)
{
    (void)state;
    sbuf sb;
    sbuf_init(&sb);
    sbuf_puts(&sb, "kept");
    sb.status = RFBI_ENOMEM; /* as after a failed allocation */
    assert_int_equal(sbuf_puts(&sb, " dropped"), RFBI_ENOMEM);
    assert_int_equal(sbuf_printf(&sb, "%d", 5), RFBI_ENOMEM);
    assert_string_equal(sbuf_text(&sb), "kept");
    sbuf_free(&sb);
}

/* xorshift64 (Marsaglia 2003), fixed seed: the test's own numbers */
static uint64_t xs_next(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* sbuf_sci(x, p) against snprintf's "%.*e", byte for byte */
static int sci_matches(double x, int p)
{
    char want[64];
    snprintf(want, sizeof want, "%.*e", p, x);
    sbuf sb;
    sbuf_init(&sb);
    sbuf_sci(&sb, x, p);
    const int ok = strcmp(sbuf_text(&sb), want) == 0;
    if (!ok)
        fprintf(stderr, "sbuf_sci(%a, %d) gave %s, printf %s\n", x, p, sbuf_text(&sb), want);
    sbuf_free(&sb);
    return ok;
}

static void test_sci_prints_the_bytes_printf_prints(void **state)
{
    (void)state;
    /* the reference is the C library's own correctly rounded %.*e: 200 000
       doubles of every kind (any bit pattern; 2^-140 .. 2^33 scaled
       integers; decimals of ten digits; values half an ulp of the eleventh
       digit off a decimal, where rounding is decided by the last bits;
       binary halves and quarters, which are exact ties) at p = 10 (the CLI's),
       both signs, and at every p from 1 to 15; then the edges: exact ties
       both ways, the fast path's range ends, powers of ten, the smallest and
       largest doubles, and each one's neighbours */
    uint64_t s = 88172645463325252ULL;
    int bad = 0;
    for (long i = 0; i < 200000 && bad < 5; i++) {
        double x;
        const uint64_t b = xs_next(&s);
        switch (i % 5) {
        case 0:
            memcpy(&x, &b, sizeof x);
            break;
        case 1:
            x = ldexp((double)(b >> 11), (int)(xs_next(&s) % 120) - 140);
            break;
        case 2:
            x = (double)(int64_t)(b % 2000000001ULL) * 1e-10;
            break;
        case 3:
            x = ((double)(b % 100000000000ULL) + 0.5) *
                pow(10.0, (double)((int)(xs_next(&s) % 30) - 20));
            break;
        default:
            x = (double)(b % 1000000000000ULL) / 8.0;
            break;
        }
        bad += !sci_matches(x, 10) + !sci_matches(-x, 10) + !sci_matches(x, 1 + (int)(i % 15));
    }
    const double edge[] = {12345678901.5, 12345678902.5, 123456789012.5, 0.5, 1.5, 2.5,
                           9.99999999995, 9.999999999949999, 1e-9, 1e-10, 9.9999999999e-10,
                           99999999999.5, 1e11, 9007199254740992.0, 4503599627370495.5,
                           5e-324, 1.7976931348623157e308, 0.1, 0.3, 0.0, -0.0, INFINITY,
                           NAN};
    for (size_t i = 0; i < sizeof edge / sizeof *edge; i++)
        for (int p = 0; p <= 16; p++)
            bad += !sci_matches(edge[i], p) + !sci_matches(-edge[i], p) +
                   !sci_matches(nextafter(edge[i], 0.0), p) +
                   !sci_matches(nextafter(edge[i], INFINITY), p);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_appends_accumulate_and_grow),
        cmocka_unit_test(test_doubles_round_trip_exactly),
        cmocka_unit_test(test_the_first_error_sticks),
        cmocka_unit_test(test_sci_prints_the_bytes_printf_prints),
    };
    return cmocka_run_group_tests_name("sbuf", tests, NULL, NULL);
}
