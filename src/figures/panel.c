/*
 * panel.c — the data of a figure panel; see panel.h.
 */
#include "figures/panel.h"
#include "figures/panel_impl.h"
#include "core/sweep.h"
#include "input/config.h"
#include "core/model.h"
#include "nonlinear/montecarlo.h"
#include "nonlinear/nlstats.h"
#include "nonlinear/record.h"
#include "core/errors.h"
#include "nonlinear/timehist.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Index of output name of the finished configuration c; -1 if none. */
long panel_output_index(const config *c, const char *name)
{
    size_t k;
    return model_output_index(c->prob.model.n_stories, c->prob.model.base, name, &k) == RFBI_OK
               ? (long)k
               : -1;
}

int panel_curve_config(const figdef_file *f, const figdef_curve *cv, const char *extra,
                       config *c, char *err, size_t errlen)
{
    char where[FIGDEF_TEXT + 16];
    snprintf(where, sizeof where, "%s:%d", f->path, cv->line);
    config_default(c);
    if (figdef_apply(c, f->defaults, where, err, errlen) != RFBI_OK ||
        figdef_apply(c, cv->keys, where, err, errlen) != RFBI_OK ||
        (extra && figdef_apply(c, extra, where, err, errlen) != RFBI_OK))
        return RFBI_EINVAL;
    return RFBI_OK;
}

/* The data file's lines shared by every kind: the curves' configurations
   (after the kind's own header lines) ... */
void panel_dat_curves(sbuf *dat, const figdef_file *f, const figdef_panel *p, int with_ratio)
{
    if (p->scale != 1.0)
        sbuf_printf(dat, "# every value is multiplied by %.17g\n", p->scale);
    if (with_ratio && p->ratio[0])
        sbuf_printf(dat, "# every value is divided by that of the same curve with %s\n", p->ratio);
    sbuf_puts(dat, "# every curve: rfbi defaults (rfbi sigma --help), then the figure defaults, then its keys\n");
    for (size_t ci = 0; ci < p->ncurves; ci++)
        sbuf_printf(dat, "# curve %zu \"%s\": %s %s\n", ci + 1, p->curves[ci].legend,
                    f->defaults, p->curves[ci].keys);
}

/* ... and the np rows of nc round-trip numbers (after the columns line). */
void panel_dat_rows(sbuf *dat, const double *v, size_t np, size_t nc)
{
    for (size_t i = 0; i < np; i++) {
        for (size_t k = 0; k < nc; k++) {
            if (k)
                sbuf_puts(dat, " ");
            sbuf_double(dat, v[i * nc + k]);
        }
        sbuf_puts(dat, "\n");
    }
}

static int data_nonlinear(engine *e, qcache *qc, const figdef_file *f, const figdef_panel *p,
                          sbuf *dat, panel_grid *grid, char *err, size_t errlen);

/* The x of the np rows of v (nc columns, x first) into grid (NULL: none). */
int panel_grid_of(const double *v, size_t np, size_t nc, panel_grid *grid)
{
    if (!grid)
        return RFBI_OK;
    grid->n = 0;
    if (!(grid->x = malloc((np ? np : 1) * sizeof *grid->x)))
        return RFBI_ENOMEM;
    for (size_t i = 0; i < np; i++)
        grid->x[i] = v[i * nc];
    grid->n = np;
    return RFBI_OK;
}

int panel_dat_finish(sbuf *dat, const double *v, size_t np, size_t nc, panel_grid *grid)
{
    sbuf_puts(dat, "\n");
    panel_dat_rows(dat, v, np, nc);
    const int st = sbuf_status(dat);
    return st == RFBI_OK ? panel_grid_of(v, np, nc, grid) : st;
}

/* The sigmas of every point of a sweep panel for one curve's finished
   configuration c: s is [npoints x nq]. */
static int sweep_curve(const config *c, const figdef_panel *p, size_t threads, double *s,
                       char *err, size_t errlen)
{
    size_t bad = 0;
    const int st = sweep_sigma(&c->prob, &p->axis, 1, threads, s, NULL, &bad);
    if (st != RFBI_OK && st != RFBI_ENOMEM)
        snprintf(err, errlen, "panel [%s]: at %s = %.15g: %s", p->id, p->x,
                 sweep_axis_value(&p->axis, bad), rfbi_strerror(st));
    return st;
}

/* A psd panel: each curve's response spectra at the range's frequencies. */
static int psd_curves(engine *e, const figdef_file *f, const figdef_panel *p, config *c,
                      double *v, size_t nc, char *err, size_t errlen)
{
    const size_t np = p->npoints;
    double *row = NULL;
    int st = RFBI_OK;
    for (size_t ci = 0; ci < p->ncurves && st == RFBI_OK; ci++) {
        const figdef_curve *cv = &p->curves[ci];
        if ((st = panel_curve_config(f, cv, NULL, c, err, errlen)) != RFBI_OK ||
            (st = config_finish(c, err, errlen)) != RFBI_OK)
            break;
        long idx[FIGDEF_MAX_Q];
        for (size_t q = 0; q < p->nq && st == RFBI_OK; q++) {
            idx[q] = strcmp(p->q[q], "input") == 0 ? -1 : panel_output_index(c, p->q[q]);
            if (idx[q] < 0 && strcmp(p->q[q], "input") != 0) {
                snprintf(err, errlen, "%s:%d: panel [%s]: quantity '%s' is not an output",
                         f->path, cv->line, p->id, p->q[q]);
                st = RFBI_EINVAL;
            }
        }
        engine_result r;
        if (st != RFBI_OK || (st = engine_psd_prepare(e, &c->prob, &r)) != RFBI_OK)
            break;
        free(row);
        if (!(row = malloc((r.nq + 1) * sizeof *row))) {
            st = RFBI_ENOMEM;
            break;
        }
        for (size_t i = 0; i < np && st == RFBI_OK; i++) {
            if ((st = engine_psd_row(e, v[i * nc], row)) != RFBI_OK)
                break;
            for (size_t q = 0; q < p->nq; q++)
                v[i * nc + 1 + ci * p->nq + q] = p->scale * row[idx[q] < 0 ? 0 : 1 + idx[q]];
        }
    }
    free(row);
    return st;
}

/* A sweep panel: each curve's sigmas over the axis, divided by the ratio
   configuration's (ratio=) or by another output of the same point (over=). */
static int sweep_curves(const figdef_file *f, const figdef_panel *p, size_t threads, config *c,
                        config *cr, double *v, size_t nc, char *err, size_t errlen)
{
    const size_t np = p->npoints;
    double *s = NULL, *sr = NULL;
    int st = RFBI_OK;
    for (size_t ci = 0; ci < p->ncurves && st == RFBI_OK; ci++) {
        const figdef_curve *cv = &p->curves[ci];
        if ((st = panel_curve_config(f, cv, NULL, c, err, errlen)) != RFBI_OK)
            break;
        if (p->ratio[0]) {
            *cr = *c;
            if ((st = figdef_apply(cr, p->ratio, f->path, err, errlen)) != RFBI_OK ||
                (st = config_finish(cr, err, errlen)) != RFBI_OK)
                break;
        }
        if ((st = config_finish(c, err, errlen)) != RFBI_OK)
            break;
        long k[FIGDEF_MAX_Q], kr[FIGDEF_MAX_Q], ko = -1;
        for (size_t q = 0; q < p->nq && st == RFBI_OK; q++) {
            if ((k[q] = panel_output_index(c, p->q[q])) < 0) {
                snprintf(err, errlen, "%s:%d: panel [%s]: quantity '%s' is not an output",
                         f->path, cv->line, p->id, p->q[q]);
                st = RFBI_EINVAL;
            } else if (p->ratio[0] && (kr[q] = panel_output_index(cr, p->q[q])) < 0) {
                snprintf(err, errlen, "panel [%s]: the ratio configuration has no '%s'", p->id,
                         p->q[q]);
                st = RFBI_EINVAL;
            }
        }
        if (st == RFBI_OK && p->over[0] && (ko = panel_output_index(c, p->over)) < 0) {
            snprintf(err, errlen, "panel [%s]: key 'over': '%s' is not an output of "
                                  "this configuration", p->id, p->over);
            st = RFBI_EINVAL;
        }
        const size_t nq = model_nq(c->prob.model.n_stories, c->prob.model.base);
        const size_t nqr = p->ratio[0] ? model_nq(cr->prob.model.n_stories, cr->prob.model.base) : 0;
        free(s);
        free(sr);
        s = malloc(np * nq * sizeof *s);
        sr = nqr ? malloc(np * nqr * sizeof *sr) : NULL;
        if (st == RFBI_OK && (!s || (nqr && !sr)))
            st = RFBI_ENOMEM;
        if (st == RFBI_OK)
            st = sweep_curve(c, p, threads, s, err, errlen);
        if (st == RFBI_OK && nqr)
            st = sweep_curve(cr, p, threads, sr, err, errlen);
        for (size_t i = 0; i < np && st == RFBI_OK; i++)
            for (size_t q = 0; q < p->nq; q++) {
                double y = s[i * nq + (size_t)k[q]];
                if (nqr)
                    y /= sr[i * nqr + (size_t)kr[q]];
                if (ko >= 0)
                    y /= s[i * nq + (size_t)ko];
                v[i * nc + 1 + ci * p->nq + q] = p->scale * y;
            }
    }
    free(s);
    free(sr);
    return st;
}

int panel_data(engine *e, qcache *qc, size_t threads, const figdef_file *f,
               const figdef_panel *p, sbuf *dat, char *err, size_t errlen)
{
    return panel_data_grid(e, qc, threads, f, p, dat, NULL, err, errlen);
}

int panel_data_grid(engine *e, qcache *qc, size_t threads, const figdef_file *f,
                    const figdef_panel *p, sbuf *dat, panel_grid *grid, char *err, size_t errlen)
{
    if (!e || !f || !p || !dat)
        return RFBI_EINVAL;
    if (errlen)
        err[0] = '\0';
    if (grid)
        *grid = (panel_grid){NULL, 0};
    if (p->kind != FIGDEF_SWEEP && p->kind != FIGDEF_PSD) {
        qcache *own = NULL;
        if (!qc && qcache_alloc(NULL, &own) != RFBI_OK)
            return RFBI_ENOMEM;
        const int mcs = p->kind == FIGDEF_MCSTAT || p->kind == FIGDEF_MCPSD ||
                        p->kind == FIGDEF_MCMAP;
        const int st = mcs ? panel_data_mc(e, qc ? qc : own, f, p, dat, grid, err, errlen)
                           : data_nonlinear(e, qc ? qc : own, f, p, dat, grid, err, errlen);
        qcache_free(own);
        return st;
    }
    const size_t nc = p->ncurves * p->nq + 1, np = p->npoints;
    double *v = malloc(np * nc * sizeof(double));
    config *c = malloc(sizeof *c), *cr = malloc(sizeof *cr);
    int st = (!v || !c || !cr) ? RFBI_ENOMEM : RFBI_OK;
    for (size_t i = 0; i < np && st == RFBI_OK; i++)
        v[i * nc] = p->kind == FIGDEF_PSD ? p->start + (double)i * p->step
                                          : sweep_axis_value(&p->axis, i);
    if (st == RFBI_OK)
        st = p->kind == FIGDEF_PSD ? psd_curves(e, f, p, c, v, nc, err, errlen)
                                   : sweep_curves(f, p, threads, c, cr, v, nc, err, errlen);
    if (st == RFBI_OK) {
        sbuf_printf(dat, "# rfbi figure data: panel %s of %s (%s)\n", p->id, f->id, f->path);
        sbuf_printf(dat, "# %s\n", p->title);
        sbuf_printf(dat, "# x: %s; y: %s of %s", p->kind == FIGDEF_PSD ? "f (Hz)" : p->x,
                    p->kind == FIGDEF_PSD ? "one-sided PSD" : "standard deviation",
                    p->q[0]);
        for (size_t q = 1; q < p->nq; q++)
            sbuf_printf(dat, ", %s", p->q[q]);
        if (p->over[0])
            sbuf_printf(dat, ", each divided by the standard deviation of %s", p->over);
        sbuf_puts(dat, " (SI units)\n");
        panel_dat_curves(dat, f, p, 1);
        sbuf_printf(dat, "# columns: %s", p->kind == FIGDEF_PSD ? "f" : p->x);
        for (size_t ci = 0; ci < p->ncurves; ci++)
            for (size_t q = 0; q < p->nq; q++)
                sbuf_printf(dat, " c%zu_%s", ci + 1, p->q[q]);
        st = panel_dat_finish(dat, v, np, nc, grid);
    }
    free(v);
    free(c);
    free(cr);
    return st;
}

/* ---- the nonlinear kinds: montecarlo, history, peaks -------------------- */

static int load_record(const figdef_file *f, const figdef_curve *cv, const config *c,
                       record **rec, char *key, size_t keysize, char *err, size_t errlen)
{
    char e2[2 * CONFIG_ERR_MAX];
    if (!c->record[0] || strcmp(c->record, "sample") == 0) {
        snprintf(err, errlen, "%s:%d: this panel needs record=FILE in its curve keys", f->path,
                 cv->line);
        return RFBI_EINVAL;
    }
    if (config_record_read(c, rec, key, keysize, e2, sizeof e2) != RFBI_OK) {
        snprintf(err, errlen, "%s:%d: %s", f->path, cv->line, e2);
        return RFBI_EINVAL;
    }
    return RFBI_OK;
}

static int data_nonlinear(engine *e, qcache *qc, const figdef_file *f, const figdef_panel *p,
                          sbuf *dat, panel_grid *grid, char *err, size_t errlen)
{
    const int mc = p->kind == FIGDEF_MONTECARLO, hist = p->kind == FIGDEF_HISTORY;
    const size_t per = mc ? 4 : hist ? 1 : 2; /* columns per curve and quantity */
    const size_t nc = 1 + p->ncurves * p->nq * per;
    /* cc: each curve's configuration, finished (a sweep then sets its field
       on the typed problem) */
    config *c = malloc(sizeof *c), *cc = malloc(p->ncurves * sizeof *cc);
    record **rec = calloc(p->ncurves, sizeof *rec);
    char (*reckey)[1200] = calloc(p->ncurves, sizeof *reckey);
    if (errlen)
        err[0] = '\0';
    size_t np = p->npoints, every = 1;
    double t0 = 0.0, dt = 0.0;
    int st = c && cc && rec && reckey ? RFBI_OK : RFBI_ENOMEM;
    /* the configurations, checked; the records of history and peak panels,
       and for peaks each record's significant duration D_5-95 */
    long idx[FIGDEF_MAX_CURVES][FIGDEF_MAX_Q];
    for (size_t ci = 0; ci < p->ncurves && st == RFBI_OK; ci++) {
        const figdef_curve *cv = &p->curves[ci];
        if ((st = panel_curve_config(f, cv, NULL, &cc[ci], err, errlen)) != RFBI_OK ||
            (st = config_finish(&cc[ci], err, errlen)) != RFBI_OK)
            break;
        *c = cc[ci];
        for (size_t q = 0; q < p->nq && st == RFBI_OK; q++)
            if ((idx[ci][q] = panel_output_index(c, p->q[q])) < 0) {
                snprintf(err, errlen, "%s:%d: panel [%s]: quantity '%s' is not an output",
                         f->path, cv->line, p->id, p->q[q]);
                st = RFBI_EINVAL;
            }
        if (st == RFBI_OK && mc && c->prob.model.base == MODEL_BASE_ISOLATED && !c->prob.have_mu &&
            strcmp(p->x, "mu") != 0) {
            snprintf(err, errlen, "%s:%d: panel [%s]: a montecarlo curve on the isolated base "
                                  "needs mu=", f->path, cv->line, p->id);
            st = RFBI_EINVAL;
        }
        if (st == RFBI_OK && !mc)
            st = load_record(f, cv, c, &rec[ci], reckey[ci], sizeof reckey[ci], err, errlen);
        if (st == RFBI_OK && hist) {
            if (ci == 0) {
                dt = rec[0]->dt;
                t0 = rec[0]->t0;
            } else if (rec[ci]->n != rec[0]->n || rec[ci]->dt != dt) {
                snprintf(err, errlen, "%s:%d: panel [%s]: every curve of a history needs the "
                                      "same record grid", f->path, cv->line, p->id);
                st = RFBI_EINVAL;
            }
        }
    }
    if (st == RFBI_OK && hist) {
        const double ev = floor(p->step / dt + 0.5);
        every = ev < 1.0 ? 1 : (size_t)ev;
        np = 0;
        for (size_t i = 0; i < rec[0]->n; i += every)
            if (t0 + (double)i * dt >= p->start && t0 + (double)i * dt <= p->stop)
                np++;
        if (np < 2) {
            snprintf(err, errlen, "panel [%s]: fewer than 2 record points in the range", p->id);
            st = RFBI_EINVAL;
        }
    }
    double *v = st == RFBI_OK ? malloc(np * nc * sizeof *v) : NULL;
    if (st == RFBI_OK && !v)
        st = RFBI_ENOMEM;
    if (st == RFBI_OK && hist) {
        /* one history per curve, sampled at the plotted points */
        for (size_t ci = 0; ci < p->ncurves && st == RFBI_OK; ci++) {
            *c = cc[ci];
            model *m = NULL;
            double fcap;
            double *x = NULL;
            st = timehist_model_alloc(&c->prob.model, c->prob.have_mu, c->prob.mu, &m, &fcap);
            if (st == RFBI_OK && !(x = malloc(rec[ci]->n * m->nq * sizeof *x)))
                st = RFBI_ENOMEM;
            timehist_opts to;
            config_timehist_opts(c, &to);
            to.output_dt = 0.0; /* the plotted points are the record's */
            if (st == RFBI_OK)
                st = timehist_model_run(m, fcap, rec[ci]->acc, rec[ci]->n, dt, &to, x, NULL, NULL,
                                        NULL);
            size_t j = 0;
            for (size_t i = 0; st == RFBI_OK && i < rec[ci]->n; i += every) {
                const double t = t0 + (double)i * dt;
                if (t < p->start || t > p->stop)
                    continue;
                v[j * nc] = t;
                for (size_t q = 0; q < p->nq; q++)
                    v[j * nc + 1 + ci * p->nq + q] = p->scale * x[i * m->nq + (size_t)idx[ci][q]];
                j++;
            }
            free(x);
            model_free(m);
        }
    }
    for (size_t i = 0; st == RFBI_OK && !hist && i < np; i++) {
        v[i * nc] = sweep_axis_value(&p->axis, i);
        for (size_t ci = 0; ci < p->ncurves && st == RFBI_OK; ci++) {
            problem pr = cc[ci].prob;
            if ((st = problem_set(&pr, p->axis.param, v[i * nc])) != RFBI_OK)
                break; /* both ends were checked when the definition was read */
            double *cell = v + i * nc + 1 + ci * p->nq * per;
            const double *sv = NULL;
            size_t nq = 0;
            if (mc) {
                montecarlo_opts mo;
                config_montecarlo_opts(&cc[ci], &mo);
                st = nlstats_mc(e, &pr, &mo, qc, &sv, &nq);
            } else {
                timehist_opts to;
                config_timehist_opts(&cc[ci], &to);
                st = nlstats_record(e, &pr, rec[ci], reckey[ci], &to, qc, &sv, &nq);
            }
            for (size_t q = 0; q < p->nq && st == RFBI_OK; q++) {
                const size_t k = (size_t)idx[ci][q];
                if (mc) {
                    const double *o = sv + NLSTATS_MC_PER * k;
                    cell[q * 4] = p->scale * o[NLSTATS_MC_EL];
                    cell[q * 4 + 1] = p->scale * o[NLSTATS_MC_SIGMA];
                    cell[q * 4 + 2] = p->scale * o[NLSTATS_MC_LO];
                    cell[q * 4 + 3] = p->scale * o[NLSTATS_MC_HI];
                } else {
                    cell[2 * q] = p->scale * sv[NLSTATS_REC_PER * k + NLSTATS_REC_PEAK];
                    cell[2 * q + 1] = p->scale * sv[NLSTATS_REC_PER * k + NLSTATS_REC_PRED];
                }
            }
            if (st != RFBI_OK && !err[0])
                snprintf(err, errlen, "%s:%d: at %s = %.15g", f->path, p->curves[ci].line, p->x,
                         v[i * nc]);
        }
    }
    if (st == RFBI_OK) {
        static const char *const what[] = {"", "", "the equivalent-linearization sigma, then the "
                                           "Monte Carlo sigma and its 95% interval (el mc lo hi)",
                                           "the nonlinear response to the record",
                                           "the peak under the record, then the peak predicted "
                                           "from the EL sigma (rec pred)"};
        sbuf_printf(dat, "# rfbi figure data: panel %s of %s (%s)\n", p->id, f->id, f->path);
        sbuf_printf(dat, "# %s\n", p->title);
        sbuf_printf(dat, "# x: %s; y: %s, of %s", hist ? "t (s)" : p->x, what[p->kind], p->q[0]);
        for (size_t q = 1; q < p->nq; q++)
            sbuf_printf(dat, ", %s", p->q[q]);
        sbuf_puts(dat, " (SI units)\n");
        panel_dat_curves(dat, f, p, 0); /* the nonlinear kinds apply no ratio */
        static const char *const sfx[3][4] = {{"el", "mc", "lo", "hi"}, {""}, {"rec", "pred"}};
        sbuf_printf(dat, "# columns: %s", p->x);
        for (size_t ci = 0; ci < p->ncurves; ci++)
            for (size_t q = 0; q < p->nq; q++)
                for (size_t j = 0; j < per; j++)
                    sbuf_printf(dat, " c%zu_%s%s%s", ci + 1, p->q[q], hist ? "" : "_",
                                sfx[mc ? 0 : hist ? 1 : 2][j]);
        st = panel_dat_finish(dat, v, np, nc, grid);
    }
    for (size_t ci = 0; rec && ci < p->ncurves; ci++)
        record_free(rec[ci]);
    free(rec);
    free(reckey);
    free(v);
    free(c);
    free(cc);
    return st;
}

