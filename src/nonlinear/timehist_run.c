/*
 * timehist_run.c — the model-level runs of timehist.h: a built model under
 * a record or a sample, through the exact stepper (stickslip.h) or RK4
 * (timehist.c), with its rows and its continuous peaks.
 */
#include "nonlinear/timehist.h"
#include "core/errors.h"
#include "core/linalg.h"
#include "core/poly.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { SERIES_MAX = 41 }; /* stickslip.c's K_MAX + 1 */

/* The peaks' log (step_peaks, peaks_flush): the Monte Carlo's window of
   2000 steps logs about 700 segments and 3200 candidates, so it flushes
   once or twice; 120 KB of states for N = 5, 128 KB of candidates. */
enum { TIMEHIST_LOG_SEGS = 640, TIMEHIST_LOG_CANDS = 4096 };

/* a candidate for the inside search: output k on logged segment seg, its
   values at the segment's ends */
typedef struct {
    size_t seg, k;
    double y0, y1;
} timehist_cand;

struct timehist_runner {
    const model *mdl;
    timehist_opts o;
    size_t n, ns, nq, sub;
    double dt, h, fmax, cflag, hflag;
    stickslip *ss;                 /* exact */
    timehist_workspace *tw;        /* RK4 */
    timehist_system sys;
    double *la[2], *lf[2];         /* outputs o = L x + la a + d lf, per phase (L_k is
                                      row 0 of output k's rows R) */
    double *Aq[2];                 /* [n x ns]: q'' = Aq x + bq a + d fq */
    double *bq[2], *fq[2];         /* [n] */
    double *R[2], *Rb[2], *Rf[2];  /* each output's rows L and L A (stickslip_rows,
                                      for its slope): [nq x 2 x ns], and its Rb, Rf to
                                      order K: [nq x (K + 1)] */
    double *RT[2];                 /* [nq x (K + 1) x ns] each output's rows to order K
                                      as columns (stickslip_rows_cols), for its series */
    size_t K;
    double *o0, *o1, *orow, *x, *qdd, *P, *tP, *lrow;
    double *gate;                  /* [nq] cflag P as of an output's last update (a refine
                                      may raise P since), or 0 where the last step's end
                                      came to cflag P or past it: an end below has no work */
    size_t *work;                  /* [nq] step_peaks' list of the outputs with work */
    stickslip_segment *seglog;     /* [TIMEHIST_LOG_SEGS] the candidates' segments, their
                                      ends' states copied into ... */
    double *xlog;                  /* [TIMEHIST_LOG_SEGS x 2 ns] ... this */
    timehist_cand *cand;           /* [TIMEHIST_LOG_CANDS] the candidates (peaks_flush) */
    size_t nlog, ncand;
    double pk[SERIES_MAX], dp[SERIES_MAX];
};

void timehist_opts_default(timehist_opts *o)
{
    *o = (timehist_opts){TIMEHIST_EXACT, 1, TIMEHIST_OMEGA_H, 0.0, 0, 0};
}

static int opts_ok(const timehist_opts *o)
{
    return o && o->substeps >= 1 && (o->method == TIMEHIST_EXACT || o->method == TIMEHIST_RK4) &&
           o->omega_h > 0.0 && o->output_dt >= 0.0 && isfinite(o->output_dt) &&
           (o->output_dt == 0.0 || o->method == TIMEHIST_EXACT) &&
           (o->until == 0 || o->until > o->from);
}

int timehist_model_substeps(const model *mdl, double fmax, double dt, const timehist_opts *o,
                            size_t *out)
{
    if (!mdl || !out || !(dt > 0.0) || !opts_ok(o) || !(fmax >= 0.0) || !mdl->have_matrices)
        return RFBI_EINVAL;
    double wmax = timehist_model_omega_max(mdl), bound = o->omega_h;
    if (o->method == TIMEHIST_EXACT) {
        const timehist_system s = {mdl->n, mdl->Ms, mdl->Cs, mdl->Ks, mdl->r, fmax};
        int st = stickslip_omega_max(&s, &wmax);
        if (st != RFBI_OK)
            return st;
        /* the stepper checks omega_max h <= the bound to rounding: keep clear */
        bound = STICKSLIP_OMEGA_H * (1.0 - 16.0 * DBL_EPSILON);
    }
    const double need = ceil(wmax * dt / bound);
    if (!(need < 1e6))
        return RFBI_EINVAL;
    *out = need > (double)o->substeps ? (size_t)need : o->substeps;
    return RFBI_OK;
}

void timehist_runner_free(timehist_runner *r)
{
    if (!r)
        return;
    stickslip_free(r->ss);
    timehist_workspace_free(r->tw);
    for (int p = 0; p < 2; p++) {
        free(r->la[p]);
        free(r->lf[p]);
        free(r->Aq[p]);
        free(r->bq[p]);
        free(r->fq[p]);
        free(r->R[p]);
        free(r->Rb[p]);
        free(r->Rf[p]);
        free(r->RT[p]);
    }
    free(r->lrow);
    free(r->seglog);
    free(r->xlog);
    free(r->cand);
    free(r->o0);
    free(r->o1);
    free(r->orow);
    free(r->x);
    free(r->qdd);
    free(r->P);
    free(r->tP);
    free(r->gate);
    free(r->work);
    free(r);
}

/* The output maps of the phases: model_state_outputs is linear in
   (q, q', q'', yg''), and q'' is the phase's A x + b a + d f.  L (nq x ns)
   lives here only, to give each output's rows.  Errors: RFBI_ENOMEM. */
static int output_maps(timehist_runner *r)
{
    const size_t n = r->n, ns = r->ns, nq = r->nq;
    const size_t K = r->K;
    double *z = r->x, *qdd = r->qdd, *L = malloc(nq * ns * sizeof *L),
           *Rk = malloc((K + 1) * ns * sizeof *Rk);
    if (!L || !Rk) {
        free(L);
        free(Rk);
        return RFBI_ENOMEM;
    }
    for (int p = 0; p < 2; p++) {
        const stickslip_phase ph = stickslip_phase_of(r->ss, p);
        for (size_t j = 0; j < ns; j++) {
            memset(z, 0, ns * sizeof *z);
            z[j] = 1.0;
            for (size_t i = 0; i < n; i++)
                qdd[i] = ph.A[n + i + j * ns];
            model_state_outputs(r->mdl, z, z + n, qdd, 0.0, L + j * nq);
        }
        memset(z, 0, ns * sizeof *z);
        for (size_t i = 0; i < n; i++)
            qdd[i] = ph.b[n + i];
        model_state_outputs(r->mdl, z, z + n, qdd, 1.0, r->la[p]);
        for (size_t i = 0; i < n; i++)
            qdd[i] = ph.f[n + i];
        model_state_outputs(r->mdl, z, z + n, qdd, 0.0, r->lf[p]);
        for (size_t i = 0; i < n; i++) {
            for (size_t j = 0; j < ns; j++)
                r->Aq[p][i + j * n] = ph.A[n + i + j * ns];
            r->bq[p][i] = ph.b[n + i];
            r->fq[p][i] = ph.f[n + i];
        }
        /* each output's rows */
        for (size_t k = 0; k < nq; k++) {
            for (size_t j = 0; j < ns; j++)
                r->lrow[j] = L[k + j * nq];
            stickslip_rows(r->ss, p, r->lrow, K, Rk, r->Rb[p] + k * (K + 1),
                           r->Rf[p] + k * (K + 1));
            memcpy(r->R[p] + k * 2 * ns, Rk, 2 * ns * sizeof *Rk);
            stickslip_rows_cols(r->ss, Rk, r->RT[p] + k * (K + 1) * ns);
        }
    }
    free(L);
    free(Rk);
    return RFBI_OK;
}

int timehist_runner_alloc(const model *mdl, double fmax, double dt, const timehist_opts *o,
                          timehist_runner **out)
{
    if (!out)
        return RFBI_EINVAL;
    *out = NULL;
    if (!mdl || !mdl->have_matrices || !(fmax >= 0.0) ||
        (fmax > 0.0 && mdl->base != MODEL_BASE_ISOLATED) || !(dt > 0.0) || !opts_ok(o))
        return RFBI_EINVAL;
    timehist_runner *r = calloc(1, sizeof *r);
    if (!r)
        return RFBI_ENOMEM;
    r->mdl = mdl;
    r->o = *o;
    r->n = mdl->n;
    r->ns = 2 * mdl->n;
    r->nq = mdl->nq;
    r->dt = dt;
    r->fmax = fmax;
    r->sys = (timehist_system){mdl->n, mdl->Ms, mdl->Cs, mdl->Ks, mdl->r, fmax};
    int st = timehist_model_substeps(mdl, fmax, dt, o, &r->sub);
    if (st == RFBI_OK) {
        r->h = dt / (double)r->sub;
        const size_t nq = r->nq, ns = r->ns;
        int ok = (r->o0 = malloc(nq * sizeof(double))) && (r->o1 = malloc(nq * sizeof(double))) &&
                 (r->orow = malloc(nq * sizeof(double))) &&
                 (r->x = malloc(ns * sizeof(double))) &&
                 (r->qdd = malloc(r->n * sizeof(double))) &&
                 (r->P = malloc(nq * sizeof(double))) && (r->tP = malloc(nq * sizeof(double)));
        st = ok ? RFBI_OK : RFBI_ENOMEM;
    }
    if (st == RFBI_OK && o->method == TIMEHIST_EXACT) {
        st = stickslip_alloc(&r->sys, r->h, &r->ss);
        if (st == RFBI_OK) {
            const size_t n = r->n, ns = r->ns, nq = r->nq;
            r->K = stickslip_order(r->ss);
            /* (the peaks' screen and log: the exact route's only) */
            int ok = r->K + 1 <= SERIES_MAX && (r->lrow = malloc(ns * sizeof(double))) &&
                     (r->gate = malloc(nq * sizeof(double))) &&
                     (r->work = malloc(nq * sizeof(size_t))) &&
                     (r->seglog = malloc(TIMEHIST_LOG_SEGS * sizeof(stickslip_segment))) &&
                     (r->xlog = malloc(TIMEHIST_LOG_SEGS * 2 * ns * sizeof(double))) &&
                     (r->cand = malloc(TIMEHIST_LOG_CANDS * sizeof(timehist_cand)));
            for (int p = 0; p < 2 && ok; p++)
                ok = (r->Aq[p] = malloc(n * ns * sizeof(double))) &&
                     (r->bq[p] = malloc(n * sizeof(double))) &&
                     (r->fq[p] = malloc(n * sizeof(double))) &&
                     (r->R[p] = malloc(nq * 2 * ns * sizeof(double))) &&
                     (r->Rb[p] = malloc(nq * (r->K + 1) * sizeof(double))) &&
                     (r->Rf[p] = malloc(nq * (r->K + 1) * sizeof(double))) &&
                     (r->RT[p] = malloc(nq * (r->K + 1) * ns * sizeof(double))) &&
                     (r->la[p] = malloc(nq * sizeof(double))) &&
                     (r->lf[p] = malloc(nq * sizeof(double)));
            st = ok ? output_maps(r) : RFBI_ENOMEM;
        }
        if (st == RFBI_OK) {
            const double wh = stickslip_omega(r->ss) * r->h;
            r->cflag = 1.0 - 0.25 * wh * wh;
            /* the cubic Hermite interpolant of a step's ends is within
               (omega h)^4 / 384 of a sinusoid at omega (its error term,
               h^4 max |y''''| / 384): a margin of four times that */
            r->hflag = 1.0 - 4.0 * wh * wh * wh * wh / 384.0;
        }
    } else if (st == RFBI_OK) {
        st = timehist_workspace_alloc(mdl->n, &r->tw);
    }
    if (st != RFBI_OK) {
        timehist_runner_free(r);
        return st;
    }
    *out = r;
    return RFBI_OK;
}

size_t timehist_runner_substeps(const timehist_runner *r) { return r->sub; }

/* The outputs of state x in phase p (direction d) at ground a into o: q''
   from the phase's rows, then model_state_outputs. */
static void outputs(const timehist_runner *r, int p, int d, const double *x, double a, double *o)
{
    const size_t n = r->n, ns = r->ns;
    const double *bq = r->bq[p], *fq = r->fq[p];
    double *qdd = r->qdd;
    for (size_t i = 0; i < n; i++)
        qdd[i] = bq[i] * a + (double)d * fq[i];
    linalg_gemv_from(n, ns, r->Aq[p], x, qdd, qdd);
    model_state_outputs(r->mdl, x, x + n, qdd, a, o);
}

static void peak_at(timehist_runner *r, size_t k, double v, double t)
{
    if (fabs(v) > r->P[k]) {
        r->P[k] = fabs(v);
        r->tP[k] = t;
    }
}

/* The slope of output k at the state x of segment g (phase rows R_1). */
static double slope(const timehist_runner *r, const stickslip_segment *g, size_t k,
                    const double *x, double a)
{
    const int p = g->phase == STICKSLIP_STICK;
    return stickslip_fslope(r->ss, r->R[p] + k * 2 * r->ns, r->Rb[p] + k * (r->K + 1),
                            r->Rf[p] + k * (r->K + 1),
                            r->la[p][k], g->dir, x, a, g->s);
}

/* The extremum of output k inside segment g, where its slope goes from d0
   to d1 of the other sign: on the output's own series (stickslip_fseries
   from its rows), y(tau) = L_k x(tau) + la a(tau) + d lf. */
static int refine(timehist_runner *r, const stickslip_segment *g, size_t k, double d0, double d1)
{
    const int p = g->phase == STICKSLIP_STICK;
    const size_t K = r->K;
    stickslip_fseries_cols(r->ss, g, r->RT[p] + k * (K + 1) * r->ns, r->Rb[p] + k * (K + 1),
                           r->Rf[p] + k * (K + 1), r->la[p][k], r->lf[p][k], r->pk);
    for (size_t j = 0; j < K; j++)
        r->dp[j] = (double)(j + 1) * r->pk[j + 1];
    double tau;
    int st = poly_root(r->dp, K - 1, 0.0, g->len, d0, d1, 64.0 * DBL_EPSILON * g->len, &tau);
    if (st == RFBI_OK)
        peak_at(r, k, poly_eval(r->pk, K, tau), g->t0 + tau);
    return st;
}

/* The inside search of the logged candidates (step_peaks), in the order
   they came: an output whose end still comes within cflag of its peak as
   it is now (P only grows, so most no longer do), and whose slope changes
   sign across the segment, is searched where the cubic Hermite of its ends
   might reach hflag P (timehist.h).  Empties the log.  Errors: those of
   poly_root. */
static int peaks_flush(timehist_runner *r)
{
    const double cf = r->cflag, hf = r->hflag;
    int st = RFBI_OK;
    for (size_t c = 0; c < r->ncand && st == RFBI_OK; c++) {
        const timehist_cand *e = &r->cand[c];
        const size_t k = e->k;
        const double P = r->P[k];
        if (!((fabs(e->y0) >= cf * P) | (fabs(e->y1) >= cf * P)))
            continue;
        const stickslip_segment *g = &r->seglog[e->seg];
        const double d0 = slope(r, g, k, g->x0, g->a0);
        const double d1 = slope(r, g, k, g->x1, g->a0 + g->s * g->len);
        double th;
        if (((d0 > 0.0 && d1 < 0.0) || (d0 < 0.0 && d1 > 0.0)) &&
            fabs(poly_hermite_extremum(e->y0, e->y1, d0, d1, g->len, &th)) >= hf * P)
            st = refine(r, g, k, d0, d1);
    }
    r->ncand = r->nlog = 0;
    return st;
}

/* The peaks over the last step's segments; r->o0 holds the outputs at the
   step's start in the first segment's phase, r->o1 receives those at its
   end in the last segment's.  The ends go into the running peaks here; an
   output whose end comes within cflag of its running peak is a candidate
   for the inside search, which waits in a log (the segment's ends and the
   output's values there) until the log fills or the run ends
   (peaks_flush): by then the peaks have grown, and most candidates have
   nothing left to search.  Errors: those of peaks_flush. */
static int step_peaks(timehist_runner *r, int cont)
{
    const stickslip_segment *sg;
    const size_t nseg = stickslip_segments(r->ss, &sg), nq = r->nq, ns = r->ns;
    double *const P = r->P, *const tP = r->tP;
    double *const gate = r->gate;
    size_t *const work = r->work;
    if (r->nlog + nseg > TIMEHIST_LOG_SEGS || r->ncand + nseg * nq > TIMEHIST_LOG_CANDS) {
        const int st = peaks_flush(r);
        if (st != RFBI_OK)
            return st;
    }
    for (size_t i = 0; i < nseg; i++) {
        const stickslip_segment *g = &sg[i];
        const int p = g->phase == STICKSLIP_STICK;
        const double a1 = g->a0 + g->s * g->len;
        if (i > 0)
            outputs(r, p, g->dir, g->x0, g->a0, r->o0);
        outputs(r, p, g->dir, g->x1, a1, r->o1);
        const double *const o0 = r->o0, *const o1 = r->o1;
        /* the ends (the running peak and its time without branches: which
           end, if either, raises it is data); then the candidates */
        const double t0 = g->t0, t1 = g->t0 + g->len, cf = r->cflag;
        const int inside = g->len > 0.0;
        /* The outputs with work here, listed first in a loop of no calls.
           A step that goes on from the last one's end in its phase: its
           start is that end, already in P and screened then (gate), and P
           has only grown since; so an output whose end stays below cf P and
           whose start was below it then has nothing to do here (what the
           full update below would find for it). */
        size_t nw = 0;
        if (i == 0 && cont) {
            for (size_t k = 0; k < nq; k++) {
                work[nw] = k;
                nw += !(fabs(o1[k]) < gate[k]);
            }
        } else {
            for (size_t k = 0; k < nq; k++)
                work[k] = k;
            nw = nq;
        }
        const size_t seg = r->nlog;
        int logged = 0;
        for (size_t w = 0; w < nw; w++) {
            const size_t k = work[w];
            const double a = fabs(o0[k]), b = fabs(o1[k]), P0 = P[k];
            const double Pa = a > P0 ? a : P0, ta = a > P0 ? t0 : tP[k];
            const double Pk = b > Pa ? b : Pa;
            tP[k] = b > Pa ? t1 : ta;
            P[k] = Pk;
            gate[k] = b >= cf * Pk ? 0.0 : cf * Pk;
            if (!((a >= cf * Pk) | (b >= cf * Pk)) || !inside)
                continue;
            if (!logged) {
                double *x = r->xlog + 2 * ns * seg;
                memcpy(x, g->x0, ns * sizeof *x);
                memcpy(x + ns, g->x1, ns * sizeof *x);
                r->seglog[seg] = *g;
                r->seglog[seg].x0 = x;
                r->seglog[seg].x1 = x + ns;
                r->nlog++;
                logged = 1;
            }
            r->cand[r->ncand++] = (timehist_cand){seg, k, o0[k], o1[k]};
        }
    }
    return RFBI_OK;
}

/* The outputs of the exact stepper's current state at ground a into o. */
static void state_outputs(timehist_runner *r, double a, double *o)
{
    stickslip_state s;
    stickslip_get(r->ss, &s);
    outputs(r, s.phase == STICKSLIP_STICK, s.dir, s.x, a, o);
}

/* The slip time and slips of the window from..until: what the counters
   read at `from` and at `until` (the run's end when it stopped before). */
typedef struct {
    double slip0, slip1;
    size_t slips0, slips1;
    int closed;   /* until reached: slip1, slips1 hold */
} window_counts;

/* At point i with the counters (slip, slips): open or close the window. */
static void window_mark(const timehist_runner *r, window_counts *wc, size_t i, double slip,
                        size_t slips)
{
    if (i == r->o.from) {
        wc->slip0 = slip;
        wc->slips0 = slips;
    }
    if (r->o.until && i == r->o.until) {
        wc->slip1 = slip;
        wc->slips1 = slips;
        wc->closed = 1;
    }
}

/* Peaks and counters run over the step from point i to i + 1. */
static int window_on(const timehist_runner *r, size_t i)
{
    return i >= r->o.from && (r->o.until == 0 || i < r->o.until);
}

/* A run's summary (either route): its counts over `last + 1` points, and
   the peaks it kept. */
static void summary_fill(const timehist_runner *r, size_t last, size_t nrow,
                         const window_counts *wc, double slip, size_t slips,
                         size_t transitions, timehist_summary *sum)
{
    sum->slip_time = (wc->closed ? wc->slip1 : slip) - wc->slip0;
    if (r->fmax == 0.0 && r->mdl->base == MODEL_BASE_ISOLATED) {
        /* no friction: the base never sticks, it slides the whole window */
        const size_t end = r->o.until && r->o.until < last ? r->o.until : last;
        sum->slip_time = end > r->o.from ? (double)(end - r->o.from) * r->dt : 0.0;
    }
    sum->slips = (wc->closed ? wc->slips1 : slips) - wc->slips0;
    sum->transitions = transitions;
    sum->steps = (double)last * (double)r->sub;
    sum->rows = nrow;
    if (sum->peak)
        memcpy(sum->peak, r->P, r->nq * sizeof *r->P);
    if (sum->tpeak)
        memcpy(sum->tpeak, r->tP, r->nq * sizeof *r->tP);
}

/* The row between points at time tr (inside the last step), on the
   series of the segment that holds it. */
/* A row to the caller, every number of it finite: a non-finite output or
   friction force (an integration that overflowed) stops the run with
   RFBI_EOVERFLOW, never a nan in a file. */
static int emit(const timehist_runner *r, timehist_row_fn row, void *ctx, size_t i, double t,
                double ag, const double *x, int stuck, double F)
{
    int ok = isfinite(t) && isfinite(ag) && isfinite(F);
    for (size_t k = 0; ok && k < r->nq; k++)
        ok = isfinite(x[k]);
    return ok ? row(ctx, i, t, ag, x, stuck, F) : RFBI_EOVERFLOW;
}

static int row_between(timehist_runner *r, double tr, double agt, size_t nrow,
                       timehist_row_fn row, void *ctx)
{
    const stickslip_segment *sg;
    const size_t nseg = stickslip_segments(r->ss, &sg);
    size_t j = 0;
    while (j + 1 < nseg && tr >= sg[j + 1].t0)
        j++;
    const double tau = fmax(0.0, fmin(tr - sg[j].t0, sg[j].len));
    stickslip_eval(r->ss, j, tau, r->x);
    const double a = sg[j].a0 + sg[j].s * tau;
    const int p = sg[j].phase == STICKSLIP_STICK;
    outputs(r, p, sg[j].dir, r->x, a, r->orow);
    double F = r->fmax * (double)sg[j].dir;
    if (p) {
        const double *hx;
        double ha;
        stickslip_holding(r->ss, &hx, &ha);
        F = ha * a;
        for (size_t q = 0; q < r->ns; q++)
            F += hx[q] * r->x[q];
    }
    return emit(r, row, ctx, nrow, tr, agt, r->orow, p, F);
}

static int run_exact(timehist_runner *r, const double *ag, size_t npts, timehist_row_fn row,
                     void *ctx, timehist_summary *sum)
{
    const size_t nq = r->nq, sub = r->sub;
    const double dt = r->dt, odt = r->o.output_dt;
    int st = stickslip_start(r->ss, NULL, NULL, ag[0], 0);
    r->nlog = r->ncand = 0;
    size_t nrow = 0, last = 0;
    window_counts wc = {0.0, 0.0, 0, 0, 0};
    const double tend = (double)(npts - 1) * dt;
    int have = 0; /* r->o0 holds the outputs of the current state */
    for (size_t i = 0; i < npts && st == RFBI_OK; i++) {
        stickslip_state s;
        const double ti = (double)i * dt;
        const int on = i >= r->o.from, pk = window_on(r, i);
        last = i;
        if (on) {
            stickslip_get(r->ss, &s);
            window_mark(r, &wc, i, s.slip_time, s.slips);
            if (!have)
                state_outputs(r, ag[i], r->o0);
            have = 1;
            if (i == r->o.from) {
                for (size_t k = 0; k < nq; k++) {
                    r->P[k] = fabs(r->o0[k]);
                    r->tP[k] = ti;
                    r->gate[k] = 0.0; /* the start is the peak */
                }
            }
            /* a row at this point: every point, or the output time that falls on it */
            if (row && (odt == 0.0 || fabs((double)nrow * odt - ti) <= 64.0 * DBL_EPSILON * ti))
                st = emit(r, row, ctx, nrow++, ti, ag[i], r->o0, s.phase == STICKSLIP_STICK, s.F);
        }
        if (i + 1 == npts || st != RFBI_OK)
            break;
        const double d = ag[i + 1] - ag[i];
        for (size_t k = 0; k < sub && st == RFBI_OK; k++) {
            const double a0 = k == 0 ? ag[i] : ag[i] + d * (double)k / (double)sub;
            const double a1 = k + 1 == sub ? ag[i + 1] : ag[i] + d * (double)(k + 1) / (double)sub;
            const int cont = have; /* o0 is the last step's end, same phase */
            if (on && !have)
                state_outputs(r, a0, r->o0);
            st = stickslip_step(r->ss, a0, a1);
            have = 0;
            if (st != RFBI_OK || !on)
                continue;
            if (pk) {
                st = step_peaks(r, cont);
                /* the last segment's end is the new state's, in the same phase */
                const stickslip_segment *sg;
                const size_t nseg = stickslip_segments(r->ss, &sg);
                stickslip_get(r->ss, &s);
                if (sg[nseg - 1].phase == s.phase && sg[nseg - 1].dir == s.dir) {
                    double *t = r->o0;
                    r->o0 = r->o1;
                    r->o1 = t;
                    have = 1;
                }
            }
            /* the rows between points, on the step's series */
            const double t1 = row && odt > 0.0
                                  ? ((double)i + (double)(k + 1) / (double)sub) * dt
                                  : 0.0;
            while (st == RFBI_OK && row && odt > 0.0) {
                const double tr = (double)nrow * odt;
                if (!(tr < t1 - 64.0 * DBL_EPSILON * t1) || tr > tend)
                    break;
                st = row_between(r, tr, ag[i] + d * (tr - ti) / dt, nrow, row, ctx);
                nrow++;
            }
        }
    }
    if (st == TIMEHIST_STOP)
        st = RFBI_OK;
    if (st == RFBI_OK)
        st = peaks_flush(r);
    if (sum && st == RFBI_OK) {
        stickslip_state s;
        stickslip_get(r->ss, &s);
        summary_fill(r, last, nrow, &wc, s.slip_time, s.slips, s.transitions, sum);
    }
    return st;
}

/* The RK4 outputs of the current state at ground a into o. */
static void rk4_outputs(timehist_runner *r, double a, double *o)
{
    timehist_state s;
    timehist_get(r->tw, &s);
    timehist_accel(r->tw, &r->sys, a, r->qdd);
    model_state_outputs(r->mdl, s.q, s.v, r->qdd, a, o);
}

static int run_rk4(timehist_runner *r, const double *ag, size_t npts, timehist_row_fn row,
                   void *ctx, timehist_summary *sum)
{
    const size_t nq = r->nq, sub = r->sub;
    const double dt = r->dt;
    int st = timehist_start(r->tw, &r->sys, NULL, NULL, ag[0]);
    double slip = 0.0;
    size_t nrow = 0, last = 0;
    window_counts wc = {0.0, 0.0, 0, 0, 0};
    for (size_t i = 0; i < npts && st == RFBI_OK; i++) {
        const double ti = (double)i * dt;
        timehist_state s;
        timehist_get(r->tw, &s);
        last = i;
        window_mark(r, &wc, i, slip, s.slips);
        if (i >= r->o.from) {
            rk4_outputs(r, ag[i], r->orow);
            if (i == r->o.from || !r->o.until || i <= r->o.until)
                for (size_t k = 0; k < nq; k++)
                    if (i == r->o.from || fabs(r->orow[k]) > r->P[k]) {
                        r->P[k] = fabs(r->orow[k]);
                        r->tP[k] = ti;
                    }
            if (row)
                st = emit(r, row, ctx, nrow++, ti, ag[i], r->orow, s.stuck, s.F);
        }
        if (i + 1 == npts || st != RFBI_OK)
            break;
        const double d = ag[i + 1] - ag[i];
        for (size_t k = 0; k < sub && st == RFBI_OK; k++) {
            const double a0 = ag[i] + d * (double)k / (double)sub;
            const double a1 = k + 1 == sub ? ag[i + 1] : ag[i] + d * (double)(k + 1) / (double)sub;
            timehist_get(r->tw, &s);
            if (r->fmax > 0.0 && !s.stuck)
                slip += r->h;
            st = timehist_step(r->tw, &r->sys, r->h, a0, a1);
            if (st == RFBI_OK && window_on(r, i) && k + 1 < sub) {
                rk4_outputs(r, a1, r->o1);
                const double t = ((double)i + (double)(k + 1) / (double)sub) * dt;
                for (size_t q = 0; q < nq; q++)
                    peak_at(r, q, r->o1[q], t);
            }
        }
    }
    if (st == TIMEHIST_STOP)
        st = RFBI_OK;
    if (sum && st == RFBI_OK) {
        timehist_state s;
        timehist_get(r->tw, &s);
        summary_fill(r, last, nrow, &wc, slip, s.slips, s.transitions, sum);
    }
    return st;
}

int timehist_runner_run(timehist_runner *r, const double *ag, size_t npts, timehist_row_fn row,
                        void *ctx, timehist_summary *sum)
{
    if (!r || !ag || npts < 1 || r->o.from >= npts ||
        (r->o.output_dt > 0.0 && !((double)(npts - 1) * r->dt / r->o.output_dt < 1e9)))
        return RFBI_EINVAL; /* (a billion rows: not a history anyone means) */
    if ((double)npts * (double)r->sub * (double)r->ns * (double)r->ns > TIMEHIST_WORK_MAX)
        return RFBI_ELIMIT;
    return r->o.method == TIMEHIST_EXACT ? run_exact(r, ag, npts, row, ctx, sum)
                                         : run_rk4(r, ag, npts, row, ctx, sum);
}

int timehist_model_stream(const model *mdl, double fmax, const double *ag, size_t npts,
                          double dt, const timehist_opts *o, timehist_row_fn row, void *ctx,
                          timehist_summary *sum)
{
    timehist_runner *r = NULL;
    int st = timehist_runner_alloc(mdl, fmax, dt, o, &r);
    if (st == RFBI_OK)
        st = timehist_runner_run(r, ag, npts, row, ctx, sum);
    timehist_runner_free(r);
    return st;
}

typedef struct {
    size_t nq;
    double *out, *F;
    int *stuck;
} store_ctx;

/* timehist_model_run's rows: kept whole. */
static int store_row(void *ctx, size_t i, double t, double ag, const double *x, int stuck,
                     double F)
{
    (void)t;
    (void)ag;
    const store_ctx *c = ctx;
    memcpy(c->out + i * c->nq, x, c->nq * sizeof *x);
    if (c->stuck)
        c->stuck[i] = stuck;
    if (c->F)
        c->F[i] = F;
    return RFBI_OK;
}

int timehist_model_run(const model *mdl, double fmax, const double *ag, size_t npts, double dt,
                       const timehist_opts *o, double *out, int *stuck, double *F,
                       timehist_summary *sum)
{
    if (!mdl || !out || !o || o->output_dt != 0.0 || o->from != 0)
        return RFBI_EINVAL;
    store_ctx c = {mdl->nq, out, F, stuck};
    return timehist_model_stream(mdl, fmax, ag, npts, dt, o, store_row, &c, sum);
}
