/*
 * timehist.h — nonlinear time histories of a linear structure with Coulomb
 * friction on degree of freedom 0, with true stick-slip (MODEL.md,
 * "Nonlinear (time history)"; the equations in stickslip.h).
 *
 * Two integrators.  The default is the exact stepper of stickslip.h: one
 * matrix-vector product a step, the transitions located on the exact
 * motion.  The other, kept as an independent route for the tests (and
 * integrator=rk4), is classical Runge-Kutta (4th order) on a fixed step h,
 * the ground acceleration linear within each step; its transitions are
 * located inside the step by the Illinois method on the step fraction, to a
 * fraction tolerance of 64 DBL_EPSILON, and integration restarts there in
 * the new regime.  The work of the ground, the viscous and friction
 * dissipation are integrated with its state, for the energy balance
 *     E_in = kinetic + strain + viscous + friction.
 *
 * The model-level runs (timehist_runner) give the outputs of model.h at
 * the record's points or every output_dt seconds, and the peak of every
 * output over the continuous motion with its time: with the exact stepper,
 * each step whose ends come within the factor 1 - (omega_max h)^2 / 4 of
 * an output's running peak is searched inside, on the output's own Taylor
 * series (stickslip_fseries_cols), for its extrema.  The search waits in a
 * log until the log fills or the run ends, and a logged step is searched
 * only if its ends still come within that factor of the peak as it has
 * grown by then (it can hold the peak only then), and where the cubic
 * Hermite of its ends might reach the peak.  A sinusoid at
 * omega_max peaks at most 1 / cos(omega_max h / 2) ~ 1 + (omega_max h)^2 / 8
 * above the larger of its values at a step's ends, so the test has a factor
 * of two in hand; the peaks do not depend on the output sampling.  With
 * RK4 the peaks are those of its substep points.
 */
#ifndef TIMEHIST_H
#define TIMEHIST_H

#include "core/model.h"
#include "nonlinear/stickslip.h"

#include <stddef.h>

typedef stickslip_system timehist_system;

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
    size_t slips;         /* stick -> slip changes: the slip episodes begun */
    double t_event, q0_event; /* time and q_0 of the last of them */
} timehist_state;

void timehist_get(const timehist_workspace *w, timehist_state *out);

/* q'' of the current state at ground acceleration ag (in the current
   regime: q_0'' = 0 while stuck). */
void timehist_accel(timehist_workspace *w, const timehist_system *s, double ag, double *qdd);

/* kinetic 0.5 v'Mv and strain 0.5 q'Kq of the current state. */
void timehist_energy(const timehist_workspace *w, const timehist_system *s, double *kinetic,
                     double *strain);

/* The largest omega * h RK4 runs allow: RK4 then adds a numerical damping
   ratio of about (omega h)^5 / 144 <= 7e-6. */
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

typedef enum { TIMEHIST_EXACT = 0, TIMEHIST_RK4 = 1 } timehist_method;

/* How a model-level run integrates and what it gives. */
typedef struct {
    timehist_method method;
    size_t substeps;   /* steps per record step: a floor, raised to meet
                          omega_max h <= STICKSLIP_OMEGA_H (exact) or omega_h (RK4) */
    double omega_h;    /* RK4's bound (TIMEHIST_OMEGA_H) */
    double output_dt;  /* a row every output_dt s (exact only); 0: at every record point */
    size_t from;       /* rows and peaks from record point `from` on (t >= from dt) */
    size_t until;      /* peaks, slip time and slips over points from..until only (the
                          rows go on to the end); 0: to the end */
} timehist_opts;

/* exact, substeps 1, omega_h TIMEHIST_OMEGA_H, output_dt 0, from 0, until 0. */
void timehist_opts_default(timehist_opts *o);

/*
 * The integration steps per record step dt that o gives for mdl with
 * friction fmax.  Errors: RFBI_EINVAL (a million or more, or bad
 * arguments), and those of stickslip_omega_max.
 */
int timehist_model_substeps(const model *mdl, double fmax, double dt, const timehist_opts *o,
                            size_t *out);

/* The work limit of one history (issue #27 item 3): record points x
   integration steps a point x states^2, the operations of the exact
   stepper, at most TIMEHIST_WORK_MAX (about a minute on one core).  The
   longest legitimate history, a Monte Carlo sample of 5243 s at 0.01 s
   with 2 steps a point on the 12-state paper building, is 1.5e8, and a
   50-story building's El Centro record at 20 steps a point 3e8. */
#define TIMEHIST_WORK_MAX 1e11

/* Called with each row: its index, time (s from the record's start) and
   ground acceleration, the nq outputs (valid for the call only), the stick
   state and the friction force; TIMEHIST_STOP ends the run there without
   error (its summary as of that row), any other status but RFBI_OK stops
   it with that status. */
#define TIMEHIST_STOP (-1)
typedef int (*timehist_row_fn)(void *ctx, size_t i, double t, double ag, const double *x,
                               int stuck, double F);

/* What a run found besides its rows. */
typedef struct {
    double *peak, *tpeak; /* [nq], the caller's (NULL: not wanted): max |x| from
                             `from` on and its time */
    double slip_time;     /* seconds the base slid, from `from` to `until` */
    size_t slips;         /* slip episodes begun (stick -> slip), from `from` to `until` */
    size_t transitions;   /* stick/slip changes and reversals, the whole run */
    double steps;         /* integration steps, the whole run (to a TIMEHIST_STOP) */
    size_t rows;          /* rows given */
} timehist_summary;

typedef struct timehist_runner timehist_runner;

/*
 * A runner of model mdl (built with c_e = 0; friction fmax on the isolated
 * base, 0 for none) for records at step dt under options o: the stepper,
 * its output maps and scratch, so that runs never allocate.  mdl must
 * outlive it.  Errors: RFBI_EINVAL (bad arguments, output_dt with RK4 or
 * not positive), RFBI_ENOMEM, and those of stickslip_alloc.
 */
int timehist_runner_alloc(const model *mdl, double fmax, double dt, const timehist_opts *o,
                          timehist_runner **out);

/* NULL-safe; takes a half-built runner. */
void timehist_runner_free(timehist_runner *r);

/* The integration steps per record step the runner takes. */
size_t timehist_runner_substeps(const timehist_runner *r);

/*
 * The history under ag[0..npts-1] (linear between points), from rest: row
 * (may be NULL) called with each row, sum (may be NULL) filled.  Never
 * allocates.  Errors: RFBI_EINVAL (npts < 1, or output_dt giving a billion
 * rows or more), those of the steppers, and row's.
 */
int timehist_runner_run(timehist_runner *r, const double *ag, size_t npts, timehist_row_fn row,
                        void *ctx, timehist_summary *sum);

/* A runner allocated, run once and freed.  Errors: those of both. */
int timehist_model_stream(const model *mdl, double fmax, const double *ag, size_t npts,
                          double dt, const timehist_opts *o, timehist_row_fn row, void *ctx,
                          timehist_summary *sum);

/*
 * The rows at the record's points kept: out [npts x nq] row-major (row i the
 * outputs at t = i dt); stuck, F: [npts] or NULL.  o->output_dt must be 0
 * and o->from 0.  Errors: those of timehist_model_stream.
 */
int timehist_model_run(const model *mdl, double fmax, const double *ag, size_t npts, double dt,
                       const timehist_opts *o, double *out, int *stuck, double *F,
                       timehist_summary *sum);

#endif
