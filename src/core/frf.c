/*
 * frf.c — complex frequency responses; see frf.h.
 */
#include "core/frf.h"
#include "core/errors.h"

#include <lapacke.h>
#include <stdlib.h>

struct frf_workspace {
    size_t n, nq;
    double complex *D;   /* [n x n] dynamic stiffness, factored in place */
    double complex *x;   /* [n] right-hand side, then Q */
    lapack_int *ipiv;    /* [n] */
};

int frf_workspace_alloc(size_t n, size_t nq, frf_workspace **out)
{
    if (!out || n == 0 || nq == 0)
        return RFBI_EINVAL;
    *out = NULL;
    frf_workspace *w = calloc(1, sizeof *w);
    if (!w)
        return RFBI_ENOMEM;
    w->n = n;
    w->nq = nq;
    w->D = malloc(n * n * sizeof *w->D);
    w->x = malloc(n * sizeof *w->x);
    w->ipiv = malloc(n * sizeof *w->ipiv);
    if (!w->D || !w->x || !w->ipiv) {
        frf_workspace_free(w);
        return RFBI_ENOMEM;
    }
    *out = w;
    return RFBI_OK;
}

void frf_workspace_free(frf_workspace *w)
{
    if (!w)
        return;
    free(w->D);
    free(w->x);
    free(w->ipiv);
    free(w);
}

int frf_eval(frf_workspace *w, const model *mdl, double omega, double complex *H,
             double complex *Q)
{
    if (!w || !mdl || !H || mdl->n > w->n || mdl->nq > w->nq || !mdl->have_matrices ||
        !(omega >= 0.0))
        return RFBI_EINVAL;
    const size_t n = mdl->n, nq = mdl->nq;
    const double w2 = omega * omega;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            size_t ij = i + j * n;
            w->D[ij] = (mdl->Ks[ij] - w2 * mdl->Ms[ij]) + I * (omega * mdl->Cs[ij]);
        }
    for (size_t i = 0; i < n; i++)
        w->x[i] = -mdl->r[i];
    lapack_int info = LAPACKE_zgesv_work(LAPACK_COL_MAJOR, (lapack_int)n, 1, w->D,
                                         (lapack_int)n, w->ipiv, w->x, (lapack_int)n);
    if (info < 0)
        return RFBI_ELAPACK;
    if (info > 0)
        return RFBI_ESING;
    for (size_t k = 0; k < nq; k++) {
        double complex h = 0.0;
        for (size_t j = 0; j < n; j++) {
            const double lq = mdl->L[k + j * nq], lv = mdl->L[k + (n + j) * nq];
            if (lq != 0.0 || lv != 0.0)
                h += (lq + I * omega * lv) * w->x[j];
        }
        H[k] = h;
    }
    if (Q)
        for (size_t i = 0; i < n; i++)
            Q[i] = w->x[i];
    return RFBI_OK;
}
