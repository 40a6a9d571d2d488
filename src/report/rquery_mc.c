/*
 * rquery_mc.c — the report's Monte Carlo queries (rquery.h): the ensemble
 * statistics of an output (mc), of the isolator (mcbase), the reductions
 * of paired fixed and isolated ensembles (mcred), the share of an output's
 * mean square below a frequency from the ensemble PSD (mcshare) and the
 * plan a run used (mcplan).  Every value comes from nlstats.h's cached
 * vectors, so a report value is the figure's value.
 */
#include "report/rquery_impl.h"
#include "core/errors.h"
#include "nonlinear/mcstats.h"
#include "nonlinear/montecarlo.h"
#include "nonlinear/nlstats.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The output index of name for q's configuration, or -1 with err. */
static long output_of(rquery *q, const char *name, char *err, size_t errlen)
{
    const long k = rquery_output_index(q->c, name);
    if (k < 0)
        snprintf(err, errlen, "no output '%s' for these keys", name);
    return k;
}

static int failed(int st, char *err, size_t errlen)
{
    if (!err[0])
        snprintf(err, errlen, "%s", rfbi_strerror(st));
    return st;
}

int rquery_mc_number(rquery *q, const char *fn, const char *const *w, const char *keys,
                     double *out, char *err, size_t errlen)
{
    const int is_mc = !strcmp(fn, "mc"), is_base = !strcmp(fn, "mcbase"),
              is_red = !strcmp(fn, "mcred"), is_share = !strcmp(fn, "mcshare"),
              is_plan = !strcmp(fn, "mcplan");
    if (!is_mc && !is_base && !is_red && !is_share && !is_plan)
        return RQUERY_NOT_MINE;
    double probe[NLSTATS_MC_BASE + NLSTATS_MC_PER + NLSTATS_RED_PER] = {0}, x;
    /* the statistic's name first, before anything is computed */
    if ((is_mc && nlstats_mc_stat(probe, w[0], &x) != RFBI_OK) ||
        (is_base && nlstats_mc_base_stat(probe, w[0], &x) != RFBI_OK) ||
        (is_red && nlstats_mc_red_stat(probe, w[0], &x) != RFBI_OK)) {
        snprintf(err, errlen, "no statistic '%s' (%s)", w[0],
                 nlstats_mc_stat_names(is_mc ? 0 : is_base ? 1 : 2));
        return RFBI_EINVAL;
    }
    int st = rquery_make_config(q->c, keys, q->pt, err, errlen);
    if (st != RFBI_OK)
        return st;
    const config *c = q->c;
    const int iso = c->prob.model.base == MODEL_BASE_ISOLATED;
    if ((is_base || is_red) && !iso) {
        snprintf(err, errlen, "%s is of the isolated base (these keys give a fixed one)", fn);
        return RFBI_EINVAL;
    }
    montecarlo_opts mo;
    config_montecarlo_opts(c, &mo);
    const double *v = NULL;
    size_t nq = 0;
    if (is_share) {
        double f0;
        if ((st = rquery_word_number(w[1], 0.0, &f0, err, errlen)) != RFBI_OK)
            return st;
        const long k = output_of(q, w[0], err, errlen);
        if (k < 0)
            return RFBI_EINVAL;
        size_t j = 0;
        while (j < mo.npsd && mo.psd_q[j] != (size_t)k)
            j++;
        if (j == mo.npsd) {
            snprintf(err, errlen, "'%s' must be among the keys' psd= outputs", w[0]);
            return RFBI_EINVAL;
        }
        size_t B;
        if ((st = nlstats_mc_psd(q->e, &c->prob, &mo, q->nl, &v, &B)) != RFBI_OK)
            return failed(st, err, errlen);
        const double df = v[0], *S = v + 3 + 2 * j * B;
        double all = 0.0, low = 0.0;
        for (size_t b = 0; b < B; b++) {
            all += S[b];
            if ((double)b * df < f0)
                low += S[b];
        }
        *out = all > 0.0 ? low / all : 0.0;
        return RFBI_OK;
    }
    if (is_red) {
        const long k = output_of(q, w[1], err, errlen);
        if (k < 0)
            return RFBI_EINVAL;
        /* the fixed base has every output but the base's: its index by name */
        size_t kf;
        if (model_output_index(c->prob.model.n_stories, MODEL_BASE_FIXED, w[1], &kf) !=
            RFBI_OK) {
            snprintf(err, errlen, "'%s' has no fixed-base counterpart", w[1]);
            return RFBI_EINVAL;
        }
        if ((st = nlstats_mc_pair(q->e, &c->prob, &mo, q->nl, &v, &nq)) != RFBI_OK)
            return failed(st, err, errlen);
        return nlstats_mc_red_stat(v + NLSTATS_RED_PER * kf, w[0], out);
    }
    if ((st = nlstats_mc(q->e, &c->prob, &mo, q->nl, &v, &nq)) != RFBI_OK)
        return failed(st, err, errlen);
    if (is_plan) {
        static const char *const plan[] = {"transient", "window", "period"};
        for (size_t j = 0; j < NLSTATS_MC_PLAN; j++)
            if (!strcmp(w[0], plan[j])) {
                *out = v[NLSTATS_MC_PER * nq + NLSTATS_MC_BASE + j];
                return RFBI_OK;
            }
        snprintf(err, errlen, "no plan value '%s' (transient window period)", w[0]);
        return RFBI_EINVAL;
    }
    if (is_base)
        return nlstats_mc_base_stat(v + NLSTATS_MC_PER * nq, w[0], out);
    const long k = output_of(q, w[1], err, errlen);
    if (k < 0)
        return RFBI_EINVAL;
    return nlstats_mc_stat(v + NLSTATS_MC_PER * (size_t)k, w[0], out);
}
