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

/* The rows of y = A x for the linalg_gemv family: row r + i's sum starts
   from INIT(i) and adds A's columns left to right (column j at A + j ld:
   the m rows may be the top of a taller matrix); OUT(i, sum) writes it.
   Many rows at a time: independent sums keep the adder busy where a few
   wait on each other's latency (the compiler pairs them into vector
   operations).  Blocks of twelve, eight, six and four rows, then one: so
   the stepper's twelve-row and six-row products (nonlinear/stickslip.c,
   N = 5) are each one block, every sum in flight at once.  (Macros, so that
   each caller's INIT and OUT are compiled into the loops.) */
#define GEMV_T(i, INIT, OUT) s##i += a[i] * v;
#define GEMV_S(i, INIT, OUT) double s##i = INIT(i);
#define GEMV_O(i, INIT, OUT) OUT(i, s##i);
#define GEMV_BLOCK(B, EACH, INIT, OUT)                                         \
    for (; r + (B) <= m; r += (B)) {                                           \
        EACH(GEMV_S, INIT, OUT)                                                \
        const double *a = A + r;                                               \
        for (size_t j = 0; j < k; j++, a += ld) {                              \
            const double v = x[j];                                             \
            EACH(GEMV_T, INIT, OUT)                                            \
        }                                                                      \
        EACH(GEMV_O, INIT, OUT)                                                \
    }
#define GEMV_EACH4(F, P, Q) F(0, P, Q) F(1, P, Q) F(2, P, Q) F(3, P, Q)
#define GEMV_EACH6(F, P, Q) GEMV_EACH4(F, P, Q) F(4, P, Q) F(5, P, Q)
#define GEMV_EACH8(F, P, Q) GEMV_EACH6(F, P, Q) F(6, P, Q) F(7, P, Q)
#define GEMV_EACH12(F, P, Q) GEMV_EACH8(F, P, Q) F(8, P, Q) F(9, P, Q) F(10, P, Q) F(11, P, Q)
#define GEMV_ROWS(INIT, OUT)                                                   \
    do {                                                                       \
        size_t r = 0;                                                          \
        GEMV_BLOCK(12, GEMV_EACH12, INIT, OUT)                                 \
        GEMV_BLOCK(8, GEMV_EACH8, INIT, OUT)                                   \
        GEMV_BLOCK(6, GEMV_EACH6, INIT, OUT)                                   \
        GEMV_BLOCK(4, GEMV_EACH4, INIT, OUT)                                   \
        for (; r < m; r++) {                                                   \
            double s0 = INIT(0);                                               \
            for (size_t j = 0; j < k; j++)                                     \
                s0 += A[r + j * ld] * x[j];                                    \
            OUT(0, s0);                                                        \
        }                                                                      \
    } while (0)

#define GEMV_ZERO(i) 0.0
#define GEMV_FROM_E(i) e[r + (i)]
#define GEMV_PLAIN(i, v) (y[r + (i)] = (v))
#define GEMV_ADD_SCALE(i, v) (y[r + (i)] = ((v) + e[r + (i)]) * f)
#define GEMV_SCALE(i, v) (y[r + (i)] = (v) * f)

/* Each kernel of the family twice where the compiler can target x86-64's
   AVX2 (four doubles a vector, where the baseline has SSE2's two): the same
   loops, so the same operations on each element in the same order, hence
   the same bits (AVX2 brings no fused multiply-add, and -std=c11 contracts
   none); only fewer instructions.  linalg_simd picks one at run time. */
#define GEMV_KERNELS(SFX, ATTR)                                                \
    ATTR static void gemv_##SFX(size_t m, size_t k, size_t ld, const double *A, \
                                const double *x, double *y)                    \
    {                                                                          \
        GEMV_ROWS(GEMV_ZERO, GEMV_PLAIN);                                      \
    }                                                                          \
    ATTR static void gemv_from_##SFX(size_t m, size_t k, const double *A,     \
                                     const double *x, const double *e,        \
                                     double *y)                                \
    {                                                                          \
        const size_t ld = m;                                                   \
        GEMV_ROWS(GEMV_FROM_E, GEMV_PLAIN);                                    \
    }                                                                          \
    ATTR static void gemv_scale_##SFX(size_t m, size_t k, const double *A,    \
                                      const double *x, const double *e,       \
                                      double f, double *y)                     \
    {                                                                          \
        const size_t ld = m;                                                   \
        if (e)                                                                 \
            GEMV_ROWS(GEMV_ZERO, GEMV_ADD_SCALE);                              \
        else                                                                   \
            GEMV_ROWS(GEMV_ZERO, GEMV_SCALE);                                  \
    }

GEMV_KERNELS(base, )

#if defined(__x86_64__) && defined(__GNUC__)
#define LINALG_HAVE_AVX2 1
GEMV_KERNELS(avx2, __attribute__((target("avx2"))))

/* Whether the processor has AVX2 (and the system saves its registers),
   asked once, before main; the choice starts there, and linalg_simd_set
   may change it. */
static int have_avx2, use_avx2;

__attribute__((constructor)) static void simd_detect(void)
{
    __builtin_cpu_init();
    use_avx2 = have_avx2 = __builtin_cpu_supports("avx2") != 0;
}
#else
#define LINALG_HAVE_AVX2 0
static const int use_avx2 = 0;
/* (the names the dispatch below calls, never reached here) */
#define gemv_avx2 gemv_base
#define gemv_from_avx2 gemv_from_base
#define gemv_scale_avx2 gemv_scale_base
#endif

int linalg_simd(void) { return use_avx2 ? LINALG_SIMD_AVX2 : LINALG_SIMD_BASE; }

int linalg_simd_set(int simd)
{
    if (simd != LINALG_SIMD_BASE && simd != LINALG_SIMD_AVX2)
        return RFBI_EINVAL;
#if LINALG_HAVE_AVX2
    if (simd == LINALG_SIMD_AVX2 && !have_avx2)
        return RFBI_EINVAL;
    use_avx2 = simd == LINALG_SIMD_AVX2;
    return RFBI_OK;
#else
    return simd == LINALG_SIMD_BASE ? RFBI_OK : RFBI_EINVAL;
#endif
}

/* Each entry point: the kernel of the instruction set in use. */
void linalg_gemv_top(size_t m, size_t k, size_t ld, const double *A, const double *x, double *y)
{
    if (use_avx2)
        gemv_avx2(m, k, ld, A, x, y);
    else
        gemv_base(m, k, ld, A, x, y);
}

void linalg_gemv(size_t m, size_t k, const double *A, const double *x, double *y)
{
    linalg_gemv_top(m, k, m, A, x, y);
}

void linalg_gemv_from(size_t m, size_t k, const double *A, const double *x, const double *e,
                      double *y)
{
    if (use_avx2)
        gemv_from_avx2(m, k, A, x, e, y);
    else
        gemv_from_base(m, k, A, x, e, y);
}

void linalg_gemv_scale(size_t m, size_t k, const double *A, const double *x, const double *e,
                       double f, double *y)
{
    if (use_avx2)
        gemv_scale_avx2(m, k, A, x, e, f, y);
    else
        gemv_scale_base(m, k, A, x, e, f, y);
}

/* A dtrsyl or dtrsyl3 call's outcome: its info as a status, and C (count
   entries) with the scale LAPACK applied against overflow divided out. */
static int sylvester_done(lapack_int info, double scale, size_t count, double *C)
{
    if (info < 0)
        return RFBI_ELAPACK;
    if (info > 0)
        return RFBI_ESING;
    if (scale != 1.0)
        for (size_t i = 0; i < count; i++)
            C[i] /= scale;
    return RFBI_OK;
}

int linalg_sylvester_schur(size_t m, size_t n, const double *T, const double *B, double *C)
{
    double scale = 1.0;
    lapack_int info = LAPACKE_dtrsyl_work(LAPACK_COL_MAJOR, 'N', 'T', 1, (lapack_int)m,
                                          (lapack_int)n, T, (lapack_int)m, B, (lapack_int)n, C,
                                          (lapack_int)m, &scale);
    return sylvester_done(info, scale, m * n, C);
}

/* dtrsyl3's workspace for m x n: *liwork integers, a *rows x *cols scale
   matrix; 0 when the query fails. */
static int sylvester3_query(size_t m, size_t n, lapack_int *liwork, lapack_int *rows,
                            lapack_int *cols)
{
    lapack_int iw[2] = {0, 0};
    double sw[2] = {0.0, 0.0}, scale = 1.0;
    const lapack_int info = LAPACKE_dtrsyl3_work(LAPACK_COL_MAJOR, 'N', 'T', 1, (lapack_int)m,
                                                 (lapack_int)n, NULL, (lapack_int)m, NULL,
                                                 (lapack_int)n, NULL, (lapack_int)m, &scale, iw,
                                                 -1, sw, -1);
    *liwork = iw[0];
    *rows = (lapack_int)sw[0];
    *cols = (lapack_int)sw[1];
    return info == 0 && *liwork > 0 && *rows > 0 && *cols > 0;
}

/* The doubles that hold liwork lapack_ints, then a rows x cols matrix. */
static size_t sylvester3_doubles(lapack_int liwork, lapack_int rows, lapack_int cols)
{
    const size_t ints = ((size_t)liwork * sizeof(lapack_int) + sizeof(double) - 1) / sizeof(double);
    return ints + (size_t)rows * (size_t)cols;
}

size_t linalg_sylvester_work(size_t m, size_t n)
{
    lapack_int liwork, rows, cols;
    if (m <= LINALG_SYLVESTER_BLOCKED || n <= LINALG_SYLVESTER_BLOCKED ||
        !sylvester3_query(m, n, &liwork, &rows, &cols))
        return 0;
    return sylvester3_doubles(liwork, rows, cols);
}

int linalg_sylvester_schur_ws(size_t m, size_t n, const double *T, const double *B, double *C,
                              double *work, size_t lwork)
{
    lapack_int liwork, rows, cols;
    if (!work || m <= LINALG_SYLVESTER_BLOCKED || n <= LINALG_SYLVESTER_BLOCKED ||
        !sylvester3_query(m, n, &liwork, &rows, &cols))
        return linalg_sylvester_schur(m, n, T, B, C);
    const size_t need = sylvester3_doubles(liwork, rows, cols);
    if (need > lwork)
        return linalg_sylvester_schur(m, n, T, B, C);
    /* the integers first, the scale matrix after them */
    lapack_int *iwork = (lapack_int *)(void *)work;
    double *swork = work + (need - (size_t)rows * (size_t)cols);
    double scale = 1.0;
    lapack_int info = LAPACKE_dtrsyl3_work(LAPACK_COL_MAJOR, 'N', 'T', 1, (lapack_int)m,
                                           (lapack_int)n, T, (lapack_int)m, B, (lapack_int)n, C,
                                           (lapack_int)m, &scale, iwork, liwork, swork, rows);
    return sylvester_done(info, scale, m * n, C);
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
        /* next = X term / k = (A term) (2^-s / k) */
        linalg_matmul(n, n, n, A, term, next);
        const double f = scale / (double)k;
        for (size_t i = 0; i < n * n; i++)
            next[i] *= f;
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

int linalg_lu_factor(size_t n, double *A, size_t lda, size_t *piv)
{
    int st = RFBI_OK;
    for (size_t k = 0; k < n; k++) {
        double *ck = A + k * lda;
        size_t p = k;
        for (size_t i = k + 1; i < n; i++)
            if (fabs(ck[i]) > fabs(ck[p]))
                p = i;
        piv[k] = p;
        if (ck[p] == 0.0) {
            /* dgetrf goes on past a zero pivot; the factor is singular */
            if (st == RFBI_OK)
                st = RFBI_ESING;
            continue;
        }
        if (p != k)
            for (size_t j = 0; j < n; j++) {
                const double t = A[k + j * lda];
                A[k + j * lda] = A[p + j * lda];
                A[p + j * lda] = t;
            }
        if (fabs(ck[k]) >= DBL_MIN) {
            const double r = 1.0 / ck[k];
            for (size_t i = k + 1; i < n; i++)
                ck[i] *= r;
        } else {
            for (size_t i = k + 1; i < n; i++)
                ck[i] /= ck[k];
        }
        for (size_t j = k + 1; j < n; j++) {
            double *cj = A + j * lda;
            const double t = -cj[k];
            if (t != 0.0)
                for (size_t i = k + 1; i < n; i++)
                    cj[i] += t * ck[i];
        }
    }
    return st;
}

void linalg_lu_solve(size_t n, const double *LU, size_t lda, const size_t *piv, double *b)
{
    for (size_t k = 0; k < n; k++)
        if (piv[k] != k) {
            const double t = b[k];
            b[k] = b[piv[k]];
            b[piv[k]] = t;
        }
    for (size_t k = 0; k < n; k++)
        if (b[k] != 0.0)
            for (size_t i = k + 1; i < n; i++)
                b[i] -= b[k] * LU[i + k * lda];
    for (size_t k = n; k-- > 0;)
        if (b[k] != 0.0) {
            b[k] /= LU[k + k * lda];
            for (size_t i = 0; i < k; i++)
                b[i] -= b[k] * LU[i + k * lda];
        }
}
