/*
 * rquery_impl.h — internal to the report's queries (rquery.c, the cached
 * entries and the dispatch; rquery_values.c, the quantities computed from
 * them; rquery_verify.c, the panels' verification): the query state and the
 * helpers the three files share.  No other file includes it.
 *
 * A sigma entry holds, for one canonical configuration, the outcome of the
 * linearization (xi_e, iterations, locked, mu_lock), the RMS ground
 * acceleration and every sigma by both exact routes:
 *     [nq, xi_e, iterations, locked, mu_lock, sigma_g, lyapunov[nq], quadrature[nq]].
 * The Lyapunov values are the ones reported (what `rfbi sigma` prints); the
 * quadrature values are the verification.
 */
#ifndef RFBI_RQUERY_IMPL_H
#define RFBI_RQUERY_IMPL_H

#include "core/engine.h"
#include "core/qcache.h"
#include "core/sbuf.h"
#include "input/config.h"
#include "nonlinear/record.h"
#include "report/rquery.h"

#define RQ_HEAD 6
#define RQ_KEYS_MAX 8192
#define RQ_META_MAX 16
#define RQ_BENCH_MAX 32

struct rquery {
    engine *e;
    qcache *mem;     /* sigma, psd and eq8 entries: this process only */
    qcache *nl;      /* Monte Carlo and record entries: persisted when a folder is given */
    config *c;
    record *rec;     /* the last record read, and its identity */
    char reckey[1200];
    rquery_opts o;
    const rquery_point *pt; /* the point of the query being answered (NULL: none) */
    size_t computed, served;
    double worst;
    char worst_where[RQ_KEYS_MAX];
    char text[RQ_KEYS_MAX];
    char meta_name[RQ_META_MAX][32];
    char *meta_value[RQ_META_MAX];
    size_t nmeta;
    char bench_name[RQ_BENCH_MAX][32]; /* the benchmark file's lines */
    char bench_value[RQ_BENCH_MAX][128];
    size_t nbench;
};

/* The shared helpers.  keys is a template's "KEY=VALUE ..." text (parsed
   here, once); err receives the message of an error, whose status is
   returned.  rquery.c: */
int rquery_make_config(config *c, const char *keys, const rquery_point *pt, char *err,
                       size_t errlen);
long rquery_output_index(const config *c, const char *name);
size_t rquery_nq_of(const config *c);
int rquery_sigma_compute(engine *e, const problem *p, double *v, size_t *n);
void rquery_verify(rquery *q, const double *v, const char *keys);
int rquery_key_of(const char *kind, const config *c, sbuf *key);
int rquery_entry_lookup(rquery *q, const char *kind, const char *keys, sbuf *key,
                        const double **v, size_t *n, char *err, size_t errlen);
int rquery_sigma_entry(rquery *q, const char *keys, const double **v, char *err, size_t errlen);
/* rquery_values.c (the quantities; rquery_number dispatches to them): */
int rquery_psd_entry(rquery *q, const char *name, const char *keys, const double **v, char *err,
                     size_t errlen);
int rquery_eq8(rquery *q, const char *keys, double *out, char *err, size_t errlen);
int rquery_val_of(rquery *q, const char *key, const char *keys, double *out, char *err,
                  size_t errlen);
int rquery_word_number(const char *w, double lo, double *out, char *err, size_t errlen);
int rquery_moments_entry(rquery *q, const char *keys, const double **v, size_t *nq, char *err,
                         size_t errlen);
int rquery_record_of(rquery *q, char *err, size_t errlen);
int rquery_peak_of(rquery *q, const char *name, double T, const char *keys, int expected,
                   double *out, char *err, size_t errlen);
int rquery_psd_at(rquery *q, const char *name, const char *fw, const char *keys, double *out,
                  char *err, size_t errlen);
int rquery_model_value(rquery *q, const char *fn, const char *w, const char *keys, double *out,
                       char *err, size_t errlen);
/* rquery_mc.c (the Monte Carlo functions): a status, or RQUERY_NOT_MINE when
   fn is none of them. */
#define RQUERY_NOT_MINE (-1)
int rquery_mc_number(rquery *q, const char *fn, const char *const *w, const char *keys,
                     double *out, char *err, size_t errlen);

#endif
