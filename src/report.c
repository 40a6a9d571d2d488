/*
 * report.c — placeholders and tables; see report.h.
 */
#include "report.h"
#include "rfbi.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    char *name, *md, *tex;
} report_var;

struct report_vars {
    report_var *v;
    size_t n, cap;
};

int report_vars_alloc(report_vars **out)
{
    if (!out)
        return RFBI_EINVAL;
    *out = calloc(1, sizeof **out);
    return *out ? RFBI_OK : RFBI_ENOMEM;
}

void report_vars_free(report_vars *v)
{
    if (!v)
        return;
    for (size_t i = 0; i < v->n; i++) {
        free(v->v[i].name);
        free(v->v[i].md);
        free(v->v[i].tex);
    }
    free(v->v);
    free(v);
}

static int name_ok(const char *s)
{
    if (!*s)
        return 0;
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && *s != '_')
            return 0;
    return 1;
}

static char *dup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

int report_vars_set(report_vars *v, const char *name, const char *md, const char *tex)
{
    if (!v || !name || !md || !name_ok(name))
        return RFBI_EINVAL;
    if (!tex)
        tex = md;
    char *m = dup(md), *t = dup(tex);
    if (!m || !t) {
        free(m);
        free(t);
        return RFBI_ENOMEM;
    }
    for (size_t i = 0; i < v->n; i++)
        if (strcmp(v->v[i].name, name) == 0) {
            free(v->v[i].md);
            free(v->v[i].tex);
            v->v[i].md = m;
            v->v[i].tex = t;
            return RFBI_OK;
        }
    if (v->n == v->cap) {
        size_t cap = v->cap ? 2 * v->cap : 64;
        report_var *nv = realloc(v->v, cap * sizeof *nv);
        if (!nv) {
            free(m);
            free(t);
            return RFBI_ENOMEM;
        }
        v->v = nv;
        v->cap = cap;
    }
    char *nm = dup(name);
    if (!nm) {
        free(m);
        free(t);
        return RFBI_ENOMEM;
    }
    v->v[v->n++] = (report_var){nm, m, t};
    return RFBI_OK;
}

int report_vars_setf(report_vars *v, const char *name, const char *fmt, ...)
{
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof buf)
        return RFBI_EINVAL;
    return report_vars_set(v, name, buf, NULL);
}

const char *report_vars_get(const report_vars *v, const char *name, report_format f)
{
    if (!v || !name)
        return NULL;
    for (size_t i = 0; i < v->n; i++)
        if (strcmp(v->v[i].name, name) == 0)
            return f == REPORT_TEX ? v->v[i].tex : v->v[i].md;
    return NULL;
}

int report_fill(const report_vars *v, const char *tmpl, const char *tmpl_name, report_format f,
                sbuf *out, char *err, size_t errlen)
{
    if (!v || !tmpl || !out)
        return RFBI_EINVAL;
    int line = 1;
    const char *p = tmpl;
    while (*p) {
        const char *open = strstr(p, "{{");
        const char *stop = open ? open : p + strlen(p);
        for (const char *q = p; q < stop; q++)
            line += *q == '\n';
        sbuf_append(out, p, (size_t)(stop - p));
        if (!open)
            break;
        const char *close = strstr(open + 2, "}}");
        const char *nl = strchr(open + 2, '\n');
        if (!close || (nl && nl < close)) {
            snprintf(err, errlen, "%s:%d: '{{' without '}}' on the same line", tmpl_name, line);
            return RFBI_EFORMAT;
        }
        char name[128];
        size_t len = (size_t)(close - open - 2);
        if (len == 0 || len >= sizeof name) {
            snprintf(err, errlen, "%s:%d: empty or too long placeholder", tmpl_name, line);
            return RFBI_EFORMAT;
        }
        memcpy(name, open + 2, len);
        name[len] = '\0';
        const char *val = report_vars_get(v, name, f);
        if (!val) {
            snprintf(err, errlen, "%s:%d: unknown placeholder {{%s}}", tmpl_name, line, name);
            return RFBI_EFORMAT;
        }
        if (!*val) {
            snprintf(err, errlen, "%s:%d: placeholder {{%s}} was left unfilled", tmpl_name, line,
                     name);
            return RFBI_EFORMAT;
        }
        if (strstr(val, "{{")) {
            snprintf(err, errlen, "%s:%d: the value of {{%s}} holds a placeholder", tmpl_name,
                     line, name);
            return RFBI_EFORMAT;
        }
        sbuf_puts(out, val);
        p = close + 2;
    }
    return sbuf_status(out);
}

/* ---- tables ---- */

static int split(const char *s, char **dst, size_t max, size_t *n)
{
    *n = 0;
    const char *p = s;
    for (;;) {
        const char *bar = strchr(p, '|');
        size_t len = bar ? (size_t)(bar - p) : strlen(p);
        if (*n == max)
            return RFBI_EINVAL;
        char *c = malloc(len + 1);
        if (!c)
            return RFBI_ENOMEM;
        memcpy(c, p, len);
        c[len] = '\0';
        dst[(*n)++] = c;
        if (!bar)
            return RFBI_OK;
        p = bar + 1;
    }
}

int report_table_init(report_table *t, const char *heads, const char *align)
{
    memset(t, 0, sizeof *t);
    int st = split(heads, t->head, REPORT_TABLE_MAXCOLS, &t->ncols);
    if (st == RFBI_OK && strlen(align) != t->ncols)
        st = RFBI_EINVAL;
    if (st == RFBI_OK)
        snprintf(t->align, sizeof t->align, "%s", align);
    t->status = st;
    return st;
}

int report_table_row(report_table *t, const char *cells)
{
    if (t->status != RFBI_OK)
        return t->status;
    if (t->nrows == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 16;
        char **nc = realloc(t->cells, cap * t->ncols * sizeof *nc);
        if (!nc)
            return t->status = RFBI_ENOMEM;
        t->cells = nc;
        t->cap = cap;
    }
    size_t n = 0;
    char *tmp[REPORT_TABLE_MAXCOLS];
    int st = split(cells, tmp, REPORT_TABLE_MAXCOLS, &n);
    if (st == RFBI_OK && n != t->ncols)
        st = RFBI_EINVAL;
    if (st != RFBI_OK) {
        for (size_t i = 0; i < n; i++)
            free(tmp[i]);
        return t->status = st;
    }
    memcpy(t->cells + t->nrows * t->ncols, tmp, n * sizeof *tmp);
    t->nrows++;
    return RFBI_OK;
}

int report_table_render(const report_table *t, report_format f, sbuf *out)
{
    if (t->status != RFBI_OK)
        return t->status;
    if (f == REPORT_MD) {
        for (size_t c = 0; c < t->ncols; c++)
            sbuf_printf(out, "| %s ", t->head[c]);
        sbuf_puts(out, "|\n");
        for (size_t c = 0; c < t->ncols; c++)
            sbuf_puts(out, t->align[c] == 'r' ? "|---:" : t->align[c] == 'c' ? "|:---:" : "|---");
        sbuf_puts(out, "|\n");
        for (size_t r = 0; r < t->nrows; r++) {
            for (size_t c = 0; c < t->ncols; c++)
                sbuf_printf(out, "| %s ", t->cells[r * t->ncols + c]);
            sbuf_puts(out, "|\n");
        }
        return sbuf_status(out);
    }
    sbuf_printf(out, "\\begin{tabular}{%s}\n\\toprule\n", t->align);
    for (size_t c = 0; c < t->ncols; c++)
        sbuf_printf(out, "%s%s", c ? " & " : "", t->head[c]);
    sbuf_puts(out, " \\\\\n\\midrule\n");
    for (size_t r = 0; r < t->nrows; r++) {
        for (size_t c = 0; c < t->ncols; c++)
            sbuf_printf(out, "%s%s", c ? " & " : "", t->cells[r * t->ncols + c]);
        sbuf_puts(out, " \\\\\n");
    }
    sbuf_puts(out, "\\bottomrule\n\\end{tabular}\n");
    return sbuf_status(out);
}

void report_table_free(report_table *t)
{
    if (!t)
        return;
    for (size_t c = 0; c < t->ncols; c++)
        free(t->head[c]);
    if (t->cells)
        for (size_t i = 0; i < t->nrows * t->ncols; i++)
            free(t->cells[i]);
    free(t->cells);
    memset(t, 0, sizeof *t);
}
