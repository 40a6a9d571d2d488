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

/* ---- the statistics by name -------------------------------------------- */

typedef struct {
    const char *name;
    size_t at;
} stat_slot;

#define CI3(pre, at) {pre, at}, {pre "_lo", at + 1}, {pre "_hi", at + 2}
static const stat_slot out_slots[] = {
    {"el", NLSTATS_MC_EL},          CI3("sigma", NLSTATS_MC_SIGMA),
    {"peak", NLSTATS_MC_PEAK},      {"pred", NLSTATS_MC_PRED},
    {"pred_dav", NLSTATS_MC_PRED_DAV},
    CI3("p50", NLSTATS_MC_FRAC),    CI3("p84", NLSTATS_MC_FRAC + 3),
    CI3("p90", NLSTATS_MC_FRAC + 6), {"lo", NLSTATS_MC_LO}, {"hi", NLSTATS_MC_HI},
    {NULL, 0},
};
#define SUMMARY4(pre, at)                                                                     \
    CI3(pre, at), CI3(pre "_p50", at + 3), CI3(pre "_p84", at + 6), CI3(pre "_p90", at + 9)
static const stat_slot base_slots[] = {
    CI3("slip", NLSTATS_MC_SLIP), CI3("episodes", NLSTATS_MC_EPISODES),
    CI3("offset_rms", NLSTATS_MC_OFFSET_RMS), SUMMARY4("offset", NLSTATS_MC_OFFSET),
    SUMMARY4("residual", NLSTATS_MC_RESIDUAL), {NULL, 0},
};
static const stat_slot red_slots[] = {
    CI3("sigma", NLSTATS_RED_SIGMA), CI3("peak", NLSTATS_RED_PEAK), CI3("p84", NLSTATS_RED_P84),
    {NULL, 0},
};

static int slot_of(const stat_slot *t, const char *name, size_t *at)
{
    for (; t->name; t++)
        if (!strcmp(t->name, name)) {
            *at = t->at;
            return RFBI_OK;
        }
    return RFBI_EINVAL;
}

/* a / b - 1, and 0 where a equals b: a base that neither the linearization
   nor the exact model moves (both sigma 0: the friction never yields) is
   predicted without error, not 0/0. */
static double rel_err(double a, double b)
{
    return a == b ? 0.0 : a / b - 1.0;
}

int nlstats_mc_stat(const double *o, const char *name, double *out)
{
    size_t at;
    if (!o || !name || !out)
        return RFBI_EINVAL;
    if (!strcmp(name, "rel"))
        *out = rel_err(o[NLSTATS_MC_SIGMA], o[NLSTATS_MC_EL]);
    else if (!strcmp(name, "elerr"))
        *out = rel_err(o[NLSTATS_MC_EL], o[NLSTATS_MC_SIGMA]);
    else if (!strcmp(name, "elerr_lo")) /* through sigma_mc's interval */
        *out = rel_err(o[NLSTATS_MC_EL], o[NLSTATS_MC_HI]);
    else if (!strcmp(name, "elerr_hi"))
        *out = rel_err(o[NLSTATS_MC_EL], o[NLSTATS_MC_LO]);
    else if (!strcmp(name, "peak_lo")) /* apart from the peak: added later */
        *out = o[NLSTATS_MC_PEAK_LO];
    else if (!strcmp(name, "peak_hi"))
        *out = o[NLSTATS_MC_PEAK_HI];
    else if (slot_of(out_slots, name, &at) == RFBI_OK)
        *out = o[at];
    else
        return RFBI_EINVAL;
    return RFBI_OK;
}

int nlstats_mc_base_stat(const double *b, const char *name, double *out)
{
    size_t at;
    if (!b || !name || !out || slot_of(base_slots, name, &at) != RFBI_OK)
        return RFBI_EINVAL;
    *out = b[at];
    return RFBI_OK;
}

int nlstats_mc_red_stat(const double *r, const char *name, double *out)
{
    size_t at;
    if (!r || !name || !out || slot_of(red_slots, name, &at) != RFBI_OK)
        return RFBI_EINVAL;
    *out = r[at];
    return RFBI_OK;
}

const char *nlstats_mc_stat_names(int which)
{
    switch (which) {
    case 0:
        return "el sigma sigma_lo sigma_hi lo hi rel elerr elerr_lo elerr_hi peak peak_lo peak_hi "
               "pred pred_dav "
               "p50 p50_lo p50_hi p84 p84_lo p84_hi p90 p90_lo p90_hi";
    case 1:
        return "slip episodes offset_rms offset offset_p50 offset_p84 offset_p90 residual "
               "residual_p50 residual_p84 residual_p90 (each also _lo, _hi)";
    default: return "sigma peak p84 (each also _lo, _hi)";
    }
}

/* The key of a Monte Carlo entry: every option but the thread count, which
   changes no number. */
static int mc_key(const char *kind, const problem *p, const montecarlo_opts *o, sbuf *key)
{
    int st = key_init(kind, p, key);
    sbuf_printf(key, " samples=%zu seed=%llu duration=%.17g transient=%.17g dt=%.17g "
                     "substeps=%zu omega_h=%.17g decay=%.17g confidence=%.17g taper=%.17g "
                     "rest=%.17g integrator=%d",
                o->samples, (unsigned long long)o->seed, o->duration, o->transient, o->dt,
                o->substeps, o->omega_h, o->decay, o->confidence, o->taper, o->rest,
                (int)o->method);
    if (o->npsd) {
        sbuf_printf(key, " psd_window=%.17g psd=", o->psd_window);
        for (size_t j = 0; j < o->npsd; j++)
            sbuf_printf(key, "%s%zu", j ? "," : "", o->psd_q[j]);
    }
    return st;
}

/* A summary's (value, low, high) triples from mcstats_ci's. */
static double *put_ci(double *v, mcstats_ci c)
{
    v[0] = c.v;
    v[1] = c.lo;
    v[2] = c.hi;
    return v + 3;
}

static double *put_summary(double *v, const mcstats_summary *s)
{
    v = put_ci(v, s->mean);
    for (size_t j = 0; j < MCSTATS_NFRAC; j++)
        v = put_ci(v, s->frac[j]);
    return v;
}

/* The Monte Carlo vector of a result (nlstats.h's layout) into out. */
static int mc_vector(const montecarlo_result *res, double *out)
{
    const size_t nq = res->nq, n = res->opts.samples;
    double *work = malloc(2 * n * sizeof *work);
    int st = work ? RFBI_OK : RFBI_ENOMEM;
    for (size_t k = 0; st == RFBI_OK && k < nq; k++) {
        montecarlo_stat sm;
        mcstats_summary ps;
        double pk = 0.0, pd = 0.0;
        st = montecarlo_result_stat(res, k, 1, &sm, &pk);
        if (st == RFBI_OK)
            st = montecarlo_result_stat(res, k, 0, &sm, &pd);
        if (st == RFBI_OK)
            st = montecarlo_result_peaks(res, k, work, &ps);
        if (st != RFBI_OK)
            break;
        double *ok = out + NLSTATS_MC_PER * k;
        ok[NLSTATS_MC_EL] = res->el_sigma[k];
        ok[NLSTATS_MC_SIGMA] = sm.sigma;
        ok[NLSTATS_MC_LO] = sm.sigma_lo;
        ok[NLSTATS_MC_HI] = sm.sigma_hi;
        ok[NLSTATS_MC_PEAK] = sm.peak;
        ok[NLSTATS_MC_PRED] = pk;
        ok[NLSTATS_MC_PRED_DAV] = pd;
        ok[NLSTATS_MC_PEAK_LO] = sm.peak_lo;
        ok[NLSTATS_MC_PEAK_HI] = sm.peak_hi;
        double *f = ok + NLSTATS_MC_FRAC;
        for (size_t j = 0; j < MCSTATS_NFRAC; j++)
            f = put_ci(f, ps.frac[j]);
    }
    double *b = out + NLSTATS_MC_PER * nq;
    memset(b, 0, NLSTATS_MC_BASE * sizeof *b);
    if (st == RFBI_OK && res->base) {
        montecarlo_base_stat bs;
        st = montecarlo_result_base(res, work, &bs);
        if (st == RFBI_OK) {
            put_ci(b + NLSTATS_MC_SLIP, bs.slip);
            put_ci(b + NLSTATS_MC_EPISODES, bs.episodes);
            put_ci(b + NLSTATS_MC_OFFSET_RMS, bs.offset_rms);
            put_summary(b + NLSTATS_MC_OFFSET, &bs.offset);
            put_summary(b + NLSTATS_MC_RESIDUAL, &bs.residual);
        }
    }
    double *pl = b + NLSTATS_MC_BASE;
    pl[0] = res->plan.transient;
    pl[1] = res->plan.window;
    pl[2] = res->plan.period;
    free(work);
    return st;
}

/* The cached vector under key, or the one build() computes and stores. */
static int cached(qcache *qc, sbuf *key, int st, int (*build)(void *, double **, size_t *),
                  void *ctx, const double **v, size_t *n)
{
    const double *hit = key_lookup(qc, key, &st, n);
    if (hit) {
        *v = hit;
        return RFBI_OK;
    }
    double *out = NULL;
    size_t len = 0;
    if (st == RFBI_OK)
        st = build(ctx, &out, &len);
    if (st == RFBI_OK)
        st = qcache_put(qc, sbuf_text(key), out, len);
    if (st == RFBI_OK)
        *v = qcache_get(qc, sbuf_text(key), n);
    free(out);
    return st;
}

typedef struct {
    engine *e;
    const problem *p;
    const montecarlo_opts *o;
} mc_job;

static int build_mc(void *ctx, double **out, size_t *len)
{
    const mc_job *j = ctx;
    montecarlo_result res;
    int st = montecarlo_problem_run(j->e, j->p, j->o, NULL, NULL, &res);
    if (st == RFBI_OK) {
        *len = NLSTATS_MC_LEN(res.nq);
        if (!(*out = malloc(*len * sizeof **out)))
            st = RFBI_ENOMEM;
    }
    if (st == RFBI_OK)
        st = mc_vector(&res, *out);
    montecarlo_result_free(&res);
    return st;
}

int nlstats_mc(engine *e, const problem *p, const montecarlo_opts *o, qcache *qc,
               const double **v, size_t *nq)
{
    if (!e || !p || !o || !qc || !v || !nq)
        return RFBI_EINVAL;
    montecarlo_opts oo = *o;
    oo.npsd = 0; /* the PSD is nlstats_mc_psd's */
    oo.psd_window = 0.0;
    sbuf key;
    size_t n = 0;
    const int st0 = mc_key("mc", p, &oo, &key);
    mc_job job = {e, p, &oo};
    const int st = cached(qc, &key, st0, build_mc, &job, v, &n);
    *nq = NLSTATS_MC_NQ(n);
    sbuf_free(&key);
    return st;
}

static int build_pair(void *ctx, double **out, size_t *len)
{
    const mc_job *j = ctx;
    problem pf = *j->p;
    pf.model.base = MODEL_BASE_FIXED;
    montecarlo_result ri, rf;
    int st = montecarlo_problem_run(j->e, j->p, j->o, NULL, NULL, &ri);
    const int sf = montecarlo_problem_run(j->e, &pf, j->o, NULL, NULL, &rf);
    if (st == RFBI_OK)
        st = sf;
    const size_t n = j->o->samples;
    double *work = NULL;
    if (st == RFBI_OK && ri.plan.m != rf.plan.m)
        st = RFBI_EINVAL; /* not the same samples: cannot happen (montecarlo_plan_init) */
    if (st == RFBI_OK) {
        *len = NLSTATS_RED_PER * rf.nq;
        *out = malloc(*len * sizeof **out);
        work = malloc((3 * n + NLSTATS_RED_RESAMPLES) * sizeof *work);
        if (!*out || !work)
            st = RFBI_ENOMEM;
    }
    /* each fixed-base output paired with the isolated one of its name */
    char name[32];
    const double conf = j->o->confidence;
    const uint64_t seed = j->o->seed;
    static const struct {
        int slot, peaks;
        mcstats_by by;
        double p;
    } what[] = {{NLSTATS_RED_SIGMA, 0, MCSTATS_BY_RMS, 0.0},
                {NLSTATS_RED_PEAK, 1, MCSTATS_BY_MEAN, 0.0},
                {NLSTATS_RED_P84, 1, MCSTATS_BY_FRACTILE, 0.84}};
    for (size_t k = 0; st == RFBI_OK && k < rf.nq; k++) {
        size_t ki = 0;
        model_output_label(pf.model.n_stories, MODEL_BASE_FIXED, k, name, sizeof name, NULL);
        st = model_output_index(pf.model.n_stories, MODEL_BASE_ISOLATED, name, &ki);
        for (size_t w = 0; st == RFBI_OK && w < sizeof what / sizeof what[0]; w++) {
            const double *xa = (what[w].peaks ? ri.peak : ri.ms) + ki;
            const double *xb = (what[w].peaks ? rf.peak : rf.ms) + k;
            mcstats_ci c = {NAN, NAN, NAN};
            st = mcstats_reduction(n, xa, ri.nq, xb, rf.nq, what[w].by, what[w].p, conf, seed,
                                   NLSTATS_RED_RESAMPLES, work, &c);
            put_ci(*out + NLSTATS_RED_PER * k + what[w].slot, c);
        }
    }
    free(work);
    montecarlo_result_free(&ri);
    montecarlo_result_free(&rf);
    return st;
}

int nlstats_mc_pair(engine *e, const problem *p, const montecarlo_opts *o, qcache *qc,
                    const double **v, size_t *nq)
{
    if (!e || !p || !o || !qc || !v || !nq || p->model.base != MODEL_BASE_ISOLATED)
        return RFBI_EINVAL;
    montecarlo_opts oo = *o;
    oo.npsd = 0;
    oo.psd_window = 0.0;
    sbuf key;
    size_t n = 0;
    const int st0 = mc_key("mcpair", p, &oo, &key);
    mc_job job = {e, p, &oo};
    const int st = cached(qc, &key, st0, build_pair, &job, v, &n);
    *nq = n / NLSTATS_RED_PER;
    sbuf_free(&key);
    return st;
}

static int build_psd(void *ctx, double **out, size_t *len)
{
    const mc_job *j = ctx;
    const montecarlo_opts *o = j->o;
    montecarlo_result res;
    int st = montecarlo_problem_run(j->e, j->p, o, NULL, NULL, &res);
    const size_t B = res.psd_bins, n = o->samples, np = o->npsd;
    double *row = NULL;
    if (st == RFBI_OK) {
        *len = 3 + 2 * np * B;
        *out = calloc(*len, sizeof **out);
        row = malloc((res.nq + 1) * sizeof *row);
        if (!*out || !row)
            st = RFBI_ENOMEM;
    }
    engine_result rp;
    if (st == RFBI_OK)
        st = engine_psd_prepare(j->e, j->p, &rp);
    if (st == RFBI_OK) {
        double *v = *out;
        const size_t L = res.plan.psd_L;
        v[0] = res.psd_df;
        v[1] = (double)B;
        v[2] = (double)((res.plan.n_window - L) / (L / 2) + 1);
        /* the ensemble mean of the samples' periodograms, in sample order */
        for (size_t i = 0; i < n; i++)
            for (size_t q = 0; q < np; q++)
                for (size_t b = 0; b < B; b++)
                    v[3 + 2 * q * B + b] += res.psd[(i * np + q) * B + b];
        for (size_t q = 0; q < np; q++)
            for (size_t b = 0; b < B; b++)
                v[3 + 2 * q * B + b] /= (double)n;
        for (size_t b = 0; b < B && st == RFBI_OK; b++) {
            st = engine_psd_row(j->e, (double)b * res.psd_df, row);
            for (size_t q = 0; q < np && st == RFBI_OK; q++)
                v[3 + (2 * q + 1) * B + b] = row[1 + o->psd_q[q]];
        }
    }
    free(row);
    montecarlo_result_free(&res);
    return st;
}

int nlstats_mc_psd(engine *e, const problem *p, const montecarlo_opts *o, qcache *qc,
                   const double **v, size_t *nbins)
{
    if (!e || !p || !o || !qc || !v || !nbins || !o->npsd)
        return RFBI_EINVAL;
    sbuf key;
    size_t n = 0;
    const int st0 = mc_key("mcpsd", p, o, &key);
    mc_job job = {e, p, o};
    const int st = cached(qc, &key, st0, build_psd, &job, v, &n);
    *nbins = st == RFBI_OK ? (size_t)(*v)[1] : 0;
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
    timehist_summary sum = {.peak = pk};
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
