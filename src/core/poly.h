/*
 * poly.h — real polynomials p(t) = sum_k c[k] t^k: the value by Horner's
 * rule (for a root's iterations, p and p' by the second-order rule in t^2,
 * whose four sums run side by side), and a root on a bracket by Newton's
 * method kept inside the bracket
 * (a step that would leave it, or would not halve the step before,
 * bisects: Press et al., Numerical Recipes, 3rd ed., rtsafe), for the
 * events and peaks located inside a time step.
 */
#ifndef POLY_H
#define POLY_H

#include <stddef.h>

/* p(t) for the degree-K coefficients c[0..K].  Never fails. */
double poly_eval(const double *c, size_t K, double t);

/*
 * A root of p on [lo, hi] with p(lo) = plo and p(hi) = phi of opposite
 * signs (plo = 0 counts as plo's side: the root returned is then inside),
 * to tol (> 0): *t is the iterate once a step falls below tol / 2 or the
 * bracket below tol.  Errors:
 * RFBI_EINVAL (no sign change, tol not positive), RFBI_ENOCONV (200
 * iterations: tol below the rounding of t).
 */
int poly_root(const double *c, size_t K, double lo, double hi, double plo, double phi,
              double tol, double *t);

/*
 * The cubic Hermite interpolant of y(0) = y0, y(len) = y1, y'(0) = d0,
 * y'(len) = d1 with d0 d1 < 0 has exactly one stationary point inside
 * (0, len): *t receives it and the return value is the interpolant there.
 * Its error is at most len^4 max|y''''| / 384 (Burden & Faires, Numerical
 * Analysis, Thm. 3.9).  Never fails (d0 d1 >= 0: *t = 0, returns y0).
 */
double poly_hermite_extremum(double y0, double y1, double d0, double d1, double len, double *t);

#endif
