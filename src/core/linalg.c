/*
 * linalg.c — dense kernels; see linalg.h.
 */
#include "core/linalg.h"
#include "core/errors.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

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

void linalg_gemv(size_t m, size_t k, const double *A, const double *x, double *y)
{
    size_t r = 0;
    for (; r + 4 <= m; r += 4) {
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
        const double *a = A + r;
        for (size_t j = 0; j < k; j++, a += m) {
            const double v = x[j];
            s0 += a[0] * v;
            s1 += a[1] * v;
            s2 += a[2] * v;
            s3 += a[3] * v;
        }
        y[r] = s0;
        y[r + 1] = s1;
        y[r + 2] = s2;
        y[r + 3] = s3;
    }
    for (; r < m; r++) {
        double s0 = 0.0;
        for (size_t j = 0; j < k; j++)
            s0 += A[r + j * m] * x[j];
        y[r] = s0;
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

/* the 1-norm (largest column sum) of an n x n matrix */
static double norm1(size_t n, const double *A)
{
    double m = 0.0;
    for (size_t j = 0; j < n; j++) {
        double c = 0.0;
        for (size_t i = 0; i < n; i++)
            c += fabs(A[i + j * n]);
        m = c <= m ? m : c; /* a NaN column makes the norm NaN */
    }
    return m;
}

int linalg_expm(size_t n, const double *A, double *E, double *work)
{
    const double nrm = norm1(n, A);
    if (!(nrm <= ldexp(1.0, 1000)))
        return RFBI_EINVAL;
    int s = 0;
    while (ldexp(nrm, -s) > 0.5)
        s++;
    const double scale = ldexp(1.0, -s);
    double *term = work, *next = work + n * n;
    /* E = I + X, term = X, X = A / 2^s (A itself is read through scale) */
    for (size_t i = 0; i < n * n; i++) {
        term[i] = A[i] * scale;
        E[i] = term[i];
    }
    for (size_t i = 0; i < n; i++)
        E[i + i * n] += 1.0;
    int done = 0;
    for (int k = 2; k <= 40 && !done; k++) {
        /* next = X term / k */
        for (size_t j = 0; j < n; j++) {
            double *c = next + j * n;
            for (size_t i = 0; i < n; i++)
                c[i] = 0.0;
            for (size_t l = 0; l < n; l++) {
                const double b = term[l + j * n];
                if (b == 0.0)
                    continue;
                const double *a = A + l * n;
                for (size_t i = 0; i < n; i++)
                    c[i] += a[i] * b;
            }
            for (size_t i = 0; i < n; i++)
                c[i] *= scale / (double)k;
        }
        for (size_t i = 0; i < n * n; i++)
            E[i] += next[i];
        done = norm1(n, next) <= 0.25 * DBL_EPSILON * norm1(n, E);
        double *t = term;
        term = next;
        next = t;
    }
    if (!done)
        return RFBI_ENOCONV;
    for (int q = 0; q < s; q++) {
        linalg_matmul(n, n, n, E, E, work);
        memcpy(E, work, n * n * sizeof *E);
    }
    return RFBI_OK;
}
