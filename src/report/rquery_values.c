/*
 * rquery_values.c — the report's quantities computed from the cached
 * entries: PSD peaks and values, the Eq. (8) check, key values, spectral
 * moments, peak factors, record statistics and model quantities; see
 * rquery.h.
 */
#include "report/rquery.h"
#include "report/rquery_impl.h"
#include "input/config.h"
#include "core/engine.h"
#include "core/model.h"
#include "nonlinear/montecarlo.h"
#include "nonlinear/nlstats.h"
#include "core/qcache.h"
#include "core/errors.h"
#include "core/sbuf.h"
#include "core/pool.h"
#include "core/sweep.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Where the PSD of output name (or "input") of keys peaks on 0.01..10 Hz
   (step 0.002 Hz): v[0] the frequency, v[1] the value. */
int rquery_psd_entry(rquery *q, const char *name, const char *keys, const double **v, char *err,
                     size_t errlen)
{
    char kind[64];
    snprintf(kind, sizeof kind, "psdpeak %.40s", name);
    sbuf key;
    size_t n = 0;
    int st = rquery_entry_lookup(q, kind, keys, &key, v, &n, err, errlen);
    long idx = -1;
    if (st == RFBI_OK && strcmp(name, "input") != 0 && (idx = rquery_output_index(q->c, name)) < 0) {
        snprintf(err, errlen, "no output '%s' (or 'input')", name);
        st = RFBI_EINVAL;
    }
    if (st != RFBI_OK || *v) {
        sbuf_free(&key);
        return st;
    }
    engine_result r;
    double *row = malloc((rquery_nq_of(q->c) + 1) * sizeof *row);
    double best[2] = {NAN, -1.0};
    if (st == RFBI_OK && !row)
        st = RFBI_ENOMEM;
    if (st == RFBI_OK)
        st = engine_psd_prepare(q->e, &q->c->prob, &r);
    for (size_t i = 0; i <= 4995 && st == RFBI_OK; i++) {
        const double f = 0.01 + 0.002 * (double)i;
        if ((st = engine_psd_row(q->e, f, row)) != RFBI_OK)
            break;
        const double x = row[idx < 0 ? 0 : 1 + idx];
        if (x > best[1]) {
            best[0] = f;
            best[1] = x;
        }
    }
    if (st == RFBI_OK)
        st = qcache_put(q->mem, sbuf_text(&key), best, 2);
    if (st == RFBI_OK)
        *v = qcache_get(q->mem, sbuf_text(&key), &n);
    else if (!err[0])
        snprintf(err, errlen, "%s", rfbi_strerror(st));
    free(row);
    sbuf_free(&key);
    return st;
}

/* Eq. (8) (MODEL.md): with a white input of two-sided intensity G0 the
   linearized base velocity has the closed form
     sigma_vb = (sqrt((2/pi) b^2 mu^2 g^2 + 8 xi_b w_b pi b G0) - sqrt(2/pi) b mu g) / (4 xi_b w_b),
   b = M_t / m_ref, for a rigid superstructure; the relative difference of
   the general solver's (Lyapunov) sigma_vb from it.  The superstructure is
   made rigid here, Ts = 1e-6 s, far below the keys' domain (at its 1e-3 s
   the flexibility still moves sigma_vb by 1e-5), with the covariance
   check's tolerance widened for this one computation: the closed form is
   its check. */
#define EQ8_TS 1e-6
#define EQ8_CHECK_RTOL 1e-2
int rquery_eq8(rquery *q, const char *keys, double *out, char *err, size_t errlen)
{
    int st = rquery_make_config(q->c, keys, q->pt, err, errlen);
    if (st != RFBI_OK)
        return st;
    config *c = q->c;
    c->prob.model.Ts = EQ8_TS;
    if (c->prob.spectrum.kind != SPECTRUM_WHITE || !c->prob.have_mu || c->prob.model.base != MODEL_BASE_ISOLATED) {
        snprintf(err, errlen, "needs input=white, mu= and the isolated base");
        return RFBI_EINVAL;
    }
    engine_result r;
    double *sigma = malloc(rquery_nq_of(c) * sizeof *sigma);
    if (!sigma)
        return RFBI_ENOMEM;
    st = engine_set_check_rtol(q->e, EQ8_CHECK_RTOL);
    if (st == RFBI_OK)
        st = engine_sigma(q->e, &c->prob, &r, sigma);
    engine_set_check_rtol(q->e, 0.0);
    if (st == RFBI_OK) {
        const long k = rquery_output_index(c, "vb");
        const double mb = 1.0 / c->prob.model.alpha, Mt = mb + (double)c->prob.model.n_stories;
        const double b = c->prob.model.mref == MODEL_MREF_TOTAL ? 1.0 : Mt / mb;
        const double wb = 2.0 * M_PI / c->prob.model.Tb, mu = c->prob.mu, g = RFBI_G, xb = c->prob.model.xi_b;
        const double want =
            (sqrt(2.0 / M_PI * b * b * mu * mu * g * g + 8.0 * xb * wb * M_PI * b * c->prob.spectrum.G0) -
             sqrt(2.0 / M_PI) * b * mu * g) /
            (4.0 * xb * wb);
        *out = fabs(sigma[k] - want) / want;
    } else {
        snprintf(err, errlen, "%s", rfbi_strerror(st));
    }
    free(sigma);
    return st;
}

int rquery_val_of(rquery *q, const char *key, const char *keys, double *out, char *err,
                  size_t errlen)
{
    int st = rquery_make_config(q->c, keys, q->pt, err, errlen);
    if (st != RFBI_OK)
        return st;
    const config *c = q->c;
    const struct {
        const char *k;
        double v;
    } t[] = {{"N", (double)c->prob.model.n_stories},
             {"Ts", c->prob.model.Ts},
             {"Tb", c->prob.model.Tb},
             {"xi_b", c->prob.model.xi_b},
             {"xi_e", c->prob.model.xi_e},
             {"mu", c->prob.have_mu ? c->prob.mu : NAN},
             {"alpha", c->prob.model.alpha},
             {"G0", c->G0},
             {"samples", (double)c->samples},
             {"duration", c->duration},
             {"seed", (double)c->seed},
             {"h", c->story_h},
             {"taper", c->taper}};
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        if (strcmp(t[i].k, key) == 0) {
            if (isnan(t[i].v)) {
                snprintf(err, errlen, "key '%s' is not set", key);
                return RFBI_EINVAL;
            }
            *out = t[i].v;
            return RFBI_OK;
        }
    snprintf(err, errlen, "val knows N, Ts, Tb, xi_b, xi_e, mu, alpha, G0, samples, duration, "
                          "taper, seed, h, not '%s'",
             key);
    return RFBI_EINVAL;
}

/* A word that is a number (a frequency, a duration, a mode number). */
int rquery_word_number(const char *w, double lo, double *out, char *err, size_t errlen)
{
    char *end;
    *out = strtod(w, &end);
    if (end == w || *end || !(*out >= lo) || !isfinite(*out)) {
        snprintf(err, errlen, "'%s' is not a number >= %g", w, lo);
        return RFBI_EINVAL;
    }
    return RFBI_OK;
}

/* The spectral moments lambda_0..2 of every output and of the input (index
   0: Phi_g; 1 + k: output k) on the grid f_j = j / 163.84 Hz up to 50 Hz
   (the grid of the predicted peaks, nlstats.c). */
int rquery_moments_entry(rquery *q, const char *keys, const double **v, size_t *nq, char *err,
                         size_t errlen)
{
    sbuf key;
    size_t n = 0;
    int st = rquery_entry_lookup(q, "moments", keys, &key, v, &n, err, errlen);
    if (st != RFBI_OK || *v) {
        *nq = *v ? n / 3 - 1 : 0;
        sbuf_free(&key);
        return st;
    }
    engine_result rr, *r = &rr;
    double *row = malloc((rquery_nq_of(q->c) + 1) * sizeof *row);
    double *lam = calloc(3 * (rquery_nq_of(q->c) + 1), sizeof *lam);
    if (st == RFBI_OK && (!row || !lam))
        st = RFBI_ENOMEM;
    if (st == RFBI_OK)
        st = engine_psd_prepare(q->e, &q->c->prob, r);
    const size_t m = 8192;
    const double df = 1.0 / 163.84;
    for (size_t j = 1; j <= m && st == RFBI_OK; j++) {
        const double f = (double)j * df, om = 2.0 * M_PI * f;
        if ((st = engine_psd_row(q->e, f, row)) != RFBI_OK)
            break;
        for (size_t k = 0; k <= r->nq; k++) {
            lam[3 * k] += row[k] * df;
            lam[3 * k + 1] += om * row[k] * df;
            lam[3 * k + 2] += om * om * row[k] * df;
        }
    }
    if (st == RFBI_OK)
        st = qcache_put(q->mem, sbuf_text(&key), lam, 3 * (r->nq + 1));
    if (st == RFBI_OK) {
        *v = qcache_get(q->mem, sbuf_text(&key), &n);
        *nq = r->nq;
    } else if (!err[0]) {
        snprintf(err, errlen, "%s", rfbi_strerror(st));
    }
    free(row);
    free(lam);
    sbuf_free(&key);
    return st;
}

/* The record of q->c in q->rec, read unless it is the last one read. */
int rquery_record_of(rquery *q, char *err, size_t errlen)
{
    char key[sizeof q->reckey];
    if (q->rec && config_record_key(q->c, key, sizeof key) == RFBI_OK &&
        strcmp(key, q->reckey) == 0)
        return RFBI_OK;
    record_free(q->rec);
    q->rec = NULL;
    q->reckey[0] = '\0';
    return config_record_read(q->c, &q->rec, q->reckey, sizeof q->reckey, err, errlen);
}

/* Der Kiureghian's peak factor of output name (or "input") over T seconds,
   or (expected = 1) the expected peak: the factor times the exact sigma. */
int rquery_peak_of(rquery *q, const char *name, double T, const char *keys, int expected,
                   double *out, char *err, size_t errlen)
{
    int st = RFBI_OK;
    const double *lam = NULL, *v = NULL;
    size_t nq = 0;
    if (st == RFBI_OK)
        st = rquery_moments_entry(q, keys, &lam, &nq, err, errlen);
    if (st != RFBI_OK)
        return st;
    long k = 0;
    if (strcmp(name, "input") != 0) {
        if ((k = rquery_output_index(q->c, name)) < 0) {
            snprintf(err, errlen, "no output '%s' (or 'input')", name);
            return RFBI_EINVAL;
        }
        k++;
    }
    const double *l = lam + 3 * k;
    double pf;
    if ((st = montecarlo_peak_factor(l[0], l[1], l[2], T, 1, &pf)) != RFBI_OK) {
        snprintf(err, errlen, "no peak factor for '%s' over %g s (%s)", name, T, rfbi_strerror(st));
        return st;
    }
    *out = pf;
    if (expected) {
        if ((st = rquery_sigma_entry(q, keys, &v, err, errlen)) != RFBI_OK)
            return st;
        *out = pf * (k == 0 ? v[5] : v[RQ_HEAD + k - 1]);
    }
    return RFBI_OK;
}

/* The PSD of output name (or "input") at f Hz. */
int rquery_psd_at(rquery *q, const char *name, const char *fw, const char *keys, double *out,
                  char *err, size_t errlen)
{
    double f;
    int st = rquery_word_number(fw, 0.0, &f, err, errlen);
    if (st == RFBI_OK)
        st = rquery_make_config(q->c, keys, q->pt, err, errlen);
    if (st != RFBI_OK)
        return st;
    long k = -1;
    if (strcmp(name, "input") != 0 && (k = rquery_output_index(q->c, name)) < 0) {
        snprintf(err, errlen, "no output '%s' (or 'input')", name);
        return RFBI_EINVAL;
    }
    engine_result r;
    double *row = malloc((rquery_nq_of(q->c) + 1) * sizeof *row);
    st = row ? engine_psd_prepare(q->e, &q->c->prob, &r) : RFBI_ENOMEM;
    if (st == RFBI_OK)
        st = engine_psd_row(q->e, f, row);
    if (st == RFBI_OK)
        *out = row[k + 1];
    else
        snprintf(err, errlen, "%s", rfbi_strerror(st));
    free(row);
    return st;
}

/* Model quantities: param NAME, period J, mdamp J (the xi_e solved when mu
   is given). */
int rquery_model_value(rquery *q, const char *fn, const char *w, const char *keys, double *out,
                       char *err, size_t errlen)
{
    const double *v = NULL;
    int st = rquery_sigma_entry(q, keys, &v, err, errlen);
    if (st != RFBI_OK)
        return st;
    model_params p = q->c->prob.model;
    if (q->c->prob.have_mu) {
        if (v[3] != 0.0) {
            snprintf(err, errlen, "the linearized isolator locks here: no isolated modes");
            return RFBI_EINVAL;
        }
        p.xi_e = v[1];
    }
    model *m = NULL;
    if ((st = model_alloc(p.n_stories, p.base, &m)) == RFBI_OK)
        st = model_build(m, &p);
    double j = 0.0;
    if (st == RFBI_OK && strcmp(fn, "param") != 0)
        st = rquery_word_number(w, 1.0, &j, err, errlen);
    if (st == RFBI_OK && j > (double)m->n) {
        snprintf(err, errlen, "mode %s: the model has %zu", w, m->n);
        st = RFBI_EINVAL;
    }
    if (st == RFBI_OK && !strcmp(fn, "param")) {
        const struct {
            const char *k;
            double x;
        } t[] = {{"k", m->k},   {"kb", m->k_b}, {"cb", m->c_b},         {"ce", m->c_e},
                 {"Mt", m->M_t}, {"mref", m->m_ref}, {"wb", m->omega_b}, {"m", m->m}};
        size_t i = 0;
        while (i < sizeof t / sizeof t[0] && strcmp(t[i].k, w) != 0)
            i++;
        if (i == sizeof t / sizeof t[0]) {
            snprintf(err, errlen, "no parameter '%s' (k kb cb ce Mt mref wb m)", w);
            st = RFBI_EINVAL;
        } else {
            *out = t[i].x;
        }
    } else if (st == RFBI_OK && !strcmp(fn, "period")) {
        *out = 2.0 * M_PI / m->Om[(size_t)j - 1];
    } else if (st == RFBI_OK) {
        /* the eigenvalues of the balanced state matrix, in conjugate pairs
           -zeta w +- i w sqrt(1 - zeta^2), ordered by |lambda| */
        const size_t ns = m->ns;
        double *A = malloc(ns * ns * sizeof *A), *wr = malloc(ns * sizeof *wr),
               *wi = malloc(ns * sizeof *wi);
        if (!A || !wr || !wi)
            st = RFBI_ENOMEM;
        if (st == RFBI_OK) {
            memcpy(A, m->A, ns * ns * sizeof *A);
            if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)ns, A, (lapack_int)ns, wr, wi,
                              NULL, 1, NULL, 1) != 0)
                st = RFBI_ELAPACK;
        }
        if (st == RFBI_OK) {
            /* the j-th smallest |lambda| among the upper half-plane */
            double prev = -1.0, mag = 0.0, re = 0.0;
            for (size_t c = 0; c < (size_t)j; c++) {
                double best = INFINITY;
                for (size_t i = 0; i < ns; i++) {
                    const double a = hypot(wr[i], wi[i]);
                    if (wi[i] >= 0.0 && a > prev && a < best) {
                        best = a;
                        re = wr[i];
                    }
                }
                prev = mag = best;
            }
            if (!isfinite(mag)) {
                snprintf(err, errlen, "mode %s: no such complex mode", w);
                st = RFBI_EINVAL;
            } else {
                *out = -re / mag;
            }
        } else {
            snprintf(err, errlen, "%s", rfbi_strerror(st));
        }
        free(A);
        free(wr);
        free(wi);
    }
    model_free(m);
    return st;
}

