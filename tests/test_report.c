/*
 * test_report.c — the report as `make report` built it: every figure it
 * references exists, no placeholder is left, the PDF has pages and its text
 * carries the report's numbers, a number in a table equals `rfbi sigma` for
 * that configuration, the appendix lists commands, and a second
 * `make report` recomputes nothing and changes no byte of report/.
 */
#include "testutil.h"

#include <sys/stat.h>

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    fseek(fp, 0, SEEK_END);
    const long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    const size_t got = fread(s, 1, (size_t)n, fp);
    s[got] = '\0';
    fclose(fp);
    return s;
}

/* Every src="..." / ](...) target under figures/ exists; the count. */
static size_t check_refs(const char *text, const char *open, const char *close)
{
    size_t n = 0;
    for (const char *p = strstr(text, open); p; p = strstr(p + 1, open)) {
        const char *s = p + strlen(open), *e = strstr(s, close);
        if (!e || strncmp(s, "figures/", 8) != 0)
            continue;
        char path[512];
        snprintf(path, sizeof path, "report/%.*s", (int)(e - s), s);
        struct stat st;
        if (stat(path, &st) != 0)
            fail_msg("the report references %s, which does not exist", path);
        n++;
    }
    return n;
}

static void test_every_figure_the_report_references_exists_and_nothing_is_left_unfilled(void **state)
{
    (void)state;
    char *md = slurp("report/report.md");
    assert_non_null(md);
    /* Fig. 1, the 15 panels of Figs. 2-6 and the 10 of Figs. 7-10 */
    assert_int_equal(check_refs(md, "src=\"", "\""), 26);
    assert_null(strstr(md, "{{"));
    free(md);
    char *eval = slurp("build/report/report.md");
    assert_non_null(eval);
    assert_null(strstr(eval, "{{"));
    free(eval);
}

static void test_the_pdf_opens_has_pages_and_carries_the_numbers(void **state)
{
    (void)state;
    FILE *pp = popen("pdfinfo report/report.pdf 2>/dev/null | awk '/^Pages:/ {print $2}'", "r");
    int pages = 0;
    assert_non_null(pp);
    assert_int_equal(fscanf(pp, "%d", &pages), 1);
    pclose(pp);
    assert_true(pages >= 5);
    /* the fixed-base sigma_y5 of Fig. 3 (set A), as rfbi sigma gives it */
    run_result r = run_rfbi((const char *[]){"sigma", "Ts=0.5", "Tb=2.0", "xi=A", "base=fixed",
                                             "--format", "csv", NULL});
    assert_int_equal(r.status, 0);
    const char *p = strstr(r.out, "\ny5,");
    assert_non_null(p);
    char want[32];
    snprintf(want, sizeof want, "%.3f mm", 1e3 * strtod(p + 4, NULL));
    run_free(&r);
    assert_int_equal(system("pdftotext report/report.pdf build/report-test.txt"), 0);
    char *txt = slurp("build/report-test.txt");
    if (!strstr(txt, want))
        fail_msg("the PDF's text lacks %s", want);
    assert_null(strstr(txt, "{{"));
    assert_null(strstr(txt, "`"));
    free(txt);
}

static void test_a_number_in_a_table_equals_rfbi_sigma(void **state)
{
    (void)state;
    char *md = slurp("report/report.md");
    /* the Fig. 4 table's row T_s = 1.0: y5 fixed, y5 isolated (mm, 3 decimals) */
    const char *row = strstr(md, "| 1.0 ");
    assert_non_null(row);
    double y5f, y5i;
    assert_int_equal(sscanf(row, "| 1.0 | %lf | %lf |", &y5f, &y5i), 2);
    run_result r = run_rfbi((const char *[]){"sigma", "Ts=1.0", "Tb=2.0", "xi=A", "xi_b=0.20",
                                             "xi_e=0.20", "--format", "csv", NULL});
    assert_int_equal(r.status, 0);
    const char *p = strstr(r.out, "\ny5,");
    assert_non_null(p);
    assert_true(fabs(y5i - 1e3 * strtod(p + 4, NULL)) <= 5e-4 + 1e-12);
    run_free(&r);
    r = run_rfbi((const char *[]){"sigma", "Ts=1.0", "xi=A", "base=fixed", "--format", "csv",
                                  NULL});
    p = strstr(r.out, "\ny5,");
    assert_true(fabs(y5f - 1e3 * strtod(p + 4, NULL)) <= 5e-4 + 1e-12);
    run_free(&r);
    /* the appendix: numbered commands with the template lines using them */
    assert_non_null(strstr(md, "`rfbi sigma Ts=0.5 Tb=2.0 input=M7.3`"));
    assert_non_null(strstr(md, "`rfbi montecarlo "));
    assert_non_null(strstr(md, "`rfbi timehist "));
    free(md);
}

static void test_a_second_make_report_recomputes_nothing_and_changes_no_byte(void **state)
{
    (void)state;
    const char *sums = "cat report/report.md report/report.pdf report/figures/* | md5sum";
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
        cmocka_unit_test(test_every_figure_the_report_references_exists_and_nothing_is_left_unfilled),
        cmocka_unit_test(test_the_pdf_opens_has_pages_and_carries_the_numbers),
        cmocka_unit_test(test_a_number_in_a_table_equals_rfbi_sigma),
        cmocka_unit_test(test_a_second_make_report_recomputes_nothing_and_changes_no_byte),
    };
    return cmocka_run_group_tests_name("report", tests, NULL, NULL);
}
