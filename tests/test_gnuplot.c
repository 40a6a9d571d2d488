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

#include <math.h>
#include <sys/stat.h>

static char err[1024];

static void test_a_gnuplot_failure_is_an_error_with_its_message(void **state)
{
    (void)state;
    assert_int_equal(gnuplot_run("/tmp", "rfbi-no-such-script.gp", "x", err, sizeof err),
                     RFBI_EIO);
    assert_non_null(strstr(err, "rfbi-no-such-script.gp"));
}

static void test_quotes_and_backslashes_of_a_label_are_escaped_in_the_script(void **state)
{
    (void)state;
    char path[] = "/tmp/rfbi-gp-XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char def[] = "[figure]\nid = t\ntitle = T\n\n[tq]\n"
                       "title = T\nkind = sweep\nx = Ts\nxlabel = a \"quoted\" \\ label\n"
                       "range = 0.1:0.5:0.1\nquantity = y1\ncurve = N=5 | legend \"q\"\n";
    assert_int_equal(write(fd, def, sizeof def - 1), (ssize_t)(sizeof def - 1));
    close(fd);
    figdef_file *f = malloc(sizeof *f);
    int line = 0;
    if (figdef_load(path, f, &line, err, sizeof err) != RFBI_OK)
        fail_msg("line %d: %s", line, err);
    sbuf gp;
    sbuf_init(&gp);
    assert_int_equal(gnuplot_script(f, &f->panels[0], NULL, 0, &gp), RFBI_OK);
    assert_non_null(strstr(sbuf_text(&gp), "a \\\"quoted\\\" \\\\ label"));
    assert_non_null(strstr(sbuf_text(&gp), "legend \\\"q\\\""));
    sbuf_free(&gp);
    free(f);
    remove(path);
}

/* Load definition text def (a temporary file) into a new figdef_file. */
static figdef_file *load_text(const char *def)
{
    char path[] = "/tmp/rfbi-gpd-XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    const size_t n = strlen(def);
    assert_int_equal(write(fd, def, n), (ssize_t)n);
    close(fd);
    figdef_file *f = malloc(sizeof *f);
    int line = 0;
    if (figdef_load(path, f, &line, err, sizeof err) != RFBI_OK)
        fail_msg("line %d: %s", line, err);
    remove(path);
    return f;
}

static void test_a_panel_is_drawn_at_its_printed_size_with_text_of_at_least_7_pt(void **state)
{
    (void)state;
    char dir[] = "/tmp/rfbi-gpsize-XXXXXX";
    assert_non_null(mkdtemp(dir));
    figdef_file *f = load_text("[figure]\nid = t\ntitle = T\nsize = 12 x 5\n\n[ts]\ntitle = T\n"
                               "kind = sweep\nx = Ts\nrange = 0.1:0.3:0.1\nquantity = y1\n"
                               "xlabel = T_s (s)\nylabel = σ_{y1} (m)\nylog = 1\n"
                               "curve = N=5 | five\n");
    sbuf gp;
    sbuf_init(&gp);
    assert_int_equal(gnuplot_script(f, &f->panels[0], NULL, 0, &gp), RFBI_OK);
    const char *s = sbuf_text(&gp);
    /* 12 cm and 5 cm at 150 dots an inch: 708.66 and 295.28 dots */
    assert_non_null(strstr(s, "pngcairo size 709,295 enhanced font \"DejaVu Sans,7.5\""));
    assert_non_null(strstr(s, "pdfcairo size 12.00cm,5.00cm enhanced font \"DejaVu Sans,7.5\""));
    /* drawn: the PDF's page is the printed size, and every word on it (tick
       labels, the log axis's exponents, the axis labels with their
       subscripts, the legend) is at least 7 pt: pdftotext's box of a DejaVu
       Sans word is 1.164 em high (its ascent plus descent) */
    char path[300], cmd[700];
    snprintf(path, sizeof path, "%s/ts.gp", dir);
    FILE *fp = fopen(path, "w");
    fputs(s, fp);
    fclose(fp);
    snprintf(path, sizeof path, "%s/ts.dat", dir);
    fp = fopen(path, "w");
    fputs("# columns: Ts c1_y1\n0.1 1e-4\n0.2 1e-3\n0.3 1e-2\n", fp);
    fclose(fp);
    snprintf(cmd, sizeof cmd,
             "cd %s && gnuplot -e \"out='o'\" ts.gp 2>&1 && pdfinfo o.pdf | grep '^Page size' "
             "&& pdftotext -bbox o.pdf - | grep '<word'",
             dir);
    FILE *pp = popen(cmd, "r");
    char line[512];
    double wpt = 0, hpt = 0, lowest = 1e9;
    int words = 0;
    while (fgets(line, sizeof line, pp)) {
        if (sscanf(line, "Page size: %lf x %lf", &wpt, &hpt) == 2)
            continue;
        double x0, y0, x1, y1;
        if (sscanf(line, " <word xMin=\"%lf\" yMin=\"%lf\" xMax=\"%lf\" yMax=\"%lf\"", &x0, &y0,
                   &x1, &y1) == 4) {
            /* the y label is set rotated, along the page's left edge: there
               the box's width is the text's height */
            const double h = x1 < 20.0 ? x1 - x0 : y1 - y0;
            lowest = h < lowest ? h : lowest;
            words++;
        }
    }
    assert_int_equal(pclose(pp), 0);
    assert_true(fabs(wpt - 12.0 / 2.54 * 72.0) < 1.0 && fabs(hpt - 5.0 / 2.54 * 72.0) < 1.0);
    assert_true(words >= 8);
    if (!(lowest >= 1.164 * FIGDEF_SUB_PT - 0.05))
        fail_msg("a word of the drawn panel is %.2f pt high: %.2f pt text", lowest,
                 lowest / 1.164);
    sbuf_free(&gp);
    free(f);
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

/* The row numbers of the marker string "mk<k> = \" i j ... \"" of script s. */
static size_t marked_rows(const char *s, int k, size_t *rows, size_t max)
{
    char key[32];
    snprintf(key, sizeof key, "mk%d = \" ", k);
    const char *p = strstr(s, key);
    assert_non_null(p);
    p += strlen(key);
    size_t n = 0;
    char *end;
    for (long v = strtol(p, &end, 10); end != p && n < max; v = strtol(p, &end, 10)) {
        rows[n++] = (size_t)v;
        p = end;
    }
    return n;
}

static void test_markers_fall_evenly_along_a_logarithmic_axis(void **state)
{
    (void)state;
    /* 1000 rows evenly in f from 0.01 to 10 Hz, drawn on a log axis: every
       100th row would put 9 of 10 markers above 1 Hz; even in log f puts
       two thirds below 1 Hz, at gaps equal in log f */
    figdef_file *f = load_text("[figure]\nid = t\ntitle = T\n\n[tp]\ntitle = T\nkind = psd\n"
                               "xlog = 1\nrange = 0.01:10:0.01\nquantity = yb\nylog = 1\n"
                               "curve = Ts=0.5 | a\ncurve = Ts=1.0 | b\n");
    sbuf gp;
    sbuf_init(&gp);
    assert_int_equal(gnuplot_script(f, &f->panels[0], NULL, 0, &gp), RFBI_OK);
    size_t rows[64];
    for (int k = 0; k < 2; k++) {
        const size_t n = marked_rows(sbuf_text(&gp), k, rows, 64);
        /* the lowest places crowd onto the first rows (0.01, 0.02 Hz, ...),
           so a few may coincide and be dropped; at least 6 of 8 remain */
        assert_true(n >= 6);
        size_t below1 = 0;
        for (size_t i = 0; i < n; i++)
            below1 += 0.01 + 0.01 * (double)rows[i] < 1.0;
        assert_true(below1 >= 4); /* two thirds of the log axis lies below 1 Hz */
        /* from the third marker on (rows far apart), successive gaps in
           log f equal 3/8 decade within the rounding of one row */
        for (size_t i = n - 3; i + 1 < n; i++) {
            const double g = log10((0.01 + 0.01 * (double)rows[i + 1]) /
                                   (0.01 + 0.01 * (double)rows[i]));
            assert_true(fabs(g - 3.0 / 8.0) < 0.03);
        }
    }
    /* the two curves' markers are staggered, never on the same rows */
    size_t r0[64], r1[64];
    const size_t n0 = marked_rows(sbuf_text(&gp), 0, r0, 64);
    const size_t n1 = marked_rows(sbuf_text(&gp), 1, r1, 64);
    assert_true(r0[n0 - 1] != r1[n1 - 1]);
    sbuf_free(&gp);
    free(f);
}

static void test_the_legend_explains_what_the_dashes_of_several_quantities_mean(void **state)
{
    (void)state;
    /* two quantities a curve: colour tells the curves, dash the quantities,
       and the legend has an entry in black for each dash */
    figdef_file *f = load_text("[figure]\nid = t\ntitle = T\n\n[ts]\ntitle = T\nkind = sweep\n"
                               "x = Ts\nrange = 0.1:0.5:0.1\nquantity = y1 y5\n"
                               "curve = N=5 | five stories\n");
    sbuf gp;
    sbuf_init(&gp);
    assert_int_equal(gnuplot_script(f, &f->panels[0], NULL, 0, &gp), RFBI_OK);
    const char *s = sbuf_text(&gp);
    assert_non_null(strstr(s, "title \"five stories\""));
    assert_non_null(strstr(s, "lines lw 1.5 dt 1 lc rgb \"#000000\" title"));
    assert_non_null(strstr(s, "lines lw 1.5 dt (6,3) lc rgb \"#000000\" title"));
    sbuf_free(&gp);
    free(f);
}

static void test_a_style_of_colour_none_draws_in_black_never_outside_the_palette(void **state)
{
    (void)state;
    /* c=0 (found by fuzz_figdef: it indexed the palette at -1) */
    figdef_file *f = load_text("[figure]\nid = t\ntitle = T\n\n[ts]\ntitle = T\nkind = sweep\n"
                               "x = Ts\nrange = 0.1:0.5:0.1\nquantity = y1\n"
                               "curve = N=5 | none | c=0 m=0\n");
    sbuf gp;
    sbuf_init(&gp);
    assert_int_equal(gnuplot_script(f, &f->panels[0], NULL, 0, &gp), RFBI_OK);
    assert_non_null(strstr(sbuf_text(&gp), "lc rgb \"#000000\" notitle"));
    sbuf_free(&gp);
    free(f);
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
    assert_int_equal(gnuplot_script(f, &f->panels[0], NULL, 0, &gp), RFBI_OK);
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
        cmocka_unit_test(test_quotes_and_backslashes_of_a_label_are_escaped_in_the_script),
        cmocka_unit_test(test_a_backquote_in_a_title_never_runs_when_the_script_is_replayed),
        cmocka_unit_test(test_the_pdf_date_is_rewritten_from_source_date_epoch_in_place),
        cmocka_unit_test(test_a_panel_is_drawn_at_its_printed_size_with_text_of_at_least_7_pt),
        cmocka_unit_test(test_markers_fall_evenly_along_a_logarithmic_axis),
        cmocka_unit_test(test_the_legend_explains_what_the_dashes_of_several_quantities_mean),
        cmocka_unit_test(test_a_style_of_colour_none_draws_in_black_never_outside_the_palette),
    };
    return cmocka_run_group_tests_name("gnuplot", tests, NULL, NULL);
}
