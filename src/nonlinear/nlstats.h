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
    NLSTATS_MC_PEAK,      /* mean peak |x| over the window (the event) */
    NLSTATS_MC_PRED,      /* predicted mean peak: Der Kiureghian's factor x sigma_el */
    NLSTATS_MC_PRED_DAV,  /* the same with Davenport's factor */
    NLSTATS_MC_PEAK_LO,   /* the mean peak's 95 % interval */
    NLSTATS_MC_PEAK_HI,
    NLSTATS_MC_FRAC,      /* the peak's fractiles (mcstats_fractiles: median, 84 %, 90 %),
                             each its value, then its interval's ends */
    NLSTATS_MC_PER = NLSTATS_MC_FRAC + 3 * MCSTATS_NFRAC
};

/* After the nq outputs, at v[NLSTATS_MC_PER * nq + j], the base (isolated;
   zeros on a fixed base), each statistic its value and interval's ends: */
enum {
    NLSTATS_MC_SLIP = 0,       /* mean share of the window sliding */
    NLSTATS_MC_EPISODES = 3,   /* mean slip episodes per second */
    NLSTATS_MC_OFFSET_RMS = 6, /* RMS of the window-mean offsets, m */
    NLSTATS_MC_OFFSET = 9,     /* |offset|: mean, then the fractiles (12 values) */
    NLSTATS_MC_RESIDUAL = 21,  /* |residual|: the same (12 values) */
    NLSTATS_MC_BASE = 33
};
/* ... then the plan: transient, window (s), the sample period P (s). */
#define NLSTATS_MC_PLAN 3
#define NLSTATS_MC_LEN(nq) (NLSTATS_MC_PER * (nq) + NLSTATS_MC_BASE + NLSTATS_MC_PLAN)
#define NLSTATS_MC_NQ(len) (((len) - NLSTATS_MC_BASE - NLSTATS_MC_PLAN) / NLSTATS_MC_PER)

/* Per output k of a reduction vector (nlstats_mc_pair), v[NLSTATS_RED_PER k + j],
   1 - isolated / fixed with its paired-bootstrap interval (value, low, high): */
enum {
    NLSTATS_RED_SIGMA = 0, /* of sigma */
    NLSTATS_RED_PEAK = 3,  /* of the mean peak */
    NLSTATS_RED_P84 = 6,   /* of the 84 % peak */
    NLSTATS_RED_PER = 9
};
#define NLSTATS_RED_RESAMPLES 2000 /* bootstrap resamples (seeded: the run's seed) */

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
 * The named statistics of the vectors below, by the names a report or a
 * figure uses.  Of an output (o: its NLSTATS_MC_PER slots): el sigma lo hi
 * peak peak_lo peak_hi pred pred_dav p50 p84 p90 (each also _lo, _hi), and
 * derived ones: rel = sigma / el - 1 and elerr = el / sigma - 1 (0 where the
 * two are equal, both 0 included: a base neither model moves; finite
 * where the linearization locks, el -> 0), with elerr_lo = el / hi - 1 and
 * elerr_hi = el / lo - 1, elerr's interval through sigma's.  Of the base (b: its
 * NLSTATS_MC_BASE slots): slip episodes offset_rms (each also _lo, _hi),
 * offset and residual (their magnitudes' mean; _p50 _p84 _p90; each also
 * _lo, _hi).  Of a reduction (r: an output's NLSTATS_RED_PER slots): sigma
 * peak p84 (each also _lo, _hi).  Errors: RFBI_EINVAL (no such name).
 */
int nlstats_mc_stat(const double *o, const char *name, double *out);
int nlstats_mc_base_stat(const double *b, const char *name, double *out);
int nlstats_mc_red_stat(const double *r, const char *name, double *out);
/* The names each of the three knows, space-separated (static text). */
const char *nlstats_mc_stat_names(int which /* 0 output, 1 base, 2 reduction */);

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
 * The reductions 1 - isolated / fixed of every output (NLSTATS_RED_*) of the
 * isolated problem p and the same keys on the fixed base, from ensembles
 * of the same ground-motion samples (montecarlo_plan_init: common random
 * numbers), with paired-bootstrap intervals at o's confidence (mcstats.h).
 * Both ensembles are run on a miss.  Errors: RFBI_EINVAL (a fixed p), and
 * those of nlstats_mc.
 */
int nlstats_mc_pair(engine *e, const problem *p, const montecarlo_opts *o, qcache *qc,
                    const double **v, size_t *nq);

/*
 * The ensemble PSD of o's PSD outputs (o->npsd > 0): v[0] = df (Hz),
 * v[1] = the bins B, v[2] = the segments averaged per sample, then per PSD
 * output j, at v[3 + 2 j B + b], the Monte Carlo PSD at f = b df (b < B),
 * and at v[3 + (2 j + 1) B + b] the equivalent linearization's PSD of the
 * same output and mu.  Errors: RFBI_EINVAL (no PSD outputs), and those of
 * montecarlo_problem_run and engine_psd_row.
 */
int nlstats_mc_psd(engine *e, const problem *p, const montecarlo_opts *o, qcache *qc,
                   const double **v, size_t *nbins);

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
