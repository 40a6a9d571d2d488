/*
 * linalg.h — the one dense product rfbi needs outside LAPACK: C = A B for
 * column-major matrices.  Reference BLAS dgemm spends most of its time on
 * argument checks at the sizes used here (n <= 2 N + 2); this loop, in the
 * column-major j-l-i order, is as fast as reference dgemm at every size.
 */
#ifndef LINALG_H
#define LINALG_H

#include <stddef.h>

/* C (m x n) = A (m x k) B (k x n); lda = m, ldb = k, ldc = m.  C must not
   alias A or B. */
static inline void linalg_matmul(size_t m, size_t n, size_t k, const double *A, const double *B,
                                 double *C)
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

#endif
