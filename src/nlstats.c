/*
 * nlstats.c — Monte Carlo and record statistics of every output, cached;
 * see nlstats.h.
 */
#include "nlstats.h"
#include "montecarlo.h"
#include "record.h"
#include "rfbi.h"
#include "sbuf.h"
#include "timehist.h"

#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The cache key of c (the kind, then the canonical configuration) in *key,
   which the caller frees, and the cached entry of *n values, or NULL. */
static const double *lookup(const char *kind, const config *c, qcache *qc, sbuf *key, size_t *n,
                            int *st)
{
    sbuf_init(key);
    sbuf_printf(key, "%s ", kind);
    *n = 0;
    *st = config_canonical(c, key);
    return *st == RFBI_OK ? qcache_get(qc, sbuf_text(key), n) : NULL;
}

int nlstats_mc(engine *e, const config *c, qcache *qc, const double **v, size_t *nq)
{
    sbuf key;
    size_t n;
    int st;
    const double *hit = lookup("mc", c, qc, &key, &n, &st);
    if (hit) {
        *v = hit;
        *nq = n / NLSTATS_MC_PER;
        sbuf_free(&key);
        return RFBI_OK;
    }
    montecarlo_result res;
    double *out = NULL;
    if (st == RFBI_OK)
        st = montecarlo_config_run(e, c, NULL, NULL, &res);
    else
        memset(&res, 0, sizeof res);
    if (st == RFBI_OK && !(out = malloc(NLSTATS_MC_PER * res.nq * sizeof *out)))
        st = RFBI_ENOMEM;
    for (size_t k = 0; st == RFBI_OK && k < res.nq; k++) {
        montecarlo_stat sm;
        double pk, pd;
        st = montecarlo_result_stat(&res, k, 1, &sm, &pk);
        if (st == RFBI_OK)
            st = montecarlo_result_stat(&res, k, 0, &sm, &pd);
        double *o = out + NLSTATS_MC_PER * k;
        o[NLSTATS_MC_EL] = res.el.sigma[k];
        o[NLSTATS_MC_SIGMA] = sm.sigma;
        o[NLSTATS_MC_LO] = sm.sigma_lo;
        o[NLSTATS_MC_HI] = sm.sigma_hi;
        o[NLSTATS_MC_PEAK] = sm.peak;
        o[NLSTATS_MC_PRED] = pk;
        o[NLSTATS_MC_PRED_DAV] = pd;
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
static int record_compute(engine *e, const config *c, const record *rec, double T,
                          double *out, size_t *nq)
{
    model *m = NULL;
    double fcap, *x = NULL, *row = NULL, *lam = NULL;
    engine_result *r = malloc(sizeof *r), rp;
    int st = r ? timehist_model_alloc(&c->model, c->have_mu, c->mu, &m, &fcap) : RFBI_ENOMEM;
    if (st == RFBI_OK) {
        x = malloc(rec->n * m->nq * sizeof *x);
        row = malloc((m->nq + 1) * sizeof *row);
        lam = malloc(3 * m->nq * sizeof *lam);
        st = x && row && lam ? RFBI_OK : RFBI_ENOMEM;
    }
    if (st == RFBI_OK)
        st = timehist_model_run(m, fcap, rec->acc, rec->n, rec->dt, c->substeps,
                                TIMEHIST_OMEGA_H, x, NULL, NULL);
    /* the prediction: sigma, and the moments of the spectrum on a fine grid
       (16384 points at 0.01 s: f_j = j / 163.84 s up to 50 Hz) */
    if (st == RFBI_OK)
        st = engine_sigma(e, c, r);
    if (st == RFBI_OK)
        st = engine_psd_prepare(e, c, &rp);
    if (st == RFBI_OK)
        st = montecarlo_moments(e, m->nq, 16384, 0.01, row, lam);
    for (size_t k = 0; st == RFBI_OK && k < m->nq; k++) {
        double peak = 0.0, pf = 0.0;
        for (size_t i = 0; i < rec->n; i++)
            peak = fmax(peak, fabs(x[i * m->nq + k]));
        const double *l = lam + 3 * k;
        if (l[0] > 0.0)
            st = montecarlo_peak_factor(l[0], l[1], l[2], T, 1, &pf);
        out[NLSTATS_REC_PER * k + NLSTATS_REC_PEAK] = peak;
        out[NLSTATS_REC_PER * k + NLSTATS_REC_PRED] = pf * r->sigma[k];
    }
    if (st == RFBI_OK) {
        *nq = m->nq;
        out[NLSTATS_REC_DURATION(m->nq)] = T;
        out[NLSTATS_REC_PGA(m->nq)] = rec->pga;
    }
    model_free(m);
    free(x);
    free(row);
    free(lam);
    free(r);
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

int nlstats_record(engine *e, const config *c, const record *given, qcache *qc,
                   const double **v, size_t *nq, char *err, size_t errlen)
{
    if (errlen)
        err[0] = '\0';
    if (!c->record[0] || strcmp(c->record, "sample") == 0) {
        snprintf(err, errlen, "needs record=FILE");
        return RFBI_EINVAL;
    }
    sbuf key;
    size_t n;
    int st;
    const double *hit = lookup("record", c, qc, &key, &n, &st);
    if (hit) {
        *v = hit;
        *nq = (n - NLSTATS_REC_EXTRA) / NLSTATS_REC_PER;
        sbuf_free(&key);
        return RFBI_OK;
    }
    char path[1100], e2[CONFIG_ERR_MAX];
    int line = 0;
    record *rec = NULL;
    double T = 0.0, *out = malloc((NLSTATS_REC_PER * MODEL_NQ_MAX + NLSTATS_REC_EXTRA) * sizeof *out);
    if (st == RFBI_OK && !out)
        st = RFBI_ENOMEM;
    if (st == RFBI_OK && !given &&
        (record_path(c->records, c->record, path, sizeof path) != RFBI_OK ||
         record_read(path, RECORD_AUTO, c->column, c->units, &rec, &line, e2, sizeof e2) !=
             RFBI_OK)) {
        snprintf(err, errlen, "record %s%s%.0d: %s", path, line ? ":" : "", line, e2);
        st = RFBI_EINVAL;
    }
    const record *use = given ? given : rec;
    if (st == RFBI_OK)
        st = record_significant_duration(use, 0.05, 0.95, &T);
    size_t q = 0;
    if (st == RFBI_OK)
        st = record_compute(e, c, use, T, out, &q);
    if (st == RFBI_OK)
        st = record_measures(use, &out[NLSTATS_REC_ARIAS(q)], &out[NLSTATS_REC_FPEAK(q)]);
    if (st == RFBI_OK)
        st = qcache_put(qc, sbuf_text(&key), out, NLSTATS_REC_PER * q + NLSTATS_REC_EXTRA);
    if (st == RFBI_OK) {
        *v = qcache_get(qc, sbuf_text(&key), &n);
        *nq = q;
    }
    record_free(rec);
    free(out);
    sbuf_free(&key);
    return st;
}
