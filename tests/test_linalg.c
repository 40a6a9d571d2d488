/*
 * test_linalg.c — the dense kernels: the product against a hand-computed
 * case, and the Schur-form Sylvester solve against a manufactured solution
 * (T X + X B' computed from a chosen X, then solved back), including 2x2
 * blocks (complex eigenvalue pairs) on both sides; the matrix exponential
 * against a damped rotation and a nilpotent block (closed forms); the small
 * product against the naive sum, bit for bit; the small LU solve against
 * LAPACK's dgesv (the same operations in the same order: equal bit for bit
 * under the reference BLAS this build uses, to 1e-13 relative under any
 * other), a singular matrix reported.
 */
#include "core/linalg.h"
#include "core/errors.h"
#include "testutil.h"

#include <float.h>
#include <lapacke.h>
#include <string.h>

/* A reproducible uniform(-1, 1) (a 64-bit LCG, Knuth's MMIX constants) */
static double lcg(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

static void test_the_small_lu_solve_is_lapacks_dgesv(void **state)
{
    (void)state;
    enum { nmax = 24 };
    unsigned long long seed = 20261215ULL;
    int identical = 1;
    for (size_t n = 1; n <= nmax; n++)
        for (int rep = 0; rep < 20; rep++) {
            double A[nmax * nmax], LU[nmax * nmax], b[nmax], x[nmax];
            for (size_t k = 0; k < n * n; k++)
                A[k] = lcg(&seed);
            for (size_t i = 0; i < n; i++)
                b[i] = lcg(&seed);
            /* a zero in the first column half the time: pivoting and the
               skipped updates are exercised */
            if (rep % 2 && n > 1)
                A[0] = 0.0;
            memcpy(LU, A, n * n * sizeof(double));
            memcpy(x, b, n * sizeof(double));
            size_t piv[nmax];
            assert_int_equal(linalg_lu_factor(n, LU, n, piv), RFBI_OK);
            linalg_lu_solve(n, LU, n, piv, x);
            lapack_int ip[nmax];
            double A2[nmax * nmax], x2[nmax];
            memcpy(A2, A, n * n * sizeof(double));
            memcpy(x2, b, n * sizeof(double));
            assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, A2, (lapack_int)n,
                                           ip, x2, (lapack_int)n),
                             0);
            double xn = 0.0;
            for (size_t i = 0; i < n; i++)
                xn = fmax(xn, fabs(x2[i]));
            for (size_t i = 0; i < n; i++) {
                identical &= x[i] == x2[i];
                /* random matrices of order <= 24 have condition numbers of
                   order 1e2..1e4: 1e-13 of the largest component is wide */
                assert_true(fabs(x[i] - x2[i]) <= 1e-13 * xn);
            }
            for (size_t k = 0; k < n; k++)
                assert_int_equal(piv[k] + 1, (size_t)ip[k]);
        }
    /* the build links reference LAPACK and BLAS (Makefile PKGS): the same
       operations in the same order give the same bits.  Under an optimised
       BLAS only the tolerance above would hold. */
    assert_true(identical);
}

static void test_a_singular_matrix_is_reported_by_the_small_lu(void **state)
{
    (void)state;
    /* rank 1: [1 2; 2 4] */
    double A[4] = {1, 2, 2, 4};
    size_t piv[2];
    assert_int_equal(linalg_lu_factor(2, A, 2, piv), RFBI_ESING);
    double Z[1] = {0.0};
    assert_int_equal(linalg_lu_factor(1, Z, 1, piv), RFBI_ESING);
}

static void test_the_product_of_two_small_matrices_is_exact(void **state)
{
    (void)state;
    /* A = [1 2; 3 4; 5 6] (3 x 2), B = [1 0 2; -1 1 0] (2 x 3), column-major */
    const double A[6] = {1, 3, 5, 2, 4, 6}, B[6] = {1, -1, 0, 1, 2, 0};
    const double want[9] = {-1, -1, -1, 2, 4, 6, 2, 6, 10};
    double C[9];
    linalg_matmul(3, 3, 2, A, B, C);
    for (size_t i = 0; i < 9; i++)
        assert_true(C[i] == want[i]);
}

static void test_the_sylvester_solve_recovers_a_manufactured_solution(void **state)
{
    (void)state;
    enum { m = 4, n = 3 };
    /* T: quasi-triangular with a 2x2 block (eigenvalues -1 +- 2i) then -3, -0.5 */
    const double T[m * m] = {-1, -2, 0, 0, 2, -1, 0, 0, 0.3, 0.1, -3, 0, -0.2, 0.4, 0.7, -0.5};
    /* B: a 2x2 block (-2 +- 1i) then -4 */
    const double B[n * n] = {-2, -1, 0, 1, -2, 0, 0.5, -0.3, -4};
    double X[m * n], C[m * n], TX[m * n], Bt[n * n], XBt[m * n];
    for (size_t i = 0; i < m * n; i++)
        X[i] = sin(1.0 + (double)i);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            Bt[i + j * n] = B[j + i * n];
    linalg_matmul(m, n, m, T, X, TX);
    linalg_matmul(m, n, n, X, Bt, XBt);
    for (size_t i = 0; i < m * n; i++)
        C[i] = TX[i] + XBt[i];
    assert_int_equal(linalg_sylvester_schur(m, n, T, B, C), RFBI_OK);
    /* the operator is well conditioned (separation ~ 1): a few hundred eps */
    for (size_t i = 0; i < m * n; i++)
        assert_true(fabs(C[i] - X[i]) <= 256 * DBL_EPSILON);
}

/* A quasi-triangular n x n with complex pairs (-0.05 - 0.001 j +- (1 + j) i)
   and a coupling above the diagonal; deterministic. */
static void quasi_triangular(size_t n, double *T)
{
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            T[i + j * n] = i < j ? 0.05 * sin(1.0 + (double)(i + 7 * j)) : 0.0;
    for (size_t j = 0; j < n; j++)
        T[j + j * n] = -0.05 - 0.001 * (double)j;
    for (size_t j = 0; j + 1 < n; j += 2) {
        T[(j + 1) + j * n] = -(1.0 + (double)j);
        T[j + (j + 1) * n] = 1.0 + (double)j;
        T[(j + 1) + (j + 1) * n] = T[j + j * n];
    }
}

static void test_the_blocked_sylvester_solve_is_dtrsyls_to_rounding(void **state)
{
    (void)state;
    /* T X + X T' = C at n = 130 (blocked, dtrsyl3) against dtrsyl: the same
       solution to 1e-13 of its largest entry (dtrsyl3's
       blocks sum in another order), the residual of both below 1e-12 of
       C's scale; at n = 40 (below LINALG_SYLVESTER_BLOCKED) the same bits;
       and no workspace, or too little, is dtrsyl */
    const size_t sizes[2] = {130, 40};
    for (int t = 0; t < 2; t++) {
        const size_t n = sizes[t], nn = n * n;
        double *T = malloc(nn * sizeof *T), *C = malloc(nn * sizeof *C),
               *X1 = malloc(nn * sizeof *X1), *X2 = malloc(nn * sizeof *X2),
               *R = malloc(nn * sizeof *R), *Tt = malloc(nn * sizeof *Tt);
        quasi_triangular(n, T);
        for (size_t k = 0; k < nn; k++)
            C[k] = cos(0.3 + (double)k);
        memcpy(X1, C, nn * sizeof *C);
        memcpy(X2, C, nn * sizeof *C);
        const size_t lw = linalg_sylvester_work(n, n);
        assert_true(t == 0 ? lw > 0 : lw == 0);
        double *work = lw ? malloc(lw * sizeof *work) : NULL;
        assert_int_equal(linalg_sylvester_schur(n, n, T, T, X1), RFBI_OK);
        assert_int_equal(linalg_sylvester_schur_ws(n, n, T, T, X2, work, lw), RFBI_OK);
        double big = 0.0, diff = 0.0;
        for (size_t k = 0; k < nn; k++) {
            big = fmax(big, fabs(X1[k]));
            diff = fmax(diff, fabs(X1[k] - X2[k]));
        }
        if (t == 0)
            assert_true(diff <= 1e-13 * big);
        else
            assert_memory_equal(X1, X2, nn * sizeof *X1);
        /* residual of the blocked solve: T X + X T' - C */
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < n; j++)
                Tt[i + j * n] = T[j + i * n];
        linalg_matmul(n, n, n, T, X2, R);
        linalg_matmul(n, n, n, X2, Tt, X1);
        double res = 0.0;
        for (size_t k = 0; k < nn; k++)
            res = fmax(res, fabs(R[k] + X1[k] - C[k]));
        assert_true(res <= 1e-12);
        if (t == 0) {
            /* too little workspace: dtrsyl, bit for bit */
            memcpy(X1, C, nn * sizeof *C);
            memcpy(X2, C, nn * sizeof *C);
            assert_int_equal(linalg_sylvester_schur(n, n, T, T, X1), RFBI_OK);
            assert_int_equal(linalg_sylvester_schur_ws(n, n, T, T, X2, work, lw - 1), RFBI_OK);
            assert_memory_equal(X1, X2, nn * sizeof *X1);
        }
        free(work);
        free(T);
        free(C);
        free(X1);
        free(X2);
        free(R);
        free(Tt);
    }
}

static void test_a_singular_sylvester_equation_is_reported(void **state)
{
    (void)state;
    /* T = [1], B = [-1]: T + (-1) = 0 for every X */
    const double T[1] = {1.0}, B[1] = {-1.0};
    double C[1] = {1.0};
    assert_int_equal(linalg_sylvester_schur(1, 1, T, B, C), RFBI_ESING);
}

static void test_the_exponential_of_a_damped_rotation_is_its_closed_form(void **state)
{
    (void)state;
    /* A = [-a w; -w -a] t: e^A = e^(-a t) [cos wt  sin wt; -sin wt  cos wt];
       a norm of 40 takes 7 squarings; tolerance 100 eps of the norm of e^A
       (scaling and squaring loses about log2 of the squarings' growth) */
    const double a = 0.3, w = 40.0, t = 1.0;
    double A[4] = {-a * t, -w * t, w * t, -a * t}, E[4], work[8];
    assert_int_equal(linalg_expm(2, A, E, work), RFBI_OK);
    const double e = exp(-a * t), c = e * cos(w * t), s = e * sin(w * t);
    const double want[4] = {c, -s, s, c};
    for (int i = 0; i < 4; i++)
        if (!(fabs(E[i] - want[i]) <= 100.0 * DBL_EPSILON * e))
            fail_msg("E[%d] = %.17g, closed form %.17g", i, E[i], want[i]);
    /* a nilpotent block: e^N = I + N + N^2 / 2 exactly */
    double N[9] = {0, 0, 0, 1, 0, 0, 2, 3, 0}, F[9], wk[18];
    assert_int_equal(linalg_expm(3, N, F, wk), RFBI_OK);
    const double nf[9] = {1, 0, 0, 1, 1, 0, 3.5, 3, 1};
    for (int i = 0; i < 9; i++)
        assert_true(fabs(F[i] - nf[i]) <= 4.0 * DBL_EPSILON * 4.0);
    double bad[1] = {NAN}, eb[1], wb[2];
    assert_int_equal(linalg_expm(1, bad, eb, wb), RFBI_EINVAL);
}

/* The linalg_gemv family against the naive loops, bit for bit, on the
   instruction set linalg_simd has chosen. */
static void products_are_the_plain_sums(void)
{
    /* every row count from 1 to 31 (the blocks of twelve, eight, six and
       four, and the rows left over) and column counts 1 to 15: linalg_gemv,
       linalg_gemv_from (also in place, y = e), linalg_gemv_scale (with and
       without e) and linalg_gemv_top (the top m rows of the 31-row matrix)
       against the naive loops, bit for bit; the entries span
       seven orders of magnitude and both signs, so a changed order of
       summation would show */
    enum { MX = 31, KX = 15 };
    double A[MX * KX], x[KX], e[MX], y[MX], z[MX];
    for (int i = 0; i < MX * KX; i++)
        A[i] = sin(1.0 + i) * (i % 3 ? 1.0 : 1e-7);
    for (int j = 0; j < KX; j++)
        x[j] = cos(0.5 + j) * (j % 2 ? 1e3 : 1.0);
    for (int i = 0; i < MX; i++)
        e[i] = sin(0.25 + 3.0 * i) * 1e2;
    for (size_t m = 1; m <= MX; m++)
        for (size_t k = 1; k <= KX; k++) {
            const double f = 1.0 / (double)(m + k);
            for (int variant = 0; variant < 6; variant++) {
                const size_t ld = variant == 5 ? MX : m;
                if (variant == 0)
                    linalg_gemv(m, k, A, x, y);
                else if (variant == 1)
                    linalg_gemv_from(m, k, A, x, e, y);
                else if (variant == 2) {
                    memcpy(y, e, m * sizeof *y);
                    linalg_gemv_from(m, k, A, x, y, y);
                } else if (variant < 5)
                    linalg_gemv_scale(m, k, A, x, variant == 3 ? e : NULL, f, y);
                else
                    linalg_gemv_top(m, k, MX, A, x, y);
                for (size_t r = 0; r < m; r++) {
                    double s = variant == 1 || variant == 2 ? e[r] : 0.0;
                    for (size_t j = 0; j < k; j++)
                        s += A[r + ld * j] * x[j];
                    if (variant == 3)
                        s = (s + e[r]) * f;
                    else if (variant == 4)
                        s = s * f;
                    z[r] = s;
                }
                assert_memory_equal(y, z, m * sizeof *y);
            }
        }
}

static void test_the_small_products_are_the_plain_sums_in_column_order(void **state)
{
    (void)state;
    print_message("linalg_simd: %s\n", linalg_simd() == LINALG_SIMD_AVX2 ? "AVX2" : "baseline");
    products_are_the_plain_sums();
}

static void test_the_baseline_products_are_the_same_sums_as_the_avx2_ones(void **state)
{
    (void)state;
    /* where the processor has AVX2 it is the choice, and both kernels give
       the naive loops' bits; where it lacks it, AVX2 is refused */
    const int had = linalg_simd();
#if defined(__x86_64__) && defined(__GNUC__)
    assert_int_equal(had, __builtin_cpu_supports("avx2") ? LINALG_SIMD_AVX2 : LINALG_SIMD_BASE);
#endif
    assert_int_equal(linalg_simd_set(LINALG_SIMD_BASE), RFBI_OK);
    assert_int_equal(linalg_simd(), LINALG_SIMD_BASE);
    products_are_the_plain_sums();
    if (had == LINALG_SIMD_AVX2) {
        assert_int_equal(linalg_simd_set(LINALG_SIMD_AVX2), RFBI_OK);
        products_are_the_plain_sums();
    } else {
        assert_int_equal(linalg_simd_set(LINALG_SIMD_AVX2), RFBI_EINVAL);
        print_message("no AVX2 here: the baseline kernels alone were compared\n");
    }
    assert_int_equal(linalg_simd_set(7), RFBI_EINVAL);
    assert_int_equal(linalg_simd(), had);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_the_product_of_two_small_matrices_is_exact),
        cmocka_unit_test(test_the_sylvester_solve_recovers_a_manufactured_solution),
        cmocka_unit_test(test_the_blocked_sylvester_solve_is_dtrsyls_to_rounding),
        cmocka_unit_test(test_a_singular_sylvester_equation_is_reported),
        cmocka_unit_test(test_the_exponential_of_a_damped_rotation_is_its_closed_form),
        cmocka_unit_test(test_the_small_products_are_the_plain_sums_in_column_order),
        cmocka_unit_test(test_the_baseline_products_are_the_same_sums_as_the_avx2_ones),
        cmocka_unit_test(test_the_small_lu_solve_is_lapacks_dgesv),
        cmocka_unit_test(test_a_singular_matrix_is_reported_by_the_small_lu),
    };
    return cmocka_run_group_tests_name("linalg", tests, NULL, NULL);
}
