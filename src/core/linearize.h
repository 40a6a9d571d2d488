/*
 * linearize.h — equivalent linearization of the R-FBI friction force
 * (the paper's Eqs. 4-7; MODEL.md "Equivalent linearization").
 *
 * The friction force mu' M_t g sgn(yb') is replaced by c_e yb' with
 * c_e = 2 xi_e w_b m_ref, and for a Gaussian zero-mean yb'
 *
 *     xi_e = (M_t / m_ref) mu' g / (sqrt(2 pi) w_b sigma_vb(xi_e)).      (7)
 *
 * Since sigma_vb depends on xi_e, (7) is solved as h(xi_e) = K with
 * h(x) = x sigma_vb(x), K = (M_t / m_ref) mu' g / (sqrt(2 pi) w_b): from
 * Eq. (8)'s white-noise root for a rigid superstructure, by the secant
 * method (inverse quadratic interpolation once three points are known) in
 * ln xi_e, where h's slope lies between 1/2 and 1, safeguarded by the
 * bracket of the points on either side of the root; until the residual and
 * the correction are within the rounding of sigma_vb (xi_e is then the root
 * to its condition, a few 1e-14 relative on the default building), or to a
 * proven crossing within |d xi_e| <= xtol / 2 + 2 eps xi_e (Brent's
 * tolerance; Brent, Algorithms for Minimization without Derivatives, 1973,
 * ch. 4, for the interpolation).  Five or six sigma evaluations where
 * Brent's method from a fixed bracket took eleven.  As xi_e -> inf, h -> sigma_F / (2 w_b m_ref),
 * sigma_F the RMS force that a locked base transmits; when K reaches that
 * limit, i.e. sqrt(2/pi) mu' M_t g >= sigma_F, there is no root: the
 * linearized isolator LOCKS and the building responds as fixed-base.  That
 * is an outcome (result.locked = 1, with the threshold mu_lock), not an
 * error.
 */
#ifndef LINEARIZE_H
#define LINEARIZE_H

#include "core/covariance.h"
#include "core/model.h"
#include "core/spectrum.h"

typedef enum { LINEARIZE_LYAPUNOV = 0, LINEARIZE_QUADRATURE } linearize_method;

typedef struct {
    double xtol;          /* |delta xi_e| at convergence (default 1e-10) */
    unsigned max_iter;    /* root-solver iteration limit (default 200) */
    double xi_max;        /* largest xi_e searched for a bracket (default 1e8) */
    double xi_expand;     /* LINEARIZE_XI_EXPAND: a root beyond it comes from
                             the locked-limit expansion (linearize_solve) */
    double xi_small;      /* LINEARIZE_XI_SMALL: below this white-noise start
                             the solve starts from K / sigma_vb(0) */
    linearize_method method;  /* route for sigma_vb(xi_e) */
    covariance_quad_opts quad;
} linearize_opts;

/*
 * THE BOUNDARIES (issue #27 item 6).  Near locking (mu just below mu_lock)
 * the root xi_e grows without bound, and past xi_e ~ 1e4 the covariance of
 * a tall building loses digits that its check does not see (measured: the
 * paper's building at 1e5, N = 20 with Ts = 2 s at 1e4).  Every sigma is
 * there a smooth function of u = 1/xi_e with its locked limit sigma_L at
 * u = 0 (the fixed base; yb and vb 0, ab the ground's): beyond
 * xi_T = LINEARIZE_XI_EXPAND the answer is its expansion to second order in
 * u, sigma_L + a u + b u^2, through the solved values at xi_T and xi_T / 2
 * (linearize_expand), and the root of Eq. (7) that of h = xi_e sigma_vb
 * expanded alike about its limit B = K mu_lock / mu.  sigma is then
 * continuous from the solved roots to the locked limit.  The expansion's
 * error, measured on the paper's building fitted at xi_T = 500 against the
 * solved root near 2000 (tests/test_linearize.c): the root 6.6e-4, sigma_yb
 * 3.7e-4, the floors' sigma 7e-9; second order, so about 36 times smaller
 * at xi_T = 3000, where sigma_yb is below 1e-4 of its frictionless value.
 * At tiny mu the root is
 * K / sigma_vb(0) to first order: the solve starts there when the
 * white-noise start is below LINEARIZE_XI_SMALL, so that it converges at
 * once and sigma is continuous with the frictionless case.
 */
#define LINEARIZE_XI_EXPAND 3000.0
#define LINEARIZE_XI_SMALL 1e-6

typedef struct {
    int locked;           /* 1: no root, the isolator locks */
    int expanded;         /* 1: the root lies beyond xi_expand: xi_e and
                             sigma_vb from the locked-limit expansion; var
                             holds the variances at xi_expand and var_half
                             those at xi_expand / 2 (combine them with the
                             locked limit: linearize_expand) */
    double xi_e;          /* the root (locked: INFINITY) */
    double sigma_vb;      /* sigma of yb' at the root, m/s (locked: 0) */
    double mu_lock;       /* friction coefficient at which locking begins
                             (INFINITY under white noise: never locks) */
    unsigned iterations;  /* sigma evaluations in the root solve */
} linearize_result;

void linearize_opts_default(linearize_opts *o);

/*
 * Solve (7) for xi_e given mu (>= 0).
 *   iso:   an isolated model allocated for p->n_stories; rebuilt here with
 *          each trial xi_e and left built with the root (or the last trial
 *          when locked).  By the Lyapunov route it is built with its modal
 *          description only (model_build_modes; complete it with
 *          model_build_matrices before reading its matrices).
 *   fixed: a fixed-base model of the same N (for the locking limit); built
 *          the same way.
 *   w:     a covariance workspace for iso (n = N + 1); it also serves fixed.
 *   p:     the configuration; p->xi_e is ignored.
 *   sp, f: the input and its filter.
 *   var:   [iso->nq] out: the variances of every output at the root (by
 *          the chosen route); unspecified when locked; at xi_expand when
 *          out->expanded (THE BOUNDARIES).
 *   var_half: [iso->nq] out, or NULL: when out->expanded, the variances at
 *          xi_expand / 2; untouched otherwise.
 * Never allocates.
 * Errors: RFBI_EINVAL, RFBI_ENOCONV (no convergence within max_iter, or a
 * root beyond xi_max although the isolator does not lock), and any error of
 * the covariance routes.
 */
/*
 * The locked-limit expansion of THE BOUNDARIES for one output: its
 * variance at xi_e >= xi_T from var_T at xi_T, var_H at xi_T / 2 and var_L
 * in the locked limit, as (sigma_L + a u + b u^2)^2, u = 1 / xi_e, through
 * the three.  Pure function.
 */
double linearize_expand(double var_T, double var_H, double var_L, double xi_T, double xi_e);

int linearize_solve(model *iso, model *fixed, covariance_workspace *w, const model_params *p,
                    const spectrum_params *sp, const spectrum_filter *f, double mu,
                    const linearize_opts *opts, double *var, double *var_half,
                    linearize_result *out);

#endif
