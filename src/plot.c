/*
 * plot.c — panel data, gnuplot scripts and their running; see plot.h.
 */
#include "plot.h"
#include "config.h"
#include "model.h"
#include "montecarlo.h"
#include "nlstats.h"
#include "record.h"
#include "rfbi.h"
#include "timehist.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Output index of name in a configuration of N stories on base b; -1 if none. */
static long output_index(size_t N, model_base b, const char *name)
{
    const size_t nq = MODEL_NQ(N, b);
    char buf[32];
    for (size_t k = 0; k < nq; k++)
        if (model_output_label(N, b, k, buf, sizeof buf, NULL) == RFBI_OK && strcmp(buf, name) == 0)
            return (long)k;
    return -1;
}

static int curve_config(const figdef_file *f, const figdef_curve *cv, const char *extra,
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
static void dat_curves(sbuf *dat, const figdef_file *f, const figdef_panel *p, int with_ratio)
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
static void dat_rows(sbuf *dat, const double *v, size_t np, size_t nc)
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
                          sbuf *dat, char *err, size_t errlen);

int plot_panel_data(engine *e, qcache *qc, const figdef_file *f, const figdef_panel *p, sbuf *dat,
                    char *err, size_t errlen)
{
    if (!e || !f || !p || !dat)
        return RFBI_EINVAL;
    if (p->kind == FIGDEF_MONTECARLO || p->kind == FIGDEF_HISTORY || p->kind == FIGDEF_PEAKS) {
        qcache *own = NULL;
        if (!qc && qcache_alloc(NULL, &own) != RFBI_OK)
            return RFBI_ENOMEM;
        const int st = data_nonlinear(e, qc ? qc : own, f, p, dat, err, errlen);
        qcache_free(own);
        return st;
    }
    const size_t nc = p->ncurves * p->nq + 1, np = p->npoints;
    double *v = malloc(np * nc * sizeof(double));
    config *c = malloc(sizeof *c), *cr = malloc(sizeof *cr);
    engine_result *r = malloc(sizeof *r), *rr = malloc(sizeof *rr);
    double *row = malloc((MODEL_NQ_MAX + 1) * sizeof(double));
    int st = (!v || !c || !cr || !r || !rr || !row) ? RFBI_ENOMEM : RFBI_OK;
    for (size_t i = 0; i < np && st == RFBI_OK; i++)
        v[i * nc] = p->start + (double)i * p->step;
    for (size_t ci = 0; ci < p->ncurves && st == RFBI_OK; ci++) {
        const figdef_curve *cv = &p->curves[ci];
        if ((st = curve_config(f, cv, NULL, c, err, errlen)) != RFBI_OK)
            break;
        if (p->kind == FIGDEF_PSD) {
            if ((st = config_finish(c, err, errlen)) != RFBI_OK)
                break;
            long idx[FIGDEF_MAX_Q];
            for (size_t q = 0; q < p->nq; q++) {
                idx[q] = strcmp(p->q[q], "input") == 0
                             ? -1
                             : output_index(c->model.n_stories, c->model.base, p->q[q]);
                if (idx[q] < 0 && strcmp(p->q[q], "input") != 0) {
                    snprintf(err, errlen, "%s:%d: panel [%s]: quantity '%s' is not an output",
                             f->path, cv->line, p->id, p->q[q]);
                    st = RFBI_EINVAL;
                }
            }
            if (st != RFBI_OK || (st = engine_psd_prepare(e, c, r)) != RFBI_OK)
                break;
            for (size_t i = 0; i < np && st == RFBI_OK; i++) {
                if ((st = engine_psd_row(e, v[i * nc], row)) != RFBI_OK)
                    break;
                for (size_t q = 0; q < p->nq; q++)
                    v[i * nc + 1 + ci * p->nq + q] = p->scale * row[idx[q] < 0 ? 0 : 1 + idx[q]];
            }
            continue;
        }
        for (size_t i = 0; i < np && st == RFBI_OK; i++) {
            char val[64];
            snprintf(val, sizeof val, "%.15g", v[i * nc]);
            v[i * nc] = strtod(val, NULL); /* the value used is the value written */
            config pc = *c;
            if ((st = config_set(&pc, p->x, val, f->path, err, errlen)) != RFBI_OK ||
                (st = config_finish(&pc, err, errlen)) != RFBI_OK)
                break;
            if (i == 0)
                for (size_t q = 0; q < p->nq && st == RFBI_OK; q++)
                    if (output_index(pc.model.n_stories, pc.model.base, p->q[q]) < 0) {
                        snprintf(err, errlen, "%s:%d: panel [%s]: quantity '%s' is not an output",
                                 f->path, cv->line, p->id, p->q[q]);
                        st = RFBI_EINVAL;
                    }
            if (st != RFBI_OK || (st = engine_sigma(e, &pc, r)) != RFBI_OK)
                break;
            if (p->ratio[0]) {
                *cr = pc;
                if ((st = figdef_apply(cr, p->ratio, f->path, err, errlen)) != RFBI_OK ||
                    (st = config_finish(cr, err, errlen)) != RFBI_OK ||
                    (st = engine_sigma(e, cr, rr)) != RFBI_OK)
                    break;
            }
            for (size_t q = 0; q < p->nq; q++) {
                const long k = output_index(pc.model.n_stories, pc.model.base, p->q[q]);
                double y = r->sigma[k];
                if (p->ratio[0]) {
                    const long kr = output_index(cr->model.n_stories, cr->model.base, p->q[q]);
                    if (kr < 0) {
                        snprintf(err, errlen, "panel [%s]: the ratio configuration has no '%s'",
                                 p->id, p->q[q]);
                        st = RFBI_EINVAL;
                        break;
                    }
                    y /= rr->sigma[kr];
                }
                if (p->over[0]) {
                    const long ko = output_index(pc.model.n_stories, pc.model.base, p->over);
                    if (ko < 0) {
                        snprintf(err, errlen, "panel [%s]: key 'over': '%s' is not an output of "
                                              "this configuration", p->id, p->over);
                        st = RFBI_EINVAL;
                        break;
                    }
                    y /= r->sigma[ko];
                }
                v[i * nc + 1 + ci * p->nq + q] = p->scale * y;
            }
        }
    }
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
        dat_curves(dat, f, p, 1);
        sbuf_printf(dat, "# columns: %s", p->kind == FIGDEF_PSD ? "f" : p->x);
        for (size_t ci = 0; ci < p->ncurves; ci++)
            for (size_t q = 0; q < p->nq; q++)
                sbuf_printf(dat, " c%zu_%s", ci + 1, p->q[q]);
        sbuf_puts(dat, "\n");
        dat_rows(dat, v, np, nc);
        st = sbuf_status(dat);
    }
    free(v);
    free(c);
    free(cr);
    free(r);
    free(rr);
    free(row);
    return st;
}

/* ---- the nonlinear kinds: montecarlo, history, peaks -------------------- */

static int load_record(const figdef_file *f, const figdef_curve *cv, const config *c,
                       record **rec, char *err, size_t errlen)
{
    char path[1100];
    if (!c->record[0] || strcmp(c->record, "sample") == 0) {
        snprintf(err, errlen, "%s:%d: this panel needs record=FILE in its curve keys", f->path,
                 cv->line);
        return RFBI_EINVAL;
    }
    int line = 0;
    char e2[CONFIG_ERR_MAX];
    if (record_path(c->records, c->record, path, sizeof path) != RFBI_OK ||
        record_read(path, RECORD_AUTO, c->column, c->units, rec, &line, e2, sizeof e2) !=
            RFBI_OK) {
        snprintf(err, errlen, "%s:%d: record %s%s%.0d: %s", f->path, cv->line, path,
                 line ? ":" : "", line, e2);
        return RFBI_EINVAL;
    }
    return RFBI_OK;
}

static int data_nonlinear(engine *e, qcache *qc, const figdef_file *f, const figdef_panel *p,
                          sbuf *dat, char *err, size_t errlen)
{
    const int mc = p->kind == FIGDEF_MONTECARLO, hist = p->kind == FIGDEF_HISTORY;
    const size_t per = mc ? 4 : hist ? 1 : 2; /* columns per curve and quantity */
    const size_t nc = 1 + p->ncurves * p->nq * per;
    /* cc: each curve's keys applied (not finished: a sweep sets its key first) */
    config *c = malloc(sizeof *c), *cc = malloc(p->ncurves * sizeof *cc);
    record **rec = calloc(p->ncurves, sizeof *rec);
    if (errlen)
        err[0] = '\0';
    size_t np = p->npoints, every = 1;
    double t0 = 0.0, dt = 0.0;
    int st = c && cc && rec ? RFBI_OK : RFBI_ENOMEM;
    /* the configurations, checked; the records of history and peak panels,
       and for peaks each record's significant duration D_5-95 */
    long idx[FIGDEF_MAX_CURVES][FIGDEF_MAX_Q];
    for (size_t ci = 0; ci < p->ncurves && st == RFBI_OK; ci++) {
        const figdef_curve *cv = &p->curves[ci];
        if ((st = curve_config(f, cv, NULL, &cc[ci], err, errlen)) != RFBI_OK)
            break;
        *c = cc[ci];
        if ((st = config_finish(c, err, errlen)) != RFBI_OK)
            break;
        for (size_t q = 0; q < p->nq && st == RFBI_OK; q++)
            if ((idx[ci][q] = output_index(c->model.n_stories, c->model.base, p->q[q])) < 0) {
                snprintf(err, errlen, "%s:%d: panel [%s]: quantity '%s' is not an output",
                         f->path, cv->line, p->id, p->q[q]);
                st = RFBI_EINVAL;
            }
        if (st == RFBI_OK && mc && c->model.base == MODEL_BASE_ISOLATED && !c->have_mu &&
            strcmp(p->x, "mu") != 0) {
            snprintf(err, errlen, "%s:%d: panel [%s]: a montecarlo curve on the isolated base "
                                  "needs mu=", f->path, cv->line, p->id);
            st = RFBI_EINVAL;
        }
        if (st == RFBI_OK && !mc)
            st = load_record(f, cv, c, &rec[ci], err, errlen);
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
            config_finish(c, err, errlen); /* checked above */
            model *m = NULL;
            double fcap;
            double *x = NULL;
            st = timehist_model_alloc(&c->model, c->have_mu, c->mu, &m, &fcap);
            if (st == RFBI_OK && !(x = malloc(rec[ci]->n * m->nq * sizeof *x)))
                st = RFBI_ENOMEM;
            if (st == RFBI_OK)
                st = timehist_model_run(m, fcap, rec[ci]->acc, rec[ci]->n, dt, c->substeps,
                                        TIMEHIST_OMEGA_H, x, NULL, NULL);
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
        char val[64];
        snprintf(val, sizeof val, "%.15g", p->start + (double)i * p->step);
        v[i * nc] = strtod(val, NULL);
        for (size_t ci = 0; ci < p->ncurves && st == RFBI_OK; ci++) {
            *c = cc[ci];
            if ((st = config_set(c, p->x, val, f->path, err, errlen)) != RFBI_OK ||
                (st = config_finish(c, err, errlen)) != RFBI_OK)
                break;
            double *cell = v + i * nc + 1 + ci * p->nq * per;
            const double *sv = NULL;
            size_t nq = 0;
            if (mc)
                st = nlstats_mc(e, c, qc, &sv, &nq);
            else
                st = nlstats_record(e, c, rec[ci], qc, &sv, &nq, err, errlen);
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
                snprintf(err, errlen, "%s:%d: at %s = %s", f->path, p->curves[ci].line, p->x,
                         val);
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
        dat_curves(dat, f, p, 0); /* the nonlinear kinds apply no ratio */
        static const char *const sfx[3][4] = {{"el", "mc", "lo", "hi"}, {""}, {"rec", "pred"}};
        sbuf_printf(dat, "# columns: %s", p->x);
        for (size_t ci = 0; ci < p->ncurves; ci++)
            for (size_t q = 0; q < p->nq; q++)
                for (size_t j = 0; j < per; j++)
                    sbuf_printf(dat, " c%zu_%s%s%s", ci + 1, p->q[q], hist ? "" : "_",
                                sfx[mc ? 0 : hist ? 1 : 2][j]);
        sbuf_puts(dat, "\n");
        dat_rows(dat, v, np, nc);
        st = sbuf_status(dat);
    }
    for (size_t ci = 0; rec && ci < p->ncurves; ci++)
        record_free(rec[ci]);
    free(rec);
    free(v);
    free(c);
    free(cc);
    return st;
}

/* Append s with gnuplot double-quote escapes. */
static void gp_string(sbuf *gp, const char *s)
{
    sbuf_puts(gp, "\"");
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            sbuf_puts(gp, "\\");
        sbuf_append(gp, s, 1);
    }
    sbuf_puts(gp, "\"");
}

/* The plot command of the nonlinear kinds.  montecarlo: per curve and
   quantity the EL sigma as a line and the Monte Carlo sigma with its interval
   as points with bars (normalize: sigma_mc / sigma_el, and the line 1);
   history: lines; peaks: the record's peaks as points on a line, the
   predicted peaks dashed in the same colour. */
static void plot_lines_nonlinear(const figdef_panel *p, sbuf *gp, const char *const *colour,
                                 const char *const *dash, const int *marker)
{
    const size_t per = p->kind == FIGDEF_MONTECARLO ? 4 : p->kind == FIGDEF_HISTORY ? 1 : 2;
    const size_t n = p->ncurves * p->nq;
    sbuf_puts(gp, "plot \\\n");
    if (p->kind == FIGDEF_MONTECARLO && p->normalize)
        sbuf_puts(gp, "  1 with lines lw 1.5 lc rgb \"#000000\" title \"equivalent linearization\", \\\n");
    for (size_t i = 0; i < n; i++) {
        const size_t ci = i / p->nq, q = i % p->nq, col = 2 + i * per;
        const size_t style = p->nq > 1 ? q : ci;
        const char *lc = colour[style % 8];
        char title[2 * FIGDEF_TEXT];
        if (p->nq > 1 && p->ncurves > 1)
            snprintf(title, sizeof title, "%s, %s", p->curves[ci].legend, p->q[q]);
        else if (p->nq > 1)
            snprintf(title, sizeof title, "%s", p->q[q]);
        else
            snprintf(title, sizeof title, "%s", p->curves[ci].legend);
        char t2[2 * FIGDEF_TEXT + 64];
        if (p->kind == FIGDEF_MONTECARLO && p->normalize) {
            sbuf_printf(gp,
                        "  \"%s.dat\" using 1:($%zu/$%zu):($%zu/$%zu):($%zu/$%zu) with yerrorlines "
                        "lw 1.5 dt %s lc rgb \"%s\" pt %d ps 1.3 title ",
                        p->id, col + 1, col, col + 2, col, col + 3, col, dash[style % 8], lc,
                        marker[style % 8]);
            snprintf(t2, sizeof t2, "%s: Monte Carlo / EL, 95%% interval", title);
            gp_string(gp, t2);
        } else if (p->kind == FIGDEF_MONTECARLO) {
            sbuf_printf(gp, "  \"%s.dat\" using 1:%zu with lines lw 1.5 dt %s lc rgb \"%s\" title ",
                        p->id, col, dash[style % 8], lc);
            snprintf(t2, sizeof t2, "%s: equivalent linearization", title);
            gp_string(gp, t2);
            sbuf_printf(gp, ", \\\n  \"%s.dat\" using 1:%zu:%zu:%zu with yerrorbars lc rgb \"%s\" "
                            "pt %d ps 1.3 title ",
                        p->id, col + 1, col + 2, col + 3, lc, marker[style % 8]);
            snprintf(t2, sizeof t2, "%s: Monte Carlo, 95%% interval", title);
            gp_string(gp, t2);
        } else if (p->kind == FIGDEF_HISTORY) {
            sbuf_printf(gp, "  \"%s.dat\" using 1:%zu with lines lw %s dt %s lc rgb \"%s\" title ",
                        p->id, col, ci ? "1.2" : "0.9", dash[style % 8], lc);
            gp_string(gp, title);
        } else {
            sbuf_printf(gp, "  \"%s.dat\" using 1:%zu with linespoints lw 1.5 lc rgb \"%s\" "
                            "pt %d ps 1.1 title ",
                        p->id, col, lc, marker[style % 8]);
            snprintf(t2, sizeof t2, "%s: under the record", title);
            gp_string(gp, t2);
            sbuf_printf(gp, ", \\\n  \"%s.dat\" using 1:%zu with lines lw 1.5 dt 2 lc rgb \"%s\" "
                            "title ",
                        p->id, col + 1, lc);
            snprintf(t2, sizeof t2, "%s: predicted (peak factor x {/Symbol s}_{EL})", title);
            gp_string(gp, t2);
        }
        sbuf_puts(gp, i + 1 == n ? "\n" : ", \\\n");
    }
}

int plot_panel_script(const figdef_file *f, const figdef_panel *p, sbuf *gp)
{
    if (!f || !p || !gp)
        return RFBI_EINVAL;
    /* Okabe-Ito colours, distinguishable by most colour-blind readers, and a
       dash pattern per curve so that curves stay apart in grey print. */
    static const char *const colour[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                         "#E69F00", "#56B4E9", "#000000", "#8C564B"};
    sbuf_printf(gp, "# gnuplot script for panel %s of %s, written by rfbi figures from %s.\n",
                p->id, f->id, f->path);
    sbuf_printf(gp, "# %s\n# Plots %s.dat; writes out.png and out.pdf (out = \"%s\" unless set).\n",
                p->title, p->id, p->id);
    sbuf_printf(gp, "if (!exists(\"out\")) out = \"%s\"\n", p->id);
    sbuf_puts(gp, "set encoding utf8\n");
    sbuf_puts(gp, "set terminal pngcairo size 1200,800 enhanced font \"DejaVu Sans,17\" linewidth 2\n");
    sbuf_puts(gp, "set output out.\".png\"\n");
    sbuf_puts(gp, "set title ");
    gp_string(gp, p->title);
    sbuf_puts(gp, " font \",15\"\nset xlabel ");
    gp_string(gp, p->xlabel[0] ? p->xlabel : p->x);
    sbuf_puts(gp, "\nset ylabel ");
    gp_string(gp, p->ylabel);
    sbuf_puts(gp, "\n");
    /* the range, with a margin so that no marker sits on an axis line; tics
       from the range's start (no tic below it), about eight of them */
    if (p->xlog) {
        sbuf_printf(gp, "set logscale x\nset xrange [%.17g:%.17g]\n", p->start, p->stop);
    } else if (p->kind != FIGDEF_HISTORY) {
        const double span = p->stop - p->start;
        /* gnuplot's own tics at round values; none falls outside the range */
        sbuf_printf(gp, "set xrange [%.17g:%.17g]\n", p->start - 0.02 * span,
                    p->stop + 0.02 * span);
    } else {
        sbuf_printf(gp, "set xrange [%.17g:%.17g]\n", p->start, p->stop);
    }
    if (p->ylog)
        sbuf_puts(gp, "set logscale y\nset format y \"10^{%L}\"\n");
    sbuf_puts(gp, "set grid lw 0.5 lc rgb \"#c0c0c0\"\n");
    /* the legend below the plot, so the plot keeps the panel's width */
    sbuf_puts(gp, "set key outside top center horizontal Left reverse samplen 3 spacing 1.1 "
                  "maxcols 3 font \",13\"\n");
    sbuf_puts(gp, "set border lw 1\nset tics out nomirror\n");
    /* ... and a marker per curve every tenth of the range, so that even
       same-dash curves (several quantities per curve) differ in grey */
    static const char *const dash[] = {"1", "2", "3", "4", "5", "(18,6,3,6)", "(3,3)",
                                       "(24,4,4,4,4,4)"};
    static const int marker[] = {7, 5, 9, 13, 6, 4, 8, 12};
    const size_t every = p->npoints / 10 > 1 ? p->npoints / 10 : 1;
    if (p->kind == FIGDEF_MONTECARLO || p->kind == FIGDEF_HISTORY || p->kind == FIGDEF_PEAKS) {
        plot_lines_nonlinear(p, gp, colour, dash, marker);
        sbuf_puts(gp, "set terminal pdfcairo size 4.8in,3.4in enhanced font \"DejaVu Sans,9\" "
                      "linewidth 1.5\n");
        sbuf_puts(gp, "unset title\nset key font \",8\"\n");
        sbuf_puts(gp, "set output out.\".pdf\"\nreplot\nunset output\n");
        return sbuf_status(gp);
    }
    sbuf_printf(gp, "plot \\\n");
    size_t col = 2;
    for (size_t ci = 0; ci < p->ncurves; ci++)
        for (size_t q = 0; q < p->nq; q++, col++) {
            const char *dt = p->nq > 1 ? dash[q % 8] : dash[ci % 8];
            sbuf_printf(gp,
                        "  \"%s.dat\" using 1:%zu with linespoints lw 1.5 dt %s lc rgb \"%s\" "
                        "pt %d ps 1.1 pi %zu ",
                        p->id, col, dt, colour[ci % 8], marker[ci % 8], every);
            /* several quantities per curve: one legend entry per curve (the
               panel's title says which dash is which quantity) */
            if (q > 0) {
                sbuf_puts(gp, "notitle");
            } else {
                sbuf_puts(gp, "title ");
                gp_string(gp, p->curves[ci].legend);
            }
            sbuf_puts(gp, (ci + 1 == p->ncurves && q + 1 == p->nq) ? "\n" : ", \\\n");
        }
    sbuf_puts(gp, "set terminal pdfcairo size 4.8in,3.4in enhanced font \"DejaVu Sans,9\" linewidth 1.5\n");
    sbuf_puts(gp, "unset title\nset key font \",8\"\n");
    sbuf_puts(gp, "set output out.\".pdf\"\nreplot\nunset output\n");
    return sbuf_status(gp);
}

int plot_write_atomic(const char *path, const char *text, size_t len)
{
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp)
        return RFBI_EIO;
    FILE *fp = fopen(tmp, "wb");
    if (!fp)
        return RFBI_EIO;
    int ok = fwrite(text, 1, len, fp) == len;
    ok = (fclose(fp) == 0) && ok;
    if (!ok || rename(tmp, path) != 0) {
        remove(tmp);
        return RFBI_EIO;
    }
    return RFBI_OK;
}

int plot_gnuplot_run(const char *dir, const char *script, const char *outbase, char *err,
                     size_t errlen)
{
    int pfd[2];
    if (pipe(pfd) != 0) {
        snprintf(err, errlen, "cannot run gnuplot: %s", strerror(errno));
        return RFBI_EIO;
    }
    char expr[512];
    snprintf(expr, sizeof expr, "out='%s'", outbase);
    pid_t pid = fork();
    if (pid < 0) {
        close(pfd[0]);
        close(pfd[1]);
        snprintf(err, errlen, "cannot run gnuplot: %s", strerror(errno));
        return RFBI_EIO;
    }
    if (pid == 0) {
        close(pfd[0]);
        dup2(pfd[1], 2);
        int devnull = open("/dev/null", O_WRONLY);
        if (devnull >= 0)
            dup2(devnull, 1);
        if (chdir(dir) != 0)
            _exit(126);
        setenv("TZ", "UTC", 1); /* a fixed length for cairo's /CreationDate */
        execlp("gnuplot", "gnuplot", "-e", expr, script, (char *)NULL);
        _exit(127);
    }
    close(pfd[1]);
    char msg[1024];
    size_t len = 0;
    ssize_t n;
    while ((n = read(pfd[0], msg + len, sizeof msg - 1 - len)) > 0 && len < sizeof msg - 1)
        len += (size_t)n;
    char sink[256];
    while (read(pfd[0], sink, sizeof sink) > 0)
        ;
    msg[len] = '\0';
    close(pfd[0]);
    int ws = 0;
    waitpid(pid, &ws, 0);
    if (!WIFEXITED(ws) || WEXITSTATUS(ws) != 0 || len > 0) {
        char *nl = strchr(msg, '\n');
        if (nl)
            *nl = '\0';
        if (WIFEXITED(ws) && WEXITSTATUS(ws) == 127)
            snprintf(err, errlen, "gnuplot is not installed (run make deps)");
        else
            snprintf(err, errlen, "gnuplot failed on %s/%s: %s", dir, script,
                     len ? msg : "no message");
        return RFBI_EIO;
    }
    char pdf[4096];
    snprintf(pdf, sizeof pdf, "%s/%s.pdf", dir, outbase);
    if (plot_pdf_date(pdf) != RFBI_OK) {
        snprintf(err, errlen, "%s: cannot set its /CreationDate from SOURCE_DATE_EPOCH", pdf);
        return RFBI_EIO;
    }
    return RFBI_OK;
}

int plot_pdf_date(const char *path)
{
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    if (!sde || !*sde)
        return RFBI_OK;
    char *end;
    errno = 0;
    const long long v = strtoll(sde, &end, 10);
    if (errno || *end || v < 0)
        return RFBI_EINVAL;
    const time_t t = (time_t)v;
    struct tm tm;
    char date[32];
    if (!gmtime_r(&t, &tm) || !strftime(date, sizeof date, "D:%Y%m%d%H%M%S", &tm))
        return RFBI_EINVAL;
    FILE *fp = fopen(path, "r+b");
    if (!fp)
        return RFBI_EIO;
    /* the Info dictionary is near the end: read the file, find the key */
    sbuf sb;
    sbuf_init(&sb);
    int st = sbuf_read(&sb, fp);
    const char key[] = "/CreationDate (";
    const char *text = sbuf_text(&sb), *hit = NULL;
    for (size_t i = 0; st == RFBI_OK && i + sizeof key - 1 <= sb.len; i++)
        if (memcmp(text + i, key, sizeof key - 1) == 0)
            hit = text + i + sizeof key - 1;
    const char *close = hit ? memchr(hit, ')', sb.len - (size_t)(hit - text)) : NULL;
    const size_t len = close ? (size_t)(close - hit) : 0;
    /* the same length keeps every xref offset valid: D:YYYYMMDDHHMMSS then Z
       (TZ=UTC) or +00'00 */
    if (st == RFBI_OK && close && (len == 17 || len == 22)) {
        strcat(date, len == 17 ? "Z" : "+00'00");
        if (fseek(fp, (long)(hit - text), SEEK_SET) != 0 || fwrite(date, 1, len, fp) != len)
            st = RFBI_EIO;
    } else if (st == RFBI_OK && close) {
        st = RFBI_EFORMAT;
    }
    if (fclose(fp) != 0 && st == RFBI_OK)
        st = RFBI_EIO;
    sbuf_free(&sb);
    return st;
}
