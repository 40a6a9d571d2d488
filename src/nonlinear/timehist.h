/*
 * timehist.h — nonlinear time histories of a linear structure with Coulomb
 * friction on degree of freedom 0, with true stick-slip (MODEL.md,
 * "Nonlinear (time history)"):
 *
 *     M q'' + C q' + K q + e_0 F = -r yg''(t),
 *     sliding:  F = fmax sgn(q_0'),
 *     sticking: q_0' = q_0'' = 0 and F is whatever holds the base, as long
 *               as |F| <= fmax (then it slips, in the direction of F).
 *
 * For the R-FBI building, q = (y_b, y_1..y_N) with the summed matrices of
 * model.h less the equivalent damper, and fmax = mu' M_t g.  Integration:
 * classical Runge-Kutta (4th order) on a fixed step h, the ground
 * acceleration linear within each step (the usual reading of a record or a
 * sample; against a smooth forcing it is an O(h^2) approximation, so substep
 * a record rather than resample it); the transitions are located inside
 * the step (slip to stick or reversal: q_0' = 0; stick to slip:
 * |F| = fmax) by the Illinois method on the step fraction, to a fraction
 * tolerance of 64 DBL_EPSILON, and integration restarts there in the new
 * regime.  The work of the ground, the viscous and friction dissipation are
 * integrated with the state, for the energy balance
 *     E_in = kinetic + strain + viscous + friction.
 */
#ifndef TIMEHIST_H
#define TIMEHIST_H

#include "core/model.h"

#include <stddef.h>

typedef struct {
    size_t n;             /* degrees of freedom */
    const double *M, *C, *K;  /* [n x n] column-major; C without any friction */
    const double *r;      /* [n] influence vector */
    double fmax;          /* friction capacity on DOF 0 (0: no friction) */
} timehist_system;

typedef struct timehist_workspace timehist_workspace;

/* Errors: RFBI_EINVAL, RFBI_ENOMEM. */
int timehist_workspace_alloc(size_t n, timehist_workspace **out);
/* NULL-safe. */
void timehist_workspace_free(timehist_workspace *w);

/*
 * Start at rest-or-given state q0, v0 (NULL: zeros) at time 0: factor M,
 * decide stick or slip from the state and yg''(0) = ag0.  Errors:
 * RFBI_EINVAL, RFBI_ESING (M not positive definite).
 */
int timehist_start(timehist_workspace *w, const timehist_system *s, const double *q0,
                   const double *v0, double ag0);

/*
 * Advance by h with yg'' going linearly from ag0 to ag1; never allocates.
 * Errors: RFBI_EINVAL, RFBI_ENOCONV (a transition could not be located).
 */
int timehist_step(timehist_workspace *w, const timehist_system *s, double h, double ag0,
                  double ag1);

/*
 * Advance by dt in `substeps` equal steps, yg'' linear from ag0 to ag1 across
 * the whole dt (one record or sample interval).  Never allocates.  Errors:
 * those of timehist_step.
 */
int timehist_advance(timehist_workspace *w, const timehist_system *s, double dt,
                     size_t substeps, double ag0, double ag1);

/* The current state (read-only views, valid until the next step). */
typedef struct {
    double t;
    const double *q, *v;  /* [n] */
    int stuck;            /* 1 while DOF 0 sticks */
    double F;             /* the friction force now */
    double e_in, e_visc, e_fric;  /* energies since the start */
    size_t transitions;   /* stick/slip changes and reversals located */
    double t_event, q0_event; /* time and q_0 of the last of them */
} timehist_state;

void timehist_get(const timehist_workspace *w, timehist_state *out);

/* q'' of the current state at ground acceleration ag (in the current
   regime: q_0'' = 0 while stuck). */
void timehist_accel(timehist_workspace *w, const timehist_system *s, double ag, double *qdd);

/* kinetic 0.5 v'Mv and strain 0.5 q'Kq of the current state. */
void timehist_energy(const timehist_workspace *w, const timehist_system *s, double *kinetic,
                     double *strain);

/* The largest omega * h the model-level runs allow: RK4 then adds a
   numerical damping ratio of about (omega h)^5 / 144 <= 7e-6. */
#define TIMEHIST_OMEGA_H 0.25

/*
 * The nonlinear model of a configuration: p built with xi_e = 0 (the friction
 * itself replaces the equivalent damper), and its friction capacity
 * *fmax = mu' M_t g on the isolated base when have_mu (else 0).  *out is
 * owned by the caller (model_free), NULL on failure.  Errors: those of
 * model_alloc and model_build.
 */
int timehist_model_alloc(const model_params *p, int have_mu, double mu, model **out,
                         double *fmax);

/* The largest natural frequency the run can meet (rad/s): the model's and,
   isolated, that of its stuck (fixed-base) building. */
double timehist_model_omega_max(const model *mdl);

/*
 * The RK4 steps per dt the model-level runs use: max(substeps,
 * ceil(omega_max dt / omega_h)).  Errors: RFBI_EINVAL (a million or more).
 */
int timehist_model_substeps(const model *mdl, double dt, size_t substeps, double omega_h,
                            size_t *out);

/*
 * The whole history of a built model (c_e = 0: the friction fmax = mu' M_t g
 * itself on the isolated base; 0 for none) under the ground acceleration
 * ag[0..npts-1] at step dt (linear between points), from rest, with
 * timehist_model_substeps steps per dt.  out: [npts x nq] row-major, row i
 * the outputs of model.h at t = i dt (model_state_outputs); stuck, F:
 * [npts] or NULL, the stick state and the friction force.  Allocates its
 * workspace.  Errors: RFBI_EINVAL, RFBI_ENOMEM, and those of timehist_start
 * / timehist_step.
 */
int timehist_model_run(const model *mdl, double fmax, const double *ag, size_t npts, double dt,
                       size_t substeps, double omega_h, double *out, int *stuck, double *F);

/* Called with each row of a history: i, the nq outputs at t = i dt (valid
   for the call only), the stick state and the friction force; a status
   other than RFBI_OK stops the run with it. */
typedef int (*timehist_row_fn)(void *ctx, size_t i, const double *x, int stuck, double F);

/*
 * The same history handed to row one step at a time instead of kept: the
 * memory is the model's and the workspace's, whatever npts (what a caller
 * keeps is its own).  timehist_model_run is this with every row stored.
 * Errors: those of timehist_model_run, and row's.
 */
int timehist_model_stream(const model *mdl, double fmax, const double *ag, size_t npts,
                          double dt, size_t substeps, double omega_h, timehist_row_fn row,
                          void *ctx);

#endif
