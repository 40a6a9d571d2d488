/*
 * provenance.h — what the report says it was made with: rfbi's version and
 * commit date, LAPACK and BLAS as actually linked (the shared object that
 * holds them, by dladdr and realpath, or else the archive the build linked
 * statically), cairo, FFTW, and the first line of gnuplot's, pandoc's and
 * pdflatex's --version.  Never the clock: the date is SOURCE_DATE_EPOCH's.
 */
#ifndef RFBI_PROVENANCE_H
#define RFBI_PROVENANCE_H

#include "report/rquery.h"

/* What the program was built with, which it alone knows (the CLI bakes it
   in from build/version.h). */
typedef struct {
    const char *version;        /* rfbi's */
    const char *lapack_archive; /* the archives LAPACK and BLAS were linked */
    const char *blas_archive;   /* from statically; NULL or "": not known */
    const char *commit_epoch;   /* the sources' commit time, s since 1970, as baked in at
                                   build: the date when SOURCE_DATE_EPOCH is unset (NULL
                                   or "": not known) */
} provenance_build;

/*
 * Set the meta items of q (rquery_set_meta): version, commit_date, lapack,
 * blas, cairo, fftw, gnuplot, pandoc, pdflatex, cc.  LAPACK and BLAS are
 * named by the shared object that defines dgeev_ and dgemm_ when one does,
 * else by b's archives ("linked statically from ...").  Errors: those of
 * rquery_set_meta (RFBI_ENOMEM).
 */
int provenance_set(rquery *q, const provenance_build *b);

#endif
