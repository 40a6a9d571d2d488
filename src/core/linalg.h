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
 * y (m) = A (m x k, column-major) x (k), y not aliasing A or x: twelve,
 * eight, six or four rows (then one) at a time, each row's sum in registers
 * over the columns in order (so the sum is the plain left-to-right one,
 * whatever m).  For the small products inside the time steppers, where the
 * column-by-column update of y is bound by its store-to-load latency.
 * Never fails.
 */
void linalg_gemv(size_t m, size_t k, const double *A, const double *x, double *y);

/*
 * linalg_gemv on the top m rows of a column-major matrix of leading
 * dimension ld >= m (column j at A + j ld): the same sums, so the same bits
 * as linalg_gemv on those rows copied out.  For the first terms of a
 * series whose coefficients are stacked in A's rows.  Never fails.
 */
void linalg_gemv_top(size_t m, size_t k, size_t ld, const double *A, const double *x, double *y);

/*
 * y (m) = e + A x, each row's sum starting from e_i and adding the columns
 * in order: y_i = ((e_i + A_i0 x_0) + A_i1 x_1) + ...  (the order of a loop
 * that starts from a known part and adds a row's products).  y may alias e,
 * not A or x.  Never fails.
 */
void linalg_gemv_from(size_t m, size_t k, const double *A, const double *x, const double *e,
                      double *y);

/*
 * y (m) = (A x + e) f: each row's sum as linalg_gemv's, then e_i added (e
 * NULL: nothing), then multiplied by f, in one pass — the same bits as
 * linalg_gemv followed by the add and the product, without the second
 * pass's stores and loads.  For a Taylor series' next term,
 * c_k = (A c_{k-1} + forcing) (1/k).  y must not alias A, x or e.  Never
 * fails.
 */
void linalg_gemv_scale(size_t m, size_t k, const double *A, const double *x, const double *e,
                       double f, double *y);

/*
 * The linalg_gemv family's instruction set, chosen at start-up: AVX2 on an
 * x86-64 processor that has it, else the baseline (SSE2 on x86-64).  Both
 * run the same loops, each element's products and sums in the same order,
 * so they give the same bits; AVX2 takes fewer instructions.
 * linalg_simd_set(LINALG_SIMD_BASE) keeps to the baseline (for the tests
 * that compare the two; call it before other threads start).  Errors:
 * RFBI_EINVAL (an unknown choice, or AVX2 where the processor lacks it).
 */
enum { LINALG_SIMD_BASE = 0, LINALG_SIMD_AVX2 = 1 };
int linalg_simd(void);
int linalg_simd_set(int simd);

/*
 * Solve T X + X B' = C in place (C is m x n, leading dimension m) for
 * quasi-triangular real Schur forms T (m x m) and B (n x n), by
 * LAPACKE_dtrsyl; the scale LAPACK applies against overflow is divided out.
 * Golub & Van Loan, Matrix Computations, 4th ed., Alg. 7.6.2.
 * Errors: RFBI_ESING (T and -B have close eigenvalues: the equation is
 * singular or nearly so), RFBI_ELAPACK.
 */
int linalg_sylvester_schur(size_t m, size_t n, const double *T, const double *B, double *C);

/* Above this order in both m and n, linalg_sylvester_schur_ws takes
   LAPACK's blocked dtrsyl3; at and below it, dtrsyl (the same bits as
   before: dtrsyl3's blocks begin to differ from dtrsyl near order 60). */
#define LINALG_SYLVESTER_BLOCKED 64

/*
 * The doubles of workspace linalg_sylvester_schur_ws asks for an m x n
 * problem (dtrsyl3's integer and scale workspaces, by its own query); 0
 * when the problem goes to dtrsyl, or the query fails.  Never fails.
 */
size_t linalg_sylvester_work(size_t m, size_t n);

/*
 * linalg_sylvester_schur, by LAPACK's blocked dtrsyl3 above
 * LINALG_SYLVESTER_BLOCKED (level-3 products: at m = n = 1002 it takes 0.45 s
 * where dtrsyl takes 1.27 s, both on reference BLAS; they agree to 1e-14)
 * when work holds lwork >= linalg_sylvester_work(m, n) doubles (the
 * caller's, so that a solve in a loop never allocates); otherwise, or for
 * NULL work, by dtrsyl.  Errors: those of linalg_sylvester_schur.
 */
int linalg_sylvester_schur_ws(size_t m, size_t n, const double *T, const double *B, double *C,
                              double *work, size_t lwork);

/*
 * LU factorisation with partial pivoting, P A = L U, of an n x n A in place
 * (leading dimension lda): the operations of reference LAPACK's dgetrf at
 * these sizes (its recursive dgetrf2 does the same products in the same
 * order: the first largest |pivot|, the column scaled by the pivot's
 * reciprocal, rank-one updates in pivot order), without its per-call
 * overhead, which dominates below n = 16.  piv[k] is the row swapped with
 * row k.  For the small solves called once per block and configuration.
 * Errors: RFBI_ESING (an exactly zero pivot, as dgetrf's info > 0).
 */
int linalg_lu_factor(size_t n, double *A, size_t lda, size_t *piv);

/* b <- A^-1 b from linalg_lu_factor's A and piv (as dgetrs: the swaps, then
   forward and back substitution column by column).  Never fails. */
void linalg_lu_solve(size_t n, const double *LU, size_t lda, const size_t *piv, double *b);

/*
 * A <- A^-1 for a symmetric positive definite n x n A (Cholesky, LAPACK
 * dpotrf and dpotri; both triangles filled).  Errors: RFBI_ESING (not
 * positive definite), RFBI_ELAPACK.
 */
int linalg_spd_inverse(size_t n, double *A);

/*
 * E = e^A for an n x n A (column-major), by scaling and squaring
 * (Moler & Van Loan, SIAM Review 45, 2003, "Nineteen dubious ways",
 * methods 3 and 1): A / 2^s with s the least making its 1-norm <= 1/2, the
 * Taylor series of that summed until a term adds less than DBL_EPSILON / 4
 * of the sum's norm (the remainder is then below the last term: the terms
 * fall at least by half each), then squared s times.  work: 2 n^2 doubles.
 * Errors: RFBI_EINVAL (A not finite, or its norm above 2^1000),
 * RFBI_ENOCONV (the series needs more than 40 terms: cannot happen for a
 * finite A).
 */
int linalg_expm(size_t n, const double *A, double *E, double *work);

#endif
