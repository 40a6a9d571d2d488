/*
 * timehist.c — stick-slip time integration; see timehist.h.
 */
#include "nonlinear/timehist.h"
#include "core/linalg.h"
#include "core/errors.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { SLIP = 0, STICK = 1 };

struct timehist_workspace {
    size_t n, m;        /* m = 2n + 3: q, v, and three energy integrals */
    double *Minv;       /* [n x n] */
    double *y, *y0, *yt, *k1, *k2, *k3, *k4, *tmp, *f;  /* [m] */
    double t;
    int mode, dir;      /* STICK, or SLIP in direction dir */
    double F;
    size_t transitions;
    size_t slips;       /* stick -> slip changes */
    double t_event, q0_event; /* the last located transition */
};

void timehist_workspace_free(timehist_workspace *w)
{
    if (!w)
        return;
    free(w->Minv);
    free(w->y);
    free(w->y0);
    free(w->yt);
    free(w->k1);
    free(w->k2);
    free(w->k3);
    free(w->k4);
    free(w->tmp);
    free(w->f);
    free(w);
}

int timehist_workspace_alloc(size_t n, timehist_workspace **out)
{
    if (!out || n == 0)
        return RFBI_EINVAL;
    *out = NULL;
    timehist_workspace *w = calloc(1, sizeof *w);
    if (!w)
        return RFBI_ENOMEM;
    w->n = n;
    w->m = 2 * n + 3;
    w->Minv = malloc(n * n * sizeof(double));
    double **v[] = {&w->y, &w->y0, &w->yt, &w->k1, &w->k2, &w->k3, &w->k4, &w->tmp, &w->f};
    int ok = w->Minv != NULL;
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        *v[i] = calloc(w->m, sizeof(double));
        ok = ok && *v[i];
    }
    if (!ok) {
        timehist_workspace_free(w);
        return RFBI_ENOMEM;
    }
    *out = w;
    return RFBI_OK;
}

/* Derivative of the extended state y = (q, v, E_in, E_visc, E_fric) in the
   given mode at ground acceleration ag; *F receives the friction force. */
static void deriv(timehist_workspace *w, const timehist_system *s, int mode, int dir, double ag,
                  const double *y, double *dy, double *F)
{
    const size_t n = w->n;
    const double *q = y, *v = y + n;
    double *f = w->f;
    for (size_t i = 0; i < n; i++) {
        double acc = -s->r[i] * ag;
        for (size_t j = 0; j < n; j++)
            acc -= s->C[i + j * n] * v[j] + s->K[i + j * n] * q[j];
        f[i] = acc;
    }
    double Fr;
    if (mode == STICK) {
        /* the force that keeps q_0'' = 0: (Minv f)_0 / Minv_00 */
        double mf0 = 0.0;
        for (size_t j = 0; j < n; j++)
            mf0 += w->Minv[j * n] * f[j];
        Fr = mf0 / w->Minv[0];
    } else {
        Fr = s->fmax * (double)dir;
    }
    f[0] -= Fr;
    double pin = 0.0, pvisc = 0.0;
    for (size_t i = 0; i < n; i++) {
        double a = 0.0;
        for (size_t j = 0; j < n; j++)
            a += w->Minv[i + j * n] * f[j];
        dy[i] = v[i];
        dy[n + i] = a;
        pin -= v[i] * s->r[i] * ag;
        double cv = 0.0;
        for (size_t j = 0; j < n; j++)
            cv += s->C[i + j * n] * v[j];
        pvisc += v[i] * cv;
    }
    if (mode == STICK) {
        dy[0] = 0.0;
        dy[n] = 0.0;
    }
    dy[2 * n] = pin;
    dy[2 * n + 1] = pvisc;
    dy[2 * n + 2] = Fr * v[0];
    *F = Fr;
}

/* One RK4 step of size h from y0 (ground ag(0) = a0, ag(h) = a1) into yt. */
static void rk4(timehist_workspace *w, const timehist_system *s, int mode, int dir, double h,
                double a0, double a1, const double *y0, double *yt)
{
    const size_t m = w->m;
    const double am = 0.5 * (a0 + a1);
    double F;
    deriv(w, s, mode, dir, a0, y0, w->k1, &F);
    for (size_t i = 0; i < m; i++)
        w->tmp[i] = y0[i] + 0.5 * h * w->k1[i];
    deriv(w, s, mode, dir, am, w->tmp, w->k2, &F);
    for (size_t i = 0; i < m; i++)
        w->tmp[i] = y0[i] + 0.5 * h * w->k2[i];
    deriv(w, s, mode, dir, am, w->tmp, w->k3, &F);
    for (size_t i = 0; i < m; i++)
        w->tmp[i] = y0[i] + h * w->k3[i];
    deriv(w, s, mode, dir, a1, w->tmp, w->k4, &F);
    for (size_t i = 0; i < m; i++)
        yt[i] = y0[i] + h / 6.0 * (w->k1[i] + 2.0 * w->k2[i] + 2.0 * w->k3[i] + w->k4[i]);
}

/* The holding force in state y at ground ag (the stick-mode F). */
static double holding_force(timehist_workspace *w, const timehist_system *s, double ag,
                            const double *y)
{
    double F;
    deriv(w, s, STICK, 0, ag, y, w->k4, &F);
    return F;
}

int timehist_start(timehist_workspace *w, const timehist_system *s, const double *q0,
                   const double *v0, double ag0)
{
    if (!w || !s || s->n != w->n || !s->M || !s->C || !s->K || !s->r || !(s->fmax >= 0.0))
        return RFBI_EINVAL;
    const size_t n = w->n;
    memcpy(w->Minv, s->M, n * n * sizeof(double));
    int st = linalg_spd_inverse(n, w->Minv);
    if (st != RFBI_OK)
        return st;
    memset(w->y, 0, w->m * sizeof(double));
    if (q0)
        memcpy(w->y, q0, n * sizeof(double));
    if (v0)
        memcpy(w->y + n, v0, n * sizeof(double));
    w->t = 0.0;
    w->transitions = w->slips = 0;
    w->t_event = w->q0_event = 0.0;
    const double F = holding_force(w, s, ag0, w->y);
    if (s->fmax > 0.0 && w->y[n] == 0.0 && fabs(F) <= s->fmax) {
        w->mode = STICK;
        w->dir = 0;
        w->F = F;
    } else {
        w->mode = SLIP;
        w->dir = w->y[n] != 0.0 ? (w->y[n] > 0.0 ? 1 : -1) : (F > 0.0 ? 1 : -1);
        w->F = s->fmax * (double)w->dir;
    }
    return RFBI_OK;
}

/* Illinois method for g(theta) = 0 on (lo, hi), g(lo) g(hi) < 0; evaluates
   by integrating from y0 over theta h into yt. */
typedef double (*event_fn)(timehist_workspace *w, const timehist_system *s, double theta,
                           double h, double a0, double a1);

static double ev_velocity(timehist_workspace *w, const timehist_system *s, double theta,
                          double h, double a0, double a1)
{
    const double at = a0 + theta * (a1 - a0);
    rk4(w, s, SLIP, w->dir, theta * h, a0, at, w->y0, w->yt);
    return w->yt[w->n];
}

static double ev_force(timehist_workspace *w, const timehist_system *s, double theta, double h,
                       double a0, double a1)
{
    const double at = a0 + theta * (a1 - a0);
    rk4(w, s, STICK, 0, theta * h, a0, at, w->y0, w->yt);
    return fabs(holding_force(w, s, at, w->yt)) - s->fmax;
}

static int locate(timehist_workspace *w, const timehist_system *s, event_fn g, double h,
                  double a0, double a1, double glo, double ghi, double *theta)
{
    double lo = 0.0, hi = 1.0;
    int side = 0;
    for (int it = 0; it < 200; it++) {
        double th = (lo * ghi - hi * glo) / (ghi - glo);
        if (!(th > lo && th < hi))
            th = 0.5 * (lo + hi);
        const double gt = g(w, s, th, h, a0, a1);
        if ((gt > 0.0) == (ghi > 0.0)) {
            hi = th;
            ghi = gt;
            if (side == -1)
                glo *= 0.5;
            side = -1;
        } else {
            lo = th;
            glo = gt;
            if (side == 1)
                ghi *= 0.5;
            side = 1;
        }
        if (hi - lo <= 64.0 * DBL_EPSILON || gt == 0.0) {
            *theta = hi;
            return RFBI_OK;
        }
    }
    return RFBI_ENOCONV;
}

/* Bookkeeping at a located transition: the time advanced by `done` (the
   state already integrated there), the rest of the step shortened, the
   ground acceleration now `at`. */
static void at_transition(timehist_workspace *w, double done, double *rem, double *a0, double at)
{
    w->t += done;
    *rem -= done;
    *a0 = at;
    w->transitions++;
    w->t_event = w->t;
    w->q0_event = w->y[0];
}

int timehist_step(timehist_workspace *w, const timehist_system *s, double h, double ag0,
                  double ag1)
{
    if (!w || !s || !(h > 0.0))
        return RFBI_EINVAL;
    const size_t n = w->n;
    double rem = h, a0 = ag0;
    for (int guard = 0; rem > 0.0; guard++) {
        if (guard > 64) { /* more transitions in one step than can be real */
            for (size_t q = 0; q < w->m; q++)
                if (!isfinite(w->y[q]))
                    return RFBI_EOVERFLOW; /* ... because the state overflowed */
            return RFBI_ENOCONV;
        }
        const double a1 = ag1;
        memcpy(w->y0, w->y, w->m * sizeof(double));
        if (s->fmax == 0.0) { /* linear: no events */
            rk4(w, s, SLIP, 0, rem, a0, a1, w->y0, w->y);
            w->t += rem;
            w->F = 0.0;
            return RFBI_OK;
        }
        if (w->mode == SLIP) {
            rk4(w, s, SLIP, w->dir, rem, a0, a1, w->y0, w->yt);
            const double vend = w->yt[n];
            if (vend * (double)w->dir > 0.0) {
                memcpy(w->y, w->yt, w->m * sizeof(double));
                w->t += rem;
                w->F = s->fmax * (double)w->dir;
                return RFBI_OK;
            }
            /* q_0' reaches zero inside the step */
            double th;
            int st = locate(w, s, ev_velocity, rem, a0, a1, w->y0[n], vend, &th);
            if (st != RFBI_OK)
                return st;
            const double at = a0 + th * (a1 - a0);
            rk4(w, s, SLIP, w->dir, th * rem, a0, at, w->y0, w->y);
            w->y[n] = 0.0;
            at_transition(w, th * rem, &rem, &a0, at);
            const double F = holding_force(w, s, at, w->y);
            if (fabs(F) <= s->fmax) {
                w->mode = STICK;
                w->dir = 0;
                w->F = F;
            } else {
                w->dir = F > 0.0 ? 1 : -1;
                w->F = s->fmax * (double)w->dir;
            }
            continue;
        }
        /* sticking */
        rk4(w, s, STICK, 0, rem, a0, a1, w->y0, w->yt);
        const double Fend = holding_force(w, s, a1, w->yt);
        if (fabs(Fend) <= s->fmax) {
            memcpy(w->y, w->yt, w->m * sizeof(double));
            w->t += rem;
            w->F = Fend;
            return RFBI_OK;
        }
        const double F0 = holding_force(w, s, a0, w->y0);
        double th;
        int st = locate(w, s, ev_force, rem, a0, a1, fabs(F0) - s->fmax, fabs(Fend) - s->fmax, &th);
        if (st != RFBI_OK)
            return st;
        const double at = a0 + th * (a1 - a0);
        rk4(w, s, STICK, 0, th * rem, a0, at, w->y0, w->y);
        const double F = holding_force(w, s, at, w->y);
        at_transition(w, th * rem, &rem, &a0, at);
        w->slips++;
        w->mode = SLIP;
        w->dir = F > 0.0 ? 1 : -1;
        w->F = s->fmax * (double)w->dir;
    }
    return RFBI_OK;
}

void timehist_get(const timehist_workspace *w, timehist_state *out)
{
    const size_t n = w->n;
    out->t = w->t;
    out->q = w->y;
    out->v = w->y + n;
    out->stuck = w->mode == STICK;
    out->F = w->F;
    out->e_in = w->y[2 * n];
    out->e_visc = w->y[2 * n + 1];
    out->e_fric = w->y[2 * n + 2];
    out->transitions = w->transitions;
    out->slips = w->slips;
    out->t_event = w->t_event;
    out->q0_event = w->q0_event;
}

void timehist_accel(timehist_workspace *w, const timehist_system *s, double ag, double *qdd)
{
    double F;
    deriv(w, s, w->mode, w->dir, ag, w->y, w->k4, &F);
    memcpy(qdd, w->k4 + w->n, w->n * sizeof(double));
}

void timehist_energy(const timehist_workspace *w, const timehist_system *s, double *kinetic,
                     double *strain)
{
    const size_t n = w->n;
    const double *q = w->y, *v = w->y + n;
    double ke = 0.0, se = 0.0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            ke += v[i] * s->M[i + j * n] * v[j];
            se += q[i] * s->K[i + j * n] * q[j];
        }
    *kinetic = 0.5 * ke;
    *strain = 0.5 * se;
}

int timehist_advance(timehist_workspace *w, const timehist_system *s, double dt,
                     size_t substeps, double ag0, double ag1)
{
    if (substeps < 1)
        return RFBI_EINVAL;
    const double h = dt / (double)substeps, d = ag1 - ag0;
    int st = RFBI_OK;
    for (size_t k = 0; k < substeps && st == RFBI_OK; k++) {
        const double a0 = ag0 + d * (double)k / (double)substeps;
        const double a1 = k + 1 == substeps ? ag1 : ag0 + d * (double)(k + 1) / (double)substeps;
        st = timehist_step(w, s, h, a0, a1);
    }
    return st;
}

int timehist_model_alloc(const model_params *p, int have_mu, double mu, model **out,
                         double *fmax)
{
    if (!p || !out || !fmax)
        return RFBI_EINVAL;
    model_params mp = *p;
    mp.xi_e = 0.0;
    *fmax = 0.0;
    int st = model_alloc(mp.n_stories, mp.base, out);
    if (st == RFBI_OK)
        st = model_build(*out, &mp);
    if (st != RFBI_OK) {
        model_free(*out);
        *out = NULL;
        return st;
    }
    if (have_mu && mp.base == MODEL_BASE_ISOLATED)
        *fmax = mu * (*out)->M_t * RFBI_G;
    return RFBI_OK;
}

double timehist_model_omega_max(const model *mdl)
{
    double wmax = mdl->Om[mdl->n - 1];
    if (mdl->base == MODEL_BASE_ISOLATED && mdl->omega[mdl->N - 1] > wmax)
        wmax = mdl->omega[mdl->N - 1];
    return wmax;
}
