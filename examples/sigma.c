/*
 * sigma.c — rfbi as a library, through its public API (rfbi/rfbi.h): the
 * standard deviation of every response of one configuration, given as
 * KEY=VALUE arguments, printed as `rfbi sigma --format csv` prints it.
 * Built against the installed library (docs/library.md), shared or static:
 *
 *     cc -std=c11 sigma.c $(pkg-config --cflags --libs rfbi) -o sigma
 *     cc -std=c11 -static sigma.c $(pkg-config --static --cflags --libs rfbi) -o sigma
 *     ./sigma Ts=0.8 mu=0.04
 */
#include <rfbi/rfbi.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
    rfbi_config *c = NULL;
    if (rfbi_config_alloc(&c) != RFBI_OK)
        return 1;
    int have_mu = 0;
    for (int i = 1; i < argc; i++) {
        char *eq = strchr(argv[i], '=');
        if (!eq) {
            fprintf(stderr, "sigma: '%s' is not KEY=VALUE\n", argv[i]);
            return 2;
        }
        *eq = '\0';
        have_mu = have_mu || strcmp(argv[i], "mu") == 0 || strcmp(argv[i], "mu_norm") == 0;
        if (rfbi_config_set(c, argv[i], eq + 1) != RFBI_OK) {
            fprintf(stderr, "sigma: %s\n", rfbi_config_error(c));
            return 2;
        }
    }
    size_t nq = 0;
    double *sigma = NULL;
    int st = rfbi_output_count(c, &nq);
    if (st == RFBI_OK && !(sigma = malloc(nq * sizeof *sigma)))
        st = RFBI_ENOMEM;
    if (st == RFBI_OK)
        st = rfbi_sigma(c, sigma, nq);
    if (st != RFBI_OK) {
        fprintf(stderr, "sigma: %s\n", rfbi_config_error(c));
        return st == RFBI_EINVAL ? 2 : 1;
    }
    double h, sigma_ag, mu_norm;
    rfbi_intensity(c, &h, &sigma_ag, &mu_norm);
    printf("quantity,sigma\n");
    for (size_t k = 0; k < nq; k++) {
        char name[32];
        rfbi_output_name(c, k, name, sizeof name, NULL);
        printf("%s,%.10e\n", name, sigma[k]);
    }
    /* the drift ratios d_i / h, after the outputs */
    for (size_t k = 0, i = 1; k < nq; k++) {
        char name[32];
        rfbi_output_name(c, k, name, sizeof name, NULL);
        if (name[0] == 'd' && name[1] >= '1' && name[1] <= '9')
            printf("r%zu,%.10e\n", i++, sigma[k] / h);
    }
    if (have_mu) {
        double xi_e, mu_lock;
        unsigned it;
        int locked;
        rfbi_linearization(c, &xi_e, &it, &locked, &mu_lock);
        printf("xi_e,%.10e\niterations,%u\nlocked,%d\nmu_lock,%.10e\n", xi_e, it, locked, mu_lock);
        if (mu_norm == mu_norm) /* not NaN: a spectrum, not white noise */
            printf("mu_norm,%.10e\n", mu_norm);
    }
    free(sigma);
    rfbi_config_free(c);
    return 0;
}
