/*
 * test_config.c — configuration keys: defaults, values and their domains,
 * INI files with line numbers, and the whole-configuration checks.
 */
#include "input/config.h"
#include "core/errors.h"
#include "testutil.h"

static char errbuf[CONFIG_ERR_MAX];

static const char *write_tmp(const char *text)
{
    static char path[64];
    strcpy(path, "/tmp/rfbi-cfg-XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_true(write(fd, text, strlen(text)) == (ssize_t)strlen(text));
    close(fd);
    return path;
}

static void test_the_defaults_are_the_figure_defaults(void **state)
{
    (void)state;
    config c;
    config_default(&c);
    assert_int_equal(config_finish(&c, errbuf, sizeof errbuf), RFBI_OK);
    assert_int_equal((int)c.prob.model.n_stories, 5);
    assert_true(c.prob.model.Tb == 2.0 && c.prob.model.alpha == 1.0 && c.prob.model.xi[4] == 0.14);
    assert_string_equal(c.input, "M7.3");
    assert_true(c.prob.spectrum.kind == SPECTRUM_CP && c.prob.spectrum.fg == 4.03);
}

static void test_a_comma_list_sets_one_ratio_per_mode(void **state)
{
    (void)state;
    config c;
    config_default(&c);
    assert_int_equal(config_set(&c, "N", "3", "t", errbuf, sizeof errbuf), RFBI_OK);
    assert_int_equal(config_set(&c, "xi", "0.02,0.03,0.04", "t", errbuf, sizeof errbuf), RFBI_OK);
    assert_int_equal(config_finish(&c, errbuf, sizeof errbuf), RFBI_OK);
    assert_true(c.prob.model.xi[0] == 0.02 && c.prob.model.xi[2] == 0.04);
    assert_int_equal(config_set(&c, "xi", "0.05", "t", errbuf, sizeof errbuf), RFBI_OK);
    assert_int_equal(config_finish(&c, errbuf, sizeof errbuf), RFBI_OK);
    assert_true(c.prob.model.xi[1] == 0.05);
}

static void test_bad_values_name_their_key(void **state)
{
    (void)state;
    const char *bad[][2] = {{"Ts", "abc"}, {"Ts", "0"}, {"Tb", "-2"}, {"N", "0"},
                            {"N", "2.5"}, {"N", "100000"}, {"xi_b", "-0.1"},
                            {"xi", "0.1,x"}, {"xi", "0.1,-0.2"}, {"input", "M9"},
                            {"damping", "rayleigh"}, {"G0", "nan"}, {"Ts", "1e999"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        config c;
        config_default(&c);
        assert_int_equal(config_set(&c, bad[i][0], bad[i][1], "t", errbuf, sizeof errbuf),
                         RFBI_EINVAL);
        char want[40];
        snprintf(want, sizeof want, "'%s'", bad[i][0]);
        assert_non_null(strstr(errbuf, want));
    }
    config c;
    config_default(&c);
    assert_int_equal(config_set(&c, "Tz", "1", "t", errbuf, sizeof errbuf), RFBI_EINVAL);
    assert_non_null(strstr(errbuf, "unknown key 'Tz'"));
}

static void test_whole_configuration_checks_name_where_each_key_was_set(void **state)
{
    (void)state;
    config c;
    config_default(&c);
    config_set(&c, "mu", "0.05", "a.ini:2", errbuf, sizeof errbuf);
    config_set(&c, "xi_e", "0.1", "command line", errbuf, sizeof errbuf);
    assert_int_equal(config_finish(&c, errbuf, sizeof errbuf), RFBI_EINVAL);
    assert_non_null(strstr(errbuf, "a.ini:2"));
    assert_non_null(strstr(errbuf, "'xi_e'"));

    config_default(&c);
    config_set(&c, "xi", "0.05,0.07", "b.ini:4", errbuf, sizeof errbuf);
    assert_int_equal(config_finish(&c, errbuf, sizeof errbuf), RFBI_EINVAL);
    assert_non_null(strstr(errbuf, "b.ini:4: key 'xi'"));

    config_default(&c);
    config_set(&c, "input", "white", "command line", errbuf, sizeof errbuf);
    assert_int_equal(config_finish(&c, errbuf, sizeof errbuf), RFBI_EINVAL);
    assert_non_null(strstr(errbuf, "G0"));

    config_default(&c);
    config_set(&c, "S0", "100", "command line", errbuf, sizeof errbuf);
    assert_int_equal(config_finish(&c, errbuf, sizeof errbuf), RFBI_EINVAL);
    assert_non_null(strstr(errbuf, "input=cp"));
}

static void test_custom_clough_penzien_keys_default_to_M73(void **state)
{
    (void)state;
    config c;
    config_default(&c);
    config_set(&c, "input", "cp", "t", errbuf, sizeof errbuf);
    config_set(&c, "fg", "2.5", "t", errbuf, sizeof errbuf);
    assert_int_equal(config_finish(&c, errbuf, sizeof errbuf), RFBI_OK);
    assert_true(c.prob.spectrum.fg == 2.5 && c.prob.spectrum.fm == 3.56);
    assert_rel(c.prob.spectrum.S0, 865.80e-4, 1e-15, "S0");
}

static void test_an_ini_file_sets_keys_and_reports_bad_lines(void **state)
{
    (void)state;
    config c;
    int line;
    config_default(&c);
    const char *p = write_tmp("; a comment\nTs = 1.5\n\n# another\nxi_b = 0.2\n");
    assert_int_equal(config_load_ini(&c, p, &line, errbuf, sizeof errbuf), RFBI_OK);
    assert_true(c.prob.model.Ts == 1.5 && c.prob.model.xi_b == 0.2);
    unlink(p);

    config_default(&c);
    p = write_tmp("Ts = 1.5\nTb 2.0\n");
    assert_int_equal(config_load_ini(&c, p, &line, errbuf, sizeof errbuf), RFBI_EFORMAT);
    assert_int_equal(line, 2);
    unlink(p);

    config_default(&c);
    p = write_tmp("Ts = 1.5\n\nxi_b = 0.2\nbogus = 1\n");
    assert_int_equal(config_load_ini(&c, p, &line, errbuf, sizeof errbuf), RFBI_EINVAL);
    assert_int_equal(line, 4);
    assert_non_null(strstr(errbuf, "'bogus'"));
    unlink(p);

    config_default(&c);
    p = write_tmp("[model]\nTs = 1\n");
    assert_int_equal(config_load_ini(&c, p, &line, errbuf, sizeof errbuf), RFBI_EFORMAT);
    unlink(p);

    assert_int_equal(config_load_ini(&c, "/nonexistent/rfbi.ini", &line, errbuf, sizeof errbuf),
                     RFBI_EIO);
    assert_int_equal(config_load_ini(&c, "/tmp", &line, errbuf, sizeof errbuf), RFBI_EIO);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_defaults_are_the_figure_defaults),
        cmocka_unit_test(test_a_comma_list_sets_one_ratio_per_mode),
        cmocka_unit_test(test_bad_values_name_their_key),
        cmocka_unit_test(test_whole_configuration_checks_name_where_each_key_was_set),
        cmocka_unit_test(test_custom_clough_penzien_keys_default_to_M73),
        cmocka_unit_test(test_an_ini_file_sets_keys_and_reports_bad_lines),
    };
    return cmocka_run_group_tests_name("config", tests, NULL, NULL);
}
