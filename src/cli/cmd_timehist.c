/*
 * cmd_timehist.c — rfbi timehist: the nonlinear stick-slip response of one
 * configuration to a recorded motion or to a sample of its input spectrum,
 * as csv: the peaks first (comments), then a row per record step.
 */
#include "cli/args.h"
#include "cli/commands.h"
#include "core/errors.h"
#include "nonlinear/record.h"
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
    "sticks) and the friction force F; the peaks of each column and the fraction\n"
    "of the rows at which the base slides come first, as comments.\n",
    CLI_OPT_CONFIG | CLI_OPT_FORMAT,
    1u << CLI_CSV,
    CLI_CSV,
    CLI_KEYS_BUILDING " mu " CLI_KEYS_INPUT " record records column units seed duration dt "
    "substeps",
    0,
};

/* What the rows of the csv need as they come from the integration. */
typedef struct {
    FILE *body;               /* the rows, kept in a temporary file */
    const double *ag;
    size_t blk, ncol;
    int iso;
    double t0, dt;
    double *row, *peak, *tpeak; /* [ncol] */
    size_t sliding;           /* rows at which the base slides */
} rows_ctx;

/* One row of the csv, and the running peaks of every column. */
static int write_row(void *ctx, size_t i, const double *x, int stuck, double F)
{
    rows_ctx *c = ctx;
    c->row[0] = c->ag[i];
    memcpy(c->row + 1, x, 3 * c->blk * sizeof *c->row); /* y, v, a: drifts are not columns */
    if (c->iso) {
        c->row[c->ncol - 2] = stuck;
        c->row[c->ncol - 1] = F;
        c->sliding += !stuck;
    }
    const double t = c->t0 + (double)i * c->dt;
    fprintf(c->body, "%.6f", t);
    for (size_t k = 0; k < c->ncol; k++) {
        fprintf(c->body, ",%.10e", c->row[k]);
        if (fabs(c->row[k]) > c->peak[k]) {
            c->peak[k] = fabs(c->row[k]);
            c->tpeak[k] = t;
        }
    }
    fputc('\n', c->body);
    return ferror(c->body) ? RFBI_EIO : RFBI_OK;
}

/* The csv's head: the peaks, as comments, then the column names. */
static void write_head(const config *c, const model *mdl, size_t npts, double dt,
                       size_t substeps, const rows_ctx *r, sbuf *out)
{
    const int iso = r->iso;
    const size_t N = mdl->N, blk = r->blk;
    char name[32];
    const char *unit;
    sbuf_printf(out, "# rfbi timehist: %s, %s base, N = %zu, mu' = %g, %zu steps of %g s "
                     "(%zu substeps)\n",
                c->record, iso ? "isolated" : "fixed", N,
                iso && c->prob.have_mu ? c->prob.mu : 0.0, npts, dt, substeps);
    if (iso)
        sbuf_printf(out, "# slip fraction = %.4f (of the %zu rows, the base slides at %zu)\n",
                    (double)r->sliding / (double)npts, npts, r->sliding);
    sbuf_printf(out, "# peak |ag| = %.6e m/s^2 at t = %.4f s\n", r->peak[0], r->tpeak[0]);
    for (size_t k = 0; k < 3 * blk; k++) {
        model_output_label(N, c->prob.model.base, k, name, sizeof name, &unit);
        sbuf_printf(out, "# peak |%s| = %.6e %s at t = %.4f s\n", name, r->peak[1 + k], unit,
                    r->tpeak[1 + k]);
    }
    sbuf_puts(out, "t,ag");
    for (size_t k = 0; k < 3 * blk; k++) {
        model_output_label(N, c->prob.model.base, k, name, sizeof name, NULL);
        sbuf_printf(out, ",%s", name);
    }
    if (iso)
        sbuf_puts(out, ",stuck,F");
    sbuf_puts(out, "\n");
}

/* The rows of the temporary file after the head, on stdout. */
static int copy_rows(FILE *body)
{
    char buf[1 << 16];
    size_t n;
    rewind(body);
    while ((n = fread(buf, 1, sizeof buf, body)) > 0)
        if (fwrite(buf, 1, n, stdout) != n)
            return cli_fail("cannot write the output");
    if (ferror(body) || fflush(stdout) != 0)
        return cli_fail("cannot write the output");
    return 0;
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
    char err[2 * CONFIG_ERR_MAX];
    record *rec = NULL;
    int st = config_ground(c, &rec, err, sizeof err);
    if (st == RFBI_EINVAL)
        cli_die("%s", err);
    int rc = st == RFBI_OK ? 0 : cli_fail("timehist: %s", err);
    const double *ag = rec ? rec->acc : NULL, dt = rec ? rec->dt : 0.0;
    const size_t npts = rec ? rec->n : 0;
    double fmax = 0.0;
    size_t substeps = 0;
    model *mdl = NULL;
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
    /* the rows go to a temporary file as they are computed (the memory is
       the record's, whatever its length) and to stdout only when all are */
    rows_ctx r = {NULL, ag, 0, 0, c->prob.model.base == MODEL_BASE_ISOLATED, rec ? rec->t0 : 0.0,
                  dt, NULL, NULL, NULL, 0};
    if (rc == 0) {
        r.blk = r.iso ? mdl->N + 1 : mdl->N;
        r.ncol = 1 + 3 * r.blk + (r.iso ? 2 : 0); /* ag, y, v, a, stuck, F */
        r.row = malloc(r.ncol * sizeof *r.row);
        r.peak = calloc(r.ncol, sizeof *r.peak);
        r.tpeak = calloc(r.ncol, sizeof *r.tpeak);
        r.body = tmpfile();
        if (!r.row || !r.peak || !r.tpeak || !r.body)
            rc = cli_fail("timehist: %s", r.body ? rfbi_strerror(RFBI_ENOMEM)
                                                 : "cannot open a temporary file");
    }
    if (rc == 0 && (st = timehist_model_stream(mdl, fmax, ag, npts, dt, c->substeps,
                                               TIMEHIST_OMEGA_H, write_row, &r)) != RFBI_OK)
        rc = cli_fail("timehist: %s", st == RFBI_EIO ? "cannot write a temporary file"
                                                     : rfbi_strerror(st));

    /* write */
    if (rc == 0) {
        sbuf head;
        sbuf_init(&head);
        write_head(c, mdl, npts, dt, substeps, &r, &head);
        rc = cli_emit(&head);
        sbuf_free(&head);
    }
    if (rc == 0)
        rc = copy_rows(r.body);
    if (r.body)
        fclose(r.body);
    free(r.row);
    free(r.peak);
    free(r.tpeak);
    model_free(mdl);
    record_free(rec);
    free(c);
    return rc;
}
