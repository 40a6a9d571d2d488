/*
 * linalg.c — dense kernels; see linalg.h.
 */
#include "core/linalg.h"
#include "core/errors.h"

#include <lapacke.h>

void linalg_matmul(size_t m, size_t n, size_t k, const double *A, const double *B, double *C)
{
    for (size_t j = 0; j < n; j++) {
        double *c = C + j * m;
        for (size_t i = 0; i < m; i++)
            c[i] = 0.0;
        for (size_t l = 0; l < k; l++) {
            const double b = B[l + j * k];
            if (b == 0.0)
                continue;
            const double *a = A + l * m;
            for (size_t i = 0; i < m; i++)
                c[i] += a[i] * b;
        }
    }
}

int linalg_sylvester_schur(size_t m, size_t n, const double *T, const double *B, double *C)
{
    double scale = 1.0;
    lapack_int info = LAPACKE_dtrsyl_work(LAPACK_COL_MAJOR, 'N', 'T', 1, (lapack_int)m,
                                          (lapack_int)n, T, (lapack_int)m, B, (lapack_int)n, C,
                                          (lapack_int)m, &scale);
    if (info < 0)
        return RFBI_ELAPACK;
    if (info > 0)
        return RFBI_ESING;
    if (scale != 1.0)
        for (size_t i = 0; i < m * n; i++)
            C[i] /= scale;
    return RFBI_OK;
}

int linalg_spd_inverse(size_t n, double *A)
{
    lapack_int info = LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n, A, (lapack_int)n);
    if (info == 0)
        info = LAPACKE_dpotri_work(LAPACK_COL_MAJOR, 'L', (lapack_int)n, A, (lapack_int)n);
    if (info > 0)
        return RFBI_ESING;
    if (info < 0)
        return RFBI_ELAPACK;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < j; i++)
            A[i + j * n] = A[j + i * n];
    return RFBI_OK;
}
