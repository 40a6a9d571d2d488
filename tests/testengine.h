/*
 * testengine.h — for the tests that run whole configurations: the engine's
 * facts and its sigmas in one value (the engine itself writes the sigmas to
 * the caller's array), from a configuration built by the input layer.
 */
#ifndef RFBI_TESTENGINE_H
#define RFBI_TESTENGINE_H

#include "core/engine.h"
#include "input/config.h"

#include <string.h>

typedef struct {
    size_t nq;
    int have_mu;
    double xi_e;
    unsigned iterations;
    int locked;
    double mu_lock;
    double sigma_g;
    double sigma[MODEL_NQ_MAX];
} full_result;

static inline void full_result_take(const engine_result *r, full_result *out)
{
    out->nq = r->nq;
    out->have_mu = r->have_mu;
    out->xi_e = r->xi_e;
    out->iterations = r->iterations;
    out->locked = r->locked;
    out->mu_lock = r->mu_lock;
    out->sigma_g = r->sigma_g;
}

/* engine_sigma of c's problem into one value */
static inline int full_sigma(engine *e, const config *c, full_result *out)
{
    engine_result r;
    const int st = engine_sigma(e, &c->prob, &r, out->sigma);
    if (st == 0)
        full_result_take(&r, out);
    return st;
}

/* engine_psd_prepare of c's problem */
static inline int full_psd_prepare(engine *e, const config *c, full_result *out)
{
    engine_result r;
    const int st = engine_psd_prepare(e, &c->prob, &r);
    if (st == 0)
        full_result_take(&r, out);
    return st;
}

/* MODEL.md's figure defaults as a typed problem (N = 5, set A, Ts = 0.5 s,
   Tb = 2 s, xi_b = xi_e = 0.10, M 7.3), as config_default would give it */
static inline problem test_problem_default(void)
{
    problem p;
    memset(&p, 0, sizeof p);
    model_params_default(&p.model);
    model_damping_set('A', p.model.n_stories, p.model.xi);
    spectrum_table1("M7.3", &p.spectrum);
    return p;
}

#endif
