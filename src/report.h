/*
 * report.h — the report's template engine.  Templates (templates/report.md.in, report.tex.in) hold
 * prose and named placeholders {{name}}; a value has a Markdown form and a
 * LaTeX form, chosen by the template's format.  A placeholder the program
 * does not define, a value defined but left empty, or a "{{" left after
 * filling is an error naming the template line.  Math in values is written
 * $...$ for both formats (code hosts render it in Markdown).
 *
 * Also a small table builder that renders the same cells as a Markdown pipe
 * table or a LaTeX tabular.
 */
#ifndef REPORT_H
#define REPORT_H

#include "sbuf.h"

#include <stddef.h>

typedef enum { REPORT_MD = 0, REPORT_TEX } report_format;

typedef struct report_vars report_vars;

/* Errors: RFBI_ENOMEM. */
int report_vars_alloc(report_vars **out);
/* NULL-safe. */
void report_vars_free(report_vars *v);

/* Define name with its two forms (copied); tex NULL means the same text.
   Redefining replaces.  Errors: RFBI_EINVAL (bad name), RFBI_ENOMEM. */
int report_vars_set(report_vars *v, const char *name, const char *md, const char *tex);

/* printf-style: the same text for both formats. */
int report_vars_setf(report_vars *v, const char *name, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The value of name in format f, or NULL. */
const char *report_vars_get(const report_vars *v, const char *name, report_format f);

/*
 * Fill template text tmpl (named tmpl_name in messages) into out.
 * Errors: RFBI_EFORMAT with err = "NAME:LINE: ..." (unknown or empty
 * placeholder, unterminated "{{").
 */
int report_fill(const report_vars *v, const char *tmpl, const char *tmpl_name, report_format f,
                sbuf *out, char *err, size_t errlen);

/* ---- tables ---- */
#define REPORT_TABLE_MAXCOLS 16

typedef struct {
    size_t ncols, nrows, cap;
    char *head[REPORT_TABLE_MAXCOLS];
    char **cells;       /* [nrows x ncols], row-major */
    char align[REPORT_TABLE_MAXCOLS + 1]; /* 'l', 'r' or 'c' per column */
    int status;
} report_table;

/* ncols header cells given as a '|'-separated string; align like "lrrr". */
int report_table_init(report_table *t, const char *heads, const char *align);
/* Append a row: ncols cells given as a '|'-separated string. */
int report_table_row(report_table *t, const char *cells);
/* Render into out in format f (LaTeX: a booktabs tabular, no float). */
int report_table_render(const report_table *t, report_format f, sbuf *out);
void report_table_free(report_table *t);

#endif
