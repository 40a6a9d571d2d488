/*
 * fuzz_api.c — the public C API (api/rfbi.h) under hostile values: one to
 * six keys of rfbi's key list (input/config.c's table, `rfbi sigma --help`)
 * set with rfbi_config_set to values from a table of hostile texts (1e308,
 * -0, 5e-324, nan, inf, 1e-300, 1e999, huge integers, empty, spaces, very
 * long) or made from the input (a double's %.17g, an integer, raw bytes,
 * a mantissa and an exponent); then rfbi_output_count, rfbi_output_name,
 * rfbi_sigma, rfbi_linearization, rfbi_intensity and rfbi_psd at a
 * frequency from the input (inf, nan, negative, 1e300, subnormal ...).
 * The invariant: every call either fails with a status rfbi_strerror names
 * and a message in rfbi_config_error (rfbi.h: "for a bad key or value or a
 * numerical failure"), or every number it returns is finite, a
 * sigma or PSD not negative, but for what rfbi.h and engine.h document:
 * xi_e INFINITY when the isolator locks, mu_lock INFINITY when it never
 * does, sigma_ag INFINITY for white noise, mu_norm NaN without mu.
 * Configurations with N above 20, a method=quadrature or the keys samples,
 * record or records are skipped, so that every run is quick.
 *
 * An input that starts with "rfbi:" is text instead, one KEY=VALUE a line
 * (at most six; the line f=VALUE is the PSD's frequency, strtod's reading),
 * so that seeds and regression inputs stay readable.
 */
#include "fuzzutil.h"
#include "api/rfbi.h"

#include <math.h>

#define NSET_MAX 6
#define VALUE_MAX 5000

static const char *const keys[] = {
    "N",        "Ts",        "Tb",     "xi",         "xi_b",     "xi_e",     "mu",
    "alpha",    "damping",   "mref",   "base",       "input",    "G0",       "S0",
    "fc",       "xi_c",      "fg",     "xi_g",       "fm",       "xi_m",     "method",
    "fmin",     "fmax",      "points", "record",     "records",  "column",   "units",
    "seed",     "duration",  "dt",     "substeps",   "integrator", "output_dt", "samples",
    "transient", "threads",  "h",      "scale",      "rms_ag",   "pga_g",    "mu_norm",
    "taper",    "psd",       "psd_window",
};
#define NKEYS (sizeof keys / sizeof keys[0])

static const char *const hostile[] = {
    "1e308", "-1e308", "1.7976931348623157e308", "1e309", "1e999", "-0", "0", "-0.0",
    "5e-324", "4.9406564584124654e-324", "2.2250738585072014e-308", "1e-300", "1e-15",
    "1e-320", "nan", "NaN", "-nan", "inf", "-inf", "infinity", "INF", "0x1p-1074",
    "0x1.fffffffffffffp1023", "9223372036854775807", "9223372036854775808",
    "-9223372036854775809", "18446744073709551616", "99999999999999999999999", "2147483648",
    "-1", "1", "2", "5", "20", "21", "500", "", " ", "  ", " 1", "1 ", "1e", "e5", ".",
    "1,", ",", "0.05,0.05,0.05,0.05,0.05", "A", "B", "a", "M7.3", "M6.7", "white", "cp",
    "fixed", "isolated", "story", "modal", "base", "total", "lyapunov", "auto", "rk4",
    "exact", "sample", "yb,a5", "y5", "1e5", "3e5", "1e-5", "0.5", "2.0", "0.1", "0.01",
    "1000", "1001", "1e6", "0.999999999999999", "1.0000000000000002", "1e-7", "100",
};
#define NHOSTILE (sizeof hostile / sizeof hostile[0])

static const double freqs[] = {0.0,   -0.0, 1.0,     0.5,   10.0,  1000.0, 1e300,   -1.0,
                               1e-300, 5e-324, 1e308, 1e-8,  100.0, 1e6,    0.3,     3.0};
#define NFREQ (sizeof freqs / sizeof freqs[0])

typedef struct {
    const char *key[NSET_MAX];
    char value[NSET_MAX][VALUE_MAX];
    size_t n;
    double f;
} api_case;

static uint8_t byte(const uint8_t *d, size_t n, size_t *i)
{
    const uint8_t b = *i < n ? d[*i] : 0;
    (*i)++;
    return b;
}

static uint64_t bits64(const uint8_t *d, size_t n, size_t *i)
{
    uint64_t u = 0;
    for (int k = 0; k < 8; k++)
        u = u << 8 | byte(d, n, i);
    return u;
}

static void from_bytes(const uint8_t *d, size_t n, api_case *c)
{
    size_t i = 0;
    c->n = 1 + byte(d, n, &i) % NSET_MAX;
    for (size_t s = 0; s < c->n; s++) {
        c->key[s] = keys[byte(d, n, &i) % NKEYS];
        char *v = c->value[s];
        const uint8_t sel = byte(d, n, &i);
        if (sel < 0xb0) {
            snprintf(v, VALUE_MAX, "%s", hostile[sel % NHOSTILE]);
            continue;
        }
        switch (sel & 7) {
        case 0: {
            const uint64_t u = bits64(d, n, &i);
            double x;
            memcpy(&x, &u, sizeof x);
            snprintf(v, VALUE_MAX, "%.17g", x);
            break;
        }
        case 1: snprintf(v, VALUE_MAX, "%lld", (long long)bits64(d, n, &i)); break;
        case 2: { /* raw bytes, up to 31 */
            const size_t l = byte(d, n, &i) % 32;
            size_t o = 0;
            for (size_t k = 0; k < l; k++) {
                const uint8_t b = byte(d, n, &i);
                if (b)
                    v[o++] = (char)b;
            }
            v[o] = '\0';
            break;
        }
        case 3: { /* a mantissa and an exponent */
            const uint8_t m = byte(d, n, &i), e = byte(d, n, &i);
            snprintf(v, VALUE_MAX, "%s%u.%ue%d", m & 0x80 ? "-" : "", (m & 0x7f) % 10,
                     (m & 0x7f) / 10, (int)(int8_t)e * 3);
            break;
        }
        case 4: { /* very long: a digit repeated, a decimal point somewhere */
            const uint8_t l = byte(d, n, &i), p = byte(d, n, &i);
            const size_t len = 64 + (size_t)l * 18;
            memset(v, '0' + p % 10, len);
            if (p & 0x80)
                v[(size_t)(p & 0x7f) % len] = '.';
            v[len] = '\0';
            break;
        }
        case 5: /* a value with spaces around it */
            snprintf(v, VALUE_MAX, " %s ", hostile[byte(d, n, &i) % NHOSTILE]);
            break;
        case 6: /* two values in a comma list */
            snprintf(v, VALUE_MAX, "%s,%s", hostile[byte(d, n, &i) % NHOSTILE],
                     hostile[byte(d, n, &i) % NHOSTILE]);
            break;
        default:
            snprintf(v, VALUE_MAX, "%.17g", (double)(int8_t)byte(d, n, &i) / 8.0);
            break;
        }
    }
    const uint8_t fs = byte(d, n, &i);
    if (fs < 0x80) {
        c->f = freqs[fs % NFREQ];
    } else {
        const uint64_t u = bits64(d, n, &i);
        memcpy(&c->f, &u, sizeof c->f);
    }
}

/* "rfbi:" then KEY=VALUE lines and f=VALUE */
static int from_text(char *s, api_case *c)
{
    c->n = 0;
    c->f = 1.0;
    for (char *line = strtok(s + 5, "\n"); line; line = strtok(NULL, "\n")) {
        char *eq = strchr(line, '=');
        if (!eq)
            continue;
        *eq = '\0';
        if (!strcmp(line, "f")) {
            c->f = strtod(eq + 1, NULL);
            continue;
        }
        size_t k = 0;
        while (k < NKEYS && strcmp(keys[k], line))
            k++;
        if (c->n == NSET_MAX)
            break;
        c->key[c->n] = k < NKEYS ? keys[k] : "no_such_key";
        snprintf(c->value[c->n++], VALUE_MAX, "%s", eq + 1);
    }
    return c->n > 0;
}

static void fail(const api_case *c, const char *what, const char *detail)
{
    fprintf(stderr, "fuzz_api: %s (%s)\n keys:", what, detail ? detail : "");
    for (size_t s = 0; s < c->n; s++)
        fprintf(stderr, " %s='%.80s'", c->key[s], c->value[s]);
    fprintf(stderr, "\n f = %.17g\n", c->f);
    abort();
}

/* a failure: a status with a name, and a message (rfbi.h promises one
   line, but a message quotes the value, newlines and all: not checked) */
static void check_failure(const api_case *c, rfbi_config *cf, int st, const char *call)
{
    const char *name = rfbi_strerror(st), *msg = rfbi_config_error(cf);
    if (!name || !name[0])
        fail(c, "a failure rfbi_strerror does not name", call);
    if (!msg || !msg[0])
        fail(c, "a failure without a message in rfbi_config_error", call);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    static api_case c;
    if (n > 4096)
        return 0;
    memset(&c, 0, sizeof c);
    if (n >= 5 && !memcmp(data, "rfbi:", 5)) {
        char *s = fuzz_string(data, n);
        const int ok = from_text(s, &c);
        free(s);
        if (!ok)
            return 0;
    } else {
        from_bytes(data, n, &c);
    }
    int white = 0;
    for (size_t s = 0; s < c.n; s++) {
        const char *k = c.key[s], *v = c.value[s];
        if (!strcmp(k, "samples") || !strcmp(k, "record") || !strcmp(k, "records") ||
            (!strcmp(k, "N") && strtol(v, NULL, 10) > 20) ||
            (!strcmp(k, "method") && strstr(v, "quadrature")))
            return 0;
        if (!strcmp(k, "input"))
            white = strstr(v, "white") != NULL;
    }

    rfbi_config *cf;
    if (rfbi_config_alloc(&cf) != RFBI_OK)
        abort();
    for (size_t s = 0; s < c.n; s++) {
        const int st = rfbi_config_set(cf, c.key[s], c.value[s]);
        if (st != RFBI_OK)
            check_failure(&c, cf, st, "rfbi_config_set");
    }
    size_t nq = 0;
    int st = rfbi_output_count(cf, &nq);
    if (st != RFBI_OK) {
        check_failure(&c, cf, st, "rfbi_output_count");
        rfbi_config_free(cf);
        return 0;
    }
    if (nq < 6 || nq > 4 * 20 + 6)
        fail(&c, "an output count no building of N <= 20 has", NULL);
    for (size_t k = 0; k < nq; k++) {
        char name[32];
        const char *unit = NULL;
        if (rfbi_output_name(cf, k, name, sizeof name, &unit) != RFBI_OK || !name[0] || !unit)
            fail(&c, "an output without a name or unit", NULL);
    }

    double sigma[4 * 20 + 6], row[4 * 20 + 7];
    st = rfbi_sigma(cf, sigma, nq);
    if (st != RFBI_OK) {
        check_failure(&c, cf, st, "rfbi_sigma");
    } else {
        for (size_t k = 0; k < nq; k++)
            if (!isfinite(sigma[k]) || !(sigma[k] >= 0.0))
                fail(&c, "a sigma not finite or negative", NULL);
        double xi_e, mu_lock, h, sigma_ag, mu_norm;
        unsigned it;
        int locked;
        if (rfbi_linearization(cf, &xi_e, &it, &locked, &mu_lock) != RFBI_OK)
            fail(&c, "rfbi_linearization failed after rfbi_sigma", NULL);
        if (!(isfinite(xi_e) || (locked && xi_e == INFINITY)) || isnan(mu_lock) ||
            mu_lock == -INFINITY)
            fail(&c, "xi_e or mu_lock not finite where rfbi.h has them finite", NULL);
        if (rfbi_intensity(cf, &h, &sigma_ag, &mu_norm) != RFBI_OK)
            fail(&c, "rfbi_intensity failed after rfbi_sigma", NULL);
        if (!isfinite(h) || !(h > 0.0) || !(sigma_ag > 0.0) ||
            (!isfinite(sigma_ag) && !white) || isinf(mu_norm))
            fail(&c, "h, sigma_ag or mu_norm not finite where rfbi.h has them finite", NULL);
    }

    st = rfbi_psd(cf, c.f, row, nq + 1);
    if (st != RFBI_OK) {
        check_failure(&c, cf, st, "rfbi_psd");
    } else {
        if (!(c.f >= 0.0))
            fail(&c, "a PSD at a negative or undefined frequency", NULL);
        for (size_t k = 0; k <= nq; k++)
            if (!isfinite(row[k]) || !(row[k] >= 0.0))
                fail(&c, "a PSD not finite or negative", NULL);
    }
    rfbi_config_free(cf);
    return 0;
}
