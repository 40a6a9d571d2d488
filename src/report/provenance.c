/*
 * provenance.c — the report's provenance; see provenance.h.
 */
#define _GNU_SOURCE /* dladdr, RTLD_DEFAULT: the provenance names the libraries linked */
#include "report/provenance.h"
#include "core/errors.h"

#include <cairo.h>
#include <dlfcn.h>
#include <fftw3.h>
#include <lapacke.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* The first line a command prints, or "(not found)". */
static void tool_version(const char *cmd, char *out, size_t size)
{
    snprintf(out, size, "(not found)");
    FILE *pp = popen(cmd, "r");
    if (!pp)
        return;
    char line[256];
    if (fgets(line, sizeof line, pp)) {
        line[strcspn(line, "\r\n")] = '\0';
        snprintf(out, size, "%s", line);
    }
    pclose(pp);
}

/* The file a path names, links resolved (the path itself when it cannot
   be), cut to size - 1 bytes. */
static void real_path(const char *path, char *out, size_t size)
{
    char real[PATH_MAX];
    const char *src = realpath(path, real) ? real : path;
    size_t n = strlen(src);
    if (n >= size)
        n = size - 1;
    memcpy(out, src, n);
    out[n] = '\0';
}

/* The shared object that defines symbol sym, or else (a static link, whose
   symbols the dynamic table does not hold) the archive it came from. */
static void library_of(const char *sym, const char *archive, char *out, size_t size)
{
    static const char words[] = "linked statically from ";
    Dl_info info;
    void *p = dlsym(RTLD_DEFAULT, sym);
    if (p && dladdr(p, &info) && info.dli_fname) {
        real_path(info.dli_fname, out, size);
    } else if (archive && *archive && size > sizeof words) {
        snprintf(out, size, "%s", words);
        real_path(archive, out + sizeof words - 1, size - (sizeof words - 1));
    } else {
        snprintf(out, size, "(statically linked)");
    }
}

/* The report's provenance: what was linked and found now, never the clock. */
int provenance_set(rquery *q, const provenance_build *b)
{
    char buf[8192];
    int st = rquery_set_meta(q, "version", b->version);
    /* the date: SOURCE_DATE_EPOCH (make sets it to the sources' commit), else
       the commit's own baked in at build, so that rfbi run outside make dates
       its report alike; never the clock */
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    if (!(sde && *sde))
        sde = b->commit_epoch;
    time_t t = sde && *sde ? (time_t)strtoll(sde, NULL, 10) : 0;
    struct tm tm;
    if (gmtime_r(&t, &tm))
        strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "commit_date", sde && *sde ? buf : "(commit date unknown)");
    int maj, min, pat;
    LAPACKE_ilaver(&maj, &min, &pat);
    char lib[4096];
    library_of("dgeev_", b->lapack_archive, lib, sizeof lib);
    snprintf(buf, sizeof buf, "LAPACK %d.%d.%d (%s)", maj, min, pat, lib);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "lapack", buf);
    library_of("dgemm_", b->blas_archive, lib, sizeof lib);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "blas", lib);
    /* the cairo of rfbi-fig1, which draws Fig. 1: the version of the headers
       this build compiled against (rfbi itself does not load cairo) */
    snprintf(buf, sizeof buf, "cairo %s", CAIRO_VERSION_STRING);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "cairo", buf);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "fftw", fftw_version);
    tool_version("gnuplot --version 2>/dev/null", buf, sizeof buf);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "gnuplot", buf);
    tool_version("pandoc --version 2>/dev/null", buf, sizeof buf);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "pandoc", buf);
    tool_version("pdflatex --version 2>/dev/null", buf, sizeof buf);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "pdflatex", buf);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "cc", "gcc " __VERSION__);
    return st;
}

