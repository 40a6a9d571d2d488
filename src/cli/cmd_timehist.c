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

/* The ground acceleration: a sample of the input (record=sample; *ag is
   then the caller's to free) or the record (*rec owns it).  Returns an exit
   status (input errors exit here). */
static int ground(const config *c, double **ag, size_t *npts, double *dt, record **rec)
{
    *rec = NULL;
    if (strcmp(c->record, "sample") != 0) {
        char err[2 * CONFIG_ERR_MAX], key[1200];
        if (config_record_read(c, rec, key, sizeof key, err, sizeof err) != RFBI_OK)
            cli_die("%s", err);
        *ag = (*rec)->acc;
        *npts = (*rec)->n;
        *dt = (*rec)->dt;
        return 0;
    }
    const double n = floor(c->duration / c->dt + 0.5) + 1.0;
    if (n > RECORD_POINTS_MAX)
        cli_die("command line: duration / dt gives more than %d points (the limit)",
                RECORD_POINTS_MAX);
    size_t m = 16;
    while ((double)m < n)
        m *= 2;
    sample_workspace *sw = NULL;
    *ag = malloc(m * sizeof **ag);
    const int st = !*ag ? RFBI_ENOMEM : sample_workspace_alloc(&c->prob.spectrum, m, c->dt, &sw);
    if (st == RFBI_OK && sample_draw(sw, (uint64_t)c->seed, 0, *ag) != RFBI_OK)
        return cli_fail("timehist: cannot draw the sample");
    sample_workspace_free(sw);
    if (st != RFBI_OK)
        return cli_fail("timehist: cannot draw the sample: %s", rfbi_strerror(st));
    *npts = (size_t)n;
    *dt = c->dt;
    return 0;
}

/* The csv: the peaks first, as comments; then the header and the rows. */
static int write_history(const config *c, const model *mdl, const double *ag, size_t npts,
                         double dt, double t0, size_t substeps, const double *x, const int *stk,
                         const double *F)
{
    const int iso = c->prob.model.base == MODEL_BASE_ISOLATED;
    const size_t N = mdl->N, nq = mdl->nq, blk = iso ? N + 1 : N;
    const size_t ncol = 1 + 3 * blk + (iso ? 2 : 0); /* ag, y, v, a, stuck, F */
    double *row = malloc(ncol * sizeof *row), *peak = calloc(ncol, sizeof *peak),
           *tpeak = calloc(ncol, sizeof *tpeak);
    if (!row || !peak || !tpeak) {
        free(row);
        free(peak);
        free(tpeak);
        return cli_fail("timehist: %s", rfbi_strerror(RFBI_ENOMEM));
    }
    sbuf body, out;
    sbuf_init(&body);
    sbuf_init(&out);
    for (size_t i = 0; i < npts; i++) {
        row[0] = ag[i];
        memcpy(row + 1, x + i * nq, 3 * blk * sizeof *row); /* y, v, a: drifts are not columns */
        if (iso) {
            row[ncol - 2] = stk[i];
            row[ncol - 1] = F[i];
        }
        const double t = t0 + (double)i * dt;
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
    char name[32];
    const char *unit;
    sbuf_printf(&out, "# rfbi timehist: %s, %s base, N = %zu, mu' = %g, %zu steps of %g s "
                      "(%zu substeps)\n",
                c->record, iso ? "isolated" : "fixed", N,
                iso && c->prob.have_mu ? c->prob.mu : 0.0, npts, dt, substeps);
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
    free(row);
    free(peak);
    free(tpeak);
    return rc;
}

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

    /* compute: the ground, then the building with the friction itself in
       place of xi_e; every path below frees what it took */
    double *ag = NULL, dt = 0.0, fmax = 0.0, *x = NULL, *F = NULL;
    int *stk = NULL;
    size_t npts = 0, substeps = 0;
    record *rec = NULL;
    model *mdl = NULL;
    int rc = ground(c, &ag, &npts, &dt, &rec);
    int st = RFBI_OK;
    if (rc == 0 &&
        (st = timehist_model_alloc(&c->prob.model, c->prob.have_mu, c->prob.mu, &mdl, &fmax)) !=
            RFBI_OK)
        rc = cli_fail("timehist: %s", rfbi_strerror(st));
    if (rc == 0 &&
        timehist_model_substeps(mdl, dt, c->substeps, TIMEHIST_OMEGA_H, &substeps) != RFBI_OK) {
        cli_fail("command line: the step %g s needs a million or more RK4 substeps for the "
                 "building's highest frequency", dt);
        rc = CLI_EXIT_INPUT;
    }
    if (rc == 0) {
        x = malloc(npts * mdl->nq * sizeof *x);
        F = malloc(npts * sizeof *F);
        stk = malloc(npts * sizeof *stk);
        if (!x || !F || !stk)
            rc = cli_fail("timehist: %s", rfbi_strerror(RFBI_ENOMEM));
    }
    if (rc == 0 && (st = timehist_model_run(mdl, fmax, ag, npts, dt, c->substeps,
                                            TIMEHIST_OMEGA_H, x, stk, F)) != RFBI_OK)
        rc = cli_fail("timehist: %s", rfbi_strerror(st));

    /* write */
    if (rc == 0)
        rc = write_history(c, mdl, ag, npts, dt, rec ? rec->t0 : 0.0, substeps, x, stk, F);
    model_free(mdl);
    free(x);
    free(F);
    free(stk);
    if (rec)
        record_free(rec);
    else
        free(ag);
    free(c);
    return rc;
}
