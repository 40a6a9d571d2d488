/*
 * provenance.h — what the report says it was made with: rfbi's version and
 * commit date, LAPACK and BLAS as actually linked (dladdr, then realpath),
 * cairo, FFTW, and the first line of gnuplot's, pandoc's and pdflatex's
 * --version.  Never the clock: the date is SOURCE_DATE_EPOCH's.
 */
#ifndef RFBI_PROVENANCE_H
#define RFBI_PROVENANCE_H

#include "report/rquery.h"

/*
 * Set the meta items of q (rquery_set_meta): version (given: the CLI bakes
 * it in), commit_date, lapack, blas, cairo, fftw, gnuplot, pandoc, pdflatex,
 * cc.  Errors: those of rquery_set_meta (RFBI_ENOMEM).
 */
int provenance_set(rquery *q, const char *version);

#endif
