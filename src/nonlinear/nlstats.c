/*
 * nlstats.c — Monte Carlo and record statistics of every output, cached;
 * see nlstats.h.
 */
#include "nonlinear/nlstats.h"
#include "nonlinear/montecarlo.h"
#include "nonlinear/record.h"
#include "core/errors.h"
#include "core/sbuf.h"
#include "nonlinear/timehist.h"

#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The cache key (the kind, the canonical problem, then what the caller
   adds) in *key, which the caller frees. */
static int key_init(const char *kind, const problem *p, sbuf *key)
{
    sbuf_init(key);
    sbuf_printf(key, "%s ", kind);
    return problem_canonical(p, key);
}

/* The cached entry of the finished key, or NULL (also when the builder
   failed: *st says so). */
static const double *key_lookup(qcache *qc, const sbuf *key, int *st, size_t *n)
{
    if (*st == RFBI_OK)
        *st = sbuf_status(key);
    return *st == RFBI_OK ? qcache_get(qc, sbuf_text(key), n) : NULL;
}

int nlstats_mc(engine *e, const problem *p, const montecarlo_opts *o, qcache *qc,
               const double **v, size_t *nq)
{
    if (!e || !p || !o || !qc || !v || !nq)
        return RFBI_EINVAL;
    sbuf key;
    size_t n;
    int st = key_init("mc", p, &key);
    /* every option but the thread count, which changes no number */
    sbuf_printf(&key, " samples=%zu seed=%llu duration=%.17g transient=%.17g dt=%.17g "
                      "substeps=%zu omega_h=%.17g decay=%.17g confidence=%.17g",
                o->samples, (unsigned long long)o->seed, o->duration, o->transient, o->dt,
                o->substeps, o->omega_h, o->decay, o->confidence);
    const double *hit = key_lookup(qc, &key, &st, &n);
    if (hit) {
        *v = hit;
        *nq = n / NLSTATS_MC_PER;
        sbuf_free(&key);
        return RFBI_OK;
    }
    montecarlo_result res;
    double *out = NULL;
    if (st == RFBI_OK)
        st = montecarlo_problem_run(e, p, o, NULL, NULL, &res);
    else
        memset(&res, 0, sizeof res);
    if (st == RFBI_OK && !(out = malloc(NLSTATS_MC_PER * res.nq * sizeof *out)))
        st = RFBI_ENOMEM;
    for (size_t k = 0; st == RFBI_OK && k < res.nq; k++) {
        montecarlo_stat sm;
        double pk = 0.0, pd = 0.0;
        st = montecarlo_result_stat(&res, k, 1, &sm, &pk);
        if (st == RFBI_OK)
            st = montecarlo_result_stat(&res, k, 0, &sm, &pd);
        double *ok = out + NLSTATS_MC_PER * k;
        ok[NLSTATS_MC_EL] = res.el_sigma[k];
        ok[NLSTATS_MC_SIGMA] = sm.sigma;
        ok[NLSTATS_MC_LO] = sm.sigma_lo;
        ok[NLSTATS_MC_HI] = sm.sigma_hi;
        ok[NLSTATS_MC_PEAK] = sm.peak;
        ok[NLSTATS_MC_PRED] = pk;
        ok[NLSTATS_MC_PRED_DAV] = pd;
    }
    if (st == RFBI_OK)
        st = qcache_put(qc, sbuf_text(&key), out, NLSTATS_MC_PER * res.nq);
    if (st == RFBI_OK) {
        *v = qcache_get(qc, sbuf_text(&key), &n);
        *nq = res.nq;
    }
    montecarlo_result_free(&res);
    free(out);
    sbuf_free(&key);
    return st;
}

/* The history of c under rec, its peaks, and the prediction (every output). */
static int record_compute(engine *e, const problem *c, const record *rec,
                          const timehist_opts *to, double T, double *out, size_t *nq)
{
    model *m = NULL;
    double fcap, *pk = NULL, *row = NULL, *lam = NULL, *sigma = NULL;
    engine_result r, rp;
    int st = timehist_model_alloc(&c->model, c->have_mu, c->mu, &m, &fcap);
    if (st == RFBI_OK) {
        pk = malloc(m->nq * sizeof *pk);
        row = malloc((m->nq + 1) * sizeof *row);
        lam = malloc(3 * m->nq * sizeof *lam);
        sigma = malloc(m->nq * sizeof *sigma);
        st = pk && row && lam && sigma ? RFBI_OK : RFBI_ENOMEM;
    }
    /* the peaks of the continuous motion, from the start (the rows are not kept) */
    timehist_summary sum = {pk, NULL, 0.0, 0, 0.0, 0};
    timehist_opts o = *to;
    o.output_dt = 0.0;
    o.from = 0;
    if (st == RFBI_OK)
        st = timehist_model_stream(m, fcap, rec->acc, rec->n, rec->dt, &o, NULL, NULL, &sum);
    /* the prediction: sigma, and the moments of the spectrum on a fine grid
       (16384 points at 0.01 s: f_j = j / 163.84 s up to 50 Hz) */
    if (st == RFBI_OK)
        st = engine_sigma(e, c, &r, sigma);
    if (st == RFBI_OK)
        st = engine_psd_prepare(e, c, &rp);
    if (st == RFBI_OK)
        st = montecarlo_moments(e, m->nq, 16384, 0.01, row, lam);
    for (size_t k = 0; st == RFBI_OK && k < m->nq; k++) {
        double pf = 0.0;
        const double *l = lam + 3 * k;
        if (l[0] > 0.0)
            st = montecarlo_peak_factor(l[0], l[1], l[2], T, 1, &pf);
        out[NLSTATS_REC_PER * k + NLSTATS_REC_PEAK] = pk[k];
        out[NLSTATS_REC_PER * k + NLSTATS_REC_PRED] = pf * sigma[k];
    }
    if (st == RFBI_OK) {
        *nq = m->nq;
        out[NLSTATS_REC_DURATION(m->nq)] = T;
        out[NLSTATS_REC_PGA(m->nq)] = rec->pga;
    }
    model_free(m);
    free(pk);
    free(row);
    free(lam);
    free(sigma);
    return st;
}

/* The record's Arias intensity and predominant frequency (nlstats.h). */
static int record_measures(const record *rec, double *arias, double *fpeak)
{
    double s = 0.0;
    for (size_t i = 0; i < rec->n; i++)
        s += rec->acc[i] * rec->acc[i];
    *arias = M_PI / (2.0 * RFBI_G) * s * rec->dt;
    size_t m = 1;
    while (m < 2 * rec->n)
        m *= 2;
    double *x = fftw_malloc(m * sizeof *x);
    fftw_complex *X = fftw_malloc((m / 2 + 1) * sizeof *X);
    double *amp = malloc((m / 2 + 1) * sizeof *amp);
    int st = x && X && amp ? RFBI_OK : RFBI_ENOMEM;
    fftw_plan plan = NULL;
    if (st == RFBI_OK) {
        plan = fftw_plan_dft_r2c_1d((int)m, x, X, FFTW_ESTIMATE);
        if (!plan)
            st = RFBI_ENOMEM;
    }
    if (st == RFBI_OK) {
        memset(x, 0, m * sizeof *x);
        memcpy(x, rec->acc, rec->n * sizeof *x);
        fftw_execute(plan);
        for (size_t j = 0; j <= m / 2; j++)
            amp[j] = hypot(X[j][0], X[j][1]) * rec->dt;
        const double df = 1.0 / ((double)m * rec->dt);
        const size_t half = (size_t)floor(0.1 / df + 0.5); /* +-0.1 Hz */
        double best = -1.0;
        *fpeak = NAN;
        for (size_t j = 0; j <= m / 2; j++) {
            const double f = (double)j * df;
            if (f < 0.1 || f > 10.0)
                continue;
            double a = 0.0;
            size_t c = 0;
            for (size_t l = j > half ? j - half : 0; l <= j + half && l <= m / 2; l++, c++)
                a += amp[l];
            a /= (double)c;
            if (a > best) {
                best = a;
                *fpeak = f;
            }
        }
    }
    if (plan)
        fftw_destroy_plan(plan);
    fftw_free(x);
    fftw_free(X);
    free(amp);
    return st;
}

int nlstats_record(engine *e, const problem *p, const record *rec, const char *rec_key,
                   const timehist_opts *to, qcache *qc, const double **v, size_t *nq)
{
    if (!e || !p || !rec || !rec_key || !to || !qc || !v || !nq)
        return RFBI_EINVAL;
    sbuf key;
    size_t n;
    int st = key_init("record", p, &key);
    sbuf_printf(&key, " record=%s substeps=%zu integrator=%s", rec_key, to->substeps,
                to->method == TIMEHIST_RK4 ? "rk4" : "exact");
    const double *hit = key_lookup(qc, &key, &st, &n);
    if (hit) {
        *v = hit;
        *nq = (n - NLSTATS_REC_EXTRA) / NLSTATS_REC_PER;
        sbuf_free(&key);
        return RFBI_OK;
    }
    const size_t nqm = model_nq(p->model.n_stories, p->model.base);
    double T = 0.0, *out = malloc((NLSTATS_REC_PER * nqm + NLSTATS_REC_EXTRA) * sizeof *out);
    if (st == RFBI_OK && !out)
        st = RFBI_ENOMEM;
    if (st == RFBI_OK)
        st = record_significant_duration(rec, 0.05, 0.95, &T);
    size_t q = 0;
    if (st == RFBI_OK)
        st = record_compute(e, p, rec, to, T, out, &q);
    if (st == RFBI_OK)
        st = record_measures(rec, &out[NLSTATS_REC_ARIAS(q)], &out[NLSTATS_REC_FPEAK(q)]);
    if (st == RFBI_OK)
        st = qcache_put(qc, sbuf_text(&key), out, NLSTATS_REC_PER * q + NLSTATS_REC_EXTRA);
    if (st == RFBI_OK) {
        *v = qcache_get(qc, sbuf_text(&key), &n);
        *nq = q;
    }
    free(out);
    sbuf_free(&key);
    return st;
}
