/*
 * rfbi.h — rfbi's public API: the one header a program or a binding needs.
 * Every name is prefixed rfbi_; the configuration is an opaque object set
 * key by key with the CLI's own keys and values (`rfbi sigma --help`), so a
 * binding never needs the size or layout of a struct.
 *
 *   rfbi_config *c;
 *   rfbi_config_alloc(&c);
 *   rfbi_config_set(c, "Ts", "0.8");
 *   rfbi_config_set(c, "mu", "0.04");
 *   size_t nq;
 *   rfbi_output_count(c, &nq);
 *   double sigma[nq];
 *   rfbi_sigma(c, sigma, nq);          // or the status and rfbi_config_error(c)
 *   rfbi_config_free(c);
 *
 * ERRORS.  Every function returns a status (RFBI_OK, or one of the codes
 * of rfbi_status below; rfbi_strerror names it) and, for a bad key or value
 * or a numerical failure, leaves a one-line message in rfbi_config_error(c).
 *
 * THREADS.  A configuration is used by one thread at a time; distinct
 * configurations may be used by as many threads at once.  The computing
 * functions run on the configuration's threads= threads (0: one per
 * processor) and return when done.
 *
 * UNITS.  SI throughout, as `rfbi sigma` prints them.
 *
 * LINKING.  Self-contained: installed as <rfbi/rfbi.h>, it needs only
 * `pkg-config --cflags rfbi` (-I$includedir) and includes nothing but
 * <stddef.h>; C and C++ alike (docs/library.md).  The shared library
 * exports the rfbi_ functions below and nothing else.
 */
#ifndef RFBI_API_H
#define RFBI_API_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/*
 * The status codes.  Inside rfbi they are core/errors.h's, which shares
 * this block's include guard, so that whichever of the two headers comes
 * first defines them once; the values are the same (core/errors.h's
 * numbering, checked by the static assertion below when rfbi is built).
 */
#ifndef RFBI_ERRORS_H
#define RFBI_ERRORS_H
typedef enum {
    RFBI_OK = 0,         /* success */
    RFBI_EINVAL = 1,     /* an argument is out of its documented domain */
    RFBI_ENOMEM = 2,     /* an allocation failed */
    RFBI_ESING = 3,      /* a linear system or matrix equation is singular */
    RFBI_EUNSTABLE = 4,  /* the system is not asymptotically stable (undamped mode) */
    RFBI_ENOCONV = 5,    /* an iteration did not converge within its limits */
    RFBI_ELAPACK = 6,    /* LAPACK reported an illegal argument or a failure */
    RFBI_EIO = 7,        /* a file could not be read or written */
    RFBI_EFORMAT = 8,    /* input text is malformed (config, record, template) */
    RFBI_EILLCOND = 9,   /* a result's own error estimate exceeds its tolerance, and no
                            other route passed its check */
    RFBI_EOVERFLOW = 10, /* a result or intermediate is not finite (overflow) */
    RFBI_ELIMIT = 11,    /* a documented work limit is exceeded (the input asks too much) */
    RFBI_NSTATUS = 12    /* number of codes; not a status */
} rfbi_status;

/* A static English sentence for the code; never NULL. */
const char *rfbi_strerror(int status);

/* Standard gravity, m/s^2 (mu_norm = mu g / sigma_ag). */
#define RFBI_G 9.80665
#elif !defined(__cplusplus)
/* core/errors.h came first (rfbi's own sources): its codes must be these */
_Static_assert(RFBI_OK == 0 && RFBI_EINVAL == 1 && RFBI_ENOMEM == 2 && RFBI_ESING == 3 &&
                   RFBI_EUNSTABLE == 4 && RFBI_ENOCONV == 5 && RFBI_ELAPACK == 6 &&
                   RFBI_EIO == 7 && RFBI_EFORMAT == 8 && RFBI_EILLCOND == 9 &&
                   RFBI_EOVERFLOW == 10 && RFBI_ELIMIT == 11 && RFBI_NSTATUS == 12,
               "rfbi.h's status codes differ from core/errors.h's");
#endif

typedef struct rfbi_config rfbi_config;

/* The library's version, "MAJOR.MINOR.PATCH": the same as
   `pkg-config --modversion rfbi` and the shared library's file name
   (librfbi.so.MAJOR.MINOR.PATCH).  `rfbi --version` gives the build's
   commit instead. */
const char *rfbi_version(void);

/* A configuration at rfbi's defaults (MODEL.md's figure defaults).  Errors:
   RFBI_ENOMEM. */
int rfbi_config_alloc(rfbi_config **out);

/* NULL-safe. */
void rfbi_config_free(rfbi_config *c);

/* Set key to value (text, as on the command line: "Ts", "0.8").  Errors:
   RFBI_EINVAL (an unknown key or a bad value: rfbi_config_error says which). */
int rfbi_config_set(rfbi_config *c, const char *key, const char *value);

/* The message of the last error on c ("" when none); owned by c. */
const char *rfbi_config_error(const rfbi_config *c);

/* The number of outputs of c's building (4N + 6 isolated, 4N + 2 fixed).
   Errors: RFBI_EINVAL (the keys do not fit together). */
int rfbi_output_count(rfbi_config *c, size_t *nq);

/* The name ("y5", "ab", "Vb") and unit ("m", "m/s^2", "N") of output k;
   unit may be NULL.  Errors: RFBI_EINVAL. */
int rfbi_output_name(rfbi_config *c, size_t k, char *name, size_t size, const char **unit);

/*
 * The standard deviation of every output of c, into sigma[0..n) (n at least
 * rfbi_output_count).  When mu is given, rfbi_linearization then gives what
 * the solve of Eq. (7) found.  Errors: RFBI_EINVAL, and the engine's
 * numerical codes (the message says why).
 */
int rfbi_sigma(rfbi_config *c, double *sigma, size_t n);

/* What the last rfbi_sigma of c found: xi_e used, the sigma evaluations of
   its solve, whether the linearized isolator locks and at which mu'.  Any
   pointer may be NULL.  Errors: RFBI_EINVAL (no rfbi_sigma yet). */
int rfbi_linearization(const rfbi_config *c, double *xi_e, unsigned *iterations, int *locked,
                       double *mu_lock);

/* The story height h (m) of c, for the drift ratios r_i = d_i / h that
   rfbi sigma prints after the outputs; and from the last rfbi_sigma the RMS
   ground acceleration sigma_ag (m/s^2; INFINITY for white noise) and, with
   mu given and an input that is not white noise, the normalized friction
   mu' g / sigma_ag (NaN otherwise).  Any pointer may be NULL.  Errors:
   RFBI_EINVAL (no rfbi_sigma yet). */
int rfbi_intensity(const rfbi_config *c, double *h, double *sigma_ag, double *mu_norm);

/* The one-sided PSDs at f Hz: row[0] the input Phi_g (m^2/s^3), row[1 + k]
   that of output k; row holds n >= 1 + rfbi_output_count.  Errors: as
   rfbi_sigma. */
int rfbi_psd(rfbi_config *c, double f, double *row, size_t n);

/*
 * The Monte Carlo ensemble of c (keys samples, seed, duration, transient,
 * dt, substeps, integrator, threads; mu on the isolated base), per output k:
 * stat[4 k + 0] sigma_mc, [4 k + 1] and [4 k + 2] its interval, [4 k + 3]
 * the equivalent-linearization sigma of the same mu; stat holds n >= 4 nq.
 * Errors: as rfbi_sigma.
 */
int rfbi_montecarlo(rfbi_config *c, double *stat, size_t n);

/*
 * The nonlinear stick-slip history of c under its record (record=FILE or
 * sample), integrated exactly (integrator=rk4: the check; substeps a
 * floor): *rows rows of *cols values, one a point of the ground motion
 * (output_dt is not used), row i = t, ag, then every output of
 * rfbi_output_name's order at t.  *out is allocated (free it with
 * rfbi_free).  Errors: RFBI_EINVAL (no record, a bad record: the message
 * names file:line), and the integrator's.
 */
int rfbi_timehist(rfbi_config *c, double **out, size_t *rows, size_t *cols);

/* Free what rfbi_timehist allocated; NULL-safe. */
void rfbi_free(void *p);

#ifdef __cplusplus
}
#endif

#endif
