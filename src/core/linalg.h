/*
 * linalg.h — the dense kernels rfbi needs beside single LAPACK calls:
 * C = A B for column-major matrices, and the quasi-triangular Sylvester
 * solve of Bartels-Stewart with LAPACK's overflow scale undone.
 *
 * Reference BLAS dgemm spends most of its time on argument checks at the
 * sizes used here (n <= 2 N + 2); the plain j-l-i loop of linalg_matmul is as
 * fast as reference dgemm at every size we use.
 */
#ifndef LINALG_H
#define LINALG_H

#include <stddef.h>

/* C (m x n) = A (m x k) B (k x n); leading dimensions m, k, m.  C must not
   alias A or B.  Never fails. */
void linalg_matmul(size_t m, size_t n, size_t k, const double *A, const double *B, double *C);

/*
 * Solve T X + X B' = C in place (C is m x n, leading dimension m) for
 * quasi-triangular real Schur forms T (m x m) and B (n x n), by
 * LAPACKE_dtrsyl; the scale LAPACK applies against overflow is divided out.
 * Golub & Van Loan, Matrix Computations, 4th ed., Alg. 7.6.2.
 * Errors: RFBI_ESING (T and -B have close eigenvalues: the equation is
 * singular or nearly so), RFBI_ELAPACK.
 */
int linalg_sylvester_schur(size_t m, size_t n, const double *T, const double *B, double *C);

/*
 * A <- A^-1 for a symmetric positive definite n x n A (Cholesky, LAPACK
 * dpotrf and dpotri; both triangles filled).  Errors: RFBI_ESING (not
 * positive definite), RFBI_ELAPACK.
 */
int linalg_spd_inverse(size_t n, double *A);

#endif
