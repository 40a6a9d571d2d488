/*
 * cmd_timehist.c — rfbi timehist: the nonlinear stick-slip response of one
 * configuration to a recorded motion or to a sample of its input spectrum,
 * as csv: the peaks first (comments), then a row per record step.
 */
#include "cli/args.h"
#include "cli/commands.h"
#include "core/errors.h"
#include "nonlinear/record.h"
#include "nonlinear/sample.h"
#include "nonlinear/timehist.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const cli_command command = {
    "timehist",
    "usage: rfbi timehist [-c FILE.ini|-] [KEY=VALUE ...] record=FILE|sample [--format csv]\n\n"
    "Integrates the nonlinear stick-slip model (the friction mu' M_t g on the base\n"
    "itself, not its linearization) under a recorded ground motion (an AT2 file or\n"
    "columns; a name without '/' is looked up in records=) or under record=sample,\n"
    "a sample of the input spectrum of duration= seconds at step dt= (seed=).\n"
    "Prints csv: t, ag, y.., v.., a.. and, isolated, stuck (1 while the base\n"
    "sticks) and the friction force F; the peaks of each column come first, as\n"
    "comments.\n",
    CLI_OPT_CONFIG | CLI_OPT_FORMAT,
    1u << CLI_CSV,
    CLI_CSV,
    CLI_KEYS_BUILDING " mu " CLI_KEYS_INPUT " record records column units seed duration dt "
    "substeps",
    0,
};

int cmd_timehist(int argc, char **argv)
{
    /* parse */
    cli_args a;
    cli_parse(&command, argc, argv, &a);
    sweep_axis none[SWEEP_AXES_MAX];
    size_t nax;
    config *c = cli_config(&command, &a, none, &nax);
    if (!c->record[0])
        cli_die("command line: rfbi timehist needs record=FILE or record=sample");
    /* the ground acceleration */
    double *ag = NULL, dt = 0.0;
    size_t npts = 0;
    record *rec = NULL;
    char err[2 * CONFIG_ERR_MAX], path[1100];
    if (strcmp(c->record, "sample") == 0) {
        const double n = floor(c->duration / c->dt + 0.5) + 1.0;
        if (n > 1e7)
            cli_die("command line: duration / dt is more than 1e7 steps");
        size_t m = 16;
        while ((double)m < n)
            m *= 2;
        sample_workspace *sw = NULL;
        ag = malloc(m * sizeof *ag);
        if (!ag || sample_workspace_alloc(&c->prob.spectrum, m, c->dt, &sw) != RFBI_OK ||
            sample_draw(sw, (uint64_t)c->seed, 0, ag) != RFBI_OK) {
            fprintf(stderr, "rfbi: timehist: cannot draw the sample\n");
            return CLI_EXIT_NUMERIC;
        }
        sample_workspace_free(sw);
        npts = (size_t)n;
        dt = c->dt;
    } else {
        if (record_path(c->records, c->record, path, sizeof path) != RFBI_OK)
            cli_die("command line: key 'record': the path is too long");
        int line = 0;
        const int st = record_read(path, RECORD_AUTO, c->column, c->units, &rec, &line, err, sizeof err);
        if (st != RFBI_OK) {
            if (line > 0)
                cli_die("%s:%d: %s", path, line, err);
            cli_die("%s: %s", path, err);
        }
        ag = rec->acc;
        npts = rec->n;
        dt = rec->dt;
    }
    /* the building, with the friction itself in place of xi_e */
    model *mdl = NULL;
    double fmax;
    int st = timehist_model_alloc(&c->prob.model, c->prob.have_mu, c->prob.mu, &mdl, &fmax);
    if (st != RFBI_OK) {
        fprintf(stderr, "rfbi: timehist: %s\n", rfbi_strerror(st));
        return CLI_EXIT_NUMERIC;
    }
    const int iso = c->prob.model.base == MODEL_BASE_ISOLATED;
    const size_t N = mdl->N, nq = mdl->nq;
    size_t substeps;
    if (timehist_model_substeps(mdl, dt, c->substeps, TIMEHIST_OMEGA_H, &substeps) != RFBI_OK)
        cli_die("command line: the step %g s needs a million or more RK4 substeps for the "
                  "building's highest frequency", dt);
    const size_t ncol = 1 + 3 * (iso ? N + 1 : N) + (iso ? 2 : 0); /* ag, y, v, a, stuck, F */
    double *x = malloc(npts * nq * sizeof *x), *F = malloc(npts * sizeof *F);
    int *stk = malloc(npts * sizeof *stk);
    double *row = malloc(ncol * sizeof *row), *peak = calloc(ncol, sizeof *peak),
           *tpeak = calloc(ncol, sizeof *tpeak);
    if (!x || !F || !stk || !row || !peak || !tpeak) {
        fprintf(stderr, "rfbi: timehist: %s\n", rfbi_strerror(RFBI_ENOMEM));
        return CLI_EXIT_NUMERIC;
    }
    st = timehist_model_run(mdl, fmax, ag, npts, dt, c->substeps, TIMEHIST_OMEGA_H, x, stk, F);
    if (st != RFBI_OK) {
        fprintf(stderr, "rfbi: timehist: %s\n", rfbi_strerror(st));
        return CLI_EXIT_NUMERIC;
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
                c->record, iso ? "isolated" : "fixed", N, iso && c->prob.have_mu ? c->prob.mu : 0.0, npts,
                dt, substeps);
    sbuf_printf(&out, "# peak |ag| = %.6e m/s^2 at t = %.4f s\n", peak[0], tpeak[0]);
    for (size_t k = 0; k < 3 * blk; k++) {
        model_output_label(N, c->prob.model.base, k, name, sizeof name, &unit);
        sbuf_printf(&out, "# peak |%s| = %.6e %s at t = %.4f s\n", name, peak[1 + k], unit,
                    tpeak[1 + k]);
    }
    sbuf_puts(&out, "t,ag");
    for (size_t k = 0; k < 3 * blk; k++) {
        model_output_label(N, c->prob.model.base, k, name, sizeof name, NULL);
        sbuf_printf(&out, ",%s", name);
    }
    if (iso)
        sbuf_puts(&out, ",stuck,F");
    sbuf_puts(&out, "\n");
    sbuf_append(&out, sbuf_text(&body), body.len);
    const int rc = cli_emit(&out);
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
    free(c);
    return rc;
}

