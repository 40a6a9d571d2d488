/*
 * reportgen.h — everything the report computes: Table 1 and Table 2 as
 * used, the figure blocks and their computed paragraphs, the fixed vs
 * isolated reduction tables of every Table 2 configuration, the paper's
 * seven conclusions beside their evidence and a verdict, the verification
 * (the largest Lyapunov-quadrature difference over every configuration the
 * report computes, and the Eq. (8) check), and how the report was made.
 * Each becomes a placeholder value (report.h) in both formats.
 */
#ifndef REPORTGEN_H
#define REPORTGEN_H

#include "figdef.h"
#include "report.h"

#include <stddef.h>

typedef struct {
    const char *command;       /* the command line that made the report */
    const char *figdir;        /* where the panel images are, relative to the report */
    const char *datadir;       /* where the panel data files (<id>.dat) are read from */
    const char *gnuplot_version;
    double started;            /* monotonic seconds at the start of the run */
} report_meta;

/*
 * Compute every value and define it in v.  figs: the figure definitions
 * (each panel gets {{figure_<id>}}).  Errors: those of the engine, and
 * RFBI_ENOMEM; err says which computation failed.
 */
int report_compute(const figdef_file *figs, size_t nfigs, const report_meta *meta,
                   report_vars *v, char *err, size_t errlen);

#endif
