/*
 * stickslip.c — the exact stick-slip stepper; see stickslip.h.
 */
#include "nonlinear/stickslip.h"
#include "core/errors.h"
#include "core/linalg.h"
#include "core/poly.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { SEG_MAX = 65, K_MAX = 40 };

/* The largest series' map a phase keeps (series_map_build): 64 KiB, so that
   its product streams from the first- or second-level cache (the building
   of N = 5 at h = 0.01 s, K = 19: 13 KiB; at that K up to N = 12).  Past it
   the recurrence's K products are each long enough to keep the adder busy,
   so the map has less to gain (a judgment, not measured size by size). */
#define MAP_BYTES_MAX 65536.0

struct stickslip {
    size_t n, ns, K;
    double h, fmax, omega_max;
    double *C, *r;                 /* copies, for the energies */
    double *A[2], *b[2], *f[2];    /* the phases (stickslip.h) */
    double *Ab[2];                 /* [n x ns] A's lower half, the accelerations (the
                                      upper half is q' itself, or zero where held) */
    double *S[2];                  /* [ns x (ns + 3)]: Phi, G_0, G_1, G_f side by side */
    double *T[2];                  /* [K n x (ns + 3)] the series' map (NULL: none):
                                      row (k - 1) n + i gives c_k's lower entry i from
                                      u = (x, a, s, d) (series_map_build) */
    double *tl;                    /* [K n] the map's last product, c_1..c_K's lower halves */
    double *tu;                    /* [ns + 3] its u */
    double *te;                    /* [n] q + tau q' (series_map_eval) */
    double pw[K_MAX + 1], pu[K_MAX + 1]; /* tau^k, tau^k / k */
    size_t map_of, map_K;          /* the product's base (SIZE_MAX: none) and order */
    int use_map;                   /* evaluate on the map (stickslip_map_set) */
    double *hx, ha;                /* holding force F = hx . x + ha a */
    double *xbuf;                  /* the state at the start */
    double *x;                     /* the state: xbuf, or a segment's slot */
    double *segx;                  /* [2 SEG_MAX x ns] each segment's x0 and x1 */
    stickslip_segment seg[SEG_MAX];
    size_t nseg;
    double *series;                /* [(K_MAX + 1) x ns] */
    double *force;                 /* [ns] a series term's forcing */
    size_t series_of, series_K;    /* the segment it belongs to (SIZE_MAX: none), its order */
    double *Rv, Rvb[K_MAX + 1], Rvf[K_MAX + 1]; /* rows of q_0' while slipping */
    double *Rh, Rhb[K_MAX + 1], Rhf[K_MAX + 1]; /* rows of the holding force while stuck */
    double *RvT, *RhT;             /* [(K + 1) x ns] the same rows as columns, for
                                      linalg_gemv (event_series) */
    double gp[K_MAX + 1], dgp[K_MAX + 1]; /* an event's series, its derivative */
    double inv[K_MAX + 1], ifact[K_MAX + 1]; /* 1 / k and 1 / k! (the series' factors:
                                      a product is cheaper than a division) */
    double *in, *in2;              /* [ns + 3] the product's input (in: segment 0's x0) */
    double eslope, eslope_s;       /* the event function's slope at the state (and the
                                      ground's slope in it), ... */
    int eslope_ok;                 /* ... when the last step ended without an event */
    double t, F, e_in, e_visc, e_fric, slip_time, t_event, q0_event;
    int phase, dir, energy;
    size_t transitions, steps;     /* t = steps h at a step's end */
    size_t slips;                  /* stick -> slip changes */
};

void stickslip_free(stickslip *w)
{
    if (!w)
        return;
    free(w->C);
    free(w->r);
    for (int p = 0; p < 2; p++) {
        free(w->A[p]);
        free(w->Ab[p]);
        free(w->b[p]);
        free(w->f[p]);
        free(w->S[p]);
        free(w->T[p]);
    }
    free(w->tl);
    free(w->tu);
    free(w->te);
    free(w->hx);
    free(w->Rv);
    free(w->Rh);
    free(w->RvT);
    free(w->RhT);
    free(w->xbuf);
    free(w->in);
    free(w->in2);
    free(w->segx);
    free(w->series);
    free(w->force);
    free(w);
}

/* The two phases' A, b, f and the holding force of system s into w (whose
   arrays are allocated).  Errors: RFBI_ESING, RFBI_ENOMEM, RFBI_ELAPACK. */
static int build_phases(const stickslip_system *s, stickslip *w)
{
    const size_t n = s->n, ns = 2 * n;
    double *Mi = malloc(n * n * sizeof *Mi), *P = malloc(n * n * sizeof *P);
    int st = Mi && P ? RFBI_OK : RFBI_ENOMEM;
    if (st == RFBI_OK) {
        memcpy(Mi, s->M, n * n * sizeof *Mi);
        st = linalg_spd_inverse(n, Mi);
    }
    if (st == RFBI_OK) {
        /* P = Mi - (Mi e0)(e0' Mi) / Mi_00: the inverse mass with DOF 0 held */
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                P[i + j * n] = Mi[i + j * n] - Mi[i] * Mi[j * n] / Mi[0];
        for (int p = 0; p < 2; p++) {
            const double *G = p == STICKSLIP_SLIP ? Mi : P;
            double *A = w->A[p];
            memset(A, 0, ns * ns * sizeof *A);
            for (size_t i = 0; i < n; i++)
                if (p == STICKSLIP_SLIP || i > 0)
                    A[i + (n + i) * ns] = 1.0;
            for (size_t j = 0; j < n; j++)
                for (size_t i = 0; i < n; i++) {
                    double gk = 0.0, gc = 0.0;
                    for (size_t l = 0; l < n; l++) {
                        gk += G[i + l * n] * s->K[l + j * n];
                        gc += G[i + l * n] * s->C[l + j * n];
                    }
                    A[n + i + j * ns] = -gk;
                    A[n + i + (n + j) * ns] = -gc;
                    w->Ab[p][i + j * n] = -gk;
                    w->Ab[p][i + (n + j) * n] = -gc;
                }
            for (size_t i = 0; i < n; i++) {
                double gr = 0.0;
                for (size_t l = 0; l < n; l++)
                    gr += G[i + l * n] * s->r[l];
                w->b[p][i] = 0.0;
                w->b[p][n + i] = -gr;
                w->f[p][i] = 0.0;
                w->f[p][n + i] = p == STICKSLIP_SLIP ? -Mi[i] * s->fmax : 0.0;
            }
        }
        /* F = (Mi g)_0 / Mi_00, g = -K q - C v - r a */
        double ha = 0.0;
        for (size_t j = 0; j < n; j++) {
            double hk = 0.0, hc = 0.0;
            for (size_t l = 0; l < n; l++) {
                hk += Mi[l * n] * s->K[l + j * n];
                hc += Mi[l * n] * s->C[l + j * n];
            }
            w->hx[j] = -hk / Mi[0];
            w->hx[n + j] = -hc / Mi[0];
            ha -= Mi[j * n] * s->r[j];
        }
        w->ha = ha / Mi[0];
    }
    free(Mi);
    free(P);
    return st;
}

/* The largest |eigenvalue| of the ns x ns A.  Errors: RFBI_ENOMEM,
   RFBI_ELAPACK. */
static int spectral_radius(size_t ns, const double *A, double *out)
{
    double *a = malloc(ns * ns * sizeof *a), *wr = malloc(ns * sizeof *wr),
           *wi = malloc(ns * sizeof *wi);
    int st = a && wr && wi ? RFBI_OK : RFBI_ENOMEM;
    if (st == RFBI_OK) {
        memcpy(a, A, ns * ns * sizeof *a);
        if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)ns, a, (lapack_int)ns, wr, wi,
                          NULL, 1, NULL, 1) != 0) {
            st = RFBI_ELAPACK;
        } else {
            double m = 0.0;
            for (size_t i = 0; i < ns; i++)
                m = fmax(m, hypot(wr[i], wi[i]));
            *out = m;
        }
    }
    free(a);
    free(wr);
    free(wi);
    return st;
}

static size_t order_for(const stickslip *w, double tau);
static int series_map_build(stickslip *w);

static int system_ok(const stickslip_system *s)
{
    return s && s->n > 0 && s->M && s->C && s->K && s->r && s->fmax >= 0.0 && isfinite(s->fmax);
}

/* w's arrays for n degrees of freedom; 0 on an allocation failure. */
static int arrays_alloc(stickslip *w, size_t n)
{
    const size_t ns = 2 * n;
    w->n = n;
    w->ns = ns;
    w->series_of = w->map_of = SIZE_MAX;
    double fact = 1.0;
    w->inv[0] = w->ifact[0] = 1.0;
    for (size_t k = 1; k <= K_MAX; k++) {
        fact *= (double)k;
        w->inv[k] = 1.0 / (double)k;
        w->ifact[k] = 1.0 / fact;
    }
    int ok = (w->C = malloc(n * n * sizeof(double))) && (w->r = malloc(n * sizeof(double))) &&
             (w->hx = malloc(ns * sizeof(double))) &&
             (w->x = w->xbuf = calloc(ns, sizeof(double))) &&
             (w->in = calloc(ns + 3, sizeof(double))) &&
             (w->in2 = calloc(ns + 3, sizeof(double))) &&
             (w->segx = calloc(2 * SEG_MAX * ns, sizeof(double))) &&
             (w->series = calloc((K_MAX + 1) * ns, sizeof(double))) &&
             (w->force = calloc(ns, sizeof(double))) &&
             (w->Rv = calloc((K_MAX + 1) * ns, sizeof(double))) &&
             (w->Rh = calloc((K_MAX + 1) * ns, sizeof(double))) &&
             (w->RvT = calloc((K_MAX + 1) * ns, sizeof(double))) &&
             (w->RhT = calloc((K_MAX + 1) * ns, sizeof(double)));
    for (int p = 0; p < 2 && ok; p++)
        ok = (w->A[p] = malloc(ns * ns * sizeof(double))) &&
             (w->Ab[p] = malloc(n * ns * sizeof(double))) &&
             (w->b[p] = malloc(ns * sizeof(double))) && (w->f[p] = malloc(ns * sizeof(double))) &&
             (w->S[p] = malloc(ns * (ns + 3) * sizeof(double)));
    return ok;
}

/* The exact step of phase p (stickslip.h): the exponential of
   h [A b 0 f; 0 0 1 0; 0 0 0 0; 0 0 0 0] on (x, a, a', 1). */
static int phase_step(stickslip *w, int p)
{
    const size_t ns = w->ns, na = ns + 3;
    const double h = w->h;
    double *Z = calloc(na * na, sizeof *Z), *E = malloc(na * na * sizeof *E),
           *wk = malloc(2 * na * na * sizeof *wk);
    int st = Z && E && wk ? RFBI_OK : RFBI_ENOMEM;
    if (st == RFBI_OK) {
        for (size_t j = 0; j < ns; j++)
            for (size_t i = 0; i < ns; i++)
                Z[i + j * na] = h * w->A[p][i + j * ns];
        for (size_t i = 0; i < ns; i++) {
            Z[i + ns * na] = h * w->b[p][i];
            Z[i + (ns + 2) * na] = h * w->f[p][i];
        }
        Z[ns + (ns + 1) * na] = h;
        st = linalg_expm(na, Z, E, wk);
    }
    if (st == RFBI_OK) {
        for (size_t j = 0; j < ns; j++)
            memcpy(w->S[p] + j * ns, E + j * na, ns * sizeof *E);
        for (size_t i = 0; i < ns; i++) {
            const double ga = E[i + ns * na], gs = E[i + (ns + 1) * na];
            w->S[p][i + ns * ns] = ga - gs / h;
            w->S[p][i + (ns + 1) * ns] = gs / h;
            w->S[p][i + (ns + 2) * ns] = E[i + (ns + 2) * na];
        }
    }
    free(Z);
    free(E);
    free(wk);
    return st;
}

/* The phases of s into w (build_phases) and their omega_max, the larger
   spectral radius.  Errors: those of both. */
static int phases_build(const stickslip_system *s, stickslip *w)
{
    int st = build_phases(s, w);
    double r0 = 0.0, r1 = 0.0;
    if (st == RFBI_OK)
        st = spectral_radius(w->ns, w->A[0], &r0);
    if (st == RFBI_OK)
        st = spectral_radius(w->ns, w->A[1], &r1);
    if (st == RFBI_OK)
        w->omega_max = fmax(r0, r1);
    return st;
}

int stickslip_omega_max(const stickslip_system *s, double *out)
{
    if (!system_ok(s) || !out)
        return RFBI_EINVAL;
    stickslip *w = calloc(1, sizeof *w);
    int st = w && arrays_alloc(w, s->n) ? RFBI_OK : RFBI_ENOMEM;
    if (st == RFBI_OK)
        st = phases_build(s, w);
    if (st == RFBI_OK)
        *out = w->omega_max;
    stickslip_free(w);
    return st;
}

int stickslip_alloc(const stickslip_system *s, double h, stickslip **out)
{
    if (!out)
        return RFBI_EINVAL;
    *out = NULL;
    if (!system_ok(s) || !(h > 0.0) || !isfinite(h))
        return RFBI_EINVAL;
    stickslip *w = calloc(1, sizeof *w);
    int st = w && arrays_alloc(w, s->n) ? RFBI_OK : RFBI_ENOMEM;
    if (st == RFBI_OK) {
        w->h = h;
        w->fmax = s->fmax;
        memcpy(w->C, s->C, s->n * s->n * sizeof *w->C);
        memcpy(w->r, s->r, s->n * sizeof *w->r);
        st = phases_build(s, w);
    }
    if (st == RFBI_OK) {
        const double rho = w->omega_max * h;
        if (!(rho <= STICKSLIP_OMEGA_H * (1.0 + 64.0 * DBL_EPSILON)))
            st = RFBI_EINVAL;
        const size_t K = order_for(w, h);
        w->K = K < 2 ? 2 : K;
    }
    for (int p = 0; p < 2 && st == RFBI_OK; p++)
        st = phase_step(w, p);
    if (st == RFBI_OK)
        st = series_map_build(w);
    if (st != RFBI_OK) {
        stickslip_free(w);
        return st;
    }
    double *ev = w->series; /* e_n, the row of q_0' (scratch) */
    memset(ev, 0, w->ns * sizeof *ev);
    ev[w->n] = 1.0;
    stickslip_rows(w, STICKSLIP_SLIP, ev, w->K, w->Rv, w->Rvb, w->Rvf);
    stickslip_rows(w, STICKSLIP_STICK, w->hx, w->K, w->Rh, w->Rhb, w->Rhf);
    stickslip_rows_cols(w, w->Rv, w->RvT);
    stickslip_rows_cols(w, w->Rh, w->RhT);
    *out = w;
    return RFBI_OK;
}

double stickslip_omega(const stickslip *w) { return w->omega_max; }

stickslip_phase stickslip_phase_of(const stickslip *w, int phase)
{
    const int p = phase == STICKSLIP_STICK;
    return (stickslip_phase){w->A[p], w->b[p], w->f[p]};
}

void stickslip_holding(const stickslip *w, const double **hx, double *ha)
{
    *hx = w->hx;
    *ha = w->ha;
}

static double holding(const stickslip *w, const double *x, double a)
{
    double F = w->ha * a;
    for (size_t i = 0; i < w->ns; i++)
        F += w->hx[i] * x[i];
    return F;
}

int stickslip_start(stickslip *w, const double *q0, const double *v0, double ag0, int energy)
{
    if (!w)
        return RFBI_EINVAL;
    const size_t n = w->n;
    w->x = w->xbuf;
    memset(w->x, 0, w->ns * sizeof *w->x);
    if (q0)
        memcpy(w->x, q0, n * sizeof *w->x);
    if (v0)
        memcpy(w->x + n, v0, n * sizeof *w->x);
    w->t = w->e_in = w->e_visc = w->e_fric = w->slip_time = 0.0;
    w->t_event = w->q0_event = 0.0;
    w->transitions = w->steps = w->slips = 0;
    w->eslope_ok = 0;
    w->energy = energy != 0;
    w->nseg = 0;
    w->series_of = w->map_of = SIZE_MAX;
    const double F = holding(w, w->x, ag0);
    if (w->fmax > 0.0 && w->x[n] == 0.0 && fabs(F) <= w->fmax) {
        w->phase = STICKSLIP_STICK;
        w->dir = 0;
        w->F = F;
    } else {
        w->phase = STICKSLIP_SLIP;
        w->dir = w->fmax == 0.0 ? 0
                 : w->x[n] != 0.0 ? (w->x[n] > 0.0 ? 1 : -1)
                                  : (F > 0.0 ? 1 : -1);
        w->F = w->fmax * (double)w->dir;
    }
    return RFBI_OK;
}

/* The least order K with (omega_max tau)^(K+1) / (K+1)! <= DBL_EPSILON /
   1024 (stickslip.h), at least 1. */
static size_t order_for(const stickslip *w, double tau)
{
    const double rho = w->omega_max * tau;
    double term = 1.0;
    size_t K = 0;
    while (K < K_MAX - 1) {
        term *= rho / (double)(K + 1);
        if (term <= DBL_EPSILON / 1024.0)
            break;
        K++;
    }
    return K < 1 ? 1 : K;
}

/* The series' recurrence in phase p to order K: c [(K + 1) x ns] holds
   c_0 on entry, and receives c_1..c_K for yg'' = ab + s tau and direction
   d.  c_k = (A c_{k-1} + forcing) (1/k), the forcing b ab + d f in the
   first term and b s in the second (1/k rounded: each term's relative
   error is at most one unit in the last place more, on a series whose
   truncation is below eps / 1024).  The upper half of A c is c's velocity
   half (zero in a held row), so only the lower half is a product: the
   upper rows' sum 0 + 0 c_0 + ... + 1 c_{n+i} + ... is 0 + c_{n+i}, bit for
   bit, and that is what they get. */
static void series_recur(stickslip *w, int p, double ab, double s, int d, size_t K, double *c)
{
    const size_t ns = w->ns, n = w->n;
    const int held = p == STICKSLIP_STICK;
    double *e = w->force;
    for (size_t k = 1; k <= K; k++) {
        const double *prev = c + (k - 1) * ns;
        double *cur = c + k * ns;
        const double ik = w->inv[k];
        if (k == 1)
            for (size_t r = 0; r < ns; r++)
                e[r] = w->b[p][r] * ab + (double)d * w->f[p][r];
        if (k == 2)
            for (size_t r = 0; r < ns; r++)
                e[r] = w->b[p][r] * s;
        if (k <= 2)
            for (size_t r = 0; r < n; r++)
                cur[r] = ((0.0 + prev[n + r]) + e[r]) * ik;
        else
            for (size_t r = 0; r < n; r++)
                cur[r] = (0.0 + prev[n + r]) * ik;
        if (held)
            cur[0] = (k <= 2 ? 0.0 + e[0] : 0.0) * ik;
        linalg_gemv_scale(n, ns, w->Ab[p], prev, k <= 2 ? e + n : NULL, ik, cur + n);
    }
}

/* The state's series about a base point of segment i to order K into
   w->series: its start (end = 0: x0 at yg'' = a0) or its end (end = 1: x1
   at a0 + s len, for going back from there); kept for the next request of
   the same base and no higher order. */
static void series_build_at(stickslip *w, size_t i, int end, size_t K)
{
    const size_t key = 2 * i + (size_t)end;
    if (w->series_of == key && w->series_K >= K)
        return;
    const stickslip_segment *g = &w->seg[i];
    memcpy(w->series, end ? g->x1 : g->x0, w->ns * sizeof *w->series);
    series_recur(w, g->phase == STICKSLIP_STICK, end ? g->a0 + g->s * g->len : g->a0, g->s,
                 g->dir, K, w->series);
    w->series_of = key;
    w->series_K = K;
}

static void series_build(stickslip *w, size_t i, size_t K) { series_build_at(w, i, 0, K); }

/* The series' map of each phase, when it fits in MAP_BYTES_MAX: the
   recurrence run once on each of u's ns + 3 unit inputs, each c_k's lower
   half kept (the series is linear in u = (x, a, s, d)), so that a base's
   K lower halves are one product T u, no term waiting on the one before.
   Leaves w->T NULL when too large.  Errors: RFBI_ENOMEM. */
static int series_map_build(stickslip *w)
{
    const size_t n = w->n, ns = w->ns, nu = ns + 3, K = w->K;
    if (!((double)K * (double)n * (double)nu * sizeof(double) <= MAP_BYTES_MAX))
        return RFBI_OK;
    int ok = (w->tl = malloc(K * n * sizeof(double))) && (w->tu = malloc(nu * sizeof(double))) &&
             (w->te = malloc(n * sizeof(double)));
    for (int p = 0; p < 2 && ok; p++)
        ok = (w->T[p] = malloc(K * n * nu * sizeof(double))) != NULL;
    if (!ok)
        return RFBI_ENOMEM;
    double *c = w->series; /* (scratch) */
    for (int p = 0; p < 2; p++)
        for (size_t j = 0; j < nu; j++) {
            memset(c, 0, ns * sizeof *c);
            if (j < ns)
                c[j] = 1.0;
            series_recur(w, p, j == ns ? 1.0 : 0.0, j == ns + 1 ? 1.0 : 0.0, j == ns + 2, K, c);
            for (size_t k = 1; k <= K; k++)
                memcpy(w->T[p] + (k - 1) * n + j * K * n, c + k * ns + n, n * sizeof *c);
        }
    w->use_map = 1;
    return RFBI_OK;
}

/* series_eval_at on the map: the lower halves c_1..c_K = T u (kept for the
   next request of the same base and no higher order), then
       q'(tau) = q'_0 + sum_k c_k,low tau^k,
       q(tau)  = q_0 + tau q'_0 + sum_{k >= 2} c_{k-1},low tau^k / k
   (the upper half of c_k is c_{k-1}'s lower over k, or zero where held),
   each sum one product with the powers of tau, from the lowest term up. */
static void series_map_eval(stickslip *w, size_t i, int end, size_t K, double tau, double *x)
{
    const size_t key = 2 * i + (size_t)end, n = w->n, ns = w->ns;
    const stickslip_segment *g = &w->seg[i];
    const int p = g->phase == STICKSLIP_STICK;
    double *u = w->tu;
    if (!(w->map_of == key && w->map_K >= K)) {
        memcpy(u, end ? g->x1 : g->x0, ns * sizeof *u);
        u[ns] = end ? g->a0 + g->s * g->len : g->a0;
        u[ns + 1] = g->s;
        u[ns + 2] = (double)g->dir;
        linalg_gemv_top(K * n, ns + 3, w->K * n, w->T[p], u, w->tl);
        w->map_of = key;
        w->map_K = K;
    }
    const size_t Km = w->map_K;
    double t = tau;
    for (size_t k = 1; k <= Km; k++) {
        w->pw[k - 1] = t;
        if (k >= 2)
            w->pu[k - 2] = t * w->inv[k];
        t *= tau;
    }
    for (size_t r = 0; r < n; r++)
        w->te[r] = u[r] + tau * u[n + r];
    linalg_gemv_from(n, Km, w->tl, w->pw, u + n, x + n);
    linalg_gemv_from(n, Km - 1, w->tl, w->pu, w->te, x);
    if (p)
        x[0] = u[0];
}

int stickslip_map_set(stickslip *w, int on)
{
    if (!w || (on && !w->T[0]))
        return RFBI_EINVAL;
    w->use_map = on != 0; /* (what the map keeps stays valid) */
    return RFBI_OK;
}

const double *stickslip_series(stickslip *w, size_t i, size_t *K)
{
    if (i >= w->nseg)
        return NULL;
    series_build(w, i, order_for(w, w->seg[i].len));
    *K = w->series_K;
    return w->series;
}

/* x at tau from the base (end = 0: the start of segment i, tau >= 0; end = 1:
   its end, tau <= 0) on the series of the order |tau| needs. */
static void series_eval_at(stickslip *w, size_t i, int end, double tau, double *x)
{
    const size_t Kt = order_for(w, fabs(tau));
    if (w->use_map && Kt <= w->K) {
        series_map_eval(w, i, end, Kt, tau, x);
        return;
    }
    series_build_at(w, i, end, Kt);
    const size_t ns = w->ns, K = w->series_K;
    const double *c = w->series;
    /* Horner's rule for each component, four components at a time in
       registers (not through x at every term) */
    size_t r = 0;
    for (; r + 4 <= ns; r += 4) {
        const double *ck = c + K * ns + r;
        double y0 = ck[0], y1 = ck[1], y2 = ck[2], y3 = ck[3];
        for (size_t k = K; k-- > 0;) {
            ck -= ns;
            y0 = y0 * tau + ck[0];
            y1 = y1 * tau + ck[1];
            y2 = y2 * tau + ck[2];
            y3 = y3 * tau + ck[3];
        }
        x[r] = y0;
        x[r + 1] = y1;
        x[r + 2] = y2;
        x[r + 3] = y3;
    }
    for (; r < ns; r++) {
        double y = c[K * ns + r];
        for (size_t k = K; k-- > 0;)
            y = y * tau + c[k * ns + r];
        x[r] = y;
    }
}

static void series_eval(stickslip *w, size_t i, double tau, double *x)
{
    series_eval_at(w, i, 0, tau, x);
}

void stickslip_eval(stickslip *w, size_t i, double tau, double *x) { series_eval(w, i, tau, x); }

size_t stickslip_order(const stickslip *w) { return w->K; }

void stickslip_rows(const stickslip *w, int phase, const double *l, size_t J, double *R,
                    double *Rb, double *Rf)
{
    if (J > w->K)
        J = w->K;
    const int p = phase == STICKSLIP_STICK;
    const size_t ns = w->ns;
    const double *A = w->A[p];
    memcpy(R, l, ns * sizeof *R);
    for (size_t j = 0; j <= J; j++) {
        const double *r = R + j * ns;
        double vb = 0.0, vf = 0.0;
        for (size_t q = 0; q < ns; q++) {
            vb += r[q] * w->b[p][q];
            vf += r[q] * w->f[p][q];
        }
        Rb[j] = vb;
        Rf[j] = vf;
        if (j == J)
            break;
        /* R_{j+1} = R_j A: column q of A dotted with R_j */
        double *nx = R + (j + 1) * ns;
        for (size_t q = 0; q < ns; q++) {
            double v = 0.0;
            for (size_t m = 0; m < ns; m++)
                v += r[m] * A[m + q * ns];
            nx[q] = v;
        }
    }
}

/* The rest of stickslip_fseries: p[j] holds R_j . x0 on entry. */
static void fseries_finish(const stickslip *w, const stickslip_segment *g, const double *Rb,
                           const double *Rf, double la, double lf, double *p)
{
    const size_t K = w->K;
    const double d = (double)g->dir;
    for (size_t j = 0; j <= K; j++) {
        double v = p[j];
        if (j == 0) {
            v += la * g->a0 + d * lf;
        } else {
            v += Rb[j - 1] * g->a0 + d * Rf[j - 1];
            if (j == 1)
                v += la * g->s;
            else
                v += Rb[j - 2] * g->s;
        }
        p[j] = v * w->ifact[j];
    }
}

void stickslip_fseries(const stickslip *w, const stickslip_segment *g, const double *R,
                       const double *Rb, const double *Rf, double la, double lf, double *p)
{
    const size_t ns = w->ns, K = w->K;
    for (size_t j = 0; j <= K; j++) {
        const double *r = R + j * ns;
        double v = 0.0;
        for (size_t q = 0; q < ns; q++)
            v += r[q] * g->x0[q];
        p[j] = v;
    }
    fseries_finish(w, g, Rb, Rf, la, lf, p);
}

void stickslip_fseries_cols(const stickslip *w, const stickslip_segment *g, const double *RT,
                            const double *Rb, const double *Rf, double la, double lf, double *p)
{
    linalg_gemv(w->K + 1, w->ns, RT, g->x0, p);
    fseries_finish(w, g, Rb, Rf, la, lf, p);
}

void stickslip_rows_cols(const stickslip *w, const double *R, double *RT)
{
    const size_t K = w->K, ns = w->ns;
    for (size_t j = 0; j <= K; j++)
        for (size_t q = 0; q < ns; q++)
            RT[j + q * (K + 1)] = R[j * ns + q];
}

/* The event function's series on segment g: of q_0' while slipping, of
   the holding force while stuck. */
static void event_series(const stickslip *w, const stickslip_segment *g, double *p)
{
    const int slip = g->phase == STICKSLIP_SLIP;
    stickslip_fseries_cols(w, g, slip ? w->RvT : w->RhT, slip ? w->Rvb : w->Rhb,
                           slip ? w->Rvf : w->Rhf, slip ? 0.0 : w->ha, 0.0, p);
}

double stickslip_fslope(const stickslip *w, const double *R, const double *Rb, const double *Rf,
                        double la, int d, const double *x, double a, double s)
{
    const size_t ns = w->ns;
    double v = Rb[0] * a + (double)d * Rf[0] + la * s;
    for (size_t q = 0; q < ns; q++)
        v += R[ns + q] * x[q];
    return v;
}

/* 8-point Gauss-Legendre nodes (on [-1, 1], the positive half) and weights,
   Abramowitz & Stegun Table 25.4 */
static const double GL_X[4] = {
    0.183434642495649804939476142360184, 0.525532409916328985817739049189246,
    0.796666477413626739591553936475830, 0.960289856497536231683560868569473};
static const double GL_W[4] = {
    0.362683783378361982965150449277196, 0.313706645877887287337962201986601,
    0.222381034453374470544355994426241, 0.101228536290376259152531354309962};

/* E_in and E_visc over segment i (energy tracking). */
static void segment_energy(stickslip *w, size_t i)
{
    const stickslip_segment *g = &w->seg[i];
    const size_t n = w->n;
    double *y = w->segx + (2 * SEG_MAX - 1) * w->ns; /* scratch: never a live segment's */
    double pin = 0.0, pvisc = 0.0;
    for (int k = 0; k < 8; k++) {
        const double u = k < 4 ? -GL_X[3 - k] : GL_X[k - 4], wt = k < 4 ? GL_W[3 - k] : GL_W[k - 4];
        const double tau = 0.5 * g->len * (1.0 + u), a = g->a0 + g->s * tau;
        series_eval(w, i, tau, y);
        const double *v = y + n;
        double pi = 0.0, pv = 0.0;
        for (size_t c = 0; c < n; c++) {
            pi -= v[c] * w->r[c] * a;
            double cv = 0.0;
            for (size_t l = 0; l < n; l++)
                cv += w->C[c + l * n] * v[l];
            pv += v[c] * cv;
        }
        pin += wt * pi;
        pvisc += wt * pv;
    }
    w->e_in += 0.5 * g->len * pin;
    w->e_visc += 0.5 * g->len * pvisc;
}

/* Segment i is done: its bookkeeping. */
static void segment_close(stickslip *w, size_t i)
{
    const stickslip_segment *g = &w->seg[i];
    if (g->phase == STICKSLIP_SLIP && w->fmax > 0.0) {
        w->e_fric += w->fmax * (double)g->dir * (g->x1[0] - g->x0[0]);
        w->slip_time += g->len;
    }
    if (w->energy)
        segment_energy(w, i);
}

int stickslip_step(stickslip *w, double a0, double a1)
{
    if (!w || !isfinite(a0) || !isfinite(a1))
        return RFBI_EINVAL;
    const size_t n = w->n, ns = w->ns;
    const double h = w->h, s = (a1 - a0) / h;
    double done = 0.0; /* of the step */
    w->nseg = 0;
    w->series_of = w->map_of = SIZE_MAX;
    for (;;) {
        if (w->nseg + 1 >= SEG_MAX)
            return RFBI_ENOCONV; /* more transitions in one step than can be real */
        const size_t i = w->nseg++;
        stickslip_segment *g = &w->seg[i];
        /* segment 0 starts from the product's input, a later one from the
           slot its event left the state in */
        double *x0 = i == 0 ? w->in : w->x, *x1 = w->segx + (2 * i + 1) * ns;
        if (i == 0)
            memcpy(x0, w->x, ns * sizeof *x0);
        const double rem = h - done, as = a0 + s * done;
        *g = (stickslip_segment){w->t, rem, as, s, w->phase, w->dir, x0, x1};
        const int p = w->phase == STICKSLIP_STICK;
        if (i == 0) {
            /* x1 = Phi x0 + G_0 a0 + G_1 a1 + d G_f: one product with S */
            double *in = w->in;
            in[ns] = a0;
            in[ns + 1] = a1;
            in[ns + 2] = (double)w->dir;
            linalg_gemv(ns, ns + 3, w->S[p], in, x1);
        } else if (done < rem) {
            /* back to the step's start on this phase's motion through x0,
               then the step's one product: the shorter series (in its own
               buffer: segment 0 starts from w->in) */
            double *in = w->in2;
            series_eval(w, i, -done, in);
            in[ns] = a0;
            in[ns + 1] = a1;
            in[ns + 2] = (double)w->dir;
            linalg_gemv(ns, ns + 3, w->S[p], in, x1);
        } else {
            series_eval(w, i, rem, x1);
        }
        /* an event inside the segment? */
        int event = 0;
        double Fend = 0.0;
        if (w->fmax > 0.0) {
            if (w->phase == STICKSLIP_SLIP) {
                event = !(x1[n] * (double)w->dir > 0.0);
            } else {
                Fend = holding(w, x1, a1);
                event = !(fabs(Fend) <= w->fmax);
            }
        }
        /* both ends on the same side: an excursion across the limit inside
           the segment (a short stick while sliding, a short slip while stuck)
           is where the event function's slope changes sign, its extremum
           then past the limit; the cubic Hermite of the ends screens, the
           function's series decides */
        double thi = rem, gthi = 0.0, sgi = 0.0;
        if (!event && w->fmax > 0.0 && rem > 0.0) {
            const double a1s = as + s * rem, d = (double)w->dir;
            const int slip = w->phase == STICKSLIP_SLIP;
            const double *R = slip ? w->Rv : w->Rh, *Rb = slip ? w->Rvb : w->Rhb,
                         *Rf = slip ? w->Rvf : w->Rhf, la = slip ? 0.0 : w->ha;
            /* (the slope at the start is the last step's at its end when the
               step goes on in its phase, but for the ground's slope, which
               changes at the record's point: that part is added anew) */
            const double e0 = i == 0 && w->eslope_ok
                                  ? w->eslope + la * (s - w->eslope_s)
                                  : stickslip_fslope(w, R, Rb, Rf, la, w->dir, x0, as, s);
            const double e1 = stickslip_fslope(w, R, Rb, Rf, la, w->dir, x1, a1s, s);
            w->eslope = e1;
            w->eslope_s = s;
            /* (a slide that starts from rest, right after its transition,
               has no excursion to find: its start is the event's) */
            if (((e0 > 0.0 && e1 < 0.0) || (e0 < 0.0 && e1 > 0.0)) &&
                !(slip && !(d * x0[n] > 0.0))) {
                const double y0 = slip ? x0[n] : holding(w, x0, as);
                const double y1 = slip ? x1[n] : Fend;
                double tm;
                const double ym = poly_hermite_extremum(y0, y1, e0, e1, rem, &tm);
                const double rr = w->omega_max * rem;
                const double scale = fmax(fmax(fabs(y0), fabs(y1)),
                                          fmax(fabs(e0), fabs(e1)) * rem);
                const double margin = (4.0 * rr * rr * rr * rr / 384.0 + 64.0 * DBL_EPSILON) *
                                      scale;
                const int maybe = slip ? d * ym <= margin : fabs(ym) >= w->fmax - margin;
                if (maybe) {
                    /* the function's own series, its extremum inside */
                    double *gp = w->gp;
                    event_series(w, g, gp);
                    for (size_t k = 0; k < w->K; k++)
                        w->dgp[k] = (double)(k + 1) * gp[k + 1];
                    double tx;
                    if (poly_root(w->dgp, w->K - 1, 0.0, rem, e0, e1, 64.0 * DBL_EPSILON * rem,
                                  &tx) == RFBI_OK) {
                        const double yx = poly_eval(gp, w->K, tx);
                        if (slip ? !(d * yx > 0.0) : !(fabs(yx) <= w->fmax)) {
                            event = 1;
                            thi = tx;
                            gthi = yx;
                            sgi = yx > 0.0 ? 1.0 : -1.0;
                        }
                    }
                }
            }
        }
        if (!event) {
            w->eslope_ok = w->fmax > 0.0 && rem > 0.0;
            w->x = x1;
            segment_close(w, i);
            w->t = (double)++w->steps * h;
            w->F = w->phase == STICKSLIP_STICK ? Fend : w->fmax * (double)w->dir;
            return RFBI_OK;
        }
        /* the event function's series on the segment */
        const size_t K = w->K;
        double *gp = w->gp, g0, g1, sg = 0.0;
        /* (the bracket: the segment, or its start to the inside extremum) */
        const int inside = thi < rem;
        /* (an event inside has its series in gp already) */
        if (!inside)
            event_series(w, g, gp);
        if (w->phase == STICKSLIP_SLIP) {
            for (size_t k = 0; k <= K; k++)
                gp[k] *= (double)w->dir;
            g0 = gp[0];
            g1 = (double)w->dir * (inside ? gthi : x1[n]);
        } else {
            sg = inside ? sgi : Fend > 0.0 ? 1.0 : -1.0;
            for (size_t k = 0; k <= K; k++)
                gp[k] *= sg;
            gp[0] -= w->fmax;
            g0 = gp[0];
            g1 = sg * (inside ? gthi : Fend) - w->fmax;
        }
        double tau = thi;
        if (w->phase == STICKSLIP_STICK && g0 >= 0.0) {
            tau = 0.0; /* at the holding limit already */
        } else if (g1 != 0.0) {
            int st = poly_root(gp, K, 0.0, thi, g0, g1, 64.0 * DBL_EPSILON * rem, &tau);
            if (st != RFBI_OK)
                return st;
        }
        w->eslope_ok = 0;
        /* the state at the event, this segment cut there: forward from its
           start or back from its end, whichever is nearer */
        if (tau <= rem - tau)
            series_eval(w, i, tau, x1);
        else
            series_eval_at(w, i, 1, tau - rem, x1);
        g->len = tau;
        segment_close(w, i);
        w->x = w->segx + 2 * (i + 1) * ns; /* the next segment's start */
        memcpy(w->x, x1, ns * sizeof *x1);
        w->t += tau;
        done += tau;
        const double at = a0 + s * done;
        w->transitions++;
        w->t_event = w->t;
        w->q0_event = w->x[0];
        if (w->phase == STICKSLIP_SLIP) {
            w->x[n] = 0.0;
            const double F = holding(w, w->x, at);
            if (fabs(F) <= w->fmax) {
                w->phase = STICKSLIP_STICK;
                w->dir = 0;
                w->F = F;
            } else {
                w->dir = F > 0.0 ? 1 : -1;
                w->F = w->fmax * (double)w->dir;
            }
        } else {
            w->phase = STICKSLIP_SLIP;
            w->dir = (int)sg;
            w->F = w->fmax * sg;
            w->slips++;
        }
        if (!(done < h)) { /* the event at the step's end */
            w->t = (double)++w->steps * h;
            return RFBI_OK;
        }
    }
}

size_t stickslip_segments(const stickslip *w, const stickslip_segment **seg)
{
    *seg = w->seg;
    return w->nseg;
}

void stickslip_get(const stickslip *w, stickslip_state *out)
{
    out->t = w->t;
    out->x = w->x;
    out->phase = w->phase;
    out->dir = w->dir;
    out->F = w->F;
    out->e_in = w->e_in;
    out->e_visc = w->e_visc;
    out->e_fric = w->e_fric;
    out->slip_time = w->slip_time;
    out->transitions = w->transitions;
    out->slips = w->slips;
    out->t_event = w->t_event;
    out->q0_event = w->q0_event;
}
