/*
 * panel_impl.h — internal to the panels' data (panel.c: the sweeps, the
 * PSDs and the record and sigma kinds of the nonlinear model; panel_mc.c:
 * the Monte Carlo statistics kinds mcstat, mcpsd and mcmap): the helpers
 * the two files share.  No other file includes it.
 */
#ifndef RFBI_PANEL_IMPL_H
#define RFBI_PANEL_IMPL_H

#include "core/engine.h"
#include "core/qcache.h"
#include "core/sbuf.h"
#include "figures/figdef.h"
#include "figures/panel.h"
#include "input/config.h"

#include <stddef.h>

/* Index of output name of the finished configuration c; -1 if none. */
long panel_output_index(const config *c, const char *name);

/* Curve cv's configuration: rfbi's defaults, the figure's, the curve's and
   extra (NULL: none), not finished.  Errors: RFBI_EINVAL with err. */
int panel_curve_config(const figdef_file *f, const figdef_curve *cv, const char *extra,
                       config *c, char *err, size_t errlen);

/* The data file's lines every kind shares: the curves' configurations. */
void panel_dat_curves(sbuf *dat, const figdef_file *f, const figdef_panel *p, int with_ratio);

/* The np rows of nc round-trip numbers. */
void panel_dat_rows(sbuf *dat, const double *v, size_t np, size_t nc);

/* The x of the np rows of v (nc columns, x first) into grid (NULL: none).
   Errors: RFBI_ENOMEM. */
int panel_grid_of(const double *v, size_t np, size_t nc, panel_grid *grid);

/* The end of every kind's data file: the columns line ended, then the np
   rows of nc numbers of v, and their x into grid (NULL: none).  Errors:
   those of the builder, RFBI_ENOMEM. */
int panel_dat_finish(sbuf *dat, const double *v, size_t np, size_t nc, panel_grid *grid);

/* The Monte Carlo statistics kinds (panel_mc.c), as panel_data_grid. */
int panel_data_mc(engine *e, qcache *qc, const figdef_file *f, const figdef_panel *p,
                  sbuf *dat, panel_grid *grid, char *err, size_t errlen);

#endif
