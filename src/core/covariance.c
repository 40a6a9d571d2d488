/*
 * covariance.c — the workspace, the Schur (Bartels-Stewart) route of the
 * Lyapunov equation and the locked base's force; see covariance.h.  The
 * modal route is in covariance_modal.c, the quadrature in covariance_quad.c.
 */
#include "core/covariance.h"
#include "core/covariance_ws.h"
#include "core/frf.h"
#include "core/linalg.h"
#include "core/errors.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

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
    free(w->swork);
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
    free(w->Kinv);
    free(w->B);
    free(w->bb);
    free(w->uu);
    free(w->vv);
    free(w->P0);
    free(w->Tm);
    free(w->rz);
    free(w->ipiv);
    free(w->ipivz);
    free(w->KF);
    free(w->Y0);
    free(w->Yl);
    free(w->Nm);
    free(w->keyB);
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
    w->lswork = linalg_sylvester_work(ns, ns);
    w->swork = w->lswork ? malloc(w->lswork * sizeof(double)) : NULL;
    w->H = malloc(nq * sizeof(double complex));
    w->fk = malloc(nq * sizeof(double));
    w->gk = malloc(nq * sizeof(double));
    w->vals = malloc(max_intervals * nq * sizeof(double));
    w->errs = malloc(max_intervals * nq * sizeof(double));
    w->iv = malloc(max_intervals * sizeof(quad_interval));
    w->tot = malloc(nq * sizeof(double));
    w->etot = malloc(nq * sizeof(double));
    w->brk = malloc((ns + 8) * sizeof(double));
    const size_t nb = n, nf = SPECTRUM_NF;
    w->nb = nb;
    w->Kinv = malloc(nb * nb * 16 * sizeof(double));
    w->B = malloc(nb * 4 * sizeof(double));
    w->bb = malloc(nb * 2 * sizeof(double));
    w->uu = malloc(nb * 2 * sizeof(double));
    w->vv = malloc(nb * 2 * sizeof(double));
    w->P0 = malloc(ns * ns * sizeof(double));
    w->Tm = malloc(ns * ns * sizeof(double));
    w->rz = malloc(ns * sizeof(double));
    w->ipiv = malloc(ns * sizeof(lapack_int));
    w->ipivz = malloc(ns * sizeof(size_t));
    w->KF = malloc(nb * 16 * nf * sizeof(double));
    w->Y0 = malloc(ns * nf * sizeof(double));
    w->Yl = malloc(nf * ns * nf * sizeof(double));
    w->Nm = malloc(5 * n * n * sizeof(double));
    w->keyB = malloc(4 * n * sizeof(double));
    int st = RFBI_ENOMEM;
    if (!w->T || !w->U || !w->P || !w->X || !w->W || !w->Y || !w->wr || !w->wi || !w->bt ||
        !w->ut || !w->bwork || (w->lswork && !w->swork) || !w->H || !w->fk || !w->gk || !w->vals ||
        !w->errs || !w->iv || !w->tot || !w->etot || !w->brk || !w->Kinv || !w->B || !w->bb ||
        !w->uu || !w->vv || !w->P0 || !w->Tm || !w->rz || !w->ipiv || !w->ipivz || !w->KF ||
        !w->Y0 || !w->Yl || !w->Nm || !w->keyB)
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

int covariance_schur_structure(covariance_workspace *w, const model *mdl, char jobvs)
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
    int st = covariance_schur_structure(w, mdl, 'V');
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
    return linalg_sylvester_schur_ws(ns, ns, w->T, w->T, w->P, w->swork, w->lswork);
}

int covariance_lyapunov_schur(covariance_workspace *w, const model *mdl,
                              const spectrum_filter *f, double *var)
{
    if (!w || !mdl || !f || !var || mdl->n > w->n || mdl->nq > w->nq || !mdl->have_matrices)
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

int covariance_lyapunov(covariance_workspace *w, model *mdl, const spectrum_filter *f,
                        double *var)
{
    if (mdl && mdl->damping == MODEL_DAMPING_MODAL) {
        int st = covariance_lyapunov_modal(w, mdl, f, var);
        /* an undamped block or a (nearly) singular reduced system: the
           Schur route needs neither, and tells a truly unstable system */
        if (st != RFBI_EUNSTABLE && st != RFBI_ESING)
            return st;
    }
    if (mdl) {
        int st = model_build_matrices(mdl);
        if (st != RFBI_OK)
            return st;
    }
    return covariance_lyapunov_schur(w, mdl, f, var);
}

/* Lock force by the modal route: F = m_b yg'' - sum_j gamma_j (w_j^2 eta_j +
   2 xi_j w_j eta_j'), so var = l P l' + 2 m_b l cv + m_b^2 var_g. */
static int lock_force_modal(covariance_workspace *w, const model *fixed, double m_b,
                            const spectrum_filter *f, double *var)
{
    int st = covariance_modal_solve(w, fixed, f);
    if (st != RFBI_OK)
        return st;
    const size_t N = fixed->N, ns = fixed->ns;
    double *l = w->rz;
    for (size_t j = 0; j < N; j++) {
        l[2 * j] = -fixed->gamma[j] * fixed->omega[j] * fixed->omega[j];
        l[2 * j + 1] = -fixed->gamma[j] * 2.0 * fixed->xi[j] * fixed->omega[j];
    }
    double v = 0.0, cross = 0.0;
    for (size_t k = 0; k < ns; k++) {
        double s = 0.0;
        for (size_t i = 0; i < ns; i++)
            s += l[i] * w->P[i + k * ns];
        v += s * l[k];
        cross += l[k] * w->ut[k];
    }
    v += 2.0 * m_b * cross + m_b * m_b * f->var_g;
    if (!isfinite(v))
        return RFBI_ESING;
    *var = v > 0.0 ? v : 0.0;
    return RFBI_OK;
}

int covariance_lock_force(covariance_workspace *w, model *fixed, double m_b,
                          const spectrum_filter *f, double *var)
{
    if (!w || !fixed || !f || !var || fixed->base != MODEL_BASE_FIXED || fixed->n > w->n ||
        !(m_b > 0.0))
        return RFBI_EINVAL;
    if (f->nf == 0) {
        *var = INFINITY;
        return RFBI_OK;
    }
    if (fixed->damping == MODEL_DAMPING_MODAL) {
        int sm = lock_force_modal(w, fixed, m_b, f, var);
        if (sm != RFBI_EUNSTABLE && sm != RFBI_ESING)
            return sm;
    }
    int st = model_build_matrices(fixed);
    if (st == RFBI_OK)
        st = lyapunov_solve(w, fixed, f);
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

