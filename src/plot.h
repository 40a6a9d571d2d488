/*
 * plot.h — a figure panel from its definition (figdef.h) to files: the data
 * file (a header stating every curve's configuration, then columns written
 * so they round-trip), the gnuplot script that plots it, and the PNG
 * (pngcairo) and PDF (pdfcairo) that gnuplot makes from the script.
 *
 * Files are written under a temporary name and renamed when complete, so an
 * interrupted run leaves the last good file in place.
 */
#ifndef PLOT_H
#define PLOT_H

#include "engine.h"
#include "figdef.h"
#include "qcache.h"
#include "sbuf.h"

#include <stddef.h>

/*
 * Compute panel p of figure f and append its data file text to dat.
 * Columns: x, then for every curve c and quantity q, c * nq + q + 2 (1-based).
 * Errors: RFBI_EINVAL (a quantity the configuration does not have; err
 * names it), and those of engine_sigma / engine_psd_*.  The nonlinear kinds
 * (montecarlo, peaks) take each point's statistics through qc (nlstats.h;
 * NULL: a cache for this call only), so a shared cache folder serves them
 * to the report without recomputing.
 */
int plot_panel_data(engine *e, qcache *qc, const figdef_file *f, const figdef_panel *p, sbuf *dat,
                    char *err, size_t errlen);

/* Append the gnuplot script of panel p to gp: it reads <id>.dat from its
   own folder and writes <out>.png and <out>.pdf, out = "<id>" unless the
   caller sets it (gnuplot -e "out='...'"). */
int plot_panel_script(const figdef_file *f, const figdef_panel *p, sbuf *gp);

/*
 * Run "gnuplot -e out='<outbase>' <script>" in folder dir.  Errors:
 * RFBI_EIO (gnuplot missing or failed: err holds the first line of its
 * complaint).
 */
int plot_gnuplot_run(const char *dir, const char *script, const char *outbase, char *err,
                     size_t errlen);

/* Write text to path via path.tmp and rename.  Errors: RFBI_EIO. */
int plot_write_atomic(const char *path, const char *text, size_t len);

/*
 * Set the /CreationDate of the PDF at path to SOURCE_DATE_EPOCH (UTC), in
 * place and at the same length, so that the same inputs give the same bytes
 * (cairo 1.16, which gnuplot's pdfcairo uses, stamps the wall clock and
 * ignores SOURCE_DATE_EPOCH).  Unset: nothing is done.  Errors: RFBI_EINVAL
 * (not a number), RFBI_EIO, RFBI_EFORMAT (a date of another length).
 */
int plot_pdf_date(const char *path);

#endif
