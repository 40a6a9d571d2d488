/*
 * test_sbuf.c — the string builder: appends, growth past its first block,
 * doubles that round-trip, and the sticky error.
 */
#include "core/errors.h"
#include "core/sbuf.h"
#include "testutil.h"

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_appends_accumulate_and_grow),
        cmocka_unit_test(test_doubles_round_trip_exactly),
        cmocka_unit_test(test_the_first_error_sticks),
    };
    return cmocka_run_group_tests_name("sbuf", tests, NULL, NULL);
}
