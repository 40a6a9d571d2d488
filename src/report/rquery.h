/*
 * rquery.h — the values a report template may ask for (tmpl.h), computed
 * with the engine and cached by configuration (qcache.h): each distinct
 * configuration is computed once per build, by both exact routes (Lyapunov
 * and quadrature), and the largest difference between the routes over every
 * configuration computed is kept as the report's verification.  Monte Carlo
 * and record statistics come from nlstats.h, through the cache folder that
 * `rfbi figures` filled when the two share it.
 *
 * A query is a function name, up to two words (a quantity, a statistic, a
 * key name) and a key string in the CLI's key language ("Ts=0.5 xi=A");
 * the keys are applied over rfbi's defaults, exactly as `rfbi sigma KEYS`
 * would apply them.  rquery_functions lists every function with its words.
 */
#ifndef RQUERY_H
#define RQUERY_H

#include "core/problem.h"
#include "figures/figdef.h"

#include <stddef.h>

typedef struct rquery rquery;

typedef struct {
    const char *cachedir;     /* persisted Monte Carlo, record and sigma entries; NULL: none */
    const char *benchfile;    /* the committed benchmark figures (bench NAME): an INI file
                                 of NAME = VALUE lines that make bench writes; NULL: none */
    const figdef_file *figs;  /* the figure definitions (for verify_panels) */
    size_t nfigs;
    size_t threads;           /* for the panel verification; 0: one per processor */
} rquery_opts;

/* Errors: RFBI_ENOMEM, RFBI_EIO (cache folder, or a benchmark file that
   cannot be read), RFBI_EFORMAT (a benchmark file not NAME = VALUE lines). */
int rquery_alloc(const rquery_opts *o, rquery **out);
/* NULL-safe. */
void rquery_free(rquery *q);

/* A function's signature: how many words precede its keys, whether it takes
   keys at all, and whether it yields text (not a number). */
typedef struct {
    const char *name;
    unsigned words;
    int keys;       /* 1: takes KEY=VALUE arguments */
    int text;       /* 1: a text value (rquery_text), else a number */
    const char *doc;
} rquery_function;

/*
 * The keys a query of function name reads, as config_use groups (THE RULE
 * FOR KEYS, input/config.h), for the check of its own keys; 0 for a name
 * that is no function.
 */
unsigned rquery_function_uses(const char *name);


/* The table of functions, terminated by a NULL name. */
const rquery_function *rquery_functions(void);
/* The entry of name, or NULL. */
const rquery_function *rquery_find(const char *name);

/* A sweep's point: typed fields set on the problem of a query after its
   keys are parsed (core/problem.h), so that a swept value is never printed
   to be parsed again.  At most RQUERY_POINT_MAX fields; n = 0: none. */
#define RQUERY_POINT_MAX 8
typedef struct {
    size_t n;
    problem_param param[RQUERY_POINT_MAX];
    double value[RQUERY_POINT_MAX];
} rquery_point;

/*
 * THE RULE FOR KEYS for one query: own (the query's own KEY=VALUE words,
 * no key twice) must be keys the function reads under keys (the query's
 * whole keys, context and key sets first) and the point pt.  Errors:
 * RFBI_EINVAL with err naming the key and why, and those of the keys.
 */
int rquery_check_keys(const char *name, const char *keys, const rquery_point *pt, const char *own,
                      char *err, size_t errlen);

/* The keys of a query (its whole keys, context first, and the point pt)
   parsed into a finished configuration and thrown away: the faults of the
   keys without a computation (tmpl_check).  Errors: RFBI_EINVAL with err,
   RFBI_ENOMEM. */
int rquery_check_config(const char *keys, const rquery_point *pt, char *err, size_t errlen);


/*
 * Evaluate numeric function fn with words w (NULL-terminated array of its
 * `words` words) over keys (a template's "KEY=VALUE ..." text, parsed here
 * once), then the point pt (NULL: none; each field checked to fit the keys,
 * config_check_sweep).  err receives the fault (a bad key, an unknown
 * quantity, a numerical failure with its cause).  Errors: RFBI_EINVAL (bad
 * input: keys, words, a point outside a field's domain), and the engine's
 * numerical codes.
 */
int rquery_number(rquery *q, const char *fn, const char *const *w, const char *keys,
                  const rquery_point *pt, double *out, char *err, size_t errlen);

/* A text function (meta NAME, worst_where): *out points to text owned by q. */
int rquery_text(rquery *q, const char *fn, const char *const *w, const char *keys,
                const rquery_point *pt, const char **out, char *err, size_t errlen);

/* Provenance strings set by the caller (meta NAME): version, commit_date, ... */
int rquery_set_meta(rquery *q, const char *name, const char *value);

/*
 * Every point of every sweep panel of the figures (and each ratio panel's
 * denominator), computed by both routes into the cache, on opts.threads
 * threads, or read from the persisted cache (opts.cachedir), where an
 * earlier run of the same program left both routes' results; the count and
 * the largest difference join the verification either way, in the panels'
 * order, so that neither depends on the cache.
 */
int rquery_verify_panels(rquery *q, char *err, size_t errlen);

/* Counters: distinct configurations whose sigma both routes gave (now or
   in an earlier run, persisted), and the queries answered from a cache. */
void rquery_counts(const rquery *q, size_t *computed, size_t *served);

#endif
