/*
 * main.c — the rfbi command-line program.
 *
 *   rfbi sigma [-c FILE.ini] [KEY=VALUE ...] [--format table|csv|json]
 *   rfbi psd   [-c FILE.ini] [KEY=VALUE ...] [--format table|csv]
 *   rfbi figures [--out DIR] FIGURE.ini ...
 *   rfbi fig1    [--out DIR] [N=5]
 *   rfbi report  [--template FILE] [--out FILE] [--figdir DIR] [--cache DIR] FIGURE.ini ...
 *   rfbi timehist [-c FILE.ini] [KEY=VALUE ...] record=FILE|sample
 *
 * Only this file prints and exits.  Exit status: 0 success; 1 numerical
 * failure (its cause said); 2 bad input or usage (one line naming the
 * argument or file:line and the key).  All output is assembled in a string
 * builder and written only when complete, so no failure leaves a partial
 * result on stdout.
 */
#define _GNU_SOURCE /* dladdr, RTLD_DEFAULT: the provenance names the libraries linked */
#include "config.h"
#include "engine.h"
#include "figdef.h"
#include "plot.h"
#include "qcache.h"
#include "record.h"
#include "rquery.h"
#include "tmpl.h"
#include "rfbi.h"
#include "sample.h"
#include "montecarlo.h"
#include "timehist.h"
#include "sbuf.h"
#include "schematic.h"

#include <cairo.h>
#include <dlfcn.h>
#include <fftw3.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#ifndef RFBI_VERSION
#define RFBI_VERSION "unknown"
#endif

#define EXIT_NUMERIC 1
#define EXIT_INPUT 2
#define SWEEP_MAX_KEYS 2
#define SWEEP_MAX_POINTS 1000000
#define THREADS_MAX 8

typedef enum { FMT_TABLE, FMT_CSV, FMT_JSON } out_format;

typedef struct {
    char key[64];
    double start, stop, step;
    size_t count;
} sweep;

static void die_input(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2), noreturn))
#endif
    ;

static void die_input(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("rfbi: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    exit(EXIT_INPUT);
}

static void usage_main(FILE *fp)
{
    fprintf(fp,
            "rfbi: stochastic response of N-story shear buildings, fixed-base or on a\n"
            "resilient-friction base isolator (R-FBI), by equivalent linearization.\n\n"
            "usage: rfbi <command> [-c FILE.ini] [KEY=VALUE ...] [--format FMT]\n\n"
            "commands:\n"
            "  sigma   standard deviation of every response (table, csv or json)\n"
            "  psd     input PSD and every response PSD over frequency\n"
            "  figures [--out DIR] FIGURE.ini ...: every panel of each figure definition:\n"
            "          data file, gnuplot script, PNG and PDF (default DIR report/figures)\n"
            "  fig1    [--out DIR] [N=5]: the schematic of Fig. 1 (cairo), PNG and PDF\n"
            "  timehist [KEY=VALUE ...] record=FILE|sample: nonlinear stick-slip history (csv)\n"
            "  montecarlo [KEY=VALUE ...] [--format FMT]: ensemble sigma of the nonlinear\n"
            "          model under samples of the input, beside equivalent linearization\n"
            "  report  [--template FILE] [--out FILE] [--figdir DIR] [--cache DIR] FIGURE.ini ...:\n"
            "          evaluate the template (default templates/report.md.in) into pandoc Markdown\n"
            "          (default build/report/report.md); make report renders it with pandoc\n\n"
            "'rfbi <command> --help' shows a command's options.  Keys (config file and\n"
            "command line alike; the command line wins):\n%s",
            config_help());
}

static void usage_sigma(FILE *fp)
{
    fprintf(fp,
            "usage: rfbi sigma [-c FILE.ini] [KEY=VALUE ...] [--format table|csv|json]\n\n"
            "Prints the standard deviation (SI units) of y1..yN, yb (m), v1..vN, vb (m/s),\n"
            "a1..aN, ab (absolute, m/s^2) and the drifts d1..dN (m); fixed base has no\n"
            "yb, vb, ab.  With mu given, also xi_e and the iterations of its solve, or\n"
            "the locked outcome.  A real-valued key given as KEY=start:stop:step (one or\n"
            "two such keys: a grid) prints one row per point.\n\nKeys:\n%s",
            config_help());
}

static void usage_montecarlo(FILE *fp)
{
    fprintf(fp,
            "usage: rfbi montecarlo [-c FILE.ini] [KEY=VALUE ...] [samples=200] [duration=20]\n"
            "       [seed=1] [transient=auto] [threads=0] [--format table|csv|json]\n\n"
            "Runs 'samples' stationary ground motions drawn from the input PSD through the\n"
            "nonlinear stick-slip model (friction mu' M_t g on the base; mu is required for\n"
            "the isolated base) and prints, for every output of 'rfbi sigma', the ensemble\n"
            "sigma with its 95%% confidence interval, the equivalent-linearization sigma for\n"
            "the same mu and the relative difference sigma_mc / sigma_el - 1; the table and\n"
            "json add the mean peak over the window with its interval, the peak predicted\n"
            "as Davenport's peak factor times sigma_el, and sigma_el of the sampled\n"
            "spectrum (the discrete frequencies the samples carry).  Each sample is\n"
            "integrated from rest; the transient is discarded and 'duration' seconds are\n"
            "averaged.  Runs on every processor; a progress bar on stderr when it is a\n"
            "terminal.  The numbers do not depend on the number of threads.\n\nKeys:\n%s",
            config_help());
}

static void usage_psd(FILE *fp)
{
    fprintf(fp,
            "usage: rfbi psd [-c FILE.ini] [KEY=VALUE ...] [--format table|csv]\n\n"
            "Prints, over fmin..fmax (Hz, 'points' values), the one-sided input PSD\n"
            "Phi_g (m^2/s^3) and every response PSD S_<name> (units^2 per Hz).\n\nKeys:\n%s",
            config_help());
}

static int parse_num(const char *s, double *x)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v))
        return 0;
    *x = v;
    return 1;
}

/* KEY=a:b:c -> sweep; returns 1 if the value has the sweep form. */
static int parse_sweep(const char *arg, const char *key, const char *value, sweep *sw)
{
    const char *c1 = strchr(value, ':');
    if (!c1)
        return 0;
    const char *c2 = strchr(c1 + 1, ':');
    char a[64], b[64], c[64];
    size_t la = (size_t)(c1 - value);
    size_t lb = c2 ? (size_t)(c2 - c1 - 1) : 0;
    if (!c2 || strchr(c2 + 1, ':') || la >= sizeof a || lb >= sizeof b ||
        strlen(c2 + 1) >= sizeof c)
        die_input("command line: argument '%s': key '%s': a sweep is start:stop:step", arg, key);
    memcpy(a, value, la);
    a[la] = '\0';
    memcpy(b, c1 + 1, lb);
    b[lb] = '\0';
    strcpy(c, c2 + 1);
    if (!parse_num(a, &sw->start) || !parse_num(b, &sw->stop) || !parse_num(c, &sw->step))
        die_input("command line: argument '%s': key '%s': sweep bounds are not numbers", arg,
                  key);
    if (!(sw->step > 0.0) || sw->stop < sw->start)
        die_input("command line: argument '%s': key '%s': a sweep needs step > 0 and stop >= "
                  "start",
                  arg, key);
    double n = floor((sw->stop - sw->start) / sw->step * (1.0 + 64.0 * DBL_EPSILON)) + 1.0;
    if (n > SWEEP_MAX_POINTS)
        die_input("command line: argument '%s': key '%s': more than %d sweep points", arg, key,
                  SWEEP_MAX_POINTS);
    sw->count = (size_t)n;
    snprintf(sw->key, sizeof sw->key, "%s", key);
    return 1;
}

/* The value string of point i of a sweep: printed with 15 significant
   digits and parsed back, so the value used is the value shown. */
static void sweep_value(const sweep *sw, size_t i, char *buf, size_t size)
{
    snprintf(buf, size, "%.15g", sw->start + (double)i * sw->step);
}

/* ---- sweep worker ------------------------------------------------------- */

/* What a sweep keeps of each point besides its sigmas. */
typedef struct {
    int have_mu, locked;
    unsigned iterations;
    double xi_e, mu_lock;
} point_info;

typedef struct {
    const config *base;
    const sweep *sw;
    size_t nsw, npoints, nq, stride;
    size_t tid, nthreads;
    double *values;           /* [npoints x stride]: swept values, then sigmas */
    point_info *res;          /* [npoints] the per-point linearization facts */
    /* first failure of this thread */
    size_t err_point;
    int err_status, err_input;
    char err[2 * CONFIG_ERR_MAX];
} worker;

static void point_config(const worker *w, size_t p, config *c, int *st, char *err,
                         size_t errlen, double *vals)
{
    *c = *w->base;
    size_t rem = p;
    for (size_t s = w->nsw; s-- > 0;) {
        size_t i = rem % w->sw[s].count;
        rem /= w->sw[s].count;
        char v[64];
        sweep_value(&w->sw[s], i, v, sizeof v);
        vals[s] = strtod(v, NULL);
        char e[CONFIG_ERR_MAX];
        if (config_set(c, w->sw[s].key, v, "command line", e, sizeof e) != RFBI_OK) {
            snprintf(err, errlen, "command line: sweep point %s=%s: %s", w->sw[s].key, v, e);
            *st = RFBI_EINVAL;
            return;
        }
    }
    char e[CONFIG_ERR_MAX];
    if (config_finish(c, e, sizeof e) != RFBI_OK) {
        snprintf(err, errlen, "%s", e);
        *st = RFBI_EINVAL;
        return;
    }
    *st = RFBI_OK;
}

static void *worker_run(void *arg)
{
    worker *w = arg;
    engine *e = NULL;
    w->err_point = (size_t)-1;
    if (engine_alloc(&e) != RFBI_OK) {
        w->err_point = 0;
        w->err_status = RFBI_ENOMEM;
        snprintf(w->err, sizeof w->err, "%s", rfbi_strerror(RFBI_ENOMEM));
        return NULL;
    }
    config c;
    engine_result *r = malloc(sizeof *r);
    if (!r) {
        engine_free(e);
        w->err_point = 0;
        w->err_status = RFBI_ENOMEM;
        snprintf(w->err, sizeof w->err, "%s", rfbi_strerror(RFBI_ENOMEM));
        return NULL;
    }
    for (size_t p = w->tid; p < w->npoints; p += w->nthreads) {
        int st;
        double *row = w->values + p * w->stride;
        point_config(w, p, &c, &st, w->err, sizeof w->err, row);
        if (st != RFBI_OK) {
            w->err_point = p;
            w->err_status = st;
            w->err_input = 1;
            break;
        }
        st = engine_sigma(e, &c, r);
        if (st != RFBI_OK) {
            w->err_point = p;
            w->err_status = st;
            w->err_input = 0;
            snprintf(w->err, sizeof w->err, "%s", rfbi_strerror(st));
            break;
        }
        memcpy(row + w->nsw, r->sigma, r->nq * sizeof(double));
        w->res[p] = (point_info){r->have_mu, r->locked, r->iterations, r->xi_e, r->mu_lock};
    }
    free(r);
    engine_free(e);
    return NULL;
}

/* ---- output ------------------------------------------------------------- */

static void fmt_num(sbuf *sb, double x)
{
    if (isinf(x))
        sbuf_puts(sb, x > 0 ? "inf" : "-inf");
    else
        sbuf_printf(sb, "%.10e", x);
}

static void json_num(sbuf *sb, double x)
{
    if (!isfinite(x))
        sbuf_puts(sb, "null");
    else
        sbuf_printf(sb, "%.17g", x);
}

/* The extra per-point columns when mu is given. */
static void extras_csv_header(sbuf *sb, int have_mu)
{
    if (have_mu)
        sbuf_puts(sb, ",xi_e,iterations,locked,mu_lock");
}

static int emit(sbuf *sb, FILE *fp)
{
    if (sbuf_status(sb) != RFBI_OK) {
        fprintf(stderr, "rfbi: %s\n", rfbi_strerror(sbuf_status(sb)));
        return EXIT_NUMERIC;
    }
    const char *t = sbuf_text(sb);
    size_t n = strlen(t);
    if (fwrite(t, 1, n, fp) != n || fflush(fp) != 0) {
        fprintf(stderr, "rfbi: cannot write the output\n");
        return EXIT_NUMERIC;
    }
    return 0;
}

static int cmd_sigma(const config *base, const sweep *sw, size_t nsw, out_format fmt)
{
    sbuf sb;
    sbuf_init(&sb);
    int rc = 0;
    if (nsw == 0) {
        engine *e = NULL;
        if (engine_alloc(&e) != RFBI_OK) {
            fprintf(stderr, "rfbi: %s\n", rfbi_strerror(RFBI_ENOMEM));
            return EXIT_NUMERIC;
        }
        engine_result *r = malloc(sizeof *r);
        int st = r ? engine_sigma(e, base, r) : RFBI_ENOMEM;
        if (st != RFBI_OK) {
            fprintf(stderr, "rfbi: sigma: %s\n", rfbi_strerror(st));
            free(r);
            engine_free(e);
            return EXIT_NUMERIC;
        }
        char name[32];
        const char *unit;
        if (fmt == FMT_CSV)
            sbuf_puts(&sb, "quantity,sigma\n");
        else if (fmt == FMT_JSON)
            sbuf_puts(&sb, "{\n  \"sigma\": {");
        else
            sbuf_printf(&sb, "%-10s %17s  %s\n", "quantity", "sigma", "unit");
        for (size_t k = 0; k < r->nq; k++) {
            engine_output_name(e, k, name, sizeof name, &unit);
            if (fmt == FMT_CSV) {
                sbuf_printf(&sb, "%s,", name);
                fmt_num(&sb, r->sigma[k]);
                sbuf_puts(&sb, "\n");
            } else if (fmt == FMT_JSON) {
                sbuf_printf(&sb, "%s\n    \"%s\": ", k ? "," : "", name);
                json_num(&sb, r->sigma[k]);
            } else {
                sbuf_printf(&sb, "%-10s %17.10e  %s\n", name, r->sigma[k], unit);
            }
        }
        if (fmt == FMT_JSON) {
            sbuf_puts(&sb, "\n  },\n  \"units\": {");
            for (size_t k = 0; k < r->nq; k++) {
                engine_output_name(e, k, name, sizeof name, &unit);
                sbuf_printf(&sb, "%s\"%s\": \"%s\"", k ? ", " : "", name, unit);
            }
            sbuf_puts(&sb, "}");
            if (r->have_mu) {
                sbuf_puts(&sb, ",\n  \"xi_e\": ");
                json_num(&sb, r->xi_e);
                sbuf_printf(&sb, ",\n  \"iterations\": %u,\n  \"locked\": %s,\n  \"mu_lock\": ",
                            r->iterations, r->locked ? "true" : "false");
                json_num(&sb, r->mu_lock);
            }
            sbuf_puts(&sb, "\n}\n");
        } else if (r->have_mu) {
            if (fmt == FMT_CSV) {
                sbuf_puts(&sb, "xi_e,");
                fmt_num(&sb, r->xi_e);
                sbuf_printf(&sb, "\niterations,%u\nlocked,%d\nmu_lock,", r->iterations,
                            r->locked);
                fmt_num(&sb, r->mu_lock);
                sbuf_puts(&sb, "\n");
            } else {
                sbuf_printf(&sb, "%-10s %17.10e\n%-10s %17u\n%-10s %17s\n%-10s %17.10e\n",
                            "xi_e", r->xi_e, "iterations", r->iterations, "locked",
                            r->locked ? "yes" : "no", "mu_lock", r->mu_lock);
            }
        }
        if (r->locked)
            fprintf(stderr,
                    "rfbi: note: mu = %g >= mu_lock = %.6g: the linearized isolator locks; "
                    "the building responds as fixed-base\n",
                    base->mu, r->mu_lock);
        free(r);
        engine_free(e);
        rc = emit(&sb, stdout);
        sbuf_free(&sb);
        return rc;
    }

    /* Sweep: validate and size from the first point, then all points. */
    size_t npoints = 1;
    for (size_t s = 0; s < nsw; s++)
        npoints *= sw[s].count;
    if (npoints > SWEEP_MAX_POINTS)
        die_input("command line: a sweep grid of more than %d points", SWEEP_MAX_POINTS);
    const size_t N = base->model.n_stories;
    const size_t nq = MODEL_NQ(N, base->model.base);
    size_t stride = nsw + nq;
    double *values = malloc(npoints * stride * sizeof(double));
    point_info *res = malloc(npoints * sizeof *res);
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    size_t nthreads = ncpu < 1 ? 1 : (size_t)ncpu;
    if (nthreads > THREADS_MAX)
        nthreads = THREADS_MAX;
    if (npoints < 32)
        nthreads = 1;
    worker *wk = calloc(nthreads, sizeof *wk);
    pthread_t *th = calloc(nthreads, sizeof *th);
    if (!values || !res || !wk || !th) {
        fprintf(stderr, "rfbi: %s\n", rfbi_strerror(RFBI_ENOMEM));
        return EXIT_NUMERIC;
    }
    for (size_t t = 0; t < nthreads; t++) {
        wk[t] = (worker){base, sw, nsw, npoints, nq, stride, t, nthreads, values, res,
                         0, 0, 0, {0}};
        if (nthreads == 1 || pthread_create(&th[t], NULL, worker_run, &wk[t]) != 0) {
            worker_run(&wk[t]);
            th[t] = 0;
            wk[t].tid = (size_t)-1; /* joined already */
        }
    }
    for (size_t t = 0; t < nthreads; t++)
        if (wk[t].tid != (size_t)-1)
            pthread_join(th[t], NULL);
    /* the first failing point, whichever thread met it */
    const worker *bad = NULL;
    for (size_t t = 0; t < nthreads; t++)
        if (wk[t].err_point != (size_t)-1 && (!bad || wk[t].err_point < bad->err_point))
            bad = &wk[t];
    if (bad) {
        if (bad->err_input) {
            fprintf(stderr, "rfbi: %s\n", bad->err);
            rc = EXIT_INPUT;
        } else {
            fprintf(stderr, "rfbi: sigma: at sweep point %zu (", bad->err_point + 1);
            const double *row = values + bad->err_point * stride;
            for (size_t s = 0; s < nsw; s++)
                fprintf(stderr, "%s%s=%.15g", s ? ", " : "", sw[s].key, row[s]);
            fprintf(stderr, "): %s\n", bad->err);
            rc = EXIT_NUMERIC;
        }
        goto out;
    }
    const int have_mu = res[0].have_mu;
    char name[32];
    const char *unit;
    if (fmt == FMT_JSON) {
        sbuf_puts(&sb, "{\n  \"keys\": [");
        for (size_t s = 0; s < nsw; s++)
            sbuf_printf(&sb, "%s\"%s\"", s ? ", " : "", sw[s].key);
        sbuf_puts(&sb, "],\n  \"rows\": [");
        for (size_t p = 0; p < npoints; p++) {
            const double *row = values + p * stride;
            sbuf_printf(&sb, "%s\n    {", p ? "," : "");
            for (size_t s = 0; s < nsw; s++) {
                sbuf_printf(&sb, "\"%s\": ", sw[s].key);
                json_num(&sb, row[s]);
                sbuf_puts(&sb, ", ");
            }
            if (have_mu) {
                sbuf_puts(&sb, "\"xi_e\": ");
                json_num(&sb, res[p].xi_e);
                sbuf_printf(&sb, ", \"iterations\": %u, \"locked\": %s, \"mu_lock\": ",
                            res[p].iterations, res[p].locked ? "true" : "false");
                json_num(&sb, res[p].mu_lock);
                sbuf_puts(&sb, ", ");
            }
            sbuf_puts(&sb, "\"sigma\": {");
            for (size_t k = 0; k < nq; k++) {
                model_output_label(N, base->model.base, k, name, sizeof name, &unit);
                sbuf_printf(&sb, "%s\"%s\": ", k ? ", " : "", name);
                json_num(&sb, row[nsw + k]);
            }
            sbuf_puts(&sb, "}}");
        }
        sbuf_puts(&sb, "\n  ]\n}\n");
    } else {
        const char *sep = fmt == FMT_CSV ? "," : " ";
        if (fmt == FMT_TABLE)
            sbuf_puts(&sb, "# ");
        for (size_t s = 0; s < nsw; s++)
            sbuf_printf(&sb, "%s%s", s ? sep : "", sw[s].key);
        if (have_mu) {
            if (fmt == FMT_CSV)
                extras_csv_header(&sb, 1);
            else
                sbuf_puts(&sb, " xi_e iterations locked mu_lock");
        }
        for (size_t k = 0; k < nq; k++) {
            model_output_label(N, base->model.base, k, name, sizeof name, &unit);
            sbuf_printf(&sb, "%s%s", sep, name);
        }
        sbuf_puts(&sb, "\n");
        for (size_t p = 0; p < npoints; p++) {
            const double *row = values + p * stride;
            for (size_t s = 0; s < nsw; s++)
                sbuf_printf(&sb, "%s%.15g", s ? sep : "", row[s]);
            if (have_mu) {
                sbuf_puts(&sb, sep);
                fmt_num(&sb, res[p].xi_e);
                sbuf_printf(&sb, "%s%u%s%d%s", sep, res[p].iterations, sep, res[p].locked, sep);
                fmt_num(&sb, res[p].mu_lock);
            }
            for (size_t k = 0; k < nq; k++) {
                sbuf_puts(&sb, sep);
                fmt_num(&sb, row[nsw + k]);
            }
            sbuf_puts(&sb, "\n");
        }
    }
    rc = emit(&sb, stdout);
out:
    sbuf_free(&sb);
    free(values);
    free(res);
    free(wk);
    free(th);
    return rc;
}

static int cmd_psd(const config *c, out_format fmt)
{
    if (fmt == FMT_JSON)
        die_input("command line: --format json: rfbi psd writes table or csv");
    engine *e = NULL;
    engine_result *r = malloc(sizeof *r);
    double *row = malloc((MODEL_NQ_MAX + 1) * sizeof(double));
    if (!r || !row || engine_alloc(&e) != RFBI_OK) {
        fprintf(stderr, "rfbi: %s\n", rfbi_strerror(RFBI_ENOMEM));
        return EXIT_NUMERIC;
    }
    int st = engine_psd_prepare(e, c, r);
    sbuf sb;
    sbuf_init(&sb);
    const char *sep = fmt == FMT_CSV ? "," : " ";
    if (st == RFBI_OK) {
        sbuf_printf(&sb, "%sf_Hz%sPhi_g", fmt == FMT_CSV ? "" : "# ", sep);
        char name[32];
        for (size_t k = 0; k < r->nq; k++) {
            engine_output_name(e, k, name, sizeof name, NULL);
            sbuf_printf(&sb, "%sS_%s", sep, name);
        }
        sbuf_puts(&sb, "\n");
        for (size_t i = 0; i < c->points && st == RFBI_OK; i++) {
            const double f = c->fmin + (c->fmax - c->fmin) * (double)i / (double)(c->points - 1);
            st = engine_psd_row(e, f, row);
            if (st != RFBI_OK)
                break;
            sbuf_printf(&sb, "%.10e", f);
            for (size_t k = 0; k <= r->nq; k++) {
                sbuf_puts(&sb, sep);
                fmt_num(&sb, row[k]);
            }
            sbuf_puts(&sb, "\n");
        }
    }
    int rc = 0;
    if (st != RFBI_OK) {
        fprintf(stderr, "rfbi: psd: %s\n", rfbi_strerror(st));
        rc = EXIT_NUMERIC;
    } else {
        rc = emit(&sb, stdout);
    }
    sbuf_free(&sb);
    engine_free(e);
    free(r);
    free(row);
    return rc;
}

static double seconds_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void ensure_dir(const char *dir)
{
    struct stat sb;
    if (stat(dir, &sb) == 0) {
        if (!S_ISDIR(sb.st_mode))
            die_input("command line: --out %s is not a folder", dir);
        return;
    }
    if (mkdir(dir, 0777) != 0)
        die_input("command line: cannot create the folder %s", dir);
}

/* The figure definitions named on the command line of rfbi figures or rfbi
   report (every argument that is not an option or an option's value), each
   read and checked; any error is an input error naming file:line. */
static figdef_file *load_definitions(int argc, char **argv, size_t *n)
{
    size_t nfiles = 0;
    for (int i = 2; i < argc; i++) {
        if (argv[i][0] == '-') {
            i++; /* every option of these commands takes a value */
            continue;
        }
        nfiles++;
    }
    if (nfiles == 0)
        die_input("command line: rfbi %s needs the figure definition files (figures/*.ini)",
                  argv[1]);
    figdef_file *defs = calloc(nfiles, sizeof *defs);
    if (!defs) {
        fprintf(stderr, "rfbi: %s\n", rfbi_strerror(RFBI_ENOMEM));
        exit(EXIT_NUMERIC);
    }
    char err[2 * CONFIG_ERR_MAX];
    size_t k = 0;
    for (int i = 2; i < argc; i++) {
        if (argv[i][0] == '-') {
            i++;
            continue;
        }
        int line = 0;
        if (figdef_load(argv[i], &defs[k], &line, err, sizeof err) != RFBI_OK) {
            if (line > 0)
                die_input("%s:%d: %s", argv[i], line, err);
            die_input("%s: %s", argv[i], err);
        }
        k++;
    }
    *n = nfiles;
    return defs;
}

/* rfbi figures [--out DIR] [--cache DIR] FIGURE.ini ... */
static int cmd_figures(int argc, char **argv)
{
    const char *out = "report/figures", *cachedir = NULL;
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--out") == 0 || strcmp(argv[i], "--cache") == 0) {
            if (i + 1 >= argc)
                die_input("command line: option %s needs a folder", argv[i]);
            if (argv[i][2] == 'o')
                out = argv[++i];
            else
                cachedir = argv[++i];
        } else if (argv[i][0] == '-') {
            die_input("command line: unknown option '%s'", argv[i]);
        }
    }
    size_t nfiles;
    figdef_file *defs = load_definitions(argc, argv, &nfiles);
    char err[2 * CONFIG_ERR_MAX];
    ensure_dir(out);
    engine *e = NULL;
    qcache *qc = NULL;
    if (engine_alloc(&e) != RFBI_OK) {
        fprintf(stderr, "rfbi: %s\n", rfbi_strerror(RFBI_ENOMEM));
        return EXIT_NUMERIC;
    }
    if (qcache_alloc(cachedir, &qc) != RFBI_OK) {
        fprintf(stderr, "rfbi: cannot open the cache folder %s\n", cachedir ? cachedir : "");
        return EXIT_NUMERIC;
    }
    int rc = 0;
    for (size_t fi = 0; fi < nfiles && rc == 0; fi++) {
        const figdef_file *f = &defs[fi];
        const double t0 = seconds_now();
        for (size_t pi = 0; pi < f->npanels && rc == 0; pi++) {
            const figdef_panel *p = &f->panels[pi];
            sbuf dat, gp;
            sbuf_init(&dat);
            sbuf_init(&gp);
            char path[4096], tmpbase[128];
            int st = plot_panel_data(e, qc, f, p, &dat, err, sizeof err);
            if (st != RFBI_OK) {
                fprintf(stderr, "rfbi: %s: panel [%s]: %s%s%s\n", f->path, p->id, rfbi_strerror(st),
                        err[0] ? ": " : "", err);
                rc = st == RFBI_EINVAL ? EXIT_INPUT : EXIT_NUMERIC;
            }
            if (rc == 0 && plot_panel_script(f, p, &gp) != RFBI_OK)
                rc = EXIT_NUMERIC;
            if (rc == 0) {
                snprintf(path, sizeof path, "%s/%s.dat", out, p->id);
                if (plot_write_atomic(path, sbuf_text(&dat), dat.len) != RFBI_OK)
                    rc = EXIT_NUMERIC;
                snprintf(path, sizeof path, "%s/%s.gp", out, p->id);
                if (rc == 0 && plot_write_atomic(path, sbuf_text(&gp), gp.len) != RFBI_OK)
                    rc = EXIT_NUMERIC;
                if (rc != 0)
                    fprintf(stderr, "rfbi: cannot write %s\n", path);
            }
            if (rc == 0) {
                snprintf(tmpbase, sizeof tmpbase, ".%s.tmp", p->id);
                snprintf(path, sizeof path, "%s.gp", p->id);
                if (plot_gnuplot_run(out, path, tmpbase, err, sizeof err) != RFBI_OK) {
                    fprintf(stderr, "rfbi: %s\n", err);
                    rc = EXIT_NUMERIC;
                }
            }
            for (int x = 0; x < 2 && rc == 0; x++) {
                const char *ext = x ? "pdf" : "png";
                char from[4096];
                snprintf(from, sizeof from, "%s/.%s.tmp.%s", out, p->id, ext);
                snprintf(path, sizeof path, "%s/%s.%s", out, p->id, ext);
                if (rename(from, path) != 0) {
                    fprintf(stderr, "rfbi: cannot write %s\n", path);
                    rc = EXIT_NUMERIC;
                }
            }
            sbuf_free(&dat);
            sbuf_free(&gp);
        }
        if (rc == 0)
            fprintf(stderr, "rfbi: %s: %zu panel%s (%s .. %s) in %.2f s\n", f->id, f->npanels,
                    f->npanels == 1 ? "" : "s", f->panels[0].id, f->panels[f->npanels - 1].id,
                    seconds_now() - t0);
    }
    engine_free(e);
    qcache_free(qc);
    free(defs);
    return rc;
}

static char *read_text(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    sbuf sb;
    sbuf_init(&sb);
    const int bad = sbuf_read(&sb, fp) != RFBI_OK;
    fclose(fp);
    if (bad) {
        sbuf_free(&sb);
        return NULL;
    }
    if (!sb.text)
        sbuf_puts(&sb, "");
    return sb.text; /* owned by the caller */
}

/* The first line a command prints, or "(not found)". */
static void tool_version(const char *cmd, char *out, size_t size)
{
    snprintf(out, size, "(not found)");
    FILE *pp = popen(cmd, "r");
    if (!pp)
        return;
    char line[256];
    if (fgets(line, sizeof line, pp)) {
        line[strcspn(line, "\r\n")] = '\0';
        snprintf(out, size, "%s", line);
    }
    pclose(pp);
}

/* The shared object that defines symbol sym, resolved through links. */
static void library_of(void *sym, char *out, size_t size)
{
    Dl_info info;
    snprintf(out, size, "(statically linked)");
    if (sym && dladdr(sym, &info) && info.dli_fname) {
        char real[4096];
        if (realpath(info.dli_fname, real))
            snprintf(out, size, "%s", real);
        else
            snprintf(out, size, "%s", info.dli_fname);
    }
}

/* The report's provenance: what was linked and found now, never the clock. */
static int report_meta(rquery *q)
{
    char buf[8192];
    int st = rquery_set_meta(q, "version", RFBI_VERSION);
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    time_t t = sde && *sde ? (time_t)strtoll(sde, NULL, 10) : 0;
    struct tm tm;
    if (gmtime_r(&t, &tm))
        strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "commit_date", sde && *sde ? buf : "(SOURCE_DATE_EPOCH unset)");
    int maj, min, pat;
    LAPACKE_ilaver(&maj, &min, &pat);
    char lib[4096];
    library_of(dlsym(RTLD_DEFAULT, "dgeev_"), lib, sizeof lib);
    snprintf(buf, sizeof buf, "LAPACK %d.%d.%d (%s)", maj, min, pat, lib);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "lapack", buf);
    library_of(dlsym(RTLD_DEFAULT, "dgemm_"), lib, sizeof lib);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "blas", lib);
    snprintf(buf, sizeof buf, "cairo %s", cairo_version_string());
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "cairo", buf);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "fftw", fftw_version);
    tool_version("gnuplot --version 2>/dev/null", buf, sizeof buf);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "gnuplot", buf);
    tool_version("pandoc --version 2>/dev/null", buf, sizeof buf);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "pandoc", buf);
    tool_version("pdflatex --version 2>/dev/null", buf, sizeof buf);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "pdflatex", buf);
    if (st == RFBI_OK)
        st = rquery_set_meta(q, "cc", "gcc " __VERSION__);
    return st;
}

/* rfbi report [--template FILE] [--out FILE] [--figdir DIR] [--cache DIR] FIGURE.ini ... */
static int cmd_report(int argc, char **argv)
{
    const char *tmplpath = "templates/report.md.in", *out = "build/report/report.md";
    const char *figdir = "figures", *cachedir = NULL;
    for (int i = 2; i < argc; i++) {
        if (argv[i][0] != '-')
            continue;
        const char **dst = !strcmp(argv[i], "--template") ? &tmplpath
                           : !strcmp(argv[i], "--out")    ? &out
                           : !strcmp(argv[i], "--figdir") ? &figdir
                           : !strcmp(argv[i], "--cache")  ? &cachedir
                                                          : NULL;
        if (!dst)
            die_input("command line: unknown option '%s'", argv[i]);
        if (i + 1 >= argc)
            die_input("command line: option %s needs a value", argv[i]);
        *dst = argv[++i];
    }
    size_t nfiles;
    figdef_file *defs = load_definitions(argc, argv, &nfiles);
    char *text = read_text(tmplpath);
    if (!text)
        die_input("%s: cannot read the template", tmplpath);
    char err[4096] = "";
    rquery *q = NULL;
    sbuf doc;
    sbuf_init(&doc);
    int rc = 0;
    const rquery_opts o = {cachedir, defs, nfiles, 0};
    int st = rquery_alloc(&o, &q);
    if (st == RFBI_OK)
        st = report_meta(q);
    if (st != RFBI_OK) {
        fprintf(stderr, "rfbi: report: %s\n", rfbi_strerror(st));
        rc = EXIT_NUMERIC;
    }
    /* every point of every sweep panel by both routes, first (in parallel) */
    if (rc == 0 && (st = rquery_verify_panels(q, err, sizeof err)) != RFBI_OK) {
        fprintf(stderr, "rfbi: report: verification: %s\n", err);
        rc = st == RFBI_EINVAL ? EXIT_INPUT : EXIT_NUMERIC;
    }
    /* two passes: the first computes every value (so the verification's
       counts and largest difference are final wherever the text quotes them),
       the second, all from the cache, is the document */
    if (rc == 0 &&
        (st = tmpl_render(q, text, tmplpath, defs, nfiles, figdir, &doc, err, sizeof err)) ==
            RFBI_OK) {
        sbuf_free(&doc);
        sbuf_init(&doc);
        st = tmpl_render(q, text, tmplpath, defs, nfiles, figdir, &doc, err, sizeof err);
    }
    if (rc == 0 && st != RFBI_OK) {
        fprintf(stderr, "rfbi: %s\n", err);
        rc = st == RFBI_EFORMAT || st == RFBI_EINVAL ? EXIT_INPUT : EXIT_NUMERIC;
    }
    /* the folder of the output, then the output under a temporary name */
    if (rc == 0) {
        char dir[4096];
        snprintf(dir, sizeof dir, "%s", out);
        char *slash = strrchr(dir, '/');
        if (slash) {
            *slash = '\0';
            ensure_dir(dir);
        }
        if (plot_write_atomic(out, sbuf_text(&doc), doc.len) != RFBI_OK) {
            fprintf(stderr, "rfbi: cannot write %s\n", out);
            rc = EXIT_NUMERIC;
        }
    }
    if (rc == 0) {
        size_t computed, served;
        rquery_counts(q, &computed, &served);
        fprintf(stderr, "rfbi: report: %s (%zu configurations computed by both routes, %zu "
                        "answers from the cache)\n",
                out, computed, served);
    }
    rquery_free(q);
    sbuf_free(&doc);
    free(text);
    free(defs);
    return rc;
}

/* rfbi fig1 [--out DIR] [N=5] */
static int cmd_fig1(int argc, char **argv)
{
    const char *out = "report/figures";
    long N = 5;
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strncmp(argv[i], "N=", 2) == 0) {
            char *end;
            N = strtol(argv[i] + 2, &end, 10);
            if (!argv[i][2] || *end || N < 1 || N > 12)
                die_input("command line: argument '%s': key 'N': the schematic draws 1..12 stories",
                          argv[i]);
        } else {
            die_input("command line: argument '%s': rfbi fig1 takes --out DIR and N=", argv[i]);
        }
    }
    ensure_dir(out);
    char png[4096], pdf[4096];
    snprintf(png, sizeof png, "%s/fig1.png", out);
    snprintf(pdf, sizeof pdf, "%s/fig1.pdf", out);
    const double t0 = seconds_now();
    int st = schematic_draw((size_t)N, png, pdf);
    if (st != RFBI_OK) {
        fprintf(stderr, "rfbi: fig1: %s\n", rfbi_strerror(st));
        return EXIT_NUMERIC;
    }
    fprintf(stderr, "rfbi: fig1: schematic in %.2f s\n", seconds_now() - t0);
    return 0;
}

/* rfbi timehist: the nonlinear stick-slip response to a record or a sample. */
static int cmd_timehist(const config *c)
{
    if (!c->record[0])
        die_input("command line: rfbi timehist needs record=FILE or record=sample");
    /* the ground acceleration */
    double *ag = NULL, dt = 0.0;
    size_t npts = 0;
    record *rec = NULL;
    char err[2 * CONFIG_ERR_MAX], path[1100];
    if (strcmp(c->record, "sample") == 0) {
        const double n = floor(c->duration / c->dt + 0.5) + 1.0;
        if (n > 1e7)
            die_input("command line: duration / dt is more than 1e7 steps");
        size_t m = 16;
        while ((double)m < n)
            m *= 2;
        sample_workspace *sw = NULL;
        ag = malloc(m * sizeof *ag);
        if (!ag || sample_workspace_alloc(&c->spectrum, m, c->dt, &sw) != RFBI_OK ||
            sample_draw(sw, (uint64_t)c->seed, 0, ag) != RFBI_OK) {
            fprintf(stderr, "rfbi: timehist: cannot draw the sample\n");
            return EXIT_NUMERIC;
        }
        sample_workspace_free(sw);
        npts = (size_t)n;
        dt = c->dt;
    } else {
        if (record_path(c->records, c->record, path, sizeof path) != RFBI_OK)
            die_input("command line: key 'record': the path is too long");
        int line = 0;
        const int st = record_read(path, RECORD_AUTO, c->column, c->units, &rec, &line, err, sizeof err);
        if (st != RFBI_OK) {
            if (line > 0)
                die_input("%s:%d: %s", path, line, err);
            die_input("%s: %s", path, err);
        }
        ag = rec->acc;
        npts = rec->n;
        dt = rec->dt;
    }
    /* the building, with the friction itself in place of xi_e */
    model *mdl = NULL;
    double fmax;
    int st = timehist_model_alloc(&c->model, c->have_mu, c->mu, &mdl, &fmax);
    if (st != RFBI_OK) {
        fprintf(stderr, "rfbi: timehist: %s\n", rfbi_strerror(st));
        return EXIT_NUMERIC;
    }
    const int iso = c->model.base == MODEL_BASE_ISOLATED;
    const size_t N = mdl->N, nq = mdl->nq;
    size_t substeps;
    if (timehist_model_substeps(mdl, dt, c->substeps, TIMEHIST_OMEGA_H, &substeps) != RFBI_OK)
        die_input("command line: the step %g s needs a million or more RK4 substeps for the "
                  "building's highest frequency", dt);
    const size_t ncol = 1 + 3 * (iso ? N + 1 : N) + (iso ? 2 : 0); /* ag, y, v, a, stuck, F */
    double *x = malloc(npts * nq * sizeof *x), *F = malloc(npts * sizeof *F);
    int *stk = malloc(npts * sizeof *stk);
    double *row = malloc(ncol * sizeof *row), *peak = calloc(ncol, sizeof *peak),
           *tpeak = calloc(ncol, sizeof *tpeak);
    if (!x || !F || !stk || !row || !peak || !tpeak) {
        fprintf(stderr, "rfbi: timehist: %s\n", rfbi_strerror(RFBI_ENOMEM));
        return EXIT_NUMERIC;
    }
    st = timehist_model_run(mdl, fmax, ag, npts, dt, c->substeps, TIMEHIST_OMEGA_H, x, stk, F);
    if (st != RFBI_OK) {
        fprintf(stderr, "rfbi: timehist: %s\n", rfbi_strerror(st));
        return EXIT_NUMERIC;
    }
    sbuf body;
    sbuf_init(&body);
    const size_t blk = iso ? N + 1 : N;
    for (size_t i = 0; i < npts; i++) {
        row[0] = ag[i];
        memcpy(row + 1, x + i * nq, 3 * blk * sizeof *row); /* y, v, a: drifts are not columns */
        if (iso) {
            row[ncol - 2] = stk[i];
            row[ncol - 1] = F[i];
        }
        const double t = (rec ? rec->t0 : 0.0) + (double)i * dt;
        sbuf_printf(&body, "%.6f", t);
        for (size_t k = 0; k < ncol; k++) {
            sbuf_printf(&body, ",%.10e", row[k]);
            if (fabs(row[k]) > peak[k]) {
                peak[k] = fabs(row[k]);
                tpeak[k] = t;
            }
        }
        sbuf_puts(&body, "\n");
    }
    /* the peaks first, as comments; then the header and the rows */
    sbuf out;
    sbuf_init(&out);
    char name[32];
    const char *unit;
    sbuf_printf(&out, "# rfbi timehist: %s, %s base, N = %zu, mu' = %g, %zu steps of %g s "
                      "(%zu substeps)\n",
                c->record, iso ? "isolated" : "fixed", N, iso && c->have_mu ? c->mu : 0.0, npts,
                dt, substeps);
    sbuf_printf(&out, "# peak |ag| = %.6e m/s^2 at t = %.4f s\n", peak[0], tpeak[0]);
    for (size_t k = 0; k < 3 * blk; k++) {
        model_output_label(N, c->model.base, k, name, sizeof name, &unit);
        sbuf_printf(&out, "# peak |%s| = %.6e %s at t = %.4f s\n", name, peak[1 + k], unit,
                    tpeak[1 + k]);
    }
    sbuf_puts(&out, "t,ag");
    for (size_t k = 0; k < 3 * blk; k++) {
        model_output_label(N, c->model.base, k, name, sizeof name, NULL);
        sbuf_printf(&out, ",%s", name);
    }
    if (iso)
        sbuf_puts(&out, ",stuck,F");
    sbuf_puts(&out, "\n");
    sbuf_append(&out, sbuf_text(&body), body.len);
    const int rc = emit(&out, stdout);
    sbuf_free(&out);
    sbuf_free(&body);
    model_free(mdl);
    free(x);
    free(F);
    free(stk);
    free(row);
    free(peak);
    free(tpeak);
    if (rec)
        record_free(rec);
    else
        free(ag);
    return rc;
}

/* ---- rfbi montecarlo ---------------------------------------------------- */

typedef struct {
    int tty;
    double t0;
    size_t shown; /* last bar length drawn */
} progress_bar;

static void progress_draw(size_t done, size_t total, void *ctx)
{
    progress_bar *pb = ctx;
    if (!pb->tty)
        return;
    enum { WIDTH = 40 };
    const size_t fill = done * WIDTH / total;
    if (fill == pb->shown && done != total && done % 16 != 0)
        return;
    pb->shown = fill;
    char bar[WIDTH + 1];
    for (size_t i = 0; i < WIDTH; i++)
        bar[i] = i < fill ? '#' : '.';
    bar[WIDTH] = '\0';
    const double el = seconds_now() - pb->t0;
    const double eta = done ? el * (double)(total - done) / (double)done : 0.0;
    fprintf(stderr, "\rrfbi: montecarlo [%s] %zu/%zu samples, %.0f s left ", bar, done, total,
            eta);
    if (done == total)
        fputc('\n', stderr);
    fflush(stderr);
}

/* rfbi montecarlo: the ensemble sigma of the nonlinear model beside the
   equivalent linearization of the same configuration. */
static int cmd_montecarlo(const config *c, out_format fmt)
{
    const int iso = c->model.base == MODEL_BASE_ISOLATED;
    if (iso && !c->have_mu)
        die_input("command line: rfbi montecarlo on the isolated base needs mu= (the friction "
                  "itself; xi_e is what linearization makes of it)");
    engine *e = NULL;
    if (engine_alloc(&e) != RFBI_OK) {
        fprintf(stderr, "rfbi: %s\n", rfbi_strerror(RFBI_ENOMEM));
        return EXIT_NUMERIC;
    }
    progress_bar pb = {isatty(fileno(stderr)), seconds_now(), (size_t)-1};
    montecarlo_result res;
    int st = montecarlo_config_run(e, c, progress_draw, &pb, &res);
    if (st == RFBI_EINVAL)
        die_input("command line: duration, transient and dt give more than 2^26 points a "
                  "sample, or a window of fewer than 2 points");
    if (st != RFBI_OK) {
        if (res.bad != SIZE_MAX)
            fprintf(stderr, "rfbi: montecarlo: sample %zu: %s\n", res.bad, rfbi_strerror(st));
        else
            fprintf(stderr, "rfbi: montecarlo: %s%s\n", rfbi_strerror(st),
                    st == RFBI_EUNSTABLE ? " (the structure without friction has an undamped "
                                           "mode: give xi_b > 0 and damping ratios > 0)"
                                         : "");
        return EXIT_NUMERIC;
    }
    const montecarlo_opts *o = &res.opts;
    const montecarlo_plan *plan = &res.plan;
    const engine_result *r = &res.el;
    const size_t nq = res.nq, N = c->model.n_stories;
    const double T = plan->window;

    sbuf out;
    sbuf_init(&out);
    char name[32];
    const char *unit;
    if (fmt == FMT_CSV)
        sbuf_puts(&out, "quantity,sigma_mc,ci_low,ci_high,sigma_el,rel_diff\n");
    else if (fmt == FMT_JSON) {
        sbuf_printf(&out, "{\"base\": \"%s\", \"N\": %zu, \"mu\": ", iso ? "isolated" : "fixed",
                    N);
        json_num(&out, iso ? c->mu : 0.0);
        sbuf_printf(&out, ", \"samples\": %zu, \"seed\": %zu", o->samples, c->seed);
        const char *keys[] = {"duration", "transient", "dt", "h", "period", "confidence", "xi_e"};
        const double v[] = {T, plan->transient, o->dt, plan->h, plan->period, o->confidence,
                            r->have_mu ? r->xi_e : c->model.xi_e};
        for (size_t j = 0; j < sizeof v / sizeof v[0]; j++) {
            sbuf_printf(&out, ", \"%s\": ", keys[j]);
            json_num(&out, v[j]);
        }
        sbuf_printf(&out, ", \"locked\": %s, \"quantities\": [\n", r->locked ? "true" : "false");
    } else {
        sbuf_printf(&out,
                    "# rfbi montecarlo: %s base, N = %zu, mu' = %g, input %s; %zu samples "
                    "(seed %zu) of %g s after a %g s transient; dt = %g s, h = %g s, "
                    "sample period %g s\n",
                    iso ? "isolated" : "fixed", N, iso ? c->mu : 0.0, c->input, o->samples,
                    c->seed, T, plan->transient, o->dt, plan->h, plan->period);
        if (iso) {
            if (r->locked)
                sbuf_printf(&out, "# equivalent linearization: locked (mu' >= mu_lock = %.6g)\n",
                            r->mu_lock);
            else
                sbuf_printf(&out, "# equivalent linearization: xi_e = %.6g (mu_lock = %.6g)\n",
                            r->xi_e, r->mu_lock);
        }
        sbuf_printf(&out, "# ci: %g%% interval of sigma_mc; peaks: mean of max |x| over the "
                          "window; peak_el = Davenport factor x sigma_el, peak_el_dk = with Der "
                          "Kiureghian's bandwidth correction\n",
                    100.0 * o->confidence);
        sbuf_printf(&out, "%-8s %16s %16s %16s %16s %10s %16s %16s %16s %16s  %s\n", "quantity",
                    "sigma_mc", "ci_low", "ci_high", "sigma_el", "rel_diff", "sigma_el_sampled",
                    "peak_mc", "peak_el", "peak_el_dk", "unit");
    }
    for (size_t k = 0; k < nq; k++) {
        montecarlo_stat s;
        double pel, peld;
        if (montecarlo_result_stat(&res, k, 0, &s, &pel) != RFBI_OK ||
            montecarlo_result_stat(&res, k, 1, &s, &peld) != RFBI_OK)
            die_input("command line: duration=%g s is too short for a peak factor (nu T < 2)", T);
        model_output_label(N, c->model.base, k, name, sizeof name, &unit);
        const double sel = r->sigma[k], l0 = res.lambda[3 * k];
        const double rel = sel > 0.0 ? s.sigma / sel - 1.0 : (s.sigma > 0.0 ? INFINITY : 0.0);
        if (fmt == FMT_CSV) {
            sbuf_printf(&out, "%s", name);
            const double v[5] = {s.sigma, s.sigma_lo, s.sigma_hi, sel, rel};
            for (size_t j = 0; j < 5; j++) {
                sbuf_puts(&out, ",");
                fmt_num(&out, v[j]);
            }
            sbuf_puts(&out, "\n");
        } else if (fmt == FMT_JSON) {
            sbuf_printf(&out, "  {\"quantity\": \"%s\", \"unit\": \"%s\"", name, unit);
            const char *keys[] = {"sigma_mc", "ci_low",  "ci_high",     "sigma_el",
                                  "rel_diff", "sigma_el_sampled", "peak_mc", "peak_ci_low",
                                  "peak_ci_high", "peak_el", "peak_el_dk"};
            const double v[] = {s.sigma, s.sigma_lo, s.sigma_hi, sel,       rel, sqrt(l0),
                                s.peak,  s.peak_lo,  s.peak_hi,  pel, peld};
            for (size_t j = 0; j < sizeof v / sizeof v[0]; j++) {
                sbuf_printf(&out, ", \"%s\": ", keys[j]);
                json_num(&out, v[j]);
            }
            sbuf_puts(&out, k + 1 < nq ? "},\n" : "}\n");
        } else {
            sbuf_printf(&out, "%-8s", name);
            const double v[3] = {s.sigma, s.sigma_lo, s.sigma_hi};
            for (size_t j = 0; j < 3; j++)
                sbuf_printf(&out, " %16.9e", v[j]);
            sbuf_printf(&out, " %16.9e %+10.4f %16.9e %16.9e %16.9e %16.9e  %s\n", sel, rel,
                        sqrt(l0), s.peak, pel, peld, unit);
        }
    }
    if (fmt == FMT_JSON)
        sbuf_puts(&out, "]}\n");
    fprintf(stderr,
            "rfbi: montecarlo: %zu samples in %.2f s on %zu threads (%.3g steps/s); "
            "equivalent linearization %.3g s\n",
            o->samples, res.seconds_mc, o->threads, res.steps / res.seconds_mc, res.seconds_el);
    const int rc = emit(&out, stdout);
    sbuf_free(&out);
    engine_free(e);
    montecarlo_result_free(&res);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage_main(stderr);
        return EXIT_INPUT;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        usage_main(stdout);
        return 0;
    }
    if (strcmp(cmd, "figures") == 0)
        return cmd_figures(argc, argv);
    if (strcmp(cmd, "fig1") == 0)
        return cmd_fig1(argc, argv);
    if (strcmp(cmd, "report") == 0)
        return cmd_report(argc, argv);
    int is_sigma = strcmp(cmd, "sigma") == 0, is_psd = strcmp(cmd, "psd") == 0;
    const int is_th = strcmp(cmd, "timehist") == 0, is_mc = strcmp(cmd, "montecarlo") == 0;
    if (!is_sigma && !is_psd && !is_th && !is_mc)
        die_input("unknown command '%s' (try 'rfbi --help')", cmd);

    out_format fmt = FMT_TABLE;
    const char *ini = NULL;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            if (is_sigma)
                usage_sigma(stdout);
            else if (is_mc)
                usage_montecarlo(stdout);
            else
                usage_psd(stdout);
            return 0;
        }
        if (strcmp(a, "-c") == 0) {
            if (i + 1 >= argc)
                die_input("command line: option -c needs a file name");
            ini = argv[++i];
        } else if (strcmp(a, "--format") == 0 || strncmp(a, "--format=", 9) == 0) {
            const char *f = a[8] == '=' ? a + 9 : (i + 1 < argc ? argv[++i] : NULL);
            if (!f)
                die_input("command line: option --format needs table, csv or json");
            if (strcmp(f, "table") == 0)
                fmt = FMT_TABLE;
            else if (strcmp(f, "csv") == 0)
                fmt = FMT_CSV;
            else if (strcmp(f, "json") == 0)
                fmt = FMT_JSON;
            else
                die_input("command line: option --format: '%s' is not table, csv or json", f);
        } else if (a[0] == '-' && !strchr(a, '=')) {
            die_input("command line: unknown option '%s'", a);
        } else if (!strchr(a, '=')) {
            die_input("command line: argument '%s' is not KEY=VALUE", a);
        }
    }

    config *c = malloc(sizeof *c);
    if (!c) {
        fprintf(stderr, "rfbi: %s\n", rfbi_strerror(RFBI_ENOMEM));
        return EXIT_NUMERIC;
    }
    config_default(c);
    char err[CONFIG_ERR_MAX];
    if (ini) {
        int line = 0;
        int st = config_load_ini(c, ini, &line, err, sizeof err);
        if (st != RFBI_OK) {
            if (line > 0)
                die_input("%s:%d: %s", ini, line, err);
            die_input("%s: %s", ini, err);
        }
    }
    sweep sw[SWEEP_MAX_KEYS];
    size_t nsw = 0;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-c") == 0 || strcmp(a, "--format") == 0) {
            i++;
            continue;
        }
        if (a[0] == '-' && strncmp(a, "--format=", 9) == 0)
            continue;
        const char *eq = strchr(a, '=');
        char key[64];
        size_t kl = (size_t)(eq - a);
        if (kl == 0 || kl >= sizeof key)
            die_input("command line: argument '%s' has no key", a);
        memcpy(key, a, kl);
        key[kl] = '\0';
        const char *value = eq + 1;
        if (!config_key_known(key))
            die_input("command line: argument '%s': unknown key '%s'", a, key);
        if (config_key_numeric(key) && strchr(value, ':')) {
            if (!is_sigma)
                die_input("command line: argument '%s': key '%s': sweeps are for rfbi sigma", a,
                          key);
            if (nsw == SWEEP_MAX_KEYS)
                die_input("command line: argument '%s': at most %d swept keys", a,
                          SWEEP_MAX_KEYS);
            for (size_t s = 0; s < nsw; s++)
                if (strcmp(sw[s].key, key) == 0)
                    die_input("command line: argument '%s': key '%s' is swept twice", a, key);
            parse_sweep(a, key, value, &sw[nsw]);
            /* the start value stands in until each point sets its own */
            char v[64];
            sweep_value(&sw[nsw], 0, v, sizeof v);
            if (config_set(c, key, v, "command line", err, sizeof err) != RFBI_OK)
                die_input("command line: argument '%s': %s", a, err);
            nsw++;
            continue;
        }
        if (strchr(value, ':') && (strcmp(key, "N") == 0))
            die_input("command line: argument '%s': key 'N' cannot be swept (the outputs "
                      "change with N); run one N at a time",
                      a);
        if (config_set(c, key, value, "command line", err, sizeof err) != RFBI_OK)
            die_input("command line: argument '%s': %s", a, err);
    }
    if (config_finish(c, err, sizeof err) != RFBI_OK)
        die_input("%s", err);
    if (nsw) {
        /* the last point must be valid too (the first was checked above) */
        config last = *c;
        for (size_t s = 0; s < nsw; s++) {
            char v[64];
            sweep_value(&sw[s], sw[s].count - 1, v, sizeof v);
            if (config_set(&last, sw[s].key, v, "command line", err, sizeof err) != RFBI_OK)
                die_input("command line: sweep of '%s' ends at %s: %s", sw[s].key, v, err);
        }
        if (config_finish(&last, err, sizeof err) != RFBI_OK)
            die_input("%s", err);
    }
    int rc = is_sigma ? cmd_sigma(c, sw, nsw, fmt)
             : is_th  ? cmd_timehist(c)
             : is_mc  ? cmd_montecarlo(c, fmt)
                      : cmd_psd(c, fmt);
    free(c);
    return rc;
}
