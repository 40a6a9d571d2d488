/*
 * bench.c — the speed benchmarks of BENCHMARKS.md (`make bench`).
 *
 * Each figure is the median of repeated runs on one core (the sweep through
 * the rfbi program uses every core, as the program does).  Prints a
 * Markdown report on stdout: machine, date, and per target the measured
 * time against the target.
 */
#include "input/config.h"
#include "core/covariance.h"
#include "core/engine.h"
#include "core/model.h"
#include "nonlinear/montecarlo.h"
#include "core/errors.h"
#include "core/spectrum.h"
#include "core/sbuf.h"
#include "../tests/testengine.h"

#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
    qsort(v, n, sizeof *v, cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static engine *E;

/* The figures the report's verdict on "quickly" reads (bench/claim.ini,
   committed): written at the end of a run that measured them all. */
static struct {
    char machine[256], date[32];
    double one_config_us;           /* N = 5, one configuration, Lyapunov */
    double el_ms;                   /* EL, xi_e solved from mu' */
    double mc5_s, mc1_s;            /* the Monte Carlo to 5 % and to 1 % */
    size_t mc5_samples, mc1_samples;
    int have_mc;
} claim;

static void cfg_for(config *c, size_t N, int fixed, double Ts, double xi_b, double xi_e,
                    const char *method)
{
    char buf[64], err[CONFIG_ERR_MAX];
    config_default(c);
    snprintf(buf, sizeof buf, "%zu", N);
    config_set(c, "N", buf, "bench", err, sizeof err);
    snprintf(buf, sizeof buf, "%.17g", Ts);
    config_set(c, "Ts", buf, "bench", err, sizeof err);
    snprintf(buf, sizeof buf, "%.17g", xi_b);
    config_set(c, "xi_b", buf, "bench", err, sizeof err);
    snprintf(buf, sizeof buf, "%.17g", xi_e);
    config_set(c, "xi_e", buf, "bench", err, sizeof err);
    config_set(c, "base", fixed ? "fixed" : "isolated", "bench", err, sizeof err);
    config_set(c, "method", method, "bench", err, sizeof err);
    if (config_finish(c, err, sizeof err) != RFBI_OK) {
        fprintf(stderr, "bench: %s\n", err);
        exit(1);
    }
}

/* Median seconds per engine_sigma of c over reps runs (after a warm-up). */
static double time_config(const config *c, size_t reps, full_result *r)
{
    double *t = malloc(reps * sizeof *t);
    const int st = full_sigma(E, c, r);
    if (st != RFBI_OK && st != RFBI_EILLCOND) {
        fprintf(stderr, "bench: engine_sigma failed\n");
        exit(1);
    }
    if (st == RFBI_EILLCOND) /* its refusal is timed: what the check costs there */
        fprintf(stderr, "bench: N = %zu: ill-conditioned (refused), timed as such\n",
                c->prob.model.n_stories);
    for (size_t i = 0; i < reps; i++) {
        double t0 = now();
        full_sigma(E, c, r);
        t[i] = now() - t0;
    }
    double m = median(t, reps);
    free(t);
    return m;
}

/* Every point of every curve of Figs. 5 and 6 (MODEL.md): Fig. 5, Ts = 0.1..2.0
   step 0.05, five isolated curves and the fixed base; Fig. 6, xi_b =
   0.02..0.40 step 0.01, five Ts curves. */
static size_t figs56(config *c)
{
    full_result r;
    size_t n = 0;
    for (size_t i = 0; i <= 38; i++) {
        const double Ts = 0.1 + 0.05 * (double)i;
        cfg_for(c, 5, 1, Ts, 0.1, 0.1, "lyapunov");
        full_sigma(E, c, &r);
        n++;
        for (size_t x = 1; x <= 5; x++) {
            cfg_for(c, 5, 0, Ts, 0.05 * (double)x, 0.05 * (double)x, "lyapunov");
            full_sigma(E, c, &r);
            n++;
        }
    }
    const double ts[5] = {0.1, 0.5, 1.0, 1.5, 2.0};
    for (size_t i = 0; i < 5; i++)
        for (size_t j = 0; j <= 38; j++) {
            cfg_for(c, 5, 0, ts[i], 0.02 + 0.01 * (double)j, 0.05, "lyapunov");
            full_sigma(E, c, &r);
            n++;
        }
    return n;
}

/* The rfbi program the whole-process lines time: RFBI_BENCH_RFBI, or the
   default build's (make bench-openblas names build/openblas/rfbi). */
static char *rfbi_program(void)
{
    char *p = getenv("RFBI_BENCH_RFBI");
    return p && *p ? p : "build/rfbi";
}

/* Seconds to run argv (stdout to /dev/null) and wait for it.  posix_spawn,
   not fork: glibc's spawns without copying this process's page tables, which
   for a benchmark holding N = 500 workspaces cost more than rfbi's start. */
static double run_cli(char *const argv[])
{
    fflush(stdout);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    double t0 = now();
    pid_t pid;
    int ws = 0;
    const int err = posix_spawn(&pid, argv[0], &fa, NULL, argv, environ);
    if (err == 0)
        waitpid(pid, &ws, 0);
    double t = now() - t0;
    posix_spawn_file_actions_destroy(&fa);
    if (err != 0 || !WIFEXITED(ws) || WEXITSTATUS(ws) != 0) {
        fprintf(stderr, "bench: %s failed\n", argv[0]);
        exit(1);
    }
    return t;
}

/* Samples for a 95 % interval of sigma within +-target of sigma for every
   output: half-width of sigma ~ t cv / (2 sqrt n), cv of the per-sample
   mean squares from the pilot. */
static size_t samples_for(const montecarlo_result *pilot, double target, double *worst_cv)
{
    double cv = 0.0;
    for (size_t k = 0; k < pilot->nq; k++) {
        montecarlo_stat s;
        double pe;
        if (pilot->el_sigma[k] > 0.0 && montecarlo_result_stat(pilot, k, 0, &s, &pe) == RFBI_OK)
            cv = fmax(cv, s.cv);
    }
    *worst_cv = cv;
    const double n = ceil(pow(1.96 * cv / (2.0 * target), 2.0));
    return n < MONTECARLO_SAMPLES_MIN ? MONTECARLO_SAMPLES_MIN : (size_t)n;
}

/* the widest relative half-width of the sigma interval over the outputs */
static double widest(const montecarlo_result *r)
{
    double w = 0.0;
    for (size_t k = 0; k < r->nq; k++) {
        montecarlo_stat s;
        double pe;
        if (r->el_sigma[k] > 0.0 && montecarlo_result_stat(r, k, 0, &s, &pe) == RFBI_OK)
            w = fmax(w, 0.5 * (s.sigma_hi - s.sigma_lo) / s.sigma);
    }
    return w;
}

/* rfbi montecarlo's run of c on the bench's engine */
static int mc_run(const config *c, montecarlo_result *out)
{
    montecarlo_opts o;
    config_montecarlo_opts(c, &o);
    return montecarlo_problem_run(E, &c->prob, &o, NULL, NULL, out);
}

/* Median seconds per engine_sigma over reps runs alternating c1 and c2
   (after a warm-up of each): when they differ in a structural parameter,
   nothing the modal route keeps between configurations is reused. */
static double time_pair(const config *c1, const config *c2, size_t reps, full_result *r)
{
    double *t = malloc(reps * sizeof *t);
    const int s1 = full_sigma(E, c1, r), s2 = full_sigma(E, c2, r);
    if ((s1 != RFBI_OK && s1 != RFBI_EILLCOND) || (s2 != RFBI_OK && s2 != RFBI_EILLCOND)) {
        fprintf(stderr, "bench: engine_sigma failed\n");
        exit(1);
    }
    if (s1 == RFBI_EILLCOND || s2 == RFBI_EILLCOND)
        fprintf(stderr, "bench: N = %zu: ill-conditioned (refused), timed as such\n",
                c1->prob.model.n_stories);
    for (size_t i = 0; i < reps; i++) {
        double t0 = now();
        full_sigma(E, i % 2 ? c2 : c1, r);
        t[i] = now() - t0;
    }
    double m = median(t, reps);
    free(t);
    return m;
}

static void cfg_set(config *c, const char *k, const char *v)
{
    char err[CONFIG_ERR_MAX];
    if (config_set(c, k, v, "bench", err, sizeof err) != RFBI_OK ||
        config_finish(c, err, sizeof err) != RFBI_OK) {
        fprintf(stderr, "bench: %s\n", err);
        exit(1);
    }
}

/* Issue #14's measures: every configuration new to the engine (two that
   differ in Ts alternated), or new only in the isolator (xi_b alternated). */
static void bench_linear(void)
{
    config *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    full_result *r = malloc(sizeof *r);
    printf("\nThe linear engine (issue #14): median of alternated configurations, one core\n\n"
           "| measure | target | measured |\n|---|---|---|\n");
    cfg_for(a, 5, 0, 0.5, 0.1, 0.1, "lyapunov");
    cfg_for(b, 5, 0, 0.5000001, 0.1, 0.1, "lyapunov");
    printf("| N = 5, one configuration, every sigma, nothing kept (Ts alternated) | <= 10 us | "
           "%.1f us |\n",
           time_pair(a, b, 40001, r) * 1e6);
    cfg_for(b, 5, 0, 0.5, 0.1000001, 0.1, "lyapunov");
    printf("| N = 5, the isolator alone changed (xi_b alternated: the mode blocks kept) | - | "
           "%.1f us |\n",
           time_pair(a, b, 40001, r) * 1e6);
    config_default(a);
    cfg_set(a, "mu", "0.05");
    config_default(b);
    cfg_set(b, "Ts", "0.5000001");
    cfg_set(b, "mu", "0.05");
    const double tmu = time_pair(a, b, 2001, r);
    printf("| N = 5, mu' = 0.05 given, xi_e solved (Ts alternated; %u sigma evaluations) | <= "
           "60 us | %.1f us |\n",
           r->iterations, tmu * 1e6);
    cfg_for(a, 100, 0, 0.5, 0.1, 0.1, "lyapunov");
    cfg_for(b, 100, 0, 0.5000001, 0.1, 0.1, "lyapunov");
    printf("| N = 100, one configuration (Ts alternated) | <= 5 ms | %.2f ms |\n",
           time_pair(a, b, 21, r) * 1e3);
    cfg_for(a, 500, 0, 0.5, 0.1, 0.1, "lyapunov");
    cfg_for(b, 500, 0, 0.5000001, 0.1, 0.1, "lyapunov");
    const double t500 = time_pair(a, b, 3, r);
    printf("| N = 500, modal damping, one configuration | <= 0.5 s | %.3g s |\n", t500);
    cfg_set(a, "damping", "story");
    printf("| N = 500, story damping, one configuration | <= 5 s | %.3g s |\n",
           time_config(a, 1, r));
    /* whole processes, alternated, median of 21: the sweep, one
       configuration, and the floor (fork, exec and wait of a program that
       does nothing) */
    char *sweep[] = {rfbi_program(), "sigma", "Ts=0.01:2.009:0.001", "--format", "csv", NULL};
    char *one[] = {rfbi_program(), "sigma", "--format", "csv", NULL};
    char *none[] = {"/bin/true", NULL};
    double tw[3][21];
    for (int k = 0; k < 21; k++) {
        tw[0][k] = run_cli(sweep);
        tw[1][k] = run_cli(one);
        tw[2][k] = run_cli(none);
    }
    printf("| `rfbi sigma Ts=0.01:2.009:0.001 --format csv` (2000 points), whole process, both "
           "cores | <= 25 ms | %.1f ms |\n",
           median(tw[0], 21) * 1e3);
    printf("| `rfbi sigma --format csv` (one configuration), whole process | - | %.2f ms |\n",
           median(tw[1], 21) * 1e3);
    printf("| `/bin/true`, whole process (the machine's floor for any program) | - | %.2f ms |\n",
           median(tw[2], 21) * 1e3);
    /* growth of the modal route from N = 50 to 500 */
    const size_t Ng[] = {50, 100, 200, 500};
    double tg[4];
    printf("\n| N | modal route, one configuration (Ts alternated) |\n|---|---|\n");
    for (size_t i = 0; i < 4; i++) {
        cfg_for(a, Ng[i], 0, 0.5, 0.1, 0.1, "lyapunov");
        cfg_for(b, Ng[i], 0, 0.5000001, 0.1, 0.1, "lyapunov");
        tg[i] = i == 3 ? t500 : time_pair(a, b, Ng[i] >= 200 ? 5 : 21, r);
        printf("| %zu | %.3g ms |\n", Ng[i], tg[i] * 1e3);
    }
    printf("\nFitted exponent p in time ~ N^p: %.2f (N = 50..200), %.2f (N = 200..500).\n",
           log(tg[2] / tg[0]) / log(200.0 / 50.0), log(tg[3] / tg[2]) / log(500.0 / 200.0));
    free(a);
    free(b);
    free(r);
}

static void bench_montecarlo(config *c)
{
    /* the default configuration with mu' = 0.05 */
    config_default(c);
    char err[CONFIG_ERR_MAX];
    config_set(c, "mu", "0.05", "bench", err, sizeof err);
    config_set(c, "samples", "100", "bench", err, sizeof err);
    config_finish(c, err, sizeof err);
    montecarlo_result pilot, r5, r1, s1;
    if (mc_run(c, &pilot) != RFBI_OK)
        return;
    double cv;
    const size_t n5 = samples_for(&pilot, 0.05, &cv), n1 = samples_for(&pilot, 0.01, &cv);
    char v[32];
    snprintf(v, sizeof v, "%zu", n5);
    config_set(c, "samples", v, "bench", err, sizeof err);
    mc_run(c, &r5);
    snprintf(v, sizeof v, "%zu", n1);
    config_set(c, "samples", v, "bench", err, sizeof err);
    mc_run(c, &r1);
    /* the 958 samples of the 1 % ensemble before the exact stepper (issue
       13: same configuration, same count), exact and RK4, both cores */
    montecarlo_result f_ex, f_rk;
    config_set(c, "samples", "958", "bench", err, sizeof err);
    mc_run(c, &f_ex);
    config_set(c, "integrator", "rk4", "bench", err, sizeof err);
    mc_run(c, &f_rk);
    config_set(c, "integrator", "exact", "bench", err, sizeof err);
    config_set(c, "samples", v, "bench", err, sizeof err);
    config_set(c, "threads", "1", "bench", err, sizeof err);
    mc_run(c, &s1);
    /* the EL time: the median of many (one run is a millisecond) */
    double te[101];
    full_result er;
    for (int k = 0; k < 101; k++) {
        const double t0 = now();
        full_sigma(E, c, &er);
        te[k] = now() - t0;
    }
    const double tel = median(te, 101);
    const montecarlo_plan *pl = &r1.plan;
    printf("\nThe paper's claim in numbers: equivalent linearization against Monte Carlo for the\n"
           "sigma of every output (isolated, N = 5, set A, Ts = 0.5 s, Tb = 2 s, mu' = 0.05,\n"
           "M 7.3; samples of %g s after a %g s transient, h = %g s; one run of each):\n\n",
           pl->window, pl->transient, pl->h);
    printf("| measure | value |\n|---|---|\n");
    printf("| EL, every sigma (xi_e solved from mu', one core) | %.3g ms |\n", tel * 1e3);
    printf("| Monte Carlo, 95 %% interval within 5 %% of sigma for every output: %zu samples "
           "(pilot cv %.3f), both cores | %.3g s (widest interval %.1f %%) |\n",
           n5, cv, r5.seconds_mc, 100.0 * widest(&r5));
    printf("| Monte Carlo, within 1 %%: %zu samples, both cores | %.3g s (widest %.2f %%) |\n", n1,
           r1.seconds_mc, 100.0 * widest(&r1));
    printf("| ratio MC / EL, 5 %% | %.0f |\n| ratio MC / EL, 1 %% | %.0f |\n",
           r5.seconds_mc / tel, r1.seconds_mc / tel);
    claim.el_ms = tel * 1e3;
    claim.mc5_s = r5.seconds_mc;
    claim.mc1_s = r1.seconds_mc;
    claim.mc5_samples = n5;
    claim.mc1_samples = n1;
    claim.have_mc = 1;
    const double pts = (double)(pl->n_transient + pl->n_window - 1);
    printf("| record steps per second (exact stepper, N = 5), both cores | %.3g |\n",
           (double)r1.opts.samples * pts / r1.seconds_mc);
    printf("| Monte Carlo, 958 samples (the 1 %% count before the exact stepper), exact, both "
           "cores | %.3g s (%.3g record steps/s) |\n",
           f_ex.seconds_mc, 958.0 * pts / f_ex.seconds_mc);
    printf("| the same 958 samples with integrator=rk4 (%zu substeps), both cores | %.3g s "
           "(%.3g record steps/s; exact is %.1f times faster) |\n",
           f_rk.plan.substeps, f_rk.seconds_mc, 958.0 * pts / f_rk.seconds_mc,
           f_rk.seconds_mc / f_ex.seconds_mc);
    printf("| ratio MC / EL, 958 samples, exact | %.0f |\n", f_ex.seconds_mc / tel);
    printf("| the 1 %% ensemble on one core | %.3g s |\n| speed-up from both cores | %.2f |\n",
           s1.seconds_mc, s1.seconds_mc / r1.seconds_mc);
    montecarlo_result_free(&pilot);
    montecarlo_result_free(&r5);
    montecarlo_result_free(&r1);
    montecarlo_result_free(&s1);
    montecarlo_result_free(&f_ex);
    montecarlo_result_free(&f_rk);
}

int main(void)
{
    if (engine_alloc(&E) != RFBI_OK)
        return 1;
    config *c = malloc(sizeof *c);
    full_result *r = malloc(sizeof *r), *rq = malloc(sizeof *rq);
    char cpu[256] = "unknown";
    FILE *fp = fopen("/proc/cpuinfo", "r");
    if (fp) {
        char line[512];
        while (fgets(line, sizeof line, fp))
            if (strncmp(line, "model name", 10) == 0) {
                char *p = strchr(line, ':');
                if (p) {
                    snprintf(cpu, sizeof cpu, "%s", p + 2);
                    cpu[strcspn(cpu, "\n")] = '\0';
                }
                break;
            }
        fclose(fp);
    }
    time_t tt = time(NULL);
    char date[32];
    strftime(date, sizeof date, "%Y-%m-%d", gmtime(&tt));
    printf("Machine: %s, %ld cores; date %s.\n\n", cpu, sysconf(_SC_NPROCESSORS_ONLN), date);

    printf("| measure | target | measured |\n|---|---|---|\n");
    cfg_for(c, 5, 0, 0.5, 0.1, 0.1, "lyapunov");
    double t5 = time_config(c, 20001, r);
    printf("| N = 5, one configuration, every sigma, Lyapunov (one core) | <= 50 us | %.1f us |\n",
           t5 * 1e6);
    snprintf(claim.machine, sizeof claim.machine, "%s, %ld cores", cpu,
             sysconf(_SC_NPROCESSORS_ONLN));
    snprintf(claim.date, sizeof claim.date, "%s", date);
    claim.one_config_us = t5 * 1e6;
    double ts[5];
    size_t npts = 0;
    for (int k = 0; k < 5; k++) {
        double t0 = now();
        npts = figs56(c);
        ts[k] = now() - t0;
    }
    printf("| Figs. 5 and 6, every point of every curve (%zu configurations, one core) | <= 50 ms | "
           "%.1f ms |\n",
           npts, median(ts, 5) * 1e3);
    char *argv[] = {rfbi_program(), "sigma", "Ts=0.01:2.009:0.001", "--format", "csv", NULL};
    double tc[7];
    for (int k = 0; k < 7; k++)
        tc[k] = run_cli(argv);
    printf("| `rfbi sigma Ts=0.01:2.009:0.001 --format csv` (2000 points, whole process, all "
           "cores) | <= 0.1 s | %.3f s |\n",
           median(tc, 7));
    cfg_for(c, 100, 0, 0.5, 0.1, 0.1, "lyapunov");
    double t100 = time_config(c, 21, r);
    printf("| N = 100, one configuration, Lyapunov (one core) | <= 20 ms | %.1f ms |\n\n",
           t100 * 1e3);

    printf("Quadrature against Lyapunov (isolated, set A, Ts = 0.1 N s, xi_b = xi_e = 0.10, "
           "M 7.3):\n\n| N | Lyapunov | quadrature | ratio | largest sigma difference |\n"
           "|---|---|---|---|---|\n");
    const size_t Nq[] = {1, 5, 10, 30, 100};
    for (size_t i = 0; i < sizeof Nq / sizeof Nq[0]; i++) {
        const size_t N = Nq[i];
        cfg_for(c, N, 0, 0.1 * (double)N, 0.1, 0.1, "lyapunov");
        double tl = time_config(c, N >= 30 ? 21 : 2001, r);
        cfg_for(c, N, 0, 0.1 * (double)N, 0.1, 0.1, "quadrature");
        double tq = time_config(c, N >= 30 ? 5 : 101, rq);
        double worst = 0.0;
        for (size_t k = 0; k < r->nq; k++)
            worst = fmax(worst, fabs(r->sigma[k] - rq->sigma[k]) / rq->sigma[k]);
        printf("| %zu | %.3g ms | %.3g ms | %.0f | %.1e |\n", N, tl * 1e3, tq * 1e3, tq / tl,
               worst);
    }

    printf("\nThe two exact routes, covariance alone (isolated, set A, M 7.3, Ts = 0.1 N s,\n"
           "xi_b = 0.05, xi_e = 0.03):\n\n| N | Schur route | modal route | largest sigma "
           "difference |\n|---|---|---|---|\n");
    {
        spectrum_params sp;
        spectrum_filter f;
        spectrum_table1("M7.3", &sp);
        spectrum_filter_init(&sp, &f);
        const size_t Nr[] = {5, 30, 100};
        for (size_t i = 0; i < 3; i++) {
            const size_t N = Nr[i];
            model_params p;
            model_params_default(&p);
            p.n_stories = N;
            model_damping_set('A', N, p.xi);
            p.Ts = 0.1 * (double)N;
            p.xi_b = 0.05;
            p.xi_e = 0.03;
            model *m;
            covariance_workspace *w;
            if (model_alloc(N, MODEL_BASE_ISOLATED, &m) != RFBI_OK || model_build(m, &p) != RFBI_OK ||
                covariance_workspace_alloc(m->n, m->nq, 0, &w) != RFBI_OK)
                return 1;
            double *v1 = malloc(m->nq * sizeof(double)), *v2 = malloc(m->nq * sizeof(double));
            const size_t reps = N >= 100 ? 11 : 201;
            double *t1 = malloc(reps * sizeof(double)), *t2 = malloc(reps * sizeof(double));
            for (size_t k = 0; k < reps; k++) {
                double t0 = now();
                covariance_lyapunov_schur(w, m, &f, v1);
                t1[k] = now() - t0;
                t0 = now();
                covariance_lyapunov_modal(w, m, &f, v2);
                t2[k] = now() - t0;
            }
            double worst = 0.0;
            for (size_t k = 0; k < m->nq; k++)
                worst = fmax(worst, fabs(sqrt(v1[k]) - sqrt(v2[k])) / sqrt(v1[k]));
            printf("| %zu | %.3g ms | %.3g ms | %.1e |\n", N, median(t1, reps) * 1e3,
                   median(t2, reps) * 1e3, worst);
            free(v1);
            free(v2);
            free(t1);
            free(t2);
            covariance_workspace_free(w);
            model_free(m);
        }
    }

    printf("\nGrowth of the Lyapunov cost with N (one configuration, one core):\n\n"
           "| N | time | states |\n|---|---|---|\n");
    const size_t Ng[] = {5, 10, 20, 50, 100, 200};
    double tg[6];
    for (size_t i = 0; i < 6; i++) {
        cfg_for(c, Ng[i], 0, 0.5, 0.1, 0.1, "lyapunov");
        tg[i] = time_config(c, Ng[i] >= 100 ? 11 : 201, r);
        printf("| %zu | %.3g ms | %zu |\n", Ng[i], tg[i] * 1e3, 2 * (Ng[i] + 1));
    }
    printf("\nFitted exponent p in time ~ N^p: %.2f (N = 5..20), %.2f (N = 50..200).\n",
           log(tg[2] / tg[0]) / log(20.0 / 5.0), log(tg[5] / tg[3]) / log(200.0 / 50.0));
    bench_linear();
    if (!getenv("RFBI_BENCH_NO_MC"))
        bench_montecarlo(c);
    if (claim.have_mc) {
        /* NAME = VALUE lines (the INI grammar): the report reads them */
        sbuf sb;
        sbuf_init(&sb);
        sbuf_printf(&sb, "; written by make bench (bench/bench.c); the report's verdict on the\n"
                         "; paper's \"quickly\" reads these figures, so a rebuild cannot change it\n"
                         "machine = %s\ndate = %s\none_config_us = %.4g\nel_ms = %.4g\n"
                         "mc5_s = %.4g\nmc5_samples = %zu\nmc1_s = %.4g\nmc1_samples = %zu\n",
                    claim.machine, claim.date, claim.one_config_us, claim.el_ms, claim.mc5_s,
                    claim.mc5_samples, claim.mc1_s, claim.mc1_samples);
        if (sbuf_write_file(&sb, "bench/claim.ini") != RFBI_OK)
            fprintf(stderr, "bench: cannot write bench/claim.ini\n");
        else
            printf("\nThe figures of the report's verdict on \"quickly\": bench/claim.ini.\n");
        sbuf_free(&sb);
    }
    engine_free(E);
    free(c);
    free(r);
    free(rq);
    return 0;
}
