/*
 * mcstats.c — fractiles with order-statistic intervals, means, paired
 * bootstrap reductions and the Welch ensemble PSD; see mcstats.h.
 */
#include "nonlinear/mcstats.h"
#include "core/errors.h"
#include "nonlinear/sample.h"

#include <fftw3.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const double mcstats_fractiles[MCSTATS_NFRAC] = {0.50, 0.84, 0.90};

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The 1-based rank of the type-1 p-fractile of n sorted values: ceil(n p),
   n p taken 4 DBL_EPSILON low so that 200 x 0.84 is rank 168. */
static size_t fractile_rank(size_t n, double p)
{
    const double r = ceil((double)n * p * (1.0 - 4.0 * DBL_EPSILON));
    return r < 1.0 ? 1 : r > (double)n ? n : (size_t)r;
}

/* log P(B = j), B ~ Binomial(n, p). */
static double log_pmf(size_t n, size_t j, double lp, double lq)
{
    return lgamma((double)n + 1.0) - lgamma((double)j + 1.0) - lgamma((double)(n - j) + 1.0) +
           (double)j * lp + (double)(n - j) * lq;
}

int mcstats_fractile_ranks(size_t n, double p, double confidence, size_t *l, size_t *u)
{
    if (!l || !u || n < 1 || !(p > 0.0) || !(p < 1.0) || !(confidence > 0.0) ||
        !(confidence < 1.0))
        return RFBI_EINVAL;
    const double tail = 0.5 * (1.0 - confidence), lp = log(p), lq = log1p(-p);
    /* lower: the largest l with P(B <= l - 1) <= tail, summed from j = 0 up */
    double cdf = 0.0;
    size_t j = 0;
    while (j <= n) {
        const double next = cdf + exp(log_pmf(n, j, lp, lq));
        if (next > tail)
            break;
        cdf = next;
        j++;
    }
    *l = j; /* P(B <= j - 1) = cdf <= tail; 0 when even P(B = 0) exceeds it */
    /* upper: the smallest u with P(B >= u) <= tail, summed from j = n down */
    double sf = 0.0;
    size_t k = n + 1;
    while (k > 1) {
        const double next = sf + exp(log_pmf(n, k - 1, lp, lq));
        if (next > tail)
            break;
        sf = next;
        k--;
    }
    *u = k; /* P(B >= k) = sf <= tail; n + 1 when even P(B = n) exceeds it */
    return RFBI_OK;
}

int mcstats_fractile(size_t n, const double *x, size_t stride, double p, double confidence,
                     double *work, mcstats_ci *out)
{
    size_t l, u;
    if (!x || !work || !out || stride < 1 ||
        mcstats_fractile_ranks(n, p, confidence, &l, &u) != RFBI_OK)
        return RFBI_EINVAL;
    for (size_t i = 0; i < n; i++)
        work[i] = x[i * stride];
    qsort(work, n, sizeof *work, cmp_double);
    out->v = work[fractile_rank(n, p) - 1];
    out->lo = l >= 1 ? work[l - 1] : NAN;
    out->hi = u <= n ? work[u - 1] : NAN;
    return RFBI_OK;
}

int mcstats_t_quantile(double confidence, double dof, double *out)
{
    if (!out || !(confidence > 0.0) || !(confidence < 1.0) || !(dof >= 1.0))
        return RFBI_EINVAL;
    /* the normal quantile: Newton on Phi(z) = erfc(-z / sqrt 2) / 2 from 0
       converges monotonically (Phi is concave on z >= 0) */
    const double p = 0.5 * (1.0 + confidence);
    double z = 0.0;
    for (int it = 0; it < 200; it++) {
        const double g = 0.5 * erfc(-z / M_SQRT2) - p;
        const double dz = g / (exp(-0.5 * z * z) / sqrt(2.0 * M_PI));
        z -= dz;
        if (fabs(dz) <= 4.0 * DBL_EPSILON * fmax(1.0, fabs(z)))
            break;
    }
    const double x = z, x2 = x * x, v = dof;
    const double g1 = (x2 + 1.0) * x / 4.0;
    const double g2 = ((5.0 * x2 + 16.0) * x2 + 3.0) * x / 96.0;
    const double g3 = (((3.0 * x2 + 19.0) * x2 + 17.0) * x2 - 15.0) * x / 384.0;
    const double g4 =
        ((((79.0 * x2 + 776.0) * x2 + 1482.0) * x2 - 1920.0) * x2 - 945.0) * x / 92160.0;
    *out = x + (g1 + (g2 + (g3 + g4 / v) / v) / v) / v;
    return RFBI_OK;
}

int mcstats_mean(size_t n, const double *x, size_t stride, double confidence, mcstats_ci *out)
{
    double tq;
    if (!x || !out || n < 2 || stride < 1 ||
        mcstats_t_quantile(confidence, (double)(n - 1), &tq) != RFBI_OK)
        return RFBI_EINVAL;
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += x[i * stride];
    const double mu = s / (double)n;
    double ss = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double d = x[i * stride] - mu;
        ss += d * d;
    }
    const double half = tq * sqrt(ss / (double)(n - 1)) / sqrt((double)n);
    *out = (mcstats_ci){mu, mu - half, mu + half};
    return RFBI_OK;
}

int mcstats_summary_of(size_t n, const double *x, size_t stride, int abs, double confidence,
                       double *work, mcstats_summary *out)
{
    if (!x || !work || !out || n < 2 || stride < 1)
        return RFBI_EINVAL;
    double *v = work + n;
    for (size_t i = 0; i < n; i++)
        v[i] = abs ? fabs(x[i * stride]) : x[i * stride];
    int st = mcstats_mean(n, v, 1, confidence, &out->mean);
    for (size_t j = 0; j < MCSTATS_NFRAC && st == RFBI_OK; j++)
        st = mcstats_fractile(n, v, 1, mcstats_fractiles[j], confidence, work, &out->frac[j]);
    return st;
}

/* S of n values (copied into w when a fractile needs them sorted). */
static double stat_of(size_t n, const double *v, mcstats_by by, double p, double *w)
{
    if (by == MCSTATS_BY_FRACTILE) {
        memcpy(w, v, n * sizeof *w);
        qsort(w, n, sizeof *w, cmp_double);
        return w[fractile_rank(n, p) - 1];
    }
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += v[i];
    s /= (double)n;
    return by == MCSTATS_BY_RMS ? sqrt(s) : s;
}

int mcstats_reduction(size_t n, const double *a, size_t sa, const double *b, size_t sb,
                      mcstats_by by, double p, double confidence, uint64_t seed,
                      size_t resamples, double *work, mcstats_ci *out)
{
    if (!a || !b || !work || !out || n < 2 || sa < 1 || sb < 1 || resamples < 100 ||
        !(confidence > 0.0) || !(confidence < 1.0) ||
        (by == MCSTATS_BY_FRACTILE && !(p > 0.0 && p < 1.0)))
        return RFBI_EINVAL;
    double *ra = work, *rb = work + n, *scratch = work + 2 * n, *rs = work + 3 * n;
    for (size_t i = 0; i < n; i++) {
        ra[i] = a[i * sa];
        rb[i] = b[i * sb];
    }
    const double xa0 = stat_of(n, ra, by, p, scratch), xb0 = stat_of(n, rb, by, p, scratch);
    if (!(xb0 != 0.0) || !isfinite(xa0) || !isfinite(xb0))
        return RFBI_EINVAL;
    out->v = 1.0 - xa0 / xb0;
    uint64_t st = seed;
    for (size_t r = 0; r < resamples; r++) {
        for (size_t i = 0; i < n; i++) {
            const size_t j = (size_t)((double)(sample_splitmix64(&st) >> 11) * 0x1.0p-53 *
                                      (double)n);
            ra[i] = a[j * sa];
            rb[i] = b[j * sb];
        }
        const double xa = stat_of(n, ra, by, p, scratch), xb = stat_of(n, rb, by, p, scratch);
        rs[r] = xb != 0.0 ? 1.0 - xa / xb : -INFINITY;
    }
    qsort(rs, resamples, sizeof *rs, cmp_double);
    const double tail = 0.5 * (1.0 - confidence);
    out->lo = rs[fractile_rank(resamples, tail) - 1];
    out->hi = rs[fractile_rank(resamples, 1.0 - tail) - 1];
    return RFBI_OK;
}

/* ---- Welch -------------------------------------------------------------- */

struct mcstats_welch {
    size_t L, nout, bins, count, nseg;
    double dt, U;            /* U = sum of the window's squares */
    double *win;             /* [L] Hann */
    double *ring;            /* [nout x L] the last L values, ring order from count % L */
    double *acc;             /* [nout x bins] summed periodograms */
    double *in;              /* [L] FFT input */
    fftw_complex *spec;      /* [bins] */
    fftw_plan plan;
};

void mcstats_welch_free(mcstats_welch *w)
{
    if (!w)
        return;
    if (w->plan)
        fftw_destroy_plan(w->plan);
    fftw_free(w->in);
    fftw_free(w->spec);
    free(w->win);
    free(w->ring);
    free(w->acc);
    free(w);
}

int mcstats_welch_alloc(size_t L, size_t nout, double dt, mcstats_welch **out)
{
    if (!out || L < 16 || L > ((size_t)1 << 24) || (L & (L - 1)) || nout < 1 || nout > 64 ||
        !(dt > 0.0) || !isfinite(dt))
        return RFBI_EINVAL;
    *out = NULL;
    mcstats_welch *w = calloc(1, sizeof *w);
    if (!w)
        return RFBI_ENOMEM;
    w->L = L;
    w->nout = nout;
    w->bins = L / 2 + 1;
    w->dt = dt;
    w->win = malloc(L * sizeof *w->win);
    w->ring = malloc(nout * L * sizeof *w->ring);
    w->acc = malloc(nout * w->bins * sizeof *w->acc);
    w->in = fftw_malloc(L * sizeof *w->in);
    w->spec = fftw_malloc(w->bins * sizeof *w->spec);
    if (!w->win || !w->ring || !w->acc || !w->in || !w->spec) {
        mcstats_welch_free(w);
        return RFBI_ENOMEM;
    }
    /* the periodic Hann window: 50 % overlap sums it to a constant */
    double U = 0.0;
    for (size_t j = 0; j < L; j++) {
        w->win[j] = 0.5 * (1.0 - cos(2.0 * M_PI * (double)j / (double)L));
        U += w->win[j] * w->win[j];
    }
    w->U = U;
    w->plan = fftw_plan_dft_r2c_1d((int)L, w->in, w->spec, FFTW_ESTIMATE);
    if (!w->plan) {
        mcstats_welch_free(w);
        return RFBI_ENOMEM;
    }
    mcstats_welch_reset(w);
    *out = w;
    return RFBI_OK;
}

size_t mcstats_welch_bins(const mcstats_welch *w) { return w->bins; }

double mcstats_welch_df(const mcstats_welch *w) { return 1.0 / ((double)w->L * w->dt); }

size_t mcstats_welch_segments(const mcstats_welch *w) { return w->nseg; }

void mcstats_welch_reset(mcstats_welch *w)
{
    w->count = w->nseg = 0;
    memset(w->acc, 0, w->nout * w->bins * sizeof *w->acc);
}

/* The segment of the last L values of every signal, into acc. */
static void welch_segment(mcstats_welch *w)
{
    const size_t L = w->L, start = w->count % L; /* the oldest value's slot */
    for (size_t k = 0; k < w->nout; k++) {
        const double *r = w->ring + k * L;
        for (size_t j = 0; j < L; j++)
            w->in[j] = w->win[j] * r[(start + j) % L];
        fftw_execute(w->plan);
        double *a = w->acc + k * w->bins;
        for (size_t j = 0; j < w->bins; j++)
            a[j] += w->spec[j][0] * w->spec[j][0] + w->spec[j][1] * w->spec[j][1];
    }
    w->nseg++;
}

void mcstats_welch_push(mcstats_welch *w, const double *v)
{
    const size_t L = w->L, slot = w->count % L;
    for (size_t k = 0; k < w->nout; k++)
        w->ring[k * L + slot] = v[k];
    w->count++;
    if (w->count >= L && (w->count - L) % (L / 2) == 0)
        welch_segment(w);
}

int mcstats_welch_result(const mcstats_welch *w, double *out)
{
    if (!w || !out || w->nseg == 0)
        return RFBI_EINVAL;
    const double c = w->dt / (w->U * (double)w->nseg);
    for (size_t k = 0; k < w->nout; k++)
        for (size_t j = 0; j < w->bins; j++) {
            const double one = (j == 0 || j + 1 == w->bins) ? 1.0 : 2.0;
            out[k * w->bins + j] = one * c * w->acc[k * w->bins + j];
        }
    return RFBI_OK;
}
