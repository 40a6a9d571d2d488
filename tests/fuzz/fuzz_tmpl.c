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
    rquery *q = fuzz_rquery();
    if (n > 4096)
        return 0;
    char *t = fuzz_string(data, n);
    if (fuzz_tmpl_slow(t) || strstr(t, ":")) { /* (ranges: fuzz_tmplrange's) */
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
