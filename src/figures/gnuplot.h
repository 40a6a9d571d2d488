/*
 * gnuplot.h — a figure panel's gnuplot script, and gnuplot run on it: the
 * PNG (pngcairo) and PDF (pdfcairo) that gnuplot makes from the script and
 * the panel's data file (panel.h).  Every string of a definition that
 * reaches the script (titles, labels, legends) is escaped for gnuplot's
 * double quotes.
 */
#ifndef RFBI_GNUPLOT_H
#define RFBI_GNUPLOT_H

#include "core/sbuf.h"
#include "figures/figdef.h"

#include <stddef.h>

/*
 * Append the gnuplot script of panel p to gp: it reads <id>.dat from its
 * own folder and writes <out>.png and <out>.pdf, out = "<id>" unless the
 * caller sets it (gnuplot -e "out='...'").  The panel is drawn at the size
 * the report prints it (the figure's size, cm), its text at FIGDEF_FONT_PT;
 * each curve's markers fall evenly along the plotted axis (linear or
 * logarithmic), staggered from curve to curve, at the rows nearest those
 * places among x[0..nx-1], the data rows' x (panel_data_grid; NULL: the
 * definition's own grid); every line style and marker is explained in the
 * legend.  Errors: those of the builder.
 */
int gnuplot_script(const figdef_file *f, const figdef_panel *p, const double *x, size_t nx,
                   sbuf *gp);

/*
 * Run "gnuplot -e out='<outbase>' <script>" in folder dir, then date the
 * PDF (gnuplot_pdf_date).  Errors: RFBI_EIO (gnuplot missing or failed: err
 * holds the first line of its complaint).
 */
int gnuplot_run(const char *dir, const char *script, const char *outbase, char *err,
                size_t errlen);

/*
 * Set the /CreationDate of the PDF at path to SOURCE_DATE_EPOCH (UTC), in
 * place and at the same length, so that the same inputs give the same bytes
 * (cairo 1.16, which gnuplot's pdfcairo uses, stamps the wall clock and
 * ignores SOURCE_DATE_EPOCH).  Unset: nothing is done.  Errors: RFBI_EINVAL
 * (not a number), RFBI_EIO, RFBI_EFORMAT (a date of another length).
 */
int gnuplot_pdf_date(const char *path);

#endif
