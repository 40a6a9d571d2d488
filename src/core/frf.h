/*
 * frf.h — complex frequency responses of a built model (the paper's
 * Eq. 11, solved with LAPACKE_zgesv).  For a harmonic ground acceleration
 * yg'' = e^{i w t}, (-w^2 Ms + i w Cs + Ks) Q = -r; every output of the model
 * follows as H = L (Q, i w Q).  Absolute accelerations computed this way
 * equal 1 - w^2 (Y_b + Y_i) (Eqs. 12-13) identically, without the
 * cancellation that formula suffers at high frequency.
 */
#ifndef FRF_H
#define FRF_H

#include "core/model.h"

#include <complex.h>
#include <stddef.h>

typedef struct frf_workspace frf_workspace;

/* Workspace for models with at most n degrees of freedom and nq outputs.
   Errors: RFBI_EINVAL, RFBI_ENOMEM. */
int frf_workspace_alloc(size_t n, size_t nq, frf_workspace **out);
/* NULL-safe. */
void frf_workspace_free(frf_workspace *w);

/*
 * H[k], k < mdl->nq: the response of output k per unit ground acceleration
 * at circular frequency omega (rad/s, >= 0); units of output k per m/s^2.
 * If Q is not NULL it receives the n displacement responses.
 * Never allocates.  Errors: RFBI_EINVAL (sizes), RFBI_ESING (the dynamic
 * stiffness is singular: an undamped resonance at omega).
 */
int frf_eval(frf_workspace *w, const model *mdl, double omega, double complex *H,
             double complex *Q);

#endif
