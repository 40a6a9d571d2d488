/*
 * linearize.c — the xi_e root solve of Eq. (7); see linearize.h.
 */
#include "core/linearize.h"
#include "core/errors.h"

#include <float.h>
#include <math.h>
#include <string.h>

void linearize_opts_default(linearize_opts *o)
{
    o->xtol = 1e-10;
    o->max_iter = 200;
    o->xi_max = 1e8;
    o->method = LINEARIZE_LYAPUNOV;
    covariance_quad_opts_default(&o->quad);
}

typedef struct {
    model *iso;
    covariance_workspace *w;
    model_params p;
    const spectrum_params *sp;
    const spectrum_filter *f;
    const linearize_opts *o;
    double K;
    double *var;
    unsigned evals;
    double sigma_vb;
} h_ctx;

/* g(x) = x sigma_vb(x) - K. */
static int h_eval(h_ctx *c, double x, double *g)
{
    c->p.xi_e = x;
    /* the Lyapunov route needs the modal description only (covariance.h) */
    int st = c->o->method == LINEARIZE_QUADRATURE ? model_build(c->iso, &c->p)
                                                  : model_build_modes(c->iso, &c->p);
    if (st != RFBI_OK)
        return st;
    if (c->o->method == LINEARIZE_QUADRATURE)
        st = covariance_quadrature(c->w, c->iso, c->sp, &c->o->quad, c->var, NULL);
    else
        st = covariance_lyapunov(c->w, c->iso, c->f, c->var);
    if (st != RFBI_OK)
        return st;
    c->evals++;
    c->sigma_vb = sqrt(c->var[model_output_first(c->iso, 'v') + c->iso->N]);
    *g = x * c->sigma_vb - c->K;
    return RFBI_OK;
}

int linearize_solve(model *iso, model *fixed, covariance_workspace *w, const model_params *p,
                    const spectrum_params *sp, const spectrum_filter *f, double mu,
                    const linearize_opts *opts, double *var, linearize_result *out)
{
    if (!iso || !fixed || !w || !p || !sp || !f || !var || !out || !(mu >= 0.0) || !isfinite(mu) ||
        iso->base != MODEL_BASE_ISOLATED || fixed->base != MODEL_BASE_FIXED ||
        iso->N != p->n_stories || fixed->N != p->n_stories)
        return RFBI_EINVAL;
    linearize_opts o;
    linearize_opts_default(&o);
    if (opts)
        o = *opts;
    if (!(o.xtol > 0.0) || o.max_iter < 1 || !(o.xi_max > 0.0))
        return RFBI_EINVAL;
    memset(out, 0, sizeof *out);

    h_ctx c = {iso, w, *p, sp, f, &o, 0.0, var, 0, 0.0};
    int st = RFBI_OK;

    /* Locking limit from the fixed-base building (mass-independent ratio). */
    model_params pf = *p;
    pf.base = MODEL_BASE_FIXED;
    double var_F = INFINITY;
    st = model_build_modes(fixed, &pf);
    if (st == RFBI_OK) {
        /* the isolated model supplies m_b and M_t for this alpha */
        c.p.xi_e = 0.0;
        st = model_build_modes(iso, &c.p);
    }
    if (st == RFBI_OK)
        st = covariance_lock_force(w, fixed, iso->m_b, f, &var_F);
    if (st != RFBI_OK)
        goto done;
    const double M_t = iso->M_t, m_ref = iso->m_ref, wb = iso->omega_b;
    const double sigma_F = sqrt(var_F);
    out->mu_lock = isfinite(sigma_F) ? sigma_F * sqrt(M_PI / 2.0) / (M_t * RFBI_G) : INFINITY;
    c.K = (M_t / m_ref) * mu * RFBI_G / (sqrt(2.0 * M_PI) * wb);

    if (mu == 0.0) { /* xi_e = 0 exactly */
        double g;
        st = h_eval(&c, 0.0, &g);
        if (st == RFBI_OK) {
            out->xi_e = 0.0;
            out->sigma_vb = c.sigma_vb;
        }
        goto done;
    }
    if (mu >= out->mu_lock) {
        out->locked = 1;
        out->xi_e = INFINITY;
        out->sigma_vb = 0.0;
        goto done;
    }

    /* Bracket: g(0) = -K < 0; grow hi until g(hi) > 0. */
    double a = 0.0, fa = -c.K, b = 0.1, fb;
    for (;;) {
        if ((st = h_eval(&c, b, &fb)) != RFBI_OK)
            goto done;
        if (fb >= 0.0)
            break;
        a = b;
        fa = fb;
        b *= 4.0;
        if (b > o.xi_max) {
            st = RFBI_ENOCONV;
            goto done;
        }
    }
    /* Brent's method on [a, b] with g(a) < 0 <= g(b). */
    double cc = a, fc = fa, d = b - a, e = d;
    for (;;) {
        if ((fb > 0.0) == (fc > 0.0)) {
            cc = a;
            fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b; b = cc; cc = a;
            fa = fb; fb = fc; fc = fa;
        }
        const double tol = 2.0 * DBL_EPSILON * fabs(b) + 0.5 * o.xtol;
        const double m = 0.5 * (cc - b);
        if (fabs(m) <= tol || fb == 0.0)
            break;
        if (c.evals >= o.max_iter) {
            st = RFBI_ENOCONV;
            goto done;
        }
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            double s = fb / fa, pp, q;
            if (a == cc) { /* secant */
                pp = 2.0 * m * s;
                q = 1.0 - s;
            } else { /* inverse quadratic interpolation */
                const double qq = fa / fc, r = fb / fc;
                pp = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (pp > 0.0)
                q = -q;
            else
                pp = -pp;
            if (2.0 * pp < fmin(3.0 * m * q - fabs(tol * q), fabs(e * q))) {
                e = d;
                d = pp / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += fabs(d) > tol ? d : (m > 0.0 ? tol : -tol);
        if ((st = h_eval(&c, b, &fb)) != RFBI_OK)
            goto done;
    }
    /* leave iso built at the root */
    if (c.p.xi_e != b && (st = h_eval(&c, b, &fb)) != RFBI_OK)
        goto done;
    out->xi_e = b;
    out->sigma_vb = c.sigma_vb;
done:
    out->iterations = c.evals;
    return st;
}
