/*
 * poly.c — polynomial values and roots; see poly.h.
 */
#include "core/poly.h"
#include "core/errors.h"

#include <float.h>
#include <math.h>

double poly_eval(const double *c, size_t K, double t)
{
    double v = c[K];
    for (size_t k = K; k-- > 0;)
        v = v * t + c[k];
    return v;
}

/* p(t) and p'(t) by Horner's rule in t^2 on the even and the odd
   coefficients, p = E(t^2) + t O(t^2) and p' = E'(t^2) + t O'(t^2) (E' the
   even coefficients of p', (k + 1) c[k + 1]): four sums of K / 2 terms that
   do not wait on each other, where one pass of Horner's rule chains 2 K
   products and sums (Knuth, TAOCP vol. 2, 4.6.4: the second-order rule).
   The rounding is Horner's, of a polynomial in t^2. */
static double eval_d(const double *c, size_t K, double t, double *d)
{
    const double t2 = t * t;
    /* p: even powers 0, 2, ..., odd 1, 3, ... */
    size_t k = K;
    double pe = 0.0, po = 0.0, de = 0.0, dd = 0.0;
    /* from the top down, two coefficients of p (and of p') a pass */
    if (k % 2 == 1) {
        po = c[k];                  /* t^k, k odd: O's top */
        de = (double)k * c[k];      /* p' term t^(k-1), k - 1 even: E' top */
        k--;
    }
    for (;; k -= 2) {
        /* k even here: c[k] joins E; k c[k] (t^(k-1), odd) joins O' */
        pe = pe * t2 + c[k];
        if (k == 0)
            break;
        dd = dd * t2 + (double)k * c[k];
        po = po * t2 + c[k - 1];
        de = de * t2 + (double)(k - 1) * c[k - 1];
    }
    *d = de + t * dd;
    return pe + t * po;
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

double poly_hermite_extremum(double y0, double y1, double d0, double d1, double len, double *t)
{
    *t = 0.0;
    if (!((d0 > 0.0 && d1 < 0.0) || (d0 < 0.0 && d1 > 0.0)) || !(len > 0.0))
        return y0;
    /* y(u len) = y0 + D0 u + c u^2 + e u^3, u in (0, 1); y'(u) / len =
       D0 + 2 c u + 3 e u^2 = qa u^2 + qb u + qc, of opposite signs at 0 and
       1: one root between, from the quadratic formula in its stable form
       (Press et al., 5.6), bisection only if rounding puts it outside */
    const double D0 = d0 * len, D1 = d1 * len;
    const double c = 3.0 * (y1 - y0) - 2.0 * D0 - D1, e = 2.0 * (y0 - y1) + D0 + D1;
    const double qa = 3.0 * e, qb = 2.0 * c, qc = D0;
    double u = -1.0;
    if (fabs(qa) <= 64.0 * DBL_EPSILON * (fabs(qb) + fabs(qc))) {
        if (qb != 0.0)
            u = -qc / qb;
    } else {
        const double disc = fmax(qb * qb - 4.0 * qa * qc, 0.0);
        const double q = -0.5 * (qb + (qb >= 0.0 ? sqrt(disc) : -sqrt(disc)));
        const double r1 = q / qa, r2 = q != 0.0 ? qc / q : -1.0;
        u = r1 >= 0.0 && r1 <= 1.0 ? r1 : r2;
    }
    if (!(u >= 0.0 && u <= 1.0)) {
        double lo = 0.0, hi = 1.0;
        const int up = D0 < 0.0; /* the derivative rises through its root */
        for (int it = 0; it < 60; it++) {
            const double m = 0.5 * (lo + hi), qm = qc + m * (qb + qa * m);
            if ((qm > 0.0) == up)
                hi = m;
            else
                lo = m;
        }
        u = 0.5 * (lo + hi);
    }
    *t = u * len;
    return y0 + u * (D0 + u * (c + u * e));
}
