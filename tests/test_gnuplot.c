/*
 * test_gnuplot.c — a panel's gnuplot script and gnuplot's running: every
 * string of a definition reaches the script inside escaped double quotes;
 * a gnuplot failure is an error with its message; the PDF's /CreationDate
 * is rewritten in place from SOURCE_DATE_EPOCH, at the same length.
 */
#include "core/errors.h"
#include "figures/figdef.h"
#include "figures/gnuplot.h"
#include "testutil.h"

#include <sys/stat.h>

static char err[1024];

static void test_a_gnuplot_failure_is_an_error_with_its_message(void **state)
{
    (void)state;
    assert_int_equal(gnuplot_run("/tmp", "rfbi-no-such-script.gp", "x", err, sizeof err),
                     RFBI_EIO);
    assert_non_null(strstr(err, "rfbi-no-such-script.gp"));
}

static void test_quotes_and_backslashes_of_a_title_are_escaped_in_the_script(void **state)
{
    (void)state;
    char path[] = "/tmp/rfbi-gp-XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char def[] = "[figure]\nid = t\ntitle = T\n\n[tq]\n"
                       "title = a \"quoted\" \\ title\nkind = sweep\nx = Ts\n"
                       "range = 0.1:0.5:0.1\nquantity = y1\ncurve = N=5 | legend \"q\"\n";
    assert_int_equal(write(fd, def, sizeof def - 1), (ssize_t)(sizeof def - 1));
    close(fd);
    figdef_file *f = malloc(sizeof *f);
    int line = 0;
    if (figdef_load(path, f, &line, err, sizeof err) != RFBI_OK)
        fail_msg("line %d: %s", line, err);
    sbuf gp;
    sbuf_init(&gp);
    assert_int_equal(gnuplot_script(f, &f->panels[0], &gp), RFBI_OK);
    assert_non_null(strstr(sbuf_text(&gp), "a \\\"quoted\\\" \\\\ title"));
    assert_non_null(strstr(sbuf_text(&gp), "legend \\\"q\\\""));
    sbuf_free(&gp);
    free(f);
    remove(path);
}

static void test_a_backquote_in_a_title_never_runs_when_the_script_is_replayed(void **state)
{
    (void)state;
    /* gnuplot runs `...` as a shell command even inside double quotes */
    char dir[] = "/tmp/rfbi-gpq-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char def[300], mark[300], gpath[300];
    snprintf(def, sizeof def, "%s/q.ini", dir);
    snprintf(mark, sizeof mark, "%s/ran", dir);
    snprintf(gpath, sizeof gpath, "%s/tq.gp", dir);
    FILE *fp = fopen(def, "w");
    fprintf(fp, "[figure]\nid = t\ntitle = T\n\n[tq]\ntitle = x `touch %s` y\nkind = sweep\n"
                "x = Ts\nrange = 0.1:0.5:0.1\nquantity = y1\nxlabel = `touch %s`\n"
                "curve = N=5 | `touch %s`\n",
            mark, mark, mark);
    fclose(fp);
    figdef_file *f = malloc(sizeof *f);
    int line = 0;
    if (figdef_load(def, f, &line, err, sizeof err) != RFBI_OK)
        fail_msg("line %d: %s", line, err);
    sbuf gp;
    sbuf_init(&gp);
    assert_int_equal(gnuplot_script(f, &f->panels[0], &gp), RFBI_OK);
    assert_null(strchr(sbuf_text(&gp), '`'));
    fp = fopen(gpath, "w");
    fputs(sbuf_text(&gp), fp);
    fclose(fp);
    char cmd[700];
    snprintf(cmd, sizeof cmd, "cd %s && gnuplot -e \"out='o'\" tq.gp >/dev/null 2>&1", dir);
    (void)system(cmd); /* tq.dat is absent: gnuplot fails at the plot, after the titles */
    struct stat sb;
    assert_int_not_equal(stat(mark, &sb), 0);
    sbuf_free(&gp);
    free(f);
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

static void test_the_pdf_date_is_rewritten_from_source_date_epoch_in_place(void **state)
{
    (void)state;
    char path[] = "/tmp/rfbi-pdf-XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char pdf[] = "%PDF-1.5\n1 0 obj << /CreationDate (D:20991231235959Z) >> endobj\n";
    assert_int_equal(write(fd, pdf, sizeof pdf - 1), (ssize_t)(sizeof pdf - 1));
    close(fd);
    setenv("SOURCE_DATE_EPOCH", "86400", 1);
    assert_int_equal(gnuplot_pdf_date(path), RFBI_OK);
    FILE *fp = fopen(path, "rb");
    char buf[256] = "";
    const size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    assert_int_equal(n, sizeof pdf - 1);
    assert_non_null(strstr(buf, "/CreationDate (D:19700102000000Z)"));
    setenv("SOURCE_DATE_EPOCH", "not-a-number", 1);
    assert_int_equal(gnuplot_pdf_date(path), RFBI_EINVAL);
    unsetenv("SOURCE_DATE_EPOCH");
    remove(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_gnuplot_failure_is_an_error_with_its_message),
        cmocka_unit_test(test_quotes_and_backslashes_of_a_title_are_escaped_in_the_script),
        cmocka_unit_test(test_a_backquote_in_a_title_never_runs_when_the_script_is_replayed),
        cmocka_unit_test(test_the_pdf_date_is_rewritten_from_source_date_epoch_in_place),
    };
    return cmocka_run_group_tests_name("gnuplot", tests, NULL, NULL);
}
