/*
 * model.h — the structural model: an N-story shear building, on a fixed base
 * or on an R-FBI isolator linearised by an equivalent viscous damper
 * (../shared/MODEL.md, "Superstructure", "Isolator", "Equations of motion").
 *
 * STORAGE ORDER.  Every matrix in rfbi is flat, contiguous and column-major
 * with size_t indices: element (i, j) of an m-by-n matrix A with leading
 * dimension m is A[i + j*m].  This is LAPACK's native order, so no module
 * transposes.
 *
 * DEGREES OF FREEDOM.  Isolated: q = (y_b, y_1, ..., y_N), y_b the base
 * relative to the ground, y_i floor i relative to the base (n = N + 1).
 * Fixed: q = (y_1, ..., y_N) relative to the ground (n = N).  The state is
 * x = (q, qdot), ns = 2n.  The summed equations of motion
 *
 *     Ms q'' + Cs q' + Ks q = -r yg''
 *
 * are stored with Ms = [[M_t, 1'M], [M 1, M]], Cs = diag(c_b + c_e, C),
 * Ks = diag(k_b, K), r = (M_t, M 1) (isolated), or Ms = M, Cs = C, Ks = K,
 * r = M 1 (fixed).
 *
 * BALANCED STATE.  For the state-space routes the state is not (q, q') but
 * z = (Om eta, eta'), q = Psi eta, with Psi' Ms Psi = I, Psi' Ks Psi = Om^2
 * the undamped modes of the whole system (LAPACKE_dsygv).  Then
 *     z' = A z + b yg'',  A = [[0, Om], [-Om, -Psi' Cs Psi]],  b = (0, -Psi' r),
 * whose entries are of the order of the largest natural frequency instead
 * of its square: this keeps the Lyapunov solution accurate for tall
 * buildings (raw coordinates lose five digits at N = 100).  Outputs are
 * z-rows Lz = L blockdiag(Psi Om^-1, Psi).
 *
 * OUTPUTS.  nq responses z = L x, in this order (isolated / fixed):
 *   y1..yN, yb        relative displacements (m)            [fixed: no yb]
 *   v1..vN, vb        relative velocities (m/s)             [fixed: no vb]
 *   a1..aN, ab        absolute accelerations (m/s^2)        [fixed: no ab]
 *   d1..dN            inter-story drifts y_i - y_{i-1}, y_0 = 0 (m)
 *   V                 base shear of the superstructure, the first story's
 *                     shear: the floors' inertia sum_i m a_i (N, per the unit
 *                     floor mass m = 1 kg: V / (N m g) is the coefficient V/W)
 *   Vb                shear through the isolator, sum_i m a_i + m_b a_b
 *                     = -(k_b y_b + (c_b + c_e) y_b') (N)      [fixed: no Vb]
 *   yt                the roof relative to the ground, y_b + y_N (m)
 * (the last ones are combinations of the rows above, so their sigma comes
 * from the covariance, never from a sum of sigmas).  Absolute accelerations are pure state functions, -T Ms^-1 (Ks q + Cs q'),
 * with T the map to absolute coordinates (Eqs. 12-13): the ground
 * acceleration cancels exactly, so L has no feed-through term.
 */
#ifndef MODEL_H
#define MODEL_H

#include <stddef.h>

#define MODEL_N_MAX 500          /* largest number of stories accepted */
/* outputs of N stories: 4N + 2 fixed, 4N + 6 isolated (see OUTPUTS) */
#define MODEL_NQ(N, base) ((base) == MODEL_BASE_ISOLATED ? 4 * (N) + 6 : 4 * (N) + 2)
#define MODEL_NQ_MAX (4 * MODEL_N_MAX + 6)

typedef enum { MODEL_DAMPING_MODAL = 0, MODEL_DAMPING_STORY } model_damping;
typedef enum { MODEL_MREF_TOTAL = 0, MODEL_MREF_BASE } model_mref;
typedef enum { MODEL_BASE_ISOLATED = 0, MODEL_BASE_FIXED } model_base;

/* The parameters of one configuration, SI units. */
typedef struct {
    size_t n_stories;          /* N >= 1 */
    double Ts;                 /* fixed-base fundamental period, s (> 0) */
    double Tb;                 /* isolator period, s (> 0): w_b = 2 pi / Tb */
    double xi[MODEL_N_MAX];    /* modal (or story) damping ratios, >= 0 */
    double xi_b;               /* rubber damping ratio, >= 0 */
    double xi_e;               /* equivalent friction damping ratio, >= 0 */
    double alpha;              /* m_1 / m_b (> 0) */
    model_damping damping;     /* modal: C = M Phi diag(2 xi_j w_j) Phi' M;
                                  story: c_i = 2 xi_i sqrt(k_i m_i) */
    model_mref mref;           /* total: m_ref = M_t; base: m_ref = m_b */
    model_base base;           /* isolated or fixed */
} model_params;

/* A built model.  All arrays are owned by the model; read-only to callers. */
typedef struct {
    size_t N;          /* stories */
    size_t n;          /* degrees of freedom: N + 1 isolated, N fixed */
    size_t ns;         /* states: 2 n */
    size_t nq;         /* outputs: model_nq(N, base) */
    model_base base;
    double m;          /* floor mass (1: responses do not depend on it) */
    double m_b;        /* base mass m / alpha */
    double M_t;        /* total mass m_b + N m */
    double m_ref;      /* reference mass of the isolator (M_t or m_b) */
    double k;          /* story stiffness, scaled so the fixed period is Ts */
    double omega_b;    /* 2 pi / Tb */
    double k_b, c_b, c_e;  /* rubber stiffness, rubber and friction dampers */
    model_damping damping; /* as built */
    double *omega;     /* [N] fixed-base natural frequencies, rad/s, ascending */
    double *phi;       /* [N x N] mass-normalised fixed-base modes, columns */
    double *xi;        /* [N] the damping ratios as given (modal or story) */
    double *gamma;     /* [N] modal participation factors phi_j' M 1 */
    int have_matrices; /* 1: every array below is built for the scalars and
                          modes above (model_build, model_build_matrices);
                          0: only what model_build_modes fills is valid */
    double *Ms, *Cs, *Ks;  /* [n x n] */
    double *r;         /* [n] influence vector */
    double *Minv;      /* [n x n] Ms^-1 */
    double *L;         /* [nq x ns] output matrix on x = (q, q') */
    double *Om;        /* [n] undamped natural frequencies, rad/s, ascending */
    double *Psi;       /* [n x n] Ms-orthonormal undamped modes */
    double *A;         /* [ns x ns] balanced state matrix (on z) */
    double *b;         /* [ns] balanced input vector */
    double *Lz;        /* [nq x ns] output matrix on z */
    double *lock_z;    /* [ns] fixed base only: the z-row of the state part
                          of the force that holds a locked base,
                          -(1'K y + 1'C y'); the ground part is m_b yg''
                          (MODEL.md "Locking") */
    /* private: unit-stiffness eigen-decomposition and scratch */
    double *lambda0_;  /* [N] eigenvalues of the unit-stiffness K0 */
    double *v0_;       /* [N x N] orthonormal eigenvectors of K0 */
    double *scratch_;  /* [ns x ns] */
    double *work_;     /* dsygv work */
    size_t lwork_;
} model;

/*
 * Allocate a model for N stories on the given base; computes the
 * eigen-decomposition of the unit-stiffness shear matrix K0 of Eq. (1) once
 * (LAPACKE_dsyev).  On success *out owns the model (free with model_free).
 * Errors: RFBI_EINVAL (N < 1 or N > MODEL_N_MAX), RFBI_ENOMEM, RFBI_ELAPACK.
 */
int model_alloc(size_t n_stories, model_base base, model **out);

/* Free a model; NULL and half-built models are accepted. */
void model_free(model *mdl);

/*
 * Fill every matrix of mdl from p; allocates nothing.  p->n_stories and
 * p->base must match the allocation.  Units: SI.  Errors: RFBI_EINVAL
 * (a parameter out of its domain: see model_params), RFBI_ESING (Ms not
 * positive definite).  The same as model_build_modes then
 * model_build_matrices.
 */
int model_build(model *mdl, const model_params *p);

/*
 * The modal description only: the scalars (m ... c_e, damping) and the
 * fixed-base modes omega, phi, xi, gamma, which are all the modal route of
 * the Lyapunov equation reads (covariance.h).  O(N^2), no LAPACK call.
 * Leaves mdl->have_matrices = 0: every routine that reads the matrices
 * (the Schur route, the quadrature, frf_eval, the time domain) refuses such
 * a model with RFBI_EINVAL rather than read the previous configuration's.
 * Errors: RFBI_EINVAL, as model_build.
 */
int model_build_modes(model *mdl, const model_params *p);

/*
 * Complete a model from model_build_modes: Ms, Cs, Ks, r, Minv, L and the
 * balanced form (dsygv; O(n^3)).  Does nothing when have_matrices is
 * already 1.  Errors: RFBI_EINVAL (NULL), RFBI_ESING, RFBI_ELAPACK.
 */
int model_build_matrices(model *mdl);

/*
 * Name and unit of output k (0 <= k < nq): "y3", "m"; "ab", "m/s^2".
 * Writes at most size bytes into name.  Errors: RFBI_EINVAL.
 */
int model_output_name(const model *mdl, size_t k, char *name, size_t size,
                      const char **unit);

/*
 * THE OUTPUT API: every caller sizes its result arrays with model_nq and
 * turns names into indices with model_output_index, so the order above is
 * written in one place.
 */

/* The number of outputs of N stories on base: 4N + 6 isolated, 4N + 2
   fixed (0 for N < 1 or N > MODEL_N_MAX). */
size_t model_nq(size_t N, model_base base);

/* The name and unit of output k of any model of N stories on base, as
   model_output_name.  Errors: RFBI_EINVAL (k >= model_nq, or name too small). */
int model_output_label(size_t N, model_base base, size_t k, char *name, size_t size,
                       const char **unit);

/* The index of the output called name ("y3", "ab", "Vb") of N stories on
   base.  Errors: RFBI_EINVAL (no such output: "yb" on a fixed base, "y9"
   for N = 5, ...). */
int model_output_index(size_t N, model_base base, const char *name, size_t *k);

/*
 * The nq outputs (the order above) of a state of the equations of motion
 * whose forces need not be linear (a friction base, timehist.h): q, v and
 * qdd are the [n] displacements, velocities and accelerations of the
 * degrees of freedom, ag the ground acceleration (m/s^2), so that
 * a_i = ag + q''_b + q''_i (isolated) and a_b = ag + q''_b.  For the linear
 * model this equals L x (with qdd from the equations of motion).
 * Never fails on valid pointers; writes out[0..nq-1].
 */
void model_state_outputs(const model *mdl, const double *q, const double *v, const double *qdd,
                         double ag, double *out);

/* Index of the first output of each kind in the output order above. */
size_t model_output_first(const model *mdl, char kind /* 'y','v','a','d'; 'x': V, Vb, yt */);

/* The largest superstructure damping ratio the configuration accepts (a
   critically damped mode; the domain of problem.h's keys, for the ratios
   that are not one of its fields). */
#define MODEL_XI_MAX 1.0

/* Fill p with MODEL.md's figure defaults (N = 5, set A, Ts = 0.5 s,
   Tb = 2 s, xi_b = xi_e = 0.10, alpha = 1, modal, total, isolated). */
void model_params_default(model_params *p);

/* Table 2 damping sets: A = (0.05, 0.07, 0.10, 0.12, 0.14),
   B = (0.10, 0.14, 0.20, 0.24, 0.28).  Fills xi[0..N-1]; for N != 5 the
   first min(N, 5) values are used and modes above the fifth take the fifth
   value.  set is 'A' or 'B'.  Errors: RFBI_EINVAL. */
int model_damping_set(char set, size_t n_stories, double *xi);

#endif
