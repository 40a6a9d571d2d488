/*
 * fuzz_figdef.c — the figure-definition reader (figdef_load), and the
 * gnuplot script of every panel it accepts (gnuplot_script), which must hold
 * no backquote: nothing of a definition may run in gnuplot.
 */
#include "fuzzutil.h"
#include "core/errors.h"
#include "figures/figdef.h"
#include "figures/gnuplot.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    static figdef_file f;
    char err[1024];
    int line, fd;
    const char *path = fuzz_file(data, n, &fd);
    if (figdef_load(path, &f, &line, err, sizeof err) == RFBI_OK)
        for (size_t i = 0; i < f.npanels; i++) {
            sbuf gp;
            sbuf_init(&gp);
            if (gnuplot_script(&f, &f.panels[i], NULL, 0, &gp) == RFBI_OK && strchr(sbuf_text(&gp), '`'))
                abort();
            sbuf_free(&gp);
        }
    close(fd);
    return 0;
}
