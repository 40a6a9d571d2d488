/*
 * figdiff_cli.c — the figdiff program (build/bin/figdiff).
 *
 *   figdiff [--tol T] [--diff OUT.png] BASELINE.png RESULT.png
 *   figdiff --data [--rtol R] [--atol A] BASELINE.dat RESULT.dat
 *
 *   figdiff --help | --version      (stdout, exit 0)
 *
 * Exit status: 0 alike (within the tolerance), 1 different, 2 error (a
 * missing or corrupt file, sizes that differ, a bad argument), each said in
 * one line.  Image tolerance: RMS in 0-255 units, default 2 (as matplotlib's
 * image comparison); data: |a - b| <= atol + rtol |b|, defaults 1e-9 and
 * 1e-300.
 */
#include "api/rfbi.h"
#include "figures/figdiff.h"
#include "core/errors.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
    "usage: figdiff [--tol T] [--diff OUT.png] BASELINE.png RESULT.png\n"
    "       figdiff --data [--rtol R] [--atol A] BASELINE.dat RESULT.dat\n"
    "       figdiff --help | --version\n";

/* A bad command line: the usage on stderr, exit 2. */
static int usage(void)
{
    fputs(usage_text, stderr);
    return 2;
}

/* --help and --version: text on stdout, its write checked (exit 1 if lost). */
static int say(const char *text)
{
    if (fputs(text, stdout) < 0 || fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "figdiff: cannot write to standard output\n");
        return 1;
    }
    return 0;
}

static int number(const char *opt, const char *s, double *x)
{
    char *end;
    *x = strtod(s, &end);
    if (end == s || *end || !isfinite(*x) || *x < 0.0) {
        fprintf(stderr, "figdiff: option %s: '%s' is not a non-negative number\n", opt, s);
        return 0;
    }
    return 1;
}

int main(int argc, char **argv)
{
    int data = 0;
    double tol = 2.0, rtol = 1e-9, atol = 1e-300;
    const char *diff = NULL, *files[2] = {NULL, NULL};
    size_t nf = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            return say(usage_text);
        } else if (strcmp(a, "--version") == 0) {
            char v[256];
            snprintf(v, sizeof v, "figdiff (rfbi %s)\n", rfbi_version());
            return say(v);
        } else if (strcmp(a, "--data") == 0) {
            data = 1;
        } else if ((strcmp(a, "--tol") == 0 || strcmp(a, "--rtol") == 0 ||
                    strcmp(a, "--atol") == 0 || strcmp(a, "--diff") == 0) && i + 1 < argc) {
            const char *v = argv[++i];
            if (strcmp(a, "--diff") == 0)
                diff = v;
            else if (!number(a, v, strcmp(a, "--tol") == 0 ? &tol : strcmp(a, "--rtol") == 0 ? &rtol : &atol))
                return 2;
        } else if (a[0] == '-' && a[1]) {
            return usage();
        } else if (nf < 2) {
            files[nf++] = a;
        } else {
            return usage();
        }
    }
    if (nf != 2)
        return usage();
    char err[1024] = "";
    if (data) {
        figdiff_data_result r;
        int st = figdiff_data(files[0], files[1], rtol, atol, &r, err, sizeof err);
        if (st != RFBI_OK) {
            fprintf(stderr, "figdiff: %s\n", err);
            return 2;
        }
        if (r.differ || r.header_line) {
            printf("figdiff: data %s vs %s:", files[0], files[1]);
            if (r.differ)
                printf(" differ at data row %zu (x = %.15g), column %zu: %.17g vs %.17g "
                       "(relative %.3g; rtol %g, atol %g)",
                       r.row, r.x, r.col, r.a, r.b, r.rel, rtol, atol);
            else
                printf(" every value alike");
            if (r.header_line)
                printf("; header line %zu differs: '%s' vs '%s'", r.header_line, r.header_a,
                       r.header_b);
            printf("\n");
            return 1;
        }
        printf("figdiff: data %s vs %s: alike (%zu values in %zu rows, largest relative "
               "difference %.3g)\n",
               files[0], files[1], r.values, r.rows, r.max_rel);
        return 0;
    }
    figdiff_image_result r;
    int st = figdiff_images(files[0], files[1], diff, &r, err, sizeof err);
    if (st != RFBI_OK) {
        fprintf(stderr, "figdiff: %s\n", err);
        return 2;
    }
    const int same = r.rms <= tol;
    printf("figdiff: %s vs %s: RMS %.4f (tolerance %g, %dx%d, %zu channels): %s\n", files[0],
           files[1], r.rms, tol, r.width, r.height, r.channels, same ? "alike" : "different");
    return same ? 0 : 1;
}
