/*
 * fig1_main.c — the rfbi-fig1 program (build/rfbi-fig1, installed beside
 * rfbi): the one part of rfbi that draws with cairo.  `rfbi fig1` runs it,
 * so that rfbi itself does not load cairo and the fifteen libraries cairo
 * brings (X11, xcb, fontconfig, freetype, ...): on the machines measured in
 * BENCHMARKS.md that loading was a fifth of a 2000-point sweep's run.
 *
 *   rfbi-fig1 N PNG PDF
 *
 * Draws the schematic of Fig. 1 for N stories (1..12) to the files PNG and
 * PDF (figures/schematic.h); `rfbi fig1` checks its arguments first and
 * stages the files, so a user need not call this program.  Exit status: 0,
 * 1 when cairo could not draw or write (one line saying why), 2 for bad
 * arguments.
 */
#include "core/errors.h"
#include "figures/schematic.h"

#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv)
{
    char *end = NULL;
    const long n = argc == 4 ? strtol(argv[1], &end, 10) : 0;
    if (argc != 4 || !end || end == argv[1] || *end || n < 1 || n > 12) {
        fprintf(stderr, "usage: rfbi-fig1 N PNG PDF   (N: 1..12 stories; run by rfbi fig1)\n");
        return 2;
    }
    const int st = schematic_draw((size_t)n, argv[2], argv[3]);
    if (st != RFBI_OK) {
        fprintf(stderr, "rfbi-fig1: %s\n", rfbi_strerror(st));
        return 1;
    }
    return 0;
}
