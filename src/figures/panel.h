/*
 * panel.h — the data of a figure panel from its definition (figdef.h): a
 * header stating every curve's configuration and naming every column, then
 * rows of numbers written so that they round-trip (%.17g).  The sweep
 * kinds compute their points through the sweep runner (core/sweep.h) on
 * the thread pool; the nonlinear kinds through nlstats.h's cache.
 */
#ifndef RFBI_PANEL_H
#define RFBI_PANEL_H

#include "core/engine.h"
#include "core/qcache.h"
#include "core/sbuf.h"
#include "figures/figdef.h"

#include <stddef.h>

/*
 * Compute panel p of figure f and append its data file text to dat.
 * Columns: x, then for every curve c and quantity q, c * nq + q + 2 (1-based);
 * the header's "# columns:" line names them.  e is the engine of the
 * sequential parts; threads (0: one per processor) the pool of the sweeps.
 * Errors: RFBI_EINVAL (a quantity the configuration does not have; err
 * names it), and those of engine_sigma / engine_psd_*.  The nonlinear kinds
 * (montecarlo, peaks) take each point's statistics through qc (nlstats.h;
 * NULL: a cache for this call only), so a shared cache folder serves them
 * to the report without recomputing.
 */
int panel_data(engine *e, qcache *qc, size_t threads, const figdef_file *f,
               const figdef_panel *p, sbuf *dat, char *err, size_t errlen);

/* The x of every row of panel p's data, as panel_data_grid writes them: x
   (malloc'd, the caller frees) and their count. */
typedef struct {
    double *x;
    size_t n;
} panel_grid;

/* panel_data, and the rows' x into *grid (for the script's markers,
   gnuplot.h).  Errors: those of panel_data, RFBI_ENOMEM. */
int panel_data_grid(engine *e, qcache *qc, size_t threads, const figdef_file *f,
                    const figdef_panel *p, sbuf *dat, panel_grid *grid, char *err, size_t errlen);

#endif
