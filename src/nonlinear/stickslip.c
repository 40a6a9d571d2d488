/*
 * stickslip.c — the exact stick-slip stepper; see stickslip.h: the phases
 * (each one's exact step), the start, and the step with its events (stick,
 * slip, reversal) located on the in-step series of stickslip_series.c.
 */
#include "nonlinear/stickslip_impl.h"
#include "core/errors.h"
#include "core/linalg.h"
#include "core/poly.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>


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
        const size_t K = stickslip_order_for(w, h);
        w->K = K < 2 ? 2 : K;
    }
    for (int p = 0; p < 2 && st == RFBI_OK; p++)
        st = phase_step(w, p);
    if (st == RFBI_OK)
        st = stickslip_series_map_build(w);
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
        stickslip_series_eval(w, i, tau, y);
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
        if (w->nseg + 1 >= SEG_MAX) { /* more transitions in one step than can be real */
            for (size_t q = 0; q < ns; q++)
                if (!isfinite(w->x[q]))
                    return RFBI_EOVERFLOW; /* ... because the state overflowed */
            return RFBI_ENOCONV;
        }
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
            stickslip_series_eval(w, i, -done, in);
            in[ns] = a0;
            in[ns + 1] = a1;
            in[ns + 2] = (double)w->dir;
            linalg_gemv(ns, ns + 3, w->S[p], in, x1);
        } else {
            stickslip_series_eval(w, i, rem, x1);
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
                    stickslip_event_series(w, g, gp);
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
            stickslip_event_series(w, g, gp);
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
            stickslip_series_eval(w, i, tau, x1);
        else
            stickslip_series_eval_at(w, i, 1, tau - rem, x1);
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
