/*
 * errors.h — status codes shared by every module of rfbi.
 *
 * Every public function of every module returns one of these codes; outputs
 * are written through pointer arguments given last.  Module code never prints
 * and never exits: the caller (main) turns a status into a message with
 * rfbi_strerror() and decides the exit status.
 */
#ifndef RFBI_ERRORS_H
#define RFBI_ERRORS_H

typedef enum {
    RFBI_OK = 0,      /* success */
    RFBI_EINVAL,      /* an argument is out of its documented domain */
    RFBI_ENOMEM,      /* an allocation failed */
    RFBI_ESING,       /* a linear system or matrix equation is singular */
    RFBI_EUNSTABLE,   /* the system is not asymptotically stable (undamped mode) */
    RFBI_ENOCONV,     /* an iteration did not converge within its limits */
    RFBI_ELAPACK,     /* LAPACK reported an illegal argument or a failure */
    RFBI_EIO,         /* a file could not be read or written */
    RFBI_EFORMAT,     /* input text is malformed (config, record, template) */
    RFBI_EILLCOND,    /* a result's own error estimate exceeds its tolerance, and no
                         other route passed its check */
    RFBI_EOVERFLOW,   /* a result or intermediate is not finite (overflow) */
    RFBI_ELIMIT,      /* a documented work limit is exceeded (the input asks too much) */
    RFBI_NSTATUS      /* number of codes; not a status */
} rfbi_status;

/* A static English sentence for the code; never NULL. */
const char *rfbi_strerror(int status);

/* Standard gravity, m/s^2 (MODEL.md "Units and constants"). */
#define RFBI_G 9.80665

#endif
