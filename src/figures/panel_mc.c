/*
 * panel_mc.c — the data of the Monte Carlo statistics panels (figdef.h):
 * mcstat (statistics of each curve over a key), mcpsd (the ensemble PSD
 * beside the linearization's) and mcmap (one statistic over two keys).
 * Every value comes from nlstats.h's cached vectors, so the report's
 * queries of the same configuration give the figure's numbers.
 */
#include "figures/panel_impl.h"
#include "core/errors.h"
#include "core/sweep.h"
#include "nonlinear/montecarlo.h"
#include "nonlinear/nlstats.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Statistic stat of output k (k < 0: the isolator's) from vector v of nq
   outputs; a value that is not finite (a fractile's bound the sample is too
   small for, a ratio to a zero sigma) is RFBI_EINVAL with its cause in err,
   never a NaN in the data. */
static int stat_of(const double *v, size_t nq, long k, const char *stat, double *out,
                   char *err, size_t errlen)
{
    const int st = k < 0 ? nlstats_mc_base_stat(v + NLSTATS_MC_PER * nq, stat, out)
                         : nlstats_mc_stat(v + NLSTATS_MC_PER * (size_t)k, stat, out);
    if (st == RFBI_OK && !isfinite(*out)) {
        snprintf(err, errlen, "the statistic '%s' is not finite (%g): too few samples for a "
                              "fractile's bound, or a ratio to a zero sigma",
                 stat, *out);
        return RFBI_EINVAL;
    }
    return st;
}

/* Each curve's finished configuration into cc, with its quantities' indices
   (-1: 'base', the isolator) into idx; extra keys for every curve (NULL:
   none). */
static int curves_of(const figdef_file *f, const figdef_panel *p, const char *extra, config *cc,
                     long (*idx)[FIGDEF_MAX_Q], char *err, size_t errlen)
{
    for (size_t ci = 0; ci < p->ncurves; ci++) {
        const figdef_curve *cv = &p->curves[ci];
        int st = panel_curve_config(f, cv, extra, &cc[ci], err, errlen);
        if (st == RFBI_OK)
            st = config_finish(&cc[ci], err, errlen);
        if (st != RFBI_OK)
            return st;
        const int iso = cc[ci].prob.model.base == MODEL_BASE_ISOLATED;
        for (size_t q = 0; q < p->nq; q++) {
            idx[ci][q] = strcmp(p->q[q], "base") ? panel_output_index(&cc[ci], p->q[q]) : -1;
            if ((idx[ci][q] < 0 && strcmp(p->q[q], "base")) || (idx[ci][q] < 0 && !iso)) {
                snprintf(err, errlen, "%s:%d: panel [%s]: quantity '%s' is not an output here",
                         f->path, cv->line, p->id, p->q[q]);
                return RFBI_EINVAL;
            }
        }
        if (iso && !cc[ci].prob.have_mu && strcmp(p->x, "mu") && strcmp(p->x, "mu_norm") &&
            strcmp(p->y, "mu") && strcmp(p->y, "mu_norm")) {
            snprintf(err, errlen, "%s:%d: panel [%s]: a Monte Carlo curve on the isolated base "
                                  "needs mu= or mu_norm=",
                     f->path, cv->line, p->id);
            return RFBI_EINVAL;
        }
    }
    return RFBI_OK;
}

static void header(sbuf *dat, const figdef_file *f, const figdef_panel *p, const char *what)
{
    sbuf_printf(dat, "# rfbi figure data: panel %s of %s (%s)\n", p->id, f->id, f->path);
    sbuf_printf(dat, "# %s\n", p->title);
    sbuf_printf(dat, "# x: %s; y: %s, of %s", p->x, what, p->q[0]);
    for (size_t q = 1; q < p->nq; q++)
        sbuf_printf(dat, ", %s", p->q[q]);
    sbuf_puts(dat, " (SI units)\n");
    panel_dat_curves(dat, f, p, 0);
}

/* mcstat: at each x, each curve's statistics of each quantity. */
static int data_mcstat(engine *e, qcache *qc, const figdef_file *f, const figdef_panel *p,
                       config *cc, long (*idx)[FIGDEF_MAX_Q], sbuf *dat, panel_grid *grid,
                       char *err, size_t errlen)
{
    const size_t np = p->npoints, per = p->nq * p->nstat, nc = 1 + p->ncurves * per;
    double *v = malloc(np * nc * sizeof *v);
    char why[160] = "";
    int st = v ? RFBI_OK : RFBI_ENOMEM;
    for (size_t i = 0; st == RFBI_OK && i < np; i++) {
        v[i * nc] = sweep_axis_value(&p->axis, i);
        for (size_t ci = 0; ci < p->ncurves && st == RFBI_OK; ci++) {
            problem pr = cc[ci].prob;
            if ((st = problem_set(&pr, p->axis.param, v[i * nc])) != RFBI_OK)
                break;
            montecarlo_opts mo;
            config_montecarlo_opts(&cc[ci], &mo);
            const double *sv = NULL;
            size_t nq = 0;
            st = nlstats_mc(e, &pr, &mo, qc, &sv, &nq);
            for (size_t q = 0; q < p->nq && st == RFBI_OK; q++)
                for (size_t s = 0; s < p->nstat && st == RFBI_OK; s++) {
                    double x;
                    st = stat_of(sv, nq, idx[ci][q], p->stat[s], &x, why, sizeof why);
                    v[i * nc + 1 + ci * per + q * p->nstat + s] = p->scale * x;
                }
            if (st != RFBI_OK && !err[0])
                snprintf(err, errlen, "%s:%d: at %s = %.15g%s%s", f->path, p->curves[ci].line,
                         p->x, v[i * nc], why[0] ? ": " : "", why);
        }
    }
    if (st == RFBI_OK) {
        header(dat, f, p, "Monte Carlo statistics (see columns)");
        sbuf_printf(dat, "# columns: %s", p->x);
        for (size_t ci = 0; ci < p->ncurves; ci++)
            for (size_t q = 0; q < p->nq; q++)
                for (size_t s = 0; s < p->nstat; s++)
                    sbuf_printf(dat, " c%zu_%s_%s", ci + 1, p->q[q], p->stat[s]);
        st = panel_dat_finish(dat, v, np, nc, grid);
    }
    free(v);
    return st;
}

/* mcpsd: the ensemble PSD and the linearization's at the bins in range. */
static int data_mcpsd(engine *e, qcache *qc, const figdef_file *f, const figdef_panel *p,
                      config *cc, sbuf *dat, panel_grid *grid, char *err, size_t errlen)
{
    const size_t per = 2 * p->nq, nc = 1 + p->ncurves * per;
    double *v = NULL;
    size_t np = 0, B0 = 0;
    double df0 = 0.0;
    int st = RFBI_OK;
    for (size_t ci = 0; ci < p->ncurves && st == RFBI_OK; ci++) {
        montecarlo_opts mo;
        config_montecarlo_opts(&cc[ci], &mo);
        const double *sv = NULL;
        size_t B = 0;
        if ((st = nlstats_mc_psd(e, &cc[ci].prob, &mo, qc, &sv, &B)) != RFBI_OK) {
            snprintf(err, errlen, "%s:%d: the ensemble PSD", f->path, p->curves[ci].line);
            break;
        }
        const double df = sv[0];
        if (ci == 0) {
            B0 = B;
            df0 = df;
            for (size_t b = 0; b < B; b++)
                np += (double)b * df >= p->start && (double)b * df <= p->stop;
            if (np < 2 || !(v = malloc(np * nc * sizeof *v))) {
                snprintf(err, errlen, "panel [%s]: fewer than 2 PSD bins in the range", p->id);
                st = np < 2 ? RFBI_EINVAL : RFBI_ENOMEM;
                break;
            }
        } else if (B != B0 || df != df0) {
            snprintf(err, errlen, "%s:%d: panel [%s]: every curve needs the same psd_window and "
                                  "dt",
                     f->path, p->curves[ci].line, p->id);
            st = RFBI_EINVAL;
            break;
        }
        size_t r = 0;
        for (size_t b = 0; b < B; b++) {
            const double fb = (double)b * df;
            if (fb < p->start || fb > p->stop)
                continue;
            v[r * nc] = fb;
            for (size_t q = 0; q < p->nq; q++) {
                /* the q-th psd= output: the panel set psd= to its quantities */
                v[r * nc + 1 + ci * per + 2 * q] = p->scale * sv[3 + 2 * q * B + b];
                v[r * nc + 1 + ci * per + 2 * q + 1] = p->scale * sv[3 + (2 * q + 1) * B + b];
            }
            r++;
        }
    }
    if (st == RFBI_OK) {
        header(dat, f, p, "the Monte Carlo ensemble PSD (Welch), then the equivalent "
                          "linearization's (mc el)");
        sbuf_printf(dat, "# resolution %.17g Hz\n# columns: f", df0);
        for (size_t ci = 0; ci < p->ncurves; ci++)
            for (size_t q = 0; q < p->nq; q++)
                sbuf_printf(dat, " c%zu_%s_mc c%zu_%s_el", ci + 1, p->q[q], ci + 1, p->q[q]);
        st = panel_dat_finish(dat, v, np, nc, grid);
    }
    free(v);
    return st;
}

/* mcmap: the one curve's statistic of its one quantity over x and y, in
   blocks of one x each (gnuplot's grid). */
static int data_mcmap(engine *e, qcache *qc, const figdef_file *f, const figdef_panel *p,
                      config *cc, long (*idx)[FIGDEF_MAX_Q], sbuf *dat, char *err,
                      size_t errlen)
{
    const size_t nx = p->npoints, ny = p->yaxis.count;
    double *z = malloc(nx * ny * sizeof *z);
    char why[160] = "";
    int st = z ? RFBI_OK : RFBI_ENOMEM;
    montecarlo_opts mo;
    config_montecarlo_opts(&cc[0], &mo);
    for (size_t i = 0; i < nx && st == RFBI_OK; i++)
        for (size_t j = 0; j < ny && st == RFBI_OK; j++) {
            problem pr = cc[0].prob;
            const double xv = sweep_axis_value(&p->axis, i), yv = sweep_axis_value(&p->yaxis, j);
            /* the second key first: mu_norm reads the spectrum as it stands */
            st = problem_set(&pr, p->yaxis.param, yv);
            if (st == RFBI_OK)
                st = problem_set(&pr, p->axis.param, xv);
            if (st != RFBI_OK) {
                snprintf(err, errlen, "panel [%s]: %s = %g, %s = %g is outside their domains",
                         p->id, p->x, xv, p->y, yv);
                break;
            }
            const double *sv = NULL;
            size_t nq = 0;
            double x = 0.0;
            st = nlstats_mc(e, &pr, &mo, qc, &sv, &nq);
            if (st == RFBI_OK)
                st = stat_of(sv, nq, idx[0][0], p->stat[0], &x, why, sizeof why);
            if (st != RFBI_OK && !err[0])
                snprintf(err, errlen, "%s:%d: at %s = %.15g, %s = %.15g%s%s", f->path,
                         p->curves[0].line, p->x, xv, p->y, yv, why[0] ? ": " : "", why);
            z[i * ny + j] = p->scale * (p->absval ? fabs(x) : x);
        }
    if (st == RFBI_OK) {
        header(dat, f, p, p->absval ? "|statistic|" : "the statistic");
        sbuf_printf(dat, "# statistic: %s; blocks of one %s each\n# columns: %s %s c1_%s_%s\n",
                    p->stat[0], p->x, p->x, p->y, p->q[0], p->stat[0]);
        for (size_t i = 0; i < nx; i++) {
            for (size_t j = 0; j < ny; j++) {
                const double row[3] = {sweep_axis_value(&p->axis, i),
                                       sweep_axis_value(&p->yaxis, j), z[i * ny + j]};
                panel_dat_rows(dat, row, 1, 3);
            }
            if (i + 1 < nx)
                sbuf_puts(dat, "\n");
        }
        st = sbuf_status(dat);
    }
    free(z);
    return st;
}

int panel_data_mc(engine *e, qcache *qc, const figdef_file *f, const figdef_panel *p,
                  sbuf *dat, panel_grid *grid, char *err, size_t errlen)
{
    config *cc = malloc(p->ncurves * sizeof *cc);
    long idx[FIGDEF_MAX_CURVES][FIGDEF_MAX_Q];
    if (!cc)
        return RFBI_ENOMEM;
    /* mcpsd: the panel's quantities are the curves' PSD outputs */
    char extra[FIGDEF_TEXT] = "";
    if (p->kind == FIGDEF_MCPSD) {
        size_t off = (size_t)snprintf(extra, sizeof extra, "psd=");
        for (size_t q = 0; q < p->nq && off < sizeof extra; q++)
            off += (size_t)snprintf(extra + off, sizeof extra - off, "%s%s", q ? "," : "",
                                    p->q[q]);
    }
    int st = curves_of(f, p, p->kind == FIGDEF_MCPSD ? extra : NULL, cc, idx, err, errlen);
    if (st == RFBI_OK && p->kind == FIGDEF_MCSTAT)
        st = data_mcstat(e, qc, f, p, cc, idx, dat, grid, err, errlen);
    else if (st == RFBI_OK && p->kind == FIGDEF_MCPSD)
        st = data_mcpsd(e, qc, f, p, cc, dat, grid, err, errlen);
    else if (st == RFBI_OK)
        st = data_mcmap(e, qc, f, p, cc, idx, dat, err, errlen);
    free(cc);
    return st;
}
