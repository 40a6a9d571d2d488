/*
 * cmd_montecarlo.c — rfbi montecarlo: the ensemble sigma of the nonlinear
 * stick-slip model under samples of the input spectrum, beside the
 * equivalent linearization of the same configuration.
 */
#include "cli/args.h"
#include "cli/commands.h"
#include "core/errors.h"
#include "nonlinear/montecarlo.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

static const cli_command command = {
    "montecarlo",
    "usage: rfbi montecarlo [-c FILE.ini|-] [KEY=VALUE ...] [samples=200] [duration=20]\n"
    "       [seed=1] [transient=auto] [threads=0] [--format table|csv|json]\n\n"
    "Runs 'samples' stationary ground motions drawn from the input PSD through the\n"
    "nonlinear stick-slip model (friction mu' M_t g on the base; mu is required for\n"
    "the isolated base) and prints, for every output of 'rfbi sigma', the ensemble\n"
    "sigma with its 95% confidence interval, the equivalent-linearization sigma for\n"
    "the same mu and the relative difference sigma_mc / sigma_el - 1; the table and\n"
    "json add the mean peak over the window with its interval, the peak predicted\n"
    "as Davenport's peak factor times sigma_el, and sigma_el of the sampled\n"
    "spectrum (the discrete frequencies the samples carry).  Each sample is\n"
    "integrated from rest, one exact step per sample step (integrator=rk4: the\n"
    "check), the peaks those of the continuous motion; the transient is discarded\n"
    "and 'duration' seconds are averaged.  Runs on threads= threads (0: one per\n"
    "processor); a progress bar on stderr when it is a terminal.  The numbers do\n"
    "not depend on the number of threads.\n",
    CLI_OPT_CONFIG | CLI_OPT_FORMAT,
    1u << CLI_TABLE | 1u << CLI_CSV | 1u << CLI_JSON,
    CLI_TABLE,
    CLI_KEYS_BUILDING " mu " CLI_KEYS_INPUT " method samples seed duration transient dt "
    "substeps integrator threads",
    0,
};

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
    const double el = cli_seconds() - pb->t0;
    const double eta = done ? el * (double)(total - done) / (double)done : 0.0;
    fprintf(stderr, "\rrfbi: montecarlo [%s] %zu/%zu samples, %.0f s left ", bar, done, total,
            eta);
    if (done == total)
        fputc('\n', stderr);
    fflush(stderr);
}

/* rfbi montecarlo: the ensemble sigma of the nonlinear model beside the
   equivalent linearization of the same configuration. */
int cmd_montecarlo(int argc, char **argv)
{
    /* parse */
    cli_args a;
    cli_parse(&command, argc, argv, &a);
    sweep_axis none[SWEEP_AXES_MAX];
    size_t nax;
    config *c = cli_config(&command, &a, none, &nax);
    const cli_format fmt = a.format;
    const int iso = c->prob.model.base == MODEL_BASE_ISOLATED;
    if (iso && !c->prob.have_mu)
        cli_die("command line: rfbi montecarlo on the isolated base needs mu= (the friction "
                  "itself; xi_e is what linearization makes of it)");
    engine *e = NULL;
    if (engine_alloc(&e) != RFBI_OK) {
        free(c);
        return cli_fail("%s", rfbi_strerror(RFBI_ENOMEM));
    }
    progress_bar pb = {isatty(fileno(stderr)), cli_seconds(), (size_t)-1};
    montecarlo_result res;
    montecarlo_opts mo;
    config_montecarlo_opts(c, &mo);

    /* compute */
    int st = montecarlo_problem_run(e, &c->prob, &mo, progress_draw, &pb, &res);
    if (st == RFBI_EINVAL)
        cli_die("command line: duration, transient and dt give more than 2^26 points a "
                  "sample, or a window of fewer than 2 points");
    if (st != RFBI_OK) {
        if (res.bad != SIZE_MAX)
            cli_fail("montecarlo: sample %zu: %s", res.bad, rfbi_strerror(st));
        else
            cli_fail("montecarlo: %s%s", rfbi_strerror(st),
                     st == RFBI_EUNSTABLE ? " (the structure without friction has an undamped "
                                            "mode: give xi_b > 0 and damping ratios > 0)"
                                          : "");
        montecarlo_result_free(&res);
        engine_free(e);
        free(c);
        return CLI_EXIT_NUMERIC;
    }
    const montecarlo_opts *o = &res.opts;
    const montecarlo_plan *plan = &res.plan;
    const engine_result *r = &res.el;
    const size_t nq = res.nq, N = c->prob.model.n_stories;
    const double T = plan->window;

    sbuf out;
    sbuf_init(&out);
    char name[32];
    const char *unit;
    if (fmt == CLI_CSV)
        sbuf_puts(&out, "quantity,sigma_mc,ci_low,ci_high,sigma_el,rel_diff\n");
    else if (fmt == CLI_JSON) {
        sbuf_printf(&out, "{\"base\": \"%s\", \"N\": %zu, \"mu\": ", iso ? "isolated" : "fixed",
                    N);
        cli_json_num(&out, iso ? c->prob.mu : 0.0);
        sbuf_printf(&out, ", \"samples\": %zu, \"seed\": %zu", o->samples, c->seed);
        const char *keys[] = {"duration", "transient", "dt", "h", "period", "confidence", "xi_e"};
        const double v[] = {T, plan->transient, o->dt, plan->h, plan->period, o->confidence,
                            r->have_mu ? r->xi_e : c->prob.model.xi_e};
        for (size_t j = 0; j < sizeof v / sizeof v[0]; j++) {
            sbuf_printf(&out, ", \"%s\": ", keys[j]);
            cli_json_num(&out, v[j]);
        }
        sbuf_printf(&out, ", \"locked\": %s, \"quantities\": [\n", r->locked ? "true" : "false");
    } else {
        sbuf_printf(&out,
                    "# rfbi montecarlo: %s base, N = %zu, mu' = %g, input %s; %zu samples "
                    "(seed %zu) of %g s after a %g s transient; dt = %g s, h = %g s, "
                    "sample period %g s\n",
                    iso ? "isolated" : "fixed", N, iso ? c->prob.mu : 0.0, c->input, o->samples,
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
            cli_die("command line: duration=%g s is too short for a peak factor (nu T < 2)", T);
        model_output_label(N, c->prob.model.base, k, name, sizeof name, &unit);
        const double sel = res.el_sigma[k], l0 = res.lambda[3 * k];
        const double rel = sel > 0.0 ? s.sigma / sel - 1.0 : (s.sigma > 0.0 ? INFINITY : 0.0);
        if (fmt == CLI_CSV) {
            sbuf_printf(&out, "%s", name);
            const double v[5] = {s.sigma, s.sigma_lo, s.sigma_hi, sel, rel};
            for (size_t j = 0; j < 5; j++) {
                sbuf_puts(&out, ",");
                cli_num(&out, v[j]);
            }
            sbuf_puts(&out, "\n");
        } else if (fmt == CLI_JSON) {
            sbuf_printf(&out, "  {\"quantity\": \"%s\", \"unit\": \"%s\"", name, unit);
            const char *keys[] = {"sigma_mc", "ci_low",  "ci_high",     "sigma_el",
                                  "rel_diff", "sigma_el_sampled", "peak_mc", "peak_ci_low",
                                  "peak_ci_high", "peak_el", "peak_el_dk"};
            const double v[] = {s.sigma, s.sigma_lo, s.sigma_hi, sel,       rel, sqrt(l0),
                                s.peak,  s.peak_lo,  s.peak_hi,  pel, peld};
            for (size_t j = 0; j < sizeof v / sizeof v[0]; j++) {
                sbuf_printf(&out, ", \"%s\": ", keys[j]);
                cli_json_num(&out, v[j]);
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
    if (fmt == CLI_JSON)
        sbuf_puts(&out, "]}\n");
    fprintf(stderr,
            "rfbi: montecarlo: %zu samples in %.2f s on %zu threads (%.3g steps/s); "
            "equivalent linearization %.3g s\n",
            o->samples, res.seconds_mc, o->threads, res.steps / res.seconds_mc, res.seconds_el);
    const int rc = cli_emit(&out);
    sbuf_free(&out);
    engine_free(e);
    montecarlo_result_free(&res);
    free(c);
    return rc;
}

