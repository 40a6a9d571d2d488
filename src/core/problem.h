/*
 * problem.h — one stochastic problem, typed: the structure (model_params),
 * the input spectrum (spectrum_params), the friction coefficient mu' when the
 * equivalent damping is to be solved from it (Eq. (7)), and the route that
 * computes the variances.  This is what the engine, the sweeps, the Monte
 * Carlo, the figures and the report take; text never reaches this layer
 * (input/config.h turns keys into a problem once, at the edge).
 *
 * A problem_param names one real-valued field that a sweep may set
 * (problem_set), in the units of its configuration key: S0 in cm^2/s^3
 * (Table 1), every other in SI.  Setting a field checks its own domain
 * only; which fields a given input uses (S0 only for a custom
 * Clough-Penzien input, G0 only for white noise, mu and xi_e exclusive) is
 * the configuration layer's concern, checked once for a whole sweep.
 */
#ifndef RFBI_PROBLEM_H
#define RFBI_PROBLEM_H

#include "core/model.h"
#include "core/sbuf.h"
#include "core/spectrum.h"

#include <stddef.h>

typedef enum { PROBLEM_LYAPUNOV = 0, PROBLEM_QUADRATURE } problem_method;

typedef struct {
    model_params model;        /* the building and isolator, xi[] filled */
    spectrum_params spectrum;  /* the ground motion */
    int have_mu;               /* 1: xi_e is solved from mu (model.xi_e ignored) */
    double mu;                 /* friction coefficient mu' (>= 0) */
    problem_method method;     /* the exact route of the variances */
} problem;

typedef enum {
    PROBLEM_TS = 0, PROBLEM_TB, PROBLEM_XI_B, PROBLEM_XI_E, PROBLEM_MU, PROBLEM_ALPHA,
    PROBLEM_G0, PROBLEM_S0, PROBLEM_FC, PROBLEM_XI_C, PROBLEM_FG, PROBLEM_XI_G, PROBLEM_FM,
    PROBLEM_XI_M, PROBLEM_MU_NORM, PROBLEM_NPARAMS
} problem_param;

/* The configuration key of param ("Ts", "S0", ...); NULL when out of range. */
const char *problem_param_name(problem_param param);

/* The param whose key is name.  Errors: RFBI_EINVAL (no such param). */
int problem_param_find(const char *name, problem_param *out);

/*
 * The domain of param (units of its key): lo < value (lo_open) or
 * lo <= value, and value <= hi; unit "" for a ratio.  Each output may be
 * NULL.  Inside it every sigma is checked (covariance.h): accurate to the
 * check's tolerance, or an ill-conditioned error.  Ts 0.01..10 s,
 * Tb 0.5..20 s, xi_b 0..1, xi_e 0..10, mu 0..0.5, alpha 0.1..10,
 * G0 (0, 1e6] m^2/s^3, S0 (0, 1e8] cm^2/s^3, fc fg fm 0.001..100 Hz,
 * xi_c xi_m 0.001..10, xi_g 0..10, mu_norm 0..100.
 * Errors: RFBI_EINVAL (no such param).
 */
int problem_param_domain(problem_param param, double *lo, double *hi, int *lo_open,
                         const char **unit);

/*
 * The domain of param as an inequality for messages and --help, e.g.
 * "0.01 <= Ts <= 10 s" or "0 < G0 <= 1e+06 m^2/s^3" (bounds %g), into
 * buf (len bytes, always terminated; cut if too short).  Returns buf, or ""
 * for no such param.
 */
const char *problem_param_domain_text(problem_param param, char *buf, size_t len);

/* 1 if value is finite and inside param's domain, else 0. */
int problem_param_in_domain(problem_param param, double value);

/*
 * Set param to value (units of its key, above), inside its domain
 * (problem_param_domain).  Setting
 * mu sets have_mu.  mu_norm is the normalized friction mu' g / sigma_ag
 * (MODEL.md, "Intensity"): it sets mu = mu_norm sigma_ag / g with sigma_ag
 * the RMS ground acceleration of p's spectrum as it stands (so set the
 * spectrum first), and reads back as mu g / sigma_ag.  Errors: RFBI_EINVAL
 * (value not finite or out of its domain, or mu_norm on a white input,
 * whose sigma_ag is infinite; p is then unchanged), and those of
 * spectrum_filter_init (mu_norm).
 */
int problem_set(problem *p, problem_param param, double value);

/* The value of param in the units of its key; NAN when out of range (and
   mu_norm without mu, or on a white input). */
double problem_get(const problem *p, problem_param param);

/*
 * Append the canonical text of p to out: every field in a fixed order,
 * doubles as %.17g, so two problems give the same text exactly when they
 * compute the same thing.  The route (method) is left out: both routes
 * compute the same sigma, and the report checks that they do for every
 * problem it caches.  A cache key (qcache.h), never parsed back.
 * Errors: those of the builder (RFBI_ENOMEM).
 */
int problem_canonical(const problem *p, sbuf *out);

#endif
