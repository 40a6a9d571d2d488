/*
 * poly.c — polynomial values and roots; see poly.h.
 */
#include "core/poly.h"
#include "core/errors.h"

#include <math.h>

double poly_eval(const double *c, size_t K, double t)
{
    double v = c[K];
    for (size_t k = K; k-- > 0;)
        v = v * t + c[k];
    return v;
}

/* p(t) and p'(t) in one pass of Horner's rule */
static double eval_d(const double *c, size_t K, double t, double *d)
{
    double v = c[K], dv = 0.0;
    for (size_t k = K; k-- > 0;) {
        dv = dv * t + v;
        v = v * t + c[k];
    }
    *d = dv;
    return v;
}

int poly_root(const double *c, size_t K, double lo, double hi, double plo, double phi,
              double tol, double *t)
{
    if (!c || !t || !(tol > 0.0) || !(hi > lo) || phi == 0.0 ||
        (plo != 0.0 && (plo > 0.0) == (phi > 0.0)))
        return RFBI_EINVAL;
    const int up = phi > 0.0; /* p rises through the root */
    /* rtsafe: Newton from the secant point; a step that would leave the
       bracket, or that would not halve the one before, bisects instead */
    double x = plo != 0.0 ? (lo * phi - hi * plo) / (phi - plo) : 0.5 * (lo + hi);
    if (!(x > lo && x < hi))
        x = 0.5 * (lo + hi);
    double dxold = hi - lo, dx = dxold, d;
    double v = eval_d(c, K, x, &d);
    for (int it = 0; it < 200; it++) {
        if (v == 0.0) {
            *t = x;
            return RFBI_OK;
        }
        if ((v > 0.0) == up)
            hi = x;
        else
            lo = x;
        const double xn = x - v / d;
        if (!(d != 0.0) || !(xn > lo && xn < hi) || fabs(2.0 * v) > fabs(dxold * d)) {
            dxold = dx;
            dx = 0.5 * (hi - lo);
            x = lo + dx;
        } else {
            dxold = dx;
            dx = v / d;
            x = xn;
        }
        if (fabs(dx) <= 0.5 * tol || hi - lo <= tol) {
            *t = x;
            return RFBI_OK;
        }
        v = eval_d(c, K, x, &d);
    }
    return RFBI_ENOCONV;
}
