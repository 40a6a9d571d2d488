/*
 * covariance.h — stationary response statistics of a built model under a
 * ground-motion input, by two independent routes (MODEL.md, "Frequency
 * response and statistics"):
 *
 *  1. covariance_lyapunov: exact.  Two implementations: for modal damping
 *     the modal route (covariance_lyapunov_modal, O(N^2) + one dense solve),
 *     else the Schur route (covariance_lyapunov_schur): the structure x' = A x + b yg'' driven by
 *     the shaping filter of spectrum.h (or directly by white noise) has the
 *     stationary covariance of the block-triangular system
 *         [A_f 0; b c_f' A] P + P [A_f 0; b c_f' A]' + q e e' = 0.
 *     Its filter block P_ff is precomputed per input (spectrum_filter_init);
 *     the cross block X solves the Sylvester equation A X + X A_f' = -b p',
 *     p = P_ff c_f, and the structure block the Lyapunov equation
 *     A P + P A' = -(b u' + u b'), u = X c_f (Bartels-Stewart: LAPACK dgees
 *     and dtrsyl; Golub & Van Loan, Matrix Computations, 4th ed., 7.6.3).
 *  2. covariance_quadrature: sigma^2 = int_0^inf |H(2 pi f)|^2 Phi_g(f) df
 *     (Eq. 26, one-sided), by globally adaptive Gauss-Kronrod (7, 15)
 *     quadrature with breakpoints at every natural frequency of the
 *     structure and of the filter, and the tail [F, inf) mapped to (0, 1] by
 *     f = F / t (Piessens et al., QUADPACK, 1983: the G7K15 rule).
 *
 * Outputs are variances of the model's nq outputs (units squared).
 */
#ifndef COVARIANCE_H
#define COVARIANCE_H

#include "core/model.h"
#include "core/spectrum.h"

#include <stddef.h>

typedef struct covariance_workspace covariance_workspace;

/* Options of the quadrature route. */
typedef struct {
    double rtol;            /* accept when every output's summed |K15 - G7|
                               error estimate <= rtol * its integral */
    size_t max_intervals;   /* subinterval capacity; exceeding it is ENOCONV */
} covariance_quad_opts;

/* What the quadrature did. */
typedef struct {
    size_t intervals;       /* subintervals at the end */
    size_t evals;           /* frequency-response evaluations */
    double rel_err;         /* largest estimated relative error of any output */
} covariance_quad_info;

/* rtol = 1e-10, max_intervals = 20000. */
void covariance_quad_opts_default(covariance_quad_opts *o);

/*
 * Workspace for models with at most n degrees of freedom and nq outputs, and a
 * quadrature capacity of max_intervals (0: the default).
 * Errors: RFBI_EINVAL, RFBI_ENOMEM, RFBI_ELAPACK.
 */
int covariance_workspace_alloc(size_t n, size_t nq, size_t max_intervals,
                               covariance_workspace **out);
/* NULL-safe. */
void covariance_workspace_free(covariance_workspace *w);

/*
 * var[k] = variance of output k, k < mdl->nq, by the exact (Lyapunov) route:
 * the modal route below for modal damping, else (story damping, or an
 * undamped block the modal route cannot invert) the Schur route.
 * f: from spectrum_filter_init.  Never allocates.  mdl may come from
 * model_build_modes: the modal route reads nothing else, and when the Schur
 * route is taken the model's matrices are completed first
 * (model_build_matrices), which is why mdl is not const.
 * Errors: RFBI_EINVAL, RFBI_EUNSTABLE (an eigenvalue of A with real part
 * >= 0: an undamped mode), RFBI_ESING, RFBI_ELAPACK.
 */
int covariance_lyapunov(covariance_workspace *w, model *mdl, const spectrum_filter *f,
                        double *var);

/* The same by Bartels-Stewart on the whole balanced state (any damping);
   RFBI_EINVAL for a model without its matrices (model_build_modes). */
int covariance_lyapunov_schur(covariance_workspace *w, const model *mdl,
                              const spectrum_filter *f, double *var);

/*
 * The same variances by the modal route, for modal (classical) damping only:
 * Sherman-Morrison-Woodbury on the Lyapunov operator in fixed-base modal
 * coordinates (see covariance.c), O(N^2) block solves and one dense solve of
 * size 2N + 2 instead of the real Schur form of 2N + 2 states.
 * Errors: RFBI_EINVAL (story damping), RFBI_EUNSTABLE (an undamped mode or
 * base: the route needs every 2 x 2 block damped), RFBI_ESING, RFBI_ELAPACK.
 */
int covariance_lyapunov_modal(covariance_workspace *w, const model *mdl,
                              const spectrum_filter *f, double *var);

/*
 * Variance of the force that holds a locked base, F = m_b yg'' + 1'M a_abs
 * = m_b yg'' - (1'K y + 1'C y') of a FIXED-base model whose m_b is given
 * (MODEL.md, "Locking").  Infinite under white noise.  fixed may come from
 * model_build_modes, as in covariance_lyapunov.  Errors as
 * covariance_lyapunov.
 */
int covariance_lock_force(covariance_workspace *w, model *fixed, double m_b,
                          const spectrum_filter *f, double *var);

/*
 * var[k], k < mdl->nq, by the quadrature route; info may be NULL.
 * Never allocates.  Errors: RFBI_EINVAL, RFBI_ENOCONV (capacity reached
 * before rtol), RFBI_ESING (a singular frequency response), RFBI_ELAPACK.
 */
int covariance_quadrature(covariance_workspace *w, const model *mdl,
                          const spectrum_params *sp, const covariance_quad_opts *opts,
                          double *var, covariance_quad_info *info);

#endif
