/*
 * covariance_ws.h — internal to the covariance module (covariance.c,
 * covariance_modal.c, covariance_quad.c): the workspace's layout, which its
 * three files share, and the modal route's solve.  No other file includes it.
 */
#ifndef RFBI_COVARIANCE_WS_H
#define RFBI_COVARIANCE_WS_H

#include "core/covariance.h"
#include "core/frf.h"

#include <complex.h>
#include <lapacke.h>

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
    double *swork;          /* [lswork] the blocked Lyapunov solve's (linalg.h) */
    size_t lswork;
    /* quadrature */
    frf_workspace *frf;
    double complex *H;      /* [nq] */
    double *fk, *gk;        /* [nq] K15 and G7 sums */
    double *vals, *errs;    /* [cap x nq] per-interval integral and error */
    quad_interval *iv;      /* [cap] */
    double *tot, *etot;     /* [nq] */
    double *brk;            /* [ns + 8] breakpoints */
    /* modal route (covariance_lyapunov_modal) */
    size_t nb;              /* 2 x 2 blocks: n */
    double *Kinv;           /* [nb x nb x 16] inverses of I (x) B_a + B_b (x) I: the
                               N^2 mode pairs, then the base's 2N + 1 (kinv()) */
    double *B, *bb, *uu, *vv;   /* [nb x 4], [nb x 2] x 3: blocks, b, u, v */
    double *P0, *Tm;        /* [ns x ns] */
    double *rz;             /* [ns] */
    lapack_int *ipiv;       /* [ns] */
    size_t *ipivz;          /* [ns] */
    double *KF;             /* [nb x 16 nf] the filter-Sylvester blocks' inverses, a
                               slot of 16 nf per block (modes 0..N-1, then the
                               base: kf_slot()), 16 per column of T's diagonal
                               blocks (covariance_modal.c, kf_factor()) */
    double *Y0, *Yl;        /* [ns x nf], [nf x ns x nf] */
    double *Nm;             /* [5 x N x N] output scratch */
    /* the exact routes' own check (covariance_check) */
    double *scale, *est;    /* [nq] each output without cancellation; its error estimate */
    double *sd;             /* [ns] square roots of the covariance's diagonal */
    double *alt;            /* [nq] the other route's variances (covariance_checked) */
    double check_rtol;      /* the check's tolerance on a variance */
    size_t check_only;      /* the one output the check decides on (SIZE_MAX: all) */
    int check_all;          /* every output passed at the last check */
    covariance_check check; /* what the last exact solve's check found */
    /* what Kinv's mode pairs and KF's mode blocks were computed for */
    int key_ok, key_filter; /* mode pairs valid; and the mode blocks of KF */
    size_t keyN, key_nf;
    double *keyB;           /* [N x 4] the mode blocks B_j */
    double keyT[SPECTRUM_NF * SPECTRUM_NF];  /* the filter's T */
};

/* Dense solves up to this order by linalg_lu_factor (LAPACK's call
   overhead dominates there); larger ones by LAPACK's blocked dgetrf.  The
   unblocked reference dgetrf2 does the same products in the same order. */
#define COVARIANCE_LU_SMALL 64

/*
 * The stationary covariance of mdl (modally damped) under filter f by the
 * modal route, into w->P (state) and w->ut (state-ground cross terms); see
 * covariance_modal.c.  Errors: RFBI_EUNSTABLE, RFBI_ESING (the caller then
 * takes the Schur route), RFBI_ELAPACK.
 */
int covariance_modal_solve(covariance_workspace *w, const model *mdl, const spectrum_filter *f);

/* The real Schur form of mdl->A into w->T (and, jobvs 'V', its vectors into
   w->U), the eigenvalues into w->wr, w->wi.  Errors: RFBI_ELAPACK,
   RFBI_EUNSTABLE (an eigenvalue not in the open left half-plane). */
int covariance_schur_structure(covariance_workspace *w, const model *mdl, char jobvs);

/*
 * The exact routes' own check (covariance.h, covariance_check), shared by the
 * modal and the Schur routes: given each output's variance var[k] and its
 * scale w->scale[k] (the variance its terms would add up to without
 * cancellation), the relative residual rho of the Lyapunov equation solved,
 * the fastest |lambda|, the slowest decay rate and the smallest damping
 * ratio of the system's modes, sets
 *     est_k = COVARIANCE_CHECK_SAFETY max(rho, eps) (omega_max / decay_min) scale_k
 * and w->check; clamps a negative var[k] of |var[k]| <= est_k to 0.
 * Returns RFBI_OK when every est_k <= check_rtol var[k] (an output of scale
 * 0 is exactly 0), else RFBI_EILLCOND (var is written either way).
 */
int covariance_check_outputs(covariance_workspace *w, size_t nq, double *var, double rho,
                             double omega_max, double decay_min, double zeta_min, int route);

#endif
