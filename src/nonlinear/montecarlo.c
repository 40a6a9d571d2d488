/*
 * montecarlo.c — the ensemble of nonlinear stick-slip histories under
 * sampled stationary ground motion, its statistics, and the peak factor;
 * see montecarlo.h.
 */
#include "nonlinear/montecarlo.h"
#include "core/pool.h"
#include "core/dist.h"
#include "core/errors.h"
#include "nonlinear/sample.h"
#include "nonlinear/timehist.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define POINTS_MAX ((size_t)1 << 26)

void montecarlo_opts_default(montecarlo_opts *o)
{
    o->samples = 200;
    o->seed = 1;
    o->duration = 20.0;
    o->transient = -1.0;
    o->dt = 0.01;
    o->substeps = 1;
    o->method = TIMEHIST_EXACT;
    o->omega_h = TIMEHIST_OMEGA_H;
    o->decay = 1e-6;
    o->confidence = 0.95;
    o->threads = 0;
}

static int opts_check(const montecarlo_opts *o)
{
    if (!o || o->samples < MONTECARLO_SAMPLES_MIN || !(o->duration > 0.0) ||
        !isfinite(o->duration) || !isfinite(o->transient) || !(o->dt > 0.0) ||
        !isfinite(o->dt) || o->substeps < 1 || !(o->omega_h > 0.0) || !(o->omega_h <= 1.0) ||
        (o->method != TIMEHIST_EXACT && o->method != TIMEHIST_RK4) ||
        !(o->decay > 0.0) || !(o->decay < 1.0) || !(o->confidence > 0.0) ||
        !(o->confidence < 1.0))
        return RFBI_EINVAL;
    return RFBI_OK;
}

/* The slowest decay rate min -Re(lambda) of the ns x ns state matrix A
   (LAPACKE_dgeev on a copy). */
static int slowest_decay(size_t ns, const double *A, double *rho)
{
    double *a = malloc(ns * ns * sizeof *a), *wr = malloc(ns * sizeof *wr),
           *wi = malloc(ns * sizeof *wi);
    int st = RFBI_OK;
    if (!a || !wr || !wi) {
        st = RFBI_ENOMEM;
    } else {
        memcpy(a, A, ns * ns * sizeof *a);
        const lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)ns, a,
                                              (lapack_int)ns, wr, wi, NULL, 1, NULL, 1);
        if (info != 0) {
            st = RFBI_ELAPACK;
        } else {
            double r = INFINITY;
            for (size_t i = 0; i < ns; i++)
                if (-wr[i] < r)
                    r = -wr[i];
            *rho = r;
        }
    }
    free(a);
    free(wr);
    free(wi);
    return st;
}

/* The time-history options of a run of o, peaks from point `from`. */
static void plan_timehist_opts(const montecarlo_opts *o, size_t from, timehist_opts *to)
{
    timehist_opts_default(to);
    to->method = o->method;
    to->substeps = o->substeps;
    to->omega_h = o->omega_h;
    to->from = from;
}

int montecarlo_plan_init(const model *mdl, const model *stuck, const montecarlo_opts *o,
                         montecarlo_plan *out)
{
    if (!mdl || !out || opts_check(o) != RFBI_OK || !mdl->have_matrices ||
        (stuck && !stuck->have_matrices))
        return RFBI_EINVAL;
    const double wmax = timehist_model_omega_max(mdl);
    double rho;
    int st = slowest_decay(mdl->ns, mdl->A, &rho);
    if (st == RFBI_OK && stuck) {
        double r2;
        st = slowest_decay(stuck->ns, stuck->A, &r2);
        rho = fmin(rho, r2);
    }
    if (st != RFBI_OK)
        return st;
    /* an eigenvalue within rounding of the imaginary axis is undamped */
    if (!(rho > 64.0 * DBL_EPSILON * wmax))
        return RFBI_EUNSTABLE;
    const double lnd = log(1.0 / o->decay);
    montecarlo_plan p;
    p.omega_max = wmax;
    p.rho = rho;
    timehist_opts to;
    plan_timehist_opts(o, 0, &to);
    if (timehist_model_substeps(mdl, 0.0, o->dt, &to, &p.substeps) != RFBI_OK)
        return RFBI_EINVAL;
    p.h = o->dt / (double)p.substeps;
    const double tr = o->transient < 0.0 ? lnd / (2.0 * rho) : o->transient;
    /* whole steps; a transient or window that is a whole number of dt to
       rounding stays that number */
    const double ntr = ceil(tr / o->dt - 64.0 * DBL_EPSILON * (tr / o->dt));
    const double nwin = floor(o->duration / o->dt + 0.5);
    if (!(ntr + nwin + 1.0 < (double)POINTS_MAX) || nwin < 2.0)
        return RFBI_EINVAL;
    p.n_transient = (size_t)ntr;
    p.n_window = (size_t)nwin;
    p.transient = (double)p.n_transient * o->dt;
    p.window = (double)p.n_window * o->dt;
    const double pmin = fmax((double)(p.n_transient + p.n_window) * o->dt, lnd / rho);
    size_t m = 16;
    while ((double)m * o->dt < pmin && m < POINTS_MAX)
        m *= 2;
    if ((double)m * o->dt < pmin)
        return RFBI_EINVAL;
    p.m = m;
    p.period = (double)m * o->dt;
    *out = p;
    return RFBI_OK;
}

/* ---- the run ------------------------------------------------------------ */

size_t montecarlo_threads(const montecarlo_opts *o)
{
    return pool_threads(o->threads, o->samples);
}

typedef struct run_shared run_shared;

typedef struct {
    run_shared *sh;
    sample_workspace *sw;
    timehist_runner *tr;
    double *ag;               /* [m] */
    double *ms;               /* [nq] the row being summed, this thread's (a row of the
                                 shared array would share cache lines with the next) */
} run_worker;

struct run_shared {
    const model *mdl;
    const montecarlo_opts *o;
    const montecarlo_plan *plan;
    montecarlo_progress progress;
    void *ctx;
    double *ms, *peak;
    size_t first;             /* this process's first sample (dist.h) */
};

/* A row of the window: its squares summed. */
static int ms_row(void *ctx, size_t i, double t, double ag, const double *x, int stuck, double F)
{
    (void)i;
    (void)t;
    (void)ag;
    (void)stuck;
    (void)F;
    const run_worker *w = ctx;
    const size_t nq = w->sh->mdl->nq;
    for (size_t k = 0; k < nq; k++)
        w->ms[k] += x[k] * x[k];
    return RFBI_OK;
}

/* Sample i into row i of ms and peak. */
static int run_sample(run_worker *w, size_t i)
{
    const run_shared *sh = w->sh;
    const montecarlo_plan *p = sh->plan;
    const size_t nq = sh->mdl->nq;
    memset(w->ms, 0, nq * sizeof *w->ms);
    timehist_summary sum = {sh->peak + i * nq, NULL, 0.0, 0, 0.0, 0};
    int st = sample_draw(w->sw, sh->o->seed, (uint64_t)i, w->ag);
    if (st == RFBI_OK)
        st = timehist_runner_run(w->tr, w->ag, p->n_transient + p->n_window, ms_row, w, &sum);
    if (st != RFBI_OK)
        return st;
    double *row = sh->ms + i * nq;
    for (size_t k = 0; k < nq; k++)
        row[k] = w->ms[k] / (double)p->n_window;
    return RFBI_OK;
}

/* The pool's task: sample i with this thread's workspace. */
static int run_task(void *ctx, void *ws, size_t i)
{
    const run_shared *sh = ctx;
    return run_sample(ws, sh->first + i);
}

static void run_progress(void *ctx, size_t done, size_t total)
{
    const run_shared *sh = ctx;
    if (sh->progress)
        sh->progress(done, total, sh->ctx);
}

static void worker_release(run_worker *w)
{
    sample_workspace_free(w->sw);
    timehist_runner_free(w->tr);
    free(w->ag);
    free(w->ms);
}

int montecarlo_run(const model *mdl, double fmax, const spectrum_params *sp,
                   const montecarlo_opts *o, const montecarlo_plan *plan,
                   montecarlo_progress progress, void *ctx, double *ms, double *peak,
                   size_t *bad)
{
    if (!mdl || !sp || !plan || !ms || !peak || opts_check(o) != RFBI_OK || !(fmax >= 0.0) ||
        (fmax > 0.0 && mdl->base != MODEL_BASE_ISOLATED) || plan->substeps < 1 ||
        plan->n_transient + plan->n_window > plan->m)
        return RFBI_EINVAL;
    size_t first, count; /* this process's block of the samples (all when alone) */
    dist_block(o->samples, &first, &count);
    const size_t nt = pool_threads(o->threads, count);
    run_shared sh = {mdl, o, plan, progress, ctx, ms, peak, first};
    timehist_opts to;
    plan_timehist_opts(o, plan->n_transient, &to);
    run_worker *wk = calloc(nt, sizeof *wk);
    void **ws = calloc(nt, sizeof *ws);
    int st = wk && ws ? RFBI_OK : RFBI_ENOMEM;
    /* every workspace (and FFT plan) from this thread, before any starts */
    for (size_t t = 0; t < nt && st == RFBI_OK; t++) {
        run_worker *w = &wk[t];
        w->sh = &sh;
        ws[t] = w;
        st = sample_workspace_alloc(sp, plan->m, o->dt, &w->sw);
        if (st == RFBI_OK)
            st = timehist_runner_alloc(mdl, fmax, o->dt, &to, &w->tr);
        if (st == RFBI_OK && timehist_runner_substeps(w->tr) != plan->substeps)
            st = RFBI_EINVAL; /* a plan for other options */
        if (st == RFBI_OK && (!(w->ag = malloc(plan->m * sizeof *w->ag)) ||
                              !(w->ms = malloc(mdl->nq * sizeof *w->ms))))
            st = RFBI_ENOMEM;
    }
    size_t badl = 0;
    if (st == RFBI_OK) {
        const pool_job job = {nt, count, run_task, &sh, ws, run_progress};
        st = pool_run(&job, &badl);
    }
    for (size_t t = 0; wk && t < nt; t++)
        worker_release(&wk[t]);
    free(wk);
    free(ws);
    /* every process's samples into every process's rows */
    st = dist_outcome(st, first + badl, bad);
    if (st == RFBI_OK)
        st = dist_gather(ms, mdl->nq * sizeof *ms, o->samples);
    if (st == RFBI_OK)
        st = dist_gather(peak, mdl->nq * sizeof *peak, o->samples);
    return st;
}

/* ---- statistics --------------------------------------------------------- */

int montecarlo_t_quantile(double confidence, double dof, double *out)
{
    if (!out || !(confidence > 0.0) || !(confidence < 1.0) || !(dof >= 1.0))
        return RFBI_EINVAL;
    /* the normal quantile: Newton on Phi(z) = erfc(-z / sqrt 2) / 2 from 0
       converges monotonically (Phi is concave on z >= 0) */
    const double p = 0.5 * (1.0 + confidence);
    double z = 0.0;
    for (int it = 0; it < 200; it++) {
        const double g = 0.5 * erfc(-z / M_SQRT2) - p;
        const double dz = g / (exp(-0.5 * z * z) / sqrt(2.0 * M_PI));
        z -= dz;
        if (fabs(dz) <= 4.0 * DBL_EPSILON * fmax(1.0, fabs(z)))
            break;
    }
    const double x = z, x2 = x * x, v = dof;
    const double g1 = (x2 + 1.0) * x / 4.0;
    const double g2 = ((5.0 * x2 + 16.0) * x2 + 3.0) * x / 96.0;
    const double g3 = (((3.0 * x2 + 19.0) * x2 + 17.0) * x2 - 15.0) * x / 384.0;
    const double g4 =
        ((((79.0 * x2 + 776.0) * x2 + 1482.0) * x2 - 1920.0) * x2 - 945.0) * x / 92160.0;
    *out = x + (g1 + (g2 + (g3 + g4 / v) / v) / v) / v;
    return RFBI_OK;
}

/* mean, and half-width of the interval of the mean, of column k */
static void column_interval(size_t n, size_t nq, size_t k, const double *a, double tq,
                            double *mean, double *half, double *sd)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += a[i * nq + k];
    const double mu = s / (double)n;
    double ss = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double d = a[i * nq + k] - mu;
        ss += d * d;
    }
    *mean = mu;
    *sd = sqrt(ss / (double)(n - 1));
    *half = tq * *sd / sqrt((double)n);
}

int montecarlo_summarize(size_t n, size_t nq, size_t k, const double *ms, const double *peak,
                         double confidence, montecarlo_stat *out)
{
    double tq;
    if (!ms || !peak || !out || n < 2 || k >= nq ||
        montecarlo_t_quantile(confidence, (double)(n - 1), &tq) != RFBI_OK)
        return RFBI_EINVAL;
    double mean, half, sd;
    column_interval(n, nq, k, ms, tq, &mean, &half, &sd);
    out->sigma = sqrt(mean);
    out->sigma_lo = sqrt(fmax(mean - half, 0.0));
    out->sigma_hi = sqrt(mean + half);
    out->cv = mean > 0.0 ? sd / mean : 0.0;
    column_interval(n, nq, k, peak, tq, &mean, &half, &sd);
    out->peak = mean;
    out->peak_lo = fmax(mean - half, 0.0);
    out->peak_hi = mean + half;
    return RFBI_OK;
}

int montecarlo_moments(engine *e, size_t nq, size_t m, double dt, double *row, double *lambda)
{
    if (!e || !row || !lambda || !(dt > 0.0) || m < 4)
        return RFBI_EINVAL;
    const double P = (double)m * dt;
    memset(lambda, 0, 3 * nq * sizeof *lambda);
    for (size_t j = 1; j < m / 2; j++) {
        const double f = (double)j / P, w = 2.0 * M_PI * f;
        const int st = engine_psd_row(e, f, row);
        if (st != RFBI_OK)
            return st;
        for (size_t k = 0; k < nq; k++) {
            const double s = row[1 + k] / P;
            lambda[3 * k] += s;
            lambda[3 * k + 1] += w * s;
            lambda[3 * k + 2] += w * w * s;
        }
    }
    return RFBI_OK;
}

int montecarlo_peak_factor(double l0, double l1, double l2, double T, int bandwidth,
                           double *out)
{
    if (!out || !(l0 > 0.0) || !(l1 > 0.0) || !(l2 > 0.0) || !(T > 0.0))
        return RFBI_EINVAL;
    double nu = sqrt(l2 / l0) / M_PI;
    if (bandwidth) {
        /* 1 - l1^2 / (l0 l2) >= 0 by Cauchy-Schwarz; rounding may cross 0 */
        const double delta = sqrt(fmax(0.0, 1.0 - l1 * l1 / (l0 * l2)));
        if (delta < 0.69)
            nu *= 1.63 * pow(delta, 0.45) - 0.38;
    }
    if (!(nu * T >= 2.0) || !isfinite(nu * T))
        return RFBI_EINVAL;
    const double r = sqrt(2.0 * log(nu * T));
    *out = r + 0.5772156649015329 / r; /* Euler's gamma */
    return RFBI_OK;
}

/* ---- one configuration -------------------------------------------------- */

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void montecarlo_result_free(montecarlo_result *r)
{
    if (!r)
        return;
    free(r->ms);
    free(r->peak);
    free(r->lambda);
    free(r->el_sigma);
    r->ms = r->peak = r->lambda = r->el_sigma = NULL;
}

int montecarlo_problem_run(engine *e, const problem *c, const montecarlo_opts *opts,
                           montecarlo_progress progress, void *ctx, montecarlo_result *out)
{
    if (!out)
        return RFBI_EINVAL;
    memset(out, 0, sizeof *out);
    out->bad = SIZE_MAX;
    const int iso = c && c->model.base == MODEL_BASE_ISOLATED;
    if (!e || !c || !opts || (iso && !c->have_mu))
        return RFBI_EINVAL;
    montecarlo_opts *o = &out->opts;
    *o = *opts;
    o->threads = montecarlo_threads(o); /* as run */
    /* the nonlinear model (the friction replaces c_e) and the stuck building */
    model *mdl = NULL, *stuck = NULL;
    double *row = NULL, fmax;
    int st = timehist_model_alloc(&c->model, c->have_mu, c->mu, &mdl, &fmax);
    if (st == RFBI_OK && fmax > 0.0) {
        model_params pf = c->model;
        pf.base = MODEL_BASE_FIXED;
        pf.xi_e = 0.0;
        st = model_alloc(pf.n_stories, MODEL_BASE_FIXED, &stuck);
        if (st == RFBI_OK)
            st = model_build(stuck, &pf);
    }
    if (st == RFBI_OK)
        st = montecarlo_plan_init(mdl, stuck, o, &out->plan);
    if (st == RFBI_OK) {
        const size_t nq = out->nq = mdl->nq;
        out->ms = malloc(o->samples * nq * sizeof *out->ms);
        out->peak = malloc(o->samples * nq * sizeof *out->peak);
        out->lambda = malloc(3 * nq * sizeof *out->lambda);
        out->el_sigma = malloc(nq * sizeof *out->el_sigma);
        row = malloc((nq + 1) * sizeof *row);
        if (!out->ms || !out->peak || !out->lambda || !out->el_sigma || !row)
            st = RFBI_ENOMEM;
    }
    /* the linearized side: sigma, and the moments of the sampled spectrum */
    const double t0 = wall_now();
    if (st == RFBI_OK)
        st = engine_sigma(e, c, &out->el, out->el_sigma);
    out->seconds_el = wall_now() - t0;
    engine_result rp;
    if (st == RFBI_OK)
        st = engine_psd_prepare(e, c, &rp);
    if (st == RFBI_OK)
        st = montecarlo_moments(e, out->nq, out->plan.m, o->dt, row, out->lambda);
    const double t1 = wall_now();
    if (st == RFBI_OK)
        st = montecarlo_run(mdl, fmax, &c->spectrum, o, &out->plan, progress, ctx, out->ms,
                            out->peak, &out->bad);
    const montecarlo_plan *pl = &out->plan;
    out->steps = (double)o->samples * (double)(pl->n_transient + pl->n_window - 1) *
                 (double)pl->substeps;
    out->seconds_mc = wall_now() - t1;
    free(row);
    model_free(mdl);
    model_free(stuck);
    return st;
}

int montecarlo_result_stat(const montecarlo_result *r, size_t k, int bandwidth,
                           montecarlo_stat *s, double *peak_el)
{
    if (!r || !s || !peak_el || k >= r->nq ||
        montecarlo_summarize(r->opts.samples, r->nq, k, r->ms, r->peak, r->opts.confidence, s) !=
            RFBI_OK)
        return RFBI_EINVAL;
    const double *l = r->lambda + 3 * k;
    *peak_el = 0.0;
    if (l[0] > 0.0) {
        double pf;
        if (montecarlo_peak_factor(l[0], l[1], l[2], r->plan.window, bandwidth, &pf) != RFBI_OK)
            return RFBI_EINVAL;
        *peak_el = pf * r->el_sigma[k];
    }
    return RFBI_OK;
}
