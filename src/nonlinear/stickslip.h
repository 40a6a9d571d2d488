/*
 * stickslip.h — the exact stepper of a linear structure with Coulomb
 * friction on degree of freedom 0 (MODEL.md, "Nonlinear (time history)"):
 *
 *     M q'' + C q' + K q + e_0 F = -r yg''(t),
 *     sliding:  F = fmax sgn(q_0'),
 *     sticking: q_0' = q_0'' = 0 and F is whatever holds the base, as long
 *               as |F| <= fmax (then it slips, in the direction of F).
 *
 * Between transitions the motion is linear and the ground acceleration is
 * linear within a step (a record or a sample read as straight lines between
 * its points), so each phase has an exact step.  On the state
 * x = (q, q') the phase is x' = A x + b yg'' + d f: slipping in direction
 * d = +-1, A the structure's first-order matrix, f the friction fmax on
 * DOF 0; sticking, A the same with q_0 and q_0' frozen (their rows zero,
 * the holding force eliminated), d = 0.  Over a step h with yg'' going
 * linearly from a_0 to a_1,
 *
 *     x(h) = Phi x(0) + G_0 a_0 + G_1 a_1 + d G_f,
 *
 * Phi = e^{A h}; G_0, G_1 and G_f are the blocks of the exponential of the
 * matrix augmented with the forcing's own states (yg'', its slope, 1)
 * (Van Loan, IEEE Trans. Autom. Control 23, 1978; linalg_expm).  One
 * matrix-vector product a step, exact to rounding whatever h: no substeps.
 *
 * Inside a step — a transition, a peak, an output time between steps — the
 * motion is its Taylor series, x(tau) = sum_k c_k tau^k, c_k from
 * repeated products with A, summed to rounding (a scalar functional of the
 * state has its own series from rows l A^k made once: stickslip_rows), and
 * evaluated at tau with the order that tau needs: the steps keep
 * omega_max h <= STICKSLIP_OMEGA_H (omega_max the largest |eigenvalue| of
 * either phase) and the series keeps the K + 1 terms, K the least with
 * (omega_max tau)^(K+1) / (K+1)! <= DBL_EPSILON / 1024 (the margin for the
 * different scales of q and q').  The series is linear in the base state
 * and the forcing, u = (x, a, s, d): for a small system the stepper keeps
 * its map, each c_k's lower half (the accelerations' part) as rows of u
 * made once by the recurrence, so that a base's K terms are one product
 * whose sums do not wait on each other, where the recurrence chains K
 * products; the upper half of c_k is c_{k-1}'s lower over k (q' is the
 * velocity; zero in the held row), and x(tau) is summed as products with the powers of tau
 * (stickslip_map_set).  A transition (q_0' through zero while
 * slipping; |F| reaching fmax while stuck) is a root of its functional's
 * series in tau, found by bracketed Newton (poly.h) to 64 DBL_EPSILON of
 * the step; the state there is the series at the root (from the nearer end
 * of the segment), and the step goes on in the new phase from it.  A
 * transition is looked for where a segment's end is past the limit, and
 * also where both ends are inside it but the event function's slope
 * changes sign between them: an excursion across the limit and back within
 * one step (a stick of a few ms while sliding, a short slip while stuck).
 * The cubic Hermite of the ends screens it (within four times its error
 * bound); the function's series decides, and the bracket is then the
 * segment's start to the extremum.
 *
 * Dissipation.  The friction's work, fmax |q_0 change| over each slip, is
 * exact; with energy tracking on, the ground's input -int q'^T r yg'' dt
 * and the viscous int q'^T C q' dt are Gauss-Legendre sums (8 points a
 * segment, exact for the series to degree 15) for the energy balance
 *     E_in = kinetic + strain + viscous + friction.
 */
#ifndef STICKSLIP_H
#define STICKSLIP_H

#include <stddef.h>

typedef struct {
    size_t n;                 /* degrees of freedom */
    const double *M, *C, *K;  /* [n x n] column-major; C without any friction */
    const double *r;          /* [n] influence vector */
    double fmax;              /* friction capacity on DOF 0 (0: no friction) */
} stickslip_system;

/* The largest omega_max h a step may have: the Taylor series of a step then
   needs about 20 terms, and a sinusoid at omega_max changes by at most a
   factor cos(1/2) between a step's ends and its inside. */
#define STICKSLIP_OMEGA_H 1.0

enum { STICKSLIP_SLIP = 0, STICKSLIP_STICK = 1 };

/* One phase's linear system x' = A x + b a + d f (ns = 2n). */
typedef struct {
    const double *A;   /* [ns x ns] */
    const double *b;   /* [ns] */
    const double *f;   /* [ns]: the friction for d = +1 (zero while stuck) */
} stickslip_phase;

/* A part of the last step in one phase, from t0 for len seconds. */
typedef struct {
    double t0, len;
    double a0, s;      /* yg''(t0 + tau) = a0 + s tau */
    int phase, dir;    /* STICKSLIP_SLIP with dir +-1, or STICKSLIP_STICK with 0 */
    const double *x0;  /* [ns] the state at t0 (valid until the next step) */
    const double *x1;  /* [ns] the state at t0 + len, in this phase */
} stickslip_segment;

typedef struct stickslip stickslip;

/*
 * The stepper of system s with step h (s), s copied.  omega_max h must not
 * exceed STICKSLIP_OMEGA_H (stickslip_omega_max gives omega_max).
 * Allocates every buffer the steps use.  Errors: RFBI_EINVAL (n = 0, a NULL
 * matrix, h not positive, fmax negative, or the step too long),
 * RFBI_ESING (M not positive definite), RFBI_ENOMEM, RFBI_ELAPACK.
 */
int stickslip_alloc(const stickslip_system *s, double h, stickslip **out);

/* NULL-safe, and takes a half-built stepper. */
void stickslip_free(stickslip *w);

/*
 * omega_max (rad/s) of system s: the largest |eigenvalue| of its two phases,
 * for choosing h.  Errors: RFBI_EINVAL, RFBI_ESING, RFBI_ENOMEM,
 * RFBI_ELAPACK.
 */
int stickslip_omega_max(const stickslip_system *s, double *out);

/* omega_max of the stepper's system (stickslip_omega_max). */
double stickslip_omega(const stickslip *w);

/* The phase's system (valid while w lives). */
stickslip_phase stickslip_phase_of(const stickslip *w, int phase);

/* The holding force while stuck, F = hx . x + ha a: *hx [ns], *ha. */
void stickslip_holding(const stickslip *w, const double **hx, double *ha);

/*
 * Start at t = 0 from q0, v0 (NULL: zeros) under yg''(0) = ag0: stuck if
 * there is friction, the base at rest and the holding force within fmax,
 * else slipping.  Energies and counters restart.  energy: 1 to track
 * E_in and E_visc (slower: the series of every segment).  Errors:
 * RFBI_EINVAL.
 */
int stickslip_start(stickslip *w, const double *q0, const double *v0, double ag0, int energy);

/*
 * Advance one step h with yg'' linear from a0 to a1, through any
 * transitions; never allocates.  Errors: RFBI_EINVAL (a0 or a1 not
 * finite), RFBI_ENOCONV (more than 64 transitions in one step: the model
 * cannot be meant).
 */
int stickslip_step(stickslip *w, double a0, double a1);

/* The segments of the last step (at least one), valid until the next. */
size_t stickslip_segments(const stickslip *w, const stickslip_segment **seg);

/*
 * The Taylor coefficients of segment i of the last step: *c is
 * [(*K + 1) x ns], x(t0 + tau) = sum_k c[k ns ..] tau^k.  Computed on the
 * first call for a segment and kept until the next step.  Never fails for
 * i below the count of stickslip_segments (returns NULL otherwise).
 */
const double *stickslip_series(stickslip *w, size_t i, size_t *K);

/* x at t0 + tau of segment i (0 <= tau <= len) into x [ns]. */
void stickslip_eval(stickslip *w, size_t i, double tau, double *x);

/*
 * Which route the evaluations inside a step take (stickslip_eval, and the
 * stepper's own at events): on = 1, the series' map — kept by
 * stickslip_alloc when each phase's takes at most 64 KiB (N = 5: 13 KiB),
 * and then the default; on = 0, the recurrence of the coefficients
 * (stickslip_series).  The two agree to rounding, not bit for bit.
 * Errors: RFBI_EINVAL (on where no map was kept).
 */
int stickslip_map_set(stickslip *w, int on);

/* The degree K of the in-step series over a whole step. */
size_t stickslip_order(const stickslip *w);

/*
 * The rows of a functional l ([ns]) in phase p, for the series of
 * l . x(tau) without the state's: R[j ns ..] = l A^j, Rb[j] = l A^j b and
 * Rf[j] = l A^j f for j = 0..J (J <= K = stickslip_order: K for
 * stickslip_fseries, 1 for a slope).  Never fails.
 */
void stickslip_rows(const stickslip *w, int phase, const double *l, size_t J, double *R,
                    double *Rb, double *Rf);

/*
 * The series p[0..K] of y(tau) = l . x(t0 + tau) + la yg''(t0 + tau) + d lf
 * on segment g from the rows of l in g's phase (stickslip_rows): K + 1 dot
 * products of ns, where the state's series would take K products with A.
 * Never fails.
 */
void stickslip_fseries(const stickslip *w, const stickslip_segment *g, const double *R,
                       const double *Rb, const double *Rf, double la, double lf, double *p);

/*
 * stickslip_rows' R[0..K] (K = stickslip_order) as the columns of RT
 * [(K + 1) x ns]: RT[j + q (K + 1)] = R[j ns + q].  Never fails.
 */
void stickslip_rows_cols(const stickslip *w, const double *R, double *RT);

/*
 * stickslip_fseries from the rows as columns (stickslip_rows_cols): its
 * K + 1 dot products as one linalg_gemv, each sum the same and in the same
 * order, so the same bits, in fewer instructions.  Never fails.
 */
void stickslip_fseries_cols(const stickslip *w, const stickslip_segment *g, const double *RT,
                            const double *Rb, const double *Rf, double la, double lf, double *p);

/*
 * The slope d/dt of l . x + la yg'' at state x under yg'' = a rising at s,
 * in direction d, from l's rows (stickslip_rows, J >= 1): R_1 . x + Rb_0 a
 * + d Rf_0 + la s.  Never fails.
 */
double stickslip_fslope(const stickslip *w, const double *R, const double *Rb, const double *Rf,
                        double la, int d, const double *x, double a, double s);

/* The current state. */
typedef struct {
    double t;
    const double *x;          /* [ns]: q then q' */
    int phase, dir;
    double F;                 /* the friction force now */
    double e_in, e_visc, e_fric; /* energies since the start (e_in, e_visc: tracked only) */
    double slip_time;         /* seconds slipping since the start */
    size_t transitions;       /* stick/slip changes and reversals */
    size_t slips;             /* stick -> slip changes: the slip episodes begun */
    double t_event, q0_event; /* time and q_0 of the last of them */
} stickslip_state;

void stickslip_get(const stickslip *w, stickslip_state *out);

#endif
