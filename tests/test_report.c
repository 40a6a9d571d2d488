/*
 * test_report.c — the template engine (placeholders filled in both
 * formats; unknown, empty and unterminated placeholders refused with the
 * template line; tables in both formats), and the report as `make report`
 * built it: every figure it references exists, no placeholder is left, the
 * PDF has pages, a number in it equals `rfbi sigma` for that configuration,
 * and a second `make report` recomputes nothing and leaves every data and
 * PNG file byte-identical.
 */
#include "report.h"
#include "rfbi.h"
#include "testutil.h"

#include <sys/stat.h>

static char err[512];

static void test_placeholders_are_filled_in_each_format(void **state)
{
    (void)state;
    report_vars *v;
    assert_int_equal(report_vars_alloc(&v), RFBI_OK);
    assert_int_equal(report_vars_set(v, "x", "md-x", "tex-x"), RFBI_OK);
    assert_int_equal(report_vars_setf(v, "n", "%d", 42), RFBI_OK);
    sbuf a, b;
    sbuf_init(&a);
    sbuf_init(&b);
    assert_int_equal(report_fill(v, "a {{x}} b {{n}}\n", "t", REPORT_MD, &a, err, sizeof err), RFBI_OK);
    assert_int_equal(report_fill(v, "a {{x}} b {{n}}\n", "t", REPORT_TEX, &b, err, sizeof err), RFBI_OK);
    assert_string_equal(sbuf_text(&a), "a md-x b 42\n");
    assert_string_equal(sbuf_text(&b), "a tex-x b 42\n");
    sbuf_free(&a);
    sbuf_free(&b);
    report_vars_free(v);
}

static void expect_fill_error(const char *tmpl, const char *needle)
{
    report_vars *v;
    report_vars_alloc(&v);
    report_vars_set(v, "known", "k", NULL);
    report_vars_set(v, "empty", "", NULL);
    sbuf o;
    sbuf_init(&o);
    assert_int_equal(report_fill(v, tmpl, "tmpl.in", REPORT_MD, &o, err, sizeof err), RFBI_EFORMAT);
    if (!strstr(err, needle))
        fail_msg("message '%s' lacks '%s'", err, needle);
    sbuf_free(&o);
    report_vars_free(v);
}

static void test_unknown_empty_and_unterminated_placeholders_are_errors(void **state)
{
    (void)state;
    expect_fill_error("line 1\n{{known}} and {{nope}}\n", "tmpl.in:2: unknown placeholder {{nope}}");
    expect_fill_error("\n\n{{empty}}\n", "tmpl.in:3: placeholder {{empty}} was left unfilled");
    expect_fill_error("{{known\n}}\n", "tmpl.in:1:");
}

static void test_a_table_renders_as_markdown_and_latex(void **state)
{
    (void)state;
    report_table t;
    assert_int_equal(report_table_init(&t, "a|b", "lr"), RFBI_OK);
    assert_int_equal(report_table_row(&t, "1|2"), RFBI_OK);
    assert_int_equal(report_table_row(&t, "1|2|3"), RFBI_EINVAL); /* wrong width */
    report_table_free(&t);
    assert_int_equal(report_table_init(&t, "a|b", "lr"), RFBI_OK);
    report_table_row(&t, "1|2");
    sbuf md, tex;
    sbuf_init(&md);
    sbuf_init(&tex);
    assert_int_equal(report_table_render(&t, REPORT_MD, &md), RFBI_OK);
    assert_int_equal(report_table_render(&t, REPORT_TEX, &tex), RFBI_OK);
    assert_string_equal(sbuf_text(&md), "| a | b |\n|---|---:|\n| 1 | 2 |\n");
    assert_non_null(strstr(sbuf_text(&tex), "\\begin{tabular}{lr}"));
    assert_non_null(strstr(sbuf_text(&tex), "1 & 2 \\\\"));
    sbuf_free(&md);
    sbuf_free(&tex);
    report_table_free(&t);
}

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        fail_msg("cannot read %s (make report first)", path);
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    size_t got = fread(b, 1, (size_t)n, fp);
    b[got] = '\0';
    fclose(fp);
    return b;
}

/* Each occurrence of open...close in text names a file under report/. */
static size_t check_refs(const char *text, const char *open, const char *close)
{
    size_t n = 0;
    for (const char *p = strstr(text, open); p; p = strstr(p + 1, open)) {
        const char *s = p + strlen(open), *e = strstr(s, close);
        assert_non_null(e);
        char path[512];
        snprintf(path, sizeof path, "report/%.*s", (int)(e - s), s);
        struct stat sb;
        if (stat(path, &sb) != 0 || sb.st_size == 0)
            fail_msg("the report references %s, which does not exist", path);
        n++;
    }
    return n;
}

static void test_every_figure_the_report_references_exists_and_nothing_is_left_unfilled(void **state)
{
    (void)state;
    char *md = slurp("report/report.md"), *tex = slurp("report/report.tex");
    /* Fig. 1, the 15 panels of Figs. 2-6, the 10 of Figs. 7-10 and the link to report.pdf */
    assert_int_equal(check_refs(md, "](", ")"), 27);
    assert_int_equal(check_refs(tex, "\\includegraphics[width=0.55\\linewidth]{", "}") +
                         check_refs(tex, "\\includegraphics[width=\\linewidth]{", "}"),
                     26);
    assert_null(strstr(md, "{{"));
    assert_null(strstr(tex, "{{"));
    free(md);
    free(tex);
}

static void test_the_pdf_opens_and_has_pages(void **state)
{
    (void)state;
    FILE *pp = popen("pdfinfo report/report.pdf 2>/dev/null | awk '/^Pages:/ {print $2}'", "r");
    int pages = 0;
    assert_non_null(pp);
    assert_int_equal(fscanf(pp, "%d", &pages), 1);
    pclose(pp);
    assert_true(pages >= 5);
}

static void test_a_number_in_the_report_equals_rfbi_sigma(void **state)
{
    (void)state;
    char *md = slurp("report/report.md");
    /* the Fig. 3 table's first row: keys, y5 fixed, y5 isolated (mm, 4 digits) */
    const char *row = strstr(md, "| `xi=A xi_b=0.10 xi_e=0.10` |");
    assert_non_null(row);
    double y5f, y5i;
    assert_int_equal(sscanf(row, "| `xi=A xi_b=0.10 xi_e=0.10` | %lf | %lf |", &y5f, &y5i), 2);
    run_result r = run_rfbi((const char *[]){"sigma", "Ts=0.5", "Tb=2.0", "xi=A", "xi_b=0.10",
                                             "xi_e=0.10", "--format", "csv", NULL});
    assert_int_equal(r.status, 0);
    const char *p = strstr(r.out, "\ny5,");
    assert_non_null(p);
    const double y5 = strtod(p + 4, NULL) * 1e3;
    /* printed with 4 significant digits: relative rounding <= 5e-4 */
    assert_rel(y5i, y5, 5e-4, "sigma_y5 isolated, mm");
    run_free(&r);
    r = run_rfbi((const char *[]){"sigma", "Ts=0.5", "Tb=2.0", "xi=A", "base=fixed", "--format",
                                  "csv", NULL});
    p = strstr(r.out, "\ny5,");
    assert_rel(y5f, strtod(p + 4, NULL) * 1e3, 5e-4, "sigma_y5 fixed, mm");
    run_free(&r);
    free(md);
}

static void test_a_second_make_report_recomputes_nothing_and_changes_no_byte(void **state)
{
    (void)state;
    const char *sums = "cat report/figures/*.dat report/figures/*.png | md5sum";
    char before[64] = "", after[64] = "";
    FILE *pp = popen(sums, "r");
    assert_non_null(fgets(before, sizeof before, pp));
    pclose(pp);
    /* make -q: exit 0 when every target of the report is up to date */
    assert_int_equal(system("env -u MAKEFLAGS -u MAKELEVEL make -q --no-print-directory "
                            "report-build"),
                     0);
    pp = popen("env -u MAKEFLAGS -u MAKELEVEL make --no-print-directory report-build 2>&1", "r");
    char line[512];
    while (fgets(line, sizeof line, pp))
        if (strstr(line, "rfbi:"))
            fail_msg("a second make report recomputed: %s", line);
    pclose(pp);
    pp = popen(sums, "r");
    assert_non_null(fgets(after, sizeof after, pp));
    pclose(pp);
    assert_string_equal(before, after);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_placeholders_are_filled_in_each_format),
        cmocka_unit_test(test_unknown_empty_and_unterminated_placeholders_are_errors),
        cmocka_unit_test(test_a_table_renders_as_markdown_and_latex),
        cmocka_unit_test(test_every_figure_the_report_references_exists_and_nothing_is_left_unfilled),
        cmocka_unit_test(test_the_pdf_opens_and_has_pages),
        cmocka_unit_test(test_a_number_in_the_report_equals_rfbi_sigma),
        cmocka_unit_test(test_a_second_make_report_recomputes_nothing_and_changes_no_byte),
    };
    return cmocka_run_group_tests_name("report", tests, NULL, NULL);
}
