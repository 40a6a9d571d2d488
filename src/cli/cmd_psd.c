/*
 * cmd_psd.c — rfbi psd: the input PSD and every response PSD of one
 * configuration over a frequency grid, as a table, csv or json.  Every
 * column header carries its unit: f[Hz], Phi_g[m^2/s^3], S_y1[m^2/Hz], ...
 */
#include "cli/args.h"
#include "cli/commands.h"
#include "core/engine.h"
#include "core/errors.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const cli_command command = {
    "psd",
    "usage: rfbi psd [-c FILE.ini|-] [KEY=VALUE ...] [--format table|csv|json]\n\n"
    "Prints, over fmin..fmax (Hz, 'points' values), the one-sided input PSD\n"
    "Phi_g (m^2/s^3) and every response PSD S_<name> (units^2 per Hz); each\n"
    "column's header names its unit, as f[Hz] and S_y1[m^2/Hz].\n",
    CLI_OPT_CONFIG | CLI_OPT_FORMAT,
    1u << CLI_TABLE | 1u << CLI_CSV | 1u << CLI_JSON,
    CLI_TABLE,
    CLI_KEYS_BUILDING " xi_e mu mu_norm " CLI_KEYS_INPUT " duration method fmin fmax points",
    0,
};

/* The unit of the PSD of an output in unit u, per Hz: m^2/Hz, (m/s)^2/Hz. */
static void psd_unit(const char *u, char *out, size_t size)
{
    snprintf(out, size, strchr(u, '/') ? "(%s)^2/Hz" : "%s^2/Hz", u);
}

int cmd_psd(int argc, char **argv)
{
    /* parse */
    cli_args a;
    cli_parse(&command, argc, argv, &a);
    sweep_axis none[SWEEP_AXES_MAX];
    size_t nax;
    config *c = cli_config(&command, &a, none, &nax);

    /* compute every row first (json writes by column), then write */
    engine *e = NULL;
    engine_result r;
    const size_t nq = model_nq(c->prob.model.n_stories, c->prob.model.base), w = nq + 2;
    double *rows = malloc(c->points * w * sizeof *rows);
    int st = rows ? engine_alloc(&e) : RFBI_ENOMEM;
    if (st == RFBI_OK)
        st = engine_psd_prepare(e, &c->prob, &r);
    for (size_t i = 0; i < c->points && st == RFBI_OK; i++) {
        double *row = rows + i * w;
        row[0] = c->fmin + (c->fmax - c->fmin) * (double)i / (double)(c->points - 1);
        st = engine_psd_row(e, row[0], row + 1);
        for (size_t k = 1; k < w && st == RFBI_OK; k++)
            if (!isfinite(row[k]))
                st = RFBI_EOVERFLOW;
    }
    sbuf sb;
    sbuf_init(&sb);
    char name[32], unit[48];
    const char *u;
    if (st == RFBI_OK && a.format == CLI_JSON) {
        sbuf_puts(&sb, "{\n  \"units\": {\"f\": \"Hz\", \"Phi_g\": \"m^2/s^3\"");
        for (size_t k = 0; k < r.nq; k++) {
            engine_output_name(e, k, name, sizeof name, &u);
            psd_unit(u, unit, sizeof unit);
            sbuf_printf(&sb, ", \"S_%s\": \"%s\"", name, unit);
        }
        sbuf_puts(&sb, "},\n  \"f\": [");
        for (size_t i = 0; i < c->points; i++) {
            sbuf_puts(&sb, i ? ", " : "");
            cli_json_num(&sb, rows[i * w]);
        }
        sbuf_puts(&sb, "],\n  \"psd\": {");
        for (size_t k = 0; k <= r.nq; k++) {
            if (k == 0)
                snprintf(name, sizeof name, "Phi_g");
            else {
                char out[24];
                engine_output_name(e, k - 1, out, sizeof out, NULL);
                snprintf(name, sizeof name, "S_%s", out);
            }
            sbuf_printf(&sb, "%s\n    \"%s\": [", k ? "," : "", name);
            for (size_t i = 0; i < c->points; i++) {
                sbuf_puts(&sb, i ? ", " : "");
                cli_json_num(&sb, rows[i * w + 1 + k]);
            }
            sbuf_puts(&sb, "]");
        }
        sbuf_puts(&sb, "\n  }\n}\n");
    } else if (st == RFBI_OK) {
        const char *sep = a.format == CLI_CSV ? "," : " ";
        sbuf_printf(&sb, "%sf[Hz]%sPhi_g[m^2/s^3]", a.format == CLI_CSV ? "" : "# ", sep);
        for (size_t k = 0; k < r.nq; k++) {
            engine_output_name(e, k, name, sizeof name, &u);
            psd_unit(u, unit, sizeof unit);
            sbuf_printf(&sb, "%sS_%s[%s]", sep, name, unit);
        }
        sbuf_puts(&sb, "\n");
        for (size_t i = 0; i < c->points; i++) {
            sbuf_printf(&sb, "%.10e", rows[i * w]);
            for (size_t k = 0; k <= r.nq; k++) {
                sbuf_puts(&sb, sep);
                cli_num(&sb, rows[i * w + 1 + k]);
            }
            sbuf_puts(&sb, "\n");
        }
    }
    const int rc = st != RFBI_OK ? cli_fail("psd: %s", rfbi_strerror(st)) : cli_emit(&sb);
    sbuf_free(&sb);
    engine_free(e);
    free(rows);
    free(c);
    return rc;
}
