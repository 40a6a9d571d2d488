/*
 * fuzz_config.c — the configuration reader: an INI file (config_load_ini),
 * then the whole configuration's checks (config_finish); the first line of
 * the input is also tried as a command line's KEY=VALUE (config_set).
 */
#include "fuzzutil.h"
#include "core/errors.h"
#include "input/config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    static config c;
    char err[CONFIG_ERR_MAX];
    int line, fd;
    config_default(&c);
    const char *path = fuzz_file(data, n, &fd);
    if (config_load_ini(&c, path, &line, err, sizeof err) == RFBI_OK)
        config_finish(&c, err, sizeof err);
    close(fd);
    char *s = fuzz_string(data, n);
    s[strcspn(s, "\n")] = '\0';
    char *eq = strchr(s, '=');
    if (eq) {
        *eq = '\0';
        config_default(&c);
        if (config_set(&c, s, eq + 1, "fuzz", err, sizeof err) == RFBI_OK)
            config_finish(&c, err, sizeof err);
    }
    free(s);
    return 0;
}
