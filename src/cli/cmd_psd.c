/*
 * cmd_psd.c — rfbi psd: the input PSD and every response PSD of one
 * configuration over a frequency grid, as a table or csv.
 */
#include "cli/args.h"
#include "cli/commands.h"
#include "core/engine.h"
#include "core/errors.h"

#include <stdlib.h>

static const cli_command command = {
    "psd",
    "usage: rfbi psd [-c FILE.ini|-] [KEY=VALUE ...] [--format table|csv]\n\n"
    "Prints, over fmin..fmax (Hz, 'points' values), the one-sided input PSD\n"
    "Phi_g (m^2/s^3) and every response PSD S_<name> (units^2 per Hz).\n",
    CLI_OPT_CONFIG | CLI_OPT_FORMAT,
    1u << CLI_TABLE | 1u << CLI_CSV,
    CLI_TABLE,
    CLI_KEYS_BUILDING " xi_e mu mu_norm " CLI_KEYS_INPUT " duration method fmin fmax points",
    0,
};

int cmd_psd(int argc, char **argv)
{
    /* parse */
    cli_args a;
    cli_parse(&command, argc, argv, &a);
    sweep_axis none[SWEEP_AXES_MAX];
    size_t nax;
    config *c = cli_config(&command, &a, none, &nax);

    /* compute and write, a row per frequency */
    engine *e = NULL;
    engine_result r;
    const size_t nq = model_nq(c->prob.model.n_stories, c->prob.model.base);
    double *row = malloc((nq + 1) * sizeof *row);
    int st = row ? engine_alloc(&e) : RFBI_ENOMEM;
    if (st == RFBI_OK)
        st = engine_psd_prepare(e, &c->prob, &r);
    sbuf sb;
    sbuf_init(&sb);
    const char *sep = a.format == CLI_CSV ? "," : " ";
    if (st == RFBI_OK) {
        sbuf_printf(&sb, "%sf_Hz%sPhi_g", a.format == CLI_CSV ? "" : "# ", sep);
        char name[32];
        for (size_t k = 0; k < r.nq; k++) {
            engine_output_name(e, k, name, sizeof name, NULL);
            sbuf_printf(&sb, "%sS_%s", sep, name);
        }
        sbuf_puts(&sb, "\n");
    }
    for (size_t i = 0; i < c->points && st == RFBI_OK; i++) {
        const double f = c->fmin + (c->fmax - c->fmin) * (double)i / (double)(c->points - 1);
        if ((st = engine_psd_row(e, f, row)) != RFBI_OK)
            break;
        sbuf_printf(&sb, "%.10e", f);
        for (size_t k = 0; k <= r.nq; k++) {
            sbuf_puts(&sb, sep);
            cli_num(&sb, row[k]);
        }
        sbuf_puts(&sb, "\n");
    }
    const int rc = st != RFBI_OK ? cli_fail("psd: %s", rfbi_strerror(st)) : cli_emit(&sb);
    sbuf_free(&sb);
    engine_free(e);
    free(row);
    free(c);
    return rc;
}
