/*
 * test_inifile.c — the INI grammar: lines up to the limit reach the handler
 * whole, with their line numbers (a long comment does not shift them); a
 * longer line, a NUL byte and "KEY : VALUE" are refused naming their line;
 * a comment after a value is part of the value; a continuation line is
 * malformed.
 */
#include "core/errors.h"
#include "input/inifile.h"
#include "testutil.h"

typedef struct {
    inifile_reader rd;
    int calls, bad_line;
    char last[INIFILE_LINE_MAX + 1];
    int last_line;
    char err[256];
} ctx;

static int handler(void *user, const char *section, const char *name, const char *value)
{
    ctx *c = user;
    (void)section;
    if (!inifile_line_ok(&c->rd, c->err, sizeof c->err)) {
        c->bad_line = c->rd.line;
        return 0;
    }
    c->calls++;
    snprintf(c->last, sizeof c->last, "%s=%s", name, value);
    c->last_line = c->rd.line;
    return 1;
}

/* Parse text; returns inifile_parse's result, c filled. */
static int parse(const char *text, size_t n, ctx *c)
{
    memset(c, 0, sizeof *c);
    FILE *fp = fmemopen((void *)text, n, "r");
    assert_non_null(fp);
    c->rd.fp = fp;
    const int r = inifile_parse(&c->rd, handler, c, c->err, sizeof c->err);
    fclose(fp);
    return r;
}

static void test_lines_up_to_the_limit_reach_the_handler_whole(void **state)
{
    (void)state;
    static char text[3 * INIFILE_LINE_MAX];
    static ctx c;
    /* a 4095-character value line after a 252-character comment */
    int n = snprintf(text, sizeof text, "#%0252d\nrecords = ", 0);
    memset(text + n, 'a', INIFILE_LINE_MAX - 10);
    n += INIFILE_LINE_MAX - 10;
    n += snprintf(text + n, sizeof text - (size_t)n, "\nTs = 0.7\n");
    assert_int_equal(parse(text, (size_t)n, &c), 0);
    assert_int_equal(c.calls, 2);
    assert_int_equal(c.last_line, 3);
    assert_string_equal(c.last, "Ts=0.7");
}

static void test_what_the_grammar_does_not_allow_is_refused_at_its_line(void **state)
{
    (void)state;
    static char text[3 * INIFILE_LINE_MAX];
    static ctx c;
    int n = snprintf(text, sizeof text, "Ts = 1\n#");
    memset(text + n, 'x', INIFILE_LINE_MAX + 1);
    n += INIFILE_LINE_MAX + 1;
    assert_int_equal(parse(text, (size_t)n, &c), 2);
    assert_non_null(strstr(c.err, "longer than 4095"));
    const char nul[] = "Ts = 1\nTb = 2\nxi\0 = A\n";
    assert_int_equal(parse(nul, sizeof nul - 1, &c), 3);
    assert_non_null(strstr(c.err, "NUL"));
    const char colon[] = "Ts = 1\nTb : 2\n";
    parse(colon, sizeof colon - 1, &c);
    assert_int_equal(c.bad_line, 2);
    assert_non_null(strstr(c.err, "'='"));
    const char inl[] = "Ts = 1 ; a comment\n";
    assert_int_equal(parse(inl, sizeof inl - 1, &c), 0);
    assert_string_equal(c.last, "Ts=1 ; a comment");
    const char cont[] = "Ts = 1\n  2\n";
    assert_int_equal(parse(cont, sizeof cont - 1, &c), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lines_up_to_the_limit_reach_the_handler_whole),
        cmocka_unit_test(test_what_the_grammar_does_not_allow_is_refused_at_its_line),
    };
    return cmocka_run_group_tests_name("inifile", tests, NULL, NULL);
}
