/*
 * test_report.c — the report as `make report` built it: every figure it
 * references exists, no placeholder is left, the PDF has pages and its text
 * carries the report's numbers, a number in a table equals `rfbi sigma` for
 * that configuration, the appendix lists commands, and a second
 * `make report` recomputes nothing and changes no byte of report/.
 */
#include "testutil.h"

#include <sys/stat.h>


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
    char *md = slurp_text("report/report.md");
    assert_non_null(md);
    /* Fig. 1 and every panel of every figure definition, each once */
    FILE *pp = popen("cat figures/*.ini | grep -c '^\\[fig[0-9]'", "r");
    int panels = 0;
    assert_non_null(pp);
    assert_int_equal(fscanf(pp, "%d", &panels), 1);
    pclose(pp);
    assert_int_equal(check_refs(md, "src=\"", "\""), (size_t)panels + 1);
    assert_null(strstr(md, "{{"));
    /* the tables numbered in the order they appear, every named reference
       resolved; the report's own figures numbered from 7 in order */
    assert_null(strstr(md, "[tbl:"));
    assert_null(strstr(md, "Table ??"));
    int want = 1;
    for (const char *p = strstr(md, "**Table "); p; p = strstr(p + 1, "**Table ")) {
        if (atoi(p + 8) != want)
            fail_msg("Table %d where Table %d was due", atoi(p + 8), want);
        want++;
    }
    assert_true(want > 10);
    int fig = 7;
    for (const char *p = strstr(md, "**Figure "); p; p = strstr(p + 1, "**Figure ")) {
        const int n = atoi(p + 9);
        if (n >= 7 && n != fig++)
            fail_msg("Figure %d where Figure %d was due", n, fig - 1);
    }
    /* alt texts carry no raw TeX (the GFM page shows them as text) */
    for (const char *p = strstr(md, "alt=\""); p; p = strstr(p + 1, "alt=\"")) {
        const char *e = strchr(p + 5, '"');
        for (const char *c = p + 5; c < e; c++)
            if (*c == '\\' || *c == '$')
                fail_msg("raw TeX in an alt text: %.*s", (int)(e - p), p);
    }
    free(md);
    char *eval = slurp_text("build/report/report.md");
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
    run_result r = run_rfbi((const char *[]){"sigma", "Ts=0.5", "xi=A", "base=fixed",
                                             "--format", "csv", NULL});
    assert_int_equal(r.status, 0);
    const char *p = strstr(r.out, "\ny5,");
    assert_non_null(p);
    char want[32];
    snprintf(want, sizeof want, "%.3f mm", 1e3 * strtod(p + 4, NULL));
    run_free(&r);
    assert_int_equal(system("pdftotext report/report.pdf build/report-test.txt"), 0);
    char *txt = slurp_text("build/report-test.txt");
    if (!strstr(txt, want))
        fail_msg("the PDF's text lacks %s", want);
    assert_null(strstr(txt, "{{"));
    assert_null(strstr(txt, "`"));
    free(txt);
}

static double cli(const char *name, const char *const *args)
{
    run_result r = run_rfbi(args);
    assert_int_equal(r.status, 0);
    char key[32];
    snprintf(key, sizeof key, "\n%s,", name);
    const char *p = strstr(r.out, key);
    assert_non_null(p);
    const double v = strtod(p + strlen(key), NULL);
    run_free(&r);
    return v;
}

static size_t table_row(const char *md, const char *anchor, const char *label, char head[][64],
                        double *v);

static void test_a_number_in_a_table_equals_rfbi_sigma(void **state)
{
    (void)state;
    char *md = slurp_text("report/report.md");
    char h[16][64];
    double v[16];
    /* the main configurations at T_s = 1.0: y5 fixed, y5 isolated (mm, 2 decimals) */
    assert_true(table_row(md, "main configurations (set A", "1.0", h, v) >= 2);
    const double y5i = cli("y5", (const char *[]){"sigma", "Ts=1.0", "Tb=2.0", "xi=A", "xi_b=0.10",
                                                   "xi_e=0.10", "--format", "csv", NULL});
    const double y5f = cli("y5", (const char *[]){"sigma", "Ts=1.0", "xi=A", "base=fixed", "--format",
                                                   "csv", NULL});
    assert_true(fabs(v[0] - 1e3 * y5f) <= 5e-3 + 1e-12);
    assert_true(fabs(v[1] - 1e3 * y5i) <= 5e-3 + 1e-12);
    free(md);
    /* the provenance list, a file of its own beside the report: numbered
       commands with the template lines using them */
    char *cmds = slurp_text("report/commands.md");
    assert_non_null(cmds);
    assert_non_null(strstr(cmds, "`rfbi sigma "));
    assert_non_null(strstr(cmds, "`rfbi montecarlo "));
    assert_non_null(strstr(cmds, "`rfbi timehist "));
    free(cmds);
}

/* The cells of the pipe-table row that starts with "| label" in the table
   whose caption paragraph begins with anchor (pandoc's gfm writes the
   caption after the table): its headings and up to 16 numbers. */
static size_t table_row(const char *md, const char *anchor, const char *label, char head[][64],
                        double *v)
{
    const char *t = strstr(md, anchor);
    if (!t)
        fail_msg("no table captioned '%s'", anchor);
    /* back over the blank line before the caption, then to the table's start */
    const char *end = t;
    while (end > md && !(end[0] == '\n' && end[-1] == '\n'))
        end--;
    const char *start = end - 1;
    while (start > md && !(start[0] == '\n' && start[-1] == '\n'))
        start--;
    char want[64];
    snprintf(want, sizeof want, "\n| %s ", label);
    const char *row = strstr(start, want), *hdr = strstr(start, "\n|");
    if (!row || !hdr || row > end)
        fail_msg("no row %s in the table captioned '%s'", label, anchor);
    size_t n = 0;
    const char *h = strchr(hdr + 2, '|') + 1, *c = strchr(row + 2, '|') + 1;
    while (n < 16 && *c && *c != '\n') {
        const char *he = strchr(h, '|'), *ce = strchr(c, '|');
        if (!he || !ce || strchr(c, '\n') < ce)
            break;
        snprintf(head[n], 64, "%.*s", (int)(he - h), h);
        v[n++] = strtod(c, NULL);
        h = he + 1;
        c = ce + 1;
    }
    return n;
}

static void test_the_summary_quotes_the_tables(void **state)
{
    (void)state;
    char *md = slurp_text("report/report.md");
    assert_non_null(md);
    const char *labels[] = {"0.5", "1.0", "2.0"};
    for (size_t r = 0; r < 3; r++) {
        char hs[16][64], ht[32][64];
        double vs[16], vt[32];
        const size_t ns = table_row(md, "Key results", labels[r], hs, vs);
        /* the body's two tables of the same configurations, side by side */
        size_t nt = table_row(md, "main configurations (set A", labels[r], ht, vt);
        nt += table_row(md, "The same configurations: expected peaks", labels[r], ht + nt,
                        vt + nt);
        size_t matched = 0;
        for (size_t i = 0; i < ns; i++)
            for (size_t j = 0; j < nt; j++) {
                /* the same column heading (padding aside) */
                char a[64], b[64];
                sscanf(hs[i], " %63[^\n]", a);
                sscanf(ht[j], " %63[^\n]", b);
                for (char *p = a + strlen(a); p > a && p[-1] == ' '; p--)
                    p[-1] = 0;
                for (char *p = b + strlen(b); p > b && p[-1] == ' '; p--)
                    p[-1] = 0;
                if (strcmp(a, b) != 0)
                    continue;
                if (vs[i] != vt[j])
                    fail_msg("row %s, column %s: the summary says %g, the table %g", labels[r], a,
                             vs[i], vt[j]);
                matched++;
            }
        /* every column of the summary: a5 and V/W fixed and isolated, y_b
           (Table 9); the drift ratio fixed and isolated, the peak y_b (Table 10) */
        assert_int_equal(matched, ns);
        assert_true(matched >= 8);
    }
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

static void test_a_failing_make_report_leaves_the_report_folder_as_it_was(void **state)
{
    (void)state;
    /* the report is built in a staging copy and swapped in whole: a template
       error (as an interruption) stops it before report/ is touched */
    const char *sums = "ls -A report report/figures | md5sum; cat report/report.md "
                       "report/report.pdf report/figures/* | md5sum";
    char before[128] = "", after[128] = "";
    FILE *pp = popen(sums, "r");
    size_t n = fread(before, 1, sizeof before - 1, pp);
    before[n] = '\0';
    pclose(pp);
    FILE *fp = fopen("build/bad-template.md.in", "w");
    fputs("# A report\n\nThe sigma is {{sigma nosuch Ts=0.5}}.\n", fp);
    fclose(fp);
    assert_int_not_equal(system("env -u MAKEFLAGS -u MAKELEVEL make --no-print-directory "
                                "report-build REPORT_SRC=build/bad-template.md.in "
                                ">/dev/null 2>&1"),
                         0);
    pp = popen(sums, "r");
    n = fread(after, 1, sizeof after - 1, pp);
    after[n] = '\0';
    pclose(pp);
    assert_string_equal(before, after);
    /* and the report built from the committed template is still up to date */
    assert_int_equal(system("env -u MAKEFLAGS -u MAKELEVEL make -q --no-print-directory "
                            "report-build"),
                     0);
    remove("build/bad-template.md.in");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_figure_the_report_references_exists_and_nothing_is_left_unfilled),
        cmocka_unit_test(test_the_pdf_opens_has_pages_and_carries_the_numbers),
        cmocka_unit_test(test_a_number_in_a_table_equals_rfbi_sigma),
        cmocka_unit_test(test_the_summary_quotes_the_tables),
        cmocka_unit_test(test_a_second_make_report_recomputes_nothing_and_changes_no_byte),
        cmocka_unit_test(test_a_failing_make_report_leaves_the_report_folder_as_it_was),
    };
    return cmocka_run_group_tests_name("report", tests, NULL, NULL);
}
