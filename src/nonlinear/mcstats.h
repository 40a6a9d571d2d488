/*
 * mcstats.h — the design statistics of a Monte Carlo ensemble (MODEL.md,
 * "Monte Carlo design statistics"): what a designer reads off the samples
 * besides sigma.
 *
 *  - Fractiles of a per-sample quantity (the peak of an output over the
 *    event, the base's offset or residual displacement), each with a
 *    distribution-free interval from the order statistics: the p-fractile
 *    x_p is estimated by the order statistic X_(ceil(n p)) (Hyndman & Fan's
 *    type 1, the inverse of the empirical distribution), and [X_(l), X_(u)]
 *    holds x_p with probability P(l <= B < u), B ~ Binomial(n, p), whatever
 *    the distribution (David & Nagaraja, Order Statistics, 3rd ed., 2003,
 *    sec. 7.1): l and u are the equal-tailed choice, each tail at most
 *    (1 - confidence) / 2, so the coverage is at least the confidence.
 *  - Means with Student-t intervals (the samples are independent).
 *  - Paired reductions 1 - S(a) / S(b) of two ensembles drawn from the same
 *    ground-motion samples (common random numbers: a isolated, b fixed),
 *    S the mean, the root mean (sigma from mean squares) or a fractile,
 *    with a percentile bootstrap interval over the sample pairs (Efron &
 *    Tibshirani, An Introduction to the Bootstrap, 1993, ch. 13), seeded,
 *    so the same data give the same interval.
 *  - The ensemble PSD by Welch's method: each sample's window cut into
 *    segments of L points overlapping by half, each Hann-windowed and
 *    transformed (FFTW3), the periodograms averaged; the window mean is
 *    not removed, so the offset's share lies in the lowest bins.  The
 *    one-sided estimate at f_k = k / (L dt) is
 *        S_k = c_k dt |X_k|^2 / U,  U = sum w_j^2,  c_k = 2 (1 for k = 0, L/2),
 *    so that sum_k S_k df (df = 1 / (L dt)) is the windowed mean square
 *    (Parseval): the integral of S over frequency is the variance the
 *    window saw, offset included.
 *
 * Module code: no printing; every function returns a status of errors.h.
 */
#ifndef MCSTATS_H
#define MCSTATS_H

#include <stddef.h>
#include <stdint.h>

/* The fractiles every peak is summarized by: the median, 84 % (the mean
   plus one standard deviation of a Gaussian) and 90 %. */
#define MCSTATS_NFRAC 3
extern const double mcstats_fractiles[MCSTATS_NFRAC];

/* An estimate and its interval. */
typedef struct {
    double v, lo, hi;
} mcstats_ci;

/*
 * The p-fractile of the n values x[0], x[stride], ... (not changed) and
 * its distribution-free interval at the given two-sided confidence (above).
 * work: scratch of n doubles.  The interval's ends are NAN where n is too
 * small for a tail to reach the confidence (n = 10 cannot bound a 90 %
 * fractile from above at 95 %).  Never allocates.  Errors: RFBI_EINVAL
 * (n < 1, p outside (0, 1), confidence outside (0, 1), a NULL pointer).
 */
int mcstats_fractile(size_t n, const double *x, size_t stride, double p, double confidence,
                     double *work, mcstats_ci *out);

/*
 * The order-statistic ranks (1-based) l and u of the interval above for n
 * values: P(B < l) <= alpha / 2 and P(B >= u) <= alpha / 2, alpha =
 * 1 - confidence, B ~ Binomial(n, p); l = 0 or u = n + 1 where no rank
 * bounds that tail.  The binomial tails are summed in logarithms (lgamma),
 * smallest terms first.  Errors: RFBI_EINVAL.
 */
int mcstats_fractile_ranks(size_t n, double p, double confidence, size_t *l, size_t *u);

/*
 * The (1 + confidence) / 2 quantile of Student's t on dof degrees of
 * freedom: the normal quantile by Newton on erfc, then the Cornish-Fisher
 * expansion of Abramowitz & Stegun 26.7.5 to the fourth order in 1 / dof
 * (relative error < 1e-5 for dof >= 9 at 95 %).  Errors: RFBI_EINVAL
 * (dof < 1, confidence outside (0, 1)).
 */
int mcstats_t_quantile(double confidence, double dof, double *out);

/*
 * The mean of the n values x[0], x[stride], ... and its Student-t interval
 * at the confidence (mcstats_t_quantile).  Errors: RFBI_EINVAL (n < 2).
 */
int mcstats_mean(size_t n, const double *x, size_t stride, double confidence, mcstats_ci *out);

/* A per-sample quantity summarized as a designer reads it: its mean (t
   interval) and its fractiles (order-statistic intervals). */
typedef struct {
    mcstats_ci mean;
    mcstats_ci frac[MCSTATS_NFRAC]; /* at mcstats_fractiles: median, 84 %, 90 % */
} mcstats_summary;

/*
 * The summary of the n values x[0], x[stride], ...; abs = 1 summarizes
 * their magnitudes |x| (a signed offset or residual).  work: scratch of 2 n
 * doubles.  Never allocates.  Errors: RFBI_EINVAL (n < 2, a NULL pointer,
 * confidence outside (0, 1)).
 */
int mcstats_summary_of(size_t n, const double *x, size_t stride, int abs, double confidence,
                       double *work, mcstats_summary *out);

/* What a reduction compares. */
typedef enum {
    MCSTATS_BY_MEAN = 0,  /* the mean of the values (mean peaks) */
    MCSTATS_BY_RMS,       /* the root of the mean (sigma from mean squares) */
    MCSTATS_BY_FRACTILE   /* the p-fractile */
} mcstats_by;

/*
 * The reduction 1 - S(a) / S(b) of paired samples a[i sa], b[i sb]
 * (i < n: pair i saw the same ground motion), S as `by` says (p: the
 * fractile, for MCSTATS_BY_FRACTILE), with its percentile bootstrap
 * interval over `resamples` resamples of the pairs drawn from `seed`
 * (splitmix64), at the confidence.  work: scratch of 3 n + resamples
 * doubles.  Never allocates.  Errors: RFBI_EINVAL (n < 2, resamples < 100,
 * S(b) = 0, a NULL pointer).
 */
int mcstats_reduction(size_t n, const double *a, size_t sa, const double *b, size_t sb,
                      mcstats_by by, double p, double confidence, uint64_t seed,
                      size_t resamples, double *work, mcstats_ci *out);

/* ---- the ensemble PSD (Welch) ------------------------------------------- */

typedef struct mcstats_welch mcstats_welch;

/*
 * A Welch estimator of nout signals sampled at dt (s) with segments of L
 * points (L a power of two, 16 <= L <= 2^24): the ring of the last L
 * values of each, the Hann window, the FFT plan (FFTW_ESTIMATE: the same
 * plan on every run).  FFTW's planner is not thread-safe: allocate from one
 * thread; pushing is safe in parallel, one estimator per thread.  Errors:
 * RFBI_EINVAL, RFBI_ENOMEM.
 */
int mcstats_welch_alloc(size_t L, size_t nout, double dt, mcstats_welch **out);
/* NULL-safe; takes a half-built estimator. */
void mcstats_welch_free(mcstats_welch *w);

/* The number of frequencies, L / 2 + 1, and their spacing 1 / (L dt), Hz. */
size_t mcstats_welch_bins(const mcstats_welch *w);
double mcstats_welch_df(const mcstats_welch *w);

/* Forget every value pushed (a new sample). */
void mcstats_welch_reset(mcstats_welch *w);

/* The nout values of the next time point; a segment is transformed each
   time L / 2 new points complete one.  Never allocates. */
void mcstats_welch_push(mcstats_welch *w, const double *v);

/*
 * The averaged periodogram of each signal since the reset: out[k bins + j],
 * k < nout, j < bins (one-sided, per Hz, above).  Errors: RFBI_EINVAL (no
 * whole segment pushed yet).
 */
int mcstats_welch_result(const mcstats_welch *w, double *out);

/* The segments averaged since the reset. */
size_t mcstats_welch_segments(const mcstats_welch *w);

#endif
