/*
 * rquery.c — the report's queries, cached by configuration; see rquery.h.
 *
 * A sigma entry holds, for one canonical configuration, the outcome of the
 * linearization (xi_e, iterations, locked, mu_lock), the RMS ground
 * acceleration and every sigma by both exact routes:
 *     [nq, xi_e, iterations, locked, mu_lock, sigma_g, lyapunov[nq], quadrature[nq]].
 * The Lyapunov values are the ones reported (what `rfbi sigma` prints); the
 * quadrature values are the verification.
 */
#include "report/rquery.h"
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

#define RQ_HEAD 6
#define RQ_KEYS_MAX 8192
#define RQ_META_MAX 16

struct rquery {
    engine *e;
    qcache *mem;     /* sigma, psd and eq8 entries: this process only */
    qcache *nl;      /* Monte Carlo and record entries: persisted when a folder is given */
    config *c;
    record *rec;     /* the last record read, and its identity */
    char reckey[1200];
    rquery_opts o;
    size_t computed, served;
    double worst;
    char worst_where[RQ_KEYS_MAX];
    char text[RQ_KEYS_MAX];
    char meta_name[RQ_META_MAX][32];
    char *meta_value[RQ_META_MAX];
    size_t nmeta;
};

static const rquery_function functions[] = {
    {"sigma", 1, 1, 0, "sigma QUANTITY KEYS: the sigma `rfbi sigma KEYS` prints (SI)"},
    {"xi_e", 0, 1, 0, "xi_e KEYS: the xi_e used (solved from Eq. 7 when mu= is given)"},
    {"mu_lock", 0, 1, 0, "mu_lock KEYS: the friction coefficient at which the linearized isolator locks"},
    {"iterations", 0, 1, 0, "iterations KEYS: sigma evaluations of the xi_e solve"},
    {"locked", 0, 1, 0, "locked KEYS: 1 when the linearized isolator locks"},
    {"rms_ag", 0, 1, 0, "rms_ag KEYS: RMS ground acceleration of the input, m/s^2"},
    {"cp", 1, 1, 0, "cp PARAM KEYS: a parameter of the input (S0 in cm^2/s^3, fc fg fm in Hz, xi_c xi_g xi_m)"},
    {"psd_fpeak", 1, 1, 0, "psd_fpeak QUANTITY KEYS: where the PSD (input: Phi_g) peaks on 0.01-10 Hz"},
    {"psd_peak", 1, 1, 0, "psd_peak QUANTITY KEYS: its peak value (SI per Hz)"},
    {"mc", 2, 1, 0, "mc STAT QUANTITY KEYS: Monte Carlo (sigma lo hi el rel peak pred pred_dav)"},
    {"rec", 2, 1, 0, "rec STAT QUANTITY KEYS: under record= (peak pred ratio)"},
    {"rec_duration", 0, 1, 0, "rec_duration KEYS: the record's D5-95 significant duration, s"},
    {"rec_pga", 0, 1, 0, "rec_pga KEYS: the record's peak ground acceleration, m/s^2"},
    {"rec_arias", 0, 1, 0, "rec_arias KEYS: the record's Arias intensity, m/s"},
    {"rec_fpeak", 0, 1, 0, "rec_fpeak KEYS: the record's predominant frequency (smoothed Fourier peak), Hz"},
    {"rec_pred_pga", 0, 1, 0, "rec_pred_pga KEYS: the PGA the input spectrum predicts over the record's D5-95 (Der Kiureghian), m/s^2"},
    {"rec_pred_arias", 0, 1, 0, "rec_pred_arias KEYS: the input spectrum's Arias intensity over the record's D5-95, pi sigma_g^2 T / (2 g), m/s"},
    {"mu_for", 0, 1, 0, "mu_for KEYS: the friction coefficient whose linearization (Eq. 7) gives the xi_e of KEYS"},
    {"psd_at", 2, 1, 0, "psd_at QUANTITY F KEYS: the PSD at F Hz (input: Phi_g), SI per Hz"},
    {"pfactor", 2, 1, 0, "pfactor QUANTITY T KEYS: Der Kiureghian's peak factor over T s"},
    {"epeak", 2, 1, 0, "epeak QUANTITY T KEYS: the expected peak over T s, pfactor x sigma"},
    {"param", 1, 1, 0, "param NAME KEYS: k (story stiffness), kb, cb, ce, Mt, mref, wb of the model (SI, unit floor mass)"},
    {"period", 1, 1, 0, "period J KEYS: the J-th natural period of the undamped building, s"},
    {"mdamp", 1, 1, 0, "mdamp J KEYS: the damping ratio of its J-th complex mode"},
    {"eq8", 0, 1, 0, "eq8 KEYS: relative difference of sigma_vb from Eq. (8)'s closed form (white input)"},
    {"val", 1, 1, 0, "val KEY KEYS: the value of a numeric key in KEYS (or its default)"},
    {"checked", 0, 0, 0, "checked: configurations computed by both routes so far"},
    {"worst_diff", 0, 0, 0, "worst_diff: their largest relative difference in any sigma"},
    {"worst_where", 0, 0, 1, "worst_where: the keys of that configuration"},
    {"meta", 1, 0, 1, "meta NAME: provenance (version, commit_date, lapack, blas, cairo, gnuplot, pandoc, cc)"},
    {NULL, 0, 0, 0, NULL},
};

const rquery_function *rquery_functions(void) { return functions; }

const rquery_function *rquery_find(const char *name)
{
    for (const rquery_function *f = functions; f->name; f++)
        if (strcmp(f->name, name) == 0)
            return f;
    return NULL;
}

int rquery_alloc(const rquery_opts *o, rquery **out)
{
    *out = NULL;
    rquery *q = calloc(1, sizeof *q);
    if (!q)
        return RFBI_ENOMEM;
    q->o = *o;
    int st = engine_alloc(&q->e);
    if (st == RFBI_OK)
        st = qcache_alloc(NULL, &q->mem);
    if (st == RFBI_OK)
        st = qcache_alloc(o->cachedir, &q->nl);
    if (st == RFBI_OK && !(q->c = malloc(sizeof *q->c)))
        st = RFBI_ENOMEM;
    if (st != RFBI_OK) {
        rquery_free(q);
        return st;
    }
    *out = q;
    return RFBI_OK;
}

void rquery_free(rquery *q)
{
    if (!q)
        return;
    engine_free(q->e);
    qcache_free(q->mem);
    qcache_free(q->nl);
    record_free(q->rec);
    free(q->c);
    for (size_t i = 0; i < q->nmeta; i++)
        free(q->meta_value[i]);
    free(q);
}

int rquery_set_meta(rquery *q, const char *name, const char *value)
{
    size_t i = 0;
    while (i < q->nmeta && strcmp(q->meta_name[i], name) != 0)
        i++;
    if (i == RQ_META_MAX || strlen(name) >= sizeof q->meta_name[0])
        return RFBI_EINVAL;
    char *v = malloc(strlen(value) + 1);
    if (!v)
        return RFBI_ENOMEM;
    strcpy(v, value);
    if (i == q->nmeta) {
        snprintf(q->meta_name[i], sizeof q->meta_name[i], "%s", name);
        q->meta_value[i] = NULL;
        q->nmeta++;
    }
    free(q->meta_value[i]);
    q->meta_value[i] = v;
    return RFBI_OK;
}

/* keys over rfbi's defaults, finished: what `rfbi sigma KEYS` would run. */
static int make_config(config *c, const char *keys, char *err, size_t errlen)
{
    config_default(c);
    char buf[RQ_KEYS_MAX];
    if (strlen(keys) >= sizeof buf) {
        snprintf(err, errlen, "the keys are longer than %zu characters", sizeof buf - 1);
        return RFBI_EINVAL;
    }
    snprintf(buf, sizeof buf, "%s", keys);
    char *save = NULL;
    for (char *t = strtok_r(buf, " \t\n", &save); t; t = strtok_r(NULL, " \t\n", &save)) {
        char *eq = strchr(t, '=');
        if (!eq || eq == t) {
            snprintf(err, errlen, "'%s' is not KEY=VALUE", t);
            return RFBI_EINVAL;
        }
        *eq = '\0';
        int st = config_set(c, t, eq + 1, "template", err, errlen);
        if (st != RFBI_OK)
            return st;
    }
    return config_finish(c, err, errlen);
}

/* Index of output name of the finished configuration c; -1 if none. */
static long output_index(const config *c, const char *name)
{
    size_t k;
    return model_output_index(c->prob.model.n_stories, c->prob.model.base, name, &k) == RFBI_OK
               ? (long)k
               : -1;
}

/* The number of outputs of c. */
static size_t nq_of(const config *c)
{
    return model_nq(c->prob.model.n_stories, c->prob.model.base);
}

/* Both routes for problem p into v (RQ_HEAD + 2 nq values). */
static int sigma_compute(engine *e, const problem *p, double *v, size_t *n)
{
    problem pq = *p;
    engine_result r;
    const size_t nq = model_nq(p->model.n_stories, p->model.base);
    pq.method = PROBLEM_QUADRATURE;
    int st = engine_sigma(e, &pq, &r, v + RQ_HEAD + nq);
    if (st != RFBI_OK)
        return st;
    pq.method = PROBLEM_LYAPUNOV;
    if ((st = engine_sigma(e, &pq, &r, v + RQ_HEAD)) != RFBI_OK)
        return st;
    v[0] = (double)nq;
    v[1] = r.xi_e;
    v[2] = (double)r.iterations;
    v[3] = r.locked;
    v[4] = r.mu_lock;
    v[5] = r.sigma_g;
    *n = RQ_HEAD + 2 * nq;
    return RFBI_OK;
}

/* Account a computed entry in the verification. */
static void verify(rquery *q, const double *v, const char *keys)
{
    const size_t nq = (size_t)v[0];
    for (size_t k = 0; k < nq; k++) {
        const double a = v[RQ_HEAD + k], b = v[RQ_HEAD + nq + k];
        const double d = b > 0.0 ? fabs(a - b) / b : fabs(a - b);
        if (d > q->worst) {
            q->worst = d;
            snprintf(q->worst_where, sizeof q->worst_where, "%s", keys);
        }
    }
    q->computed++;
}

static int key_of(const char *kind, const config *c, sbuf *key)
{
    sbuf_init(key);
    sbuf_printf(key, "%s ", kind);
    return config_canonical(c, key);
}

/* keys as a finished configuration (q->c), its cache key (kind, then the
   canonical text) in *key (the caller frees it), and *v the cached entry of
   *n values, or NULL on a miss. */
static int entry_lookup(rquery *q, const char *kind, const char *keys, sbuf *key,
                        const double **v, size_t *n, char *err, size_t errlen)
{
    *v = NULL;
    *n = 0;
    sbuf_init(key);
    int st = make_config(q->c, keys, err, errlen);
    if (st == RFBI_OK)
        st = key_of(kind, q->c, key);
    if (st == RFBI_OK && (*v = qcache_get(q->mem, sbuf_text(key), n)))
        q->served++;
    return st;
}

/* The sigma entry of keys (computed on a miss). */
static int sigma_entry(rquery *q, const char *keys, const double **v, char *err, size_t errlen)
{
    sbuf key;
    size_t n = 0;
    int st = entry_lookup(q, "sigma", keys, &key, v, &n, err, errlen);
    if (st != RFBI_OK || *v) {
        sbuf_free(&key);
        return st;
    }
    double *buf = malloc((RQ_HEAD + 2 * nq_of(q->c)) * sizeof *buf);
    if (st == RFBI_OK && !buf)
        st = RFBI_ENOMEM;
    if (st == RFBI_OK && (st = sigma_compute(q->e, &q->c->prob, buf, &n)) != RFBI_OK)
        snprintf(err, errlen, "%s", rfbi_strerror(st));
    if (st == RFBI_OK) {
        verify(q, buf, keys);
        st = qcache_put(q->mem, sbuf_text(&key), buf, n);
    }
    if (st == RFBI_OK)
        *v = qcache_get(q->mem, sbuf_text(&key), &n);
    free(buf);
    sbuf_free(&key);
    return st;
}

/* Where the PSD of output name (or "input") of keys peaks on 0.01..10 Hz
   (step 0.002 Hz): v[0] the frequency, v[1] the value. */
static int psd_entry(rquery *q, const char *name, const char *keys, const double **v, char *err,
                     size_t errlen)
{
    char kind[64];
    snprintf(kind, sizeof kind, "psdpeak %.40s", name);
    sbuf key;
    size_t n = 0;
    int st = entry_lookup(q, kind, keys, &key, v, &n, err, errlen);
    long idx = -1;
    if (st == RFBI_OK && strcmp(name, "input") != 0 && (idx = output_index(q->c, name)) < 0) {
        snprintf(err, errlen, "no output '%s' (or 'input')", name);
        st = RFBI_EINVAL;
    }
    if (st != RFBI_OK || *v) {
        sbuf_free(&key);
        return st;
    }
    engine_result r;
    double *row = malloc((nq_of(q->c) + 1) * sizeof *row);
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
   b = M_t / m_ref; the relative difference of the general solver's (Lyapunov)
   sigma_vb from it. */
static int eq8(rquery *q, const char *keys, double *out, char *err, size_t errlen)
{
    int st = make_config(q->c, keys, err, errlen);
    if (st != RFBI_OK)
        return st;
    const config *c = q->c;
    if (c->prob.spectrum.kind != SPECTRUM_WHITE || !c->prob.have_mu || c->prob.model.base != MODEL_BASE_ISOLATED) {
        snprintf(err, errlen, "needs input=white, mu= and the isolated base");
        return RFBI_EINVAL;
    }
    engine_result r;
    double *sigma = malloc(nq_of(c) * sizeof *sigma);
    if (!sigma)
        return RFBI_ENOMEM;
    if ((st = engine_sigma(q->e, &c->prob, &r, sigma)) == RFBI_OK) {
        const long k = output_index(c, "vb");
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

static int val_of(rquery *q, const char *key, const char *keys, double *out, char *err,
                  size_t errlen)
{
    int st = make_config(q->c, keys, err, errlen);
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
             {"h", c->story_h}};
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
                          "seed, h, not '%s'",
             key);
    return RFBI_EINVAL;
}

/* A word that is a number (a frequency, a duration, a mode number). */
static int word_number(const char *w, double lo, double *out, char *err, size_t errlen)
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
static int moments_entry(rquery *q, const char *keys, const double **v, size_t *nq, char *err,
                         size_t errlen)
{
    sbuf key;
    size_t n = 0;
    int st = entry_lookup(q, "moments", keys, &key, v, &n, err, errlen);
    if (st != RFBI_OK || *v) {
        *nq = *v ? n / 3 - 1 : 0;
        sbuf_free(&key);
        return st;
    }
    engine_result rr, *r = &rr;
    double *row = malloc((nq_of(q->c) + 1) * sizeof *row);
    double *lam = calloc(3 * (nq_of(q->c) + 1), sizeof *lam);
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
static int record_of(rquery *q, char *err, size_t errlen)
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
static int peak_of(rquery *q, const char *name, double T, const char *keys, int expected,
                   double *out, char *err, size_t errlen)
{
    int st = RFBI_OK;
    const double *lam = NULL, *v = NULL;
    size_t nq = 0;
    if (st == RFBI_OK)
        st = moments_entry(q, keys, &lam, &nq, err, errlen);
    if (st != RFBI_OK)
        return st;
    long k = 0;
    if (strcmp(name, "input") != 0) {
        if ((k = output_index(q->c, name)) < 0) {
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
        if ((st = sigma_entry(q, keys, &v, err, errlen)) != RFBI_OK)
            return st;
        *out = pf * (k == 0 ? v[5] : v[RQ_HEAD + k - 1]);
    }
    return RFBI_OK;
}

/* The PSD of output name (or "input") at f Hz. */
static int psd_at(rquery *q, const char *name, const char *fw, const char *keys, double *out,
                  char *err, size_t errlen)
{
    double f;
    int st = word_number(fw, 0.0, &f, err, errlen);
    if (st == RFBI_OK)
        st = make_config(q->c, keys, err, errlen);
    if (st != RFBI_OK)
        return st;
    long k = -1;
    if (strcmp(name, "input") != 0 && (k = output_index(q->c, name)) < 0) {
        snprintf(err, errlen, "no output '%s' (or 'input')", name);
        return RFBI_EINVAL;
    }
    engine_result r;
    double *row = malloc((nq_of(q->c) + 1) * sizeof *row);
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
static int model_value(rquery *q, const char *fn, const char *w, const char *keys, double *out,
                       char *err, size_t errlen)
{
    const double *v = NULL;
    int st = sigma_entry(q, keys, &v, err, errlen);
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
        st = word_number(w, 1.0, &j, err, errlen);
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

int rquery_number(rquery *q, const char *fn, const char *const *w, const char *keys, double *out,
                  char *err, size_t errlen)
{
    err[0] = '\0';
    const double *v = NULL;
    int st;
    if (!strcmp(fn, "sigma") || !strcmp(fn, "xi_e") || !strcmp(fn, "mu_lock") ||
        !strcmp(fn, "iterations") || !strcmp(fn, "locked") || !strcmp(fn, "rms_ag")) {
        if ((st = sigma_entry(q, keys, &v, err, errlen)) != RFBI_OK)
            return st;
        if (fn[0] == 's') {
            const long k = output_index(q->c, w[0]);
            if (k < 0) {
                snprintf(err, errlen, "no output '%s' for these keys", w[0]);
                return RFBI_EINVAL;
            }
            *out = v[RQ_HEAD + k];
        } else if (!strcmp(fn, "xi_e")) {
            *out = v[1];
        } else if (!strcmp(fn, "iterations")) {
            *out = v[2];
        } else if (!strcmp(fn, "locked")) {
            *out = v[3];
        } else if (!strcmp(fn, "mu_lock")) {
            *out = v[4];
        } else {
            *out = v[5];
        }
        return RFBI_OK;
    }
    if (!strcmp(fn, "cp")) {
        if ((st = make_config(q->c, keys, err, errlen)) != RFBI_OK)
            return st;
        const spectrum_params *s = &q->c->prob.spectrum;
        const struct {
            const char *k;
            double v;
        } t[] = {{"S0", s->S0 * 1e4}, {"fc", s->fc}, {"xi_c", s->xi_c}, {"fg", s->fg},
                 {"xi_g", s->xi_g},   {"fm", s->fm}, {"xi_m", s->xi_m}};
        for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
            if (!strcmp(t[i].k, w[0])) {
                *out = t[i].v;
                return RFBI_OK;
            }
        snprintf(err, errlen, "no parameter '%s' (S0 fc xi_c fg xi_g fm xi_m)", w[0]);
        return RFBI_EINVAL;
    }
    if (!strcmp(fn, "psd_fpeak") || !strcmp(fn, "psd_peak")) {
        if ((st = psd_entry(q, w[0], keys, &v, err, errlen)) != RFBI_OK)
            return st;
        *out = v[fn[4] == 'f' ? 0 : 1];
        return RFBI_OK;
    }
    if (!strcmp(fn, "mc")) {
        static const char *const stats[] = {"el", "sigma", "lo", "hi", "peak", "pred", "pred_dav"};
        size_t j = 0;
        while (j < 7 && strcmp(stats[j], w[0]) != 0)
            j++;
        if (j == 7 && strcmp(w[0], "rel") != 0) {
            snprintf(err, errlen, "no statistic '%s' (sigma lo hi el rel peak pred pred_dav)", w[0]);
            return RFBI_EINVAL;
        }
        if ((st = make_config(q->c, keys, err, errlen)) != RFBI_OK)
            return st;
        const long k = output_index(q->c, w[1]);
        if (k < 0) {
            snprintf(err, errlen, "no output '%s' for these keys", w[1]);
            return RFBI_EINVAL;
        }
        size_t nq;
        montecarlo_opts mo;
        config_montecarlo_opts(q->c, &mo);
        if ((st = nlstats_mc(q->e, &q->c->prob, &mo, q->nl, &v, &nq)) != RFBI_OK) {
            snprintf(err, errlen, "%s", rfbi_strerror(st));
            return st;
        }
        const double *o = v + NLSTATS_MC_PER * (size_t)k;
        *out = j < 7 ? o[j] : o[NLSTATS_MC_SIGMA] / o[NLSTATS_MC_EL] - 1.0;
        return RFBI_OK;
    }
    if (!strcmp(fn, "rec") || !strcmp(fn, "rec_duration") || !strcmp(fn, "rec_pga") ||
        !strcmp(fn, "rec_arias") || !strcmp(fn, "rec_fpeak") || !strcmp(fn, "rec_pred_pga") ||
        !strcmp(fn, "rec_pred_arias")) {
        if ((st = make_config(q->c, keys, err, errlen)) != RFBI_OK)
            return st;
        long k = 0;
        if (fn[3] == '\0') {
            if (strcmp(w[0], "peak") && strcmp(w[0], "pred") && strcmp(w[0], "ratio")) {
                snprintf(err, errlen, "no statistic '%s' (peak pred ratio)", w[0]);
                return RFBI_EINVAL;
            }
            if ((k = output_index(q->c, w[1])) < 0) {
                snprintf(err, errlen, "no output '%s' for these keys", w[1]);
                return RFBI_EINVAL;
            }
        }
        size_t nq;
        if ((st = record_of(q, err, errlen)) != RFBI_OK)
            return st;
        if ((st = nlstats_record(q->e, &q->c->prob, q->rec, q->reckey, q->c->substeps, q->nl, &v,
                                 &nq)) != RFBI_OK) {
            if (!err[0])
                snprintf(err, errlen, "%s", rfbi_strerror(st));
            return st;
        }
        const double *o = v + NLSTATS_REC_PER * (size_t)k;
        if (!strcmp(fn, "rec_duration"))
            *out = v[NLSTATS_REC_DURATION(nq)];
        else if (!strcmp(fn, "rec_pga"))
            *out = v[NLSTATS_REC_PGA(nq)];
        else if (!strcmp(fn, "rec_arias"))
            *out = v[NLSTATS_REC_ARIAS(nq)];
        else if (!strcmp(fn, "rec_pred_pga") || !strcmp(fn, "rec_pred_arias")) {
            const double T = v[NLSTATS_REC_DURATION(nq)];
            char k2[RQ_KEYS_MAX];
            snprintf(k2, sizeof k2, "%s", keys);
            if ((st = peak_of(q, "input", T, k2, 1, out, err, errlen)) != RFBI_OK)
                return st;
            if (fn[9] == 'a') {
                const double *sv = NULL;
                if ((st = sigma_entry(q, k2, &sv, err, errlen)) != RFBI_OK)
                    return st;
                *out = M_PI / (2.0 * RFBI_G) * sv[5] * sv[5] * T;
            }
        }
        else if (!strcmp(fn, "rec_fpeak"))
            *out = v[NLSTATS_REC_FPEAK(nq)];
        else if (!strcmp(w[0], "peak"))
            *out = o[NLSTATS_REC_PEAK];
        else if (!strcmp(w[0], "pred"))
            *out = o[NLSTATS_REC_PRED];
        else
            *out = o[NLSTATS_REC_PRED] / o[NLSTATS_REC_PEAK];
        return RFBI_OK;
    }
    if (!strcmp(fn, "mu_for")) {
        if ((st = sigma_entry(q, keys, &v, err, errlen)) != RFBI_OK)
            return st;
        const config *c = q->c;
        if (c->prob.have_mu || c->prob.model.base != MODEL_BASE_ISOLATED) {
            snprintf(err, errlen, "needs the isolated base with xi_e given (not mu)");
            return RFBI_EINVAL;
        }
        /* Eq. (7) read for mu': mu' = xi_e sqrt(2 pi) w_b sigma_vb (m_ref / M_t) / g */
        const double mb = 1.0 / c->prob.model.alpha, Mt = mb + (double)c->prob.model.n_stories;
        const double ratio = c->prob.model.mref == MODEL_MREF_TOTAL ? 1.0 : mb / Mt;
        const double wb = 2.0 * M_PI / c->prob.model.Tb;
        *out = c->prob.model.xi_e * sqrt(2.0 * M_PI) * wb * v[RQ_HEAD + output_index(c, "vb")] * ratio /
               RFBI_G;
        return RFBI_OK;
    }
    if (!strcmp(fn, "psd_at"))
        return psd_at(q, w[0], w[1], keys, out, err, errlen);
    if (!strcmp(fn, "pfactor") || !strcmp(fn, "epeak")) {
        double T;
        if ((st = word_number(w[1], 0.0, &T, err, errlen)) != RFBI_OK)
            return st;
        return peak_of(q, w[0], T, keys, fn[0] == 'e', out, err, errlen);
    }
    if (!strcmp(fn, "param") || !strcmp(fn, "period") || !strcmp(fn, "mdamp"))
        return model_value(q, fn, w[0], keys, out, err, errlen);
    if (!strcmp(fn, "eq8"))
        return eq8(q, keys, out, err, errlen);
    if (!strcmp(fn, "val"))
        return val_of(q, w[0], keys, out, err, errlen);
    if (!strcmp(fn, "checked")) {
        *out = (double)q->computed;
        return RFBI_OK;
    }
    if (!strcmp(fn, "worst_diff")) {
        *out = q->worst;
        return RFBI_OK;
    }
    snprintf(err, errlen, "'%s' is not a numeric function", fn);
    return RFBI_EINVAL;
}

int rquery_text(rquery *q, const char *fn, const char *const *w, const char *keys,
                const char **out, char *err, size_t errlen)
{
    (void)keys;
    err[0] = '\0';
    if (!strcmp(fn, "worst_where")) {
        *out = q->worst_where;
        return RFBI_OK;
    }
    if (!strcmp(fn, "meta")) {
        for (size_t i = 0; i < q->nmeta; i++)
            if (!strcmp(q->meta_name[i], w[0])) {
                *out = q->meta_value[i];
                return RFBI_OK;
            }
        snprintf(err, errlen, "no provenance item '%s'", w[0]);
        return RFBI_EINVAL;
    }
    snprintf(err, errlen, "'%s' is not a text function", fn);
    return RFBI_EINVAL;
}

/* ---- every sweep-panel point, in parallel --------------------------------- */

typedef struct {
    const problem *ps; /* [n] the problems */
    double *v;         /* [n x stride] results */
    size_t stride;
} job;

static int verify_task(void *ctx, void *ws, size_t i)
{
    const job *j = ctx;
    size_t n;
    return sigma_compute(ws, &j->ps[i], j->v + i * j->stride, &n);
}

/* Append a problem and its display text to the growing lists. */
static int list_push(problem **ps, char ***keys, size_t *n, size_t *cap, const problem *p,
                     const char *text)
{
    if (*n == *cap) {
        const size_t nc = *cap ? 2 * *cap : 1024;
        problem *np = realloc(*ps, nc * sizeof *np);
        if (np)
            *ps = np;
        char **nk = np ? realloc(*keys, nc * sizeof *nk) : NULL;
        if (nk)
            *keys = nk;
        if (!np || !nk)
            return RFBI_ENOMEM;
        *cap = nc;
    }
    (*ps)[*n] = *p;
    if (!((*keys)[*n] = malloc(strlen(text) + 1)))
        return RFBI_ENOMEM;
    strcpy((*keys)[(*n)++], text);
    return RFBI_OK;
}

int rquery_verify_panels(rquery *q, char *err, size_t errlen)
{
    err[0] = '\0';
    /* the distinct problems not yet in the cache: each curve's keys (the
       definition's text, parsed once), then the swept field set, typed */
    size_t cap = 0, n = 0;
    problem *ps = NULL;
    char **keys = NULL;
    qcache *seen = NULL;
    int st = qcache_alloc(NULL, &seen);
    for (size_t f = 0; f < q->o.nfigs && st == RFBI_OK; f++)
        for (size_t p = 0; p < q->o.figs[f].npanels && st == RFBI_OK; p++) {
            const figdef_file *fd = &q->o.figs[f];
            const figdef_panel *pn = &fd->panels[p];
            if (pn->kind != FIGDEF_SWEEP)
                continue;
            for (size_t c = 0; c < pn->ncurves && st == RFBI_OK; c++)
                for (int ratio = 0; ratio < 1 + (pn->ratio[0] != '\0') && st == RFBI_OK;
                     ratio++) {
                    char kv[RQ_KEYS_MAX];
                    snprintf(kv, sizeof kv, "%s %s%s%s", fd->defaults, pn->curves[c].keys,
                             ratio ? " " : "", ratio ? pn->ratio : "");
                    if ((st = make_config(q->c, kv, err, errlen)) != RFBI_OK)
                        break;
                    const problem base = q->c->prob;
                    for (size_t k = 0; k < pn->npoints && st == RFBI_OK; k++) {
                        const double x = sweep_axis_value(&pn->axis, k);
                        q->c->prob = base;
                        if ((st = problem_set(&q->c->prob, pn->axis.param, x)) != RFBI_OK)
                            break;
                        sbuf key;
                        size_t m;
                        st = key_of("sigma", q->c, &key);
                        if (st == RFBI_OK && !qcache_get(q->mem, sbuf_text(&key), &m) &&
                            !qcache_get(seen, sbuf_text(&key), &m)) {
                            /* what the report shows of it (a message, never parsed) */
                            char shown[RQ_KEYS_MAX];
                            snprintf(shown, sizeof shown, "%s %s %s=%.15g%s%s", fd->defaults,
                                     pn->curves[c].keys, pn->x, x, ratio ? " " : "",
                                     ratio ? pn->ratio : "");
                            st = qcache_put(seen, sbuf_text(&key), NULL, 0);
                            if (st == RFBI_OK)
                                st = list_push(&ps, &keys, &n, &cap, &q->c->prob, shown);
                        }
                        sbuf_free(&key);
                    }
                }
        }
    qcache_free(seen);
    /* compute them on the pool; account them in order */
    job j = {ps, NULL, RQ_HEAD + 2 * MODEL_NQ_MAX};
    const size_t nt = pool_threads(q->o.threads, n);
    void **es = NULL;
    if (st == RFBI_OK && n) {
        j.v = malloc(n * j.stride * sizeof *j.v);
        es = calloc(nt, sizeof *es);
        if (!j.v || !es)
            st = RFBI_ENOMEM;
        for (size_t t = 0; t < nt && st == RFBI_OK; t++) {
            engine *e = NULL;
            st = engine_alloc(&e);
            es[t] = e;
        }
    }
    if (st == RFBI_OK && n) {
        size_t bad = 0;
        const pool_job pj = {nt, n, verify_task, &j, es, NULL};
        if ((st = pool_run(&pj, &bad)) != RFBI_OK)
            snprintf(err, errlen, "%s: %s", keys[bad], rfbi_strerror(st));
        for (size_t i = 0; i < n && st == RFBI_OK; i++) {
            const double *v = j.v + i * j.stride;
            verify(q, v, keys[i]);
            sbuf key;
            q->c->prob = ps[i];
            st = key_of("sigma", q->c, &key);
            if (st == RFBI_OK)
                st = qcache_put(q->mem, sbuf_text(&key), v, RQ_HEAD + 2 * (size_t)v[0]);
            sbuf_free(&key);
        }
    }
    for (size_t t = 0; es && t < nt; t++)
        engine_free(es[t]);
    free(es);
    for (size_t i = 0; i < n; i++)
        free(keys[i]);
    free(keys);
    free(ps);
    free(j.v);
    return st;
}

void rquery_counts(const rquery *q, size_t *computed, size_t *served)
{
    *computed = q->computed;
    *served = q->served;
}
