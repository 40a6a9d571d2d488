/*
 * sigma.c — rfbi as a library: the standard deviation of every response of
 * one configuration, given as KEY=VALUE arguments, printed as
 * `rfbi sigma --format csv` prints it.  Built against the installed library:
 *
 *     cc -std=c11 sigma.c $(pkg-config --cflags --libs rfbi) -o sigma
 *     ./sigma Ts=0.8 mu=0.04
 */
#include "core/engine.h"
#include "core/errors.h"
#include "core/model.h"
#include "input/config.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
    config *c = malloc(sizeof *c);
    char err[CONFIG_ERR_MAX];
    if (!c)
        return 1;
    config_default(c);
    for (int i = 1; i < argc; i++) {
        char *eq = strchr(argv[i], '=');
        if (!eq) {
            fprintf(stderr, "sigma: '%s' is not KEY=VALUE\n", argv[i]);
            return 2;
        }
        *eq = '\0';
        if (config_set(c, argv[i], eq + 1, "command line", err, sizeof err) != RFBI_OK) {
            fprintf(stderr, "sigma: %s\n", err);
            return 2;
        }
    }
    if (config_finish(c, err, sizeof err) != RFBI_OK) {
        fprintf(stderr, "sigma: %s\n", err);
        return 2;
    }
    const size_t N = c->prob.model.n_stories, nq = model_nq(N, c->prob.model.base);
    double *sigma = malloc(nq * sizeof *sigma);
    engine *e = NULL;
    engine_result r;
    int st = sigma ? engine_alloc(&e) : RFBI_ENOMEM;
    if (st == RFBI_OK)
        st = engine_sigma(e, &c->prob, &r, sigma);
    if (st != RFBI_OK) {
        fprintf(stderr, "sigma: %s\n", rfbi_strerror(st));
        return 1;
    }
    printf("quantity,sigma\n");
    for (size_t k = 0; k < nq; k++) {
        char name[32];
        model_output_label(N, c->prob.model.base, k, name, sizeof name, NULL);
        printf("%s,%.10e\n", name, sigma[k]);
    }
    if (r.have_mu)
        printf("xi_e,%.10e\niterations,%u\nlocked,%d\nmu_lock,%.10e\n", r.xi_e, r.iterations,
               r.locked, r.mu_lock);
    engine_free(e);
    free(sigma);
    free(c);
    return 0;
}
