/*
 * nlstats.h — the statistics of the nonlinear stick-slip model that the
 * figures and the report quote, for every output at once, through the keyed
 * cache (qcache.h): a Monte Carlo ensemble beside its equivalent
 * linearization, and the peaks under a recorded motion beside the peaks
 * predicted from the linearized sigma.  The figures (plot.c) and the
 * report's queries (query.c) read the same vectors, so a report value is
 * the figure's value, and a configuration run for a figure is not run again
 * for the report when both share a cache folder.
 */
#ifndef NLSTATS_H
#define NLSTATS_H

#include "core/engine.h"
#include "core/problem.h"
#include "nonlinear/montecarlo.h"
#include "core/qcache.h"
#include "nonlinear/record.h"

#include <stddef.h>

/* Per output k of a Monte Carlo vector v, v[NLSTATS_MC_PER * k + j]: */
enum {
    NLSTATS_MC_EL = 0,    /* sigma of the equivalent linearization of the same mu */
    NLSTATS_MC_SIGMA,     /* sigma_mc */
    NLSTATS_MC_LO,        /* its 95 % interval */
    NLSTATS_MC_HI,
    NLSTATS_MC_PEAK,      /* mean peak |x| over the window */
    NLSTATS_MC_PRED,      /* predicted mean peak: Der Kiureghian's factor x sigma_el */
    NLSTATS_MC_PRED_DAV,  /* the same with Davenport's factor */
    NLSTATS_MC_PER
};

/* Per output k of a record vector v, v[NLSTATS_REC_PER * k + j], and after
   the nq outputs NLSTATS_REC_EXTRA values of the record itself: */
enum {
    NLSTATS_REC_PEAK = 0, /* max |x(t)| of the nonlinear response to the record */
    NLSTATS_REC_PRED,     /* Der Kiureghian's factor over D_5-95 x the EL sigma of c's input */
    NLSTATS_REC_PER
};
#define NLSTATS_REC_DURATION(nq) (NLSTATS_REC_PER * (nq))     /* D_5-95, s */
#define NLSTATS_REC_PGA(nq) (NLSTATS_REC_PER * (nq) + 1)      /* max |ag|, m/s^2 */
#define NLSTATS_REC_ARIAS(nq) (NLSTATS_REC_PER * (nq) + 2)    /* pi / (2 g) int ag^2 dt, m/s */
#define NLSTATS_REC_FPEAK(nq) (NLSTATS_REC_PER * (nq) + 3)    /* predominant frequency, Hz:
    where the Fourier amplitude spectrum, averaged over a 0.2 Hz band, peaks on 0.1-10 Hz */
#define NLSTATS_REC_EXTRA 4

/*
 * The Monte Carlo vector of problem p run with options o, computed on a
 * miss with e for the linearized side.  *v points into the cache (valid
 * until qcache_free); *nq receives the outputs (model.h order).  Errors:
 * those of montecarlo_problem_run and montecarlo_result_stat, and
 * RFBI_ENOMEM.
 */
int nlstats_mc(engine *e, const problem *p, const montecarlo_opts *o, qcache *qc,
               const double **v, size_t *nq);

/*
 * The record vector of problem p under the record rec (read by the caller),
 * integrated through the stick-slip model with the integrator and substeps
 * of `to` (its output_dt and from are not used: the peaks are those of the
 * continuous motion over the whole record); the prediction uses p's input
 * spectrum.  rec_key names
 * the record in the cache key (its path, column and units: two records with
 * the same rec_key must be the same).  Errors: RFBI_EINVAL (NULL), and those
 * of timehist and engine.
 */
int nlstats_record(engine *e, const problem *p, const record *rec, const char *rec_key,
                   const timehist_opts *to, qcache *qc, const double **v, size_t *nq);

#endif
