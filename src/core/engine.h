/*
 * engine.h — one problem (problem.h), end to end: the models, the cached
 * input filter, the equivalent linearization when mu is given, the
 * locked-isolator outcome, and the sigma (or PSD) of every output by the
 * chosen route.
 * An engine owns workspaces sized for one N and reallocates them only when
 * N changes, so a sweep over any other key allocates nothing per point.
 * One engine per thread.
 */
#ifndef ENGINE_H
#define ENGINE_H

#include "core/problem.h"
#include "core/model.h"
#include "core/covariance.h"

#include <stddef.h>

typedef struct engine engine;

/* What an engine found besides the sigmas, which go to the caller's array. */
typedef struct {
    size_t nq;                 /* outputs: model_nq(N, base) (model.h order) */
    int have_mu;               /* xi_e was solved from mu */
    double xi_e;               /* the xi_e used (INFINITY when locked) */
    unsigned iterations;       /* sigma evaluations of the xi_e solve */
    int locked;                /* the linearized isolator locks (mu >= mu_lock) */
    double mu_lock;            /* locking threshold (INFINITY: never) */
    double sigma_g;            /* RMS ground acceleration, m/s^2 (INFINITY: white) */
    double mu;                 /* the friction coefficient mu' when have_mu (else 0) */
    covariance_check check;    /* the last variance solve's check (covariance.h): the
                                  route that answered, or why none passed */
} engine_result;

/* Errors: RFBI_ENOMEM. */
int engine_alloc(engine **out);

/* The tolerance of the covariance check (covariance.h, covariance_check) for
   every later computation of e; 0 restores COVARIANCE_CHECK_RTOL.  Only a
   caller with a check of its own widens it (the Eq. (8) query, whose
   closed form is its check, outside the domain).  Errors: RFBI_EINVAL. */
int engine_set_check_rtol(engine *e, double rtol);
/* NULL-safe. */
void engine_free(engine *e);

/* n engines, one for each thread of a pool (pool.h's workspaces, hence
   void *): *out owns them (free with engine_free_array; NULL on failure, when
   nothing is left allocated).  Errors: RFBI_ENOMEM. */
int engine_alloc_array(size_t n, void ***out);

/* Free the n engines of es and es itself; NULL-safe. */
void engine_free_array(void **es, size_t n);

/*
 * The sigma of every output of problem p: sigma is the caller's array of
 * model_nq(p->model.n_stories, p->model.base) doubles (SI units); info
 * receives the linearization's facts.  Errors: RFBI_EINVAL (NULL), and
 * those of model_build, covariance_*, linearize_solve.
 */
int engine_sigma(engine *e, const problem *p, engine_result *info, double *sigma);

/*
 * Prepare p for PSD rows (solving xi_e when mu is given; info as for
 * engine_sigma), then engine_psd_row gives, at f Hz,
 * row[0] = Phi_g(f) and row[1 + k] = |H_k(2 pi f)|^2 Phi_g(f), k < res->nq
 * (one-sided per Hz; units of output k squared per Hz).
 */
int engine_psd_prepare(engine *e, const problem *p, engine_result *info);
int engine_psd_row(engine *e, double f, double *row);

/* Name and unit of output k of the last prepared configuration. */
int engine_output_name(const engine *e, size_t k, char *name, size_t size, const char **unit);

#endif
