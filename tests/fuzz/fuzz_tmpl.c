/*
 * fuzz_tmpl.c — the template evaluator (tmpl_render) over rfbi's queries,
 * with no figure definitions.  Inputs that would start a Monte Carlo, read
 * a record or build a tall building are skipped: they are slow, not wrong,
 * and the other harnesses read their inputs.
 */
#include "fuzzutil.h"
#include "core/errors.h"
#include "report/rquery.h"
#include "report/tmpl.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    static rquery *q;
    if (!q) {
        const rquery_opts o = {NULL, NULL, NULL, 0, 1};
        if (rquery_alloc(&o, &q) != RFBI_OK)
            abort();
    }
    if (n > 4096)
        return 0;
    char *t = fuzz_string(data, n);
    if (strstr(t, "mc") || strstr(t, "rec") || strstr(t, "N=") || strstr(t, "quadrature") ||
        strstr(t, ":")) {
        free(t);
        return 0;
    }
    sbuf out;
    sbuf_init(&out);
    char err[1024];
    tmpl_render(q, t, "fuzz", NULL, 0, "figures", &out, err, sizeof err);
    sbuf_free(&out);
    free(t);
    return 0;
}
