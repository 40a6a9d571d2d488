/*
 * covariance.c — Lyapunov and quadrature routes to the response variances;
 * see covariance.h.
 */
#include "covariance.h"
#include "frf.h"
#include "linalg.h"
#include "rfbi.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One quadrature subinterval; tail intervals are in t, with f = F / t. */
typedef struct {
    double a, b;
    int tail;
    double score;   /* max over outputs of err_k / I_k, at the last round */
} quad_interval;

struct covariance_workspace {
    size_t n, ns, nq, cap;
    /* Lyapunov */
    double *T, *U;          /* [ns x ns] Schur form and vectors */
    double *P;              /* [ns x ns] U' P_ss U */
    double *X;              /* [ns x nf] U' P_sf U_f */
    double *W, *Y;          /* [nq x ns] L U and W P */
    double *wr, *wi, *bt, *ut;  /* [ns] */
    double *work;           /* dgees work */
    lapack_int lwork;
    lapack_logical *bwork;  /* [ns] */
    /* quadrature */
    frf_workspace *frf;
    double complex *H;      /* [nq] */
    double *fk, *gk;        /* [nq] K15 and G7 sums */
    double *vals, *errs;    /* [cap x nq] per-interval integral and error */
    quad_interval *iv;      /* [cap] */
    double *tot, *etot;     /* [nq] */
    double *brk;            /* [ns + 8] breakpoints */
};

void covariance_quad_opts_default(covariance_quad_opts *o)
{
    o->rtol = 1e-10;
    o->max_intervals = 20000;
}

void covariance_workspace_free(covariance_workspace *w)
{
    if (!w)
        return;
    free(w->T);
    free(w->U);
    free(w->P);
    free(w->X);
    free(w->W);
    free(w->Y);
    free(w->wr);
    free(w->wi);
    free(w->bt);
    free(w->ut);
    free(w->work);
    free(w->bwork);
    frf_workspace_free(w->frf);
    free(w->H);
    free(w->fk);
    free(w->gk);
    free(w->vals);
    free(w->errs);
    free(w->iv);
    free(w->tot);
    free(w->etot);
    free(w->brk);
    free(w);
}

int covariance_workspace_alloc(size_t n, size_t nq, size_t max_intervals,
                               covariance_workspace **out)
{
    if (!out || n == 0 || nq == 0)
        return RFBI_EINVAL;
    *out = NULL;
    if (max_intervals == 0) {
        covariance_quad_opts d;
        covariance_quad_opts_default(&d);
        max_intervals = d.max_intervals;
    }
    covariance_workspace *w = calloc(1, sizeof *w);
    if (!w)
        return RFBI_ENOMEM;
    const size_t ns = 2 * n;
    w->n = n;
    w->ns = ns;
    w->nq = nq;
    w->cap = max_intervals;
    w->T = malloc(ns * ns * sizeof(double));
    w->U = malloc(ns * ns * sizeof(double));
    w->P = malloc(ns * ns * sizeof(double));
    w->X = malloc(ns * SPECTRUM_NF * sizeof(double));
    w->W = malloc(nq * ns * sizeof(double));
    w->Y = malloc(nq * ns * sizeof(double));
    w->wr = malloc(ns * sizeof(double));
    w->wi = malloc(ns * sizeof(double));
    w->bt = malloc(ns * sizeof(double));
    w->ut = malloc(ns * sizeof(double));
    w->bwork = malloc(ns * sizeof(lapack_logical));
    w->H = malloc(nq * sizeof(double complex));
    w->fk = malloc(nq * sizeof(double));
    w->gk = malloc(nq * sizeof(double));
    w->vals = malloc(max_intervals * nq * sizeof(double));
    w->errs = malloc(max_intervals * nq * sizeof(double));
    w->iv = malloc(max_intervals * sizeof(quad_interval));
    w->tot = malloc(nq * sizeof(double));
    w->etot = malloc(nq * sizeof(double));
    w->brk = malloc((ns + 8) * sizeof(double));
    int st = RFBI_ENOMEM;
    if (!w->T || !w->U || !w->P || !w->X || !w->W || !w->Y || !w->wr || !w->wi || !w->bt ||
        !w->ut || !w->bwork || !w->H || !w->fk || !w->gk || !w->vals || !w->errs || !w->iv ||
        !w->tot || !w->etot || !w->brk)
        goto fail;
    st = frf_workspace_alloc(n, nq, &w->frf);
    if (st != RFBI_OK)
        goto fail;
    /* dgees workspace query */
    double q;
    lapack_int sdim;
    st = RFBI_ELAPACK;
    if (LAPACKE_dgees_work(LAPACK_COL_MAJOR, 'V', 'N', NULL, (lapack_int)ns, w->T,
                           (lapack_int)ns, &sdim, w->wr, w->wi, w->U, (lapack_int)ns, &q, -1,
                           w->bwork) != 0)
        goto fail;
    w->lwork = (lapack_int)q;
    if (w->lwork < (lapack_int)(3 * ns))
        w->lwork = (lapack_int)(3 * ns);
    st = RFBI_ENOMEM;
    w->work = malloc((size_t)w->lwork * sizeof(double));
    if (!w->work)
        goto fail;
    *out = w;
    return RFBI_OK;
fail:
    covariance_workspace_free(w);
    return st;
}

/* Real Schur form of mdl->A into w->T, w->U; fails unless asymptotically stable. */
static int schur_structure(covariance_workspace *w, const model *mdl, char jobvs)
{
    const size_t ns = mdl->ns;
    memcpy(w->T, mdl->A, ns * ns * sizeof(double));
    lapack_int sdim = 0;
    lapack_int info = LAPACKE_dgees_work(LAPACK_COL_MAJOR, jobvs, 'N', NULL, (lapack_int)ns,
                                         w->T, (lapack_int)ns, &sdim, w->wr, w->wi, w->U,
                                         (lapack_int)ns, w->work, w->lwork, w->bwork);
    if (info != 0)
        return RFBI_ELAPACK;
    for (size_t i = 0; i < ns; i++)
        if (!(w->wr[i] < 0.0))
            return RFBI_EUNSTABLE;
    return RFBI_OK;
}

/* The transformed covariances w->P (structure) and w->X (cross, nf > 0). */
static int lyapunov_solve(covariance_workspace *w, const model *mdl, const spectrum_filter *f)
{
    const size_t ns = mdl->ns, nf = f->nf;
    int st = schur_structure(w, mdl, 'V');
    if (st != RFBI_OK)
        return st;
    for (size_t i = 0; i < ns; i++) {
        double s = 0.0;
        for (size_t l = 0; l < ns; l++)
            s += w->U[l + i * ns] * mdl->b[l];
        w->bt[i] = s;
    }
    if (nf == 0) {
        for (size_t j = 0; j < ns; j++)
            for (size_t i = 0; i < ns; i++)
                w->P[i + j * ns] = -f->q * w->bt[i] * w->bt[j];
    } else {
        /* T X + X T_f' = -bt pt' */
        for (size_t j = 0; j < nf; j++)
            for (size_t i = 0; i < ns; i++)
                w->X[i + j * ns] = -w->bt[i] * f->pt[j];
        st = linalg_sylvester_schur(ns, nf, w->T, f->T, w->X);
        if (st != RFBI_OK)
            return st;
        for (size_t i = 0; i < ns; i++) {
            double s = 0.0;
            for (size_t l = 0; l < nf; l++)
                s += w->X[i + l * ns] * f->ct[l];
            w->ut[i] = s;
        }
        for (size_t j = 0; j < ns; j++)
            for (size_t i = 0; i < ns; i++)
                w->P[i + j * ns] = -(w->bt[i] * w->ut[j] + w->ut[i] * w->bt[j]);
    }
    return linalg_sylvester_schur(ns, ns, w->T, w->T, w->P);
}

int covariance_lyapunov(covariance_workspace *w, const model *mdl, const spectrum_filter *f,
                        double *var)
{
    if (!w || !mdl || !f || !var || mdl->n > w->n || mdl->nq > w->nq)
        return RFBI_EINVAL;
    int st = lyapunov_solve(w, mdl, f);
    if (st != RFBI_OK)
        return st;
    const size_t ns = mdl->ns, nq = mdl->nq;
    /* W = L U; Y = W P; var_k = sum_j Y_kj W_kj */
    linalg_matmul(nq, ns, ns, mdl->Lz, w->U, w->W);
    linalg_matmul(nq, ns, ns, w->W, w->P, w->Y);
    for (size_t k = 0; k < nq; k++)
        var[k] = 0.0;
    for (size_t j = 0; j < ns; j++)
        for (size_t k = 0; k < nq; k++)
            var[k] += w->Y[k + j * nq] * w->W[k + j * nq];
    for (size_t k = 0; k < nq; k++) {
        if (!isfinite(var[k]))
            return RFBI_ESING;
        if (var[k] < 0.0) /* only rounding can make it negative */
            var[k] = 0.0;
    }
    return RFBI_OK;
}

int covariance_lock_force(covariance_workspace *w, const model *fixed, double m_b,
                          const spectrum_filter *f, double *var)
{
    if (!w || !fixed || !f || !var || fixed->base != MODEL_BASE_FIXED || fixed->n > w->n ||
        !(m_b > 0.0))
        return RFBI_EINVAL;
    if (f->nf == 0) {
        *var = INFINITY;
        return RFBI_OK;
    }
    int st = lyapunov_solve(w, fixed, f);
    if (st != RFBI_OK)
        return st;
    const size_t ns = fixed->ns, nf = f->nf;
    double *lt = w->ut; /* l U */
    for (size_t i = 0; i < ns; i++) {
        double s = 0.0;
        for (size_t l = 0; l < ns; l++)
            s += fixed->lock_z[l] * w->U[l + i * ns];
        lt[i] = s;
    }
    double v = 0.0;
    for (size_t j = 0; j < ns; j++) {
        double s = 0.0;
        for (size_t i = 0; i < ns; i++)
            s += lt[i] * w->P[i + j * ns];
        v += s * lt[j];
    }
    double cross = 0.0;
    for (size_t j = 0; j < nf; j++) {
        double s = 0.0;
        for (size_t i = 0; i < ns; i++)
            s += lt[i] * w->X[i + j * ns];
        cross += s * f->ct[j];
    }
    v += 2.0 * m_b * cross + m_b * m_b * f->var_g;
    if (!isfinite(v))
        return RFBI_ESING;
    *var = v > 0.0 ? v : 0.0;
    return RFBI_OK;
}

/* ---- quadrature ---------------------------------------------------------- */

/* Gauss-Kronrod 15-point nodes (abscissae on [-1, 1], non-negative half)
   and weights; the 7-point Gauss rule uses the odd-indexed nodes. */
static const double xgk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
static const double wgk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double wg[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

typedef struct {
    covariance_workspace *w;
    const model *mdl;
    const spectrum_params *sp;
    double F;        /* tail start, Hz */
    size_t evals;
} quad_ctx;

/* Integrand vector at u (f = u, or f = F / u on the tail), times the Jacobian,
   accumulated as out[k] += weight * value. */
static int quad_point(quad_ctx *c, double u, int tail, double wk, double wgauss, double *fk,
                      double *gk)
{
    double f = tail ? c->F / u : u;
    double jac = tail ? c->F / (u * u) : 1.0;
    int st = frf_eval(c->w->frf, c->mdl, 2.0 * M_PI * f, c->w->H, NULL);
    if (st != RFBI_OK)
        return st;
    c->evals++;
    const double s = spectrum_phi(c->sp, f) * jac;
    for (size_t k = 0; k < c->mdl->nq; k++) {
        const double re = creal(c->w->H[k]), im = cimag(c->w->H[k]);
        const double g = (re * re + im * im) * s;
        fk[k] += wk * g;
        if (wgauss != 0.0)
            gk[k] += wgauss * g;
    }
    return RFBI_OK;
}

/* G7K15 on interval idx: fills vals/errs row idx. */
static int quad_rule(quad_ctx *c, size_t idx)
{
    covariance_workspace *w = c->w;
    const size_t nq = c->mdl->nq;
    const quad_interval *q = &w->iv[idx];
    const double mid = 0.5 * (q->a + q->b), half = 0.5 * (q->b - q->a);
    memset(w->fk, 0, nq * sizeof(double));
    memset(w->gk, 0, nq * sizeof(double));
    int st = quad_point(c, mid, q->tail, wgk[7], wg[3], w->fk, w->gk);
    for (size_t j = 0; j < 7 && st == RFBI_OK; j++) {
        const double gw = (j % 2 == 1) ? wg[j / 2] : 0.0;
        st = quad_point(c, mid - half * xgk[j], q->tail, wgk[j], gw, w->fk, w->gk);
        if (st == RFBI_OK)
            st = quad_point(c, mid + half * xgk[j], q->tail, wgk[j], gw, w->fk, w->gk);
    }
    if (st != RFBI_OK)
        return st;
    double *v = w->vals + idx * nq, *e = w->errs + idx * nq;
    for (size_t k = 0; k < nq; k++) {
        v[k] = w->fk[k] * half;
        e[k] = fabs(w->fk[k] - w->gk[k]) * half;
    }
    return RFBI_OK;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int covariance_quadrature(covariance_workspace *w, const model *mdl,
                          const spectrum_params *sp, const covariance_quad_opts *opts,
                          double *var, covariance_quad_info *info)
{
    if (!w || !mdl || !sp || !var || mdl->n > w->n || mdl->nq > w->nq ||
        spectrum_check(sp) != RFBI_OK)
        return RFBI_EINVAL;
    covariance_quad_opts o;
    covariance_quad_opts_default(&o);
    if (opts)
        o = *opts;
    if (!(o.rtol > 0.0) || o.max_intervals < 2)
        return RFBI_EINVAL;
    const size_t cap = o.max_intervals < w->cap ? o.max_intervals : w->cap;
    const size_t nq = mdl->nq, ns = mdl->ns;

    /* Breakpoints: the structure's natural frequencies |lambda| / 2 pi and the
       filter's corner frequencies. */
    int st = schur_structure(w, mdl, 'N');
    if (st != RFBI_OK)
        return st;
    size_t nb = 0;
    for (size_t i = 0; i < ns; i++)
        w->brk[nb++] = hypot(w->wr[i], w->wi[i]) / (2.0 * M_PI);
    if (sp->kind == SPECTRUM_CP) {
        w->brk[nb++] = sp->fg;
        w->brk[nb++] = sp->fc;
        w->brk[nb++] = sp->fm;
    }
    qsort(w->brk, nb, sizeof(double), cmp_double);
    size_t m = 0;
    for (size_t i = 0; i < nb; i++)
        if (w->brk[i] > 0.0 && (m == 0 || w->brk[i] > w->brk[m - 1] * (1.0 + 64 * DBL_EPSILON)))
            w->brk[m++] = w->brk[i];
    if (m == 0)
        return RFBI_EINVAL;
    quad_ctx c = {w, mdl, sp, 2.0 * w->brk[m - 1], 0};
    size_t ni = 0;
    double a = 0.0;
    for (size_t i = 0; i <= m; i++) {
        double b = i < m ? w->brk[i] : c.F;
        w->iv[ni++] = (quad_interval){a, b, 0, 0.0};
        a = b;
    }
    w->iv[ni++] = (quad_interval){0.0, 1.0, 1, 0.0};
    if (ni > cap)
        return RFBI_ENOCONV;
    for (size_t i = 0; i < ni; i++)
        if ((st = quad_rule(&c, i)) != RFBI_OK)
            return st;

    double worst = INFINITY;
    for (;;) {
        memset(w->tot, 0, nq * sizeof(double));
        memset(w->etot, 0, nq * sizeof(double));
        for (size_t i = 0; i < ni; i++)
            for (size_t k = 0; k < nq; k++) {
                w->tot[k] += w->vals[i * nq + k];
                w->etot[k] += w->errs[i * nq + k];
            }
        worst = 0.0;
        for (size_t k = 0; k < nq; k++) {
            double r = w->tot[k] > 0.0 ? w->etot[k] / w->tot[k] : (w->etot[k] > 0.0 ? INFINITY : 0.0);
            if (r > worst)
                worst = r;
        }
        if (worst <= o.rtol)
            break;
        /* Bisect every interval whose score is within a factor 8 of the worst. */
        double smax = 0.0;
        for (size_t i = 0; i < ni; i++) {
            double s = 0.0;
            for (size_t k = 0; k < nq; k++) {
                double e = w->errs[i * nq + k];
                double r = w->tot[k] > 0.0 ? e / w->tot[k] : (e > 0.0 ? INFINITY : 0.0);
                if (r > s)
                    s = r;
            }
            w->iv[i].score = s;
            if (s > smax)
                smax = s;
        }
        const size_t nold = ni;
        for (size_t i = 0; i < nold; i++) {
            if (w->iv[i].score < smax / 8.0)
                continue;
            quad_interval *q = &w->iv[i];
            const double mid = 0.5 * (q->a + q->b);
            if (!(mid > q->a && mid < q->b))
                return RFBI_ENOCONV; /* interval exhausted at machine precision */
            if (ni >= cap)
                return RFBI_ENOCONV;
            w->iv[ni] = (quad_interval){mid, q->b, q->tail, 0.0};
            q->b = mid;
            if ((st = quad_rule(&c, i)) != RFBI_OK || (st = quad_rule(&c, ni)) != RFBI_OK)
                return st;
            ni++;
        }
    }
    for (size_t k = 0; k < nq; k++)
        var[k] = w->tot[k];
    if (info) {
        info->intervals = ni;
        info->evals = c.evals;
        info->rel_err = worst;
    }
    return RFBI_OK;
}
