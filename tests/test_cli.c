/*
 * test_cli.c — the rfbi program as a user meets it: bad input gives exit
 * status 2, nothing on stdout and one line on stderr naming the key (and
 * file:line); csv and sweep output shapes; a sweep point equals the single
 * run of that configuration; the same inputs give byte-identical output.
 */
#include "testutil.h"

static const char *tmp_ini(const char *text)
{
    static char path[64];
    strcpy(path, "/tmp/rfbi-cli-XXXXXX");
    int fd = mkstemp(path);
    assert_true(write(fd, text, strlen(text)) == (ssize_t)strlen(text));
    close(fd);
    return path;
}

/* Expect exit 2, empty stdout, one stderr line containing every needle. */
static void expect_input_error(const char *const *args, const char *n1, const char *n2)
{
    run_result r = run_rfbi(args);
    if (r.status != 2 || r.out[0] != '\0' || count_lines(r.err) != 1 || !strstr(r.err, n1) ||
        (n2 && !strstr(r.err, n2))) {
        fail_msg("args starting '%s': status %d, stdout '%.60s', stderr '%s' (want '%s'%s%s)",
                 args[1] ? args[1] : args[0], r.status, r.out, r.err, n1, n2 ? ", " : "",
                 n2 ? n2 : "");
    }
    run_free(&r);
}

static void test_bad_command_line_values_exit_2_naming_the_key(void **state)
{
    (void)state;
    expect_input_error((const char *[]){"sigma", "foo=1", NULL}, "'foo'", NULL);
    expect_input_error((const char *[]){"sigma", "Ts=abc", NULL}, "'Ts'", "abc");
    expect_input_error((const char *[]){"sigma", "N=0", NULL}, "'N'", NULL);
    expect_input_error((const char *[]){"sigma", "N=1000000", NULL}, "'N'", NULL);
    expect_input_error((const char *[]){"sigma", "Ts=0", NULL}, "'Ts'", NULL);
    expect_input_error((const char *[]){"sigma", "Tb=-1", NULL}, "'Tb'", NULL);
    expect_input_error((const char *[]){"sigma", "xi_b=-0.05", NULL}, "'xi_b'", NULL);
    expect_input_error((const char *[]){"sigma", "xi=0.05,-0.07,0.1,0.1,0.1", NULL}, "'xi'",
                       NULL);
    expect_input_error((const char *[]){"sigma", "xi=0.05,0.07", NULL}, "'xi'", "N = 5");
    expect_input_error((const char *[]){"sigma", "mu=0.05", "xi_e=0.1", NULL}, "'mu'", "'xi_e'");
    expect_input_error((const char *[]){"sigma", "input=M8", NULL}, "'input'", NULL);
    expect_input_error((const char *[]){"sigma", "Ts", NULL}, "'Ts'", NULL);
    expect_input_error((const char *[]){"sigma", "--format", "xml", NULL}, "xml", NULL);
    expect_input_error((const char *[]){"sigma", "Ts=0.5:0.1:0.1", NULL}, "'Ts'", NULL);
    expect_input_error((const char *[]){"sigma", "N=1:5:1", NULL}, "'N'", NULL);
    expect_input_error((const char *[]){"sigma", "Ts=-0.5:0.5:0.5", NULL}, "'Ts'", NULL);
    expect_input_error((const char *[]){"frobnicate", NULL}, "frobnicate", NULL);
}

static void test_bad_config_files_exit_2_naming_file_line_and_key(void **state)
{
    (void)state;
    const char *p = tmp_ini("Ts = 0.5\nTb = 2.0\nTs = fast\n");
    char where[96];
    snprintf(where, sizeof where, "%s:3", p);
    expect_input_error((const char *[]){"sigma", "-c", p, NULL}, where, "'Ts'");
    unlink(p);
    p = tmp_ini("Ts = 0.5\nthis line has no equals sign\n");
    snprintf(where, sizeof where, "%s:2", p);
    expect_input_error((const char *[]){"sigma", "-c", p, NULL}, where, "malformed");
    unlink(p);
    p = tmp_ini("xi_e = 0.2\n");
    snprintf(where, sizeof where, "%s:1", p);
    expect_input_error((const char *[]){"sigma", "-c", p, "mu=0.03", NULL}, "'mu'", where);
    unlink(p);
    expect_input_error((const char *[]){"sigma", "-c", "/nonexistent/x.ini", NULL},
                       "/nonexistent/x.ini", NULL);
    expect_input_error((const char *[]){"sigma", "-c", "/tmp", NULL}, "/tmp", "cannot read");
}

static void test_the_command_line_wins_over_the_config_file(void **state)
{
    (void)state;
    const char *p = tmp_ini("Ts = 1.0\n");
    run_result a = run_rfbi((const char *[]){"sigma", "-c", p, "Ts=0.7", "--format", "csv", NULL});
    run_result b = run_rfbi((const char *[]){"sigma", "Ts=0.7", "--format", "csv", NULL});
    assert_int_equal(a.status, 0);
    assert_string_equal(a.out, b.out);
    run_free(&a);
    run_free(&b);
    unlink(p);
}

static void test_csv_sigma_has_the_documented_header_and_rows(void **state)
{
    (void)state;
    run_result r = run_rfbi((const char *[]){"sigma", "--format", "csv", NULL});
    assert_int_equal(r.status, 0);
    assert_true(strncmp(r.out, "quantity,sigma\ny1,", 18) == 0);
    assert_non_null(strstr(r.out, "\nyb,"));
    assert_non_null(strstr(r.out, "\nab,"));
    assert_int_equal(count_lines(r.out), 1 + 26);
    run_free(&r);
    r = run_rfbi((const char *[]){"sigma", "base=fixed", "--format", "csv", NULL});
    assert_null(strstr(r.out, "yb"));
    assert_int_equal(count_lines(r.out), 1 + 22);
    run_free(&r);
    r = run_rfbi((const char *[]){"sigma", "mu=0.03", "--format", "csv", NULL});
    assert_non_null(strstr(r.out, "\nxi_e,"));
    assert_non_null(strstr(r.out, "\niterations,"));
    run_free(&r);
}

static void test_a_sweep_prints_one_row_per_point_equal_to_the_single_run(void **state)
{
    (void)state;
    run_result s = run_rfbi((const char *[]){"sigma", "Ts=0.1:2.0:0.05", "--format", "csv", NULL});
    assert_int_equal(s.status, 0);
    assert_true(strncmp(s.out, "Ts,y1,", 6) == 0);
    assert_int_equal(count_lines(s.out), 1 + 39);
    /* the row for Ts = 0.75 */
    const char *row = strstr(s.out, "\n0.75,");
    assert_non_null(row);
    run_result one = run_rfbi((const char *[]){"sigma", "Ts=0.75", "--format", "csv", NULL});
    const char *y5 = strstr(one.out, "\ny5,");
    assert_non_null(y5);
    /* fifth value of the sweep row is y5 */
    const char *p = row + 1;
    for (int i = 0; i < 5; i++)
        p = strchr(p, ',') + 1;
    assert_true(strncmp(p, y5 + 4, 16) == 0);
    run_free(&s);
    run_free(&one);

    run_result g = run_rfbi((const char *[]){"sigma", "Ts=0.5:1.5:0.5", "xi_b=0.1:0.2:0.1", "--format",
                                             "csv", NULL});
    assert_int_equal(g.status, 0);
    assert_true(strncmp(g.out, "Ts,xi_b,y1,", 11) == 0);
    assert_int_equal(count_lines(g.out), 1 + 6);
    run_free(&g);
}

static void test_the_same_inputs_give_byte_identical_output(void **state)
{
    (void)state;
    const char *args[] = {"sigma", "Ts=0.1:2.0:0.01", "mu=0.04", "--format", "csv", NULL};
    run_result a = run_rfbi(args), b = run_rfbi(args);
    assert_int_equal(a.status, 0);
    assert_string_equal(a.out, b.out);
    run_free(&a);
    run_free(&b);
}

static void test_psd_prints_a_header_and_the_requested_grid(void **state)
{
    (void)state;
    run_result r = run_rfbi((const char *[]){"psd", "fmin=0.1", "fmax=10", "points=100", "--format",
                                             "csv", NULL});
    assert_int_equal(r.status, 0);
    assert_true(strncmp(r.out, "f_Hz,Phi_g,S_y1,", 16) == 0);
    assert_int_equal(count_lines(r.out), 101);
    run_free(&r);
}

static void test_a_locked_isolator_is_an_outcome_said_on_stderr(void **state)
{
    (void)state;
    run_result r = run_rfbi((const char *[]){"sigma", "N=3", "xi=A", "Ts=1.9", "Tb=2.5", "xi_b=0.04",
                                             "mu=0.08", "--format", "csv", NULL});
    assert_int_equal(r.status, 0);
    assert_non_null(strstr(r.out, "\nlocked,1"));
    assert_non_null(strstr(r.out, "\nyb,0.0000000000e+00"));
    assert_non_null(strstr(r.err, "locks"));
    run_free(&r);
}

static size_t data_rows(const char *out)
{
    size_t n = 0;
    for (const char *p = out; *p;) {
        const char *nl = strchr(p, '\n');
        if (*p != '#' && strncmp(p, "t,", 2) != 0)
            n++;
        if (!nl)
            break;
        p = nl + 1;
    }
    return n;
}

static void test_timehist_reads_a_record_where_it_is_and_reports_its_peaks(void **state)
{
    (void)state;
    run_result r = run_rfbi((const char *[]){"timehist", "record=elcentro-1940-NS.AT2", "mu=0.05",
                                             NULL});
    if (r.status != 0)
        fail_msg("status %d: %s", r.status, r.err);
    assert_int_equal(data_rows(r.out), 1559);
    assert_non_null(strstr(r.out, "\nt,ag,y1,"));
    assert_non_null(strstr(r.out, ",stuck,F\n"));
    /* the record's README: PGA 0.319 g at 2.02 s */
    const char *p = strstr(r.out, "# peak |ag| = ");
    assert_non_null(p);
    const double pga = strtod(p + 14, NULL);
    assert_true(fabs(pga / 9.80665 - 0.319) <= 0.0005);
    assert_non_null(strstr(p, "at t = 2.0200 s"));
    run_free(&r);
    r = run_rfbi((const char *[]){"timehist", "record=elcentro-1940-NS.AT2", "base=fixed", NULL});
    assert_int_equal(r.status, 0);
    assert_null(strstr(r.out, "stuck"));
    run_free(&r);
}

static void test_timehist_samples_repeat_by_seed(void **state)
{
    (void)state;
    const char *a[] = {"timehist", "record=sample", "seed=3", "duration=4", "mu=0.03", NULL};
    const char *b[] = {"timehist", "record=sample", "seed=4", "duration=4", "mu=0.03", NULL};
    run_result x = run_rfbi(a), y = run_rfbi(a), z = run_rfbi(b);
    assert_int_equal(x.status, 0);
    assert_int_equal(data_rows(x.out), 401);
    assert_string_equal(x.out, y.out);
    assert_true(strcmp(x.out, z.out) != 0);
    run_free(&x);
    run_free(&y);
    run_free(&z);
}

static void test_bad_record_files_exit_2_with_one_line(void **state)
{
    (void)state;
    const char *p = tmp_ini("0.0 0.1\n0.02 0.2\n0.04 abc\n");
    char where[96], arg[96];
    snprintf(where, sizeof where, "%s:3", p);
    snprintf(arg, sizeof arg, "record=%s", p);
    expect_input_error((const char *[]){"timehist", arg, NULL}, where, "not a number");
    unlink(p);
    expect_input_error((const char *[]){"timehist", "record=/nonexistent/x.AT2", NULL},
                       "/nonexistent/x.AT2", NULL);
    expect_input_error((const char *[]){"timehist", NULL}, "record=", NULL);
    expect_input_error((const char *[]){"timehist", "record=sample", "units=furlongs", NULL},
                       "'units'", NULL);
}

static void test_montecarlo_csv_has_the_documented_header_and_the_el_sigma(void **state)
{
    (void)state;
    run_result r = run_rfbi((const char *[]){"montecarlo", "mu=0.05", "samples=12", "duration=4",
                                             "--format", "csv", NULL});
    if (r.status != 0)
        fail_msg("status %d: %s", r.status, r.err);
    const char *head = "quantity,sigma_mc,ci_low,ci_high,sigma_el,rel_diff\n";
    assert_true(strncmp(r.out, head, strlen(head)) == 0);
    assert_int_equal(count_lines(r.out), 1 + 26);
    run_result s = run_rfbi((const char *[]){"sigma", "mu=0.05", "--format", "csv", NULL});
    assert_int_equal(s.status, 0);
    /* every row: the interval holds sigma_mc, sigma_el is rfbi sigma's */
    const char *p = r.out + strlen(head), *q = strchr(s.out, '\n') + 1;
    for (int k = 0; k < 26; k++) {
        char name[16], sname[16];
        double v[5], sel;
        assert_int_equal(sscanf(p, "%15[^,],%lf,%lf,%lf,%lf,%lf", name, &v[0], &v[1], &v[2],
                                &v[3], &v[4]),
                         6);
        assert_int_equal(sscanf(q, "%15[^,],%lf", sname, &sel), 2);
        assert_string_equal(name, sname);
        assert_true(v[1] <= v[0] && v[0] <= v[2]);
        assert_true(v[3] == sel);
        assert_rel(v[4], v[0] / v[3] - 1.0, 1e-9, name);
        p = strchr(p, '\n') + 1;
        q = strchr(q, '\n') + 1;
    }
    run_free(&r);
    run_free(&s);
    /* the isolated base needs the friction itself */
    expect_input_error((const char *[]){"montecarlo", "samples=12", NULL}, "needs mu=", NULL);
    expect_input_error((const char *[]){"montecarlo", "mu=0.05", "samples=3", NULL}, "samples",
                       "'3'");
}

static void test_help_lists_every_key(void **state)
{
    (void)state;
    run_result r = run_rfbi((const char *[]){"sigma", "--help", NULL});
    assert_int_equal(r.status, 0);
    const char *keys[] = {"N ", "Ts ", "Tb ", "xi ", "xi_b", "xi_e", "mu ", "alpha", "damping",
                          "mref", "base", "input", "G0", "S0", "xi_m", "method"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        assert_non_null(strstr(r.out, keys[i]));
    run_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_command_line_values_exit_2_naming_the_key),
        cmocka_unit_test(test_bad_config_files_exit_2_naming_file_line_and_key),
        cmocka_unit_test(test_the_command_line_wins_over_the_config_file),
        cmocka_unit_test(test_csv_sigma_has_the_documented_header_and_rows),
        cmocka_unit_test(test_a_sweep_prints_one_row_per_point_equal_to_the_single_run),
        cmocka_unit_test(test_the_same_inputs_give_byte_identical_output),
        cmocka_unit_test(test_psd_prints_a_header_and_the_requested_grid),
        cmocka_unit_test(test_a_locked_isolator_is_an_outcome_said_on_stderr),
        cmocka_unit_test(test_timehist_reads_a_record_where_it_is_and_reports_its_peaks),
        cmocka_unit_test(test_timehist_samples_repeat_by_seed),
        cmocka_unit_test(test_bad_record_files_exit_2_with_one_line),
        cmocka_unit_test(test_montecarlo_csv_has_the_documented_header_and_the_el_sigma),
        cmocka_unit_test(test_help_lists_every_key),
    };
    return cmocka_run_group_tests_name("cli", tests, NULL, NULL);
}
