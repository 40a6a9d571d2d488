/*
 * rquery_verify.c — every point of every sweep panel computed by both exact
 * routes on the thread pool before the report is evaluated; see rquery.h.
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
    return rquery_sigma_compute(ws, &j->ps[i], j->v + i * j->stride, &n);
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
                    if ((st = rquery_make_config(q->c, kv, NULL, err, errlen)) != RFBI_OK)
                        break;
                    const problem base = q->c->prob;
                    for (size_t k = 0; k < pn->npoints && st == RFBI_OK; k++) {
                        const double x = sweep_axis_value(&pn->axis, k);
                        q->c->prob = base;
                        if ((st = problem_set(&q->c->prob, pn->axis.param, x)) != RFBI_OK)
                            break;
                        sbuf key;
                        size_t m;
                        st = rquery_key_of("sigma", q->c, &key);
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
    /* the ones an earlier run of this program persisted (q->nl) are read;
       the others are computed on the pool, each row sized for the largest
       output count among them; all are accounted in list order, so that the
       verification's counts and its worst case do not depend on the cache */
    const double **disk = n ? calloc(n, sizeof *disk) : NULL;
    size_t *todo = n ? malloc(n * sizeof *todo) : NULL;
    problem *pt = n ? malloc(n * sizeof *pt) : NULL;
    if (n && (!disk || !todo || !pt) && st == RFBI_OK)
        st = RFBI_ENOMEM;
    size_t nt_todo = 0, nqmax = 0;
    for (size_t i = 0; i < n && st == RFBI_OK; i++) {
        sbuf key;
        size_t m;
        q->c->prob = ps[i];
        if ((st = rquery_key_of("sigma", q->c, &key)) == RFBI_OK &&
            !(disk[i] = qcache_get(q->nl, sbuf_text(&key), &m))) {
            pt[nt_todo] = ps[i];
            todo[nt_todo++] = i;
            m = model_nq(ps[i].model.n_stories, ps[i].model.base);
            nqmax = m > nqmax ? m : nqmax;
        }
        sbuf_free(&key);
    }
    job j = {pt, NULL, RQ_HEAD + 2 * nqmax};
    const size_t nt = pool_threads(q->o.threads, nt_todo);
    void **es = NULL;
    if (st == RFBI_OK && nt_todo) {
        j.v = malloc(nt_todo * j.stride * sizeof *j.v);
        st = j.v ? engine_alloc_array(nt, &es) : RFBI_ENOMEM;
    }
    if (st == RFBI_OK && nt_todo) {
        size_t bad = 0;
        const pool_job pj = {nt, nt_todo, verify_task, &j, es, NULL};
        if ((st = pool_run(&pj, &bad)) != RFBI_OK)
            snprintf(err, errlen, "%s: %s", keys[todo[bad]], rfbi_strerror(st));
    }
    for (size_t i = 0, t = 0; i < n && st == RFBI_OK; i++) {
        const int fresh = !disk[i];
        const double *v = fresh ? j.v + (t++) * j.stride : disk[i];
        rquery_verify(q, v, keys[i]);
        sbuf key;
        q->c->prob = ps[i];
        st = rquery_key_of("sigma", q->c, &key);
        const size_t len = RQ_HEAD + 2 * (size_t)v[0];
        if (st == RFBI_OK)
            st = qcache_put(q->mem, sbuf_text(&key), v, len);
        if (st == RFBI_OK && fresh)
            st = qcache_put(q->nl, sbuf_text(&key), v, len);
        sbuf_free(&key);
    }
    free(disk);
    free(todo);
    free(pt);
    engine_free_array(es, nt);
    for (size_t i = 0; i < n; i++)
        free(keys[i]);
    free(keys);
    free(ps);
    free(j.v);
    return st;
}

