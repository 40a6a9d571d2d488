/*
 * cmd_figures.c — rfbi figures: every panel of each figure definition
 * (figures/fig*.ini) to files: data, gnuplot script, PNG and PDF.  A
 * figure's files are made in a staging folder of the run's own and renamed
 * into place together once all are complete.
 */
#include "cli/args.h"
#include "cli/commands.h"
#include "core/errors.h"
#include "core/qcache.h"
#include "figures/figdef.h"
#include "figures/gnuplot.h"
#include "figures/panel.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const cli_command command = {
    "figures",
    "usage: rfbi figures [--out DIR] [--cache DIR] [--threads N] FIGURE.ini ...\n"
    "       rfbi figures --tolerances FIGURE.ini ...\n\n"
    "Computes every panel of each figure definition and writes, in DIR (default\n"
    "the current folder), <panel>.dat (the data, every column named in its header),\n"
    "<panel>.gp (the gnuplot script) and, by gnuplot, <panel>.png and <panel>.pdf.\n"
    "--cache keeps the Monte Carlo and record statistics in DIR for the report;\n"
    "--threads sets the sweeps' threads (0, the default: one per processor).\n"
    "--tolerances computes nothing: it prints each panel's figure-check tolerances,\n"
    "one line a panel: id, tol_png (RMS, 0-255 units), tol_data (relative).\n",
    CLI_OPT_OUT | CLI_OPT_CACHE | CLI_OPT_THREADS | CLI_OPT_TOLERANCES,
    0,
    CLI_TABLE,
    "",
    0,
};

/* One panel: data, script, then gnuplot's PNG and PDF under a base name of
   this run's own (mkstemp reserves it), each renamed into place when
   complete; whatever fails, no temporary is left.  Returns an exit status. */
static int panel_write(engine *e, qcache *qc, size_t threads, const char *out,
                       const figdef_file *f, const figdef_panel *p)
{
    char err[2 * CONFIG_ERR_MAX], path[8192], base[8192], from[8300];
    sbuf dat, gp;
    sbuf_init(&dat);
    sbuf_init(&gp);
    int rc = 0;
    panel_grid grid = {NULL, 0};
    int st = panel_data_grid(e, qc, threads, f, p, &dat, &grid, err, sizeof err);
    if (st != RFBI_OK) {
        cli_fail("%s: panel [%s]: %s%s%s", f->path, p->id, rfbi_strerror(st), err[0] ? ": " : "",
                 err);
        rc = st == RFBI_EINVAL ? CLI_EXIT_INPUT : CLI_EXIT_NUMERIC;
    }
    if (rc == 0 && gnuplot_script(f, p, grid.x, grid.n, &gp) != RFBI_OK)
        rc = cli_fail("%s", rfbi_strerror(RFBI_ENOMEM));
    free(grid.x);
    if (rc == 0) {
        snprintf(path, sizeof path, "%s/%s.dat", out, p->id);
        if (sbuf_write_file(&dat, path) == RFBI_OK) {
            snprintf(path, sizeof path, "%s/%s.gp", out, p->id);
            if (sbuf_write_file(&gp, path) != RFBI_OK)
                rc = cli_fail("cannot write %s", path);
        } else {
            rc = cli_fail("cannot write %s", path);
        }
    }
    int reserved = 0;
    if (rc == 0) {
        snprintf(base, sizeof base, "%s/.%s.XXXXXX", out, p->id);
        const int fd = mkstemp(base);
        if (fd < 0)
            rc = cli_fail("cannot write in %s", out);
        else
            close(fd);
        reserved = fd >= 0;
    }
    const char *name = reserved ? strrchr(base, '/') + 1 : "";
    if (rc == 0) {
        snprintf(path, sizeof path, "%s.gp", p->id);
        if (gnuplot_run(out, path, name, err, sizeof err) != RFBI_OK)
            rc = cli_fail("%s", err);
    }
    for (int x = 0; x < 2 && reserved; x++) {
        const char *ext = x ? "pdf" : "png";
        snprintf(from, sizeof from, "%s.%s", base, ext);
        snprintf(path, sizeof path, "%s/%s.%s", out, p->id, ext);
        if (rc == 0 && rename(from, path) != 0)
            rc = cli_fail("cannot write %s", path);
        if (rc != 0)
            remove(from);
    }
    if (reserved)
        remove(base);
    sbuf_free(&dat);
    sbuf_free(&gp);
    return rc;
}

static const char *const exts[] = {"dat", "gp", "png", "pdf"};

/* Move the files of every panel of f from the staging folder stage into
   out (or, when rc is not 0, remove them), then the folder itself.  The
   panels were all computed before the first is moved: a figure's files are
   replaced together, by renames alone.  Returns rc, or an exit status. */
static int stage_finish(int rc, const char *stage, const char *out, const figdef_file *f)
{
    char from[8300], to[8300];
    for (size_t pi = 0; pi < f->npanels; pi++)
        for (size_t x = 0; x < sizeof exts / sizeof exts[0]; x++) {
            snprintf(from, sizeof from, "%s/%s.%s", stage, f->panels[pi].id, exts[x]);
            snprintf(to, sizeof to, "%s/%s.%s", out, f->panels[pi].id, exts[x]);
            if (rc == 0 && rename(from, to) != 0)
                rc = cli_fail("cannot write %s", to);
            if (rc != 0)
                remove(from);
        }
    rmdir(stage);
    return rc;
}

int cmd_figures(int argc, char **argv)
{
    /* parse */
    cli_args a;
    cli_parse(&command, argc, argv, &a);
    const char *out = a.out ? a.out : ".";
    figdef_file *defs = cli_load_definitions(command.name, &a);
    if (a.tolerances) {
        sbuf sb;
        sbuf_init(&sb);
        for (int fi = 0; fi < a.noperands; fi++)
            for (size_t pi = 0; pi < defs[fi].npanels; pi++)
                sbuf_printf(&sb, "%s %.17g %.17g\n", defs[fi].panels[pi].id,
                            defs[fi].panels[pi].tol_png, defs[fi].panels[pi].tol_data);
        const int rc = cli_emit(&sb);
        sbuf_free(&sb);
        free(defs);
        return rc;
    }
    cli_ensure_dir(out);

    /* compute and write, panel by panel */
    engine *e = NULL;
    qcache *qc = NULL;
    if (engine_alloc(&e) != RFBI_OK || qcache_alloc(a.cache, &qc) != RFBI_OK) {
        engine_free(e);
        free(defs);
        return cli_fail("cannot open the cache folder %s", a.cache ? a.cache : "");
    }
    int rc = 0;
    for (int fi = 0; fi < a.noperands && rc == 0; fi++) {
        const figdef_file *f = &defs[fi];
        const double t0 = cli_seconds();
        /* every panel into a staging folder of this run's own, then all
           into out: an interrupted run leaves the figure as it was */
        char stage[4096];
        if (snprintf(stage, sizeof stage, "%s/.%s.XXXXXX", out, f->id) >= (int)sizeof stage ||
            !mkdtemp(stage)) {
            rc = cli_fail("cannot write in %s", out);
            break;
        }
        for (size_t pi = 0; pi < f->npanels && rc == 0; pi++)
            rc = panel_write(e, qc, a.threads, stage, f, &f->panels[pi]);
        rc = stage_finish(rc, stage, out, f);
        if (rc == 0)
            fprintf(stderr, "rfbi: %s: %zu panel%s (%s .. %s) in %.2f s\n", f->id, f->npanels,
                    f->npanels == 1 ? "" : "s", f->panels[0].id, f->panels[f->npanels - 1].id,
                    cli_seconds() - t0);
    }
    engine_free(e);
    qcache_free(qc);
    free(defs);
    return rc;
}
