/*
 * stickslip_series.c — the in-step Taylor series of the stick-slip motion
 * (stickslip.h): its order, its recurrence, the map that gives every term
 * of a phase from the step's inputs in one product, its evaluation, and the
 * rows and series of the event functions (the base velocity while slipping,
 * the holding force while stuck) that the step finds its events on.
 */
#include "nonlinear/stickslip_impl.h"
#include "core/errors.h"
#include "core/linalg.h"
#include "core/poly.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* The least order K with (omega_max tau)^(K+1) / (K+1)! <= DBL_EPSILON /
   1024 (stickslip.h), at least 1. */
size_t stickslip_order_for(const stickslip *w, double tau)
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
int stickslip_series_map_build(stickslip *w)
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
    series_build(w, i, stickslip_order_for(w, w->seg[i].len));
    *K = w->series_K;
    return w->series;
}

/* x at tau from the base (end = 0: the start of segment i, tau >= 0; end = 1:
   its end, tau <= 0) on the series of the order |tau| needs. */
void stickslip_series_eval_at(stickslip *w, size_t i, int end, double tau, double *x)
{
    const size_t Kt = stickslip_order_for(w, fabs(tau));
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

void stickslip_series_eval(stickslip *w, size_t i, double tau, double *x)
{
  stickslip_series_eval_at(w, i, 0, tau, x);
}

void stickslip_eval(stickslip *w, size_t i, double tau, double *x) { stickslip_series_eval(w, i, tau, x); }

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
void stickslip_event_series(const stickslip *w, const stickslip_segment *g, double *p)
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
